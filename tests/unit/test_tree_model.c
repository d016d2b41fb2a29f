/* test_tree_model.c - building trees (msd_model_build_tree): a chain given as a tree is the
 * chain's model bit for bit; every bad topology, a zero-length prismatic axis, a joint type out
 * of range, a massless subtree, a zero body that is not exactly zero and a mass matrix singular
 * at zero angles get their own status with the model untouched, and msd_model_diagnose names
 * the link; a tree is rebuilt with its
 * parents (and refused with another n); the checks of every call catch a parent or a child
 * list changed in storage. Public API only (the storage fields named in msd.h). */
#include "msd_kinematics.h"
#include "test_util.h"

static void fill(void *p, size_t size)
{
    memset(p, 0xA5, size);
}

static int untouched(const void *p, size_t size)
{
    const unsigned char *c = (const unsigned char *)p;
    for (size_t i = 0; i < size; ++i) {
        if (c[i] != 0xA5) {
            return 0;
        }
    }
    return 1;
}

static void random_tree(tu_rng *r, int n, msd_body *base, msd_link *links, int *parent)
{
    tu_random_model(r, n, TU_AXES_MIXED, base, links);
    for (int k = 1; k <= n; ++k) {
        parent[k - 1] = (int)(tu_next(r) % (unsigned)k);
        links[k - 1].type = (tu_next(r) % 3) == 0 ? MSD_JOINT_PRISMATIC : MSD_JOINT_REVOLUTE;
    }
}

static void a_chain_given_as_a_tree_is_the_chain_bit_for_bit(void)
{
    tu_rng r = {2024};
    int same = 0, total = 0;
    for (int trial = 0; trial < 200; ++trial) {
        const int n = (int)(tu_next(&r) % (MSD_MAX_LINKS + 1));
        msd_body base;
        msd_link links[MSD_MAX_LINKS];
        int parent[MSD_MAX_LINKS];
        tu_random_model(&r, n, trial % 4, &base, links);
        for (int k = 0; k < n; ++k) {
            parent[k] = k;
        }
        static msd_model a, b, c;
        memset(&a, 0, sizeof(a));
        memset(&b, 0xFF, sizeof(b));
        memset(&c, 0x11, sizeof(c));
        CHECK_STATUS(msd_model_build(&a, &base, links, n), MSD_OK);
        CHECK_STATUS(msd_model_build_tree(&b, &base, links, parent, n), MSD_OK);
        CHECK_STATUS(msd_model_build_tree(&c, &base, links, NULL, n), MSD_OK);
        same += memcmp(&a, &b, sizeof(a)) == 0 && memcmp(&a, &c, sizeof(a)) == 0;
        ++total;
        CHECK(a.parent[0] == -1);
        for (int k = 1; k <= n; ++k) {
            CHECK(a.parent[k] == k - 1);
        }
    }
    CHECK_MSG(same == total, "%d of %d chains built as trees differ", total - same, total);
}

/* One bad input: the status, the model not written, and msd_model_diagnose naming the body. */
static void refused_at(const msd_body *base, const msd_link *links, const int *parent, int n,
                       msd_status want, int where)
{
    static msd_model m;
    fill(&m, sizeof(m));
    CHECK_STATUS(msd_model_build_tree(&m, base, links, parent, n), want);
    CHECK(untouched(&m, sizeof(m)));
    int body = -7;
    CHECK_STATUS(msd_model_diagnose(base, links, parent, n, &body), want);
    CHECK_MSG(body == where, "diagnosed body %d, want %d", body, where);
}


static void bad_topologies_are_refused_and_the_model_untouched(void)
{
    tu_rng r = {77};
    msd_body base;
    msd_link links[MSD_MAX_LINKS];
    int parent[MSD_MAX_LINKS];
    const int n = MSD_MAX_LINKS < 5 ? MSD_MAX_LINKS : 5;
    random_tree(&r, n, &base, links, parent);
    static msd_model ok;
    CHECK_STATUS(msd_model_build_tree(&ok, &base, links, parent, n), MSD_OK);
    const int bad[] = {-1, -7, n, n + 1, 1000};
    for (int k = 1; k <= n; ++k) {
        for (size_t b = 0; b < sizeof(bad) / sizeof(bad[0]); ++b) {
            int p[MSD_MAX_LINKS];
            memcpy(p, parent, sizeof(p));
            p[k - 1] = bad[b]; /* out of range */
            refused_at(&base, links, p, n, MSD_ERR_TOPOLOGY, k);
        }
        int p[MSD_MAX_LINKS];
        memcpy(p, parent, sizeof(p));
        p[k - 1] = k; /* itself: a cycle of one */
        refused_at(&base, links, p, n, MSD_ERR_TOPOLOGY, k);
        if (k < n) {
            p[k - 1] = k + 1; /* a later body: what would close a cycle */
            refused_at(&base, links, p, n, MSD_ERR_TOPOLOGY, k);
        }
    }
    msd_model m;
    CHECK_STATUS(msd_model_build_tree(NULL, &base, links, parent, n), MSD_ERR_NULL);
    CHECK_STATUS(msd_model_build_tree(&m, &base, NULL, parent, n), MSD_ERR_NULL);
    CHECK_STATUS(msd_model_build_tree(&m, &base, links, parent, MSD_MAX_LINKS + 1),
                 MSD_ERR_LINK_COUNT);
}

