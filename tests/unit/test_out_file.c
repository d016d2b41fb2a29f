/* test_out_file.c - the output-file room (src/out_file.c) on its own: the error kinds and
 * their messages (empty, too long before and after resolving links, loop, directory, socket,
 * a temporary that is a link), the standard output, discard, a target that stops being a
 * regular file during the run (not replaced), a rename that fails, writes that
 * fail (the file-size limit, EFBIG) leaving the old file and no temporary, permission bits
 * and owner kept, and msd_urdf_write_file through it. Works in MSD_OUT_WORK_DIR. */
#define _XOPEN_SOURCE 700
#include "test_files.h"

#include "msd_urdf.h"
#include "out_file.h"

#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdlib.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <sys/wait.h>
#ifdef __linux__
#include <sys/sysmacros.h>
#endif
#include <unistd.h>

#ifndef MSD_OUT_WORK_DIR
#error "MSD_OUT_WORK_DIR must name the test's directory"
#endif
#define MODEL MSD_TEST_DATA_DIR "/../models/four_body.urdf"

static msd_out_file o;
static msd_urdf_parser parser;
static msd_model model;

/* A character major with no driver: among 60-63 and 120-127 (LOCAL/EXPERIMENTAL USE, never
 * allocated dynamically), one that /proc/devices does not list; 0 when none or no list. */
static unsigned driverless_major(void)
{
    static const unsigned candidates[] = {60, 61, 62, 63, 120, 121, 122, 123, 124, 125, 126, 127};
    int used[sizeof(candidates) / sizeof(candidates[0])] = {0};
    FILE *f = fopen("/proc/devices", "r");
    if (f == NULL) {
        return 0;
    }
    char line[256];
    int in_char = 0;
    while (fgets(line, sizeof(line), f) != NULL) {
        unsigned maj = 0;
        if (strncmp(line, "Character devices:", 18) == 0) {
            in_char = 1;
        } else if (strncmp(line, "Block devices:", 14) == 0) {
            in_char = 0;
        } else if (in_char && sscanf(line, "%u", &maj) == 1) {
            for (size_t i = 0; i < sizeof(candidates) / sizeof(candidates[0]); ++i) {
                used[i] |= candidates[i] == maj;
            }
        }
    }
    fclose(f);
    for (size_t i = 0; i < sizeof(candidates) / sizeof(candidates[0]); ++i) {
        if (!used[i]) {
            return candidates[i];
        }
    }
    return 0;
}

static void describes(const char *fragment)
{
    char msg[512];
    msd_out_describe(&o, msg, sizeof(msg));
    CHECK_MSG(strstr(msg, fragment) != NULL, "'%s' lacks '%s'", msg, fragment);
}

