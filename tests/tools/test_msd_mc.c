/* test_msd_mc.c - msd-mc and msd-mc-merge end to end: the union of shards (and of run ranges)
 * equals one serial campaign bit for bit; run k alone reproduces its row; a campaign without
 * dispersions simulates exactly what msd-sim does; unphysical samples and failing runs are
 * rows with their status; bad dispersion files exit 2 with one "file:line: message" and no
 * output; the merge tool sorts, checks and summarises; on a tree, dispersions of bodies and
 * joints by name are those by index, and a run is msd-sim's. Runs the built programs (MSD_MC_EXE,
 * MSD_MC_MERGE_EXE, MSD_SIM_EXE) in its own scratch directory (MSD_MC_WORK_DIR). */
#define _POSIX_C_SOURCE 200809L
#include "test_files.h"

#include <stdlib.h>
#include <unistd.h>

#if !defined(MSD_MC_EXE) || !defined(MSD_MC_MERGE_EXE) || !defined(MSD_SIM_EXE) ||            \
    !defined(MSD_MC_WORK_DIR)
/* the programs are not built (MSD_BUILD_EXAMPLES=OFF): ctest reports the test as skipped */
int main(void)
{
    puts("msd-mc, msd-mc-merge or msd-sim not built: skipped");
    tu_current = "";
    return tu_failures == 0 ? 77 : 1;
}
#else
#define MODELS MSD_TEST_DATA_DIR "/../models"
#define ARM MODELS "/free_floating_7dof.urdf"
#define CAMPAIGN ARM " --scenario mc_base.scn --dispersions mc_disp.txt --dt 0.01 --t-end 2 --quiet"

#define MAX_ROWS 64
#define ROW_BYTES 8192

/* Runs a command line; returns the exit status, the first line of stderr in err. */
static int run(const char *cmd, char *err, size_t size)
{
    return tu_run_tool(cmd, NULL, "mc_stderr.txt", err, size);
}

static int mc(const char *args, char *err, size_t size)
{
    char cmd[4096];
    snprintf(cmd, sizeof(cmd), "%s %s", MSD_MC_EXE, args);
    return run(cmd, err, size);
}

/* The data rows of a summary (header skipped for CSV), sorted by run index. */
typedef struct table {
    int rows;
    char header[ROW_BYTES];
    char row[MAX_ROWS][ROW_BYTES];
} table;

static int by_run(const void *a, const void *b)
{
    const char *x = a, *y = b;
    const char *kx = x[0] == '{' ? x + 7 : x, *ky = y[0] == '{' ? y + 7 : y; /* {"run": */
    const long long rx = atoll(kx), ry = atoll(ky);
    return rx < ry ? -1 : rx > ry;
}

/* Appends the rows of path to t (its header into t->header); 0 if unreadable. */
static int read_rows(const char *path, table *t)
{
    FILE *f = fopen(path, "r");
    if (f == NULL) {
        return 0;
    }
    static char line[ROW_BYTES];
    int first = 1;
    while (fgets(line, sizeof(line), f) != NULL) {
        if (first && line[0] != '{') {
            snprintf(t->header, sizeof(t->header), "%s", line);
            first = 0;
            continue;
        }
        first = 0;
        if (t->rows < MAX_ROWS) {
            snprintf(t->row[t->rows++], ROW_BYTES, "%s", line);
        }
    }
    fclose(f);
    qsort(t->row, (size_t)t->rows, ROW_BYTES, by_run);
    return 1;
}

static int same_rows(const table *a, const table *b)
{
    if (a->rows != b->rows || strcmp(a->header, b->header) != 0) {
        return 0;
    }
    for (int i = 0; i < a->rows; ++i) {
        if (strcmp(a->row[i], b->row[i]) != 0) {
            fprintf(stderr, "row %d differs:\n%s%s", i, a->row[i], b->row[i]);
            return 0;
        }
    }
    return 1;
}

/* Field col (0-based) of a CSV row into out. */
static void field(const char *row, int col, char *out, size_t size)
{
    const char *p = row;
    for (int i = 0; i < col && p != NULL; ++i) {
        p = strchr(p, ',');
        p = p != NULL ? p + 1 : NULL;
    }
    out[0] = '\0';
    if (p != NULL) {
        const size_t len = strcspn(p, ",\n");
        snprintf(out, size, "%.*s", (int)(len < size ? len : size - 1), p);
    }
}

static int column(const char *header, const char *name)
{
    char f[128];
    for (int c = 0; c < 1000; ++c) {
        field(header, c, f, sizeof(f));
        if (f[0] == '\0') {
            return -1;
        }
        if (strcmp(f, name) == 0) {
            return c;
        }
    }
    return -1;
}

static void setup(void)
{
    tu_write_text("mc_base.scn",
               "# the free-floating arm: a move under its joint controller, a push on the hand\n"
               "angular_velocity 0.01 -0.02 0.005\n"
               "thetadot 0.05 0 0 0 0 0 0.02\n"
               "control natural 0.8 0.9\n"
               "control limits 50 0.2 0.1\n"
               "control point 0.5 move 0.3 -0.2 0.1 0.4 0 0.2 -0.1\n"
               "force 7 0.2 1.0  0.1 0 0  0 5 0\n");
    tu_write_text("mc_disp.txt",
               "# every kind of parameter\n"
               "seed 20261213\nruns 24\n"
               "mass.* rel uniform -0.05 0.05\n"
               "inertia.0.p1 rel truncnormal 0 0.05 -0.1 0.1\n"
               "inertia.3.scale rel normal 0 0.02\n"
               "inertia.2.rz add normal 0 0.01\n"
               "com.1.* add normal 0 0.001\n"
               "b.2.x add uniform -0.001 0.001\n"
               "damping.5 set uniform 0 0.01\n"
               "angular_velocity.* add normal 0 0.001\n"
               "attitude.* add normal 0 0.01\n"
               "theta.3 add uniform -0.05 0.05\n"
               "control.wn.* rel uniform -0.1 0.1\n"
               "control.zeta.* rel uniform -0.1 0.1\n"
               "control.u_max.4 rel uniform -0.1 0.1\n"
               "point.1.t add uniform -0.1 0.1\n"
               "point.1.* add normal 0 0.01\n"
               "load.1.y rel uniform -0.2 0.2\n");
}

static table serial, other;

static void help_and_usage(void)
{
    char err[512];
    CHECK(mc("--help > mc_out.txt", err, sizeof(err)) == 0);
    CHECK(mc("> mc_out.txt", err, sizeof(err)) == 2);
    char cmd[512];
    snprintf(cmd, sizeof(cmd), "%s --help > mc_out.txt", MSD_MC_MERGE_EXE);
    CHECK(run(cmd, err, sizeof(err)) == 0);
}

