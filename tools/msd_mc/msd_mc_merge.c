/* msd-mc-merge - merge msd-mc shard outputs into one table sorted by run index and print the
 * summary statistics of each metric.
 *
 *   msd-mc-merge [-o MERGED] [--runs A:B] [--worst N] [--stat COLUMN]... [--quiet] FILE...
 *
 * FILEs are msd-mc summaries, all CSV or all JSON lines, of the same campaign (the same
 * columns). Rows are sorted by run; a run present twice with identical rows is kept once, with
 * different rows it is an error. -o writes the merged table (same format; "-": standard
 * output; written as tool_output.h says: a regular file in full or not at all, through
 * FILE.tmp renamed at the end, a device or FIFO in place, symbolic links followed). Statistics (to stdout) of the metric columns and of each --stat COLUMN, over the
 * rows whose status is ok and whose value is finite: n, mean, standard deviation (n - 1),
 * min, percentiles 50, 90, 95, 99 (linear interpolation between order statistics, numpy's
 * default) and max, then the N (default 5) worst runs of each (largest values).
 * Exit status: 0; 2 on bad input (one line "file:line: message"); 3 when --runs A:B is given
 * and runs of A..B-1 are missing or others are present; 1 on an output failure.
 * Unlike msd-mc, this tool uses the heap (the campaign's size is not known in advance). */
#include "mc_columns.h"
#include "tool_output.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX_STATS 64
#define MAX_FIELDS 1024

typedef struct line_rec {
    char *text;               /* the row, without its newline */
    unsigned long long run;
    int file, lineno;
} line_rec;

typedef struct merge {
    line_rec *rows;
    size_t count, cap;
    char *header;             /* CSV: the header line; JSONL: the keys joined by ',' */
    const char *header_file;
    int jsonl;                /* -1 until known */
} merge;

static void *xrealloc(void *p, size_t size)
{
    void *q = realloc(p, size);
    if (q == NULL) {
        fprintf(stderr, "msd-mc-merge: out of memory\n");
        exit(1);
    }
    return q;
}

static char *xstrdup(const char *s)
{
    const size_t n = strlen(s) + 1;
    char *d = xrealloc(NULL, n);
    memcpy(d, s, n);
    return d;
}

/* Reads one line of any length (without its newline) into *buf; 0 at the end of the file. */
static int read_line(FILE *f, char **buf, size_t *cap)
{
    size_t len = 0;
    if (*cap == 0) {
        *cap = 4096;
        *buf = xrealloc(NULL, *cap);
    }
    for (;;) {
        if (fgets(*buf + len, (int)(*cap - len), f) == NULL) {
            if (len == 0) {
                return 0;
            }
            break;
        }
        len += strlen(*buf + len);
        if (len > 0 && (*buf)[len - 1] == '\n') {
            (*buf)[--len] = '\0';
            break;
        }
        if (len + 1 >= *cap) {
            *cap *= 2;
            *buf = xrealloc(*buf, *cap);
        }
    }
    if (len > 0 && (*buf)[len - 1] == '\r') {
        (*buf)[--len] = '\0';
    }
    return 1;
}

/* Splits a row into fields (in place in a copy): CSV at commas; a JSON-lines object into its
 * keys (into keys when not NULL) and values (strings unquoted, null as "nan"). Returns the
 * number of fields, -1 when malformed. */
