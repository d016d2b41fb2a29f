/* rotation.c - rotation matrices of quaternions, and the rotations stage of one evaluation
 * (the joint angles' cos and sin in the internal joint frames, see msd.h msd_model). */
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
    const double inv = 1.0 / sqrt(q4_norm2_pairs(q));
    const double u[4] = {q[0] * inv, q[1] * inv, q[2] * inv, q[3] * inv};
    msd_quat_to_matrix(u, R);
}

void msd_quat_to_matrix_normalised(const double q[4], msd_mat3 *R)
{
    double u[4];
    q4_normalise(u, q);
    msd_quat_to_matrix(u, R);
}

/* R(q) / |q|^2 from the homogeneous form q v q*: the rotation of q / |q| times 1 / |q|^2
 * (the stages of a step leave q_0 slightly off unit norm); *inv = 1 / |q|^2. */
void msd_quat_to_matrix_homogeneous(const double q[4], msd_mat3 *R, double *inv)
{
    const double ww = q[0] * q[0], xx = q[1] * q[1], yy = q[2] * q[2],
                 zz = q[3] * q[3];
    *inv = 1.0 / (ww + xx + (yy + zz));
    const double xy = q[1] * q[2], xz = q[1] * q[3], yz = q[2] * q[3];
    const double wx = q[0] * q[1], wy = q[0] * q[2], wz = q[0] * q[3];
    const msd_mat3 r = {{{ww + xx - (yy + zz), 2.0 * (xy - wz), 2.0 * (xz + wy)},
                         {2.0 * (xy + wz), ww + yy - (xx + zz), 2.0 * (yz - wx)},
                         {2.0 * (xz - wy), 2.0 * (yz + wx), ww + zz - (xx + yy)}}};
    *R = r;
}

/* The only trigonometry of an evaluation: one sincos per joint, of theta_k, turned by the
 * offset's cosine and sine (angle sums: the internal angle theta_k + theta_offset_k is never
 * rounded, so the dynamics turn the joint by the same angle as the kinematics at any |theta|),
 * and the double angle for the rotated inertias. */
MSD_KERNEL void rotations(const msd_model *m, const double *theta, msd_work *w, const int plain)
{
    for (int k = 1; k <= m->n; ++k) {
        double c, s;
        const msd_turn *o = &m->turn_offset[k];
        if (joint_slides(m, plain, k)) { /* a constant rotation: the offset's turn alone */
            c = o->c;
            s = o->s;
        } else { /* (cos(t + g), sin(t + g)) = Rz(g) (cos t, sin t) */
            const double cs[3] = {cos(theta[k - 1]), sin(theta[k - 1]), 0.0};
            double turned[3];
            rz_apply(o, 0, cs, turned);
            c = turned[0];
            s = turned[1];
        }
        w->cos_theta[k] = c;
        w->sin_theta[k] = s;
        w->cos_2theta[k] = c * c - s * s;
        w->sin_2theta[k] = 2.0 * (c * s);
    }
    if (!plain && m->n_prismatic > 0) { /* the joint offsets at the displacements */
        for (int k = 1; k <= m->n; ++k) {
            const double d = m->type[k] == MSD_JOINT_PRISMATIC ? theta[k - 1] : 0.0;
            for (int i = 0; i < 3; ++i) {
                w->b[k][i] = m->b_int[k][i] + d * m->slide_int[k][i];
            }
        }
    }
}

void msd_stage_rotations(const msd_model *m, const double *theta, msd_work *w)
{
    w->eval_magic = 0u; /* every workspace writer starts here: the evaluation held is gone */
    if (model_plain(m)) {
        rotations(m, theta, w, 1);
    } else {
        rotations(m, theta, w, 0);
    }
}
