/* test_closed_form.c - cases with solutions in closed form: a torque-free asymmetric rigid body
 * (Jacobi elliptic functions, Landau & Lifshitz section 37), forces through and off the centre
 * of mass, and a base with one coaxial link under a constant joint torque. */
#include "test_util.h"

/* Jacobi elliptic functions sn, cn, dn of u with parameter m = k^2 (0 <= m < 1), by the
 * arithmetic-geometric mean (Abramowitz & Stegun 16.4). */
static void jacobi_sncndn(double u, double m, double *sn, double *cn, double *dn)
{
    double a[16], c[16];
    double b = sqrt(1.0 - m);
    a[0] = 1.0;
    c[0] = sqrt(m);
    int n = 0;
    while (fabs(c[n]) > 1e-16 && n < 15) {
        a[n + 1] = 0.5 * (a[n] + b);
        c[n + 1] = 0.5 * (a[n] - b);
        b = sqrt(a[n] * b);
        ++n;
    }
    double phi = ldexp(a[n] * u, n), phi_prev = phi;
    for (int j = n; j >= 1; --j) {
        phi_prev = phi;
        phi = 0.5 * (phi + asin(c[j] / a[j] * sin(phi)));
    }
    *sn = sin(phi);
    *cn = cos(phi);
    *dn = n == 0 ? 1.0 : cos(phi) / cos(phi_prev - phi);
}

/* Torque-free body with principal moments I1 < I2 < I3 and H^2 > 2 T I2: body rates
 *   W1 = sqrt((2T I3 - H^2) / (I1 (I3 - I1))) cn(tau),  W2 = sqrt((2T I3 - H^2) / (I2 (I3 - I2))) sn(tau),
 *   W3 = sqrt((H^2 - 2T I1) / (I3 (I3 - I1))) dn(tau),
 *   tau = t sqrt((I3 - I2)(H^2 - 2T I1) / (I1 I2 I3)), m = (I2 - I1)(2T I3 - H^2) / ((I3 - I2)(H^2 - 2T I1)).
 * The body is given in a frame rotated from its principal axes and with its origin away from
 * the centre of mass, so the base block's coupling terms are exercised too. */
