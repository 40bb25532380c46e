/* SPDX-License-Identifier: MIT */
/*
 * hw/rtl/verilator/rtl_main.c — `domeblend-rtl`: the RTL board simulated
 * by Verilator (rtl_sim.h) as boards behind hw/link/server (`board`), and as
 * the boards a trace is replayed into before one frame of each is scanned
 * out (`frame`). docs/rtl.md, "The simulated board"; docs/cli.md.
 */
#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#include "hw/model/flow.h"
#include "hw/model/gc.h"
#include "hw/rtl/verilator/rtl_sim.h"
#include "hw/link/server.h"
#include "hw/model/trace.h"
#include "hw/link/wire.h"
#include "sim/cli/cmd.h"
#include "sim/io/png.h"
#include "sim/optics/pattern.h"

#define RTL_DEFAULT_W 1024
#define RTL_DEFAULT_H 1024

/* One simulated board on the program's isa_bus. Every access is an ISA
 * cycle of the simulation, and also goes to a golden twin, whose counters
 * give the pixels the accepted FILLs wrote and the datasheet's modelled
 * time of the same traffic. With follow set (frame: a trace recorded on a
 * board with no queue), the device itself keeps the credit rule and the
 * BUSY wait, with reads that are not part of the trace. */
typedef struct {
    rtl_sim *sim;
    uint16_t base;
    char name[ISA_NAME_MAX];
    gc_board twin;
    int follow;
    gc_flow flow;
} rtl_dev;

static void rtl_dev_flow_in(void *ctx, uint16_t reg, uint8_t *buf, size_t n)
{
    rtl_dev *d = ctx;
    for (size_t i = 0; i < n; i++)
        buf[i] = rtl_sim_inb(d->sim, (uint16_t)(d->base + reg));
}

static uint8_t rtl_dev_read(void *dev, uint16_t off)
{
    rtl_dev *d = dev;
    if (d->follow && off == GC_REG_DATA)
        (void)gc_flow_drain(&d->flow);
    (void)gc_io_read(&d->twin, off);
    return rtl_sim_inb(d->sim, (uint16_t)(d->base + off));
}

static void rtl_dev_write(void *dev, uint16_t off, uint8_t v)
{
    rtl_dev *d = dev;
    if (d->follow && (off == GC_REG_DATA || off == GC_REG_FILL))
        gc_flow_post(&d->flow);
    gc_io_write(&d->twin, off, v);
    rtl_sim_outb(d->sim, (uint16_t)(d->base + off), v);
    if (d->follow && off == GC_REG_CTRL && v == GC_CTRL_RESET)
        gc_flow_forget(&d->flow);
}

/* The simulated bus with n boards of w x h, each mapped on bus. */
typedef struct {
    rtl_sim *sim;
    int n;
    rtl_dev dev[RTL_SIM_MAX_BOARDS];
    trace_board decl[RTL_SIM_MAX_BOARDS];
    isa_bus bus;
    double t0;              /* wall clock at the start */
} rtl_rig;

static double rtl_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

/* names[i] (NULL: A, B, ...) for board i. CLI_EXIT_OK or the exit status. */
static int rtl_rig_open(rtl_rig *r, int w, int h, int n, const char *const *names)
{
    db_error err;
    memset(r, 0, sizeof *r);
    r->t0 = rtl_now();
    r->sim = rtl_sim_new(w, h, n, &err);
    if (!r->sim)
        return cli_fail(NULL, &err);
    r->n = n;
    isa_bus_init(&r->bus);
    for (int i = 0; i < n; i++) {
        rtl_dev *d = &r->dev[i];
        trace_board *b = &r->decl[i];
        b->base = (uint16_t)(RTL_SIM_BASE + 0x10 * i);
        b->w = w;
        b->h = h;
        if (names)
            snprintf(b->name, sizeof b->name, "%s", names[i]);
        else
            snprintf(b->name, sizeof b->name, "%c", 'A' + i);
        d->sim = r->sim;
        d->base = b->base;
        memcpy(d->name, b->name, sizeof d->name);
        if (gc_init(&d->twin, w, h, &err) != DB_OK)
            return cli_fail(NULL, &err);
        const isa_ops ops = {.read = rtl_dev_read, .write = rtl_dev_write};
        if (isa_bus_map_ops(&r->bus, b->base, GC_PORT_COUNT, &ops, d, b->name, &err) != DB_OK)
            return cli_fail(NULL, &err);
    }
    return CLI_EXIT_OK;
}

