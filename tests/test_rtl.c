/* SPDX-License-Identifier: MIT */
/*
 * tests/test_rtl.c — the RTL board (hw/rtl/gc_board.v), simulated cycle by
 * cycle by build/domeblend-rtl (Verilator), passes the project's own
 * checks through the board protocol (docs/rtl.md, "The simulated board"):
 *   - conform, one board and two (256 x 16: every check runs, over-refused
 *     too, and a reset's memory clear is short);
 *   - conform's seeded differential run of 100 000 accesses;
 *   - render --verify of the default dome on two 1024 x 1024 boards: no
 *     mismatch, the PNGs those of the in-process render;
 *   - domeblend-rtl frame of the demo's trace with the pattern: the
 *     multiplier's output equals render --input pattern's, byte for byte.
 * Every test is skipped (and counted so) where domeblend-rtl was not built:
 * no verilator. Servers listen on a Unix socket in the test's folder and
 * are stopped by their pid.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "hw/conform/conform.h"
#include "hw/link/remote.h"
#include "tests/support/board_proc.h"
#include "tests/support/cli_check.h"
#include "tests/support/tmpdir.h"

#define SCENE       "fixtures/dome-2e6.scene"
#define CHECK_WXH   "256x16"
#define SERVER_LIFE 600         /* s: a whole render of the dome, with margin */

/* build/domeblend-rtl beside $DOMEBLEND (or $DOMEBLEND_RTL); skips the
 * test when it was not built. */
static const char *rtl_bin(char *buf, size_t cap)
{
    const char *env = getenv("DOMEBLEND_RTL");
    if (env && *env) {
        snprintf(buf, cap, "%s", env);
    } else {
        const char *d = getenv("DOMEBLEND");
        const char *slash = d ? strrchr(d, '/') : NULL;
        if (slash)
            snprintf(buf, cap, "%.*s/domeblend-rtl", (int)(slash - d), d);
        else
            snprintf(buf, cap, "build/domeblend-rtl");
    }
    if (access(buf, X_OK) != 0) {
        print_message("%s not built (no verilator: sh mk/deps.sh verilator): skipped\n", buf);
        skip();
    }
    return buf;
}

static int setup(void **state)
{
    return tmpdir_setup(state);
}

static int teardown(void **state)
{
    board_proc_stop_all();
    return tmpdir_teardown(state);
}

static const char *at(void **state, const char *name, char *buf, size_t cap)
{
    return tmpdir_file(*state, name, buf, cap);
}

#define expect_exit(r, status) expect_exit_at(r, status, __LINE__)
static void expect_exit_at(const cli_result *r, int status, int line)
{
    if (r->status != status)
        fail_msg("line %d: exit %d, want %d\nstdout:\n%s\nstderr:\n%s", line, r->status, status,
                 r->out, r->err);
}

/* domeblend-rtl board on T/rtl.sock with args (NULL-terminated), its
 * stderr (the figures it prints on exit) to T/rtl.log. */
static void start_rtl(void **state, board_proc *b, const char *const *args)
{
    char bin[512], sock[600], listen[700], log[600];
    rtl_bin(bin, sizeof bin);
    snprintf(listen, sizeof listen, "unix:%s", at(state, "rtl.sock", sock, sizeof sock));
    board_proc_set_life(SERVER_LIFE);
    if (board_proc_start_bin(b, bin, listen, args, at(state, "rtl.log", log, sizeof log)) != 0)
        fail_msg("domeblend-rtl board on %s: %s", listen, b->ready);
}

/* Stops the server (exit 0) and returns its log (free()). */
static char *stop_rtl(void **state, board_proc *b)
{
    assert_int_equal(board_proc_stop(b), 0);
    char log[600];
    size_t len;
    char *text = tmpdir_slurp(at(state, "rtl.log", log, sizeof log), &len);
    assert_non_null(text);
    return text;
}

/* The count after "key=" in text, or -1. */
static long long figure(const char *text, const char *key)
{
    char pat[64];
    snprintf(pat, sizeof pat, "%s=", key);
    const char *p = text ? strstr(text, pat) : NULL;
    return p ? strtoll(p + strlen(pat), NULL, 10) : -1;
}

/* ---- conform ----------------------------------------------------------------- */

