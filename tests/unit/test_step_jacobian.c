/* test_step_jacobian.c - Phi = d x_{k+1}/d x_k and Gamma = d x_{k+1}/d u of one msd_step
 * (msd_step_jacobians) against fourth-order central differences of the public msd_step itself,
 * which shares nothing with the chain rule through the stages: chains and trees with prismatic
 * joints, wheels, springs and dampers, both forms, RK4 and fixed-step RK45, gravity by the
 * library's callback; next is msd_step's result bit for bit; every bad input has its status
 * and leaves the outputs untouched. */
#include "msd_robotics.h"
#include "msd_control.h"
#include "msd_gravity.h"
#include "test_util.h"

#include <float.h>
#include <stdlib.h>
#include <string.h>

static msd_step_jacobian_work jw;
static double Phi[MSD_LIN_MAX_X * MSD_LIN_MAX_X], Gam[MSD_LIN_MAX_X * MSD_LIN_MAX_U];
static double Dphi[MSD_LIN_MAX_X * MSD_LIN_MAX_X], Dgam[MSD_LIN_MAX_X * MSD_LIN_MAX_U];

/* The entries of x and u in msd_linearize.h's order (the test's own list). */
static int x_entries(const msd_model *m, msd_state *s, double **e)
{
    int k = 0;
    double *fields[7] = {s->P0, s->H0, s->Ha, s->r_inertial, s->q_base, s->theta, s->hw};
    const int len[7] = {3, 3, m->n, 3, 4, m->n, m->n_wheels};
    for (int f = 0; f < 7; ++f) {
        for (int i = 0; i < len[f]; ++i) {
            e[k++] = &fields[f][i];
        }
    }
    return k;
}

static int u_entries(const msd_model *m, msd_loads *l, double **e)
{
    int k = 0;
    for (int i = 0; i < m->n; ++i) {
        e[k++] = &l->u[i];
    }
    for (int i = 0; i < 3; ++i) {
        e[k++] = &l->force[0][i];
    }
    for (int i = 0; i < 3; ++i) {
        e[k++] = &l->moment[0][i];
    }
    for (int i = 0; i < m->n_wheels; ++i) {
        e[k++] = &l->u_wheel[i];
    }
    return k;
}

/* x_{k+1} with *p moved by offset (p in s or l), as a vector */
static void stepped(const msd_model *m, const msd_state *s0, const msd_loads *l0, double dt,
                    const msd_step_options *o, int which, int j, double offset, double *out)
{
    static msd_work w;
    msd_state s = *s0;
    msd_loads l = *l0;
    double *xe[MSD_LIN_MAX_X], *ue[MSD_LIN_MAX_U];
    x_entries(m, &s, xe);
    u_entries(m, &l, ue);
    double *p = which == 0 ? xe[j] : ue[j];
    *p += offset;
    if (which == 0 && p >= s.q_base && p < s.q_base + 4) {
        /* msd_step is invariant under a scaling of q (every stage scales its q alike and the
         * end normalises), so a perturbed quaternion may be normalised here: any offset then
         * stays within msd_step's 1e-6 of unit norm */
        const double nq = sqrt(s.q_base[0] * s.q_base[0] + s.q_base[1] * s.q_base[1] +
                               s.q_base[2] * s.q_base[2] + s.q_base[3] * s.q_base[3]);
        for (int i = 0; i < 4; ++i) {
            s.q_base[i] /= nq;
        }
    }
    CHECK_STATUS(msd_step(m, &s, &l, dt, o, &w, NULL), MSD_OK);
    const int nx = x_entries(m, &s, xe);
    for (int i = 0; i < nx; ++i) {
        out[i] = *xe[i];
    }
}

