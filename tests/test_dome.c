/* SPDX-License-Identifier: MIT */
/*
 * tests/test_dome.c — the dome and projector model, the reference gains,
 * the error measure, the seam deviation, the test pattern and gen
 * (sim/optics/, docs/dome-model.md).
 */
#include <errno.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cmocka.h>

#include "sim/util/jobs.h"
#include "sim/io/file.h"
#include "sim/cli/cmd.h"
#include "sim/optics/projector.h"
#include "sim/optics/reference.h"
#include "sim/optics/seam.h"
#include "sim/optics/pattern.h"
#include "sim/optics/scenegen.h"
#include "tests/dome_test.h"

/* ---- helpers */

static dome_lens centred_projector(double raster, int side)
{
    dome_lens p;
    memset(&p, 0, sizeof p);
    p.present = 1;
    p.fov_deg = 183.0;
    p.radius_px = 0.48 * raster;
    p.cx = p.cy = raster / 2.0;
    p.aim_az = side > 0 ? 0.0 : 180.0;
    p.aim_el = side * 90.0;
    p.band_deg = 3.0;
    p.side = side;
    return p;
}

/* A deterministic generator, so a failure reproduces. */
static double unit_random(uint64_t *state)
{
    *state = *state * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(*state >> 11) / 9007199254740992.0;
}

/* The text gen writes for o, NUL-terminated (free()). */
static char *gen_text(const dome_gen_opts *o, size_t *len)
{
    char *buf = NULL;
    size_t n = 0;
    FILE *f = open_memstream(&buf, &n);
    assert_non_null(f);
    assert_int_equal(dome_gen_write(o, f, NULL), DB_OK);
    assert_int_equal(fclose(f), 0);
    *len = n;
    return buf;
}

static void gen_scene(const dome_gen_opts *o, scene *s, dome_optics *op)
{
    size_t len;
    char *text = gen_text(o, &len);
    db_error e;
    memset(&e, 0, sizeof e);
    int rc = dome_optics_parse(text, len, s, op, &e);
    if (rc != 0)
        fprintf(stderr, "line %ld: %s: %s\n", e.line, e.field, e.msg);
    assert_int_equal(rc, 0);
    free(text);
}

static double raster_radius(const dome_projector *p, double x, double y)
{
    return hypot(x - p->cx - p->dx, y - p->cy - p->dy);
}

/* ---- the projector model */

static void raster_to_dome_to_raster_round_trips(void **state)
{
    (void)state;
    static const struct {
        double pos[3], az, el, roll, drift[3];
    } cfg[] = {
        {{0, 0, 0}, 0, 90, 0, {0, 0, 0}},
        {{0.1, -0.05, 0.02}, 0, 87, 0, {0, 0, 0}},
        {{-0.2, 0.1, -0.1}, 180, -80, 33, {4.5, -2.25, 1.5}},
        {{0.3, 0.3, 0.3}, 47, 12, -120, {-10, 7, -3}},
        {{0, 0, -0.6}, 250, 0, 5, {0.5, 0.5, 0.1}},
    };
    uint64_t rng = 42;
    for (size_t k = 0; k < sizeof cfg / sizeof cfg[0]; k++) {
        dome_lens sp = centred_projector(1024, 1);
        memcpy(sp.pos, cfg[k].pos, sizeof sp.pos);
        sp.aim_az = cfg[k].az;
        sp.aim_el = cfg[k].el;
        sp.roll_deg = cfg[k].roll;
        memcpy(sp.drift, cfg[k].drift, sizeof sp.drift);
        dome_projector p;
        assert_int_equal(dome_projector_init(&p, &sp), 0);
        int lit = 0;
        for (int n = 0; n < 2000; n++) {
            double x = 1024 * unit_random(&rng), y = 1024 * unit_random(&rng), v[3];
            if (dome_raster_to_dome(&p, x, y, v) != 0) {
                assert_true(raster_radius(&p, x, y) > sp.radius_px - 1e-9);
                continue;
            }
            lit++;
            assert_true(fabs(sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) - 1.0) < 1e-12);
            double x2, y2;
            assert_int_equal(dome_dome_to_raster(&p, v, &x2, &y2), 0);
            assert_true(fabs(x2 - x) < 1e-9);
            assert_true(fabs(y2 - y) < 1e-9);
        }
        assert_true(lit > 1000);    /* the image circle is most of the raster */
    }
}

static void zenith_projector_maps_azimuth_to_raster_angle(void **state)
{
    (void)state;
    /* Channel A's convention: raster right is azimuth 0, raster up 90. */
    dome_lens sp = centred_projector(1024, 1);
    dome_projector p;
    assert_int_equal(dome_projector_init(&p, &sp), 0);
    double x, y, east[3] = {1, 0, 0}, north[3] = {0, 1, 0};
    assert_int_equal(dome_dome_to_raster(&p, east, &x, &y), 0);
    assert_true(x > 512 + 400 && fabs(y - 512) < 1e-9);
    assert_int_equal(dome_dome_to_raster(&p, north, &x, &y), 0);
    assert_true(y < 512 - 400 && fabs(x - 512) < 1e-9);
    /* Channel B (looking down, aim az 180) is its mirror image in y. */
    dome_lens sb = centred_projector(1024, -1);
    dome_projector b;
    assert_int_equal(dome_projector_init(&b, &sb), 0);
    assert_int_equal(dome_dome_to_raster(&b, north, &x, &y), 0);
    assert_true(y > 512 + 400 && fabs(x - 512) < 1e-9);
}

static void centred_projector_puts_band_edges_on_closed_form_circles(void **state)
{
    (void)state;
    dome_lens sp = centred_projector(1024, 1);
    dome_projector p;
    assert_int_equal(dome_projector_init(&p, &sp), 0);
    for (int e = -1; e <= 1; e += 2) {
        double lat = e * 1.5;
        double want = sp.radius_px * (90.0 - lat) / 91.5;
        for (double az = 0; az < 360; az += 7.5) {
            double v[3] = {cos(lat * DOME_DEG) * cos(az * DOME_DEG),
                           cos(lat * DOME_DEG) * sin(az * DOME_DEG), sin(lat * DOME_DEG)};
            double x, y;
            assert_int_equal(dome_dome_to_raster(&p, v, &x, &y), 0);
            assert_true(fabs(hypot(x - 512, y - 512) - want) < 1e-9);
        }
    }
}

