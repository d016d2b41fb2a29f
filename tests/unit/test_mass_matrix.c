/* test_mass_matrix.c - the mass-matrix room (src/mass_matrix.c): M of a base and one link in
 * closed form; M of random chains against the sum over bodies of J_v^T m J_v + J_w^T I J_w
 * written here; M is symmetric and positive definite (a Cholesky factorisation written here
 * succeeds) and 1/2 V^T M V is the kinetic energy. */
#include "test_chains.h"

static msd_work work;

/* A base (m0, I0, centre of mass at O_0) and one link on a z joint at b = (L, 0, 0), its
 * centre of mass at (l, 0, 0) of the link frame and inertia diag(A, B, C): with
 * rc = (x, y, 0) = (L + l cos t, l sin t, 0),
 *   M_vv = (m0 + m1) 1,  M_vw = -m1 rc^,  M_vt = m1 (-l sin t, l cos t, 0),
 *   M_ww = I0 + R diag(A, B, C) R^T + m1 (|rc|^2 1 - rc rc^T),
 *   M_wt = (0, 0, C + m1 l (L cos t + l)),  M_tt = C + m1 l^2. */
static void mass_matrix_of_a_base_and_one_link_in_closed_form(void)
{
    const double m0 = 120.0, m1 = 7.0, L = 0.9, l = 0.6, A = 0.2, B = 0.5, C = 0.4;
    msd_body base;
    msd_link link;
    memset(&base, 0, sizeof(base));
    memset(&link, 0, sizeof(link));
    base.mass = m0;
    diag(base.inertia, 20.0, 25.0, 30.0);
    link.body.mass = m1;
    link.body.com[0] = l;
    diag(link.body.inertia, A, B, C);
    link.b[0] = L;
    link.q[0] = 1.0;
    link.axis[2] = 1.0;
    msd_model m;
    CHECK_STATUS(msd_model_build(&m, &base, &link, 1), MSD_OK);
    const double r0[3] = {0.0, 0.0, 0.0}, q0[4] = {1.0, 0.0, 0.0, 0.0};
    for (int t = 0; t < 9; ++t) {
        const double th = -2.8 + 0.7 * t, c = cos(th), s = sin(th);
        const double x = L + l * c, y = l * s;
        msd_state st;
        CHECK_STATUS(msd_state_set(&m, r0, q0, &th, NULL, 0.0, &st), MSD_OK);
        double M[7 * 7];
        CHECK_STATUS(msd_mass_matrix(&m, &st, &work, M), MSD_OK);
        /* R diag(A, B, C) R^T for R = Rz(t) */
        const double Ixx = A * c * c + B * s * s, Iyy = A * s * s + B * c * c,
                     Ixy = (A - B) * c * s;
        const double ref[7][7] = {
            {m0 + m1, 0.0, 0.0, 0.0, 0.0, -m1 * y, -m1 * l * s},
            {0.0, m0 + m1, 0.0, 0.0, 0.0, m1 * x, m1 * l * c},
            {0.0, 0.0, m0 + m1, m1 * y, -m1 * x, 0.0, 0.0},
            {0.0, 0.0, m1 * y, 20.0 + Ixx + m1 * y * y, Ixy - m1 * x * y, 0.0, 0.0},
            {0.0, 0.0, -m1 * x, Ixy - m1 * x * y, 25.0 + Iyy + m1 * x * x, 0.0, 0.0},
            {-m1 * y, m1 * x, 0.0, 0.0, 0.0, 30.0 + C + m1 * (x * x + y * y),
             C + m1 * l * (L * c + l)},
            {-m1 * l * s, m1 * l * c, 0.0, 0.0, 0.0, C + m1 * l * (L * c + l), C + m1 * l * l}};
        for (int i = 0; i < 7; ++i) {
            for (int j = 0; j < 7; ++j) {
                CHECK_CLOSE(M[i * 7 + j], ref[i][j], 1e-14, m0);
            }
        }
    }
}

