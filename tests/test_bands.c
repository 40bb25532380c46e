/* SPDX-License-Identifier: MIT */
/*
 * tests/test_bands.c — channels of several bands and holes (docs/algorithm.md
 * section 11, docs/scene-format.md "band"): the band statement and its
 * refusals, one band planning exactly as the thesis' planner, a hole as the
 * exact complement of the same loops planned the other way, the product of
 * the gains pixel for pixel, the span, pixel and auto paths equal to the
 * direct fill, and the work bound (only band pixels evaluated).
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "blend/internal.h"
#include "blend/scene.h"
#include "driver/driver.h"
#include "hw/model/gc.h"
#include "hw/model/isa.h"

#define W 200
#define H 160
#define NPTS 48

/* Points of a circle of radius r about (cx, cy), NPTS of them. */
static void circle(blend_pt *p, double cx, double cy, double r)
{
    for (int k = 0; k < NPTS; k++) {
        double a = 2.0 * 3.14159265358979323846 * k / NPTS;
        p[k] = (blend_pt){cx + r * cos(a), cy + r * sin(a)};
    }
}

typedef struct {
    blend_pt in[NPTS], out[NPTS];
    blend_channel ch;
} test_band;

/* A band of the annulus ri..ro about (cx, cy): display inside the inner
 * circle, or with outside a hole (display beyond ro, masked within ri). */
static void band_init(test_band *b, double cx, double cy, double ri, double ro, int outside,
                      blend_method m)
{
    circle(outside ? b->out : b->in, cx, cy, ri);
    circle(outside ? b->in : b->out, cx, cy, ro);
    b->ch = (blend_channel){.w = W, .h = H, .cx = cx, .cy = cy, .n = NPTS, .inner = b->in,
                            .outer = b->out, .kmax = 255, .ramp = BLEND_RAMP_DEFAULT,
                            .method = m, .outside = outside};
}

static uint8_t *raster_of(const blend_plan *p)
{
    uint8_t *m = malloc((size_t)W * H);
    assert_non_null(m);
    memset(m, 0xAA, (size_t)W * H);
    blend_plan_rasterize(p, m);
    return m;
}

/* The plan of nb bands, rasterised (caller frees). */
static uint8_t *plan_bands(const blend_channel *band, int nb, blend_stats *st)
{
    blend_plan p;
    db_error err;
    blend_plan_init(&p);
    if (blend_plan_bands(band, nb, &p, &err) != DB_OK)
        fail_msg("refused: %s: %s", err.field, err.msg);
    uint8_t *m = raster_of(&p);
    if (st)
        *st = p.stats;
    blend_plan_free(&p);
    return m;
}

static const blend_method methods[3] = {BLEND_QUADRANT, BLEND_OCTANT, BLEND_NORMAL};

/* ---- the planner */

static void test_one_band_plans_as_the_thesis_planner(void **state)
{
    (void)state;
    for (int m = 0; m < 3; m++) {
        test_band b;
        band_init(&b, 90, 80, 50, 62, 0, methods[m]);
        b.ch.ramp = (blend_ramp){BLEND_RAMP_OFFSET, 160.0, 1.0, 1.0, 0.5, {0}};
        blend_plan p, q;
        blend_plan_init(&p);
        blend_plan_init(&q);
        assert_int_equal(blend_plan_build(&b.ch, &p, NULL), DB_OK);
        assert_int_equal(blend_plan_bands(&b.ch, 1, &q, NULL), DB_OK);
        assert_int_equal(p.nregions, q.nregions);
        assert_int_equal(p.nruns, q.nruns);
        for (size_t k = 0; k < p.nruns; k++) {
            const blend_run *u = &p.runs[k], *v = &q.runs[k];
            assert_true(u->x0 == v->x0 && u->x1 == v->x1 && u->kind == v->kind);
            assert_true(u->kind == BLEND_RUN_RAMP ? u->vals == v->vals : u->value == v->value);
        }
        assert_memory_equal(p.vals, q.vals, p.nvals);
        assert_int_equal(q.stats.bands, 1);
        blend_plan_free(&p);
        blend_plan_free(&q);
    }
}

/* A hole is the same two loops planned with the display inside (in the
 * octant layout a hole is planned in), and the position reversed: with the
 * linear ramp at kmax 255, level 255 - level. */
