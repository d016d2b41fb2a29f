/* articulated.c - rates from momenta in O(N) without forming the mass matrix (the paper's
 * conclusion: "a method of avoiding the matrix decomposition altogether"). M V = p is solved by
 * an articulated-body factorisation (Featherstone's algorithm with the momenta in place of the
 * forces and no velocity-product terms):
 *   inward, k = N..1:  U_k = IA_k S, D_k = S^T U_k, u_k = Ha_k - S^T z_k,
 *                      IA_{k-1} = I_{k-1} + X_k^T (IA_k - U_k U_k^T / D_k) X_k,
 *                      z_{k-1}  = X_k^T (z_k + U_k u_k / D_k);
 *   base:              IA_0 V_0 = p_0 - z_0 (6 x 6);
 *   outward, k = 1..N: V'_k = X_k V_{k-1}, thetadot_k = (u_k - U_k . V'_k) / D_k,
 *                      V_k = V'_k + S thetadot_k.
 * Over a tree, every body's IA and z collect the terms of all its children, and the outward
 * pass starts each link from its parent. Spatial vectors are (linear, angular) about the body
 * origin in the internal frame, where the joint axis S is the angular z (revolute) or the
 * linear z (prismatic). The outward pass also yields the body velocities. Two
 * stages: the inward pass (msd_stage_articulated, the position stage of this path, which
 * carries the momenta along) and the base and outward pass (msd_stage_rates_articulated). */
#include "msd_internal.h"

#include <string.h>

/* Pivots below this fraction of the subtree's inertia scale mean M is singular. */
#define PIVOT_REL_TOL 1e-12

/* The spatial inertia of one rigid body about its origin: Ml = m 1, Mc = c^, Ma = j. */
static void body_inertia(const msd_model *m, int k, msd_articulated *I)
{
    const double mass = k == 0 ? m->base.mass : m->link[k - 1].body.mass;
    const double *c = m->c_int[k];
    memset(I, 0, sizeof(*I));
    I->Ml.m[0][0] = I->Ml.m[1][1] = I->Ml.m[2][2] = mass;
    I->Mc.m[0][1] = -c[2];
    I->Mc.m[0][2] = c[1];
    I->Mc.m[1][0] = c[2];
    I->Mc.m[1][2] = -c[0];
    I->Mc.m[2][0] = -c[1];
    I->Mc.m[2][1] = c[0];
    I->Ma = m->j_int[k];
}

/* IA - U U^T / D, with Us = U / D; symmetric blocks computed once and mirrored. */
MSD_KERNEL void downdate(msd_articulated *I, const double U[6], const double Us[6])
{
    for (int i = 0; i < 3; ++i) {
        for (int j = i; j < 3; ++j) {
            I->Ml.m[i][j] = I->Ml.m[j][i] = I->Ml.m[i][j] - Us[i] * U[j];
            I->Ma.m[i][j] = I->Ma.m[j][i] = I->Ma.m[i][j] - Us[3 + i] * U[3 + j];
        }
        for (int j = 0; j < 3; ++j) {
            I->Mc.m[i][j] -= Us[3 + i] * U[j];
        }
    }
}

/* out += X_k^T I X_k: the inertia of body k's subtree seen from the parent origin, in the
 * parent's internal frame. Rotate by A'_k, then move the reference point by b = b_k:
 *   Mc <- b^ Ml + Mc,  Ma <- Ma + b^ Mc^T - Mc_new b^   (Ml unchanged by the shift). */
