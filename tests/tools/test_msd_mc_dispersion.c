/* test_msd_mc_dispersion.c - the msd-mc generator and sampler (tools/msd_mc/dispersion.c):
 * splitmix64 and FNV-1a against their published values, the portable logarithm against libm,
 * the empirical mean and spread of 10^4 draws of every distribution (every truncated-normal
 * method) against the exact moments within 5 standard errors, truncation bounds, independence
 * of parameters, the dispersion-file parser (wildcards, nominal values, order independence)
 * and the sampled inertias (principal moments, rotation, scale). */
#include "test_util.h"

#include "dispersion.h"

#include <stddef.h>
#include "msd_urdf.h"
#include "scenario.h"

#include <stdlib.h>

#define MODELS MSD_TEST_DATA_DIR "/../models"
#define N_SAMPLES 10000
#define PI_ 3.14159265358979323846

static void generator_matches_published_values(void)
{
    /* splitmix64 from state 0: its first outputs are mix(0), mix(gamma), ... */
    CHECK(mc_mix64(0) == UINT64_C(0xE220A8397B1DCDAF));
    CHECK(mc_mix64(UINT64_C(0x9E3779B97F4A7C15)) == UINT64_C(0x6E789E6AA1B965F4));
    /* FNV-1a 64 test vectors */
    CHECK(mc_fnv1a("") == UINT64_C(0xCBF29CE484222325));
    CHECK(mc_fnv1a("a") == UINT64_C(0xAF63DC4C8601EC8C));
    CHECK(mc_fnv1a("foobar") == UINT64_C(0x85944171F73967E8));
    /* the counter-based word is the documented composition */
    const uint64_t w = mc_word(7, 11, 13, 17);
    CHECK(w == mc_mix64(mc_mix64(mc_mix64(mc_mix64(7) ^ 11) ^ 13) ^ 17));
    /* pinned: a change of the generator changes every campaign */
    printf("  mc_word(7, 11, 13, 17) = 0x%016llx\n", (unsigned long long)w);
    CHECK(w == UINT64_C(0x78479341679c87ac));
    /* uniforms are strictly inside (0, 1) */
    CHECK(mc_unit(0) > 0.0 && mc_unit(0) == 0x1p-53);
    CHECK(mc_unit(UINT64_MAX) < 1.0 && mc_unit(UINT64_MAX) == 1.0 - 0x1p-53);
}

static void portable_log_is_within_1_ulp_of_libm(void)
{
    double worst = 0.0;
    for (int i = 0; i < 200000; ++i) {
        /* log-uniform over 1e-300 .. 1e300, plus a dense set near 1 */
        const double u = mc_unit(mc_word(1, (uint64_t)i, 2, 0));
        const double x = i % 2 ? pow(10.0, -300.0 + 600.0 * u) : 0.5 + 1.5 * u;
        const double a = mc_log(x), b = log(x);
        const double ulp = nextafter(fabs(b), INFINITY) - fabs(b);
        const double e = fabs(a - b) / (ulp > 0.0 ? ulp : 1e-300);
        worst = fmax(worst, b == 0.0 ? (a == 0.0 ? 0.0 : 1e9) : e);
    }
    printf("  mc_log: worst error %.2f ulp of libm's log\n", worst);
    CHECK_MSG(worst <= 1.0, "%.3g ulp", worst);
    CHECK(mc_log(1.0) == 0.0);
    CHECK(mc_log(2.0) == log(2.0));
}

/* Exact mean and standard deviation of X. */
static double Phi_upper(double x) /* P(Z > x) */
{
    return 0.5 * erfc(x / sqrt(2.0));
}

static double phi(double x)
{
    return isinf(x) ? 0.0 : exp(-0.5 * x * x) / sqrt(2.0 * PI_);
}

static void exact_moments(const mc_dist *d, double *mean, double *sd)
{
    if (d->kind == MC_UNIFORM) {
        *mean = 0.5 * (d->a + d->b);
        *sd = (d->b - d->a) / sqrt(12.0);
        return;
    }
    if (d->kind == MC_NORMAL) {
        *mean = d->a;
        *sd = d->b;
        return;
    }
    const double al = (d->lo - d->a) / d->b, be = (d->hi - d->a) / d->b;
    /* Z = Phi(be) - Phi(al) without cancellation in either tail */
    const double Z = al >= 0.0 ? Phi_upper(al) - Phi_upper(be)
                               : Phi_upper(-be) - Phi_upper(-al);
    const double pa = phi(al), pb = phi(be);
    const double apa = isinf(al) ? 0.0 : al * pa, bpb = isinf(be) ? 0.0 : be * pb;
    const double m = (pa - pb) / Z;
    *mean = d->a + d->b * m;
    *sd = d->b * sqrt(1.0 + (apa - bpb) / Z - m * m);
}

typedef struct dist_case {
    const char *what;
    int kind;
    double a, b, lo, hi;
    int method; /* expected truncnormal method, -1 if none */
} dist_case;

