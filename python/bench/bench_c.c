/* bench_c.c - the C side of python/bench/bench_python.py: the same work as the binding's
 * Sim.run and Sim.step, written directly against the C API, timed here.
 *   msd_py_bench_c MODEL.urdf STEPS REPEATS
 * The set-up is the benchmark's: ORBIT form at 7000 km, J2 gravity, the joint controller moving
 * every joint (natural 0.8 rad/s, zeta 0.9; limits 50 N m, 0.2 rad/s, 0.1 rad/s^2), RK4,
 * dt 0.01 s. Prints, per repeat, "run_rates S", "run_states S" (a STEPS-step loop recording what
 * Sim.run(rates=True / False) records) and "step_ns NS" (the mean of msd_step over the
 * STEPS steps of a bare loop). Times are the process's CPU time (CLOCK_PROCESS_CPUTIME_ID): the
 * machine is shared, and CPU time does not count the time the process waits for a core. */
#define _POSIX_C_SOURCE 199309L
#include "msd_control.h"
#include "msd_gravity.h"
#include "msd_urdf.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static msd_urdf_parser parser;
static msd_model model;
static msd_state state;
static msd_work work;
static msd_control ctrl;
static msd_loads loads;
static msd_gravity grav;

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void check(msd_status st, const char *what)
{
    if (st != MSD_OK) {
        fprintf(stderr, "msd_py_bench_c: %s: %s\n", what, msd_status_str(st));
        exit(1);
    }
}

static void setup(void)
{
    const int n = model.n;
    const double r0[3] = {7.0e6, 0.0, 0.0}, q0[4] = {1.0, 0.0, 0.0, 0.0};
    msd_rates v;
    memset(&v, 0, sizeof(v));
    v.v_base[1] = 7546.0;
    v.w_base[2] = 0.001;
    double target[MSD_MAX_LINKS];
    for (int k = 0; k < n; ++k) {
        target[k] = (k % 2 == 0 ? 0.5 : -0.5);
    }
    check(msd_state_set(&model, r0, q0, NULL, &v, 0.0, &state), "state");
    check(msd_gravity_earth(&grav), "gravity");
    grav.use_j2 = 1;
    check(msd_control_init(&ctrl, &model, &state), "control");
    check(msd_control_set_natural(&ctrl, MSD_CONTROL_ALL, 0.8, 0.9), "natural");
    check(msd_control_set_limits(&ctrl, MSD_CONTROL_ALL, 50.0, 0.2, 0.1), "limits");
    check(msd_control_set_points(&ctrl, target, 0.0, MSD_CONTROL_MOVE), "points");
    check(msd_control_set_chain(&ctrl, msd_gravity_load_callback, &grav), "chain");
    check(msd_loads_zero(&loads), "loads");
    loads.callback = msd_control_load_callback;
    loads.user = &ctrl;
}

/* the columns Sim.run fills: t, r, q, theta, P0, H0, Ha, hw; with rates v, w, thetadot,
 * wheel_rate, u */
static void record(double *buf, size_t row, size_t width, int rates)
{
    const int n = model.n, nw = model.n_wheels;
    double *x = buf + row * width;
    *x++ = state.t;
    memcpy(x, state.r_inertial, 3 * sizeof(double));
    x += 3;
    memcpy(x, state.q_base, 4 * sizeof(double));
    x += 4;
    memcpy(x, state.theta, (size_t)n * sizeof(double));
    x += n;
    memcpy(x, state.P0, 3 * sizeof(double));
    x += 3;
    memcpy(x, state.H0, 3 * sizeof(double));
    x += 3;
    memcpy(x, state.Ha, (size_t)n * sizeof(double));
    x += n;
    memcpy(x, state.hw, (size_t)nw * sizeof(double));
    x += nw;
    if (!rates) {
        return;
    }
    msd_rates v;
    check(msd_rates_get(&model, &state, &work, &v), "rates");
    memcpy(x, v.v_base, 3 * sizeof(double));
    x += 3;
    memcpy(x, v.w_base, 3 * sizeof(double));
    x += 3;
    memcpy(x, v.thetadot, (size_t)n * sizeof(double));
    x += n;
    memcpy(x, v.wheel_rate, (size_t)nw * sizeof(double));
    x += nw;
    check(msd_control_torques(&ctrl, &model, &state, &v, x), "torques");
    for (int k = 0; k < n; ++k) {
        x[k] += loads.u[k];
    }
}

int main(int argc, char **argv)
{
    if (argc != 4) {
        fprintf(stderr, "usage: msd_py_bench_c MODEL.urdf STEPS REPEATS\n");
        return 2;
    }
    msd_urdf_error err;
    if (msd_urdf_load_file(&parser, argv[1], &model, &err) != MSD_OK) {
        fprintf(stderr, "msd_py_bench_c: %s\n", err.message);
        return 2;
    }
    check(msd_model_set_form(&model, MSD_FORM_ORBIT), "form");
    const long steps = strtol(argv[2], NULL, 10), repeats = strtol(argv[3], NULL, 10);
    const size_t width = (size_t)(1 + 3 + 4 + 3 + 3 + 2 * model.n + model.n_wheels) +
                         (size_t)(3 + 3 + 2 * model.n + model.n_wheels);
    const double dt = 0.01;
    double sink = 0.0;
    for (long r = 0; r < repeats; ++r) {
        for (int rates = 1; rates >= 0; --rates) {
            setup();
            /* the output is allocated by each run, as Sim.run allocates its arrays (a fresh
             * mapping: its pages are faulted in as the run writes them) */
            const double t0 = now();
            double *buf = malloc((size_t)(steps + 1) * width * sizeof(double));
            if (buf == NULL) {
                return 1;
            }
            record(buf, 0, width, rates);
            for (long i = 1; i <= steps; ++i) {
                check(msd_step(&model, &state, &loads, dt, NULL, &work, NULL), "step");
                record(buf, (size_t)i, width, rates);
            }
            sink += buf[(size_t)steps * width];
            free(buf);
            const double t1 = now();
            printf("%s %.6f\n", rates ? "run_rates" : "run_states", t1 - t0);
        }
        setup();
        const double t0 = now();
        for (long i = 0; i < steps; ++i) {
            check(msd_step(&model, &state, &loads, dt, NULL, &work, NULL), "step");
        }
        const double t1 = now();
        sink += state.t;
        printf("step_ns %.2f\n", 1e9 * (t1 - t0) / (double)steps);
    }
    fprintf(stderr, "(checksum %g)\n", sink);
    return 0;
}