static int split_row(char *s, int jsonl, char **field, char **keys)
{
    int nf = 0;
    if (!jsonl) {
        for (char *p = s;; ++nf) {
            if (nf == MAX_FIELDS) {
                return -1;
            }
            field[nf] = p;
            char *c = strchr(p, ',');
            if (c == NULL) {
                return nf + 1;
            }
            *c = '\0';
            p = c + 1;
        }
    }
    char *p = s;
    while (*p == ' ') {
        ++p;
    }
    if (*p++ != '{') {
        return -1;
    }
    for (;;) {
        while (*p == ' ') {
            ++p;
        }
        if (*p == '}' && nf == 0) {
            return 0;
        }
        if (*p++ != '"' || nf == MAX_FIELDS) {
            return -1;
        }
        char *k = p;
        while (*p != '\0' && *p != '"') {
            ++p;
        }
        if (*p != '"') {
            return -1;
        }
        *p++ = '\0';
        while (*p == ' ') {
            ++p;
        }
        if (*p++ != ':') {
            return -1;
        }
        while (*p == ' ') {
            ++p;
        }
        if (keys != NULL) {
            keys[nf] = k;
        }
        if (*p == '"') {
            field[nf] = ++p;
            while (*p != '\0' && *p != '"') {
                p += p[0] == '\\' && p[1] != '\0' ? 2 : 1;
            }
            if (*p != '"') {
                return -1;
            }
            *p++ = '\0';
        } else {
            field[nf] = p;
            while (*p != '\0' && *p != ',' && *p != '}' && *p != ' ') {
                ++p;
            }
            if (strncmp(field[nf], "null", 4) == 0 && p - field[nf] == 4) {
                field[nf] = "nan";
            }
        }
        ++nf;
        while (*p == ' ') {
            ++p;
        }
        if (*p == ',') {
            *p++ = '\0';
            continue;
        }
        if (*p == '}') {
            *p = '\0';
            return nf;
        }
        return -1;
    }
}

static int parse_run(const char *s, unsigned long long *run)
{
    char *end = NULL;
    if (!(s[0] >= '0' && s[0] <= '9')) {
        return 0;
    }
    errno = 0;
    *run = strtoull(s, &end, 10);
    return *end == '\0' && errno != ERANGE;
}

static int bad(const char *file, int line, const char *what)
{
    fprintf(stderr, "%s:%d: %s\n", file, line, what);
    return 0;
}

/* Reads one shard file into m. */
static int read_file(merge *m, const char *path, int file_index)
{
    FILE *f = fopen(path, "r");
    if (f == NULL) {
        fprintf(stderr, "%s: cannot open: %s\n", path, strerror(errno));
        return 0;
    }
    char *buf = NULL, *copy = NULL;
    size_t cap = 0, copy_cap = 0;
    static char *field[MAX_FIELDS], *keys[MAX_FIELDS];
    int lineno = 0, ok = 1, csv_header_done = 0;
    while (ok && read_line(f, &buf, &cap)) {
        ++lineno;
        if (buf[0] == '\0') {
            continue;
        }
        const int jsonl = buf[0] == '{';
        if (m->jsonl < 0) {
            m->jsonl = jsonl;
        } else if (m->jsonl != jsonl) {
            ok = bad(path, lineno, "CSV and JSON lines files cannot be merged together");
            break;
        }
        const size_t len = strlen(buf) + 1;
        if (len > copy_cap) {
            copy_cap = len;
            copy = xrealloc(copy, copy_cap);
        }
        memcpy(copy, buf, len);
        const int nf = split_row(copy, jsonl, field, keys);
        if (nf < 1) {
            ok = bad(path, lineno, jsonl ? "not a flat JSON object" : "malformed row");
            break;
        }
        if (!jsonl && !csv_header_done) { /* the header line */
            csv_header_done = 1;
            if (strcmp(field[0], "run") != 0) {
                ok = bad(path, lineno, "not an msd-mc summary (the first column is not 'run')");
            } else if (m->header == NULL) {
                m->header = xstrdup(buf);
                m->header_file = path;
            } else if (strcmp(m->header, buf) != 0) {
                char what[256];
                snprintf(what, sizeof(what), "the columns differ from those of %.200s",
                         m->header_file);
                ok = bad(path, lineno, what);
            }
            continue;
        }
        if (jsonl) { /* the keys, joined, are the header */
            size_t hl = 0;
            for (int i = 0; i < nf; ++i) {
                hl += strlen(keys[i]) + 1;
            }
            char *h = xrealloc(NULL, hl + 1);
            h[0] = '\0';
            for (int i = 0; i < nf; ++i) {
                strcat(h, i ? "," : "");
                strcat(h, keys[i]);
            }
            if (strcmp(keys[0], "run") != 0) {
                ok = bad(path, lineno, "not an msd-mc summary (the first key is not 'run')");
            } else if (m->header == NULL) {
                m->header = h;
                m->header_file = path;
                h = NULL;
            } else if (strcmp(m->header, h) != 0) {
                char what[256];
                snprintf(what, sizeof(what), "the keys differ from those of %.200s",
                         m->header_file);
                ok = bad(path, lineno, what);
            }
            free(h);
            if (!ok) {
                break;
            }
        } else {
            /* every row has the header's number of fields */
            int hf = 1;
            for (const char *p = m->header; *p; ++p) {
                hf += *p == ',';
            }
            if (nf != hf) {
                ok = bad(path, lineno, "the row's number of fields differs from the header's");
                break;
            }
        }
        unsigned long long run = 0;
        if (!parse_run(field[0], &run)) {
            ok = bad(path, lineno, "the run index is not an unsigned integer");
            break;
        }
        if (m->count == m->cap) {
            m->cap = m->cap ? 2 * m->cap : 1024;
            m->rows = xrealloc(m->rows, m->cap * sizeof(line_rec));
        }
        m->rows[m->count++] = (line_rec){xstrdup(buf), run, file_index, lineno};
    }
    if (ok && ferror(f)) {
        fprintf(stderr, "%s: read error\n", path);
        ok = 0;
    }
    fclose(f);
    free(buf);
    free(copy);
    return ok;
}

