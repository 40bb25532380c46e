/*
 * tests/support/tmpdir.h — a private temporary folder per test (mkdtemp),
 * removed with everything in it at the end, so fixtures never outlive a run.
 */
#ifndef DOMEBLEND_TESTS_TMPDIR_H
#define DOMEBLEND_TESTS_TMPDIR_H

#include <stddef.h>
#include <sys/resource.h>

typedef struct {
    char path[512];
} tmpdir;

/* Creates $TMPDIR/domeblend-test.XXXXXX (or under /tmp). 0 or -1. */
int tmpdir_make(tmpdir *t);

/* Removes the folder and everything below it. 0 or -1. */
int tmpdir_remove(tmpdir *t);

/* Writes "DIR/name" into buf (of cap bytes) and returns buf. */
char *tmpdir_file(const tmpdir *t, const char *name, char *buf, size_t cap);

/* Entries directly in the folder whose name contains part ("" counts all). */
int tmpdir_count(const tmpdir *t, const char *part);

/* Writes len bytes to DIR/name (plain stdio, not atomic). 0 or -1. */
int tmpdir_put(const tmpdir *t, const char *name, const void *data, size_t len);

/* cmocka setup / teardown: *state becomes a fresh tmpdir *, removed after. */
int tmpdir_setup(void **state);
int tmpdir_teardown(void **state);

/* The whole content of path, NUL-terminated (free()), or NULL. */
char *tmpdir_slurp(const char *path, size_t *len);

/* A full disk that even root cannot ignore: writes past bytes fail with
 * EFBIG (RLIMIT_FSIZE, with SIGXFSZ ignored) until restored. */
typedef struct {
    struct rlimit old;
    void (*sig)(int);
} tmpdir_fsize;
int tmpdir_fsize_limit(tmpdir_fsize *l, size_t bytes);
void tmpdir_fsize_restore(tmpdir_fsize *l);

/* An allocation that really fails: RLIMIT_AS (address space) of bytes,
 * inherited by a child started before tmpdir_as_restore, so its malloc and
 * mmap return failure once the limit is reached. Set it only around a child
 * start: this process lives under it too. */
typedef struct {
    struct rlimit old;
} tmpdir_as;
int tmpdir_as_limit(tmpdir_as *l, size_t bytes);
void tmpdir_as_restore(tmpdir_as *l);

#endif
