// The .fxa loader on invalid input: every truncation, every single-bit flip, and one test
// per rule of docs/asset-format.md, each changing one field of a valid sample (CRC fixed up
// so the check under test is the one that fires) and expecting that rule's own error code.
// Run under ASan/UBSan too (the san build of this binary): nothing may read out of bounds.
#include <gtest/gtest.h>

#include <cstdlib>

#include "fixel/fx_asset.h"
#include "test_asset_builder.h"

using namespace fxa_test;

namespace {

fx_asset_status open_status(const Bytes &img, size_t size)
{
    // A private heap copy of exactly `size` bytes, so ASan sees any read past the end.
    uint8_t *copy = static_cast<uint8_t *>(std::malloc(size ? size : 1));
    if (size)
        std::memcpy(copy, img.data(), size);
    fx_asset a;
    fx_asset_status st = fx_asset_open(copy, size, &a);
    if (st == FX_ASSET_OK) {
        // Touch what the views expose, so an unchecked pointer would fault here.
        for (uint32_t i = 0; i < fx_asset_count(&a, FX_ASSET_PRIMITIVES); i++) {
            fx_asset_primitive_view p;
            fx_asset_primitive(&a, i, &p);
            volatile int32_t sum = 0;
            for (uint32_t k = 0; k < p.index_count; k++)
                sum = sum + int32_t(fx_asset_index(&p, k));
        }
    }
    std::free(copy);
    return st;
}
fx_asset_status open_status(const Bytes &img) { return open_status(img, img.size()); }

const Bytes &sample()
{
    static const Bytes img = sample_image();
    return img;
}

// The sample without its 64 KiB blend table (about 2.6 KB): for the exhaustive loops.
const Bytes &small_sample()
{
    static const Bytes img = [] {
        SampleSpec sp;
        sp.blend_table = false;
        return sample_image(nullptr, sp);
    }();
    return img;
}

#define EXPECT_STATUS(img, code) EXPECT_EQ(open_status(img), code) << fx_asset_strerror(code)

} // namespace

TEST(AssetReject, NullAndMisalignedArguments)
{
    fx_asset a;
    EXPECT_EQ(fx_asset_open(nullptr, 100, &a), FX_ASSET_ERR_ARG);
    EXPECT_EQ(fx_asset_open(sample().data(), sample().size(), nullptr), FX_ASSET_ERR_ARG);
    Bytes shifted(sample().size() + 4);
    std::memcpy(shifted.data() + 1, sample().data(), sample().size());
    EXPECT_EQ(fx_asset_open(shifted.data() + 1, sample().size(), &a), FX_ASSET_ERR_ALIGN);
    std::memcpy(shifted.data() + 4, sample().data(), sample().size());
    EXPECT_EQ(fx_asset_open(shifted.data() + 4, sample().size(), &a), FX_ASSET_OK);
}

TEST(AssetReject, EveryTruncationIsTruncated)
{
    const Bytes &img = small_sample();
    ASSERT_EQ(open_status(img), FX_ASSET_OK);
    ASSERT_LT(img.size(), 4096u);
    for (size_t n = 0; n < img.size(); n++)
        ASSERT_EQ(open_status(img, n), FX_ASSET_ERR_TRUNCATED) << "length " << n;
}

TEST(AssetReject, EverySingleBitFlipIsCaught)
{
    const Bytes &img = small_sample();
    ASSERT_EQ(open_status(img), FX_ASSET_OK);
    int by_code[32] = {0};
    for (size_t byte = 0; byte < img.size(); byte++)
        for (int bit = 0; bit < 8; bit++) {
            Bytes f = img;
            f[byte] ^= uint8_t(1u << bit);
            fx_asset_status st = open_status(f);
            ASSERT_NE(st, FX_ASSET_OK) << "byte " << byte << " bit " << bit;
            by_code[-st]++;
            if (byte < 4)
                ASSERT_EQ(st, FX_ASSET_ERR_MAGIC);
            else if (byte < 6)
                ASSERT_EQ(st, FX_ASSET_ERR_VERSION);
            else if (byte < 12 || byte >= 24)
                ASSERT_EQ(st, FX_ASSET_ERR_CRC) << "byte " << byte;
            else if (byte < 16) // total_size: larger than the buffer, or the CRC covers less
                ASSERT_TRUE(st == FX_ASSET_ERR_TRUNCATED || st == FX_ASSET_ERR_CRC ||
                            st == FX_ASSET_ERR_HEADER) << "byte " << byte;
            else
                ASSERT_TRUE(st == FX_ASSET_ERR_HEADER || st == FX_ASSET_ERR_CRC ||
                            st == FX_ASSET_ERR_TRUNCATED) << "byte " << byte;
        }
    EXPECT_GT(by_code[-FX_ASSET_ERR_CRC], 1000);
}

