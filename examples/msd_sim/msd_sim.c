/* msd-sim - try a model before writing code: simulate a URDF robot on a free-flying base.
 *
 *   msd-sim MODEL.urdf [--scenario FILE] [--dt S] [--t-end S] [--integrator rk4|rk45]
 *           [--tol X] [--max-substeps N] [--print-every S] [--out FILE.csv]
 *
 * Output: CSV with a header line (to stdout, or to FILE.csv, written in full or not at all:
 * it is written to FILE.csv.tmp and renamed at the end). Exit status 0 on success, 2 on bad
 * input (one line on stderr naming the file and line), 1 when the simulation fails. */
#include "msd.h"
#include "msd_control.h"
#include "msd_urdf.h"
#include "scenario.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define SCENARIO_MAX_BYTES (256 * 1024)

static const char USAGE[] =
    "usage: msd-sim MODEL.urdf [--scenario FILE] [--dt S] [--t-end S]\n"
    "               [--integrator rk4|rk45] [--tol X] [--max-substeps N]\n"
    "               [--print-every S] [--out FILE.csv]\n"
    "Simulates the serial-chain robot of MODEL.urdf on a free-flying base (no gravity).\n"
    "  --scenario FILE   initial state, joint control, forces and couples (format: msd-sim\n"
    "                    --help-scenario)\n"
    "  --dt S            output and integration step, s (default 0.01)\n"
    "  --t-end S         end time, s (default 10)\n"
    "  --integrator I    rk4 (default) or rk45 (Dormand-Prince; adaptive inside each step\n"
    "                    when --tol is given)\n"
    "  --tol X           rk45 tolerance (relative and absolute per component)\n"
    "  --max-substeps N  rk45 adaptive sub-step cap per step (default 16)\n"
    "  --print-every S   write a row every S seconds (default: every step)\n"
    "  --out FILE.csv    output file (default: standard output)\n"
    "CSV columns: t; base-origin position x y z (inertial, m); attitude qw qx qy qz (inertial\n"
    "<- base); base velocity vx vy vz and angular velocity wx wy wz (base frame); theta_k and\n"
    "thetadot_k; control torque u_k; kinetic energy; inertial linear momentum px py pz and\n"
    "angular momentum about the inertial origin hx hy hz; rk45: the error norm of the step.\n";

typedef struct sim {
    msd_model model;
    msd_state state;
    msd_work work;
    msd_control ctrl;
    scenario sc;
    int control;
    msd_urdf_parser parser;
    char text[SCENARIO_MAX_BYTES + 1];
} sim;

static sim S; /* static storage: the program allocates nothing on the heap */

/* The load callback: the scenario's forces and couples active at the stage time, then the
 * joint controller. */
static int sim_loads(const msd_model *m, const msd_state *s, const msd_rates *r, msd_loads *ld,
                     void *user)
{
    sim *x = user;
    if (scenario_add_loads(&x->sc, m, s->t, ld) != MSD_OK) {
        return 1;
    }
    return x->control ? msd_control_load_callback(m, s, r, ld, &x->ctrl) : 0;
}

static int bad_input(const char *what)
{
    fprintf(stderr, "msd-sim: %s\n", what);
    return 2;
}

static int parse_positive(const char *opt, const char *arg, double *out)
{
    char *end = NULL;
    const double v = strtod(arg, &end);
    if (end == arg || *end != '\0' || !isfinite(v) || !(v > 0.0)) {
        fprintf(stderr, "msd-sim: %s needs a finite positive number, got '%s'\n", opt, arg);
        return 0;
    }
    *out = v;
    return 1;
}

static int read_file(const char *path, char *buf, size_t cap, size_t *len)
{
    FILE *f = fopen(path, "rb");
    if (f == NULL) {
        fprintf(stderr, "%s: cannot open: %s\n", path, strerror(errno));
        return 0;
    }
    const size_t got = fread(buf, 1, cap + 1, f);
    const int err = ferror(f);
    fclose(f);
    if (err) {
        fprintf(stderr, "%s: read error\n", path);
        return 0;
    }
    if (got > cap) {
        fprintf(stderr, "%s: larger than %zu bytes\n", path, cap);
        return 0;
    }
    *len = got;
    return 1;
}

static void write_header(FILE *out, int n, int rk45)
{
    fprintf(out, "t,x,y,z,qw,qx,qy,qz,vx,vy,vz,wx,wy,wz");
    for (int k = 1; k <= n; ++k) {
        fprintf(out, ",theta_%d", k);
    }
    for (int k = 1; k <= n; ++k) {
        fprintf(out, ",thetadot_%d", k);
    }
    for (int k = 1; k <= n; ++k) {
        fprintf(out, ",u_%d", k);
    }
    fprintf(out, ",energy,px,py,pz,hx,hy,hz%s\n", rk45 ? ",rk45_err" : "");
}

