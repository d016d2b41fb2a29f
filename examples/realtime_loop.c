/* realtime_loop.c - msd_step() in a fixed-rate loop (1 kHz by default) as flight software would
 * call it: a 7-joint arm under its joint controller, one RK4 step per tick, the next tick
 * awaited with clock_nanosleep. Reports the minimum, median, 99.9th percentile and maximum
 * cost of one call and the number of missed ticks.
 *   realtime_loop [seconds] [rate_hz]        (defaults 5 1000) */
#define _POSIX_C_SOURCE 200809L
#include "example_util.h"
#include "msd_control.h"

#include <string.h>
#include <time.h>

#define MAX_TICKS 200000

static double ns_of(const struct timespec *t)
{
    return (double)t->tv_sec * 1e9 + (double)t->tv_nsec;
}

static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

int main(int argc, char **argv)
{
    const double seconds = argc > 1 ? atof(argv[1]) : 5.0;
    const double rate = argc > 2 ? atof(argv[2]) : 1000.0;
    if (!(seconds > 0.0) || !(rate > 0.0) || seconds * rate > MAX_TICKS) {
        fprintf(stderr, "usage: realtime_loop [seconds] [rate_hz] (at most %d ticks)\n", MAX_TICKS);
        return 2;
    }
    static msd_model model;
    static msd_state state;
    static msd_work work;
    static msd_control ctrl;
    static double cost[MAX_TICKS];
    example_load("free_floating_7dof.urdf", &model);
    const double r0[3] = {0, 0, 0}, q0[4] = {1, 0, 0, 0};
    example_check(msd_state_set(&model, r0, q0, NULL, NULL, 0.0, &state), "state", 0.0);
    example_check(msd_control_init(&ctrl, &model, &state), "controller", 0.0);
    example_check(msd_control_set_natural(&ctrl, MSD_CONTROL_ALL, 1.0, 1.0), "gains", 0.0);
    double target[MSD_MAX_LINKS] = {0};
    for (int k = 0; k < model.n; ++k) {
        target[k] = 0.3 * ((k % 2) ? -1.0 : 1.0);
    }
    example_check(msd_control_set_points(&ctrl, target, 0.0, MSD_CONTROL_MOVE), "move", 0.0);
    msd_loads loads;
    msd_loads_zero(&loads);
    loads.callback = msd_control_load_callback;
    loads.user = &ctrl;

    const long ticks = (long)(seconds * rate);
    const long period = (long)(1e9 / rate);
    struct timespec next;
    clock_gettime(CLOCK_MONOTONIC, &next);
    long missed = 0;
    for (long i = 0; i < ticks; ++i) {
        struct timespec a, b;
        clock_gettime(CLOCK_MONOTONIC, &a);
        example_check(msd_step(&model, &state, &loads, 1.0 / rate, NULL, &work, NULL), "step",
                      state.t);
        clock_gettime(CLOCK_MONOTONIC, &b);
        cost[i] = ns_of(&b) - ns_of(&a);
        next.tv_nsec += period;
        while (next.tv_nsec >= 1000000000L) {
            next.tv_nsec -= 1000000000L;
            next.tv_sec += 1;
        }
        if (ns_of(&b) > ns_of(&next)) {
            ++missed; /* the step itself overran the tick */
        }
        clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, NULL);
    }
    qsort(cost, (size_t)ticks, sizeof(double), cmp_double);
    printf("realtime_loop: %ld steps of a %d-joint arm (RK4 + joint controller) at %.0f Hz\n",
           ticks, model.n, rate);
    printf("cost per msd_step: min %.1f us, median %.1f us, p99.9 %.1f us, max %.1f us; "
           "missed ticks: %ld\n",
           cost[0] / 1e3, cost[ticks / 2] / 1e3, cost[(long)(0.999 * (double)(ticks - 1))] / 1e3,
           cost[ticks - 1] / 1e3, missed);
    return 0;
}
