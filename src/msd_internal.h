/* msd_internal.h - small vector helpers and the stage functions shared between src/ rooms.
 * Not installed. Vectors are double[3]; matrices double[3][3], row-major. */
#ifndef MSD_INTERNAL_H
#define MSD_INTERNAL_H

#include "msd.h"

#include <math.h>
#include <stddef.h>

#define MSD_MODEL_MAGIC 0x6d736431u /* "msd1" */

/* Operation counting (bench/ops): the instrumented build defines MSD_COUNT_OPS and the
 * kernels' arithmetic goes through these macros; the normal build compiles them to plain
 * operators, so both builds compute the same bits. */
#include "msd_ops.h"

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
    return ADD(ADD(MUL(a[0], b[0]), MUL(a[1], b[1])), MUL(a[2], b[2]));
}

/* out = a x b (out may not alias a or b) */
static inline void v3_cross(double out[3], const double a[3], const double b[3])
{
    out[0] = SUB(MUL(a[1], b[2]), MUL(a[2], b[1]));
    out[1] = SUB(MUL(a[2], b[0]), MUL(a[0], b[2]));
    out[2] = SUB(MUL(a[0], b[1]), MUL(a[1], b[0]));
}

/* out += a x b */
static inline void v3_add_cross(double out[3], const double a[3], const double b[3])
{
    out[0] = ADD(out[0], SUB(MUL(a[1], b[2]), MUL(a[2], b[1])));
    out[1] = ADD(out[1], SUB(MUL(a[2], b[0]), MUL(a[0], b[2])));
    out[2] = ADD(out[2], SUB(MUL(a[0], b[1]), MUL(a[1], b[0])));
}

/* out -= a x b */
static inline void v3_sub_cross(double out[3], const double a[3], const double b[3])
{
    out[0] = SUB(out[0], SUB(MUL(a[1], b[2]), MUL(a[2], b[1])));
    out[1] = SUB(out[1], SUB(MUL(a[2], b[0]), MUL(a[0], b[2])));
    out[2] = SUB(out[2], SUB(MUL(a[0], b[1]), MUL(a[1], b[0])));
}

/* out += s a */
static inline void v3_add_scaled(double out[3], double s, const double a[3])
{
    out[0] = ADD(out[0], MUL(s, a[0]));
    out[1] = ADD(out[1], MUL(s, a[1]));
    out[2] = ADD(out[2], MUL(s, a[2]));
}

static inline int v3_finite(const double a[3])
{
    return isfinite(a[0]) && isfinite(a[1]) && isfinite(a[2]);
}

/* ---- 3x3 matrices ---- */

/* out = M x (out may not alias x) */
static inline void m3_mul_v(double out[3], const msd_mat3 *M, const double x[3])
{
    out[0] = ADD(ADD(MUL(M->m[0][0], x[0]), MUL(M->m[0][1], x[1])), MUL(M->m[0][2], x[2]));
    out[1] = ADD(ADD(MUL(M->m[1][0], x[0]), MUL(M->m[1][1], x[1])), MUL(M->m[1][2], x[2]));
    out[2] = ADD(ADD(MUL(M->m[2][0], x[0]), MUL(M->m[2][1], x[1])), MUL(M->m[2][2], x[2]));
}

/* out = M^T x (out may not alias x) */
static inline void m3t_mul_v(double out[3], const msd_mat3 *M, const double x[3])
{
    out[0] = ADD(ADD(MUL(M->m[0][0], x[0]), MUL(M->m[1][0], x[1])), MUL(M->m[2][0], x[2]));
    out[1] = ADD(ADD(MUL(M->m[0][1], x[0]), MUL(M->m[1][1], x[1])), MUL(M->m[2][1], x[2]));
    out[2] = ADD(ADD(MUL(M->m[0][2], x[0]), MUL(M->m[1][2], x[1])), MUL(M->m[2][2], x[2]));
}

/* Rotation matrix of a unit quaternion q = (w, x, y, z): frame b -> frame a for q "a <- b". */
void msd_quat_to_matrix(const double q[4], msd_mat3 *R);
/* Constants of the joint-k rotation for a general axis (model build). */
void msd_rotation_constants(msd_model *m, int k);

/* ---- joint axes: coordinate axes (decided once, at model build) cost no multiplications ---- */

