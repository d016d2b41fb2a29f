/* test_mass_properties.c - the mass-properties room (src/mass_properties.c): the composite
 * mass, first and second moments of bodies k..N, seen through msd_model_mass,
 * msd_center_of_mass and msd_axial_inertias, against sums written here from the chain of the
 * user's inputs: the total mass is the sum of the masses, the centre of mass the mass-weighted
 * mean, and J^a_k = a_k . J_k a_k by the parallel-axis theorem,
 * J_k = sum_{i >= k} (I_i + m_i (|d_i|^2 1 - d_i d_i^T)), d_i = rc_i - O_k. */
#include "test_chains.h"

static msd_work work;

static void random_chain(uint64_t seed, int n, int axes, msd_body *base, msd_link *links,
                         msd_model *m, msd_state *s)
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
    msd_rates v;
    tu_random_rates(&r, n, 0.5, &v);
    CHECK_STATUS(msd_state_set(m, pos, q, theta, &v, 0.0, s), MSD_OK);
}

static void composite_mass_and_centre_of_mass_are_the_sums_over_the_bodies(void)
{
    const int axes[3] = {TU_AXES_RANDOM, TU_AXES_ALIGNED, TU_AXES_MIXED};
    for (int a = 0; a < 3; ++a) {
        for (int n = 0; n <= MSD_MAX_LINKS; n += 3) {
            msd_body base;
            msd_link links[MSD_MAX_LINKS];
            msd_model m;
            msd_state s;
            random_chain(50 + 20 * (uint64_t)a + (uint64_t)n, n, axes[a], &base, links, &m, &s);
            ref_chain c;
            ref_chain_of(&base, links, n, s.theta, &c);
            double M = 0.0, first[3] = {0.0, 0.0, 0.0}, reach = 1.0;
            for (int k = 0; k <= n; ++k) {
                M += c.mass[k];
                for (int i = 0; i < 3; ++i) {
                    first[i] += c.mass[k] * c.rc[k][i];
                }
                reach = fmax(reach, norm(c.rc[k]));
            }
            CHECK_CLOSE(msd_model_mass(&m), M, 1e-15, 1.0);
            double r_cm[3];
            CHECK_STATUS(msd_center_of_mass(&m, &s, &work, r_cm, NULL), MSD_OK);
            for (int i = 0; i < 3; ++i) {
                CHECK_CLOSE(r_cm[i], first[i] / M, 1e-13, reach);
            }
        }
    }
}

/* J^a_k by the parallel-axis theorem about joint k's axis through O_k. */
static void axial_inertias_follow_the_parallel_axis_theorem(void)
{
    const int axes[3] = {TU_AXES_RANDOM, TU_AXES_COORDINATE, TU_AXES_ALIGNED};
    for (int a = 0; a < 3; ++a) {
        for (int meth = MSD_RATES_CHOLESKY; meth <= MSD_RATES_ARTICULATED; ++meth) {
            const int n = MSD_MAX_LINKS < 9 ? MSD_MAX_LINKS : 9;
            msd_body base;
            msd_link links[MSD_MAX_LINKS];
            msd_model m;
            msd_state s;
            random_chain(90 + 2 * (uint64_t)a + (uint64_t)meth, n, axes[a], &base, links, &m,
                         &s);
            CHECK_STATUS(msd_model_set_rates_method(&m, (msd_rates_method)meth), MSD_OK);
            ref_chain c;
            ref_chain_of(&base, links, n, s.theta, &c);
            double Ja[MSD_MAX_LINKS];
            CHECK_STATUS(msd_axial_inertias(&m, &s, &work, Ja), MSD_OK);
            for (int k = 1; k <= n; ++k) {
                double J = 0.0, scale = 0.0;
                for (int i = k; i <= n; ++i) {
                    double d[3], Ia[3];
                    for (int j = 0; j < 3; ++j) {
                        d[j] = c.rc[i][j] - c.p[k][j];
                    }
                    mat_vec(c.I[i], c.a[k], Ia);
                    const double ad = dot(c.a[k], d);
                    J += dot(c.a[k], Ia) + c.mass[i] * (dot(d, d) - ad * ad);
                    scale += c.I[i][0][0] + c.I[i][1][1] + c.I[i][2][2] + c.mass[i] * dot(d, d);
                }
                CHECK_CLOSE(Ja[k - 1], J, 1e-13, scale);
            }
        }
    }
}