static void bad_joints_and_bodies_are_refused_and_the_model_untouched(void)
{
    tu_rng r = {78};
    msd_body base;
    msd_link links[MSD_MAX_LINKS];
    int parent[MSD_MAX_LINKS];
    if (MSD_MAX_LINKS < 3) {
        return;
    }
    random_tree(&r, 3, &base, links, parent);
    parent[0] = 0;
    parent[1] = 1;
    parent[2] = 1; /* body 1 has two children */
    msd_link l[3];
    /* a zero-length prismatic axis */
    memcpy(l, links, sizeof(l));
    l[1].type = MSD_JOINT_PRISMATIC;
    l[1].axis[0] = l[1].axis[1] = l[1].axis[2] = 0.0;
    refused_at(&base, l, parent, 3, MSD_ERR_AXIS, 2);
    /* a joint type out of range */
    memcpy(l, links, sizeof(l));
    l[2].type = (msd_joint_type)7;
    refused_at(&base, l, parent, 3, MSD_ERR_OPTION, 3);
    /* a massless leaf: its joint moves nothing */
    memcpy(l, links, sizeof(l));
    memset(&l[2].body, 0, sizeof(l[2].body));
    refused_at(&base, l, parent, 3, MSD_ERR_MASS, 3);
    memset(&l[1].body, 0, sizeof(l[1].body)); /* and 2 below 1, whose subtree 1-2-3 has 1's mass */
    refused_at(&base, l, parent, 3, MSD_ERR_MASS, 2);
    /* a zero mass with an inertia is not a zero body */
    memcpy(l, links, sizeof(l));
    l[0].body.mass = 0.0;
    refused_at(&base, l, parent, 3, MSD_ERR_MASS, 1);
    msd_body heavy_nan = base;
    heavy_nan.com[1] = NAN;
    refused_at(&heavy_nan, links, parent, 3, MSD_ERR_NONFINITE, 0);
    /* a zero body inside (a gimbal frame) is fine */
    memcpy(l, links, sizeof(l));
    memset(&l[0].body, 0, sizeof(l[0].body));
    static msd_model m;
    CHECK_STATUS(msd_model_build_tree(&m, &base, l, parent, 3), MSD_OK);
    /* two revolute joints on one axis with a zero body between them: the same column twice */
    msd_link g[2];
    memcpy(g, links, sizeof(g));
    memset(&g[0].body, 0, sizeof(g[0].body));
    for (int i = 0; i < 3; ++i) {
        g[1].b[i] = 0.0;
        g[0].axis[i] = g[1].axis[i] = i == 2 ? 1.0 : 0.0;
    }
    g[0].type = g[1].type = MSD_JOINT_REVOLUTE;
    g[1].q[0] = 1.0;
    g[1].q[1] = g[1].q[2] = g[1].q[3] = 0.0;
    const int chain[2] = {0, 1};
    refused_at(&base, g, chain, 2, MSD_ERR_SINGULAR, 2); /* L D L^T, base first: joint 2 */
    /* in a tree (a third link on the base), L^T D L leaves first: joint 1 */
    msd_link g3[3];
    memcpy(g3, g, sizeof(g));
    g3[2] = links[2];
    const int tree[3] = {0, 1, 0};
    refused_at(&base, g3, tree, 3, MSD_ERR_SINGULAR, 1);
    /* the same with two prismatic joints */
    g[0].type = g[1].type = MSD_JOINT_PRISMATIC;
    refused_at(&base, g, chain, 2, MSD_ERR_SINGULAR, 2);
    /* turned apart, the gimbal is fine */
    g[0].type = g[1].type = MSD_JOINT_REVOLUTE;
    g[1].axis[2] = 0.0;
    g[1].axis[0] = 1.0;
    CHECK_STATUS(msd_model_build_tree(&m, &base, g, chain, 2), MSD_OK);
    int body = 3;
    CHECK_STATUS(msd_model_diagnose(&base, g, chain, 2, &body), MSD_OK);
    CHECK(body == -1);
    CHECK_STATUS(msd_model_diagnose(&base, g, chain, 2, NULL), MSD_ERR_NULL);
    CHECK_STATUS(msd_model_diagnose(NULL, g, chain, 2, &body), MSD_ERR_NULL);
    CHECK(body == -1);
}

