/* SPDX-License-Identifier: MIT */
/*
 * blend/plan.c — the per-line algorithm (thesis "Raster Line and Blending
 * Region Relationship" to "Raster Line Filling") and the plan it builds:
 * per region, per standard line (bottom to top), X_O and X_I from the local
 * circles, the case 1/2/3 knots, then runs of CONST 0, RAMP, CONST Kmax.
 * docs/algorithm.md walks through every decision taken here.
 */
#include <assert.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "blend/internal.h"

#define COORD_LIMIT 1e7     /* |coordinate| bound: squares stay exact-ish */
#define MAX_KNOTS   8       /* X_mid knots kept per line (cases 2/3) */
#define MAX_SEGS    (2 * MAX_KNOTS) /* separating segments examined */

/* Both loops against one vertical x (thesis eq. (1) at x = Xmax): where
 * each crosses it lowest, on its local circle. */
typedef struct {
    double x;
    int has_o, has_i;
    double yo, yi;
    int ko, ki;             /* the edges crossed */
    blend_circle co, ci;
} probe;

/* One region being planned, everything in its standard space. */
typedef struct {
    const blend_region *g;
    const blend_pt *out, *in;
    int n;
    blend_sweep so, si;
    double reach;           /* crossings at x <= reach belong to this arc */
    double xr;              /* the line's right end (x = width) */
    double xcol;            /* the last pixel column's centre (Xmax + 0.5) */
    double cxs;             /* the channel centre's x */
    double ymin;            /* lines with Yj <= ymin are wholly masked */
    double ycirc;           /* the Ymin circle's lowest point on this side */
    double ylow;            /* lowest outer point within reach */
    probe col;              /* at x = xcol: col.yo is the thesis' Ymin */
    probe low;              /* at the inner loop's lowest point (<= xcol) */
    int has_dip;            /* an inner arc dips below the inner polygon: */
    int dip_k;              /* its edge and local circle */
    blend_circle dip_c;
    const int *ko_prof;     /* per column: the outer boundary's lowest edge */
    const int *ki_prof;     /* ... and the inner's (blend_loop_profile) */
    double orient_o, orient_i;  /* +-1: the loops' turning sense here */
    int nearest;                /* BLEND_PLAN_NEAREST_EDGE (normal only): */
    blend_nearest no, ni;       /* the loops' edges nearest each pixel */
    int has_mid;                /* and the band's middle loop (ch->mid) */
    blend_nearest nm;
    float *fine;                /* w x h unquantised positions, or NULL */
    int32_t w;                  /* the raster's width (fine's rows) */
    int ko_last, ki_last;   /* edges whose local circle is cached: */
    blend_circle co_last, ci_last;  /* consecutive lines share an arc */
} region_ctx;

/* A boundary crossed on a line: its local circle, the arc's first point
 * and the normal into the loop there (for the normal method's signed
 * distances: positive inside the loop). */
typedef struct {
    int ok;
    blend_circle c;
    blend_pt at, nrm;
} bound;

enum { LINE_MASKED, LINE_DISPLAY, LINE_BAND };

typedef struct {
    int kind;
    double xo, xi;          /* X_O, X_I */
    int nk;                 /* knots strictly inside, sorted by x */
    double kx[MAX_KNOTS], kt[MAX_KNOTS];
    bound bo, bi;
    int to_end;             /* evaluate to the line's end */
    const region_ctx *region;   /* normal, outer-but-not-inner: the
                                 * per-column circles of this region */
} line_eval;

/* ---- input checks */

static int coord_ok(double v)
{
    return isfinite(v) && fabs(v) <= COORD_LIMIT;
}

static int loop_check(const blend_pt *p, int n, const char *field,
                      db_error *err)
{
    int b = -1, c = -1;
    for (int k = 0; k < n; k++) {
        if (!coord_ok(p[k].x) || !coord_ok(p[k].y))
            return blend_fail(err, field, "boundary point not finite or beyond 1e7");
        if (b < 0 && (p[k].x != p[0].x || p[k].y != p[0].y))
            b = k;
        else if (b >= 0 && c < 0 && (p[k].x != p[0].x || p[k].y != p[0].y) &&
                 (p[k].x != p[b].x || p[k].y != p[b].y))
            c = k;
    }
    if (c < 0)
        return blend_fail(err, field, "loop collapses: fewer than 3 distinct points");
    if (blend_loop_area2(p, n) == 0.0)
        return blend_fail(err, field, "loop encloses no area");
    return 0;
}

static int channel_check(const blend_channel *ch, db_error *err)
{
    if (ch->w < 2 || ch->w > BLEND_MAX_DIM || ch->h < 2 || ch->h > BLEND_MAX_DIM)
        return blend_fail(err, "raster", "raster must be 2..16384 each way");
    if (ch->kmax < 1 || ch->kmax > 255)
        return blend_fail(err, "kmax", "kmax must be 1..255");
    if (ch->n < 4 || ch->n > (1 << 20) || !ch->inner || !ch->outer)
        return blend_fail(err, "boundary", "a channel needs 4 or more boundary points");
    if (!coord_ok(ch->cx) || !coord_ok(ch->cy))
        return blend_fail(err, "center", "centre not finite or beyond 1e7");
    if (ch->method != BLEND_QUADRANT && ch->method != BLEND_OCTANT &&
        ch->method != BLEND_NORMAL)
        return blend_fail(err, "method", "unknown method");
    if (blend_ramp_check(&ch->ramp, ch->kmax, err) < 0)
        return -1;
    if (loop_check(ch->inner, ch->n, "inner", err) < 0 ||
        loop_check(ch->outer, ch->n, "outer", err) < 0)
        return -1;
    return 0;
}

/* ---- buffers */