static void test_conform_passes_on_one_simulated_board(void **state)
{
    board_proc b;
    char vcd[600];
    /* With a waveform of its first 20 simulated microseconds. */
    const char *const args[] = {"--raster", CHECK_WXH, "--vcd",
                                at(state, "w.vcd", vcd, sizeof vcd), "--vcd-window", "0,20",
                                NULL};
    start_rtl(state, &b, args);
    cli_result r;
    CLI_RUN(&r, "conform", "--board", b.addr, "--timeout", "60");
    expect_exit(&r, 0);
    /* The board has a queue: the board-specific check runs and passes. */
    cli_check_contains(r.out, "check=over-refused result=pass\n");
    cli_check_contains(r.out, "check=busy-drops result=pass\n");
    cli_check_contains(r.out, "conform: 43 passed, 0 failed, 1 skipped\n");
    cli_result_free(&r);
    char *log = stop_rtl(state, &b);
    /* The figures on exit: every cycle within the AT's 2.5 us. */
    cli_check_contains(log, "rtl board=A port=0x300 accesses=");
    assert_true(figure(log, "accesses") > 1000);
    assert_true(figure(log, "bclk") >= 6 * figure(log, "accesses"));
    assert_int_equal(figure(log, "long_waits"), 0);
    assert_true(figure(log, "frames") > 0);
    free(log);
    size_t len;
    char *wave = tmpdir_slurp(vcd, &len);
    assert_non_null(wave);
    cli_check_contains(wave, "$timescale 1ns $end");
    cli_check_contains(wave, " iochrdy_low $end");
    cli_check_contains(wave, "\n#20000\n");          /* the window's last instant */
    assert_null(strstr(wave, "\n#20010\n"));         /* and nothing after it */
    free(wave);
}

static void test_conform_passes_on_two_simulated_boards(void **state)
{
    board_proc b;
    const char *const args[] = {"--raster", CHECK_WXH, "--boards", "2", NULL};
    start_rtl(state, &b, args);
    cli_result r;
    CLI_RUN(&r, "conform", "--board", b.addr, "--timeout", "60");
    expect_exit(&r, 0);
    cli_check_contains(r.out, "check=isolation result=pass\n");
    cli_check_contains(r.out, "conform: 44 passed, 0 failed, 0 skipped\n");
    cli_result_free(&r);
    char *log = stop_rtl(state, &b);
    /* Each board ran every cycle (B on its own thread), and answered only
     * its own ports. */
    const char *logb = strstr(log, "rtl board=B port=0x310 ");
    assert_non_null(logb);
    assert_int_equal(figure(log, "conflicts"), 0);
    assert_int_equal(figure(logb, "conflicts"), 0);
    free(log);
}

/* conform's seeded differential run, 100 000 accesses against the golden
 * model, QFREE and BUSY masked as the board's own. */
static void test_random_diff_of_100000_accesses_finds_no_difference(void **state)
{
    board_proc b;
    const char *const args[] = {"--raster", CHECK_WXH, NULL};
    start_rtl(state, &b, args);
    remote_link *link = calloc(1, sizeof *link);
    isa_bus *bus = calloc(1, sizeof *bus);
    assert_non_null(link);
    assert_non_null(bus);
    db_error e;
    if (remote_open(link, b.addr, 60.0, &e) != DB_OK)
        fail_msg("%s", e.msg);
    isa_bus_init(bus);
    assert_int_equal(remote_attach(link, bus, &e), DB_OK);
    conform_options o = {.base = 0x300, .w = 256, .h = 16, .seed = 1988,
                         .random_accesses = 100000, .only = "random-diff"};
    conform_summary sum;
    assert_int_equal(conform_run(bus, &o, NULL, NULL, &sum, &e), DB_OK);
    assert_int_equal(remote_close(link, &e), DB_OK);
    assert_int_equal(sum.failed, 0);
    assert_int_equal(sum.passed, 1);
    free(link);
    free(bus);
    char *log = stop_rtl(state, &b);
    assert_true(figure(log, "accesses") >= 100000);
    free(log);
}

/* ---- render --verify, frame ----------------------------------------------------- */

static void test_render_verify_on_simulated_boards_equals_the_in_process_render(void **state)
{
    char emu[600], rtl[600], a[700], c[700];
    board_proc b;
    const char *const args[] = {"--boards", "2", NULL};
    start_rtl(state, &b, args);
    cli_result r;
    CLI_RUN(&r, "render", SCENE, "--method", "normal", "-o", at(state, "emu", emu, sizeof emu),
            "--quiet");
    expect_exit(&r, 0);
    cli_result_free(&r);
    CLI_RUN(&r, "render", SCENE, "--method", "normal", "-o", at(state, "rtl", rtl, sizeof rtl),
            "--board", b.addr, "--verify", "--timeout", "60", "--quiet");
    expect_exit(&r, 0);
    assert_int_equal(figure(r.out, "verify_mismatch_px"), 0);
    assert_int_equal(figure(strstr(r.out, "channel=B"), "verify_mismatch_px"), 0);
    assert_int_equal(figure(r.out, "verify_mismatch_pal"), 0);
    assert_int_equal(figure(strstr(r.out, "channel=B"), "verify_mismatch_pal"), 0);
    cli_result_free(&r);
    static const char *const pngs[] = {"A.png", "B.png", "dome.png", "seam.png"};
    for (int i = 0; i < 4; i++) {
        snprintf(a, sizeof a, "%s/%s", emu, pngs[i]);
        snprintf(c, sizeof c, "%s/%s", rtl, pngs[i]);
        cli_check_same_pixels(a, c);
    }
    char *log = stop_rtl(state, &b);
    assert_int_equal(figure(log, "long_waits"), 0);
    free(log);
}