static void a_tree_is_rebuilt_with_its_parents(void)
{
    tu_rng r = {79};
    msd_body base;
    msd_link links[MSD_MAX_LINKS];
    int parent[MSD_MAX_LINKS];
    const int n = MSD_MAX_LINKS;
    random_tree(&r, n, &base, links, parent);
    if (n >= 2) {
        parent[1] = 0; /* not a chain */
    }
    static msd_model m, copy, again;
    CHECK_STATUS(msd_model_build_tree(&m, &base, links, parent, n), MSD_OK);
    CHECK_STATUS(msd_model_set_rates_method(&m, MSD_RATES_ARTICULATED), MSD_OK);
    copy = m;
    CHECK_STATUS(msd_model_rebuild(&m, &m.base, m.link, m.n), MSD_OK);
    CHECK(memcmp(&m, &copy, sizeof(m)) == 0);
    for (int k = 1; k <= n; ++k) {
        CHECK(m.parent[k] == parent[k - 1]);
    }
    if (n >= 2) {
        again = m;
        CHECK_STATUS(msd_model_rebuild(&m, &m.base, m.link, n - 1), MSD_ERR_TOPOLOGY);
        CHECK(memcmp(&m, &again, sizeof(m)) == 0);
    }
}

/* Storage changed after the build: a parent after its child, a child list that runs backward
 * or out of range would make a pass index outside the arrays or never end. */
static void every_call_catches_a_changed_topology(void)
{
    tu_rng r = {80};
    msd_body base;
    msd_link links[MSD_MAX_LINKS];
    int parent[MSD_MAX_LINKS];
    const int n = MSD_MAX_LINKS < 4 ? MSD_MAX_LINKS : 4;
    random_tree(&r, n, &base, links, parent);
    static msd_model m, bad;
    static msd_work w;
    CHECK_STATUS(msd_model_build_tree(&m, &base, links, parent, n), MSD_OK);
    msd_state s, d;
    CHECK_STATUS(msd_state_set(&m, NULL, (const double[4]){1, 0, 0, 0}, NULL, NULL, 0.0, &s),
                 MSD_ERR_NULL);
    const double r0[3] = {0, 0, 0}, q0[4] = {1, 0, 0, 0};
    CHECK_STATUS(msd_state_set(&m, r0, q0, NULL, NULL, 0.0, &s), MSD_OK);
    CHECK_STATUS(msd_derivatives(&m, &s, NULL, &w, &d), MSD_OK);
    for (int k = 1; k <= n; ++k) {
        bad = m;
        bad.parent[k] = k;
        CHECK_STATUS(msd_derivatives(&bad, &s, NULL, &w, &d), MSD_ERR_MODEL);
        bad = m;
        bad.parent[k] = -1;
        CHECK_STATUS(msd_derivatives(&bad, &s, NULL, &w, &d), MSD_ERR_MODEL);
        bad = m;
        bad.child_next[k] = k;
        CHECK_STATUS(msd_derivatives(&bad, &s, NULL, &w, &d), MSD_ERR_MODEL);
        bad = m;
        bad.child_first[k] = k > 1 ? 1 : n + 1;
        CHECK_STATUS(msd_derivatives(&bad, &s, NULL, &w, &d), MSD_ERR_MODEL);
        bad = m;
        bad.type[k] = (msd_joint_type)5;
        CHECK_STATUS(msd_derivatives(&bad, &s, NULL, &w, &d), MSD_ERR_MODEL);
        bad = m;
        bad.type[k] = bad.type[k] == MSD_JOINT_PRISMATIC ? MSD_JOINT_REVOLUTE : MSD_JOINT_PRISMATIC;
        CHECK_STATUS(msd_derivatives(&bad, &s, NULL, &w, &d), MSD_ERR_MODEL); /* n_prismatic */
    }
    bad = m;
    bad.child_first[0] = n + 1;
    CHECK_STATUS(msd_derivatives(&bad, &s, NULL, &w, &d), MSD_ERR_MODEL);
    /* a child left out of its parent's list (the review's case: a subtree silently dropped) */
    for (int k = 0; k <= n; ++k) {
        if (m.child_first[k] != 0) {
            bad = m;
            bad.child_first[k] = bad.child_next[bad.child_first[k]];
            CHECK_STATUS(msd_derivatives(&bad, &s, NULL, &w, &d), MSD_ERR_MODEL);
        }
    }
}

/* A plain chain's kernels never read the child lists, so garbage there changes nothing (and
 * the toolkit does not index by them: the review found coriolis.c did). */
