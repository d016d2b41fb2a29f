/* ops_count.c - exact floating-point operation counts of one derivative evaluation, counted by
 * an instrumented build of the library's own sources (msd_counted: compiled with the gcc plugin
 * of bench/ops, which counts every floating-point operation the source executes), for every N,
 * beside the paper's Table 3. Square roots, negations, comparisons and libm calls (sin and cos:
 * one of each per joint, which gcc computes as one sincos) are listed in the CSV.
 * Then the same for trees (bench/tree_models.h: 6 and 7 bodies, and the two 16-body trees with
 * revolute and prismatic joints and a massless gimbal frame); --trees prints only those (with
 * --csv, as CSV). The ctest ops_count_build_computes_same_bits checks that the instrumented
 * build computes the same bits as the library.
 *   msd_ops [--csv] [--trees] */
#include "msd.h"
#include "msd_count.h"
#include "test_models.h"
#include "tree_models.h"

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

/* The four counts (Cholesky, articulated; joint torques, + a force at a point of the deepest
 * body) of one model. */
static int count_model(msd_model *m, const msd_state *s, int tip_body, counts c[2][2])
{
    msd_loads torques, tip;
    msd_loads_zero(&torques);
    for (int k = 0; k < m->n; ++k) {
        torques.u[k] = 0.1 * (k + 1);
    }
    tip = torques;
    const double p[3] = {0.1, 0.0, 0.2}, f[3] = {1.0, 2.0, -1.0};
    msd_loads_add_force(&tip, m, tip_body, p, f);
    for (int method = 0; method < 2; ++method) {
        for (int loaded = 0; loaded < 2; ++loaded) {
            if (!count_one(m, s, loaded ? &tip : &torques,
                           method == 0 ? MSD_RATES_CHOLESKY : MSD_RATES_ARTICULATED,
                           &c[method][loaded])) {
                return 0;
            }
        }
    }
    return 1;
}

/* The tree table: each tree of bench/tree_models.h, random and aligned axes. */
static int tree_counts(int csv)
{
    const bt_tree *trees[] = {&BT_TREE6, &BT_TREE7,
#if MSD_MAX_LINKS >= 15
                              &BT_TREE3, &BT_SPACECRAFT
#endif
    };
    const int count = (int)(sizeof(trees) / sizeof(trees[0]));
    if (csv) {
        printf("tree,bodies,depth,prismatic,axes,method,loads,mul,add,div,sqrt,neg,cmp,libm\n");
    } else {
        printf("\nTrees (bench/tree_models.h; +tip force: a force at a point of the deepest body):\n"
               "  tree        bodies depth P | axes    | Cholesky       +tip force     | "
               "articulated    +tip force     | div sqrt libm\n");
    }
    for (int t = 0; t < count; ++t) {
        const bt_tree *tr = trees[t];
        int prismatic = 0, deepest = 1, depth[MSD_MAX_LINKS + 1] = {0};
        for (int k = 1; k <= tr->n; ++k) {
            prismatic += tr->type[k - 1] == BT_P;
            depth[k] = depth[tr->parent[k - 1]] + 1;
            deepest = depth[k] > depth[deepest] ? k : deepest;
        }
        for (int axes = 0; axes < 2; ++axes) {
            tu_rng r = {(uint64_t)(7000 + 101 * t + axes)};
            static msd_model m;
            static msd_state s;
            counts c[2][2];
            if (!bt_random_system(&r, tr, axes == 0 ? TU_AXES_RANDOM : TU_AXES_ALIGNED, 0.3, &m,
                                  &s) ||
                !count_model(&m, &s, deepest, c)) {
                fprintf(stderr, "ops_count: cannot count the %s tree\n", tr->name);
                return 1;
            }
            const char *name = axes ? "aligned" : "random";
            if (csv) {
                for (int method = 0; method < 2; ++method) {
                    for (int loaded = 0; loaded < 2; ++loaded) {
                        const counts *x = &c[method][loaded];
                        printf("%s,%d,%d,%d,%s,%s,%s,%llu,%llu,%llu,%llu,%llu,%llu,%llu\n",
                               tr->name, tr->n + 1, bt_depth(tr), prismatic, name,
                               method ? "articulated" : "cholesky",
                               loaded ? "torques+tip_force" : "torques", x->mul, x->add, x->div,
                               x->sqrt, x->neg, x->cmp, x->libm);
                    }
                }
                continue;
            }
            printf("  %-11s %6d %5d %d | %-7s | %5llu / %5llu  %5llu / %5llu  | %5llu / %5llu  "
                   "%5llu / %5llu  | %3llu %4llu %4llu\n",
                   tr->name, tr->n + 1, bt_depth(tr), prismatic, name, c[0][0].mul, c[0][0].add,
                   c[0][1].mul, c[0][1].add, c[1][0].mul, c[1][0].add, c[1][1].mul, c[1][1].add,
                   c[0][0].div, c[0][0].sqrt, c[0][0].libm);
        }
    }
    return 0;
}

int main(int argc, char **argv)
{
    int csv = 0, trees_only = 0;
    for (int i = 1; i < argc; ++i) {
        if (strcmp(argv[i], "--csv") == 0) {
            csv = 1;
        } else if (strcmp(argv[i], "--trees") == 0) {
            trees_only = 1;
        } else {
            fprintf(stderr, "usage: msd_ops [--csv] [--trees]\n");
            return 2;
        }
    }
    if (trees_only) {
        return tree_counts(csv);
    }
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
    return csv ? 0 : tree_counts(0);
}
