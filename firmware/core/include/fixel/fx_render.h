/*
 * fx_render.h — the render context: targets, bands, draw state, screen-space primitives.
 *
 * Everything is handed in by the caller: fixel allocates nothing. A frame is drawn in
 * horizontal bands of band_height rows; each finished band goes to the flush callback.
 *
 *   fx_frame_begin(&ctx);
 *   do {
 *       draw_scene(&ctx);              // fx_draw_* / fx_raster_* calls
 *   } while (fx_frame_next(&ctx));
 *
 * Picture loop (no bin arena): each pass of the loop draws into the current band and
 * fx_frame_next() flushes it and starts the next, returning 0 after the last band.
 * Bin mode (a bin arena was given): the first pass only records set-up triangles in the
 * arena; fx_frame_next() then renders and flushes every band from the arena and returns 0.
 * If the arena filled up, fx_frame_status() is FX_ERR_ARENA_FULL and fx_frame_next()
 * falls back to the picture loop for this frame: it returns 1 and the app's draw calls
 * run once per band, so the frame is still complete. Nothing is ever written past the arena.
 */
#ifndef FIXEL_FX_RENDER_H
#define FIXEL_FX_RENDER_H

#include <stddef.h>
#include <stdint.h>

#include "fixel/fx_math.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum fx_status {
    FX_OK = 0,
    FX_ERR_ARG = -1,        /* a NULL pointer, a zero or negative size, a bad enum */
    FX_ERR_FORMAT = -2,     /* pixel format not usable with this configuration */
    FX_ERR_ARENA_FULL = -3, /* bin arena too small for the frame (fell back, see above) */
    FX_ERR_RANGE = -4,      /* a value outside what the renderer can represent */
    FX_ERR_BUFFER = -5      /* a caller buffer too small for the configuration */
} fx_status;

/* Output pixel formats, as the bytes land in the band buffer handed to flush(). */
typedef enum fx_format {
    FX_FMT_RGB565_LE = 0, /* uint16 rrrrrggg gggbbbbb, low byte first */
    FX_FMT_RGB565_BE,     /* the same, high byte first: what SPI panels (ST7789, ILI9341) take */
    FX_FMT_RGB888,        /* 3 bytes: R, G, B */
    FX_FMT_RGB332,        /* 1 byte: rrrgggbb */
    FX_FMT_L8,            /* 1 byte luminance (Rec. 601 weights) */
    FX_FMT_I8,            /* 1 byte palette index (needs palette + palette_lut) */
    FX_FMT_MONO1_PAGE,    /* 1 bit, SSD1306 page layout: byte (page, x) holds rows 8*page..+7,
                             bit 0 at the top; band_height must be a multiple of 8 */
    FX_FMT_COUNT
} fx_format;

typedef void (*fx_flush_fn)(void *user, int x, int y, int w, int h, const void *pixels);
typedef void (*fx_wait_fn)(void *user, const void *pixels);

typedef struct fx_target_config {
    int width, height;       /* the frame, in pixels */
    int band_height;         /* rows per band; == height renders the full frame at once */
    fx_format format;
    void *color[2];          /* band colour buffers, fx_band_color_bytes() each;
                                color[1] may be NULL (no ping-pong) */
    uint16_t *depth;         /* width * band_height entries, or NULL for no depth buffer */
    const uint8_t *palette;  /* FX_FMT_I8: 256 RGB triplets */
    const uint8_t *palette_lut; /* FX_FMT_I8: 4096 entries, RGB444 -> nearest index */
    fx_flush_fn flush;       /* receives each finished band; may be NULL */
    fx_wait_fn wait;         /* called before a band buffer is drawn into again (DMA done) */
    void *user;              /* passed to flush and wait */
    void *bin_arena;         /* optional: bin mode (see top of file) */
    size_t bin_arena_bytes;
} fx_target_config;

typedef enum fx_depth_func {
    FX_DEPTH_NEVER = 0, FX_DEPTH_LESS, FX_DEPTH_EQUAL, FX_DEPTH_LEQUAL,
    FX_DEPTH_GREATER, FX_DEPTH_NOTEQUAL, FX_DEPTH_GEQUAL, FX_DEPTH_ALWAYS
} fx_depth_func;

