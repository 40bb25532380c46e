/*
 * tests/test_cli.c — the domeblend command as a user runs it: --help,
 * --version, unknown commands, diff and replay end to end, on fixtures made
 * in a private temporary folder.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "sim/io/png.h"
#include "tests/support/cli_check.h"
#include "tests/support/tmpdir.h"


/* An indexed PNG whose index is f(x, y); returns its path in buf. */
static const char *make_png(const tmpdir *t, const char *name, int w, int h,
                            uint8_t (*f)(int x, int y), const gc_rgb *pal, char *buf, size_t cap)
{
    uint8_t *idx = malloc((size_t)w * h);
    assert_non_null(idx);
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++)
            idx[y * w + x] = f(x, y);
    gc_rgb grey[256];
    for (int i = 0; i < 256; i++)
        grey[i] = (gc_rgb){(uint8_t)i, (uint8_t)i, (uint8_t)i};
    db_error err = {0};
    tmpdir_file(t, name, buf, cap);
    assert_int_equal(pngio_write_indexed(buf, w, h, idx, pal ? pal : grey, NULL, &err), 0);
    free(idx);
    return buf;
}

static uint8_t ramp(int x, int y)
{
    return (uint8_t)(x * 16 + y);
}

/* ramp, but 12 pixels differ: row 1 x = 2..7 by +1, row 3 x = 0..5 by 100. */
static uint8_t ramp_changed(int x, int y)
{
    if (y == 1 && x >= 2)
        return (uint8_t)(ramp(x, y) + 1);
    if (y == 3 && x <= 5)
        return (uint8_t)(ramp(x, y) + 100);
    return ramp(x, y);
}

/* Reads path with png_read; fails the test with its message if it cannot. */
static void read_ok(const char *path, pngio_image *img)
{
    db_error err = {0};
    if (pngio_read(path, NULL, img, &err) != 0)
        fail_msg("%s", err.msg);
}

/* ---- frame ----------------------------------------------------------------- */

static void test_help_prints_the_synopsis_on_stdout(void **state)
{
    (void)state;
    cli_result r;
    CLI_RUN(&r, "--help");
    assert_int_equal(r.status, 0);
    cli_check_contains(r.out, "domeblend render SCENE [-o DIR]");
    cli_check_contains(r.out, "domeblend replay TRACE [-o DIR]");
    cli_check_contains(r.out, "domeblend diff A.png B.png [-o DIFF.png]");
    cli_check_contains(r.out, "domeblend bench");
    assert_int_equal(r.errlen, 0);
    cli_result_free(&r);
}

static void test_version_prints_name_and_version(void **state)
{
    (void)state;
    cli_result r;
    CLI_RUN(&r, "--version");
    assert_int_equal(r.status, 0);
#ifdef DOMEBLEND_VERSION
    assert_string_equal(r.out, "domeblend " DOMEBLEND_VERSION "\n");
#else
    assert_memory_equal(r.out, "domeblend ", 10);
#endif
    cli_result_free(&r);
}

static void test_no_command_prints_usage_on_stderr_and_exits_2(void **state)
{
    (void)state;
    cli_result r;
    const char *none[] = {NULL};
    assert_int_equal(cli_run(none, &r), 0);
    assert_int_equal(r.status, 2);
    assert_int_equal(r.outlen, 0);
    cli_check_contains(r.err, "usage: domeblend");
    cli_result_free(&r);
}

static void test_unknown_command_exits_2_with_message(void **state)
{
    (void)state;
    cli_result r;
    CLI_RUN(&r, "frobnicate", "x");
    assert_int_equal(r.status, 2);
    cli_check_contains(r.err, "domeblend: unknown command 'frobnicate'");
    cli_check_contains(r.err, "usage: domeblend");
    assert_int_equal(r.outlen, 0);
    cli_result_free(&r);
    CLI_RUN(&r, "--frobnicate");
    assert_int_equal(r.status, 2);
    cli_check_contains(r.err, "domeblend: unknown option '--frobnicate'");
    cli_result_free(&r);
}

