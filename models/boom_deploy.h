/* boom_deploy.h - the boom-deployment case shared by examples/boom_deploy.c and
 * tests/system/test_boom_deploy.c: a spinning spacecraft deploys a balanced pair of booms on
 * prismatic joints (a tree: both booms are children of the base), and its spin rate falls as
 * its inertia grows, as conservation of angular momentum requires.
 *
 * THE SYSTEM. A 600 kg base spinning about its major axis z (inertia diag(350, 350, 450)
 * kg m^2 about its centre of mass, which is O_0). Boom k = 1, 2 slides along the base's +x
 * (k = 1) and -x (k = 2, its frame turned by pi about z) from a root at BD_R0 = 0.9 m from the
 * spin axis: O_k = (+-(R0 + theta_k), 0, 0), theta_k the deployed length (m). Each boom is one
 * rigid body in its link frame: a 2 m rod of 8 kg (centre at x = 1 m) and a 12 kg tip mass
 * (a sphere of radius 0.1 m at x = 2 m): m_b = 20 kg, centre of mass at x_c = 1.6 m, inertia
 * about it (transverse, y and z) I_t = 8 (2^2/12 + 0.6^2) + 12 (0.4^2 + 0.4 0.1^2) = 7.5147
 * kg m^2, axial 12 0.4 0.1^2 = 0.048 kg m^2.
 *
 * THE CLOSED FORM. Every body moves in the plane z = 0 (the system is symmetric under z -> -z
 * and the spin is along z), so the base turns about z only, and a boom's velocity relative to
 * the spin is radial: it adds nothing to the angular momentum about the centre of mass. With
 * d_k = R0 + theta_k + x_c the distance of boom k's centre of mass from the spin axis and
 * x_cm = m_b (d_1 - d_2) / M the system centre of mass (M = 640 kg; zero when the booms are
 * deployed alike),
 *     I(theta) = I_0z + sum_k (I_t + m_b d_k^2) - M x_cm^2                              (1)
 *     H = I(theta) w = I(theta(0)) w_0,    w(t) = H / I(theta(t))                       (2)
 * w falls from 1 rad/s to I(0) / I(3 m) = 715.03 / 1675.03 = 0.426876 rad/s at 3 m. The
 * kinetic energy is T = I w^2 / 2 + m_b (thetadot_1^2 + thetadot_2^2) / 2, so booms released
 * free (no deployer force) from rest at theta = 0 fly out with
 *     thetadot(theta) = sqrt(H^2 / (2 m_b) (1 / I(0) - 1 / I(theta)))   (both alike)    (3)
 * (2) holds at every state msd integrates (H is a momentum state, constant to the bit in the
 * ORBIT form without external loads); (3) holds to the integrator's energy error.
 *
 * THE DEPLOYER. msd_control on both prismatic joints (a force, N, scaled by the joint's
 * effective mass, the boom's 20 kg): a trapezoidal move from 0 to BD_DEPLOY at 5 cm/s,
 * 1 cm/s^2, starting at t = 5 s; wn = 2 rad/s, zeta = 1. The law has no centrifugal term
 * (msd_control.h, "LIMITS OF THE LAW"), and the centrifugal pull m_b w^2 d_k (50 N at the
 * start) is far beyond what its rate clip leaves it (m_b K_w rate_max = 4 N): alone, it lets
 * the booms run out. A chained callback (bd_centrifugal) adds the deployer's feed-forward
 * -m_b w^2 d_k from the measured spin rate, and the law handles the rest. */
#ifndef MSD_BOOM_DEPLOY_H
#define MSD_BOOM_DEPLOY_H

#include "msd_control.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define BD_R0 0.9          /* boom root from the spin axis, m */
#define BD_MB 20.0         /* boom mass, kg */
#define BD_XC 1.6          /* boom centre of mass from its root O_k, m */
/* boom transverse inertia about its centre of mass (rod and tip), kg m^2 */
#define BD_IT (8.0 * (4.0 / 12.0 + 0.36) + 12.0 * (0.16 + 0.004))
#define BD_IA 0.048        /* boom axial inertia, kg m^2 */
#define BD_M0 600.0        /* base mass, kg */
#define BD_I0Z 450.0       /* base spin inertia, kg m^2 */
#define BD_W0 1.0          /* initial spin rate, rad/s */
#define BD_DEPLOY 3.0      /* deployed length, m */
#define BD_T_START 5.0     /* deployment starts, s */

