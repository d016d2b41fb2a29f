/* test_aliasing.c - which arguments may share memory (msd.h, ALIASING): nothing may lie in the
 * call's workspace (MSD_ERR_ALIAS, nothing touched, the callback never called), and outputs
 * may be their own inputs (in place), giving the bits of a call with separate outputs. */
#include "test_util.h"
#include "msd_gravity.h"
#include "msd_robotics.h"

/* A state-dependent load that also counts its calls: it ADDS to the loads it is given, so
 * loads = &work->loads would make these additions pile up in the constant loads. */
typedef struct pushes {
    int calls;
} pushes;

static int push(const msd_model *m, const msd_state *s, const msd_rates *v,
                const double *Ja, msd_loads *ld, void *user)
{
    (void)Ja;
    (void)v;
    ((pushes *)user)->calls++;
    ld->u[0] += 0.3 * s->theta[0];
    const double p[3] = {0.1, 0.0, 0.2}, f[3] = {0.5 * s->theta[1], -0.2, 0.1};
    return msd_loads_add_force(ld, m, m->n, p, f) == MSD_OK ? 0 : 1;
}

static void system_with_loads(tu_rng *r, int n, msd_model *m, msd_state *s, msd_loads *ld)
{
    CHECK(tu_random_system(r, n, TU_AXES_MIXED, 0.5, m, s));
    msd_loads_zero(ld);
    ld->u[1] = 0.2;
    const double p[3] = {0.0, 0.1, 0.0}, f[3] = {1.0, 0.0, -0.5};
    CHECK_STATUS(msd_loads_add_force(ld, m, 0, p, f), MSD_OK);
    ld->callback = push;
}

/* loads = &work->loads in msd_step: before, the constant loads the step holds were the
 * workspace's, into which every stage's callback adds (a wrong trajectory, status MSD_OK).
 * Now MSD_ERR_ALIAS with the state, the workspace and the step info untouched and no
 * callback call; with a copy of the loads the same step succeeds. */
static void step_with_loads_in_its_workspace_is_rejected(void)
{
    tu_rng r = {301};
    msd_model m;
    msd_state s;
    msd_loads ld;
    system_with_loads(&r, 4, &m, &s, &ld);
    msd_step_options o45 = msd_step_options_default();
    o45.method = MSD_RK45;
    o45.adaptive = 1;
    const msd_step_options *opts[2] = {NULL, &o45};
    for (int i = 0; i < 2; ++i) {
        static msd_work w, w_before;
        pushes count = {0};
        w.loads = ld;
        w.loads.user = &count;
        w_before = w;
        const msd_state s0 = s;
        msd_step_info info;
        memset(&info, 0x5a, sizeof(info));
        const msd_step_info info0 = info;
        CHECK_STATUS(msd_step(&m, &s, &w.loads, 0.01, opts[i], &w, &info), MSD_ERR_ALIAS);
        CHECK(memcmp(&s, &s0, sizeof(s)) == 0);
        CHECK(memcmp(&w, &w_before, sizeof(w)) == 0);
        CHECK(memcmp(&info, &info0, sizeof(info)) == 0);
        CHECK(count.calls == 0);
        /* the same loads, copied out of the workspace: the step is made */
        msd_loads copy = w.loads;
        CHECK_STATUS(msd_step(&m, &s, &copy, 0.01, opts[i], &w, &info), MSD_OK);
        CHECK(count.calls == info.evaluations && count.calls >= 4);
        CHECK(memcmp(&copy, &w_before.loads, sizeof(copy)) == 0); /* const input unchanged */
    }
}

static void derivatives_with_loads_in_its_workspace_are_rejected(void)
{
    tu_rng r = {302};
    msd_model m;
    msd_state s;
    msd_loads ld;
    system_with_loads(&r, 3, &m, &s, &ld);
    for (int with_callback = 0; with_callback < 2; ++with_callback) {
        static msd_work w, w_before;
        pushes count = {0};
        w.loads = ld;
        w.loads.callback = with_callback ? push : NULL;
        w.loads.user = &count;
        w_before = w;
        msd_state d;
        memset(&d, 0x5a, sizeof(d));
        const msd_state d0 = d;
        CHECK_STATUS(msd_derivatives(&m, &s, &w.loads, &w, &d), MSD_ERR_ALIAS);
        CHECK(memcmp(&d, &d0, sizeof(d)) == 0);
        CHECK(memcmp(&w, &w_before, sizeof(w)) == 0);
        CHECK(count.calls == 0);
    }
}

/* deriv = state: the derivative replaces the state, bit for bit what a separate output gets
 * (both forms, both rate methods, constant loads and the callback). */
