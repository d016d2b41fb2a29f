/* test_msd_sim.c - msd-sim end to end: exit codes, CSV header and row count, momentum constant
 * under internal torques only, every class of bad input with a one-line message naming the
 * file and line, and no half-written output file; trees with prismatic joints, bodies and
 * joints by name, the URDF loader's warnings. Runs the built program (MSD_SIM_EXE). */
#define _POSIX_C_SOURCE 200809L
#include "test_files.h"

#include <stdlib.h>
#include <sys/wait.h>

#ifndef MSD_SIM_EXE
#error "MSD_SIM_EXE must name the msd-sim executable"
#endif
#define MODELS MSD_TEST_DATA_DIR "/../models"

/* Runs msd-sim with args; returns the exit status, stderr in err (first line kept). */
static int run(const char *args, char *err, size_t size)
{
    char cmd[4096];
    snprintf(cmd, sizeof(cmd), "%s %s", MSD_SIM_EXE, args);
    return tu_run_tool(cmd, "sim_stdout.txt", "sim_stderr.txt", err, size);
}

/* Reads a CSV: the number of columns of the header, the data rows, and the values of the first
 * and last rows (up to 128 columns). */
static int read_csv(const char *path, int *cols, int *rows, double first[128], double last[128],
                    char *header, size_t hsize)
{
    FILE *f = fopen(path, "r");
    if (f == NULL) {
        return 0;
    }
    static char line[16384];
    *rows = 0;
    *cols = 0;
    if (fgets(line, sizeof(line), f) == NULL) {
        fclose(f);
        return 0;
    }
    size_t hl = strlen(line);
    hl = hl < hsize ? hl : hsize - 1;
    memcpy(header, line, hl);
    header[hl] = '\0';
    *cols = 1;
    for (const char *p = line; *p; ++p) {
        *cols += *p == ',';
    }
    while (fgets(line, sizeof(line), f) != NULL) {
        double *dst = *rows == 0 ? first : last;
        char *p = line;
        for (int c = 0; c < *cols && c < 128; ++c) {
            dst[c] = strtod(p, &p);
            if (*p == ',') {
                ++p;
            }
        }
        ++(*rows);
    }
    if (*rows == 1) {
        memcpy(last, first, sizeof(double) * 128);
    }
    fclose(f);
    return 1;
}

static void help_and_usage(void)
{
    char err[512];
    CHECK(run("--help", err, sizeof(err)) == 0);
    CHECK(run("", err, sizeof(err)) == 2);
}

static void free_floating_arm_runs_and_conserves_momentum(void)
{
    tu_write_text("sim_scenario.txt",
               "# a free-floating arm moved by its joint controller\n"
               "angular_velocity 0.01 -0.02 0.005\n"
               "thetadot 0.05 0 0 0 0 0 0.02\n"
               "control natural 0.8 0.9\n"
               "control limits 50 0.2 0.1\n"
               "control point 0.5 move 0.3 -0.2 0.1 0.4 0 0.2 -0.1\n");
    remove("sim_out.csv");
    char err[512];
    const int rc = run(MODELS "/free_floating_7dof.urdf --scenario sim_scenario.txt --dt 0.01 "
                              "--t-end 3 --out sim_out.csv",
                       err, sizeof(err));
    CHECK_MSG(rc == 0, "exit %d: %s", rc, err);
    int cols, rows;
    static double first[128], last[128];
    char header[4096];
    CHECK(read_csv("sim_out.csv", &cols, &rows, first, last, header, sizeof(header)));
    CHECK_MSG(cols == 14 + 3 * 7 + 7, "%d columns", cols);
    CHECK_MSG(rows == 301, "%d rows", rows);
    CHECK(strncmp(header, "t,x,y,z,qw,qx,qy,qz,vx,vy,vz,wx,wy,wz,theta_1,", 46) == 0);
    CHECK(strstr(header, ",energy,px,py,pz,hx,hy,hz") != NULL);
    CHECK_CLOSE(last[0], 3.0, 1e-9, 1.0);
    /* momentum: the controller's torques are internal */
    const int p0 = 14 + 3 * 7 + 1;
    for (int i = 0; i < 6; ++i) {
        CHECK_CLOSE(first[p0 + i], last[p0 + i], 1e-9, 1.0);
    }
    /* the arm moved toward the set point: joint 4 from 0 to near 0.4 */
    CHECK(last[14 + 3] > 0.2);
    CHECK(!tu_file_exists("sim_out.csv.tmp"));
}

