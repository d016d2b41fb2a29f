/* urdf.c - URDF import and export (msd_urdf.h).
 * Reading: a strict minimal XML tokenizer -> link and joint records -> tree checks ->
 * fixed-joint merging (exact mass properties, composed origins) -> the serial chain ->
 * msd_model_build. Writing: every field at %.17g plus the msd_* extensions, so that the text
 * loads back to the identical model. */
#include "msd_urdf.h"
#include "msd_internal.h"
#include "out_file.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

_Static_assert(MSD_URDF_PATH_MAX == MSD_OUT_PATH_MAX, "msd_urdf.h and out_file.h disagree on paths");

#define QUAT_UNIT_TOL 1e-6 /* msd_quat within this of unit norm (as msd_model_build requires) */
#define QUAT_RPY_TOL 1e-6  /* largest rotation between msd_quat and rpy, rad */
#define NUMBER_MAX 128     /* longest number token, bytes */
#define VALUE_MAX 512      /* longest decoded numeric attribute value, bytes */
#define SHOWN_MAX 40       /* longest piece of input quoted in a message, bytes */
#define LABEL_MAX 63       /* longest path in a message; a longer one: "..." and its end */
/* The longest text after "<label>:<line>: " (three names, 80 bytes of words and numbers:
 * "serial chains only: ..."); every message must fit MSD_URDF_MESSAGE_MAX whole. */
#define TEXT_MAX (3 * (MSD_NAME_MAX - 1) + 80)
_Static_assert(MSD_URDF_MESSAGE_MAX >= LABEL_MAX + 1 + 10 + 2 + TEXT_MAX + 1,
               "msd_urdf_error.message cannot hold the longest message");
_Static_assert(sizeof(((msd_urdf_parser *)0)->label) > LABEL_MAX, "label too small");

enum { JOINT_REVOLUTE = 1, JOINT_FIXED = 2 };
enum { EL_NONE = 0, EL_ROBOT, EL_LINK, EL_INERTIAL, EL_JOINT, EL_LEAF, EL_SKIP };
enum { TOKEN_OPEN, TOKEN_CLOSE, TOKEN_END };

#if defined(__GNUC__) || defined(__clang__)
#define MSD_PRINTF(f, a) __attribute__((format(printf, f, a)))
#else
#define MSD_PRINTF(f, a)
#endif

/* ---- errors ---- */

static msd_status fail(msd_urdf_parser *p, msd_status s, int line, const char *fmt, ...)
    MSD_PRINTF(4, 5);

/* Record the first error as "<label>:<line>: <text>" ("line <line>: <text>" without a file
 * label, "<label>: <text>" without a line); control bytes become '?' so that the message stays
 * on one line. MSD_URDF_MESSAGE_MAX holds the longest message whole; should a text ever be
 * longer, the message ends with "..." rather than being cut without a mark. */
static msd_status fail(msd_urdf_parser *p, msd_status s, int line, const char *fmt, ...)
{
    if (p->err.status != MSD_OK) {
        return p->err.status;
    }
    char text[MSD_URDF_MESSAGE_MAX];
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(text, sizeof(text), fmt, ap);
    va_end(ap);
    if (n < 0) {
        text[0] = '\0';
        n = 0;
    }
    char *msg = p->err.message;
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
    p->err.status = s;
    p->err.line = line;
    return s;
}

/* Quoting a piece of the input in a message: "'%.*s%s'" with QUOTE(n, s) shows at most
 * SHOWN_MAX bytes of it (cut at a UTF-8 character boundary) and "..." when it is longer. */
static int shown(const char *s, size_t n)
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

static const char *cut_mark(size_t n)
{
    return n > SHOWN_MAX ? "..." : "";
}

#define QUOTE(n, s) shown((s), (n)), (s), cut_mark(n)

/* The decimal point of the current locale ("." in C), as printf writes it. */
static void locale_decimal_point(char dp[8])
{
    char t[32];
    const int n = snprintf(t, sizeof(t), "%.1f", 0.5);
    size_t k = 0;
    for (size_t i = 1; n > 0 && i < sizeof(t) && t[i] != '\0' && t[i] != '5' && k < 7; ++i) {
        dp[k++] = t[i];
    }
    if (k == 0) {
        dp[k++] = '.';
    }
    dp[k] = '\0';
}

/* ---- XML tokenizer ---- */

static int byte_at(const msd_urdf_parser *p, size_t i)
{
    return i < p->len ? (unsigned char)p->src[i] : -1;
}

static int is_space(int c)
{
    return c == ' ' || c == '\t' || c == '\n' || c == '\r';
}

/* Bytes XML 1.0 forbids: NUL and the control characters other than tab, LF, CR. */
static int is_forbidden(int c)
{
    return c >= 0 && c < 0x20 && !is_space(c);
}

static int is_name_start(int c)
{
    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_' || c == ':' || c >= 0x80;
}

static int is_name_char(int c)
{
    return is_name_start(c) || (c >= '0' && c <= '9') || c == '-' || c == '.';
}

static int starts_with(const msd_urdf_parser *p, const char *s)
{
    const size_t n = strlen(s);
    return p->len - p->pos >= n && memcmp(p->src + p->pos, s, n) == 0;
}

/* 1 when s[i] ends a line: LF, CR LF (counted at the LF) or a lone CR (old Mac files), so that
 * each convention counts every line end once. */
static int ends_line(const char *s, size_t len, size_t i)
{
    return s[i] == '\n' || (s[i] == '\r' && (i + 1 >= len || s[i + 1] != '\n'));
}

/* Step over one byte, counting lines. */
static void step(msd_urdf_parser *p)
{
    p->line += ends_line(p->src, p->len, p->pos);
    ++p->pos;
}

/* Skip white space; nonzero when there was some. */
static int skip_space(msd_urdf_parser *p)
{
    const size_t start = p->pos;
    while (p->pos < p->len && is_space(byte_at(p, p->pos))) {
        step(p);
    }
    return p->pos > start;
}

/* Skip `first` bytes, then up to just past `end`; 0 when the input ends first. */
static int skip_past(msd_urdf_parser *p, size_t first, const char *end)
{
    p->pos += first;
    while (p->pos < p->len) {
        if (starts_with(p, end)) {
            p->pos += strlen(end);
            return 1;
        }
        step(p);
    }
    return 0;
}

/* The reference at s[i] == '&' among s[0..len): &lt; &gt; &amp; &quot; &apos; &#N; &#xH;.
 * Its length, with its code point in *cp; 0 when it is not a valid reference. */
static size_t reference_at(const char *s, size_t len, size_t i, unsigned long *cp)
{
    static const char names[5][6] = {"lt;", "gt;", "amp;", "quot;", "apos;"};
    static const char chars[5] = {'<', '>', '&', '"', '\''};
    for (int e = 0; e < 5; ++e) {
        const size_t n = strlen(names[e]);
        if (len - i - 1 >= n && memcmp(s + i + 1, names[e], n) == 0) {
            *cp = (unsigned char)chars[e];
            return n + 1;
        }
    }
    if (i + 1 >= len || s[i + 1] != '#') {
        return 0;
    }
    size_t j = i + 2;
    const int hex = j < len && s[j] == 'x';
    j += (size_t)hex;
    unsigned long v = 0;
    size_t digits = 0;
    for (; j < len && digits < 8; ++j, ++digits) {
        const int c = (unsigned char)s[j];
        int d = -1;
        if (c >= '0' && c <= '9') {
            d = c - '0';
        } else if (hex && c >= 'a' && c <= 'f') {
            d = c - 'a' + 10;
        } else if (hex && c >= 'A' && c <= 'F') {
            d = c - 'A' + 10;
        }
        if (d < 0) {
            break;
        }
        v = v * (hex ? 16u : 10u) + (unsigned long)d;
    }
    if (digits == 0 || j >= len || s[j] != ';' || v == 0 || v > 0x10FFFFul ||
        (v >= 0xD800ul && v <= 0xDFFFul)) {
        return 0;
    }
    *cp = v;
    return j + 1 - i;
}

/* UTF-8 bytes of a code point (1..0x10FFFF). */
static size_t utf8_encode(unsigned long cp, char out[4])
{
    if (cp < 0x80ul) {
        out[0] = (char)cp;
        return 1;
    }
    if (cp < 0x800ul) {
        out[0] = (char)(0xC0ul | (cp >> 6));
        out[1] = (char)(0x80ul | (cp & 0x3Ful));
        return 2;
    }
    if (cp < 0x10000ul) {
        out[0] = (char)(0xE0ul | (cp >> 12));
        out[1] = (char)(0x80ul | ((cp >> 6) & 0x3Ful));
        out[2] = (char)(0x80ul | (cp & 0x3Ful));
        return 3;
    }
    out[0] = (char)(0xF0ul | (cp >> 18));
    out[1] = (char)(0x80ul | ((cp >> 12) & 0x3Ful));
    out[2] = (char)(0x80ul | ((cp >> 6) & 0x3Ful));
    out[3] = (char)(0x80ul | (cp & 0x3Ful));
    return 4;
}

/* Character data between tags: skipped, but checked (references, forbidden bytes, nothing
 * but white space outside the root element). */
static msd_status skip_text(msd_urdf_parser *p)
{
    while (p->pos < p->len && p->src[p->pos] != '<') {
        const int c = byte_at(p, p->pos);
        if (is_forbidden(c)) {
            return fail(p, MSD_ERR_PARSE, p->line, "control byte %d in the input", c);
        }
        if (!is_space(c) && p->depth == 0) {
            return fail(p, MSD_ERR_PARSE, p->line, "text outside the <robot> element");
        }
        if (c == '&') {
            unsigned long cp = 0;
            const size_t n = reference_at(p->src, p->len, p->pos, &cp);
            if (n == 0) {
                return fail(p, MSD_ERR_PARSE, p->line, "malformed reference (write '&' as &amp;)");
            }
            p->pos += n;
            continue;
        }
        step(p);
    }
    return MSD_OK;
}

