/* covariance_propagation.c - the linear covariance of an msd-sim manoeuvre: the initial
 * uncertainty of the base attitude, joint angles and joint rates carried through the run by
 * the step Jacobians (msd_step_jacobians), to be compared with an msd-mc campaign of the same
 * scenario and dispersions (tests/tools/covariance_vs_monte_carlo.sh does).
 *
 *   covariance_propagation MODEL.urdf --scenario FILE --dispersions FILE [--dt S] [--t-end S]
 *                          [--integrator rk4|rk45] [--out FILE]
 *
 * The arguments are msd-mc's (defaults 0.01 s, 10 s, rk4; rk45 with fixed steps only), and
 * the run is msd-mc's run, bit for bit: the URDF model rebuilt from its bodies
 * (msd_model_build_tree), the dispersions applied by mc_apply, the set-up, load callback
 * (the scenario's loads, then the joint controller) and step schedule of tools/msd_sim's
 * sim_core. Every line of the dispersion file must be "attitude.C|theta.J|thetadot.J add
 * normal 0 SIGMA": independent zero-mean normal draws p of those initial values.
 *
 * THE PROPAGATION. x is msd_linearize.h's state [P0; H0; Ha; r_inertial; q_base; theta; hw].
 *   in:   x_0 = S(p), S what msd-mc does with the draws (q = q0 q(r), the momenta of the drawn
 *         angles and rates at the scenario's base velocity and rate: msd_state_set through
 *         sim_core_setup); P_0 = S' diag(sigma^2) S'^T, S' by differences of S itself.
 *   step: P_{k+1} = Phi_k P_k Phi_k^T along the nominal run (no process noise), Phi_k
 *         including the controller's feedback (the callback is part of f).
 *   out:  y = [r (3); theta (n); thetadot (n); w_base (3)], r the rotation vector of
 *         q_nom^* q (base frame, rad), thetadot and w_base from msd_rates_get; P_y = G P G^T,
 *         G = dy/dx by differences at the nominal state (q normalised first: P's quaternion
 *         block lies in the tangent of the unit sphere, Phi's rows end with the derivative of
 *         the normalisation).
 * Differences: fourth order (Richardson on central differences), steps 1e-4 (1 + |v|).
 *
 * WHAT THE LINEARISATION NEEDS of the scenario, refused otherwise (exit 2, one line): the
 * controller's reference must not depend on the draws, so with theta dispersed the first
 * control point is a step at t <= 0 (msd_control_init holds the initial, drawn, angles until
 * the first point, and a move starts from them); no wheel_hold with attitude dispersed (it
 * holds the drawn attitude); no events; no adaptive steps.
 *
 * Output: the standard deviations and correlations of y at t = 0 and t_end on stdout; with
 * --out, a text file (written fully or not at all, tools/common/tool_output.h) with the lines
 *   names N1 .. Nm | q_end qw qx qy qz | y_end y1 .. ym | t_end T | P0 row (m lines) |
 *   P_end row (m lines)
 * (q_end, y_end the nominal final attitude and y, %.17g). Exit 0, 2 on bad input, 1 when the
 * run or the output fails. */
#include "dispersion.h"
#include "msd.h"
#include "msd_linearize.h"
#include "msd_urdf.h"
#include "scenario.h"
#include "sim_core.h"
#include "tool_output.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define TEXT_MAX (256 * 1024)
#define NY_MAX (6 + 2 * MSD_MAX_LINKS)
#define NP_MAX (3 + 2 * MSD_MAX_LINKS)
#define NX MSD_LIN_MAX_X

static const char PROG[] = "covariance_propagation";

