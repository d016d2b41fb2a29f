/* test_extreme.c - near-singular and extreme models: a 1e-6 kg link at the tip of a 1e4 kg
 * system, 1e-9 m offsets, a base spinning at 1e6 rad/s. The library either integrates them
 * accurately (checked against the independent oracle and against conservation laws) or returns
 * a clear status; never garbage. */
#include "oracle.h"
#include "test_util.h"

static void to_oracle(const msd_model *m, orc_model *o)
{
    memset(o, 0, sizeof(*o));
    o->n = m->n;
    for (int k = 0; k <= m->n; ++k) {
        const msd_body *b = k == 0 ? &m->base : &m->link[k - 1].body;
        o->mass[k] = b->mass;
        memcpy(o->com[k], b->com, sizeof(b->com));
        memcpy(o->inertia[k], b->inertia, sizeof(b->inertia));
        if (k > 0) {
            memcpy(o->b[k], m->link[k - 1].b, sizeof(o->b[k]));
            memcpy(o->q[k], m->link[k - 1].q, sizeof(o->q[k]));
            memcpy(o->axis[k], m->link[k - 1].axis, sizeof(o->axis[k]));
        }
    }
}

/* Relative difference of the rates recovered by msd from the oracle's momenta. */
static double rates_error(const msd_model *m, const msd_state *s, const msd_rates *v)
{
    orc_model o;
    to_oracle(m, &o);
    const int dof = 6 + m->n;
    double V[ORC_MAX_DOF], p[ORC_MAX_DOF];
    memcpy(V, v->v_base, sizeof(v->v_base));
    memcpy(V + 3, v->w_base, sizeof(v->w_base));
    memcpy(V + 6, v->thetadot, sizeof(double) * (size_t)m->n);
    orc_momentum(&o, s->theta, V, p);
    msd_state so = *s;
    memcpy(so.P0, p, sizeof(so.P0));
    memcpy(so.H0, p + 3, sizeof(so.H0));
    memcpy(so.Ha, p + 6, sizeof(double) * (size_t)m->n);
    msd_rates r;
    msd_work w;
    if (msd_rates_get(m, &so, &w, &r) != MSD_OK) {
        return INFINITY;
    }
    double Vr[ORC_MAX_DOF], err = 0.0, scale = 0.0;
    memcpy(Vr, r.v_base, sizeof(r.v_base));
    memcpy(Vr + 3, r.w_base, sizeof(r.w_base));
    memcpy(Vr + 6, r.thetadot, sizeof(double) * (size_t)m->n);
    for (int i = 0; i < dof; ++i) {
        err = fmax(err, fabs(Vr[i] - V[i]));
        scale = fmax(scale, fabs(V[i]));
    }
    return err / scale;
}

static void conserved(const msd_model *m, msd_state *s, double dt, int steps,
                      const msd_step_options *o, double *dp, double *dT, double *travel)
{
    msd_work w;
    double p0[3], h0[3], p1[3], h1[3], T0, T1;
    const msd_state s0 = *s;
    CHECK_STATUS(msd_momentum_inertial(m, s, p0, h0), MSD_OK);
    CHECK_STATUS(msd_kinetic_energy(m, s, &w, &T0), MSD_OK);
    for (int i = 0; i < steps; ++i) {
        CHECK_STATUS(msd_step(m, s, NULL, dt, o, &w, NULL), MSD_OK);
    }
    CHECK_STATUS(msd_momentum_inertial(m, s, p1, h1), MSD_OK);
    CHECK_STATUS(msd_kinetic_energy(m, s, &w, &T1), MSD_OK);
    double d = 0.0, sc = 1e-300;
    for (int i = 0; i < 3; ++i) {
        d = fmax(d, fmax(fabs(p1[i] - p0[i]), fabs(h1[i] - h0[i])));
        sc = fmax(sc, fmax(fabs(p0[i]), fabs(h0[i])));
    }
    *dp = d / sc;
    *dT = fabs(T1 - T0) / T0;
    double tr = 0.0;
    for (int k = 0; k < m->n; ++k) {
        tr = fmax(tr, fabs(s->theta[k] - s0.theta[k]));
    }
    *travel = tr;
}

/* A 1e-6 kg tip link on a 1e4 kg base with 1e2 kg links: rates exact to 1e-9 relative against
 * the oracle, with both rate methods; the tiny link's own rate is right too; momentum and
 * energy conserved over a run in which it moves. */
static void tiny_tip_link_on_heavy_system_is_accurate(void)
{
    tu_rng r = {61};
    msd_body base;
    msd_link links[4];
    tu_random_model(&r, 4, TU_AXES_RANDOM, &base, links);
    base.mass = 1e4;
    tu_random_inertia(&r, base.mass, base.inertia);
    for (int k = 0; k < 3; ++k) {
        links[k].body.mass = 100.0;
        tu_random_inertia(&r, 100.0, links[k].body.inertia);
    }
    links[3].body.mass = 1e-6;
    tu_random_inertia(&r, 1e-6, links[3].body.inertia);
    msd_model m;
    CHECK_STATUS(msd_model_build(&m, &base, links, 4), MSD_OK);
    const double pos[3] = {0, 0, 0}, q[4] = {1, 0, 0, 0}, th[4] = {0.3, -0.4, 0.5, 1.0};
    msd_rates v;
    tu_random_rates(&r, 4, 0.2, &v);
    v.thetadot[3] = 2.0; /* the tiny link spins on its joint */
    for (int method = MSD_RATES_CHOLESKY; method <= MSD_RATES_ARTICULATED; ++method) {
        CHECK_STATUS(msd_model_set_rates_method(&m, (msd_rates_method)method), MSD_OK);
        msd_state s;
        CHECK_STATUS(msd_state_set(&m, pos, q, th, &v, 0.0, &s), MSD_OK);
        const double e = rates_error(&m, &s, &v);
        printf("  tiny tip link, method %d: rates vs oracle %.2e\n", method, e);
        CHECK_MSG(e < 1e-9, "rates error %.3g", e);
        double dp, dT, travel;
        conserved(&m, &s, 1e-3, 2000, NULL, &dp, &dT, &travel);
        CHECK_MSG(dp < 1e-10 && dT < 1e-8, "drift p/h %.3g, T %.3g", dp, dT);
        CHECK(travel > 1.0);
    }
}