typedef struct bd_options {
    msd_form form;         /* MSD_FORM_ORBIT or MSD_FORM_PAPER */
    msd_rates_method rates; /* Cholesky or articulated */
    int deployer;          /* 1: msd_control deploys the booms; 0: released free at t = 0 */
    double dt;             /* RK4 step, s */
    double t_end;          /* s */
    int sample_every;      /* CSV row and checks every this many steps */
} bd_options;

typedef struct bd_result {
    double I_start, I_end;   /* closed-form spin inertia (1) at t = 0 and t_end, kg m^2 */
    double w_end;            /* spin rate at t_end, rad/s */
    double theta_end;        /* boom 1 length at t_end, m */
    double spin_err;         /* max |w - H / I(theta)| / w_0 over the samples (2) */
    double rate_err;         /* free booms: max |thetadot - (3)| / max thetadot (3) */
    double transverse;       /* max |w_x|, |w_y| of the base, rad/s */
    double lag_max;          /* deployer: max |theta_1 - reference|, m */
    double u_max;            /* deployer: max |force| on boom 1, N */
} bd_result;

/* Spin inertia (1) of the system about its centre of mass at boom lengths theta1, theta2. */
static inline double bd_spin_inertia(double theta1, double theta2)
{
    const double d1 = BD_R0 + theta1 + BD_XC, d2 = BD_R0 + theta2 + BD_XC;
    const double M = BD_M0 + 2.0 * BD_MB, x_cm = BD_MB * (d1 - d2) / M;
    return BD_I0Z + 2.0 * BD_IT + BD_MB * (d1 * d1 + d2 * d2) - M * x_cm * x_cm;
}

/* The spinner and its two booms (a tree: parents 0, 0). */
static inline msd_status bd_build(msd_model *m, const bd_options *o)
{
    msd_body base;
    memset(&base, 0, sizeof(base));
    base.mass = BD_M0;
    base.inertia[0][0] = base.inertia[1][1] = 350.0;
    base.inertia[2][2] = BD_I0Z;
    msd_link links[2];
    memset(links, 0, sizeof(links));
    for (int k = 0; k < 2; ++k) {
        msd_link *l = &links[k];
        l->type = MSD_JOINT_PRISMATIC;
        l->body.mass = BD_MB;
        l->body.com[0] = BD_XC;
        l->body.inertia[0][0] = BD_IA;
        l->body.inertia[1][1] = l->body.inertia[2][2] = BD_IT;
        l->axis[0] = 1.0;
        l->b[0] = k == 0 ? BD_R0 : -BD_R0;
        l->q[0] = k == 0 ? 1.0 : 0.0; /* boom 2: turned by pi about z */
        l->q[3] = k == 0 ? 0.0 : 1.0;
    }
    const int parent[2] = {0, 0};
    msd_status st = msd_model_build_tree(m, &base, links, parent, 2);
    if (st == MSD_OK) {
        st = msd_model_set_form(m, o->form);
    }
    if (st == MSD_OK) {
        st = msd_model_set_rates_method(m, o->rates);
    }
    return st;
}

/* The deployer's feed-forward: hold each boom against its centrifugal pull m_b w^2 d_k
 * (chained after msd_control; w the spin rate of the evaluation). */
static inline int bd_centrifugal(const msd_model *m, const msd_state *s, const msd_rates *r,
                                 const double *Ja, msd_loads *ld, void *user)
{
    (void)m;
    (void)Ja;
    (void)user;
    const double w2 = r->w_base[0] * r->w_base[0] + r->w_base[1] * r->w_base[1] +
                      r->w_base[2] * r->w_base[2];
    for (int k = 0; k < 2; ++k) {
        ld->u[k] -= BD_MB * w2 * (BD_R0 + s->theta[k] + BD_XC);
    }
    return 0;
}

/* One run; a CSV row every o->sample_every steps to csv (may be NULL). Returns the first
 * failing status. Columns: t, theta_1, theta_2 (m), thetadot_1 (m/s), reference (m), spin
 * rate w (rad/s), closed form H / I(theta) (rad/s), |w - H/I| / w_0, spin (rpm), force u_1 (N). */