/* Static storage: a sim_core is ~0.2 MB and the step Jacobians' workspace ~0.3 MB. */
static struct {
    sim_core core;           /* the nominal run */
    sim_core scratch;        /* the perturbed set-ups of the differences */
    msd_model nominal;       /* the URDF model */
    scenario sc_nominal;
    mc_campaign camp;
    msd_body base;
    msd_link links[MSD_MAX_LINKS];
    msd_urdf_parser parser;
    msd_step_jacobian_work jw;
    msd_work work;
    char text[TEXT_MAX + 1];
    double Phi[NX * NX], Gamma[NX * MSD_LIN_MAX_U], tmp[NX * NX];
    double P[NX * NX];                      /* covariance of x */
    double Sx[NX * NP_MAX];                 /* d x_0 / d p */
    double Gy[NY_MAX * NX];                 /* d y / d x */
    double Py0[NY_MAX * NY_MAX], Pyend[NY_MAX * NY_MAX];
} G;

typedef struct options {
    const char *model_path, *scenario_path, *disp_path, *out_path;
    double dt, t_end;
    int rk45;
} options;

/* ---- the state as a vector (msd_linearize.h's order) ---- */

static int x_entries(const msd_model *m, msd_state *s, double **e)
{
    double *fields[7] = {s->P0, s->H0, s->Ha, s->r_inertial, s->q_base, s->theta, s->hw};
    const int len[7] = {3, 3, m->n, 3, 4, m->n, m->n_wheels};
    int k = 0;
    for (int f = 0; f < 7; ++f) {
        for (int i = 0; i < len[f]; ++i) {
            e[k++] = &fields[f][i];
        }
    }
    return k;
}

/* ---- quaternions (scalar first) ---- */

static void quat_mul(const double a[4], const double b[4], double o[4])
{
    o[0] = a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3];
    o[1] = a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2];
    o[2] = a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1];
    o[3] = a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0];
}

/* The rotation vector of q_ref^* q (the turn from q_ref to q, base axes of q_ref), rad. */
static void rotation_vector(const double q_ref[4], const double q[4], double r[3])
{
    const double c[4] = {q_ref[0], -q_ref[1], -q_ref[2], -q_ref[3]};
    double d[4];
    quat_mul(c, q, d);
    const double v = sqrt(d[1] * d[1] + d[2] * d[2] + d[3] * d[3]);
    const double sg = d[0] < 0.0 ? -1.0 : 1.0;
    const double f = v > 0.0 ? sg * 2.0 * atan2(v, fabs(d[0])) / v : 2.0;
    for (int i = 0; i < 3; ++i) {
        r[i] = f * d[i + 1];
    }
}

/* ---- the output y = [r; theta; thetadot; w_base] of a state ---- */

static msd_status output_of(const msd_model *m, const msd_state *s, const double q_ref[4],
                            double *y)
{
    msd_state t = *s;
    const double *q = t.q_base;
    const double nq = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    for (int i = 0; i < 4; ++i) {
        t.q_base[i] /= nq;
    }
    msd_rates r;
    const msd_status st = msd_rates_get(m, &t, &G.work, &r);
    if (st != MSD_OK) {
        return st;
    }
    const int n = m->n;
    rotation_vector(q_ref, t.q_base, y);
    for (int k = 0; k < n; ++k) {
        y[3 + k] = t.theta[k];
        y[3 + n + k] = r.thetadot[k];
    }
    for (int i = 0; i < 3; ++i) {
        y[3 + 2 * n + i] = r.w_base[i];
    }
    return MSD_OK;
}

/* G = dy/dx at s (ny x nx), fourth-order differences. */
static msd_status output_jacobian(const msd_model *m, const msd_state *s, const double q_ref[4],
                                  int nx, int ny, double *Gy)
{
    static const double mult[4] = {1.0, -1.0, 2.0, -2.0};
    double *e[NX], yv[4][NY_MAX];
    for (int j = 0; j < nx; ++j) {
        msd_state t = *s;
        x_entries(m, &t, e);
        const double x0 = *e[j], h = 1e-4 * (1.0 + fabs(x0));
        for (int c = 0; c < 4; ++c) {
            *e[j] = x0 + mult[c] * h;
            const msd_status st = output_of(m, &t, q_ref, yv[c]);
            if (st != MSD_OK) {
                return st;
            }
        }
        for (int i = 0; i < ny; ++i) {
            Gy[i * nx + j] =
                (8.0 * (yv[0][i] - yv[1][i]) - (yv[2][i] - yv[3][i])) / (12.0 * h);
        }
    }
    return MSD_OK;
}

