/* SPDX-License-Identifier: MIT */
/*
 * tests/test_driver.c — the driver against the board model: span, pixel
 * and auto paths leave byte-identical video memory, at the bus costs the
 * driver promises; only port I/O is used; incremental re-blends; palettes.
 * Plans here are synthetic (random runs in every region layout), so the
 * driver is tested apart from the algorithm; tests/test_pipeline.c runs it
 * on real plans of the fixture scenes.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "driver/driver.h"
#include "hw/model/gc.h"
#include "hw/model/isa.h"
#include "hw/model/trace.h"
#include "hw/model/vmb.h"

static uint64_t rng_state = 0x9E3779B97F4A7C15ull;
static uint32_t rnd(uint32_t n)
{
    rng_state ^= rng_state << 13;
    rng_state ^= rng_state >> 7;
    rng_state ^= rng_state << 17;
    return (uint32_t)(rng_state % n);
}

/* A synthetic plan: regions laid out like blend's quadrants (or one
 * transposed region), each line cut into random constant and ramp runs. */
typedef struct {
    blend_plan p;
    size_t caplines, capruns, capvals;
} synth;

static void push_run(blend_plan *p, int32_t x0, int32_t x1, int ramp)
{
    blend_run *u = &p->runs[p->nruns++];
    u->x0 = x0;
    u->x1 = x1;
    u->kind = ramp ? BLEND_RUN_RAMP : BLEND_RUN_CONST;
    u->value = (uint8_t)rnd(256);
    u->vals = p->nvals;
    if (ramp)
        for (int32_t x = x0; x <= x1; x++)
            p->vals[p->nvals++] = (uint8_t)rnd(256);
}

static void add_region(blend_plan *p, blend_region g)
{
    g.line0 = p->nlines;
    p->region[p->nregions++] = g;
    for (int32_t y = 0; y < g.nlines; y++) {
        p->line_start[p->nlines++] = p->nruns;
        int32_t x = 0;
        while (x < g.width) {
            int32_t len = 1 + (int32_t)rnd((uint32_t)(g.width - x < 40 ? g.width - x : 40));
            push_run(p, x, x + len - 1, rnd(3) == 0);
            x += len;
        }
    }
    p->line_start[p->nlines] = p->nruns;
}

static void synth_plan(blend_plan *p, int w, int h, int transposed)
{
    memset(p, 0, sizeof *p);
    p->w = w;
    p->h = h;
    p->kmax = 255;
    size_t px = (size_t)w * (size_t)h;
    p->line_start = calloc((size_t)(2 * (w + h) + 8), sizeof *p->line_start);
    p->runs = calloc(px + 8, sizeof *p->runs);
    p->vals = calloc(px + 8, 1);
    assert_non_null(p->line_start);
    assert_non_null(p->runs);
    assert_non_null(p->vals);
    if (transposed) {
        /* One region whose lines are raster columns, walked right to left. */
        add_region(p, (blend_region){.sx = -1, .sy = 1, .transposed = 1, .quadrant = 2,
                                     .ox = w - 1, .oy = 0, .nlines = w, .width = h});
        return;
    }
    int32_t sx = (int32_t)rnd((uint32_t)w + 1), sy = (int32_t)rnd((uint32_t)h + 1);
    blend_region q[4] = {
        {.sx = 1, .sy = 1, .quadrant = 1, .ox = 0, .oy = 0, .nlines = sy, .width = sx},
        {.sx = -1, .sy = 1, .quadrant = 2, .ox = w - 1, .oy = 0, .nlines = sy, .width = w - sx},
        {.sx = 1, .sy = -1, .quadrant = 3, .ox = 0, .oy = h - 1, .nlines = h - sy, .width = sx},
        {.sx = -1,
         .sy = -1,
         .quadrant = 4,
         .ox = w - 1,
         .oy = h - 1,
         .nlines = h - sy,
         .width = w - sx},
    };
    for (int i = 0; i < 4; i++)
        if (q[i].nlines > 0 && q[i].width > 0)
            add_region(p, q[i]);
}

static void synth_free(blend_plan *p)
{
    free(p->line_start);
    free(p->runs);
    free(p->vals);
}

