/* test_linearize_exact.c - the closed-form A = df/dx and B = df/du (src/linearize_exact.c) of
 * random chains and trees (revolute and prismatic joints, springs, dampers, wheels, loads,
 * uniform fields, both rate methods, both forms) agree with msd_linearize_by's differences and
 * with an independent sixth-order central difference of msd_derivatives written here; a load
 * callback, which the closed form does not cover, is refused with MSD_ERR_UNSUPPORTED. */
#include "analysis.h"
#include "msd_control.h"
#include "msd_robotics.h"
#include "test_util.h"

#include <stdlib.h>

static double A[MSD_LIN_MAX_X * MSD_LIN_MAX_X], B[MSD_LIN_MAX_X * MSD_LIN_MAX_U];
static double Ad[MSD_LIN_MAX_X * MSD_LIN_MAX_X], Bd[MSD_LIN_MAX_X * MSD_LIN_MAX_U];
static double Ao[MSD_LIN_MAX_X * MSD_LIN_MAX_X], Bo[MSD_LIN_MAX_X * MSD_LIN_MAX_U];
static msd_work work;

/* A random tree (or chain) with prismatic joints, springs, dampers and wheels, a random state
 * with wheel rates, and random loads on the bodies, joints and wheels. */
static int random_case(tu_rng *r, int n, int tree, msd_model *m, msd_state *s, msd_loads *ld)
{
    msd_body base;
    msd_link links[MSD_MAX_LINKS];
    int parent[MSD_MAX_LINKS];
    tu_random_model(r, n, (int)(tu_next(r) % 4), &base, links);
    for (int k = 0; k < n; ++k) {
        parent[k] = tree ? (int)(tu_next(r) % (uint64_t)(k + 1)) : k;
        if (tu_uniform(r, 0.0, 1.0) < 0.3) {
            links[k].type = MSD_JOINT_PRISMATIC;
        }
        if (tu_uniform(r, 0.0, 1.0) < 0.5) {
            links[k].spring_k = tu_uniform(r, 0.0, 50.0);
            links[k].spring_theta0 = tu_uniform(r, -0.5, 0.5);
        }
        if (tu_uniform(r, 0.0, 1.0) < 0.5) {
            links[k].damper_c = tu_uniform(r, 0.0, 5.0);
        }
    }
    if (msd_model_build_tree(m, &base, links, parent, n) != MSD_OK) {
        return 0;
    }
    const int wheels = (int)(tu_next(r) % 3);
    for (int i = 0; i < wheels; ++i) {
        const double ax[3] = {tu_uniform(r, -1, 1), tu_uniform(r, -1, 1), tu_uniform(r, -1, 1)};
        if (msd_model_add_wheel(m, ax, tu_uniform(r, 0.01, 0.2), tu_uniform(r, 0.0, 0.05)) !=
            MSD_OK) {
            return 0;
        }
    }
    if (msd_model_set_rates_method(m, (tu_next(r) & 1) ? MSD_RATES_ARTICULATED
                                                       : MSD_RATES_CHOLESKY) != MSD_OK) {
        return 0;
    }
    double pos[3], q[4], theta[MSD_MAX_LINKS];
    for (int i = 0; i < 3; ++i) {
        pos[i] = tu_uniform(r, -10.0, 10.0);
    }
    tu_random_quat(r, q);
    for (int k = 0; k < n; ++k) {
        theta[k] = links[k].type == MSD_JOINT_PRISMATIC ? tu_uniform(r, -0.4, 0.4)
                                                        : tu_uniform(r, -3.0, 3.0);
    }
    msd_rates v;
    tu_random_rates(r, n, 0.5, &v);
    for (int i = 0; i < wheels; ++i) {
        v.wheel_rate[i] = tu_uniform(r, -50.0, 50.0);
    }
    if (msd_state_set(m, pos, q, theta, &v, 0.0, s) != MSD_OK) {
        return 0;
    }
    msd_loads_zero(ld);
    for (int k = 0; k < n; ++k) {
        ld->u[k] = tu_uniform(r, -2.0, 2.0);
    }
    for (int i = 0; i < wheels; ++i) {
        ld->u_wheel[i] = tu_uniform(r, -0.1, 0.1);
    }
    if (tu_uniform(r, 0.0, 1.0) < 0.5) { /* a uniform field, now and then */
        for (int i = 0; i < 3; ++i) {
            ld->accel_inertial[i] = tu_uniform(r, -10.0, 10.0);
        }
    }
    for (int f = 0; f < 3; ++f) {
        const int body = (int)(tu_next(r) % (uint64_t)(n + 1));
        const double pt[3] = {tu_uniform(r, -1, 1), tu_uniform(r, -1, 1), tu_uniform(r, -1, 1)};
        const double fo[3] = {tu_uniform(r, -5, 5), tu_uniform(r, -5, 5), tu_uniform(r, -5, 5)};
        const double g[3] = {tu_uniform(r, -2, 2), tu_uniform(r, -2, 2), tu_uniform(r, -2, 2)};
        if (msd_loads_add_force(ld, m, body, pt, fo) != MSD_OK ||
            msd_loads_add_couple(ld, m, body, g) != MSD_OK) {
            return 0;
        }
    }
    return 1;
}

