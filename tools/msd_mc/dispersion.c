/* dispersion.c - the msd-mc dispersion file, its counter-based generator and the sampled
 * models and scenarios (format and generator in dispersion.h). No heap; every loop is bounded
 * by the input length, a fixed capacity or MC_MAX_ATTEMPTS. */
#include "dispersion.h"

#include "line_tokens.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- the generator ---- */

uint64_t mc_mix64(uint64_t x)
{
    uint64_t z = x + UINT64_C(0x9E3779B97F4A7C15);
    z = (z ^ (z >> 30)) * UINT64_C(0xBF58476D1CE4E5B9);
    z = (z ^ (z >> 27)) * UINT64_C(0x94D049BB133111EB);
    return z ^ (z >> 31);
}

uint64_t mc_fnv1a(const char *s)
{
    uint64_t h = UINT64_C(0xCBF29CE484222325);
    for (; *s != '\0'; ++s) {
        h ^= (uint64_t)(unsigned char)*s;
        h *= UINT64_C(0x100000001B3);
    }
    return h;
}

uint64_t mc_word(uint64_t seed, uint64_t run, uint64_t id, uint64_t j)
{
    return mc_mix64(mc_mix64(mc_mix64(mc_mix64(seed) ^ run) ^ id) ^ j);
}

double mc_unit(uint64_t w)
{
    return ((double)(w >> 12) + 0.5) * 0x1p-52;
}

double mc_log(double x)
{
    /* x = (1 + f) 2^k with 1 + f in [sqrt(1/2), sqrt(2)); log(1 + f) = 2 atanh(s),
     * s = f / (2 + f), |s| <= 0.1716, written as f - (hfsq - s (hfsq + R)) with hfsq = f^2 / 2
     * and R = 2 s^2 / 3 + 2 s^4 / 5 + ... + 2 s^24 / 25 (fdlibm's arrangement; the next term is
     * below 2^-60 of the result) */
    int k = 0;
    double m = frexp(x, &k);
    if (m < 0.70710678118654752440) {
        m *= 2.0;
        k -= 1;
    }
    const double f = m - 1.0; /* exact */
    const double hfsq = 0.5 * f * f;
    const double s = f / (2.0 + f);
    const double z = s * s;
    static const double c[12] = {2.0 / 25.0, 2.0 / 23.0, 2.0 / 21.0, 2.0 / 19.0,
                                 2.0 / 17.0, 2.0 / 15.0, 2.0 / 13.0, 2.0 / 11.0,
                                 2.0 / 9.0,  2.0 / 7.0,  2.0 / 5.0,  2.0 / 3.0};
    double R = c[0];
    for (int i = 1; i < 12; ++i) {
        R = R * z + c[i];
    }
    R *= z;
    /* ln 2 split so that k * LN2_HI is exact (fdlibm's constants) */
    const double LN2_HI = 6.93147180369123816490e-01, LN2_LO = 1.90821492927058770002e-10;
    const double dk = (double)k;
    return dk * LN2_HI - ((hfsq - (s * (hfsq + R) + dk * LN2_LO)) - f);
}

/* ---- distributions ---- */

enum { TN_NORMAL = 0, TN_UNIFORM2 = 1, TN_UNIFORM1 = 2, TN_EXP = 3 };

const char *mc_dist_init(mc_dist *d)
{
    d->alpha = d->beta = d->lambda = 0.0;
    d->method = 0;
    d->mirror = 0;
    switch (d->kind) {
    case MC_UNIFORM:
        if (!isfinite(d->a) || !isfinite(d->b) || !(d->a < d->b)) {
            return "uniform needs finite LO < HI";
        }
        if (!isfinite(d->b - d->a)) {
            return "uniform: HI - LO is not finite (the draws would be)";
        }
        return NULL;
    case MC_NORMAL:
        if (!isfinite(d->a) || !isfinite(d->b) || !(d->b >= 0.0)) {
            return "normal needs a finite MEAN and SIGMA >= 0";
        }
        return NULL;
    case MC_TRUNCNORMAL:
        break;
    default:
        return "unknown distribution";
    }
    if (!isfinite(d->a) || !isfinite(d->b) || !(d->b > 0.0)) {
        return "truncnormal needs a finite MEAN and SIGMA > 0";
    }
    if (isnan(d->lo) || isnan(d->hi) || !(d->lo < d->hi) || d->lo == INFINITY ||
        d->hi == -INFINITY) {
        return "truncnormal needs LO < HI";
    }
    double al = (d->lo - d->a) / d->b, be = (d->hi - d->a) / d->b;
    if (!(al < be)) {
        return "truncnormal: the bounds are closer than SIGMA resolves";
    }
    if (be <= 0.0) { /* all on the left: sample the mirror image */
        const double t = al;
        al = -be;
        be = -t;
        d->mirror = 1;
    }
    d->alpha = al;
    d->beta = be;
    if (al < 0.0) { /* the interval holds the mean */
        d->method = be - al >= 2.50662827463100050242 ? TN_NORMAL : TN_UNIFORM2;
    } else if (isfinite(be) && (be - al) * (be + al) < 2.0) {
        d->method = TN_UNIFORM1;
    } else {
        d->method = TN_EXP;
        d->lambda = 0.5 * (al + sqrt(al * al + 4.0));
    }
    return NULL;
}

typedef struct stream {
    uint64_t seed, run, id, j;
} stream;

static double next_unit(stream *s)
{
    return mc_unit(mc_word(s->seed, s->run, s->id, s->j++));
}

/* A standard normal by Marsaglia's polar method (one of the pair is used); 0 after
 * MC_MAX_ATTEMPTS rejected pairs. */
static double std_normal(stream *s)
{
    for (int i = 0; i < MC_MAX_ATTEMPTS; ++i) {
        const double v1 = 2.0 * next_unit(s) - 1.0, v2 = 2.0 * next_unit(s) - 1.0;
        const double r = v1 * v1 + v2 * v2;
        if (r < 1.0 && r > 0.0) {
            return v1 * sqrt(-2.0 * mc_log(r) / r);
        }
    }
    return 0.0;
}

/* A standard normal restricted to [alpha, beta] (d's derived fields). */
static double std_truncnormal(const mc_dist *d, stream *s, int *ok)
{
    const double al = d->alpha, be = d->beta;
    *ok = 1;
    for (int i = 0; i < MC_MAX_ATTEMPTS; ++i) {
        double z;
        switch (d->method) {
        case TN_NORMAL:
            z = std_normal(s);
            if (z >= al && z <= be) {
                return z;
            }
            break;
        case TN_UNIFORM2:
            z = al + (be - al) * next_unit(s);
            if (mc_log(next_unit(s)) <= -0.5 * z * z) {
                return z;
            }
            break;
        case TN_UNIFORM1:
            z = al + (be - al) * next_unit(s);
            if (mc_log(next_unit(s)) <= 0.5 * (al - z) * (al + z)) {
                return z;
            }
            break;
        default: /* TN_EXP */
            z = al - mc_log(next_unit(s)) / d->lambda;
            if (z <= be) {
                const double dz = z - d->lambda;
                if (mc_log(next_unit(s)) <= -0.5 * dz * dz) {
                    return z;
                }
            }
            break;
        }
    }
    *ok = 0;
    return 0.0;
}