static msd_status write_row(FILE *out, const msd_step_info *info, int rk45)
{
    sim *x = &S;
    const int n = x->model.n;
    msd_rates r;
    double r0[3], T, p[3], h[3];
    msd_status st = msd_rates_get(&x->model, &x->state, &x->work, &r);
    if (st == MSD_OK) {
        st = msd_base_position(&x->model, &x->state, &x->work, r0);
    }
    if (st == MSD_OK) {
        st = msd_kinetic_energy(&x->model, &x->state, &x->work, &T);
    }
    if (st == MSD_OK) {
        st = msd_momentum_inertial(&x->model, &x->state, p, h);
    }
    if (st != MSD_OK) {
        return st;
    }
    const msd_state *s = &x->state;
    fprintf(out, "%.9g,%.15g,%.15g,%.15g,%.15g,%.15g,%.15g,%.15g", s->t, r0[0], r0[1], r0[2],
            s->q_base[0], s->q_base[1], s->q_base[2], s->q_base[3]);
    fprintf(out, ",%.15g,%.15g,%.15g,%.15g,%.15g,%.15g", r.v_base[0], r.v_base[1], r.v_base[2],
            r.w_base[0], r.w_base[1], r.w_base[2]);
    for (int k = 0; k < n; ++k) {
        fprintf(out, ",%.15g", s->theta[k]);
    }
    for (int k = 0; k < n; ++k) {
        fprintf(out, ",%.15g", r.thetadot[k]);
    }
    for (int k = 0; k < n; ++k) {
        fprintf(out, ",%.9g", x->control && x->ctrl.has_last ? x->ctrl.u_last[k] : 0.0);
    }
    fprintf(out, ",%.15g,%.15g,%.15g,%.15g,%.15g,%.15g,%.15g", T, p[0], p[1], p[2], h[0], h[1],
            h[2]);
    if (rk45) {
        fprintf(out, ",%.6g", info != NULL ? info->err_norm : 0.0);
    }
    fputc('\n', out);
    return MSD_OK;
}

/* Controller from the scenario: gains and limits (all joints, then per joint), points. */
static msd_status setup_control(void)
{
    sim *x = &S;
    msd_status st = msd_control_init(&x->ctrl, &x->model, &x->state);
    for (int j = 0; j <= x->model.n && st == MSD_OK; ++j) {
        if (x->sc.natural_set[j]) {
            st = msd_control_set_natural(&x->ctrl, j == 0 ? MSD_CONTROL_ALL : j, x->sc.wn[j],
                                         x->sc.zeta[j]);
        }
        if (st == MSD_OK && x->sc.limits_set[j]) {
            st = msd_control_set_limits(&x->ctrl, j == 0 ? MSD_CONTROL_ALL : j, x->sc.u_max[j],
                                        x->sc.rate_max[j], x->sc.accel_max[j]);
        }
    }
    if (st == MSD_OK && x->sc.points > 0) {
        st = msd_control_set_script(&x->ctrl, x->sc.point, x->sc.points);
    }
    return st;
}

