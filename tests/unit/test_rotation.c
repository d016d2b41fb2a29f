/* test_rotation.c - the rotation room (src/rotation.c; src/user_frames.c): the attitude quaternion's matrix and
 * the joint rotations A_k = R(q_k) Rot(axis_k, theta) of the user's frames, against Rodrigues'
 * formula written here; turns about a joint axis compose; every rotation is orthonormal with
 * determinant +1; argument checks. */
#include "test_chains.h"

/* A single body with its centre of mass at O_0, moving with v and w (base frame): its
 * inertial momenta are p = R(q) m v and h = R(q) I w (about the inertial origin with O_0 at
 * the origin), R(q) by Rodrigues from q's axis and angle. */
static void attitude_quaternion_turns_like_rodrigues_formula(void)
{
    tu_rng r = {11};
    for (int t = 0; t < 50; ++t) {
        msd_body b;
        memset(&b, 0, sizeof(b));
        tu_random_body(&r, 1.0, 10.0, &b);
        b.com[0] = b.com[1] = b.com[2] = 0.0;
        msd_model m;
        CHECK_STATUS(msd_model_build(&m, &b, NULL, 0), MSD_OK);
        double q[4], R[3][3];
        tu_random_quat(&r, q);
        quat_by_rodrigues(q, R);
        msd_rates v;
        tu_random_rates(&r, 0, 1.0, &v);
        const double r0[3] = {0.0, 0.0, 0.0};
        msd_state s;
        CHECK_STATUS(msd_state_set(&m, r0, q, NULL, &v, 0.0, &s), MSD_OK);
        double p[3], h[3], mv[3], Iw[3], p_ref[3], h_ref[3];
        CHECK_STATUS(msd_momentum_inertial(&m, &s, p, h), MSD_OK);
        for (int i = 0; i < 3; ++i) {
            mv[i] = b.mass * v.v_base[i];
        }
        mat_vec(b.inertia, v.w_base, Iw);
        mat_vec(R, mv, p_ref);
        mat_vec(R, Iw, h_ref);
        for (int i = 0; i < 3; ++i) {
            CHECK_CLOSE(p[i], p_ref[i], 1e-14, norm(mv));
            CHECK_CLOSE(h[i], h_ref[i], 1e-14, norm(Iw));
        }
    }
}

/* msd_joint_rotation(k, theta) = R(q_k) Rot(axis_k, theta), both factors by Rodrigues, for
 * random, coordinate and 90-degree-aligned joints and angles over several turns. */
static void joint_rotation_is_rodrigues_of_the_fixed_turn_and_the_joint_angle(void)
{
    const int axes[4] = {TU_AXES_RANDOM, TU_AXES_COORDINATE, TU_AXES_MIXED, TU_AXES_ALIGNED};
    for (int a = 0; a < 4; ++a) {
        tu_rng r = {20 + (uint64_t)a};
        msd_body base;
        msd_link links[MSD_MAX_LINKS];
        const int n = 8 < MSD_MAX_LINKS ? 8 : MSD_MAX_LINKS;
        tu_random_model(&r, n, axes[a], &base, links);
        msd_model m;
        CHECK_STATUS(msd_model_build(&m, &base, links, n), MSD_OK);
        for (int k = 1; k <= n; ++k) {
            const msd_link *l = &links[k - 1];
            const double na = norm(l->axis);
            const double ax[3] = {l->axis[0] / na, l->axis[1] / na, l->axis[2] / na};
            for (int t = 0; t < 5; ++t) {
                const double theta = tu_uniform(&r, -10.0, 10.0);
                double A[3][3], Rq[3][3], Rt[3][3], ref[3][3];
                CHECK_STATUS(msd_joint_rotation(&m, k, theta, A), MSD_OK);
                quat_by_rodrigues(l->q, Rq);
                rodrigues(ax, theta, Rt);
                mat_mul(Rq, Rt, ref);
                for (int i = 0; i < 3; ++i) {
                    for (int j = 0; j < 3; ++j) {
                        CHECK_CLOSE(A[i][j], ref[i][j], 1e-14, 1.0);
                    }
                }
            }
        }
    }
}

