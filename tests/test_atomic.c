/* tests/test_atomic.c — sim/io/atomic.h: output files appear whole or not at all. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "sim/io/atomic.h"
#include "tests/support/tmpdir.h"

/* The whole content of path; fails the test when unreadable. */
static char *slurp(const char *path, size_t *len)
{
    char *buf = tmpdir_slurp(path, len);
    assert_non_null(buf);
    return buf;
}

static void assert_file_is(const char *path, const char *want)
{
    size_t len;
    char *got = slurp(path, &len);
    assert_int_equal(len, strlen(want));
    assert_memory_equal(got, want, len);
    free(got);
}

/* Opens DIR/name through atomic_open (its path into path), after putting
 * old there when not NULL; fails the test when it cannot. */
static void open_in(tmpdir *t, const char *name, const char *old, char *path, atomic_file *a)
{
    db_error err = {0};
    if (old)
        assert_int_equal(tmpdir_put(t, name, old, strlen(old)), 0);
    tmpdir_file(t, name, path, 1024);
    if (atomic_open(a, path, &err) != 0)
        fail_msg("%s", err.msg);
}

static void test_commit_creates_the_file_whole(void **state)
{
    tmpdir *t = *state;
    char path[1024];
    db_error err = {0};
    atomic_file a;
    open_in(t, "out.txt", NULL, path, &a);
    for (int i = 0; i < 1000; i++)
        fprintf(a.f, "line %d\n", i);
    assert_int_equal(atomic_commit(&a, &err), 0);

    size_t want = 0;
    for (int i = 0; i < 1000; i++)
        want += (size_t)snprintf(NULL, 0, "line %d\n", i);
    size_t len;
    char *got = slurp(path, &len);
    assert_int_equal(len, want);
    assert_memory_equal(got, "line 0\nline 1\n", 14);
    assert_non_null(strstr(got, "line 999\n"));
    free(got);
    assert_int_equal(tmpdir_count(t, ".tmp."), 0);
    assert_int_equal(tmpdir_count(t, ""), 1);
}

static void test_target_is_absent_until_commit(void **state)
{
    tmpdir *t = *state;
    char path[1024];
    db_error err = {0};
    atomic_file a;
    open_in(t, "late.txt", NULL, path, &a);
    fputs("partial", a.f);
    fflush(a.f);
    struct stat st;
    assert_int_not_equal(stat(path, &st), 0);
    assert_int_equal(tmpdir_count(t, "late.txt.tmp."), 1);
    assert_int_equal(atomic_commit(&a, &err), 0);
    assert_file_is(path, "partial");
}

static void test_abort_leaves_nothing(void **state)
{
    tmpdir *t = *state;
    char path[1024];
    atomic_file a;
    open_in(t, "gone.txt", NULL, path, &a);
    fputs("never seen", a.f);
    atomic_abort(&a);
    assert_int_equal(tmpdir_count(t, ""), 0);
    /* A second abort is harmless. */
    atomic_abort(&a);
}

static void test_abort_keeps_the_older_file(void **state)
{
    tmpdir *t = *state;
    char path[1024];
    atomic_file a;
    open_in(t, "keep.txt", "old", path, &a);
    fputs("new content", a.f);
    atomic_abort(&a);
    assert_file_is(path, "old");
    assert_int_equal(tmpdir_count(t, ".tmp."), 0);
}

static void test_commit_replaces_the_older_file(void **state)
{
    tmpdir *t = *state;
    char path[1024];
    db_error err = {0};
    atomic_file a;
    open_in(t, "repl.txt", "old old old", path, &a);
    fputs("new", a.f);
    assert_int_equal(atomic_commit(&a, &err), 0);
    assert_file_is(path, "new");
    assert_int_equal(tmpdir_count(t, ""), 1);
}

static void test_open_in_a_missing_folder_fails_with_message(void **state)
{
    tmpdir *t = *state;
    char path[1024];
    db_error err = {0};
    tmpdir_file(t, "no/such/dir/x.png", path, sizeof path);
    atomic_file a;
    assert_int_equal(atomic_open(&a, path, &err), DB_ERR_IO);
    assert_non_null(strstr(err.msg, path));
    assert_non_null(strstr(err.msg, strerror(ENOENT)));
    assert_int_equal(tmpdir_count(t, ""), 0);
}

/* A target that exists but is not a regular file (a folder, a device such
 * as /dev/full, a pipe) is refused at open: renaming over it would replace
 * it, and as root even a device node. Nothing is created. */
static void test_open_refuses_a_target_that_is_not_a_regular_file(void **state)
{
    tmpdir *t = *state;
    char path[1024];
    db_error err = {0};
    tmpdir_file(t, "adir", path, sizeof path);
    assert_int_equal(mkdir(path, 0777), 0);
    atomic_file a;
    assert_int_equal(atomic_open(&a, path, &err), DB_ERR_IO);
    assert_non_null(strstr(err.msg, "not a regular file"));
    struct stat st;
    assert_int_equal(stat(path, &st), 0);
    assert_true(S_ISDIR(st.st_mode));
    assert_int_equal(tmpdir_count(t, ".tmp."), 0);
    assert_int_equal(atomic_open(&a, "/dev/full", &err), DB_ERR_IO);
    assert_non_null(strstr(err.msg, "/dev/full: not a regular file"));
    assert_int_equal(stat("/dev/full", &st), 0);
    assert_true(S_ISCHR(st.st_mode));
}

