// The .fxa loader on valid input: CRC-32, fx_asset_open on the sample model, and every view
// decoding exactly what test_asset_builder.h wrote, pointing into the caller's buffer.
#include <gtest/gtest.h>

#include <random>
#include <set>

#include "fixel/fx_asset.h"
#include "fixel/fx_crc32.h"
#include "fixel/fx_pipeline.h"
#include "test_asset_builder.h"

using namespace fxa_test;

namespace {

// Bitwise CRC-32 (the definition, one bit at a time) as the reference for the table.
uint32_t crc_bitwise(const uint8_t *p, size_t n)
{
    uint32_t c = 0xFFFFFFFFu;
    for (size_t i = 0; i < n; i++) {
        c ^= p[i];
        for (int k = 0; k < 8; k++)
            c = (c & 1u) ? (c >> 1) ^ 0xEDB88320u : c >> 1;
    }
    return ~c;
}

bool inside(const void *p, const Bytes &img, size_t bytes)
{
    const uint8_t *q = static_cast<const uint8_t *>(p);
    return q >= img.data() && q + bytes <= img.data() + img.size();
}

fx_asset open_ok(const Bytes &img)
{
    fx_asset a;
    fx_asset_status st = fx_asset_open(img.data(), img.size(), &a);
    EXPECT_EQ(st, FX_ASSET_OK) << fx_asset_strerror(st);
    return a;
}

} // namespace

TEST(AssetCrc, KnownValues)
{
    EXPECT_EQ(fx_crc32(0, "123456789", 9), 0xCBF43926u);
    EXPECT_EQ(fx_crc32(0, "", 0), 0u);
    EXPECT_EQ(fx_crc32(0, "a", 1), 0xE8B7BE43u); // zlib.crc32(b"a")
    EXPECT_EQ(fx_crc32(0, "The quick brown fox jumps over the lazy dog", 43), 0x414FA339u);
}

TEST(AssetCrc, MatchesBitwiseDefinitionAndChains)
{
    std::mt19937 rng(5);
    for (int trial = 0; trial < 50; trial++) {
        Bytes d(rng() % 3000);
        for (auto &x : d)
            x = uint8_t(rng());
        uint32_t whole = fx_crc32(0, d.data(), d.size());
        ASSERT_EQ(whole, crc_bitwise(d.data(), d.size()));
        size_t cut = d.empty() ? 0 : rng() % d.size();
        ASSERT_EQ(fx_crc32(fx_crc32(0, d.data(), cut), d.data() + cut, d.size() - cut), whole);
    }
}

TEST(AssetOpen, SampleCounts)
{
    Bytes img = sample_image();
    fx_asset a = open_ok(img);
    EXPECT_EQ(a.bytes, img.data());
    EXPECT_EQ(a.total_size, img.size());
    EXPECT_EQ(a.version_major, 1);
    EXPECT_EQ(a.version_minor, 0);
    EXPECT_EQ(fx_asset_count(&a, FX_ASSET_MESHES), 1u);
    EXPECT_EQ(fx_asset_count(&a, FX_ASSET_PRIMITIVES), 2u);
    EXPECT_EQ(fx_asset_count(&a, FX_ASSET_MORPH_TARGETS), 1u);
    EXPECT_EQ(fx_asset_count(&a, FX_ASSET_MATERIALS), 2u);
    EXPECT_EQ(fx_asset_count(&a, FX_ASSET_TEXTURES), 2u);
    EXPECT_EQ(fx_asset_count(&a, FX_ASSET_PALETTES), 1u);
    EXPECT_EQ(fx_asset_count(&a, FX_ASSET_COLORMAPS), 1u);
    EXPECT_EQ(fx_asset_count(&a, FX_ASSET_BLEND_TABLES), 1u);
    EXPECT_EQ(fx_asset_count(&a, FX_ASSET_NODES), 3u);
    EXPECT_EQ(fx_asset_count(&a, FX_ASSET_SKINS), 1u);
    EXPECT_EQ(fx_asset_count(&a, FX_ASSET_ANIMATIONS), 1u);
    EXPECT_EQ(fx_asset_count(&a, FX_ASSET_CHANNELS), 3u);
    EXPECT_EQ(fx_asset_count(&a, FX_ASSET_SAMPLERS), 3u);
    EXPECT_EQ(fx_asset_count(&a, FX_ASSET_CAMERAS), 1u);
    EXPECT_EQ(fx_asset_count(&a, FX_ASSET_KIND_COUNT), 0u);
    EXPECT_EQ(fx_asset_count(nullptr, FX_ASSET_MESHES), 0u);
}

