/* rotation.c - quaternions, the joint rotations of one evaluation (in the internal joint
 * frames, see msd.h msd_model), and joint rotations in the user's frames. */
#include "msd_internal.h"

/* Rotation matrix of a unit quaternion (w, x, y, z), scalar first: x_a = R x_b for q "a <- b". */
void msd_quat_to_matrix(const double q[4], msd_mat3 *R)
{
    const double w = q[0], x = q[1], y = q[2], z = q[3];
    const double xx = x * x, yy = y * y, zz = z * z;
    const double xy = x * y, xz = x * z, yz = y * z;
    const double wx = w * x, wy = w * y, wz = w * z;
    R->m[0][0] = 1.0 - 2.0 * (yy + zz);
    R->m[0][1] = 2.0 * (xy - wz);
    R->m[0][2] = 2.0 * (xz + wy);
    R->m[1][0] = 2.0 * (xy + wz);
    R->m[1][1] = 1.0 - 2.0 * (xx + zz);
    R->m[1][2] = 2.0 * (yz - wx);
    R->m[2][0] = 2.0 * (xz - wy);
    R->m[2][1] = 2.0 * (yz + wx);
    R->m[2][2] = 1.0 - 2.0 * (xx + yy);
}

void msd_quat_to_matrix_any(const double q[4], msd_mat3 *R)
{
    const double inv = 1.0 / sqrt(q[0] * q[0] + q[1] * q[1] + (q[2] * q[2] + q[3] * q[3]));
    const double u[4] = {q[0] * inv, q[1] * inv, q[2] * inv, q[3] * inv};
    msd_quat_to_matrix(u, R);
}

/* The only trigonometry of an evaluation: one sincos per joint, of the internal angle
 * theta_k + theta_offset_k, and the double angle for the rotated inertias. */
void msd_stage_rotations(const msd_model *m, const double *theta, msd_work *w)
{
    for (int k = 1; k <= m->n; ++k) {
        const double t = theta[k - 1] + m->theta_offset[k];
        const double c = cos(t), s = sin(t);
        w->cos_theta[k] = c;
        w->sin_theta[k] = s;
        w->cos_2theta[k] = c * c - s * s;
        w->sin_2theta[k] = 2.0 * (c * s);
    }
}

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
            A[i][j] = R->m[i][0] * rot[0][j] + R->m[i][1] * rot[1][j] + R->m[i][2] * rot[2][j];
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