double mc_dist_sample(const mc_dist *d, uint64_t seed, uint64_t run, uint64_t id)
{
    stream s = {seed, run, id, 0};
    switch (d->kind) {
    case MC_UNIFORM: {
        const double x = d->a + (d->b - d->a) * next_unit(&s);
        return x > d->b ? d->b : x;
    }
    case MC_NORMAL:
        return d->a + d->b * std_normal(&s);
    default: {
        int ok = 0;
        const double z = std_truncnormal(d, &s, &ok);
        double x = ok ? d->a + d->b * (d->mirror ? -z : z) : d->a;
        /* round-off of the affine map must not leave the bounds */
        x = x < d->lo ? d->lo : x;
        return x > d->hi ? d->hi : x;
    }
    }
}

/* Every draw is in the range: uniform in [a, b]; a normal's standard draw has |z| < 12 (the
 * polar method's r >= 2^-103 gives |z| <= sqrt(-2 ln r) < 11.95); a truncated normal's z is in
 * [alpha, beta], within [-12, 12] for the normal proposal and below alpha + 37 for the
 * exponential one (-log u <= 53 ln 2 < 36.8, lambda >= 1), x then clipped to [lo, hi]; the
 * fall-back is the mean clipped. IEEE rounding is monotone, so the bounds computed with the
 * sampler's own operations hold. */
void mc_dist_range(const mc_dist *d, double *lo, double *hi)
{
    switch (d->kind) {
    case MC_UNIFORM:
        *lo = d->a;
        *hi = d->b;
        return;
    case MC_NORMAL:
        *lo = d->a + d->b * -12.0;
        *hi = d->a + d->b * 12.0;
        return;
    default: break;
    }
    double zl = d->alpha, zh = d->beta;
    if (d->method == TN_NORMAL) {
        zl = fmax(zl, -12.0);
        zh = fmin(zh, 12.0);
    } else if (d->method == TN_EXP) {
        zh = fmin(zh, d->alpha + 37.0);
    }
    double xl = d->mirror ? d->a + d->b * -zh : d->a + d->b * zl;
    double xh = d->mirror ? d->a + d->b * -zl : d->a + d->b * zh;
    xl = fmin(xl, d->a);
    xh = fmax(xh, d->a);
    *lo = xl < d->lo ? d->lo : xl > d->hi ? d->hi : xl;
    *hi = xh < d->lo ? d->lo : xh > d->hi ? d->hi : xh;
}

/* ---- inertia helpers ---- */

/* Eigen-decomposition of a symmetric 3x3 matrix by cyclic Jacobi rotations: A = V diag(p) V^T,
 * p ascending, the columns of V the principal axes. */
static void sym3_eigen(const double A_in[3][3], double p[3], double V[3][3])
{
    double A[3][3];
    memcpy(A, A_in, sizeof(A));
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            V[i][j] = i == j ? 1.0 : 0.0;
        }
    }
    static const int PQ[3][2] = {{0, 1}, {0, 2}, {1, 2}};
    for (int sweep = 0; sweep < 64; ++sweep) {
        const double off = A[0][1] * A[0][1] + A[0][2] * A[0][2] + A[1][2] * A[1][2];
        const double diag = A[0][0] * A[0][0] + A[1][1] * A[1][1] + A[2][2] * A[2][2];
        if (!(off > 1e-36 * diag)) {
            break;
        }
        for (int r = 0; r < 3; ++r) {
            const int P = PQ[r][0], Q = PQ[r][1];
            if (A[P][Q] == 0.0) {
                continue;
            }
            const double theta = (A[Q][Q] - A[P][P]) / (2.0 * A[P][Q]);
            const double t = fabs(theta) > 1e150
                                 ? 0.5 / theta
                                 : (theta >= 0.0 ? 1.0 : -1.0) / (fabs(theta) + sqrt(theta * theta + 1.0));
            const double c = 1.0 / sqrt(t * t + 1.0), s = t * c;
            for (int k = 0; k < 3; ++k) { /* A <- A J */
                const double akp = A[k][P], akq = A[k][Q];
                A[k][P] = c * akp - s * akq;
                A[k][Q] = s * akp + c * akq;
            }
            for (int k = 0; k < 3; ++k) { /* A <- J^T A */
                const double apk = A[P][k], aqk = A[Q][k];
                A[P][k] = c * apk - s * aqk;
                A[Q][k] = s * apk + c * aqk;
            }
            A[P][Q] = A[Q][P] = 0.0;
            for (int k = 0; k < 3; ++k) { /* V <- V J */
                const double vkp = V[k][P], vkq = V[k][Q];
                V[k][P] = c * vkp - s * vkq;
                V[k][Q] = s * vkp + c * vkq;
            }
        }
    }
    for (int i = 0; i < 3; ++i) {
        p[i] = A[i][i];
    }
    for (int i = 0; i < 2; ++i) { /* sort ascending, columns along */
        for (int j = 0; j < 2 - i; ++j) {
            if (p[j] > p[j + 1]) {
                const double t = p[j];
                p[j] = p[j + 1];
                p[j + 1] = t;
                for (int k = 0; k < 3; ++k) {
                    const double v = V[k][j];
                    V[k][j] = V[k][j + 1];
                    V[k][j + 1] = v;
                }
            }
        }
    }
}

/* I = V diag(p) V^T, computed on the upper triangle and mirrored (exactly symmetric). */
static void sym3_compose(double V[3][3], const double p[3], double I[3][3])
{
    for (int i = 0; i < 3; ++i) {
        for (int j = i; j < 3; ++j) {
            double s = 0.0;
            for (int k = 0; k < 3; ++k) {
                s += V[i][k] * p[k] * V[j][k];
            }
            I[i][j] = I[j][i] = s;
        }
    }
}

/* Rotation matrix of a rotation vector r (Rodrigues). */
static void rotation_of(const double r[3], double R[3][3])
{
    const double a = sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
    const double k[3] = {a > 0.0 ? r[0] / a : 0.0, a > 0.0 ? r[1] / a : 0.0,
                         a > 0.0 ? r[2] / a : 0.0};
    const double c = cos(a), s = sin(a), v = 1.0 - c;
    R[0][0] = c + k[0] * k[0] * v;
    R[0][1] = k[0] * k[1] * v - k[2] * s;
    R[0][2] = k[0] * k[2] * v + k[1] * s;
    R[1][0] = k[1] * k[0] * v + k[2] * s;
    R[1][1] = c + k[1] * k[1] * v;
    R[1][2] = k[1] * k[2] * v - k[0] * s;
    R[2][0] = k[2] * k[0] * v - k[1] * s;
    R[2][1] = k[2] * k[1] * v + k[0] * s;
    R[2][2] = c + k[2] * k[2] * v;
}