/* f of msd_derivatives as a vector in msd_linearize's order */
static int eval_f(const msd_model *m, const msd_state *s, const msd_loads *ld, double *f)
{
    msd_state d;
    if (msd_derivatives(m, s, ld, &work, &d) != MSD_OK) {
        return 0;
    }
    int k = 0;
    for (int i = 0; i < 3; ++i) {
        f[k++] = d.P0[i];
    }
    for (int i = 0; i < 3; ++i) {
        f[k++] = d.H0[i];
    }
    for (int i = 0; i < m->n; ++i) {
        f[k++] = d.Ha[i];
    }
    for (int i = 0; i < 3; ++i) {
        f[k++] = d.r_inertial[i];
    }
    for (int i = 0; i < 4; ++i) {
        f[k++] = d.q_base[i];
    }
    for (int i = 0; i < m->n; ++i) {
        f[k++] = d.theta[i];
    }
    for (int i = 0; i < m->n_wheels; ++i) {
        f[k++] = d.hw[i];
    }
    return 1;
}

/* The state moved by t along entry j of x (j in the attitude block: along the unit direction
 * dir, as a turn in the plane of q and dir, so |q| stays 1 and msd_derivatives accepts it). */
static void move_state(const msd_model *m, const msd_state *s, int j, const double dir[4],
                       double t, msd_state *out)
{
    *out = *s;
    const int n = m->n;
    if (j < 3) {
        out->P0[j] += t;
    } else if (j < 6) {
        out->H0[j - 3] += t;
    } else if (j < 6 + n) {
        out->Ha[j - 6] += t;
    } else if (j < 9 + n) {
        out->r_inertial[j - 6 - n] += t;
    } else if (j < 13 + n) {
        for (int i = 0; i < 4; ++i) {
            out->q_base[i] = cos(t) * s->q_base[i] + sin(t) * dir[i];
        }
    } else if (j < 13 + 2 * n) {
        out->theta[j - 13 - n] += t;
    } else {
        out->hw[j - 13 - 2 * n] += t;
    }
}

/* d/dt at 0 by the sixth-order central difference
 * (45 (f1 - f-1) - 9 (f2 - f-2) + (f3 - f-3)) / (60 h): truncation h^6 f^(7) / 140, rounding
 * about 1.5 u |f| / h. The momenta enter f at most quadratically (exact for the stencil); the
 * angles through sines and cosines of unit scale. */
static int sixth_order(const msd_model *m, const msd_state *s, const msd_loads *ld, int j,
                       const double dir[4], double h, int nx, double *col)
{
    static const double W[3] = {45.0, -9.0, 1.0};
    double fp[MSD_LIN_MAX_X], fm[MSD_LIN_MAX_X];
    for (int i = 0; i < nx; ++i) {
        col[i] = 0.0;
    }
    for (int q = 1; q <= 3; ++q) {
        msd_state sp, sm;
        move_state(m, s, j, dir, q * h, &sp);
        move_state(m, s, j, dir, -q * h, &sm);
        if (!eval_f(m, &sp, ld, fp) || !eval_f(m, &sm, ld, fm)) {
            return 0;
        }
        for (int i = 0; i < nx; ++i) {
            col[i] += W[q - 1] * (fp[i] - fm[i]);
        }
    }
    for (int i = 0; i < nx; ++i) {
        col[i] /= 60.0 * h;
    }
    return 1;
}

