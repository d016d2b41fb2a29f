/* nutation_damper_model.h - the NEWEUL note's spin-stabilised satellite (seed 002, Fig. 2):
 * basebody K1 with principal inertias IX1, IY1, IZ1 spinning at OM about z1, and a pendulum K2
 * hinged at the basebody's centre of mass C1 about a body-fixed axis parallel to x1, its own
 * centre of mass on the hinge, inertia (IX2, IX2, ~0) (a slender rod along z1), with a hinge
 * spring C1 and damper D1. The note's two particles K3, K4 on flexible beams are left out: msd
 * has revolute joints in a serial chain, and they are translational branches off the base.
 * Shared by examples/nutation_damper.c and tests/unit/test_second_order.c. */
#ifndef NUTATION_DAMPER_MODEL_H
#define NUTATION_DAMPER_MODEL_H

#include "msd.h"

#include <string.h>

typedef struct nutation_satellite {
    double M1, IX1, IY1, IZ1;   /* basebody mass (kg) and principal inertias (kg m^2) */
    double M2, IX2;             /* pendulum mass and transverse inertia */
    double C1, D1;              /* hinge spring (N m/rad) and damper (N m s/rad) */
    double OM;                  /* spin rate about z1, rad/s */
} nutation_satellite;

/* The example's satellite: a 19 rpm major-axis spinner, damper tuned near the nutation
 * frequency. */
static const nutation_satellite nutation_default = {
    400.0, 80.0, 100.0, 150.0, 2.0, 0.5, 3.0, 0.2, 2.0,
};

/* msd needs a positive definite inertia: the rod's axial inertia is IX2 * NUTATION_ROD_AXIAL,
 * which changes the note's entries by that relative amount. */
#define NUTATION_ROD_AXIAL 1e-9

static inline msd_status nutation_build(const nutation_satellite *p, msd_model *m)
{
    msd_body base;
    msd_link link;
    memset(&base, 0, sizeof(base));
    memset(&link, 0, sizeof(link));
    base.mass = p->M1;
    base.inertia[0][0] = p->IX1;
    base.inertia[1][1] = p->IY1;
    base.inertia[2][2] = p->IZ1;
    link.body.mass = p->M2;
    link.body.inertia[0][0] = p->IX2;
    link.body.inertia[1][1] = p->IX2;
    link.body.inertia[2][2] = p->IX2 * NUTATION_ROD_AXIAL;
    link.q[0] = 1.0;
    link.axis[0] = 1.0;
    link.spring_k = p->C1;
    link.damper_c = p->D1;
    return msd_model_build(m, &base, &link, 1);
}

/* Steady spin OM about z1 plus a transverse rate dwx (rad/s) that starts a nutation. */
static inline msd_status nutation_state(const nutation_satellite *p, const msd_model *m,
                                        double dwx, msd_state *s)
{
    msd_rates v;
    memset(&v, 0, sizeof(v));
    v.w_base[0] = dwx;
    v.w_base[2] = p->OM;
    const double r0[3] = {0.0, 0.0, 0.0}, q0[4] = {1.0, 0.0, 0.0, 0.0};
    return msd_state_set(m, r0, q0, NULL, &v, 0.0, s);
}

#endif /* NUTATION_DAMPER_MODEL_H */
