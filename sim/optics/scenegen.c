/*
 * sim/gen.c — `domeblend gen`: a two-channel dome scene with ground-truth
 * projectors (docs/dome-model.md, "The generated scene"), laid out
 * like the 2E6: two opposite fisheyes whose 183-degree fields overlap in a
 * 3-degree band at the equator (thesis, "Blending Region Definition").
 */
#include "sim/optics/scenegen.h"
#include "sim/optics/projector.h"

#include <math.h>
#include <stdlib.h>
#include <errno.h>
#include <string.h>

#include "sim/io/atomic.h"

#define GEN_RADIUS_SHARE 0.48   /* image circle inside the raster */

void dome_gen_defaults(dome_gen_opts *o)
{
    memset(o, 0, sizeof *o);
    o->raster = 1024;
    o->fov = 183.0;
    o->radius = 0.0;
    o->band = 3.0;
    o->step = 10.0;
}

static double gen_radius(const dome_gen_opts *o)
{
    return o->radius > 0.0 ? o->radius : GEN_RADIUS_SHARE * o->raster;
}

static int gen_rows(const dome_gen_opts *o)
{
    /* Azimuths 0, step, 2 step, ... below 360: a closed loop. */
    return (int)ceil(360.0 / o->step - 1e-9);
}

/* The ranges gen accepts: those of the scene parser, plus a loop of 4 or
 * more rows. 0, or -1 with err. */
static int gen_check(const dome_gen_opts *o, db_error *err)
{
    const char *bad = NULL;
    double off2 = o->offset[0] * o->offset[0] + o->offset[1] * o->offset[1] +
                  o->offset[2] * o->offset[2];
    if (o->raster < 2 || o->raster > BLEND_MAX_DIM)
        bad = "raster must be 2..16384";
    else if (!(o->fov >= 1.0 && o->fov < 360.0))
        bad = "fov must be 1..360 degrees (360 excluded)";
    else if (!(isfinite(o->radius) && gen_radius(o) < 1e6))
        bad = "radius must be a number of pixels below 1e6";
    else if (!(o->band > 0.0 && o->band < 90.0))
        bad = "band must lie strictly between 0 and 90 degrees";
    else if (!(o->step >= 360.0 / SCENE_MAX_ROWS && o->step <= 90.0))
        bad = "step must be 0.087890625..90 degrees (4..4096 rows)";
    else if (!(off2 < 1.0))
        bad = "offset must lie inside the unit dome (|offset| < 1)";
    else if (!(o->tilt > -90.0 && o->tilt < 90.0))
        bad = "tilt must lie strictly between -90 and 90 degrees";
    else if (!(isfinite(o->drift[0]) && isfinite(o->drift[1]) && fabs(o->drift[0]) < 1e6 &&
               fabs(o->drift[1]) < 1e6 && fabs(o->drift[2]) <= 360.0))
        bad = "drift must be DX,DY below 1e6 px and ROT within +-360 degrees";
    if (bad) {
        db_fail(err, DB_ERR_INPUT, 0, NULL, "%s", bad);
        return -1;
    }
    return 0;
}

/* The shortest decimal that reads back as x: the scene reproduces the model
 * bit for bit without printing 491.51999999999998 for 491.52, and in fixed
 * notation where that is exact (10, not 1e+01). */
static void put_num(FILE *f, double x)
{
    char buf[64];
    x = x == 0.0 ? 0.0 : x;     /* no "-0" */
    for (int prec = 0; prec <= 17; prec++) {
        snprintf(buf, sizeof buf, "%.*f", prec, x);
        if (strtod(buf, NULL) == x) {
            fputs(buf, f);
            return;
        }
    }
    fprintf(f, "%.17g", x);     /* tiny or huge: exponent form */
}

/* " KEY v1 v2 ..." (sep between the values: " " in a scene, "," on the
 * command line that the header comment repeats). */
