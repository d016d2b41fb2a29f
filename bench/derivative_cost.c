/* derivative_cost.c - the cost of the derivatives against one evaluation, every N = 1..16, in
 * one run: msd_derivatives, msd_linearize_by in closed form and by differences (A and B), and
 * msd_step_jacobians (RK4, fixed-step RK45, dt 0.01 s) with the closed-form stage Jacobians,
 * on random chains (random axes) moving at random rates with joint torques and a base force.
 * Medians of 21 samples; an evaluation is timed as the mean of 200 calls per sample.
 * Usage: msd_derivative_cost [--trees | --controller | --gravity | --gravity-tangent | --floor]
 * (random trees with prismatic joints instead; or a load callback, the joint controller or
 * Earth's gravity (point mass and J2, the chain 7000 km from the centre; with its tangent,
 * msd_gravity_load_tangent, or not): msd_linearize (AUTO) with the callback's part alone
 * against the differences of the whole f; or --floor: the dense algebra the closed form's A
 * holds after one evaluation, written here (dense_floor below), against the evaluation). */
#define _POSIX_C_SOURCE 199309L
#include "bench_util.h"
#include "msd_control.h"
#include "msd_gravity.h"
#include "msd_linearize.h"
#include "test_models.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define REPS 21
#define BATCH 200

static double A[MSD_LIN_MAX_X * MSD_LIN_MAX_X], B[MSD_LIN_MAX_X * MSD_LIN_MAX_U];
static msd_step_jacobian_work jw;

enum { T_EVAL, T_EXACT, T_DIFF, T_RK4, T_RK45, T_COUNT };

static int system_of(tu_rng *r, int n, int tree, msd_model *m, msd_state *s)
{
    msd_body base;
    msd_link links[MSD_MAX_LINKS];
    int parent[MSD_MAX_LINKS];
    tu_random_model(r, n, TU_AXES_RANDOM, &base, links);
    for (int k = 1; k <= n; ++k) {
        parent[k - 1] = tree ? (int)(tu_next(r) % (unsigned)k) : k - 1;
        if (tree && tu_next(r) % 3 == 0) {
            links[k - 1].type = MSD_JOINT_PRISMATIC;
        }
    }
    if (msd_model_build_tree(m, &base, links, parent, n) != MSD_OK) {
        return 0;
    }
    double pos[3] = {1.0, 2.0, 3.0}, q[4], theta[MSD_MAX_LINKS];
    tu_random_quat(r, q);
    for (int k = 0; k < n; ++k) {
        theta[k] = tu_uniform(r, -1.5, 1.5);
    }
    msd_rates v;
    tu_random_rates(r, n, 0.5, &v);
    return msd_state_set(m, pos, q, theta, &v, 0.0, s) == MSD_OK;
}

/* The dense algebra A holds beyond an evaluation that factored M = L D L^T (the Cholesky
 * path): M^-1 itself (the rates' rows along the momenta: Y = L^-1, M^-1 = Y^T D^-1 Y, about
 * dof^3 / 3 multiply-adds), X = M^-1 DP (the rates' change along each angle, DP_j = M_,j V:
 * n dof^2) and S = DP X (the joint rows along the angles: n^2 dof / 2), in plain loops with two
 * accumulators, as src/linearize_exact.c writes them; the factor here from msd_mass_matrix. */
static double fl_L[MSD_MAX_LINKS + 6][MSD_MAX_LINKS + 6], fl_D[MSD_MAX_LINKS + 6];

static void factor_ldl(const double *M, int dof)
{
    for (int j = 0; j < dof; ++j) {
        double d = M[j * dof + j];
        for (int k = 0; k < j; ++k) {
            d -= fl_L[j][k] * fl_L[j][k] * fl_D[k];
        }
        fl_D[j] = d;
        fl_L[j][j] = 1.0;
        for (int i = j + 1; i < dof; ++i) {
            double x = M[i * dof + j];
            for (int k = 0; k < j; ++k) {
                x -= fl_L[i][k] * fl_L[j][k] * fl_D[k];
            }
            fl_L[i][j] = x / d;
        }
    }
}

static double dot2(const double *a, const double *b, int count)
{
    double s0 = 0.0, s1 = 0.0;
    int i = 0;
    for (; i + 1 < count; i += 2) {
        s0 += a[i] * b[i];
        s1 += a[i + 1] * b[i + 1];
    }
    if (i < count) {
        s0 += a[i] * b[i];
    }
    return s0 + s1;
}

