/* tool_output.h - the output files of msd-sim, msd-mc and msd-mc-merge: src/out_file.h (which
 * says what is written how: atomically through FILE.tmp for a regular file, in place for a
 * device or FIFO, symbolic links followed), "-" for the standard output, a one-line message
 * "PROG: FILE: why" on every failure, and clean-up of the temporaries on SIGINT, SIGTERM,
 * SIGHUP and SIGPIPE: the handler removes every pending FILE.tmp (unlink only, the paths
 * kept in static buffers) and re-raises the signal, so the program still dies of it. A
 * SIGKILL or a power loss leaves FILE.tmp behind; the next run that writes FILE replaces it.
 * A signal the program was started with ignored (nohup, a background job) stays ignored.
 * Opening a FIFO waits for its reader (as a shell's "> FIFO" does); these signals still stop
 * the program while it waits.
 * At most TOOL_OUTPUT_SLOTS files are open at a time. */
#ifndef MSD_TOOL_OUTPUT_H
#define MSD_TOOL_OUTPUT_H

#include "out_file.h"

#include <stdio.h>

#define TOOL_OUTPUT_SLOTS 2

typedef struct tool_output {
    msd_out_file file;
    FILE *f;          /* write here */
    const char *prog; /* "msd-sim", for the messages */
    const char *name; /* the path as given, or "standard output" */
    int slot;         /* the signal clean-up slot, -1 when none */
    int reported;     /* the failure message was printed */
    int is_stdout;    /* the standard output */
} tool_output;

/* Opens path (NULL or "-": the standard output). 0 after the message on failure. */
int tool_output_open(tool_output *t, const char *prog, const char *path);

/* 1 while the writes so far succeeded; 0 (after the message, printed once) when one failed. */
int tool_output_ok(tool_output *t);

/* Completes the file; 1 on success, 0 after the message. */
int tool_output_close(tool_output *t);

/* Drops the output (the temporary removed, the target untouched). */
void tool_output_discard(tool_output *t);

/* 1 when dir is a directory the program may create files in (POSIX: stat and access; elsewhere
 * not checked); else 0 after the message "WHAT DIR: why". */
int tool_output_dir_ok(const char *what, const char *dir);

#endif /* MSD_TOOL_OUTPUT_H */
