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

/* All data in one constant, so that every user references it (through four_body_servo) and
 * no compiler flags an unused part. */
struct four_body_data {
    double base_mass;              /* kg */
    double base_com[3];            /* m, base frame, from O_0 */
    double base_inertia[3][3];     /* kg m^2, about the centre of mass, base frame */
    double link_mass[3];           /* kg */
    double link_com[3][3];         /* m, link frame, from O_k */
    double link_inertia[3][3][3];  /* kg m^2, about the centre of mass, link frame */
    double link_b[3][3];           /* O_k from O_{k-1}, frame k-1, m */
    double link_q[3][4];           /* parent <- link at theta 0, (w, x, y, z) */
    double link_axis[3][3];        /* joint axis, link frame, unit */
    double R0[3];                  /* initial inertial position of O_0, m */
    double q0[4];                  /* initial attitude, inertial <- base */
    double theta0[3];              /* initial joint angles, rad */
    double v0[3];                  /* initial velocity of O_0, base frame, m/s */
    double w0[3];                  /* initial base angular velocity, base frame, rad/s */
    double thetadot0[3];           /* initial joint rates, rad/s */
    double kp[3];                  /* servo stiffness, N m/rad */
    double kd[3];                  /* servo damping, N m s/rad */
    double amp[3];                 /* servo target amplitude, rad */
    double omega[3];               /* servo target frequency, rad/s */
};

static const struct four_body_data four_body = {
    /* Base: box-like body, 2.0 x 1.6 x 1.2 m about O_0, centre of mass slightly off O_0. */
    .base_mass = 500.0,
    .base_com = {0.05, -0.03, 0.02},
    .base_inertia = {{400.0, -12.0, 8.0}, {-12.0, 350.0, -5.0}, {8.0, -5.0, 300.0}},
    /* Links: slender bodies along their own x axis. */
    .link_mass = {20.0, 15.0, 10.0},
    .link_com = {{1.0, 0.02, -0.01}, {1.0, -0.015, 0.02}, {0.9, 0.01, 0.01}},
    .link_inertia = {{{0.25, 0.03, -0.02}, {0.03, 6.8, 0.04}, {-0.02, 0.04, 6.75}},
                     {{0.2, -0.02, 0.01}, {-0.02, 5.1, 0.03}, {0.01, 0.03, 5.05}},
                     {{0.12, 0.01, 0.0}, {0.01, 2.8, -0.02}, {0.0, -0.02, 2.75}}},
    /* Joint 1 at the base corner (1.0, 0.8, 0.6); joints 2 and 3 at the far ends of links 1, 2. */
    .link_b = {{1.0, 0.8, 0.6}, {2.0, 0.0, 0.0}, {2.0, 0.0, 0.0}},
    /* 73.74 deg about y; 32.52 deg about x; 120 deg about (1,1,1). */
    .link_q = {{0.8, 0.0, 0.6, 0.0}, {0.96, 0.28, 0.0, 0.0}, {0.5, 0.5, 0.5, 0.5}},
    .link_axis = {{0.0, 0.0, 1.0}, {0.0, 1.0, 0.0}, {0.48, -0.6, 0.64}},
    /* Initial state at t = 0. */
    .R0 = {0.0, 0.0, 0.0},
    .q0 = {0.9, 0.3, -0.3, 0.1},
    .theta0 = {0.3, -0.5, 0.8},
    .v0 = {0.01, -0.005, 0.008},
    .w0 = {0.01, -0.008, 0.012},
    .thetadot0 = {0.02, -0.015, 0.018},
    /* Servo law u_k = -Kp_k (theta_k - A_k sin(omega_k t)) - Kd_k thetadot_k: damping ratios
     * about 0.9..1.0 on the effective joint inertias at t = 0; torques stay below 5 N m. */
    .kp = {10.0, 8.0, 5.0},
    .kd = {60.0, 35.0, 10.0},
    .amp = {0.4, -0.3, 0.5},
    .omega = {0.05, 0.1, 0.2},
};

/* Joint torques of the servo at time t (sets u, 3 entries). */
static inline void four_body_servo(double t, const double theta[3], const double thetadot[3],
                                   double u[3])
{
    for (int k = 0; k < FOUR_BODY_LINKS; k++)
        u[k] = -four_body.kp[k] * (theta[k] - four_body.amp[k] * sin(four_body.omega[k] * t)) -
               four_body.kd[k] * thetadot[k];
}

#endif /* FOUR_BODY_CASE_H */
