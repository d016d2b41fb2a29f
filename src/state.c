/* state.c - the public functions on states: msd_state_set (states from physical rates),
 * msd_base_position and msd_state_convert (between the PAPER and ORBIT forms). Argument checks,
 * then the stages they need (src/stages.h); what differs by form is in form.c. */
#include "msd_internal.h"

#include <string.h>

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
    if (rates != NULL && !msd_rates_finite(model, rates)) {
        return MSD_ERR_NONFINITE;
    }
    q4_normalise(s.q_base, s.q_base);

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
    msd_form_state_momenta(model, &w, V, hsum, &s);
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
    /* read in full first: r0_inertial may overlap the state */
    msd_work local;
    msd_work *w = work != NULL ? work : &local;
    double r0[3];
    msd_form_base_position(model, state, w, r0);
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
    if (form == state->form) {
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
    target.form = form;
    msd_state out;
    st = msd_state_set(&target, r0, state->q_base, state->theta, &v, state->t, &out);
    if (st != MSD_OK) {
        return st;
    }
    out.t_lo = state->t_lo;
    /* the wheel momenta are the same in both forms: keep them (the round trip through the
     * wheel rates loses them when J_i |a_i . w_0| >> |h_i|) and move H0 by what changed */
    double dh[3] = {0.0, 0.0, 0.0};
    for (int i = 0; i < model->n_wheels; ++i) {
        v3_add_scaled(dh, state->hw[i] - out.hw[i], model->wheel_axis[i]);
        out.hw[i] = state->hw[i];
    }
    msd_form_h0_components(form, out.q_base, dh);
    for (int i = 0; i < 3; ++i) {
        out.H0[i] += dh[i];
    }
    if (!v3_finite(out.H0)) {
        return MSD_ERR_NONFINITE;
    }
    *state = out;
    return MSD_OK;
}
