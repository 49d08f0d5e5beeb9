/*
 * fixel-bench — the host side of `make bench`: renders the anchor scene
 * (shared/BENCH-SCENE.md, Gouraud variant) full-frame into a 320x240 RGB565 buffer with
 * a 16-bit depth buffer, one pose per run, through anchor_render_frame(), the function
 * scripts/bench_report.py counts with valgrind --toggle-collect.
 *
 *   fixel-bench --pose K [--json] [--frame-out FILE] [--band-height H] [--bin BYTES]
 *               [--config NAME] [--stack]               render pose K (0..7)
 *   fixel-bench --info                                  sizes, as JSON
 *   --textured [--persp-step N]   the textured variant (256x256 RGB565 checker, nearest,
 *                                 texture x vertex colour), N = 8 (default), 0 affine, 1, 16
 *   --config NAME   a memory configuration of firmware/apps/scenes/anchor_bench_config.h
 *                   (full, banded_32k: band height, colour buffers, bin arena, vertex
 *                   cache slots), the same the Cortex-M program draws
 *   --stack         run the frame on a thread whose stack was painted, and report the
 *                   frame's stack high-water mark (stack_bytes in --json)
 *
 * The page's figure is the full frame (band height 240, the default). --band-height H
 * draws the same frame in H-row bands (one band buffer, flushed into the frame buffer):
 * the picture loop, or with --bin BYTES the bin mode with an arena of that size. Those
 * show what bands cost on a board without 300 KB of RAM.
 *
 * --json prints the frame's statistics; --frame-out writes the raw frame (320*240
 * little-endian RGB565 words) for tests. Buffers are static and aligned, so every run
 * executes exactly the same instructions (memset and friends branch on alignment).
 */
#include <pthread.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "anchor_bench_config.h"
#include "anchor_scene.h"
#include "fixel/fx_pipeline.h"
#include "fixel/fx_render.h"
#include "tri_count.h"

#define W ANCHOR_WIDTH
#define H ANCHOR_HEIGHT
#define CACHE_SLOTS ANCHOR_SPHERE_VERTICES

static uint16_t color_buf[W * H] __attribute__((aligned(64)));
static uint16_t depth_buf[W * H] __attribute__((aligned(64)));
static fx_pipeline_vertex cache[CACHE_SLOTS] __attribute__((aligned(64)));
static uint16_t band_color[W * H] __attribute__((aligned(64)));
static uint16_t band_color2[W * H] __attribute__((aligned(64)));
static uint8_t bin_arena[256 * 1024] __attribute__((aligned(64)));
static uint16_t tex_texels[ANCHOR_TEXTURE_SIDE * ANCHOR_TEXTURE_SIDE] __attribute__((aligned(64)));
static fx_texture tex;
static fx_sampler sampler;
static int textured, persp_step = 8, color_buffers = 1;
static uint32_t cache_slots = CACHE_SLOTS;
static fx_context ctx;
static fx_pipeline pipe;

/* Banded runs: each finished band lands in the frame buffer, as a panel would get it. */
static void flush_band(void *user, int x, int y, int w, int h, const void *pixels)
{
    (void)user;
    for (int j = 0; j < h; j++)
        memcpy(&color_buf[(y + j) * W + x], (const uint16_t *)pixels + j * w, (size_t)w * 2);
}

static int usage(void)
{
    fprintf(stderr, "usage: fixel-bench --pose K [--json] [--frame-out FILE] [--band-height H] "
                    "[--bin BYTES] [--config full|banded_32k] [--stack] [--textured [--persp-step 0|1|8|16]] | --info\n");
    return 2;
}

static int setup(int band_h, size_t bin_bytes)
{
    fx_target_config cfg;
    memset(&cfg, 0, sizeof cfg);
    cfg.width = W;
    cfg.height = H;
    cfg.band_height = band_h; /* H: the full frame in one band */
    cfg.format = FX_FMT_RGB565_LE;
    cfg.color[0] = band_h == H ? color_buf : band_color;
    cfg.color[1] = color_buffers > 1 ? band_color2 : NULL;
    cfg.depth = depth_buf;
    if (band_h != H)
        cfg.flush = flush_band;
    if (bin_bytes) {
        cfg.bin_arena = bin_arena;
        cfg.bin_arena_bytes = bin_bytes;
    }
    if (fx_context_init(&ctx, &cfg) != FX_OK || fx_pipeline_init(&pipe, &ctx, cache, cache_slots) != FX_OK ||
        (textured ? anchor_setup_textured(&ctx, &tex, &sampler, tex_texels, persp_step)
                  : anchor_setup(&ctx, &pipe, ANCHOR_GOURAUD)) != FX_OK) {
        fprintf(stderr, "fixel-bench: set-up failed\n");
        return -1;
    }
    return 0;
}

