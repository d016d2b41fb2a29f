/* inverse_dynamics.c - Newton-Euler inverse dynamics of the free-flying and the free-floating
 * robot (msd_kinematics.h Eq. 3) over the tree: accelerations outward from each parent,
 * composite forces and moments inward into each parent, projections on the base and the joint
 * axes (a moment for a revolute joint, a force for a prismatic one); the wheels' rate and
 * gyroscopic terms. */
#include "analysis.h"

#include <string.h>

/* ---- Newton-Euler inverse dynamics (inertial components) ---- */

/* The loads acting at the state: ext (may be NULL) with its callback evaluated. */
static msd_status loads_at_state(const msd_model *model, const msd_state *state,
                                 const msd_rates *V, const msd_loads *ext, msd_loads *out)
{
    if (ext == NULL) {
        return msd_loads_zero(out);
    }
    *out = *ext;
    if (ext->callback != NULL) {
        out->callback = NULL;
        out->tangent = NULL;
        if (ext->callback(model, state, V, NULL, out, ext->user) != 0) {
            return MSD_ERR_CALLBACK;
        }
    }
    return MSD_OK;
}

/* Generalised force q (6 + n) needed beyond the loads L and the joint springs/dampers for
 * the acceleration A at the rates V. Outward: accelerations of O_k and of body k; inward:
 * composite force and moment of the subtree about O_k; projection on the base (base frame)
 * and axes. Children come after their parents, so the index order is a valid pass order. */
