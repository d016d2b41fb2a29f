/* mass_matrix.c - the generalised mass matrix from the composites (paper Eqs. 39, 46-47;
 * docs/equations.md sections 3-4) and its in-house Cholesky (L D L^T) factorisation. */
#include "msd_internal.h"

/* Smallest pivot accepted, relative to the diagonal entry it came from: below it the mass
 * matrix is singular to working precision (rates would lose more than 12 digits). */
#define PIVOT_REL_TOL 1e-12

/* dof index of joint k (k = 1..N): after v_0 (0..2) and w_0 (3..5) */
#define JOINT_DOF(k) (5 + (k))

MSD_KERNEL void mass_matrix(const msd_model *m, msd_work *w, const int plain)
{
    const int n = m->n;
    double(*M)[MSD_MAX_DOF] = w->M;
    const double M0 = m->mass_composite[0];
    const double *C0 = w->C[0];
    w->dof = 6 + n;

    /* base block: M_vv = M_0 1, M_vw = -C_0^, M_wv = C_0^, M_ww = J_0 */
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            M[i][j] = i == j ? M0 : 0.0;
            M[3 + i][3 + j] = w->J[0].m[i][j];
        }
    }
    const double Cx[3][3] = {{0.0, -C0[2], C0[1]}, {C0[2], 0.0, -C0[0]}, {-C0[1], C0[0], 0.0}};
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            M[3 + i][j] = Cx[i][j];
            M[j][3 + i] = Cx[i][j];
        }
    }

    /* joint columns: f and h are the linear momentum and the angular momentum about the
     * current origin of the subtree of joint col per unit rate of it, carried inward with
     * 3-vectors over its ancestors (no other joint row has an entry in a tree). In the
     * internal frames every joint axis is z: revolute f = z x C_col, h = J_col z (a column of
     * J_col); prismatic f = M_col z, h = C_col x z; the row entry of an ancestor k is the
     * projection a_k . h = h_z (revolute) or a_k . f = f_z (prismatic). */
    if (!plain && !m->chain) {
        for (int i = 6; i < 6 + n; ++i) {
            for (int j = 6; j < 6 + n; ++j) {
                M[i][j] = 0.0;
            }
        }
    }
    for (int col = 1; col <= n; ++col) {
        double f[3], h[3], t[3];
        double diag;
        if (joint_slides(m, plain, col)) {
            const double *C = w->C[col];
            const double Mc = m->mass_composite[col];
            f[0] = 0.0;
            f[1] = 0.0;
            f[2] = Mc;
            h[0] = C[1];
            h[1] = -C[0];
            h[2] = 0.0;
            diag = Mc;
        } else {
            z_cross(w->C[col], f);
            for (int i = 0; i < 3; ++i) {
                h[i] = w->J[col].m[i][2];
            }
            diag = h[2];
        }
        M[JOINT_DOF(col)][JOINT_DOF(col)] = diag;
        w->Ja[col - 1] = diag;
        for (int k = col; k >= 1; k = tree_parent(m, plain, k)) {
            joint_apply(m, w, k, f, t);
            v3_copy(f, t);
            joint_apply(m, w, k, h, t);
            v3_copy(h, t);
            v3_add_cross(h, joint_b(m, w, plain, k), f); /* b_k x f, with f already rotated */
            const int p = tree_parent(m, plain, k);
            if (p >= 1) {
                const double e = joint_slides(m, plain, p) ? f[2] : h[2];
                M[JOINT_DOF(p)][JOINT_DOF(col)] = e;
                M[JOINT_DOF(col)][JOINT_DOF(p)] = e;
            }
        }
        for (int i = 0; i < 3; ++i) {
            M[i][JOINT_DOF(col)] = f[i];
            M[JOINT_DOF(col)][i] = f[i];
            M[3 + i][JOINT_DOF(col)] = h[i];
            M[JOINT_DOF(col)][3 + i] = h[i];
        }
    }
}

void msd_stage_mass_matrix(const msd_model *m, msd_work *w)
{
    if (model_plain(m)) {
        mass_matrix(m, w, 1);
    } else {
        mass_matrix(m, w, 0);
    }
}

