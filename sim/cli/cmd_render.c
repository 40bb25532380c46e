/*
 * sim/cli/cmd_render.c — `domeblend render`: blend a scene into emulated
 * boards through the driver, dump video memory as PNG, show the multiplier
 * output, the dome and the seam, and print the figures (docs/cli.md,
 * "render").
 */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hw/trace.h"
#include "hw/vmb.h"
#include "sim/io/atomic.h"
#include "sim/cli/cmd.h"
#include "sim/optics/reference.h"
#include "sim/optics/seam.h"
#include "sim/optics/pattern.h"
#include "sim/io/png.h"
#include "sim/rig/render.h"

typedef struct {
    const char *scene, *dir, *trace, *input, *from;
    int json;
    int poke, gain;         /* drv_poke_names, render_gain_names */
    int method;             /* scene_method_names; -1: the scene's */
    double timing[2];       /* IO_US, FILL_PX_US; -1: the board's default */
    render_opts o;          /* from the above */
} render_args;

static const opts_opt render_opts_table[] = {
    {OPTS_POS("SCENE", render_args, scene)},
    /* .needs: the wording of this message before the table (docs/errors.md). */
    {OPTS_STRING_OPT("-o", "DIR", render_args, dir,
                     "output folder, created if missing (default out)"),
     .needs = "a value"},
    {OPTS_NAME_OPT("--poke", NULL, drv_poke_names, render_args, poke,
                   "how the driver writes runs (default span)")},
    {OPTS_NAME_OPT("--method", "M", scene_method_names, render_args, method,
                   "overrides the scene's method")},
    {OPTS_NAME_OPT("--gain", NULL, render_gain_names, render_args, gain,
                   "where the gain lives (default memory)")},
    {OPTS_STRING_OPT("--trace", "FILE", render_args, trace,
                     "write the bus trace of the whole run to FILE")},
    {OPTS_STRING_OPT("--input", "PNG|pattern", render_args, input,
                     "multiplier input: writes DIR/NAME.out.png")},
    {OPTS_STRING_OPT("--from", "OLD_SCENE", render_args, from,
                     "blend OLD_SCENE first, then SCENE incrementally")},
    {OPTS_DOUBLES_OPT("--timing", "IO_US,FILL_PX_US", render_args, timing, 0, 1e6,
                      "ISA time model: us per access, per FILL pixel (default 1,0.1)")},
    {OPTS_FLAG_OPT("--json", render_args, json, "the figures as one JSON object")},
};

const opts_spec cmd_render_spec = OPTS_SPEC(
    "render", render_opts_table,
    "Blends every channel of SCENE into emulated blend boards and writes DIR/NAME.png\n"
    "(video memory, palette PNG), DIR/NAME.out.png with --input, DIR/dome.png and\n"
    "DIR/seam.png when two or more channels carry projector models. DIR (default out)\n"
    "is created if its parent exists. Prints one line of figures per channel (docs/cli.md).\n");

/* OPTS_GO_ON with *a filled, or the exit status (help, a bad option). */
static int parse_args(int argc, char **argv, render_args *a)
{
    memset(a, 0, sizeof *a);
    a->dir = "out";
    a->poke = DRV_POKE_SPAN;
    a->gain = GAIN_IN_MEMORY;
    a->method = -1;
    a->timing[0] = a->timing[1] = -1;
    int rc = opts_parse(&cmd_render_spec, argc, argv, a);
    if (rc != OPTS_GO_ON)
        return rc;
    a->o.poke = (drv_poke_mode)a->poke;
    a->o.gain = (render_gain)a->gain;
    if (a->method >= 0) {
        a->o.method = (blend_method)a->method;
        a->o.override_method = 1;
    }
    if (a->timing[0] >= 0) {
        a->o.timing = (gc_timing){a->timing[0], a->timing[1]};
        a->o.has_timing = 1;
    }
    return OPTS_GO_ON;
}

/* Reads a user image for --input and checks it against the raster, before
 * any work: rgb gets w*h*3 bytes (free()). */
