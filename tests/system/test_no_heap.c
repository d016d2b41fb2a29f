/* test_no_heap.c - the library makes no heap call (msd.h: "no heap"). This executable defines
 * malloc, calloc, realloc, free, aligned_alloc, posix_memalign and memalign itself, so every
 * caller in the process (the library included) binds to them; they forward to glibc's
 * __libc_* entry points so that stdio and the rest of libc keep working, and count. While the
 * flag `armed` is set, any heap call is a failure. The interposition itself is checked first
 * (a heap call made through a volatile function pointer must be counted), so the test can fail.
 * The armed workload: every public function, 1000 RK4 and 1000 adaptive RK45 steps with loads
 * and a load callback, all diagnostics, for N = 0, 1, 6 and MSD_MAX_LINKS.
 * Valgrind replaces a malloc defined in the main executable too, which would bypass these
 * counters: run it as valgrind --soname-synonyms=somalloc=nouserintercepts ./test_no_heap
 * (memcheck still tracks every block, through the __libc_* entry points). */
#define _POSIX_C_SOURCE 200809L
#include "test_util.h"

#include <errno.h>
#include <stddef.h>
#include <stdlib.h>

/* ---- the interposed allocator ---- */

extern void *__libc_malloc(size_t size);
extern void *__libc_calloc(size_t count, size_t size);
extern void *__libc_realloc(void *ptr, size_t size);
extern void __libc_free(void *ptr);
extern void *__libc_memalign(size_t alignment, size_t size);

static volatile int armed = 0;
static volatile unsigned long heap_calls = 0;  /* every call seen */
static volatile unsigned long armed_calls = 0; /* calls while armed: each is a failure */

static void note_heap_call(void)
{
    heap_calls = heap_calls + 1;
    if (armed) {
        armed_calls = armed_calls + 1;
    }
}

void *malloc(size_t size)
{
    note_heap_call();
    return __libc_malloc(size);
}

void *calloc(size_t count, size_t size)
{
    note_heap_call();
    return __libc_calloc(count, size);
}

void *realloc(void *ptr, size_t size)
{
    note_heap_call();
    return __libc_realloc(ptr, size);
}

void free(void *ptr)
{
    note_heap_call();
    __libc_free(ptr);
}

void *aligned_alloc(size_t alignment, size_t size)
{
    note_heap_call();
    return __libc_memalign(alignment, size);
}

int posix_memalign(void **out, size_t alignment, size_t size)
{
    note_heap_call();
    if (alignment < sizeof(void *) || (alignment & (alignment - 1)) != 0) {
        return EINVAL;
    }
    void *p = __libc_memalign(alignment, size);
    if (p == NULL) {
        return ENOMEM;
    }
    *out = p;
    return 0;
}

void *memalign(size_t alignment, size_t size);
void *memalign(size_t alignment, size_t size)
{
    note_heap_call();
    return __libc_memalign(alignment, size);
}

/* ---- the interposition works ---- */

static void *(*volatile malloc_ptr)(size_t) = malloc;
static void (*volatile free_ptr)(void *) = free;
static void *(*volatile calloc_ptr)(size_t, size_t) = calloc;
static void *(*volatile realloc_ptr)(void *, size_t) = realloc;
static int (*volatile posix_memalign_ptr)(void **, size_t, size_t) = posix_memalign;
static void *(*volatile aligned_alloc_ptr)(size_t, size_t) = aligned_alloc;

static void interposed_allocator_sees_heap_calls(void)
{
    const unsigned long before = heap_calls;
    void *p = malloc_ptr(64);
    CHECK(p != NULL);
    CHECK_MSG(heap_calls == before + 1,
              "the interposed malloc was not called, so this test cannot see heap calls (under "
              "valgrind, run with --soname-synonyms=somalloc=nouserintercepts)");
    p = realloc_ptr(p, 4096);
    CHECK(p != NULL);
    CHECK(heap_calls == before + 2);
    free_ptr(p);
    CHECK(heap_calls == before + 3);
    p = calloc_ptr(8, 8);
    CHECK(p != NULL);
    free_ptr(p);
    CHECK(heap_calls == before + 5);
    void *q = NULL;
    CHECK(posix_memalign_ptr(&q, 64, 100) == 0 && q != NULL && ((size_t)q & 63u) == 0);
    free_ptr(q);
    q = aligned_alloc_ptr(32, 64);
    CHECK(q != NULL && ((size_t)q & 31u) == 0);
    free_ptr(q);
    CHECK(heap_calls == before + 9);
    CHECK(armed_calls == 0);
    /* and the armed flag counts: a deliberate call while armed is seen (then forgiven) */
    armed = 1;
    p = malloc_ptr(16);
    armed = 0;
    free_ptr(p);
    CHECK(armed_calls == 1);
    armed_calls = 0;
}

