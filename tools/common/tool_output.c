/* tool_output.c - the tools' output files (tool_output.h). */
#if defined(__unix__) || defined(__APPLE__)
#define _POSIX_C_SOURCE 200809L
#define TOOL_OUTPUT_POSIX 1
#endif

#include "tool_output.h"

#include <signal.h>
#include <string.h>

#ifdef TOOL_OUTPUT_POSIX
#include <errno.h>
#include <sys/stat.h>
#include <unistd.h>

/* The pending temporaries, for the signal handler. */
static char pending[TOOL_OUTPUT_SLOTS][MSD_OUT_PATH_MAX];
static volatile sig_atomic_t pending_set[TOOL_OUTPUT_SLOTS];
static const int CLEANUP_SIGNALS[4] = {SIGINT, SIGTERM, SIGHUP, SIGPIPE};

static void on_signal(int sig)
{
    for (int i = 0; i < TOOL_OUTPUT_SLOTS; ++i) {
        if (pending_set[i]) {
            (void)unlink(pending[i]);
        }
    }
    (void)signal(sig, SIG_DFL);
    (void)raise(sig); /* delivered when the handler returns: the program dies of it */
}

static void cleanup_signal_set(sigset_t *set)
{
    sigemptyset(set);
    for (int i = 0; i < 4; ++i) {
        sigaddset(set, CLEANUP_SIGNALS[i]);
    }
}

static void install_handlers(void)
{
    static int installed = 0;
    if (installed) {
        return;
    }
    installed = 1;
    struct sigaction sa;
    memset(&sa, 0, sizeof(sa));
    sa.sa_handler = on_signal;
    cleanup_signal_set(&sa.sa_mask);
    for (int i = 0; i < 4; ++i) {
        struct sigaction old;
        if (sigaction(CLEANUP_SIGNALS[i], NULL, &old) == 0 && old.sa_handler != SIG_IGN) {
            (void)sigaction(CLEANUP_SIGNALS[i], &sa, NULL);
        }
    }
}

/* A regular (or new) file is opened with the clean-up signals blocked, so that its temporary
 * is never created without being registered. A device or a FIFO (stat follows the links) is
 * opened with them deliverable: its open may wait for ever (a FIFO without a reader) and
 * Ctrl-C or SIGTERM must still stop the program. (Should the path turn into a regular file in
 * between, its temporary is registered just after the open: a signal in that instant leaves
 * it behind, as SIGKILL would.) */
static int open_registered(tool_output *t, const char *path)
{
    install_handlers();
    struct stat st;
    const int may_wait = stat(path, &st) == 0 &&
                         (S_ISFIFO(st.st_mode) || S_ISCHR(st.st_mode) || S_ISBLK(st.st_mode));
    sigset_t block, old;
    cleanup_signal_set(&block);
    if (!may_wait) {
        (void)sigprocmask(SIG_BLOCK, &block, &old);
    }
    const int rc = msd_out_open(&t->file, path);
    if (may_wait) {
        (void)sigprocmask(SIG_BLOCK, &block, &old);
    }
    if (rc == 0 && t->file.kind == MSD_OUT_ATOMIC) {
        for (int i = 0; i < TOOL_OUTPUT_SLOTS; ++i) {
            if (!pending_set[i]) {
                memcpy(pending[i], t->file.tmp, sizeof(pending[i]));
                pending_set[i] = 1;
                t->slot = i;
                break;
            }
        }
    }
    (void)sigprocmask(SIG_SETMASK, &old, NULL);
    return rc;
}

/* After the temporary is renamed or removed. */
static void unregister(tool_output *t)
{
    if (t->slot >= 0) {
        pending_set[t->slot] = 0;
        t->slot = -1;
    }
}

int tool_output_dir_ok(const char *what, const char *dir)
{
    struct stat st;
    if (stat(dir, &st) != 0) {
        fprintf(stderr, "%s %s: %s\n", what, dir, strerror(errno));
        return 0;
    }
    if (!S_ISDIR(st.st_mode)) {
        fprintf(stderr, "%s %s: not a directory\n", what, dir);
        return 0;
    }
    if (access(dir, W_OK | X_OK) != 0) {
        fprintf(stderr, "%s %s: cannot create files in it: %s\n", what, dir, strerror(errno));
        return 0;
    }
    return 1;
}

#else

int tool_output_dir_ok(const char *what, const char *dir)
{
    (void)what;
    (void)dir;
    return 1;
}

static int open_registered(tool_output *t, const char *path)
{
    return msd_out_open(&t->file, path);
}

static void unregister(tool_output *t)
{
    t->slot = -1;
}

#endif

static void report(tool_output *t)
{
    if (t->reported) {
        return;
    }
    t->reported = 1;
    char why[512];
    msd_out_describe(&t->file, why, sizeof(why));
    if (!t->is_stdout && t->file.path[0] != '\0' &&
        strcmp(t->file.path, t->name) != 0 && t->file.error != MSD_OUT_EMPTY &&
        t->file.error != MSD_OUT_TOO_LONG) {
        fprintf(stderr, "%s: %s (-> %s): %s\n", t->prog, t->name, t->file.path, why);
    } else {
        fprintf(stderr, "%s: %s: %s\n", t->prog, t->name, why);
    }
}

int tool_output_open(tool_output *t, const char *prog, const char *path)
{
    memset(t, 0, sizeof(*t));
    t->prog = prog;
    t->slot = -1;
    if (path == NULL || strcmp(path, "-") == 0) {
        t->name = "standard output";
        t->is_stdout = 1;
        msd_out_open_stdout(&t->file);
        t->f = t->file.f;
        return 1;
    }
    t->name = path;
    if (open_registered(t, path) != 0) {
        report(t);
        return 0;
    }
    t->f = t->file.f;
    return 1;
}

int tool_output_ok(tool_output *t)
{
    if (msd_out_check(&t->file) != 0) {
        report(t);
        return 0;
    }
    return 1;
}

int tool_output_close(tool_output *t)
{
    const int rc = msd_out_commit(&t->file);
    unregister(t);
    t->f = NULL;
    if (rc != 0) {
        report(t);
        return 0;
    }
    return 1;
}

void tool_output_discard(tool_output *t)
{
    msd_out_discard(&t->file);
    unregister(t);
    t->f = NULL;
}