typedef enum fx_blend { FX_BLEND_OFF = 0, FX_BLEND_ALPHA, FX_BLEND_ADD } fx_blend;
typedef enum fx_cull { FX_CULL_NONE = 0, FX_CULL_BACK, FX_CULL_FRONT } fx_cull;
typedef enum fx_shade { FX_SHADE_GOURAUD = 0, FX_SHADE_FLAT } fx_shade;

typedef struct fx_state {
    uint8_t depth_test;      /* 0: no test, no write */
    uint8_t depth_func;      /* fx_depth_func, default FX_DEPTH_LEQUAL (the seed's x <= D) */
    uint8_t depth_write;     /* 1: passing fragments store their depth */
    uint8_t wbuffer;         /* 1: store depth linear in view distance (w) instead of z/w */
    uint8_t blend;           /* fx_blend */
    uint8_t cull;            /* fx_cull; front = counter-clockwise on screen */
    uint8_t shade;           /* fx_shade: flat takes the colour of the provoking (last) vertex */
    uint8_t dither;          /* 1: ordered 4x4 Bayer dither where the format loses precision */
    uint8_t perspective;     /* 1: colour (and u, v) interpolated perspective-correct via 1/w */
    /* Texturing (fixel/fx_texture.h); appended so older initialisers stay valid. */
    uint8_t texenv;          /* fx_texenv: MODULATE (default), REPLACE, DECAL */
    uint8_t alpha_test;      /* 1: keep a fragment only when its alpha >= alpha_ref (glTF MASK) */
    uint8_t alpha_ref;       /* 0..255 (glTF alphaCutoff x 255; 128 for the default 0.5) */
    uint8_t persp_step;      /* textures: 0 affine, 1 exact, 2..16 (power of two) pixels
                                between perspective divides; fx_state_default: 8 */
} fx_state;

/* A vertex after projection: what the rasteriser consumes. */
typedef struct fx_raster_vertex {
    int32_t x, y;            /* pixels * 16 (1/16-pixel grid), y down, origin top-left */
    uint32_t z;              /* depth in buffer units as Q16.16: 0 near .. 65535 << 16 far */
    fx32 w;                  /* clip-space w (> 0), used for perspective and the w-buffer */
    uint8_t r, g, b, a;
    fx32 u, v;               /* texture coordinates, 1.0 == FX_ONE */
} fx_raster_vertex;

/* The context: the caller owns it (static or on the stack). Its fields, defined in
 * fixel/fx_context.h, are private: use the functions. */
typedef struct fx_context fx_context;

size_t fx_band_color_bytes(fx_format format, int width, int band_height);

fx_status fx_context_init(fx_context *ctx, const fx_target_config *config);
void fx_set_state(fx_context *ctx, const fx_state *state);
void fx_state_default(fx_state *state);
void fx_set_clear_color(fx_context *ctx, uint8_t r, uint8_t g, uint8_t b);
void fx_set_clear_depth(fx_context *ctx, uint16_t depth);
/* The w-buffer maps view distance w in [near, far] (fx32, near < far) linearly to depth
 * 0..65535; outside that range it clamps. Default [FX_ONE/2, 100*FX_ONE]. */
fx_status fx_set_wbuffer_range(fx_context *ctx, fx32 near_w, fx32 far_w);

/* Builds the RGB444 -> index table that FX_FMT_I8 needs: lut[(r>>4)<<8 | (g>>4)<<4 | b>>4]
 * is the palette entry nearest (squared RGB distance, lowest index on a tie) to the
 * colour (17*r4, 17*g4, 17*b4) of that RGB444 cell. palette: 256 RGB triplets. */
void fx_palette_build_lut(const uint8_t palette[768], uint8_t lut[4096]);

void fx_frame_begin(fx_context *ctx);
int fx_frame_next(fx_context *ctx);
fx_status fx_frame_status(const fx_context *ctx);

/* Screen-space primitives (after the vertex stage). Culling and state apply. */
void fx_raster_triangle(fx_context *ctx, const fx_raster_vertex *v0,
                        const fx_raster_vertex *v1, const fx_raster_vertex *v2);
void fx_raster_line(fx_context *ctx, const fx_raster_vertex *v0, const fx_raster_vertex *v1);
void fx_raster_point(fx_context *ctx, const fx_raster_vertex *v, int size);

#ifdef __cplusplus
}
#endif

#include "fixel/fx_context.h"

#endif