static void reference_follows_latitude_on_known_radii(void **state)
{
    (void)state;
    scene s;
    dome_optics s_o;
    memset(&s, 0, sizeof s);
    s.w = s.h = 1024;
    s.kmax = 255;
    s.ramp = BLEND_RAMP_DEFAULT;
    s.nch = 1;
    s_o.lens[0] = centred_projector(1024, 1);
    float *k = malloc(sizeof *k * 1024 * 1024);
    assert_non_null(k);
    assert_int_equal(dome_reference(&s, &s_o, 0, k), 0);
    double r_in = 491.52 * 88.5 / 91.5, r_out = 491.52;
    int ramp_px = 0;
    /* Along the row next to the centre, pixel centres lie at radius
     * hypot(i+0.5-512, 0.5): the ramp in latitude is linear in radius, 255
     * inside, 0 outside. */
    for (int i = 512; i < 1024; i++) {
        double r = hypot(i + 0.5 - 512, 0.5), lat = 90.0 - r / 491.52 * 91.5;
        float got = k[512 * 1024 + i];
        if (r < r_in)
            assert_true(got == 255.0f);
        else if (r > r_out)
            assert_true(got == 0.0f);
        else {
            assert_true(fabs(got - 255.0 * (lat + 1.5) / 3.0) < 1e-3);
            ramp_px++;
        }
    }
    assert_true(ramp_px >= 15 && ramp_px <= 17);    /* 3 degrees of 0.186 deg/px */
    assert_true(k[0] == 0.0f);                      /* the corner misses the dome */
    /* B's reference is the complement at the same dome latitudes. */
    s_o.lens[0] = centred_projector(1024, -1);
    assert_int_equal(dome_reference(&s, &s_o, 0, k), 0);
    int i = 512 + (int)(0.5 * (r_in + r_out));
    double lat = 90.0 - hypot(i + 0.5 - 512, 0.5) / 491.52 * 91.5;
    double lat_b = -lat;  /* B's theta from its axis equals A's */
    assert_true(fabs(k[512 * 1024 + i] - 255.0 * (1.5 - lat_b) / 3.0) < 1e-3);
    s_o.lens[0].present = 0;
    assert_int_equal(dome_reference(&s, &s_o, 0, k), -1);
    assert_int_equal(dome_reference(&s, &s_o, 1, k), -1);
    free(k);
}

/* The fast reference (rays only where the gain is not certain) gives the
 * brute force's floats, bit for bit: every report geometry at 256 and 512,
 * both channels, every ramp at 256. */
static void reference_equals_the_brute_force_on_every_report_dome(void **state)
{
    (void)state;
    static const int rasters[] = {256, 512};
    for (size_t ri = 0; ri < sizeof rasters / sizeof rasters[0]; ri++)
        for (int g = 0; g < dome_ngeometries; g++) {
            scene s;
            dome_optics op;
            assert_int_equal(dt_gen_scene(&dome_geometries[g], rasters[ri], &s, &op), 0);
            size_t npx = (size_t)s.w * (size_t)s.h;
            float *fast = malloc(npx * sizeof *fast), *brute = malloc(npx * sizeof *brute);
            assert_non_null(fast);
            assert_non_null(brute);
            int nramps = rasters[ri] == 256 ? 4 : 1;
            for (int rk = 0; rk < nramps; rk++) {
                s.ramp = BLEND_RAMP_DEFAULT;
                s.ramp.kind = (blend_ramp_kind)rk;
                if (rk == BLEND_RAMP_POWER) { s.ramp.p = 2; s.ramp.gamma = 2.2; }
                if (rk == BLEND_RAMP_SMOOTH) s.ramp.gamma = 2.2;
                for (int c = 0; c < s.nch; c++) {
                    memset(fast, 0xA5, npx * sizeof *fast);
                    assert_int_equal(dome_reference(&s, &op, c, fast), 0);
                    assert_int_equal(dome_reference_brute(&s, &op, c, brute), 0);
                    if (memcmp(fast, brute, npx * sizeof *fast) != 0)
                        fail_msg("%s at %d, channel %d, ramp %d: the references differ",
                                 dome_geometries[g].name, rasters[ri], c, rk);
                }
            }
            free(fast);
            free(brute);
            scene_free(&s);
        }
}

/* ... and on lenses gen would not make: wide and narrow fields, a
 * projector near the dome, turned and shifted light valves, no band, odd
 * rasters (fixed seed). */
static void reference_equals_the_brute_force_on_odd_lenses(void **state)
{
    (void)state;
    uint64_t rng = 42;
    scene s;
    dome_optics o;
    memset(&s, 0, sizeof s);
    s.kmax = 255;
    s.ramp = BLEND_RAMP_DEFAULT;
    s.nch = 1;
    for (int trial = 0; trial < 24; trial++) {
        s.w = 40 + (int)(unit_random(&rng) * 160);
        s.h = 40 + (int)(unit_random(&rng) * 160);
        dome_lens *p = &o.lens[0];
        *p = centred_projector(s.w, unit_random(&rng) < 0.5 ? 1 : -1);
        p->fov_deg = 20.0 + unit_random(&rng) * 335.0;
        p->radius_px = (0.1 + unit_random(&rng)) * s.w;
        p->cx = unit_random(&rng) * s.w;
        p->cy = unit_random(&rng) * s.h;
        for (int k = 0; k < 3; k++)
            p->pos[k] = (unit_random(&rng) - 0.5) * (trial % 4 == 3 ? 1.1 : 0.4);
        p->aim_az = unit_random(&rng) * 360.0;
        p->aim_el = unit_random(&rng) * 180.0 - 90.0;
        p->roll_deg = unit_random(&rng) * 360.0;
        p->drift[0] = (unit_random(&rng) - 0.5) * 20.0;
        p->drift[1] = (unit_random(&rng) - 0.5) * 20.0;
        p->drift[2] = (unit_random(&rng) - 0.5) * 10.0;
        p->band_deg = trial % 6 == 5 ? 0.0 : unit_random(&rng) * 30.0;
        size_t npx = (size_t)s.w * (size_t)s.h;
        float *fast = malloc(npx * sizeof *fast), *brute = malloc(npx * sizeof *brute);
        assert_non_null(fast);
        assert_non_null(brute);
        assert_int_equal(dome_reference(&s, &o, 0, fast), 0);
        assert_int_equal(dome_reference_brute(&s, &o, 0, brute), 0);
        if (memcmp(fast, brute, npx * sizeof *fast) != 0)
            fail_msg("trial %d: the references differ", trial);
        free(fast);
        free(brute);
    }
}

static void points_outside_the_field_are_reported(void **state)
{
    (void)state;
    dome_lens sp = centred_projector(1024, 1);
    dome_projector p;
    assert_int_equal(dome_projector_init(&p, &sp), 0);
    double v[3], x, y, below[3] = {0, 0.6, -0.8};
    assert_int_equal(dome_raster_to_dome(&p, 512 + 491.6, 512, v), -1);
    assert_int_equal(dome_raster_to_dome(&p, 512 + 491.4, 512, v), 0);
    assert_int_equal(dome_raster_lit(&p, 512 + 491.6, 512), 0);
    assert_int_equal(dome_raster_lit(&p, 512, 512 - 491.4), 1);
    assert_int_equal(dome_dome_to_raster(&p, below, &x, &y), -1);
    /* The extrapolation continues the f-theta map past the rim. */
    double theta = 90.0 + asin(0.8) / DOME_DEG;
    assert_true(fabs(hypot(x - 512, y - 512) - 491.52 * theta / 91.5) < 1e-9);
    sp.pos[0] = 1.0;
    assert_int_equal(dome_projector_init(&p, &sp), -1);
    sp.pos[0] = 0.0;
    sp.fov_deg = 360.0;
    assert_int_equal(dome_projector_init(&p, &sp), -1);
}

