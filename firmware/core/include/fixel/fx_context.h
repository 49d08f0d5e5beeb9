/*
 * fx_context.h — the definition of struct fx_context and the build-time switches of the
 * rasteriser. Included by fx_render.h; applications only need the size (declare an
 * fx_context as a static or on the stack) and must treat every field as private.
 *
 * The context holds no pointer to anything fixel allocates (fixel allocates nothing):
 * only the caller's buffers and callbacks, plus plain numbers. It has a fixed size.
 *
 * Build-time switches (define to 0 on the compiler command line to leave code out).
 * A state whose span loop was left out is drawn by the nearest loop that was kept
 * (blending and flat shading fall back to the plain Gouraud loop; depth compare
 * functions other than LEQUAL/LESS, and no depth test, fall back to LEQUAL with write;
 * other formats draw nothing without the generic path), so a minimal build still draws
 * every RGB565 primitive — only those states are approximated.
 *
 *   FX_CONFIG_SPAN_FLAT      specialised flat-shaded RGB565 loops (flat also works, slower,
 *                            through the Gouraud loop with zero gradients)       default 1
 *   FX_CONFIG_SPAN_BLEND     RGB565 loops with alpha and additive blending        default 1
 *   FX_CONFIG_SPAN_NODEPTH   RGB565 loops without a depth test                    default 1
 *                            (the Gouraud + LEQUAL little-endian loop is always built)
 *   FX_CONFIG_SPAN_LESS      RGB565 loops for FX_DEPTH_LESS                       default 1
 *   FX_CONFIG_RGB565_BE      big-endian RGB565 loops                              default 1
 *   FX_CONFIG_GENERIC        the generic path: every other format, every depth
 *                            function, depth write off, dithering                 default 1
 *   FX_CONFIG_PERSPECTIVE    perspective-correct colour and the w-buffer          default 1
 *   FX_CONFIG_BIN            bin mode (without it, a bin arena is ignored and the
 *                            picture loop is used)                               default 1
 *   FX_CONFIG_LINES          fx_raster_line / fx_raster_point (without: no-ops)   default 1
 *   FX_CONFIG_PERSP_STEP     pixels between perspective divides (power of two)    default 8
 */
#ifndef FIXEL_FX_CONTEXT_H
#define FIXEL_FX_CONTEXT_H

#include <stddef.h>
#include <stdint.h>

#include "fixel/fx_render.h"

#ifndef FX_CONFIG_SPAN_FLAT
#define FX_CONFIG_SPAN_FLAT 1
#endif
#ifndef FX_CONFIG_SPAN_BLEND
#define FX_CONFIG_SPAN_BLEND 1
#endif
#ifndef FX_CONFIG_SPAN_NODEPTH
#define FX_CONFIG_SPAN_NODEPTH 1
#endif
#ifndef FX_CONFIG_SPAN_LESS
#define FX_CONFIG_SPAN_LESS 1
#endif
#ifndef FX_CONFIG_RGB565_BE
#define FX_CONFIG_RGB565_BE 1
#endif
#ifndef FX_CONFIG_GENERIC
#define FX_CONFIG_GENERIC 1
#endif
#ifndef FX_CONFIG_PERSPECTIVE
#define FX_CONFIG_PERSPECTIVE 1
#endif
#ifndef FX_CONFIG_BIN
#define FX_CONFIG_BIN 1
#endif
#ifndef FX_CONFIG_LINES
#define FX_CONFIG_LINES 1
#endif
#ifndef FX_CONFIG_PERSP_STEP
#define FX_CONFIG_PERSP_STEP 8
#endif

#ifdef __cplusplus
extern "C" {
#endif

/* The guard band: vertex x and y (in 1/16 px) must satisfy -2^17 <= x, y < 2^17, which
 * includes |x|, |y| <= FX_GUARD_SUB (8191.94 px). Primitives with a vertex outside are
 * rejected whole (counted in fx_context_rejected()); clipping them is the vertex stage's
 * job. Inside it every set-up product stays below 2^40. Targets are at most FX_GUARD_PX
 * pixels wide and high. */
#define FX_GUARD_PX 8191
#define FX_GUARD_HALF 131072u /* 2^17 */
#define FX_GUARD_SUB 131071   /* 2^17 - 1: the largest |x| accepted either way */

/* The bin arena must be aligned to this many bytes. */
#define FX_BIN_ALIGN 4

struct fx_context {
    /* target, from fx_target_config */
    int width, height, band_height;
    int format;                 /* fx_format */
    int bytes_pp;               /* bytes per pixel; 0 for MONO1 */
    int stride;                 /* bytes per band row (MONO1: per 8-row page) */
    void *color[2];
    uint16_t *depth;
    const uint8_t *palette;
    const uint8_t *palette_lut;
    fx_flush_fn flush;
    fx_wait_fn wait;
    void *user;
    uint8_t *arena;
    size_t arena_bytes, arena_used;
    /* draw state and what is derived from it once per state change */
    fx_state state;
    uint8_t span_index;         /* which specialised span loop the state selects */
    uint8_t span_depth;         /* 1: that loop reads and writes the depth buffer */
    uint8_t depth_mask;         /* pass bits: 1 less, 2 equal, 4 greater */
    uint8_t clear_rgb[3];
    uint16_t clear_depth;
    fx32 wnear, wfar;
    int64_t wscale;             /* 65535 << 32 / (far - near), for the w-buffer */
    /* the frame in progress */
    int mode;                   /* FX_MODE_* in fx_raster_internal.h */
    int band;                   /* index of the current band */
    int band_y0, band_y1;       /* rows of the current band, [y0, y1) */
    int cur_buf;                /* which colour buffer the current band uses */
    uint8_t pending[2];         /* buffer k was flushed and not yet waited for */
    uint8_t arena_full;
    uint8_t bin_state_dirty;    /* the state changed since the last bin state record */
    fx_status status;
    uint32_t rejected;          /* primitives rejected outside the guard band (cumulative) */
    /* texturing (fixel/fx_texture.h, fx_bind_texture / fx_bind_colormap) */
    const struct fx_texture *tex;
    const struct fx_sampler *sampler;
    const uint8_t *colormap;    /* I8 targets: rows x 256 */
    const uint8_t *blend_table; /* I8 targets: 256 x 256 */
    int colormap_rows;
    const struct fx_texture *bin_tex; /* bin mode: the binding the last record holds */
};

/* Number of primitives rejected so far because a vertex was outside the guard band. */
uint32_t fx_context_rejected(const fx_context *ctx);
/* Bytes of the bin arena the current (or last) frame used. */
size_t fx_context_arena_used(const fx_context *ctx);

#ifdef __cplusplus
}
#endif

#endif
