/* rates.c - from momenta to rates and back: Cholesky rate recovery, the outward velocity
 * pass and the inward momentum pass (docs/equations.md sections 4-6). */
#include "msd_internal.h"

#include <string.h>

/* Outward pass, k = 1..N:
 *   w_k = A_k^T w_{k-1} + a_k thetadot_k
 *   v_k = A_k^T (v_{k-1} + w_{k-1} x b_k) */
void msd_stage_velocities_from(const msd_model *m, const double v0[3], msd_work *w)
{
    v3_copy(w->v[0], v0);
    v3_copy(w->w[0], w->rates.w_base);
    for (int k = 1; k <= m->n; ++k) {
        double t[3];
        joint_apply_t(m, w, k, w->w[k - 1], w->w[k]);
        w->w[k][2] += w->rates.thetadot[k - 1]; /* the joint axis is z */
        v3_copy(t, w->v[k - 1]);
        v3_add_cross(t, w->w[k - 1], m->b_int[k]);
        joint_apply_t(m, w, k, t, w->v[k]);
    }
}

/* Inward pass, k = N..0, with A = A_{k+1}, b = b_{k+1}:
 *   Q_k = w_k x c_k + A Q_{k+1} + M_{k+1} (w_k x b)            (Q_k = P_k - M_k v_k)
 *   H_k = c_k x v_k + j_k w_k + A H_{k+1} + b x (A P_{k+1}),
 *   A P_{k+1} = A Q_{k+1} + M_{k+1} (v_k + w_k x b).
 * Q holds no v at all, so v_k x Q_k (= v_k x P_k) has no cancellation at orbital speed.
 * H_0 is a state: it is not recomputed here (the caller copies it into w->H[0]). */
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

/* The momentum vector p that M V = p is solved for:
 *   PAPER: [P_0; H_0; Ha]
 *   ORBIT: [0; R^T L_I; Ha']: the momenta of the motion relative to the centre of mass,
 *          whose solution V' has the base-origin velocity relative to the centre of mass. */
static void momentum_vector(const msd_model *m, const msd_state *s, const msd_mat3 *R,
                            double *p)
{
    if (s->form == MSD_FORM_ORBIT) {
        v3_zero(&p[0]);
        m3t_mul_v(&p[3], R, s->H0);
    } else {
        v3_copy(&p[0], s->P0);
        v3_copy(&p[3], s->H0);
    }
    for (int k = 0; k < m->n; ++k) {
        p[6 + k] = s->Ha[k];
    }
    /* the wheels' axial momenta are part of H0 (and L_I) but not of M V */
    for (int i = 0; i < m->n_wheels; ++i) {
        v3_add_scaled(&p[3], -s->hw[i], m->wheel_axis[i]);
    }
}

msd_status msd_recover_rates(const msd_model *m, const msd_state *s, msd_work *w, int velocities)
{
    /* ORBIT form: the attitude matrix, once, for p' and for v_cm below */
    msd_mat3 R = {{{0.0}}};
    if (s->form == MSD_FORM_ORBIT) {
        msd_quat_to_matrix_any(s->q_base, &R);
    }
    double p[MSD_MAX_DOF];
    momentum_vector(m, s, &R, p);
    w->dof = 6 + m->n;
    if (m->rates_method == MSD_RATES_ARTICULATED) {
        /* the outward pass of the factorisation yields the velocities on the way */
        msd_stage_rotations(m, s->theta, w);
        msd_status sa = msd_stage_rates_articulated(m, p, w);
        if (sa != MSD_OK) {
            return sa;
        }
    } else {
        msd_status st = msd_factor_mass_matrix(m, s->theta, w);
        if (st != MSD_OK) {
            return st;
        }
        double V[MSD_MAX_DOF];
        msd_stage_solve(w, p, V);
        v3_copy(w->rates.v_base, &V[0]);
        v3_copy(w->rates.w_base, &V[3]);
        for (int k = 0; k < m->n; ++k) {
            w->rates.thetadot[k] = V[6 + k];
        }
        if (velocities) {
            msd_stage_velocities_from(m, w->rates.v_base, w);
        }
    }
    /* wheel rates relative to the base: Omega_i = h_i / J_i - a_i . w_0 */
    for (int i = 0; i < m->n_wheels; ++i) {
        w->rates.wheel_rate[i] = s->hw[i] / m->wheel_inertia[i] -
                                 v3_dot(m->wheel_axis[i], w->rates.w_base);
    }
    if (s->form == MSD_FORM_ORBIT) {
        /* v_0 = v_0' + v_cm, v_cm = R^T P_I / M (the velocities above stay relative) */
        m3t_mul_v(w->v_cm, &R, s->P0);
        const double inv_mass = 1.0 / m->mass_composite[0];
        for (int i = 0; i < 3; ++i) {
            w->v_cm[i] *= inv_mass;
            w->rates.v_base[i] += w->v_cm[i];
        }
    }
    return MSD_OK;
}

