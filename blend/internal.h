/* SPDX-License-Identifier: MIT */
/*
 * blend/internal.h — shared between the files of blend/ only (not
 * installed, not included outside blend/ and its tests).
 */
#ifndef DOMEBLEND_BLEND_INTERNAL_H
#define DOMEBLEND_BLEND_INTERNAL_H

#include "blend/blend.h"

/* ---- geometry (thesis Figures 8, 14, 17): blend/geometry.c; the tests
 * check them one by one */

/* Imaginary boundary point: 2C - A (thesis, "Perceived Blending Region"). */
blend_pt blend_imaginary_point(blend_pt c, blend_pt a);

/* The imaginary boundary point of indicator (C, A) by the neighbours rule
 * (docs/algorithm.md, "Imaginary points"). edge is the closed loop of the
 * nm measured points of the edge the point is missing on, in azimuth
 * order, and mid the centerline points of the same rows; the point falls
 * on arc k (from edge[k] to edge[k + 1]). On the line from A through C,
 * C + t (C - A): t_e where it crosses the local circle of the edge's arc
 * (Figures 16, 17; the crossing nearest the mirror, t = 1), t_c where it
 * crosses the local circle of mid's arc (nearest C, t = 0; 0 when mid
 * is NULL); *out is C + (t_e - t_c)(C - A). Returns 0; 1 with *out = 2C - A when either loop
 * has fewer than 3 distinct points, k is out of range or its arc a single
 * point, C = A, a circle misses the line, or t_e - t_c is outside 0.5..2. */
int blend_imaginary_on_arc(blend_pt c, blend_pt a, const blend_pt *edge, const blend_pt *mid,
                           int nm, int k, blend_pt *out);

/* A circle, or a line when the points are (nearly) collinear. */
typedef struct {
    int is_line;            /* 1: the points are collinear; use p0 + s*dir */
    double xc, yc, r;       /* circle (eq. (1)) */
    blend_pt p0, dir;       /* line through the points */
} blend_circle;

/* Circle through three points (perpendicular bisectors, Figure 14).
 * Returns 0; 1 when collinear (c->is_line set, a line through p1..p3);
 * -1 when two points coincide. */
int blend_circle3(blend_pt p1, blend_pt p2, blend_pt p3, blend_circle *c);

/* The average circle of two circles (Figure 17): centre and radius
 * averaged. When either is a line, the result is that line. */
blend_circle blend_circle_average(const blend_circle *a, const blend_circle *b);

/* Left intersection of the horizontal line y with c: X_C - sqrt(r^2 -
 * (y - Y_C)^2) (thesis, "The Average Circle"). Returns 0 and *x; 1 when the
 * line misses (negative discriminant), *x then the X_C of the nearest
 * approach. A line circle gives its crossing; 1 if horizontal. */
int blend_circle_left_x(const blend_circle *c, double y, double *x);

/* The separating segment O*I* of two blending elements (thesis "Crossing
 * Blending Regions", eq. (2), Figure 18) against the raster line y = yj.
 * Returns 2 (case 2: Y*_O > yj > Y*_I), 3 (case 3: Y*_O < yj < Y*_I) with
 * *xmid where the line crosses the segment (a vertical segment gives X*_O);
 * 0 when the line does not cross it strictly (a horizontal segment never
 * does), *xmid then untouched. */
int blend_xmid(blend_pt o, blend_pt i, double yj, double *xmid);

/* The plan's invariants, asserted in builds without NDEBUG (a no-op with
 * it): every line's runs lie on the region's width, sorted, one after the
 * other from xs 0 to the line's end; ramps within vals; every level within
 * 0..kmax. Called by the planners on the plan they return. */
void blend_plan_assert(const blend_plan *p);

/* Sets err (line 0) and returns -1. */
int blend_fail(db_error *err, const char *field, const char *msg);

/* Grows *buf (of *cap elements of elem bytes) by doubling to hold need:
 * 0, or -1 (then *buf and *cap are as they were). */
int blend_grow(void **buf, size_t *cap, size_t need, size_t elem);

/* 1 when any edge of the closed loop p[0..n-1] reaches into the box
 * [0, w] x [0, h] (Liang-Barsky per edge). */
int blend_loop_touches_box(const blend_pt *p, int n, double w, double h);

/* 1 when q lies inside the closed loop p[0..n-1] (even-odd crossings). */
int blend_point_in_loop(const blend_pt *p, int n, blend_pt q);

/* The area centroid of a closed loop (relative to its first point, for
 * precision); its first point if the loop has no area. */
blend_pt blend_loop_centroid(const blend_pt *p, int n);

/* Checks the ramp parameters against kmax: 0, or -1 with err. */
int blend_ramp_check(const blend_ramp *r, int kmax, db_error *err);