/* The oracle: every run's pixels through the inverse transform. */
static void oracle(const blend_plan *p, uint8_t *mem)
{
    for (int g = 0; g < p->nregions; g++) {
        const blend_region *r = &p->region[g];
        for (int32_t y = 0; y < r->nlines; y++)
            for (size_t k = p->line_start[r->line0 + (size_t)y];
                 k < p->line_start[r->line0 + (size_t)y + 1]; k++) {
                const blend_run *u = &p->runs[k];
                for (int32_t x = u->x0; x <= u->x1; x++) {
                    int32_t i, j;
                    blend_region_to_raster(r, x, y, &i, &j);
                    mem[(size_t)j * (size_t)p->w + (size_t)i] =
                        u->kind == BLEND_RUN_CONST ? u->value
                                                   : p->vals[u->vals + (size_t)(x - u->x0)];
                }
            }
    }
}

typedef struct {
    isa_bus bus;
    gc_board gc;
    drv_board d;
} rig;

static void rig_open(rig *r, int w, int h)
{
    isa_bus_init(&r->bus);
    assert_int_equal(gc_init(&r->gc, w, h, NULL), DB_OK);
    assert_int_equal(gc_attach(&r->gc, &r->bus, 0x300, "A"), 0);
    assert_int_equal(drv_open(&r->d, &r->bus, 0x300, w, h, NULL), DB_OK);
}

/* rig_open with every bus access, from the driver's first, traced into f. */
static void rig_open_traced(rig *r, int w, int h, FILE *f)
{
    isa_bus_init(&r->bus);
    assert_int_equal(gc_init(&r->gc, w, h, NULL), DB_OK);
    assert_int_equal(gc_attach(&r->gc, &r->bus, 0x300, "A"), 0);
    isa_bus_set_trace(&r->bus, trace_sink_file, f);
    assert_int_equal(drv_open(&r->d, &r->bus, 0x300, w, h, NULL), DB_OK);
}

static void rig_close(rig *r)
{
    drv_close(&r->d);
    gc_free(&r->gc);
}

static drv_cost apply_mode(const blend_plan *p, drv_poke_mode mode, uint8_t *mem_out)
{
    rig r;
    rig_open(&r, p->w, p->h);
    drv_cost c;
    assert_int_equal(drv_apply_plan(&r.d, p, mode, &c, NULL), DB_OK);
    assert_int_equal(drv_status(&r.d), 0);
    assert_int_equal(r.gc.stats.errors, 0);
    memcpy(mem_out, r.gc.vmem, (size_t)p->w * (size_t)p->h);
    /* The shadow is what the board holds. */
    assert_memory_equal(r.d.shadow, r.gc.vmem, (size_t)p->w * (size_t)p->h);
    rig_close(&r);
    return c;
}

static void span_pixel_auto_match_oracle(int w, int h, int transposed)
{
    blend_plan p;
    synth_plan(&p, w, h, transposed);
    size_t n = (size_t)w * (size_t)h;
    uint8_t *want = calloc(n, 1), *got = malloc(n);
    oracle(&p, want);
    drv_cost span = apply_mode(&p, DRV_POKE_SPAN, got);
    assert_memory_equal(got, want, n);
    drv_cost pixel = apply_mode(&p, DRV_POKE_PIXEL, got);
    assert_memory_equal(got, want, n);
    drv_cost autom = apply_mode(&p, DRV_POKE_AUTO, got);
    assert_memory_equal(got, want, n);
    /* Pixel mode pokes every pixel; auto never costs more time than span. */
    assert_int_equal(pixel.pixels_poked, n);
    assert_true(autom.isa_us <= span.isa_us + 1e-9);
    if (!transposed)
        assert_true(span.bus_writes < pixel.bus_writes);
    free(want);
    free(got);
    synth_free(&p);
}

static void test_paths_identical_on_random_plans(void **state)
{
    (void)state;
    static const int sizes[][2] = {{2, 2}, {3, 5}, {17, 9}, {64, 64}, {101, 37}, {300, 257}};
    for (size_t s = 0; s < sizeof sizes / sizeof sizes[0]; s++)
        for (int rep = 0; rep < 4; rep++)
            span_pixel_auto_match_oracle(sizes[s][0], sizes[s][1], 0);
}

