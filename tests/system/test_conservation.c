/* test_conservation.c - conservation laws and the order of RK4: with no loads the inertial
 * momenta and the kinetic energy are constant; joint torques alone keep the momenta and change
 * the energy by exactly their work; and the system really moves while this holds. */
#include "test_util.h"

typedef struct invariants {
    double p[3], h[3], T;
} invariants;

static invariants measure(const msd_model *m, const msd_state *s, msd_work *w)
{
    invariants iv;
    CHECK_STATUS(msd_momentum_inertial(m, s, iv.p, iv.h), MSD_OK);
    CHECK_STATUS(msd_kinetic_energy(m, s, w, &iv.T), MSD_OK);
    return iv;
}

static double max_change(const invariants *a, const invariants *b, double *dT)
{
    double d = 0.0;
    for (int i = 0; i < 3; ++i) {
        d = fmax(d, fabs(a->p[i] - b->p[i]));
        d = fmax(d, fabs(a->h[i] - b->h[i]));
    }
    *dT = fabs(a->T - b->T);
    return d;
}

static double angle_travel(const msd_state *a, const msd_state *b, int n)
{
    double d = 0.0;
    for (int k = 0; k < n; ++k) {
        d = fmax(d, fabs(a->theta[k] - b->theta[k]));
    }
    double dq = 0.0;
    for (int i = 0; i < 4; ++i) {
        dq = fmax(dq, fabs(a->q_base[i] - b->q_base[i]));
    }
    return fmax(d, dq);
}

/* With no loads, RK4 at a moderate step keeps p, h and T to integration accuracy, and the
 * joint angles and attitude change by a visible amount (the test is not passing by stillness). */
static void momentum_and_energy_are_conserved_without_loads(void)
{
    tu_rng r = {101};
    for (int n = 0; n <= MSD_MAX_LINKS; n += (n < 4 ? 1 : 4)) {
        for (int axes = 0; axes < 3; ++axes) {
            msd_model m;
            msd_state s;
            msd_work w;
            CHECK(tu_random_system(&r, n, axes, 0.3, &m, &s));
            const msd_state s0 = s;
            const invariants a = measure(&m, &s, &w);
            for (int i = 0; i < 2000; ++i) {
                CHECK_STATUS(msd_step(&m, &s, NULL, 1e-3, NULL, &w, NULL), MSD_OK);
            }
            const invariants b = measure(&m, &s, &w);
            double dT;
            const double dph = max_change(&a, &b, &dT);
            double scale = 1.0;
            for (int i = 0; i < 3; ++i) {
                scale = fmax(scale, fmax(fabs(a.p[i]), fabs(a.h[i])));
            }
            CHECK_MSG(dph <= 1e-9 * scale, "n=%d axes=%d momentum change %.3g (scale %.3g)", n,
                      axes, dph, scale);
            CHECK_MSG(dT <= 1e-9 * fmax(1.0, a.T), "n=%d axes=%d energy change %.3g of %.3g", n,
                      axes, dT, a.T);
            CHECK_MSG(angle_travel(&s0, &s, n) > 0.05, "n=%d: nothing moved", n);
            CHECK_CLOSE(s.t, 2.0, 1e-12, 1.0); /* 2000 additions of 1e-3 */
        }
    }
}

/* Error after T seconds with step h, against a run at h/16 (a reference 16^4 times finer). */
static double rk4_error(const msd_model *m, const msd_state *s0, double h, double T,
                        const msd_state *ref)
{
    msd_state s = *s0;
    msd_work w;
    const int steps = (int)lround(T / h);
    for (int i = 0; i < steps; ++i) {
        if (msd_step(m, &s, NULL, h, NULL, &w, NULL) != MSD_OK) {
            return INFINITY;
        }
    }
    double e = 0.0;
    for (int k = 0; k < m->n; ++k) {
        e = fmax(e, fabs(s.theta[k] - ref->theta[k]));
        e = fmax(e, fabs(s.Ha[k] - ref->Ha[k]) / 10.0);
    }
    for (int i = 0; i < 4; ++i) {
        e = fmax(e, fabs(s.q_base[i] - ref->q_base[i]));
    }
    return e;
}

