/* SPDX-License-Identifier: MIT */
/*
 * hw/conform/conform.c — the register-level conformance suite (docs/remote.md,
 * "Conformance checks"; every rule from docs/registers.md).
 *
 * A check is a function of a conform_ctx: it talks to the board only
 * through conform_out / conform_in / conform_expect*, which count the
 * check's bus accesses and keep the first difference. Block reads
 * (isa_insb) read back lines and the palette, so a board behind a socket
 * answers a whole line in one round trip. Checks stop at their first
 * difference (CONFORM_TRY).
 */
#include "hw/conform/conform.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "hw/model/flow.h"
#include "hw/model/gc.h"

#define CONFORM_GOLDEN_H    64   /* lines of the random check's golden board */
#define CONFORM_TIMED       1000 /* writes of the access-time check */
#define CONFORM_SATURATE    300  /* errors of errcnt-saturates */

#ifdef __GNUC__
#define CONFORM_PRINTF(f, a) __attribute__((format(printf, f, a)))
#else
#define CONFORM_PRINTF(f, a)
#endif

typedef struct {
    isa_bus *bus;
    const conform_options *o;
    uint16_t base;
    int w, h;
    conform_result *r;
    long step;                  /* bus accesses of the current check */
    uint8_t *row;               /* max(w, 768) bytes for block reads */
    db_status st;               /* a failure of the run itself */
    gc_flow flow[2];            /* posted writes of the board and the second */
    uint8_t qrest[2];           /* their QFREE at rest (0xFF: no limit) */
    int cur;                    /* 0: the board under test, 1: the second */
} conform_ctx;

/* Leaves the current check at its first difference. */
#define CONFORM_TRY(x) do { if (!(x)) return; } while (0)

/* ---- bus access, counted, and the first difference ---------------------- */

/* Reads of the flow control (hw/model/flow.h): steps of the check like any. */
static void conform_flow_in(void *ctx, uint16_t reg, uint8_t *buf, size_t n)
{
    conform_ctx *c = ctx;
    c->step += (long)n;
    isa_insb(c->bus, (uint16_t)(c->base + reg), buf, n);
}

/* The posted writes of the current board. */
static gc_flow *conform_flow(conform_ctx *c)
{
    return &c->flow[c->cur];
}

/* QFREE of the current board at rest: 0xFF, or its queue's depth. */
static uint8_t conform_qrest(const conform_ctx *c)
{
    return c->qrest[c->cur];
}

/* Every check follows the credit rule of docs/registers.md, "Posted
 * writes", as a driver does: on a board that reads QFREE 0xFF (the golden
 * model) it adds no access at all. */
static void conform_out(conform_ctx *c, uint16_t reg, uint8_t v)
{
    if (reg == GC_REG_DATA || reg == GC_REG_FILL)
        gc_flow_post(conform_flow(c));
    c->step++;
    isa_outb(c->bus, (uint16_t)(c->base + reg), v);
    if (reg == GC_REG_CTRL && (v & ~GC_CTRL_MASK) == 0 && (v & GC_CTRL_RESET))
        gc_flow_forget(conform_flow(c));
}

/* DATA, STATUS and QFREE are read as they are at rest: after STATUS.BUSY
 * is 0 on a board that posts writes (none of the others wait). */
static void conform_settle(conform_ctx *c, uint16_t reg)
{
    if (reg == GC_REG_DATA || reg == GC_REG_STATUS || reg == GC_REG_QFREE)
        (void)gc_flow_drain(conform_flow(c));
}

static uint8_t conform_in(conform_ctx *c, uint16_t reg)
{
    conform_settle(c, reg);
    c->step++;
    return isa_inb(c->bus, (uint16_t)(c->base + reg));
}

/* Records a difference at access step (the first one wins). 1 when equal. */
static int conform_diff(conform_ctx *c, uint16_t reg, uint8_t want, uint8_t got, long step)
{
    if (want == got)
        return 1;
    conform_result *r = c->r;
    if (r->verdict != CONFORM_FAIL) {
        r->verdict = CONFORM_FAIL;
        r->has_diff = 1;
        r->expected = want;
        r->got = got;
        r->port = (uint16_t)(c->base + reg);
        r->step = step;
    }
    return 0;
}

CONFORM_PRINTF(2, 3)
static int conform_fail_note(conform_ctx *c, const char *fmt, ...)
{
    if (c->r->verdict != CONFORM_FAIL) {
        c->r->verdict = CONFORM_FAIL;
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(c->r->note, sizeof c->r->note, fmt, ap);
        va_end(ap);
    }
    return 0;
}

static int conform_expect(conform_ctx *c, uint16_t reg, uint8_t want)
{
    uint8_t got = conform_in(c, reg);
    return conform_diff(c, reg, want, got, c->step);
}

/* A 16-bit register: its LO port, then its HI port. */
static int conform_expect16(conform_ctx *c, uint16_t lo, unsigned want)
{
    return conform_expect(c, lo, (uint8_t)(want & 0xFF)) &&
           conform_expect(c, (uint16_t)(lo + 1), (uint8_t)(want >> 8));
}

static void conform_set16(conform_ctx *c, uint16_t lo, unsigned v)
{
    conform_out(c, lo, (uint8_t)(v & 0xFF));
    conform_out(c, (uint16_t)(lo + 1), (uint8_t)(v >> 8));
}

static void conform_set_xy(conform_ctx *c, unsigned x, unsigned y)
{
    conform_set16(c, GC_REG_XLO, x);
    conform_set16(c, GC_REG_YLO, y);
}

static void conform_reset(conform_ctx *c)
{
    conform_out(c, GC_REG_CTRL, GC_CTRL_RESET);
}

static int conform_expect_status(conform_ctx *c, uint8_t status, uint8_t errcnt)
{
    return conform_expect(c, GC_REG_STATUS, status) && conform_expect(c, GC_REG_ERRCNT, errcnt);
}

/* n reads of reg in one block, compared with want[0..n). */
static int conform_expect_block(conform_ctx *c, uint16_t reg, const uint8_t *want, size_t n)
{
    conform_settle(c, reg);
    long first = c->step;
    isa_insb(c->bus, (uint16_t)(c->base + reg), c->row, n);
    c->step += (long)n;
    for (size_t i = 0; i < n; i++)
        if (!conform_diff(c, reg, want[i], c->row[i], first + 1 + (long)i))
            return 0;
    return 1;
}

/* Pixels x..x+n-1 of line y, read back through DATA, against want[]. */
static int conform_expect_row(conform_ctx *c, unsigned x, unsigned y, const uint8_t *want,
                              size_t n)
{
    conform_set_xy(c, x, y);
    return conform_expect_block(c, GC_REG_DATA, want, n);
}

/* The same against one value. */
static int conform_expect_fill(conform_ctx *c, unsigned x, unsigned y, uint8_t v, size_t n)
{
    uint8_t want[256];
    memset(want, v, sizeof want);
    for (size_t done = 0; done < n; done += sizeof want) {
        size_t k = n - done < sizeof want ? n - done : sizeof want;
        if (!conform_expect_row(c, (unsigned)(x + done), y, want, k))
            return 0;
    }
    return 1;
}

static int conform_expect_pixel(conform_ctx *c, unsigned x, unsigned y, uint8_t v)
{
    conform_set_xy(c, x, y);
    return conform_expect(c, GC_REG_DATA, v);
}

static void conform_fill(conform_ctx *c, unsigned x0, unsigned x1, unsigned y, uint8_t v)
{
    conform_set_xy(c, x0, y);
    conform_set16(c, GC_REG_XENDLO, x1);
    conform_out(c, GC_REG_FILL, v);
}