static void band_position_is_clamped_and_sided(void **state)
{
    (void)state;
    assert_true(dome_band_t(0.0, 3.0, 1) == 0.5);
    assert_true(dome_band_t(1.5, 3.0, 1) == 1.0);
    assert_true(dome_band_t(-1.5, 3.0, 1) == 0.0);
    assert_true(dome_band_t(-1.5, 3.0, -1) == 1.0);
    assert_true(dome_band_t(40.0, 3.0, -1) == 0.0);
    assert_true(fabs(dome_band_t(0.75, 3.0, 1) - 0.75) < 1e-15);
    assert_true(dome_band_t(0.1, 0.0, 1) == 1.0 && dome_band_t(-0.1, 0.0, 1) == 0.0);
}

/* ---- the error measure */

static void error_counts_only_band_pixels(void **state)
{
    (void)state;
    /* Pixel 0, 1: both at an end (not counted). 2: reference inside, K 0.
     * 3: K inside, reference at kmax. 4, 5: both inside. */
    const uint8_t lv[6] = {0, 255, 0, 200, 100, 50};
    const float kr[6] = {0.0f, 255.0f, 3.0f, 255.0f, 100.5f, 51.5f};
    dome_error e;
    dome_measure_error(lv, kr, 3, 2, 255, &e);
    assert_int_equal(e.band_px, 4);
    assert_true(fabs(e.max_err - 55.0) < 1e-9);
    double rms = sqrt((9.0 + 55.0 * 55.0 + 0.25 + 2.25) / 4.0);
    assert_true(fabs(e.rms_err - rms) < 1e-9);
    assert_true(fabs(e.over1_pct - 75.0) < 1e-9);   /* 3, 55, 1.5 exceed 1 */
}

static void error_of_no_band_is_zero(void **state)
{
    (void)state;
    const uint8_t lv[4] = {0, 0, 255, 255};
    const float kr[4] = {0.0f, 0.0f, 255.0f, 255.0f};
    dome_error e;
    memset(&e, 0xAB, sizeof e);
    dome_measure_error(lv, kr, 2, 2, 255, &e);
    assert_int_equal(e.band_px, 0);
    assert_true(e.max_err == 0.0 && e.rms_err == 0.0 && e.over1_pct == 0.0);
}

/* ---- the seam */

typedef struct {
    scene s;
    dome_optics o;
    dome_optics s_o;
    uint8_t *vmem[2];
    float *kref;
    gc_rgb pal[256];
    dome_view_input in[2];
} seam_fixture;

/* A perfect blend of the default dome with ramp r: every channel's video
 * memory the reference rounded to the nearest level, a grey palette. */
static void seam_fixture_init_ramp(seam_fixture *f, int raster, blend_ramp r)
{
    dome_gen_opts o;
    dome_gen_defaults(&o);
    o.raster = raster;
    gen_scene(&o, &f->s, &f->o);
    f->s.ramp = r;
    size_t np = (size_t)raster * (size_t)raster;
    f->kref = malloc(sizeof *f->kref * np);
    assert_non_null(f->kref);
    for (int i = 0; i < 256; i++)
        f->pal[i] = (gc_rgb){(uint8_t)i, (uint8_t)i, (uint8_t)i};
    for (int c = 0; c < 2; c++) {
        f->vmem[c] = malloc(np);
        assert_non_null(f->vmem[c]);
        assert_int_equal(dome_reference(&f->s, &f->o, c, f->kref), 0);
        for (size_t p = 0; p < np; p++)
            f->vmem[c][p] = (uint8_t)lround(f->kref[p]);
        f->in[c] = (dome_view_input){raster, raster, f->vmem[c], f->pal};
    }
}

static void seam_fixture_init(seam_fixture *f, int raster)
{
    seam_fixture_init_ramp(f, raster, BLEND_RAMP_DEFAULT);
}

static void seam_fixture_free(seam_fixture *f)
{
    for (int c = 0; c < 2; c++)
        free(f->vmem[c]);
    free(f->kref);
    scene_free(&f->s);
}

static void perfect_blend_has_small_seam_deviation(void **state)
{
    (void)state;
    seam_fixture f;
    seam_fixture_init(&f, 1024);
    double dev = -1;
    db_error err = {0};
    assert_int_equal(dome_seam(&f.s, &f.o, f.in, &dev, NULL, NULL, &err), 0);
    /* Measured 1.43 %, at the band edges: bilinear reconstruction rounds
     * off the linear ramp's kinks, by up to slope * pixel / 4 = 1/64 of full
     * light with 16 pixels across the band, on two differently phased grids.
     * The seam itself is flat: see the smooth ramp below. */
    assert_true(dev >= 0.0 && dev < 100.0 / 64.0);
    seam_fixture_free(&f);
}

static void perfect_smooth_blend_stays_under_half_a_percent(void **state)
{
    (void)state;
    seam_fixture f;
    /* The same dome with a smoothstep ramp: no kink at the band edges, so
     * only level rounding (0.2 % per channel) and curvature remain.
     * Measured 0.42 %. */
    seam_fixture_init_ramp(&f, 1024, (blend_ramp){BLEND_RAMP_SMOOTH, 160.0, 1.0, 1.0, 0.5, {0}});
    double dev = -1;
    db_error err = {0};
    assert_int_equal(dome_seam(&f.s, &f.o, f.in, &dev, NULL, NULL, &err), 0);
    assert_true(dev >= 0.0 && dev < 0.5);
    seam_fixture_free(&f);
}

static void channel_zeroed_in_band_breaks_the_seam(void **state)
{
    (void)state;
    seam_fixture f;
    seam_fixture_init(&f, 512);
    /* kref holds channel B's reference now: black out its ramp. */
    for (size_t p = 0; p < (size_t)512 * 512; p++)
        if (f.kref[p] > 0.0f && f.kref[p] < 255.0f)
            f.vmem[1][p] = 0;
    double dev = -1;
    db_error err = {0};
    assert_int_equal(dome_seam(&f.s, &f.o, f.in, &dev, NULL, NULL, &err), 0);
    assert_true(dev > 45.0);
    seam_fixture_free(&f);
}

/* Two black levels add up in the band: against what one channel shows,
 * response(V), the band is brighter by the other channel's black, B /
 * (B + (1 - B) V) with gamma 1 whatever the ramp (the gains sum to one):
 * the floor no multiplier can remove (docs/dome-model.md, "Seam deviation"). */
static void black_level_is_a_seam_at_every_level(void **state)
{
    (void)state;
    seam_fixture f;
    seam_fixture_init(&f, 512);
    double dev0, dev1;
    db_error err = {0};
    assert_int_equal(dome_seam(&f.s, &f.o, f.in, &dev0, NULL, NULL, &err), 0);
    f.o.resp.black = 0.02;
    static const double levels[] = {1.0, 0.5, 0.25, 0.05};
    for (size_t k = 0; k < sizeof levels / sizeof levels[0]; k++) {
        double v = levels[k], floor_pct = 100.0 * 0.02 / (0.02 + 0.98 * v);
        assert_int_equal(dome_seam_level(&f.s, &f.o, f.in, v, &dev1, NULL, NULL, &err), 0);
        print_message("level %.2f: seam %.3f %%, floor %.3f %%\n", v, dev1, floor_pct);
        assert_true(fabs(dev1 - floor_pct) <= dev0 + 0.1);
    }
    /* A gamma of 2.2 on a linear ramp darkens mid-band: about -50 %. */
    f.o.resp.black = 0.0;
    f.o.resp.gamma = 2.2;
    assert_int_equal(dome_seam(&f.s, &f.o, f.in, &dev1, NULL, NULL, &err), 0);
    assert_true(dev1 > 40.0 && dev1 < 60.0);
    /* No video level, no light: refused. */
    assert_int_equal(dome_seam_level(&f.s, &f.o, f.in, 0.0, &dev1, NULL, NULL, &err),
                     DB_ERR_INPUT);
    assert_string_equal(err.msg, "level 0 is not a video level in (0, 1]");
    seam_fixture_free(&f);
}