static void test_command_help_goes_to_the_command(void **state)
{
    (void)state;
    static const char *const cmds[] = {"render", "gen", "replay", "diff", "report", "bench"};
    for (size_t i = 0; i < sizeof cmds / sizeof cmds[0]; i++) {
        char want[64];
        snprintf(want, sizeof want, "usage: domeblend %s", cmds[i]);
        cli_result r, h;
        CLI_RUN(&r, cmds[i], "--help");
        assert_int_equal(r.status, 0);
        cli_check_contains(r.out, want);
        CLI_RUN(&h, "help", cmds[i]);
        assert_int_equal(h.status, 0);
        assert_string_equal(h.out, r.out);
        cli_result_free(&r);
        cli_result_free(&h);
    }
}

static void test_output_that_cannot_be_written_exits_3(void **state)
{
    (void)state;
    cli_result r;
    const char *args[] = {"--help", NULL};
    assert_int_equal(cli_run_redirected(args, NULL, "/dev/full", &r), 0);
    assert_int_equal(r.status, 3);
    cli_check_contains(r.err, "domeblend: stdout: ");
    cli_result_free(&r);
}

/* ---- diff ------------------------------------------------------------------ */

static void test_diff_of_identical_images_exits_0(void **state)
{
    tmpdir *t = *state;
    char a[1024], b[1024];
    make_png(t, "a.png", 8, 4, ramp, NULL, a, sizeof a);
    make_png(t, "b.png", 8, 4, ramp, NULL, b, sizeof b);
    cli_result r;
    CLI_RUN(&r, "diff", a, b);
    assert_int_equal(r.status, 0);
    assert_string_equal(r.out, "differ=0 total=32\n");
    assert_int_equal(r.errlen, 0);
    cli_result_free(&r);
}

static void test_diff_counts_and_lists_the_first_ten_in_row_order(void **state)
{
    tmpdir *t = *state;
    char a[1024], b[1024];
    make_png(t, "a.png", 8, 4, ramp, NULL, a, sizeof a);
    make_png(t, "b.png", 8, 4, ramp_changed, NULL, b, sizeof b);
    cli_result r;
    CLI_RUN(&r, "diff", a, b);
    assert_int_equal(r.status, 1);
    assert_string_equal(r.out,
                        "differ=12 total=32\n"
                        "x=2 y=1 a=33 b=34\n"
                        "x=3 y=1 a=49 b=50\n"
                        "x=4 y=1 a=65 b=66\n"
                        "x=5 y=1 a=81 b=82\n"
                        "x=6 y=1 a=97 b=98\n"
                        "x=7 y=1 a=113 b=114\n"
                        "x=0 y=3 a=3 b=103\n"
                        "x=1 y=3 a=19 b=119\n"
                        "x=2 y=3 a=35 b=135\n"
                        "x=3 y=3 a=51 b=151\n");
    cli_result_free(&r);
}

static void test_diff_reports_a_palette_difference_but_indices_decide(void **state)
{
    tmpdir *t = *state;
    char a[1024], b[1024];
    gc_rgb pal[256];
    for (int i = 0; i < 256; i++)
        pal[i] = (gc_rgb){(uint8_t)i, (uint8_t)i, (uint8_t)i};
    pal[7].g = 0;
    pal[9].b = 1;
    make_png(t, "a.png", 8, 4, ramp, NULL, a, sizeof a);
    make_png(t, "b.png", 8, 4, ramp, pal, b, sizeof b);
    cli_result r;
    CLI_RUN(&r, "diff", a, b);
    assert_int_equal(r.status, 0);
    assert_string_equal(r.out, "differ=0 total=32\npalette differs at 2 entries (first: index 7)\n");
    cli_result_free(&r);
}

static void test_diff_size_mismatch_exits_2_naming_both(void **state)
{
    tmpdir *t = *state;
    char a[1024], b[1024];
    make_png(t, "a.png", 8, 4, ramp, NULL, a, sizeof a);
    make_png(t, "b.png", 4, 4, ramp, NULL, b, sizeof b);
    cli_result r;
    CLI_RUN(&r, "diff", a, b);
    assert_int_equal(r.status, 2);
    char want[2200];
    snprintf(want, sizeof want, "domeblend: %s: 8x4 but %s: 4x4\n", a, b);
    assert_string_equal(r.err, want);
    assert_int_equal(r.outlen, 0);
    cli_result_free(&r);
}