static void conform_pal_write(conform_ctx *c, uint8_t i, uint8_t r, uint8_t g, uint8_t b)
{
    conform_out(c, GC_REG_PALWIDX, i);
    conform_out(c, GC_REG_PALDATA, r);
    conform_out(c, GC_REG_PALDATA, g);
    conform_out(c, GC_REG_PALDATA, b);
}

static int conform_expect_entry(conform_ctx *c, uint8_t i, uint8_t r, uint8_t g, uint8_t b)
{
    conform_out(c, GC_REG_PALRIDX, i);
    const uint8_t want[3] = {r, g, b};
    return conform_expect_block(c, GC_REG_PALDATA, want, 3);
}

/* The line the checks write on: 1, or 0 on a 1-line board. */
static unsigned conform_line(const conform_ctx *c)
{
    return c->h > 1 ? 1u : 0u;
}

/* ---- Port map, reset values, CTRL ------------------------------------------ */

static void conform_check_id(conform_ctx *c)
{
    CONFORM_TRY(conform_expect(c, GC_REG_ID, GC_ID_VALUE));
    conform_out(c, GC_REG_XLO, 0x5A);
    CONFORM_TRY(conform_expect(c, GC_REG_ID, GC_ID_VALUE));
}

/* QFREE (formerly RSVD): 0xFF, no limit, or the queue's depth at rest,
 * the same on every read (docs/registers.md, "Posted writes"). */
static void conform_check_rsvd(conform_ctx *c)
{
    uint8_t rest = conform_qrest(c);
    if (rest == 0) {
        conform_fail_note(c, "QFREE reads 0x00 at rest: want 0xFF or a depth 1..254");
        return;
    }
    CONFORM_TRY(conform_expect(c, GC_REG_QFREE, rest));
    CONFORM_TRY(conform_expect(c, GC_REG_QFREE, rest));
}

/* Every register dirty, a palette write cut short, STATUS and ERRCNT set. */
static void conform_dirty(conform_ctx *c)
{
    conform_set_xy(c, 0xFFFF, 0x0101);
    conform_set16(c, GC_REG_XENDLO, 0x0202);
    conform_out(c, GC_REG_FILL, 0x99);          /* refused: SPAN, latched */
    conform_out(c, GC_REG_PALWIDX, 5);
    conform_out(c, GC_REG_PALDATA, 1);          /* one component of three */
    conform_out(c, GC_REG_PALRIDX, 7);
    (void)conform_in(c, GC_REG_PALDATA);
    conform_out(c, GC_REG_ID, 0);               /* RO */
}

static void conform_check_reset_registers(conform_ctx *c)
{
    conform_dirty(c);
    conform_reset(c);
    static const uint16_t zero[] = {GC_REG_XLO, GC_REG_XHI, GC_REG_YLO, GC_REG_YHI,
                                    GC_REG_XENDLO, GC_REG_XENDHI, GC_REG_FILL, GC_REG_PALWIDX,
                                    GC_REG_PALRIDX, GC_REG_STATUS, GC_REG_ERRCNT, GC_REG_CTRL};
    for (size_t i = 0; i < sizeof zero / sizeof zero[0]; i++)
        CONFORM_TRY(conform_expect(c, zero[i], 0x00));
    CONFORM_TRY(conform_expect(c, GC_REG_ID, GC_ID_VALUE));
    CONFORM_TRY(conform_expect(c, GC_REG_QFREE, conform_qrest(c)));
    /* The cut-short palette write was dropped: three writes fill entry 0. */
    conform_pal_write(c, 0, 10, 20, 30);
    CONFORM_TRY(conform_expect_entry(c, 0, 10, 20, 30));
    CONFORM_TRY(conform_expect_entry(c, 5, 5, 5, 5));
}

static void conform_check_reset_memory(conform_ctx *c)
{
    unsigned w = (unsigned)c->w, h = (unsigned)c->h;
    conform_fill(c, 0, w - 1, 0, 0x11);
    conform_fill(c, 0, w - 1, h - 1, 0x22);
    conform_set_xy(c, w / 2, h / 2);
    conform_out(c, GC_REG_DATA, 0x33);
    conform_reset(c);
    CONFORM_TRY(conform_expect_fill(c, 0, 0, 0, w));
    CONFORM_TRY(conform_expect_fill(c, 0, h / 2, 0, w));
    CONFORM_TRY(conform_expect_fill(c, 0, h - 1, 0, w));
}

static void conform_check_reset_palette(conform_ctx *c)
{
    conform_pal_write(c, 0, 1, 2, 3);
    conform_pal_write(c, 128, 4, 5, 6);
    conform_pal_write(c, 255, 7, 8, 9);
    conform_reset(c);
    uint8_t grey[768];
    for (int i = 0; i < 768; i++)
        grey[i] = (uint8_t)(i / 3);
    conform_out(c, GC_REG_PALRIDX, 0);
    CONFORM_TRY(conform_expect_block(c, GC_REG_PALDATA, grey, sizeof grey));
}

static void conform_check_ctrl_reads_zero(conform_ctx *c)
{
    conform_out(c, GC_REG_CTRL, 0x00);          /* "nothing": not an error */
    CONFORM_TRY(conform_expect(c, GC_REG_CTRL, 0x00));
    CONFORM_TRY(conform_expect_status(c, 0, 0));
    conform_out(c, GC_REG_CTRL, GC_CTRL_CLEAR);
    CONFORM_TRY(conform_expect(c, GC_REG_CTRL, 0x00));
}

static void conform_check_ctrl_invalid(conform_ctx *c)
{
    unsigned y = conform_line(c);
    conform_set_xy(c, 2, y);
    conform_out(c, GC_REG_DATA, 0x44);
    conform_out(c, GC_REG_CTRL, 0x80);
    CONFORM_TRY(conform_expect_status(c, GC_ST_CTRL, 1));
    conform_out(c, GC_REG_CTRL, GC_CTRL_RESET | 0x04);  /* ignored whole: no reset */
    CONFORM_TRY(conform_expect_status(c, GC_ST_CTRL, 2));
    conform_out(c, GC_REG_CTRL, GC_CTRL_CLEAR | 0x10);  /* ignored whole: no clear */
    CONFORM_TRY(conform_expect_status(c, GC_ST_CTRL, 3));
    CONFORM_TRY(conform_expect_pixel(c, 2, y, 0x44));
    CONFORM_TRY(conform_expect(c, GC_REG_CTRL, 0x00));
}

static void conform_check_ctrl_reset_clear(conform_ctx *c)
{
    conform_set_xy(c, 1, 0);
    conform_out(c, GC_REG_DATA, 0x55);
    conform_out(c, GC_REG_RSVD, 0);
    conform_out(c, GC_REG_CTRL, GC_CTRL_RESET | GC_CTRL_CLEAR);
    CONFORM_TRY(conform_expect_status(c, 0, 0));
    CONFORM_TRY(conform_expect16(c, GC_REG_XLO, 0));
    CONFORM_TRY(conform_expect_pixel(c, 1, 0, 0));
}

/* ---- address registers --------------------------------------------------------- */

/* LO and HI of the register at lo change only their own byte. */
static void conform_lo_hi(conform_ctx *c, uint16_t lo)
{
    conform_out(c, lo, 0x34);
    conform_out(c, (uint16_t)(lo + 1), 0x12);
    CONFORM_TRY(conform_expect16(c, lo, 0x1234));
    conform_out(c, lo, 0xCD);
    CONFORM_TRY(conform_expect16(c, lo, 0x12CD));
    conform_out(c, (uint16_t)(lo + 1), 0xAB);
    CONFORM_TRY(conform_expect16(c, lo, 0xABCD));
}

