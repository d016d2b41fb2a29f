/* msd_count.c - the counters of the operation-counting build (msd_count.h). */
#include "msd_count.h"

_Thread_local unsigned long long msd_count_add, msd_count_mul, msd_count_div, msd_count_neg,
    msd_count_cmp, msd_count_sqrt, msd_count_libm;

void msd_counts_reset(void)
{
    msd_count_add = msd_count_mul = msd_count_div = msd_count_neg = 0;
    msd_count_cmp = msd_count_sqrt = msd_count_libm = 0;
}

msd_counts msd_counts_read(void)
{
    const msd_counts c = {msd_count_add, msd_count_mul, msd_count_div, msd_count_neg,
                          msd_count_cmp, msd_count_sqrt, msd_count_libm};
    return c;
}
