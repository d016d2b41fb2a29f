/*
 * gen_four_body.c - writes the reference trajectory of the four-body regression case
 * (models/four_body_case.h, shared with the example) with the independent test oracle.
 *
 * Integrator: classical RK4 (orc_integrate), fixed step; quaternion renormalised after every
 * step; the servo torques are evaluated at every RK stage. The case is run twice, with
 * h = GEN_STEP = 0.0025 s and h/2 = 0.00125 s, for 1000 s; the rows written are those of the
 * h/2 run (800000 steps, about 30 s of CPU for both runs).
 * Measured self-convergence (max over the 101 rows of |run(h) - run(h/2)|):
 *   rates (v0, w0, thetadot): 1.2e-13 (m/s, rad/s)   <- required below 1e-11 rad/s
 *   angles theta:             5.5e-14 rad
 *   attitude q0:              4.3e-12
 *   position R0:              1.1e-11 m
 * RK4 error scales as h^4 (h = 0.005 vs 0.00125 differ by 2.0e-12 in the rates), so the error of
 * the h/2 run is about 1/15 of these figures. Physics residuals of the h/2 run over 1000 s
 * (the servo torques are internal): inertial momentum drift 3.7e-12 N s (|P| = 8.6 N s),
 * angular momentum about the origin 3.7e-11 N m s (|H| = 20.5 N m s), |dE - work| 4.8e-13 J
 * (E0 = 0.32 J). The program fails (exit 1) if the rate self-convergence exceeds 1e-11.
 *
 * Usage: gen_four_body [output.csv]   (default four_body_ref.csv)
 * Output: header line, then one row every 10 s (t = 0..1000, 101 rows): t, v0 (3), w0 (3),
 * thetadot (3), theta (3), q0 (w x y z), R0 (3), printed with %.17g.
 */
#include "four_body_case.h"
#include "oracle.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define GEN_STEP 0.0025
#define ROWS 101
#define COLS 20

/* Oracle model of the case. */
static void build_model(orc_model *m)
{
    memset(m, 0, sizeof *m);
    m->n = FOUR_BODY_LINKS;
    m->mass[0] = four_body.base_mass;
    memcpy(m->com[0], four_body.base_com, sizeof four_body.base_com);
    memcpy(m->inertia[0], four_body.base_inertia, sizeof four_body.base_inertia);
    for (int k = 1; k <= FOUR_BODY_LINKS; k++) {
        m->mass[k] = four_body.link_mass[k - 1];
        memcpy(m->com[k], four_body.link_com[k - 1], sizeof four_body.link_com[0]);
        memcpy(m->inertia[k], four_body.link_inertia[k - 1], sizeof four_body.link_inertia[0]);
        memcpy(m->b[k], four_body.link_b[k - 1], sizeof four_body.link_b[0]);
        memcpy(m->q[k], four_body.link_q[k - 1], sizeof four_body.link_q[0]);
        memcpy(m->axis[k], four_body.link_axis[k - 1], sizeof four_body.link_axis[0]);
    }
}

static void initial_state(orc_state *s)
{
    memset(s, 0, sizeof *s);
    memcpy(s->R0, four_body.R0, sizeof four_body.R0);
    memcpy(s->q0, four_body.q0, sizeof four_body.q0);
    memcpy(s->theta, four_body.theta0, sizeof four_body.theta0);
    memcpy(s->V, four_body.v0, sizeof four_body.v0);
    memcpy(s->V + 3, four_body.w0, sizeof four_body.w0);
    memcpy(s->V + 6, four_body.thetadot0, sizeof four_body.thetadot0);
}

/* Principal moments of a symmetric 3x3 matrix by cyclic Jacobi rotations, ascending. */
static void principal_moments(const double J[3][3], double ev[3])
{
    double a[3][3];
    memcpy(a, J, sizeof a);
    for (int sweep = 0; sweep < 50; sweep++)
        for (int p = 0; p < 2; p++)
            for (int q = p + 1; q < 3; q++) {
                double th, c, s;
                if (fabs(a[p][q]) < 1e-300) continue;
                th = 0.5 * atan2(2.0 * a[p][q], a[q][q] - a[p][p]);
                c = cos(th);
                s = sin(th);
                for (int k = 0; k < 3; k++) {
                    double akp = a[k][p], akq = a[k][q];
                    a[k][p] = c * akp - s * akq;
                    a[k][q] = s * akp + c * akq;
                }
                for (int k = 0; k < 3; k++) {
                    double apk = a[p][k], aqk = a[q][k];
                    a[p][k] = c * apk - s * aqk;
                    a[q][k] = s * apk + c * aqk;
                }
            }
    for (int i = 0; i < 3; i++) ev[i] = a[i][i];
    for (int i = 0; i < 2; i++)
        for (int j = i + 1; j < 3; j++)
            if (ev[j] < ev[i]) {
                double t = ev[i];
                ev[i] = ev[j];
                ev[j] = t;
            }
}