static void seam_needs_two_projector_channels(void **state)
{
    (void)state;
    seam_fixture f;
    seam_fixture_init(&f, 64);
    f.o.lens[1].present = 0;
    double dev;
    db_error err = {0};
    assert_int_equal(dome_seam(&f.s, &f.o, f.in, &dev, NULL, NULL, &err), DB_ERR_INPUT);
    assert_non_null(strstr(err.msg, "two or more"));
    f.o.lens[1].present = 1;
    f.in[1].w = 63;
    assert_int_equal(dome_seam(&f.s, &f.o, f.in, &dev, NULL, NULL, &err), DB_ERR_INPUT);
    seam_fixture_free(&f);
}

static void seam_figures_are_written(void **state)
{
    (void)state;
    seam_fixture f;
    seam_fixture_init(&f, 256);
    char dir[] = "/tmp/test_dome_XXXXXX";
    assert_non_null(mkdtemp(dir));
    char dome[64], seam[64];
    snprintf(dome, sizeof dome, "%s/dome.png", dir);
    snprintf(seam, sizeof seam, "%s/seam.png", dir);
    double dev;
    db_error err = {0};
    int rc = dome_seam(&f.s, &f.o, f.in, &dev, dome, seam, &err);
    if (rc != 0)
        fprintf(stderr, "%s\n", err.msg);
    assert_int_equal(rc, 0);
    assert_int_equal(access(dome, R_OK), 0);
    assert_int_equal(access(seam, R_OK), 0);
    unlink(dome);
    unlink(seam);
    rmdir(dir);
    seam_fixture_free(&f);
}

/* ---- the test pattern */

static void pattern_matches_across_the_seam(void **state)
{
    (void)state;
    dome_gen_opts o;
    dome_gen_defaults(&o);
    o.raster = 512;
    scene s;
    dome_optics s_o;
    gen_scene(&o, &s, &s_o);
    uint8_t *rgb[2];
    dome_projector p[2];
    for (int c = 0; c < 2; c++) {
        rgb[c] = malloc((size_t)512 * 512 * 3);
        assert_non_null(rgb[c]);
        assert_int_equal(dome_pattern(&s, &s_o, c, rgb[c]), 0);
        assert_int_equal(dome_projector_init(&p[c], &s_o.lens[c]), 0);
        assert_int_equal(rgb[c][0] | rgb[c][1] | rgb[c][2], 0);  /* dark corner */
    }
    /* The same dome point seen by both channels shows the same colour,
     * except where a grid line or the ground banding passes between the two
     * nearest pixel centres. */
    int agree = 0, n = 0;
    for (double az = 0.3; az < 360; az += 1.1, n++) {
        double v[3] = {cos(az * DOME_DEG), sin(az * DOME_DEG), 0};
        const uint8_t *q[2];
        for (int c = 0; c < 2; c++) {
            double x, y;
            assert_int_equal(dome_dome_to_raster(&p[c], v, &x, &y), 0);
            q[c] = rgb[c] + 3 * ((size_t)floor(y) * 512 + (size_t)floor(x));
        }
        agree += abs(q[0][0] - q[1][0]) < 12 && abs(q[0][1] - q[1][1]) < 12 &&
                 abs(q[0][2] - q[1][2]) < 12;
    }
    assert_true(agree > 0.9 * n);
    free(rgb[0]);
    free(rgb[1]);
    /* Without a projector: a raster-space pattern, sky on top. */
    s_o.lens[0].present = 0;
    uint8_t *r = malloc((size_t)512 * 512 * 3);
    assert_non_null(r);
    assert_int_equal(dome_pattern(&s, &s_o, 0, r), 0);
    const uint8_t *top = r + 3 * (5 * 512 + 5), *bottom = r + 3 * (500 * 512 + 5);
    assert_true(top[2] > top[1] && bottom[1] > bottom[2]);
    assert_int_equal(dome_pattern(&s, &s_o, 2, r), -1);
    free(r);
    scene_free(&s);
}

/* ---- gen */

static void gen_scene_has_two_channels_of_36_rows(void **state)
{
    (void)state;
    dome_gen_opts o;
    dome_gen_defaults(&o);
    scene s;
    dome_optics s_o;
    gen_scene(&o, &s, &s_o);
    assert_int_equal(s.w, 1024);
    assert_int_equal(s.h, 1024);
    assert_int_equal(s.kmax, 255);
    assert_int_equal(s.nch, 2);
    assert_int_equal(scene_channel_port(&s, 0), 0x300);
    assert_int_equal(scene_channel_port(&s, 1), 0x310);
    for (int c = 0; c < 2; c++) {
        const scene_channel *ch = &s.ch[c];
        assert_int_equal(ch->band[0].nrows, 36);
        const dome_lens *lens = &s_o.lens[c];
        assert_true(lens->present);
        assert_int_equal(lens->side, c ? -1 : 1);
        assert_true(lens->fov_deg == 183.0 && lens->radius_px == 491.52);
        assert_true(lens->band_deg == 3.0);
        assert_true(ch->has_center && ch->cx == 512.0 && ch->cy == 512.0);
        for (int k = 0; k < 36; k++)
            assert_true(ch->band[0].rows[k].az == 10.0 * k);
    }
    scene_free(&s);
}

/* The perceived boundary point of each row is where the model puts its
 * band-edge mark, and the imaginary one (2C - A) near the other edge's. */
static void gen_indicators_lie_on_the_band_edges(void **state)
{
    (void)state;
    dome_gen_opts o;
    dome_gen_defaults(&o);
    o.offset[0] = 0.05;
    o.offset[1] = -0.03;
    o.fov = 186;    /* the off-centre band stays in the lens field */
    o.drift[0] = 6;
    o.drift[1] = -4;
    o.drift[2] = 0.7;
    scene s;
    dome_optics s_o;
    gen_scene(&o, &s, &s_o);
    for (int c = 0; c < 2; c++) {
        dome_projector p;
        assert_int_equal(dome_projector_init(&p, &s_o.lens[c]), 0);
        int side = s_o.lens[c].side;
        for (int k = 0; k < s.ch[c].band[0].nrows; k++) {
            const scene_row *r = &s.ch[c].band[0].rows[k];
            double lat_a = (k % 2 ? -1.5 : 1.5), az = s.ch[c].band[0].rows[k].az;
            int a_inner = side * lat_a > 0;
            blend_pt pa = a_inner ? r->inner : r->outer, pi = a_inner ? r->outer : r->inner;
            for (int e = 0; e < 2; e++) {
                double lat = e ? -lat_a : lat_a, x, y;
                double v[3] = {cos(lat * DOME_DEG) * cos(az * DOME_DEG),
                               cos(lat * DOME_DEG) * sin(az * DOME_DEG), sin(lat * DOME_DEG)};
                /* The offset lens may miss part of the far edge: the
                 * extrapolated position is still the mark's. */
                (void)dome_dome_to_raster(&p, v, &x, &y);
                blend_pt q = e ? pi : pa;
                /* %.6f in the file; the imaginary point is a linear guess. */
                assert_true(hypot(q.x - x, q.y - y) < (e ? 0.05 : 1e-5));
            }
        }
    }
    scene_free(&s);
}

