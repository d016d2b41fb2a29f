/* msd-mc - Monte Carlo campaigns of msd-sim simulations: a model (URDF), a base scenario
 * (msd-sim's format) and a dispersion file (format: dispersion.h) give runs 0, 1, 2, ...; run
 * k is a pure function of (campaign seed, k), so any range or shard of runs can be run on any
 * machine, in any order, and merged (msd-mc-merge).
 *
 *   msd-mc MODEL.urdf --dispersions FILE [--scenario FILE] [--runs A:B | --runs K]
 *          [--shard I/N] [--seed S] [--dt S] [--t-end S] [--integrator rk4|rk45] [--tol X]
 *          [--max-substeps N] [--out FILE.csv|FILE.jsonl] [--format csv|jsonl]
 *          [--traj DIR] [--traj-every S] [--ee X,Y,Z] [--sample-only] [--quiet]
 *          [--mimic-error]
 *
 * One summary row per run (columns in USAGE below), to stdout (or --out -) or to --out FILE,
 * written as tool_output.h says (a regular file in full or not at all, through FILE.tmp
 * renamed at the end; a device or FIFO in place; symbolic links followed); --traj files the
 * same way. Exit status 0 when the campaign ran (whatever the runs' own status), 2 on bad
 * input (one line "file:line: message" on stderr, no output), 1 on an output failure (one
 * line naming the file). No heap: everything is in static storage. */
#include "dispersion.h"
#include "mc_columns.h"
#include "msd.h"
#include "msd_control.h"
#include "msd_urdf.h"
#include "scenario.h"
#include "sim_core.h"
#include "tool_output.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define TEXT_MAX (256 * 1024)
#define PATH_MAX_MC 4096
#define MAX_COLS (4 + MC_MAX_PARAMS + 14 + 2 * MSD_MAX_LINKS + MC_METRIC_COUNT)

static const char USAGE[] =
    "usage: msd-mc MODEL.urdf --dispersions FILE [--scenario FILE] [--runs A:B | --runs K]\n"
    "              [--shard I/N] [--seed S] [--dt S] [--t-end S] [--integrator rk4|rk45]\n"
    "              [--tol X] [--max-substeps N] [--out FILE.csv|FILE.jsonl]\n"
    "              [--format csv|jsonl] [--traj DIR] [--traj-every S] [--ee X,Y,Z]\n"
    "              [--sample-only] [--quiet] [--mimic-error]\n"
    "Runs a Monte Carlo campaign of msd-sim simulations of MODEL.urdf (a tree of revolute and\n"
    "prismatic joints; bodies and joints by index or URDF name in both files): the base scenario\n"
    "(msd-sim format) with the model and scenario values dispersed as the dispersion file says\n"
    "(format: tools/msd_mc/dispersion.h, docs/monte_carlo.md). Run k depends only on\n"
    "(seed, k): any subset of runs can be run anywhere and merged with msd-mc-merge.\n"
    "  --dispersions FILE  the dispersions, the campaign seed and optionally 'runs N'\n"
    "  --scenario FILE     the base scenario (default: at rest, no control)\n"
    "  --runs A:B          runs A..B-1 (default 0:N of the 'runs N' line); --runs K: run K\n"
    "  --shard I/N         of those, runs A+I, A+I+N, A+I+2N, ... (0 <= I < N)\n"
    "  --seed S            override the file's campaign seed\n"
    "  --dt, --t-end, --integrator, --tol, --max-substeps   as msd-sim (0.01 s, 10 s, rk4;\n"
    "                      at most 10^9 steps per run; --max-substeps needs rk45 and --tol)\n"
    "  --out FILE          summary file (default, or -: standard output), csv or jsonl by\n"
    "                      extension. A regular file is replaced only when complete\n"
    "                      (FILE.tmp, fsync, rename; killed by SIGINT/SIGTERM/SIGHUP: removed;\n"
    "                      by SIGKILL or a power loss: left, and replaced by the next run); a\n"
    "                      device or FIFO is written in place; a symbolic link's target is\n"
    "                      written\n"
    "  --format F          csv (default) or jsonl (one JSON object per line)\n"
    "  --traj DIR          also write each run's msd-sim CSV to DIR/run_NNNNNN.csv (the same\n"
    "                      way; DIR must be a writable directory, checked first);\n"
    "                      --traj-every S: a row every S seconds (default every step)\n"
    "  --ee X,Y,Z          end-effector point in the frame of link n (the last link; in a tree\n"
    "                      a leaf), m (default: its nominal centre of mass)\n"
    "  --sample-only       write only run, seed and the sampled values (no simulation)\n"
    "  --quiet             no progress or summary lines on stderr (the URDF loader's warnings,\n"
    "                      one line each, are printed all the same)\n"
    "  --mimic-error       a <mimic> on a moving joint is an error (exit 2), not a warning\n"
    "Numbers are decimal: no hexadecimal floats, no nan; inf only where the scenario and\n"
    "dispersion formats allow it.\n"
    "Summary columns: run, seed, status (ok, invalid_model, invalid_state, invalid_control,\n"
    "step_failed, event_failed: a capture, release or mass change refused), error (the msd\n"
    "status, empty when ok), one column per dispersed parameter\n"
    "(its sampled value), the final state t_end x y z qw qx qy qz vx vy vz wx wy wz theta_k\n"
    "thetadot_k (as msd-sim: rad, rad/s; a prismatic joint m, m/s), and the metrics\n"
    "att_max_deg (deg), w_base_max (rad/s), torque_max (N m; N for a prismatic joint's force),\n"
    "theta_err (rad; m for a prismatic joint), ee_err (m), energy_err (J), p_err (N s),\n"
    "h_err (N m s). Columns of dispersed parameters are named by index (theta.3, not a joint\n"
    "name).\n";

