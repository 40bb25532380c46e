/*
 * sim/optics/response.c — the light-valve response (sim/optics/response.h,
 * docs/dome-model.md "Response").
 */
#include "sim/optics/response.h"

#include <math.h>

static double clamp_unit(double v)
{
    return !(v > 0.0) ? 0.0 : v > 1.0 ? 1.0 : v;
}

/* The light of v (in [0, 1]) on segment lo of a table: the one formula. */
static double on_segment(const dome_response *r, int lo, double v)
{
    double f = (v - r->v[lo]) / (r->v[lo + 1] - r->v[lo]);
    return r->l[lo] + f * (r->l[lo + 1] - r->l[lo]);
}

/* The segment holding v from lo on: the last lo <= n - 2 with v[lo] <= v
 * (v[0] = 0 and v[n-1] = 1 bound every v). */
static int segment_from(const dome_response *r, int lo, double v)
{
    while (lo < r->n - 2 && r->v[lo + 1] <= v)
        lo++;
    return lo;
}

double dome_response_eval(const dome_response *r, double v)
{
    v = clamp_unit(v);
    if (!r->table) {
        double p = r->gamma == 1.0 ? v : pow(v, r->gamma);
        return r->black + (1.0 - r->black) * p;
    }
    int lo = 0, hi = r->n - 1;
    while (hi - lo > 1) {
        int mid = (lo + hi) / 2;
        if (r->v[mid] <= v)
            lo = mid;
        else
            hi = mid;
    }
    return on_segment(r, lo, v);
}

void dome_response_index_init(const dome_response *r, dome_response_index *ix)
{
    int lo = 0;
    for (int k = 0; k <= DOME_RESPONSE_CELLS; k++) {
        if (r->table)
            lo = segment_from(r, lo, (double)k / DOME_RESPONSE_CELLS);
        ix->first[k] = (unsigned char)lo;
    }
}

double dome_response_eval_indexed(const dome_response *r, const dome_response_index *ix,
                                  double v)
{
    return r->table ? dome_response_table_at(r, ix, v) : dome_response_eval(r, v);
}

double dome_response_black(const dome_response *r)
{
    return r->table ? r->l[0] : r->black;
}

double dome_response_floor_pct(const dome_response *other, const dome_response *r, double v)
{
    double l = dome_response_eval(r, v);
    return l > 0.0 ? 100.0 * dome_response_black(other) / l : 0.0;
}

int dome_response_ok(const dome_response *r)
{
    if (!r->table)
        return r->gamma > 0.0 && r->gamma <= 10.0 && r->black >= 0.0 && r->black < 1.0;
    if (r->n < 2 || r->n > DOME_RESPONSE_MAX || r->v[0] != 0.0 || r->v[r->n - 1] != 1.0)
        return 0;
    for (int k = 0; k < r->n; k++) {
        if (!isfinite(r->l[k]) || r->l[k] < 0.0)
            return 0;
        if (k > 0 && (!(r->v[k] > r->v[k - 1]) || !(r->l[k] >= r->l[k - 1])))
            return 0;
    }
    return r->l[r->n - 1] > 0.0;
}