static void example_models_run_with_rk45(void)
{
    const char *models[3] = {"four_body", "free_floating_7dof", "grapple_13"};
    for (int i = 0; i < 3; ++i) {
        char args[1024], err[512];
        snprintf(args, sizeof(args),
                 MODELS "/%s.urdf --integrator rk45 --tol 1e-9 --t-end 1 --dt 0.1 --out sim_rk45.csv",
                 models[i]);
        remove("sim_rk45.csv");
        CHECK_MSG(run(args, err, sizeof(err)) == 0, "%s: %s", models[i], err);
        int cols, rows;
        static double first[128], last[128];
        char header[4096];
        CHECK(read_csv("sim_rk45.csv", &cols, &rows, first, last, header, sizeof(header)));
        CHECK(rows == 11);
        CHECK(strstr(header, "rk45_err") != NULL);
    }
}

typedef struct bad_case {
    const char *scenario; /* NULL: no scenario file */
    const char *args;     /* after the model */
    const char *model;
    const char *expect;   /* substring of the one-line message */
} bad_case;

static void bad_input_gets_exit_2_a_located_message_and_no_output(void)
{
    const bad_case cases[] = {
        {NULL, "--dt 0", "free_floating_7dof", "--dt needs a finite positive decimal number"},
        {NULL, "--dt nan", "free_floating_7dof", "--dt"},
        {NULL, "--integrator rk3", "free_floating_7dof", "rk4 or rk45"},
        {NULL, "--tol 1e-9", "free_floating_7dof", "--tol needs --integrator rk45"},
        {NULL, "--bogus", "free_floating_7dof", "unknown or incomplete option"},
        {NULL, "--max-substeps 0 --integrator rk45", "free_floating_7dof", "--max-substeps"},
        {NULL, "", "does_not_exist", "does_not_exist.urdf"},
        {NULL, "--scenario no_such_scenario.txt", "free_floating_7dof", "no_such_scenario.txt"},
        {"theta 1 2\n", "", "free_floating_7dof", "sim_bad.txt:1: 'theta' takes 7 values, got 2"},
        {"# ok\n\nfrobnicate 1\n", "", "free_floating_7dof", "sim_bad.txt:3: unknown keyword"},
        {"position 1 2 x\n", "", "free_floating_7dof", "sim_bad.txt:1: malformed number"},
        {"velocity 1 inf 0\n", "", "free_floating_7dof", "sim_bad.txt:1: 'velocity': values must be finite"},
        {"# a zero quaternion is reported at its own line\nattitude 0 0 0 0\n", "",
         "free_floating_7dof", "sim_bad.txt:2: attitude quaternion is zero"},
        /* numbers are decimal: no hexadecimal float, no nan, no "infinity" */
        {"position 0x1p0 0 0\n", "", "free_floating_7dof", "sim_bad.txt:1: malformed number"},
        {"velocity nan 0 0\n", "", "free_floating_7dof", "sim_bad.txt:1: malformed number"},
        {"velocity infinity 0 0\n", "", "free_floating_7dof", "sim_bad.txt:1: malformed number"},
        {"control limits 0x10 1 1\n", "", "free_floating_7dof", "sim_bad.txt:1: 'control': malformed number"},
        {"force 1 0 0x1p1 0 0 0 1 0 0\n", "", "free_floating_7dof", "sim_bad.txt:1: malformed number"},
        {NULL, "--dt 0x1p-7", "free_floating_7dof", "--dt needs a finite positive decimal number"},
        {NULL, "--t-end 0X10", "free_floating_7dof", "--t-end needs a finite positive decimal number"},
        {NULL, "--print-every 1e-1x", "free_floating_7dof", "--print-every needs"},
        {NULL, "--tol 0x1p-20 --integrator rk45", "free_floating_7dof", "--tol"},
        /* an option that would change nothing is refused, as --tol without rk45 */
        {NULL, "--max-substeps 4", "free_floating_7dof", "--max-substeps needs --integrator rk45 --tol"},
        {NULL, "--max-substeps 4 --integrator rk45", "free_floating_7dof",
         "--max-substeps needs --integrator rk45 --tol"},
        /* step counts: checked before any conversion; at most 10^9 steps */
        {NULL, "--dt 1e-9 --t-end 1e10", "free_floating_7dof", "more than the maximum of 1000000000"},
        {NULL, "--dt 1e-300 --t-end 1e300", "free_floating_7dof", "more than the maximum of 1000000000"},
        {NULL, "--dt 1 --t-end 1000000001", "free_floating_7dof", "more than the maximum of 1000000000"},
        {"force 9 0 1 0 0 0 1 0 0\n", "", "free_floating_7dof", "sim_bad.txt:1: body must be"},
        {"force 1 2 1 0 0 0 1 0 0\n", "", "free_floating_7dof", "T1 > T0"},
        {"control limits 0 1 1\n", "", "free_floating_7dof", "limits must be > 0"},
        {"control point 1 jump 0 0 0 0 0 0 0\n", "", "free_floating_7dof", "step or move"},
        {"control point 2 move 0 0 0 0 0 0 0\ncontrol point 1 move 0 0 0 0 0 0 0\n", "",
         "free_floating_7dof", "sim_bad.txt:2: 'control point': times must increase"},
        {"control natural 1 0.5 8\n", "", "free_floating_7dof", "joint must be 1..n"},
        {"form elliptic\n", "", "free_floating_7dof", "paper or orbit"},
        {"rates magic\n", "", "free_floating_7dof", "auto, cholesky or articulated"},
    };
    for (size_t i = 0; i < sizeof(cases) / sizeof(cases[0]); ++i) {
        const bad_case *c = &cases[i];
        char args[2048], err[512];
        if (c->scenario != NULL) {
            tu_write_text("sim_bad.txt", c->scenario);
        }
        snprintf(args, sizeof(args), "%s/%s.urdf %s %s --out sim_bad.csv", MODELS, c->model,
                 c->scenario != NULL ? "--scenario sim_bad.txt" : "", c->args);
        remove("sim_bad.csv");
        const int rc = run(args, err, sizeof(err));
        CHECK_MSG(rc == 2, "case %zu: exit %d (%s)", i, rc, err);
        CHECK_MSG(strstr(err, c->expect) != NULL, "case %zu: message '%s' lacks '%s'", i, err,
                  c->expect);
        CHECK_MSG(strchr(err, '\n') == NULL || strchr(err, '\n')[1] == '\0', "case %zu: not one line", i);
        CHECK_MSG(!tu_file_exists("sim_bad.csv") && !tu_file_exists("sim_bad.csv.tmp"),
                  "case %zu: an output file was left", i);
    }
    /* a malformed URDF: the parser's message names the file and the line */
    tu_write_text("sim_bad.urdf", "<robot name=\"r\">\n  <link name=\"base\">\n    <inertial>\n"
                               "      <mass value=\"-1\"/>\n");
    char err[512];
    CHECK(run("sim_bad.urdf --out sim_bad.csv", err, sizeof(err)) == 2);
    CHECK_MSG(strstr(err, "sim_bad.urdf:") != NULL, "message '%s'", err);
    CHECK(!tu_file_exists("sim_bad.csv"));
}

