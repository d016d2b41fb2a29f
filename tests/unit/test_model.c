/* test_model.c - model building (src/model.c, src/frames.c): rebuilding a model from its own
 * fields gives the same model bit for bit; the internal joint frames reproduce the user's joint
 * rotations, U_{k-1}^T A_k U_k = Rz(gamma) Rx(alpha) Rz(theta + offset), for random, coordinate
 * and 90-degree-aligned geometries, also over trees (U_p^T A_k U_k for the parent p, gamma = 0
 * for every first child of a link) and for prismatic joints (constant A'_k, the slide direction
 * A'_k e_z); axisymmetric inertias are accepted in any orientation; the setters refuse a model
 * that was not built. */
#include "msd_internal.h"
#include "test_chains.h"

static void rebuilding_a_model_from_its_fields_is_bit_identical(void)
{
    tu_rng r = {31337};
    int identical = 0, total = 0;
    for (int trial = 0; trial < 500; ++trial) {
        const int n = (int)(tu_next(&r) % (MSD_MAX_LINKS + 1));
        msd_body base;
        msd_link links[MSD_MAX_LINKS];
        tu_random_model(&r, n, trial % 4, &base, links);
        msd_model a, b;
        CHECK_STATUS(msd_model_build(&a, &base, links, n), MSD_OK);
        CHECK_STATUS(msd_model_build(&b, &a.base, a.link, a.n), MSD_OK);
        identical += memcmp(&a, &b, sizeof(a)) == 0;
        ++total;
    }
    CHECK_MSG(identical == total, "%d of %d rebuilt models differ", total - identical, total);
}

/* internal A'_k from the factored form, as a matrix */
static void internal_rotation(const msd_model *m, int k, double theta, double A[3][3])
{
    msd_work w;
    double th[MSD_MAX_LINKS] = {0};
    th[k - 1] = theta;
    msd_stage_rotations(m, th, &w);
    for (int j = 0; j < 3; ++j) {
        const double e[3] = {j == 0, j == 1, j == 2};
        double col[3];
        joint_apply(m, &w, k, e, col);
        for (int i = 0; i < 3; ++i) {
            A[i][j] = col[i];
        }
    }
}

static void internal_frames_reproduce_the_joint_rotations(void)
{
    tu_rng r = {4711};
    double worst = 0.0;
    for (int trial = 0; trial < 200; ++trial) {
        const int n = 1 + (int)(tu_next(&r) % MSD_MAX_LINKS);
        msd_body base;
        msd_link links[MSD_MAX_LINKS];
        tu_random_model(&r, n, trial % 4, &base, links);
        msd_model m;
        CHECK_STATUS(msd_model_build(&m, &base, links, n), MSD_OK);
        for (int k = 1; k <= n; ++k) {
            const double theta = tu_uniform(&r, -3.0, 3.0);
            double A[3][3], Ai[3][3];
            CHECK_STATUS(msd_joint_rotation(&m, k, theta, A), MSD_OK);
            internal_rotation(&m, k, theta, Ai);
            /* U_{k-1} A'_k U_k^T must equal A_k */
            for (int i = 0; i < 3; ++i) {
                for (int j = 0; j < 3; ++j) {
                    double s = 0.0;
                    for (int a = 0; a < 3; ++a) {
                        for (int b = 0; b < 3; ++b) {
                            s += m.U[k - 1].m[i][a] * Ai[a][b] * m.U[k].m[j][b];
                        }
                    }
                    worst = fmax(worst, fabs(s - A[i][j]));
                }
            }
            /* the internal axis is z: U_k e_z is the user's axis */
            for (int i = 0; i < 3; ++i) {
                worst = fmax(worst, fabs(m.U[k].m[i][2] - m.axis[k][i]));
            }
            if (k >= 2) {
                CHECK(m.turn_gamma[k].kind == MSD_TURN_0);
            }
        }
    }
    printf("  worst |U A' U^T - A| = %.2e\n", worst);
    CHECK(worst < 3e-14);
}