static void shards_and_ranges_together_equal_the_serial_campaign_bit_for_bit(void)
{
    char err[512];
    remove("mc_serial.csv");
    CHECK_MSG(mc(CAMPAIGN " --out mc_serial.csv", err, sizeof(err)) == 0, "%s", err);
    memset(&serial, 0, sizeof(serial));
    CHECK(read_rows("mc_serial.csv", &serial));
    CHECK_MSG(serial.rows == 24, "%d rows", serial.rows);
    char f[64];
    int ok_rows = 0;
    for (int i = 0; i < serial.rows; ++i) {
        field(serial.row[i], 2, f, sizeof(f));
        ok_rows += strcmp(f, "ok") == 0;
    }
    CHECK_MSG(ok_rows == 24, "%d ok rows", ok_rows);
    /* three shards, in the order 2, 0, 1 */
    memset(&other, 0, sizeof(other));
    for (int k = 0; k < 3; ++k) {
        const int i = (k + 2) % 3;
        char args[1024], path[64];
        snprintf(path, sizeof(path), "mc_shard%d.csv", i);
        snprintf(args, sizeof(args), CAMPAIGN " --shard %d/3 --out %s", i, path);
        CHECK_MSG(mc(args, err, sizeof(err)) == 0, "%s", err);
        table one;
        memset(&one, 0, sizeof(one));
        CHECK(read_rows(path, &one));
        CHECK(one.rows == 8);
        for (int r = 0; r < one.rows; ++r) {
            CHECK(atoll(one.row[r]) % 3 == i); /* every 3rd run from i */
            snprintf(other.row[other.rows++], ROW_BYTES, "%s", one.row[r]);
        }
        snprintf(other.header, sizeof(other.header), "%s", one.header);
    }
    qsort(other.row, (size_t)other.rows, ROW_BYTES, by_run);
    CHECK(same_rows(&serial, &other));
    /* two ranges and a shard of a range */
    memset(&other, 0, sizeof(other));
    CHECK(mc(CAMPAIGN " --runs 0:10 --out mc_r1.csv", err, sizeof(err)) == 0);
    CHECK(mc(CAMPAIGN " --runs 10:24 --shard 0/2 --out mc_r2.csv", err, sizeof(err)) == 0);
    CHECK(mc(CAMPAIGN " --runs 10:24 --shard 1/2 --out mc_r3.csv", err, sizeof(err)) == 0);
    CHECK(read_rows("mc_r1.csv", &other) && read_rows("mc_r2.csv", &other) &&
          read_rows("mc_r3.csv", &other));
    CHECK(same_rows(&serial, &other));
    /* msd-mc-merge gives the serial file itself */
    char cmd[1024];
    remove("mc_merged.csv");
    snprintf(cmd, sizeof(cmd), "%s -o mc_merged.csv mc_shard1.csv mc_shard2.csv mc_shard0.csv > mc_summary.txt",
             MSD_MC_MERGE_EXE);
    CHECK(run(cmd, err, sizeof(err)) == 0);
    snprintf(cmd, sizeof(cmd), "cmp -s mc_merged.csv mc_serial.csv");
    CHECK_MSG(run(cmd, err, sizeof(err)) == 0, "merged table differs from the serial one");
    CHECK(!tu_file_exists("mc_merged.csv.tmp") && !tu_file_exists("mc_serial.csv.tmp"));
}

static void run_k_alone_reproduces_its_row(void)
{
    const int runs[3] = {0, 7, 23};
    for (int i = 0; i < 3; ++i) {
        char args[1024], err[512];
        snprintf(args, sizeof(args), CAMPAIGN " --runs %d --out mc_one.csv", runs[i]);
        CHECK(mc(args, err, sizeof(err)) == 0);
        memset(&other, 0, sizeof(other));
        CHECK(read_rows("mc_one.csv", &other));
        CHECK(other.rows == 1 && strcmp(other.header, serial.header) == 0);
        CHECK_MSG(strcmp(other.row[0], serial.row[runs[i]]) == 0, "run %d:\n%s%s", runs[i],
                  other.row[0], serial.row[runs[i]]);
    }
    /* JSON lines: the same runs, one object per line; run 7 alone is its line */
    char err[512];
    CHECK(mc(CAMPAIGN " --out mc_all.jsonl", err, sizeof(err)) == 0);
    CHECK(mc(CAMPAIGN " --runs 7:8 --format jsonl > mc_one.jsonl", err, sizeof(err)) == 0);
    static table a, b;
    memset(&a, 0, sizeof(a));
    memset(&b, 0, sizeof(b));
    CHECK(read_rows("mc_all.jsonl", &a) && read_rows("mc_one.jsonl", &b));
    CHECK(a.rows == 24 && b.rows == 1 && strcmp(a.row[7], b.row[0]) == 0);
    const char *start = "{\"run\":7,\"seed\":20261213,\"status\":\"ok\",\"error\":\"\",\"mass.1\":";
    CHECK(strncmp(b.row[0], start, strlen(start)) == 0);
    /* another seed: other values */
    memset(&other, 0, sizeof(other));
    CHECK(mc(CAMPAIGN " --runs 7 --seed 1 --out mc_one.csv", err, sizeof(err)) == 0);
    CHECK(read_rows("mc_one.csv", &other) && other.rows == 1 &&
          strcmp(other.row[0], serial.row[7]) != 0);
}

