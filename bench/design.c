/* design.c - cost of the control-design functions (msd_robotics.h): msd_linearize (A, B),
 * msd_second_order_form and msd_second_order_eigenvalues, on random chains N = 1, 2, 4, 8, 16
 * at rest (a steady motion), and msd_step_jacobians (RK4, fixed-step RK45; dt 0.01 s) with
 * their ratios to msd_linearize measured in the same run, and the second-order form again
 * with a joint spring-damper as the load callback (its part differenced), with the joint
 * controller (its torque law's partials), and with Earth's gravity (point mass and J2, the
 * chain 7000 km from the centre) without and with its tangent (msd_gravity_load_tangent).
 * Median of 21 calls each, microseconds. */
#define _POSIX_C_SOURCE 199309L
#include "bench_util.h"
#include "msd_control.h"
#include "msd_gravity.h"
#include "msd_robotics.h"
#include "test_models.h"

#include <stdio.h>
#include <stdlib.h>

#define REPS 21

static double A[MSD_LIN_MAX_X * MSD_LIN_MAX_X], B[MSD_LIN_MAX_X * MSD_LIN_MAX_U];
static msd_step_jacobian_work jw;

#define TIMED 9

/* a joint spring-damper as a load callback (the form's callback path: its part differenced) */
static int pd_callback(const msd_model *model, const msd_state *state, const msd_rates *rates,
                       const double *Ja, msd_loads *loads, void *user)
{
    (void)Ja;
    (void)model;
    const int n = *(const int *)user;
    for (int k = 0; k < n; ++k) {
        loads->u[k] -= 20.0 * state->theta[k] + 2.0 * rates->thetadot[k];
    }
    return 0;
}

int main(void)
{
    static msd_model m;
    static msd_state s;
    static msd_second_order so;
    tu_rng r = {2026};
    const msd_step_options rk4 = msd_step_options_default();
    msd_step_options rk45 = rk4;
    rk45.method = MSD_RK45;
    printf("N,linearize_us,second_order_form_us,second_order_eigenvalues_us,"
           "step_jacobians_rk4_us,step_jacobians_rk45_us,rk4_over_linearize,"
           "rk45_over_linearize,second_order_form_callback_us,second_order_form_controller_us,"
           "second_order_form_gravity_us,second_order_form_gravity_tangent_us\n");
    for (int n = 1; n <= 16; n *= 2) {
        if (!tu_random_system(&r, n, TU_AXES_RANDOM, 0.0, &m, &s)) {
            fprintf(stderr, "model N = %d failed\n", n);
            return 1;
        }
        double t[TIMED][REPS];
        for (int rep = 0; rep < REPS; ++rep) {
            double re[MSD_EIG_MAX], im[MSD_EIG_MAX];
            double t0 = now_ns();
            msd_status st = msd_linearize(&m, &s, NULL, A, B, NULL);
            double t1 = now_ns();
            if (st == MSD_OK) {
                st = msd_second_order_form(&m, &s, NULL, &so);
            }
            double t2 = now_ns();
            if (st == MSD_OK) {
                st = msd_second_order_eigenvalues(&so, re, im);
            }
            double t3 = now_ns();
            if (st == MSD_OK) {
                st = msd_step_jacobians(&m, &s, NULL, 0.01, &rk4, MSD_LINEARIZE_AUTO, &jw, A, B,
                                        NULL);
            }
            double t4 = now_ns();
            if (st == MSD_OK) {
                st = msd_step_jacobians(&m, &s, NULL, 0.01, &rk45, MSD_LINEARIZE_AUTO, &jw, A, B,
                                        NULL);
            }
            double t5 = now_ns();
            msd_loads pd;
            msd_loads_zero(&pd);
            pd.callback = pd_callback;
            pd.user = &n;
            if (st == MSD_OK) {
                st = msd_second_order_form(&m, &s, &pd, &so);
            }
            double t6 = now_ns();
            static msd_control ctl;
            msd_loads cl;
            msd_loads_zero(&cl);
            cl.callback = msd_control_load_callback;
            cl.user = &ctl;
            if (st == MSD_OK) {
                st = msd_control_init(&ctl, &m, &s);
            }
            if (st == MSD_OK) {
                st = msd_control_set_natural(&ctl, MSD_CONTROL_ALL, 0.6, 0.7);
            }
            double t7 = now_ns();
            if (st == MSD_OK) {
                st = msd_second_order_form(&m, &s, &cl, &so);
            }
            double t8 = now_ns();
            msd_gravity g;
            msd_gravity_earth(&g);
            g.use_j2 = 1;
            msd_state sg = s;
            sg.r_inertial[0] += 7.0e6;
            msd_loads gl;
            msd_loads_zero(&gl);
            gl.callback = msd_gravity_load_callback;
            gl.user = &g;
            if (st == MSD_OK) {
                st = msd_second_order_form(&m, &sg, &gl, &so);
            }
            double t9 = now_ns();
            gl.tangent = msd_gravity_load_tangent;
            if (st == MSD_OK) {
                st = msd_second_order_form(&m, &sg, &gl, &so);
            }
            double t10 = now_ns();
            if (st != MSD_OK) {
                fprintf(stderr, "N = %d: %s\n", n, msd_status_str(st));
                return 1;
            }
            t[0][rep] = (t1 - t0) * 1e-3;
            t[1][rep] = (t2 - t1) * 1e-3;
            t[2][rep] = (t3 - t2) * 1e-3;
            t[3][rep] = (t4 - t3) * 1e-3;
            t[4][rep] = (t5 - t4) * 1e-3;
            t[5][rep] = (t6 - t5) * 1e-3;
            t[6][rep] = (t8 - t7) * 1e-3;
            t[7][rep] = (t9 - t8) * 1e-3;
            t[8][rep] = (t10 - t9) * 1e-3;
        }
        for (int k = 0; k < TIMED; ++k) {
            qsort(t[k], REPS, sizeof(double), cmp_double);
        }
        const double lin = t[0][REPS / 2];
        printf("%d,%.1f,%.1f,%.1f,%.1f,%.1f,%.2f,%.2f,%.1f,%.1f,%.1f,%.1f\n", n, lin,
               t[1][REPS / 2], t[2][REPS / 2], t[3][REPS / 2], t[4][REPS / 2],
               t[3][REPS / 2] / lin, t[4][REPS / 2] / lin, t[5][REPS / 2], t[6][REPS / 2],
               t[7][REPS / 2], t[8][REPS / 2]);
    }
    return 0;
}