TEST(AssetReject, BitFlipsWithoutCrcNeverCrash)
{
    // With the CRC skipped (or fixed up) the structural checks alone must stop every flip
    // that breaks a rule, without reading out of bounds (this runs under ASan/UBSan too).
    const Bytes &img = small_sample();
    int rejected = 0, total = 0;
    for (size_t byte = 0; byte < img.size(); byte++)
        for (int bit = 0; bit < 8; bit++) {
            Bytes f = img;
            f[byte] ^= uint8_t(1u << bit);
            FxaBuilder::fix_crc(f);
            fx_asset_status st = open_status(f);
            total++;
            rejected += st != FX_ASSET_OK;
        }
    EXPECT_GT(rejected, total / 4); // most header/table/record bits matter
}

TEST(AssetReject, Header)
{
    Bytes img = sample();
    Bytes m = img;
    m[0] = 'G';
    EXPECT_STATUS(m, FX_ASSET_ERR_MAGIC);
    for (uint32_t major : {0u, 2u, 0xFFFFu}) {
        m = img;
        put(m, 4, major, 2);
        FxaBuilder::fix_crc(m);
        EXPECT_STATUS(m, FX_ASSET_ERR_VERSION);
    }
    m = img;
    put(m, 6, 3, 2); // a newer minor version is fine
    FxaBuilder::fix_crc(m);
    EXPECT_STATUS(m, FX_ASSET_OK);
    auto header_field = [&](size_t at, uint64_t v, int w) {
        Bytes h = img;
        put(h, at, v, w);
        FxaBuilder::fix_crc(h);
        return h;
    };
    EXPECT_STATUS(header_field(16, 28, 2), FX_ASSET_ERR_HEADER);  // header_size < 32
    EXPECT_STATUS(header_field(16, 34, 2), FX_ASSET_ERR_HEADER);  // not a multiple of 4
    EXPECT_STATUS(header_field(20, 20, 2), FX_ASSET_ERR_HEADER);  // entry size < 24
    EXPECT_STATUS(header_field(20, 26, 2), FX_ASSET_ERR_HEADER);
    EXPECT_STATUS(header_field(18, 65, 2), FX_ASSET_ERR_HEADER);  // > 64 sections
    EXPECT_STATUS(header_field(12, 40, 4), FX_ASSET_ERR_HEADER);  // total < table end
    EXPECT_STATUS(header_field(12, img.size() + 1, 4), FX_ASSET_ERR_TRUNCATED);
    EXPECT_STATUS(header_field(12, 0xFFFFFFFFu, 4), FX_ASSET_ERR_TRUNCATED);
    // A header size that puts the table past the end of the file.
    Bytes small = small_sample();
    put(small, 16, 0xFFFC, 2);
    FxaBuilder::fix_crc(small);
    EXPECT_STATUS(small, FX_ASSET_ERR_HEADER);
}