/* I <- R I R^T (upper triangle, mirrored). */
static void sym3_rotate(double R[3][3], double I[3][3])
{
    double T[3][3];
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            T[i][j] = R[i][0] * I[0][j] + R[i][1] * I[1][j] + R[i][2] * I[2][j];
        }
    }
    for (int i = 0; i < 3; ++i) {
        for (int j = i; j < 3; ++j) {
            I[i][j] = I[j][i] = T[i][0] * R[j][0] + T[i][1] * R[j][1] + T[i][2] * R[j][2];
        }
    }
}

/* ---- nominal values ---- */

void mc_control_nominal(const scenario *sc, int joint, double *wn, double *zeta, double *u_max,
                        double *rate_max, double *accel_max)
{
    const int jn = sc->natural_set[joint] ? joint : 0;
    const int jl = sc->limits_set[joint] ? joint : 0;
    *wn = sc->natural_set[jn] ? sc->wn[jn] : 0.0;
    *zeta = sc->natural_set[jn] ? sc->zeta[jn] : 0.0;
    *u_max = sc->limits_set[jl] ? sc->u_max[jl] : INFINITY;
    *rate_max = sc->limits_set[jl] ? sc->rate_max[jl] : INFINITY;
    *accel_max = sc->limits_set[jl] ? sc->accel_max[jl] : INFINITY;
}

static const msd_body *body_of(const msd_model *m, int b)
{
    return b == 0 ? &m->base : &m->link[b - 1].body;
}

static double nominal_of(const mc_param *p, const msd_model *m, const scenario *sc)
{
    const int i = p->index, c = p->comp;
    double wn, zeta, um, rm, am;
    switch (p->target) {
    case MC_T_MASS: return body_of(m, i)->mass;
    case MC_T_COM: return body_of(m, i)->com[c];
    case MC_T_INERTIA_SCALE: return 1.0;
    case MC_T_INERTIA_P: {
        double ev[3], V[3][3];
        sym3_eigen(body_of(m, i)->inertia, ev, V);
        return ev[c];
    }
    case MC_T_INERTIA_ROT: return 0.0;
    case MC_T_B: return m->link[i - 1].b[c];
    case MC_T_DAMPING: return m->link[i - 1].damper_c;
    case MC_T_SPRING_K: return m->link[i - 1].spring_k;
    case MC_T_SPRING_THETA0: return m->link[i - 1].spring_theta0;
    case MC_T_POSITION: return sc->position[c];
    case MC_T_VELOCITY: return sc->velocity[c];
    case MC_T_ANGVEL: return sc->angular_velocity[c];
    case MC_T_ATTITUDE: return 0.0;
    case MC_T_THETA: return sc->theta[i - 1];
    case MC_T_THETADOT: return sc->thetadot[i - 1];
    case MC_T_WN: case MC_T_ZETA: case MC_T_UMAX: case MC_T_RATEMAX: case MC_T_ACCELMAX:
        mc_control_nominal(sc, i, &wn, &zeta, &um, &rm, &am);
        return p->target == MC_T_WN     ? wn
               : p->target == MC_T_ZETA ? zeta
               : p->target == MC_T_UMAX ? um
               : p->target == MC_T_RATEMAX ? rm
                                           : am;
    case MC_T_POINT_T: return sc->point[i - 1].t;
    case MC_T_POINT_THETA: return sc->point[i - 1].theta[c - 1];
    case MC_T_LOAD_T0: return sc->load[i - 1].t0;
    case MC_T_LOAD_T1: return sc->load[i - 1].t1;
    case MC_T_LOAD_P: return sc->load[i - 1].point[c];
    case MC_T_ORBIT: {
        const double el[6] = {sc->orbit_a,    sc->orbit_e,   sc->orbit_i,
                              sc->orbit_node, sc->orbit_arg, sc->orbit_nu};
        return el[c];
    }
    case MC_T_WHEEL:
        return c == 0 ? sc->wheel_inertia[i - 1]
               : c == 1 ? sc->wheel_friction[i - 1]
                        : sc->wheel_speed[i - 1];
    case MC_T_EVENT: {
        const scenario_event *e = &sc->event[i - 1];
        switch (c) {
        case 0: return e->t;
        case 1: return e->props.mass;
        case 2: return e->rate;
        case 3: return e->duration;
        case 4: case 5: case 6: return e->v[c - 4];
        case 7: case 8: case 9: return e->w[c - 7];
        default: return sqrt(e->w[0] * e->w[0] + e->w[1] * e->w[1] + e->w[2] * e->w[2]);
        }
    }
    default: return sc->load[i - 1].vec[c]; /* MC_T_LOAD_V */
    }
}

static const char *const ORBIT_FIELD[6] = {"a", "e", "i", "node", "arg", "nu"};
static const char *const WHEEL_FIELD[3] = {"inertia", "friction", "speed"};
static const char *const EVENT_FIELD[11] = {"t",  "mass", "rate", "duration", "vx", "vy",
                                            "vz", "wx",   "wy",   "wz",       "w"};

/* Whether an event of kind has field f (EVENT_FIELD index). */
static int event_has(int kind, int f)
{
    if (f == 0) {
        return 1;
    }
    if (f == 1) {
        return kind != SCENARIO_MASS_CHANGE;
    }
    if (f == 2 || f == 3) {
        return kind == SCENARIO_MASS_CHANGE;
    }
    return kind == SCENARIO_CAPTURE;
}

/* ---- parsing ---- */

#define MAX_TOKENS 16

typedef struct ctx {
    const msd_model *model;
    const scenario *sc;
    mc_campaign *c;
    char *msg;
    size_t size;
    int line;
} ctx;

static msd_status fail(const ctx *x, msd_status s, const char *fmt, const char *a, const char *b)
{
    snprintf(x->msg, x->size, fmt, a, b);
    return s;
}

static int parse_number(const char *tok, int allow_inf, double *out)
{
    return scenario_number(tok, allow_inf, out);
}

/* v of a draw X (mc_sample_run's formula). */
static double value_of(int mode, double nominal, double X)
{
    return mode == MC_ADD ? nominal + X : mode == MC_REL ? nominal * (1.0 + X) : X;
}

/* Splits a name at '.' into at most 4 parts (in buf); returns the number of parts, 0 when
 * malformed (empty part, too many parts, too long). */
