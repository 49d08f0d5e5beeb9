/*
 * fixel-demo — `make run` without a window: renders the demo (firmware/apps/demo) through
 * the real band path — 40-row bands, two ping-pong colour buffers, a flush callback that
 * assembles the frame as a panel would receive it — writes PNGs and prints frame statistics
 * (usage_text below; conventions: sim/common/fx_cli.h).
 */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "demo.h"
#include "fx_cli.h"
#include "fx_png.h"
#include "tri_count.h"

#define MAX_W 1024
#define MAX_H 1024
#define MAX_BAND_PIXELS (MAX_W * 256)

typedef struct flush_log {
    int width, height;
    uint8_t *rgb;           /* the assembled frame, RGB888 */
    uint16_t clear565;
    long bands, bytes, waits, covered;
} flush_log;

static uint16_t band_color[2][MAX_BAND_PIXELS];
static uint16_t band_depth[MAX_BAND_PIXELS];
static uint8_t frame_rgb[MAX_W * MAX_H * 3];
static fx_pipeline_vertex cache[ANCHOR_SPHERE_VERTICES];

/* What a panel driver would do with the band: here, unpack RGB565 into the frame. */
static void on_flush(void *user, int x, int y, int w, int h, const void *pixels)
{
    flush_log *log = (flush_log *)user;
    const uint16_t *src = (const uint16_t *)pixels;
    for (int j = 0; j < h; j++)
        for (int i = 0; i < w; i++) {
            uint16_t p = src[j * w + i];
            uint8_t *d = &log->rgb[((size_t)(y + j) * log->width + x + i) * 3];
            unsigned r = p >> 11, g = (p >> 5) & 63, b = p & 31;
            d[0] = (uint8_t)((r << 3) | (r >> 2));
            d[1] = (uint8_t)((g << 2) | (g >> 4));
            d[2] = (uint8_t)((b << 3) | (b >> 2));
            log->covered += p != log->clear565;
        }
    log->bands++;
    log->bytes += (long)w * h * 2;
}

static void on_wait(void *user, const void *pixels)
{
    (void)pixels;
    ((flush_log *)user)->waits++;
}

static const char usage_text[] =
    "usage: fixel-demo [--out DIR|FILE.png] [--frames N] [--every K] [--band-height H] [--size WxH]\n"
    "Renders the demo (a cube orbiting a sphere) headless through the band path and prints\n"
    "frame statistics.\n"
    "\n"
    "  --out DIR|FILE.png  where the PNGs go (default build/out; folders are created):\n"
    "                      DIR/demo.png the last frame, DIR/demo_NNN.png every K'th frame;\n"
    "                      or FILE.png and FILE_NNN.png\n"
    "  --frames N          frames to draw, 1..100000 (default: one turn, 48)\n"
    "  --every K           write every K'th frame too, 0 for none (default 12)\n"
    "  --band-height H     rows per band (default 40)\n"
    "  --size WxH          frame size, at most 1024x1024 (default 320x240)\n"
    "  --help              this text\n"
    "  --version           the version\n";

enum { OPT_OUT = FX_CLI_OPT, OPT_FRAMES, OPT_EVERY, OPT_BAND_HEIGHT, OPT_SIZE };

static void write_png(const char *path, int width, int height)
{
    errno = 0;
    if (fx_png_write_rgb8(path, width, height, frame_rgb) != 0)
        fx_cli_fail("%s: cannot write the PNG: %s", path, errno ? strerror(errno) : "write error");
}

