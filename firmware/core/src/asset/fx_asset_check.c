/*
 * fx_asset_check.c — validation of every record of an .fxa asset (spec section 2 and the
 * order of 1.5 step 5), after fx_asset.c has checked the header, CRC and section table.
 *
 * Sections are checked so that each check only relies on sections checked before it:
 * strings, palettes, textures, colour maps, blend tables, materials, morph targets,
 * primitives, meshes, cameras, skins, nodes, samplers, animations. Once this passes, every
 * pointer and count a view hands out is safe to use without further checks.
 *
 * Cost: one pass over every index, joint, weight, indexed texel, colour-map and blend-table
 * byte and key time, plus a few loads per record. No recursion, no allocation.
 */
#include "fx_asset_internal.h"
#include "fx_asset_layout.h"

#define TRY(expr)                                                                          \
    do {                                                                                   \
        fx_asset_status try_st_ = (expr);                                                  \
        if (try_st_ != FX_ASSET_OK)                                                        \
            return try_st_;                                                                \
    } while (0)

#define NONE16 FX_ASSET_NONE16
#define NONE32 FX_ASSET_NONE32

static uint32_t count_of(const fx_asset *a, fx_asset_kind k) { return a->section[k].count; }

/* A u16 reference: NONE or below the number of records of kind k. */
static int ref_ok(const fx_asset *a, fx_asset_kind k, uint32_t ref)
{
    return ref == NONE16 || ref < count_of(a, k);
}

/* An array of `bytes` bytes at offset off of a blob: inside it and 4-aligned. */
static fx_asset_status blob_array(const fx_asset *a, fx_asset_kind blob, uint32_t off,
                                  uint64_t bytes)
{
    uint32_t size = a->section[blob].count;
    if (a->section[blob].data == NULL || off > size || bytes > (uint64_t)(size - off))
        return FX_ASSET_ERR_BOUNDS;
    if (off & 3u)
        return FX_ASSET_ERR_ALIGN;
    return FX_ASSET_OK;
}

static fx_asset_status check_name(const fx_asset *a, const uint8_t *r, uint32_t field)
{
    uint32_t off = fxa_u32(r, field);
    if (off != NONE32 && off >= count_of(a, FX_ASSET_STRINGS))
        return FX_ASSET_ERR_STRING;
    return FX_ASSET_OK;
}

/* Every byte of d[0..n) below limit (palette indices). */
static fx_asset_status bytes_below(const uint8_t *d, uint32_t n, uint32_t limit)
{
    uint32_t i;
    if (limit >= 256u)
        return FX_ASSET_OK;
    for (i = 0; i < n; i++)
        if (d[i] >= limit)
            return FX_ASSET_ERR_PALETTE;
    return FX_ASSET_OK;
}

static uint32_t palette_size(const fx_asset *a, uint32_t palette)
{
    return fxa_u16(fxa_record(a, FX_ASSET_PALETTES, palette), FXA_PALT_COUNT);
}

static fx_asset_status check_strings(const fx_asset *a)
{
    const fx_asset_section *s = &a->section[FX_ASSET_STRINGS];
    if (s->count > 0 && s->data[s->count - 1u] != 0)
        return FX_ASSET_ERR_STRING;
    return FX_ASSET_OK;
}

static fx_asset_status check_palettes(const fx_asset *a)
{
    uint32_t i;
    for (i = 0; i < count_of(a, FX_ASSET_PALETTES); i++) {
        const uint8_t *r = fxa_record(a, FX_ASSET_PALETTES, i);
        uint32_t n = fxa_u16(r, FXA_PALT_COUNT);
        TRY(check_name(a, r, FXA_PALT_NAME));
        if (n < 1u || n > 256u)
            return FX_ASSET_ERR_PALETTE;
        TRY(blob_array(a, FX_ASSET_IMAGE_DATA, fxa_u32(r, FXA_PALT_ENTRIES), 3u * n));
    }
    return FX_ASSET_OK;
}

/* Bytes of one level (spec 2.6): rows of w texels, I4 rows of ceil(w / 2) bytes. */
static uint32_t level_bytes(uint32_t format, uint32_t w, uint32_t h)
{
    switch (format) {
    case FX_ASSET_TEX_RGB565:
    case FX_ASSET_TEX_ARGB1555:
    case FX_ASSET_TEX_ARGB4444:
        return 2u * w * h;
    case FX_ASSET_TEX_I4:
        return ((w + 1u) >> 1) * h;
    default:
        return w * h;
    }
}