/* The column of d x_{k+1} / d (x or u)_j: Richardson on central differences of msd_step. */
static double difference_column(const msd_model *m, const msd_state *s, const msd_loads *l,
                                double dt, const msd_step_options *o, int which, int j,
                                double x0, double *col)
{
    const int nx = 13 + 2 * m->n + m->n_wheels;
    const double h = 1e-3 * (1.0 + fabs(x0)); /* the best step here: round-off ~ 1/h, the
                                                  truncation ~ h^4 (measured) */
    double fp[MSD_LIN_MAX_X], fm[MSD_LIN_MAX_X], d1[MSD_LIN_MAX_X];
    for (int pass = 0; pass < 2; ++pass) {
        const double hh = pass == 0 ? h : 0.5 * h;
        stepped(m, s, l, dt, o, which, j, hh, fp);
        stepped(m, s, l, dt, o, which, j, -hh, fm);
        for (int i = 0; i < nx; ++i) {
            const double d = (fp[i] - fm[i]) / (2.0 * hh);
            col[i] = pass == 0 ? d : (4.0 * d - d1[i]) / 3.0;
            d1[i] = d;
        }
    }
    return h;
}

/* The largest difference of Phi and Gamma from msd_step's differences, relative to the
 * largest entry of each matrix, beyond the differences' own round-off (4 u |x_{k+1, i}| / h_j:
 * a new position of 7e6 m, differenced with h = 1e-3, is known only to 3e-6); next checked
 * against msd_step bit for bit. */
static double worst_error(const msd_model *m, const msd_state *s, const msd_loads *l, double dt,
                          const msd_step_options *o, msd_linearize_method method)
{
    int nx, nu;
    CHECK_STATUS(msd_linear_sizes(m, &nx, &nu), MSD_OK);
    msd_state next, ref = *s;
    CHECK_STATUS(msd_step_jacobians(m, s, l, dt, o, method, &jw, Phi, Gam, &next), MSD_OK);
    static msd_work w;
    CHECK_STATUS(msd_step(m, &ref, l, dt, o, &w, NULL), MSD_OK);
    CHECK_MSG(memcmp(&next, &ref, sizeof(ref)) == 0, "next is not msd_step's state");
    msd_state sx = *s;
    msd_loads lx = *l;
    double *xe[MSD_LIN_MAX_X], *ue[MSD_LIN_MAX_U], col[MSD_LIN_MAX_X];
    x_entries(m, &sx, xe);
    u_entries(m, &lx, ue);
    double hx[MSD_LIN_MAX_X], hu[MSD_LIN_MAX_U], *xn[MSD_LIN_MAX_X];
    x_entries(m, &ref, xn);
    for (int j = 0; j < nx; ++j) {
        hx[j] = difference_column(m, s, l, dt, o, 0, j, *xe[j], col);
        for (int i = 0; i < nx; ++i) {
            Dphi[i * nx + j] = col[i];
        }
    }
    for (int j = 0; j < nu; ++j) {
        hu[j] = difference_column(m, s, l, dt, o, 1, j, *ue[j], col);
        for (int i = 0; i < nx; ++i) {
            Dgam[i * nu + j] = col[i];
        }
    }
    double sp = 0.0, sg = 0.0, ep = 0.0, eg = 0.0;
    int ip = 0;
    for (int i = 0; i < nx * nx; ++i) {
        sp = fmax(sp, fabs(Dphi[i]));
        const double e =
            fabs(Phi[i] - Dphi[i]) - 4.0 * DBL_EPSILON * fabs(*xn[i / nx]) / hx[i % nx];
        if (e > ep) {
            ip = i;
        }
        ep = fmax(ep, e);
    }
    if (getenv("SJ_DEBUG") != NULL) {
        printf("    worst Phi(%d, %d): %.17g vs %.17g\n", ip / nx, ip % nx, Phi[ip], Dphi[ip]);
    }
    int ig = 0;
    for (int i = 0; i < nx * nu; ++i) {
        sg = fmax(sg, fabs(Dgam[i]));
        const double e =
            fabs(Gam[i] - Dgam[i]) - 4.0 * DBL_EPSILON * fabs(*xn[i / nu]) / hu[i % nu];
        if (e > eg) {
            ig = i;
        }
        eg = fmax(eg, e);
    }
    if (getenv("SJ_DEBUG") != NULL) {
        printf("    worst Gamma(%d, %d): %.17g vs %.17g; Phi %.2e of %.2e, Gamma %.2e of %.2e\n",
               ig / nu, ig % nu, Gam[ig], Dgam[ig], ep, sp, eg, sg);
    }
    /* msd_step is invariant under a scaling of q: Phi q = 0 in the quaternion's columns */
    const int iq = 9 + m->n;
    double radial = 0.0;
    for (int i = 0; i < nx; ++i) {
        double acc = 0.0;
        for (int c = 0; c < 4; ++c) {
            acc += Phi[i * nx + iq + c] * s->q_base[c];
        }
        radial = fmax(radial, fabs(acc));
    }
    CHECK_MSG(radial < 1e-9 * sp, "Phi q = %.3e, not 0", radial);
    return fmax(ep / sp, eg / sg);
}