static int split_name(const char *name, char buf[128], char *part[4])
{
    const size_t len = strlen(name);
    if (len == 0 || len >= 128) {
        return 0;
    }
    memcpy(buf, name, len + 1);
    int np = 0;
    char *p = buf;
    for (;;) {
        if (np == 4) {
            return 0;
        }
        part[np++] = p;
        char *dot = strchr(p, '.');
        if (dot == NULL) {
            break;
        }
        *dot = '\0';
        p = dot + 1;
    }
    for (int i = 0; i < np; ++i) {
        if (part[i][0] == '\0') {
            return 0;
        }
    }
    return np;
}

/* An index: '*' -> [lo_star, hi] (empty when lo_star > hi), else an integer in [lo, hi]. */
static int parse_index(const char *tok, int lo, int lo_star, int hi, int *i0, int *i1)
{
    if (strcmp(tok, "*") == 0) {
        *i0 = lo_star;
        *i1 = hi;
        return 1;
    }
    char *end = NULL;
    const long v = strtol(tok, &end, 10);
    if (end == tok || *end != '\0' || v < lo || v > hi || tok[0] == '+' || tok[0] == '-') {
        return 0;
    }
    *i0 = *i1 = (int)v;
    return 1;
}

/* A component x, y, z or '*'. */
static int parse_xyz(const char *tok, int *c0, int *c1)
{
    if (strcmp(tok, "*") == 0) {
        *c0 = 0;
        *c1 = 2;
        return 1;
    }
    if (tok[1] == '\0' && tok[0] >= 'x' && tok[0] <= 'z') {
        *c0 = *c1 = tok[0] - 'x';
        return 1;
    }
    return 0;
}

/* The family of a parameter name's first part(s): target, what its index counts and how
 * components are named. */
typedef enum { IX_NONE, IX_BODY, IX_JOINT, IX_POINT, IX_LOAD, IX_WHEEL, IX_EVENT } index_kind;

typedef struct expansion {
    int target[3];   /* by component group (inertia, load) or [0] */
    int index_kind;
    int i0, i1, c0, c1;
    char prefix[24]; /* "mass", "control.wn", ... */
    int comp_style;  /* 0 none, 1 xyz, 2 inertia p, 3 inertia r, 4 scale, 5 joint (point),
                        6 't' (point), 7 t0/t1, 8 load p, 9 load xyz, 10 orbit element,
                        11 wheel field, 12 event field */
} expansion;

static msd_status index_error(const ctx *x, const char *name, int kind)
{
    char what[96];
    const int n = x->model->n;
    switch (kind) {
    case IX_BODY: snprintf(what, sizeof(what), "body must be 0..%d, a link name or *", n); break;
    case IX_JOINT: snprintf(what, sizeof(what), "joint must be 1..%d, a joint name or *", n); break;
    case IX_POINT:
        if (x->sc->points == 0) {
            snprintf(what, sizeof(what), "the scenario has no 'control point' line");
        } else {
            snprintf(what, sizeof(what), "control point must be 1..%d (the scenario's) or *",
                     x->sc->points);
        }
        break;
    case IX_WHEEL:
        if (x->sc->wheels == 0) {
            snprintf(what, sizeof(what), "the scenario has no 'wheel' line");
        } else {
            snprintf(what, sizeof(what), "wheel must be 1..%d (the scenario's) or *",
                     x->sc->wheels);
        }
        break;
    case IX_EVENT:
        if (x->sc->events == 0) {
            snprintf(what, sizeof(what), "the scenario has no capture, release or mass_change line");
        } else {
            snprintf(what, sizeof(what), "event must be 1..%d (the scenario's) or *",
                     x->sc->events);
        }
        break;
    default:
        if (x->sc->loads == 0) {
            snprintf(what, sizeof(what), "the scenario has no 'force' or 'couple' line");
        } else {
            snprintf(what, sizeof(what),
                     "load must be 1..%d (the scenario's force and couple lines) or *",
                     x->sc->loads);
        }
        break;
    }
    return fail(x, MSD_ERR_LINK_COUNT, "'%s': %s", name, what);
}

/* A body (joint = 0) or joint (joint = 1) of a parameter name: '*' (1..n), an index (no sign)
 * or a name of the model (scenario_lookup: link names for bodies, joint names for joints). */
static msd_status parse_member(const ctx *x, const char *name, const char *tok, int joint,
                               int *i0, int *i1)
{
    const int n = x->model->n;
    if (strcmp(tok, "*") == 0) {
        *i0 = 1;
        *i1 = n;
        return MSD_OK;
    }
    int other = 0;
    const int r = tok[0] == '+' || tok[0] == '-'
                      ? SCENARIO_BAD_INDEX
                      : scenario_lookup(x->model, n, joint, tok, i0, &other);
    if (r == SCENARIO_FOUND) {
        *i1 = *i0;
        return MSD_OK;
    }
    if (r == SCENARIO_BAD_INDEX) {
        return index_error(x, name, joint ? IX_JOINT : IX_BODY);
    }
    scenario_lookup_message(r, joint, name, tok, n, *i0, other, x->msg, x->size);
    return r == SCENARIO_NO_NAME ? MSD_ERR_MISSING : MSD_ERR_OPTION;
}