static void put_key(FILE *f, const char *key, const double *v, int n, char sep)
{
    fprintf(f, " %s ", key);
    for (int k = 0; k < n; k++) {
        if (k)
            fputc(sep, f);
        put_num(f, v[k]);
    }
}

/* Channel A looks up, B down; B is A turned over about the y axis, so the
 * tilt turns both axes the same way (toward azimuth 0 at the top) and B's
 * raster is A's mirrored in y (raster right is azimuth 0 in both). */
static void gen_projector(const dome_gen_opts *o, int side, dome_lens *p)
{
    memset(p, 0, sizeof *p);
    p->present = 1;
    p->fov_deg = o->fov;
    p->radius_px = gen_radius(o);
    p->cx = p->cy = o->raster / 2.0;
    for (int k = 0; k < 3; k++)
        p->pos[k] = side * o->offset[k];
    p->aim_az = side > 0 ? 0.0 : 180.0;
    p->aim_el = side * (90.0 - o->tilt);
    if (side > 0)
        for (int k = 0; k < 3; k++)
            p->drift[k] = o->drift[k];
    p->band_deg = o->band;
    p->side = side;
}

static void dome_point(double lat_deg, double az_deg, double v[3])
{
    double cl = cos(lat_deg * DOME_DEG);
    v[0] = cl * cos(az_deg * DOME_DEG);
    v[1] = cl * sin(az_deg * DOME_DEG);
    v[2] = sin(lat_deg * DOME_DEG);
}

/* Angle of dome point v from the lens axis of p, degrees. */
static double off_axis_deg(const dome_projector *p, const double v[3])
{
    double d[3], n = 0, dot = 0;
    for (int k = 0; k < 3; k++) {
        d[k] = v[k] - p->pos[k];
        n += d[k] * d[k];
    }
    n = sqrt(n);
    for (int k = 0; k < 3; k++)
        dot += d[k] / n * p->a[k];
    return acos(dot < -1 ? -1 : dot > 1 ? 1 : dot) / DOME_DEG;
}

/* Every band edge must lie in both lens fields: a band the lens does not
 * show cannot be blended. 0, or -1 with err naming the fov it needs. */
static int gen_fov_check(const dome_gen_opts *o, db_error *err)
{
    for (int side = 1; side >= -1; side -= 2) {
        dome_lens sp;
        dome_projector p;
        gen_projector(o, side, &sp);
        (void)dome_projector_init(&p, &sp);
        double need = 0;
        for (int k = 0; k < gen_rows(o); k++)
            for (int e = -1; e <= 1; e += 2) {
                double v[3];
                dome_point(0.5 * e * o->band, k * o->step, v);
                need = fmax(need, 2 * off_axis_deg(&p, v));
            }
        if (need > o->fov + 1e-9) {
            db_fail(err, DB_ERR_INPUT, 0, NULL,
                    "channel %s: the band leaves the %.6g deg lens field "
                    "(--fov must be at least %.2f)",
                    side > 0 ? "A" : "B", o->fov, ceil(need * 100) / 100);
            return -1;
        }
    }
    return 0;
}

/* All of gen's checks: each value, then how they fit together. */
db_status dome_gen_validate(const dome_gen_opts *o, db_error *err)
{
    return gen_check(o, err) != 0 || gen_fov_check(o, err) != 0 ? DB_ERR_INPUT : DB_OK;
}

/* One channel block. The indicators are the perceived raster positions of
 * the dome marks (thesis Figure 7): through the drifted model, or with
 * o->stale through the model before the drift while the projector line
 * keeps it. 0, or -1 with err (out of memory). */
