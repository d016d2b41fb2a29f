/* test_model.c - model building (src/model.c, src/frames.c): rebuilding a model from its own
 * fields gives the same model bit for bit; the internal joint frames reproduce the user's joint
 * rotations, U_{k-1}^T A_k U_k = Rz(gamma) Rx(alpha) Rz(theta + offset), for random, coordinate
 * and 90-degree-aligned geometries. */
#include "msd_internal.h"
#include "test_util.h"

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

int main(void)
{
    RUN(rebuilding_a_model_from_its_fields_is_bit_identical);
    RUN(internal_frames_reproduce_the_joint_rotations);
    RUN(aligned_geometry_gives_exact_turns);
    return TU_RESULT();
}