static void distributions_have_the_requested_mean_and_spread(void)
{
    const dist_case cases[] = {
        {"uniform -0.05 0.05", MC_UNIFORM, -0.05, 0.05, 0, 0, -1},
        {"uniform 3 7", MC_UNIFORM, 3.0, 7.0, 0, 0, -1},
        {"normal 0 0.001", MC_NORMAL, 0.0, 0.001, 0, 0, -1},
        {"normal 10 2", MC_NORMAL, 10.0, 2.0, 0, 0, -1},
        {"truncnormal 0 1 -2 2 (normal rejection)", MC_TRUNCNORMAL, 0.0, 1.0, -2.0, 2.0, 0},
        {"truncnormal 0 1 -0.5 0.5 (uniform)", MC_TRUNCNORMAL, 0.0, 1.0, -0.5, 0.5, 1},
        {"truncnormal 0 0.05 -0.1 0.1", MC_TRUNCNORMAL, 0.0, 0.05, -0.1, 0.1, 0},
        {"truncnormal 0 1 1.5 inf (exponential)", MC_TRUNCNORMAL, 0.0, 1.0, 1.5, INFINITY, 3},
        {"truncnormal 0 1 3 3.2 (one-sided uniform)", MC_TRUNCNORMAL, 0.0, 1.0, 3.0, 3.2, 2},
        {"truncnormal 0 1 2 5 (exponential, bounded)", MC_TRUNCNORMAL, 0.0, 1.0, 2.0, 5.0, 3},
        {"truncnormal 0 1 -inf -2 (mirrored)", MC_TRUNCNORMAL, 0.0, 1.0, -INFINITY, -2.0, 3},
        {"truncnormal 10 2 7 15 (offset)", MC_TRUNCNORMAL, 10.0, 2.0, 7.0, 15.0, 0},
        {"truncnormal 1 0.1 -inf inf", MC_TRUNCNORMAL, 1.0, 0.1, -INFINITY, INFINITY, 0},
        {"truncnormal 0 1 0 0.3 (one-sided uniform at 0)", MC_TRUNCNORMAL, 0.0, 1.0, 0.0, 0.3, 2},
    };
    static double x[N_SAMPLES];
    for (size_t c = 0; c < sizeof(cases) / sizeof(cases[0]); ++c) {
        const dist_case *k = &cases[c];
        mc_dist d;
        memset(&d, 0, sizeof(d));
        d.kind = k->kind;
        d.a = k->a;
        d.b = k->b;
        d.lo = k->lo;
        d.hi = k->hi;
        CHECK_MSG(mc_dist_init(&d) == NULL, "%s", k->what);
        if (k->method >= 0) {
            CHECK_MSG(d.method == k->method, "%s: method %d", k->what, d.method);
        }
        const uint64_t id = mc_fnv1a(k->what);
        double sum = 0.0, lo = INFINITY, hi = -INFINITY;
        for (int i = 0; i < N_SAMPLES; ++i) {
            x[i] = mc_dist_sample(&d, UINT64_C(20261213), (uint64_t)i, id);
            sum += x[i];
            lo = fmin(lo, x[i]);
            hi = fmax(hi, x[i]);
        }
        const double mean = sum / N_SAMPLES;
        double m2 = 0.0, m4 = 0.0;
        for (int i = 0; i < N_SAMPLES; ++i) {
            const double e = x[i] - mean;
            m2 += e * e;
            m4 += e * e * e * e;
        }
        const double sd = sqrt(m2 / (N_SAMPLES - 1));
        m2 /= N_SAMPLES;
        m4 /= N_SAMPLES;
        double mu, sigma;
        exact_moments(&d, &mu, &sigma);
        const double se_mean = sigma / sqrt((double)N_SAMPLES);
        const double se_sd = sqrt(fmax(m4 - m2 * m2, 0.0) / N_SAMPLES) / (2.0 * sigma);
        const double zm = (mean - mu) / se_mean, zs = (sd - sigma) / se_sd;
        printf("  %-48s mean %+.3f SE, std %+.3f SE, range [%.4g, %.4g]\n", k->what, zm, zs,
               lo, hi);
        CHECK_MSG(fabs(zm) < 5.0, "%s: mean %.6g vs %.6g (%.2f SE)", k->what, mean, mu, zm);
        CHECK_MSG(fabs(zs) < 5.0, "%s: std %.6g vs %.6g (%.2f SE)", k->what, sd, sigma, zs);
        if (k->kind == MC_UNIFORM) {
            CHECK(lo >= k->a && hi <= k->b);
        }
        if (k->kind == MC_TRUNCNORMAL) {
            CHECK_MSG(lo >= k->lo && hi <= k->hi, "%s: [%g, %g]", k->what, lo, hi);
        }
    }
    /* sigma 0 is a constant */
    mc_dist d = {MC_NORMAL, 2.5, 0.0, 0, 0, 0, 0, 0, 0, 0};
    CHECK(mc_dist_init(&d) == NULL);
    CHECK(mc_dist_sample(&d, 1, 2, 3) == 2.5);
}

