/*
 * msd_linearize.h - the linearised state-space matrices A = df/dx, B = df/du of the momentum-state
 * dynamics about a state (optional; part of the design-time analysis, also included by
 * msd_robotics.h). Conventions are those of msd.h. Re-entrant, no heap; outputs untouched on
 * error.
 */
#ifndef MSD_LINEARIZE_H
#define MSD_LINEARIZE_H

#include "msd.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Sizes of the linearised system: the state x = [P0 (3); H0 (3); Ha (n); r_inertial (3);
 * q_base (4); theta (n); hw (wheels)] (the integrated fields of msd_state, in that order) and the
 * input u = [joint torques or forces (n; N m, prismatic N); base force F_0 (3, base frame,
 * at O_0); base moment G_0 (3, about O_0, base frame); wheel torques (wheels)]. */
#define MSD_LIN_MAX_X (17 + 2 * MSD_MAX_LINKS + MSD_MAX_WHEELS)
#define MSD_LIN_MAX_U (6 + MSD_MAX_LINKS + MSD_MAX_WHEELS)
msd_status msd_linear_sizes(const msd_model *model, int *nx, int *nu);

/* How A and B are formed. */
typedef enum msd_linearize_method {
    MSD_LINEARIZE_AUTO = 0,      /* in closed form, with a load callback's part alone: the
                                    joint controller's in closed form, any other callback's
                                    from its tangent or differenced (the default) */
    MSD_LINEARIZE_EXACT = 1,     /* in closed form only: MSD_ERR_UNSUPPORTED with a callback */
    MSD_LINEARIZE_DIFFERENCE = 2 /* by differences always (the test oracle of the closed form) */
} msd_linearize_method;

/* A = df/dx (nx x nx) and B = df/du (nx x nu), row-major, of the state derivative f(x, u) of
 * msd_derivatives at the state and loads (loads may be NULL), and f itself (nx; may be NULL),
 * in either form, with MSD_LINEARIZE_AUTO.
 * IN CLOSED FORM (docs/equations.md section 15): the tangent-linear passes of one evaluation,
 * every column exact to round-off; both forms, both rate methods, trees and prismatic joints,
 * springs, dampers, wheels, the loads given and the uniform field. Against eighth-order
 * differences of the extended-precision reference of tests/oracle_xp/ (which shares no code
 * with src/): within 2e-14 of A's largest entry, B exact (tests/system/test_linearize_xp.c,
 * tested to 1e-12). Cost: 4.3 to 9.4 evaluations for N = 1..16 (bench/derivative_cost.c,
 * bench/RESULTS.md "Derivatives"), against 92 to 275 by differences.
 * BY DIFFERENCES: fourth-order (Richardson) central differences of the evaluation with steps
 * 1e-4 (1 + |x_i|): truncation O(1e-16), round-off about 1e-16 |f| / 1e-4: against the same
 * reference up to 3.2e-11 of A's largest entry and 1.1e-9 of B's (its unit entries,
 * differenced against momentum rates of 1e4), tested to 1e-8. A load callback (a controller,
 * gravity) is part of f, so A includes its feedback. THE JOINT CONTROLLER alone
 * (msd_control_load_callback with nothing chained): its torques depend on t, theta and thetadot
 * only, so MSD_LINEARIZE_AUTO forms A = A_c + B_u dtau/dx with A_c, B_u the closed form at the
 * loads the evaluation used (its torques frozen in them), dtau/dx = tau_theta + tau_thetadot
 * dthetadot/dx, dthetadot/dx from A_c's theta rows, and the partials of its law in closed form
 * (tau_i = J^a_i(theta) acc_i, docs/equations.md section 15: on the branch the law takes; at a
 * kink, such as the commanded rate exactly on its limit at the start of a move, the derivative
 * of the branch msd_control_torques takes, where differences would average the two sides):
 * within 8.2e-10 of the differences of the whole f away from kinks, every branch of the law
 * (tests/unit/test_linearize.c; the partials alone 5.7e-9 from differences of
 * msd_control_torques, tests/unit/test_linearize_exact.c); cost 6.5 to 10.8 evaluations (N = 1..16),
 * against 87 to 271 by differences. ANY OTHER CALLBACK (gravity, a user's, a chain):
 * MSD_LINEARIZE_AUTO takes A_c, B_c in closed form at the loads the evaluation applied (the
 * callback's additions at this state frozen in them) and adds the callback's own part: for
 * every column of x and u the derivative dL of its additions alone (all the loads it adds, on
 * every body), from its tangent (below) or by fourth-order differences with steps 1e-4 (1 +
 * |x_j|), mapped through f, which is affine in the loads, by one evaluation, f(x, L + 2^e dL) -
 * f(x, L) scaled by 2^-e (2^e <= 2^60 bringing dL up to the size of L: the difference's rounding
 * 2^e times smaller; none where dL = 0). Springs and dampers applied by a callback give the
 * closed form of the same springs and dampers in the model to 2.2e-12, where the differences of
 * the whole f are 4.1e-10 off (tests/unit/test_linearize.c); cost without a tangent 1.1 to 1.4
 * times the differences' (4 evaluations per column for the loads, bench/RESULTS.md
 * "Derivatives", `--gravity`).
 * A CALLBACK'S DERIVATIVES: a callback may give the derivative of its additions itself, column
 * by column, through loads->tangent (msd_load_tangent_fn, msd.h), called with the state (its
 * quaternion normalised) and rates the callback saw at the point of linearisation: the
 * derivative with respect to x_column (column < nx) at fixed other entries of x, or u_(column
 * - nx). Mind the coordinates: x holds the momenta, not the rates, so a load that depends on
 * the rates changes along the momenta and the angles (the rates are M(theta)^-1 p); and the
 * attitude columns are derivatives with respect to the raw quaternion components of a unit
 * quaternion, through the normalisation the callback sees (d(q/|q|)/dq_i = e_i - q_i q at
 * |q| = 1; msd_linearize multiplies them by 1 / |q| of the state). Return 1 for the columns it
 * does not give, which are then differenced, 0 with dloads filled for the others (dloads
 * starts zeroed: a zero derivative costs nothing), anything else for an error
 * (MSD_ERR_CALLBACK). A given column costs one evaluation when its derivative is not zero, and
 * none when it is, against 4 or 5 differenced. msd_gravity_load_tangent (msd_gravity.h) gives
 * gravity's in closed form: 6.4 to 8.6 times faster than without it (N = 1..16,
 * `--gravity-tangent`), within 2.0e-11 of a column of its loads differenced
 * (tests/unit/test_linearize.c) and 2e-14 of a complex-step oracle
 * (tests/unit/test_gravity_tangent.c). msd_second_order_form uses a callback's tangent too.
 * A method out of range is MSD_ERR_OPTION; outputs are written only on success. Stack: about
 * 115 KB in closed form (120 KB with a callback's part), 70 KB by differences (gcc 12 -O3
 * -fstack-usage, the frames down the deepest path, default capacities). */