static uint32_t crc32(const uint8_t *p, size_t n)
{
    uint32_t c = 0xFFFFFFFFu;
    for (size_t i = 0; i < n; i++) {
        c ^= p[i];
        for (int k = 0; k < 8; k++)
            c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
    }
    return ~c;
}

static void print_info(void)
{
    size_t color = sizeof color_buf, depth = sizeof depth_buf;
    printf("{\"frame_function\": \"anchor_render_frame\", \"width\": %d, \"height\": %d, "
           "\"format\": \"RGB565\", \"compiler\": \"%s\", \"ram\": {\"color_bytes\": %zu, "
           "\"depth_bytes\": %zu, \"context_bytes\": %zu, \"pipeline_bytes\": %zu, "
           "\"vertex_cache_bytes\": %zu, \"vertex_cache_slots\": %d, \"total_bytes\": %zu}, \"configs\": [",
           W, H, "gcc " __VERSION__ " -O2", color, depth, sizeof ctx, sizeof pipe, sizeof cache,
           CACHE_SLOTS, color + depth + sizeof ctx + sizeof pipe + sizeof cache);
    for (int i = 0; i < ANCHOR_BENCH_CONFIGS; i++) {
        const anchor_bench_config *c = &anchor_bench_configs[i];
        printf("%s{\"name\": \"%s\", \"band_height\": %d, \"color_buffers\": %d, \"bin_arena_bytes\": %u, "
               "\"vertex_cache_slots\": %u, \"ram_budget_bytes\": %u, \"color_bytes\": %u, \"depth_bytes\": %u, "
               "\"vertex_cache_bytes\": %u, \"buffer_bytes\": %u}",
               i ? ", " : "", c->name, c->band_height, c->color_buffers, (unsigned)c->bin_arena_bytes,
               (unsigned)c->vertex_cache_slots, (unsigned)c->ram_budget_bytes, (unsigned)anchor_bench_color_bytes(c),
               (unsigned)anchor_bench_depth_bytes(c), (unsigned)anchor_bench_vertex_bytes(c),
               (unsigned)anchor_bench_buffer_bytes(c));
    }
    printf("]}\n");
}

/* --stack: the frame runs on a thread whose stack is painted first; the deepest byte that
 * changed gives its high-water mark, less that of an empty thread (glibc keeps the thread
 * descriptor and TLS at the top of a caller-provided stack). */
#define STACK_BYTES (1024 * 1024)
#define STACK_PAINT 0xA5
static uint8_t thread_stack[STACK_BYTES] __attribute__((aligned(64)));
static int thread_pose = -1;
static fx_status thread_status;

static void *frame_thread(void *arg)
{
    (void)arg;
    if (thread_pose >= 0)
        thread_status = anchor_render_frame(&ctx, &pipe, thread_pose);
    return NULL;
}

static long stack_used(int pose)
{
    pthread_attr_t attr;
    pthread_t t;
    size_t i = 0;
    memset(thread_stack, STACK_PAINT, sizeof thread_stack);
    thread_pose = pose;
    if (pthread_attr_init(&attr) != 0 || pthread_attr_setstack(&attr, thread_stack, sizeof thread_stack) != 0 ||
        pthread_create(&t, &attr, frame_thread, NULL) != 0 || pthread_join(t, NULL) != 0)
        return -1;
    pthread_attr_destroy(&attr);
    while (i < sizeof thread_stack && thread_stack[i] == STACK_PAINT)
        i++;
    return (long)(sizeof thread_stack - i);
}