static void errors_change_nothing_and_say_why(void)
{
    CHECK(msd_out_open(&o, "") == -1 && o.error == MSD_OUT_EMPTY && o.f == NULL);
    describes("empty path");
    static char longpath[MSD_OUT_PATH_MAX + 8];
    memset(longpath, 'p', sizeof(longpath) - 1);
    longpath[MSD_OUT_PATH_MAX - 4] = '\0'; /* 4092 bytes: with ".tmp" one too many */
    CHECK(msd_out_open(&o, longpath) == -1 && o.error == MSD_OUT_TOO_LONG);
    describes("path too long");
    /* too long only once a link is resolved: a relative target in a subdirectory */
    CHECK(mkdir("lt", 0755) == 0);
    memset(longpath, 'q', sizeof(longpath) - 1);
    longpath[4089] = '\0';
    CHECK(symlink(longpath, "lt/link") == 0);
    CHECK(msd_out_open(&o, "lt/link") == -1 && o.error == MSD_OUT_TOO_LONG);
    /* a link target of the longest length a link may have (4095 bytes) does not fit */
    longpath[4089] = 'q';
    longpath[4095] = '\0';
    if (symlink(longpath, "lt/longest") == 0) {
        CHECK(msd_out_open(&o, "lt/longest") == -1 && o.error == MSD_OUT_TOO_LONG);
    }
    /* a loop */
    CHECK(symlink("loop_b", "loop_a") == 0 && symlink("loop_a", "loop_b") == 0);
    CHECK(msd_out_open(&o, "loop_a") == -1 && o.error == MSD_OUT_LOOP);
    describes("more than 40 symbolic links");
    /* 40 links are followed, 41 are not */
    char name[32], next[32];
    for (int i = 0; i < 41; ++i) {
        snprintf(name, sizeof(name), "hop%d", i);
        snprintf(next, sizeof(next), i < 40 ? "hop%d" : "hop_end.txt", i + 1);
        CHECK(symlink(next, name) == 0);
    }
    CHECK(msd_out_open(&o, "hop1") == 0 && fputs("hops\n", o.f) >= 0 && msd_out_commit(&o) == 0);
    char buf[64];
    CHECK(tu_read_all("hop_end.txt", buf, sizeof(buf)) == 5);
    CHECK(msd_out_open(&o, "hop0") == -1 && o.error == MSD_OUT_LOOP);
    /* a directory, a socket */
    CHECK(msd_out_open(&o, ".") == -1 && o.error == MSD_OUT_NOT_FILE);
    describes("directory");
    const int sock = socket(AF_UNIX, SOCK_STREAM, 0);
    struct sockaddr_un addr;
    memset(&addr, 0, sizeof(addr));
    addr.sun_family = AF_UNIX;
    snprintf(addr.sun_path, sizeof(addr.sun_path), "sock");
    CHECK(sock >= 0 && bind(sock, (const struct sockaddr *)&addr, sizeof(addr)) == 0);
    CHECK(msd_out_open(&o, "sock") == -1 && o.error == MSD_OUT_NOT_FILE && !tu_exists("sock.tmp"));
    close(sock);
    /* a path through a regular file: the system's reason */
    tu_write_text("plain", "x\n");
    CHECK(msd_out_open(&o, "plain/x") == -1 && o.error == MSD_OUT_SYSTEM && o.sys_errno == ENOTDIR);
    describes("cannot stat: Not a directory");
    CHECK(msd_out_open(&o, "no_such_dir/x") == -1 && o.sys_errno == ENOENT);
    describes("cannot create the temporary file: No such file or directory");
    /* a device without a driver: the open itself fails (root). The major is a local/experimental
     * one outside the kernel's dynamic ranges (234-254, 384-511: 240 could be a watchdog there,
     * which an open arms) and absent from /proc/devices, so no driver is ever opened. */
    const unsigned nodriver = driverless_major();
    if (geteuid() == 0 && nodriver != 0 &&
        mknod("nodriver", S_IFCHR | 0600, makedev(nodriver, 0)) == 0) {
        CHECK(msd_out_open(&o, "nodriver") == -1 && o.error == MSD_OUT_SYSTEM && o.sys_errno == ENXIO);
        describes("cannot open: No such device or address");
        struct stat st;
        CHECK(lstat("nodriver", &st) == 0 && S_ISCHR(st.st_mode) && !tu_exists("nodriver.tmp"));
    }
    /* a temporary that is a symbolic link is not followed, not removed */
    tu_write_text("target.txt", "old\n");
    CHECK(symlink("victim.txt", "target.txt.tmp") == 0);
    tu_write_text("victim.txt", "victim\n");
    CHECK(msd_out_open(&o, "target.txt") == -1 && o.error == MSD_OUT_TMP_NOT_FILE);
    describes("target.txt.tmp exists and is not a regular file");
    CHECK(tu_read_all("target.txt", buf, sizeof(buf)) == 4 && tu_read_all("victim.txt", buf, sizeof(buf)) == 7);
    CHECK(unlink("target.txt.tmp") == 0);
    /* no error: described as such; commit of a closed file after an error stays an error */
    msd_out_open_stdout(&o);
    CHECK(o.f == stdout && msd_out_check(&o) == 0 && msd_out_commit(&o) == 0 && o.f == NULL);
    describes("no error");
    CHECK(msd_out_commit(&o) == 0);
    CHECK(msd_out_open(&o, "") == -1 && msd_out_commit(&o) == -1 && msd_out_check(&o) == -1);
    msd_out_describe(&o, buf, 0); /* nothing written, no crash */
}

