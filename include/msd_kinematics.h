/*
 * msd_robotics.h - kinematics, Jacobians, generalised Jacobian, inverse dynamics and the
 * Coriolis matrix of the msd system (optional; include after or instead of msd.h).
 *
 * This header is the manual of the robotics part. Conventions are those of msd.h: SI units;
 * body 0 is the base, links 1..n; V = [v_0; w_0; thetadot] with v_0, w_0 in base-frame
 * components; M = M(theta) from msd_mass_matrix, rows/columns in the order of V; joint k is
 * at array index k-1. A "point of body k" is given from O_k in body-k frame components
 * (NULL means O_k itself). Results marked "inertial" are in inertial components.
 *
 * SPATIAL VELOCITY of a point p of body k (inertial components):
 *     [v_p; w_k] = J_b [v_0; w_0] + J thetadot                                   (1)
 *     J_b = [ R_0   -(r_p - r_0)^ R_0 ]     J(:, j) = [ a_j x (r_p - r_j) ]  j <= k,
 *           [ 0      R_0              ]                [ a_j             ]  0 for j > k,
 * with R_0 inertial <- base, r_j the inertial position of O_j, a_j joint j's axis (inertial).
 *
 * FREE FLOATING (no external loads): the first six rows of p = M V give
 *     [v_0; w_0] = M_b^{-1} (p_b - M_bm thetadot),  p_b = [P_0; H_0 - h_w] (base frame)  (2)
 * and with (1)   [v_p; w_k] = J_g thetadot + drift,
 *     J_g = J - J_b M_b^{-1} M_bm  (generalised Jacobian, Umetani-Yoshida),
 *     drift = J_b M_b^{-1} p_b.
 * The singular values of J_g (6 x n) reveal dynamic singularities (a small one: the point
 * cannot be moved in some direction by the joints alone).
 *
 * EQUATIONS OF MOTION in msd's coordinates (Boltzmann-Hamel form: the base velocities are
 * quasi-velocities in the moving base frame):
 *     M Vdot + C(theta, V) V + [0; sum_i dh_i/dt a_i; 0] = Q_motor + Q_ext + Q_spring   (3)
 * where Vdot = [dv_0/dt; dw_0/dt; thetaddot] are time derivatives of the components,
 * Q_motor = [F_0; G_0; u] is a force on the base at O_0 and a moment about O_0 (base frame;
 * exactly msd_loads.force[0], .moment[0]) and the joint motor torques (msd_loads.u), Q_ext the
 * generalised forces of other external loads and Q_spring the joint springs and dampers; the
 * wheel term (dh_i/dt = u_wheel_i - friction_i Omega_i) is zero without wheels.
 * C is built as (docs in src/robotics.c)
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
 * msd_robotics.h Eq. (2) subtracts them (it is exact at the instant whatever the wheels do;
 * using it to predict the motion over time assumes free wheels, whose h_i stay constant); H_0
 * in S includes them, so C V holds their gyroscopic term w_0 x h_w; the rate of their momenta
 * is the extra term of msd_robotics.h Eq. (3), which the inverse dynamics includes. States of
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

/* Jacobians of msd_robotics.h Eq. (1): Jb (6 x 6, w.r.t. [v_0; w_0] in base components) and
 * J (6 x n, w.r.t. thetadot; columns n.. are set to zero). Rows: [v_p; w_k], inertial. Either
 * output may be NULL. */
msd_status msd_point_jacobian(const msd_model *model, const msd_state *state, int body,
                              const double point[3], double Jb[6][6], double J[6][MSD_MAX_LINKS]);

/* The free-floating map of msd_robotics.h Eq. (2) for a point of body k. */
typedef struct msd_free_floating {
    int n;                                   /* number of links (columns used) */
    double Jg[6][MSD_MAX_LINKS];             /* generalised Jacobian, rows [v_p; w_k] inertial */
    double drift[6];                         /* J_b M_b^{-1} p_b (msd_robotics.h Eq. 2):
                                                [v_p; w_k] at thetadot = 0 */
    double base_map[6][MSD_MAX_LINKS];       /* -M_b^{-1} M_bm: [v_0; w_0] per unit thetadot */
    double base_drift[6];                    /* M_b^{-1} p_b (msd_robotics.h Eq. 2): [v_0; w_0]
                                                at thetadot = 0 */
} msd_free_floating;

