/* SPDX-License-Identifier: MIT */
/*
 * blend/bands.c — channels of several bands, and bands whose display side is
 * outside their loops (docs/algorithm.md section 11). Each band is planned
 * on its own, in the standard space about its own centre, as a position
 * plan (q = round(255 t), the linear ramp at kmax 255); a hole is planned
 * with its two loops in each other's place, so that its standard lines run
 * from the display side to the hole's centre, and its positions reversed
 * (t = 1 - t'). The channel's level is round(kmax * prod_b g_b), g_b =
 * ramp(t_b) / kmax, combined row by row from the bands' runs: where every
 * band is constant, the channel is one constant run; where several bands
 * ramp at a pixel, from their fine positions (fine_position).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "base/bigmem.h"
#include "blend/internal.h"

/* How a hole is planned (docs/algorithm.md section 11). */
#define HOLE_FLAGS (BLEND_PLAN_OCTANT_LAYOUT | BLEND_PLAN_NEAREST_EDGE)

/* A stretch of one band's raster row: pixels i0..i1, a constant position
 * or positions v[(i - i0) * step]. */
typedef struct {
    int32_t i0, i1;
    int is_const;
    uint8_t value;
    const uint8_t *v;
    int step;
} row_seg;

/* One band's position plan and how to read it by raster rows. */
typedef struct {
    blend_plan plan;
    uint8_t *raster;        /* the plan rasterised (plans with transposed
                             * regions only), else NULL */
    row_seg *seg;           /* the current row's stretches */
    size_t nseg, cap_seg;
    size_t at;              /* the stretch being merged */
    uint8_t *q;             /* the current row's positions, w of them */
    float *fine;            /* w x h: the band pixels' unquantised
                             * positions as planned (t'; a hole's
                             * reversed on reading) */
    const float *fine_row;  /* the current row's */
    int reversed;           /* a hole: t = 1 - t' */
} band_rows;

/* The position of a pixel to the channel's level: lvl[q] when it is the
 * only band not wholly displayed there (exactly blend_plan_build's level),
 * else the product of the gains, rounded half up. */
typedef struct {
    double f[256];          /* ramp(q / 255): 0..kmax */
    uint8_t lvl[256];       /* the same rounded (blend_ramp_level) */
    int kmax;
    const blend_ramp *ramp;
} level_map;

static uint8_t level_of(const level_map *m, const uint8_t *q, int nb)
{
    int other = -1, count = 0;
    for (int b = 0; b < nb; b++)
        if (q[b] != 255) {
            other = b;
            count++;
        }
    if (count == 0)
        return m->lvl[255];
    if (count == 1)
        return m->lvl[q[other]];
    double x = m->f[q[0]];
    for (int b = 1; b < nb; b++)
        x *= m->f[q[b]] / m->kmax;
    double k = floor(x + 0.5);
    return (uint8_t)(k < 0.0 ? 0.0 : k > m->kmax ? m->kmax : k);
}

/* Band r's position at pixel i of the current row, 255 t: as its planner
 * computed it before the 8-bit rounding (blend_plan_build_fine), kept
 * within half a step of q[i] (where the running maximum of section 8 moved
 * q, the position q stands for). */
static double fine_position(const band_rows *r, int32_t i)
{
    double q = r->q[i], f = r->fine_row[i];
    if (isnan(f))
        return q;   /* not a pixel the planner evaluated */
    double c = 255.0 * (r->reversed ? 1.0 - f : f);
    return c < q - 0.5 ? q - 0.5 : c > q + 0.5 ? q + 0.5 : c;
}

/* level_of at pixel i of the row, where two or more bands are not wholly
 * displayed: the product of the bands' gains at their fine positions
 * (fine_position), rounded once. */
static uint8_t level_at(const level_map *m, const band_rows *br, int nb, int32_t i)
{
    uint8_t q[BLEND_MAX_BANDS];
    int partial = 0;
    for (int b = 0; b < nb; b++) {
        q[b] = br[b].q[i];
        partial += q[b] != 255;
    }
    if (partial < 2)
        return level_of(m, q, nb);
    double x = m->kmax;
    for (int b = 0; b < nb; b++) {
        if (q[b] == 255 || q[b] == 0) {
            x *= m->f[q[b]] / m->kmax;
            continue;
        }
        double t = fine_position(&br[b], i) / 255.0;
        x *= blend_ramp_eval(m->ramp, m->kmax, t) / m->kmax;
    }
    double k = floor(x + 0.5);
    return (uint8_t)(k < 0.0 ? 0.0 : k > m->kmax ? m->kmax : k);
}

