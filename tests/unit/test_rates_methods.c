/* test_rates_methods.c - the two ways of recovering rates from momenta (Cholesky of the formed
 * mass matrix; the O(N) articulated-body factorisation) agree to 1e-12 on random models, give
 * the same derivatives and trajectories, and AUTO picks by N. */
#include "test_util.h"

static double rel_diff_rates(const msd_rates *a, const msd_rates *b, int n)
{
    double d = 0.0, s = 1e-300;
    for (int i = 0; i < 3; ++i) {
        d = fmax(d, fmax(fabs(a->v_base[i] - b->v_base[i]), fabs(a->w_base[i] - b->w_base[i])));
        s = fmax(s, fmax(fabs(a->v_base[i]), fabs(a->w_base[i])));
    }
    for (int k = 0; k < n; ++k) {
        d = fmax(d, fabs(a->thetadot[k] - b->thetadot[k]));
        s = fmax(s, fabs(a->thetadot[k]));
    }
    return d / s;
}

static double rel_diff_momentum_rates(const msd_state *a, const msd_state *b, int n)
{
    double d = 0.0, s = 1e-300;
    for (int i = 0; i < 3; ++i) {
        d = fmax(d, fmax(fabs(a->P0[i] - b->P0[i]), fabs(a->H0[i] - b->H0[i])));
        s = fmax(s, fmax(fabs(a->P0[i]), fabs(a->H0[i])));
    }
    for (int k = 0; k < n; ++k) {
        d = fmax(d, fabs(a->Ha[k] - b->Ha[k]));
        s = fmax(s, fabs(a->Ha[k]));
    }
    return d / s;
}

static void articulated_and_cholesky_rates_agree(void)
{
    tu_rng r = {4242};
    double worst_v = 0.0, worst_d = 0.0;
    for (int n = 0; n <= MSD_MAX_LINKS; ++n) {
        for (int axes = 0; axes < 4; ++axes) {
            msd_model m;
            msd_state s;
            CHECK(tu_random_system(&r, n, axes, 1.0, &m, &s));
            msd_loads ld;
            msd_loads_zero(&ld);
            for (int k = 0; k < n; ++k) {
                ld.u[k] = tu_uniform(&r, -3.0, 3.0);
            }
            const double pt[3] = {0.2, -0.1, 0.3}, f[3] = {1.0, -2.0, 4.0};
            CHECK_STATUS(msd_loads_add_force(&ld, &m, n, pt, f), MSD_OK);
            msd_rates rc, ra;
            msd_state dc, da;
            msd_work w;
            CHECK_STATUS(msd_model_set_rates_method(&m, MSD_RATES_CHOLESKY), MSD_OK);
            CHECK_STATUS(msd_rates_get(&m, &s, &w, &rc), MSD_OK);
            CHECK_STATUS(msd_derivatives(&m, &s, &ld, &w, &dc), MSD_OK);
            CHECK_STATUS(msd_model_set_rates_method(&m, MSD_RATES_ARTICULATED), MSD_OK);
            CHECK_STATUS(msd_rates_get(&m, &s, &w, &ra), MSD_OK);
            CHECK_STATUS(msd_derivatives(&m, &s, &ld, &w, &da), MSD_OK);
            const double dv = rel_diff_rates(&rc, &ra, n), dd = rel_diff_momentum_rates(&dc, &da, n);
            CHECK_MSG(dv < 1e-12 && dd < 1e-12, "n=%d axes=%d: rates %.2e derivatives %.2e", n,
                      axes, dv, dd);
            worst_v = fmax(worst_v, dv);
            worst_d = fmax(worst_d, dd);
        }
    }
    printf("  worst relative difference: rates %.2e, momentum derivatives %.2e\n", worst_v,
           worst_d);
}

static void articulated_trajectory_matches_cholesky(void)
{
    tu_rng r = {777};
    msd_model m;
    msd_state a, b;
    CHECK(tu_random_system(&r, 12, TU_AXES_RANDOM, 0.5, &m, &a));
    b = a;
    msd_work w;
    CHECK_STATUS(msd_model_set_rates_method(&m, MSD_RATES_CHOLESKY), MSD_OK);
    for (int i = 0; i < 1000; ++i) {
        CHECK_STATUS(msd_step(&m, &a, NULL, 1e-3, NULL, &w, NULL), MSD_OK);
    }
    CHECK_STATUS(msd_model_set_rates_method(&m, MSD_RATES_ARTICULATED), MSD_OK);
    for (int i = 0; i < 1000; ++i) {
        CHECK_STATUS(msd_step(&m, &b, NULL, 1e-3, NULL, &w, NULL), MSD_OK);
    }
    double d = 0.0;
    for (int k = 0; k < m.n; ++k) {
        d = fmax(d, fabs(a.theta[k] - b.theta[k]));
    }
    CHECK_MSG(d < 1e-11, "theta differs by %.3g after 1 s", d);
}

