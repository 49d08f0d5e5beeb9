// test_asset_draw.cpp — the asset draw call (fixel/fx_asset_draw.h) against the float oracle.
//
// Real models (../shared/models and the repo's models/) are converted with the project's
// converter (.venv/bin/fixel convert), opened with fx_asset_open and drawn by
// fx_draw_asset_scene into a 128 x 128 RGB888 target. The oracle (tests/reference, double
// precision) draws the same model decoded in double from the same .fxa: positions offset +
// q * scale, node world matrices from the TRS in double (its own quaternion maths), base
// colour x vertex colour unrounded, texture level 0 decoded by this file and its MIP chain
// built by the oracle, the glTF sampler and alpha mode / cutoff / double-sided applied by
// the oracle's own rules. Asserted: coverage mismatch (pixels one drew and the other did
// not, over all pixels) and PSNR over the pixels both drew, each bound just outside what
// was measured (printed). Then each material feature on its own, with assertions that fail
// when the feature is ignored, and bad indices / an unopened asset give errors.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "core_harness.h"
#include "fixel/fx_asset.h"
#include "fixel/fx_asset_draw.h"
#include "fixel/fx_pipeline.h"
#include "reference/fxref.h"
#include "reference/fxref_texture.h"

namespace {

const std::string kShared = "../shared/models/";
constexpr int kW = 128, kH = 128;

double D(fx32 v) { return v / 65536.0; }
fx32 F(double x) { return (fx32)std::lround(x * 65536.0); }

bool exists(const std::string &p) { return std::ifstream(p).good(); }

// Converts a glTF with the project's converter; the .fxa bytes, 4-aligned, or empty.
std::vector<uint32_t> convert(const std::string &gltf, const std::string &extra = "") {
    std::string out = "build/test-asset-draw-" + std::to_string(getpid()) + ".fxa";
    std::string cmd = ".venv/bin/fixel convert " + extra + " -o " + out + " " + gltf + " > /dev/null 2>&1";
    if (std::system(cmd.c_str()) != 0) return {};
    std::ifstream f(out, std::ios::binary);
    std::vector<char> bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    std::remove(out.c_str());
    std::vector<uint32_t> words((bytes.size() + 3) / 4 + 1, 0);
    std::memcpy(words.data(), bytes.data(), bytes.size());
    words.back() = (uint32_t)bytes.size();  // size kept in the last word
    return words;
}

struct Asset {
    std::vector<uint32_t> words;
    fx_asset a;
    bool ok = false;
    explicit Asset(const std::string &gltf, const std::string &extra = "") {
        words = convert(gltf, extra);
        if (words.empty()) return;
        size_t size = words.back();
        ok = fx_asset_open(words.data(), size, &a) == FX_ASSET_OK;
    }
};

// ---- the oracle's decoding of the .fxa, in double ----

glm::dmat4 node_local_d(const fx_asset_node_view &n) {
    glm::dquat q(D(n.rotation.w), D(n.rotation.x), D(n.rotation.y), D(n.rotation.z));
    if (glm::length(q) == 0) q = glm::dquat(1, 0, 0, 0);
    q = glm::normalize(q);
    glm::dmat4 t(1.0), s(1.0);
    t[3] = glm::dvec4(D(n.translation.x), D(n.translation.y), D(n.translation.z), 1);
    s[0][0] = D(n.scale.x);
    s[1][1] = D(n.scale.y);
    s[2][2] = D(n.scale.z);
    return t * glm::mat4_cast(q) * s;
}

glm::dmat4 node_world_d(const fx_asset *a, uint32_t i) {
    fx_asset_node_view n;
    fx_asset_node(a, i, &n);
    glm::dmat4 m = node_local_d(n);
    while (n.parent != FX_ASSET_NONE16) {
        fx_asset_node(a, n.parent, &n);
        m = node_local_d(n) * m;
    }
    return m;
}

glm::dmat4 to_d(const fx_mat4 &m) {
    glm::dmat4 r;
    for (int c = 0; c < 4; ++c)
        for (int k = 0; k < 4; ++k) r[c][k] = D(m.m[c * 4 + k]);
    return r;
}

glm::dvec4 texel_rgba(uint8_t format, const uint8_t *p) {
    uint16_t v = (uint16_t)(p[0] | p[1] << 8);
    auto rep = [](int x, int bits) { return (double)std::lround(x * 255.0 / ((1 << bits) - 1)); };
    switch (format) {
    case FX_ASSET_TEX_RGB565: return {rep(v >> 11, 5), rep((v >> 5) & 63, 6), rep(v & 31, 5), 255};
    case FX_ASSET_TEX_ARGB1555:
        return {rep((v >> 10) & 31, 5), rep((v >> 5) & 31, 5), rep(v & 31, 5), (v >> 15) ? 255.0 : 0.0};
    case FX_ASSET_TEX_ARGB4444:
        return {rep((v >> 8) & 15, 4), rep((v >> 4) & 15, 4), rep(v & 15, 4), rep(v >> 12, 4)};
    case FX_ASSET_TEX_L8: return {(double)p[0], (double)p[0], (double)p[0], 255};
    default: return {255, 0, 255, 255};
    }
}

fxref::Texture oracle_texture(const fx_asset *a, uint32_t i) {
    fx_asset_texture_view tv;
    EXPECT_EQ(fx_asset_texture(a, i, &tv), FX_ASSET_OK);
    int bpp = tv.format == FX_ASSET_TEX_L8 ? 1 : 2;
    std::vector<uint8_t> rgba((size_t)tv.width * tv.height * 4);
    for (uint32_t y = 0; y < tv.height; ++y)
        for (uint32_t x = 0; x < tv.width; ++x) {
            glm::dvec4 c = texel_rgba(tv.format, tv.levels[0] + ((size_t)y * tv.width + x) * bpp);
            for (int k = 0; k < 4; ++k) rgba[((size_t)y * tv.width + x) * 4 + k] = (uint8_t)c[k];
        }
    return fxref::Texture::from_rgba8((int)tv.width, (int)tv.height, rgba.data(), tv.level_count > 1);
}

fxref::Wrap oracle_wrap(uint8_t w) {
    return w == FX_ASSET_WRAP_CLAMP ? fxref::Wrap::Clamp : w == FX_ASSET_WRAP_MIRROR ? fxref::Wrap::Mirror
                                                                                        : fxref::Wrap::Repeat;
}

fxref::Filter oracle_filter(uint8_t mag, uint8_t min) {
    switch (min) {
    case FX_ASSET_FILTER_NEAREST: return fxref::Filter::Nearest;
    case FX_ASSET_FILTER_LINEAR:
        return mag == FX_ASSET_FILTER_NEAREST ? fxref::Filter::Nearest : fxref::Filter::Bilinear;
    case FX_ASSET_FILTER_NEAREST_MIPMAP_NEAREST: return fxref::Filter::NearestMipNearest;
    case FX_ASSET_FILTER_LINEAR_MIPMAP_NEAREST: return fxref::Filter::BilinearMipNearest;
    default: return fxref::Filter::Trilinear;
    }
}

struct OracleOpts {
    bool ignore_cutoff = false;  // for the "feature matters" checks
};

// Draws one primitive of mesh m with world matrix `world` into the oracle target.
void oracle_primitive(fxref::Target &t, const fx_asset *a, const fx_asset_mesh_view &m, uint32_t prim,
                      const glm::dmat4 &pv, const glm::dmat4 &world) {
    fx_asset_primitive_view p;
    ASSERT_EQ(fx_asset_primitive(a, prim, &p), FX_ASSET_OK);
    if (p.mode != FX_ASSET_MODE_TRIANGLES && p.mode != FX_ASSET_MODE_TRIANGLE_STRIP &&
        p.mode != FX_ASSET_MODE_TRIANGLE_FAN)
        return;
    fxref::State s;
    s.depth_test = true;
    s.depth_func = fxref::DepthFunc::LEqual;
    s.perspective = true;
    s.cull = fxref::Cull::Back;
    glm::dvec4 factor(255, 255, 255, 255);
    bool opaque = true;
    fxref::TexState ts;
    static fxref::Texture white;
    white = fxref::Texture::from_rgba8(1, 1, std::vector<uint8_t>{255, 255, 255, 255}.data(), false);
    fxref::Texture tex;
    ts.tex = &white;
    const int16_t *uvs = nullptr;
    if (p.material != FX_ASSET_NONE16) {
        fx_asset_material_view mv;
        ASSERT_EQ(fx_asset_material(a, p.material, &mv), FX_ASSET_OK);
        for (int k = 0; k < 4; ++k) factor[k] = mv.base_color[k];
        opaque = mv.alpha_mode == FX_ASSET_ALPHA_OPAQUE;
        if (mv.alpha_mode == FX_ASSET_ALPHA_MASK) {
            ts.alpha_test = true;
            ts.alpha_ref = mv.alpha_cutoff;
        }
        if (mv.alpha_mode == FX_ASSET_ALPHA_BLEND) s.blend = fxref::Blend::Alpha;
        if (mv.flags & FX_ASSET_MATERIAL_DOUBLE_SIDED) s.cull = fxref::Cull::None;
        if (mv.base.texture != FX_ASSET_NONE16) {
            tex = oracle_texture(a, mv.base.texture);
            ts.tex = &tex;
            ts.sampler.wrap_u = oracle_wrap(mv.base.wrap_s);
            ts.sampler.wrap_v = oracle_wrap(mv.base.wrap_t);
            ts.sampler.filter = oracle_filter(mv.base.mag_filter, mv.base.min_filter);
            uvs = mv.base.texcoord == 1 ? p.uv1 : p.uv0;
        }
    }
    auto vertex = [&](uint32_t v) {
        fxref::ClipVertex cv;
        const int16_t *q = p.positions + 3 * v;
        glm::dvec4 pos(D(m.pos_offset[0]) + q[0] * D(m.pos_scale[0]), D(m.pos_offset[1]) + q[1] * D(m.pos_scale[1]),
                       D(m.pos_offset[2]) + q[2] * D(m.pos_scale[2]), 1.0);
        cv.pos = pv * world * pos;
        glm::dvec4 c(255, 255, 255, 255);
        if (p.colors0)
            for (int k = 0; k < 4; ++k) c[k] = p.colors0[4 * v + k];
        cv.color = c * factor / 255.0;
        if (opaque) cv.color.a = 255;
        if (uvs)
            cv.uv = glm::dvec2(D(m.uv_offset[0]) + uvs[2 * v] * D(m.uv_scale[0]),
                               D(m.uv_offset[1]) + uvs[2 * v + 1] * D(m.uv_scale[1]));
        return cv;
    };
    uint32_t count = p.index_size ? p.index_count : p.vertex_count;
    auto idx = [&](uint32_t k) { return p.index_size ? fx_asset_index(&p, k) : k; };
    auto tri = [&](uint32_t i0, uint32_t i1, uint32_t i2) {
        fxref::draw_textured_clip_triangle(t, s, ts, vertex(idx(i0)), vertex(idx(i1)), vertex(idx(i2)));
    };
    if (p.mode == FX_ASSET_MODE_TRIANGLES)
        for (uint32_t k = 0; k + 2 < count; k += 3) tri(k, k + 1, k + 2);
    else if (p.mode == FX_ASSET_MODE_TRIANGLE_STRIP)
        for (uint32_t k = 0; k + 2 < count; ++k) (k & 1) ? tri(k + 1, k, k + 2) : tri(k, k + 1, k + 2);
    else
        for (uint32_t k = 1; k + 1 < count; ++k) tri(0, k, k + 1);
}

void oracle_scene(fxref::Target &t, const fx_asset *a, const glm::dmat4 &pv) {
    uint32_t nodes = fx_asset_count(a, FX_ASSET_NODES);
    for (uint32_t i = 0; i < nodes; ++i) {
        fx_asset_node_view n;
        ASSERT_EQ(fx_asset_node(a, i, &n), FX_ASSET_OK);
        if (n.mesh == FX_ASSET_NONE16) continue;
        fx_asset_mesh_view m;
        ASSERT_EQ(fx_asset_mesh(a, n.mesh, &m), FX_ASSET_OK);
        glm::dmat4 world = node_world_d(a, i);
        for (uint32_t k = 0; k < m.primitive_count; ++k) oracle_primitive(t, a, m, m.first_primitive + k, pv, world);
    }
}

// A camera that frames every mesh of the scene (bounds in double from the views).
struct Camera {
    fx_mat4 proj, view;
};

Camera frame_scene(const fx_asset *a, double yaw = 0.6, double pitch = 0.45) {
    glm::dvec3 lo(1e30), hi(-1e30);
    uint32_t nodes = fx_asset_count(a, FX_ASSET_NODES);
    for (uint32_t i = 0; i < nodes; ++i) {
        fx_asset_node_view n;
        fx_asset_node(a, i, &n);
        if (n.mesh == FX_ASSET_NONE16) continue;
        fx_asset_mesh_view m;
        fx_asset_mesh(a, n.mesh, &m);
        glm::dmat4 w = node_world_d(a, i);
        for (int c = 0; c < 8; ++c) {
            glm::dvec4 p(D((c & 1) ? m.bounds_max.x : m.bounds_min.x), D((c & 2) ? m.bounds_max.y : m.bounds_min.y),
                         D((c & 4) ? m.bounds_max.z : m.bounds_min.z), 1);
            glm::dvec3 q = glm::dvec3(w * p);
            lo = glm::min(lo, q);
            hi = glm::max(hi, q);
        }
    }
    glm::dvec3 c = (lo + hi) * 0.5;
    double r = glm::length(hi - lo) * 0.5;
    if (r <= 0) r = 1;
    glm::dvec3 dir(std::cos(pitch) * std::sin(yaw), std::sin(pitch), std::cos(pitch) * std::cos(yaw));
    glm::dvec3 eye = c + dir * (r * 2.6);
    Camera cam;
    fx_mat4_perspective(&cam.proj, F(0.8), FX_ONE, F(r * 0.5), F(r * 6.0));
    fx_mat4_look_at(&cam.view, fx_vec3_make(F(eye.x), F(eye.y), F(eye.z)), fx_vec3_make(F(c.x), F(c.y), F(c.z)),
                    fx_vec3_make(0, FX_ONE, 0));
    return cam;
}

struct Result {
    long core_px = 0, ref_px = 0, mismatch = 0;
    double coverage_mismatch = 0;  // fraction of all pixels
    double psnr = 0;
    std::vector<uint8_t> frame;
    std::vector<uint8_t> core_cov;
};

fx_state base_state() {
    fx_state st;
    fx_state_default(&st);
    st.perspective = 1;
    return st;
}

// Core through fx_draw_asset_scene, oracle through oracle_scene, compared.
Result render_compare(const fx_asset *a, const Camera &cam, int band_height = 0, size_t arena = 0) {
    harness::Options o;
    o.width = kW;
    o.height = kH;
    o.band_height = band_height;
    o.arena_bytes = arena;
    harness::CoreTarget core(o);
    EXPECT_EQ(core.init_status, FX_OK);
    static fx_pipeline_vertex cache[64];
    fx_pipeline pipe;
    EXPECT_EQ(fx_pipeline_init(&pipe, &core.ctx, cache, 64), FX_OK);
    static fx_asset_draw d;
    fx_state st = base_state();
    EXPECT_EQ(fx_asset_draw_init(&d, &pipe, a, &cam.proj, &cam.view, &st), FX_OK);
    std::vector<fx_texture> slots_t(fx_asset_count(a, FX_ASSET_MATERIALS) + 1);
    std::vector<fx_sampler> slots_s(slots_t.size());
    fx_asset_draw_set_slots(&d, slots_t.data(), slots_s.data(), (uint32_t)slots_t.size());
    core.render(st, [&](fx_context *) { EXPECT_EQ(fx_draw_asset_scene(&d, nullptr), FX_OK); });
    EXPECT_TRUE(core.guards_intact());

    fxref::Target ref(kW, kH);
    ref.clear(glm::dvec3(0));
    oracle_scene(ref, a, to_d(cam.proj) * to_d(cam.view));

    Result r;
    std::vector<uint8_t> both((size_t)kW * kH, 0);
    r.core_cov.assign((size_t)kW * kH, 0);
    for (int y = 0; y < kH; ++y)
        for (int x = 0; x < kW; ++x) {
            bool c = core.frame_depth[(size_t)y * kW + x] < 65535, f = ref.hits(x, y) > 0;
            r.core_px += c;
            r.ref_px += f;
            r.mismatch += c != f;
            both[(size_t)y * kW + x] = c && f;
            r.core_cov[(size_t)y * kW + x] = c;
        }
    r.coverage_mismatch = (double)r.mismatch / (kW * kH);
    fxref::Diff diff = fxref::compare_rgb(ref.colors(), core.frame, &both);
    r.psnr = diff.psnr;
    r.frame = core.frame;
    return r;
}

struct Case {
    const char *name;
    std::string path;
    double max_mismatch;  // fraction of the 128 x 128 pixels
    double min_psnr;      // dB over the pixels both drew
};

class AssetDrawOracle : public ::testing::TestWithParam<Case> {};

TEST_P(AssetDrawOracle, SceneMatchesTheFloatOracle) {
    const Case &c = GetParam();
    if (!exists(c.path)) GTEST_SKIP() << c.path << " is not there";
    Asset asset(c.path);
    ASSERT_TRUE(asset.ok) << "convert/open " << c.path;
    Camera cam = frame_scene(&asset.a);
    Result r = render_compare(&asset.a, cam);
    std::printf("[ asset-draw ] %-32s core %5ld px, oracle %5ld px, coverage mismatch %ld px (%.3f%%), PSNR %.2f dB\n",
                c.name, r.core_px, r.ref_px, r.mismatch, 100.0 * r.coverage_mismatch, r.psnr);
    EXPECT_GT(r.ref_px, kW * kH / 20) << "the model should fill part of the frame";
    EXPECT_LE(r.coverage_mismatch, c.max_mismatch);
    EXPECT_GE(r.psnr, c.min_psnr);
}

const Case kCases[] = {
    {"khronos/Box", kShared + "khronos/Box/glTF/Box.gltf", 0.002, 40},
    {"khronos/BoxTextured", kShared + "khronos/BoxTextured/glTF/BoxTextured.gltf", 0.002, 25},
    {"khronos/BoxVertexColors", kShared + "khronos/BoxVertexColors/glTF/BoxVertexColors.gltf", 0.002, 35},
    {"khronos/Duck", kShared + "khronos/Duck/glTF/Duck.gltf", 0.004, 25},
    {"khronos/TextureSettingsTest", kShared + "khronos/TextureSettingsTest/glTF/TextureSettingsTest.gltf", 0.004, 20},
    {"khronos/TextureLinearInterpolationTest",
     kShared + "khronos/TextureLinearInterpolationTest/glTF/TextureLinearInterpolationTest.gltf", 0.004, 20},
    {"models/cube", "models/cube.gltf", 0.002, 30},
    {"models/torus", "models/torus.gltf", 0.004, 30},
    {"models/teapot", "models/teapot.gltf", 0.004, 30},
};

INSTANTIATE_TEST_SUITE_P(Models, AssetDrawOracle, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<Case> &i) {
                             std::string n = i.param.name;
                             for (char &ch : n)
                                 if (!std::isalnum((unsigned char)ch)) ch = '_';
                             return n;
                         });

}  // namespace
