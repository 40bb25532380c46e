/*
 * blend/scene.c — scene files, version 1 (docs/scene-format.md writes out the
 * format and every limit).
 *
 * The parser works line by line on a caller's buffer: each line is copied
 * into a bounded local buffer, cut at '#', split on blanks, and dispatched
 * on its keyword through one table that also says where the statement may
 * appear and whether it may repeat. Every field is checked against its
 * limit before it is stored, so a scene that parses is one the algorithm
 * may plan without re-validating ranges. On any error the scene is freed
 * and zeroed: the caller owns nothing and scene_free() stays safe.
 */
#include "blend/scene.h"

#include "base/names.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define SCENE_VERSION    1
#define LINE_MAX_BYTES   4096   /* content, without LF or CRLF */
#define MAX_FIELDS       32     /* the longest statement (projector) has 25 */
#define COORD_LIMIT      1e6    /* |coordinate| in raster pixels */
#define AZ_MIN           (-360.0)
#define AZ_MAX           720.0
#define ROWS_INITIAL     16
#define PORT_DEFAULT     0x300
#define PORT_STEP        0x10
#define PORT_MIN         0x100
#define PORT_MAX         0xFFF0
#define MIN_ROWS         4      /* docs/scene-format.md, "channel" */
#define QUOTE_MAX        32     /* bytes of a bad token quoted in a message */

/* ---- parser state */

enum {
    ST_HEADER, ST_RASTER, ST_KMAX, ST_RAMP, ST_METHOD, ST_RESPONSE,
    ST_CHANNEL, ST_CENTER, ST_INDICATOR, ST_BOUNDARY, ST_PROJECTOR,
    ST_COUNT
};

typedef struct {
    scene *s;
    blend_error *err;
    int line;                       /* 1-based number of the current line */
    char buf[LINE_MAX_BYTES + 1];   /* the current line, tokens cut in place */
    char *f[MAX_FIELDS];            /* f[0] is the keyword */
    int nf;
    int seen[ST_COUNT];             /* line of a scene-wide singleton, 0: not yet */
    int ch_seen[SCENE_MAX_CHANNELS][ST_COUNT]; /* same, per channel */
    size_t cap[SCENE_MAX_CHANNELS]; /* allocated rows per channel */
} parser;

/* A closed or open interval for a real field; the message prints it. */
typedef struct {
    double lo, hi;
    char lo_open, hi_open;
} num_range;

static const num_range RANGE_COORD = {-COORD_LIMIT, COORD_LIMIT, 0, 0};
static const num_range RANGE_AZ = {AZ_MIN, AZ_MAX, 0, 0};
static const num_range RANGE_GAMMA = {0.0, 10.0, 1, 0};
static const num_range RANGE_POWER = {0.0, 16.0, 1, 0};
static const num_range RANGE_A = {0.0, 1.0, 1, 1};
static const num_range RANGE_BLACK = {0.0, 1.0, 0, 1};
static const num_range RANGE_K0 = {0.0, 255.0, 0, 0};
static const num_range RANGE_FOV = {1.0, 360.0, 0, 0};
static const num_range RANGE_RADIUS = {0.0, COORD_LIMIT, 1, 0};
static const num_range RANGE_POS = {-1.0, 1.0, 1, 1};
static const num_range RANGE_EL = {-90.0, 90.0, 0, 0};
static const num_range RANGE_ANGLE = {-360.0, 360.0, 0, 0};
static const num_range RANGE_BAND = {0.0, 90.0, 1, 1};

/* ---- errors */

/* Copies at most QUOTE_MAX bytes of tok, unprintable bytes as '?', so a
 * message stays readable and inside blend_error.msg whatever the input. */
static void quote_token(const char *tok, char *out, size_t outsz)
{
    size_t n = 0, i = 0;
    for (; tok[i] && i < QUOTE_MAX && n + 4 < outsz; i++) {
        unsigned char c = (unsigned char)tok[i];
        out[n++] = (c >= 0x20 && c < 0x7F) ? (char)c : '?';
    }
    if (tok[i] && n + 4 < outsz) {
        memcpy(out + n, "...", 3);
        n += 3;
    }
    out[n] = '\0';
}

