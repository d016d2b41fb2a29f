/* test_urdf_writer.c - URDF export (msd_urdf_write_string, msd_urdf_write_file): exact round
 * trips of random models and of names and awkward values, deterministic output with one entry
 * per field, an rpy other tools read as the same rotation, files, the buffer size respected,
 * character references of every UTF-8 length, and the writer's file errors. */
#define TMP_FILE "test_urdf_writer_tmp.urdf"
#include "test_urdf.h"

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

/* Random trees (random parents, depth 1 to n, revolute and prismatic joints, zero bodies as
 * inner frames) write and load back to the identical model, parents and types included,
 * and the loaded model writes the same text. */
static void round_trip_gives_identical_model_for_random_trees(void)
{
    static msd_model m1, m2, m3;
    tu_rng r = {20261224u};
    int trips = 0, tried = 0, prismatic = 0, zero = 0, branched = 0;
    for (int rep = 0; rep < 12; ++rep) {
        for (int n = 0; n <= MSD_MAX_LINKS; ++n) {
            msd_body base;
            msd_link links[MSD_MAX_LINKS];
            int parent[MSD_MAX_LINKS], children[MSD_MAX_LINKS + 1] = {0};
            tu_random_model(&r, n, rep % 3, &base, links);
            for (int k = 1; k <= n; ++k) {
                parent[k - 1] = rep % 4 == 1 ? k - 1 : (int)(tu_next(&r) % (uint64_t)k);
                ++children[parent[k - 1]];
                msd_link *l = &links[k - 1];
                l->type = tu_next(&r) % 3 == 0 ? MSD_JOINT_PRISMATIC : MSD_JOINT_REVOLUTE;
                l->spring_k = rep % 2 ? tu_uniform(&r, 0.0, 100.0) : 0.0;
                l->spring_theta0 = tu_uniform(&r, -3.0, 3.0);
                l->damper_c = tu_uniform(&r, 0.0, 10.0);
            }
            /* some links with children become zero bodies (their com kept): an inner frame */
            for (int k = 1; k <= n; ++k) {
                if (children[k] > 0 && rep % 2 == 1 && tu_next(&r) % 3 == 0) {
                    msd_body *b = &links[k - 1].body;
                    b->mass = 0.0;
                    memset(b->inertia, 0, sizeof(b->inertia));
                }
            }
            ++tried;
            const msd_status st = msd_model_build_tree(&m1, &base, links, parent, n);
            if (st == MSD_ERR_SINGULAR) {
                continue; /* zero frames between joints whose motions coincide */
            }
            CHECK_STATUS(st, MSD_OK);
            if (st != MSD_OK) {
                continue;
            }
            size_t len = 0, len2 = 0;
            CHECK_STATUS(msd_urdf_write_string(&m1, "tree", text, sizeof(text), &len), MSD_OK);
            msd_urdf_error e;
            memset(&m2, 0, sizeof(m2));
            CHECK_STATUS(msd_urdf_load_string(&parser, text, len, &m2, &e), MSD_OK);
            CHECK_MSG(e.status == MSD_OK, "n = %d rep %d: %s", n, rep, e.message);
            CHECK_MSG(memcmp(&m1, &m2, sizeof(m1)) == 0, "n = %d rep %d: models differ", n, rep);
            for (int k = 1; k <= n; ++k) {
                CHECK(m2.parent[k] == parent[k - 1] && m2.link[k - 1].type == links[k - 1].type);
                prismatic += links[k - 1].type == MSD_JOINT_PRISMATIC;
                zero += links[k - 1].body.mass == 0.0;
                branched += parent[k - 1] != k - 1;
            }
            CHECK_STATUS(msd_urdf_write_string(&m2, "tree", text2, sizeof(text2), &len2), MSD_OK);
            CHECK(len == len2 && strcmp(text, text2) == 0);
            CHECK_STATUS(msd_urdf_load_string(&parser, text2, len2, &m3, &e), MSD_OK);
            CHECK(memcmp(&m1, &m3, sizeof(m1)) == 0);
            ++trips;
        }
    }
    printf("    (%d of %d random trees round-tripped: %d prismatic joints, %d zero bodies, %d "
           "links off the chain)\n", trips, tried, prismatic, zero, branched);
    CHECK(trips >= tried * 9 / 10 && prismatic > 100 && zero > 10 && branched > 100);
}

