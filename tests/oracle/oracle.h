/*
 * oracle.h - independent test oracle for a free-flying base carrying a tree of links on
 * revolute and prismatic joints (a serial chain of revolute links is the special case).
 * Written from rigid-body mechanics only (Newton-Euler, Kane's equations); it shares no code
 * or derivation with the library under test.
 *
 * Conventions (SI units):
 *  - Bodies: 0 = base, k = 1..n = link k. The parent p(k) of link k is k-1 when tree == 0
 *    (serial chain; parent[] ignored), parent[k] (0 = base .. k-1) when tree != 0. Per-body
 *    arrays use index k. "The subtree of k" is body k and all its descendants.
 *  - Link k: b[k] = joint location from O_p in frame p; q[k] = fixed unit quaternion
 *    (w,x,y,z, Hamilton) parent <- link at theta 0; axis[k] = joint axis in frame k;
 *    type[k] = ORC_REVOLUTE (0, the default of a zeroed model) or ORC_PRISMATIC.
 *    Revolute: frame k -> frame p is A_k = R(q[k]) Rot(axis[k], theta_k), O_k = O_p + b_k.
 *    Prismatic: A_k = R(q[k]), O_k = O_p + b_k + R(q[k]) axis[k] theta_k (frame p).
 *    The oracle normalises q[k] and axis[k] itself.
 *  - Joint coordinates theta[k-1] = joint k (arrays of n entries): angle (rad) or
 *    displacement (m).
 *  - Generalised velocity V (dof = 6 + n): V[0..2] = inertial velocity of O_0 and V[3..5] =
 *    inertial angular velocity of the base, both in base components; V[5+k] = thetadot_k.
 *  - Vdot = time derivatives of the components of V.
 *  - Momentum vector p = [P_0; H_0; Ha_1..n]: total linear momentum (base components),
 *    total angular momentum about O_0 (base components), and Ha_k = axis_k . H_k (revolute;
 *    H_k the angular momentum of the subtree of k about O_k, frame k) or Ha_k = axis_k . P_k
 *    (prismatic; P_k the linear momentum of the subtree of k). p = M(theta) V.
 *  - Matrices are row-major arrays of dof*dof doubles.
 */
#ifndef ORC_ORACLE_H
#define ORC_ORACLE_H

#define ORC_MAX 16
#define ORC_MAX_DOF (6 + ORC_MAX)

#define ORC_REVOLUTE 0
#define ORC_PRISMATIC 1

/* Mass properties, joints and topology. Index 0 = base; b, q, axis, type, parent are used
 * for k >= 1. A zeroed model with n, masses, ... filled in is a serial chain of revolute
 * joints (tree = 0, type[] = 0). Bodies may have zero mass and zero inertia (gimbal frames)
 * as long as M stays positive definite. */
typedef struct orc_model {
    int n;                                /* number of links, 0..ORC_MAX */
    double mass[ORC_MAX + 1];             /* kg */
    double com[ORC_MAX + 1][3];           /* centre of mass from O_k, frame k, m */
    double inertia[ORC_MAX + 1][3][3];    /* about the centre of mass, frame k, kg m^2 */
    double b[ORC_MAX + 1][3];             /* O_k from O_{k-1}, frame k-1, m */
    double q[ORC_MAX + 1][4];             /* parent <- link k at theta 0, scalar first */
    double axis[ORC_MAX + 1][3];          /* joint axis, frame k */
    int tree;                             /* 0: serial chain (parent k-1); else parent[] */
    int parent[ORC_MAX + 1];              /* parent body of link k, 0..k-1 (tree != 0) */
    int type[ORC_MAX + 1];                /* ORC_REVOLUTE or ORC_PRISMATIC, joint k */
} orc_model;

/* Loads. Per body k: force f[k] at point rho[k] (both frame k, rho from O_k) and couple
 * tau[k] (frame k). u[k] = torque (revolute) or force (prismatic) of joint k along axis_k on
 * body k by its parent (u[0] unused; the parent feels the reaction). */
typedef struct orc_loads {
    double f[ORC_MAX + 1][3];
    double rho[ORC_MAX + 1][3];
    double tau[ORC_MAX + 1][3];
    double u[ORC_MAX + 1];
} orc_loads;

/* Integration state in natural coordinates, plus the work done by all loads. */
typedef struct orc_state {
    double t;                 /* s */
    double R0[3];             /* inertial position of O_0, m */
    double q0[4];             /* inertial <- base, scalar first */
    double theta[ORC_MAX];    /* joint angles, theta[k-1] = joint k */
    double V[ORC_MAX_DOF];    /* generalised velocity */
    double work;              /* integral of the power of all loads since the start, J */
} orc_state;

