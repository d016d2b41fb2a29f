/* pose.c - forward kinematics of the chain in the user's frames: the rotation and origin of
 * every body frame from the joint angles (msd_joint_rotation), relative to a given root pose.
 * The one pose routine of capture.c, gravity.c and the kinematics room. */
#include "msd_internal.h"

msd_status msd_chain_pose(const msd_model *m, const double *theta, int last,
                          const msd_mat3 *R_root, const double r_root[3], msd_mat3 *R,
                          double (*r)[3])
{
    R[0] = *R_root;
    v3_copy(r[0], r_root);
    for (int k = 1; k <= last && k <= MSD_MAX_LINKS; ++k) {
        msd_mat3 A;
        const msd_status st = msd_joint_rotation(m, k, theta[k - 1], A.m);
        if (st != MSD_OK) {
            return st;
        }
        double b[3];
        m3_mul_v(b, &R[k - 1], m->link[k - 1].b);
        for (int i = 0; i < 3; ++i) {
            r[k][i] = ADD(r[k - 1][i], b[i]);
        }
        m3_mul(&R[k], &R[k - 1], &A);
    }
    return MSD_OK;
}