/* L_ik is a structural zero of the base block: the angular row 3 + c in column c holds
 * (C_0^)_cc / M_0 = 0 (a skew matrix has a zero diagonal). */
#define BASE_ZERO(i, k) ((k) < 3 && (i) == (k) + 3)

/* m - sum_{k < j} L_ik E_jk. Structural zeros occur only when i or j is an angular row
 * (3..5); those entries take the careful loop, all others the plain one (no branch in it). */
static double row_residual(const msd_work *w, int i, int j, double m)
{
    double s = m;
    int k = 0;
    if (j < 6) {
        for (; k < 3; ++k) {
            if (!BASE_ZERO(i, k) && !BASE_ZERO(j, k)) {
                s -= w->L[i][k] * w->E[j][k];
            }
        }
    }
    for (; k < j; ++k) {
        s -= w->L[i][k] * w->E[j][k];
    }
    return s;
}

/* The dof before dof i in the elimination order of a tree: its parent joint's, the base's
 * last for a joint on the base, and i - 1 within the base block (a dense 6 x 6 block is a
 * chain of six); -1 for the first. */
static int dof_parent(const msd_model *m, int i)
{
    if (i < 6) {
        return i - 1;
    }
    const int p = m->parent[i - 5];
    return p == 0 ? 5 : JOINT_DOF(p);
}

/* Trees: M = L^T D L with L unit lower triangular, leaves first (Featherstone's LTDL): a
 * joint's row has entries only at its ancestors' dofs and the base's, and eliminating it
 * changes only entries among those, so there is no fill-in and the cost follows the depth
 * (sum over joints of depth^2) instead of N^3. The row of joint dof k is kept packed: its
 * joint ancestors nearest first (listed in w->tree_anc[k]), then the base's dofs 5..0, the
 * ancestors of everything; the packed row of an ancestor i (at position q) is the rest of k's
 * after q, so every update runs over contiguous entries. The base's 6 x 6 block, dense, is
 * factored last in w->L[0..5] (unpacked). D^-1 in w->D_inv; the pivot test is the chain
 * path's, against the diagonal of M. */
static msd_status tree_factor(const msd_model *m, msd_work *w)
{
    const int dof = w->dof;
    double(*L)[MSD_MAX_DOF] = w->L;
    double D[MSD_MAX_DOF];
    for (int k = 6; k < dof; ++k) {
        int count = 0;
        for (int j = dof_parent(m, k); j >= 6; j = dof_parent(m, j)) {
            w->tree_anc[k][count++] = j;
        }
        w->tree_anc_count[k] = count;
        for (int r = 0; r < count; ++r) {
            L[k][r] = w->M[k][w->tree_anc[k][r]];
        }
        for (int t = 0; t < 6; ++t) {
            L[k][count + t] = w->M[k][5 - t];
        }
        D[k] = w->M[k][k];
    }
    for (int i = 0; i < 6; ++i) {
        for (int j = 0; j <= i; ++j) {
            L[i][j] = w->M[i][j];
        }
    }
    for (int k = dof - 1; k >= 6; --k) {
        const double d = D[k];
        if (!(d > PIVOT_REL_TOL * w->M[k][k])) {
            w->singular_dof = k;
            return MSD_ERR_SINGULAR; /* also catches NaN */
        }
        const double inv = 1.0 / d;
        w->D_inv[k] = inv;
        double *Lk = L[k];
        const int *anc = w->tree_anc[k];
        const int count = w->tree_anc_count[k];
        for (int q = 0; q < count; ++q) { /* the joint ancestors i, nearest first */
            double *Li = L[anc[q]];
            const double a = Lk[q] * inv;
            D[anc[q]] -= a * Lk[q];
            for (int r = q + 1; r < count + 6; ++r) { /* i's ancestors, the base's last */
                Li[r - q - 1] -= a * Lk[r];
            }
            Lk[q] = a;
        }
        double base[6]; /* the row's base entries by dof (a fixed-size block: unrolled) */
        for (int i = 0; i < 6; ++i) {
            base[i] = Lk[count + 5 - i];
        }
        for (int i = 5; i >= 0; --i) { /* the base's dof i and its ancestors j <= i */
            const double a = base[i] * inv;
            for (int j = i; j >= 0; --j) {
                L[i][j] -= a * base[j];
            }
            Lk[count + 5 - i] = a;
        }
    }
    for (int k = 5; k >= 0; --k) { /* the base block, dense */
        const double d = L[k][k];
        if (!(d > PIVOT_REL_TOL * w->M[k][k])) {
            w->singular_dof = k;
            return MSD_ERR_SINGULAR; /* also catches NaN */
        }
        const double inv = 1.0 / d;
        w->D_inv[k] = inv;
        for (int i = k - 1; i >= 0; --i) {
            const double a = L[k][i] * inv;
            for (int j = i; j >= 0; --j) {
                L[i][j] -= a * L[k][j];
            }
            L[k][i] = a;
        }
    }
    return MSD_OK;
}