/* Every inertia positive definite with principal moments obeying I1 + I2 >= I3. */
static int check_inertias(const orc_model *m)
{
    int bad = 0;
    for (int k = 0; k <= m->n; k++) {
        double ev[3];
        principal_moments(m->inertia[k], ev);
        printf("body %d principal moments %.6g %.6g %.6g kg m^2\n", k, ev[0], ev[1], ev[2]);
        if (!(ev[0] > 0.0) || ev[0] + ev[1] < ev[2]) bad = 1;
    }
    return bad;
}

/* Effective joint inertia 1 / (M^-1)_kk at t = 0 and the servo's natural frequency and
 * damping ratio about it (Gauss-Jordan inverse of M). */
static void servo_diagnostics(const orc_model *m, const double *theta)
{
    int dof = orc_dof(m);
    double M[ORC_MAX_DOF * ORC_MAX_DOF], X[ORC_MAX_DOF * ORC_MAX_DOF];
    orc_mass_matrix(m, theta, M);
    for (int i = 0; i < dof * dof; i++) X[i] = (i / dof == i % dof) ? 1.0 : 0.0;
    for (int c = 0; c < dof; c++) {
        double piv = M[c * dof + c];
        for (int j = 0; j < dof; j++) {
            M[c * dof + j] /= piv;
            X[c * dof + j] /= piv;
        }
        for (int r = 0; r < dof; r++) {
            double f = M[r * dof + c];
            if (r == c) continue;
            for (int j = 0; j < dof; j++) {
                M[r * dof + j] -= f * M[c * dof + j];
                X[r * dof + j] -= f * X[c * dof + j];
            }
        }
    }
    for (int k = 0; k < m->n; k++) {
        double J = 1.0 / X[(6 + k) * dof + 6 + k];
        printf("joint %d: effective inertia %.4g kg m^2, natural frequency %.3g rad/s, damping "
               "ratio %.2f\n",
               k + 1, J, sqrt(four_body.kp[k] / J), four_body.kd[k] / (2.0 * sqrt(four_body.kp[k] * J)));
    }
}

typedef struct {
    double umax[FOUR_BODY_LINKS];
} servo_log;

/* Physics residuals along a run: the servo torques are internal, so the inertial momentum and
 * the angular momentum about the inertial origin are conserved, and the kinetic energy
 * changes by the work of the joint torques. */
typedef struct {
    double P0[3], H0[3], E0;
    double dP, dH, dE;
} invariants;

static void track(const orc_model *m, const orc_state *s, invariants *iv, int first)
{
    double P[3], H[3], E = orc_kinetic_energy(m, s->theta, s->V);
    orc_inertial_momentum(m, s->R0, s->q0, s->theta, s->V, P, H);
    if (first) {
        memcpy(iv->P0, P, sizeof P);
        memcpy(iv->H0, H, sizeof H);
        iv->E0 = E;
        iv->dP = iv->dH = iv->dE = 0.0;
        return;
    }
    for (int i = 0; i < 3; i++) {
        iv->dP = fmax(iv->dP, fabs(P[i] - iv->P0[i]));
        iv->dH = fmax(iv->dH, fabs(H[i] - iv->H0[i]));
    }
    iv->dE = fmax(iv->dE, fabs(E - iv->E0 - s->work));
}

/* Oracle callback: add the servo torques, record their largest magnitude. */
static void servo_cb(double t, const double *theta, const double *thetadot, double *u, void *user)
{
    servo_log *log = user;
    double us[FOUR_BODY_LINKS];
    four_body_servo(t, theta, thetadot, us);
    for (int k = 0; k < FOUR_BODY_LINKS; k++) {
        u[k] += us[k];
        log->umax[k] = fmax(log->umax[k], fabs(us[k]));
    }
}