/* Two turns about the same joint axis add: Rot(a, t1) Rot(a, t2) = Rot(a, t1 + t2), so
 * A(t1) A(0)^T A(t2) = A(t1 + t2) with A(0) = R(q); det A = +1 and A A^T = 1. */
static void joint_turns_compose_and_stay_proper_rotations(void)
{
    msd_model m;
    msd_state s;
    random_system(30, 6, TU_AXES_RANDOM, &m, &s);
    tu_rng r = {31};
    for (int k = 1; k <= m.n; ++k) {
        for (int t = 0; t < 10; ++t) {
            const double t1 = tu_uniform(&r, -4.0, 4.0), t2 = tu_uniform(&r, -4.0, 4.0);
            double A0[3][3], A1[3][3], A2[3][3], A12[3][3], A0t[3][3], x[3][3], y[3][3];
            CHECK_STATUS(msd_joint_rotation(&m, k, 0.0, A0), MSD_OK);
            CHECK_STATUS(msd_joint_rotation(&m, k, t1, A1), MSD_OK);
            CHECK_STATUS(msd_joint_rotation(&m, k, t2, A2), MSD_OK);
            CHECK_STATUS(msd_joint_rotation(&m, k, t1 + t2, A12), MSD_OK);
            for (int i = 0; i < 3; ++i) {
                for (int j = 0; j < 3; ++j) {
                    A0t[i][j] = A0[j][i];
                }
            }
            mat_mul(A1, A0t, x);
            mat_mul(x, A2, y);
            const double det = A1[0][0] * (A1[1][1] * A1[2][2] - A1[1][2] * A1[2][1]) -
                               A1[0][1] * (A1[1][0] * A1[2][2] - A1[1][2] * A1[2][0]) +
                               A1[0][2] * (A1[1][0] * A1[2][1] - A1[1][1] * A1[2][0]);
            CHECK_CLOSE(det, 1.0, 1e-14, 1.0);
            for (int i = 0; i < 3; ++i) {
                for (int j = 0; j < 3; ++j) {
                    CHECK_CLOSE(y[i][j], A12[i][j], 1e-13, 1.0);
                    CHECK_CLOSE(dot(A1[i], A1[j]), i == j ? 1.0 : 0.0, 4e-15, 1.0);
                }
            }
        }
    }
}

/* A_k(theta) = R(q_k) Rot(axis_k, theta): A(0) = R(q), the axis is fixed by the joint turn,
 * A is orthonormal, and turns compose: A(t1 + t2) = A(t1) R(q)^T A(t2). */
static void joint_rotation_is_the_fixed_rotation_times_the_axis_turn(void)
{
    const int axes[4] = {TU_AXES_RANDOM, TU_AXES_COORDINATE, TU_AXES_MIXED, TU_AXES_ALIGNED};
    for (int a = 0; a < 4; ++a) {
        msd_model m;
        msd_state s;
        random_system(100 + (uint64_t)a, 6, axes[a], &m, &s);
        for (int k = 1; k <= m.n; ++k) {
            double A0[3][3], A1[3][3], A2[3][3], A12[3][3], Rq[3][3], t[3][3];
            tu_quat_matrix(m.link[k - 1].q, Rq);
            CHECK_STATUS(msd_joint_rotation(&m, k, 0.0, A0), MSD_OK);
            CHECK_STATUS(msd_joint_rotation(&m, k, 0.7, A1), MSD_OK);
            CHECK_STATUS(msd_joint_rotation(&m, k, -2.1, A2), MSD_OK);
            CHECK_STATUS(msd_joint_rotation(&m, k, 0.7 - 2.1, A12), MSD_OK);
            double RtA2[3][3];
            for (int i = 0; i < 3; ++i) {
                for (int j = 0; j < 3; ++j) {
                    RtA2[i][j] = Rq[0][i] * A2[0][j] + Rq[1][i] * A2[1][j] + Rq[2][i] * A2[2][j];
                }
            }
            mat_mul(A1, RtA2, t);
            double ax0[3], ax1[3];
            mat_vec(A1, m.axis[k], ax1);
            mat_vec(Rq, m.axis[k], ax0);
            for (int i = 0; i < 3; ++i) {
                CHECK_CLOSE(ax1[i], ax0[i], 1e-15, 1.0);
                for (int j = 0; j < 3; ++j) {
                    CHECK_CLOSE(A0[i][j], Rq[i][j], 1e-15, 1.0);
                    CHECK_CLOSE(A12[i][j], t[i][j], 1e-14, 1.0);
                    const double d =
                        A1[i][0] * A1[j][0] + A1[i][1] * A1[j][1] + A1[i][2] * A1[j][2];
                    CHECK_CLOSE(d, i == j ? 1.0 : 0.0, 4e-15, 1.0);
                }
            }
        }
    }
}

