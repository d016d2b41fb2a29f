/* test_urdf_errors.c - every URDF error class with its status, message and line, and the
 * caller's model untouched: malformed XML and numbers, unsupported constructs, topology,
 * missing elements, unphysical mass properties, capacities, line ends, messages cut whole and
 * visibly, values out of range, chain sums that overflow, NULL arguments, file errors,
 * inputs at the byte capacity, truncated and mutated input, invalid references, over-long
 * values. */
#define TMP_FILE "test_urdf_errors_tmp.urdf"
#include "test_urdf.h"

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
    doc_variant(10, "  <joint name=\"elbow\" type=\"floating\">");
    EXPECT("floating", MSD_ERR_UNSUPPORTED, 10,
        "joint 'elbow': type 'floating' not supported yet");
    doc_variant(10, "  <joint name=\"elbow\" type=\"planar\">");
    EXPECT("planar", MSD_ERR_UNSUPPORTED, 10, "type 'planar' not supported yet");
    doc_variant(10, "  <joint name=\"elbow\" type=\"hinge\">");
    EXPECT("unknown type", MSD_ERR_PARSE, 10, "joint 'elbow': unknown type 'hinge'");
    doc_variant(10, "  <joint name=\"elbow\" type=\"Prismatic\">");
    EXPECT("types are case-sensitive", MSD_ERR_PARSE, 10, "joint 'elbow': unknown type 'Prismatic'");
}

static void topology_errors_name_the_joint_or_link(void)
{
    int line = 0;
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
           "link 'l1' has no <inertial>: joint 'elbow' would move nothing");
    doc_variant2(4, "    <!--", 8, "    -->");
    EXPECT("massless root", MSD_ERR_MISSING, 3,
           "root link 'base' has no <inertial>: msd's base is free-flying (a massless world or "
           "base_link is a fixed-base convention): give it mass properties, or remove it and "
           "its joint");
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
    EXPECT("zero mass", MSD_ERR_MASS, 18, "link 'l1' has zero mass: joint 'elbow' would move nothing");
    doc_variant2(6, "      <mass value=\"0\"/>", 7,
                 "      <inertia ixx=\"0\" ixy=\"0\" ixz=\"0\" iyy=\"0\" iyz=\"0\" izz=\"0\"/>");
    EXPECT("zero-mass root", MSD_ERR_MASS, 6, "root link 'base' has zero mass: msd's base is free-flying");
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
    /* 1: a massless root, the longest text with one name, at line > 100000 */
    doc_begin(&d);
    for (int i = 0; i < 100000; ++i) {
        add(&d, "%s", "");
    }
    int line = add(&d, "  <link name=\"%s\"/>", base);
    doc_end(&d);
    snprintf(want, sizeof(want),
             "%s:%d: root link '%s' has no <inertial>: msd's base is free-flying (a massless "
             "world or base_link is a fixed-base convention): give it mass properties, or "
             "remove it and its joint", label, line, base);
    longest = strlen(want);
    expect_file_message(path, MSD_ERR_MISSING, want);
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
    doc_variant(10, "  <joint name=\"elbow\"\n      type=\"planar\">");
    EXPECT("type, next line", MSD_ERR_UNSUPPORTED, 11, "type 'planar' not supported yet");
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
    doc_variant(10, "  <joint name=\"elbow\" type=\"floating\">");
    FILE *f = fopen(TMP_FILE, "wb");
    CHECK(f != NULL);
    if (f == NULL) {
        return;
    }
    fwrite(d.text, 1, d.len, f);
    fclose(f);
    CHECK_STATUS(msd_urdf_load_file(&parser, TMP_FILE, &m, &e), MSD_ERR_UNSUPPORTED);
    CHECK(strcmp(e.message,
        TMP_FILE ":10: joint 'elbow': type 'floating' not supported yet") == 0);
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

/* Invalid references are parse errors at their line, in attribute values and in text. */
static void invalid_references_are_parse_errors_at_their_line(void)
{
    static const char *bad[] = {"&#xD800;", "&#xDFFF;", "&#x110000;", "&#0;",  "&#x0;",
                                "&#x;",     "&#;",      "&#65",       "&#xG1;", "&#123456789;",
                                "&foo;",    "&"};
    for (size_t i = 0; i < sizeof(bad) / sizeof(bad[0]); ++i) {
        snprintf(cov_doc, sizeof(cov_doc),
                 "<robot name=\"r\">\n<link\n name=\"a%sb\">" INERTIAL "</link>\n</robot>\n",
                 bad[i]);
        cov_expect(MSD_ERR_PARSE, 3, "malformed reference");
        snprintf(cov_doc, sizeof(cov_doc),
                 "<robot name=\"r\">\n<link name=\"a\">" INERTIAL "</link>\n\n x%sy\n</robot>\n",
                 bad[i]);
        cov_expect(MSD_ERR_PARSE, 4, "malformed reference");
    }
    /* a valid reference in text inside the root is skipped */
    snprintf(cov_doc, sizeof(cov_doc),
             "<robot name=\"r\">&#x41;&amp;<link name=\"a\">" INERTIAL "</link></robot>");
    msd_urdf_error e;
    CHECK_STATUS(cov_load(&e), MSD_OK);
}