static int rates_finite(const msd_rates *r, int n, int wheels)
{
    if (!v3_finite(r->v_base) || !v3_finite(r->w_base)) {
        return 0;
    }
    for (int k = 0; k < n; ++k) {
        if (!isfinite(r->thetadot[k])) {
            return 0;
        }
    }
    for (int i = 0; i < wheels; ++i) {
        if (!isfinite(r->wheel_rate[i])) {
            return 0;
        }
    }
    return 1;
}

msd_status msd_rates_get(const msd_model *model, const msd_state *state, msd_work *work,
                         msd_rates *rates)
{
    msd_work local;
    msd_status st = msd_check_model(model);
    if (st == MSD_OK) {
        st = msd_check_state(model, state);
    }
    if (st == MSD_OK && rates == NULL) {
        st = MSD_ERR_NULL;
    }
    if (st == MSD_OK && (msd_overlaps_work(work, model, sizeof(*model)) ||
                         msd_overlaps_work(work, state, sizeof(*state)) ||
                         msd_overlaps_work(work, rates, sizeof(*rates)))) {
        st = MSD_ERR_ALIAS;
    }
    if (st != MSD_OK) {
        return st;
    }
    msd_work *w = work != NULL ? work : &local;
    st = msd_recover_rates(model, state, w, 0);
    if (st != MSD_OK) {
        return st;
    }
    if (!rates_finite(&w->rates, model->n, model->n_wheels)) {
        return MSD_ERR_NONFINITE;
    }
    *rates = w->rates;
    return MSD_OK;
}

/* p = M V (full matrix from the factor stage) */
static void mass_matrix_times(const msd_work *w, const double *V, double *p)
{
    for (int i = 0; i < w->dof; ++i) {
        double acc = 0.0;
        for (int j = 0; j < w->dof; ++j) {
            acc += w->M[i][j] * V[j];
        }
        p[i] = acc;
    }
}

/* ORBIT-form momenta of the physical rates V, without large numbers: the relative velocity of
 * O_0 is v_0' = v_0 - v_cm = -(M_vw w_0 + M_vj thetadot) / M_0 (the coupling part alone), the
 * relative momenta p' = M V' give L_I = R H'_0 and Ha'; P_I = R P_0; R_cm = R_0 + R C_0 / M_0. */
