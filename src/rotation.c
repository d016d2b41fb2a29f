/* rotation.c - rotation matrices of quaternions, and the rotations stage of one evaluation
 * (the joint angles' cos and sin in the internal joint frames, see msd.h msd_model). */
#include "msd_internal.h"

/* Rotation matrix of a unit quaternion (w, x, y, z), scalar first: x_a = R x_b for q "a <- b". */
void msd_quat_to_matrix(const double q[4], msd_mat3 *R)
{
    const double w = q[0], x = q[1], y = q[2], z = q[3];
    const double xx = MUL(x, x), yy = MUL(y, y), zz = MUL(z, z);
    const double xy = MUL(x, y), xz = MUL(x, z), yz = MUL(y, z);
    const double wx = MUL(w, x), wy = MUL(w, y), wz = MUL(w, z);
    R->m[0][0] = SUB(1.0, MUL(2.0, ADD(yy, zz)));
    R->m[0][1] = MUL(2.0, SUB(xy, wz));
    R->m[0][2] = MUL(2.0, ADD(xz, wy));
    R->m[1][0] = MUL(2.0, ADD(xy, wz));
    R->m[1][1] = SUB(1.0, MUL(2.0, ADD(xx, zz)));
    R->m[1][2] = MUL(2.0, SUB(yz, wx));
    R->m[2][0] = MUL(2.0, SUB(xz, wy));
    R->m[2][1] = MUL(2.0, ADD(yz, wx));
    R->m[2][2] = SUB(1.0, MUL(2.0, ADD(xx, yy)));
}

void msd_quat_to_matrix_any(const double q[4], msd_mat3 *R)
{
    const double inv = DIV(1.0, SQRT(q4_norm2_pairs(q)));
    const double u[4] = {MUL(q[0], inv), MUL(q[1], inv), MUL(q[2], inv), MUL(q[3], inv)};
    msd_quat_to_matrix(u, R);
}

/* R(q) / |q|^2 from the homogeneous form q v q*: the rotation of q / |q| times 1 / |q|^2
 * (the stages of a step leave q_0 slightly off unit norm); *inv = 1 / |q|^2. */
void msd_quat_to_matrix_homogeneous(const double q[4], msd_mat3 *R, double *inv)
{
    const double ww = MUL(q[0], q[0]), xx = MUL(q[1], q[1]), yy = MUL(q[2], q[2]),
                 zz = MUL(q[3], q[3]);
    *inv = DIV(1.0, ADD(ADD(ww, xx), ADD(yy, zz)));
    const double xy = MUL(q[1], q[2]), xz = MUL(q[1], q[3]), yz = MUL(q[2], q[3]);
    const double wx = MUL(q[0], q[1]), wy = MUL(q[0], q[2]), wz = MUL(q[0], q[3]);
    const msd_mat3 r = {{{SUB(ADD(ww, xx), ADD(yy, zz)), MUL(2.0, SUB(xy, wz)), MUL(2.0, ADD(xz, wy))},
                         {MUL(2.0, ADD(xy, wz)), SUB(ADD(ww, yy), ADD(xx, zz)), MUL(2.0, SUB(yz, wx))},
                         {MUL(2.0, SUB(xz, wy)), MUL(2.0, ADD(yz, wx)), SUB(ADD(ww, zz), ADD(xx, yy))}}};
    *R = r;
}

/* The only trigonometry of an evaluation: one sincos per joint, of the internal angle
 * theta_k + theta_offset_k, and the double angle for the rotated inertias. */
void msd_stage_rotations(const msd_model *m, const double *theta, msd_work *w)
{
    w->eval_magic = 0u; /* every workspace writer starts here: the evaluation held is gone */
    for (int k = 1; k <= m->n; ++k) {
        const double t = ADD(theta[k - 1], m->theta_offset[k]);
        const double c = cos(t), s = sin(t);
        w->cos_theta[k] = c;
        w->sin_theta[k] = s;
        w->cos_2theta[k] = SUB(MUL(c, c), MUL(s, s));
        w->sin_2theta[k] = MUL(2.0, MUL(c, s));
    }
}
