/* msd-sim - try a model before writing code: simulate a URDF robot on a free-flying base, in
 * free space or in orbit (gravity, reaction wheels, captures, releases, fuel use: the scenario).
 *
 *   msd-sim MODEL.urdf [--scenario FILE] [--dt S] [--t-end S] [--integrator rk4|rk45]
 *           [--tol X] [--max-substeps N] [--print-every S] [--out FILE.csv] [--exact]
 *           [--mimic-error]
 *
 * Output: CSV with a header line, to stdout (or --out -) or to FILE.csv, written as
 * tool_output.h says (a regular file: in full or not at all, through FILE.csv.tmp renamed at
 * the end; a device or FIFO: in place; symbolic links followed). Exit status 0 on success, 2
 * on bad input (one line on stderr naming the file and line, or the option), 1 when the
 * simulation or the output fails (one line naming what failed). The URDF loader's warnings
 * (a <mimic> loaded as an independent joint) go to stderr, one line each ("msd-sim: warning:
 * model.urdf:57: ..."). */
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

#define SCENARIO_MAX_BYTES (256 * 1024)

static const char USAGE[] =
    "usage: msd-sim MODEL.urdf [--scenario FILE] [--dt S] [--t-end S]\n"
    "               [--integrator rk4|rk45] [--tol X] [--max-substeps N]\n"
    "               [--print-every S] [--out FILE.csv] [--exact] [--mimic-error]\n"
    "Simulates the robot of MODEL.urdf (a tree of revolute and prismatic joints) on a\n"
    "free-flying base: in free space (no gravity, the default) or in orbit.\n"
    "  --scenario FILE   initial state or orbit, gravity, reaction wheels, joint control,\n"
    "                    forces and couples, timed captures, releases and mass changes;\n"
    "                    bodies and joints by index or by URDF link and joint name (format:\n"
    "                    msd-sim --help-scenario)\n"
    "  --dt S            output and integration step, s (default 0.01)\n"
    "  --t-end S         end time, s (default 10); at most 10^9 steps (t-end / dt)\n"
    "  --integrator I    rk4 (default) or rk45 (Dormand-Prince; adaptive inside each step\n"
    "                    when --tol is given)\n"
    "  --tol X           rk45 tolerance (relative and absolute per component)\n"
    "  --max-substeps N  adaptive rk45 (--tol) sub-step cap per step (default 16)\n"
    "  --print-every S   write a row every S seconds (default: every step)\n"
    "  --out FILE.csv    output file (default, or -: standard output). A regular file is\n"
    "                    replaced only when complete (FILE.csv.tmp, fsync, rename; killed by\n"
    "                    SIGINT/SIGTERM/SIGHUP: removed; by SIGKILL or a power loss: left, and\n"
    "                    replaced by the next run); a device or FIFO is written in place;\n"
    "                    a symbolic link's target is written\n"
    "  --exact           every CSV value with 17 significant digits (reads back to the same\n"
    "                    double; default: 15, the time and torques 9)\n"
    "  --mimic-error     a <mimic> on a moving joint is an error (exit 2); by default the\n"
    "                    joint loads as an independent joint with a warning on stderr\n"
    "Numbers are decimal: no hexadecimal floats, no nan; inf only where the scenario format\n"
    "allows it. Exit status: 0; 2 bad input; 1 the simulation or the output failed (one line\n"
    "on stderr says what). The URDF loader's warnings: one line each on stderr.\n"
    "CSV columns: t; base-origin position x y z (inertial, m); attitude qw qx qy qz (inertial\n"
    "<- base); base velocity vx vy vz and angular velocity wx wy wz (base frame); theta_k and\n"
    "thetadot_k (joint k = 1..n in the model's order: rad and rad/s, prismatic m and m/s);\n"
    "control torque u_k (N m, prismatic: force, N); kinetic energy; inertial linear momentum\n"
    "px py pz and angular momentum about the inertial origin hx hy hz; only when the scenario\n"
    "uses them: with gravity or an orbit, radius (|O_0|, m) and lvlh_qw .. lvlh_qz (attitude\n"
    "LVLH <- base); with wheels, wheel_rate_i (rad/s, relative to the base) and wheel_u_i\n"
    "(motor torque, N m); with events, events (how many have started); rk45: the error norm\n"
    "of the step.\n";

typedef struct sim {
    sim_core core;
    msd_urdf_parser parser;
    char text[SCENARIO_MAX_BYTES + 1];
} sim;

static sim S; /* static storage: the program allocates nothing on the heap */

static int bad_input(const char *what)
{
    fprintf(stderr, "msd-sim: %s\n", what);
    return 2;
}

static int parse_positive(const char *opt, const char *arg, double *out)
{
    double v = 0.0;
    if (!scenario_number(arg, 0, &v) || !(v > 0.0)) {
        fprintf(stderr, "msd-sim: %s needs a finite positive decimal number, got '%s'\n", opt, arg);
        return 0;
    }
    *out = v;
    return 1;
}

