/* linearize_exact.c - A = df/dx and B = df/du of the momentum-state dynamics in closed form
 * (docs/equations.md section 15): the tangent-linear form of the velocity, momentum and load
 * passes of one evaluation, with V = M^-1 p solved by the evaluation's factor. PAPER form, no
 * load callback, no uniform field; anything else is MSD_ERR_UNSUPPORTED, for the caller to
 * fall back to differences (linearize.c). */
#include "analysis.h"

#include <string.h>

/* The tangents of the passes along one direction (dV, dtheta), every body in its internal
 * frame k' as the primal quantities of msd_work. */
typedef struct lin_tangent {
    double w[MSD_MAX_LINKS + 1][3]; /* d w_k */
    double v[MSD_MAX_LINKS + 1][3]; /* d v_k */
    double Q[MSD_MAX_LINKS + 1][3]; /* d Q_k */
    double H[MSD_MAX_LINKS + 1][3]; /* d H_k (k = 0 too: the rows of d(M V)) */
    double F[MSD_MAX_LINKS + 1][3]; /* d F_k */
    double G[MSD_MAX_LINKS + 1][3]; /* d G_k */
} lin_tangent;

/* Section 15, outward (Eq. 35 differentiated): with d(A^T y)/dtheta_k = -e_z x (A^T y),
 *   revolute   dw_k = A^T dw_p - dth_k (z x w_k) + z dthd_k,  dv_k = A^T (dv_p + dw_p x b) - dth_k (z x v_k)
 *   prismatic  dw_k = A^T dw_p,  dv_k = A^T (dv_p + dw_p x b' + w_p x s_k dth_k) + z dthd_k */
static void tangent_velocities(const msd_model *m, const msd_work *w, int plain, const double *dV,
                               const double *dth, lin_tangent *t)
{
    v3_copy(t->v[0], &dV[0]);
    v3_copy(t->w[0], &dV[3]);
    for (int k = 1; k <= m->n; ++k) {
        const int p = tree_parent(m, plain, k);
        double y[3];
        joint_apply_t(m, w, k, t->w[p], t->w[k]);
        v3_copy(y, t->v[p]);
        v3_add_cross(y, t->w[p], joint_b(m, w, plain, k));
        if (joint_slides(m, plain, k)) {
            double db[3] = {0.0, 0.0, 0.0};
            v3_add_scaled(db, dth[k - 1], m->slide_int[k]);
            v3_add_cross(y, w->w[p], db);
            joint_apply_t(m, w, k, y, t->v[k]);
            t->v[k][2] += dV[5 + k];
        } else {
            double zw[3], zv[3];
            joint_apply_t(m, w, k, y, t->v[k]);
            z_cross(w->w[k], zw);
            z_cross(w->v[k], zv);
            v3_add_scaled(t->w[k], -dth[k - 1], zw);
            v3_add_scaled(t->v[k], -dth[k - 1], zv);
            t->w[k][2] += dV[5 + k];
        }
    }
}

/* out = d(A_c x) = A_c dx + dth_c A_c (z x x) (revolute c; prismatic: A_c dx) */
static void tangent_turn(const msd_model *m, const msd_work *w, int plain, int c, double dth,
                         const double x[3], const double dx[3], double out[3])
{
    joint_apply(m, w, c, dx, out);
    if (!joint_slides(m, plain, c) && dth != 0.0) {
        double zx[3], Azx[3];
        z_cross(x, zx);
        joint_apply(m, w, c, zx, Azx);
        v3_add_scaled(out, dth, Azx);
    }
}

/* Section 15, inward (section 6 differentiated), k = N..0, every child c with A = A_c, b = b'_c,
 * db = s_c dth_c (prismatic c), u = w_k x b (+ s_c thetadot_c):
 *   dQ_k = dw_k x c_k + sum_c (d(A Q_c) + M_c du),  du = dw_k x b + w_k x db (+ s_c dthd_c)
 *   dH_k = c_k x dv_k + j_k dw_k + sum_c (d(A H_c) + db x AP + b x dAP),
 *   AP = A Q_c + M_c (v_k + u),  dAP = d(A Q_c) + M_c (dv_k + du) */