static int read_input(const char *path, const scene *s, uint8_t **rgb)
{
    pngio_image img;
    char err[320];
    if (pngio_read(path, &img, err, sizeof err) != 0) {
        cli_error("%s", err);
        return EXIT_BAD_INPUT;
    }
    int rc = EXIT_OK;
    size_t npx = (size_t)s->w * (size_t)s->h;
    if (img.w != s->w || img.h != s->h) {
        cli_error("%s: %dx%d, but the scene's raster is %dx%d", path, img.w, img.h, s->w, s->h);
        rc = EXIT_BAD_INPUT;
    } else if (!(*rgb = malloc(npx * 3))) {
        cli_error("%s: out of memory", path);
        rc = EXIT_IO;
    } else if (img.rgb) {
        memcpy(*rgb, img.rgb, npx * 3);
    } else {
        for (size_t p = 0; p < npx; p++) {
            gc_rgb q = img.pal[img.idx[p]];
            (*rgb)[3 * p] = q.r;
            (*rgb)[3 * p + 1] = q.g;
            (*rgb)[3 * p + 2] = q.b;
        }
    }
    pngio_image_free(&img);
    return rc;
}

typedef struct {
    int has_ref;
    dome_error e;
} channel_ref;

/* Prints a write error of a file in the staging folder under the name the
 * user asked for: "out/A.png: ...", not "out/.domeblend-stage.XXXXXX/A.png". */
static void output_error(const render_args *a, const char *stage, const char *what,
                         const char *err)
{
    size_t n = strlen(stage);
    if (strncmp(err, stage, n) == 0 && err[n] == '/')
        cli_error("%s%s%s", what, a->dir, err + n);
    else
        cli_error("%s%s", what, err);
}

/* Writes every output into dir (the staging folder) and measures the
 * reference figures. input: the user image, or NULL for the pattern. */
static int write_outputs(const render_args *a, const char *dir, const uint8_t *input,
                         const scene *s, render_rig *r, channel_ref *ref, int *has_dome,
                         double *seam_dev)
{
    char path[4096], err[256];
    size_t npx = (size_t)s->w * (size_t)s->h;
    for (int c = 0; c < s->nch; c++) {
        snprintf(path, sizeof path, "%s/%s.png", dir, s->ch[c].name);
        if (pngio_write_indexed(path, s->w, s->h, r->gc[c].vmem, r->gc[c].pal, err, sizeof err) != 0) {
            output_error(a, dir, "", err);
            return EXIT_IO;
        }
    }
    if (a->input) {
        uint8_t *rgb = malloc(npx * 3);
        if (!rgb) {
            cli_error("out of memory for the input image");
            return EXIT_IO;
        }
        for (int c = 0; c < s->nch; c++) {
            if (input)
                memcpy(rgb, input, npx * 3);
            else
                dome_pattern(s, c, rgb);
            vmb_multiply(&r->gc[c], rgb, rgb);
            snprintf(path, sizeof path, "%s/%s.out.png", dir, s->ch[c].name);
            if (pngio_write_rgb(path, s->w, s->h, rgb, err, sizeof err) != 0) {
                output_error(a, dir, "", err);
                free(rgb);
                return EXIT_IO;
            }
        }
        free(rgb);
    }
    /* The reference, where the scene has the model for it. */
    uint8_t lut[256];
    render_gain_lut(s, &a->o, lut);
    float *kref = NULL;
    uint8_t *levels = NULL;
    int nproj = 0;
    for (int c = 0; c < s->nch; c++) {
        ref[c].has_ref = 0;
        if (!s->ch[c].proj.present)
            continue;
        nproj++;
        if (!kref)
            kref = malloc(npx * sizeof *kref);
        if (!levels)
            levels = malloc(npx);
        if (!kref || !levels) {
            free(kref);
            free(levels);
            cli_error("out of memory for the reference");
            return EXIT_IO;
        }
        if (dome_reference(s, c, kref) != 0)
            continue;
        for (size_t p = 0; p < npx; p++)
            levels[p] = lut[r->gc[c].vmem[p]];
        dome_measure_error(levels, kref, s->w, s->h, s->kmax, &ref[c].e);
        ref[c].has_ref = 1;
    }
    free(kref);
    free(levels);
    *has_dome = 0;
    if (nproj >= 2) {
        dome_view_input in[SCENE_MAX_CHANNELS];
        for (int c = 0; c < s->nch; c++)
            in[c] = (dome_view_input){s->w, s->h, r->gc[c].vmem, r->gc[c].pal};
        char dome_png[4096], seam_png[4096];
        snprintf(dome_png, sizeof dome_png, "%s/dome.png", dir);
        snprintf(seam_png, sizeof seam_png, "%s/seam.png", dir);
        if (dome_seam(s, in, seam_dev, dome_png, seam_png, err, sizeof err) != 0) {
            output_error(a, dir, "dome view: ", err);
            return EXIT_IO;
        }
        *has_dome = 1;
    }
    return EXIT_OK;
}

