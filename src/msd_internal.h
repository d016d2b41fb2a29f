/* msd_internal.h - everything src/ rooms share, in one include: the helper layer (vec.h:
 * 3-vectors, 3x3 matrices, quaternions), the joint turns in the internal frames (turns.h),
 * the stages of an evaluation (stages.h) and the argument checks (checks.h). Not installed. */
#ifndef MSD_INTERNAL_H
#define MSD_INTERNAL_H

#include "msd.h"

#include <math.h>
#include <stddef.h>
#include <stdint.h>

#include "checks.h"
#include "stages.h"
#include "turns.h"
#include "vec.h"

/* ---- forward kinematics in the user's frames (src/pose.c) ---- */

/* The poses of bodies 0..last (last <= n) from the joint angles theta (msd_state order):
 * R[k] = R[k-1] A_k and r[k] = r[k-1] + R[k-1] b_k, A_k = msd_joint_rotation(k, theta[k-1]),
 * from R[0] = *R_root, r[0] = r_root (R_root = 1, r_root = 0: base frame, from O_0; the base's
 * inertial pose: inertial). R and r hold last + 1 entries (last <= n, the
 * caller's to ensure). MSD_ERR_NONFINITE for a joint angle that is not finite (R and r then
 * hold the poses before it). */
/* A_k = R(q_k) Rot(axis_k, theta) in the user's frames (k = 1..n, theta finite; msd.h
 * msd_joint_rotation checks its arguments, then calls this). */
void msd_joint_rotation_user(const msd_model *model, int k, double theta, msd_mat3 *A);
msd_status msd_chain_pose(const msd_model *m, const double *theta, int last,
                          const msd_mat3 *R_root, const double r_root[3], msd_mat3 *R,
                          double (*r)[3]);

/* ---- the joint controller's law (src/control.c) ---- */

/* What the law's torques tau_k = J^a_k(theta) acc_k(theta_k, thetadot_k) do near a state, per
 * joint (index k-1), on the branch each law takes there (msd_control.h): live (enabled and not
 * saturated: tau_k moves with the state; otherwise it is constant and the rest is zero), acc_k,
 * and J^a_k times acc_k's slopes with theta_k (-K_theta, or 0 while the commanded rate is
 * clipped) and with thetadot_k (-K_w). At a branch's edge, the branch msd_control_torques takes. */
typedef struct msd_control_slopes {
    int live[MSD_MAX_LINKS];
    double acc[MSD_MAX_LINKS];
    double d_theta[MSD_MAX_LINKS]; /* J^a_k d acc_k / d theta_k */
    double d_rate[MSD_MAX_LINKS];  /* J^a_k d acc_k / d thetadot_k */
} msd_control_slopes;
struct msd_control;
/* The slopes at a state (its quaternion of unit norm) and rates, with the checks of
 * msd_control_torques. */
msd_status msd_control_law_slopes(const struct msd_control *ctrl, const msd_model *model,
                                  const msd_state *state, const msd_rates *rates,
                                  msd_control_slopes *out);

/* ---- gravity's derivatives (src/gravity.c) ---- */

/* Receives one column's derivative of the gravity loads (msd_gravity_tangent_columns). */
typedef msd_status (*msd_gravity_column_fn)(void *ctx, int column, const msd_loads *dloads);
/* msd_gravity_load_tangent's derivatives along every column gravity sees (r_inertial, q_base,
 * theta: msd_linearize's columns 6 + n .. 12 + 2 n, in order), bit for bit, with the geometry
 * formed once: fn(ctx, column, dloads) for each, dloads zeroed before. Stops at the first
 * status that is not MSD_OK (gravity's or fn's). The state's quaternion of unit norm. */
msd_status msd_gravity_tangent_columns(const void *gravity, const msd_model *model,
                                       const msd_state *state, msd_gravity_column_fn fn,
                                       void *ctx);

/* ---- the integrator (src/integrate.c) ---- */

/* msd_step with its stage states kept in trace (7 states; NULL: msd_step itself): for RK4 and
 * fixed-step RK45, trace[s] is the state stage s was evaluated at (s = 0..3; 0..6, trace[6]
 * the 5th-order result) and trace[4] (RK4) or trace[6] (RK45) the new state before its
 * quaternion was normalised; the adaptive RK45 leaves trace unwritten past trace[0]. */
msd_status msd_step_traced(const msd_model *model, msd_state *state, const msd_loads *loads,
                           double dt, const msd_step_options *opts, msd_work *work,
                           msd_step_info *info, msd_state *trace);
/* The tableau of msd_step's fixed step of method: a[s][j] of the stage states
 * y_s = y + h sum_j a[s][j] k_j (s, j < the count returned: RK4 4, RK45 6, the stages that
 * enter the new state), and b[j] of the new state y + h sum_j b[j] k_j. */
int msd_step_tableau(msd_method method, double a[7][6], double b[7]);

#endif /* MSD_INTERNAL_H */