/* ---- the initial state of a draw, as msd-mc makes it ---- */

/* x_0 of the draws values (c->camp.count of them) into the sim_core c; *stage names a
 * failing step. */
static msd_status setup_run(sim_core *c, const double *values, const char **stage)
{
    mc_apply(&G.camp, values, &G.nominal, &G.sc_nominal, &G.base, G.links, &c->sc);
    *stage = "model";
    const msd_status st =
        msd_model_build_tree(&c->model, &G.base, G.links, &G.nominal.parent[1], G.nominal.n);
    return st != MSD_OK ? st : sim_core_setup(c, stage);
}

/* Sx = d x_0 / d p (nx x np), fourth-order differences of setup_run. */
static msd_status initial_jacobian(int nx, int np)
{
    static const double mult[4] = {1.0, -1.0, 2.0, -2.0};
    double values[MC_MAX_PARAMS], xv[4][NX], *e[NX];
    for (int j = 0; j < np; ++j) {
        for (int i = 0; i < np; ++i) {
            values[i] = G.camp.param[i].nominal;
        }
        const double p0 = values[j], h = 1e-4 * (1.0 + fabs(p0));
        for (int c = 0; c < 4; ++c) {
            values[j] = p0 + mult[c] * h;
            const char *stage = NULL;
            const msd_status st = setup_run(&G.scratch, values, &stage);
            if (st != MSD_OK) {
                return st;
            }
            x_entries(&G.scratch.model, &G.scratch.state, e);
            for (int i = 0; i < nx; ++i) {
                xv[c][i] = *e[i];
            }
        }
        for (int i = 0; i < nx; ++i) {
            G.Sx[i * np + j] = (8.0 * (xv[0][i] - xv[1][i]) - (xv[2][i] - xv[3][i])) / (12.0 * h);
        }
    }
    return MSD_OK;
}

/* ---- small dense products (row-major) ---- */

/* C = A B A^T: A is r x c, B c x c, C r x r (t: c x r scratch). */
static void congruence(int r, int c, const double *A, const double *B, double *t, double *C)
{
    for (int k = 0; k < c; ++k) {
        for (int i = 0; i < r; ++i) {
            double sum = 0.0;
            for (int l = 0; l < c; ++l) {
                sum += B[k * c + l] * A[i * c + l];
            }
            t[k * r + i] = sum; /* (B A^T)[k][i] */
        }
    }
    for (int i = 0; i < r; ++i) {
        for (int j = 0; j < r; ++j) {
            double sum = 0.0;
            for (int k = 0; k < c; ++k) {
                sum += A[i * c + k] * t[k * r + j];
            }
            C[i * r + j] = sum;
        }
    }
    for (int i = 0; i < r; ++i) { /* symmetric to round-off: made exactly so */
        for (int j = 0; j < i; ++j) {
            const double m = 0.5 * (C[i * r + j] + C[j * r + i]);
            C[i * r + j] = C[j * r + i] = m;
        }
    }
}

/* ---- input ---- */

static int bad(const char *what, const char *arg)
{
    fprintf(stderr, "%s: %s%s%s%s\n", PROG, what, arg ? " '" : "", arg ? arg : "", arg ? "'" : "");
    return 0;
}

