/* SPDX-License-Identifier: MIT */
/*
 * hw/rtl/verilator/rtl_sim.h — the RTL board (hw/rtl/gc_board.v) simulated
 * cycle by cycle by Verilator, behind a C interface (docs/rtl.md, "The
 * simulated board").
 *
 * One rtl_sim is one AT bus with n boards on it, board i at 0x300 + 0x10 i,
 * each with its own behavioural asynchronous SRAM. Every access is a real
 * ISA cycle on the pins of every board at the AT's bus clock (BCLK 8 MHz,
 * 125 ns): SA and AEN at tick 0, the strobe from tick 1, IOCHRDY sampled
 * from tick 5 with one wait state per BCLK it is held low, the strobe
 * raised at the first sample it is released (docs/rtl.md, "ISA cycle").
 * The board clock and the pixel clock run at 50 MHz; simulated time moves
 * only while the bus runs a cycle or a frame is scanned.
 *
 * Each board is the one model compiled at BASE 0x300 for its raster; board
 * i is given SA - 0x10 i, which is what a board built at 0x300 + 0x10 i
 * decodes of the same cycle (the decoder compares SA - BASE < 16).
 *
 * With two boards or more each has a thread: the caller's thread runs an
 * access on the board that owns its port, the wait states its IOCHRDY
 * asks for, and hands the cycle, with those wait states, to every other
 * board's thread, which runs it on its own pins a little later. So every
 * board still sees every cycle, on one timeline. A board that answers a
 * cycle not its own (drives SD, pulls IOCHRDY) counts a conflict and does
 * not change the cycle; a port no board owns runs on all boards at once.
 */
#ifndef DOMEBLEND_HW_RTL_VERILATOR_RTL_SIM_H
#define DOMEBLEND_HW_RTL_VERILATOR_RTL_SIM_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#include "base/status.h"

#define RTL_SIM_BASE       0x300  /* board 0's base port; board i at + 0x10 i */
#define RTL_SIM_MAX_BOARDS 16
#define RTL_SIM_BCLK_NS    125    /* the AT's bus clock, 8 MHz */
#define RTL_SIM_CLK_NS     20     /* the board clock and the pixel clock, 50 MHz */
#define RTL_SIM_CYCLE_BCLK 6      /* an access without wait states */
#define RTL_SIM_WAIT_LIMIT 20     /* BCLK the AT lets IOCHRDY be low (2.5 us) */

typedef struct rtl_sim rtl_sim;

/* Per board: what the bus did with it. */
typedef struct {
    uint64_t accesses;          /* ISA cycles to its ports */
    uint64_t reads, writes;
    uint64_t bclk;              /* bus clock cycles of those cycles, wait states included */
    uint64_t waits;             /* wait states (BCLK with IOCHRDY low) among them */
    uint64_t long_waits;        /* cycles that held IOCHRDY past RTL_SIM_WAIT_LIMIT (the
                                   bus ends such a cycle after 4 times the limit) */
    uint64_t frames;            /* vsync pulses: frames scanned out */
    uint64_t conflicts;         /* BCLK it pulled IOCHRDY low, and reads it drove SD, in
                                   another board's cycle (a board that answers a port
                                   not its own) */
} rtl_sim_stats;

/* The rasters this build has a model of, as "1024x1024 256x16". */
const char *rtl_sim_rasters(void);

/* n boards (1..RTL_SIM_MAX_BOARDS) of w x h, at power-on (RESET DRV
 * asserted for 8 board clocks; the SRAM holds noise the board clears).
 * NULL with err filled: DB_ERR_INPUT for a raster this build has no
 * model of, DB_ERR_NOMEM. */
rtl_sim *rtl_sim_new(int w, int h, int n, db_error *err);
void rtl_sim_free(rtl_sim *s);

/* Writes a VCD waveform of board `board` into path (GTKWave), from
 * simulated time from_ns to to_ns (0: to the end). Call before any access.
 * DB_OK, or DB_ERR_IO with err. */
db_status rtl_sim_vcd(rtl_sim *s, int board, const char *path, uint64_t from_ns, uint64_t to_ns,
                      db_error *err);

/* One ISA read / write cycle of port on the bus (every board sees it). A
 * read nobody answers gives 0xFF (the floating bus). */
uint8_t rtl_sim_inb(rtl_sim *s, uint16_t port);
void rtl_sim_outb(rtl_sim *s, uint16_t port, uint8_t v);

/* With the bus idle, runs until every board has scanned out one whole
 * frame with in[b] (w*h*3 RGB, NULL: black) as its live video, and puts
 * the multiplier's output into out[b] (w*h*3). DB_OK, or DB_ERR_IO when a
 * board gives no frame within three frame times. */
db_status rtl_sim_frame(rtl_sim *s, const uint8_t *const *in, uint8_t *const *out,
                        db_error *err);

/* Board `board`'s figures so far (waits for its thread, if it has one). */
void rtl_sim_get_stats(rtl_sim *s, int board, rtl_sim_stats *st);

/* Simulated time (ns) and board clock cycles so far (per board). */
uint64_t rtl_sim_time_ns(const rtl_sim *s);
uint64_t rtl_sim_clk_cycles(rtl_sim *s);

#ifdef __cplusplus
}
#endif

#endif