static void derivative_may_replace_its_state(void)
{
    for (int form = 0; form < 2; ++form) {
        for (int method = MSD_RATES_CHOLESKY; method <= MSD_RATES_ARTICULATED; ++method) {
            tu_rng r = {(uint64_t)(310 + 2 * form + method)};
            msd_model m;
            msd_state s;
            msd_loads ld;
            system_with_loads(&r, 5, &m, &s, &ld);
            CHECK_STATUS(msd_model_set_rates_method(&m, (msd_rates_method)method), MSD_OK);
            if (form == MSD_FORM_ORBIT) {
                CHECK_STATUS(msd_state_convert(&m, &s, MSD_FORM_ORBIT), MSD_OK);
            }
            pushes count = {0};
            ld.user = &count;
            static msd_work w1, w2;
            msd_state d;
            CHECK_STATUS(msd_derivatives(&m, &s, &ld, &w1, &d), MSD_OK);
            msd_state in_place = s;
            CHECK_STATUS(msd_derivatives(&m, &in_place, &ld, &w2, &in_place), MSD_OK);
            CHECK(memcmp(&in_place, &d, sizeof(d)) == 0);
            CHECK(count.calls == 2);
        }
    }
}

/* New rates at the positions of a state, written over that state: the bits of a state set
 * apart (both forms). */
static void state_set_may_read_the_state_it_writes(void)
{
    for (int form = 0; form < 2; ++form) {
        tu_rng r = {(uint64_t)(320 + form)};
        msd_model m;
        msd_state s;
        CHECK(tu_random_system(&r, 6, TU_AXES_RANDOM, 0.5, &m, &s));
        CHECK_STATUS(msd_model_set_form(&m, (msd_form)form), MSD_OK);
        msd_rates v;
        tu_random_rates(&r, m.n, 0.8, &v);
        msd_state apart;
        CHECK_STATUS(msd_state_set(&m, s.r_inertial, s.q_base, s.theta, &v, s.t, &apart),
                     MSD_OK);
        CHECK_STATUS(msd_state_set(&m, s.r_inertial, s.q_base, s.theta, &v, s.t, &s), MSD_OK);
        CHECK(memcmp(&s, &apart, sizeof(s)) == 0);
    }
}

/* rates = &work->rates is refused; the workspace holds the same rates after a call with a
 * separate output. */
static void rates_into_their_workspace_are_rejected(void)
{
    tu_rng r = {330};
    msd_model m;
    msd_state s;
    CHECK(tu_random_system(&r, 4, TU_AXES_MIXED, 0.5, &m, &s));
    static msd_work w, w_before;
    w_before = w;
    CHECK_STATUS(msd_rates_get(&m, &s, &w, &w.rates), MSD_ERR_ALIAS);
    CHECK(memcmp(&w, &w_before, sizeof(w)) == 0);
    msd_rates v;
    CHECK_STATUS(msd_rates_get(&m, &s, &w, &v), MSD_OK);
    CHECK(memcmp(&v, &w.rates, sizeof(v)) == 0);
}

/* O_0 written over the state's own position field (ORBIT form: the centre of mass). */
static void base_position_may_overwrite_the_state_position(void)
{
    for (int form = 0; form < 2; ++form) {
        tu_rng r = {(uint64_t)(340 + form)};
        msd_model m;
        msd_state s;
        CHECK(tu_random_system(&r, 3, TU_AXES_MIXED, 0.5, &m, &s));
        if (form == MSD_FORM_ORBIT) {
            CHECK_STATUS(msd_state_convert(&m, &s, MSD_FORM_ORBIT), MSD_OK);
        }
        double r0[3];
        CHECK_STATUS(msd_base_position(&m, &s, NULL, r0), MSD_OK);
        CHECK_STATUS(msd_base_position(&m, &s, NULL, s.r_inertial), MSD_OK);
        CHECK(memcmp(s.r_inertial, r0, sizeof(r0)) == 0);
    }
}

