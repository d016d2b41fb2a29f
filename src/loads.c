/* loads.c - the loads stages of one evaluation: the user's loads (the load callback), and the
 * inward pass of composite loads and the joint torques (docs/equations.md section 7). */
#include "msd_internal.h"

#include <string.h>

/* The constant loads, kept in the workspace: what msd_work_loads returns, and where the
 * callback adds its loads. */
void msd_stage_keep_loads(const msd_model *m, const msd_loads *loads, msd_work *w)
{
    const size_t bodies = (size_t)(m->n + 1);
    memcpy(w->loads.force, loads->force, bodies * sizeof(loads->force[0]));
    memcpy(w->loads.moment, loads->moment, bodies * sizeof(loads->moment[0]));
    memcpy(w->loads.u, loads->u, (size_t)m->n * sizeof(loads->u[0]));
    memcpy(w->loads.u_wheel, loads->u_wheel, sizeof(loads->u_wheel));
    v3_copy(w->loads.accel_inertial, loads->accel_inertial);
    w->loads.callback = loads->callback;
    w->loads.user = loads->user;
}

/* What the user callback adds to the kept loads. It is called only with finite rates (the
 * derivative of rates that overflowed is not finite anyway: MSD_ERR_NONFINITE). */
msd_status msd_stage_callback(const msd_model *m, const msd_state *s, const msd_loads *loads,
                              msd_work *w)
{
    if (!msd_rates_finite(m, &w->rates)) {
        return MSD_ERR_NONFINITE;
    }
    /* the Cholesky path formed M, whose joint diagonal is J^a: a controller need not redo it */
    const double *Ja = m->rates_method == MSD_RATES_ARTICULATED ? NULL : w->Ja;
    /* the callback sees the stage's state with its attitude quaternion normalised (the stages
     * of a step leave it slightly off unit norm, which public functions would reject) */
    msd_state sn = *s;
    q4_normalise(sn.q_base, sn.q_base);
    if (loads->callback(m, &sn, &w->rates, Ja, &w->loads, loads->user) != 0) {
        return MSD_ERR_CALLBACK;
    }
    return MSD_OK;
}

/* The outermost body that carries an external load (-1 if none). */
static int outermost_loaded(const msd_model *m, const msd_loads *ld)
{
    if (ld == NULL) {
        return -1;
    }
    for (int k = m->n; k >= 0; --k) {
        const double *f = ld->force[k], *g = ld->moment[k];
        if (f[0] != 0.0 || f[1] != 0.0 || f[2] != 0.0 || g[0] != 0.0 || g[1] != 0.0 ||
            g[2] != 0.0) {
            return k;
        }
    }
    return -1;
}

/* Inward pass, k = N..0: body k's own loads plus, for every child c, with A = A_c, b = b_c:
 *   F_k = f_k + sum_c A F_c
 *   G_k = g_k + sum_c (A G_c + b x (A F_c))
 * and the joint torques (forces) u_k = motor - k (theta - theta0) - c thetadot. A NULL ld
 * means no external loads and no motors. Composites of the bodies beyond the outermost loaded
 * body (a higher index: so is every body of their subtrees) are zero: the pass starts there
 * (no work at all for a system without external loads). */
MSD_KERNEL void composite_loads(const msd_model *m, const msd_loads *ld, const double *theta,
                                msd_work *w, const int plain)
{
    const int outer = outermost_loaded(m, ld);
    for (int k = m->n; k > outer; --k) {
        v3_zero(w->F[k]);
        v3_zero(w->G[k]);
    }
    for (int k = outer; k >= 0; --k) {
        double *F = w->F[k], *G = w->G[k];
        if (m->U_identity[k]) {
            v3_copy(F, ld->force[k]);
            v3_copy(G, ld->moment[k]);
        } else { /* the user's link frame to the internal frame */
            m3t_mul_v(F, &m->U[k], ld->force[k]);
            m3t_mul_v(G, &m->U[k], ld->moment[k]);
        }
        for (int c = tree_first_child(m, plain, k); c != 0 && c <= outer;
             c = tree_next_child(m, plain, c)) {
            double AF[3], AG[3];
            joint_apply(m, w, c, w->F[c], AF);
            joint_apply(m, w, c, w->G[c], AG);
            for (int i = 0; i < 3; ++i) {
                F[i] += AF[i];
                G[i] += AG[i];
            }
            v3_add_cross(G, joint_b(m, w, plain, c), AF);
        }
    }
    for (int k = 0; k < m->n; ++k) {
        const msd_link *l = &m->link[k];
        double u = ld != NULL ? ld->u[k] : 0.0;
        if (l->spring_k != 0.0) {
            u -= l->spring_k * (theta[k] - l->spring_theta0);
        }
        if (l->damper_c != 0.0) {
            u -= l->damper_c * w->rates.thetadot[k];
        }
        w->u_joint[k] = u;
    }
}

void msd_stage_loads(const msd_model *m, const msd_loads *ld, const double *theta, msd_work *w)
{
    if (model_plain(m)) {
        composite_loads(m, ld, theta, w, 1);
    } else {
        composite_loads(m, ld, theta, w, 0);
    }
}