TEST(AssetOpen, MeshAndPrimitiveViewsDecodeExactly)
{
    SampleSpec sp;
    Bytes img = sample_image(nullptr, sp);
    fx_asset a = open_ok(img);
    fx_asset_mesh_view m;
    ASSERT_EQ(fx_asset_mesh(&a, 0, &m), FX_ASSET_OK);
    EXPECT_STREQ(m.name, "arm");
    EXPECT_EQ(m.first_primitive, 0u);
    EXPECT_EQ(m.primitive_count, 2u);
    EXPECT_EQ(m.bounds_min.x, -1000000);
    EXPECT_EQ(m.bounds_max.z, 1000000);
    fx_asset_primitive_view p;
    ASSERT_EQ(fx_asset_primitive(&a, 0, &p), FX_ASSET_OK);
    EXPECT_EQ(p.mode, FX_ASSET_MODE_TRIANGLES);
    EXPECT_EQ(p.index_size, 2);
    EXPECT_EQ(p.vertex_count, 4u);
    EXPECT_EQ(p.index_count, 6u);
    EXPECT_EQ(p.material, 0);
    EXPECT_EQ(p.target_count, 1u);
    ASSERT_NE(p.positions, nullptr);
    ASSERT_NE(p.normals, nullptr);
    ASSERT_NE(p.uv0, nullptr);
    ASSERT_NE(p.colors0, nullptr);
    ASSERT_NE(p.joints0, nullptr);
    ASSERT_NE(p.weights0, nullptr);
    ASSERT_NE(p.indices16, nullptr);
    EXPECT_EQ(p.indices32, nullptr);
    // Zero-copy: every stream lies in the caller's buffer, 4-aligned.
    EXPECT_TRUE(inside(p.positions, img, 4 * 6));
    EXPECT_TRUE(inside(p.indices16, img, 6 * 2));
    EXPECT_TRUE(inside(p.weights0, img, 4 * 4));
    EXPECT_EQ(reinterpret_cast<uintptr_t>(p.positions) % 4, 0u);
    for (uint32_t v = 0; v < 4; v++) {
        fx_vec3 pos = fx_asset_position(&m, &p, v);
        EXPECT_EQ(pos.x, sp.pos_offset[0] + sp.q[3 * v] * sp.pos_scale[0]);
        EXPECT_EQ(pos.y, sp.pos_offset[1] + sp.q[3 * v + 1] * sp.pos_scale[1]);
        EXPECT_EQ(pos.z, sp.pos_offset[2] + sp.q[3 * v + 2] * sp.pos_scale[2]);
    }
    for (uint32_t k = 0; k < 6; k++)
        EXPECT_EQ(fx_asset_index(&p, k), sp.tri[k]);
    EXPECT_EQ(p.normals[1], 127);
    EXPECT_EQ(p.normals[4 * 2 + 2], -127);
    fx_vec2 uv = fx_asset_uv(&m, &p, 0);
    EXPECT_EQ(uv.x, 0);
    EXPECT_EQ(uv.y, 0);
    uv = fx_asset_uv(&m, &p, 1);
    EXPECT_EQ(uv.x, 65535);
    EXPECT_EQ(p.colors0[3 * 4 + 3], 4);
    EXPECT_EQ(p.weights0[4 * 3 + 3], 63);
    for (uint32_t v = 0; v < 4; v++)
        EXPECT_EQ(p.weights0[4 * v] + p.weights0[4 * v + 1] + p.weights0[4 * v + 2] + p.weights0[4 * v + 3], 255);

    ASSERT_EQ(fx_asset_primitive(&a, 1, &p), FX_ASSET_OK);
    EXPECT_EQ(p.mode, FX_ASSET_MODE_LINE_STRIP);
    EXPECT_EQ(p.index_size, 4);
    EXPECT_EQ(p.indices16, nullptr);
    ASSERT_NE(p.indices32, nullptr);
    EXPECT_EQ(p.normals, nullptr);
    EXPECT_EQ(p.uv0, nullptr);
    EXPECT_EQ(p.material, 1);
    for (uint32_t k = 0; k < 5; k++)
        EXPECT_EQ(fx_asset_index(&p, k), sp.strip[k]);
    fx_vec2 none = fx_asset_uv(&m, &p, 0);
    EXPECT_EQ(none.x, 0);

    fx_asset_morph_view mt;
    ASSERT_EQ(fx_asset_morph_target(&a, 0, &mt), FX_ASSET_OK);
    EXPECT_STREQ(mt.name, "smile");
    EXPECT_EQ(mt.default_weight, 16384);
    ASSERT_NE(mt.positions, nullptr);
    EXPECT_EQ(mt.positions[11], 12);
    EXPECT_EQ(mt.normals, nullptr);
    EXPECT_EQ(mt.delta_scale[2], 4);
}

