/* work_access.c - what a workspace holds of its last derivative evaluation, returned in the
 * user's frames (msd.h, "the last evaluation"): rates, composite axial inertias, body
 * velocities, the loads applied. The workspace's vectors are in the internal joint frames
 * (msd_storage.h); x_link = U_k x_internal. */
#include "msd_internal.h"

#include <string.h>

/* The argument checks every accessor makes, in msd.h's order: model, NULL, alias, evaluation.
 * out may be NULL (checked by the caller when required); out2 is a second output (or NULL). */
static msd_status check_access(const msd_model *m, const msd_work *w, const void *out,
                               size_t out_size, const void *out2, size_t out2_size)
{
    msd_status st = msd_check_model(m);
    if (st != MSD_OK) {
        return st;
    }
    if (w == NULL) {
        return MSD_ERR_NULL;
    }
    if (msd_overlaps_work(w, m, sizeof(*m)) || msd_overlaps_work(w, out, out_size) ||
        msd_overlaps_work(w, out2, out2_size)) {
        return MSD_ERR_ALIAS;
    }
    return MSD_OK;
}

/* The workspace holds a complete evaluation of this model (tag first: a garbage workspace's
 * eval_model is never compared with anything but the model's address), and the model has the
 * bodies and wheels it had then (a rebuild with more links or an added wheel would make the
 * accessors read entries the evaluation never wrote). */
static msd_status check_evaluation(const msd_model *m, const msd_work *w)
{
    if (w->eval_magic != MSD_WORK_EVAL_MAGIC || w->eval_model != m || w->eval_n != m->n ||
        w->eval_n_wheels != m->n_wheels) {
        return MSD_ERR_NO_EVALUATION;
    }
    return MSD_OK;
}

/* x_link = U_k x_internal */
static void to_link(const msd_model *m, int k, const double x[3], double out[3])
{
    if (m->U_identity[k]) {
        v3_copy(out, x);
    } else {
        m3_mul_v(out, &m->U[k], x);
    }
}

msd_status msd_work_rates(const msd_model *model, const msd_work *work, msd_rates *rates)
{
    msd_status st = check_access(model, work, rates, sizeof(*rates), NULL, 0);
    if (st == MSD_OK && rates == NULL) {
        st = MSD_ERR_NULL;
    }
    if (st == MSD_OK) {
        st = check_evaluation(model, work);
    }
    if (st != MSD_OK) {
        return st;
    }
    msd_rates r;
    memset(&r, 0, sizeof(r));
    v3_copy(r.v_base, work->rates.v_base);
    v3_copy(r.w_base, work->rates.w_base);
    memcpy(r.thetadot, work->rates.thetadot, (size_t)model->n * sizeof(double));
    memcpy(r.wheel_rate, work->rates.wheel_rate, (size_t)model->n_wheels * sizeof(double));
    if (!msd_rates_finite(model, &r)) {
        return MSD_ERR_NONFINITE; /* as msd_rates_get: e.g. ORBIT v_0 = v' + v_cm overflowed */
    }
    *rates = r;
    return MSD_OK;
}

/* J^a_k = (J_k)_zz in the internal frames, from the composites at the evaluation's angles
 * (the rotation stage's cosines and sines, copied into a local workspace): the same
 * arithmetic as msd_axial_inertias and the mass matrix's diagonal. */
msd_status msd_work_axial_inertias(const msd_model *model, const msd_work *work, double *Ja)
{
    msd_status st = check_access(model, work, NULL, 0, NULL, 0);
    if (st == MSD_OK && Ja == NULL) {
        st = MSD_ERR_NULL;
    }
    if (st == MSD_OK && msd_overlaps_work(work, Ja, (size_t)model->n * sizeof(double))) {
        st = MSD_ERR_ALIAS;
    }
    if (st == MSD_OK) {
        st = check_evaluation(model, work);
    }
    if (st != MSD_OK) {
        return st;
    }
    msd_work local;
    const size_t angles = ((size_t)model->n + 1u) * sizeof(double);
    memcpy(local.cos_theta, work->cos_theta, angles);
    memcpy(local.sin_theta, work->sin_theta, angles);
    memcpy(local.cos_2theta, work->cos_2theta, angles);
    memcpy(local.sin_2theta, work->sin_2theta, angles);
    if (model->n_prismatic > 0) { /* the joint offsets at the displacements */
        memcpy(local.b, work->b, (size_t)(model->n + 1) * sizeof(work->b[0]));
    }
    msd_stage_composites(model, &local);
    double out[MSD_MAX_LINKS];
    for (int k = 1; k <= model->n && k <= MSD_MAX_LINKS; ++k) {
        out[k - 1] = model->type[k] == MSD_JOINT_PRISMATIC ? model->mass_composite[k]
                                                            : local.J[k].m[2][2];
    }
    if (!msd_all_finite(out, model->n)) {
        return MSD_ERR_NONFINITE;
    }
    memcpy(Ja, out, (size_t)model->n * sizeof(double));
    return MSD_OK;
}

/* w_k and v_k of the outward pass, internal frame k' (v_k of the evaluation's form:
 * msd_form_body_velocity). */
msd_status msd_work_body_velocity(const msd_model *model, const msd_work *work, int body,
                                  double w_link[3], double v_link[3])
{
    msd_status st = check_access(model, work, w_link, 3 * sizeof(double), v_link,
                                 3 * sizeof(double));
    if (st == MSD_OK && w_link == NULL && v_link == NULL) {
        st = MSD_ERR_NULL;
    }
    if (st == MSD_OK && (body < 0 || body > model->n)) {
        st = MSD_ERR_LINK_COUNT;
    }
    if (st == MSD_OK) {
        st = check_evaluation(model, work);
    }
    if (st != MSD_OK) {
        return st;
    }
    double v[3];
    msd_form_body_velocity(model, work, body, v);
    double wl[3], vl[3];
    to_link(model, body, work->w[body], wl);
    to_link(model, body, v, vl);
    if (!v3_finite(wl) || !v3_finite(vl)) {
        return MSD_ERR_NONFINITE;
    }
    if (w_link != NULL) {
        v3_copy(w_link, wl);
    }
    if (v_link != NULL) {
        v3_copy(v_link, vl);
    }
    return MSD_OK;
}

msd_status msd_work_loads(const msd_model *model, const msd_work *work, msd_loads *loads)
{
    msd_status st = check_access(model, work, loads, sizeof(*loads), NULL, 0);
    if (st == MSD_OK && loads == NULL) {
        st = MSD_ERR_NULL;
    }
    if (st == MSD_OK) {
        st = check_evaluation(model, work);
    }
    if (st != MSD_OK) {
        return st;
    }
    msd_loads l;
    memset(&l, 0, sizeof(l));
    l.callback = NULL;
    l.user = NULL;
    l.tangent = NULL;
    if (work->eval_loads) {
        const msd_loads *k = &work->loads;
        const size_t bodies = (size_t)model->n + 1u;
        memcpy(l.force, k->force, bodies * sizeof(k->force[0]));
        memcpy(l.moment, k->moment, bodies * sizeof(k->moment[0]));
        memcpy(l.u, k->u, (size_t)model->n * sizeof(k->u[0]));
        memcpy(l.u_wheel, k->u_wheel, (size_t)model->n_wheels * sizeof(k->u_wheel[0]));
        v3_copy(l.accel_inertial, k->accel_inertial);
    }
    *loads = l;
    return MSD_OK;
}