/* Resolves a parameter name (with wildcards) into an expansion. */
static msd_status resolve(const ctx *x, const char *name, expansion *e)
{
    char buf[128];
    char *part[4];
    const int np = split_name(name, buf, part);
    memset(e, 0, sizeof(*e));
    if (np == 0) {
        return fail(x, MSD_ERR_PARSE, "malformed parameter name '%.40s'", name, NULL);
    }
    const char *f = part[0];
    static const struct {
        const char *name;
        int target, index_kind, parts, comp_style;
    } simple[] = {
        {"mass", MC_T_MASS, IX_BODY, 2, 0},
        {"com", MC_T_COM, IX_BODY, 3, 1},
        {"b", MC_T_B, IX_JOINT, 3, 1},
        {"damping", MC_T_DAMPING, IX_JOINT, 2, 0},
        {"spring_k", MC_T_SPRING_K, IX_JOINT, 2, 0},
        {"spring_theta0", MC_T_SPRING_THETA0, IX_JOINT, 2, 0},
        {"position", MC_T_POSITION, IX_NONE, 2, 1},
        {"velocity", MC_T_VELOCITY, IX_NONE, 2, 1},
        {"angular_velocity", MC_T_ANGVEL, IX_NONE, 2, 1},
        {"attitude", MC_T_ATTITUDE, IX_NONE, 2, 1},
        {"theta", MC_T_THETA, IX_JOINT, 2, 0},
        {"thetadot", MC_T_THETADOT, IX_JOINT, 2, 0},
    };
    static const struct {
        const char *name;
        int target;
    } control[] = {{"wn", MC_T_WN},           {"zeta", MC_T_ZETA},
                   {"u_max", MC_T_UMAX},      {"rate_max", MC_T_RATEMAX},
                   {"accel_max", MC_T_ACCELMAX}};
    int at = 1; /* part holding the index */
    for (size_t i = 0; i < sizeof(simple) / sizeof(simple[0]); ++i) {
        if (strcmp(f, simple[i].name) == 0) {
            if (np != simple[i].parts) {
                return fail(x, MSD_ERR_PARSE, "'%s': expected %s", name,
                            simple[i].index_kind == IX_NONE ? "NAME.x|y|z"
                            : simple[i].comp_style ? "NAME.INDEX.x|y|z"
                                                   : "NAME.INDEX");
            }
            e->target[0] = simple[i].target;
            e->index_kind = simple[i].index_kind;
            e->comp_style = simple[i].comp_style;
            snprintf(e->prefix, sizeof(e->prefix), "%s", f);
            break;
        }
    }
    if (e->target[0] == 0) {
        if (strcmp(f, "inertia") == 0) {
            if (np != 3) {
                return fail(x, MSD_ERR_PARSE, "'%s': expected inertia.BODY.scale|p1|p2|p3|rx|ry|rz",
                            name, NULL);
            }
            e->index_kind = IX_BODY;
            snprintf(e->prefix, sizeof(e->prefix), "inertia");
            const char *c = part[2];
            if (strcmp(c, "scale") == 0) {
                e->target[0] = MC_T_INERTIA_SCALE;
                e->comp_style = 4;
            } else if (c[0] == 'p' && c[1] >= '1' && c[1] <= '3' && c[2] == '\0') {
                e->target[0] = MC_T_INERTIA_P;
                e->comp_style = 2;
                e->c0 = e->c1 = c[1] - '1';
            } else if (c[0] == 'r' && c[1] >= 'x' && c[1] <= 'z' && c[2] == '\0') {
                e->target[0] = MC_T_INERTIA_ROT;
                e->comp_style = 3;
                e->c0 = e->c1 = c[1] - 'x';
            } else {
                return fail(x, MSD_ERR_PARSE, "'%s': an inertia takes scale, p1, p2, p3, rx, ry or rz",
                            name, NULL);
            }
        } else if (strcmp(f, "control") == 0) {
            if (np != 3) {
                return fail(x, MSD_ERR_PARSE,
                            "'%s': expected control.wn|zeta|u_max|rate_max|accel_max.JOINT", name, NULL);
            }
            for (size_t i = 0; i < sizeof(control) / sizeof(control[0]); ++i) {
                if (strcmp(part[1], control[i].name) == 0) {
                    e->target[0] = control[i].target;
                }
            }
            if (e->target[0] == 0) {
                return fail(x, MSD_ERR_PARSE,
                            "'%s': expected control.wn|zeta|u_max|rate_max|accel_max.JOINT", name, NULL);
            }
            if (!x->sc->control) {
                return fail(x, MSD_ERR_MISSING, "'%s': the scenario has no joint controller", name,
                            NULL);
            }
            e->index_kind = IX_JOINT;
            snprintf(e->prefix, sizeof(e->prefix), "control.%s", part[1]);
            at = 2;
        } else if (strcmp(f, "point") == 0) {
            if (np != 3) {
                return fail(x, MSD_ERR_PARSE, "'%s': expected point.POINT.t or point.POINT.JOINT",
                            name, NULL);
            }
            e->index_kind = IX_POINT;
            snprintf(e->prefix, sizeof(e->prefix), "point");
            if (strcmp(part[2], "t") == 0) {
                e->target[0] = MC_T_POINT_T;
                e->comp_style = 6;
            } else {
                e->target[0] = MC_T_POINT_THETA;
                e->comp_style = 5;
                const msd_status st = parse_member(x, name, part[2], 1, &e->c0, &e->c1);
                if (st != MSD_OK) {
                    return st;
                }
                if (e->c0 > e->c1) {
                    return index_error(x, name, IX_JOINT);
                }
            }
        } else if (strcmp(f, "load") == 0) {
            if (np != 3) {
                return fail(x, MSD_ERR_PARSE, "'%s': expected load.LOAD.t0|t1|x|y|z|px|py|pz", name,
                            NULL);
            }
            e->index_kind = IX_LOAD;
            snprintf(e->prefix, sizeof(e->prefix), "load");
            const char *c = part[2];
            if (strcmp(c, "t0") == 0 || strcmp(c, "t1") == 0) {
                e->target[0] = c[1] == '0' ? MC_T_LOAD_T0 : MC_T_LOAD_T1;
                e->comp_style = 7;
            } else if (c[0] == 'p' && parse_xyz(c + 1, &e->c0, &e->c1)) {
                e->target[0] = MC_T_LOAD_P;
                e->comp_style = 8;
            } else if (parse_xyz(c, &e->c0, &e->c1)) {
                e->target[0] = MC_T_LOAD_V;
                e->comp_style = 9;
            } else {
                return fail(x, MSD_ERR_PARSE, "'%s': expected load.LOAD.t0|t1|x|y|z|px|py|pz", name,
                            NULL);
            }
        } else if (strcmp(f, "orbit") == 0) {
            if (np != 2) {
                return fail(x, MSD_ERR_PARSE, "'%s': expected orbit.a|e|i|node|arg|nu", name, NULL);
            }
            if (!x->sc->orbit) {
                return fail(x, MSD_ERR_MISSING, "'%s': the scenario has no 'orbit' line", name,
                            NULL);
            }
            e->c0 = -1;
            for (int k = 0; k < 6; ++k) {
                if (strcmp(part[1], ORBIT_FIELD[k]) == 0) {
                    e->c0 = e->c1 = k;
                }
            }
            if (e->c0 < 0) {
                return fail(x, MSD_ERR_PARSE, "'%s': expected orbit.a|e|i|node|arg|nu", name, NULL);
            }
            e->target[0] = MC_T_ORBIT;
            e->index_kind = IX_NONE;
            e->comp_style = 10;
            snprintf(e->prefix, sizeof(e->prefix), "orbit");
        } else if (strcmp(f, "wheel") == 0 || strcmp(f, "event") == 0) {
            const int wheel = f[0] == 'w';
            const char *const *fields = wheel ? WHEEL_FIELD : EVENT_FIELD;
            const int nf = wheel ? 3 : 11;
            const char *usage = wheel ? "'%s': expected wheel.WHEEL.inertia|friction|speed"
                                      : "'%s': expected event.EVENT.t|mass|rate|duration|vx|vy|vz|"
                                        "wx|wy|wz|w";
            if (np != 3) {
                return fail(x, MSD_ERR_PARSE, usage, name, NULL);
            }
            e->c0 = -1;
            for (int k = 0; k < nf; ++k) {
                if (strcmp(part[2], fields[k]) == 0) {
                    e->c0 = e->c1 = k;
                }
            }
            if (e->c0 < 0) {
                return fail(x, MSD_ERR_PARSE, usage, name, NULL);
            }
            e->target[0] = wheel ? MC_T_WHEEL : MC_T_EVENT;
            e->index_kind = wheel ? IX_WHEEL : IX_EVENT;
            e->comp_style = wheel ? 11 : 12;
            snprintf(e->prefix, sizeof(e->prefix), "%s", f);
        } else {
            return fail(x, MSD_ERR_PARSE, "unknown parameter '%.40s'", name, NULL);
        }
    }
    /* the index */
    switch (e->index_kind) {
    case IX_NONE: at = 0; e->i0 = e->i1 = 0; break;
    case IX_BODY:
    case IX_JOINT: {
        const msd_status st = parse_member(x, name, part[at], e->index_kind == IX_JOINT, &e->i0,
                                           &e->i1);
        if (st != MSD_OK) {
            return st;
        }
        break;
    }
    case IX_POINT:
        if (!parse_index(part[at], 1, 1, x->sc->points, &e->i0, &e->i1)) {
            return index_error(x, name, IX_POINT);
        }
        break;
    case IX_WHEEL:
        if (x->sc->wheels == 0 || !parse_index(part[at], 1, 1, x->sc->wheels, &e->i0, &e->i1)) {
            return index_error(x, name, IX_WHEEL);
        }
        break;
    case IX_EVENT:
        if (x->sc->events == 0 || !parse_index(part[at], 1, 1, x->sc->events, &e->i0, &e->i1)) {
            return index_error(x, name, IX_EVENT);
        }
        if (e->i0 == e->i1 && !event_has(x->sc->event[e->i0 - 1].kind, e->c0)) {
            static const char *const kinds[4] = {"", "capture", "release", "mass_change"};
            char what[64];
            snprintf(what, sizeof(what), "event %d is a %s", e->i0,
                     kinds[x->sc->event[e->i0 - 1].kind]);
            return fail(x, MSD_ERR_OPTION, "'%s': %s: it has no such value", name, what);
        }
        break;
    default:
        if (!parse_index(part[at], 1, 1, x->sc->loads, &e->i0, &e->i1)) {
            return index_error(x, name, IX_LOAD);
        }
        break;
    }
    if (e->comp_style == 1 && !parse_xyz(part[np - 1], &e->c0, &e->c1)) {
        return fail(x, MSD_ERR_PARSE, "'%s': the component must be x, y, z or *", name, NULL);
    }
    if (e->i0 > e->i1 || e->c0 > e->c1) {
        return fail(x, MSD_ERR_MISSING, "'%s' matches no parameter of this model and scenario",
                    name, NULL);
    }
    return MSD_OK;
}