int main(int argc, char **argv)
{
    int pose = -1, json = 0, info = 0, band_h = H, measure_stack = 0;
    long stack_bytes = -1;
    const anchor_bench_config *config = NULL;
    long bin_bytes = 0;
    const char *frame_out = NULL;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--pose") && i + 1 < argc)
            pose = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--textured"))
            textured = 1;
        else if (!strcmp(argv[i], "--persp-step") && i + 1 < argc)
            persp_step = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--json"))
            json = 1;
        else if (!strcmp(argv[i], "--info"))
            info = 1;
        else if (!strcmp(argv[i], "--band-height") && i + 1 < argc)
            band_h = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--bin") && i + 1 < argc)
            bin_bytes = atol(argv[++i]);
        else if (!strcmp(argv[i], "--config") && i + 1 < argc) {
            config = anchor_bench_config_find(argv[++i]);
            if (!config)
                return usage();
        } else if (!strcmp(argv[i], "--stack"))
            measure_stack = 1;
        else if (!strcmp(argv[i], "--frame-out") && i + 1 < argc)
            frame_out = argv[++i];
        else
            return usage();
    }
    if (info) {
        print_info();
        return 0;
    }
    if (config) {
        band_h = config->band_height;
        bin_bytes = (long)config->bin_arena_bytes;
        color_buffers = config->color_buffers;
        cache_slots = config->vertex_cache_slots;
    }
    if (persp_step != 0 && persp_step != 1 && persp_step != 8 && persp_step != 16)
        return usage();
    if (pose < 0 || pose >= ANCHOR_POSES || band_h < 1 || band_h > H || bin_bytes < 0 ||
        bin_bytes > (long)sizeof bin_arena)
        return usage();
    if (setup(band_h, (size_t)bin_bytes) != 0)
        return 1;
    if (measure_stack) {
        long empty = stack_used(-1), used = stack_used(pose);
        if (empty < 0 || used < 0) {
            fprintf(stderr, "fixel-bench: cannot run the frame on a thread\n");
            return 1;
        }
        stack_bytes = used - empty;
        if (thread_status != FX_OK) {
            fprintf(stderr, "fixel-bench: drawing failed\n");
            return 1;
        }
    } else if (anchor_render_frame(&ctx, &pipe, pose) != FX_OK) {
        fprintf(stderr, "fixel-bench: drawing failed\n");
        return 1;
    }
    if (json) {
        long covered = 0;
        const uint16_t clear565 = (ANCHOR_CLEAR_R >> 3) << 11 | (ANCHOR_CLEAR_G >> 2) << 5 | ANCHOR_CLEAR_B >> 3;
        /* Full frame: the depth buffer tells; banded, it holds only the last band, and
         * no colour of the scene equals the clear colour (tests/unit/test_scene_anchor). */
        for (int i = 0; i < W * H; i++)
            covered += band_h == H ? depth_buf[i] != 0xFFFF : color_buf[i] != clear565;
        fx_mat4 proj, cube_mv, sphere_mv, mvp;
        tri_counts tc;
        memset(&tc, 0, sizeof tc);
        anchor_projection_matrix(&proj);
        anchor_pose_modelview(pose, &cube_mv, &sphere_mv);
        fx_mat4_mul(&mvp, &proj, &sphere_mv);
        tri_count_mesh(&tc, &pipe, &anchor_sphere, &mvp);
        fx_mat4_mul(&mvp, &proj, &cube_mv);
        tri_count_mesh(&tc, &pipe, &anchor_cube, &mvp);
        printf("{\"pose\": %d, \"covered_pixels\": %ld, \"triangles\": %ld, \"front_facing\": %ld, "
               "\"back_facing\": %ld, \"clipped\": %ld, \"rejected\": %ld, "
               "\"guard_band_rejected\": %u, \"band_height\": %d, \"bin_arena_bytes\": %ld, "
               "\"bin_arena_used\": %zu, \"frame_status\": %d, \"frame_crc32\": \"%08x\", "
               "\"config\": \"%s\", \"stack_bytes\": %ld}\n",
               pose, covered, tc.submitted, tc.drawn, tc.culled, tc.clipped, tc.rejected,
               (unsigned)fx_context_rejected(&ctx), band_h, bin_bytes, fx_context_arena_used(&ctx),
               (int)fx_frame_status(&ctx), (unsigned)crc32((const uint8_t *)color_buf, sizeof color_buf),
               config ? config->name : "", stack_bytes);
    }
    if (frame_out) {
        FILE *f = fopen(frame_out, "wb");
        if (!f || fwrite(color_buf, sizeof color_buf, 1, f) != 1 || fclose(f) != 0) {
            fprintf(stderr, "fixel-bench: cannot write %s\n", frame_out);
            return 1;
        }
    }
    return 0;
}