static void scan_name(msd_urdf_parser *p, size_t *start, size_t *n)
{
    *start = p->pos;
    while (p->pos < p->len && is_name_char(byte_at(p, p->pos))) {
        ++p->pos;
    }
    *n = p->pos - *start;
}

/* A quoted attribute value, at its opening quote. */
static msd_status scan_value(msd_urdf_parser *p, msd_urdf_attr_rec *a)
{
    const int quote = byte_at(p, p->pos);
    ++p->pos;
    a->value = p->pos;
    while (p->pos < p->len) {
        const int c = byte_at(p, p->pos);
        if (c == quote) {
            a->value_len = p->pos - a->value;
            ++p->pos;
            return MSD_OK;
        }
        if (c == '<') {
            return fail(p, MSD_ERR_PARSE, p->line, "'<' in an attribute value");
        }
        if (is_forbidden(c)) {
            return fail(p, MSD_ERR_PARSE, p->line, "control byte %d in the input", c);
        }
        if (c == '&') {
            unsigned long cp = 0;
            const size_t n = reference_at(p->src, p->len, p->pos, &cp);
            if (n == 0) {
                return fail(p, MSD_ERR_PARSE, p->line, "malformed reference (write '&' as &amp;)");
            }
            p->pos += n;
            continue;
        }
        step(p);
    }
    return fail(p, MSD_ERR_PARSE, a->line, "attribute '%.*s%s': value not terminated",
                QUOTE(a->name_len, p->src + a->name));
}

/* name = 'value' or "value", after the white space that precedes it. */
static msd_status scan_attribute(msd_urdf_parser *p)
{
    if (p->n_attr == MSD_URDF_MAX_ATTRS) {
        return fail(p, MSD_ERR_CAPACITY, p->line, "<%.*s%s> has more than %d attributes",
                    QUOTE(p->tag_name_len, p->src + p->tag_name), MSD_URDF_MAX_ATTRS);
    }
    msd_urdf_attr_rec *a = &p->attr[p->n_attr];
    a->line = p->line;
    scan_name(p, &a->name, &a->name_len);
    skip_space(p);
    if (byte_at(p, p->pos) != '=') {
        return fail(p, MSD_ERR_PARSE, p->line, "attribute '%.*s%s' without '='",
                    QUOTE(a->name_len, p->src + a->name));
    }
    ++p->pos;
    skip_space(p);
    const int quote = byte_at(p, p->pos);
    if (quote != '"' && quote != '\'') {
        return fail(p, MSD_ERR_PARSE, p->line, "attribute '%.*s%s': value not in quotes",
                    QUOTE(a->name_len, p->src + a->name));
    }
    const msd_status s = scan_value(p, a);
    if (s != MSD_OK) {
        return s;
    }
    for (int i = 0; i < p->n_attr; ++i) {
        if (p->attr[i].name_len == a->name_len &&
            memcmp(p->src + p->attr[i].name, p->src + a->name, a->name_len) == 0) {
            return fail(p, MSD_ERR_PARSE, a->line, "duplicate attribute '%.*s%s'",
                        QUOTE(a->name_len, p->src + a->name));
        }
    }
    ++p->n_attr;
    return MSD_OK;
}

/* <name attributes> or <name attributes/>, at the '<'. */
static msd_status scan_open_tag(msd_urdf_parser *p)
{
    p->tag_line = p->line;
    ++p->pos;
    scan_name(p, &p->tag_name, &p->tag_name_len);
    p->n_attr = 0;
    p->tag_empty = 0;
    for (size_t guard = 0; guard <= p->len; ++guard) {
        const int spaced = skip_space(p);
        const int c = byte_at(p, p->pos);
        if (c == '>') {
            ++p->pos;
            return MSD_OK;
        }
        if (c == '/') {
            if (byte_at(p, p->pos + 1) != '>') {
                return fail(p, MSD_ERR_PARSE, p->line, "'/' not followed by '>' in <%.*s%s>",
                            QUOTE(p->tag_name_len, p->src + p->tag_name));
            }
            p->pos += 2;
            p->tag_empty = 1;
            return MSD_OK;
        }
        if (c < 0) {
            return fail(p, MSD_ERR_PARSE, p->tag_line, "the input ends inside the tag <%.*s%s",
                        QUOTE(p->tag_name_len, p->src + p->tag_name));
        }
        if ((!spaced || !is_name_start(c)) && c >= 0x20 && c < 0x7f) {
            return fail(p, MSD_ERR_PARSE, p->line, "unexpected character '%c' in <%.*s%s>", c,
                        QUOTE(p->tag_name_len, p->src + p->tag_name));
        }
        if (!spaced || !is_name_start(c)) { /* a control byte or a piece of a UTF-8 character */
            return fail(p, MSD_ERR_PARSE, p->line, "unexpected byte 0x%02X in <%.*s%s>",
                        (unsigned)c, QUOTE(p->tag_name_len, p->src + p->tag_name));
        }
        const msd_status s = scan_attribute(p);
        if (s != MSD_OK) {
            return s;
        }
    }
    return fail(p, MSD_ERR_PARSE, p->tag_line, "malformed tag");
}

/* </name>, at the '<'. */
static msd_status scan_close_tag(msd_urdf_parser *p)
{
    p->tag_line = p->line;
    p->n_attr = 0;
    p->pos += 2;
    if (!is_name_start(byte_at(p, p->pos))) {
        return fail(p, MSD_ERR_PARSE, p->line, "malformed closing tag");
    }
    scan_name(p, &p->tag_name, &p->tag_name_len);
    skip_space(p);
    if (byte_at(p, p->pos) != '>') {
        return fail(p, MSD_ERR_PARSE, p->line, "malformed closing tag </%.*s%s",
                    QUOTE(p->tag_name_len, p->src + p->tag_name));
    }
    ++p->pos;
    return MSD_OK;
}

/* The next opening or closing tag (comments, processing instructions, CDATA and text are
 * skipped), or the end of the input. */
static msd_status next_token(msd_urdf_parser *p, int *token)
{
    for (size_t guard = 0; guard <= p->len; ++guard) {
        const msd_status s = skip_text(p);
        if (s != MSD_OK) {
            return s;
        }
        if (p->pos >= p->len) {
            *token = TOKEN_END;
            return MSD_OK;
        }
        const int line = p->line;
        if (starts_with(p, "<?")) {
            const int after = byte_at(p, p->pos + 5);
            if (starts_with(p, "<?xml") && (is_space(after) || after == '?') &&
                p->pos != p->doc_start) {
                return fail(p, MSD_ERR_PARSE, line, "the <?xml ?> declaration must come first");
            }
            if (!skip_past(p, 2, "?>")) {
                return fail(p, MSD_ERR_PARSE, line, "unterminated <? ?>");
            }
        } else if (starts_with(p, "<!--")) {
            if (!skip_past(p, 4, "-->")) {
                return fail(p, MSD_ERR_PARSE, line, "unterminated comment");
            }
        } else if (starts_with(p, "<![CDATA[")) {
            if (p->depth == 0) {
                return fail(p, MSD_ERR_PARSE, line, "CDATA outside the <robot> element");
            }
            if (!skip_past(p, 9, "]]>")) {
                return fail(p, MSD_ERR_PARSE, line, "unterminated CDATA section");
            }
        } else if (starts_with(p, "<!")) {
            return fail(p, MSD_ERR_UNSUPPORTED, line,
                        "<!DOCTYPE> and other declarations are not supported");
        } else if (starts_with(p, "</")) {
            *token = TOKEN_CLOSE;
            return scan_close_tag(p);
        } else if (is_name_start(byte_at(p, p->pos + 1))) {
            *token = TOKEN_OPEN;
            return scan_open_tag(p);
        } else {
            return fail(p, MSD_ERR_PARSE, line, "'<' not followed by an element name");
        }
    }
    return fail(p, MSD_ERR_PARSE, p->line, "malformed input");
}

/* ---- attribute values ---- */

static int tag_is(const msd_urdf_parser *p, const char *name)
{
    const size_t n = strlen(name);
    return p->tag_name_len == n && memcmp(p->src + p->tag_name, name, n) == 0;
}

static int find_attr(const msd_urdf_parser *p, const char *name)
{
    const size_t n = strlen(name);
    for (int i = 0; i < p->n_attr; ++i) {
        if (p->attr[i].name_len == n && memcmp(p->src + p->attr[i].name, name, n) == 0) {
            return i;
        }
    }
    return -1;
}

/* The character at s[j] of an attribute value ending at s[end]: a reference decoded to UTF-8,
 * CR LF and each other tab, CR or LF as one space (XML attribute-value normalisation), any
 * other byte as itself. Its bytes in c[0..*nc); returns the input bytes it takes. */
static size_t value_char(const char *s, size_t end, size_t j, char c[4], size_t *nc)
{
    unsigned long cp = 0;
    const size_t nref = s[j] == '&' ? reference_at(s, end, j, &cp) : 0;
    if (nref > 0) {
        *nc = utf8_encode(cp, c);
        return nref;
    }
    *nc = 1;
    c[0] = s[j];
    if (is_space((unsigned char)s[j])) {
        c[0] = ' ';
    }
    return s[j] == '\r' && j + 1 < end && s[j + 1] == '\n' ? 2 : 1;
}

/* The value of attribute i, decoded by value_char, into out (cap bytes with the NUL); 0 if it
 * does not fit. */
static int decode_attr(const msd_urdf_parser *p, int i, char *out, size_t cap)
{
    const msd_urdf_attr_rec *a = &p->attr[i];
    const size_t end = a->value + a->value_len;
    size_t k = 0;
    for (size_t j = a->value; j < end;) {
        char c[4];
        size_t nc = 0;
        j += value_char(p->src, end, j, c, &nc);
        if (k + nc >= cap) {
            return 0;
        }
        memcpy(out + k, c, nc);
        k += nc;
    }
    out[k] = '\0';
    return 1;
}