static void stale_indicators_ignore_the_drift(void **state)
{
    (void)state;
    dome_gen_opts o;
    dome_gen_defaults(&o);
    scene plain, drifted, stale;
    dome_optics plain_o, drifted_o, stale_o;
    gen_scene(&o, &plain, &plain_o);
    o.drift[0] = 5;
    o.drift[1] = -3;
    o.drift[2] = 0.5;
    gen_scene(&o, &drifted, &drifted_o);
    o.stale = 1;
    gen_scene(&o, &stale, &stale_o);
    /* The projector line keeps the drift in both. */
    assert_true(stale_o.lens[0].drift[0] == 5 && drifted_o.lens[0].drift[2] == 0.5);
    assert_true(stale_o.lens[1].drift[0] == 0);
    for (int k = 0; k < 36; k++) {
        const scene_row *a = &plain.ch[0].band[0].rows[k], *d = &drifted.ch[0].band[0].rows[k],
                        *st = &stale.ch[0].band[0].rows[k];
        assert_true(fabs(st->inner.x - a->inner.x) < 1e-12
                    && fabs(st->outer.y - a->outer.y) < 1e-12);
        assert_true(hypot(d->inner.x - a->inner.x, d->inner.y - a->inner.y) > 1.0);
        /* Channel B has no drift: identical in all three. */
        assert_true(drifted.ch[1].band[0].rows[k].inner.x == plain.ch[1].band[0].rows[k].inner.x);
    }
    assert_true(drifted.ch[0].cx == 517.0 && drifted.ch[0].cy == 509.0);
    scene_free(&plain);
    scene_free(&drifted);
    scene_free(&stale);
}

static void gen_rejects_options_out_of_range(void **state)
{
    (void)state;
    dome_gen_opts o;
    db_error err = {0};
    dome_gen_defaults(&o);
    o.offset[0] = 0.8;
    o.offset[1] = 0.8;
    assert_int_equal(dome_gen_write(&o, stdout, &err), DB_ERR_INPUT);
    assert_non_null(strstr(err.msg, "offset"));
    dome_gen_defaults(&o);
    o.step = 120;
    assert_int_equal(dome_gen_write(&o, stdout, &err), DB_ERR_INPUT);
    dome_gen_defaults(&o);
    o.band = 0;
    assert_int_equal(dome_gen_write(&o, stdout, &err), DB_ERR_INPUT);
}


/* ---- the area-of-interest inset (docs/dome-model.md, "The inset") */

static void inset_opts(dome_gen_opts *o, int raster, double az, double el, double fov)
{
    dome_gen_defaults(o);
    o->raster = raster;
    o->inset_n = 3;
    o->inset[0] = az;
    o->inset[1] = el;
    o->inset[2] = fov;
}

static int band_of(const scene *s, int c, const char *name)
{
    for (int b = 0; b < s->ch[c].nbands; b++)
        if (strcmp(s->ch[c].band[b].name, name) == 0)
            return b;
    return -1;
}

static void gen_inset_adds_channel_I_and_a_hole_where_seen(void **state)
{
    (void)state;
    dome_gen_opts o;
    inset_opts(&o, 256, 20, 30, 45);    /* lowest point at latitude 7.5: A alone */
    scene s;
    dome_optics op;
    gen_scene(&o, &s, &op);
    assert_int_equal(s.nch, 3);
    assert_string_equal(s.ch[2].name, "I");
    assert_int_equal(scene_channel_port(&s, 2), 0x320);
    assert_true(op.inset.present);
    assert_string_equal(op.inset.band, DOME_GEN_INSET_BAND);
    int bi = band_of(&s, 2, "inset"), ba = band_of(&s, 0, "inset");
    assert_int_equal(s.ch[2].nbands, 1);
    assert_int_equal(bi, 0);
    assert_false(s.ch[2].band[bi].outside);
    assert_true(ba > 0);
    assert_true(s.ch[0].band[ba].outside);
    assert_true(s.ch[0].band[ba].nrows >= 24);
    assert_int_equal(band_of(&s, 1, "inset"), -1);
    assert_int_equal(dome_inset_channel(&s, &op), 2);
    assert_int_equal(op.lens[2].side, 0);
    scene_free(&s);
}

static void gen_inset_across_the_equator_holes_both_hemispheres(void **state)
{
    (void)state;
    dome_gen_opts o;
    inset_opts(&o, 256, 200, 10, 60);   /* latitudes -20..40 */
    scene s;
    dome_optics op;
    gen_scene(&o, &s, &op);
    assert_true(s.ch[0].band[band_of(&s, 0, "inset")].outside);
    assert_true(s.ch[1].band[band_of(&s, 1, "inset")].outside);
    scene_free(&s);
}

/* The angle of unit v from the inset's axis, degrees: an independent
 * spelling of the ring (acos of the dot product). */
static double inset_angle(const dome_inset *in, const double v[3])
{
    double ce = cos(in->aim_el * DOME_DEG);
    double a[3] = {ce * cos(in->aim_az * DOME_DEG), ce * sin(in->aim_az * DOME_DEG),
                   sin(in->aim_el * DOME_DEG)};
    return acos(v[0] * a[0] + v[1] * a[1] + v[2] * a[2]) / DOME_DEG;
}

/* A hemisphere pixel in the inset's ring (and in the equator band, the
 * inset straddling it) has the gain of its equator band times the gain of
 * its hole, whose position is 1 - the inset's own there. */
static void reference_is_the_product_of_the_band_gains(void **state)
{
    (void)state;
    dome_gen_opts o;
    inset_opts(&o, 512, 200, 10, 60);
    scene s;
    dome_optics op;
    gen_scene(&o, &s, &op);
    size_t np = (size_t)s.w * (size_t)s.h;
    float *k = malloc(np * sizeof *k);
    assert_non_null(k);
    const dome_inset *in = &op.inset;
    for (int c = 0; c < 2; c++) {
        assert_int_equal(dome_reference(&s, &op, c, k), 0);
        dome_projector p;
        assert_int_equal(dome_projector_init(&p, &op.lens[c]), 0);
        int both = 0, ring = 0;
        for (int j = 0; j < s.h; j++)
            for (int i = 0; i < s.w; i++) {
                double v[3];
                if (dome_raster_to_dome(&p, i + 0.5, j + 0.5, v) != 0)
                    continue;
                double lat = asin(v[2]) / DOME_DEG;
                double te = fmin(fmax((op.lens[c].side * lat + 1.5) / 3.0, 0.0), 1.0);
                double ti = fmin(fmax((0.5 * in->fov_deg - inset_angle(in, v)) / in->band_deg,
                                      0.0), 1.0);
                double want = 255.0 * te * (1.0 - ti);
                assert_true(fabs(k[(size_t)j * s.w + i] - want) < 1e-3);
                ring += ti > 0.0 && ti < 1.0;
                both += ti > 0.0 && ti < 1.0 && te > 0.0 && te < 1.0;
            }
        assert_true(ring > 100);
        assert_true(both > 10);
    }
    /* The inset's own channel: the ring's position itself. */
    assert_int_equal(dome_reference(&s, &op, 2, k), 0);
    dome_projector p;
    assert_int_equal(dome_projector_init(&p, &op.lens[2]), 0);
    for (int j = 0; j < s.h; j += 3)
        for (int i = 0; i < s.w; i += 3) {
            double v[3];
            if (dome_raster_to_dome(&p, i + 0.5, j + 0.5, v) != 0)
                continue;
            double ti = fmin(fmax((0.5 * in->fov_deg - inset_angle(in, v)) / in->band_deg,
                                  0.0), 1.0);
            assert_true(fabs(k[(size_t)j * s.w + i] - 255.0 * ti) < 1e-3);
        }
    free(k);
    scene_free(&s);
}

