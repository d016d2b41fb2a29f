/* pose.c - forward kinematics of the tree in the user's frames: the rotation and origin of
 * every body frame from the joint angles (displacements), relative to a given root pose.
 * The one pose routine of capture.c, gravity.c and the kinematics room, and the joint
 * rotation in the user's frames behind msd_joint_rotation (user_frames.c). */
#include "msd_internal.h"

void msd_joint_rotation_user(const msd_model *model, int k, double theta, msd_mat3 *A)
{
    if (model->type[k] == MSD_JOINT_PRISMATIC) { /* a slide does not turn: A = R(q) */
        *A = model->R_fixed[k];
        return;
    }
    /* Rodrigues: Rot = c 1 + s a^ + (1 - c) a a^T; A = R(q) Rot */
    const double *a = model->axis[k];
    const double c = cos(theta), s = sin(theta), t = 1.0 - c;
    const double ax[3][3] = {{0.0, -a[2], a[1]}, {a[2], 0.0, -a[0]}, {-a[1], a[0], 0.0}};
    double rot[3][3];
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            rot[i][j] = (i == j ? c : 0.0) + s * ax[i][j] + t * a[i] * a[j];
        }
    }
    const msd_mat3 *R = &model->R_fixed[k];
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            A->m[i][j] = R->m[i][0] * rot[0][j] + R->m[i][1] * rot[1][j] + R->m[i][2] * rot[2][j];
        }
    }
}

msd_status msd_chain_pose(const msd_model *m, const double *theta, int last,
                          const msd_mat3 *R_root, const double r_root[3], msd_mat3 *R,
                          double (*r)[3])
{
    R[0] = *R_root;
    v3_copy(r[0], r_root);
    for (int k = 1; k <= last && k <= MSD_MAX_LINKS; ++k) {
        if (!isfinite(theta[k - 1])) {
            return MSD_ERR_NONFINITE;
        }
        const int p = m->parent[k]; /* before k: its pose is done */
        msd_mat3 A;
        msd_joint_rotation_user(m, k, theta[k - 1], &A);
        double bk[3], b[3];
        v3_copy(bk, m->link[k - 1].b);
        if (m->type[k] == MSD_JOINT_PRISMATIC) { /* O_k = O_p + b_k + R(q_k) axis_k theta_k */
            double s[3];
            m3_mul_v(s, &m->R_fixed[k], m->axis[k]);
            for (int i = 0; i < 3; ++i) {
                bk[i] += s[i] * theta[k - 1];
            }
        }
        m3_mul_v(b, &R[p], bk);
        for (int i = 0; i < 3; ++i) {
            r[k][i] = r[p][i] + b[i];
        }
        m3_mul(&R[k], &R[p], &A);
    }
    return MSD_OK;
}
