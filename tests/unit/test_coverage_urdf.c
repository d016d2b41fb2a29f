/* test_coverage_urdf.c - URDF behaviours the URDF suite did not reach (found with
 * .ci/coverage.sh): character references of every UTF-8 length and case, invalid references,
 * CDATA sections, the joint capacity, over-long values, mass properties that overflow only
 * once rotated or composed, and the writer's file errors. Every error is checked for its
 * status, its line and its message. */
#include "msd_urdf.h"
#include "test_util.h"

#include <stdio.h>

static msd_urdf_parser parser;
static msd_model model, pattern;
static char doc[64 * 1024];

#define INERTIAL                                                                               \
    "<inertial><mass value=\"1\"/>"                                                            \
    "<inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial>"

/* load doc; on error the model must be untouched and the message must start with the line */
static msd_status load(msd_urdf_error *e)
{
    memset(&pattern, 0x5a, sizeof(pattern));
    model = pattern;
    const msd_status st = msd_urdf_load_string(&parser, doc, strlen(doc), &model, e);
    CHECK(st == e->status);
    if (st != MSD_OK) {
        CHECK(memcmp(&model, &pattern, sizeof(model)) == 0);
        if (e->line > 0) {
            char prefix[32];
            snprintf(prefix, sizeof(prefix), "line %d: ", e->line);
            CHECK_MSG(strncmp(e->message, prefix, strlen(prefix)) == 0, "message '%s'",
                      e->message);
        }
    }
    return st;
}

static void expect(msd_status want, int line, const char *fragment)
{
    msd_urdf_error e;
    const msd_status st = load(&e);
    CHECK_MSG(st == want && e.line == line && strstr(e.message, fragment) != NULL,
              "got %s at line %d: '%s'; expected %s at line %d with '%s'", msd_status_str(st),
              e.line, e.message, msd_status_str(want), line, fragment);
}

/* &#N; and &#xH; in names decode to UTF-8 of 1, 2, 3 and 4 bytes, hex digits in either case,
 * and the writer's text loads back to the same bytes. */
static void references_decode_to_utf8_of_every_length(void)
{
    snprintf(doc, sizeof(doc),
             "<robot name=\"r\">\n<link name=\"b&#x41;&#x4a;&#x4A;&#65;&#xe9;&#x20AC;"
             "&#x1F600;&#x10FFFF;&lt;&amp;\">" INERTIAL "</link>\n</robot>\n");
    msd_urdf_error e;
    CHECK_STATUS(load(&e), MSD_OK);
    const char want[] = "bAJJA\xc3\xa9\xe2\x82\xac\xf0\x9f\x98\x80\xf4\x8f\xbf\xbf<&";
    CHECK_MSG(strcmp(model.base.name, want) == 0, "name '%s'", model.base.name);
    static char text[8192];
    size_t len = 0;
    CHECK_STATUS(msd_urdf_write_string(&model, "r", text, sizeof(text), &len), MSD_OK);
    msd_model back;
    CHECK_STATUS(msd_urdf_load_string(&parser, text, len, &back, NULL), MSD_OK);
    CHECK(strcmp(back.base.name, want) == 0);
}

/* Invalid references are parse errors at their line, in attribute values and in text. */
static void invalid_references_are_parse_errors_at_their_line(void)
{
    static const char *bad[] = {"&#xD800;", "&#xDFFF;", "&#x110000;", "&#0;",  "&#x0;",
                                "&#x;",     "&#;",      "&#65",       "&#xG1;", "&#123456789;",
                                "&foo;",    "&"};
    for (size_t i = 0; i < sizeof(bad) / sizeof(bad[0]); ++i) {
        snprintf(doc, sizeof(doc),
                 "<robot name=\"r\">\n<link\n name=\"a%sb\">" INERTIAL "</link>\n</robot>\n",
                 bad[i]);
        expect(MSD_ERR_PARSE, 3, "malformed reference");
        snprintf(doc, sizeof(doc),
                 "<robot name=\"r\">\n<link name=\"a\">" INERTIAL "</link>\n\n x%sy\n</robot>\n",
                 bad[i]);
        expect(MSD_ERR_PARSE, 4, "malformed reference");
    }
    /* a valid reference in text inside the root is skipped */
    snprintf(doc, sizeof(doc),
             "<robot name=\"r\">&#x41;&amp;<link name=\"a\">" INERTIAL "</link></robot>");
    msd_urdf_error e;
    CHECK_STATUS(load(&e), MSD_OK);
}

/* CDATA is skipped inside the root element (even when it looks like elements), refused
 * outside it, and an unterminated one is reported where it starts. */
static void cdata_sections_are_skipped_inside_the_root_only(void)
{
    snprintf(doc, sizeof(doc),
             "<robot name=\"r\">\n<![CDATA[ <link name=\"ghost\"/> ]]>\n<link name=\"a\">" INERTIAL
             "</link>\n</robot>\n");
    msd_urdf_error e;
    CHECK_STATUS(load(&e), MSD_OK);
    CHECK(model.n == 0 && strcmp(model.base.name, "a") == 0);
    snprintf(doc, sizeof(doc),
             "\n<![CDATA[x]]>\n<robot name=\"r\"><link name=\"a\">" INERTIAL "</link></robot>\n");
    expect(MSD_ERR_PARSE, 2, "CDATA outside the <robot> element");
    snprintf(doc, sizeof(doc),
             "<robot name=\"r\">\n<link name=\"a\">" INERTIAL "</link>\n\n<![CDATA[ never ends\n"
             "</robot>\n");
    expect(MSD_ERR_PARSE, 4, "unterminated CDATA section");
}