/* A run that fails part-way (a step so large the motion diverges) exits 1 and leaves no file. */
static void failed_run_leaves_no_output(void)
{
    tu_write_text("sim_spin.txt", "angular_velocity 0 0 50\nthetadot 40 -40 40 -40 40 -40 40\n");
    remove("sim_fail.csv");
    char err[512];
    const int rc = run(MODELS "/free_floating_7dof.urdf --scenario sim_spin.txt --dt 5 "
                              "--t-end 1000 --out sim_fail.csv",
                       err, sizeof(err));
    CHECK_MSG(rc == 1, "exit %d", rc);
    CHECK(strstr(err, "failed") != NULL);
    CHECK(!tu_file_exists("sim_fail.csv") && !tu_file_exists("sim_fail.csv.tmp"));
}

/* The first data row of a CSV file into v (up to 128 columns); the number of data rows. */
static int first_row(const char *path, double v[128])
{
    int cols, rows;
    static double last[128];
    char header[4096];
    if (!read_csv(path, &cols, &rows, v, last, header, sizeof(header))) {
        return -1;
    }
    return rows;
}

/* attitude 1e300 1e300 0 0 (whose sum of squares overflows) and 1e-300 0 0 0 (underflows) are
 * normalised exactly as their scaled versions; the schedule's edge cases run. */
