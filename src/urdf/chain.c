/* chain.c - records -> model: link and joint names resolved, the tree ordered from its root,
 * <mimic> checked, the moving (revolute and prismatic) joints as links in parents-first order
 * (msd_urdf.h, LINK ORDER), each joint's msd_link (its child's merged body, origin composed
 * with fixed-joint poses), the massless root and massless subtrees refused, then
 * msd_model_build_tree; errors that only the assembled model shows are reported at the
 * element they come from. */
#include "urdf_internal.h"

#include <string.h>

static int find_link(const msd_urdf_parser *p, const char *name)
{
    for (int i = 0; i < p->n_links; ++i) {
        if (strcmp(p->link[i].name, name) == 0) {
            return i;
        }
    }
    return -1;
}

/* Unique names; every joint's parent and child exist and differ. */
static msd_status resolve_names(msd_urdf_parser *p)
{
    if (p->n_links == 0) {
        return msd_urdf_fail(p, MSD_ERR_MISSING, p->root_done, "no <link> element");
    }
    for (int i = 1; i < p->n_links; ++i) {
        const int first = find_link(p, p->link[i].name);
        if (first != i) {
            return msd_urdf_fail(p, MSD_ERR_PARSE, p->link[i].line,
                                 "link '%s' defined twice (first at line %d)", p->link[i].name,
                                 p->link[first].line);
        }
    }
    for (int i = 0; i < p->n_joints; ++i) {
        msd_urdf_joint_rec *j = &p->joint[i];
        for (int k = 0; k < i; ++k) {
            if (strcmp(p->joint[k].name, j->name) == 0) {
                return msd_urdf_fail(p, MSD_ERR_PARSE, j->line,
                                     "joint '%s' defined twice (first at line %d)", j->name,
                                     p->joint[k].line);
            }
        }
        j->parent_link = find_link(p, j->parent);
        j->child_link = find_link(p, j->child);
        if (j->parent_link < 0 || j->child_link < 0) {
            const int parent = j->parent_link < 0;
            return msd_urdf_fail(p, MSD_ERR_TOPOLOGY, parent ? j->parent_line : j->child_line,
                                 "joint '%s': %s link '%s' does not exist", j->name,
                                 parent ? "parent" : "child", parent ? j->parent : j->child);
        }
        if (j->parent_link == j->child_link) {
            return msd_urdf_fail(p, MSD_ERR_TOPOLOGY, j->line,
                                 "joint '%s': link '%s' is its own parent (a cycle)", j->name,
                                 j->parent);
        }
    }
    return MSD_OK;
}

/* A tree: every link the child of at most one joint, one root, no cycle. order[] lists the
 * links root first, every parent before its children. */
static msd_status order_tree(msd_urdf_parser *p)
{
    for (int i = 0; i < p->n_links; ++i) {
        p->parent_joint[i] = -1;
        p->head[i] = 0; /* here: reached from the root */
    }
    for (int j = 0; j < p->n_joints; ++j) {
        const int c = p->joint[j].child_link;
        if (p->parent_joint[c] >= 0) {
            return msd_urdf_fail(p, MSD_ERR_TOPOLOGY, p->joint[j].line,
                                 "link '%s' is the child of two joints, '%s' and '%s'",
                                 p->link[c].name,
                                 p->joint[p->parent_joint[c]].name, p->joint[j].name);
        }
        p->parent_joint[c] = j;
    }
    int root = -1;
    for (int i = 0; i < p->n_links; ++i) {
        if (p->parent_joint[i] >= 0) {
            continue;
        }
        if (root >= 0) {
            return msd_urdf_fail(p, MSD_ERR_TOPOLOGY, p->link[i].line,
                                 "two root links, '%s' (line %d) and '%s': "
                                 "the links are not connected",
                                 p->link[root].name, p->link[root].line, p->link[i].name);
        }
        root = i;
    }
    if (root < 0) {
        return msd_urdf_fail(p, MSD_ERR_TOPOLOGY, p->joint[0].line,
                             "no root link: the joints form a cycle");
    }
    int count = 1;
    p->order[0] = root;
    p->head[root] = 1;
    for (int i = 0; i < count; ++i) {
        for (int j = 0; j < p->n_joints && count < p->n_links; ++j) {
            const int c = p->joint[j].child_link;
            if (p->joint[j].parent_link == p->order[i] && !p->head[c]) {
                p->head[c] = 1;
                p->order[count++] = c;
            }
        }
    }
    if (count == p->n_links) {
        return MSD_OK;
    }
    /* an unreached link: walking up from it ends on a cycle */
    int l = 0;
    while (l < p->n_links && p->head[l]) {
        ++l;
    }
    for (int k = 0; k < p->n_links; ++k) {
        l = p->joint[p->parent_joint[l]].parent_link;
    }
    const int j = p->parent_joint[l];
    return msd_urdf_fail(p, MSD_ERR_TOPOLOGY, p->joint[j].line,
                         "the joints form a cycle through link '%s'", p->link[l].name);
}