/* Where the axis-parallel line (axis 0: y = v, axis 1: x = v) crosses c,
 * the root nearest hint. Returns 0; 1 when the line misses c (the nearest
 * approach then) or a line circle runs parallel to it (hint then). */
int blend_circle_cross(const blend_circle *c, int axis, double v,
                       double hint, double *out);

/* Signed distance of p from c, positive on the side that nrm points to
 * from the point at (a point of the arc that c approximates): for the
 * normal method's D_O and D_I, nrm pointing into the loop. */
double blend_circle_side(const blend_circle *c, blend_pt p, blend_pt at,
                         blend_pt nrm);

/* ---- a closed loop against standard lines (blend/boundary.c) */

typedef struct {
    double ylo, yhi;        /* the edge spans y in [ylo, yhi) */
    int k;                  /* from p[k] to p[k+1 mod n] */
    int lo, hi;             /* its lower and upper end (k and k+1 mod n) */
} blend_edge;

/* The index after k (0 <= k < n) on a closed loop of n points: k + 1 mod n
 * without the division (the planner asks it a few times per line). */
static inline int blend_next(int k, int n)
{
    return k + 1 < n ? k + 1 : 0;
}

/* Scanline sweep over one loop: lines visited with non-decreasing y. */
typedef struct {
    const blend_pt *p;
    int n;
    blend_edge *e;          /* non-horizontal edges, by ylo */
    int ne, next;           /* next edge to activate */
    int *act;               /* active edges (indices into e) */
    int nact;
} blend_sweep;

/* ebuf and abuf hold n entries each; they are the sweep's storage. */
void blend_sweep_init(blend_sweep *s, const blend_pt *p, int n,
                      blend_edge *ebuf, int *abuf);

/* Advances the sweep to y = yj. Returns 1 with *k (edge) and *x (its
 * linear crossing) for the leftmost crossing with x <= reach, 0 if none;
 * *inside says whether the point (xr, yj) lies inside the loop. */
int blend_sweep_line(blend_sweep *s, double yj, double reach, double xr,
                     int *k, double *x, int *inside);

/* The local circle of edge k (thesis Figures 16, 17; docs/algorithm.md). */
void blend_local_circle(const blend_pt *p, int n, int k, blend_circle *c);

/* Where the line (axis 0: y = v; axis 1: x = v) crosses the local circle
 * of edge k, the root nearest hint (the linear crossing); the linear
 * crossing itself when the circle answer is not finite or strays beyond
 * the edge's length from it. The circle goes to *c. */
double blend_edge_cross(const blend_pt *p, int n, int k, int axis, double v,
                        double hint, blend_circle *c);

/* The same on a local circle c of edge k already at hand. orient (+-1,
 * the loop's turning sense, 0 for none) picks the root on the side of the
 * loop the edge crossing is on (entering or leaving along the line)
 * instead of the root nearest hint. */
double blend_arc_cross(const blend_pt *p, int n, int k, const blend_circle *c,
                       int axis, double v, double hint, double orient);

/* The lowest linear crossing of the loop with the vertical x = xv:
 * returns 1 with *k and *y; 0 when the loop does not reach x = xv. */
int blend_loop_bottom(const blend_pt *p, int n, double xv, int *k, double *y);

/* For each pixel column xs in [0, w): k[xs] = the edge of the loop's
 * lowest crossing with the vertical x = xs + 0.5 and y[xs] that linear
 * crossing; -1 and +inf where it does not cross. */
void blend_loop_profile(const blend_pt *p, int n, int32_t w, double *y,
                        int *k);

/* The lowest y of the loop clipped to x <= reach (+inf if none), and in
 * *xlow (if not NULL) the x of the leftmost loop point as low (within
 * 1e-3 px), reach if none. */
double blend_loop_low(const blend_pt *p, int n, double reach, double *xlow);

/* The lowest point within x <= reach of the loop's arcs on their local
 * circles: an arc bulges below its chord, so the boundary can dip below
 * the polygon's lowest point low (blend_loop_low) between two points or
 * where the clip x = reach cuts an arc. Returns 1 with the edge *k, its
 * local circle *c and the point (*x, *y) of the lowest arc that dips more
 * than 1e-3 px below low; 0 when none does. */
int blend_loop_dip(const blend_pt *p, int n, double reach, double low, int *k,
                   blend_circle *c, double *x, double *y);

/* Twice the signed area of a closed polygon (shoelace). */
double blend_loop_area2(const blend_pt *p, int n);

/* ---- the band loops (blend/band.c): one value per band pixel xs in
 * [a, b) of a line, at its centre x = xs + 0.5. */

/* A local circle of the normal method on the line y = yj: the signed
 * distance blend_circle_side gives at (x, yj) is, exactly,
 * (neg ? -1 : 1) (r - sqrt((x - xc)^2 + ey2)). */
