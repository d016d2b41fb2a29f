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

/* ---- trees, prismatic joints, <mimic>, massless frames (issue 14) ---- */

/* The moving joints become links in the file's order when it lists parents first, else
 * reordered parents first: repeatedly the first joint of the file whose parent body is in
 * place (msd_urdf.h, LINK ORDER); parents from the joint graph, also through fixed joints. */
static void links_are_ordered_parents_first_keeping_the_file_order(void)
{
    static msd_model m;
    msd_urdf_error e;
    /* joints listed b2 (on b1), a1, b1, a2 (on a1): not parents first */
    doc_begin(&d);
    doc_link(&d, "base", 100, 10, 10, 10);
    doc_joint(&d, "jb2", "revolute", "b1", "b2", "xyz=\"0 0 0.5\"", "0 1 0");
    doc_joint(&d, "ja1", "revolute", "base", "a1", "xyz=\"0 1 0\"", "0 0 1");
    doc_joint(&d, "jb1", "revolute", "base", "b1", "xyz=\"0 -1 0\"", "0 0 1");
    doc_joint(&d, "ja2", "continuous", "a1", "a2", "xyz=\"0 0 0.5\"", "0 1 0");
    doc_link(&d, "a1", 1, 1, 1, 1);
    doc_link(&d, "a2", 2, 1, 1, 1);
    doc_link(&d, "b1", 3, 1, 1, 1);
    doc_link(&d, "b2", 4, 1, 1, 1);
    doc_end(&d);
    CHECK_STATUS(load_text(d.text, &m, &e), MSD_OK);
    CHECK_MSG(e.status == MSD_OK, "%s", e.message);
    const char *const want[4] = {"ja1", "jb1", "jb2", "ja2"};
    const char *const bodies[4] = {"a1", "b1", "b2", "a2"};
    const int parents[5] = {-1, 0, 0, 2, 1};
    CHECK(m.n == 4);
    for (int k = 1; k <= 4 && m.n == 4; ++k) {
        CHECK_MSG(strcmp(m.link[k - 1].joint_name, want[k - 1]) == 0, "link %d: %s", k,
                  m.link[k - 1].joint_name);
        CHECK_MSG(strcmp(m.link[k - 1].body.name, bodies[k - 1]) == 0, "body %d", k);
        CHECK_MSG(m.parent[k] == parents[k], "parent of %d: %d", k, m.parent[k]);
        CHECK(m.link[k - 1].type == MSD_JOINT_REVOLUTE);
    }
    CHECK(m.parent[0] == -1 && m.link[2].body.mass == 4.0 && m.link[3].body.mass == 2.0);
    /* a breadth-first file and a depth-first file are both kept as they are */
    for (int depth_first = 0; depth_first <= 1; ++depth_first) {
        doc_begin(&d);
        doc_link(&d, "base", 100, 10, 10, 10);
        if (depth_first) {
            doc_joint(&d, "ja1", "revolute", "base", "a1", "xyz=\"0 1 0\"", "0 0 1");
            doc_joint(&d, "ja2", "revolute", "a1", "a2", "xyz=\"0 0 0.5\"", "0 1 0");
            doc_joint(&d, "jb1", "revolute", "base", "b1", "xyz=\"0 -1 0\"", "0 0 1");
            doc_joint(&d, "jb2", "revolute", "b1", "b2", "xyz=\"0 0 0.5\"", "0 1 0");
        } else {
            doc_joint(&d, "ja1", "revolute", "base", "a1", "xyz=\"0 1 0\"", "0 0 1");
            doc_joint(&d, "jb1", "revolute", "base", "b1", "xyz=\"0 -1 0\"", "0 0 1");
            doc_joint(&d, "ja2", "revolute", "a1", "a2", "xyz=\"0 0 0.5\"", "0 1 0");
            doc_joint(&d, "jb2", "revolute", "b1", "b2", "xyz=\"0 0 0.5\"", "0 1 0");
        }
        doc_link(&d, "b2", 4, 1, 1, 1); /* link elements in any order */
        doc_link(&d, "a1", 1, 1, 1, 1);
        doc_link(&d, "b1", 3, 1, 1, 1);
        doc_link(&d, "a2", 2, 1, 1, 1);
        doc_end(&d);
        CHECK_STATUS(load_text(d.text, &m, &e), MSD_OK);
        const int p_df[5] = {-1, 0, 1, 0, 3}, p_bf[5] = {-1, 0, 0, 1, 2};
        const char *const n_df[4] = {"ja1", "ja2", "jb1", "jb2"};
        const char *const n_bf[4] = {"ja1", "jb1", "ja2", "jb2"};
        for (int k = 1; k <= 4 && m.n == 4; ++k) {
            CHECK(m.parent[k] == (depth_first ? p_df : p_bf)[k]);
            CHECK(strcmp(m.link[k - 1].joint_name, (depth_first ? n_df : n_bf)[k - 1]) == 0);
        }
        CHECK(m.n == 4 && m.chain == 0);
    }
    /* a branch through a fixed joint: the plate is part of the base, both joints on body 0,
     * the plate's joint at its composed origin */
    doc_begin(&d);
    doc_link(&d, "base", 100, 10, 10, 10);
    doc_joint(&d, "weld", "fixed", "base", "plate", "xyz=\"0 1 0\" rpy=\"0 0 1.5707963267948966\"",
              "0 0 1");
    doc_frame(&d, "plate");
    doc_joint(&d, "a", "revolute", "plate", "l", "xyz=\"0.5 0 0\"", "0 0 1");
    doc_link(&d, "l", 1, 1, 1, 1);
    doc_joint(&d, "b", "revolute", "base", "r", "xyz=\"0 -1 0\"", "0 0 1");
    doc_link(&d, "r", 1, 1, 1, 1);
    doc_end(&d);
    CHECK_STATUS(load_text(d.text, &m, &e), MSD_OK);
    CHECK(m.n == 2 && m.parent[1] == 0 && m.parent[2] == 0);
    CHECK(strcmp(m.link[0].joint_name, "a") == 0 && strcmp(m.link[1].joint_name, "b") == 0);
    CHECK_CLOSE(m.link[0].b[0], 0.0, 1e-15, 1.0);
    CHECK_CLOSE(m.link[0].b[1], 1.5, 1e-15, 1.0);
    CHECK(m.link[1].b[1] == -1.0);
}