/* The independent A: sixth-order differences of msd_derivatives. The attitude columns: f is
 * homogeneous in q_0 (dR_0/dt of degree 0, R(q/|q|) v_0; dq_0/dt of degree 1, the other rows of
 * degree 0), so with an orthonormal basis q, u_1..u_3 of R^4, df/dq_i = q_i f_q + sum_a
 * (u_a)_i D_a, f_q the dq_0/dt rows of f and D_a the difference along the turn towards u_a. */
static int oracle_A(const msd_model *m, const msd_state *s, const msd_loads *ld, int nx,
                    double *Aout)
{
    const int n = m->n;
    double col[MSD_LIN_MAX_X], f0[MSD_LIN_MAX_X];
    const double none[4] = {0.0, 0.0, 0.0, 0.0};
    if (!eval_f(m, s, ld, f0)) {
        return 0;
    }
    for (int j = 0; j < nx; ++j) {
        if (j >= 9 + n && j < 13 + n) {
            continue;
        }
        const int angle = j >= 13 + n && j < 13 + 2 * n;
        double x = 0.0;
        if (j < 3) {
            x = s->P0[j];
        } else if (j < 6) {
            x = s->H0[j - 3];
        } else if (j < 6 + n) {
            x = s->Ha[j - 6];
        } else if (j >= 13 + 2 * n) {
            x = s->hw[j - 13 - 2 * n];
        }
        const double h = angle ? 4e-3 : 1e-2 * (1.0 + fabs(x));
        if (!sixth_order(m, s, ld, j, none, h, nx, col)) {
            return 0;
        }
        for (int i = 0; i < nx; ++i) {
            Aout[i * nx + j] = col[i];
        }
    }
    /* the attitude: Gram-Schmidt of e_0..e_3 against q gives u_1..u_3 */
    const double *q = s->q_base;
    double basis[4][4];
    int count = 0;
    for (int e = 0; e < 4 && count < 3; ++e) {
        double u[4] = {0.0, 0.0, 0.0, 0.0};
        u[e] = 1.0;
        for (int pass = 0; pass < 2; ++pass) {
            double dq = 0.0;
            for (int i = 0; i < 4; ++i) {
                dq += u[i] * q[i];
            }
            for (int i = 0; i < 4; ++i) {
                u[i] -= dq * q[i];
            }
            for (int b = 0; b < count; ++b) {
                double db = 0.0;
                for (int i = 0; i < 4; ++i) {
                    db += u[i] * basis[b][i];
                }
                for (int i = 0; i < 4; ++i) {
                    u[i] -= db * basis[b][i];
                }
            }
        }
        const double nrm = sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2] + u[3] * u[3]);
        if (nrm > 0.3) {
            for (int i = 0; i < 4; ++i) {
                basis[count][i] = u[i] / nrm;
            }
            ++count;
        }
    }
    double D[3][MSD_LIN_MAX_X];
    for (int a = 0; a < 3; ++a) {
        if (!sixth_order(m, s, ld, 9 + n, basis[a], 4e-3, nx, D[a])) {
            return 0;
        }
    }
    for (int c = 0; c < 4; ++c) {
        for (int i = 0; i < nx; ++i) {
            double v = (i >= 9 + n && i < 13 + n) ? q[c] * f0[i] : 0.0;
            for (int a = 0; a < 3; ++a) {
                v += basis[a][c] * D[a][i];
            }
            Aout[i * nx + 9 + n + c] = v;
        }
    }
    return 1;
}