/* Sets err to (p->line, "kw" or "kw name", message) and returns -1. */
static int fail(parser *p, const char *kw, const char *name, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
static int fail(parser *p, const char *kw, const char *name, const char *fmt, ...)
{
    blend_error *e = p->err;
    e->line = p->line;
    /* field[] is short; a long keyword (an unknown one) is cut, not overrun. */
    size_t n = 0, cap = sizeof e->field - 1;
    for (size_t i = 0; kw[i] && n < cap; i++)
        e->field[n++] = kw[i];
    if (name && n < cap)
        e->field[n++] = ' ';
    for (size_t i = 0; name && name[i] && n < cap; i++)
        e->field[n++] = name[i];
    e->field[n] = '\0';
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(e->msg, sizeof e->msg, fmt, ap);
    va_end(ap);
    return -1;
}

static int fail_oom(parser *p)
{
    return fail(p, "", NULL, "out of memory");
}

/* ---- fields */

/* Field i of the statement, or an error naming it as missing. */
static const char *field(parser *p, int i, const char *name)
{
    if (i < p->nf)
        return p->f[i];
    fail(p, p->f[0], name, "missing");
    return NULL;
}

/* The statement has exactly n fields (keyword included). */
static int no_more(parser *p, int n)
{
    if (p->nf <= n)
        return 0;
    char q[QUOTE_MAX + 8];
    quote_token(p->f[n], q, sizeof q);
    return fail(p, p->f[0], NULL, "unexpected extra field '%s'", q);
}

/* Decimal float syntax, nothing else: [+-] digits [. digits] [e [+-] digits]
 * with a digit in the mantissa. strtod alone would also take "nan", "inf"
 * and hex floats, which no scene should contain. */
static int is_decimal_float(const char *t)
{
    size_t i = 0, digits = 0;
    if (t[i] == '+' || t[i] == '-')
        i++;
    for (; t[i] >= '0' && t[i] <= '9'; i++)
        digits++;
    if (t[i] == '.')
        for (i++; t[i] >= '0' && t[i] <= '9'; i++)
            digits++;
    if (!digits)
        return 0;
    if (t[i] == 'e' || t[i] == 'E') {
        i++;
        if (t[i] == '+' || t[i] == '-')
            i++;
        if (!(t[i] >= '0' && t[i] <= '9'))
            return 0;
        while (t[i] >= '0' && t[i] <= '9')
            i++;
    }
    return t[i] == '\0';
}

static int in_range(double v, const num_range *r)
{
    int lo_ok = r->lo_open ? v > r->lo : v >= r->lo;
    int hi_ok = r->hi_open ? v < r->hi : v <= r->hi;
    return lo_ok && hi_ok;
}

/* Parses field i as a finite real in r. */
static int get_real(parser *p, int i, const char *name, const num_range *r, double *out)
{
    const char *t = field(p, i, name);
    if (!t)
        return -1;
    char q[QUOTE_MAX + 8];
    quote_token(t, q, sizeof q);
    if (!is_decimal_float(t))
        return fail(p, p->f[0], name, "not a decimal number: '%s'", q);
    double v = strtod(t, NULL);
    if (!isfinite(v) || !in_range(v, r))
        return fail(p, p->f[0], name, "must be in %c%g, %g%c, got %s",
                    r->lo_open ? '(' : '[', r->lo, r->hi, r->hi_open ? ')' : ']', q);
    *out = v;
    return 0;
}

/* Parses field i as a decimal whole number in lo..hi. */
static int get_int(parser *p, int i, const char *name, long lo, long hi, int *out)
{
    const char *t = field(p, i, name);
    if (!t)
        return -1;
    char q[QUOTE_MAX + 8];
    quote_token(t, q, sizeof q);
    size_t k = (t[0] == '+' || t[0] == '-') ? 1 : 0;
    if (!t[k] || strspn(t + k, "0123456789") != strlen(t + k))
        return fail(p, p->f[0], name, "not a whole number: '%s'", q);
    errno = 0;
    long v = strtol(t, NULL, 10);
    if (errno == ERANGE || v < lo || v > hi)
        return fail(p, p->f[0], name, "must be %ld..%ld, got %s", lo, hi, q);
    *out = (int)v;
    return 0;
}

/* Parses fields i, i+1 as a point within RANGE_COORD. */
static int get_point(parser *p, int i, const char *nx, const char *ny, blend_pt *pt)
{
    if (get_real(p, i, nx, &RANGE_COORD, &pt->x) != 0)
        return -1;
    return get_real(p, i + 1, ny, &RANGE_COORD, &pt->y);
}

/* ---- scene-wide statements */

static int st_header(parser *p)
{
    int v;
    if (get_int(p, 1, "version", 0, INT_MAX, &v) != 0)
        return -1;
    if (v != SCENE_VERSION)
        return fail(p, p->f[0], "version", "unsupported version %d (this reader knows %d)",
                    v, SCENE_VERSION);
    return no_more(p, 2);
}

static int st_raster(parser *p)
{
    if (get_int(p, 1, "W", 2, BLEND_MAX_DIM, &p->s->w) != 0 ||
        get_int(p, 2, "H", 2, BLEND_MAX_DIM, &p->s->h) != 0)
        return -1;
    return no_more(p, 3);
}

static int st_kmax(parser *p)
{
    if (get_int(p, 1, "K", 1, 255, &p->s->kmax) != 0)
        return -1;
    return no_more(p, 2);
}

/* "gamma G" at fields i, i+1 (the keyword is checked by the caller). */
static int get_gamma(parser *p, int i, double *g)
{
    return get_real(p, i + 1, "G", &RANGE_GAMMA, g);
}

static int st_ramp(parser *p)
{
    blend_ramp r = BLEND_RAMP_DEFAULT;
    const char *kind = field(p, 1, "kind");
    if (!kind)
        return -1;
    if (scene_ramp_from_name(kind, &r.kind) != 0) {
        char q[QUOTE_MAX + 8], names[64];
        quote_token(kind, q, sizeof q);
        db_names_join(scene_ramp_names, ", ", ", ", names, sizeof names);
        return fail(p, "ramp", NULL, "unknown ramp '%s' (%s)", q, names);
    }
    int n = 2;
    switch (r.kind) {
    case BLEND_RAMP_LINEAR:
        break;
    case BLEND_RAMP_OFFSET:
        /* K0 against kmax is checked at the end: kmax may come later. */
        if (get_real(p, 2, "K0", &RANGE_K0, &r.k0) != 0)
            return -1;
        n = 3;
        break;
    case BLEND_RAMP_POWER: {
        if (get_real(p, 2, "P", &RANGE_POWER, &r.p) != 0)
            return -1;
        const char *g = field(p, 3, "gamma");
        if (!g)
            return -1;
        if (strcmp(g, "gamma") != 0)
            return fail(p, "ramp", "gamma", "expected 'gamma G' after P");
        if (get_gamma(p, 3, &r.gamma) != 0)
            return -1;
        n = 5;
        if (p->nf > 5 && strcmp(p->f[5], "a") == 0) {
            if (get_real(p, 6, "A", &RANGE_A, &r.a) != 0)
                return -1;
            n = 7;
        }
        break;
    }
    case BLEND_RAMP_SMOOTH:
        if (p->nf > 2 && strcmp(p->f[2], "gamma") == 0) {
            if (get_gamma(p, 2, &r.gamma) != 0)
                return -1;
            n = 4;
        }
        break;
    }
    if (no_more(p, n) != 0)
        return -1;
    p->s->ramp = r;
    return 0;
}

static int st_method(parser *p)
{
    const char *m = field(p, 1, "name");
    if (!m)
        return -1;
    if (scene_method_from_name(m, &p->s->method) == 0)
        return no_more(p, 2);
    char q[QUOTE_MAX + 8], names[64];
    quote_token(m, q, sizeof q);
    db_names_join(scene_method_names, ", ", ", ", names, sizeof names);
    return fail(p, "method", NULL, "unknown method '%s' (%s)", q, names);
}

static int st_response(parser *p)
{
    const char *g = field(p, 1, "gamma");
    if (!g)
        return -1;
    if (strcmp(g, "gamma") != 0)
        return fail(p, "response", "gamma", "expected 'gamma G'");
    if (get_gamma(p, 1, &p->s->resp_gamma) != 0)
        return -1;
    int n = 3;
    if (p->nf > 3) {
        if (strcmp(p->f[3], "black") != 0)
            return no_more(p, 3);
        if (get_real(p, 4, "B", &RANGE_BLACK, &p->s->resp_black) != 0)
            return -1;
        n = 5;
    }
    return no_more(p, n);
}

/* ---- channels */

static int name_char_ok(char c)
{
    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') ||
           (c >= '0' && c <= '9') || c == '_' || c == '-';
}

static int same_name(const char *a, const char *b)
{
    for (; *a && *b; a++, b++) {
        char x = (*a >= 'A' && *a <= 'Z') ? (char)(*a + 32) : *a;
        char y = (*b >= 'A' && *b <= 'Z') ? (char)(*b + 32) : *b;
        if (x != y)
            return 0;
    }
    return *a == *b;
}

static int check_name(parser *p, const char *name)
{
    /* "render" writes DIR/NAME.png beside DIR/dome.png and DIR/seam.png,
     * and file systems may fold case: the names must not collide there. */
    static const char *const reserved[] = {"dome", "seam"};
    char q[QUOTE_MAX + 8];
    quote_token(name, q, sizeof q);
    size_t len = strlen(name);
    if (len < 1 || len > SCENE_NAME_MAX - 1)
        return fail(p, "channel", "NAME", "must be 1..%d characters, got %zu",
                    SCENE_NAME_MAX - 1, len);
    for (size_t i = 0; i < len; i++)
        if (!name_char_ok(name[i]))
            return fail(p, "channel", "NAME", "'%s' may hold only A-Z a-z 0-9 _ -", q);
    for (size_t i = 0; i < sizeof reserved / sizeof reserved[0]; i++)
        if (same_name(name, reserved[i]))
            return fail(p, "channel", "NAME", "'%s' is reserved (render writes %s.png)",
                        q, reserved[i]);
    const scene *s = p->s;
    for (int c = 0; c < s->nch; c++)
        if (same_name(name, s->ch[c].name))
            return fail(p, "channel", "NAME", "'%s' is already channel %d (line %d)",
                        q, c + 1, s->ch[c].line);
    return 0;
}

/* "0x" hex or decimal digits, then the board's port rules
 * (docs/scene-format.md, "channel"). */
static int get_port(parser *p, int i, int *out)
{
    const char *t = field(p, i, "port");
    if (!t)
        return -1;
    char q[QUOTE_MAX + 8];
    quote_token(t, q, sizeof q);
    int hex = t[0] == '0' && (t[1] == 'x' || t[1] == 'X');
    const char *d = hex ? t + 2 : t;
    const char *set = hex ? "0123456789abcdefABCDEF" : "0123456789";
    if (!*d || strspn(d, set) != strlen(d))
        return fail(p, "channel", "port", "not a port number: '%s'", q);
    errno = 0;
    unsigned long v = strtoul(d, NULL, hex ? 16 : 10);
    if (errno == ERANGE || v < PORT_MIN || v > PORT_MAX)
        return fail(p, "channel", "port", "must be 0x%X..0x%X, got %s", PORT_MIN, PORT_MAX, q);
    if (v % PORT_STEP)
        return fail(p, "channel", "port", "must be a multiple of 0x%X, got %s", PORT_STEP, q);
    *out = (int)v;
    return 0;
}

/* Channel c has ended: it must hold enough rows to fit circles through
 * neighbouring triples on both sides of every arc (thesis Figure 16). */
static int close_channel(parser *p, int c)
{
    const scene_channel *ch = &p->s->ch[c];
    if (ch->nrows >= MIN_ROWS)
        return 0;
    p->line = ch->line;
    return fail(p, "channel", NULL, "'%s' needs at least %d rows, got %d",
                ch->name, MIN_ROWS, ch->nrows);
}

static int st_channel(parser *p)
{
    scene *s = p->s;
    if (!p->seen[ST_RASTER])
        return fail(p, "raster", NULL, "must come before the first channel");
    if (s->nch > 0 && close_channel(p, s->nch - 1) != 0)
        return -1;
    if (s->nch == SCENE_MAX_CHANNELS)
        return fail(p, "channel", NULL, "more than %d channels", SCENE_MAX_CHANNELS);
    const char *name = field(p, 1, "NAME");
    if (!name || check_name(p, name) != 0)
        return -1;
    int port = -1, n = 2;
    if (p->nf > 2) {
        if (strcmp(p->f[2], "port") != 0)
            return no_more(p, 2);
        if (get_port(p, 3, &port) != 0)
            return -1;
        n = 4;
    }
    if (no_more(p, n) != 0)
        return -1;

    /* Every pair of channels is compared once, when the later one starts:
     * both ports are known then, explicit or default. */
    int c = s->nch;
    int mine = port >= 0 ? port : PORT_DEFAULT + PORT_STEP * c;
    for (int o = 0; o < c; o++) {
        if (scene_channel_port(s, o) != mine)
            continue;
        if (port >= 0)
            return fail(p, "channel", "port", "0x%X is already the port of channel '%s' (line %d)",
                        mine, s->ch[o].name, s->ch[o].line);
        return fail(p, "channel", "port",
                    "this channel's default port 0x%X is taken by channel '%s' (line %d)",
                    mine, s->ch[o].name, s->ch[o].line);
    }

    scene_channel *ch = &s->ch[c];
    memset(ch, 0, sizeof *ch);
    memcpy(ch->name, name, strlen(name) + 1);
    ch->port = port;
    ch->line = p->line;
    s->nch = c + 1;
    return 0;
}

static scene_channel *current(parser *p)
{
    return &p->s->ch[p->s->nch - 1];
}

static int st_center(parser *p)
{
    scene_channel *ch = current(p);
    blend_pt c;
    if (get_point(p, 1, "X", "Y", &c) != 0 || no_more(p, 3) != 0)
        return -1;
    ch->cx = c.x;
    ch->cy = c.y;
    ch->has_center = 1;
    return 0;
}

/* Appends a row, growing the array by doubling up to SCENE_MAX_ROWS. The
 * limit is checked first, so no allocation follows a rejected row. */
static int add_row(parser *p, double az, blend_pt inner, blend_pt outer)
{
    int c = p->s->nch - 1;
    scene_channel *ch = &p->s->ch[c];
    if (ch->nrows > 0 && !(az > ch->rows[ch->nrows - 1].az))
        return fail(p, p->f[0], "AZ", "must increase: %g is not above %g (line %d)",
                    az, ch->rows[ch->nrows - 1].az, ch->rows[ch->nrows - 1].line);
    if (ch->nrows >= SCENE_MAX_ROWS)
        return fail(p, p->f[0], NULL, "more than %d rows in channel '%s'",
                    SCENE_MAX_ROWS, ch->name);
    if ((size_t)ch->nrows == p->cap[c]) {
        size_t ncap = p->cap[c] ? p->cap[c] * 2 : ROWS_INITIAL;
        if (ncap > SCENE_MAX_ROWS)
            ncap = SCENE_MAX_ROWS;
        if (ncap > SIZE_MAX / sizeof *ch->rows)
            return fail_oom(p);
        scene_row *r = realloc(ch->rows, ncap * sizeof *r);
        if (!r)
            return fail_oom(p);
        ch->rows = r;
        p->cap[c] = ncap;
    }
    ch->rows[ch->nrows++] = (scene_row){az, inner, outer, p->line};
    return 0;
}

static int st_indicator(parser *p)
{
    double az;
    blend_pt c, a;
    if (get_real(p, 1, "AZ", &RANGE_AZ, &az) != 0 ||
        get_point(p, 2, "CX", "CY", &c) != 0 ||
        get_point(p, 4, "AX", "AY", &a) != 0)
        return -1;
    const char *side = field(p, 6, "side");
    if (!side)
        return -1;
    int inner = strcmp(side, "inner") == 0;
    if (!inner && strcmp(side, "outer") != 0) {
        char q[QUOTE_MAX + 8];
        quote_token(side, q, sizeof q);
        return fail(p, "indicator", "side", "must be inner or outer, got '%s'", q);
    }
    if (no_more(p, 7) != 0)
        return -1;
    /* The boundary point without an indicator mirrors A through the
     * centerline point (thesis "Perceived Blending Region", Figure 8). */
    blend_pt other = blend_imaginary_point(c, a);
    return inner ? add_row(p, az, a, other) : add_row(p, az, other, a);
}

static int st_boundary(parser *p)
{
    double az;
    blend_pt in, out;
    if (get_real(p, 1, "AZ", &RANGE_AZ, &az) != 0 ||
        get_point(p, 2, "IX", "IY", &in) != 0 ||
        get_point(p, 4, "OX", "OY", &out) != 0 ||
        no_more(p, 6) != 0)
        return -1;
    return add_row(p, az, in, out);
}

/* One "projector" key: its name, how many values follow, and where they
 * go. Keys come in any order, each at most once. */
enum { PK_FOV, PK_RADIUS, PK_CENTER, PK_POS, PK_AIM, PK_ROLL, PK_DRIFT, PK_BAND,
       PK_SIDE, PK_COUNT };

static int projector_key(parser *p, int key, int i, scene_projector *pr)
{
    switch (key) {
    case PK_FOV:
        return get_real(p, i, "fov", &RANGE_FOV, &pr->fov_deg);
    case PK_RADIUS:
        return get_real(p, i, "radius", &RANGE_RADIUS, &pr->radius_px);
    case PK_CENTER:
        if (get_real(p, i, "center X", &RANGE_COORD, &pr->cx) != 0)
            return -1;
        return get_real(p, i + 1, "center Y", &RANGE_COORD, &pr->cy);
    case PK_POS:
        for (int k = 0; k < 3; k++)
            if (get_real(p, i + k, "pos", &RANGE_POS, &pr->pos[k]) != 0)
                return -1;
        /* The design eye is the dome's centre; the projector is inside. */
        if (!(pr->pos[0] * pr->pos[0] + pr->pos[1] * pr->pos[1] +
              pr->pos[2] * pr->pos[2] < 1.0))
            return fail(p, "projector", "pos", "must lie inside the unit dome (|pos| < 1)");
        return 0;
    case PK_AIM:
        if (get_real(p, i, "aim AZ", &RANGE_AZ, &pr->aim_az) != 0)
            return -1;
        return get_real(p, i + 1, "aim EL", &RANGE_EL, &pr->aim_el);
    case PK_ROLL:
        return get_real(p, i, "roll", &RANGE_ANGLE, &pr->roll_deg);
    case PK_DRIFT:
        if (get_real(p, i, "drift DX", &RANGE_COORD, &pr->drift[0]) != 0 ||
            get_real(p, i + 1, "drift DY", &RANGE_COORD, &pr->drift[1]) != 0)
            return -1;
        return get_real(p, i + 2, "drift ROT", &RANGE_ANGLE, &pr->drift[2]);
    case PK_BAND:
        return get_real(p, i, "band", &RANGE_BAND, &pr->band_deg);
    default: {
        const char *t = field(p, i, "side");
        if (!t)
            return -1;
        if (strcmp(t, "+1") == 0 || strcmp(t, "1") == 0) {
            pr->side = 1;
            return 0;
        }
        if (strcmp(t, "-1") == 0) {
            pr->side = -1;
            return 0;
        }
        char q[QUOTE_MAX + 8];
        quote_token(t, q, sizeof q);
        return fail(p, "projector", "side", "must be +1 or -1, got '%s'", q);
    }
    }
}

static int st_projector(parser *p)
{
    static const struct { const char *name; int nvals, required; } keys[PK_COUNT] = {
        [PK_FOV] = {"fov", 1, 1},       [PK_RADIUS] = {"radius", 1, 1},
        [PK_CENTER] = {"center", 2, 0}, [PK_POS] = {"pos", 3, 0},
        [PK_AIM] = {"aim", 2, 0},       [PK_ROLL] = {"roll", 1, 0},
        [PK_DRIFT] = {"drift", 3, 0},   [PK_BAND] = {"band", 1, 1},
        [PK_SIDE] = {"side", 1, 1},
    };
    scene_projector pr = {0};
    pr.cx = p->s->w / 2.0;
    pr.cy = p->s->h / 2.0;
    pr.aim_el = 90.0;
    int given[PK_COUNT] = {0};
    for (int i = 1; i < p->nf;) {
        int key = 0;
        while (key < PK_COUNT && strcmp(p->f[i], keys[key].name) != 0)
            key++;
        if (key == PK_COUNT) {
            char q[QUOTE_MAX + 8];
            quote_token(p->f[i], q, sizeof q);
            return fail(p, "projector", NULL, "unknown key '%s'", q);
        }
        if (given[key])
            return fail(p, "projector", keys[key].name, "given twice");
        given[key] = 1;
        if (projector_key(p, key, i + 1, &pr) != 0)
            return -1;
        i += 1 + keys[key].nvals;
    }
    for (int key = 0; key < PK_COUNT; key++)
        if (keys[key].required && !given[key])
            return fail(p, "projector", keys[key].name, "missing (required)");
    pr.present = 1;
    current(p)->proj = pr;
    return 0;
}

/* ---- dispatch */

enum { IN_SCENE = 0, IN_CHANNEL = 1 };
enum { MANY = 0, ONCE = 1 };

static const struct {
    const char *kw;
    int (*parse)(parser *);
    int scope, once;
} STATEMENTS[ST_COUNT] = {
    [ST_HEADER] = {"domeblend-scene", st_header, IN_SCENE, ONCE},
    [ST_RASTER] = {"raster", st_raster, IN_SCENE, ONCE},
    [ST_KMAX] = {"kmax", st_kmax, IN_SCENE, ONCE},
    [ST_RAMP] = {"ramp", st_ramp, IN_SCENE, ONCE},
    [ST_METHOD] = {"method", st_method, IN_SCENE, ONCE},
    [ST_RESPONSE] = {"response", st_response, IN_SCENE, ONCE},
    [ST_CHANNEL] = {"channel", st_channel, IN_SCENE, MANY},
    [ST_CENTER] = {"center", st_center, IN_CHANNEL, ONCE},
    [ST_INDICATOR] = {"indicator", st_indicator, IN_CHANNEL, MANY},
    [ST_BOUNDARY] = {"boundary", st_boundary, IN_CHANNEL, MANY},
    [ST_PROJECTOR] = {"projector", st_projector, IN_CHANNEL, ONCE},
};

static int statement(parser *p)
{
    const char *kw = p->f[0];
    int st = 0;
    while (st < ST_COUNT && strcmp(kw, STATEMENTS[st].kw) != 0)
        st++;
    char q[QUOTE_MAX + 8];
    quote_token(kw, q, sizeof q);
    if (!p->seen[ST_HEADER] && st != ST_HEADER)
        return fail(p, "domeblend-scene", NULL,
                    "the first statement must be 'domeblend-scene %d', got '%s'", SCENE_VERSION, q);
    if (st == ST_COUNT)
        return fail(p, q, NULL, "unknown keyword '%s'", q);
    int *seen;
    if (STATEMENTS[st].scope == IN_CHANNEL) {
        if (p->s->nch == 0)
            return fail(p, kw, NULL, "outside a channel: it belongs after a 'channel' statement");
        seen = &p->ch_seen[p->s->nch - 1][st];
    } else {
        seen = &p->seen[st];
    }
    if (STATEMENTS[st].once && *seen)
        return fail(p, kw, NULL, "given twice (first on line %d)", *seen);
    if (STATEMENTS[st].parse(p) != 0)
        return -1;
    *seen = p->line;
    return 0;
}

/* Copies line [b, b+n) into p->buf and splits it into p->f. */
static int split_line(parser *p, const char *b, size_t n)
{
    if (memchr(b, '\0', n))
        return fail(p, "", NULL, "NUL byte");
    if (n > 0 && b[n - 1] == '\r')
        n--;    /* CRLF */
    if (n > LINE_MAX_BYTES)
        return fail(p, "", NULL, "line longer than %d bytes", LINE_MAX_BYTES);
    memcpy(p->buf, b, n);
    p->buf[n] = '\0';
    char *hash = strchr(p->buf, '#');
    if (hash)
        *hash = '\0';
    p->nf = 0;
    for (char *c = p->buf; *c;) {
        if (*c == ' ' || *c == '\t') {
            *c++ = '\0';
            continue;
        }
        if (p->nf == MAX_FIELDS)
            return fail(p, "", NULL, "more than %d fields", MAX_FIELDS);
        p->f[p->nf++] = c;
        while (*c && *c != ' ' && *c != '\t')
            c++;
    }
    return 0;
}

/* Checks that need the whole file, reported at the end of the file (one
 * past the last line) or at the line the problem belongs to. */
static int finish(parser *p, int eof_line)
{
    scene *s = p->s;
    p->line = eof_line;
    if (!p->seen[ST_HEADER])
        return fail(p, "domeblend-scene", NULL, "missing: the file has no statements");
    if (!p->seen[ST_RASTER])
        return fail(p, "raster", NULL, "missing: the scene has no raster statement");
    if (s->nch == 0)
        return fail(p, "channel", NULL, "no channel");
    if (close_channel(p, s->nch - 1) != 0)
        return -1;
    if (s->ramp.kind == BLEND_RAMP_OFFSET && s->ramp.k0 > s->kmax) {
        p->line = p->seen[ST_RAMP];
        return fail(p, "ramp", "K0", "must be 0..kmax (%d), got %g", s->kmax, s->ramp.k0);
    }
    return 0;
}

static void scene_defaults(scene *s)
{
    memset(s, 0, sizeof *s);
    s->kmax = 255;
    s->ramp = BLEND_RAMP_DEFAULT;
    s->method = BLEND_QUADRANT;
    s->resp_gamma = 1.0;
    s->resp_black = 0.0;
}

int scene_parse(const char *text, size_t len, scene *s, blend_error *err)
{
    /* ~4.6 KiB on the stack: the rows are the only allocation (scene.h). */
    parser state = {0}, *p = &state;
    memset(err, 0, sizeof *err);
    scene_defaults(s);
    p->s = s;
    p->err = err;
    int rc = 0;
    size_t pos = 0;
    while (rc == 0 && pos < len) {
        p->line++;
        const char *b = text + pos;
        const char *nl = memchr(b, '\n', len - pos);
        size_t n = nl ? (size_t)(nl - b) : len - pos;
        pos += n + (nl ? 1 : 0);
        rc = split_line(p, b, n);
        if (rc == 0 && p->nf > 0)
            rc = statement(p);
    }
    if (rc == 0)
        rc = finish(p, p->line + 1);
    if (rc != 0) {
        scene_free(s);
        return -1;
    }
    return 0;
}

void scene_free(scene *s)
{
    if (!s)
        return;
    for (int c = 0; c < SCENE_MAX_CHANNELS; c++) {
        free(s->ch[c].rows);
        s->ch[c].rows = NULL;
        s->ch[c].nrows = 0;
    }
    s->nch = 0;
}

int scene_channel_port(const scene *s, int c)
{
    return s->ch[c].port >= 0 ? s->ch[c].port : PORT_DEFAULT + PORT_STEP * c;
}

void scene_channel_input(const scene *s, int c, blend_pt *pts, blend_channel *ch)
{
    const scene_channel *sc = &s->ch[c];
    int n = sc->nrows;
    for (int i = 0; i < n; i++) {
        pts[i] = sc->rows[i].inner;
        pts[n + i] = sc->rows[i].outer;
    }
    *ch = (blend_channel){
        .w = s->w, .h = s->h,
        .cx = sc->has_center ? sc->cx : s->w / 2.0,
        .cy = sc->has_center ? sc->cy : s->h / 2.0,
        .n = n, .inner = pts, .outer = pts + n,
        .kmax = s->kmax, .ramp = s->ramp, .method = s->method,
    };
}

const char *const scene_method_names[] = {
    [BLEND_QUADRANT] = "quadrant",
    [BLEND_OCTANT] = "octant",
    [BLEND_NORMAL] = "normal",
    NULL,
};

const char *const scene_ramp_names[] = {
    [BLEND_RAMP_LINEAR] = "linear",
    [BLEND_RAMP_OFFSET] = "offset",
    [BLEND_RAMP_POWER] = "power",
    [BLEND_RAMP_SMOOTH] = "smooth",
    NULL,
};

const char *scene_method_name(blend_method m)
{
    return db_name_of(scene_method_names, (int)m);
}

const char *scene_ramp_name(blend_ramp_kind k)
{
    return db_name_of(scene_ramp_names, (int)k);
}

int scene_method_from_name(const char *name, blend_method *m)
{
    int v = db_name_find(scene_method_names, name);
    if (v < 0)
        return -1;
    *m = (blend_method)v;
    return 0;
}

int scene_ramp_from_name(const char *name, blend_ramp_kind *k)
{
    int v = db_name_find(scene_ramp_names, name);
    if (v < 0)
        return -1;
    *k = (blend_ramp_kind)v;
    return 0;
}