MSD_KERNEL void add_to_parent(const msd_model *m, const msd_work *w, int k,
                              const msd_articulated *I, msd_articulated *out, const int plain)
{
    msd_mat3 Ml, Ma, T, Mc;
    joint_sym(m, w, k, &I->Ml, &Ml);
    joint_sym(m, w, k, &I->Ma, &Ma);
    for (int i = 0; i < 3; ++i) { /* T = Mc A^T: row i of T is A (row i of Mc) */
        joint_apply(m, w, k, I->Mc.m[i], T.m[i]);
    }
    for (int j = 0; j < 3; ++j) { /* Mc' = A T, column by column */
        const double col[3] = {T.m[0][j], T.m[1][j], T.m[2][j]};
        double r[3];
        joint_apply(m, w, k, col, r);
        Mc.m[0][j] = r[0];
        Mc.m[1][j] = r[1];
        Mc.m[2][j] = r[2];
    }
    const double *b = joint_b(m, w, plain, k);
    msd_mat3 Mcn;
    for (int j = 0; j < 3; ++j) { /* column j of b^ Ml is b x (column j of Ml) */
        const double col[3] = {Ml.m[0][j], Ml.m[1][j], Ml.m[2][j]};
        double bx[3];
        v3_cross(bx, b, col);
        for (int i = 0; i < 3; ++i) {
            Mcn.m[i][j] = bx[i] + Mc.m[i][j];
        }
    }
    for (int i = 0; i < 3; ++i) {
        for (int j = i; j < 3; ++j) {
            /* (b^ Mc^T)_ij = (b x row j of Mc)_i;  (Mcn b^)_ij = (row i of Mcn x b)_j */
            const int i1 = (i + 1) % 3, i2 = (i + 2) % 3, j1 = (j + 1) % 3, j2 = (j + 2) % 3;
            const double W = b[i1] * Mc.m[j][i2] - b[i2] * Mc.m[j][i1];
            const double Z = Mcn.m[i][j1] * b[j2] - Mcn.m[i][j2] * b[j1];
            const double v = out->Ma.m[i][j] + (Ma.m[i][j] + W - Z);
            out->Ma.m[i][j] = out->Ma.m[j][i] = v;
            out->Ml.m[i][j] = out->Ml.m[j][i] = out->Ml.m[i][j] + Ml.m[i][j];
        }
        for (int j = 0; j < 3; ++j) {
            out->Mc.m[i][j] += Mcn.m[i][j];
        }
    }
}

/* z_parent = X_k^T z: p' = A p, h' = A h + b x p'. */
MSD_KERNEL void momentum_to_parent(const msd_model *m, const msd_work *w, int k,
                                   const double z[6], double out[6], const int plain)
{
    joint_apply(m, w, k, &z[0], &out[0]);
    joint_apply(m, w, k, &z[3], &out[3]);
    v3_add_cross(&out[3], joint_b(m, w, plain, k), &out[0]);
}

/* Solve the 6 x 6 symmetric positive definite IA x = r (LDL^T, in place on a copy); a pivot
 * below PIVOT_REL_TOL of the system's scale (its mass for the translational pivots, its
 * inertia bound for the rotational ones) means singular: comparing with the pivot's own
 * diagonal would miss a base far lighter than what it carries. */
MSD_KERNEL msd_status solve6(const msd_articulated *I, double mass, double inertia, const double r[6],
                         double x[6])
{
    double A[6][6], d[6], y[6];
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            A[i][j] = I->Ml.m[i][j];
            A[3 + i][3 + j] = I->Ma.m[i][j];
            A[3 + i][j] = I->Mc.m[i][j];
            A[j][3 + i] = I->Mc.m[i][j];
        }
    }
    for (int j = 0; j < 6; ++j) {
        double dj = A[j][j];
        for (int k = 0; k < j; ++k) {
            dj -= A[j][k] * (A[j][k] * d[k]);
        }
        if (!(dj > PIVOT_REL_TOL * (j < 3 ? mass : inertia))) {
            return MSD_ERR_SINGULAR; /* also catches NaN */
        }
        d[j] = dj;
        const double inv = 1.0 / dj;
        for (int i = j + 1; i < 6; ++i) {
            double e = A[i][j];
            for (int k = 0; k < j; ++k) {
                e -= A[i][k] * (A[j][k] * d[k]);
            }
            A[i][j] = e * inv; /* L_ij */
        }
    }
    for (int i = 0; i < 6; ++i) {
        double s = r[i];
        for (int k = 0; k < i; ++k) {
            s -= A[i][k] * y[k];
        }
        y[i] = s;
    }
    for (int i = 5; i >= 0; --i) {
        double s = y[i] / d[i];
        for (int k = i + 1; k < 6; ++k) {
            s -= A[k][i] * x[k];
        }
        x[i] = s;
    }
    return MSD_OK;
}

/* Inward, k = N..1: U_k, 1 / D_k, the articulated inertias IA of the parents and, in the same
 * pass (the two chains overlap in the processor), u_k and the momenta z of the parents. A
 * parent's IA and z are started by its last child, the first the pass visits (in a chain:
 * IA_{k-1} = I_{k-1} + ..., z_{k-1} = X^T (...), as the recursion reads). */