static void test_paths_identical_on_transposed_regions(void **state)
{
    (void)state;
    span_pixel_auto_match_oracle(33, 20, 1);
    span_pixel_auto_match_oracle(2, 2, 1);
}

/* A plan of long constant runs (the common case): a span costs a handful
 * of writes, a poked pixel about three. */
static void test_span_costs_a_fraction_of_pixel(void **state)
{
    (void)state;
    int w = 256, h = 256;
    blend_plan p;
    synth_plan(&p, w, h, 0);
    /* Re-cut every line into three runs: 0, ramp of 8, 255. */
    p.nruns = p.nvals = 0;
    p.nlines = 0;
    int nreg = p.nregions;
    blend_region regs[BLEND_MAX_REGIONS];
    memcpy(regs, p.region, sizeof regs);
    p.nregions = 0;
    for (int g = 0; g < nreg; g++) {
        blend_region r = regs[g];
        r.line0 = p.nlines;
        p.region[p.nregions++] = r;
        for (int32_t y = 0; y < r.nlines; y++) {
            p.line_start[p.nlines++] = p.nruns;
            int32_t a = r.width / 3, b = a + 8 < r.width ? a + 8 : r.width;
            if (a > 0)
                push_run(&p, 0, a - 1, 0);
            if (b > a)
                push_run(&p, a, b - 1, 1);
            if (r.width > b)
                push_run(&p, b, r.width - 1, 0);
        }
        p.line_start[p.nlines] = p.nruns;
    }
    uint8_t *m1 = malloc((size_t)w * h), *m2 = malloc((size_t)w * h);
    drv_cost span = apply_mode(&p, DRV_POKE_SPAN, m1);
    drv_cost pixel = apply_mode(&p, DRV_POKE_PIXEL, m2);
    assert_memory_equal(m1, m2, (size_t)w * h);
    print_message("bus writes: span %llu, pixel %llu (%.1f%%)\n",
                  (unsigned long long)span.bus_writes, (unsigned long long)pixel.bus_writes,
                  100.0 * (double)span.bus_writes / (double)pixel.bus_writes);
    /* Per line at most: 8 ramp pixels + 2 spans of <= 5 writes + addressing. */
    assert_true(span.bus_writes <= (uint64_t)h * 2 * (8 + 16));
    assert_true(span.bus_writes * 10 < pixel.bus_writes);
    assert_true(pixel.bus_writes >= 3ull * w * h - 2ull * h);
    free(m1);
    free(m2);
    synth_free(&p);
}

/* Everything the driver did went through the bus: its trace, replayed into
 * a fresh board, gives the same memory and palette. */
static void test_driver_uses_only_port_io(void **state)
{
    (void)state;
    blend_plan p;
    synth_plan(&p, 90, 70, 0);
    FILE *f = tmpfile();
    assert_non_null(f);
    trace_board_decl decl = {"A", 0x300, 90, 70};
    assert_int_equal(trace_write_head(f, &decl, 1, NULL), DB_OK);
    rig r;
    rig_open_traced(&r, 90, 70, f);
    drv_load_gain_palette(&r.d, (drv_trim){0.9, 1.0, 0.8});
    assert_int_equal(drv_apply_plan(&r.d, &p, DRV_POKE_AUTO, NULL, NULL), DB_OK);
    assert_int_equal(drv_verify(&r.d), 0);
    rewind(f);
    trace_replay rp;
    assert_int_equal(trace_replay_file(f, &rp, NULL, NULL, NULL), DB_OK);
    assert_int_equal(rp.nboards, 1);
    assert_memory_equal(rp.gc[0].vmem, r.gc.vmem, 90 * 70);
    assert_memory_equal(rp.gc[0].pal, r.gc.pal, sizeof r.gc.pal);
    assert_int_equal(rp.read_mismatches, 0);
    trace_replay_free(&rp);
    fclose(f);
    rig_close(&r);
    synth_free(&p);
}

/* Opening a board reads ID, then QFREE once, then resets: on the golden
 * model (QFREE 0xFF, no limit) that one read is all the flow control
 * there is (docs/registers.md, "Posted writes"). */
