/* SPDX-License-Identifier: MIT */
/*
 * hw/model/flow.h — the bus master's side of posted writes (docs/registers.md,
 * "Posted writes"). A board may queue FILL and DATA writes for its memory;
 * its QFREE port says how many more it takes, STATUS.BUSY that some are
 * not in memory yet. A master that follows these rules never meets OVER:
 *
 *   - when it opens the board, it reads QFREE once: 0xFF is "no limit"
 *     (the golden model, every board before posted writes), and nothing
 *     more is ever read for flow control;
 *   - otherwise it keeps a credit, the last QFREE read, spends one per FILL
 *     or DATA write, and reads QFREE again when the credit is spent, until
 *     it is not 0;
 *   - before it reads DATA (or STATUS, QFREE as they are at rest) it reads
 *     STATUS until BUSY is 0.
 *
 * Every wait is bounded: it gives up once GC_FLOW_WAIT_S have passed and
 * GC_FLOW_POLLS_MIN reads were made. After one that gave up the board is
 * taken as having no limit (it is broken: conform says how), so it costs
 * one wait, not one per access. The driver counts the reads as bus cost,
 * conform as the steps of its checks.
 */
#ifndef DOMEBLEND_HW_FLOW_H
#define DOMEBLEND_HW_FLOW_H

#include <stddef.h>
#include <stdint.h>

#include "hw/model/isa.h"

/* The longest one wait for QFREE or BUSY lasts. A board is BUSY longest
 * after a reset, clearing its memory (the RTL board: W x H x 40 ns, 42 ms
 * at 1024 x 1024), and a simulated board (domeblend-rtl) behind a socket
 * runs that some hundred times slower than the real one. */
#define GC_FLOW_WAIT_S 30.0
/* ... and at least this many reads: a real AT bus makes 2^20 reads in
 * 0.8 s, more than the 1024 x 1024 clear (56 000) by far; a wall clock
 * alone runs out on a loaded machine while a simulated board is still
 * clearing. */
#define GC_FLOW_POLLS_MIN (1u << 20)

/* Reads the board's register at offset (GC_REG_QFREE or GC_REG_STATUS) n
 * times into buf, as isa_insb does. */
typedef void (*gc_flow_in_fn)(void *ctx, uint16_t offset, uint8_t *buf, size_t n);

typedef struct {
    gc_flow_in_fn in;   /* NULL: isa_inb of bus at base + offset */
    void *ctx;
    isa_bus *bus;
    uint16_t base;
    int unlimited;      /* QFREE read 0xFF at open: no flow control */
    unsigned credit;    /* posted writes that may go before QFREE is read again */
    uint8_t qfree;      /* QFREE as read at open */
    uint64_t polls;     /* QFREE and STATUS reads made for the flow (not the one at open) */
    uint64_t timeouts;  /* waits that gave up after GC_FLOW_WAIT_S (then unlimited) */
} gc_flow;

/* Reads QFREE once through in (ctx) and starts the credit from it. */
void gc_flow_open(gc_flow *f, gc_flow_in_fn in, void *ctx);

/* The same for the board at base on bus, its reads plain isa_inb calls. */
void gc_flow_open_bus(gc_flow *f, isa_bus *bus, uint16_t base);

/* Before one FILL or DATA write: spends a credit, reading QFREE first
 * while the credit is 0 (bounded). Nothing on an unlimited board. */
static inline void gc_flow_post(gc_flow *f);

/* Before DATA is read back: STATUS read until BUSY is 0 (bounded).
 * Nothing on an unlimited board. Returns the last STATUS read (0 when
 * nothing was read). */
uint8_t gc_flow_drain(gc_flow *f);

/* After a CTRL reset (which may keep the board busy clearing its memory):
 * the credit is read from QFREE again before the next posted write. */
static inline void gc_flow_forget(gc_flow *f)
{
    f->credit = 0;
}

/* The slow path of gc_flow_post: the credit is spent. */
void gc_flow_renew(gc_flow *f);

static inline void gc_flow_post(gc_flow *f)
{
    if (f->unlimited)
        return;
    if (f->credit == 0)
        gc_flow_renew(f);
    if (f->credit > 0)
        f->credit--;
}

#endif
