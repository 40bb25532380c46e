/* SPDX-License-Identifier: MIT */
/*
 * hw/model/flow.c — the credit rule and the BUSY wait of posted writes
 * (docs/registers.md, "Posted writes"; hw/model/flow.h).
 */
#include "hw/model/flow.h"

#include <time.h>

#include "hw/model/gc.h"

/* A wait reads in bursts that double from one read to GC_FLOW_BURST_MAX
 * (docs/registers.md, "Posted writes"): a short wait costs a read or two,
 * a long one (a reset clearing 1 MiB) a few hundred bursts, each one
 * round trip to a board behind a socket, not one round trip a read.
 * Reading QFREE or STATUS changes nothing on a board, so the reads of a
 * burst past the end of the wait cost only their bus time: less than the
 * wait itself, and at most one burst (192 us at 0.75 us a read). */
#define GC_FLOW_BURST_MAX 256

static double gc_flow_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

/* n reads of reg into buf. */
static void gc_flow_read(const gc_flow *f, uint16_t reg, uint8_t *buf, size_t n)
{
    if (f->in)
        f->in(f->ctx, reg, buf, n);
    else
        isa_insb(f->bus, (uint16_t)(f->base + reg), buf, n);
}

static void gc_flow_start(gc_flow *f)
{
    gc_flow_read(f, GC_REG_QFREE, &f->qfree, 1);
    f->unlimited = f->qfree == GC_QFREE_UNLIMITED;
    f->credit = f->qfree;
}

void gc_flow_open(gc_flow *f, gc_flow_in_fn in, void *ctx)
{
    *f = (gc_flow){.in = in, .ctx = ctx};
    gc_flow_start(f);
}

void gc_flow_open_bus(gc_flow *f, isa_bus *bus, uint16_t base)
{
    *f = (gc_flow){.bus = bus, .base = base};
    gc_flow_start(f);
}

/* Reads reg in bursts until done(the burst's last value) says so, or until
 * GC_FLOW_WAIT_S has passed and GC_FLOW_POLLS_MIN reads were made; the
 * last value read. Nothing is written while a wait lasts, so what a board
 * answers only moves one way (room in the queue, BUSY dropping): the last
 * value of a burst is the one that counts. */
static uint8_t gc_flow_wait(gc_flow *f, uint16_t reg, int (*done)(uint8_t v))
{
    uint8_t buf[GC_FLOW_BURST_MAX];
    double end = 0;
    uint64_t polls0 = f->polls;
    for (size_t n = 1;; n = n < GC_FLOW_BURST_MAX ? 2 * n : n) {
        gc_flow_read(f, reg, buf, n);
        f->polls += n;
        uint8_t v = buf[n - 1];
        if (done(v))
            return v;
        double now = gc_flow_now();
        if (end == 0)
            end = now + GC_FLOW_WAIT_S;
        else if (now > end && f->polls - polls0 >= GC_FLOW_POLLS_MIN) {
            /* A board that never drains: flow control is given up, so it
             * costs one wait, not one per access. */
            f->timeouts++;
            f->unlimited = 1;
            return v;
        }
    }
}

static int gc_flow_has_room(uint8_t qfree)
{
    return qfree != 0;
}

/* BUSY clear; or 0xFF, which no board answers (bits 0x20 and 0x40 read 0):
 * a board that is gone, whose wait would never end. */
static int gc_flow_idle(uint8_t status)
{
    return (status & GC_ST_BUSY) == 0 || status == 0xFF;
}

void gc_flow_renew(gc_flow *f)
{
    f->credit = gc_flow_wait(f, GC_REG_QFREE, gc_flow_has_room);
}

uint8_t gc_flow_drain(gc_flow *f)
{
    if (f->unlimited)
        return 0;
    return gc_flow_wait(f, GC_REG_STATUS, gc_flow_idle);
}