TEST(AssetReject, SectionTable)
{
    const Bytes &img = sample();
    // Offsets and sizes beyond the file, including ones whose 32-bit sum wraps.
    EXPECT_STATUS(patched_entry(img, "MESH", 4, 0xFFFFFFF0u, 4), FX_ASSET_ERR_BOUNDS);
    EXPECT_STATUS(patched_entry(img, "MESH", 4, img.size() + 16, 4), FX_ASSET_ERR_BOUNDS);
    Bytes wrap = patched_entry(img, "MESH", 8, 0xFFFFFF80u, 4); // offset + size wraps to small
    EXPECT_STATUS(wrap, FX_ASSET_ERR_BOUNDS);
    EXPECT_STATUS(patched_entry(img, "NODE", 8, 3 * 56 + 16 * 1024 * 1024, 4), FX_ASSET_ERR_BOUNDS);
    // Inside the header/table, or over another section.
    EXPECT_STATUS(patched_entry(img, "MESH", 4, 16, 4), FX_ASSET_ERR_OVERLAP);
    EXPECT_STATUS(patched_entry(img, "MESH", 4, section_pos(img, "PRIM"), 4), FX_ASSET_ERR_OVERLAP);
    // Misaligned offset, bad align fields.
    EXPECT_STATUS(patched_entry(img, "MESH", 4, section_pos(img, "MESH") + 4, 4), FX_ASSET_ERR_ALIGN);
    EXPECT_STATUS(patched_entry(img, "MESH", 18, 8, 2), FX_ASSET_ERR_ALIGN);
    EXPECT_STATUS(patched_entry(img, "MESH", 18, 24, 2), FX_ASSET_ERR_ALIGN);
    EXPECT_STATUS(patched_entry(img, "MESH", 18, 8192, 2), FX_ASSET_ERR_ALIGN);
    // size != count x item_size, including a count whose 32-bit product wraps to the size.
    EXPECT_STATUS(patched_entry(img, "PRIM", 12, 3, 4), FX_ASSET_ERR_SECTION_SIZE);
    {
        // item 16, count 0x10000000 + 6: 16 * count = 2^32 + 96 wraps to 96 = size of 2 x 48.
        Bytes w = patched_entry(img, "PRIM", 16, 16, 2);
        w = patched_entry(w, "PRIM", 12, 0x10000006u, 4);
        EXPECT_STATUS(w, FX_ASSET_ERR_SECTION_SIZE);
    }
    // Records smaller than the spec's, not a multiple of 4; blobs with item size != 1.
    {
        Bytes s = patched_entry(img, "PRIM", 16, 24, 2);
        s = patched_entry(s, "PRIM", 12, 4, 4);
        EXPECT_STATUS(s, FX_ASSET_ERR_SECTION_SIZE);
        Bytes v = patched_entry(img, "VTXD", 16, 2, 2);
        v = patched_entry(v, "VTXD", 12, get(img, entry_pos(img, "VTXD") + 8, 4) / 2, 4);
        EXPECT_STATUS(v, FX_ASSET_ERR_SECTION_SIZE);
    }
    // A duplicate section, an unknown required one.
    Bytes dup = img;
    std::memcpy(&dup[entry_pos(dup, "CAMR")], "MESH", 4);
    FxaBuilder::fix_crc(dup);
    EXPECT_STATUS(dup, FX_ASSET_ERR_DUPLICATE);
    Bytes unk = img;
    std::memcpy(&unk[entry_pos(unk, "CAMR")], "ZZZZ", 4);
    FxaBuilder::fix_crc(unk);
    EXPECT_STATUS(unk, FX_ASSET_ERR_REF); // the node's camera now refers to nothing
    EXPECT_STATUS(patched_entry(unk, "ZZZZ", 20, 1, 2), FX_ASSET_ERR_UNSUPPORTED);
}

TEST(AssetReject, BlobReferences)
{
    const Bytes &img = sample();
    uint32_t vtxd = uint32_t(get(img, entry_pos(img, "VTXD") + 8, 4));
    EXPECT_STATUS(patched(img, "PRIM", 0, 16, vtxd, 4), FX_ASSET_ERR_BOUNDS);
    EXPECT_STATUS(patched(img, "PRIM", 0, 16, vtxd - 20, 4), FX_ASSET_ERR_BOUNDS); // 24 bytes needed
    EXPECT_STATUS(patched(img, "PRIM", 0, 16, 0xFFFFFFF0u, 4), FX_ASSET_ERR_BOUNDS);
    EXPECT_STATUS(patched(img, "PRIM", 0, 16, 2, 4), FX_ASSET_ERR_ALIGN);
    EXPECT_STATUS(patched(img, "PRIM", 0, 40, vtxd - 4, 4), FX_ASSET_ERR_BOUNDS);
    EXPECT_STATUS(patched(img, "PRIM", 0, 8, 1u << 24, 4), FX_ASSET_ERR_BOUNDS); // streams too long
    EXPECT_STATUS(patched(img, "PRIM", 1, 12, 0x80000001u, 4), FX_ASSET_ERR_BOUNDS); // u32 x 4 > 2^32
    EXPECT_STATUS(patched(img, "SKIN", 0, 12, 0xFFFFFFF0u, 4), FX_ASSET_ERR_BOUNDS);
    EXPECT_STATUS(patched(img, "SAMP", 0, 4, 0x40000001u, 4), FX_ASSET_ERR_BOUNDS);
    EXPECT_STATUS(patched(img, "PALT", 0, 8, 0xFFFFFFFEu, 4), FX_ASSET_ERR_BOUNDS);
    EXPECT_STATUS(patched(img, "MRPH", 0, 8, vtxd + 4, 4), FX_ASSET_ERR_BOUNDS);
    EXPECT_STATUS(patched(img, "MRPH", 0, 8, vtxd - 8, 4), FX_ASSET_ERR_BOUNDS); // 24 bytes of deltas
}

