/* fuzz_common.h - shared helpers of the libFuzzer targets (tests/fuzz): a byte reader that
 * maps the input to doubles (raw bit patterns, special values or physical ranges, chosen by a
 * selector byte so that the fuzzer reaches deep into valid models while still trying NaN, Inf,
 * subnormals, huge and tiny values), and the invariant checks (abort on violation, so that
 * libFuzzer records the input as a crash). Test code only. */
#ifndef MSD_FUZZ_COMMON_H
#define MSD_FUZZ_COMMON_H

#include "msd.h"

#include <float.h>
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- invariant checks ---- */

static inline void fz_fail(const char *file, int line, const char *what)
{
    fprintf(stderr, "%s:%d: fuzz invariant violated: %s\n", file, line, what);
    abort();
}

#define FZ_REQUIRE(cond)                                                                       \
    do {                                                                                       \
        if (!(cond)) {                                                                         \
            fz_fail(__FILE__, __LINE__, #cond);                                                \
        }                                                                                      \
    } while (0)

/* A check that a known, reported library bug violates (tests/fuzz/README: "known"): it
 * aborts like FZ_REQUIRE unless MSD_FUZZ_TOLERATE_KNOWN=1 is in the environment, which turns
 * it into a one-time note on stderr so that a long run can explore past the bug. */
static inline void fz_known(int ok, const char *id, const char *file, int line)
{
    static int tolerate = -1;
    static const char *noted[16];
    if (ok) {
        return;
    }
    if (tolerate < 0) {
        const char *env = getenv("MSD_FUZZ_TOLERATE_KNOWN");
        tolerate = env != NULL && env[0] == '1';
    }
    if (!tolerate) {
        fz_fail(file, line, id);
    }
    for (int i = 0; i < 16; ++i) {
        if (noted[i] == id) {
            return;
        }
        if (noted[i] == NULL) {
            noted[i] = id;
            fprintf(stderr, "%s:%d: known bug (tolerated): %s\n", file, line, id);
            return;
        }
    }
}
#define FZ_KNOWN(cond, id) fz_known((cond) != 0, (id), __FILE__, __LINE__)

/* every call returns a status in [0, MSD_STATUS_COUNT) with a name */
static inline msd_status fz_status(msd_status s, const char *file, int line)
{
    if ((int)s < 0 || (int)s >= (int)MSD_STATUS_COUNT) {
        fz_fail(file, line, "status out of range");
    }
    if (msd_status_str(s) == NULL || strncmp(msd_status_str(s), "MSD_", 4) != 0) {
        fz_fail(file, line, "status without a name");
    }
    return s;
}
#define FZ_STATUS(expr) fz_status((expr), __FILE__, __LINE__)

/* unchanged bytes (outputs on error, const inputs always) */
#define FZ_SAME(a, b, size) FZ_REQUIRE(memcmp((a), (b), (size)) == 0)

static inline int fz_finite(const double *x, int count)
{
    for (int i = 0; i < count; ++i) {
        if (!isfinite(x[i])) {
            return 0;
        }
    }
    return 1;
}

/* ---- the byte reader ---- */

typedef struct fz_reader {
    const uint8_t *data;
    size_t size, pos;
} fz_reader;

/* next byte; 0 once the input is exhausted (every choice then takes its default) */
static inline uint8_t fz_u8(fz_reader *r)
{
    return r->pos < r->size ? r->data[r->pos++] : 0;
}

static inline uint16_t fz_u16(fz_reader *r)
{
    const uint16_t hi = fz_u8(r);
    return (uint16_t)((hi << 8) | fz_u8(r));
}

static inline double fz_raw(fz_reader *r)
{
    uint64_t u = 0;
    for (int i = 0; i < 8; ++i) {
        u = (u << 8) | fz_u8(r);
    }
    double d;
    memcpy(&d, &u, sizeof(d));
    return d;
}

/* uniform in [0, 1] from 16 bits */
static inline double fz_unit(fz_reader *r)
{
    return (double)fz_u16(r) / 65535.0;
}

/* Values that break numerical code. */
static const double FZ_SPECIAL[] = {
    0.0,      -0.0,     NAN,          INFINITY, -INFINITY, DBL_MIN,  -DBL_MIN, DBL_TRUE_MIN,
    -DBL_TRUE_MIN, 1e-310, DBL_MAX,   -DBL_MAX, 1e300,     -1e300,   1e-300,   1e154,
    1e-154,   1.0,      -1.0,         2.0,      0.5,       DBL_EPSILON, 1e-9,  1e-12,
    1e-6,     1e6,      1e9,          1e12,     3.14159265358979323846, 1.5707963267948966,
    -1.5707963267948966, 1.0 + DBL_EPSILON,
};
#define FZ_SPECIAL_COUNT ((int)(sizeof(FZ_SPECIAL) / sizeof(FZ_SPECIAL[0])))

static inline double fz_special(fz_reader *r)
{
    return FZ_SPECIAL[fz_u8(r) % FZ_SPECIAL_COUNT];
}

/* A double for a quantity whose physical range is [lo, hi]. The selector byte picks:
 *   0..175   physical: lo + (hi - lo) u                      (most inputs: deep paths)
 *   176..199 a special value (NaN, Inf, subnormal, DBL_MAX, 0, -0, ...)
 *   200..223 a raw bit pattern (any double at all)
 *   224..239 physical times 10^e, e in [-320, 320]          (huge and tiny, same sign)
 *   240..255 an end of the range nudged by -8..+7 ulps       (boundaries of validation) */
static inline double fz_real(fz_reader *r, double lo, double hi)
{
    const uint8_t sel = fz_u8(r);
    if (sel < 176) {
        return lo + (hi - lo) * fz_unit(r);
    }
    if (sel < 200) {
        return fz_special(r);
    }
    if (sel < 224) {
        return fz_raw(r);
    }
    if (sel < 240) {
        const double x = lo + (hi - lo) * fz_unit(r);
        const int e = (int)(fz_u8(r) % 65) * 10 - 320;
        return x * pow(10.0, (double)e);
    }
    const uint8_t k = fz_u8(r);
    double x = (k & 0x80) ? hi : lo;
    const int ulps = (int)(k & 0x0f) - 8;
    for (int i = 0; i < (ulps < 0 ? -ulps : ulps); ++i) {
        x = nextafter(x, ulps < 0 ? -INFINITY : INFINITY);
    }
    return x;
}

/* q = q * (cos 45, sin 45 e_i): a further exact-ish 90-degree turn about axis i */
static inline void fz_quat_turn90(double q[4], int i)
{
    const double h = 0.70710678118654752440;
    const double p[4] = {h, i == 0 ? h : 0.0, i == 1 ? h : 0.0, i == 2 ? h : 0.0};
    const double t[4] = {q[0] * p[0] - q[1] * p[1] - q[2] * p[2] - q[3] * p[3],
                         q[0] * p[1] + q[1] * p[0] + q[2] * p[3] - q[3] * p[2],
                         q[0] * p[2] - q[1] * p[3] + q[2] * p[0] + q[3] * p[1],
                         q[0] * p[3] + q[1] * p[2] - q[2] * p[1] + q[3] * p[0]};
    memcpy(q, t, sizeof(t));
}

/* A quaternion: products of 90-degree turns (aligned robots), a random unit one, one slightly
 * off unit norm (validation tolerance 1e-6), a turn about a coordinate axis by a chosen angle
 * (0, +-90, 180 deg and near them: the exact-permutation paths), or raw values. */
static inline void fz_quat(fz_reader *r, double q[4])
{
    const uint8_t mode = fz_u8(r);
    q[0] = 1.0;
    q[1] = q[2] = q[3] = 0.0;
    if (mode < 90) {
        const int turns = fz_u8(r) % 4;
        for (int t = 0; t < turns; ++t) {
            fz_quat_turn90(q, fz_u8(r) % 3);
        }
    } else if (mode < 170 || (mode >= 190 && mode < 210)) {
        double n = 0.0;
        for (int i = 0; i < 4; ++i) {
            q[i] = 2.0 * fz_unit(r) - 1.0;
            n += q[i] * q[i];
        }
        if (n < 1e-6) {
            q[0] = 1.0;
            q[1] = q[2] = q[3] = 0.0;
            n = 1.0;
        }
        n = sqrt(n);
        for (int i = 0; i < 4; ++i) {
            q[i] /= n;
        }
        if (mode >= 190) { /* off unit norm around the 1e-6 tolerance */
            const double f = 1.0 + fz_real(r, -2e-6, 2e-6);
            for (int i = 0; i < 4; ++i) {
                q[i] *= f;
            }
        }
    } else if (mode < 190) {
        static const double ANGLES[] = {0.0,        1.5707963267948966,  -1.5707963267948966,
                                        3.14159265358979323846, -3.14159265358979323846,
                                        1e-14,      1.5707963267948966 + 1e-14, 0.7853981633974483,
                                        1e-7,       3.14159265358979323846 - 1e-13};
        const uint8_t k = fz_u8(r);
        const double a = ANGLES[(k >> 2) % (sizeof(ANGLES) / sizeof(ANGLES[0]))];
        q[0] = cos(0.5 * a);
        q[1 + (k & 3) % 3] = sin(0.5 * a);
    } else {
        for (int i = 0; i < 4; ++i) {
            q[i] = fz_real(r, -1.0, 1.0);
        }
    }
}

/* A direction: coordinate axes (+-x, +-y, +-z, exact), random, a coordinate axis scaled to any
 * length (1e-12 .. 1e200: normalised or rejected), nearly a coordinate axis, or raw. */
static inline void fz_axis(fz_reader *r, double a[3])
{
    const uint8_t mode = fz_u8(r);
    a[0] = a[1] = a[2] = 0.0;
    const int i = fz_u8(r) % 3;
    const double sign = (fz_u8(r) & 1) ? -1.0 : 1.0;
    if (mode < 110) {
        a[i] = sign;
    } else if (mode < 190) {
        for (int j = 0; j < 3; ++j) {
            a[j] = 2.0 * fz_unit(r) - 1.0;
        }
        if (a[0] == 0.0 && a[1] == 0.0 && a[2] == 0.0) {
            a[i] = sign;
        }
    } else if (mode < 215) {
        a[i] = sign * fz_real(r, 1e-12, 10.0);
    } else if (mode < 235) {
        a[i] = sign;
        a[(i + 1) % 3] = fz_real(r, -1e-12, 1e-12);
    } else {
        for (int j = 0; j < 3; ++j) {
            a[j] = fz_real(r, -1.0, 1.0);
        }
    }
}

static inline void fz_quat_matrix(const double q[4], double R[3][3])
{
    const double w = q[0], x = q[1], y = q[2], z = q[3];
    R[0][0] = 1 - 2 * (y * y + z * z);
    R[0][1] = 2 * (x * y - w * z);
    R[0][2] = 2 * (x * z + w * y);
    R[1][0] = 2 * (x * y + w * z);
    R[1][1] = 1 - 2 * (x * x + z * z);
    R[1][2] = 2 * (y * z - w * x);
    R[2][0] = 2 * (x * z - w * y);
    R[2][1] = 2 * (y * z + w * x);
    R[2][2] = 1 - 2 * (x * x + y * y);
}

/* An inertia about the centre of mass: a box (physical, rotated), a lamina (triangle
 * equality), a rod (one tiny principal moment), a diagonal, symmetric or general matrix from
 * fz_real (anything: not positive definite, asymmetric, NaN). */
static inline void fz_inertia(fz_reader *r, double mass, double I[3][3])
{
    const uint8_t mode = fz_u8(r);
    memset(I, 0, 9 * sizeof(double));
    if (mode < 180) {
        double p[3];
        const double a = fz_real(r, 0.05, 1.0), b = fz_real(r, 0.05, 1.0),
                     c = fz_real(r, 0.05, 1.0);
        if (mode < 120) { /* box */
            p[0] = mass * (b * b + c * c) / 3.0;
            p[1] = mass * (a * a + c * c) / 3.0;
            p[2] = mass * (a * a + b * b) / 3.0;
        } else if (mode < 150) { /* lamina: p2 = p0 + p1 */
            p[0] = mass * a * a;
            p[1] = mass * b * b;
            p[2] = p[0] + p[1];
        } else { /* rod along z: a tiny moment about its axis */
            p[0] = p[1] = mass * a * a;
            p[2] = mass * a * a * fz_real(r, 1e-15, 1e-3);
        }
        double q[4], R[3][3];
        fz_quat(r, q);
        fz_quat_matrix(q, R);
        for (int i = 0; i < 3; ++i) {
            for (int j = i; j < 3; ++j) {
                double s = 0.0;
                for (int k = 0; k < 3; ++k) {
                    s += R[i][k] * p[k] * R[j][k];
                }
                I[i][j] = I[j][i] = s;
            }
        }
    } else if (mode < 210) {
        for (int i = 0; i < 3; ++i) {
            I[i][i] = fz_real(r, 0.0, 10.0);
        }
    } else if (mode < 235) {
        for (int i = 0; i < 3; ++i) {
            for (int j = i; j < 3; ++j) {
                I[i][j] = I[j][i] = fz_real(r, i == j ? 0.0 : -1.0, i == j ? 10.0 : 1.0);
            }
        }
    } else {
        for (int i = 0; i < 3; ++i) {
            for (int j = 0; j < 3; ++j) {
                I[i][j] = fz_real(r, i == j ? 0.0 : -1.0, i == j ? 10.0 : 1.0);
            }
        }
    }
}

#endif /* MSD_FUZZ_COMMON_H */