static void without_dispersions_a_run_is_exactly_msd_sim(void)
{
    tu_write_text("mc_none.txt", "seed 1\nruns 1\n# zero-width dispersions change nothing\n"
                              "mass.* rel normal 0 0\ncontrol.wn.* rel normal 0 0\n"
                              "inertia.0.p1 rel normal 0 0\n");
    char err[512], cmd[2048];
    CHECK(run("mkdir -p mc_traj && rm -f mc_traj/*", err, sizeof(err)) == 0);
    CHECK(mc(ARM " --scenario mc_base.scn --dispersions mc_none.txt --t-end 2 --traj mc_traj "
                 "--quiet > mc_none.csv",
             err, sizeof(err)) == 0);
    snprintf(cmd, sizeof(cmd), "%s %s --scenario mc_base.scn --t-end 2 > mc_sim.csv", MSD_SIM_EXE,
             ARM);
    CHECK(run(cmd, err, sizeof(err)) == 0);
    CHECK_MSG(run("cmp -s mc_traj/run_000000.csv mc_sim.csv", err, sizeof(err)) == 0,
              "the run's trajectory is not msd-sim's");
    /* rk45 with sub-sampled rows too */
    CHECK(mc(ARM " --scenario mc_base.scn --dispersions mc_none.txt --dt 0.05 --t-end 1 "
                 "--integrator rk45 --tol 1e-8 --traj mc_traj --traj-every 0.1 --quiet > mc_none.csv",
             err, sizeof(err)) == 0);
    snprintf(cmd, sizeof(cmd),
             "%s %s --scenario mc_base.scn --dt 0.05 --t-end 1 --integrator rk45 --tol 1e-8 "
             "--print-every 0.1 > mc_sim.csv",
             MSD_SIM_EXE, ARM);
    CHECK(run(cmd, err, sizeof(err)) == 0);
    CHECK_MSG(run("cmp -s mc_traj/run_000000.csv mc_sim.csv", err, sizeof(err)) == 0,
              "the rk45 trajectory is not msd-sim's");
    CHECK(!tu_file_exists("mc_traj/run_000000.csv.tmp"));
    /* a trajectory per run */
    CHECK(mc(CAMPAIGN " --runs 3:6 --traj mc_traj --traj-every 0.5 --out mc_t.csv", err,
             sizeof(err)) == 0);
    for (int k = 3; k < 6; ++k) {
        char path[64];
        snprintf(path, sizeof(path), "mc_traj/run_%06d.csv", k);
        memset(&other, 0, sizeof(other));
        CHECK_MSG(read_rows(path, &other) && other.rows == 5, "%s: %d rows", path, other.rows);
    }
}

static void unphysical_samples_and_failures_are_rows_with_their_status(void)
{
    tu_write_text("mc_invalid.txt",
               "seed 5\nruns 40\n"
               "mass.2 rel uniform -1.2 0.5\n"          /* some masses <= 0 */
               "inertia.3.p3 rel uniform -0.05 0.1\n"   /* p3 > p1 + p2 sometimes */
               "control.wn.1 add uniform -1 0.5\n"      /* negative wn sometimes */
               "thetadot.2 set uniform 0 8\n");         /* some runs diverge at dt 0.05 */
    char err[512];
    CHECK_MSG(mc(ARM " --scenario mc_base.scn --dispersions mc_invalid.txt --dt 0.05 --t-end 5 "
                     "--quiet --out mc_invalid.csv",
                 err, sizeof(err)) == 0,
              "%s", err);
    memset(&other, 0, sizeof(other));
    CHECK(read_rows("mc_invalid.csv", &other) && other.rows == 40);
    int counts[5] = {0, 0, 0, 0, 0};
    static const char *const names[5] = {"ok", "invalid_model", "invalid_control", "step_failed",
                                         "?"};
    char f[64], e[64], t[64];
    int mass_and_inertia_errors[2] = {0, 0};
    const int tcol = column(other.header, "t_end");
    for (int i = 0; i < other.rows; ++i) {
        field(other.row[i], 2, f, sizeof(f));
        field(other.row[i], 3, e, sizeof(e));
        field(other.row[i], tcol, t, sizeof(t));
        int s = 0;
        while (s < 4 && strcmp(f, names[s]) != 0) {
            ++s;
        }
        ++counts[s];
        mass_and_inertia_errors[0] += strcmp(e, "MSD_ERR_MASS") == 0;
        mass_and_inertia_errors[1] += strcmp(e, "MSD_ERR_INERTIA") == 0;
        if (s == 0) {
            CHECK(e[0] == '\0' && strcmp(t, "5") == 0);
        } else if (s == 1 || s == 2) {
            CHECK(strcmp(t, "nan") == 0 && strncmp(e, "MSD_ERR_", 8) == 0);
        } else if (s == 3) {
            CHECK(strcmp(t, "nan") != 0 && atof(t) < 5.0);
        }
    }
    printf("  40 runs: %d ok, %d invalid_model (%d mass, %d inertia), %d invalid_control, "
           "%d step_failed\n",
           counts[0], counts[1], mass_and_inertia_errors[0], mass_and_inertia_errors[1],
           counts[2], counts[3]);
    CHECK(counts[0] > 0 && counts[1] > 0 && counts[2] > 0 && counts[3] > 0 && counts[4] == 0);
    CHECK(mass_and_inertia_errors[0] > 0 && mass_and_inertia_errors[1] > 0);
}

typedef struct bad_case {
    const char *text;   /* the dispersion file */
    const char *expect; /* the message, after "mc_bad.txt:" */
} bad_case;