/* The independent B: sixth-order differences along each input (f is affine in the inputs). */
static int oracle_B(const msd_model *m, const msd_state *s, const msd_loads *ld, int nx, int nu,
                    double *Bout)
{
    const int n = m->n;
    static const double W[3] = {45.0, -9.0, 1.0};
    for (int j = 0; j < nu; ++j) {
        double col[MSD_LIN_MAX_X] = {0.0}, fp[MSD_LIN_MAX_X], fm[MSD_LIN_MAX_X];
        const double h = 0.1;
        for (int q = 1; q <= 3; ++q) {
            msd_loads lp = *ld, lm = *ld;
            double *ep, *em;
            if (j < n) {
                ep = &lp.u[j];
                em = &lm.u[j];
            } else if (j < n + 3) {
                ep = &lp.force[0][j - n];
                em = &lm.force[0][j - n];
            } else if (j < n + 6) {
                ep = &lp.moment[0][j - n - 3];
                em = &lm.moment[0][j - n - 3];
            } else {
                ep = &lp.u_wheel[j - n - 6];
                em = &lm.u_wheel[j - n - 6];
            }
            *ep += q * h;
            *em -= q * h;
            if (!eval_f(m, s, &lp, fp) || !eval_f(m, s, &lm, fm)) {
                return 0;
            }
            for (int i = 0; i < nx; ++i) {
                col[i] += W[q - 1] * (fp[i] - fm[i]);
            }
        }
        for (int i = 0; i < nx; ++i) {
            Bout[i * nu + j] = col[i] / (60.0 * h);
        }
    }
    return 1;
}

/* max |X - Y| / max |Y| over rows x cols */
static double rel_error(const double *X, const double *Y, int count)
{
    double err = 0.0, scale = 0.0;
    for (int i = 0; i < count; ++i) {
        err = fmax(err, fabs(X[i] - Y[i]));
        scale = fmax(scale, fabs(Y[i]));
    }
    return scale > 0.0 ? err / scale : err;
}

static void exact_matches_differences_for_chains_and_trees(void)
{
    tu_rng r = {20261224};
    double worst_lin_A = 0.0, worst_lin_B = 0.0, worst_or_A = 0.0, worst_or_B = 0.0;
    int cases = 0, orbit_cases = 0;
    for (int trial = 0; trial < 64; ++trial) {
        const int n = trial % 17, tree = (trial / 17) % 2; /* n = 0: the base and wheels alone */
        msd_model m;
        msd_state s;
        msd_loads ld;
        if (!random_case(&r, n, tree, &m, &s, &ld)) {
            continue; /* a random model that does not build (singular): another one */
        }
        if (trial % 3 == 2) { /* the same physical state in the ORBIT form */
            CHECK_STATUS(msd_state_convert(&m, &s, MSD_FORM_ORBIT), MSD_OK);
        }
        int nx, nu;
        CHECK_STATUS(msd_linear_sizes(&m, &nx, &nu), MSD_OK);
        const msd_loads *lp = trial % 5 == 4 ? NULL : &ld; /* now and then no loads at all */
        msd_loads zero;
        msd_loads_zero(&zero);
        CHECK_STATUS(msd_linearize_exact(&m, &s, lp, &work, A, B), MSD_OK);
        /* the differences, not msd_linearize's default (which is this closed form) */
        CHECK_STATUS(msd_linearize_by(&m, &s, lp, MSD_LINEARIZE_DIFFERENCE, Ad, Bd, NULL), MSD_OK);
        CHECK(oracle_A(&m, &s, lp != NULL ? lp : &zero, nx, Ao));
        CHECK(oracle_B(&m, &s, lp != NULL ? lp : &zero, nx, nu, Bo));
        /* B's entries are 0 and 1: the differences' rounding, about 1.5 u |f| / h per entry
         * (msd_linearize h >= 1e-4, here 0.1), is what is left, so it is allowed for */
        double f[MSD_LIN_MAX_X], fmax_abs = 0.0;
        CHECK(eval_f(&m, &s, lp, f));
        for (int i = 0; i < nx; ++i) {
            fmax_abs = fmax(fmax_abs, fabs(f[i]));
        }
        const double la = rel_error(A, Ad, nx * nx), lb = rel_error(B, Bd, nx * nu);
        const double oa = rel_error(A, Ao, nx * nx), ob = rel_error(B, Bo, nx * nu);
        CHECK_MSG(la < 1e-9, "trial %d (n %d tree %d): A vs msd_linearize %.3g", trial, n, tree,
                  la);
        CHECK_MSG(lb < 1e-9 + 1e-11 * fmax_abs, "trial %d: B vs msd_linearize %.3g (|f| %.3g)",
                  trial, lb, fmax_abs);
        CHECK_MSG(oa < 1e-10, "trial %d (n %d tree %d): A vs sixth order %.3g", trial, n, tree,
                  oa);
        CHECK_MSG(ob < 1e-13 + 1e-14 * fmax_abs, "trial %d: B vs sixth order %.3g", trial, ob);
        worst_lin_A = fmax(worst_lin_A, la);
        worst_lin_B = fmax(worst_lin_B, lb);
        worst_or_A = fmax(worst_or_A, oa);
        worst_or_B = fmax(worst_or_B, ob);
        ++cases;
        orbit_cases += s.form == MSD_FORM_ORBIT;
    }
    CHECK(cases >= 48);
    printf("  %d cases (%d ORBIT); worst relative to the largest entry: A %.3g B %.3g vs "
           "msd_linearize's differences, A %.3g B %.3g vs sixth-order differences\n",
           cases, orbit_cases, worst_lin_A, worst_lin_B, worst_or_A, worst_or_B);
}

