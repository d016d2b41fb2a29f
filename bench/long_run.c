/* long_run.c - 10^7 RK4 steps of a 13-link model with no loads: no NaN or Inf, the attitude
 * quaternion's norm error, and the drift of the inertial momenta and the kinetic energy.
 * Never run by ctest (about a minute); tests/system/test_conservation.c covers shorter runs.
 *   msd_long_run [--steps S] [--dt DT]
 */
#include "msd.h"
#include "test_models.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int main(int argc, char **argv)
{
    long steps = 10000000;
    double dt = 1e-3;
    for (int i = 1; i < argc; ++i) {
        if (strcmp(argv[i], "--steps") == 0 && i + 1 < argc) {
            steps = atol(argv[++i]);
        } else if (strcmp(argv[i], "--dt") == 0 && i + 1 < argc) {
            dt = atof(argv[++i]);
        } else {
            fprintf(stderr, "usage: msd_long_run [--steps S] [--dt DT]\n");
            return 2;
        }
    }
    static msd_model m;
    static msd_state s;
    static msd_work w;
    tu_rng r = {1313};
    if (!tu_random_system(&r, 13, TU_AXES_RANDOM, 0.2, &m, &s)) {
        return 1;
    }
    double p0[3], h0[3], T0;
    msd_momentum_inertial(&m, &s, p0, h0);
    msd_kinetic_energy(&m, &s, &w, &T0);
    double worst_q = 0.0, worst_p = 0.0, worst_h = 0.0, worst_T = 0.0;
    for (long i = 1; i <= steps; ++i) {
        const msd_status st = msd_step(&m, &s, NULL, dt, NULL, &w, NULL);
        if (st != MSD_OK) {
            printf("step %ld: %s\n", i, msd_status_str(st));
            return 1;
        }
        const double *q = s.q_base;
        const double qn = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
        worst_q = fmax(worst_q, fabs(sqrt(qn) - 1.0));
        if (i % 100000 == 0 || i == steps) {
            double p[3], h[3], T;
            msd_momentum_inertial(&m, &s, p, h);
            msd_kinetic_energy(&m, &s, &w, &T);
            for (int k = 0; k < 3; ++k) {
                worst_p = fmax(worst_p, fabs(p[k] - p0[k]));
                worst_h = fmax(worst_h, fabs(h[k] - h0[k]));
            }
            worst_T = fmax(worst_T, fabs(T - T0) / T0);
        }
    }
    printf("13 links, %ld RK4 steps of %g s (%g s simulated), no loads:\n", steps, dt,
           (double)steps * dt);
    printf("  all states finite; max | |q| - 1 | = %.2e\n", worst_q);
    printf("  max drift: linear momentum %.2e N s (|p| = %.3g), angular momentum %.2e N m s "
           "(|h| = %.3g), kinetic energy %.2e relative (T = %.3g J)\n",
           worst_p, sqrt(p0[0] * p0[0] + p0[1] * p0[1] + p0[2] * p0[2]), worst_h,
           sqrt(h0[0] * h0[0] + h0[1] * h0[1] + h0[2] * h0[2]), worst_T, T0);
    return worst_q < 1e-12 ? 0 : 1;
}