msd_status msd_linearize_by(const msd_model *model, const msd_state *state,
                            const msd_loads *loads, msd_linearize_method method, double *A,
                            double *B, double *f);
/* msd_linearize_by with MSD_LINEARIZE_AUTO. */
msd_status msd_linearize(const msd_model *model, const msd_state *state, const msd_loads *loads,
                         double *A, double *B, double *f);

/* STEP JACOBIANS: the derivatives of one msd_step, x_{k+1} = Psi(x_k, u), for covariance
 * propagation (P_{k+1} = Phi P_k Phi^T + ...) and discrete-time estimation and control:
 *     Phi = d x_{k+1} / d x_k  (nx x nx),   Gamma = d x_{k+1} / d u  (nx x nu),
 * x and u as above, u (the loads' joint torques, base force and moment, wheel torques) held
 * over the step, as msd_step holds it. They are the exact derivatives of the discrete map, by
 * the chain rule through the integrator's stages: with A_s, B_s = df/dx, df/du at the state of
 * stage s and dy_s = dy + h sum_j a_sj dk_j,
 * dk_s = A_s dy_s + B_s du, the new state's y + h sum_j b_j k_j, then the normalisation of its
 * quaternion, q / |q|, whose derivative is (1 - qn qn^T) / |q| (qn = q / |q|); the clock's t is
 * not part of x. A_s and B_s are formed by the method given, as msd_linearize_by forms them but
 * at the stage states, whose quaternions are off unit norm, so Phi and Gamma are as accurate
 * as those (docs/equations.md section 12, "Step Jacobians").
 * The workspace holds the stage Jacobians (295 KB at the default capacities): allocate it
 * statically or on the heap, once; the call itself needs about 60 KB of stack (gcc 12 -O3
 * -fstack-usage, the frames down its deepest path, default capacities). */
typedef struct msd_step_jacobian_work {
    msd_work work;
    double A[MSD_LIN_MAX_X * MSD_LIN_MAX_X];
    double B[MSD_LIN_MAX_X * MSD_LIN_MAX_U];
    double f[MSD_LIN_MAX_X];
    double T[MSD_LIN_MAX_X * (MSD_LIN_MAX_X + MSD_LIN_MAX_U)];     /* d y_s / d (x, u) */
    double dk[6][MSD_LIN_MAX_X * (MSD_LIN_MAX_X + MSD_LIN_MAX_U)]; /* d k_s / d (x, u) */
} msd_step_jacobian_work;

/* Phi (nx x nx) and Gamma (nx x nu), row-major, of one msd_step of dt from state with loads
 * (may be NULL) and opts (NULL: RK4; RK4 or RK45 with adaptive = 0: an adaptive step's choice
 * of sub-steps is not a differentiable map, MSD_ERR_OPTION), the stage Jacobians by method
 * (msd_linearize_by), and next (may be NULL) the state that msd_step gives, bit for bit.
 * Cost: the step, then one linearisation per stage (RK4 4, RK45 6: the seventh,
 * first-same-as-last stage does not enter the new state) and the products of the chain
 * rule. Errors as msd_step's and msd_linearize's; MSD_ERR_NULL for a NULL work, Phi or Gamma;
 * MSD_ERR_ALIAS when an argument lies in *work or Phi, Gamma and next overlap;
 * MSD_ERR_UNSUPPORTED for MSD_LINEARIZE_EXACT with a load callback, before any evaluation. On
 * error Phi, Gamma and next are untouched (*work is scratch). */
msd_status msd_step_jacobians(const msd_model *model, const msd_state *state,
                              const msd_loads *loads, double dt, const msd_step_options *opts,
                              msd_linearize_method method, msd_step_jacobian_work *work,
                              double *Phi, double *Gamma, msd_state *next);

#ifdef __cplusplus
}
#endif
#endif /* MSD_LINEARIZE_H */
