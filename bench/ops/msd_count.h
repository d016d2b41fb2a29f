/* msd_count.h - the counters of the operation-counting build (bench/ops/msd_ops_plugin.cc).
 *
 * The plugin inserts `++msd_count_X` before every floating-point operation of the code it
 * compiles (the library's sources, in the counting build only); the counting program reads
 * the counters around the calls it measures. One set per thread. */
#ifndef MSD_COUNT_H
#define MSD_COUNT_H

extern _Thread_local unsigned long long msd_count_add; /* additions and subtractions */
extern _Thread_local unsigned long long msd_count_mul; /* multiplications */
extern _Thread_local unsigned long long msd_count_div; /* divisions */
extern _Thread_local unsigned long long msd_count_neg; /* negations (-x) */
extern _Thread_local unsigned long long msd_count_cmp; /* comparisons (isfinite is one or two) */
extern _Thread_local unsigned long long msd_count_sqrt; /* sqrt calls */
extern _Thread_local unsigned long long msd_count_libm; /* sin, cos, atan2, exp, ... calls */

typedef struct msd_counts {
    unsigned long long add, mul, div, neg, cmp, sqrt, libm;
} msd_counts;

/* All counters to zero. */
void msd_counts_reset(void);
/* The counters now. */
msd_counts msd_counts_read(void);

#endif /* MSD_COUNT_H */
