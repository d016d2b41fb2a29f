/* turns.h - the joint rotations in the internal frames (msd.h, msd_model): turns about a
 * coordinate axis, exact for multiples of 90 degrees, applied to vectors and to symmetric
 * matrices, and A'_k = Rz(gamma) Rx(alpha) Rz(theta') of one joint from the rotations stage's
 * cos and sin (w->cos_theta, w->sin_theta). Outputs last here (turn_by(..., x, y): y = R x).
 * Not installed. */
#ifndef MSD_TURNS_H
#define MSD_TURNS_H

#include "vec.h"

/* A function that must be inlined when optimising: each kernel instance (see "the topology
 * as a kernel sees it" below) and the joint rotations it is made of. Unoptimised builds
 * (-O0: the coverage build, which then counts each function's branches once, not per call
 * site) leave it to the compiler; the results are the same bits (-ffp-contract=off). */
#if (defined(__GNUC__) || defined(__clang__)) && defined(__OPTIMIZE__)
#define MSD_KERNEL static inline __attribute__((always_inline))
#else
#define MSD_KERNEL static inline
#endif

/* ---- joint rotations in the internal frames (msd_model): A'_k = Rz(gamma) Rx(alpha) Rz(theta') ---- */

/* y = R x for a turn about coordinate axis i by (c, s): e_i1 -> c e_i1 + s e_i2 */
MSD_KERNEL void turn_by(int i, double c, double s, const double x[3], double y[3])
{
    const int i1 = (i + 1) % 3, i2 = (i + 2) % 3;
    y[i] = x[i];
    y[i1] = c * x[i1] - s * x[i2];
    y[i2] = s * x[i1] + c * x[i2];
}

/* S = R J R^T for symmetric J and a turn about axis i by (c, s), with (c2, s2) of twice the
 * angle: the (i1, i2) block turns by the double angle (10 multiplications). S may alias J. */
MSD_KERNEL void sym_turn_by(int i, double c, double s, double c2, double s2,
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
MSD_KERNEL void rx_apply(const msd_turn *t, int tr, const double x[3], double y[3])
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
MSD_KERNEL void rz_apply(const msd_turn *t, int tr, const double x[3], double y[3])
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
MSD_KERNEL void sym_set(msd_mat3 *S, double s00, double s11, double s22, double s01,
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
MSD_KERNEL void rx_sym(const msd_turn *t, const msd_mat3 *J, msd_mat3 *S)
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
MSD_KERNEL void rz_sym(const msd_turn *t, const msd_mat3 *J, msd_mat3 *S)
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

/* y = A'_k x: link k' -> parent p' */
MSD_KERNEL void joint_apply(const msd_model *m, const msd_work *w, int k, const double x[3],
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

/* y = A'_k^T x: parent p' -> link k' */
MSD_KERNEL void joint_apply_t(const msd_model *m, const msd_work *w, int k, const double x[3],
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
MSD_KERNEL void joint_sym(const msd_model *m, const msd_work *w, int k, const msd_mat3 *J,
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

/* ---- the topology as a kernel sees it ----
 * Each stage is written once for trees and compiled twice: the kernel takes `plain` and its
 * stage function calls it with the constant 1 for a plain model (a serial chain of revolute
 * joints: the parent of k is k - 1, its one child k + 1, nothing slides), whose instance is
 * then the chain's loops, and with 0 for any other (parent[], the child lists, joint types). */

/* 1 for a serial chain of revolute joints */
static inline int model_plain(const msd_model *m)
{
    return m->chain && m->n_prismatic == 0;
}

/* the parent body of link k */
static inline int tree_parent(const msd_model *m, int plain, int k)
{
    return plain ? k - 1 : m->parent[k];
}

/* the children of body k, ascending:
 *   for (int c = tree_first_child(m, plain, k); c != 0; c = tree_next_child(m, plain, c)) */
static inline int tree_first_child(const msd_model *m, int plain, int k)
{
    return plain ? (k < m->n ? k + 1 : 0) : m->child_first[k];
}

static inline int tree_next_child(const msd_model *m, int plain, int c)
{
    return plain ? 0 : m->child_next[c];
}

/* 1 when joint k is prismatic */
static inline int joint_slides(const msd_model *m, int plain, int k)
{
    return !plain && m->type[k] == MSD_JOINT_PRISMATIC;
}

/* b_k of joint k in its parent's internal frame, at the evaluated displacement (msd_work.b
 * when the model has prismatic joints) */
static inline const double *joint_b(const msd_model *m, const msd_work *w, int plain, int k)
{
    return !plain && m->n_prismatic > 0 ? w->b[k] : m->b_int[k];
}

/* out = e_z x x (the internal joint axis is z) */
MSD_KERNEL void z_cross(const double x[3], double out[3])
{
    out[0] = -x[1];
    out[1] = x[0];
    out[2] = 0.0;
}

#endif /* MSD_TURNS_H */
