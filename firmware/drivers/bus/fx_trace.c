/* fx_trace.c — the bus-trace writer (fixel/fx_trace.h, docs/bus-trace.md). */
#include "fixel/fx_trace.h"

static void record(fx_trace *t, int tag, const uint8_t *payload, size_t n)
{
    uint8_t head[5];
    head[0] = (uint8_t)tag;
    head[1] = (uint8_t)(n & 0xFFu);
    head[2] = (uint8_t)((n >> 8) & 0xFFu);
    head[3] = (uint8_t)((n >> 16) & 0xFFu);
    head[4] = (uint8_t)((n >> 24) & 0xFFu);
    t->sink(t->user, head, sizeof head);
    if (n)
        t->sink(t->user, payload, n);
    t->records++;
}

static void u32le(uint8_t *b, uint32_t v)
{
    b[0] = (uint8_t)v;
    b[1] = (uint8_t)(v >> 8);
    b[2] = (uint8_t)(v >> 16);
    b[3] = (uint8_t)(v >> 24);
}

void fx_trace_begin(fx_trace *t, fx_trace_sink sink, void *user, int bus_kind, const char *panel_name)
{
    uint8_t head[11] = {'F', 'X', 'B', 'U', 'S', 'T', 'R', 'C', FX_TRACE_VERSION, 0, 0};
    size_t n = 0;
    while (panel_name[n] && n < 255)
        n++;
    t->sink = sink;
    t->user = user;
    t->records = 0;
    head[9] = (uint8_t)bus_kind;
    head[10] = (uint8_t)n;
    sink(user, head, sizeof head);
    sink(user, (const uint8_t *)panel_name, n);
}

void fx_trace_bytes(fx_trace *t, int dc, const uint8_t *bytes, size_t n)
{
    record(t, dc ? FX_TRACE_DATA : FX_TRACE_CMD, bytes, n);
}

void fx_trace_delay(fx_trace *t, uint32_t us)
{
    uint8_t b[4];
    u32le(b, us);
    record(t, FX_TRACE_DELAY, b, 4);
}

void fx_trace_reset(fx_trace *t, int level)
{
    uint8_t b = (uint8_t)(level != 0);
    record(t, FX_TRACE_RESET, &b, 1);
}

void fx_trace_frame(fx_trace *t, uint32_t frame)
{
    uint8_t b[4];
    u32le(b, frame);
    record(t, FX_TRACE_FRAME, b, 4);
}
