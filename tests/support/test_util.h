/* test_util.h - the project's small test harness: checks that report file and line; random
 * models come from test_models.h. Test code only. */
#ifndef MSD_TEST_UTIL_H
#define MSD_TEST_UTIL_H

#include "msd.h"
#include "test_models.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

/* for helpers of a shared test header that a suite may not use */
#if defined(__GNUC__) || defined(__clang__)
#define TU_UNUSED __attribute__((unused))
#else
#define TU_UNUSED
#endif

static int tu_failures = 0;
static long tu_checks = 0; /* checks evaluated, reported by TU_RESULT */
static const char *tu_current = "";

#define CHECK(cond)                                                                            \
    do {                                                                                       \
        ++tu_checks;                                                                           \
        if (!(cond)) {                                                                         \
            ++tu_failures;                                                                     \
            fprintf(stderr, "%s:%d: [%s] check failed: %s\n", __FILE__, __LINE__, tu_current,  \
                    #cond);                                                                    \
        }                                                                                      \
    } while (0)

#define CHECK_MSG(cond, ...)                                                                   \
    do {                                                                                       \
        ++tu_checks;                                                                           \
        if (!(cond)) {                                                                         \
            ++tu_failures;                                                                     \
            fprintf(stderr, "%s:%d: [%s] check failed: %s: ", __FILE__, __LINE__, tu_current,  \
                    #cond);                                                                    \
            fprintf(stderr, __VA_ARGS__);                                                      \
            fputc('\n', stderr);                                                               \
        }                                                                                      \
    } while (0)

#define CHECK_STATUS(expr, expected)                                                           \
    do {                                                                                       \
        ++tu_checks;                                                                           \
        msd_status tu_s_ = (expr);                                                             \
        if (tu_s_ != (expected)) {                                                             \
            ++tu_failures;                                                                     \
            fprintf(stderr, "%s:%d: [%s] %s returned %s, expected %s\n", __FILE__, __LINE__,   \
                    tu_current, #expr, msd_status_str(tu_s_), msd_status_str(expected));       \
        }                                                                                      \
    } while (0)

/* |a - b| <= tol * max(scale, |a|, |b|) */
#define CHECK_CLOSE(a, b, tol, scale)                                                          \
    do {                                                                                       \
        ++tu_checks;                                                                           \
        const double tu_a_ = (a), tu_b_ = (b);                                                 \
        const double tu_ref_ = fmax((scale), fmax(fabs(tu_a_), fabs(tu_b_)));                  \
        if (!(fabs(tu_a_ - tu_b_) <= (tol) * tu_ref_)) {                                       \
            ++tu_failures;                                                                     \
            fprintf(stderr, "%s:%d: [%s] %s = %.17g vs %s = %.17g (rel %.3g > %.3g)\n",        \
                    __FILE__, __LINE__, tu_current, #a, tu_a_, #b, tu_b_,                      \
                    fabs(tu_a_ - tu_b_) / tu_ref_, (double)(tol));                             \
        }                                                                                      \
    } while (0)

#define RUN(fn)                                                                                \
    do {                                                                                       \
        tu_current = #fn;                                                                      \
        const int tu_before_ = tu_failures;                                                    \
        fn();                                                                                  \
        printf("%-60s %s\n", #fn, tu_failures == tu_before_ ? "ok" : "FAILED");                \
    } while (0)

/* the exit status of a suite; prints how many checks ran and failed */
static inline int tu_result(void)
{
    printf("%ld checks, %d failed\n", tu_checks, tu_failures);
    return tu_failures == 0 ? 0 : 1;
}
#define TU_RESULT() tu_result()

/* ---- msd_step helpers ---- */

/* RK45 options: adaptive (0 or 1), tolerance, sub-step cap */
static inline msd_step_options tu_rk45(int adaptive, double tol, int cap)
{
    msd_step_options o = msd_step_options_default();
    o.method = MSD_RK45;
    o.adaptive = adaptive;
    o.tol = tol;
    o.max_substeps = cap;
    return o;
}

/* steps steps of h without loads, each checked MSD_OK */
static inline void tu_run(const msd_model *m, msd_state *s, double h, int steps,
                          const msd_step_options *o)
{
    static msd_work w;
    for (int i = 0; i < steps; ++i) {
        CHECK_STATUS(msd_step(m, s, NULL, h, o, &w, NULL), MSD_OK);
    }
}

#endif /* MSD_TEST_UTIL_H */
