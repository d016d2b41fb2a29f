/* test_output_files.c - msd-sim, msd-mc (summary and --traj), msd-mc-merge and
 * msd_urdf_write_file never destroy what is at their output path: a regular file is replaced
 * whole (its mode kept), a symbolic link (also dangling, chained, relative) keeps being a link
 * and its target gets the text, a FIFO stays a FIFO and its reader gets all of the text, a
 * directory, a link loop or a TARGET.tmp that is not a file are errors that change nothing,
 * a leftover TARGET.tmp is replaced, no *.tmp is left behind, a run killed by SIGTERM,
 * SIGINT or SIGHUP removes its temporaries, and one waiting for a FIFO's reader still dies of
 * SIGINT or SIGTERM.
 *   test_output_files           (any user)
 *   test_output_files devices   (root: character devices made with mknod in the test's own
 *                                directory, copies of null 1,3 and full 1,7; exit 77 when not
 *                                root: ctest reports it skipped)
 * Everything happens in its own directory under the build tree (MSD_OUT_WORK_DIR); no real
 * device is ever written. */
#define _XOPEN_SOURCE 700
#include "test_files.h"

#include "msd_urdf.h"

#include <dirent.h>
#include <errno.h>
#include <limits.h>
#include <signal.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>
#ifdef __linux__
#include <sys/sysmacros.h>
#endif

#if !defined(MSD_SIM_EXE) || !defined(MSD_MC_EXE) || !defined(MSD_MC_MERGE_EXE) ||            \
    !defined(MSD_OUT_WORK_DIR)
int main(void)
{
    puts("msd-sim, msd-mc or msd-mc-merge not built: skipped");
    tu_current = "";
    return tu_failures == 0 ? 77 : 1;
}
#else
#define MODEL MSD_TEST_DATA_DIR "/../models/four_body.urdf"
#define TARGET "run_000000.csv" /* the target in every case directory (msd-mc's --traj name) */

/* ---- files ---- */

static int same_file_content(const char *a, const char *b)
{
    static char x[1 << 20], y[1 << 20];
    const long nx = tu_read_all(a, x, sizeof(x)), ny = tu_read_all(b, y, sizeof(y));
    return nx > 0 && nx == ny && memcmp(x, y, (size_t)nx) == 0;
}

static mode_t type_of(const char *path)
{
    struct stat st;
    return lstat(path, &st) == 0 ? (st.st_mode & S_IFMT) : 0;
}

static int exists(const char *path)
{
    return type_of(path) != 0;
}

static int link_is(const char *path, const char *target)
{
    char buf[4096];
    const ssize_t n = readlink(path, buf, sizeof(buf) - 1);
    if (n < 0) {
        return 0;
    }
    buf[n] = '\0';
    return strcmp(buf, target) == 0;
}

/* The number of names ending in ".tmp" in dir. */
static int tmp_files(const char *dir)
{
    DIR *d = opendir(dir);
    int count = 0;
    if (d == NULL) {
        return -1;
    }
    for (struct dirent *e = readdir(d); e != NULL; e = readdir(d)) {
        const size_t n = strlen(e->d_name);
        count += n >= 4 && strcmp(e->d_name + n - 4, ".tmp") == 0;
    }
    closedir(d);
    return count;
}

static int lines_of(const char *path)
{
    FILE *f = fopen(path, "r");
    int lines = 0;
    if (f != NULL) {
        char l[2048];
        while (fgets(l, sizeof(l), f) != NULL) {
            /* a coverage build's own complaints (libgcov) are not the program's */
            lines += strncmp(l, "libgcov", 7) != 0 && strncmp(l, "profiling:", 10) != 0;
        }
        fclose(f);
    }
    return lines;
}

/* ---- the writers: each writes its text to a path; 0 on success ---- */

typedef struct writer {
    const char *name;
    const char *ref; /* its text, written first to a fresh regular file */
} writer;

static const writer WRITERS[] = {
    {"msd-sim", "ref_sim.csv"},
    {"msd-mc", "ref_mc.csv"},
    {"msd-mc --traj", "ref_traj.csv"},
    {"msd-mc-merge", "ref_merge.csv"},
    {"msd_urdf_write_file", "ref_urdf.urdf"},
};
#define N_WRITERS (sizeof(WRITERS) / sizeof(WRITERS[0]))

