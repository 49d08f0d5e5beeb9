/*
 * fixel-bench — the host side of `make bench`: renders the anchor scene
 * (shared/BENCH-SCENE.md, Gouraud variant) full-frame into a 320x240 RGB565 buffer with
 * a 16-bit depth buffer, one pose per run, through anchor_render_frame(), the function
 * scripts/bench_report.py counts with valgrind --toggle-collect. Options: usage_text below
 * (conventions: sim/common/fx_cli.h).
 *
 * The page's figure is the full frame (band height 240, the default). --band-height H
 * draws the same frame in H-row bands (one band buffer, flushed into the frame buffer):
 * the picture loop, or with --bin BYTES the bin mode with an arena of that size. Those
 * show what bands cost on a board without 300 KB of RAM.
 *
 * Without --json it prints one line of the frame's statistics; --json prints them all;
 * --frame-out writes the raw frame (320*240 little-endian RGB565 words) for tests. Buffers
 * are static and aligned, so every run executes exactly the same instructions (memset and
 * friends branch on alignment).
 */
#include <errno.h>
#include <pthread.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "anchor_bench_config.h"
#include "anchor_scene.h"
#include "fx_cli.h"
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

static const char usage_text[] =
    "usage: fixel-bench [--pose K] [--json] [--frame-out FILE] [--band-height H] [--bin BYTES]\n"
    "                   [--config full|banded_32k] [--stack] [--textured [--persp-step 0|1|8|16]]\n"
    "       fixel-bench --info\n"
    "Renders one frame of the anchor scene (docs/bench.md), 320x240 RGB565, through\n"
    "anchor_render_frame, the function make bench counts, and prints its statistics.\n"
    "\n"
    "  --pose K          the pose, 0..7 (default 0)\n"
    "  --json            every statistic as one JSON object\n"
    "  --frame-out FILE  write the raw frame (320*240 little-endian RGB565 words)\n"
    "  --band-height H   draw in H-row bands, 1..240 (default 240: the full frame)\n"
    "  --bin BYTES       bin mode with an arena of BYTES, 0..262144 (default 0: picture loop)\n"
    "  --config NAME     a memory configuration of anchor_bench_config.h: full, banded_32k\n"
    "                    (band height, colour buffers, bin arena, vertex cache slots)\n"
    "  --stack           run the frame on a painted thread stack; report its high-water mark\n"
    "  --textured        the textured variant (256x256 RGB565 checker, nearest, modulate)\n"
    "  --persp-step N    textured: pixels per perspective divide, 0 (affine), 1, 8 (default), 16\n"
    "  --info            the sizes of the frame's buffers and the configurations, as JSON\n"
    "  --help            this text\n"
    "  --version         the version\n";

static void setup(int band_h, size_t bin_bytes)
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
                  : anchor_setup(&ctx, &pipe, ANCHOR_GOURAUD)) != FX_OK)
        fx_cli_fail("the renderer refused the set-up (%d-row bands, %zu-byte bin arena)", band_h, bin_bytes);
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

enum {
    OPT_POSE = FX_CLI_OPT, OPT_TEXTURED, OPT_PERSP_STEP, OPT_JSON, OPT_INFO, OPT_BAND_HEIGHT, OPT_BIN, OPT_CONFIG,
    OPT_STACK, OPT_FRAME_OUT
};

