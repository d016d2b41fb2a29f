/* chain_bits.c - the exact bits the library computes for serial-chain models, one line per case:
 * "<case> <FNV-1a 64 hash>". The hash runs over the IEEE bits of every double the case's calls
 * produce (memcpy to uint64, its 8 bytes from the least significant), every status they return
 * and every integer result (step info, sizes), in call order; a call that fails changes the
 * hash. The record of the code before the generalisation to trees is tests/regress/chain_bits.txt
 * (ctest chain_results_match_recorded_bits; how to regenerate it: tests/regress/README.md).
 *
 * Public API only. The random models are made by a frozen copy of models/test_models.h's
 * generator (below, cb_*), so that the record depends on the library alone: a change of the
 * shared test fixtures cannot change it. CHAIN_BITS_MODELS_DIR (compile definition) is the
 * models/ folder of the source tree, for the URDF cases. Set CHAIN_BITS_VERBOSE=1 in the
 * environment to list on stderr every call that did not return MSD_OK. */
#include "msd.h"
#include "msd_control.h"
#include "msd_gravity.h"
#include "msd_robotics.h"
#include "msd_urdf.h"

#include "four_body_model.h"
#include "nutation_damper_model.h"

#include <inttypes.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifndef CHAIN_BITS_MODELS_DIR
#error "CHAIN_BITS_MODELS_DIR must be defined (the models/ folder of the source tree)"
#endif

/* ---- the hash of one case ---- */

static uint64_t g_hash;
static char g_case[96];
static int g_verbose;
static int g_not_ok; /* calls of the whole run that did not return MSD_OK */

static void hash_u64(uint64_t u)
{
    for (int i = 0; i < 8; ++i) {
        g_hash ^= (uint64_t)((u >> (8 * i)) & 0xffu);
        g_hash *= 0x100000001b3ull;
    }
}

static void hd(const double *x, int count)
{
    for (int i = 0; i < count; ++i) {
        uint64_t u;
        memcpy(&u, &x[i], sizeof(u));
        hash_u64(u);
    }
}

static void hi(long long v) { hash_u64((uint64_t)v); }

/* a status, hashed; returns it */
static msd_status hs_(msd_status s, const char *what)
{
    hi(1000 + (long long)s);
    if (s != MSD_OK) {
        ++g_not_ok;
        if (g_verbose) {
            fprintf(stderr, "chain_bits: %s: %s: %s\n", g_case, what, msd_status_name(s));
        }
    }
    return s;
}
#define hs(call) hs_((call), #call)

static void case_begin(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(g_case, sizeof(g_case), fmt, ap);
    va_end(ap);
    g_hash = 0xcbf29ce484222325ull;
}

static void case_end(void) { printf("%s %016" PRIx64 "\n", g_case, g_hash); }

/* ---- hashing the library's structs (the entries in use only) ---- */

static void h_state(const msd_state *s, int n, int nw)
{
    hd(&s->t, 1);
    hi((long long)s->form);
    hd(s->P0, 3);
    hd(s->H0, 3);
    hd(s->Ha, n);
    hd(s->r_inertial, 3);
    hd(s->q_base, 4);
    hd(s->theta, n);
    hd(s->hw, nw);
}

static void h_rates(const msd_rates *v, int n, int nw)
{
    hd(v->v_base, 3);
    hd(v->w_base, 3);
    hd(v->thetadot, n);
    hd(v->wheel_rate, nw);
}

static void h_loads(const msd_loads *l, int n, int nw)
{
    for (int k = 0; k <= n; ++k) {
        hd(l->force[k], 3);
        hd(l->moment[k], 3);
    }
    hd(l->accel_inertial, 3);
    hd(l->u_wheel, nw);
    hd(l->u, n);
}

static void h_body(const msd_body *b)
{
    hd(&b->mass, 1);
    hd(b->com, 3);
    hd(&b->inertia[0][0], 9);
}

/* the model fields msd.h lists under READING A MODEL */
static void h_model(const msd_model *m)
{
    hi(m->n);
    h_body(&m->base);
    for (int k = 0; k < m->n; ++k) {
        const msd_link *l = &m->link[k];
        h_body(&l->body);
        hd(l->b, 3);
        hd(l->q, 4);
        hd(l->axis, 3);
        hd(&l->spring_k, 1);
        hd(&l->spring_theta0, 1);
        hd(&l->damper_c, 1);
    }
    hi((long long)m->rates_method);
    hi((long long)m->form);
    hi(m->n_wheels);
    for (int i = 0; i < m->n_wheels; ++i) {
        hd(m->wheel_axis[i], 3);
        hd(&m->wheel_inertia[i], 1);
        hd(&m->wheel_friction[i], 1);
    }
    const double mass = msd_model_mass(m);
    hd(&mass, 1);
}

static void h_info(const msd_step_info *in)
{
    hi(in->evaluations);
    hi(in->substeps);
    hi(in->rejected);
    hi(in->cap_hit);
    hd(&in->err_norm, 1);
    hd(&in->err_max, 1);
}

/* ---- the frozen generator (a copy of models/test_models.h as of this record) ---- */

typedef struct cb_rng {
    uint64_t s;
} cb_rng;