/* Every I4 texel of a w x h level below limit (the pad nibble of an odd row is not a texel). */
static fx_asset_status nibbles_below(const uint8_t *d, uint32_t w, uint32_t h, uint32_t limit)
{
    uint32_t row_bytes = (w + 1u) >> 1, x, y;
    if (limit >= 16u)
        return FX_ASSET_OK;
    for (y = 0; y < h; y++, d += row_bytes)
        for (x = 0; x < w; x++)
            if (((d[x >> 1] >> ((x & 1u) * 4u)) & 0xFu) >= limit)
                return FX_ASSET_ERR_PALETTE;
    return FX_ASSET_OK;
}

static fx_asset_status check_texture(const fx_asset *a, const uint8_t *r)
{
    uint32_t format = fxa_u8(r, FXA_TEXR_FORMAT), lw = fxa_u8(r, FXA_TEXR_LOG2_WIDTH);
    uint32_t lh = fxa_u8(r, FXA_TEXR_LOG2_HEIGHT), levels = fxa_u8(r, FXA_TEXR_LEVEL_COUNT);
    uint32_t palette = fxa_u16(r, FXA_TEXR_PALETTE), limit = 256u, l;
    int indexed = format == FX_ASSET_TEX_I8 || format == FX_ASSET_TEX_I4;

    TRY(check_name(a, r, FXA_TEXR_NAME));
    if (format < FX_ASSET_TEX_RGB565 || format > FX_ASSET_TEX_I4 ||
        lw > FX_ASSET_TEX_MAX_LOG2 || lh > FX_ASSET_TEX_MAX_LOG2 || levels < 1u ||
        levels > 1u + (lw > lh ? lw : lh))
        return FX_ASSET_ERR_TEXTURE;
    if (indexed) {
        if (palette == NONE16)
            return FX_ASSET_ERR_TEXTURE;
        if (palette >= count_of(a, FX_ASSET_PALETTES))
            return FX_ASSET_ERR_REF;
        limit = palette_size(a, palette);
    } else if (palette != NONE16) {
        return FX_ASSET_ERR_TEXTURE;
    }
    for (l = 0; l < FX_ASSET_TEX_MAX_LEVELS; l++) {
        uint32_t off = fxa_u32(r, FXA_TEXR_LEVELS + 4u * l);
        uint32_t w = (1u << lw) >> l, h = (1u << lh) >> l;
        const uint8_t *d;
        if (l >= levels) {
            if (off != NONE32)
                return FX_ASSET_ERR_TEXTURE;
            continue;
        }
        if (off == NONE32)
            return FX_ASSET_ERR_TEXTURE;
        w = w ? w : 1u;
        h = h ? h : 1u;
        TRY(blob_array(a, FX_ASSET_IMAGE_DATA, off, level_bytes(format, w, h)));
        d = a->section[FX_ASSET_IMAGE_DATA].data + off;
        if (format == FX_ASSET_TEX_I8)
            TRY(bytes_below(d, w * h, limit));
        else if (format == FX_ASSET_TEX_I4)
            TRY(nibbles_below(d, w, h, limit));
    }
    return FX_ASSET_OK;
}

static fx_asset_status check_textures(const fx_asset *a)
{
    uint32_t i;
    for (i = 0; i < count_of(a, FX_ASSET_TEXTURES); i++)
        TRY(check_texture(a, fxa_record(a, FX_ASSET_TEXTURES, i)));
    return FX_ASSET_OK;
}

/* A palette-indexed table of n bytes: palette reference, bytes in IMGD, entries in range. */
static fx_asset_status check_table(const fx_asset *a, uint32_t palette, uint32_t off,
                                   uint32_t n)
{
    if (palette >= count_of(a, FX_ASSET_PALETTES))
        return FX_ASSET_ERR_REF;
    TRY(blob_array(a, FX_ASSET_IMAGE_DATA, off, n));
    return bytes_below(a->section[FX_ASSET_IMAGE_DATA].data + off, n, palette_size(a, palette));
}

static fx_asset_status check_colormaps(const fx_asset *a)
{
    uint32_t i;
    for (i = 0; i < count_of(a, FX_ASSET_COLORMAPS); i++) {
        const uint8_t *r = fxa_record(a, FX_ASSET_COLORMAPS, i);
        uint32_t rows = fxa_u16(r, FXA_CMAP_ROWS), palette = fxa_u16(r, FXA_CMAP_PALETTE);
        TRY(check_name(a, r, FXA_CMAP_NAME));
        if (palette >= count_of(a, FX_ASSET_PALETTES))
            return FX_ASSET_ERR_REF;
        if (rows < 2u || rows > 256u)
            return FX_ASSET_ERR_PALETTE;
        if (fxa_u8(r, FXA_CMAP_KIND) > FX_ASSET_CMAP_FOG)
            return FX_ASSET_ERR_VALUE;
        TRY(check_table(a, palette, fxa_u32(r, FXA_CMAP_DATA), rows * 256u));
    }
    return FX_ASSET_OK;
}