static void tangent_momenta(const msd_model *m, const msd_work *w, int plain, const double *dV,
                            const double *dth, lin_tangent *t)
{
    for (int k = m->n; k >= 0; --k) {
        const double *c = m->c_int[k];
        double *dQ = t->Q[k], *dH = t->H[k], jw[3];
        v3_cross(dQ, t->w[k], c);
        v3_cross(dH, c, t->v[k]);
        m3_mul_v(jw, &m->j_int[k], t->w[k]);
        for (int i = 0; i < 3; ++i) {
            dH[i] += jw[i];
        }
        for (int ch = tree_first_child(m, plain, k); ch != 0; ch = tree_next_child(m, plain, ch)) {
            const double *b = joint_b(m, w, plain, ch);
            const double Mo = m->mass_composite[ch], dq = dth[ch - 1];
            double AQ[3], dAQ[3], dAH[3], u[3], du[3], db[3] = {0.0, 0.0, 0.0};
            joint_apply(m, w, ch, w->Q[ch], AQ);
            tangent_turn(m, w, plain, ch, dq, w->Q[ch], t->Q[ch], dAQ);
            tangent_turn(m, w, plain, ch, dq, w->H[ch], t->H[ch], dAH);
            v3_cross(u, w->w[k], b);
            v3_cross(du, t->w[k], b);
            if (joint_slides(m, plain, ch)) {
                v3_add_scaled(u, w->rates.thetadot[ch - 1], m->slide_int[ch]);
                v3_add_scaled(du, dV[5 + ch], m->slide_int[ch]);
                v3_add_scaled(db, dq, m->slide_int[ch]);
                v3_add_cross(du, w->w[k], db);
            }
            double AP[3], dAP[3];
            for (int i = 0; i < 3; ++i) {
                dQ[i] += dAQ[i] + Mo * du[i];
                AP[i] = AQ[i] + Mo * (w->v[k][i] + u[i]);
                dAP[i] = dAQ[i] + Mo * (t->v[k][i] + du[i]);
                dH[i] += dAH[i];
            }
            v3_add_cross(dH, db, AP);
            v3_add_cross(dH, b, dAP);
        }
    }
}

/* Section 15, the composite loads (section 7 differentiated; only the joint angles move them):
 *   dF_k = sum_c d(A F_c),  dG_k = sum_c (d(A G_c) + db x A F_c + b x d(A F_c)) */
static void tangent_loads(const msd_model *m, const msd_work *w, int plain, const double *dth,
                          lin_tangent *t)
{
    for (int k = m->n; k >= 0; --k) {
        double *dF = t->F[k], *dG = t->G[k];
        v3_zero(dF);
        v3_zero(dG);
        for (int ch = tree_first_child(m, plain, k); ch != 0; ch = tree_next_child(m, plain, ch)) {
            const double dq = dth[ch - 1];
            double AF[3], dAF[3], dAG[3], db[3] = {0.0, 0.0, 0.0};
            joint_apply(m, w, ch, w->F[ch], AF);
            tangent_turn(m, w, plain, ch, dq, w->F[ch], t->F[ch], dAF);
            tangent_turn(m, w, plain, ch, dq, w->G[ch], t->G[ch], dAG);
            if (joint_slides(m, plain, ch)) {
                v3_add_scaled(db, dq, m->slide_int[ch]);
            }
            for (int i = 0; i < 3; ++i) {
                dF[i] += dAF[i];
                dG[i] += dAG[i];
            }
            v3_add_cross(dG, db, AF);
            v3_add_cross(dG, joint_b(m, w, plain, ch), dAF);
        }
    }
}

/* The tangent along (dV, dth) of d(M V) (dp, dof entries) and of the momentum rows of f
 * (dfm: dP_0, dH_0, dHa; 6 + n entries) at fixed states P_0, H_0:
 *   d dP_0 = dF_0 - dw_0 x P_0,   d dH_0 = dG_0 - dw_0 x H_0 - dv_0 x Q_0 - v_0 x dQ_0
 *   revolute  d dHa_k = (dG_k - dw_k x H_k - w_k x dH_k - dv_k x Q_k - v_k x dQ_k)_z + du_k
 *   prismatic d dPa_k = (dF_k - dw_k x P_k - w_k x dP_k)_z + du_k,  dP_k = dQ_k + M_k dv_k
 *   du_k = -spring_k dth_k - damper_k dthd_k.  loaded: whether w->F, w->G are not all zero. */