/* ---- the armed workload ---- */

typedef struct ctl {
    double kp, kd;
    unsigned long calls;
} ctl;

static int controller(const msd_model *model, const msd_state *state, const msd_rates *rates,
                      const double *Ja, msd_loads *loads, void *user)
{
    (void)Ja;
    ctl *c = (ctl *)user;
    c->calls += 1;
    for (int k = 0; k < model->n; ++k) {
        loads->u[k] += -c->kp * state->theta[k] - c->kd * rates->thetadot[k];
    }
    loads->moment[0][2] += -0.1 * rates->w_base[2];
    return 0;
}

/* Everything below may run armed: random model generation is pure arithmetic too. */
typedef struct outcome {
    int failed_op;   /* 0 = all OK, else the number of the first unexpected status */
    msd_status got;  /* its status */
    unsigned long callback_calls;
    long evaluations;
    double energy0, energy1;
} outcome;

static msd_model g_model;
static msd_work g_work;
static msd_state g_state;
static msd_loads g_loads;
static double g_mm[MSD_MAX_DOF * MSD_MAX_DOF];

#define EXPECT_OP(op, expr, want)                                                              \
    do {                                                                                       \
        const msd_status s_ = (expr);                                                          \
        if (s_ != (want) && out->failed_op == 0) {                                             \
            out->failed_op = (op);                                                             \
            out->got = s_;                                                                     \
        }                                                                                      \
    } while (0)