static void test_diff_refuses_an_rgb_png(void **state)
{
    tmpdir *t = *state;
    char a[1024], b[1024];
    db_error err;
    make_png(t, "a.png", 2, 2, ramp, NULL, a, sizeof a);
    uint8_t rgb[12] = {0};
    tmpdir_file(t, "rgb.png", b, sizeof b);
    assert_int_equal(pngio_write_rgb(b, 2, 2, rgb, NULL, &err), 0);
    cli_result r;
    CLI_RUN(&r, "diff", a, b);
    assert_int_equal(r.status, 2);
    char want[1100];
    snprintf(want, sizeof want, "domeblend: %s: not an indexed PNG", b);
    cli_check_contains(r.err, want);
    cli_result_free(&r);
}

static void test_diff_missing_file_exits_2_with_message(void **state)
{
    tmpdir *t = *state;
    char a[1024], b[1024];
    make_png(t, "a.png", 2, 2, ramp, NULL, a, sizeof a);
    tmpdir_file(t, "missing.png", b, sizeof b);
    cli_result r;
    CLI_RUN(&r, "diff", a, b);
    assert_int_equal(r.status, 2);
    cli_check_contains(r.err, "domeblend: ");
    cli_check_contains(r.err, "missing.png: No such file or directory");
    cli_result_free(&r);
}

static void test_diff_usage_errors_exit_2(void **state)
{
    tmpdir *t = *state;
    char a[1024];
    make_png(t, "a.png", 2, 2, ramp, NULL, a, sizeof a);
    cli_result r;
    CLI_RUN(&r, "diff", a);
    assert_int_equal(r.status, 2);
    cli_check_contains(r.err, "domeblend: diff: ");
    cli_result_free(&r);
    CLI_RUN(&r, "diff", a, a, "--colour");
    assert_int_equal(r.status, 2);
    cli_check_contains(r.err, "unknown option '--colour'");
    cli_result_free(&r);
    CLI_RUN(&r, "diff", a, a, "-o");
    assert_int_equal(r.status, 2);
    cli_check_contains(r.err, "-o needs a file name");
    cli_result_free(&r);
}

static void test_diff_writes_the_difference_image(void **state)
{
    tmpdir *t = *state;
    char a[1024], b[1024], d[1024];
    make_png(t, "a.png", 8, 4, ramp, NULL, a, sizeof a);
    make_png(t, "b.png", 8, 4, ramp_changed, NULL, b, sizeof b);
    tmpdir_file(t, "d.png", d, sizeof d);
    cli_result r;
    CLI_RUN(&r, "diff", a, b, "-o", d);
    assert_int_equal(r.status, 1);
    cli_result_free(&r);

    pngio_image img;
    read_ok(d, &img);
    assert_non_null(img.rgb);
    assert_int_equal(img.w, 8);
    assert_int_equal(img.h, 4);
    const uint8_t *same = img.rgb + 3 * (0 * 8 + 5);      /* index 80 */
    assert_int_equal(same[0], 20);
    assert_int_equal(same[1], 20);
    assert_int_equal(same[2], 20);
    const uint8_t *near = img.rgb + 3 * (1 * 8 + 2);      /* |a - b| = 1 */
    const uint8_t *far = img.rgb + 3 * (3 * 8 + 0);       /* |a - b| = 100 */
    assert_true(near[0] >= 128);
    assert_true(far[0] > near[0]);
    assert_int_equal(near[1], 0);
    assert_int_equal(far[2], 0);
    pngio_image_free(&img);
}

static void test_diff_that_cannot_write_its_image_exits_3(void **state)
{
    tmpdir *t = *state;
    char a[1024], d[1024];
    make_png(t, "a.png", 2, 2, ramp, NULL, a, sizeof a);
    tmpdir_file(t, "no/such/d.png", d, sizeof d);
    cli_result r;
    CLI_RUN(&r, "diff", a, a, "-o", d);
    assert_int_equal(r.status, 3);
    cli_check_contains(r.err, "no/such/d.png");
    cli_result_free(&r);
}