/* <mimic> (msd_urdf.h): ignored on a fixed joint; on a moving one the joint it names must
 * exist and differ, and the joint loads as an independent one, with a warning, or
 * MSD_ERR_UNSUPPORTED with the option mimic_error. */
static msd_status check_mimics(msd_urdf_parser *p)
{
    for (int i = 0; i < p->n_joints; ++i) {
        const msd_urdf_joint_rec *j = &p->joint[i];
        if (j->mimic_line == 0 || j->type == JOINT_FIXED) {
            continue;
        }
        int target = -1;
        for (int k = 0; k < p->n_joints && target < 0; ++k) {
            target = strcmp(p->joint[k].name, j->mimic) == 0 ? k : -1;
        }
        if (target < 0) {
            return msd_urdf_fail(p, MSD_ERR_MISSING, j->mimic_line,
                                 "joint '%s': <mimic> names joint '%s', which does not exist",
                                 j->name, j->mimic);
        }
        if (target == i) {
            return msd_urdf_fail(p, MSD_ERR_PARSE, j->mimic_line, "joint '%s' mimics itself",
                                 j->name);
        }
        if (p->options.mimic_error) {
            return msd_urdf_fail(p, MSD_ERR_UNSUPPORTED, j->mimic_line,
                                 "joint '%s' mimics joint '%s': an error with the option "
                                 "mimic_error", j->name, j->mimic);
        }
        msd_urdf_warn(p, j->mimic_line,
                      "joint '%s' mimics joint '%s': loaded as an independent joint", j->name,
                      j->mimic);
    }
    return MSD_OK;
}

/* The moving joints as links 1..n, parents first (msd_urdf.h, LINK ORDER): repeatedly the
 * first joint of the file not yet taken whose parent body is in place, so that the file's
 * order is kept wherever it already lists parents first. p->body_of[l] is the body index of
 * head link l (0 = the root), p->moving[k-1] the joint of link k, p->parent_body[k-1] its
 * parent body. At most MSD_MAX_LINKS. */
static msd_status order_links(msd_urdf_parser *p, int *n)
{
    for (int i = 0; i < p->n_links; ++i) {
        p->body_of[i] = -1;
    }
    p->body_of[p->order[0]] = 0;
    *n = 0;
    for (int pass = 0; pass < p->n_joints; ++pass) {
        int next = -1;
        for (int j = 0; j < p->n_joints && next < 0; ++j) {
            const msd_urdf_joint_rec *jr = &p->joint[j];
            if (jr->type != JOINT_FIXED && p->body_of[jr->child_link] < 0 &&
                p->body_of[p->head[jr->parent_link]] >= 0) {
                next = j;
            }
        }
        if (next < 0) {
            break; /* every moving joint taken: the links form a tree from the root */
        }
        if (*n == MSD_MAX_LINKS) {
            return msd_urdf_fail(p, MSD_ERR_LINK_COUNT, p->joint[next].line,
                                 "more than %d moving joints (MSD_MAX_LINKS)", MSD_MAX_LINKS);
        }
        p->moving[*n] = next;
        p->parent_body[*n] = p->body_of[p->head[p->joint[next].parent_link]];
        p->body_of[p->joint[next].child_link] = ++*n;
    }
    return MSD_OK;
}