void blend_plan_assert(const blend_plan *p)
{
#ifndef NDEBUG
    for (int k = 0; k < p->nregions; k++) {
        const blend_region *g = &p->region[k];
        for (int32_t ys = 0; ys < g->nlines; ys++) {
            size_t L = g->line0 + (size_t)ys;
            assert(L < p->nlines);
            size_t r0 = p->line_start[L], r1 = p->line_start[L + 1];
            assert(r0 <= r1 && r1 <= p->nruns);
            int32_t end = blend_region_line_end(g, p->layout, p->w, p->h, p->cx, p->cy, ys);
            int32_t next = 0;
            for (size_t i = r0; i < r1; i++) {
                const blend_run *r = &p->runs[i];
                assert(r->x0 == next && r->x0 <= r->x1);
                if (r->kind == BLEND_RUN_CONST) {
                    assert(r->value <= p->kmax);
                } else {
                    size_t n = (size_t)(r->x1 - r->x0) + 1;
                    assert(r->kind == BLEND_RUN_RAMP && r->vals + n <= p->nvals);
                    for (size_t v = 0; v < n; v++)
                        assert(p->vals[r->vals + v] <= p->kmax);
                }
                next = r->x1 + 1;
            }
            assert(next == end && end <= g->width);
        }
    }
#else
    (void)p;
#endif
}

void blend_plan_init(blend_plan *p)
{
    memset(p, 0, sizeof *p);
}

void blend_plan_free(blend_plan *p)
{
    free(p->line_start);
    free(p->runs);
    free(p->vals);
    blend_plan_init(p);
}

/* ---- levels */

/* The position t is quantised to 8 bits, q = round(255 t), before the
 * ramp: level = lut[q], lut[q] = blend_ramp_level(ramp, kmax, q / 255).
 * Video memory of the 2E6 holds palette indices, and this makes a plan
 * with any ramp equal, pixel for pixel, to the linear plan (which stores q
 * itself) read through a ramp palette (driver "gain in palette"). It costs
 * one rounding and one load per band pixel, whatever the ramp. */
typedef struct {
    uint8_t lut[256];
    int identity;           /* lut[q] = q (the linear ramp at kmax 255) */
    blend_band_kernels k;   /* the band loops (blend/band.c) */
} level_table;

static void level_table_init(level_table *lt, const blend_ramp *r, int kmax, int width)
{
    lt->identity = 1;
    for (int q = 0; q < 256; q++) {
        lt->lut[q] = blend_ramp_level(r, kmax, q / 255.0);
        lt->identity &= lt->lut[q] == q;
    }
    lt->k = blend_band_pick(width);
}

/* ---- one region */

static void probe_at(probe *pr, const blend_pt *out, const blend_pt *in,
                     int n, double x)
{
    int k;
    double y;
    pr->x = x;
    pr->has_o = blend_loop_bottom(out, n, x, &k, &y);
    if (pr->has_o)
        pr->yo = blend_edge_cross(out, n, k, 1, x, y, &pr->co);
    pr->ko = k;
    pr->has_i = blend_loop_bottom(in, n, x, &k, &y);
    if (pr->has_i)
        pr->yi = blend_edge_cross(in, n, k, 1, x, y, &pr->ci);
    pr->ki = k;
}

/* The lowest point of the Ymin circle (the outer arc crossing the last
 * column) that this region's lines can reach: its bottom Y_C - r when the
 * bottom lies on this side of the last column and on the arc itself, else
 * its crossing with the last column. The bottom lies on this side when the
 * quadrant origin is off the loop's centre (a tilted or offset projector:
 * the split column is not the loop's lowest); the lines down to it cross
 * the circle, so none of them may be skipped as masked. */
static double circle_bottom(const probe *pr, const blend_pt *out, int n)
{
    if (!pr->has_o)
        return INFINITY;
    const blend_circle *c = &pr->co;
    blend_pt a = out[pr->ko], b = out[(pr->ko + 1) % n];
    if (c->is_line || !(c->xc < pr->x) || c->xc < fmax(0.0, fmin(a.x, b.x)) ||
        c->xc > fmax(a.x, b.x))
        return pr->yo;
    return fmin(pr->yo, c->yc - c->r);
}

/* Columns beyond a loop's ends take its end column's edge: where the
 * band turns a corner its boundary is continued straight, so the columns
 * just past a loop's end blend like their neighbours. A loop that misses
 * every column gives each the edge at its lowest point within reach. */
static void profile_extend(int *k, int32_t w, const blend_pt *p, int n,
                           double reach)
{
    int32_t f = 0, l = w - 1;
    while (f < w && k[f] < 0)
        f++;
    if (f == w) {
        double xl, y;
        int kl;
        blend_loop_low(p, n, reach, &xl);
        if (blend_loop_bottom(p, n, xl, &kl, &y))
            for (int32_t xs = 0; xs < w; xs++)
                k[xs] = kl;
        return;
    }
    while (k[l] < 0)
        l--;
    for (int32_t xs = 0; xs < f; xs++)
        k[xs] = k[f];
    for (int32_t xs = l + 1; xs < w; xs++)
        k[xs] = k[l];
}

