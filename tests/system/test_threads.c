/* test_threads.c - re-entrancy (msd.h: "distinct models/states/workspaces may be used from
 * distinct threads at once"; no global mutable state). Runs done concurrently in two pthreads,
 * each with its own msd_work, must give bit for bit the same results as the same runs done
 * serially: the final msd_state and a running hash of every intermediate state and step info
 * are compared with memcmp. Two cases: two different models (N = 7 and N = MSD_MAX_LINKS, with
 * constant loads and a load callback that uses its user pointer), and two threads stepping
 * different states on the SAME const model. Each run: 20000 RK4 steps then 2000 adaptive RK45
 * steps. */
#define _POSIX_C_SOURCE 200809L
#include "test_util.h"

#include <pthread.h>

#define RK4_STEPS 20000
#define RK45_STEPS 2000

/* The callback's per-run data, reached only through the user pointer. */
typedef struct controller {
    double kp, kd;        /* joint PD gains */
    double base_force;    /* amplitude of a time-varying force on the base */
    unsigned long calls;  /* evaluations seen */
} controller;

static int control_loads(const msd_model *model, const msd_state *state, const msd_rates *rates,
                         const double *Ja, msd_loads *loads, void *user)
{
    (void)Ja;
    controller *c = (controller *)user;
    c->calls += 1;
    for (int k = 0; k < model->n; ++k) {
        loads->u[k] += -c->kp * state->theta[k] - c->kd * rates->thetadot[k];
    }
    loads->force[0][0] += c->base_force * sin(0.5 * state->t);
    loads->force[0][1] += c->base_force * cos(0.3 * state->t);
    loads->moment[model->n][2] += -0.05 * rates->w_base[2];
    return 0;
}

typedef struct run {
    /* inputs */
    const msd_model *model;
    msd_state state0;
    msd_loads loads; /* constant loads; callback and user set by run_init */
    controller ctl;
    pthread_barrier_t *start; /* NULL when run serially */
    /* results */
    msd_state final;
    uint64_t hash;
    unsigned long calls;
    long evaluations;
    msd_status status;
    int failed_step;
    msd_work work; /* this run's own workspace */
} run;

static uint64_t fnv1a(uint64_t h, const void *p, size_t size)
{
    const unsigned char *b = (const unsigned char *)p;
    for (size_t i = 0; i < size; ++i) {
        h ^= b[i];
        h *= 0x100000001b3ull;
    }
    return h;
}

static void *run_steps(void *arg)
{
    run *r = (run *)arg;
    if (r->start != NULL) {
        pthread_barrier_wait(r->start);
    }
    msd_loads ld = r->loads;
    ld.callback = control_loads;
    ld.user = &r->ctl;
    r->ctl.calls = 0;
    msd_step_options o45 = msd_step_options_default();
    o45.method = MSD_RK45;
    o45.adaptive = 1;
    o45.tol = 1e-9;
    o45.max_substeps = 0;
    msd_state s = r->state0;
    uint64_t h = 0xcbf29ce484222325ull;
    r->status = MSD_OK;
    r->failed_step = -1;
    r->evaluations = 0;
    for (int i = 0; i < RK4_STEPS + RK45_STEPS; ++i) {
        msd_step_info info;
        memset(&info, 0, sizeof(info));
        const int rk4 = i < RK4_STEPS;
        const msd_status st =
            msd_step(r->model, &s, &ld, rk4 ? 0.01 : 0.05, rk4 ? NULL : &o45, &r->work, &info);
        if (st != MSD_OK) {
            r->status = st;
            r->failed_step = i;
            break;
        }
        r->evaluations += info.evaluations;
        h = fnv1a(h, &s, sizeof(s));
        h = fnv1a(h, &info, sizeof(info));
    }
    r->final = s;
    r->hash = h;
    r->calls = r->ctl.calls;
    return NULL;
}

/* A run on model m from a random state of the given seed, with its own loads and gains. */
static void run_init(run *r, const msd_model *m, uint64_t seed, double kp, double kd)
{
    memset(r, 0, sizeof(*r));
    r->model = m;
    tu_rng g = {seed};
    double pos[3], q[4], theta[MSD_MAX_LINKS];
    for (int i = 0; i < 3; ++i) {
        pos[i] = tu_uniform(&g, -5.0, 5.0);
    }
    tu_random_quat(&g, q);
    for (int k = 0; k < m->n; ++k) {
        theta[k] = tu_uniform(&g, -1.0, 1.0);
    }
    msd_rates v;
    tu_random_rates(&g, m->n, 0.1, &v);
    CHECK_STATUS(msd_state_set(m, pos, q, theta, &v, 0.0, &r->state0), MSD_OK);
    msd_loads_zero(&r->loads);
    const double pt[3] = {0.2, -0.1, 0.3}, f[3] = {0.3, -0.2, 0.1}, c[3] = {0.0, 0.0, 0.02};
    CHECK_STATUS(msd_loads_add_force(&r->loads, m, 0, pt, f), MSD_OK);
    CHECK_STATUS(msd_loads_add_force(&r->loads, m, m->n, pt, f), MSD_OK);
    CHECK_STATUS(msd_loads_add_couple(&r->loads, m, m->n / 2, c), MSD_OK);
    r->ctl.kp = kp;
    r->ctl.kd = kd;
    r->ctl.base_force = 0.5 * kp;
}

