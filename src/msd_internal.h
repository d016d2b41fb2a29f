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

#endif /* MSD_INTERNAL_H */
