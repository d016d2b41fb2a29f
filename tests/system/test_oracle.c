/* test_oracle.c - the library against the independent oracle (tests/oracle/, Kane's equations
 * and Newton-Euler, no code shared with src/), on random models N = 0..MSD_MAX_LINKS with
 * random and coordinate axes, random offsets and rotations, random joint torques and external
 * forces at random points: mass matrix, momenta, rates, momentum derivatives and the
 * accelerations they imply, kinematic derivatives and diagnostics agree to 1e-10 relative. */
#include "oracle.h"
#include "test_util.h"

/* The oracle's model from the same user inputs (not from msd_model's precomputed data). */
static void to_oracle(const msd_body *base, const msd_link *links, int n, orc_model *o)
{
    memset(o, 0, sizeof(*o));
    o->n = n;
    for (int k = 0; k <= n; ++k) {
        const msd_body *b = k == 0 ? base : &links[k - 1].body;
        o->mass[k] = b->mass;
        memcpy(o->com[k], b->com, sizeof(b->com));
        memcpy(o->inertia[k], b->inertia, sizeof(b->inertia));
        if (k > 0) {
            memcpy(o->b[k], links[k - 1].b, sizeof(o->b[k]));
            memcpy(o->q[k], links[k - 1].q, sizeof(o->q[k]));
            memcpy(o->axis[k], links[k - 1].axis, sizeof(o->axis[k]));
        }
    }
}

static double max_abs(const double *x, int count)
{
    double m = 0.0;
    for (int i = 0; i < count; ++i) {
        m = fmax(m, fabs(x[i]));
    }
    return m;
}

static double max_diff(const double *a, const double *b, int count)
{
    double m = 0.0;
    for (int i = 0; i < count; ++i) {
        m = fmax(m, fabs(a[i] - b[i]));
    }
    return m;
}

static void pack_momenta(const msd_state *s, int n, double *p)
{
    memcpy(p, s->P0, sizeof(s->P0));
    memcpy(p + 3, s->H0, sizeof(s->H0));
    memcpy(p + 6, s->Ha, sizeof(double) * (size_t)n);
}

static void pack_rates(const msd_rates *r, int n, double *V)
{
    memcpy(V, r->v_base, sizeof(r->v_base));
    memcpy(V + 3, r->w_base, sizeof(r->w_base));
    memcpy(V + 6, r->thetadot, sizeof(double) * (size_t)n);
}

/* Dense Cholesky solve (test side) for the implied accelerations. */
static int spd_solve(int n, const double *A, const double *b, double *x)
{
    double L[ORC_MAX_DOF * ORC_MAX_DOF];
    for (int i = 0; i < n; ++i) {
        for (int j = 0; j <= i; ++j) {
            double s = A[i * n + j];
            for (int k = 0; k < j; ++k) {
                s -= L[i * n + k] * L[j * n + k];
            }
            if (i == j) {
                if (!(s > 0)) {
                    return 0;
                }
                L[i * n + i] = sqrt(s);
            } else {
                L[i * n + j] = s / L[j * n + j];
            }
        }
    }
    double y[ORC_MAX_DOF];
    for (int i = 0; i < n; ++i) {
        double s = b[i];
        for (int k = 0; k < i; ++k) {
            s -= L[i * n + k] * y[k];
        }
        y[i] = s / L[i * n + i];
    }
    for (int i = n - 1; i >= 0; --i) {
        double s = y[i];
        for (int k = i + 1; k < n; ++k) {
            s -= L[k * n + i] * x[k];
        }
        x[i] = s / L[i * n + i];
    }
    return 1;
}

typedef struct worst {
    double M, p, V, pdot, acc, kin, diag;
} worst;

