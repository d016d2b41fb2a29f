/* evaluate.c - one evaluation of the state derivative as the list of its stages (msd_eval, in
 * the order of docs/equations.md), each stage in its room (src/stages.h), and the public
 * functions that run the list or its first part: msd_derivatives, msd_rates_get. Every
 * difference between the PAPER and ORBIT forms is in the msd_form_ steps (src/form.c). */
#include "msd_internal.h"

#include <string.h>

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
    for (int i = 0; i < m->n_wheels; ++i) {
        acc += d->hw[i];
    }
    /* a sum of finite numbers can overflow to Inf only if some term is huge: still reject */
    return isfinite(acc);
}


msd_status msd_eval(const msd_model *m, const msd_state *s, const msd_loads *loads, msd_work *w,
                    msd_state *d)
{
    msd_attitude att;
    double p[MSD_MAX_DOF];
    const int articulated = m->rates_method == MSD_RATES_ARTICULATED;
    /* ---- form: the momenta p of M V = p from the states (ORBIT: relative motion) ---- */
    msd_form_momenta(m, s, &att, p);
    /* ---- position: rotations, composites, factor or articulated inertias ---- */
    msd_stage_rotations(m, s->theta, w);
    msd_status st;
    if (articulated) {
        st = msd_stage_articulated(m, w);
    } else {
        msd_stage_composites(m, w);
        msd_stage_mass_matrix(m, w);
        st = msd_stage_cholesky(w);
    }
    if (st != MSD_OK) {
        return st;
    }
    /* ---- rates: V = M^-1 p, the body velocities, the wheel rates ---- */
    if (articulated) {
        st = msd_stage_rates_articulated(m, p, w); /* the velocities on the way */
        if (st != MSD_OK) {
            return st;
        }
    } else {
        msd_stage_rates(m, p, w);
        msd_stage_velocities_from(m, w->rates.v_base, w);
    }
    msd_stage_wheel_rates(m, s->hw, w);
    msd_form_rates(m, s, &att, w);
    /* ---- loads: the user's, with what the callback adds ---- */
    const msd_loads *ld = loads;
    if (loads != NULL && loads->callback != NULL) {
        st = msd_stage_callback(m, s, loads, w);
        if (st != MSD_OK) {
            return st;
        }
        ld = &w->loads;
    }
    /* ---- momenta and composite loads, inward ---- */
    msd_quat_to_matrix_homogeneous(s->q_base, &att.Rh, &att.inv);
    msd_stage_momenta(m, w);
    msd_stage_loads(m, ld, s->theta, w);
    msd_form_loads(m, s, ld, &att, w, d);
    /* ---- derivatives ---- */
    msd_stage_derivatives(m, s, ld, w, d);
    msd_form_derivatives(m, s, &att, w, d);
    return derivative_finite(m, d) ? MSD_OK : MSD_ERR_NONFINITE;
}

msd_status msd_factor_mass_matrix(const msd_model *m, const double *theta, msd_work *w)
{
    msd_stage_rotations(m, theta, w);
    msd_stage_composites(m, w);
    msd_stage_mass_matrix(m, w);
    return msd_stage_cholesky(w);
}

msd_status msd_derivatives(const msd_model *model, const msd_state *state,
                           const msd_loads *loads, msd_work *work, msd_state *deriv)
{
    msd_status st = msd_check_model(model);
    if (st != MSD_OK) {
        return st;
    }
    if (work == NULL || deriv == NULL || state == NULL) {
        return MSD_ERR_NULL;
    }
    if (msd_overlaps_work(work, model, sizeof(*model)) ||
        msd_overlaps_work(work, state, sizeof(*state)) ||
        msd_overlaps_work(work, loads, sizeof(*loads)) ||
        msd_overlaps_work(work, deriv, sizeof(*deriv))) {
        return MSD_ERR_ALIAS;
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

/* The first part of msd_eval's list: form momenta, position, rates (the body velocities only
 * where the articulated path yields them anyway). */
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
    msd_attitude att;
    double p[MSD_MAX_DOF];
    msd_form_momenta(model, state, &att, p);
    msd_stage_rotations(model, state->theta, w);
    if (model->rates_method == MSD_RATES_ARTICULATED) {
        st = msd_stage_articulated(model, w);
        if (st == MSD_OK) {
            st = msd_stage_rates_articulated(model, p, w);
        }
    } else {
        msd_stage_composites(model, w);
        msd_stage_mass_matrix(model, w);
        st = msd_stage_cholesky(w);
        if (st == MSD_OK) {
            msd_stage_rates(model, p, w);
        }
    }
    if (st != MSD_OK) {
        return st;
    }
    msd_stage_wheel_rates(model, state->hw, w);
    msd_form_rates(model, state, &att, w);
    if (!msd_rates_finite(model, &w->rates)) {
        return MSD_ERR_NONFINITE;
    }
    *rates = w->rates;
    return MSD_OK;
}