/* Over a tree the frames are those of each link's parent: U_p A'_k U_k^T = A_k, and the z turn
 * is absorbed into the parent for its first child only. Prismatic joints: A'_k is constant
 * and slide_int[k] = A'_k e_z is U_p^T of the user's slide direction R(q_k) axis_k. */
static void tree_frames_reproduce_the_joint_rotations(void)
{
    tu_rng r = {8086};
    double worst = 0.0;
    for (int trial = 0; trial < 200; ++trial) {
        const int n = 1 + (int)(tu_next(&r) % MSD_MAX_LINKS);
        msd_body base;
        msd_link links[MSD_MAX_LINKS];
        int parent[MSD_MAX_LINKS];
        tu_random_model(&r, n, trial % 4, &base, links);
        for (int k = 1; k <= n; ++k) {
            parent[k - 1] = (int)(tu_next(&r) % (unsigned)k);
            links[k - 1].type = (tu_next(&r) % 3) == 0 ? MSD_JOINT_PRISMATIC : MSD_JOINT_REVOLUTE;
        }
        msd_model m;
        CHECK_STATUS(msd_model_build_tree(&m, &base, links, parent, n), MSD_OK);
        int first_seen[MSD_MAX_LINKS + 1] = {0};
        for (int k = 1; k <= n; ++k) {
            const int p = parent[k - 1];
            const int prismatic = links[k - 1].type == MSD_JOINT_PRISMATIC;
            const double theta = tu_uniform(&r, -3.0, 3.0);
            double A[3][3], Ai[3][3];
            CHECK_STATUS(msd_joint_rotation(&m, k, theta, A), MSD_OK);
            internal_rotation(&m, k, theta, Ai);
            for (int i = 0; i < 3; ++i) {
                for (int j = 0; j < 3; ++j) {
                    double s = 0.0;
                    for (int a = 0; a < 3; ++a) {
                        for (int b = 0; b < 3; ++b) {
                            s += m.U[p].m[i][a] * Ai[a][b] * m.U[k].m[j][b];
                        }
                    }
                    /* a prismatic joint does not turn: A_k = R(q_k) at any theta */
                    const double want = prismatic ? m.R_fixed[k].m[i][j] : A[i][j];
                    worst = fmax(worst, fabs(s - want));
                    worst = fmax(worst, fabs(A[i][j] - (prismatic ? m.R_fixed[k].m[i][j] : A[i][j])));
                }
                worst = fmax(worst, fabs(m.U[k].m[i][2] - m.axis[k][i]));
            }
            if (prismatic) {
                double s_user[3], s_int[3];
                for (int i = 0; i < 3; ++i) {
                    s_user[i] = m.R_fixed[k].m[i][0] * m.axis[k][0] +
                                m.R_fixed[k].m[i][1] * m.axis[k][1] +
                                m.R_fixed[k].m[i][2] * m.axis[k][2];
                }
                for (int i = 0; i < 3; ++i) {
                    s_int[i] = m.U[p].m[0][i] * s_user[0] + m.U[p].m[1][i] * s_user[1] +
                               m.U[p].m[2][i] * s_user[2];
                    worst = fmax(worst, fabs(s_int[i] - m.slide_int[k][i]));
                }
            }
            if (p >= 1 && !first_seen[p]) {
                CHECK(m.turn_gamma[k].kind == MSD_TURN_0);
            }
            first_seen[p] = 1;
        }
    }
    printf("  worst |U_p A' U^T - A|, |slide - U_p^T R a| = %.2e\n", worst);
    CHECK(worst < 3e-14);
}