static fx_asset_status check_blend_tables(const fx_asset *a)
{
    uint32_t i;
    for (i = 0; i < count_of(a, FX_ASSET_BLEND_TABLES); i++) {
        const uint8_t *r = fxa_record(a, FX_ASSET_BLEND_TABLES, i);
        uint32_t palette = fxa_u16(r, FXA_BLND_PALETTE);
        TRY(check_name(a, r, FXA_BLND_NAME));
        if (palette >= count_of(a, FX_ASSET_PALETTES))
            return FX_ASSET_ERR_REF;
        if (fxa_u8(r, FXA_BLND_KIND) > FX_ASSET_BLEND_ADDITIVE)
            return FX_ASSET_ERR_VALUE;
        TRY(check_table(a, palette, fxa_u32(r, FXA_BLND_DATA), 65536u));
    }
    return FX_ASSET_OK;
}

/* A texture slot of a material (spec 2.5). */
static fx_asset_status check_slot(const fx_asset *a, const uint8_t *s)
{
    uint32_t wrap = fxa_u8(s, FXA_SLOT_WRAP);
    if (!ref_ok(a, FX_ASSET_TEXTURES, fxa_u16(s, FXA_SLOT_TEXTURE)))
        return FX_ASSET_ERR_REF;
    if (fxa_u8(s, FXA_SLOT_TEXCOORD) != 0 || (wrap & 0xF0u) || (wrap & 3u) > FX_ASSET_WRAP_MIRROR ||
        ((wrap >> 2) & 3u) > FX_ASSET_WRAP_MIRROR ||
        fxa_u8(s, FXA_SLOT_MAG_FILTER) > FX_ASSET_FILTER_LINEAR ||
        fxa_u8(s, FXA_SLOT_MIN_FILTER) > FX_ASSET_FILTER_LINEAR_MIPMAP_LINEAR)
        return FX_ASSET_ERR_VALUE;
    return FX_ASSET_OK;
}

/* The 1.1 fields of a material (spec 2.5): the two new slots; UV1 and transform bits only for
 * slots 0..4 that have a texture; a slot without the transform bit holds the identity. */
static fx_asset_status check_material_1_1(const fx_asset *a, const uint8_t *r)
{
    uint32_t uv1 = fxa_u8(r, FXA_MATL_UV1_SLOTS), xf = fxa_u8(r, FXA_MATL_TRANSFORM_SLOTS), k;
    TRY(check_slot(a, r + fxa_matl_slot(3)));
    TRY(check_slot(a, r + fxa_matl_slot(4)));
    if ((uv1 | xf) & ~((1u << FXA_MATL_SLOTS) - 1u))
        return FX_ASSET_ERR_VALUE;
    for (k = 0; k < FXA_MATL_SLOTS; k++) {
        const uint8_t *t = r + fxa_matl_transform(k);
        if ((((uv1 | xf) >> k) & 1u) && fxa_u16(r, fxa_matl_slot(k)) == NONE16)
            return FX_ASSET_ERR_VALUE;
        if (!((xf >> k) & 1u) && (fxa_u32(t, 0) != 0 || fxa_u32(t, 4) != 0 || fxa_u32(t, 8) != 0 ||
                                  fxa_u32(t, 12) != 65536u || fxa_u32(t, 16) != 65536u))
            return FX_ASSET_ERR_VALUE;
    }
    return FX_ASSET_OK;
}

static fx_asset_status check_materials(const fx_asset *a)
{
    uint32_t i;
    for (i = 0; i < count_of(a, FX_ASSET_MATERIALS); i++) {
        const uint8_t *r = fxa_record(a, FX_ASSET_MATERIALS, i);
        TRY(check_name(a, r, FXA_MATL_NAME));
        TRY(check_slot(a, r + FXA_MATL_BASE_TEXTURE));
        TRY(check_slot(a, r + FXA_MATL_EMISSIVE_TEXTURE));
        TRY(check_slot(a, r + FXA_MATL_NORMAL_TEXTURE));
        if (a->section[FX_ASSET_MATERIALS].stride >= FXA_MATL_SIZE_1_1)
            TRY(check_material_1_1(a, r));
        if (fxa_u8(r, FXA_MATL_ALPHA_MODE) > FX_ASSET_ALPHA_BLEND ||
            (fxa_u8(r, FXA_MATL_FLAGS) &
             ~(uint32_t)(FX_ASSET_MATERIAL_DOUBLE_SIDED | FX_ASSET_MATERIAL_UNLIT)))
            return FX_ASSET_ERR_VALUE;
        if (!ref_ok(a, FX_ASSET_COLORMAPS, fxa_u16(r, FXA_MATL_COLORMAP)) ||
            !ref_ok(a, FX_ASSET_BLEND_TABLES, fxa_u16(r, FXA_MATL_BLEND_TABLE)))
            return FX_ASSET_ERR_REF;
    }
    return FX_ASSET_OK;
}