/* Both rate methods give one f, so one A: the two agree to round-off. */
static void rate_methods_give_the_same_matrices(void)
{
    tu_rng r = {77};
    for (int trial = 0; trial < 8; ++trial) {
        msd_model m;
        msd_state s;
        msd_loads ld;
        if (!random_case(&r, 4 + trial, trial & 1, &m, &s, &ld)) {
            continue;
        }
        int nx, nu;
        CHECK_STATUS(msd_linear_sizes(&m, &nx, &nu), MSD_OK);
        CHECK_STATUS(msd_model_set_rates_method(&m, MSD_RATES_CHOLESKY), MSD_OK);
        CHECK_STATUS(msd_linearize_exact(&m, &s, &ld, &work, A, B), MSD_OK);
        CHECK_STATUS(msd_model_set_rates_method(&m, MSD_RATES_ARTICULATED), MSD_OK);
        CHECK_STATUS(msd_linearize_exact(&m, &s, &ld, &work, Ad, Bd), MSD_OK);
        const double e = rel_error(Ad, A, nx * nx);
        CHECK_MSG(e < 1e-11, "trial %d: %.3g", trial, e);
    }
}

static int dummy_callback(const msd_model *m, const msd_state *s, const msd_rates *v,
                          const double *Ja, msd_loads *l, void *user)
{
    (void)m;
    (void)s;
    (void)v;
    (void)Ja;
    (void)l;
    (void)user;
    return 0;
}

/* A load callback is left to the differences: the status says so and the outputs are
 * untouched. */
static void unsupported_cases_are_refused(void)
{
    tu_rng r = {5};
    msd_model m;
    msd_state s;
    msd_loads ld;
    CHECK(random_case(&r, 3, 1, &m, &s, &ld));
    for (int i = 0; i < MSD_LIN_MAX_X * MSD_LIN_MAX_X; ++i) {
        A[i] = 7.0;
    }
    B[0] = 7.0;
    msd_loads lc = ld;
    lc.callback = dummy_callback;
    CHECK_STATUS(msd_linearize_exact(&m, &s, &lc, &work, A, B), MSD_ERR_UNSUPPORTED);
    msd_state so = s;
    CHECK_STATUS(msd_state_convert(&m, &so, MSD_FORM_ORBIT), MSD_OK);
    CHECK_STATUS(msd_linearize_exact(&m, &so, &lc, &work, A, B), MSD_ERR_UNSUPPORTED);
    CHECK(A[0] == 7.0 && A[MSD_LIN_MAX_X * MSD_LIN_MAX_X - 1] == 7.0 && B[0] == 7.0);
    /* and the ordinary refusals */
    CHECK_STATUS(msd_linearize_exact(&m, &s, &ld, &work, NULL, B), MSD_ERR_NULL);
    CHECK_STATUS(msd_linearize_exact(&m, &s, &ld, NULL, A, B), MSD_ERR_NULL);
    msd_state bad = s;
    bad.theta[0] = NAN;
    CHECK_STATUS(msd_linearize_exact(&m, &bad, &ld, &work, A, B), MSD_ERR_NONFINITE);
    CHECK(A[0] == 7.0);
}

/* The second-order form's dM/dtheta_l u for every joint at once (src/coriolis.c, the subtree
 * momenta) against the matrices of msd_mass_matrix_derivative (the spatial recursion, one
 * joint at a time) times u, for chains and trees with slides. */
