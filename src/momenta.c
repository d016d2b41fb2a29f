/* momenta.c - the momenta stage: the inward pass of composite momenta about each joint
 * (docs/equations.md section 6). */
#include "msd_internal.h"

/* Inward pass, k = N..0: body k's own momenta plus, for every child c, with A = A_c,
 * b = b_c and u = w_k x b (+ s_c thetadot_c for a prismatic joint sliding along s_c: the
 * velocity of O_c relative to a point of body k at O_c):
 *   Q_k = w_k x c_k + sum_c (A Q_c + M_c u)                     (Q_k = P_k - M_k v_k)
 *   H_k = c_k x v_k + j_k w_k + sum_c (A H_c + b x (A P_c)),
 *   A P_c = A Q_c + M_c (v_k + u).
 * Q holds no v at all, so v_k x Q_k (= v_k x P_k) has no cancellation at orbital speed.
 * H_0 is a state: it is not recomputed here (the form sets w->H[0], msd_form_loads). */
MSD_KERNEL void momenta(const msd_model *m, msd_work *w, const int plain)
{
    for (int k = m->n; k >= 0; --k) {
        const double *wk = w->w[k], *vk = w->v[k], *c = m->c_int[k];
        double *Q = w->Q[k], *H = w->H[k];
        v3_cross(Q, wk, c);
        if (k > 0) {
            v3_cross(H, c, vk);
            double jw[3];
            m3_mul_v(jw, &m->j_int[k], wk);
            for (int i = 0; i < 3; ++i) {
                H[i] += jw[i];
            }
        }
        for (int ch = tree_first_child(m, plain, k); ch != 0; ch = tree_next_child(m, plain, ch)) {
            const double *b = joint_b(m, w, plain, ch);
            const double Mo = m->mass_composite[ch];
            double AQ[3], wb[3];
            joint_apply(m, w, ch, w->Q[ch], AQ);
            v3_cross(wb, wk, b);
            if (joint_slides(m, plain, ch)) { /* O_c also slides: + s_c thetadot_c */
                v3_add_scaled(wb, w->rates.thetadot[ch - 1], m->slide_int[ch]);
            }
            for (int i = 0; i < 3; ++i) {
                Q[i] = Q[i] + AQ[i] + Mo * wb[i];
            }
            if (k > 0) {
                double AH[3], AP[3];
                joint_apply(m, w, ch, w->H[ch], AH);
                for (int i = 0; i < 3; ++i) {
                    AP[i] = AQ[i] + Mo * (vk[i] + wb[i]);
                    H[i] += AH[i];
                }
                v3_add_cross(H, b, AP);
            }
        }
    }
}

void msd_stage_momenta(const msd_model *m, msd_work *w)
{
    if (model_plain(m)) {
        momenta(m, w, 1);
    } else {
        momenta(m, w, 0);
    }
}
