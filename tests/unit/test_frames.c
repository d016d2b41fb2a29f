/* test_frames.c - the internal joint frames (src/frames.c) seen through msd_link_vector:
 * x_link = U_k x_internal is a proper rotation (lengths and angles kept, right-handed), the
 * internal z axis is the user's joint axis, the base frame is not turned, in place gives the
 * same bits, and the composite first moment of the workspace is the chain's seen from link k.
 * (test_model.c checks U_{k-1}^T A_k U_k = Rz(gamma) Rx(alpha) Rz(theta + offset).) */
#include "test_chains.h"

static msd_work work;

/* U_k e_x, U_k e_y, U_k e_z are orthonormal and right-handed, U_k e_z is the unit joint axis
 * the user gave (normalised here), and msd_link_vector(x, x) in place equals the copy. */
static void internal_frames_are_proper_rotations_about_the_joint_axis(void)
{
    const int axes[4] = {TU_AXES_RANDOM, TU_AXES_COORDINATE, TU_AXES_MIXED, TU_AXES_ALIGNED};
    for (int a = 0; a < 4; ++a) {
        tu_rng r = {40 + (uint64_t)a};
        msd_body base;
        msd_link links[MSD_MAX_LINKS];
        const int n = 7 < MSD_MAX_LINKS ? 7 : MSD_MAX_LINKS;
        tu_random_model(&r, n, axes[a], &base, links);
        for (int k = 0; k < n; ++k) {
            for (int i = 0; i < 3; ++i) {
                links[k].axis[i] *= 2.5; /* any length: normalised by msd_model_build */
            }
        }
        msd_model m;
        CHECK_STATUS(msd_model_build(&m, &base, links, n), MSD_OK);
        for (int k = 1; k <= n; ++k) {
            const double e[3][3] = {{1.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, {0.0, 0.0, 1.0}};
            double u[3][3], c[3];
            for (int i = 0; i < 3; ++i) {
                CHECK_STATUS(msd_link_vector(&m, k, e[i], u[i]), MSD_OK);
            }
            for (int i = 0; i < 3; ++i) {
                for (int j = 0; j < 3; ++j) {
                    CHECK_CLOSE(dot(u[i], u[j]), i == j ? 1.0 : 0.0, 1e-15, 1.0);
                }
            }
            cross(u[0], u[1], c);
            const double na = norm(links[k - 1].axis);
            for (int i = 0; i < 3; ++i) {
                CHECK_CLOSE(c[i], u[2][i], 1e-15, 1.0);
                CHECK_CLOSE(u[2][i], links[k - 1].axis[i] / na, 1e-15, 1.0);
            }
            double x[3] = {tu_uniform(&r, -2.0, 2.0), tu_uniform(&r, -2.0, 2.0),
                           tu_uniform(&r, -2.0, 2.0)};
            double y[3];
            CHECK_STATUS(msd_link_vector(&m, k, x, y), MSD_OK);
            CHECK_CLOSE(norm(y), norm(x), 1e-15, 1.0);
            CHECK_STATUS(msd_link_vector(&m, k, x, x), MSD_OK);
            CHECK(memcmp(x, y, sizeof(x)) == 0);
        }
    }
}

/* msd_link_vector turns internal-frame vectors into link frames: the internal z axis is the
 * joint axis, the base frame is not turned, and the composite first moment C_k of the
 * workspace (bodies k..N about O_k) is the chain's, seen from link k. */
static void link_vector_turns_internal_vectors_into_link_frames(void)
{
    const int axes[3] = {TU_AXES_RANDOM, TU_AXES_ALIGNED, TU_AXES_MIXED};
    for (int a = 0; a < 3; ++a) {
        msd_model m;
        msd_state s;
        random_system(300 + (uint64_t)a, 7, axes[a], &m, &s);
        const double ez[3] = {0.0, 0.0, 1.0}, x[3] = {0.3, -1.2, 2.5};
        double y[3];
        CHECK_STATUS(msd_link_vector(&m, 0, x, y), MSD_OK);
        for (int i = 0; i < 3; ++i) {
            CHECK(y[i] == x[i]);
        }
        double r[3], v[3];
        CHECK_STATUS(msd_center_of_mass(&m, &s, &work, r, v), MSD_OK); /* fills work.C */
        chain c;
        chain_of(&m, s.theta, &c);
        for (int k = 1; k <= m.n; ++k) {
            CHECK_STATUS(msd_link_vector(&m, k, ez, y), MSD_OK);
            for (int i = 0; i < 3; ++i) {
                CHECK_CLOSE(y[i], m.axis[k][i], 1e-15, 1.0);
            }
            double expect[3] = {0.0, 0.0, 0.0}, scale = 0.0;
            for (int i = k; i <= m.n; ++i) {
                double d[3], rc[3], w[3];
                for (int j = 0; j < 3; ++j) {
                    d[j] = c.p[i][j] - c.p[k][j];
                }
                mat_vec(c.R[i], body_of(&m, i)->com, rc);
                for (int j = 0; j < 3; ++j) {
                    d[j] += rc[j];
                }
                mat_t_vec(c.R[k], d, w); /* base frame -> link k */
                for (int j = 0; j < 3; ++j) {
                    expect[j] += body_of(&m, i)->mass * w[j];
                }
                scale += body_of(&m, i)->mass * (norm(d) + 1.0);
            }
            CHECK_STATUS(msd_link_vector(&m, k, work.C[k], y), MSD_OK);
            for (int j = 0; j < 3; ++j) {
                CHECK_CLOSE(y[j], expect[j], 1e-13, scale);
            }
        }
    }
}

/* A two-link arm whose second joint (axis x, or a general axis in the x-z plane) sits behind
 * a turn of angle g about the base z axis: the rotation the internal form must snap or keep. */
static double snap_of_turn(double g, int as_quaternion, int general_axis)
{
    tu_rng r = {99};
    msd_body base;
    msd_link links[2];
    tu_random_model(&r, 2, TU_AXES_RANDOM, &base, links);
    links[0].axis[0] = 0.0;
    links[0].axis[1] = 0.0;
    links[0].axis[2] = 1.0;
    links[0].q[0] = 1.0;
    links[0].q[1] = links[0].q[2] = links[0].q[3] = 0.0;
    links[1].axis[0] = general_axis ? 0.6 : 1.0;
    links[1].axis[1] = 0.0;
    links[1].axis[2] = general_axis ? 0.8 : 0.0;
    links[1].q[0] = as_quaternion ? cos(0.5 * g) : 1.0;
    links[1].q[1] = 0.0;
    links[1].q[2] = 0.0;
    links[1].q[3] = as_quaternion ? sin(0.5 * g) : 0.0;
    msd_model m;
    CHECK_STATUS(msd_model_build(&m, &base, links, 2), MSD_OK);
    return m.frame_snap;
}

/* model.frame_snap (msd.h, THE MODEL AS GIVEN): 0 for exact turns given exactly and for turns
 * whose cosine and sine are both further than MSD_SNAP_TOL from 0 (CAD's 1.5707963, cos
 * 2.7e-8: its sine, 1 - 3.6e-16, is not touched, so the turn stays a rotation); in
 * (0, MSD_SNAP_TOL] for pi/2 in doubles (cos 6.1e-17); a random model has 0. (With axes x and
 * z a CAD angle leaves the form's other turns exact multiples of 90 deg whose computed
 * cosines carry ~1e-16 of rounding: snapped, at most MSD_SNAP_TOL.) */
static void frame_snap_reports_what_snapping_changed(void)
{
    CHECK(snap_of_turn(0.0, 0, 0) == 0.0);
    CHECK(snap_of_turn(0.0, 0, 1) == 0.0);
    const double pi2 = 1.5707963267948966;
    const double exact90 = snap_of_turn(pi2, 1, 0);
    CHECK_MSG(exact90 > 0.0 && exact90 <= MSD_SNAP_TOL, "pi/2: frame_snap %.3g", exact90);
    const double cad[4] = {1.5707963, 1.5707963 + 3e-8, 3.1415926535, 1.5708};
    for (int i = 0; i < 4; ++i) {
        const double f = snap_of_turn(cad[i], 1, 1), fx = snap_of_turn(cad[i], 1, 0);
        CHECK_MSG(f == 0.0, "angle %.17g: frame_snap %.3g", cad[i], f);
        CHECK_MSG(fx <= MSD_SNAP_TOL, "angle %.17g, axis x: frame_snap %.3g", cad[i], fx);
    }
    tu_rng r = {7};
    msd_body base;
    msd_link links[MSD_MAX_LINKS];
    tu_random_model(&r, MSD_MAX_LINKS, TU_AXES_RANDOM, &base, links);
    msd_model m;
    CHECK_STATUS(msd_model_build(&m, &base, links, MSD_MAX_LINKS), MSD_OK);
    CHECK(m.frame_snap == 0.0);
    printf("  frame_snap: pi/2 as a quaternion %.3g (tolerance %.3g); CAD angles 0\n", exact90,
           MSD_SNAP_TOL);
}

int main(void)
{
    RUN(internal_frames_are_proper_rotations_about_the_joint_axis);
    RUN(link_vector_turns_internal_vectors_into_link_frames);
    RUN(frame_snap_reports_what_snapping_changed);
    return TU_RESULT();
}