/* The band as blend_plan_build takes it: a hole's loops exchanged (the
 * masked loop then is the planner's inner one, round the origin), the
 * origin at the smaller loop's centroid when the band has no centre. */
static blend_channel band_as_channel(const blend_channel *b, int positions)
{
    blend_channel c = *b;
    if (b->outside) {
        c.inner = b->outer;
        c.outer = b->inner;
    }
    if (b->center_auto && b->n >= 3 && b->inner && b->outer) {
        double ai = fabs(blend_loop_area2(b->inner, b->n));
        double ao = fabs(blend_loop_area2(b->outer, b->n));
        blend_pt g = blend_loop_centroid(ai <= ao ? b->inner : b->outer, b->n);
        c.cx = g.x;
        c.cy = g.y;
    }
    if (positions) {
        c.ramp = BLEND_RAMP_DEFAULT;
        c.kmax = 255;
    }
    c.outside = 0;
    c.center_auto = 0;
    return c;
}

/* Every level of p through map[] (a hole's reversal, the ramp). */
static void plan_map(blend_plan *p, const uint8_t map[256])
{
    for (size_t k = 0; k < p->nruns; k++)
        if (p->runs[k].kind == BLEND_RUN_CONST)
            p->runs[k].value = map[p->runs[k].value];
    for (size_t k = 0; k < p->nvals; k++)
        p->vals[k] = map[p->vals[k]];
}

static void reverse_positions(blend_plan *p)
{
    uint8_t rev[256];
    for (int q = 0; q < 256; q++)
        rev[q] = (uint8_t)(255 - q);
    plan_map(p, rev);
}

/* Is the loop star-shaped about o, as its standard lines need (each line
 * from the raster edge toward o crosses it once)? Its points' angles about
 * o must turn one way, by less than a half turn each, once round in all.
 * 0 when they do; else the first row k whose edge k..k+1 turns back. */
static int star_fault(const blend_pt *p, int n, blend_pt o, int *row)
{
    double total = 0.0, sense = 0.0;
    for (int k = 0; k < n; k++) {
        blend_pt a = p[k], b = p[blend_next(k, n)];
        double d = atan2((a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x),
                         (a.x - o.x) * (b.x - o.x) + (a.y - o.y) * (b.y - o.y));
        if (d == 0.0)
            continue;
        if (sense == 0.0)
            sense = d > 0.0 ? 1.0 : -1.0;
        if (d * sense < 0.0) {
            *row = k;
            return 1;
        }
        total += d;
    }
    *row = n - 1;
    return fabs(fabs(total) - 2.0 * 3.14159265358979323846) > 1e-6;
}

/* Both loops of c star-shaped about the origin plan p used (a band of the
 * new kinds; the thesis' single band keeps its own rules): DB_OK, or
 * DB_ERR_INPUT with be, p then emptied. */
static db_status star_check(const blend_channel *c, blend_plan *p, db_error *be)
{
    blend_pt o = {p->cx, p->cy};
    const blend_pt *loop[2] = {c->inner, c->outer};
    for (int l = 0; l < 2; l++) {
        int row;
        if (!star_fault(loop[l], c->n, o, &row))
            continue;
        blend_plan_free(p);
        return db_fail(be, DB_ERR_INPUT, 0, "boundary",
                       "the loop is not star-shaped about the band's centre (%.1f, %.1f): "
                       "a line from the centre crosses it more than once (rows %d and %d); "
                       "split it into bands that are",
                       o.x, o.y, row + 1, blend_next(row, c->n) + 1);
    }
    return DB_OK;
}

static db_status band_fail(db_error *err, int b, const db_error *be)
{
    return db_fail(err, be->status, 0, "", "band %d: %s%s%s", b + 1, be->field,
                   be->field[0] ? ": " : "", be->msg);
}

/* ---- one row of a band */