static void test_open_reads_qfree_once_after_id(void **state)
{
    (void)state;
    FILE *f = tmpfile();
    assert_non_null(f);
    rig r;
    rig_open_traced(&r, 16, 8, f);
    assert_int_equal(r.d.flow.unlimited, 1);
    blend_plan p;
    synth_plan(&p, 16, 8, 0);
    assert_int_equal(drv_apply_plan(&r.d, &p, DRV_POKE_PIXEL, NULL, NULL), DB_OK);
    assert_int_equal(drv_verify(&r.d), 0);
    assert_int_equal(r.d.cost.bus_reads, 2 + 16 * 8);   /* ID, QFREE, the read-back */
    rewind(f);
    char line[64];
    static const char *const head[] = {"r 0x030E 0xDB\n", "r 0x030F 0xFF\n", "w 0x030D 0x01\n"};
    for (int i = 0; i < 3; i++) {
        assert_non_null(fgets(line, sizeof line, f));
        assert_string_equal(line, head[i]);
    }
    fclose(f);
    rig_close(&r);
    synth_free(&p);
}

/* A board that posts writes (a model of docs/registers.md, "Posted
 * writes", around the golden model): a queue of `depth` FILL and DATA
 * writes, `drain` of them done per bus access; a write to a full queue or
 * a DATA read while busy is refused (OVER), as the board does once the
 * bus's limit has passed. */
typedef struct {
    gc_board gc;
    unsigned depth, drain, queued;
    unsigned long over, polls;
    unsigned long clear, hold;  /* accesses a reset keeps it BUSY; left of them */
    unsigned long bursts, status_reads;
} queued_board;

static void queued_tick(queued_board *q)
{
    q->queued -= q->queued < q->drain ? q->queued : q->drain;
    q->hold -= q->hold > 0;
}

static uint8_t queued_read(void *dev, uint16_t off)
{
    queued_board *q = dev;
    queued_tick(q);
    if (off == GC_REG_QFREE) {
        q->polls++;
        return (uint8_t)(q->depth - q->queued);
    }
    if (off == GC_REG_STATUS) {
        q->status_reads++;
        return (uint8_t)(gc_io_read(&q->gc, off) | (q->queued || q->hold ? GC_ST_BUSY : 0));
    }
    if (off == GC_REG_DATA && q->queued) {
        q->over++;
        return 0xFF;
    }
    return gc_io_read(&q->gc, off);
}

static void queued_write(void *dev, uint16_t off, uint8_t v)
{
    queued_board *q = dev;
    queued_tick(q);
    if (off == GC_REG_DATA || off == GC_REG_FILL) {
        if (q->queued == q->depth) {
            q->over++;
            return;
        }
        q->queued++;
    }
    if (off == GC_REG_CTRL && v == GC_CTRL_RESET)
        q->hold = q->clear;
    gc_io_write(&q->gc, off, v);
}

/* rep insb: one call for a burst of reads. */
static void queued_insb(void *dev, uint16_t off, uint8_t *buf, size_t n)
{
    queued_board *q = dev;
    q->bursts++;
    for (size_t i = 0; i < n; i++)
        buf[i] = queued_read(dev, off);
}

/* The driver follows the credit rule: a board with a queue of 4 that
 * drains one entry per bus access never refuses a write, and every path
 * leaves the memory the golden model has. */
/* A long wait (a reset's clear, 100 000 accesses BUSY) reads in bursts
 * of up to 256 (hw/model/flow.c): about 400 of them, not 100 000 single
 * reads, each a round trip to a board behind a socket; and it reads at
 * most one burst past the clear's end. */
static void test_a_long_wait_reads_in_bursts(void **state)
{
    (void)state;
    queued_board *q = calloc(1, sizeof *q);
    assert_non_null(q);
    q->depth = 4;
    q->drain = 1;
    q->clear = 100000;
    isa_bus bus;
    isa_bus_init(&bus);
    assert_int_equal(gc_init(&q->gc, 16, 4, NULL), DB_OK);
    const isa_ops ops = {queued_read, queued_write, queued_insb, NULL};
    assert_int_equal(isa_bus_map_ops(&bus, 0x300, GC_PORT_COUNT, &ops, q, "A", NULL), DB_OK);
    drv_board d;
    assert_int_equal(drv_open(&d, &bus, 0x300, 16, 4, NULL), DB_OK);
    unsigned long bursts = q->bursts;
    assert_int_equal(drv_verify(&d), 0);
    assert_int_equal(q->hold, 0);
    assert_int_equal(q->over, 0);
    unsigned long waits = q->bursts - bursts;
    assert_true(waits >= 100000 / 256);
    assert_true(waits <= 9 + 100000 / 256 + 1);
    assert_true(q->status_reads >= 100000);
    assert_true(q->status_reads < 100000 + 256);
    assert_int_equal(d.flow.timeouts, 0);
    drv_close(&d);
    gc_free(&q->gc);
    free(q);
}