/* More than MSD_URDF_MAX_ELEMENTS <joint> elements: MSD_ERR_CAPACITY at the first joint over. */
static void too_many_joint_elements_is_a_capacity_error(void)
{
    size_t k = (size_t)snprintf(doc, sizeof(doc), "<robot name=\"r\">\n<link name=\"a\">" INERTIAL
                                                  "</link>\n");
    for (int j = 0; j <= MSD_URDF_MAX_ELEMENTS; ++j) {
        k += (size_t)snprintf(doc + k, sizeof(doc) - k,
                              "<joint name=\"j%d\" type=\"fixed\"><parent link=\"a\"/>"
                              "<child link=\"c%d\"/></joint>\n",
                              j, j);
    }
    snprintf(doc + k, sizeof(doc) - k, "</robot>\n");
    CHECK(k < sizeof(doc) - 16);
    expect(MSD_ERR_CAPACITY, 3 + MSD_URDF_MAX_ELEMENTS, "MSD_URDF_MAX_ELEMENTS");
}

/* A numeric attribute longer than the decoder's buffer (here 600 spaces around the number) is a
 * parse error at its line, not a truncated number. */
static void over_long_numeric_values_are_refused(void)
{
    char pad[601];
    memset(pad, ' ', 600);
    pad[600] = '\0';
    snprintf(doc, sizeof(doc),
             "<robot name=\"r\">\n<link name=\"a\"><inertial>\n<mass value=\"%s1%s\"/>"
             "<inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial>"
             "</link>\n</robot>\n",
             pad, pad);
    expect(MSD_ERR_PARSE, 3, "value too long");
}

/* Finite numbers whose products overflow: an inertia of 1e308 turned by its inertial rpy (at
 * the <inertia> line), and a joint offset of 1.7e308 composed with the 1.7e308 offset of a
 * merged (fixed) parent (at the <joint> line): MSD_ERR_NONFINITE, not a model with Inf. */
static void mass_properties_and_origins_that_overflow_are_refused(void)
{
    snprintf(doc, sizeof(doc),
             "<robot name=\"r\">\n<link name=\"a\">\n<inertial><origin xyz=\"0 0 0\" "
             "rpy=\"0.3 0.2 0.1\"/><mass value=\"1\"/>\n"
             "<inertia ixx=\"1.7e308\" ixy=\"1.7e308\" ixz=\"0\" iyy=\"1.7e308\" iyz=\"0\" "
             "izz=\"1.7e308\"/></inertial></link>\n</robot>\n");
    expect(MSD_ERR_NONFINITE, 4, "link 'a'");

    snprintf(doc, sizeof(doc),
             "<robot name=\"r\">\n<link name=\"a\">" INERTIAL "</link>\n"
             "<joint name=\"weld\" type=\"fixed\"><parent link=\"a\"/><child link=\"b\"/>"
             "<origin xyz=\"1.7e308 0 0\"/></joint>\n"
             "<link name=\"b\"/>\n"
             "<joint name=\"hinge\" type=\"revolute\"><parent link=\"b\"/><child link=\"c\"/>"
             "<origin xyz=\"1.7e308 0 0\"/><axis xyz=\"0 0 1\"/></joint>\n"
             "<link name=\"c\">" INERTIAL "</link>\n</robot>\n");
    expect(MSD_ERR_NONFINITE, 5, "joint 'hinge'");
}

/* The file writer: an empty path and an over-long path are refused without touching the file
 * system; a path the temporary file cannot be renamed onto (a directory) is MSD_ERR_IO and
 * leaves no temporary file behind. */
static void write_file_errors_leave_nothing_behind(void)
{
    const char *text = "<robot name=\"r\"><link name=\"a\">" INERTIAL "</link></robot>";
    CHECK_STATUS(msd_urdf_load_string(&parser, text, strlen(text), &model, NULL), MSD_OK);
    CHECK_STATUS(msd_urdf_write_file(&model, NULL, ""), MSD_ERR_IO);
    static char longpath[MSD_URDF_PATH_MAX + 8];
    memset(longpath, 'p', sizeof(longpath) - 1);
    longpath[sizeof(longpath) - 1] = '\0';
    CHECK_STATUS(msd_urdf_write_file(&model, NULL, longpath), MSD_ERR_CAPACITY);
    longpath[MSD_URDF_PATH_MAX - 5] = '\0'; /* the longest accepted: fails only at fopen */
    CHECK_STATUS(msd_urdf_write_file(&model, NULL, longpath), MSD_ERR_IO);
    CHECK_STATUS(msd_urdf_write_file(&model, NULL, "."), MSD_ERR_IO);
    FILE *f = fopen("..tmp", "rb");
    CHECK_MSG(f == NULL, "the temporary file ..tmp was left behind");
    if (f != NULL) {
        fclose(f);
        remove("..tmp");
    }
    CHECK_STATUS(msd_urdf_write_file(NULL, NULL, "x.urdf"), MSD_ERR_NULL);
    CHECK_STATUS(msd_urdf_write_file(&model, NULL, NULL), MSD_ERR_NULL);
}

int main(void)
{
    RUN(references_decode_to_utf8_of_every_length);
    RUN(invalid_references_are_parse_errors_at_their_line);
    RUN(cdata_sections_are_skipped_inside_the_root_only);
    RUN(too_many_joint_elements_is_a_capacity_error);
    RUN(over_long_numeric_values_are_refused);
    RUN(mass_properties_and_origins_that_overflow_are_refused);
    RUN(write_file_errors_leave_nothing_behind);
    return TU_RESULT();
}