static void streams_of_runs_and_parameters_are_independent(void)
{
    mc_dist d = {MC_UNIFORM, 0.0, 1.0, 0, 0, 0, 0, 0, 0, 0};
    CHECK(mc_dist_init(&d) == NULL);
    const uint64_t a = mc_fnv1a("mass.1"), b = mc_fnv1a("mass.2");
    double sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0, lag = 0, prev = 0.5;
    for (int i = 0; i < N_SAMPLES; ++i) {
        const double x = mc_dist_sample(&d, 9, (uint64_t)i, a) - 0.5;
        const double y = mc_dist_sample(&d, 9, (uint64_t)i, b) - 0.5;
        sx += x;
        sy += y;
        sxx += x * x;
        syy += y * y;
        sxy += x * y;
        lag += x * prev;
        prev = x;
    }
    const double r = (sxy - sx * sy / N_SAMPLES) / sqrt((sxx - sx * sx / N_SAMPLES) *
                                                        (syy - sy * sy / N_SAMPLES));
    const double r_lag = lag / sxx;
    printf("  correlation of two parameters %+.4f, of consecutive runs %+.4f (5/sqrt(N) = %.3f)\n",
           r, r_lag, 5.0 / sqrt((double)N_SAMPLES));
    CHECK(fabs(r) < 5.0 / sqrt((double)N_SAMPLES));
    CHECK(fabs(r_lag) < 5.0 / sqrt((double)N_SAMPLES));
    /* different seeds differ */
    CHECK(mc_dist_sample(&d, 1, 0, a) != mc_dist_sample(&d, 2, 0, a));
}

static msd_model model;
static scenario sc;
static mc_campaign camp, camp2;

static int load(void)
{
    static msd_urdf_parser parser;
    msd_urdf_error err;
    if (msd_urdf_load_file(&parser, MODELS "/four_body.urdf", &model, &err) != MSD_OK) {
        fprintf(stderr, "%s\n", err.message);
        return 0;
    }
    scenario_defaults(&sc);
    const char *text = "angular_velocity 0 0 0.01\n"
                       "control natural 0.5 0.9\ncontrol natural 0.7 1.0 2\n"
                       "control limits 20 0.1 0.05\n"
                       "control point 1 move 0.1 0.2 0.3\ncontrol point 5 step 0 0 0\n"
                       "force 3 0 1  0.5 0 0  0 1 0\ncouple 0 0 2  0 0 0.1\n";
    int line = 0;
    char msg[200];
    const msd_status st = scenario_parse(text, strlen(text), model.n, &sc, &line, msg, sizeof(msg));
    CHECK_MSG(st == MSD_OK, "scenario line %d: %s", line, msg);
    return st == MSD_OK;
}

static msd_status parse(const char *text, mc_campaign *c, char *msg)
{
    int line = 0;
    return mc_parse(text, strlen(text), &model, &sc, c, &line, msg, 200);
}

static int find(const mc_campaign *c, const char *name)
{
    for (int i = 0; i < c->count; ++i) {
        if (strcmp(c->param[i].name, name) == 0) {
            return i;
        }
    }
    return -1;
}

static void parser_expands_wildcards_with_nominal_values(void)
{
    if (!load()) {
        return;
    }
    char msg[200];
    const char *text = "seed 0x10\nruns 40\n"
                       "mass.* rel uniform -0.05 0.05\n"
                       "com.0.* add normal 0 0.001\n"
                       "control.wn.* rel uniform -0.1 0.1\n"
                       "control.u_max.2 rel normal 0 0.1\n"
                       "point.*.t add uniform -0.1 0.1\n"
                       "point.1.* add normal 0 0.01\n"
                       "load.1.p* add normal 0 0.01\n"
                       "load.2.z rel uniform -0.5 0.5\n"
                       "inertia.0.p2 rel truncnormal 0 0.05 -0.1 0.1\n";
    CHECK_STATUS(parse(text, &camp, msg), MSD_OK);
    CHECK(camp.seed == 16 && camp.runs == 40);
    CHECK_MSG(camp.count == 3 + 3 + 3 + 1 + 2 + 3 + 3 + 1 + 1, "%d parameters", camp.count);
    int i = find(&camp, "mass.2");
    CHECK(i >= 0 && camp.param[i].nominal == 15.0 && camp.param[i].mode == MC_REL);
    CHECK(find(&camp, "mass.0") < 0); /* '*' is the links */
    i = find(&camp, "com.0.y");
    CHECK(i >= 0 && camp.param[i].nominal == -0.03);
    i = find(&camp, "control.wn.1");
    CHECK(i >= 0 && camp.param[i].nominal == 0.5);
    i = find(&camp, "control.wn.2");
    CHECK(i >= 0 && camp.param[i].nominal == 0.7); /* the per-joint line wins */
    i = find(&camp, "control.u_max.2");
    CHECK(i >= 0 && camp.param[i].nominal == 20.0);
    i = find(&camp, "point.2.t");
    CHECK(i >= 0 && camp.param[i].nominal == 5.0);
    i = find(&camp, "point.1.3");
    CHECK(i >= 0 && camp.param[i].nominal == 0.3);
    i = find(&camp, "load.1.px");
    CHECK(i >= 0 && camp.param[i].nominal == 0.5);
    i = find(&camp, "load.2.z");
    CHECK(i >= 0 && camp.param[i].nominal == 0.1);
    i = find(&camp, "inertia.0.p2");
    CHECK(i >= 0 && camp.param[i].nominal > 300.0 && camp.param[i].nominal < 400.0);

    /* the same dispersions in another order, with one more: every value is the same */
    const char *text2 = "inertia.0.p2 rel truncnormal 0 0.05 -0.1 0.1\n"
                        "theta.1 add normal 0 0.1\n"
                        "load.2.z rel uniform -0.5 0.5\nload.1.p* add normal 0 0.01\n"
                        "point.1.* add normal 0 0.01\npoint.*.t add uniform -0.1 0.1\n"
                        "control.u_max.2 rel normal 0 0.1\ncontrol.wn.* rel uniform -0.1 0.1\n"
                        "com.0.* add normal 0 0.001\nmass.* rel uniform -0.05 0.05\nseed 16\n";
    CHECK_STATUS(parse(text2, &camp2, msg), MSD_OK);
    CHECK(camp2.count == camp.count + 1);
    double v1[MC_MAX_PARAMS], v2[MC_MAX_PARAMS];
    int same = 1;
    for (uint64_t run = 0; run < 50; ++run) {
        mc_sample_run(&camp, run, v1);
        mc_sample_run(&camp2, run, v2);
        for (int p = 0; p < camp.count; ++p) {
            const int q = find(&camp2, camp.param[p].name);
            same &= q >= 0 && v1[p] == v2[q];
        }
    }
    CHECK_MSG(same, "values depend on the order of the lines or on other parameters");

    /* the sampled scenario: per-joint controller entries, points, loads */
    static msd_body base;
    static msd_link links[MSD_MAX_LINKS];
    static scenario s2;
    mc_sample_run(&camp, 3, v1);
    mc_apply(&camp, v1, &model, &sc, &base, links, &s2);
    CHECK(s2.natural_set[1] && s2.wn[1] == v1[find(&camp, "control.wn.1")] && s2.zeta[1] == 0.9);
    CHECK(s2.limits_set[2] && s2.u_max[2] == v1[find(&camp, "control.u_max.2")] &&
          s2.rate_max[2] == 0.1 && s2.accel_max[2] == 0.05);
    CHECK(!s2.limits_set[1]); /* joint 1 keeps the all-joint limits */
    CHECK(s2.point[1].t == v1[find(&camp, "point.2.t")]);
    CHECK(s2.load[0].point[1] == v1[find(&camp, "load.1.py")]);
    CHECK(links[1].body.mass == v1[find(&camp, "mass.2")]);
    CHECK(base.com[2] == v1[find(&camp, "com.0.z")]);
}

