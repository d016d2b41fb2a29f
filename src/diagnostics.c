/* diagnostics.c - kinetic energy, inertial momenta, system centre of mass (paper Eq. 43),
 * the mass matrix itself (docs/equations.md section 10). */
#include "msd_internal.h"

/* Model and state valid and, when a workspace is given, apart from it along with the output
 * (out_size bytes at out; msd.h, ALIASING). */
static msd_status check_args(const msd_model *m, const msd_state *s, const msd_work *w,
                             const void *out, size_t out_size)
{
    msd_status st = msd_check_model(m);
    if (st != MSD_OK) {
        return st;
    }
    if (msd_overlaps_work(w, m, sizeof(*m)) || msd_overlaps_work(w, s, sizeof(*s)) ||
        msd_overlaps_work(w, out, out_size)) {
        return MSD_ERR_ALIAS;
    }
    return msd_check_state(m, s);
}

/* T = 1/2 V^T M V = 1/2 V . p: the momenta are the states, so no matrix product is needed.
 * ORBIT form: T = 1/2 V' . p' + |P_I|^2 / (2 M) with p' = [0; R^T L_I; Ha'] (the relative
 * base velocity meets a zero momentum, so it is not needed). */
msd_status msd_kinetic_energy(const msd_model *model, const msd_state *state, msd_work *work,
                              double *energy)
{
    msd_status st = check_args(model, state, work, energy, sizeof(*energy));
    if (st != MSD_OK) {
        return st;
    }
    if (energy == NULL) {
        return MSD_ERR_NULL;
    }
    msd_rates r;
    st = msd_rates_get(model, state, work, &r);
    if (st != MSD_OK) {
        return st;
    }
    double e = msd_form_base_energy(model, state, &r);
    for (int k = 0; k < model->n; ++k) {
        e += r.thetadot[k] * state->Ha[k];
    }
    /* wheels: H0 holds their h_i a_i, whose w_0 part is not in M V; their own energy is
     * h_i^2 / (2 J_i) */
    for (int i = 0; i < model->n_wheels; ++i) {
        e += state->hw[i] * (state->hw[i] / model->wheel_inertia[i] -
                             v3_dot(model->wheel_axis[i], r.w_base));
    }
    if (!isfinite(e)) {
        return MSD_ERR_NONFINITE;
    }
    *energy = 0.5 * e;
    return MSD_OK;
}

/* Inertial linear momentum R(q_0) P_0; angular momentum about the inertial origin
 * R(q_0) H_0 + R_0 x R(q_0) P_0. ORBIT form: P_I, and L_I + R_cm x P_I. */
msd_status msd_momentum_inertial(const msd_model *model, const msd_state *state,
                                 double p_inertial[3], double h_inertial[3])
{
    msd_status st = check_args(model, state, NULL, NULL, 0);
    if (st != MSD_OK) {
        return st;
    }
    double p[3], h[3];
    msd_form_inertial_momenta(state, p, h);
    v3_add_cross(h, state->r_inertial, p);
    if (!v3_finite(p) || !v3_finite(h)) {
        return MSD_ERR_NONFINITE;
    }
    if (p_inertial != NULL) {
        v3_copy(p_inertial, p);
    }
    if (h_inertial != NULL) {
        v3_copy(h_inertial, h);
    }
    return MSD_OK;
}

/* r_cm = C_0 / M_0 (base frame, from O_0); v_cm = P_0 / M_0 (base-frame components). */
msd_status msd_center_of_mass(const msd_model *model, const msd_state *state, msd_work *work,
                              double r_cm_base[3], double v_cm_base[3])
{
    msd_status st = check_args(model, state, work, r_cm_base, 3 * sizeof(double));
    if (st == MSD_OK && msd_overlaps_work(work, v_cm_base, 3 * sizeof(double))) {
        st = MSD_ERR_ALIAS;
    }
    if (st != MSD_OK) {
        return st;
    }
    msd_work local;
    msd_work *w = work != NULL ? work : &local;
    msd_stage_rotations(model, state->theta, w);
    msd_stage_composites(model, w);
    const double M0 = model->mass_composite[0];
    double r[3], v[3], Pb[3];
    msd_form_base_P(state, Pb);
    for (int i = 0; i < 3; ++i) {
        r[i] = w->C[0][i] / M0;
        v[i] = Pb[i] / M0;
    }
    if (!v3_finite(r) || !v3_finite(v)) {
        return MSD_ERR_NONFINITE;
    }
    if (r_cm_base != NULL) {
        v3_copy(r_cm_base, r);
    }
    if (v_cm_base != NULL) {
        v3_copy(v_cm_base, v);
    }
    return MSD_OK;
}