static void extreme_attitudes_and_schedules_run(void)
{
    char err[512];
    static double v[128];
    tu_write_text("sim_att.txt", "attitude 1e300 1e300 0 0\n");
    CHECK_MSG(run(MODELS "/four_body.urdf --scenario sim_att.txt --t-end 0.01 --out sim_att.csv",
                  err, sizeof(err)) == 0, "%s", err);
    CHECK(first_row("sim_att.csv", v) == 2);
    CHECK_CLOSE(v[4], sqrt(0.5), 1e-14, 1.0);
    CHECK_CLOSE(v[5], sqrt(0.5), 1e-14, 1.0);
    CHECK(v[6] == 0.0 && v[7] == 0.0);
    tu_write_text("sim_att.txt", "attitude -1e-300 0 0 0\n");
    CHECK(run(MODELS "/four_body.urdf --scenario sim_att.txt --t-end 0.01 --out sim_att.csv", err,
              sizeof(err)) == 0);
    CHECK(first_row("sim_att.csv", v) == 2 && v[4] == -1.0 && v[5] == 0.0);
    /* t_end far below dt: one step of t_end (before: no step, t_end never reached) */
    CHECK(run(MODELS "/four_body.urdf --t-end 1e-12 --out sim_att.csv", err, sizeof(err)) == 0);
    int cols, rows;
    static double first[128], last[128];
    char header[4096];
    CHECK(read_csv("sim_att.csv", &cols, &rows, first, last, header, sizeof(header)));
    CHECK_MSG(rows == 2 && last[0] == 1e-12, "%d rows, last t %g", rows, last[0]);
    /* a row stride beyond any count: the rows at 0 and t_end (no overflowing conversion) */
    CHECK(run(MODELS "/four_body.urdf --t-end 1 --print-every 1e300 --out sim_att.csv", err,
              sizeof(err)) == 0);
    CHECK(read_csv("sim_att.csv", &cols, &rows, first, last, header, sizeof(header)));
    CHECK_MSG(rows == 2 && last[0] == 1.0, "%d rows", rows);
    /* "-" is the standard output */
    CHECK(run(MODELS "/four_body.urdf --t-end 0.05 --out -", err, sizeof(err)) == 0);
    CHECK(read_csv("sim_stdout.txt", &cols, &rows, first, last, header, sizeof(header)) && rows == 6);
}

/* Counts the lines of a file (a coverage build's "libgcov profiling error" lines aside). */
static int count_lines(const char *path)
{
    FILE *f = fopen(path, "r");
    int lines = 0;
    if (f != NULL) {
        char l[1024];
        while (fgets(l, sizeof(l), f) != NULL) {
            lines += strncmp(l, "libgcov", 7) != 0 && strncmp(l, "profiling:", 10) != 0;
        }
        fclose(f);
    }
    return lines;
}

/* A row that cannot be computed and an output that cannot be written: exit 1 with exactly one
 * line on stderr saying what failed (before: exit 1 and nothing). The file limit (ulimit -f,
 * SIGXFSZ ignored) makes the writes fail with EFBIG; the old file is kept. */