static void tangent(const msd_model *m, const msd_state *s, const msd_work *w, int plain,
                    int loaded, const double *dV, const double *dth, lin_tangent *t, double *dp,
                    double *dfm)
{
    tangent_velocities(m, w, plain, dV, dth, t);
    tangent_momenta(m, w, plain, dV, dth, t);
    if (loaded) {
        tangent_loads(m, w, plain, dth, t);
    } else {
        memset(t->F, 0, sizeof(t->F));
        memset(t->G, 0, sizeof(t->G));
    }
    const double M0 = m->mass_composite[0];
    for (int i = 0; i < 3; ++i) {
        dp[i] = t->Q[0][i] + M0 * t->v[0][i];
        dp[3 + i] = t->H[0][i];
    }
    double *dP0 = &dfm[0], *dH0 = &dfm[3];
    v3_copy(dP0, t->F[0]);
    v3_sub_cross(dP0, t->w[0], s->P0);
    v3_copy(dH0, t->G[0]);
    v3_sub_cross(dH0, t->w[0], s->H0);
    v3_sub_cross(dH0, t->v[0], w->Q[0]);
    v3_sub_cross(dH0, w->v[0], t->Q[0]);
    for (int k = 1; k <= m->n; ++k) {
        const msd_link *l = &m->link[k - 1];
        const double *wk = w->w[k], *vk = w->v[k], *dw = t->w[k], *dv = t->v[k];
        const double du = -l->spring_k * dth[k - 1] - l->damper_c * dV[5 + k];
        if (joint_slides(m, plain, k)) {
            const double Mk = m->mass_composite[k];
            const double P[2] = {w->Q[k][0] + Mk * vk[0], w->Q[k][1] + Mk * vk[1]};
            const double dP[3] = {t->Q[k][0] + Mk * dv[0], t->Q[k][1] + Mk * dv[1],
                                  t->Q[k][2] + Mk * dv[2]};
            dp[5 + k] = dP[2];
            dfm[5 + k] = t->F[k][2] - (dw[0] * P[1] - dw[1] * P[0]) -
                         (wk[0] * dP[1] - wk[1] * dP[0]) + du;
            continue;
        }
        const double *H = w->H[k], *Q = w->Q[k], *dH = t->H[k], *dQ = t->Q[k];
        dp[5 + k] = dH[2];
        dfm[5 + k] = t->G[k][2] - (dw[0] * H[1] - dw[1] * H[0]) - (wk[0] * dH[1] - wk[1] * dH[0]) -
                     (dv[0] * Q[1] - dv[1] * Q[0]) - (vk[0] * dQ[1] - vk[1] * dQ[0]) + du;
    }
}

/* The kinematic and wheel rows of a column whose rates move by dV (section 15):
 *   d dR_0 = R(q_0) dv_0 (as R_h / |q|^2),  d dq_0 = 1/2 q_0 (x) [0; dw_0],  d dtheta = dthd,
 *   d dh_i = beta_i a_i . dw_0 */
static void kinematic_rows(const msd_model *m, const msd_state *s, const msd_attitude *a,
                           const double *dV, double *col)
{
    const int n = m->n;
    double r[3];
    m3_mul_v(r, &a->Rh, &dV[0]);
    for (int i = 0; i < 3; ++i) {
        col[6 + n + i] = r[i] * a->inv;
    }
    const double hw[3] = {0.5 * dV[3], 0.5 * dV[4], 0.5 * dV[5]};
    q4_mul_pure(&col[9 + n], s->q_base, hw);
    for (int k = 0; k < n; ++k) {
        col[13 + n + k] = dV[6 + k];
    }
    for (int i = 0; i < m->n_wheels; ++i) {
        col[13 + 2 * n + i] = m->wheel_friction[i] * v3_dot(m->wheel_axis[i], &dV[3]);
    }
}

/* What the closed form supports: PAPER form, no callback, no uniform field. */
static msd_status supported(const msd_state *s, const msd_loads *loads)
{
    if (s->form != MSD_FORM_PAPER) {
        return MSD_ERR_UNSUPPORTED;
    }
    if (loads != NULL) {
        const double *au = loads->accel_inertial;
        if (loads->callback != NULL || au[0] != 0.0 || au[1] != 0.0 || au[2] != 0.0) {
            return MSD_ERR_UNSUPPORTED;
        }
    }
    return MSD_OK;
}

