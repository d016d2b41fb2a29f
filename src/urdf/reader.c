/* reader.c - URDF elements -> records: <robot>, <link> with <inertial> (origin, mass,
 * inertia), <joint> with parent, child, origin, axis, dynamics, mimic, into p->link and p->joint as
 * written (msd_urdf.h, WHAT IS READ); unknown elements are skipped whole. Checks that need
 * only one element are made here; the tree and the model are chain.c's. */
#include "urdf_internal.h"

#include <stdio.h>
#include <string.h>

static msd_status start_link(msd_urdf_parser *p)
{
    snprintf(p->context, sizeof(p->context), "link");
    if (p->n_links == MSD_URDF_MAX_ELEMENTS) {
        return msd_urdf_fail(p, MSD_ERR_CAPACITY, p->tag_line,
                             "more than %d <link> elements (MSD_URDF_MAX_ELEMENTS)",
                             MSD_URDF_MAX_ELEMENTS);
    }
    msd_urdf_link_rec *l = &p->link[p->n_links++];
    memset(l, 0, sizeof(*l));
    l->line = p->tag_line;
    msd_status s = msd_urdf_read_name(p, "name", 1, l->name, NULL);
    if (s != MSD_OK) {
        return s;
    }
    snprintf(p->context, sizeof(p->context), "link '%s'", l->name);
    int has_msd_name = 0;
    s = msd_urdf_read_name(p, "msd_name", 0, l->body_name, &has_msd_name);
    if (!has_msd_name) {
        memcpy(l->body_name, l->name, sizeof(l->name));
    }
    return s;
}

static msd_status start_joint(msd_urdf_parser *p)
{
    snprintf(p->context, sizeof(p->context), "joint");
    if (p->n_joints == MSD_URDF_MAX_ELEMENTS) {
        return msd_urdf_fail(p, MSD_ERR_CAPACITY, p->tag_line,
                             "more than %d <joint> elements (MSD_URDF_MAX_ELEMENTS)",
                             MSD_URDF_MAX_ELEMENTS);
    }
    msd_urdf_joint_rec *j = &p->joint[p->n_joints++];
    memset(j, 0, sizeof(*j));
    j->line = p->tag_line;
    j->quat[0] = 1.0;
    j->axis[0] = 1.0;
    j->parent_link = -1;
    j->child_link = -1;
    msd_status s = msd_urdf_read_name(p, "name", 1, j->name, NULL);
    if (s != MSD_OK) {
        return s;
    }
    snprintf(p->context, sizeof(p->context), "joint '%s'", j->name);
    int has_msd_name = 0;
    s = msd_urdf_read_name(p, "msd_name", 0, j->joint_name, &has_msd_name);
    if (s != MSD_OK) {
        return s;
    }
    if (!has_msd_name) {
        memcpy(j->joint_name, j->name, sizeof(j->name));
    }
    const int t = msd_urdf_find_attr(p, "type");
    if (t < 0) {
        return msd_urdf_fail(p, MSD_ERR_MISSING, p->tag_line, "%s: <joint> without type",
                             p->context);
    }
    char type[16];
    if (!msd_urdf_decode_attr(p, t, type, sizeof(type))) {
        type[0] = '\0';
    }
    if (strcmp(type, "revolute") == 0 || strcmp(type, "continuous") == 0) {
        j->type = JOINT_REVOLUTE;
    } else if (strcmp(type, "prismatic") == 0) {
        j->type = JOINT_PRISMATIC;
    } else if (strcmp(type, "fixed") == 0) {
        j->type = JOINT_FIXED;
    } else if (strcmp(type, "floating") == 0 || strcmp(type, "planar") == 0) {
        return msd_urdf_fail(p, MSD_ERR_UNSUPPORTED, p->attr[t].line,
                             "%s: type '%s' not supported yet", p->context, type);
    } else {
        return msd_urdf_fail(p, MSD_ERR_PARSE, p->attr[t].line, "%s: unknown type '%.*s%s'",
                             p->context, QUOTE(p->attr[t].value_len, p->src + p->attr[t].value));
    }
    return MSD_OK;
}