/* Eigenvalues of a symmetric 3x3 matrix (closed form), ascending. */
static void eigenvalues(double A[3][3], double ev[3])
{
    const double p1 = A[0][1] * A[0][1] + A[0][2] * A[0][2] + A[1][2] * A[1][2];
    const double q = (A[0][0] + A[1][1] + A[2][2]) / 3.0;
    const double p2 = (A[0][0] - q) * (A[0][0] - q) + (A[1][1] - q) * (A[1][1] - q) +
                      (A[2][2] - q) * (A[2][2] - q) + 2.0 * p1;
    const double p = sqrt(p2 / 6.0);
    double B[3][3];
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            B[i][j] = (A[i][j] - (i == j ? q : 0.0)) / p;
        }
    }
    const double detB = B[0][0] * (B[1][1] * B[2][2] - B[1][2] * B[2][1]) -
                        B[0][1] * (B[1][0] * B[2][2] - B[1][2] * B[2][0]) +
                        B[0][2] * (B[1][0] * B[2][1] - B[1][1] * B[2][0]);
    const double r = fmax(-1.0, fmin(1.0, detB / 2.0));
    const double phi3 = acos(r) / 3.0;
    ev[2] = q + 2.0 * p * cos(phi3);
    ev[0] = q + 2.0 * p * cos(phi3 + 2.0 * PI_ / 3.0);
    ev[1] = 3.0 * q - ev[0] - ev[2];
}

static void sampled_inertias_are_what_was_asked(void)
{
    char msg[200];
    /* the base inertia is full (products of inertia): principal moments about its axes */
    const char *text = "seed 3\ninertia.0.p1 set uniform 290 295\ninertia.0.p3 rel uniform 0 0.1\n"
                       "inertia.1.rz add uniform -0.3 0.3\ninertia.1.rx add uniform -0.3 0.3\n"
                       "inertia.2.scale rel uniform -0.2 0.2\n";
    CHECK_STATUS(parse(text, &camp, msg), MSD_OK);
    static msd_body base;
    static msd_link links[MSD_MAX_LINKS];
    static scenario s2;
    double v[MC_MAX_PARAMS], ev0[3], ev[3];
    eigenvalues(model.base.inertia, ev0);
    for (uint64_t run = 0; run < 20; ++run) {
        mc_sample_run(&camp, run, v);
        mc_apply(&camp, v, &model, &sc, &base, links, &s2);
        eigenvalues(base.inertia, ev);
        CHECK_CLOSE(ev[0], v[find(&camp, "inertia.0.p1")], 1e-12, 1.0);
        CHECK_CLOSE(ev[1], ev0[1], 1e-12, 1.0);
        CHECK_CLOSE(ev[2], v[find(&camp, "inertia.0.p3")], 1e-12, 1.0);
        CHECK(base.inertia[0][1] == base.inertia[1][0] && base.inertia[1][2] == base.inertia[2][1]);
        /* rotation: same moments, turned axes */
        double e1[3], e10[3];
        eigenvalues(links[0].body.inertia, e1);
        eigenvalues(model.link[0].body.inertia, e10);
        for (int k = 0; k < 3; ++k) {
            CHECK_CLOSE(e1[k], e10[k], 1e-12, 1.0);
        }
        CHECK(fabs(links[0].body.inertia[0][1] - model.link[0].body.inertia[0][1]) > 1e-6);
        /* scale */
        const double s = v[find(&camp, "inertia.2.scale")];
        CHECK(links[1].body.inertia[1][1] == model.link[1].body.inertia[1][1] * s);
        /* the model builds */
        static msd_model m2;
        CHECK_STATUS(msd_model_build(&m2, &base, links, model.n), MSD_OK);
    }
    /* unchanged moments leave the inertia bit for bit */
    CHECK_STATUS(parse("seed 3\ninertia.0.p2 rel normal 0 0\n", &camp, msg), MSD_OK);
    mc_sample_run(&camp, 0, v);
    mc_apply(&camp, v, &model, &sc, &base, links, &s2);
    CHECK(memcmp(base.inertia, model.base.inertia, sizeof(base.inertia)) == 0);
}

