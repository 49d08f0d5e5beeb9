/*
 * fx_palette.h — palette-aware shading tables for indexed (I8) targets and textures:
 * colour maps (light level x index -> index), fog maps, blend tables (index x index ->
 * index), and the exact nearest-colour search they share.
 *
 * The host tools (host_tools/fixel/palette.py) build the same tables offline with the same
 * definitions: for one palette the bytes are identical. Everything below is integer
 * arithmetic; the definitions are exact, so any implementation can reproduce them.
 *
 * Palette: `count` (1..256) RGB triplets, palette[3*i + 0/1/2] = R, G, B of index i.
 *
 * Nearest colour: the palette index j (< count) with the smallest squared RGB distance
 *   (R - r_j)^2 + (G - g_j)^2 + (B - b_j)^2   (unweighted, as fx_palette_build_lut),
 * ties to the lowest index. Every table entry is "the nearest colour to a target", where
 * the target is an integer RGB triplet (0..255 each) defined per table below.
 * round(n / d) for n >= 0, d > 0 means floor((2n + d) / (2d)) (halves round up).
 *
 * Colour map (fx_colormap_build): rows (2..256) x 256 bytes, row-major.
 *   map[L*256 + i] = nearest( round(c_i * L / (rows-1)) per channel c_i of palette[i] )
 *   Row 0 is black (the nearest to 0,0,0), row rows-1 is the identity scale x1.0 (every
 *   entry the nearest to palette[i] itself, i.e. i unless the palette repeats a colour).
 *   Rows only darken: the scale L/(rows-1) is what the RGB path does when it modulates
 *   a texel by a vertex colour (texel * c / 255), so the two paths agree. A light level
 *   0..255 picks its row with fx_colormap_row().
 * Fog map (fx_fogmap_build): rows x 256 bytes, row F blends palette[i] towards fog_rgb:
 *   map[F*256 + i] = nearest( round((c_i * (rows-1-F) + fog_c * F) / (rows-1)) )
 *   Row 0 is the identity, row rows-1 is all fog colour. A fog amount 0..255 picks its
 *   row with fx_colormap_row() too.
 * Blend table (fx_blendtable_build): 256 x 256 bytes, src-major:
 *   table[src*256 + dst] = nearest( round((s * a + d * (255 - a)) / 255) per channel )
 *   with s, d the colours of src and dst and a = alpha_255 (0..255) the weight of src:
 *   exactly the rasteriser's FX_BLEND_ALPHA mix. 50 % is a = 128 (FX_BLEND_HALF).
 * Additive table (fx_blendtable_build_additive): table[src*256 + dst] =
 *   nearest( min(255, s + d) per channel ), the rasteriser's FX_BLEND_ADD.
 * Columns and rows for indices >= count hold 0.
 *
 * Cost: the builders keep an fx_palette_search (about 1 KB) on the stack, 1.7 KB at the
 * deepest on Cortex-M0+ (-fstack-usage); nothing else.
 * Measured with callgrind on x86-64 (-O2), 256-entry palettes, uniform random / RGB332:
 *   fx_colormap_build 32 rows   5.7M / 5.5M instructions  (8192 searches)
 *   fx_blendtable_build         54M  / 47M                (65536 searches)
 *   fx_palette_build_lut        ~3M                       (4096 searches)
 * i.e. a colour map is well under a second at start-up on a 48 MHz Cortex-M0+; blend
 * tables are better built offline by the host tools and kept in flash.
 */
#ifndef FIXEL_FX_PALETTE_H
#define FIXEL_FX_PALETTE_H

#include <stdint.h>

#include "fixel/fx_render.h" /* fx_status, fx_palette_build_lut */

#ifdef __cplusplus
extern "C" {
#endif

#define FX_BLEND_HALF 128 /* alpha_255 for a 50 % translucency table (128/255) */

/* The palette for the search: sorted by one channel (the one with the largest spread),
 * cut into slabs of FX_PALETTE_SLAB consecutive entries, each slab sorted by the next
 * channel. A query visits the slabs outwards from its own and, in each, the entries
 * outwards from its second channel, until the distance on those channels alone exceeds
 * the best found. */
#define FX_PALETTE_SLAB 64
typedef struct fx_palette_search {
    int count;            /* entries, 1..256 */
    int axis;             /* the sort channel a: 0 R, 1 G, 2 B */
    uint8_t key[256];     /* channel a of each entry (ascending slab by slab) */
    uint8_t c1[256];      /* channel (a + 1) % 3, ascending within each slab */
    uint8_t c2[256];      /* channel (a + 2) % 3 */
    uint8_t index[256];   /* the palette index of each entry */
    uint8_t slab_lo[256 / FX_PALETTE_SLAB], slab_hi[256 / FX_PALETTE_SLAB]; /* key range */
} fx_palette_search;

/* Prepares the search over the first count (clamped to 1..256) entries of palette. */
void fx_palette_search_init(fx_palette_search *s, const uint8_t *palette, int count);

/* The nearest palette index to (r, g, b), each 0..255 (definition above), exact. */
int fx_palette_nearest(const fx_palette_search *s, int r, int g, int b);

/* The table builders. palette: count (1..256) RGB triplets; out: the table size given
 * above. FX_OK, or FX_ERR_ARG (nothing written) for a NULL pointer, a count outside
 * 1..256, rows outside 2..256 or alpha_255 outside 0..255. */
fx_status fx_colormap_build(const uint8_t *palette, int count, int rows, uint8_t *out);
fx_status fx_fogmap_build(const uint8_t *palette, int count, int rows,
                          const uint8_t fog_rgb[3], uint8_t *out);
fx_status fx_blendtable_build(const uint8_t *palette, int count, int alpha_255, uint8_t *out);
fx_status fx_blendtable_build_additive(const uint8_t *palette, int count, uint8_t *out);

/* The colour-map (or fog-map) row for a level 0..255: round(level * (rows-1) / 255),
 * exact for rows 2..256, no divide: level 255 -> rows-1 (identity), 0 -> row 0. */
static inline int fx_colormap_row(unsigned level, unsigned rows)
{
    unsigned x = level * (rows - 1u) + 128u;
    return (int)((x + (x >> 8)) >> 8);
}

#ifdef __cplusplus
}
#endif

#endif