int main(int argc, char **argv)
{
    const char *model_path = NULL, *scenario_path = NULL, *out_path = NULL;
    double dt = 0.01, t_end = 10.0, tol = 0.0, every = 0.0;
    int rk45 = 0, max_sub = 16;
    for (int i = 1; i < argc; ++i) {
        const char *a = argv[i];
        const int has = i + 1 < argc;
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            fputs(USAGE, stdout);
            return 0;
        } else if (strcmp(a, "--help-scenario") == 0) {
            fputs("See the comment at the top of examples/msd_sim/scenario.h (also in README.md).\n",
                  stdout);
            return 0;
        } else if (strcmp(a, "--scenario") == 0 && has) {
            scenario_path = argv[++i];
        } else if (strcmp(a, "--out") == 0 && has) {
            out_path = argv[++i];
        } else if (strcmp(a, "--dt") == 0 && has) {
            if (!parse_positive(a, argv[++i], &dt)) {
                return 2;
            }
        } else if (strcmp(a, "--t-end") == 0 && has) {
            if (!parse_positive(a, argv[++i], &t_end)) {
                return 2;
            }
        } else if (strcmp(a, "--tol") == 0 && has) {
            if (!parse_positive(a, argv[++i], &tol) || !(tol < 1.0)) {
                return bad_input("--tol must be in (0, 1)");
            }
        } else if (strcmp(a, "--print-every") == 0 && has) {
            if (!parse_positive(a, argv[++i], &every)) {
                return 2;
            }
        } else if (strcmp(a, "--max-substeps") == 0 && has) {
            char *end = NULL;
            const long v = strtol(argv[++i], &end, 10);
            if (*end != '\0' || v < 1 || v > MSD_MAX_SUBSTEPS_LIMIT) {
                return bad_input("--max-substeps must be an integer in 1..1000");
            }
            max_sub = (int)v;
        } else if (strcmp(a, "--integrator") == 0 && has) {
            const char *v = argv[++i];
            if (strcmp(v, "rk4") == 0) {
                rk45 = 0;
            } else if (strcmp(v, "rk45") == 0) {
                rk45 = 1;
            } else {
                return bad_input("--integrator must be rk4 or rk45");
            }
        } else if (a[0] == '-') {
            fprintf(stderr, "msd-sim: unknown or incomplete option '%s' (see --help)\n", a);
            return 2;
        } else if (model_path == NULL) {
            model_path = a;
        } else {
            return bad_input("more than one model file given");
        }
    }
    if (model_path == NULL) {
        fputs(USAGE, stderr);
        return 2;
    }
    if (tol > 0.0 && !rk45) {
        return bad_input("--tol needs --integrator rk45");
    }
    sim *x = &S;
    msd_urdf_error uerr;
    if (msd_urdf_load_file(&x->parser, model_path, &x->model, &uerr) != MSD_OK) {
        fprintf(stderr, "%s\n", uerr.message);
        return 2;
    }
    const int n = x->model.n;
    scenario_defaults(&x->sc);
    if (scenario_path != NULL) {
        size_t len = 0;
        if (!read_file(scenario_path, x->text, SCENARIO_MAX_BYTES, &len)) {
            return 2;
        }
        int line = 0;
        char msg[200];
        if (scenario_parse(x->text, len, n, &x->sc, &line, msg, sizeof(msg)) != MSD_OK) {
            fprintf(stderr, "%s:%d: %s\n", scenario_path, line, msg);
            return 2;
        }
    }
    msd_model_set_form(&x->model, (msd_form)x->sc.form);
    msd_model_set_rates_method(&x->model, (msd_rates_method)x->sc.rates_method);
    msd_rates v0;
    memset(&v0, 0, sizeof(v0));
    memcpy(v0.v_base, x->sc.velocity, sizeof(v0.v_base));
    memcpy(v0.w_base, x->sc.angular_velocity, sizeof(v0.w_base));
    memcpy(v0.thetadot, x->sc.thetadot, sizeof(v0.thetadot));
    msd_status st = msd_state_set(&x->model, x->sc.position, x->sc.attitude, x->sc.theta, &v0,
                                  0.0, &x->state);
    if (st != MSD_OK) {
        fprintf(stderr, "%s: initial state: %s\n", scenario_path ? scenario_path : model_path,
                msd_status_str(st));
        return 2;
    }
    x->control = x->sc.control;
    if (x->control && (st = setup_control()) != MSD_OK) {
        fprintf(stderr, "%s: controller: %s\n", scenario_path, msd_status_str(st));
        return 2;
    }
    msd_loads loads;
    msd_loads_zero(&loads);
    loads.callback = sim_loads;
    loads.user = x;
    msd_step_options opt = msd_step_options_default();
    if (rk45) {
        opt.method = MSD_RK45;
        opt.adaptive = tol > 0.0;
        opt.tol = tol;
        opt.max_substeps = max_sub;
    }

    char tmp[4096];
    FILE *out = stdout;
    if (out_path != NULL) {
        if (snprintf(tmp, sizeof(tmp), "%s.tmp", out_path) >= (int)sizeof(tmp)) {
            return bad_input("--out path too long");
        }
        out = fopen(tmp, "w");
        if (out == NULL) {
            fprintf(stderr, "%s: cannot write: %s\n", tmp, strerror(errno));
            return 2;
        }
    }
    const long steps = (long)ceil(t_end / dt - 1e-9);
    const long per_row = every > 0.0 ? (long)fmax(1.0, floor(every / dt + 0.5)) : 1;
    write_header(out, n, rk45);
    int failed = write_row(out, NULL, rk45) != MSD_OK;
    const time_t start = time(NULL);
    time_t last_report = start;
    for (long i = 1; i <= steps && !failed; ++i) {
        const double h = i == steps ? t_end - x->state.t : dt;
        msd_step_info info;
        st = msd_step(&x->model, &x->state, &loads, h > 0.0 ? h : dt, &opt, &x->work, &info);
        if (st != MSD_OK) {
            fprintf(stderr, "msd-sim: step at t = %g s failed: %s\n", x->state.t,
                    msd_status_str(st));
            failed = 1;
            break;
        }
        if (i % per_row == 0 || i == steps) {
            failed = write_row(out, &info, rk45) != MSD_OK;
        }
        const time_t now = time(NULL);
        if (now - last_report >= 2) {
            fprintf(stderr, "msd-sim: t = %.3f of %.3f s (%.0f %%)\n", x->state.t, t_end,
                    100.0 * x->state.t / t_end);
            last_report = now;
        }
    }
    if (out != stdout) {
        failed |= fclose(out) != 0;
        if (failed) {
            remove(tmp);
        } else if (rename(tmp, out_path) != 0) {
            fprintf(stderr, "%s: cannot rename to %s: %s\n", tmp, out_path, strerror(errno));
            remove(tmp);
            return 1;
        }
    } else {
        failed |= fflush(stdout) != 0;
    }
    return failed ? 1 : 0;
}