static void conform_check_x_lo_hi(conform_ctx *c) { conform_lo_hi(c, GC_REG_XLO); }
static void conform_check_y_lo_hi(conform_ctx *c) { conform_lo_hi(c, GC_REG_YLO); }
static void conform_check_xend_lo_hi(conform_ctx *c) { conform_lo_hi(c, GC_REG_XENDLO); }

/* ---- DATA ------------------------------------------------------------------------ */

/* Up to 64 values with every bit both set and clear. */
static size_t conform_pattern(const conform_ctx *c, uint8_t *v)
{
    size_t n = c->w < 64 ? (size_t)c->w : 64;
    static const uint8_t head[] = {0xFF, 0x00, 0x01, 0x02, 0x04, 0x08, 0x10, 0x20,
                                   0x40, 0x80, 0x55, 0xAA, 0xFE, 0x7F};
    for (size_t i = 0; i < n; i++)
        v[i] = i < sizeof head ? head[i] : (uint8_t)(i * 37 + 0x5A);
    return n;
}

static void conform_check_data_write_read(conform_ctx *c)
{
    uint8_t v[64];
    size_t n = conform_pattern(c, v);
    unsigned y = conform_line(c);
    conform_set_xy(c, 0, y);
    for (size_t i = 0; i < n; i++)
        conform_out(c, GC_REG_DATA, v[i]);
    CONFORM_TRY(conform_expect_row(c, 0, y, v, n));
    CONFORM_TRY(conform_expect_status(c, 0, 0));
}

static void conform_check_data_autoinc_write(conform_ctx *c)
{
    unsigned n = (unsigned)c->w - 1 < 10 ? (unsigned)c->w - 1 : 10, y = conform_line(c);
    conform_set_xy(c, 1, y);
    for (unsigned i = 0; i < n; i++)
        conform_out(c, GC_REG_DATA, (uint8_t)(0x80 + i));
    CONFORM_TRY(conform_expect16(c, GC_REG_XLO, 1 + n));
    CONFORM_TRY(conform_expect16(c, GC_REG_YLO, y));
    CONFORM_TRY(conform_expect_pixel(c, 1 + n - 1, y, (uint8_t)(0x80 + n - 1)));
}

static void conform_check_data_autoinc_read(conform_ctx *c)
{
    unsigned n = (unsigned)c->w - 1 < 10 ? (unsigned)c->w - 1 : 10, y = conform_line(c);
    conform_set_xy(c, 1, y);
    for (unsigned i = 0; i < n; i++)
        (void)conform_in(c, GC_REG_DATA);
    CONFORM_TRY(conform_expect16(c, GC_REG_XLO, 1 + n));
    CONFORM_TRY(conform_expect16(c, GC_REG_YLO, y));
}

static void conform_check_data_last_pixel(conform_ctx *c)
{
    unsigned w = (unsigned)c->w, h = (unsigned)c->h;
    conform_set_xy(c, w - 1, h - 1);
    conform_out(c, GC_REG_DATA, 0x5C);
    CONFORM_TRY(conform_expect16(c, GC_REG_XLO, w));
    CONFORM_TRY(conform_expect_status(c, 0, 0));
    CONFORM_TRY(conform_expect_pixel(c, w - 1, h - 1, 0x5C));
}

static void conform_check_data_no_wrap(conform_ctx *c)
{
    unsigned w = (unsigned)c->w;
    conform_set_xy(c, w - 1, 0);
    conform_out(c, GC_REG_DATA, 0x21);
    conform_out(c, GC_REG_DATA, 0x22);          /* X = W: an address error */
    CONFORM_TRY(conform_expect16(c, GC_REG_XLO, w));
    CONFORM_TRY(conform_expect16(c, GC_REG_YLO, 0));
    CONFORM_TRY(conform_expect_status(c, GC_ST_ADDR, 1));
    CONFORM_TRY(conform_expect_pixel(c, 0, 1, 0x00));
    CONFORM_TRY(conform_expect_pixel(c, w - 1, 0, 0x21));
}

/* ---- ADDR errors ---------------------------------------------------------------------- */

static void conform_check_addr_x(conform_ctx *c)
{
    unsigned w = (unsigned)c->w;
    conform_set_xy(c, w, 0);
    conform_out(c, GC_REG_DATA, 0x77);
    CONFORM_TRY(conform_expect_status(c, GC_ST_ADDR, 1));
    CONFORM_TRY(conform_expect16(c, GC_REG_XLO, w));
    conform_set_xy(c, 0xFFFF, 0);
    conform_out(c, GC_REG_DATA, 0x77);
    CONFORM_TRY(conform_expect16(c, GC_REG_XLO, 0xFFFF));
    CONFORM_TRY(conform_expect_status(c, GC_ST_ADDR, 2));
    CONFORM_TRY(conform_expect_fill(c, 0, 0, 0, w));
    CONFORM_TRY(conform_expect_fill(c, 0, 1, 0, w));
}

static void conform_check_addr_y(conform_ctx *c)
{
    unsigned w = (unsigned)c->w, h = (unsigned)c->h;
    conform_set_xy(c, 0, h);
    conform_out(c, GC_REG_DATA, 0x77);
    CONFORM_TRY(conform_expect_status(c, GC_ST_ADDR, 1));
    CONFORM_TRY(conform_expect16(c, GC_REG_XLO, 0));
    CONFORM_TRY(conform_expect16(c, GC_REG_YLO, h));
    CONFORM_TRY(conform_expect_fill(c, 0, h - 1, 0, w));
    CONFORM_TRY(conform_expect_fill(c, 0, 0, 0, w));
}

static void conform_check_addr_read(conform_ctx *c)
{
    unsigned w = (unsigned)c->w, h = (unsigned)c->h;
    conform_set_xy(c, w, 0);
    CONFORM_TRY(conform_expect(c, GC_REG_DATA, 0xFF));
    CONFORM_TRY(conform_expect16(c, GC_REG_XLO, w));
    CONFORM_TRY(conform_expect_status(c, GC_ST_ADDR, 1));
    conform_set_xy(c, 0, h);
    CONFORM_TRY(conform_expect(c, GC_REG_DATA, 0xFF));
    CONFORM_TRY(conform_expect16(c, GC_REG_XLO, 0));
    CONFORM_TRY(conform_expect_status(c, GC_ST_ADDR, 2));
}

/* ---- FILL ------------------------------------------------------------------------------- */

static void conform_check_fill_inclusive(conform_ctx *c)
{
    unsigned w = (unsigned)c->w, y = conform_line(c);
    conform_fill(c, 1, w - 2, y, 0x3C);
    CONFORM_TRY(conform_expect_pixel(c, 0, y, 0x00));
    CONFORM_TRY(conform_expect_fill(c, 1, y, 0x3C, w - 2));
    CONFORM_TRY(conform_expect_pixel(c, w - 1, y, 0x00));
    CONFORM_TRY(conform_expect_status(c, 0, 0));
}

static void conform_check_fill_one_pixel(conform_ctx *c)
{
    unsigned y = conform_line(c);
    conform_fill(c, 2, 2, y, 0x99);
    CONFORM_TRY(conform_expect_status(c, 0, 0));
    CONFORM_TRY(conform_expect16(c, GC_REG_XLO, 3));
    const uint8_t want[3] = {0x00, 0x99, 0x00};
    CONFORM_TRY(conform_expect_row(c, 1, y, want, 3));
}