static void auto_method_picks_by_link_count(void)
{
    tu_rng r = {9};
    for (int n = 0; n <= MSD_MAX_LINKS; ++n) {
        msd_model m;
        msd_state s;
        CHECK(tu_random_system(&r, n, TU_AXES_RANDOM, 0.1, &m, &s));
        const msd_rates_method expect =
            n >= MSD_ARTICULATED_FROM_N ? MSD_RATES_ARTICULATED : MSD_RATES_CHOLESKY;
        CHECK(m.rates_method == expect);
        CHECK_STATUS(msd_model_set_rates_method(&m, MSD_RATES_CHOLESKY), MSD_OK);
        CHECK_STATUS(msd_model_set_rates_method(&m, MSD_RATES_AUTO), MSD_OK);
        CHECK(m.rates_method == expect);
    }
    msd_model m;
    msd_state s;
    CHECK(tu_random_system(&r, 3, TU_AXES_RANDOM, 0.1, &m, &s));
    const msd_model before = m;
    CHECK_STATUS(msd_model_set_rates_method(&m, (msd_rates_method)7), MSD_ERR_OPTION);
    CHECK(memcmp(&before, &m, sizeof(m)) == 0);
    CHECK_STATUS(msd_model_set_rates_method(NULL, MSD_RATES_AUTO), MSD_ERR_NULL);
}

/* The axial inertias are the diagonal of the joint block of the mass matrix. */
static void axial_inertias_are_the_mass_matrix_diagonal(void)
{
    tu_rng r = {31};
    for (int n = 1; n <= MSD_MAX_LINKS; n += 3) {
        msd_model m;
        msd_state s;
        CHECK(tu_random_system(&r, n, TU_AXES_MIXED, 0.1, &m, &s));
        double Ja[MSD_MAX_LINKS], M[MSD_MAX_DOF * MSD_MAX_DOF];
        CHECK_STATUS(msd_axial_inertias(&m, &s, NULL, Ja), MSD_OK);
        CHECK_STATUS(msd_mass_matrix(&m, &s, NULL, M), MSD_OK);
        const int dof = 6 + n;
        for (int k = 0; k < n; ++k) {
            CHECK_CLOSE(Ja[k], M[(6 + k) * dof + 6 + k], 1e-15, 1e-300);
        }
    }
}

/* A load callback sees the evaluation's J^a on the Cholesky path (NULL on the articulated
 * one), equal to msd_axial_inertias at the stage's angles. */
typedef struct ja_probe {
    int calls, with_ja;
    double worst;
} ja_probe;

static int probe_ja(const msd_model *m, const msd_state *s, const msd_rates *v,
                    const double *Ja, msd_loads *ld, void *user)
{
    (void)v;
    (void)ld;
    ja_probe *p = user;
    p->calls++;
    if (Ja != NULL) {
        double expect[MSD_MAX_LINKS];
        if (msd_axial_inertias(m, s, NULL, expect) != MSD_OK) {
            return 1;
        }
        p->with_ja++;
        for (int k = 0; k < m->n; ++k) {
            p->worst = fmax(p->worst, fabs(expect[k] - Ja[k]) / expect[k]);
        }
    }
    return 0;
}

static void callback_sees_the_evaluations_axial_inertias(void)
{
    tu_rng r = {77};
    msd_model m;
    msd_state s;
    CHECK(tu_random_system(&r, 6, TU_AXES_RANDOM, 0.3, &m, &s));
    ja_probe p = {0, 0, 0.0};
    msd_loads ld;
    msd_loads_zero(&ld);
    ld.callback = probe_ja;
    ld.user = &p;
    msd_work w;
    CHECK_STATUS(msd_model_set_rates_method(&m, MSD_RATES_CHOLESKY), MSD_OK);
    CHECK_STATUS(msd_step(&m, &s, &ld, 0.01, NULL, &w, NULL), MSD_OK);
    CHECK(p.calls == 4 && p.with_ja == 4);
    CHECK_MSG(p.worst < 1e-15, "J^a differs by %.3g", p.worst);
    CHECK_STATUS(msd_model_set_rates_method(&m, MSD_RATES_ARTICULATED), MSD_OK);
    CHECK_STATUS(msd_step(&m, &s, &ld, 0.01, NULL, &w, NULL), MSD_OK);
    CHECK(p.calls == 8 && p.with_ja == 4);
}

int main(void)
{
    RUN(callback_sees_the_evaluations_axial_inertias);
    RUN(axial_inertias_are_the_mass_matrix_diagonal);
    RUN(articulated_and_cholesky_rates_agree);
    RUN(articulated_trajectory_matches_cholesky);
    RUN(auto_method_picks_by_link_count);
    return TU_RESULT();
}
