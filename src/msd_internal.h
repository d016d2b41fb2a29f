/* msd_internal.h - small vector helpers and the stage functions shared between src/ rooms.
 * Not installed. Vectors are double[3]; matrices double[3][3], row-major. */
#ifndef MSD_INTERNAL_H
#define MSD_INTERNAL_H

#include "msd.h"

#include <math.h>
#include <stddef.h>
#include <stdint.h>

#define MSD_MODEL_MAGIC 0x6d736431u /* "msd1" */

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

/* ---- 3x3 matrices ---- */

/* out = M x (out may not alias x) */
static inline void m3_mul_v(double out[3], const msd_mat3 *M, const double x[3])
{
    out[0] = M->m[0][0] * x[0] + M->m[0][1] * x[1] + M->m[0][2] * x[2];
    out[1] = M->m[1][0] * x[0] + M->m[1][1] * x[1] + M->m[1][2] * x[2];
    out[2] = M->m[2][0] * x[0] + M->m[2][1] * x[1] + M->m[2][2] * x[2];
}

/* out = M^T x (out may not alias x) */
static inline void m3t_mul_v(double out[3], const msd_mat3 *M, const double x[3])
{
    out[0] = M->m[0][0] * x[0] + M->m[1][0] * x[1] + M->m[2][0] * x[2];
    out[1] = M->m[0][1] * x[0] + M->m[1][1] * x[1] + M->m[2][1] * x[2];
    out[2] = M->m[0][2] * x[0] + M->m[1][2] * x[1] + M->m[2][2] * x[2];
}

/* Rotation matrix of a unit quaternion q = (w, x, y, z): frame b -> frame a for q "a <- b". */
void msd_quat_to_matrix(const double q[4], msd_mat3 *R);
/* The internal joint frames and the constants in them (model build, src/frames.c). */
void msd_build_frames(msd_model *m);

/* ---- joint rotations in the internal frames (msd_model): A'_k = Rz(gamma) Rx(alpha) Rz(theta') ---- */

/* y = R x for a turn about coordinate axis i by (c, s): e_i1 -> c e_i1 + s e_i2 */
static inline void turn_by(int i, double c, double s, const double x[3], double y[3])
{
    const int i1 = (i + 1) % 3, i2 = (i + 2) % 3;
    y[i] = x[i];
    y[i1] = c * x[i1] - s * x[i2];
    y[i2] = s * x[i1] + c * x[i2];
}

/* S = R J R^T for symmetric J and a turn about axis i by (c, s), with (c2, s2) of twice the
 * angle: the (i1, i2) block turns by the double angle (10 multiplications). S may alias J. */
static inline void sym_turn_by(int i, double c, double s, double c2, double s2,
                               const msd_mat3 *J, msd_mat3 *S)
{
    const int i1 = (i + 1) % 3, i2 = (i + 2) % 3;
    const double a11 = J->m[i1][i1], a22 = J->m[i2][i2], a12 = J->m[i1][i2];
    const double a1i = J->m[i1][i], a2i = J->m[i2][i], aii = J->m[i][i];
    const double mean = 0.5 * (a11 + a22), half = 0.5 * (a11 - a22);
    const double t = half * c2 - a12 * s2;
    S->m[i][i] = aii;
    S->m[i1][i1] = mean + t;
    S->m[i2][i2] = mean - t;
    S->m[i1][i2] = S->m[i2][i1] = half * s2 + a12 * c2;
    S->m[i1][i] = S->m[i][i1] = c * a1i - s * a2i;
    S->m[i2][i] = S->m[i][i2] = s * a1i + c * a2i;
}

/* y = Rx(t) x, or Rx(t)^T x when tr (a constant at every call site); y may not alias x */
static inline void rx_apply(const msd_turn *t, int tr, const double x[3], double y[3])
{
    y[0] = x[0];
    switch (t->kind) {
    case MSD_TURN_0:
        y[1] = x[1];
        y[2] = x[2];
        break;
    case MSD_TURN_90: /* Rx(90) x = (x0, -x2, x1) */
        y[1] = tr ? x[2] : -x[2];
        y[2] = tr ? -x[1] : x[1];
        break;
    case MSD_TURN_M90: /* Rx(-90) x = (x0, x2, -x1) */
        y[1] = tr ? -x[2] : x[2];
        y[2] = tr ? x[1] : -x[1];
        break;
    case MSD_TURN_180:
        y[1] = -x[1];
        y[2] = -x[2];
        break;
    default:
        turn_by(0, t->c, tr ? -t->s : t->s, x, y);
        break;
    }
}