static void failures_are_one_line_on_stderr(void)
{
    char err[512];
    tu_write_text("sim_vel.txt", "velocity 1e200 0 0\n");
    remove("sim_vel.csv");
    CHECK(run(MODELS "/four_body.urdf --scenario sim_vel.txt --out sim_vel.csv", err, sizeof(err)) == 1);
    CHECK_MSG(strstr(err, "the row at t = 0 s cannot be computed: MSD_ERR_NONFINITE") != NULL, "'%s'", err);
    CHECK(count_lines("sim_stderr.txt") == 1);
    CHECK(!tu_file_exists("sim_vel.csv") && !tu_file_exists("sim_vel.csv.tmp"));
    tu_write_text("sim_big.csv", "old\n");
    char cmd[2048];
    snprintf(cmd, sizeof(cmd),
             /* (a coverage build's counters, cut by the limit too, go to a scratch directory) */
             "GCOV_PREFIX=$PWD/gcov_scratch sh -c \"trap '' XFSZ; ulimit -f 8; exec %s %s/four_body.urdf --t-end 100 --out sim_big.csv\" "
             "2> sim_stderr.txt > sim_stdout.txt",
             MSD_SIM_EXE, MODELS);
    const int rc = system(cmd);
    CHECK(system("rm -rf gcov_scratch") == 0); /* lcov must not find those counters */
    CHECK_MSG(WIFEXITED(rc) && WEXITSTATUS(rc) == 1, "status %d", rc);
    FILE *f = fopen("sim_stderr.txt", "r");
    err[0] = '\0';
    if (f != NULL) {
        if (fgets(err, (int)sizeof(err), f) == NULL) {
            err[0] = '\0';
        }
        fclose(f);
    }
    CHECK_MSG(strstr(err, "msd-sim: sim_big.csv: cannot write: File too large") == err, "'%s'", err);
    CHECK(count_lines("sim_stderr.txt") == 1);
    CHECK(count_lines("sim_big.csv") == 1 && !tu_file_exists("sim_big.csv.tmp"));
}


/* The two-arm spacecraft (a tree: two 6-joint arms on the bus): a scenario that names its
 * joints and bodies runs, twice to the same bytes, and to the same bytes as the scenario with
 * the indices the names stand for (the loader's LINK ORDER: the left arm's joints 1..6, the
 * right arm's 7..12); the momentum changes by the impulse of the external force alone. */
static void tree_scenario_by_names_is_the_scenario_by_indices(void)
{
    tu_write_text("sim_tree_names.txt",
                  "angular_velocity 0 0 0.01\n"
                  "control natural 1.0 0.9\n"
                  "control natural 2.0 1.0 right_elbow_pitch\n"
                  "control limits 20 0.5 1 left_shoulder_yaw\n"
                  "control point 0.2 move 0.1 0 0 0 0 0 0 0 0.3 0 0 0\n"
                  "force right_wrist_roll_link 0 0.5  0 0 0  0 1 0\n"
                  "couple bus 0 0.3  0 0 0.5\n");
    tu_write_text("sim_tree_index.txt",
                  "angular_velocity 0 0 0.01\n"
                  "control natural 1.0 0.9\n"
                  "control natural 2.0 1.0 9\n"
                  "control limits 20 0.5 1 1\n"
                  "control point 0.2 move 0.1 0 0 0 0 0 0 0 0.3 0 0 0\n"
                  "force 12 0 0.5  0 0 0  0 1 0\n"
                  "couple 0 0 0.3  0 0 0.5\n");
    char err[512];
    const char *runs[3][2] = {{"sim_tree_names.txt", "sim_tree_a.csv"},
                              {"sim_tree_names.txt", "sim_tree_b.csv"},
                              {"sim_tree_index.txt", "sim_tree_c.csv"}};
    for (int i = 0; i < 3; ++i) {
        char args[1024];
        snprintf(args, sizeof(args),
                 MODELS "/two_arm_spacecraft.urdf --scenario %s --dt 0.01 --t-end 1 --out %s",
                 runs[i][0], runs[i][1]);
        remove(runs[i][1]);
        const int rc = run(args, err, sizeof(err));
        CHECK_MSG(rc == 0, "exit %d: %s", rc, err);
        CHECK_MSG(count_lines("sim_stderr.txt") == 0, "stderr: %s", err);
    }
    CHECK_MSG(tu_run_tool("cmp -s sim_tree_a.csv sim_tree_b.csv", "sim_cmp.txt", "sim_cmp_err.txt",
                          err, sizeof(err)) == 0,
              "two runs of one scenario differ");
    CHECK_MSG(tu_run_tool("cmp -s sim_tree_a.csv sim_tree_c.csv", "sim_cmp.txt", "sim_cmp_err.txt",
                          err, sizeof(err)) == 0,
              "the scenario by names is not the scenario by indices");
    int cols, rows;
    static double first[128], last[128];
    char header[4096];
    CHECK(read_csv("sim_tree_a.csv", &cols, &rows, first, last, header, sizeof(header)));
    CHECK_MSG(cols == 14 + 3 * 12 + 7, "%d columns", cols);
    CHECK_MSG(rows == 101, "%d rows", rows);
    /* the right elbow (joint 9) moved to its set point 0.3 rad, the left arm's joint 1 too */
    CHECK_MSG(last[14 + 8] > 0.1, "theta_9 %g", last[14 + 8]);
    CHECK_MSG(last[14 + 0] > 0.01, "theta_1 %g", last[14 + 0]);
    /* 1 N for 0.5 s on the wrist (the couple adds no linear momentum, the joint torques are
     * internal): |dP| = 0.5 N s to the wrist's small turn in 0.5 s */
    const int p0 = 14 + 3 * 12 + 1;
    const double dp[3] = {last[p0] - first[p0], last[p0 + 1] - first[p0 + 1],
                          last[p0 + 2] - first[p0 + 2]};
    const double dpn = sqrt(dp[0] * dp[0] + dp[1] * dp[1] + dp[2] * dp[2]);
    CHECK_MSG(fabs(dpn - 0.5) < 0.01, "|dP| = %g N s", dpn);
}