static void test_hole_is_the_complement_of_its_loops(void **state)
{
    (void)state;
    for (int m = 0; m < 3; m++) {
        test_band hole, in;
        band_init(&hole, 120, 70, 20, 34, 1, methods[m]);
        band_init(&in, 120, 70, 20, 34, 0, methods[m]);
        uint8_t *a = plan_bands(&hole.ch, 1, NULL);
        blend_plan p;
        blend_plan_init(&p);
        assert_int_equal(blend_plan_build_flags(&in.ch, &p, NULL, BLEND_BAND_WIDEST,
                                                BLEND_PLAN_OCTANT_LAYOUT),
                         DB_OK);
        assert_int_equal(p.layout, BLEND_OCTANT);
        uint8_t *b = raster_of(&p);
        blend_plan_free(&p);
        for (size_t k = 0; k < (size_t)W * H; k++)
            if (a[k] != 255 - b[k])
                fail_msg("%s: pixel %zu: hole %d, inside %d", scene_method_name(methods[m]), k,
                         a[k], b[k]);
        assert_int_equal(a[70 * W + 120], 0);      /* the hole's centre */
        assert_int_equal(a[0], 255);               /* far outside */
        free(a);
        free(b);
    }
}

/* A second band that misses the raster changes nothing. */
static void test_band_off_the_raster_changes_nothing(void **state)
{
    (void)state;
    for (int m = 0; m < 3; m++) {
        test_band bd[2];
        band_init(&bd[0], 90, 80, 50, 62, 0, methods[m]);
        band_init(&bd[1], -4000, -4000, 20, 30, 1, methods[m]);
        blend_channel two[2] = {bd[0].ch, bd[1].ch};
        blend_stats st;
        uint8_t *a = plan_bands(two, 2, &st), *b = plan_bands(two, 1, NULL);
        assert_memory_equal(a, b, (size_t)W * H);
        assert_int_equal(st.bands, 2);
        assert_int_equal(st.lines, H);
        free(a);
        free(b);
    }
}

/* K = round(kmax prod g_b), g_b = ramp(t_b) / kmax: every pixel against the
 * bands' own positions (each planned alone with the linear ramp at kmax
 * 255: the position q_b = round(255 t_b)). Where one band ramps, its level
 * exactly; where several do, the product rounded once from positions within
 * half a step of each q_b (the fine positions: docs/algorithm.md section
 * 11), so between the roundings of the products at q_b - 1/2 and q_b + 1/2. */
static void test_levels_are_the_product_of_the_gains(void **state)
{
    (void)state;
    blend_ramp ramps[2] = {{BLEND_RAMP_OFFSET, 150.0, 1.0, 1.0, 0.5, {0}},
                           {BLEND_RAMP_SMOOTH, 160.0, 1.0, 2.2, 0.5, {0}}};
    for (int m = 0; m < 3; m++)
        for (int r = 0; r < 2; r++) {
            test_band bd[3];
            band_init(&bd[0], 100, 80, 60, 75, 0, methods[m]);
            band_init(&bd[1], 150, 60, 15, 30, 1, methods[m]);    /* overlaps band 0 */
            band_init(&bd[2], 70, 90, 10, 18, 1, methods[m]);
            blend_channel ch[3], pos[3];
            for (int b = 0; b < 3; b++) {
                ch[b] = pos[b] = bd[b].ch;
                ch[b].ramp = ramps[r];
                ch[b].kmax = 200;
            }
            uint8_t *got = plan_bands(ch, 3, NULL), *q[3];
            for (int b = 0; b < 3; b++)
                q[b] = plan_bands(&pos[b], 1, NULL);
            size_t both = 0;
            for (size_t k = 0; k < (size_t)W * H; k++) {
                int ramping = 0, other = -1;
                for (int b = 0; b < 3; b++)
                    if (q[b][k] != 255) {
                        ramping++;
                        other = b;
                    }
                int lo, hi;
                if (ramping <= 1) {
                    lo = hi = blend_ramp_level(&ramps[r], 200,
                                               (ramping ? q[other][k] : 255) / 255.0);
                } else {
                    double x[2] = {200.0, 200.0};
                    for (int b = 0; b < 3; b++)
                        for (int e = 0; e < 2; e++) {
                            int in = q[b][k] != 0 && q[b][k] != 255;
                            double t = (q[b][k] + (in ? e - 0.5 : 0.0)) / 255.0;
                            x[e] *= blend_ramp_eval(&ramps[r], 200, t) / 200.0;
                        }
                    lo = (int)floor(x[0] + 0.5);
                    hi = (int)floor(x[1] + 0.5);
                    both += q[0][k] != 0 && q[0][k] != 255 && q[1][k] != 0 && q[1][k] != 255;
                }
                if (got[k] < lo || got[k] > hi)
                    fail_msg("%s ramp %d: pixel %zu: %d, want %d..%d (q %d %d %d)",
                             scene_method_name(methods[m]), r, k, got[k], lo, hi, q[0][k],
                             q[1][k], q[2][k]);
            }
            assert_true(both > 50);     /* the overlap was exercised */
            free(got);
            for (int b = 0; b < 3; b++)
                free(q[b]);
        }
}

