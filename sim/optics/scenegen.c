/* SPDX-License-Identifier: MIT */
/*
 * sim/optics/scenegen.c — `domeblend gen`: a two-channel dome scene with ground-truth
 * projectors (docs/dome-model.md, "The generated scene"), laid out
 * like the 2E6: two opposite fisheyes whose 183-degree fields overlap in a
 * 3-degree band at the equator (thesis, "Blending Region Definition").
 */
#include "sim/optics/scenegen.h"
#include "blend/scene.h"
#include "sim/optics/projector.h"

#include <math.h>
#include <stdlib.h>
#include <errno.h>
#include <string.h>

#include "sim/io/atomic.h"

#define GEN_RADIUS_SHARE 0.48   /* image circle inside the raster */
#define GEN_INSET_ROWS   72

void dome_gen_defaults(dome_gen_opts *o)
{
    memset(o, 0, sizeof *o);
    o->raster = 1024;
    o->fov = 183.0;
    o->radius = 0.0;
    o->band = 3.0;
    o->step = 10.0;
    o->inset_band = 4.0;
    o->method = BLEND_QUADRANT;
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

/* The inset's values (docs/dome-model.md, "The inset"). 0, or -1 with err. */
static int gen_inset_check(const dome_gen_opts *o, db_error *err)
{
    if (o->inset_n == 0)
        return 0;
    const double az = o->inset[0], el = o->inset[1], fov = o->inset[2], db = o->inset_band;
    if (o->inset_n < 3 || o->inset_n > 4)
        return db_fail(err, DB_ERR_INPUT, 0, NULL, "--inset takes AZ,EL,FOV[,N], got %d values",
                       o->inset_n), -1;
    if (!(az >= -360.0 && az <= 720.0))
        return db_fail(err, DB_ERR_INPUT, 0, NULL,
                       "--inset AZ must be -360..720 degrees, got %g", az), -1;
    if (!(el >= -90.0 && el <= 90.0))
        return db_fail(err, DB_ERR_INPUT, 0, NULL,
                       "--inset EL must be -90..90 degrees, got %g", el), -1;
    if (!(db > 0.0 && db < 90.0))
        return db_fail(err, DB_ERR_INPUT, 0, NULL,
                       "--inset-band must lie strictly between 0 and 90 degrees, got %g", db), -1;
    if (!(fov > 2.0 * db && fov <= 180.0))
        return db_fail(err, DB_ERR_INPUT, 0, NULL,
                       "--inset FOV must be above twice the inset band (%g) and at most 180 "
                       "degrees, got %g", 2.0 * db, fov), -1;
    if (o->inset_n == 4 && o->inset[3] != (double)o->raster)
        return db_fail(err, DB_ERR_INPUT, 0, NULL,
                       "--inset N must be the raster, %d, got %g: a scene has one raster for "
                       "all its channels (raster W H), so the inset's is the hemispheres'",
                       o->raster, o->inset[3]), -1;
    return 0;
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
    return gen_inset_check(o, err);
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

/* The inset's projector: at the design eye, aimed at (AZ, EL), field FOV,
 * the same image circle as the hemispheres' in the same raster. */
static void gen_inset_projector(const dome_gen_opts *o, dome_lens *p)
{
    memset(p, 0, sizeof *p);
    p->present = 1;
    p->fov_deg = o->inset[2];
    p->radius_px = gen_radius(o);
    p->cx = p->cy = o->raster / 2.0;
    p->aim_az = o->inset[0];
    p->aim_el = o->inset[1];
}

/* The dome point at angle alpha (degrees) from the inset's axis and angle
 * phi about it, in the inset lens's frame (phi counterclockwise on its
 * screen). */
static void ring_point(const dome_projector *in, double alpha, double phi, double v[3])
{
    double sa = sin(alpha * DOME_DEG), ca = cos(alpha * DOME_DEG);
    double cp = cos(phi * DOME_DEG), sp = sin(phi * DOME_DEG);
    for (int k = 0; k < 3; k++)
        v[k] = ca * in->a[k] + sa * (cp * in->u[k] + sp * in->v[k]);
}

/* 1 when the lens meas shows some of the inset's ring on its raster. */
static int sees_ring(const dome_gen_opts *o, const dome_projector *in,
                     const dome_projector *meas)
{
    double rim = 0.5 * o->inset[2];
    for (int e = 0; e <= 2; e++)
        for (int k = 0; k < 360; k++) {
            double v[3], x, y;
            ring_point(in, rim - 0.5 * e * o->inset_band, k, v);
            if (dome_dome_to_raster(meas, v, &x, &y) == 0 && x >= 0.0 && y >= 0.0 &&
                x < o->raster && y < o->raster)
                return 1;
        }
    return 0;
}

/* The quadrant origin of the ring's loop in the raster of meas: where its
 * extreme rows and columns meet (as for the equator band: each quadrant
 * then holds one monotone arc): the middle of the x of its top and bottom
 * points, and of the y of its leftmost and rightmost, on the ring's
 * centreline. 0; -1 when that lies off the raster (the planner's centroid
 * then). */
static int ring_center(const dome_gen_opts *o, const dome_projector *in,
                       const dome_projector *meas, double c[2])
{
    double mid = 0.5 * o->inset[2] - 0.5 * o->inset_band;
    double top[2] = {0, 1e300}, bot[2] = {0, -1e300}, left[2] = {1e300, 0},
           right[2] = {-1e300, 0};
    for (int k = 0; k < 3600; k++) {
        double v[3], p[2];
        ring_point(in, mid, k * 0.1, v);
        (void)dome_dome_to_raster(meas, v, &p[0], &p[1]);
        if (p[1] < top[1])
            top[0] = p[0], top[1] = p[1];
        if (p[1] > bot[1])
            bot[0] = p[0], bot[1] = p[1];
        if (p[0] < left[0])
            left[0] = p[0], left[1] = p[1];
        if (p[0] > right[0])
            right[0] = p[0], right[1] = p[1];
    }
    c[0] = 0.5 * (top[0] + bot[0]);
    c[1] = 0.5 * (left[1] + right[1]);
    return c[0] >= 0.0 && c[1] >= 0.0 && c[0] < o->raster && c[1] < o->raster ? 0 : -1;
}

/* The inset's band in the raster of the lens meas: "band inset display
 * inside|outside [center X Y]", then GEN_INSET_ROWS boundary rows round the
 * ring, each through the lens (its f-theta extrapolation where a hemisphere
 * does not show the point: a smooth closed loop whose part beyond the rim
 * is dark anyway). hole: the hemisphere's band, display outside, its inner
 * (display) point on the rim side. The centre: where the axis lands, when
 * it lands in the field and on the raster; else none (the planner's). */
static void gen_ring_band(const dome_gen_opts *o, FILE *f, const dome_projector *in,
                          const dome_projector *meas, int hole)
{
    double rim = 0.5 * o->inset[2], edge = rim - o->inset_band, c[2];
    fprintf(f, "band %s display %s", DOME_GEN_INSET_BAND, hole ? "outside" : "inside");
    if (ring_center(o, in, meas, c) == 0)
        fprintf(f, " center %.6f %.6f", c[0], c[1]);
    fputc('\n', f);
    for (int k = 0; k < GEN_INSET_ROWS; k++) {
        double phi = k * 360.0 / GEN_INSET_ROWS, vi[3], vo[3], vm[3], p[6];
        ring_point(in, hole ? rim : edge, phi, vi);
        ring_point(in, hole ? edge : rim, phi, vo);
        (void)dome_dome_to_raster(meas, vi, &p[0], &p[1]);
        (void)dome_dome_to_raster(meas, vo, &p[2], &p[3]);
        fputs("boundary ", f);
        put_num(f, phi);
        fprintf(f, " %.6f %.6f %.6f %.6f", p[0], p[1], p[2], p[3]);
        if (hole) {
            /* The ring's middle as the hemisphere sees it: its lens maps
             * angle to raster unevenly across the band (docs/dome-model.md,
             * "The inset"), which the hole's planner follows through it. */
            ring_point(in, 0.5 * (rim + edge), phi, vm);
            (void)dome_dome_to_raster(meas, vm, &p[4], &p[5]);
            fprintf(f, " %.6f %.6f", p[4], p[5]);
        }
        fputc('\n', f);
    }
}

/* The projector line of sp. */
static void put_projector(FILE *f, const dome_lens *sp)
{
    fputs("projector", f);
    put_key(f, "fov", &sp->fov_deg, 1, ' ');
    put_key(f, "radius", &sp->radius_px, 1, ' ');
    put_key(f, "center", (const double[]){sp->cx, sp->cy}, 2, ' ');
    put_key(f, "pos", sp->pos, 3, ' ');
    put_key(f, "aim", (const double[]){sp->aim_az, sp->aim_el}, 2, ' ');
    put_key(f, "roll", &sp->roll_deg, 1, ' ');
    put_key(f, "drift", sp->drift, 3, ' ');
    if (sp->side != 0) {
        put_key(f, "band", &sp->band_deg, 1, ' ');
        fprintf(f, " side %+d", sp->side);
    }
    fputc('\n', f);
}

/* Channel I: the inset projector and its own rim band, display inside. */
static void gen_inset_channel(const dome_gen_opts *o, FILE *f)
{
    dome_lens sp;
    dome_projector in;
    gen_inset_projector(o, &sp);
    (void)dome_projector_init(&in, &sp);
    fprintf(f, "\nchannel %s port 0x%03X\n", DOME_GEN_INSET_CHANNEL, DOME_GEN_INSET_PORT);
    put_projector(f, &sp);
    gen_ring_band(o, f, &in, &in, 0);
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
    put_projector(f, &sp);
    for (int k = 0; k < n; k++) {
        double az = k * o->step, lat = (k % 2 == 0 ? 0.5 : -0.5) * o->band;
        fputs("indicator ", f);
        put_num(f, az);
        fprintf(f, " %.6f %.6f %.6f %.6f %s\n", pt[k][0], pt[k][1], pt[k][2], pt[k][3],
                side * lat > 0.0 ? "inner" : "outer");
    }
    free(pt);
    /* The hole round the inset, where this hemisphere shows its ring. */
    if (o->inset_n) {
        dome_lens isp;
        dome_projector in;
        gen_inset_projector(o, &isp);
        (void)dome_projector_init(&in, &isp);
        if (sees_ring(o, &in, &meas))
            gen_ring_band(o, f, &in, &meas, 1);
    }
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
    if (o->stale)
        fputs(" --stale", f);
    if (o->method != BLEND_QUADRANT)        /* the default's line stays as it was */
        fprintf(f, " --method %s", scene_method_name(o->method));
    if (o->inset_n) {
        double v[4] = {o->inset[0], o->inset[1], o->inset[2], o->raster};
        put_key(f, "--inset", v, 4, ',');
        put_key(f, "--inset-band", &o->inset_band, 1, ',');
    }
    fputc('\n', f);
    fprintf(f, "# Two opposite f-theta projectors (the 2E6 layout); docs/dome-model.md.\n");
    if (o->inset_n)
        fputs("# Channel I: an area-of-interest inset; the hemispheres hold a hole round "
              "it.\n", f);
    if (o->stale)
        fprintf(f, "# stale: channel A's indicators were measured before its drift.\n");
    fprintf(f, "raster %d %d\nkmax 255\nramp linear\nmethod %s\nresponse gamma 1 black 0\n",
            o->raster, o->raster, scene_method_name(o->method));
    if (o->inset_n) {
        fprintf(f, "inset %s aim", DOME_GEN_INSET_BAND);
        for (int k = 0; k < 2; k++) {
            fputc(' ', f);
            put_num(f, o->inset[k]);
        }
        put_key(f, "fov", &o->inset[2], 1, ' ');
        put_key(f, "band", &o->inset_band, 1, ' ');
        fputc('\n', f);
    }
    if (gen_channel(o, f, "A", 0x300, +1, err) != 0
        || gen_channel(o, f, "B", 0x310, -1, err) != 0)
        return DB_ERR_NOMEM;
    if (o->inset_n)
        gen_inset_channel(o, f);
    if (fflush(f) != 0 || ferror(f))
        return db_fail(err, DB_ERR_IO, 0, NULL, "%s", strerror(errno ? errno : EIO));
    return DB_OK;
}

/* ---- the command */

/* ---- report's geometries */

const dome_geometry dome_geometries[] = {
    {"2e6", "default 2E6 dome: centred projectors, 183 deg lens, band circle inside the raster",
     0, {0, 0, 0}, 0, {0, 0, 0}, 0},
    {"inside", "smaller image circle (0.40 N): band parallel to the lines at four points",
     0.40, {0, 0, 0}, 0, {0, 0, 0}, 0},
    {"overfill", "lens overfills the raster (0.68 N): the band crosses only the corners",
     0.68, {0, 0, 0}, 0, {0, 0, 0}, 0},
    {"offset-tilt",
     "projectors off the dome centre (0.15, 0.1, 0.05) and tilted 8 deg, 205 deg lens",
     0, {0.15, 0.1, 0.05}, 8, {0, 0, 0}, 205},
    {"drift", "channel A's light valve drifted (6, -4 px, 1.5 deg), indicators re-measured",
     0, {0, 0, 0}, 0, {6, -4, 1.5}, 0},
};
const int dome_ngeometries = (int)(sizeof dome_geometries / sizeof dome_geometries[0]);

void dome_geometry_opts(const dome_geometry *g, int raster, dome_gen_opts *o)
{
    dome_gen_defaults(o);
    o->raster = raster;
    o->radius = g->radius_frac * raster;
    memcpy(o->offset, g->offset, sizeof o->offset);
    o->tilt = g->tilt;
    if (g->fov > 0)
        o->fov = g->fov;
    memcpy(o->drift, g->drift, sizeof o->drift);
}