/* The 7-joint arm with a prismatic two-finger gripper: the second finger's <mimic> is a
 * warning, one line on stderr naming both joints (the run goes on); --mimic-error makes it
 * bad input. A finger is position-controlled in metres, by its joint name. */
static void prismatic_gripper_runs_and_its_mimic_is_a_warning(void)
{
    tu_write_text("sim_grip.txt", "control natural 10 1\n"
                                  "control natural 12 1 finger_joint1\n"
                                  "control point 0.1 move 0 0 0 0.2 0 0 0 0.02 0.02\n"
                                  "force left_finger 0 0.5  0 0 0  0 0.01 0\n");
    remove("sim_grip.csv");
    char err[512];
    int rc = run(MODELS "/arm7_gripper.urdf --scenario sim_grip.txt --t-end 2 --out sim_grip.csv",
                 err, sizeof(err));
    CHECK_MSG(rc == 0, "exit %d: %s", rc, err);
    CHECK_MSG(strstr(err, "msd-sim: warning: ") == err && strstr(err, "arm7_gripper.urdf:") &&
                  strstr(err, "'finger_joint2' mimics joint 'finger_joint1'") != NULL,
              "'%s'", err);
    CHECK(count_lines("sim_stderr.txt") == 1);
    int cols, rows;
    static double first[128], last[128];
    char header[4096];
    CHECK(read_csv("sim_grip.csv", &cols, &rows, first, last, header, sizeof(header)));
    CHECK_MSG(cols == 14 + 3 * 9 + 7, "%d columns", cols);
    /* both fingers (joints 8, 9) near 0.02 m, the arm's joint 4 near 0.2 rad */
    CHECK_MSG(fabs(last[14 + 7] - 0.02) < 0.002 && fabs(last[14 + 8] - 0.02) < 0.002,
              "fingers at %g, %g m", last[14 + 7], last[14 + 8]);
    CHECK_MSG(fabs(last[14 + 3] - 0.2) < 0.05, "theta_4 %g", last[14 + 3]);
    remove("sim_grip.csv");
    rc = run(MODELS "/arm7_gripper.urdf --mimic-error --t-end 0.1 --out sim_grip.csv", err,
             sizeof(err));
    CHECK_MSG(rc == 2, "exit %d", rc);
    CHECK_MSG(strstr(err, "arm7_gripper.urdf:") != NULL && strstr(err, "mimic") != NULL &&
                  strstr(err, "finger_joint2") != NULL,
              "'%s'", err);
    CHECK(count_lines("sim_stderr.txt") == 1);
    CHECK(!tu_file_exists("sim_grip.csv") && !tu_file_exists("sim_grip.csv.tmp"));
}