TEST(AssetReject, Primitives)
{
    const Bytes &img = sample();
    EXPECT_STATUS(patched(img, "PRIM", 0, 0, 7, 1), FX_ASSET_ERR_PRIMITIVE);          // mode
    EXPECT_STATUS(patched(img, "PRIM", 0, 1, 3, 1), FX_ASSET_ERR_PRIMITIVE);          // index size
    EXPECT_STATUS(patched(img, "PRIM", 0, 12, 4, 4), FX_ASSET_ERR_PRIMITIVE);         // 4 indices of triangles
    EXPECT_STATUS(patched(img, "PRIM", 0, 12, 0, 4), FX_ASSET_ERR_PRIMITIVE);         // indexed, no indices
    EXPECT_STATUS(patched(img, "PRIM", 0, 8, 0, 4), FX_ASSET_ERR_PRIMITIVE);          // no vertices
    EXPECT_STATUS(patched(img, "PRIM", 0, 8, (1u << 24) + 1, 4), FX_ASSET_ERR_PRIMITIVE);
    EXPECT_STATUS(patched(img, "PRIM", 0, 2, 0x7E, 2), FX_ASSET_ERR_PRIMITIVE);       // no POSITION
    EXPECT_STATUS(patched(img, "PRIM", 0, 2, 0x7F, 2), FX_ASSET_ERR_PRIMITIVE);       // NORMAL + OCT
    EXPECT_STATUS(patched(img, "PRIM", 0, 2, 0x1B | 0x20, 2), FX_ASSET_ERR_PRIMITIVE); // joints w/o weights
    EXPECT_STATUS(patched(img, "PRIM", 0, 2, 0xFB, 2), FX_ASSET_ERR_PRIMITIVE);       // unknown bit
    EXPECT_STATUS(patched(img, "PRIM", 0, 2, 0x7B & ~0x08, 2), FX_ASSET_ERR_PRIMITIVE); // uv offset w/o bit
    EXPECT_STATUS(patched(img, "PRIM", 1, 2, 0x09, 2), FX_ASSET_ERR_PRIMITIVE);       // bit w/o offset
    EXPECT_STATUS(patched(img, "PRIM", 1, 1, 0, 1), FX_ASSET_ERR_PRIMITIVE);          // non-indexed with indices
    // Non-indexed with a vertex count that is not a whole number of triangles.
    Bytes ni = patched(img, "PRIM", 0, 1, 0, 1);
    ni = patched(ni, "PRIM", 0, 12, 0, 4);
    ni = patched(ni, "PRIM", 0, 40, NONE32, 4);
    EXPECT_STATUS(ni, FX_ASSET_ERR_PRIMITIVE);
    EXPECT_STATUS(patched(ni, "PRIM", 0, 0, 5, 1), FX_ASSET_OK); // 4 vertices make a strip
    EXPECT_STATUS(patched(img, "PRIM", 0, 4, 2, 2), FX_ASSET_ERR_REF);                // material
    EXPECT_STATUS(patched(img, "PRIM", 0, 46, 2, 2), FX_ASSET_ERR_REF);               // morph targets
    EXPECT_STATUS(patched(img, "PRIM", 0, 4, NONE16, 2), FX_ASSET_OK);                // default material
}