static void rtl_rig_close(rtl_rig *r)
{
    for (int i = 0; i < r->n; i++)
        gc_free(&r->dev[i].twin);
    rtl_sim_free(r->sim);
    r->sim = NULL;
}

/* The figures of each board, then of the run (docs/rtl.md, "The simulated
 * board"), on stream f. */
static void rtl_rig_report(const rtl_rig *r, FILE *f)
{
    for (int i = 0; i < r->n; i++) {
        rtl_sim_stats st;
        rtl_sim_get_stats(r->sim, i, &st);
        const gc_stats *g = &r->dev[i].twin.stats;
        fprintf(f,
                "rtl board=%s port=0x%03X accesses=%llu reads=%llu writes=%llu bclk=%llu "
                "waits=%llu long_waits=%llu bus_us=%.1f model_us=%.1f pixels_filled=%llu "
                "frames=%llu conflicts=%llu\n",
                r->decl[i].name, (unsigned)r->decl[i].base, (unsigned long long)st.accesses,
                (unsigned long long)st.reads, (unsigned long long)st.writes,
                (unsigned long long)st.bclk, (unsigned long long)st.waits,
                (unsigned long long)st.long_waits, (double)st.bclk * RTL_SIM_BCLK_NS / 1000.0,
                gc_modeled_us(g, NULL), (unsigned long long)g->span_pixels,
                (unsigned long long)st.frames, (unsigned long long)st.conflicts);
    }
    double wall = rtl_now() - r->t0;
    uint64_t cyc = rtl_sim_clk_cycles(r->sim);
    fprintf(f, "rtl sim_us=%.1f clk_cycles=%llu wall_s=%.2f cycles_per_s=%.0f\n",
            (double)rtl_sim_time_ns(r->sim) / 1000.0, (unsigned long long)cyc, wall,
            wall > 0 ? (double)cyc / wall : 0.0);
    fflush(f);
}

/* --vcd FILE of board vcd_board (a name; NULL: the first), in the window
 * [from, to] us (to 0: the end). */
static int rtl_rig_vcd(rtl_rig *r, const char *path, const char *board, const double *window,
                       int nwindow)
{
    if (!path)
        return CLI_EXIT_OK;
    int i = 0;
    if (board) {
        for (i = 0; i < r->n && strcmp(r->decl[i].name, board) != 0; i++)
            ;
        if (i == r->n) {
            cli_error("--vcd-board: no board '%s'", board);
            return CLI_EXIT_BAD_INPUT;
        }
    }
    uint64_t from = nwindow > 0 ? (uint64_t)(window[0] * 1000.0) : 0;
    uint64_t to = nwindow > 1 ? (uint64_t)(window[1] * 1000.0) : 0;
    db_error err;
    if (rtl_sim_vcd(r->sim, i, path, from, to, &err) != DB_OK)
        return cli_fail(NULL, &err);
    return CLI_EXIT_OK;
}

/* ---- board ------------------------------------------------------------------ */

typedef struct {
    const char *listen, *raster, *vcd, *vcd_board;
    double window[2];
    int nwindow;
    int boards;
    double idle;
} board_args;

static const opts_opt board_opts_table[] = {
    {OPTS_STRING_OPT("--listen", "ADDR", board_args, listen,
                     "where to serve: unix:PATH or tcp:[HOST]:PORT (port 0: any free)"),
     .required = 1},
    {OPTS_STRING_OPT("--raster", "WxH", board_args, raster,
                     "the boards' raster (default 1024x1024; a raster the build has a model of)")},
    {OPTS_INT_OPT("--boards", "N", board_args, boards, 1, RTL_SIM_MAX_BOARDS,
                  "boards on the bus, A at 0x300, B at 0x310, ... (default 1)")},
    {OPTS_STRING_OPT("--vcd", "FILE", board_args, vcd, "write a VCD waveform of one board")},
    {OPTS_STRING_OPT("--vcd-board", "NAME", board_args, vcd_board,
                     "the board --vcd traces (default the first)")},
    {OPTS_REALS_OPT("--vcd-window", "FROM,TO", board_args, window, nwindow, 0, 1e12,
                    "only simulated microseconds FROM to TO (TO 0: the end)")},
    {OPTS_DOUBLE_OPT("--idle", "SEC", board_args, idle, 0.01, 3600,
                     "drop a client that is silent this long (default 10)")},
};

