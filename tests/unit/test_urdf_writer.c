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
    RUN(writer_output_is_deterministic_and_has_one_entry_per_field);
    RUN(written_rpy_is_the_same_rotation_for_other_tools);
    RUN(write_file_then_load_file_gives_the_same_model);
    RUN(write_string_respects_the_buffer_size);
    RUN(references_decode_to_utf8_of_every_length);
    RUN(write_file_errors_leave_nothing_behind);
    return TU_RESULT();
}