/* Only band pixels are evaluated: eval_px <= 1.25 x the pixels strictly
 * inside a band + 4096, and rows the bands miss are one constant run. */
static void test_only_band_pixels_are_evaluated(void **state)
{
    (void)state;
    for (int m = 0; m < 3; m++) {
        test_band bd[2];
        band_init(&bd[0], 100, 80, 60, 75, 0, methods[m]);
        band_init(&bd[1], 140, 70, 12, 22, 1, methods[m]);
        blend_channel ch[2] = {bd[0].ch, bd[1].ch};
        blend_plan p;
        blend_plan_init(&p);
        assert_int_equal(blend_plan_bands(ch, 2, &p, NULL), DB_OK);
        uint64_t inside = 0;
        for (int j = 0; j < H; j++)
            for (int i = 0; i < W; i++) {
                double d0 = hypot(i + 0.5 - 100, j + 0.5 - 80);
                double d1 = hypot(i + 0.5 - 140, j + 0.5 - 70);
                inside += (d0 > 60 && d0 < 75) || (d1 > 12 && d1 < 22);
            }
        print_message("%s: eval_px %llu, band pixels %llu, runs %zu\n",
                      scene_method_name(methods[m]), (unsigned long long)p.stats.eval_px,
                      (unsigned long long)inside, p.nruns);
        assert_true(p.stats.eval_px <= 1.25 * inside + 4096);
        /* Row 2 lies above both bands (75 px about y = 80 reaches y = 5). */
        assert_int_equal(p.line_start[3] - p.line_start[2], 1);
        assert_int_equal(p.runs[p.line_start[2]].value, 0);
        blend_plan_free(&p);
    }
}

/* A hole with its band's middle loop (blend_channel.mid): the normal
 * method measures each half apart, so t = 1/2 on the middle and each half
 * linear in distance, wherever the middle lies between the loops. */
static void test_a_hole_middle_loop_halves_the_band(void **state)
{
    (void)state;
    test_band h;
    band_init(&h, 100, 80, 20, 36, 1, BLEND_NORMAL);    /* masked 20, display 36 */
    blend_pt mid[NPTS];
    circle(mid, 100, 80, 24);                            /* t = 1/2 at d = 24, not 28 */
    h.ch.mid = mid;
    uint8_t *m = plan_bands(&h.ch, 1, NULL);
    /* Row 80 to the right of the centre: pixel i has d = i + 0.5 - 100. */
    int at22 = m[80 * W + 121], at24 = m[80 * W + 123], at30 = m[80 * W + 129];
    print_message("d 21.5: %d, 23.5: %d, 29.5: %d\n", at22, at24, at30);
    assert_true(abs(at22 - (int)lround(255 * 0.5 * 1.5 / 4)) <= 2);     /* 0.1875 */
    assert_true(abs(at24 - (int)lround(255 * 0.5 * 3.5 / 4)) <= 2);     /* 0.4375 */
    assert_true(abs(at30 - (int)lround(255 * (0.5 + 0.5 * 5.5 / 12))) <= 2);
    free(m);
}

/* With the middle halfway or so between the loops the position is the
 * parabola through t = 0, 1/2 and 1 at the three loops (a scale that
 * changes across the band), not each half linear in distance. */