static void region_prepare(region_ctx *r, const blend_region *g,
                           const blend_channel *ch, blend_pt *out,
                           blend_pt *in, blend_edge *eb, int *ab,
                           double *prof, int *kprof)
{
    int n = ch->n;
    for (int j = 0; j < n; j++) {
        out[j] = blend_to_standard(g, ch->w, ch->h, ch->outer[j]);
        in[j] = blend_to_standard(g, ch->w, ch->h, ch->inner[j]);
    }
    r->g = g;
    r->out = out;
    r->in = in;
    r->n = n;
    blend_sweep_init(&r->so, out, n, eb, ab);
    blend_sweep_init(&r->si, in, n, eb + n, ab + n);
    r->cxs = blend_to_standard(g, ch->w, ch->h, (blend_pt){ch->cx, ch->cy}).x;
    r->xr = g->width;
    r->reach = fmax(r->xr, r->cxs);
    r->xcol = g->width - 0.5;
    /* Thesis "First Raster Line Evaluation", eq. (1): the outer boundary
     * against the vertical through the last column, on the local circle of
     * the lowest edge crossing it (docs: which three points). */
    probe_at(&r->col, out, in, n, r->xcol);
    /* Ymin only skips work, so it must never hide a crossed line: below
     * the lowest outer point within reach no line can cross. */
    r->ylow = blend_loop_low(out, n, r->reach, NULL);
    r->ycirc = circle_bottom(&r->col, out, n);
    r->ymin = fmin(r->ycirc, r->ylow);
    /* Where the band is lowest: the inner loop's lowest point, at most
     * the last column (lines that cross only the outer boundary). */
    double xl, xd, yd, yl = blend_loop_low(in, n, r->reach, &xl);
    /* The band is lowest where the inner boundary is, on its arcs: an arc
     * can dip below the polygon's lowest point (docs/algorithm.md section
     * 5, "below the inner polygon"). */
    r->has_dip = blend_loop_dip(in, n, r->reach, yl, &r->dip_k, &r->dip_c, &xd, &yd);
    if (r->has_dip)
        xl = xd;
    if (xl < r->xcol)
        probe_at(&r->low, out, in, n, xl);
    else
        r->low = r->col;
    /* Per column, the lowest edge of each loop (the normal method's
     * circles on those lines), continued past the loops' ends; the other
     * methods do not use them. */
    r->ko_prof = r->ki_prof = NULL;
    if (ch->method == BLEND_NORMAL) {
        blend_loop_profile(out, n, g->width, prof, kprof);
        blend_loop_profile(in, n, g->width, prof, kprof + g->width);
        profile_extend(kprof, g->width, out, n, r->reach);
        profile_extend(kprof + g->width, g->width, in, n, r->reach);
        r->ko_prof = kprof;
        r->ki_prof = kprof + g->width;
    }
    r->orient_o = blend_loop_area2(out, n) > 0.0 ? 1.0 : -1.0;
    r->orient_i = blend_loop_area2(in, n) > 0.0 ? 1.0 : -1.0;
    r->ko_last = r->ki_last = -1;
    r->nearest = 0;
    r->has_mid = 0;
}

/* A region the band misses (docs/stability.md, "a band that misses a quadrant"):
 * LINE_MASKED or LINE_DISPLAY for all of it, or LINE_BAND: plan per line. */
static int region_missed(const region_ctx *r)
{
    double w = r->g->width, h = r->g->nlines;
    if (blend_loop_touches_box(r->out, r->n, w, h) || blend_loop_touches_box(r->in, r->n, w, h))
        return LINE_BAND;
    blend_pt mid = {w / 2.0, h / 2.0};
    if (!blend_point_in_loop(r->out, r->n, mid))
        return LINE_MASKED;
    if (blend_point_in_loop(r->in, r->n, mid))
        return LINE_DISPLAY;
    return LINE_BAND;       /* the whole region lies inside the band */
}

/* b = circle c of edge k of loop p; the normal into the loop is the
 * edge's left normal for a counter-clockwise loop (orient +1). Taken from
 * the edge, not the crossing: at a tangent crossing the walk direction
 * says nothing about which side is inside. */
static void set_bound(bound *b, const blend_circle *c, const blend_pt *p,
                      int n, int k, double orient)
{
    blend_pt a = p[k], e = p[blend_next(k, n)];
    b->ok = 1;
    b->c = *c;
    b->at = a;
    b->nrm = (blend_pt){-(e.y - a.y) * orient, (e.x - a.x) * orient};
}

/* Cases 2 and 3 (thesis "Crossing Blending Regions", Figure 15B): the
 * separating segments O*_m I*_m between the outer edge ko and the inner
 * edge ki; each one the line crosses adds a knot (X_mid, K_mid / Kmax). */
static void line_knots(const region_ctx *r, int ko, int ki, double yj,
                       line_eval *le)
{
    int n = r->n, df = ki - ko < 0 ? ki - ko + n : ki - ko, first, cnt;
    if (df == 0)
        return;             /* case 1: one blending element */
    if (df <= n - df) { first = ko + 1; cnt = df; }
    else { first = ki + 1; cnt = n - df; }
    if (cnt > MAX_SEGS)
        cnt = MAX_SEGS;
    double span = le->xi - le->xo;
    for (int c = 0; c < cnt && le->nk < MAX_KNOTS; c++) {
        int m = first + c < n ? first + c : first + c - n;  /* < 2n */
        double xm;
        if (!blend_xmid(r->out[m], r->in[m], yj, &xm))
            continue;
        if (!(xm > le->xo && xm < le->xi))
            continue;       /* at or past an end: adds nothing */
        /* K_mid = Kmax (X_mid - X_O) / (X_I - X_O) (thesis). */
        int at = le->nk++;
        while (at > 0 && le->kx[at - 1] > xm) {
            le->kx[at] = le->kx[at - 1];
            le->kt[at] = le->kt[at - 1];
            at--;
        }
        le->kx[at] = xm;
        le->kt[at] = (xm - le->xo) / span;
    }
}

/* Normal, on a line below the inner polygon: evaluated to the line's end,
 * each pixel with the circles of its own column's lowest edges (the
 * profile of region_prepare). */
static void line_by_columns(const region_ctx *r, blend_method m, line_eval *le)
{
    if (m == BLEND_NORMAL && r->ki_prof[0] >= 0 && r->ko_prof[0] >= 0) {
        le->region = r;
        le->to_end = 1;
    }
}