/* A quantisation scale: 1..65536 fx32 units per step. */
static int scale_ok(int32_t s) { return s >= 1 && s <= 65536; }

/* offset + q * scale stays in int32 for every int16 q, -32768..32767 (spec 2.2). */
static int decode_fits(int32_t offset, int32_t scale)
{
    return (int64_t)offset - (int64_t)scale * 32768 >= INT32_MIN &&
           (int64_t)offset + (int64_t)scale * 32767 <= INT32_MAX;
}

static fx_asset_status check_morph_targets(const fx_asset *a)
{
    uint32_t i, k;
    for (i = 0; i < count_of(a, FX_ASSET_MORPH_TARGETS); i++) {
        const uint8_t *r = fxa_record(a, FX_ASSET_MORPH_TARGETS, i);
        TRY(check_name(a, r, FXA_MRPH_NAME));
        if (fxa_u32(r, FXA_MRPH_POSITIONS) != NONE32)
            TRY(blob_array(a, FX_ASSET_VERTEX_DATA, fxa_u32(r, FXA_MRPH_POSITIONS), 0u));
        if (fxa_u32(r, FXA_MRPH_NORMALS) != NONE32)
            TRY(blob_array(a, FX_ASSET_VERTEX_DATA, fxa_u32(r, FXA_MRPH_NORMALS), 0u));
        for (k = 0; k < FXA_MRPH_DELTA_SCALE_LEN; k++)
            if (!scale_ok(fxa_i32(r, FXA_MRPH_DELTA_SCALE + 4u * k)))
                return FX_ASSET_ERR_VALUE;
    }
    return FX_ASSET_OK;
}

/* Index / vertex count rules per mode (spec 2.3). */
static int count_ok(uint32_t mode, uint32_t n)
{
    switch (mode) {
    case FX_ASSET_MODE_POINTS: return n >= 1u;
    case FX_ASSET_MODE_LINES: return n >= 2u && n % 2u == 0;
    case FX_ASSET_MODE_LINE_LOOP:
    case FX_ASSET_MODE_LINE_STRIP: return n >= 2u;
    case FX_ASSET_MODE_TRIANGLES: return n >= 3u && n % 3u == 0;
    default: return n >= 3u; /* strips and fans */
    }
}

/* The attribute set: POSITION, known bits, one normal encoding, joints with weights. */
static int attributes_ok(uint32_t attr)
{
    uint32_t known = FX_ASSET_ATTR_POSITION | FX_ASSET_ATTR_NORMAL | FX_ASSET_ATTR_NORMAL_OCT |
                     FX_ASSET_ATTR_UV0 | FX_ASSET_ATTR_COLOR0 | FX_ASSET_ATTR_JOINTS0 |
                     FX_ASSET_ATTR_WEIGHTS0;
    int joints = (attr & FX_ASSET_ATTR_JOINTS0) != 0, weights = (attr & FX_ASSET_ATTR_WEIGHTS0) != 0;
    return (attr & FX_ASSET_ATTR_POSITION) && !(attr & ~known) &&
           (attr & (FX_ASSET_ATTR_NORMAL | FX_ASSET_ATTR_NORMAL_OCT)) !=
               (FX_ASSET_ATTR_NORMAL | FX_ASSET_ATTR_NORMAL_OCT) &&
           joints == weights;
}

