/* test_urdf.h - what the URDF suites share (unit/test_urdf_*.c): the parser in static storage,
 * URDF documents built line by line (so that tests know every line number) and their
 * variants, rotation helpers independent of src/, the load-and-expect-an-error checks, and a
 * model the failing loads must not touch (set_prefilled() first). A suite defines TMP_FILE
 * (its own file name in the working directory) before including it. Test code only. */
#ifndef MSD_TEST_URDF_H
#define MSD_TEST_URDF_H

#include "test_util.h"

#include "four_body_model.h"
#include "msd_urdf.h"

#include <locale.h>
#include <stdarg.h>
#include <stdlib.h>

#define MODELS_DIR MSD_TEST_DATA_DIR "/../models/"

static TU_UNUSED msd_urdf_parser parser;            /* 0.3 MB: static storage, as documented */
static TU_UNUSED char text[1 << 20], text2[1 << 20]; /* URDF text written by the tests */
static TU_UNUSED msd_model prefilled;                /* a valid model the failing loads must not touch */

static TU_UNUSED const double PI = 3.14159265358979323846;

/* ---- a URDF document built line by line, so that tests know every line number ---- */

typedef struct doc {
    char text[1 << 17];
    size_t len;
    int lines;
} doc;

static TU_UNUSED doc d;

/* Append one line; returns its number. */
static inline int add(doc *x, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    const int n = vsnprintf(x->text + x->len, sizeof(x->text) - x->len, fmt, ap);
    va_end(ap);
    if (n >= 0 && x->len + (size_t)n + 1 < sizeof(x->text)) {
        x->len += (size_t)n;
        x->text[x->len++] = '\n';
        x->text[x->len] = '\0';
    }
    return ++x->lines;
}

static inline void doc_begin(doc *x)
{
    x->len = 0;
    x->lines = 0;
    x->text[0] = '\0';
    add(x, "<?xml version=\"1.0\"?>");
    add(x, "<robot name=\"t\">");
}

/* A link with an inertial: <link> at the returned line, then <inertial> +1, <origin> +2,
 * <mass> +3, <inertia> +4. */
static inline int doc_link(doc *x, const char *name, double mass, double ixx, double iyy, double izz)
{
    const int line = add(x, "  <link name=\"%s\">", name);
    add(x, "    <inertial>");
    add(x, "      <origin xyz=\"0.1 0 0\" rpy=\"0 0 0\"/>");
    add(x, "      <mass value=\"%.17g\"/>", mass);
    add(x, "      <inertia ixx=\"%.17g\" ixy=\"0\" ixz=\"0\" iyy=\"%.17g\" iyz=\"0\" izz=\"%.17g\"/>",
        ixx, iyy, izz);
    add(x, "    </inertial>");
    add(x, "  </link>");
    return line;
}

/* A joint: <joint> at the returned line, then <parent> +1, <child> +2, <origin> +3, <axis> +4. */
static inline int doc_joint(doc *x, const char *name, const char *type, const char *parent,
                     const char *child, const char *origin_attrs, const char *axis)
{
    const int line = add(x, "  <joint name=\"%s\" type=\"%s\">", name, type);
    add(x, "    <parent link=\"%s\"/>", parent);
    add(x, "    <child link=\"%s\"/>", child);
    add(x, "    <origin %s/>", origin_attrs);
    add(x, "    <axis xyz=\"%s\"/>", axis);
    add(x, "  </joint>");
    return line;
}

/* A joint as doc_joint, with one more line `extra` before </joint> (at the returned line + 5),
 * e.g. a <mimic> or a <dynamics>. */
static inline int doc_joint_with(doc *x, const char *name, const char *type, const char *parent,
                                 const char *child, const char *origin_attrs, const char *axis,
                                 const char *extra)
{
    const int line = add(x, "  <joint name=\"%s\" type=\"%s\">", name, type);
    add(x, "    <parent link=\"%s\"/>", parent);
    add(x, "    <child link=\"%s\"/>", child);
    add(x, "    <origin %s/>", origin_attrs);
    add(x, "    <axis xyz=\"%s\"/>", axis);
    add(x, "    %s", extra);
    add(x, "  </joint>");
    return line;
}

/* A link without <inertial> (a massless frame); returns its line. */
static inline int doc_frame(doc *x, const char *name)
{
    return add(x, "  <link name=\"%s\"/>", name);
}