typedef struct prog {
    sim_core core;            /* the run being simulated */
    msd_model nominal;        /* the URDF model */
    scenario sc_nominal;      /* the base scenario */
    mc_campaign camp;
    msd_body base;            /* a run's sampled model inputs */
    msd_link links[MSD_MAX_LINKS];
    double values[MC_MAX_PARAMS];
    msd_urdf_parser parser;
    char text[TEXT_MAX + 1];
    char names[MAX_COLS][MC_NAME_MAX];
    int cols;
} prog;

static prog G; /* static storage: the program allocates nothing on the heap */

/* ---- options ---- */

typedef struct options {
    const char *model_path, *scenario_path, *disp_path, *out_path, *traj_dir;
    double dt, t_end, tol, traj_every;
    int rk45, max_sub, has_max_sub, jsonl, sample_only, quiet, has_ee, has_seed, has_runs;
    int mimic_error;
    double ee[3];
    unsigned long long seed;
    long long run_a, run_b, shard_i, shard_n;
} options;

static int bad(const char *what, const char *arg)
{
    if (arg != NULL) {
        fprintf(stderr, "msd-mc: %s '%s'\n", what, arg);
    } else {
        fprintf(stderr, "msd-mc: %s\n", what);
    }
    return 0;
}

static int parse_positive(const char *arg, double *out)
{
    double v = 0.0;
    if (!scenario_number(arg, 0, &v) || !(v > 0.0)) {
        return 0;
    }
    *out = v;
    return 1;
}

/* X,Y,Z: three decimal numbers. */
static int parse_xyz(const char *arg, double out[3])
{
    char buf[256];
    const size_t len = strlen(arg);
    if (len >= sizeof(buf)) {
        return 0;
    }
    memcpy(buf, arg, len + 1);
    char *p = buf;
    for (int k = 0; k < 3; ++k) {
        char *comma = strchr(p, ',');
        if ((k < 2) != (comma != NULL)) {
            return 0;
        }
        if (comma != NULL) {
            *comma = '\0';
        }
        if (!scenario_number(p, 0, &out[k])) {
            return 0;
        }
        p = comma != NULL ? comma + 1 : p;
    }
    return 1;
}

static int parse_ll(const char *s, const char **rest, long long lo, long long hi, long long *out)
{
    char *end = NULL;
    if (!(s[0] >= '0' && s[0] <= '9')) {
        return 0;
    }
    errno = 0;
    const long long v = strtoll(s, &end, 10);
    if (end == s || errno == ERANGE || v < lo || v > hi) {
        return 0;
    }
    *out = v;
    *rest = end;
    return 1;
}