/* The spacecraft with two arms: a bus carrying two 6-joint arms on fixed mounting
 * plates and a star tracker (a point mass on a sensor frame, merged into the bus). */
static void two_arm_spacecraft_urdf_is_a_tree_of_two_arms(void)
{
    static msd_model m;
    msd_urdf_error e;
    const msd_status s =
        msd_urdf_load_file(&parser, MODELS_DIR "two_arm_spacecraft.urdf", &m, &e);
    if (MSD_MAX_LINKS < 12) {
        CHECK_STATUS(s, MSD_ERR_LINK_COUNT);
        return;
    }
    CHECK_STATUS(s, MSD_OK);
    CHECK_MSG(e.status == MSD_OK, "%s", e.message);
    CHECK(msd_urdf_warning_count(&parser) == 0);
    CHECK(m.n == 12 && m.chain == 0 && m.parent[0] == -1);
    static const char *const joints[6] = {"shoulder_yaw", "shoulder_pitch", "elbow_pitch",
                                          "wrist_pitch", "wrist_yaw", "wrist_roll"};
    static const msd_axis_kind kinds[6] = {MSD_AXIS_Z, MSD_AXIS_Y, MSD_AXIS_Y, MSD_AXIS_Y, MSD_AXIS_Z,
                                           MSD_AXIS_X};
    for (int k = 1; k <= 12 && m.n == 12; ++k) {
        const int i = (k - 1) % 6;
        char name[64];
        snprintf(name, sizeof(name), "%s_%s", k <= 6 ? "left" : "right", joints[i]);
        CHECK_MSG(strcmp(m.link[k - 1].joint_name, name) == 0, "link %d: %s", k,
                  m.link[k - 1].joint_name);
        CHECK_MSG(m.parent[k] == (i == 0 ? 0 : k - 1), "parent of %d: %d", k, m.parent[k]);
        CHECK(m.link[k - 1].type == MSD_JOINT_REVOLUTE && m.link[k - 1].damper_c == 5.0);
        CHECK_MSG(m.axis_kind[k] == kinds[i], "axis of %d", k);
    }
    /* each shoulder at its plate (0.8, +-1.1, 0.5) + Rx(-+90) (0, 0, 0.1), turned with it */
    for (int side = 0; side < 2; ++side) {
        const msd_link *l = &m.link[side * 6];
        const double sign = side == 0 ? 1.0 : -1.0;
        CHECK_CLOSE(l->b[0], 0.8, 1e-15, 1.0);
        CHECK_CLOSE(l->b[1], sign * 1.2, 1e-15, 1.0);
        CHECK_CLOSE(l->b[2], 0.5, 1e-15, 1.0);
        double R[3][3], Rq[3][3];
        rpy_matrix(-sign * PI / 2, 0, 0, R);
        tu_quat_matrix(l->q, Rq);
        for (int i = 0; i < 9; ++i) {
            CHECK_CLOSE(Rq[i / 3][i % 3], R[i / 3][i % 3], 1e-15, 1.0);
        }
    }
    /* the bus with its star tracker (0.5 kg at (0.6, 0.4, 0.9)) merged */
    const double cb[3] = {0.02, 0.0, 0.05}, ct[3] = {0.6, 0.4, 0.9};
    double c[3], dB[3], dT[3];
    for (int i = 0; i < 3; ++i) {
        c[i] = (1500.0 * cb[i] + 0.5 * ct[i]) / 1500.5;
        dB[i] = cb[i] - c[i];
        dT[i] = ct[i] - c[i];
        CHECK_CLOSE(m.base.com[i], c[i], 1e-14, 1.0);
    }
    CHECK(strcmp(m.base.name, "bus") == 0 && m.base.mass == 1500.5);
    const double Ixx = 900.0 + 1500.0 * (dB[1] * dB[1] + dB[2] * dB[2]) +
                       0.5 * (dT[1] * dT[1] + dT[2] * dT[2]);
    const double Ixy = -1500.0 * dB[0] * dB[1] - 0.5 * dT[0] * dT[1];
    CHECK_CLOSE(m.base.inertia[0][0], Ixx, 1e-14, 1.0);
    CHECK_CLOSE(m.base.inertia[0][1], Ixy, 1e-13, 1.0);
    CHECK_CLOSE(msd_model_mass(&m), 1500.5 + 2 * (12 + 18 + 15 + 8 + 7 + 25), 1e-15, 1.0);
    check_steps(&m);
}