static void discard_and_failed_rename_leave_the_old_file(void)
{
    char buf[64];
    tu_write_text("keep.txt", "old\n");
    CHECK(msd_out_open(&o, "keep.txt") == 0 && o.kind == MSD_OUT_ATOMIC);
    CHECK(strcmp(o.tmp, "keep.txt.tmp") == 0 && tu_exists("keep.txt.tmp"));
    fputs("new text\n", o.f);
    msd_out_discard(&o);
    CHECK(!tu_exists("keep.txt.tmp") && tu_read_all("keep.txt", buf, sizeof(buf)) == 4 && o.f == NULL);
    msd_out_discard(&o); /* twice: nothing */
    /* the target turns into a directory before the rename: not replaced */
    CHECK(msd_out_open(&o, "becomes_dir") == 0);
    fputs("text\n", o.f);
    CHECK(mkdir("becomes_dir", 0755) == 0 && mkdir("becomes_dir/x", 0755) == 0);
    CHECK(msd_out_commit(&o) == -1 && o.error == MSD_OUT_CHANGED);
    describes("changed while being written (no longer a regular file): not replaced");
    CHECK(!tu_exists("becomes_dir.tmp") && o.kind == MSD_OUT_CLOSED && tu_exists("becomes_dir/x"));
    /* absent at open, a symbolic link at commit (a long run): the link is not replaced */
    tu_write_text("victim2.txt", "victim\n");
    CHECK(msd_out_open(&o, "becomes_link") == 0);
    fputs("text\n", o.f);
    CHECK(symlink("victim2.txt", "becomes_link") == 0);
    CHECK(msd_out_commit(&o) == -1 && o.error == MSD_OUT_CHANGED);
    struct stat st;
    CHECK(lstat("becomes_link", &st) == 0 && S_ISLNK(st.st_mode) && !tu_exists("becomes_link.tmp"));
    CHECK(tu_read_all("victim2.txt", buf, sizeof(buf)) == 7);
    /* a regular file at open, a FIFO at commit: it stays a FIFO */
    tu_write_text("becomes_fifo", "old\n");
    CHECK(msd_out_open(&o, "becomes_fifo") == 0);
    fputs("text\n", o.f);
    CHECK(unlink("becomes_fifo") == 0 && mkfifo("becomes_fifo", 0644) == 0);
    CHECK(msd_out_commit(&o) == -1 && o.error == MSD_OUT_CHANGED);
    CHECK(lstat("becomes_fifo", &st) == 0 && S_ISFIFO(st.st_mode) && !tu_exists("becomes_fifo.tmp"));
    /* its directory replaced by a file: the check's own failure */
    CHECK(mkdir("moved", 0755) == 0);
    CHECK(msd_out_open(&o, "moved/x") == 0);
    CHECK(rename("moved", "moved_away") == 0);
    tu_write_text("moved", "a file\n");
    CHECK(msd_out_commit(&o) == -1 && o.error == MSD_OUT_SYSTEM && o.sys_errno == ENOTDIR);
    describes("cannot stat: Not a directory");
    /* the temporary removed by someone else: the rename fails, the target stays */
    tu_write_text("lost_tmp", "old\n");
    CHECK(msd_out_open(&o, "lost_tmp") == 0 && unlink(o.tmp) == 0);
    CHECK(msd_out_commit(&o) == -1 && o.error == MSD_OUT_SYSTEM && o.sys_errno == ENOENT);
    describes("cannot rename the temporary file onto it");
    CHECK(tu_read_all("lost_tmp", buf, sizeof(buf)) == 4);
    /* a FIFO is opened in place and dropped without a trace */
    CHECK(mkfifo("fifo", 0644) == 0);
    const int rd = open("fifo", O_RDONLY | O_NONBLOCK);
    CHECK(rd >= 0);
    CHECK(msd_out_open(&o, "fifo") == 0 && o.kind == MSD_OUT_DIRECT && o.tmp[0] == '\0');
    msd_out_discard(&o);
    close(rd);
    CHECK(lstat("fifo", &st) == 0 && S_ISFIFO(st.st_mode) && !tu_exists("fifo.tmp"));
}

