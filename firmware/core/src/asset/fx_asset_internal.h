/*
 * fx_asset_internal.h — what the asset loader's files share: little-endian field reads,
 * the record sizes of version 1.0, and record access. Not public.
 */
#ifndef FIXEL_FX_ASSET_INTERNAL_H
#define FIXEL_FX_ASSET_INTERNAL_H

#include "fixel/fx_asset.h"

/* Byte-wise little-endian reads: independent of the host's byte order and alignment, and
 * free of aliasing questions while the loader validates. */
static inline uint32_t fxa_u8(const uint8_t *p, uint32_t off) { return p[off]; }
static inline uint32_t fxa_u16(const uint8_t *p, uint32_t off)
{
    return (uint32_t)p[off] | ((uint32_t)p[off + 1] << 8);
}
static inline uint32_t fxa_u32(const uint8_t *p, uint32_t off)
{
    return (uint32_t)p[off] | ((uint32_t)p[off + 1] << 8) | ((uint32_t)p[off + 2] << 16) |
           ((uint32_t)p[off + 3] << 24);
}
static inline int32_t fxa_i32(const uint8_t *p, uint32_t off)
{
    uint32_t u = fxa_u32(p, off);
    /* Two's complement without implementation-defined conversion. */
    return (u & 0x80000000u) ? -(int32_t)(~u) - 1 : (int32_t)u;
}

/* The fourcc and the 1.0 record size of each known section (blobs: 1). */
typedef struct fxa_kind_info {
    char fourcc[4];
    uint16_t record_size;
} fxa_kind_info;
extern const fxa_kind_info fx__asset_kinds[FX_ASSET_KIND_COUNT];

/* Record sizes of .fxa 1.1 (fields appended to 1.0's): a section whose item_size is at least
 * this holds them; a shorter one (1.0) reads as their defaults. */
#define FXA_PRIM_SIZE_1_1 52u
#define FXA_MATL_SIZE_1_1 172u
#define FXA_MATL_SLOTS 5u
/* Offset of material texture slot k: base, emissive, normal (1.0), occlusion, metallic-roughness. */
static inline uint32_t fxa_matl_slot(uint32_t k) { return k < 3u ? 8u + 8u * k : 48u + 8u * (k - 3u); }
#define FXA_MATL_UV1_SLOTS 64u
#define FXA_MATL_TRANSFORM_SLOTS 65u
#define FXA_MATL_OCCLUSION_STRENGTH 66u
#define FXA_MATL_NORMAL_SCALE 68u
#define FXA_MATL_TRANSFORMS 72u /* 5 x (offset fx32[2], rotation fx32, scale fx32[2]) */
#define FXA_PRIM_UV1 48u

static inline int fxa_is_blob(int kind) { return kind <= FX_ASSET_ANIM_DATA; }

/* Record i of a kind (the caller has checked i < count). */
static inline const uint8_t *fxa_record(const fx_asset *a, fx_asset_kind kind, uint32_t i)
{
    return a->section[kind].data + (size_t)i * a->section[kind].stride;
}

/* Record validation (fx_asset_check.c): every record of every section, then cross checks. */
fx_asset_status fx__asset_check_records(const fx_asset *a);

/* A pointer into blob `kind` at offset off (validated), or NULL for NONE. */
static inline const uint8_t *fxa_blob_ptr(const fx_asset *a, fx_asset_kind kind, uint32_t off)
{
    return off == FX_ASSET_NONE32 ? NULL : a->section[kind].data + off;
}

#endif
