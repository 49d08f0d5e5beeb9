/*
 * anchor_bench_config.c — the benchmark's memory configurations (anchor_bench_config.h).
 */
#include "anchor_bench_config.h"

const anchor_bench_config anchor_bench_configs[ANCHOR_BENCH_CONFIGS] = {
    {"full", ANCHOR_CFG_FULL_BAND_HEIGHT, ANCHOR_CFG_FULL_COLOR_BUFFERS, ANCHOR_CFG_FULL_BIN_ARENA_BYTES,
     ANCHOR_CFG_FULL_VERTEX_CACHE_SLOTS, 0},
    {"banded_32k", ANCHOR_CFG_BANDED_32K_BAND_HEIGHT, ANCHOR_CFG_BANDED_32K_COLOR_BUFFERS,
     ANCHOR_CFG_BANDED_32K_BIN_ARENA_BYTES, ANCHOR_CFG_BANDED_32K_VERTEX_CACHE_SLOTS,
     ANCHOR_CFG_BANDED_32K_RAM_BUDGET},
};

static int same(const char *a, const char *b)
{
    while (*a && *a == *b) {
        a++;
        b++;
    }
    return *a == *b;
}

const anchor_bench_config *anchor_bench_config_find(const char *name)
{
    int i;
    for (i = 0; i < ANCHOR_BENCH_CONFIGS; i++)
        if (same(anchor_bench_configs[i].name, name))
            return &anchor_bench_configs[i];
    return NULL;
}

uint32_t anchor_bench_color_bytes(const anchor_bench_config *c)
{
    return (uint32_t)c->color_buffers * (uint32_t)fx_band_color_bytes(FX_FMT_RGB565_LE, ANCHOR_WIDTH, c->band_height);
}

uint32_t anchor_bench_depth_bytes(const anchor_bench_config *c)
{
    return (uint32_t)ANCHOR_WIDTH * (uint32_t)c->band_height * 2u;
}

uint32_t anchor_bench_vertex_bytes(const anchor_bench_config *c)
{
    return c->vertex_cache_slots * (uint32_t)sizeof(fx_pipeline_vertex);
}

uint32_t anchor_bench_buffer_bytes(const anchor_bench_config *c)
{
    return anchor_bench_color_bytes(c) + anchor_bench_depth_bytes(c) + c->bin_arena_bytes +
           anchor_bench_vertex_bytes(c);
}
