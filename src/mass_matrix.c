/* mass_matrix.c - the generalised mass matrix from the composites (paper Eqs. 39, 46-47;
 * equations.md "Generalised mass matrix") and its in-house Cholesky factorisation. */
#include "msd_internal.h"

/* Smallest pivot accepted, relative to the diagonal entry it came from: below it the mass
 * matrix is singular to working precision (rates would lose more than 12 digits). */
#define PIVOT_REL_TOL 1e-12

/* dof index of joint k (k = 1..N): after v_0 (0..2) and w_0 (3..5) */
#define JOINT_DOF(k) (5 + (k))

void msd_stage_mass_matrix(const msd_model *m, msd_work *w)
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

    /* joint columns: f and n are the linear momentum and the angular momentum about the
     * current origin of bodies m..N per unit rate of joint m, carried inward with 3-vectors */
    for (int col = 1; col <= n; ++col) {
        double f[3], h[3], t[3];
        axis_cross(m, col, w->C[col], f);
        axis_image(m, col, &w->J[col], h);
        const double diag = axis_dot(m, col, h);
        M[JOINT_DOF(col)][JOINT_DOF(col)] = diag;
        w->Ja[col - 1] = diag;
        for (int k = col - 1; k >= 0; --k) {
            const msd_mat3 *A = &w->A[k + 1];
            m3_mul_v(t, A, f);
            v3_copy(f, t);
            m3_mul_v(t, A, h);
            v3_copy(h, t);
            v3_add_cross(h, m->link[k].b, f); /* b_{k+1} x f, with f already rotated */
            if (k >= 1) {
                const double e = axis_dot(m, k, h);
                M[JOINT_DOF(k)][JOINT_DOF(col)] = e;
                M[JOINT_DOF(col)][JOINT_DOF(k)] = e;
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

/* M = L L^T, lower triangle of L, by columns (Cholesky-Crout).
 * Why by columns: every entry of column j depends only on columns < j, so the entries of one
 * column are independent and the dependency chain through the divisions and square roots is
 * O(dof) long, not O(dof^2) as in the row-by-row (Banachiewicz) order.
 * Why reciprocals: each column needs one division, not one per entry (w->L_inv_diag keeps
 * 1 / L_jj for the solve as well).
 * Base block (M_vv = M_0 1): the first three columns are known in closed form,
 * L_jj = sqrt(M_0) and L_ij = M_ij / sqrt(M_0), with L_ij = 0 for i, j < 3, i != j. */
msd_status msd_stage_cholesky(msd_work *w)
{
    const int dof = w->dof;
    double(*L)[MSD_MAX_DOF] = w->L;
    const double(*M)[MSD_MAX_DOF] = (const double(*)[MSD_MAX_DOF])w->M;
    double *inv = w->L_inv_diag;
    const double M0 = M[0][0];
    if (!(M0 > 0.0)) {
        return MSD_ERR_SINGULAR; /* also catches NaN */
    }
    const double s0 = SQRT(M0), inv0 = DIV(1.0, s0);
    for (int j = 0; j < 3; ++j) {
        for (int i = 0; i < 3; ++i) {
            L[i][j] = i == j ? s0 : 0.0;
        }
        inv[j] = inv0;
        for (int i = 3; i < dof; ++i) {
            L[i][j] = MUL(M[i][j], inv0);
        }
    }
    for (int j = 3; j < dof; ++j) {
        double d = M[j][j];
        for (int k = 0; k < j; ++k) {
            d = SUB(d, MUL(L[j][k], L[j][k]));
        }
        if (!(d > PIVOT_REL_TOL * M[j][j])) {
            return MSD_ERR_SINGULAR; /* also catches NaN */
        }
        L[j][j] = SQRT(d);
        inv[j] = DIV(1.0, L[j][j]);
        for (int i = j + 1; i < dof; ++i) {
            double e = M[i][j];
            for (int k = 0; k < j; ++k) {
                e = SUB(e, MUL(L[i][k], L[j][k]));
            }
            L[i][j] = MUL(e, inv[j]);
        }
    }
    return MSD_OK;
}

/* x = (L L^T)^{-1} b: forward substitution L y = b, then back substitution L^T x = y, both in
 * the column (axpy) order so that the updates after each solved entry are independent. The
 * first three columns of L are diagonal within the base block (see above): their forward
 * updates start at row 3. x may alias b. */
void msd_stage_solve(const msd_work *w, const double *b, double *x)
{
    const int dof = w->dof;
    const double *inv = w->L_inv_diag;
    double y[MSD_MAX_DOF];
    for (int i = 0; i < dof; ++i) {
        y[i] = b[i];
    }
    for (int k = 0; k < dof; ++k) {
        y[k] = MUL(y[k], inv[k]);
        for (int i = k < 3 ? 3 : k + 1; i < dof; ++i) {
            y[i] = SUB(y[i], MUL(w->L[i][k], y[k]));
        }
    }
    for (int k = dof - 1; k >= 0; --k) {
        y[k] = MUL(y[k], inv[k]);
        for (int i = (k < 3 ? k : 0); i < k; ++i) {
            y[i] = SUB(y[i], MUL(w->L[k][i], y[k]));
        }
    }
    for (int i = 0; i < dof; ++i) {
        x[i] = y[i];
    }
}

msd_status msd_factor_mass_matrix(const msd_model *m, const double *theta, msd_work *w)
{
    msd_stage_rotations(m, theta, w);
    msd_stage_composites(m, w);
    msd_stage_mass_matrix(m, w);
    return msd_stage_cholesky(w);
}