static void bad_dispersion_files_exit_2_with_a_located_line_and_no_output(void)
{
    const bad_case cases[] = {
        {"runs 3\nmass.1 rel uniform -1 1\n", "2: no 'seed S' line"},
        {"", "1: no 'seed S' line"},
        {"seed -1\n", "1: 'seed' takes one unsigned 64-bit integer"},
        {"seed 18446744073709551616\n", "1: 'seed' takes one unsigned 64-bit integer"},
        {"seed 1\nseed 2\n", "2: 'seed' given twice"},
        {"seed 1\nruns 0\n", "2: 'runs' takes one integer"},
        {"seed 1\n\n# comment\nmass.9 rel uniform -1 1\n", "4: 'mass.9': body must be 0..7"},
        {"seed 1\nmass.1 rel uniform 1 -1\n", "2: 'mass.1': uniform needs finite LO < HI"},
        {"seed 1\nmass.1 rel gamma 1 2\n", "2: 'mass.1': unknown distribution 'gamma'"},
        {"seed 1\nmass.1 times uniform 1 2\n", "2: 'mass.1': the mode must be add, rel or set"},
        {"seed 1\nmass.1 rel uniform 1\n", "2: 'mass.1': uniform takes LO HI"},
        {"seed 1\nmass.1 rel uniform 0 x\n", "2: 'mass.1': malformed or non-finite number 'x'"},
        {"seed 1\nmass.1 rel uniform 0 inf\n", "2: 'mass.1': malformed or non-finite number"},
        {"seed 1\nmass.1 rel normal 0 -1\n", "2: 'mass.1': normal needs a finite MEAN and SIGMA >= 0"},
        {"seed 1\nmass.1 rel truncnormal 0 1 2 1\n", "2: 'mass.1': truncnormal needs LO < HI"},
        {"seed 1\nmass.1 rel truncnormal 0 0 -1 1\n", "2: 'mass.1': truncnormal needs a finite MEAN and SIGMA > 0"},
        {"seed 1\nmass.3 rel uniform 0 1\nmass.* rel uniform 0 1\n", "3: 'mass.3' is already dispersed at line 2"},
        {"seed 1\nfoo.1 rel uniform 0 1\n", "2: unknown parameter 'foo.1'"},
        {"seed 1\nmass..1 add uniform 0 1\n", "2: malformed parameter name 'mass..1'"},
        {"seed 1\ntheta add uniform 0 1\n", "2: 'theta': expected NAME.INDEX"},
        {"seed 1\ncom.1.w add uniform 0 1\n", "2: 'com.1.w': the component must be x, y, z or *"},
        {"seed 1\ninertia.1.xy add uniform 0 1\n", "2: 'inertia.1.xy': an inertia takes scale"},
        {"seed 1\ncontrol.gain.1 rel uniform 0 1\n", "2: 'control.gain.1': expected control.wn"},
        {"seed 1\ncontrol.rate_max.0 rel uniform 0 1\n", "2: 'control.rate_max.0': joint must be 1..7"},
        {"seed 1\npoint.2.t add uniform 0 1\n", "2: 'point.2.t': control point must be 1..1"},
        {"seed 1\npoint.1.8 add uniform 0 1\n", "2: 'point.1.8': joint must be 1..7"},
        {"seed 1\nload.2.x add uniform 0 1\n", "2: 'load.2.x': load must be 1..1"},
        {"seed 1\nload.1.q add uniform 0 1\n", "2: 'load.1.q': expected load.LOAD"},
        {"seed 1\nmass.1\n", "2: 'mass.1': expected PARAMETER add|rel|set DISTRIBUTION ARGS"},
        {"seed 1\nmass.1 rel uniform 0 1 2 3 4 5 6 7 8 9 10 11 12 13 14\n", "2: more than 16 words"},
        /* numbers are decimal */
        {"seed 1\nmass.1 rel uniform 0x1p-4 0.1\n", "2: 'mass.1': malformed or non-finite number '0x1p-4'"},
        {"seed 1\nmass.1 rel normal 0 nan\n", "2: 'mass.1': malformed or non-finite number 'nan'"},
        {"seed 1\nmass.1 rel truncnormal 0 1 -infinity 1\n", "2: 'mass.1': malformed or non-finite number '-infinity'"},
        /* every sampled value is finite: a draw or a value that can overflow is refused */
        {"seed 1\nmass.1 add uniform -1e308 1e308\n", "2: 'mass.1': uniform: HI - LO is not finite"},
        {"seed 1\n\nmass.1 rel uniform 0 1e308\n", "3: 'mass.1': the sampled values can overflow"},
        {"seed 1\nmass.1 set normal 0 1e308\n", "2: 'mass.1': the sampled values can overflow"},
        {"seed 1\nmass.* add normal 1.7e308 1e307\n", "2: 'mass.1': the sampled values can overflow"},
        {"seed 1\nmass.1 set truncnormal 0 1e307 1e308 inf\n", "2: 'mass.1': the sampled values can overflow"},
        {"seed 1\nmass.1 set truncnormal 0 1e307 -inf -1e308\n", "2: 'mass.1': the sampled values can overflow"},
    };
    for (size_t i = 0; i < sizeof(cases) / sizeof(cases[0]); ++i) {
        tu_write_text("mc_bad.txt", cases[i].text);
        remove("mc_bad_out.csv");
        char err[512], want[256];
        const int rc = mc(ARM " --scenario mc_base.scn --dispersions mc_bad.txt --out mc_bad_out.csv",
                          err, sizeof(err));
        snprintf(want, sizeof(want), "mc_bad.txt:%s", cases[i].expect);
        CHECK_MSG(rc == 2, "case %zu: exit %d (%s)", i, rc, err);
        CHECK_MSG(strncmp(err, want, strlen(want)) == 0, "case %zu: message '%s' is not '%s...'",
                  i, err, want);
        CHECK_MSG(strchr(err, '\n') == NULL || strchr(err, '\n')[1] == '\0', "case %zu: not one line", i);
        FILE *f = fopen("mc_stderr.txt", "r");
        int lines = 0;
        if (f != NULL) {
            char l[512];
            while (fgets(l, sizeof(l), f) != NULL) {
                lines += strncmp(l, "libgcov", 7) != 0; /* a coverage build's complaints aside */
            }
            fclose(f);
        }
        CHECK_MSG(lines == 1, "case %zu: %d lines on stderr", i, lines);
        CHECK_MSG(!tu_file_exists("mc_bad_out.csv") && !tu_file_exists("mc_bad_out.csv.tmp"),
                  "case %zu: an output file was left", i);
    }
    /* the scenario's own controller is needed to disperse it; an infinite limit only 'set' */
    tu_write_text("mc_bad.txt", "seed 1\ncontrol.wn.1 rel uniform 0 1\n");
    char err[512];
    CHECK(mc(ARM " --dispersions mc_bad.txt --runs 0:2 --out mc_bad_out.csv", err, sizeof(err)) == 2);
    CHECK(strstr(err, "mc_bad.txt:2: 'control.wn.1': the scenario has no joint controller") == err);
    tu_write_text("mc_nolimit.scn", "control natural 1 1\n");
    tu_write_text("mc_bad.txt", "seed 1\ncontrol.u_max.2 rel uniform 0 1\n");
    CHECK(mc(ARM " --scenario mc_nolimit.scn --dispersions mc_bad.txt --runs 0:2", err, sizeof(err)) == 2);
    CHECK(strstr(err, "mc_bad.txt:2: 'control.u_max.2': the nominal value is infinite") == err);
    /* bad command lines */
    const char *const args[] = {
        "--runs 5:2", "--runs x", "--shard 3/3", "--shard 1", "--format xml", "--dt 0",
        "--integrator rk3", "--tol 1e-9", "--bogus", "--ee 1,2", "--seed -3",
        "--dt 0x1p-7", "--t-end 1e1x", "--ee 0x1,0,0", "--ee 1,2,nan", "--ee 1,2,3,",
        "--traj-every infinity", "--max-substeps 4", "--max-substeps 4 --integrator rk45",
        "--dt 1e-9 --t-end 1e10", "--dt 1e-300 --t-end 1e300", "--dt 1 --t-end 1000000001",
        "--traj mc_no_such_dir", "--traj mc_disp.txt",
    };
    tu_write_text("mc_bad.txt", "seed 1\nruns 3\n");
    for (size_t i = 0; i < sizeof(args) / sizeof(args[0]); ++i) {
        char a[1024];
        snprintf(a, sizeof(a), ARM " --dispersions mc_bad.txt --out mc_bad_out.csv %s", args[i]);
        remove("mc_bad_out.csv");
        CHECK_MSG(mc(a, err, sizeof(err)) == 2, "'%s'", args[i]);
        CHECK_MSG(strncmp(err, "msd-mc: ", 8) == 0, "'%s': %s", args[i], err);
        CHECK(!tu_file_exists("mc_bad_out.csv"));
    }
    tu_write_text("mc_bad.txt", "seed 1\n");
    CHECK(mc(ARM " --dispersions mc_bad.txt --out mc_bad_out.csv", err, sizeof(err)) == 2);
    CHECK(strstr(err, "no runs") != NULL && !tu_file_exists("mc_bad_out.csv"));
    /* the messages of the step count, --max-substeps and --traj say what is wrong */
    tu_write_text("mc_bad.txt", "seed 1\nruns 3\n");
    const char *const said[][2] = {
        {"--dt 1e-9 --t-end 1e10", "msd-mc: --t-end / --dt = 1e+19 steps: more than the maximum of 1000000000"},
        {"--max-substeps 4", "msd-mc: --max-substeps needs --integrator rk45 --tol X"},
        {"--traj mc_no_such_dir", "msd-mc: --traj mc_no_such_dir: No such file or directory"},
        {"--traj mc_disp.txt", "msd-mc: --traj mc_disp.txt: not a directory"},
    };
    for (size_t i = 0; i < sizeof(said) / sizeof(said[0]); ++i) {
        char a[1024];
        snprintf(a, sizeof(a), ARM " --dispersions mc_bad.txt --out mc_bad_out.csv %s", said[i][0]);
        CHECK(mc(a, err, sizeof(err)) == 2);
        CHECK_MSG(strncmp(err, said[i][1], strlen(said[i][1])) == 0, "'%s' is not '%s'", err, said[i][1]);
    }
    /* a directory the program may not write into (root may write anywhere: not checked) */
    if (geteuid() != 0) {
        CHECK(run("mkdir -p mc_ro_dir && chmod 555 mc_ro_dir", err, sizeof(err)) == 0);
        CHECK(mc(ARM " --dispersions mc_bad.txt --traj mc_ro_dir --out mc_bad_out.csv", err,
                 sizeof(err)) == 2);
        CHECK_MSG(strstr(err, "msd-mc: --traj mc_ro_dir: cannot create files in it") == err, "%s", err);
        CHECK(!tu_file_exists("mc_bad_out.csv"));
    }
}

