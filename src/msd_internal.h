/* msd_internal.h - everything src/ rooms share, in one include: the helper layer (vec.h:
 * 3-vectors, 3x3 matrices, quaternions), the joint turns in the internal frames (turns.h),
 * the stages of an evaluation (stages.h) and the argument checks (checks.h). Not installed. */
#ifndef MSD_INTERNAL_H
#define MSD_INTERNAL_H

#include "msd.h"

#include <math.h>
#include <stddef.h>
#include <stdint.h>

/* Operation counting (bench/ops): the instrumented build defines MSD_COUNT_OPS and the
 * kernels' arithmetic goes through these macros; the normal build compiles them to plain
 * operators, so both builds compute the same bits. */
#include "msd_ops.h"

#include "checks.h"
#include "stages.h"
#include "turns.h"
#include "vec.h"

/* ---- forward kinematics in the user's frames (src/pose.c) ---- */

/* The poses of bodies 0..last (last <= n) from the joint angles theta (msd_state order):
 * R[k] = R[k-1] A_k and r[k] = r[k-1] + R[k-1] b_k, A_k = msd_joint_rotation(k, theta[k-1]),
 * from R[0] = *R_root, r[0] = r_root (R_root = 1, r_root = 0: base frame, from O_0; the base's
 * inertial pose: inertial). R and r hold last + 1 entries. The first error of
 * msd_joint_rotation is returned (R and r then hold the poses before it). */
msd_status msd_chain_pose(const msd_model *m, const double *theta, int last,
                          const msd_mat3 *R_root, const double r_root[3], msd_mat3 *R,
                          double (*r)[3]);

#endif /* MSD_INTERNAL_H */
