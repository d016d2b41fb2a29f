/*
 * msd_kinematics.h - kinematics, Jacobians, generalised Jacobian, inverse dynamics and the
 * Coriolis matrix of the msd system (optional; include after or instead of msd.h; in the
 * flight core, libmsd_core; also included by msd_robotics.h).
 *
 * This header is the manual of the robotics part. Conventions are those of msd.h: SI units;
 * body 0 is the base, links 1..n; V = [v_0; w_0; thetadot] with v_0, w_0 in base-frame
 * components; M = M(theta) from msd_mass_matrix, rows/columns in the order of V; joint k is
 * at array index k-1. A "point of body k" is given from O_k in body-k frame components
 * (NULL means O_k itself). Results marked "inertial" are in inertial components. The model
 * may be a tree (msd_model_build_tree) with revolute and prismatic joints: path(k) below is
 * body k's own joint and those of its ancestors (parent[k], parent[parent[k]], ... up to the
 * base). The rate, acceleration and generalised force of a prismatic joint are m/s, m/s^2
 * and a force (N) along its axis where a revolute joint has rad/s, rad/s^2 and N m.
 *
 * SPATIAL VELOCITY of a point p of body k (inertial components):
 *     [v_p; w_k] = J_b [v_0; w_0] + J thetadot                                   (1)
 *     J_b = [ R_0   -(r_p - r_0)^ R_0 ]     J(:, j) = [ a_j x (r_p - r_j) ]  revolute j,
 *           [ 0      R_0              ]                [ a_j             ]
 *                                            J(:, j) = [ a_j ; 0 ]           prismatic j,
 *     for j in path(k);                      J(:, j) = 0                     j not in path(k),
 * with R_0 inertial <- base, r_j the inertial position of O_j, a_j joint j's axis (inertial).
 *
 * FREE FLOATING (no external loads): the first six rows of p = M V give
 *     [v_0; w_0] = M_b^{-1} (p_b - M_bm thetadot),  p_b = [P_0; H_0 - h_w] (base frame)  (2)
 * and with (1)   [v_p; w_k] = J_g thetadot + drift,
 *     J_g = J - J_b M_b^{-1} M_bm  (generalised Jacobian, Umetani-Yoshida),
 *     drift = J_b M_b^{-1} p_b.
 * The singular values of J_g (6 x n; msd_singular_values of msd_linalg.h) reveal dynamic
 * singularities (a small one: the point cannot be moved in some direction by the joints alone).
 *
 * EQUATIONS OF MOTION in msd's coordinates (Boltzmann-Hamel form: the base velocities are
 * quasi-velocities in the moving base frame):
 *     M Vdot + C(theta, V) V + [0; sum_i dh_i/dt a_i; 0] = Q_motor + Q_ext + Q_spring   (3)
 * where Vdot = [dv_0/dt; dw_0/dt; thetaddot] are time derivatives of the components,
 * Q_motor = [F_0; G_0; u] is a force on the base at O_0 and a moment about O_0 (base frame;
 * exactly msd_loads.force[0], .moment[0]) and the joint motor torques or forces (msd_loads.u),
 * Q_ext the generalised forces of other external loads and Q_spring the joint springs and
 * dampers; the wheel term (dh_i/dt = u_wheel_i - friction_i Omega_i) is zero without wheels.
 * C is built as (docs in src/coriolis.c)
 *     C = 1/2 Mdot + 1/2 (Y - Y^T) + S(V),   Y(:, j) = dM/dtheta_j V (0 for base columns),
 *     S = [ 0     -P_0^   0 ]   (base block; P_0, H_0 the state's momenta, base frame)
 *         [ -P_0^ -H_0^   0 ]
 *         [ 0      0      0 ]
 * The Christoffel part gives Mdot V - 1/2 [V^T dM/dtheta_i V]_i; S V = [w_0 x P_0;
 * w_0 x H_0 + v_0 x P_0] are the moving-frame (Kirchhoff) terms. S is skew-symmetric, so
 *     C + C^T = Mdot, i.e. Mdot - 2 C is skew-symmetric (passivity, Ploen et al.).
 *
 * REACTION WHEELS (msd_model_add_wheel) are accepted everywhere. Their axial momenta h_i
 * (state.hw; h_w = sum h_i a_i) are part of H_0 but not of M V: the map of
 * msd_kinematics.h Eq. (2) subtracts them (it is exact at the instant whatever the wheels do;
 * using it to predict the motion over time assumes free wheels, whose h_i stay constant); H_0
 * in S includes them, so C V holds their gyroscopic term w_0 x h_w; the rate of their momenta
 * is the extra term of msd_kinematics.h Eq. (3), which the inverse dynamics includes. States of
 * either form are accepted.
 * All functions are re-entrant, use no heap and leave outputs untouched on error.
 */
#ifndef MSD_KINEMATICS_H
#define MSD_KINEMATICS_H