TEST(AssetOpen, MaterialTexturePaletteViews)
{
    Bytes img = sample_image();
    fx_asset a = open_ok(img);
    fx_asset_material_view m;
    ASSERT_EQ(fx_asset_material(&a, 0, &m), FX_ASSET_OK);
    EXPECT_STREQ(m.name, "skin");
    EXPECT_EQ(m.base_color[1], 200);
    EXPECT_EQ(m.base.texture, 0);
    EXPECT_EQ(m.base.wrap_s, FX_ASSET_WRAP_REPEAT);
    EXPECT_EQ(m.base.wrap_t, FX_ASSET_WRAP_MIRROR);
    EXPECT_EQ(m.base.mag_filter, FX_ASSET_FILTER_LINEAR);
    EXPECT_EQ(m.base.min_filter, FX_ASSET_FILTER_LINEAR_MIPMAP_LINEAR);
    EXPECT_EQ(m.emissive_texture.texture, FX_ASSET_NONE16);
    EXPECT_EQ(m.emissive[2], 30);
    EXPECT_EQ(m.alpha_mode, FX_ASSET_ALPHA_MASK);
    EXPECT_EQ(m.alpha_cutoff, 128);
    EXPECT_EQ(m.flags, FX_ASSET_MATERIAL_DOUBLE_SIDED);
    EXPECT_EQ(m.roughness, 200);
    EXPECT_EQ(m.colormap, FX_ASSET_NONE16);
    ASSERT_EQ(fx_asset_material(&a, 1, &m), FX_ASSET_OK);
    EXPECT_EQ(m.name, nullptr);
    EXPECT_EQ(m.alpha_mode, FX_ASSET_ALPHA_BLEND);
    EXPECT_EQ(m.base.wrap_s, FX_ASSET_WRAP_CLAMP);
    EXPECT_EQ(m.base.wrap_t, FX_ASSET_WRAP_CLAMP);
    EXPECT_EQ(m.flags, FX_ASSET_MATERIAL_UNLIT);
    EXPECT_EQ(m.colormap, 0);
    EXPECT_EQ(m.blend_table, 0);

    fx_asset_texture_view t;
    ASSERT_EQ(fx_asset_texture(&a, 0, &t), FX_ASSET_OK);
    EXPECT_STREQ(t.name, "checker");
    EXPECT_EQ(t.format, FX_ASSET_TEX_RGB565);
    EXPECT_EQ(t.width, 4u);
    EXPECT_EQ(t.height, 2u);
    EXPECT_EQ(t.level_count, 3);
    EXPECT_EQ(t.palette, FX_ASSET_NONE16);
    uint32_t w = 0, h = 0;
    EXPECT_EQ(fx_asset_texture_level_bytes(&t, 0, &w, &h), 16u);
    EXPECT_EQ(w, 4u);
    EXPECT_EQ(fx_asset_texture_level_bytes(&t, 1, &w, &h), 4u);
    EXPECT_EQ(h, 1u);
    EXPECT_EQ(fx_asset_texture_level_bytes(&t, 2, &w, &h), 2u);
    EXPECT_EQ(w, 1u);
    EXPECT_EQ(fx_asset_texture_level_bytes(&t, 3, &w, &h), 0u);
    const uint16_t *l0 = reinterpret_cast<const uint16_t *>(t.levels[0]);
    EXPECT_EQ(l0[0], 0xF800);
    EXPECT_EQ(l0[3], 0xFFFF);
    EXPECT_EQ(reinterpret_cast<const uint16_t *>(t.levels[2])[0], 0x9ABC);
    EXPECT_EQ(t.levels[3], nullptr);
    EXPECT_TRUE(inside(t.levels[1], img, 4));

    ASSERT_EQ(fx_asset_texture(&a, 1, &t), FX_ASSET_OK);
    EXPECT_EQ(t.format, FX_ASSET_TEX_I4);
    EXPECT_EQ(t.palette, 0);
    EXPECT_EQ(fx_asset_texture_level_bytes(&t, 0, &w, &h), 2u);
    EXPECT_EQ(fx_asset_texture_level_bytes(&t, 1, &w, &h), 1u);
    EXPECT_EQ(t.levels[0][1], 0xF3);

    fx_asset_palette_view pv;
    ASSERT_EQ(fx_asset_palette(&a, 0, &pv), FX_ASSET_OK);
    EXPECT_STREQ(pv.name, "pal16");
    EXPECT_EQ(pv.count, 16u);
    EXPECT_EQ(pv.rgb[47], 235);
    fx_asset_colormap_view cv;
    ASSERT_EQ(fx_asset_colormap(&a, 0, &cv), FX_ASSET_OK);
    EXPECT_EQ(cv.rows, 4);
    EXPECT_EQ(cv.kind, FX_ASSET_CMAP_LIGHT);
    EXPECT_EQ(cv.data[3 * 256 + 15], 15);
    EXPECT_EQ(cv.data[1 * 256 + 15], 5);
    fx_asset_blend_view bv;
    ASSERT_EQ(fx_asset_blend_table(&a, 0, &bv), FX_ASSET_OK);
    EXPECT_STREQ(bv.name, "half");
    EXPECT_EQ(bv.alpha, 128);
    EXPECT_EQ(bv.data[15 * 256 + 13], 14);
    EXPECT_TRUE(inside(bv.data, img, 65536));
}

