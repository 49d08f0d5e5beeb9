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
 * Bin mode (a bin arena was given): the first pass only records primitives in the
 * arena (frame/fx_bin.c): screen vertices after culling and the guard-band check, each
 * stored once however many triangles share it (16 bytes, 28 when the state reads w, u, v:
 * perspective, w-buffer, texture), a 12-byte record per primitive in the bucket of the band
 * it starts in, and a state record (draw state and texture binding) whenever the state
 * changed; a fixed part of 512 + 6 x bands bytes. fx_frame_next() then renders and flushes
 * every band from the arena, walking the primitives that touch it in the order they were
 * drawn, and returns 0. The arena's free space keeps the set-up of the triangles that go
 * on below their band (about 230 bytes each; without room a triangle is set up again per
 * band: the same pixels), so each is set up once. fx_context_arena_used() after a frame is
 * what it needed: records, vertices, and 8 bytes for each primitive of the fullest band
 * (the replay's lists; a frame whose lists did not fit falls back too, and reports the
 * records and vertices only). 16-bit references reach 256 KB of arena, more is not used.
 * If the arena filled up, fx_frame_status() is FX_ERR_ARENA_FULL and fx_frame_next()
 * falls back to the picture loop for this frame: it returns 1 and the app's draw calls
 * run once per band, so the frame is still complete. Nothing is ever written past the arena.
 *
 * Bands: band k is rows [k * band_height, min((k + 1) * band_height, height)). With two
 * colour buffers band k uses color[k & 1]; wait(user, buf) is called before a buffer that
 * was flushed is drawn into again (so the app's DMA of it can still run), flush(user, 0,
 * y0, width, rows, buf) after each band. At band start the colour buffer is cleared to the
 * clear colour and the depth buffer (shared by all bands, never flushed) to the clear
 * depth. Colour buffers are row-major, tightly packed (stride = width * bytes per pixel;
 * MONO1: width bytes per 8-row page). Ordered dithering is keyed to frame coordinates,
 * so bands join seamlessly: every band height gives the same bytes.
 *
 * Rasterisation rules (fx_raster_triangle):
 * - Pixel centres at (i + 1/2, j + 1/2); top-left fill rule (a centre exactly on a left
 *   edge or a top horizontal edge is in, on a right or bottom edge out): coverage equals an
 *   edge-function rasteriser's with that rule, shared edges are drawn exactly once.
 * - Vertices must lie in the guard band -2^17 <= x, y < 2^17 (1/16 px, about +-8192 px);
 *   a primitive with a vertex outside is rejected whole and counted in
 *   fx_context_rejected() (the vertex stage clips before that). Nothing overflows inside.
 * - Culling by the shoelace sign on screen (y down): counter-clockwise is front. Zero area
 *   draws nothing.
 * - Attributes are planes through the three vertices, evaluated at pixel centres:
 *   colour with 16 fraction bits (rounded to 8 bits per pixel; drift < 1/256 over 300 px),
 *   depth z (Q16.16 buffer units, rounded to 16 bits). Flat shading takes the last vertex.
 *   state.persp_step governs every perspective-correct value: colour with
 *   state.perspective, texel coordinates, w-buffer depth. They are interpolated as c q and
 *   q (q = wmin / w of the triangle) and exact where the span divides: every persp_step
 *   pixels from each span's first pixel (the last sample at its last pixel), linear
 *   between, with a 16-bit reciprocal (fx_arith.h, the same bits on every core). persp_step
 *   1 is exact mode: a divide per pixel with the exact reciprocal (colour within half an
 *   8-bit step, texel coordinates within 1/500 texel of the reference in the tests).
 *   persp_step 0 is affine (colour too, even with state.perspective; the w-buffer then
 *   divides every 8 pixels). With state.wbuffer the stored depth is (w - near) / (far -
 *   near) * 65535 (fx_set_wbuffer_range), from runs that are also cut where 1/w changes
 *   by more than 1/32: within 24 units of 65535 in the tests.
 * - Blending reads the destination back in the target format: alpha
 *   round((s a + d (255 - a)) / 255) (a = 255 gives s, a = 0 gives d), additive
 *   min(255, s + d).
 * Lines (fx_raster_line): Bresenham from the pixel containing v0 (floor(x / 16),
 * floor(y / 16)) towards the pixel containing v1, stepping the minor axis when the error
 * reaches 1/2, drawing every pixel up to but NOT including the end pixel (a line inside one
 * pixel draws nothing); colour and depth linear along the major axis; depth test and
 * blending apply. Points (fx_raster_point): the pixels whose centres lie in the size x size
 * square centred on the vertex, in its colour and depth.
 */
#ifndef FIXEL_FX_RENDER_H
#define FIXEL_FX_RENDER_H