/* A line that crosses the outer boundary but not the inner one: the band
 * runs along it, by its lowest point (docs: "outer but not inner").
 * Quadrant and octant: the ramp goes from X_O through t* on the vertical
 * x_p where the band is lowest (the inner loop's lowest point, or the last
 * column), t* the line's place between the boundaries there; as the lines
 * reach the inner boundary, x_p is where they first cross it, so the ramp
 * runs on into the crossed lines without a step. Normal: evaluated to the
 * line's end with, per pixel, the circles of the loops' lowest edges on
 * its own column (the outer crossing X_O may lie far away on another
 * side). */
static void line_virtual_inner(const region_ctx *r, double yj, blend_method m,
                               line_eval *le)
{
    double xo = le->xo;
    const probe *pr = &r->low;
    if (!(pr->x > xo))
        pr = &r->col;   /* the line enters the band right of the low point */
    if (pr->has_o && pr->has_i && pr->yi > pr->yo) {
        double ts = (yj - pr->yo) / (pr->yi - pr->yo);
        ts = ts < 1e-6 ? 1e-6 : ts > 1.0 ? 1.0 : ts;
        le->xi = pr->x > xo ? xo + (pr->x - xo) / ts : xo;
    } else {
        le->xi = 2.0 * r->cxs - xo;     /* symmetric about the centre */
    }
    if (!(le->xi >= xo))
        le->xi = xo;
    line_by_columns(r, m, le);
}

/* blend_edge_cross for a line, reusing the local circle of the edge the
 * previous line crossed (*klast, *c) when it is the same edge. */
static double arc_cross(const blend_pt *p, int n, int k, double yj,
                        double hint, double orient, int *klast, blend_circle *c)
{
    if (k != *klast) {
        blend_local_circle(p, n, k, c);
        *klast = k;
    }
    return blend_arc_cross(p, n, k, c, 0, yj, hint, orient);
}

/* A line that crosses no inner chord within reach, below the inner
 * polygon, can still cross the inner boundary: an arc bulges below its
 * chord, by the loop's lowest point or where the split column cuts an arc
 * whose lower end lies past it (an origin off the loops' centre;
 * docs/algorithm.md section 5, "below the inner polygon"). Where the line
 * meets the local circle of the arc that dips lowest within reach and
 * within the arc's span, its left root is X_I: where the line enters the
 * inner loop, the root the crossed lines above take too (thesis "The
 * Average Circle"). Returns 1 with *xi; 0 when the line meets no inner
 * boundary here. */
static int line_inner_circle(const region_ctx *r, double yj, double *xi)
{
    const blend_circle *c = &r->dip_c;
    double x;
    if (!r->has_dip || !(c->yc > yj) || blend_circle_left_x(c, yj, &x) != 0 ||
        !(x <= r->reach))
        return 0;
    blend_pt a = r->in[r->dip_k], b = r->in[blend_next(r->dip_k, r->n)];
    if (!(x >= fmin(a.x, b.x)))
        return 0;
    *xi = x;
    return 1;
}

static void line_evaluate(region_ctx *r, blend_method m, double yj,
                          line_eval *le)
{
    int ko, ki, ino, ini, n = r->n;
    int normal = m == BLEND_NORMAL;     /* the bounds serve its distances only */
    double xlo, xli;
    int fo = blend_sweep_line(&r->so, yj, r->reach, r->xr, &ko, &xlo, &ino);
    int fi = blend_sweep_line(&r->si, yj, r->reach, r->xr, &ki, &xli, &ini);
    le->nk = 0;
    le->to_end = 0;
    le->region = NULL;
    le->bo.ok = le->bi.ok = 0;
    le->kind = LINE_BAND;
    if (fo) {
        /* X_O on the average circle of the crossed arc (Figures 16, 17). */
        le->xo = arc_cross(r->out, n, ko, yj, xlo, r->orient_o, &r->ko_last, &r->co_last);
        if (normal)
            set_bound(&le->bo, &r->co_last, r->out, n, ko, r->orient_o);
    } else if (r->col.has_o && yj > r->ycirc && yj < r->ylow &&
               blend_circle_left_x(&r->col.co, yj, &le->xo) == 0) {
        /* Between the circle's bottom and the lowest chord: the circle
         * (which gave Ymin) is crossed, the polygon is not. The left root
         * is where the line enters the outer loop (masked lies left); the
         * root nearest the last column would be the exit whenever the
         * circle's bottom lies left of that column (an origin off the
         * loop's centre), masking a line that is in the band. */
        if (normal)
            set_bound(&le->bo, &r->col.co, r->out, n, r->col.ko, r->orient_o);
    } else if (ino) {
        le->xo = -1.0;      /* line starts inside the outer loop */
    } else {
        le->kind = LINE_MASKED;
        return;
    }
    if (fi) {
        le->xi = arc_cross(r->in, n, ki, yj, xli, r->orient_i, &r->ki_last, &r->ci_last);
        if (normal)
            set_bound(&le->bi, &r->ci_last, r->in, n, ki, r->orient_i);
    } else if (ini) {
        le->xi = le->xo;
        return;
    } else if (line_inner_circle(r, yj, &le->xi)) {
        ki = r->dip_k;
        if (normal)
            set_bound(&le->bi, &r->dip_c, r->in, n, ki, r->orient_i);
        line_by_columns(r, m, le);
    } else {
        line_virtual_inner(r, yj, m, le);
        return;
    }
    if (!(le->xi >= le->xo))
        le->xi = le->xo;    /* loops cross each other: a step */
    else if (fo)
        line_knots(r, ko, ki, yj, le);
}

/* BLEND_NORMAL: D = D_O / (D_O + D_I) with the signed distances to the
 * outer and inner local circles (positive inside their loops), clipped at
 * 0; D_O the nearer of two outer arcs when bo2 is given. */
