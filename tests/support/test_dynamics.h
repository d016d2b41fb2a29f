/* test_dynamics.h - what the dynamics tests share (test_robotics.c, test_robotics_wheels.c,
 * test_robotics_trees.c): V as a vector, Mdot V by differences of msd_mass_matrix (a test-side
 * oracle), max |x|, a smooth joint-torque callback, point velocities by central differences of
 * msd_point_pose along a motion. */
#ifndef MSD_TEST_DYNAMICS_H
#define MSD_TEST_DYNAMICS_H

#include "msd_kinematics.h"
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

/* ---- differences of the pose ---- */

/* q <- q * (cos(h|w|/2), sin(h|w|/2) w/|w|): a turn h w about base axes */
TU_UNUSED static void quat_turn(double q[4], const double w[3], double h)
{
    const double n = sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
    if (n == 0.0) {
        return;
    }
    const double c = cos(0.5 * h * n), s = sin(0.5 * h * n) / n;
    const double p[4] = {c, s * w[0], s * w[1], s * w[2]};
    const double r[4] = {q[0] * p[0] - q[1] * p[1] - q[2] * p[2] - q[3] * p[3],
                         q[0] * p[1] + q[1] * p[0] + q[2] * p[3] - q[3] * p[2],
                         q[0] * p[2] - q[1] * p[3] + q[2] * p[0] + q[3] * p[1],
                         q[0] * p[3] + q[1] * p[2] - q[2] * p[1] + q[3] * p[0]};
    memcpy(q, r, sizeof(r));
}

/* state moved by h along a direction: joint rates td, base velocity v0, w0 (base frame) */
TU_UNUSED static msd_state moved(const msd_state *s, int n, const double *td,
                                 const double v0[3], const double w0[3], double h)
{
    msd_state m = *s;
    double R[3][3];
    tu_quat_matrix(s->q_base, R);
    for (int i = 0; i < 3; ++i) {
        m.r_inertial[i] += h * (R[i][0] * v0[0] + R[i][1] * v0[1] + R[i][2] * v0[2]);
    }
    quat_turn(m.q_base, w0, h);
    for (int k = 0; k < n; ++k) {
        m.theta[k] += h * td[k];
    }
    return m;
}

/* [v_p; w] by central differences of the pose along a direction */
TU_UNUSED static void pose_rate(const msd_model *m, const msd_state *s, int body,
                                const double pt[3], const double *td, const double v0[3],
                                const double w0[3], double out[6])
{
    const double h = 1e-5;
    const msd_state a = moved(s, m->n, td, v0, w0, h), b = moved(s, m->n, td, v0, w0, -h);
    double ra[3], rb[3], Ra[3][3], Rb[3][3], R[3][3];
    CHECK_STATUS(msd_point_pose(m, &a, body, pt, ra, Ra), MSD_OK);
    CHECK_STATUS(msd_point_pose(m, &b, body, pt, rb, Rb), MSD_OK);
    CHECK_STATUS(msd_point_pose(m, s, body, pt, NULL, R), MSD_OK);
    double W[3][3];
    for (int i = 0; i < 3; ++i) {
        out[i] = (ra[i] - rb[i]) / (2.0 * h);
        for (int j = 0; j < 3; ++j) {
            double x = 0.0;
            for (int l = 0; l < 3; ++l) {
                x += (Ra[i][l] - Rb[i][l]) / (2.0 * h) * R[j][l];
            }
            W[i][j] = x;
        }
    }
    out[3] = 0.5 * (W[2][1] - W[1][2]);
    out[4] = 0.5 * (W[0][2] - W[2][0]);
    out[5] = 0.5 * (W[1][0] - W[0][1]);
}

TU_UNUSED static void random_point(tu_rng *r, double pt[3])
{
    for (int i = 0; i < 3; ++i) {
        pt[i] = tu_uniform(r, -1.0, 1.0);
    }
}

#endif /* MSD_TEST_DYNAMICS_H */