/* The arm whose gripper has prismatic fingers, the second mimicking the first: it
 * loads with both fingers on the hand (merged into link 7 with its flange, camera and tool
 * frame) and a warning naming both joints; with mimic_error it is an error; without the
 * fingers' <inertial> it is refused, naming the finger. */
static void arm7_gripper_urdf_has_prismatic_fingers_and_a_mimic_warning(void)
{
    static msd_model m;
    static char file[1 << 16];
    msd_urdf_error e;
    const char *path = MODELS_DIR "arm7_gripper.urdf";
    CHECK(read_text_file(path, file, sizeof(file)) > 0);
    if (MSD_MAX_LINKS < 9) {
        CHECK_STATUS(msd_urdf_load_file(&parser, path, &m, &e), MSD_ERR_LINK_COUNT);
        return;
    }
    CHECK_STATUS(msd_urdf_load_file(&parser, path, &m, &e), MSD_OK);
    CHECK_MSG(e.status == MSD_OK, "%s", e.message);
    CHECK(m.n == 9);
    for (int k = 1; k <= 7 && m.n == 9; ++k) {
        CHECK(m.parent[k] == k - 1 && m.link[k - 1].type == MSD_JOINT_REVOLUTE);
        CHECK(m.axis_kind[k] == MSD_AXIS_Z && m.link[k - 1].damper_c == 0.1);
    }
    CHECK(m.parent[8] == 7 && m.parent[9] == 7);
    const msd_link *f1 = &m.link[7], *f2 = &m.link[8];
    CHECK(strcmp(f1->joint_name, "finger_joint1") == 0 && strcmp(f1->body.name, "left_finger") == 0);
    CHECK(strcmp(f2->joint_name, "finger_joint2") == 0 && strcmp(f2->body.name, "right_finger") == 0);
    CHECK(f1->type == MSD_JOINT_PRISMATIC && f2->type == MSD_JOINT_PRISMATIC);
    CHECK(f1->axis[0] == 0.0 && f1->axis[1] == 1.0 && f1->axis[2] == 0.0);
    CHECK(f2->axis[0] == 0.0 && f2->axis[1] == -1.0 && f2->axis[2] == 0.0);
    CHECK(f1->damper_c == 0.3 && f1->body.mass == 0.015);
    /* the fingers on the hand: (0, 0, 0.107) + Rz(-45 deg) (0, 0, 0.0584), turned with it */
    CHECK_CLOSE(f2->b[2], 0.107 + 0.0584, 1e-15, 1.0);
    CHECK(f2->b[0] == 0.0 && f2->b[1] == 0.0);
    const double qz[4] = {cos(PI / 8), 0.0, 0.0, -sin(PI / 8)};
    CHECK(same_rotation(f1->q, qz, 1e-16) && same_rotation(f2->q, qz, 1e-16));
    /* link 7 carries the flange, the hand and the camera: 0.5 + 0.7 + 0.05 kg */
    CHECK_CLOSE(m.link[6].body.mass, 1.25, 1e-15, 1.0);
    CHECK(strcmp(m.link[6].body.name, "arm_link7") == 0);
    CHECK(strcmp(m.base.name, "platform") == 0 && m.base.mass == 43.0);
    /* the warning, at the <mimic> line */
    const int mimic_line = line_of(file, "<mimic");
    char want[MSD_URDF_MESSAGE_MAX];
    snprintf(want, sizeof(want),
             "%s:%d: joint 'finger_joint2' mimics joint 'finger_joint1': loaded as an "
             "independent joint", path, mimic_line);
    CHECK(mimic_line > 0 && msd_urdf_warning_count(&parser) == 1);
    const char *w = msd_urdf_warning(&parser, 0);
    CHECK_MSG(w != NULL && strcmp(w, want) == 0, "warning '%s'", w != NULL ? w : "(null)");
    CHECK(msd_urdf_warning(&parser, 1) == NULL);
    /* an error with the option, the model untouched */
    msd_urdf_options opt;
    memset(&opt, 0, sizeof(opt));
    opt.mimic_error = 1;
    m = prefilled;
    CHECK_STATUS(msd_urdf_load_file_opt(&parser, path, &opt, &m, &e), MSD_ERR_UNSUPPORTED);
    snprintf(want, sizeof(want),
             "%s:%d: joint 'finger_joint2' mimics joint 'finger_joint1': an error with the "
             "option mimic_error", path, mimic_line);
    CHECK_MSG(strcmp(e.message, want) == 0, "'%s'", e.message);
    CHECK(e.line == mimic_line && memcmp(&m, &prefilled, sizeof(m)) == 0);
    CHECK(msd_urdf_warning_count(&parser) == 0);
    CHECK_STATUS(msd_urdf_load_string_opt(&parser, file, strlen(file), &opt, &m, &e),
                 MSD_ERR_UNSUPPORTED);
    opt.mimic_error = 0;
    CHECK_STATUS(msd_urdf_load_string_opt(&parser, file, strlen(file), &opt, &m, &e), MSD_OK);
    CHECK(m.n == 9 && msd_urdf_warning_count(&parser) == 1);
    /* a finger without <inertial> is refused, as MuJoCo refuses it */
    char *finger = strstr(file, "<link name=\"right_finger\">");
    CHECK(finger != NULL);
    if (finger != NULL) {
        const int line = line_of(file, "<link name=\"right_finger\">");
        memcpy(strstr(finger, "<inertial>"), "<!--inert", 9);
        memcpy(strstr(finger, "</inertial>"), "</inert-->", 10);
        char what[160];
        snprintf(what, sizeof(what),
                 "line %d: link 'right_finger' has no <inertial>: joint 'finger_joint2' would "
                 "move nothing", line);
        expect_error("finger without inertial", file, strlen(file), MSD_ERR_MISSING, line, what);
    }
    CHECK_STATUS(msd_urdf_load_file(&parser, path, &m, &e), MSD_OK);
    check_steps(&m);
}

