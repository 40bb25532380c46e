/*
 * sim/io/atomic.c — output files that appear whole or not at all (docs/cli.md,
 * "Output files appear whole or not at all").
 *
 * The data goes to "PATH.tmp.XXXXXX" in the target's own folder (mkstemp),
 * so that the final rename(2) stays on one file system and is atomic: a
 * reader sees the old file or the new one, never half of it. Every step that
 * can report a late write error (ENOSPC, EDQUOT, EIO) is checked: ferror,
 * fflush, fsync and fclose; buffered stdio may only notice a full disk at the
 * flush.
 */
#include "sim/io/atomic.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#define ATOMIC_SUFFIX ".tmp.XXXXXX"

/* Formats "PATH: strerror(e)" into err. */
static void atomic_fail(char *err, size_t errlen, const char *path, const char *what, int e)
{
    if (err && errlen)
        snprintf(err, errlen, "%s: %s%s%s", path, what, *what ? ": " : "", strerror(e));
}

/* The permissions a plain fopen(path, "w") would give: 0666 less the umask.
 * mkstemp creates 0600, which would make every output private. umask(2) can
 * only be read by setting it, so it is set and put back at once (the command
 * is single-threaded). */
static mode_t atomic_file_mode(void)
{
    mode_t mask = umask(022);
    umask(mask);
    return 0666 & ~mask;
}

int atomic_open(atomic_file *a, const char *path, char *err, size_t errlen)
{
    a->f = NULL;
    a->path[0] = '\0';
    a->tmp[0] = '\0';
    size_t n = strlen(path);
    if (n == 0 || n + sizeof ATOMIC_SUFFIX > sizeof a->tmp) {
        atomic_fail(err, errlen, n ? path : "(empty path)", "", ENAMETOOLONG);
        return -1;
    }
    struct stat st;
    if (stat(path, &st) == 0 && !S_ISREG(st.st_mode)) {
        /* Never rename over a device, a folder or a pipe (root could
         * replace /dev/full itself). */
        if (err && errlen)
            snprintf(err, errlen, "%s: not a regular file", path);
        return -1;
    }
    memcpy(a->path, path, n + 1);
    memcpy(a->tmp, path, n);
    memcpy(a->tmp + n, ATOMIC_SUFFIX, sizeof ATOMIC_SUFFIX);

    int fd = mkstemp(a->tmp);
    if (fd < 0) {
        atomic_fail(err, errlen, path, "", errno);
        a->tmp[0] = '\0';
        return -1;
    }
    if (fchmod(fd, atomic_file_mode()) != 0 || !(a->f = fdopen(fd, "wb"))) {
        int e = errno;
        close(fd);
        unlink(a->tmp);
        a->tmp[0] = '\0';
        atomic_fail(err, errlen, path, "", e);
        return -1;
    }
    return 0;
}

/* Makes the rename itself durable: fsync of the containing folder. Best
 * effort, since some file systems refuse fsync on a directory; the data of
 * the file is already safe by then. */
static void atomic_sync_dir(const char *path)
{
    char dir[sizeof ((atomic_file *)0)->path];
    const char *slash = strrchr(path, '/');
    if (!slash) {
        strcpy(dir, ".");
    } else {
        size_t n = slash == path ? 1 : (size_t)(slash - path);
        memcpy(dir, path, n);
        dir[n] = '\0';
    }
    int fd = open(dir, O_RDONLY);
    if (fd >= 0) {
        (void)fsync(fd);
        close(fd);
    }
}