static int seg_push(band_rows *r, row_seg s)
{
    if (s.i1 < s.i0)
        return 0;
    if (blend_grow((void **)&r->seg, &r->cap_seg, r->nseg + 1, sizeof *r->seg) < 0)
        return -1;
    r->seg[r->nseg++] = s;
    return 0;
}

/* The stretches of a rasterised row: runs of 0 or 255 constant, the rest
 * positions in place. */
static int row_from_raster(band_rows *r, const uint8_t *row, int32_t w)
{
    for (int32_t i = 0; i < w;) {
        int32_t e = i + 1;
        if (row[i] == 0 || row[i] == 255) {
            while (e < w && row[e] == row[i])
                e++;
            if (seg_push(r, (row_seg){i, e - 1, 1, row[i], NULL, 0}) < 0)
                return -1;
        } else {
            while (e < w && row[e] != 0 && row[e] != 255)
                e++;
            if (seg_push(r, (row_seg){i, e - 1, 0, 0, row + i, 1}) < 0)
                return -1;
        }
        i = e;
    }
    return 0;
}

/* The stretches of raster row j from the plan's row regions: the left
 * regions' runs in order, the mirrored ones' runs reversed. */
static int row_from_plan(band_rows *r, int32_t j)
{
    const blend_plan *p = &r->plan;
    for (int pass = 0; pass < 2; pass++)
        for (int k = 0; k < p->nregions; k++) {
            const blend_region *g = &p->region[k];
            if ((g->sx > 0) != (pass == 0))
                continue;
            int32_t ys = g->sy * (j - g->oy);
            if (ys < 0 || ys >= g->nlines)
                continue;
            size_t a = p->line_start[g->line0 + (size_t)ys];
            size_t b = p->line_start[g->line0 + (size_t)ys + 1];
            for (size_t n = 0; n < b - a; n++) {
                const blend_run *u = &p->runs[g->sx > 0 ? a + n : b - 1 - n];
                int32_t i0 = g->ox + g->sx * (g->sx > 0 ? u->x0 : u->x1);
                int32_t i1 = g->ox + g->sx * (g->sx > 0 ? u->x1 : u->x0);
                row_seg s = {i0, i1, u->kind == BLEND_RUN_CONST, u->value, NULL, g->sx};
                if (!s.is_const)
                    s.v = p->vals + u->vals + (g->sx > 0 ? 0 : (size_t)(u->x1 - u->x0));
                if (seg_push(r, s) < 0)
                    return -1;
            }
        }
    return 0;
}

static int band_row(band_rows *r, int32_t j)
{
    r->nseg = 0;
    r->at = 0;
    const blend_plan *p = &r->plan;
    r->fine_row = r->fine + (size_t)j * (size_t)p->w;
    int rc = r->raster ? row_from_raster(r, r->raster + (size_t)j * (size_t)p->w, p->w)
                       : row_from_plan(r, j);
    for (size_t k = 0; rc == 0 && k < r->nseg; k++) {
        const row_seg *s = &r->seg[k];
        for (int32_t i = s->i0; i <= s->i1; i++)
            r->q[i] = s->is_const ? s->value : s->v[(ptrdiff_t)(i - s->i0) * s->step];
    }
    return rc;
}

/* ---- the combined plan */

/* Appends u to the row that begins at run row_first, extending the last
 * run when u continues it (the same level, or ramp levels stored right
 * after its own). */
static int push_run(blend_plan *p, size_t row_first, blend_run u)
{
    blend_run *l = p->nruns > row_first ? &p->runs[p->nruns - 1] : NULL;
    if (l && l->x1 + 1 == u.x0 && l->kind == u.kind &&
        (u.kind == BLEND_RUN_CONST ? l->value == u.value
                                   : l->vals + (size_t)(l->x1 - l->x0 + 1) == u.vals)) {
        l->x1 = u.x1;
        return 0;
    }
    if (blend_grow((void **)&p->runs, &p->cap_runs, p->nruns + 1, sizeof *p->runs) < 0)
        return -1;
    p->runs[p->nruns++] = u;
    return 0;
}

/* One row of the channel from its bands' rows (the runs from row_first
 * on): where every band is constant, or one is constant on its masked
 * side, a constant run; elsewhere the levels pixel by pixel. */
