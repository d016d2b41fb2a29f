/* bench.c - cost of one derivative evaluation and of one msd_step, for N = 1..MSD_MAX_LINKS,
 * random chains and chains with coordinate-axis joints: median and p99 nanoseconds per call,
 * and the split between the stages of an evaluation. Never run by ctest (timing is noisy on
 * shared machines: read medians, and ratios measured in one run).
 *
 * With --trees, the same for the two 16-body trees of bench/tree_models.h (the force at the
 * deepest body). With --condition, the cost of msd_mass_matrix_condition (both outputs) against
 * msd_derivatives on the same model, in alternating blocks, N = nmin..nmax.
 *
 *   msd_bench [--csv] [--calls K] [--nmin A] [--nmax B] [--trees | --condition]
 */
#define _POSIX_C_SOURCE 199309L
#include "msd.h"
#include "msd_internal.h"
#include "test_models.h"
#include "tree_models.h"
#include "bench_util.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct stats {
    double median, p99;
} stats;

/* Median and 99th percentile of per-call times; each sample times a batch of `batch` calls
 * (batches keep the clock's own cost, ~20 ns, out of the figure). */
static stats summarise(double *t, int count)
{
    qsort(t, (size_t)count, sizeof(double), cmp_double);
    stats s;
    s.median = t[count / 2];
    s.p99 = t[(int)(0.99 * (count - 1))];
    return s;
}

enum { BATCH = 8 };

typedef struct sys {
    msd_model m;
    msd_state s;
    msd_loads ld;
    msd_work w;
} sys;

static void make_system(int n, int axes, sys *x)
{
    tu_rng r = {(uint64_t)(1000 + 37 * n + axes)};
    if (!tu_random_system(&r, n, axes, 0.3, &x->m, &x->s)) {
        fprintf(stderr, "bench: could not build a model with n = %d\n", n);
        exit(1);
    }
    msd_loads_zero(&x->ld);
    for (int k = 0; k < n; ++k) {
        x->ld.u[k] = 0.1 * (k + 1);
    }
    const double p[3] = {0.1, 0.0, 0.2}, f[3] = {1.0, 2.0, -1.0};
    msd_loads_add_force(&x->ld, &x->m, n, p, f);
}

/* A tree system of bench/tree_models.h: joint torques and a force at the deepest body. */
static void make_tree(const bt_tree *t, int axes, int seed, sys *x)
{
    tu_rng r = {(uint64_t)seed};
    if (!bt_random_system(&r, t, axes, 0.3, &x->m, &x->s)) {
        fprintf(stderr, "bench: could not build the %s tree\n", t->name);
        exit(1);
    }
    msd_loads_zero(&x->ld);
    int deepest = 1, depth[MSD_MAX_LINKS + 1] = {0};
    for (int k = 1; k <= t->n; ++k) {
        x->ld.u[k - 1] = 0.1 * k;
        depth[k] = depth[t->parent[k - 1]] + 1;
        deepest = depth[k] > depth[deepest] ? k : deepest;
    }
    const double p[3] = {0.1, 0.0, 0.2}, f[3] = {1.0, 2.0, -1.0};
    msd_loads_add_force(&x->ld, &x->m, deepest, p, f);
}

static volatile double sink;

static stats time_derivatives(sys *x, int samples)
{
    double *t = malloc(sizeof(double) * (size_t)samples);
    msd_state d;
    for (int i = 0; i < samples; ++i) {
        const double t0 = now_ns();
        for (int b = 0; b < BATCH; ++b) {
            msd_derivatives(&x->m, &x->s, &x->ld, &x->w, &d);
        }
        t[i] = (now_ns() - t0) / BATCH;
        sink = d.P0[0];
    }
    stats s = summarise(t, samples);
    free(t);
    return s;
}

static stats time_step(sys *x, int samples, const msd_step_options *o)
{
    double *t = malloc(sizeof(double) * (size_t)samples);
    const msd_state s0 = x->s;
    for (int i = 0; i < samples; ++i) {
        const double t0 = now_ns();
        for (int b = 0; b < BATCH; ++b) {
            msd_step(&x->m, &x->s, &x->ld, 1e-3, o, &x->w, NULL);
        }
        t[i] = (now_ns() - t0) / BATCH;
        if (i % 500 == 499) {
            x->s = s0; /* stay near the benchmark state */
        }
    }
    x->s = s0;
    stats s = summarise(t, samples);
    free(t);
    return s;
}

