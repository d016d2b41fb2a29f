/*
 * oracle_selfcheck.c - checks the oracle against rigid-body physics. Returns 0 if every
 * check passes. Checks:
 *  (a) analytic mass matrix vs the finite-difference one;
 *  (b) momentum summed over bodies vs M V;
 *  (c) kinetic energy summed over bodies vs 1/2 V^T M V;
 *  (d) torque-free 5-link chain: inertial P, H about the origin and energy conserved;
 *      integrator self-convergence (step h vs h/2);
 *  (e) N = 0 torque-free axisymmetric body: analytic precession of w in the principal frame,
 *      centre of mass in uniform straight motion;
 *  (f) work-energy: energy change = integral of the power of the loads (joint torques only,
 *      then joint torques plus body forces and couples);
 *  (g) M Vdot + dM/dt V (forward dynamics + complex-step dM/dt) vs the momentum balance laws
 *      of the base, of the whole system about O_0 and of every sub-chain k..N about O_k;
 *  (h) complex-step dM/dt vs central differences;
 *  (i) conventions that physics cannot see: R(q) and Rot(a, theta) are right-handed,
 *      A_k = R(q_k) Rot(a_k, theta_k), b_k in the parent frame.
 * The same on trees with revolute and prismatic joints (checks marked T): random parent
 * arrays (chains, stars, uniform random parents, deep branches, binary trees), a random mix
 * of joint types, zero-mass zero-inertia gimbal frames (two or three revolute joints in a row
 * through one point): (Ta), (Tb), (Tc), (Th), (Tg) as above with the balance laws of every
 * subtree (prismatic: its linear momentum along the slide); (Td) conservation, RK4
 * self-convergence and order; (Tf) work-energy; (Ti) the prismatic convention; (Tj) a closed
 * form: a mass sliding radially on a spinning base under a central joint force that keeps
 * its slide rate constant.
 */
#include "oracle.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static const double PI = 3.14159265358979323846;

static int failures = 0;

/* Print one check's measured error against its tolerance. */
static void report(const char *name, double err, double tol)
{
    int ok = err <= tol;
    printf("%-4s %-62s %.3e (tol %.1e)\n", ok ? "ok" : "FAIL", name, err, tol);
    if (!ok) failures++;
}

/* ---- random numbers and random models ---- */

static unsigned long long rng_state = 0x9E3779B97F4A7C15ull;

/* xorshift64* uniform in [0, 1) */
static double urand(void)
{
    rng_state ^= rng_state >> 12;
    rng_state ^= rng_state << 25;
    rng_state ^= rng_state >> 27;
    return (double)((rng_state * 2685821657736338717ull) >> 11) * (1.0 / 9007199254740992.0);
}

static double uniform(double a, double b)
{
    return a + (b - a) * urand();
}

static void random_unit(double u[3])
{
    double s;
    do {
        for (int i = 0; i < 3; i++) u[i] = uniform(-1.0, 1.0);
        s = u[0] * u[0] + u[1] * u[1] + u[2] * u[2];
    } while (s < 1e-2 || s > 1.0);
    s = sqrt(s);
    for (int i = 0; i < 3; i++) u[i] /= s;
}

static void random_quat(double q[4])
{
    double s;
    do {
        for (int i = 0; i < 4; i++) q[i] = uniform(-1.0, 1.0);
        s = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
    } while (s < 1e-2 || s > 1.0);
    s = sqrt(s);
    for (int i = 0; i < 4; i++) q[i] /= s;
}

/* Vector of random direction and length in [lo, hi]. */
static void random_offset(double lo, double hi, double v[3])
{
    double len = uniform(lo, hi);
    random_unit(v);
    for (int i = 0; i < 3; i++) v[i] *= len;
}

/* Physical inertia R diag(B+C, A+C, A+B) R^T from positive second moments A, B, C
 * (the principal moments then satisfy the triangle inequality). */
static void random_inertia(double mass, double J[3][3])
{
    double q[4], R[3][3], A = mass * uniform(0.01, 0.5), B = mass * uniform(0.01, 0.5),
                          C = mass * uniform(0.01, 0.5);
    double d[3] = {B + C, A + C, A + B};
    random_quat(q);
    orc_quat_to_matrix(q, R);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) J[i][j] = R[i][0] * d[0] * R[j][0] + R[i][1] * d[1] * R[j][1] + R[i][2] * d[2] * R[j][2];
}

/* Joint axis: a signed coordinate axis or a random unit vector, alternately. */
static void random_axis(int k, double a[3])
{
    if (k % 2 == 0) {
        random_unit(a);
        return;
    }
    a[0] = a[1] = a[2] = 0.0;
    a[(int)(urand() * 3.0) % 3] = urand() < 0.5 ? -1.0 : 1.0;
}

static void random_model(int n, orc_model *m)
{
    memset(m, 0, sizeof *m);
    m->n = n;
    for (int k = 0; k <= n; k++) {
        m->mass[k] = uniform(0.5, 100.0);
        random_offset(0.1, 2.0, m->com[k]);
        random_inertia(m->mass[k], m->inertia[k]);
        if (k > 0) {
            random_offset(0.1, 2.0, m->b[k]);
            random_quat(m->q[k]);
            random_axis(k, m->axis[k]);
        }
    }
}

static void random_configuration(const orc_model *m, double rate, double *theta, double *V)
{
    for (int k = 0; k < m->n; k++) theta[k] = uniform(-PI, PI);
    for (int i = 0; i < 6 + m->n; i++) V[i] = uniform(-rate, rate);
}

static void random_loads(const orc_model *m, orc_loads *L)
{
    memset(L, 0, sizeof *L);
    for (int k = 0; k <= m->n; k++)
        for (int i = 0; i < 3; i++) {
            L->f[k][i] = uniform(-5.0, 5.0);
            L->rho[k][i] = uniform(-1.0, 1.0);
            L->tau[k][i] = uniform(-2.0, 2.0);
        }
    for (int k = 1; k <= m->n; k++) L->u[k] = uniform(-3.0, 3.0);
}

/* ---- small helpers ---- */

static double max_abs(const double *x, int len)
{
    double s = 0.0;
    for (int i = 0; i < len; i++) s = fmax(s, fabs(x[i]));
    return s;
}

static double max_diff(const double *x, const double *y, int len)
{
    double s = 0.0;
    for (int i = 0; i < len; i++) s = fmax(s, fabs(x[i] - y[i]));
    return s;
}

static void mat_vec(int n, const double *M, const double *x, double *y)
{
    for (int i = 0; i < n; i++) {
        y[i] = 0.0;
        for (int j = 0; j < n; j++) y[i] += M[i * n + j] * x[j];
    }
}

