/* analysis.h - what the rooms of the design-time analysis share (kinematics.c,
 * inverse_dynamics.c, coriolis.c, linalg.c, difference.c, linearize.c, linearize_exact.c,
 * second_order.c): their public headers, and the internal routines one room offers the
 * others. Not installed. */
#ifndef MSD_ANALYSIS_H
#define MSD_ANALYSIS_H

#include "msd_internal.h"
#include "msd_kinematics.h"
#include "msd_linalg.h"
#include "msd_linearize.h"
#include "msd_second_order.h"

/* a 6 x 6 matrix (spatial operators, the base block of M) */
typedef struct msd_mat6 {
    double m[6][6];
} msd_mat6;

/* ---- kinematics.c ---- */

/* Model and state valid (msd_base_position checks both), r0 = inertial position of O_0. */
msd_status msd_analysis_check_state(const msd_model *model, const msd_state *state,
                                    double r0[3]);
/* K: the poses of every body (msd_chain_pose from the root pose) and the joint axes in the
 * root's frame; MSD_ERR_NONFINITE when finite offsets sum to a non-finite position. */
msd_status msd_chain_kinematics(const msd_model *model, const double *theta,
                                const msd_mat3 *R_root, const double r_root[3],
                                msd_kinematics *K);
/* M (row-major dof x dof, msd_mass_matrix) and the Cholesky factor of its base block;
 * MSD_ERR_SINGULAR if that block is not positive definite. */
msd_status msd_mass_and_base_factor(const msd_model *model, const msd_state *state, double *M,
                                    msd_mat6 *L);

/* ---- coriolis.c ---- */

/* out[c][l - 1] = dM/dtheta_l u[c] (dof entries) for every joint l = 1..n and each of count
 * vectors u[c] (dof entries), at the joint angles theta, in O(n dof) per vector (the subtree
 * momenta; docs/equations.md section 13). Model and angles unchecked; MSD_ERR_NONFINITE only
 * from the kinematics. */
msd_status msd_mass_derivative_products(const msd_model *model, const double *theta, int count,
                                        const double (*u)[MSD_MAX_DOF],
                                        double (*out)[MSD_MAX_LINKS][MSD_MAX_DOF]);

/* dJ[i - 1][l - 1] = d J^a_i / d theta_l, the composite axial inertias' derivatives (J^a_i =
 * M_ii, msd_axial_inertias), i, l = 1..n, at the joint angles theta, in O(n^2) (section 13's
 * subtree momenta with u = e_i). Model and angles unchecked; MSD_ERR_NONFINITE only from the
 * kinematics. */
msd_status msd_axial_inertia_derivatives(const msd_model *model, const double *theta,
                                         double (*dJ)[MSD_MAX_LINKS]);

/* ---- linalg.c ---- */

/* Cholesky of a symmetric positive definite 6 x 6 matrix in place (lower triangle: L, with
 * A = L L^T); 0 if it is not positive definite, 1 otherwise. */
int msd_chol6(msd_mat6 *A);
/* x = (L L^T)^{-1} x with the factor of msd_chol6 */
void msd_chol6_solve(const msd_mat6 *F, double x[6]);

/* ---- difference.c ---- */

/* The loads as a vector (linearize.c): force[k], moment[k] (k = 0..n), accel_inertial, u,
 * u_wheel. */
#define MSD_LOAD_VECTOR_MAX (6 * (MSD_MAX_LINKS + 1) + 3 + MSD_MAX_LINKS + MSD_MAX_WHEELS)
/* Largest column of a difference: msd_linearize's state or a load vector (the second-order
 * form's f is less). */
#define MSD_DIFF_MAX (MSD_LIN_MAX_X > MSD_LOAD_VECTOR_MAX ? MSD_LIN_MAX_X : MSD_LOAD_VECTOR_MAX)
/* The function differenced: its count values at the point moved by offset along one variable. */
typedef msd_status (*msd_diff_fn)(void *ctx, double offset, double *out);
/* col (count <= MSD_DIFF_MAX entries) = d fn / d offset at 0, fourth order (Richardson):
 * D(h) = (fn(+h) - fn(-h)) / 2h, col = (4 D(h/2) - D(h)) / 3. Stops at fn's first error; col
 * is then partly written. */
msd_status msd_difference_column(msd_diff_fn fn, void *ctx, double h, int count, double *col);

/* ---- linearize.c ---- */

/* msd_linearize_by's A (nx x nx), B (nx x nu) and f (nx) at a state without its checks (a
 * stage state of the integrator, whose quaternion is off unit norm), in the workspace w; the
 * outputs are partly written on error. */
msd_status msd_linearize_at(const msd_model *model, const msd_state *state,
                            const msd_loads *loads, msd_linearize_method method, msd_work *w,
                            double *A, double *B, double *f);
static inline int msd_linearize_method_valid(msd_linearize_method method)
{
    return method == MSD_LINEARIZE_AUTO || method == MSD_LINEARIZE_EXACT ||
           method == MSD_LINEARIZE_DIFFERENCE;
}

/* Pointers to the entries of msd_linearize's x within s ([P0; H0; Ha; r_inertial; q_base;
 * theta; hw]); returns nx. */