static void random_chain(uint64_t seed, int n, int axes, msd_body *base, msd_link *links,
                         msd_model *m, msd_state *s, msd_rates *v)
{
    tu_rng r = {seed};
    tu_random_model(&r, n, axes, base, links);
    CHECK_STATUS(msd_model_build(m, base, links, n), MSD_OK);
    double pos[3], q[4], theta[MSD_MAX_LINKS];
    for (int i = 0; i < 3; ++i) {
        pos[i] = tu_uniform(&r, -10.0, 10.0);
    }
    tu_random_quat(&r, q);
    for (int k = 0; k < n; ++k) {
        theta[k] = tu_uniform(&r, -3.0, 3.0);
    }
    tu_random_rates(&r, n, 0.5, v);
    CHECK_STATUS(msd_state_set(m, pos, q, theta, v, 0.0, s), MSD_OK);
}

/* M = sum over bodies of J_v^T m J_v + J_w^T I J_w, N = 0..MSD_MAX_LINKS, every kind of axes. */
static void mass_matrix_is_the_sum_of_the_bodies_kinetic_energies(void)
{
    const int axes[4] = {TU_AXES_RANDOM, TU_AXES_COORDINATE, TU_AXES_MIXED, TU_AXES_ALIGNED};
    for (int a = 0; a < 4; ++a) {
        for (int n = 0; n <= MSD_MAX_LINKS; ++n) {
            msd_body base;
            msd_link links[MSD_MAX_LINKS];
            msd_model m;
            msd_state s;
            msd_rates v;
            random_chain(1000 * (uint64_t)a + (uint64_t)n, n, axes[a], &base, links, &m, &s, &v);
            ref_chain c;
            ref_chain_of(&base, links, n, s.theta, &c);
            const int dof = 6 + n;
            static double M[MSD_MAX_DOF * MSD_MAX_DOF], ref[MSD_MAX_DOF * MSD_MAX_DOF];
            CHECK_STATUS(msd_mass_matrix(&m, &s, &work, M), MSD_OK);
            ref_mass_matrix(&c, ref);
            double scale = 0.0;
            for (int i = 0; i < dof; ++i) {
                scale = fmax(scale, fabs(ref[i * dof + i]));
            }
            int bad = 0;
            for (int i = 0; i < dof * dof; ++i) {
                bad += !(fabs(M[i] - ref[i]) <= 1e-12 * scale);
            }
            CHECK_MSG(bad == 0, "axes %d, N = %d: %d entries off", a, n, bad);
        }
    }
}

/* M = M^T exactly, M = L L^T with positive pivots, and 1/2 V^T M V = msd_kinetic_energy. */
static void mass_matrix_is_symmetric_positive_definite_and_gives_the_energy(void)
{
    for (int n = 0; n <= MSD_MAX_LINKS; n += 2) {
        msd_body base;
        msd_link links[MSD_MAX_LINKS];
        msd_model m;
        msd_state s;
        msd_rates v;
        random_chain(77 + (uint64_t)n, n, TU_AXES_RANDOM, &base, links, &m, &s, &v);
        const int dof = 6 + n;
        static double M[MSD_MAX_DOF * MSD_MAX_DOF], Lc[MSD_MAX_DOF * MSD_MAX_DOF];
        CHECK_STATUS(msd_mass_matrix(&m, &s, NULL, M), MSD_OK);
        int asym = 0, pivots_ok = 1;
        for (int i = 0; i < dof; ++i) {
            for (int j = 0; j < dof; ++j) {
                asym += M[i * dof + j] != M[j * dof + i];
            }
        }
        CHECK_MSG(asym == 0, "N = %d: %d entries differ from their transposes", n, asym);
        memset(Lc, 0, sizeof(Lc));
        for (int j = 0; j < dof; ++j) {
            double d = M[j * dof + j];
            for (int k = 0; k < j; ++k) {
                d -= Lc[j * dof + k] * Lc[j * dof + k];
            }
            pivots_ok &= d > 0.0;
            Lc[j * dof + j] = sqrt(fmax(d, 0.0));
            for (int i = j + 1; i < dof; ++i) {
                double x = M[i * dof + j];
                for (int k = 0; k < j; ++k) {
                    x -= Lc[i * dof + k] * Lc[j * dof + k];
                }
                Lc[i * dof + j] = Lc[j * dof + j] > 0.0 ? x / Lc[j * dof + j] : 0.0;
            }
        }
        CHECK_MSG(pivots_ok, "N = %d: a pivot <= 0", n);
        double V[MSD_MAX_DOF], e = 0.0, T;
        for (int i = 0; i < 3; ++i) {
            V[i] = v.v_base[i];
            V[3 + i] = v.w_base[i];
        }
        for (int k = 0; k < n; ++k) {
            V[6 + k] = v.thetadot[k];
        }
        for (int i = 0; i < dof; ++i) {
            for (int j = 0; j < dof; ++j) {
                e += 0.5 * V[i] * M[i * dof + j] * V[j];
            }
        }
        CHECK_STATUS(msd_kinetic_energy(&m, &s, &work, &T), MSD_OK);
        CHECK_CLOSE(T, e, 1e-12, 1.0);
    }
}

