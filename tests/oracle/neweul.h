/*
 * neweul.h - independent oracle for the linearised second-order equations of motion of a
 * free-flying base carrying a serial chain of revolute links about a steady motion, built
 * the way the NEWEUL note does it (Schiehlen; "Computerized generation of symbolic equations
 * of motion for spacecraft", Eqs. 1-19), not from momenta. Shares no code with src/; uses
 * the model type of oracle.h (same conventions: scalar-first quaternions, inertial <- base;
 * A_k = R(q_k) Rot(axis_k, theta_k); b_k in the parent frame).
 *
 * GENERALISED COORDINATES (f = 3 + n): y_r = [phi (3); dtheta (n)] relative to a reference
 * that turns rigidly at the constant base angular velocity Omega (base components):
 *     R_0(y, t) = R_ref(t) exp(phi^),  R_ref(t) = R_0ref exp(t Omega^),
 *     theta = theta_ref + dtheta,
 * plus y_b = the inertial position of O_0 (eliminated, Eqs. 11-13). Explicit kinematics:
 *     r_i(y, t) = y_b + R_0 c_i(theta)   (centre of mass C_i; c_i from O_0, base frame),
 *     S_i(y, t) = R_0 C_i(theta)         (inertial <- body i).
 * Jacobians J_Ti = dr_i/dy_r, J_Ri (dS_i/dy_r S_i^T = [J_Ri col]^) and the local
 * accelerations a_i, alpha_i at y_r'' = 0 (so that k-bar = [m_i a_i; I_i alpha_i +
 * w_i x I_i w_i]) are exact derivatives of r_i, S_i along (y + y' tau, t + tau), obtained by
 * forward-mode differentiation (second-order truncated Taylor arithmetic). The reduced
 * equations (15)-(18),
 *     M~ = sum m_i J_Ti^T J_Ti + J_Ri^T I_i J_Ri - (1/m) (sum m_i J_Ti)^T (sum m_i J_Ti),
 *     k~ = sum J_Ti^T m_i (a_i - a_c) + J_Ri^T (I_i alpha_i + w_i x I_i w_i),
 *     q~ = sum J_Ti^T (f_i - (m_i/m) sum f_j) + J_Ri^T l_i,
 * (a_c the mass-weighted mean of the a_i; f_i, l_i the applied force at C_i and moment about
 * C_i) are linearised about y_r = 0, y_r' = 0 by complex-step differentiation (step 1e-20:
 * no subtraction error), M~ y'' + k~ - q~ = 0  ->  M y'' + C y' + S y = h0 + H u with
 * C = d(k~ - q~)/dy', S = d(k~ - q~)/dy, H = dq~/du, h0 = (q~ - k~)(0); D, G are the
 * symmetric and skew parts of C, K, N those of S.
 *
 * INPUTS u (n + 6): joint motor torques u_k (about axis_k, on link k by link k-1), the base
 * force F_0 (base frame, at O_0), the base moment G_0 (about O_0, base frame).
 */
#ifndef ORC_NEWEUL_H
#define ORC_NEWEUL_H

#include "oracle.h"

#define NW_MAX (3 + ORC_MAX)
#define NW_MAX_U (6 + ORC_MAX)

/* The reference motion: attitude R_0ref at time t = 0 (q0, inertial <- base, scalar first;
 * normalised by the oracle), joint angles, Omega (base components, rad/s), and the time t at
 * which the equations are formed (the result does not depend on it: a check). */
typedef struct nw_reference {
    double q0[4];
    double theta[ORC_MAX];
    double omega[3];
    double t;
} nw_reference;

/* Applied loads, all functions of the perturbed motion:
 *  - body: body-fixed (follower) loads: force f[k] at rho[k] and couple tau[k], all in the
 *    frame of body k (rho from O_k), and constant joint torques u[k] (k = 1..n);
 *  - joint springs and dampers (index k = joint k): torque -k (theta - theta0) - c thetadot;
 *  - pd = 1: a joint controller u_k = -sum_j Kp[k-1][j] (theta_j - theta_d[j])
 *                                     - sum_j Kd[k-1][j] thetadot_j  (full gain matrices). */
typedef struct nw_loads {
    orc_loads body;
    double spring_k[ORC_MAX + 1];
    double spring_theta0[ORC_MAX + 1];
    double damper_c[ORC_MAX + 1];
    int pd;
    double Kp[ORC_MAX][ORC_MAX];
    double Kd[ORC_MAX][ORC_MAX];
    double theta_d[ORC_MAX];
} nw_loads;

/* M y'' + (D + G) y' + (K + N) y = h0 + H u; C = D + G and S = K + N as computed. */
typedef struct nw_second_order {
    int f;   /* 3 + n */
    int nu;  /* n + 6 */
    double M[NW_MAX][NW_MAX];
    double C[NW_MAX][NW_MAX];
    double S[NW_MAX][NW_MAX];
    double D[NW_MAX][NW_MAX];
    double G[NW_MAX][NW_MAX];
    double K[NW_MAX][NW_MAX];
    double N[NW_MAX][NW_MAX];
    double H[NW_MAX][NW_MAX_U];
    double h0[NW_MAX];
} nw_second_order;

/* Zero loads (no springs, no controller). */
void nw_loads_zero(nw_loads *loads);

/* The linearised form about the reference. loads may be NULL. Returns 0 on success. */
int nw_second_order_form(const orc_model *model, const nw_reference *ref, const nw_loads *loads,
                         nw_second_order *out);

/* The nonlinear reduced equations (15) at y_r = y, y_r' = yd (f entries each) and inputs u
 * (n + 6 entries, may be NULL for zero), at the reference's time: M~ (f x f, row-major),
 * k~ and q~ (f entries). Any output may be NULL. */
void nw_reduced_equations(const orc_model *model, const nw_reference *ref, const nw_loads *loads,
                          const double *y, const double *yd, const double *u, double *M,
                          double *k, double *q);

/* Base kinematics at (y, yd): R_0 (inertial <- base), the base angular velocity w_0 (base
 * components), and dw_0/dt = wdot_bar + Jphi phi'' (base components; wdot_bar the value at
 * y'' = 0). For mapping the oracle's coordinates to the generalised velocity of oracle.h. */
void nw_base_kinematics(const orc_model *model, const nw_reference *ref, const double *y,
                        const double *yd, double R0[3][3], double w0[3], double wdot_bar[3],
                        double Jphi[3][3]);

/* The total joint torques (springs, dampers, controller, constant u of body loads; n entries,
 * index k-1) at joint angles theta and rates thetadot. */
void nw_joint_torques(const orc_model *model, const nw_loads *loads, const double *theta,
                      const double *thetadot, double *tau);

#endif /* ORC_NEWEUL_H */
