/* line_tokens.c - the line tokenizer of the tools' text formats (line_tokens.h). */
#include "line_tokens.h"

#include <stdio.h>
#include <string.h>

static int is_blank(char ch)
{
    return ch == ' ' || ch == '\t' || ch == '\r';
}

/* Copies the next line (without its LF) into buf: MSD_OK, or the line's error. */
static msd_status read_line(tool_line_reader *r, char buf[TOOL_LINE_MAX], char *msg, size_t size)
{
    size_t k = 0;
    ++r->line;
    while (r->pos < r->len && r->text[r->pos] != '\n') {
        if (k + 1 >= TOOL_LINE_MAX) {
            snprintf(msg, size, "%s", "line longer than 1023 characters");
            return MSD_ERR_CAPACITY;
        }
        if (r->text[r->pos] == '\0') {
            snprintf(msg, size, "%s", "NUL byte in the text");
            return MSD_ERR_PARSE;
        }
        buf[k++] = r->text[r->pos++];
    }
    ++r->pos; /* the LF */
    buf[k] = '\0';
    return MSD_OK;
}

/* Cuts buf at its comment and points tok[0..*nt) at its tokens: MSD_OK, or too many. */
static msd_status split_line(const tool_line_reader *r, char *buf, char **tok, int *nt,
                             char *msg, size_t size)
{
    char *hash = strchr(buf, '#');
    if (hash != NULL) {
        *hash = '\0';
    }
    *nt = 0;
    for (char *p = buf; *p != '\0';) {
        while (is_blank(*p)) {
            *p++ = '\0';
        }
        if (*p == '\0') {
            break;
        }
        if (*nt == r->max_tokens) {
            snprintf(msg, size, "more than %d %s on a line", r->max_tokens, r->noun);
            return MSD_ERR_CAPACITY;
        }
        tok[(*nt)++] = p;
        while (*p != '\0' && !is_blank(*p)) {
            ++p;
        }
    }
    return MSD_OK;
}

msd_status tool_line_next(tool_line_reader *r, char buf[TOOL_LINE_MAX], char **tok, int *nt,
                          char *msg, size_t size)
{
    *nt = 0;
    while (r->pos < r->len) {
        msd_status st = read_line(r, buf, msg, size);
        if (st == MSD_OK) {
            st = split_line(r, buf, tok, nt, msg, size);
        }
        if (st != MSD_OK || *nt > 0) {
            return st;
        }
    }
    return MSD_OK;
}
