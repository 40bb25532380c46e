/*
 * sim/optics/optics.h — the optics a scene file carries for the simulator
 * (docs/scene-format.md, "projector" and "response"): each channel's
 * ground-truth projector model, written by `gen`, and the light-valve
 * response. The blend stack does not interpret them: blend's scene reader
 * hands these statements here (blend/scene.h, scene_parse_ext).
 */
#ifndef DOMEBLEND_SIM_OPTICS_OPTICS_H
#define DOMEBLEND_SIM_OPTICS_OPTICS_H

#include <stddef.h>

#include "base/status.h"
#include "blend/scene.h"
#include "sim/optics/response.h"

/* One channel's projector model (sim/optics/projector.h gives its meaning). */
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
} dome_lens;

/* A scene's optics: per channel (index as in scene.ch), and the response:
 * the scene's, and a channel's own where it gives one. */
typedef struct {
    dome_lens lens[SCENE_MAX_CHANNELS];
    dome_response resp;     /* default DOME_RESPONSE_LINEAR */
    int has_ch_resp[SCENE_MAX_CHANNELS];
    dome_response ch_resp[SCENE_MAX_CHANNELS];
} dome_optics;

/* The response of channel c: its own, else the scene's. */
const dome_response *dome_optics_response(const dome_optics *o, int c);

/* Parses a whole scene file: the scene into s, its optics into o (either
 * statement absent: no lens, gamma 1 black 0). Returns DB_OK, or the status
 * of scene_parse with err (may be NULL); *s then owns nothing. */
db_status dome_optics_parse(const char *text, size_t len, scene *s, dome_optics *o,
                            db_error *err);

#endif