static const opts_spec rtl_board_spec = OPTS_SPEC(
    "board", board_opts_table,
    "Serves simulated RTL boards on ADDR (docs/remote.md, protocol 1) until SIGINT,\n"
    "SIGTERM or SIGHUP (exit 0): every access is an ISA cycle on the pins of the\n"
    "Verilated hw/rtl/gc_board.v at the AT's 8 MHz bus clock, with the wait states\n"
    "the board asks for. Once listening it prints one line on stdout:\n"
    "  board listen=ADDR boards=A,B rtl=WxH\n"
    "On exit, one line per board on stderr: accesses, bus clock cycles, wait states,\n"
    "their bus time, the datasheet's modelled time, pixels filled, frames scanned,\n"
    "conflicts (cycles to another board's port it answered).\n");

static int rtl_board(int argc, char **argv)
{
    board_args a = {.boards = 1, .idle = SERVER_IDLE_DEFAULT};
    int rc = opts_parse(&rtl_board_spec, argc, argv, &a);
    if (rc != OPTS_GO_ON)
        return rc;
    int w = RTL_DEFAULT_W, h = RTL_DEFAULT_H;
    if (a.raster && cli_parse_wxh("board", "--raster", a.raster, &w, &h) != 0)
        return CLI_EXIT_BAD_INPUT;
    db_error err;
    wire_addr addr;
    if (wire_addr_parse(a.listen, &addr, &err) != DB_OK) {
        cli_error("board: --listen: %s", err.msg);
        return CLI_EXIT_BAD_INPUT;
    }
    static rtl_rig r;
    if ((rc = rtl_rig_open(&r, w, h, a.boards, NULL)) != CLI_EXIT_OK ||
        (rc = rtl_rig_vcd(&r, a.vcd, a.vcd_board, a.window, a.nwindow)) != CLI_EXIT_OK) {
        rtl_rig_close(&r);
        return rc;
    }
    server_config cfg = {.idle_s = a.idle, .log = cli_server_log, .log_ctx = NULL};
    server_host srv;
    if (server_init(&srv, &r.bus, r.decl, r.n, &cfg, &err) != DB_OK) {
        rtl_rig_close(&r);
        return cli_fail("board", &err);
    }
    cli_server_signals();
    if (server_listen(&srv, a.listen, &err) != DB_OK) {
        server_close(&srv);
        rtl_rig_close(&r);
        return cli_fail("board", &err);
    }
    printf("board listen=%s boards=", srv.addr);
    for (int i = 0; i < r.n; i++)
        printf("%s%s", i ? "," : "", r.decl[i].name);
    printf(" rtl=%dx%d\n", w, h);
    fflush(stdout);
    db_status st = server_run(&srv, &cli_server_stop, &err);
    server_close(&srv);
    rtl_rig_report(&r, stderr);
    rtl_rig_close(&r);
    return st == DB_OK ? CLI_EXIT_OK : cli_fail("board", &err);
}

/* ---- frame ------------------------------------------------------------------ */

typedef struct {
    const char *trace, *input, *dir, *scene, *vcd, *vcd_board;
    double window[2];
    int nwindow;
} frame_args;

static const opts_opt frame_opts_table[] = {
    {OPTS_POS("TRACE", frame_args, trace)},
    {OPTS_STRING_OPT("--input", "PNG|pattern", frame_args, input,
                     "the live video of every board: a PNG of the raster, or the test pattern"),
     .required = 1},
    {OPTS_STRING_OPT("-o", "DIR", frame_args, dir, "output folder (made if missing)"),
     .required = 1},
    {OPTS_STRING_OPT("--scene", "SCENE", frame_args, scene,
                     "the scene the pattern is drawn for (needed by --input pattern)")},
    {OPTS_STRING_OPT("--vcd", "FILE", frame_args, vcd, "write a VCD waveform of one board")},
    {OPTS_STRING_OPT("--vcd-board", "NAME", frame_args, vcd_board,
                     "the board --vcd traces (default the first)")},
    {OPTS_REALS_OPT("--vcd-window", "FROM,TO", frame_args, window, nwindow, 0, 1e12,
                    "only simulated microseconds FROM to TO (TO 0: the end)")},
};

