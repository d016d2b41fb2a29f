/* form.c - the form of the state (msd.h, msd_form): every difference between MSD_FORM_PAPER
 * and MSD_FORM_ORBIT. The stages of an evaluation compute the paper's quantities; in the ORBIT
 * form those of the motion relative to the centre of mass, whose momenta this room converts
 * from the inertial states before the stages (msd_form_momenta), and whose results it converts
 * back after them (msd_form_rates, msd_form_loads, msd_form_derivatives); and what differs
 * by form in setting and converting states and in the diagnostics (docs/orbit_form.md). */
#include "msd_internal.h"

/* ---- one evaluation ---- */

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

void msd_form_momenta(const msd_model *m, const msd_state *s, msd_attitude *a, double *p)
{
    /* ORBIT form: the attitude matrix, once, for p' and for v_cm (msd_form_rates) */
    if (s->form == MSD_FORM_ORBIT) {
        msd_quat_to_matrix_any(s->q_base, &a->R);
    } else {
        const msd_mat3 zero = {{{0.0}}};
        a->R = zero;
    }
    momentum_vector(m, s, &a->R, p);
}

void msd_form_rates(const msd_model *m, const msd_state *s, const msd_attitude *a, msd_work *w)
{
    if (s->form == MSD_FORM_ORBIT) {
        /* v_0 = v_0' + v_cm, v_cm = R^T P_I / M (the velocities w->v stay relative) */
        m3t_mul_v(w->v_cm, &a->R, s->P0);
        const double inv_mass = 1.0 / m->mass_composite[0];
        for (int i = 0; i < 3; ++i) {
            w->v_cm[i] *= inv_mass;
            w->rates.v_base[i] += w->v_cm[i];
        }
    }
}

/* PAPER form: a uniform acceleration a (inertial) on every body at its centre of mass adds, in
 * composite form, F_k += M_k a and G_k += C_k x a (a carried into frame k): exact, with no sum
 * over bodies of large forces whose moments cancel. (ORBIT form: it only accelerates the centre
 * of mass, dP_I/dt += M a; the internal motion does not see it.) */
static void uniform_field_loads(const msd_model *m, const double a_base[3], msd_work *w)
{
    if (m->rates_method == MSD_RATES_ARTICULATED) {
        msd_stage_first_moments(m, w); /* the articulated path did not form C_k */
    }
    double a[MSD_MAX_LINKS + 1][3]; /* a in the frame of each body, outward */
    v3_copy(a[0], a_base);
    for (int k = 0; k <= m->n; ++k) {
        if (k > 0) {
            joint_apply_t(m, w, k, a[m->parent[k]], a[k]);
        }
        v3_add_cross(w->G[k], w->C[k], a[k]);
        v3_add_scaled(w->F[k], m->mass_composite[k], a[k]);
    }
}

/* ORBIT form: the frame that translates with the centre of mass accelerates at
 * a_cm = F_0 / M_0, so every body also carries the fictitious force -m_k a_cm at its own centre
 * of mass: F'_k = F_k - M_k a_cm, G'_k = G_k - C_k x a_cm (a_cm carried into frame k). Then
 * G'_0 = G_0 - r_cm x F_0 is the moment about the centre of mass and F'_0 = 0. */
static void centre_of_mass_frame_loads(const msd_model *m, msd_work *w)
{
    const double *F0 = w->F[0];
    if (F0[0] == 0.0 && F0[1] == 0.0 && F0[2] == 0.0) {
        return; /* no external force: the frame is inertial */
    }
    if (m->rates_method == MSD_RATES_ARTICULATED) {
        msd_stage_first_moments(m, w); /* the articulated path did not form C_k */
    }
    const double inv_mass = 1.0 / m->mass_composite[0];
    double a[MSD_MAX_LINKS + 1][3]; /* a_cm in the frame of each body, outward */
    for (int i = 0; i < 3; ++i) {
        a[0][i] = F0[i] * inv_mass;
    }
    for (int k = 0; k <= m->n; ++k) {
        if (k > 0) {
            joint_apply_t(m, w, k, a[m->parent[k]], a[k]);
        }
        const double Mk = m->mass_composite[k];
        v3_sub_cross(w->G[k], w->C[k], a[k]);
        for (int i = 0; i < 3; ++i) {
            w->F[k][i] -= Mk * a[k][i];
        }
    }
}