/* A name no body (joint) has, or that two have: exit 2, one line "file:line: ...", no output. */
static void unknown_and_ambiguous_names_are_located_errors(void)
{
    /* two links and two joints that keep the same msd name */
    tu_write_text("sim_dup.urdf",
                  "<robot name=\"dup\">\n"
                  "  <link name=\"base\"><inertial><mass value=\"10\"/><inertia ixx=\"1\" ixy=\"0\" "
                  "ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial></link>\n"
                  "  <joint name=\"j1\" type=\"revolute\"><parent link=\"base\"/><child link=\"a\"/>"
                  "<axis xyz=\"0 0 1\"/></joint>\n"
                  "  <link name=\"a\" msd_name=\"arm\"><inertial><mass value=\"1\"/><inertia "
                  "ixx=\"0.1\" ixy=\"0\" ixz=\"0\" iyy=\"0.1\" iyz=\"0\" izz=\"0.1\"/></inertial></link>\n"
                  "  <joint name=\"j2\" type=\"prismatic\" msd_name=\"slide\"><parent link=\"base\"/>"
                  "<child link=\"b\"/><axis xyz=\"1 0 0\"/></joint>\n"
                  "  <link name=\"b\" msd_name=\"arm\"><inertial><mass value=\"1\"/><inertia "
                  "ixx=\"0.1\" ixy=\"0\" ixz=\"0\" iyy=\"0.1\" iyz=\"0\" izz=\"0.1\"/></inertial></link>\n"
                  "  <joint name=\"j3\" type=\"prismatic\" msd_name=\"slide\"><parent link=\"a\"/>"
                  "<child link=\"c\"/><axis xyz=\"0 1 0\"/></joint>\n"
                  "  <link name=\"c\"><inertial><mass value=\"1\"/><inertia ixx=\"0.1\" ixy=\"0\" "
                  "ixz=\"0\" iyy=\"0.1\" iyz=\"0\" izz=\"0.1\"/></inertial></link>\n"
                  "</robot>\n");
    const bad_case cases[] = {
        {"force no_such_link 0 1 0 0 0 0 1 0\n", "", "two_arm_spacecraft",
         "sim_bad.txt:1: 'force': no body named 'no_such_link' in the model (bodies 0..12 or a "
         "link name"},
        {"# a joint's name is not a body's\ncouple left_elbow_pitch 0 1 0 0 1\n", "",
         "two_arm_spacecraft", "sim_bad.txt:2: 'couple': no body named 'left_elbow_pitch'"},
        {"force left_mount 0 1 0 0 0 0 1 0\n", "", "two_arm_spacecraft",
         "a link on a fixed joint is merged into its parent"},
        {"control natural 1 1 left_elbow_pitch_link\n", "", "two_arm_spacecraft",
         "sim_bad.txt:1: 'control natural': no joint named 'left_elbow_pitch_link' in the model "
         "(joints 1..12 or a joint name)"},
        {"control natural 1 1\ncontrol limits 1 1 1 Left_Elbow_Pitch\n", "", "two_arm_spacecraft",
         "sim_bad.txt:2: 'control limits': no joint named 'Left_Elbow_Pitch'"},
        {"force 13 0 1 0 0 0 1 0 0\n", "", "two_arm_spacecraft",
         "sim_bad.txt:1: body must be 0 (base) .. n (n = 12) or a link name"},
        {"control natural 1 1 -1\n", "", "two_arm_spacecraft", "'control': joint must be 1..n (n = 12)"},
        {"force arm 0 1 0 0 0 0 1 0\n", "", "../sim_dup",
         "sim_bad.txt:1: 'force': body name 'arm' is ambiguous: bodies 1 and 2 have it"},
        {"control natural 1 1 slide\n", "", "../sim_dup",
         "sim_bad.txt:1: 'control natural': joint name 'slide' is ambiguous: joints 2 and 3"},
    };
    for (size_t i = 0; i < sizeof(cases) / sizeof(cases[0]); ++i) {
        const bad_case *c = &cases[i];
        char args[2048], err[512];
        tu_write_text("sim_bad.txt", c->scenario);
        if (strncmp(c->model, "../", 3) == 0) {
            snprintf(args, sizeof(args), "%s.urdf --scenario sim_bad.txt --out sim_bad.csv",
                     c->model + 3);
        } else {
            snprintf(args, sizeof(args), "%s/%s.urdf --scenario sim_bad.txt --out sim_bad.csv",
                     MODELS, c->model);
        }
        remove("sim_bad.csv");
        const int rc = run(args, err, sizeof(err));
        CHECK_MSG(rc == 2, "case %zu: exit %d (%s)", i, rc, err);
        CHECK_MSG(strstr(err, c->expect) != NULL, "case %zu: message '%s' lacks '%s'", i, err,
                  c->expect);
        CHECK_MSG(count_lines("sim_stderr.txt") == 1, "case %zu: not one line", i);
        CHECK_MSG(!tu_file_exists("sim_bad.csv") && !tu_file_exists("sim_bad.csv.tmp"),
                  "case %zu: an output file was left", i);
    }
    /* the names of the duplicated model's other bodies and joints resolve */
    char err[512];
    tu_write_text("sim_bad.txt", "force c 0 1 0 0 0 0 1 0\ncontrol natural 1 1 j1\n");
    CHECK_MSG(run("sim_dup.urdf --scenario sim_bad.txt --t-end 0.1 --out sim_bad.csv", err,
                  sizeof(err)) == 0, "%s", err);
}