/* Generalised Jacobian, drift and momentum-conserving base motion at the state. */
msd_status msd_generalized_jacobian(const msd_model *model, const msd_state *state, int body,
                                    const double point[3], msd_free_floating *ff);

/* Singular values of a rows x cols matrix A (row-major, row stride ld >= cols; rows and cols
 * 1..MSD_MAX_DOF), descending, into sigma (min(rows, cols) entries). One-sided Jacobi
 * (Hestenes), at most 60 sweeps; accurate to round-off relative to the largest. For J_g:
 * msd_singular_values(&ff.Jg[0][0], 6, n, MSD_MAX_LINKS, sigma). sigma may overlap A. */
msd_status msd_singular_values(const double *A, int rows, int cols, int ld, double *sigma);

/* Free-flying inverse dynamics (Newton-Euler, exact to round-off): the generalised force
 * q = [F_0 (3, base frame, at O_0); G_0 (3, about O_0, base frame); u (n)] that, added to
 * the loads ext (may be NULL; its callback, if any, is evaluated at the state) and the joint
 * springs/dampers, gives the acceleration accel = [dv_0/dt; dw_0/dt; thetaddot] (msd_rates
 * layout: v_base, w_base, thetadot). q has 6 + n entries. Apply it as loads.force[0] = F_0,
 * loads.moment[0] = G_0, loads.u = u. An end-effector wrench goes into ext
 * (msd_loads_add_force on body n). */
msd_status msd_inverse_dynamics(const msd_model *model, const msd_state *state,
                                const msd_rates *accel, const msd_loads *ext, double *q);

/* Free-floating inverse dynamics: zero base wrench (beyond ext), joint accelerations
 * thetaddot (n entries): the base acceleration base_accel = [dv_0/dt; dw_0/dt] (base frame)
 * and the joint motor torques u (n entries; u may be thetaddot, in place). */
msd_status msd_inverse_dynamics_free_floating(const msd_model *model, const msd_state *state,
                                              const double *thetaddot, const msd_loads *ext,
                                              double base_accel[6], double *u);

/* dM/dtheta_k (k = 1..n), analytic (spatial-vector recursion), row-major dof x dof. */
msd_status msd_mass_matrix_derivative(const msd_model *model, const msd_state *state, int k,
                                      double *dM);

/* Coriolis matrix C of msd_robotics.h Eq. (3) and (optional, may be NULL)
 * Mdot = sum_k dM/dtheta_k thetadot_k at the state, row-major dof x dof (dof = 6 + n). */
msd_status msd_coriolis_matrix(const msd_model *model, const msd_state *state, double *C,
                               double *Mdot);

/* ---- linearisation ---- */

/* Sizes of the linearised system: the state x = [P0 (3); H0 (3); Ha (n); r_inertial (3);
 * q_base (4); theta (n); hw (wheels)] (the integrated fields of msd_state, in that order) and the
 * input u = [joint torques (n); base force F_0 (3, base frame, at O_0); base moment G_0 (3,
 * about O_0, base frame); wheel torques (wheels)]. */
#define MSD_LIN_MAX_X (17 + 2 * MSD_MAX_LINKS + MSD_MAX_WHEELS)
#define MSD_LIN_MAX_U (6 + MSD_MAX_LINKS + MSD_MAX_WHEELS)
msd_status msd_linear_sizes(const msd_model *model, int *nx, int *nu);

/* A = df/dx (nx x nx) and B = df/du (nx x nu), row-major, of the state derivative f(x, u) of
 * msd_derivatives at the state and loads (loads may be NULL; its callback, e.g. a controller,
 * is part of f, so A includes its feedback), and f itself (nx; may be NULL). By fourth-order
 * (Richardson) central differences with steps 1e-4 (1 + |x_i|): truncation O(1e-16), round-off
 * about 1e-11 relative (tested to 1e-8 against independent differences). In either form. */
