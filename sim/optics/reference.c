/*
 * sim/optics/reference.c — the oracle of docs/dome-model.md, "Reference": the ideal gain of every
 * pixel from the dome latitude it lights, and the error of a blend's levels
 * against it (docs/dome-model.md, "Reference" and "Error").
 */
#include "sim/optics/reference.h"
#include "sim/optics/projector.h"

#include <math.h>

int dome_reference(const scene *s, const dome_optics *o, int c, float *kref)
{
    if (c < 0 || c >= s->nch)
        return -1;
    const dome_lens *sp = &o->lens[c];
    dome_projector p;
    if (dome_projector_init(&p, sp) != 0)
        return -1;
    /* One ray per pixel centre, no shortcut: whatever the blend gets wrong,
     * the reference must not share it. */
    for (int j = 0; j < s->h; j++) {
        for (int i = 0; i < s->w; i++) {
            double v[3];
            float k = 0.0f;
            if (dome_raster_to_dome(&p, i + 0.5, j + 0.5, v) == 0) {
                double t = dome_band_t(dome_latitude_deg(v), sp->band_deg, sp->side);
                k = (float)blend_ramp_eval(&s->ramp, s->kmax, t);
            }
            kref[(size_t)j * (size_t)s->w + (size_t)i] = k;
        }
    }
    return 0;
}

void dome_measure_error(const uint8_t *levels, const float *kref, int w, int h,
                        int kmax, dome_error *e)
{
    double max = 0.0, sum2 = 0.0;
    uint64_t n = 0, over1 = 0;
    size_t np = (size_t)w * (size_t)h;
    for (size_t p = 0; p < np; p++) {
        double k = levels[p], r = kref[p];
        /* A pixel counts where either side is inside the ramp: a blend that
         * puts the band in the wrong place is caught from both ends. */
        if (!((k > 0.0 && k < kmax) || (r > 0.0 && r < kmax)))
            continue;
        double d = fabs(k - r);
        if (d > max)
            max = d;
        sum2 += d * d;
        over1 += d > 1.0;
        n++;
    }
    e->band_px = n;
    e->max_err = max;
    e->rms_err = n ? sqrt(sum2 / (double)n) : 0.0;
    e->over1_pct = n ? 100.0 * (double)over1 / (double)n : 0.0;
}
