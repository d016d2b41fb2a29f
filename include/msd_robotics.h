/*
 * msd_robotics.h - the design-time analysis of msd in one include (kept so that programs
 * written before the split keep compiling): it includes the four headers of the analysis part,
 *   msd_kinematics.h    kinematics, Jacobians, generalised Jacobian, inverse dynamics, Coriolis
 *   msd_linearize.h     the linearised state-space matrices A, B
 *   msd_second_order.h  the second-order form about a steady motion and its eigenvalues
 *   msd_linalg.h        eigenvalues of a real matrix, singular values
 * New code may include only the header it uses.
 */
#ifndef MSD_ROBOTICS_H
#define MSD_ROBOTICS_H

#include "msd_kinematics.h"
#include "msd_linalg.h"
#include "msd_linearize.h"
#include "msd_second_order.h"

#endif /* MSD_ROBOTICS_H */