static void test_frame_of_the_demo_trace_equals_render_with_the_pattern(void **state)
{
    char bin[512], emu[600], out[600], trace[600], a[700], c[700];
    rtl_bin(bin, sizeof bin);
    cli_result r;
    CLI_RUN(&r, "render", SCENE, "-o", at(state, "emu", emu, sizeof emu), "--input", "pattern",
            "--trace", at(state, "demo.trace", trace, sizeof trace), "--quiet");
    expect_exit(&r, 0);
    cli_result_free(&r);
    tmpdir_env env;
    assert_int_equal(tmpdir_env_set(&env, "DOMEBLEND", bin), 0);
    CLI_RUN(&r, "frame", trace, "--scene", SCENE, "--input", "pattern", "-o",
            at(state, "frame", out, sizeof out));
    tmpdir_env_restore(&env);
    expect_exit(&r, 0);
    cli_check_contains(r.out, "frame boards=2 ");
    cli_result_free(&r);
    static const char *const pngs[] = {"A.out.png", "B.out.png"};
    for (int i = 0; i < 2; i++) {
        snprintf(a, sizeof a, "%s/%s", emu, pngs[i]);
        snprintf(c, sizeof c, "%s/%s", out, pngs[i]);
        cli_check_same_pixels(a, c);
    }
}

/* ---- bad input ------------------------------------------------------------------ */

/* Runs domeblend-rtl with args (NULL-terminated) into r. */
static void run_rtl(void **state, cli_result *r, const char *const *args)
{
    (void)state;
    char bin[512];
    rtl_bin(bin, sizeof bin);
    tmpdir_env env;
    assert_int_equal(tmpdir_env_set(&env, "DOMEBLEND", bin), 0);
    if (cli_run(args, r) != 0)
        fail_msg("%s", r->err);
    tmpdir_env_restore(&env);
}

static void test_bad_input_is_refused_with_exit_2(void **state)
{
    char sock[600], listen[700], trace[600], dir[600];
    snprintf(listen, sizeof listen, "unix:%s", at(state, "x.sock", sock, sizeof sock));
    static const char head[] = "domeblend-trace 1\nboard A 0x320 64 48\nw 0x0320 0x01\n";
    assert_int_equal(tmpdir_put(*state, "t.trace", head, sizeof head - 1), 0);
    at(state, "t.trace", trace, sizeof trace);
    at(state, "f", dir, sizeof dir);
    const char *const no_model[] = {"board", "--listen", listen, "--raster", "64x64", NULL};
    const char *const no_scene[] = {"frame", trace, "--input", "pattern", "-o", dir, NULL};
    const char *const bad_base[] = {"frame", trace, "--input", "x.png", "-o", dir, NULL};
    const char *const unknown[] = {"flash", NULL};
    const struct {
        const char *const *args;
        const char *msg;
    } cases[] = {
        {no_model, "domeblend: no RTL model of a 64x64 raster in this build (1024x1024 256x16)\n"},
        {no_scene, "domeblend: frame: --input pattern needs --scene SCENE (the pattern is the "
                   "scene's)\n"},
        {bad_base, ": board A at 0x320 64x48: the simulated boards sit at 0x300, 0x310, ... "
                   "with one raster\n"},
        {unknown, "domeblend: unknown command 'flash' (board, frame, bench, rasters)\n"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        cli_result r;
        run_rtl(state, &r, cases[i].args);
        if (r.status != 2 || !strstr(r.err, cases[i].msg))
            fail_msg("case %zu: exit %d, stderr '%s'; want 2 and '%s'", i, r.status, r.err,
                     cases[i].msg);
        assert_string_equal(r.out, "");
        cli_result_free(&r);
    }
    assert_int_equal(access(dir, F_OK), -1);        /* no output folder */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_bad_input_is_refused_with_exit_2, setup, teardown),
        cmocka_unit_test_setup_teardown(test_conform_passes_on_one_simulated_board, setup,
                                        teardown),
        cmocka_unit_test_setup_teardown(test_conform_passes_on_two_simulated_boards, setup,
                                        teardown),
        cmocka_unit_test_setup_teardown(test_random_diff_of_100000_accesses_finds_no_difference,
                                        setup, teardown),
        cmocka_unit_test_setup_teardown(
            test_render_verify_on_simulated_boards_equals_the_in_process_render, setup, teardown),
        cmocka_unit_test_setup_teardown(test_frame_of_the_demo_trace_equals_render_with_the_pattern,
                                        setup, teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