/* The line of byte `at` of attribute i's decoded value (a value may span lines). */
static int value_line(const msd_urdf_parser *p, int i, size_t at)
{
    const msd_urdf_attr_rec *a = &p->attr[i];
    const size_t end = a->value + a->value_len;
    int line = a->line;
    for (size_t j = a->name, k = 0; j < end && (j < a->value || k < at);) {
        if (j < a->value) { /* the name, '=' and the quote: white space may hold line ends */
            line += ends_line(p->src, end, j);
            ++j;
            continue;
        }
        char c[4];
        size_t nc = 0;
        const size_t taken = value_char(p->src, end, j, c, &nc);
        for (size_t t = 0; t < taken; ++t) {
            line += ends_line(p->src, end, j + t);
        }
        j += taken;
        k += nc;
    }
    return line;
}

/* Attribute key of the current tag as a name. Absent: MSD_ERR_MISSING when required (and
 * then empty is missing too); longer than MSD_NAME_MAX - 1 bytes: MSD_ERR_CAPACITY. */
static msd_status read_name(msd_urdf_parser *p, const char *key, int required,
                            char out[MSD_NAME_MAX], int *found)
{
    const int i = find_attr(p, key);
    if (found != NULL) {
        *found = i >= 0;
    }
    if (i < 0) {
        return required ? fail(p, MSD_ERR_MISSING, p->tag_line, "%s: <%.*s%s> without %s",
                               p->context, QUOTE(p->tag_name_len, p->src + p->tag_name), key)
                        : MSD_OK;
    }
    if (!decode_attr(p, i, out, MSD_NAME_MAX)) {
        return fail(p, MSD_ERR_CAPACITY, p->attr[i].line,
                    "%s: %s '%.*s%s' is longer than %d bytes", p->context, key,
                    QUOTE(p->attr[i].value_len, p->src + p->attr[i].value), MSD_NAME_MAX - 1);
    }
    if (required && out[0] == '\0') {
        return fail(p, MSD_ERR_MISSING, p->attr[i].line, "%s: <%.*s%s> with an empty %s",
                    p->context, QUOTE(p->tag_name_len, p->src + p->tag_name), key);
    }
    return MSD_OK;
}

static int is_digit(int c)
{
    return c >= '0' && c <= '9';
}

/* What parse_number found. */
enum { NUM_OK, NUM_MALFORMED, NUM_LONG, NUM_OVERFLOW, NUM_UNDERFLOW };

/* One decimal number [+-]digits[.digits][(e|E)[+-]digits] (a digit on at least one side of
 * the point), converted by strtod with '.' swapped for the locale's decimal point. Hex floats,
 * inf and nan are not of this form (NUM_MALFORMED). A value beyond the doubles is
 * NUM_OVERFLOW; nonzero digits that round to zero are NUM_UNDERFLOW (a subnormal result is a
 * double like any other, and the writer may need it to write a model exactly). */
static int parse_number(const msd_urdf_parser *p, const char *s, size_t n, double *out)
{
    size_t i = 0, digits = 0, nonzero = 0;
    if (i < n && (s[i] == '+' || s[i] == '-')) {
        ++i;
    }
    for (; i < n && is_digit((unsigned char)s[i]); ++i) {
        ++digits;
        nonzero += s[i] != '0';
    }
    if (i < n && s[i] == '.') {
        for (++i; i < n && is_digit((unsigned char)s[i]); ++i) {
            ++digits;
            nonzero += s[i] != '0';
        }
    }
    if (digits == 0) {
        return NUM_MALFORMED;
    }
    if (i < n && (s[i] == 'e' || s[i] == 'E')) {
        ++i;
        if (i < n && (s[i] == '+' || s[i] == '-')) {
            ++i;
        }
        size_t exp_digits = 0;
        for (; i < n && is_digit((unsigned char)s[i]); ++i) {
            ++exp_digits;
        }
        if (exp_digits == 0) {
            return NUM_MALFORMED;
        }
    }
    if (i != n) {
        return NUM_MALFORMED;
    }
    const size_t dl = strlen(p->decimal_point);
    if (n + dl > NUMBER_MAX) {
        return NUM_LONG;
    }
    char buf[NUMBER_MAX + 8];
    size_t k = 0;
    for (size_t j = 0; j < n; ++j) {
        if (s[j] == '.') {
            memcpy(buf + k, p->decimal_point, dl);
            k += dl;
        } else {
            buf[k++] = s[j];
        }
    }
    buf[k] = '\0';
    char *end = NULL;
    const double v = strtod(buf, &end);
    if (end != buf + k) {
        return NUM_MALFORMED; /* a locale whose strtod reads less than the C syntax */
    }
    if (!isfinite(v)) {
        return NUM_OVERFLOW;
    }
    if (v == 0.0 && nonzero > 0) {
        return NUM_UNDERFLOW;
    }
    *out = v;
    return NUM_OK;
}

/* Exactly count (<= 4) numbers separated by white space from attribute key; absent: out
 * untouched and *found = 0. A bad number is reported at its own line. */
static msd_status read_numbers(msd_urdf_parser *p, const char *key, int count, double *out,
                               int *found)
{
    static const char *const why[5] = {
        "", "is not a finite decimal number",
        "is longer than the longest number accepted",
        "is out of range (overflows a double)", "is out of range (underflows to zero)"};
    const int i = find_attr(p, key);
    if (found != NULL) {
        *found = i >= 0;
    }
    if (i < 0) {
        return MSD_OK;
    }
    const int line = p->attr[i].line;
    const char *tag = p->src + p->tag_name;
    char text[VALUE_MAX];
    if (!decode_attr(p, i, text, sizeof(text))) {
        return fail(p, MSD_ERR_PARSE, line, "%s: <%.*s%s %s>: value too long", p->context,
                    QUOTE(p->tag_name_len, tag), key);
    }
    double v[4] = {0.0, 0.0, 0.0, 0.0};
    int got = 0;
    size_t j = 0;
    while (j < sizeof(text) && text[j] != '\0') {
        if (text[j] == ' ') {
            ++j;
            continue;
        }
        size_t k = j;
        while (k < sizeof(text) && text[k] != '\0' && text[k] != ' ') {
            ++k;
        }
        if (got == count || got == 4) {
            return fail(p, MSD_ERR_PARSE, value_line(p, i, j),
                        "%s: <%.*s%s %s>: more than %d number%s", p->context,
                        QUOTE(p->tag_name_len, tag), key, count, count == 1 ? "" : "s");
        }
        const int kind = parse_number(p, text + j, k - j, &v[got]);
        if (kind != NUM_OK) {
            return fail(p, MSD_ERR_PARSE, value_line(p, i, j), "%s: <%.*s%s %s>: '%.*s%s' %s",
                        p->context, QUOTE(p->tag_name_len, tag), key, QUOTE(k - j, text + j),
                        why[kind]);
        }
        ++got;
        j = k;
    }
    if (got != count) {
        return fail(p, MSD_ERR_PARSE, line, "%s: <%.*s%s %s>: expected %d number%s, found %d",
                    p->context, QUOTE(p->tag_name_len, tag), key, count, count == 1 ? "" : "s",
                    got);
    }
    memcpy(out, v, (size_t)count * sizeof(double));
    return MSD_OK;
}

/* The line of attribute key of the current tag, which is present. */
static int attr_line(const msd_urdf_parser *p, const char *key)
{
    const int i = find_attr(p, key);
    return i >= 0 ? p->attr[i].line : p->tag_line;
}

/* A required single number. */
static msd_status read_required(msd_urdf_parser *p, const char *key, double *out)
{
    int found = 0;
    const msd_status s = read_numbers(p, key, 1, out, &found);
    if (s == MSD_OK && !found) {
        return fail(p, MSD_ERR_MISSING, p->tag_line, "%s: <%.*s%s> without %s", p->context,
                    QUOTE(p->tag_name_len, p->src + p->tag_name), key);
    }
    return s;
}

/* A second occurrence of an element that may appear once (its line is *seen). */
static msd_status once(msd_urdf_parser *p, int *seen)
{
    if (*seen != 0) {
        return fail(p, MSD_ERR_PARSE, p->tag_line, "%s: a second <%.*s%s> (first at line %d)",
                    p->context, QUOTE(p->tag_name_len, p->src + p->tag_name), *seen);
    }
    *seen = p->tag_line;
    return MSD_OK;
}

/* ---- rotations ---- */

/* out = a b, Hamilton product (out may not alias a or b) */
static void quat_mul(const double a[4], const double b[4], double out[4])
{
    out[0] = a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3];
    out[1] = a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2];
    out[2] = a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1];
    out[3] = a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0];
}

static double quat_norm(const double q[4])
{
    return sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
}

/* URDF rpy (fixed-axis roll, pitch, yaw): R = Rz(yaw) Ry(pitch) Rx(roll), q = qz qy qx. */
static void quat_from_rpy(const double rpy[3], double q[4])
{
    const double cr = cos(0.5 * rpy[0]), sr = sin(0.5 * rpy[0]);
    const double cp = cos(0.5 * rpy[1]), sp = sin(0.5 * rpy[1]);
    const double cy = cos(0.5 * rpy[2]), sy = sin(0.5 * rpy[2]);
    q[0] = cr * cp * cy + sr * sp * sy;
    q[1] = sr * cp * cy - cr * sp * sy;
    q[2] = cr * sp * cy + sr * cp * sy;
    q[3] = cr * cp * sy - sr * sp * cy;
}

/* rpy of a unit quaternion: pitch and yaw from the first column of R, then roll from the
 * rest, Rx(roll) = Ry(pitch)^T Rz(yaw)^T R, so the angles reproduce R to rounding even at
 * pitch = +-90 deg. */
static void rpy_from_quat(const double q[4], double rpy[3])
{
    msd_mat3 R;
    msd_quat_to_matrix(q, &R);
    const double yaw = atan2(R.m[1][0], R.m[0][0]);
    const double pitch = atan2(-R.m[2][0], hypot(R.m[0][0], R.m[1][0]));
    const double cy = cos(yaw), sy = sin(yaw), cp = cos(pitch), sp = sin(pitch);
    /* column 1 of Rz(yaw)^T R, then rows 1, 2 of Ry(pitch)^T times it */
    const double a0 = cy * R.m[0][1] + sy * R.m[1][1];
    const double a1 = -sy * R.m[0][1] + cy * R.m[1][1];
    const double a2 = R.m[2][1];
    rpy[0] = atan2(sp * a0 + cp * a2, a1);
    rpy[1] = pitch;
    rpy[2] = yaw;
}