/* In a child: the file-size limit makes every write past 4 KiB fail (EFBIG, SIGXFSZ ignored).
 * Returns the child's failure count. */
static int in_child_with_file_limit(void (*fn)(void))
{
    fflush(stdout);
    fflush(stderr);
    const pid_t pid = fork();
    if (pid == 0) {
        signal(SIGXFSZ, SIG_IGN);
        struct rlimit lim;
        if (getrlimit(RLIMIT_FSIZE, &lim) != 0) {
            _exit(99);
        }
        const rlim_t soft = lim.rlim_cur;
        lim.rlim_cur = 4096; /* the soft limit only: raised again before exit */
        if (setrlimit(RLIMIT_FSIZE, &lim) != 0) {
            _exit(99);
        }
        const int before = tu_failures; /* the child's own failures only */
        fn();
        lim.rlim_cur = soft;
        (void)setrlimit(RLIMIT_FSIZE, &lim);
        const int mine = tu_failures - before;
        exit(mine > 98 ? 98 : mine); /* exit: a coverage build writes its counters */
    }
    int status = 0;
    waitpid(pid, &status, 0);
    return WIFEXITED(status) ? WEXITSTATUS(status) : 100;
}

static void fill(FILE *f)
{
    for (int i = 0; i < 2000; ++i) {
        fputs("0123456789012345678901234567890123456789\n", f);
    }
}

static void big_writes(void)
{
    char buf[64];
    tu_write_text("big.txt", "old\n");
    /* found by msd_out_check during the writes */
    CHECK(msd_out_open(&o, "big.txt") == 0);
    fill(o.f);
    CHECK(msd_out_check(&o) == -1 && o.sys_errno == EFBIG);
    CHECK(msd_out_commit(&o) == -1 && !tu_exists("big.txt.tmp"));
    CHECK(tu_read_all("big.txt", buf, sizeof(buf)) == 4);
    /* found by commit alone */
    CHECK(msd_out_open(&o, "big.txt") == 0);
    fill(o.f);
    CHECK(msd_out_commit(&o) == -1 && o.error == MSD_OUT_SYSTEM);
    describes("cannot write: File too large");
    CHECK(!tu_exists("big.txt.tmp") && tu_read_all("big.txt", buf, sizeof(buf)) == 4);
    /* the tail in the buffer only: fflush fails at commit */
    CHECK(msd_out_open(&o, "big.txt") == 0);
    for (int i = 0; i < 4096 + 100; ++i) {
        fputc(i % 2 ? 'a' : '\n', o.f);
    }
    CHECK(msd_out_commit(&o) == -1 && o.sys_errno == EFBIG && !tu_exists("big.txt.tmp"));
    /* the library's writer: MSD_ERR_IO, the file untouched (the limit lowered below the
     * URDF's length) */
    struct rlimit lim;
    CHECK(getrlimit(RLIMIT_FSIZE, &lim) == 0);
    lim.rlim_cur = 512;
    CHECK(setrlimit(RLIMIT_FSIZE, &lim) == 0);
    CHECK_STATUS(msd_urdf_write_file(&model, "big", "big.txt"), MSD_ERR_IO);
    CHECK(!tu_exists("big.txt.tmp") && tu_read_all("big.txt", buf, sizeof(buf)) == 4);
}

static void failed_writes_leave_the_old_file(void)
{
    const int failures = in_child_with_file_limit(big_writes);
    CHECK_MSG(failures == 0, "the child: %d (99: no file limit; 100: it died)", failures);
}

#ifdef MSD_TEST_WRAP_FCHMOD
/* Linked with -Wl,--wrap=fchmod: the mode the temporary had when it was given its final one. */
int __real_fchmod(int fd, mode_t mode);
int __wrap_fchmod(int fd, mode_t mode);
static mode_t mode_before_fchmod = 07777;
int __wrap_fchmod(int fd, mode_t mode)
{
    struct stat st;
    mode_before_fchmod = fstat(fd, &st) == 0 ? (st.st_mode & 07777) : 07777;
    return __real_fchmod(fd, mode);
}
#endif