/* The vertex streams: present exactly when flagged, inside VTXD. */
static fx_asset_status check_streams(const fx_asset *a, const uint8_t *r, uint32_t attr,
                                     uint32_t vc)
{
    static const struct { uint16_t bits; uint8_t field, bytes; } streams[] = {
        {FX_ASSET_ATTR_POSITION, FXA_PRIM_POSITIONS, 6},
        {FX_ASSET_ATTR_NORMAL, FXA_PRIM_NORMALS, 4},
        {FX_ASSET_ATTR_NORMAL_OCT, FXA_PRIM_NORMALS, 2},
        {FX_ASSET_ATTR_UV0, FXA_PRIM_UV0, 4},
        {FX_ASSET_ATTR_COLOR0, FXA_PRIM_COLORS0, 4},
        {FX_ASSET_ATTR_JOINTS0, FXA_PRIM_JOINTS0, 4},
        {FX_ASSET_ATTR_WEIGHTS0, FXA_PRIM_WEIGHTS0, 4},
    };
    uint32_t s, normal_bits = FX_ASSET_ATTR_NORMAL | FX_ASSET_ATTR_NORMAL_OCT;
    for (s = 0; s < sizeof streams / sizeof streams[0]; s++) {
        uint32_t off = fxa_u32(r, streams[s].field);
        int has = (attr & streams[s].bits) != 0;
        if (streams[s].bits & normal_bits) {
            if (!(attr & normal_bits)) {
                if (off != NONE32)
                    return FX_ASSET_ERR_PRIMITIVE;
                continue;
            }
            if (!has)
                continue; /* the other encoding's entry checks this field */
        }
        if (has != (off != NONE32))
            return FX_ASSET_ERR_PRIMITIVE;
        if (has)
            TRY(blob_array(a, FX_ASSET_VERTEX_DATA, off, (uint64_t)vc * streams[s].bytes));
    }
    return FX_ASSET_OK;
}

static fx_asset_status check_index_values(const uint8_t *d, uint32_t size, uint32_t n,
                                          uint32_t vc)
{
    uint32_t k;
    for (k = 0; k < n; k++) {
        uint32_t v = size == 2u ? fxa_u16(d, 2u * k) : fxa_u32(d, 4u * k);
        if (v >= vc)
            return FX_ASSET_ERR_INDEX;
    }
    return FX_ASSET_OK;
}

static fx_asset_status check_weights(const uint8_t *w, uint32_t vc)
{
    uint32_t v;
    for (v = 0; v < vc; v++, w += 4)
        if ((uint32_t)w[0] + w[1] + w[2] + w[3] != 255u)
            return FX_ASSET_ERR_WEIGHT;
    return FX_ASSET_OK;
}

/* The morph targets of one primitive hold deltas for all its vertices. */
static fx_asset_status check_prim_targets(const fx_asset *a, const uint8_t *r, uint32_t vc)
{
    uint32_t first = fxa_u16(r, FXA_PRIM_FIRST_TARGET), n = fxa_u16(r, FXA_PRIM_TARGET_COUNT), t;
    if (n == 0)
        return FX_ASSET_OK;
    if (first + n > count_of(a, FX_ASSET_MORPH_TARGETS))
        return FX_ASSET_ERR_REF;
    for (t = first; t < first + n; t++) {
        const uint8_t *m = fxa_record(a, FX_ASSET_MORPH_TARGETS, t);
        uint32_t pos = fxa_u32(m, FXA_MRPH_POSITIONS), nrm = fxa_u32(m, FXA_MRPH_NORMALS);
        if (pos != NONE32)
            TRY(blob_array(a, FX_ASSET_VERTEX_DATA, pos, (uint64_t)vc * 6u));
        if (nrm != NONE32)
            TRY(blob_array(a, FX_ASSET_VERTEX_DATA, nrm, (uint64_t)vc * 4u));
    }
    return FX_ASSET_OK;
}

static fx_asset_status check_primitive(const fx_asset *a, const uint8_t *r)
{
    uint32_t mode = fxa_u8(r, FXA_PRIM_MODE), isz = fxa_u8(r, FXA_PRIM_INDEX_SIZE);
    uint32_t attr = fxa_u16(r, FXA_PRIM_ATTRIBUTES), vc = fxa_u32(r, FXA_PRIM_VERTEX_COUNT);
    uint32_t ic = fxa_u32(r, FXA_PRIM_INDEX_COUNT), ioff = fxa_u32(r, FXA_PRIM_INDICES);
    const uint8_t *vtx = a->section[FX_ASSET_VERTEX_DATA].data;

    if (mode > FX_ASSET_MODE_TRIANGLE_FAN || (isz != 0 && isz != 2u && isz != 4u) ||
        !attributes_ok(attr) || vc < 1u || vc > FX_ASSET_MAX_VERTICES)
        return FX_ASSET_ERR_PRIMITIVE;
    if (!ref_ok(a, FX_ASSET_MATERIALS, fxa_u16(r, FXA_PRIM_MATERIAL)))
        return FX_ASSET_ERR_REF;
    TRY(check_streams(a, r, attr, vc));
    if (a->section[FX_ASSET_PRIMITIVES].stride >= FXA_PRIM_SIZE_1_1 &&
        fxa_u32(r, FXA_PRIM_UV1) != NONE32)
        TRY(blob_array(a, FX_ASSET_VERTEX_DATA, fxa_u32(r, FXA_PRIM_UV1), (uint64_t)vc * 4u));
    if (isz == 0 ? (ic != 0 || ioff != NONE32) : (ic == 0 || ioff == NONE32))
        return FX_ASSET_ERR_PRIMITIVE;
    if (!count_ok(mode, isz ? ic : vc))
        return FX_ASSET_ERR_PRIMITIVE;
    if (isz) {
        TRY(blob_array(a, FX_ASSET_VERTEX_DATA, ioff, (uint64_t)ic * isz));
        TRY(check_index_values(vtx + ioff, isz, ic, vc));
    }
    if (attr & FX_ASSET_ATTR_WEIGHTS0)
        TRY(check_weights(vtx + fxa_u32(r, FXA_PRIM_WEIGHTS0), vc));
    return check_prim_targets(a, r, vc);
}