static int by_run(const void *a, const void *b)
{
    const line_rec *x = a, *y = b;
    if (x->run != y->run) {
        return x->run < y->run ? -1 : 1;
    }
    if (x->file != y->file) {
        return x->file < y->file ? -1 : 1;
    }
    return x->lineno < y->lineno ? -1 : x->lineno > y->lineno;
}

static int by_value(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

typedef struct sample {
    double v;
    unsigned long long run;
} sample;

static int by_value_desc(const void *a, const void *b)
{
    const sample *x = a, *y = b;
    if (x->v != y->v) {
        return x->v > y->v ? -1 : 1;
    }
    return x->run < y->run ? -1 : x->run > y->run;
}

static double percentile(const double *sorted, size_t n, double p)
{
    const double h = (double)(n - 1) * p;
    const size_t i = (size_t)floor(h);
    if (i + 1 >= n) {
        return sorted[n - 1];
    }
    return sorted[i] + (h - (double)i) * (sorted[i + 1] - sorted[i]);
}

static int column_of(const char *header, const char *name)
{
    int col = 0;
    const size_t len = strlen(name);
    for (const char *p = header;; ++col) {
        const char *c = strchr(p, ',');
        const size_t l = c != NULL ? (size_t)(c - p) : strlen(p);
        if (l == len && strncmp(p, name, len) == 0) {
            return col;
        }
        if (c == NULL) {
            return -1;
        }
        p = c + 1;
    }
}

static const char *unit_of(const char *name)
{
    for (int i = 0; i < MC_METRIC_COUNT; ++i) {
        if (strcmp(MC_METRIC[i][0], name) == 0) {
            return MC_METRIC[i][1];
        }
    }
    return "";
}

static int write_merged(const merge *m, const char *path)
{
    static tool_output out;
    if (!tool_output_open(&out, "msd-mc-merge", path)) {
        return 0;
    }
    if (!m->jsonl && m->header != NULL) {
        fprintf(out.f, "%s\n", m->header);
    }
    for (size_t i = 0; i < m->count; ++i) {
        fprintf(out.f, "%s\n", m->rows[i].text);
        if (!tool_output_ok(&out)) {
            tool_output_discard(&out);
            return 0;
        }
    }
    return tool_output_close(&out);
}

/* Everything main allocates, freed by finish() on every exit path. */
static merge M = {NULL, 0, 0, NULL, NULL, -1};
static const char **files_g;
static double *vals_g;
static void *worst_g;
static size_t *nv_g;

static int finish(int code)
{
    for (size_t i = 0; i < M.count; ++i) {
        free(M.rows[i].text);
    }
    free(M.rows);
    free(M.header);
    free(files_g);
    free(vals_g);
    free(worst_g);
    free(nv_g);
    return code;
}

static const char USAGE[] =
    "usage: msd-mc-merge [-o MERGED] [--runs A:B] [--worst N] [--stat COLUMN]... [--quiet]\n"
    "                    FILE...\n"
    "Merges msd-mc summaries (CSV or JSON lines, one campaign) into one table sorted by run\n"
    "(-o MERGED, same format) and prints statistics of each metric over the ok runs: n, mean,\n"
    "std, min, p50, p90, p95, p99, max, and the N worst runs (default 5). --stat COLUMN adds\n"
    "any numeric column (a dispersed parameter, a final state). --runs A:B: exit 3 unless\n"
    "the merged runs are exactly A..B-1. -o: a regular file is replaced only when complete\n"
    "(MERGED.tmp, fsync, rename; killed by SIGINT/SIGTERM/SIGHUP: removed; by SIGKILL or a\n"
    "power loss: left, and replaced by the next run); a device or FIFO is written in place;\n"
    "a symbolic link's target is written; - is standard output (add --quiet). Exit status:\n"
    "0; 2 bad input; 3 runs missing (--runs); 1 the output failed (one line says why).\n";

int main(int argc, char **argv)
{
    const char *out_path = NULL;
    const char *stats[MAX_STATS];
    int n_stats = 0, worst = 5, quiet = 0, n_files = 0, has_runs = 0;
    unsigned long long run_a = 0, run_b = 0;
    const char **files = files_g = xrealloc(NULL, sizeof(char *) * (size_t)(argc > 0 ? argc : 1));
    for (int i = 1; i < argc; ++i) {
        const char *a = argv[i];
        const int has = i + 1 < argc;
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            fputs(USAGE, stdout);
            return finish(0);
        } else if (strcmp(a, "--quiet") == 0) {
            quiet = 1;
        } else if (strcmp(a, "-o") == 0 && has) {
            out_path = argv[++i];
        } else if (strcmp(a, "--stat") == 0 && has) {
            if (n_stats + MC_METRIC_COUNT >= MAX_STATS) {
                fprintf(stderr, "msd-mc-merge: too many --stat columns\n");
                return finish(2);
            }
            stats[n_stats++] = argv[++i];
        } else if (strcmp(a, "--worst") == 0 && has) {
            char *end = NULL;
            const long w = strtol(argv[++i], &end, 10);
            if (*end != '\0' || w < 0 || w > 1000) {
                fprintf(stderr, "msd-mc-merge: --worst needs an integer in 0..1000\n");
                return finish(2);
            }
            worst = (int)w;
        } else if (strcmp(a, "--runs") == 0 && has) {
            const char *v = argv[++i];
            char *end = NULL, *end2 = NULL;
            run_a = strtoull(v, &end, 10);
            if (end == v || *end != ':' || !(end[1] >= '0' && end[1] <= '9') ||
                (run_b = strtoull(end + 1, &end2, 10), *end2 != '\0') || run_b <= run_a ||
                v[0] == '-') {
                fprintf(stderr, "msd-mc-merge: --runs needs A:B with A < B, got '%s'\n", v);
                return finish(2);
            }
            has_runs = 1;
        } else if (a[0] == '-' && a[1] != '\0') {
            fprintf(stderr, "msd-mc-merge: unknown or incomplete option '%s' (see --help)\n", a);
            return finish(2);
        } else {
            files[n_files++] = a;
        }
    }
    if (n_files == 0) {
        fputs(USAGE, stderr);
        return finish(2);
    }
    for (int i = 0; i < n_files; ++i) {
        if (!read_file(&M, files[i], i)) {
            return finish(2);
        }
    }
    if (M.header == NULL) {
        fprintf(stderr, "msd-mc-merge: no header or rows in the files\n");
        return finish(2);
    }
    qsort(M.rows, M.count, sizeof(line_rec), by_run);
    /* duplicates: identical rows kept once, different ones are an error */
    size_t w = 0, dup = 0;
    for (size_t i = 0; i < M.count; ++i) {
        if (w > 0 && M.rows[w - 1].run == M.rows[i].run) {
            if (strcmp(M.rows[w - 1].text, M.rows[i].text) != 0) {
                fprintf(stderr, "%s:%d: run %llu differs from the one in %s:%d\n",
                        files[M.rows[i].file], M.rows[i].lineno, M.rows[i].run,
                        files[M.rows[w - 1].file], M.rows[w - 1].lineno);
                return finish(2);
            }
            free(M.rows[i].text);
            ++dup;
            continue;
        }
        M.rows[w++] = M.rows[i];
    }
    M.count = w;
    if (out_path != NULL && !write_merged(&M, out_path)) {
        return finish(1);
    }
    /* coverage */
    unsigned long long missing = 0, first_missing = 0;
    for (size_t i = 1; i < M.count; ++i) {
        const unsigned long long gap = M.rows[i].run - M.rows[i - 1].run - 1;
        if (gap > 0 && missing == 0) {
            first_missing = M.rows[i - 1].run + 1;
        }
        missing += gap;
    }
    int exit_code = 0;
    if (has_runs) {
        const int exact = M.count == run_b - run_a && M.count > 0 && M.rows[0].run == run_a &&
                          M.rows[M.count - 1].run == run_b - 1;
        if (!exact) {
            fprintf(stderr, "msd-mc-merge: the files hold %zu runs, not exactly runs %llu..%llu\n",
                    M.count, run_a, run_b - 1);
            exit_code = 3;
        }
    }
    /* the columns with statistics */
    const char *cols[MAX_STATS];
    int col_index[MAX_STATS], n_cols = 0;
    for (int i = 0; i < MC_METRIC_COUNT; ++i) {
        const int c = column_of(M.header, MC_METRIC[i][0]);
        if (c >= 0) {
            cols[n_cols] = MC_METRIC[i][0];
            col_index[n_cols++] = c;
        }
    }
    for (int i = 0; i < n_stats; ++i) {
        const int c = column_of(M.header, stats[i]);
        if (c < 0) {
            fprintf(stderr, "msd-mc-merge: --stat %s: no such column\n", stats[i]);
            return finish(2);
        }
        cols[n_cols] = stats[i];
        col_index[n_cols++] = c;
    }
    const int status_col = column_of(M.header, "status");
    /* status counts */
    static const char *const status_names[5] = {"ok", "invalid_model", "invalid_state",
                                                "invalid_control", "step_failed"};
    size_t by_status[6] = {0};
    double *vals = vals_g = xrealloc(NULL, sizeof(double) * (M.count + 1) * (size_t)(n_cols + 1));
    sample *worst_s = xrealloc(NULL, sizeof(sample) * (M.count + 1) * (size_t)(n_cols + 1));
    worst_g = worst_s;
    size_t *nv = nv_g = xrealloc(NULL, sizeof(size_t) * (size_t)(n_cols + 1));
    memset(nv, 0, sizeof(size_t) * (size_t)(n_cols + 1));
    static char *field[MAX_FIELDS];
    char *copy = NULL;
    size_t copy_cap = 0;
    for (size_t i = 0; i < M.count; ++i) {
        const size_t len = strlen(M.rows[i].text) + 1;
        if (len > copy_cap) {
            copy_cap = len;
            copy = xrealloc(copy, copy_cap);
        }
        memcpy(copy, M.rows[i].text, len);
        const int nf = split_row(copy, M.jsonl, field, NULL);
        int ok_row = 1;
        if (status_col >= 0 && status_col < nf) {
            int s = 0;
            while (s < 5 && strcmp(field[status_col], status_names[s]) != 0) {
                ++s;
            }
            ++by_status[s];
            ok_row = s == 0;
        }
        if (!ok_row) {
            continue;
        }
        for (int c = 0; c < n_cols; ++c) {
            if (col_index[c] >= nf) {
                continue;
            }
            char *end = NULL;
            const double v = strtod(field[col_index[c]], &end);
            if (end != field[col_index[c]] && *end == '\0' && isfinite(v)) {
                const size_t at = (size_t)c * M.count + nv[c]++;
                vals[at] = v;
                worst_s[at] = (sample){v, M.rows[i].run};
            }
        }
    }
    free(copy);
    if (!quiet) {
        printf("msd-mc-merge: %zu runs from %d file%s", M.count, n_files, n_files == 1 ? "" : "s");
        if (M.count > 0) {
            printf(", runs %llu..%llu", M.rows[0].run, M.rows[M.count - 1].run);
        }
        if (missing > 0) {
            printf(", %llu missing (the first: %llu)", missing, first_missing);
        } else {
            printf(", none missing");
        }
        if (dup > 0) {
            printf(", %zu duplicate%s dropped", dup, dup == 1 ? "" : "s");
        }
        if (status_col >= 0) {
            printf("; status:");
            int first = 1;
            for (int s = 0; s < 6; ++s) {
                if (by_status[s] > 0 || s == 0) {
                    printf("%s %zu %s", first ? "" : ",", by_status[s],
                           s < 5 ? status_names[s] : "other");
                    first = 0;
                }
            }
        }
        printf("\n\n%-24s %7s %12s %12s %12s %12s %12s %12s %12s %12s\n", "metric (unit)", "n",
               "mean", "std", "min", "p50", "p90", "p95", "p99", "max");
        for (int c = 0; c < n_cols; ++c) {
            double *x = vals + (size_t)c * M.count;
            const size_t n = nv[c];
            char label[64];
            const char *u = unit_of(cols[c]);
            snprintf(label, sizeof(label), u[0] ? "%.40s (%s)" : "%.40s", cols[c], u);
            if (n == 0) {
                printf("%-24s %7zu\n", label, n);
                continue;
            }
            double mean = 0.0, var = 0.0;
            for (size_t i = 0; i < n; ++i) {
                mean += x[i];
            }
            mean /= (double)n;
            for (size_t i = 0; i < n; ++i) {
                var += (x[i] - mean) * (x[i] - mean);
            }
            const double sd = n > 1 ? sqrt(var / (double)(n - 1)) : 0.0;
            qsort(x, n, sizeof(double), by_value);
            printf("%-24s %7zu %12.6g %12.6g %12.6g %12.6g %12.6g %12.6g %12.6g %12.6g\n", label,
                   n, mean, sd, x[0], percentile(x, n, 0.5), percentile(x, n, 0.9),
                   percentile(x, n, 0.95), percentile(x, n, 0.99), x[n - 1]);
        }
        if (worst > 0) {
            printf("\nworst runs (run: value), largest first\n");
            for (int c = 0; c < n_cols; ++c) {
                sample *s = worst_s + (size_t)c * M.count;
                const size_t n = nv[c];
                qsort(s, n, sizeof(sample), by_value_desc);
                printf("%-24s", cols[c]);
                for (size_t i = 0; i < n && i < (size_t)worst; ++i) {
                    printf(" %llu: %.6g%s", s[i].run, s[i].v, i + 1 < n && i + 1 < (size_t)worst ? "," : "");
                }
                printf("\n");
            }
        }
    }
    if (fflush(stdout) != 0 || ferror(stdout)) {
        fprintf(stderr, "msd-mc-merge: standard output: cannot write: %s\n", strerror(errno));
        exit_code = 1;
    }
    return finish(exit_code);
}