/* Every model of models/ loads, writes and loads back to the same model bytes; the tree and
 * prismatic fixtures write their parents, types and the prismatic joints' limits, and no
 * <mimic> (the loaded joints are independent). */
static void models_of_the_repository_round_trip(void)
{
    static const char *const files[] = {"four_body.urdf", "free_floating_7dof.urdf",
                                        "grapple_13.urdf", "two_arm_spacecraft.urdf",
                                        "arm7_gripper.urdf"};
    static msd_model m1, m2;
    for (size_t i = 0; i < sizeof(files) / sizeof(files[0]); ++i) {
        char path[512];
        snprintf(path, sizeof(path), "%s%s", MODELS_DIR, files[i]);
        msd_urdf_error e;
        const msd_status st = msd_urdf_load_file(&parser, path, &m1, &e);
        if (st == MSD_ERR_LINK_COUNT) {
            continue; /* built with a small MSD_MAX_LINKS */
        }
        CHECK_MSG(st == MSD_OK, "%s: %s", files[i], e.message);
        size_t len = 0, len2 = 0;
        CHECK_STATUS(msd_urdf_write_string(&m1, files[i], text, sizeof(text), &len), MSD_OK);
        CHECK_STATUS(msd_urdf_load_string(&parser, text, len, &m2, &e), MSD_OK);
        CHECK_MSG(memcmp(&m1, &m2, sizeof(m1)) == 0, "%s: models differ", files[i]);
        CHECK(msd_urdf_warning_count(&parser) == 0 && strstr(text, "<mimic") == NULL);
        CHECK_STATUS(msd_urdf_write_string(&m2, files[i], text2, sizeof(text2), &len2), MSD_OK);
        CHECK(len == len2 && strcmp(text, text2) == 0);
        if (strcmp(files[i], "arm7_gripper.urdf") == 0) {
            CHECK(strstr(text, "<joint name=\"finger_joint2\" type=\"prismatic\">\n"
                               "    <parent link=\"arm_link7\"/>\n"
                               "    <child link=\"right_finger\"/>") != NULL);
            CHECK(strstr(text, "<limit lower=\"-1e9\" upper=\"1e9\" effort=\"1e9\" "
                               "velocity=\"1e9\"/>") != NULL);
            CHECK(strstr(text, "<joint name=\"arm_joint1\" type=\"continuous\">") != NULL);
        }
        if (strcmp(files[i], "two_arm_spacecraft.urdf") == 0) {
            CHECK(strstr(text, "<joint name=\"right_shoulder_yaw\" type=\"continuous\">\n"
                               "    <parent link=\"bus\"/>") != NULL);
            CHECK(strstr(text, "type=\"prismatic\"") == NULL && strstr(text, "<limit") == NULL);
        }
    }
}

/* A zero body (a gimbal's inner frame) is written as an <inertial> of mass 0 with its com,
 * and loads back to the same bits. */