TEST(AssetReject, IndexNotBelowVertexCount)
{
    const Bytes &img = sample();
    // Index buffer of primitive 0 (u16) and primitive 1 (u32), each value 4 = vertex count.
    uint32_t tri_off = uint32_t(get(img, record_pos(img, "PRIM", 0) + 40, 4));
    uint32_t strip_off = uint32_t(get(img, record_pos(img, "PRIM", 1) + 40, 4));
    EXPECT_STATUS(patched_blob(img, "VTXD", tri_off + 2 * 5, 4, 2), FX_ASSET_ERR_INDEX);
    EXPECT_STATUS(patched_blob(img, "VTXD", tri_off + 2 * 5, 3, 2), FX_ASSET_OK);
    EXPECT_STATUS(patched_blob(img, "VTXD", tri_off, 0xFFFF, 2), FX_ASSET_ERR_INDEX);
    EXPECT_STATUS(patched_blob(img, "VTXD", strip_off + 4 * 4, 4, 4), FX_ASSET_ERR_INDEX);
    EXPECT_STATUS(patched_blob(img, "VTXD", strip_off, 0x80000000u, 4), FX_ASSET_ERR_INDEX);
    // Lowering the vertex count makes an existing index too large.
    EXPECT_STATUS(patched(img, "PRIM", 1, 8, 3, 4), FX_ASSET_ERR_INDEX);
}

TEST(AssetReject, JointsAndWeights)
{
    const Bytes &img = sample();
    uint32_t j_off = uint32_t(get(img, record_pos(img, "PRIM", 0) + 32, 4));
    uint32_t w_off = uint32_t(get(img, record_pos(img, "PRIM", 0) + 36, 4));
    EXPECT_STATUS(patched_blob(img, "VTXD", j_off + 13, 2, 1), FX_ASSET_ERR_JOINT); // skin has 2
    EXPECT_STATUS(patched_blob(img, "VTXD", j_off + 13, 255, 1), FX_ASSET_ERR_JOINT);
    EXPECT_STATUS(patched(img, "SKIN", 0, 4, 1, 2), FX_ASSET_ERR_JOINT);    // fewer joints than used
    EXPECT_STATUS(patched(img, "SKIN", 0, 4, 0, 2), FX_ASSET_ERR_JOINT);    // no joints
    EXPECT_STATUS(patched(img, "SKIN", 0, 4, 257, 2), FX_ASSET_ERR_JOINT);  // more than u8 can name
    uint32_t sj = uint32_t(get(img, record_pos(img, "SKIN", 0) + 8, 4));
    EXPECT_STATUS(patched_blob(img, "ANMD", sj + 2, 3, 2), FX_ASSET_ERR_JOINT); // joint node 3 of 3
    EXPECT_STATUS(patched(img, "SKIN", 0, 6, 3, 2), FX_ASSET_ERR_REF);      // skeleton node
    EXPECT_STATUS(patched(img, "NODE", 0, 8, 1, 2), FX_ASSET_ERR_REF);      // skin 1 of 1
    EXPECT_STATUS(patched(img, "NODE", 1, 8, 0, 2), FX_ASSET_ERR_REF);      // skin without mesh
    // Unskinned, the joint values do not matter.
    EXPECT_STATUS(patched(patched_blob(img, "VTXD", j_off, 200, 1), "NODE", 0, 8, NONE16, 2), FX_ASSET_OK);
    EXPECT_STATUS(patched_blob(img, "VTXD", w_off + 5, 126, 1), FX_ASSET_ERR_WEIGHT); // sum 254
    EXPECT_STATUS(patched_blob(img, "VTXD", w_off + 15, 64, 1), FX_ASSET_ERR_WEIGHT); // sum 256
}