/* A staged set: nothing appears in the folder until commit, then all of
 * it; an abort leaves the older files and removes the stage. */
static void test_staged_set_appears_together_or_not_at_all(void **state)
{
    tmpdir *t = *state;
    char path[1024], older[1024];
    db_error err = {0};
    assert_int_equal(tmpdir_put(t, "A.png", "older", 5), 0);
    tmpdir_file(t, "A.png", older, sizeof older);
    atomic_dir d;
    assert_int_equal(atomic_dir_open(&d, t->path, &err), 0);
    snprintf(path, sizeof path, "%s/A.png", atomic_dir_stage(&d));
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    fputs("newer", f);
    fclose(f);
    snprintf(path, sizeof path, "%s/B.png", atomic_dir_stage(&d));
    f = fopen(path, "wb");
    assert_non_null(f);
    fclose(f);
    size_t n;
    char *data = tmpdir_slurp(older, &n);
    assert_string_equal(data, "older");
    free(data);
    assert_int_equal(tmpdir_count(t, "B.png"), 0);
    atomic_dir_abort(&d);
    assert_int_equal(tmpdir_count(t, ".domeblend-stage"), 0);
    data = tmpdir_slurp(older, &n);
    assert_string_equal(data, "older");
    free(data);
    assert_int_equal(atomic_dir_open(&d, t->path, &err), 0);
    snprintf(path, sizeof path, "%s/A.png", atomic_dir_stage(&d));
    f = fopen(path, "wb");
    assert_non_null(f);
    fputs("newer", f);
    fclose(f);
    assert_int_equal(atomic_dir_commit(&d, &err), 0);
    data = tmpdir_slurp(older, &n);
    assert_string_equal(data, "newer");
    free(data);
    assert_int_equal(tmpdir_count(t, ".domeblend-stage"), 0);
}

/* A write error (EFBIG from a file size limit, standing in for ENOSPC)
 * fails the commit and leaves the older file as it was: once from a write
 * larger than the stdio buffer (it fails in fwrite), once from a small one
 * that only reaches the file at the commit's fflush. */
static void test_commit_reports_a_late_write_error(void **state)
{
    tmpdir *t = *state;
    static const size_t sizes[] = {65536, 100};
    static char block[65536];
    memset(block, 'x', sizeof block);
    for (size_t i = 0; i < sizeof sizes / sizeof sizes[0]; i++) {
        char path[1024];
        db_error err = {0};
        atomic_file a;
        open_in(t, "big.bin", "older", path, &a);
        tmpdir_fsize lim;
        assert_int_equal(tmpdir_fsize_limit(&lim, 16), 0);
        fwrite(block, 1, sizes[i], a.f);
        int rc = atomic_commit(&a, &err);
        tmpdir_fsize_restore(&lim);

        assert_int_equal(rc, DB_ERR_IO);
        assert_non_null(strstr(err.msg, path));
        assert_non_null(strstr(err.msg, strerror(EFBIG)));
        assert_file_is(path, "older");
        assert_int_equal(tmpdir_count(t, ".tmp."), 0);
    }
}

static void test_file_mode_follows_the_umask(void **state)
{
    tmpdir *t = *state;
    char path[1024];
    db_error err = {0};
    tmpdir_file(t, "mode.txt", path, sizeof path);
    mode_t old = umask(027);
    atomic_file a;
    assert_int_equal(atomic_open(&a, path, &err), 0);
    assert_int_equal(atomic_commit(&a, &err), 0);
    umask(old);
    struct stat st;
    assert_int_equal(stat(path, &st), 0);
    assert_int_equal(st.st_mode & 0777, 0640);
}

static void test_open_refuses_a_path_too_long_for_the_temp_name(void **state)
{
    (void)state;
    /* Fits atomic_file.path but not with ".tmp.XXXXXX" appended. */
    char path[sizeof ((atomic_file *)0)->tmp - 4];
    memset(path, 'a', sizeof path - 1);
    path[sizeof path - 1] = '\0';
    db_error err = {0};
    atomic_file a;
    assert_int_equal(atomic_open(&a, path, &err), DB_ERR_IO);
    assert_non_null(strstr(err.msg, strerror(ENAMETOOLONG)));
    assert_null(a.f);
}

int main(void)
{
#define T(f) cmocka_unit_test_setup_teardown(f, tmpdir_setup, tmpdir_teardown)
    const struct CMUnitTest tests[] = {
        T(test_commit_creates_the_file_whole),
        T(test_target_is_absent_until_commit),
        T(test_abort_leaves_nothing),
        T(test_abort_keeps_the_older_file),
        T(test_commit_replaces_the_older_file),
        T(test_open_in_a_missing_folder_fails_with_message),
        T(test_open_refuses_a_target_that_is_not_a_regular_file),
        T(test_staged_set_appears_together_or_not_at_all),
        T(test_commit_reports_a_late_write_error),
        T(test_file_mode_follows_the_umask),
        T(test_open_refuses_a_path_too_long_for_the_temp_name),
    };
#undef T
    return cmocka_run_group_tests(tests, NULL, NULL);
}
