/* design.c - cost of the control-design functions (msd_robotics.h): msd_linearize (A, B),
 * msd_second_order_form and msd_second_order_eigenvalues, on random chains N = 1, 2, 4, 8, 16
 * at rest (a steady motion). Median of 21 calls each, microseconds. */
#define _POSIX_C_SOURCE 199309L
#include "bench_util.h"
#include "msd_robotics.h"
#include "test_models.h"

#include <stdio.h>
#include <stdlib.h>

#define REPS 21

static double A[MSD_LIN_MAX_X * MSD_LIN_MAX_X], B[MSD_LIN_MAX_X * MSD_LIN_MAX_U];

int main(void)
{
    static msd_model m;
    static msd_state s;
    static msd_second_order so;
    tu_rng r = {2026};
    printf("N,linearize_us,second_order_form_us,second_order_eigenvalues_us\n");
    for (int n = 1; n <= 16; n *= 2) {
        if (!tu_random_system(&r, n, TU_AXES_RANDOM, 0.0, &m, &s)) {
            fprintf(stderr, "model N = %d failed\n", n);
            return 1;
        }
        double t[3][REPS];
        for (int rep = 0; rep < REPS; ++rep) {
            double re[MSD_EIG_MAX], im[MSD_EIG_MAX];
            double t0 = now_ns();
            msd_status st = msd_linearize(&m, &s, NULL, A, B, NULL);
            double t1 = now_ns();
            if (st == MSD_OK) {
                st = msd_second_order_form(&m, &s, NULL, &so);
            }
            double t2 = now_ns();
            if (st == MSD_OK) {
                st = msd_second_order_eigenvalues(&so, re, im);
            }
            double t3 = now_ns();
            if (st != MSD_OK) {
                fprintf(stderr, "N = %d: %s\n", n, msd_status_str(st));
                return 1;
            }
            t[0][rep] = (t1 - t0) * 1e-3;
            t[1][rep] = (t2 - t1) * 1e-3;
            t[2][rep] = (t3 - t2) * 1e-3;
        }
        for (int k = 0; k < 3; ++k) {
            qsort(t[k], REPS, sizeof(double), cmp_double);
        }
        printf("%d,%.1f,%.1f,%.1f\n", n, t[0][REPS / 2], t[1][REPS / 2], t[2][REPS / 2]);
    }
    return 0;
}