static void newton_euler(const msd_model *model, const msd_kinematics *K, const double *theta,
                         const msd_rates *V, const msd_rates *A, const msd_loads *L,
                         const double wheel_moment[3], double *q)
{
    const int n = model->n;
    double w[MSD_MAX_LINKS + 1][3], al[MSD_MAX_LINKS + 1][3], acc[MSD_MAX_LINKS + 1][3];
    double f[MSD_MAX_LINKS + 1][3], g[MSD_MAX_LINKS + 1][3];
    const msd_mat3 *R0 = &K->R[0];
    double v0[3], tmp[3];
    m3_mul_v(w[0], R0, V->w_base);
    m3_mul_v(al[0], R0, A->w_base); /* d/dt (R_0 w_0) = R_0 dw_0/dt (w x w = 0) */
    m3_mul_v(v0, R0, V->v_base);
    m3_mul_v(acc[0], R0, A->v_base); /* d/dt (R_0 v_0) = R_0 dv_0/dt + w_0 x (R_0 v_0) */
    v3_cross(tmp, w[0], v0);
    for (int i = 0; i < 3; ++i) {
        acc[0][i] += tmp[i];
    }
    /* outward, from each body's parent p (b = r_k - r_p): a_Ok = a_Op + alpha_p x b +
     * w_p x (w_p x b); revolute w_k = w_p + a_k thd, alpha_k = alpha_p + a_k thdd +
     * w_p x a_k thd; prismatic (b holds a_k theta_k) w_k = w_p, alpha_k = alpha_p,
     * a_Ok += a_k thdd + 2 w_p x a_k thd (sliding and Coriolis) */
    for (int k = 1; k <= n; ++k) {
        const int p = model->parent[k];
        const double *a = K->axis[k];
        const double td = V->thetadot[k - 1], tdd = A->thetadot[k - 1];
        const double b[3] = {K->r[k][0] - K->r[p][0], K->r[k][1] - K->r[p][1],
                             K->r[k][2] - K->r[p][2]};
        double wa[3], ab[3], wb[3], wwb[3];
        v3_cross(wa, w[p], a);
        v3_cross(ab, al[p], b);
        v3_cross(wb, w[p], b);
        v3_cross(wwb, w[p], wb);
        if (model->type[k] == MSD_JOINT_PRISMATIC) {
            for (int i = 0; i < 3; ++i) {
                w[k][i] = w[p][i];
                al[k][i] = al[p][i];
                acc[k][i] = acc[p][i] + ab[i] + wwb[i] + (a[i] * tdd + 2.0 * wa[i] * td);
            }
            continue;
        }
        for (int i = 0; i < 3; ++i) {
            w[k][i] = w[p][i] + a[i] * td;
            al[k][i] = al[p][i] + a[i] * tdd + wa[i] * td;
            acc[k][i] = acc[p][i] + ab[i] + wwb[i];
        }
    }
    /* per body: f = m a_c - F_ext, g (about O_k) = I_c alpha + w x I_c w + c x m a_c - G_ext */
    for (int k = 0; k <= n; ++k) {
        const msd_body *bd = k == 0 ? &model->base : &model->link[k - 1].body;
        const msd_mat3 *Rk = &K->R[k];
        msd_mat3 In;
        memcpy(In.m, bd->inertia, sizeof(In.m));
        double c[3], ac[3], t1[3], t2[3];
        m3_mul_v(c, Rk, bd->com);
        v3_cross(t1, w[k], c);
        v3_cross(t2, w[k], t1);
        v3_cross(t1, al[k], c);
        for (int i = 0; i < 3; ++i) {
            ac[i] = acc[k][i] + t1[i] + t2[i];
        }
        /* I_c in inertial components applied to x: R I R^T x */
        double wl[3], alpha_l[3], Iw[3], Ia[3];
        m3t_mul_v(wl, Rk, w[k]);
        m3t_mul_v(alpha_l, Rk, al[k]);
        m3_mul_v(Iw, &In, wl);
        m3_mul_v(Ia, &In, alpha_l);
        double hl[3], gl[3];
        v3_cross(hl, wl, Iw);
        for (int i = 0; i < 3; ++i) {
            gl[i] = Ia[i] + hl[i] - L->moment[k][i];
        }
        double gi[3], fe[3], cf[3];
        m3_mul_v(gi, Rk, gl);
        m3_mul_v(fe, Rk, L->force[k]);
        for (int i = 0; i < 3; ++i) {
            f[k][i] = bd->mass * ac[i];
        }
        v3_cross(cf, c, f[k]);
        for (int i = 0; i < 3; ++i) {
            g[k][i] = gi[i] + cf[i];
            f[k][i] -= fe[i];
        }
    }
    /* inward, leaves first (children after their parent): F_p += F_k, G_p += G_k + b x F_k
     * (b = r_k - r_p); joint k takes a_k . G_k (revolute, a torque) or a_k . F_k (prismatic,
     * a force) */
    for (int k = n; k >= 1; --k) {
        const int p = model->parent[k];
        const double b[3] = {K->r[k][0] - K->r[p][0], K->r[k][1] - K->r[p][1],
                             K->r[k][2] - K->r[p][2]};
        double bf[3];
        v3_cross(bf, b, f[k]);
        for (int i = 0; i < 3; ++i) {
            f[p][i] += f[k][i];
            g[p][i] += g[k][i] + bf[i];
        }
        const msd_link *lk = &model->link[k - 1];
        const double spring = -lk->spring_k * (theta[k - 1] - lk->spring_theta0) -
                              lk->damper_c * V->thetadot[k - 1];
        const double *load = model->type[k] == MSD_JOINT_PRISMATIC ? f[k] : g[k];
        q[5 + k] = v3_dot(K->axis[k], load) - L->u[k - 1] - spring;
    }
    m3t_mul_v(q, R0, f[0]);
    m3t_mul_v(q + 3, R0, g[0]);
    for (int i = 0; i < 3; ++i) {
        q[3 + i] += wheel_moment[i];
    }
}

/* What the wheels add to the base's moment equation (base frame): the rate of their axial
 * momenta, sum (u_i - c_i Omega_i) a_i, and the gyroscopic term w_0 x h_w, h_w = sum h_i a_i. */
static void wheel_moment(const msd_model *model, const msd_state *state, const msd_rates *V,
                         const msd_loads *L, double out[3])
{
    double hw[3] = {0.0, 0.0, 0.0};
    out[0] = out[1] = out[2] = 0.0;
    for (int i = 0; i < model->n_wheels; ++i) {
        const double *a = model->wheel_axis[i];
        const double hdot = L->u_wheel[i] - model->wheel_friction[i] * V->wheel_rate[i];
        for (int c = 0; c < 3; ++c) {
            hw[c] += state->hw[i] * a[c];
            out[c] += hdot * a[c];
        }
    }
    double g[3];
    v3_cross(g, V->w_base, hw);
    for (int c = 0; c < 3; ++c) {
        out[c] += g[c];
    }
}