/* Joint-torque callback: u[k-1] is ADDED to the torque of joint k (n entries, zeroed by the
 * caller before the call). theta and thetadot hold n entries. */
typedef void (*orc_torque_fn)(double t, const double *theta, const double *thetadot,
                              double *u, void *user);

/* Number of degrees of freedom, 6 + n. */
int orc_dof(const orc_model *model);

/* Parent body of link k (k = 1..n): k - 1 for a chain, parent[k] for a tree. */
int orc_parent(const orc_model *model, int k);

/* 1 if body k is in the subtree of body j (k == j or a descendant; every body is in the
 * subtree of the base), else 0. */
int orc_in_subtree(const orc_model *model, int j, int k);

/* 1 if n is in 0..ORC_MAX, every parent is in 0..k-1 and every type is revolute or
 * prismatic; else 0. The functions below assume a valid model (orc_integrate checks). */
int orc_model_valid(const orc_model *model);

/* Rotation matrix of a quaternion (normalised first): x_parent = R x_child. */
void orc_quat_to_matrix(const double q[4], double R[3][3]);

/* Inertial position pos[k] of O_k and rotation rot[k] (inertial <- frame k), k = 0..n. */
void orc_forward_kinematics(const orc_model *model, const double R0[3], const double q0[4],
                            const double *theta, double pos[][3], double rot[][3][3]);

/* Inertial angular velocity w[k] and centre-of-mass velocity vcm[k] of every body, in
 * base-frame components, by outward velocity propagation (parent to child). */
void orc_body_velocities(const orc_model *model, const double *theta, const double *V,
                         double w[][3], double vcm[][3]);

/* Mass matrix sum_k J_k^T diag(m_k 1, I_k) J_k with the joint columns of the body Jacobians
 * from 4th-order central differences of forward kinematics (step 1e-3 rad or m); base columns
 * exact. Measured accuracy: see README.md (about 1e-12 relative to max |M|). */
void orc_mass_matrix_fd(const orc_model *model, const double *theta, double *M);

/* The same sum with analytic Jacobians: exact to round-off. */
void orc_mass_matrix(const orc_model *model, const double *theta, double *M);

/* dM/dt = sum_k dM/dtheta_k thetadot_k by complex-step differentiation (exact to
 * round-off). thetadot holds n entries. */
void orc_mass_matrix_rate(const orc_model *model, const double *theta, const double *thetadot,
                          double *Mdot);

/* Momentum vector p from the body velocities directly (not as M V). */
void orc_momentum(const orc_model *model, const double *theta, const double *V, double *p);

/* Generalised applied force Q (dof entries) of the loads; loads may be NULL (Q = 0). */
void orc_generalized_force(const orc_model *model, const double *theta, const orc_loads *loads,
                           double *Q);

/* Forward dynamics by Kane's equations: M Vdot = Q - b(theta, V), b from Newton-Euler
 * accelerations at Vdot = 0, solved by Cholesky. loads may be NULL. Returns 0 on success,
 * 1 if M is not numerically positive definite or a result is not finite. */
int orc_forward_dynamics(const orc_model *model, const double *theta, const double *V,
                         const orc_loads *loads, double *Vdot);

/* dp/dt = M Vdot + (dM/dt) V (component derivatives in the moving frames). */
void orc_momentum_rate(const orc_model *model, const double *theta, const double *V,
                       const double *Vdot, double *pdot);

/* Kinetic energy summed over bodies, J. */
double orc_kinetic_energy(const orc_model *model, const double *theta, const double *V);

/* Total linear momentum and angular momentum about the inertial origin, inertial components,
 * summed over bodies. */
void orc_inertial_momentum(const orc_model *model, const double R0[3], const double q0[4],
                           const double *theta, const double *V, double P_inertial[3],
                           double H_inertial[3]);

/* Integrate the state from state->t to t_end with classical RK4 in equal steps no longer
 * than h, renormalising q0 after every step. loads (may be NULL) are held constant in the
 * body frames; torque (may be NULL) adds joint torques at every stage. Returns 0 on success,
 * nonzero on a forward-dynamics failure or bad arguments (state then holds the last good
 * step). */
int orc_integrate(const orc_model *model, orc_state *state, const orc_loads *loads,
                  orc_torque_fn torque, void *user, double t_end, double h);

#endif /* ORC_ORACLE_H */