/* A bus with a prismatic boom (damping as given) carrying a hinged plate. */
static void boom_doc(const char *damping)
{
    char extra[256];
    snprintf(extra, sizeof(extra),
             "<limit lower=\"0\" upper=\"4\" effort=\"10\" velocity=\"0.01\"/><dynamics "
             "damping=\"%s\" friction=\"1\" msd_spring_k=\"100\" msd_spring_theta0=\"0.5\"/>",
             damping);
    doc_begin(&d);
    doc_link(&d, "bus", 500, 50, 60, 70);
    doc_joint_with(&d, "boom", "prismatic", "bus", "tip",
                   "xyz=\"0.5 0 1\" rpy=\"0 0 1.5707963267948966\"", "0 0 2", extra);
    doc_link(&d, "tip", 3, 0.5, 0.5, 0.1);
    doc_joint(&d, "tip_hinge", "revolute", "tip", "plate", "xyz=\"0 0 0.1\"", "1 0 0");
    doc_link(&d, "plate", 1, 0.1, 0.1, 0.1);
    doc_end(&d);
}

/* type="prismatic": b, q and the slide axis as a revolute joint's, the type, the damper in
 * N s/m, springs; <limit> and friction ignored. */
static void prismatic_joints_load_as_prismatic_links(void)
{
    static msd_model m;
    msd_urdf_error e;
    boom_doc("4");
    CHECK_STATUS(load_text(d.text, &m, &e), MSD_OK);
    CHECK_MSG(e.status == MSD_OK, "%s", e.message);
    CHECK(m.n == 2 && m.chain == 1);
    const msd_link *l = &m.link[0];
    CHECK(l->type == MSD_JOINT_PRISMATIC && m.link[1].type == MSD_JOINT_REVOLUTE);
    CHECK(l->axis[0] == 0.0 && l->axis[1] == 0.0 && l->axis[2] == 1.0);
    CHECK(l->b[0] == 0.5 && l->b[1] == 0.0 && l->b[2] == 1.0);
    const double qz[4] = {cos(PI / 4), 0.0, 0.0, sin(PI / 4)};
    CHECK(same_rotation(l->q, qz, 1e-16));
    CHECK(l->damper_c == 4.0 && l->spring_k == 100.0 && l->spring_theta0 == 0.5);
    CHECK(strcmp(l->joint_name, "boom") == 0 && strcmp(l->body.name, "tip") == 0);
    /* a negative damping is refused in the joint's units */
    boom_doc("-4");
    EXPECT("negative prismatic damping", MSD_ERR_PARSE, 15,
           "joint 'boom': negative damping -4 N s/m (a joint damper dissipates energy)");
    /* a zero slide axis */
    boom_doc("4");
    memcpy(strstr(d.text, "<axis xyz=\"0 0 2\"/>"), "<axis xyz=\"0 0 0\"/>", 19);
    EXPECT("zero prismatic axis", MSD_ERR_AXIS, 14, "joint 'boom': zero axis");
}