static stats time_condition(sys *x, int samples)
{
    double *t = malloc(sizeof(double) * (size_t)samples);
    double ks = 0.0, k = 0.0;
    for (int i = 0; i < samples; ++i) {
        const double t0 = now_ns();
        for (int b = 0; b < BATCH; ++b) {
            msd_mass_matrix_condition(&x->m, &x->s, &x->w, &ks, &k);
        }
        t[i] = (now_ns() - t0) / BATCH;
        sink = ks + k;
    }
    stats s = summarise(t, samples);
    free(t);
    return s;
}

/* Stage split: each stage timed alone (median of batches), in pipeline order. */
enum { ST_ROT, ST_MASSPROP, ST_MATRIX, ST_CHOL, ST_SOLVE, ST_MOMENTA, ST_LOADS, ST_ARTIC, ST_COUNT };
static const char *STAGE_NAMES[ST_COUNT] = {"rotations", "mass_props", "mass_matrix", "cholesky",
                                            "solve",     "vel_mom",    "loads",       "articulated"};

static void time_stages(sys *x, int samples, double out[ST_COUNT])
{
    double *t = malloc(sizeof(double) * (size_t)samples);
    msd_work *w = &x->w;
    msd_state d;
    msd_derivatives(&x->m, &x->s, &x->ld, w, &d); /* fill the workspace */
    double p[MSD_MAX_DOF];
    for (int st = 0; st < ST_COUNT; ++st) {
        for (int i = 0; i < samples; ++i) {
            const double t0 = now_ns();
            for (int b = 0; b < BATCH; ++b) {
                switch (st) {
                case ST_ROT: msd_stage_rotations(&x->m, x->s.theta, w); break;
                case ST_MASSPROP: msd_stage_composites(&x->m, w); break;
                case ST_MATRIX: msd_stage_mass_matrix(&x->m, w); break;
                case ST_CHOL: msd_stage_cholesky(&x->m, w); break;
                case ST_SOLVE:
                    v3_copy(&p[0], x->s.P0);
                    v3_copy(&p[3], x->s.H0);
                    memcpy(&p[6], x->s.Ha, sizeof(double) * (size_t)x->m.n);
                    msd_stage_solve(&x->m, w, p, p);
                    break;
                case ST_MOMENTA:
                    msd_stage_velocities_from(&x->m, w->rates.v_base, w);
                    msd_stage_momenta(&x->m, w);
                    break;
                case ST_LOADS: /* the loads pass (the derivative assembly is the remainder) */
                    msd_stage_loads(&x->m, &x->ld, x->s.theta, w);
                    break;
                default: /* the O(N) path: rates and velocities in one (replaces mass_props
                          * .. solve and the velocities) */
                    v3_copy(&p[0], x->s.P0);
                    v3_copy(&p[3], x->s.H0);
                    memcpy(&p[6], x->s.Ha, sizeof(double) * (size_t)x->m.n);
                    msd_stage_articulated(&x->m, p, w);
                    msd_stage_rates_articulated(&x->m, p, w);
                    break;
                }
            }
            t[i] = (now_ns() - t0) / BATCH;
        }
        out[st] = summarise(t, samples).median;
    }
    free(t);
    sink = d.P0[0];
}