static void conform_check_fill_x_after(conform_ctx *c)
{
    unsigned w = (unsigned)c->w, y = conform_line(c);
    unsigned x1 = w - 2;
    conform_fill(c, 0, x1, y, 0x17);
    CONFORM_TRY(conform_expect16(c, GC_REG_XLO, x1 + 1));
    CONFORM_TRY(conform_expect16(c, GC_REG_XENDLO, x1));
    CONFORM_TRY(conform_expect16(c, GC_REG_YLO, y));
    /* Then the same as DATA from there on: the next pixel is X1 + 1. */
    conform_out(c, GC_REG_DATA, 0x18);
    CONFORM_TRY(conform_expect_pixel(c, x1 + 1, y, 0x18));
    CONFORM_TRY(conform_expect_status(c, 0, 0));
}

static void conform_check_fill_latch(conform_ctx *c)
{
    unsigned y = conform_line(c);
    conform_fill(c, 0, 1, y, 0xA7);
    CONFORM_TRY(conform_expect(c, GC_REG_FILL, 0xA7));
    conform_out(c, GC_REG_FILL, 0x3C);          /* X = 2 > XEND = 1: refused, latched */
    CONFORM_TRY(conform_expect(c, GC_REG_FILL, 0x3C));
    CONFORM_TRY(conform_expect_status(c, GC_ST_SPAN, 1));
    CONFORM_TRY(conform_expect_pixel(c, 2, y, 0x00));
}

/* A refused FILL: SPAN, one error, X kept, line y unchanged (all 0). */
static void conform_span_refused(conform_ctx *c, unsigned x, unsigned y, unsigned xend)
{
    conform_set_xy(c, x, y);
    conform_set16(c, GC_REG_XENDLO, xend);
    conform_out(c, GC_REG_FILL, 0x66);
    CONFORM_TRY(conform_expect_status(c, GC_ST_SPAN, 1));
    CONFORM_TRY(conform_expect16(c, GC_REG_XLO, x));
    CONFORM_TRY(conform_expect(c, GC_REG_FILL, 0x66));
    unsigned line = y < (unsigned)c->h ? y : (unsigned)c->h - 1;
    CONFORM_TRY(conform_expect_fill(c, 0, line, 0x00, (size_t)c->w));
}

static void conform_check_span_y(conform_ctx *c) { conform_span_refused(c, 0, (unsigned)c->h, 1); }
static void conform_check_span_x(conform_ctx *c)
{
    conform_span_refused(c, (unsigned)c->w, 0, (unsigned)c->w);
}
static void conform_check_span_xend_past(conform_ctx *c)
{
    conform_span_refused(c, 0, 0, (unsigned)c->w);
}
static void conform_check_span_xend_before(conform_ctx *c) { conform_span_refused(c, 3, 0, 2); }

/* ---- palette ------------------------------------------------------------------------------ */

static void conform_check_pal_write_read(conform_ctx *c)
{
    conform_pal_write(c, 17, 0xC1, 0x52, 0x0E);
    conform_pal_write(c, 200, 0x00, 0xFF, 0x80);
    CONFORM_TRY(conform_expect_entry(c, 17, 0xC1, 0x52, 0x0E));
    CONFORM_TRY(conform_expect_entry(c, 200, 0x00, 0xFF, 0x80));
    CONFORM_TRY(conform_expect_entry(c, 16, 16, 16, 16));
    CONFORM_TRY(conform_expect_entry(c, 18, 18, 18, 18));
    CONFORM_TRY(conform_expect_status(c, 0, 0));
}

static void conform_check_pal_component_order(conform_ctx *c)
{
    conform_pal_write(c, 40, 0x11, 0x22, 0x33);
    CONFORM_TRY(conform_expect_entry(c, 40, 0x11, 0x22, 0x33));
}

static void conform_check_pal_index(conform_ctx *c)
{
    conform_out(c, GC_REG_PALWIDX, 10);
    CONFORM_TRY(conform_expect(c, GC_REG_PALWIDX, 10));
    conform_out(c, GC_REG_PALDATA, 1);
    conform_out(c, GC_REG_PALDATA, 2);
    CONFORM_TRY(conform_expect(c, GC_REG_PALWIDX, 10));
    conform_out(c, GC_REG_PALDATA, 3);
    CONFORM_TRY(conform_expect(c, GC_REG_PALWIDX, 11));
    conform_out(c, GC_REG_PALRIDX, 10);
    CONFORM_TRY(conform_expect(c, GC_REG_PALRIDX, 10));
    CONFORM_TRY(conform_expect(c, GC_REG_PALDATA, 1));
    CONFORM_TRY(conform_expect(c, GC_REG_PALDATA, 2));
    CONFORM_TRY(conform_expect(c, GC_REG_PALRIDX, 10));
    CONFORM_TRY(conform_expect(c, GC_REG_PALDATA, 3));
    CONFORM_TRY(conform_expect(c, GC_REG_PALRIDX, 11));
    CONFORM_TRY(conform_expect(c, GC_REG_PALDATA, 11));  /* entry 11, still grey */
}

static void conform_check_pal_wrap(conform_ctx *c)
{
    conform_out(c, GC_REG_PALWIDX, 255);
    for (int i = 0; i < 6; i++)
        conform_out(c, GC_REG_PALDATA, (uint8_t)(0xF0 + i));
    CONFORM_TRY(conform_expect(c, GC_REG_PALWIDX, 1));
    conform_out(c, GC_REG_PALRIDX, 255);
    const uint8_t want[6] = {0xF0, 0xF1, 0xF2, 0xF3, 0xF4, 0xF5};
    CONFORM_TRY(conform_expect_block(c, GC_REG_PALDATA, want, 6));
    CONFORM_TRY(conform_expect(c, GC_REG_PALRIDX, 1));
}

static void conform_check_pal_cut_short(conform_ctx *c)
{
    conform_pal_write(c, 50, 1, 2, 3);
    for (int comps = 1; comps <= 2; comps++) {
        conform_out(c, GC_REG_PALWIDX, 50);
        for (int k = 0; k < comps; k++)
            conform_out(c, GC_REG_PALDATA, 0xEE);
        conform_out(c, GC_REG_PALWIDX, 50);     /* abandons the partial entry */
        CONFORM_TRY(conform_expect_entry(c, 50, 1, 2, 3));
        CONFORM_TRY(conform_expect(c, GC_REG_PALWIDX, 50));
    }
    conform_out(c, GC_REG_PALDATA, 7);           /* a fresh triple stores only itself */
    conform_out(c, GC_REG_PALDATA, 8);
    conform_out(c, GC_REG_PALDATA, 9);
    CONFORM_TRY(conform_expect_entry(c, 50, 7, 8, 9));
    CONFORM_TRY(conform_expect_entry(c, 51, 51, 51, 51));
}

static void conform_check_pal_sides_independent(conform_ctx *c)
{
    conform_out(c, GC_REG_PALWIDX, 5);
    conform_out(c, GC_REG_PALRIDX, 9);
    conform_out(c, GC_REG_PALDATA, 0x10);
    CONFORM_TRY(conform_expect(c, GC_REG_PALDATA, 9));   /* reads entry 9's R */
    conform_out(c, GC_REG_PALDATA, 0x20);
    conform_out(c, GC_REG_PALDATA, 0x30);
    CONFORM_TRY(conform_expect(c, GC_REG_PALRIDX, 9));
    CONFORM_TRY(conform_expect(c, GC_REG_PALWIDX, 6));
    CONFORM_TRY(conform_expect(c, GC_REG_PALDATA, 9));   /* G, B of entry 9 */
    CONFORM_TRY(conform_expect(c, GC_REG_PALDATA, 9));
    CONFORM_TRY(conform_expect(c, GC_REG_PALRIDX, 10));
    CONFORM_TRY(conform_expect_entry(c, 5, 0x10, 0x20, 0x30));
}

/* ---- STATUS, ERRCNT, RO ------------------------------------------------------------------- */

