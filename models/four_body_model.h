/* four_body_model.h - the four-body case (four_body_case.h) as an msd model and initial
 * state, and its servo as an msd load callback. Shared by examples/four_body.c and the
 * regression test. */
#ifndef FOUR_BODY_MODEL_H
#define FOUR_BODY_MODEL_H

#include "four_body_case.h"
#include "msd.h"

#include <string.h>

static inline msd_status four_body_build(msd_model *m, msd_state *s)
{
    msd_body base;
    msd_link links[FOUR_BODY_LINKS];
    memset(&base, 0, sizeof(base));
    memset(links, 0, sizeof(links));
    base.mass = four_body.base_mass;
    memcpy(base.com, four_body.base_com, sizeof(base.com));
    memcpy(base.inertia, four_body.base_inertia, sizeof(base.inertia));
    for (int k = 0; k < FOUR_BODY_LINKS; ++k) {
        links[k].body.mass = four_body.link_mass[k];
        memcpy(links[k].body.com, four_body.link_com[k], sizeof(links[k].body.com));
        memcpy(links[k].body.inertia, four_body.link_inertia[k], sizeof(links[k].body.inertia));
        memcpy(links[k].b, four_body.link_b[k], sizeof(links[k].b));
        memcpy(links[k].q, four_body.link_q[k], sizeof(links[k].q));
        memcpy(links[k].axis, four_body.link_axis[k], sizeof(links[k].axis));
    }
    msd_status st = msd_model_build(m, &base, links, FOUR_BODY_LINKS);
    if (st != MSD_OK) {
        return st;
    }
    msd_rates v;
    memset(&v, 0, sizeof(v));
    memcpy(v.v_base, four_body.v0, sizeof(v.v_base));
    memcpy(v.w_base, four_body.w0, sizeof(v.w_base));
    memcpy(v.thetadot, four_body.thetadot0, sizeof(four_body.thetadot0));
    return msd_state_set(m, four_body.R0, four_body.q0, four_body.theta0, &v, 0.0, s);
}

/* The servo, evaluated at every derivative evaluation: adds its torques to the joints. */
static inline int four_body_servo_loads(const msd_model *m, const msd_state *s,
                                        const msd_rates *r,
                                        const double *Ja, msd_loads *ld, void *user)
{
    (void)Ja;
    (void)m;
    (void)user;
    double u[FOUR_BODY_LINKS];
    four_body_servo(s->t, s->theta, r->thetadot, u);
    for (int k = 0; k < FOUR_BODY_LINKS; ++k) {
        ld->u[k] += u[k];
    }
    return 0;
}

#endif /* FOUR_BODY_MODEL_H */
