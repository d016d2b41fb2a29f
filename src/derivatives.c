/* derivatives.c - one evaluation of the state derivative (docs/equations.md sections 1-9):
 * rotations -> composites -> mass matrix -> Cholesky -> rates -> outward velocities ->
 * user loads -> inward momenta and loads -> momentum and kinematic derivatives. */
#include "msd_internal.h"

#include <string.h>

/* Every rate finite (each checked, no early exit: no branch on the data). */
static int rates_finite(const msd_model *m, const msd_rates *r)
{
    int finite = v3_finite(r->v_base) & v3_finite(r->w_base);
    for (int k = 0; k < m->n; ++k) {
        finite &= isfinite(r->thetadot[k]) != 0;
    }
    for (int i = 0; i < m->n_wheels; ++i) {
        finite &= isfinite(r->wheel_rate[i]) != 0;
    }
    return finite;
}

/* The constant loads plus what the user callback adds, in the workspace. The callback is
 * called only with finite rates (the derivative of rates that overflowed is not finite
 * anyway: MSD_ERR_NONFINITE). */
static msd_status user_loads(const msd_model *m, const msd_state *s, const msd_loads *loads,
                             msd_work *w)
{
    if (!rates_finite(m, &w->rates)) {
        return MSD_ERR_NONFINITE;
    }
    const size_t bodies = (size_t)(m->n + 1);
    memcpy(w->loads.force, loads->force, bodies * sizeof(loads->force[0]));
    memcpy(w->loads.moment, loads->moment, bodies * sizeof(loads->moment[0]));
    memcpy(w->loads.u, loads->u, (size_t)m->n * sizeof(loads->u[0]));
    memcpy(w->loads.u_wheel, loads->u_wheel, sizeof(loads->u_wheel));
    v3_copy(w->loads.accel_inertial, loads->accel_inertial);
    w->loads.callback = loads->callback;
    w->loads.user = loads->user;
    /* the Cholesky path formed M, whose joint diagonal is J^a: a controller need not redo it */
    w->loads.Ja = m->rates_method == MSD_RATES_ARTICULATED ? NULL : w->Ja;
    /* the callback sees the stage's state with its attitude quaternion normalised (the stages
     * of a step leave it slightly off unit norm, which public functions would reject) */
    msd_state sn = *s;
    double qn = 0.0;
    for (int i = 0; i < 4; ++i) {
        qn += sn.q_base[i] * sn.q_base[i];
    }
    qn = sqrt(qn);
    for (int i = 0; i < 4; ++i) {
        sn.q_base[i] /= qn;
    }
    if (loads->callback(m, &sn, &w->rates, &w->loads, loads->user) != 0) {
        return MSD_ERR_CALLBACK;
    }
    return MSD_OK;
}

/* R(q) / |q|^2 from the homogeneous form q v q*: the rotation of q / |q| times 1 / |q|^2
 * (the stages of a step leave q_0 slightly off unit norm); *inv = 1 / |q|^2. */
static void homogeneous_rotation(const double q[4], msd_mat3 *R, double *inv)
{
    const double ww = q[0] * q[0], xx = q[1] * q[1], yy = q[2] * q[2],
                 zz = q[3] * q[3];
    *inv = 1.0 / (ww + xx + (yy + zz));
    const double xy = q[1] * q[2], xz = q[1] * q[3], yz = q[2] * q[3];
    const double wx = q[0] * q[1], wy = q[0] * q[2], wz = q[0] * q[3];
    const msd_mat3 r = {{{ww + xx - (yy + zz), 2.0 * (xy - wz), 2.0 * (xz + wy)},
                         {2.0 * (xy + wz), ww + yy - (xx + zz), 2.0 * (yz - wx)},
                         {2.0 * (xz - wy), 2.0 * (yz + wx), ww + zz - (xx + yy)}}};
    *R = r;
}

/* out = R x / |q|^2 */
static void rotate_out(const msd_mat3 *R, double inv, const double x[3], double out[3])
{
    double t[3];
    m3_mul_v(t, R, x);
    for (int i = 0; i < 3; ++i) {
        out[i] = t[i] * inv;
    }
}

/* Kinematic derivatives: dq_0/dt = 1/2 q_0 (x) [0; w_0], dtheta/dt = thetadot, and the
 * position: PAPER dR_0/dt = R(q_0) v_0; ORBIT dR_cm/dt = P_I / M. */
static void kinematic_derivatives(const msd_model *m, const msd_state *s, const msd_work *w,
                                  const msd_mat3 *R, double inv, msd_state *d)
{
    const double *q = s->q_base, *wb = w->rates.w_base;
    if (s->form == MSD_FORM_ORBIT) {
        const double inv_mass = 1.0 / m->mass_composite[0];
        for (int i = 0; i < 3; ++i) {
            d->r_inertial[i] = s->P0[i] * inv_mass;
        }
    } else {
        rotate_out(R, inv, w->rates.v_base, d->r_inertial);
    }
    const double hw[3] = {0.5 * wb[0], 0.5 * wb[1], 0.5 * wb[2]};
    d->q_base[0] = -(q[1] * hw[0] + q[2] * hw[1] + q[3] * hw[2]);
    d->q_base[1] = q[0] * hw[0] + (q[2] * hw[2] - q[3] * hw[1]);
    d->q_base[2] = q[0] * hw[1] + (q[3] * hw[0] - q[1] * hw[2]);
    d->q_base[3] = q[0] * hw[2] + (q[1] * hw[1] - q[2] * hw[0]);
    for (int k = 0; k < m->n; ++k) {
        d->theta[k] = w->rates.thetadot[k];
    }
    d->t = 1.0;
    d->form = s->form;
}