static void joint_rotation_and_link_vector_refuse_bad_arguments(void)
{
    msd_model m, zero;
    msd_state s;
    random_system(400, 3, TU_AXES_RANDOM, &m, &s);
    memset(&zero, 0, sizeof(zero));
    double A[3][3], y[3];
    const double x[3] = {1.0, 2.0, 3.0};
    const int bad_k[4] = {0, -1, 4, MSD_MAX_LINKS + 1};
    fill(A, sizeof(A));
    CHECK_STATUS(msd_joint_rotation(&zero, 1, 0.0, A), MSD_ERR_MODEL);
    CHECK_STATUS(msd_joint_rotation(NULL, 1, 0.0, A), MSD_ERR_NULL);
    CHECK_STATUS(msd_joint_rotation(&m, 1, 0.0, NULL), MSD_ERR_NULL);
    for (int i = 0; i < 4; ++i) {
        CHECK_STATUS(msd_joint_rotation(&m, bad_k[i], 0.0, A), MSD_ERR_LINK_COUNT);
    }
    CHECK_STATUS(msd_joint_rotation(&m, 1, NAN, A), MSD_ERR_NONFINITE);
    CHECK_STATUS(msd_joint_rotation(&m, 2, INFINITY, A), MSD_ERR_NONFINITE);
    CHECK_STATUS(msd_joint_rotation(&m, 3, -INFINITY, A), MSD_ERR_NONFINITE);
    CHECK(untouched(A, sizeof(A)));

    fill(y, sizeof(y));
    CHECK_STATUS(msd_link_vector(&zero, 0, x, y), MSD_ERR_MODEL);
    CHECK_STATUS(msd_link_vector(NULL, 0, x, y), MSD_ERR_NULL);
    CHECK_STATUS(msd_link_vector(&m, 0, NULL, y), MSD_ERR_NULL);
    CHECK_STATUS(msd_link_vector(&m, 0, x, NULL), MSD_ERR_NULL);
    CHECK_STATUS(msd_link_vector(&m, -1, x, y), MSD_ERR_LINK_COUNT);
    CHECK_STATUS(msd_link_vector(&m, 4, x, y), MSD_ERR_LINK_COUNT);
    CHECK(untouched(y, sizeof(y)));
    /* the model itself is never written */
    msd_model copy = m;
    CHECK_STATUS(msd_joint_rotation(&m, 3, 1.0, A), MSD_OK);
    CHECK_STATUS(msd_link_vector(&m, 3, x, y), MSD_OK);
    CHECK(memcmp(&copy, &m, sizeof(m)) == 0);
}

int main(void)
{
    RUN(attitude_quaternion_turns_like_rodrigues_formula);
    RUN(joint_rotation_is_rodrigues_of_the_fixed_turn_and_the_joint_angle);
    RUN(joint_turns_compose_and_stay_proper_rotations);
    RUN(joint_rotation_is_the_fixed_rotation_times_the_axis_turn);
    RUN(joint_rotation_and_link_vector_refuse_bad_arguments);
    return TU_RESULT();
}