static const opts_spec rtl_frame_spec = OPTS_SPEC(
    "frame", frame_opts_table,
    "Replays TRACE into simulated RTL boards (those of its head, which must sit at\n"
    "0x300, 0x310, ...), keeping the credit rule of posted writes itself, waits for\n"
    "every board's queue to drain, then scans one frame out of each with the input\n"
    "as live video and writes DIR/NAME.out.png. Prints one line per board (as board\n"
    "does on exit) and 'frame boards=N read_mismatches=M' on stdout.\n");

/* The boards of the trace's head (its board lines before the first
 * access), read with the trace's own parser. CLI_EXIT_OK or the status. */
static int frame_head(const char *path, trace_board *decl, int *n)
{
    FILE *f = fopen(path, "r");
    if (!f) {
        cli_error("%s: %s", path, strerror(errno));
        return CLI_EXIT_IO;
    }
    char line[512];
    long lineno = 0;
    *n = 0;
    while (fgets(line, sizeof line, f)) {
        lineno++;
        line[strcspn(line, "#\r\n")] = '\0';
        char *tok[8];
        int k = trace_split(line, tok, 6);
        if (k == 0 || (k == 2 && strcmp(tok[0], "domeblend-trace") == 0))
            continue;
        if (strcmp(tok[0], "board") != 0)
            break;
        db_error err;
        if (*n == RTL_SIM_MAX_BOARDS || trace_parse_board(tok, k, &decl[*n], &err) != DB_OK) {
            fclose(f);
            cli_error("%s:%ld: not a board line the simulation can seat", path, lineno);
            return CLI_EXIT_BAD_INPUT;
        }
        (*n)++;
    }
    fclose(f);
    for (int i = 0; i < *n; i++)
        if (decl[i].base != RTL_SIM_BASE + 0x10 * i || decl[i].w != decl[0].w ||
            decl[i].h != decl[0].h) {
            cli_error("%s: board %s at 0x%03X %dx%d: the simulated boards sit at 0x300, "
                      "0x310, ... with one raster",
                      path, decl[i].name, (unsigned)decl[i].base, decl[i].w, decl[i].h);
            return CLI_EXIT_BAD_INPUT;
        }
    if (*n == 0) {
        cli_error("%s: no board declared", path);
        return CLI_EXIT_BAD_INPUT;
    }
    return CLI_EXIT_OK;
}

/* The live video of board i into rgb (w*h*3): the PNG, or the scene's
 * pattern of the channel with the board's name. */
static int frame_input(const frame_args *a, const trace_board *b, const pngio_image *img,
                       const scene *s, const dome_optics *op, uint8_t *rgb)
{
    if (img) {
        pngio_to_rgb(img, rgb);
        return CLI_EXIT_OK;
    }
    for (int c = 0; c < s->nch; c++)
        if (strcmp(s->ch[c].name, b->name) == 0) {
            dome_pattern(s, op, c, rgb);
            return CLI_EXIT_OK;
        }
    cli_error("frame: %s has no channel %s for the pattern", a->scene, b->name);
    return CLI_EXIT_BAD_INPUT;
}

static int frame_write(const frame_args *a, const rtl_rig *r, uint8_t *const *out,
                       const char *command)
{
    if (mkdir(a->dir, 0777) != 0 && errno != EEXIST) {
        cli_error("%s: %s", a->dir, strerror(errno));
        return CLI_EXIT_IO;
    }
    pngio_meta meta = {3, {"Software", "Source", "Comment"},
                       {"domeblend-rtl " DOMEBLEND_VERSION, a->trace, command}};
    for (int i = 0; i < r->n; i++) {
        char path[4096];
        db_error err;
        snprintf(path, sizeof path, "%s/%s.out.png", a->dir, r->decl[i].name);
        if (pngio_write_rgb(path, r->decl[i].w, r->decl[i].h, out[i], &meta, &err) != DB_OK)
            return cli_fail(NULL, &err);
    }
    return CLI_EXIT_OK;
}