/* y = Rz(t) x, or Rz(t)^T x when tr; y may not alias x */
static inline void rz_apply(const msd_turn *t, int tr, const double x[3], double y[3])
{
    y[2] = x[2];
    switch (t->kind) {
    case MSD_TURN_0:
        y[0] = x[0];
        y[1] = x[1];
        break;
    case MSD_TURN_90: /* Rz(90) x = (-x1, x0, x2) */
        y[0] = tr ? x[1] : -x[1];
        y[1] = tr ? -x[0] : x[0];
        break;
    case MSD_TURN_M90: /* Rz(-90) x = (x1, -x0, x2) */
        y[0] = tr ? -x[1] : x[1];
        y[1] = tr ? x[0] : -x[0];
        break;
    case MSD_TURN_180:
        y[0] = -x[0];
        y[1] = -x[1];
        break;
    default:
        turn_by(2, t->c, tr ? -t->s : t->s, x, y);
        break;
    }
}

/* Symmetric S = P J P^T from six entries of J: S_ij = e_ij J_(pi_i pi_j), filled symmetrically. */
static inline void sym_set(msd_mat3 *S, double s00, double s11, double s22, double s01,
                           double s02, double s12)
{
    S->m[0][0] = s00;
    S->m[1][1] = s11;
    S->m[2][2] = s22;
    S->m[0][1] = S->m[1][0] = s01;
    S->m[0][2] = S->m[2][0] = s02;
    S->m[1][2] = S->m[2][1] = s12;
}

/* S = Rx(t) J Rx(t)^T for symmetric J (S may not alias J) */
static inline void rx_sym(const msd_turn *t, const msd_mat3 *J, msd_mat3 *S)
{
    const double(*j)[3] = (const double(*)[3])J->m;
    switch (t->kind) {
    case MSD_TURN_0: *S = *J; break;
    case MSD_TURN_90: sym_set(S, j[0][0], j[2][2], j[1][1], -j[0][2], j[0][1], -j[1][2]); break;
    case MSD_TURN_M90: sym_set(S, j[0][0], j[2][2], j[1][1], j[0][2], -j[0][1], -j[1][2]); break;
    case MSD_TURN_180: sym_set(S, j[0][0], j[1][1], j[2][2], -j[0][1], -j[0][2], j[1][2]); break;
    default: sym_turn_by(0, t->c, t->s, t->c2, t->s2, J, S); break;
    }
}

/* S = Rz(t) J Rz(t)^T for symmetric J (S may not alias J) */
static inline void rz_sym(const msd_turn *t, const msd_mat3 *J, msd_mat3 *S)
{
    const double(*j)[3] = (const double(*)[3])J->m;
    switch (t->kind) {
    case MSD_TURN_0: *S = *J; break;
    case MSD_TURN_90: sym_set(S, j[1][1], j[0][0], j[2][2], -j[0][1], -j[1][2], j[0][2]); break;
    case MSD_TURN_M90: sym_set(S, j[1][1], j[0][0], j[2][2], -j[0][1], j[1][2], -j[0][2]); break;
    case MSD_TURN_180: sym_set(S, j[0][0], j[1][1], j[2][2], j[0][1], -j[0][2], -j[1][2]); break;
    default: sym_turn_by(2, t->c, t->s, t->c2, t->s2, J, S); break;
    }
}

/* y = A'_k x: link k' -> parent (k-1)' */
static inline void joint_apply(const msd_model *m, const msd_work *w, int k, const double x[3],
                               double y[3])
{
    double a[3];
    turn_by(2, w->cos_theta[k], w->sin_theta[k], x, a);
    if (m->turn_gamma[k].kind == MSD_TURN_0) {
        rx_apply(&m->turn_alpha[k], 0, a, y);
    } else {
        double b[3];
        rx_apply(&m->turn_alpha[k], 0, a, b);
        rz_apply(&m->turn_gamma[k], 0, b, y);
    }
}

/* y = A'_k^T x: parent (k-1)' -> link k' */
static inline void joint_apply_t(const msd_model *m, const msd_work *w, int k, const double x[3],
                                 double y[3])
{
    double a[3];
    if (m->turn_gamma[k].kind == MSD_TURN_0) {
        rx_apply(&m->turn_alpha[k], 1, x, a);
    } else {
        double b[3];
        rz_apply(&m->turn_gamma[k], 1, x, b);
        rx_apply(&m->turn_alpha[k], 1, b, a);
    }
    turn_by(2, w->cos_theta[k], -w->sin_theta[k], a, y);
}

