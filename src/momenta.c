/* momenta.c - the momenta stage: the inward pass of composite momenta about each joint
 * (docs/equations.md section 6). */
#include "msd_internal.h"

/* Inward pass, k = N..0, with A = A_{k+1}, b = b_{k+1}:
 *   Q_k = w_k x c_k + A Q_{k+1} + M_{k+1} (w_k x b)            (Q_k = P_k - M_k v_k)
 *   H_k = c_k x v_k + j_k w_k + A H_{k+1} + b x (A P_{k+1}),
 *   A P_{k+1} = A Q_{k+1} + M_{k+1} (v_k + w_k x b).
 * Q holds no v at all, so v_k x Q_k (= v_k x P_k) has no cancellation at orbital speed.
 * H_0 is a state: it is not recomputed here (the form sets w->H[0], msd_form_loads). */
void msd_stage_momenta(const msd_model *m, msd_work *w)
{
    for (int k = m->n; k >= 0; --k) {
        const double *wk = w->w[k], *vk = w->v[k], *c = m->c_int[k];
        double *Q = w->Q[k], *H = w->H[k];
        v3_cross(Q, wk, c);
        if (k == 0) {
            if (m->n > 0) {
                double AQ[3], wb[3];
                joint_apply(m, w, 1, w->Q[1], AQ);
                v3_cross(wb, wk, m->b_int[1]);
                for (int i = 0; i < 3; ++i) {
                    Q[i] = Q[i] + AQ[i] + m->mass_composite[1] * wb[i];
                }
            }
            break;
        }
        v3_cross(H, c, vk);
        double jw[3];
        m3_mul_v(jw, &m->j_int[k], wk);
        for (int i = 0; i < 3; ++i) {
            H[i] += jw[i];
        }
        if (k < m->n) {
            const double *b = m->b_int[k + 1];
            const double Mo = m->mass_composite[k + 1];
            double AQ[3], AH[3], wb[3], AP[3];
            joint_apply(m, w, k + 1, w->Q[k + 1], AQ);
            joint_apply(m, w, k + 1, w->H[k + 1], AH);
            v3_cross(wb, wk, b);
            for (int i = 0; i < 3; ++i) {
                Q[i] = Q[i] + AQ[i] + Mo * wb[i];
                AP[i] = AQ[i] + Mo * (vk[i] + wb[i]);
                H[i] += AH[i];
            }
            v3_add_cross(H, b, AP);
        }
    }
}