static int parse_options(int argc, char **argv, options *o)
{
    memset(o, 0, sizeof(*o));
    o->dt = 0.01;
    o->t_end = 10.0;
    for (int i = 1; i < argc; ++i) {
        const char *a = argv[i];
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (a[0] != '-') {
            if (o->model_path != NULL) {
                return bad("more than one model file given:", a);
            }
            o->model_path = a;
            continue;
        }
        if (v == NULL) {
            return bad("unknown or incomplete option", a);
        }
        ++i;
        if (strcmp(a, "--scenario") == 0) {
            o->scenario_path = v;
        } else if (strcmp(a, "--dispersions") == 0) {
            o->disp_path = v;
        } else if (strcmp(a, "--out") == 0) {
            o->out_path = v;
        } else if (strcmp(a, "--integrator") == 0) {
            if (strcmp(v, "rk4") != 0 && strcmp(v, "rk45") != 0) {
                return bad("--integrator must be rk4 or rk45, got", v);
            }
            o->rk45 = strcmp(v, "rk45") == 0;
        } else if (strcmp(a, "--dt") == 0 || strcmp(a, "--t-end") == 0) {
            double x = 0.0;
            if (!scenario_number(v, 0, &x) || !(x > 0.0)) {
                return bad("--dt and --t-end need a finite positive number, got", v);
            }
            *(a[2] == 'd' ? &o->dt : &o->t_end) = x;
        } else {
            return bad("unknown option", a);
        }
    }
    if (o->model_path == NULL || o->scenario_path == NULL || o->disp_path == NULL) {
        fprintf(stderr, "usage: %s MODEL.urdf --scenario FILE --dispersions FILE [--dt S] "
                        "[--t-end S] [--integrator rk4|rk45] [--out FILE]\n", PROG);
        return 0;
    }
    if (sim_core_steps(o->t_end, o->dt) == 0) {
        return bad("--t-end / --dt: too many steps", NULL);
    }
    return 1;
}

/* The model, scenario and dispersions, and what the linearisation needs of them. */
static int load_inputs(const options *o)
{
    if (!sim_load_urdf(&G.parser, PROG, o->model_path, 0, &G.nominal)) {
        return 0;
    }
    scenario_defaults(&G.sc_nominal);
    size_t len = 0;
    int line = 0;
    char msg[200];
    if (!sim_read_file(o->scenario_path, G.text, TEXT_MAX, &len)) {
        return 0;
    }
    if (scenario_parse_model(G.text, len, &G.nominal, &G.sc_nominal, &line, msg, sizeof(msg)) !=
        MSD_OK) {
        fprintf(stderr, "%s:%d: %s\n", o->scenario_path, line, msg);
        return 0;
    }
    if (!sim_read_file(o->disp_path, G.text, TEXT_MAX, &len)) {
        return 0;
    }
    if (mc_parse(G.text, len, &G.nominal, &G.sc_nominal, &G.camp, &line, msg, sizeof(msg)) !=
        MSD_OK) {
        fprintf(stderr, "%s:%d: %s\n", o->disp_path, line, msg);
        return 0;
    }
    int has_theta = 0, has_att = 0;
    for (int i = 0; i < G.camp.count; ++i) {
        const mc_param *p = &G.camp.param[i];
        const int kind_ok = p->target == MC_T_ATTITUDE || p->target == MC_T_THETA ||
                            p->target == MC_T_THETADOT;
        if (!kind_ok || p->mode != MC_ADD || p->dist.kind != MC_NORMAL || p->dist.a != 0.0) {
            fprintf(stderr, "%s:%d: '%s': only attitude.C, theta.J and thetadot.J with "
                            "'add normal 0 SIGMA' are propagated\n", o->disp_path, p->line,
                    p->name);
            return 0;
        }
        has_theta |= p->target == MC_T_THETA;
        has_att |= p->target == MC_T_ATTITUDE;
    }
    const scenario *sc = &G.sc_nominal;
    if (has_theta && sc->control &&
        !(sc->points > 0 && sc->point[0].t <= 0.0 &&
          sc->point[0].transition == MSD_CONTROL_STEP)) {
        fprintf(stderr, "%s: theta is dispersed, and the controller's reference starts from the "
                        "drawn angles: give a first 'control point 0 step ...'\n",
                o->scenario_path);
        return 0;
    }
    if (has_att && sc->wheel_hold) {
        fprintf(stderr, "%s: wheel_hold holds the drawn attitude: not propagated\n",
                o->scenario_path);
        return 0;
    }
    if (sc->events > 0) {
        fprintf(stderr, "%s: events are not propagated\n", o->scenario_path);
        return 0;
    }
    return 1;
}