/* Wide but safe distributions still sample exactly as before (the values of the formula, bit
 * for bit): the range check only refuses. */
static void wide_finite_dispersions_run(void)
{
    tu_write_text("mc_wide.txt", "seed 3\nruns 2\ndamping.1 set uniform -1e307 1e307\n"
                              "spring_theta0.1 set normal 0 1e306\n");
    char err[512];
    CHECK_MSG(mc(ARM " --dispersions mc_wide.txt --sample-only --out mc_wide.csv", err, sizeof(err)) == 0,
              "%s", err);
    memset(&other, 0, sizeof(other));
    CHECK(read_rows("mc_wide.csv", &other) && other.rows == 2);
    char f[64];
    field(other.row[0], 2, f, sizeof(f));
    const double v = atof(f);
    CHECK_MSG(isfinite(v) && fabs(v) <= 1e307 && v != 0.0, "%s", f);
}

/* An output that cannot be written (the file-size limit: EFBIG) is exit 1 with one line naming
 * the file; the old file stays. */
static void output_failure_is_one_line_and_keeps_the_old_file(void)
{
    tu_write_text("mc_big.csv", "old\n");
    char cmd[4096], err[512];
    snprintf(cmd, sizeof(cmd),
             "GCOV_PREFIX=$PWD/gcov_scratch sh -c \"trap '' XFSZ; ulimit -f 2; exec %s " CAMPAIGN
             " --out mc_big.csv\"", MSD_MC_EXE);
    CHECK(run(cmd, err, sizeof(err)) == 1);
    CHECK_MSG(strstr(err, "msd-mc: mc_big.csv: cannot write: File too large") == err, "'%s'", err);
    FILE *f = fopen("mc_stderr.txt", "r");
    int lines = 0;
    if (f != NULL) {
        char l[512];
        while (fgets(l, sizeof(l), f) != NULL) {
            lines += strncmp(l, "libgcov", 7) != 0; /* a coverage build's own complaints aside */
        }
        fclose(f);
    }
    CHECK_MSG(lines == 1, "%d lines", lines);
    memset(&other, 0, sizeof(other));
    CHECK(read_rows("mc_big.csv", &other) && other.rows == 0 && strcmp(other.header, "old\n") == 0);
    CHECK(!tu_file_exists("mc_big.csv.tmp"));
    snprintf(cmd, sizeof(cmd),
             "GCOV_PREFIX=$PWD/gcov_scratch sh -c \"trap '' XFSZ; ulimit -f 2; exec %s -o mc_big.csv "
             "mc_serial.csv\"", MSD_MC_MERGE_EXE);
    CHECK(run(cmd, err, sizeof(err)) == 1);
    CHECK_MSG(strstr(err, "msd-mc-merge: mc_big.csv: cannot write: File too large") == err, "'%s'", err);
    CHECK(!tu_file_exists("mc_big.csv.tmp"));
    CHECK(system("rm -rf gcov_scratch") == 0); /* lcov must not find those counters */
}

static double stat_of(const char *summary, const char *metric, int which)
{
    FILE *f = fopen(summary, "r");
    if (f == NULL) {
        return NAN;
    }
    char line[1024];
    double v = NAN;
    while (fgets(line, sizeof(line), f) != NULL) {
        if (strncmp(line, metric, strlen(metric)) == 0 && line[strlen(metric)] == ' ') {
            char *p = strchr(line, ')');
            p = p != NULL ? p + 1 : line + strlen(metric);
            double vals[9];
            int k = 0;
            while (k < 9) {
                char *end = NULL;
                vals[k] = strtod(p, &end);
                if (end == p) {
                    break;
                }
                p = end;
                ++k;
            }
            if (k == 9) {
                v = vals[which];
            }
            break;
        }
    }
    fclose(f);
    return v;
}

static int by_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

