/*
 * anchor_bench.c — the anchor scene's benchmark program for bare-metal cores: draws
 * the frame of each requested pose between two marker calls and hands the frames to the
 * port (anchor_bench.h describes the command line and the output). Integer C99.
 */
#include <string.h>

#include "anchor_bench.h"
#include "anchor_bench_config.h"
#include "anchor_scene.h"

#define W ANCHOR_WIDTH
#define H ANCHOR_HEIGHT

/* Buffers big enough for every configuration; each uses the part it needs. */
static uint16_t color_buf[W * ANCHOR_CFG_MAX_BAND_HEIGHT] __attribute__((aligned(8)));
static uint16_t band_buf[W * ANCHOR_CFG_BANDED_32K_BAND_HEIGHT] __attribute__((aligned(8)));
static uint16_t depth_buf[W * ANCHOR_CFG_MAX_BAND_HEIGHT] __attribute__((aligned(8)));
static fx_pipeline_vertex cache[ANCHOR_CFG_MAX_VERTEX_CACHE_SLOTS] __attribute__((aligned(8)));
static uint8_t arena[ANCHOR_CFG_MAX_BIN_ARENA_BYTES + 1] __attribute__((aligned(8)));
#if FX_CONFIG_TEXTURE
static uint16_t texels[ANCHOR_TEXTURE_SIDE * ANCHOR_TEXTURE_SIDE] __attribute__((aligned(8)));
static fx_texture tex;
static fx_sampler sampler;
#endif
static fx_context ctx;
static fx_pipeline pipe;

/* Banded configurations: each band goes to the open frame file, as a panel's DMA. */
static int out_handle = -1;
static int flush_failed;

static void flush_band(void *user, int x, int y, int w, int h, const void *pixels)
{
    (void)user;
    (void)x;
    (void)y;
    if (anchor_bench_port_write(out_handle, pixels, (size_t)w * (size_t)h * 2u) != 0)
        flush_failed = 1;
}

/* A small line builder: text and decimal numbers. */
typedef struct line {
    char s[256];
    int n;
} line;

static void put_s(line *l, const char *s)
{
    while (*s && l->n < (int)sizeof l->s - 1)
        l->s[l->n++] = *s++;
    l->s[l->n] = 0;
}

static void put_i(line *l, long v)
{
    char d[24];
    int k = 0;
    unsigned long u = v < 0 ? 0ul - (unsigned long)v : (unsigned long)v;
    if (v < 0)
        put_s(l, "-");
    do {
        d[k++] = (char)('0' + u % 10u);
        u /= 10u;
    } while (u);
    while (k > 0) {
        char c[2];
        c[0] = d[--k];
        c[1] = 0;
        put_s(l, c);
    }
}

static void put_kv(line *l, const char *key, long v)
{
    put_s(l, " ");
    put_s(l, key);
    put_s(l, "=");
    put_i(l, v);
}

static int fail(const char *what)
{
    line l;
    l.n = 0;
    put_s(&l, "fxbench: error: ");
    put_s(&l, what);
    put_s(&l, "\n");
    anchor_bench_port_print(l.s);
    return 1;
}

/* The next space-separated word of *p, NUL-terminated in place (or NULL at the end). */
static char *word(char **p)
{
    char *w;
    while (**p == ' ')
        (*p)++;
    if (!**p)
        return NULL;
    w = *p;
    while (**p && **p != ' ')
        (*p)++;
    if (**p)
        *(*p)++ = 0;
    return w;
}

static int setup(const anchor_bench_config *c, anchor_variant variant, int persp_step)
{
    fx_target_config cfg;
    memset(&cfg, 0, sizeof cfg);
    cfg.width = W;
    cfg.height = H;
    cfg.band_height = c->band_height;
    cfg.format = FX_FMT_RGB565_LE;
    cfg.color[0] = color_buf;
    cfg.color[1] = c->color_buffers > 1 ? band_buf : NULL;
    cfg.depth = depth_buf;
    if (c->band_height != H)
        cfg.flush = flush_band;
    if (c->bin_arena_bytes) {
        cfg.bin_arena = arena;
        cfg.bin_arena_bytes = c->bin_arena_bytes;
    }
    if (fx_context_init(&ctx, &cfg) != FX_OK ||
        fx_pipeline_init(&pipe, &ctx, cache, c->vertex_cache_slots) != FX_OK)
        return -1;
#if FX_CONFIG_TEXTURE
    if (variant == ANCHOR_TEXTURED)
        return anchor_setup_textured(&ctx, &tex, &sampler, texels, persp_step) == FX_OK ? 0 : -1;
#else
    (void)variant, (void)persp_step; /* main() refuses the textured variants without texture support */
#endif
    return anchor_setup(&ctx, &pipe, ANCHOR_GOURAUD) == FX_OK ? 0 : -1;
}