static double dense_floor(int dof, int n, const double (*DP)[MSD_MAX_LINKS + 6])
{
    static double Y[MSD_MAX_LINKS + 6][MSD_MAX_LINKS + 6], Minv[MSD_MAX_LINKS + 6][MSD_MAX_LINKS + 6];
    static double X[MSD_MAX_LINKS][MSD_MAX_LINKS + 6], S[MSD_MAX_LINKS][MSD_MAX_LINKS];
    for (int c = 0; c < dof; ++c) {
        Y[c][c] = 1.0;
        for (int i = c + 1; i < dof; ++i) {
            double acc = 0.0;
            for (int k = c; k < i; ++k) {
                acc -= fl_L[i][k] * Y[k][c];
            }
            Y[i][c] = acc;
        }
    }
    for (int c = 0; c < dof; ++c) {
        for (int r = 0; r <= c; ++r) {
            double acc = 0.0;
            for (int k = c; k < dof; ++k) {
                acc += Y[k][r] / fl_D[k] * Y[k][c];
            }
            Minv[r][c] = Minv[c][r] = acc;
        }
    }
    for (int j = 0; j < n; ++j) {
        for (int r = 0; r < dof; ++r) {
            X[j][r] = dot2(Minv[r], DP[j], dof);
        }
        for (int k = 0; k <= j; ++k) {
            S[k][j] = S[j][k] = dot2(DP[k], X[j], dof);
        }
    }
    return Minv[0][0] + X[0][0] + S[0][0];
}

/* --floor: per N, the evaluation, the closed-form A and B, and the dense algebra alone. */
static int floor_table(void)
{
    static msd_model m;
    static msd_state s;
    static msd_work w;
    static double M[(MSD_MAX_LINKS + 6) * (MSD_MAX_LINKS + 6)];
    static double DP[MSD_MAX_LINKS][MSD_MAX_LINKS + 6];
    tu_rng r = {2027};
    double sink = 0.0;
    printf("chains: the dense algebra of A (M^-1 from the factor, M^-1 M_,j V, their products) "
           "against an evaluation, median microseconds\n");
    printf("N,derivatives_us,exact_AB_us,exact_over_derivatives,dense_us,"
           "eval_plus_dense_over_derivatives\n");
    for (int n = 1; n <= MSD_MAX_LINKS; ++n) {
        const int dof = 6 + n;
        if (!system_of(&r, n, 0, &m, &s) || msd_mass_matrix(&m, &s, &w, M) != MSD_OK) {
            fprintf(stderr, "model N = %d failed\n", n);
            return 1;
        }
        factor_ldl(M, dof);
        for (int j = 0; j < n; ++j) {
            for (int c = 0; c < dof; ++c) {
                DP[j][c] = tu_uniform(&r, -1.0, 1.0);
            }
        }
        msd_loads ld;
        msd_loads_zero(&ld);
        double t[3][REPS];
        msd_status st = MSD_OK;
        for (int rep = 0; rep < REPS && st == MSD_OK; ++rep) {
            msd_state d;
            double t0 = now_ns();
            for (int b = 0; b < BATCH && st == MSD_OK; ++b) {
                st = msd_derivatives(&m, &s, &ld, &w, &d);
            }
            double t1 = now_ns();
            t[0][rep] = (t1 - t0) * 1e-3 / BATCH;
            t0 = now_ns();
            if (st == MSD_OK) {
                st = msd_linearize_by(&m, &s, &ld, MSD_LINEARIZE_EXACT, A, B, NULL);
            }
            t1 = now_ns();
            t[1][rep] = (t1 - t0) * 1e-3;
            t0 = now_ns();
            for (int b = 0; b < BATCH; ++b) {
                sink += dense_floor(dof, n, (const double(*)[MSD_MAX_LINKS + 6])DP);
            }
            t1 = now_ns();
            t[2][rep] = (t1 - t0) * 1e-3 / BATCH;
        }
        if (st != MSD_OK) {
            fprintf(stderr, "N = %d: %s\n", n, msd_status_str(st));
            return 1;
        }
        double med[3];
        for (int k = 0; k < 3; ++k) {
            qsort(t[k], REPS, sizeof(double), cmp_double);
            med[k] = t[k][REPS / 2];
        }
        printf("%d,%.3f,%.2f,%.1f,%.3f,%.1f\n", n, med[0], med[1], med[1] / med[0], med[2],
               (med[0] + med[2]) / med[0]);
    }
    return sink == 12345.0; /* keeps the work */
}

