/* writer.c - msd_model -> URDF text (msd_urdf_write_string, msd_urdf_write_file): every field
 * at %.17g with '.' whatever the locale, the msd_* extensions (msd_quat, springs, lower
 * inertia triangle, msd_name), rotations and axes chosen so that msd_model_build maps them
 * back to the model's bits; the joints in the model's order with their parent bodies and
 * types (the reader's link order is then the model's); files through src/out_file.c (never a
 * partial file). */
#include "urdf_internal.h"
#include "out_file.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

_Static_assert(MSD_URDF_PATH_MAX == MSD_OUT_PATH_MAX,
               "msd_urdf.h and out_file.h disagree on paths");

/* Where the text goes: a buffer known to be large enough, a file, or nowhere (counting). */
typedef struct sink {
    char *buf;
    FILE *file;
    size_t len;     /* bytes produced so far */
    int failed;     /* a file write failed */
    char dp[8];     /* the locale's decimal point */
} sink;

static void put(sink *s, const char *t, size_t n)
{
    if (s->file != NULL) {
        if (!s->failed && n > 0 && fwrite(t, 1, n, s->file) != n) {
            s->failed = 1;
        }
    } else if (s->buf != NULL) {
        memcpy(s->buf + s->len, t, n);
    }
    s->len += n;
}

static void put_str(sink *s, const char *t)
{
    put(s, t, strlen(t));
}

/* %.17g (round-trips every double), with '.' whatever the locale. */
static void put_number(sink *s, double v)
{
    char t[48], out[48];
    const int n = snprintf(t, sizeof(t), "%.17g", v);
    const size_t dl = strlen(s->dp);
    size_t k = 0;
    for (size_t i = 0; n > 0 && i < sizeof(t) && t[i] != '\0' && k < sizeof(out);) {
        if (strncmp(t + i, s->dp, dl) == 0) {
            out[k++] = '.';
            i += dl;
        } else {
            out[k++] = t[i++];
        }
    }
    put(s, out, k);
}

static void put_numbers(sink *s, const double *v, int count)
{
    for (int i = 0; i < count; ++i) {
        if (i > 0) {
            put_str(s, " ");
        }
        put_number(s, v[i]);
    }
}

/* An attribute value: & < > " ' and control bytes as references. */
static void put_escaped(sink *s, const char *t, size_t n)
{
    for (size_t i = 0; i < n; ++i) {
        const unsigned char c = (unsigned char)t[i];
        char ref[8];
        switch (c) {
        case '&': put_str(s, "&amp;"); break;
        case '<': put_str(s, "&lt;"); break;
        case '>': put_str(s, "&gt;"); break;
        case '"': put_str(s, "&quot;"); break;
        case '\'': put_str(s, "&apos;"); break;
        default:
            if (c < 0x20) {
                const int w = snprintf(ref, sizeof(ref), "&#%u;", (unsigned)c);
                put(s, ref, w > 0 ? (size_t)w : 0);
            } else {
                put(s, t + i, 1);
            }
        }
    }
}

/* Name of body k (0 = base) or of joint k (1..n). */
static const char *model_name(const msd_model *m, int joint, int k)
{
    if (joint) {
        return m->link[k - 1].joint_name;
    }
    return k == 0 ? m->base.name : m->link[k - 1].body.name;
}

static size_t name_len(const char *s)
{
    size_t n = 0;
    while (n < MSD_NAME_MAX && s[n] != '\0') {
        ++n;
    }
    return n;
}

static int same_name(const char *a, const char *b)
{
    const size_t na = name_len(a);
    return na == name_len(b) && memcmp(a, b, na) == 0;
}

/* The model's own name is the URDF name when it is non-empty, unique among its kind and not
 * in the "_msd_" space of generated names. */
