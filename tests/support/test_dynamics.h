/* test_dynamics.h - what the dynamics tests share (test_robotics.c, test_robotics_wheels.c):
 * V as a vector, Mdot V by differences of msd_mass_matrix (a test-side oracle), max |x|, a
 * smooth joint-torque callback. */
#ifndef MSD_TEST_DYNAMICS_H
#define MSD_TEST_DYNAMICS_H

#include "test_util.h"

#define DOFMAX MSD_MAX_DOF

static void vec_of(const msd_rates *V, int n, double *x)
{
    for (int i = 0; i < 3; ++i) {
        x[i] = V->v_base[i];
        x[3 + i] = V->w_base[i];
    }
    for (int k = 0; k < n; ++k) {
        x[6 + k] = V->thetadot[k];
    }
}

/* Mdot V by a 6th-order central difference of msd_mass_matrix along thetadot (test oracle) */
static void mdot_v_fd(const msd_model *m, const msd_state *s, const double *V, double *out)
{
    const int n = m->n, dof = 6 + n;
    const double h = 2e-3;
    static const double c[3] = {45.0 / 60.0, -9.0 / 60.0, 1.0 / 60.0};
    double M[DOFMAX * DOFMAX];
    for (int i = 0; i < dof; ++i) {
        out[i] = 0.0;
    }
    for (int l = 1; l <= 3; ++l) {
        for (int sg = -1; sg <= 1; sg += 2) {
            msd_state p = *s;
            for (int k = 0; k < n; ++k) {
                p.theta[k] += (double)(sg * l) * h * V[6 + k];
            }
            CHECK_STATUS(msd_mass_matrix(m, &p, NULL, M), MSD_OK);
            for (int i = 0; i < dof; ++i) {
                double x = 0.0;
                for (int j = 0; j < dof; ++j) {
                    x += M[i * dof + j] * V[j];
                }
                out[i] += (double)sg * c[l - 1] * x / h;
            }
        }
    }
}

static double max_abs(const double *x, int n)
{
    double s = 0.0;
    for (int i = 0; i < n; ++i) {
        s = fmax(s, fabs(x[i]));
    }
    return s;
}

/* A smooth joint-torque history for free-floating runs (load callback). */
static int smooth_torques(const msd_model *model, const msd_state *state, const msd_rates *rates,
                          const double *Ja, msd_loads *loads, void *user)
{
    (void)Ja;
    (void)rates;
    (void)user;
    for (int k = 0; k < model->n; ++k) {
        loads->u[k] += 20.0 * sin(1.5 * state->t + 0.7 * (double)k);
    }
    return 0;
}

#endif /* MSD_TEST_DYNAMICS_H */