MSD_KERNEL msd_status articulated(const msd_model *m, const double *p, msd_work *w,
                                  const int plain)
{
    const int n = m->n;
    msd_articulated Ia;
    double zc[6];
    w->dof = 6 + n;
    if (n == 0) {
        body_inertia(m, 0, &w->IA[0]);
        memset(w->z_art[0], 0, sizeof(w->z_art[0]));
    }
    for (int k = n; k >= 1; --k) {
        if (tree_first_child(m, plain, k) == 0) { /* a leaf */
            body_inertia(m, k, &w->IA[k]);
            memset(w->z_art[k], 0, sizeof(w->z_art[k]));
        }
        msd_articulated *I = &w->IA[k];
        double *U = w->U_art[k], *Us = w->U_scaled[k];
        double D, scale;
        if (joint_slides(m, plain, k)) {
            /* U = IA S: the column of the linear z velocity */
            for (int i = 0; i < 3; ++i) {
                U[i] = I->Ml.m[i][2];
                U[3 + i] = I->Mc.m[i][2];
            }
            D = U[2];
            scale = m->mass_composite[k];
        } else {
            /* U = IA S: the column of the angular z velocity */
            for (int i = 0; i < 3; ++i) {
                U[i] = I->Mc.m[2][i];
                U[3 + i] = I->Ma.m[i][2];
            }
            D = U[5];
            scale = m->inertia_scale[k];
        }
        if (!(D > PIVOT_REL_TOL * scale)) {
            return MSD_ERR_SINGULAR; /* also catches NaN */
        }
        const double invD = 1.0 / D;
        w->D_art_inv[k] = invD;
        for (int i = 0; i < 6; ++i) {
            Us[i] = U[i] * invD;
        }
        const double Sz = joint_slides(m, plain, k) ? w->z_art[k][2] : w->z_art[k][5];
        w->u_art[k] = p[5 + k] - Sz;
        Ia = *I;
        downdate(&Ia, U, Us);
        const int par = tree_parent(m, plain, k);
        const int first = tree_next_child(m, plain, k) == 0; /* the parent's last child: first */
        if (first) {
            body_inertia(m, par, &w->IA[par]);
        }
        add_to_parent(m, w, k, &Ia, &w->IA[par], plain);
        for (int i = 0; i < 6; ++i) {
            zc[i] = w->z_art[k][i] + Us[i] * w->u_art[k];
        }
        if (first) {
            momentum_to_parent(m, w, k, zc, w->z_art[par], plain);
        } else {
            double zp[6];
            momentum_to_parent(m, w, k, zc, zp, plain);
            for (int i = 0; i < 6; ++i) {
                w->z_art[par][i] += zp[i];
            }
        }
    }
    return MSD_OK;
}

/* The base, IA_0 V_0 = p_0 - z_0, then outward the joint rates and the body velocities. */
MSD_KERNEL msd_status rates_articulated(const msd_model *m, const double *p, msd_work *w,
                                        const int plain)
{
    const int n = m->n;
    /* base: IA_0 V_0 = p_0 - z_0 */
    double r[6], V0[6];
    for (int i = 0; i < 3; ++i) {
        r[i] = p[i] - w->z_art[0][i];
        r[3 + i] = p[3 + i] - w->z_art[0][3 + i];
    }
    msd_status st = solve6(&w->IA[0], m->mass_composite[0], m->inertia_scale[0], r, V0);
    if (st != MSD_OK) {
        return st;
    }
    v3_copy(w->rates.v_base, &V0[0]);
    v3_copy(w->rates.w_base, &V0[3]);
    v3_copy(w->v[0], &V0[0]);
    v3_copy(w->w[0], &V0[3]);
    /* outward: the joint rates and, on the way, every body's velocity */
    for (int k = 1; k <= n; ++k) {
        const int par = tree_parent(m, plain, k);
        double t[3];
        joint_apply_t(m, w, k, w->w[par], w->w[k]);
        v3_copy(t, w->v[par]);
        v3_add_cross(t, w->w[par], joint_b(m, w, plain, k));
        joint_apply_t(m, w, k, t, w->v[k]);
        const double *Us = w->U_scaled[k];
        double td = w->u_art[k] * w->D_art_inv[k];
        for (int i = 0; i < 3; ++i) {
            td -= Us[i] * w->v[k][i] + Us[3 + i] * w->w[k][i];
        }
        w->rates.thetadot[k - 1] = td;
        if (joint_slides(m, plain, k)) {
            w->v[k][2] += td;
        } else {
            w->w[k][2] += td;
        }
    }
    return MSD_OK;
}

msd_status msd_stage_articulated(const msd_model *m, const double *p, msd_work *w)
{
    return model_plain(m) ? articulated(m, p, w, 1) : articulated(m, p, w, 0);
}

msd_status msd_stage_rates_articulated(const msd_model *m, const double *p, msd_work *w)
{
    return model_plain(m) ? rates_articulated(m, p, w, 1) : rates_articulated(m, p, w, 0);
}