static void test_a_hole_middle_loop_near_halfway_is_the_parabola(void **state)
{
    (void)state;
    test_band h;
    band_init(&h, 100, 80, 20, 36, 1, BLEND_NORMAL);    /* masked 20, display 36 */
    blend_pt mid[NPTS];
    circle(mid, 100, 80, 27);                            /* r = 9 / 16 from the display */
    h.ch.mid = mid;
    uint8_t *m = plan_bands(&h.ch, 1, NULL);
    int differs = 0;
    for (int i = 121; i < 136; i++) {
        double d = i + 0.5 - 100;   /* row 80, right of the centre */
        double want = 0.5 * (d - 20) * (d - 36) / ((27.0 - 20) * (27.0 - 36)) +
                      (d - 20) * (d - 27) / ((36.0 - 20) * (36.0 - 27));
        double halves = d < 27 ? 0.5 * (d - 20) / 7 : 0.5 + 0.5 * (d - 27) / 9;
        int got = m[80 * W + i];
        if (fabs(got - 255 * want) > 1.0)
            fail_msg("d %.1f: %d, want %.2f (the halves: %.2f)", d, got, 255 * want,
                     255 * halves);
        differs |= fabs(255 * (want - halves)) > 2.0;
    }
    assert_true(differs);   /* the halves would have failed */
    free(m);
}

/* blend_plan_build_fine plans the same bits as blend_plan_build_flags and
 * writes each band pixel's position before its rounding, which q rounds
 * (within half a step but where the running maximum moved q). */
static void test_fine_positions_are_what_q_rounds(void **state)
{
    (void)state;
    for (int m = 0; m < 3; m++)
        for (int hole = 0; hole < 2; hole++) {
            test_band b;
            band_init(&b, 100, 80, 30, 52, hole, methods[m]);
            if (hole) {     /* a hole as bands.c plans it: its loops exchanged */
                b.ch.inner = b.out;
                b.ch.outer = b.in;
                b.ch.outside = 0;
            }
            int flags = hole ? BLEND_PLAN_OCTANT_LAYOUT | BLEND_PLAN_NEAREST_EDGE : 0;
            blend_plan p, q;
            blend_plan_init(&p);
            blend_plan_init(&q);
            float *fine = malloc((size_t)W * H * sizeof *fine);
            assert_non_null(fine);
            for (size_t k = 0; k < (size_t)W * H; k++)
                fine[k] = NAN;
            assert_int_equal(blend_plan_build_flags(&b.ch, &p, NULL, BLEND_BAND_WIDEST, flags),
                             DB_OK);
            assert_int_equal(blend_plan_build_fine(&b.ch, &q, NULL, BLEND_BAND_WIDEST, flags,
                                                   fine), DB_OK);
            assert_int_equal(p.nruns, q.nruns);
            for (size_t k = 0; k < p.nruns; k++) {
                const blend_run *u = &p.runs[k], *v = &q.runs[k];
                assert_true(u->x0 == v->x0 && u->x1 == v->x1 && u->kind == v->kind &&
                            u->value == v->value && u->vals == v->vals);
            }
            assert_int_equal(p.nvals, q.nvals);
            assert_memory_equal(p.vals, q.vals, p.nvals);
            uint8_t *r = raster_of(&q);
            size_t ramp = 0, near = 0;
            for (size_t k = 0; k < (size_t)W * H; k++) {
                if (r[k] == 0 || r[k] == 255)
                    continue;
                ramp++;
                if (!(fine[k] >= 0.0f && fine[k] <= 1.0f))
                    fail_msg("%s hole %d: pixel %zu: q %d, no fine position",
                             scene_method_name(methods[m]), hole, k, r[k]);
                near += fabs(255.0 * fine[k] - r[k]) <= 0.5 + 1e-4;
            }
            print_message("%s hole %d: %zu ramp pixels, %zu within half a step\n",
                          scene_method_name(methods[m]), hole, ramp, near);
            assert_true(ramp > 1000 && near >= ramp - ramp / 100);
            free(r);
            free(fine);
            blend_plan_free(&p);
            blend_plan_free(&q);
        }
}

/* ---- through the board: span, pixel and auto equal the direct fill */