static double t_normal(const bound *bo, const bound *bo2, const bound *bi,
                       blend_pt p, double fallback)
{
    double so = blend_circle_side(&bo->c, p, bo->at, bo->nrm);
    if (bo2)
        so = fmin(so, blend_circle_side(&bo2->c, p, bo2->at, bo2->nrm));
    double si = blend_circle_side(&bi->c, p, bi->at, bi->nrm);
    double dO = so > 0.0 ? so : 0.0, dI = si < 0.0 ? -si : 0.0;
    double t = dO / (dO + dI);
    return isfinite(t) ? t : fallback;
}

/* The local circle of edge k of a loop as a bound, unless *kb is k
 * already (consecutive pixels share their columns' edges). */
static void column_bound(bound *b, int *kb, const blend_pt *p, int n, int k,
                         double orient)
{
    if (k == *kb)
        return;
    blend_circle c;
    blend_local_circle(p, n, k, &c);
    set_bound(b, &c, p, n, k, orient);
    *kb = k;
}

/* Count of pixels xs in [0, e) whose centre xs + 0.5 is <= x. */
static int32_t centres_upto(double x, int32_t e)
{
    double c = floor(x - 0.5) + 1.0;
    return !(c > 0.0) ? 0 : c >= e ? e : (int32_t)c;
}

static void push_run(blend_plan *p, int32_t x0, int32_t x1, int kind,
                     uint8_t value, size_t vals)
{
    if (x1 < x0)
        return;
    p->runs[p->nruns++] = (blend_run){x0, x1, (uint8_t)kind, value, vals};
}

/* Piece seg of the ramp through (X_O, 0), the knots, (X_I, 1): its left
 * end (x0, t0) and its slope; its right end is returned. */
static double ramp_piece(const line_eval *le, int seg, double *x0, double *t0,
                         double *slope)
{
    *x0 = seg ? le->kx[seg - 1] : le->xo;
    *t0 = seg ? le->kt[seg - 1] : 0.0;
    double x1 = seg < le->nk ? le->kx[seg] : le->xi;
    double t1 = seg < le->nk ? le->kt[seg] : 1.0;
    *slope = x1 > *x0 ? (t1 - *t0) / (x1 - *x0) : 0.0;
    return x1;
}

/* The first pixel xs in [from, to) whose centre lies past x (to if none):
 * where the ramp piece that ends at x stops. */
static int32_t first_past(double x, int32_t from, int32_t to)
{
    double f = floor(x - 0.5) + 1.0;
    int32_t c = !(f > from) ? from : f >= to ? to : (int32_t)f;
    while (c > from && (c - 1) + 0.5 > x)
        c--;
    while (c < to && !(c + 0.5 > x))
        c++;
    return c;
}

/* The linear ramp through the knots (quadrant, octant; normal without its
 * bounds), quantised, at the pixels a..b-1 into q[] (with the running
 * maximum: monotone along the line whatever the geometry; q[] holds
 * BLEND_BAND_SLACK bytes more). A pixel belongs to the
 * first piece whose right end its centre does not pass; each piece's pixels
 * go through the band loop together (the hot loop of the linear methods: a
 * multiply-add and the rounding per band pixel). */
static void line_ramp_q(const blend_band_kernels *k, const line_eval *le, int32_t a,
                        int32_t b, uint8_t *q)
{
    int32_t xs = a;
    uint8_t qmax = 0;
    for (int seg = 0; xs < b; seg++) {
        double x0, t0, slope, x1 = ramp_piece(le, seg, &x0, &t0, &slope);
        int32_t e = seg < le->nk ? first_past(x1, xs, b) : b;
        qmax = k->linear(x0, t0, slope, xs, e, q + (xs - a), qmax);
        xs = e;
    }
}

/* The same ramp, unquantised, at one pixel. */
static double ramp_at(const line_eval *le, int32_t xs)
{
    double x = xs + 0.5, x0, t0, slope, x1 = ramp_piece(le, 0, &x0, &t0, &slope);
    for (int seg = 0; seg < le->nk && x > x1;)
        x1 = ramp_piece(le, ++seg, &x0, &t0, &slope);
    return t0 + (x - x0) * slope;
}

/* Does the line have the bounds the distance ratio needs? */
static int has_normal_bounds(const line_eval *le)
{
    return le->bo.ok && (le->bi.ok || le->region);
}

/* The band circles of the bounds bo (bo2 if not NULL) and bi on the line
 * yj: 1, or 0 when one of them is a line. */
static int band_circles(const bound *bo, const bound *bo2, const bound *bi, double yj,
                        blend_band_circle c[3])
{
    return blend_band_circle_of(&bo->c, bo->at, bo->nrm, yj, &c[0]) == 0 &&
           (!bo2 || blend_band_circle_of(&bo2->c, bo2->at, bo2->nrm, yj, &c[1]) == 0) &&
           blend_band_circle_of(&bi->c, bi->at, bi->nrm, yj, &c[2]) == 0;
}

/* BLEND_NORMAL between the bounds bo (and bo2, if not NULL) and bi: the
 * distance ratio of t_normal at the pixels a..b-1 into t[], the band loop
 * when the three are circles, else pixel by pixel. Returns how many are not
 * finite. */
static size_t positions_between(const blend_band_kernels *k, const bound *bo,
                                const bound *bo2, const bound *bi, double yj, int32_t a,
                                int32_t b, double *t)
{
    blend_band_circle c[3];
    if (band_circles(bo, bo2, bi, yj, c))
        return k->normal(&c[0], bo2 ? &c[1] : NULL, &c[2], a, b, t);
    size_t bad = 0;
    for (int32_t xs = a; xs < b; xs++) {
        double v = t_normal(bo, bo2, bi, (blend_pt){xs + 0.5, yj}, NAN);
        bad += !isfinite(v);
        t[xs - a] = v;
    }
    return bad;
}