int atomic_commit(atomic_file *a, char *err, size_t errlen)
{
    if (!a->f) {
        atomic_fail(err, errlen, a->path[0] ? a->path : "(not open)", "", EBADF);
        return -1;
    }
    /* A failed fwrite earlier only leaves the stream's error flag; its errno
     * is normally still the one of that write (nothing since had reason to
     * change it), else the failure is reported as EIO. */
    int early = errno;
    FILE *f = a->f;
    a->f = NULL;
    int e = 0;
    const char *what = "";
    if (ferror(f)) {
        e = early ? early : EIO;
        what = "write";
    }
    if (fflush(f) != 0 && !e) {
        e = errno;
        what = "write";
    }
    if (!e && fsync(fileno(f)) != 0) {
        e = errno;
        what = "fsync";
    }
    if (fclose(f) != 0 && !e) {
        e = errno;
        what = "close";
    }
    if (!e && rename(a->tmp, a->path) != 0) {
        e = errno;
        what = "rename";
    }
    if (e) {
        unlink(a->tmp);
        a->tmp[0] = '\0';
        atomic_fail(err, errlen, a->path, what, e);
        return -1;
    }
    a->tmp[0] = '\0';
    atomic_sync_dir(a->path);
    return 0;
}

void atomic_abort(atomic_file *a)
{
    if (a->f) {
        fclose(a->f);
        a->f = NULL;
    }
    if (a->tmp[0]) {
        unlink(a->tmp);
        a->tmp[0] = '\0';
    }
}

int atomic_dir_open(atomic_dir *d, const char *dir, char *err, size_t errlen)
{
    size_t n = strlen(dir);
    static const char suffix[] = "/.domeblend-stage.XXXXXX";
    if (n + sizeof suffix > sizeof d->stage) {
        atomic_fail(err, errlen, dir, "", ENAMETOOLONG);
        return -1;
    }
    memcpy(d->dir, dir, n + 1);
    memcpy(d->stage, dir, n);
    memcpy(d->stage + n, suffix, sizeof suffix);
    if (!mkdtemp(d->stage)) {
        atomic_fail(err, errlen, dir, "", errno);
        d->stage[0] = '\0';
        return -1;
    }
    return 0;
}

const char *atomic_dir_stage(const atomic_dir *d)
{
    return d->stage;
}

/* Applies fn to every entry of the stage; stops at the first failure. */
static int atomic_dir_each(atomic_dir *d, int (*fn)(atomic_dir *, const char *, char *, size_t),
                           char *err, size_t errlen)
{
    DIR *dp = opendir(d->stage);
    if (!dp) {
        atomic_fail(err, errlen, d->stage, "", errno);
        return -1;
    }
    struct dirent *e;
    int rc = 0;
    while (rc == 0 && (e = readdir(dp)) != NULL)
        if (strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0)
            rc = fn(d, e->d_name, err, errlen);
    closedir(dp);
    return rc;
}

static int atomic_dir_move(atomic_dir *d, const char *name, char *err, size_t errlen)
{
    char from[8192], to[8192];
    snprintf(from, sizeof from, "%s/%s", d->stage, name);
    snprintf(to, sizeof to, "%s/%s", d->dir, name);
    if (rename(from, to) != 0) {
        atomic_fail(err, errlen, to, "rename", errno);
        return -1;
    }
    return 0;
}

static int atomic_dir_unlink(atomic_dir *d, const char *name, char *err, size_t errlen)
{
    (void)err;
    (void)errlen;
    char path[8192];
    snprintf(path, sizeof path, "%s/%s", d->stage, name);
    unlink(path);
    return 0;
}

int atomic_dir_commit(atomic_dir *d, char *err, size_t errlen)
{
    int rc = atomic_dir_each(d, atomic_dir_move, err, errlen);
    if (rc == 0) {
        char probe[8192];
        snprintf(probe, sizeof probe, "%s/.", d->dir);
        atomic_sync_dir(probe);
    }
    atomic_dir_abort(d);
    return rc;
}

void atomic_dir_abort(atomic_dir *d)
{
    if (!d->stage[0])
        return;
    atomic_dir_each(d, atomic_dir_unlink, NULL, 0);
    rmdir(d->stage);
    d->stage[0] = '\0';
}
