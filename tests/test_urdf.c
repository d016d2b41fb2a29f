/* test_urdf.c - URDF import and export (msd_urdf.h): exact round trips, hand-computed loads
 * (rpy, inertial frames, fixed-joint merging and its dynamics), every error class with its
 * status, message and line and the caller's model untouched, files, capacities, truncated and
 * mutated input, buffer bounds, and the example models in models/. */
#include "test_util.h"

#include "four_body_model.h"
#include "msd_urdf.h"

#include <locale.h>
#include <stdarg.h>
#include <stdlib.h>

#define MODELS_DIR MSD_TEST_DATA_DIR "/../models/"
#define TMP_FILE "test_urdf_tmp.urdf"

static msd_urdf_parser parser;            /* 0.3 MB: static storage, as documented */
static char text[1 << 20], text2[1 << 20]; /* URDF text written by the tests */
static msd_model prefilled;                /* a valid model the failing loads must not touch */

static const double PI = 3.14159265358979323846;

/* ---- a URDF document built line by line, so that tests know every line number ---- */

typedef struct doc {
    char text[1 << 17];
    size_t len;
    int lines;
} doc;

static doc d;

/* Append one line; returns its number. */
static int add(doc *x, const char *fmt, ...)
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

static void doc_begin(doc *x)
{
    x->len = 0;
    x->lines = 0;
    x->text[0] = '\0';
    add(x, "<?xml version=\"1.0\"?>");
    add(x, "<robot name=\"t\">");
}

/* A link with an inertial: <link> at the returned line, then <inertial> +1, <origin> +2,
 * <mass> +3, <inertia> +4. */
static int doc_link(doc *x, const char *name, double mass, double ixx, double iyy, double izz)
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
static int doc_joint(doc *x, const char *name, const char *type, const char *parent,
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

static void doc_end(doc *x)
{
    add(x, "</robot>");
}

static msd_status load_text(const char *xml, msd_model *m, msd_urdf_error *e)
{
    return msd_urdf_load_string(&parser, xml, strlen(xml), m, e);
}

/* ---- small matrix helpers (independent of src/) ---- */

static void mat_mul(double A[3][3], double B[3][3], double C[3][3])
{
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            C[i][j] = A[i][0] * B[0][j] + A[i][1] * B[1][j] + A[i][2] * B[2][j];
        }
    }
}

/* Rz(y) Ry(p) Rx(r) as a product of the three elementary matrices. */
static void rpy_matrix(double r, double p, double y, double R[3][3])
{
    double Rx[3][3] = {{1, 0, 0}, {0, cos(r), -sin(r)}, {0, sin(r), cos(r)}};
    double Ry[3][3] = {{cos(p), 0, sin(p)}, {0, 1, 0}, {-sin(p), 0, cos(p)}};
    double Rz[3][3] = {{cos(y), -sin(y), 0}, {sin(y), cos(y), 0}, {0, 0, 1}};
    double T[3][3];
    mat_mul(Ry, Rx, T);
    mat_mul(Rz, T, R);
}

/* The unit quaternion of a rotation matrix (Shepperd). */
static void matrix_quat(double R[3][3], double q[4])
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
static void rotate(double R[3][3], double I[3][3], double out[3][3])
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
static int same_rotation(const double q1[4], const double q2[4], double tol)
{
    double dm = 0.0, dp = 0.0;
    for (int i = 0; i < 4; ++i) {
        dm = fmax(dm, fabs(q1[i] - q2[i]));
        dp = fmax(dp, fabs(q1[i] + q2[i]));
    }
    return fmin(dm, dp) <= tol;
}