static uint64_t cb_next(cb_rng *r)
{
    uint64_t z = (r->s += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

static double cb_uniform(cb_rng *r, double lo, double hi_)
{
    return lo + (hi_ - lo) * ((double)(cb_next(r) >> 11) * 0x1.0p-53);
}

static void cb_random_quat(cb_rng *r, double q[4])
{
    double n = 0.0;
    do {
        n = 0.0;
        for (int i = 0; i < 4; ++i) {
            q[i] = cb_uniform(r, -1.0, 1.0);
            n += q[i] * q[i];
        }
    } while (n < 0.01 || n > 1.0);
    n = sqrt(n);
    for (int i = 0; i < 4; ++i) {
        q[i] /= n;
    }
}

static void cb_quat_matrix(const double q[4], double R[3][3])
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

static void cb_random_inertia(cb_rng *r, double mass, double I[3][3])
{
    const double a = cb_uniform(r, 0.2, 1.0), b = cb_uniform(r, 0.2, 1.0),
                 c = cb_uniform(r, 0.2, 1.0);
    const double p[3] = {mass * (b * b + c * c) / 3.0, mass * (a * a + c * c) / 3.0,
                         mass * (a * a + b * b) / 3.0};
    double q[4], R[3][3];
    cb_random_quat(r, q);
    cb_quat_matrix(q, R);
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

static void cb_random_body(cb_rng *r, double mlo, double mhi, msd_body *b)
{
    b->mass = cb_uniform(r, mlo, mhi);
    for (int i = 0; i < 3; ++i) {
        b->com[i] = cb_uniform(r, -0.8, 0.8);
    }
    cb_random_inertia(r, b->mass, b->inertia);
}

enum { AXES_RANDOM = 0, AXES_COORDINATE = 1, AXES_MIXED = 2, AXES_ALIGNED = 3 };

static void cb_quat_turn90(double q[4], int i)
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

/* base 50..500 kg, links 0.5..50 kg, offsets up to 1.5 m, random fixed rotations; axes as
 * AXES_*; every third joint with a spring and every fourth with a damper */
static void cb_random_model(cb_rng *r, int n, int axes, msd_body *base, msd_link *links)
{
    memset(base, 0, sizeof(*base));
    cb_random_body(r, 50.0, 500.0, base);
    for (int k = 0; k < n; ++k) {
        msd_link *l = &links[k];
        memset(l, 0, sizeof(*l));
        cb_random_body(r, 0.5, 50.0, &l->body);
        for (int i = 0; i < 3; ++i) {
            l->b[i] = cb_uniform(r, -1.5, 1.5);
        }
        cb_random_quat(r, l->q);
        if (axes == AXES_ALIGNED) {
            l->q[0] = 1.0;
            l->q[1] = l->q[2] = l->q[3] = 0.0;
            const int turns = (int)(cb_next(r) % 3);
            for (int t = 0; t < turns; ++t) {
                cb_quat_turn90(l->q, (int)(cb_next(r) % 3));
            }
        }
        const int coord = axes == AXES_COORDINATE || axes == AXES_ALIGNED ||
                          (axes == AXES_MIXED && (k % 2) == 0);
        if (coord) {
            const int i = (int)(cb_next(r) % 3);
            l->axis[i] = (cb_next(r) & 1) ? 1.0 : -1.0;
        } else {
            double nrm = 0.0;
            for (int i = 0; i < 3; ++i) {
                l->axis[i] = cb_uniform(r, -1.0, 1.0);
                nrm += l->axis[i] * l->axis[i];
            }
            nrm = sqrt(nrm);
            for (int i = 0; i < 3; ++i) {
                l->axis[i] /= nrm;
            }
        }
        if (k % 3 == 2) {
            l->spring_k = cb_uniform(r, 0.5, 5.0);
            l->spring_theta0 = cb_uniform(r, -0.5, 0.5);
        }
        if (k % 4 == 3) {
            l->damper_c = cb_uniform(r, 0.05, 0.5);
        }
    }
}

static void cb_random_rates(cb_rng *r, int n, double scale, msd_rates *v)
{
    memset(v, 0, sizeof(*v));
    for (int i = 0; i < 3; ++i) {
        v->v_base[i] = cb_uniform(r, -scale, scale);
        v->w_base[i] = cb_uniform(r, -scale, scale);
    }
    for (int k = 0; k < n; ++k) {
        v->thetadot[k] = cb_uniform(r, -scale, scale);
    }
}

/* ---- a deterministic user load callback ---- */

static int user_cb(const msd_model *m, const msd_state *s, const msd_rates *v, const double *Ja,
                   msd_loads *l, void *user)
{
    const double gain = *(const double *)user;
    for (int k = 0; k < m->n; ++k) {
        l->u[k] += -gain * s->theta[k] - 0.1 * v->thetadot[k];
        if (Ja != NULL) {
            l->u[k] -= 0.01 * Ja[k] * v->thetadot[k]; /* damping scaled by J^a */
        }
    }
    l->force[0][0] += 0.05 * s->t;
    l->force[0][1] += -0.02 * v->v_base[2];
    l->moment[0][2] += 0.01 * v->w_base[0];
    if (m->n > 0) {
        l->moment[m->n][0] += 0.003 * s->theta[m->n - 1];
    }
    return 0;
}

static double g_gain = 0.3;

/* ---- one random chain and its variants ---- */

static msd_model g_m, g_m2;
static msd_state g_s;
static msd_work g_w;
static msd_control g_ctrl;
static msd_urdf_parser g_parser;
static double g_A[MSD_LIN_MAX_X * MSD_LIN_MAX_X], g_B[MSD_LIN_MAX_X * MSD_LIN_MAX_U];
static double g_mat[MSD_MAX_DOF * MSD_MAX_DOF], g_mat2[MSD_MAX_DOF * MSD_MAX_DOF];
static msd_second_order g_so;

static const char *const axes_name[4] = {"random", "coord", "mixed", "aligned"};

typedef struct variant {
    int n, axes;
    msd_rates_method method;
    msd_form form;
    int wheels;     /* 0, or 2 wheels (one with friction) and wheel torques */
    int convert;    /* ORBIT: 0 set by msd_model_set_form before msd_state_set, 1 by
                       msd_state_convert of the PAPER state */
} variant;

static double g_theta0[MSD_MAX_LINKS], g_pos0[3], g_q0[4];
static msd_rates g_v0;

/* builds the variant's model in g_m and its state in g_s; the loads (constant; and with the
 * callback) in *lc and *lb; returns 0 when the build failed (hashed) */
static int build_variant(const variant *vr, msd_loads *lc, msd_loads *lb)
{
    const int n = vr->n;
    cb_rng r = {(uint64_t)(90001 + 131 * n + 17 * vr->axes)};
    msd_body base;
    msd_link links[MSD_MAX_LINKS];
    cb_random_model(&r, n, vr->axes, &base, links);
    if (hs(msd_model_build(&g_m, &base, links, n)) != MSD_OK) {
        return 0;
    }
    hs(msd_model_set_rates_method(&g_m, vr->method));
    if (vr->wheels) {
        const double a1[3] = {1.0, 0.0, 0.0}, a2[3] = {0.3, -0.5, 0.8};
        hs(msd_model_add_wheel(&g_m, a1, 0.05, 0.01));
        hs(msd_model_add_wheel(&g_m, a2, 0.08, 0.0));
    }
    if (vr->form == MSD_FORM_ORBIT && !vr->convert) {
        hs(msd_model_set_form(&g_m, MSD_FORM_ORBIT));
    }
    for (int i = 0; i < 3; ++i) {
        g_pos0[i] = cb_uniform(&r, -10.0, 10.0);
    }
    cb_random_quat(&r, g_q0);
    for (int k = 0; k < n; ++k) {
        g_theta0[k] = cb_uniform(&r, -3.0, 3.0);
    }
    cb_random_rates(&r, n, 0.5, &g_v0);
    if (vr->wheels) {
        g_v0.wheel_rate[0] = 10.0;
        g_v0.wheel_rate[1] = -5.0;
    }
    if (hs(msd_state_set(&g_m, g_pos0, g_q0, g_theta0, &g_v0, 0.0, &g_s)) != MSD_OK) {
        return 0;
    }
    if (vr->form == MSD_FORM_ORBIT && vr->convert) {
        hs(msd_state_convert(&g_m, &g_s, MSD_FORM_ORBIT));
    }
    msd_loads_zero(lc);
    for (int k = 0; k < n; ++k) {
        lc->u[k] = cb_uniform(&r, -1.0, 1.0);
    }
    const double p0[3] = {0.4, -0.2, 0.3}, f0[3] = {2.0, -1.0, 0.5};
    const double pt[3] = {0.1, 0.2, -0.3}, ft[3] = {1.0, -1.0, 0.5};
    const double c[3] = {0.05, -0.1, 0.2};
    hs(msd_loads_add_force(lc, &g_m, 0, p0, f0));
    hs(msd_loads_add_force(lc, &g_m, n, pt, ft));
    hs(msd_loads_add_couple(lc, &g_m, n / 2, c));
    lc->accel_inertial[0] = 1e-3;
    lc->accel_inertial[1] = -2e-3;
    lc->accel_inertial[2] = 5e-4;
    if (vr->wheels) {
        lc->u_wheel[0] = 0.02;
        lc->u_wheel[1] = -0.01;
    }
    *lb = *lc;
    lb->callback = user_cb;
    lb->user = &g_gain;
    return 1;
}

static void variant_name(const variant *vr, const char *part)
{
    case_begin("chain.n%02d.%s.%s.%s%s.w%d.%s", vr->n, axes_name[vr->axes],
               vr->method == MSD_RATES_CHOLESKY ? "chol" : "artic",
               vr->form == MSD_FORM_ORBIT ? "orbit" : "paper",
               vr->form == MSD_FORM_ORBIT ? (vr->convert ? "conv" : "set") : "",
               vr->wheels ? 2 : 0, part);
}

static void run_variant(const variant *vr)
{
    static msd_loads lc, lb;
    const int n = vr->n, nw = vr->wheels ? 2 : 0;
    msd_state d;

    /* state set, rates, diagnostics */
    variant_name(vr, "state");
    if (!build_variant(vr, &lc, &lb)) {
        case_end();
        return;
    }
    h_model(&g_m);
    h_state(&g_s, n, nw);
    {
        msd_rates v;
        double e, p[3], h[3], rc[3], vc[3], ja[MSD_MAX_LINKS], r0[3];
        if (hs(msd_rates_get(&g_m, &g_s, &g_w, &v)) == MSD_OK) {
            h_rates(&v, n, nw);
        }
        if (hs(msd_rates_get(&g_m, &g_s, NULL, &v)) == MSD_OK) {
            h_rates(&v, n, nw);
        }
        if (hs(msd_kinetic_energy(&g_m, &g_s, &g_w, &e)) == MSD_OK) {
            hd(&e, 1);
        }
        if (hs(msd_momentum_inertial(&g_m, &g_s, p, h)) == MSD_OK) {
            hd(p, 3);
            hd(h, 3);
        }
        if (hs(msd_center_of_mass(&g_m, &g_s, &g_w, rc, vc)) == MSD_OK) {
            hd(rc, 3);
            hd(vc, 3);
        }
        if (hs(msd_axial_inertias(&g_m, &g_s, &g_w, ja)) == MSD_OK) {
            hd(ja, n);
        }
        if (hs(msd_mass_matrix(&g_m, &g_s, &g_w, g_mat)) == MSD_OK) {
            hd(g_mat, (6 + n) * (6 + n));
        }
        if (hs(msd_base_position(&g_m, &g_s, &g_w, r0)) == MSD_OK) {
            hd(r0, 3);
        }
        if (hs(msd_base_position(&g_m, &g_s, NULL, r0)) == MSD_OK) {
            hd(r0, 3);
        }
        for (int k = 1; k <= n; ++k) {
            double A[3][3];
            if (hs(msd_joint_rotation(&g_m, k, g_theta0[k - 1], A)) == MSD_OK) {
                hd(&A[0][0], 9);
            }
        }
        /* both conversions, round trip */
        msd_state c = g_s;
        const msd_form other = g_s.form == MSD_FORM_PAPER ? MSD_FORM_ORBIT : MSD_FORM_PAPER;
        if (hs(msd_state_convert(&g_m, &c, other)) == MSD_OK) {
            h_state(&c, n, nw);
        }
        if (hs(msd_state_convert(&g_m, &c, g_s.form)) == MSD_OK) {
            h_state(&c, n, nw);
        }
    }
    case_end();

    /* derivatives, and what the workspace holds of them */
    variant_name(vr, "deriv");
    build_variant(vr, &lc, &lb);
    if (hs(msd_derivatives(&g_m, &g_s, NULL, &g_w, &d)) == MSD_OK) {
        h_state(&d, n, nw);
    }
    if (hs(msd_derivatives(&g_m, &g_s, &lc, &g_w, &d)) == MSD_OK) {
        h_state(&d, n, nw);
    }
    if (hs(msd_derivatives(&g_m, &g_s, &lb, &g_w, &d)) == MSD_OK) {
        h_state(&d, n, nw);
    }
    {
        msd_rates v;
        msd_loads l;
        double ja[MSD_MAX_LINKS], wl[3], vl[3];
        if (hs(msd_work_rates(&g_m, &g_w, &v)) == MSD_OK) {
            h_rates(&v, n, nw);
        }
        if (hs(msd_work_axial_inertias(&g_m, &g_w, ja)) == MSD_OK) {
            hd(ja, n);
        }
        for (int k = 0; k <= n; ++k) {
            if (hs(msd_work_body_velocity(&g_m, &g_w, k, wl, vl)) == MSD_OK) {
                hd(wl, 3);
                hd(vl, 3);
            }
        }
        if (hs(msd_work_loads(&g_m, &g_w, &l)) == MSD_OK) {
            h_loads(&l, n, nw);
        }
    }
    case_end();

    /* RK4: 100 steps of 0.01 s, constant loads and the callback, every state hashed */
    variant_name(vr, "rk4");
    build_variant(vr, &lc, &lb);
    {
        msd_step_options o = msd_step_options_default();
        msd_step_info info;
        for (int i = 0; i < 100; ++i) {
            if (hs(msd_step(&g_m, &g_s, &lb, 0.01, &o, &g_w, &info)) != MSD_OK) {
                break;
            }
            h_state(&g_s, n, nw);
            if (i % 25 == 0) {
                h_info(&info);
            }
        }
    }
    case_end();

    /* RK45: 20 fixed steps of 0.02 s (constant loads), 20 adaptive steps of 0.05 s (callback) */
    variant_name(vr, "rk45");
    build_variant(vr, &lc, &lb);
    {
        msd_state s2 = g_s;
        msd_step_options o = msd_step_options_default();
        msd_step_info info;
        o.method = MSD_RK45;
        for (int i = 0; i < 20; ++i) {
            if (hs(msd_step(&g_m, &g_s, &lc, 0.02, &o, &g_w, &info)) != MSD_OK) {
                break;
            }
            h_state(&g_s, n, nw);
            h_info(&info);
        }
        o.adaptive = 1;
        o.tol = 1e-9;
        o.max_substeps = 16;
        for (int i = 0; i < 20; ++i) {
            if (hs(msd_step(&g_m, &s2, &lb, 0.05, &o, &g_w, &info)) != MSD_OK) {
                break;
            }
            h_state(&s2, n, nw);
            h_info(&info);
        }
    }
    case_end();

    /* mass changes on the middle body, each followed by 5 RK4 steps */
    variant_name(vr, "mass_change");
    build_variant(vr, &lc, &lb);
    {
        const int k = n / 2;
        const msd_state s0 = g_s;
        g_m2 = g_m;
        const msd_body orig = k == 0 ? g_m.base : g_m.link[k - 1].body;
        msd_body heavier = orig;
        heavier.mass *= 1.1;
        for (int i = 0; i < 3; ++i) {
            heavier.com[i] += 0.01 * (double)(i + 1);
            for (int j = 0; j < 3; ++j) {
                heavier.inertia[i][j] *= 1.05;
            }
        }
        for (int mode = 0; mode < 2; ++mode) {
            g_m = g_m2;
            g_s = s0;
            if (hs(msd_change_body(&g_m, &g_s, k, &heavier, (msd_change_mode)mode)) ==
                MSD_OK) {
                h_model(&g_m);
                h_state(&g_s, n, nw);
                for (int i = 0; i < 5; ++i) {
                    if (hs(msd_step(&g_m, &g_s, &lb, 0.01, NULL, &g_w, NULL)) != MSD_OK) {
                        break;
                    }
                    h_state(&g_s, n, nw);
                }
            }
        }
        g_m = g_m2;
        g_s = s0;
        msd_body target;
        memset(&target, 0, sizeof(target));
        target.mass = 5.0;
        target.com[0] = 0.1;
        target.com[1] = 0.2;
        target.com[2] = -0.1;
        target.inertia[0][0] = 0.5;
        target.inertia[1][1] = 0.6;
        target.inertia[2][2] = 0.7;
        target.inertia[0][1] = target.inertia[1][0] = 0.05;
        target.inertia[1][2] = target.inertia[2][1] = -0.02;
        const double vt[3] = {0.1, 0.0, -0.05}, wt[3] = {0.0, 0.02, 0.05};
        if (hs(msd_capture(&g_m, &g_s, k, &target, vt, wt)) == MSD_OK) {
            h_model(&g_m);
            h_state(&g_s, n, nw);
            for (int i = 0; i < 5; ++i) {
                if (hs(msd_step(&g_m, &g_s, &lb, 0.01, NULL, &g_w, NULL)) != MSD_OK) {
                    break;
                }
                h_state(&g_s, n, nw);
            }
            double vr_[3], wr[3];
            if (hs(msd_release(&g_m, &g_s, k, &orig, &target, vr_, wr)) == MSD_OK) {
                hd(vr_, 3);
                hd(wr, 3);
                h_model(&g_m);
                h_state(&g_s, n, nw);
                for (int i = 0; i < 5; ++i) {
                    if (hs(msd_step(&g_m, &g_s, &lb, 0.01, NULL, &g_w, NULL)) != MSD_OK) {
                        break;
                    }
                    h_state(&g_s, n, nw);
                }
            }
        }
    }
    case_end();

    /* the toolkit: kinematics, Jacobians, inverse dynamics, Coriolis */
    variant_name(vr, "kinematics");
    build_variant(vr, &lc, &lb);
    {
        static msd_kinematics kin;
        if (hs(msd_kinematics_compute(&g_m, &g_s, &kin)) == MSD_OK) {
            hi(kin.n);
            for (int k = 0; k <= n; ++k) {
                hd(&kin.R[k].m[0][0], 9);
                hd(kin.r[k], 3);
                if (k > 0) {
                    hd(kin.axis[k], 3);
                }
            }
        }
        const double pt[3] = {0.1, -0.2, 0.3};
        for (int k = 0; k <= n; ++k) {
            double r[3], R[3][3], v[3], w[3], Jb[6][6], J[6][MSD_MAX_LINKS];
            if (hs(msd_point_pose(&g_m, &g_s, k, pt, r, R)) == MSD_OK) {
                hd(r, 3);
                hd(&R[0][0], 9);
            }
            if (hs(msd_point_velocity(&g_m, &g_s, k, pt, v, w)) == MSD_OK) {
                hd(v, 3);
                hd(w, 3);
            }
            if (k == n || k == n / 2) {
                if (hs(msd_point_jacobian(&g_m, &g_s, k, pt, Jb, J)) == MSD_OK) {
                    hd(&Jb[0][0], 36);
                    for (int i = 0; i < 6; ++i) {
                        hd(J[i], n);
                    }
                }
                static msd_free_floating ff;
                if (hs(msd_generalized_jacobian(&g_m, &g_s, k, k == n ? pt : NULL, &ff)) ==
                    MSD_OK) {
                    hi(ff.n);
                    for (int i = 0; i < 6; ++i) {
                        hd(ff.Jg[i], n);
                        hd(ff.base_map[i], n);
                    }
                    hd(ff.drift, 6);
                    hd(ff.base_drift, 6);
                    if (n > 0) {
                        double sigma[6];
                        if (hs(msd_singular_values(&ff.Jg[0][0], 6, n, MSD_MAX_LINKS, sigma)) ==
                            MSD_OK) {
                            hd(sigma, n < 6 ? n : 6);
                        }
                    }
                }
            }
        }
    }
    case_end();

    variant_name(vr, "inverse_dynamics");
    build_variant(vr, &lc, &lb);
    {
        cb_rng r = {(uint64_t)(555 + n)};
        msd_rates acc;
        cb_random_rates(&r, n, 0.3, &acc);
        double q[6 + MSD_MAX_LINKS], tdd[MSD_MAX_LINKS], ba[6], u[MSD_MAX_LINKS];
        for (int k = 0; k < n; ++k) {
            tdd[k] = cb_uniform(&r, -0.2, 0.2);
        }
        if (hs(msd_inverse_dynamics(&g_m, &g_s, &acc, NULL, q)) == MSD_OK) {
            hd(q, 6 + n);
        }
        if (hs(msd_inverse_dynamics(&g_m, &g_s, &acc, &lb, q)) == MSD_OK) {
            hd(q, 6 + n);
        }
        if (hs(msd_inverse_dynamics_free_floating(&g_m, &g_s, tdd, &lc, ba, u)) == MSD_OK) {
            hd(ba, 6);
            hd(u, n);
        }
        for (int k = 1; k <= n; ++k) {
            if (hs(msd_mass_matrix_derivative(&g_m, &g_s, k, g_mat)) == MSD_OK) {
                hd(g_mat, (6 + n) * (6 + n));
            }
        }
        if (hs(msd_coriolis_matrix(&g_m, &g_s, g_mat, g_mat2)) == MSD_OK) {
            hd(g_mat, (6 + n) * (6 + n));
            hd(g_mat2, (6 + n) * (6 + n));
        }
    }
    case_end();

    /* the analysis: linearisation (A, B, f), the second-order form about the steady motion at
     * the same positions (joint rates zero) and its eigenvalues */
    variant_name(vr, "analysis");
    build_variant(vr, &lc, &lb);
    {
        int nx = 0, nu = 0;
        double f[MSD_LIN_MAX_X];
        if (hs(msd_linear_sizes(&g_m, &nx, &nu)) == MSD_OK) {
            hi(nx);
            hi(nu);
            if (hs(msd_linearize(&g_m, &g_s, &lb, g_A, g_B, f)) == MSD_OK) {
                hd(g_A, nx * nx);
                hd(g_B, nx * nu);
                hd(f, nx);
            }
        }
        msd_rates v = g_v0;
        for (int k = 0; k < n; ++k) {
            v.thetadot[k] = 0.0;
        }
        /* the second-order form takes wheels of constant momentum only: with wheels, the same
         * chain with the two wheels frictionless (and no wheel torques) */
        g_m2 = g_m;
        if (vr->wheels) {
            const double a1[3] = {1.0, 0.0, 0.0}, a2[3] = {0.3, -0.5, 0.8};
            hs(msd_model_build(&g_m2, &g_m.base, g_m.link, n));
            hs(msd_model_set_rates_method(&g_m2, vr->method));
            hs(msd_model_set_form(&g_m2, g_m.form));
            hs(msd_model_add_wheel(&g_m2, a1, 0.05, 0.0));
            hs(msd_model_add_wheel(&g_m2, a2, 0.08, 0.0));
        }
        msd_state st;
        if (hs(msd_state_set(&g_m2, g_pos0, g_q0, g_theta0, &v, 0.0, &st)) == MSD_OK) {
            msd_loads ls = lb;
            ls.u_wheel[0] = ls.u_wheel[1] = 0.0;
            if (hs(msd_second_order_form(&g_m2, &st, &ls, &g_so)) == MSD_OK) {
                const int fdim = g_so.f;
                hi(fdim);
                hi(g_so.nu);
                hd(g_so.omega, 3);
                for (int i = 0; i < fdim; ++i) {
                    hd(g_so.M[i], fdim);
                    hd(g_so.D[i], fdim);
                    hd(g_so.G[i], fdim);
                    hd(g_so.K[i], fdim);
                    hd(g_so.N[i], fdim);
                    hd(g_so.H[i], g_so.nu);
                }
                hd(g_so.h0, fdim);
                double re[2 * MSD_SO_MAX], im[2 * MSD_SO_MAX];
                if (hs(msd_second_order_eigenvalues(&g_so, re, im)) == MSD_OK) {
                    hd(re, 2 * fdim);
                    hd(im, 2 * fdim);
                }
            }
        }
    }
    case_end();
}

/* ---- the joint controller (msd_control.h) as the load callback, the user callback chained ---- */

static void run_control(int n, int axes, msd_rates_method method)
{
    case_begin("control.n%02d.%s.%s", n, axes_name[axes],
               method == MSD_RATES_CHOLESKY ? "chol" : "artic");
    variant vr = {n, axes, method, MSD_FORM_PAPER, 0, 0};
    static msd_loads lc, lb;
    if (!build_variant(&vr, &lc, &lb)) {
        case_end();
        return;
    }
    msd_loads ld;
    msd_loads_zero(&ld);
    if (hs(msd_control_init(&g_ctrl, &g_m, &g_s)) == MSD_OK) {
        double td[MSD_MAX_LINKS];
        for (int k = 0; k < n; ++k) {
            td[k] = g_theta0[k] + 0.3 - 0.05 * (double)k;
        }
        hs(msd_control_set_natural(&g_ctrl, MSD_CONTROL_ALL, 2.0, 0.9));
        hs(msd_control_set_limits(&g_ctrl, MSD_CONTROL_ALL, 5.0, 0.4, 1.5));
        hs(msd_control_set_points(&g_ctrl, td, 0.0, MSD_CONTROL_MOVE));
        hs(msd_control_set_point(&g_ctrl, 1, g_theta0[0] - 0.2, 0.3, MSD_CONTROL_STEP));
        if (n >= 2) {
            hs(msd_control_set_gains(&g_ctrl, 2, 3.0, 2.5));
        }
        if (n >= 3) {
            hs(msd_control_enable(&g_ctrl, 3, 0));
        }
        hs(msd_control_set_chain(&g_ctrl, user_cb, &g_gain));
        ld.callback = msd_control_load_callback;
        ld.user = &g_ctrl;
        double tend;
        if (hs(msd_control_end_time(&g_ctrl, MSD_CONTROL_ALL, &tend)) == MSD_OK) {
            hd(&tend, 1);
        }
        for (int i = 0; i < 50; ++i) {
            if (hs(msd_step(&g_m, &g_s, &ld, 0.02, NULL, &g_w, NULL)) != MSD_OK) {
                break;
            }
            h_state(&g_s, n, 0);
            hs(g_ctrl.callback_status);
            hi(g_ctrl.has_last);
            hd(&g_ctrl.t_last, 1);
            hd(g_ctrl.u_last, n);
            hd(g_ctrl.theta_d_last, n);
            hd(g_ctrl.thetadot_d_last, n);
            hd(g_ctrl.thetaddot_d_last, n);
            hd(g_ctrl.rate_cmd_last, n);
            hd(g_ctrl.Ja_last, n);
            for (int k = 0; k < n; ++k) {
                hi(g_ctrl.flags_last[k]);
            }
        }
        double a[MSD_MAX_LINKS], b[MSD_MAX_LINKS], c[MSD_MAX_LINKS];
        for (int i = 0; i < 5; ++i) {
            if (hs(msd_control_reference(&g_ctrl, 0.25 * (double)i, a, b, c)) == MSD_OK) {
                hd(a, n);
                hd(b, n);
                hd(c, n);
            }
        }
        msd_rates v;
        if (hs(msd_rates_get(&g_m, &g_s, &g_w, &v)) == MSD_OK &&
            hs(msd_control_torques(&g_ctrl, &g_m, &g_s, &v, a)) == MSD_OK) {
            hd(a, n);
        }
        /* a script from the end state */
        msd_control_point pts[3];
        memset(pts, 0, sizeof(pts));
        for (int p = 0; p < 3; ++p) {
            pts[p].t = g_s.t + 0.2 * (double)p;
            pts[p].transition = p == 1 ? MSD_CONTROL_STEP : MSD_CONTROL_MOVE;
            for (int k = 0; k < n; ++k) {
                pts[p].theta[k] = g_theta0[k] + 0.1 * (double)(p + 1) * (k % 2 ? -1.0 : 1.0);
            }
        }
        if (hs(msd_control_set_script(&g_ctrl, pts, 3)) == MSD_OK) {
            for (int i = 0; i < 25; ++i) {
                if (hs(msd_step(&g_m, &g_s, &ld, 0.04, NULL, &g_w, NULL)) != MSD_OK) {
                    break;
                }
                h_state(&g_s, n, 0);
                hd(g_ctrl.u_last, n);
            }
        }
    }
    case_end();
}

/* ---- gravity (msd_gravity.h) in a 7000 km orbit, as the load callback ---- */

static void run_gravity(int n, int axes, msd_form form, int j2, msd_rates_method method)
{
    case_begin("gravity.n%02d.%s.%s.%s.%s", n, axes_name[axes],
               method == MSD_RATES_CHOLESKY ? "chol" : "artic",
               form == MSD_FORM_ORBIT ? "orbit" : "paper", j2 ? "j2" : "point");
    cb_rng r = {(uint64_t)(7000 + 31 * n + axes)};
    msd_body base;
    msd_link links[MSD_MAX_LINKS];
    cb_random_model(&r, n, axes, &base, links);
    if (hs(msd_model_build(&g_m, &base, links, n)) != MSD_OK) {
        case_end();
        return;
    }
    hs(msd_model_set_rates_method(&g_m, method));
    hs(msd_model_set_form(&g_m, form));
    double theta[MSD_MAX_LINKS];
    for (int k = 0; k < n; ++k) {
        theta[k] = cb_uniform(&r, -3.0, 3.0);
    }
    msd_rates v;
    cb_random_rates(&r, n, 0.01, &v);
    const double q0[4] = {1.0, 0.0, 0.0, 0.0};
    const double r0[3] = {7000e3, 10.0, -20.0};
    if (form == MSD_FORM_ORBIT) {
        v.v_base[1] += 7546.05; /* circular orbit (the PAPER form is not meant for orbital speed) */
    }
    msd_gravity g;
    hs(msd_gravity_earth(&g));
    g.use_j2 = j2;
    if (hs(msd_state_set(&g_m, r0, q0, theta, &v, 0.0, &g_s)) == MSD_OK) {
        double a[3], tq[3], rc[3];
        if (hs(msd_gravity_acceleration(&g, r0, a)) == MSD_OK) {
            hd(a, 3);
        }
        if (hs(msd_gravity_torque_about_com(&g, &g_m, &g_s, tq, rc)) == MSD_OK) {
            hd(tq, 3);
            hd(rc, 3);
        }
        msd_loads gl;
        msd_loads_zero(&gl);
        if (hs(msd_gravity_loads(&g, &g_m, &g_s, &gl)) == MSD_OK) {
            h_loads(&gl, n, 0);
        }
        msd_loads ld;
        msd_loads_zero(&ld);
        ld.callback = msd_gravity_load_callback;
        ld.user = &g;
        msd_state s2 = g_s;
        for (int i = 0; i < 40; ++i) {
            if (hs(msd_step(&g_m, &g_s, &ld, 0.05, NULL, &g_w, NULL)) != MSD_OK) {
                break;
            }
            h_state(&g_s, n, 0);
        }
        if (form == MSD_FORM_ORBIT) {
            msd_step_options o = msd_step_options_default();
            msd_step_info info;
            o.method = MSD_RK45;
            o.adaptive = 1;
            o.tol = 1e-10;
            for (int i = 0; i < 10; ++i) {
                if (hs(msd_step(&g_m, &s2, &ld, 1.0, &o, &g_w, &info)) != MSD_OK) {
                    break;
                }
                h_state(&s2, n, 0);
                h_info(&info);
            }
        }
    }
    case_end();
}

/* ---- the fixture models of models/ ---- */

static void run_four_body(msd_rates_method method)
{
    case_begin("fixture.four_body.%s", method == MSD_RATES_CHOLESKY ? "chol" : "artic");
    if (hs(four_body_build(&g_m, &g_s)) == MSD_OK) {
        hs(msd_model_set_rates_method(&g_m, method));
        msd_loads ld;
        msd_loads_zero(&ld);
        ld.callback = four_body_servo_loads;
        for (int i = 0; i < 200; ++i) {
            if (hs(msd_step(&g_m, &g_s, &ld, 0.05, NULL, &g_w, NULL)) != MSD_OK) {
                break;
            }
            h_state(&g_s, g_m.n, 0);
        }
        double e, p[3], h[3];
        if (hs(msd_kinetic_energy(&g_m, &g_s, &g_w, &e)) == MSD_OK) {
            hd(&e, 1);
        }
        if (hs(msd_momentum_inertial(&g_m, &g_s, p, h)) == MSD_OK) {
            hd(p, 3);
            hd(h, 3);
        }
    }
    case_end();
}

static void run_nutation(int wheel)
{
    case_begin("fixture.nutation_damper%s", wheel ? ".dual_spin_wheel" : "");
    if (hs(nutation_build(&nutation_default, &g_m)) == MSD_OK) {
        if (wheel) {
            const double a[3] = {0.0, 0.0, 1.0};
            hs(msd_model_add_wheel(&g_m, a, 0.2, 0.0));
        }
        msd_rates v;
        memset(&v, 0, sizeof(v));
        v.w_base[2] = nutation_default.OM;
        v.wheel_rate[0] = 30.0;
        const double r0[3] = {0, 0, 0}, q0[4] = {1, 0, 0, 0};
        if (hs(msd_state_set(&g_m, r0, q0, NULL, &v, 0.0, &g_s)) == MSD_OK) {
            if (hs(msd_second_order_form(&g_m, &g_s, NULL, &g_so)) == MSD_OK) {
                const int fdim = g_so.f;
                for (int i = 0; i < fdim; ++i) {
                    hd(g_so.M[i], fdim);
                    hd(g_so.D[i], fdim);
                    hd(g_so.G[i], fdim);
                    hd(g_so.K[i], fdim);
                    hd(g_so.N[i], fdim);
                    hd(g_so.H[i], g_so.nu);
                }
                hd(g_so.h0, fdim);
                double re[2 * MSD_SO_MAX], im[2 * MSD_SO_MAX];
                if (hs(msd_second_order_eigenvalues(&g_so, re, im)) == MSD_OK) {
                    hd(re, 2 * fdim);
                    hd(im, 2 * fdim);
                }
            }
        }
        if (hs(nutation_state(&nutation_default, &g_m, 0.05, &g_s)) == MSD_OK) {
            for (int i = 0; i < 100; ++i) {
                if (hs(msd_step(&g_m, &g_s, NULL, 0.05, NULL, &g_w, NULL)) != MSD_OK) {
                    break;
                }
                h_state(&g_s, g_m.n, g_m.n_wheels);
            }
        }
    }
    case_end();
}

static void run_urdf(const char *file)
{
    case_begin("urdf.%s", file);
    char path[1024];
    snprintf(path, sizeof(path), "%s/%s", CHAIN_BITS_MODELS_DIR, file);
    msd_urdf_error err;
    if (hs(msd_urdf_load_file(&g_parser, path, &g_m, &err)) == MSD_OK) {
        const int n = g_m.n;
        h_model(&g_m);
        for (int method = 1; method <= 2; ++method) {
            msd_model m = g_m;
            hs(msd_model_set_rates_method(&m, (msd_rates_method)method));
            cb_rng r = {(uint64_t)(4242 + n)};
            double theta[MSD_MAX_LINKS], q[4];
            for (int k = 0; k < n; ++k) {
                theta[k] = cb_uniform(&r, -1.0, 1.0);
            }
            cb_random_quat(&r, q);
            msd_rates v;
            cb_random_rates(&r, n, 0.2, &v);
            const double r0[3] = {1.0, 2.0, 3.0};
            msd_state s;
            if (hs(msd_state_set(&m, r0, q, theta, &v, 0.0, &s)) == MSD_OK) {
                h_state(&s, n, 0);
                msd_loads ld;
                msd_loads_zero(&ld);
                for (int k = 0; k < n; ++k) {
                    ld.u[k] = 0.1 * (double)(k + 1);
                }
                for (int i = 0; i < 10; ++i) {
                    if (hs(msd_step(&m, &s, &ld, 0.01, NULL, &g_w, NULL)) != MSD_OK) {
                        break;
                    }
                    h_state(&s, n, 0);
                }
            }
        }
    }
    case_end();
}

int main(void)
{
    const char *verbose = getenv("CHAIN_BITS_VERBOSE");
    g_verbose = verbose != NULL && verbose[0] == '1';
    if (!MSD_CAPACITY_OK() || !MSD_URDF_CAPACITY_OK()) {
        fprintf(stderr, "chain_bits: the library's capacities are not this program's\n");
        return 1;
    }
    printf("# chain_bits: MSD_MAX_LINKS %d, MSD_MAX_WHEELS %d\n", MSD_MAX_LINKS, MSD_MAX_WHEELS);
    for (int n = 0; n <= MSD_MAX_LINKS; ++n) {
        for (int axes = 0; axes < 4; ++axes) {
            for (int method = 1; method <= 2; ++method) {
                for (int form = 0; form < 2; ++form) {
                    for (int wheels = 0; wheels < 2; ++wheels) {
                        variant vr = {n, axes, (msd_rates_method)method, (msd_form)form, wheels,
                                      form == 1 && ((n + axes) % 2) == 1};
                        run_variant(&vr);
                    }
                }
            }
        }
    }
    for (int n = 1; n <= MSD_MAX_LINKS; ++n) {
        for (int method = 1; method <= 2; ++method) {
            run_control(n, n % 4, (msd_rates_method)method);
        }
    }
    for (int n = 0; n <= MSD_MAX_LINKS; n += (n < 4 ? 1 : 4)) {
        for (int method = 1; method <= 2; ++method) {
            for (int form = 0; form < 2; ++form) {
                for (int j2 = 0; j2 < 2; ++j2) {
                    run_gravity(n, (n + n / 4) % 4, (msd_form)form, j2, (msd_rates_method)method);
                }
            }
        }
    }
    run_four_body(MSD_RATES_CHOLESKY);
    run_four_body(MSD_RATES_ARTICULATED);
    run_nutation(0);
    run_nutation(1);
    run_urdf("four_body.urdf");
    run_urdf("free_floating_7dof.urdf");
    run_urdf("grapple_13.urdf");
    fprintf(stderr, "chain_bits: %d calls did not return MSD_OK (hashed)\n", g_not_ok);
    return 0;
}
