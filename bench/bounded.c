/* bounded.c - the cost of msd_step() is bounded: median, p99.9 and worst nanoseconds per call
 * over many steps (default 10^6) for N = 6 and 13: RK4, RK45 without sub-stepping, adaptive RK45
 * within its cap, and adaptive RK45 forced to its cap. Also the evaluations per call, whose
 * maximum is 1 + 6 max_substeps by construction. Worst cases include the machine's own
 * interruptions; the evaluation count is the deterministic bound. Never run by ctest.
 *   msd_bounded [--steps S]
 */
#define _POSIX_C_SOURCE 199309L
#include "msd.h"
#include "test_models.h"
#include "bench_util.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int main(int argc, char **argv)
{
    long steps = 1000000;
    for (int i = 1; i < argc; ++i) {
        if (strcmp(argv[i], "--steps") == 0 && i + 1 < argc) {
            steps = atol(argv[++i]);
        } else {
            fprintf(stderr, "usage: msd_bounded [--steps S]\n");
            return 2;
        }
    }
    if (steps < 100) {
        steps = 100;
    }
    double *t = malloc(sizeof(double) * (size_t)steps);
    if (t == NULL) {
        return 1;
    }
    printf("msd_step cost over %ld steps (ns per call) and derivative evaluations per call\n", steps);
    printf("  N  integrator                       median    p99.9    worst   evals(min..max)  cap hit\n");
    const int ns[2] = {6, 13};
    for (int a = 0; a < 2; ++a) {
        for (int mode = 0; mode < 4; ++mode) {
            static msd_model m;
            static msd_state s;
            static msd_work w;
            tu_rng r = {(uint64_t)(99 + ns[a])};
            if (!tu_random_system(&r, ns[a], TU_AXES_RANDOM, 0.3, &m, &s)) {
                return 1;
            }
            msd_loads ld;
            msd_loads_zero(&ld);
            for (int k = 0; k < ns[a]; ++k) {
                ld.u[k] = 0.05 * (k + 1);
            }
            msd_step_options o = msd_step_options_default();
            const char *name = "RK4, dt 1 ms";
            double dt = 1e-3;
            if (mode == 1) {
                o.method = MSD_RK45;
                name = "RK45 fixed, dt 1 ms";
            } else if (mode == 2) {
                o.method = MSD_RK45;
                o.adaptive = 1;
                o.tol = 1e-10;
                o.max_substeps = 16;
                dt = 2e-2;
                name = "RK45 adaptive 1e-10, dt 20 ms";
            } else if (mode == 3) {
                o.method = MSD_RK45;
                o.adaptive = 1;
                o.tol = 1e-14;
                o.max_substeps = 4;
                dt = 5e-2;
                name = "RK45 adaptive 1e-14, cap 4";
            }
            const msd_state s0 = s;
            int emin = 1 << 30, emax = 0;
            long caps = 0;
            for (long i = 0; i < steps; ++i) {
                msd_step_info info;
                const double t0 = now_ns();
                const msd_status st = msd_step(&m, &s, &ld, dt, &o, &w, &info);
                t[i] = now_ns() - t0;
                if (st != MSD_OK) {
                    fprintf(stderr, "msd_bounded: step failed: %s\n", msd_status_str(st));
                    return 1;
                }
                emin = info.evaluations < emin ? info.evaluations : emin;
                emax = info.evaluations > emax ? info.evaluations : emax;
                caps += info.cap_hit;
                if (i % 2000 == 1999) {
                    s = s0; /* stay near the benchmark state */
                }
            }
            qsort(t, (size_t)steps, sizeof(double), cmp_double);
            printf("%3d  %-30s %8.0f %8.0f %8.0f   %5d..%-5d    %ld\n", ns[a], name, t[steps / 2],
                   t[(long)(0.999 * (double)(steps - 1))], t[steps - 1], emin, emax, caps);
            fflush(stdout);
        }
    }
    free(t);
    return 0;
}