int main(int argc, char **argv)
{
    static const struct option opts[] = {
        {"out", required_argument, NULL, OPT_OUT},           {"frames", required_argument, NULL, OPT_FRAMES},
        {"every", required_argument, NULL, OPT_EVERY},       {"band-height", required_argument, NULL, OPT_BAND_HEIGHT},
        {"size", required_argument, NULL, OPT_SIZE},         FX_CLI_STANDARD_OPTIONS};
    const char *out = "build/out";
    int frames = DEMO_FRAMES_PER_TURN, every = 12, band_h = 40, width = 320, height = 240, band_given = 0;
    fx_cli_init("fixel-demo", usage_text);
    for (int c; (c = fx_cli_getopt(argc, argv, opts)) != -1;) {
        switch (c) {
        case OPT_OUT: out = optarg; break;
        case OPT_FRAMES: frames = (int)fx_cli_int(optarg, 1, 100000); break;
        case OPT_EVERY: every = (int)fx_cli_int(optarg, 0, 100000); break;
        case OPT_BAND_HEIGHT: band_h = (int)fx_cli_int(optarg, 1, MAX_H), band_given = 1; break;
        case OPT_SIZE: fx_cli_size(optarg, MAX_W, MAX_H, &width, &height); break;
        }
    }
    if (optind < argc)
        fx_cli_usage_error("unexpected argument '%s'", argv[optind]);
    if (!band_given && band_h > height)
        band_h = height;
    if (band_h > height)
        fx_cli_usage_error("--band-height: expected at most the frame's height %d, got %d", height, band_h);
    if ((long)width * band_h > MAX_BAND_PIXELS)
        fx_cli_usage_error("--band-height: a band of %d rows of %d pixels is more than the %d pixels of the band "
                           "buffers", band_h, width, MAX_BAND_PIXELS);

    /* OUT is a folder (OUT/demo.png) or, ending in .png, the last frame's file. */
    char base[4096], path[4200];
    size_t n = strlen(out);
    if (n > 4 && strcmp(out + n - 4, ".png") == 0) {
        snprintf(base, sizeof base, "%.*s", (int)(n - 4), out);
        fx_cli_make_parent(out);
    } else {
        snprintf(base, sizeof base, "%s/demo", out);
        fx_cli_make_dir(out);
    }

    flush_log log;
    memset(&log, 0, sizeof log);
    log.width = width;
    log.height = height;
    log.rgb = frame_rgb;
    log.clear565 = (uint16_t)((ANCHOR_CLEAR_R >> 3) << 11 | (ANCHOR_CLEAR_G >> 2) << 5 | ANCHOR_CLEAR_B >> 3);

    fx_target_config cfg;
    memset(&cfg, 0, sizeof cfg);
    cfg.width = width;
    cfg.height = height;
    cfg.band_height = band_h;
    cfg.format = FX_FMT_RGB565_LE;
    cfg.color[0] = band_color[0];
    cfg.color[1] = band_color[1];
    cfg.depth = band_depth;
    cfg.flush = on_flush;
    cfg.wait = on_wait;
    cfg.user = &log;
    static fx_context ctx;
    static fx_pipeline pipe;
    if (fx_context_init(&ctx, &cfg) != FX_OK ||
        fx_pipeline_init(&pipe, &ctx, cache, ANCHOR_SPHERE_VERTICES) != FX_OK ||
        demo_setup(&ctx, &pipe, width, height) != FX_OK)
        fx_cli_fail("the renderer refused the demo's set-up at %dx%d, %d-row bands", width, height, band_h);

    tri_counts tc;
    memset(&tc, 0, sizeof tc);
    long covered_total = 0, last_covered = 0;
    int written = 0;
    clock_t start = clock();
    for (int n = 0; n < frames; n++) {
        log.covered = 0;
        if (demo_render_frame(&ctx, &pipe, width, height, n) != FX_OK)
            fx_cli_fail("frame %d: the renderer failed", n);
        last_covered = log.covered;
        covered_total += log.covered;
        demo_frame f;
        demo_animate(&f, width, height, n);
        tri_count_mesh(&tc, &pipe, &anchor_sphere, &f.sphere_mvp);
        tri_count_mesh(&tc, &pipe, &anchor_cube, &f.cube_mvp);
        if (every > 0 && n % every == 0) {
            snprintf(path, sizeof path, "%s_%03d.png", base, n);
            write_png(path, width, height);
            written++;
        }
    }
    double secs = (double)(clock() - start) / CLOCKS_PER_SEC;
    snprintf(path, sizeof path, "%s.png", base);
    write_png(path, width, height);

    int bands_per_frame = (height + band_h - 1) / band_h;
    printf("fixel demo: %d frames of %dx%d RGB565, %d bands of %d rows (2 ping-pong buffers)\n",
           frames, width, height, bands_per_frame, band_h);
    printf("  triangles per frame: %.1f submitted, %.1f drawn, %.1f culled (back), %.1f clipped, "
           "%.1f rejected; each band re-runs the draw calls (%d passes a frame)\n",
           (double)tc.submitted / frames, (double)tc.drawn / frames, (double)tc.culled / frames,
           (double)tc.clipped / frames, (double)tc.rejected / frames, bands_per_frame);
    printf("  covered pixels: %.1f per frame on average, %ld in the last frame\n",
           (double)covered_total / frames, last_covered);
    printf("  bands flushed: %ld (%ld bytes, %.0f per frame), waits before reuse: %ld\n",
           log.bands, log.bytes, (double)log.bytes / frames, log.waits);
    printf("  primitives rejected outside the guard band: %u\n", (unsigned)fx_context_rejected(&ctx));
    printf("  host time: %.2f ms per frame (instructions: see `make bench`)\n", 1000.0 * secs / frames);
    printf("  wrote %s (last frame) and %d frame(s) %s_NNN.png\n", path, written, base);
    return 0;
}