static msd_urdf_parser parser;
static msd_model model;
static char err_line[1024];

static int shell(const char *cmd)
{
    char full[8192 + 64];
    snprintf(full, sizeof(full), "%s 2> of_stderr.txt", cmd);
    const int rc = system(full);
    err_line[0] = '\0';
    FILE *f = fopen("of_stderr.txt", "r");
    if (f != NULL) {
        if (fgets(err_line, (int)sizeof(err_line), f) == NULL) {
            err_line[0] = '\0';
        }
        fclose(f);
    }
    return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

/* Writer w to path (for --traj: path is DIR/run_000000.csv). The exit status (the library:
 * 0, or 1 for MSD_ERR_IO, 3 for any other status). */
static int write_with(size_t w, const char *path)
{
    char cmd[8192];
    switch (w) {
    case 0:
        snprintf(cmd, sizeof(cmd), "%s %s --t-end 0.3 --out '%s'", MSD_SIM_EXE, MODEL, path);
        return shell(cmd);
    case 1:
        snprintf(cmd, sizeof(cmd), "%s %s --dispersions of_disp.txt --t-end 0.2 --quiet --out '%s'",
                 MSD_MC_EXE, MODEL, path);
        return shell(cmd);
    case 2: {
        char dir[4096];
        snprintf(dir, sizeof(dir), "%s", path);
        char *slash = strrchr(dir, '/');
        CHECK(slash != NULL && strcmp(slash + 1, TARGET) == 0);
        if (slash != NULL) {
            *slash = '\0';
        }
        snprintf(cmd, sizeof(cmd),
                 "%s %s --dispersions of_disp.txt --t-end 0.2 --runs 0 --quiet --traj '%s' "
                 "--out of_traj_summary.csv", MSD_MC_EXE, MODEL, dir);
        return shell(cmd);
    }
    case 3:
        snprintf(cmd, sizeof(cmd), "%s --quiet -o '%s' of_merge_in.csv", MSD_MC_MERGE_EXE, path);
        return shell(cmd);
    default: {
        err_line[0] = '\0';
        const msd_status st = msd_urdf_write_file(&model, "of", path);
        return st == MSD_OK ? 0 : st == MSD_ERR_IO ? 1 : 3;
    }
    }
}

static void make_references(void)
{
    CHECK_STATUS(msd_urdf_load_file(&parser, MODEL, &model, NULL), MSD_OK);
    tu_write_text("of_disp.txt", "seed 5\nruns 3\nmass.* rel uniform -0.01 0.01\n");
    char cmd[4096];
    snprintf(cmd, sizeof(cmd), "%s %s --dispersions of_disp.txt --t-end 0.2 --quiet --out of_merge_in.csv",
             MSD_MC_EXE, MODEL);
    CHECK(shell(cmd) == 0);
    CHECK(shell("rm -rf ref_dir && mkdir ref_dir") == 0);
    for (size_t w = 0; w < N_WRITERS; ++w) {
        char path[256];
        snprintf(path, sizeof(path), "ref_dir/%s", TARGET);
        remove(path);
        CHECK_MSG(write_with(w, path) == 0, "%s: %s", WRITERS[w].name, err_line);
        CHECK(rename(path, WRITERS[w].ref) == 0);
        char buf[64];
        CHECK_MSG(tu_read_all(WRITERS[w].ref, buf, sizeof(buf)) > 20, "%s wrote nothing", WRITERS[w].name);
    }
}

/* The exit status when the output cannot be opened: 2 (bad input) for msd-sim and msd-mc's
 * summary, checked before the work starts; 1 (an output failure) for a trajectory, opened
 * during the campaign, for msd-mc-merge and for the library (MSD_ERR_IO). */
static int open_failure_status(size_t w)
{
    return w <= 1 ? 2 : 1;
}

/* ---- the kinds of target ---- */

/* A fresh directory for a case; its name in dir, the target path in path. */
static void case_dir(size_t w, const char *kind, char *dir, char *path)
{
    snprintf(dir, 256, "case_%zu_%s", w, kind);
    char cmd[512];
    snprintf(cmd, sizeof(cmd), "rm -rf %s && mkdir -p %s/sub", dir, dir);
    CHECK(shell(cmd) == 0);
    snprintf(path, 512, "%s/%s", dir, TARGET);
}

static void at(char *out, const char *dir, const char *name)
{
    snprintf(out, 512, "%s/%s", dir, name);
}

static void regular_files_are_replaced_whole_with_their_mode(void)
{
    for (size_t w = 0; w < N_WRITERS; ++w) {
        char dir[256], path[512], p[512];
        /* a new file: 0666 less the umask (022) */
        case_dir(w, "new", dir, path);
        CHECK_MSG(write_with(w, path) == 0, "%s: %s", WRITERS[w].name, err_line);
        struct stat st;
        CHECK(stat(path, &st) == 0 && (st.st_mode & 0777) == 0644 && S_ISREG(st.st_mode));
        CHECK_MSG(same_file_content(path, WRITERS[w].ref), "%s", WRITERS[w].name);
        CHECK(tmp_files(dir) == 0);
        /* an existing file of mode 0640 keeps it */
        case_dir(w, "mode", dir, path);
        tu_write_text(path, "old text\n");
        CHECK(chmod(path, 0640) == 0);
        CHECK_MSG(write_with(w, path) == 0, "%s: %s", WRITERS[w].name, err_line);
        CHECK_MSG(stat(path, &st) == 0 && (st.st_mode & 0777) == 0640, "%s: mode %o",
                  WRITERS[w].name, (unsigned)(st.st_mode & 0777));
        CHECK(same_file_content(path, WRITERS[w].ref) && tmp_files(dir) == 0);
        /* a leftover TARGET.tmp of a killed run is replaced */
        case_dir(w, "stale", dir, path);
        tu_write_text(path, "old text\n");
        at(p, dir, TARGET ".tmp");
        tu_write_text(p, "a killed run's partial text\n");
        CHECK_MSG(write_with(w, path) == 0, "%s: %s", WRITERS[w].name, err_line);
        CHECK(same_file_content(path, WRITERS[w].ref) && tmp_files(dir) == 0);
        /* a TARGET.tmp that is not a regular file is an error that changes nothing */
        case_dir(w, "tmpdir", dir, path);
        tu_write_text(path, "old text\n");
        at(p, dir, TARGET ".tmp");
        CHECK(mkdir(p, 0755) == 0);
        const int rc = write_with(w, path);
        CHECK_MSG(rc == open_failure_status(w), "%s: exit %d", WRITERS[w].name, rc);
        CHECK_MSG(w == 4 || strstr(err_line, ".tmp exists and is not a regular file") != NULL, "%s: '%s'",
                  WRITERS[w].name, err_line);
        char buf[64];
        CHECK(tu_read_all(path, buf, sizeof(buf)) == 9 && type_of(p) == S_IFDIR);
        /* a file the user may not write is refused (root may) */
        if (geteuid() != 0) {
            case_dir(w, "ro", dir, path);
            tu_write_text(path, "old text\n");
            CHECK(chmod(path, 0444) == 0);
            CHECK(write_with(w, path) != 0);
            CHECK(tu_read_all(path, buf, sizeof(buf)) == 9 && tmp_files(dir) == 0);
        }
    }
}

static void symbolic_links_stay_and_their_targets_get_the_text(void)
{
    for (size_t w = 0; w < N_WRITERS; ++w) {
        char dir[256], path[512], p[512];
        /* a link to an existing file */
        case_dir(w, "link", dir, path);
        at(p, dir, "real.csv");
        tu_write_text(p, "old\n");
        CHECK(symlink("real.csv", path) == 0);
        CHECK_MSG(write_with(w, path) == 0, "%s: %s", WRITERS[w].name, err_line);
        CHECK(type_of(path) == S_IFLNK && link_is(path, "real.csv"));
        CHECK_MSG(same_file_content(p, WRITERS[w].ref), "%s", WRITERS[w].name);
        CHECK(tmp_files(dir) == 0);
        /* a dangling link: its target is created */
        case_dir(w, "dangling", dir, path);
        CHECK(symlink("sub/new.csv", path) == 0);
        CHECK_MSG(write_with(w, path) == 0, "%s: %s", WRITERS[w].name, err_line);
        at(p, dir, "sub/new.csv");
        CHECK(type_of(path) == S_IFLNK && same_file_content(p, WRITERS[w].ref));
        /* a chain; the last link is relative to its own directory (sub/) */
        case_dir(w, "chain", dir, path);
        CHECK(symlink("c1", path) == 0);
        at(p, dir, "c1");
        CHECK(symlink("sub/c2", p) == 0);
        at(p, dir, "sub/c2");
        CHECK(symlink("final.csv", p) == 0);
        CHECK_MSG(write_with(w, path) == 0, "%s: %s", WRITERS[w].name, err_line);
        at(p, dir, "sub/final.csv");
        CHECK_MSG(same_file_content(p, WRITERS[w].ref), "%s", WRITERS[w].name);
        at(p, dir, "final.csv");
        CHECK(!exists(p));
        at(p, dir, "c1");
        CHECK(link_is(path, "c1") && link_is(p, "sub/c2"));
        CHECK(tmp_files(dir) == 0);
        at(p, dir, "sub");
        CHECK(tmp_files(p) == 0);
        /* a loop: an error, the links unchanged */
        case_dir(w, "loop", dir, path);
        CHECK(symlink("la", path) == 0);
        at(p, dir, "la");
        CHECK(symlink("lb", p) == 0);
        at(p, dir, "lb");
        CHECK(symlink("la", p) == 0);
        const int rc = write_with(w, path);
        CHECK_MSG(rc == open_failure_status(w), "%s: exit %d", WRITERS[w].name, rc);
        CHECK_MSG(w == 4 || strstr(err_line, "symbolic links") != NULL, "%s: '%s'", WRITERS[w].name,
                  err_line);
        CHECK(link_is(path, "la") && link_is(p, "la") && tmp_files(dir) == 0);
    }
}

static void a_directory_is_an_error_that_changes_nothing(void)
{
    for (size_t w = 0; w < N_WRITERS; ++w) {
        char dir[256], path[512];
        case_dir(w, "dir", dir, path);
        CHECK(mkdir(path, 0755) == 0);
        const int rc = write_with(w, path);
        CHECK_MSG(rc == open_failure_status(w), "%s: exit %d", WRITERS[w].name, rc);
        CHECK_MSG(w == 4 || (strstr(err_line, TARGET) != NULL && strstr(err_line, "directory") != NULL),
                  "%s: '%s'", WRITERS[w].name, err_line);
        CHECK(w == 4 || lines_of("of_stderr.txt") == 1);
        CHECK(type_of(path) == S_IFDIR && tmp_files(path) == 0 && tmp_files(dir) == 0);
    }
}

/* A reader (a child process) copies the FIFO into copy; returns its pid. */
static pid_t fifo_reader(const char *fifo, const char *copy)
{
    fflush(stdout);
    fflush(stderr);
    const pid_t pid = fork();
    if (pid == 0) {
        FILE *in = fopen(fifo, "rb"), *out = fopen(copy, "wb");
        if (in == NULL || out == NULL) {
            _exit(2);
        }
        char buf[4096];
        size_t n;
        while ((n = fread(buf, 1, sizeof(buf), in)) > 0) {
            fwrite(buf, 1, n, out);
        }
        fclose(in);
        _exit(fclose(out) == 0 ? 0 : 3);
    }
    return pid;
}

static void a_fifo_stays_and_its_reader_gets_everything(void)
{
    for (size_t w = 0; w < N_WRITERS; ++w) {
        char dir[256], path[512], copy[512];
        case_dir(w, "fifo", dir, path);
        CHECK(mkfifo(path, 0644) == 0);
        at(copy, dir, "copy.csv");
        const pid_t reader = fifo_reader(path, copy);
        CHECK(reader > 0);
        CHECK_MSG(write_with(w, path) == 0, "%s: %s", WRITERS[w].name, err_line);
        /* the reader ends when the writer closes; one still waiting after 20 s got nothing
         * (the FIFO was replaced instead of written) */
        int status = 0, done = 0;
        for (int i = 0; i < 2000 && !done; ++i) {
            done = waitpid(reader, &status, WNOHANG) == reader;
            const struct timespec ts = {0, 10000000};
            if (!done) {
                nanosleep(&ts, NULL);
            }
        }
        if (!done) {
            kill(reader, SIGKILL);
            waitpid(reader, &status, 0);
        }
        CHECK_MSG(done && WIFEXITED(status) && WEXITSTATUS(status) == 0, "%s: the FIFO's reader got no end",
                  WRITERS[w].name);
        CHECK(type_of(path) == S_IFIFO);
        CHECK_MSG(same_file_content(copy, WRITERS[w].ref), "%s: the reader got other text",
                  WRITERS[w].name);
        CHECK(tmp_files(dir) == 0);
    }
}

/* ---- killed runs ---- */

/* Starts argv[0] with stdout and stderr into files; its pid. */
static pid_t start(char *const argv[])
{
    fflush(stdout);
    fflush(stderr);
    const pid_t pid = fork();
    if (pid == 0) {
        /* the dispositions the tools would get from a shell in a terminal */
        signal(SIGINT, SIG_DFL);
        signal(SIGTERM, SIG_DFL);
        signal(SIGHUP, SIG_DFL);
        if (freopen("of_killed_stdout.txt", "w", stdout) == NULL ||
            freopen("of_killed_stderr.txt", "w", stderr) == NULL) {
            _exit(126);
        }
        execv(argv[0], argv);
        _exit(127);
    }
    return pid;
}

/* Waits (at most 30 s) until every path exists. */
static int wait_for(const char *a, const char *b)
{
    for (int i = 0; i < 3000; ++i) {
        if (exists(a) && (b == NULL || exists(b))) {
            return 1;
        }
        const struct timespec ts = {0, 10000000};
        nanosleep(&ts, NULL);
    }
    return 0;
}

static void killed_runs_leave_no_temporary(void)
{
    const int sigs[3] = {SIGTERM, SIGINT, SIGHUP};
    for (int i = 0; i < 3; ++i) {
        CHECK(shell("rm -rf killed && mkdir killed") == 0);
        tu_write_text("killed/sim.csv", "old\n");
        char mdl[] = MODEL, out[] = "killed/sim.csv";
        char exe[] = MSD_SIM_EXE, a1[] = "--dt", a2[] = "1e-4", a3[] = "--t-end", a4[] = "1e4",
             a5[] = "--out";
        char *const argv[] = {exe, mdl, a1, a2, a3, a4, a5, out, NULL};
        const pid_t pid = start(argv);
        CHECK(pid > 0);
        CHECK_MSG(wait_for("killed/sim.csv.tmp", NULL), "no temporary file appeared");
        CHECK(kill(pid, sigs[i]) == 0);
        int status = 0;
        CHECK(waitpid(pid, &status, 0) == pid);
        CHECK_MSG(WIFSIGNALED(status) && WTERMSIG(status) == sigs[i], "signal %d: status %d", sigs[i],
                  status);
        CHECK_MSG(tmp_files("killed") == 0, "signal %d: a temporary was left", sigs[i]);
        char buf[16];
        CHECK(tu_read_all("killed/sim.csv", buf, sizeof(buf)) == 4); /* the old file, untouched */
    }
    /* msd-mc: the summary's and a trajectory's temporaries at once */
    CHECK(shell("rm -rf killed && mkdir -p killed/traj") == 0);
    tu_write_text("killed/long.disp", "seed 1\nruns 2\nmass.* rel uniform -0.01 0.01\n");
    char exe[] = MSD_MC_EXE, mdl[] = MODEL, d[] = "--dispersions", dv[] = "killed/long.disp",
         a1[] = "--dt", a2[] = "1e-4", a3[] = "--t-end", a4[] = "1e4", t[] = "--traj",
         tv[] = "killed/traj", o[] = "--out", ov[] = "killed/summary.csv", q[] = "--quiet";
    char *const argv[] = {exe, mdl, d, dv, a1, a2, a3, a4, t, tv, o, ov, q, NULL};
    const pid_t pid = start(argv);
    CHECK(pid > 0);
    CHECK(wait_for("killed/summary.csv.tmp", "killed/traj/run_000000.csv.tmp"));
    CHECK(kill(pid, SIGTERM) == 0);
    int status = 0;
    CHECK(waitpid(pid, &status, 0) == pid && WIFSIGNALED(status) && WTERMSIG(status) == SIGTERM);
    CHECK(tmp_files("killed") == 0 && tmp_files("killed/traj") == 0);
    CHECK(!exists("killed/summary.csv") && !exists("killed/traj/run_000000.csv"));
}

/* 1 once pid has a handler for SIGINT (/proc/PID/status, Linux; elsewhere after 0.5 s), at most
 * 30 s: the tool has installed its clean-up handlers, i.e. reached the opening of its output. */
/* Waits (at most 30 s) until PID runs EXE (the fork has exec'd) and catches SIGINT. Both are
 * needed: under valgrind the forked child, before its exec, is valgrind, which catches every
 * signal; a signal sent then is queued inside valgrind and lost by the exec, and the tool would
 * wait on the FIFO for ever (CI saw this). */
static int wait_for_handler(pid_t pid, const char *exe)
{
    char status_name[64], exe_link[64], want[PATH_MAX];
    snprintf(status_name, sizeof(status_name), "/proc/%ld/status", (long)pid);
    snprintf(exe_link, sizeof(exe_link), "/proc/%ld/exe", (long)pid);
    if (realpath(exe, want) == NULL) {
        return 0;
    }
    const struct timespec ts = {0, 10000000};
    for (int i = 0; i < 3000; ++i) {
        char running[PATH_MAX];
        const ssize_t len = readlink(exe_link, running, sizeof(running) - 1);
        if (len < 0 && errno == ENOENT) {
            return 0; /* it has ended */
        }
        const int execd = len > 0 && (running[len] = '\0', strcmp(running, want) == 0);
        FILE *f = execd ? fopen(status_name, "r") : NULL;
        unsigned long long caught = 0;
        if (f != NULL) {
            char l[256];
            while (fgets(l, sizeof(l), f) != NULL) {
                if (sscanf(l, "SigCgt: %llx", &caught) == 1) {
                    break;
                }
            }
            fclose(f);
        }
        if (caught & (1ULL << (SIGINT - 1))) {
            nanosleep(&ts, NULL); /* from the handlers' installation into the open */
            return 1;
        }
        nanosleep(&ts, NULL);
    }
    return 0;
}

/* A FIFO without a reader: the open waits (as a shell's would), and SIGINT or SIGTERM still
 * stop the tool at once (they used to be blocked across the open: only SIGKILL ended it). */
static void a_fifo_without_reader_does_not_block_signals(void)
{
    const int sigs[2] = {SIGINT, SIGTERM};
    for (int i = 0; i < 2; ++i) {
        CHECK(shell("rm -rf nofifo && mkdir nofifo") == 0);
        CHECK(mkfifo("nofifo/out.csv", 0644) == 0);
        char exe[] = MSD_SIM_EXE, mdl[] = MODEL, a1[] = "--t-end", a2[] = "0.1", a3[] = "--out",
             out[] = "nofifo/out.csv";
        char *const argv[] = {exe, mdl, a1, a2, a3, out, NULL};
        const pid_t pid = start(argv);
        CHECK_MSG(pid > 0 && wait_for_handler(pid, exe), "%s did not start or install its handlers", exe);
        CHECK(kill(pid, sigs[i]) == 0);
        int status = 0, done = 0;
        for (int k = 0; k < 1000 && !done; ++k) { /* 10 s */
            done = waitpid(pid, &status, WNOHANG) == pid;
            const struct timespec ts = {0, 10000000};
            if (!done) {
                nanosleep(&ts, NULL);
            }
        }
        if (!done) {
            kill(pid, SIGKILL);
            waitpid(pid, &status, 0);
        }
        CHECK_MSG(done && WIFSIGNALED(status) && WTERMSIG(status) == sigs[i],
                  "signal %d: still waiting for a reader after 10 s (status %d)", sigs[i], status);
        CHECK(type_of("nofifo/out.csv") == S_IFIFO && tmp_files("nofifo") == 0);
    }
}

/* ---- devices (root) ---- */

static int make_device(const char *path, unsigned maj, unsigned min)
{
    remove(path);
    return mknod(path, S_IFCHR | 0666, makedev(maj, min));
}

static int is_device(const char *path, unsigned maj, unsigned min)
{
    struct stat st;
    return lstat(path, &st) == 0 && S_ISCHR(st.st_mode) && major(st.st_rdev) == maj &&
           minor(st.st_rdev) == min;
}

static void device_nodes_stay_devices(void)
{
    for (size_t w = 0; w < N_WRITERS; ++w) {
        char dir[256], path[512], p[512];
        /* a copy of /dev/null: written, still a device */
        case_dir(w, "null", dir, path);
        CHECK(make_device(path, 1, 3) == 0);
        CHECK_MSG(write_with(w, path) == 0, "%s: %s", WRITERS[w].name, err_line);
        CHECK_MSG(is_device(path, 1, 3), "%s: the node is no longer a device", WRITERS[w].name);
        CHECK(tmp_files(dir) == 0);
        /* a link to it */
        case_dir(w, "nulllink", dir, path);
        at(p, dir, "sub/null");
        CHECK(make_device(p, 1, 3) == 0);
        CHECK(symlink("sub/null", path) == 0);
        CHECK_MSG(write_with(w, path) == 0, "%s: %s", WRITERS[w].name, err_line);
        CHECK(is_device(p, 1, 3) && link_is(path, "sub/null") && tmp_files(dir) == 0);
        /* a copy of /dev/full: exit 1 with one line naming the file and the reason */
        case_dir(w, "full", dir, path);
        CHECK(make_device(path, 1, 7) == 0);
        const int rc = write_with(w, path);
        CHECK_MSG(rc == 1, "%s: exit %d on a full device", WRITERS[w].name, rc);
        if (w != 4) {
            CHECK_MSG(strstr(err_line, path) != NULL &&
                          strstr(err_line, "No space left on device") != NULL,
                      "%s: '%s'", WRITERS[w].name, err_line);
            CHECK_MSG(lines_of("of_stderr.txt") == 1, "%s: %d lines on stderr", WRITERS[w].name,
                      lines_of("of_stderr.txt"));
        }
        CHECK_MSG(is_device(path, 1, 7), "%s: the node is no longer a device", WRITERS[w].name);
        CHECK(tmp_files(dir) == 0);
    }
    /* the standard output on a full device: exit 1, one line (before: nothing) */
    CHECK(make_device("of_full", 1, 7) == 0);
    char cmd[4096];
    snprintf(cmd, sizeof(cmd), "%s %s --t-end 0.3 > of_full", MSD_SIM_EXE, MODEL);
    CHECK(shell(cmd) == 1);
    CHECK_MSG(strstr(err_line, "msd-sim: standard output: cannot write: No space left on device") ==
                  err_line, "'%s'", err_line);
    CHECK(is_device("of_full", 1, 7));
}

int main(int argc, char **argv)
{
    const int devices = argc > 1 && strcmp(argv[1], "devices") == 0;
    if (devices && geteuid() != 0) {
        puts("not root: cannot make device nodes: skipped");
        return 77;
    }
    const char *work = devices ? MSD_OUT_WORK_DIR "_devices" : MSD_OUT_WORK_DIR;
    if (tu_enter_work_dir(work, 1) != 0) {
        return 1;
    }
    umask(022);
    RUN(make_references);
    if (devices) {
        RUN(device_nodes_stay_devices);
    } else {
        RUN(regular_files_are_replaced_whole_with_their_mode);
        RUN(symbolic_links_stay_and_their_targets_get_the_text);
        RUN(a_directory_is_an_error_that_changes_nothing);
        RUN(a_fifo_stays_and_its_reader_gets_everything);
        RUN(killed_runs_leave_no_temporary);
        RUN(a_fifo_without_reader_does_not_block_signals);
    }
    return TU_RESULT();
}
#endif