static void test_driver_never_overfills_a_board_that_posts_writes(void **state)
{
    (void)state;
    blend_plan p;
    synth_plan(&p, 90, 70, 0);
    for (int mode = DRV_POKE_SPAN; mode <= DRV_POKE_AUTO; mode++) {
        uint8_t *want = malloc(90 * 70);
        assert_non_null(want);
        (void)apply_mode(&p, (drv_poke_mode)mode, want);
        queued_board *q = calloc(1, sizeof *q);
        assert_non_null(q);
        q->depth = 4;
        q->drain = 1;
        isa_bus bus;
        isa_bus_init(&bus);
        assert_int_equal(gc_init(&q->gc, 90, 70, NULL), DB_OK);
        assert_int_equal(isa_bus_map(&bus, 0x300, GC_PORT_COUNT, queued_read, queued_write, q,
                                     "A"), 0);
        drv_board d;
        assert_int_equal(drv_open(&d, &bus, 0x300, 90, 70, NULL), DB_OK);
        assert_int_equal(d.flow.unlimited, 0);
        assert_int_equal(d.flow.qfree, 4);
        assert_int_equal(drv_apply_plan(&d, &p, (drv_poke_mode)mode, NULL, NULL), DB_OK);
        assert_int_equal(drv_verify(&d), 0);
        assert_int_equal(q->over, 0);
        assert_true(q->polls > 1);          /* the credit was renewed */
        assert_int_equal(q->gc.stats.errors, 0);
        assert_memory_equal(q->gc.vmem, want, 90 * 70);
        /* Every flow-control read is bus cost. */
        assert_int_equal(d.cost.bus_reads, q->gc.stats.reads + q->polls);
        drv_close(&d);
        gc_free(&q->gc);
        free(q);
        free(want);
    }
    synth_free(&p);
}

/* Re-blending after a small change writes only what changed, and ends
 * where a full apply on a fresh board ends. */
static void test_incremental_reblend_writes_only_changes(void **state)
{
    (void)state;
    int w = 120, h = 80;
    blend_plan a, b;
    synth_plan(&a, w, h, 0);
    /* b: a with a handful of ramp values changed. */
    b = a;
    b.vals = malloc(a.nvals + 1);
    memcpy(b.vals, a.vals, a.nvals);
    for (int k = 0; k < 20; k++)
        b.vals[rnd((uint32_t)a.nvals)] ^= 0x5A;
    rig r;
    rig_open(&r, w, h);
    drv_cost full, inc;
    assert_int_equal(drv_apply_plan(&r.d, &a, DRV_POKE_SPAN, &full, NULL), DB_OK);
    r.d.incremental = 1;
    assert_int_equal(drv_apply_plan(&r.d, &b, DRV_POKE_SPAN, &inc, NULL), DB_OK);
    uint8_t *want = calloc((size_t)w * h, 1);
    oracle(&b, want);
    assert_memory_equal(r.gc.vmem, want, (size_t)w * h);
    assert_int_equal(drv_verify(&r.d), 0);
    /* At most 20 changed pixels: each costs at most an address and a write. */
    assert_true(inc.bus_writes <= 20 * 5);
    assert_true(inc.runs_skipped > 0);
    print_message("full %llu writes, incremental %llu\n", (unsigned long long)full.bus_writes,
                  (unsigned long long)inc.bus_writes);
    /* The same plan again writes nothing. */
    assert_int_equal(drv_apply_plan(&r.d, &b, DRV_POKE_SPAN, &inc, NULL), DB_OK);
    assert_int_equal(inc.bus_writes, 0);
    free(want);
    free(b.vals);
    rig_close(&r);
    synth_free(&a);
}

