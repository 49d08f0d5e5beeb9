/*
 * fx_asset.c — fx_asset_open: the header, the CRC-32 and the section table
 * (docs/asset-format.md sections 1.1-1.5). The records are checked by fx_asset_check.c.
 *
 * All size arithmetic is done so that it cannot wrap: an offset o and a length n lie in a
 * container of size s exactly when o <= s && n <= s - o, and products of counts and sizes
 * are formed in uint64_t (a u32 count times a small size cannot overflow 64 bits).
 */
#include <string.h>

#include "fixel/fx_asset.h"
#include "fixel/fx_crc32.h"
#include "fx_asset_internal.h"
#include "fx_asset_layout.h"

const fxa_kind_info fx__asset_kinds[FX_ASSET_KIND_COUNT] = {FXA_KIND_TABLE};

static int kind_of(const uint8_t *fourcc)
{
    int k;
    for (k = 0; k < FX_ASSET_KIND_COUNT; k++)
        if (memcmp(fx__asset_kinds[k].fourcc, fourcc, 4) == 0)
            return k;
    return -1;
}

/* Header checks up to and including total_size <= size (spec 1.5 step 2). */
static fx_asset_status check_header(const uint8_t *p, size_t size, uint32_t *table_end)
{
    uint32_t hsize, count, esize, total, end;
    if (size < FX_ASSET_HEADER_SIZE)
        return FX_ASSET_ERR_TRUNCATED;
    if (memcmp(p + FXA_HEADER_MAGIC, FXA_MAGIC, FXA_HEADER_MAGIC_LEN) != 0)
        return FX_ASSET_ERR_MAGIC;
    if (fxa_u16(p, FXA_HEADER_VERSION_MAJOR) != FX_ASSET_VERSION_MAJOR)
        return FX_ASSET_ERR_VERSION;
    hsize = fxa_u16(p, FXA_HEADER_HEADER_SIZE);
    count = fxa_u16(p, FXA_HEADER_SECTION_COUNT);
    esize = fxa_u16(p, FXA_HEADER_SECTION_ENTRY_SIZE);
    total = fxa_u32(p, FXA_HEADER_TOTAL_SIZE);
    if (hsize < FX_ASSET_HEADER_SIZE || (hsize & 3u) || esize < FX_ASSET_ENTRY_SIZE ||
        (esize & 3u) || count > FX_ASSET_MAX_SECTIONS)
        return FX_ASSET_ERR_HEADER;
    end = hsize + count * esize; /* <= 65535 + 64 * 65535: no wrap */
    if (total < end)
        return FX_ASSET_ERR_HEADER;
    if (total > size)
        return FX_ASSET_ERR_TRUNCATED;
    *table_end = end;
    return FX_ASSET_OK;
}

/* The CRC over [0, 8) and [12, total) (spec 1.3). */
static fx_asset_status check_crc(const uint8_t *p, uint32_t total)
{
    uint32_t crc = fx_crc32(0, p, FXA_HEADER_CRC32);
    crc = fx_crc32(crc, p + FXA_HEADER_CRC32 + 4, total - (FXA_HEADER_CRC32 + 4u));
    return crc == fxa_u32(p, FXA_HEADER_CRC32) ? FX_ASSET_OK : FX_ASSET_ERR_CRC;
}

/* One table entry: bounds, alignment, sizes; a known kind is recorded in *a. */
static fx_asset_status check_entry(const uint8_t *p, const uint8_t *e, uint32_t table_end,
                                   uint32_t total, fx_asset *a)
{
    uint32_t offset = fxa_u32(e, FXA_ENTRY_OFFSET), size = fxa_u32(e, FXA_ENTRY_SIZE);
    uint32_t count = fxa_u32(e, FXA_ENTRY_COUNT), item = fxa_u16(e, FXA_ENTRY_ITEM_SIZE);
    uint32_t align = fxa_u16(e, FXA_ENTRY_ALIGN), flags = fxa_u16(e, FXA_ENTRY_FLAGS);
    int kind = kind_of(e + FXA_ENTRY_TYPE);

    if (offset > total || size > total - offset)
        return FX_ASSET_ERR_BOUNDS;
    if (offset < table_end)
        return FX_ASSET_ERR_OVERLAP;
    if (align < FXA_SECTION_MIN_ALIGN || align > FXA_SECTION_MAX_ALIGN || (align & (align - 1u)) ||
        (offset & (align - 1u)))
        return FX_ASSET_ERR_ALIGN;
    if ((uint64_t)count * item != size)
        return FX_ASSET_ERR_SECTION_SIZE;
    if (kind < 0)
        return (flags & FXA_SECTION_FLAG_REQUIRED) ? FX_ASSET_ERR_UNSUPPORTED : FX_ASSET_OK;
    if (a->section[kind].data != NULL)
        return FX_ASSET_ERR_DUPLICATE;
    if (fxa_is_blob(kind) ? item != 1u
                          : (item < fx__asset_kinds[kind].min_record_size || (item & 3u)))
        return FX_ASSET_ERR_SECTION_SIZE;
    a->section[kind].data = p + offset;
    a->section[kind].count = count;
    a->section[kind].stride = item;
    return FX_ASSET_OK;
}