static void torque_free_asymmetric_body_follows_jacobi_solution(void)
{
    const double I1 = 40.0, I2 = 70.0, I3 = 100.0;
    const double W0[3] = {0.6, 0.0, 0.9}; /* principal body rates at t = 0 (W2 = 0: sn(0)) */
    double H2 = 0.0, T2 = 0.0;
    const double I[3] = {I1, I2, I3};
    for (int i = 0; i < 3; ++i) {
        H2 += I[i] * I[i] * W0[i] * W0[i];
        T2 += I[i] * W0[i] * W0[i];
    }
    CHECK(H2 > T2 * I2);
    const double rate_tau = sqrt((I3 - I2) * (H2 - T2 * I1) / (I1 * I2 * I3));
    const double mpar = (I2 - I1) * (T2 * I3 - H2) / ((I3 - I2) * (H2 - T2 * I1));
    const double A1 = sqrt((T2 * I3 - H2) / (I1 * (I3 - I1)));
    const double A2 = sqrt((T2 * I3 - H2) / (I2 * (I3 - I2)));
    const double A3 = sqrt((H2 - T2 * I1) / (I3 * (I3 - I1)));
    CHECK_CLOSE(A1, W0[0], 1e-14, 1.0);
    CHECK_CLOSE(A3, W0[2], 1e-14, 1.0);

    /* body frame = principal frame rotated by Rp; com at r from the origin */
    const double qp[4] = {0.8, 0.2, -0.4, 0.4}; /* normalised below */
    double qn[4], nrm = 0, Rp[3][3];
    for (int i = 0; i < 4; ++i) {
        nrm += qp[i] * qp[i];
    }
    for (int i = 0; i < 4; ++i) {
        qn[i] = qp[i] / sqrt(nrm);
    }
    tu_quat_matrix(qn, Rp);
    msd_body base;
    memset(&base, 0, sizeof(base));
    base.mass = 250.0;
    base.com[0] = 0.3;
    base.com[1] = -0.2;
    base.com[2] = 0.5;
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            double s = 0;
            for (int k = 0; k < 3; ++k) {
                s += Rp[i][k] * I[k] * Rp[j][k];
            }
            base.inertia[i][j] = s;
        }
    }
    for (int i = 0; i < 3; ++i) {
        for (int j = i + 1; j < 3; ++j) {
            base.inertia[j][i] = base.inertia[i][j];
        }
    }
    msd_model m;
    CHECK_STATUS(msd_model_build(&m, &base, NULL, 0), MSD_OK);
    /* rates: w = Rp W0; the centre of mass drifts at v_cm; v_O = v_cm - w x r_cm */
    msd_rates v;
    memset(&v, 0, sizeof(v));
    const double v_cm[3] = {0.1, 0.05, -0.02};
    for (int i = 0; i < 3; ++i) {
        v.w_base[i] = Rp[i][0] * W0[0] + Rp[i][1] * W0[1] + Rp[i][2] * W0[2];
    }
    const double *w = v.w_base, *r = base.com;
    const double wxr[3] = {w[1] * r[2] - w[2] * r[1], w[2] * r[0] - w[0] * r[2],
                           w[0] * r[1] - w[1] * r[0]};
    for (int i = 0; i < 3; ++i) {
        v.v_base[i] = v_cm[i] - wxr[i]; /* v_cm here in base frame at t = 0 only */
    }
    const double pos[3] = {1.0, 2.0, 3.0}, q0[4] = {1.0, 0.0, 0.0, 0.0};
    msd_state s;
    msd_work wk;
    CHECK_STATUS(msd_state_set(&m, pos, q0, NULL, &v, 0.0, &s), MSD_OK);
    msd_step_options o = msd_step_options_default();
    o.method = MSD_RK45;
    o.adaptive = 1;
    o.tol = 1e-13;
    o.max_substeps = 200;
    double err = 0.0;
    for (int step = 1; step <= 200; ++step) {
        CHECK_STATUS(msd_step(&m, &s, NULL, 0.1, &o, &wk, NULL), MSD_OK);
        msd_rates rr;
        CHECK_STATUS(msd_rates_get(&m, &s, &wk, &rr), MSD_OK);
        double sn, cn, dn;
        jacobi_sncndn(rate_tau * s.t, mpar, &sn, &cn, &dn);
        const double W[3] = {A1 * cn, A2 * sn, A3 * dn};
        for (int i = 0; i < 3; ++i) {
            const double wi = Rp[i][0] * W[0] + Rp[i][1] * W[1] + Rp[i][2] * W[2];
            err = fmax(err, fabs(wi - rr.w_base[i]));
        }
    }
    printf("  torque-free body over 20 s: max |w - w_jacobi| = %.3g rad/s\n", err);
    CHECK_MSG(err < 1e-10, "err %.3g", err);
}

/* Solve a dense n x n system by Gaussian elimination with partial pivoting (test side). */
static void dense_solve(int n, double *A, double *b)
{
    for (int c = 0; c < n; ++c) {
        int p = c;
        for (int r = c + 1; r < n; ++r) {
            if (fabs(A[r * n + c]) > fabs(A[p * n + c])) {
                p = r;
            }
        }
        for (int j = 0; j < n; ++j) {
            const double t = A[c * n + j];
            A[c * n + j] = A[p * n + j];
            A[p * n + j] = t;
        }
        const double t = b[c];
        b[c] = b[p];
        b[p] = t;
        for (int r = c + 1; r < n; ++r) {
            const double f = A[r * n + c] / A[c * n + c];
            for (int j = c; j < n; ++j) {
                A[r * n + j] -= f * A[c * n + j];
            }
            b[r] -= f * b[c];
        }
    }
    for (int r = n - 1; r >= 0; --r) {
        double s = b[r];
        for (int j = r + 1; j < n; ++j) {
            s -= A[r * n + j] * b[j];
        }
        b[r] = s / A[r * n + r];
    }
}