static int frame_replay(const frame_args *a, rtl_rig *r, uint64_t *mismatches)
{
    FILE *f = fopen(a->trace, "r");
    if (!f) {
        cli_error("%s: %s", a->trace, strerror(errno));
        return CLI_EXIT_IO;
    }
    for (int i = 0; i < r->n; i++) {
        rtl_dev *d = &r->dev[i];
        d->follow = 1;
        gc_flow_open(&d->flow, rtl_dev_flow_in, d);
    }
    trace_replay out;
    db_error err;
    db_status st = trace_replay_into(f, &r->bus, NULL, NULL, &out, &err);
    fclose(f);
    if (st != DB_OK) {
        trace_replay_free(&out);
        if (err.line > 0)
            cli_error("%s:%ld: %s", a->trace, err.line, err.msg);
        else
            cli_error("%s: %s", a->trace, err.msg);
        return cli_exit(st);
    }
    *mismatches = out.read_mismatches;
    trace_replay_free(&out);
    /* Every posted write in memory before the frame. */
    for (int i = 0; i < r->n; i++)
        (void)gc_flow_drain(&r->dev[i].flow);
    return CLI_EXIT_OK;
}

static int rtl_frame(int argc, char **argv)
{
    frame_args a = {0};
    int rc = opts_parse(&rtl_frame_spec, argc, argv, &a);
    if (rc != OPTS_GO_ON)
        return rc;
    int pattern = strcmp(a.input, "pattern") == 0;
    if (pattern && !a.scene) {
        cli_error("frame: --input pattern needs --scene SCENE (the pattern is the scene's)");
        return CLI_EXIT_BAD_INPUT;
    }
    char command[1024] = "domeblend-rtl";
    for (int i = 0; i < argc; i++) {
        size_t n = strlen(command);
        snprintf(command + n, sizeof command - n, " %s", argv[i]);
    }
    trace_board decl[RTL_SIM_MAX_BOARDS];
    int n;
    if ((rc = frame_head(a.trace, decl, &n)) != CLI_EXIT_OK)
        return rc;
    int w = decl[0].w, h = decl[0].h;
    scene s;
    dome_optics op;
    int have_scene = 0;
    pngio_image img;
    int have_img = 0;
    if (a.scene) {
        if ((rc = cli_load_scene(a.scene, &s, &op)) != CLI_EXIT_OK)
            return rc;
        have_scene = 1;
    }
    if (!pattern) {
        db_error err;
        pngio_want want = {.w = w, .h = h, .what = "the trace's raster"};
        if (pngio_read(a.input, &want, &img, &err) != DB_OK) {
            rc = cli_fail(NULL, &err);
            goto out_scene;
        }
        have_img = 1;
    }
    const char *names[RTL_SIM_MAX_BOARDS];
    for (int i = 0; i < n; i++)
        names[i] = decl[i].name;
    static rtl_rig r;
    size_t npx = (size_t)w * (size_t)h;
    uint8_t *in[RTL_SIM_MAX_BOARDS] = {0}, *out[RTL_SIM_MAX_BOARDS] = {0};
    if ((rc = rtl_rig_open(&r, w, h, n, names)) != CLI_EXIT_OK ||
        (rc = rtl_rig_vcd(&r, a.vcd, a.vcd_board, a.window, a.nwindow)) != CLI_EXIT_OK)
        goto out;
    for (int i = 0; i < n; i++) {
        in[i] = malloc(npx * 3);
        out[i] = malloc(npx * 3);
        if (!in[i] || !out[i]) {
            cli_error("frame: out of memory for the video");
            rc = CLI_EXIT_IO;
            goto out;
        }
        if ((rc = frame_input(&a, &decl[i], have_img ? &img : NULL, &s, &op, in[i])) !=
            CLI_EXIT_OK)
            goto out;
    }
    uint64_t mismatches = 0;
    if ((rc = frame_replay(&a, &r, &mismatches)) != CLI_EXIT_OK)
        goto out;
    db_error err;
    if (rtl_sim_frame(r.sim, (const uint8_t *const *)in, out, &err) != DB_OK) {
        rc = cli_fail("frame", &err);
        goto out;
    }
    if ((rc = frame_write(&a, &r, out, command)) != CLI_EXIT_OK)
        goto out;
    rtl_rig_report(&r, stdout);
    printf("frame boards=%d read_mismatches=%llu\n", n, (unsigned long long)mismatches);
out:
    for (int i = 0; i < n; i++) {
        free(in[i]);
        free(out[i]);
    }
    rtl_rig_close(&r);
    if (have_img)
        pngio_image_free(&img);
out_scene:
    if (have_scene)
        scene_free(&s);
    return rc;
}

/* ---- bench ------------------------------------------------------------------ */

