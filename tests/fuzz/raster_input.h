/*
 * raster_input.h — the byte layout of a fuzz_raster input (tests/fuzz/fuzz_raster.c decodes
 * it, tests/fuzz/raster_seeds.c writes seeds in it). Every byte string is a valid input:
 * each field is read in the order below, any value maps into the documented range of the
 * API it feeds (fixel/fx_render.h, fx_pipeline.h, fx_texture.h), and a read past the end of
 * the input gives 0.
 *
 * Reads: u8, u16 and u32 little-endian. "x % n" below means the read value modulo n.
 *
 * Header
 *   u8   target format % FX_FMT_COUNT
 *   u8   size: < 224: u8 W = 1 + x % 96, u8 H = 1 + x % 96;
 *              else  u16 W = 1 + x % 8191, u16 H = 1 + x % min(8191, RF_PIXELS / W)
 *        (MONO1: H >= 8, so that a band height that is a multiple of 8 exists)
 *   u8   band height of the banded runs: 1 + x % H (MONO1: a multiple of 8, >= 8)
 *   u8   flags: RF_F_PINGPONG, RF_F_DEPTH, RF_F_TEX_BOUND, RF_F_CMAP_BOUND, RF_F_LUT_BUILT
 *   u8   arena % 4: 0 -> 0 bytes (non-NULL), 1 -> u8 bytes, 2 -> u16 bytes, 3 -> ample
 *   u8 x 3 clear colour, u16 clear depth
 *   u8   w-buffer range: odd -> u32 near = x % 2^31, u32 far = near + 1 + x % (2^31-1-near)
 *   u32  palette seed, u32 data seed (texels, LUT, colour map, blend table: a PRNG)
 *   state (below): the state at the start of every pass
 *   u8   texture: x % 8 == 0 -> none; else
 *        u8 format 1 + x % 6, u8 log2 w x % 11, u8 log2 h x % 11 (w * h <= RF_TEXELS),
 *        u8 levels x % 4: 0 one, 1 full chain, 2 full chain by fx_texture_build_mips
 *           (indexed formats: as 1), 3: u8 count 1 + x % max;
 *        u8 pattern x % 4 (noise, coordinate code, checker, constant), u8 palette_alpha & 1,
 *        u8 wrap_u % 3, u8 wrap_v % 3, u8 filter % 5, u8 reference & 1
 *   u8   colour map rows (two colour maps of that many rows): < 255 -> 2 + x;
 *        255 -> u8: {0, 1, 257, -1}[x % 4] (rejected); u8 blend table & 1
 *   vertex arrays: u8 count 1 + x % RF_MAX_VERTS, u8 attrs (RF_A_*), positions (pos value
 *        x 3 per vertex), colours (u8 x 4) if RF_A_COLOR, uvs (uv value x 2) if RF_A_UV,
 *        normals (u32 x 3) if RF_A_NORMAL, u8 index count x % (RF_MAX_INDICES + 1) and
 *        per index u8 (255 -> count, out of range; else x % count) if RF_A_INDICES;
 *        u8 vertex cache slots x % 72 (0: no cache)
 *   matrices (the RF_OP_MATRICES body): the pipeline's MVP at the start of every pass
 * Then ops until the input ends (at most RF_MAX_OPS): u8 op % RF_OP_COUNT, then its body.
 *
 * state: 13 u8: depth_test & 1, depth_func % 8, depth_write & 1, wbuffer & 1, blend % 3,
 *   cull % 3, shade % 2, dither & 1, perspective & 1, texenv % 3, alpha_test & 1,
 *   alpha_ref, persp_step {0, 1, 2, 4, 8, 16}[x % 6]
 * raster vertex: coord x, coord y, z, w, u8 r g b a, uv u, uv v
 *   coord: u8 sel % 8: 0 u32 raw (may be outside the guard band: rejected whole);
 *          1 u8 special (guard-band limits, frame edges, just outside); 2 u32: anywhere in
 *          the guard band; 3..7 u32: near the frame (16 px margin)
 *   z: u8 sel % 4: 0 u8 special; else u32 x % (0xFFFF0000 + 1)
 *   w (> 0): u8 sel % 4: 0 u8 special (1 .. INT32_MAX); 1 u32 1 + x % INT32_MAX;
 *          else u16 FX_ONE/4 + 32 x
 *   uv: u8 sel % 4: 0 u32 raw; 1 u8 special; else u16 (int16) x * 16. A clamp axis of the
 *          texture keeps |u| * size < 2^15 texels (fx_texture.h); repeat and mirror take
 *          any value (see RF_UV_LIMIT in fuzz_raster.c).
 * pos value: u8 sel % 4: 0 u32 raw; 1 u8 special; else u16 (int16) x * 8 (+-4.0)
 * clip vertex: pos x, pos y, pos z, clip w, u8 r g b a, uv u, uv v
 *   clip w: u8 sel % 4: 0 u32 raw; 1 u8 special; else u16 FX_ONE/8 + 16 x
 * Op bodies:
 *   RF_OP_STATE       state
 *   RF_OP_BIND_TEX    u8 & 1 (bind the texture with its sampler / unbind)
 *   RF_OP_BIND_CMAP   u8 % 5 (unbind / colour map 1 / 1 + blend table / 2 / 2 + blend table)
 *   RF_OP_TRI, _LINE  3 / 2 raster vertices
 *   RF_OP_POINT       raster vertex, u8 size (int8; 127 -> 300, 126 -> INT_MAX, -128 -> INT_MIN)
 *   RF_OP_DRAW        u8 kind % 6 (triangles, strip, fan, lines, line strip, points),
 *                     u8 indexed & 1, u8 count, u8 point size (int8)
 *   RF_OP_CLIP_TRI, _LINE, _POINT  3 / 2 / 1 clip vertices (point: + u8 size, int8)
 *   RF_OP_MATRICES    u8 mode % 5: 0 identity; 1 perspective: u16 fovy, u16 aspect,
 *                     u16 near, u32 far, u16 tx, u16 ty, u16 tz, u16 angle, axis (3 pos);
 *                     2 MVP of 16 u32 (any fx32); 3 MVP of 16 u16 ((int16) x * 4);
 *                     4 ortho of 6 pos values
 *   RF_OP_VIEWPORT    u8 sel % 3: 0 full frame; 1 u16 x, y (int16), u16 w, h % 4200;
 *                     2 u16 x 4: a sub-rectangle of the frame
 *   RF_OP_DEPTH_RANGE u32 near, far, each % (FX_ONE + 2) (FX_ONE + 1: rejected)
 *   RF_OP_COLOR       u8 x 4
 */
