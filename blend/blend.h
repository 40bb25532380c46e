/* SPDX-License-Identifier: MIT */
/*
 * blend/blend.h — the intensity-blending algorithm of the thesis (CSc-88-1,
 * "Standardized Space" to "Raster Line Filling"), as a pure library:
 * a channel's boundary points -> standard-space quadrants -> a plan of runs
 * per raster line. No I/O, no global state. docs/algorithm.md explains it.
 */
#ifndef DOMEBLEND_BLEND_BLEND_H
#define DOMEBLEND_BLEND_BLEND_H

#include <stddef.h>
#include <stdint.h>

#include "base/status.h"

#define BLEND_MAX_DIM    16384
#define BLEND_MAX_REGIONS 8
#define BLEND_MAX_BANDS   4     /* bands of one channel (blend_plan_bands) */

typedef struct { double x, y; } blend_pt;


/* ---- ramps (docs/algorithm.md, "Ramps"): t in [0, 1] is the position across the band,
 * 0 at the outer boundary, 1 at the inner (display) boundary. */
typedef enum {
    BLEND_RAMP_LINEAR = 0,  /* K = Kmax t (thesis eq. (3)) */
    BLEND_RAMP_OFFSET,      /* thesis Figure 20, K0 at mid-band */
    BLEND_RAMP_POWER,       /* Bourke-style f(t), then ^(1/gamma) */
    BLEND_RAMP_SMOOTH,      /* smoothstep in light, then ^(1/gamma) */
    BLEND_RAMP_LUT          /* a free curve: lut[k] at t = k / 255, linear between */
} blend_ramp_kind;

#define BLEND_RAMP_LUT_N 256

typedef struct {
    blend_ramp_kind kind;
    double k0;      /* OFFSET: gain level at t = 0.5 (2E6: 160) */
    double p;       /* POWER: exponent P */
    double gamma;   /* POWER, SMOOTH: gamma G (> 0) */
    double a;       /* POWER: A, default 0.5 */
    double lut[BLEND_RAMP_LUT_N];   /* LUT: the gain (0..1 of kmax) at t = k / 255,
                                     * non-decreasing from 0 to 1 */
} blend_ramp;

/* The linear ramp. */
#define BLEND_RAMP_DEFAULT ((blend_ramp){BLEND_RAMP_LINEAR, 160.0, 1.0, 1.0, 0.5, {0}})

/* Gain for position t (clamped to [0,1]) in [0, kmax], real-valued. */
double blend_ramp_eval(const blend_ramp *r, int kmax, double t);
/* The same, rounded to the nearest level (half up). */
uint8_t blend_ramp_level(const blend_ramp *r, int kmax, double t);

typedef enum {
    BLEND_QUADRANT = 0,     /* the thesis as written */
    BLEND_OCTANT,           /* flat octants transposed (lines = columns) */
    BLEND_NORMAL            /* D from distances to the local circles */
} blend_method;

/* One channel, ready to plan; or one band of a channel (blend_plan_bands).
 * inner is the display side, outer the masked side: with outside = 0 the
 * display lies inside the loops (the thesis' channel), with outside = 1
 * outside them (a hole: the band round an inset, docs/algorithm.md
 * section 11). */
typedef struct {
    int w, h;               /* raster, 2..BLEND_MAX_DIM */
    double cx, cy;          /* quadrant origin (raster coordinates) */
    int n;                  /* boundary points per loop, >= 4 */
    const blend_pt *inner;  /* n points, closed loop, azimuth order */
    const blend_pt *outer;  /* n points, same order */
    int kmax;               /* 1..255 */
    blend_ramp ramp;
    blend_method method;
    int outside;            /* 1: display outside the loops */
    int center_auto;        /* 1: the origin is the centroid of the loop on
                             * the masked side of a hole, or of the inner
                             * loop (cx, cy unused) */
    const blend_pt *mid;    /* NULL, or n points of the band's middle (t =
                             * 1/2): a hole's normal method then takes t
                             * on the parabola through its three loops
                             * (docs/algorithm.md section 11) */
} blend_channel;

/* ---- standard space (thesis Figures 11, 12) */

/* A region of raster space mapped to standard space: a quadrant, or with
 * BLEND_OCTANT half of one. Standard pixel (xs, ys) is raster pixel
 *   !transposed: (ox + sx * xs, oy + sy * ys)
 *    transposed: (ox + sx * ys, oy + sy * xs)
 * with sx, sy in {-1, +1}. Lines ys = 0 .. nlines-1 (bottom to top: from
 * the raster's edge toward the channel centre), each with runs whose xs
 * grows left to right (from the masked side toward the display side). */
typedef struct {
    int8_t sx, sy;
    uint8_t transposed;
    uint8_t quadrant;       /* 1..4, thesis C1..C4 */
    int32_t ox, oy;
    int32_t nlines;
    int32_t width;          /* standard xs extent: 0 .. width-1 */
    size_t line0;           /* index of this region's line 0 in line_start */
} blend_region;

static inline void blend_region_to_raster(const blend_region *g, int32_t xs,
                                          int32_t ys, int32_t *i, int32_t *j)
{
    if (g->transposed) { int32_t t = xs; xs = ys; ys = t; }
    *i = g->ox + g->sx * xs;
    *j = g->oy + g->sy * ys;
}

