/* mass_properties.c - composite first and second mass moments about each joint (paper
 * Eqs. 36-38; equations.md "Composite mass properties"). */
#include "msd_internal.h"

/* S = A J A^T for a symmetric J: T = A J, then only the upper triangle of T A^T (symmetry). */
static void rotate_symmetric(const msd_mat3 *A, const msd_mat3 *J, double S[3][3])
{
    double T[3][3];
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            T[i][j] = ADD(ADD(MUL(A->m[i][0], J->m[0][j]), MUL(A->m[i][1], J->m[1][j])),
                          MUL(A->m[i][2], J->m[2][j]));
        }
    }
    for (int i = 0; i < 3; ++i) {
        for (int j = i; j < 3; ++j) {
            S[i][j] = ADD(ADD(MUL(T[i][0], A->m[j][0]), MUL(T[i][1], A->m[j][1])),
                          MUL(T[i][2], A->m[j][2]));
            S[j][i] = S[i][j];
        }
    }
}

/* Inward pass k = N-1 .. 0, with A = A_{k+1}, b = b_{k+1}, y = A C_{k+1}:
 *   C_k = c_k + y + M_{k+1} b
 *   J_k = j_k + A J_{k+1} A^T - M_{k+1} b^ b^ - b^ y^ - y^ b^
 * Using -b^ b^ = (b.b) 1 - b b^T and b^ y^ + y^ b^ = y b^T + b y^T - 2 (b.y) 1, and with
 * z = M_{k+1} b + y (so C_k = c_k + z), the shift is
 *   (b.z + b.y) 1 - (z b^T + b y^T)        (symmetric; 18 multiplications). */
void msd_stage_composites(const msd_model *m, msd_work *w)
{
    const int n = m->n;
    v3_copy(w->C[n], m->c_body[n]);
    w->J[n] = m->j_body[n];
    for (int k = n - 1; k >= 0; --k) {
        const msd_mat3 *A = &w->A[k + 1];
        const double *b = m->link[k].b; /* b_{k+1}: link k+1 is at index k */
        const double Mo = m->mass_composite[k + 1];
        double y[3], z[3], zy[3], S[3][3];
        m3_mul_v(y, A, w->C[k + 1]);
        for (int i = 0; i < 3; ++i) {
            z[i] = ADD(MUL(Mo, b[i]), y[i]);
            zy[i] = ADD(z[i], y[i]);
            w->C[k][i] = ADD(m->c_body[k][i], z[i]);
        }
        rotate_symmetric(A, &w->J[k + 1], S);
        const double diag = v3_dot(b, zy);
        for (int i = 0; i < 3; ++i) {
            for (int j = i; j < 3; ++j) {
                const double off = ADD(MUL(z[i], b[j]), MUL(b[i], y[j]));
                double v = SUB(ADD(m->j_body[k].m[i][j], S[i][j]), off);
                if (i == j) {
                    v = ADD(v, diag);
                }
                w->J[k].m[i][j] = v;
                w->J[k].m[j][i] = v;
            }
        }
    }
}