static void conform_check_status_sticky(conform_ctx *c)
{
    unsigned y = conform_line(c);
    conform_set_xy(c, (unsigned)c->w, 0);
    conform_out(c, GC_REG_DATA, 1);             /* ADDR */
    CONFORM_TRY(conform_expect(c, GC_REG_STATUS, GC_ST_ADDR));
    CONFORM_TRY(conform_expect(c, GC_REG_STATUS, GC_ST_ADDR));   /* reading keeps it */
    conform_set_xy(c, 0, y);
    conform_out(c, GC_REG_DATA, 2);             /* valid accesses keep it too */
    conform_fill(c, 0, 1, y, 3);
    CONFORM_TRY(conform_expect(c, GC_REG_STATUS, GC_ST_ADDR));
    conform_out(c, GC_REG_FILL, 4);             /* X = 2 > XEND = 1: SPAN */
    CONFORM_TRY(conform_expect_status(c, GC_ST_ADDR | GC_ST_SPAN, 2));
    CONFORM_TRY(conform_expect(c, GC_REG_STATUS, GC_ST_ADDR | GC_ST_SPAN));
}

static void conform_check_status_clear(conform_ctx *c)
{
    unsigned y = conform_line(c);
    conform_set_xy(c, 3, y);
    conform_out(c, GC_REG_DATA, 0x42);
    conform_pal_write(c, 20, 9, 8, 7);
    conform_out(c, GC_REG_ID, 0);               /* RO */
    conform_set_xy(c, 0, (unsigned)c->h);
    conform_out(c, GC_REG_DATA, 0);             /* ADDR */
    conform_out(c, GC_REG_CTRL, GC_CTRL_CLEAR);
    CONFORM_TRY(conform_expect_status(c, 0, 0));
    CONFORM_TRY(conform_expect16(c, GC_REG_YLO, (unsigned)c->h));  /* nothing else changes */
    CONFORM_TRY(conform_expect(c, GC_REG_PALWIDX, 21));
    CONFORM_TRY(conform_expect_pixel(c, 3, y, 0x42));
    CONFORM_TRY(conform_expect_entry(c, 20, 9, 8, 7));
}

static void conform_check_errcnt_count(conform_ctx *c)
{
    conform_out(c, GC_REG_RSVD, 0);                        /* RO */
    conform_set_xy(c, (unsigned)c->w, 0);
    (void)conform_in(c, GC_REG_DATA);                      /* ADDR */
    conform_out(c, GC_REG_FILL, 0);                        /* SPAN */
    conform_out(c, GC_REG_CTRL, 0x40);                     /* CTRL */
    CONFORM_TRY(conform_expect_status(c, GC_ST_RO | GC_ST_ADDR | GC_ST_SPAN | GC_ST_CTRL, 4));
}

static void conform_check_errcnt_saturates(conform_ctx *c)
{
    for (int i = 0; i < CONFORM_SATURATE; i++)
        conform_out(c, GC_REG_RSVD, 0);
    CONFORM_TRY(conform_expect_status(c, GC_ST_RO, 255));
    conform_out(c, GC_REG_STATUS, 0);
    CONFORM_TRY(conform_expect(c, GC_REG_ERRCNT, 255));
}

static void conform_check_ro_writes(conform_ctx *c)
{
    conform_out(c, GC_REG_STATUS, 0x0F);
    CONFORM_TRY(conform_expect_status(c, GC_ST_RO, 1));   /* not 0x0F */
    conform_out(c, GC_REG_ERRCNT, 0);
    CONFORM_TRY(conform_expect(c, GC_REG_ERRCNT, 2));      /* not 0 */
    conform_out(c, GC_REG_ID, 0x00);
    CONFORM_TRY(conform_expect(c, GC_REG_ID, GC_ID_VALUE));
    conform_out(c, GC_REG_QFREE, 0x00);
    CONFORM_TRY(conform_expect(c, GC_REG_QFREE, conform_qrest(c)));
    CONFORM_TRY(conform_expect_status(c, GC_ST_RO, 4));
}

/* ---- posted writes --------------------------------------------------------------------------- */

#define CONFORM_CREDIT_LINES 64  /* whole-line fills of credit-rule */
#define CONFORM_CREDIT_RUN   16  /* DATA writes after each */
#define CONFORM_OVER_MIN_W   256 /* over-refused: fills that outlast the bus's limit */

/* BUSY drops by itself after a whole-line FILL, within GC_FLOW_WAIT_S, and
 * QFREE is back at rest; a board without a queue never sets BUSY (its
 * STATUS is compared exactly). */
static void conform_check_busy_drops(conform_ctx *c)
{
    unsigned w = (unsigned)c->w, y = conform_line(c);
    gc_flow *f = conform_flow(c);
    uint64_t timeouts = f->timeouts;
    conform_fill(c, 0, w - 1, y, 0x6B);
    uint8_t st = gc_flow_drain(f);
    if (f->timeouts != timeouts) {
        conform_fail_note(c, "STATUS 0x%02X: BUSY still set %.1f s after a FILL of %u pixels",
                          st, GC_FLOW_WAIT_S, w);
        return;
    }
    CONFORM_TRY(conform_expect_status(c, 0, 0));
    CONFORM_TRY(conform_expect(c, GC_REG_QFREE, conform_qrest(c)));
    CONFORM_TRY(conform_expect_fill(c, 0, y, 0x6B, w));
}

/* A master that follows the credit rule never meets OVER: a burst of
 * whole-line fills, each with a DATA run over its start, all in memory
 * afterwards; no error. */
static void conform_check_credit_rule(conform_ctx *c)
{
    unsigned w = (unsigned)c->w;
    unsigned lines = c->h < CONFORM_CREDIT_LINES ? (unsigned)c->h : CONFORM_CREDIT_LINES;
    unsigned run = w < CONFORM_CREDIT_RUN ? w : CONFORM_CREDIT_RUN;
    for (unsigned y = 0; y < lines; y++) {
        conform_fill(c, 0, w - 1, y, (uint8_t)(0x40 + y));
        conform_set_xy(c, 0, y);
        for (unsigned i = 0; i < run; i++)
            conform_out(c, GC_REG_DATA, (uint8_t)(0x80 + y + i));
    }
    CONFORM_TRY(conform_expect_status(c, 0, 0));
    CONFORM_TRY(conform_expect(c, GC_REG_QFREE, conform_qrest(c)));
    uint8_t want[2 * CONFORM_CREDIT_RUN];
    unsigned n = w < 2 * CONFORM_CREDIT_RUN ? w : 2 * CONFORM_CREDIT_RUN;
    for (unsigned y = 0; y < lines; y++) {
        for (unsigned i = 0; i < n; i++)
            want[i] = (uint8_t)(i < run ? 0x80 + y + i : 0x40 + y);
        CONFORM_TRY(conform_expect_row(c, 0, y, want, n));
        CONFORM_TRY(conform_expect_pixel(c, w - 1, y, (uint8_t)(0x40 + y)));
    }
}

/* Board-specific: more whole-line fills than the queue holds, posted
 * without the credit rule, make the board refuse some with OVER (sticky,
 * counted) rather than hold the bus past its limit. Skipped on a board
 * with no queue, and on a raster too narrow for a fill to outlast the
 * limit. */