static void orbit_momenta(const msd_model *m, const msd_work *w, const double *V,
                          const double hsum[3], msd_state *s)
{
    const int dof = w->dof;
    const double M0 = m->mass_composite[0];
    double coupling[3], Vr[MSD_MAX_DOF], pr[MSD_MAX_DOF], P[3], rc[3];
    for (int i = 0; i < 3; ++i) {
        double acc = 0.0;
        for (int j = 3; j < dof; ++j) {
            acc += w->M[i][j] * V[j];
        }
        coupling[i] = acc;
        P[i] = M0 * V[i] + acc;
        rc[i] = w->C[0][i] / M0;
    }
    for (int j = 0; j < dof; ++j) {
        Vr[j] = j < 3 ? -coupling[j] / M0 : V[j];
    }
    mass_matrix_times(w, Vr, pr);
    msd_mat3 R;
    msd_quat_to_matrix(s->q_base, &R);
    double Rrc[3];
    m3_mul_v(s->P0, &R, P);
    double H0r[3];
    for (int i = 0; i < 3; ++i) {
        H0r[i] = pr[3 + i] + hsum[i];
    }
    m3_mul_v(s->H0, &R, H0r);
    m3_mul_v(Rrc, &R, rc);
    for (int i = 0; i < 3; ++i) {
        s->r_inertial[i] += Rrc[i];
    }
    for (int k = 0; k < m->n; ++k) {
        s->Ha[k] = pr[6 + k];
    }
}

msd_status msd_state_set(const msd_model *model, const double r_inertial[3],
                         const double q_base[4], const double *theta, const msd_rates *rates,
                         double t, msd_state *state)
{
    msd_status st = msd_check_model(model);
    if (st != MSD_OK) {
        return st;
    }
    if (r_inertial == NULL || q_base == NULL || state == NULL) {
        return MSD_ERR_NULL;
    }
    msd_state s;
    memset(&s, 0, sizeof(s));
    s.t = t;
    v3_copy(s.r_inertial, r_inertial);
    for (int i = 0; i < 4; ++i) {
        s.q_base[i] = q_base[i];
    }
    for (int k = 0; k < model->n; ++k) {
        s.theta[k] = theta != NULL ? theta[k] : 0.0;
    }
    st = msd_check_state(model, &s);
    if (st != MSD_OK) {
        return st;
    }
    if (rates != NULL && !rates_finite(rates, model->n, model->n_wheels)) {
        return MSD_ERR_NONFINITE;
    }
    const double *q = s.q_base;
    const double qn = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    for (int i = 0; i < 4; ++i) {
        s.q_base[i] /= qn;
    }

    /* p = M V, with M checked positive definite so the state can be integrated */
    msd_work w;
    st = msd_factor_mass_matrix(model, s.theta, &w);
    if (st != MSD_OK) {
        return st;
    }
    s.form = model->form;
    double V[MSD_MAX_DOF];
    const int dof = w.dof;
    for (int i = 0; i < dof; ++i) {
        V[i] = 0.0;
    }
    if (rates != NULL) {
        v3_copy(&V[0], rates->v_base);
        v3_copy(&V[3], rates->w_base);
        for (int k = 0; k < model->n; ++k) {
            V[6 + k] = rates->thetadot[k];
        }
    }
    /* wheel momenta h_i = J_i (a_i . w_0 + Omega_i), added to H0 (or L_I) */
    double hsum[3] = {0.0, 0.0, 0.0};
    for (int i = 0; i < model->n_wheels; ++i) {
        const double Om = rates != NULL ? rates->wheel_rate[i] : 0.0;
        if (!isfinite(Om)) {
            return MSD_ERR_NONFINITE;
        }
        s.hw[i] = model->wheel_inertia[i] * (v3_dot(model->wheel_axis[i], &V[3]) + Om);
        v3_add_scaled(hsum, s.hw[i], model->wheel_axis[i]);
    }
    if (s.form == MSD_FORM_PAPER) {
        double p[MSD_MAX_DOF];
        mass_matrix_times(&w, V, p);
        v3_copy(s.P0, &p[0]);
        for (int i = 0; i < 3; ++i) {
            s.H0[i] = p[3 + i] + hsum[i];
        }
        for (int k = 0; k < model->n; ++k) {
            s.Ha[k] = p[6 + k];
        }
    } else {
        orbit_momenta(model, &w, V, hsum, &s);
    }
    for (int i = 0; i < w.dof; ++i) {
        const double pi = i < 3 ? s.P0[i] : (i < 6 ? s.H0[i - 3] : s.Ha[i - 6]);
        if (!isfinite(pi)) {
            return MSD_ERR_NONFINITE;
        }
    }
    *state = s;
    return MSD_OK;
}