/* Aligned geometries give exact permutation turns (no multiplications). */
static void aligned_geometry_gives_exact_turns(void)
{
    tu_rng r = {99};
    int general = 0, total = 0;
    for (int trial = 0; trial < 100; ++trial) {
        msd_body base;
        msd_link links[6];
        tu_random_model(&r, 6, TU_AXES_ALIGNED, &base, links);
        msd_model m;
        CHECK_STATUS(msd_model_build(&m, &base, links, 6), MSD_OK);
        for (int k = 1; k <= 6; ++k) {
            general += m.turn_alpha[k].kind == MSD_TURN_GENERAL;
            general += m.turn_gamma[k].kind == MSD_TURN_GENERAL;
            total += 2;
        }
    }
    CHECK_MSG(general == 0, "%d of %d turns are general", general, total);
}

/* An axis is a coordinate axis only when its other two components are exactly 0 (msd.h, THE
 * MODEL AS GIVEN): 1e-300, a subnormal or an ulp off leaves it general, with the small
 * components kept in the kernels' axis; offsets of exact turns stay exact. */
static void nearly_coordinate_axes_are_not_snapped(void)
{
    const double tiny[4] = {1e-300, 4.9e-324, 2.2e-16, 1e-20};
    for (int i = 0; i < 4; ++i) {
        tu_rng r = {5};
        msd_body base;
        msd_link links[2];
        tu_random_model(&r, 2, TU_AXES_ALIGNED, &base, links);
        links[1].axis[0] = 1.0;
        links[1].axis[1] = tiny[i];
        links[1].axis[2] = 0.0;
        msd_model m;
        CHECK_STATUS(msd_model_build(&m, &base, links, 2), MSD_OK);
        CHECK_MSG(m.axis_kind[2] == MSD_AXIS_GENERAL, "axis (1, %g, 0): kind %d", tiny[i],
                  (int)m.axis_kind[2]);
        CHECK_MSG(m.axis[2][1] == tiny[i] && m.axis[2][0] == 1.0, "axis (1, %g, 0) stored as "
                  "(%.17g, %.17g, %g)", tiny[i], m.axis[2][0], m.axis[2][1], m.axis[2][2]);
        links[1].axis[1] = 0.0;
        CHECK_STATUS(msd_model_build(&m, &base, links, 2), MSD_OK);
        CHECK(m.axis_kind[2] == MSD_AXIS_X);
    }
}

/* An axis whose other components are subnormal, with the next joint on the exact coordinate
 * axis (fuzz_kinematics found (1 - u, 4.9e-324, 4.9e-324) behind a 120-degree turn: the two
 * axes a subnormal angle apart, the decomposition's tiny turn lost its length and M was off by
 * 499): the same mass matrix as with the exact coordinate axis, to round-off. */
static void axis_with_subnormal_components_is_accurate(void)
{
    tu_rng r = {17};
    msd_body base;
    msd_link links[3];
    tu_random_model(&r, 3, TU_AXES_RANDOM, &base, links);
    links[0].q[0] = links[0].q[1] = links[0].q[2] = links[0].q[3] = 0.5;
    links[1].q[0] = 1.0; /* joint 2 on the exact x axis, parallel to joint 1's to a subnormal */
    links[1].q[1] = links[1].q[2] = links[1].q[3] = 0.0;
    links[1].axis[0] = 1.0;
    links[1].axis[1] = links[1].axis[2] = 0.0;
    const double tiny[3] = {4.9406564584124654e-324, 1e-310, 1e-300};
    for (int i = 0; i < 3; ++i) {
        links[0].axis[0] = 0.99999999999999989;
        links[0].axis[1] = tiny[i];
        links[0].axis[2] = tiny[i];
        msd_model m, exact;
        CHECK_STATUS(msd_model_build(&m, &base, links, 3), MSD_OK);
        links[0].axis[1] = links[0].axis[2] = 0.0;
        CHECK_STATUS(msd_model_build(&exact, &base, links, 3), MSD_OK);
        const double pos[3] = {0.0, 0.0, 0.0}, q[4] = {1.0, 0.0, 0.0, 0.0};
        const double theta[3] = {0.3, -0.7, 1.1};
        msd_state s, se;
        CHECK_STATUS(msd_state_set(&m, pos, q, theta, NULL, 0.0, &s), MSD_OK);
        CHECK_STATUS(msd_state_set(&exact, pos, q, theta, NULL, 0.0, &se), MSD_OK);
        static double M[9 * 9], Me[9 * 9];
        CHECK_STATUS(msd_mass_matrix(&m, &s, NULL, M), MSD_OK);
        CHECK_STATUS(msd_mass_matrix(&exact, &se, NULL, Me), MSD_OK);
        double worst = 0.0, scale = 0.0;
        for (int e = 0; e < 81; ++e) {
            worst = fmax(worst, fabs(M[e] - Me[e]));
            scale = fmax(scale, fabs(Me[e]));
        }
        CHECK_MSG(worst <= 1e-14 * scale, "axis (1, %g, %g): M off by %.3g of %.3g", tiny[i],
                  tiny[i], worst, scale);
    }
}

