/* rotation.c - quaternions and the joint rotations A_k = R(q_k) Rot(a_k, theta_k). */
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

/* A = R Rot(e_i, s theta) for a coordinate axis e_i with sign s: only the two columns of R
 * orthogonal to the axis mix (12 multiplications instead of 27 + Rodrigues). */
static void rotate_coordinate(const msd_mat3 *R, int axis, double c, double s, msd_mat3 *A)
{
    /* the two columns (i1, i2) that rotate, ordered so that e_i1 x e_i2 = e_i */
    const int i = axis - 1, i1 = (i + 1) % 3, i2 = (i + 2) % 3;
    for (int r = 0; r < 3; ++r) {
        A->m[r][i] = R->m[r][i];
        A->m[r][i1] = ADD(MUL(c, R->m[r][i1]), MUL(s, R->m[r][i2]));
        A->m[r][i2] = SUB(MUL(c, R->m[r][i2]), MUL(s, R->m[r][i1]));
    }
}

/* A = R Rot(a, theta) with Rodrigues' Rot = c 1 + s a^ + (1 - c) a a^T, so
 * A = P + c (R - P) + s K with the model constants P = (R a) a^T and K = R a^
 * (18 multiplications per joint instead of 27 for the product plus 15 for Rot). */
static void rotate_general(const msd_model *m, int k, double c, double s, msd_mat3 *A)
{
    const msd_mat3 *P = &m->rot_P[k], *B = &m->rot_RmP[k], *K = &m->rot_K[k];
    for (int r = 0; r < 3; ++r) {
        for (int col = 0; col < 3; ++col) {
            A->m[r][col] = ADD(P->m[r][col], ADD(MUL(c, B->m[r][col]), MUL(s, K->m[r][col])));
        }
    }
}

/* The constants of rotate_general for joint k (at model build). */
void msd_rotation_constants(msd_model *m, int k)
{
    const msd_mat3 *R = &m->R_fixed[k];
    const double *a = m->axis[k];
    double Ra[3];
    m3_mul_v(Ra, R, a);
    for (int r = 0; r < 3; ++r) {
        /* (R a^)_rc = sum_j R_rj (a^)_jc, a^ = [0 -a2 a1; a2 0 -a0; -a1 a0 0] */
        m->rot_K[k].m[r][0] = R->m[r][1] * a[2] - R->m[r][2] * a[1];
        m->rot_K[k].m[r][1] = R->m[r][2] * a[0] - R->m[r][0] * a[2];
        m->rot_K[k].m[r][2] = R->m[r][0] * a[1] - R->m[r][1] * a[0];
        for (int col = 0; col < 3; ++col) {
            m->rot_P[k].m[r][col] = Ra[r] * a[col];
            m->rot_RmP[k].m[r][col] = R->m[r][col] - m->rot_P[k].m[r][col];
        }
    }
}

void msd_stage_rotations(const msd_model *m, const double *theta, msd_work *w)
{
    for (int k = 1; k <= m->n; ++k) {
        const double c = cos(theta[k - 1]);
        const double s = sin(theta[k - 1]);
        if (m->axis_kind[k] != MSD_AXIS_GENERAL) {
            rotate_coordinate(&m->R_fixed[k], m->axis_kind[k], c, m->axis_sign[k] * s, &w->A[k]);
        } else {
            rotate_general(m, k, c, s, &w->A[k]);
        }
    }
}