/* ---- replay ---------------------------------------------------------------- */

/* Board A (8x4 at 0x300): pixels 7, 9 at (2, 1) and (3, 1) through DATA,
 * palette entry 5 = (10, 20, 30), line 3 filled with 0x42, the ID read back.
 * Board B (4x2 at 0x310): 0xAA at (1, 1). */
static const char good_trace[] =
    "domeblend-trace 1\n"
    "# two boards\n"
    "board A 0x300 8 4\n"
    "board B 0x310 4 2\n"
    "w 0x0300 0x02\n"
    "w 0x0301 0x00\n"
    "w 0x0302 0x01\n"
    "w 0x0303 0x00\n"
    "w 0x0304 0x07\n"
    "w 0x0304 0x09\n"
    "w 0x0308 0x05\n"
    "w 0x0309 0x0A\n"
    "w 0x0309 0x14\n"
    "w 0x0309 0x1E\n"
    "w 0x0300 0x00\n"
    "w 0x0302 0x03\n"
    "w 0x0305 0x07\n"
    "w 0x0306 0x00\n"
    "w 0x0307 0x42\n"
    "r 0x030E 0xDB\n"
    "\n"
    "w 0x0310 0x01\n"
    "w 0x0312 0x01\n"
    "w 0x0314 0xAA\n";

/* Puts text into DIR/name; trace gets its path, dir that of DIR/out. */
static void put_trace(const tmpdir *t, const char *name, const char *text, char *trace,
                      char *dir)
{
    assert_int_equal(tmpdir_put(t, name, text, strlen(text)), 0);
    tmpdir_file(t, name, trace, 1024);
    tmpdir_file(t, "out", dir, 1024);
}

static void test_replay_writes_each_boards_video_memory_and_palette(void **state)
{
    tmpdir *t = *state;
    char trace[1024], dir[1024], png[1100];
    put_trace(t, "good.trace", good_trace, trace, dir);
    cli_result r;
    CLI_RUN(&r, "replay", trace, "-o", dir);
    assert_int_equal(r.status, 0);
    assert_string_equal(r.out,
                        "board=A port=0x300 raster=8x4 accesses=16 read_mismatches=0 errors=0\n"
                        "board=B port=0x310 raster=4x2 accesses=3 read_mismatches=0 errors=0\n");
    assert_int_equal(r.errlen, 0);
    cli_result_free(&r);

    pngio_image img;
    snprintf(png, sizeof png, "%s/A.png", dir);
    read_ok(png, &img);
    assert_int_equal(img.w, 8);
    assert_int_equal(img.h, 4);
    assert_int_equal(img.npal, 256);
    uint8_t want[32] = {0};
    want[1 * 8 + 2] = 7;
    want[1 * 8 + 3] = 9;
    memset(want + 3 * 8, 0x42, 8);
    assert_memory_equal(img.idx, want, sizeof want);
    assert_int_equal(img.pal[5].r, 10);
    assert_int_equal(img.pal[5].g, 20);
    assert_int_equal(img.pal[5].b, 30);
    assert_int_equal(img.pal[6].r, 6);  /* the power-on grey ramp elsewhere */
    pngio_image_free(&img);

    snprintf(png, sizeof png, "%s/B.png", dir);
    read_ok(png, &img);
    uint8_t want_b[8] = {0, 0, 0, 0, 0, 0xAA, 0, 0};
    assert_memory_equal(img.idx, want_b, sizeof want_b);
    pngio_image_free(&img);
}

static void test_replay_reads_a_trace_from_stdin(void **state)
{
    tmpdir *t = *state;
    char trace[1024], dir[1024], png[1100];
    put_trace(t, "in.trace", good_trace, trace, dir);
    cli_result r;
    cli_check_run(&r, trace, "replay", "-", "-o", dir, (const char *)NULL);
    assert_int_equal(r.status, 0);
    cli_check_contains(r.out, "board=A port=0x300");
    cli_result_free(&r);
    struct stat st;
    snprintf(png, sizeof png, "%s/B.png", dir);
    assert_int_equal(stat(png, &st), 0);
}