void msd_form_loads(const msd_model *m, const msd_state *s, const msd_loads *ld,
                    const msd_attitude *a, msd_work *w, msd_state *d)
{
    const double *au = ld != NULL ? ld->accel_inertial : NULL;
    const int uniform = au != NULL && (au[0] != 0.0 || au[1] != 0.0 || au[2] != 0.0);
    if (uniform && s->form == MSD_FORM_PAPER) {
        double ab[3];
        m3t_mul_v(ab, &a->Rh, au);
        for (int i = 0; i < 3; ++i) {
            ab[i] *= a->inv;
        }
        uniform_field_loads(m, ab, w);
    }
    if (s->form == MSD_FORM_ORBIT) {
        double H0[3];
        m3t_mul_v(H0, &a->Rh, s->H0);
        for (int i = 0; i < 3; ++i) {
            w->H[0][i] = H0[i] * a->inv; /* R^T L_I: relative motion about O_0 */
        }
        m3_mul_v_scaled(d->P0, &a->Rh, a->inv, w->F[0]); /* dP_I/dt = R F_0 (+ M a_uniform) */
        if (uniform) {
            v3_add_scaled(d->P0, m->mass_composite[0], au);
        }
        centre_of_mass_frame_loads(m, w);
        m3_mul_v_scaled(d->H0, &a->Rh, a->inv, w->G[0]); /* dL_I/dt = R G'_0 */
    } else {
        v3_copy(w->H[0], s->H0);
    }
}

/* PAPER form, the base: dP_0/dt = F_0 - w_0 x P_0, dH_0/dt = G_0 - w_0 x H_0 - v_0 x Q_0, and
 * the position dR_0/dt = R(q_0) v_0. ORBIT form: dR_cm/dt = P_I / M (dP_I/dt and dL_I/dt are
 * set by msd_form_loads). */
void msd_form_derivatives(const msd_model *m, const msd_state *s, const msd_attitude *a,
                          const msd_work *w, msd_state *d)
{
    if (s->form == MSD_FORM_PAPER) {
        v3_copy(d->P0, w->F[0]);
        v3_sub_cross(d->P0, w->w[0], s->P0);
        v3_copy(d->H0, w->G[0]);
        v3_sub_cross(d->H0, w->w[0], s->H0);
        v3_sub_cross(d->H0, w->v[0], w->Q[0]);
    }
    if (s->form == MSD_FORM_ORBIT) {
        const double inv_mass = 1.0 / m->mass_composite[0];
        for (int i = 0; i < 3; ++i) {
            d->r_inertial[i] = s->P0[i] * inv_mass;
        }
    } else {
        m3_mul_v_scaled(d->r_inertial, &a->Rh, a->inv, w->rates.v_base);
    }
}

/* ---- states (msd_state_set, msd_base_position, msd_state_convert) ---- */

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

void msd_form_state_momenta(const msd_model *m, const msd_work *w, const double *V,
                            const double hsum[3], msd_state *s)
{
    if (s->form == MSD_FORM_PAPER) {
        double p[MSD_MAX_DOF];
        mass_matrix_times(w, V, p);
        v3_copy(s->P0, &p[0]);
        for (int i = 0; i < 3; ++i) {
            s->H0[i] = p[3 + i] + hsum[i];
        }
        for (int k = 0; k < m->n; ++k) {
            s->Ha[k] = p[6 + k];
        }
    } else {
        orbit_momenta(m, w, V, hsum, s);
    }
}