/* The RK4 global error falls at fourth order: the slope of log(error) against log(h), measured
 * on h = 0.08, 0.04, 0.02, 0.01, lies in [3.7, 4.3]. */
static void rk4_error_falls_at_fourth_order(void)
{
    tu_rng r = {202};
    msd_model m;
    msd_state s0;
    CHECK(tu_random_system(&r, 5, TU_AXES_MIXED, 0.5, &m, &s0));
    const double T = 4.0;
    msd_state ref = s0;
    msd_work w;
    for (int i = 0; i < (int)lround(T / 0.000625); ++i) {
        CHECK_STATUS(msd_step(&m, &ref, NULL, 0.000625, NULL, &w, NULL), MSD_OK);
    }
    const double hs[4] = {0.08, 0.04, 0.02, 0.01};
    double e[4];
    for (int i = 0; i < 4; ++i) {
        e[i] = rk4_error(&m, &s0, hs[i], T, &ref);
    }
    /* least-squares slope of log e against log h */
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (int i = 0; i < 4; ++i) {
        const double x = log(hs[i]), y = log(e[i]);
        sx += x;
        sy += y;
        sxx += x * x;
        sxy += x * y;
    }
    const double slope = (4 * sxy - sx * sy) / (4 * sxx - sx * sx);
    printf("  RK4 convergence: errors %.3g %.3g %.3g %.3g, slope %.3f\n", e[0], e[1], e[2], e[3],
           slope);
    CHECK_MSG(slope > 3.7 && slope < 4.3, "slope %.3f", slope);
    CHECK(e[3] < 1e-5); /* and the errors are small, not a slope of noise */
}

/* Momentum conservation converges too: the drift at h falls as h^4. */
static void conservation_error_falls_with_step(void)
{
    tu_rng r = {303};
    msd_model m;
    msd_state s0;
    CHECK(tu_random_system(&r, 6, TU_AXES_RANDOM, 0.6, &m, &s0));
    double drift[2];
    const double hs[2] = {0.02, 0.01};
    for (int j = 0; j < 2; ++j) {
        msd_state s = s0;
        msd_work w;
        const invariants a = measure(&m, &s, &w);
        for (int i = 0; i < (int)lround(3.0 / hs[j]); ++i) {
            CHECK_STATUS(msd_step(&m, &s, NULL, hs[j], NULL, &w, NULL), MSD_OK);
        }
        const invariants b = measure(&m, &s, &w);
        double dT;
        drift[j] = max_change(&a, &b, &dT) + dT;
    }
    const double ratio = drift[0] / drift[1];
    printf("  drift h=0.02: %.3g, h=0.01: %.3g, ratio %.1f\n", drift[0], drift[1], ratio);
    CHECK_MSG(ratio > 10.0, "ratio %.2f", ratio);
}

/* Constant joint torques are internal: p and h stay constant; the energy grows by their work
 * sum_k u_k (theta_k(T) - theta_k(0)) exactly (to integration accuracy). */
static void joint_torques_keep_momentum_and_do_work(void)
{
    tu_rng r = {404};
    for (int n = 1; n <= MSD_MAX_LINKS; n += 5) {
        msd_model m;
        msd_state s;
        msd_work w;
        CHECK(tu_random_system(&r, n, TU_AXES_MIXED, 0.2, &m, &s));
        msd_loads ld;
        msd_loads_zero(&ld);
        for (int k = 0; k < n; ++k) {
            ld.u[k] = tu_uniform(&r, -2.0, 2.0);
        }
        const msd_state s0 = s;
        const invariants a = measure(&m, &s, &w);
        for (int i = 0; i < 2000; ++i) {
            CHECK_STATUS(msd_step(&m, &s, &ld, 1e-3, NULL, &w, NULL), MSD_OK);
        }
        const invariants b = measure(&m, &s, &w);
        double dT;
        const double dph = max_change(&a, &b, &dT);
        double work = 0.0;
        for (int k = 0; k < n; ++k) {
            work += ld.u[k] * (s.theta[k] - s0.theta[k]);
        }
        double scale = 1.0;
        for (int i = 0; i < 3; ++i) {
            scale = fmax(scale, fmax(fabs(a.p[i]), fabs(a.h[i])));
        }
        CHECK_MSG(dph <= 1e-9 * scale, "n=%d momentum change %.3g", n, dph);
        CHECK_CLOSE(b.T - a.T, work, 1e-8, 1e-6);
        CHECK_MSG(fabs(work) > 1e-3, "n=%d: torques did no work (%.3g)", n, work);
    }
}

