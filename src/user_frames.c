/* user_frames.c - public functions in the user's frames: the joint rotation A_k(theta) of
 * joint k and link vectors from the internal joint frames (msd.h). Argument checks, then the
 * computation; nothing of an evaluation. */
#include "msd_internal.h"

msd_status msd_joint_rotation(const msd_model *model, int k, double theta, double A[3][3])
{
    msd_status st = msd_check_model(model);
    if (st != MSD_OK) {
        return st;
    }
    if (A == NULL) {
        return MSD_ERR_NULL;
    }
    if (k < 1 || k > model->n) {
        return MSD_ERR_LINK_COUNT;
    }
    if (!isfinite(theta)) {
        return MSD_ERR_NONFINITE;
    }
    msd_mat3 R;
    msd_joint_rotation_user(model, k, theta, &R);
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            A[i][j] = R.m[i][j];
        }
    }
    return MSD_OK;
}

msd_status msd_link_vector(const msd_model *model, int body, const double x_internal[3],
                           double x_link[3])
{
    msd_status st = msd_check_model(model);
    if (st != MSD_OK) {
        return st;
    }
    if (x_internal == NULL || x_link == NULL) {
        return MSD_ERR_NULL;
    }
    if (body < 0 || body > model->n) {
        return MSD_ERR_LINK_COUNT;
    }
    if (!v3_finite(x_internal)) {
        return MSD_ERR_NONFINITE;
    }
    double y[3];
    m3_mul_v(y, &model->U[body], x_internal);
    v3_copy(x_link, y);
    return MSD_OK;
}