static void mass_derivative_products_match_the_matrices(void)
{
    tu_rng r = {1606};
    double worst = 0.0;
    for (int trial = 0; trial < 60; ++trial) {
        const int n = 1 + trial % 16, tree = (trial / 16) % 2;
        static msd_model m;
        static msd_state s;
        msd_loads ld;
        if (!random_case(&r, n, tree, &m, &s, &ld)) {
            CHECK_MSG(0, "trial %d: model", trial);
            continue;
        }
        const int dof = 6 + n;
        double u[2][MSD_MAX_DOF];
        for (int c = 0; c < 2; ++c) {
            for (int a = 0; a < dof; ++a) {
                u[c][a] = tu_uniform(&r, -3.0, 3.0);
            }
        }
        static double out[2][MSD_MAX_LINKS][MSD_MAX_DOF];
        CHECK_STATUS(msd_mass_derivative_products(&m, s.theta, 2,
                                                  (const double(*)[MSD_MAX_DOF])u, out),
                     MSD_OK);
        for (int l = 1; l <= n; ++l) {
            double dM[MSD_MAX_DOF * MSD_MAX_DOF];
            CHECK_STATUS(msd_mass_matrix_derivative(&m, &s, l, dM), MSD_OK);
            for (int c = 0; c < 2; ++c) {
                double scale = 0.0, e = 0.0;
                for (int a = 0; a < dof; ++a) {
                    double x = 0.0;
                    for (int b = 0; b < dof; ++b) {
                        x += dM[a * dof + b] * u[c][b];
                        scale = fmax(scale, fabs(dM[a * dof + b] * u[c][b]));
                    }
                    e = fmax(e, fabs(out[c][l - 1][a] - x));
                }
                worst = fmax(worst, scale > 0.0 ? e / scale : e);
            }
        }
    }
    printf("  dM/dtheta_l u against the matrices: %.2e of the largest term\n", worst);
    CHECK(worst < 1e-13);
}

/* The composite axial inertias' derivatives (msd_axial_inertia_derivatives, the joint
 * controller's partials) against the diagonal of msd_mass_matrix_derivative (revolute joints;
 * a slide's J^a is its subtree's mass) and against fourth-order differences of
 * msd_axial_inertias; chains and trees with slides. */
static void axial_inertia_derivatives_match(void)
{
    tu_rng r = {1607};
    double worst = 0.0, worst_d = 0.0;
    for (int trial = 0; trial < 40; ++trial) {
        const int n = 1 + trial % 16, tree = (trial / 16) % 2;
        static msd_model m;
        static msd_state s;
        msd_loads ld;
        if (!random_case(&r, n, tree, &m, &s, &ld)) {
            CHECK_MSG(0, "trial %d: model", trial);
            continue;
        }
        const int dof = 6 + n;
        double dJ[MSD_MAX_LINKS][MSD_MAX_LINKS];
        CHECK_STATUS(msd_axial_inertia_derivatives(&m, s.theta, dJ), MSD_OK);
        double Ja0[MSD_MAX_LINKS], scale = 0.0;
        CHECK_STATUS(msd_axial_inertias(&m, &s, &work, Ja0), MSD_OK);
        for (int i = 0; i < n; ++i) {
            scale = fmax(scale, Ja0[i]);
        }
        for (int l = 1; l <= n; ++l) {
            double dM[MSD_MAX_DOF * MSD_MAX_DOF], Jd[4][MSD_MAX_LINKS];
            CHECK_STATUS(msd_mass_matrix_derivative(&m, &s, l, dM), MSD_OK);
            const double x0 = s.theta[l - 1], h = 1e-3, hs[4] = {-2.0 * h, -h, h, 2.0 * h};
            for (int e = 0; e < 4; ++e) {
                s.theta[l - 1] = x0 + hs[e];
                CHECK_STATUS(msd_axial_inertias(&m, &s, &work, Jd[e]), MSD_OK);
            }
            s.theta[l - 1] = x0;
            for (int i = 0; i < n; ++i) {
                const int slides = m.type[i + 1] == MSD_JOINT_PRISMATIC;
                const double diag = slides ? 0.0 : dM[(6 + i) * dof + 6 + i];
                const double fd = (Jd[0][i] - 8.0 * Jd[1][i] + 8.0 * Jd[2][i] - Jd[3][i]) / (12 * h);
                worst = fmax(worst, fabs(dJ[i][l - 1] - diag) / scale);
                worst_d = fmax(worst_d, fabs(dJ[i][l - 1] - fd) / scale);
            }
        }
    }
    printf("  dJ^a/dtheta against dM/dtheta's diagonal: %.2e, against differences of J^a: %.2e "
           "(of the largest J^a)\n", worst, worst_d);
    CHECK(worst < 1e-13);
    CHECK(worst_d < 1e-9);
}