/* a_k . x */
static inline double axis_dot(const msd_model *m, int k, const double x[3])
{
    const int kind = m->axis_kind[k];
    if (kind != MSD_AXIS_GENERAL) {
        return m->axis_sign[k] > 0.0 ? x[kind - 1] : -x[kind - 1];
    }
    return v3_dot(m->axis[k], x);
}

/* out = a_k x x (out may not alias x) */
static inline void axis_cross(const msd_model *m, int k, const double x[3], double out[3])
{
    const int kind = m->axis_kind[k];
    if (kind == MSD_AXIS_GENERAL) {
        v3_cross(out, m->axis[k], x);
        return;
    }
    /* e_i x x has components (i1, i2) = (-x_i2, x_i1) ... with e_i1 x e_i2 = e_i */
    const int i = kind - 1, i1 = (i + 1) % 3, i2 = (i + 2) % 3;
    const double sg = m->axis_sign[k];
    out[i] = 0.0;
    out[i1] = sg > 0.0 ? -x[i2] : x[i2];
    out[i2] = sg > 0.0 ? x[i1] : -x[i1];
}

/* out = J a_k */
static inline void axis_image(const msd_model *m, int k, const msd_mat3 *J, double out[3])
{
    const int kind = m->axis_kind[k];
    if (kind == MSD_AXIS_GENERAL) {
        m3_mul_v(out, J, m->axis[k]);
        return;
    }
    const int i = kind - 1;
    const int pos = m->axis_sign[k] > 0.0;
    for (int r = 0; r < 3; ++r) {
        out[r] = pos ? J->m[r][i] : -J->m[r][i];
    }
}

/* out += s a_k */
static inline void axis_add_scaled(const msd_model *m, int k, double s, double out[3])
{
    const int kind = m->axis_kind[k];
    if (kind == MSD_AXIS_GENERAL) {
        v3_add_scaled(out, s, m->axis[k]);
        return;
    }
    const int i = kind - 1;
    out[i] = m->axis_sign[k] > 0.0 ? ADD(out[i], s) : SUB(out[i], s);
}

/* ---- stages of one derivative evaluation (equations.md order) ---- */

/* rotations: A_k = R(q_k) Rot(a_k, theta_k) for k = 1..n */
void msd_stage_rotations(const msd_model *m, const double *theta, msd_work *w);
/* mass properties: composite C_k and J_k about O_k, inward (Eqs. 37-38) */
void msd_stage_composites(const msd_model *m, msd_work *w);
/* mass matrix M from the composites (base block, joint columns Eqs. 39, 46-47) */
void msd_stage_mass_matrix(const msd_model *m, msd_work *w);
/* Cholesky factor L of M; returns MSD_ERR_SINGULAR if M is not numerically positive definite */
msd_status msd_stage_cholesky(msd_work *w);
/* solve L L^T x = b (dof entries) */
void msd_stage_solve(const msd_work *w, const double *b, double *x);
/* outward pass: body angular velocities w_k and origin velocities v_k from the rates */
void msd_stage_velocities(const msd_model *m, msd_work *w);
/* inward pass: relative linear momenta Q_k and angular momenta H_k (about O_k) */
void msd_stage_momenta(const msd_model *m, msd_work *w);
/* inward pass: composite external loads F_k, G_k; joint torques from motors, springs, dampers */
void msd_stage_loads(const msd_model *m, const msd_loads *ld, const double *theta, msd_work *w);

/* Mass-matrix pipeline shared by rate recovery and derivatives: rotations, composites,
 * matrix, Cholesky. */
msd_status msd_factor_mass_matrix(const msd_model *m, const double *theta, msd_work *w);

/* Rotations, composites, mass matrix, Cholesky and rates V = M^{-1} p into w->rates. */
msd_status msd_recover_rates(const msd_model *m, const msd_state *s, msd_work *w);

/* One derivative evaluation without argument checks (used by the integrator's stages). */
msd_status msd_eval(const msd_model *m, const msd_state *s, const msd_loads *loads, msd_work *w,
                    msd_state *d);

/* Common argument checks. */
msd_status msd_check_model(const msd_model *m);
msd_status msd_check_state(const msd_model *m, const msd_state *s);

#endif /* MSD_INTERNAL_H */