TEST(AssetReject, Textures)
{
    const Bytes &img = sample();
    EXPECT_STATUS(patched(img, "TEXR", 0, 4, 0, 1), FX_ASSET_ERR_TEXTURE);   // format 0
    EXPECT_STATUS(patched(img, "TEXR", 0, 4, 7, 1), FX_ASSET_ERR_TEXTURE);   // format 7
    EXPECT_STATUS(patched(img, "TEXR", 0, 5, 11, 1), FX_ASSET_ERR_TEXTURE);  // 2048 wide
    EXPECT_STATUS(patched(img, "TEXR", 0, 6, 11, 1), FX_ASSET_ERR_TEXTURE);
    EXPECT_STATUS(patched(img, "TEXR", 0, 7, 4, 1), FX_ASSET_ERR_TEXTURE);   // 4 levels of a 4x2
    EXPECT_STATUS(patched(img, "TEXR", 0, 7, 0, 1), FX_ASSET_ERR_TEXTURE);   // no levels
    EXPECT_STATUS(patched(img, "TEXR", 0, 8, 0, 2), FX_ASSET_ERR_TEXTURE);   // RGB565 with a palette
    EXPECT_STATUS(patched(img, "TEXR", 1, 8, NONE16, 2), FX_ASSET_ERR_TEXTURE); // I4 without
    EXPECT_STATUS(patched(img, "TEXR", 1, 8, 1, 2), FX_ASSET_ERR_REF);       // palette 1 of 1
    EXPECT_STATUS(patched(img, "TEXR", 0, 12 + 4 * 3, 0, 4), FX_ASSET_ERR_TEXTURE); // level 3 set
    EXPECT_STATUS(patched(img, "TEXR", 0, 12 + 4 * 2, NONE32, 4), FX_ASSET_ERR_TEXTURE); // level 2 missing
    uint32_t imgd = uint32_t(get(img, entry_pos(img, "IMGD") + 8, 4));
    EXPECT_STATUS(patched(img, "TEXR", 0, 12, imgd - 12, 4), FX_ASSET_ERR_BOUNDS); // 16 bytes needed
    EXPECT_STATUS(patched(img, "TEXR", 0, 12, 2, 4), FX_ASSET_ERR_ALIGN);
    // 1024 x 2 is a valid size, but its 4 KiB level 0 no longer fits in IMGD.
    Bytes big = patched(img, "TEXR", 0, 5, 10, 1);
    big = patched(big, "TEXR", 0, 12, imgd - 16, 4);
    EXPECT_EQ(open_status(big), FX_ASSET_ERR_BOUNDS);
    // Indexed texels beyond the palette: I4 nibble 15 of a 16-entry palette is fine, of 15 not.
    EXPECT_STATUS(patched(img, "PALT", 0, 4, 15, 2), FX_ASSET_ERR_PALETTE);
}

TEST(AssetReject, PalettesColormapsBlendTables)
{
    const Bytes &img = sample();
    EXPECT_STATUS(patched(img, "PALT", 0, 4, 0, 2), FX_ASSET_ERR_PALETTE);
    EXPECT_STATUS(patched(img, "PALT", 0, 4, 257, 2), FX_ASSET_ERR_PALETTE);
    EXPECT_STATUS(patched(img, "CMAP", 0, 6, 1, 2), FX_ASSET_ERR_PALETTE);   // rows
    EXPECT_STATUS(patched(img, "CMAP", 0, 6, 257, 2), FX_ASSET_ERR_PALETTE);
    EXPECT_STATUS(patched(img, "CMAP", 0, 4, 1, 2), FX_ASSET_ERR_REF);
    EXPECT_STATUS(patched(img, "CMAP", 0, 12, 2, 1), FX_ASSET_ERR_VALUE);    // kind
    uint32_t cm = uint32_t(get(img, record_pos(img, "CMAP", 0) + 8, 4));
    EXPECT_STATUS(patched_blob(img, "IMGD", cm + 256 * 3 + 255, 16, 1), FX_ASSET_ERR_PALETTE);
    EXPECT_STATUS(patched_blob(img, "IMGD", cm + 256 * 3 + 255, 15, 1), FX_ASSET_OK);
    uint32_t bl = uint32_t(get(img, record_pos(img, "BLND", 0) + 4, 4));
    EXPECT_STATUS(patched_blob(img, "IMGD", bl + 65535, 200, 1), FX_ASSET_ERR_PALETTE);
    EXPECT_STATUS(patched(img, "BLND", 0, 2, 2, 1), FX_ASSET_ERR_VALUE);
    EXPECT_STATUS(patched(img, "BLND", 0, 0, 3, 2), FX_ASSET_ERR_REF);
    EXPECT_STATUS(patched(img, "BLND", 0, 4, 0xFFFFFF00u, 4), FX_ASSET_ERR_BOUNDS);
}