static void build_model(msd_model *m, int n, uint64_t seed)
{
    tu_rng g = {seed};
    msd_body base;
    msd_link links[MSD_MAX_LINKS];
    tu_random_model(&g, n, TU_AXES_MIXED, &base, links);
    for (int k = 0; k < n; ++k) {
        links[k].spring_k = 0.2;
        links[k].spring_theta0 = 0.1 * k;
        links[k].damper_c = 0.02;
    }
    CHECK_STATUS(msd_model_build(m, &base, links, n), MSD_OK);
}

/* Run a and b serially, then copies of them concurrently; compare bit for bit. */
static void serial_and_concurrent_agree(const run *a, const run *b)
{
    static run sa, sb, pa, pb;
    sa = *a;
    sb = *b;
    run_steps(&sa);
    run_steps(&sb);
    CHECK_MSG(sa.status == MSD_OK, "serial run a failed at step %d: %s", sa.failed_step,
              msd_status_str(sa.status));
    CHECK_MSG(sb.status == MSD_OK, "serial run b failed at step %d: %s", sb.failed_step,
              msd_status_str(sb.status));
    CHECK(sa.calls == (unsigned long)sa.evaluations && sa.calls > 0);
    CHECK(sb.calls == (unsigned long)sb.evaluations && sb.calls > 0);
    CHECK(memcmp(&sa.final, &sa.state0, sizeof(sa.final)) != 0); /* it moved */

    pthread_barrier_t start;
    CHECK(pthread_barrier_init(&start, NULL, 2) == 0);
    pa = *a;
    pb = *b;
    pa.start = &start;
    pb.start = &start;
    pthread_t ta, tb;
    const int ca = pthread_create(&ta, NULL, run_steps, &pa);
    const int cb = pthread_create(&tb, NULL, run_steps, &pb);
    CHECK(ca == 0 && cb == 0);
    if (ca == 0) {
        pthread_join(ta, NULL);
    }
    if (cb == 0) {
        pthread_join(tb, NULL);
    }
    pthread_barrier_destroy(&start);
    if (ca != 0 || cb != 0) {
        return;
    }
    CHECK(pa.status == sa.status && pa.failed_step == sa.failed_step);
    CHECK(pb.status == sb.status && pb.failed_step == sb.failed_step);
    CHECK_MSG(memcmp(&pa.final, &sa.final, sizeof(pa.final)) == 0,
              "run a: concurrent final state differs from serial");
    CHECK_MSG(memcmp(&pb.final, &sb.final, sizeof(pb.final)) == 0,
              "run b: concurrent final state differs from serial");
    CHECK_MSG(pa.hash == sa.hash, "run a: hash of the states %016llx vs %016llx",
              (unsigned long long)pa.hash, (unsigned long long)sa.hash);
    CHECK_MSG(pb.hash == sb.hash, "run b: hash of the states %016llx vs %016llx",
              (unsigned long long)pb.hash, (unsigned long long)sb.hash);
    CHECK(pa.calls == sa.calls && pa.evaluations == sa.evaluations);
    CHECK(pb.calls == sb.calls && pb.evaluations == sb.evaluations);
    /* the last evaluation's results in the workspaces agree too */
    msd_rates ra, rsa, rb, rsb;
    CHECK_STATUS(msd_work_rates(pa.model, &pa.work, &ra), MSD_OK);
    CHECK_STATUS(msd_work_rates(sa.model, &sa.work, &rsa), MSD_OK);
    CHECK_STATUS(msd_work_rates(pb.model, &pb.work, &rb), MSD_OK);
    CHECK_STATUS(msd_work_rates(sb.model, &sb.work, &rsb), MSD_OK);
    CHECK(memcmp(&ra, &rsa, sizeof(ra)) == 0);
    CHECK(memcmp(&rb, &rsb, sizeof(rb)) == 0);
}

static void two_models_in_two_threads_match_serial_runs_bit_for_bit(void)
{
    static msd_model m7, mmax;
    build_model(&m7, 7, 71);
    build_model(&mmax, MSD_MAX_LINKS, 72);
    static msd_model c7, cmax;
    memcpy(&c7, &m7, sizeof(c7));
    memcpy(&cmax, &mmax, sizeof(cmax));
    static run a, b;
    run_init(&a, &m7, 81, 2.0, 0.5);
    run_init(&b, &mmax, 82, 1.0, 0.3);
    serial_and_concurrent_agree(&a, &b);
    CHECK(memcmp(&c7, &m7, sizeof(c7)) == 0);
    CHECK(memcmp(&cmax, &mmax, sizeof(cmax)) == 0);
}

static void two_states_on_the_same_const_model_match_serial_runs_bit_for_bit(void)
{
    static msd_model shared;
    build_model(&shared, MSD_MAX_LINKS, 91);
    static msd_model copy;
    memcpy(&copy, &shared, sizeof(copy));
    const msd_model *m = &shared;
    static run a, b;
    run_init(&a, m, 101, 1.5, 0.4);
    run_init(&b, m, 102, 0.5, 0.2);
    CHECK(memcmp(&a.state0, &b.state0, sizeof(a.state0)) != 0);
    serial_and_concurrent_agree(&a, &b);
    CHECK(memcmp(&copy, &shared, sizeof(copy)) == 0);
}

int main(void)
{
    RUN(two_models_in_two_threads_match_serial_runs_bit_for_bit);
    RUN(two_states_on_the_same_const_model_match_serial_runs_bit_for_bit);
    return TU_RESULT();
}