/* <mimic> on a fixed joint is ignored; on moving joints every one is a warning (counted, the
 * first MSD_URDF_MAX_WARNINGS kept, in the order of the file); a load starts with none. */
static void mimic_warnings_are_counted_and_kept(void)
{
    static msd_model m;
    msd_urdf_error e;
    doc_begin(&d);
    doc_link(&d, "base", 100, 10, 10, 10);
    doc_joint_with(&d, "weld", "fixed", "base", "camera", "xyz=\"0 0 1\"", "1 0 0",
                   "<mimic joint=\"no_such_joint\"/>");
    doc_link(&d, "camera", 0.5, 0.01, 0.01, 0.01);
    doc_end(&d);
    CHECK_STATUS(load_text(d.text, &m, &e), MSD_OK);
    CHECK(m.n == 0 && msd_urdf_warning_count(&parser) == 0 && msd_urdf_warning(&parser, 0) == NULL);
    msd_urdf_options strict;
    memset(&strict, 0, sizeof(strict));
    strict.mimic_error = 1; /* not an error either: the fixed joint moves nothing */
    CHECK_STATUS(msd_urdf_load_string_opt(&parser, d.text, d.len, &strict, &m, &e), MSD_OK);
    /* fingers 1..n on the base, each mimicking the one before */
    const int count = MSD_URDF_MAX_WARNINGS + 3 <= MSD_MAX_LINKS ? MSD_URDF_MAX_WARNINGS + 3
                                                                 : MSD_MAX_LINKS;
    int lines[MSD_MAX_LINKS];
    doc_begin(&d);
    doc_link(&d, "base", 100, 10, 10, 10);
    for (int k = 1; k <= count; ++k) {
        char name[16], child[16], mimic[64];
        snprintf(name, sizeof(name), "f%d", k);
        snprintf(child, sizeof(child), "l%d", k);
        snprintf(mimic, sizeof(mimic), "<mimic joint=\"f%d\" multiplier=\"-1\"/>", k == 1 ? count : k - 1);
        lines[k - 1] = doc_joint_with(&d, name, k % 2 ? "prismatic" : "revolute", "base", child,
                                      "xyz=\"0 0 1\"", "1 0 0", mimic) + 5;
        doc_link(&d, child, 1, 1, 1, 1);
    }
    doc_end(&d);
    CHECK_STATUS(load_text(d.text, &m, &e), MSD_OK);
    CHECK(m.n == count && msd_urdf_warning_count(&parser) == count);
    for (int i = 0; i < count; ++i) {
        const char *w = msd_urdf_warning(&parser, i);
        if (i >= MSD_URDF_MAX_WARNINGS) {
            CHECK(w == NULL);
            continue;
        }
        char want[128];
        snprintf(want, sizeof(want),
                 "line %d: joint 'f%d' mimics joint 'f%d': loaded as an independent joint",
                 lines[i], i + 1, i == 0 ? count : i);
        CHECK_MSG(w != NULL && strcmp(w, want) == 0, "warning %d: '%s'", i, w != NULL ? w : "");
    }
    CHECK(msd_urdf_warning(&parser, -1) == NULL && msd_urdf_warning(&parser, count) == NULL);
    CHECK(msd_urdf_warning(NULL, 0) == NULL && msd_urdf_warning_count(NULL) == 0);
    /* a load refused for its arguments keeps them; the next load starts afresh */
    CHECK_STATUS(msd_urdf_load_string(&parser, NULL, 0, &m, &e), MSD_ERR_NULL);
    CHECK(msd_urdf_warning_count(&parser) == count);
    CHECK_STATUS(load_text(arm3_urdf, &m, &e), MSD_OK);
    CHECK(msd_urdf_warning_count(&parser) == 0 && msd_urdf_warning(&parser, 0) == NULL);
    /* a failed load keeps the warnings up to its error */
    doc_begin(&d);
    doc_link(&d, "base", 100, 10, 10, 10);
    const int mimic_line = doc_joint_with(&d, "a", "revolute", "base", "l", "xyz=\"0 0 1\"",
                                          "1 0 0", "<mimic joint=\"b\"/>") + 5;
    doc_link(&d, "l", 1, 1, 1, 1);
    doc_joint(&d, "b", "revolute", "base", "r", "xyz=\"0 0 1\"", "0 0 0");
    doc_link(&d, "r", 1, 1, 1, 1);
    doc_end(&d);
    CHECK_STATUS(load_text(d.text, &m, &e), MSD_ERR_AXIS);
    CHECK(msd_urdf_warning_count(&parser) == 1);
    char want[128];
    snprintf(want, sizeof(want), "line %d: joint 'a' mimics joint 'b'", mimic_line);
    CHECK(msd_urdf_warning(&parser, 0) != NULL &&
          strncmp(msd_urdf_warning(&parser, 0), want, strlen(want)) == 0);
}