TEST(AssetReject, Materials)
{
    const Bytes &img = sample();
    EXPECT_STATUS(patched(img, "MATL", 0, 8, 2, 2), FX_ASSET_ERR_REF);      // base texture 2 of 2
    EXPECT_STATUS(patched(img, "MATL", 0, 16, 5, 2), FX_ASSET_ERR_REF);     // emissive texture
    EXPECT_STATUS(patched(img, "MATL", 0, 10, 1, 1), FX_ASSET_ERR_VALUE);   // texcoord 1
    EXPECT_STATUS(patched(img, "MATL", 0, 11, 3, 1), FX_ASSET_ERR_VALUE);   // wrap_s 3
    EXPECT_STATUS(patched(img, "MATL", 0, 11, 3 << 2, 1), FX_ASSET_ERR_VALUE);
    EXPECT_STATUS(patched(img, "MATL", 0, 11, 0x10, 1), FX_ASSET_ERR_VALUE);
    EXPECT_STATUS(patched(img, "MATL", 0, 12, 2, 1), FX_ASSET_ERR_VALUE);   // mag filter
    EXPECT_STATUS(patched(img, "MATL", 0, 13, 6, 1), FX_ASSET_ERR_VALUE);   // min filter
    EXPECT_STATUS(patched(img, "MATL", 0, 35, 3, 1), FX_ASSET_ERR_VALUE);   // alpha mode
    EXPECT_STATUS(patched(img, "MATL", 0, 37, 4, 1), FX_ASSET_ERR_VALUE);   // flags
    EXPECT_STATUS(patched(img, "MATL", 1, 40, 1, 2), FX_ASSET_ERR_REF);     // colour map
    EXPECT_STATUS(patched(img, "MATL", 1, 42, 1, 2), FX_ASSET_ERR_REF);     // blend table
}

TEST(AssetReject, MeshesAndQuantisation)
{
    const Bytes &img = sample();
    EXPECT_STATUS(patched(img, "MESH", 0, 6, 0, 2), FX_ASSET_ERR_REF);       // no primitives
    EXPECT_STATUS(patched(img, "MESH", 0, 6, 3, 2), FX_ASSET_ERR_REF);       // 3 of 2
    EXPECT_STATUS(patched(img, "MESH", 0, 4, 1, 2), FX_ASSET_ERR_REF);       // 1 + 2 > 2
    EXPECT_STATUS(patched(img, "MESH", 0, 20, 0, 4), FX_ASSET_ERR_VALUE);    // scale 0
    EXPECT_STATUS(patched(img, "MESH", 0, 28, 65537, 4), FX_ASSET_ERR_VALUE);
    EXPECT_STATUS(patched(img, "MESH", 0, 24, uint32_t(-5), 4), FX_ASSET_ERR_VALUE);
    EXPECT_STATUS(patched(img, "MESH", 0, 44, 0, 4), FX_ASSET_ERR_VALUE);    // uv scale 0
    // offset + 32768 * scale overflows int32.
    Bytes o = patched(patched(img, "MESH", 0, 20, 65536, 4), "MESH", 0, 8, 0, 4);
    EXPECT_STATUS(o, FX_ASSET_OK); // 0 + 32767 * 65536 and 0 - 32768 * 65536 fit
    EXPECT_STATUS(patched(o, "MESH", 0, 8, 65536, 4), FX_ASSET_ERR_VALUE);
    EXPECT_STATUS(patched(o, "MESH", 0, 8, 0x7FFF0000u, 4), FX_ASSET_ERR_VALUE);
    EXPECT_STATUS(patched(o, "MESH", 0, 8, 0x80000000u, 4), FX_ASSET_ERR_VALUE);
    EXPECT_STATUS(patched(img, "MESH", 0, 32, 0x7FFFFFF0u, 4), FX_ASSET_ERR_VALUE);
    EXPECT_STATUS(patched(img, "MESH", 0, 48, 2000000, 4), FX_ASSET_ERR_VALUE); // min > max
    EXPECT_STATUS(patched(img, "MRPH", 0, 20, 0, 4), FX_ASSET_ERR_VALUE);    // delta scale
}

TEST(AssetReject, Nodes)
{
    const Bytes &img = sample();
    EXPECT_STATUS(patched(img, "NODE", 1, 4, 1, 2), FX_ASSET_ERR_NODE);      // its own parent
    EXPECT_STATUS(patched(img, "NODE", 1, 4, 2, 2), FX_ASSET_ERR_NODE);      // a later node
    EXPECT_STATUS(patched(img, "NODE", 0, 4, 0, 2), FX_ASSET_ERR_NODE);
    EXPECT_STATUS(patched(img, "NODE", 2, 4, 0x7FFF, 2), FX_ASSET_ERR_NODE);
    EXPECT_STATUS(patched(img, "NODE", 2, 4, 0, 2), FX_ASSET_OK);            // any earlier node
    EXPECT_STATUS(patched(img, "NODE", 1, 6, 1, 2), FX_ASSET_ERR_REF);       // mesh 1 of 1
    EXPECT_STATUS(patched(img, "NODE", 2, 10, 1, 2), FX_ASSET_ERR_REF);      // camera 1 of 1
}