/* Parses the command line; 0 (after a message) on bad input, -1 for --help. */
static int parse_options(int argc, char **argv, options *o)
{
    memset(o, 0, sizeof(*o));
    o->dt = 0.01;
    o->t_end = 10.0;
    o->max_sub = 16;
    o->shard_n = 1;
    const char *format = NULL;
    for (int i = 1; i < argc; ++i) {
        const char *a = argv[i];
        const int has = i + 1 < argc;
        const char *v = has ? argv[i + 1] : NULL;
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            return -1;
        } else if (strcmp(a, "--sample-only") == 0) {
            o->sample_only = 1;
        } else if (strcmp(a, "--quiet") == 0) {
            o->quiet = 1;
        } else if (strcmp(a, "--mimic-error") == 0) {
            o->mimic_error = 1;
        } else if (!has && a[0] == '-') {
            return bad("unknown or incomplete option", a);
        } else if (strcmp(a, "--scenario") == 0) {
            o->scenario_path = argv[++i];
        } else if (strcmp(a, "--dispersions") == 0) {
            o->disp_path = argv[++i];
        } else if (strcmp(a, "--out") == 0) {
            o->out_path = argv[++i];
        } else if (strcmp(a, "--traj") == 0) {
            o->traj_dir = argv[++i];
        } else if (strcmp(a, "--format") == 0) {
            format = argv[++i];
            if (strcmp(format, "csv") != 0 && strcmp(format, "jsonl") != 0) {
                return bad("--format must be csv or jsonl, got", format);
            }
        } else if (strcmp(a, "--dt") == 0 || strcmp(a, "--t-end") == 0 ||
                   strcmp(a, "--traj-every") == 0 || strcmp(a, "--tol") == 0) {
            double *dst = strcmp(a, "--dt") == 0       ? &o->dt
                          : strcmp(a, "--t-end") == 0  ? &o->t_end
                          : strcmp(a, "--tol") == 0    ? &o->tol
                                                       : &o->traj_every;
            if (!parse_positive(argv[++i], dst)) {
                fprintf(stderr, "msd-mc: %s needs a finite positive decimal number, got '%s'\n", a, v);
                return 0;
            }
            if (dst == &o->tol && !(o->tol < 1.0)) {
                return bad("--tol must be in (0, 1)", NULL);
            }
        } else if (strcmp(a, "--max-substeps") == 0) {
            const char *rest = NULL;
            long long m = 0;
            if (!parse_ll(argv[++i], &rest, 1, MSD_MAX_SUBSTEPS_LIMIT, &m) || *rest != '\0') {
                return bad("--max-substeps must be an integer in 1..1000, got", v);
            }
            o->max_sub = (int)m;
            o->has_max_sub = 1;
        } else if (strcmp(a, "--integrator") == 0) {
            ++i;
            if (strcmp(v, "rk4") == 0 || strcmp(v, "rk45") == 0) {
                o->rk45 = v[2] == '4' && v[3] == '5';
            } else {
                return bad("--integrator must be rk4 or rk45, got", v);
            }
        } else if (strcmp(a, "--seed") == 0) {
            char *end = NULL;
            errno = 0;
            o->seed = strtoull(argv[++i], &end, 0);
            if (end == v || *end != '\0' || v[0] == '-' || v[0] == '+' || errno == ERANGE) {
                return bad("--seed needs an unsigned 64-bit integer, got", v);
            }
            o->has_seed = 1;
        } else if (strcmp(a, "--runs") == 0) {
            const char *rest = NULL;
            ++i;
            if (!parse_ll(v, &rest, 0, MC_MAX_RUN - 1, &o->run_a)) {
                return bad("--runs needs A:B (0 <= A < B <= 10^15) or K, got", v);
            }
            if (*rest == '\0') {
                o->run_b = o->run_a + 1;
            } else if (*rest != ':' || !parse_ll(rest + 1, &rest, o->run_a + 1, MC_MAX_RUN, &o->run_b) ||
                       *rest != '\0') {
                return bad("--runs needs A:B (0 <= A < B <= 10^15) or K, got", v);
            }
            o->has_runs = 1;
        } else if (strcmp(a, "--shard") == 0) {
            const char *rest = NULL;
            ++i;
            if (!parse_ll(v, &rest, 0, MC_MAX_RUN, &o->shard_i) || *rest != '/' ||
                !parse_ll(rest + 1, &rest, 1, MC_MAX_RUN, &o->shard_n) || *rest != '\0' ||
                o->shard_i >= o->shard_n) {
                return bad("--shard needs I/N with 0 <= I < N, got", v);
            }
        } else if (strcmp(a, "--ee") == 0) {
            if (!parse_xyz(argv[++i], o->ee)) {
                return bad("--ee needs X,Y,Z (three finite decimal numbers), got", v);
            }
            o->has_ee = 1;
        } else if (a[0] == '-') {
            return bad("unknown or incomplete option", a);
        } else if (o->model_path == NULL) {
            o->model_path = a;
        } else {
            return bad("more than one model file given:", a);
        }
    }
    if (o->model_path == NULL) {
        fputs(USAGE, stderr);
        return 0;
    }
    if (o->disp_path == NULL) {
        return bad("--dispersions FILE is required (see --help)", NULL);
    }
    if (o->tol > 0.0 && !o->rk45) {
        return bad("--tol needs --integrator rk45", NULL);
    }
    if (o->has_max_sub && !(o->rk45 && o->tol > 0.0)) {
        return bad("--max-substeps needs --integrator rk45 --tol X (it caps the adaptive sub-steps)",
                   NULL);
    }
    if (sim_core_steps(o->t_end, o->dt) == 0) {
        fprintf(stderr, "msd-mc: --t-end / --dt = %g steps: more than the maximum of %ld\n",
                o->t_end / o->dt, SIM_MAX_STEPS);
        return 0;
    }
    if (format != NULL) {
        o->jsonl = format[0] == 'j';
    } else if (o->out_path != NULL) {
        const size_t len = strlen(o->out_path);
        o->jsonl = (len >= 6 && strcmp(o->out_path + len - 6, ".jsonl") == 0) ||
                   (len >= 5 && strcmp(o->out_path + len - 5, ".json") == 0);
    }
    if (o->out_path != NULL && strlen(o->out_path) + 5 > PATH_MAX_MC) {
        return bad("--out path too long", NULL);
    }
    if (o->traj_dir != NULL && strlen(o->traj_dir) + 32 > PATH_MAX_MC) {
        return bad("--traj directory path too long", NULL);
    }
    if (o->traj_dir != NULL && !tool_output_dir_ok("msd-mc: --traj", o->traj_dir)) {
        return 0;
    }
    return 1;
}