static fx_asset_status check_primitives(const fx_asset *a)
{
    uint32_t i;
    for (i = 0; i < count_of(a, FX_ASSET_PRIMITIVES); i++)
        TRY(check_primitive(a, fxa_record(a, FX_ASSET_PRIMITIVES, i)));
    return FX_ASSET_OK;
}

static fx_asset_status check_meshes(const fx_asset *a)
{
    uint32_t i, k;
    for (i = 0; i < count_of(a, FX_ASSET_MESHES); i++) {
        const uint8_t *r = fxa_record(a, FX_ASSET_MESHES, i);
        uint32_t first = fxa_u16(r, FXA_MESH_FIRST_PRIM), n = fxa_u16(r, FXA_MESH_PRIM_COUNT);
        TRY(check_name(a, r, FXA_MESH_NAME));
        if (n == 0 || first + n > count_of(a, FX_ASSET_PRIMITIVES))
            return FX_ASSET_ERR_REF;
        for (k = 0; k < FXA_MESH_POS_SCALE_LEN; k++) {
            int32_t scale = fxa_i32(r, FXA_MESH_POS_SCALE + 4u * k);
            if (!scale_ok(scale) || !decode_fits(fxa_i32(r, FXA_MESH_POS_OFFSET + 4u * k), scale) ||
                fxa_i32(r, FXA_MESH_BOUNDS_MIN + 4u * k) > fxa_i32(r, FXA_MESH_BOUNDS_MAX + 4u * k))
                return FX_ASSET_ERR_VALUE;
        }
        for (k = 0; k < FXA_MESH_UV_SCALE_LEN; k++) {
            int32_t scale = fxa_i32(r, FXA_MESH_UV_SCALE + 4u * k);
            if (!scale_ok(scale) || !decode_fits(fxa_i32(r, FXA_MESH_UV_OFFSET + 4u * k), scale))
                return FX_ASSET_ERR_VALUE;
        }
    }
    return FX_ASSET_OK;
}

static fx_asset_status check_cameras(const fx_asset *a)
{
    uint32_t i;
    for (i = 0; i < count_of(a, FX_ASSET_CAMERAS); i++) {
        const uint8_t *r = fxa_record(a, FX_ASSET_CAMERAS, i);
        int32_t p = fxa_i32(r, FXA_CAMR_YFOV), q = fxa_i32(r, FXA_CAMR_ASPECT);
        int32_t zn = fxa_i32(r, FXA_CAMR_ZNEAR), zf = fxa_i32(r, FXA_CAMR_ZFAR);
        uint32_t type = fxa_u8(r, FXA_CAMR_TYPE);
        int ok;
        TRY(check_name(a, r, FXA_CAMR_NAME));
        if (type == FX_ASSET_CAMERA_PERSPECTIVE)
            ok = p > 0 && q >= 0 && zn > 0 && (zf == 0 || zf > zn);
        else if (type == FX_ASSET_CAMERA_ORTHOGRAPHIC)
            ok = p != 0 && q != 0 && zn >= 0 && zf > zn;
        else
            ok = 0;
        if (!ok)
            return FX_ASSET_ERR_VALUE;
    }
    return FX_ASSET_OK;
}