static void conform_check_over_refused(conform_ctx *c)
{
    unsigned w = (unsigned)c->w, rest = conform_qrest(c);
    if (conform_flow(c)->unlimited) {
        c->r->verdict = CONFORM_SKIP;
        snprintf(c->r->note, sizeof c->r->note, "QFREE 0xFF: no queue to overfill");
        return;
    }
    if (w < CONFORM_OVER_MIN_W) {
        c->r->verdict = CONFORM_SKIP;
        snprintf(c->r->note, sizeof c->r->note,
                 "raster %u wide: fills of fewer than %d pixels may not outlast the bus", w,
                 CONFORM_OVER_MIN_W);
        return;
    }
    unsigned y = conform_line(c), n = rest + 4;
    conform_set16(c, GC_REG_XENDLO, w - 1);
    conform_set16(c, GC_REG_YLO, y);
    for (unsigned k = 0; k < n; k++) {
        conform_set16(c, GC_REG_XLO, 0);
        c->step++;
        isa_outb(c->bus, (uint16_t)(c->base + GC_REG_FILL), (uint8_t)(0x20 + k));
    }
    CONFORM_TRY(conform_expect(c, GC_REG_STATUS, GC_ST_OVER));
    uint8_t errcnt = conform_in(c, GC_REG_ERRCNT);
    if (errcnt < 1 || errcnt > n - rest) {
        conform_fail_note(c, "ERRCNT %u after %u fills into a queue of %u: want 1..%u", errcnt,
                          n, rest, n - rest);
        return;
    }
    conform_out(c, GC_REG_CTRL, GC_CTRL_CLEAR);
    CONFORM_TRY(conform_expect_status(c, 0, 0));
}

/* ---- several boards ------------------------------------------------------------------------ */

/* Points c at the board at base (the checks' helpers follow it). */
static void conform_use(conform_ctx *c, uint16_t base, int w, int h)
{
    c->cur = base != c->o->base;
    c->base = base;
    c->w = w;
    c->h = h;
}

/* A's traffic leaves B alone and B's leaves A alone. 1 when it did. */
static int conform_isolated(conform_ctx *c, const conform_options *o)
{
    conform_use(c, o->base2, o->w2, o->h2);
    conform_reset(c);
    conform_use(c, o->base, o->w, o->h);
    conform_fill(c, 0, (unsigned)o->w - 1, 0, 0x5A);
    conform_pal_write(c, 0, 9, 9, 9);
    conform_out(c, GC_REG_RSVD, 0);
    conform_use(c, o->base2, o->w2, o->h2);
    if (!conform_expect_fill(c, 0, 0, 0x00, (size_t)o->w2) || !conform_expect_entry(c, 0, 0, 0, 0)
        || !conform_expect_status(c, 0, 0))
        return 0;
    conform_fill(c, 0, (unsigned)o->w2 - 1, (unsigned)o->h2 - 1, 0x42);
    conform_reset(c);
    conform_use(c, o->base, o->w, o->h);
    return conform_expect_fill(c, 0, 0, 0x5A, (size_t)o->w) && conform_expect_entry(c, 0, 9, 9, 9)
           && conform_expect_status(c, GC_ST_RO, 1);
}

static void conform_check_isolation(conform_ctx *c)
{
    const conform_options *o = c->o;
    (void)conform_isolated(c, o);
    conform_use(c, o->base, o->w, o->h);
}

/* ---- the randomized differential check ----------------------------------------------------- */

typedef struct {
    conform_ctx *c;
    gc_board *golden;           /* w x min(h, CONFORM_GOLDEN_H) */
    uint64_t rng;
} conform_rand;

/* xorshift64* (Vigna): the same stream on every platform. */
static uint64_t conform_next(conform_rand *q)
{
    q->rng ^= q->rng >> 12;
    q->rng ^= q->rng << 25;
    q->rng ^= q->rng >> 27;
    return q->rng * 0x2545F4914F6CDD1Dull;
}

static unsigned conform_below(conform_rand *q, unsigned n)
{
    return (unsigned)((conform_next(q) >> 32) % n);
}

/* One access on the board and on the golden board; a read compared. */
static int conform_both(conform_rand *q, char dir, uint16_t reg, uint8_t v)
{
    if (dir == 'w') {
        conform_out(q->c, reg, v);
        gc_io_write(q->golden, reg, v);
        return 1;
    }
    uint8_t want = gc_io_read(q->golden, reg);
    uint8_t got = conform_in(q->c, reg);
    /* Board-specific (docs/registers.md, "Posted writes"): QFREE is the
     * board's own at rest, BUSY is masked (reads come after it dropped). */
    if (reg == GC_REG_QFREE)
        want = conform_qrest(q->c);
    if (reg == GC_REG_STATUS)
        got &= (uint8_t)~GC_ST_BUSY;
    return conform_diff(q->c, reg, want, got, q->c->step);
}

/* A coordinate below n most of the time, else one at or past it. */
static unsigned conform_coord(conform_rand *q, unsigned n, unsigned past)
{
    if (conform_below(q, 100) < 85)
        return conform_below(q, n);
    switch (conform_below(q, 4)) {
    case 0: return past;
    case 1: return past + 1;
    case 2: return 0xFFFF;
    default: return past + conform_below(q, 0x10000u - past);
    }
}

static int conform_both16(conform_rand *q, uint16_t lo, unsigned v)
{
    return conform_both(q, 'w', lo, (uint8_t)(v & 0xFF)) &&
           conform_both(q, 'w', (uint16_t)(lo + 1), (uint8_t)(v >> 8));
}

/* One random operation: 1..16 accesses. Y is only ever set whole, below
 * the golden board's height or at or past the board's, so the golden
 * board's fewer lines never show. */
static int conform_rand_op(conform_rand *q)
{
    unsigned w = (unsigned)q->c->w, h = (unsigned)q->c->h, gh = (unsigned)q->golden->h;
    unsigned k = conform_below(q, 100);
    uint8_t v = (uint8_t)conform_next(q);
    if (k < 10)
        return conform_both16(q, GC_REG_XLO, conform_coord(q, w, w));
    if (k < 14)
        return conform_both(q, 'w', (uint16_t)(GC_REG_XLO + conform_below(q, 2)), v);
    if (k < 22) {
        unsigned y = conform_coord(q, gh, h);
        return conform_both16(q, GC_REG_YLO, y >= gh && y < h ? h : y);
    }
    if (k < 30)
        return conform_both16(q, GC_REG_XENDLO, conform_coord(q, w, w));
    if (k < 33)
        return conform_both(q, 'w', (uint16_t)(GC_REG_XENDLO + conform_below(q, 2)), v);
    if (k < 52)
        return conform_both(q, 'w', GC_REG_DATA, v);
    if (k < 62)
        return conform_both(q, 'r', GC_REG_DATA, 0);
    if (k < 67)
        return conform_both(q, 'w', GC_REG_FILL, v);
    if (k < 70)
        return conform_both(q, 'w', GC_REG_PALWIDX, v);
    if (k < 76)
        return conform_both(q, 'w', GC_REG_PALDATA, v);
    if (k < 78)
        return conform_both(q, 'w', GC_REG_PALRIDX, v);
    if (k < 83)
        return conform_both(q, 'r', GC_REG_PALDATA, 0);
    if (k < 93)
        return conform_both(q, 'r', (uint16_t)conform_below(q, GC_PORT_COUNT), 0);
    if (k < 95)
        return conform_both(q, 'w', (uint16_t)(GC_REG_STATUS + conform_below(q, 5)), v);
    if (k < 97)
        return conform_both(q, 'w', GC_REG_CTRL, conform_below(q, 8) ? (uint8_t)(v & 0xFE) : 1);
    /* A run poked and read back: what the random stream rarely hits. */
    unsigned n = 1 + conform_below(q, 8), x = conform_below(q, w), y = conform_below(q, gh);
    if (!conform_both16(q, GC_REG_XLO, x) || !conform_both16(q, GC_REG_YLO, y))
        return 0;
    for (unsigned i = 0; i < n; i++)
        conform_both(q, 'w', GC_REG_DATA, (uint8_t)conform_next(q));
    if (!conform_both16(q, GC_REG_XLO, x))
        return 0;
    for (unsigned i = 0; i < n; i++)
        if (!conform_both(q, 'r', GC_REG_DATA, 0))
            return 0;
    return 1;
}

