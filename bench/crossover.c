/* crossover.c - Cholesky against the O(N) articulated-body rate recovery: median ns per
 * msd_derivatives() call for each method and their ratio, for chains of N = 1..MSD_MAX_LINKS
 * (this program is built with MSD_MAX_LINKS = 64 to find where O(N) starts to win), or with
 * --trees for trees of b branches from the base, each a chain of L = N / b links (depth L: the
 * star L = 1 .. the chain L = N), and the two 16-body trees of bench/tree_models.h. Same run,
 * interleaved blocks. Never run by ctest.
 *   msd_crossover [--csv] [--calls K] [--axes random|aligned] [--trees]
 */
#define _POSIX_C_SOURCE 199309L
#include "msd.h"
#include "test_models.h"
#include "tree_models.h"
#include "bench_util.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Medians of blocks of 32 calls with each method in turn (a first pass warms up). */
static void measure(msd_model *m, const msd_state *s, const msd_loads *ld, int blocks,
                    double *c, double *a)
{
    static msd_state d;
    static msd_work w;
    double *tc = malloc(sizeof(double) * (size_t)blocks);
    double *ta = malloc(sizeof(double) * (size_t)blocks);
    for (int rep = 0; rep < 2; ++rep) {
        for (int b = 0; b < blocks; ++b) {
            msd_model_set_rates_method(m, MSD_RATES_CHOLESKY);
            double t0 = now_ns();
            for (int i = 0; i < 32; ++i) {
                msd_derivatives(m, s, ld, &w, &d);
            }
            msd_model_set_rates_method(m, MSD_RATES_ARTICULATED);
            double t1 = now_ns();
            for (int i = 0; i < 32; ++i) {
                msd_derivatives(m, s, ld, &w, &d);
            }
            double t2 = now_ns();
            tc[b] = (t1 - t0) / 32;
            ta[b] = (t2 - t1) / 32;
        }
    }
    qsort(tc, (size_t)blocks, sizeof(double), cmp_double);
    qsort(ta, (size_t)blocks, sizeof(double), cmp_double);
    *c = tc[blocks / 2];
    *a = ta[blocks / 2];
    free(tc);
    free(ta);
}

static void joint_loads(int n, msd_loads *ld)
{
    msd_loads_zero(ld);
    for (int k = 0; k < n; ++k) {
        ld->u[k] = 0.1;
    }
}

static int chains(int csv, int blocks, int axes)
{
    static msd_model m;
    static msd_state s;
    printf(csv ? "n,cholesky_ns,articulated_ns,articulated_over_cholesky\n"
               : "  N  cholesky  articulated  artic/chol   (ns per msd_derivatives, medians)\n");
    for (int n = 1; n <= MSD_MAX_LINKS; ++n) {
        tu_rng r = {(uint64_t)(5000 + n)};
        if (!tu_random_system(&r, n, axes, 0.3, &m, &s)) {
            fprintf(stderr, "msd_crossover: cannot build n = %d\n", n);
            return 1;
        }
        msd_loads ld;
        joint_loads(n, &ld);
        double c, a;
        measure(&m, &s, &ld, blocks, &c, &a);
        printf(csv ? "%d,%.1f,%.1f,%.3f\n" : "%3d %9.0f %12.0f %11.3f\n", n, c, a, a / c);
        fflush(stdout);
    }
    return 0;
}

/* Trees of N links in b = N / L branches of depth L, for the N and L below (L dividing N),
 * then the ratio table and, per depth, the smallest N of the grid from which the articulated
 * path is faster. */