/* A body at rest under a force F at point rho (and a couple tau): a_cm = F / m,
 * alpha = I^-1 ((rho - r_cm) x F + tau), a_O = a_cm + alpha x (0 - r_cm). At rest
 * dp/dt = M dV/dt, so dV/dt follows from the derivative and the mass matrix. */
static void force_on_body_at_rest_gives_newton_euler_accelerations(void)
{
    tu_rng rng = {77};
    for (int trial = 0; trial < 2; ++trial) {
        msd_body base;
        memset(&base, 0, sizeof(base));
        tu_random_body(&rng, 10.0, 100.0, &base);
        msd_model m;
        CHECK_STATUS(msd_model_build(&m, &base, NULL, 0), MSD_OK);
        const double pos[3] = {0, 0, 0}, q0[4] = {0.5, 0.5, 0.5, 0.5};
        msd_state s;
        msd_work wk;
        CHECK_STATUS(msd_state_set(&m, pos, q0, NULL, NULL, 0.0, &s), MSD_OK);
        double rho[3], F[3] = {3.0, -2.0, 5.0}, tau[3] = {0.0, 0.0, 0.0};
        for (int i = 0; i < 3; ++i) {
            /* trial 0: through the centre of mass; trial 1: off it, with a couple */
            rho[i] = trial == 0 ? base.com[i] : base.com[i] + tu_uniform(&rng, -1.0, 1.0);
            tau[i] = trial == 0 ? 0.0 : tu_uniform(&rng, -1.0, 1.0);
        }
        msd_loads ld;
        msd_loads_zero(&ld);
        CHECK_STATUS(msd_loads_add_force(&ld, &m, 0, rho, F), MSD_OK);
        CHECK_STATUS(msd_loads_add_couple(&ld, &m, 0, tau), MSD_OK);
        msd_state d;
        CHECK_STATUS(msd_derivatives(&m, &s, &ld, &wk, &d), MSD_OK);
        double M[36], acc[6];
        CHECK_STATUS(msd_mass_matrix(&m, &s, &wk, M), MSD_OK);
        for (int i = 0; i < 3; ++i) {
            acc[i] = d.P0[i];
            acc[3 + i] = d.H0[i];
        }
        dense_solve(6, M, acc);
        /* Newton-Euler at the centre of mass */
        const double *rc = base.com;
        const double arm[3] = {rho[0] - rc[0], rho[1] - rc[1], rho[2] - rc[2]};
        double mom[3] = {arm[1] * F[2] - arm[2] * F[1] + tau[0],
                         arm[2] * F[0] - arm[0] * F[2] + tau[1],
                         arm[0] * F[1] - arm[1] * F[0] + tau[2]};
        double Ic[9];
        for (int i = 0; i < 3; ++i) {
            for (int j = 0; j < 3; ++j) {
                Ic[i * 3 + j] = base.inertia[i][j];
            }
        }
        dense_solve(3, Ic, mom); /* mom <- alpha */
        const double *al = mom;
        const double aO[3] = {F[0] / base.mass - (al[1] * rc[2] - al[2] * rc[1]),
                              F[1] / base.mass - (al[2] * rc[0] - al[0] * rc[2]),
                              F[2] / base.mass - (al[0] * rc[1] - al[1] * rc[0])};
        for (int i = 0; i < 3; ++i) {
            CHECK_CLOSE(acc[i], aO[i], 1e-13, 1e-3);
            CHECK_CLOSE(acc[3 + i], al[i], 1e-13, 1e-3);
        }
        if (trial == 0) {
            for (int i = 0; i < 3; ++i) {
                CHECK(fabs(al[i]) < 1e-15);
            }
            /* through the centre of mass: pure translation, x(t) = 1/2 R F/m t^2 */
            for (int i = 0; i < 100; ++i) {
                CHECK_STATUS(msd_step(&m, &s, &ld, 0.05, NULL, &wk, NULL), MSD_OK);
            }
            double R[3][3];
            tu_quat_matrix(q0, R);
            for (int i = 0; i < 3; ++i) {
                const double a_in = (R[i][0] * F[0] + R[i][1] * F[1] + R[i][2] * F[2]) / base.mass;
                CHECK_CLOSE(s.r_inertial[i], 0.5 * a_in * 25.0, 1e-12, 1e-3);
                CHECK_CLOSE(s.q_base[i], q0[i], 1e-14, 1.0);
            }
        }
    }
}