/* ---- output: cells of a row, written as CSV or as a JSON object ---- */

typedef struct cell {
    int kind;          /* 0 unsigned integer, 1 double, 2 string */
    unsigned long long u;
    double d;
    const char *s;
} cell;

typedef struct row {
    int count;
    cell c[MAX_COLS];
} row;

static void put_u(row *r, unsigned long long u)
{
    r->c[r->count++] = (cell){0, u, 0.0, NULL};
}

static void put_d(row *r, double d)
{
    r->c[r->count++] = (cell){1, 0, d, NULL};
}

static void put_s(row *r, const char *s)
{
    r->c[r->count++] = (cell){2, 0, 0.0, s};
}

/* The shortest of %.15g, %.16g, %.17g that reads back to x (exact, and short when possible);
 * nan, inf and -inf as such. */
static void format_double(double x, char *buf, size_t size)
{
    if (isnan(x)) {
        snprintf(buf, size, "nan");
        return;
    }
    if (isinf(x)) {
        snprintf(buf, size, x > 0 ? "inf" : "-inf");
        return;
    }
    for (int prec = 15; prec <= 17; ++prec) {
        snprintf(buf, size, "%.*g", prec, x);
        if (strtod(buf, NULL) == x) {
            return;
        }
    }
}

static void write_header(FILE *out, int jsonl)
{
    if (jsonl) {
        return; /* JSON lines carry their keys */
    }
    for (int i = 0; i < G.cols; ++i) {
        fprintf(out, "%s%s", i ? "," : "", G.names[i]);
    }
    fputc('\n', out);
}

static void write_row(FILE *out, const row *r, int jsonl)
{
    char buf[64];
    if (jsonl) {
        fputc('{', out);
    }
    for (int i = 0; i < r->count; ++i) {
        const cell *c = &r->c[i];
        if (i > 0) {
            fputc(',', out);
        }
        if (jsonl) {
            fprintf(out, "\"%s\":", G.names[i]);
        }
        switch (c->kind) {
        case 0: fprintf(out, "%llu", c->u); break;
        case 1:
            if (jsonl && !isfinite(c->d)) {
                fputs("null", out);
            } else {
                format_double(c->d, buf, sizeof(buf));
                fputs(buf, out);
            }
            break;
        default: fprintf(out, jsonl ? "\"%s\"" : "%s", c->s); break;
        }
    }
    fputs(jsonl ? "}\n" : "\n", out);
}

static void add_name(const char *s)
{
    snprintf(G.names[G.cols++], MC_NAME_MAX, "%s", s);
}

static void add_name_k(const char *prefix, int k)
{
    snprintf(G.names[G.cols++], MC_NAME_MAX, "%s_%d", prefix, k);
}