/* ---- output ---- */

static void print_matrix_summary(const char *title, int ny, const double *P, char names[][24])
{
    printf("%s\n  std dev:", title);
    for (int i = 0; i < ny; ++i) {
        printf(" %s %.4g", names[i], sqrt(fmax(P[i * ny + i], 0.0)));
    }
    printf("\n  correlations (rows and columns in the order above; '-' where a std dev is 0):\n");
    for (int i = 0; i < ny; ++i) {
        printf("  %-11s", names[i]);
        for (int j = 0; j < ny; ++j) {
            if (P[i * ny + i] > 0.0 && P[j * ny + j] > 0.0) {
                const double d = sqrt(P[i * ny + i] * P[j * ny + j]);
                printf(" %6.3f", P[i * ny + j] / d);
            } else {
                printf("      -");
            }
        }
        printf("\n");
    }
}

static int write_out(const char *path, int ny, char names[][24], const double q_end[4],
                     const double *y_end, double t_end)
{
    static tool_output out;
    if (!tool_output_open(&out, PROG, path)) {
        return 0;
    }
    FILE *f = out.f;
    fprintf(f, "# %s: linear covariance of y at t = 0 and t_end (rad, rad/s; r relative to the"
               " nominal attitude of that time, base frame)\nnames", PROG);
    for (int i = 0; i < ny; ++i) {
        fprintf(f, " %s", names[i]);
    }
    fprintf(f, "\nq_end %.17g %.17g %.17g %.17g\ny_end", q_end[0], q_end[1], q_end[2], q_end[3]);
    for (int i = 0; i < ny; ++i) {
        fprintf(f, " %.17g", y_end[i]);
    }
    fprintf(f, "\nt_end %.17g\n", t_end);
    for (int m = 0; m < 2; ++m) {
        const double *P = m == 0 ? G.Py0 : G.Pyend;
        for (int i = 0; i < ny; ++i) {
            fprintf(f, "%s", m == 0 ? "P0" : "P_end");
            for (int j = 0; j < ny; ++j) {
                fprintf(f, " %.17g", P[i * ny + j]);
            }
            fputc('\n', f);
        }
    }
    if (!tool_output_ok(&out)) {
        tool_output_discard(&out);
        return 0;
    }
    return tool_output_close(&out);
}

/* ---- main ---- */

static int fail(const char *what, msd_status st)
{
    fprintf(stderr, "%s: %s: %s\n", PROG, what, msd_status_str(st));
    return 1;
}

