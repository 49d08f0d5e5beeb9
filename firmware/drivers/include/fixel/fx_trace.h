/*
 * fx_trace.h — the bus-trace writer (format: docs/bus-trace.md). A port that wants its bus
 * recorded calls these from its fx_bus_ops; the bytes go to a sink the port provides (a
 * file on the host, a UART or a RAM buffer on a board). No allocation, no global state.
 *
 * File: the 8 bytes "FXBUSTRC", version (1 byte, 1), bus kind (1 byte, fx_bus_kind),
 * name length (1 byte) and the panel name (no terminator); then records, each a tag byte,
 * a little-endian uint32 payload length, and the payload:
 *   'C' command bytes (DC low)      'D' data bytes (DC high)
 *   'W' a delay: uint32 LE microseconds   'R' the reset line: 1 byte level
 *   'F' a frame starts: uint32 LE frame number
 */
#ifndef FIXEL_DRIVERS_FX_TRACE_H
#define FIXEL_DRIVERS_FX_TRACE_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define FX_TRACE_MAGIC "FXBUSTRC"
#define FX_TRACE_VERSION 1u
enum { FX_TRACE_CMD = 'C', FX_TRACE_DATA = 'D', FX_TRACE_DELAY = 'W', FX_TRACE_RESET = 'R', FX_TRACE_FRAME = 'F' };

typedef void (*fx_trace_sink)(void *user, const uint8_t *bytes, size_t n);

typedef struct fx_trace {
    fx_trace_sink sink;
    void *user;
    uint32_t records;
} fx_trace;

void fx_trace_begin(fx_trace *t, fx_trace_sink sink, void *user, int bus_kind, const char *panel_name);
void fx_trace_bytes(fx_trace *t, int dc, const uint8_t *bytes, size_t n);
void fx_trace_delay(fx_trace *t, uint32_t us);
void fx_trace_reset(fx_trace *t, int level);
void fx_trace_frame(fx_trace *t, uint32_t frame);

#ifdef __cplusplus
}
#endif

#endif
