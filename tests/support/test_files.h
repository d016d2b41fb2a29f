/* test_files.h - what the suites that write files and run the programs share (unit/test_out_file.c,
 * tools/test_output_files.c, tools/test_msd_mc.c, tools/test_msd_sim.c): a fresh working
 * directory of their own, writing and reading whole files, whether a path exists, and running a
 * command line with its standard error (and output) captured in files of the working directory.
 * POSIX; include after defining _POSIX_C_SOURCE or _XOPEN_SOURCE. Test code only. */
#ifndef MSD_TEST_FILES_H
#define MSD_TEST_FILES_H

#include "test_util.h"

#include <stdlib.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

/* Enter dir, made afresh (rm -rf, mkdir -p) when fresh; 0 on success, else a message. */
static inline int tu_enter_work_dir(const char *dir, int fresh)
{
    if (fresh) {
        char cmd[4096];
        snprintf(cmd, sizeof(cmd), "rm -rf '%s' && mkdir -p '%s'", dir, dir);
        if (system(cmd) != 0) {
            fprintf(stderr, "cannot make %s\n", dir);
            return -1;
        }
    }
    if (chdir(dir) != 0) {
        fprintf(stderr, fresh ? "cannot make %s\n" : "cannot enter %s\n", dir);
        return -1;
    }
    return 0;
}

static inline void tu_write_text(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    CHECK(f != NULL);
    if (f != NULL) {
        fputs(text, f);
        fclose(f);
    }
}

/* The whole file into buf (NUL-terminated); its length, -1 when unreadable. */
static inline long tu_read_all(const char *path, char *buf, size_t size)
{
    FILE *f = fopen(path, "rb");
    if (f == NULL) {
        return -1;
    }
    const size_t n = fread(buf, 1, size - 1, f);
    buf[n] = '\0';
    fclose(f);
    return (long)n;
}

/* a readable file at path */
static inline int tu_file_exists(const char *path)
{
    FILE *f = fopen(path, "r");
    if (f != NULL) {
        fclose(f);
        return 1;
    }
    return 0;
}

/* anything at path (a dangling link too) */
static inline int tu_exists(const char *path)
{
    struct stat st;
    return lstat(path, &st) == 0;
}

/* Run cmd with its standard error to err_file (and its output to out_file unless NULL); the
 * exit status (-1 if it did not exit), the first line of its standard error in err. */
static inline int tu_run_tool(const char *cmd, const char *out_file, const char *err_file,
                              char *err, size_t size)
{
    char full[8192];
    if (out_file != NULL) {
        snprintf(full, sizeof(full), "%s 2> %s > %s", cmd, err_file, out_file);
    } else {
        snprintf(full, sizeof(full), "%s 2> %s", cmd, err_file);
    }
    const int rc = system(full);
    err[0] = '\0';
    FILE *f = fopen(err_file, "r");
    if (f != NULL) {
        if (fgets(err, (int)size, f) == NULL) {
            err[0] = '\0';
        }
        fclose(f);
    }
    return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

#endif /* MSD_TEST_FILES_H */