/* x = (L^T D L)^{-1} b for the tree factor: L^T y = b leaves first, D, then L x = z root first. */
static void tree_solve(const msd_work *w, const double *b, double *x)
{
    const int dof = w->dof;
    double y[MSD_MAX_DOF] = {0.0}; /* (dof >= 6 always; the analyser cannot know) */
    for (int i = 0; i < dof; ++i) {
        y[i] = b[i];
    }
    for (int k = dof - 1; k >= 6; --k) {
        const double *Lk = w->L[k];
        const int count = w->tree_anc_count[k];
        for (int q = 0; q < count; ++q) {
            y[w->tree_anc[k][q]] -= Lk[q] * y[k];
        }
        const double *base = Lk + count; /* the base's dofs 5..0 */
        const double yk = y[k];
        for (int t = 0; t < 6; ++t) {
            y[5 - t] -= base[t] * yk;
        }
    }
    for (int k = 5; k >= 1; --k) {
        for (int i = k - 1; i >= 0; --i) {
            y[i] -= w->L[k][i] * y[k];
        }
    }
    for (int k = 0; k < dof; ++k) {
        y[k] *= w->D_inv[k];
    }
    for (int k = 1; k < 6; ++k) {
        for (int i = k - 1; i >= 0; --i) {
            y[k] -= w->L[k][i] * y[i];
        }
    }
    for (int k = 6; k < dof; ++k) {
        const double *Lk = w->L[k];
        const int count = w->tree_anc_count[k];
        for (int q = 0; q < count; ++q) {
            y[k] -= Lk[q] * y[w->tree_anc[k][q]];
        }
        const double *base = Lk + count;
        for (int t = 0; t < 6; ++t) {
            y[k] -= base[t] * y[5 - t];
        }
    }
    for (int i = 0; i < dof; ++i) {
        x[i] = y[i];
    }
}

/* M = L D L^T with L unit lower triangular, by columns (Crout), keeping E = L D.
 * Why LDL^T and not L L^T: no square roots, one division per pivot; the pivots are the
 * factorisation's critical path, and the solves need no scaling inside their loops.
 * Why by columns: the entries of a column depend only on earlier columns, so they are
 * independent of each other (the dependency chain is O(dof) long).
 * Base block (M_vv = M_0 1): the first three columns are known in closed form,
 * D_jj = M_0, E_ij = M_ij, L_ij = M_ij / M_0, with L_ij = 0 for i, j < 3, i != j. */
msd_status msd_stage_cholesky(const msd_model *m, msd_work *w)
{
    if (!m->chain) {
        return tree_factor(m, w);
    }
    const int dof = w->dof;
    double *inv = w->D_inv;
    const double M0 = w->M[0][0];
    if (!(M0 > 0.0)) {
        w->singular_dof = 0;
        return MSD_ERR_SINGULAR; /* also catches NaN */
    }
    const double inv0 = 1.0 / M0;
    for (int j = 0; j < 3; ++j) {
        for (int i = 0; i < 3; ++i) {
            w->L[i][j] = i == j ? 1.0 : 0.0;
            w->E[i][j] = i == j ? M0 : 0.0;
        }
        inv[j] = inv0;
        for (int i = 3; i < dof; ++i) {
            w->E[i][j] = w->M[i][j];
            w->L[i][j] = BASE_ZERO(i, j) ? 0.0 : w->M[i][j] * inv0;
        }
    }
    for (int j = 3; j < dof; ++j) {
        const double d = row_residual(w, j, j, w->M[j][j]);
        if (!(d > PIVOT_REL_TOL * w->M[j][j])) {
            w->singular_dof = j;
            return MSD_ERR_SINGULAR; /* also catches NaN */
        }
        w->E[j][j] = d;
        w->L[j][j] = 1.0;
        inv[j] = 1.0 / d;
        for (int i = j + 1; i < dof; ++i) {
            const double e = row_residual(w, i, j, w->M[i][j]);
            w->E[i][j] = e;
            w->L[i][j] = e * inv[j];
        }
    }
    return MSD_OK;
}

