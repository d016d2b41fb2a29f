/* test_urdf_reader.c - URDF import (msd_urdf_load_string, msd_urdf_load_file): hand-computed
 * fields (rpy, inertial frames), fixed-joint merging and its dynamics, the accepted XML subset,
 * numbers independent of the locale, springs and dampers, and the example models in
 * models/. */
#define TMP_FILE "test_urdf_reader_tmp.urdf"
#include "test_urdf.h"

/* ---- hand-written URDF ---- */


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

/* CDATA is skipped inside the root element (even when it looks like elements), refused
 * outside it, and an unterminated one is reported where it starts. */
static void cdata_sections_are_skipped_inside_the_root_only(void)
{
    snprintf(cov_doc, sizeof(cov_doc),
             "<robot name=\"r\">\n<![CDATA[ <link name=\"ghost\"/> ]]>\n<link name=\"a\">" INERTIAL
             "</link>\n</robot>\n");
    msd_urdf_error e;
    CHECK_STATUS(cov_load(&e), MSD_OK);
    CHECK(cov_model.n == 0 && strcmp(cov_model.base.name, "a") == 0);
    snprintf(cov_doc, sizeof(cov_doc),
             "\n<![CDATA[x]]>\n<robot name=\"r\"><link name=\"a\">" INERTIAL "</link></robot>\n");
    cov_expect(MSD_ERR_PARSE, 2, "CDATA outside the <robot> element");
    snprintf(cov_doc, sizeof(cov_doc),
             "<robot name=\"r\">\n<link name=\"a\">" INERTIAL "</link>\n\n<![CDATA[ never ends\n"
             "</robot>\n");
    cov_expect(MSD_ERR_PARSE, 4, "unterminated CDATA section");
}

int main(void)
{
    set_prefilled();
    RUN(three_link_arm_loads_with_hand_computed_fields);
    RUN(rpy_is_fixed_axis_roll_pitch_yaw);
    RUN(inertial_rpy_is_honoured);
    RUN(fixed_joint_merges_two_boxes_exactly);
    RUN(fixed_joint_merge_has_the_mass_matrix_of_the_rigid_assembly);
    RUN(fixed_joint_children_are_reattached_with_composed_origins);
    RUN(negative_damping_is_refused_and_negative_springs_load);
    RUN(xml_subset_is_accepted);
    RUN(numbers_do_not_depend_on_the_locale);
    RUN(four_body_urdf_gives_the_four_body_model);
    RUN(free_floating_7dof_urdf_is_a_plausible_arm);
    RUN(grapple_13_urdf_merges_its_tool_plate);
    RUN(cdata_sections_are_skipped_inside_the_root_only);
    return TU_RESULT();
}