static void reference_equals_the_brute_force_on_inset_domes(void **state)
{
    (void)state;
    static const double insets[][3] = {{20, 30, 45}, {200, 10, 60}, {0, 60, 30}};
    for (size_t g = 0; g < sizeof insets / sizeof insets[0]; g++) {
        dome_gen_opts o;
        inset_opts(&o, 256, insets[g][0], insets[g][1], insets[g][2]);
        scene s;
        dome_optics op;
        gen_scene(&o, &s, &op);
        size_t npx = (size_t)s.w * (size_t)s.h;
        float *fast = malloc(npx * sizeof *fast), *brute = malloc(npx * sizeof *brute);
        assert_non_null(fast);
        assert_non_null(brute);
        for (int rk = 0; rk < 2; rk++) {
            s.ramp = BLEND_RAMP_DEFAULT;
            if (rk) {
                s.ramp.kind = BLEND_RAMP_SMOOTH;
                s.ramp.gamma = 2.2;
            }
            for (int c = 0; c < s.nch; c++) {
                memset(fast, 0xA5, npx * sizeof *fast);
                assert_int_equal(dome_reference(&s, &op, c, fast), 0);
                assert_int_equal(dome_reference_brute(&s, &op, c, brute), 0);
                if (memcmp(fast, brute, npx * sizeof *fast) != 0)
                    fail_msg("inset %zu, channel %d, ramp %d: the references differ", g, c, rk);
            }
        }
        free(fast);
        free(brute);
        scene_free(&s);
    }
}

/* gen --inset AZ,EL,FOV (g) at n x n into s and op, a video memory for it
 * (malloc'd, returned) and the identity gain table in lut. */
static uint8_t *gen_inset_memory(int n, const double g[3], scene *s, dome_optics *op,
                                 uint8_t lut[256])
{
    dome_gen_opts o;
    inset_opts(&o, n, g[0], g[1], g[2]);
    gen_scene(&o, s, op);
    uint8_t *vmem = malloc((size_t)s->w * (size_t)s->h);
    assert_non_null(vmem);
    for (int q = 0; q < 256; q++)
        lut[q] = (uint8_t)q;
    return vmem;
}

/* The reference and the error in one pass (no W x H floats) give the
 * figures of the reference and dome_measure_error apart, on blends of
 * inset domes with a few levels off, for 1 and 2 jobs. */
static void reference_measure_equals_reference_then_error(void **state)
{
    (void)state;
    static const double insets[][3] = {{20, 30, 45}, {45, 0, 45}};
    for (size_t g = 0; g < sizeof insets / sizeof insets[0]; g++) {
        scene s;
        dome_optics op;
        uint8_t lut[256];
        uint8_t *vmem = gen_inset_memory(256, insets[g], &s, &op, lut);
        size_t npx = (size_t)s.w * (size_t)s.h;
        float *kref = malloc(npx * sizeof *kref);
        assert_non_null(kref);
        for (int c = 0; c < s.nch; c++) {
            assert_int_equal(dome_reference(&s, &op, c, kref), 0);
            for (size_t p = 0; p < npx; p++)    /* the reference, rounded, some off */
                vmem[p] = (uint8_t)fminf(255.0f, floorf(kref[p] + 0.5f) + (p % 97 == 0));
            dome_error want, got;
            dome_measure_error(vmem, kref, s.w, s.h, s.kmax, &want);
            for (int jobs = 1; jobs <= 2; jobs++) {
                jobs_set(jobs);
                assert_int_equal(dome_reference_measure(&s, &op, c, vmem, lut, &got), 0);
                assert_true(got.max_err == want.max_err && got.band_px == want.band_px &&
                            got.over1_pct == want.over1_pct);
                assert_true(fabs(got.rms_err - want.rms_err) <= 1e-12 * want.rms_err);
            }
            jobs_set(0);
        }
        free(kref);
        free(vmem);
        scene_free(&s);
    }
}

/* Where an inset's ring crosses the equator band, a hemisphere's level is
 * the product of two bands' gains: from positions rounded once each it
 * missed the exact product by up to 1.15 levels (gen --inset 20,0,45 and
 * 20,0,60, normal), and from positions fitted to the rounded ones, with
 * each half of the hole's band linear in distance, by up to 1.17 (20,0,30
 * and 20,10,30..60, where the ring meets the equator near the lens rim);
 * from the planners' own unrounded positions and the parabola through the
 * hole's three loops (docs/algorithm.md section 11, "The middle of a
 * hole's band", "Fine positions where bands overlap") within a level. */
static void inset_on_the_equator_is_within_a_level(void **state)
{
    (void)state;
    static const double insets[][3] = {{20, 0, 45}, {20, 0, 60}, {20, 0, 30},
                                       {20, 10, 30}, {20, 10, 45}, {20, 10, 60}};
    for (size_t g = 0; g < sizeof insets / sizeof insets[0]; g++) {
        scene s;
        dome_optics op;
        uint8_t lut[256];
        uint8_t *vmem = gen_inset_memory(1024, insets[g], &s, &op, lut);
        render_opts ro = {.override_method = 1, .method = BLEND_NORMAL};
        blend_plan p;
        blend_plan_init(&p);
        for (int c = 0; c < 2; c++) {
            render_figures f;
            db_error e;
            assert_int_equal(render_plan_channel(&s, c, &ro, &p, &f, &e), DB_OK);
            assert_true(s.ch[c].nbands == 2);
            blend_plan_rasterize(&p, vmem);
            dome_error err;
            assert_int_equal(dome_reference_measure(&s, &op, c, vmem, lut, &err), 0);
            if (err.max_err > 1.0 || err.rms_err > 0.35)
                fail_msg("inset %g,%g,%g channel %s: max %.3f rms %.3f", insets[g][0],
                         insets[g][1], insets[g][2], s.ch[c].name, err.max_err, err.rms_err);
        }
        blend_plan_free(&p);
        free(vmem);
        scene_free(&s);
    }
}

/* A perfect blend of an inset dome (video memory = the rounded reference):
 * one seam figure per band, the worst of them the whole, the ring's within
 * the bilinear floor of its band (docs/dome-model.md), and seam-I.png. */