static void test_open_refuses_missing_board(void **state)
{
    (void)state;
    isa_bus bus;
    isa_bus_init(&bus);
    drv_board d;
    db_error err;
    assert_int_equal(drv_open(&d, &bus, 0x320, 64, 64, &err), DB_ERR_IO);
    assert_int_equal(err.status, DB_ERR_IO);
    assert_string_equal(err.msg, "no blend board at port 0x320 (ID reads 0xFF, want 0xDB)");
    assert_null(d.shadow);
    assert_int_equal(drv_open(&d, &bus, 0x320, 64, 64, NULL), DB_ERR_IO);
    assert_int_equal(drv_open(&d, &bus, 0x320, 0, 64, &err), DB_ERR_INPUT);
    assert_string_equal(err.msg, "raster 0 x 64 out of range 1..16384");
}

static void test_apply_refuses_other_raster(void **state)
{
    (void)state;
    blend_plan p;
    synth_plan(&p, 10, 10, 0);
    rig r;
    rig_open(&r, 12, 10);
    uint64_t writes = r.gc.stats.writes;
    db_error err;
    assert_int_equal(drv_apply_plan(&r.d, &p, DRV_POKE_SPAN, NULL, &err), DB_ERR_INPUT);
    assert_string_equal(err.msg, "plan raster 10 x 10 differs from the board's 12 x 10");
    assert_int_equal(drv_apply_plan(&r.d, &p, DRV_POKE_SPAN, NULL, NULL), DB_ERR_INPUT);
    assert_int_equal(r.gc.stats.writes, writes);
    rig_close(&r);
    synth_free(&p);
}

/* Trims reach the multiplier as the datasheet says: entry i = round(trim*i),
 * output = (in * entry + 127) / 255. */
static void test_palette_trims_reach_multiplier(void **state)
{
    (void)state;
    rig r;
    rig_open(&r, 16, 16);
    drv_trim t = {0.5, 1.0, 0.25};
    drv_load_gain_palette(&r.d, t);
    for (int i = 0; i < 256; i++) {
        assert_int_equal(r.gc.pal[i].r, (int)(0.5 * i + 0.5));
        assert_int_equal(r.gc.pal[i].g, i);
        assert_int_equal(r.gc.pal[i].b, (int)(0.25 * i + 0.5));
    }
    for (int i = 0; i < 256; i++)
        r.gc.vmem[i] = (uint8_t)i;
    uint8_t in[256 * 3], out[256 * 3];
    for (int i = 0; i < 256 * 3; i++)
        in[i] = (uint8_t)(255 - i / 3);
    vmb_multiply(&r.gc, in, out);
    for (int i = 0; i < 256; i++) {
        int e = (int)(0.5 * i + 0.5);
        assert_int_equal(out[3 * i], (in[3 * i] * e + 127) / 255);
        assert_int_equal(out[3 * i + 1], (in[3 * i + 1] * i + 127) / 255);
    }
    /* setcolreg touches one entry only. */
    gc_rgb before[256];
    memcpy(before, r.gc.pal, sizeof before);
    assert_int_equal(drv_setcolreg(&r.d, 7, 1, 2, 3, NULL), DB_OK);
    before[7] = (gc_rgb){1, 2, 3};
    assert_memory_equal(r.gc.pal, before, sizeof before);
    rig_close(&r);
}

/* A refused palette verb wrote nothing: no bus access, palette unchanged. */
static void assert_nothing_written(const rig *r, uint64_t writes, const gc_rgb before[256])
{
    assert_int_equal(r->gc.stats.writes, writes);
    assert_int_equal(r->d.cost.bus_writes, writes); /* both count drv_open's CTRL reset */
    assert_memory_equal(r->gc.pal, before, 256 * sizeof before[0]);
    assert_int_equal(r->gc.status, 0);
}

/* fbdev's fb_setcolreg refuses regno past the palette; so does the driver,
 * instead of wrapping 256 to entry 0. */