int msd_linear_state_entries(const msd_model *m, msd_state *s, double **e);
/* Pointers to the entries of the load vector (MSD_LOAD_VECTOR_MAX) within l: force and moment
 * of every body (interleaved per axis), accel_inertial, u, u_wheel; returns their count. */
int msd_load_vector(const msd_model *m, msd_loads *l, double **e);
/* The callback's own derivative of column j (loads->tangent, msd.h) at the state and rates it
 * saw, as a load vector; MSD_ERR_UNSUPPORTED when it gives none (no tangent, or it returned 1),
 * MSD_ERR_CALLBACK for any other non-zero return. */
msd_status msd_callback_tangent(const msd_model *m, const msd_state *seen,
                                const msd_rates *rates, const msd_loads *loads, int j,
                                double *dL);
/* Receives column c's derivative dL of a callback's additions (a load vector), given by its
 * tangent (given = 1) or not (0: dL zero, to be differenced). */
typedef msd_status (*msd_tangent_sink)(void *ctx, int column, const double *dL, int given);
/* sink(ctx, c, dL, given) for the columns c = 0..count-1 of x and u in order, from
 * msd_callback_tangent (gravity's own tangent: its geometry formed once,
 * msd_gravity_tangent_columns, bit for bit the same); stops at the first status that is not
 * MSD_OK (the tangent's failure is MSD_ERR_CALLBACK). */
msd_status msd_callback_tangents(const msd_model *m, const msd_state *seen,
                                 const msd_rates *rates, const msd_loads *loads, int count,
                                 msd_tangent_sink sink, void *ctx);
/* df = T dL, the share of the state derivative (x order, nx entries) of a change dL of the
 * loads at state s, with f0 = f(s, frozen) (frozen: no callback): f is affine in the loads, so
 * f(s, frozen + 2^e dL) - f0 scaled by 2^-e, 2^e bringing dL up to frozen's size (the
 * difference's rounding 2^e times smaller). One evaluation. */
msd_status msd_loads_response(const msd_model *m, const msd_state *s, const msd_loads *frozen,
                              const double *dL, const double *f0, msd_work *w, double *df);
/* The joint controller when it is the loads' only callback (msd_control_load_callback, none
 * chained), else NULL. */
const struct msd_control *msd_controller_alone(const msd_loads *loads);
/* Its torques' partials at a state and its rates: Tth[i][k] = d tau_i / d theta_k and Trt[i][k]
 * = d tau_i / d thetadot_k (diagonal), in closed form on the branch the law takes
 * (msd_control_law_slopes, msd_axial_inertia_derivatives; docs/equations.md section 15); the
 * quaternion normalised, as a callback sees it. */
msd_status msd_controller_partials(const msd_model *m, const struct msd_control *ctl,
                                   const msd_state *state, const msd_rates *rates,
                                   double (*Tth)[MSD_MAX_LINKS], double (*Trt)[MSD_MAX_LINKS]);

/* ---- linearize_exact.c ---- */

/* A = df/dx (nx x nx) and B = df/du (nx x nu), row-major in msd_linearize's orders, in closed
 * form (docs/equations.md section 15), at a state and loads (may be NULL); work holds the
 * evaluation afterwards. Either form; MSD_ERR_UNSUPPORTED (outputs untouched) for a load
 * callback: the caller then differences (msd_linearize). Model and state
 * are checked as msd_linearize checks them. */
msd_status msd_linearize_exact(const msd_model *model, const msd_state *state,
                               const msd_loads *loads, msd_work *work, double *A, double *B);
/* The same without the checks of model, state and pointers (a stage state of the integrator,
 * whose quaternion is off unit norm), and with the state derivative f of the evaluation in
 * *deriv; A, B and *deriv written only on success. */
msd_status msd_linearize_exact_at(const msd_model *model, const msd_state *state,
                                  const msd_loads *loads, msd_work *work, double *A, double *B,
                                  msd_state *deriv);

/* The momentum rows (P_0, H_0, Ha) of the closed form in the rates' coordinates, with the
 * momenta p = M V following the rates (the second-order form, docs/equations.md section 13):
 * Gv[c] = d p'/d V_c at fixed angles, Gth[j] = d p'/d theta_j at fixed V, Gq[i] = d p'/d q_i
 * (the uniform field's; else zero), DP[j] = M_,j V; dof entries each. */
typedef struct msd_rate_partials {
    double Gv[MSD_MAX_DOF][MSD_MAX_DOF];
    double Gth[MSD_MAX_LINKS][MSD_MAX_DOF];
    double Gq[4][MSD_MAX_DOF];
    double DP[MSD_MAX_LINKS][MSD_MAX_DOF];
} msd_rate_partials;
/* The partials at a PAPER state (MSD_ERR_UNSUPPORTED for ORBIT or a load callback), M the
 * mass matrix at its angles; work holds the evaluation afterwards and *deriv its state
 * derivative. Model and state unchecked; out and *deriv written only on success. */
msd_status msd_linearize_exact_rates(const msd_model *model, const msd_state *state,
                                     const msd_loads *loads, const double (*M)[MSD_MAX_DOF],
                                     msd_work *work, msd_rate_partials *out, msd_state *deriv);

#endif /* MSD_ANALYSIS_H */