TEST(AssetOpen, NodesSkinsAnimationsCameras)
{
    Bytes img = sample_image();
    fx_asset a = open_ok(img);
    fx_asset_node_view n;
    ASSERT_EQ(fx_asset_node(&a, 2, &n), FX_ASSET_OK);
    EXPECT_STREQ(n.name, "bone2");
    EXPECT_EQ(n.parent, 1);
    EXPECT_EQ(n.mesh, FX_ASSET_NONE16);
    EXPECT_EQ(n.camera, 0);
    EXPECT_EQ(n.translation.y, 131072);
    EXPECT_EQ(n.translation.z, -5);
    EXPECT_EQ(n.rotation.w, 65536);
    EXPECT_EQ(n.scale.x, 65536);
    ASSERT_EQ(fx_asset_node(&a, 0, &n), FX_ASSET_OK);
    EXPECT_EQ(n.parent, FX_ASSET_NONE16);
    EXPECT_EQ(n.mesh, 0);
    EXPECT_EQ(n.skin, 0);

    fx_asset_skin_view s;
    ASSERT_EQ(fx_asset_skin(&a, 0, &s), FX_ASSET_OK);
    EXPECT_STREQ(s.name, "rig");
    EXPECT_EQ(s.joint_count, 2u);
    EXPECT_EQ(s.skeleton, 1);
    EXPECT_EQ(s.joints[0], 1);
    EXPECT_EQ(s.joints[1], 2);
    fx_mat4 ibm;
    fx_asset_skin_inverse_bind(&s, 1, &ibm);
    EXPECT_EQ(ibm.m[0], FX_ONE);
    EXPECT_EQ(ibm.m[5], FX_ONE);
    EXPECT_EQ(ibm.m[10], FX_ONE);
    EXPECT_EQ(ibm.m[15], FX_ONE);
    EXPECT_EQ(ibm.m[3 * 4 + 1], -2 * 65536); // column 3 row 1 of joint 1
    EXPECT_EQ(ibm.m[3], 0);
    fx_asset_skin_view none = s;
    none.inverse_bind = nullptr;
    fx_asset_skin_inverse_bind(&none, 0, &ibm);
    EXPECT_EQ(ibm.m[13], 0);
    EXPECT_EQ(ibm.m[5], FX_ONE);

    fx_asset_animation_view an;
    ASSERT_EQ(fx_asset_animation(&a, 0, &an), FX_ASSET_OK);
    EXPECT_STREQ(an.name, "wave");
    EXPECT_EQ(an.channel_count, 3u);
    EXPECT_EQ(an.duration, 65536 + 32768);
    fx_asset_channel_view c;
    ASSERT_EQ(fx_asset_channel(&a, 0, 1, &c), FX_ASSET_OK);
    EXPECT_EQ(c.node, 2);
    EXPECT_EQ(c.path, FX_ASSET_PATH_TRANSLATION);
    EXPECT_EQ(c.sampler, 1u);
    EXPECT_EQ(fx_asset_channel(&a, 0, 3, &c), FX_ASSET_ERR_REF);
    EXPECT_EQ(fx_asset_channel(&a, 1, 0, &c), FX_ASSET_ERR_REF);
    fx_asset_sampler_view sv;
    ASSERT_EQ(fx_asset_sampler(&a, 0, &sv), FX_ASSET_OK);
    EXPECT_EQ(sv.interpolation, FX_ASSET_INTERP_LINEAR);
    EXPECT_EQ(sv.components, 4);
    EXPECT_EQ(sv.key_count, 3u);
    EXPECT_EQ(sv.times[1], 32768);
    EXPECT_EQ(sv.values[2 * 4 + 2], 65536);
    ASSERT_EQ(fx_asset_sampler(&a, 2, &sv), FX_ASSET_OK);
    EXPECT_EQ(sv.interpolation, FX_ASSET_INTERP_CUBICSPLINE);
    EXPECT_EQ(sv.values[4], 65536); // key 1: in-tangent, value, out-tangent

    fx_asset_camera_view cam;
    ASSERT_EQ(fx_asset_camera(&a, 0, &cam), FX_ASSET_OK);
    EXPECT_STREQ(cam.name, "eye");
    EXPECT_EQ(cam.type, FX_ASSET_CAMERA_PERSPECTIVE);
    EXPECT_EQ(cam.yfov_or_xmag, 68629);
    EXPECT_EQ(cam.zfar, 6553600);
}