int main(int argc, char **argv)
{
    const char *model_path = NULL, *scenario_path = NULL, *out_path = NULL;
    double dt = 0.01, t_end = 10.0, tol = 0.0, every = 0.0;
    int rk45 = 0, max_sub = 16, has_max_sub = 0, mimic_error = 0, exact = 0;
    for (int i = 1; i < argc; ++i) {
        const char *a = argv[i];
        const int has = i + 1 < argc;
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            fputs(USAGE, stdout);
            return 0;
        } else if (strcmp(a, "--help-scenario") == 0) {
            for (int k = 0; scenario_help[k] != NULL; ++k) {
                fputs(scenario_help[k], stdout);
            }
            return 0;
        } else if (strcmp(a, "--mimic-error") == 0) {
            mimic_error = 1;
        } else if (strcmp(a, "--exact") == 0) {
            exact = 1;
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
            has_max_sub = 1;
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
    if (has_max_sub && !(rk45 && tol > 0.0)) {
        return bad_input("--max-substeps needs --integrator rk45 --tol X (it caps the adaptive sub-steps)");
    }
    const long steps = sim_core_steps(t_end, dt);
    if (steps == 0) {
        fprintf(stderr, "msd-sim: --t-end / --dt = %g steps: more than the maximum of %ld\n",
                t_end / dt, SIM_MAX_STEPS);
        return 2;
    }
    const long per_row = sim_core_row_stride(every, dt, steps);
    sim *x = &S;
    sim_core *c = &x->core;
    if (!sim_load_urdf(&x->parser, "msd-sim", model_path, mimic_error, &c->model)) {
        return 2;
    }
    scenario_defaults(&c->sc);
    if (scenario_path != NULL) {
        size_t len = 0;
        if (!sim_read_file(scenario_path, x->text, SCENARIO_MAX_BYTES, &len)) {
            return 2;
        }
        int line = 0;
        char msg[200];
        if (scenario_parse_model(x->text, len, &c->model, &c->sc, &line, msg, sizeof(msg)) != MSD_OK) {
            fprintf(stderr, "%s:%d: %s\n", scenario_path, line, msg);
            return 2;
        }
    }
    const char *stage = NULL;
    msd_status st = sim_core_setup(c, &stage);
    if (st != MSD_OK) {
        fprintf(stderr, "%s: %s: %s\n", scenario_path ? scenario_path : model_path, stage,
                msd_status_str(st));
        return 2;
    }
    const msd_step_options opt = sim_core_options(rk45, tol, max_sub);
    c->exact = exact;
    int ev_line = 0;
    st = sim_core_events(c, dt, &ev_line);
    if (st != MSD_OK) {
        fprintf(stderr, "%s:%d: the event at t = %g s failed: %s\n", scenario_path, ev_line,
                c->state.t, msd_status_str(st));
        return 1;
    }

    tool_output to;
    if (!tool_output_open(&to, "msd-sim", out_path)) {
        return 2;
    }
    FILE *out = to.f;
    sim_core_write_header(c, out, rk45);
    int failed = 0;
    st = sim_core_write_row(c, out, NULL, rk45);
    if (st != MSD_OK) {
        fprintf(stderr, "msd-sim: the row at t = 0 s cannot be computed: %s\n", msd_status_str(st));
        failed = 1;
    }
    const time_t start = time(NULL);
    time_t last_report = start;
    for (long i = 1; i <= steps && !failed; ++i) {
        const double h = sim_core_step_length(i, steps, &c->state, t_end, dt);
        msd_step_info info;
        st = msd_step(&c->model, &c->state, &c->loads, h, &opt, &c->work, &info);
        if (st != MSD_OK) {
            fprintf(stderr, "msd-sim: step at t = %g s failed: %s\n", c->state.t,
                    msd_status_str(st));
            failed = 1;
            break;
        }
        st = sim_core_events(c, dt, &ev_line);
        if (st != MSD_OK) {
            fprintf(stderr, "%s:%d: the event at t = %g s failed: %s\n", scenario_path, ev_line,
                    c->state.t, msd_status_str(st));
            failed = 1;
            break;
        }
        if (i % per_row == 0 || i == steps) {
            st = sim_core_write_row(c, out, &info, rk45);
            if (st != MSD_OK) {
                fprintf(stderr, "msd-sim: the row at t = %g s cannot be computed: %s\n",
                        c->state.t, msd_status_str(st));
                failed = 1;
            } else if (!tool_output_ok(&to)) {
                failed = 1;
            }
        }
        const time_t now = time(NULL);
        if (now - last_report >= 2) {
            fprintf(stderr, "msd-sim: t = %.3f of %.3f s (%.0f %%)\n", c->state.t, t_end,
                    100.0 * c->state.t / t_end);
            last_report = now;
        }
    }
    if (failed) {
        tool_output_discard(&to);
        return 1;
    }
    return tool_output_close(&to) ? 0 : 1;
}
