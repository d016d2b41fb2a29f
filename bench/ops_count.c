/* ops_count.c - exact floating-point operation counts of one derivative evaluation, counted by
 * an instrumented build of the library's own sources (msd_counted: compiled with the gcc plugin
 * of bench/ops, which counts every floating-point operation the source executes), for every N,
 * beside the paper's Table 3. Square roots, negations, comparisons and libm calls (sin and cos:
 * one of each per joint, which gcc computes as one sincos) are listed in the CSV.
 * The ctest ops_count_build_computes_same_bits checks that the instrumented build computes the
 * same bits as the library. */
#include "msd.h"
#include "msd_count.h"
#include "test_models.h"

#include <stdio.h>
#include <string.h>

typedef msd_counts counts;

/* Operations of one msd_derivatives() call with the given rate method and loads. */
static int count_one(msd_model *m, const msd_state *s, const msd_loads *ld, int method,
                     counts *c)
{
    static msd_state d;
    static msd_work w;
    msd_model_set_rates_method(m, (msd_rates_method)method);
    msd_counts_reset();
    if (msd_derivatives(m, s, ld, &w, &d) != MSD_OK) {
        return 0;
    }
    *c = msd_counts_read();
    return 1;
}

int main(int argc, char **argv)
{
    const int csv = argc > 1 && strcmp(argv[1], "--csv") == 0;
    if (csv) {
        printf("n,axes,method,loads,mul,add,div,sqrt,neg,cmp,libm\n");
    } else {
        printf("Operations per msd_derivatives() call, counted by an instrumented build of src/\n"
               "(mul / add; add includes subtractions; sin and cos: one each per joint).\n"
               "Joint torques only, and with a force at a point of the last link (+tip force).\n\n");
        printf("  N  axes    | Cholesky       +tip force     | articulated    +tip force     "
               "| div sqrt libm | paper Table 3\n");
    }
    for (int n = 0; n <= MSD_MAX_LINKS; ++n) {
        for (int axes = 0; axes < 2; ++axes) {
            tu_rng r = {(uint64_t)(1000 + 37 * n + axes)};
            static msd_model m;
            static msd_state s;
            const int kind = axes == 0 ? TU_AXES_RANDOM : TU_AXES_ALIGNED;
            if (!tu_random_system(&r, n, kind, 0.3, &m, &s)) {
                fprintf(stderr, "ops_count: cannot build n = %d\n", n);
                return 1;
            }
            msd_loads torques, tip;
            msd_loads_zero(&torques);
            for (int k = 0; k < n; ++k) {
                torques.u[k] = 0.1 * (k + 1);
            }
            tip = torques;
            const double p[3] = {0.1, 0.0, 0.2}, f[3] = {1.0, 2.0, -1.0};
            msd_loads_add_force(&tip, &m, n, p, f);
            counts c[2][2];
            for (int method = 0; method < 2; ++method) {
                for (int loaded = 0; loaded < 2; ++loaded) {
                    if (!count_one(&m, &s, loaded ? &tip : &torques,
                                   method == 0 ? MSD_RATES_CHOLESKY : MSD_RATES_ARTICULATED,
                                   &c[method][loaded])) {
                        fprintf(stderr, "ops_count: evaluation failed n = %d\n", n);
                        return 1;
                    }
                    if (csv) {
                        const counts *x = &c[method][loaded];
                        printf("%d,%s,%s,%s,%llu,%llu,%llu,%llu,%llu,%llu,%llu\n", n,
                               axes ? "aligned" : "random", method ? "articulated" : "cholesky",
                               loaded ? "torques+tip_force" : "torques", x->mul, x->add, x->div,
                               x->sqrt, x->neg, x->cmp, x->libm);
                    }
                }
            }
            if (csv) {
                continue;
            }
            const char *paper = "";
            if (n == 5 && axes == 0) {
                paper = "6 bodies / 5 links: 1461 / 1153";
            } else if (n == 6 && axes == 0) {
                paper = "7 bodies / 6 links: 1854 / 1464";
            } else if (n == 6 && axes == 1) {
                paper = "(Walker-Orin 3, fixed base: 1627 / 1255)";
            }
            printf("%3d  %-7s | %5llu / %5llu  %5llu / %5llu  | %5llu / %5llu  %5llu / %5llu  "
                   "| %3llu %4llu %4llu | %s\n",
                   n, axes ? "aligned" : "random", c[0][0].mul, c[0][0].add, c[0][1].mul,
                   c[0][1].add, c[1][0].mul, c[1][0].add, c[1][1].mul, c[1][1].add, c[0][0].div,
                   c[0][0].sqrt, c[0][0].libm, paper);
        }
    }
    return 0;
}
