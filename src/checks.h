/* checks.h - the argument checks of the public functions (src/model.c) and the aliasing
 * test (msd.h, ALIASING). Used by the API rooms only: stage functions take checked arguments.
 * Not installed. */
#ifndef MSD_CHECKS_H
#define MSD_CHECKS_H

#include "msd.h"

#include <stddef.h>
#include <stdint.h>

#define MSD_MODEL_MAGIC 0x6d736431u /* "msd1" */
/* msd_work.eval_magic of a workspace that holds a complete evaluation (work_access.c) */
#define MSD_WORK_EVAL_MAGIC 0x6d737765u /* "mswe" */

/* Whether [p, p + size) and [q, q + q_size) share a byte (msd.h, ALIASING): the addresses
 * compared as integers (uintptr_t), since relational operators on pointers to distinct
 * objects are undefined; differences, not sums, so that no size can wrap around. NULL and
 * empty ranges (size 0) never overlap. */
static inline int msd_overlaps(const void *p, size_t size, const void *q, size_t q_size)
{
    if (p == NULL || q == NULL) {
        return 0;
    }
    const uintptr_t a = (uintptr_t)p, b = (uintptr_t)q;
    return a <= b ? b - a < size : a - b < q_size;
}

/* Whether the argument [p, p + size) shares a byte with the workspace *w. */
static inline int msd_overlaps_work(const msd_work *w, const void *p, size_t size)
{
    return msd_overlaps(w, sizeof(*w), p, size);
}

/* Common argument checks. */
msd_status msd_check_model(const msd_model *m);
msd_status msd_check_state(const msd_model *m, const msd_state *s);
/* The rules of msd_model_build for one body: MSD_ERR_NONFINITE, MSD_ERR_MASS or MSD_ERR_INERTIA. */
msd_status msd_check_body(const msd_body *b);

#endif /* MSD_CHECKS_H */