int main(int argc, char **argv)
{
    const int tree = argc > 1 && strcmp(argv[1], "--trees") == 0;
    const int controlled = argc > 1 && strcmp(argv[1], "--controller") == 0;
    const int tangent = argc > 1 && strcmp(argv[1], "--gravity-tangent") == 0;
    const int gravity = tangent || (argc > 1 && strcmp(argv[1], "--gravity") == 0);
    if (argc > 1 && strcmp(argv[1], "--floor") == 0) {
        return floor_table();
    }
    static msd_control ctrl;
    static msd_gravity earth;
    if (gravity && msd_gravity_earth(&earth) != MSD_OK) {
        fprintf(stderr, "msd_gravity_earth failed\n");
        return 1;
    }
    static msd_model m;
    static msd_state s;
    static msd_work w;
    tu_rng r = {2027};
    const msd_step_options rk4 = msd_step_options_default();
    msd_step_options rk45 = rk4;
    rk45.method = MSD_RK45;
    printf("%s, median microseconds; ratios in the same run\n",
           tree         ? "trees"
           : controlled ? "chains under the joint controller"
           : tangent    ? "chains in Earth's gravity (callback and its tangent)"
           : gravity    ? "chains in Earth's gravity (callback)"
                        : "chains");
    printf("N,derivatives_us,exact_AB_us,exact_over_derivatives,difference_AB_us,"
           "difference_over_derivatives,step_rk4_us,rk4_over_exact,step_rk45_us,"
           "rk45_over_exact\n");
    for (int n = 1; n <= MSD_MAX_LINKS; ++n) {
        if (!system_of(&r, n, tree, &m, &s)) {
            fprintf(stderr, "model N = %d failed\n", n);
            return 1;
        }
        msd_loads ld;
        msd_loads_zero(&ld);
        for (int k = 0; k < n; ++k) {
            ld.u[k] = tu_uniform(&r, -1.0, 1.0);
        }
        ld.force[0][0] = 0.5;
        if (controlled) {
            double target[MSD_MAX_LINKS];
            for (int k = 0; k < n; ++k) {
                target[k] = s.theta[k] + 0.2;
            }
            if (msd_control_init(&ctrl, &m, &s) != MSD_OK ||
                msd_control_set_natural(&ctrl, MSD_CONTROL_ALL, 0.5, 0.7) != MSD_OK ||
                msd_control_set_points(&ctrl, target, 0.0, MSD_CONTROL_STEP) != MSD_OK) {
                fprintf(stderr, "controller N = %d failed\n", n);
                return 1;
            }
            ld.callback = msd_control_load_callback;
            ld.user = &ctrl;
        }
        if (gravity) {
            s.r_inertial[0] += 7.0e6;
            ld.callback = msd_gravity_load_callback;
            ld.user = &earth;
            ld.tangent = tangent ? msd_gravity_load_tangent : NULL;
        }
        double t[T_COUNT][REPS];
        msd_status st = MSD_OK;
        for (int rep = 0; rep < REPS && st == MSD_OK; ++rep) {
            msd_state d;
            double t0 = now_ns();
            for (int b = 0; b < BATCH && st == MSD_OK; ++b) {
                st = msd_derivatives(&m, &s, &ld, &w, &d);
            }
            double t1 = now_ns();
            t[T_EVAL][rep] = (t1 - t0) * 1e-3 / BATCH;
            const msd_linearize_method how[2] = {
                controlled || gravity ? MSD_LINEARIZE_AUTO : MSD_LINEARIZE_EXACT,
                MSD_LINEARIZE_DIFFERENCE};
            for (int k = 0; k < 2 && st == MSD_OK; ++k) {
                t0 = now_ns();
                st = msd_linearize_by(&m, &s, &ld, how[k], A, B, NULL);
                t1 = now_ns();
                t[T_EXACT + k][rep] = (t1 - t0) * 1e-3;
            }
            const msd_step_options *o[2] = {&rk4, &rk45};
            for (int k = 0; k < 2 && st == MSD_OK; ++k) {
                t0 = now_ns();
                st = msd_step_jacobians(&m, &s, &ld, 0.01, o[k], how[0], &jw, A, B, NULL);
                t1 = now_ns();
                t[T_RK4 + k][rep] = (t1 - t0) * 1e-3;
            }
        }
        if (st != MSD_OK) {
            fprintf(stderr, "N = %d: %s\n", n, msd_status_str(st));
            return 1;
        }
        double med[T_COUNT];
        for (int k = 0; k < T_COUNT; ++k) {
            qsort(t[k], REPS, sizeof(double), cmp_double);
            med[k] = t[k][REPS / 2];
        }
        printf("%d,%.3f,%.2f,%.1f,%.1f,%.1f,%.1f,%.1f,%.1f,%.1f\n", n, med[T_EVAL], med[T_EXACT],
               med[T_EXACT] / med[T_EVAL], med[T_DIFF], med[T_DIFF] / med[T_EVAL], med[T_RK4],
               med[T_RK4] / med[T_EXACT], med[T_RK45], med[T_RK45] / med[T_EXACT]);
    }
    return 0;
}