static void compare_one(tu_rng *r, int n, int axes, worst *wst)
{
    msd_body base;
    msd_link links[MSD_MAX_LINKS];
    tu_random_model(r, n, axes, &base, links);
    msd_model m;
    CHECK_STATUS(msd_model_build(&m, &base, links, n), MSD_OK);
    orc_model o;
    to_oracle(&base, links, n, &o);
    const int dof = 6 + n;

    double pos[3], q[4], theta[MSD_MAX_LINKS];
    for (int i = 0; i < 3; ++i) {
        pos[i] = tu_uniform(r, -5.0, 5.0);
    }
    tu_random_quat(r, q);
    for (int k = 0; k < n; ++k) {
        theta[k] = tu_uniform(r, -3.14159, 3.14159);
    }
    msd_rates rates;
    tu_random_rates(r, n, 1.0, &rates);
    double V[ORC_MAX_DOF];
    pack_rates(&rates, n, V);

    /* mass matrix */
    msd_state s;
    msd_work w;
    CHECK_STATUS(msd_state_set(&m, pos, q, theta, &rates, 0.0, &s), MSD_OK);
    double Mm[ORC_MAX_DOF * ORC_MAX_DOF], Mo[ORC_MAX_DOF * ORC_MAX_DOF];
    CHECK_STATUS(msd_mass_matrix(&m, &s, &w, Mm), MSD_OK);
    orc_mass_matrix(&o, theta, Mo);
    const double Mscale = max_abs(Mo, dof * dof);
    wst->M = fmax(wst->M, max_diff(Mm, Mo, dof * dof) / Mscale);

    /* momenta of the state set from rates, against the oracle's sum over bodies */
    double pm[ORC_MAX_DOF], po[ORC_MAX_DOF];
    pack_momenta(&s, n, pm);
    orc_momentum(&o, theta, V, po);
    wst->p = fmax(wst->p, max_diff(pm, po, dof) / max_abs(po, dof));

    /* rates recovered from the oracle's momenta */
    msd_state so = s;
    memcpy(so.P0, po, sizeof(so.P0));
    memcpy(so.H0, po + 3, sizeof(so.H0));
    memcpy(so.Ha, po + 6, sizeof(double) * (size_t)n);
    msd_rates rr;
    CHECK_STATUS(msd_rates_get(&m, &so, &w, &rr), MSD_OK);
    double Vr[ORC_MAX_DOF];
    pack_rates(&rr, n, Vr);
    wst->V = fmax(wst->V, max_diff(Vr, V, dof) / max_abs(V, dof));

    /* loads: joint torques, a force at a random point and a couple on random bodies */
    msd_loads ld;
    msd_loads_zero(&ld);
    orc_loads ol;
    memset(&ol, 0, sizeof(ol));
    for (int k = 1; k <= n; ++k) {
        ld.u[k - 1] = ol.u[k] = tu_uniform(r, -5.0, 5.0);
    }
    for (int body = 0; body <= n; ++body) {
        if (body != n && (tu_next(r) & 1) != 0) {
            continue; /* roughly half the bodies loaded, always the tip */
        }
        double f[3], rho[3], tau[3], half[3];
        for (int i = 0; i < 3; ++i) {
            f[i] = tu_uniform(r, -10.0, 10.0);
            rho[i] = tu_uniform(r, -1.0, 1.0);
            tau[i] = tu_uniform(r, -3.0, 3.0);
            half[i] = 0.5 * f[i];
        }
        /* the library accumulates: the force in two halves at the same point */
        CHECK_STATUS(msd_loads_add_force(&ld, &m, body, rho, half), MSD_OK);
        CHECK_STATUS(msd_loads_add_force(&ld, &m, body, rho, half), MSD_OK);
        CHECK_STATUS(msd_loads_add_couple(&ld, &m, body, tau), MSD_OK);
        memcpy(ol.f[body], f, sizeof(f));
        memcpy(ol.rho[body], rho, sizeof(rho));
        memcpy(ol.tau[body], tau, sizeof(tau));
    }

    /* momentum derivatives and the accelerations they imply */
    msd_state d;
    CHECK_STATUS(msd_derivatives(&m, &s, &ld, &w, &d), MSD_OK);
    double Vdot[ORC_MAX_DOF], pdot_o[ORC_MAX_DOF], pdot_m[ORC_MAX_DOF];
    CHECK(orc_forward_dynamics(&o, theta, V, &ol, Vdot) == 0);
    orc_momentum_rate(&o, theta, V, Vdot, pdot_o);
    pack_momenta(&d, n, pdot_m);
    wst->pdot = fmax(wst->pdot, max_diff(pdot_m, pdot_o, dof) / max_abs(pdot_o, dof));
    double Mdot[ORC_MAX_DOF * ORC_MAX_DOF], rhs[ORC_MAX_DOF], acc[ORC_MAX_DOF];
    orc_mass_matrix_rate(&o, theta, V + 6, Mdot);
    for (int i = 0; i < dof; ++i) {
        double s_ = pdot_m[i];
        for (int j = 0; j < dof; ++j) {
            s_ -= Mdot[i * dof + j] * V[j];
        }
        rhs[i] = s_;
    }
    CHECK(spd_solve(dof, Mo, rhs, acc));
    wst->acc = fmax(wst->acc, max_diff(acc, Vdot, dof) / max_abs(Vdot, dof));

    /* kinematic derivatives: dR/dt = R(q) v, dq/dt = 1/2 q (x) [0; w], dtheta = thetadot */
    double R[3][3];
    orc_quat_to_matrix(q, R);
    double kin = 0.0;
    for (int i = 0; i < 3; ++i) {
        const double dr = R[i][0] * V[0] + R[i][1] * V[1] + R[i][2] * V[2];
        kin = fmax(kin, fabs(d.r_inertial[i] - dr));
    }
    const double *qq = s.q_base, *ww = V + 3;
    const double dq[4] = {-0.5 * (qq[1] * ww[0] + qq[2] * ww[1] + qq[3] * ww[2]),
                          0.5 * (qq[0] * ww[0] + qq[2] * ww[2] - qq[3] * ww[1]),
                          0.5 * (qq[0] * ww[1] + qq[3] * ww[0] - qq[1] * ww[2]),
                          0.5 * (qq[0] * ww[2] + qq[1] * ww[1] - qq[2] * ww[0])};
    for (int i = 0; i < 4; ++i) {
        kin = fmax(kin, fabs(d.q_base[i] - dq[i]));
    }
    for (int k = 0; k < n; ++k) {
        kin = fmax(kin, fabs(d.theta[k] - V[6 + k]));
    }
    wst->kin = fmax(wst->kin, kin / max_abs(V, dof));

    /* diagnostics: kinetic energy and inertial momenta */
    double T, pin[3], hin[3], po_in[3], ho_in[3];
    CHECK_STATUS(msd_kinetic_energy(&m, &s, &w, &T), MSD_OK);
    CHECK_STATUS(msd_momentum_inertial(&m, &s, pin, hin), MSD_OK);
    orc_inertial_momentum(&o, pos, q, theta, V, po_in, ho_in);
    const double To = orc_kinetic_energy(&o, theta, V);
    double dg = fabs(T - To) / To;
    dg = fmax(dg, max_diff(pin, po_in, 3) / fmax(max_abs(po_in, 3), 1e-300));
    dg = fmax(dg, max_diff(hin, ho_in, 3) / fmax(max_abs(ho_in, 3), 1e-300));
    wst->diag = fmax(wst->diag, dg);
}