/* More than MSD_URDF_MAX_ELEMENTS <joint> elements: MSD_ERR_CAPACITY at the first joint over. */
static void too_many_joint_elements_is_a_capacity_error(void)
{
    size_t k = (size_t)snprintf(cov_doc, sizeof(cov_doc), "<robot name=\"r\">\n<link name=\"a\">" INERTIAL
                                                  "</link>\n");
    for (int j = 0; j <= MSD_URDF_MAX_ELEMENTS; ++j) {
        k += (size_t)snprintf(cov_doc + k, sizeof(cov_doc) - k,
                              "<joint name=\"j%d\" type=\"fixed\"><parent link=\"a\"/>"
                              "<child link=\"c%d\"/></joint>\n",
                              j, j);
    }
    snprintf(cov_doc + k, sizeof(cov_doc) - k, "</robot>\n");
    CHECK(k < sizeof(cov_doc) - 16);
    cov_expect(MSD_ERR_CAPACITY, 3 + MSD_URDF_MAX_ELEMENTS, "MSD_URDF_MAX_ELEMENTS");
}

/* A numeric attribute longer than the decoder's buffer (here 600 spaces around the number) is a
 * parse error at its line, not a truncated number. */
static void over_long_numeric_values_are_refused(void)
{
    char pad[601];
    memset(pad, ' ', 600);
    pad[600] = '\0';
    snprintf(cov_doc, sizeof(cov_doc),
             "<robot name=\"r\">\n<link name=\"a\"><inertial>\n<mass value=\"%s1%s\"/>"
             "<inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial>"
             "</link>\n</robot>\n",
             pad, pad);
    cov_expect(MSD_ERR_PARSE, 3, "value too long");
}

/* Finite numbers whose products overflow: an inertia of 1e308 turned by its inertial rpy (at
 * the <inertia> line), and a joint offset of 1.7e308 composed with the 1.7e308 offset of a
 * merged (fixed) parent (at the <joint> line): MSD_ERR_NONFINITE, not a cov_model with Inf. */
static void mass_properties_and_origins_that_overflow_are_refused(void)
{
    snprintf(cov_doc, sizeof(cov_doc),
             "<robot name=\"r\">\n<link name=\"a\">\n<inertial><origin xyz=\"0 0 0\" "
             "rpy=\"0.3 0.2 0.1\"/><mass value=\"1\"/>\n"
             "<inertia ixx=\"1.7e308\" ixy=\"1.7e308\" ixz=\"0\" iyy=\"1.7e308\" iyz=\"0\" "
             "izz=\"1.7e308\"/></inertial></link>\n</robot>\n");
    cov_expect(MSD_ERR_NONFINITE, 4, "link 'a'");

    snprintf(cov_doc, sizeof(cov_doc),
             "<robot name=\"r\">\n<link name=\"a\">" INERTIAL "</link>\n"
             "<joint name=\"weld\" type=\"fixed\"><parent link=\"a\"/><child link=\"b\"/>"
             "<origin xyz=\"1.7e308 0 0\"/></joint>\n"
             "<link name=\"b\"/>\n"
             "<joint name=\"hinge\" type=\"revolute\"><parent link=\"b\"/><child link=\"c\"/>"
             "<origin xyz=\"1.7e308 0 0\"/><axis xyz=\"0 0 1\"/></joint>\n"
             "<link name=\"c\">" INERTIAL "</link>\n</robot>\n");
    cov_expect(MSD_ERR_NONFINITE, 5, "joint 'hinge'");
}

/* Massless roots, massless subtrees, singular gimbals, sums that overflow on a tree, too many
 * joints on a tree: each a specific status at its line, the model untouched. */