static void attitude_dispersion_turns_the_initial_attitude(void)
{
    char msg[200];
    CHECK_STATUS(parse("seed 4\nattitude.* add normal 0 0.1\n", &camp, msg), MSD_OK);
    static msd_body base;
    static msd_link links[MSD_MAX_LINKS];
    static scenario s2;
    double v[MC_MAX_PARAMS];
    for (uint64_t run = 0; run < 20; ++run) {
        mc_sample_run(&camp, run, v);
        mc_apply(&camp, v, &model, &sc, &base, links, &s2);
        const double a = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
        /* sc's attitude is the identity: the result is q(r) = (cos a/2, sin a/2 r/a) */
        CHECK_CLOSE(s2.attitude[0], cos(0.5 * a), 1e-15, 1.0);
        CHECK_CLOSE(s2.attitude[3], sin(0.5 * a) * v[2] / a, 1e-15, 1.0);
    }
}

/* mc_dist_range holds every draw: 10^5 draws of each kind and of every truncated-normal
 * method (both tails, mirrored), none outside; and the bounds are the documented ones. */
static void every_draw_is_within_the_range(void)
{
    const mc_dist cases[] = {
        {MC_UNIFORM, -2.0, 3.0, 0, 0, 0, 0, 0, 0, 0},
        {MC_NORMAL, 1.0, 2.0, 0, 0, 0, 0, 0, 0, 0},
        {MC_NORMAL, 1.0, 0.0, 0, 0, 0, 0, 0, 0, 0},
        {MC_TRUNCNORMAL, 0.0, 1.0, -INFINITY, INFINITY, 0, 0, 0, 0, 0}, /* normal proposal */
        {MC_TRUNCNORMAL, 0.0, 1.0, -0.5, 1.0, 0, 0, 0, 0, 0},           /* uniform, two-sided */
        {MC_TRUNCNORMAL, 0.0, 1.0, 1.0, 1.5, 0, 0, 0, 0, 0},            /* uniform, one-sided */
        {MC_TRUNCNORMAL, 0.0, 1.0, 3.0, INFINITY, 0, 0, 0, 0, 0},       /* exponential */
        {MC_TRUNCNORMAL, 0.0, 1.0, -INFINITY, -3.0, 0, 0, 0, 0, 0},     /* mirrored */
        {MC_TRUNCNORMAL, 5.0, 0.5, -INFINITY, 2.0, 0, 0, 0, 0, 0},      /* far tail, mirrored */
    };
    for (size_t c = 0; c < sizeof(cases) / sizeof(cases[0]); ++c) {
        mc_dist d = cases[c];
        CHECK(mc_dist_init(&d) == NULL);
        double lo = NAN, hi = NAN;
        mc_dist_range(&d, &lo, &hi);
        CHECK_MSG(isfinite(lo) && isfinite(hi) && lo <= hi, "case %zu: [%g, %g]", c, lo, hi);
        int outside = 0;
        for (uint64_t k = 0; k < 100000; ++k) {
            const double x = mc_dist_sample(&d, 77, k, 1234);
            outside += !(x >= lo && x <= hi);
        }
        CHECK_MSG(outside == 0, "case %zu: %d draws outside [%g, %g]", c, outside, lo, hi);
    }
    mc_dist u = {MC_UNIFORM, -2.0, 3.0, 0, 0, 0, 0, 0, 0, 0}, g = {MC_NORMAL, 1.0, 2.0, 0, 0, 0, 0, 0, 0, 0};
    double lo, hi;
    CHECK(mc_dist_init(&u) == NULL && mc_dist_init(&g) == NULL);
    mc_dist_range(&u, &lo, &hi);
    CHECK(lo == -2.0 && hi == 3.0);
    mc_dist_range(&g, &lo, &hi);
    CHECK(lo == 1.0 - 24.0 && hi == 1.0 + 24.0);
    /* a uniform whose width overflows is refused (its draws would be inf) */
    mc_dist w = {MC_UNIFORM, -1e308, 1e308, 0, 0, 0, 0, 0, 0, 0};
    CHECK(mc_dist_init(&w) != NULL);
}