/* The joint controller's partials (msd_controller_partials, in closed form) against
 * fourth-order differences of msd_control_torques, written here: chains and trees with slides,
 * 0.4 s into moves under rate and torque limits (every branch of the law: free, rate limited,
 * saturated, and disabled joints). */
static void controller_partials_match_differences(void)
{
    tu_rng r = {1608};
    double worst = 0.0;
    int branches[3] = {0, 0, 0};
    for (int trial = 0; trial < 24; ++trial) {
        const int n = 1 + (trial * 5) % 16, tree = trial % 2;
        static msd_model m;
        static msd_state s;
        msd_loads ld;
        if (!random_case(&r, n, tree, &m, &s, &ld)) {
            CHECK_MSG(0, "trial %d: model", trial);
            continue;
        }
        static msd_control c;
        CHECK_STATUS(msd_control_init(&c, &m, &s), MSD_OK);
        CHECK_STATUS(msd_control_set_natural(&c, MSD_CONTROL_ALL, 0.8, 0.7), MSD_OK);
        CHECK_STATUS(msd_control_set_limits(&c, MSD_CONTROL_ALL, trial % 3 == 0 ? INFINITY : 5.0,
                                            0.4, 2.0),
                     MSD_OK);
        if (n > 2) {
            CHECK_STATUS(msd_control_enable(&c, 2, 0), MSD_OK);
        }
        double target[MSD_MAX_LINKS];
        for (int k = 0; k < n; ++k) {
            target[k] = s.theta[k] + tu_uniform(&r, -0.6, 0.6);
        }
        CHECK_STATUS(msd_control_set_points(&c, target, s.t, MSD_CONTROL_MOVE), MSD_OK);
        s.t += 0.4;
        msd_rates v;
        CHECK_STATUS(msd_rates_get(&m, &s, &work, &v), MSD_OK);
        double Tth[MSD_MAX_LINKS][MSD_MAX_LINKS], Trt[MSD_MAX_LINKS][MSD_MAX_LINKS];
        CHECK_STATUS(msd_controller_partials(&m, &c, &s, &v, Tth, Trt), MSD_OK);
        double u0[MSD_MAX_LINKS], scale = 0.0;
        CHECK_STATUS(msd_control_torques(&c, &m, &s, &v, u0), MSD_OK);
        for (int which = 0; which < 2; ++which) {
            for (int l = 0; l < n; ++l) {
                double *p = which == 0 ? &s.theta[l] : &v.thetadot[l];
                const double x0 = *p, h = 1e-5, hs[4] = {-2.0 * h, -h, h, 2.0 * h};
                double ud[4][MSD_MAX_LINKS];
                for (int e = 0; e < 4; ++e) {
                    *p = x0 + hs[e];
                    CHECK_STATUS(msd_control_torques(&c, &m, &s, &v, ud[e]), MSD_OK);
                }
                *p = x0;
                for (int i = 0; i < n; ++i) {
                    const double fd = (ud[0][i] - 8.0 * ud[1][i] + 8.0 * ud[2][i] - ud[3][i]) /
                                      (12.0 * h);
                    const double an = which == 0 ? Tth[i][l] : Trt[i][l];
                    scale = fmax(scale, fabs(fd));
                    worst = fmax(worst, fabs(an - fd) / (1.0 + fabs(fd)));
                }
            }
        }
        /* the branches the law took here (the callback records them) */
        msd_loads l0;
        msd_loads_zero(&l0);
        CHECK(msd_control_load_callback(&m, &s, &v, NULL, &l0, &c) == 0);
        for (int k = 0; k < n; ++k) {
            const int f = c.flags_last[k];
            branches[0] += f == 0 && c.joint[k].enabled;
            branches[1] += (f & MSD_CONTROL_RATE_LIMITED) != 0;
            branches[2] += (f & MSD_CONTROL_TORQUE_SATURATED) != 0;
        }
        (void)scale;
    }
    printf("  the controller's partials against differences of its torques: %.2e (joints free "
           "%d, rate limited %d, saturated %d)\n",
           worst, branches[0], branches[1], branches[2]);
    CHECK(worst < 1e-7);
    CHECK(branches[0] > 0 && branches[1] > 0 && branches[2] > 0);
}

