/* xml.c - the XML lexer of the URDF reader: a strict subset of XML 1.0 (msd_urdf.h, XML).
 * It finds the next opening or closing tag, with its attributes as byte ranges of the input,
 * skips and checks what lies between tags (text, comments, processing instructions, CDATA),
 * counts lines (LF, CR LF, lone CR), and decodes attribute values (references, white-space
 * normalisation). What the elements mean is reader.c's job. */
#include "urdf_internal.h"

#include <string.h>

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

/* Past the reference at p->pos (text or an attribute value: its value is decoded later). */
static msd_status skip_reference(msd_urdf_parser *p)
{
    unsigned long cp = 0;
    const size_t n = reference_at(p->src, p->len, p->pos, &cp);
    if (n == 0) {
        return msd_urdf_fail(p, MSD_ERR_PARSE, p->line, "malformed reference (write '&' as &amp;)");
    }
    p->pos += n;
    return MSD_OK;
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
            return msd_urdf_fail(p, MSD_ERR_PARSE, p->line, "control byte %d in the input", c);
        }
        if (!is_space(c) && p->depth == 0) {
            return msd_urdf_fail(p, MSD_ERR_PARSE, p->line, "text outside the <robot> element");
        }
        if (c == '&') {
            const msd_status st = skip_reference(p);
            if (st != MSD_OK) {
                return st;
            }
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
            return msd_urdf_fail(p, MSD_ERR_PARSE, p->line, "'<' in an attribute value");
        }
        if (is_forbidden(c)) {
            return msd_urdf_fail(p, MSD_ERR_PARSE, p->line, "control byte %d in the input", c);
        }
        if (c == '&') {
            const msd_status st = skip_reference(p);
            if (st != MSD_OK) {
                return st;
            }
            continue;
        }
        step(p);
    }
    return msd_urdf_fail(p, MSD_ERR_PARSE, a->line, "attribute '%.*s%s': value not terminated",
                         QUOTE(a->name_len, p->src + a->name));
}

/* name = 'value' or "value", after the white space that precedes it. */
static msd_status scan_attribute(msd_urdf_parser *p)
{
    if (p->n_attr == MSD_URDF_MAX_ATTRS) {
        return msd_urdf_fail(p, MSD_ERR_CAPACITY, p->line, "<%.*s%s> has more than %d attributes",
                             QUOTE(p->tag_name_len, p->src + p->tag_name), MSD_URDF_MAX_ATTRS);
    }
    msd_urdf_attr_rec *a = &p->attr[p->n_attr];
    a->line = p->line;
    scan_name(p, &a->name, &a->name_len);
    skip_space(p);
    if (byte_at(p, p->pos) != '=') {
        return msd_urdf_fail(p, MSD_ERR_PARSE, p->line, "attribute '%.*s%s' without '='",
                             QUOTE(a->name_len, p->src + a->name));
    }
    ++p->pos;
    skip_space(p);
    const int quote = byte_at(p, p->pos);
    if (quote != '"' && quote != '\'') {
        return msd_urdf_fail(p, MSD_ERR_PARSE, p->line, "attribute '%.*s%s': value not in quotes",
                             QUOTE(a->name_len, p->src + a->name));
    }
    const msd_status s = scan_value(p, a);
    if (s != MSD_OK) {
        return s;
    }
    for (int i = 0; i < p->n_attr; ++i) {
        if (p->attr[i].name_len == a->name_len &&
            memcmp(p->src + p->attr[i].name, p->src + a->name, a->name_len) == 0) {
            return msd_urdf_fail(p, MSD_ERR_PARSE, a->line, "duplicate attribute '%.*s%s'",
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
                return msd_urdf_fail(p, MSD_ERR_PARSE, p->line,
                                     "'/' not followed by '>' in <%.*s%s>",
                                     QUOTE(p->tag_name_len, p->src + p->tag_name));
            }
            p->pos += 2;
            p->tag_empty = 1;
            return MSD_OK;
        }
        if (c < 0) {
            return msd_urdf_fail(p, MSD_ERR_PARSE, p->tag_line,
                                 "the input ends inside the tag <%.*s%s",
                                 QUOTE(p->tag_name_len, p->src + p->tag_name));
        }
        if ((!spaced || !is_name_start(c)) && c >= 0x20 && c < 0x7f) {
            return msd_urdf_fail(p, MSD_ERR_PARSE, p->line, "unexpected character '%c' in <%.*s%s>",
                                 c, QUOTE(p->tag_name_len, p->src + p->tag_name));
        }
        if (!spaced || !is_name_start(c)) { /* a control byte or a piece of a UTF-8 character */
            return msd_urdf_fail(p, MSD_ERR_PARSE, p->line, "unexpected byte 0x%02X in <%.*s%s>",
                                 (unsigned)c, QUOTE(p->tag_name_len, p->src + p->tag_name));
        }
        const msd_status s = scan_attribute(p);
        if (s != MSD_OK) {
            return s;
        }
    }
    return msd_urdf_fail(p, MSD_ERR_PARSE, p->tag_line, "malformed tag");
}

