/*
 * sim/dome.h — the dome and its projectors: the ground-truth model behind
 * `gen`, the per-pixel reference gains (the oracle of design section 6), the
 * error measure, the seam deviation with its figures, and the test pattern.
 * docs/dome-model.md derives every formula here.
 *
 * The dome is the unit sphere centred on the design eye (the origin). The
 * seam is the great circle z = 0; a dome point V has latitude asin(V.z).
 * A projector is an f-theta fisheye at pos (|pos| < 1) whose light valve
 * may drift (thesis, "Butting Displays Together"): the drift is a rotation
 * about the lens centre followed by a shift, applied in raster space.
 */
#ifndef DOMEBLEND_SIM_DOME_H
#define DOMEBLEND_SIM_DOME_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "blend/scene.h"
#include "hw/gc.h"

/* Radians per degree (M_PI is not in strict C11). */
#define DOME_PI  3.14159265358979323846
#define DOME_DEG (DOME_PI / 180.0)

/* A projector ready for ray casting: the scene's fields plus the lens frame.
 * (u, v, a) is right-handed; a raster point at angle phi about the lens
 * centre looks along cos(phi) u + sin(phi) v off the axis a. */
typedef struct {
    double pos[3];
    double a[3], u[3], v[3];    /* lens axis and raster basis (unit) */
    double half_fov;            /* fov / 2, radians */
    double radius;              /* raster radius of the fov/2 circle, px */
    double cx, cy;              /* lens centre before the drift, px */
    double dx, dy;              /* drift shift, px */
    double cos_rot, sin_rot;    /* drift rotation */
} dome_projector;

/* Builds the frame of sp. Returns 0; -1 when sp is not present or its
 * numbers make no lens (fov outside (0, 360), radius <= 0, |pos| >= 1,
 * anything not finite). */
int dome_projector_init(dome_projector *p, const scene_projector *sp);

/* The dome point V (unit vector) lit by raster point (x, y). Returns 0; -1
 * when the point lies outside the lens field (theta > fov/2): it is dark,
 * v is then left untouched. */
int dome_raster_to_dome(const dome_projector *p, double x, double y, double v[3]);

/* 1 when raster point (x, y) lies within the lens field (lights the dome),
 * else 0: the same test as dome_raster_to_dome, without the ray. */
int dome_raster_lit(const dome_projector *p, double x, double y);

/* The raster point that lights dome point v (need not be unit; not the
 * projector position). Returns 0 when v lies within the lens field; -1 when
 * outside, *x and *y then still the f-theta extrapolation (the lens map
 * continued past its rim, useful for indicators that the lens misses). */
int dome_dome_to_raster(const dome_projector *p, const double v[3], double *x, double *y);

/* Latitude of a unit dome point, degrees. */
double dome_latitude_deg(const double v[3]);

/* Position t across the band of a point at latitude lat (degrees), for a
 * channel on side +1 or -1: clamp((side*lat + band/2)/band, 0, 1); with a
 * zero band, a step at lat 0. The single definition of "where in the band"
 * for the reference and the figures. */
double dome_band_t(double lat_deg, double band_deg, int side);

/* Reference gains of channel c (design 6): w*h floats into kref, each
 * blend_ramp_eval(ramp, kmax, t) at the pixel centre (i+0.5, j+0.5), 0 where
 * the pixel misses the dome. Exact and slow on purpose: the oracle.
 * Returns 0; -1 when c has no projector (or c is out of range). */
int dome_reference(const scene *s, int c, float *kref);

/* The error of gain levels against a reference (design 6). */
typedef struct {
    double max_err;     /* max |K - K_ref|, levels */
    double rms_err;     /* RMS of K - K_ref, levels */
    double over1_pct;   /* share of counted pixels with |K - K_ref| > 1, % */
    uint64_t band_px;   /* counted pixels */
} dome_error;

/* Over the pixels where either value lies strictly between 0 and kmax
 * (the band as either side sees it). All zero when no pixel counts. */
void dome_measure_error(const uint8_t *levels, const float *kref, int w, int h,
                        int kmax, dome_error *e);

/* One channel's board as the dome view sees it: video memory and palette.
 * w, h must be the scene's raster. */
typedef struct {
    int w, h;
    const uint8_t *vmem;
    const gc_rgb *pal;
} dome_view_input;

/* Seam deviation (design 6): max |L - L_ref| / L_ref * 100 over sample
 * points of the band |lat| <= band/2 (azimuth every DOME_SEAM_AZ_STEP deg x
 * DOME_SEAM_NLAT latitudes), L the light of all channels through the scene's
 * response model, L_ref = 1 + (covering channels - 1) * black. in holds one
 * entry per scene channel (channels without a projector are skipped).
 * Writes dome.png and seam.png when the paths are not NULL. Returns 0; -1
 * with err (fewer than two projector channels, bad input, out of memory,
 * a PNG that cannot be written). */
#define DOME_SEAM_AZ_STEP 0.05
#define DOME_SEAM_NLAT    33
int dome_seam(const scene *s, const dome_view_input *in, double *seam_dev_pct,
              const char *dome_png, const char *seam_png, char *err, size_t errlen);

/* Test pattern of channel c for `render --input pattern`: w*h*3 RGB. With a
 * projector it is drawn in dome coordinates (a sky gradient above a tilted
 * horizon, ground below, a grid every 10 degrees of azimuth and latitude),
 * so both channels show the same picture across the seam; without, a
 * pattern in raster space. Returns 0; -1 when c is out of range. */
int dome_pattern(const scene *s, int c, uint8_t *rgb);

/* Options of `gen` (design 5). radius <= 0 means 0.48 * raster. */
typedef struct {
    int raster;         /* W = H, default 1024 */
    double fov;         /* lens field, degrees, default 183 */
    double radius;      /* px of the fov/2 circle, default 0 (auto) */
    double band;        /* band width, degrees, default 3 */
    double step;        /* indicator spacing in azimuth, degrees, default 10 */
    double offset[3];   /* channel A at +offset, B at -offset */
    double tilt;        /* both lens axes tilted from vertical toward az 0 */
    double drift[3];    /* channel A light-valve drift: dx, dy px, rot deg */
    int stale;          /* indicators as measured before the drift */
} dome_gen_opts;

void dome_gen_defaults(dome_gen_opts *o);

/* Writes the whole two-channel scene of o to f. Returns 0; -1 with err
 * (options out of range, a write error). */
int dome_gen_write(const dome_gen_opts *o, FILE *f, char *err, size_t errlen);

#endif
