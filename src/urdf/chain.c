/* chain.c - records -> model: link and joint names resolved, the tree ordered from its root,
 * the moving (revolute) joints taken as one serial chain, each joint's msd_link (its child's
 * merged body, origin composed with fixed-joint poses), then msd_model_build; errors that
 * only the assembled model shows are reported at the element they come from. */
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

/* The moving joints in chain order: every body carries at most one; at most MSD_MAX_LINKS. */
static msd_status chain_joints(msd_urdf_parser *p, int chain[MSD_MAX_LINKS], int *n)
{
    for (int i = 0; i < p->n_links; ++i) {
        p->out_joint[i] = -1;
    }
    for (int j = 0; j < p->n_joints; ++j) {
        if (p->joint[j].type != JOINT_REVOLUTE) {
            continue;
        }
        const int g = p->head[p->joint[j].parent_link];
        if (p->out_joint[g] >= 0) {
            return msd_urdf_fail(p, MSD_ERR_TOPOLOGY, p->joint[j].line,
                                 "serial chains only: the body of link '%s' "
                                 "carries joints '%s' and '%s'",
                                 p->link[g].name, p->joint[p->out_joint[g]].name, p->joint[j].name);
        }
        p->out_joint[g] = j;
    }
    *n = 0;
    int body = p->order[0];
    for (int k = 0; k < p->n_links; ++k) {
        const int j = p->out_joint[body];
        if (j < 0) {
            break;
        }
        if (*n == MSD_MAX_LINKS) {
            return msd_urdf_fail(p, MSD_ERR_LINK_COUNT, p->joint[j].line,
                                 "more than %d moving joints (MSD_MAX_LINKS)", MSD_MAX_LINKS);
        }
        chain[(*n)++] = j;
        body = p->joint[j].child_link;
    }
    return MSD_OK;
}

/* Link of moving joint j: its child's body; b and q from the joint's origin, composed with
 * the pose of its parent link in its body when that link was merged by a fixed joint. */
static msd_status chain_link(msd_urdf_parser *p, int j, msd_link *l)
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
    l->damper_c = jr->damping;
    l->spring_k = jr->spring_k;
    l->spring_theta0 = jr->spring_theta0;
    memcpy(l->joint_name, jr->joint_name, sizeof(l->joint_name));
    s = msd_model_build(&p->scratch, &p->base, l, 1);
    if (s == MSD_ERR_AXIS) {
        return msd_urdf_fail(p, s, jr->axis_line != 0 ? jr->axis_line : jr->line,
                             "joint '%s': zero axis", jr->name);
    }
    if (s != MSD_OK) {
        return msd_urdf_fail(p, s, jr->line, "joint '%s': %s", jr->name, msd_status_str(s));
    }
    return MSD_OK;
}

/* Records -> base, links -> msd_model_build into *model (untouched on failure). */
msd_status msd_urdf_build_model(msd_urdf_parser *p, msd_model *model)
{
    int chain[MSD_MAX_LINKS], n = 0;
    msd_status s = resolve_names(p);
    if (s == MSD_OK) {
        s = order_tree(p);
    }
    if (s == MSD_OK) {
        msd_urdf_place_links(p);
        s = chain_joints(p, chain, &n);
    }
    if (s == MSD_OK) {
        s = msd_urdf_group_body(p, p->order[0], &p->base);
    }
    for (int k = 0; k < n && s == MSD_OK; ++k) {
        s = chain_link(p, chain[k], &p->links[k]);
    }
    if (s != MSD_OK) {
        return s;
    }
    s = msd_model_build(model, &p->base, p->links, n);
    if (s == MSD_OK) {
        return MSD_OK;
    }
    /* every body and joint passed alone, the whole chain did not (sums that overflow): name
     * the first joint at which the chain from the base fails */
    if (n == 0) { /* not reached: group_body built the base alone */
        return msd_urdf_fail(p, s, p->root_done, "%s", msd_status_str(s));
    }
    int k = 1;
    msd_status sk = s;
    for (; k < n; ++k) {
        sk = msd_model_build(&p->scratch, &p->base, p->links, k);
        if (sk != MSD_OK) {
            break;
        }
    }
    sk = k < n ? sk : s;
    const msd_urdf_joint_rec *jr = &p->joint[chain[k - 1]];
    return msd_urdf_fail(p, sk, jr->line, "joint '%s': the chain from the base to this joint: %s",
                         jr->name, msd_status_str(sk));
}