/* out = R I R^T, exactly symmetric */
static void rotate_inertia(const msd_mat3 *R, const double I[3][3], double out[3][3])
{
    double RI[3][3];
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            RI[i][j] = R->m[i][0] * I[0][j] + R->m[i][1] * I[1][j] + R->m[i][2] * I[2][j];
        }
    }
    for (int i = 0; i < 3; ++i) {
        for (int j = i; j < 3; ++j) {
            out[i][j] = RI[i][0] * R->m[j][0] + RI[i][1] * R->m[j][1] + RI[i][2] * R->m[j][2];
            out[j][i] = out[i][j];
        }
    }
}

/* ---- URDF elements -> records ---- */

static msd_status start_link(msd_urdf_parser *p)
{
    snprintf(p->context, sizeof(p->context), "link");
    if (p->n_links == MSD_URDF_MAX_ELEMENTS) {
        return fail(p, MSD_ERR_CAPACITY, p->tag_line,
                    "more than %d <link> elements (MSD_URDF_MAX_ELEMENTS)", MSD_URDF_MAX_ELEMENTS);
    }
    msd_urdf_link_rec *l = &p->link[p->n_links++];
    memset(l, 0, sizeof(*l));
    l->line = p->tag_line;
    msd_status s = read_name(p, "name", 1, l->name, NULL);
    if (s != MSD_OK) {
        return s;
    }
    snprintf(p->context, sizeof(p->context), "link '%s'", l->name);
    int has_msd_name = 0;
    s = read_name(p, "msd_name", 0, l->body_name, &has_msd_name);
    if (!has_msd_name) {
        memcpy(l->body_name, l->name, sizeof(l->name));
    }
    return s;
}

static msd_status start_joint(msd_urdf_parser *p)
{
    snprintf(p->context, sizeof(p->context), "joint");
    if (p->n_joints == MSD_URDF_MAX_ELEMENTS) {
        return fail(p, MSD_ERR_CAPACITY, p->tag_line,
                    "more than %d <joint> elements (MSD_URDF_MAX_ELEMENTS)", MSD_URDF_MAX_ELEMENTS);
    }
    msd_urdf_joint_rec *j = &p->joint[p->n_joints++];
    memset(j, 0, sizeof(*j));
    j->line = p->tag_line;
    j->quat[0] = 1.0;
    j->axis[0] = 1.0;
    j->parent_link = -1;
    j->child_link = -1;
    msd_status s = read_name(p, "name", 1, j->name, NULL);
    if (s != MSD_OK) {
        return s;
    }
    snprintf(p->context, sizeof(p->context), "joint '%s'", j->name);
    int has_msd_name = 0;
    s = read_name(p, "msd_name", 0, j->joint_name, &has_msd_name);
    if (s != MSD_OK) {
        return s;
    }
    if (!has_msd_name) {
        memcpy(j->joint_name, j->name, sizeof(j->name));
    }
    const int t = find_attr(p, "type");
    if (t < 0) {
        return fail(p, MSD_ERR_MISSING, p->tag_line, "%s: <joint> without type", p->context);
    }
    char type[16];
    if (!decode_attr(p, t, type, sizeof(type))) {
        type[0] = '\0';
    }
    if (strcmp(type, "revolute") == 0 || strcmp(type, "continuous") == 0) {
        j->type = JOINT_REVOLUTE;
    } else if (strcmp(type, "fixed") == 0) {
        j->type = JOINT_FIXED;
    } else if (strcmp(type, "prismatic") == 0 || strcmp(type, "floating") == 0 ||
               strcmp(type, "planar") == 0) {
        return fail(p, MSD_ERR_UNSUPPORTED, p->attr[t].line, "%s: type '%s' not supported yet",
                    p->context, type);
    } else {
        return fail(p, MSD_ERR_PARSE, p->attr[t].line, "%s: unknown type '%.*s%s'", p->context,
                    QUOTE(p->attr[t].value_len, p->src + p->attr[t].value));
    }
    return MSD_OK;
}

/* <inertia ixx ixy ixz iyy iyz izz [msd_iyx msd_izx msd_izy]/> */
static msd_status read_inertia(msd_urdf_parser *p, msd_urdf_link_rec *l)
{
    static const char keys[6][4] = {"ixx", "ixy", "ixz", "iyy", "iyz", "izz"};
    static const char lower_keys[3][8] = {"msd_iyx", "msd_izx", "msd_izy"};
    static const int rc[6][2] = {{0, 0}, {0, 1}, {0, 2}, {1, 1}, {1, 2}, {2, 2}};
    static const int lower_rc[3][2] = {{1, 0}, {2, 0}, {2, 1}};
    for (int k = 0; k < 6; ++k) {
        double v = 0.0;
        const msd_status s = read_required(p, keys[k], &v);
        if (s != MSD_OK) {
            return s;
        }
        l->inertia[rc[k][0]][rc[k][1]] = v;
        l->inertia[rc[k][1]][rc[k][0]] = v;
    }
    for (int k = 0; k < 3; ++k) {
        const msd_status s =
            read_numbers(p, lower_keys[k], 1, &l->inertia[lower_rc[k][0]][lower_rc[k][1]], NULL);
        if (s != MSD_OK) {
            return s;
        }
    }
    return MSD_OK;
}

/* A child of <inertial>: origin, mass, inertia; anything else is skipped. */
static msd_status inertial_child(msd_urdf_parser *p, int *kind)
{
    msd_urdf_link_rec *l = &p->link[p->n_links - 1];
    msd_status s = MSD_OK;
    *kind = EL_LEAF;
    if (tag_is(p, "origin")) {
        s = once(p, &l->origin_line);
        if (s == MSD_OK) {
            s = read_numbers(p, "xyz", 3, l->com, NULL);
        }
        if (s == MSD_OK) {
            s = read_numbers(p, "rpy", 3, l->rpy, NULL);
        }
    } else if (tag_is(p, "mass")) {
        s = once(p, &l->mass_line);
        if (s == MSD_OK) {
            s = read_required(p, "value", &l->mass);
        }
        if (s == MSD_OK && l->mass < 0.0) {
            s = fail(p, MSD_ERR_MASS, attr_line(p, "value"), "%s: negative mass %g kg",
                     p->context, l->mass);
        }
    } else if (tag_is(p, "inertia")) {
        s = once(p, &l->inertia_line);
        if (s == MSD_OK) {
            s = read_inertia(p, l);
        }
    } else {
        *kind = EL_SKIP;
    }
    return s;
}

/* At </inertial>: mass and inertia present; a zero mass has a zero inertia. */
static msd_status end_inertial(msd_urdf_parser *p)
{
    const msd_urdf_link_rec *l = &p->link[p->n_links - 1];
    if (l->mass_line == 0) {
        return fail(p, MSD_ERR_MISSING, l->inertial_line, "%s: <inertial> without <mass>",
                    p->context);
    }
    if (l->inertia_line == 0) {
        return fail(p, MSD_ERR_MISSING, l->inertial_line, "%s: <inertial> without <inertia>",
                    p->context);
    }
    if (l->mass == 0.0) {
        for (int i = 0; i < 9; ++i) {
            if (l->inertia[i / 3][i % 3] != 0.0) {
                return fail(p, MSD_ERR_INERTIA, l->inertia_line,
                            "%s: zero mass with a non-zero inertia", p->context);
            }
        }
    }
    return MSD_OK;
}

/* <origin xyz rpy msd_quat/> of a joint: msd_quat, when given, must be unit and agree with
 * rpy (when given too); the joint's rotation is msd_quat, else the quaternion of rpy. */
static msd_status read_joint_origin(msd_urdf_parser *p, msd_urdf_joint_rec *j)
{
    int has_rpy = 0, has_quat = 0;
    msd_status s = read_numbers(p, "xyz", 3, j->xyz, NULL);
    if (s == MSD_OK) {
        s = read_numbers(p, "rpy", 3, j->rpy, &has_rpy);
    }
    if (s == MSD_OK) {
        s = read_numbers(p, "msd_quat", 4, j->quat, &has_quat);
    }
    if (s != MSD_OK) {
        return s;
    }
    j->has_quat = has_quat;
    if (!has_quat) {
        quat_from_rpy(j->rpy, j->quat);
        return MSD_OK;
    }
    const int line = attr_line(p, "msd_quat");
    const double n = quat_norm(j->quat);
    if (!(fabs(n - 1.0) <= QUAT_UNIT_TOL)) {
        return fail(p, MSD_ERR_QUATERNION, line, "%s: msd_quat is not a unit quaternion (norm %g)",
                    p->context, n);
    }
    if (has_rpy) {
        /* |q1 - q2| (sign chosen) is the rotation angle between them over 2, to rounding */
        double q_rpy[4], d_minus = 0.0, d_plus = 0.0;
        quat_from_rpy(j->rpy, q_rpy);
        for (int i = 0; i < 4; ++i) {
            const double qi = j->quat[i] / n;
            d_minus += (qi - q_rpy[i]) * (qi - q_rpy[i]);
            d_plus += (qi + q_rpy[i]) * (qi + q_rpy[i]);
        }
        const double angle = 2.0 * sqrt(fmin(d_minus, d_plus));
        if (!(angle <= QUAT_RPY_TOL)) {
            return fail(p, MSD_ERR_PARSE, line,
                        "%s: msd_quat and rpy differ by %.3g rad (edit one, delete the other)",
                        p->context, angle);
        }
    }
    return MSD_OK;
}

/* A child of <joint>: parent, child, origin, axis, dynamics; mimic is unsupported; anything
 * else (limit, safety_controller, calibration, ...) is skipped. */
