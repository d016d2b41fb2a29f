/*
 * xp_ref.h - an extended-precision reference (long double: x87 80-bit on x86-64, libm's
 * sinl/cosl/sqrtl) for the dynamics of a free-flying base carrying a tree of revolute and
 * prismatic links, written from rigid-body mechanics and the conventions of include/msd.h
 * only. It shares no code or derivation with src/ (nor with tests/oracle/, which it is checked
 * against in double): it takes the user's model AS GIVEN (the msd_body / msd_link values, or
 * the URDF numbers themselves) and never decomposes a rotation: link k maps to its parent by
 * A_k = R(q_k) Rot(axis_k, theta_k), Rot computed from half-angle sines and cosines of the
 * double theta (sinl/cosl, exact argument reduction) plus an optional long double increment
 * (angle-sum form), so a joint angle of 1e9 rad is the rotation of that double.
 *
 * Everything is formed in the base frame at the instant (an inertial frame for that instant):
 *   M     sum_k J_k^T diag(m_k 1, I_k) J_k, J_k the Jacobian of [v(c_k); w_k] with respect to
 *         V = [v_0; w_0; thetadot] (msd's order and base-frame components);
 *   p     the momenta from body velocities: P_0, H_0 about O_0, and per joint k the subtree's
 *         axis_k . H_k about O_k (revolute) or axis_k . P_k (prismatic);
 *   dp/dt from the balance laws (loads, velocities; no mass matrix): msd's moving-frame
 *         component derivatives (see xp_momentum_rate);
 *   Mdot V by fourth-order central differences along theta + s thetadot (long double, angle-
 *         sum form; used to turn dp/dt into accelerations Vdot = M^-1 (dp/dt - Mdot V)).
 * Test code (C11, libm, no heap).
 */
#ifndef XP_REF_H
#define XP_REF_H

#include "msd.h"

#define XP_MAX MSD_MAX_LINKS
#define XP_MAX_DOF (6 + XP_MAX)

typedef long double xl;

/* The model in long double. Index 0 = base; b, Rq, axis, parent, type and the joint's spring
 * and damper are used for k >= 1. Rq = R(q_k) (parent <- link k at theta 0), axis unit. */
typedef struct xp_model {
    int n;
    xl mass[XP_MAX + 1];
    xl com[XP_MAX + 1][3];
    xl inertia[XP_MAX + 1][3][3];
    xl b[XP_MAX + 1][3];
    xl Rq[XP_MAX + 1][3][3];
    xl axis[XP_MAX + 1][3];
    int parent[XP_MAX + 1];
    int type[XP_MAX + 1];
    xl spring_k[XP_MAX + 1], spring_theta0[XP_MAX + 1], damper_c[XP_MAX + 1];
} xp_model;

/* Frames of every body at one configuration, base-frame components, origin O_0. */
typedef struct xp_frames {
    xl C[XP_MAX + 1][3][3];   /* base <- body k */
    xl p[XP_MAX + 1][3];      /* O_k */
    xl cm[XP_MAX + 1][3];     /* centre of mass of body k */
    xl I[XP_MAX + 1][3][3];   /* inertia of body k about its centre of mass */
    xl ax[XP_MAX + 1][3];     /* joint k's unit axis */
} xp_frames;

/* The model of msd_model_build_tree's inputs, as given (q and axis normalised in long
 * double). parent may be NULL (a serial chain); parent[k-1] is link k's parent otherwise. */
void xp_model_from_msd(const msd_body *base, const msd_link *links, const int *parent, int n,
                       xp_model *m);

/* Rotation matrices: of a quaternion (normalised here), of fixed-axis roll, pitch, yaw
 * (URDF: Rz(yaw) Ry(pitch) Rx(roll)), of an axis (unit) and an angle theta + dtheta. */
void xp_quat_matrix(const xl q[4], xl R[3][3]);
void xp_rpy_matrix(xl roll, xl pitch, xl yaw, xl R[3][3]);
void xp_axis_angle(const xl axis[3], double theta, xl dtheta, xl R[3][3]);

/* A_k = R(q_k) Rot(axis_k, theta + dtheta) (revolute) or R(q_k) (prismatic). */
void xp_joint_rotation(const xp_model *m, int k, double theta, xl dtheta, xl A[3][3]);

/* Frames at joint coordinates theta (n doubles) + s dir (dir: n long doubles, may be NULL). */
void xp_frames_compute(const xp_model *m, const double *theta, xl s, const xl *dir,
                       xp_frames *f);

int xp_dof(const xp_model *m);
/* 1 if body k is in the subtree of body j. */
int xp_in_subtree(const xp_model *m, int j, int k);
/* Number of joints between the base and body k. */
int xp_depth(const xp_model *m, int k);

/* Mass matrix, row-major dof x dof. */
void xp_mass_matrix(const xp_model *m, const xp_frames *f, xl *M);

/* Body velocities: w[k], v(O_k) vo[k], v(c_k) vc[k], base-frame components. */
void xp_velocities(const xp_model *m, const xp_frames *f, const xl *V, xl w[][3], xl vo[][3],
                   xl vc[][3]);

/* Momenta p (dof) from the body velocities. */
void xp_momenta(const xp_model *m, const xp_frames *f, const xl *V, xl *p);

/* dp/dt (dof) from the balance laws: the loads of msd_loads (force[k] at O_k and moment[k]
 * about O_k, body-k frame; u[k-1]; accel_inertial must be zero) plus the joint springs and
 * dampers at (theta, V). loads may be NULL. */
void xp_momentum_rate(const xp_model *m, const xp_frames *f, const double *theta, const xl *V,
                      const msd_loads *loads, xl *pdot);

/* (dM/dt) V at (theta, V) by fourth-order central differences along theta + s thetadot. */
void xp_mdot_v(const xp_model *m, const double *theta, const xl *V, xl *out);

/* Cholesky in place (lower triangle, row-major n x n); 0 on success, 1 if not positive
 * definite. Solve L L^T x = b in place. */
int xp_cholesky(xl *A, int n);
void xp_chol_solve(const xl *L, int n, xl *x);

/* Condition number estimate lambda_max / lambda_min of a symmetric positive definite M
 * (power iterations on M and on M^-1); -1 if not positive definite. */
xl xp_condition(const xl *M, int n);

/* Inertial attitude R[k] (inertial <- body k) and position r[k] of O_k from the base pose
 * (r0, q0: inertial <- base, normalised here) and the frames. */
void xp_kinematics(const xp_model *m, const xp_frames *f, const double r0[3],
                   const double q0[4], xl R[][3][3], xl r[][3]);

#endif /* XP_REF_H */
