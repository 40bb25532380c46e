/* tests/fuzz/fuzz_trace.c — libFuzzer target: trace replay from any bytes.
 * Board lines may declare up to 16384 x 16384; the harness runs with a
 * memory limit large enough for that (make fuzz). */
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "hw/trace.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size == 0)
        return 0;
    FILE *f = fmemopen((void *)data, size, "rb");
    if (!f)
        return 0;
    trace_replay r;
    if (trace_replay_file(f, &r, NULL) == DB_OK)
        trace_replay_free(&r);
    fclose(f);
    return 0;
}