static void test_span_pixel_and_auto_paths_equal_the_direct_fill(void **state)
{
    (void)state;
    for (int m = 0; m < 3; m++) {
        test_band bd[2];
        band_init(&bd[0], 100, 80, 60, 75, 0, methods[m]);
        band_init(&bd[1], 150, 60, 15, 30, 1, methods[m]);
        blend_channel ch[2] = {bd[0].ch, bd[1].ch};
        blend_plan p;
        blend_plan_init(&p);
        assert_int_equal(blend_plan_bands(ch, 2, &p, NULL), DB_OK);
        uint8_t *direct = raster_of(&p);
        drv_poke_mode modes[3] = {DRV_POKE_SPAN, DRV_POKE_PIXEL, DRV_POKE_AUTO};
        for (int k = 0; k < 3; k++) {
            isa_bus bus;
            gc_board gc;
            drv_board d;
            isa_bus_init(&bus);
            assert_int_equal(gc_init(&gc, W, H, NULL), DB_OK);
            assert_int_equal(gc_attach(&gc, &bus, 0x300, "A"), 0);
            assert_int_equal(drv_open(&d, &bus, 0x300, W, H, NULL), DB_OK);
            assert_int_equal(drv_apply_plan(&d, &p, modes[k], NULL, NULL), DB_OK);
            assert_memory_equal(gc.vmem, direct, (size_t)W * H);
            assert_int_equal(gc.status, 0);
            drv_close(&d);
            gc_free(&gc);
        }
        free(direct);
        blend_plan_free(&p);
    }
}

/* ---- refusals */

static void test_bands_must_share_method_and_ramp(void **state)
{
    (void)state;
    test_band bd[2];
    band_init(&bd[0], 100, 80, 60, 75, 0, BLEND_NORMAL);
    band_init(&bd[1], 150, 60, 15, 30, 1, BLEND_QUADRANT);
    blend_channel ch[2] = {bd[0].ch, bd[1].ch};
    blend_plan p;
    db_error err;
    blend_plan_init(&p);
    assert_int_equal(blend_plan_bands(ch, 2, &p, &err), DB_ERR_INPUT);
    assert_string_equal(err.msg, "the bands of a channel share raster, kmax, ramp and method");
    assert_int_equal(blend_plan_bands(ch, 0, &p, &err), DB_ERR_INPUT);
    assert_int_equal(p.nruns, 0);
    blend_plan_free(&p);
}

static void test_a_bad_band_is_named_by_number(void **state)
{
    (void)state;
    test_band bd[2];
    band_init(&bd[0], 100, 80, 60, 75, 0, BLEND_NORMAL);
    band_init(&bd[1], 150, 60, 15, 30, 1, BLEND_NORMAL);
    for (int k = 0; k < NPTS; k++)
        bd[1].out[k] = (blend_pt){150, 60};     /* the masked loop collapses */
    blend_channel ch[2] = {bd[0].ch, bd[1].ch};
    blend_plan p;
    db_error err;
    blend_plan_init(&p);
    assert_int_equal(blend_plan_bands(ch, 2, &p, &err), DB_ERR_INPUT);
    assert_string_equal(err.field, "");
    assert_string_equal(err.msg, "band 2: inner: loop collapses: fewer than 3 distinct points");
    blend_plan_free(&p);
}

/* ---- the scene's band statement */

static db_status parse(const char *text, scene *s, db_error *err)
{
    return scene_parse(text, strlen(text), s, err);
}

#define HEAD "domeblend-scene 1\nraster 200 160\nchannel A\n"
#define ROWS4 "boundary 0 150 80 160 80\nboundary 90 100 130 100 140\n" \
              "boundary 180 50 80 40 80\nboundary 270 100 30 100 20\n"
#define HOLE4 "boundary 0 170 60 160 60\nboundary 90 150 80 150 70\n" \
              "boundary 180 130 60 140 60\nboundary 270 150 40 150 50\n"