#include "msd.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Positions of every body at a state (inertial). */
typedef struct msd_kinematics {
    int n;                                   /* number of links */
    msd_mat3 R[MSD_MAX_LINKS + 1];           /* inertial <- body k (k = 0..n) */
    double r[MSD_MAX_LINKS + 1][3];          /* position of O_k, inertial, m */
    double axis[MSD_MAX_LINKS + 1][3];       /* unit axis of joint k, inertial (index 0 unused) */
} msd_kinematics;

/* Inertial rotation and position of every body frame at the state's positions. */
msd_status msd_kinematics_compute(const msd_model *model, const msd_state *state,
                                  msd_kinematics *kin);

/* Pose of a point of body k (0..n): inertial position (m) and R = inertial <- body k.
 * point may be NULL (O_k); either output may be NULL. r_inertial may be point (in place). */
msd_status msd_point_pose(const msd_model *model, const msd_state *state, int body,
                          const double point[3], double r_inertial[3], double R[3][3]);

/* Inertial velocity of a point of body k (m/s) and inertial angular velocity of body k
 * (rad/s), both inertial components, at the state's rates. Either output may be NULL. */
msd_status msd_point_velocity(const msd_model *model, const msd_state *state, int body,
                              const double point[3], double v_inertial[3], double w_inertial[3]);

/* Jacobians of msd_kinematics.h Eq. (1): Jb (6 x 6, w.r.t. [v_0; w_0] in base components) and
 * J (6 x n, w.r.t. thetadot; columns n.. and those of joints off path(k) are set to zero).
 * Rows: [v_p; w_k], inertial. Either output may be NULL. */
msd_status msd_point_jacobian(const msd_model *model, const msd_state *state, int body,
                              const double point[3], double Jb[6][6], double J[6][MSD_MAX_LINKS]);

/* The free-floating map of msd_kinematics.h Eq. (2) for a point of body k. */
typedef struct msd_free_floating {
    int n;                                   /* number of links (columns used) */
    double Jg[6][MSD_MAX_LINKS];             /* generalised Jacobian, rows [v_p; w_k] inertial */
    double drift[6];                         /* J_b M_b^{-1} p_b (msd_kinematics.h Eq. 2):
                                                [v_p; w_k] at thetadot = 0 */
    double base_map[6][MSD_MAX_LINKS];       /* -M_b^{-1} M_bm: [v_0; w_0] per unit thetadot */
    double base_drift[6];                    /* M_b^{-1} p_b (msd_kinematics.h Eq. 2): [v_0; w_0]
                                                at thetadot = 0 */
} msd_free_floating;

/* Generalised Jacobian, drift and momentum-conserving base motion at the state. */
msd_status msd_generalized_jacobian(const msd_model *model, const msd_state *state, int body,
                                    const double point[3], msd_free_floating *ff);

/* Free-flying inverse dynamics (Newton-Euler, exact to round-off): the generalised force
 * q = [F_0 (3, base frame, at O_0); G_0 (3, about O_0, base frame); u (n)] that, added to
 * the loads ext (may be NULL; its callback, if any, is evaluated at the state) and the joint
 * springs/dampers, gives the acceleration accel = [dv_0/dt; dw_0/dt; thetaddot] (msd_rates
 * layout: v_base, w_base, thetadot). q has 6 + n entries (u_k: N m about a revolute axis, N
 * along a prismatic one). Apply it as loads.force[0] = F_0, loads.moment[0] = G_0,
 * loads.u = u. An end-effector wrench goes into ext (msd_loads_add_force on its body). */
msd_status msd_inverse_dynamics(const msd_model *model, const msd_state *state,
                                const msd_rates *accel, const msd_loads *ext, double *q);

/* Free-floating inverse dynamics: zero base wrench (beyond ext), joint accelerations
 * thetaddot (n entries): the base acceleration base_accel = [dv_0/dt; dw_0/dt] (base frame)
 * and the joint motor torques (forces on prismatic joints) u (n entries; u may be thetaddot,
 * in place). */
msd_status msd_inverse_dynamics_free_floating(const msd_model *model, const msd_state *state,
                                              const double *thetaddot, const msd_loads *ext,
                                              double base_accel[6], double *u);

/* dM/dtheta_k (k = 1..n), analytic (spatial-vector recursion), row-major dof x dof. */
msd_status msd_mass_matrix_derivative(const msd_model *model, const msd_state *state, int k,
                                      double *dM);

/* Coriolis matrix C of msd_kinematics.h Eq. (3) and (optional, may be NULL)
 * Mdot = sum_k dM/dtheta_k thetadot_k at the state, row-major dof x dof (dof = 6 + n). */
msd_status msd_coriolis_matrix(const msd_model *model, const msd_state *state, double *C,
                               double *Mdot);

#ifdef __cplusplus
}
#endif
#endif /* MSD_KINEMATICS_H */