static void library_agrees_with_independent_oracle(void)
{
    tu_rng r = {20261213};
    worst all;
    memset(&all, 0, sizeof(all));
    int cases = 0;
    for (int n = 0; n <= MSD_MAX_LINKS; ++n) {
        for (int axes = 0; axes < 4; ++axes) {
            for (int rep = 0; rep < 3; ++rep) {
                worst wst;
                memset(&wst, 0, sizeof(wst));
                compare_one(&r, n, axes, &wst);
                ++cases;
                const double tol = 1e-10;
                CHECK_MSG(wst.M < tol && wst.p < tol && wst.V < tol && wst.pdot < tol &&
                              wst.acc < tol && wst.kin < tol && wst.diag < tol,
                          "n=%d axes=%d: M %.2e p %.2e V %.2e pdot %.2e acc %.2e kin %.2e "
                          "diag %.2e",
                          n, axes, wst.M, wst.p, wst.V, wst.pdot, wst.acc, wst.kin, wst.diag);
                all.M = fmax(all.M, wst.M);
                all.p = fmax(all.p, wst.p);
                all.V = fmax(all.V, wst.V);
                all.pdot = fmax(all.pdot, wst.pdot);
                all.acc = fmax(all.acc, wst.acc);
                all.kin = fmax(all.kin, wst.kin);
                all.diag = fmax(all.diag, wst.diag);
            }
        }
    }
    printf("  %d random models, worst relative differences from the oracle:\n"
           "  mass matrix %.2e, momenta %.2e, rates %.2e, momentum derivatives %.2e,\n"
           "  implied accelerations %.2e, kinematic derivatives %.2e, diagnostics %.2e\n",
           cases, all.M, all.p, all.V, all.pdot, all.acc, all.kin, all.diag);
}

/* The oracle's mass matrix from finite differences of forward kinematics agrees too: the
 * comparison above does not rest on one way of building M. */
static void mass_matrix_agrees_with_finite_difference_jacobians(void)
{
    tu_rng r = {99};
    double worst_rel = 0.0;
    for (int n = 1; n <= MSD_MAX_LINKS; n += 3) {
        msd_body base;
        msd_link links[MSD_MAX_LINKS];
        tu_random_model(&r, n, TU_AXES_MIXED, &base, links);
        msd_model m;
        CHECK_STATUS(msd_model_build(&m, &base, links, n), MSD_OK);
        orc_model o;
        to_oracle(&base, links, n, &o);
        double theta[MSD_MAX_LINKS];
        for (int k = 0; k < n; ++k) {
            theta[k] = tu_uniform(&r, -3.0, 3.0);
        }
        const double pos[3] = {0, 0, 0}, q[4] = {1, 0, 0, 0};
        msd_state s;
        CHECK_STATUS(msd_state_set(&m, pos, q, theta, NULL, 0.0, &s), MSD_OK);
        const int dof = 6 + n;
        double Mm[ORC_MAX_DOF * ORC_MAX_DOF], Mf[ORC_MAX_DOF * ORC_MAX_DOF];
        CHECK_STATUS(msd_mass_matrix(&m, &s, NULL, Mm), MSD_OK);
        orc_mass_matrix_fd(&o, theta, Mf);
        worst_rel = fmax(worst_rel, max_diff(Mm, Mf, dof * dof) / max_abs(Mf, dof * dof));
    }
    printf("  finite-difference mass matrix: worst relative difference %.2e\n", worst_rel);
    CHECK(worst_rel < 1e-10);
}

int main(void)
{
    RUN(library_agrees_with_independent_oracle);
    RUN(mass_matrix_agrees_with_finite_difference_jacobians);
    return TU_RESULT();
}