static void merge_tool_checks_sorts_and_summarises(void)
{
    char err[512], cmd[2048];
    /* statistics of the serial table, recomputed here */
    const int col = column(serial.header, "att_max_deg");
    CHECK(col > 0);
    double x[MAX_ROWS], mean = 0.0, var = 0.0;
    for (int i = 0; i < serial.rows; ++i) {
        char f[64];
        field(serial.row[i], col, f, sizeof(f));
        x[i] = atof(f);
        mean += x[i] / serial.rows;
    }
    for (int i = 0; i < serial.rows; ++i) {
        var += (x[i] - mean) * (x[i] - mean) / (serial.rows - 1);
    }
    qsort(x, (size_t)serial.rows, sizeof(double), by_double);
    const double h = 0.9 * (serial.rows - 1);
    const int lo = (int)h;
    const double p90 = x[lo] + (h - lo) * (x[lo + 1] - x[lo]);
    snprintf(cmd, sizeof(cmd), "%s mc_shard0.csv mc_shard1.csv mc_shard2.csv > mc_summary.txt",
             MSD_MC_MERGE_EXE);
    CHECK(run(cmd, err, sizeof(err)) == 0);
    /* columns: n mean std min p50 p90 p95 p99 max */
    CHECK(stat_of("mc_summary.txt", "att_max_deg", 0) == 24.0);
    CHECK_CLOSE(stat_of("mc_summary.txt", "att_max_deg", 1), mean, 1e-5, 0.0);
    CHECK_CLOSE(stat_of("mc_summary.txt", "att_max_deg", 2), sqrt(var), 1e-5, 0.0);
    CHECK_CLOSE(stat_of("mc_summary.txt", "att_max_deg", 3), x[0], 1e-5, 0.0);
    CHECK_CLOSE(stat_of("mc_summary.txt", "att_max_deg", 5), p90, 1e-5, 0.0);
    CHECK_CLOSE(stat_of("mc_summary.txt", "att_max_deg", 8), x[serial.rows - 1], 1e-5, 0.0);
    printf("  att_max_deg over 24 runs: mean %.4f deg, std %.4f, p90 %.4f, max %.4f\n", mean,
           sqrt(var), p90, x[serial.rows - 1]);
    /* JSON lines merge to the JSON lines file */
    CHECK(mc(CAMPAIGN " --shard 0/2 --out mc_j0.jsonl", err, sizeof(err)) == 0);
    CHECK(mc(CAMPAIGN " --shard 1/2 --out mc_j1.jsonl", err, sizeof(err)) == 0);
    snprintf(cmd, sizeof(cmd), "%s -o mc_jmerged.jsonl mc_j1.jsonl mc_j0.jsonl > mc_jsummary.txt && cmp -s mc_jmerged.jsonl mc_all.jsonl",
             MSD_MC_MERGE_EXE);
    CHECK(run(cmd, err, sizeof(err)) == 0);
    CHECK_CLOSE(stat_of("mc_jsummary.txt", "att_max_deg", 1), mean, 1e-5, 0.0);
    /* identical duplicates are dropped; --runs checks coverage */
    snprintf(cmd, sizeof(cmd), "%s --runs 0:24 mc_shard0.csv mc_shard1.csv mc_shard2.csv mc_shard1.csv > mc_summary.txt",
             MSD_MC_MERGE_EXE);
    CHECK(run(cmd, err, sizeof(err)) == 0);
    snprintf(cmd, sizeof(cmd), "%s --runs 0:24 mc_shard0.csv mc_shard2.csv > mc_summary.txt",
             MSD_MC_MERGE_EXE);
    CHECK(run(cmd, err, sizeof(err)) == 3);
    CHECK(strstr(err, "not exactly runs 0..23") != NULL);
    /* a different row for the same run, other columns, mixed formats: exit 2, no output */
    CHECK(mc(CAMPAIGN " --runs 0:8 --seed 2 --out mc_other_seed.csv", err, sizeof(err)) == 0);
    const char *bad[3][2] = {{"mc_shard0.csv mc_other_seed.csv", "run 0 differs"},
                             {"mc_shard0.csv mc_none.csv", "the columns differ"},
                             {"mc_shard0.csv mc_j0.jsonl", "CSV and JSON lines"}};
    for (int i = 0; i < 3; ++i) {
        remove("mc_m.csv");
        snprintf(cmd, sizeof(cmd), "%s -o mc_m.csv %s > mc_summary.txt", MSD_MC_MERGE_EXE, bad[i][0]);
        CHECK_MSG(run(cmd, err, sizeof(err)) == 2, "%s", bad[i][0]);
        CHECK_MSG(strstr(err, bad[i][1]) != NULL, "'%s' lacks '%s'", err, bad[i][1]);
        CHECK(!tu_file_exists("mc_m.csv"));
    }
    /* --stat of a dispersed parameter */
    snprintf(cmd, sizeof(cmd), "%s --stat mass.1 mc_serial.csv > mc_summary.txt", MSD_MC_MERGE_EXE);
    CHECK(run(cmd, err, sizeof(err)) == 0);
    const double m1 = stat_of("mc_summary.txt", "mass.1", 1);
    CHECK_MSG(m1 > 12.0 * 0.95 && m1 < 12.0 * 1.05, "mass.1 mean %g", m1);
}

static void sample_only_writes_the_design(void)
{
    char err[512];
    CHECK(mc(CAMPAIGN " --sample-only --out mc_design.csv", err, sizeof(err)) == 0);
    memset(&other, 0, sizeof(other));
    CHECK(read_rows("mc_design.csv", &other) && other.rows == 24);
    CHECK(strncmp(other.header, "run,seed,mass.1,mass.2,", 23) == 0);
    /* the sampled values are those of the simulated campaign */
    const int c1 = column(other.header, "control.wn.3"), c2 = column(serial.header, "control.wn.3");
    char a[64], b[64];
    field(other.row[5], c1, a, sizeof(a));
    field(serial.row[5], c2, b, sizeof(b));
    CHECK(c1 > 0 && c2 > 0 && strcmp(a, b) == 0);
}


#define TREE MODELS "/two_arm_spacecraft.urdf"

/* Counts the lines of mc_stderr.txt (a coverage build's complaints aside). */
static int stderr_lines(void)
{
    FILE *f = fopen("mc_stderr.txt", "r");
    int lines = 0;
    if (f != NULL) {
        char l[512];
        while (fgets(l, sizeof(l), f) != NULL) {
            lines += strncmp(l, "libgcov", 7) != 0 && strncmp(l, "profiling:", 10) != 0;
        }
        fclose(f);
    }
    return lines;
}

/* The two-arm spacecraft (a tree): parameters of named joints and bodies are the parameters of
 * their indices (same columns, same draws); a campaign on it runs; a run whose sample is the
 * nominal model is msd-sim's trajectory byte for byte (the sampled model is built as the
 * nominal tree, not as a chain). */