static void conform_check_random_diff(conform_ctx *c)
{
    const conform_options *o = c->o;
    gc_board *golden = malloc(sizeof *golden);
    int gh = c->h < CONFORM_GOLDEN_H ? c->h : CONFORM_GOLDEN_H;
    if (!golden || gc_init(golden, c->w, gh, NULL) != DB_OK) {
        free(golden);
        c->st = DB_ERR_NOMEM;
        conform_fail_note(c, "out of memory for the golden board");
        return;
    }
    uint64_t seed = o->seed ? o->seed : CONFORM_SEED_DEFAULT;
    long n = o->random_accesses > 0 ? o->random_accesses : CONFORM_RANDOM_DEFAULT;
    conform_rand q = {c, golden, seed};
    gc_io_write(golden, GC_REG_CTRL, GC_CTRL_RESET); /* as the board was reset */
    while (c->step < n && conform_rand_op(&q))
        ;
    if (c->r->verdict == CONFORM_FAIL)
        snprintf(c->r->note, sizeof c->r->note, "seed %llu", (unsigned long long)seed);
    gc_free(golden);
    free(golden);
}

/* ---- access time ------------------------------------------------------------------------------
 */

static double conform_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

/* CONFORM_TIMED writes and one read (which waits for them all, on a board
 * that buffers writes): the mean time of an access. */
static void conform_check_access_time(conform_ctx *c)
{
    double limit = c->o->max_access_us > 0 ? c->o->max_access_us : CONFORM_MAX_US_DEFAULT;
    double t0 = conform_now();
    for (int i = 0; i < CONFORM_TIMED; i++)
        conform_out(c, GC_REG_PALWIDX, (uint8_t)i);
    int same = conform_expect(c, GC_REG_PALWIDX, (uint8_t)(CONFORM_TIMED - 1));
    double us = (conform_now() - t0) * 1e6 / (CONFORM_TIMED + 1);
    if (same && us > limit)
        conform_fail_note(c, "%.1f us per access over %d accesses, limit %.1f us", us,
                          CONFORM_TIMED + 1, limit);
}

/* ---- the table and the run
 * ----------------------------------------------------------------------- */

typedef struct {
    const char *name;
    const char *section;        /* of docs/registers.md */
    void (*run)(conform_ctx *c);
    int needs_second;
} conform_check;

#define S_PORTS  "Port map"
#define S_RESET  "Reset values"
#define S_ADDR   "Port map (X, Y, XEND)"
#define S_DATA   "Pixel access: DATA and auto-increment"
#define S_FILL   "Span fill: FILL"
#define S_PAL    "Palette"
#define S_STATUS "STATUS bits"
#define S_BAD    "Invalid accesses and their effect"
#define S_CTRL   "CTRL"
#define S_BOARDS "Several boards, unmapped ports"
#define S_TIME   "Timing model"
#define S_POSTED "Posted writes"

static const conform_check conform_checks[] = {
    {"id", S_PORTS, conform_check_id, 0},
    {"rsvd", S_PORTS, conform_check_rsvd, 0},
    {"reset-registers", S_RESET, conform_check_reset_registers, 0},
    {"reset-memory", S_RESET, conform_check_reset_memory, 0},
    {"reset-palette", S_RESET, conform_check_reset_palette, 0},
    {"ctrl-reads-zero", S_CTRL, conform_check_ctrl_reads_zero, 0},
    {"ctrl-invalid", S_CTRL, conform_check_ctrl_invalid, 0},
    {"ctrl-reset-clear", S_CTRL, conform_check_ctrl_reset_clear, 0},
    {"x-lo-hi", S_ADDR, conform_check_x_lo_hi, 0},
    {"y-lo-hi", S_ADDR, conform_check_y_lo_hi, 0},
    {"xend-lo-hi", S_ADDR, conform_check_xend_lo_hi, 0},
    {"data-write-read", S_DATA, conform_check_data_write_read, 0},
    {"data-autoinc-write", S_DATA, conform_check_data_autoinc_write, 0},
    {"data-autoinc-read", S_DATA, conform_check_data_autoinc_read, 0},
    {"data-last-pixel", S_DATA, conform_check_data_last_pixel, 0},
    {"data-no-wrap", S_DATA, conform_check_data_no_wrap, 0},
    {"addr-x", S_BAD, conform_check_addr_x, 0},
    {"addr-y", S_BAD, conform_check_addr_y, 0},
    {"addr-read", S_BAD, conform_check_addr_read, 0},
    {"fill-inclusive", S_FILL, conform_check_fill_inclusive, 0},
    {"fill-one-pixel", S_FILL, conform_check_fill_one_pixel, 0},
    {"fill-x-after", S_FILL, conform_check_fill_x_after, 0},
    {"fill-latch", S_FILL, conform_check_fill_latch, 0},
    {"span-y", S_FILL, conform_check_span_y, 0},
    {"span-x", S_FILL, conform_check_span_x, 0},
    {"span-xend-past", S_FILL, conform_check_span_xend_past, 0},
    {"span-xend-before", S_FILL, conform_check_span_xend_before, 0},
    {"pal-write-read", S_PAL, conform_check_pal_write_read, 0},
    {"pal-component-order", S_PAL, conform_check_pal_component_order, 0},
    {"pal-index", S_PAL, conform_check_pal_index, 0},
    {"pal-wrap", S_PAL, conform_check_pal_wrap, 0},
    {"pal-cut-short", S_PAL, conform_check_pal_cut_short, 0},
    {"pal-sides-independent", S_PAL, conform_check_pal_sides_independent, 0},
    {"status-sticky", S_STATUS, conform_check_status_sticky, 0},
    {"status-clear", S_STATUS, conform_check_status_clear, 0},
    {"errcnt-count", S_STATUS, conform_check_errcnt_count, 0},
    {"errcnt-saturates", S_STATUS, conform_check_errcnt_saturates, 0},
    {"ro-writes", S_BAD, conform_check_ro_writes, 0},
    {"busy-drops", S_POSTED, conform_check_busy_drops, 0},
    {"credit-rule", S_POSTED, conform_check_credit_rule, 0},
    {"over-refused", S_POSTED, conform_check_over_refused, 0},
    {"isolation", S_BOARDS, conform_check_isolation, 1},
    {"random-diff", "docs/registers.md (all of it)", conform_check_random_diff, 0},
    {"access-time", S_TIME, conform_check_access_time, 0},
};
#define CONFORM_NCHECKS (sizeof conform_checks / sizeof conform_checks[0])

size_t conform_check_count(void)
{
    return CONFORM_NCHECKS;
}

const char *conform_check_name(size_t i)
{
    return i < CONFORM_NCHECKS ? conform_checks[i].name : NULL;
}

const char *conform_check_section(size_t i)
{
    return i < CONFORM_NCHECKS ? conform_checks[i].section : NULL;
}

/* 1 when name is one of the comma-separated names in only (NULL: all). */
static int conform_selected(const char *only, const char *name)
{
    if (!only)
        return 1;
    size_t n = strlen(name);
    for (const char *s = only; *s;) {
        const char *end = strchr(s, ',');
        size_t len = end ? (size_t)(end - s) : strlen(s);
        if (len == n && memcmp(s, name, n) == 0)
            return 1;
        if (!end)
            break;
        s = end + 1;
    }
    return 0;
}