/* BLEND_NORMAL's levels of the band pixels a..b-1 straight into q[] (the
 * quantised positions of line_positions_normal, with the running maximum)
 * in one pass per run of columns: 1; 0 where that cannot give them (a
 * bound that is a line, a ratio that is not finite), q[] then void. */
static int line_levels_normal(const blend_band_kernels *k, const line_eval *le, double yj,
                              int32_t a, int32_t b, uint8_t *q)
{
    const region_ctx *r = le->region;
    blend_band_circle c[3];
    uint8_t qmax = 0;
    if (!r)
        return band_circles(&le->bo, NULL, &le->bi, yj, c) &&
               k->normal_q(&c[0], NULL, &c[2], a, b, q, &qmax) == 0;
    int kco = -1, kci = -1;
    bound co, ci;
    for (int32_t xs = a, e; xs < b; xs = e) {
        column_bound(&co, &kco, r->out, r->n, r->ko_prof[xs], r->orient_o);
        column_bound(&ci, &kci, r->in, r->n, r->ki_prof[xs], r->orient_i);
        for (e = xs + 1; e < b && r->ko_prof[e] == kco && r->ki_prof[e] == kci; e++)
            ;
        if (!band_circles(&le->bo, &co, &ci, yj, c) ||
            k->normal_q(&c[0], &c[1], &c[2], xs, e, q + (xs - a), &qmax) != 0)
            return 0;
    }
    return 1;
}

/* BLEND_NORMAL: positions t of the band pixels a..b-1 into t[], the
 * distance ratio; where it is not finite, the linear ramp through the
 * knots. On a line below the inner polygon each pixel takes the circles of
 * its own column's lowest edges (runs of columns sharing both edges go
 * through the band loop together). */
static void line_positions_normal(const blend_band_kernels *k, const line_eval *le,
                                  double yj, int32_t a, int32_t b, double *t)
{
    const region_ctx *r = le->region;
    size_t bad = 0;
    if (!r) {
        bad = positions_between(k, &le->bo, NULL, &le->bi, yj, a, b, t);
    } else {
        int kco = -1, kci = -1;
        bound co, ci;
        for (int32_t xs = a, e; xs < b; xs = e) {
            column_bound(&co, &kco, r->out, r->n, r->ko_prof[xs], r->orient_o);
            column_bound(&ci, &kci, r->in, r->n, r->ki_prof[xs], r->orient_i);
            for (e = xs + 1; e < b && r->ko_prof[e] == kco && r->ki_prof[e] == kci; e++)
                ;
            bad += positions_between(k, &le->bo, &co, &ci, yj, xs, e, t + (xs - a));
        }
    }
    for (int32_t xs = a; bad && xs < b; xs++)
        if (!isfinite(t[xs - a])) {
            t[xs - a] = ramp_at(le, xs);
            bad--;
        }
}

/* The position of a pixel dO from the outer loop and dI from the inner
 * (both >= 0) and sm from the middle loop (> 0 past it), where t is 0, 1
 * and 1/2 (docs/algorithm.md section 11, "The middle of a hole's band"):
 * along the pixel's normal the loops lie at 0, pM = dO - sm and
 * pI = dO + dI, and t is the parabola through (0, 0), (pM, 1/2), (pI, 1),
 * which follows a scale that changes across the band. That parabola is
 * monotone over the band while r = pM / pI is within [1/4, 3/4]; toward
 * those ends it fades into each half's own ratio (linear in distance from
 * its two loops), which is monotone wherever the middle lies. */
#define MIDDLE_QUAD_FULL 0.15   /* |r - 1/2| up to this: the parabola */
#define MIDDLE_QUAD_NONE 0.25   /* from this on: the halves */
static double middle_position(double dO, double sm, double dI)
{
    double halves = sm <= 0.0 ? 0.5 * dO / (dO - sm) : 0.5 + 0.5 * sm / (sm + dI);
    double pI = dO + dI, r = (dO - sm) / pI;
    double w = (MIDDLE_QUAD_NONE - fabs(r - 0.5)) / (MIDDLE_QUAD_NONE - MIDDLE_QUAD_FULL);
    if (!(w > 0.0))
        return halves;      /* also r not finite */
    double u = dO / pI;
    double quad = u * ((u - 1.0) / (2.0 * r * (r - 1.0)) + (u - r) / (1.0 - r));
    return w >= 1.0 ? quad : halves + w * (quad - halves);
}

/* BLEND_PLAN_NEAREST_EDGE: the distance ratio of the band pixels a..b-1
 * into t[], each distance to the local circle of the loop's edge nearest
 * the pixel (blend/nearest.c); where it is not finite, the linear ramp. */
static void line_positions_nearest(region_ctx *r, const line_eval *le, double yj, int32_t a,
                                   int32_t b, double *t)
{
    for (int32_t xs = a; xs < b; xs++) {
        blend_pt q = {xs + 0.5, yj};
        double so = blend_nearest_side(&r->no, q), si = blend_nearest_side(&r->ni, q);
        double dO = so > 0.0 ? so : 0.0, dI = si < 0.0 ? -si : 0.0, v;
        if (r->has_mid) {
            /* t = 1/2 on the middle loop, a projection's uneven scale
             * across the band followed through it. */
            v = middle_position(dO, blend_nearest_side(&r->nm, q), dI);
        } else {
            v = dO / (dO + dI);
        }
        t[xs - a] = isfinite(v) ? v : ramp_at(le, xs);
    }
}

/* The unquantised positions t[0 .. b-a) of the band pixels a..b-1 of line
 * ys into r->fine at their raster pixels, clamped to [0, 1]. */