/* Shared set-up of the inverse dynamics: checks, kinematics, rates and loads at the state. */
static msd_status dynamics_setup(const msd_model *model, const msd_state *state,
                                 const msd_loads *ext, msd_kinematics *K, msd_rates *V,
                                 msd_loads *L)
{
    msd_status st = msd_kinematics_compute(model, state, K);
    if (st != MSD_OK) {
        return st;
    }
    st = msd_rates_get(model, state, NULL, V);
    if (st != MSD_OK) {
        return st;
    }
    return loads_at_state(model, state, V, ext, L);
}

static int loads_finite(const msd_loads *L, int n, int wheels)
{
    return msd_all_finite(&L->force[0][0], 3 * (n + 1)) &&
           msd_all_finite(&L->moment[0][0], 3 * (n + 1)) && msd_all_finite(L->u, n) &&
           msd_all_finite(L->u_wheel, wheels);
}

msd_status msd_inverse_dynamics(const msd_model *model, const msd_state *state,
                                const msd_rates *accel, const msd_loads *ext, double *q)
{
    msd_kinematics K;
    msd_rates V;
    msd_loads L;
    msd_status st = dynamics_setup(model, state, ext, &K, &V, &L);
    if (st != MSD_OK) {
        return st;
    }
    if (accel == NULL || q == NULL) {
        return MSD_ERR_NULL;
    }
    const int n = model->n;
    if (!msd_all_finite(accel->v_base, 3) || !msd_all_finite(accel->w_base, 3) ||
        !msd_all_finite(accel->thetadot, n) || !loads_finite(&L, n, model->n_wheels)) {
        return MSD_ERR_NONFINITE;
    }
    double out[MSD_MAX_DOF], wm[3];
    wheel_moment(model, state, &V, &L, wm);
    newton_euler(model, &K, state->theta, &V, accel, &L, wm, out);
    if (!msd_all_finite(out, 6 + n)) {
        return MSD_ERR_NONFINITE;
    }
    memcpy(q, out, (size_t)(6 + n) * sizeof(double));
    return MSD_OK;
}

/* q = M Vdot + b is affine in Vdot: with zero base wrench, M_b Vdot_b = -(b_b + M_bm thdd) */
msd_status msd_inverse_dynamics_free_floating(const msd_model *model, const msd_state *state,
                                              const double *thetaddot, const msd_loads *ext,
                                              double base_accel[6], double *u)
{
    msd_kinematics K;
    msd_rates V;
    msd_loads L;
    msd_status st = dynamics_setup(model, state, ext, &K, &V, &L);
    if (st != MSD_OK) {
        return st;
    }
    const int n = model->n, dof = 6 + n;
    if ((thetaddot == NULL && n > 0) || base_accel == NULL || (u == NULL && n > 0)) {
        return MSD_ERR_NULL;
    }
    if ((n > 0 && !msd_all_finite(thetaddot, n)) || !loads_finite(&L, n, model->n_wheels)) {
        return MSD_ERR_NONFINITE;
    }
    double M[MSD_MAX_DOF * MSD_MAX_DOF];
    msd_mat6 Lb;
    st = msd_mass_and_base_factor(model, state, M, &Lb);
    if (st != MSD_OK) {
        return st;
    }
    msd_rates A;
    memset(&A, 0, sizeof(A));
    double b[MSD_MAX_DOF], wm[3];
    wheel_moment(model, state, &V, &L, wm);
    newton_euler(model, &K, state->theta, &V, &A, &L, wm, b);
    double ab[6];
    for (int i = 0; i < 6; ++i) {
        double s = b[i];
        for (int j = 0; j < n; ++j) {
            s += M[i * dof + 6 + j] * thetaddot[j];
        }
        ab[i] = -s;
    }
    msd_chol6_solve(&Lb, ab);
    double tau[MSD_MAX_LINKS];
    for (int i = 0; i < n; ++i) {
        double s = b[6 + i];
        for (int j = 0; j < 6; ++j) {
            s += M[(6 + i) * dof + j] * ab[j];
        }
        for (int j = 0; j < n; ++j) {
            s += M[(6 + i) * dof + 6 + j] * thetaddot[j];
        }
        tau[i] = s;
    }
    if (!msd_all_finite(ab, 6) || !msd_all_finite(tau, n)) {
        return MSD_ERR_NONFINITE;
    }
    memcpy(base_accel, ab, sizeof(ab));
    if (n > 0) {
        memcpy(u, tau, (size_t)n * sizeof(double));
    }
    return MSD_OK;
}