static void test_replay_read_mismatch_warns_and_exits_0(void **state)
{
    tmpdir *t = *state;
    static const char text[] =
        "domeblend-trace 1\n"
        "board A 0x300 2 2\n"
        "w 0x0304 0x05\n"
        "r 0x030E 0x00\n";
    char trace[1024], dir[1024];
    put_trace(t, "mm.trace", text, trace, dir);
    cli_result r;
    CLI_RUN(&r, "replay", trace, "-o", dir);
    assert_int_equal(r.status, 0);
    cli_check_contains(r.out, "accesses=2 read_mismatches=1 ");
    cli_check_contains(r.err, "domeblend: warning: ");
    cli_check_contains(r.err, "first at line 4");
    cli_result_free(&r);
}

/* A bring-up trace with invalid accesses: replay still dumps the boards and
 * exits 0, and says on stderr why each access was invalid, naming its
 * line: the first ten, then how many more. */
static void test_replay_explains_invalid_accesses_on_stderr(void **state)
{
    tmpdir *t = *state;
    char text[2048] = "domeblend-trace 1\n"
                      "board A 0x300 8 4\n"
                      "w 0x0300 0x08\n"     /* X = W */
                      "w 0x0304 0x07\n"     /* line 4: DATA write off the raster */
                      "# error 0x0304 board=A bit=ADDR: what render --trace would add\n"
                      "w 0x0300 0x01\n"
                      "w 0x0304 0x09\n";    /* valid: (1, 0) */
    for (int i = 0; i < 11; i++)             /* lines 8..18: writes to ID */
        strcat(text, "w 0x030E 0x00\n");
    char trace[1024], dir[1024], want[16384], png[1100];
    put_trace(t, "bringup.trace", text, trace, dir);
    cli_result r;
    CLI_RUN(&r, "replay", trace, "-o", dir);
    assert_int_equal(r.status, 0);
    cli_check_contains(r.out,
                       "board=A port=0x300 raster=8x4 accesses=15 read_mismatches=0 errors=12\n");
    size_t n = (size_t)snprintf(want, sizeof want,
                                "domeblend: %s:4: board A: DATA write: X 8 past the raster (W 8)\n",
                                trace);
    for (int ln = 8; ln <= 16; ln++)
        n += (size_t)snprintf(want + n, sizeof want - n,
                              "domeblend: %s:%d: board A: write to read-only ID\n", trace, ln);
    snprintf(want + n, sizeof want - n, "domeblend: %s: 2 more invalid access(es) not shown\n",
             trace);
    assert_string_equal(r.err, want);
    cli_result_free(&r);
    pngio_image img;
    snprintf(png, sizeof png, "%s/A.png", dir);
    read_ok(png, &img);
    assert_int_equal(img.idx[1], 9);
    assert_int_equal(img.idx[7], 0);
    pngio_image_free(&img);
}

static void test_replay_of_a_bad_trace_exits_2_naming_file_and_line(void **state)
{
    tmpdir *t = *state;
    static const char text[] =
        "domeblend-trace 1\n"
        "board A 0x300 8 4\n"
        "w 0x0304 0x07\n"
        "w 0x0304 seven\n";
    char trace[1024], dir[1024], want[1100];
    put_trace(t, "bad.trace", text, trace, dir);
    cli_result r;
    CLI_RUN(&r, "replay", trace, "-o", dir);
    assert_int_equal(r.status, 2);
    snprintf(want, sizeof want, "domeblend: %s:4: ", trace);
    cli_check_contains(r.err, want);
    assert_int_equal(r.outlen, 0);
    cli_result_free(&r);
    /* Nothing was written for a trace that did not replay. */
    struct stat st;
    assert_int_not_equal(stat(dir, &st), 0);
}

