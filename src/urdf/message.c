/* message.c - the error record of a failed load: the first error's status, line and one-line
 * message "<file>:<line>: <text>" (msd_urdf.h, ERRORS); the warnings of a load, in the same
 * form (msd_urdf.h, WARNINGS); the quoting of input in them. */
#include "urdf_internal.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

_Static_assert(MSD_URDF_MESSAGE_MAX >= LABEL_MAX + 1 + 10 + 2 + TEXT_MAX + 1,
               "msd_urdf_error.message cannot hold the longest message");
_Static_assert(sizeof(((msd_urdf_parser *)0)->label) > LABEL_MAX, "label too small");

/* "<label>:<line>: <text>" into msg ("line <line>: <text>" without a file label,
 * "<label>: <text>" without a line); control bytes become '?' so that the message stays on
 * one line. MSD_URDF_MESSAGE_MAX holds the longest message whole; should a text ever be
 * longer, the message ends with "..." rather than being cut without a mark. */
static void format_message(const msd_urdf_parser *p, char msg[MSD_URDF_MESSAGE_MAX], int line,
                           const char *fmt, va_list ap)
{
    char text[MSD_URDF_MESSAGE_MAX];
    int n = vsnprintf(text, sizeof(text), fmt, ap);
    if (n < 0) {
        text[0] = '\0';
        n = 0;
    }
    int w = 0;
    if (line > 0 && p->label[0] != '\0') {
        w = snprintf(msg, MSD_URDF_MESSAGE_MAX, "%s:%d: ", p->label, line);
    } else if (line > 0) {
        w = snprintf(msg, MSD_URDF_MESSAGE_MAX, "line %d: ", line);
    } else if (p->label[0] != '\0') {
        w = snprintf(msg, MSD_URDF_MESSAGE_MAX, "%s: ", p->label);
    }
    if (w <= 0) {
        msg[0] = '\0';
        w = 0;
    }
    size_t k = strlen(msg);
    for (size_t i = 0; i < sizeof(text) && text[i] != '\0' && k + 1 < MSD_URDF_MESSAGE_MAX; ++i) {
        msg[k++] = text[i];
    }
    msg[k] = '\0';
    if ((size_t)w + (size_t)n >= MSD_URDF_MESSAGE_MAX) {
        memcpy(msg + MSD_URDF_MESSAGE_MAX - 4, "...", 4);
    }
    for (size_t i = 0; i < MSD_URDF_MESSAGE_MAX && msg[i] != '\0'; ++i) {
        if ((unsigned char)msg[i] < 0x20) {
            msg[i] = '?';
        }
    }
}

/* Record the first error of the load in p->err (later ones are ignored). */
msd_status msd_urdf_fail(msd_urdf_parser *p, msd_status s, int line, const char *fmt, ...)
{
    if (p->err.status != MSD_OK) {
        return p->err.status;
    }
    va_list ap;
    va_start(ap, fmt);
    format_message(p, p->err.message, line, fmt, ap);
    va_end(ap);
    p->err.status = s;
    p->err.line = line;
    return s;
}

/* Record a warning: the first MSD_URDF_MAX_WARNINGS kept, every one counted. */
void msd_urdf_warn(msd_urdf_parser *p, int line, const char *fmt, ...)
{
    if (p->n_warnings < MSD_URDF_MAX_WARNINGS) {
        va_list ap;
        va_start(ap, fmt);
        format_message(p, p->warning[p->n_warnings], line, fmt, ap);
        va_end(ap);
    }
    ++p->n_warnings; /* at most one per <joint>: no overflow */
}

/* Quoting a piece of the input in a message: "'%.*s%s'" with QUOTE(n, s) shows at most
 * SHOWN_MAX bytes of it (cut at a UTF-8 character boundary) and "..." when it is longer. */
int msd_urdf_shown(const char *s, size_t n)
{
    if (n <= SHOWN_MAX) {
        return (int)n;
    }
    size_t k = SHOWN_MAX;
    while (k > 0 && ((unsigned char)s[k] & 0xC0u) == 0x80u) {
        --k; /* s[k] continues a character: cut before the character */
    }
    return (int)k;
}

const char *msd_urdf_cut_mark(size_t n)
{
    return n > SHOWN_MAX ? "..." : "";
}


/* The path as messages show it: whole up to LABEL_MAX bytes, else "..." and its last bytes
 * from the start of a UTF-8 character. */
void msd_urdf_set_label(msd_urdf_parser *p, const char *path)
{
    p->label[0] = '\0';
    if (path != NULL) {
        const size_t n = strlen(path);
        size_t from = n > LABEL_MAX ? n - (LABEL_MAX - 3) : 0;
        while (from > 0 && from < n && ((unsigned char)path[from] & 0xC0u) == 0x80u) {
            ++from; /* inside a UTF-8 character: start at the next one */
        }
        const int w = snprintf(p->label, sizeof(p->label), "%s%s", from > 0 ? "..." : "",
                               path + from);
        (void)w;
    }
}
