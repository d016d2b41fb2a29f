/* fuzz_urdf.c - libFuzzer target: the input bytes are a URDF document for
 * msd_urdf_load_string (include/msd_urdf.h). Use the dictionary tests/fuzz/urdf.dict and the
 * seeds in tests/fuzz/corpus_urdf/.
 *
 * Invariants (abort on violation):
 *  - the status is in [0, MSD_STATUS_COUNT) and equals err.status; the same input loads the
 *    same way twice, with err = NULL too (same status, same model bytes);
 *  - on an error: the model is untouched (byte for byte), err.message is NUL-terminated within
 *    MSD_URDF_MESSAGE_MAX, non-empty, one line (no control bytes); when err.line > 0 the
 *    message starts "line <err.line>: " and the line exists in the input; err.line = 0 only
 *    when the message has no "line" prefix;
 *  - on MSD_OK: err.line = 0, err.message = ""; the model is valid: msd_model_mass finite and
 *    positive, names NUL-terminated, msd_state_set at rest returns MSD_OK or a specific
 *    numerical status (MSD_ERR_SINGULAR or MSD_ERR_NONFINITE), never MSD_ERR_MODEL;
 *  - warnings (a <mimic> on a moving joint): counted, the first MSD_URDF_MAX_WARNINGS kept, each
 *    one line starting "line N: " with N a line of the input; the same on the second load;
 *    with msd_urdf_options.mimic_error a load with warnings is MSD_ERR_UNSUPPORTED (model
 *    untouched) and one without is the same load;
 *  - round trip: msd_urdf_write_string succeeds (the length query agrees with the text) and
 *    the text loads back to the same model (base, links and parents bit for bit), whose text
 *    is the same again;
 *  - and no sanitizer report (ASan + UBSan), no timeout.
 *
 * MSD_FUZZ_STRICT_LINES=1 in the environment also requires every error but an oversized input
 * to carry a line number (err.line > 0), to find the errors reported without one; =2 only
 * prints them ("error without a line: ..."), to list them over a run. */
#include "fuzz_common.h"
#include "msd_urdf.h"

static msd_urdf_parser parser;
static msd_model model, pattern, back;
static char text[MSD_URDF_MAX_BYTES + 1], text2[MSD_URDF_MAX_BYTES + 1];

/* Lines as msd_urdf.h counts them: LF, CR LF and a lone CR each end one. */
static size_t count_lines(const uint8_t *data, size_t size)
{
    size_t lines = 1;
    for (size_t i = 0; i < size; ++i) {
        lines += data[i] == '\n' || (data[i] == '\r' && (i + 1 >= size || data[i + 1] != '\n'));
    }
    return lines;
}

static void check_error(const uint8_t *data, size_t size, msd_status st, const msd_urdf_error *e)
{
    static int strict = -1;
    if (strict < 0) {
        const char *env = getenv("MSD_FUZZ_STRICT_LINES");
        strict = env != NULL && (env[0] == '1' || env[0] == '2') ? env[0] - '0' : 0;
    }
    FZ_REQUIRE(e->status == st);
    const char *nul = memchr(e->message, '\0', sizeof(e->message));
    FZ_REQUIRE(nul != NULL);
    FZ_REQUIRE(e->message[0] != '\0');
    for (const char *c = e->message; c < nul; ++c) {
        FZ_REQUIRE((unsigned char)*c >= 0x20);
    }
    FZ_REQUIRE(e->line >= 0);
    if (e->line > 0) {
        char prefix[32];
        const int w = snprintf(prefix, sizeof(prefix), "line %d: ", e->line);
        FZ_REQUIRE(w > 0 && strncmp(e->message, prefix, (size_t)w) == 0);
        FZ_REQUIRE((size_t)e->line <= count_lines(data, size));
    } else {
        FZ_REQUIRE(strncmp(e->message, "line ", 5) != 0);
        if (strict != 0 && st != MSD_ERR_CAPACITY) {
            fprintf(stderr, "error without a line: %s: %s\n", msd_status_str(st), e->message);
            if (strict == 1) {
                fz_fail(__FILE__, __LINE__, "an error without a line number");
            }
        }
    }
}

static void check_model(void)
{
    const double mass = msd_model_mass(&model);
    FZ_REQUIRE(isfinite(mass) && mass > 0.0);
    FZ_REQUIRE(model.n >= 0 && model.n <= MSD_MAX_LINKS);
    FZ_REQUIRE(memchr(model.base.name, '\0', MSD_NAME_MAX) != NULL);
    for (int k = 0; k < model.n; ++k) {
        FZ_REQUIRE(memchr(model.link[k].body.name, '\0', MSD_NAME_MAX) != NULL);
        FZ_REQUIRE(memchr(model.link[k].joint_name, '\0', MSD_NAME_MAX) != NULL);
    }
    msd_state s;
    const double r0[3] = {0.0, 0.0, 0.0}, q0[4] = {1.0, 0.0, 0.0, 0.0};
    const msd_status st = FZ_STATUS(msd_state_set(&model, r0, q0, NULL, NULL, 0.0, &s));
    FZ_REQUIRE(st == MSD_OK || st == MSD_ERR_SINGULAR || st == MSD_ERR_NONFINITE);
    if (st == MSD_OK) {
        msd_rates v;
        const msd_status sr = FZ_STATUS(msd_rates_get(&model, &s, NULL, &v));
        FZ_REQUIRE(sr == MSD_OK || sr == MSD_ERR_SINGULAR || sr == MSD_ERR_NONFINITE);
    }
}