/* </name>, at the '<'. */
static msd_status scan_close_tag(msd_urdf_parser *p)
{
    p->tag_line = p->line;
    p->n_attr = 0;
    p->pos += 2;
    if (!is_name_start(byte_at(p, p->pos))) {
        return msd_urdf_fail(p, MSD_ERR_PARSE, p->line, "malformed closing tag");
    }
    scan_name(p, &p->tag_name, &p->tag_name_len);
    skip_space(p);
    if (byte_at(p, p->pos) != '>') {
        return msd_urdf_fail(p, MSD_ERR_PARSE, p->line, "malformed closing tag </%.*s%s",
                             QUOTE(p->tag_name_len, p->src + p->tag_name));
    }
    ++p->pos;
    return MSD_OK;
}

/* The next opening or closing tag (comments, processing instructions, CDATA and text are
 * skipped), or the end of the input. */
msd_status msd_urdf_next_token(msd_urdf_parser *p, int *token)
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
                return msd_urdf_fail(p, MSD_ERR_PARSE, line,
                                     "the <?xml ?> declaration must come first");
            }
            if (!skip_past(p, 2, "?>")) {
                return msd_urdf_fail(p, MSD_ERR_PARSE, line, "unterminated <? ?>");
            }
        } else if (starts_with(p, "<!--")) {
            if (!skip_past(p, 4, "-->")) {
                return msd_urdf_fail(p, MSD_ERR_PARSE, line, "unterminated comment");
            }
        } else if (starts_with(p, "<![CDATA[")) {
            if (p->depth == 0) {
                return msd_urdf_fail(p, MSD_ERR_PARSE, line, "CDATA outside the <robot> element");
            }
            if (!skip_past(p, 9, "]]>")) {
                return msd_urdf_fail(p, MSD_ERR_PARSE, line, "unterminated CDATA section");
            }
        } else if (starts_with(p, "<!")) {
            return msd_urdf_fail(p, MSD_ERR_UNSUPPORTED, line,
                                 "<!DOCTYPE> and other declarations are not supported");
        } else if (starts_with(p, "</")) {
            *token = TOKEN_CLOSE;
            return scan_close_tag(p);
        } else if (is_name_start(byte_at(p, p->pos + 1))) {
            *token = TOKEN_OPEN;
            return scan_open_tag(p);
        } else {
            return msd_urdf_fail(p, MSD_ERR_PARSE, line, "'<' not followed by an element name");
        }
    }
    return msd_urdf_fail(p, MSD_ERR_PARSE, p->line, "malformed input");
}
/* ---- attribute values of the current tag ---- */

int msd_urdf_tag_is(const msd_urdf_parser *p, const char *name)
{
    const size_t n = strlen(name);
    return p->tag_name_len == n && memcmp(p->src + p->tag_name, name, n) == 0;
}

int msd_urdf_find_attr(const msd_urdf_parser *p, const char *name)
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
int msd_urdf_decode_attr(const msd_urdf_parser *p, int i, char *out, size_t cap)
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
int msd_urdf_value_line(const msd_urdf_parser *p, int i, size_t at)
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

void msd_urdf_xml_start(msd_urdf_parser *p)
{
    if (p->len >= 3 && memcmp(p->src, "\xEF\xBB\xBF", 3) == 0) {
        p->pos = 3; /* UTF-8 byte-order mark */
    }
    p->doc_start = p->pos;
}