static void store_row(const orc_state *s, double *row)
{
    row[0] = s->t;
    memcpy(row + 1, s->V, sizeof(double) * 9);
    memcpy(row + 10, s->theta, sizeof(double) * 3);
    memcpy(row + 13, s->q0, sizeof(double) * 4);
    memcpy(row + 17, s->R0, sizeof(double) * 3);
}

/* Integrate the case with step h, sampling every 10 s. */
static int run(const orc_model *m, double h, double rows[ROWS][COLS], servo_log *log,
               invariants *iv)
{
    orc_state s;
    initial_state(&s);
    memset(log, 0, sizeof *log);
    store_row(&s, rows[0]);
    track(m, &s, iv, 1);
    for (int i = 1; i < ROWS; i++) {
        if (orc_integrate(m, &s, NULL, servo_cb, log, FOUR_BODY_T_SAMPLE * (double)i, h)) return 1;
        store_row(&s, rows[i]);
        track(m, &s, iv, 0);
    }
    return 0;
}

/* Largest |a - b| over all rows in columns [c0, c1). */
static double column_diff(double a[ROWS][COLS], double b[ROWS][COLS], int c0, int c1)
{
    double d = 0.0;
    for (int i = 0; i < ROWS; i++)
        for (int c = c0; c < c1; c++) d = fmax(d, fabs(a[i][c] - b[i][c]));
    return d;
}

static int write_csv(const char *path, double rows[ROWS][COLS])
{
    FILE *f = fopen(path, "w");
    if (!f) return 1;
    fprintf(f, "t,v0x,v0y,v0z,w0x,w0y,w0z,thetadot1,thetadot2,thetadot3,theta1,theta2,theta3,"
               "q0w,q0x,q0y,q0z,R0x,R0y,R0z\n");
    for (int i = 0; i < ROWS; i++)
        for (int c = 0; c < COLS; c++) fprintf(f, "%.17g%c", rows[i][c], c + 1 < COLS ? ',' : '\n');
    return fclose(f) != 0;
}

static double coarse[ROWS][COLS], fine[ROWS][COLS];

int main(int argc, char **argv)
{
    const char *path = argc > 1 ? argv[1] : "four_body_ref.csv";
    orc_model m;
    servo_log log;
    invariants iv;
    double drate, dang, dq, dpos;
    build_model(&m);
    if (check_inertias(&m)) {
        fprintf(stderr, "gen_four_body: non-physical inertia\n");
        return 1;
    }
    servo_diagnostics(&m, four_body.theta0);
    if (run(&m, GEN_STEP, coarse, &log, &iv) || run(&m, 0.5 * GEN_STEP, fine, &log, &iv)) {
        fprintf(stderr, "gen_four_body: integration failed\n");
        return 1;
    }
    printf("largest servo torques %.3g %.3g %.3g N m\n", log.umax[0], log.umax[1], log.umax[2]);
    printf("h/2 run: |P| %.3g N s, |H| %.3g N m s, E0 %.3g J; drift of P %.2e N s, of H %.2e "
           "N m s, |dE - work| %.2e J\n",
           sqrt(iv.P0[0] * iv.P0[0] + iv.P0[1] * iv.P0[1] + iv.P0[2] * iv.P0[2]),
           sqrt(iv.H0[0] * iv.H0[0] + iv.H0[1] * iv.H0[1] + iv.H0[2] * iv.H0[2]), iv.E0, iv.dP, iv.dH,
           iv.dE);
    drate = column_diff(coarse, fine, 1, 10);
    dang = column_diff(coarse, fine, 10, 13);
    dq = column_diff(coarse, fine, 13, 17);
    dpos = column_diff(coarse, fine, 17, 20);
    printf("self-convergence h = %g vs h/2 over %g s: rates %.2e, theta %.2e, q0 %.2e, R0 %.2e\n",
           GEN_STEP, FOUR_BODY_T_END, drate, dang, dq, dpos);
    if (write_csv(path, fine)) {
        fprintf(stderr, "gen_four_body: cannot write %s\n", path);
        return 1;
    }
    return drate > 1e-11 ? 1 : 0;
}