static void print_figures(const render_args *a, const scene *s, const render_rig *r,
                          const channel_ref *ref, int has_dome, double seam_dev)
{
    if (a->json)
        printf("{\"channels\":[");
    for (int c = 0; c < s->nch; c++) {
        const render_figures *f = &r->fig[c];
        blend_method m = a->o.override_method ? a->o.method : s->method;
        const char *fmt_s = a->json ? "%s\"%s\":\"%s\"" : "%s%s=%s";
        const char *fmt_u = a->json ? "%s\"%s\":%llu" : "%s%s=%llu";
        const char *fmt_f = a->json ? "%s\"%s\":%.3f" : "%s%s=%.3f";
        const char *sep = a->json ? "," : " ";
        if (a->json)
            printf("%s{", c ? "," : "");
        printf(fmt_s, "", "channel", s->ch[c].name);
        char port[16];
        snprintf(port, sizeof port, "0x%03X", scene_channel_port(s, c));
        printf(fmt_s, sep, "port", port);
        printf(fmt_s, sep, "method", scene_method_name(m));
        printf(fmt_s, sep, "ramp", scene_ramp_name(s->ramp.kind));
        printf(fmt_s, sep, "poke", drv_poke_name(a->o.poke));
        printf(fmt_u, sep, "band_px", (unsigned long long)f->band_px);
        printf(fmt_u, sep, "eval_px", (unsigned long long)f->plan.eval_px);
        printf(fmt_u, sep, "runs", (unsigned long long)f->plan.runs);
        printf(fmt_u, sep, "runs_written", (unsigned long long)f->cost.runs_written);
        printf(fmt_u, sep, "runs_skipped", (unsigned long long)f->cost.runs_skipped);
        printf(fmt_u, sep, "bus_writes", (unsigned long long)f->cost.bus_writes);
        printf(fmt_u, sep, "span_fills", (unsigned long long)f->cost.span_fills);
        printf(fmt_u, sep, "pixels_poked", (unsigned long long)f->cost.pixels_poked);
        printf(fmt_f, sep, "isa_ms", f->cost.isa_us / 1000.0);
        printf(fmt_f, sep, "plan_us", f->plan_us);
        printf(fmt_f, sep, "fill_us", f->fill_us);
        printf(fmt_f, sep, "bus_us", f->bus_us);
        if (ref[c].has_ref) {
            printf(fmt_f, sep, "max_err", ref[c].e.max_err);
            printf(fmt_f, sep, "rms_err", ref[c].e.rms_err);
            printf(fmt_f, sep, "over1_pct", ref[c].e.over1_pct);
        }
        printf(a->json ? "}" : "\n");
    }
    if (a->json) {
        printf("]");
        if (has_dome)
            printf(",\"dome\":{\"seam_dev_pct\":%.3f}", seam_dev);
        printf("}\n");
    } else if (has_dome) {
        printf("dome seam_dev_pct=%.3f\n", seam_dev);
    }
}

/* Opens the trace (atomically) and writes its head. */
static int open_trace(const render_args *a, const scene *s, atomic_file *af)
{
    char err[256];
    if (atomic_open(af, a->trace, err, sizeof err) != 0) {
        cli_error("%s", err);
        return EXIT_IO;
    }
    trace_board_decl decl[SCENE_MAX_CHANNELS];
    for (int c = 0; c < s->nch; c++) {
        memset(&decl[c], 0, sizeof decl[c]);
        snprintf(decl[c].name, sizeof decl[c].name, "%s", s->ch[c].name);
        decl[c].base = (uint16_t)scene_channel_port(s, c);
        decl[c].w = s->w;
        decl[c].h = s->h;
    }
    if (trace_write_head(af->f, decl, s->nch) != 0) {
        atomic_abort(af);
        cli_error("%s: %s", a->trace, strerror(errno));
        return EXIT_IO;
    }
    return EXIT_OK;
}