static void zero_bodies_are_written_with_their_centre_of_mass(void)
{
    static msd_model m1, m2;
    tu_rng r = {99u};
    msd_body base;
    msd_link links[4];
    tu_random_model(&r, 4, TU_AXES_RANDOM, &base, links);
    memset(&links[0].body, 0, sizeof(links[0].body));
    links[0].body.com[0] = -0.0;
    links[0].body.com[1] = 0.25;
    snprintf(links[0].body.name, MSD_NAME_MAX, "inner_frame");
    memset(&links[1].body.inertia, 0, sizeof(links[1].body.inertia));
    links[1].body.mass = 0.0;
    links[1].type = MSD_JOINT_PRISMATIC;
    const int parent[4] = {0, 1, 2, 1}; /* the prismatic zero body carries link 3 */
    CHECK_STATUS(msd_model_build_tree(&m1, &base, links, parent, 4), MSD_OK);
    size_t len = 0;
    CHECK_STATUS(msd_urdf_write_string(&m1, "zero", text, sizeof(text), &len), MSD_OK);
    CHECK(strstr(text, "<link name=\"inner_frame\">\n    <inertial>\n      <origin xyz=\"-0 0.25 0\"") != NULL);
    CHECK(strstr(text, "<mass value=\"0\"/>") != NULL);
    msd_urdf_error e;
    CHECK_STATUS(msd_urdf_load_string(&parser, text, len, &m2, &e), MSD_OK);
    CHECK_MSG(e.status == MSD_OK, "%s", e.message);
    CHECK(memcmp(&m1, &m2, sizeof(m1)) == 0);
    CHECK(signbit(m2.link[0].body.com[0]) && m2.link[1].type == MSD_JOINT_PRISMATIC);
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

/* &#N; and &#xH; in names decode to UTF-8 of 1, 2, 3 and 4 bytes, hex digits in either case,
 * and the writer's text loads back to the same bytes. */
static void references_decode_to_utf8_of_every_length(void)
{
    snprintf(cov_doc, sizeof(cov_doc),
             "<robot name=\"r\">\n<link name=\"b&#x41;&#x4a;&#x4A;&#65;&#xe9;&#x20AC;"
             "&#x1F600;&#x10FFFF;&lt;&amp;\">" INERTIAL "</link>\n</robot>\n");
    msd_urdf_error e;
    CHECK_STATUS(cov_load(&e), MSD_OK);
    const char want[] = "bAJJA\xc3\xa9\xe2\x82\xac\xf0\x9f\x98\x80\xf4\x8f\xbf\xbf<&";
    CHECK_MSG(strcmp(cov_model.base.name, want) == 0, "name '%s'", cov_model.base.name);
    static char cov_text[8192];
    size_t len = 0;
    CHECK_STATUS(msd_urdf_write_string(&cov_model, "r", cov_text, sizeof(cov_text), &len), MSD_OK);
    msd_model back;
    CHECK_STATUS(msd_urdf_load_string(&parser, cov_text, len, &back, NULL), MSD_OK);
    CHECK(strcmp(back.base.name, want) == 0);
}

/* The file writer: an empty path and an over-long path are refused without touching the file
 * system; a path the temporary file cannot be renamed onto (a directory) is MSD_ERR_IO and
 * leaves no temporary file behind. */
static void write_file_errors_leave_nothing_behind(void)
{
    const char *cov_text = "<robot name=\"r\"><link name=\"a\">" INERTIAL "</link></robot>";
    CHECK_STATUS(msd_urdf_load_string(&parser, cov_text, strlen(cov_text), &cov_model, NULL), MSD_OK);
    CHECK_STATUS(msd_urdf_write_file(&cov_model, NULL, ""), MSD_ERR_IO);
    static char longpath[MSD_URDF_PATH_MAX + 8];
    memset(longpath, 'p', sizeof(longpath) - 1);
    longpath[sizeof(longpath) - 1] = '\0';
    CHECK_STATUS(msd_urdf_write_file(&cov_model, NULL, longpath), MSD_ERR_CAPACITY);
    longpath[MSD_URDF_PATH_MAX - 5] = '\0'; /* the longest accepted: fails only at fopen */
    CHECK_STATUS(msd_urdf_write_file(&cov_model, NULL, longpath), MSD_ERR_IO);
    CHECK_STATUS(msd_urdf_write_file(&cov_model, NULL, "."), MSD_ERR_IO);
    FILE *f = fopen("..tmp", "rb");
    CHECK_MSG(f == NULL, "the temporary file ..tmp was left behind");
    if (f != NULL) {
        fclose(f);
        remove("..tmp");
    }
    CHECK_STATUS(msd_urdf_write_file(NULL, NULL, "x.urdf"), MSD_ERR_NULL);
    CHECK_STATUS(msd_urdf_write_file(&cov_model, NULL, NULL), MSD_ERR_NULL);
}

int main(void)
{
    set_prefilled();
    RUN(round_trip_gives_identical_model_for_random_models);
    RUN(round_trip_keeps_names_and_awkward_values);
    RUN(round_trip_gives_identical_model_for_random_trees);
    RUN(models_of_the_repository_round_trip);
    RUN(zero_bodies_are_written_with_their_centre_of_mass);
    RUN(writer_output_is_deterministic_and_has_one_entry_per_field);
    RUN(written_rpy_is_the_same_rotation_for_other_tools);
    RUN(write_file_then_load_file_gives_the_same_model);
    RUN(write_string_respects_the_buffer_size);
    RUN(references_decode_to_utf8_of_every_length);
    RUN(write_file_errors_leave_nothing_behind);
    return TU_RESULT();
}
