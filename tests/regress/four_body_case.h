/*
 * four_body_case.h - the four-body regression case: a 500 kg base carrying three revolute
 * links (20, 15, 10 kg, about 2 m long), in the spirit of the Queen/London/Gonzalez
 * validation against DADS. Joint 1 sits at a corner of the base, joints 2 and 3 at the link
 * ends; axes: joint 1 z, joint 2 y, joint 3 a general unit axis. Each joint is driven by a
 * smooth, well-damped servo tracking a slow sinusoid, so the motion is forced, smooth and not
 * chaotic. No gravity.
 *
 * Conventions (SI): per-link arrays hold link k at index k-1. com and inertia are in the
 * body's own frame (inertia about the centre of mass); b is O_k from O_{k-1} in frame k-1;
 * q (w, x, y, z) maps link-k components to parent components at theta = 0; the joint
 * rotation is A_k = R(q_k) Rot(axis_k, theta_k). All quaternions and axes below are exactly
 * unit in decimal. v0 is the inertial velocity of O_0 and w0 the inertial angular velocity
 * of the base, both in base components.
 *
 * Reference: four_body_ref.csv, written by gen_four_body.c with the test oracle.
 */
#ifndef FOUR_BODY_CASE_H
#define FOUR_BODY_CASE_H

#include <math.h>

#define FOUR_BODY_LINKS 3
#define FOUR_BODY_T_END 1000.0
#define FOUR_BODY_T_SAMPLE 10.0

/* Base: box-like body, 2.0 x 1.6 x 1.2 m about O_0, centre of mass slightly off O_0. */
static const double four_body_base_mass = 500.0;
static const double four_body_base_com[3] = {0.05, -0.03, 0.02};
static const double four_body_base_inertia[3][3] = {
    {400.0, -12.0, 8.0},
    {-12.0, 350.0, -5.0},
    {8.0, -5.0, 300.0},
};

/* Links: slender bodies along their own x axis. */
static const double four_body_link_mass[3] = {20.0, 15.0, 10.0};
static const double four_body_link_com[3][3] = {
    {1.0, 0.02, -0.01},
    {1.0, -0.015, 0.02},
    {0.9, 0.01, 0.01},
};
static const double four_body_link_inertia[3][3][3] = {
    {{0.25, 0.03, -0.02}, {0.03, 6.8, 0.04}, {-0.02, 0.04, 6.75}},
    {{0.2, -0.02, 0.01}, {-0.02, 5.1, 0.03}, {0.01, 0.03, 5.05}},
    {{0.12, 0.01, 0.0}, {0.01, 2.8, -0.02}, {0.0, -0.02, 2.75}},
};
/* Joint 1 at the base corner (1.0, 0.8, 0.6); joints 2 and 3 at the far ends of links 1, 2. */
static const double four_body_link_b[3][3] = {
    {1.0, 0.8, 0.6},
    {2.0, 0.0, 0.0},
    {2.0, 0.0, 0.0},
};
static const double four_body_link_q[3][4] = {
    {0.8, 0.0, 0.6, 0.0},   /* 73.74 deg about y */
    {0.96, 0.28, 0.0, 0.0}, /* 32.52 deg about x */
    {0.5, 0.5, 0.5, 0.5},   /* 120 deg about (1,1,1) */
};
static const double four_body_link_axis[3][3] = {
    {0.0, 0.0, 1.0},
    {0.0, 1.0, 0.0},
    {0.48, -0.6, 0.64},
};

/* Initial state at t = 0. */
static const double four_body_R0[3] = {0.0, 0.0, 0.0};
static const double four_body_q0[4] = {0.9, 0.3, -0.3, 0.1};
static const double four_body_theta0[3] = {0.3, -0.5, 0.8};
static const double four_body_v0[3] = {0.01, -0.005, 0.008};
static const double four_body_w0[3] = {0.01, -0.008, 0.012};
static const double four_body_thetadot0[3] = {0.02, -0.015, 0.018};

/* Servo law u_k = -Kp_k (theta_k - A_k sin(omega_k t)) - Kd_k thetadot_k, N m. */
static const double four_body_kp[3] = {10.0, 8.0, 5.0};        /* N m/rad */
static const double four_body_kd[3] = {60.0, 35.0, 10.0};      /* N m s/rad */
static const double four_body_amp[3] = {0.4, -0.3, 0.5};       /* rad */
static const double four_body_omega[3] = {0.05, 0.1, 0.2};     /* rad/s */

/* Joint torques of the servo at time t (sets u, 3 entries). */
static inline void four_body_servo(double t, const double theta[3], const double thetadot[3],
                                   double u[3])
{
    for (int k = 0; k < FOUR_BODY_LINKS; k++)
        u[k] = -four_body_kp[k] * (theta[k] - four_body_amp[k] * sin(four_body_omega[k] * t)) -
               four_body_kd[k] * thetadot[k];
}

#endif /* FOUR_BODY_CASE_H */
