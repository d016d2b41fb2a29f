/* count_check.c - ctest ops_count_counts_every_operation: the operation-counting plugin counts
 * every floating-point operation, whatever the source style.
 *
 * count_check_kernel.c is compiled with the plugin (this file is not); its counts are derived
 * by hand from its source:
 *   cross            6 mul, 3 add                 (operators, macros, casts, lines split)
 *   dot(c, x) * half 4 mul, 2 add                 (half = 1.0 / 2.0 is folded: no operation)
 *   loop, n times    2 mul, 2 add, 1 div          (+=, -= on a member, a macro argument)
 *   |s|              1 cmp, 1 neg if s < 0
 *   t > scale        1 cmp, 1 div if taken        (s /= scale)
 *   s++              1 add
 *   r                1 sqrt, 2 libm, 1 mul, 1 add
 *   float            1 mul, 1 add                 (the conversions are not operations)
 * and the planted build counts exactly one multiplication more. */
#include "count_check_kernel.h"
#include "msd_count.h"

#include <stdio.h>

typedef double (*kernel_fn)(const double *, const double *, int, double,
                            struct count_check_out *);

static int check(const char *name, kernel_fn f, const double x[3], const double y[3], int n,
                 double scale, msd_counts want)
{
    struct count_check_out o = {{{0.0}}, 0.0, 0.0f};
    msd_counts_reset();
    (void)f(x, y, n, scale, &o);
    const msd_counts got = msd_counts_read();
    static const char *const what[7] = {"add", "mul", "div", "neg", "cmp", "sqrt", "libm"};
    const unsigned long long gv[7] = {got.add, got.mul, got.div, got.neg, got.cmp, got.sqrt,
                                      got.libm};
    const unsigned long long wv[7] = {want.add, want.mul, want.div, want.neg, want.cmp,
                                      want.sqrt, want.libm};
    int ok = 1;
    for (int i = 0; i < 7; ++i) {
        if (gv[i] != wv[i]) {
            printf("%s n=%d: %s counted %llu, by hand %llu\n", name, n, what[i], gv[i], wv[i]);
            ok = 0;
        }
    }
    if (ok) {
        printf("%s n=%d: add %llu mul %llu div %llu neg %llu cmp %llu sqrt %llu libm %llu: as "
               "derived by hand\n",
               name, n, gv[0], gv[1], gv[2], gv[3], gv[4], gv[5], gv[6]);
    }
    return ok;
}

int main(void)
{
    /* x = e1, y = e2: c = e3, s = 0, no negation, t = 0 <= scale: no division */
    const double x[3] = {1.0, 0.0, 0.0}, ya[3] = {0.0, 1.0, 0.0};
    /* y = (-1, 1, 0), n = 4: c = e3, the loop adds -1, 0, 0, -1: s = -2 < 0 is negated,
     * t = 2 > 1.5: one division more */
    const double yb[3] = {-1.0, 1.0, 0.0};
    enum { nb = 4 };
    /*                     add          mul          div      neg cmp sqrt libm */
    const msd_counts a = {8, 12, 0, 0, 2, 1, 2};
    const msd_counts b = {8u + 2u * nb, 12u + 2u * nb, nb + 1u, 1, 2, 1, 2};
    msd_counts ap = a, bp = b;
    ap.mul += 1;
    bp.mul += 1;
    int ok = check("kernel", count_check_kernel, x, ya, 0, 2.0, a);
    ok &= check("kernel", count_check_kernel, x, yb, nb, 1.5, b);
    ok &= check("planted", count_check_kernel_planted, x, ya, 0, 2.0, ap);
    ok &= check("planted", count_check_kernel_planted, x, yb, nb, 1.5, bp);
    return ok ? 0 : 1;
}
