/* rpy.c - the rotations of the URDF part: rpy (fixed-axis roll, pitch, yaw) <-> unit
 * quaternion (scalar first, msd.h) and R I R^T for inertias given in a rotated frame (the
 * quaternion product and norm are src/vec.h's q4_mul and q4_norm). */
#include "urdf_internal.h"

/* URDF rpy (fixed-axis roll, pitch, yaw): R = Rz(yaw) Ry(pitch) Rx(roll), q = qz qy qx. */
void msd_urdf_quat_from_rpy(const double rpy[3], double q[4])
{
    const double cr = cos(0.5 * rpy[0]), sr = sin(0.5 * rpy[0]);
    const double cp = cos(0.5 * rpy[1]), sp = sin(0.5 * rpy[1]);
    const double cy = cos(0.5 * rpy[2]), sy = sin(0.5 * rpy[2]);
    q[0] = cr * cp * cy + sr * sp * sy;
    q[1] = sr * cp * cy - cr * sp * sy;
    q[2] = cr * sp * cy + sr * cp * sy;
    q[3] = cr * cp * sy - sr * sp * cy;
}

/* rpy of a unit quaternion: pitch and yaw from the first column of R, then roll from the
 * rest, Rx(roll) = Ry(pitch)^T Rz(yaw)^T R, so the angles reproduce R to rounding even at
 * pitch = +-90 deg. */
void msd_urdf_rpy_from_quat(const double q[4], double rpy[3])
{
    msd_mat3 R;
    msd_quat_to_matrix(q, &R);
    const double yaw = atan2(R.m[1][0], R.m[0][0]);
    const double pitch = atan2(-R.m[2][0], hypot(R.m[0][0], R.m[1][0]));
    const double cy = cos(yaw), sy = sin(yaw), cp = cos(pitch), sp = sin(pitch);
    /* column 1 of Rz(yaw)^T R, then rows 1, 2 of Ry(pitch)^T times it */
    const double a0 = cy * R.m[0][1] + sy * R.m[1][1];
    const double a1 = -sy * R.m[0][1] + cy * R.m[1][1];
    const double a2 = R.m[2][1];
    rpy[0] = atan2(sp * a0 + cp * a2, a1);
    rpy[1] = pitch;
    rpy[2] = yaw;
}

/* out = R I R^T, exactly symmetric */
void msd_urdf_rotate_inertia(const msd_mat3 *R, const double I[3][3], double out[3][3])
{
    double RI[3][3];
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            RI[i][j] = R->m[i][0] * I[0][j] + R->m[i][1] * I[1][j] + R->m[i][2] * I[2][j];
        }
    }
    for (int i = 0; i < 3; ++i) {
        for (int j = i; j < 3; ++j) {
            out[i][j] = RI[i][0] * R->m[j][0] + RI[i][1] * R->m[j][1] + RI[i][2] * R->m[j][2];
            out[j][i] = out[i][j];
        }
    }
}
