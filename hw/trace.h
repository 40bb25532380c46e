/*
 * hw/trace.h — the text bus trace: writing it from the bus's trace sink and
 * replaying it into fresh boards. Format (docs/registers.md, "Trace"):
 *
 *   domeblend-trace 1
 *   board NAME 0xBASE W H        one per board, before any access
 *   w 0xPPPP 0xVV                a write of VV to port PPPP
 *   r 0xPPPP 0xVV                a read of port PPPP that returned VV
 *
 * '#' starts a comment; blank lines are ignored.
 */
#ifndef DOMEBLEND_HW_TRACE_H
#define DOMEBLEND_HW_TRACE_H

#include <stdint.h>
#include <stdio.h>

#include "hw/gc.h"
#include "hw/isa.h"
#include "hw/wire.h"

/* A board of the head: name, base port, raster (the wire's board line). */
typedef wire_board trace_board_decl;

/* Writes the head. Returns 0, or -1 on a write error. */
int trace_write_head(FILE *f, const trace_board_decl *boards, int n);

/* An isa_trace_fn: ctx is a FILE *; writes one access line. A write error
 * stays in the stream's error flag: check ferror(f) when done. */
void trace_sink_file(void *ctx, char dir, uint16_t port, uint8_t value);

/* Error of replay: line number (0: none) and message. */
typedef struct {
    long line;
    char msg[256];
    int nomem;          /* 1: a board could not be allocated (not a bad trace) */
} trace_error;

/* Boards rebuilt from a trace. */
typedef struct {
    int nboards;
    trace_board_decl decl[ISA_MAX_DEVICES];
    gc_board gc[ISA_MAX_DEVICES];
    isa_bus bus;
    uint64_t accesses;          /* access lines replayed */
    uint64_t read_mismatches;   /* reads whose value differs from the trace */
    uint64_t board_mismatches[ISA_MAX_DEVICES];  /* the same, per board */
    long first_mismatch_line;   /* 0: none */
} trace_replay;

/* Reads a whole trace from f, line by line in bounded memory, into fresh
 * boards declared by its head. Returns 0; or -1 with err filled (bad head,
 * bad line, a board that does not fit, out of memory), *out then owning
 * nothing. Read mismatches are counted, not errors. */
int trace_replay_file(FILE *f, trace_replay *out, trace_error *err);
void trace_replay_free(trace_replay *r);

#endif