/* ---- model validation ---- */

/* Axisymmetric bodies (two equal principal moments: cylinders, discs, a slender rod) and
 * laminae in any orientation are valid: the closed-form eigenvalues meet the edge of acos's
 * domain there. (A rod more slender than about 1e-8 is wrongly refused in most orientations:
 * tests/fuzz/repro_findings.c.) */
static void axisymmetric_inertias_in_any_orientation_are_accepted(void)
{
    const double principal[4][3] = {
        {1.0, 1.0, 1.5}, {1.5, 1.0, 1.0}, {1.0, 1.0, 2.0}, {0.3, 0.3, 3e-7}};
    tu_rng r = {900};
    int accepted = 0, tried = 0;
    for (int p = 0; p < 4; ++p) {
        for (int t = 0; t < 50; ++t) {
            double q[4], R[3][3];
            tu_random_quat(&r, q);
            tu_quat_matrix(q, R);
            msd_body b;
            memset(&b, 0, sizeof(b));
            b.mass = 2.0;
            for (int i = 0; i < 3; ++i) {
                for (int j = i; j < 3; ++j) {
                    double acc = 0.0;
                    for (int k = 0; k < 3; ++k) {
                        acc += R[i][k] * principal[p][k] * R[j][k];
                    }
                    b.inertia[i][j] = b.inertia[j][i] = acc;
                }
            }
            msd_model m;
            ++tried;
            accepted += msd_model_build(&m, &b, NULL, 0) == MSD_OK;
        }
    }
    CHECK_MSG(accepted == tried, "%d of %d rotated axisymmetric inertias accepted", accepted,
              tried);
}

static void setters_refuse_a_model_that_was_not_built(void)
{
    msd_model m;
    fill(&m, sizeof(m));
    CHECK_STATUS(msd_model_set_form(&m, MSD_FORM_ORBIT), MSD_ERR_MODEL);
    CHECK_STATUS(msd_model_set_rates_method(&m, MSD_RATES_ARTICULATED), MSD_ERR_MODEL);
    CHECK_STATUS(msd_model_set_form(NULL, MSD_FORM_ORBIT), MSD_ERR_NULL);
    CHECK(untouched(&m, sizeof(m)));
}

int main(void)
{
    RUN(rebuilding_a_model_from_its_fields_is_bit_identical);
    RUN(internal_frames_reproduce_the_joint_rotations);
    RUN(tree_frames_reproduce_the_joint_rotations);
    RUN(aligned_geometry_gives_exact_turns);
    RUN(nearly_coordinate_axes_are_not_snapped);
    RUN(axis_with_subnormal_components_is_accurate);
    RUN(axisymmetric_inertias_in_any_orientation_are_accepted);
    RUN(setters_refuse_a_model_that_was_not_built);
    return TU_RESULT();
}
