/* fuzz_common.h - shared helpers of the libFuzzer targets (tests/fuzz): a byte reader that
 * maps the input to doubles (raw bit patterns, special values or physical ranges, chosen by a
 * selector byte so that the fuzzer reaches deep into valid models while still trying NaN, Inf,
 * subnormals, huge and tiny values), and the invariant checks (abort on violation, so that
 * libFuzzer records the input as a crash). Test code only. */
#ifndef MSD_FUZZ_COMMON_H
#define MSD_FUZZ_COMMON_H

#include "msd.h"

#include <float.h>
#include <limits.h>
#include <math.h>
#include <setjmp.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- invariant checks ---- */

static inline void fz_known(int ok, const char *id, const char *file, int line);

/* Pending work (fz_pending_begin): a check of a function that is known not to handle the
 * input yet (issue 14: the robotics toolkit on trees and prismatic joints, generalised on
 * another branch) fails as the known bug `fz_pending_id` (fz_known: an abort, unless
 * MSD_FUZZ_TOLERATE_KNOWN=1) and, tolerated, leaves the rest of that check (a longjmp to
 * fz_pending_begin's caller); nothing is weakened in a strict run. */
static const char *fz_pending_id;
static jmp_buf fz_pending_jmp;

static inline void fz_fail(const char *file, int line, const char *what)
{
    static int pending_shown;
    if (fz_pending_id == NULL || pending_shown < 8) { /* (tolerated: the first few) */
        fprintf(stderr, "%s:%d: fuzz invariant violated: %s%s%s\n", file, line, what,
                fz_pending_id != NULL ? "; pending: " : "",
                fz_pending_id != NULL ? fz_pending_id : "");
        pending_shown += fz_pending_id != NULL;
    }
    if (fz_pending_id != NULL) {
        const char *id = fz_pending_id;
        fz_pending_id = NULL;
        fz_known(0, id, file, line);
        longjmp(fz_pending_jmp, 1);
    }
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

/* |got - want| <= tol, or print the three and abort. Where a value or the bound overflowed in
 * the check's own arithmetic (sums of magnitudes, differences near DBL_MAX) there is nothing to
 * compare; the finiteness of the library's outputs is required separately. */
static inline void fz_near(double got, double want, double tol, const char *file, int line,
                    const char *what)
{
    if (!isfinite(got) || !isfinite(want) || !isfinite(tol)) {
        return;
    }
    if (!(fabs(got - want) <= tol)) {
        fprintf(stderr, "%s:%d: %s: got %.17g, want %.17g, |diff| %.3g > tol %.3g\n", file,
                line, what, got, want, fabs(got - want), tol);
        fz_fail(file, line, what);
    }
}
#define FZ_NEAR(got, want, tol)                                                               \
    fz_near((got), (want), (tol), __FILE__, __LINE__, #got " ~ " #want)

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

/* ---- byte patterns (outputs are pre-filled with 0x5a and checked byte for byte) ---- */

static inline void fz_pat_fill(void *p, size_t size)
{
    memset(p, 0x5a, size);
}

/* (by memcmp against a block of the pattern: the outputs checked are up to 25 kB, and a loop
 * over bytes costs more than the call checked) */
static inline int fz_pat_is(const void *p, size_t size)
{
    static unsigned char block[4096];
    if (block[0] != 0x5a) {
        memset(block, 0x5a, sizeof(block));
    }
    const unsigned char *c = (const unsigned char *)p;
    for (size_t at = 0; at < size; at += sizeof(block)) {
        const size_t len = size - at < sizeof(block) ? size - at : sizeof(block);
        if (memcmp(c + at, block, len) != 0) {
            return 0;
        }
    }
    return 1;
}

/* ---- models, states and loads, read the same way by every target of the numeric API ----
 *
 * Two byte formats, fixed by a style: FZ_NUMERIC (fuzz_numeric and the targets split from it)
 * and FZ_ROBOTICS (fuzz_robotics and its split targets). They differ in a few choices, each
 * named below; the findings and seeds of either format replay as they were written. */

typedef struct fz_style {
    int name_byte;     /* a body has one more byte: > 250 leaves its name unterminated */
    int light_from;    /* link shape byte: below it an ordinary joint; from it up to folded_from
                        * coincident parallel joints with a 1e-300..1e-6 kg link between them */
    int folded_from;   /* from it: at the previous joint, same axis, an ordinary body */
    int adds;          /* msd_loads_add_force / _couple calls: byte % adds */
    int value_first;   /* a directly written joint or wheel torque reads its value before its
                        * index (fuzz_robotics' order) */
    int wheel_u;       /* the callback may add a wheel torque */
    int rare_direct;   /* the state is written directly only when the selector's top bits are
                        * set (a quarter of the inputs: it breaks steady motions), and its form
                        * is then mostly the other one */
} fz_style;

static const fz_style FZ_NUMERIC = {1, 200, 256, 5, 0, 0, 0};
static const fz_style FZ_ROBOTICS = {0, 215, 235, 4, 1, 1, 1};

/* n from a byte: 250..255 invalid (-1, MSD_MAX_LINKS + 1, INT_MIN, INT_MAX, -7, 1000), else
 * byte % (MSD_MAX_LINKS + 1) */
static inline int fz_n(uint8_t k)
{
    if (k >= 250) {
        static const int BAD[] = {-1, MSD_MAX_LINKS + 1, INT_MIN, INT_MAX, -7, 1000};
        return BAD[(k - 250) % 6];
    }
    return k % (MSD_MAX_LINKS + 1);
}

/* n biased small, for the fast targets (where a call costs n^2 or n^3): 250..255 the invalid
 * values of fz_n; bytes 0..top stand for themselves (top = MSD_MAX_LINKS: as in fz_n, so that
 * the seeds and findings of fuzz_numeric and fuzz_robotics keep their n), 246..249 for
 * MSD_MAX_LINKS, 3/4, 1/2 and 1/3 of it (the capacity, rarely, for the targets with a smaller
 * top), and every other byte gives 0..small-1. */
static inline int fz_n_small(uint8_t k, int top, int small)
{
    if (k >= 250 || k <= top) {
        return fz_n(k);
    }
    if (k >= 246) {
        static const int LARGE[4] = {MSD_MAX_LINKS, 3 * MSD_MAX_LINKS / 4, MSD_MAX_LINKS / 2,
                                     MSD_MAX_LINKS / 3};
        return LARGE[k - 246];
    }
    return (k - top - 1) % small;
}

static inline void fz_read_body(fz_reader *r, const fz_style *st, msd_body *b)
{
    memset(b, 0, sizeof(*b));
    b->mass = fz_real(r, 0.1, 500.0);
    for (int i = 0; i < 3; ++i) {
        b->com[i] = fz_real(r, -1.0, 1.0);
    }
    /* the inertia is scaled with a physical mass even when the mass itself is not */
    const double m = isfinite(b->mass) && b->mass > 0.0 ? b->mass : 1.0;
    fz_inertia(r, m, b->inertia);
    if (st->name_byte && fz_u8(r) > 250) { /* an unterminated name */
        memset(b->name, 'n', sizeof(b->name));
    }
}

static inline void fz_read_link(fz_reader *r, const fz_style *st, const msd_link *prev,
                                msd_link *l)
{
    memset(l, 0, sizeof(*l));
    fz_read_body(r, st, &l->body);
    const int shape = fz_u8(r);
    if (shape < st->light_from || prev == NULL) {
        for (int i = 0; i < 3; ++i) {
            l->b[i] = fz_real(r, -1.5, 1.5);
        }
        fz_quat(r, l->q);
        fz_axis(r, l->axis);
    } else if (shape < st->folded_from) {
        /* coincident parallel joints with a very light link between them (the mass matrix is
         * singular or nearly so) */
        l->q[0] = 1.0;
        memcpy(l->axis, prev->axis, sizeof(l->axis));
        l->body.mass = fz_real(r, 1e-300, 1e-6);
        fz_inertia(r, l->body.mass, l->body.inertia);
    } else {
        /* at the previous joint, same axis, an ordinary body: a chain folded on itself */
        l->q[0] = 1.0;
        memcpy(l->axis, prev->axis, sizeof(l->axis));
    }
    const uint8_t sd = fz_u8(r);
    if (sd & 1) {
        l->spring_k = fz_real(r, 0.0, 100.0);
        l->spring_theta0 = fz_real(r, -3.2, 3.2);
    }
    if (sd & 2) {
        l->damper_c = fz_real(r, 0.0, 10.0);
    }
}

/* ---- trees and prismatic joints (issue 14): the topology tail ----
 *
 * An input that ends with the byte FZ_TREE_MAGIC carries a topology tail, read from the end
 * and cut off before anything else is read, so that the rest of the input decodes exactly as
 * the same bytes without the tail (a chain input + a tail = the same bodies as a tree):
 *
 *     ... the model, state, loads and checks ... | p_1 f_1 ... p_L f_L | mode | L | 0xEB
 *
 * (L pairs of link bytes, 2 L + 3 bytes in all; an input shorter than that, or without the
 * magic last byte, is a serial chain built by msd_model_build as before: every input written
 * before trees decodes as it did; none of the seeds or findings ends with 0xEB.) With a tail
 * the model is built by msd_model_build_tree. The mode byte:
 *   bits 0-2  the parents (link k, k = 1..n; p = p_k, 0 past L):
 *             0 the chain as an array (k - 1), 1 a star (0), 2 random (p % k), 3 a binary
 *             tree (k / 2), 4 three branches from the base (k <= 3 ? 0 : k - 3), 5 a deep chain
 *             with random branches (p >= 128 ? p % k : k - 1), 6 parent NULL (the chain),
 *             7 random with bad parents (p >= 0xf0: -1, k, k + 1, n, n + 1, INT_MIN, INT_MAX,
 *             -2: MSD_ERR_TOPOLOGY; n is MSD_MAX_LINKS where n is invalid);
 *   bits 3-4  the joint types: 0 revolute, 1 prismatic, 2 prismatic where f_k & 1, 3 every
 *             second joint (k even) prismatic;
 *   bits 5-6  zero-mass zero-inertia (gimbal) bodies: 0 none, 1 where f_k & 2, 2 every link
 *             that has a child (the inner frames; only leaves carry mass), 3 where f_k & 2,
 *             keeping the inertia where f_k & 4 (a zero mass with inertia: MSD_ERR_MASS);
 *   bit 7     bad joint types where (f_k & 0xf0) == 0xf0: 2, 3, 7 or -1 (MSD_ERR_OPTION).
 * The light and folded link shapes of fz_read_link take the parent's axis (the previous link's
 * in a chain, as before). */
#define FZ_TREE_MAGIC 0xEB

static inline int fz_dump_on(void);

typedef struct fz_topo {
    int present;                /* a tail: msd_model_build_tree */
    int null_parent;            /* ... with parent NULL */
    int bad_parent;             /* some parent out of range or not before its child */
    int bad_type;               /* some joint type out of range */
    uint8_t mode;
    int pairs;
    uint8_t p[MSD_MAX_LINKS], f[MSD_MAX_LINKS];
    int parent[MSD_MAX_LINKS];  /* parent[k - 1] of link k (k - 1 without a tail) */
} fz_topo;

/* Cut the topology tail off the reader's input (before anything but bytes below r->pos has
 * been read; the tail may not overlap them). */
static inline void fz_topo_split(fz_reader *r, fz_topo *t)
{
    memset(t, 0, sizeof(*t));
    if (r->size < 3 || r->data[r->size - 1] != FZ_TREE_MAGIC) {
        return;
    }
    const size_t pairs = r->data[r->size - 2], len = 2 * pairs + 3;
    if (r->size < len || r->size - len < r->pos) {
        return;
    }
    const uint8_t *tail = r->data + (r->size - len);
    t->present = 1;
    t->mode = r->data[r->size - 3];
    t->pairs = (int)pairs;
    for (size_t k = 0; k < pairs && k < MSD_MAX_LINKS; ++k) {
        t->p[k] = tail[2 * k];
        t->f[k] = tail[2 * k + 1];
    }
    r->size -= len;
}

/* the parents of the links (count of them: MSD_MAX_LINKS when n is invalid) */
static inline void fz_topo_parents(fz_topo *t, int count)
{
    t->bad_parent = 0;
    for (int k = 1; k <= count; ++k) {
        const int p = t->p[k - 1];
        int par = k - 1;
        if (t->present) {
            switch (t->mode & 7) {
            case 1: par = 0; break;
            case 2: par = p % k; break;
            case 3: par = k / 2; break;
            case 4: par = k <= 3 ? 0 : k - 3; break;
            case 5: par = p >= 128 ? p % k : k - 1; break;
            case 7:
                if (p >= 0xf0) {
                    const int BAD[8] = {-1, k, k + 1, count, count + 1, INT_MIN, INT_MAX, -2};
                    par = BAD[p & 7];
                } else {
                    par = p % k;
                }
                break;
            default: par = k - 1; break; /* 0: the chain as an array; 6: NULL */
            }
        }
        t->parent[k - 1] = par;
        t->bad_parent |= par < 0 || par >= k;
    }
    t->null_parent = t->present && (t->mode & 7) == 6;
}

/* joint types and zero-mass bodies, on the links read */
static inline void fz_topo_apply(fz_topo *t, int count, msd_link *links)
{
    t->bad_type = 0;
    if (!t->present) {
        return;
    }
    const int types = (t->mode >> 3) & 3, gimbal = (t->mode >> 5) & 3;
    for (int k = 1; k <= count; ++k) {
        const uint8_t f = t->f[k - 1];
        msd_link *l = &links[k - 1];
        const int pri = types == 1 || (types == 2 && (f & 1)) || (types == 3 && k % 2 == 0);
        l->type = pri ? MSD_JOINT_PRISMATIC : MSD_JOINT_REVOLUTE;
        if ((t->mode & 0x80) && (f & 0xf0) == 0xf0) {
            static const int BADT[4] = {2, 3, 7, -1};
            l->type = (msd_joint_type)BADT[(f >> 1) & 3];
            t->bad_type = 1;
        }
        int has_child = 0;
        for (int j = k + 1; j <= count; ++j) {
            has_child |= t->parent[j - 1] == k;
        }
        const int zero = (gimbal == 1 && (f & 2)) || (gimbal == 2 && has_child) ||
                         (gimbal == 3 && (f & 2));
        if (zero) {
            l->body.mass = 0.0;
            if (!(gimbal == 3 && (f & 4))) {
                memset(l->body.inertia, 0, sizeof(l->body.inertia));
            }
        }
    }
}

/* the base and the links of a model of n links (MSD_MAX_LINKS of them when n is invalid), in
 * the topology t (parents from fz_topo_parents; NULL: a chain) */
static inline void fz_read_tree_bodies(fz_reader *r, const fz_style *st, int n, msd_body *base,
                                       msd_link links[MSD_MAX_LINKS], fz_topo *t)
{
    fz_read_body(r, st, base);
    const int count = n >= 0 && n <= MSD_MAX_LINKS ? n : MSD_MAX_LINKS;
    if (t != NULL) {
        fz_topo_parents(t, count);
    }
    for (int k = 0; k < count; ++k) {
        const int p = t != NULL ? t->parent[k] : k; /* parent body of link k + 1 */
        fz_read_link(r, st, p >= 1 && p <= k ? &links[p - 1] : NULL, &links[k]);
    }
    if (t != NULL) {
        fz_topo_apply(t, count, links);
    }
}

static inline void fz_read_bodies(fz_reader *r, const fz_style *st, int n, msd_body *base,
                                  msd_link links[MSD_MAX_LINKS])
{
    fz_read_tree_bodies(r, st, n, base, links, NULL);
}

/* msd_model_build (no tail) or msd_model_build_tree; the parents and links are const inputs
 * (never written), a bad parent is MSD_ERR_TOPOLOGY (checked before anything but NULL and n),
 * a bad joint type never builds; on success the model's parents and types are the input's. */
static inline msd_status fz_build(msd_model *m, const msd_body *base, const msd_link *links,
                                  const fz_topo *t, int n)
{
    if (t == NULL || !t->present) {
        return FZ_STATUS(msd_model_build(m, base, links, n));
    }
    static int parent0[MSD_MAX_LINKS];
    static msd_link links0[MSD_MAX_LINKS];
    const int count = n >= 0 && n <= MSD_MAX_LINKS ? n : 0;
    memcpy(parent0, t->parent, sizeof(parent0));
    memcpy(links0, links, sizeof(msd_link) * (size_t)count);
    if (fz_dump_on()) {
        fprintf(stderr, "tree: mode %02x, %d pairs, parents%s", t->mode, t->pairs,
                t->null_parent ? " NULL (chain):" : ":");
        for (int k = 0; k < count; ++k) {
            fprintf(stderr, " %d", t->parent[k]);
        }
        fputc('\n', stderr);
    }
    const msd_status s = FZ_STATUS(
        msd_model_build_tree(m, base, links, t->null_parent ? NULL : t->parent, n));
    FZ_SAME(parent0, t->parent, sizeof(parent0));
    FZ_SAME(links0, links, sizeof(msd_link) * (size_t)count);
    if (count == n && t->bad_parent && !t->null_parent) {
        FZ_REQUIRE(s == MSD_ERR_TOPOLOGY);
    }
    if (t->bad_type) {
        FZ_REQUIRE(s != MSD_OK);
    }
    if (s == MSD_OK) {
        FZ_REQUIRE(m->n == n && m->parent[0] == -1);
        for (int k = 1; k <= n; ++k) {
            FZ_REQUIRE(m->parent[k] == (t->null_parent ? k - 1 : t->parent[k - 1]));
            FZ_REQUIRE(m->link[k - 1].type == links[k - 1].type);
        }
    }
    return s;
}

/* MSD_FUZZ_DUMP=1 in the environment: the targets print what they decoded (to triage) */
static inline int fz_dump_on(void)
{
    static int dump = -1;
    if (dump < 0) {
        const char *env = getenv("MSD_FUZZ_DUMP");
        dump = env != NULL && env[0] == '1';
    }
    return dump;
}

static inline void fz_dump_model(const msd_body *base, const msd_link *links, int n)
{
    if (!fz_dump_on()) {
        return;
    }
    fprintf(stderr, "n = %d\n", n);
    const int count = n >= 0 && n <= MSD_MAX_LINKS ? n : 0;
    for (int k = 0; k <= count; ++k) {
        const msd_body *b = k == 0 ? base : &links[k - 1].body;
        fprintf(stderr, "body %d: mass %.17g com %.17g %.17g %.17g\n  inertia", k, b->mass,
                b->com[0], b->com[1], b->com[2]);
        for (int i = 0; i < 9; ++i) {
            fprintf(stderr, " %.17g", b->inertia[i / 3][i % 3]);
        }
        fputc('\n', stderr);
        if (k > 0) {
            const msd_link *l = &links[k - 1];
            fprintf(stderr, "  type %d\n", (int)l->type);
            fprintf(stderr, "  b %.17g %.17g %.17g q %.17g %.17g %.17g %.17g axis %.17g %.17g %.17g"
                            " k %.17g theta0 %.17g c %.17g\n",
                    l->b[0], l->b[1], l->b[2], l->q[0], l->q[1], l->q[2], l->q[3], l->axis[0],
                    l->axis[1], l->axis[2], l->spring_k, l->spring_theta0, l->damper_c);
        }
    }
}

static inline int fz_state_finite(const msd_model *m, const msd_state *s)
{
    return isfinite(s->t) && fz_finite(s->P0, 3) && fz_finite(s->H0, 3) &&
           fz_finite(s->Ha, m->n) && fz_finite(s->r_inertial, 3) && fz_finite(s->q_base, 4) &&
           fz_finite(s->theta, m->n) && fz_finite(s->hw, m->n_wheels);
}

/* The motion of a state: at rest, spinning with the joints still (a steady motion), joint rates
 * near the 1e-9 (1 + |Omega|) steadiness threshold, moving; FZ_ANY: moving, or no rates at all
 * (selector bit 1), the wheel rates always from the bytes (fuzz_numeric's states). */
enum { FZ_REST = 0, FZ_SPIN = 1, FZ_NEAR_STEADY = 2, FZ_MOVING = 3, FZ_ANY = 4 };

/* A state by msd_state_set (checked: on error untouched, then the state at rest at the origin
 * is used; on success finite, at time t, in the model's form, zero past n), then sometimes
 * written directly: momenta, position, attitude, angles (anything), NaN past n, another form
 * or none at all. */
static inline void fz_read_state(fz_reader *r, const fz_style *st, const msd_model *m, int kind,
                                 msd_state *s)
{
    double pos[3], q[4], theta[MSD_MAX_LINKS];
    msd_rates v;
    memset(&v, 0, sizeof(v));
    for (int i = 0; i < 3; ++i) {
        pos[i] = fz_real(r, -1e3, 1e3);
    }
    fz_quat(r, q);
    for (int k = 0; k < MSD_MAX_LINKS; ++k) {
        theta[k] = k < m->n ? fz_real(r, -3.2, 3.2) : NAN; /* past n: never read */
    }
    const uint8_t rsel = fz_u8(r);
    const double scale = (rsel & 0x80) ? fz_real(r, 1e-3, 1e3) : 1.0;
    if (kind != FZ_REST) {
        for (int i = 0; i < 3; ++i) {
            v.v_base[i] = scale * fz_real(r, -1.0, 1.0);
            v.w_base[i] = scale * fz_real(r, -1.0, 1.0);
        }
        const double wn = sqrt(v.w_base[0] * v.w_base[0] + v.w_base[1] * v.w_base[1] +
                               v.w_base[2] * v.w_base[2]);
        for (int k = 0; k < m->n; ++k) {
            if (kind == FZ_MOVING || kind == FZ_ANY) {
                v.thetadot[k] = scale * fz_real(r, -1.0, 1.0);
            } else if (kind == FZ_NEAR_STEADY) {
                v.thetadot[k] = fz_real(r, -2e-9, 2e-9) * (1.0 + wn);
            }
        }
        for (int i = 0; i < m->n_wheels; ++i) {
            v.wheel_rate[i] =
                (kind != FZ_ANY && (rsel & 0x20)) ? 0.0 : scale * fz_real(r, -100.0, 100.0);
        }
    }
    const double t = (rsel & 0x40) ? fz_real(r, -1e3, 1e9) : 0.0;
    const int no_rates = kind == FZ_REST || (kind == FZ_ANY && (rsel & 2));
    fz_pat_fill(s, sizeof(*s));
    const msd_model m0 = *m;
    const msd_status set = FZ_STATUS(msd_state_set(m, pos, q, (rsel & 1) ? NULL : theta,
                                                   no_rates ? NULL : &v, t, s));
    FZ_SAME(m, &m0, sizeof(m0));
    if (set != MSD_OK) {
        FZ_REQUIRE(fz_pat_is(s, sizeof(*s)));
        memset(s, 0, sizeof(*s));
        s->q_base[0] = 1.0;
        s->form = m->form;
    } else {
        FZ_REQUIRE(fz_state_finite(m, s));
        FZ_REQUIRE(s->t == t && s->form == m->form);
        for (int k = m->n; k < MSD_MAX_LINKS; ++k) {
            FZ_REQUIRE(s->Ha[k] == 0.0 && s->theta[k] == 0.0);
        }
        for (int i = m->n_wheels; i < MSD_MAX_WHEELS; ++i) {
            FZ_REQUIRE(s->hw[i] == 0.0);
        }
    }
    /* or written directly (momenta, position, attitude, angles: anything) */
    const uint8_t dsel = fz_u8(r);
    if (st->rare_direct && (dsel & 0xc0) != 0xc0) {
        return;
    }
    if (dsel & 1) {
        for (int i = 0; i < 3; ++i) {
            s->P0[i] = fz_real(r, -1e3, 1e3);
            s->H0[i] = fz_real(r, -1e3, 1e3);
        }
        for (int k = 0; k < m->n; ++k) {
            s->Ha[k] = fz_real(r, -1e2, 1e2);
        }
        for (int i = 0; i < m->n_wheels; ++i) {
            s->hw[i] = fz_real(r, -1e2, 1e2);
        }
    }
    if (dsel & 2) {
        for (int i = 0; i < 3; ++i) {
            s->r_inertial[i] = fz_real(r, -1e7, 1e7);
        }
        fz_quat(r, s->q_base);
        s->t = fz_real(r, 0.0, 1e6);
    }
    if (dsel & 4) {
        for (int k = 0; k < m->n; ++k) {
            s->theta[k] = fz_real(r, -3.2, 3.2);
        }
    }
    if (dsel & 8) { /* entries past n: never read */
        for (int k = m->n; k < MSD_MAX_LINKS; ++k) {
            s->Ha[k] = NAN;
            s->theta[k] = INFINITY;
        }
        for (int i = m->n_wheels; i < MSD_MAX_WHEELS; ++i) {
            s->hw[i] = NAN;
        }
    }
    if (dsel & 16) { /* the other form, or no form at all */
        static const int FORMS[4] = {MSD_FORM_PAPER, MSD_FORM_ORBIT, 2, -1};
        if (!st->rare_direct) {
            s->form = (msd_form)FORMS[(dsel >> 5) & 3];
        } else {
            s->form = (msd_form)FORMS[(dsel >> 5) & 1 ? fz_u8(r) & 3 : 1 - (int)m->form];
        }
    }
}

/* The load callback: state dependent, deterministic; may fail, add a NaN or a wheel torque. */
typedef struct fz_cb {
    int body;          /* gets force f (if <= n) */
    double f[3];
    double gain;       /* u_1 -= gain theta_1 (a spring through the callback) */
    double wheel_u;    /* u_wheel[0] += wheel_u (second-order form: MSD_ERR_UNSUPPORTED) */
    int fail_at;       /* return nonzero on this call (1-based), 0 = never */
    int nan_at;        /* add a NaN force on this call, 0 = never */
    int tangent;       /* its tangent: 0 none, 1 gives none, 2 zeros below column 9, 3 fails
                          at column 9 (from the force's bits: the input format is unchanged) */
    int calls;
    int failed;        /* the failing call happened (the callback's or the tangent's) */
} fz_cb;

static inline int fz_callback(const msd_model *model, const msd_state *state,
                              const msd_rates *rates,
                              const double *Ja, msd_loads *loads, void *user)
{
    (void)Ja;
    fz_cb *c = (fz_cb *)user;
    ++c->calls;
    FZ_REQUIRE(model != NULL && state != NULL && rates != NULL && loads != NULL);
    if (c->fail_at == c->calls) {
        c->failed = 1;
        return 7;
    }
    if (c->body >= 0 && c->body <= model->n) {
        for (int i = 0; i < 3; ++i) {
            loads->force[c->body][i] += c->f[i];
        }
    }
    if (model->n > 0) {
        loads->u[0] -= c->gain * state->theta[0];
    }
    if (model->n_wheels > 0) {
        loads->u_wheel[0] += c->wheel_u;
    }
    if (c->nan_at == c->calls) {
        loads->force[0][0] = NAN;
    }
    return 0;
}

/* The callback's tangent (msd_load_tangent_fn), as cb->tangent says. */
static inline int fz_tangent(const msd_model *model, const msd_state *state,
                             const msd_rates *rates, int column, msd_loads *dloads, void *user)
{
    fz_cb *c = (fz_cb *)user;
    FZ_REQUIRE(model != NULL && state != NULL && rates != NULL && dloads != NULL);
    FZ_REQUIRE(column >= 0 && column < 13 + 2 * model->n + model->n_wheels + 6 + model->n +
                                           model->n_wheels);
    if (c->tangent == 3 && column == 9) {
        c->failed = 1;
        return 9;
    }
    return c->tangent == 2 && column < 9 ? 0 : 1;
}

static inline void fz_cb_reset(fz_cb *cb)
{
    cb->calls = 0;
    cb->failed = 0;
}

/* Loads: forces and couples through msd_loads_add_force / _couple (a status; on success the
 * force added exactly, on error the loads untouched), entries written directly (NaN, Inf, huge,
 * past n), and sometimes the callback. */
static inline void fz_read_loads(fz_reader *r, const fz_style *st, const msd_model *m,
                                 msd_loads *ld, fz_cb *cb)
{
    FZ_REQUIRE(FZ_STATUS(msd_loads_zero(ld)) == MSD_OK);
    const int adds = fz_u8(r) % st->adds;
    for (int a = 0; a < adds; ++a) {
        const uint8_t sel = fz_u8(r);
        const int body = (int)(fz_u8(r) % (MSD_MAX_LINKS + 3)) - 1;
        double pt[3], f[3];
        for (int i = 0; i < 3; ++i) {
            pt[i] = fz_real(r, -2.0, 2.0);
            f[i] = fz_real(r, -100.0, 100.0);
        }
        const msd_loads before = *ld;
        const msd_status s = (sel & 1) ? FZ_STATUS(msd_loads_add_force(ld, m, body, pt, f))
                                       : FZ_STATUS(msd_loads_add_couple(ld, m, body, f));
        if (s != MSD_OK) {
            FZ_SAME(ld, &before, sizeof(before));
            continue;
        }
        FZ_REQUIRE(body >= 0 && body <= m->n);
        FZ_REQUIRE(fz_finite(ld->force[body], 3) && fz_finite(ld->moment[body], 3));
        for (int i = 0; i < 3 && (sel & 1); ++i) {
            FZ_REQUIRE(ld->force[body][i] == before.force[body][i] + f[i]);
        }
    }
    const uint8_t direct = fz_u8(r);
    if (direct & 1) { /* written directly: may be NaN, Inf, huge, also past n */
        const int body = fz_u8(r) % (MSD_MAX_LINKS + 1);
        const int i = fz_u8(r) % 3;
        ld->force[body][i] = fz_real(r, -100.0, 100.0);
        ld->moment[(body + 1) % (MSD_MAX_LINKS + 1)][i] = fz_real(r, -100.0, 100.0);
    }
    if (direct & 2) {
        const double u = st->value_first ? fz_real(r, -50.0, 50.0) : 0.0;
        const int k = fz_u8(r) % MSD_MAX_LINKS;
        ld->u[k] = st->value_first ? u : fz_real(r, -50.0, 50.0);
    }
    if (direct & 8) {
        const double u = st->value_first ? fz_real(r, -1.0, 1.0) : 0.0;
        const int i = fz_u8(r) % MSD_MAX_WHEELS;
        ld->u_wheel[i] = st->value_first ? u : fz_real(r, -1.0, 1.0);
    }
    memset(cb, 0, sizeof(*cb));
    if (direct & 4) {
        cb->body = (int)(fz_u8(r) % (MSD_MAX_LINKS + 2)) - 1;
        for (int i = 0; i < 3; ++i) {
            cb->f[i] = fz_real(r, -10.0, 10.0);
        }
        cb->gain = fz_real(r, 0.0, 50.0);
        const uint8_t fl = fz_u8(r);
        cb->fail_at = (fl & 0x80) ? (fl & 0x3f) : 0;
        cb->nan_at = (fl & 0x40) ? (fz_u8(r) & 0x3f) : 0;
        cb->wheel_u = st->wheel_u && (fl & 0x20) ? fz_real(r, -1.0, 1.0) : 0.0;
        ld->callback = fz_callback;
        ld->user = cb;
        uint64_t bits;
        memcpy(&bits, &cb->f[0], sizeof(bits));
        cb->tangent = (int)((bits >> 7) & 3u);
        ld->tangent = cb->tangent != 0 ? fz_tangent : NULL;
    }
}

#endif /* MSD_FUZZ_COMMON_H */