/* The inverse of blend_region_to_raster (exact: sx, sy are +-1). */
static inline void blend_raster_to_region(const blend_region *g, int32_t i,
                                          int32_t j, int32_t *xs, int32_t *ys)
{
    int32_t a = g->sx * (i - g->ox), b = g->sy * (j - g->oy);
    if (g->transposed) { *xs = b; *ys = a; } else { *xs = a; *ys = b; }
}

/* The regions of a w x h raster about the centre (cx, cy): the quadrants
 * present (zero-sized ones omitted), or with BLEND_OCTANT each quadrant
 * split at the diagonals through the centre. Fills g (BLEND_MAX_REGIONS)
 * with line0 = 0 and returns the count. docs/algorithm.md gives the map. */
int blend_regions(int w, int h, double cx, double cy, blend_method m,
                  blend_region *g);

/* Pixels of line ys of region g: xs = 0 .. end-1 (the whole width for a
 * quadrant; up to the diagonal for an octant of BLEND_OCTANT). Same m, w,
 * h, cx, cy as blend_regions. */
int32_t blend_region_line_end(const blend_region *g, blend_method m, int w,
                              int h, double cx, double cy, int32_t ys);

/* A continuous raster point in g's standard space (left: Xs = X, right:
 * Xs = W - X; top: Ys = Y, bottom: Ys = H - Y; then swapped if transposed). */
blend_pt blend_to_standard(const blend_region *g, int w, int h, blend_pt p);

typedef enum { BLEND_RUN_CONST = 0, BLEND_RUN_RAMP = 1 } blend_run_kind;

/* A run on one standard-space line: xs = x0 .. x1 inclusive. */
typedef struct {
    int32_t x0, x1;
    uint8_t kind;           /* blend_run_kind */
    uint8_t value;          /* CONST: the level */
    size_t vals;            /* RAMP: first of (x1-x0+1) levels in plan->vals */
} blend_run;

/* Figures of one plan (docs/cli.md, "Figures": eval_px, runs). */
typedef struct {
    uint64_t eval_px;       /* pixels evaluated one by one (the band) */
    uint64_t runs;          /* runs emitted */
    uint64_t lines;         /* standard lines planned */
    uint64_t lines_masked;  /* lines wholly masked (one run, no evaluation) */
    uint64_t lines_display; /* lines wholly displayed */
    uint64_t xmid_lines;    /* lines of case 2 or 3 (X_mid computed) */
    uint64_t missed_regions;/* regions the band misses */
    uint64_t loops_swapped; /* 1: inner and outer were given swapped */
    uint64_t origin_moved;  /* 1: (cx, cy) lay outside the inner loop; the
                             * quadrants are about its centroid instead */
    uint64_t bands;         /* bands planned (blend_plan_bands) */
} blend_stats;

/* A plan: per line of each region, its runs. The runs of global line L are
 * runs[line_start[L] .. line_start[L+1]). Every raster pixel is covered
 * exactly once. */
typedef struct {
    int w, h, kmax;
    int nregions;
    blend_region region[BLEND_MAX_REGIONS];
    size_t nlines;              /* total lines over all regions */
    size_t *line_start;         /* nlines + 1 */
    blend_run *runs;
    size_t nruns;
    uint8_t *vals;
    size_t nvals;
    blend_stats stats;
    size_t cap_lines, cap_runs, cap_vals;   /* buffers kept between builds */
    double cx, cy;              /* the quadrant origin the regions are about
                                 * (the channel's, unless stats.origin_moved):
                                 * pass these to blend_region_line_end */
    blend_method layout;        /* BLEND_OCTANT or BLEND_QUADRANT: the regions'
                                 * layout (blend_region_line_end's m) */
} blend_plan;

/* An empty plan (no buffers). */
void blend_plan_init(blend_plan *p);

/* Plans a channel into p, reusing p's buffers. Returns DB_OK; or
 * DB_ERR_INPUT (geometry that cannot give a bounded plan) or DB_ERR_NOMEM
 * with err (may be NULL), p then empty but freeable. */
db_status blend_plan_build(const blend_channel *ch, blend_plan *p, db_error *err);
void blend_plan_free(blend_plan *p);

/* Plans a channel of nb (1..BLEND_MAX_BANDS) bands, which share w, h, kmax,
 * ramp and method: each band gives a position t_b and a gain g_b =
 * ramp(t_b) / kmax (1 where its display side is, 0 on its masked side), and
 * a pixel's level is round(kmax * prod_b g_b) (docs/algorithm.md section
 * 11). One band that is not a hole plans exactly as blend_plan_build. The
 * plan of several bands has one region, the raster itself (identity
 * transform), its rows the bands' rows combined: a stretch where every
 * band is constant is one constant run. The stats add up the bands'
 * (loops_swapped, origin_moved: how many bands). Errors as
 * blend_plan_build; for a hole or a channel of several bands with an empty
 * err->field and the message "band N: FIELD: ..." (N from 1). */
db_status blend_plan_bands(const blend_channel *band, int nb, blend_plan *p, db_error *err);

/* Writes the plan into vmem (w*h bytes, row-major): the direct fill path,
 * and the oracle the driver's paths are compared with. */
void blend_plan_rasterize(const blend_plan *p, uint8_t *vmem);

#endif