/* Springs and dampers are internal too; a damper dissipates energy, a spring stores it:
 * T + sum 1/2 k (theta - theta0)^2 is conserved without dampers. */
static void joint_springs_conserve_total_energy(void)
{
    tu_rng r = {505};
    msd_body base;
    msd_link links[4];
    tu_random_model(&r, 4, TU_AXES_MIXED, &base, links);
    for (int k = 0; k < 4; ++k) {
        links[k].spring_k = tu_uniform(&r, 1.0, 20.0);
        links[k].spring_theta0 = tu_uniform(&r, -0.5, 0.5);
    }
    msd_model m;
    CHECK_STATUS(msd_model_build(&m, &base, links, 4), MSD_OK);
    const double pos[3] = {0, 0, 0}, q[4] = {1, 0, 0, 0}, theta[4] = {0.3, -0.2, 0.5, 0.1};
    msd_state s;
    msd_work w;
    CHECK_STATUS(msd_state_set(&m, pos, q, theta, NULL, 0.0, &s), MSD_OK);
    double T0, T1, V0 = 0, V1 = 0;
    CHECK_STATUS(msd_kinetic_energy(&m, &s, &w, &T0), MSD_OK);
    for (int k = 0; k < 4; ++k) {
        V0 += 0.5 * links[k].spring_k * pow(s.theta[k] - links[k].spring_theta0, 2);
    }
    for (int i = 0; i < 3000; ++i) {
        CHECK_STATUS(msd_step(&m, &s, NULL, 1e-3, NULL, &w, NULL), MSD_OK);
    }
    CHECK_STATUS(msd_kinetic_energy(&m, &s, &w, &T1), MSD_OK);
    for (int k = 0; k < 4; ++k) {
        V1 += 0.5 * links[k].spring_k * pow(s.theta[k] - links[k].spring_theta0, 2);
    }
    CHECK_CLOSE(T0 + V0, T1 + V1, 1e-9, V0);
    CHECK_MSG(T1 > 1e-3 * V0, "springs did not move the chain (T1 = %.3g)", T1);

    /* with dampers the energy decreases monotonically */
    for (int k = 0; k < 4; ++k) {
        links[k].damper_c = 2.0;
    }
    CHECK_STATUS(msd_model_build(&m, &base, links, 4), MSD_OK);
    CHECK_STATUS(msd_state_set(&m, pos, q, theta, NULL, 0.0, &s), MSD_OK);
    double E_prev = V0;
    int ok = 1;
    for (int i = 0; i < 300; ++i) {
        for (int j = 0; j < 10; ++j) {
            CHECK_STATUS(msd_step(&m, &s, NULL, 1e-3, NULL, &w, NULL), MSD_OK);
        }
        double T, V = 0;
        CHECK_STATUS(msd_kinetic_energy(&m, &s, &w, &T), MSD_OK);
        for (int k = 0; k < 4; ++k) {
            V += 0.5 * links[k].spring_k * pow(s.theta[k] - links[k].spring_theta0, 2);
        }
        if (T + V > E_prev * (1 + 1e-12)) {
            ok = 0;
        }
        E_prev = T + V;
    }
    CHECK(ok);
    CHECK(E_prev < 0.9 * V0);
}

int main(void)
{
    RUN(momentum_and_energy_are_conserved_without_loads);
    RUN(rk4_error_falls_at_fourth_order);
    RUN(conservation_error_falls_with_step);
    RUN(joint_torques_keep_momentum_and_do_work);
    RUN(joint_springs_conserve_total_energy);
    return TU_RESULT();
}