static void a_chain_never_reads_its_child_lists(void)
{
    tu_rng r = {82};
    msd_body base;
    msd_link links[MSD_MAX_LINKS];
    const int n = MSD_MAX_LINKS < 5 ? MSD_MAX_LINKS : 5;
    tu_random_model(&r, n, TU_AXES_MIXED, &base, links);
    static msd_model m, bad;
    static msd_work w;
    CHECK_STATUS(msd_model_build(&m, &base, links, n), MSD_OK);
    const double r0[3] = {0, 0, 0}, q0[4] = {1, 0, 0, 0};
    double th[MSD_MAX_LINKS];
    for (int k = 0; k < n; ++k) {
        th[k] = tu_uniform(&r, -1.0, 1.0);
    }
    msd_rates v;
    tu_random_rates(&r, n, 0.3, &v);
    msd_state s, d1, d2;
    CHECK_STATUS(msd_state_set(&m, r0, q0, th, &v, 0.0, &s), MSD_OK);
    bad = m;
    for (int k = 0; k <= n; ++k) {
        bad.child_first[k] = 1000000 + k;
        bad.child_next[k] = -1000000;
    }
    CHECK_STATUS(msd_derivatives(&m, &s, NULL, &w, &d1), MSD_OK);
    CHECK_STATUS(msd_derivatives(&bad, &s, NULL, &w, &d2), MSD_OK);
    CHECK(memcmp(&d1, &d2, sizeof(d1)) == 0);
    static double dm1[MSD_MAX_DOF * MSD_MAX_DOF], dm2[MSD_MAX_DOF * MSD_MAX_DOF];
    CHECK_STATUS(msd_mass_matrix_derivative(&m, &s, 1, dm1), MSD_OK);
    CHECK_STATUS(msd_mass_matrix_derivative(&bad, &s, 1, dm2), MSD_OK);
    CHECK(memcmp(dm1, dm2, sizeof(double) * (size_t)((6 + n) * (6 + n))) == 0);
    static double md1[MSD_MAX_DOF * MSD_MAX_DOF], md2[MSD_MAX_DOF * MSD_MAX_DOF];
    CHECK_STATUS(msd_coriolis_matrix(&m, &s, dm1, md1), MSD_OK);
    CHECK_STATUS(msd_coriolis_matrix(&bad, &s, dm2, md2), MSD_OK);
    CHECK(memcmp(dm1, dm2, sizeof(double) * (size_t)((6 + n) * (6 + n))) == 0);
    CHECK(memcmp(md1, md2, sizeof(double) * (size_t)((6 + n) * (6 + n))) == 0);
}

/* MSD_RATES_AUTO by N and depth: a star or a shallow tree keeps the Cholesky path at any N,
 * a tree of depth MSD_ARTICULATED_FROM_DEPTH with MSD_ARTICULATED_FROM_N links or more takes
 * the articulated one; a chain switches at MSD_ARTICULATED_FROM_N as before. */
static void auto_method_picks_by_links_and_depth(void)
{
    tu_rng r = {81};
    msd_body base;
    msd_link links[MSD_MAX_LINKS];
    int parent[MSD_MAX_LINKS];
    for (int n = 0; n <= MSD_MAX_LINKS; ++n) {
        for (int depth = 1; depth <= n; ++depth) {
            random_tree(&r, n, &base, links, parent);
            for (int k = 1; k <= n; ++k) { /* a branch of the given depth, the rest on the base */
                parent[k - 1] = k <= depth ? k - 1 : 0;
            }
            static msd_model m;
            CHECK_STATUS(msd_model_build_tree(&m, &base, links, parent, n), MSD_OK);
            const msd_rates_method want =
                n >= MSD_ARTICULATED_FROM_N && depth >= MSD_ARTICULATED_FROM_DEPTH
                    ? MSD_RATES_ARTICULATED
                    : MSD_RATES_CHOLESKY;
            CHECK_MSG(m.rates_method == want, "n %d depth %d: method %d", n, depth,
                      (int)m.rates_method);
            CHECK_STATUS(msd_model_set_rates_method(&m, MSD_RATES_CHOLESKY), MSD_OK);
            CHECK_STATUS(msd_model_set_rates_method(&m, MSD_RATES_AUTO), MSD_OK);
            CHECK(m.rates_method == want);
        }
    }
}

int main(void)
{
    RUN(a_chain_given_as_a_tree_is_the_chain_bit_for_bit);
    RUN(bad_topologies_are_refused_and_the_model_untouched);
    RUN(bad_joints_and_bodies_are_refused_and_the_model_untouched);
    RUN(a_tree_is_rebuilt_with_its_parents);
    RUN(every_call_catches_a_changed_topology);
    RUN(auto_method_picks_by_links_and_depth);
    RUN(a_chain_never_reads_its_child_lists);
    return TU_RESULT();
}
