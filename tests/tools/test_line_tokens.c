/* test_tool_line_tokens.c - the one line tokenizer of the tools' text formats
 * (tools/common/line_tokens.c): lines, comments, blanks, CR, the limits and their messages,
 * and the same lines and messages through both of its readers, the msd-sim scenario parser
 * (tools/msd_sim/scenario.c) and the msd-mc dispersion parser (tools/msd_mc/dispersion.c). */
#include "test_util.h"

#include "dispersion.h"
#include "line_tokens.h"
#include "scenario.h"

#define LONG_LINE (TOOL_LINE_MAX - 1) /* the longest line: 1023 characters */

static char text[4 * TOOL_LINE_MAX];

/* text = prefix, then count copies of ch, then suffix */
static size_t make_text(const char *prefix, char ch, int count, const char *suffix)
{
    size_t k = strlen(prefix);
    memcpy(text, prefix, k);
    for (int i = 0; i < count; ++i) {
        text[k++] = ch;
    }
    memcpy(text + k, suffix, strlen(suffix) + 1);
    return k + strlen(suffix);
}

static void lines_are_split_into_tokens_without_comments_and_blank_lines(void)
{
    const char *t = "  a\tbb\r\n\n   # only a comment\r\n x#y z\nlast one";
    tool_line_reader r = {t, strlen(t), 4, "things", 0, 0};
    char buf[TOOL_LINE_MAX], msg[100] = "";
    char *tok[4];
    int nt = -1;
    CHECK_STATUS(tool_line_next(&r, buf, tok, &nt, msg, sizeof(msg)), MSD_OK);
    CHECK(nt == 2 && r.line == 1 && strcmp(tok[0], "a") == 0 && strcmp(tok[1], "bb") == 0);
    CHECK_STATUS(tool_line_next(&r, buf, tok, &nt, msg, sizeof(msg)), MSD_OK);
    CHECK(nt == 1 && r.line == 4 && strcmp(tok[0], "x") == 0); /* "#y z" is the comment */
    CHECK_STATUS(tool_line_next(&r, buf, tok, &nt, msg, sizeof(msg)), MSD_OK);
    CHECK(nt == 2 && r.line == 5 && strcmp(tok[0], "last") == 0 && strcmp(tok[1], "one") == 0);
    CHECK_STATUS(tool_line_next(&r, buf, tok, &nt, msg, sizeof(msg)), MSD_OK);
    CHECK(nt == 0 && r.line == 5 && msg[0] == '\0'); /* the end */
    /* a lone CR does not end a line: it separates tokens */
    const char *cr = "p\rq\r";
    tool_line_reader r2 = {cr, strlen(cr), 4, "things", 0, 0};
    CHECK_STATUS(tool_line_next(&r2, buf, tok, &nt, msg, sizeof(msg)), MSD_OK);
    CHECK(nt == 2 && r2.line == 1 && strcmp(tok[0], "p") == 0 && strcmp(tok[1], "q") == 0);
    /* an empty text and a text of blank lines hold no line */
    tool_line_reader r3 = {"\n \n\t\n", 5, 4, "things", 0, 0};
    CHECK_STATUS(tool_line_next(&r3, buf, tok, &nt, msg, sizeof(msg)), MSD_OK);
    CHECK(nt == 0 && r3.line == 3);
    tool_line_reader r4 = {"", 0, 4, "things", 0, 0};
    CHECK_STATUS(tool_line_next(&r4, buf, tok, &nt, msg, sizeof(msg)), MSD_OK);
    CHECK(nt == 0 && r4.line == 0);
}

static void limits_fail_at_their_line_with_their_message(void)
{
    char buf[TOOL_LINE_MAX], msg[100];
    char *tok[3];
    int nt = 0;
    /* 1023 characters: a line; 1024: too long, on line 2 */
    size_t len = make_text("a\n", 'x', LONG_LINE, "\n");
    tool_line_reader r = {text, len, 3, "things", 0, 0};
    CHECK_STATUS(tool_line_next(&r, buf, tok, &nt, msg, sizeof(msg)), MSD_OK);
    CHECK_STATUS(tool_line_next(&r, buf, tok, &nt, msg, sizeof(msg)), MSD_OK);
    CHECK(nt == 1 && r.line == 2 && strlen(tok[0]) == LONG_LINE);
    len = make_text("a\n", 'x', LONG_LINE + 1, "\n");
    tool_line_reader r2 = {text, len, 3, "things", 0, 0};
    CHECK_STATUS(tool_line_next(&r2, buf, tok, &nt, msg, sizeof(msg)), MSD_OK);
    CHECK_STATUS(tool_line_next(&r2, buf, tok, &nt, msg, sizeof(msg)), MSD_ERR_CAPACITY);
    CHECK_MSG(r2.line == 2 && strcmp(msg, "line longer than 1023 characters") == 0, "%d: %s",
              r2.line, msg);
    /* a NUL byte, even in a comment */
    tool_line_reader r3 = {"a\n# b\0c\n", 8, 3, "things", 0, 0};
    CHECK_STATUS(tool_line_next(&r3, buf, tok, &nt, msg, sizeof(msg)), MSD_OK);
    CHECK_STATUS(tool_line_next(&r3, buf, tok, &nt, msg, sizeof(msg)), MSD_ERR_PARSE);
    CHECK_MSG(r3.line == 2 && strcmp(msg, "NUL byte in the text") == 0, "%d: %s", r3.line, msg);
    /* max_tokens tokens: a line; one more: too many, named with the reader's noun */
    tool_line_reader r4 = {"1 2 3\n1 2 3 4\n", 14, 3, "things", 0, 0};
    CHECK_STATUS(tool_line_next(&r4, buf, tok, &nt, msg, sizeof(msg)), MSD_OK);
    CHECK(nt == 3);
    CHECK_STATUS(tool_line_next(&r4, buf, tok, &nt, msg, sizeof(msg)), MSD_ERR_CAPACITY);
    CHECK_MSG(r4.line == 2 && strcmp(msg, "more than 3 things on a line") == 0, "%d: %s",
              r4.line, msg);
    /* a short message buffer gets a truncated, terminated message */
    char small[10];
    tool_line_reader r5 = {"\0", 1, 3, "things", 0, 0};
    CHECK_STATUS(tool_line_next(&r5, buf, tok, &nt, small, sizeof(small)), MSD_ERR_PARSE);
    CHECK(strcmp(small, "NUL byte ") == 0);
}