/* --help-scenario prints the reference of tools/msd_sim/scenario.h (its comment from the third
 * line on, without the comment marks): the two cannot drift apart. */
static void help_scenario_is_the_header_reference(void)
{
    static char header[32768], expect[32768], got[32768];
    CHECK(tu_read_all(MSD_TEST_DATA_DIR "/../tools/msd_sim/scenario.h", header, sizeof(header)) > 0);
    const char *end = strstr(header, "*/");
    CHECK(end != NULL);
    if (end == NULL) {
        return;
    }
    size_t len = 0;
    int line = 0;
    const char *p = header;
    while (p < end) {
        const char *nl = memchr(p, '\n', (size_t)(end - p));
        const char *stop = nl != NULL ? nl : end;
        if (++line >= 3) {
            const char *q = p;
            while (q < stop && *q == ' ') {
                ++q;
            }
            if (q < stop && *q == '*') {
                ++q;
            }
            if (q < stop && *q == ' ') {
                ++q;
            }
            const char *r = stop;
            while (r > q && r[-1] == ' ') {
                --r;
            }
            if (!(len == 0 && r == q)) { /* leading blank lines dropped */
                len += (size_t)snprintf(expect + len, sizeof(expect) - len, "%.*s\n", (int)(r - q), q);
            }
        }
        p = stop + 1;
    }
    while (len >= 2 && expect[len - 1] == '\n' && expect[len - 2] == '\n') {
        expect[--len] = '\0';
    }
    char err[512];
    CHECK(run("--help-scenario", err, sizeof(err)) == 0);
    CHECK(tu_read_all("sim_stdout.txt", got, sizeof(got)) > 0);
    CHECK_MSG(strcmp(got, expect) == 0, "--help-scenario differs from scenario.h:\n%s\n---\n%s",
              got, expect);
}

int main(void)
{
    RUN(help_and_usage);
    RUN(free_floating_arm_runs_and_conserves_momentum);
    RUN(example_models_run_with_rk45);
    RUN(bad_input_gets_exit_2_a_located_message_and_no_output);
    RUN(failed_run_leaves_no_output);
    RUN(extreme_attitudes_and_schedules_run);
    RUN(failures_are_one_line_on_stderr);
    RUN(tree_scenario_by_names_is_the_scenario_by_indices);
    RUN(prismatic_gripper_runs_and_its_mimic_is_a_warning);
    RUN(unknown_and_ambiguous_names_are_located_errors);
    RUN(help_scenario_is_the_header_reference);
    return TU_RESULT();
}
