/* rates.c - the rates stage: the rates V = M^-1 p from the L D L^T factor, the outward pass
 * of body velocities, the wheel rates (docs/equations.md sections 4-5; the O(N) path's rates
 * are in articulated.c). */
#include "msd_internal.h"

/* V = (L D L^T)^{-1} p: [v_0; w_0; thetadot] */
void msd_stage_rates(const msd_model *m, const double *p, msd_work *w)
{
    double V[MSD_MAX_DOF];
    msd_stage_solve(m, w, p, V);
    v3_copy(w->rates.v_base, &V[0]);
    v3_copy(w->rates.w_base, &V[3]);
    for (int k = 0; k < m->n; ++k) {
        w->rates.thetadot[k] = V[6 + k];
    }
}

/* Outward pass, k = 1..N, from the parent p of each link:
 *   w_k = A_k^T w_p + a_k thetadot_k                     (revolute)
 *   v_k = A_k^T (v_p + w_p x b_k) + a_k thetadot_k       (prismatic: w_k = A_k^T w_p) */
MSD_KERNEL void velocities_from(const msd_model *m, const double v0[3], msd_work *w,
                                const int plain)
{
    v3_copy(w->v[0], v0);
    v3_copy(w->w[0], w->rates.w_base);
    for (int k = 1; k <= m->n; ++k) {
        const int p = tree_parent(m, plain, k);
        double t[3];
        joint_apply_t(m, w, k, w->w[p], w->w[k]);
        v3_copy(t, w->v[p]);
        v3_add_cross(t, w->w[p], joint_b(m, w, plain, k));
        joint_apply_t(m, w, k, t, w->v[k]);
        if (joint_slides(m, plain, k)) { /* the joint axis is z */
            w->v[k][2] += w->rates.thetadot[k - 1];
        } else {
            w->w[k][2] += w->rates.thetadot[k - 1];
        }
    }
}

void msd_stage_velocities_from(const msd_model *m, const double v0[3], msd_work *w)
{
    if (model_plain(m)) {
        velocities_from(m, v0, w, 1);
    } else {
        velocities_from(m, v0, w, 0);
    }
}

/* wheel rates relative to the base: Omega_i = h_i / J_i - a_i . w_0 */
void msd_stage_wheel_rates(const msd_model *m, const double *hw, msd_work *w)
{
    for (int i = 0; i < m->n_wheels; ++i) {
        w->rates.wheel_rate[i] = hw[i] / m->wheel_inertia[i] -
                                 v3_dot(m->wheel_axis[i], w->rates.w_base);
    }
}

int msd_rates_finite(const msd_model *m, const msd_rates *r)
{
    int finite = v3_finite(r->v_base) & v3_finite(r->w_base);
    for (int k = 0; k < m->n; ++k) {
        finite &= isfinite(r->thetadot[k]) != 0;
    }
    for (int i = 0; i < m->n_wheels; ++i) {
        finite &= isfinite(r->wheel_rate[i]) != 0;
    }
    return finite;
}