/* Joint momentum derivatives (both forms; in the ORBIT form the velocities, H and the loads
 * are those of the frame that translates with the centre of mass):
 *   dHa_k/dt = a_k . (G_k - w_k x H_k - v_k x Q_k) + u_k  (the internal axis is z: only z
 *   components of the cross products are needed)
 * and the base: PAPER dP_0/dt = F_0 - w_0 x P_0, dH_0/dt = G_0 - w_0 x H_0 - v_0 x Q_0;
 * ORBIT dP_I/dt = R F_0, dL_I/dt = R (G_0 - r_cm x F_0) (set by the caller). */
static void momentum_derivatives(const msd_model *m, const msd_state *s, const msd_work *w,
                                 msd_state *d)
{
    if (s->form == MSD_FORM_PAPER) {
        v3_copy(d->P0, w->F[0]);
        v3_sub_cross(d->P0, w->w[0], s->P0);
        v3_copy(d->H0, w->G[0]);
        v3_sub_cross(d->H0, w->w[0], s->H0);
        v3_sub_cross(d->H0, w->v[0], w->Q[0]);
    }
    for (int k = 1; k <= m->n; ++k) {
        const double *wk = w->w[k], *vk = w->v[k], *H = w->H[k], *Q = w->Q[k];
        const double wxH = wk[0] * H[1] - wk[1] * H[0];
        const double vxQ = vk[0] * Q[1] - vk[1] * Q[0];
        d->Ha[k - 1] = w->G[k][2] - wxH - vxQ + w->u_joint[k - 1];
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
    double a[3];
    v3_copy(a, a_base);
    for (int k = 0; k <= m->n; ++k) {
        if (k > 0) {
            double t[3];
            joint_apply_t(m, w, k, a, t);
            v3_copy(a, t);
        }
        v3_add_cross(w->G[k], w->C[k], a);
        v3_add_scaled(w->F[k], m->mass_composite[k], a);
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
    double a[3] = {F0[0] * inv_mass, F0[1] * inv_mass, F0[2] * inv_mass};
    for (int k = 0; k <= m->n; ++k) {
        if (k > 0) {
            double t[3];
            joint_apply_t(m, w, k, a, t);
            v3_copy(a, t);
        }
        const double Mk = m->mass_composite[k];
        v3_sub_cross(w->G[k], w->C[k], a);
        for (int i = 0; i < 3; ++i) {
            w->F[k][i] -= Mk * a[i];
        }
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
    for (int i = 0; i < m->n_wheels; ++i) {
        acc += d->hw[i];
    }
    /* a sum of finite numbers can overflow to Inf only if some term is huge: still reject */
    return isfinite(acc);
}

/* The derivative without argument checks (the integrator's stages). */
msd_status msd_eval(const msd_model *m, const msd_state *s, const msd_loads *loads, msd_work *w,
                    msd_state *d)
{
    msd_status st = msd_recover_rates(m, s, w, 1);
    if (st != MSD_OK) {
        return st;
    }
    const msd_loads *ld = loads;
    if (loads != NULL && loads->callback != NULL) {
        st = user_loads(m, s, loads, w);
        if (st != MSD_OK) {
            return st;
        }
        ld = &w->loads;
    }
    msd_mat3 R;
    double inv;
    homogeneous_rotation(s->q_base, &R, &inv);
    msd_stage_momenta(m, w);
    msd_stage_loads(m, ld, s->theta, w);
    const double *au = ld != NULL ? ld->accel_inertial : NULL;
    const int uniform = au != NULL && (au[0] != 0.0 || au[1] != 0.0 || au[2] != 0.0);
    if (uniform && s->form == MSD_FORM_PAPER) {
        double ab[3];
        m3t_mul_v(ab, &R, au);
        for (int i = 0; i < 3; ++i) {
            ab[i] *= inv;
        }
        uniform_field_loads(m, ab, w);
    }
    if (s->form == MSD_FORM_ORBIT) {
        double H0[3];
        m3t_mul_v(H0, &R, s->H0);
        for (int i = 0; i < 3; ++i) {
            w->H[0][i] = H0[i] * inv; /* R^T L_I: relative motion about O_0 */
        }
        rotate_out(&R, inv, w->F[0], d->P0); /* dP_I/dt = R F_0 (+ M a_uniform) */
        if (uniform) {
            v3_add_scaled(d->P0, m->mass_composite[0], au);
        }
        centre_of_mass_frame_loads(m, w);
        rotate_out(&R, inv, w->G[0], d->H0); /* dL_I/dt = R G'_0 */
    } else {
        v3_copy(w->H[0], s->H0);
    }
    momentum_derivatives(m, s, w, d);
    /* wheels: dh_i/dt = motor torque - friction Omega_i (axisymmetric rotors on fixed axes) */
    for (int i = 0; i < m->n_wheels; ++i) {
        const double motor = ld != NULL ? ld->u_wheel[i] : 0.0;
        d->hw[i] = motor - m->wheel_friction[i] * w->rates.wheel_rate[i];
    }
    kinematic_derivatives(m, s, w, &R, inv, d);
    return derivative_finite(m, d) ? MSD_OK : MSD_ERR_NONFINITE;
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