typedef struct {
    const char *raster;
    int boards;
    long accesses;
} bench_args;

static const opts_opt bench_opts_table[] = {
    {OPTS_STRING_OPT("--raster", "WxH", bench_args, raster,
                     "the boards' raster (default 1024x1024)")},
    {OPTS_INT_OPT("--boards", "N", bench_args, boards, 1, RTL_SIM_MAX_BOARDS,
                  "boards on the bus (default 1)")},
    {OPTS_INT_OPT("--accesses", "N", bench_args, accesses, 1, 100000000,
                  "bus cycles to run (default 100000)")},
};

static const opts_spec rtl_bench_spec = OPTS_SPEC(
    "bench", bench_opts_table,
    "The simulation's own speed, without a socket: N ISA cycles to board A (DATA\n"
    "writes along its lines, a whole-line FILL and a QFREE read every 64), then\n"
    "  bench boards=N accesses=N clk_cycles=N wall_s=S cycles_per_s=R accesses_per_s=R\n");

static int rtl_bench(int argc, char **argv)
{
    bench_args a = {.boards = 1, .accesses = 100000};
    int rc = opts_parse(&rtl_bench_spec, argc, argv, &a);
    if (rc != OPTS_GO_ON)
        return rc;
    int w = RTL_DEFAULT_W, h = RTL_DEFAULT_H;
    if (a.raster && cli_parse_wxh("bench", "--raster", a.raster, &w, &h) != 0)
        return CLI_EXIT_BAD_INPUT;
    static rtl_rig r;
    if ((rc = rtl_rig_open(&r, w, h, a.boards, NULL)) != CLI_EXIT_OK) {
        rtl_rig_close(&r);
        return rc;
    }
    double t0 = rtl_now();
    uint64_t c0 = rtl_sim_clk_cycles(r.sim);
    for (long i = 0; i < a.accesses; i++) {
        uint16_t base = RTL_SIM_BASE;
        if (i % 64 == 0)
            (void)rtl_sim_inb(r.sim, base + GC_REG_QFREE);
        else if (i % 64 == 1)
            rtl_sim_outb(r.sim, base + GC_REG_FILL, (uint8_t)i);
        else
            rtl_sim_outb(r.sim, base + GC_REG_DATA, (uint8_t)i);
    }
    double wall = rtl_now() - t0;
    uint64_t cyc = rtl_sim_clk_cycles(r.sim) - c0;
    printf("bench boards=%d accesses=%ld clk_cycles=%llu wall_s=%.3f cycles_per_s=%.0f "
           "accesses_per_s=%.0f\n",
           a.boards, a.accesses, (unsigned long long)cyc, wall, (double)cyc / wall,
           (double)a.accesses / wall);
    rtl_rig_close(&r);
    return CLI_EXIT_OK;
}

/* ---- main ------------------------------------------------------------------- */

static void rtl_usage(FILE *f)
{
    fprintf(f,
            "usage: domeblend-rtl board --listen ADDR [--raster WxH] [--boards N] [--vcd FILE]\n"
            "       domeblend-rtl frame TRACE --input PNG|pattern -o DIR [--scene SCENE]\n"
            "       domeblend-rtl bench [--raster WxH] [--boards N] [--accesses N]\n"
            "       domeblend-rtl rasters\n"
            "The RTL board (hw/rtl/gc_board.v) simulated by Verilator; docs/rtl.md.\n"
            "COMMAND --help gives a command's options.\n");
}

int main(int argc, char **argv)
{
    if (argc < 2 || strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0) {
        rtl_usage(argc < 2 ? stderr : stdout);
        return argc < 2 ? CLI_EXIT_BAD_INPUT : CLI_EXIT_OK;
    }
    if (strcmp(argv[1], "board") == 0)
        return rtl_board(argc - 1, argv + 1);
    if (strcmp(argv[1], "frame") == 0)
        return rtl_frame(argc - 1, argv + 1);
    if (strcmp(argv[1], "bench") == 0)
        return rtl_bench(argc - 1, argv + 1);
    if (strcmp(argv[1], "rasters") == 0) {
        printf("%s\n", rtl_sim_rasters());
        return CLI_EXIT_OK;
    }
    cli_error("unknown command '%s' (board, frame, bench, rasters)", argv[1]);
    return CLI_EXIT_BAD_INPUT;
}
