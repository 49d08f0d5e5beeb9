/*
 * anchor_bench_config.h — the memory configurations in which the benchmark draws the
 * anchor scene, shared by the host runner (sim/headless/fixel_bench.c) and the Cortex-M
 * program (firmware/apps/bench), so that both draw each configuration the same way.
 *
 *   full        the page's figure: the whole 320x240 frame in one band (band height 240),
 *               one colour buffer, a full-frame depth buffer, a vertex cache slot per
 *               sphere vertex, no bin arena.
 *   banded_32k  what a board with 32 KB of RAM for the renderer can afford, everything
 *               included (colour bands, depth band, bin arena, vertex cache, context,
 *               pipeline, stack): 7-row bands in two ping-pong RGB565 buffers (DMA one
 *               while drawing the next), a 16-bit depth band, a 64-slot vertex cache (the
 *               sphere's rows are 33 vertices apart: 64 direct-mapped slots hold a row and
 *               the next) and a 14,528-byte bin arena, what is left. The anchor
 *               frame's records and vertices take about 9.2 KB of it; the rest keeps the set-up of
 *               the triangles that cross a band boundary (about 30 at a time), so each is
 *               set up once. (Taller bands cost fewer span-loop calls, but leave too little
 *               arena for those set-ups; 6-row bands cost more calls.)
 *
 * Every size is a compile-time constant (ANCHOR_CFG_*), so programs can declare their
 * buffers statically; ANCHOR_CFG_MAX_* is the largest over all entries.
 */
#ifndef FIXEL_APPS_ANCHOR_BENCH_CONFIG_H
#define FIXEL_APPS_ANCHOR_BENCH_CONFIG_H

#include <stddef.h>
#include <stdint.h>

#include "anchor_scene.h"

#ifdef __cplusplus
extern "C" {
#endif

#define ANCHOR_CFG_FULL_BAND_HEIGHT ANCHOR_HEIGHT
#define ANCHOR_CFG_FULL_COLOR_BUFFERS 1
#define ANCHOR_CFG_FULL_BIN_ARENA_BYTES 0
#define ANCHOR_CFG_FULL_VERTEX_CACHE_SLOTS ANCHOR_SPHERE_VERTICES

#define ANCHOR_CFG_BANDED_32K_BAND_HEIGHT 7
#define ANCHOR_CFG_BANDED_32K_COLOR_BUFFERS 2
#define ANCHOR_CFG_BANDED_32K_BIN_ARENA_BYTES 14528
#define ANCHOR_CFG_BANDED_32K_VERTEX_CACHE_SLOTS 64
#define ANCHOR_CFG_BANDED_32K_RAM_BUDGET 32768

#define ANCHOR_CFG_MAX_BAND_HEIGHT ANCHOR_HEIGHT
#define ANCHOR_CFG_MAX_BIN_ARENA_BYTES ANCHOR_CFG_BANDED_32K_BIN_ARENA_BYTES
#define ANCHOR_CFG_MAX_VERTEX_CACHE_SLOTS ANCHOR_SPHERE_VERTICES

typedef struct anchor_bench_config {
    const char *name;            /* "full", "banded_32k" */
    int band_height;             /* rows per band (ANCHOR_HEIGHT: one band) */
    int color_buffers;           /* 1, or 2 (ping-pong: DMA one while drawing the next) */
    uint32_t bin_arena_bytes;    /* 0: picture loop (draw calls re-run per band) */
    uint32_t vertex_cache_slots; /* fx_pipeline_vertex slots of the vertex stage */
    uint32_t ram_budget_bytes;   /* what the configuration must fit in; 0: no budget */
} anchor_bench_config;

#define ANCHOR_BENCH_CONFIGS 2
extern const anchor_bench_config anchor_bench_configs[ANCHOR_BENCH_CONFIGS];

/* The entry of that name, or NULL. */
const anchor_bench_config *anchor_bench_config_find(const char *name);

/* Bytes of the caller buffers a configuration needs on a 320x240 RGB565 target: colour
 * bands + depth band + bin arena + vertex cache. The RAM a frame needs adds
 * sizeof(fx_context), sizeof(fx_pipeline) and the stack. */
uint32_t anchor_bench_color_bytes(const anchor_bench_config *c);
uint32_t anchor_bench_depth_bytes(const anchor_bench_config *c);
uint32_t anchor_bench_vertex_bytes(const anchor_bench_config *c);
uint32_t anchor_bench_buffer_bytes(const anchor_bench_config *c);

#ifdef __cplusplus
}
#endif

#endif