static void tree_dispersions_by_name_are_those_by_index(void)
{
    tu_write_text("mc_tree.scn", "angular_velocity 0 0 0.01\n"
                                 "control natural 1.0 0.9\n"
                                 "control point 0.2 move 0.1 0 0 0 0 0 0 0 0.3 0 0 0\n"
                                 "force right_wrist_roll_link 0 0.5  0 0 0  0 1 0\n");
    tu_write_text("mc_tree_names.txt", "seed 99\nruns 4\n"
                                       "theta.left_elbow_pitch add uniform -0.01 0.01\n"
                                       "mass.right_wrist_roll_link rel uniform -0.05 0.05\n"
                                       "control.wn.right_elbow_pitch rel uniform -0.1 0.1\n"
                                       "point.1.right_elbow_pitch add normal 0 0.01\n"
                                       "b.right_shoulder_yaw.x add uniform -0.001 0.001\n"
                                       "inertia.bus.scale rel uniform -0.02 0.02\n");
    tu_write_text("mc_tree_index.txt", "seed 99\nruns 4\n"
                                       "theta.3 add uniform -0.01 0.01\n"
                                       "mass.12 rel uniform -0.05 0.05\n"
                                       "control.wn.9 rel uniform -0.1 0.1\n"
                                       "point.1.9 add normal 0 0.01\n"
                                       "b.7.x add uniform -0.001 0.001\n"
                                       "inertia.0.scale rel uniform -0.02 0.02\n");
    char err[512], cmd[2048];
    CHECK(mc(TREE " --scenario mc_tree.scn --dispersions mc_tree_names.txt --sample-only --out "
                  "mc_tree_sn.csv",
             err, sizeof(err)) == 0);
    CHECK(mc(TREE " --scenario mc_tree.scn --dispersions mc_tree_index.txt --sample-only --out "
                  "mc_tree_si.csv",
             err, sizeof(err)) == 0);
    CHECK_MSG(run("cmp -s mc_tree_sn.csv mc_tree_si.csv", err, sizeof(err)) == 0,
              "the design by names is not the design by indices");
    memset(&other, 0, sizeof(other));
    CHECK(read_rows("mc_tree_sn.csv", &other) && other.rows == 4);
    CHECK_MSG(strcmp(other.header, "run,seed,theta.3,mass.12,control.wn.9,point.1.9,b.7.x,"
                                   "inertia.0.scale\n") == 0,
              "header '%s'", other.header);
    /* the campaign runs: every run ok, the left elbow starting where its draw put it */
    CHECK(mc(TREE " --scenario mc_tree.scn --dispersions mc_tree_names.txt --t-end 1 --quiet "
                  "--out mc_tree.csv",
             err, sizeof(err)) == 0);
    CHECK_MSG(stderr_lines() == 0, "stderr: %s", err);
    memset(&other, 0, sizeof(other));
    CHECK(read_rows("mc_tree.csv", &other) && other.rows == 4);
    const int cs = column(other.header, "status"), ct = column(other.header, "theta_9");
    CHECK(cs > 0 && ct > 0);
    for (int i = 0; i < other.rows; ++i) {
        char st[64], th[64];
        field(other.row[i], cs, st, sizeof(st));
        field(other.row[i], ct, th, sizeof(th));
        CHECK_MSG(strcmp(st, "ok") == 0, "run %d: %s", i, st);
        CHECK_MSG(atof(th) > 0.05, "run %d: theta_9 %s", i, th); /* toward its set point 0.3 */
    }
    /* a sample equal to the nominal (1 + 1e-300 rounds to 1): msd-sim's run, byte for byte */
    tu_write_text("mc_tree_nominal.txt", "seed 1\nruns 1\n"
                                         "mass.right_wrist_roll_link rel uniform -1e-300 1e-300\n");
    CHECK(run("mkdir -p mc_tree_traj && rm -f mc_tree_traj/*", err, sizeof(err)) == 0);
    CHECK(mc(TREE " --scenario mc_tree.scn --dispersions mc_tree_nominal.txt --t-end 1 "
                  "--traj mc_tree_traj --quiet --out mc_tree_nominal.csv",
             err, sizeof(err)) == 0);
    snprintf(cmd, sizeof(cmd), "%s %s --scenario mc_tree.scn --t-end 1 --out mc_tree_sim.csv",
             MSD_SIM_EXE, TREE);
    CHECK(run(cmd, err, sizeof(err)) == 0);
    CHECK_MSG(run("cmp -s mc_tree_traj/run_000000.csv mc_tree_sim.csv", err, sizeof(err)) == 0,
              "the tree run's trajectory is not msd-sim's");
}

/* The gripper's <mimic>: one warning line on stderr (even with --quiet), or with --mimic-error
 * bad input; a dispersion of a prismatic finger by its joint name runs. Bad names are located
 * errors. */