static void test_band_statement_parses(void **state)
{
    (void)state;
    scene s;
    db_error err;
    assert_int_equal(parse(HEAD "center 100 80\n" ROWS4
                           "band hole display outside center 150 60\n" HOLE4
                           "band plain\n" ROWS4, &s, &err), DB_OK);
    const scene_channel *c = &s.ch[0];
    assert_int_equal(c->nbands, 3);
    assert_string_equal(c->band[0].name, SCENE_FIRST_BAND);
    assert_int_equal(c->band[0].implicit, 1);
    assert_int_equal(c->band[0].outside, 0);
    assert_string_equal(c->band[1].name, "hole");
    assert_int_equal(c->band[1].outside, 1);
    assert_int_equal(c->band[1].has_center, 1);
    assert_int_equal(c->band[1].line, 9);
    assert_int_equal(c->band[1].nrows, 4);
    assert_int_equal(c->band[2].has_center, 0);
    assert_int_equal(scene_channel_rows(&s, 0), 12);
    blend_pt pts[8];
    blend_channel ch;
    scene_band_input(&s, 0, 0, pts, &ch);
    assert_true(ch.cx == 100 && ch.cy == 80 && !ch.outside && !ch.center_auto);
    scene_band_input(&s, 0, 1, pts, &ch);
    assert_true(ch.cx == 150 && ch.cy == 60 && ch.outside && !ch.center_auto);
    assert_true(ch.inner[0].x == 170 && ch.outer[0].x == 160);
    scene_band_input(&s, 0, 2, pts, &ch);
    assert_true(ch.center_auto && !ch.outside);
    scene_free(&s);
    /* A version-1 scene without bands means what it meant. */
    assert_int_equal(parse(HEAD ROWS4, &s, &err), DB_OK);
    assert_int_equal(s.ch[0].nbands, 1);
    scene_band_input(&s, 0, 0, pts, &ch);
    assert_true(ch.cx == 100 && ch.cy == 80 && !ch.center_auto);
    scene_free(&s);
    /* Only explicit bands, display keyword and centre in either order. */
    assert_int_equal(parse(HEAD "band h center 150 60 display inside\n" HOLE4, &s, &err), DB_OK);
    assert_int_equal(s.ch[0].nbands, 1);
    assert_int_equal(s.ch[0].band[0].implicit, 0);
    scene_free(&s);
}

static void expect_refusal(const char *text, int line, const char *field, const char *msg)
{
    scene s;
    db_error err;
    assert_int_equal(parse(text, &s, &err), DB_ERR_INPUT);
    assert_int_equal(err.line, line);
    assert_string_equal(err.field, field);
    assert_string_equal(err.msg, msg);
    assert_int_equal(s.nch, 0);
}

static void test_band_statement_refusals(void **state)
{
    (void)state;
    expect_refusal(HEAD ROWS4 "band h display sideways\n" HOLE4, 8, "band display",
                   "must be inside or outside, got 'sideways'");
    expect_refusal(HEAD ROWS4 "band main\n" HOLE4, 8, "band NAME",
                   "'main' names the rows before the first band of channel 'A'");
    expect_refusal(HEAD ROWS4 "band h\n" HOLE4 "band H\n" HOLE4, 13, "band NAME",
                   "'H' is already a band of channel 'A' (line 8)");
    expect_refusal(HEAD ROWS4 "band h\nboundary 0 1 1 2 2\n", 8, "band",
                   "'h' of channel 'A' needs at least 4 rows, got 1");
    expect_refusal(HEAD ROWS4 "band h center 1\n", 8, "band Y", "missing");
    expect_refusal(HEAD ROWS4 "band h extra\n", 8, "band", "unexpected extra field 'extra'");
    expect_refusal(HEAD "band h\n" HOLE4 "center 1 1\n", 9, "center",
                   "must come before the channel's first band statement (a band's centre is "
                   "given on its band line: band NAME center X Y)");
    expect_refusal(HEAD "center 1 1\nband h\n" HOLE4, 4, "center",
                   "is the centre of the rows before the first band, and channel 'A' has none: "
                   "give a band's centre on its band line (band NAME center X Y)");
    expect_refusal(HEAD ROWS4 "band a\n" HOLE4 "band b\n" HOLE4 "band c\n" HOLE4 "band d\n",
                   23, "band", "more than 4 bands in channel 'A'");
    expect_refusal("domeblend-scene 1\nraster 200 160\nband h\n", 3, "band",
                   "outside a channel: it belongs after a 'channel' statement");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_one_band_plans_as_the_thesis_planner),
        cmocka_unit_test(test_hole_is_the_complement_of_its_loops),
        cmocka_unit_test(test_band_off_the_raster_changes_nothing),
        cmocka_unit_test(test_levels_are_the_product_of_the_gains),
        cmocka_unit_test(test_only_band_pixels_are_evaluated),
        cmocka_unit_test(test_a_hole_middle_loop_halves_the_band),
        cmocka_unit_test(test_a_hole_middle_loop_near_halfway_is_the_parabola),
        cmocka_unit_test(test_fine_positions_are_what_q_rounds),
        cmocka_unit_test(test_span_pixel_and_auto_paths_equal_the_direct_fill),
        cmocka_unit_test(test_bands_must_share_method_and_ramp),
        cmocka_unit_test(test_a_bad_band_is_named_by_number),
        cmocka_unit_test(test_band_statement_parses),
        cmocka_unit_test(test_band_statement_refusals),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