/* The second-order form's partials in the rates' coordinates (msd_linearize_exact_rates)
 * against A of the closed form: with p = M V following the rates, Gv[c] = A_pp M e_c,
 * Gth[j] = A_p,theta_j + A_pp M_,j V, Gq[i] = A_p,q_i (the uniform field's), rows P_0, H_0, Ha;
 * PAPER form, chains and trees with slides, wheels, loads and fields. */
static void rate_partials_match_the_closed_form(void)
{
    tu_rng r = {1607};
    static msd_rate_partials R;
    static msd_work wm;
    static msd_work w;
    double worst[3] = {0.0, 0.0, 0.0};
    int fields = 0;
    for (int trial = 0; trial < 40; ++trial) {
        const int n = trial % 17, tree = (trial / 17) % 2;
        static msd_model m;
        static msd_state s;
        msd_loads ld;
        if (!random_case(&r, n, tree, &m, &s, &ld)) {
            CHECK_MSG(0, "trial %d: model", trial);
            continue;
        }
        fields += ld.accel_inertial[0] != 0.0;
        const int dof = 6 + n, nx = 13 + 2 * n + m.n_wheels;
        static double M[MSD_MAX_DOF * MSD_MAX_DOF];
        CHECK_STATUS(msd_mass_matrix(&m, &s, &wm, M), MSD_OK);
        double Mr[MSD_MAX_DOF][MSD_MAX_DOF];
        for (int i = 0; i < dof; ++i) {
            for (int j = 0; j < dof; ++j) {
                Mr[i][j] = M[i * dof + j];
            }
        }
        CHECK_STATUS(msd_linearize_exact(&m, &s, &ld, &w, A, B), MSD_OK);
        msd_state d;
        CHECK_STATUS(msd_linearize_exact_rates(&m, &s, &ld, (const double(*)[MSD_MAX_DOF])Mr, &w,
                                               &R, &d),
                     MSD_OK);
        /* each against the largest term of its own sums */
        double e[3] = {0.0, 0.0, 0.0}, sc[3] = {1e-300, 1e-300, 1e-300};
        for (int row = 0; row < dof; ++row) {
            const double *a = &A[row * nx];
            for (int c = 0; c < dof; ++c) { /* Gv */
                double x = 0.0;
                for (int k = 0; k < dof; ++k) {
                    x += a[k] * Mr[k][c];
                    sc[0] = fmax(sc[0], fabs(a[k] * Mr[k][c]));
                }
                e[0] = fmax(e[0], fabs(R.Gv[c][row] - x));
            }
            for (int j = 0; j < n; ++j) { /* Gth */
                double x = a[13 + n + j];
                sc[1] = fmax(sc[1], fabs(x));
                for (int k = 0; k < dof; ++k) {
                    x += a[k] * R.DP[j][k];
                    sc[1] = fmax(sc[1], fabs(a[k] * R.DP[j][k]));
                }
                e[1] = fmax(e[1], fabs(R.Gth[j][row] - x));
            }
            for (int i = 0; i < 4; ++i) { /* Gq */
                sc[2] = fmax(sc[2], fabs(a[9 + n + i]));
                e[2] = fmax(e[2], fabs(R.Gq[i][row] - a[9 + n + i]));
            }
        }
        for (int k = 0; k < 3; ++k) {
            worst[k] = fmax(worst[k], e[k] / sc[k]);
        }
    }
    printf("  rate partials against A (%d cases with a field): Gv %.1e, Gth %.1e, Gq %.1e\n",
           fields, worst[0], worst[1], worst[2]);
    CHECK(fields > 3);
    CHECK(worst[0] < 1e-13 && worst[1] < 1e-13 && worst[2] < 1e-13);
}

int main(void)
{
    RUN(exact_matches_differences_for_chains_and_trees);
    RUN(rate_methods_give_the_same_matrices);
    RUN(unsupported_cases_are_refused);
    RUN(mass_derivative_products_match_the_matrices);
    RUN(rate_partials_match_the_closed_form);
    RUN(axial_inertia_derivatives_match);
    RUN(controller_partials_match_differences);
    return tu_result();
}
