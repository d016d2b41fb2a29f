/* difference.c - the fourth-order central-difference column of the analysis (Richardson
 * extrapolation of two central differences), used by linearize.c (A, B, a load callback's
 * loads) and second_order.c (a load callback's part of the momentum rates). */
#include "analysis.h"

_Static_assert(MSD_SO_MAX <= MSD_DIFF_MAX, "a second-order column fits a difference column");

msd_status msd_difference_column(msd_diff_fn fn, void *ctx, double h, int count, double *col)
{
    double fp[MSD_DIFF_MAX] = {0.0}, fm[MSD_DIFF_MAX] = {0.0}, d1[MSD_DIFF_MAX] = {0.0};
    msd_status st = MSD_OK;
    for (int pass = 0; pass < 2 && st == MSD_OK; ++pass) {
        const double hh = pass == 0 ? h : 0.5 * h;
        st = fn(ctx, hh, fp);
        if (st == MSD_OK) {
            st = fn(ctx, -hh, fm);
        }
        for (int i = 0; i < count && st == MSD_OK; ++i) {
            const double d = (fp[i] - fm[i]) / (2.0 * hh);
            if (pass == 0) {
                d1[i] = d;
            } else {
                col[i] = (4.0 * d - d1[i]) / 3.0;
            }
        }
    }
    return st;
}
