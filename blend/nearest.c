/* SPDX-License-Identifier: MIT */
/*
 * blend/nearest.c — the normal method's distances to the boundary nearest
 * each pixel (docs/algorithm.md section 11, "How a hole is planned:
 * octants, and the nearest edges"): the signed distance to the local
 * circle of the loop's edge closest to the pixel, rather than of the edge
 * its line crosses. A hole's ring seen obliquely by a hemisphere is two
 * non-concentric ovals: a line crosses them at points far along the ring
 * from the pixel, where the local circles no longer fit the boundary the
 * pixel is near.
 */
#include <math.h>

#include "blend/internal.h"

/* Squared distance of q from segment a-b. */
static double seg_d2(blend_pt q, blend_pt a, blend_pt b)
{
    double dx = b.x - a.x, dy = b.y - a.y, l2 = dx * dx + dy * dy;
    double u = l2 > 0.0 ? ((q.x - a.x) * dx + (q.y - a.y) * dy) / l2 : 0.0;
    u = u < 0.0 ? 0.0 : u > 1.0 ? 1.0 : u;
    double ex = q.x - a.x - u * dx, ey = q.y - a.y - u * dy;
    return ex * ex + ey * ey;
}

void blend_nearest_init(blend_nearest *s, const blend_pt *p, int n, blend_circle *cbuf,
                        double orient)
{
    s->p = p;
    s->n = n;
    s->c = cbuf;
    s->orient = orient;
    s->k = -1;
    for (int k = 0; k < n; k++)
        blend_local_circle(p, n, k, &cbuf[k]);
}

static double edge_d2(const blend_nearest *s, int k, blend_pt q)
{
    return seg_d2(q, s->p[k], s->p[blend_next(k, s->n)]);
}

double blend_nearest_side(blend_nearest *s, blend_pt q)
{
    int n = s->n, k = s->k;
    if (k < 0) {
        /* The line's first pixel: every edge. */
        double best = INFINITY;
        for (int j = 0; j < n; j++) {
            double d = edge_d2(s, j, q);
            if (d < best) {
                best = d;
                k = j;
            }
        }
    } else {
        /* The next pixel's nearest edge is the last one's or a neighbour:
         * walk while a neighbour is nearer (at most once round). */
        double d = edge_d2(s, k, q);
        for (int step = 0; step < n; step++) {
            int kp = k > 0 ? k - 1 : n - 1, kn = blend_next(k, n);
            double dp = edge_d2(s, kp, q), dn = edge_d2(s, kn, q);
            if (dp < d && dp <= dn) {
                k = kp;
                d = dp;
            } else if (dn < d) {
                k = kn;
                d = dn;
            } else {
                break;
            }
        }
    }
    s->k = k;
    blend_pt a = s->p[k], e = s->p[blend_next(k, n)];
    blend_pt nrm = {-(e.y - a.y) * s->orient, (e.x - a.x) * s->orient};
    return blend_circle_side(&s->c[k], q, a, nrm);
}