/* x = (L D L^T)^{-1} b: L y = b, z = D^{-1} y, L^T x = z, both substitutions in the column
 * (axpy) order so that the updates after each solved entry are independent; L has a unit
 * diagonal, so nothing is scaled inside the loops. x may alias b. */
void msd_stage_solve(const msd_model *m, const msd_work *w, const double *b, double *x)
{
    if (!m->chain) {
        tree_solve(w, b, x);
        return;
    }
    const int dof = w->dof;
    double y[MSD_MAX_DOF];
    for (int i = 0; i < dof; ++i) {
        y[i] = b[i];
    }
    for (int k = 0; k < dof; ++k) {
        int i = k < 3 ? 3 : k + 1; /* the base block of L is the identity */
        for (; i < 6 && k < 3; ++i) { /* angular rows: one structural zero each */
            if (!BASE_ZERO(i, k)) {
                y[i] -= w->L[i][k] * y[k];
            }
        }
        for (; i < dof; ++i) {
            y[i] -= w->L[i][k] * y[k];
        }
    }
    for (int k = 0; k < dof; ++k) {
        y[k] *= w->D_inv[k];
    }
    for (int k = dof - 1; k >= 3; --k) {
        int i = 0;
        for (; i < 3 && k < 6; ++i) {
            if (!BASE_ZERO(k, i)) {
                y[i] -= w->L[k][i] * y[k];
            }
        }
        for (; i < k; ++i) {
            y[i] -= w->L[k][i] * y[k];
        }
    }
    for (int i = 0; i < dof; ++i) {
        x[i] = y[i];
    }
}

/* M^-1 from the factor (stages.h). A chain's M = L D L^T gives M^-1 = L^-T D^-1 L^-1: Y = L^-1
 * by columns (Y_cc = 1, Y_ic = -sum_{k = c..i-1} L_ik Y_kc; the translational rows of L are
 * the identity, the base block's structural zeros are stored as 0), then
 * (M^-1)_rc = sum_{k >= max(r, c)} Y_kr D_k^-1 Y_kc: dof^3 / 3 products where dof solves take
 * dof^3. A tree: one solve per column. */
void msd_stage_inverse(const msd_model *m, const msd_work *w, double (*Minv)[MSD_MAX_DOF])
{
    const int dof = w->dof;
    if (!m->chain) {
        for (int c = 0; c < dof; ++c) {
            double e[MSD_MAX_DOF] = {0.0};
            e[c] = 1.0;
            msd_stage_solve(m, w, e, Minv[c]); /* a column; M^-1 is symmetric */
        }
        return;
    }
    double Y[MSD_MAX_DOF][MSD_MAX_DOF];
    for (int c = 0; c < dof; ++c) {
        Y[c][c] = 1.0;
        for (int i = c + 1; i < dof; ++i) {
            double acc = 0.0;
            for (int k = i < 3 ? i : c; k < i; ++k) {
                acc -= w->L[i][k] * Y[k][c];
            }
            Y[i][c] = acc;
        }
    }
    for (int c = 0; c < dof; ++c) {
        for (int r = 0; r <= c; ++r) {
            double acc = 0.0;
            for (int k = c; k < dof; ++k) {
                acc += Y[k][r] * w->D_inv[k] * Y[k][c];
            }
            Minv[r][c] = acc;
            Minv[c][r] = acc;
        }
    }
}

/* The position stage of the Cholesky path (stages.h). */
msd_status msd_factor_mass_matrix(const msd_model *m, const double *theta, msd_work *w)
{
    msd_stage_rotations(m, theta, w);
    msd_stage_composites(m, w);
    msd_stage_mass_matrix(m, w);
    return msd_stage_cholesky(m, w);
}
