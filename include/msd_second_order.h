/*
 * msd_second_order.h - the second-order linear form M y'' + (D + G) y' + (K + N) y = h about a
 * steady motion (NEWEUL Eqs. 6 and 19) and the eigenvalues of its modes (optional; part of the
 * design-time analysis, also included by msd_robotics.h). Conventions are those of msd.h; the
 * input u is that of msd_linearize.h. Re-entrant, no heap; outputs untouched on error.
 */
#ifndef MSD_SECOND_ORDER_H
#define MSD_SECOND_ORDER_H

#include "msd.h"

#ifdef __cplusplus
extern "C" {
#endif

/* COORDINATES y (f = 3 + n entries): y = [phi (3); dtheta (n)]. The reference motion is the
 * state's configuration turning rigidly at the state's base angular velocity Omega (base
 * components, constant): R_ref(t) = R_0 exp(t Omega^), theta_ref = theta_0. The perturbed
 * motion is R_0(t) = R_ref(t) exp(phi^) (phi: small rotation vector of the base from the
 * reference, base components) and theta = theta_0 + dtheta, so to first order
 *     w_0 = Omega + Omega x phi + phidot.
 * The base translation is separated as in NEWEUL Eqs. (13)-(19) (docs/equations.md section
 * 13): the total linear momentum keeps its reference value (inertial), so the centre of mass
 * moves as in the reference motion and y holds only rotation and internal motion. The
 * linearised equations (NEWEUL Eq. 19 in these coordinates)
 *     M y'' + (D + G) y' + (K + N) y = h,   h = h0 + H u                              (4)
 * hold with M (the reduced mass matrix, NEWEUL Eq. 16: the Schur complement of the
 * translational block of msd's M), D and K symmetric (damping; stiffness incl. centrifugal),
 * G and N skew-symmetric (gyroscopic; circulatory). u is msd_linearize's input (joint torques
 * or forces, base force F_0, base moment G_0; not wheel torques) as a change from the loads
 * given; h0 = M y''(0) is the residual generalised force of the reference motion: zero (to
 * round-off) when it is a steady motion (a relative equilibrium), so check it. Every coordinate
 * but a prismatic joint's displacement (m) is an angle: M in kg m^2, D and G in N m s/rad, K
 * and N in N m/rad, h0 in N m, with a slide's row and column in kg m, N s and N (M(i, i) kg,
 * D(i, i) N s/m, K(i, i) N/m, h0 N); H is 1 for joint torques or forces and base moments and m
 * for base forces. Wheels keep their axial momenta (a dual-spin body); a
 * wheel whose momentum would change (friction, motor torque) gives MSD_ERR_UNSUPPORTED. Loads,
 * springs, dampers and the load callback (which sees PAPER-form states; e.g. a controller,
 * whose gains then appear in D and K) enter at the state's time; loads that depend on attitude
 * or joint angles (gravity gradient) give their stiffness. The form is a snapshot at that time:
 * its eigenvalues describe the motion only where the linearisation does not change along the
 * reference (a steady spin; a body held in the local-vertical frame of a circular orbit). */
#define MSD_SO_MAX (3 + MSD_MAX_LINKS)
typedef struct msd_second_order {
    int f;                                   /* number of coordinates, 3 + n */
    int nu;                                  /* inputs, n + 6 (columns of H) */
    double omega[3];                         /* Omega, base frame, rad/s */
    double M[MSD_SO_MAX][MSD_SO_MAX];        /* reduced mass matrix, symmetric positive definite */
    double D[MSD_SO_MAX][MSD_SO_MAX];        /* damping, symmetric */
    double G[MSD_SO_MAX][MSD_SO_MAX];        /* gyroscopic, skew-symmetric */
    double K[MSD_SO_MAX][MSD_SO_MAX];        /* stiffness, symmetric */
    double N[MSD_SO_MAX][MSD_SO_MAX];        /* circulatory, skew-symmetric */
    double H[MSD_SO_MAX][6 + MSD_MAX_LINKS]; /* input matrix of msd_second_order.h Eq. (4) */
    double h0[MSD_SO_MAX];                   /* residual generalised force of the reference */
} msd_second_order;

/* The second-order form (4) about the state. The joint rates of the state must be zero (a
 * steady motion has none): |thetadot_k| > 1e-9 (1 + |Omega|) gives MSD_ERR_NOT_STEADY.
 * Formed in closed form (docs/equations.md section 13): the momentum rows of msd_linearize's
 * closed form in the rates' coordinates and the tangents of the reference, exact to
 * round-off: against an independent NEWEUL-method oracle on random chains within 3e-12 of
 * each matrix's largest entry for n <= 5 and 9.2e-10 at n = 16
 * (tests/system/test_second_order_oracle.c, tested to 1e-10 and 1e-8); M to 5e-15, and M,
 * D, K exactly symmetric, G, N exactly skew. A load callback is not in the closed form: the
 * form is taken at the loads it applies at the reference, and its own part is added: from its
 * tangent (loads->tangent, msd_linearize.h "A CALLBACK'S DERIVATIVES") where it gives one,
 * each column's derivative mapped once through the momentum rates and combined along the
 * tangent of the true state (docs/equations.md section 16; a callback linear in every state
 * entry: within 7.1e-13 of its part differenced, tests/unit/test_second_order.c; gravity with
 * msd_gravity_load_tangent: 14 us at n = 1, 206 us at n = 16); else differenced
 * (fourth-order differences of the callback's loads at perturbed states, applied at the
 * reference: steps 1e-3 rad, 3e-3 (1 + |Omega|) rad/s and 1 + |u_0|; the PD callback of the
 * oracle test: within 1.5e-10); the joint controller alone (msd_control_load_callback, none
 * chained) by the partials of its torque law in closed form (3.3 us at n = 1, 32 us at
 * n = 16; within 5.6e-12 of the general path, tests/unit/test_second_order.c). Cost without
 * a callback: 2.4 us at n = 1 and 19.2-19.7 us (one run of ten 20.0) at
 * n = 16 (1.2 to 2 closed-form linearisations; bench/RESULTS.md, msd_design); a differenced
 * callback adds 8 evaluations and 4 mass-matrix factorisations per coordinate, rate and input
 * (3 n + 12 in all), a callback with its tangent one evaluation per column of x and u whose
 * derivative is not zero. It needs about 170 KB of stack
 * (gcc 12 -O3 -fstack-usage, the deepest path, default capacities). out is written only on
 * success. */
msd_status msd_second_order_form(const msd_model *model, const msd_state *state,
                                 const msd_loads *loads, msd_second_order *out);

/* Eigenvalues of the first-order system of msd_second_order.h Eq. (4), x = [y; y'],
 * A = [0 I; -M^-1 (K + N), -M^-1 (D + G)]: 2 f values into re, im (each 2 * MSD_SO_MAX long),
 * ordered as msd_eigenvalues. A mode exp(s t) with s = sigma + i omega_d has damped frequency
 * omega_d (rad/s) and damping ratio -sigma / |s|. MSD_ERR_SIZE if f is not 1..MSD_SO_MAX,
 * MSD_ERR_SINGULAR if M is not positive definite (or holds a NaN), then as msd_eigenvalues. */
msd_status msd_second_order_eigenvalues(const msd_second_order *so, double *re, double *im);

#ifdef __cplusplus
}
#endif
#endif /* MSD_SECOND_ORDER_H */