TEST(AssetOpen, ViewsRejectBadIndexAndNull)
{
    Bytes img = sample_image();
    fx_asset a = open_ok(img);
    fx_asset_mesh_view m;
    m.primitive_count = 77;
    EXPECT_EQ(fx_asset_mesh(&a, 1, &m), FX_ASSET_ERR_REF);
    EXPECT_EQ(m.primitive_count, 0u); // zeroed
    EXPECT_EQ(fx_asset_mesh(nullptr, 0, &m), FX_ASSET_ERR_ARG);
    EXPECT_EQ(fx_asset_mesh(&a, 0, nullptr), FX_ASSET_ERR_ARG);
    fx_asset_camera_view c;
    EXPECT_EQ(fx_asset_camera(&a, 1, &c), FX_ASSET_ERR_REF);
    fx_asset_node_view n;
    EXPECT_EQ(fx_asset_node(&a, 0xFFFFFFFFu, &n), FX_ASSET_ERR_REF);
    EXPECT_EQ(fx_asset_name(&a, 0), std::string(""));
    EXPECT_EQ(fx_asset_name(&a, FX_ASSET_NONE32), nullptr);
}

TEST(AssetOpen, RamEstimateFollowsTheSpec)
{
    Bytes img = sample_image();
    fx_asset a = open_ok(img);
    // fx_asset + 3 world matrices + 3 animated TRS + 2 skin matrices + 10 cache slots.
    uint32_t expect = uint32_t(sizeof(fx_asset) + 3 * sizeof(fx_mat4) + 3 * 40 + 2 * sizeof(fx_mat4) +
                               10 * sizeof(fx_pipeline_vertex));
    EXPECT_EQ(fx_asset_ram_bytes(&a, 10), expect);
    EXPECT_EQ(fx_asset_ram_bytes(nullptr, 10), 0u);
}