static int gen_channel(const dome_gen_opts *o, FILE *f, const char *name, int port, int side,
                       db_error *err)
{
    dome_lens sp, seen;
    dome_projector meas;
    gen_projector(o, side, &sp);
    seen = sp;
    if (o->stale)
        seen.drift[0] = seen.drift[1] = seen.drift[2] = 0.0;
    /* gen_check has made the lens valid. */
    (void)dome_projector_init(&meas, &seen);
    int n = gen_rows(o);
    double (*pt)[4] = malloc((size_t)n * sizeof *pt);
    if (!pt) {
        db_fail(err, DB_ERR_NOMEM, 0, NULL, "out of memory");
        return -1;
    }
    double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
    for (int k = 0; k < n; k++) {
        double az = k * o->step, lat = (k % 2 == 0 ? 0.5 : -0.5) * o->band;
        double vc[3], va[3];
        dome_point(0.0, az, vc);
        dome_point(lat, az, va);
        (void)dome_dome_to_raster(&meas, vc, &pt[k][0], &pt[k][1]);
        (void)dome_dome_to_raster(&meas, va, &pt[k][2], &pt[k][3]);
        for (int q = 0; q < 2; q++) {
            lo[q] = fmin(lo[q], pt[k][q]);
            hi[q] = fmax(hi[q], pt[k][q]);
        }
    }
    /* The quadrant origin: the centre of the perceived seam's bounding box,
     * where its extreme rows and columns meet, so that each quadrant holds
     * one monotone arc of the band (thesis Figure 10). For a centred lens it
     * is the lens centre. */
    fprintf(f, "\nchannel %s port 0x%03X\n", name, port);
    fprintf(f, "center %.6f %.6f\n", 0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]));
    fputs("projector", f);
    put_key(f, "fov", &sp.fov_deg, 1, ' ');
    put_key(f, "radius", &sp.radius_px, 1, ' ');
    put_key(f, "center", (const double[]){sp.cx, sp.cy}, 2, ' ');
    put_key(f, "pos", sp.pos, 3, ' ');
    put_key(f, "aim", (const double[]){sp.aim_az, sp.aim_el}, 2, ' ');
    put_key(f, "roll", &sp.roll_deg, 1, ' ');
    put_key(f, "drift", sp.drift, 3, ' ');
    put_key(f, "band", &sp.band_deg, 1, ' ');
    fprintf(f, " side %+d\n", sp.side);
    for (int k = 0; k < n; k++) {
        double az = k * o->step, lat = (k % 2 == 0 ? 0.5 : -0.5) * o->band;
        fputs("indicator ", f);
        put_num(f, az);
        fprintf(f, " %.6f %.6f %.6f %.6f %s\n", pt[k][0], pt[k][1], pt[k][2], pt[k][3],
                side * lat > 0.0 ? "inner" : "outer");
    }
    free(pt);
    return 0;
}

db_status dome_gen_write(const dome_gen_opts *o, FILE *f, db_error *err)
{
    if (dome_gen_validate(o, err) != DB_OK)
        return DB_ERR_INPUT;
    double radius = gen_radius(o);
    fprintf(f, "domeblend-scene 1\n# domeblend gen --raster %d", o->raster);
    put_key(f, "--fov", &o->fov, 1, ',');
    put_key(f, "--radius", &radius, 1, ',');
    put_key(f, "--band", &o->band, 1, ',');
    put_key(f, "--step", &o->step, 1, ',');
    put_key(f, "--offset", o->offset, 3, ',');
    put_key(f, "--tilt", &o->tilt, 1, ',');
    put_key(f, "--drift", o->drift, 3, ',');
    fputs(o->stale ? " --stale\n" : "\n", f);
    fprintf(f, "# Two opposite f-theta projectors (the 2E6 layout); docs/dome-model.md.\n");
    if (o->stale)
        fprintf(f, "# stale: channel A's indicators were measured before its drift.\n");
    fprintf(f, "raster %d %d\nkmax 255\nramp linear\nmethod quadrant\nresponse gamma 1 black 0\n",
            o->raster, o->raster);
    if (gen_channel(o, f, "A", 0x300, +1, err) != 0
        || gen_channel(o, f, "B", 0x310, -1, err) != 0)
        return DB_ERR_NOMEM;
    if (fflush(f) != 0 || ferror(f))
        return db_fail(err, DB_ERR_IO, 0, NULL, "%s", strerror(errno ? errno : EIO));
    return DB_OK;
}

/* ---- the command */