static void test_setcolreg_refuses_index_past_255_and_writes_nothing(void **state)
{
    (void)state;
    rig r;
    rig_open(&r, 8, 8);
    gc_rgb before[256];
    memcpy(before, r.gc.pal, sizeof before);
    uint64_t writes = r.gc.stats.writes;
    db_error err;
    assert_int_equal(drv_setcolreg(&r.d, 256, 1, 2, 3, &err), DB_ERR_INPUT);
    assert_int_equal(err.status, DB_ERR_INPUT);
    assert_string_equal(err.msg, "palette entry 256 out of range 0..255");
    assert_int_equal(drv_setcolreg(&r.d, 0xFFFFFFFFu, 1, 2, 3, NULL), DB_ERR_INPUT);
    assert_nothing_written(&r, writes, before);
    /* The last entry is still in range. */
    assert_int_equal(drv_setcolreg(&r.d, 255, 1, 2, 3, &err), DB_OK);
    assert_true(r.gc.pal[255].r == 1 && r.gc.pal[255].g == 2 && r.gc.pal[255].b == 3);
    assert_int_equal(r.gc.stats.writes, writes + 4);
    rig_close(&r);
}

/* A colour map must end at entry 255 at the latest: the board's index
 * wraps to 0, the driver does not let it. */
static void test_setcmap_refuses_a_map_past_255_and_writes_nothing(void **state)
{
    (void)state;
    rig r;
    rig_open(&r, 8, 8);
    uint8_t lv[257];
    for (int i = 0; i < 257; i++)
        lv[i] = (uint8_t)(255 - i);
    gc_rgb before[256];
    memcpy(before, r.gc.pal, sizeof before);
    uint64_t writes = r.gc.stats.writes;
    db_error err;
    assert_int_equal(drv_setcmap(&r.d, 250, 7, lv, lv, lv, &err), DB_ERR_INPUT);
    assert_string_equal(err.msg, "colour map of 7 entries from 250 runs past entry 255");
    assert_int_equal(drv_setcmap(&r.d, 0, 257, lv, lv, lv, NULL), DB_ERR_INPUT);
    assert_int_equal(drv_setcmap(&r.d, 1, 0xFFFFFFFFu, lv, lv, lv, NULL), DB_ERR_INPUT);
    assert_int_equal(drv_setcmap(&r.d, 256, 0, lv, lv, lv, &err), DB_ERR_INPUT);
    assert_string_equal(err.msg, "palette entry 256 out of range 0..255");
    assert_int_equal(drv_setcmap(&r.d, 0, 1, NULL, lv, lv, NULL), DB_ERR_INPUT);
    assert_nothing_written(&r, writes, before);
    /* Up to entry 255 exactly is a map; an empty one writes nothing. */
    assert_int_equal(drv_setcmap(&r.d, 10, 0, NULL, NULL, NULL, NULL), DB_OK);
    assert_int_equal(r.gc.stats.writes, writes);
    assert_int_equal(drv_setcmap(&r.d, 250, 6, lv, lv, lv, &err), DB_OK);
    assert_int_equal(r.gc.stats.writes, writes + 1 + 18);
    for (int i = 0; i < 6; i++)
        assert_int_equal(r.gc.pal[250 + i].g, lv[i]);
    assert_int_equal(r.gc.pal[0].r, 0); /* not wrapped onto */
    assert_int_equal(drv_setcmap(&r.d, 0, 256, lv, lv, lv, NULL), DB_OK);
    assert_int_equal(r.gc.pal[255].b, lv[255]);
    rig_close(&r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_paths_identical_on_random_plans),
        cmocka_unit_test(test_paths_identical_on_transposed_regions),
        cmocka_unit_test(test_span_costs_a_fraction_of_pixel),
        cmocka_unit_test(test_driver_uses_only_port_io),
        cmocka_unit_test(test_open_reads_qfree_once_after_id),
        cmocka_unit_test(test_driver_never_overfills_a_board_that_posts_writes),
        cmocka_unit_test(test_a_long_wait_reads_in_bursts),
        cmocka_unit_test(test_incremental_reblend_writes_only_changes),
        cmocka_unit_test(test_open_refuses_missing_board),
        cmocka_unit_test(test_apply_refuses_other_raster),
        cmocka_unit_test(test_palette_trims_reach_multiplier),
        cmocka_unit_test(test_setcolreg_refuses_index_past_255_and_writes_nothing),
        cmocka_unit_test(test_setcmap_refuses_a_map_past_255_and_writes_nothing),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
