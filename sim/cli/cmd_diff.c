/*
 * sim/cli/cmd_diff.c — `domeblend diff A.png B.png [-o DIFF.png]`: compares two
 * video memory dumps index by index (docs/cli.md, "diff").
 *
 * The pixel indices decide: they are what the board stores, and the golden
 * model of a replacement board is judged on them. A palette difference is
 * reported on its own line but does not change the exit status, because a
 * dump read back from real hardware often carries a palette that was loaded
 * separately (or not at all).
 */
#include "sim/cli/cmd.h"

#include <stdio.h>
#include <stdlib.h>

#include "sim/io/png.h"

#define DIFF_SHOW_MAX 10    /* coordinate lines printed, first in row order */

typedef struct {
    const char *a, *b, *out;
} diff_args;

static const opts_opt diff_opts_table[] = {
    {OPTS_POS("A.png", diff_args, a)},
    {OPTS_POS("B.png", diff_args, b)},
    {OPTS_STRING_OPT("-o", "DIFF.png", diff_args, out,
                     "write an RGB difference image (see above)"),
     .needs = "a file name"},
};

const opts_spec cmd_diff_spec = OPTS_SPEC(
    "diff", diff_opts_table,
    "Compares two indexed (palette) PNGs of the same size index by index.\n"
    "Prints 'differ=N total=M', then up to 10 lines 'x=.. y=.. a=.. b=..'\n"
    "(the first differing pixels in row order), then 'palette differs at N\n"
    "entries (first: index I)' when the palettes differ. The difference image\n"
    "(-o) shows equal pixels grey at a quarter of their index, differing pixels\n"
    "red, brighter with |a - b|.\n"
    "\n"
    "Exit status: 0 same indices, 1 indices differ (the palette does not\n"
    "count), 2 bad input or usage, 3 the difference image could not be written.\n");

/* Reads path and checks that it is an indexed PNG. CLI_EXIT_OK or CLI_EXIT_BAD_INPUT. */
static int diff_load(const char *path, pngio_image *img)
{
    db_error err;
    pngio_want want = {.indexed = 1};
    if (pngio_read(path, &want, img, &err) != DB_OK)
        return cli_fail(NULL, &err);
    return CLI_EXIT_OK;
}

/* Entries i < max(npal) where one palette lacks i or the colours differ;
 * *first is the lowest such index (-1: none). */
static int diff_palettes(const pngio_image *a, const pngio_image *b, int *first)
{
    int n = a->npal > b->npal ? a->npal : b->npal, count = 0;
    *first = -1;
    for (int i = 0; i < n; i++) {
        const gc_rgb *p = &a->pal[i], *q = &b->pal[i];
        int differ = i >= a->npal || i >= b->npal || p->r != q->r || p->g != q->g || p->b != q->b;
        if (differ && count++ == 0)
            *first = i;
    }
    return count;
}

/* The difference image (docs/cli.md, "diff"): equal pixels grey at index / 4, so the
 * blend stays faintly visible as context; differing pixels red from 128
 * (|a - b| = 1 must still stand out) to 255 (|a - b| = 255). */
static void diff_pixel_rgb(uint8_t a, uint8_t b, uint8_t *rgb)
{
    if (a == b) {
        rgb[0] = rgb[1] = rgb[2] = (uint8_t)(a / 4);
        return;
    }
    unsigned d = a > b ? (unsigned)(a - b) : (unsigned)(b - a);
    rgb[0] = (uint8_t)(128 + (d * 127 + 127) / 255);
    rgb[1] = rgb[2] = 0;
}

/* Writes the difference image. CLI_EXIT_OK or CLI_EXIT_IO. */
static int diff_write_image(const char *path, const pngio_image *a, const pngio_image *b)
{
    size_t npx = (size_t)a->w * (size_t)a->h;
    uint8_t *rgb = malloc(npx * 3);
    if (!rgb) {
        cli_error("%s: out of memory", path);
        return CLI_EXIT_IO;
    }
    for (size_t i = 0; i < npx; i++)
        diff_pixel_rgb(a->idx[i], b->idx[i], rgb + 3 * i);
    db_error err;
    db_status st = pngio_write_rgb(path, a->w, a->h, rgb, NULL, &err);
    free(rgb);
    return st == DB_OK ? CLI_EXIT_OK : cli_fail(NULL, &err);
}

/* Prints the report of two same-size images; returns the number of
 * differing pixels. */
static size_t diff_report(const pngio_image *a, const pngio_image *b)
{
    size_t npx = (size_t)a->w * (size_t)a->h, n = 0;
    for (size_t i = 0; i < npx; i++)
        n += a->idx[i] != b->idx[i];
    printf("differ=%zu total=%zu\n", n, npx);
    size_t shown = 0;
    for (size_t i = 0; i < npx && shown < DIFF_SHOW_MAX && shown < n; i++)
        if (a->idx[i] != b->idx[i]) {
            printf("x=%zu y=%zu a=%u b=%u\n", i % (size_t)a->w, i / (size_t)a->w,
                   a->idx[i], b->idx[i]);
            shown++;
        }
    int first;
    int npal = diff_palettes(a, b, &first);
    if (npal)
        printf("palette differs at %d entries (first: index %d)\n", npal, first);
    return n;
}

int cmd_diff(int argc, char **argv)
{
    diff_args args = {.a = NULL, .b = NULL, .out = NULL};
    int rc = opts_parse(&cmd_diff_spec, argc, argv, &args);
    if (rc != OPTS_GO_ON)
        return rc;
    const char *files[2] = {args.a, args.b}, *out = args.out;
    pngio_image a, b;
    if ((rc = diff_load(files[0], &a)) != CLI_EXIT_OK)
        return rc;
    if ((rc = diff_load(files[1], &b)) != CLI_EXIT_OK) {
        pngio_image_free(&a);
        return rc;
    }
    if (a.w != b.w || a.h != b.h) {
        cli_error("%s: %dx%d but %s: %dx%d", files[0], a.w, a.h, files[1], b.w, b.h);
        rc = CLI_EXIT_BAD_INPUT;
    } else {
        rc = diff_report(&a, &b) ? CLI_EXIT_DIFFERENT : CLI_EXIT_OK;
        if (out) {
            int wrc = diff_write_image(out, &a, &b);
            if (wrc != CLI_EXIT_OK)
                rc = wrc;
        }
    }
    pngio_image_free(&a);
    pngio_image_free(&b);
    return rc;
}