/* A two-axis gimbal whose inner frames are massless (no <inertial>; an <inertial> of mass 0
 * with a centre of mass) loads: zero bodies, the com kept, where the dish beyond carries
 * mass; beside it an arm, as a tree. */
static void gimbal_with_massless_inner_frames_loads(void)
{
    static msd_model m;
    msd_urdf_error e;
    doc_begin(&d);
    doc_link(&d, "bus", 800, 80, 90, 100);
    doc_joint(&d, "azimuth", "continuous", "bus", "yoke", "xyz=\"0 0 1\"", "0 0 1");
    doc_frame(&d, "yoke");
    doc_joint(&d, "elevation", "revolute", "yoke", "cradle", "xyz=\"0 0 0.2\"", "0 1 0");
    doc_zero_link(&d, "cradle", "0.1 -0.2 0.3");
    doc_joint(&d, "dish_mount", "fixed", "cradle", "dish", "xyz=\"0 0 0.3\"", "1 0 0");
    doc_link(&d, "dish", 20, 2, 2, 3.5);
    doc_joint(&d, "arm", "revolute", "bus", "arm_link", "xyz=\"1 0 0\"", "1 0 0");
    doc_link(&d, "arm_link", 10, 0.1, 1, 1);
    doc_end(&d);
    CHECK_STATUS(load_text(d.text, &m, &e), MSD_OK);
    CHECK_MSG(e.status == MSD_OK, "%s", e.message);
    CHECK(m.n == 3 && m.parent[1] == 0 && m.parent[2] == 1 && m.parent[3] == 0);
    const msd_body *yoke = &m.link[0].body, *cradle = &m.link[1].body;
    static const double zero9[9];
    CHECK(yoke->mass == 0.0 && memcmp(yoke->inertia, zero9, sizeof(zero9)) == 0);
    CHECK(yoke->com[0] == 0.0 && yoke->com[1] == 0.0 && yoke->com[2] == 0.0);
    CHECK(strcmp(yoke->name, "yoke") == 0);
    /* the cradle with the dish merged: mass 20, com (0.1, 0, 0.3) from the dish alone */
    CHECK(cradle->mass == 20.0 && strcmp(cradle->name, "cradle") == 0);
    CHECK_CLOSE(cradle->com[0], 0.1, 1e-15, 1.0);
    CHECK_CLOSE(cradle->com[2], 0.3, 1e-15, 1.0);
    /* without the dish the cradle is a zero body with its com, and the gimbal moves nothing */
    doc_begin(&d);
    doc_link(&d, "bus", 800, 80, 90, 100);
    doc_joint(&d, "azimuth", "continuous", "bus", "yoke", "xyz=\"0 0 1\"", "0 0 1");
    doc_frame(&d, "yoke");
    doc_joint(&d, "elevation", "revolute", "yoke", "cradle", "xyz=\"0 0 0.2\"", "0 1 0");
    doc_zero_link(&d, "cradle", "0.1 -0.2 0.3");
    doc_joint(&d, "roll", "revolute", "cradle", "dish", "xyz=\"0 0 0.3\"", "1 0 0");
    doc_link(&d, "dish", 20, 2, 2, 3.5);
    doc_end(&d);
    CHECK_STATUS(load_text(d.text, &m, &e), MSD_OK);
    CHECK_MSG(e.status == MSD_OK, "%s", e.message);
    CHECK(m.n == 3 && m.chain == 1);
    CHECK(m.link[1].body.mass == 0.0 && m.link[1].body.com[0] == 0.1 &&
          m.link[1].body.com[1] == -0.2 && m.link[1].body.com[2] == 0.3);
    CHECK(memcmp(m.link[1].body.inertia, zero9, sizeof(zero9)) == 0);
    CHECK(m.link[2].body.mass == 20.0);
    check_steps(&m);
}