msd_status msd_linearize(const msd_model *model, const msd_state *state, const msd_loads *loads,
                         double *A, double *B, double *f);

/* ---- second-order linear form about a steady motion (NEWEUL Eqs. 6 and 19) ---- */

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
 * G and N skew-symmetric (gyroscopic; circulatory). u is msd_linearize's input (joint torques, base
 * force F_0, base moment G_0; not wheel torques) as a change from the loads given; h0 = M y''(0) is
 * the residual generalised force of the reference motion: zero (to round-off) when it is a
 * steady motion (a relative equilibrium), so check it. Every coordinate is an angle: M in
 * kg m^2, D and G in N m s/rad, K and N in N m/rad, h0 in N m; H is 1 for joint torques and
 * base moments and m for base forces. Wheels keep their axial momenta (a dual-spin body); a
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
    double H[MSD_SO_MAX][6 + MSD_MAX_LINKS]; /* input matrix of msd_robotics.h Eq. (4) */
    double h0[MSD_SO_MAX];                   /* residual generalised force of the reference */
} msd_second_order;

/* The second-order form (4) about the state. The joint rates of the state must be zero (a
 * steady motion has none): |thetadot_k| > 1e-9 (1 + |Omega|) gives MSD_ERR_NOT_STEADY. By
 * fourth-order central differences of the generalised accelerations with steps 1e-3 rad,
 * 3e-3 (1 + |Omega|) rad/s and 1 + |u_0| (the accelerations are affine in u unless the load
 * callback reads loads->u): M exact to round-off; D, G, K, N, H within 2e-10 of each matrix's
 * largest entry for n <= 5 and 5e-8 at n = 16 (round-off of the differences; measured against
 * an independent NEWEUL-method oracle on random chains, tested to 1e-8 and 1e-7). Cost:
 * 4 (3 f + 3) + 1 evaluations of the accelerations (each about four mass-matrix
 * factorisations), 0.2 ms at n = 4 and 2-3 ms at n = 16 (bench/RESULTS.md, msd_design); it
 * needs up to 180 KB of stack (measured). out is written only on success. */
msd_status msd_second_order_form(const msd_model *model, const msd_state *state,
                                 const msd_loads *loads, msd_second_order *out);

/* Eigenvalues of the first-order system of msd_robotics.h Eq. (4), x = [y; y'],
 * A = [0 I; -M^-1 (K + N), -M^-1 (D + G)]: 2 f values into re, im (each 2 * MSD_SO_MAX long),
 * ordered as msd_eigenvalues. A mode exp(s t) with s = sigma + i omega_d has damped frequency
 * omega_d (rad/s) and damping ratio -sigma / |s|. MSD_ERR_LINK_COUNT if f is not 1..MSD_SO_MAX,
 * MSD_ERR_SINGULAR if M is not positive definite (or holds a NaN), then as msd_eigenvalues. */
msd_status msd_second_order_eigenvalues(const msd_second_order *so, double *re, double *im);

/* Eigenvalues of a real n x n matrix A (row-major, row stride ld >= n; n 1..MSD_EIG_MAX):
 * scaling by a power of two, balancing, Hessenberg reduction and Francis double-shift QR, at
 * most 30 max(10, n) iterations per eigenvalue (LAPACK dlahqr's bound); backward stable, so
 * a well-conditioned eigenvalue is accurate to round-off relative to the norm of A (defective
 * ones, e.g. of a Jordan block, only to its root). Order: increasing modulus, then increasing
 * real part; a complex pair adjacent with the positive imaginary part first. A is not
 * modified. MSD_ERR_NULL, MSD_ERR_LINK_COUNT (n or ld out of range), MSD_ERR_NONFINITE (NaN or
 * Inf in A), MSD_ERR_CONVERGENCE (the iteration bound reached: met about once in 4 million
 * random sparse matrices, on nilpotent blocks); re and im are written only on success, and
 * either may overlap A. */
#define MSD_EIG_MAX (2 * MSD_SO_MAX)
msd_status msd_eigenvalues(const double *A, int n, int ld, double *re, double *im);

#ifdef __cplusplus
}
#endif
#endif /* MSD_KINEMATICS_H */
