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

int main(void)
{
    RUN(mass_matrix_of_a_base_and_one_link_in_closed_form);
    RUN(mass_matrix_is_the_sum_of_the_bodies_kinetic_energies);
    RUN(mass_matrix_is_symmetric_positive_definite_and_gives_the_energy);
    return TU_RESULT();
}
