/* count_check_kernel.c - a small kernel written in every style the library's sources use,
 * compiled with the operation-counting plugin; count_check.c holds its counts derived by hand.
 * Compiled twice: as is, and with MSD_COUNT_CHECK_PLANT, which plants one multiplication in
 * the cross product (count_check_kernel_planted must count exactly one more). */
#include "count_check_kernel.h"

#include <math.h>

#ifdef MSD_COUNT_CHECK_PLANT
#define KERNEL count_check_kernel_planted
#define PLANTED(x) ((x) * scale)
#else
#define KERNEL count_check_kernel
#define PLANTED(x) (x)
#endif

/* the macro style the kernels were once written in */
#define MUL(a, b) ((a) * (b))
#define SUB(a, b) ((a) - (b))

/* a helper, inlined: 3 mul, 2 add */
static inline double dot(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/* a helper with an output argument: 6 mul, 3 add (planted: 7 mul) */
static inline void cross(const double a[3], const double b[3], double scale, double out[3])
{
    out[0] = a[1] * b[2] - a[2] * b[1];
    out[1] = SUB(MUL(a[2], b[0]),
                 MUL(a[0], b[2]));
    out[2] = PLANTED((double)(a[0] * b[1])
                     - (double)(a[1] * b[0]));
    (void)scale;
}

double KERNEL(const double *x, const double *y, int n, double scale, struct count_check_out *o)
{
    const double half = 1.0 / 2.0; /* a constant: folded, no operation */
    double c[3];
    cross(x, y, scale, c);                                     /* 6 mul, 3 add */
    double s = dot(c, x) * half;                               /* 4 mul, 2 add */
    for (int i = 0; i < n; ++i) {
        s += x[i % 3] * y[i % 3];                              /* n: 1 mul, 1 add */
        o->m[i % 3][i % 2] -= MUL(x[i % 3], scale) / y[0];     /* n: 1 mul, 1 div, 1 add */
    }
    const double t = s < 0.0 ? -s : s;                         /* 1 cmp, 0 or 1 neg */
    if (t > scale) {                                           /* 1 cmp */
        s /= scale;                                            /* 0 or 1 div */
    }
    s++;                                                       /* 1 add */
    o->r = sqrt(t) + sin(s) * cos(s);                          /* 1 sqrt, 2 libm, 1 mul, 1 add */
    const float f = (float)s;
    o->f = f * f - 1.0f;                                       /* 1 mul, 1 add */
    return s;
}