/* A point mass or a small body (its inertia alone not physical) on a fixed sensor frame is
 * merged before the check: the merged body is what must be physical. */
static void point_mass_on_a_fixed_sensor_frame_is_merged_before_the_check(void)
{
    static msd_model m;
    msd_urdf_error e;
    /* a (2 kg, diag(1, 2, 3), com 0) with a 0.1 kg point mass at (0.5, 0, 0) on its sensor
     * frame: m = 2.1, c = (0.05/2.1, 0, 0), Iyy = 2 + 2 c^2 + 0.1 (0.5 - c)^2, Izz likewise */
    doc_begin(&d);
    add(&d, "  <link name=\"a\"><inertial><mass value=\"2\"/>");
    add(&d, "    <inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"2\" iyz=\"0\" izz=\"3\"/></inertial></link>");
    doc_joint(&d, "sensor_mount", "fixed", "a", "sensor", "xyz=\"0.5 0 0\" rpy=\"0.3 0.2 0.1\"", "1 0 0");
    add(&d, "  <link name=\"sensor\"><inertial><mass value=\"0.1\"/>");
    add(&d, "    <inertia ixx=\"0\" ixy=\"0\" ixz=\"0\" iyy=\"0\" iyz=\"0\" izz=\"0\"/></inertial></link>");
    doc_end(&d);
    CHECK_STATUS(load_text(d.text, &m, &e), MSD_OK);
    CHECK_MSG(e.status == MSD_OK, "%s", e.message);
    const double c = 0.05 / 2.1;
    CHECK(m.n == 0 && m.base.mass == 2.1);
    CHECK_CLOSE(m.base.com[0], c, 1e-15, 1.0);
    CHECK_CLOSE(m.base.inertia[0][0], 1.0, 1e-15, 1.0);
    CHECK_CLOSE(m.base.inertia[1][1], 2.0 + 2.0 * c * c + 0.1 * (0.5 - c) * (0.5 - c), 1e-15, 1.0);
    CHECK_CLOSE(m.base.inertia[2][2], 3.0 + 2.0 * c * c + 0.1 * (0.5 - c) * (0.5 - c), 1e-15, 1.0);
    /* a small body breaking the triangle inequality alone (1, 1, 3 mg m^2) on a moving link */
    doc_begin(&d);
    doc_link(&d, "base", 100, 10, 10, 10);
    doc_joint(&d, "j", "revolute", "base", "l", "xyz=\"1 0 0\"", "0 0 1");
    doc_link(&d, "l", 1, 0.1, 0.1, 0.1);
    doc_joint(&d, "imu_mount", "fixed", "l", "imu", "xyz=\"0.2 0 0\"", "1 0 0");
    doc_link(&d, "imu", 0.01, 1e-6, 1e-6, 3e-6);
    doc_end(&d);
    CHECK_STATUS(load_text(d.text, &m, &e), MSD_OK);
    CHECK_MSG(e.status == MSD_OK, "%s", e.message);
    CHECK(m.n == 1 && m.link[0].body.mass == 1.01);
    /* a point mass alone is not a body: on a moving leaf, or on a massless frame */
    doc_begin(&d);
    doc_link(&d, "base", 100, 10, 10, 10);
    doc_joint(&d, "j", "revolute", "base", "l", "xyz=\"1 0 0\"", "0 0 1");
    const int line = add(&d, "  <link name=\"l\"><inertial><mass value=\"0.1\"/>");
    add(&d, "    <inertia ixx=\"0\" ixy=\"0\" ixz=\"0\" iyy=\"0\" iyz=\"0\" izz=\"0\"/></inertial></link>");
    doc_end(&d);
    EXPECT("point mass on a moving link", MSD_ERR_INERTIA, line + 1,
           "link 'l': inertia is not physical");
    doc_begin(&d);
    doc_link(&d, "base", 100, 10, 10, 10);
    doc_joint(&d, "j", "revolute", "base", "frame", "xyz=\"1 0 0\"", "0 0 1");
    doc_frame(&d, "frame");
    doc_joint(&d, "f", "fixed", "frame", "pm", "xyz=\"0.1 0 0\"", "0 0 1");
    add(&d, "  <link name=\"pm\"><inertial><mass value=\"0.1\"/>");
    const int pm_line = add(&d, "    <inertia ixx=\"0\" ixy=\"0\" ixz=\"0\" iyy=\"0\" iyz=\"0\" "
                                "izz=\"0\"/></inertial></link>");
    doc_end(&d);
    EXPECT("point mass on a massless frame", MSD_ERR_INERTIA, pm_line,
           "link 'pm': inertia is not physical");
    /* two point masses merged are still not physical (a line of mass) */
    doc_begin(&d);
    doc_link(&d, "base", 100, 10, 10, 10);
    doc_joint(&d, "j", "revolute", "base", "frame", "xyz=\"1 0 0\"", "0 0 1");
    add(&d, "  <link name=\"frame\"><inertial><mass value=\"0.1\"/>");
    const int f_line = add(&d, "    <inertia ixx=\"0\" ixy=\"0\" ixz=\"0\" iyy=\"0\" iyz=\"0\" "
                               "izz=\"0\"/></inertial></link>");
    doc_joint(&d, "f", "fixed", "frame", "pm", "xyz=\"0.1 0 0\"", "0 0 1");
    add(&d, "  <link name=\"pm\"><inertial><mass value=\"0.1\"/>");
    add(&d, "    <inertia ixx=\"0\" ixy=\"0\" ixz=\"0\" iyy=\"0\" iyz=\"0\" izz=\"0\"/></inertial></link>");
    doc_end(&d);
    EXPECT("two point masses", MSD_ERR_INERTIA, f_line,
           "link 'frame': the inertia of the merged body is not physical");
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
    RUN(links_are_ordered_parents_first_keeping_the_file_order);
    RUN(two_arm_spacecraft_urdf_is_a_tree_of_two_arms);
    RUN(arm7_gripper_urdf_has_prismatic_fingers_and_a_mimic_warning);
    RUN(prismatic_joints_load_as_prismatic_links);
    RUN(mimic_warnings_are_counted_and_kept);
    RUN(gimbal_with_massless_inner_frames_loads);
    RUN(point_mass_on_a_fixed_sensor_frame_is_merged_before_the_check);
    return TU_RESULT();
}