/* The tools' numbers: decimal only. */
static void numbers_are_decimal(void)
{
    const char *const good[] = {"1", "-2.5", "+.5", "5.", "1e3", "1E-3", "-0", "1e999"};
    const double want[] = {1.0, -2.5, 0.5, 5.0, 1000.0, 1e-3, -0.0, INFINITY};
    for (size_t i = 0; i < sizeof(good) / sizeof(good[0]); ++i) {
        double v = NAN;
        CHECK_MSG(scenario_number(good[i], 1, &v) && v == want[i], "'%s' -> %g", good[i], v);
    }
    const char *const bad[] = {"0x1p3", "0X10", "nan", "NAN", "infinity", "INF", "1e", "1e+",
                               ".", "-", "", "1.2.3", "1,5", " 1", "1 ", "e5", "0x", "1f"};
    for (size_t i = 0; i < sizeof(bad) / sizeof(bad[0]); ++i) {
        double v = 42.0;
        CHECK_MSG(!scenario_number(bad[i], 1, &v) && v == 42.0, "'%s' accepted", bad[i]);
    }
    double v = 0.0;
    CHECK(scenario_number("inf", 1, &v) && v == INFINITY);
    CHECK(scenario_number("-inf", 1, &v) && v == -INFINITY);
    CHECK(scenario_number("+inf", 1, &v) && v == INFINITY);
    CHECK(!scenario_number("inf", 0, &v) && !scenario_number("1e999", 0, &v));
}

/* The attitude is normalised at its line: with the plain formula q / |q| where |q|^2 is a
 * normal number (the bits of earlier versions), by the largest component first elsewhere;
 * zero is an error at that line. */
static void attitude_is_normalised_at_its_line(void)
{
    scenario att;
    int line = 0;
    char msg[200];
    const char *t = "attitude 0.9 0.1 -0.2 0.3\n";
    scenario_defaults(&att);
    CHECK_STATUS(scenario_parse(t, strlen(t), 0, &att, &line, msg, sizeof(msg)), MSD_OK);
    const double q[4] = {0.9, 0.1, -0.2, 0.3};
    const double qn = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    for (int i = 0; i < 4; ++i) {
        CHECK(att.attitude[i] == q[i] / qn);
    }
    t = "attitude 1e300 -1e300 0 0\n";
    scenario_defaults(&att);
    CHECK_STATUS(scenario_parse(t, strlen(t), 0, &att, &line, msg, sizeof(msg)), MSD_OK);
    CHECK_CLOSE(att.attitude[0], sqrt(0.5), 1e-15, 1.0);
    CHECK_CLOSE(att.attitude[1], -sqrt(0.5), 1e-15, 1.0);
    CHECK(att.attitude[2] == 0.0 && att.attitude[3] == 0.0);
    t = "attitude 0 3e-320 0 4e-320\n";
    scenario_defaults(&att);
    CHECK_STATUS(scenario_parse(t, strlen(t), 0, &att, &line, msg, sizeof(msg)), MSD_OK);
    CHECK_CLOSE(att.attitude[1], 0.6, 1e-15, 1.0);
    CHECK_CLOSE(att.attitude[3], 0.8, 1e-15, 1.0);
    t = "\n# x\nposition 1 2 3\nattitude 0 -0 0 0\nattitude 1 0 0 0\n";
    scenario_defaults(&att);
    CHECK_STATUS(scenario_parse(t, strlen(t), 0, &att, &line, msg, sizeof(msg)), MSD_ERR_QUATERNION);
    CHECK_MSG(line == 4 && strstr(msg, "zero") != NULL, "line %d: %s", line, msg);
}


/* Names of bodies and joints: scenario_parse_model resolves them against the model (the same
 * scenario as by index), scenario_parse (n only) knows none; a name with digits only is an
 * index. (four_body.urdf: names "base", "link1".., joints "joint1"..; checked first.) */