/* A link with a zero <inertial> (mass 0, inertia 0) whose centre of mass is com; returns its
 * line (<mass> at +3). */
static inline int doc_zero_link(doc *x, const char *name, const char *com)
{
    const int line = add(x, "  <link name=\"%s\">", name);
    add(x, "    <inertial>");
    add(x, "      <origin xyz=\"%s\"/>", com);
    add(x, "      <mass value=\"0\"/>");
    add(x, "      <inertia ixx=\"0\" ixy=\"0\" ixz=\"0\" iyy=\"0\" iyz=\"0\" izz=\"0\"/>");
    add(x, "    </inertial>");
    add(x, "  </link>");
    return line;
}

/* The whole file at path into buf (cap bytes with the NUL); its length, 0 if unreadable. */
static inline size_t read_text_file(const char *path, char *buf, size_t cap)
{
    FILE *f = fopen(path, "rb");
    if (f == NULL) {
        return 0;
    }
    const size_t n = fread(buf, 1, cap - 1, f);
    fclose(f);
    buf[n] = '\0';
    return n;
}

/* The 1-based line of the first occurrence of needle in text, 0 if absent. */
static inline int line_of(const char *x, const char *needle)
{
    const char *at = strstr(x, needle);
    if (at == NULL) {
        return 0;
    }
    int line = 1;
    for (const char *c = x; c < at; ++c) {
        line += *c == '\n';
    }
    return line;
}

static inline void doc_end(doc *x)
{
    add(x, "</robot>");
}

static inline msd_status load_text(const char *xml, msd_model *m, msd_urdf_error *e)
{
    return msd_urdf_load_string(&parser, xml, strlen(xml), m, e);
}

/* ---- small matrix helpers (independent of src/) ---- */

static inline void mat_mul(double A[3][3], double B[3][3], double C[3][3])
{
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            C[i][j] = A[i][0] * B[0][j] + A[i][1] * B[1][j] + A[i][2] * B[2][j];
        }
    }
}

/* Rz(y) Ry(p) Rx(r) as a product of the three elementary matrices. */
static inline void rpy_matrix(double r, double p, double y, double R[3][3])
{
    double Rx[3][3] = {{1, 0, 0}, {0, cos(r), -sin(r)}, {0, sin(r), cos(r)}};
    double Ry[3][3] = {{cos(p), 0, sin(p)}, {0, 1, 0}, {-sin(p), 0, cos(p)}};
    double Rz[3][3] = {{cos(y), -sin(y), 0}, {sin(y), cos(y), 0}, {0, 0, 1}};
    double T[3][3];
    mat_mul(Ry, Rx, T);
    mat_mul(Rz, T, R);
}

/* The unit quaternion of a rotation matrix (Shepperd). */
static inline void matrix_quat(double R[3][3], double q[4])
{
    const double tr = R[0][0] + R[1][1] + R[2][2];
    if (tr > 0) {
        const double s = 2.0 * sqrt(1.0 + tr);
        q[0] = 0.25 * s;
        q[1] = (R[2][1] - R[1][2]) / s;
        q[2] = (R[0][2] - R[2][0]) / s;
        q[3] = (R[1][0] - R[0][1]) / s;
    } else if (R[0][0] > R[1][1] && R[0][0] > R[2][2]) {
        const double s = 2.0 * sqrt(1.0 + R[0][0] - R[1][1] - R[2][2]);
        q[0] = (R[2][1] - R[1][2]) / s;
        q[1] = 0.25 * s;
        q[2] = (R[0][1] + R[1][0]) / s;
        q[3] = (R[0][2] + R[2][0]) / s;
    } else if (R[1][1] > R[2][2]) {
        const double s = 2.0 * sqrt(1.0 + R[1][1] - R[0][0] - R[2][2]);
        q[0] = (R[0][2] - R[2][0]) / s;
        q[1] = (R[0][1] + R[1][0]) / s;
        q[2] = 0.25 * s;
        q[3] = (R[1][2] + R[2][1]) / s;
    } else {
        const double s = 2.0 * sqrt(1.0 + R[2][2] - R[0][0] - R[1][1]);
        q[0] = (R[1][0] - R[0][1]) / s;
        q[1] = (R[0][2] + R[2][0]) / s;
        q[2] = (R[1][2] + R[2][1]) / s;
        q[3] = 0.25 * s;
    }
}