/* One point-like body at distance l from one joint axis, on a base: J^a = I_zz + m l^2. */
static void axial_inertia_of_one_offset_body_is_i_plus_m_l_squared(void)
{
    msd_body base;
    msd_link link;
    memset(&base, 0, sizeof(base));
    memset(&link, 0, sizeof(link));
    base.mass = 100.0;
    diag(base.inertia, 10.0, 11.0, 12.0);
    link.body.mass = 3.0;
    link.body.com[0] = 0.8;
    link.body.com[2] = 0.25; /* along the axis: no contribution */
    diag(link.body.inertia, 0.1, 0.2, 0.15);
    link.b[1] = 0.4;
    link.q[0] = 1.0;
    link.axis[2] = 1.0;
    msd_model m;
    CHECK_STATUS(msd_model_build(&m, &base, &link, 1), MSD_OK);
    const double r0[3] = {0.0, 0.0, 0.0}, q0[4] = {1.0, 0.0, 0.0, 0.0};
    for (int t = 0; t < 8; ++t) {
        const double theta = 0.9 * t - 3.0;
        msd_state s;
        CHECK_STATUS(msd_state_set(&m, r0, q0, &theta, NULL, 0.0, &s), MSD_OK);
        double Ja;
        CHECK_STATUS(msd_axial_inertias(&m, &s, NULL, &Ja), MSD_OK);
        CHECK_CLOSE(Ja, 0.15 + 3.0 * 0.8 * 0.8, 1e-15, 1.0);
    }
}

/* The system centre of mass from the chain of msd_joint_rotation agrees with the library's
 * composites (msd_center_of_mass), for every kind of axes and fixed rotation (aligned joints
 * with 90- and 180-degree turns, a gamma turn on joint 1), in both state forms. */
static void joint_rotations_chain_to_the_libraries_centre_of_mass(void)
{
    const int axes[4] = {TU_AXES_RANDOM, TU_AXES_COORDINATE, TU_AXES_MIXED, TU_AXES_ALIGNED};
    for (int a = 0; a < 4; ++a) {
        for (int n = 1; n <= 9; n += 4) {
            msd_model m;
            msd_state s;
            random_system(200 + 10 * (uint64_t)a + (uint64_t)n, n, axes[a], &m, &s);
            chain c;
            chain_of(&m, s.theta, &c);
            double first[3] = {0.0, 0.0, 0.0}, reach = 0.0;
            for (int k = 0; k <= n; ++k) {
                double rc[3];
                mat_vec(c.R[k], body_of(&m, k)->com, rc);
                for (int i = 0; i < 3; ++i) {
                    first[i] += body_of(&m, k)->mass * (c.p[k][i] + rc[i]);
                }
                reach = fmax(reach, norm(c.p[k]) + norm(body_of(&m, k)->com));
            }
            const double M = msd_model_mass(&m);
            double r_cm[3], v_cm[3], r_cm2[3], v_cm2[3];
            CHECK_STATUS(msd_center_of_mass(&m, &s, &work, r_cm, v_cm), MSD_OK);
            for (int i = 0; i < 3; ++i) {
                CHECK_CLOSE(r_cm[i], first[i] / M, 1e-13, reach);
                CHECK(v_cm[i] == s.P0[i] / M);
            }
            /* the same physical state in the ORBIT form: same centre of mass and velocity */
            msd_state o = s;
            CHECK_STATUS(msd_state_convert(&m, &o, MSD_FORM_ORBIT), MSD_OK);
            CHECK(o.form == MSD_FORM_ORBIT);
            CHECK_STATUS(msd_center_of_mass(&m, &o, NULL, r_cm2, v_cm2), MSD_OK);
            for (int i = 0; i < 3; ++i) {
                CHECK_CLOSE(r_cm2[i], r_cm[i], 1e-12, reach);
                CHECK_CLOSE(v_cm2[i], v_cm[i], 1e-12, norm(v_cm) + 1e-3);
            }
        }
    }
}

static void axial_inertias_check_their_arguments(void)
{
    msd_model m;
    msd_state s;
    random_system(1100, 5, TU_AXES_RANDOM, &m, &s);
    double Ja[MSD_MAX_LINKS], Ja2[MSD_MAX_LINKS];
    fill(Ja, sizeof(Ja));
    msd_state bad = s;
    bad.Ha[4] = INFINITY;
    CHECK_STATUS(msd_axial_inertias(&m, &bad, &work, Ja), MSD_ERR_NONFINITE);
    bad = s;
    bad.q_base[0] += 0.5;
    CHECK_STATUS(msd_axial_inertias(&m, &bad, &work, Ja), MSD_ERR_QUATERNION);
    CHECK_STATUS(msd_axial_inertias(&m, &s, &work, NULL), MSD_ERR_NULL);
    CHECK(untouched(Ja, sizeof(Ja)));
    CHECK_STATUS(msd_axial_inertias(&m, &s, &work, Ja), MSD_OK);
    CHECK_STATUS(msd_axial_inertias(&m, &s, NULL, Ja2), MSD_OK);
    CHECK(memcmp(Ja, Ja2, sizeof(double) * (size_t)m.n) == 0);
    CHECK(untouched(&Ja[m.n], sizeof(double) * (size_t)(MSD_MAX_LINKS - m.n)));
    for (int k = 0; k < m.n; ++k) {
        CHECK(Ja[k] > 0.0);
    }
}

int main(void)
{
    RUN(composite_mass_and_centre_of_mass_are_the_sums_over_the_bodies);
    RUN(axial_inertias_follow_the_parallel_axis_theorem);
    RUN(axial_inertia_of_one_offset_body_is_i_plus_m_l_squared);
    RUN(joint_rotations_chain_to_the_libraries_centre_of_mass);
    RUN(axial_inertias_check_their_arguments);
    return TU_RESULT();
}