/* <inertia ixx ixy ixz iyy iyz izz [msd_iyx msd_izx msd_izy]/> */
static msd_status read_inertia(msd_urdf_parser *p, msd_urdf_link_rec *l)
{
    static const char keys[6][4] = {"ixx", "ixy", "ixz", "iyy", "iyz", "izz"};
    static const char lower_keys[3][8] = {"msd_iyx", "msd_izx", "msd_izy"};
    static const int rc[6][2] = {{0, 0}, {0, 1}, {0, 2}, {1, 1}, {1, 2}, {2, 2}};
    static const int lower_rc[3][2] = {{1, 0}, {2, 0}, {2, 1}};
    for (int k = 0; k < 6; ++k) {
        double v = 0.0;
        const msd_status s = msd_urdf_read_required(p, keys[k], &v);
        if (s != MSD_OK) {
            return s;
        }
        l->inertia[rc[k][0]][rc[k][1]] = v;
        l->inertia[rc[k][1]][rc[k][0]] = v;
    }
    for (int k = 0; k < 3; ++k) {
        const msd_status s =
            msd_urdf_read_numbers(p, lower_keys[k], 1, &l->inertia[lower_rc[k][0]][lower_rc[k][1]],
                                  NULL);
        if (s != MSD_OK) {
            return s;
        }
    }
    return MSD_OK;
}

/* A child of <inertial>: origin, mass, inertia; anything else is skipped. */
static msd_status inertial_child(msd_urdf_parser *p, int *kind)
{
    msd_urdf_link_rec *l = &p->link[p->n_links - 1];
    msd_status s = MSD_OK;
    *kind = EL_LEAF;
    if (msd_urdf_tag_is(p, "origin")) {
        s = msd_urdf_once(p, &l->origin_line);
        if (s == MSD_OK) {
            s = msd_urdf_read_numbers(p, "xyz", 3, l->com, NULL);
        }
        if (s == MSD_OK) {
            s = msd_urdf_read_numbers(p, "rpy", 3, l->rpy, NULL);
        }
    } else if (msd_urdf_tag_is(p, "mass")) {
        s = msd_urdf_once(p, &l->mass_line);
        if (s == MSD_OK) {
            s = msd_urdf_read_required(p, "value", &l->mass);
        }
        if (s == MSD_OK && l->mass < 0.0) {
            s = msd_urdf_fail(p, MSD_ERR_MASS, msd_urdf_attr_line(p, "value"),
                              "%s: negative mass %g kg", p->context, l->mass);
        }
    } else if (msd_urdf_tag_is(p, "inertia")) {
        s = msd_urdf_once(p, &l->inertia_line);
        if (s == MSD_OK) {
            s = read_inertia(p, l);
        }
    } else {
        *kind = EL_SKIP;
    }
    return s;
}

/* At </inertial>: mass and inertia present; a zero mass has a zero inertia. */
static msd_status end_inertial(msd_urdf_parser *p)
{
    const msd_urdf_link_rec *l = &p->link[p->n_links - 1];
    if (l->mass_line == 0) {
        return msd_urdf_fail(p, MSD_ERR_MISSING, l->inertial_line, "%s: <inertial> without <mass>",
                             p->context);
    }
    if (l->inertia_line == 0) {
        return msd_urdf_fail(p, MSD_ERR_MISSING, l->inertial_line,
                             "%s: <inertial> without <inertia>", p->context);
    }
    if (l->mass == 0.0) {
        for (int i = 0; i < 9; ++i) {
            if (l->inertia[i / 3][i % 3] != 0.0) {
                return msd_urdf_fail(p, MSD_ERR_INERTIA, l->inertia_line,
                                     "%s: zero mass with a non-zero inertia", p->context);
            }
        }
    }
    return MSD_OK;
}

/* <origin xyz rpy msd_quat/> of a joint: msd_quat, when given, must be unit and agree with
 * rpy (when given too); the joint's rotation is msd_quat, else the quaternion of rpy. */