msd_status msd_base_position(const msd_model *model, const msd_state *state, msd_work *work,
                             double r0_inertial[3])
{
    msd_status st = msd_check_model(model);
    if (st == MSD_OK) {
        st = msd_check_state(model, state);
    }
    if (st == MSD_OK && r0_inertial == NULL) {
        st = MSD_ERR_NULL;
    }
    if (st == MSD_OK && (msd_overlaps_work(work, model, sizeof(*model)) ||
                         msd_overlaps_work(work, state, sizeof(*state)) ||
                         msd_overlaps_work(work, r0_inertial, 3 * sizeof(double)))) {
        st = MSD_ERR_ALIAS;
    }
    if (st != MSD_OK) {
        return st;
    }
    if (state->form == MSD_FORM_PAPER) {
        double r0[3];
        v3_copy(r0, state->r_inertial); /* read in full first: r0_inertial may overlap it */
        v3_copy(r0_inertial, r0);
        return MSD_OK;
    }
    /* R_0 = R_cm - R C_0 / M_0 */
    msd_work local;
    msd_work *w = work != NULL ? work : &local;
    msd_stage_rotations(model, state->theta, w);
    msd_stage_first_moments(model, w);
    msd_mat3 R;
    msd_quat_to_matrix_any(state->q_base, &R);
    double rc[3], Rrc[3];
    for (int i = 0; i < 3; ++i) {
        rc[i] = w->C[0][i] / model->mass_composite[0];
    }
    m3_mul_v(Rrc, &R, rc);
    double r0[3];
    for (int i = 0; i < 3; ++i) {
        r0[i] = state->r_inertial[i] - Rrc[i];
    }
    if (!v3_finite(r0)) {
        return MSD_ERR_NONFINITE;
    }
    v3_copy(r0_inertial, r0);
    return MSD_OK;
}

msd_status msd_state_convert(const msd_model *model, msd_state *state, msd_form form)
{
    msd_status st = msd_check_model(model);
    if (st == MSD_OK) {
        st = msd_check_state(model, state);
    }
    if (st != MSD_OK) {
        return st;
    }
    if (form != MSD_FORM_PAPER && form != MSD_FORM_ORBIT) {
        return MSD_ERR_OPTION;
    }
    if ((int)form == state->form) {
        return MSD_OK;
    }
    /* through the physical rates and base position, with a model copy set to the target form */
    msd_work w;
    msd_rates v;
    double r0[3];
    st = msd_rates_get(model, state, &w, &v);
    if (st == MSD_OK) {
        st = msd_base_position(model, state, &w, r0);
    }
    if (st != MSD_OK) {
        return st;
    }
    msd_model target = *model;
    target.form = (int)form;
    msd_state out;
    st = msd_state_set(&target, r0, state->q_base, state->theta, &v, state->t, &out);
    if (st != MSD_OK) {
        return st;
    }
    /* the wheel momenta are the same in both forms: keep them (the round trip through the
     * wheel rates loses them when J_i |a_i . w_0| >> |h_i|) and move H0 by what changed */
    double dh[3] = {0.0, 0.0, 0.0};
    for (int i = 0; i < model->n_wheels; ++i) {
        v3_add_scaled(dh, state->hw[i] - out.hw[i], model->wheel_axis[i]);
        out.hw[i] = state->hw[i];
    }
    if (form == MSD_FORM_ORBIT) {
        msd_mat3 R;
        double d[3];
        msd_quat_to_matrix_any(out.q_base, &R);
        m3_mul_v(d, &R, dh);
        v3_copy(dh, d);
    }
    for (int i = 0; i < 3; ++i) {
        out.H0[i] += dh[i];
    }
    if (!v3_finite(out.H0)) {
        return MSD_ERR_NONFINITE;
    }
    *state = out;
    return MSD_OK;
}