static void expanded_name(const expansion *e, int i, int c, char *out, size_t size)
{
    const char xyz = (char)('x' + c);
    switch (e->comp_style) {
    case 0:
        snprintf(out, size, "%s.%d", e->prefix, i);
        break;
    case 1:
        if (e->index_kind == IX_NONE) {
            snprintf(out, size, "%s.%c", e->prefix, xyz);
        } else {
            snprintf(out, size, "%s.%d.%c", e->prefix, i, xyz);
        }
        break;
    case 2: snprintf(out, size, "%s.%d.p%d", e->prefix, i, c + 1); break;
    case 3: snprintf(out, size, "%s.%d.r%c", e->prefix, i, xyz); break;
    case 4: snprintf(out, size, "%s.%d.scale", e->prefix, i); break;
    case 5: snprintf(out, size, "%s.%d.%d", e->prefix, i, c); break;
    case 6: snprintf(out, size, "%s.%d.t", e->prefix, i); break;
    case 7: snprintf(out, size, "%s.%d.t%d", e->prefix, i, e->target[0] == MC_T_LOAD_T1); break;
    case 8: snprintf(out, size, "%s.%d.p%c", e->prefix, i, xyz); break;
    case 10: snprintf(out, size, "orbit.%s", ORBIT_FIELD[c]); break;
    case 11: snprintf(out, size, "wheel.%d.%s", i, WHEEL_FIELD[c]); break;
    case 12: snprintf(out, size, "event.%d.%s", i, EVENT_FIELD[c]); break;
    default: snprintf(out, size, "%s.%d.%c", e->prefix, i, xyz); break;
    }
}

static msd_status parse_dispersion(const ctx *x, char **tok, int nt)
{
    mc_campaign *c = x->c;
    if (nt < 3) {
        return fail(x, MSD_ERR_PARSE, "'%s': expected PARAMETER add|rel|set DISTRIBUTION ARGS",
                    tok[0], NULL);
    }
    int mode;
    if (strcmp(tok[1], "add") == 0) {
        mode = MC_ADD;
    } else if (strcmp(tok[1], "rel") == 0) {
        mode = MC_REL;
    } else if (strcmp(tok[1], "set") == 0) {
        mode = MC_SET;
    } else {
        return fail(x, MSD_ERR_PARSE, "'%s': the mode must be add, rel or set, got '%.20s'",
                    tok[0], tok[1]);
    }
    mc_dist d;
    memset(&d, 0, sizeof(d));
    int want;
    if (strcmp(tok[2], "uniform") == 0) {
        d.kind = MC_UNIFORM;
        want = 2;
    } else if (strcmp(tok[2], "normal") == 0) {
        d.kind = MC_NORMAL;
        want = 2;
    } else if (strcmp(tok[2], "truncnormal") == 0) {
        d.kind = MC_TRUNCNORMAL;
        want = 4;
    } else {
        return fail(x, MSD_ERR_PARSE,
                    "'%s': unknown distribution '%.20s' (uniform, normal, truncnormal)", tok[0],
                    tok[2]);
    }
    if (nt - 3 != want) {
        return fail(x, MSD_ERR_PARSE, "'%s': %s", tok[0],
                    d.kind == MC_UNIFORM  ? "uniform takes LO HI"
                    : d.kind == MC_NORMAL ? "normal takes MEAN SIGMA"
                                          : "truncnormal takes MEAN SIGMA LO HI");
    }
    double v[4];
    for (int i = 0; i < want; ++i) {
        if (!parse_number(tok[3 + i], d.kind == MC_TRUNCNORMAL && i >= 2, &v[i])) {
            return fail(x, MSD_ERR_PARSE, "'%s': malformed or non-finite number '%.30s'", tok[0],
                        tok[3 + i]);
        }
    }
    d.a = v[0];
    d.b = v[1];
    if (d.kind == MC_TRUNCNORMAL) {
        d.lo = v[2];
        d.hi = v[3];
    }
    const char *why = mc_dist_init(&d);
    if (why != NULL) {
        return fail(x, MSD_ERR_OPTION, "'%s': %s", tok[0], why);
    }
    expansion e;
    msd_status st = resolve(x, tok[0], &e);
    if (st != MSD_OK) {
        return st;
    }
    const int count_before = c->count;
    for (int i = e.i0; i <= e.i1; ++i) {
        for (int k = e.c0; k <= e.c1; ++k) {
            mc_param p;
            memset(&p, 0, sizeof(p));
            expanded_name(&e, i, k, p.name, sizeof(p.name));
            p.target = e.target[0];
            p.index = i;
            p.comp = k;
            p.mode = mode;
            p.dist = d;
            p.id = mc_fnv1a(p.name);
            p.line = x->line;
            if (p.target == MC_T_EVENT && !event_has(x->sc->event[i - 1].kind, k)) {
                continue; /* '*': only the events that have the field */
            }
            if (p.target == MC_T_LOAD_P && x->sc->load[i - 1].couple) {
                return fail(x, MSD_ERR_OPTION, "'%s': that load is a couple: it has no point",
                            p.name, NULL);
            }
            p.nominal = nominal_of(&p, x->model, x->sc);
            if (p.target == MC_T_EVENT && k == 10 && !(p.nominal > 0.0)) {
                return fail(x, MSD_ERR_OPTION,
                            "'%s': the capture's W is zero: it has no direction to keep (disperse "
                            "wx, wy, wz)", p.name, NULL);
            }
            if (mode != MC_SET && !isfinite(p.nominal)) {
                return fail(x, MSD_ERR_OPTION,
                            "'%s': the nominal value is infinite; only 'set' applies", p.name, NULL);
            }
            /* v is monotone in X: finite at both ends of X's range, finite for every draw */
            double xlo, xhi;
            mc_dist_range(&d, &xlo, &xhi);
            if (!isfinite(value_of(mode, p.nominal, xlo)) ||
                !isfinite(value_of(mode, p.nominal, xhi))) {
                return fail(x, MSD_ERR_NONFINITE,
                            "'%s': the sampled values can overflow (not finite): narrow the "
                            "distribution", p.name, NULL);
            }
            for (int j = 0; j < c->count; ++j) {
                if (strcmp(c->param[j].name, p.name) == 0) {
                    char at[32];
                    snprintf(at, sizeof(at), "%d", c->param[j].line);
                    return fail(x, MSD_ERR_OPTION, "'%s' is already dispersed at line %s", p.name,
                                at);
                }
            }
            if (c->count >= MC_MAX_PARAMS) {
                return fail(x, MSD_ERR_CAPACITY, "more than %s dispersed parameters", "512", NULL);
            }
            c->param[c->count++] = p;
        }
    }
    if (c->count == count_before) {
        return fail(x, MSD_ERR_MISSING, "'%s' matches no parameter of this model and scenario",
                    tok[0], NULL);
    }
    return MSD_OK;
}