static void names_resolve_against_the_model(void)
{
    static scenario by_name, by_index;
    int line = 0;
    char msg[200];
    char text[512];
    CHECK(model.n == 3);
    snprintf(text, sizeof(text), "force %s 0 1 0 0 0 0 1 0\ncouple %s 0 1 0 0 1\n"
             "control natural 1 1 %s\n",
             model.link[2].body.name, model.base.name, model.link[1].joint_name);
    CHECK(model.link[2].body.name[0] != '\0' && model.link[1].joint_name[0] != '\0');
    scenario_defaults(&by_name);
    CHECK_STATUS(scenario_parse_model(text, strlen(text), &model, &by_name, &line, msg,
                                      sizeof(msg)), MSD_OK);
    const char *t = "force 3 0 1 0 0 0 0 1 0\ncouple 0 0 1 0 0 1\ncontrol natural 1 1 2\n";
    scenario_defaults(&by_index);
    CHECK_STATUS(scenario_parse(t, strlen(t), 3, &by_index, &line, msg, sizeof(msg)), MSD_OK);
    size_t at = 0;
    while (at < sizeof(by_name) && ((const unsigned char *)&by_name)[at] ==
                                       ((const unsigned char *)&by_index)[at]) {
        ++at;
    }
    CHECK_MSG(at == sizeof(by_name), "the scenarios by name and by index differ at byte %zu", at);
    /* without the model, a name is unknown; with it, a wrong one is */
    scenario_defaults(&by_name);
    CHECK_STATUS(scenario_parse(text, strlen(text), 3, &by_name, &line, msg, sizeof(msg)),
                 MSD_ERR_MISSING);
    CHECK_MSG(line == 1 && strstr(msg, "'force': no body named") == msg, "%d: %s", line, msg);
    t = "\ncontrol limits 1 1 1 nope\n";
    scenario_defaults(&by_name);
    CHECK_STATUS(scenario_parse_model(t, strlen(t), &model, &by_name, &line, msg, sizeof(msg)),
                 MSD_ERR_MISSING);
    CHECK_MSG(line == 2 && strstr(msg, "'control limits': no joint named 'nope'") == msg, "%s", msg);
    CHECK_STATUS(scenario_parse_model(t, strlen(t), NULL, &by_name, &line, msg, sizeof(msg)),
                 MSD_ERR_NULL);
    /* two bodies of one name: ambiguous, at its line */
    static msd_model dup;
    msd_link links[3];
    for (int k = 0; k < 3; ++k) {
        links[k] = model.link[k];
    }
    snprintf(links[2].body.name, sizeof(links[2].body.name), "%s", links[0].body.name);
    CHECK_STATUS(msd_model_build(&dup, &model.base, links, 3), MSD_OK);
    snprintf(text, sizeof(text), "force %s 0 1 0 0 0 0 1 0\n", links[0].body.name);
    CHECK_STATUS(scenario_parse_model(text, strlen(text), &dup, &by_name, &line, msg, sizeof(msg)),
                 MSD_ERR_OPTION);
    CHECK_MSG(strstr(msg, "is ambiguous: bodies 1 and 3 have it") != NULL, "%s", msg);
    /* dispersion parameters by name are those of the index */
    snprintf(text, sizeof(text), "seed 3\ntheta.%s add uniform 0 1\nmass.%s rel uniform 0 1\n",
             model.link[1].joint_name, model.link[2].body.name);
    CHECK_STATUS(parse(text, &camp, msg), MSD_OK);
    CHECK(camp.count == 2 && strcmp(camp.param[0].name, "theta.2") == 0 &&
          strcmp(camp.param[1].name, "mass.3") == 0);
}

/* The orbit, wheel and event parameters (issue 18): names, nominal values from the scenario,
 * the sampled scenario; the tumble rate |W| scales W and keeps its direction; the wildcard
 * over events takes only the events that have the field; a field the event lacks, a missing
 * orbit or wheel, a zero W are errors at the line. */
