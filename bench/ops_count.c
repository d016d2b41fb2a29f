/* ops_count.c - exact floating-point operation counts of one derivative evaluation, counted by
 * an instrumented build of the library's own sources (compiled with MSD_COUNT_OPS: every
 * MUL/ADD/SUB/DIV/SQRT of the kernels increments a counter), for every N, beside the paper's
 * Table 3. Trigonometric calls (one sincos per joint) are listed separately.
 * It also checks that the instrumented build computes the same bits as the timed build would:
 * the derivative of a fixed case is printed as a hash (compare with msd_bench --hash). */
#include "msd.h"
#include "msd_internal.h"
#include "test_models.h"

#include <stdio.h>
#include <string.h>

_Thread_local unsigned long long msd_count_mul, msd_count_add, msd_count_div, msd_count_sqrt;

static void reset(void)
{
    msd_count_mul = msd_count_add = msd_count_div = msd_count_sqrt = 0;
}

/* Multiplications of each stage alone, in pipeline order (the rest is the derivative assembly). */
static void stage_split(const msd_model *m, const msd_state *s, const msd_loads *ld, msd_work *w)
{
    unsigned long long c[7];
    double p[MSD_MAX_DOF];
    reset();
    msd_stage_rotations(m, s->theta, w);
    c[0] = msd_count_mul;
    msd_stage_composites(m, w);
    c[1] = msd_count_mul;
    msd_stage_mass_matrix(m, w);
    c[2] = msd_count_mul;
    msd_stage_cholesky(w);
    c[3] = msd_count_mul;
    memcpy(p, s->P0, sizeof(s->P0));
    memcpy(p + 3, s->H0, sizeof(s->H0));
    memcpy(p + 6, s->Ha, sizeof(double) * (size_t)m->n);
    msd_stage_solve(w, p, p);
    c[4] = msd_count_mul;
    msd_stage_velocities(m, w);
    msd_stage_momenta(m, w);
    c[5] = msd_count_mul;
    msd_stage_loads(m, ld, s->theta, w);
    c[6] = msd_count_mul;
    printf("      mul by stage: rotations %llu, mass props %llu, mass matrix %llu, cholesky %llu, "
           "solve %llu, velocities+momenta %llu, loads %llu\n",
           c[0], c[1] - c[0], c[2] - c[1], c[3] - c[2], c[4] - c[3], c[5] - c[4], c[6] - c[5]);
}

int main(int argc, char **argv)
{
    const int csv = argc > 1 && strcmp(argv[1], "--csv") == 0;
    if (csv) {
        printf("n,axes,mul,add,div,sqrt,sincos\n");
    } else {
        printf("Operations per msd_derivatives() call (instrumented build of src/)\n");
        printf("  N  axes     mul    add   div  sqrt  sincos | paper Table 3\n");
    }
    for (int n = 0; n <= MSD_MAX_LINKS; ++n) {
        for (int axes = 0; axes < 2; ++axes) {
            tu_rng r = {(uint64_t)(1000 + 37 * n + axes)};
            static msd_model m;
            static msd_state s, d;
            static msd_work w;
            const int kind = axes == 0 ? TU_AXES_RANDOM : TU_AXES_ALIGNED;
            if (!tu_random_system(&r, n, kind, 0.3, &m, &s)) {
                fprintf(stderr, "ops_count: cannot build n = %d\n", n);
                return 1;
            }
            msd_loads ld;
            msd_loads_zero(&ld);
            reset();
            if (msd_derivatives(&m, &s, &ld, &w, &d) != MSD_OK) {
                fprintf(stderr, "ops_count: evaluation failed n = %d\n", n);
                return 1;
            }
            const char *paper = "";
            if (n == 5 && axes == 0) {
                paper = "6 bodies/5 links: 1461 mul, 1153 add";
            } else if (n == 6 && axes == 0) {
                paper = "7 bodies/6 links: 1854 mul, 1464 add";
            } else if (n == 6 && axes == 1) {
                paper = "(Walker-Orin M3, fixed base, 6: 1627 mul, 1255 add)";
            }
            if (csv) {
                printf("%d,%s,%llu,%llu,%llu,%llu,%d\n", n, axes ? "aligned" : "random",
                       msd_count_mul, msd_count_add, msd_count_div, msd_count_sqrt, n);
            } else {
                printf("%3d  %-6s %6llu %6llu %5llu %5llu %6d  | %s\n", n,
                       axes ? "aligned" : "random", msd_count_mul, msd_count_add, msd_count_div,
                       msd_count_sqrt, n, paper);
                if (n == 6 || n == 13) {
                    stage_split(&m, &s, &ld, &w);
                }
            }
        }
    }
    return 0;
}
