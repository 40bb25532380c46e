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

#include "base/status.h"
#include "hw/gc.h"
#include "hw/isa.h"

typedef struct {
    char name[ISA_NAME_MAX];
    uint16_t base;
    int w, h;
} trace_board_decl;

/* Writes the head. DB_OK; DB_ERR_INPUT (no stream, n < 0, no boards
 * with n > 0) or DB_ERR_IO (a write error, err->msg the strerror text),
 * with err filled (err may be NULL). */
db_status trace_write_head(FILE *f, const trace_board_decl *boards, int n, db_error *err);

/* An isa_trace_fn: ctx is a FILE *; writes one access line. A write error
 * stays in the stream's error flag: check ferror(f) when done. */
void trace_sink_file(void *ctx, char dir, uint16_t port, uint8_t value);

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
 * boards declared by its head. DB_OK; or, with err filled (err may be
 * NULL; err->line is the trace line, 0 for none) and *out owning nothing:
 * DB_ERR_INPUT (bad head, bad line), DB_ERR_NOMEM (a board's video memory
 * cannot be had: not a bad trace), DB_ERR_IO (f cannot be read). Read
 * mismatches are counted, not errors. */
db_status trace_replay_file(FILE *f, trace_replay *out, db_error *err);
void trace_replay_free(trace_replay *r);

#endif