/* Link of moving joint j: its child's body (a zero body when massless); b and q from the
 * joint's origin, composed with the pose of its parent link in its body when that link was
 * merged by a fixed joint; checked alone (a zero body checked as a unit one). */
static msd_status joint_link(msd_urdf_parser *p, int j, msd_link *l)
{
    const msd_urdf_joint_rec *jr = &p->joint[j];
    memset(l, 0, sizeof(*l));
    msd_status s = msd_urdf_group_body(p, jr->child_link, &l->body);
    if (s != MSD_OK) {
        return s;
    }
    const int parent = jr->parent_link;
    if (p->head[parent] == parent) {
        v3_copy(l->b, jr->xyz);
        memcpy(l->q, jr->quat, sizeof(l->q));
    } else {
        msd_mat3 R;
        msd_quat_to_matrix(p->pose_quat[parent], &R);
        m3_mul_v(l->b, &R, jr->xyz);
        for (int k = 0; k < 3; ++k) {
            l->b[k] += p->pose_pos[parent][k];
        }
        q4_mul(l->q, p->pose_quat[parent], jr->quat);
    }
    v3_copy(l->axis, jr->axis);
    l->type = jr->type == JOINT_PRISMATIC ? MSD_JOINT_PRISMATIC : MSD_JOINT_REVOLUTE;
    l->damper_c = jr->damping;
    l->spring_k = jr->spring_k;
    l->spring_theta0 = jr->spring_theta0;
    memcpy(l->joint_name, jr->joint_name, sizeof(l->joint_name));
    msd_link alone = *l;
    if (!(alone.body.mass > 0.0)) {
        memset(&alone.body, 0, sizeof(alone.body));
        alone.body.mass = 1.0;
        alone.body.inertia[0][0] = alone.body.inertia[1][1] = alone.body.inertia[2][2] = 1.0;
    }
    s = msd_model_build(&p->scratch, &p->base, &alone, 1);
    if (s == MSD_ERR_AXIS) {
        return msd_urdf_fail(p, s, jr->axis_line != 0 ? jr->axis_line : jr->line,
                             "joint '%s': zero axis", jr->name);
    }
    if (s != MSD_OK) {
        return msd_urdf_fail(p, s, jr->line, "joint '%s': %s", jr->name, msd_status_str(s));
    }
    return MSD_OK;
}

/* The root's body must have mass: msd's base is free-flying (msd_urdf.h, Mass). */
static msd_status massless_root(msd_urdf_parser *p)
{
    static const char why[] = "msd's base is free-flying (a massless world or base_link is a "
                              "fixed-base convention): give it mass properties, or remove it "
                              "and its joint";
    const int root = p->order[0];
    const int first = msd_urdf_first_inertial(p, root);
    if (first < 0) {
        return msd_urdf_fail(p, MSD_ERR_MISSING, p->link[root].line,
                             "root link '%s' has no <inertial>: %s", p->link[root].name, why);
    }
    return msd_urdf_fail(p, MSD_ERR_MASS, p->link[first].mass_line,
                         "root link '%s' has zero mass: %s", p->link[root].name, why);
}

/* A massless link is accepted where links beyond it carry mass (a gimbal's inner frame); the
 * first link whose subtree has no mass (a finger without <inertial>) is refused, named with
 * its joint. */