/* B: the inputs enter with constant coefficients (joint torques dHa, F_0 dP_0, G_0 dH_0 in the
 * base's internal frame U_0^T, wheel torques dh). */
static void input_matrix(const msd_model *m, int nx, int nu, double *B)
{
    const int n = m->n;
    memset(B, 0, sizeof(double) * (size_t)(nx * nu));
    for (int k = 0; k < n; ++k) {
        B[(6 + k) * nu + k] = 1.0;
    }
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            const double u = m->U_identity[0] ? (i == j ? 1.0 : 0.0) : m->U[0].m[j][i];
            B[i * nu + n + j] = u;
            B[(3 + i) * nu + n + 3 + j] = u;
        }
    }
    for (int i = 0; i < m->n_wheels; ++i) {
        B[(13 + 2 * n + i) * nu + n + 6 + i] = 1.0;
    }
}

/* Columns of the momentum states (section 15): dV = M^-1 e_j, the rates' part only (the direct
 * terms of P_0 and H_0 are added by direct_terms). */
static void momentum_columns(const msd_model *m, const msd_state *s, const msd_attitude *a,
                             const msd_work *w, int plain, int loaded, int nx, double *Al)
{
    const int dof = 6 + m->n;
    static const double zero[MSD_MAX_LINKS] = {0.0};
    lin_tangent t;
    double e[MSD_MAX_DOF] = {0.0}, dV[MSD_MAX_DOF], dp[MSD_MAX_DOF], col[MSD_LIN_MAX_X] = {0.0};
    for (int j = 0; j < dof; ++j) {
        e[j] = 1.0;
        msd_stage_solve(m, w, e, dV);
        e[j] = 0.0;
        tangent(m, s, w, plain, loaded, dV, zero, &t, dp, col);
        kinematic_rows(m, s, a, dV, col);
        for (int i = 0; i < nx; ++i) {
            Al[i * nx + j] = col[i];
        }
    }
}

/* Columns of the joint angles: the explicit tangent at fixed V, plus the rates' change
 * dV = -M^-1 d(M V)/dtheta_j carried by the momentum columns already formed (linear in dV). */
static void angle_columns(const msd_model *m, const msd_state *s, const msd_work *w, int plain,
                          int loaded, int nx, double *Al)
{
    const int n = m->n, dof = 6 + n;
    static const double zeroV[MSD_MAX_DOF] = {0.0};
    lin_tangent t;
    double dth[MSD_MAX_LINKS] = {0.0}, dp[MSD_MAX_DOF], col[MSD_LIN_MAX_X] = {0.0};
    for (int j = 0; j < n; ++j) {
        dth[j] = 1.0;
        tangent(m, s, w, plain, loaded, zeroV, dth, &t, dp, col);
        dth[j] = 0.0;
        const int cj = 13 + n + j;
        for (int i = 0; i < nx; ++i) {
            double acc = i < dof ? col[i] : 0.0;
            for (int c = 0; c < dof; ++c) {
                acc -= Al[i * nx + c] * dp[c];
            }
            Al[i * nx + cj] = acc;
        }
    }
}

/* Wheel momenta enter p = [P_0; H_0 - sum_i h_i a_i; Ha] like -a_i in H_0 (a combination of
 * the H_0 columns' rates part), and the wheel's own friction: d dh_i / dh_i = -beta_i / J_i. */
static void wheel_columns(const msd_model *m, int nx, double *Al)
{
    const int n = m->n;
    for (int q = 0; q < m->n_wheels; ++q) {
        const int cq = 13 + 2 * n + q;
        const double *ax = m->wheel_axis[q];
        for (int i = 0; i < nx; ++i) {
            Al[i * nx + cq] = -(ax[0] * Al[i * nx + 3] + ax[1] * Al[i * nx + 4] +
                                ax[2] * Al[i * nx + 5]);
        }
        Al[cq * nx + cq] -= m->wheel_friction[q] / m->wheel_inertia[q];
    }
}