static void random_loads(tu_rng *r, const msd_model *m, msd_loads *l)
{
    msd_loads_zero(l);
    for (int k = 0; k < m->n; ++k) {
        l->u[k] = tu_uniform(r, -1.0, 1.0);
    }
    for (int i = 0; i < 3; ++i) {
        l->force[0][i] = tu_uniform(r, -2.0, 2.0);
        l->moment[0][i] = tu_uniform(r, -1.0, 1.0);
        l->force[m->n][i] += tu_uniform(r, -0.5, 0.5);
    }
    for (int i = 0; i < m->n_wheels; ++i) {
        l->u_wheel[i] = tu_uniform(r, -0.1, 0.1);
    }
}

/* A random tree with prismatic joints, springs and dampers, and two wheels. */
static void random_tree(tu_rng *r, int n, msd_model *m, msd_state *s)
{
    msd_body base;
    msd_link links[MSD_MAX_LINKS];
    int parent[MSD_MAX_LINKS];
    tu_random_model(r, n, TU_AXES_MIXED, &base, links);
    for (int k = 1; k <= n; ++k) {
        parent[k - 1] = (int)(tu_next(r) % (unsigned)k);
        links[k - 1].type = (tu_next(r) % 3) == 0 ? MSD_JOINT_PRISMATIC : MSD_JOINT_REVOLUTE;
        links[k - 1].spring_k = tu_uniform(r, 0.0, 2.0);
        links[k - 1].spring_theta0 = tu_uniform(r, -0.2, 0.2);
        links[k - 1].damper_c = tu_uniform(r, 0.0, 0.5);
    }
    CHECK_STATUS(msd_model_build_tree(m, &base, links, parent, n), MSD_OK);
    const double a1[3] = {1.0, 0.0, 0.0}, a2[3] = {0.3, 0.4, -0.5};
    CHECK_STATUS(msd_model_add_wheel(m, a1, 0.02, 1e-4), MSD_OK);
    CHECK_STATUS(msd_model_add_wheel(m, a2, 0.03, 0.0), MSD_OK);
    double pos[3], q[4], theta[MSD_MAX_LINKS];
    for (int i = 0; i < 3; ++i) {
        pos[i] = tu_uniform(r, -10.0, 10.0);
    }
    tu_random_quat(r, q);
    for (int k = 0; k < n; ++k) {
        theta[k] = tu_uniform(r, -0.5, 0.5);
    }
    msd_rates v;
    tu_random_rates(r, n, 0.4, &v);
    v.wheel_rate[0] = 30.0;
    v.wheel_rate[1] = -12.0;
    CHECK_STATUS(msd_state_set(m, pos, q, theta, &v, 1.5, s), MSD_OK);
}

