/* line_tokens.h - the line tokenizer of the tools' text formats (msd-sim scenarios,
 * tools/msd_sim/scenario.h; msd-mc dispersions, tools/msd_mc/dispersion.h): lines end with LF
 * (a CR before it is blank), '#' starts a comment to the end of the line, tokens are separated
 * by spaces, tabs and CRs, and lines without a token are skipped. No heap; every loop is
 * bounded by the text's length or TOOL_LINE_MAX. */
#ifndef MSD_TOOL_LINE_TOKENS_H
#define MSD_TOOL_LINE_TOKENS_H

#include "msd.h"

#include <stddef.h>

#define TOOL_LINE_MAX 1024 /* bytes of a line, its NUL included: 1023 characters */

/* The reader of one text. Set text, len, max_tokens (the format's limit; at most the length of
 * the caller's token array) and noun (what a token is called in the message, "values",
 * "words"); line and pos start at 0. */
typedef struct tool_line_reader {
    const char *text;
    size_t len;
    int max_tokens;
    const char *noun;
    size_t pos; /* next byte to read */
    int line;   /* 1-based number of the line last read; 0 before the first */
} tool_line_reader;

/* Reads the next line that holds a token into buf (TOOL_LINE_MAX bytes) and points tok[0..*nt)
 * at its tokens (NUL-terminated, inside buf): MSD_OK with *nt > 0, or MSD_OK with *nt = 0 at
 * the end of the text. A line of TOOL_LINE_MAX characters or more: MSD_ERR_CAPACITY "line
 * longer than 1023 characters"; a NUL byte: MSD_ERR_PARSE "NUL byte in the text"; more than
 * max_tokens tokens: MSD_ERR_CAPACITY "more than <max_tokens> <noun> on a line" (the message
 * in msg[0..size), r->line the line at fault). */
msd_status tool_line_next(tool_line_reader *r, char buf[TOOL_LINE_MAX], char **tok, int *nt,
                          char *msg, size_t size);

#endif /* MSD_TOOL_LINE_TOKENS_H */