static void gripper_warning_and_bad_names(void)
{
    tu_write_text("mc_grip.scn", "control natural 10 1\n"
                                 "control point 0.1 move 0 0 0 0.2 0 0 0 0.02 0.02\n");
    tu_write_text("mc_grip.txt", "seed 5\nruns 3\n"
                                 "theta.finger_joint1 add uniform 0 0.01\n"
                                 "mass.left_finger rel uniform -0.1 0.1\n"
                                 "control.wn.finger_joint2 rel uniform -0.1 0.1\n");
    char err[512];
    CHECK(mc(MODELS "/arm7_gripper.urdf --scenario mc_grip.scn --dispersions mc_grip.txt "
                    "--t-end 1 --quiet --out mc_grip.csv",
             err, sizeof(err)) == 0);
    CHECK_MSG(strstr(err, "msd-mc: warning: ") == err &&
                  strstr(err, "'finger_joint2' mimics joint 'finger_joint1'") != NULL,
              "'%s'", err);
    CHECK(stderr_lines() == 1);
    memset(&other, 0, sizeof(other));
    CHECK(read_rows("mc_grip.csv", &other) && other.rows == 3);
    CHECK(strncmp(other.header, "run,seed,status,error,theta.8,mass.8,control.wn.9,", 50) == 0);
    const int ct = column(other.header, "theta_8"), cs = column(other.header, "status");
    for (int i = 0; i < other.rows; ++i) {
        char st[64], th[64];
        field(other.row[i], cs, st, sizeof(st));
        field(other.row[i], ct, th, sizeof(th));
        CHECK_MSG(strcmp(st, "ok") == 0 && fabs(atof(th) - 0.02) < 0.003, "run %d: %s %s m", i,
                  st, th);
    }
    remove("mc_grip.csv");
    CHECK(mc(MODELS "/arm7_gripper.urdf --mimic-error --scenario mc_grip.scn --dispersions "
                    "mc_grip.txt --out mc_grip.csv",
             err, sizeof(err)) == 2);
    CHECK_MSG(strstr(err, "arm7_gripper.urdf:") != NULL && strstr(err, "mimic") != NULL, "'%s'", err);
    CHECK(stderr_lines() == 1 && !tu_file_exists("mc_grip.csv"));
    const struct {
        const char *text, *expect;
    } cases[] = {
        {"seed 1\ntheta.no_such_joint add uniform 0 1\n",
         "2: 'theta.no_such_joint': no joint named 'no_such_joint' in the model (joints 1..12"},
        {"seed 1\n\nmass.left_mount rel uniform 0 1\n",
         "3: 'mass.left_mount': no body named 'left_mount'"},
        {"seed 1\ncom.left_elbow_pitch.x add uniform 0 1\n",
         "2: 'com.left_elbow_pitch.x': no body named 'left_elbow_pitch'"},
        {"seed 1\npoint.1.bus add uniform 0 1\n", "2: 'point.1.bus': no joint named 'bus'"},
        {"seed 1\ncontrol.zeta.right_wrist_roll_link rel uniform 0 1\n",
         "2: 'control.zeta.right_wrist_roll_link': no joint named"},
        {"seed 1\ntheta.left_elbow_pitch add uniform 0 1\ntheta.3 add uniform 0 1\n",
         "3: 'theta.3' is already dispersed at line 2"},
        {"seed 1\nmass.13 rel uniform 0 1\n", "2: 'mass.13': body must be 0..12, a link name or *"},
    };
    for (size_t i = 0; i < sizeof(cases) / sizeof(cases[0]); ++i) {
        tu_write_text("mc_bad.txt", cases[i].text);
        remove("mc_bad_out.csv");
        char want[256];
        const int rc = mc(TREE " --scenario mc_tree.scn --dispersions mc_bad.txt --out mc_bad_out.csv",
                          err, sizeof(err));
        snprintf(want, sizeof(want), "mc_bad.txt:%s", cases[i].expect);
        CHECK_MSG(rc == 2, "case %zu: exit %d (%s)", i, rc, err);
        CHECK_MSG(strncmp(err, want, strlen(want)) == 0, "case %zu: message '%s' is not '%s...'",
                  i, err, want);
        CHECK_MSG(stderr_lines() == 1, "case %zu: not one line", i);
        CHECK_MSG(!tu_file_exists("mc_bad_out.csv") && !tu_file_exists("mc_bad_out.csv.tmp"),
                  "case %zu: an output file was left", i);
    }
    /* a bad name in the base scenario: its file and line */
    tu_write_text("mc_bad.scn", "angular_velocity 0 0 0.01\nforce no_such_link 0 1 0 0 0 0 1 0\n");
    tu_write_text("mc_bad.txt", "seed 1\nruns 1\n");
    CHECK(mc(TREE " --scenario mc_bad.scn --dispersions mc_bad.txt --out mc_bad_out.csv", err,
             sizeof(err)) == 2);
    CHECK_MSG(strstr(err, "mc_bad.scn:2: 'force': no body named 'no_such_link'") == err, "'%s'", err);
    CHECK(!tu_file_exists("mc_bad_out.csv"));
}


/* The end-effector error walks link n's ancestors only, prismatic slides included: with the
 * joints held (a 1e-12 N m torque limit) and a set point on the other arm only, ee_err is 0;
 * a set point of 0.02 m on the gripper's last finger (link n, prismatic) gives ee_err 0.02 m. */
static void end_effector_error_follows_the_tree(void)
{
    tu_write_text("mc_ee.txt", "seed 1\nruns 1\nmass.0 rel uniform -1e-300 1e-300\n");
    tu_write_text("mc_ee.scn", "control natural 1 1\ncontrol limits 1e-12 inf inf\n"
                               "control point 0.1 step 0.3 0.2 0.1 0.4 0.5 0.6 0 0 0 0 0 0\n");
    char err[512], v[64];
    CHECK(mc(TREE " --scenario mc_ee.scn --dispersions mc_ee.txt --t-end 0.5 --quiet --out "
                  "mc_ee.csv",
             err, sizeof(err)) == 0);
    memset(&other, 0, sizeof(other));
    CHECK(read_rows("mc_ee.csv", &other) && other.rows == 1);
    field(other.row[0], column(other.header, "theta_err"), v, sizeof(v));
    CHECK_MSG(fabs(atof(v) - 0.6) < 1e-9, "theta_err %s", v);
    field(other.row[0], column(other.header, "ee_err"), v, sizeof(v));
    CHECK_MSG(fabs(atof(v)) < 1e-12, "ee_err %s (the left arm moved the right hand?)", v);
    tu_write_text("mc_ee.scn", "control natural 1 1\ncontrol limits 1e-12 inf inf\n"
                               "control point 0.1 step 0 0 0 0 0 0 0 0 0.02\n");
    CHECK(mc(MODELS "/arm7_gripper.urdf --scenario mc_ee.scn --dispersions mc_ee.txt --t-end 0.5 "
                    "--quiet --out mc_ee.csv",
             err, sizeof(err)) == 0);
    memset(&other, 0, sizeof(other));
    CHECK(read_rows("mc_ee.csv", &other) && other.rows == 1);
    field(other.row[0], column(other.header, "ee_err"), v, sizeof(v));
    CHECK_MSG(fabs(atof(v) - 0.02) < 1e-9, "ee_err %s (the finger's slide: 0.02 m)", v);
}

int main(void)
{
    /* its files go to its own directory, wherever it is started from */
    if (tu_enter_work_dir(MSD_MC_WORK_DIR, 0) != 0) {
        return 1;
    }
    setup();
    RUN(help_and_usage);
    RUN(shards_and_ranges_together_equal_the_serial_campaign_bit_for_bit);
    RUN(run_k_alone_reproduces_its_row);
    RUN(without_dispersions_a_run_is_exactly_msd_sim);
    RUN(unphysical_samples_and_failures_are_rows_with_their_status);
    RUN(bad_dispersion_files_exit_2_with_a_located_line_and_no_output);
    RUN(merge_tool_checks_sorts_and_summarises);
    RUN(sample_only_writes_the_design);
    RUN(wide_finite_dispersions_run);
    RUN(output_failure_is_one_line_and_keeps_the_old_file);
    RUN(tree_dispersions_by_name_are_those_by_index);
    RUN(gripper_warning_and_bad_names);
    RUN(end_effector_error_follows_the_tree);
    return TU_RESULT();
}
#endif
