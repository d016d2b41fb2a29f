/* merge.c - fixed-joint merging (msd_urdf.h, WHAT IS READ: fixed): links joined by fixed
 * joints form one rigid body in the frame of its first link (its head); each link's pose in
 * that frame is composed along the fixed joints, and the body's mass properties are the exact
 * sum of its links' (total mass, combined centre of mass, parallel-axis inertia). */
#include "urdf_internal.h"

#include <string.h>

/* Links joined by fixed joints form one body; its frame is that of its first link, the head.
 * For every link: its head, and its pose in the head's frame (origin and head <- link). */
void msd_urdf_place_links(msd_urdf_parser *p)
{
    for (int i = 0; i < p->n_links; ++i) {
        const int l = p->order[i];
        const int j = p->parent_joint[l];
        double *pos = p->pose_pos[l], *q = p->pose_quat[l];
        if (j < 0 || p->joint[j].type != JOINT_FIXED) {
            p->head[l] = l;
            v3_zero(pos);
            q[0] = 1.0;
            q[1] = q[2] = q[3] = 0.0;
            continue;
        }
        const msd_urdf_joint_rec *jr = &p->joint[j];
        const int parent = jr->parent_link;
        msd_mat3 R;
        msd_quat_to_matrix(p->pose_quat[parent], &R);
        m3_mul_v(pos, &R, jr->xyz);
        for (int k = 0; k < 3; ++k) {
            pos[k] += p->pose_pos[parent][k];
        }
        q4_mul(q, p->pose_quat[parent], jr->quat);
        q4_normalise(q, q);
        p->head[l] = p->head[parent];
    }
}
/* Link l alone, in its own frame: com and R I R^T (R of the inertial rpy). */
static void link_body(const msd_urdf_parser *p, int l, msd_body *b)
{
    const msd_urdf_link_rec *r = &p->link[l];
    memset(b, 0, sizeof(*b));
    b->mass = r->mass;
    v3_copy(b->com, r->com);
    if (r->rpy[0] == 0.0 && r->rpy[1] == 0.0 && r->rpy[2] == 0.0) {
        memcpy(b->inertia, r->inertia, sizeof(b->inertia));
    } else {
        double q[4];
        msd_mat3 R;
        msd_urdf_quat_from_rpy(r->rpy, q);
        msd_quat_to_matrix(q, &R);
        msd_urdf_rotate_inertia(&R, r->inertia, b->inertia);
    }
}

/* The checks of msd_model_build on one body; errors reported at the link's <inertia>. */
static msd_status check_body(msd_urdf_parser *p, const msd_body *b, int l, const char *what)
{
    const msd_status s = msd_model_build(&p->scratch, b, NULL, 0);
    if (s == MSD_OK) {
        return s;
    }
    const msd_urdf_link_rec *r = &p->link[l];
    if (s == MSD_ERR_INERTIA) {
        return msd_urdf_fail(p, s, r->inertia_line,
                             "link '%s': %s is not physical (not positive definite, or breaks the "
                             "triangle inequality)", r->name, what);
    }
    return msd_urdf_fail(p, s, r->inertia_line, "link '%s': %s: %s", r->name, what,
                         msd_status_str(s));
}

/* Link l's com and inertia in the frame of its head. */
static void body_in_head(const msd_urdf_parser *p, int l, const msd_body *b, double c[3],
                         double I[3][3])
{
    msd_mat3 R;
    msd_quat_to_matrix(p->pose_quat[l], &R);
    m3_mul_v(c, &R, b->com);
    for (int k = 0; k < 3; ++k) {
        c[k] += p->pose_pos[l][k];
    }
    msd_urdf_rotate_inertia(&R, b->inertia, I);
}

/* The merged body of head h from its links' total mass and first moment sum m_i c_i: com
 * c = sum m_i c_i / m, inertia sum (I_i + m_i (|d_i|^2 1 - d_i d_i^T)), d_i = c_i - c
 * (parallel-axis theorem), in h's frame. */
static void merged_body(const msd_urdf_parser *p, int h, double mass, const double moment[3],
                        msd_body *out)
{
    msd_body b;
    double c[3], I[3][3];
    memset(out, 0, sizeof(*out));
    out->mass = mass;
    for (int k = 0; k < 3; ++k) {
        out->com[k] = moment[k] / mass;
    }
    for (int i = 0; i < p->n_links; ++i) {
        const int l = p->order[i];
        if (p->head[l] != h || p->link[l].inertial_line == 0) {
            continue;
        }
        link_body(p, l, &b);
        body_in_head(p, l, &b, c, I);
        const double d[3] = {c[0] - out->com[0], c[1] - out->com[1], c[2] - out->com[2]};
        const double dd = v3_dot(d, d);
        for (int r = 0; r < 3; ++r) {
            for (int k = 0; k < 3; ++k) {
                out->inertia[r][k] += I[r][k] + b.mass * ((r == k ? dd : 0.0) - d[r] * d[k]);
            }
        }
    }
}

/* The first link of head h's body (in p->order) with an <inertial>, -1 if none. */
int msd_urdf_first_inertial(const msd_urdf_parser *p, int h)
{
    for (int i = 0; i < p->n_links; ++i) {
        const int l = p->order[i];
        if (p->head[l] == h && p->link[l].inertial_line != 0) {
            return l;
        }
    }
    return -1;
}

/* The rigid body of head h and every link fixed to it, in h's frame: total mass, combined
 * centre of mass and inertia about it (merged_body). A body of one link is that link's,
 * exactly. Only the merged body is checked: a point mass or a small body on a fixed sensor
 * frame is fine when the body it is merged into is physical. A massless body (no <inertial>,
 * or masses 0) is a zero body: mass and inertia 0, com 0 or its one link's com; chain.c
 * accepts it beyond the root where links beyond it carry mass. */
msd_status msd_urdf_group_body(msd_urdf_parser *p, int h, msd_body *out)
{
    int count = 0;
    double mass = 0.0, moment[3] = {0.0, 0.0, 0.0};
    msd_body b;
    double c[3], I[3][3];
    for (int i = 0; i < p->n_links; ++i) {
        const int l = p->order[i];
        if (p->head[l] != h || p->link[l].inertial_line == 0) {
            continue;
        }
        ++count;
        link_body(p, l, &b);
        body_in_head(p, l, &b, c, I);
        mass += b.mass;
        v3_add_scaled(moment, b.mass, c);
    }
    const int first = msd_urdf_first_inertial(p, h);
    if (count == 1 && first == h) {
        link_body(p, h, out);
    } else if (mass > 0.0) {
        merged_body(p, h, mass, moment, out);
    } else {
        memset(out, 0, sizeof(*out)); /* massless: a zero body */
    }
    memcpy(out->name, p->link[h].body_name, sizeof(out->name));
    if (!(out->mass > 0.0)) {
        return MSD_OK;
    }
    return check_body(p, out, p->link[h].inertial_line != 0 ? h : first,
                      count == 1 ? "inertia" : "the inertia of the merged body");
}
