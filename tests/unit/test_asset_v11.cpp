// The fields .fxa 1.1 appends (docs/asset-format.md 2.3 uv1, 2.5 the occlusion and
// metallic-roughness slots, uv1_slots, transform_slots, occlusion_strength, normal_scale,
// transforms): a 1.1 asset opens and its views show them; a 1.0 asset (48-byte MATL,
// 48-byte PRIM) still opens and shows their defaults; each rule on a new field, broken in one
// byte (CRC fixed up), gives its own error code.
#include <gtest/gtest.h>

#include "fixel/fx_asset.h"
#include "test_asset_builder.h"

using namespace fxa_test;

namespace {

fx_asset_status open_status(const Bytes &img)
{
    fx_asset a;
    return fx_asset_open(img.data(), img.size(), &a);
}

const Bytes &image()
{
    static const Bytes img = sample_v11_image();
    return img;
}

} // namespace

TEST(AssetV11, OpensAndTheViewsShowTheNewFields)
{
    fx_asset a;
    ASSERT_EQ(fx_asset_open(image().data(), image().size(), &a), FX_ASSET_OK);
    EXPECT_EQ(a.version_minor, 1u);
    fx_asset_primitive_view p;
    ASSERT_EQ(fx_asset_primitive(&a, 0, &p), FX_ASSET_OK);
    ASSERT_NE(p.uv1, nullptr);
    EXPECT_EQ(p.uv1[0], 5);
    EXPECT_EQ(p.uv1[7], 12);
    EXPECT_EQ(p.uv0[2], 1);
    fx_asset_material_view m;
    ASSERT_EQ(fx_asset_material(&a, 0, &m), FX_ASSET_OK);
    EXPECT_EQ(m.base.texture, 0u);
    EXPECT_EQ(m.base.texcoord, 1u);
    EXPECT_EQ(m.base.has_transform, 1u);
    EXPECT_EQ(m.base.transform_offset[0], 16384);
    EXPECT_EQ(m.base.transform_offset[1], -8192);
    EXPECT_EQ(m.base.transform_rotation, 102944);
    EXPECT_EQ(m.base.transform_scale[0], 131072);
    EXPECT_EQ(m.base.transform_scale[1], 32768);
    EXPECT_EQ(m.occlusion_texture.texture, 0u);
    EXPECT_EQ(m.occlusion_texture.texcoord, 0u);
    EXPECT_EQ(m.occlusion_texture.has_transform, 0u);
    EXPECT_EQ(m.occlusion_texture.transform_scale[0], 65536);
    EXPECT_EQ(m.metallic_roughness_texture.texture, FX_ASSET_NONE16);
    EXPECT_EQ(m.occlusion_strength, 128u);
    EXPECT_EQ(m.normal_scale, 32768);
}

TEST(AssetV11, A10AssetShowsTheDefaults)
{
    const Bytes img = sample_image();
    ASSERT_EQ(get(img, 6, 2), 0u);  // the builder's sample is a 1.0 file
    fx_asset a;
    ASSERT_EQ(fx_asset_open(img.data(), img.size(), &a), FX_ASSET_OK);
    fx_asset_primitive_view p;
    ASSERT_EQ(fx_asset_primitive(&a, 0, &p), FX_ASSET_OK);
    EXPECT_NE(p.uv0, nullptr);
    EXPECT_EQ(p.uv1, nullptr);
    fx_asset_material_view m;
    ASSERT_EQ(fx_asset_material(&a, 0, &m), FX_ASSET_OK);
    EXPECT_EQ(m.base.texture, 0u);
    EXPECT_EQ(m.base.texcoord, 0u);
    EXPECT_EQ(m.base.has_transform, 0u);
    EXPECT_EQ(m.base.transform_scale[1], 65536);
    EXPECT_EQ(m.occlusion_texture.texture, FX_ASSET_NONE16);
    EXPECT_EQ(m.metallic_roughness_texture.texture, FX_ASSET_NONE16);
    EXPECT_EQ(m.occlusion_strength, 255u);
    EXPECT_EQ(m.normal_scale, 65536);
}