/* In the internal frames the joint axis is z: J^a_k = (J_k)_zz. */
msd_status msd_axial_inertias(const msd_model *model, const msd_state *state, msd_work *work,
                              double *Ja)
{
    msd_status st = msd_check_model(model);
    if (st == MSD_OK) {
        st = check_args(model, state, work, Ja, (size_t)model->n * sizeof(double));
    }
    if (st != MSD_OK) {
        return st;
    }
    if (Ja == NULL) {
        return MSD_ERR_NULL;
    }
    msd_work local;
    msd_work *w = work != NULL ? work : &local;
    msd_stage_rotations(model, state->theta, w);
    msd_stage_composites(model, w);
    double out[MSD_MAX_LINKS];
    for (int k = 1; k <= model->n; ++k) {
        out[k - 1] = model->type[k] == MSD_JOINT_PRISMATIC ? model->mass_composite[k]
                                                            : w->J[k].m[2][2];
        if (!isfinite(out[k - 1])) {
            return MSD_ERR_NONFINITE;
        }
    }
    for (int k = 0; k < model->n; ++k) {
        Ja[k] = out[k];
    }
    return MSD_OK;
}

msd_status msd_mass_matrix(const msd_model *model, const msd_state *state, msd_work *work,
                           double *m)
{
    msd_status st = msd_check_model(model);
    if (st == MSD_OK) {
        const size_t dof = (size_t)6 + (size_t)model->n;
        st = check_args(model, state, work, m, dof * dof * sizeof(double));
    }
    if (st != MSD_OK) {
        return st;
    }
    if (m == NULL) {
        return MSD_ERR_NULL;
    }
    msd_work local;
    msd_work *w = work != NULL ? work : &local;
    msd_stage_rotations(model, state->theta, w);
    msd_stage_composites(model, w);
    msd_stage_mass_matrix(model, w);
    const int dof = w->dof;
    for (int i = 0; i < dof; ++i) {
        for (int j = 0; j < dof; ++j) {
            if (!isfinite(w->M[i][j])) {
                return MSD_ERR_NONFINITE;
            }
        }
    }
    for (int i = 0; i < dof; ++i) {
        for (int j = 0; j < dof; ++j) {
            m[i * dof + j] = w->M[i][j];
        }
    }
    return MSD_OK;
}

/* ||M^{-1}||_1 and ||D^{1/2} M^{-1} D^{1/2}||_1 (D = diag M; sqrt_diag its square roots), the
 * inverses of M and of D^{-1/2} M D^{-1/2}, exactly: column j of M^{-1} solved with the
 * factor in w (dof solves of O(dof^2) each) gives column j of both. */
static void inverse_norms(const msd_model *m, const msd_work *w, const double *sqrt_diag,
                          double *norm, double *norm_scaled)
{
    const int n = w->dof;
    *norm = 0.0;
    *norm_scaled = 0.0;
    for (int j = 0; j < n; ++j) {
        double x[MSD_MAX_DOF];
        for (int i = 0; i < n; ++i) {
            x[i] = i == j ? 1.0 : 0.0;
        }
        msd_stage_solve(m, w, x, x);
        double c = 0.0, cs = 0.0;
        for (int i = 0; i < n; ++i) {
            c += fabs(x[i]);
            cs += fabs(sqrt_diag[i] * x[i]);
        }
        *norm = fmax(*norm, c);
        *norm_scaled = fmax(*norm_scaled, sqrt_diag[j] * cs);
    }
}

/* kappa_1 = ||A||_1 ||A^{-1}||_1 for A = M and for the diagonally scaled D^{-1/2} M D^{-1/2},
 * from one factorisation of M. */
msd_status msd_mass_matrix_condition(const msd_model *model, const msd_state *state,
                                     msd_work *work, double *cond_scaled, double *cond)
{
    msd_status st = check_args(model, state, work, cond_scaled, sizeof(double));
    if (st == MSD_OK && msd_overlaps_work(work, cond, sizeof(double))) {
        st = MSD_ERR_ALIAS;
    }
    if (st != MSD_OK) {
        return st;
    }
    if (cond_scaled == NULL && cond == NULL) {
        return MSD_ERR_NULL;
    }
    msd_work local;
    msd_work *w = work != NULL ? work : &local;
    st = msd_factor_mass_matrix(model, state->theta, w);
    if (st != MSD_OK) {
        return st;
    }
    const int n = w->dof;
    double sqrt_diag[MSD_MAX_DOF];
    for (int i = 0; i < n; ++i) {
        sqrt_diag[i] = sqrt(w->M[i][i]); /* M[i][i] > 0: it factored */
    }
    double norm = 0.0, norm_scaled = 0.0;
    for (int j = 0; j < n; ++j) {
        double c = 0.0, cs = 0.0;
        for (int i = 0; i < n; ++i) {
            c += fabs(w->M[i][j]);
            cs += fabs(w->M[i][j]) / sqrt_diag[i];
        }
        norm = fmax(norm, c);
        norm_scaled = fmax(norm_scaled, cs / sqrt_diag[j]);
    }
    double inv, inv_scaled;
    inverse_norms(model, w, sqrt_diag, &inv, &inv_scaled);
    const double k = norm * inv, ks = norm_scaled * inv_scaled;
    if (!isfinite(k) || !isfinite(ks)) {
        return MSD_ERR_NONFINITE;
    }
    if (cond != NULL) {
        *cond = k;
    }
    if (cond_scaled != NULL) {
        *cond_scaled = ks;
    }
    return MSD_OK;
}