static fx_asset_status check_skins(const fx_asset *a)
{
    uint32_t i, j, nodes = count_of(a, FX_ASSET_NODES);
    for (i = 0; i < count_of(a, FX_ASSET_SKINS); i++) {
        const uint8_t *r = fxa_record(a, FX_ASSET_SKINS, i);
        uint32_t jc = fxa_u16(r, FXA_SKIN_JOINT_COUNT), joff = fxa_u32(r, FXA_SKIN_JOINTS);
        uint32_t ibm = fxa_u32(r, FXA_SKIN_INVERSE_BIND);
        const uint8_t *joints;
        TRY(check_name(a, r, FXA_SKIN_NAME));
        if (jc < 1u || jc > FX_ASSET_MAX_JOINTS)
            return FX_ASSET_ERR_JOINT;
        if (!ref_ok(a, FX_ASSET_NODES, fxa_u16(r, FXA_SKIN_SKELETON)))
            return FX_ASSET_ERR_REF;
        TRY(blob_array(a, FX_ASSET_ANIM_DATA, joff, 2u * jc));
        joints = a->section[FX_ASSET_ANIM_DATA].data + joff;
        for (j = 0; j < jc; j++)
            if (fxa_u16(joints, 2u * j) >= nodes)
                return FX_ASSET_ERR_JOINT;
        if (ibm != NONE32)
            TRY(blob_array(a, FX_ASSET_ANIM_DATA, ibm, 48u * jc));
    }
    return FX_ASSET_OK;
}

/* Every JOINTS0 value of every primitive of mesh below the skin's joint count. */
static fx_asset_status check_skinned_mesh(const fx_asset *a, uint32_t mesh, uint32_t skin)
{
    const uint8_t *m = fxa_record(a, FX_ASSET_MESHES, mesh);
    uint32_t jc = fxa_u16(fxa_record(a, FX_ASSET_SKINS, skin), FXA_SKIN_JOINT_COUNT);
    uint32_t p, first = fxa_u16(m, FXA_MESH_FIRST_PRIM), n = fxa_u16(m, FXA_MESH_PRIM_COUNT);
    for (p = first; p < first + n; p++) {
        const uint8_t *r = fxa_record(a, FX_ASSET_PRIMITIVES, p);
        uint32_t k, vc4 = 4u * fxa_u32(r, FXA_PRIM_VERTEX_COUNT);
        const uint8_t *j;
        if (!(fxa_u16(r, FXA_PRIM_ATTRIBUTES) & FX_ASSET_ATTR_JOINTS0))
            continue;
        j = a->section[FX_ASSET_VERTEX_DATA].data + fxa_u32(r, FXA_PRIM_JOINTS0);
        for (k = 0; k < vc4; k++)
            if (j[k] >= jc)
                return FX_ASSET_ERR_JOINT;
    }
    return FX_ASSET_OK;
}

static fx_asset_status check_nodes(const fx_asset *a)
{
    uint32_t i;
    for (i = 0; i < count_of(a, FX_ASSET_NODES); i++) {
        const uint8_t *r = fxa_record(a, FX_ASSET_NODES, i);
        uint32_t parent = fxa_u16(r, FXA_NODE_PARENT), mesh = fxa_u16(r, FXA_NODE_MESH);
        uint32_t skin = fxa_u16(r, FXA_NODE_SKIN);
        TRY(check_name(a, r, FXA_NODE_NAME));
        if (parent != NONE16 && parent >= i)
            return FX_ASSET_ERR_NODE;
        if (!ref_ok(a, FX_ASSET_MESHES, mesh) || !ref_ok(a, FX_ASSET_SKINS, skin) ||
            !ref_ok(a, FX_ASSET_CAMERAS, fxa_u16(r, FXA_NODE_CAMERA)) ||
            (skin != NONE16 && mesh == NONE16))
            return FX_ASSET_ERR_REF;
        if (skin != NONE16)
            TRY(check_skinned_mesh(a, mesh, skin));
    }
    return FX_ASSET_OK;
}

static fx_asset_status check_samplers(const fx_asset *a)
{
    uint32_t i, k;
    const uint8_t *anm = a->section[FX_ASSET_ANIM_DATA].data;
    for (i = 0; i < count_of(a, FX_ASSET_SAMPLERS); i++) {
        const uint8_t *r = fxa_record(a, FX_ASSET_SAMPLERS, i);
        uint32_t interp = fxa_u8(r, FXA_SAMP_INTERPOLATION), comp = fxa_u8(r, FXA_SAMP_COMPONENTS);
        uint32_t keys = fxa_u32(r, FXA_SAMP_KEY_COUNT), toff = fxa_u32(r, FXA_SAMP_TIMES);
        uint32_t per_key = comp * (interp == FX_ASSET_INTERP_CUBICSPLINE ? 3u : 1u);
        int32_t prev = 0;
        if (interp > FX_ASSET_INTERP_CUBICSPLINE || comp < 1u || keys < 1u ||
            (interp == FX_ASSET_INTERP_CUBICSPLINE && keys < 2u))
            return FX_ASSET_ERR_ANIMATION;
        TRY(blob_array(a, FX_ASSET_ANIM_DATA, toff, 4ull * keys));
        TRY(blob_array(a, FX_ASSET_ANIM_DATA, fxa_u32(r, FXA_SAMP_VALUES), 4ull * keys * per_key));
        for (k = 0; k < keys; k++) {
            int32_t t = fxa_i32(anm, toff + 4u * k);
            if (t < prev)
                return FX_ASSET_ERR_ANIMATION;
            prev = t;
        }
    }
    return FX_ASSET_OK;
}