static msd_status read_joint_origin(msd_urdf_parser *p, msd_urdf_joint_rec *j)
{
    int has_rpy = 0, has_quat = 0;
    msd_status s = msd_urdf_read_numbers(p, "xyz", 3, j->xyz, NULL);
    if (s == MSD_OK) {
        s = msd_urdf_read_numbers(p, "rpy", 3, j->rpy, &has_rpy);
    }
    if (s == MSD_OK) {
        s = msd_urdf_read_numbers(p, "msd_quat", 4, j->quat, &has_quat);
    }
    if (s != MSD_OK) {
        return s;
    }
    j->has_quat = has_quat;
    if (!has_quat) {
        msd_urdf_quat_from_rpy(j->rpy, j->quat);
        return MSD_OK;
    }
    const int line = msd_urdf_attr_line(p, "msd_quat");
    const double n = q4_norm(j->quat);
    if (!(fabs(n - 1.0) <= QUAT_UNIT_TOL)) {
        return msd_urdf_fail(p, MSD_ERR_QUATERNION, line,
                             "%s: msd_quat is not a unit quaternion (norm %g)", p->context, n);
    }
    if (has_rpy) {
        /* |q1 - q2| (sign chosen) is the rotation angle between them over 2, to rounding */
        double q_rpy[4], d_minus = 0.0, d_plus = 0.0;
        msd_urdf_quat_from_rpy(j->rpy, q_rpy);
        for (int i = 0; i < 4; ++i) {
            const double qi = j->quat[i] / n;
            d_minus += (qi - q_rpy[i]) * (qi - q_rpy[i]);
            d_plus += (qi + q_rpy[i]) * (qi + q_rpy[i]);
        }
        const double angle = 2.0 * sqrt(fmin(d_minus, d_plus));
        if (!(angle <= QUAT_RPY_TOL)) {
            return msd_urdf_fail(p, MSD_ERR_PARSE, line,
                                 "%s: msd_quat and rpy differ by %.3g rad "
                                 "(edit one, delete the other)", p->context, angle);
        }
    }
    return MSD_OK;
}

/* A child of <joint>: parent, child, origin, axis, dynamics, mimic (the joint it names, for
 * chain.c); anything else (limit, safety_controller, calibration, ...) is skipped. */
static msd_status joint_child(msd_urdf_parser *p, int *kind)
{
    msd_urdf_joint_rec *j = &p->joint[p->n_joints - 1];
    msd_status s = MSD_OK;
    *kind = EL_LEAF;
    if (msd_urdf_tag_is(p, "parent") || msd_urdf_tag_is(p, "child")) {
        const int parent = msd_urdf_tag_is(p, "parent");
        s = msd_urdf_once(p, parent ? &j->parent_line : &j->child_line);
        if (s == MSD_OK) {
            s = msd_urdf_read_name(p, "link", 1, parent ? j->parent : j->child, NULL);
        }
    } else if (msd_urdf_tag_is(p, "origin")) {
        s = msd_urdf_once(p, &j->origin_line);
        if (s == MSD_OK) {
            s = read_joint_origin(p, j);
        }
    } else if (msd_urdf_tag_is(p, "axis")) {
        s = msd_urdf_once(p, &j->axis_line);
        if (s == MSD_OK) {
            s = msd_urdf_read_numbers(p, "xyz", 3, j->axis, NULL);
        }
    } else if (msd_urdf_tag_is(p, "dynamics")) {
        s = msd_urdf_once(p, &j->dynamics_line);
        if (s == MSD_OK) {
            s = msd_urdf_read_numbers(p, "damping", 1, &j->damping, NULL);
        }
        if (s == MSD_OK && j->damping < 0.0) {
            s = msd_urdf_fail(p, MSD_ERR_PARSE, msd_urdf_attr_line(p, "damping"),
                              "%s: negative damping %g %s (a joint damper dissipates energy)",
                              p->context, j->damping,
                              j->type == JOINT_PRISMATIC ? "N s/m" : "N m s/rad");
        }
        if (s == MSD_OK) {
            s = msd_urdf_read_numbers(p, "msd_spring_k", 1, &j->spring_k, NULL);
        }
        if (s == MSD_OK) {
            s = msd_urdf_read_numbers(p, "msd_spring_theta0", 1, &j->spring_theta0, NULL);
        }
    } else if (msd_urdf_tag_is(p, "mimic")) {
        s = msd_urdf_once(p, &j->mimic_line);
        if (s == MSD_OK) {
            s = msd_urdf_read_name(p, "joint", 1, j->mimic, NULL);
        }
    } else {
        *kind = EL_SKIP;
    }
    return s;
}

static msd_status end_joint(msd_urdf_parser *p)
{
    const msd_urdf_joint_rec *j = &p->joint[p->n_joints - 1];
    if (j->parent_line == 0 || j->child_line == 0) {
        return msd_urdf_fail(p, MSD_ERR_MISSING, j->line, "%s: no <%s>", p->context,
                             j->parent_line == 0 ? "parent" : "child");
    }
    return MSD_OK;
}

/* The checks made when an element of this kind, opened at `line`, closes. */
static msd_status close_kind(msd_urdf_parser *p, int kind, int line)
{
    if (kind == EL_INERTIAL) {
        return end_inertial(p);
    }
    if (kind == EL_JOINT) {
        return end_joint(p);
    }
    if (kind == EL_ROBOT) {
        p->root_done = line; /* > 0: the line of <robot>, for errors of the whole model */
    }
    return MSD_OK;
}