TEST(AssetOpen, EmptyAssetAndTrailingBytes)
{
    FxaBuilder b;
    Bytes img = b.build();
    EXPECT_EQ(img.size(), 32u);
    fx_asset a = open_ok(img);
    EXPECT_EQ(fx_asset_count(&a, FX_ASSET_MESHES), 0u);
    fx_asset_mesh_view m;
    EXPECT_EQ(fx_asset_mesh(&a, 0, &m), FX_ASSET_ERR_REF);
    // Bytes after total_size (flash padding) are ignored.
    Bytes padded = sample_image();
    padded.resize(padded.size() + 100, 0xFF);
    open_ok(padded);
}

TEST(AssetOpen, ForwardCompatibleMinorVersion)
{
    // A newer minor: larger header, larger table entries, longer records, an unknown
    // optional section — a 1.0 reader reads what it knows.
    FxaBuilder b;
    sample_image(&b);
    b.minor = 7;
    b.header_size = 48;
    b.entry_size = 32;
    for (auto &s : b.sections)
        if (s.type == "NODE") {
            Bytes wide;
            for (uint32_t i = 0; i < s.count; i++) {
                wide.insert(wide.end(), s.data.begin() + i * 56, s.data.begin() + (i + 1) * 56);
                wide.insert(wide.end(), 8, 0xEE); // an appended field
            }
            s.data = wide;
            s.item = 64;
        }
    Section extra;
    extra.type = "XTRA";
    extra.data = Bytes(40, 7);
    extra.count = 10;
    extra.item = 4;
    extra.align = 64;
    b.sections.push_back(extra);
    Bytes img = b.build();
    fx_asset a = open_ok(img);
    EXPECT_EQ(a.version_minor, 7);
    EXPECT_EQ(a.section[FX_ASSET_NODES].stride, 64u);
    fx_asset_node_view n;
    ASSERT_EQ(fx_asset_node(&a, 2, &n), FX_ASSET_OK);
    EXPECT_STREQ(n.name, "bone2");
    EXPECT_EQ(n.parent, 1);
    fx_asset_mesh_view m;
    ASSERT_EQ(fx_asset_mesh(&a, 0, &m), FX_ASSET_OK);
    EXPECT_STREQ(m.name, "arm");
}

TEST(AssetOpen, SkipCrcFlag)
{
    Bytes img = sample_image();
    img[8] ^= 1;
    fx_asset a;
    EXPECT_EQ(fx_asset_open(img.data(), img.size(), &a), FX_ASSET_ERR_CRC);
    EXPECT_EQ(a.bytes, nullptr); // zeroed on failure
    EXPECT_EQ(fx_asset_open_flags(img.data(), img.size(), FX_ASSET_OPEN_SKIP_CRC, &a), FX_ASSET_OK);
    EXPECT_EQ(fx_asset_count(&a, FX_ASSET_NODES), 3u);
}

TEST(AssetOpen, StrerrorNamesEveryStatus)
{
    std::set<std::string> seen;
    for (int s = 0; s >= FX_ASSET_STATUS_MIN; s--) {
        const char *t = fx_asset_strerror(static_cast<fx_asset_status>(s));
        ASSERT_NE(t, nullptr);
        EXPECT_GT(std::string(t).size(), 1u);
        seen.insert(t);
    }
    EXPECT_EQ(seen.size(), size_t(1 - FX_ASSET_STATUS_MIN));
    EXPECT_STREQ(fx_asset_strerror(static_cast<fx_asset_status>(-99)), "unknown fx_asset status");
    EXPECT_STREQ(fx_asset_strerror(static_cast<fx_asset_status>(1)), "unknown fx_asset status");
}
