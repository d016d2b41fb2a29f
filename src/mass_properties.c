/* mass_properties.c - composite first and second mass moments about each joint (paper
 * Eqs. 36-38; docs/equations.md section 2), in the internal joint frames. */
#include "msd_internal.h"

/* Inward pass k = N .. 0 over the tree: body k's own moments plus, for every child c, with
 * A = A_c, b = b_c, y = A C_c:
 *   C_k = c_k + sum_c (y + M_c b)
 *   J_k = j_k + sum_c (A J_c A^T - M_c b^ b^ - b^ y^ - y^ b^)
 * Using -b^ b^ = (b.b) 1 - b b^T and b^ y^ + y^ b^ = y b^T + b y^T - 2 (b.y) 1, and with
 * z = M_c b + y, the shift is
 *   (b.z + b.y) 1 - (z b^T + b y^T)        (symmetric; 18 multiplications).
 * In a chain (one child each) these are the sums of the paper's Eqs. 37-38, bit for bit. */
MSD_KERNEL void composites(const msd_model *m, msd_work *w, const int plain)
{
    for (int k = m->n; k >= 0; --k) {
        /* the sums so far: body k's own moments, then (from the first child on) w's */
        const double *C = m->c_int[k];
        const msd_mat3 *J = &m->j_int[k];
        for (int c = tree_first_child(m, plain, k); c != 0; c = tree_next_child(m, plain, c)) {
            const double *b = joint_b(m, w, plain, c);
            const double Mo = m->mass_composite[c];
            double y[3], z[3], zy[3];
            msd_mat3 S;
            joint_apply(m, w, c, w->C[c], y);
            for (int i = 0; i < 3; ++i) {
                z[i] = Mo * b[i] + y[i];
                zy[i] = z[i] + y[i];
                w->C[k][i] = C[i] + z[i];
            }
            joint_sym(m, w, c, &w->J[c], &S);
            const double diag = v3_dot(b, zy);
            for (int i = 0; i < 3; ++i) {
                for (int j = i; j < 3; ++j) {
                    const double off = z[i] * b[j] + b[i] * y[j];
                    double v = J->m[i][j] + S.m[i][j] - off;
                    if (i == j) {
                        v += diag;
                    }
                    w->J[k].m[i][j] = v;
                    w->J[k].m[j][i] = v;
                }
            }
            C = w->C[k];
            J = &w->J[k];
        }
        if (C == m->c_int[k]) { /* a leaf */
            v3_copy(w->C[k], m->c_int[k]);
            w->J[k] = m->j_int[k];
        }
    }
}

void msd_stage_composites(const msd_model *m, msd_work *w)
{
    if (model_plain(m)) {
        composites(m, w, 1);
    } else {
        composites(m, w, 0);
    }
}

/* C_k only (the J_k are not needed on the articulated path): C_k = c_k + sum_c (A C_c + M_c b). */
MSD_KERNEL void first_moments(const msd_model *m, msd_work *w, const int plain)
{
    for (int k = m->n; k >= 0; --k) {
        double C[3];
        v3_copy(C, m->c_int[k]);
        for (int c = tree_first_child(m, plain, k); c != 0; c = tree_next_child(m, plain, c)) {
            const double *b = joint_b(m, w, plain, c);
            const double Mo = m->mass_composite[c];
            double y[3];
            joint_apply(m, w, c, w->C[c], y);
            for (int i = 0; i < 3; ++i) {
                C[i] = C[i] + y[i] + Mo * b[i];
            }
        }
        v3_copy(w->C[k], C);
    }
}

void msd_stage_first_moments(const msd_model *m, msd_work *w)
{
    if (model_plain(m)) {
        first_moments(m, w, 1);
    } else {
        first_moments(m, w, 0);
    }
}