static void step_jacobians_match_differences_of_msd_step(void)
{
    tu_rng r = {1617};
    const msd_step_options rk4 = msd_step_options_default();
    const msd_step_options rk45 = tu_rk45(0, 1e-9, 1);
    double worst = 0.0;
    static msd_model m;
    msd_state s;
    msd_loads l;
    for (int trial = 0; trial < 8; ++trial) {
        const int n = 1 + (trial * 5) % 9;
        const msd_step_options *o = trial % 2 == 0 ? &rk4 : &rk45;
        if (trial < 4) {
            CHECK(tu_random_system(&r, n, trial % 4, 0.5, &m, &s));
        } else {
            random_tree(&r, n, &m, &s);
        }
        if (trial % 3 == 2) {
            CHECK_STATUS(msd_state_convert(&m, &s, MSD_FORM_ORBIT), MSD_OK);
        }
        random_loads(&r, &m, &l);
        const double e = worst_error(&m, &s, &l, 0.05, o, MSD_LINEARIZE_AUTO);
        const double ed = worst_error(&m, &s, &l, 0.05, o, MSD_LINEARIZE_DIFFERENCE);
        printf("  trial %d: n = %d, %s, %s: worst %.2e (closed form), %.2e (differences) of the "
               "largest entry\n",
               trial, n, o->method == MSD_RK4 ? "RK4" : "RK45",
               s.form == MSD_FORM_ORBIT ? "orbit" : "paper", e, ed);
        worst = fmax(worst, fmax(e, ed));
    }
    CHECK_MSG(worst < 2e-9, "worst relative difference %.3e", worst);
}

/* The step Jacobians in closed form and by differences (of the whole f at every stage): their
 * largest difference relative to each matrix's largest entry. */
static double methods_apart(const msd_model *m, const msd_state *s, const msd_loads *l,
                            const msd_step_options *o)
{
    static double P2[MSD_LIN_MAX_X * MSD_LIN_MAX_X], G2[MSD_LIN_MAX_X * MSD_LIN_MAX_U];
    int nx, nu;
    CHECK_STATUS(msd_linear_sizes(m, &nx, &nu), MSD_OK);
    CHECK_STATUS(msd_step_jacobians(m, s, l, 0.05, o, MSD_LINEARIZE_AUTO, &jw, Phi, Gam, NULL),
                 MSD_OK);
    CHECK_STATUS(msd_step_jacobians(m, s, l, 0.05, o, MSD_LINEARIZE_DIFFERENCE, &jw, P2, G2,
                                    NULL),
                 MSD_OK);
    double ep = 0.0, sp = 0.0, eg = 0.0, sg = 0.0;
    for (int i = 0; i < nx * nx; ++i) {
        ep = fmax(ep, fabs(Phi[i] - P2[i]));
        sp = fmax(sp, fabs(P2[i]));
    }
    for (int i = 0; i < nx * nu; ++i) {
        eg = fmax(eg, fabs(Gam[i] - G2[i]));
        sg = fmax(sg, fabs(G2[i]));
    }
    return fmax(ep / sp, eg / sg);
}

/* The uniform field (loads.accel_inertial), in both forms: the closed-form stage Jacobians
 * against the differences' through the same chain rule (the msd_step differences' own noise is
 * too close to their agreement here: 6e-9 with fields). */
static void step_jacobians_with_a_uniform_field(void)
{
    tu_rng r = {777};
    static msd_model m;
    msd_state s;
    msd_loads l;
    double worst = 0.0;
    for (int trial = 0; trial < 6; ++trial) {
        const int n = 2 + trial;
        if (trial % 2 == 0) {
            CHECK(tu_random_system(&r, n, TU_AXES_RANDOM, 0.5, &m, &s));
        } else {
            random_tree(&r, n, &m, &s);
        }
        if (trial % 3 == 1) {
            CHECK_STATUS(msd_state_convert(&m, &s, MSD_FORM_ORBIT), MSD_OK);
        }
        random_loads(&r, &m, &l);
        for (int i = 0; i < 3; ++i) {
            l.accel_inertial[i] = tu_uniform(&r, -3.0, 3.0);
        }
        const msd_step_options o = trial < 3 ? msd_step_options_default() : tu_rk45(0, 1e-9, 1);
        worst = fmax(worst, methods_apart(&m, &s, &l, &o));
    }
    printf("  uniform field: closed form and differences %.2e apart (largest entry)\n", worst);
    CHECK_MSG(worst < 1e-8, "closed form and differences %.3e apart", worst);
}