/* S = A'_k J A'_k^T for symmetric J (S may not alias J) */
static inline void joint_sym(const msd_model *m, const msd_work *w, int k, const msd_mat3 *J,
                             msd_mat3 *S)
{
    msd_mat3 a;
    sym_turn_by(2, w->cos_theta[k], w->sin_theta[k], w->cos_2theta[k], w->sin_2theta[k], J, &a);
    if (m->turn_gamma[k].kind == MSD_TURN_0) {
        rx_sym(&m->turn_alpha[k], &a, S);
    } else {
        msd_mat3 b;
        rx_sym(&m->turn_alpha[k], &a, &b);
        rz_sym(&m->turn_gamma[k], &b, S);
    }
}

/* out = e_z x x (the internal joint axis is z) */
static inline void z_cross(const double x[3], double out[3])
{
    out[0] = -x[1];
    out[1] = x[0];
    out[2] = 0.0;
}

/* ---- stages of one derivative evaluation (docs/equations.md order) ---- */

/* rotations: cos and sin of the internal joint angles (and of twice them), k = 1..n */
void msd_stage_rotations(const msd_model *m, const double *theta, msd_work *w);
/* mass properties: composite C_k and J_k about O_k, inward (Eqs. 37-38) */
void msd_stage_composites(const msd_model *m, msd_work *w);
/* mass matrix M from the composites (base block, joint columns Eqs. 39, 46-47) */
void msd_stage_mass_matrix(const msd_model *m, msd_work *w);
/* Cholesky factorisation M = L D L^T; MSD_ERR_SINGULAR if M is not numerically positive definite */
msd_status msd_stage_cholesky(msd_work *w);
/* solve L D L^T x = b (dof entries) */
void msd_stage_solve(const msd_work *w, const double *b, double *x);
/* inward pass: relative linear momenta Q_k and angular momenta H_k (about O_k) */
void msd_stage_momenta(const msd_model *m, msd_work *w);
/* inward pass: composite external loads F_k, G_k; joint torques from motors, springs, dampers */
void msd_stage_loads(const msd_model *m, const msd_loads *ld, const double *theta, msd_work *w);

/* Mass-matrix pipeline shared by rate recovery and derivatives: rotations, composites,
 * matrix, Cholesky. */
msd_status msd_factor_mass_matrix(const msd_model *m, const double *theta, msd_work *w);

/* Rates by the O(N) articulated-body factorisation (rotations done); also sets w->w, w->v. */
msd_status msd_stage_rates_articulated(const msd_model *m, const double *p, msd_work *w);

/* Rates from the state's momenta into w->rates (physical rates whatever the form), by the
 * model's method; with velocities, also the body velocities w->w, w->v of the motion the
 * momenta describe (relative to the centre of mass in the ORBIT form). */
msd_status msd_recover_rates(const msd_model *m, const msd_state *s, msd_work *w,
                             int velocities);

/* outward pass from the base velocity v0 (base frame) and the rates' w_base and thetadot */
void msd_stage_velocities_from(const msd_model *m, const double v0[3], msd_work *w);
/* composite first moments C_k only (the articulated path does not form the J_k) */
void msd_stage_first_moments(const msd_model *m, msd_work *w);
/* R(q) of a quaternion of any non-zero norm (the rotation of q / |q|) */
void msd_quat_to_matrix_any(const double q[4], msd_mat3 *R);

/* One derivative evaluation without argument checks (used by the integrator's stages). */
msd_status msd_eval(const msd_model *m, const msd_state *s, const msd_loads *loads, msd_work *w,
                    msd_state *d);

/* Whether [p, p + size) and [q, q + q_size) share a byte (msd.h, ALIASING): the addresses
 * compared as integers (uintptr_t), since relational operators on pointers to distinct
 * objects are undefined; differences, not sums, so that no size can wrap around. NULL and
 * empty ranges (size 0) never overlap. */
static inline int msd_overlaps(const void *p, size_t size, const void *q, size_t q_size)
{
    if (p == NULL || q == NULL) {
        return 0;
    }
    const uintptr_t a = (uintptr_t)p, b = (uintptr_t)q;
    return a <= b ? b - a < size : a - b < q_size;
}

/* Whether the argument [p, p + size) shares a byte with the workspace *w. */
static inline int msd_overlaps_work(const msd_work *w, const void *p, size_t size)
{
    return msd_overlaps(w, sizeof(*w), p, size);
}

/* Common argument checks. */
msd_status msd_check_model(const msd_model *m);
msd_status msd_check_state(const msd_model *m, const msd_state *s);
/* The rules of msd_model_build for one body: MSD_ERR_NONFINITE, MSD_ERR_MASS or MSD_ERR_INERTIA. */
msd_status msd_check_body(const msd_body *b);

#endif /* MSD_INTERNAL_H */