/* base, links and parents bit for bit (msd_body and msd_link have no padding; the model's
 * derived fields follow from them through msd_model_build_tree) */
static int same_model(const msd_model *a, const msd_model *b)
{
    return a->n == b->n && memcmp(&a->base, &b->base, sizeof(a->base)) == 0 &&
           memcmp(a->link, b->link, sizeof(a->link[0]) * (size_t)a->n) == 0 &&
           memcmp(a->parent, b->parent, sizeof(a->parent[0]) * (size_t)(a->n + 1)) == 0;
}

/* The warnings of the last load: counted, at most MSD_URDF_MAX_WARNINGS kept, each one line
 * with its line prefix as the errors' (a line of the input). */
static void check_warnings(const uint8_t *data, size_t size)
{
    const int count = msd_urdf_warning_count(&parser);
    FZ_REQUIRE(count >= 0 && count <= MSD_URDF_MAX_ELEMENTS);
    for (int i = 0; i < count && i < MSD_URDF_MAX_WARNINGS; ++i) {
        const char *w = msd_urdf_warning(&parser, i);
        FZ_REQUIRE(w != NULL);
        const char *nul = memchr(w, '\0', MSD_URDF_MESSAGE_MAX);
        FZ_REQUIRE(nul != NULL && w[0] != '\0');
        for (const char *c = w; c < nul; ++c) {
            FZ_REQUIRE((unsigned char)*c >= 0x20);
        }
        int line = 0;
        FZ_REQUIRE(sscanf(w, "line %d: ", &line) == 1 && line > 0 &&
                   (size_t)line <= count_lines(data, size));
    }
    FZ_REQUIRE(msd_urdf_warning(&parser, count < MSD_URDF_MAX_WARNINGS ? count
                                                                      : MSD_URDF_MAX_WARNINGS) == NULL);
}

static void check_round_trip(void)
{
    size_t need = 0, written = 0;
    FZ_REQUIRE(FZ_STATUS(msd_urdf_write_string(&model, NULL, NULL, 0, &need)) == MSD_OK);
    FZ_REQUIRE(need > 0 && need <= MSD_URDF_MAX_BYTES);
    FZ_REQUIRE(FZ_STATUS(msd_urdf_write_string(&model, NULL, text, sizeof(text), &written)) ==
               MSD_OK);
    FZ_REQUIRE(written == need && text[written] == '\0' && strlen(text) == written);
    msd_urdf_error e;
    const msd_status st = FZ_STATUS(msd_urdf_load_string(&parser, text, written, &back, &e));
    if (st != MSD_OK) {
        fprintf(stderr, "round trip: %s\n%s\n", e.message, text);
    }
    FZ_REQUIRE(st == MSD_OK);
    FZ_REQUIRE(same_model(&model, &back));
    size_t written2 = 0;
    FZ_REQUIRE(FZ_STATUS(msd_urdf_write_string(&back, NULL, text2, sizeof(text2), &written2)) ==
               MSD_OK);
    FZ_REQUIRE(written2 == written && memcmp(text, text2, written) == 0);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    memset(&pattern, 0x5a, sizeof(pattern));
    model = pattern;
    msd_urdf_error e;
    memset(&e, 0x5a, sizeof(e));
    const msd_status st =
        FZ_STATUS(msd_urdf_load_string(&parser, (const char *)data, size, &model, &e));
    check_warnings(data, size);
    const int warnings = msd_urdf_warning_count(&parser);
    if (st != MSD_OK) {
        FZ_SAME(&model, &pattern, sizeof(model));
        check_error(data, size, st, &e);
    } else {
        FZ_REQUIRE(e.status == MSD_OK && e.line == 0 && e.message[0] == '\0');
        check_model();
    }
    /* deterministic, and err = NULL is the same load */
    static msd_model again;
    memset(&again, 0x5a, sizeof(again));
    FZ_REQUIRE(FZ_STATUS(msd_urdf_load_string(&parser, (const char *)data, size, &again, NULL)) ==
               st);
    FZ_SAME(&again, &model, sizeof(again));
    FZ_REQUIRE(msd_urdf_warning_count(&parser) == warnings);
    /* with mimic_error, a load with warnings fails at the first one, one without is the same */
    static msd_model strict;
    memset(&strict, 0x5a, sizeof(strict));
    msd_urdf_options opt;
    memset(&opt, 0, sizeof(opt));
    opt.mimic_error = 1;
    const msd_status ss = FZ_STATUS(
        msd_urdf_load_string_opt(&parser, (const char *)data, size, &opt, &strict, NULL));
    FZ_REQUIRE(msd_urdf_warning_count(&parser) == 0);
    if (warnings == 0) {
        FZ_REQUIRE(ss == st);
        FZ_SAME(&strict, &model, sizeof(strict));
    } else {
        FZ_REQUIRE(ss == MSD_ERR_UNSUPPORTED);
        FZ_SAME(&strict, &pattern, sizeof(strict));
    }
    if (st == MSD_OK) {
        check_round_trip();
    }
    return 0;
}