static msd_status parse_line(const ctx *x, char **tok, int nt)
{
    mc_campaign *c = x->c;
    if (strcmp(tok[0], "seed") == 0) {
        if (nt != 2) {
            return fail(x, MSD_ERR_PARSE, "'seed' takes one unsigned 64-bit integer", NULL, NULL);
        }
        char *end = NULL;
        errno = 0;
        const unsigned long long v = strtoull(tok[1], &end, 0);
        if (end == tok[1] || *end != '\0' || tok[1][0] == '-' || tok[1][0] == '+' ||
            errno == ERANGE) {
            return fail(x, MSD_ERR_PARSE, "'seed' takes one unsigned 64-bit integer, got '%.30s'",
                        tok[1], NULL);
        }
        if (c->has_seed) {
            return fail(x, MSD_ERR_OPTION, "'seed' given twice", NULL, NULL);
        }
        c->seed = (uint64_t)v;
        c->has_seed = 1;
        return MSD_OK;
    }
    if (strcmp(tok[0], "runs") == 0) {
        char *end = NULL;
        const long long v = nt == 2 ? strtoll(tok[1], &end, 10) : 0;
        if (nt != 2 || end == tok[1] || *end != '\0' || v < 1 || v > MC_MAX_RUN) {
            return fail(x, MSD_ERR_PARSE, "'runs' takes one integer in 1..10^15", NULL, NULL);
        }
        c->runs = v;
        return MSD_OK;
    }
    return parse_dispersion(x, tok, nt);
}

msd_status mc_parse(const char *text, size_t len, const msd_model *model, const scenario *sc,
                    mc_campaign *c, int *line, char *msg, size_t size)
{
    if (text == NULL || model == NULL || sc == NULL || c == NULL || line == NULL ||
        msg == NULL || size == 0) {
        return MSD_ERR_NULL;
    }
    memset(c, 0, sizeof(*c));
    ctx x = {model, sc, c, msg, size, 0};
    msg[0] = '\0';
    tool_line_reader r = {text, len, MAX_TOKENS, "words", 0, 0};
    while (r.pos < r.len) { /* each call reads at least one line */
        char buf[TOOL_LINE_MAX];
        char *tok[MAX_TOKENS];
        int nt = 0;
        msd_status st = tool_line_next(&r, buf, tok, &nt, msg, size);
        x.line = r.line;
        if (st == MSD_OK && nt > 0) {
            st = parse_line(&x, tok, nt);
        }
        if (st != MSD_OK) {
            *line = x.line;
            return st;
        }
    }
    if (!c->has_seed) {
        *line = x.line > 0 ? x.line : 1;
        return fail(&x, MSD_ERR_MISSING, "no 'seed S' line: a campaign needs its seed", NULL, NULL);
    }
    return MSD_OK;
}

/* ---- sampling and applying ---- */

void mc_sample_run(const mc_campaign *c, uint64_t run, double *values)
{
    for (int i = 0; i < c->count; ++i) {
        const mc_param *p = &c->param[i];
        const double X = mc_dist_sample(&p->dist, c->seed, run, p->id);
        values[i] = value_of(p->mode, p->nominal, X);
    }
}