static void tree_and_mass_errors_name_the_link_or_joint(void)
{
    /* a fixed-base arm: a massless world, a moving joint on it */
    doc_begin(&d);
    int line = doc_frame(&d, "world");
    doc_joint(&d, "joint1", "revolute", "world", "link1", "xyz=\"0 0 0.3\"", "0 0 1");
    doc_link(&d, "link1", 4, 1, 1, 1);
    doc_end(&d);
    EXPECT("massless world", MSD_ERR_MISSING, line,
           "root link 'world' has no <inertial>: msd's base is free-flying");
    /* a massless world fixed to a massless base_link: the root body has no mass */
    doc_begin(&d);
    line = doc_frame(&d, "world");
    doc_joint(&d, "world_joint", "fixed", "world", "base_link", "xyz=\"0 0 0\"", "1 0 0");
    doc_zero_link(&d, "base_link", "0 0 0");
    doc_joint(&d, "joint1", "revolute", "base_link", "link1", "xyz=\"0 0 0.3\"", "0 0 1");
    doc_link(&d, "link1", 4, 1, 1, 1);
    doc_end(&d);
    EXPECT("massless world and base_link", MSD_ERR_MASS, line + 10,
           "root link 'world' has zero mass: msd's base is free-flying");
    /* massless frames with nothing beyond them: named at the first one */
    for (int zero_mass = 0; zero_mass <= 1; ++zero_mass) {
        doc_begin(&d);
        doc_link(&d, "bus", 800, 80, 90, 100);
        doc_joint(&d, "azimuth", "continuous", "bus", "yoke", "xyz=\"0 0 1\"", "0 0 1");
        line = zero_mass ? doc_zero_link(&d, "yoke", "0 0 0") + 3 : doc_frame(&d, "yoke");
        doc_joint(&d, "elevation", "revolute", "yoke", "cradle", "xyz=\"0 0 0.2\"", "0 1 0");
        doc_frame(&d, "cradle");
        doc_joint(&d, "arm", "revolute", "bus", "arm_link", "xyz=\"1 0 0\"", "1 0 0");
        doc_link(&d, "arm_link", 10, 0.1, 1, 1);
        doc_end(&d);
        EXPECT("massless subtree", zero_mass ? MSD_ERR_MASS : MSD_ERR_MISSING, line,
               zero_mass ? "link 'yoke' has zero mass, and so has every link beyond it: joint "
                           "'azimuth' would move nothing"
                         : "link 'yoke' has no <inertial>, nor has any link beyond it: joint "
                           "'azimuth' would move nothing");
    }
    /* two gimbal axes in line through a massless frame: a singular mass matrix */
    doc_begin(&d);
    doc_link(&d, "bus", 800, 80, 90, 100);
    doc_joint(&d, "j1", "continuous", "bus", "frame", "xyz=\"0 0 1\"", "0 0 1");
    doc_frame(&d, "frame");
    line = doc_joint(&d, "j2", "continuous", "frame", "dish", "xyz=\"0 0 0\"", "0 0 1");
    doc_link(&d, "dish", 20, 2, 2, 3.5);
    doc_end(&d);
    EXPECT("singular gimbal", MSD_ERR_SINGULAR, line,
           "joint 'j2': the mass matrix is singular at zero joint angles");
    /* sums that overflow on a tree: two branches of 0.6e308 kg on a base of 0.6e308 kg */
    doc_begin(&d);
    doc_link(&d, "base", 0.6e308, 1, 1, 1);
    doc_joint(&d, "j1", "revolute", "base", "a", "xyz=\"0 0 0\"", "0 0 1");
    doc_link(&d, "a", 0.6e308, 1, 1, 1);
    line = doc_joint(&d, "j2", "revolute", "base", "b", "xyz=\"0 0 0\"", "0 0 1");
    doc_link(&d, "b", 0.6e308, 1, 1, 1);
    doc_joint(&d, "j3", "revolute", "a", "c", "xyz=\"0 0 0\"", "0 0 1");
    doc_link(&d, "c", 1, 1, 1, 1);
    doc_end(&d);
    EXPECT("tree overflow", MSD_ERR_NONFINITE, line,
           "joint 'j2': the links up to this one: MSD_ERR_NONFINITE");
    /* a star of MSD_MAX_LINKS + 1 joints on the base */
    doc_begin(&d);
    doc_link(&d, "base", 100, 10, 10, 10);
    for (int k = 1; k <= MSD_MAX_LINKS + 1; ++k) {
        char name[16], child[16];
        snprintf(name, sizeof(name), "j%d", k);
        snprintf(child, sizeof(child), "l%d", k);
        line = doc_joint(&d, name, k % 2 ? "prismatic" : "revolute", "base", child,
                         "xyz=\"0.5 0 0\"", "0 0 1");
        doc_link(&d, child, 1, 1, 1, 1);
    }
    doc_end(&d);
    EXPECT("tree link count", MSD_ERR_LINK_COUNT, line, "more than");
}