/* What the states change directly (not through V): -w_0 x dP_0 in dP_0/dt and -w_0 x dH_0 in
 * dH_0/dt, and the attitude's columns: d(R_h v_0 / |q|^2)/dq_i = 2 vec(e_i (x) [0; v_0] (x)
 * q*) / |q|^2 - 2 q_i R_h v_0 / |q|^4 and d dq_0/dq_i = 1/2 e_i (x) [0; w_0]. */
static void direct_terms(const msd_model *m, const msd_state *s, const msd_attitude *a,
                         const msd_work *w, int nx, double *Al)
{
    const int n = m->n;
    const double *w0 = w->rates.w_base, *v0 = w->rates.v_base;
    for (int j = 0; j < 3; ++j) {
        double e[3] = {0.0, 0.0, 0.0}, c[3];
        e[j] = 1.0;
        v3_cross(c, w0, e);
        for (int i = 0; i < 3; ++i) {
            Al[i * nx + j] -= c[i];
            Al[(3 + i) * nx + 3 + j] -= c[i];
        }
    }
    const double *q = s->q_base;
    const double qc[4] = {q[0], -q[1], -q[2], -q[3]};
    const double vq[4] = {0.0, v0[0], v0[1], v0[2]};
    const double hw[3] = {0.5 * w0[0], 0.5 * w0[1], 0.5 * w0[2]};
    double Rv[3], vqc[4];
    m3_mul_v(Rv, &a->Rh, v0);
    q4_mul(vqc, vq, qc);
    for (int j = 0; j < 4; ++j) {
        double ej[4] = {0.0, 0.0, 0.0, 0.0}, prod[4], dq[4];
        ej[j] = 1.0;
        q4_mul(prod, ej, vqc);
        const int cj = 9 + n + j;
        for (int i = 0; i < 3; ++i) {
            Al[(6 + n + i) * nx + cj] =
                2.0 * prod[1 + i] * a->inv - 2.0 * q[j] * a->inv * a->inv * Rv[i];
        }
        q4_mul_pure(dq, ej, hw);
        for (int i = 0; i < 4; ++i) {
            Al[(9 + n + i) * nx + cj] = dq[i];
        }
    }
}

msd_status msd_linearize_exact(const msd_model *model, const msd_state *state,
                               const msd_loads *loads, msd_work *work, double *A, double *B)
{
    msd_status st = msd_check_model(model);
    if (st == MSD_OK) {
        st = msd_check_state(model, state);
    }
    if (st == MSD_OK && (A == NULL || B == NULL || work == NULL)) {
        st = MSD_ERR_NULL;
    }
    if (st == MSD_OK) {
        st = supported(state, loads);
    }
    msd_state d;
    memset(&d, 0, sizeof(d));
    if (st == MSD_OK) {
        st = msd_eval(model, state, loads, work, &d); /* the primal passes, into work */
    }
    if (st == MSD_OK && model->rates_method == MSD_RATES_ARTICULATED) {
        st = msd_factor_mass_matrix(model, state->theta, work); /* M's factor for the solves */
    }
    if (st != MSD_OK) {
        return st;
    }
    const msd_model *m = model;
    const int plain = model_plain(m);
    const int n = m->n, nx = 13 + 2 * n + m->n_wheels, nu = 6 + n + m->n_wheels;
    int loaded = 0;
    for (int k = 0; k <= n; ++k) {
        loaded |= v3_dot(work->F[k], work->F[k]) != 0.0 || v3_dot(work->G[k], work->G[k]) != 0.0;
    }
    msd_attitude att;
    msd_quat_to_matrix_homogeneous(state->q_base, &att.Rh, &att.inv);
    /* A is assembled in local storage and written only when every entry is finite */
    double Al[MSD_LIN_MAX_X * MSD_LIN_MAX_X];
    memset(Al, 0, sizeof(double) * (size_t)(nx * nx));
    momentum_columns(m, state, &att, work, plain, loaded, nx, Al);
    angle_columns(m, state, work, plain, loaded, nx, Al);
    wheel_columns(m, nx, Al);
    direct_terms(m, state, &att, work, nx, Al);
    if (!msd_all_finite(Al, nx * nx)) {
        return MSD_ERR_NONFINITE;
    }
    memcpy(A, Al, sizeof(double) * (size_t)(nx * nx));
    input_matrix(m, nx, nu, B);
    return MSD_OK;
}