/* No two non-empty sections share a byte (n <= 64: the quadratic scan is at most 2016 pairs). */
static fx_asset_status check_overlaps(const uint8_t *p, uint32_t hsize, uint32_t esize,
                                      uint32_t n)
{
    uint32_t i, j;
    for (i = 0; i < n; i++) {
        const uint8_t *ei = p + hsize + i * esize;
        uint32_t oi = fxa_u32(ei, FXA_ENTRY_OFFSET), si = fxa_u32(ei, FXA_ENTRY_SIZE);
        if (si == 0)
            continue;
        for (j = i + 1; j < n; j++) {
            const uint8_t *ej = p + hsize + j * esize;
            uint32_t oj = fxa_u32(ej, FXA_ENTRY_OFFSET), sj = fxa_u32(ej, FXA_ENTRY_SIZE);
            /* Both lie within the file, so o + s cannot wrap. */
            if (sj != 0 && oi < oj + sj && oj < oi + si)
                return FX_ASSET_ERR_OVERLAP;
        }
    }
    return FX_ASSET_OK;
}

static fx_asset_status check_table(const uint8_t *p, uint32_t table_end, fx_asset *a)
{
    uint32_t hsize = fxa_u16(p, FXA_HEADER_HEADER_SIZE), n = fxa_u16(p, FXA_HEADER_SECTION_COUNT);
    uint32_t esize = fxa_u16(p, FXA_HEADER_SECTION_ENTRY_SIZE);
    uint32_t i;
    for (i = 0; i < n; i++) {
        fx_asset_status st = check_entry(p, p + hsize + i * esize, table_end, a->total_size, a);
        if (st != FX_ASSET_OK)
            return st;
    }
    return check_overlaps(p, hsize, esize, n);
}

fx_asset_status fx_asset_open_flags(const void *bytes, size_t size, unsigned flags,
                                    fx_asset *asset)
{
    const uint8_t *p = (const uint8_t *)bytes;
    uint32_t table_end = 0;
    fx_asset a;
    fx_asset_status st;

    if (asset == NULL)
        return FX_ASSET_ERR_ARG;
    memset(asset, 0, sizeof *asset);
    if (p == NULL)
        return FX_ASSET_ERR_ARG;
    if (((uintptr_t)p & 3u) != 0)
        return FX_ASSET_ERR_ALIGN;
    st = check_header(p, size, &table_end);
    if (st != FX_ASSET_OK)
        return st;
    memset(&a, 0, sizeof a);
    a.bytes = p;
    a.total_size = fxa_u32(p, FXA_HEADER_TOTAL_SIZE);
    a.version_major = (uint16_t)fxa_u16(p, FXA_HEADER_VERSION_MAJOR);
    a.version_minor = (uint16_t)fxa_u16(p, FXA_HEADER_VERSION_MINOR);
    a.crc32 = fxa_u32(p, FXA_HEADER_CRC32);
    if (!(flags & FX_ASSET_OPEN_SKIP_CRC)) {
        st = check_crc(p, a.total_size);
        if (st != FX_ASSET_OK)
            return st;
    }
    st = check_table(p, table_end, &a);
    if (st == FX_ASSET_OK)
        st = fx__asset_check_records(&a);
    if (st == FX_ASSET_OK)
        *asset = a;
    return st;
}

fx_asset_status fx_asset_open(const void *bytes, size_t size, fx_asset *asset)
{
    return fx_asset_open_flags(bytes, size, 0u, asset);
}

const char *fx_asset_strerror(fx_asset_status status)
{
    static const char *const text[] = {
        "ok",
        "NULL argument",
        "truncated: the buffer is shorter than the header or the asset's total size",
        "not an .fxa asset (bad magic)",
        "unsupported .fxa major version",
        "inconsistent header (header size, table entry size or section count)",
        "CRC-32 mismatch: the data is corrupted",
        "a section or array lies outside its container",
        "misaligned buffer, section or array",
        "section size is not count x item size, or records too small",
        "sections overlap each other or the header",
        "a section type appears twice",
        "an unknown section is marked required",
        "a field holds a value outside its allowed range",
        "a reference to a record that does not exist",
        "bad primitive (mode, counts or attributes)",
        "a vertex index is not below the vertex count",
        "a joint index is not below the skin's joint count (or a bad skin)",
        "joint weights of a vertex do not sum to 255",
        "bad texture (format, size not a power of two up to 1024, or levels)",
        "bad palette count, or a table entry beyond the palette",
        "a node's parent does not come before it",
        "bad animation (sampler, channel, key times or components)",
        "bad string table or name offset",
    };
    int i = -(int)status;
    if (i < 0 || i > -FX_ASSET_STATUS_MIN)
        return "unknown fx_asset status";
    return text[i];
}

uint32_t fx_asset_count(const fx_asset *asset, fx_asset_kind kind)
{
    unsigned k = (unsigned)kind; /* enums may be unsigned (short enums on ARM EABI) */
    if (asset == NULL || k >= (unsigned)FX_ASSET_KIND_COUNT)
        return 0;
    return asset->section[k].count;
}

const char *fx_asset_name(const fx_asset *asset, uint32_t name_offset)
{
    if (asset == NULL || name_offset == FX_ASSET_NONE32 ||
        name_offset >= asset->section[FX_ASSET_STRINGS].count)
        return NULL;
    return (const char *)asset->section[FX_ASSET_STRINGS].data + name_offset;
}
