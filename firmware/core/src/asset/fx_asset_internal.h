/*
 * fx_asset_internal.h — what the asset loader's files share: little-endian field reads,
 * the known kinds, and record access. Not public. The offsets of every field are in the
 * generated fx_asset_layout.h.
 */
#ifndef FIXEL_FX_ASSET_INTERNAL_H
#define FIXEL_FX_ASSET_INTERNAL_H

#include "fixel/fx_asset.h"
#include "fx_asset_layout.h"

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

/* The fourcc and the smallest record size (that of 1.0) of each known section (blobs: 1). */
typedef struct fxa_kind_info {
    char fourcc[4];
    uint16_t min_record_size;
} fxa_kind_info;
extern const fxa_kind_info fx__asset_kinds[FX_ASSET_KIND_COUNT];

/* Material texture slot k, the bit k of the 1.1 fields uv1_slots and transform_slots: base,
 * emissive, normal (1.0), occlusion, metallic-roughness (1.1); offsets from fx_asset_layout.h. */
#define FXA_MATL_SLOTS 5u
static inline uint32_t fxa_matl_slot(uint32_t k)
{
    return k < 3u ? FXA_MATL_BASE_TEXTURE + FXA_SLOT_SIZE_1_0 * k
                  : FXA_MATL_OCCLUSION_TEXTURE + FXA_SLOT_SIZE_1_0 * (k - 3u);
}
/* Slot k's KHR_texture_transform in MATL.transforms: offset u, v; rotation; scale u, v. */
static inline uint32_t fxa_matl_transform(uint32_t k) { return FXA_MATL_TRANSFORMS + 20u * k; }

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