#ifndef FIXEL_TESTS_RASTER_INPUT_H
#define FIXEL_TESTS_RASTER_INPUT_H

enum {
    RF_OP_STATE = 0,
    RF_OP_BIND_TEX,
    RF_OP_BIND_CMAP,
    RF_OP_TRI,
    RF_OP_LINE,
    RF_OP_POINT,
    RF_OP_DRAW,
    RF_OP_CLIP_TRI,
    RF_OP_CLIP_LINE,
    RF_OP_CLIP_POINT,
    RF_OP_MATRICES,
    RF_OP_VIEWPORT,
    RF_OP_DEPTH_RANGE,
    RF_OP_COLOR,
    RF_OP_COUNT
};

enum { RF_F_PINGPONG = 1, RF_F_DEPTH = 2, RF_F_TEX_BOUND = 4, RF_F_CMAP_BOUND = 8, RF_F_LUT_BUILT = 16 };
enum { RF_A_COLOR = 1, RF_A_UV = 2, RF_A_NORMAL = 4, RF_A_INDICES = 8 };

#define RF_PIXELS 49152     /* frame budget of the large sizes (pixels) */
#define RF_TEXELS (1 << 18) /* level-0 texel budget (w * h) */
#define RF_MAX_VERTS 48
#define RF_MAX_INDICES 96
#define RF_MAX_OPS 40

#endif