void msd_form_base_position(const msd_model *m, const msd_state *s, msd_work *w, double r0[3])
{
    if (s->form == MSD_FORM_PAPER) {
        v3_copy(r0, s->r_inertial);
        return;
    }
    /* R_0 = R_cm - R C_0 / M_0 */
    msd_stage_rotations(m, s->theta, w);
    msd_stage_first_moments(m, w);
    msd_mat3 R;
    msd_quat_to_matrix_any(s->q_base, &R);
    double rc[3], Rrc[3];
    for (int i = 0; i < 3; ++i) {
        rc[i] = w->C[0][i] / m->mass_composite[0];
    }
    m3_mul_v(Rrc, &R, rc);
    for (int i = 0; i < 3; ++i) {
        r0[i] = s->r_inertial[i] - Rrc[i];
    }
}

/* ---- what the public functions read of a state or an evaluation ---- */

void msd_form_centre_of_mass(const msd_state *s, const msd_mat3 *R, const double r_cm[3],
                             double R_base[3], double R_inertial[3])
{
    double rb[3];
    m3t_mul_v(rb, R, s->r_inertial);
    if (s->form == MSD_FORM_ORBIT) { /* r_inertial is the centre of mass itself */
        v3_copy(R_base, rb);
        v3_copy(R_inertial, s->r_inertial);
        return;
    }
    /* PAPER: r_inertial is O_0; R_I = r_inertial + R r_cm, R_base = R^T r_inertial + r_cm */
    double Rr[3];
    m3_mul_v(Rr, R, r_cm);
    for (int i = 0; i < 3; ++i) {
        R_base[i] = rb[i] + r_cm[i];
        R_inertial[i] = s->r_inertial[i] + Rr[i];
    }
}

void msd_form_body_velocity(const msd_model *m, const msd_work *w, int body, double v[3])
{
    v3_copy(v, w->v[body]);
    if (w->eval_form != MSD_FORM_ORBIT) {
        return;
    }
    /* ORBIT: the outward pass ran on the velocities relative to the centre of mass,
     * v_k = v'_k + A_{0k}^T v_cm (a translation adds the same velocity to every point) */
    int path[MSD_MAX_LINKS + 1], depth = 0; /* the bodies from body back to the base */
    for (int k = body; k >= 1; k = m->parent[k]) {
        path[depth++] = k;
    }
    double c[3], t[3];
    v3_copy(c, w->v_cm); /* base frame = internal frame 0' */
    while (depth > 0) {
        joint_apply_t(m, w, path[--depth], c, t);
        v3_copy(c, t);
    }
    for (int i = 0; i < 3; ++i) {
        v[i] += c[i];
    }
}

/* ---- diagnostics ---- */

double msd_form_base_energy(const msd_model *m, const msd_state *s, const msd_rates *r)
{
    if (s->form == MSD_FORM_ORBIT) { /* w_0 . R^T L_I + |P_I|^2 / M */
        msd_mat3 R;
        msd_quat_to_matrix_any(s->q_base, &R);
        double Lb[3];
        m3t_mul_v(Lb, &R, s->H0);
        return v3_dot(r->w_base, Lb) + v3_dot(s->P0, s->P0) / m->mass_composite[0];
    }
    return v3_dot(r->v_base, s->P0) + v3_dot(r->w_base, s->H0);
}

void msd_form_inertial_momenta(const msd_state *s, double p[3], double h[3])
{
    if (s->form == MSD_FORM_ORBIT) { /* P_I and L_I are the states */
        v3_copy(p, s->P0);
        v3_copy(h, s->H0);
        return;
    }
    msd_mat3 R;
    msd_quat_to_matrix_normalised(s->q_base, &R);
    m3_mul_v(p, &R, s->P0);
    m3_mul_v(h, &R, s->H0);
}

void msd_form_base_P(const msd_state *s, double Pb[3])
{
    if (s->form == MSD_FORM_ORBIT) { /* P_I is inertial */
        msd_mat3 R;
        msd_quat_to_matrix_any(s->q_base, &R);
        m3t_mul_v(Pb, &R, s->P0);
    } else {
        v3_copy(Pb, s->P0);
    }
}

void msd_form_h0_components(msd_form form, const double q[4], double dh[3])
{
    if (form == MSD_FORM_ORBIT) {
        msd_mat3 R;
        double d[3];
        msd_quat_to_matrix_any(q, &R);
        m3_mul_v(d, &R, dh);
        v3_copy(dh, d);
    }
}