static int trees(int csv, int blocks, int axes)
{
    enum { NN = 8, NL = 7 };
    static const int NS[NN] = {4, 8, 12, 16, 24, 32, 48, 64};
    static const int LS[NL] = {1, 2, 4, 8, 16, 32, 64};
    double ratio[NN][NL];
    static msd_model m;
    static msd_state s;
    printf(csv ? "tree,n,branches,depth,cholesky_ns,articulated_ns,articulated_over_cholesky\n"
               : "tree        N  branches depth  cholesky  articulated  artic/chol   (ns per "
                 "msd_derivatives, medians)\n");
    for (int i = 0; i < NN; ++i) {
        for (int j = 0; j < NL; ++j) {
            ratio[i][j] = 0.0;
            const int n = NS[i], len = LS[j];
            bt_tree t;
            if (n > MSD_MAX_LINKS || len > n || n % len != 0 || !bt_branches(n, n / len, &t)) {
                continue;
            }
            tu_rng r = {(uint64_t)(9000 + 97 * n + len)};
            if (!bt_random_system(&r, &t, axes, 0.3, &m, &s)) {
                fprintf(stderr, "msd_crossover: cannot build n = %d, depth %d\n", n, len);
                return 1;
            }
            msd_loads ld;
            joint_loads(n, &ld);
            double c, a;
            measure(&m, &s, &ld, blocks, &c, &a);
            ratio[i][j] = a / c;
            printf(csv ? "branches,%d,%d,%d,%.1f,%.1f,%.3f\n"
                       : "branches %4d %9d %5d %9.0f %12.0f %11.3f\n",
                   n, n / len, len, c, a, a / c);
            fflush(stdout);
        }
    }
#if MSD_MAX_LINKS >= 15
    const bt_tree *named[2] = {&BT_TREE3, &BT_SPACECRAFT};
    for (int i = 0; i < 2; ++i) {
        tu_rng r = {(uint64_t)(7000 + 101 * i + (axes == TU_AXES_RANDOM ? 0 : 1))};
        if (!bt_random_system(&r, named[i], axes, 0.3, &m, &s)) {
            fprintf(stderr, "msd_crossover: cannot build the %s tree\n", named[i]->name);
            return 1;
        }
        msd_loads ld;
        joint_loads(named[i]->n, &ld);
        double c, a;
        measure(&m, &s, &ld, blocks, &c, &a);
        int branches = 0;
        for (int k = 0; k < named[i]->n; ++k) {
            branches += named[i]->parent[k] == 0;
        }
        printf(csv ? "%s,%d,%d,%d,%.1f,%.1f,%.3f\n" : "%-10s %3d %9d %5d %9.0f %12.0f %11.3f\n",
               named[i]->name, named[i]->n, branches, bt_depth(named[i]), c, a, a / c);
    }
#endif
    if (csv) {
        return 0;
    }
    printf("\nartic/chol by N (rows) and depth L = N / branches (columns); < 1: articulated "
           "faster\n     N");
    for (int j = 0; j < NL; ++j) {
        printf("  L=%-3d", LS[j]);
    }
    printf("\n");
    for (int i = 0; i < NN; ++i) {
        printf("%6d", NS[i]);
        for (int j = 0; j < NL; ++j) {
            if (ratio[i][j] > 0.0) {
                printf("  %5.3f", ratio[i][j]);
            } else {
                printf("  %5s", "");
            }
        }
        printf("\n");
    }
    printf("smallest N of the grid from which articulated is faster, by depth:");
    for (int j = 0; j < NL; ++j) {
        int from = 0;
        for (int i = NN - 1; i >= 0; --i) {
            if (ratio[i][j] <= 0.0) {
                continue;
            }
            if (ratio[i][j] >= 1.0) {
                break;
            }
            from = NS[i];
        }
        if (from) {
            printf(" L=%d: %d;", LS[j], from);
        } else {
            printf(" L=%d: none;", LS[j]);
        }
    }
    printf("\n");
    return 0;
}

int main(int argc, char **argv)
{
    int csv = 0, blocks = 100, axes = TU_AXES_RANDOM, tree = 0;
    for (int i = 1; i < argc; ++i) {
        if (strcmp(argv[i], "--csv") == 0) {
            csv = 1;
        } else if (strcmp(argv[i], "--calls") == 0 && i + 1 < argc) {
            blocks = atoi(argv[++i]) / 32;
        } else if (strcmp(argv[i], "--axes") == 0 && i + 1 < argc) {
            ++i;
            axes = strcmp(argv[i], "aligned") == 0 ? TU_AXES_ALIGNED : TU_AXES_RANDOM;
        } else if (strcmp(argv[i], "--trees") == 0) {
            tree = 1;
        } else {
            fprintf(stderr, "usage: msd_crossover [--csv] [--calls K] [--axes random|aligned] "
                            "[--trees]\n");
            return 2;
        }
    }
    if (blocks < 5) {
        blocks = 5;
    }
    return tree ? trees(csv, blocks, axes) : chains(csv, blocks, axes);
}