/* The old scene must seat on the same boards as the new one. */
static int same_boards(const scene *a, const scene *b)
{
    if (a->w != b->w || a->h != b->h || a->nch != b->nch)
        return 0;
    for (int c = 0; c < a->nch; c++)
        if (strcmp(a->ch[c].name, b->ch[c].name) != 0
            || scene_channel_port(a, c) != scene_channel_port(b, c))
            return 0;
    return 1;
}

/* A scene whose geometry gives no plan is bad input; running out of memory
 * while planning is not the scene's fault (docs/cli.md, exit status 3). */
static int blend_exit(int render_blend_rc)
{
    return render_blend_rc == RENDER_FAIL_INPUT ? EXIT_BAD_INPUT : EXIT_IO;
}

static int run(const render_args *a, const scene *s, const scene *old)
{
    char err[320];
    if (cli_make_dir(a->dir) != 0)
        return EXIT_IO;
    uint8_t *input = NULL;
    if (a->input && strcmp(a->input, "pattern") != 0) {
        int rc = read_input(a->input, s, &input);
        if (rc != EXIT_OK)
            return rc;
    }
    atomic_file trace;
    render_opts o = a->o;
    if (a->trace) {
        int rc = open_trace(a, s, &trace);
        if (rc != EXIT_OK) {
            free(input);
            return rc;
        }
        o.trace = trace.f;
    }
    render_rig r;
    atomic_dir stage;
    stage.stage[0] = '\0';
    int rc = EXIT_OK, brc;
    if (render_rig_open(&r, s, &o, err, sizeof err) != 0) {
        cli_error("%s", err);
        rc = EXIT_IO;
    } else if (old && (brc = render_blend(&r, old, &o, 0, err, sizeof err)) != 0) {
        cli_error("%s: %s", a->from, err);
        rc = blend_exit(brc);
    } else if ((brc = render_blend(&r, s, &o, old != NULL, err, sizeof err)) != 0) {
        cli_error("%s: %s", a->scene, err);
        rc = blend_exit(brc);
    } else if (atomic_dir_open(&stage, a->dir, err, sizeof err) != 0) {
        cli_error("%s", err);
        rc = EXIT_IO;
    }
    channel_ref ref[SCENE_MAX_CHANNELS];
    int has_dome = 0;
    double seam_dev = 0;
    if (rc == EXIT_OK)
        rc = write_outputs(a, atomic_dir_stage(&stage), input, s, &r, ref, &has_dome, &seam_dev);
    /* All or nothing: the trace and the outputs land together. */
    if (rc == EXIT_OK && a->trace && atomic_commit(&trace, err, sizeof err) != 0) {
        cli_error("%s", err);
        rc = EXIT_IO;
    } else if (rc != EXIT_OK && a->trace) {
        atomic_abort(&trace);
    }
    if (rc == EXIT_OK && atomic_dir_commit(&stage, err, sizeof err) != 0) {
        cli_error("%s", err);
        rc = EXIT_IO;
    }
    atomic_dir_abort(&stage);
    if (rc == EXIT_OK)
        print_figures(a, s, &r, ref, has_dome, seam_dev);
    render_rig_close(&r);
    free(input);
    return rc;
}

int cmd_render(int argc, char **argv)
{
    render_args a;
    int rc = parse_args(argc, argv, &a);
    if (rc != OPTS_GO_ON)
        return rc;
    scene s, old;
    rc = cli_load_scene(a.scene, &s);
    if (rc != EXIT_OK)
        return rc;
    if (a.from) {
        rc = cli_load_scene(a.from, &old);
        if (rc != EXIT_OK) {
            scene_free(&s);
            return rc;
        }
        if (!same_boards(&old, &s)) {
            cli_error("%s: --from %s: the scenes must have the same raster and channels", a.scene, a.from);
            scene_free(&old);
            scene_free(&s);
            return EXIT_BAD_INPUT;
        }
    }
    rc = run(&a, &s, a.from ? &old : NULL);
    if (a.from)
        scene_free(&old);
    scene_free(&s);
    return rc;
}