static msd_status joint_child(msd_urdf_parser *p, int *kind)
{
    msd_urdf_joint_rec *j = &p->joint[p->n_joints - 1];
    msd_status s = MSD_OK;
    *kind = EL_LEAF;
    if (tag_is(p, "parent") || tag_is(p, "child")) {
        const int parent = tag_is(p, "parent");
        s = once(p, parent ? &j->parent_line : &j->child_line);
        if (s == MSD_OK) {
            s = read_name(p, "link", 1, parent ? j->parent : j->child, NULL);
        }
    } else if (tag_is(p, "origin")) {
        s = once(p, &j->origin_line);
        if (s == MSD_OK) {
            s = read_joint_origin(p, j);
        }
    } else if (tag_is(p, "axis")) {
        s = once(p, &j->axis_line);
        if (s == MSD_OK) {
            s = read_numbers(p, "xyz", 3, j->axis, NULL);
        }
    } else if (tag_is(p, "dynamics")) {
        s = once(p, &j->dynamics_line);
        if (s == MSD_OK) {
            s = read_numbers(p, "damping", 1, &j->damping, NULL);
        }
        if (s == MSD_OK && j->damping < 0.0) {
            s = fail(p, MSD_ERR_PARSE, attr_line(p, "damping"),
                     "%s: negative damping %g N m s/rad (a joint damper dissipates energy)",
                     p->context, j->damping);
        }
        if (s == MSD_OK) {
            s = read_numbers(p, "msd_spring_k", 1, &j->spring_k, NULL);
        }
        if (s == MSD_OK) {
            s = read_numbers(p, "msd_spring_theta0", 1, &j->spring_theta0, NULL);
        }
    } else if (tag_is(p, "mimic")) {
        s = fail(p, MSD_ERR_UNSUPPORTED, p->tag_line, "%s: <mimic> not supported yet",
                 p->context);
    } else {
        *kind = EL_SKIP;
    }
    return s;
}

static msd_status end_joint(msd_urdf_parser *p)
{
    const msd_urdf_joint_rec *j = &p->joint[p->n_joints - 1];
    if (j->parent_line == 0 || j->child_line == 0) {
        return fail(p, MSD_ERR_MISSING, j->line, "%s: no <%s>", p->context,
                    j->parent_line == 0 ? "parent" : "child");
    }
    return MSD_OK;
}

/* The checks made when an element of this kind, opened at `line`, closes. */
static msd_status close_kind(msd_urdf_parser *p, int kind, int line)
{
    if (kind == EL_INERTIAL) {
        return end_inertial(p);
    }
    if (kind == EL_JOINT) {
        return end_joint(p);
    }
    if (kind == EL_ROBOT) {
        p->root_done = line; /* > 0: the line of <robot>, for errors of the whole model */
    }
    return MSD_OK;
}

/* An opening tag: what it is depends on its parent; unknown elements are skipped whole. */
static msd_status open_element(msd_urdf_parser *p)
{
    if (p->depth == MSD_URDF_MAX_DEPTH) {
        return fail(p, MSD_ERR_CAPACITY, p->tag_line,
                    "elements nested deeper than %d (MSD_URDF_MAX_DEPTH)", MSD_URDF_MAX_DEPTH);
    }
    const int parent = p->depth > 0 ? p->open[p->depth - 1].kind : EL_NONE;
    int kind = EL_SKIP;
    msd_status s = MSD_OK;
    if (parent == EL_NONE) {
        if (p->root_done) {
            return fail(p, MSD_ERR_PARSE, p->tag_line, "<%.*s%s> after the root element",
                        QUOTE(p->tag_name_len, p->src + p->tag_name));
        }
        if (!tag_is(p, "robot")) {
            return fail(p, MSD_ERR_PARSE, p->tag_line, "the root element is <%.*s%s>, not <robot>",
                        QUOTE(p->tag_name_len, p->src + p->tag_name));
        }
        kind = EL_ROBOT;
    } else if (parent == EL_ROBOT && tag_is(p, "link")) {
        kind = EL_LINK;
        s = start_link(p);
    } else if (parent == EL_ROBOT && tag_is(p, "joint")) {
        kind = EL_JOINT;
        s = start_joint(p);
    } else if (parent == EL_LINK && tag_is(p, "inertial")) {
        kind = EL_INERTIAL;
        s = once(p, &p->link[p->n_links - 1].inertial_line);
    } else if (parent == EL_INERTIAL) {
        s = inertial_child(p, &kind);
    } else if (parent == EL_JOINT) {
        s = joint_child(p, &kind);
    }
    if (s != MSD_OK) {
        return s;
    }
    if (p->tag_empty) {
        return close_kind(p, kind, p->tag_line);
    }
    msd_urdf_open_rec *o = &p->open[p->depth++];
    o->name = p->tag_name;
    o->name_len = p->tag_name_len;
    o->kind = kind;
    o->line = p->tag_line;
    return MSD_OK;
}

static msd_status close_element(msd_urdf_parser *p)
{
    if (p->depth == 0) {
        return fail(p, MSD_ERR_PARSE, p->tag_line, "</%.*s%s> closes nothing",
                    QUOTE(p->tag_name_len, p->src + p->tag_name));
    }
    const msd_urdf_open_rec *o = &p->open[p->depth - 1];
    if (o->name_len != p->tag_name_len ||
        memcmp(p->src + o->name, p->src + p->tag_name, o->name_len) != 0) {
        return fail(p, MSD_ERR_PARSE, p->tag_line, "</%.*s%s> closes <%.*s%s> (line %d)",
                    QUOTE(p->tag_name_len, p->src + p->tag_name),
                    QUOTE(o->name_len, p->src + o->name), o->line);
    }
    --p->depth;
    return close_kind(p, o->kind, o->line);
}

/* The whole document into link and joint records. */
static msd_status parse_document(msd_urdf_parser *p)
{
    if (p->len >= 3 && memcmp(p->src, "\xEF\xBB\xBF", 3) == 0) {
        p->pos = 3; /* UTF-8 byte-order mark */
    }
    p->doc_start = p->pos;
    int token = TOKEN_OPEN;
    for (size_t guard = 0; guard <= p->len && token != TOKEN_END; ++guard) {
        msd_status s = next_token(p, &token);
        if (s == MSD_OK && token == TOKEN_OPEN) {
            s = open_element(p);
        } else if (s == MSD_OK && token == TOKEN_CLOSE) {
            s = close_element(p);
        }
        if (s != MSD_OK) {
            return s;
        }
    }
    if (p->depth > 0) {
        const msd_urdf_open_rec *o = &p->open[p->depth - 1];
        return fail(p, MSD_ERR_PARSE, p->line,
                    "the input ends before </%.*s%s> (opened at line %d)",
                    QUOTE(o->name_len, p->src + o->name), o->line);
    }
    if (token != TOKEN_END || !p->root_done) {
        return fail(p, MSD_ERR_PARSE, p->line, "no <robot> element");
    }
    return MSD_OK;
}

/* ---- records -> tree -> serial chain ---- */

static int find_link(const msd_urdf_parser *p, const char *name)
{
    for (int i = 0; i < p->n_links; ++i) {
        if (strcmp(p->link[i].name, name) == 0) {
            return i;
        }
    }
    return -1;
}

/* Unique names; every joint's parent and child exist and differ. */
static msd_status resolve_names(msd_urdf_parser *p)
{
    if (p->n_links == 0) {
        return fail(p, MSD_ERR_MISSING, p->root_done, "no <link> element");
    }
    for (int i = 1; i < p->n_links; ++i) {
        const int first = find_link(p, p->link[i].name);
        if (first != i) {
            return fail(p, MSD_ERR_PARSE, p->link[i].line,
                        "link '%s' defined twice (first at line %d)", p->link[i].name,
                        p->link[first].line);
        }
    }
    for (int i = 0; i < p->n_joints; ++i) {
        msd_urdf_joint_rec *j = &p->joint[i];
        for (int k = 0; k < i; ++k) {
            if (strcmp(p->joint[k].name, j->name) == 0) {
                return fail(p, MSD_ERR_PARSE, j->line,
                            "joint '%s' defined twice (first at line %d)", j->name,
                            p->joint[k].line);
            }
        }
        j->parent_link = find_link(p, j->parent);
        j->child_link = find_link(p, j->child);
        if (j->parent_link < 0 || j->child_link < 0) {
            const int parent = j->parent_link < 0;
            return fail(p, MSD_ERR_TOPOLOGY, parent ? j->parent_line : j->child_line,
                        "joint '%s': %s link '%s' does not exist", j->name,
                        parent ? "parent" : "child", parent ? j->parent : j->child);
        }
        if (j->parent_link == j->child_link) {
            return fail(p, MSD_ERR_TOPOLOGY, j->line,
                        "joint '%s': link '%s' is its own parent (a cycle)", j->name, j->parent);
        }
    }
    return MSD_OK;
}

/* A tree: every link the child of at most one joint, one root, no cycle. order[] lists the
 * links root first, every parent before its children. */
static msd_status order_tree(msd_urdf_parser *p)
{
    for (int i = 0; i < p->n_links; ++i) {
        p->parent_joint[i] = -1;
        p->head[i] = 0; /* here: reached from the root */
    }
    for (int j = 0; j < p->n_joints; ++j) {
        const int c = p->joint[j].child_link;
        if (p->parent_joint[c] >= 0) {
            return fail(p, MSD_ERR_TOPOLOGY, p->joint[j].line,
                        "link '%s' is the child of two joints, '%s' and '%s'", p->link[c].name,
                        p->joint[p->parent_joint[c]].name, p->joint[j].name);
        }
        p->parent_joint[c] = j;
    }
    int root = -1;
    for (int i = 0; i < p->n_links; ++i) {
        if (p->parent_joint[i] >= 0) {
            continue;
        }
        if (root >= 0) {
            return fail(p, MSD_ERR_TOPOLOGY, p->link[i].line,
                        "two root links, '%s' (line %d) and '%s': the links are not connected",
                        p->link[root].name, p->link[root].line, p->link[i].name);
        }
        root = i;
    }
    if (root < 0) {
        return fail(p, MSD_ERR_TOPOLOGY, p->joint[0].line,
                    "no root link: the joints form a cycle");
    }
    int count = 1;
    p->order[0] = root;
    p->head[root] = 1;
    for (int i = 0; i < count; ++i) {
        for (int j = 0; j < p->n_joints && count < p->n_links; ++j) {
            const int c = p->joint[j].child_link;
            if (p->joint[j].parent_link == p->order[i] && !p->head[c]) {
                p->head[c] = 1;
                p->order[count++] = c;
            }
        }
    }
    if (count == p->n_links) {
        return MSD_OK;
    }
    /* an unreached link: walking up from it ends on a cycle */
    int l = 0;
    while (l < p->n_links && p->head[l]) {
        ++l;
    }
    for (int k = 0; k < p->n_links; ++k) {
        l = p->joint[p->parent_joint[l]].parent_link;
    }
    const int j = p->parent_joint[l];
    return fail(p, MSD_ERR_TOPOLOGY, p->joint[j].line, "the joints form a cycle through link '%s'",
                p->link[l].name);
}