/* The joint controller as the callback: AUTO's closed form with the controller's part
 * differenced at every stage (whose quaternion is off unit norm) against the differences of
 * the whole f, and against differences of msd_step itself (wn 0.3 rad/s: with wn 1 the step's
 * differences at h = 1e-3 carry a 2 % truncation error on one chain, which shrinks to the
 * chain rule's value as h does: 1e-5 gives it to 3e-10). */
static void step_jacobians_under_the_joint_controller(void)
{
    tu_rng r = {3131};
    static msd_model m;
    msd_state s;
    static msd_control c;
    double worst = 0.0, worst_step = 0.0;
    for (int trial = 0; trial < 4; ++trial) {
        const int n = 2 + 3 * trial;
        CHECK(tu_random_system(&r, n, trial % 4, 0.5, &m, &s));
        if (trial % 2 == 1) {
            CHECK_STATUS(msd_state_convert(&m, &s, MSD_FORM_ORBIT), MSD_OK);
        }
        CHECK_STATUS(msd_control_init(&c, &m, &s), MSD_OK);
        CHECK_STATUS(msd_control_set_natural(&c, MSD_CONTROL_ALL, 0.3, 0.7), MSD_OK);
        double target[MSD_MAX_LINKS];
        for (int k = 0; k < n; ++k) {
            target[k] = s.theta[k] + 0.2;
        }
        CHECK_STATUS(msd_control_set_points(&c, target, s.t, MSD_CONTROL_STEP), MSD_OK);
        msd_loads l;
        msd_loads_zero(&l);
        l.callback = msd_control_load_callback;
        l.user = &c;
        const msd_step_options o = trial < 2 ? msd_step_options_default() : tu_rk45(0, 1e-9, 1);
        const double es = worst_error(&m, &s, &l, 0.05, &o, MSD_LINEARIZE_AUTO);
        if (getenv("SJ_DEBUG") != NULL) {
            printf("    controller trial %d (n %d, %s, %s): %.3e\n", trial, n,
                   o.method == MSD_RK4 ? "RK4" : "RK45", s.form == MSD_FORM_ORBIT ? "orbit" : "paper",
                   es);
        }
        worst_step = fmax(worst_step, es);
        worst = fmax(worst, methods_apart(&m, &s, &l, &o));
    }
    printf("  joint controller: %.2e from the differences' stage Jacobians, %.2e from msd_step's "
           "differences\n",
           worst, worst_step);
    CHECK_MSG(worst < 1e-8, "%.3e from the differences", worst);
    /* the msd_step differences' own noise here: 9.6e-9 without the controller (measured) */
    CHECK_MSG(worst_step < 5e-8, "%.3e from msd_step's differences", worst_step);
}

/* Gravity (point mass and J2) by the library's callback, in a low orbit: its gradient is part
 * of Phi through every stage. */
static void step_jacobians_include_a_load_callback(void)
{
    tu_rng r = {4242};
    static msd_model m;
    msd_state s;
    CHECK(tu_random_system(&r, 3, TU_AXES_RANDOM, 0.2, &m, &s));
    const double r0[3] = {6.9e6, 1.0e5, -2.0e5};
    msd_rates v;
    CHECK_STATUS(msd_rates_get(&m, &s, NULL, &v), MSD_OK);
    v.v_base[0] = 0.0;
    v.v_base[1] = 7.6e3;
    v.v_base[2] = 0.0;
    CHECK_STATUS(msd_state_set(&m, r0, s.q_base, s.theta, &v, 0.0, &s), MSD_OK);
    CHECK_STATUS(msd_state_convert(&m, &s, MSD_FORM_ORBIT), MSD_OK);
    msd_gravity g;
    CHECK_STATUS(msd_gravity_earth(&g), MSD_OK);
    g.use_j2 = 1;
    msd_loads l;
    msd_loads_zero(&l);
    l.callback = msd_gravity_load_callback;
    l.user = &g;
    const msd_step_options rk4 = msd_step_options_default();
    const double e = worst_error(&m, &s, &l, 0.1, &rk4, MSD_LINEARIZE_AUTO);
    printf("  gravity with J2, orbit form, 0.1 s step: worst %.2e\n", e);
    CHECK_MSG(e < 2e-9, "worst relative difference %.3e", e);
}