static void modes_and_owners_are_kept(void)
{
    struct stat st;
    umask(077);
    CHECK(msd_out_open(&o, "new600.txt") == 0 && msd_out_commit(&o) == 0);
    CHECK(stat("new600.txt", &st) == 0 && (st.st_mode & 0777) == 0600);
    umask(022);
    tu_write_text("m755.txt", "old\n");
    CHECK(chmod("m755.txt", 04755) == 0);
    CHECK(msd_out_open(&o, "m755.txt") == 0 && fputs("new\n", o.f) >= 0 && msd_out_commit(&o) == 0);
    CHECK_MSG(stat("m755.txt", &st) == 0 && (st.st_mode & 07777) == 0755, "mode %o",
              (unsigned)(st.st_mode & 07777)); /* the permission bits, not set-user-ID */
#ifdef MSD_TEST_WRAP_FCHMOD
    /* the temporary replacing a private file is never readable by others, not even empty */
    tu_write_text("private.txt", "secret\n");
    CHECK(chmod("private.txt", 0600) == 0);
    mode_before_fchmod = 07777;
    CHECK(msd_out_open(&o, "private.txt") == 0);
    CHECK_MSG(mode_before_fchmod == 0600, "the temporary was %o before fchmod",
              (unsigned)mode_before_fchmod);
    CHECK(msd_out_commit(&o) == 0);
    CHECK(stat("private.txt", &st) == 0 && (st.st_mode & 07777) == 0600);
#endif
    if (geteuid() == 0) {
        tu_write_text("owned.txt", "old\n");
        CHECK(chown("owned.txt", 1234, 5678) == 0);
        CHECK(msd_out_open(&o, "owned.txt") == 0 && msd_out_commit(&o) == 0);
        CHECK(stat("owned.txt", &st) == 0 && st.st_uid == 1234 && st.st_gid == 5678);
    } else {
        /* a file the user may not write is refused, as a shell would */
        tu_write_text("ro.txt", "old\n");
        CHECK(chmod("ro.txt", 0444) == 0);
        CHECK(msd_out_open(&o, "ro.txt") == -1 && o.sys_errno == EACCES && !tu_exists("ro.txt.tmp"));
        describes("cannot write: Permission denied");
    }
}

/* msd_urdf_write_file: a relative link in a subdirectory is followed, the result loads back;
 * too long a path is MSD_ERR_CAPACITY, a loop or a directory MSD_ERR_IO. */
static void urdf_writer_uses_it(void)
{
    CHECK(mkdir("u", 0755) == 0 && symlink("real.urdf", "u/link.urdf") == 0);
    CHECK_STATUS(msd_urdf_write_file(&model, "r", "u/link.urdf"), MSD_OK);
    static msd_model back;
    CHECK_STATUS(msd_urdf_load_file(&parser, "u/real.urdf", &back, NULL), MSD_OK);
    CHECK(back.n == model.n && memcmp(back.link, model.link, sizeof(model.link[0]) * (size_t)model.n) == 0);
    char target[64];
    CHECK(readlink("u/link.urdf", target, sizeof(target)) == 9);
    CHECK_STATUS(msd_urdf_write_file(&model, "r", "loop_a"), MSD_ERR_IO);
    CHECK_STATUS(msd_urdf_write_file(&model, "r", "lt/link"), MSD_ERR_CAPACITY);
    CHECK_STATUS(msd_urdf_write_file(&model, "r", "u"), MSD_ERR_IO);
    CHECK(!tu_exists("u.tmp"));
}

int main(void)
{
    if (tu_enter_work_dir(MSD_OUT_WORK_DIR, 1) != 0) {
        return 1;
    }
    umask(022);
    CHECK_STATUS(msd_urdf_load_file(&parser, MODEL, &model, NULL), MSD_OK);
    RUN(errors_change_nothing_and_say_why);
    RUN(discard_and_failed_rename_leave_the_old_file);
    RUN(failed_writes_leave_the_old_file);
    RUN(modes_and_owners_are_kept);
    RUN(urdf_writer_uses_it);
    return TU_RESULT();
}