/* kappa_1 of the dof x dof matrix A (row-major), by Gauss-Jordan inversion with partial
 * pivoting in long double: the exact value the estimates are checked against. */
static double exact_cond1(const double *A, int dof, int scaled)
{
    static long double a[MSD_MAX_DOF][2 * MSD_MAX_DOF];
    double d[MSD_MAX_DOF];
    for (int i = 0; i < dof; ++i) {
        d[i] = scaled ? 1.0 / sqrt(A[i * dof + i]) : 1.0;
    }
    long double norm = 0.0L;
    for (int j = 0; j < dof; ++j) {
        long double c = 0.0L;
        for (int i = 0; i < dof; ++i) {
            a[i][j] = (long double)A[i * dof + j] * d[i] * d[j];
            a[i][dof + j] = i == j ? 1.0L : 0.0L;
            c += fabsl(a[i][j]);
        }
        norm = c > norm ? c : norm;
    }
    for (int c = 0; c < dof; ++c) {
        int p = c;
        for (int i = c + 1; i < dof; ++i) {
            if (fabsl(a[i][c]) > fabsl(a[p][c])) {
                p = i;
            }
        }
        for (int j = 0; j < 2 * dof; ++j) {
            const long double t = a[c][j];
            a[c][j] = a[p][j];
            a[p][j] = t;
        }
        const long double piv = a[c][c];
        for (int j = 0; j < 2 * dof; ++j) {
            a[c][j] /= piv;
        }
        for (int i = 0; i < dof; ++i) {
            if (i != c) {
                const long double f = a[i][c];
                for (int j = 0; j < 2 * dof; ++j) {
                    a[i][j] -= f * a[c][j];
                }
            }
        }
    }
    long double inorm = 0.0L;
    for (int j = 0; j < dof; ++j) {
        long double c = 0.0L;
        for (int i = 0; i < dof; ++i) {
            c += fabsl(a[i][dof + j]);
        }
        inorm = c > inorm ? c : inorm;
    }
    return (double)(norm * inorm);
}

/* msd_mass_matrix_condition against kappa_1 of M and of its unit-diagonal scaling computed
 * independently (Gauss-Jordan in long double): to 1e-12 relative on random chains of every
 * size and axis kind and on random trees with slides (kappa up to ~1e5), to kappa * 1e-14 on two joints on one axis with an
 * ever lighter body between them (the condition grows as 1 / its mass), and the bad input. */