/* scenario_parse of text[0..len): its status, line and message */
static msd_status scenario_of(size_t len, int *line, char *msg)
{
    static scenario sc;
    scenario_defaults(&sc);
    *line = -1;
    return scenario_parse(text, len, 1, &sc, line, msg, 100);
}

static void the_scenario_reader_keeps_its_lines_and_messages(void)
{
    int line = 0;
    char msg[100];
    size_t len = make_text("# c\r\n\nposition 1 2 3 # here\r\n", ' ', 0, "theta 0.5\n");
    CHECK_STATUS(scenario_of(len, &line, msg), MSD_OK);
    len = make_text("position 1 2 3\n", 'x', LONG_LINE + 1, "\n");
    CHECK_STATUS(scenario_of(len, &line, msg), MSD_ERR_CAPACITY);
    CHECK_MSG(line == 2 && strcmp(msg, "line longer than 1023 characters") == 0, "%d: %s", line,
              msg);
    len = make_text("\n\nposition 1 2 3", '\0', 1, "\n");
    CHECK_STATUS(scenario_of(len, &line, msg), MSD_ERR_PARSE);
    CHECK_MSG(line == 3 && strcmp(msg, "NUL byte in the text") == 0, "%d: %s", line, msg);
    /* 64 values on a line reach the keyword's own check; 65 are too many */
    len = make_text("theta", ' ', 0, " 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 "
                    "24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 "
                    "50 51 52 53 54 55 56 57 58 59 60 61 62 63\n");
    CHECK(scenario_of(len, &line, msg) != MSD_ERR_CAPACITY && line == 1);
    len = make_text("\ntheta", ' ', 0, " 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 "
                    "23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 "
                    "49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64\n");
    CHECK_STATUS(scenario_of(len, &line, msg), MSD_ERR_CAPACITY);
    CHECK_MSG(line == 2 && strcmp(msg, "more than 64 values on a line") == 0, "%d: %s", line, msg);
}

/* mc_parse of text[0..len) for a one-link model: its status, line and message */
static msd_status campaign_of(size_t len, int *line, char *msg)
{
    static msd_model model;
    static scenario sc;
    static mc_campaign c;
    const msd_body base = {.mass = 100.0, .inertia = {{10, 0, 0}, {0, 12, 0}, {0, 0, 14}}};
    const msd_link link = {
        .body = {.mass = 5.0, .com = {0.5, 0, 0}, .inertia = {{0.1, 0, 0}, {0, 0.4, 0}, {0, 0, 0.4}}},
        .b = {1, 0, 0}, .q = {1, 0, 0, 0}, .axis = {0, 0, 1}};
    if (msd_model_build(&model, &base, &link, 1) != MSD_OK) {
        return MSD_ERR_NULL;
    }
    scenario_defaults(&sc);
    *line = -1;
    return mc_parse(text, len, &model, &sc, &c, line, msg, 100);
}

static void the_dispersion_reader_keeps_its_lines_and_messages(void)
{
    int line = 0;
    char msg[100];
    size_t len = make_text("# c\r\n\nseed 7 # here\r\n", ' ', 0, "runs 3\n");
    CHECK_STATUS(campaign_of(len, &line, msg), MSD_OK);
    len = make_text("seed 1\n", 'x', LONG_LINE + 1, "\n");
    CHECK_STATUS(campaign_of(len, &line, msg), MSD_ERR_CAPACITY);
    CHECK_MSG(line == 2 && strcmp(msg, "line longer than 1023 characters") == 0, "%d: %s", line,
              msg);
    len = make_text("seed 1\n\n#", '\0', 1, "\n");
    CHECK_STATUS(campaign_of(len, &line, msg), MSD_ERR_PARSE);
    CHECK_MSG(line == 3 && strcmp(msg, "NUL byte in the text") == 0, "%d: %s", line, msg);
    len = make_text("seed 1\nrun", 's', 1, " 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16\n");
    CHECK_STATUS(campaign_of(len, &line, msg), MSD_ERR_CAPACITY);
    CHECK_MSG(line == 2 && strcmp(msg, "more than 16 words on a line") == 0, "%d: %s", line, msg);
    /* no seed: reported at the last line read (blank and comment lines count), 1 if none */
    len = make_text("\n# c\n\n", ' ', 0, "");
    CHECK_STATUS(campaign_of(len, &line, msg), MSD_ERR_MISSING);
    CHECK_MSG(line == 3 && strstr(msg, "no 'seed S' line") == msg, "%d: %s", line, msg);
    len = make_text("", ' ', 0, "");
    CHECK_STATUS(campaign_of(len, &line, msg), MSD_ERR_MISSING);
    CHECK(line == 1);
}

int main(void)
{
    RUN(lines_are_split_into_tokens_without_comments_and_blank_lines);
    RUN(limits_fail_at_their_line_with_their_message);
    RUN(the_scenario_reader_keeps_its_lines_and_messages);
    RUN(the_dispersion_reader_keeps_its_lines_and_messages);
    return TU_RESULT();
}
