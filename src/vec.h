/* vec.h - the helper layer of src/: 3-vectors (double[3]), 3x3 matrices (msd_mat3, row-major)
 * and quaternions (double[4], (w, x, y, z), scalar first). Every helper exists once, here;
 * outputs come first (v3_cross(out, a, b)). Plain infix arithmetic: the operation counts come
 * from the gcc plugin of bench/ops, which counts what the expanded code does, here as anywhere.
 * Each helper computes its expression in the order written: a call site whose order differs
 * keeps its own code (floating-point sums are not associative). Not installed. */
#ifndef MSD_VEC_H
#define MSD_VEC_H

#include "msd.h"

#include <math.h>

/* ---- 3-vectors ---- */

static inline void v3_copy(double out[3], const double a[3])
{
    out[0] = a[0];
    out[1] = a[1];
    out[2] = a[2];
}

static inline void v3_zero(double out[3])
{
    out[0] = 0.0;
    out[1] = 0.0;
    out[2] = 0.0;
}

static inline double v3_dot(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/* out = a x b (out may not alias a or b) */
static inline void v3_cross(double out[3], const double a[3], const double b[3])
{
    out[0] = a[1] * b[2] - a[2] * b[1];
    out[1] = a[2] * b[0] - a[0] * b[2];
    out[2] = a[0] * b[1] - a[1] * b[0];
}

/* out += a x b */
static inline void v3_add_cross(double out[3], const double a[3], const double b[3])
{
    out[0] += a[1] * b[2] - a[2] * b[1];
    out[1] += a[2] * b[0] - a[0] * b[2];
    out[2] += a[0] * b[1] - a[1] * b[0];
}

/* out -= a x b */
static inline void v3_sub_cross(double out[3], const double a[3], const double b[3])
{
    out[0] -= a[1] * b[2] - a[2] * b[1];
    out[1] -= a[2] * b[0] - a[0] * b[2];
    out[2] -= a[0] * b[1] - a[1] * b[0];
}

/* out += s a */
static inline void v3_add_scaled(double out[3], double s, const double a[3])
{
    out[0] += s * a[0];
    out[1] += s * a[1];
    out[2] += s * a[2];
}

static inline int v3_finite(const double a[3])
{
    return isfinite(a[0]) && isfinite(a[1]) && isfinite(a[2]);
}

/* whether all count entries of x are finite */
static inline int msd_all_finite(const double *x, int count)
{
    for (int i = 0; i < count; ++i) {
        if (!isfinite(x[i])) {
            return 0;
        }
    }
    return 1;
}

/* ---- 3x3 matrices ---- */

/* out = M x (out may not alias x) */
static inline void m3_mul_v(double out[3], const msd_mat3 *M, const double x[3])
{
    out[0] = M->m[0][0] * x[0] + M->m[0][1] * x[1] + M->m[0][2] * x[2];
    out[1] = M->m[1][0] * x[0] + M->m[1][1] * x[1] + M->m[1][2] * x[2];
    out[2] = M->m[2][0] * x[0] + M->m[2][1] * x[1] + M->m[2][2] * x[2];
}

/* out = (M x) s: a rotation out of the homogeneous form, R x = (R_h x) / |q|^2 with
 * s = 1 / |q|^2 (out may alias x) */
static inline void m3_mul_v_scaled(double out[3], const msd_mat3 *M, double s, const double x[3])
{
    double t[3];
    m3_mul_v(t, M, x);
    for (int i = 0; i < 3; ++i) {
        out[i] = t[i] * s;
    }
}

/* out = M^T x (out may not alias x) */
static inline void m3t_mul_v(double out[3], const msd_mat3 *M, const double x[3])
{
    out[0] = M->m[0][0] * x[0] + M->m[1][0] * x[1] + M->m[2][0] * x[2];
    out[1] = M->m[0][1] * x[0] + M->m[1][1] * x[1] + M->m[2][1] * x[2];
    out[2] = M->m[0][2] * x[0] + M->m[1][2] * x[1] + M->m[2][2] * x[2];
}

/* out = A B (out may alias A or B) */
static inline void m3_mul(msd_mat3 *out, const msd_mat3 *A, const msd_mat3 *B)
{
    msd_mat3 t;
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            t.m[i][j] = A->m[i][0] * B->m[0][j] + A->m[i][1] * B->m[1][j] + A->m[i][2] * B->m[2][j];
        }
    }
    *out = t;
}

/* out = A^T B (out may alias A or B) */
static inline void m3t_mul(msd_mat3 *out, const msd_mat3 *A, const msd_mat3 *B)
{
    msd_mat3 t;
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            t.m[i][j] = A->m[0][i] * B->m[0][j] + A->m[1][i] * B->m[1][j] + A->m[2][i] * B->m[2][j];
        }
    }
    *out = t;
}

/* ---- quaternions ---- */

/* |q|^2 = ((w^2 + x^2) + y^2) + z^2, in this order (plain arithmetic) */
static inline double q4_norm2(const double q[4])
{
    return q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
}

/* |q|, from q4_norm2 */
static inline double q4_norm(const double q[4])
{
    return sqrt(q4_norm2(q));
}

/* out = q / |q| (out may alias q) */
static inline void q4_normalise(double out[4], const double q[4])
{
    const double n = q4_norm(q);
    for (int i = 0; i < 4; ++i) {
        out[i] = q[i] / n;
    }
}

/* |q|^2 summed in pairs, (w^2 + x^2) + (y^2 + z^2), counted (the kernels' order) */
static inline double q4_norm2_pairs(const double q[4])
{
    return q[0] * q[0] + q[1] * q[1] + (q[2] * q[2] + q[3] * q[3]);
}

/* out = a (x) b, Hamilton product, each component summed left to right (plain arithmetic;
 * out may not alias a or b) */
static inline void q4_mul(double out[4], const double a[4], const double b[4])
{
    out[0] = a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3];
    out[1] = a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2];
    out[2] = a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1];
    out[3] = a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0];
}

/* out = q (x) [0; v], the product with a pure quaternion, counted: out_0 = -(q_v . v),
 * out_v = q_0 v + q_v x v (the attitude kinematics dq/dt = q (x) [0; w / 2]) */
static inline void q4_mul_pure(double out[4], const double q[4], const double v[3])
{
    out[0] = -(q[1] * v[0] + q[2] * v[1] + q[3] * v[2]);
    out[1] = q[0] * v[0] + (q[2] * v[2] - q[3] * v[1]);
    out[2] = q[0] * v[1] + (q[3] * v[0] - q[1] * v[2]);
    out[3] = q[0] * v[2] + (q[1] * v[1] - q[2] * v[0]);
}

/* Rotation matrix of a unit quaternion q = (w, x, y, z): frame b -> frame a for q "a <- b"
 * (src/rotation.c). */
void msd_quat_to_matrix(const double q[4], msd_mat3 *R);
/* R(q) of a quaternion of any non-zero norm (the rotation of q / |q|) */
void msd_quat_to_matrix_any(const double q[4], msd_mat3 *R);
/* R(q / |q|) with q / |q| from q4_normalise (a division by |q| summed left to right: not the
 * bits of msd_quat_to_matrix_any, which multiplies by 1 / |q| summed in pairs) */
void msd_quat_to_matrix_normalised(const double q[4], msd_mat3 *R);
/* |q|^2 R(q / |q|), the homogeneous form q v q* (no square root), and *inv = 1 / |q|^2 */
void msd_quat_to_matrix_homogeneous(const double q[4], msd_mat3 *R, double *inv);

#endif /* MSD_VEC_H */
