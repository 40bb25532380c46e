/*
 * hw/isa.c — the 8-bit ISA I/O bus: a port map with O(1) dispatch.
 *
 * The owner[] table maps each of the 65536 port numbers to the index of the
 * mapping that decodes it (or ISA_OWNER_NONE), so isa_inb/isa_outb are one
 * table lookup and one indirect call: the driver pokes millions of pixels
 * through them, so nothing here allocates or formats.
 */
#include "hw/isa.h"

#include <string.h>

#define ISA_OWNER_NONE 0xFFu /* owner[] value of an unmapped port */

_Static_assert(ISA_MAX_DEVICES < ISA_OWNER_NONE, "owner[] must hold every map index");

void isa_bus_init(isa_bus *bus)
{
    memset(bus->map, 0, sizeof bus->map);
    memset(bus->owner, ISA_OWNER_NONE, sizeof bus->owner);
    bus->nmap = 0;
    bus->trace = NULL;
    bus->trace_ctx = NULL;
    bus->unmapped_reads = 0;
    bus->unmapped_writes = 0;
}

/* 1 when any port of [base, end) is already owned. */
static int isa_range_taken(const isa_bus *bus, uint32_t base, uint32_t end)
{
    for (uint32_t p = base; p < end; p++)
        if (bus->owner[p] != ISA_OWNER_NONE)
            return 1;
    return 0;
}

int isa_bus_map(isa_bus *bus, uint16_t base, uint16_t len, isa_read_fn rd,
                isa_write_fn wr, void *dev, const char *name)
{
    uint32_t end = (uint32_t)base + len; /* one past the last port */
    if (len == 0 || end > ISA_PORT_SPACE || bus->nmap >= ISA_MAX_DEVICES)
        return -1;
    if (isa_range_taken(bus, base, end))
        return -1;

    isa_mapping *m = &bus->map[bus->nmap];
    m->base = base;
    m->len = len;
    m->read = rd;
    m->write = wr;
    m->dev = dev;
    memset(m->name, 0, sizeof m->name);
    for (size_t i = 0; name && name[i] && i < ISA_NAME_MAX - 1; i++)
        m->name[i] = name[i]; /* truncated, always NUL-ended */
    memset(&bus->owner[base], bus->nmap, len);
    bus->nmap++;
    return 0;
}

uint8_t isa_inb(isa_bus *bus, uint16_t port)
{
    uint8_t idx = bus->owner[port];
    uint8_t v = ISA_UNMAPPED;
    if (idx == ISA_OWNER_NONE) {
        bus->unmapped_reads++;
    } else {
        const isa_mapping *m = &bus->map[idx];
        if (m->read) /* a write-only device floats the bus like no device */
            v = m->read(m->dev, (uint16_t)(port - m->base));
    }
    if (bus->trace)
        bus->trace(bus->trace_ctx, 'r', port, v);
    return v;
}

void isa_outb(isa_bus *bus, uint16_t port, uint8_t value)
{
    uint8_t idx = bus->owner[port];
    if (idx == ISA_OWNER_NONE) {
        bus->unmapped_writes++;
    } else {
        const isa_mapping *m = &bus->map[idx];
        if (m->write)
            m->write(m->dev, (uint16_t)(port - m->base), value);
    }
    if (bus->trace)
        bus->trace(bus->trace_ctx, 'w', port, value);
}

void isa_bus_set_trace(isa_bus *bus, isa_trace_fn fn, void *ctx)
{
    bus->trace = fn;
    bus->trace_ctx = fn ? ctx : NULL;
}

const isa_mapping *isa_bus_owner(const isa_bus *bus, uint16_t port)
{
    uint8_t idx = bus->owner[port];
    return idx == ISA_OWNER_NONE ? NULL : &bus->map[idx];
}
