/* An installed-library user: one rigid body, one step; exits 0 when the library works and
 * agrees with this translation unit on MSD_MAX_LINKS. */
#include <msd.h>
#include <stdio.h>

int main(void)
{
    static msd_model m;
    static msd_state s;
    static msd_work w;
    msd_body base = {10.0, {0, 0, 0}, {{1, 0, 0}, {0, 2, 0}, {0, 0, 2.5}}};
    const double r[3] = {0, 0, 0}, q[4] = {1, 0, 0, 0};
    msd_rates v = {{0, 0, 0}, {0.1, 0, 0}, {0}};
    if (!MSD_CAPACITY_OK() || msd_model_build(&m, &base, NULL, 0) != MSD_OK ||
        msd_state_set(&m, r, q, NULL, &v, 0.0, &s) != MSD_OK ||
        msd_step(&m, &s, NULL, 0.01, NULL, &w, NULL) != MSD_OK) {
        fprintf(stderr, "consumer: library call failed\n");
        return 1;
    }
    printf("consumer ok: t = %g, capacity %d\n", s.t, msd_capacity());
    return 0;
}
