/* crossover.c - Cholesky against the O(N) articulated-body rate recovery: median ns per
 * msd_derivatives() call for each method and their ratio, for N = 1..MSD_MAX_LINKS (this
 * program is built with MSD_MAX_LINKS = 64 to find where O(N) starts to win). Same run,
 * interleaved blocks. Never run by ctest.
 *   msd_crossover [--csv] [--calls K] [--axes random|aligned]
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
    int csv = 0, blocks = 100, axes = TU_AXES_RANDOM;
    for (int i = 1; i < argc; ++i) {
        if (strcmp(argv[i], "--csv") == 0) {
            csv = 1;
        } else if (strcmp(argv[i], "--calls") == 0 && i + 1 < argc) {
            blocks = atoi(argv[++i]) / 32;
        } else if (strcmp(argv[i], "--axes") == 0 && i + 1 < argc) {
            ++i;
            axes = strcmp(argv[i], "aligned") == 0 ? TU_AXES_ALIGNED : TU_AXES_RANDOM;
        } else {
            fprintf(stderr, "usage: msd_crossover [--csv] [--calls K] [--axes random|aligned]\n");
            return 2;
        }
    }
    if (blocks < 5) {
        blocks = 5;
    }
    static msd_model m;
    static msd_state s, d;
    static msd_work w;
    double *tc = malloc(sizeof(double) * (size_t)blocks);
    double *ta = malloc(sizeof(double) * (size_t)blocks);
    printf(csv ? "n,cholesky_ns,articulated_ns,articulated_over_cholesky\n"
               : "  N  cholesky  articulated  artic/chol   (ns per msd_derivatives, medians)\n");
    for (int n = 1; n <= MSD_MAX_LINKS; ++n) {
        tu_rng r = {(uint64_t)(5000 + n)};
        if (!tu_random_system(&r, n, axes, 0.3, &m, &s)) {
            fprintf(stderr, "msd_crossover: cannot build n = %d\n", n);
            return 1;
        }
        msd_loads ld;
        msd_loads_zero(&ld);
        for (int k = 0; k < n; ++k) {
            ld.u[k] = 0.1;
        }
        for (int rep = 0; rep < 2; ++rep) { /* the first pass warms up */
            for (int b = 0; b < blocks; ++b) {
                msd_model_set_rates_method(&m, MSD_RATES_CHOLESKY);
                double t0 = now_ns();
                for (int i = 0; i < 32; ++i) {
                    msd_derivatives(&m, &s, &ld, &w, &d);
                }
                msd_model_set_rates_method(&m, MSD_RATES_ARTICULATED);
                double t1 = now_ns();
                for (int i = 0; i < 32; ++i) {
                    msd_derivatives(&m, &s, &ld, &w, &d);
                }
                double t2 = now_ns();
                tc[b] = (t1 - t0) / 32;
                ta[b] = (t2 - t1) / 32;
            }
        }
        qsort(tc, (size_t)blocks, sizeof(double), cmp_double);
        qsort(ta, (size_t)blocks, sizeof(double), cmp_double);
        const double c = tc[blocks / 2], a = ta[blocks / 2];
        printf(csv ? "%d,%.1f,%.1f,%.3f\n" : "%3d %9.0f %12.0f %11.3f\n", n, c, a, a / c);
        fflush(stdout);
    }
    free(tc);
    free(ta);
    return 0;
}
