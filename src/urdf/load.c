/* load.c - the loaders (msd_urdf_load_string, msd_urdf_load_file and their _opt forms,
 * msd_urdf_check_sizes) and the warnings of the last load (msd_urdf_warning_count,
 * msd_urdf_warning): the argument and aliasing checks, the options, the file read into
 * p->text, the workspace made ready, then reader.c (document -> records) and chain.c
 * (records -> model); the error record copied out. */
#include "urdf_internal.h"

#include <stdio.h>
#include <string.h>

/* The workspace ready for one load: no error, no warning, nothing read, messages labelled
 * with path, the options (NULL: the defaults) kept. */
static void begin(msd_urdf_parser *p, const char *path, const msd_urdf_options *opt)
{
    memset(&p->err, 0, sizeof(p->err));
    p->n_warnings = 0;
    if (opt != NULL) {
        p->options = *opt;
    } else {
        memset(&p->options, 0, sizeof(p->options));
    }
    msd_urdf_set_label(p, path);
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
    msd_urdf_decimal_point(p->decimal_point);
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
                               const msd_urdf_options *opt, const msd_model *model,
                               msd_urdf_error *err)
{
    const int text_ok = len > sizeof(p->text) ||
                        ((uintptr_t)xml >= (uintptr_t)p->text &&
                         (uintptr_t)xml - (uintptr_t)p->text <= sizeof(p->text) - len);
    const int err_in = msd_overlaps(p, sizeof(*p), err, sizeof(*err));
    if (!err_in && !msd_overlaps(p, sizeof(*p), model, sizeof(*model)) &&
        (opt == NULL || !msd_overlaps(p, sizeof(*p), opt, sizeof(*opt))) &&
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

/* The options in range; otherwise MSD_ERR_OPTION recorded (no line). */
static msd_status check_options(msd_urdf_parser *p)
{
    if (p->options.mimic_error != 0 && p->options.mimic_error != 1) {
        return msd_urdf_fail(p, MSD_ERR_OPTION, 0,
                             "msd_urdf_options.mimic_error is %d, not 0 or 1",
                             p->options.mimic_error);
    }
    return MSD_OK;
}

static msd_status load(msd_urdf_parser *p, const char *xml, size_t len, msd_model *model,
                       msd_urdf_error *err)
{
    if (check_options(p) != MSD_OK) {
        return finish(p, err);
    }
    if (len > (size_t)MSD_URDF_MAX_BYTES) {
        msd_urdf_fail(p, MSD_ERR_CAPACITY, 0, "%lu bytes: larger than MSD_URDF_MAX_BYTES (%lu)",
                      (unsigned long)len, (unsigned long)MSD_URDF_MAX_BYTES);
        return finish(p, err);
    }
    p->src = xml;
    p->len = len;
    if (msd_urdf_parse_document(p) == MSD_OK) {
        msd_urdf_build_model(p, model);
    }
    p->src = NULL;
    return finish(p, err);
}

msd_status msd_urdf_load_string_opt(msd_urdf_parser *p, const char *xml, size_t len,
                                    const msd_urdf_options *opt, msd_model *model,
                                    msd_urdf_error *err)
{
    if (p == NULL || xml == NULL || model == NULL) {
        return null_args(err);
    }
    if (loader_alias(p, xml, len, opt, model, err) != MSD_OK) {
        return MSD_ERR_ALIAS;
    }
    begin(p, NULL, opt);
    return load(p, xml, len, model, err);
}

msd_status msd_urdf_load_string(msd_urdf_parser *p, const char *xml, size_t len,
                                msd_model *model, msd_urdf_error *err)
{
    return msd_urdf_load_string_opt(p, xml, len, NULL, model, err);
}

msd_status msd_urdf_load_file_opt(msd_urdf_parser *p, const char *path,
                                  const msd_urdf_options *opt, msd_model *model,
                                  msd_urdf_error *err)
{
    if (p == NULL || path == NULL || model == NULL) {
        return null_args(err);
    }
    if (loader_alias(p, path, strlen(path) + 1, opt, model, err) != MSD_OK) {
        return MSD_ERR_ALIAS;
    }
    begin(p, path, opt);
    if (check_options(p) != MSD_OK) {
        return finish(p, err); /* before the file is opened */
    }
    FILE *f = fopen(path, "rb");
    if (f == NULL) {
        msd_urdf_fail(p, MSD_ERR_IO, 0, "cannot open the file for reading");
        return finish(p, err);
    }
    const size_t n = fread(p->text, 1, sizeof(p->text), f);
    const int more = n == sizeof(p->text) && fgetc(f) != EOF;
    const int bad = ferror(f);
    fclose(f);
    if (bad) {
        msd_urdf_fail(p, MSD_ERR_IO, 0, "read error");
        return finish(p, err);
    }
    if (more) {
        msd_urdf_fail(p, MSD_ERR_CAPACITY, 0, "larger than MSD_URDF_MAX_BYTES (%lu bytes)",
                      (unsigned long)MSD_URDF_MAX_BYTES);
        return finish(p, err);
    }
    return load(p, p->text, n, model, err);
}

msd_status msd_urdf_load_file(msd_urdf_parser *p, const char *path, msd_model *model,
                              msd_urdf_error *err)
{
    return msd_urdf_load_file_opt(p, path, NULL, model, err);
}

int msd_urdf_warning_count(const msd_urdf_parser *p)
{
    return p != NULL ? p->n_warnings : 0;
}

const char *msd_urdf_warning(const msd_urdf_parser *p, int i)
{
    if (p == NULL || i < 0 || i >= p->n_warnings || i >= MSD_URDF_MAX_WARNINGS) {
        return NULL;
    }
    return p->warning[i];
}

msd_status msd_urdf_check_sizes(size_t parser_size)
{
    return parser_size == sizeof(msd_urdf_parser) ? MSD_OK : MSD_ERR_CAPACITY;
}
