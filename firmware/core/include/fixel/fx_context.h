/*
 * fx_context.h — the definition of struct fx_context. Included by fx_render.h; applications only need the size (declare an
 * fx_context as a static or on the stack) and must treat every field as private.
 *
 * The context holds no pointer to anything fixel allocates (fixel allocates nothing):
 * only the caller's buffers and callbacks, plus plain numbers. It has a fixed size.
 *
 * The build-time switches are in fixel/fx_config.h.
 */
#ifndef FIXEL_FX_CONTEXT_H
#define FIXEL_FX_CONTEXT_H

#include <stddef.h>
#include <stdint.h>

#include "fixel/fx_config.h"
#include "fixel/fx_render.h"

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

struct fx_span; /* the span state (internal) */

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
    size_t arena_bytes;
    size_t arena_used, arena_pool; /* bin mode: end of the records, start of the vertex pool */
    uint16_t bin_bands, bin_max_active;       /* bin mode (frame/fx_bin.c) */
    uint16_t bin_first_state, bin_last_state;
    uint32_t bin_band_m;                      /* bin mode: 2^31 / band_height, rounded up */
    /* draw state and what is derived from it once per state or binding change */
    fx_state state;
    uint32_t key;               /* the state as span-key bits (span/fx_span.h) */
    void (*loop)(struct fx_span *);       /* the span loop that draws it */
    void (*point_loop)(struct fx_span *); /* the same state untextured: points */
    int persp_shift;            /* log2 of the pixels between perspective divides */
    uint8_t clear_rgb[3];
    uint8_t track_rows;         /* fx_frame_track_rows: keep touch_first / touch_end */
    uint16_t clear_depth;
    uint32_t clear_word;        /* clear_rgb packed in the target's format (at frame start and
                                   fx_set_clear_color: not once a band) */
    fx32 wnear;                 /* w-buffer: depth = (w - wnear) / wrange of 65535 */
    uint32_t wrange;
    uint32_t wscale;            /* 65535 2^(15 + wscale_shift) / wrange, normalised */
    int wscale_shift;
    /* the frame in progress */
    int mode;                   /* FX_MODE_* (frame/fx_frame_internal.h) */
    int band;                   /* index of the current band */
    int band_y0, band_y1;       /* rows of the current band, [y0, y1) */
    int cur_buf;                /* which colour buffer the current band uses */
    uint16_t touch_first, touch_end; /* rows of the current band primitives drew into:
                                        [first, end), clipped at fx_frame_band_rows() */
    uint8_t pending[2];         /* buffer k was flushed and not yet waited for */
    uint8_t arena_full;
    uint8_t bin_state_dirty;    /* the state changed since the last bin state record */
    uint8_t bin_fast;           /* recording, the state narrow and recorded, the arena not
                                   full: a triangle goes straight to its record (fx_bin.c) */
    fx_status status;
    uint32_t rejected;          /* primitives rejected outside the guard band (cumulative) */
    /* texturing (fixel/fx_texture.h, fx_bind_texture / fx_bind_colormap) */
    const struct fx_texture *tex;
    const struct fx_sampler *sampler;
    const uint8_t *colormap;    /* I8 targets: rows x 256 */
    const uint8_t *blend_table; /* I8 targets: 256 x 256 */
    int colormap_rows;
};

/* Number of primitives rejected so far because a vertex was outside the guard band. */
uint32_t fx_context_rejected(const fx_context *ctx);
/* Bytes of the bin arena the current (or last) frame used. */
size_t fx_context_arena_used(const fx_context *ctx);

#ifdef __cplusplus
}
#endif

#endif