static int run_pose(const anchor_bench_config *c, anchor_variant variant, int persp_step,
                    const char *variant_name, int pose, const char *prefix)
{
    static char path[200];
    line l;
    uintptr_t sp, lowest;
    fx_status st;
    long covered = -1;
    int i;

    if (setup(c, variant, persp_step) != 0)
        return fail("set-up failed");
    l.n = 0;
    put_s(&l, prefix);
    put_s(&l, ".pose");
    put_i(&l, pose);
    put_s(&l, ".rgb565");
    memcpy(path, l.s, (size_t)l.n + 1);
    out_handle = anchor_bench_port_open(path);
    if (out_handle < 0)
        return fail("cannot open the frame file");
    flush_failed = 0;
    /* Compile-time guards: the configuration's buffers are the ones declared above. */
    if (c->band_height > ANCHOR_CFG_MAX_BAND_HEIGHT || c->bin_arena_bytes > ANCHOR_CFG_MAX_BIN_ARENA_BYTES ||
        c->vertex_cache_slots > ANCHOR_CFG_MAX_VERTEX_CACHE_SLOTS ||
        (c->color_buffers > 1 && c->band_height > ANCHOR_CFG_BANDED_32K_BAND_HEIGHT))
        return fail("configuration larger than the program's buffers");

    anchor_bench_port_stack_paint();
    sp = anchor_bench_port_sp();
    anchor_bench_frame_begin();
    st = anchor_render_frame(&ctx, &pipe, pose);
    anchor_bench_frame_end();
    lowest = anchor_bench_port_stack_lowest();

    if (c->band_height == H) {
        if (anchor_bench_port_write(out_handle, color_buf, sizeof color_buf) != 0)
            flush_failed = 1;
        covered = 0;
        for (i = 0; i < W * H; i++)
            covered += depth_buf[i] != 0xFFFF;
    }
    anchor_bench_port_close(out_handle);
    out_handle = -1;
    if (flush_failed)
        return fail("cannot write the frame file");

    l.n = 0;
    put_s(&l, "fxbench");
    put_kv(&l, "pose", pose);
    put_s(&l, " variant=");
    put_s(&l, variant_name);
    put_s(&l, " config=");
    put_s(&l, c->name);
    put_kv(&l, "status", (long)st);
    put_kv(&l, "frame_status", (long)fx_frame_status(&ctx));
    put_kv(&l, "covered", covered);
    put_kv(&l, "stack", sp > lowest ? (long)(sp - lowest) : 0);
    put_kv(&l, "arena_used", (long)fx_context_arena_used(&ctx));
    put_kv(&l, "context", (long)sizeof ctx);
    put_kv(&l, "pipeline", (long)sizeof pipe);
    put_kv(&l, "buffers", (long)anchor_bench_buffer_bytes(c));
    put_s(&l, "\n");
    anchor_bench_port_print(l.s);
    return st == FX_OK ? 0 : 1;
}

int main(void)
{
    static char cmdline[256];
    char *p = cmdline, *v, *cfg_name, *poses, *prefix;
    const anchor_bench_config *c;
    anchor_variant variant;
    int persp_step = 8, rc = 0;

    if (anchor_bench_port_cmdline(cmdline, (int)sizeof cmdline) < 0)
        return fail("no command line (semihosting arg=...)");
    v = word(&p);
    cfg_name = word(&p);
    poses = word(&p);
    prefix = word(&p);
    if (!prefix)
        return fail("usage: VARIANT CONFIG POSES PREFIX");
    if (!strcmp(v, "gouraud"))
        variant = ANCHOR_GOURAUD;
    else if (!strcmp(v, "textured"))
        variant = ANCHOR_TEXTURED;
    else if (!strcmp(v, "textured_affine"))
        variant = ANCHOR_TEXTURED, persp_step = 0;
    else
        return fail("variant must be gouraud, textured or textured_affine");
#if !FX_CONFIG_TEXTURE
    if (variant == ANCHOR_TEXTURED)
        return fail("this image has no texture support (FX_CONFIG_TEXTURE=0): gouraud only");
#endif
    c = anchor_bench_config_find(cfg_name);
    if (!c)
        return fail("unknown configuration");
    for (p = poses; *p;) {
        int pose = 0, digits = 0;
        while (*p >= '0' && *p <= '9') {
            pose = pose * 10 + (*p++ - '0');
            digits++;
        }
        if (!digits || pose >= ANCHOR_POSES || (*p && *p != ','))
            return fail("poses: comma-separated numbers 0..7");
        if (*p == ',')
            p++;
        rc |= run_pose(c, variant, persp_step, v, pose, prefix);
    }
    anchor_bench_port_print(rc ? "fxbench: FAILED\n" : "fxbench: done\n");
    return rc ? 2 : 0;
}