static void fine_store(const region_ctx *r, int32_t ys, int32_t a, int32_t b, const double *t)
{
    for (int32_t xs = a; xs < b; xs++) {
        int32_t i, j;
        blend_region_to_raster(r->g, xs, ys, &i, &j);
        double v = t[xs - a];
        r->fine[(size_t)j * (size_t)r->w + (size_t)i] =
            (float)(v > 0.0 ? v < 1.0 ? v : 1.0 : 0.0);   /* NaN to 0 */
    }
}

/* Emits the runs of one evaluated line of e pixels (Figure 19). */
static int line_emit(blend_plan *p, const blend_channel *ch,
                     const level_table *lt, const line_eval *le, double yj,
                     int32_t e, double *tbuf, region_ctx *r)
{
    uint8_t km = (uint8_t)ch->kmax;
    size_t first = p->nruns;
    if (le->kind != LINE_BAND) {
        push_run(p, 0, e - 1, BLEND_RUN_CONST, le->kind == LINE_MASKED ? 0 : km, 0);
    } else {
        int32_t a = centres_upto(le->xo, e), b = e;
        /* Centres >= X_I are display: the first is ceil(X_I - 0.5). */
        if (!le->to_end) {
            double c = ceil(le->xi - 0.5);
            b = !(c > a) ? a : c >= e ? e : (int32_t)c;
        }
        size_t len = (size_t)(b - a);
        if (blend_grow((void **)&p->vals, &p->cap_vals, p->nvals + len + BLEND_BAND_SLACK, 1) < 0)
            return -1;
        uint8_t *v = p->vals + p->nvals;
        int have_t = 0;     /* tbuf holds the line's positions */
        if (ch->method == BLEND_NORMAL && r->nearest) {
            line_positions_nearest(r, le, yj, a, b, tbuf);
            lt->k.quantise(tbuf, len, v, 0);
            have_t = 1;
        } else if (ch->method == BLEND_NORMAL && has_normal_bounds(le)) {
            /* The one-pass loop where it gives the levels; the positions
             * themselves where it cannot, or where they are wanted. */
            int done = line_levels_normal(&lt->k, le, yj, a, b, v);
            if (!done || r->fine) {
                line_positions_normal(&lt->k, le, yj, a, b, tbuf);
                have_t = 1;
            }
            if (!done)
                lt->k.quantise(tbuf, len, v, 0);
        } else {
            line_ramp_q(&lt->k, le, a, b, v);
        }
        if (r->fine) {
            if (!have_t)
                for (int32_t xs = a; xs < b; xs++)
                    tbuf[xs - a] = ramp_at(le, xs);
            fine_store(r, (int32_t)yj, a, b, tbuf);
        }
        for (size_t k = 0; !lt->identity && k < len; k++)
            v[k] = lt->lut[v[k]];
        p->stats.eval_px += len;
        /* Fold leading 0 and trailing Kmax levels into the CONST runs:
         * fewer runs, fewer bus writes, the same pixels. */
        size_t z = 0, q = 0;
        while (z < len && v[z] == 0)
            z++;
        while (q < len - z && v[len - 1 - q] == km)
            q++;
        if (z)
            memmove(v, v + z, len - z - q);
        push_run(p, 0, a + (int32_t)z - 1, BLEND_RUN_CONST, 0, 0);
        push_run(p, a + (int32_t)z, b - (int32_t)q - 1, BLEND_RUN_RAMP, 0, p->nvals);
        push_run(p, b - (int32_t)q, e - 1, BLEND_RUN_CONST, km, 0);
        p->nvals += len - z - q;
        if (le->nk)
            p->stats.xmid_lines++;
    }
    if (p->nruns - first == 1 && p->runs[first].kind == BLEND_RUN_CONST)
        p->runs[first].value ? p->stats.lines_display++ : p->stats.lines_masked++;
    return 0;
}

static int region_plan(blend_plan *p, const blend_channel *ch, region_ctx *r,
                       const level_table *lt, double *tbuf, size_t *line)
{
    const blend_region *g = r->g;
    int missed = region_missed(r);
    if (missed != LINE_BAND)
        p->stats.missed_regions++;
    line_eval le;
    for (int32_t ys = 0; ys < g->nlines; ys++) {
        int32_t e = blend_region_line_end(g, p->layout, ch->w, ch->h, ch->cx, ch->cy, ys);
        double yj = ys + 0.5;
        p->line_start[(*line)++] = p->nruns;
        p->stats.lines++;
        if (e <= 0)
            continue;       /* an octant line with no pixel */
        if (missed != LINE_BAND)
            le.kind = missed;
        else if (yj <= r->ymin)
            le.kind = LINE_MASKED;  /* below Ymin: no evaluation */
        else
            line_evaluate(r, ch->method, yj, &le);
        if (line_emit(p, ch, lt, &le, yj, e, tbuf, r) < 0)
            return -1;
    }
    return 0;
}

/* Empties p (keeping its buffers for the next build). */
static void plan_clear(blend_plan *p)
{
    p->nregions = 0;
    p->nlines = p->nruns = p->nvals = 0;
}

static db_status plan_out_of_memory(blend_plan *p, db_error *err)
{
    plan_clear(p);      /* never a half plan; still freeable */
    return db_fail(err, DB_ERR_NOMEM, 0, "plan", "out of memory");
}

/* Regions and line numbering of the plan for channel c: octants for the
 * octant method (or with BLEND_PLAN_OCTANT_LAYOUT), else quadrants. */