/* out = R I R^T */
static inline void rotate(double R[3][3], double I[3][3], double out[3][3])
{
    double RI[3][3], Rt[3][3];
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            Rt[i][j] = R[j][i];
        }
    }
    mat_mul(R, I, RI);
    mat_mul(RI, Rt, out);
}

/* Same rotation: q1 = +-q2 within tol. */
static inline int same_rotation(const double q1[4], const double q2[4], double tol)
{
    double dm = 0.0, dp = 0.0;
    for (int i = 0; i < 4; ++i) {
        dm = fmax(dm, fabs(q1[i] - q2[i]));
        dp = fmax(dp, fabs(q1[i] + q2[i]));
    }
    return fmin(dm, dp) <= tol;
}

static inline double dot3(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static inline void set_prefilled(void)
{
    msd_state s;
    CHECK_STATUS(four_body_build(&prefilled, &s), MSD_OK);
}

/* ---- errors ---- */

/* Load x; expect status st at line with msg in the message, and *model untouched. */
static inline void expect_error(const char *what, const char *x, size_t len, msd_status st, int line,
                         const char *msg)
{
    static msd_model m;
    m = prefilled;
    msd_urdf_error e;
    memset(&e, 0x5a, sizeof(e));
    const msd_status s = msd_urdf_load_string(&parser, x, len, &m, &e);
    CHECK_MSG(s == st, "%s: returned %s, expected %s (%s)", what, msd_status_str(s),
              msd_status_str(st), e.message);
    CHECK_MSG(e.status == s, "%s: err.status", what);
    CHECK_MSG(e.line == line, "%s: line %d, expected %d (%s)", what, e.line, line, e.message);
    CHECK_MSG(strstr(e.message, msg) != NULL, "%s: message '%s' lacks '%s'", what, e.message,
              msg);
    char prefix[32];
    snprintf(prefix, sizeof(prefix), "line %d: ", line);
    CHECK_MSG(line == 0 || strncmp(e.message, prefix, strlen(prefix)) == 0,
              "%s: message '%s' does not start with '%s'", what, e.message, prefix);
    CHECK_MSG(memchr(e.message, '\n', sizeof(e.message)) == NULL, "%s: one line", what);
    CHECK_MSG(memcmp(&m, &prefilled, sizeof(m)) == 0, "%s: the model was modified", what);
}

#define EXPECT(what, st, line, msg) expect_error(what, d.text, d.len, st, line, msg)

/* A valid two-link document with lines `at` and `at2` (1-based; 0 = none) replaced. */
static inline void doc_variant2(int at, const char *line_text, int at2, const char *line_text2)
{
    static const char *const lines[] = {
        "<?xml version=\"1.0\"?>",                                                  /* 1 */
        "<robot name=\"t\">",                                                       /* 2 */
        "  <link name=\"base\">",                                                   /* 3 */
        "    <inertial>",                                                           /* 4 */
        "      <origin xyz=\"0 0 0\" rpy=\"0 0 0\"/>",                              /* 5 */
        "      <mass value=\"100\"/>",                                              /* 6 */
        "      <inertia ixx=\"10\" ixy=\"0\" ixz=\"0\" iyy=\"10\" iyz=\"0\" izz=\"10\"/>", /* 7 */
        "    </inertial>",                                                          /* 8 */
        "  </link>",                                                                /* 9 */
        "  <joint name=\"elbow\" type=\"revolute\">",                               /* 10 */
        "    <parent link=\"base\"/>",                                              /* 11 */
        "    <child link=\"l1\"/>",                                                 /* 12 */
        "    <origin xyz=\"1 0 0\" rpy=\"0 0 0\"/>",                                /* 13 */
        "    <axis xyz=\"0 0 1\"/>",                                                /* 14 */
        "  </joint>",                                                               /* 15 */
        "  <link name=\"l1\">",                                                     /* 16 */
        "    <inertial>",                                                           /* 17 */
        "      <mass value=\"5\"/>",                                                /* 18 */
        "      <inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/>", /* 19 */
        "    </inertial>",                                                          /* 20 */
        "  </link>",                                                                /* 21 */
        "</robot>",                                                                 /* 22 */
    };
    d.len = 0;
    d.lines = 0;
    d.text[0] = '\0';
    for (int i = 0; i < (int)(sizeof(lines) / sizeof(lines[0])); ++i) {
        add(&d, "%s", i + 1 == at ? line_text : i + 1 == at2 ? line_text2 : lines[i]);
    }
}

static inline void doc_variant(int at, const char *line_text)
{
    doc_variant2(at, line_text, 0, NULL);
}

/* ---- messages: line ends, length, values (issue 12) ---- */

/* d.text with every LF replaced by eol, into out; its length. */
static inline size_t with_line_ends(const char *eol, char *out, size_t cap)
{
    const size_t ne = strlen(eol);
    size_t k = 0;
    for (size_t i = 0; i < d.len && k + ne < cap; ++i) {
        if (d.text[i] == '\n') {
            memcpy(out + k, eol, ne);
            k += ne;
        } else {
            out[k++] = d.text[i];
        }
    }
    out[k] = '\0';
    return k;
}

/* Load doc d from the file at path; expect status st and the whole message want. */
static inline void expect_file_message(const char *path, msd_status st, const char *want)
{
    FILE *f = fopen(TMP_FILE, "wb");
    CHECK(f != NULL);
    if (f == NULL) {
        return;
    }
    fwrite(d.text, 1, d.len, f);
    fclose(f);
    static msd_model m;
    m = prefilled;
    msd_urdf_error e;
    CHECK_STATUS(msd_urdf_load_file(&parser, path, &m, &e), st);
    CHECK_MSG(strcmp(e.message, want) == 0, "\n     got '%s'\nexpected '%s'", e.message, want);
    CHECK(strlen(e.message) < sizeof(e.message));
    CHECK(memcmp(&m, &prefilled, sizeof(m)) == 0);
}

/* ---- hostile input ---- */

/* Load n bytes from a heap block of exactly n bytes, so that a read past the end is caught by
 * valgrind or a sanitizer. */
static inline msd_status load_exact(const char *x, size_t n, msd_model *m)
{
    char *copy = malloc(n > 0 ? n : 1);
    if (copy == NULL) {
        return MSD_ERR_NULL;
    }
    memcpy(copy, x, n);
    const msd_status s = msd_urdf_load_string(&parser, copy, n, m, NULL);
    free(copy);
    return s;
}

/* A model steps; its momentum is conserved without loads. */
static inline void check_steps(const msd_model *m)
{
    static msd_work work;
    msd_state s;
    msd_rates v;
    memset(&v, 0, sizeof(v));
    v.w_base[2] = 0.01;
    for (int k = 0; k < m->n; ++k) {
        v.thetadot[k] = 0.02 * (k % 2 ? 1 : -1);
    }
    const double r0[3] = {0, 0, 0}, q0[4] = {1, 0, 0, 0};
    CHECK_STATUS(msd_state_set(m, r0, q0, NULL, &v, 0.0, &s), MSD_OK);
    double p0[3], h0[3], p1[3], h1[3];
    CHECK_STATUS(msd_momentum_inertial(m, &s, p0, h0), MSD_OK);
    for (int i = 0; i < 100; ++i) {
        CHECK_STATUS(msd_step(m, &s, NULL, 0.02, NULL, &work, NULL), MSD_OK);
    }
    CHECK_STATUS(msd_momentum_inertial(m, &s, p1, h1), MSD_OK);
    for (int i = 0; i < 3; ++i) {
        CHECK_CLOSE(h1[i], h0[i], 1e-9, fabs(h0[0]) + fabs(h0[1]) + fabs(h0[2]));
    }
}

static TU_UNUSED const char *const arm3_urdf =
    "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    "<!-- a three-link arm -->\n"
    "<robot name='arm3' xmlns:xacro=\"http://www.ros.org/wiki/xacro\">\n"
    "  <material name=\"blue\"><color rgba=\"0 0 1 1\"/></material>\n"
    "  <link name=\"base_link\">\n"
    "    <inertial>\n"
    "      <origin xyz=\"0.1 0 -0.2\"/>\n"
    "      <mass value=\"200\"/>\n"
    "      <inertia ixx=\"30\" ixy=\"-1.5\" ixz=\"0\" iyy=\"40\" iyz=\"0.5\" izz=\"50\"/>\n"
    "    </inertial>\n"
    "    <visual><geometry><box size=\"1 1 1\"/></geometry><material name=\"blue\"/></visual>\n"
    "  </link>\n"
    "  <joint name=\"shoulder\" type=\"revolute\">\n"
    "    <parent link=\"base_link\"/>\n"
    "    <child link=\"upper\"/>\n"
    "    <origin xyz=\"0.5 0 0.25\" rpy=\"0 0 1.5707963267948966\"/>\n"
    "    <axis xyz=\"0 0 1\"/>\n"
    "    <limit lower=\"-1\" upper=\"1\" effort=\"10\" velocity=\"1\"/>\n"
    "    <dynamics damping=\"0.5\" friction=\"0.1\"/>\n"
    "  </joint>\n"
    "  <link name=\"upper\">\n"
    "    <inertial>\n"
    "      <origin xyz=\"0.5 0 0\" rpy=\"0 0 0\"/>\n"
    "      <mass value=\"10\"/>\n"
    "      <inertia ixx=\"0.02\" ixy=\"0\" ixz=\"0\" iyy=\"0.9\" iyz=\"0\" izz=\"0.9\"/>\n"
    "    </inertial>\n"
    "  </link>\n"
    "  <joint name=\"elbow\" type=\"continuous\">\n"
    "    <parent link=\"upper\"/>\n"
    "    <child link=\"fore\"/>\n"
    "    <origin xyz=\"1 0 0\" rpy=\"1.5707963267948966 0 0\"/>\n"
    "    <axis xyz=\"0 1 0\"/>\n"
    "    <dynamics damping=\"0.2\" msd_spring_k=\"3\" msd_spring_theta0=\"0.1\"/>\n"
    "  </joint>\n"
    "  <link name=\"fore\">\n"
    "    <inertial>\n"
    "      <origin xyz=\"0.4 0 0\" rpy=\"0 0 0\"/>\n"
    "      <mass value=\"5\"/>\n"
    "      <inertia ixx=\"0.01\" ixy=\"0\" ixz=\"0\" iyy=\"0.3\" iyz=\"0\" izz=\"0.3\"/>\n"
    "    </inertial>\n"
    "  </link>\n"
    "  <joint name=\"wrist\" type=\"revolute\">\n"
    "    <parent link=\"fore\"/>\n"
    "    <child link=\"hand\"/>\n"
    "    <origin xyz=\"0.8 0 0\" rpy=\"0 0.5 0\"/>\n"
    "    <axis xyz=\"1 1 0\"/>\n"
    "  </joint>\n"
    "  <link name=\"hand\">\n"
    "    <inertial>\n"
    "      <mass value=\"1\"/>\n"
    "      <inertia ixx=\"0.001\" ixy=\"0\" ixz=\"0\" iyy=\"0.001\" iyz=\"0\" izz=\"0.001\"/>\n"
    "    </inertial>\n"
    "  </link>\n"
    "  <gazebo reference=\"hand\"><mu1>0.5</mu1></gazebo>\n"
    "  <transmission name=\"t1\"><type>x</type></transmission>\n"
    "</robot>\n";

/* ---- the coverage checks: one document at a time, loaded with its error checked ---- */

static TU_UNUSED msd_urdf_parser parser;

static TU_UNUSED msd_model cov_model, cov_pattern;

static TU_UNUSED char cov_doc[64 * 1024];

#define INERTIAL                                                                               \
    "<inertial><mass value=\"1\"/>"                                                            \
    "<inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial>"

/* load cov_doc; on error the model must be untouched and the message must start with the line */
static inline msd_status cov_load(msd_urdf_error *e)
{
    memset(&cov_pattern, 0x5a, sizeof(cov_pattern));
    cov_model = cov_pattern;
    const msd_status st = msd_urdf_load_string(&parser, cov_doc, strlen(cov_doc), &cov_model, e);
    CHECK(st == e->status);
    if (st != MSD_OK) {
        CHECK(memcmp(&cov_model, &cov_pattern, sizeof(cov_model)) == 0);
        if (e->line > 0) {
            char prefix[32];
            snprintf(prefix, sizeof(prefix), "line %d: ", e->line);
            CHECK_MSG(strncmp(e->message, prefix, strlen(prefix)) == 0, "message '%s'",
                      e->message);
        }
    }
    return st;
}

static inline void cov_expect(msd_status want, int line, const char *fragment)
{
    msd_urdf_error e;
    const msd_status st = cov_load(&e);
    CHECK_MSG(st == want && e.line == line && strstr(e.message, fragment) != NULL,
              "got %s at line %d: '%s'; expected %s at line %d with '%s'", msd_status_str(st),
              e.line, e.message, msd_status_str(want), line, fragment);
}

#endif /* MSD_TEST_URDF_H */
