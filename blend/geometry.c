/*
 * blend/geometry.c — the local geometry of the thesis: imaginary boundary
 * points (Figure 8), the circle through three boundary points (Figure 14,
 * eq. (1)), the average circle (Figures 16B, 17), the crossing of a raster
 * line with a circle, and X_mid on a separating segment (eq. (2)).
 */
#include <math.h>

#include "blend/internal.h"

/* Three points count as collinear when the sine of the angle they make at
 * the first is below this: the radius would exceed ~1e9 chord lengths and
 * X_C - sqrt(r^2 - dy^2) would lose every digit to cancellation. */
#define COLLINEAR_SIN 1e-9

blend_pt blend_imaginary_point(blend_pt c, blend_pt a)
{
    /* Thesis "Perceived Blending Region": the vector from the existing
     * boundary point to its centerline point, doubled, added to it. */
    return (blend_pt){2.0 * c.x - a.x, 2.0 * c.y - a.y};
}

static int pt_less(blend_pt a, blend_pt b)
{
    return a.x < b.x || (a.x == b.x && a.y < b.y);
}

static int pt_eq(blend_pt a, blend_pt b)
{
    return a.x == b.x && a.y == b.y;
}

int blend_circle3(blend_pt p1, blend_pt p2, blend_pt p3, blend_circle *c)
{
    if (pt_eq(p1, p2) || pt_eq(p2, p3) || pt_eq(p1, p3))
        return -1;
    /* Canonical order: the same three points give bit-identical circles
     * whatever order a loop visits them in (mirror symmetry of the plan). */
    blend_pt q[3] = {p1, p2, p3}, t;
    for (int a = 0; a < 2; a++)
        for (int b = 0; b < 2 - a; b++)
            if (pt_less(q[b + 1], q[b])) { t = q[b]; q[b] = q[b + 1]; q[b + 1] = t; }
    /* Perpendicular bisectors of P1P2 and P1P3, relative to P1 for
     * precision. */
    double bx = q[1].x - q[0].x, by = q[1].y - q[0].y;
    double cx = q[2].x - q[0].x, cy = q[2].y - q[0].y;
    double cross = bx * cy - by * cx;
    *c = (blend_circle){0};
    if (fabs(cross) <= COLLINEAR_SIN * hypot(bx, by) * hypot(cx, cy)) {
        c->is_line = 1;
        c->p0 = q[0];
        c->dir = (blend_pt){cx, cy};
        return 1;
    }
    double b2 = bx * bx + by * by, c2 = cx * cx + cy * cy;
    double ux = (cy * b2 - by * c2) / (2.0 * cross);
    double uy = (bx * c2 - cx * b2) / (2.0 * cross);
    c->xc = q[0].x + ux;
    c->yc = q[0].y + uy;
    c->r = hypot(ux, uy);
    return 0;
}

blend_circle blend_circle_average(const blend_circle *a, const blend_circle *b)
{
    if (a->is_line)
        return *a;
    if (b->is_line)
        return *b;
    /* Thesis "The Average Circle": centre and radius averaged. */
    return (blend_circle){0, (a->xc + b->xc) / 2.0, (a->yc + b->yc) / 2.0,
                          (a->r + b->r) / 2.0, {0, 0}, {0, 0}};
}

int blend_circle_cross(const blend_circle *c, int axis, double v,
                       double hint, double *out)
{
    if (c->is_line) {
        /* axis 0: y = v, solve for x; axis 1: x = v, solve for y. */
        double du = axis ? c->dir.x : c->dir.y, dw = axis ? c->dir.y : c->dir.x;
        double u0 = axis ? c->p0.x : c->p0.y, w0 = axis ? c->p0.y : c->p0.x;
        if (fabs(du) <= 1e-12 * (fabs(du) + fabs(dw))) {
            *out = isfinite(hint) ? hint : w0;  /* parallel: no crossing */
            return 1;
        }
        *out = w0 + (v - u0) * dw / du;
        return 0;
    }
    double uc = axis ? c->xc : c->yc, wc = axis ? c->yc : c->xc;
    double d = fabs(v - uc);
    /* (r - d)(r + d) keeps the digits that r^2 - d^2 loses near tangency. */
    double disc = (c->r - d) * (c->r + d);
    if (!(disc >= 0.0)) {
        *out = wc;      /* the tangent point: nearest approach */
        return 1;
    }
    double s = sqrt(disc);
    /* An infinite hint asks for a side (blend_arc_cross, which root): both
     * distances to it are infinite, so it is not compared. */
    if (isinf(hint))
        *out = hint > 0.0 ? wc + s : wc - s;
    else
        *out = fabs(wc - s - hint) <= fabs(wc + s - hint) ? wc - s : wc + s;
    return 0;
}

int blend_circle_left_x(const blend_circle *c, double y, double *x)
{
    /* The left root is the root nearest -infinity. */
    return blend_circle_cross(c, 0, y, -INFINITY, x);
}

double blend_circle_side(const blend_circle *c, blend_pt p, blend_pt at,
                         blend_pt nrm)
{
    if (c->is_line) {
        double nx = -c->dir.y, ny = c->dir.x, len = hypot(nx, ny);
        if (!(len > 0.0))
            return nrm.x * (p.x - at.x) + nrm.y * (p.y - at.y);
        if (nx * nrm.x + ny * nrm.y < 0.0) { nx = -nx; ny = -ny; }
        return (nx * (p.x - c->p0.x) + ny * (p.y - c->p0.y)) / len;
    }
    /* The inside of the circle is the positive side iff its centre lies
     * the way nrm points from the arc. sqrt, not hypot: coordinates are
     * bounded (1e7), and this runs per band pixel. */
    double ex = p.x - c->xc, ey = p.y - c->yc;
    double inside = c->r - sqrt(ex * ex + ey * ey);
    return nrm.x * (c->xc - at.x) + nrm.y * (c->yc - at.y) >= 0.0 ? inside : -inside;
}

int blend_xmid(blend_pt o, blend_pt i, double yj, double *xmid)
{
    int kase;
    if (o.y > yj && yj > i.y)
        kase = 2;
    else if (o.y < yj && yj < i.y)
        kase = 3;
    else
        return 0;       /* not crossed, or horizontal (o.y == i.y) */
    /* Eq. (2) solved for X: X = X*_O + (Yj - Y*_O) / m, written without
     * dividing by m, so a vertical segment (X*_O == X*_I) gives X*_O. */
    *xmid = o.x + (yj - o.y) * (o.x - i.x) / (o.y - i.y);
    return kase;
}

double blend_loop_area2(const blend_pt *p, int n)
{
    double a = 0.0;
    for (int k = 0; k < n; k++) {
        const blend_pt *u = &p[k], *v = &p[(k + 1) % n];
        a += (u->x - p[0].x) * (v->y - p[0].y) - (v->x - p[0].x) * (u->y - p[0].y);
    }
    return a;
}