static void plan_layout(blend_plan *p, const blend_channel *c, int flags)
{
    p->w = c->w;
    p->h = c->h;
    p->kmax = c->kmax;
    p->cx = c->cx;
    p->cy = c->cy;
    p->layout = c->method == BLEND_OCTANT || (flags & BLEND_PLAN_OCTANT_LAYOUT) ? BLEND_OCTANT
                                                                                : BLEND_QUADRANT;
    p->nregions = blend_regions(c->w, c->h, c->cx, c->cy, p->layout, p->region);
    p->nlines = 0;
    for (int k = 0; k < p->nregions; k++) {
        p->region[k].line0 = p->nlines;
        p->nlines += (size_t)p->region[k].nlines;
    }
    p->nruns = p->nvals = 0;
    memset(&p->stats, 0, sizeof p->stats);
}

db_status blend_plan_build(const blend_channel *ch, blend_plan *p, db_error *err)
{
    return blend_plan_build_with(ch, p, err, BLEND_BAND_WIDEST);
}

db_status blend_plan_build_with(const blend_channel *ch, blend_plan *p, db_error *err,
                                int max_width)
{
    return blend_plan_build_flags(ch, p, err, max_width, 0);
}

db_status blend_plan_build_flags(const blend_channel *ch, blend_plan *p, db_error *err,
                                 int max_width, int flags)
{
    return blend_plan_build_fine(ch, p, err, max_width, flags, NULL);
}

db_status blend_plan_build_fine(const blend_channel *ch, blend_plan *p, db_error *err,
                                int max_width, int flags, float *fine)
{
    if (!ch || !p)
        return db_fail(err, DB_ERR_INPUT, 0, "channel", "no channel or plan");
    plan_clear(p);      /* until it succeeds: never a stale earlier plan */
    if (channel_check(ch, err) < 0)
        return DB_ERR_INPUT;
    blend_channel c = *ch;
    /* Inner must be the display side, inside the outer loop: the larger
     * loop is the outer one; swapped input is swapped back and counted. */
    int swapped = fabs(blend_loop_area2(ch->inner, ch->n)) >
                  fabs(blend_loop_area2(ch->outer, ch->n));
    if (swapped) {
        c.inner = ch->outer;
        c.outer = ch->inner;
    }
    /* Standard space runs every line from the raster edge toward the
     * origin: masked, band, display. A loop beside its origin would be
     * crossed twice by a line, which no such line fills right: the origin
     * moves to the inner loop's centroid (counted), or the plan is refused
     * when even that lies outside (a loop bent round it). */
    int moved = !blend_point_in_loop(c.inner, c.n, (blend_pt){c.cx, c.cy});
    if (moved) {
        blend_pt g = blend_loop_centroid(c.inner, c.n);
        if (!blend_point_in_loop(c.inner, c.n, g))
            return db_fail(err, DB_ERR_INPUT, 0, "center",
                           "the quadrant origin (center) must lie inside the inner boundary loop");
        c.cx = g.x;
        c.cy = g.y;
    }
    plan_layout(p, &c, flags);
    p->stats.origin_moved = (uint64_t)moved;
    p->stats.loops_swapped = (uint64_t)swapped;
    /* Scratch for one build: both loops in standard space, their edges and
     * active lists, the positions of one line. */
    size_t n = (size_t)c.n, longest = (size_t)(c.w > c.h ? c.w : c.h);
    int nearest = c.method == BLEND_NORMAL && (flags & BLEND_PLAN_NEAREST_EDGE);
    int with_mid = nearest && c.mid;
    void *scratch = malloc(n * (2 * sizeof(blend_pt) + 2 * sizeof(blend_edge) + 2 * sizeof(int)) +
                           longest * (2 * sizeof(double) + 2 * sizeof(int)) +
                           (nearest ? 3 * n * sizeof(blend_circle) : 0) +
                           (with_mid ? n * sizeof(blend_pt) : 0));
    if (!scratch ||
        blend_grow((void **)&p->line_start, &p->cap_lines, p->nlines + 1, sizeof(size_t)) < 0 ||
        blend_grow((void **)&p->runs, &p->cap_runs, 3 * p->nlines + 1, sizeof(blend_run)) < 0) {
        free(scratch);
        return plan_out_of_memory(p, err);
    }
    blend_pt *out = scratch, *in = out + n;
    blend_edge *eb = (blend_edge *)(in + n);
    double *tbuf = (double *)(eb + 2 * n), *prof = tbuf + longest;
    int *ab = (int *)(prof + longest), *kprof = ab + 2 * n;
    blend_circle *cb = (blend_circle *)(kprof + 2 * longest);
    blend_pt *mid = (blend_pt *)(cb + 3 * n);
    level_table lt;
    level_table_init(&lt, &c.ramp, c.kmax, max_width);
    size_t line = 0;
    int rc = 0;
    for (int k = 0; k < p->nregions && rc == 0; k++) {
        region_ctx r;
        region_prepare(&r, &p->region[k], &c, out, in, eb, ab, prof, kprof);
        r.fine = fine;
        r.w = c.w;
        if (nearest) {
            r.nearest = 1;
            blend_nearest_init(&r.no, r.out, r.n, cb, r.orient_o);
            blend_nearest_init(&r.ni, r.in, r.n, cb + n, r.orient_i);
        }
        if (with_mid) {
            for (size_t j = 0; j < n; j++)
                mid[j] = blend_to_standard(&p->region[k], c.w, c.h, c.mid[j]);
            r.has_mid = 1;
            blend_nearest_init(&r.nm, mid, r.n, cb + 2 * n,
                               blend_loop_area2(mid, r.n) > 0.0 ? 1.0 : -1.0);
        }
        rc = region_plan(p, &c, &r, &lt, tbuf, &line);
    }
    free(scratch);
    if (rc < 0)
        return plan_out_of_memory(p, err);
    p->line_start[line] = p->nruns;
    p->stats.runs = p->nruns;
    blend_plan_assert(p);
    return DB_OK;
}