static msd_status check_subtree_masses(msd_urdf_parser *p, int n)
{
    double M[MSD_MAX_LINKS + 1];
    int leaf[MSD_MAX_LINKS + 1];
    for (int k = 0; k <= n; ++k) {
        M[k] = 0.0;
        leaf[k] = 1;
    }
    for (int k = n; k >= 1; --k) {
        M[k] += p->links[k - 1].body.mass;
        M[p->parent_body[k - 1]] += M[k];
        leaf[p->parent_body[k - 1]] = 0;
    }
    for (int k = 1; k <= n; ++k) {
        if (M[k] > 0.0) {
            continue;
        }
        const msd_urdf_joint_rec *jr = &p->joint[p->moving[k - 1]];
        const msd_urdf_link_rec *l = &p->link[jr->child_link];
        const int first = msd_urdf_first_inertial(p, jr->child_link);
        if (first < 0) {
            return msd_urdf_fail(p, MSD_ERR_MISSING, l->line,
                                 "link '%s' has no <inertial>%s: joint '%s' would move nothing",
                                 l->name, leaf[k] ? "" : ", nor has any link beyond it",
                                 jr->name);
        }
        return msd_urdf_fail(p, MSD_ERR_MASS, p->link[first].mass_line,
                             "link '%s' has zero mass%s: joint '%s' would move nothing", l->name,
                             leaf[k] ? "" : ", and so has every link beyond it", jr->name);
    }
    return MSD_OK;
}

/* Every body and joint passed alone, the whole model did not (a mass matrix singular through
 * massless frames, sums that overflow): the joint msd_model_diagnose names, else (constants
 * that overflow concern no one body) the joint of the first prefix of the links that fails (a
 * prefix without the mass beyond a massless link is skipped). */
static msd_status whole_model_failed(msd_urdf_parser *p, int n, msd_status s)
{
    int chain = 1;
    for (int k = 1; k <= n; ++k) {
        chain &= p->parent_body[k - 1] == k - 1;
    }
    int k = -1;
    msd_status sk = msd_model_diagnose(&p->base, p->links, p->parent_body, n, &k);
    if (sk == MSD_OK || k < 1 || k > n) {
        for (k = 1; k < n; ++k) {
            sk = msd_model_build_tree(&p->scratch, &p->base, p->links, p->parent_body, k);
            if (sk != MSD_OK && sk != MSD_ERR_MASS) {
                break;
            }
        }
        sk = k < n ? sk : s;
    }
    const msd_urdf_joint_rec *jr = &p->joint[p->moving[k - 1]];
    if (sk == MSD_ERR_SINGULAR) {
        return msd_urdf_fail(p, sk, jr->line,
                             "joint '%s': the mass matrix is singular at zero joint angles "
                             "(joints whose motions coincide through massless frames?)",
                             jr->name);
    }
    return msd_urdf_fail(p, sk, jr->line, "joint '%s': %s: %s", jr->name,
                         chain ? "the chain from the base to this joint"
                               : "the links up to this one",
                         msd_status_str(sk));
}

/* Records -> base, links and their parents -> msd_model_build_tree into *model (untouched on
 * failure); warnings for <mimic> on moving joints. */
msd_status msd_urdf_build_model(msd_urdf_parser *p, msd_model *model)
{
    int n = 0;
    msd_status s = resolve_names(p);
    if (s == MSD_OK) {
        s = order_tree(p);
    }
    if (s == MSD_OK) {
        s = check_mimics(p);
    }
    if (s == MSD_OK) {
        msd_urdf_place_links(p);
        s = order_links(p, &n);
    }
    if (s == MSD_OK) {
        s = msd_urdf_group_body(p, p->order[0], &p->base);
    }
    if (s == MSD_OK && !(p->base.mass > 0.0)) {
        s = massless_root(p);
    }
    for (int k = 0; k < n && s == MSD_OK; ++k) {
        s = joint_link(p, p->moving[k], &p->links[k]);
    }
    if (s == MSD_OK) {
        s = check_subtree_masses(p, n);
    }
    if (s != MSD_OK) {
        return s;
    }
    s = msd_model_build_tree(model, &p->base, p->links, p->parent_body, n);
    if (s == MSD_OK || n == 0) { /* n = 0: not reached, group_body built the base alone */
        return s == MSD_OK ? s : msd_urdf_fail(p, s, p->root_done, "%s", msd_status_str(s));
    }
    return whole_model_failed(p, n, s);
}