typedef struct {
    double xc, r, ey2;
    int neg;
} blend_band_circle;

/* c as such for the line yj, with blend_circle_side's at and nrm: 0; -1
 * when c is a line (which has no such form). */
int blend_band_circle_of(const blend_circle *c, blend_pt at, blend_pt nrm,
                         double yj, blend_band_circle *out);

/* Bytes a loop may write past the last pixel's (the linear loops store
 * whole vectors): the caller's buffer holds them. */
#define BLEND_BAND_SLACK 16

/* The loops of one form; every form gives the same bits. The quantised
 * loops write the running maximum of q (from qmax on) and return it: the
 * levels stay monotone along a line whatever the geometry (docs/algorithm.md
 * section 8). */
typedef struct {
    int width;      /* pixels per instruction: 1 plain C, 2 SSE2, 4 AVX2, 8 AVX-512F */
    /* q[xs - a] = round(255 t), t = t0 + (x - x0) slope clamped to [0, 1]:
     * the linear methods' positions (docs/algorithm.md section 7) */
    uint8_t (*linear)(double x0, double t0, double slope, int32_t a, int32_t b,
                      uint8_t *q, uint8_t qmax);
    /* the normal method's distance ratio t[xs - a] = dO / (dO + dI),
     * dO = max(side_o, 0) (side_o the smaller of o's and o2's when o2 is
     * not NULL), dI = max(-side_i, 0); returns how many t are not finite
     * (the caller replaces those) */
    size_t (*normal)(const blend_band_circle *o, const blend_band_circle *o2,
                     const blend_band_circle *i, int32_t a, int32_t b,
                     double *t);
    /* the same ratio quantised into q (the running maximum from *qmax on,
     * left in *qmax), in one pass; where the count returned is not 0, q
     * is not the answer (the caller goes through normal and quantise) */
    size_t (*normal_q)(const blend_band_circle *o, const blend_band_circle *o2,
                       const blend_band_circle *i, int32_t a, int32_t b,
                       uint8_t *q, uint8_t *qmax);
    /* q[k] = round(255 t[k]), t clamped to [0, 1] (NaN to 0) */
    uint8_t (*quantise)(const double *t, size_t n, uint8_t *q, uint8_t qmax);
} blend_band_kernels;

/* The widest form this build and processor run, at most max_width pixels
 * wide (1: the plain C definitions; tests compare the others with them). */
blend_band_kernels blend_band_pick(int max_width);
#define BLEND_BAND_WIDEST 8

/* blend_plan_build with the band loops at most max_width wide. */
db_status blend_plan_build_with(const blend_channel *ch, blend_plan *p,
                                db_error *err, int max_width);

/* Octant regions whatever the method (a hole's, docs/algorithm.md section
 * 11): its lines then meet its ring within 45 degrees of its radius. */
#define BLEND_PLAN_OCTANT_LAYOUT 1
/* The normal method's distances to the edges nearest each pixel
 * (blend/nearest.c) instead of the edges its line crosses. */
#define BLEND_PLAN_NEAREST_EDGE 2

/* ---- the boundary nearest a pixel (blend/nearest.c) */

typedef struct {
    const blend_pt *p;
    int n;
    const blend_circle *c;  /* each edge's local circle */
    double orient;          /* the loop's turning sense (+-1) */
    int k;                  /* the last pixel's nearest edge; -1: none yet */
} blend_nearest;

/* Over loop p (n points, orientation orient), cbuf holding n circles. */
void blend_nearest_init(blend_nearest *s, const blend_pt *p, int n, blend_circle *cbuf,
                        double orient);

/* The signed distance of q from the local circle of the loop's edge nearest
 * q, positive inside the loop (blend_circle_side). Consecutive pixels of a
 * line walk from the last one's edge; set s->k = -1 to search afresh. */
double blend_nearest_side(blend_nearest *s, blend_pt q);

/* blend_plan_build_with and flags (BLEND_PLAN_*). */
db_status blend_plan_build_flags(const blend_channel *ch, blend_plan *p, db_error *err,
                                 int max_width, int flags);

/* blend_plan_build_flags that also writes, when fine is not NULL, each band
 * pixel's position t before its 8-bit rounding (in [0, 1]; 0 outer, 1
 * inner, as the plan's q = round(255 t) before the running maximum and the
 * table) into fine[j * w + i] at its raster pixel (i, j); the other pixels
 * of the w x h fine are left as they were. The plan is the same bits
 * either way (docs/algorithm.md section 11, "Fine positions where bands
 * overlap"). */
db_status blend_plan_build_fine(const blend_channel *ch, blend_plan *p, db_error *err,
                                int max_width, int flags, float *fine);

#endif
