/*
 * blend/raster.c — the direct fill: a plan written straight into a byte
 * buffer (docs/algorithm.md: "rasterizable straight into a byte buffer, the fast
 * path, and the oracle" the driver's bus paths are compared with).
 */
#include "blend/blend.h"

#include <stddef.h>
#include <stdint.h>
#include <string.h>

/* A constant stretch not yet written, so that adjacent stretches of one
 * value become one memset: the display spans of the left and right
 * quadrants meet at the centre column, and wholly masked rows follow each
 * other in memory. Few long stores instead of many short ones (short
 * memsets go through the cache line by line, long ones stream). */
typedef struct {
    uint8_t *at;
    size_t len;
    uint8_t value;
} pending_fill;

static void pending_flush(pending_fill *f)
{
    if (f->len)
        memset(f->at, f->value, f->len);
    f->len = 0;
}

static void pending_add(pending_fill *f, uint8_t *at, size_t len, uint8_t value)
{
    if (f->len && f->at + f->len == at && f->value == value) {
        f->len += len;
        return;
    }
    pending_flush(f);
    *f = (pending_fill){at, len, value};
}

/* A run of a row region on its raster row: a constant stretch, or the
 * ramp's levels copied (reversed in mirrored regions). */
static void write_row_run(const blend_plan *p, const blend_region *g,
                          int32_t ys, const blend_run *r, uint8_t *vmem, pending_fill *f)
{
    int32_t i0, j0;
    size_t len = (size_t)(r->x1 - r->x0 + 1);
    blend_region_to_raster(g, r->x0, ys, &i0, &j0);
    uint8_t *row = vmem + (size_t)j0 * (size_t)p->w;
    if (r->kind == BLEND_RUN_CONST) {
        pending_add(f, row + (g->sx > 0 ? (size_t)i0 : (size_t)i0 - (len - 1)), len, r->value);
        return;
    }
    pending_flush(f);
    /* Only a ramp run points into vals (which a plan without a band may
     * not even have allocated). */
    const uint8_t *src = p->vals + r->vals;
    if (g->sx > 0)
        memcpy(row + i0, src, len);
    else
        for (size_t k = 0; k < len; k++)
            row[i0 - (int32_t)k] = src[k];
}

/* A transposed region's lines are raster columns. Writing them one by one
 * strides a whole row per pixel; instead a block of adjacent lines walks
 * down together, so each raster row receives a contiguous piece. */
#define COLUMN_BLOCK 64
static void write_columns(const blend_plan *p, const blend_region *g,
                          uint8_t *vmem)
{
    size_t q[COLUMN_BLOCK], qend[COLUMN_BLOCK], w = (size_t)p->w;
    for (int32_t l0 = 0; l0 < g->nlines; l0 += COLUMN_BLOCK) {
        int nb = g->nlines - l0 < COLUMN_BLOCK ? g->nlines - l0 : COLUMN_BLOCK;
        int32_t end = 0;
        for (int b = 0; b < nb; b++) {
            size_t L = g->line0 + (size_t)(l0 + b);
            q[b] = p->line_start[L];
            qend[b] = p->line_start[L + 1];
            if (qend[b] > q[b] && p->runs[qend[b] - 1].x1 + 1 > end)
                end = p->runs[qend[b] - 1].x1 + 1;
        }
        for (int32_t xs = 0; xs < end; xs++) {
            int32_t i0, j;
            blend_region_to_raster(g, xs, l0, &i0, &j);
            uint8_t *row = vmem + (size_t)j * w;   /* line l0 + b: i0 + sx b */
            for (int b = 0; b < nb; b++) {
                if (q[b] == qend[b])
                    continue;
                const blend_run *r = &p->runs[q[b]];
                if (xs < r->x0)
                    continue;
                row[i0 + g->sx * b] = r->kind == BLEND_RUN_CONST
                    ? r->value : p->vals[r->vals + (size_t)(xs - r->x0)];
                if (xs == r->x1)
                    q[b]++;
            }
        }
    }
}

/* Leftmost raster column of a row region. */
static int32_t region_left(const blend_region *g)
{
    return g->sx > 0 ? g->ox : g->ox - (g->width - 1);
}

void blend_plan_rasterize(const blend_plan *p, uint8_t *vmem)
{
    /* Row regions in raster order along a row: regions sharing a row never
     * overlap (exact cover), so ordering them by their left column orders
     * their pixels. */
    int rows[BLEND_MAX_REGIONS], n = 0;
    for (int k = 0; k < p->nregions; k++) {
        const blend_region *g = &p->region[k];
        if (g->transposed) {
            write_columns(p, g, vmem);
            continue;
        }
        int at = n++;
        while (at > 0 && region_left(&p->region[rows[at - 1]]) > region_left(g)) {
            rows[at] = rows[at - 1];
            at--;
        }
        rows[at] = k;
    }
    /* Raster row by raster row, each line's runs left to right. */
    pending_fill f = {NULL, 0, 0};
    for (int32_t j = 0; j < p->h; j++)
        for (int q = 0; q < n; q++) {
            const blend_region *g = &p->region[rows[q]];
            int32_t ys = (j - g->oy) * g->sy;
            if (ys < 0 || ys >= g->nlines)
                continue;
            size_t L = g->line0 + (size_t)ys, a = p->line_start[L], b = p->line_start[L + 1];
            for (size_t m = 0; m < b - a; m++)
                write_row_run(p, g, ys, &p->runs[g->sx > 0 ? a + m : b - 1 - m], vmem, &f);
        }
    pending_flush(&f);
}