TEST(AssetReject, Animations)
{
    const Bytes &img = sample();
    uint32_t tro = uint32_t(get(img, record_pos(img, "SAMP", 0) + 8, 4));
    EXPECT_STATUS(patched_blob(img, "ANMD", tro + 8, 1000, 4), FX_ASSET_ERR_ANIMATION); // 32768 > 1000
    EXPECT_STATUS(patched_blob(img, "ANMD", tro, uint32_t(-1), 4), FX_ASSET_ERR_ANIMATION); // negative
    EXPECT_STATUS(patched(img, "SAMP", 0, 4, 0, 4), FX_ASSET_ERR_ANIMATION);   // no keys
    EXPECT_STATUS(patched(img, "SAMP", 2, 4, 1, 4), FX_ASSET_ERR_ANIMATION);   // cubic with 1 key
    EXPECT_STATUS(patched(img, "SAMP", 0, 0, 3, 1), FX_ASSET_ERR_ANIMATION);   // interpolation
    EXPECT_STATUS(patched(img, "SAMP", 0, 1, 0, 1), FX_ASSET_ERR_ANIMATION);   // components 0
    EXPECT_STATUS(patched(img, "SAMP", 0, 1, 3, 1), FX_ASSET_ERR_ANIMATION);   // rotation needs 4
    EXPECT_STATUS(patched(img, "SAMP", 2, 1, 2, 1), FX_ASSET_ERR_BOUNDS);      // values run out first
    EXPECT_STATUS(patched(img, "CHAN", 0, 2, 4, 1), FX_ASSET_ERR_ANIMATION);   // path
    EXPECT_STATUS(patched(img, "CHAN", 0, 2, 0, 1), FX_ASSET_ERR_ANIMATION);   // T with 4 components
    EXPECT_STATUS(patched(img, "CHAN", 0, 4, 3, 2), FX_ASSET_ERR_REF);         // sampler 3 of 3
    EXPECT_STATUS(patched(img, "CHAN", 0, 0, 3, 2), FX_ASSET_ERR_REF);         // node 3 of 3
    EXPECT_STATUS(patched(img, "CHAN", 2, 0, 1, 2), FX_ASSET_ERR_ANIMATION);   // weights of a node without mesh
    EXPECT_STATUS(patched(img, "ANIM", 0, 12, 65536, 4), FX_ASSET_ERR_ANIMATION); // duration
    EXPECT_STATUS(patched(img, "ANIM", 0, 6, 4, 2), FX_ASSET_ERR_REF);         // 4 channels of 3
    EXPECT_STATUS(patched(img, "ANIM", 0, 8, 1, 2), FX_ASSET_ERR_REF);         // samplers 1..3 of 3
}

TEST(AssetReject, CamerasAndStrings)
{
    const Bytes &img = sample();
    EXPECT_STATUS(patched(img, "CAMR", 0, 4, 2, 1), FX_ASSET_ERR_VALUE);     // type
    EXPECT_STATUS(patched(img, "CAMR", 0, 8, 0, 4), FX_ASSET_ERR_VALUE);     // yfov 0
    EXPECT_STATUS(patched(img, "CAMR", 0, 16, 0, 4), FX_ASSET_ERR_VALUE);    // znear 0
    EXPECT_STATUS(patched(img, "CAMR", 0, 20, 6554, 4), FX_ASSET_ERR_VALUE); // zfar = znear
    EXPECT_STATUS(patched(img, "CAMR", 0, 20, 0, 4), FX_ASSET_OK);           // infinite far
    Bytes ortho = patched(img, "CAMR", 0, 4, 1, 1);
    EXPECT_STATUS(ortho, FX_ASSET_ERR_VALUE);                                // ymag (aspect) 0
    EXPECT_STATUS(patched(ortho, "CAMR", 0, 12, 65536, 4), FX_ASSET_OK);
    uint32_t strs = uint32_t(get(img, entry_pos(img, "STRS") + 8, 4));
    EXPECT_STATUS(patched(img, "NODE", 1, 0, strs, 4), FX_ASSET_ERR_STRING);
    EXPECT_STATUS(patched(img, "CAMR", 0, 0, 0xFFFFFFFEu, 4), FX_ASSET_ERR_STRING);
    EXPECT_STATUS(patched_blob(img, "STRS", strs - 1, 'x', 1), FX_ASSET_ERR_STRING); // unterminated
}