static void condition_numbers_match_an_independent_computation(void)
{
    static msd_model m;
    double worst_ratio = 0.0, kmin = INFINITY, kmax = 0.0;
    int cases = 0;
    for (int n = 0; n <= MSD_MAX_LINKS; ++n) {
        for (int axes = 0; axes < 4; ++axes) {
            msd_body base;
            msd_link links[MSD_MAX_LINKS];
            msd_state s;
            msd_rates v;
            random_chain(0xC0DEu + 131u * (uint64_t)n + (uint64_t)axes, n, axes, &base, links, &m,
                         &s, &v);
            const int dof = 6 + n;
            static double M[MSD_MAX_DOF * MSD_MAX_DOF];
            CHECK_STATUS(msd_mass_matrix(&m, &s, NULL, M), MSD_OK);
            const double ke = exact_cond1(M, dof, 0), kse = exact_cond1(M, dof, 1);
            double k = 0.0, ks = 0.0, k_only = 0.0;
            CHECK_STATUS(msd_mass_matrix_condition(&m, &s, &work, &ks, &k), MSD_OK);
            CHECK_STATUS(msd_mass_matrix_condition(&m, &s, NULL, NULL, &k_only), MSD_OK);
            CHECK(k_only == k);
            CHECK_MSG(fabs(k - ke) <= 1e-12 * ke, "n %d: cond %.17g exact %.17g", n, k, ke);
            CHECK_MSG(fabs(ks - kse) <= 1e-12 * kse, "n %d: scaled cond %.17g exact %.17g", n, ks,
                      kse);
            worst_ratio = fmax(worst_ratio, fmax(fabs(k - ke) / ke, fabs(ks - kse) / kse));
            if (n > 0) {
                kmin = fmin(kmin, ks);
                kmax = fmax(kmax, ks);
            }
            ++cases;
        }
    }
    /* random trees with prismatic joints (parents drawn before each child, every third joint
     * a slide) */
    for (int trial = 0; trial < 24; ++trial) {
        const int n = 2 + trial % (MSD_MAX_LINKS - 1);
        tu_rng r = {900u + (uint64_t)trial};
        msd_body base;
        msd_link links[MSD_MAX_LINKS];
        int parent[MSD_MAX_LINKS];
        tu_random_model(&r, n, TU_AXES_RANDOM, &base, links);
        for (int k = 0; k < n; ++k) {
            parent[k] = (int)(tu_uniform(&r, 0.0, 1.0) * (k + 1)) % (k + 1);
            links[k].type = k % 3 == 2 ? MSD_JOINT_PRISMATIC : MSD_JOINT_REVOLUTE;
        }
        CHECK_STATUS(msd_model_build_tree(&m, &base, links, parent, n), MSD_OK);
        double theta[MSD_MAX_LINKS], pos[3] = {0.0, 0.0, 0.0}, q[4];
        tu_random_quat(&r, q);
        for (int k = 0; k < n; ++k) {
            theta[k] = tu_uniform(&r, -1.0, 1.0);
        }
        msd_state s;
        CHECK_STATUS(msd_state_set(&m, pos, q, theta, NULL, 0.0, &s), MSD_OK);
        const int dof = 6 + n;
        static double M[MSD_MAX_DOF * MSD_MAX_DOF];
        CHECK_STATUS(msd_mass_matrix(&m, &s, NULL, M), MSD_OK);
        const double ke = exact_cond1(M, dof, 0), kse = exact_cond1(M, dof, 1);
        double k = 0.0, ks = 0.0;
        CHECK_STATUS(msd_mass_matrix_condition(&m, &s, &work, &ks, &k), MSD_OK);
        CHECK_MSG(fabs(k - ke) <= 1e-12 * ke, "tree n %d: cond %.17g exact %.17g", n, k, ke);
        CHECK_MSG(fabs(ks - kse) <= 1e-12 * kse, "tree n %d: scaled %.17g exact %.17g", n, ks,
                  kse);
        worst_ratio = fmax(worst_ratio, fmax(fabs(k - ke) / ke, fabs(ks - kse) / kse));
        kmin = fmin(kmin, ks);
        kmax = fmax(kmax, ks);
        ++cases;
    }
    /* msd.h: random arms of 1..16 links have scaled condition numbers of 10 to 1e5 */
    CHECK_MSG(kmin >= 10.0 && kmax <= 1e5, "scaled condition over the random models %.3g..%.3g",
              kmin, kmax);
    /* msd.h: a light body at the tip does not raise the scaled condition number (the scaling
     * absorbs it), while the unscaled one grows as 1 / its mass */
    {
        msd_body base;
        msd_link links[4];
        msd_state s;
        msd_rates v;
        double ks0 = 0.0, k0 = 0.0;
        for (int e = 0; e <= 10; e += 5) {
            random_chain(31u, 4, 0, &base, links, &m, &s, &v);
            links[3].body.mass *= pow(10.0, -e);
            for (int i = 0; i < 3; ++i) {
                for (int j = 0; j < 3; ++j) {
                    links[3].body.inertia[i][j] *= pow(10.0, -e);
                }
            }
            CHECK_STATUS(msd_model_build(&m, &base, links, 4), MSD_OK);
            double ks = 0.0, k = 0.0;
            CHECK_STATUS(msd_mass_matrix_condition(&m, &s, &work, &ks, &k), MSD_OK);
            if (e == 0) {
                ks0 = ks;
                k0 = k;
            } else {
                CHECK_MSG(ks <= 2.0 * ks0, "tip 1e-%d: scaled %.3g against %.3g", e, ks, ks0);
                CHECK_MSG(k >= 1e-2 * pow(10.0, e) * k0, "tip 1e-%d: unscaled %.3g against %.3g",
                          e, k, k0);
            }
        }
    }
    /* two joints on one axis through one point, the body between them ever lighter: the two
     * joint rates become indistinguishable, and the scaled condition grows as 1 / its mass
     * (a light tip alone does not: the scaling absorbs it) */
    double last = 0.0;
    for (int e = 0; e <= 12; e += 3) {
        msd_body base;
        msd_link links[3];
        msd_state s;
        msd_rates v;
        random_chain(77u, 3, 0, &base, links, &m, &s, &v);
        links[1].b[0] = links[1].b[1] = links[1].b[2] = 0.0;
        links[1].q[0] = 1.0;
        links[1].q[1] = links[1].q[2] = links[1].q[3] = 0.0;
        for (int i = 0; i < 3; ++i) {
            links[1].axis[i] = links[0].axis[i];
        }
        links[0].body.mass *= pow(10.0, -e);
        for (int i = 0; i < 3; ++i) {
            links[0].body.com[i] = 0.0;
            for (int j = 0; j < 3; ++j) {
                links[0].body.inertia[i][j] *= pow(10.0, -e);
            }
        }
        CHECK_STATUS(msd_model_build(&m, &base, links, 3), MSD_OK);
        double ks = -1.0;
        if (e == 12) { /* 1e-12: beyond the factorisation's pivot test, as for msd_state_set */
            CHECK_STATUS(msd_mass_matrix_condition(&m, &s, &work, &ks, NULL), MSD_ERR_SINGULAR);
            CHECK(ks == -1.0);
            msd_state t;
            CHECK_STATUS(msd_state_set(&m, s.r_inertial, s.q_base, s.theta, NULL, 0.0, &t),
                         MSD_ERR_SINGULAR);
            break;
        }
        CHECK_STATUS(msd_mass_matrix_condition(&m, &s, &work, &ks, NULL), MSD_OK);
        static double M[9 * 9];
        CHECK_STATUS(msd_mass_matrix(&m, &s, NULL, M), MSD_OK);
        const double kse = exact_cond1(M, 9, 1);
        CHECK_MSG(fabs(ks - kse) <= 1e-14 * kse * kse, "1e-%d: %.17g exact %.17g", e, ks, kse);
        if (e > 0) {
            CHECK_MSG(ks > 300.0 * last, "1e-%d: %.6g after %.6g", e, ks, last);
        }
        last = ks;
    }
    printf("  %d random chains and trees (scaled condition %.3g..%.3g): largest relative "
           "difference from the independent value %.3g; two joints on one axis with 1e-9 of a "
           "body between them: scaled condition %.3g\n",
           cases, kmin, kmax, worst_ratio, last);
    /* bad input */
    msd_body base;
    msd_link links[2];
    msd_state s;
    msd_rates v;
    random_chain(5u, 2, 0, &base, links, &m, &s, &v);
    double k = 1.0;
    CHECK_STATUS(msd_mass_matrix_condition(&m, &s, &work, NULL, NULL), MSD_ERR_NULL);
    CHECK_STATUS(msd_mass_matrix_condition(NULL, &s, &work, &k, NULL), MSD_ERR_NULL);
    CHECK_STATUS(msd_mass_matrix_condition(&m, NULL, &work, &k, NULL), MSD_ERR_NULL);
    CHECK_STATUS(msd_mass_matrix_condition(&m, &s, &work, (double *)(void *)&work, NULL),
                 MSD_ERR_ALIAS);
    CHECK_STATUS(msd_mass_matrix_condition(&m, &s, &work, NULL, (double *)(void *)&work),
                 MSD_ERR_ALIAS);
    msd_state bad = s;
    bad.theta[0] = NAN;
    CHECK_STATUS(msd_mass_matrix_condition(&m, &bad, &work, &k, NULL), MSD_ERR_NONFINITE);
    CHECK(k == 1.0);
    msd_model z;
    memset(&z, 0, sizeof(z));
    CHECK_STATUS(msd_mass_matrix_condition(&z, &s, &work, &k, NULL), MSD_ERR_MODEL);
    CHECK(k == 1.0);
}

int main(void)
{
    RUN(mass_matrix_of_a_base_and_one_link_in_closed_form);
    RUN(mass_matrix_is_the_sum_of_the_bodies_kinetic_energies);
    RUN(mass_matrix_is_symmetric_positive_definite_and_gives_the_energy);
    RUN(condition_numbers_match_an_independent_computation);
    return TU_RESULT();
}