static void workload(int n, uint64_t seed, outcome *out)
{
    memset(out, 0, sizeof(*out));
    tu_rng r = {seed};
    msd_body base;
    msd_link links[MSD_MAX_LINKS];
    tu_random_model(&r, n, TU_AXES_MIXED, &base, links);
    for (int k = 0; k < n; ++k) {
        links[k].spring_k = 0.5;
        links[k].damper_c = 0.05;
    }
    msd_model *m = &g_model;
    msd_work *w = &g_work;
    msd_state *s = &g_state;
    msd_loads *ld = &g_loads;

    /* fixed status functions */
    if (msd_capacity() != MSD_MAX_LINKS) {
        out->failed_op = 1;
    }
    for (int i = 0; i <= (int)MSD_STATUS_COUNT; ++i) {
        if (msd_status_str((msd_status)i) == NULL) {
            out->failed_op = 2;
        }
    }
    msd_step_options o4 = msd_step_options_default();
    msd_step_options o45 = o4;
    o45.method = MSD_RK45;
    o45.adaptive = 1;
    o45.tol = 1e-9;
    o45.max_substeps = 0;
    msd_step_options o45f = o45;
    o45f.adaptive = 0;

    /* model, state, rates */
    EXPECT_OP(10, msd_model_build(m, &base, links, n), MSD_OK);
    if (!(msd_model_mass(m) > 0.0)) {
        out->failed_op = 11;
    }
    double pos[3] = {1.0, 2.0, 3.0}, q[4], theta[MSD_MAX_LINKS];
    tu_random_quat(&r, q);
    for (int k = 0; k < n; ++k) {
        theta[k] = tu_uniform(&r, -1.0, 1.0);
    }
    msd_rates v, v2;
    tu_random_rates(&r, n, 0.2, &v);
    EXPECT_OP(12, msd_state_set(m, pos, q, theta, &v, 0.0, s), MSD_OK);
    EXPECT_OP(13, msd_state_set(m, pos, q, NULL, NULL, 0.0, s), MSD_OK);
    EXPECT_OP(14, msd_state_set(m, pos, q, theta, &v, 0.0, s), MSD_OK);
    EXPECT_OP(15, msd_rates_get(m, s, w, &v2), MSD_OK);
    EXPECT_OP(16, msd_rates_get(m, s, NULL, &v2), MSD_OK);

    /* loads */
    ctl c = {1.0, 0.2, 0};
    const double pt[3] = {0.1, -0.2, 0.3}, f[3] = {0.5, 0.25, -0.125}, cp[3] = {0.0, 0.01, 0.0};
    EXPECT_OP(20, msd_loads_zero(ld), MSD_OK);
    for (int b = 0; b <= n; ++b) {
        EXPECT_OP(21, msd_loads_add_force(ld, m, b, pt, f), MSD_OK);
        EXPECT_OP(22, msd_loads_add_couple(ld, m, b, cp), MSD_OK);
    }
    for (int k = 0; k < n; ++k) {
        ld->u[k] = 0.01 * (k + 1);
    }

    /* derivatives */
    msd_state d;
    EXPECT_OP(30, msd_derivatives(m, s, NULL, w, &d), MSD_OK);
    EXPECT_OP(31, msd_derivatives(m, s, ld, w, &d), MSD_OK);
    ld->callback = controller;
    ld->user = &c;
    EXPECT_OP(32, msd_derivatives(m, s, ld, w, &d), MSD_OK);

    /* diagnostics */
    double p_in[3], h_in[3], rc[3], vc[3];
    EXPECT_OP(40, msd_kinetic_energy(m, s, w, &out->energy0), MSD_OK);
    EXPECT_OP(41, msd_kinetic_energy(m, s, NULL, &out->energy0), MSD_OK);
    EXPECT_OP(42, msd_momentum_inertial(m, s, p_in, h_in), MSD_OK);
    EXPECT_OP(43, msd_momentum_inertial(m, s, NULL, NULL), MSD_OK);
    EXPECT_OP(44, msd_center_of_mass(m, s, w, rc, vc), MSD_OK);
    EXPECT_OP(45, msd_center_of_mass(m, s, NULL, rc, vc), MSD_OK);
    EXPECT_OP(46, msd_mass_matrix(m, s, w, g_mm), MSD_OK);
    EXPECT_OP(47, msd_mass_matrix(m, s, NULL, g_mm), MSD_OK);

    /* steps */
    msd_step_info info;
    for (int i = 0; i < 1000; ++i) {
        EXPECT_OP(50, msd_step(m, s, ld, 0.01, &o4, w, &info), MSD_OK);
        out->evaluations += info.evaluations;
    }
    for (int i = 0; i < 1000; ++i) {
        EXPECT_OP(51, msd_step(m, s, ld, 0.02, &o45, w, &info), MSD_OK);
        out->evaluations += info.evaluations;
    }
    for (int i = 0; i < 10; ++i) {
        EXPECT_OP(52, msd_step(m, s, ld, 0.01, &o45f, w, &info), MSD_OK);
        out->evaluations += info.evaluations;
        EXPECT_OP(53, msd_step(m, s, NULL, 0.01, NULL, w, NULL), MSD_OK);
        out->evaluations += 4;
    }
    out->callback_calls = c.calls;
    EXPECT_OP(54, msd_kinetic_energy(m, s, w, &out->energy1), MSD_OK);
    EXPECT_OP(55, msd_momentum_inertial(m, s, p_in, h_in), MSD_OK);
    EXPECT_OP(56, msd_center_of_mass(m, s, w, rc, vc), MSD_OK);
    EXPECT_OP(57, msd_mass_matrix(m, s, w, g_mm), MSD_OK);
    EXPECT_OP(58, msd_rates_get(m, s, w, &v2), MSD_OK);

    /* error paths allocate nothing either */
    msd_state bad = *s;
    bad.P0[0] = NAN;
    EXPECT_OP(60, msd_step(m, &bad, ld, 0.01, &o4, w, &info), MSD_ERR_NONFINITE);
    EXPECT_OP(61, msd_step(m, s, ld, -1.0, &o4, w, &info), MSD_ERR_DT);
    EXPECT_OP(62, msd_derivatives(m, &bad, ld, w, &d), MSD_ERR_NONFINITE);
    base.mass = -1.0;
    msd_model m2;
    EXPECT_OP(63, msd_model_build(&m2, &base, links, n), MSD_ERR_MASS);
    EXPECT_OP(64, msd_loads_add_force(ld, m, n + 1, pt, f), MSD_ERR_LINK_COUNT);
    EXPECT_OP(65, msd_rates_get(NULL, s, w, &v2), MSD_ERR_NULL);
}

static void library_makes_no_heap_call(void)
{
    const int sizes[] = {0, 1, 6, MSD_MAX_LINKS};
    for (size_t i = 0; i < sizeof(sizes) / sizeof(sizes[0]); ++i) {
        outcome out;
        const unsigned long before = heap_calls;
        armed = 1;
        workload(sizes[i], 1000u + (uint64_t)i, &out);
        armed = 0;
        const unsigned long during = armed_calls;
        armed_calls = 0;
        CHECK_MSG(during == 0 && heap_calls == before, "N = %d: %lu heap calls while armed",
                  sizes[i], during);
        CHECK_MSG(out.failed_op == 0, "N = %d: operation %d returned %s", sizes[i],
                  out.failed_op, msd_status_str(out.got));
        /* the workload really ran: the callback saw every evaluation with loads */
        CHECK(out.callback_calls > 2000);
        CHECK(out.evaluations > 6000);
        CHECK(isfinite(out.energy0) && isfinite(out.energy1) && out.energy0 > 0.0);
    }
}

int main(void)
{
    RUN(interposed_allocator_sees_heap_calls);
    RUN(library_makes_no_heap_call);
    return TU_RESULT();
}