static void make_names(int sample_only)
{
    const int n = G.nominal.n;
    G.cols = 0;
    add_name("run");
    add_name("seed");
    if (!sample_only) {
        add_name("status");
        add_name("error");
    }
    for (int i = 0; i < G.camp.count; ++i) {
        add_name(G.camp.param[i].name);
    }
    if (sample_only) {
        return;
    }
    static const char *const state[] = {"t_end", "x",  "y",  "z",  "qw", "qx", "qy",
                                        "qz",    "vx", "vy", "vz", "wx", "wy", "wz"};
    for (size_t i = 0; i < sizeof(state) / sizeof(state[0]); ++i) {
        add_name(state[i]);
    }
    for (int k = 1; k <= n; ++k) {
        add_name_k("theta", k);
    }
    for (int k = 1; k <= n; ++k) {
        add_name_k("thetadot", k);
    }
    for (int i = 0; i < MC_METRIC_COUNT; ++i) {
        add_name(MC_METRIC[i][0]);
    }
}

/* ---- one run ---- */

typedef struct result {
    const char *status;
    msd_status error;
    int have_state;
    double t, r0[3], q[4], v[3], w[3], theta[MSD_MAX_LINKS], thetadot[MSD_MAX_LINKS];
    double metric[MC_METRIC_COUNT];
} result;

/* What is tracked along a run. */
typedef struct tracker {
    double q0[4], T0, p0[3], h0[3];
    double att_max, w_max, u_max;
} tracker;

static double norm3(const double a[3])
{
    return sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
}

