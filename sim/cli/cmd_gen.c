/* sim/cli/cmd_gen.c — `domeblend gen` (docs/cli.md): options, then the scene of sim/optics/scenegen.h. */
#include <stdio.h>
#include <string.h>

#include "sim/cli/cmd.h"
#include "sim/io/atomic.h"
#include "sim/optics/scenegen.h"

static const char gen_usage[] =
    "usage: domeblend gen [--raster N] [--fov DEG] [--radius PX] [--band DEG] [--step DEG]\n"
    "                     [--offset X,Y,Z] [--tilt DEG] [--drift DX,DY,ROT] [--stale]\n"
    "                     [-o SCENE]\n"
    "\n"
    "Writes a two-channel dome scene with ground-truth projector models (the\n"
    "2E6 layout): channel A (port 0x300) looks up and shows latitudes > 0,\n"
    "channel B (port 0x310) looks down; indicators every STEP degrees of\n"
    "azimuth on the seam, associated ones alternately at +-BAND/2.\n"
    "\n"
    "  --raster N          raster N x N (default 1024)\n"
    "  --fov DEG           f-theta lens field (default 183)\n"
    "  --radius PX         raster radius of the field's rim (default 0.48 N)\n"
    "  --band DEG          blend band width on the dome (default 3)\n"
    "  --step DEG          indicator spacing in azimuth (default 10)\n"
    "  --offset X,Y,Z      channel A at +offset, B at -offset (dome radii)\n"
    "  --tilt DEG          both lens axes tilted from vertical toward azimuth 0\n"
    "  --drift DX,DY,ROT   channel A's light-valve drift: px, px, degrees\n"
    "  --stale             indicators as measured before the drift\n"
    "  -o SCENE            write SCENE (whole or not at all); default stdout\n"
    "\n"
    "See docs/dome-model.md.\n";

/* EXIT_OK, or EXIT_BAD_INPUT with a message; *help set for --help. */
static int gen_parse_args(int argc, char **argv, dome_gen_opts *o, const char **out, int *help)
{
    *out = NULL;
    *help = 0;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            *help = 1;
            return EXIT_OK;
        }
        if (!strcmp(a, "--stale")) {
            o->stale = 1;
            continue;
        }
        static const char *const with_value[] = {"--raster", "--fov",  "--radius", "--band",
                                                 "--step",   "--offset", "--tilt", "--drift",
                                                 "-o"};
        size_t k = 0, nk = sizeof with_value / sizeof with_value[0];
        while (k < nk && strcmp(a, with_value[k]) != 0)
            k++;
        if (k == nk) {
            cli_error("gen: unknown %s '%s' (see domeblend gen --help)",
                      a[0] == '-' ? "option" : "argument", a);
            return EXIT_BAD_INPUT;
        }
        if (i + 1 >= argc) {
            cli_error("gen: %s needs a value", a);
            return EXIT_BAD_INPUT;
        }
        const char *v = argv[++i];
        long n;
        int rc = 0;
        switch (k) {
        case 0:
            rc = cli_parse_int(a, v, 2, BLEND_MAX_DIM, &n);
            o->raster = (int)n;
            break;
        case 1: rc = cli_parse_double(a, v, 1.0, 359.999999, &o->fov); break;
        case 2: rc = cli_parse_double(a, v, 1e-6, 1e6, &o->radius); break;
        case 3: rc = cli_parse_double(a, v, 1e-6, 89.999999, &o->band); break;
        case 4: rc = cli_parse_double(a, v, 360.0 / SCENE_MAX_ROWS, 90.0, &o->step); break;
        case 5: rc = cli_parse_doubles("gen", a, v, 3, "three numbers A,B,C", -0.999999, 0.999999, o->offset); break;
        case 6: rc = cli_parse_double(a, v, -89.999999, 89.999999, &o->tilt); break;
        case 7: rc = cli_parse_doubles("gen", a, v, 3, "three numbers A,B,C", -1e5, 1e5, o->drift); break;
        default: *out = v; break;
        }
        if (rc != 0)
            return EXIT_BAD_INPUT;
    }
    return EXIT_OK;
}

int cmd_gen(int argc, char **argv)
{
    dome_gen_opts o;
    const char *out;
    int help;
    char err[512];
    dome_gen_defaults(&o);
    int rc = gen_parse_args(argc, argv, &o, &out, &help);
    if (rc != EXIT_OK)
        return rc;
    if (help) {
        fputs(gen_usage, stdout);
        return EXIT_OK;
    }
    /* Option values that pass one by one may still fail together (|offset|,
     * the drift rotation): a usage error, before any file is touched. */
    if (dome_gen_validate(&o, err, sizeof err) != 0) {
        cli_error("gen: %s", err);
        return EXIT_BAD_INPUT;
    }
    if (!out) {
        if (dome_gen_write(&o, stdout, err, sizeof err) != 0) {
            cli_error("gen: stdout: %s", err);
            return EXIT_IO;
        }
        return EXIT_OK;
    }
    atomic_file af;
    db_error e;
    if (atomic_open(&af, out, &e) != DB_OK)
        return cli_fail("gen", &e);
    if (dome_gen_write(&o, af.f, err, sizeof err) != 0) {
        atomic_abort(&af);
        cli_error("gen: %s: %s", out, err);
        return EXIT_IO;
    }
    if (atomic_commit(&af, &e) != DB_OK)
        return cli_fail("gen", &e);
    return EXIT_OK;
}