static void inset_seams_are_measured_per_band(void **state)
{
    (void)state;
    dome_gen_opts o;
    inset_opts(&o, 1024, 30, 30, 45);  /* clear of the equator band */
    scene s;
    dome_optics op;
    gen_scene(&o, &s, &op);
    size_t np = (size_t)s.w * (size_t)s.h;
    float *k = malloc(np * sizeof *k);
    uint8_t *vm[3];
    gc_rgb pal[256];
    dome_view_input in[3];
    for (int i = 0; i < 256; i++)
        pal[i] = (gc_rgb){(uint8_t)i, (uint8_t)i, (uint8_t)i};
    for (int c = 0; c < 3; c++) {
        vm[c] = malloc(np);
        assert_non_null(vm[c]);
        assert_int_equal(dome_reference(&s, &op, c, k), 0);
        for (size_t p = 0; p < np; p++)
            vm[c][p] = (uint8_t)lround(k[p]);
        in[c] = (dome_view_input){s.w, s.h, vm[c], pal};
    }
    char dir[] = "/tmp/domeblend-inset-XXXXXX", ring[64];
    assert_non_null(mkdtemp(dir));
    dome_inset_seam_name(&s, &op, ring, sizeof ring);
    assert_string_equal(ring, "seam-I");
    char path[128];
    snprintf(path, sizeof path, "%s/%s.png", dir, ring);
    dome_seam_figures r;
    db_error err = {0};
    assert_int_equal(dome_seams(&s, &op, in, &r, NULL, NULL, path, &err), DB_OK);
    assert_int_equal(r.n, 2);
    assert_string_equal(r.name[0], "main");
    assert_string_equal(r.name[1], "inset");
    assert_true(r.worst == fmax(r.dev_pct[0], r.dev_pct[1]));
    print_message("seams of a perfect inset blend: main %.3f %%, inset %.3f %%\n", r.dev_pct[0],
                  r.dev_pct[1]);
    assert_true(r.dev_pct[1] > 0.0 && r.dev_pct[1] < 1.6);
    assert_int_equal(access(path, F_OK), 0);
    unlink(path);
    rmdir(dir);
    for (int c = 0; c < 3; c++)
        free(vm[c]);
    free(k);
    scene_free(&s);
}

/* fixtures/dome-2e6-inset.scene is `gen --inset 0,45,30`: the thesis'
 * patch of the forward display, latitudes 30 to 60. */
static void inset_fixture_is_its_gen_scene(void **state)
{
    (void)state;
    dome_gen_opts o;
    inset_opts(&o, 1024, 0, 45, 30);
    size_t len, flen;
    char *want = gen_text(&o, &len), *got;
    assert_int_equal(file_read_all("fixtures/dome-2e6-inset.scene", 1 << 20, &got, &flen), 0);
    assert_int_equal(flen, len);
    assert_memory_equal(got, want, len);
    free(want);
    free(got);
}