/* An opening tag: what it is depends on its parent; unknown elements are skipped whole. */
static msd_status open_element(msd_urdf_parser *p)
{
    if (p->depth == MSD_URDF_MAX_DEPTH) {
        return msd_urdf_fail(p, MSD_ERR_CAPACITY, p->tag_line,
                             "elements nested deeper than %d (MSD_URDF_MAX_DEPTH)",
                             MSD_URDF_MAX_DEPTH);
    }
    const int parent = p->depth > 0 ? p->open[p->depth - 1].kind : EL_NONE;
    int kind = EL_SKIP;
    msd_status s = MSD_OK;
    if (parent == EL_NONE) {
        if (p->root_done) {
            return msd_urdf_fail(p, MSD_ERR_PARSE, p->tag_line, "<%.*s%s> after the root element",
                                 QUOTE(p->tag_name_len, p->src + p->tag_name));
        }
        if (!msd_urdf_tag_is(p, "robot")) {
            return msd_urdf_fail(p, MSD_ERR_PARSE, p->tag_line,
                                 "the root element is <%.*s%s>, not <robot>",
                                 QUOTE(p->tag_name_len, p->src + p->tag_name));
        }
        kind = EL_ROBOT;
    } else if (parent == EL_ROBOT && msd_urdf_tag_is(p, "link")) {
        kind = EL_LINK;
        s = start_link(p);
    } else if (parent == EL_ROBOT && msd_urdf_tag_is(p, "joint")) {
        kind = EL_JOINT;
        s = start_joint(p);
    } else if (parent == EL_LINK && msd_urdf_tag_is(p, "inertial")) {
        kind = EL_INERTIAL;
        s = msd_urdf_once(p, &p->link[p->n_links - 1].inertial_line);
    } else if (parent == EL_INERTIAL) {
        s = inertial_child(p, &kind);
    } else if (parent == EL_JOINT) {
        s = joint_child(p, &kind);
    }
    if (s != MSD_OK) {
        return s;
    }
    if (p->tag_empty) {
        return close_kind(p, kind, p->tag_line);
    }
    msd_urdf_open_rec *o = &p->open[p->depth++];
    o->name = p->tag_name;
    o->name_len = p->tag_name_len;
    o->kind = kind;
    o->line = p->tag_line;
    return MSD_OK;
}

static msd_status close_element(msd_urdf_parser *p)
{
    if (p->depth == 0) {
        return msd_urdf_fail(p, MSD_ERR_PARSE, p->tag_line, "</%.*s%s> closes nothing",
                             QUOTE(p->tag_name_len, p->src + p->tag_name));
    }
    const msd_urdf_open_rec *o = &p->open[p->depth - 1];
    if (o->name_len != p->tag_name_len ||
        memcmp(p->src + o->name, p->src + p->tag_name, o->name_len) != 0) {
        return msd_urdf_fail(p, MSD_ERR_PARSE, p->tag_line, "</%.*s%s> closes <%.*s%s> (line %d)",
                             QUOTE(p->tag_name_len, p->src + p->tag_name),
                             QUOTE(o->name_len, p->src + o->name), o->line);
    }
    --p->depth;
    return close_kind(p, o->kind, o->line);
}

/* The whole document into link and joint records. */
msd_status msd_urdf_parse_document(msd_urdf_parser *p)
{
    msd_urdf_xml_start(p);
    int token = TOKEN_OPEN;
    for (size_t guard = 0; guard <= p->len && token != TOKEN_END; ++guard) {
        msd_status s = msd_urdf_next_token(p, &token);
        if (s == MSD_OK && token == TOKEN_OPEN) {
            s = open_element(p);
        } else if (s == MSD_OK && token == TOKEN_CLOSE) {
            s = close_element(p);
        }
        if (s != MSD_OK) {
            return s;
        }
    }
    if (p->depth > 0) {
        const msd_urdf_open_rec *o = &p->open[p->depth - 1];
        return msd_urdf_fail(p, MSD_ERR_PARSE, p->line,
                             "the input ends before </%.*s%s> (opened at line %d)",
                             QUOTE(o->name_len, p->src + o->name), o->line);
    }
    if (token != TOKEN_END || !p->root_done) {
        return msd_urdf_fail(p, MSD_ERR_PARSE, p->line, "no <robot> element");
    }
    return MSD_OK;
}
