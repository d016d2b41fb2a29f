/* test_four_body_regression.c - the paper's validation case (a base plus three links under
 * forced, smooth servo motion) for 1000 s, against the trajectory of the independent oracle
 * (tests/regress/four_body_ref.csv, written by tests/regress/gen_four_body.c: RK4 at
 * h = 1.25 ms, self-converged to 1e-13 rad/s). Required: maximum rate difference <= 1e-9 rad/s. */
#include "four_body_model.h"
#include "test_util.h"

#include <stdlib.h>

#define ROWS 101
#define COLS 20

static int read_reference(double ref[ROWS][COLS])
{
    FILE *f = fopen(MSD_TEST_DATA_DIR "/regress/four_body_ref.csv", "r");
    if (f == NULL) {
        return 0;
    }
    char line[4096];
    int row = 0;
    if (fgets(line, sizeof(line), f) == NULL) { /* header */
        fclose(f);
        return 0;
    }
    while (row < ROWS && fgets(line, sizeof(line), f) != NULL) {
        char *p = line;
        for (int c = 0; c < COLS; ++c) {
            char *end;
            ref[row][c] = strtod(p, &end);
            if (end == p) {
                fclose(f);
                return 0;
            }
            p = end + (*end == ',' ? 1 : 0);
        }
        ++row;
    }
    fclose(f);
    return row == ROWS;
}

static void four_body_matches_reference_for_1000_s(void)
{
    static double ref[ROWS][COLS];
    CHECK(read_reference(ref));
    msd_model m;
    msd_state s;
    msd_work w;
    CHECK_STATUS(four_body_build(&m, &s), MSD_OK);
    msd_loads ld;
    msd_loads_zero(&ld);
    ld.callback = four_body_servo_loads;
    const double dt = 0.01;
    const int per_row = (int)lround(FOUR_BODY_T_SAMPLE / dt);
    double worst_rate = 0.0, worst_angle = 0.0, worst_q = 0.0, worst_r = 0.0, motion = 0.0;
    for (int row = 0; row < ROWS; ++row) {
        if (row > 0) {
            for (int i = 0; i < per_row; ++i) {
                CHECK_STATUS(msd_step(&m, &s, &ld, dt, NULL, &w, NULL), MSD_OK);
            }
            s.t = ref[row][0]; /* no accumulated round-off in t */
        }
        msd_rates r;
        CHECK_STATUS(msd_rates_get(&m, &s, &w, &r), MSD_OK);
        const double V[9] = {r.v_base[0], r.v_base[1], r.v_base[2], r.w_base[0], r.w_base[1],
                             r.w_base[2], r.thetadot[0], r.thetadot[1], r.thetadot[2]};
        for (int i = 0; i < 9; ++i) {
            worst_rate = fmax(worst_rate, fabs(V[i] - ref[row][1 + i]));
        }
        for (int k = 0; k < 3; ++k) {
            worst_angle = fmax(worst_angle, fabs(s.theta[k] - ref[row][10 + k]));
            motion = fmax(motion, fabs(s.theta[k] - ref[0][10 + k]));
        }
        for (int i = 0; i < 4; ++i) {
            worst_q = fmax(worst_q, fabs(s.q_base[i] - ref[row][13 + i]));
        }
        for (int i = 0; i < 3; ++i) {
            worst_r = fmax(worst_r, fabs(s.r_inertial[i] - ref[row][17 + i]));
        }
    }
    printf("  1000 s, RK4 dt = %.3g s: max |rate - ref| = %.3g, |theta - ref| = %.3g rad,\n"
           "  |q - ref| = %.3g, |R0 - ref| = %.3g m (joint travel %.3g rad)\n",
           dt, worst_rate, worst_angle, worst_q, worst_r, motion);
    CHECK_MSG(worst_rate <= 1e-9, "rate difference %.3g rad/s", worst_rate);
    CHECK(worst_angle <= 1e-8 && worst_q <= 1e-8 && worst_r <= 1e-7);
    CHECK(motion > 0.3); /* the arm really moved */
}

int main(void)
{
    RUN(four_body_matches_reference_for_1000_s);
    return TU_RESULT();
}
