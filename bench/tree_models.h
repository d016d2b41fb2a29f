/* tree_models.h - the tree topologies the benchmarks time and count (msd_vs_mujoco_tree,
 * msd_crossover, msd_ops) and a random tree system on them: each link's body, offset, fixed
 * rotation and axis drawn as models/test_models.h draws a chain's, then the topology (parent
 * bodies), the joint types and the massless gimbal frames set. Benchmark code only. */
#ifndef MSD_BENCH_TREE_MODELS_H
#define MSD_BENCH_TREE_MODELS_H

#include "msd.h"
#include "test_models.h"

#include <string.h>

#define BT_MAX_LINKS MSD_MAX_LINKS

/* A topology: parent[k-1] is the parent body of link k (0 = base), before it; type[k-1] its
 * joint (MSD_JOINT_REVOLUTE or MSD_JOINT_PRISMATIC); massless[k-1] = 1 makes body k a gimbal's
 * inner frame (mass 0, inertia all zero). */
typedef struct bt_tree {
    const char *name;
    int n;
    int parent[BT_MAX_LINKS];
    int type[BT_MAX_LINKS];
    int massless[BT_MAX_LINKS];
} bt_tree;

enum { BT_R = MSD_JOINT_REVOLUTE, BT_P = MSD_JOINT_PRISMATIC };

#if BT_MAX_LINKS >= 15
/* 16 bodies, 3 branches from the base, depths 7, 4 and 4 (13 revolute, 2 prismatic):
 *   arm:   links 1-7, 7 revolute joints in a row;
 *   boom:  links 8-9, a two-stage prismatic boom, carrying a 2-axis gimbal (links 10-11, the
 *          inner frame 10 massless) with an antenna;
 *   array: links 12-15, a 2-joint solar-array drive (12-13) and two hinged panels (14-15). */
static const bt_tree BT_TREE3 = {
    "tree3",
    15,
    {0, 1, 2, 3, 4, 5, 6, 0, 8, 9, 10, 0, 12, 13, 14},
    {BT_R, BT_R, BT_R, BT_R, BT_R, BT_R, BT_R, BT_P, BT_P, BT_R, BT_R, BT_R, BT_R, BT_R, BT_R},
    {0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0}};

/* 16 bodies, the spacecraft of issue 14: a bus with two 2-joint solar-array drives (links 1-2,
 * 3-4), a 2-axis antenna gimbal (5-6, inner frame 5 massless), a two-stage prismatic boom
 * (7-8) and a 7-joint arm (9-15): 5 branches from the base, depths 2, 2, 2, 2, 7. */
static const bt_tree BT_SPACECRAFT = {
    "spacecraft",
    15,
    {0, 1, 0, 3, 0, 5, 0, 7, 0, 9, 10, 11, 12, 13, 14},
    {BT_R, BT_R, BT_R, BT_R, BT_R, BT_R, BT_P, BT_P, BT_R, BT_R, BT_R, BT_R, BT_R, BT_R, BT_R},
    {0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0}};
#endif

/* 7 bodies, 3 branches: a 2-joint array drive (1-2), a prismatic boom (3), a 3-joint arm (4-6). */
static const bt_tree BT_TREE7 = {
    "tree7", 6, {0, 1, 0, 0, 4, 5}, {BT_R, BT_R, BT_P, BT_R, BT_R, BT_R}, {0}};

/* 6 bodies, 2 branches: a 2-joint array drive (1-2) and a 3-joint arm (3-5), all revolute. */
static const bt_tree BT_TREE6 = {"tree6", 5, {0, 1, 0, 3, 4}, {BT_R, BT_R, BT_R, BT_R, BT_R}, {0}};

/* n links in b branches from the base (b divides n), each a chain of n / b revolute joints,
 * numbered branch after branch: b = 1 is the serial chain, b = n the star (depth 1). */
static inline int bt_branches(int n, int b, bt_tree *t)
{
    if (n < 1 || n > BT_MAX_LINKS || b < 1 || n % b != 0) {
        return 0;
    }
    memset(t, 0, sizeof(*t));
    t->name = "branches";
    t->n = n;
    const int len = n / b;
    for (int k = 1; k <= n; ++k) {
        t->parent[k - 1] = (k - 1) % len == 0 ? 0 : k - 1;
        t->type[k - 1] = BT_R;
    }
    return 1;
}

/* Depth of the deepest body (joints from the base). */
static inline int bt_depth(const bt_tree *t)
{
    int depth[BT_MAX_LINKS + 1] = {0}, worst = 0;
    for (int k = 1; k <= t->n; ++k) {
        depth[k] = depth[t->parent[k - 1]] + 1;
        worst = depth[k] > worst ? depth[k] : worst;
    }
    return worst;
}

/* A random model on the topology (bodies, offsets, rotations and axes as tu_random_model),
 * built with msd_model_build_tree, and a random state on it: joint angles in [-3, 3] rad,
 * prismatic displacements in [-0.5, 0.5] m, rates up to rate_scale. */
static inline int bt_random_system(tu_rng *r, const bt_tree *t, int axes, double rate_scale,
                                   msd_model *m, msd_state *s)
{
    msd_body base;
    msd_link links[BT_MAX_LINKS];
    tu_random_model(r, t->n, axes, &base, links);
    for (int k = 0; k < t->n; ++k) {
        links[k].type = (msd_joint_type)t->type[k];
        if (t->massless[k]) {
            memset(&links[k].body, 0, sizeof(links[k].body));
        }
    }
    if (msd_model_build_tree(m, &base, links, t->parent, t->n) != MSD_OK) {
        return 0;
    }
    double pos[3], q[4], theta[BT_MAX_LINKS];
    for (int i = 0; i < 3; ++i) {
        pos[i] = tu_uniform(r, -10.0, 10.0);
    }
    tu_random_quat(r, q);
    for (int k = 0; k < t->n; ++k) {
        theta[k] = t->type[k] == BT_P ? tu_uniform(r, -0.5, 0.5) : tu_uniform(r, -3.0, 3.0);
    }
    msd_rates v;
    tu_random_rates(r, t->n, rate_scale, &v);
    return msd_state_set(m, pos, q, theta, &v, 0.0, s) == MSD_OK;
}

#endif /* MSD_BENCH_TREE_MODELS_H */
