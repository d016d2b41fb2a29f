/* evaluate.c - one evaluation of the state derivative as the list of its stages (msd_eval, in
 * the order of docs/equations.md), each stage in its room (src/stages.h), and the public
 * functions that run the list or its first part: msd_derivatives, msd_rates_get. Every
 * difference between the PAPER and ORBIT forms is in the msd_form_ steps (src/form.c). */
#include "msd_internal.h"

#include <string.h>

/* Every derivative finite: one sum, no branch on the data. */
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

/* One evaluation, stage by stage (docs/equations.md sections 1-9). */
msd_status msd_eval(const msd_model *m, const msd_state *s, const msd_loads *loads, msd_work *w,
                    msd_state *d)
{
    msd_attitude att;
    double p[MSD_MAX_DOF];
    const int articulated = m->rates_method == MSD_RATES_ARTICULATED;
    msd_status st;

    /* ---- form: the momenta p of M V = p (ORBIT: of the motion relative to the centre) ---- */
    msd_form_momenta(m, s, &att, p);

    /* ---- position (sections 1-4) ---- */
    msd_stage_rotations(m, s->theta, w);       /* cos, sin of the joint angles */
    if (articulated) {
        st = msd_stage_articulated(m, p, w);   /* inward: inertias, momenta carried along */
    } else {
        msd_stage_composites(m, w);            /* C_k, J_k, inward (Eqs. 37-38) */
        msd_stage_mass_matrix(m, w);           /* M (Eqs. 39, 46-47) */
        st = msd_stage_cholesky(m, w);         /* M = L D L^T (trees: L^T D L) */
    }
    if (st != MSD_OK) {
        return st;
    }

    /* ---- rates (sections 4-5) ---- */
    if (articulated) {
        st = msd_stage_rates_articulated(m, p, w); /* V, and the body velocities on the way */
        if (st != MSD_OK) {
            return st;
        }
    } else {
        msd_stage_rates(m, p, w);                         /* V = M^-1 p */
        msd_stage_velocities_from(m, w->rates.v_base, w); /* body velocities, outward */
    }
    msd_stage_wheel_rates(m, s->hw, w);        /* Omega_i */
    msd_form_rates(m, s, &att, w);             /* ORBIT: v_0 += v_cm */

    /* ---- loads: the user's, with what the callback adds (section 7) ---- */
    const msd_loads *ld = loads;
    if (loads != NULL) {
        msd_stage_keep_loads(m, loads, w);     /* the constant loads, kept (msd_work_loads) */
    }
    if (loads != NULL && loads->callback != NULL) {
        st = msd_stage_callback(m, s, loads, w);
        if (st != MSD_OK) {
            return st;
        }
        ld = &w->loads;
    }

    /* ---- momenta and composite loads, inward (sections 6-7) ---- */
    msd_quat_to_matrix_homogeneous(s->q_base, &att.Rh, &att.inv); /* R(q_0), |q_0| near 1 */
    msd_stage_momenta(m, w);                   /* Q_k, H_k */
    msd_stage_loads(m, ld, s->theta, w);       /* F_k, G_k, joint torques */
    msd_form_loads(m, s, ld, &att, w, d);      /* H_0; uniform field or centre-of-mass frame */

    /* ---- derivatives (sections 8-9) ---- */
    msd_stage_derivatives(m, s, ld, w, d);     /* joints, wheels, attitude, joint angles */
    msd_form_derivatives(m, s, &att, w, d);    /* base momenta, position */
    if (!derivative_finite(m, d)) {
        return MSD_ERR_NONFINITE;
    }
    /* the workspace now holds this evaluation (msd_work_*) */
    w->eval_model = m;
    w->eval_form = s->form;
    w->eval_loads = loads != NULL;
    w->eval_n = m->n;
    w->eval_n_wheels = m->n_wheels;
    w->eval_magic = MSD_WORK_EVAL_MAGIC;
    return MSD_OK;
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
        st = msd_stage_articulated(model, p, w);
        if (st == MSD_OK) {
            st = msd_stage_rates_articulated(model, p, w);
        }
    } else {
        msd_stage_composites(model, w);
        msd_stage_mass_matrix(model, w);
        st = msd_stage_cholesky(model, w);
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