/* Links joined by fixed joints form one body; its frame is that of its first link, the head.
 * For every link: its head, and its pose in the head's frame (origin and head <- link). */
static void place_links(msd_urdf_parser *p)
{
    for (int i = 0; i < p->n_links; ++i) {
        const int l = p->order[i];
        const int j = p->parent_joint[l];
        double *pos = p->pose_pos[l], *q = p->pose_quat[l];
        if (j < 0 || p->joint[j].type != JOINT_FIXED) {
            p->head[l] = l;
            v3_zero(pos);
            q[0] = 1.0;
            q[1] = q[2] = q[3] = 0.0;
            continue;
        }
        const msd_urdf_joint_rec *jr = &p->joint[j];
        const int parent = jr->parent_link;
        msd_mat3 R;
        msd_quat_to_matrix(p->pose_quat[parent], &R);
        m3_mul_v(pos, &R, jr->xyz);
        for (int k = 0; k < 3; ++k) {
            pos[k] += p->pose_pos[parent][k];
        }
        quat_mul(p->pose_quat[parent], jr->quat, q);
        const double n = quat_norm(q);
        for (int k = 0; k < 4; ++k) {
            q[k] /= n;
        }
        p->head[l] = p->head[parent];
    }
}

/* The moving joints in chain order: every body carries at most one; at most MSD_MAX_LINKS. */
static msd_status chain_joints(msd_urdf_parser *p, int chain[MSD_MAX_LINKS], int *n)
{
    for (int i = 0; i < p->n_links; ++i) {
        p->out_joint[i] = -1;
    }
    for (int j = 0; j < p->n_joints; ++j) {
        if (p->joint[j].type != JOINT_REVOLUTE) {
            continue;
        }
        const int g = p->head[p->joint[j].parent_link];
        if (p->out_joint[g] >= 0) {
            return fail(p, MSD_ERR_TOPOLOGY, p->joint[j].line,
                        "serial chains only: the body of link '%s' carries joints '%s' and '%s'",
                        p->link[g].name, p->joint[p->out_joint[g]].name, p->joint[j].name);
        }
        p->out_joint[g] = j;
    }
    *n = 0;
    int body = p->order[0];
    for (int k = 0; k < p->n_links; ++k) {
        const int j = p->out_joint[body];
        if (j < 0) {
            break;
        }
        if (*n == MSD_MAX_LINKS) {
            return fail(p, MSD_ERR_LINK_COUNT, p->joint[j].line,
                        "more than %d moving joints (MSD_MAX_LINKS)", MSD_MAX_LINKS);
        }
        chain[(*n)++] = j;
        body = p->joint[j].child_link;
    }
    return MSD_OK;
}

/* Link l alone, in its own frame: com and R I R^T (R of the inertial rpy). */
static void link_body(const msd_urdf_parser *p, int l, msd_body *b)
{
    const msd_urdf_link_rec *r = &p->link[l];
    memset(b, 0, sizeof(*b));
    b->mass = r->mass;
    v3_copy(b->com, r->com);
    if (r->rpy[0] == 0.0 && r->rpy[1] == 0.0 && r->rpy[2] == 0.0) {
        memcpy(b->inertia, r->inertia, sizeof(b->inertia));
    } else {
        double q[4];
        msd_mat3 R;
        quat_from_rpy(r->rpy, q);
        msd_quat_to_matrix(q, &R);
        rotate_inertia(&R, r->inertia, b->inertia);
    }
}

/* The checks of msd_model_build on one body; errors reported at the link's <inertia>. */
static msd_status check_body(msd_urdf_parser *p, const msd_body *b, int l, const char *what)
{
    const msd_status s = msd_model_build(&p->scratch, b, NULL, 0);
    if (s == MSD_OK) {
        return s;
    }
    const msd_urdf_link_rec *r = &p->link[l];
    if (s == MSD_ERR_INERTIA) {
        return fail(p, s, r->inertia_line,
                    "link '%s': %s is not physical (not positive definite, or breaks the "
                    "triangle inequality)", r->name, what);
    }
    return fail(p, s, r->inertia_line, "link '%s': %s: %s", r->name, what, msd_status_str(s));
}

/* Link l's com and inertia in the frame of its head. */
static void body_in_head(const msd_urdf_parser *p, int l, const msd_body *b, double c[3],
                         double I[3][3])
{
    msd_mat3 R;
    msd_quat_to_matrix(p->pose_quat[l], &R);
    m3_mul_v(c, &R, b->com);
    for (int k = 0; k < 3; ++k) {
        c[k] += p->pose_pos[l][k];
    }
    rotate_inertia(&R, b->inertia, I);
}

/* The rigid body of head h and every link fixed to it, in h's frame: total mass, combined
 * centre of mass c = sum m_i c_i / m, inertia about it sum (I_i + m_i (|d_i|^2 1 - d_i d_i^T)),
 * d_i = c_i - c (parallel-axis theorem). A body of one link is that link's, exactly. */
static msd_status group_body(msd_urdf_parser *p, int h, msd_body *out)
{
    int count = 0, first = -1;
    double mass = 0.0, moment[3] = {0.0, 0.0, 0.0};
    msd_body b;
    double c[3], I[3][3];
    for (int i = 0; i < p->n_links; ++i) {
        const int l = p->order[i];
        if (p->head[l] != h || p->link[l].inertial_line == 0) {
            continue;
        }
        link_body(p, l, &b);
        if (b.mass > 0.0) {
            const msd_status s = check_body(p, &b, l, "inertia");
            if (s != MSD_OK) {
                return s;
            }
        }
        first = first < 0 ? l : first;
        ++count;
        body_in_head(p, l, &b, c, I);
        mass += b.mass;
        v3_add_scaled(moment, b.mass, c);
    }
    if (count == 0) {
        return fail(p, MSD_ERR_MISSING, p->link[h].line,
                    "link '%s' has no <inertial> (a massless link must be fixed to one with mass)",
                    p->link[h].name);
    }
    if (!(mass > 0.0)) {
        return fail(p, MSD_ERR_MASS, p->link[first].mass_line, "link '%s': the body has zero mass",
                    p->link[h].name);
    }
    if (count == 1 && first == h) {
        link_body(p, h, out);
    } else {
        memset(out, 0, sizeof(*out));
        out->mass = mass;
        for (int k = 0; k < 3; ++k) {
            out->com[k] = moment[k] / mass;
        }
        for (int i = 0; i < p->n_links; ++i) {
            const int l = p->order[i];
            if (p->head[l] != h || p->link[l].inertial_line == 0) {
                continue;
            }
            link_body(p, l, &b);
            body_in_head(p, l, &b, c, I);
            const double d[3] = {c[0] - out->com[0], c[1] - out->com[1], c[2] - out->com[2]};
            const double dd = v3_dot(d, d);
            for (int r = 0; r < 3; ++r) {
                for (int k = 0; k < 3; ++k) {
                    out->inertia[r][k] += I[r][k] + b.mass * ((r == k ? dd : 0.0) - d[r] * d[k]);
                }
            }
        }
    }
    memcpy(out->name, p->link[h].body_name, sizeof(out->name));
    return check_body(p, out, p->link[h].inertial_line != 0 ? h : first,
                      count == 1 ? "inertia" : "the inertia of the merged body");
}

/* Link of moving joint j: its child's body; b and q from the joint's origin, composed with
 * the pose of its parent link in its body when that link was merged by a fixed joint. */
static msd_status chain_link(msd_urdf_parser *p, int j, msd_link *l)
{
    const msd_urdf_joint_rec *jr = &p->joint[j];
    memset(l, 0, sizeof(*l));
    msd_status s = group_body(p, jr->child_link, &l->body);
    if (s != MSD_OK) {
        return s;
    }
    const int parent = jr->parent_link;
    if (p->head[parent] == parent) {
        v3_copy(l->b, jr->xyz);
        memcpy(l->q, jr->quat, sizeof(l->q));
    } else {
        msd_mat3 R;
        msd_quat_to_matrix(p->pose_quat[parent], &R);
        m3_mul_v(l->b, &R, jr->xyz);
        for (int k = 0; k < 3; ++k) {
            l->b[k] += p->pose_pos[parent][k];
        }
        quat_mul(p->pose_quat[parent], jr->quat, l->q);
    }
    v3_copy(l->axis, jr->axis);
    l->damper_c = jr->damping;
    l->spring_k = jr->spring_k;
    l->spring_theta0 = jr->spring_theta0;
    memcpy(l->joint_name, jr->joint_name, sizeof(l->joint_name));
    s = msd_model_build(&p->scratch, &p->base, l, 1);
    if (s == MSD_ERR_AXIS) {
        return fail(p, s, jr->axis_line != 0 ? jr->axis_line : jr->line, "joint '%s': zero axis",
                    jr->name);
    }
    if (s != MSD_OK) {
        return fail(p, s, jr->line, "joint '%s': %s", jr->name, msd_status_str(s));
    }
    return MSD_OK;
}