static int combine_row(blend_plan *p, band_rows *br, int nb, const level_map *m,
                       size_t row_first)
{
    for (int32_t x = 0; x < p->w;) {
        int32_t e = p->w;
        int all_const = 1, masked = 0;
        uint8_t q[BLEND_MAX_BANDS];
        for (int b = 0; b < nb; b++) {
            band_rows *r = &br[b];
            while (r->at < r->nseg && r->seg[r->at].i1 < x)
                r->at++;
            const row_seg *s = &r->seg[r->at];
            e = s->i1 + 1 < e ? s->i1 + 1 : e;
            all_const &= s->is_const;
            masked |= s->is_const && m->f[s->value] == 0.0;
            q[b] = s->value;
        }
        if (all_const || masked) {
            uint8_t k = masked ? 0 : level_of(m, q, nb);
            if (push_run(p, row_first, (blend_run){x, e - 1, BLEND_RUN_CONST, k, 0}) < 0)
                return -1;
        } else {
            size_t len = (size_t)(e - x);
            if (blend_grow((void **)&p->vals, &p->cap_vals, p->nvals + len, 1) < 0)
                return -1;
            for (int32_t i = x; i < e; i++)
                p->vals[p->nvals + (size_t)(i - x)] = level_at(m, br, nb, i);
            blend_run u = {x, e - 1, BLEND_RUN_RAMP, 0, p->nvals};
            p->nvals += len;
            if (push_run(p, row_first, u) < 0)
                return -1;
        }
        x = e;
    }
    return 0;
}

static void stats_add(blend_stats *s, const blend_stats *b)
{
    s->eval_px += b->eval_px;
    s->xmid_lines += b->xmid_lines;
    s->missed_regions += b->missed_regions;
    s->loops_swapped += b->loops_swapped;
    s->origin_moved += b->origin_moved;
}

static int has_transposed(const blend_plan *p)
{
    for (int k = 0; k < p->nregions; k++)
        if (p->region[k].transposed)
            return 1;
    return 0;
}

static void bands_free(band_rows *br, int nb)
{
    for (int b = 0; b < nb; b++) {
        blend_plan_free(&br[b].plan);
        free(br[b].raster);
        free(br[b].fine);
        free(br[b].seg);
        free(br[b].q);
    }
}

static db_status combine(const blend_channel *band, int nb, band_rows *br, blend_plan *p,
                         db_error *err)
{
    const blend_channel *c0 = &band[0];
    level_map m = {.kmax = c0->kmax, .ramp = &c0->ramp};
    for (int q = 0; q < 256; q++) {
        m.f[q] = blend_ramp_eval(&c0->ramp, c0->kmax, q / 255.0);
        m.lvl[q] = blend_ramp_level(&c0->ramp, c0->kmax, q / 255.0);
    }
    p->w = c0->w;
    p->h = c0->h;
    p->kmax = c0->kmax;
    p->cx = br[0].plan.cx;
    p->cy = br[0].plan.cy;
    p->nregions = 1;
    p->region[0] = (blend_region){.sx = 1, .sy = 1, .transposed = 0, .quadrant = 1,
                                  .ox = 0, .oy = 0, .nlines = c0->h, .width = c0->w,
                                  .line0 = 0};
    p->nlines = (size_t)c0->h;
    memset(&p->stats, 0, sizeof p->stats);
    if (blend_grow((void **)&p->line_start, &p->cap_lines, p->nlines + 1, sizeof(size_t)) < 0)
        return db_fail(err, DB_ERR_NOMEM, 0, "plan", "out of memory");
    for (int b = 0; b < nb; b++) {
        stats_add(&p->stats, &br[b].plan.stats);
        br[b].q = malloc((size_t)c0->w);
        if (!br[b].q)
            return db_fail(err, DB_ERR_NOMEM, 0, "plan", "out of memory");
        if (has_transposed(&br[b].plan)) {
            size_t npx = (size_t)c0->w * (size_t)c0->h;
            br[b].raster = db_malloc_big(npx);
            if (!br[b].raster)
                return db_fail(err, DB_ERR_NOMEM, 0, "plan", "out of memory");
            blend_plan_rasterize(&br[b].plan, br[b].raster);
        }
    }
    for (int32_t j = 0; j < c0->h; j++) {
        p->line_start[j] = p->nruns;
        for (int b = 0; b < nb; b++)
            if (band_row(&br[b], j) < 0)
                return db_fail(err, DB_ERR_NOMEM, 0, "plan", "out of memory");
        if (combine_row(p, br, nb, &m, p->nruns) < 0)
            return db_fail(err, DB_ERR_NOMEM, 0, "plan", "out of memory");
        p->stats.lines++;
        if (p->nruns - p->line_start[j] == 1 && p->runs[p->nruns - 1].kind == BLEND_RUN_CONST)
            p->runs[p->nruns - 1].value ? p->stats.lines_display++ : p->stats.lines_masked++;
    }
    p->line_start[c0->h] = p->nruns;
    p->stats.runs = p->nruns;
    return DB_OK;
}

