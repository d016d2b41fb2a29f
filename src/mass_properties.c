/* mass_properties.c - composite first and second mass moments about each joint (paper
 * Eqs. 36-38; docs/equations.md section 2), in the internal joint frames. */
#include "msd_internal.h"

/* Inward pass k = N-1 .. 0, with A = A_{k+1}, b = b_{k+1}, y = A C_{k+1}:
 *   C_k = c_k + y + M_{k+1} b
 *   J_k = j_k + A J_{k+1} A^T - M_{k+1} b^ b^ - b^ y^ - y^ b^
 * Using -b^ b^ = (b.b) 1 - b b^T and b^ y^ + y^ b^ = y b^T + b y^T - 2 (b.y) 1, and with
 * z = M_{k+1} b + y (so C_k = c_k + z), the shift is
 *   (b.z + b.y) 1 - (z b^T + b y^T)        (symmetric; 18 multiplications). */
void msd_stage_composites(const msd_model *m, msd_work *w)
{
    const int n = m->n;
    v3_copy(w->C[n], m->c_int[n]);
    w->J[n] = m->j_int[n];
    for (int k = n - 1; k >= 0; --k) {
        const double *b = m->b_int[k + 1];
        const double Mo = m->mass_composite[k + 1];
        double y[3], z[3], zy[3];
        msd_mat3 S;
        joint_apply(m, w, k + 1, w->C[k + 1], y);
        for (int i = 0; i < 3; ++i) {
            z[i] = Mo * b[i] + y[i];
            zy[i] = z[i] + y[i];
            w->C[k][i] = m->c_int[k][i] + z[i];
        }
        joint_sym(m, w, k + 1, &w->J[k + 1], &S);
        const double diag = v3_dot(b, zy);
        for (int i = 0; i < 3; ++i) {
            for (int j = i; j < 3; ++j) {
                const double off = z[i] * b[j] + b[i] * y[j];
                double v = m->j_int[k].m[i][j] + S.m[i][j] - off;
                if (i == j) {
                    v += diag;
                }
                w->J[k].m[i][j] = v;
                w->J[k].m[j][i] = v;
            }
        }
    }
}

/* C_k only (the J_k are not needed on the articulated path): C_k = c_k + A C_{k+1} + M_{k+1} b. */
void msd_stage_first_moments(const msd_model *m, msd_work *w)
{
    const int n = m->n;
    v3_copy(w->C[n], m->c_int[n]);
    for (int k = n - 1; k >= 0; --k) {
        const double *b = m->b_int[k + 1];
        const double Mo = m->mass_composite[k + 1];
        double y[3];
        joint_apply(m, w, k + 1, w->C[k + 1], y);
        for (int i = 0; i < 3; ++i) {
            w->C[k][i] = m->c_int[k][i] + y[i] + Mo * b[i];
        }
    }
}