TEST(AssetV11, Uv1MayBeAbsent)
{
    Bytes img = image();
    ASSERT_EQ(open_status(img), FX_ASSET_OK);
    // A 1.1 PRIM section whose uv1 is NONE is valid too.
    EXPECT_EQ(open_status(patched(img, "PRIM", 0, 48, NONE32, 4)), FX_ASSET_OK);
}

TEST(AssetV11, EachNewFieldRuleHasItsCode)
{
    const Bytes &img = image();
    ASSERT_EQ(open_status(img), FX_ASSET_OK);
    // PRIM uv1: beyond VTXD, misaligned.
    EXPECT_EQ(open_status(patched(img, "PRIM", 0, 48, 0x10000, 4)), FX_ASSET_ERR_BOUNDS);
    EXPECT_EQ(open_status(patched(img, "PRIM", 0, 48, 2, 4)), FX_ASSET_ERR_ALIGN);
    // The new slots: texture reference, texcoord field (always 0), wrap bits.
    EXPECT_EQ(open_status(patched(img, "MATL", 0, 48, 7, 2)), FX_ASSET_ERR_REF);
    EXPECT_EQ(open_status(patched(img, "MATL", 0, 56, 3, 2)), FX_ASSET_ERR_REF);
    EXPECT_EQ(open_status(patched(img, "MATL", 0, 50, 1, 1)), FX_ASSET_ERR_VALUE);
    EXPECT_EQ(open_status(patched(img, "MATL", 0, 59, 0x30, 1)), FX_ASSET_ERR_VALUE);
    // uv1_slots / transform_slots: bits 5..7, or a bit for a slot without a texture.
    EXPECT_EQ(open_status(patched(img, "MATL", 0, 64, 0x21, 1)), FX_ASSET_ERR_VALUE);
    EXPECT_EQ(open_status(patched(img, "MATL", 0, 65, 0x81, 1)), FX_ASSET_ERR_VALUE);
    EXPECT_EQ(open_status(patched(img, "MATL", 0, 64, 0x03, 1)), FX_ASSET_ERR_VALUE); // emissive: none
    EXPECT_EQ(open_status(patched(img, "MATL", 0, 65, 0x11, 1)), FX_ASSET_ERR_VALUE); // m-r: none
    EXPECT_EQ(open_status(patched(img, "MATL", 0, 64, 0x09, 1)), FX_ASSET_OK);        // occlusion: has one
    // A slot without the transform bit holds the identity.
    EXPECT_EQ(open_status(patched(img, "MATL", 0, 72 + 20 * 3 + 8, 1, 4)), FX_ASSET_ERR_VALUE);
    EXPECT_EQ(open_status(patched(img, "MATL", 0, 72 + 20 * 4 + 16, 65535, 4)), FX_ASSET_ERR_VALUE);
    EXPECT_EQ(open_status(patched(img, "MATL", 0, 65, 0x00, 1)), FX_ASSET_ERR_VALUE); // slot 0 not identity
    // With the bit, any transform; occlusion_strength and normal_scale take any value.
    EXPECT_EQ(open_status(patched(img, "MATL", 0, 72 + 8, 0xFFFFFFFFu, 4)), FX_ASSET_OK);
    EXPECT_EQ(open_status(patched(img, "MATL", 0, 66, 0, 1)), FX_ASSET_OK);
    // A 1.0 reader's view of the same bytes: MATL records of 48 (shorter stride) ignore them.
    Bytes short_matl = patched_entry(img, "MATL", 16, 48, 2);
    short_matl = patched_entry(short_matl, "MATL", 8, 48, 4);
    EXPECT_EQ(open_status(short_matl), FX_ASSET_OK);
}