static inline msd_status bd_run(const bd_options *o, FILE *csv, bd_result *res)
{
    static msd_model m;
    static msd_state s;
    static msd_work w;
    static msd_control ctrl;
    memset(res, 0, sizeof(*res));
    msd_status st = bd_build(&m, o);
    if (st != MSD_OK) {
        return st;
    }
    const double r0[3] = {0, 0, 0}, q0[4] = {1, 0, 0, 0}, theta0[2] = {0, 0};
    msd_rates v;
    memset(&v, 0, sizeof(v));
    v.w_base[2] = BD_W0;
    if ((st = msd_state_set(&m, r0, q0, theta0, &v, 0.0, &s)) != MSD_OK) {
        return st;
    }
    msd_loads loads;
    msd_loads_zero(&loads);
    if (o->deployer) {
        const double out[2] = {BD_DEPLOY, BD_DEPLOY};
        if ((st = msd_control_init(&ctrl, &m, &s)) != MSD_OK ||
            (st = msd_control_set_natural(&ctrl, MSD_CONTROL_ALL, 2.0, 1.0)) != MSD_OK ||
            (st = msd_control_set_limits(&ctrl, MSD_CONTROL_ALL, 200.0, 0.05, 0.01)) != MSD_OK ||
            (st = msd_control_set_points(&ctrl, out, BD_T_START, MSD_CONTROL_MOVE)) != MSD_OK ||
            (st = msd_control_set_chain(&ctrl, bd_centrifugal, NULL)) != MSD_OK) {
            return st;
        }
        loads.callback = msd_control_load_callback;
        loads.user = &ctrl;
    }
    const double H = bd_spin_inertia(0.0, 0.0) * BD_W0;
    /* the free booms' largest rate (3), at the end of the run's reach: the scale of rate_err */
    const double rate_scale = sqrt(H * H / (2.0 * BD_MB) * (1.0 / bd_spin_inertia(0, 0) -
                                                    1.0 / bd_spin_inertia(10.0, 10.0)));
    res->I_start = bd_spin_inertia(0.0, 0.0);
    if (csv != NULL) {
        fprintf(csv, "t,theta_1,theta_2,thetadot_1,reference,w,w_closed_form,spin_err,rpm,u_1\n");
    }
    const long steps = (long)(o->t_end / o->dt + 0.5);
    for (long i = 0; i <= steps; ++i) {
        if (i % o->sample_every == 0 || i == steps) {
            msd_rates r;
            if ((st = msd_rates_get(&m, &s, &w, &r)) != MSD_OK) {
                return st;
            }
            const double I = bd_spin_inertia(s.theta[0], s.theta[1]), wc = H / I;
            const double err = fabs(r.w_base[2] - wc) / BD_W0;
            res->spin_err = fmax(res->spin_err, err);
            res->transverse = fmax(res->transverse, fmax(fabs(r.w_base[0]), fabs(r.w_base[1])));
            double ref = 0.0, u = 0.0;
            if (o->deployer) {
                double ref2[2];
                if ((st = msd_control_reference(&ctrl, s.t, ref2, NULL, NULL)) != MSD_OK) {
                    return st;
                }
                ref = ref2[0];
                u = ctrl.has_last ? ctrl.u_last[0] : 0.0;
                u -= BD_MB * r.w_base[2] * r.w_base[2] * (BD_R0 + s.theta[0] + BD_XC);
                res->lag_max = fmax(res->lag_max, fabs(s.theta[0] - ref));
                res->u_max = fmax(res->u_max, fabs(u));
            } else {
                for (int k = 0; k < 2; ++k) {
                    const double th = s.theta[k];
                    const double rate = sqrt(H * H / (2.0 * BD_MB) *
                                             (1.0 / res->I_start - 1.0 / bd_spin_inertia(th, th)));
                    res->rate_err = fmax(res->rate_err, fabs(r.thetadot[k] - rate) / rate_scale);
                }
            }
            if (csv != NULL) {
                fprintf(csv, "%.2f,%.9f,%.9f,%.9f,%.9f,%.12f,%.12f,%.3e,%.6f,%.6f\n", s.t,
                        s.theta[0], s.theta[1], r.thetadot[0], ref, r.w_base[2], wc, err,
                        r.w_base[2] * 9.549296585513721, u);
            }
            if (i == steps) {
                res->I_end = I;
                res->w_end = r.w_base[2];
                res->theta_end = s.theta[0];
            }
        }
        if (i < steps && (st = msd_step(&m, &s, &loads, o->dt, NULL, &w, NULL)) != MSD_OK) {
            return st;
        }
    }
    return MSD_OK;
}

#endif /* MSD_BOOM_DEPLOY_H */