#include <stddef.h>
#include <stdint.h>

#include "fixel/fx_math.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The one status type of the API (the asset loader's codes are fx_asset.h's). */
typedef enum fx_status {
    FX_OK = 0,
    FX_ERR_ARG = -1,        /* a NULL pointer, a zero or negative size, a bad enum */
    FX_ERR_FORMAT = -2,     /* a format or state this build cannot draw (fixel/fx_config.h) */
    FX_ERR_ARENA_FULL = -3, /* bin arena too small for the frame (fell back, see above) */
    FX_ERR_RANGE = -4,      /* a value outside what the renderer can represent */
    FX_ERR_BUFFER = -5,     /* a caller buffer too small for the configuration */
    FX_ERR_TEX_SIZE = -40,  /* texture width or height not a power of two in 1..1024 */
    FX_ERR_TEX_FORMAT = -41, /* unknown texture format */
    FX_ERR_TEX_PALETTE = -42, /* I8 / I4 texture without a palette */
    FX_ERR_TEX_LEVELS = -43 /* MIP level count 0, too many, or a NULL level */
} fx_status;

/* A short English description of a status ("ok", "bad argument", ...), for messages. */
const char *fx_status_str(fx_status status);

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

/* Which span loop draws a state is chosen once per fx_set_state() (see fixel/fx_config.h
 * for the FX_CONFIG_* switches that leave loops out). */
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
    uint8_t persp_step;      /* pixels between perspective divides, for every perspective-
                                correct value (above): 0 affine, 1 exact, 2..16 (a power
                                of two; others round down); fx_state_default: 8 */
} fx_state;

/* A vertex after projection: what the rasteriser consumes. */
typedef struct fx_raster_vertex {
    int32_t x, y;            /* pixels * 16 (1/16-pixel grid), y down, origin top-left */
    uint32_t z;              /* depth in buffer units as Q16.16: 0 near .. 65535 << 16 far */
    uint8_t r, g, b, a;
    /* what only perspective, the w-buffer and textures read comes last: bin mode keeps
     * the first 16 bytes of a vertex for the other states, the whole vertex for these */
    fx32 w;                  /* clip-space w (> 0), used for perspective and the w-buffer */
    fx32 u, v;               /* texture coordinates, 1.0 == FX_ONE */
} fx_raster_vertex;

/* The context: the caller owns it (static or on the stack). Its fields, defined in
 * fixel/fx_context.h, are private: use the functions. */
typedef struct fx_context fx_context;

size_t fx_band_color_bytes(fx_format format, int width, int band_height);

fx_status fx_context_init(fx_context *ctx, const fx_target_config *config);
/* Copies the state (out-of-range values are clamped: see fx_state). FX_ERR_FORMAT when
 * this build has no loop for it (fixel/fx_config.h: FX_CONFIG_GENERIC=0); such a state
 * draws nothing. */
fx_status fx_set_state(fx_context *ctx, const fx_state *state);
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

/* What a flush callback may ask about the band it was handed (partial updates, see
 * docs/partial-updates.md): the rows the band's primitives drew into. Per primitive, not
 * per pixel: a triangle counts the rows whose pixel centres lie between its top and bottom
 * vertex (where it was set up in this band: not culled, not off the target's columns), a
 * line the rows from its first to its last pixel's, a point the rows of its square; each
 * clipped to the band. So the range holds every row written, and may hold rows where the
 * depth test, the alpha test or a thin sliver left the pixels as cleared. Both modes (the
 * picture loop and bin mode's replay) report the same rows. Rows outside [first, end) are
 * the clear colour, exactly as the band was cleared. */
typedef struct fx_band_rows {
    int band;             /* the band's index, 0 at the top */
    int y0, y1;           /* its rows [y0, y1) */
    int first, end;       /* rows drawn into, [first, end) inside [y0, y1); first == end: none */
    uint8_t clear_rgb[3]; /* the clear colour (fx_set_clear_color) now: the one the band was
                             cleared to unless the app changed it inside the frame's loop */
    uint8_t format;       /* fx_format of the band buffer */
} fx_band_rows;

/* Keeps the drawn rows from the next band on (off after fx_context_init: then the bench's
 * frames pay one test a primitive, and fx_frame_band_rows reports every row as drawn). */
void fx_frame_track_rows(fx_context *ctx, int on);
/* Fills *out for the band being drawn or flushed (call it from flush(): it stays valid
 * until the next band starts). FX_ERR_ARG when no frame is in progress (or a NULL).
 * Without fx_frame_track_rows: first = y0, end = y1 (nothing known, so all of it). */
fx_status fx_frame_band_rows(const fx_context *ctx, fx_band_rows *out);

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