static int name_usable(const msd_model *m, int joint, int k)
{
    const char *a = model_name(m, joint, k);
    const size_t n = name_len(a);
    if (n == 0 || (n >= 5 && memcmp(a, "_msd_", 5) == 0)) {
        return 0;
    }
    for (int i = joint ? 1 : 0; i <= m->n; ++i) {
        if (i != k && same_name(a, model_name(m, joint, i))) {
            return 0;
        }
    }
    return 1;
}

/* The URDF name of body or joint k into out; 1 when it is the model's own name. Otherwise
 * "base", "link<k>" or "joint<k>", or "_msd_link<k>" / "_msd_joint<k>" when that is taken. */
static int urdf_name(const msd_model *m, int joint, int k, char out[MSD_NAME_MAX])
{
    if (name_usable(m, joint, k)) {
        memcpy(out, model_name(m, joint, k), MSD_NAME_MAX);
        out[MSD_NAME_MAX - 1] = '\0';
        return 1;
    }
    const char *kind = joint ? "joint" : "link";
    int w = k == 0 && !joint ? snprintf(out, MSD_NAME_MAX, "base")
                             : snprintf(out, MSD_NAME_MAX, "%s%d", kind, k);
    for (int i = joint ? 1 : 0; i <= m->n; ++i) {
        if (name_usable(m, joint, i) && same_name(out, model_name(m, joint, i))) {
            w = snprintf(out, MSD_NAME_MAX, "_msd_%s%d", kind, k);
            break;
        }
    }
    (void)w;
    return 0;
}

/* name="..." and, when the model's name could not be used, msd_name="<model's name>". */
static void put_names(sink *s, const msd_model *m, int joint, int k)
{
    char name[MSD_NAME_MAX];
    const int own = urdf_name(m, joint, k, name);
    put_str(s, " name=\"");
    put_escaped(s, name, name_len(name));
    put_str(s, "\"");
    if (!own) {
        const char *real = model_name(m, joint, k);
        put_str(s, " msd_name=\"");
        put_escaped(s, real, name_len(real));
        put_str(s, "\"");
    }
}

static void put_link(sink *s, const msd_model *m, int k)
{
    const msd_body *b = k == 0 ? &m->base : &m->link[k - 1].body;
    const double(*I)[3] = b->inertia;
    put_str(s, "  <link");
    put_names(s, m, 0, k);
    put_str(s, ">\n    <inertial>\n      <origin xyz=\"");
    put_numbers(s, b->com, 3);
    put_str(s, "\" rpy=\"0 0 0\"/>\n      <mass value=\"");
    put_number(s, b->mass);
    put_str(s, "\"/>\n      <inertia ixx=\"");
    put_number(s, I[0][0]);
    put_str(s, "\" ixy=\"");
    put_number(s, I[0][1]);
    put_str(s, "\" ixz=\"");
    put_number(s, I[0][2]);
    put_str(s, "\" iyy=\"");
    put_number(s, I[1][1]);
    put_str(s, "\" iyz=\"");
    put_number(s, I[1][2]);
    put_str(s, "\" izz=\"");
    put_number(s, I[2][2]);
    put_str(s, "\"");
    /* the lower triangle only when it differs from the upper in some bit */
    static const int lower[3][2] = {{1, 0}, {2, 0}, {2, 1}};
    static const char lower_keys[3][16] = {" msd_iyx=\"", " msd_izx=\"", " msd_izy=\""};
    for (int i = 0; i < 3; ++i) {
        const int r = lower[i][0], c = lower[i][1];
        if (memcmp(&I[r][c], &I[c][r], sizeof(double)) != 0) {
            put_str(s, lower_keys[i]);
            put_number(s, I[r][c]);
            put_str(s, "\"");
        }
    }
    put_str(s, "/>\n    </inertial>\n  </link>\n");
}