/* The first name in only that is no check, into bad; 0 when all are. */
static int conform_unknown(const char *only, char *bad, size_t cap)
{
    for (const char *s = only; s && *s;) {
        const char *end = strchr(s, ',');
        size_t len = end ? (size_t)(end - s) : strlen(s);
        int known = 0;
        for (size_t i = 0; i < CONFORM_NCHECKS && !known; i++)
            known = strlen(conform_checks[i].name) == len &&
                    memcmp(conform_checks[i].name, s, len) == 0;
        if (!known) {
            snprintf(bad, cap, "%.*s", (int)(len > 40 ? 40 : len), s);
            return 1;
        }
        if (!end)
            break;
        s = end + 1;
    }
    return 0;
}

int conform_planned(const char *only)
{
    char bad[48];
    if (conform_unknown(only, bad, sizeof bad))
        return -1;
    int n = 0;
    for (size_t i = 0; i < CONFORM_NCHECKS; i++)
        n += conform_selected(only, conform_checks[i].name);
    return n;
}

static db_status conform_check_options(const conform_options *o, db_error *err)
{
    if (o->w < CONFORM_MIN_W || o->w > GC_MAX_DIM || o->h < CONFORM_MIN_H || o->h > GC_MAX_DIM)
        return db_fail(err, DB_ERR_INPUT, 0, NULL, "raster %dx%d out of range %dx%d..%dx%d",
                       o->w, o->h, CONFORM_MIN_W, CONFORM_MIN_H, GC_MAX_DIM, GC_MAX_DIM);
    if ((uint32_t)o->base + GC_PORT_COUNT > ISA_PORT_SPACE)
        return db_fail(err, DB_ERR_INPUT, 0, NULL, "board at 0x%04X runs past port 0xFFFF",
                       (unsigned)o->base);
    if (o->second) {
        if (o->w2 < 1 || o->w2 > GC_MAX_DIM || o->h2 < 1 || o->h2 > GC_MAX_DIM)
            return db_fail(err, DB_ERR_INPUT, 0, NULL, "second raster %dx%d out of range",
                           o->w2, o->h2);
        if ((uint32_t)o->base2 + GC_PORT_COUNT > ISA_PORT_SPACE ||
            (o->base2 < o->base + GC_PORT_COUNT && o->base < o->base2 + GC_PORT_COUNT))
            return db_fail(err, DB_ERR_INPUT, 0, NULL,
                           "second board at 0x%04X overlaps the first at 0x%04X",
                           (unsigned)o->base2, (unsigned)o->base);
    }
    char bad[48];
    if (conform_unknown(o->only, bad, sizeof bad))
        return db_fail(err, DB_ERR_INPUT, 0, NULL, "unknown check '%s'", bad);
    return DB_OK;
}

/* QFREE of each board, read once (the credit rule), and as it is at rest. */
static void conform_open_flows(conform_ctx *c)
{
    const conform_options *o = c->o;
    for (int i = 0; i < 1 + (o->second != 0); i++) {
        conform_use(c, i ? o->base2 : o->base, i ? o->w2 : o->w, i ? o->h2 : o->h);
        gc_flow_open(&c->flow[i], conform_flow_in, c);
        c->qrest[i] = c->flow[i].qfree;
        if (!c->flow[i].unlimited) {
            (void)gc_flow_drain(&c->flow[i]);
            conform_flow_in(c, GC_REG_QFREE, &c->qrest[i], 1);
        }
    }
    conform_use(c, o->base, o->w, o->h);
}

/* Runs check k from a reset into *r. */
static void conform_one(conform_ctx *c, const conform_check *k, conform_result *r)
{
    memset(r, 0, sizeof *r);
    r->name = k->name;
    r->section = k->section;
    r->verdict = CONFORM_PASS;
    if (k->needs_second && !c->o->second) {
        r->verdict = CONFORM_SKIP;
        snprintf(r->note, sizeof r->note, "one board: isolation needs a second");
        return;
    }
    c->r = r;
    c->step = 0;
    conform_reset(c);
    k->run(c);
}

db_status conform_run(isa_bus *bus, const conform_options *o, conform_report_fn report, void *ctx,
                      conform_summary *sum, db_error *err)
{
    conform_summary local = {0, 0, 0};
    if (!sum)
        sum = &local;
    memset(sum, 0, sizeof *sum);
    if (conform_check_options(o, err) != DB_OK)
        return DB_ERR_INPUT;
    conform_ctx c = {.bus = bus, .o = o, .base = o->base, .w = o->w, .h = o->h};
    size_t rowlen = (size_t)(o->w > 768 ? o->w : 768);
    if (o->second && (size_t)o->w2 > rowlen)
        rowlen = (size_t)o->w2;
    c.row = malloc(rowlen);
    if (!c.row)
        return db_fail(err, DB_ERR_NOMEM, 0, NULL, "out of memory for the checks");
    conform_open_flows(&c);
    for (size_t i = 0; i < CONFORM_NCHECKS && c.st == DB_OK; i++) {
        if (!conform_selected(o->only, conform_checks[i].name))
            continue;
        conform_result r;
        conform_one(&c, &conform_checks[i], &r);
        sum->passed += r.verdict == CONFORM_PASS;
        sum->failed += r.verdict == CONFORM_FAIL;
        sum->skipped += r.verdict == CONFORM_SKIP;
        if (report)
            report(ctx, &r);
    }
    conform_reset(&c);
    free(c.row);
    return c.st == DB_OK ? DB_OK : db_fail(err, c.st, 0, NULL, "out of memory for the checks");
}

/* ---- output forms -------------------------------------------------------------------------------
 */

static const char *conform_verdict_word(conform_verdict v)
{
    return v == CONFORM_PASS ? "pass" : v == CONFORM_FAIL ? "FAIL" : "skip";
}

int conform_format_line(const conform_result *r, char *buf, size_t cap)
{
    char diff[96] = "", note[sizeof r->note + 16] = "";
    if (r->has_diff)
        snprintf(diff, sizeof diff, " expected=0x%02X got=0x%02X port=0x%04X step=%ld",
                 r->expected, r->got, (unsigned)r->port, r->step);
    if (r->note[0])
        snprintf(note, sizeof note, " note=\"%s\"", r->note);
    return snprintf(buf, cap, "check=%s result=%s%s%s", r->name, conform_verdict_word(r->verdict),
                    diff, note);
}

int conform_format_summary(const conform_summary *s, char *buf, size_t cap)
{
    return snprintf(buf, cap, "conform: %d passed, %d failed, %d skipped", s->passed, s->failed,
                    s->skipped);
}

int conform_format_tap_head(int planned, char *buf, size_t cap)
{
    return snprintf(buf, cap, "TAP version 13\n1..%d\n", planned);
}

int conform_format_tap(const conform_result *r, int number, char *buf, size_t cap)
{
    if (r->verdict == CONFORM_PASS)
        return snprintf(buf, cap, "ok %d - %s\n", number, r->name);
    if (r->verdict == CONFORM_SKIP)
        return snprintf(buf, cap, "ok %d - %s # SKIP %s\n", number, r->name, r->note);
    char diff[128] = "", note[sizeof r->note + 16] = "";
    if (r->has_diff)
        snprintf(diff, sizeof diff,
                 "  expected: 0x%02X\n  got: 0x%02X\n  port: 0x%04X\n  step: %ld\n", r->expected,
                 r->got, (unsigned)r->port, r->step);
    if (r->note[0])
        snprintf(note, sizeof note, "  note: '%s'\n", r->note);
    return snprintf(buf, cap, "not ok %d - %s\n  ---\n  section: '%s'\n%s%s  ...\n", number,
                    r->name, r->section, diff, note);
}