/* In-place vector and matrix functions give the bits of separate outputs. */
static void vector_functions_work_in_place(void)
{
    tu_rng r = {350};
    msd_model m;
    msd_state s;
    CHECK(tu_random_system(&r, 4, TU_AXES_RANDOM, 0.5, &m, &s));
    /* msd_link_vector(x, x) */
    double x[3] = {0.3, -1.2, 0.7}, y[3];
    CHECK_STATUS(msd_link_vector(&m, 2, x, y), MSD_OK);
    CHECK_STATUS(msd_link_vector(&m, 2, x, x), MSD_OK);
    CHECK(memcmp(x, y, sizeof(y)) == 0);
    /* msd_point_pose(point, point) */
    double p[3] = {0.1, 0.2, -0.3}, rp[3];
    CHECK_STATUS(msd_point_pose(&m, &s, 3, p, rp, NULL), MSD_OK);
    CHECK_STATUS(msd_point_pose(&m, &s, 3, p, p, NULL), MSD_OK);
    CHECK(memcmp(p, rp, sizeof(rp)) == 0);
    /* msd_gravity_acceleration(r, r) */
    msd_gravity g;
    CHECK_STATUS(msd_gravity_earth(&g), MSD_OK);
    g.use_j2 = 1;
    double ri[3] = {7.0e6, -1.0e5, 2.0e5}, a[3];
    CHECK_STATUS(msd_gravity_acceleration(&g, ri, a), MSD_OK);
    CHECK_STATUS(msd_gravity_acceleration(&g, ri, ri), MSD_OK);
    CHECK(memcmp(ri, a, sizeof(a)) == 0);
    /* msd_loads_add_force with the force taken from the loads themselves doubles it */
    msd_loads ld;
    msd_loads_zero(&ld);
    const double f[3] = {1.0, -2.0, 0.25}, pt[3] = {0.0, 0.5, 0.0};
    CHECK_STATUS(msd_loads_add_force(&ld, &m, 1, pt, f), MSD_OK);
    msd_loads twice = ld;
    CHECK_STATUS(msd_loads_add_force(&twice, &m, 1, pt, f), MSD_OK);
    CHECK_STATUS(msd_loads_add_force(&ld, &m, 1, pt, ld.force[1]), MSD_OK);
    CHECK(memcmp(&ld, &twice, sizeof(ld)) == 0);
    /* msd_singular_values and msd_eigenvalues over their own input */
    double A[4][4], B[4][4], sv[4], re[4], im[4];
    for (int i = 0; i < 4; ++i) {
        for (int j = 0; j < 4; ++j) {
            A[i][j] = tu_uniform(&r, -1.0, 1.0);
        }
    }
    memcpy(B, A, sizeof(A));
    CHECK_STATUS(msd_singular_values(&A[0][0], 4, 4, 4, sv), MSD_OK);
    CHECK_STATUS(msd_singular_values(&A[0][0], 4, 4, 4, &A[0][0]), MSD_OK);
    CHECK(memcmp(A[0], sv, sizeof(sv)) == 0);
    memcpy(A, B, sizeof(A));
    CHECK_STATUS(msd_eigenvalues(&A[0][0], 4, 4, re, im), MSD_OK);
    CHECK_STATUS(msd_eigenvalues(&A[0][0], 4, 4, &A[0][0], &A[1][0]), MSD_OK);
    CHECK(memcmp(A[0], re, sizeof(re)) == 0 && memcmp(A[1], im, sizeof(im)) == 0);
    /* msd_inverse_dynamics_free_floating: torques over the accelerations */
    double thdd[MSD_MAX_LINKS] = {0.1, -0.2, 0.3, 0.05}, u[MSD_MAX_LINKS], acc[6], acc2[6];
    CHECK_STATUS(msd_inverse_dynamics_free_floating(&m, &s, thdd, NULL, acc, u), MSD_OK);
    CHECK_STATUS(msd_inverse_dynamics_free_floating(&m, &s, thdd, NULL, acc2, thdd), MSD_OK);
    CHECK(memcmp(thdd, u, (size_t)m.n * sizeof(double)) == 0);
    CHECK(memcmp(acc, acc2, sizeof(acc)) == 0);
}

/* A mass change given the model's own body: the bits of the same change from a copy. */
static void change_body_may_be_given_the_model_own_body(void)
{
    tu_rng r = {360};
    msd_model m;
    msd_state s;
    CHECK(tu_random_system(&r, 3, TU_AXES_MIXED, 0.5, &m, &s));
    msd_model m2 = m;
    msd_state s2 = s;
    const msd_body copy = m.link[1].body;
    CHECK_STATUS(msd_change_body(&m2, &s2, 2, &copy, MSD_CHANGE_KEEP_RATES), MSD_OK);
    CHECK_STATUS(msd_change_body(&m, &s, 2, &m.link[1].body, MSD_CHANGE_KEEP_RATES), MSD_OK);
    CHECK(memcmp(&m, &m2, sizeof(m)) == 0 && memcmp(&s, &s2, sizeof(s)) == 0);
}

int main(void)
{
    RUN(step_with_loads_in_its_workspace_is_rejected);
    RUN(derivatives_with_loads_in_its_workspace_are_rejected);
    RUN(derivative_may_replace_its_state);
    RUN(state_set_may_read_the_state_it_writes);
    RUN(rates_into_their_workspace_are_rejected);
    RUN(base_position_may_overwrite_the_state_position);
    RUN(vector_functions_work_in_place);
    RUN(change_body_may_be_given_the_model_own_body);
    return TU_RESULT();
}