int main(int argc, char **argv)
{
    static const struct option opts[] = {{"pose", required_argument, NULL, OPT_POSE},
                                         {"textured", no_argument, NULL, OPT_TEXTURED},
                                         {"persp-step", required_argument, NULL, OPT_PERSP_STEP},
                                         {"json", no_argument, NULL, OPT_JSON},
                                         {"info", no_argument, NULL, OPT_INFO},
                                         {"band-height", required_argument, NULL, OPT_BAND_HEIGHT},
                                         {"bin", required_argument, NULL, OPT_BIN},
                                         {"config", required_argument, NULL, OPT_CONFIG},
                                         {"stack", no_argument, NULL, OPT_STACK},
                                         {"frame-out", required_argument, NULL, OPT_FRAME_OUT},
                                         FX_CLI_STANDARD_OPTIONS};
    static const char *const steps[] = {"0", "1", "8", "16"};
    int pose = 0, json = 0, info = 0, band_h = H, measure_stack = 0;
    long stack_bytes = -1;
    const anchor_bench_config *config = NULL;
    long bin_bytes = 0;
    const char *frame_out = NULL;
    const char *slash = strrchr(argv[0], '/');
    fx_cli_init(slash ? slash + 1 : argv[0], usage_text); /* fixel-bench or fixel-bench-Os */
    for (int c; (c = fx_cli_getopt(argc, argv, opts)) != -1;) {
        switch (c) {
        case OPT_POSE: pose = (int)fx_cli_int(optarg, 0, ANCHOR_POSES - 1); break;
        case OPT_TEXTURED: textured = 1; break;
        case OPT_PERSP_STEP: persp_step = atoi(steps[fx_cli_pick(optarg, steps, 4)]); break;
        case OPT_JSON: json = 1; break;
        case OPT_INFO: info = 1; break;
        case OPT_BAND_HEIGHT: band_h = (int)fx_cli_int(optarg, 1, H); break;
        case OPT_BIN: bin_bytes = fx_cli_int(optarg, 0, (long)sizeof bin_arena); break;
        case OPT_CONFIG: {
            char names[128] = "";
            config = anchor_bench_config_find(optarg);
            if (config)
                break;
            for (int i = 0; i < ANCHOR_BENCH_CONFIGS; i++) {
                strncat(names, i ? "|" : "", sizeof names - strlen(names) - 1);
                strncat(names, anchor_bench_configs[i].name, sizeof names - strlen(names) - 1);
            }
            fx_cli_usage_error("--config: expected %s, got '%s'", names, optarg);
        }
        case OPT_STACK: measure_stack = 1; break;
        case OPT_FRAME_OUT: frame_out = optarg; break;
        }
    }
    if (optind < argc)
        fx_cli_usage_error("unexpected argument '%s'", argv[optind]);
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
    setup(band_h, (size_t)bin_bytes);
    fx_status drawn;
    if (measure_stack) {
        long empty = stack_used(-1), used = stack_used(pose);
        if (empty < 0 || used < 0)
            fx_cli_fail("cannot run the frame on a thread");
        stack_bytes = used - empty;
        drawn = thread_status;
    } else {
        drawn = anchor_render_frame(&ctx, &pipe, pose);
    }
    if (drawn != FX_OK)
        fx_cli_fail("pose %d: drawing failed: %s", pose, fx_status_str(drawn));
    if (frame_out) { /* before the statistics: a run that fails prints no result */
        fx_cli_make_parent(frame_out);
        FILE *f = fopen(frame_out, "wb");
        int ok = f && fwrite(color_buf, sizeof color_buf, 1, f) == 1;
        if (f && fclose(f) != 0)
            ok = 0;
        if (!ok)
            fx_cli_fail("%s: cannot write the frame: %s", frame_out, strerror(errno));
    }
    {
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
        if (json)
            printf("{\"pose\": %d, \"covered_pixels\": %ld, \"triangles\": %ld, \"front_facing\": %ld, "
                   "\"back_facing\": %ld, \"clipped\": %ld, \"rejected\": %ld, "
                   "\"guard_band_rejected\": %u, \"band_height\": %d, \"bin_arena_bytes\": %ld, "
                   "\"bin_arena_used\": %zu, \"frame_status\": %d, \"frame_crc32\": \"%08x\", "
                   "\"config\": \"%s\", \"stack_bytes\": %ld}\n",
                   pose, covered, tc.submitted, tc.drawn, tc.culled, tc.clipped, tc.rejected,
                   (unsigned)fx_context_rejected(&ctx), band_h, bin_bytes, fx_context_arena_used(&ctx),
                   (int)fx_frame_status(&ctx), (unsigned)crc32((const uint8_t *)color_buf, sizeof color_buf),
                   config ? config->name : "", stack_bytes);
        else {
            char variant[64] = "";
            if (textured)
                snprintf(variant, sizeof variant, ", textured (%s)",
                         persp_step == 0 ? "affine" : persp_step == 1 ? "divide every pixel"
                                                    : persp_step == 8 ? "divide every 8 px" : "divide every 16 px");
            printf("pose %d%s: %ld covered pixels; %ld triangles: %ld drawn, %ld culled, %ld clipped, %ld rejected; "
                   "frame crc32 %08x%s\n",
                   pose, variant, covered, tc.submitted, tc.drawn, tc.culled, tc.clipped, tc.rejected,
                   (unsigned)crc32((const uint8_t *)color_buf, sizeof color_buf),
                   fx_frame_status(&ctx) == FX_ERR_ARENA_FULL ? " (bin arena full: picture loop)" : "");
        }
    }
    return 0;
}