static int failing_callback(const msd_model *model, const msd_state *state,
                            const msd_rates *rates, const double *Ja, msd_loads *loads,
                            void *user)
{
    (void)model, (void)state, (void)rates, (void)Ja, (void)loads, (void)user;
    return 3;
}

static int quiet_callback(const msd_model *model, const msd_state *state, const msd_rates *rates,
                          const double *Ja, msd_loads *loads, void *user)
{
    (void)model, (void)state, (void)rates, (void)Ja, (void)loads, (void)user;
    return 0;
}

static void bad_input_has_its_status_and_leaves_the_outputs_untouched(void)
{
    tu_rng r = {99};
    static msd_model m;
    msd_state s;
    CHECK(tu_random_system(&r, 2, TU_AXES_RANDOM, 0.5, &m, &s));
    static double P[MSD_LIN_MAX_X * MSD_LIN_MAX_X], G[MSD_LIN_MAX_X * MSD_LIN_MAX_U];
    msd_state next;
    const msd_step_options rk4 = msd_step_options_default();
    msd_step_options adaptive = tu_rk45(1, 1e-9, 8), bad_method = rk4;
    const msd_linearize_method bad_linearize = (msd_linearize_method)9;
    bad_method.method = (msd_method)7;
    msd_state bad_q = s, nan_state = s;
    bad_q.q_base[0] += 1e-3;
    nan_state.Ha[1] = NAN;
    struct {
        const msd_state *state;
        double dt;
        const msd_step_options *o;
        msd_linearize_method how;
        msd_step_jacobian_work *w;
        double *P, *G;
        msd_state *next;
        msd_status want;
    } cases[] = {
        {&s, 0.01, &rk4, MSD_LINEARIZE_AUTO, NULL, P, G, &next, MSD_ERR_NULL},
        {&s, 0.01, &rk4, MSD_LINEARIZE_AUTO, &jw, NULL, G, &next, MSD_ERR_NULL},
        {&s, 0.01, &rk4, MSD_LINEARIZE_AUTO, &jw, P, NULL, &next, MSD_ERR_NULL},
        {NULL, 0.01, &rk4, MSD_LINEARIZE_AUTO, &jw, P, G, &next, MSD_ERR_NULL},
        {&s, 0.0, &rk4, MSD_LINEARIZE_AUTO, &jw, P, G, &next, MSD_ERR_DT},
        {&s, -1.0, &rk4, MSD_LINEARIZE_AUTO, &jw, P, G, &next, MSD_ERR_DT},
        {&s, NAN, &rk4, MSD_LINEARIZE_AUTO, &jw, P, G, &next, MSD_ERR_DT},
        {&s, 0.01, &adaptive, MSD_LINEARIZE_AUTO, &jw, P, G, &next, MSD_ERR_OPTION},
        {&s, 0.01, &bad_method, MSD_LINEARIZE_AUTO, &jw, P, G, &next, MSD_ERR_OPTION},
        {&bad_q, 0.01, &rk4, MSD_LINEARIZE_AUTO, &jw, P, G, &next, MSD_ERR_QUATERNION},
        {&nan_state, 0.01, &rk4, MSD_LINEARIZE_AUTO, &jw, P, G, &next, MSD_ERR_NONFINITE},
        {&s, 1e300, &rk4, MSD_LINEARIZE_AUTO, &jw, P, G, &next, MSD_ERR_NONFINITE},
        {&s, 0.01, &rk4, MSD_LINEARIZE_AUTO, &jw, P, P + 3, &next, MSD_ERR_ALIAS},
        {&s, 0.01, &rk4, MSD_LINEARIZE_AUTO, &jw, P, G, (msd_state *)(void *)jw.T, MSD_ERR_ALIAS},
        {&s, 0.01, &rk4, MSD_LINEARIZE_AUTO, &jw, jw.dk[2], G, &next, MSD_ERR_ALIAS},
        {&s, 0.01, &rk4, bad_linearize, &jw, P, G, &next, MSD_ERR_OPTION},
        {&s, 0.01, &rk4, MSD_LINEARIZE_AUTO, &jw, P, G, (msd_state *)(void *)(P + 5),
         MSD_ERR_ALIAS},
        {&s, 0.01, &rk4, MSD_LINEARIZE_AUTO, &jw, P, G, (msd_state *)(void *)(G + 2),
         MSD_ERR_ALIAS},
        {&s, 0.0, &adaptive, MSD_LINEARIZE_AUTO, &jw, P, G, &next, MSD_ERR_DT},
    };
    for (size_t c = 0; c < sizeof(cases) / sizeof(cases[0]); ++c) {
        memset(P, 0xA5, sizeof(P));
        memset(G, 0xA5, sizeof(G));
        memset(&next, 0xA5, sizeof(next));
        const msd_status st = msd_step_jacobians(&m, cases[c].state, NULL, cases[c].dt,
                                                 cases[c].o, cases[c].how, cases[c].w,
                                                 cases[c].P, cases[c].G, cases[c].next);
        CHECK_MSG(st == cases[c].want, "case %zu: status %d, want %d", c, (int)st,
                  (int)cases[c].want);
        const unsigned char *bytes[3] = {(const unsigned char *)P, (const unsigned char *)G,
                                         (const unsigned char *)&next};
        const size_t sizes[3] = {sizeof(P), sizeof(G), sizeof(next)};
        for (int b = 0; b < 3; ++b) {
            for (size_t i = 0; i < sizes[b]; ++i) {
                if (bytes[b][i] != 0xA5) {
                    CHECK_MSG(0, "case %zu: output %d written", c, b);
                    break;
                }
            }
        }
    }
    /* a model that is not built */
    static msd_model garbage;
    memset(&garbage, 0x5A, sizeof(garbage));
    CHECK_STATUS(msd_step_jacobians(&garbage, &s, NULL, 0.01, NULL, MSD_LINEARIZE_AUTO, &jw, P,
                                    G, NULL),
                 MSD_ERR_MODEL);
    /* a failing load callback: the step's status */
    msd_loads fail;
    msd_loads_zero(&fail);
    fail.callback = failing_callback;
    CHECK_STATUS(msd_step_jacobians(&m, &s, &fail, 0.01, NULL, MSD_LINEARIZE_AUTO, &jw, P, G,
                                    NULL),
                 MSD_ERR_CALLBACK);
    /* the closed form alone does not reach into a callback */
    msd_loads quiet;
    msd_loads_zero(&quiet);
    quiet.callback = quiet_callback;
    memset(P, 0xA5, sizeof(P));
    memset(G, 0xA5, sizeof(G));
    CHECK_STATUS(msd_step_jacobians(&m, &s, &quiet, 0.01, NULL, MSD_LINEARIZE_EXACT, &jw, P, G,
                                    NULL),
                 MSD_ERR_UNSUPPORTED);
    for (size_t i = 0; i < sizeof(P); ++i) {
        if (((const unsigned char *)P)[i] != 0xA5) {
            CHECK_MSG(0, "Phi written at byte %zu", i);
            break;
        }
    }
    for (size_t i = 0; i < sizeof(G); ++i) {
        if (((const unsigned char *)G)[i] != 0xA5) {
            CHECK_MSG(0, "Gamma written at byte %zu", i);
            break;
        }
    }
    CHECK_STATUS(msd_step_jacobians(&m, &s, &quiet, 0.01, NULL, MSD_LINEARIZE_AUTO, &jw, P, G,
                                    NULL),
                 MSD_OK);
}

int main(void)
{
    RUN(step_jacobians_match_differences_of_msd_step);
    RUN(step_jacobians_include_a_load_callback);
    RUN(step_jacobians_with_a_uniform_field);
    RUN(step_jacobians_under_the_joint_controller);
    RUN(bad_input_has_its_status_and_leaves_the_outputs_untouched);
    return tu_result();
}