static void put_joint(sink *s, const msd_model *m, int k, const double q[4],
                      const double axis[3])
{
    const msd_link *l = &m->link[k - 1];
    char name[MSD_NAME_MAX];
    double rpy[3];
    msd_urdf_rpy_from_quat(l->q, rpy);
    const int prismatic = l->type == MSD_JOINT_PRISMATIC;
    put_str(s, "  <joint");
    put_names(s, m, 1, k);
    put_str(s, prismatic ? " type=\"prismatic\">\n    <parent link=\""
                         : " type=\"continuous\">\n    <parent link=\"");
    urdf_name(m, 0, m->parent[k], name);
    put_escaped(s, name, name_len(name));
    put_str(s, "\"/>\n    <child link=\"");
    urdf_name(m, 0, k, name);
    put_escaped(s, name, name_len(name));
    put_str(s, "\"/>\n    <origin xyz=\"");
    put_numbers(s, l->b, 3);
    put_str(s, "\" rpy=\"");
    put_numbers(s, rpy, 3);
    put_str(s, "\" msd_quat=\"");
    put_numbers(s, q, 4);
    put_str(s, "\"/>\n    <axis xyz=\"");
    put_numbers(s, axis, 3);
    if (prismatic) { /* URDF requires a limit; msd joints have none (the reader ignores it) */
        put_str(s, "\"/>\n    <limit lower=\"-1e9\" upper=\"1e9\" effort=\"1e9\" "
                   "velocity=\"1e9");
    }
    put_str(s, "\"/>\n    <dynamics damping=\"");
    put_number(s, l->damper_c);
    put_str(s, "\" msd_spring_k=\"");
    put_number(s, l->spring_k);
    put_str(s, "\" msd_spring_theta0=\"");
    put_number(s, l->spring_theta0);
    put_str(s, "\"/>\n  </joint>\n");
}

/* The q and axis to write for every link (exact_inputs). */
typedef struct exact_rotations {
    double q[MSD_MAX_LINKS][4];
    double axis[MSD_MAX_LINKS][3];
} exact_rotations;

static void put_urdf(sink *s, const msd_model *m, const char *robot, const exact_rotations *x)
{
    put_str(s, "<?xml version=\"1.0\"?>\n"
               "<!-- Written by msd: a free-flying base and a tree of revolute and prismatic\n"
               "     joints, each joint before its child link, parents first.\n"
               "     msd_* attributes are msd extensions that other tools ignore: msd_quat is\n"
               "     the exact joint rotation (w x y z), used instead of rpy; msd_spring_k and\n"
               "     msd_spring_theta0 are a joint spring; msd_name is the name msd keeps. -->\n"
               "<robot name=\"");
    put_escaped(s, robot, strlen(robot));
    put_str(s, "\">\n");
    put_link(s, m, 0);
    for (int k = 1; k <= m->n; ++k) {
        put_joint(s, m, k, x->q[k - 1], x->axis[k - 1]);
        put_link(s, m, k);
    }
    put_str(s, "</robot>\n");
}

static double nudged(double v, int ulps)
{
    for (int i = 0; i < abs(ulps); ++i) {
        v = nextafter(v, ulps > 0 ? HUGE_VAL : -HUGE_VAL);
    }
    return v;
}

/* Values x (count of them, inside *l) that msd_model_build maps exactly to target: the target
 * itself, else the nearest with each component changed by -1, +1, -2, +2 units in the last
 * place (at most 5^count builds). 0 and x = target when there is none. */
static int exact_input(const msd_model *m, msd_model *scratch, msd_link *l, double *x,
                       const double *target, int count, int is_quat)
{
    static const int steps[5] = {0, -1, 1, -2, 2};
    int combos = 1;
    for (int i = 0; i < count; ++i) {
        combos *= 5;
    }
    for (int c = 0; c < combos; ++c) {
        int code = c;
        for (int i = 0; i < count; ++i) {
            x[i] = nudged(target[i], steps[code % 5]);
            code /= 5;
        }
        if (msd_model_build(scratch, &m->base, l, 1) == MSD_OK) {
            const double *got = is_quat ? scratch->link[0].q : scratch->link[0].axis;
            if (memcmp(got, target, (size_t)count * sizeof(double)) == 0) {
                return 1;
            }
        }
    }
    memcpy(x, target, (size_t)count * sizeof(double));
    return 0;
}