/* The values per key a channel's path needs on its node; 0 if the node cannot take it. */
static uint32_t path_components(const fx_asset *a, uint32_t node, uint32_t path)
{
    uint32_t mesh, prim;
    if (path == FX_ASSET_PATH_ROTATION)
        return 4u;
    if (path != FX_ASSET_PATH_WEIGHTS)
        return 3u;
    mesh = fxa_u16(fxa_record(a, FX_ASSET_NODES, node), FXA_NODE_MESH);
    if (mesh == NONE16)
        return 0;
    prim = fxa_u16(fxa_record(a, FX_ASSET_MESHES, mesh), FXA_MESH_FIRST_PRIM);
    return fxa_u16(fxa_record(a, FX_ASSET_PRIMITIVES, prim), FXA_PRIM_TARGET_COUNT);
}

static fx_asset_status check_channel(const fx_asset *a, const uint8_t *c, uint32_t first_sampler,
                                     uint32_t samplers)
{
    uint32_t node = fxa_u16(c, FXA_CHAN_NODE), path = fxa_u8(c, FXA_CHAN_PATH);
    uint32_t s = fxa_u16(c, FXA_CHAN_SAMPLER), need;
    if (node >= count_of(a, FX_ASSET_NODES) || s >= samplers)
        return FX_ASSET_ERR_REF;
    if (path > FX_ASSET_PATH_WEIGHTS)
        return FX_ASSET_ERR_ANIMATION;
    need = path_components(a, node, path);
    if (need == 0 ||
        fxa_u8(fxa_record(a, FX_ASSET_SAMPLERS, first_sampler + s), FXA_SAMP_COMPONENTS) != need)
        return FX_ASSET_ERR_ANIMATION;
    return FX_ASSET_OK;
}

static fx_asset_status check_animations(const fx_asset *a)
{
    uint32_t i, k;
    const uint8_t *anm = a->section[FX_ASSET_ANIM_DATA].data;
    for (i = 0; i < count_of(a, FX_ASSET_ANIMATIONS); i++) {
        const uint8_t *r = fxa_record(a, FX_ASSET_ANIMATIONS, i);
        uint32_t fc = fxa_u16(r, FXA_ANIM_FIRST_CHANNEL), nc = fxa_u16(r, FXA_ANIM_CHANNEL_COUNT);
        uint32_t fs = fxa_u16(r, FXA_ANIM_FIRST_SAMPLER), ns = fxa_u16(r, FXA_ANIM_SAMPLER_COUNT);
        int32_t duration = 0;
        TRY(check_name(a, r, FXA_ANIM_NAME));
        if (fc + nc > count_of(a, FX_ASSET_CHANNELS) || fs + ns > count_of(a, FX_ASSET_SAMPLERS))
            return FX_ASSET_ERR_REF;
        for (k = 0; k < nc; k++)
            TRY(check_channel(a, fxa_record(a, FX_ASSET_CHANNELS, fc + k), fs, ns));
        for (k = fs; k < fs + ns; k++) {
            const uint8_t *s = fxa_record(a, FX_ASSET_SAMPLERS, k);
            uint32_t keys = fxa_u32(s, FXA_SAMP_KEY_COUNT);
            int32_t last = fxa_i32(anm, fxa_u32(s, FXA_SAMP_TIMES) + 4u * (keys - 1u));
            duration = last > duration ? last : duration;
        }
        if (fxa_i32(r, FXA_ANIM_DURATION) != duration)
            return FX_ASSET_ERR_ANIMATION;
    }
    return FX_ASSET_OK;
}

fx_asset_status fx__asset_check_records(const fx_asset *a)
{
    TRY(check_strings(a));
    TRY(check_palettes(a));
    TRY(check_textures(a));
    TRY(check_colormaps(a));
    TRY(check_blend_tables(a));
    TRY(check_materials(a));
    TRY(check_morph_targets(a));
    TRY(check_primitives(a));
    TRY(check_meshes(a));
    TRY(check_cameras(a));
    TRY(check_skins(a));
    TRY(check_nodes(a));
    TRY(check_samplers(a));
    return check_animations(a);
}