static int shared_ok(const blend_channel *a, const blend_channel *b)
{
    return a->w == b->w && a->h == b->h && a->kmax == b->kmax && a->method == b->method &&
           memcmp(&a->ramp, &b->ramp, sizeof a->ramp) == 0;
}

db_status blend_plan_bands(const blend_channel *band, int nb, blend_plan *p, db_error *err)
{
    if (!band || !p || nb < 1 || nb > BLEND_MAX_BANDS)
        return db_fail(err, DB_ERR_INPUT, 0, "band", "a channel has 1..%d bands",
                       BLEND_MAX_BANDS);
    for (int b = 1; b < nb; b++)
        if (!shared_ok(&band[0], &band[b])) {
            blend_plan_free(p);
            return db_fail(err, DB_ERR_INPUT, 0, "band",
                           "the bands of a channel share raster, kmax, ramp and method");
        }
    db_error be;
    db_status st;
    if (nb == 1) {
        /* One band keeps its own regions: the thesis' plan, a hole's
         * positions reversed and then through the ramp. */
        blend_channel c = band_as_channel(&band[0], band[0].outside);
        st = blend_plan_build_flags(&c, p, &be, BLEND_BAND_WIDEST,
                                    band[0].outside ? HOLE_FLAGS : 0);
        if (st == DB_OK && (band[0].outside || band[0].center_auto))
            st = star_check(&c, p, &be);
        if (st != DB_OK)
            return band[0].outside || band[0].center_auto ? band_fail(err, 0, &be)
                                                          : db_fail(err, st, 0, be.field,
                                                                    "%s", be.msg);
        p->stats.bands = 1;
        if (band[0].outside) {
            uint8_t map[256];
            for (int q = 0; q < 256; q++)
                map[q] = blend_ramp_level(&band[0].ramp, band[0].kmax, (255 - q) / 255.0);
            plan_map(p, map);
        }
        blend_plan_assert(p);
        return DB_OK;
    }
    band_rows br[BLEND_MAX_BANDS];
    memset(br, 0, sizeof br);
    size_t npx = (size_t)band[0].w * (size_t)band[0].h;
    for (int b = 0; b < nb; b++) {
        blend_channel c = band_as_channel(&band[b], 1);
        blend_plan_init(&br[b].plan);
        br[b].fine = db_malloc_big(npx * sizeof *br[b].fine);
        if (!br[b].fine) {
            bands_free(br, nb);
            blend_plan_free(p);
            return db_fail(err, DB_ERR_NOMEM, 0, "plan", "out of memory");
        }
        for (size_t k = 0; k < npx; k++)
            br[b].fine[k] = NAN;
        br[b].reversed = band[b].outside;
        st = blend_plan_build_fine(&c, &br[b].plan, &be, BLEND_BAND_WIDEST,
                                   band[b].outside ? HOLE_FLAGS : 0, br[b].fine);
        if (st == DB_OK)
            st = star_check(&c, &br[b].plan, &be);
        if (st != DB_OK) {
            bands_free(br, nb);
            blend_plan_free(p);
            return band_fail(err, b, &be);
        }
        if (band[b].outside)
            reverse_positions(&br[b].plan);
    }
    p->nruns = p->nvals = 0;
    st = combine(band, nb, br, p, err);
    bands_free(br, nb);
    if (st != DB_OK) {
        blend_plan_free(p);
        return st;
    }
    p->stats.bands = (uint64_t)nb;
    blend_plan_assert(p);
    return DB_OK;
}
