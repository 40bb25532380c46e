/*
 * blend/scene.h — scene files, version 1 (docs/scene-format.md). Parsed from
 * a buffer: no I/O here.
 */
#ifndef DOMEBLEND_BLEND_SCENE_H
#define DOMEBLEND_BLEND_SCENE_H

#include <stddef.h>

#include "blend/blend.h"

#define SCENE_MAX_CHANNELS 4
#define SCENE_NAME_MAX     16   /* incl. NUL; names are [A-Za-z0-9_-]+ */
#define SCENE_MAX_ROWS     4096 /* boundary rows per channel */

/* One row: both boundary points of one azimuth. */
typedef struct {
    double az;
    blend_pt inner, outer;
    int line;               /* source line */
} scene_row;

/* The ground-truth projector model (sim/dome.h gives its meaning). */
typedef struct {
    int present;
    double fov_deg;         /* fisheye field of view (f-theta lens) */
    double radius_px;       /* raster radius of the fov/2 circle */
    double cx, cy;          /* raster centre of the lens axis */
    double pos[3];          /* projector position in the unit dome */
    double aim_az, aim_el;  /* direction of the lens axis, degrees */
    double roll_deg;        /* rotation of the raster about the axis */
    double drift[3];        /* light-valve drift: dx, dy (px), rot (deg) */
    double band_deg;        /* width of the blend band on the dome */
    int side;               /* +1: own display at latitude > 0; -1: < 0 */
} scene_projector;

typedef struct {
    char name[SCENE_NAME_MAX];
    int port;               /* base port; -1: default 0x300 + 0x10 * index */
    int has_center;
    double cx, cy;
    int nrows;
    scene_row *rows;
    scene_projector proj;
    int line;               /* line of the channel statement */
} scene_channel;

typedef struct {
    int w, h;
    int kmax;               /* default 255 */
    blend_ramp ramp;        /* default linear */
    blend_method method;    /* default quadrant */
    double resp_gamma;      /* default 1 */
    double resp_black;      /* default 0 */
    int nch;
    scene_channel ch[SCENE_MAX_CHANNELS];
} scene;

/* Parses text (len bytes, need not be NUL-terminated). Returns 0; or -1 with
 * err->line, err->field and err->msg, *s then owning nothing. Every limit is
 * checked before any allocation beyond the rows themselves. */
int scene_parse(const char *text, size_t len, scene *s, blend_error *err);
void scene_free(scene *s);

/* Base port of channel c (its own, or the default). */
int scene_channel_port(const scene *s, int c);

/* Fills ch for channel c of s; pts must hold 2 * nrows points (inner then
 * outer), which ch then points into. */
void scene_channel_input(const scene *s, int c, blend_pt *pts, blend_channel *ch);

/* The keywords of the methods and ramps (docs/scene-format.md), indexed by
 * value, NULL after the last: the one table of these names that scene
 * files, options, messages and JSON output spell them from. */
extern const char *const scene_method_names[];
extern const char *const scene_ramp_names[];

/* The keyword of m or k ("quadrant", "linear"), "unknown" for a value that
 * is none. */
const char *scene_method_name(blend_method m);
const char *scene_ramp_name(blend_ramp_kind k);

/* The method or ramp a keyword names: 0 and *m or *k set, or -1 (nothing
 * set) when it names none. */
int scene_method_from_name(const char *name, blend_method *m);
int scene_ramp_from_name(const char *name, blend_ramp_kind *k);

#endif