void mc_apply(const mc_campaign *c, const double *values, const msd_model *nominal,
              const scenario *sc_nominal, msd_body *base, msd_link *links, scenario *sc)
{
    const int n = nominal->n;
    *base = nominal->base;
    for (int k = 0; k < n; ++k) {
        links[k] = nominal->link[k];
    }
    *sc = *sc_nominal;
    /* per-body inertia operations, gathered first and applied in a fixed order */
    int has_p[MSD_MAX_LINKS + 1] = {0}, has_r[MSD_MAX_LINKS + 1] = {0};
    int has_s[MSD_MAX_LINKS + 1] = {0};
    double pm[MSD_MAX_LINKS + 1][3], rv[MSD_MAX_LINKS + 1][3], sf[MSD_MAX_LINKS + 1];
    double V[MSD_MAX_LINKS + 1][3][3], pm0[MSD_MAX_LINKS + 1][3];
    memset(pm, 0, sizeof(pm));
    memset(pm0, 0, sizeof(pm0));
    memset(rv, 0, sizeof(rv));
    memset(V, 0, sizeof(V));
    for (int b = 0; b <= MSD_MAX_LINKS; ++b) {
        sf[b] = 1.0;
    }
    double att[3] = {0.0, 0.0, 0.0};
    double w_rate[SCENARIO_MAX_EVENTS];
    int has_w_rate[SCENARIO_MAX_EVENTS] = {0};
    for (int i = 0; i < c->count; ++i) {
        const mc_param *p = &c->param[i];
        const int b = p->index;
        if (p->target == MC_T_INERTIA_P && !has_p[b]) {
            sym3_eigen(body_of(nominal, b)->inertia, pm[b], V[b]);
            memcpy(pm0[b], pm[b], sizeof(pm0[b]));
            has_p[b] = 1;
        }
        /* per-joint controller values: the joint gets its own entries (the effective ones) */
        if (p->target >= MC_T_WN && p->target <= MC_T_ACCELMAX) {
            double wn, zeta, um, rm, am;
            mc_control_nominal(sc_nominal, b, &wn, &zeta, &um, &rm, &am);
            if ((p->target == MC_T_WN || p->target == MC_T_ZETA) && !sc->natural_set[b]) {
                sc->natural_set[b] = 1;
                sc->wn[b] = wn;
                sc->zeta[b] = zeta;
            }
            if (p->target >= MC_T_UMAX && !sc->limits_set[b]) {
                sc->limits_set[b] = 1;
                sc->u_max[b] = um;
                sc->rate_max[b] = rm;
                sc->accel_max[b] = am;
            }
        }
    }
    for (int i = 0; i < c->count; ++i) {
        const mc_param *p = &c->param[i];
        const double v = values[i];
        const int b = p->index, k = p->comp;
        msd_body *body = b == 0 ? base : &links[b > 0 ? b - 1 : 0].body;
        switch (p->target) {
        case MC_T_MASS: body->mass = v; break;
        case MC_T_COM: body->com[k] = v; break;
        case MC_T_INERTIA_SCALE: sf[b] = v; has_s[b] = 1; break;
        case MC_T_INERTIA_P: pm[b][k] = v; break;
        case MC_T_INERTIA_ROT: rv[b][k] = v; has_r[b] = 1; break;
        case MC_T_B: links[b - 1].b[k] = v; break;
        case MC_T_DAMPING: links[b - 1].damper_c = v; break;
        case MC_T_SPRING_K: links[b - 1].spring_k = v; break;
        case MC_T_SPRING_THETA0: links[b - 1].spring_theta0 = v; break;
        case MC_T_POSITION: sc->position[k] = v; break;
        case MC_T_VELOCITY: sc->velocity[k] = v; break;
        case MC_T_ANGVEL: sc->angular_velocity[k] = v; break;
        case MC_T_ATTITUDE: att[k] = v; break;
        case MC_T_THETA: sc->theta[b - 1] = v; break;
        case MC_T_THETADOT: sc->thetadot[b - 1] = v; break;
        case MC_T_WN: sc->wn[b] = v; break;
        case MC_T_ZETA: sc->zeta[b] = v; break;
        case MC_T_UMAX: sc->u_max[b] = v; break;
        case MC_T_RATEMAX: sc->rate_max[b] = v; break;
        case MC_T_ACCELMAX: sc->accel_max[b] = v; break;
        case MC_T_POINT_T: sc->point[b - 1].t = v; break;
        case MC_T_POINT_THETA: sc->point[b - 1].theta[k - 1] = v; break;
        case MC_T_LOAD_T0: sc->load[b - 1].t0 = v; break;
        case MC_T_LOAD_T1: sc->load[b - 1].t1 = v; break;
        case MC_T_LOAD_P: sc->load[b - 1].point[k] = v; break;
        case MC_T_ORBIT: {
            double *el[6] = {&sc->orbit_a,    &sc->orbit_e,   &sc->orbit_i,
                             &sc->orbit_node, &sc->orbit_arg, &sc->orbit_nu};
            *el[k] = v;
            break;
        }
        case MC_T_WHEEL:
            if (k == 0) {
                sc->wheel_inertia[b - 1] = v;
            } else if (k == 1) {
                sc->wheel_friction[b - 1] = v;
            } else {
                sc->wheel_speed[b - 1] = v;
            }
            break;
        case MC_T_EVENT: {
            scenario_event *e = &sc->event[b - 1];
            switch (k) {
            case 0: e->t = v; break;
            case 1: e->props.mass = v; break;
            case 2: e->rate = v; break;
            case 3: e->duration = v; break;
            case 4: case 5: case 6: e->v[k - 4] = v; break;
            case 7: case 8: case 9: e->w[k - 7] = v; break;
            default: w_rate[b - 1] = v; has_w_rate[b - 1] = 1; break;
            }
            break;
        }
        default: sc->load[b - 1].vec[k] = v; break; /* MC_T_LOAD_V */
        }
    }
    /* tumble rates: W scaled to the sampled |W| (after its components) */
    for (int e = 0; e < sc->events; ++e) {
        if (has_w_rate[e]) {
            double *w = sc->event[e].w;
            const double wn = sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
            for (int k = 0; k < 3; ++k) {
                w[k] = wn > 0.0 ? w[k] * (w_rate[e] / wn) : 0.0;
            }
        }
    }
    for (int b = 0; b <= n; ++b) {
        msd_body *body = b == 0 ? base : &links[b > 0 ? b - 1 : 0].body;
        if (has_p[b] && (pm[b][0] != pm0[b][0] || pm[b][1] != pm0[b][1] || pm[b][2] != pm0[b][2])) {
            sym3_compose(V[b], pm[b], body->inertia); /* (unchanged moments: the inertia as is) */
        }
        if (has_r[b] && (rv[b][0] != 0.0 || rv[b][1] != 0.0 || rv[b][2] != 0.0)) {
            double R[3][3];
            rotation_of(rv[b], R);
            sym3_rotate(R, body->inertia);
        }
        if (has_s[b]) {
            for (int i = 0; i < 3; ++i) {
                for (int j = 0; j < 3; ++j) {
                    body->inertia[i][j] *= sf[b];
                }
            }
        }
    }
    if (att[0] != 0.0 || att[1] != 0.0 || att[2] != 0.0) {
        const double a = sqrt(att[0] * att[0] + att[1] * att[1] + att[2] * att[2]);
        const double s = sin(0.5 * a) / a;
        const double r[4] = {cos(0.5 * a), s * att[0], s * att[1], s * att[2]};
        const double *q = sc_nominal->attitude;
        sc->attitude[0] = q[0] * r[0] - q[1] * r[1] - q[2] * r[2] - q[3] * r[3];
        sc->attitude[1] = q[0] * r[1] + q[1] * r[0] + q[2] * r[3] - q[3] * r[2];
        sc->attitude[2] = q[0] * r[2] - q[1] * r[3] + q[2] * r[0] + q[3] * r[1];
        sc->attitude[3] = q[0] * r[3] + q[1] * r[2] - q[2] * r[1] + q[3] * r[0];
    }
}