/* Records -> base, links -> msd_model_build into *model (untouched on failure). */
static msd_status build_model(msd_urdf_parser *p, msd_model *model)
{
    int chain[MSD_MAX_LINKS], n = 0;
    msd_status s = resolve_names(p);
    if (s == MSD_OK) {
        s = order_tree(p);
    }
    if (s == MSD_OK) {
        place_links(p);
        s = chain_joints(p, chain, &n);
    }
    if (s == MSD_OK) {
        s = group_body(p, p->order[0], &p->base);
    }
    for (int k = 0; k < n && s == MSD_OK; ++k) {
        s = chain_link(p, chain[k], &p->links[k]);
    }
    if (s != MSD_OK) {
        return s;
    }
    s = msd_model_build(model, &p->base, p->links, n);
    if (s == MSD_OK) {
        return MSD_OK;
    }
    /* every body and joint passed alone, the whole chain did not (sums that overflow): name
     * the first joint at which the chain from the base fails */
    if (n == 0) { /* not reached: group_body built the base alone */
        return fail(p, s, p->root_done, "%s", msd_status_str(s));
    }
    int k = 1;
    msd_status sk = s;
    for (; k < n; ++k) {
        sk = msd_model_build(&p->scratch, &p->base, p->links, k);
        if (sk != MSD_OK) {
            break;
        }
    }
    sk = k < n ? sk : s;
    const msd_urdf_joint_rec *jr = &p->joint[chain[k - 1]];
    return fail(p, sk, jr->line, "joint '%s': the chain from the base to this joint: %s",
                jr->name, msd_status_str(sk));
}

/* ---- loading ---- */

static void begin(msd_urdf_parser *p, const char *path)
{
    memset(&p->err, 0, sizeof(p->err));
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
    p->context[0] = '\0';
    p->src = NULL;
    p->len = 0;
    p->pos = 0;
    p->doc_start = 0;
    p->line = 1;
    p->depth = 0;
    p->root_done = 0;
    p->n_links = 0;
    p->n_joints = 0;
    p->n_attr = 0;
    locale_decimal_point(p->decimal_point);
}

static msd_status finish(const msd_urdf_parser *p, msd_urdf_error *err)
{
    if (err != NULL) {
        *err = p->err;
    }
    return p->err.status;
}

static msd_status null_args(msd_urdf_error *err)
{
    if (err != NULL) {
        memset(err, 0, sizeof(*err));
        err->status = MSD_ERR_NULL;
        snprintf(err->message, sizeof(err->message), "%s", msd_status_str(MSD_ERR_NULL));
    }
    return MSD_ERR_NULL;
}

/* A loader argument that shares bytes with the parser (msd.h, ALIASING: the model, err, a
 * path, or text outside p->text): MSD_ERR_ALIAS, reported in err unless err itself is in the
 * parser. Text longer than MSD_URDF_MAX_BYTES is left to the loader (MSD_ERR_CAPACITY, never
 * read). */
static msd_status loader_alias(const msd_urdf_parser *p, const void *xml, size_t len,
                               const msd_model *model, msd_urdf_error *err)
{
    const int text_ok = len > sizeof(p->text) ||
                        ((uintptr_t)xml >= (uintptr_t)p->text &&
                         (uintptr_t)xml - (uintptr_t)p->text <= sizeof(p->text) - len);
    const int err_in = msd_overlaps(p, sizeof(*p), err, sizeof(*err));
    if (!err_in && !msd_overlaps(p, sizeof(*p), model, sizeof(*model)) &&
        (text_ok || !msd_overlaps(p, sizeof(*p), xml, len))) {
        return MSD_OK;
    }
    if (err != NULL && !err_in) {
        memset(err, 0, sizeof(*err));
        err->status = MSD_ERR_ALIAS;
        (void)snprintf(err->message, sizeof(err->message), "%s", msd_status_str(MSD_ERR_ALIAS));
    }
    return MSD_ERR_ALIAS;
}

static msd_status load(msd_urdf_parser *p, const char *xml, size_t len, msd_model *model,
                       msd_urdf_error *err)
{
    if (len > (size_t)MSD_URDF_MAX_BYTES) {
        fail(p, MSD_ERR_CAPACITY, 0, "%lu bytes: larger than MSD_URDF_MAX_BYTES (%lu)",
             (unsigned long)len, (unsigned long)MSD_URDF_MAX_BYTES);
        return finish(p, err);
    }
    p->src = xml;
    p->len = len;
    if (parse_document(p) == MSD_OK) {
        build_model(p, model);
    }
    p->src = NULL;
    return finish(p, err);
}

msd_status msd_urdf_load_string(msd_urdf_parser *p, const char *xml, size_t len,
                                msd_model *model, msd_urdf_error *err)
{
    if (p == NULL || xml == NULL || model == NULL) {
        return null_args(err);
    }
    if (loader_alias(p, xml, len, model, err) != MSD_OK) {
        return MSD_ERR_ALIAS;
    }
    begin(p, NULL);
    return load(p, xml, len, model, err);
}

msd_status msd_urdf_load_file(msd_urdf_parser *p, const char *path, msd_model *model,
                              msd_urdf_error *err)
{
    if (p == NULL || path == NULL || model == NULL) {
        return null_args(err);
    }
    if (loader_alias(p, path, strlen(path) + 1, model, err) != MSD_OK) {
        return MSD_ERR_ALIAS;
    }
    begin(p, path);
    FILE *f = fopen(path, "rb");
    if (f == NULL) {
        fail(p, MSD_ERR_IO, 0, "cannot open the file for reading");
        return finish(p, err);
    }
    const size_t n = fread(p->text, 1, sizeof(p->text), f);
    const int more = n == sizeof(p->text) && fgetc(f) != EOF;
    const int bad = ferror(f);
    fclose(f);
    if (bad) {
        fail(p, MSD_ERR_IO, 0, "read error");
        return finish(p, err);
    }
    if (more) {
        fail(p, MSD_ERR_CAPACITY, 0, "larger than MSD_URDF_MAX_BYTES (%lu bytes)",
             (unsigned long)MSD_URDF_MAX_BYTES);
        return finish(p, err);
    }
    return load(p, p->text, n, model, err);
}

msd_status msd_urdf_check_sizes(size_t parser_size)
{
    return parser_size == sizeof(msd_urdf_parser) ? MSD_OK : MSD_ERR_CAPACITY;
}

/* ---- writing ---- */

/* Where the text goes: a buffer known to be large enough, a file, or nowhere (counting). */
typedef struct sink {
    char *buf;
    FILE *file;
    size_t len;     /* bytes produced so far */
    int failed;     /* a file write failed */
    char dp[8];     /* the locale's decimal point */
} sink;

static void put(sink *s, const char *t, size_t n)
{
    if (s->file != NULL) {
        if (!s->failed && n > 0 && fwrite(t, 1, n, s->file) != n) {
            s->failed = 1;
        }
    } else if (s->buf != NULL) {
        memcpy(s->buf + s->len, t, n);
    }
    s->len += n;
}

static void put_str(sink *s, const char *t)
{
    put(s, t, strlen(t));
}

/* %.17g (round-trips every double), with '.' whatever the locale. */
static void put_number(sink *s, double v)
{
    char t[48], out[48];
    const int n = snprintf(t, sizeof(t), "%.17g", v);
    const size_t dl = strlen(s->dp);
    size_t k = 0;
    for (size_t i = 0; n > 0 && i < sizeof(t) && t[i] != '\0' && k < sizeof(out);) {
        if (strncmp(t + i, s->dp, dl) == 0) {
            out[k++] = '.';
            i += dl;
        } else {
            out[k++] = t[i++];
        }
    }
    put(s, out, k);
}

static void put_numbers(sink *s, const double *v, int count)
{
    for (int i = 0; i < count; ++i) {
        if (i > 0) {
            put_str(s, " ");
        }
        put_number(s, v[i]);
    }
}

/* An attribute value: & < > " ' and control bytes as references. */
static void put_escaped(sink *s, const char *t, size_t n)
{
    for (size_t i = 0; i < n; ++i) {
        const unsigned char c = (unsigned char)t[i];
        char ref[8];
        switch (c) {
        case '&': put_str(s, "&amp;"); break;
        case '<': put_str(s, "&lt;"); break;
        case '>': put_str(s, "&gt;"); break;
        case '"': put_str(s, "&quot;"); break;
        case '\'': put_str(s, "&apos;"); break;
        default:
            if (c < 0x20) {
                const int w = snprintf(ref, sizeof(ref), "&#%u;", (unsigned)c);
                put(s, ref, w > 0 ? (size_t)w : 0);
            } else {
                put(s, t + i, 1);
            }
        }
    }
}

/* Name of body k (0 = base) or of joint k (1..n). */
static const char *model_name(const msd_model *m, int joint, int k)
{
    if (joint) {
        return m->link[k - 1].joint_name;
    }
    return k == 0 ? m->base.name : m->link[k - 1].body.name;
}

static size_t name_len(const char *s)
{
    size_t n = 0;
    while (n < MSD_NAME_MAX && s[n] != '\0') {
        ++n;
    }
    return n;
}

static int same_name(const char *a, const char *b)
{
    const size_t na = name_len(a);
    return na == name_len(b) && memcmp(a, b, na) == 0;
}

/* The model's own name is the URDF name when it is non-empty, unique among its kind and not
 * in the "_msd_" space of generated names. */
static int name_usable(const msd_model *m, int joint, int k)
{
    const char *a = model_name(m, joint, k);
    const size_t n = name_len(a);
    if (n == 0 || (n >= 5 && memcmp(a, "_msd_", 5) == 0)) {
        return 0;
    }
    for (int i = joint ? 1 : 0; i <= m->n; ++i) {
        if (i != k && same_name(a, model_name(m, joint, i))) {
            return 0;
        }
    }
    return 1;
}

/* The URDF name of body or joint k into out; 1 when it is the model's own name. Otherwise
 * "base", "link<k>" or "joint<k>", or "_msd_link<k>" / "_msd_joint<k>" when that is taken. */
