/* attribute.c - typed attribute values of the current tag, for reader.c: names, numbers, the
 * line of an attribute, elements that may appear once. Errors name the element being read
 * (p->context) and the line of the attribute, or of the number, at fault. */
#include "urdf_internal.h"

#include <string.h>

/* Attribute key of the current tag as a name. Absent: MSD_ERR_MISSING when required (and
 * then empty is missing too); longer than MSD_NAME_MAX - 1 bytes: MSD_ERR_CAPACITY. */
msd_status msd_urdf_read_name(msd_urdf_parser *p, const char *key, int required,
                              char out[MSD_NAME_MAX], int *found)
{
    const int i = msd_urdf_find_attr(p, key);
    if (found != NULL) {
        *found = i >= 0;
    }
    if (i < 0) {
        return required ? msd_urdf_fail(p, MSD_ERR_MISSING, p->tag_line, "%s: <%.*s%s> without %s",
                                        p->context, QUOTE(p->tag_name_len, p->src + p->tag_name),
                                        key)
                        : MSD_OK;
    }
    if (!msd_urdf_decode_attr(p, i, out, MSD_NAME_MAX)) {
        return msd_urdf_fail(p, MSD_ERR_CAPACITY, p->attr[i].line,
                             "%s: %s '%.*s%s' is longer than %d bytes", p->context, key,
                             QUOTE(p->attr[i].value_len, p->src + p->attr[i].value),
                             MSD_NAME_MAX - 1);
    }
    if (required && out[0] == '\0') {
        return msd_urdf_fail(p, MSD_ERR_MISSING, p->attr[i].line, "%s: <%.*s%s> with an empty %s",
                             p->context, QUOTE(p->tag_name_len, p->src + p->tag_name), key);
    }
    return MSD_OK;
}
/* Exactly count (<= 4) numbers separated by white space from attribute key; absent: out
 * untouched and *found = 0. A bad number is reported at its own line. */
msd_status msd_urdf_read_numbers(msd_urdf_parser *p, const char *key, int count, double *out,
                                 int *found)
{
    /* arrays of char, not pointers: read-only data without relocations (check_nm.cmake) */
    static const char why[5][48] = {
        "", "is not a finite decimal number",
        "is longer than the longest number accepted",
        "is out of range (overflows a double)", "is out of range (underflows to zero)"};
    const int i = msd_urdf_find_attr(p, key);
    if (found != NULL) {
        *found = i >= 0;
    }
    if (i < 0) {
        return MSD_OK;
    }
    const int line = p->attr[i].line;
    const char *tag = p->src + p->tag_name;
    char text[VALUE_MAX];
    if (!msd_urdf_decode_attr(p, i, text, sizeof(text))) {
        return msd_urdf_fail(p, MSD_ERR_PARSE, line, "%s: <%.*s%s %s>: value too long", p->context,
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
            return msd_urdf_fail(p, MSD_ERR_PARSE, msd_urdf_value_line(p, i, j),
                                 "%s: <%.*s%s %s>: more than %d number%s", p->context,
                                 QUOTE(p->tag_name_len, tag), key, count, count == 1 ? "" : "s");
        }
        const int kind = msd_urdf_parse_number(p->decimal_point, text + j, k - j, &v[got]);
        if (kind != NUM_OK) {
            return msd_urdf_fail(p, MSD_ERR_PARSE, msd_urdf_value_line(p, i, j),
                                 "%s: <%.*s%s %s>: '%.*s%s' %s",
                                 p->context, QUOTE(p->tag_name_len, tag), key, QUOTE(k - j,
                                                                                     text + j),
                                 why[kind]);
        }
        ++got;
        j = k;
    }
    if (got != count) {
        return msd_urdf_fail(p, MSD_ERR_PARSE, line,
                             "%s: <%.*s%s %s>: expected %d number%s, found %d",
                             p->context, QUOTE(p->tag_name_len, tag), key, count,
                             count == 1 ? "" : "s", got);
    }
    memcpy(out, v, (size_t)count * sizeof(double));
    return MSD_OK;
}

/* The line of attribute key of the current tag, which is present. */
int msd_urdf_attr_line(const msd_urdf_parser *p, const char *key)
{
    const int i = msd_urdf_find_attr(p, key);
    return i >= 0 ? p->attr[i].line : p->tag_line;
}

/* A required single number. */
msd_status msd_urdf_read_required(msd_urdf_parser *p, const char *key, double *out)
{
    int found = 0;
    const msd_status s = msd_urdf_read_numbers(p, key, 1, out, &found);
    if (s == MSD_OK && !found) {
        return msd_urdf_fail(p, MSD_ERR_MISSING, p->tag_line, "%s: <%.*s%s> without %s", p->context,
                             QUOTE(p->tag_name_len, p->src + p->tag_name), key);
    }
    return s;
}

/* A second occurrence of an element that may appear once (its line is *seen). */
msd_status msd_urdf_once(msd_urdf_parser *p, int *seen)
{
    if (*seen != 0) {
        return msd_urdf_fail(p, MSD_ERR_PARSE, p->tag_line,
                             "%s: a second <%.*s%s> (first at line %d)",
                             p->context, QUOTE(p->tag_name_len, p->src + p->tag_name), *seen);
    }
    *seen = p->tag_line;
    return MSD_OK;
}
