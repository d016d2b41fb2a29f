/* test_models.h - a counter-based random generator (splitmix64) and random physical models,
 * shared by the tests and the benchmarks. Test code only. */
#ifndef MSD_TEST_MODELS_H
#define MSD_TEST_MODELS_H

#include "msd.h"

#include <math.h>
#include <stdint.h>
#include <string.h>

/* ---- splitmix64: a counter-based generator, reproducible from its seed ---- */

typedef struct tu_rng {
    uint64_t s;
} tu_rng;

static inline uint64_t tu_next(tu_rng *r)
{
    uint64_t z = (r->s += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

/* uniform in [lo, hi) */
static inline double tu_uniform(tu_rng *r, double lo, double hi)
{
    return lo + (hi - lo) * ((double)(tu_next(r) >> 11) * 0x1.0p-53);
}

static inline void tu_random_quat(tu_rng *r, double q[4])
{
    double n = 0.0;
    do {
        n = 0.0;
        for (int i = 0; i < 4; ++i) {
            q[i] = tu_uniform(r, -1.0, 1.0);
            n += q[i] * q[i];
        }
    } while (n < 0.01 || n > 1.0);
    n = sqrt(n);
    for (int i = 0; i < 4; ++i) {
        q[i] /= n;
    }
}

static inline void tu_quat_matrix(const double q[4], double R[3][3])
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

/* A physical inertia: R diag(principal) R^T with the triangle inequality satisfied. */
static inline void tu_random_inertia(tu_rng *r, double mass, double I[3][3])
{
    const double a = tu_uniform(r, 0.2, 1.0), b = tu_uniform(r, 0.2, 1.0),
                 c = tu_uniform(r, 0.2, 1.0);
    /* principal moments of a box of half-sizes a, b, c */
    const double p[3] = {mass * (b * b + c * c) / 3.0, mass * (a * a + c * c) / 3.0,
                         mass * (a * a + b * b) / 3.0};
    double q[4], R[3][3];
    tu_random_quat(r, q);
    tu_quat_matrix(q, R);
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            double s = 0.0;
            for (int k = 0; k < 3; ++k) {
                s += R[i][k] * p[k] * R[j][k];
            }
            I[i][j] = s;
        }
    }
    for (int i = 0; i < 3; ++i) {
        for (int j = i + 1; j < 3; ++j) {
            I[j][i] = I[i][j];
        }
    }
}

static inline void tu_random_body(tu_rng *r, double mlo, double mhi, msd_body *b)
{
    b->mass = tu_uniform(r, mlo, mhi);
    for (int i = 0; i < 3; ++i) {
        b->com[i] = tu_uniform(r, -0.8, 0.8);
    }
    tu_random_inertia(r, b->mass, b->inertia);
}

/* RANDOM: random axes; COORDINATE: +-x, +-y, +-z axes with random fixed rotations; MIXED:
 * alternating; ALIGNED: coordinate axes and fixed rotations that are products of 90-degree
 * turns (a typical robot arm described in URDF). */
enum { TU_AXES_RANDOM = 0, TU_AXES_COORDINATE = 1, TU_AXES_MIXED = 2, TU_AXES_ALIGNED = 3 };

/* q = q * (cos 45, sin 45 e_i): a further 90-degree turn about axis i */
static inline void tu_quat_turn90(double q[4], int i)
{
    const double h = 0.70710678118654752440;
    const double p[4] = {h, i == 0 ? h : 0.0, i == 1 ? h : 0.0, i == 2 ? h : 0.0};
    const double r[4] = {q[0] * p[0] - q[1] * p[1] - q[2] * p[2] - q[3] * p[3],
                         q[0] * p[1] + q[1] * p[0] + q[2] * p[3] - q[3] * p[2],
                         q[0] * p[2] - q[1] * p[3] + q[2] * p[0] + q[3] * p[1],
                         q[0] * p[3] + q[1] * p[2] - q[2] * p[1] + q[3] * p[0]};
    for (int j = 0; j < 4; ++j) {
        q[j] = r[j];
    }
}

/* A random chain: base 50..500 kg, links 0.5..50 kg, offsets up to 1.5 m, random fixed
 * rotations, random or coordinate (+-x, +-y, +-z) axes. */
static inline void tu_random_model(tu_rng *r, int n, int axes, msd_body *base, msd_link *links)
{
    memset(base, 0, sizeof(*base));
    tu_random_body(r, 50.0, 500.0, base);
    for (int k = 0; k < n; ++k) {
        msd_link *l = &links[k];
        memset(l, 0, sizeof(*l));
        tu_random_body(r, 0.5, 50.0, &l->body);
        for (int i = 0; i < 3; ++i) {
            l->b[i] = tu_uniform(r, -1.5, 1.5);
        }
        tu_random_quat(r, l->q);
        if (axes == TU_AXES_ALIGNED) {
            l->q[0] = 1.0;
            l->q[1] = l->q[2] = l->q[3] = 0.0;
            const int turns = (int)(tu_next(r) % 3);
            for (int t = 0; t < turns; ++t) {
                tu_quat_turn90(l->q, (int)(tu_next(r) % 3));
            }
        }
        const int coord = axes == TU_AXES_COORDINATE || axes == TU_AXES_ALIGNED ||
                          (axes == TU_AXES_MIXED && (k % 2) == 0);
        if (coord) {
            const int i = (int)(tu_next(r) % 3);
            l->axis[i] = (tu_next(r) & 1) ? 1.0 : -1.0;
        } else {
            double nrm = 0.0;
            for (int i = 0; i < 3; ++i) {
                l->axis[i] = tu_uniform(r, -1.0, 1.0);
                nrm += l->axis[i] * l->axis[i];
            }
            nrm = sqrt(nrm);
            for (int i = 0; i < 3; ++i) {
                l->axis[i] /= nrm;
            }
        }
    }
}

static inline void tu_random_rates(tu_rng *r, int n, double scale, msd_rates *v)
{
    memset(v, 0, sizeof(*v));
    for (int i = 0; i < 3; ++i) {
        v->v_base[i] = tu_uniform(r, -scale, scale);
        v->w_base[i] = tu_uniform(r, -scale, scale);
    }
    for (int k = 0; k < n; ++k) {
        v->thetadot[k] = tu_uniform(r, -scale, scale);
    }
}

/* A random model built and a random state set on it. */
static inline int tu_random_system(tu_rng *r, int n, int axes, double rate_scale, msd_model *m,
                                   msd_state *s)
{
    msd_body base;
    msd_link links[MSD_MAX_LINKS];
    tu_random_model(r, n, axes, &base, links);
    if (msd_model_build(m, &base, links, n) != MSD_OK) {
        return 0;
    }
    double pos[3], q[4], theta[MSD_MAX_LINKS];
    for (int i = 0; i < 3; ++i) {
        pos[i] = tu_uniform(r, -10.0, 10.0);
    }
    tu_random_quat(r, q);
    for (int k = 0; k < n; ++k) {
        theta[k] = tu_uniform(r, -3.0, 3.0);
    }
    msd_rates v;
    tu_random_rates(r, n, rate_scale, &v);
    return msd_state_set(m, pos, q, theta, &v, 0.0, s) == MSD_OK;
}

#endif /* MSD_TEST_MODELS_H */