/* For every link, the q and axis to write: msd_model_build normalises them, and normalising
 * a normalised vector may change its last bit, so the stored values are not always their
 * own preimage; exact_input finds one, with the link alone on the base (a zero body, which
 * cannot be built alone, replaced by a unit one: the normalisation does not depend on it). */
static void exact_inputs(const msd_model *m, exact_rotations *x)
{
    msd_model scratch;
    for (int k = 0; k < m->n; ++k) {
        msd_link l = m->link[k];
        if (!(l.body.mass > 0.0)) {
            memset(&l.body, 0, sizeof(l.body));
            l.body.mass = 1.0;
            l.body.inertia[0][0] = l.body.inertia[1][1] = l.body.inertia[2][2] = 1.0;
        }
        exact_input(m, &scratch, &l, l.q, m->link[k].q, 4, 1);
        exact_input(m, &scratch, &l, l.axis, m->link[k].axis, 3, 0);
        memcpy(x->q[k], l.q, sizeof(l.q));
        memcpy(x->axis[k], l.axis, sizeof(l.axis));
    }
}

/* A model the reader would refuse (a negative damping) is not written. */
static msd_status urdf_can_hold(const msd_model *m)
{
    for (int k = 0; k < m->n; ++k) {
        if (m->link[k].damper_c < 0.0) {
            return MSD_ERR_UNSUPPORTED;
        }
    }
    return MSD_OK;
}

/* A valid model that URDF can hold. */
static msd_status check_writable(const msd_model *m)
{
    const msd_status st = msd_check_model(m);
    return st == MSD_OK ? urdf_can_hold(m) : st;
}

msd_status msd_urdf_write_string(const msd_model *model, const char *robot_name, char *buf,
                                 size_t size, size_t *written)
{
    if (model == NULL || (buf == NULL && size > 0)) {
        return MSD_ERR_NULL;
    }
    const msd_status st = check_writable(model);
    if (st != MSD_OK) {
        return st;
    }
    const char *robot = robot_name != NULL ? robot_name : "msd";
    if (msd_overlaps(buf, size, model, sizeof(*model)) ||
        msd_overlaps(buf, size, robot, strlen(robot) + 1)) {
        return MSD_ERR_ALIAS; /* the text would overwrite what it is written from */
    }
    exact_rotations x;
    exact_inputs(model, &x);
    sink s;
    memset(&s, 0, sizeof(s));
    msd_urdf_decimal_point(s.dp);
    put_urdf(&s, model, robot, &x); /* count */
    if (buf == NULL) {
        if (written != NULL) {
            *written = s.len;
        }
        return MSD_OK;
    }
    if (s.len >= size) {
        return MSD_ERR_CAPACITY;
    }
    s.len = 0;
    s.buf = buf;
    put_urdf(&s, model, robot, &x);
    buf[s.len] = '\0';
    if (written != NULL) {
        *written = s.len;
    }
    return MSD_OK;
}

msd_status msd_urdf_write_file(const msd_model *model, const char *robot_name, const char *path)
{
    if (model == NULL || path == NULL) {
        return MSD_ERR_NULL;
    }
    const msd_status st = check_writable(model);
    if (st != MSD_OK) {
        return st;
    }
    exact_rotations x;
    exact_inputs(model, &x);
    msd_out_file out;
    if (msd_out_open(&out, path) != 0) {
        return out.error == MSD_OUT_TOO_LONG ? MSD_ERR_CAPACITY : MSD_ERR_IO;
    }
    sink s;
    memset(&s, 0, sizeof(s));
    s.file = out.f;
    msd_urdf_decimal_point(s.dp);
    put_urdf(&s, model, robot_name != NULL ? robot_name : "msd", &x);
    if (s.failed) {
        msd_out_discard(&out);
        return MSD_ERR_IO;
    }
    return msd_out_commit(&out) == 0 ? MSD_OK : MSD_ERR_IO;
}