/* <mimic> on a moving joint: the joint it names must exist and differ; one <mimic>, with a
 * joint; the option mimic_error in range; the options outside the parser. */
static void mimic_errors_are_reported_at_the_mimic(void)
{
    doc_variant(14, "    <axis xyz=\"0 0 1\"/><mimic joint=\"other\"/>");
    EXPECT("mimic of nothing", MSD_ERR_MISSING, 14,
           "joint 'elbow': <mimic> names joint 'other', which does not exist");
    doc_variant(14, "    <axis xyz=\"0 0 1\"/><mimic joint=\"elbow\" multiplier=\"2\"/>");
    EXPECT("mimic of itself", MSD_ERR_PARSE, 14, "joint 'elbow' mimics itself");
    doc_variant(14, "    <axis xyz=\"0 0 1\"/><mimic multiplier=\"2\"/>");
    EXPECT("mimic without joint", MSD_ERR_MISSING, 14, "joint 'elbow': <mimic> without joint");
    doc_variant(14, "    <mimic joint=\"a\"/><mimic joint=\"b\"/>");
    EXPECT("two mimics", MSD_ERR_PARSE, 14, "joint 'elbow': a second <mimic> (first at line 14)");
    /* the option out of range, before anything is read */
    static msd_model m;
    m = prefilled;
    msd_urdf_error e;
    msd_urdf_options opt;
    memset(&opt, 0, sizeof(opt));
    opt.mimic_error = 2;
    doc_variant(0, NULL);
    CHECK_STATUS(msd_urdf_load_string_opt(&parser, d.text, d.len, &opt, &m, &e), MSD_ERR_OPTION);
    CHECK(e.status == MSD_ERR_OPTION && e.line == 0);
    CHECK_MSG(strcmp(e.message, "msd_urdf_options.mimic_error is 2, not 0 or 1") == 0, "'%s'",
              e.message);
    CHECK_STATUS(msd_urdf_load_file_opt(&parser, "no_such_file.urdf", &opt, &m, &e),
                 MSD_ERR_OPTION);
    CHECK(strcmp(e.message, "no_such_file.urdf: msd_urdf_options.mimic_error is 2, not 0 or 1") == 0);
    CHECK(memcmp(&m, &prefilled, sizeof(m)) == 0);
    /* options are an input: not in the parser */
    const msd_urdf_options *in_parser = (const msd_urdf_options *)(const void *)(parser.text + 64);
    memset(parser.text + 64, 0, sizeof(opt));
    CHECK_STATUS(msd_urdf_load_string_opt(&parser, d.text, d.len, in_parser, &m, &e), MSD_ERR_ALIAS);
    CHECK(e.status == MSD_ERR_ALIAS);
    CHECK_STATUS(msd_urdf_load_file_opt(&parser, "x.urdf", in_parser, &m, &e), MSD_ERR_ALIAS);
    CHECK(memcmp(&m, &prefilled, sizeof(m)) == 0);
    /* NULL options are the defaults */
    doc_variant(14, "    <axis xyz=\"0 0 1\"/><mimic joint=\"shoulder\"/>");
    add(&d, "%s", "");
    CHECK_STATUS(msd_urdf_load_string_opt(&parser, d.text, d.len, NULL, &m, &e), MSD_ERR_MISSING);
    CHECK_STATUS(msd_urdf_load_string_opt(NULL, d.text, d.len, NULL, &m, &e), MSD_ERR_NULL);
    CHECK_STATUS(msd_urdf_load_file_opt(&parser, NULL, NULL, &m, &e), MSD_ERR_NULL);
}

int main(void)
{
    set_prefilled();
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
    RUN(numbers_outside_decimal_doubles_are_refused_at_file_and_line);
    RUN(value_errors_are_at_the_attribute_line);
    RUN(chain_sums_that_overflow_name_their_joint);
    RUN(null_arguments_are_refused);
    RUN(file_errors_name_the_file);
    RUN(inputs_at_and_over_the_byte_capacity);
    RUN(truncated_input_never_crashes_and_fails_until_complete);
    RUN(mutated_input_never_crashes);
    RUN(invalid_references_are_parse_errors_at_their_line);
    RUN(too_many_joint_elements_is_a_capacity_error);
    RUN(over_long_numeric_values_are_refused);
    RUN(mass_properties_and_origins_that_overflow_are_refused);
    RUN(tree_and_mass_errors_name_the_link_or_joint);
    RUN(mimic_errors_are_reported_at_the_mimic);
    return TU_RESULT();
}