/* Offsets of 1e-9 m (joints nearly coincident): exact against the oracle and conserving. */
static void nanometre_offsets_are_accurate(void)
{
    tu_rng r = {62};
    msd_body base;
    msd_link links[3];
    tu_random_model(&r, 3, TU_AXES_MIXED, &base, links);
    for (int k = 0; k < 3; ++k) {
        for (int i = 0; i < 3; ++i) {
            links[k].b[i] *= 1e-9;
            links[k].body.com[i] *= 1e-9;
        }
    }
    msd_model m;
    CHECK_STATUS(msd_model_build(&m, &base, links, 3), MSD_OK);
    const double pos[3] = {0, 0, 0}, q[4] = {1, 0, 0, 0}, th[3] = {0.3, -0.4, 0.5};
    msd_rates v;
    tu_random_rates(&r, 3, 0.5, &v);
    msd_state s;
    CHECK_STATUS(msd_state_set(&m, pos, q, th, &v, 0.0, &s), MSD_OK);
    const double e = rates_error(&m, &s, &v);
    printf("  1e-9 m offsets: rates vs oracle %.2e\n", e);
    CHECK_MSG(e < 1e-10, "rates error %.3g", e);
    double dp, dT, travel;
    conserved(&m, &s, 1e-3, 2000, NULL, &dp, &dT, &travel);
    CHECK_MSG(dp < 1e-10 && dT < 1e-9, "drift p/h %.3g, T %.3g", dp, dT);
    CHECK(travel > 0.1);
}

/* A base spinning at 1e6 rad/s about its major axis with a small arm: the derivative is exact
 * against the oracle (relative 1e-10 of its own scale), and adaptive RK45 at a 1e-8 s step
 * keeps the energy to 1e-9 over a thousand turns' worth of steps; with a far too long step the
 * sub-step cap is reported rather than garbage returned silently. */
static void megaradian_per_second_spin_is_handled(void)
{
    tu_rng r = {63};
    msd_body base;
    msd_link links[2];
    tu_random_model(&r, 2, TU_AXES_ALIGNED, &base, links);
    memset(base.inertia, 0, sizeof(base.inertia));
    base.inertia[0][0] = 300.0;
    base.inertia[1][1] = 350.0;
    base.inertia[2][2] = 500.0;
    msd_model m;
    CHECK_STATUS(msd_model_build(&m, &base, links, 2), MSD_OK);
    const double pos[3] = {0, 0, 0}, q[4] = {1, 0, 0, 0}, th[2] = {0.2, 0.1};
    msd_rates v;
    memset(&v, 0, sizeof(v));
    v.w_base[2] = 1e6;
    v.w_base[0] = 1.0;
    msd_state s;
    CHECK_STATUS(msd_state_set(&m, pos, q, th, &v, 0.0, &s), MSD_OK);
    const double e = rates_error(&m, &s, &v);
    printf("  1e6 rad/s spin: rates vs oracle %.2e\n", e);
    CHECK_MSG(e < 1e-10, "rates error %.3g", e);
    msd_step_options o = msd_step_options_default();
    o.method = MSD_RK45;
    o.adaptive = 1;
    o.tol = 1e-12;
    o.max_substeps = 50;
    double dp, dT, travel;
    conserved(&m, &s, 1e-8, 2000, &o, &dp, &dT, &travel);
    printf("  1e6 rad/s spin, 2000 steps of 1e-8 s: momentum drift %.2e, energy %.2e\n", dp, dT);
    CHECK_MSG(dp < 1e-9 && dT < 1e-9, "drift p/h %.3g, T %.3g", dp, dT);
    /* one step of 1 ms is 1000 rad of spin: the cap is reported (or the step diverges and the
     * state is left alone); never a silently wrong state with MSD_OK and no cap flag */
    msd_work w;
    msd_step_info info;
    msd_state before = s;
    o.max_substeps = 4;
    const msd_status st = msd_step(&m, &s, NULL, 1e-3, &o, &w, &info);
    CHECK(st == MSD_OK || st == MSD_ERR_NONFINITE || st == MSD_ERR_SINGULAR);
    if (st == MSD_OK) {
        CHECK(info.cap_hit == 1 && info.err_norm > 1.0);
    } else {
        CHECK(memcmp(&before, &s, sizeof(s)) == 0);
    }
}

int main(void)
{
    RUN(tiny_tip_link_on_heavy_system_is_accurate);
    RUN(nanometre_offsets_are_accurate);
    RUN(megaradian_per_second_spin_is_handled);
    return TU_RESULT();
}