static void gen_refuses_bad_insets(void **state)
{
    (void)state;
    static const struct { double v[4]; int n; double band; const char *msg; } bad[] = {
        {{0, 100, 45, 0}, 3, 4, "--inset EL must be -90..90"},
        {{0, 30, 8, 0}, 3, 4, "--inset FOV must be above twice the inset band"},
        {{0, 30, 190, 0}, 3, 4, "at most 180"},
        {{0, 30, 45, 512}, 4, 4, "--inset N must be the raster, 1024, got 512"},
        {{0, 30, 45, 0}, 3, 0, "--inset-band must lie strictly between 0 and 90"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        dome_gen_opts o;
        inset_opts(&o, 1024, bad[i].v[0], bad[i].v[1], bad[i].v[2]);
        o.inset[3] = bad[i].v[3];
        o.inset_n = bad[i].n;
        o.inset_band = bad[i].band;
        db_error err = {0};
        assert_int_equal(dome_gen_validate(&o, &err), DB_ERR_INPUT);
        if (!strstr(err.msg, bad[i].msg))
            fail_msg("case %zu: '%s' lacks '%s'", i, err.msg, bad[i].msg);
    }
    dome_gen_opts o;
    inset_opts(&o, 1024, 0, 30, 45);
    o.inset[3] = 1024;
    o.inset_n = 4;
    assert_int_equal(dome_gen_validate(&o, NULL), DB_OK);
}

/* Four boundary rows about (32, 32): a channel's least loop. */
static const char square_rows[] =
    "boundary 0 40 32 44 32\nboundary 90 32 24 32 20\nboundary 180 24 32 20 32\n"
    "boundary 270 32 40 32 44\n";

/* The inset statement's place and fields; a projector channel whose band
 * has no geometry on the dome is refused at its channel line. */
static void inset_statement_is_checked(void **state)
{
    (void)state;
    static const char *const head = "domeblend-scene 1\nraster 64 64\n";
    const char *const rows = square_rows;
    char text[1024];
    scene s;
    dome_optics op;
    db_error e = {0};
    snprintf(text, sizeof text, "%sinset ring aim 0 30 fov 40 band 4\nchannel I\n"
             "projector fov 40 radius 30 aim 0 30\nband ring\n%s", head, rows);
    assert_int_equal(dome_optics_parse(text, strlen(text), &s, &op, &e), DB_OK);
    assert_true(op.inset.present);
    assert_true(op.inset.fov_deg == 40.0 && op.inset.band_deg == 4.0);
    scene_free(&s);
    snprintf(text, sizeof text, "%schannel I\nprojector fov 40 radius 30 aim 0 30\n%s", head,
             rows);
    assert_int_equal(dome_optics_parse(text, strlen(text), &s, &op, &e), DB_ERR_INPUT);
    assert_int_equal(e.line, 3);
    assert_string_equal(e.field, "projector band");
    snprintf(text, sizeof text, "%sinset ring aim 0 30 fov 40 band 20\nchannel I\n%s", head,
             rows);
    assert_int_equal(dome_optics_parse(text, strlen(text), &s, &op, &e), DB_ERR_INPUT);
    assert_string_equal(e.field, "inset band");
    snprintf(text, sizeof text, "%sinset ring aim 0 30 fov 40 band 4\nchannel I\n"
             "projector fov 40 radius 30 aim 0 30\nband ring\n%schannel seam-I\n%s", head,
             rows, rows);
    assert_int_equal(dome_optics_parse(text, strlen(text), &s, &op, &e), DB_ERR_INPUT);
    assert_non_null(strstr(e.msg, "seam picture"));
}

static void gen_command_parses_options_and_writes_atomically(void **state)
{
    (void)state;
    char path[] = "/tmp/test_dome_gen_XXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    close(fd);
    char *ok[] = {"gen", "--raster", "256", "--fov", "186", "--step", "30", "--offset", "0.01,0,0",
                  "--drift", "1,2,0.5", "--stale", "-o", path};
    assert_int_equal(cmd_gen(14, ok), CLI_EXIT_OK);
    scene s;
    dome_optics s_o;
    assert_int_equal(cli_load_scene(path, &s, &s_o), CLI_EXIT_OK);
    assert_int_equal(s.w, 256);
    assert_int_equal(s.ch[0].band[0].nrows, 12);
    assert_true(s_o.lens[0].pos[0] == 0.01 && s_o.lens[1].pos[0] == -0.01);
    assert_true(s_o.lens[0].drift[1] == 2.0);
    scene_free(&s);
    char *bad1[] = {"gen", "--offset", "0.1,0.2"};
    assert_int_equal(cmd_gen(3, bad1), CLI_EXIT_BAD_INPUT);
    char *bad2[] = {"gen", "--raster", "1"};
    assert_int_equal(cmd_gen(3, bad2), CLI_EXIT_BAD_INPUT);
    char *bad3[] = {"gen", "--frobnicate"};
    assert_int_equal(cmd_gen(2, bad3), CLI_EXIT_BAD_INPUT);
    char *bad4[] = {"gen", "--offset", "0.8,0.8,0", "-o", path};
    assert_int_equal(cmd_gen(5, bad4), CLI_EXIT_BAD_INPUT);
    /* The failed run left the earlier file whole. */
    assert_int_equal(cli_load_scene(path, &s, &s_o), CLI_EXIT_OK);
    scene_free(&s);
    char *bad5[] = {"gen", "--step"};
    assert_int_equal(cmd_gen(2, bad5), CLI_EXIT_BAD_INPUT);
    unlink(path);
}

static void fixture_is_the_default_gen_scene(void **state)
{
    (void)state;
    dome_gen_opts o;
    dome_gen_defaults(&o);
    size_t len, flen;
    char *want = gen_text(&o, &len), *got;
    assert_int_equal(file_read_all("fixtures/dome-2e6.scene", 1 << 20, &got, &flen), 0);
    assert_int_equal(flen, len);
    assert_memory_equal(got, want, len);
    free(want);
    free(got);
}

/* A projector field the model cannot use is refused where it is written,
 * with the range that works: fov 360 (the f-theta lens has none) is a
 * scene error of the projector's line, not a failure later. */
static void projector_fov_of_360_is_refused_with_the_range(void **state)
{
    (void)state;
    static const char *const head = "domeblend-scene 1\nraster 64 64\nchannel A\n";
    const char *const rows = square_rows;
    char text[1024];
    scene s;
    dome_optics op;
    db_error e = {0};
    snprintf(text, sizeof text, "%sprojector fov 360 radius 30 band 3 side +1\n%s", head, rows);
    assert_int_equal(dome_optics_parse(text, strlen(text), &s, &op, &e), DB_ERR_INPUT);
    assert_int_equal(e.line, 4);
    assert_string_equal(e.field, "projector fov");
    assert_string_equal(e.msg, "must be in [1, 360), got 360");
    snprintf(text, sizeof text, "%sprojector fov 359.9 radius 30 band 3 side +1\n%s", head, rows);
    if (dome_optics_parse(text, strlen(text), &s, &op, &e) != DB_OK)
        fail_msg("%ld: %s: %s", e.line, e.field, e.msg);
    dome_projector p;
    assert_int_equal(dome_projector_init(&p, &op.lens[0]), 0);
    scene_free(&s);
}

/* The 64 MiB limit of a scene is inclusive: exactly max bytes are read, a
 * byte more is refused (EFBIG); a scene of exactly 64 MiB loads. */
static void file_limit_is_inclusive(void **state)
{
    (void)state;
    char path[] = "/tmp/test_dome_limit_XXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    static char pad[4096];
    memset(pad, 'x', sizeof pad);
    assert_int_equal(write(fd, pad, sizeof pad), (ssize_t)sizeof pad);
    char *text;
    size_t len;
    assert_int_equal(file_read_all(path, sizeof pad, &text, &len), 0);
    assert_int_equal(len, sizeof pad);
    free(text);
    assert_int_equal(write(fd, "x", 1), 1);
    assert_int_equal(file_read_all(path, sizeof pad, &text, &len), -1);
    assert_int_equal(errno, EFBIG);
    /* A scene of exactly 64 MiB: the fixture, then comment lines. */
    char *scene_text;
    size_t n;
    assert_int_equal(file_read_all("fixtures/dome-2e6.scene", 1 << 20, &scene_text, &n), 0);
    assert_int_equal(ftruncate(fd, 0), 0);
    assert_int_equal(lseek(fd, 0, SEEK_SET), 0);
    assert_int_equal(write(fd, scene_text, n), (ssize_t)n);
    size_t total = (size_t)64 << 20, at = n;
    pad[0] = '#';
    pad[sizeof pad - 1] = '\n';
    while (at < total) {
        size_t k = total - at < sizeof pad ? total - at : sizeof pad;
        if (k < sizeof pad)
            memset(pad, '\n', k);
        assert_int_equal(write(fd, pad, k), (ssize_t)k);
        at += k;
    }
    close(fd);
    free(scene_text);
    scene s;
    dome_optics op;
    assert_int_equal(cli_load_scene(path, &s, &op), CLI_EXIT_OK);
    scene_free(&s);
    unlink(path);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(raster_to_dome_to_raster_round_trips),
        cmocka_unit_test(zenith_projector_maps_azimuth_to_raster_angle),
        cmocka_unit_test(centred_projector_puts_band_edges_on_closed_form_circles),
        cmocka_unit_test(reference_follows_latitude_on_known_radii),
        cmocka_unit_test(reference_equals_the_brute_force_on_every_report_dome),
        cmocka_unit_test(reference_equals_the_brute_force_on_odd_lenses),
        cmocka_unit_test(points_outside_the_field_are_reported),
        cmocka_unit_test(band_position_is_clamped_and_sided),
        cmocka_unit_test(error_counts_only_band_pixels),
        cmocka_unit_test(error_of_no_band_is_zero),
        cmocka_unit_test(perfect_blend_has_small_seam_deviation),
        cmocka_unit_test(perfect_smooth_blend_stays_under_half_a_percent),
        cmocka_unit_test(channel_zeroed_in_band_breaks_the_seam),
        cmocka_unit_test(black_level_is_a_seam_at_every_level),
        cmocka_unit_test(seam_needs_two_projector_channels),
        cmocka_unit_test(seam_figures_are_written),
        cmocka_unit_test(pattern_matches_across_the_seam),
        cmocka_unit_test(gen_scene_has_two_channels_of_36_rows),
        cmocka_unit_test(gen_indicators_lie_on_the_band_edges),
        cmocka_unit_test(stale_indicators_ignore_the_drift),
        cmocka_unit_test(gen_rejects_options_out_of_range),
        cmocka_unit_test(gen_command_parses_options_and_writes_atomically),
        cmocka_unit_test(fixture_is_the_default_gen_scene),
        cmocka_unit_test(gen_inset_adds_channel_I_and_a_hole_where_seen),
        cmocka_unit_test(gen_inset_across_the_equator_holes_both_hemispheres),
        cmocka_unit_test(reference_is_the_product_of_the_band_gains),
        cmocka_unit_test(inset_on_the_equator_is_within_a_level),
        cmocka_unit_test(reference_equals_the_brute_force_on_inset_domes),
        cmocka_unit_test(reference_measure_equals_reference_then_error),
        cmocka_unit_test(inset_seams_are_measured_per_band),
        cmocka_unit_test(gen_refuses_bad_insets),
        cmocka_unit_test(inset_fixture_is_its_gen_scene),
        cmocka_unit_test(inset_statement_is_checked),
        cmocka_unit_test(projector_fov_of_360_is_refused_with_the_range),
        cmocka_unit_test(file_limit_is_inclusive),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