static void test_replay_of_a_missing_trace_exits_2(void **state)
{
    tmpdir *t = *state;
    char trace[1024];
    tmpdir_file(t, "none.trace", trace, sizeof trace);
    cli_result r;
    CLI_RUN(&r, "replay", trace, "-o", t->path);
    assert_int_equal(r.status, 2);
    cli_check_contains(r.err, "none.trace: No such file or directory");
    cli_result_free(&r);
}

static void test_replay_into_an_unusable_folder_exits_3(void **state)
{
    tmpdir *t = *state;
    char trace[1024], dir[1024];
    put_trace(t, "good.trace", good_trace, trace, dir);
    assert_int_equal(tmpdir_put(t, "out", "x", 1), 0);  /* a file where the folder goes */
    cli_result r;
    CLI_RUN(&r, "replay", trace, "-o", dir);
    assert_int_equal(r.status, 3);
    cli_check_contains(r.err, "not a directory");
    cli_result_free(&r);
}

/* ---- report and its plot ------------------------------------------------- */

/* Fails the test unless every line of out is key=value fields separated by
 * single blanks (docs/cli.md, "Conventions"). */
static void check_key_value_lines(const char *out)
{
    assert_true(out[0] != '\0');
    for (const char *line = out; *line;) {
        size_t len = strcspn(line, "\n");
        const char *p = line, *end = line + len;
        while (p < end) {
            const char *k = p;
            while (p < end && (((*p >= 'a' && *p <= 'z')) || (*p >= '0' && *p <= '9') || *p == '_'))
                p++;
            if (p == k || p >= end || *p != '=')
                fail_msg("not a key=value line: '%.*s'", (int)len, line);
            const char *v = ++p;
            while (p < end && *p != ' ')
                p++;
            if (p == v || (p < end && p + 1 == end))
                fail_msg("not a key=value line: '%.*s'", (int)len, line);
            if (p < end)
                p++;
        }
        line = end + (*end == '\n');
    }
}

/* Fails the test when a file PWNED appeared in the current folder (the
 * one domeblend ran in) or in the test's, removing it first. */
static void check_not_pwned(const tmpdir *t)
{
    char there[600];
    const char *const where[] = {"PWNED", tmpdir_file(t, "PWNED", there, sizeof there)};
    for (int i = 0; i < 2; i++) {
        struct stat st;
        if (stat(where[i], &st) == 0) {
            unlink(where[i]);
            fail_msg("the folder name ran a command: %s exists", where[i]);
        }
    }
}

/* report -o DIR, DIR a new folder named name in the test's folder, at the
 * smallest raster; nothing injected, exit 0 and every stdout line
 * key=value. */
static void report_into(const tmpdir *t, const char *name, char *dir, size_t cap, cli_result *r)
{
    tmpdir_file(t, name, dir, cap);
    CLI_RUN(r, "report", "-o", dir, "--rasters", "64");
    check_not_pwned(t);
    if (r->status != 0)
        fail_msg("report -o '%s': exit %d\n%s", dir, r->status, r->err);
    check_key_value_lines(r->out);
}

/* A folder name is never script text: one that would inject a command into
 * a gnuplot script runs nothing and gets its plot, and so does one with a
 * quote. gnuplot's messages stay off stdout. */
static void test_report_folder_names_reach_no_shell(void **state)
{
    tmpdir *t = *state;
    if (!tmpdir_have_program("gnuplot")) {
        print_message("gnuplot not installed (sh mk/deps.sh gnuplot): plot runs skipped\n");
        skip();
    }
    static const char *const names[] = {"x'; print system(\"id > PWNED\"); '", "Bob's report"};
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++) {
        char dir[400], png[500];
        cli_result r;
        report_into(t, names[i], dir, sizeof dir, &r);
        snprintf(png, sizeof png, "%s/report.png", dir);
        struct stat st;
        if (stat(png, &st) != 0 || st.st_size == 0)
            fail_msg("no %s; stderr:\n%s", png, r.err);
        if (strstr(r.err, "gnuplot"))
            fail_msg("gnuplot said something:\n%s", r.err);
        cli_result_free(&r);
        tmpdir d;
        snprintf(d.path, sizeof d.path, "%s", dir);
        assert_int_equal(tmpdir_count(&d, ".tmp."), 0);
    }
}