/* Base and one link spinning about a common principal axis z through both centres of mass:
 * H = I0 w0 + I1 (w0 + thetadot) is conserved and a constant joint torque u gives
 * thetaddot = u (I0 + I1) / (I0 I1); the base turns by phi = (H t - I1 theta) / (I0 + I1). */
static void base_with_one_coaxial_link_under_constant_torque(void)
{
    const double I0 = 500.0, I1 = 20.0, u = 3.0, w0 = 0.05;
    msd_body base;
    memset(&base, 0, sizeof(base));
    base.mass = 800.0;
    base.com[2] = -0.4;
    base.inertia[0][0] = 300.0;
    base.inertia[1][1] = 350.0;
    base.inertia[2][2] = I0;
    msd_link link;
    memset(&link, 0, sizeof(link));
    link.body.mass = 15.0;
    link.body.com[2] = 0.7;
    link.body.inertia[0][0] = 12.0;
    link.body.inertia[1][1] = 9.0;
    link.body.inertia[2][2] = I1;
    link.b[2] = 1.2;
    link.q[0] = 1.0;
    link.axis[2] = 1.0;
    msd_model m;
    CHECK_STATUS(msd_model_build(&m, &base, &link, 1), MSD_OK);
    CHECK(m.axis_kind[1] == MSD_AXIS_Z);
    const double pos[3] = {0, 0, 0}, q0[4] = {1, 0, 0, 0}, theta0[1] = {0.0};
    msd_rates v;
    memset(&v, 0, sizeof(v));
    v.w_base[2] = w0;
    msd_state s;
    msd_work wk;
    CHECK_STATUS(msd_state_set(&m, pos, q0, theta0, &v, 0.0, &s), MSD_OK);
    msd_loads ld;
    msd_loads_zero(&ld);
    ld.u[0] = u;
    const double H = (I0 + I1) * w0;
    CHECK_CLOSE(s.H0[2], H, 1e-14, 1.0);
    CHECK_CLOSE(s.Ha[0], I1 * w0, 1e-14, 1.0);
    for (int i = 0; i < 500; ++i) {
        CHECK_STATUS(msd_step(&m, &s, &ld, 0.01, NULL, &wk, NULL), MSD_OK);
    }
    const double t = s.t, acc = u * (I0 + I1) / (I0 * I1);
    const double theta = 0.5 * acc * t * t, thetadot = acc * t;
    const double phi = (H * t - I1 * theta) / (I0 + I1);
    msd_rates r;
    CHECK_STATUS(msd_rates_get(&m, &s, &wk, &r), MSD_OK);
    CHECK_CLOSE(s.theta[0], theta, 1e-12, 1.0);
    CHECK_CLOSE(r.thetadot[0], thetadot, 1e-12, 1.0);
    CHECK_CLOSE(r.w_base[2], (H - I1 * thetadot) / (I0 + I1), 1e-12, 1.0);
    CHECK_CLOSE(s.q_base[0], cos(phi / 2), 1e-12, 1.0);
    CHECK_CLOSE(s.q_base[3], sin(phi / 2), 1e-12, 1.0);
    CHECK(fabs(r.w_base[0]) < 1e-14 && fabs(r.w_base[1]) < 1e-14);
    CHECK(fabs(s.r_inertial[0]) < 1e-13 && fabs(s.r_inertial[2]) < 1e-13);
    printf("  coaxial link after %.1f s: theta %.12f (closed form %.12f)\n", t, s.theta[0], theta);
}

int main(void)
{
    RUN(torque_free_asymmetric_body_follows_jacobi_solution);
    RUN(force_on_body_at_rest_gives_newton_euler_accelerations);
    RUN(base_with_one_coaxial_link_under_constant_torque);
    return TU_RESULT();
}