static int urdf_name(const msd_model *m, int joint, int k, char out[MSD_NAME_MAX])
{
    if (name_usable(m, joint, k)) {
        memcpy(out, model_name(m, joint, k), MSD_NAME_MAX);
        out[MSD_NAME_MAX - 1] = '\0';
        return 1;
    }
    const char *kind = joint ? "joint" : "link";
    int w = k == 0 && !joint ? snprintf(out, MSD_NAME_MAX, "base")
                             : snprintf(out, MSD_NAME_MAX, "%s%d", kind, k);
    for (int i = joint ? 1 : 0; i <= m->n; ++i) {
        if (name_usable(m, joint, i) && same_name(out, model_name(m, joint, i))) {
            w = snprintf(out, MSD_NAME_MAX, "_msd_%s%d", kind, k);
            break;
        }
    }
    (void)w;
    return 0;
}

/* name="..." and, when the model's name could not be used, msd_name="<model's name>". */
static void put_names(sink *s, const msd_model *m, int joint, int k)
{
    char name[MSD_NAME_MAX];
    const int own = urdf_name(m, joint, k, name);
    put_str(s, " name=\"");
    put_escaped(s, name, name_len(name));
    put_str(s, "\"");
    if (!own) {
        const char *real = model_name(m, joint, k);
        put_str(s, " msd_name=\"");
        put_escaped(s, real, name_len(real));
        put_str(s, "\"");
    }
}

static void put_link(sink *s, const msd_model *m, int k)
{
    const msd_body *b = k == 0 ? &m->base : &m->link[k - 1].body;
    const double(*I)[3] = b->inertia;
    put_str(s, "  <link");
    put_names(s, m, 0, k);
    put_str(s, ">\n    <inertial>\n      <origin xyz=\"");
    put_numbers(s, b->com, 3);
    put_str(s, "\" rpy=\"0 0 0\"/>\n      <mass value=\"");
    put_number(s, b->mass);
    put_str(s, "\"/>\n      <inertia ixx=\"");
    put_number(s, I[0][0]);
    put_str(s, "\" ixy=\"");
    put_number(s, I[0][1]);
    put_str(s, "\" ixz=\"");
    put_number(s, I[0][2]);
    put_str(s, "\" iyy=\"");
    put_number(s, I[1][1]);
    put_str(s, "\" iyz=\"");
    put_number(s, I[1][2]);
    put_str(s, "\" izz=\"");
    put_number(s, I[2][2]);
    put_str(s, "\"");
    /* the lower triangle only when it differs from the upper in some bit */
    static const int lower[3][2] = {{1, 0}, {2, 0}, {2, 1}};
    static const char lower_keys[3][16] = {" msd_iyx=\"", " msd_izx=\"", " msd_izy=\""};
    for (int i = 0; i < 3; ++i) {
        const int r = lower[i][0], c = lower[i][1];
        if (memcmp(&I[r][c], &I[c][r], sizeof(double)) != 0) {
            put_str(s, lower_keys[i]);
            put_number(s, I[r][c]);
            put_str(s, "\"");
        }
    }
    put_str(s, "/>\n    </inertial>\n  </link>\n");
}

static void put_joint(sink *s, const msd_model *m, int k, const double q[4],
                      const double axis[3])
{
    const msd_link *l = &m->link[k - 1];
    char name[MSD_NAME_MAX];
    double rpy[3];
    rpy_from_quat(l->q, rpy);
    put_str(s, "  <joint");
    put_names(s, m, 1, k);
    put_str(s, " type=\"continuous\">\n    <parent link=\"");
    urdf_name(m, 0, k - 1, name);
    put_escaped(s, name, name_len(name));
    put_str(s, "\"/>\n    <child link=\"");
    urdf_name(m, 0, k, name);
    put_escaped(s, name, name_len(name));
    put_str(s, "\"/>\n    <origin xyz=\"");
    put_numbers(s, l->b, 3);
    put_str(s, "\" rpy=\"");
    put_numbers(s, rpy, 3);
    put_str(s, "\" msd_quat=\"");
    put_numbers(s, q, 4);
    put_str(s, "\"/>\n    <axis xyz=\"");
    put_numbers(s, axis, 3);
    put_str(s, "\"/>\n    <dynamics damping=\"");
    put_number(s, l->damper_c);
    put_str(s, "\" msd_spring_k=\"");
    put_number(s, l->spring_k);
    put_str(s, "\" msd_spring_theta0=\"");
    put_number(s, l->spring_theta0);
    put_str(s, "\"/>\n  </joint>\n");
}

/* The q and axis to write for every link (exact_inputs). */
typedef struct exact_rotations {
    double q[MSD_MAX_LINKS][4];
    double axis[MSD_MAX_LINKS][3];
} exact_rotations;

static void put_urdf(sink *s, const msd_model *m, const char *robot, const exact_rotations *x)
{
    put_str(s, "<?xml version=\"1.0\"?>\n"
               "<!-- Written by msd: a free-flying base and a serial chain of revolute joints.\n"
               "     msd_* attributes are msd extensions that other tools ignore: msd_quat is\n"
               "     the exact joint rotation (w x y z), used instead of rpy; msd_spring_k and\n"
               "     msd_spring_theta0 are a joint spring; msd_name is the name msd keeps. -->\n"
               "<robot name=\"");
    put_escaped(s, robot, strlen(robot));
    put_str(s, "\">\n");
    put_link(s, m, 0);
    for (int k = 1; k <= m->n; ++k) {
        put_joint(s, m, k, x->q[k - 1], x->axis[k - 1]);
        put_link(s, m, k);
    }
    put_str(s, "</robot>\n");
}

static double nudged(double v, int ulps)
{
    for (int i = 0; i < abs(ulps); ++i) {
        v = nextafter(v, ulps > 0 ? HUGE_VAL : -HUGE_VAL);
    }
    return v;
}

/* Values x (count of them, inside *l) that msd_model_build maps exactly to target: the target
 * itself, else the nearest with each component changed by -1, +1, -2, +2 units in the last
 * place (at most 5^count builds). 0 and x = target when there is none. */
static int exact_input(const msd_model *m, msd_model *scratch, msd_link *l, double *x,
                       const double *target, int count, int is_quat)
{
    static const int steps[5] = {0, -1, 1, -2, 2};
    int combos = 1;
    for (int i = 0; i < count; ++i) {
        combos *= 5;
    }
    for (int c = 0; c < combos; ++c) {
        int code = c;
        for (int i = 0; i < count; ++i) {
            x[i] = nudged(target[i], steps[code % 5]);
            code /= 5;
        }
        if (msd_model_build(scratch, &m->base, l, 1) == MSD_OK) {
            const double *got = is_quat ? scratch->link[0].q : scratch->link[0].axis;
            if (memcmp(got, target, (size_t)count * sizeof(double)) == 0) {
                return 1;
            }
        }
    }
    memcpy(x, target, (size_t)count * sizeof(double));
    return 0;
}

/* For every link, the q and axis to write: msd_model_build normalises them, and normalising
 * a normalised vector may change its last bit, so the stored values are not always their
 * own preimage; exact_input finds one. */
static void exact_inputs(const msd_model *m, exact_rotations *x)
{
    msd_model scratch;
    for (int k = 0; k < m->n; ++k) {
        msd_link l = m->link[k];
        exact_input(m, &scratch, &l, l.q, m->link[k].q, 4, 1);
        exact_input(m, &scratch, &l, l.axis, m->link[k].axis, 3, 0);
        memcpy(x->q[k], l.q, sizeof(l.q));
        memcpy(x->axis[k], l.axis, sizeof(l.axis));
    }
}

/* A model the reader would refuse (a negative damping) is not written. */
static msd_status urdf_can_hold(const msd_model *m)
{
    for (int k = 0; k < m->n; ++k) {
        if (m->link[k].damper_c < 0.0) {
            return MSD_ERR_UNSUPPORTED;
        }
    }
    return MSD_OK;
}

msd_status msd_urdf_write_string(const msd_model *model, const char *robot_name, char *buf,
                                 size_t size, size_t *written)
{
    if (model == NULL || (buf == NULL && size > 0)) {
        return MSD_ERR_NULL;
    }
    msd_status st = msd_check_model(model);
    if (st == MSD_OK) {
        st = urdf_can_hold(model);
    }
    if (st != MSD_OK) {
        return st;
    }
    const char *robot = robot_name != NULL ? robot_name : "msd";
    if (msd_overlaps(buf, size, model, sizeof(*model)) ||
        msd_overlaps(buf, size, robot, strlen(robot) + 1)) {
        return MSD_ERR_ALIAS; /* the text would overwrite what it is written from */
    }
    exact_rotations x;
    exact_inputs(model, &x);
    sink s;
    memset(&s, 0, sizeof(s));
    locale_decimal_point(s.dp);
    put_urdf(&s, model, robot, &x); /* count */
    if (buf == NULL) {
        if (written != NULL) {
            *written = s.len;
        }
        return MSD_OK;
    }
    if (s.len >= size) {
        return MSD_ERR_CAPACITY;
    }
    s.len = 0;
    s.buf = buf;
    put_urdf(&s, model, robot, &x);
    buf[s.len] = '\0';
    if (written != NULL) {
        *written = s.len;
    }
    return MSD_OK;
}

msd_status msd_urdf_write_file(const msd_model *model, const char *robot_name, const char *path)
{
    if (model == NULL || path == NULL) {
        return MSD_ERR_NULL;
    }
    msd_status st = msd_check_model(model);
    if (st == MSD_OK) {
        st = urdf_can_hold(model);
    }
    if (st != MSD_OK) {
        return st;
    }
    exact_rotations x;
    exact_inputs(model, &x);
    msd_out_file out;
    if (msd_out_open(&out, path) != 0) {
        return out.error == MSD_OUT_TOO_LONG ? MSD_ERR_CAPACITY : MSD_ERR_IO;
    }
    sink s;
    memset(&s, 0, sizeof(s));
    s.file = out.f;
    locale_decimal_point(s.dp);
    put_urdf(&s, model, robot_name != NULL ? robot_name : "msd", &x);
    if (s.failed) {
        msd_out_discard(&out);
        return MSD_ERR_IO;
    }
    return msd_out_commit(&out) == 0 ? MSD_OK : MSD_ERR_IO;
}
