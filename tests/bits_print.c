/* bits_print.c - prints the exact bits of derivatives and of RK4/RK45 steps of random systems.
 * Built twice: against the library, and against msd_counted (the library's sources compiled with
 * the operation-counting plugin, bench/ops). The ctest ops_count_build_computes_same_bits
 * compares the two outputs: counting must not change a single bit. */
#include "msd.h"
#include "test_models.h"

#include <inttypes.h>
#include <stdio.h>
#include <string.h>

static void print_bits(const double *x, int count)
{
    for (int i = 0; i < count; ++i) {
        uint64_t u;
        memcpy(&u, &x[i], sizeof(u));
        printf("%016" PRIx64 "%c", u, i + 1 == count ? '\n' : ' ');
    }
}

static void print_state(const msd_state *s, int n)
{
    print_bits(s->P0, 3);
    print_bits(s->H0, 3);
    print_bits(s->r_inertial, 3);
    print_bits(s->q_base, 4);
    if (n > 0) {
        print_bits(s->Ha, n);
        print_bits(s->theta, n);
    }
}

int main(void)
{
    static msd_model m;
    static msd_state s, d;
    static msd_work w;
    for (int n = 0; n <= MSD_MAX_LINKS; ++n) {
        for (int axes = 0; axes < 4; ++axes) {
            tu_rng r = {(uint64_t)(777 + 13 * n + axes)};
            if (!tu_random_system(&r, n, axes, 0.5, &m, &s)) {
                printf("build failed %d\n", n);
                return 1;
            }
            msd_loads ld;
            msd_loads_zero(&ld);
            for (int k = 0; k < n; ++k) {
                ld.u[k] = tu_uniform(&r, -1.0, 1.0);
            }
            const double p[3] = {0.1, 0.2, -0.3}, f[3] = {1.0, -1.0, 0.5};
            msd_loads_add_force(&ld, &m, n, p, f);
            for (int method = 1; method <= 2; ++method) {
                msd_model_set_rates_method(&m, (msd_rates_method)method);
                msd_state a = s, b = s;
                msd_step_options o = msd_step_options_default();
                printf("n=%d axes=%d method=%d\n", n, axes, method);
                if (msd_derivatives(&m, &s, &ld, &w, &d) != MSD_OK ||
                    msd_step(&m, &a, &ld, 0.01, &o, &w, NULL) != MSD_OK) {
                    printf("failed\n");
                    continue;
                }
                o.method = MSD_RK45;
                o.adaptive = 1;
                o.tol = 1e-10;
                if (msd_step(&m, &b, &ld, 0.05, &o, &w, NULL) != MSD_OK) {
                    printf("failed\n");
                    continue;
                }
                print_state(&d, n);
                print_state(&a, n);
                print_state(&b, n);
            }
        }
    }
    return 0;
}