static void orbit_wheel_and_event_parameters(void)
{
    static scenario so;
    scenario_defaults(&so);
    const char *text = "form orbit\ngravity point\norbit altitude 500e3 0.001 51.6 40 0 30\n"
                       "wheel 1 0 0 0.1 1e-4\nwheel 0 1 0 0.2 1e-4 5\n"
                       "capture 10 3 150 0 0 0.4 20 25 15 0 0 0 0 0 0.1 -0.02 0 0 0.03 0 0.04\n"
                       "mass_change 20 5 0 2\n";
    int line = 0;
    char msg[200];
    CHECK_STATUS(scenario_parse_model(text, strlen(text), &model, &so, &line, msg, sizeof(msg)),
                 MSD_OK);
    const char *disp = "seed 5\n"
                       "orbit.a add normal 0 1000\norbit.i add uniform -0.1 0.1\n"
                       "wheel.*.inertia rel uniform -0.1 0.1\nwheel.2.speed add normal 0 1\n"
                       "event.*.t add uniform -1 1\nevent.1.mass rel uniform -0.2 0.2\n"
                       "event.1.w rel uniform -0.5 0.5\nevent.*.rate rel uniform -0.1 0.1\n"
                       "event.1.vx add normal 0 0.001\n";
    CHECK_STATUS(mc_parse(disp, strlen(disp), &model, &so, &camp, &line, msg, sizeof(msg)), MSD_OK);
    CHECK_MSG(camp.count == 2 + 2 + 1 + 2 + 1 + 1 + 1 + 1, "%d parameters", camp.count);
    int i = find(&camp, "orbit.a");
    CHECK(i >= 0 && camp.param[i].nominal == 500e3);
    i = find(&camp, "orbit.i");
    CHECK(i >= 0 && camp.param[i].nominal == 51.6);
    i = find(&camp, "wheel.2.inertia");
    CHECK(i >= 0 && camp.param[i].nominal == 0.2);
    i = find(&camp, "wheel.2.speed");
    CHECK(i >= 0 && camp.param[i].nominal == 5.0);
    CHECK(find(&camp, "event.1.t") >= 0 && find(&camp, "event.2.t") >= 0);
    i = find(&camp, "event.1.w");
    CHECK(i >= 0 && camp.param[i].nominal == 0.05); /* |(0.03, 0, 0.04)| */
    CHECK(find(&camp, "event.2.rate") >= 0 && find(&camp, "event.1.rate") < 0);
    static msd_body base;
    static msd_link links[MSD_MAX_LINKS];
    static scenario s2;
    double v[MC_MAX_PARAMS];
    mc_sample_run(&camp, 7, v);
    mc_apply(&camp, v, &model, &so, &base, links, &s2);
    CHECK(s2.orbit_a == v[find(&camp, "orbit.a")] && s2.orbit_i == v[find(&camp, "orbit.i")]);
    CHECK(s2.orbit_e == 0.001 && s2.orbit_node == 40.0);
    CHECK(s2.wheel_inertia[0] == v[find(&camp, "wheel.1.inertia")]);
    CHECK(s2.wheel_speed[1] == v[find(&camp, "wheel.2.speed")]);
    CHECK(s2.event[0].t == v[find(&camp, "event.1.t")] && s2.event[1].t == v[find(&camp, "event.2.t")]);
    CHECK(s2.event[0].props.mass == v[find(&camp, "event.1.mass")]);
    CHECK(s2.event[0].props.inertia[1][1] == 25.0);
    CHECK(s2.event[0].v[0] == v[find(&camp, "event.1.vx")]);
    CHECK(s2.event[1].rate == v[find(&camp, "event.2.rate")]);
    const double rate = v[find(&camp, "event.1.w")];
    const double *w = s2.event[0].w;
    CHECK_CLOSE(sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]), rate, 1e-15, 1.0);
    CHECK_CLOSE(w[0] / w[2], 0.75, 1e-15, 1.0);
    CHECK(w[1] == 0.0 && rate != 0.05);
    /* errors at their line */
    const struct {
        const char *text, *expect;
    } bad[] = {
        {"seed 1\nevent.2.w add normal 0 1\n", "'event.2.w': event 2 is a mass_change: it has no such value"},
        {"seed 1\nevent.1.duration add normal 0 1\n", "'event.1.duration': event 1 is a capture"},
        {"seed 1\nevent.3.t add normal 0 1\n", "'event.3.t': event must be 1..2 (the scenario's) or *"},
        {"seed 1\nwheel.3.inertia add normal 0 1\n", "'wheel.3.inertia': wheel must be 1..2"},
        {"seed 1\nwheel.1.axis add normal 0 1\n", "'wheel.1.axis': expected wheel.WHEEL.inertia|friction|speed"},
        {"seed 1\norbit.raan add normal 0 1\n", "'orbit.raan': expected orbit.a|e|i|node|arg|nu"},
        {"seed 1\nevent.*.duration add normal 0 1\nevent.*.wx add normal 0 1\n"
         "event.*.w add normal 0 1\n", NULL},
    };
    for (size_t k = 0; k < sizeof(bad) / sizeof(bad[0]); ++k) {
        const msd_status st = mc_parse(bad[k].text, strlen(bad[k].text), &model, &so, &camp, &line,
                                       msg, sizeof(msg));
        if (bad[k].expect == NULL) {
            CHECK_MSG(st == MSD_OK, "case %zu: %s", k, msg);
            CHECK(camp.count == 3);
            continue;
        }
        CHECK_MSG(st != MSD_OK && line == 2 && strstr(msg, bad[k].expect) != NULL,
                  "case %zu: line %d '%s'", k, line, msg);
    }
    /* the base scenario of load() has no orbit, wheel or event */
    const struct {
        const char *text, *expect;
    } none[] = {
        {"seed 1\norbit.e add normal 0 0.01\n", "'orbit.e': the scenario has no 'orbit' line"},
        {"seed 1\nwheel.*.speed add normal 0 1\n", "the scenario has no 'wheel' line"},
        {"seed 1\nevent.1.t add normal 0 1\n", "the scenario has no capture, release or mass_change line"},
    };
    for (size_t k = 0; k < sizeof(none) / sizeof(none[0]); ++k) {
        CHECK(parse(none[k].text, &camp, msg) != MSD_OK && strstr(msg, none[k].expect) != NULL);
    }
    /* a capture without tumble: |W| has no direction */
    scenario_defaults(&so);
    const char *still = "capture 1 3 1 0 0 0 1 1 1 0 0 0 0 0 0 0 0 0 0 0 0\n";
    CHECK_STATUS(scenario_parse_model(still, strlen(still), &model, &so, &line, msg, sizeof(msg)),
                 MSD_OK);
    const char *wdisp = "seed 1\nevent.1.w add normal 0 1\n";
    CHECK(mc_parse(wdisp, strlen(wdisp), &model, &so, &camp, &line, msg, sizeof(msg)) ==
              MSD_ERR_OPTION && strstr(msg, "W is zero") != NULL);
}

int main(void)
{
    RUN(generator_matches_published_values);
    RUN(portable_log_is_within_1_ulp_of_libm);
    RUN(distributions_have_the_requested_mean_and_spread);
    RUN(streams_of_runs_and_parameters_are_independent);
    RUN(parser_expands_wildcards_with_nominal_values);
    RUN(sampled_inertias_are_what_was_asked);
    RUN(attitude_dispersion_turns_the_initial_attitude);
    RUN(every_draw_is_within_the_range);
    RUN(numbers_are_decimal);
    RUN(attitude_is_normalised_at_its_line);
    RUN(names_resolve_against_the_model);
    RUN(orbit_wheel_and_event_parameters);
    return TU_RESULT();
}