/* A gnuplot that fails: the report still stands (exit 0), the plot is not
 * written, stderr says why with gnuplot's last lines, and no temporary is
 * left in the folder or in TMPDIR. */
static void test_report_with_a_failing_gnuplot_leaves_no_temporary(void **state)
{
    tmpdir *t = *state;
    char bin[1024], dir[400], png[500], want[1600];
    tmpdir_file(t, "bin", bin, sizeof bin);
    assert_int_equal(mkdir(bin, 0755), 0);
    assert_int_equal(tmpdir_put_program(t, "bin/gnuplot",
                                        "#!/bin/sh\n"
                                        "echo 'gnuplot says this on stdout'\n"
                                        "echo '\"plot.gp\" line 9: undefined variable: foo' >&2\n"
                                        "exit 1\n"),
                     0);
    tmpdir_env path, tmp;
    assert_int_equal(tmpdir_env_path_first(&path, bin), 0);
    assert_int_equal(tmpdir_env_set(&tmp, "TMPDIR", t->path), 0);
    cli_result r;
    report_into(t, "rep", dir, sizeof dir, &r);
    tmpdir_env_restore(&path);
    tmpdir_env_restore(&tmp);
    snprintf(want, sizeof want,
             "domeblend: warning: report: gnuplot exited with status 1; %s/report.png not "
             "written\n"
             "domeblend: gnuplot: gnuplot says this on stdout\n"
             "domeblend: gnuplot: \"plot.gp\" line 9: undefined variable: foo\n", dir);
    cli_check_contains(r.err, want);
    cli_result_free(&r);
    struct stat st;
    snprintf(png, sizeof png, "%s/report.png", dir);
    assert_int_not_equal(stat(png, &st), 0);
    snprintf(png, sizeof png, "%s/report.csv", dir);
    assert_int_equal(stat(png, &st), 0);
    tmpdir d;
    snprintf(d.path, sizeof d.path, "%s", dir);
    assert_int_equal(tmpdir_count(&d, ".tmp."), 0);
    assert_int_equal(tmpdir_count(&d, ""), 2);
    assert_int_equal(tmpdir_count(t, "domeblend-plot."), 0);
}

int main(void)
{
#define T(f) cmocka_unit_test_setup_teardown(f, tmpdir_setup, tmpdir_teardown)
    const struct CMUnitTest tests[] = {
        T(test_help_prints_the_synopsis_on_stdout),
        T(test_version_prints_name_and_version),
        T(test_no_command_prints_usage_on_stderr_and_exits_2),
        T(test_unknown_command_exits_2_with_message),
        T(test_command_help_goes_to_the_command),
        T(test_output_that_cannot_be_written_exits_3),
        T(test_diff_of_identical_images_exits_0),
        T(test_diff_counts_and_lists_the_first_ten_in_row_order),
        T(test_diff_reports_a_palette_difference_but_indices_decide),
        T(test_diff_size_mismatch_exits_2_naming_both),
        T(test_diff_refuses_an_rgb_png),
        T(test_diff_missing_file_exits_2_with_message),
        T(test_diff_usage_errors_exit_2),
        T(test_diff_writes_the_difference_image),
        T(test_diff_that_cannot_write_its_image_exits_3),
        T(test_replay_writes_each_boards_video_memory_and_palette),
        T(test_replay_reads_a_trace_from_stdin),
        T(test_replay_read_mismatch_warns_and_exits_0),
        T(test_replay_explains_invalid_accesses_on_stderr),
        T(test_replay_of_a_bad_trace_exits_2_naming_file_and_line),
        T(test_replay_of_a_missing_trace_exits_2),
        T(test_replay_into_an_unusable_folder_exits_3),
        T(test_report_folder_names_reach_no_shell),
        T(test_report_with_a_failing_gnuplot_leaves_no_temporary),
    };
#undef T
    return cmocka_run_group_tests(tests, NULL, NULL);
}