static double dot3(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static void set_prefilled(void)
{
    msd_state s;
    CHECK_STATUS(four_body_build(&prefilled, &s), MSD_OK);
}

/* ---- round trips ---- */

static void round_trip_gives_identical_model_for_random_models(void)
{
    static msd_model m1, m2, m3;
    tu_rng r = {20240611u};
    int trips = 0;
    for (int rep = 0; rep < 12; ++rep) {
        for (int n = 0; n <= MSD_MAX_LINKS; ++n) {
            msd_body base;
            msd_link links[MSD_MAX_LINKS];
            tu_random_model(&r, n, rep % 3, &base, links);
            for (int k = 0; k < n; ++k) {
                links[k].spring_k = rep % 2 ? tu_uniform(&r, 0.0, 100.0) : 0.0;
                links[k].spring_theta0 = tu_uniform(&r, -3.0, 3.0);
                links[k].damper_c = tu_uniform(&r, 0.0, 10.0);
            }
            CHECK_STATUS(msd_model_build(&m1, &base, links, n), MSD_OK);
            size_t len = 0, len2 = 0;
            CHECK_STATUS(msd_urdf_write_string(&m1, "random", text, sizeof(text), &len), MSD_OK);
            CHECK(len == strlen(text));
            msd_urdf_error e;
            memset(&m2, 0, sizeof(m2));
            CHECK_STATUS(msd_urdf_load_string(&parser, text, len, &m2, &e), MSD_OK);
            CHECK_MSG(memcmp(&m1, &m2, sizeof(m1)) == 0, "n = %d rep %d: models differ", n, rep);
            /* and the loaded model writes the same text again */
            CHECK_STATUS(msd_urdf_write_string(&m2, "random", text2, sizeof(text2), &len2), MSD_OK);
            CHECK(len == len2 && strcmp(text, text2) == 0);
            CHECK_STATUS(msd_urdf_load_string(&parser, text2, len2, &m3, &e), MSD_OK);
            CHECK(memcmp(&m1, &m3, sizeof(m1)) == 0);
            ++trips;
        }
    }
    CHECK(trips == 12 * (MSD_MAX_LINKS + 1));
}

static void round_trip_keeps_names_and_awkward_values(void)
{
    static msd_model m1, m2;
    tu_rng r = {77u};
    msd_body base;
    msd_link links[MSD_MAX_LINKS];
    const int n = MSD_MAX_LINKS >= 6 ? 6 : MSD_MAX_LINKS;
    tu_random_model(&r, n, TU_AXES_MIXED, &base, links);
    /* names: markup characters, control bytes, UTF-8, empty, duplicated, generated-looking,
     * and one equal to the name generated for another unnamed link */
    snprintf(base.name, MSD_NAME_MAX, "bus <&> \"quoted\" 'single'");
    const char *names[6] = {"arm\tone\nline", "caf\xc3\xa9", "", "arm", "arm", "link3"};
    const char *jnames[6] = {"_msd_joint1", "j&2", "", "", "j5", "joint1"};
    for (int k = 0; k < n; ++k) {
        snprintf(links[k].body.name, MSD_NAME_MAX, "%s", names[k]);
        snprintf(links[k].joint_name, MSD_NAME_MAX, "%s", jnames[k]);
        links[k].spring_k = 1e-300;
        links[k].spring_theta0 = -0.0;
        links[k].damper_c = 4.9406564584124654e-324; /* the smallest denormal */
    }
    if (n >= 4) {
        memset(links[3].joint_name, 'x', MSD_NAME_MAX - 1); /* longest name */
        links[3].joint_name[MSD_NAME_MAX - 1] = '\0';
    }
    base.com[0] = -0.0;
    base.mass = 1e6;
    /* an inertia asymmetric in the last bits (msd accepts a 1e-9 relative asymmetry) */
    base.inertia[1][0] = nextafter(base.inertia[0][1], 1e300);
    base.inertia[2][1] = base.inertia[1][2] * (1.0 + 1e-12);
    CHECK_STATUS(msd_model_build(&m1, &base, links, n), MSD_OK);
    size_t len = 0;
    CHECK_STATUS(msd_urdf_write_string(&m1, "names & <values>", text, sizeof(text), &len),
                 MSD_OK);
    CHECK(strstr(text, "msd_iyx=") != NULL && strstr(text, "msd_izy=") != NULL);
    CHECK(strstr(text, "msd_izx=") == NULL);
    CHECK(strstr(text, "<robot name=\"names &amp; &lt;values&gt;\">") != NULL);
    msd_urdf_error e;
    CHECK_STATUS(msd_urdf_load_string(&parser, text, len, &m2, &e), MSD_OK);
    CHECK_MSG(memcmp(&m1, &m2, sizeof(m1)) == 0, "models differ");
    CHECK(strcmp(m2.base.name, base.name) == 0);
    for (int k = 0; k < n; ++k) {
        CHECK_MSG(strcmp(m2.link[k].body.name, m1.link[k].body.name) == 0, "link %d", k + 1);
        CHECK_MSG(strcmp(m2.link[k].joint_name, m1.link[k].joint_name) == 0, "joint %d", k + 1);
    }
    /* usable names are written as they are; unusable ones are replaced and kept in msd_name */
    CHECK(strstr(text, "<link name=\"caf\xc3\xa9\">") != NULL);
    CHECK(strstr(text, "<link name=\"_msd_link6\" msd_name=\"link3\">") == NULL);
    CHECK(strstr(text, "<link name=\"link3\">") != NULL);           /* the model's link 6 */
    CHECK(strstr(text, "<link name=\"_msd_link3\" msd_name=\"\">") != NULL); /* unnamed link 3 */
    CHECK(strstr(text, "<link name=\"link4\" msd_name=\"arm\">") != NULL);
    CHECK(strstr(text, "<joint name=\"joint1\"") != NULL);          /* the model's joint 6 */
    /* joint 1 is called "_msd_joint1", and "joint1" is taken by joint 6 */
    CHECK(strstr(text, "<joint name=\"_msd_joint1\" msd_name=\"_msd_joint1\"") != NULL);
    CHECK(strstr(text, "&#9;") != NULL && strstr(text, "&#10;") != NULL);
}

static void writer_output_is_deterministic_and_has_one_entry_per_field(void)
{
    static msd_model m;
    msd_state s;
    CHECK_STATUS(four_body_build(&m, &s), MSD_OK);
    size_t len = 0, len2 = 0;
    CHECK_STATUS(msd_urdf_write_string(&m, NULL, text, sizeof(text), &len), MSD_OK);
    CHECK_STATUS(msd_urdf_write_string(&m, NULL, text2, sizeof(text2), &len2), MSD_OK);
    CHECK(len == len2 && memcmp(text, text2, len) == 0);
    CHECK(strstr(text, "<robot name=\"msd\">") != NULL);
    int joints = 0, links = 0, quats = 0;
    for (const char *c = text; (c = strstr(c, "<joint ")) != NULL; ++c) {
        ++joints;
    }
    for (const char *c = text; (c = strstr(c, "<link ")) != NULL; ++c) {
        ++links;
    }
    for (const char *c = text; (c = strstr(c, "msd_quat=")) != NULL; ++c) {
        ++quats;
    }
    CHECK(joints == 3 && links == 4 && quats == 3);
    CHECK(strstr(text, "type=\"continuous\"") != NULL);
    CHECK(strstr(text, "msd_spring_k=") != NULL && strstr(text, "damping=") != NULL);
}

/* Tools that ignore msd_quat read rpy: it is the same rotation, to rounding, also at
 * pitch = +-90 deg where roll and yaw are not unique. */
static void written_rpy_is_the_same_rotation_for_other_tools(void)
{
    static msd_model m1, m2;
    tu_rng r = {31u};
    msd_body base;
    msd_link links[MSD_MAX_LINKS];
    const int n = MSD_MAX_LINKS;
    tu_random_model(&r, n, TU_AXES_RANDOM, &base, links);
    /* gimbal lock and near it, and the quaternion sign flipped */
    const double lock[4][3] = {{0.3, PI / 2, -1.2}, {-2.0, -PI / 2, 0.7},
                               {1.1, PI / 2 - 1e-9, 0.4}, {0.0, -PI / 2 + 1e-12, 3.0}};
    for (int k = 0; k < 4 && k < n; ++k) {
        double R[3][3];
        rpy_matrix(lock[k][0], lock[k][1], lock[k][2], R);
        matrix_quat(R, links[k].q);
    }
    if (n > 4) {
        for (int i = 0; i < 4; ++i) {
            links[4].q[i] = -links[4].q[i];
        }
    }
    CHECK_STATUS(msd_model_build(&m1, &base, links, n), MSD_OK);
    size_t len = 0;
    CHECK_STATUS(msd_urdf_write_string(&m1, "rpy", text, sizeof(text), &len), MSD_OK);
    for (char *q = text; (q = strstr(q, "msd_quat=")) != NULL;) {
        memcpy(q, "ignored_", 8);
    }
    CHECK_STATUS(msd_urdf_load_string(&parser, text, len, &m2, NULL), MSD_OK);
    for (int k = 0; k < n; ++k) {
        CHECK_MSG(same_rotation(m1.link[k].q, m2.link[k].q, 1e-14), "link %d", k + 1);
    }
}

/* ---- hand-written URDF ---- */

static const char *const arm3_urdf =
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

static void three_link_arm_loads_with_hand_computed_fields(void)
{
    static msd_model m;
    msd_urdf_error e;
    CHECK_STATUS(load_text(arm3_urdf, &m, &e), MSD_OK);
    CHECK(e.status == MSD_OK && e.line == 0 && e.message[0] == '\0');
    CHECK(m.n == 3);
    CHECK(strcmp(m.base.name, "base_link") == 0);
    CHECK(m.base.mass == 200.0);
    CHECK(m.base.com[0] == 0.1 && m.base.com[1] == 0.0 && m.base.com[2] == -0.2);
    const double Ib[3][3] = {{30, -1.5, 0}, {-1.5, 40, 0.5}, {0, 0.5, 50}};
    CHECK(memcmp(m.base.inertia, Ib, sizeof(Ib)) == 0);
    const double c45 = cos(PI / 4), s45 = sin(PI / 4);
    /* shoulder: 90 deg yaw -> q = (cos 45, 0, 0, sin 45) */
    const msd_link *l1 = &m.link[0];
    CHECK(strcmp(l1->joint_name, "shoulder") == 0 && strcmp(l1->body.name, "upper") == 0);
    CHECK(l1->b[0] == 0.5 && l1->b[1] == 0.0 && l1->b[2] == 0.25);
    CHECK_CLOSE(l1->q[0], c45, 1e-15, 1.0);
    CHECK_CLOSE(l1->q[1], 0.0, 1e-15, 1.0);
    CHECK_CLOSE(l1->q[2], 0.0, 1e-15, 1.0);
    CHECK_CLOSE(l1->q[3], s45, 1e-15, 1.0);
    CHECK(l1->axis[0] == 0.0 && l1->axis[1] == 0.0 && l1->axis[2] == 1.0);
    CHECK(m.axis_kind[1] == MSD_AXIS_Z);
    CHECK(l1->damper_c == 0.5 && l1->spring_k == 0.0);
    CHECK(l1->body.mass == 10.0 && l1->body.com[0] == 0.5);
    CHECK(l1->body.inertia[0][0] == 0.02 && l1->body.inertia[1][1] == 0.9);
    /* elbow: 90 deg roll -> q = (cos 45, sin 45, 0, 0); spring extension */
    const msd_link *l2 = &m.link[1];
    CHECK(strcmp(l2->joint_name, "elbow") == 0 && strcmp(l2->body.name, "fore") == 0);
    CHECK(l2->b[0] == 1.0 && l2->b[1] == 0.0 && l2->b[2] == 0.0);
    CHECK_CLOSE(l2->q[0], c45, 1e-15, 1.0);
    CHECK_CLOSE(l2->q[1], s45, 1e-15, 1.0);
    CHECK_CLOSE(l2->q[2], 0.0, 1e-15, 1.0);
    CHECK_CLOSE(l2->q[3], 0.0, 1e-15, 1.0);
    CHECK(m.axis_kind[2] == MSD_AXIS_Y);
    CHECK(l2->damper_c == 0.2 && l2->spring_k == 3.0 && l2->spring_theta0 == 0.1);
    /* wrist: 0.5 rad pitch -> q = (cos 0.25, 0, sin 0.25, 0); axis (1 1 0) normalised */
    const msd_link *l3 = &m.link[2];
    CHECK_CLOSE(l3->q[0], cos(0.25), 1e-15, 1.0);
    CHECK_CLOSE(l3->q[2], sin(0.25), 1e-15, 1.0);
    CHECK(l3->q[1] == 0.0 && l3->q[3] == 0.0);
    CHECK_CLOSE(l3->axis[0], sqrt(0.5), 1e-15, 1.0);
    CHECK_CLOSE(l3->axis[1], sqrt(0.5), 1e-15, 1.0);
    CHECK(l3->axis[2] == 0.0 && m.axis_kind[3] == MSD_AXIS_GENERAL);
    CHECK(l3->body.mass == 1.0 && l3->body.com[0] == 0.0 && l3->damper_c == 0.0);
    CHECK_CLOSE(msd_model_mass(&m), 216.0, 1e-15, 1.0);
}

static void rpy_is_fixed_axis_roll_pitch_yaw(void)
{
    static msd_model m;
    const double cases[][3] = {{0, 0, PI / 2}, {PI / 2, 0, 0}, {0, PI / 2, 0},
                               {0.3, -0.7, 2.1},  {-2.5, 1.2, -0.4}, {1.0, PI / 2, 0.5},
                               {0.2, -PI / 2, -1.3}, {PI, 0, 0}};
    for (size_t c = 0; c < sizeof(cases) / sizeof(cases[0]); ++c) {
        char origin[160];
        snprintf(origin, sizeof(origin), "xyz=\"0 0 0\" rpy=\"%.17g %.17g %.17g\"", cases[c][0],
                 cases[c][1], cases[c][2]);
        doc_begin(&d);
        doc_link(&d, "base", 10, 1, 1, 1);
        doc_joint(&d, "j", "continuous", "base", "l", origin, "0 0 1");
        doc_link(&d, "l", 1, 1, 1, 1);
        doc_end(&d);
        msd_urdf_error e;
        CHECK_STATUS(load_text(d.text, &m, &e), MSD_OK);
        double R[3][3], Rq[3][3];
        rpy_matrix(cases[c][0], cases[c][1], cases[c][2], R);
        tu_quat_matrix(m.link[0].q, Rq);
        for (int i = 0; i < 9; ++i) {
            CHECK_CLOSE(Rq[i / 3][i % 3], R[i / 3][i % 3], 1e-14, 1.0);
        }
    }
    /* 90 deg yaw gives exactly the expected quaternion, to rounding */
    doc_begin(&d);
    doc_link(&d, "base", 10, 1, 1, 1);
    doc_joint(&d, "j", "continuous", "base", "l", "rpy=\"0 0 1.5707963267948966\"", "0 0 1");
    doc_link(&d, "l", 1, 1, 1, 1);
    doc_end(&d);
    CHECK_STATUS(load_text(d.text, &m, NULL), MSD_OK);
    const double q[4] = {cos(PI / 4), 0.0, 0.0, sin(PI / 4)};
    CHECK(same_rotation(m.link[0].q, q, 1e-16));
}

static void inertial_rpy_is_honoured(void)
{
    static msd_model m;
    /* 90 deg yaw of the inertial frame swaps the x and y moments; com is not rotated */
    const char *xml =
        "<robot name=\"r\"><link name=\"b\"><inertial>"
        "<origin xyz=\"0.1 0.2 0.3\" rpy=\"0 0 1.5707963267948966\"/><mass value=\"2\"/>"
        "<inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"2\" iyz=\"0\" izz=\"2.5\"/>"
        "</inertial></link></robot>";
    CHECK_STATUS(load_text(xml, &m, NULL), MSD_OK);
    CHECK(m.n == 0);
    CHECK(m.base.com[0] == 0.1 && m.base.com[1] == 0.2 && m.base.com[2] == 0.3);
    CHECK_CLOSE(m.base.inertia[0][0], 2.0, 1e-15, 1.0);
    CHECK_CLOSE(m.base.inertia[1][1], 1.0, 1e-15, 1.0);
    CHECK_CLOSE(m.base.inertia[2][2], 2.5, 1e-15, 1.0);
    CHECK_CLOSE(m.base.inertia[0][1], 0.0, 1e-15, 1.0);
    /* a general rpy and a full tensor: R I R^T */
    const double rpy[3] = {0.4, -1.1, 2.3};
    double I[3][3] = {{3.0, 0.2, -0.1}, {0.2, 4.0, 0.3}, {-0.1, 0.3, 5.0}};
    doc_begin(&d);
    add(&d, "<link name=\"b\"><inertial>");
    add(&d, "<origin xyz=\"0 0 0\" rpy=\"%.17g %.17g %.17g\"/><mass value=\"3\"/>", rpy[0],
        rpy[1], rpy[2]);
    add(&d, "<inertia ixx=\"3\" ixy=\"0.2\" ixz=\"-0.1\" iyy=\"4\" iyz=\"0.3\" izz=\"5\"/>");
    add(&d, "</inertial></link>");
    doc_end(&d);
    CHECK_STATUS(load_text(d.text, &m, NULL), MSD_OK);
    double R[3][3], expect[3][3];
    rpy_matrix(rpy[0], rpy[1], rpy[2], R);
    rotate(R, I, expect);
    for (int i = 0; i < 9; ++i) {
        CHECK_CLOSE(m.base.inertia[i / 3][i % 3], expect[i / 3][i % 3], 1e-14, 5.0);
    }
}

/* ---- fixed joints ---- */

static const char *const two_boxes_urdf =
    "<robot name=\"boxes\">\n"
    "  <link name=\"a\"><inertial><origin xyz=\"0.1 0 0\"/><mass value=\"2\"/>\n"
    "    <inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"2\" iyz=\"0\" izz=\"3\"/></inertial></link>\n"
    "  <joint name=\"weld\" type=\"fixed\"><parent link=\"a\"/><child link=\"b\"/>\n"
    "    <origin xyz=\"1 0 0\" rpy=\"0 0 1.5707963267948966\"/></joint>\n"
    "  <link name=\"b\"><inertial><origin xyz=\"0.2 0 0\"/><mass value=\"3\"/>\n"
    "    <inertia ixx=\"0.4\" ixy=\"0\" ixz=\"0\" iyy=\"0.5\" iyz=\"0\" izz=\"0.6\"/></inertial></link>\n"
    "</robot>\n";

static void fixed_joint_merges_two_boxes_exactly(void)
{
    /* Hand computation: b's com in a is (1,0,0) + Rz(90)(0.2,0,0) = (1, 0.2, 0) and its
     * inertia Rz(90) diag(0.4,0.5,0.6) Rz^T = diag(0.5, 0.4, 0.6). m = 5,
     * c = (2 (0.1,0,0) + 3 (1,0.2,0)) / 5 = (0.64, 0.12, 0); d_a = (-0.54, -0.12, 0),
     * d_b = (0.36, 0.08, 0); I = I_a + I_b' + sum m (|d|^2 1 - d d^T):
     * xx = 1 + 0.5 + 2 (0.0144) + 3 (0.0064) = 1.548, yy = 2 + 0.4 + 2 (0.2916) + 3 (0.1296)
     * = 3.372, zz = 3 + 0.6 + 2 (0.306) + 3 (0.136) = 4.62, xy = -2 (0.0648) - 3 (0.0288)
     * = -0.216. */
    static msd_model m;
    msd_urdf_error e;
    CHECK_STATUS(load_text(two_boxes_urdf, &m, &e), MSD_OK);
    CHECK(m.n == 0);
    CHECK(strcmp(m.base.name, "a") == 0);
    CHECK_CLOSE(m.base.mass, 5.0, 1e-15, 1.0);
    CHECK_CLOSE(m.base.com[0], 0.64, 1e-15, 1.0);
    CHECK_CLOSE(m.base.com[1], 0.12, 1e-15, 1.0);
    CHECK_CLOSE(m.base.com[2], 0.0, 1e-15, 1.0);
    const double I[3][3] = {{1.548, -0.216, 0.0}, {-0.216, 3.372, 0.0}, {0.0, 0.0, 4.62}};
    for (int i = 0; i < 9; ++i) {
        CHECK_CLOSE(m.base.inertia[i / 3][i % 3], I[i / 3][i % 3], 1e-14, 1.0);
    }
    /* the same assembly as the moving link of a base */
    doc_begin(&d);
    doc_link(&d, "bus", 100, 10, 11, 12);
    doc_joint(&d, "hinge", "revolute", "bus", "a", "xyz=\"0 1 0\"", "0 0 1");
    add(&d, "%s", strstr(two_boxes_urdf, "  <link name=\"a\">"));
    d.text[d.len - strlen("</robot>\n") - 1] = '\0';
    d.len = strlen(d.text);
    add(&d, "</robot>");
    CHECK_STATUS(load_text(d.text, &m, &e), MSD_OK);
    CHECK(m.n == 1 && strcmp(m.link[0].body.name, "a") == 0);
    CHECK(strcmp(m.link[0].joint_name, "hinge") == 0);
    CHECK_CLOSE(m.link[0].body.mass, 5.0, 1e-15, 1.0);
    CHECK_CLOSE(m.link[0].body.com[0], 0.64, 1e-15, 1.0);
    for (int i = 0; i < 9; ++i) {
        CHECK_CLOSE(m.link[0].body.inertia[i / 3][i % 3], I[i / 3][i % 3], 1e-14, 1.0);
    }
}

/* base -j1-> a -fixed-> b -j2-> c, against the same bodies as a 3-link chain whose joint 2
 * (in place of the fixed joint) is held at zero: the mass matrix of the merged model equals
 * the direct one with row and column of joint 2 removed. */
static void fixed_joint_merge_has_the_mass_matrix_of_the_rigid_assembly(void)
{
    static msd_model merged, direct;
    static msd_work work;
    const double rpy_f[3] = {0.3, -0.4, 1.1};       /* the fixed joint */
    const double rpy_b_in[3] = {0.2, 0.1, -0.3};    /* b's inertial frame */
    const double rpy_2[3] = {0.0, PI / 2, 0.0};     /* joint 2 */
    doc_begin(&d);
    add(&d, "<link name=\"base\"><inertial><origin xyz=\"0.1 0.2 0.3\"/><mass value=\"100\"/>");
    add(&d, "<inertia ixx=\"10\" ixy=\"0.5\" ixz=\"-0.2\" iyy=\"12\" iyz=\"0.1\" izz=\"14\"/>");
    add(&d, "</inertial></link>");
    add(&d, "<joint name=\"j1\" type=\"revolute\"><parent link=\"base\"/><child link=\"a\"/>");
    add(&d, "<origin xyz=\"0.5 0.1 0\" msd_quat=\"0.96 0.28 0 0\"/><axis xyz=\"0 0 1\"/></joint>");
    add(&d, "<link name=\"a\"><inertial><origin xyz=\"0.3 0.01 0\"/><mass value=\"4\"/>");
    add(&d, "<inertia ixx=\"0.05\" ixy=\"0\" ixz=\"0\" iyy=\"0.3\" iyz=\"0\" izz=\"0.32\"/>");
    add(&d, "</inertial></link>");
    add(&d, "<joint name=\"weld\" type=\"fixed\"><parent link=\"a\"/><child link=\"b\"/>");
    add(&d, "<origin xyz=\"0.6 0 0.05\" rpy=\"%.17g %.17g %.17g\"/></joint>", rpy_f[0], rpy_f[1],
        rpy_f[2]);
    add(&d, "<link name=\"b\"><inertial><origin xyz=\"0.2 0 0.1\" rpy=\"%.17g %.17g %.17g\"/>",
        rpy_b_in[0], rpy_b_in[1], rpy_b_in[2]);
    add(&d, "<mass value=\"2\"/><inertia ixx=\"0.02\" ixy=\"0\" ixz=\"0\" iyy=\"0.04\" iyz=\"0\" "
            "izz=\"0.05\"/></inertial></link>");
    add(&d, "<joint name=\"j2\" type=\"continuous\"><parent link=\"b\"/><child link=\"c\"/>");
    add(&d, "<origin xyz=\"0.4 0 0\" rpy=\"%.17g %.17g %.17g\"/><axis xyz=\"0 1 0\"/></joint>",
        rpy_2[0], rpy_2[1], rpy_2[2]);
    add(&d, "<link name=\"c\"><inertial><origin xyz=\"0.25 0 0\"/><mass value=\"1.5\"/>");
    add(&d, "<inertia ixx=\"0.01\" ixy=\"0\" ixz=\"0\" iyy=\"0.03\" iyz=\"0\" izz=\"0.03\"/>");
    add(&d, "</inertial></link>");
    doc_end(&d);
    msd_urdf_error e;
    CHECK_STATUS(load_text(d.text, &merged, &e), MSD_OK);
    CHECK(merged.n == 2);
    CHECK(strcmp(merged.link[1].joint_name, "j2") == 0);

    /* the direct model, from the same numbers with the test's own rotations */
    msd_body base;
    msd_link l[3];
    memset(&base, 0, sizeof(base));
    memset(l, 0, sizeof(l));
    base.mass = 100;
    base.com[0] = 0.1, base.com[1] = 0.2, base.com[2] = 0.3;
    const double Ib[3][3] = {{10, 0.5, -0.2}, {0.5, 12, 0.1}, {-0.2, 0.1, 14}};
    memcpy(base.inertia, Ib, sizeof(Ib));
    l[0].body.mass = 4;
    l[0].body.com[0] = 0.3, l[0].body.com[1] = 0.01;
    l[0].body.inertia[0][0] = 0.05, l[0].body.inertia[1][1] = 0.3, l[0].body.inertia[2][2] = 0.32;
    l[0].b[0] = 0.5, l[0].b[1] = 0.1;
    l[0].q[0] = 0.96, l[0].q[1] = 0.28;
    l[0].axis[2] = 1;
    double R[3][3];
    double Ib_in[3][3] = {{0.02, 0, 0}, {0, 0.04, 0}, {0, 0, 0.05}};
    l[1].body.mass = 2;
    l[1].body.com[0] = 0.2, l[1].body.com[2] = 0.1;
    rpy_matrix(rpy_b_in[0], rpy_b_in[1], rpy_b_in[2], R);
    rotate(R, Ib_in, l[1].body.inertia);
    l[1].b[0] = 0.6, l[1].b[2] = 0.05;
    rpy_matrix(rpy_f[0], rpy_f[1], rpy_f[2], R);
    matrix_quat(R, l[1].q);
    l[1].axis[0] = 1; /* held at zero */
    l[2].body.mass = 1.5;
    l[2].body.com[0] = 0.25;
    l[2].body.inertia[0][0] = 0.01, l[2].body.inertia[1][1] = 0.03, l[2].body.inertia[2][2] = 0.03;
    l[2].b[0] = 0.4;
    rpy_matrix(rpy_2[0], rpy_2[1], rpy_2[2], R);
    matrix_quat(R, l[2].q);
    l[2].axis[1] = 1;
    CHECK_STATUS(msd_model_build(&direct, &base, l, 3), MSD_OK);
    CHECK_CLOSE(msd_model_mass(&merged), msd_model_mass(&direct), 1e-15, 1.0);

    const double r0[3] = {1, 2, 3}, q0[4] = {0.5, 0.5, -0.5, 0.5};
    const double th_m[2] = {0.7, -0.4}, th_d[3] = {0.7, 0.0, -0.4};
    msd_state sm, sd;
    CHECK_STATUS(msd_state_set(&merged, r0, q0, th_m, NULL, 0.0, &sm), MSD_OK);
    CHECK_STATUS(msd_state_set(&direct, r0, q0, th_d, NULL, 0.0, &sd), MSD_OK);
    double Mm[8 * 8], Md[9 * 9];
    CHECK_STATUS(msd_mass_matrix(&merged, &sm, &work, Mm), MSD_OK);
    CHECK_STATUS(msd_mass_matrix(&direct, &sd, &work, Md), MSD_OK);
    double scale = 0.0;
    for (int i = 0; i < 64; ++i) {
        scale = fmax(scale, fabs(Mm[i]));
    }
    for (int i = 0; i < 8; ++i) {
        for (int j = 0; j < 8; ++j) {
            const int di = i < 7 ? i : i + 1, dj = j < 7 ? j : j + 1;
            CHECK_CLOSE(Mm[i * 8 + j], Md[di * 9 + dj], 1e-13, scale);
        }
    }
}

static void fixed_joint_children_are_reattached_with_composed_origins(void)
{
    static msd_model m;
    /* a massless world root fixed to the bus, a massless mount (yaw 90 at (1,0,0)) and a plate
     * (pitch 90 at (0,0,0.5) of the mount) fixed to the bus, and the arm on the plate */
    const char *xml =
        "<robot name=\"r\">\n"
        "  <link name=\"world\"/>\n"
        "  <joint name=\"w\" type=\"fixed\"><parent link=\"world\"/><child link=\"bus\"/></joint>\n"
        "  <link name=\"bus\"><inertial><mass value=\"50\"/>\n"
        "    <inertia ixx=\"5\" ixy=\"0\" ixz=\"0\" iyy=\"5\" iyz=\"0\" izz=\"5\"/></inertial></link>\n"
        "  <joint name=\"f1\" type=\"fixed\"><parent link=\"bus\"/><child link=\"mount\"/>\n"
        "    <origin xyz=\"1 0 0\" rpy=\"0 0 1.5707963267948966\"/></joint>\n"
        "  <link name=\"mount\"></link>\n"
        "  <joint name=\"f2\" type=\"fixed\"><parent link=\"mount\"/><child link=\"plate\"/>\n"
        "    <origin xyz=\"0 0 0.5\" rpy=\"0 1.5707963267948966 0\"/></joint>\n"
        "  <link name=\"plate\"><inertial><mass value=\"0\"/>\n"
        "    <inertia ixx=\"0\" ixy=\"0\" ixz=\"0\" iyy=\"0\" iyz=\"0\" izz=\"0\"/></inertial></link>\n"
        "  <joint name=\"arm_joint\" type=\"revolute\"><parent link=\"plate\"/><child link=\"arm\"/>\n"
        "    <origin xyz=\"0.5 0 0\" rpy=\"0 0 0\"/><axis xyz=\"0 0 1\"/></joint>\n"
        "  <link name=\"arm\"><inertial><mass value=\"2\"/>\n"
        "    <inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial></link>\n"
        "</robot>\n";
    msd_urdf_error e;
    CHECK_STATUS(load_text(xml, &m, &e), MSD_OK);
    CHECK(m.n == 1);
    CHECK(strcmp(m.base.name, "world") == 0); /* the root's frame is the base frame */
    CHECK(m.base.mass == 50.0 && m.base.com[0] == 0.0);
    CHECK(strcmp(m.link[0].joint_name, "arm_joint") == 0);
    /* plate in bus: Rz(90) Ry(90), origin (1,0,0) + Rz(90) (0,0,0.5) = (1, 0, 0.5); arm joint
     * at plate + Rz(90) Ry(90) (0.5,0,0) = (1, 0, 0.5) + Rz(90) (0,0,-0.5) = (1, 0, 0) */
    CHECK_CLOSE(m.link[0].b[0], 1.0, 1e-15, 1.0);
    CHECK_CLOSE(m.link[0].b[1], 0.0, 1e-15, 1.0);
    CHECK_CLOSE(m.link[0].b[2], 0.0, 1e-15, 1.0);
    double Rz[3][3], Ry[3][3], Rexp[3][3], Rq[3][3];
    rpy_matrix(0, 0, PI / 2, Rz);
    rpy_matrix(0, PI / 2, 0, Ry);
    mat_mul(Rz, Ry, Rexp);
    tu_quat_matrix(m.link[0].q, Rq);
    for (int i = 0; i < 9; ++i) {
        CHECK_CLOSE(Rq[i / 3][i % 3], Rexp[i / 3][i % 3], 1e-15, 1.0);
    }
}

/* ---- errors ---- */

/* Load x; expect status st at line with msg in the message, and *model untouched. */
static void expect_error(const char *what, const char *x, size_t len, msd_status st, int line,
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
static void doc_variant2(int at, const char *line_text, int at2, const char *line_text2)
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

static void doc_variant(int at, const char *line_text)
{
    doc_variant2(at, line_text, 0, NULL);
}

static void malformed_xml_is_a_parse_error_at_its_line(void)
{
    static msd_model m;
    doc_variant(0, "");
    CHECK_STATUS(msd_urdf_load_string(&parser, d.text, d.len, &m, NULL), MSD_OK);
    CHECK(m.n == 1 && strcmp(m.link[0].joint_name, "elbow") == 0);
    doc_variant(8, "    </link>");
    EXPECT("mismatched close", MSD_ERR_PARSE, 8, "</link> closes <inertial> (line 4)");
    doc_variant(13, "    <origin xyz=1 0 0/>");
    EXPECT("unquoted", MSD_ERR_PARSE, 13, "value not in quotes");
    doc_variant(13, "    <origin xyz=\"1 0 0\" xyz=\"1 0 0\"/>");
    EXPECT("duplicate attribute", MSD_ERR_PARSE, 13, "duplicate attribute 'xyz'");
    doc_variant(13, "    <origin xyz=\"1 0 0\"rpy=\"0 0 0\"/>");
    EXPECT("no space", MSD_ERR_PARSE, 13, "unexpected character 'r'");
    doc_variant(12, "    <child link=\"l&1\"/>");
    EXPECT("bare ampersand", MSD_ERR_PARSE, 12, "malformed reference");
    doc_variant(12, "    <child link=\"l&foo;\"/>");
    EXPECT("unknown entity", MSD_ERR_PARSE, 12, "malformed reference");
    doc_variant(12, "    <child link=\"<l1\"/>");
    EXPECT("'<' in value", MSD_ERR_PARSE, 12, "'<' in an attribute value");
    doc_variant(12, "    <child link=\"l1\"/ >");
    EXPECT("'/' without '>'", MSD_ERR_PARSE, 12, "'/' not followed by '>'");
    doc_variant(12, "    < child link=\"l1\"/>");
    EXPECT("'<' without a name", MSD_ERR_PARSE, 12, "'<' not followed by an element name");
    doc_variant(12, "    <child link=\"l1\"/><!-- unterminated");
    EXPECT("comment", MSD_ERR_PARSE, 12, "unterminated comment");
    doc_variant(12, "    <child link=\"l1\"/><?xml version=\"1.0\"?>");
    EXPECT("late declaration", MSD_ERR_PARSE, 12, "declaration must come first");
    doc_variant(1, "<!DOCTYPE robot>");
    EXPECT("doctype", MSD_ERR_UNSUPPORTED, 1, "<!DOCTYPE>");
    doc_variant(2, "<model name=\"t\">");
    EXPECT("root", MSD_ERR_PARSE, 2, "the root element is <model>, not <robot>");
    doc_variant(1, "hello");
    EXPECT("text outside", MSD_ERR_PARSE, 1, "text outside the <robot> element");
    doc_variant(22, "</robot><robot/>");
    EXPECT("two roots", MSD_ERR_PARSE, 22, "<robot> after the root element");
    doc_variant(22, "");
    EXPECT("truncated", MSD_ERR_PARSE, 23, "the input ends before </robot> (opened at line 2)");
    doc_variant(12, "    <child link=\"l1\"/>\x01");
    EXPECT("control byte", MSD_ERR_PARSE, 12, "control byte 1");
    doc_variant(12, "    <child link=\"l1\"/></robot>");
    EXPECT("stray close", MSD_ERR_PARSE, 12, "</robot> closes <joint> (line 10)");
    doc_variant(22, "</robot></robot>");
    EXPECT("close nothing", MSD_ERR_PARSE, 22, "</robot> closes nothing");
    expect_error("empty input", "", 0, MSD_ERR_PARSE, 1, "no <robot> element");
    expect_error("NUL byte", "<robot>\0</robot>", 16, MSD_ERR_PARSE, 1, "control byte 0");
}

static void malformed_numbers_are_parse_errors(void)
{
    doc_variant(13, "    <origin xyz=\"1 0\" rpy=\"0 0 0\"/>");
    EXPECT("two numbers", MSD_ERR_PARSE, 13,
           "joint 'elbow': <origin xyz>: expected 3 numbers, found 2");
    doc_variant(13, "    <origin xyz=\"1 0 0 0\" rpy=\"0 0 0\"/>");
    EXPECT("four numbers", MSD_ERR_PARSE, 13, "more than 3 numbers");
    doc_variant(13, "    <origin xyz=\"1.0.0 0 0\"/>");
    EXPECT("1.0.0", MSD_ERR_PARSE, 13, "'1.0.0' is not a finite decimal number");
    doc_variant(18, "      <mass value=\"inf\"/>");
    EXPECT("inf", MSD_ERR_PARSE, 18, "'inf' is not a finite decimal number");
    doc_variant(18, "      <mass value=\"nan\"/>");
    EXPECT("nan", MSD_ERR_PARSE, 18, "'nan'");
    doc_variant(18, "      <mass value=\"1e999\"/>");
    EXPECT("overflow", MSD_ERR_PARSE, 18, "'1e999'");
    doc_variant(18, "      <mass value=\"0x10\"/>");
    EXPECT("hex", MSD_ERR_PARSE, 18, "'0x10'");
    doc_variant(18, "      <mass value=\"5kg\"/>");
    EXPECT("unit suffix", MSD_ERR_PARSE, 18, "'5kg'");
    doc_variant(18, "      <mass value=\"1e\"/>");
    EXPECT("bare exponent", MSD_ERR_PARSE, 18, "'1e'");
    doc_variant(18, "      <mass value=\"${m}\"/>");
    EXPECT("xacro", MSD_ERR_PARSE, 18, "'${m}'");
    doc_variant(18, "      <mass value=\"\"/>");
    EXPECT("empty", MSD_ERR_PARSE, 18, "expected 1 number, found 0");
    /* a value spread over lines is reported at its attribute's line */
    doc_variant(19,
        "      <inertia ixx=\"1\" ixy=\"0\" ixz=\"0\"\n iyy=\"x\" iyz=\"0\" izz=\"1\"/>");
    EXPECT("attribute line", MSD_ERR_PARSE, 20, "link 'l1': <inertia iyy>: 'x'");
    /* accepted forms */
    doc_variant(13, "    <origin xyz=\" +1.  -.5e-0\t2E+1 \" rpy='0 0 0'/>");
    static msd_model m;
    CHECK_STATUS(msd_urdf_load_string(&parser, d.text, d.len, &m, NULL), MSD_OK);
    CHECK(m.link[0].b[0] == 1.0 && m.link[0].b[1] == -0.5 && m.link[0].b[2] == 20.0);
}

static void unsupported_constructs_are_reported(void)
{
    doc_variant(10, "  <joint name=\"elbow\" type=\"prismatic\">");
    EXPECT("prismatic", MSD_ERR_UNSUPPORTED, 10,
        "joint 'elbow': type 'prismatic' not supported yet");
    doc_variant(10, "  <joint name=\"elbow\" type=\"floating\">");
    EXPECT("floating", MSD_ERR_UNSUPPORTED, 10, "type 'floating' not supported yet");
    doc_variant(10, "  <joint name=\"elbow\" type=\"planar\">");
    EXPECT("planar", MSD_ERR_UNSUPPORTED, 10, "type 'planar' not supported yet");
    doc_variant(10, "  <joint name=\"elbow\" type=\"hinge\">");
    EXPECT("unknown type", MSD_ERR_PARSE, 10, "joint 'elbow': unknown type 'hinge'");
    doc_variant(14, "    <mimic joint=\"other\"/>");
    EXPECT("mimic", MSD_ERR_UNSUPPORTED, 14, "joint 'elbow': <mimic> not supported yet");
}

static void topology_errors_name_the_joint_or_link(void)
{
    /* branching: two moving joints on the base */
    doc_begin(&d);
    doc_link(&d, "base", 100, 10, 10, 10);
    doc_joint(&d, "left", "revolute", "base", "l", "xyz=\"0 1 0\"", "0 0 1");
    doc_link(&d, "l", 1, 1, 1, 1);
    int line = doc_joint(&d, "right", "revolute", "base", "r", "xyz=\"0 -1 0\"", "0 0 1");
    doc_link(&d, "r", 1, 1, 1, 1);
    doc_end(&d);
    EXPECT("branch", MSD_ERR_TOPOLOGY, line, "serial chains only");
    /* branching through a fixed joint: the body of base+plate carries two joints */
    doc_begin(&d);
    doc_link(&d, "base", 100, 10, 10, 10);
    doc_joint(&d, "weld", "fixed", "base", "plate", "xyz=\"0 1 0\"", "0 0 1");
    doc_link(&d, "plate", 1, 1, 1, 1);
    doc_joint(&d, "a", "revolute", "plate", "l", "xyz=\"0 1 0\"", "0 0 1");
    doc_link(&d, "l", 1, 1, 1, 1);
    line = doc_joint(&d, "b", "revolute", "base", "r", "xyz=\"0 -1 0\"", "0 0 1");
    doc_link(&d, "r", 1, 1, 1, 1);
    doc_end(&d);
    EXPECT("branch via fixed", MSD_ERR_TOPOLOGY, line,
        "serial chains only: the body of link 'base'");
    /* a fixed leaf (a sensor) beside the chain is not a branch */
    doc_begin(&d);
    doc_link(&d, "base", 100, 10, 10, 10);
    doc_joint(&d, "cam", "fixed", "base", "camera", "xyz=\"0 1 0\"", "0 0 1");
    add(&d, "  <link name=\"camera\"/>");
    doc_joint(&d, "a", "revolute", "base", "l", "xyz=\"0 1 0\"", "0 0 1");
    doc_link(&d, "l", 1, 1, 1, 1);
    doc_end(&d);
    static msd_model m;
    CHECK_STATUS(msd_urdf_load_string(&parser, d.text, d.len, &m, NULL), MSD_OK);
    CHECK(m.n == 1);
    /* a cycle away from the root */
    doc_begin(&d);
    doc_link(&d, "base", 100, 10, 10, 10);
    doc_link(&d, "p", 1, 1, 1, 1);
    doc_link(&d, "q", 1, 1, 1, 1);
    line = doc_joint(&d, "pq", "revolute", "p", "q", "xyz=\"0 1 0\"", "0 0 1");
    doc_joint(&d, "qp", "revolute", "q", "p", "xyz=\"0 1 0\"", "0 0 1");
    doc_end(&d);
    EXPECT("cycle", MSD_ERR_TOPOLOGY, line, "the joints form a cycle through link 'q'");
    /* a cycle through every link: no root */
    doc_begin(&d);
    doc_link(&d, "p", 1, 1, 1, 1);
    doc_link(&d, "q", 1, 1, 1, 1);
    line = doc_joint(&d, "pq", "revolute", "p", "q", "xyz=\"0 1 0\"", "0 0 1");
    doc_joint(&d, "qp", "revolute", "q", "p", "xyz=\"0 1 0\"", "0 0 1");
    doc_end(&d);
    EXPECT("no root", MSD_ERR_TOPOLOGY, line, "no root link");
    /* a joint from a link to itself */
    doc_variant(12, "    <child link=\"base\"/>");
    EXPECT("self", MSD_ERR_TOPOLOGY, 10, "joint 'elbow': link 'base' is its own parent");
    /* dangling parent and child */
    doc_variant(11, "    <parent link=\"nowhere\"/>");
    EXPECT("dangling parent", MSD_ERR_TOPOLOGY, 11,
        "joint 'elbow': parent link 'nowhere' does not exist");
    doc_variant(12, "    <child link=\"nowhere\"/>");
    EXPECT("dangling child", MSD_ERR_TOPOLOGY, 12, "child link 'nowhere' does not exist");
    /* two roots */
    doc_begin(&d);
    doc_link(&d, "base", 100, 10, 10, 10);
    line = doc_link(&d, "lost", 1, 1, 1, 1);
    doc_end(&d);
    EXPECT("two roots", MSD_ERR_TOPOLOGY, line, "two root links, 'base' (line 3) and 'lost'");
    /* a link with two parents */
    doc_begin(&d);
    doc_link(&d, "base", 100, 10, 10, 10);
    doc_link(&d, "l", 1, 1, 1, 1);
    doc_joint(&d, "a", "revolute", "base", "l", "xyz=\"0 1 0\"", "0 0 1");
    line = doc_joint(&d, "b", "fixed", "base", "l", "xyz=\"0 1 0\"", "0 0 1");
    doc_end(&d);
    EXPECT("two parents", MSD_ERR_TOPOLOGY, line,
           "link 'l' is the child of two joints, 'a' and 'b'");
    /* duplicate names */
    doc_begin(&d);
    doc_link(&d, "base", 100, 10, 10, 10);
    line = doc_link(&d, "base", 1, 1, 1, 1);
    doc_end(&d);
    EXPECT("duplicate link", MSD_ERR_PARSE, line, "link 'base' defined twice (first at line 3)");
    doc_begin(&d);
    doc_link(&d, "base", 100, 10, 10, 10);
    doc_joint(&d, "j", "revolute", "base", "a", "xyz=\"0 1 0\"", "0 0 1");
    doc_link(&d, "a", 1, 1, 1, 1);
    line = doc_joint(&d, "j", "revolute", "a", "b", "xyz=\"0 1 0\"", "0 0 1");
    doc_link(&d, "b", 1, 1, 1, 1);
    doc_end(&d);
    EXPECT("duplicate joint", MSD_ERR_PARSE, line, "joint 'j' defined twice");
    /* no link at all */
    expect_error("no link", "<robot name=\"r\"/>", 17, MSD_ERR_MISSING, 1, "no <link> element");
}

static void too_many_moving_joints_is_a_link_count_error(void)
{
    doc_begin(&d);
    doc_link(&d, "l0", 100, 10, 10, 10);
    int line = 0;
    for (int k = 1; k <= MSD_MAX_LINKS + 1; ++k) {
        char parent[16], child[16], name[16];
        snprintf(parent, sizeof(parent), "l%d", k - 1);
        snprintf(child, sizeof(child), "l%d", k);
        snprintf(name, sizeof(name), "j%d", k);
        /* a fixed joint in the middle does not count */
        const int l = doc_joint(&d, name, k == 3 ? "fixed" : "revolute", parent, child,
                                "xyz=\"0.5 0 0\"", "0 0 1");
        line = k == MSD_MAX_LINKS + 1 ? l : line;
        doc_link(&d, child, 1, 1, 1, 1);
    }
    doc_end(&d);
    static msd_model m;
    CHECK_STATUS(msd_urdf_load_string(&parser, d.text, d.len, &m, NULL), MSD_OK);
    CHECK(m.n == MSD_MAX_LINKS);
    /* one more moving joint */
    d.len -= strlen("</robot>\n");
    d.text[d.len] = '\0';
    d.lines -= 1;
    char parent[16];
    snprintf(parent, sizeof(parent), "l%d", MSD_MAX_LINKS + 1);
    line = doc_joint(&d, "extra", "continuous", parent, "last", "xyz=\"0.5 0 0\"", "0 0 1");
    doc_link(&d, "last", 1, 1, 1, 1);
    doc_end(&d);
    EXPECT("link count", MSD_ERR_LINK_COUNT, line, "more than");
}

static void missing_elements_and_attributes_are_reported(void)
{
    doc_variant(17, "    <inertial/><inertial>");
    EXPECT("inertial without mass", MSD_ERR_MISSING, 17, "link 'l1': <inertial> without <mass>");
    doc_variant(18, "");
    EXPECT("no mass", MSD_ERR_MISSING, 17, "link 'l1': <inertial> without <mass>");
    doc_variant(19, "");
    EXPECT("no inertia", MSD_ERR_MISSING, 17, "<inertial> without <inertia>");
    doc_variant(19, "      <inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\"/>");
    EXPECT("no izz", MSD_ERR_MISSING, 19, "link 'l1': <inertia> without izz");
    doc_variant(18, "      <mass/>");
    EXPECT("mass without value", MSD_ERR_MISSING, 18, "<mass> without value");
    doc_variant(11, "");
    EXPECT("no parent", MSD_ERR_MISSING, 10, "joint 'elbow': no <parent>");
    doc_variant(12, "");
    EXPECT("no child", MSD_ERR_MISSING, 10, "joint 'elbow': no <child>");
    doc_variant(12, "    <child/>");
    EXPECT("child without link", MSD_ERR_MISSING, 12, "<child> without link");
    doc_variant(10, "  <joint name=\"elbow\">");
    EXPECT("no type", MSD_ERR_MISSING, 10, "joint 'elbow': <joint> without type");
    doc_variant(16, "  <link>");
    EXPECT("no link name", MSD_ERR_MISSING, 16, "<link> without name");
    doc_variant(16, "  <link name=\"\">");
    EXPECT("empty link name", MSD_ERR_MISSING, 16, "empty name");
    /* a moving link without inertial, and a massless root */
    doc_variant2(17, "    <!--", 20, "    -->");
    EXPECT("massless moving link", MSD_ERR_MISSING, 16,
           "link 'l1' has no <inertial> (a massless link must be fixed to one with mass)");
    doc_variant2(4, "    <!--", 8, "    -->");
    EXPECT("massless root", MSD_ERR_MISSING, 3, "link 'base' has no <inertial>");
    doc_variant(17, "    <inertial/>");
    EXPECT("empty inertial", MSD_ERR_MISSING, 17, "<inertial> without <mass>");
    doc_variant(20, "    </inertial><inertial>");
    EXPECT("second inertial", MSD_ERR_PARSE, 20, "a second <inertial> (first at line 17)");
    doc_variant(19, "      <mass value=\"5\"/>");
    EXPECT("second mass", MSD_ERR_PARSE, 19, "a second <mass> (first at line 18)");
    doc_variant(14, "    <origin xyz=\"0 0 0\"/>");
    EXPECT("second origin", MSD_ERR_PARSE, 14, "a second <origin> (first at line 13)");
}

static void unphysical_mass_properties_are_reported_at_their_line(void)
{
    doc_variant(18, "      <mass value=\"-5\"/>");
    EXPECT("negative mass", MSD_ERR_MASS, 18, "link 'l1': negative mass -5 kg");
    doc_variant(18, "      <mass value=\"0\"/>");
    EXPECT("zero mass with inertia", MSD_ERR_INERTIA, 19, "zero mass with a non-zero inertia");
    doc_variant2(18, "      <mass value=\"0\"/>", 19,
                 "      <inertia ixx=\"0\" ixy=\"0\" ixz=\"0\" iyy=\"0\" iyz=\"0\" izz=\"0\"/>");
    EXPECT("zero mass", MSD_ERR_MASS, 18, "link 'l1': the body has zero mass");
    doc_variant(19,
        "      <inertia ixx=\"-1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/>");
    EXPECT("not positive definite", MSD_ERR_INERTIA, 19, "link 'l1': inertia is not physical");
    doc_variant(19, "      <inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"3\"/>");
    EXPECT("triangle inequality", MSD_ERR_INERTIA, 19, "triangle inequality");
    doc_variant(7,
        "      <inertia ixx=\"10\" ixy=\"20\" ixz=\"0\" iyy=\"10\" iyz=\"0\" izz=\"10\"/>");
    EXPECT("base inertia", MSD_ERR_INERTIA, 7, "link 'base': inertia is not physical");
    doc_variant(19,
        "      <inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\" msd_izx=\"0.5\"/>");
    EXPECT("asymmetric", MSD_ERR_INERTIA, 19, "inertia is not physical");
    doc_variant(14, "    <axis xyz=\"0 0 0\"/>");
    EXPECT("zero axis", MSD_ERR_AXIS, 14, "joint 'elbow': zero axis");
    doc_variant(13, "    <origin xyz=\"1 0 0\" msd_quat=\"2 0 0 0\"/>");
    EXPECT("msd_quat norm", MSD_ERR_QUATERNION, 13, "msd_quat is not a unit quaternion");
    doc_variant(13, "    <origin xyz=\"1 0 0\" rpy=\"0 0 0.1\" msd_quat=\"1 0 0 0\"/>");
    EXPECT("stale msd_quat", MSD_ERR_PARSE, 13, "msd_quat and rpy differ by 0.1 rad");
}

static void capacities_are_reported(void)
{
    char longname[MSD_NAME_MAX + 8];
    memset(longname, 'n', MSD_NAME_MAX);
    longname[MSD_NAME_MAX] = '\0';
    char line_text[256];
    snprintf(line_text, sizeof(line_text), "  <link name=\"%s\">", longname);
    doc_variant(16, line_text);
    EXPECT("long link name", MSD_ERR_CAPACITY, 16,
           "name 'nnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnn...' is longer than 47 bytes");
    longname[MSD_NAME_MAX - 1] = '\0'; /* exactly MSD_NAME_MAX - 1: accepted */
    snprintf(line_text, sizeof(line_text), "  <link name=\"%s\">", longname);
    doc_variant(16, line_text);
    char *child = strstr(d.text, "<child link=\"l1\"/>");
    CHECK(child != NULL);
    static char fixed_text[8192];
    snprintf(fixed_text, sizeof(fixed_text), "%.*s<child link=\"%s\"/>%s", (int)(child - d.text),
             d.text, longname, child + strlen("<child link=\"l1\"/>"));
    static msd_model m;
    CHECK_STATUS(load_text(fixed_text, &m, NULL), MSD_OK);
    CHECK(strcmp(m.link[0].body.name, longname) == 0);
    memset(longname, 'j', MSD_NAME_MAX);
    longname[MSD_NAME_MAX] = '\0';
    snprintf(line_text, sizeof(line_text), "  <joint name=\"%s\" type=\"revolute\">", longname);
    doc_variant(10, line_text);
    EXPECT("long joint name", MSD_ERR_CAPACITY, 10, "is longer than 47 bytes");
    /* too many attributes, too deep, too many links */
    doc_begin(&d);
    char many[2048] = "<gazebo";
    for (int i = 0; i <= MSD_URDF_MAX_ATTRS; ++i) {
        const size_t n = strlen(many);
        snprintf(many + n, sizeof(many) - n, " a%d=\"%d\"", i, i);
    }
    strcat(many, "/>");
    const int at = add(&d, "%s", many);
    doc_end(&d);
    char expect[64];
    snprintf(expect, sizeof(expect), "more than %d attributes", MSD_URDF_MAX_ATTRS);
    EXPECT("attributes", MSD_ERR_CAPACITY, at, expect);
    doc_begin(&d);
    int deep = 0;
    for (int i = 0; i < MSD_URDF_MAX_DEPTH; ++i) {
        deep = add(&d, "<gazebo>");
    }
    snprintf(expect, sizeof(expect), "nested deeper than %d", MSD_URDF_MAX_DEPTH);
    EXPECT("depth", MSD_ERR_CAPACITY, deep, expect);
    doc_begin(&d);
    int over = 0;
    for (int i = 0; i <= MSD_URDF_MAX_ELEMENTS; ++i) {
        over = add(&d, "<link name=\"l%d\"/>", i);
    }
    doc_end(&d);
    snprintf(expect, sizeof(expect), "more than %d <link> elements", MSD_URDF_MAX_ELEMENTS);
    EXPECT("links", MSD_ERR_CAPACITY, over, expect);
    /* too large an input: refused before it is read */
    expect_error("bytes", "<robot/>", (size_t)MSD_URDF_MAX_BYTES + 1, MSD_ERR_CAPACITY, 0,
                 "larger than MSD_URDF_MAX_BYTES");
    CHECK(MSD_URDF_CAPACITY_OK());
    CHECK_STATUS(msd_urdf_check_sizes(1), MSD_ERR_CAPACITY);
}

/* ---- messages: line ends, length, values (issue 12) ---- */

/* d.text with every LF replaced by eol, into out; its length. */
static size_t with_line_ends(const char *eol, char *out, size_t cap)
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

static void lf_crlf_and_cr_line_ends_give_the_same_error_lines(void)
{
    static char buf[1 << 16];
    static const char *const eols[3] = {"\n", "\r\n", "\r"};
    static const char *const names[3] = {"LF", "CR LF", "CR"};
    static const struct {
        int at;
        const char *text;
        msd_status st;
        int line;
        const char *msg;
    } cases[] = {
        {1, "hello", MSD_ERR_PARSE, 1, "text outside the <robot> element"},
        {5, "      <origin xyz=\"0 0 x\" rpy=\"0 0 0\"/>", MSD_ERR_PARSE, 5, "'x'"},
        {13, "    <origin xyz=\"1 0 0\" msd_quat=\"2 0 0 0\"/>", MSD_ERR_QUATERNION, 13,
         "msd_quat is not a unit quaternion"},
        /* a number on the third line of a value spread over lines: at its own line */
        {13, "    <origin xyz=\"1\n0\nx\" rpy=\"0 0 0\"/>", MSD_ERR_PARSE, 15, "'x'"},
        /* an attribute on the second line of a tag */
        {18, "      <mass\n value=\"nan\"/>", MSD_ERR_PARSE, 19, "'nan'"},
        /* an element check at the element's tag, even when the tag spans lines */
        {19, "      <inertia ixx=\"1\" ixy=\"0\"\n ixz=\"0\" iyy=\"1\"\n iyz=\"0\" izz=\"3\"/>",
         MSD_ERR_INERTIA, 19, "triangle inequality"},
        {22, "", MSD_ERR_PARSE, 23, "the input ends before </robot>"},
    };
    for (size_t c = 0; c < sizeof(cases) / sizeof(cases[0]); ++c) {
        for (int e = 0; e < 3; ++e) {
            doc_variant(cases[c].at, cases[c].text);
            const size_t n = with_line_ends(eols[e], buf, sizeof(buf));
            char what[64];
            snprintf(what, sizeof(what), "case %zu, %s", c, names[e]);
            expect_error(what, buf, n, cases[c].st, cases[c].line, cases[c].msg);
        }
    }
    /* LF CR is two line ends (LF, then a lone CR); CR LF is one */
    expect_error("LF CR", "<robot>\n\r\r\n<x", 13, MSD_ERR_PARSE, 4, "the input ends inside");
}

/* A CR LF inside an attribute value is one line end, hence one space (XML normalises line
 * ends first), like LF alone. */
static void crlf_in_a_value_is_one_space(void)
{
    static msd_model m;
    doc_variant2(3, "  <link name=\"ba\r\nse\">", 11, "    <parent link=\"ba se\"/>");
    msd_urdf_error e;
    CHECK_STATUS(msd_urdf_load_string(&parser, d.text, d.len, &m, &e), MSD_OK);
    CHECK_MSG(strcmp(m.base.name, "ba se") == 0, "'%s' (%s)", m.base.name, e.message);
}

/* Load doc d from the file at path; expect status st and the whole message want. */
static void expect_file_message(const char *path, msd_status st, const char *want)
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

/* The longest messages (three names of MSD_NAME_MAX - 1 bytes, a path shortened to 63 bytes,
 * a six-digit line, a quoted piece of input cut to 40 bytes) are whole, not cut. */
static void longest_messages_are_whole(void)
{
    /* a path of 320 bytes to TMP_FILE: shown as "..." and its last 60 bytes */
    static char path[400], label[80];
    size_t k = 0;
    for (int i = 0; i < 150; ++i) {
        path[k++] = '.';
        path[k++] = '/';
    }
    snprintf(path + k, sizeof(path) - k, "%s", TMP_FILE);
    snprintf(label, sizeof(label), "...%s", path + strlen(path) - 60);
    char base[MSD_NAME_MAX], j1[MSD_NAME_MAX], j2[MSD_NAME_MAX], l1[MSD_NAME_MAX],
        l2[MSD_NAME_MAX];
    char *const names[5] = {base, j1, j2, l1, l2};
    const char letters[5] = {'b', 'j', 'j', 'l', 'l'};
    for (int i = 0; i < 5; ++i) {
        memset(names[i], letters[i], MSD_NAME_MAX - 2);
        names[i][MSD_NAME_MAX - 2] = (char)('0' + i);
        names[i][MSD_NAME_MAX - 1] = '\0';
    }
    static char want[1024];
    size_t longest = 0;
    /* 1: serial chains only, three names, at line > 100000 */
    doc_begin(&d);
    for (int i = 0; i < 100000; ++i) {
        add(&d, "%s", "");
    }
    doc_link(&d, base, 100, 10, 10, 10);
    doc_joint(&d, j1, "revolute", base, l1, "xyz=\"0 1 0\"", "0 0 1");
    doc_link(&d, l1, 1, 1, 1, 1);
    int line = doc_joint(&d, j2, "revolute", base, l2, "xyz=\"0 -1 0\"", "0 0 1");
    doc_link(&d, l2, 1, 1, 1, 1);
    doc_end(&d);
    snprintf(want, sizeof(want),
             "%s:%d: serial chains only: the body of link '%s' carries joints '%s' and '%s'", label,
             line, base, j1, j2);
    longest = strlen(want);
    expect_file_message(path, MSD_ERR_TOPOLOGY, want);
    /* 2: a link that is the child of two joints, three names */
    doc_begin(&d);
    for (int i = 0; i < 100000; ++i) {
        add(&d, "%s", "");
    }
    doc_link(&d, base, 100, 10, 10, 10);
    doc_link(&d, l1, 1, 1, 1, 1);
    doc_joint(&d, j1, "revolute", base, l1, "xyz=\"0 1 0\"", "0 0 1");
    line = doc_joint(&d, j2, "fixed", base, l1, "xyz=\"0 1 0\"", "0 0 1");
    doc_end(&d);
    snprintf(want, sizeof(want), "%s:%d: link '%s' is the child of two joints, '%s' and '%s'",
             label, line, l1, j1, j2);
    longest = strlen(want) > longest ? strlen(want) : longest;
    expect_file_message(path, MSD_ERR_TOPOLOGY, want);
    /* 3: a bad number: the joint's name, the longest key, a 100-byte token cut to 40 bytes */
    char token[101];
    memset(token, '1', 30);
    memset(token + 30, 'x', 70);
    token[100] = '\0';
    doc_begin(&d);
    doc_link(&d, base, 100, 10, 10, 10);
    doc_joint(&d, j1, "revolute", base, l1, "xyz=\"0 1 0\"", "0 0 1");
    d.len -= strlen("  </joint>\n");
    d.lines -= 1;
    line = add(&d, "    <dynamics msd_spring_theta0=\"%s\"/>", token);
    add(&d, "  </joint>");
    doc_link(&d, l1, 1, 1, 1, 1);
    doc_end(&d);
    snprintf(want, sizeof(want),
             "%s:%d: joint '%s': <dynamics msd_spring_theta0>: '%.40s...' is not a finite "
             "decimal number",
             label, line, j1, token);
    longest = strlen(want) > longest ? strlen(want) : longest;
    expect_file_message(path, MSD_ERR_PARSE, want);
    /* 4: an unphysical inertia of a link with the longest name */
    doc_begin(&d);
    line = doc_link(&d, base, 1, 1, 1, 3) + 4;
    doc_end(&d);
    snprintf(want, sizeof(want),
             "%s:%d: link '%s': inertia is not physical (not positive definite, or breaks the "
             "triangle inequality)",
             label, line, base);
    longest = strlen(want) > longest ? strlen(want) : longest;
    expect_file_message(path, MSD_ERR_INERTIA, want);
    printf("    (longest message: %zu bytes; MSD_URDF_MESSAGE_MAX %d)\n", longest,
           MSD_URDF_MESSAGE_MAX);
    remove(TMP_FILE);
}

/* A piece of the input quoted in a message is cut to 40 bytes, at a UTF-8 character boundary,
 * and marked "..."; a byte that cannot be shown is named by its value. */
static void quoted_input_is_cut_visibly(void)
{
    char type[101], line_text[256];
    memset(type, 'h', 100);
    type[100] = '\0';
    snprintf(line_text, sizeof(line_text), "  <joint name=\"elbow\" type=\"%s\">", type);
    doc_variant(10, line_text);
    char want[128];
    snprintf(want, sizeof(want), "joint 'elbow': unknown type '%.40s...'", type);
    EXPECT("long type", MSD_ERR_PARSE, 10, want);
    /* a root element named "a" and 30 two-byte characters: byte 40 is inside a character */
    char root[80] = "a";
    for (int i = 0; i < 30; ++i) {
        strcat(root, "\xc3\xa9");
    }
    snprintf(line_text, sizeof(line_text), "<%s name=\"t\">", root);
    doc_variant(2, line_text);
    snprintf(want, sizeof(want), "the root element is <%.39s...>, not <robot>", root);
    EXPECT("cut inside a character", MSD_ERR_PARSE, 2, want);
    /* a byte >= 0x80 where an attribute must begin */
    doc_variant(16, "  <link name=\"l1\"\x80>");
    EXPECT("stray byte", MSD_ERR_PARSE, 16, "unexpected byte 0x80 in <link>");
    /* a long path cut inside a UTF-8 character starts at the next character */
    static char path[128], want_path[160];
    snprintf(path, sizeof(path), "no_such_dir_");
    for (int i = 0; i < 40; ++i) {
        strcat(path, "\xc3\xa9");
    }
    strcat(path, ".urdf");
    size_t from = strlen(path) - 60;
    CHECK(((unsigned char)path[from] & 0xC0u) == 0x80u); /* the plain cut splits a character */
    while (((unsigned char)path[from] & 0xC0u) == 0x80u) {
        ++from;
    }
    snprintf(want_path, sizeof(want_path), "...%s: cannot open the file for reading", path + from);
    static msd_model m;
    msd_urdf_error e;
    CHECK_STATUS(msd_urdf_load_file(&parser, path, &m, &e), MSD_ERR_IO);
    CHECK_MSG(strcmp(e.message, want_path) == 0, "'%s'", e.message);
}

/* Negative damping is refused at its attribute's line (and -0 is zero); a negative spring
 * is a valid msd model (msd_model_build accepts any finite k) and loads; the writer refuses
 * a model the reader would refuse. */
static void negative_damping_is_refused_and_negative_springs_load(void)
{
    doc_variant(14, "    <axis xyz=\"0 0 1\"/><dynamics damping=\"-0.5\"/>");
    EXPECT("negative damping", MSD_ERR_PARSE, 14, "joint 'elbow': negative damping -0.5");
    doc_variant(14, "    <axis xyz=\"0 0 1\"/><dynamics\n   damping=\"-1e-300\"/>");
    EXPECT("negative damping, next line", MSD_ERR_PARSE, 15, "negative damping -1e-300");
    static msd_model m, back;
    doc_variant(14, "    <axis xyz=\"0 0 1\"/><dynamics damping=\"-0\" msd_spring_k=\"-3\"/>");
    CHECK_STATUS(msd_urdf_load_string(&parser, d.text, d.len, &m, NULL), MSD_OK);
    CHECK(m.link[0].damper_c == 0.0 && m.link[0].spring_k == -3.0);
    size_t len = 0;
    CHECK_STATUS(msd_urdf_write_string(&m, "r", text, sizeof(text), &len), MSD_OK);
    CHECK_STATUS(msd_urdf_load_string(&parser, text, len, &back, NULL), MSD_OK);
    CHECK(memcmp(&m, &back, sizeof(m)) == 0);
    /* a model with a negative damper (msd_model_build takes it) is not written */
    msd_link links[MSD_MAX_LINKS];
    memcpy(links, m.link, sizeof(links[0]) * (size_t)m.n);
    links[0].damper_c = -0.5;
    CHECK_STATUS(msd_model_build(&back, &m.base, links, m.n), MSD_OK);
    memset(text, 0xA5, 64);
    len = 12345;
    CHECK_STATUS(msd_urdf_write_string(&back, "r", text, sizeof(text), &len), MSD_ERR_UNSUPPORTED);
    CHECK_STATUS(msd_urdf_write_string(&back, "r", NULL, 0, &len), MSD_ERR_UNSUPPORTED);
    CHECK(len == 12345 && (unsigned char)text[0] == 0xA5 && (unsigned char)text[63] == 0xA5);
    /* nor written to a file: an existing file keeps its content, no temporary is left */
    FILE *f = fopen(TMP_FILE, "wb");
    CHECK(f != NULL);
    if (f != NULL) {
        CHECK(fputs("old", f) >= 0);
        CHECK(fclose(f) == 0);
    }
    CHECK_STATUS(msd_urdf_write_file(&back, "r", TMP_FILE), MSD_ERR_UNSUPPORTED);
    f = fopen(TMP_FILE, "rb");
    CHECK(f != NULL);
    if (f != NULL) {
        char old[8] = {0};
        CHECK(fread(old, 1, sizeof(old), f) == 3 && memcmp(old, "old", 3) == 0);
        fclose(f);
    }
    f = fopen(TMP_FILE ".tmp", "rb");
    CHECK(f == NULL);
    if (f != NULL) {
        fclose(f);
    }
    remove(TMP_FILE);
}

/* Hex floats, inf, nan, overflow and underflow to zero are refused at file:line; subnormal
 * values (which the writer writes for models that hold them) and zeros with any exponent load. */
#define WHY_MALFORMED "is not a finite decimal number"
#define WHY_OVERFLOW "overflows a double"
#define WHY_UNDERFLOW "underflows to zero"
static void numbers_outside_decimal_doubles_are_refused_at_file_and_line(void)
{
    static const struct {
        const char *token, *why;
    } bad[] = {
        {"0x1p3", WHY_MALFORMED}, {"0X10", WHY_MALFORMED},  {"inf", WHY_MALFORMED},
        {"-inf", WHY_MALFORMED},  {"INF", WHY_MALFORMED},   {"infinity", WHY_MALFORMED},
        {"nan", WHY_MALFORMED},   {"-NaN", WHY_MALFORMED},  {"nan(1)", WHY_MALFORMED},
        {"1e999", WHY_OVERFLOW},  {"-1e999", WHY_OVERFLOW}, {"1e400", WHY_OVERFLOW},
        {"1e-400", WHY_UNDERFLOW}, {"-2e-324", WHY_UNDERFLOW},
    };
    char line_text[256], want[256];
    for (size_t i = 0; i < sizeof(bad) / sizeof(bad[0]); ++i) {
        snprintf(line_text, sizeof(line_text), "      <mass value=\"%s\"/>", bad[i].token);
        doc_variant(18, line_text);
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
        CHECK_STATUS(msd_urdf_load_file(&parser, TMP_FILE, &m, &e), MSD_ERR_PARSE);
        snprintf(want, sizeof(want), TMP_FILE ":18: link 'l1': <mass value>: '%s' ", bad[i].token);
        CHECK_MSG(e.line == 18 && strncmp(e.message, want, strlen(want)) == 0 &&
                      strstr(e.message, bad[i].why) != NULL,
                  "%s: '%s'", bad[i].token, e.message);
        CHECK(memcmp(&m, &prefilled, sizeof(m)) == 0);
        /* the same in the second of three numbers */
        snprintf(line_text, sizeof(line_text), "    <axis xyz=\"0 %s 1\"/>", bad[i].token);
        doc_variant(14, line_text);
        snprintf(want, sizeof(want), "joint 'elbow': <axis xyz>: '%s' ", bad[i].token);
        EXPECT(bad[i].token, MSD_ERR_PARSE, 14, want);
    }
    remove(TMP_FILE);
    /* a decimal number of 130 digits is more than any double needs */
    char digits[131];
    memset(digits, '1', 130);
    digits[130] = '\0';
    snprintf(line_text, sizeof(line_text), "      <mass value=\"%s\"/>", digits);
    doc_variant(18, line_text);
    EXPECT("130 digits", MSD_ERR_PARSE, 18, "...' is longer than the longest number accepted");
    static msd_model m;
    doc_variant(14, "    <axis xyz=\"0 0 1\"/><dynamics damping=\"1e-310\" "
                    "msd_spring_k=\"4.9406564584124654e-324\" msd_spring_theta0=\"0e-400\"/>");
    CHECK_STATUS(msd_urdf_load_string(&parser, d.text, d.len, &m, NULL), MSD_OK);
    CHECK(m.link[0].damper_c == 1e-310 && m.link[0].spring_k == 4.9406564584124654e-324);
    CHECK(m.link[0].spring_theta0 == 0.0);
}

/* The attribute at fault, not its element, gives the line of a value error. */
static void value_errors_are_at_the_attribute_line(void)
{
    doc_variant(18, "      <mass\n        value=\"-5\"/>");
    EXPECT("negative mass, next line", MSD_ERR_MASS, 19, "link 'l1': negative mass -5 kg");
    doc_variant(10, "  <joint name=\"elbow\"\n      type=\"prismatic\">");
    EXPECT("type, next line", MSD_ERR_UNSUPPORTED, 11, "type 'prismatic' not supported yet");
}

/* Sums that overflow only for the whole chain (three bodies of 0.6e308 kg, any two fine) are
 * reported at the joint where the chain from the base first fails, also when light links
 * follow it. */
static void chain_sums_that_overflow_name_their_joint(void)
{
    for (int tail = 0; tail <= 2; ++tail) {
        doc_begin(&d);
        doc_link(&d, "base", 0.6e308, 1, 1, 1);
        doc_joint(&d, "j1", "revolute", "base", "a", "xyz=\"0 0 0\"", "0 0 1");
        doc_link(&d, "a", 0.6e308, 1, 1, 1);
        const int line = doc_joint(&d, "j2", "revolute", "a", "b", "xyz=\"0 0 0\"", "0 0 1");
        doc_link(&d, "b", 0.6e308, 1, 1, 1);
        if (tail >= 1) {
            doc_joint(&d, "j3", "revolute", "b", "c", "xyz=\"0 0 0\"", "0 0 1");
            doc_link(&d, "c", 1, 1, 1, 1);
        }
        if (tail >= 2) {
            doc_joint(&d, "j4", "revolute", "c", "e", "xyz=\"0 0 0\"", "0 0 1");
            doc_link(&d, "e", 1, 1, 1, 1);
        }
        doc_end(&d);
        EXPECT("chain overflow", MSD_ERR_NONFINITE, line,
               "joint 'j2': the chain from the base to this joint: MSD_ERR_NONFINITE");
    }
}

static void null_arguments_are_refused(void)
{
    static msd_model m;
    msd_urdf_error e;
    CHECK_STATUS(msd_urdf_load_string(NULL, "x", 1, &m, &e), MSD_ERR_NULL);
    CHECK(e.status == MSD_ERR_NULL && e.message[0] != '\0');
    CHECK_STATUS(msd_urdf_load_string(&parser, NULL, 1, &m, NULL), MSD_ERR_NULL);
    CHECK_STATUS(msd_urdf_load_string(&parser, "x", 1, NULL, NULL), MSD_ERR_NULL);
    CHECK_STATUS(msd_urdf_load_file(&parser, NULL, &m, NULL), MSD_ERR_NULL);
    CHECK_STATUS(msd_urdf_write_string(NULL, "r", text, sizeof(text), NULL), MSD_ERR_NULL);
    CHECK_STATUS(msd_urdf_write_string(&prefilled, "r", NULL, 10, NULL), MSD_ERR_NULL);
    CHECK_STATUS(msd_urdf_write_file(&prefilled, "r", NULL), MSD_ERR_NULL);
    memset(&m, 0, sizeof(m));
    CHECK_STATUS(msd_urdf_write_string(&m, "r", text, sizeof(text), NULL), MSD_ERR_MODEL);
    CHECK_STATUS(msd_urdf_write_file(&m, "r", TMP_FILE), MSD_ERR_MODEL);
}

/* ---- XML subset ---- */

static void xml_subset_is_accepted(void)
{
    static msd_model m;
    /* BOM, CRLF, single quotes, spaces around '=', comments and PIs everywhere, CDATA in a
     * skipped element, references in names, a self-closing massless link fixed to the base */
    const char *xml =
        "\xEF\xBB\xBF<?xml version='1.0'?>\r\n"
        "<?xml-stylesheet href='x'?>\r\n"
        "<!-- <robot> in a comment -->\r\n"
        "<robot name = 'r&amp;d' >\r\n"
        "  <gazebo><plugin><![CDATA[ <not> &xml; ]]></plugin> text &lt; &#65;</gazebo>\r\n"
        "  <link name=\"b&#x41;se&#233;\" ><!-- c --><inertial ><mass value = \"7\" />\r\n"
        "    <inertia ixx='1' ixy='0' ixz='0' iyy='1' iyz='0' izz='1'/></inertial></link>\r\n"
        "  <link name='tool'/>\r\n"
        "  <joint name='t' type='fixed'><parent link='b&#x41;se&#233;'/><child link='tool'/></joint>\r\n"
        "  <joint name='&quot;j&apos;' type='continuous'>\r\n"
        "    <parent link=\"tool\"/><child link=\"l\"/><calibration rising='0'/>\r\n"
        "    <safety_controller k_velocity='1'/><dynamics damping='1'/></joint>\r\n"
        "  <link name='l'><inertial><mass value='1'/>\r\n"
        "    <inertia ixx='1' ixy='0' ixz='0' iyy='1' iyz='0' izz='1'/></inertial>\r\n"
        "    <collision><geometry><mesh filename='package://x.stl'/></geometry></collision></link>\r\n"
        "</robot >\r\n"
        "<!-- trailing comment -->\r\n";
    msd_urdf_error e;
    CHECK_STATUS(load_text(xml, &m, &e), MSD_OK);
    CHECK(m.n == 1);
    CHECK(strcmp(m.base.name, "bAse\xc3\xa9") == 0);
    CHECK(strcmp(m.link[0].joint_name, "\"j'") == 0);
    CHECK(m.link[0].axis[0] == 1.0 && m.link[0].damper_c == 1.0); /* axis default: x */
    CHECK(m.link[0].q[0] == 1.0 && m.link[0].b[0] == 0.0);        /* origin default */
    /* error lines count LF in CRLF files */
    static char bad[4096];
    snprintf(bad, sizeof(bad), "%s", xml);
    memcpy(strstr(bad, "damping='1'"), "damping='z'", 11);
    CHECK_STATUS(load_text(bad, &m, &e), MSD_ERR_PARSE);
    CHECK(e.line == 12);
}

static void numbers_do_not_depend_on_the_locale(void)
{
    static const char *const locales[] = {"de_DE.UTF-8", "de_DE.utf8", "fr_FR.UTF-8",
                                          "fr_FR.utf8", "ru_RU.UTF-8", "nl_NL.UTF-8"};
    const char *found = NULL;
    for (size_t i = 0; i < sizeof(locales) / sizeof(locales[0]) && found == NULL; ++i) {
        if (setlocale(LC_NUMERIC, locales[i]) != NULL) {
            char t[16];
            snprintf(t, sizeof(t), "%.1f", 0.5);
            found = t[1] == ',' ? locales[i] : NULL;
        }
    }
    if (found == NULL) {
        setlocale(LC_NUMERIC, "C");
        printf("    (no locale with a decimal comma installed: checked in the C locale only)\n");
    }
    static msd_model m1, m2;
    msd_state s;
    CHECK_STATUS(four_body_build(&m1, &s), MSD_OK);
    size_t len = 0;
    CHECK_STATUS(msd_urdf_write_string(&m1, "r", text, sizeof(text), &len), MSD_OK);
    CHECK(strstr(text, "0,5") == NULL && strstr(text, "500") != NULL);
    CHECK_STATUS(msd_urdf_load_string(&parser, text, len, &m2, NULL), MSD_OK);
    CHECK(memcmp(&m1, &m2, sizeof(m1)) == 0);
    CHECK_STATUS(load_text(arm3_urdf, &m2, NULL), MSD_OK);
    CHECK(m2.base.com[0] == 0.1 && m2.link[1].spring_theta0 == 0.1);
    setlocale(LC_NUMERIC, "C");
}

/* ---- files ---- */

static void write_file_then_load_file_gives_the_same_model(void)
{
    static msd_model m1, m2;
    tu_rng r = {5u};
    msd_body base;
    msd_link links[MSD_MAX_LINKS];
    tu_random_model(&r, MSD_MAX_LINKS, TU_AXES_MIXED, &base, links);
    CHECK_STATUS(msd_model_build(&m1, &base, links, MSD_MAX_LINKS), MSD_OK);
    remove(TMP_FILE);
    CHECK_STATUS(msd_urdf_write_file(&m1, "file", TMP_FILE), MSD_OK);
    FILE *f = fopen(TMP_FILE ".tmp", "rb");
    CHECK(f == NULL); /* renamed away */
    if (f != NULL) {
        fclose(f);
    }
    msd_urdf_error e;
    CHECK_STATUS(msd_urdf_load_file(&parser, TMP_FILE, &m2, &e), MSD_OK);
    CHECK(memcmp(&m1, &m2, sizeof(m1)) == 0);
    /* the file holds exactly what write_string writes */
    size_t len = 0;
    CHECK_STATUS(msd_urdf_write_string(&m1, "file", text, sizeof(text), &len), MSD_OK);
    f = fopen(TMP_FILE, "rb");
    CHECK(f != NULL);
    if (f != NULL) {
        const size_t n = fread(text2, 1, sizeof(text2), f);
        fclose(f);
        CHECK(n == len && memcmp(text, text2, n) == 0);
    }
    /* overwriting works; a directory that does not exist is an I/O error, nothing created */
    CHECK_STATUS(msd_urdf_write_file(&prefilled, "file", TMP_FILE), MSD_OK);
    CHECK_STATUS(msd_urdf_load_file(&parser, TMP_FILE, &m2, &e), MSD_OK);
    CHECK(m2.n == 3);
    CHECK_STATUS(msd_urdf_write_file(&m1, "file", "no_such_dir/x.urdf"), MSD_ERR_IO);
    CHECK(fopen("no_such_dir/x.urdf.tmp", "rb") == NULL);
    remove(TMP_FILE);
}

static void file_errors_name_the_file(void)
{
    static msd_model m;
    m = prefilled;
    msd_urdf_error e;
    CHECK_STATUS(msd_urdf_load_file(&parser, "no_such_file.urdf", &m, &e), MSD_ERR_IO);
    CHECK(e.status == MSD_ERR_IO && e.line == 0);
    CHECK(strcmp(e.message, "no_such_file.urdf: cannot open the file for reading") == 0);
    CHECK(memcmp(&m, &prefilled, sizeof(m)) == 0);
    /* the brief's example message, from a file */
    doc_variant(10, "  <joint name=\"elbow\" type=\"prismatic\">");
    FILE *f = fopen(TMP_FILE, "wb");
    CHECK(f != NULL);
    if (f == NULL) {
        return;
    }
    fwrite(d.text, 1, d.len, f);
    fclose(f);
    CHECK_STATUS(msd_urdf_load_file(&parser, TMP_FILE, &m, &e), MSD_ERR_UNSUPPORTED);
    CHECK(strcmp(e.message,
        TMP_FILE ":10: joint 'elbow': type 'prismatic' not supported yet") == 0);
    CHECK(e.line == 10);
    CHECK(memcmp(&m, &prefilled, sizeof(m)) == 0);
    /* a long path is shortened to its end */
    static char path[600];
    memset(path, 'd', 300);
    snprintf(path + 300, sizeof(path) - 300, "/robot.urdf");
    CHECK_STATUS(msd_urdf_load_file(&parser, path, &m, &e), MSD_ERR_IO);
    CHECK(strncmp(e.message, "...ddd", 6) == 0 && strstr(e.message,
        "dd/robot.urdf: cannot") != NULL);
    remove(TMP_FILE);
}

static void inputs_at_and_over_the_byte_capacity(void)
{
    static msd_model m;
    static char big[MSD_URDF_MAX_BYTES + 2];
    /* a valid document padded with a comment to exactly MSD_URDF_MAX_BYTES bytes */
    const char *head = "<robot name=\"r\"><link name=\"b\"><inertial><mass value=\"1\"/>"
                       "<inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/>"
                       "</inertial></link></robot>\n<!--";
    const size_t hn = strlen(head);
    memcpy(big, head, hn);
    memset(big + hn, ' ', MSD_URDF_MAX_BYTES - hn - 3);
    memcpy(big + MSD_URDF_MAX_BYTES - 3, "-->", 3);
    CHECK_STATUS(msd_urdf_load_string(&parser, big, MSD_URDF_MAX_BYTES, &m, NULL), MSD_OK);
    FILE *f = fopen(TMP_FILE, "wb");
    CHECK(f != NULL);
    if (f == NULL) {
        return;
    }
    fwrite(big, 1, MSD_URDF_MAX_BYTES, f);
    fclose(f);
    CHECK_STATUS(msd_urdf_load_file(&parser, TMP_FILE, &m, NULL), MSD_OK);
    /* one byte more */
    big[MSD_URDF_MAX_BYTES] = '\n';
    f = fopen(TMP_FILE, "wb");
    CHECK(f != NULL);
    if (f == NULL) {
        return;
    }
    fwrite(big, 1, MSD_URDF_MAX_BYTES + 1, f);
    fclose(f);
    m = prefilled;
    msd_urdf_error e;
    CHECK_STATUS(msd_urdf_load_file(&parser, TMP_FILE, &m, &e), MSD_ERR_CAPACITY);
    CHECK(strstr(e.message, TMP_FILE ": larger than MSD_URDF_MAX_BYTES") == e.message);
    CHECK(memcmp(&m, &prefilled, sizeof(m)) == 0);
    CHECK_STATUS(msd_urdf_load_string(&parser, big, MSD_URDF_MAX_BYTES + 1, &m, NULL),
                 MSD_ERR_CAPACITY);
    remove(TMP_FILE);
}

/* ---- hostile input ---- */

/* Load n bytes from a heap block of exactly n bytes, so that a read past the end is caught by
 * valgrind or a sanitizer. */
static msd_status load_exact(const char *x, size_t n, msd_model *m)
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

static void truncated_input_never_crashes_and_fails_until_complete(void)
{
    static msd_model m;
    /* the writer's output and the hand-written arm */
    size_t len = 0;
    CHECK_STATUS(msd_urdf_write_string(&prefilled, "cut", text, sizeof(text), &len), MSD_OK);
    const char *docs[2] = {text, arm3_urdf};
    for (int k = 0; k < 2; ++k) {
        const char *x = docs[k];
        const size_t n = strlen(x);
        const size_t complete = (size_t)(strstr(x, "</robot>") - x) + strlen("</robot>");
        int ok_early = 0, failed_late = 0;
        for (size_t cut = 0; cut <= n; ++cut) {
            m = prefilled;
            const msd_status s = load_exact(x, cut, &m);
            if (s == MSD_OK && cut < complete) {
                ++ok_early;
            }
            if (s != MSD_OK && cut >= complete) {
                ++failed_late;
            }
            if (s != MSD_OK) {
                CHECK(memcmp(&m, &prefilled, sizeof(m)) == 0);
            }
        }
        CHECK_MSG(ok_early == 0 && failed_late == 0, "doc %d: %d early OK, %d late failures", k,
                  ok_early, failed_late);
    }
}

static void mutated_input_never_crashes(void)
{
    static msd_model m;
    static char buf[1 << 14];
    const size_t n = strlen(arm3_urdf);
    tu_rng r = {99u};
    static const char alphabet[] = "<>/=\"'&;!?-[] \n\tx0.e#";
    int ok = 0;
    for (int it = 0; it < 4000; ++it) {
        memcpy(buf, arm3_urdf, n);
        size_t len = n;
        const int edits = 1 + (int)(tu_next(&r) % 4);
        for (int k = 0; k < edits; ++k) {
            const size_t at = (size_t)(tu_next(&r) % len);
            const uint64_t kind = tu_next(&r) % 4;
            const char c = (tu_next(&r) & 1) ? alphabet[tu_next(&r) % (sizeof(alphabet) - 1)]
                                            : (char)(tu_next(&r) & 0xff);
            if (kind == 0) {
                buf[at] = c; /* replace */
            } else if (kind == 1 && len > 1) {
                memmove(buf + at, buf + at + 1, len - at - 1); /* delete */
                --len;
            } else if (kind == 2 && len + 1 < sizeof(buf)) {
                memmove(buf + at + 1, buf + at, len - at); /* insert */
                buf[at] = c;
                ++len;
            } else {
                len = at + 1; /* cut */
            }
        }
        m = prefilled;
        const msd_status s = load_exact(buf, len, &m);
        if (s == MSD_OK) {
            ++ok;
            CHECK(m.n >= 0 && m.n <= 3 && msd_model_mass(&m) > 0.0);
        } else {
            CHECK(memcmp(&m, &prefilled, sizeof(m)) == 0);
        }
    }
    printf("    (%d of 4000 mutated documents still valid)\n", ok);
}

static void write_string_respects_the_buffer_size(void)
{
    static char buf[1 << 16];
    size_t need = 0, written = 0;
    CHECK_STATUS(msd_urdf_write_string(&prefilled, "b", NULL, 0, &need), MSD_OK);
    CHECK(need > 1000);
    for (size_t size = 0; size <= need + 1; size += size < 64 || size + 64 > need ? 1 : 97) {
        memset(buf, 0xA5, sizeof(buf));
        written = 12345;
        const msd_status s = msd_urdf_write_string(&prefilled, "b", buf, size, &written);
        if (size <= need) {
            CHECK_MSG(s == MSD_ERR_CAPACITY, "size %zu", size);
            CHECK(written == 12345);
            int untouched = 1;
            for (size_t i = 0; i < need + 16; ++i) {
                untouched = untouched && (unsigned char)buf[i] == 0xA5;
            }
            CHECK_MSG(untouched, "size %zu: buffer written", size);
        } else {
            CHECK_STATUS(s, MSD_OK);
            CHECK(written == need && buf[need] == '\0' && strlen(buf) == need);
            for (size_t i = need + 1; i < need + 16; ++i) {
                CHECK((unsigned char)buf[i] == 0xA5);
            }
        }
    }
}

/* ---- the example models ---- */

static void four_body_urdf_gives_the_four_body_model(void)
{
    static msd_model ref, m;
    msd_state s;
    CHECK_STATUS(four_body_build(&ref, &s), MSD_OK);
    msd_urdf_error e;
    CHECK_STATUS(msd_urdf_load_file(&parser, MODELS_DIR "four_body.urdf", &m, &e), MSD_OK);
    CHECK_MSG(e.status == MSD_OK, "%s", e.message);
    CHECK(strcmp(m.base.name, "base") == 0 && strcmp(m.link[2].joint_name, "joint3") == 0);
    /* bit for bit, names aside */
    memset(m.base.name, 0, MSD_NAME_MAX);
    for (int k = 0; k < m.n; ++k) {
        memset(m.link[k].body.name, 0, MSD_NAME_MAX);
        memset(m.link[k].joint_name, 0, MSD_NAME_MAX);
    }
    CHECK(memcmp(&m, &ref, sizeof(m)) == 0);
    /* and its rpy (for other tools) is the same rotation */
    static char stripped[8192];
    FILE *f = fopen(MODELS_DIR "four_body.urdf", "rb");
    CHECK(f != NULL);
    if (f == NULL) {
        return;
    }
    const size_t n = fread(stripped, 1, sizeof(stripped) - 1, f);
    fclose(f);
    stripped[n] = '\0';
    for (char *q = stripped; (q = strstr(q, "msd_quat=")) != NULL;) {
        memcpy(q, "ignored_", 8);
    }
    CHECK_STATUS(load_text(stripped, &m, &e), MSD_OK);
    for (int k = 0; k < 3; ++k) {
        CHECK(same_rotation(m.link[k].q, ref.link[k].q, 1e-15));
    }
}

/* A model steps; its momentum is conserved without loads. */
static void check_steps(const msd_model *m)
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

static void free_floating_7dof_urdf_is_a_plausible_arm(void)
{
    static msd_model m;
    msd_urdf_error e;
    CHECK_STATUS(msd_urdf_load_file(&parser, MODELS_DIR "free_floating_7dof.urdf", &m, &e),
                 MSD_OK);
    CHECK_MSG(e.status == MSD_OK, "%s", e.message);
    CHECK(m.n == 7);
    CHECK(strcmp(m.base.name, "bus") == 0 && m.base.mass == 1000.0);
    CHECK(m.mass_composite[0] > 1000.0);
    CHECK(m.mass_composite[1] > 50.0 && m.mass_composite[1] < 100.0); /* the arm: 66 kg */
    double reach = 0.0;
    for (int k = 1; k <= m.n; ++k) {
        CHECK_MSG(m.axis_kind[k] == (k % 2 ? MSD_AXIS_Z : MSD_AXIS_Y), "joint %d", k);
        if (k > 1) {
            reach += sqrt(dot3(m.link[k - 1].b, m.link[k - 1].b));
        }
    }
    CHECK(reach > 2.0 && reach < 3.0);
    /* joint 1 turns the arm's z axis onto the bus x axis */
    double R[3][3];
    tu_quat_matrix(m.link[0].q, R);
    CHECK_CLOSE(R[0][2], 1.0, 1e-15, 1.0);
    CHECK(strcmp(m.link[6].joint_name, "flange_roll_joint") == 0);
    check_steps(&m);
}

static void grapple_13_urdf_merges_its_tool_plate(void)
{
    static msd_model m;
    msd_urdf_error e;
    CHECK_STATUS(msd_urdf_load_file(&parser, MODELS_DIR "grapple_13.urdf", &m, &e), MSD_OK);
    CHECK_MSG(e.status == MSD_OK, "%s", e.message);
    if (MSD_MAX_LINKS < 13) {
        return;
    }
    CHECK(m.n == 13);
    CHECK(m.base.mass == 10000.0);
    double grapple = 0.0, dexterous = 0.0;
    for (int k = 2; k <= 6; ++k) {
        grapple += sqrt(dot3(m.link[k - 1].b, m.link[k - 1].b));
    }
    for (int k = 8; k <= 13; ++k) {
        dexterous += sqrt(dot3(m.link[k - 1].b, m.link[k - 1].b));
    }
    CHECK(grapple > 10.0 && grapple < 15.0);
    CHECK(dexterous > 2.0 && dexterous < 4.0);
    /* link 6 (wrist yaw, 110 kg) with the tool plate (80 kg) merged: com on z at
     * (110 (0.3) + 80 (0.6 + 0.15)) / 190 */
    const msd_body *wrist = &m.link[5].body;
    CHECK(strcmp(wrist->name, "grapple_wrist_yaw_link") == 0);
    CHECK_CLOSE(wrist->mass, 190.0, 1e-15, 1.0);
    CHECK_CLOSE(wrist->com[2], (110.0 * 0.3 + 80.0 * 0.75) / 190.0, 1e-15, 1.0);
    CHECK_CLOSE(wrist->com[0], 0.0, 1e-15, 1.0);
    /* the dexterous arm re-attached: at (0,0,0.6) + Rz(90) (0,0,0.3), turned 90 deg about z */
    const msd_link *dex = &m.link[6];
    CHECK(strcmp(dex->joint_name, "dex_shoulder_roll") == 0);
    CHECK_CLOSE(dex->b[2], 0.9, 1e-15, 1.0);
    CHECK_CLOSE(dex->b[0], 0.0, 1e-15, 1.0);
    const double qz[4] = {cos(PI / 4), 0.0, 0.0, sin(PI / 4)};
    CHECK(same_rotation(dex->q, qz, 1e-15));
    CHECK_CLOSE(msd_model_mass(&m), 10000.0 + 120 + 120 + 300 + 280 + 110 + 110 + 80 + 150, 1e-15,
                1.0);
    check_steps(&m);
}

int main(void)
{
    set_prefilled();
    RUN(round_trip_gives_identical_model_for_random_models);
    RUN(round_trip_keeps_names_and_awkward_values);
    RUN(writer_output_is_deterministic_and_has_one_entry_per_field);
    RUN(written_rpy_is_the_same_rotation_for_other_tools);
    RUN(three_link_arm_loads_with_hand_computed_fields);
    RUN(rpy_is_fixed_axis_roll_pitch_yaw);
    RUN(inertial_rpy_is_honoured);
    RUN(fixed_joint_merges_two_boxes_exactly);
    RUN(fixed_joint_merge_has_the_mass_matrix_of_the_rigid_assembly);
    RUN(fixed_joint_children_are_reattached_with_composed_origins);
    RUN(malformed_xml_is_a_parse_error_at_its_line);
    RUN(malformed_numbers_are_parse_errors);
    RUN(unsupported_constructs_are_reported);
    RUN(topology_errors_name_the_joint_or_link);
    RUN(too_many_moving_joints_is_a_link_count_error);
    RUN(missing_elements_and_attributes_are_reported);
    RUN(unphysical_mass_properties_are_reported_at_their_line);
    RUN(capacities_are_reported);
    RUN(lf_crlf_and_cr_line_ends_give_the_same_error_lines);
    RUN(crlf_in_a_value_is_one_space);
    RUN(longest_messages_are_whole);
    RUN(quoted_input_is_cut_visibly);
    RUN(negative_damping_is_refused_and_negative_springs_load);
    RUN(numbers_outside_decimal_doubles_are_refused_at_file_and_line);
    RUN(value_errors_are_at_the_attribute_line);
    RUN(chain_sums_that_overflow_name_their_joint);
    RUN(null_arguments_are_refused);
    RUN(xml_subset_is_accepted);
    RUN(numbers_do_not_depend_on_the_locale);
    RUN(write_file_then_load_file_gives_the_same_model);
    RUN(file_errors_name_the_file);
    RUN(inputs_at_and_over_the_byte_capacity);
    RUN(truncated_input_never_crashes_and_fails_until_complete);
    RUN(mutated_input_never_crashes);
    RUN(write_string_respects_the_buffer_size);
    RUN(four_body_urdf_gives_the_four_body_model);
    RUN(free_floating_7dof_urdf_is_a_plausible_arm);
    RUN(grapple_13_urdf_merges_its_tool_plate);
    return TU_RESULT();
}