int main(int argc, char **argv)
{
    static options o;
    if (!parse_options(argc, argv, &o) || !load_inputs(&o)) {
        return 2;
    }
    const msd_step_options opt = sim_core_options(o.rk45, 0.0, 16);
    sim_core *c = &G.core;
    const int np = G.camp.count;
    double values[MC_MAX_PARAMS];
    for (int i = 0; i < np; ++i) {
        values[i] = G.camp.param[i].nominal;
    }
    const char *stage = NULL;
    msd_status st = setup_run(c, values, &stage);
    if (st != MSD_OK) {
        fprintf(stderr, "%s: %s: %s: %s\n", PROG, o.scenario_path, stage, msd_status_str(st));
        return 2;
    }
    int nx = 0, nu = 0;
    st = msd_linear_sizes(&c->model, &nx, &nu);
    if (st != MSD_OK) {
        return fail("sizes", st);
    }
    const int n = c->model.n, ny = 6 + 2 * n;
    char names[NY_MAX][24];
    snprintf(names[0], 24, "rx");
    snprintf(names[1], 24, "ry");
    snprintf(names[2], 24, "rz");
    for (int k = 1; k <= n; ++k) {
        snprintf(names[2 + k], 24, "theta_%d", k);
        snprintf(names[2 + n + k], 24, "thetadot_%d", k);
    }
    snprintf(names[3 + 2 * n], 24, "wx");
    snprintf(names[4 + 2 * n], 24, "wy");
    snprintf(names[5 + 2 * n], 24, "wz");

    /* P_0 = S' diag(sigma^2) S'^T */
    st = initial_jacobian(nx, np);
    if (st != MSD_OK) {
        return fail("initial state of a perturbed draw", st);
    }
    static double Pp[NP_MAX * NP_MAX];
    memset(Pp, 0, sizeof(Pp));
    for (int i = 0; i < np; ++i) {
        Pp[i * np + i] = G.camp.param[i].dist.b * G.camp.param[i].dist.b;
    }
    congruence(nx, np, G.Sx, Pp, G.tmp, G.P);
    double q_ref[4];
    memcpy(q_ref, c->state.q_base, sizeof(q_ref));
    st = output_jacobian(&c->model, &c->state, q_ref, nx, ny, G.Gy);
    if (st == MSD_OK) {
        congruence(ny, nx, G.Gy, G.P, G.tmp, G.Py0);
    }

    /* P_{k+1} = Phi_k P_k Phi_k^T along the nominal run, msd-mc's step schedule */
    const long steps = sim_core_steps(o.t_end, o.dt);
    for (long i = 1; i <= steps && st == MSD_OK; ++i) {
        const double h = sim_core_step_length(i, steps, &c->state, o.t_end, o.dt);
        static msd_state next;
        st = msd_step_jacobians(&c->model, &c->state, &c->loads, h, &opt, MSD_LINEARIZE_AUTO,
                                &G.jw, G.Phi, G.Gamma, &next);
        if (st == MSD_OK) {
            c->state = next;
            static double Pn[NX * NX];
            congruence(nx, nx, G.Phi, G.P, G.tmp, Pn);
            memcpy(G.P, Pn, sizeof(double) * (size_t)(nx * nx));
        }
    }
    if (st != MSD_OK) {
        return fail("step", st);
    }
    double y_end[NY_MAX];
    memcpy(q_ref, c->state.q_base, sizeof(q_ref));
    st = output_of(&c->model, &c->state, q_ref, y_end);
    if (st == MSD_OK) {
        st = output_jacobian(&c->model, &c->state, q_ref, nx, ny, G.Gy);
    }
    if (st != MSD_OK) {
        return fail("output", st);
    }
    congruence(ny, nx, G.Gy, G.P, G.tmp, G.Pyend);

    printf("%s: %s, %s, %d joints, %ld steps of %g s to t = %.9g s (%s), %d dispersed values\n",
           PROG, o.model_path, o.scenario_path, n, steps, o.dt, c->state.t,
           o.rk45 ? "RK45 fixed" : "RK4", np);
    print_matrix_summary("P0 (t = 0):", ny, G.Py0, names);
    print_matrix_summary("P_end (t = t_end):", ny, G.Pyend, names);
    printf("std dev ratio end / start:");
    for (int i = 0; i < ny; ++i) {
        const double s0 = sqrt(fmax(G.Py0[i * ny + i], 0.0));
        const double s1 = sqrt(fmax(G.Pyend[i * ny + i], 0.0));
        if (s0 > 1e-6 * s1) {
            printf(" %s %.3g", names[i], s1 / s0);
        } else { /* exactly 0, or the differences' round-off (the base rate's, ~1e-11) */
            printf(" %s (from %.1e)", names[i], s0);
        }
    }
    printf("\n");
    if (o.out_path != NULL && !write_out(o.out_path, ny, names, c->state.q_base, y_end, c->state.t)) {
        return 1;
    }
    return 0;
}