static void cross(const double a[3], const double b[3], double c[3])
{
    double t[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
    memcpy(c, t, sizeof t);
}

static double dot(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static void rot_vec(double R[3][3], const double x[3], double y[3])
{
    double t[3];
    for (int i = 0; i < 3; i++) t[i] = R[i][0] * x[0] + R[i][1] * x[1] + R[i][2] * x[2];
    memcpy(y, t, sizeof t);
}

static double norm3(const double a[3])
{
    return sqrt(dot(a, a));
}

static const int sizes[] = {0, 1, 2, 3, 5, 8, 16};
#define NSIZES ((int)(sizeof sizes / sizeof sizes[0]))
#define TRIALS 4

/* ---- (a), (b), (c), (h): static checks ---- */

static void check_mass_matrix(void)
{
    double worst_fd = 0.0, worst_sym = 0.0;
    for (int s = 0; s < NSIZES; s++)
        for (int t = 0; t < TRIALS; t++) {
            orc_model m;
            double th[ORC_MAX], V[ORC_MAX_DOF], M[ORC_MAX_DOF * ORC_MAX_DOF], Mf[ORC_MAX_DOF * ORC_MAX_DOF];
            int dof;
            random_model(sizes[s], &m);
            random_configuration(&m, 1.0, th, V);
            dof = orc_dof(&m);
            orc_mass_matrix(&m, th, M);
            orc_mass_matrix_fd(&m, th, Mf);
            worst_fd = fmax(worst_fd, max_diff(M, Mf, dof * dof) / max_abs(M, dof * dof));
            for (int i = 0; i < dof; i++)
                for (int j = 0; j < dof; j++)
                    worst_sym = fmax(worst_sym, fabs(M[i * dof + j] - M[j * dof + i]) / max_abs(M, dof * dof));
        }
    report("(a) M analytic vs finite differences, rel", worst_fd, 1e-9);
    report("(a) M symmetric, rel", worst_sym, 1e-14);
}

static void check_momentum_energy(void)
{
    double worst_p = 0.0, worst_T = 0.0;
    for (int s = 0; s < NSIZES; s++)
        for (int t = 0; t < TRIALS; t++) {
            orc_model m;
            double th[ORC_MAX], V[ORC_MAX_DOF], M[ORC_MAX_DOF * ORC_MAX_DOF], p[ORC_MAX_DOF], MV[ORC_MAX_DOF];
            double T, TM = 0.0;
            int dof;
            random_model(sizes[s], &m);
            random_configuration(&m, 1.0, th, V);
            dof = orc_dof(&m);
            orc_mass_matrix(&m, th, M);
            orc_momentum(&m, th, V, p);
            mat_vec(dof, M, V, MV);
            worst_p = fmax(worst_p, max_diff(p, MV, dof) / max_abs(MV, dof));
            T = orc_kinetic_energy(&m, th, V);
            for (int i = 0; i < dof; i++) TM += 0.5 * V[i] * MV[i];
            worst_T = fmax(worst_T, fabs(T - TM) / TM);
        }
    report("(b) momentum from body velocities vs M V, rel", worst_p, 1e-13);
    report("(c) kinetic energy vs 1/2 V^T M V, rel", worst_T, 1e-13);
}

/* Central differences of M(theta + e thetadot) in e: 2-point (step 1e-5) and 4th order
 * (step 1e-3). */
static void check_mass_matrix_rate(void)
{
    double worst2 = 0.0, worst4 = 0.0;
    for (int s = 1; s < NSIZES; s++)
        for (int t = 0; t < TRIALS; t++) {
            orc_model m;
            double th[ORC_MAX], V[ORC_MAX_DOF], Md[ORC_MAX_DOF * ORC_MAX_DOF];
            double Mp[4][ORC_MAX_DOF * ORC_MAX_DOF], D2[ORC_MAX_DOF * ORC_MAX_DOF], D4[ORC_MAX_DOF * ORC_MAX_DOF];
            const double off[4] = {1.0, -1.0, 2.0, -2.0};
            int dof;
            random_model(sizes[s], &m);
            random_configuration(&m, 1.0, th, V);
            dof = orc_dof(&m);
            orc_mass_matrix_rate(&m, th, V + 6, Md);
            for (int h2 = 0; h2 < 2; h2++) {
                double e = h2 ? 1e-3 : 1e-5;
                for (int j = 0; j < 4; j++) {
                    double tp[ORC_MAX];
                    for (int k = 0; k < m.n; k++) tp[k] = th[k] + off[j] * e * V[6 + k];
                    orc_mass_matrix(&m, tp, Mp[j]);
                }
                for (int i = 0; i < dof * dof; i++) {
                    if (h2)
                        D4[i] = (8.0 * (Mp[0][i] - Mp[1][i]) - (Mp[2][i] - Mp[3][i])) / (12.0 * e);
                    else
                        D2[i] = (Mp[0][i] - Mp[1][i]) / (2.0 * e);
                }
            }
            worst2 = fmax(worst2, max_diff(Md, D2, dof * dof) / max_abs(Md, dof * dof));
            worst4 = fmax(worst4, max_diff(Md, D4, dof * dof) / max_abs(Md, dof * dof));
        }
    report("(h) dM/dt complex step vs 2-point central difference, rel", worst2, 3e-8);
    report("(h) dM/dt complex step vs 4th-order central difference, rel", worst4, 3e-10);
}

/* ---- (g) momentum balance ---- */

/* dp/dt from the balance laws, in the base frame frozen at this instant:
 * dP0/dt = F - w0 x P0; dH0/dt = G(O_0) - v0 x P0 - w0 x H0;
 * dHa_j/dt = n_j . (G_j(O_j) - v(O_j) x P_j) + u_j + (w_j x n_j) . H_j,
 * where P_j, H_j, G_j are the momentum, angular momentum about O_j and external moment about
 * O_j of bodies j..N (internal joint loads cancel, the joint-j reaction force passes through
 * O_j and its couple is normal to n_j, except the motor torque u_j). */
static void balance_rate(const orc_model *m, const double *th, const double *V, const orc_loads *L,
                         double *pdot)
{
    const double zero[3] = {0.0, 0.0, 0.0}, one[4] = {1.0, 0.0, 0.0, 0.0};
    double pos[ORC_MAX + 1][3], rot[ORC_MAX + 1][3][3], w[ORC_MAX + 1][3], vc[ORC_MAX + 1][3];
    double c[ORC_MAX + 1][3], F[ORC_MAX + 1][3], x[ORC_MAX + 1][3], Tq[ORC_MAX + 1][3];
    orc_forward_kinematics(m, zero, one, th, pos, rot);
    orc_body_velocities(m, th, V, w, vc);
    for (int k = 0; k <= m->n; k++) {
        double s[3];
        rot_vec(rot[k], m->com[k], s);
        rot_vec(rot[k], L->f[k], F[k]);
        rot_vec(rot[k], L->tau[k], Tq[k]);
        rot_vec(rot[k], L->rho[k], x[k]);
        for (int i = 0; i < 3; i++) {
            c[k][i] = pos[k][i] + s[i];
            x[k][i] += pos[k][i];
        }
    }
    for (int j = 0; j <= m->n; j++) {
        double P[3] = {0, 0, 0}, H[3] = {0, 0, 0}, G[3] = {0, 0, 0}, Ff[3] = {0, 0, 0}, vo[3], t[3], r[3];
        for (int k = j; k <= m->n; k++) {
            double mv[3], Iw[3], Ib[3][3], d[3];
            for (int i = 0; i < 3; i++) {
                mv[i] = m->mass[k] * vc[k][i];
                P[i] += mv[i];
                Ff[i] += F[k][i];
                d[i] = c[k][i] - pos[j][i];
            }
            for (int a = 0; a < 3; a++)
                for (int b = 0; b < 3; b++) {
                    Ib[a][b] = 0.0;
                    for (int e = 0; e < 3; e++)
                        for (int f = 0; f < 3; f++) Ib[a][b] += rot[k][a][e] * m->inertia[k][e][f] * rot[k][b][f];
                }
            rot_vec(Ib, w[k], Iw);
            cross(d, mv, t);
            for (int i = 0; i < 3; i++) H[i] += t[i] + Iw[i];
            for (int i = 0; i < 3; i++) d[i] = x[k][i] - pos[j][i];
            cross(d, F[k], t);
            for (int i = 0; i < 3; i++) G[i] += t[i] + Tq[k][i];
        }
        rot_vec(rot[j], m->com[j], r);
        cross(w[j], r, t);
        for (int i = 0; i < 3; i++) vo[i] = vc[j][i] - t[i];
        if (j == 0) {
            double a1[3], a2[3], a3[3];
            cross(w[0], P, a1);
            cross(vo, P, a2);
            cross(w[0], H, a3);
            for (int i = 0; i < 3; i++) {
                pdot[i] = Ff[i] - a1[i];
                pdot[3 + i] = G[i] - a2[i] - a3[i];
            }
        } else {
            double n[3], a[3], vp[3], wn[3], len = norm3(m->axis[j]);
            for (int i = 0; i < 3; i++) a[i] = m->axis[j][i] / len;
            rot_vec(rot[j], a, n);
            cross(vo, P, vp);
            cross(w[j], n, wn);
            pdot[5 + j] = dot(n, G) - dot(n, vp) + L->u[j] + dot(wn, H);
        }
    }
}

static void check_momentum_balance(void)
{
    double worst = 0.0;
    int fail = 0;
    for (int s = 0; s < NSIZES; s++)
        for (int t = 0; t < TRIALS; t++) {
            orc_model m;
            orc_loads L;
            double th[ORC_MAX], V[ORC_MAX_DOF], Vd[ORC_MAX_DOF], pd[ORC_MAX_DOF], pb[ORC_MAX_DOF];
            int dof;
            random_model(sizes[s], &m);
            random_configuration(&m, 1.0, th, V);
            random_loads(&m, &L);
            dof = orc_dof(&m);
            if (orc_forward_dynamics(&m, th, V, &L, Vd)) {
                fail = 1;
                continue;
            }
            orc_momentum_rate(&m, th, V, Vd, pd);
            balance_rate(&m, th, V, &L, pb);
            worst = fmax(worst, max_diff(pd, pb, dof) / max_abs(pb, dof));
        }
    report("(g) forward dynamics ran on all random models (0 = yes)", (double)fail, 0.0);
    report("(g) M Vdot + dM/dt V vs momentum balance laws, rel", worst, 1e-12);
}

/* ---- integrations ---- */

typedef struct {
    int n;
    double kp[ORC_MAX], kd[ORC_MAX], amp[ORC_MAX], om[ORC_MAX];
} servo;

/* u_k = -Kp (theta_k - A sin(om t)) - Kd thetadot_k */
static void servo_torque(double t, const double *theta, const double *thetadot, double *u, void *user)
{
    const servo *s = user;
    for (int k = 0; k < s->n; k++) u[k] += -s->kp[k] * (theta[k] - s->amp[k] * sin(s->om[k] * t)) - s->kd[k] * thetadot[k];
}

static void initial_state(const orc_model *m, const double *th, const double *V, orc_state *s)
{
    memset(s, 0, sizeof *s);
    random_offset(0.1, 2.0, s->R0);
    random_quat(s->q0);
    memcpy(s->theta, th, sizeof(double) * (size_t)m->n);
    memcpy(s->V, V, sizeof(double) * (size_t)(6 + m->n));
}

static void check_conservation(void)
{
    const double T_end = 5.0, h = 2e-3;
    orc_model m;
    orc_state s0, s1, s2;
    double th[ORC_MAX], V[ORC_MAX_DOF], P0[3], H0[3], P1[3], H1[3], E0, E1, conv;
    int rc;
    random_model(5, &m);
    random_configuration(&m, 0.3, th, V);
    initial_state(&m, th, V, &s0);
    orc_inertial_momentum(&m, s0.R0, s0.q0, s0.theta, s0.V, P0, H0);
    E0 = orc_kinetic_energy(&m, s0.theta, s0.V);
    s1 = s0;
    s2 = s0;
    rc = orc_integrate(&m, &s1, NULL, NULL, NULL, T_end, h);
    rc |= orc_integrate(&m, &s2, NULL, NULL, NULL, T_end, 0.5 * h);
    report("(d) integrations succeeded (0 = yes)", (double)rc, 0.0);
    orc_inertial_momentum(&m, s1.R0, s1.q0, s1.theta, s1.V, P1, H1);
    E1 = orc_kinetic_energy(&m, s1.theta, s1.V);
    report("(d) 5 links, 5 s: linear momentum drift, rel", max_diff(P0, P1, 3) / norm3(P0), 1e-10);
    report("(d) 5 links, 5 s: angular momentum about origin drift, rel", max_diff(H0, H1, 3) / norm3(H0), 1e-10);
    report("(d) 5 links, 5 s: kinetic energy drift, rel", fabs(E1 - E0) / E0, 1e-10);
    conv = max_diff(s1.V, s2.V, orc_dof(&m));
    report("(d) RK4 self-convergence h = 2e-3 vs 1e-3: max |dV|", conv, 1e-10);
    conv = fmax(max_diff(s1.theta, s2.theta, m.n), max_diff(s1.q0, s2.q0, 4));
    report("(d) RK4 self-convergence h = 2e-3 vs 1e-3: max |dtheta|, |dq0|", conv, 1e-10);
}

/* Torque-free axisymmetric body, principal moments (I1, I1, I3) about the centre of mass:
 * in the principal frame w3 is constant and (w1, w2) rotates at Omega = (I3 - I1) w3 / I1;
 * the centre of mass moves uniformly. */
static void check_rigid_body(void)
{
    const double I1 = 3.0, I3 = 5.0, T_end = 20.0, h = 1e-3;
    orc_model m;
    orc_state s;
    double qp[4], Rp[3][3], d[3] = {I1, I1, I3}, wp[3], Rb[3][3], xc0[3], vc0[3], t3[3], werr = 0.0, xerr = 0.0;
    double th[ORC_MAX], V[ORC_MAX_DOF];
    memset(&m, 0, sizeof m);
    m.n = 0;
    m.mass[0] = 40.0;
    random_offset(0.1, 2.0, m.com[0]);
    random_quat(qp);
    orc_quat_to_matrix(qp, Rp);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) m.inertia[0][i][j] = Rp[i][0] * d[0] * Rp[j][0] + Rp[i][1] * d[1] * Rp[j][1] + Rp[i][2] * d[2] * Rp[j][2];
    random_configuration(&m, 0.5, th, V);
    initial_state(&m, th, V, &s);
    for (int i = 0; i < 3; i++) wp[i] = Rp[0][i] * V[3] + Rp[1][i] * V[4] + Rp[2][i] * V[5];
    orc_quat_to_matrix(s.q0, Rb);
    rot_vec(Rb, m.com[0], xc0);
    cross(V + 3, m.com[0], t3);
    for (int i = 0; i < 3; i++) {
        xc0[i] += s.R0[i];
        t3[i] += V[i];
    }
    rot_vec(Rb, t3, vc0);
    for (int step = 1; step <= 10; step++) {
        double t = T_end * step / 10.0, Om = (I3 - I1) * wp[2] / I1, we[3], w[3], xc[3];
        if (orc_integrate(&m, &s, NULL, NULL, NULL, t, h)) {
            report("(e) rigid body integration", 1.0, 0.0);
            return;
        }
        we[0] = wp[0] * cos(Om * t) - wp[1] * sin(Om * t);
        we[1] = wp[0] * sin(Om * t) + wp[1] * cos(Om * t);
        we[2] = wp[2];
        for (int i = 0; i < 3; i++) w[i] = Rp[0][i] * s.V[3] + Rp[1][i] * s.V[4] + Rp[2][i] * s.V[5];
        werr = fmax(werr, max_diff(w, we, 3) / norm3(wp));
        orc_quat_to_matrix(s.q0, Rb);
        rot_vec(Rb, m.com[0], xc);
        for (int i = 0; i < 3; i++) xc[i] += s.R0[i] - (xc0[i] + vc0[i] * t);
        xerr = fmax(xerr, norm3(xc));
    }
    report("(e) N = 0 axisymmetric: w vs analytic precession over 20 s, rel", werr, 1e-10);
    report("(e) N = 0: centre of mass vs uniform straight motion, m", xerr, 1e-10);
}

static void check_work_energy(int with_body_loads)
{
    const double T_end = 5.0, h = 2e-3;
    orc_model m;
    orc_state s;
    orc_loads L;
    servo sv;
    double th[ORC_MAX], V[ORC_MAX_DOF], E0, E1;
    random_model(5, &m);
    random_configuration(&m, 0.3, th, V);
    initial_state(&m, th, V, &s);
    sv.n = m.n;
    for (int k = 0; k < m.n; k++) {
        sv.kp[k] = uniform(1.0, 20.0);
        sv.kd[k] = uniform(0.5, 5.0);
        sv.amp[k] = uniform(0.1, 0.5);
        sv.om[k] = uniform(0.05, 0.5);
    }
    memset(&L, 0, sizeof L);
    if (with_body_loads) random_loads(&m, &L);
    E0 = orc_kinetic_energy(&m, s.theta, s.V);
    if (orc_integrate(&m, &s, &L, servo_torque, &sv, T_end, h)) {
        report("(f) work-energy integration", 1.0, 0.0);
        return;
    }
    E1 = orc_kinetic_energy(&m, s.theta, s.V);
    if (with_body_loads)
        report("(f) joint torques + body loads: (dE - work) / max(E, |work|)", fabs(E1 - E0 - s.work) / fmax(fmax(E0, E1), fabs(s.work)), 1e-10);
    else
        report("(f) servo joint torques only: (dE - work) / max(E, |work|)", fabs(E1 - E0 - s.work) / fmax(fmax(E0, E1), fabs(s.work)), 1e-10);
}

/* One link: q0 = 90 deg about x, q1 = 90 deg about z, axis x, theta = 90 deg, so
 * rot[0] = Rx(90), rot[1] = Rx(90) Rz(90) Rx(90); pos[1] = R0 + Rx(90) b. */
static void check_conventions(void)
{
    const double c = sqrt(0.5), R0[3] = {1.0, 2.0, 3.0}, q0[4] = {c, c, 0.0, 0.0};
    const double ex[3] = {1.0, 0.0, 0.0}, ey[3] = {0.0, 1.0, 0.0};
    double pos[2][3], rot[2][3][3], th = 0.5 * PI, err = 0.0, x[3];
    orc_model m;
    memset(&m, 0, sizeof m);
    m.n = 1;
    m.mass[0] = m.mass[1] = 1.0;
    for (int i = 0; i < 3; i++) m.inertia[0][i][i] = m.inertia[1][i][i] = 1.0;
    m.b[1][0] = 0.5;
    m.b[1][1] = 0.25;
    m.q[1][0] = c;
    m.q[1][3] = c;
    m.axis[1][0] = 2.0;
    orc_forward_kinematics(&m, R0, q0, &th, pos, rot);
    /* Rx(90): y -> z, z -> -y. */
    rot_vec(rot[0], ey, x);
    err = fmax(err, fabs(x[2] - 1.0) + fabs(x[0]) + fabs(x[1]));
    /* b = (0.5, 0.25, 0) -> (0.5, 0, 0.25) in inertial axes. */
    err = fmax(err, fabs(pos[1][0] - 1.5) + fabs(pos[1][1] - 2.0) + fabs(pos[1][2] - 3.25));
    /* e_y: Rx(90) -> e_z, Rz(90) -> e_z, Rx(90) -> -e_y. */
    rot_vec(rot[1], ey, x);
    err = fmax(err, fabs(x[1] + 1.0) + fabs(x[0]) + fabs(x[2]));
    /* e_x: Rx(90) -> e_x, Rz(90) -> e_y, Rx(90) -> e_z. */
    rot_vec(rot[1], ex, x);
    err = fmax(err, fabs(x[2] - 1.0) + fabs(x[0]) + fabs(x[1]));
    report("(i) right-handed R(q), Rot(a, theta); A = R(q) Rot; b in parent", err, 1e-14);
}


/* ==== trees and prismatic joints ==== */

enum { SHAPE_CHAIN, SHAPE_STAR, SHAPE_RANDOM, SHAPE_DEEP, SHAPE_BINARY, NSHAPES };

/* Random tree of n links: parents by shape, joint types mixed (about 1 in 3 prismatic;
 * all revolute when mixed == 0), gimbals with probability 1/4 where they fit: two or three
 * revolute joints in a row through one point, axes x, y (, z) of frames with no fixed
 * rotation, the inner bodies of zero mass and zero inertia. thlo/thhi: coordinate ranges
 * (revolute (-pi, pi), prismatic (-1, 1) m, a gimbal's middle joint (-1, 1) rad, away from
 * gimbal lock). Returns the number of gimbals. */
static int random_tree(int n, int shape, int mixed, orc_model *m, double *thlo, double *thhi)
{
    int gimbals = 0;
    random_model(n, m);
    m->tree = 1;
    for (int k = 1; k <= n; k++) {
        int p;
        switch (shape) {
        case SHAPE_CHAIN: p = k - 1; break;
        case SHAPE_STAR: p = 0; break;
        case SHAPE_RANDOM: p = (int)(urand() * k); break;
        case SHAPE_DEEP: p = urand() < 0.75 ? k - 1 : (int)(urand() * k); break;
        default: p = k / 2; break;
        }
        if (p > k - 1) p = k - 1;
        m->parent[k] = p;
        m->type[k] = mixed && urand() < 0.35 ? ORC_PRISMATIC : ORC_REVOLUTE;
        thlo[k - 1] = m->type[k] == ORC_PRISMATIC ? -1.0 : -PI;
        thhi[k - 1] = -thlo[k - 1];
    }
    for (int k = 1; k <= n; k++) {
        const int len = urand() < 0.5 ? 2 : 3;
        if (k + len - 1 > n || urand() >= 0.25) continue;
        /* joints k .. k+len-1; bodies k .. k+len-2 massless; the parents of the followers
         * are the gimbal's frames in a row */
        for (int g = 0; g < len; g++) {
            const int j = k + g;
            m->type[j] = ORC_REVOLUTE;
            thlo[j - 1] = -PI;
            thhi[j - 1] = PI;
            memset(m->axis[j], 0, sizeof m->axis[j]);
            m->axis[j][g] = 1.0;
            if (g > 0) {
                m->parent[j] = j - 1;
                memset(m->b[j], 0, sizeof m->b[j]);
                m->q[j][0] = 1.0;
                m->q[j][1] = m->q[j][2] = m->q[j][3] = 0.0;
            }
            if (g < len - 1) {
                m->mass[j] = 0.0;
                memset(m->com[j], 0, sizeof m->com[j]);
                memset(m->inertia[j], 0, sizeof m->inertia[j]);
            }
        }
        thlo[k] = -1.0;
        thhi[k] = 1.0;
        gimbals++;
        k += len - 1;
    }
    return gimbals;
}

static void tree_configuration(const orc_model *m, const double *thlo, const double *thhi,
                               double rate, double *theta, double *V)
{
    for (int k = 0; k < m->n; k++) theta[k] = uniform(thlo[k], thhi[k]);
    for (int i = 0; i < 6 + m->n; i++) V[i] = uniform(-rate, rate);
}

/* Depth of the tree: the longest path from the base, in joints. */
static int tree_depth(const orc_model *m)
{
    int depth[ORC_MAX + 1] = {0}, d = 0;
    for (int k = 1; k <= m->n; k++) {
        depth[k] = depth[orc_parent(m, k)] + 1;
        if (depth[k] > d) d = depth[k];
    }
    return d;
}

/* Balance laws over subtrees (tree version of balance_rate), frozen base frame:
 * dP0/dt = F - w0 x P0; dH0/dt = G(O_0) - v0 x P0 - w0 x H0; over the subtree S_j of joint j,
 * revolute dHa_j/dt = n_j . (G_j(O_j) - v(O_j) x P_j) + u_j + (w_j x n_j) . H_j
 * (the parent's reaction passes through O_j, its couple is normal to n_j but for u_j);
 * prismatic dHa_j/dt = n_j . F_j + u_j + (w_j x n_j) . P_j (the reaction force is normal to
 * n_j but for u_j). Everything from forward kinematics and body velocities only. */
static void tree_balance_rate(const orc_model *m, const double *th, const double *V,
                              const orc_loads *L, double *pdot)
{
    const double zero[3] = {0.0, 0.0, 0.0}, one[4] = {1.0, 0.0, 0.0, 0.0};
    double pos[ORC_MAX + 1][3], rot[ORC_MAX + 1][3][3], w[ORC_MAX + 1][3], vc[ORC_MAX + 1][3];
    double c[ORC_MAX + 1][3], F[ORC_MAX + 1][3], x[ORC_MAX + 1][3], Tq[ORC_MAX + 1][3];
    orc_forward_kinematics(m, zero, one, th, pos, rot);
    orc_body_velocities(m, th, V, w, vc);
    for (int k = 0; k <= m->n; k++) {
        double s[3];
        rot_vec(rot[k], m->com[k], s);
        rot_vec(rot[k], L->f[k], F[k]);
        rot_vec(rot[k], L->tau[k], Tq[k]);
        rot_vec(rot[k], L->rho[k], x[k]);
        for (int i = 0; i < 3; i++) {
            c[k][i] = pos[k][i] + s[i];
            x[k][i] += pos[k][i];
        }
    }
    for (int j = 0; j <= m->n; j++) {
        double P[3] = {0, 0, 0}, H[3] = {0, 0, 0}, G[3] = {0, 0, 0}, Ff[3] = {0, 0, 0}, vo[3], t[3], r[3];
        for (int k = j; k <= m->n; k++) {
            double mv[3], Iw[3], Ib[3][3], d[3];
            int up = k;
            while (up > j) up = orc_parent(m, up);
            if (up != j) continue;
            for (int i = 0; i < 3; i++) {
                mv[i] = m->mass[k] * vc[k][i];
                P[i] += mv[i];
                Ff[i] += F[k][i];
                d[i] = c[k][i] - pos[j][i];
            }
            for (int a = 0; a < 3; a++)
                for (int b = 0; b < 3; b++) {
                    Ib[a][b] = 0.0;
                    for (int e = 0; e < 3; e++)
                        for (int f = 0; f < 3; f++) Ib[a][b] += rot[k][a][e] * m->inertia[k][e][f] * rot[k][b][f];
                }
            rot_vec(Ib, w[k], Iw);
            cross(d, mv, t);
            for (int i = 0; i < 3; i++) H[i] += t[i] + Iw[i];
            for (int i = 0; i < 3; i++) d[i] = x[k][i] - pos[j][i];
            cross(d, F[k], t);
            for (int i = 0; i < 3; i++) G[i] += t[i] + Tq[k][i];
        }
        rot_vec(rot[j], m->com[j], r);
        cross(w[j], r, t);
        for (int i = 0; i < 3; i++) vo[i] = vc[j][i] - t[i];
        if (j == 0) {
            double a1[3], a2[3], a3[3];
            cross(w[0], P, a1);
            cross(vo, P, a2);
            cross(w[0], H, a3);
            for (int i = 0; i < 3; i++) {
                pdot[i] = Ff[i] - a1[i];
                pdot[3 + i] = G[i] - a2[i] - a3[i];
            }
        } else {
            double n[3], a[3], vp[3], wn[3], len = norm3(m->axis[j]);
            for (int i = 0; i < 3; i++) a[i] = m->axis[j][i] / len;
            rot_vec(rot[j], a, n);
            cross(w[j], n, wn);
            if (m->type[j] == ORC_PRISMATIC) {
                pdot[5 + j] = dot(n, Ff) + L->u[j] + dot(wn, P);
            } else {
                cross(vo, P, vp);
                pdot[5 + j] = dot(n, G) - dot(n, vp) + L->u[j] + dot(wn, H);
            }
        }
    }
}

/* (Ta) (Tb) (Tc) (Th) (Tg) on random trees, N = 0..ORC_MAX, every shape, mixed types. */
static void check_tree_static(void)
{
    double w_fd = 0.0, w_sym = 0.0, w_p = 0.0, w_T = 0.0, w_d2 = 0.0, w_d4 = 0.0, w_bal = 0.0;
    int fail = 0, cases = 0, gimbals = 0, prism = 0, depth_seen[ORC_MAX + 1] = {0}, depths = 0;
    for (int n = 0; n <= ORC_MAX; n++)
        for (int shape = 0; shape < NSHAPES; shape++)
            for (int t = 0; t < 2; t++) {
                orc_model m;
                orc_loads L;
                double lo[ORC_MAX], hi[ORC_MAX], th[ORC_MAX], V[ORC_MAX_DOF];
                double M[ORC_MAX_DOF * ORC_MAX_DOF], Mf[ORC_MAX_DOF * ORC_MAX_DOF], MV[ORC_MAX_DOF];
                double p[ORC_MAX_DOF], Md[ORC_MAX_DOF * ORC_MAX_DOF], Vd[ORC_MAX_DOF], pd[ORC_MAX_DOF], pb[ORC_MAX_DOF];
                double Mp[4][ORC_MAX_DOF * ORC_MAX_DOF], D2[ORC_MAX_DOF * ORC_MAX_DOF], D4[ORC_MAX_DOF * ORC_MAX_DOF];
                const double off[4] = {1.0, -1.0, 2.0, -2.0};
                double T, TM = 0.0, Ms;
                int dof;
                gimbals += random_tree(n, shape, 1, &m, lo, hi);
                for (int k = 1; k <= n; k++) prism += m.type[k] == ORC_PRISMATIC;
                if (!depth_seen[tree_depth(&m)]) depths++;
                depth_seen[tree_depth(&m)] = 1;
                tree_configuration(&m, lo, hi, 1.0, th, V);
                random_loads(&m, &L);
                dof = orc_dof(&m);
                cases++;
                orc_mass_matrix(&m, th, M);
                orc_mass_matrix_fd(&m, th, Mf);
                Ms = max_abs(M, dof * dof);
                w_fd = fmax(w_fd, max_diff(M, Mf, dof * dof) / Ms);
                for (int i = 0; i < dof; i++)
                    for (int j = 0; j < dof; j++) w_sym = fmax(w_sym, fabs(M[i * dof + j] - M[j * dof + i]) / Ms);
                orc_momentum(&m, th, V, p);
                mat_vec(dof, M, V, MV);
                w_p = fmax(w_p, max_diff(p, MV, dof) / max_abs(MV, dof));
                T = orc_kinetic_energy(&m, th, V);
                for (int i = 0; i < dof; i++) TM += 0.5 * V[i] * MV[i];
                w_T = fmax(w_T, fabs(T - TM) / TM);
                if (n > 0) {
                    orc_mass_matrix_rate(&m, th, V + 6, Md);
                    for (int h2 = 0; h2 < 2; h2++) {
                        double e = h2 ? 1e-3 : 1e-5;
                        for (int j = 0; j < 4; j++) {
                            double tp[ORC_MAX];
                            for (int k = 0; k < m.n; k++) tp[k] = th[k] + off[j] * e * V[6 + k];
                            orc_mass_matrix(&m, tp, Mp[j]);
                        }
                        for (int i = 0; i < dof * dof; i++) {
                            if (h2)
                                D4[i] = (8.0 * (Mp[0][i] - Mp[1][i]) - (Mp[2][i] - Mp[3][i])) / (12.0 * e);
                            else
                                D2[i] = (Mp[0][i] - Mp[1][i]) / (2.0 * e);
                        }
                    }
                    w_d2 = fmax(w_d2, max_diff(Md, D2, dof * dof) / max_abs(Md, dof * dof));
                    w_d4 = fmax(w_d4, max_diff(Md, D4, dof * dof) / max_abs(Md, dof * dof));
                }
                if (orc_forward_dynamics(&m, th, V, &L, Vd)) {
                    fail++;
                    continue;
                }
                orc_momentum_rate(&m, th, V, Vd, pd);
                tree_balance_rate(&m, th, V, &L, pb);
                w_bal = fmax(w_bal, max_diff(pd, pb, dof) / max_abs(pb, dof));
            }
    printf("     %d random trees N = 0..%d (%d prismatic joints, %d gimbals, %d distinct depths)\n",
           cases, ORC_MAX, prism, gimbals, depths);
    report("(Ta) trees: M analytic vs finite differences, rel", w_fd, 1e-9);
    report("(Ta) trees: M symmetric, rel", w_sym, 1e-14);
    report("(Tb) trees: momentum from body velocities vs M V, rel", w_p, 1e-13);
    report("(Tc) trees: kinetic energy vs 1/2 V^T M V, rel", w_T, 1e-13);
    report("(Th) trees: dM/dt complex step vs 2-point central difference", w_d2, 3e-8);
    report("(Th) trees: dM/dt complex step vs 4th-order central difference", w_d4, 3e-10);
    report("(Tg) trees: forward dynamics failures (0 = none)", (double)fail, 0.0);
    report("(Tg) trees: M Vdot + dM/dt V vs subtree balance laws, rel", w_bal, 1e-12);
}

/* A fixed 10-link tree: two branches off the base, one with a 3-axis gimbal, prismatic
 * joints in both, a branch off the middle of the first. */
static void sample_tree(orc_model *m, double *th, double *V, double rate)
{
    static const int par[11] = {0, 0, 1, 2, 3, 0, 5, 6, 7, 2, 9};
    static const int typ[11] = {0, 0, 1, 0, 0, 0, 0, 0, 1, 1, 0};
    double lo[ORC_MAX], hi[ORC_MAX];
    random_model(10, m);
    m->tree = 1;
    for (int k = 1; k <= 10; k++) {
        m->parent[k] = par[k];
        m->type[k] = typ[k];
        lo[k - 1] = typ[k] ? -0.5 : -PI;
        hi[k - 1] = -lo[k - 1];
    }
    /* gimbal: joints 5, 6, 7 (bodies 5, 6 massless) through one point, axes x, y, z */
    for (int g = 0; g < 3; g++) {
        int j = 5 + g;
        memset(m->axis[j], 0, sizeof m->axis[j]);
        m->axis[j][g] = 1.0;
        if (g > 0) {
            memset(m->b[j], 0, sizeof m->b[j]);
            m->q[j][0] = 1.0;
            m->q[j][1] = m->q[j][2] = m->q[j][3] = 0.0;
        }
        if (g < 2) {
            m->mass[j] = 0.0;
            memset(m->com[j], 0, sizeof m->com[j]);
            memset(m->inertia[j], 0, sizeof m->inertia[j]);
        }
    }
    lo[5] = -1.0;
    hi[5] = 1.0;
    tree_configuration(m, lo, hi, rate, th, V);
}

/* Largest difference of the physical state (V, theta, q0, R0). */
static double state_diff(const orc_model *m, const orc_state *a, const orc_state *b)
{
    double d = fmax(max_diff(a->V, b->V, orc_dof(m)), max_diff(a->theta, b->theta, m->n));
    return fmax(d, fmax(max_diff(a->q0, b->q0, 4), max_diff(a->R0, b->R0, 3)));
}

static void check_tree_conservation(void)
{
    const double T_end = 5.0, h = 2e-3;
    orc_model m;
    orc_state s0, s1, s2, s4, s8;
    double th[ORC_MAX], V[ORC_MAX_DOF], P0[3], H0[3], P1[3], H1[3], E0, E1, e1, e2, e4;
    int rc;
    sample_tree(&m, th, V, 0.3);
    initial_state(&m, th, V, &s0);
    orc_inertial_momentum(&m, s0.R0, s0.q0, s0.theta, s0.V, P0, H0);
    E0 = orc_kinetic_energy(&m, s0.theta, s0.V);
    s1 = s2 = s4 = s8 = s0;
    rc = orc_integrate(&m, &s1, NULL, NULL, NULL, T_end, h);
    rc |= orc_integrate(&m, &s2, NULL, NULL, NULL, T_end, 0.5 * h);
    report("(Td) tree integrations succeeded (0 = yes)", (double)rc, 0.0);
    orc_inertial_momentum(&m, s1.R0, s1.q0, s1.theta, s1.V, P1, H1);
    E1 = orc_kinetic_energy(&m, s1.theta, s1.V);
    report("(Td) 10-link tree, 5 s: linear momentum drift, rel", max_diff(P0, P1, 3) / norm3(P0), 1e-10);
    report("(Td) 10-link tree, 5 s: angular momentum about origin drift, rel", max_diff(H0, H1, 3) / norm3(H0), 1e-10);
    report("(Td) 10-link tree, 5 s: kinetic energy drift, rel", fabs(E1 - E0) / E0, 1e-10);
    report("(Td) tree RK4 self-convergence h = 2e-3 vs 1e-3: max state diff", state_diff(&m, &s1, &s2), 1e-10);
    /* order: errors of h = 0.2, 0.1, 0.05 over 2 s against h = 0.0125 */
    s1 = s2 = s4 = s8 = s0;
    rc = orc_integrate(&m, &s1, NULL, NULL, NULL, 2.0, 0.2);
    rc |= orc_integrate(&m, &s2, NULL, NULL, NULL, 2.0, 0.1);
    rc |= orc_integrate(&m, &s4, NULL, NULL, NULL, 2.0, 0.05);
    rc |= orc_integrate(&m, &s8, NULL, NULL, NULL, 2.0, 0.0125);
    e1 = state_diff(&m, &s1, &s8);
    e2 = state_diff(&m, &s2, &s8);
    e4 = state_diff(&m, &s4, &s8);
    printf("     RK4 order on the tree: errors %.3e %.3e %.3e, ratios %.2f %.2f\n", e1, e2, e4, e1 / e2, e2 / e4);
    report("(Td) tree RK4 order: |log2(e(h)/e(h/2)) - 4|, worst of two", fmax(fabs(log2(e1 / e2) - 4.0), fabs(log2(e2 / e4) - 4.0)) + (double)rc, 0.3);
}

static void check_tree_work_energy(void)
{
    const double T_end = 5.0, h = 2e-3;
    orc_model m;
    orc_state s;
    orc_loads L;
    servo sv;
    double th[ORC_MAX], V[ORC_MAX_DOF], E0, E1;
    sample_tree(&m, th, V, 0.3);
    initial_state(&m, th, V, &s);
    sv.n = m.n;
    for (int k = 0; k < m.n; k++) {
        sv.kp[k] = uniform(1.0, 20.0);
        sv.kd[k] = uniform(0.5, 5.0);
        sv.amp[k] = uniform(0.1, 0.3);
        sv.om[k] = uniform(0.05, 0.5);
    }
    random_loads(&m, &L);
    E0 = orc_kinetic_energy(&m, s.theta, s.V);
    if (orc_integrate(&m, &s, &L, servo_torque, &sv, T_end, h)) {
        report("(Tf) tree work-energy integration", 1.0, 0.0);
        return;
    }
    E1 = orc_kinetic_energy(&m, s.theta, s.V);
    report("(Tf) tree, servo joint torques/forces + body loads: (dE - work) / max(E, |work|)",
           fabs(E1 - E0 - s.work) / fmax(fmax(E0, E1), fabs(s.work)), 1e-10);
}

/* One prismatic link: q1 = 90 deg about z, axis x (link frame), theta = 0.5 m,
 * b = (1, 0, 0): O_1 = O_0 + b + R(q1) x theta = (1, 0.5, 0), rot[1] = Rz(90) (no
 * rotation by theta). A body force along the slide changes only P and Ha_1 (unit
 * coefficient): Q = [f; c x f; f] for a force f along the slide at the link's centre of mass. */
static void check_prismatic_conventions(void)
{
    const double c = sqrt(0.5), R0[3] = {0.0, 0.0, 0.0}, q0[4] = {1.0, 0.0, 0.0, 0.0};
    double pos[2][3], rot[2][3][3], th = 0.5, err = 0.0, Q[ORC_MAX_DOF];
    orc_model m;
    orc_loads L;
    memset(&m, 0, sizeof m);
    memset(&L, 0, sizeof L);
    m.n = 1;
    m.tree = 1;
    m.parent[1] = 0;
    m.type[1] = ORC_PRISMATIC;
    m.mass[0] = m.mass[1] = 1.0;
    for (int i = 0; i < 3; i++) m.inertia[0][i][i] = m.inertia[1][i][i] = 1.0;
    m.b[1][0] = 1.0;
    m.q[1][0] = c;
    m.q[1][3] = c;
    m.axis[1][0] = 3.0;
    orc_forward_kinematics(&m, R0, q0, &th, pos, rot);
    err = fmax(err, fabs(pos[1][0] - 1.0) + fabs(pos[1][1] - 0.5) + fabs(pos[1][2]));
    err = fmax(err, fabs(rot[1][0][1] + 1.0) + fabs(rot[1][1][0] - 1.0) + fabs(rot[1][2][2] - 1.0));
    /* force 2 N along the link's x (= base y) at the link origin */
    L.f[1][0] = 2.0;
    orc_generalized_force(&m, &th, &L, Q);
    /* Q_v = (0, 2, 0); Q_w = O_1 x F = (1, 0.5, 0) x (0, 2, 0) = (0, 0, 2); Q_theta = 2 */
    err = fmax(err, fabs(Q[0]) + fabs(Q[1] - 2.0) + fabs(Q[2]) + fabs(Q[3]) + fabs(Q[4]) + fabs(Q[5] - 2.0) + fabs(Q[6] - 2.0));
    report("(Ti) prismatic: A = R(q), O_1 = O_0 + b + R(q) a theta; force along the slide", err, 1e-14);
}

/* (Tj) Base of mass m0, centre of mass at O_0, principal inertia diag(I0x, I0y, I0z); one
 * prismatic link along the base x axis through O_0 (b = 0, q = 1), a small body of mass m
 * with its centre of mass at O_1 and inertia diag(J, J, J). Spin w about z, slide rate v.
 * Every centre of mass stays on the rotating x axis and the motion stays in the x-y plane.
 * Relative vector of the centres, rho = r e_x (r = theta), reduced mass mu = m0 m/(m0 + m):
 * the angular momentum about the system centre of mass is H = (Iz + mu r^2) w with
 * Iz = I0z + J (rho x rho' = r^2 w e_z), conserved (the joint load is internal);
 * relative motion along the slide: mu (r'' - w^2 r) = f, f the joint force on the link.
 * With the central force f(r) = -mu r H^2 / (Iz + mu r^2)^2 (a function of r only),
 * r'' = 0: r(t) = r0 + v t, w(t) = H / (Iz + mu r(t)^2) and the spin angle
 * phi(t) = H / (v sqrt(Iz mu)) (atan(sqrt(mu/Iz) r(t)) - atan(sqrt(mu/Iz) r0)). */
typedef struct {
    double mu, Iz, H;
} slider;

static void slider_force(double t, const double *theta, const double *thetadot, double *u, void *user)
{
    const slider *s = user;
    const double r = theta[0], d = s->Iz + s->mu * r * r;
    (void)t;
    (void)thetadot;
    u[0] += -s->mu * r * s->H * s->H / (d * d);
}

static void check_slider_closed_form(void)
{
    const double m0 = 100.0, m1 = 5.0, J = 0.01, I0[3] = {30.0, 40.0, 50.0}, r0 = 0.5, v = 0.2, w0 = 1.0;
    const double T_end = 10.0, h = 1e-2;
    orc_model m;
    orc_state s;
    slider sl;
    double werr = 0.0, rerr = 0.0, perr = 0.0, herr = 0.0, P[3], H[3], Hz0 = 0.0;
    memset(&m, 0, sizeof m);
    m.n = 1;
    m.tree = 1;
    m.type[1] = ORC_PRISMATIC;
    m.mass[0] = m0;
    m.mass[1] = m1;
    for (int i = 0; i < 3; i++) {
        m.inertia[0][i][i] = I0[i];
        m.inertia[1][i][i] = J;
    }
    m.q[1][0] = 1.0;
    m.axis[1][0] = 1.0;
    sl.mu = m0 * m1 / (m0 + m1);
    sl.Iz = I0[2] + J;
    sl.H = (sl.Iz + sl.mu * r0 * r0) * w0;
    memset(&s, 0, sizeof s);
    s.q0[0] = 1.0;
    s.theta[0] = r0;
    /* total momentum zero: (m0 + m1) v0 + m1 (v e_x + w r0 e_y) = 0 */
    s.V[0] = -m1 * v / (m0 + m1);
    s.V[1] = -m1 * w0 * r0 / (m0 + m1);
    s.V[5] = w0;
    s.V[6] = v;
    for (int step = 1; step <= 20; step++) {
        const double t = T_end * step / 20.0, r = r0 + v * t, a = sqrt(sl.mu / sl.Iz);
        const double w = sl.H / (sl.Iz + sl.mu * r * r);
        const double phi = sl.H / (v * sqrt(sl.Iz * sl.mu)) * (atan(a * r) - atan(a * r0));
        double qe[4] = {cos(0.5 * phi), 0.0, 0.0, sin(0.5 * phi)}, dq = 0.0, dqm = 0.0;
        if (orc_integrate(&m, &s, NULL, slider_force, &sl, t, h)) {
            report("(Tj) slider integration", 1.0, 0.0);
            return;
        }
        rerr = fmax(rerr, fmax(fabs(s.theta[0] - r), fabs(s.V[6] - v)) / r);
        werr = fmax(werr, fmax(fabs(s.V[5] - w), fmax(fabs(s.V[3]), fabs(s.V[4]))) / w0);
        for (int i = 0; i < 4; i++) {
            dq = fmax(dq, fabs(s.q0[i] - qe[i]));
            dqm = fmax(dqm, fabs(s.q0[i] + qe[i]));
        }
        perr = fmax(perr, fmin(dq, dqm));
        orc_inertial_momentum(&m, s.R0, s.q0, s.theta, s.V, P, H);
        if (step == 1) Hz0 = H[2];
        herr = fmax(herr, fmax(fabs(H[2] - sl.H), fmax(fabs(H[0]), fabs(H[1]))) / sl.H);
    }
    printf("     slider: r 0.5 -> %.2f m, spin %.3f -> %.3f rad/s (H = %.4f N m s)\n", r0 + v * T_end, w0,
           sl.H / (sl.Iz + sl.mu * (r0 + v * T_end) * (r0 + v * T_end)), Hz0);
    report("(Tj) slider closed form, 10 s at h = 0.01: r, rdot vs r0 + v t, rel", rerr, 1e-10);
    report("(Tj) slider closed form: w vs H / (Iz + mu r^2), rel", werr, 1e-10);
    report("(Tj) slider closed form: attitude quaternion vs spin angle phi(t)", perr, 1e-10);
    report("(Tj) slider closed form: inertial H vs (Iz + mu r0^2) w0 e_z, rel", herr, 1e-12);
}

int main(void)
{
    check_conventions();
    check_mass_matrix();
    check_momentum_energy();
    check_mass_matrix_rate();
    check_momentum_balance();
    check_conservation();
    check_rigid_body();
    check_work_energy(0);
    check_work_energy(1);
    check_prismatic_conventions();
    check_tree_static();
    check_tree_conservation();
    check_tree_work_energy();
    check_slider_closed_form();
    printf("%s: %d failure(s)\n", failures ? "FAILED" : "PASSED", failures);
    return failures ? 1 : 0;
}
