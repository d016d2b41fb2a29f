/* derivatives.c - one evaluation of the state derivative (equations.md "State derivatives"):
 * rotations -> composites -> mass matrix -> Cholesky -> rates -> outward velocities ->
 * user loads -> inward momenta and loads -> momentum and kinematic derivatives. */
#include "msd_internal.h"

#include <string.h>

/* The constant loads plus what the user callback adds, in the workspace. */
static msd_status user_loads(const msd_model *m, const msd_state *s, const msd_loads *loads,
                             msd_work *w)
{
    const size_t bodies = (size_t)(m->n + 1);
    memcpy(w->loads.force, loads->force, bodies * sizeof(loads->force[0]));
    memcpy(w->loads.moment, loads->moment, bodies * sizeof(loads->moment[0]));
    memcpy(w->loads.u, loads->u, (size_t)m->n * sizeof(loads->u[0]));
    w->loads.callback = loads->callback;
    w->loads.user = loads->user;
    if (loads->callback(m, s, &w->rates, &w->loads, loads->user) != 0) {
        return MSD_ERR_CALLBACK;
    }
    return MSD_OK;
}

/* Kinematic derivatives: dR_0/dt = R(q_0) v_0 (inertial), dq_0/dt = 1/2 q_0 (x) [0; w_0],
 * dtheta/dt = thetadot. The stages of a step leave q_0 slightly off unit norm, so R is the
 * rotation of q_0 / |q_0|: the homogeneous form q v q* divided by |q|^2. */
static void kinematic_derivatives(const msd_model *m, const msd_state *s, const msd_work *w,
                                  msd_state *d)
{
    const double *q = s->q_base, *wb = w->rates.w_base;
    const double ww = MUL(q[0], q[0]), xx = MUL(q[1], q[1]), yy = MUL(q[2], q[2]),
                 zz = MUL(q[3], q[3]);
    const double inv = DIV(1.0, ADD(ADD(ww, xx), ADD(yy, zz)));
    const double xy = MUL(q[1], q[2]), xz = MUL(q[1], q[3]), yz = MUL(q[2], q[3]);
    const double wx = MUL(q[0], q[1]), wy = MUL(q[0], q[2]), wz = MUL(q[0], q[3]);
    const msd_mat3 R = {{{SUB(ADD(ww, xx), ADD(yy, zz)), MUL(2.0, SUB(xy, wz)), MUL(2.0, ADD(xz, wy))},
                         {MUL(2.0, ADD(xy, wz)), SUB(ADD(ww, yy), ADD(xx, zz)), MUL(2.0, SUB(yz, wx))},
                         {MUL(2.0, SUB(xz, wy)), MUL(2.0, ADD(yz, wx)), SUB(ADD(ww, zz), ADD(xx, yy))}}};
    double Rv[3];
    m3_mul_v(Rv, &R, w->rates.v_base);
    for (int i = 0; i < 3; ++i) {
        d->r_inertial[i] = MUL(Rv[i], inv);
    }
    const double hw[3] = {MUL(0.5, wb[0]), MUL(0.5, wb[1]), MUL(0.5, wb[2])};
    d->q_base[0] = -ADD(ADD(MUL(q[1], hw[0]), MUL(q[2], hw[1])), MUL(q[3], hw[2]));
    d->q_base[1] = ADD(MUL(q[0], hw[0]), SUB(MUL(q[2], hw[2]), MUL(q[3], hw[1])));
    d->q_base[2] = ADD(MUL(q[0], hw[1]), SUB(MUL(q[3], hw[0]), MUL(q[1], hw[2])));
    d->q_base[3] = ADD(MUL(q[0], hw[2]), SUB(MUL(q[1], hw[1]), MUL(q[2], hw[0])));
    for (int k = 0; k < m->n; ++k) {
        d->theta[k] = w->rates.thetadot[k];
    }
    d->t = 1.0;
}

/* Momentum derivatives:
 *   dP_0/dt  = F_0 - w_0 x P_0
 *   dH_0/dt  = G_0 - w_0 x H_0 - v_0 x Q_0
 *   dHa_k/dt = a_k . (G_k - w_k x H_k - v_k x Q_k) + u_k */
static void momentum_derivatives(const msd_model *m, const msd_state *s, const msd_work *w,
                                 msd_state *d)
{
    v3_copy(d->P0, w->F[0]);
    v3_sub_cross(d->P0, w->w[0], s->P0);
    v3_copy(d->H0, w->G[0]);
    v3_sub_cross(d->H0, w->w[0], s->H0);
    v3_sub_cross(d->H0, w->v[0], w->Q[0]);
    /* the internal joint axis is z: only the z components of the cross products are needed */
    for (int k = 1; k <= m->n; ++k) {
        const double *wk = w->w[k], *vk = w->v[k], *H = w->H[k], *Q = w->Q[k];
        const double wxH = SUB(MUL(wk[0], H[1]), MUL(wk[1], H[0]));
        const double vxQ = SUB(MUL(vk[0], Q[1]), MUL(vk[1], Q[0]));
        d->Ha[k - 1] = ADD(SUB(SUB(w->G[k][2], wxH), vxQ), w->u_joint[k - 1]);
    }
}

static int derivative_finite(const msd_model *m, const msd_state *d)
{
    double acc = 0.0;
    for (int i = 0; i < 3; ++i) {
        acc += d->P0[i] + d->H0[i] + d->r_inertial[i];
    }
    for (int i = 0; i < 4; ++i) {
        acc += d->q_base[i];
    }
    for (int k = 0; k < m->n; ++k) {
        acc += d->Ha[k] + d->theta[k];
    }
    /* a sum of finite numbers can overflow to Inf only if some term is huge: still reject */
    return isfinite(acc);
}

/* The derivative without argument checks (the integrator's stages). */
msd_status msd_eval(const msd_model *m, const msd_state *s, const msd_loads *loads, msd_work *w,
                    msd_state *d)
{
    int velocities_done;
    msd_status st = msd_recover_rates(m, s, w, &velocities_done);
    if (st != MSD_OK) {
        return st;
    }
    if (!velocities_done) {
        msd_stage_velocities(m, w);
    }
    const msd_loads *ld = loads;
    if (loads != NULL && loads->callback != NULL) {
        st = user_loads(m, s, loads, w);
        if (st != MSD_OK) {
            return st;
        }
        ld = &w->loads;
    }
    msd_stage_momenta(m, w);
    v3_copy(w->H[0], s->H0);
    msd_stage_loads(m, ld, s->theta, w);
    momentum_derivatives(m, s, w, d);
    kinematic_derivatives(m, s, w, d);
    return derivative_finite(m, d) ? MSD_OK : MSD_ERR_NONFINITE;
}

msd_status msd_derivatives(const msd_model *model, const msd_state *state,
                           const msd_loads *loads, msd_work *work, msd_state *deriv)
{
    msd_status st = msd_check_model(model);
    if (st != MSD_OK) {
        return st;
    }
    if (work == NULL || deriv == NULL) {
        return MSD_ERR_NULL;
    }
    st = msd_check_state(model, state);
    if (st != MSD_OK) {
        return st;
    }
    msd_state d;
    memset(&d, 0, sizeof(d));
    st = msd_eval(model, state, loads, work, &d);
    if (st != MSD_OK) {
        return st;
    }
    *deriv = d;
    return MSD_OK;
}