static double dist3(const double a[3], const double b[3])
{
    const double d[3] = {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
    return norm3(d);
}

/* Rotation angle (deg) from q0 to q: 2 atan2(|vec(q0* q)|, |scalar(q0* q)|). */
static double angle_deg(const double q0[4], const double q[4])
{
    const double s = q0[0] * q[0] + q0[1] * q[1] + q0[2] * q[2] + q0[3] * q[3];
    const double v[3] = {
        q0[0] * q[1] - q[0] * q0[1] - (q0[2] * q[3] - q0[3] * q[2]),
        q0[0] * q[2] - q[0] * q0[2] - (q0[3] * q[1] - q0[1] * q[3]),
        q0[0] * q[3] - q[0] * q0[3] - (q0[1] * q[2] - q0[2] * q[1]),
    };
    return 2.0 * atan2(norm3(v), fabs(s)) * 57.295779513082320876798;
}

/* The end-effector point ee (frame of link n, the last link: in a tree a leaf) from O_0, base
 * frame, at joint positions theta: the frames of link n's ancestors composed from the base
 * (revolute: O_k = O_p + b_k, prismatic: O_k = O_p + b_k + A_k axis_k theta_k, parent frame;
 * msd.h). */
static msd_status end_effector(const msd_model *m, const double *theta, const double ee[3],
                               double out[3])
{
    int path[MSD_MAX_LINKS], depth = 0;
    for (int k = m->n; k > 0 && depth < MSD_MAX_LINKS; k = m->parent[k]) {
        path[depth++] = k;
    }
    double R[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, r[3] = {0, 0, 0};
    for (int d = depth - 1; d >= 0; --d) {
        const int k = path[d];
        const msd_link *l = &m->link[k - 1];
        double A[3][3], T[3][3];
        const msd_status st = msd_joint_rotation(m, k, theta[k - 1], A);
        if (st != MSD_OK) {
            return st;
        }
        double b[3] = {l->b[0], l->b[1], l->b[2]};
        if (l->type == MSD_JOINT_PRISMATIC) {
            for (int i = 0; i < 3; ++i) {
                b[i] += (A[i][0] * l->axis[0] + A[i][1] * l->axis[1] + A[i][2] * l->axis[2]) *
                        theta[k - 1];
            }
        }
        for (int i = 0; i < 3; ++i) {
            r[i] += R[i][0] * b[0] + R[i][1] * b[1] + R[i][2] * b[2];
        }
        for (int i = 0; i < 3; ++i) {
            for (int j = 0; j < 3; ++j) {
                T[i][j] = R[i][0] * A[0][j] + R[i][1] * A[1][j] + R[i][2] * A[2][j];
            }
        }
        memcpy(R, T, sizeof(R));
    }
    for (int i = 0; i < 3; ++i) {
        out[i] = r[i] + R[i][0] * ee[0] + R[i][1] * ee[1] + R[i][2] * ee[2];
    }
    return MSD_OK;
}

/* Updates the tracked maxima at the current state. */
static msd_status observe(sim_core *c, tracker *tr)
{
    msd_rates r;
    msd_status st = msd_rates_get(&c->model, &c->state, &c->work, &r);
    if (st != MSD_OK) {
        return st;
    }
    tr->att_max = fmax(tr->att_max, angle_deg(tr->q0, c->state.q_base));
    tr->w_max = fmax(tr->w_max, norm3(r.w_base));
    if (c->control && c->model.n > 0) {
        double u[MSD_MAX_LINKS];
        st = msd_control_torques(&c->ctrl, &c->model, &c->state, &r, u);
        if (st != MSD_OK) {
            return st;
        }
        for (int k = 0; k < c->model.n; ++k) {
            tr->u_max = fmax(tr->u_max, fabs(u[k]));
        }
    }
    return MSD_OK;
}

/* The final state and metrics. */
static msd_status finish(sim_core *c, const tracker *tr, const double ee[3], result *res)
{
    const int n = c->model.n;
    msd_rates r;
    double T, p[3], h[3];
    msd_status st = msd_rates_get(&c->model, &c->state, &c->work, &r);
    if (st == MSD_OK) {
        st = msd_base_position(&c->model, &c->state, &c->work, res->r0);
    }
    if (st == MSD_OK) {
        st = msd_kinetic_energy(&c->model, &c->state, &c->work, &T);
    }
    if (st == MSD_OK) {
        st = msd_momentum_inertial(&c->model, &c->state, p, h);
    }
    if (st != MSD_OK) {
        return st;
    }
    res->have_state = 1;
    res->t = c->state.t;
    memcpy(res->q, c->state.q_base, sizeof(res->q));
    memcpy(res->v, r.v_base, sizeof(res->v));
    memcpy(res->w, r.w_base, sizeof(res->w));
    memcpy(res->theta, c->state.theta, sizeof(double) * (size_t)n);
    memcpy(res->thetadot, r.thetadot, sizeof(double) * (size_t)n);
    double *m = res->metric;
    m[0] = tr->att_max;
    m[1] = tr->w_max;
    m[2] = tr->u_max;
    m[3] = m[4] = NAN;
    if (c->control) {
        double theta_d[MSD_MAX_LINKS], a[3], b[3];
        st = msd_control_reference(&c->ctrl, c->state.t, theta_d, NULL, NULL);
        if (st == MSD_OK) {
            m[3] = 0.0;
            for (int k = 0; k < n; ++k) {
                m[3] = fmax(m[3], fabs(c->state.theta[k] - theta_d[k]));
            }
            if (end_effector(&c->model, c->state.theta, ee, a) == MSD_OK &&
                end_effector(&c->model, theta_d, ee, b) == MSD_OK) {
                m[4] = dist3(a, b);
            }
        }
    }
    m[5] = fabs(T - tr->T0);
    m[6] = dist3(p, tr->p0);
    m[7] = dist3(h, tr->h0);
    return MSD_OK;
}

static void error_name(msd_status st, char *buf, size_t size)
{
    snprintf(buf, size, "%s", msd_status_name(st));
}

/* Opens run k's trajectory file; 0 after a message on failure. */
static int traj_open(const char *dir, unsigned long long k, char *path, tool_output *t)
{
    snprintf(path, PATH_MAX_MC, "%s/run_%06llu.csv", dir, k);
    return tool_output_open(t, "msd-mc", path);
}

/* Simulates run k into *res. Returns 0 only on an output (trajectory) failure. */
static int simulate(const options *o, unsigned long long k, result *res)
{
    sim_core *c = &G.core;
    const int n = G.nominal.n;
    memset(res, 0, sizeof(*res));
    res->status = "ok";
    res->error = MSD_OK;
    mc_sample_run(&G.camp, k, G.values);
    mc_apply(&G.camp, G.values, &G.nominal, &G.sc_nominal, &G.base, G.links, &c->sc);
    /* the nominal model's tree (a chain: parent[k] = k - 1, the same model bit for bit) */
    msd_status st = msd_model_build_tree(&c->model, &G.base, G.links, &G.nominal.parent[1], n);
    if (st != MSD_OK) {
        res->status = "invalid_model";
        res->error = st;
        return 1;
    }
    const char *stage = NULL;
    st = sim_core_setup(c, &stage);
    if (st != MSD_OK) {
        res->status = stage[0] == 'c' ? "invalid_control" : "invalid_state";
        res->error = st;
        return 1;
    }
    const double ee[3] = {o->has_ee ? o->ee[0] : n > 0 ? G.nominal.link[n - 1].body.com[0] : 0.0,
                          o->has_ee ? o->ee[1] : n > 0 ? G.nominal.link[n - 1].body.com[1] : 0.0,
                          o->has_ee ? o->ee[2] : n > 0 ? G.nominal.link[n - 1].body.com[2] : 0.0};
    int ev_line = 0;
    st = sim_core_events(c, o->dt, &ev_line);
    if (st != MSD_OK) {
        res->status = "event_failed";
        res->error = st;
        return 1;
    }
    tracker tr;
    memset(&tr, 0, sizeof(tr));
    memcpy(tr.q0, c->state.q_base, sizeof(tr.q0));
    st = msd_kinetic_energy(&c->model, &c->state, &c->work, &tr.T0);
    if (st == MSD_OK) {
        st = msd_momentum_inertial(&c->model, &c->state, tr.p0, tr.h0);
    }
    if (st != MSD_OK) {
        res->status = "invalid_state";
        res->error = st;
        return 1;
    }
    static char path[PATH_MAX_MC];
    static tool_output traj_out;
    FILE *traj = NULL;
    int traj_ok = 1;
    if (o->traj_dir != NULL) {
        if (!traj_open(o->traj_dir, k, path, &traj_out)) {
            return 0;
        }
        traj = traj_out.f;
        sim_core_write_header(c, traj, o->rk45);
        st = sim_core_write_row(c, traj, NULL, o->rk45);
    }
    const msd_step_options opt = sim_core_options(o->rk45, o->tol, o->max_sub);
    const long steps = sim_core_steps(o->t_end, o->dt); /* >= 1: checked by parse_options */
    const long per_row = sim_core_row_stride(o->traj_every, o->dt, steps);
    if (st == MSD_OK) {
        st = observe(c, &tr);
    }
    for (long i = 1; i <= steps && st == MSD_OK && traj_ok; ++i) {
        const double h = sim_core_step_length(i, steps, &c->state, o->t_end, o->dt);
        msd_step_info info;
        st = msd_step(&c->model, &c->state, &c->loads, h, &opt, &c->work, &info);
        if (st == MSD_OK) {
            st = sim_core_events(c, o->dt, &ev_line);
            if (st != MSD_OK) {
                res->status = "event_failed";
                res->error = st;
                break;
            }
        }
        if (st == MSD_OK && traj != NULL && (i % per_row == 0 || i == steps)) {
            st = sim_core_write_row(c, traj, &info, o->rk45);
            traj_ok = tool_output_ok(&traj_out);
        }
        if (st == MSD_OK) {
            st = observe(c, &tr); /* reads the controller only (msd_control_torques) */
        }
    }
    if (!traj_ok) {
        tool_output_discard(&traj_out);
        return 0;
    }
    if (st != MSD_OK && res->error == MSD_OK) {
        res->status = "step_failed";
        res->error = st;
    }
    const msd_status fs = finish(c, &tr, ee, res);
    if (fs != MSD_OK && st == MSD_OK) {
        res->status = "step_failed";
        res->error = fs;
    }
    if (traj != NULL && !tool_output_close(&traj_out)) {
        return 0;
    }
    return 1;
}

static void result_row(const options *o, unsigned long long k, const result *res, row *r,
                       char *err, size_t err_size)
{
    const int n = G.nominal.n;
    r->count = 0;
    put_u(r, k);
    put_u(r, G.camp.seed);
    if (!o->sample_only) {
        put_s(r, res->status);
        err[0] = '\0';
        if (res->error != MSD_OK) {
            error_name(res->error, err, err_size);
        }
        put_s(r, err);
    }
    for (int i = 0; i < G.camp.count; ++i) {
        put_d(r, G.values[i]);
    }
    if (o->sample_only) {
        return;
    }
    const int ok = res->have_state;
    put_d(r, ok ? res->t : NAN);
    for (int i = 0; i < 3; ++i) {
        put_d(r, ok ? res->r0[i] : NAN);
    }
    for (int i = 0; i < 4; ++i) {
        put_d(r, ok ? res->q[i] : NAN);
    }
    for (int i = 0; i < 3; ++i) {
        put_d(r, ok ? res->v[i] : NAN);
    }
    for (int i = 0; i < 3; ++i) {
        put_d(r, ok ? res->w[i] : NAN);
    }
    for (int k2 = 0; k2 < n; ++k2) {
        put_d(r, ok ? res->theta[k2] : NAN);
    }
    for (int k2 = 0; k2 < n; ++k2) {
        put_d(r, ok ? res->thetadot[k2] : NAN);
    }
    for (int i = 0; i < MC_METRIC_COUNT; ++i) {
        put_d(r, ok ? res->metric[i] : NAN);
    }
}

/* ---- main ---- */

static double now_s(void)
{
    struct timespec ts;
    if (timespec_get(&ts, TIME_UTC) != TIME_UTC) {
        return (double)time(NULL);
    }
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int load_inputs(const options *o)
{
    if (!sim_load_urdf(&G.parser, "msd-mc", o->model_path, o->mimic_error, &G.nominal)) {
        return 0;
    }
    scenario_defaults(&G.sc_nominal);
    size_t len = 0;
    int line = 0;
    char msg[200];
    if (o->scenario_path != NULL) {
        if (!sim_read_file(o->scenario_path, G.text, TEXT_MAX, &len)) {
            return 0;
        }
        if (scenario_parse_model(G.text, len, &G.nominal, &G.sc_nominal, &line, msg, sizeof(msg)) != MSD_OK) {
            fprintf(stderr, "%s:%d: %s\n", o->scenario_path, line, msg);
            return 0;
        }
    }
    if (!sim_read_file(o->disp_path, G.text, TEXT_MAX, &len)) {
        return 0;
    }
    if (mc_parse(G.text, len, &G.nominal, &G.sc_nominal, &G.camp, &line, msg, sizeof(msg)) !=
        MSD_OK) {
        fprintf(stderr, "%s:%d: %s\n", o->disp_path, line, msg);
        return 0;
    }
    /* the nominal run must be valid: a base scenario that fails is bad input, not a campaign */
    sim_core *c = &G.core;
    c->model = G.nominal;
    c->sc = G.sc_nominal;
    const char *stage = NULL;
    const msd_status st = sim_core_setup(c, &stage);
    if (st != MSD_OK) {
        fprintf(stderr, "%s: %s: %s\n", o->scenario_path ? o->scenario_path : o->model_path,
                stage, msd_status_str(st));
        return 0;
    }
    return 1;
}

int main(int argc, char **argv)
{
    static options o;
    const int po = parse_options(argc, argv, &o);
    if (po < 0) {
        fputs(USAGE, stdout);
        return 0;
    }
    if (po == 0 || !load_inputs(&o)) {
        return 2;
    }
    if (o.has_seed) {
        G.camp.seed = (uint64_t)o.seed;
    }
    if (!o.has_runs) {
        if (G.camp.runs <= 0) {
            fprintf(stderr, "msd-mc: no runs: give --runs A:B or a 'runs N' line in %s\n",
                    o.disp_path);
            return 2;
        }
        o.run_a = 0;
        o.run_b = G.camp.runs;
    }
    make_names(o.sample_only);

    static tool_output summary;
    if (!tool_output_open(&summary, "msd-mc", o.out_path)) {
        return 2;
    }
    FILE *out = summary.f;
    write_header(out, o.jsonl);
    static row r;
    static result res;
    char err[64];
    long long done = 0, failed_io = 0;
    const long long span = o.run_b - o.run_a - o.shard_i;
    const long long total = span > 0 ? (span + o.shard_n - 1) / o.shard_n : 0;
    const double start = now_s();
    double last = start;
    long long by_status[6] = {0, 0, 0, 0, 0, 0};
    static const char *const status_names[6] = {"ok", "invalid_model", "invalid_state",
                                                "invalid_control", "step_failed",
                                                "event_failed"};
    for (long long k = o.run_a + o.shard_i; k < o.run_b && !failed_io; k += o.shard_n) {
        const unsigned long long ku = (unsigned long long)k;
        if (o.sample_only) {
            mc_sample_run(&G.camp, ku, G.values);
        } else if (!simulate(&o, ku, &res)) {
            failed_io = 1;
            break;
        }
        result_row(&o, ku, &res, &r, err, sizeof(err));
        write_row(out, &r, o.jsonl);
        if (!tool_output_ok(&summary)) {
            failed_io = 1;
            break;
        }
        ++done;
        if (!o.sample_only) {
            for (int s = 0; s < 6; ++s) {
                if (strcmp(res.status, status_names[s]) == 0) {
                    ++by_status[s];
                }
            }
        }
        const double t = now_s();
        if (!o.quiet && t - last >= 2.0) {
            fprintf(stderr, "msd-mc: %lld of %lld runs (%.0f %%), last run %lld\n", done, total,
                    100.0 * (double)done / (double)(total > 0 ? total : 1), k);
            last = t;
        }
    }
    if (failed_io) { /* the failed file's message is printed */
        tool_output_discard(&summary);
        return 1;
    }
    if (!tool_output_close(&summary)) {
        return 1;
    }
    if (!o.quiet) {
        fprintf(stderr, "msd-mc: %lld runs in %.2f s", done, now_s() - start);
        if (!o.sample_only) {
            for (int s = 0; s < 6; ++s) {
                if (by_status[s] > 0 || s == 0) {
                    fprintf(stderr, "%s %lld %s", s == 0 ? ":" : ",", by_status[s], status_names[s]);
                }
            }
        }
        fputc('\n', stderr);
    }
    return 0;
}
