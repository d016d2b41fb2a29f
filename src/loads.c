/* loads.c - external loads, joint torques, and the inward pass of composite loads
 * (docs/equations.md section 7). */
#include "msd_internal.h"

#include <string.h>

msd_status msd_loads_zero(msd_loads *loads)
{
    if (loads == NULL) {
        return MSD_ERR_NULL;
    }
    memset(loads, 0, sizeof(*loads));
    loads->callback = NULL;
    loads->user = NULL;
    return MSD_OK;
}

static msd_status check_body_index(const msd_loads *loads, const msd_model *model, int body)
{
    msd_status st = msd_check_model(model);
    if (st != MSD_OK) {
        return st;
    }
    if (loads == NULL) {
        return MSD_ERR_NULL;
    }
    if (body < 0 || body > model->n) {
        return MSD_ERR_LINK_COUNT;
    }
    return MSD_OK;
}

/* The force's moment about O_k is rho x f (paper: g = tau + rho x f). */
msd_status msd_loads_add_force(msd_loads *loads, const msd_model *model, int body,
                               const double point[3], const double force[3])
{
    msd_status st = check_body_index(loads, model, body);
    if (st != MSD_OK) {
        return st;
    }
    if (point == NULL || force == NULL) {
        return MSD_ERR_NULL;
    }
    if (!v3_finite(point) || !v3_finite(force)) {
        return MSD_ERR_NONFINITE;
    }
    double mo[3], f_new[3], g_new[3];
    v3_cross(mo, point, force);
    for (int i = 0; i < 3; ++i) {
        f_new[i] = loads->force[body][i] + force[i];
        g_new[i] = loads->moment[body][i] + mo[i];
    }
    if (!v3_finite(f_new) || !v3_finite(g_new)) {
        return MSD_ERR_NONFINITE; /* the moment or a running sum overflowed */
    }
    v3_copy(loads->force[body], f_new);
    v3_copy(loads->moment[body], g_new);
    return MSD_OK;
}

msd_status msd_loads_add_couple(msd_loads *loads, const msd_model *model, int body,
                                const double couple[3])
{
    msd_status st = check_body_index(loads, model, body);
    if (st != MSD_OK) {
        return st;
    }
    if (couple == NULL) {
        return MSD_ERR_NULL;
    }
    if (!v3_finite(couple)) {
        return MSD_ERR_NONFINITE;
    }
    double g_new[3];
    for (int i = 0; i < 3; ++i) {
        g_new[i] = loads->moment[body][i] + couple[i];
    }
    if (!v3_finite(g_new)) {
        return MSD_ERR_NONFINITE;
    }
    v3_copy(loads->moment[body], g_new);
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

/* Inward pass, k = N..0, with A = A_{k+1}, b = b_{k+1}:
 *   F_k = f_k + A F_{k+1}
 *   G_k = g_k + A G_{k+1} + b x (A F_{k+1})
 * and the joint torques u_k = motor - k (theta - theta0) - c thetadot. A NULL ld means no
 * external loads and no motors. Composites outboard of the outermost loaded body are zero:
 * the pass starts there (no work at all for a system without external loads). */
void msd_stage_loads(const msd_model *m, const msd_loads *ld, const double *theta, msd_work *w)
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
        if (k < outer) {
            double AF[3], AG[3];
            joint_apply(m, w, k + 1, w->F[k + 1], AF);
            joint_apply(m, w, k + 1, w->G[k + 1], AG);
            for (int i = 0; i < 3; ++i) {
                F[i] += AF[i];
                G[i] += AG[i];
            }
            v3_add_cross(G, m->b_int[k + 1], AF);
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