int main(int argc, char **argv)
{
    int csv = 0, samples = 4000, nmin = 1, nmax = MSD_MAX_LINKS, trees = 0, condition = 0;
    for (int i = 1; i < argc; ++i) {
        if (strcmp(argv[i], "--csv") == 0) {
            csv = 1;
        } else if (strcmp(argv[i], "--calls") == 0 && i + 1 < argc) {
            samples = atoi(argv[++i]) / BATCH;
        } else if (strcmp(argv[i], "--nmin") == 0 && i + 1 < argc) {
            nmin = atoi(argv[++i]);
        } else if (strcmp(argv[i], "--nmax") == 0 && i + 1 < argc) {
            nmax = atoi(argv[++i]);
        } else if (strcmp(argv[i], "--condition") == 0) {
            condition = 1;
        } else if (strcmp(argv[i], "--trees") == 0) {
            trees = 1;
        } else {
            fprintf(stderr, "usage: msd_bench [--csv] [--calls K] [--nmin A] [--nmax B] [--trees | "
                            "--condition]\n");
            return 2;
        }
    }
    if (samples < 10 || nmin < 0 || nmax > MSD_MAX_LINKS || nmin > nmax) {
        fprintf(stderr, "msd_bench: bad arguments\n");
        return 2;
    }
    if (condition) {
        static sys c;
        printf(csv ? "n,axes,deriv_med_ns,condition_med_ns,ratio\n"
                   : "msd_mass_matrix_condition (both outputs) against msd_derivatives, median ns "
                     "per call, alternating blocks of %d calls\n%3s %-7s %11s %11s %7s\n",
               samples * BATCH / 8, "N", "axes", "derivatives", "condition", "ratio");
        for (int n = nmin; n <= nmax; ++n) {
            for (int axes = 0; axes < 2; ++axes) {
                make_system(n, axes == 0 ? TU_AXES_RANDOM : TU_AXES_ALIGNED, &c);
                double dm[8], cm[8];
                for (int r = 0; r < 8; ++r) {
                    dm[r] = time_derivatives(&c, samples / 8).median;
                    cm[r] = time_condition(&c, samples / 8).median;
                }
                qsort(dm, 8, sizeof(double), cmp_double);
                qsort(cm, 8, sizeof(double), cmp_double);
                const double d = 0.5 * (dm[3] + dm[4]), k = 0.5 * (cm[3] + cm[4]);
                printf(csv ? "%d,%s,%.1f,%.1f,%.2f\n" : "%3d %-7s %11.0f %11.0f %7.2f\n", n,
                       axes == 0 ? "random" : "aligned", d, k, k / d);
            }
        }
        return 0;
    }
    msd_step_options rk45 = msd_step_options_default();
    rk45.method = MSD_RK45;
    if (csv) {
        printf("n,axes,deriv_med_ns,deriv_p99_ns,rk4_med_ns,rk4_p99_ns,rk45_med_ns,rk45_p99_ns,"
               "rk4_over_deriv");
        for (int s = 0; s < ST_COUNT; ++s) {
            printf(",%s_ns", STAGE_NAMES[s]);
        }
        printf("\n");
    } else {
        printf("msd_bench: ns per call (median / p99), %d calls each, MSD_MAX_LINKS = %d;\n"
               "derivatives and steps use the default rate method (Cholesky below N = %d,\n"
               "articulated from it); the stage split times each stage alone\n",
               samples * BATCH, MSD_MAX_LINKS, MSD_ARTICULATED_FROM_N);
        printf("%3s %-6s %15s %15s %15s %7s | stage medians (ns):", "N", "axes", "derivatives",
               "step RK4", "step RK45", "RK4/d");
        for (int s = 0; s < ST_COUNT; ++s) {
            printf(" %s", STAGE_NAMES[s]);
        }
        printf("\n");
    }
    static sys x;
#if MSD_MAX_LINKS >= 15
    const bt_tree *named[2] = {&BT_TREE3, &BT_SPACECRAFT};
#else
    const bt_tree *named[2] = {&BT_TREE7, &BT_TREE6};
#endif
    if (trees) { /* the rows below: one per tree and axis family, named by the tree */
        nmin = 0;
        nmax = 1;
    }
    for (int n = nmin; n <= nmax; ++n) {
        for (int axes = 0; axes < 2; ++axes) {
            if (trees) {
                make_tree(named[n], axes == 0 ? TU_AXES_RANDOM : TU_AXES_ALIGNED,
                          7000 + 101 * n + axes, &x);
            } else {
                make_system(n, axes == 0 ? TU_AXES_RANDOM : TU_AXES_ALIGNED, &x);
            }
            time_derivatives(&x, samples / 4); /* warm up */
            const stats d = time_derivatives(&x, samples);
            const stats s4 = time_step(&x, samples / 2, NULL);
            const stats s5 = time_step(&x, samples / 2, &rk45);
            double st[ST_COUNT];
            time_stages(&x, samples / 2, st);
            const char *kind = axes == 0 ? "random" : "aligned";
            char label[16];
            snprintf(label, sizeof(label), "%s", trees ? named[n]->name : "");
            if (!trees) {
                snprintf(label, sizeof(label), csv ? "%d" : "%3d", n);
            }
            if (csv) {
                printf("%s,%s,%.1f,%.1f,%.1f,%.1f,%.1f,%.1f,%.3f", label, kind, d.median, d.p99,
                       s4.median, s4.p99, s5.median, s5.p99, s4.median / d.median);
                for (int s = 0; s < ST_COUNT; ++s) {
                    printf(",%.1f", st[s]);
                }
                printf("\n");
            } else {
                printf("%s %-6s %7.0f /%6.0f %7.0f /%6.0f %7.0f /%6.0f %7.2f |", label, kind,
                       d.median, d.p99, s4.median, s4.p99, s5.median, s5.p99,
                       s4.median / d.median);
                for (int s = 0; s < ST_COUNT; ++s) {
                    printf(" %6.0f", st[s]);
                }
                printf("\n");
            }
            fflush(stdout);
        }
    }
    return 0;
}
