/* derivatives.c - the derivatives stage: the momentum derivatives of the joints and wheels and
 * the kinematic derivatives of the attitude and joint angles (docs/equations.md sections 8-9;
 * the base momenta and position, which differ by form, are in form.c). */
#include "msd_internal.h"

/* Joint momentum derivatives (both forms; in the ORBIT form the velocities, H and the loads
 * are those of the frame that translates with the centre of mass):
 *   revolute   dHa_k/dt = a_k . (G_k - w_k x H_k - v_k x Q_k) + u_k
 *   prismatic  dPa_k/dt = a_k . (F_k - w_k x P_k) + u_k   (a_k turns with body k at w_k)
 * (the internal axis is z: only z components of the cross products are needed)
 * wheels: dh_i/dt = motor torque - friction Omega_i (axisymmetric rotors on fixed axes);
 * kinematics: dq_0/dt = 1/2 q_0 (x) [0; w_0], dtheta/dt = thetadot. */
MSD_KERNEL void derivatives(const msd_model *m, const msd_state *s, const msd_loads *ld,
                            const msd_work *w, msd_state *d, const int plain)
{
    for (int k = 1; k <= m->n; ++k) {
        const double *wk = w->w[k], *vk = w->v[k], *H = w->H[k], *Q = w->Q[k];
        if (joint_slides(m, plain, k)) {
            /* dPa_k/dt = a_k . (F_k - w_k x P_k) + u_k, P_k = Q_k + M_k v_k */
            const double Mk = m->mass_composite[k];
            const double Px = Q[0] + Mk * vk[0], Py = Q[1] + Mk * vk[1];
            const double wxP = wk[0] * Py - wk[1] * Px;
            d->Ha[k - 1] = w->F[k][2] - wxP + w->u_joint[k - 1];
            continue;
        }
        const double wxH = wk[0] * H[1] - wk[1] * H[0];
        const double vxQ = vk[0] * Q[1] - vk[1] * Q[0];
        d->Ha[k - 1] = w->G[k][2] - wxH - vxQ + w->u_joint[k - 1];
    }
    for (int i = 0; i < m->n_wheels; ++i) {
        const double motor = ld != NULL ? ld->u_wheel[i] : 0.0;
        d->hw[i] = motor - m->wheel_friction[i] * w->rates.wheel_rate[i];
    }
    const double *wb = w->rates.w_base;
    const double hw[3] = {0.5 * wb[0], 0.5 * wb[1], 0.5 * wb[2]};
    q4_mul_pure(d->q_base, s->q_base, hw);
    for (int k = 0; k < m->n; ++k) {
        d->theta[k] = w->rates.thetadot[k];
    }
    d->t = 1.0;
    d->t_lo = 0.0;
    d->form = s->form;
}

void msd_stage_derivatives(const msd_model *m, const msd_state *s, const msd_loads *ld,
                           const msd_work *w, msd_state *d)
{
    if (model_plain(m)) {
        derivatives(m, s, ld, w, d, 1);
    } else {
        derivatives(m, s, ld, w, d, 0);
    }
}
