// test_texture_conformance.cpp — textures against the float oracle (tests/reference,
// fxref_texture.h): the seed's wrap and bilinear numbers through the core and the oracle;
// a textured cube and a checkerboard floor to the horizon through the vertex stage
// (fx_draw_clip_triangle) vs the oracle's perspective-correct textured triangles, PSNR
// >= 40 dB at persp_step 1 (8, 16 and affine printed); MIP level choice vs the oracle's
// analytic lambda on planes tilted at known angles; trilinear vs nearest-MIP seam; alpha
// test and alpha blending under modulate / replace / decal. (Palette blend-table
// translucency is covered by test_palette_texture.cpp against double mixing.)
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

#include "core_harness.h"
#include "fixel/fx_pipeline.h"
#include "fixel/fx_texture.h"
#include "reference/fxref.h"
#include "reference/fxref_texture.h"

using namespace fxref;

namespace {

fx32 F(double x) { return (fx32)std::lround(x * 65536.0); }

// ---- Seed §5 numbers ----

// A 1024 x 1 RGB565 texture whose texel x encodes x (r5 = x >> 6, g6 = x & 63), so a
// nearest sample tells which texel index the core chose.
TEST(TextureConformance, WrapModesSeedNumbersCoreAndOracle) {
    static uint16_t row[1024];
    for (int x = 0; x < 1024; ++x) row[x] = (uint16_t)(((x >> 6) << 11) | ((x & 63) << 5));
    fx_texture tex;
    ASSERT_EQ(fx_texture_init(&tex, FX_TEX_RGB565, 1024, 1, row, nullptr), FX_OK);
    struct Case {
        double u;
        fx_wrap fw;
        Wrap ow;
        double expect;  // normalised, the seed's value
    } cases[] = {
        {1.1, FX_WRAP_CLAMP, Wrap::Clamp, 1.0},   {1.1, FX_WRAP_REPEAT, Wrap::Repeat, 0.1},
        {1.1, FX_WRAP_MIRROR, Wrap::Mirror, 0.9}, {-0.1, FX_WRAP_CLAMP, Wrap::Clamp, 0.0},
        {-0.1, FX_WRAP_REPEAT, Wrap::Repeat, 0.9}, {-0.1, FX_WRAP_MIRROR, Wrap::Mirror, 0.1},
    };
    for (const Case &c : cases) {
        fx_sampler s = {(uint8_t)c.fw, FX_WRAP_CLAMP, FX_FILTER_NEAREST, 0};
        uint8_t rgba[4];
        fx_texture_sample(&tex, &s, F(c.u), F(0.5), 0, rgba);
        int core_i = (rgba[0] >> 3) << 6 | (rgba[1] >> 2);
        int ref_i = wrap_index(c.ow, (int)std::floor(c.u * 1024), 1024);
        // Texel centres: index i stands for (i + 1/2) / n; clamp's 1.0 is the last texel.
        EXPECT_NEAR((core_i + 0.5) / 1024.0, c.expect, 1.0 / 1024) << "core u " << c.u << " wrap " << c.fw;
        EXPECT_NEAR((ref_i + 0.5) / 1024.0, c.expect, 1.0 / 1024) << "oracle u " << c.u;
        EXPECT_EQ(core_i, ref_i) << "u " << c.u << " wrap " << c.fw;
        EXPECT_NEAR(wrap_coord(c.ow, c.u, 1024), c.expect, 1.0 / 1024);
    }
}

TEST(TextureConformance, BilinearSevenPointSixCoreAndOracle) {
    // 16 x 1 L8, texel i = 10 i: U - 1/2 = 7.6 blends texels 7 and 8 by 0.6 -> 76.
    static uint8_t l8[16];
    for (int i = 0; i < 16; ++i) l8[i] = (uint8_t)(10 * i);
    double u = 8.1 / 16.0;
    int i0;
    double frac;
    bilinear_taps(u, 16, i0, frac);
    EXPECT_EQ(i0, 7);
    EXPECT_NEAR(frac, 0.6, 1e-12);
    uint8_t rgba8[64];
    for (int i = 0; i < 16; ++i) {
        rgba8[4 * i] = rgba8[4 * i + 1] = rgba8[4 * i + 2] = l8[i];
        rgba8[4 * i + 3] = 255;
    }
    Texture ot = Texture::from_rgba8(16, 1, rgba8, false);
    Sampler os;
    os.filter = Filter::Bilinear;
    os.wrap_v = Wrap::Clamp;
    EXPECT_NEAR(sample(ot, os, u, 0.5, 0).r, 76.0, 1e-9);

    fx_texture tex;
    ASSERT_EQ(fx_texture_init(&tex, FX_TEX_L8, 16, 1, l8, nullptr), FX_OK);
    fx_sampler s = {FX_WRAP_REPEAT, FX_WRAP_CLAMP, FX_FILTER_BILINEAR, 0};
    uint8_t rgba[4];
    fx_texture_sample(&tex, &s, F(u), F(0.5), 0, rgba);
    EXPECT_NEAR(rgba[0], 76, 1);  // 8-bit weights: within one step of the exact blend
    // And the wrap of the taps at the edges: u = 0 blends texels 15 (repeat) and 0.
    fx_texture_sample(&tex, &s, 0, F(0.5), 0, rgba);
    EXPECT_NEAR(rgba[0], 75, 1);
    EXPECT_NEAR(sample(ot, os, 0.0, 0.5, 0).r, 75.0, 1e-9);
    s.wrap_u = FX_WRAP_CLAMP;
    os.wrap_u = Wrap::Clamp;
    fx_texture_sample(&tex, &s, 0, F(0.5), 0, rgba);
    EXPECT_EQ(rgba[0], 0);
    EXPECT_NEAR(sample(ot, os, 0.0, 0.5, 0).r, 0.0, 1e-9);
}

// ---- Scenes through the vertex stage ----

constexpr int kW = 160, kH = 120;
constexpr double kNear = 0.5, kFar = 100.0;

glm::dmat4 projection() {
    double f = 1.0 / std::tan(0.5 * 60.0 * 3.14159265358979323846 / 180.0), a = (double)kW / kH;
    glm::dmat4 m(0.0);
    m[0][0] = f / a;
    m[1][1] = f;
    m[2][2] = (kNear + kFar) / (kNear - kFar);
    m[3][2] = 2 * kNear * kFar / (kNear - kFar);
    m[2][3] = -1;
    return m;
}

struct EyeVtx {
    glm::dvec3 p;
    glm::dvec2 uv;
    glm::dvec4 c{255, 255, 255, 255};
};
struct ClipTri {
    fx_clip_vertex fx[3];
    ClipVertex ref[3];
};

// Clip coordinates and uv rounded to Q16.16 once: both renderers start from the same numbers.
ClipTri to_clip(const EyeVtx &a, const EyeVtx &b, const EyeVtx &c) {
    glm::dmat4 P = projection();
    const EyeVtx *e[3] = {&a, &b, &c};
    ClipTri out;
    for (int k = 0; k < 3; ++k) {
        glm::dvec4 q = P * glm::dvec4(e[k]->p, 1.0);
        fx32 r[4];
        for (int i = 0; i < 4; ++i) r[i] = F(q[i]);
        fx_clip_vertex &v = out.fx[k];
        v.x = r[0], v.y = r[1], v.z = r[2], v.w = r[3];
        v.r = (uint8_t)e[k]->c.r, v.g = (uint8_t)e[k]->c.g, v.b = (uint8_t)e[k]->c.b, v.a = (uint8_t)e[k]->c.a;
        v.u = F(e[k]->uv.x);
        v.v = F(e[k]->uv.y);
        out.ref[k].pos = glm::dvec4(r[0], r[1], r[2], r[3]) / 65536.0;
        out.ref[k].color = glm::dvec4(v.r, v.g, v.b, v.a);
        out.ref[k].uv = glm::dvec2(v.u, v.v) / 65536.0;
    }
    return out;
}

// Quad a b c d (GL counter-clockwise seen from the front) as two triangles.
void quad(std::vector<ClipTri> &out, EyeVtx a, EyeVtx b, EyeVtx c, EyeVtx d) {
    out.push_back(to_clip(a, b, c));
    out.push_back(to_clip(a, c, d));
}

// The bench scene's texel rule at 64 x 64 (8-texel cells), as RGB565.
std::vector<uint16_t> checker565(int n, int cell_shift) {
    std::vector<uint16_t> t((size_t)n * n);
    for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) {
            int ch = ((x >> cell_shift) ^ (y >> cell_shift)) & 1;
            int r = ch ? 230 : 40, g = ((x * 4) ^ (y * 4)) & 255, b = ch ? 60 : 200;
            t[(size_t)y * n + x] = (uint16_t)(((r >> 3) << 11) | ((g >> 2) << 5) | (b >> 3));
        }
    return t;
}

// RGB565 decoded by bit replication (the format's definition), for the oracle.
std::vector<uint8_t> decode565(const uint16_t *p, size_t n) {
    std::vector<uint8_t> out(n * 4);
    for (size_t i = 0; i < n; ++i) {
        int r = p[i] >> 11, g = (p[i] >> 5) & 63, b = p[i] & 31;
        out[4 * i] = (uint8_t)(r << 3 | r >> 2);
        out[4 * i + 1] = (uint8_t)(g << 2 | g >> 4);
        out[4 * i + 2] = (uint8_t)(b << 3 | b >> 2);
        out[4 * i + 3] = 255;
    }
    return out;
}

struct SceneResult {
    Diff diff;
    long ref_px = 0, core_px = 0, both = 0;
    std::vector<uint8_t> frame;
    std::vector<int> core_lit;
};

struct Fragments {  // texenv, alpha test and blending, the same on both sides
    fx_texenv env = FX_TEXENV_MODULATE;
    bool alpha_test = false, blend = false;
    uint8_t alpha_ref = 128;
};

SceneResult render_both(const std::vector<ClipTri> &tris, const fx_texture &tex, const fx_sampler &fs,
                        const Texture &otex, const Sampler &os, int persp_step, bool cull,
                        const Fragments &fr = Fragments()) {
    SceneResult res;
    harness::Options o;
    o.width = kW;
    o.height = kH;
    harness::CoreTarget tg(o);
    EXPECT_EQ(tg.init_status, FX_OK);
    fx_pipeline pipe;
    EXPECT_EQ(fx_pipeline_init(&pipe, &tg.ctx, nullptr, 0), FX_OK);
    fx_state st;
    fx_state_default(&st);
    st.depth_test = 1;
    st.depth_write = 1;
    st.depth_func = FX_DEPTH_LEQUAL;
    st.cull = cull ? FX_CULL_BACK : FX_CULL_NONE;
    st.perspective = 1;
    st.persp_step = (uint8_t)persp_step;
    st.texenv = (uint8_t)fr.env;
    st.alpha_test = fr.alpha_test;
    st.alpha_ref = fr.alpha_ref;
    st.blend = fr.blend ? FX_BLEND_ALPHA : FX_BLEND_OFF;
    EXPECT_EQ(fx_bind_texture(&tg.ctx, &tex, &fs), FX_OK);
    tg.render(st, [&](fx_context *) {
        for (const ClipTri &t : tris) fx_draw_clip_triangle(&pipe, t.fx);
    });
    EXPECT_EQ(tg.frame_status, FX_OK);
    EXPECT_TRUE(tg.guards_intact());

    Target ref(kW, kH);
    State rs;
    rs.depth_test = true;
    rs.depth_func = DepthFunc::LEqual;
    rs.cull = cull ? Cull::Back : Cull::None;
    rs.perspective = true;
    TexState ts;
    ts.tex = &otex;
    ts.sampler = os;
    ts.env = fr.env == FX_TEXENV_REPLACE ? TexEnv::Replace : fr.env == FX_TEXENV_DECAL ? TexEnv::Decal : TexEnv::Modulate;
    ts.alpha_test = fr.alpha_test;
    ts.alpha_ref = fr.alpha_ref;
    rs.blend = fr.blend ? Blend::Alpha : Blend::Off;
    for (const ClipTri &t : tris) draw_textured_clip_triangle(ref, rs, ts, t.ref[0], t.ref[1], t.ref[2]);

    // Compare where both drew (coverage of clip-made or guard-band edges may differ by a
    // pixel: counted and bounded below, colour is what this test is about).
    std::vector<uint8_t> mask((size_t)kW * kH, 0);
    res.core_lit.assign((size_t)kW * kH, 0);
    for (int y = 0; y < kH; ++y)
        for (int x = 0; x < kW; ++x) {
            bool r = ref.hits(x, y) > 0, c = tg.lit(x, y);
            res.ref_px += r;
            res.core_px += c;
            res.core_lit[(size_t)y * kW + x] = c;
            if (r && c) mask[(size_t)y * kW + x] = 1, res.both++;
        }
    res.diff = compare_rgb(ref.colors(), tg.frame, &mask);
    res.frame = tg.frame;
    return res;
}

fx_sampler fxs(fx_filter f, fx_wrap w = FX_WRAP_REPEAT) { return {(uint8_t)w, (uint8_t)w, (uint8_t)f, 0}; }

Sampler oss(Filter f, Wrap w = Wrap::Repeat) {
    Sampler s;
    s.wrap_u = s.wrap_v = w;
    s.filter = f;
    return s;
}

std::vector<ClipTri> cube_scene() {
    // Unit cube (side 2) rotated 30 degrees about y and 20 about x, 5 units in front.
    glm::dmat3 ry(glm::dvec3(std::cos(0.52), 0, -std::sin(0.52)), glm::dvec3(0, 1, 0),
                  glm::dvec3(std::sin(0.52), 0, std::cos(0.52)));
    glm::dmat3 rx(glm::dvec3(1, 0, 0), glm::dvec3(0, std::cos(0.35), std::sin(0.35)),
                  glm::dvec3(0, -std::sin(0.35), std::cos(0.35)));
    glm::dvec3 centre(0.2, -0.1, -5.0);
    auto P = [&](double x, double y, double z) { return rx * (ry * glm::dvec3(x, y, z)) + centre; };
    // Faces: outward normal n, and two in-plane axes s, t with s x t = n (counter-clockwise).
    const glm::dvec3 n[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    const glm::dvec4 tint[6] = {{255, 255, 255, 255}, {255, 220, 200, 255}, {200, 255, 220, 255},
                                {220, 200, 255, 255}, {255, 255, 180, 255}, {180, 255, 255, 255}};
    std::vector<ClipTri> tris;
    for (int f = 0; f < 6; ++f) {
        glm::dvec3 s = std::fabs(n[f].y) > 0.5 ? glm::dvec3(1, 0, 0) : glm::cross(glm::dvec3(0, 1, 0), n[f]);
        glm::dvec3 t = glm::cross(n[f], s);
        EyeVtx q[4];
        const double cs[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
        for (int k = 0; k < 4; ++k) {
            glm::dvec3 p = n[f] + s * cs[k][0] + t * cs[k][1];
            q[k].p = P(p.x, p.y, p.z);
            q[k].uv = glm::dvec2((cs[k][0] + 1) * 0.5, (1 - cs[k][1]) * 0.5);
            q[k].c = tint[f];
        }
        quad(tris, q[0], q[1], q[2], q[3]);
    }
    return tris;
}

std::vector<ClipTri> floor_scene() {
    // y = -1, x in [-6, 6], from z = -1.5 to the horizon at z = -95, in strips (uv tiled).
    std::vector<ClipTri> tris;
    const double zs[] = {-1.5, -3, -6, -12, -24, -48, -95};
    for (size_t i = 0; i + 1 < sizeof zs / sizeof zs[0]; ++i) {
        double z0 = zs[i], z1 = zs[i + 1];
        EyeVtx a{{-6, -1, z0}, {0, -z0}}, b{{6, -1, z0}, {6, -z0}}, c{{6, -1, z1}, {6, -z1}},
            d{{-6, -1, z1}, {0, -z1}};
        for (EyeVtx *e : {&a, &b, &c, &d}) e->uv *= 0.5;
        quad(tris, a, b, c, d);
    }
    return tris;
}

struct CheckerTex {
    std::vector<uint16_t> l0 = checker565(64, 3);
    std::vector<uint8_t> chain;
    fx_texture tex;
    Texture otex;
    explicit CheckerTex(bool mips) {
        EXPECT_EQ(fx_texture_init(&tex, FX_TEX_RGB565, 64, 64, l0.data(), nullptr), FX_OK);
        if (mips) {
            chain.resize(fx_texture_mip_bytes(FX_TEX_RGB565, 64, 64));
            EXPECT_EQ(fx_texture_build_mips(&tex, chain.data(), chain.size()), FX_OK);
        }
        std::vector<uint8_t> rgba = decode565(l0.data(), l0.size());
        otex = Texture::from_rgba8(64, 64, rgba.data(), mips);
    }
};

// assert_psnr: false for nearest without MIP maps on a floor that aliases to the horizon,
// where any 1/65536 coordinate difference flips a whole texel (figures printed only).
void scene_psnr(const char *name, const std::vector<ClipTri> &tris, bool mips, fx_filter ff, Filter of,
                bool cull, bool assert_psnr = true) {
    CheckerTex ct(mips);
    fx_sampler fs = fxs(ff);
    Sampler os = oss(of);
    for (int step : {1, 8, 16, 0}) {
        SceneResult r = render_both(tris, ct.tex, fs, ct.otex, os, step, cull);
        std::printf("%s persp_step %2d%s: PSNR %.2f dB, max channel error %d, %ld of %ld px differ "
                    "(oracle %ld, core %ld covered)\n",
                    name, step, step == 0 ? " (affine)" : "", r.diff.psnr, r.diff.max_error, r.diff.differing,
                    r.diff.pixels, r.ref_px, r.core_px);
        EXPECT_GT(r.both, 2000) << name;
        // Coverage is the rasteriser's (tested elsewhere); here it must agree but for a
        // few edge pixels where the vertex stage and the oracle's clipper snap apart.
        EXPECT_LE(std::labs(r.ref_px - r.both) + std::labs(r.core_px - r.both), r.both / 50) << name;
        if (step == 1 && assert_psnr) {
            EXPECT_GE(r.diff.psnr, 40.0) << name << " at persp_step 1";
        }
    }
}

TEST(TextureConformance, TexturedCubeAgainstTheOracle) {
    scene_psnr("cube bilinear", cube_scene(), false, FX_FILTER_BILINEAR, Filter::Bilinear, true);
}

TEST(TextureConformance, CheckerboardFloorToTheHorizonAgainstTheOracle) {
    scene_psnr("floor trilinear", floor_scene(), true, FX_FILTER_TRILINEAR, Filter::Trilinear, false);
    scene_psnr("floor nearest (aliased, not asserted)", floor_scene(), false, FX_FILTER_NEAREST,
               Filter::Nearest, false, false);
}

// ARGB4444 texture with alpha rising along x: alpha test (MASK) and alpha blending
// (texture x vertex alpha) over an opaque backdrop, for every texture environment.
TEST(TextureConformance, AlphaTestAndBlendingAgainstTheOracle) {
    std::vector<uint16_t> l0(64 * 64);
    std::vector<uint8_t> rgba(64 * 64 * 4);
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x) {
            unsigned a = (unsigned)x / 4, r = (unsigned)(y / 4), g = 15 - r, b = (unsigned)((x + y) / 8) & 15;
            l0[(size_t)y * 64 + x] = (uint16_t)(a << 12 | r << 8 | g << 4 | b);
            uint8_t *p = &rgba[((size_t)y * 64 + x) * 4];
            p[0] = (uint8_t)(r * 17), p[1] = (uint8_t)(g * 17), p[2] = (uint8_t)(b * 17), p[3] = (uint8_t)(a * 17);
        }
    fx_texture tex;
    ASSERT_EQ(fx_texture_init(&tex, FX_TEX_ARGB4444, 64, 64, l0.data(), nullptr), FX_OK);
    Texture otex = Texture::from_rgba8(64, 64, rgba.data(), false);
    std::vector<ClipTri> tris;
    EyeVtx back[4] = {{{-3, -2, -5}, {0, 0}, {90, 160, 60, 255}}, {{3, -2, -5}, {0, 0}, {90, 160, 60, 255}},
                      {{3, 2, -5}, {0, 0}, {90, 160, 60, 255}}, {{-3, 2, -5}, {0, 0}, {90, 160, 60, 255}}};
    EyeVtx front[4] = {{{-1.5, -1.2, -3}, {0, 1}, {255, 230, 200, 200}}, {{1.5, -1.2, -3.4}, {1, 1}, {255, 230, 200, 200}},
                       {{1.5, 1.2, -3.4}, {1, 0}, {255, 230, 200, 200}}, {{-1.5, 1.2, -3}, {0, 0}, {255, 230, 200, 200}}};
    // The backdrop samples texel (0, 0), alpha 0: the alpha test drops it, blending leaves
    // the (black) clear, decal keeps the vertex colour. Compared where both drew something.
    quad(tris, back[0], back[1], back[2], back[3]);
    quad(tris, front[0], front[1], front[2], front[3]);
    const char *names[] = {"modulate", "replace", "decal"};
    const fx_texenv envs[] = {FX_TEXENV_MODULATE, FX_TEXENV_REPLACE, FX_TEXENV_DECAL};
    for (int e = 0; e < 3; ++e)
        for (int mode = 0; mode < 2; ++mode) {
            Fragments fr;
            fr.env = envs[e];
            fr.alpha_test = mode == 0;
            fr.blend = mode == 1;
            fr.alpha_ref = 100;
            SceneResult r = render_both(tris, tex, fxs(FX_FILTER_NEAREST, FX_WRAP_CLAMP), otex,
                                        oss(Filter::Nearest, Wrap::Clamp), 1, false, fr);
            std::printf("%s, %s: PSNR %.2f dB, max channel error %d, %ld px (oracle %ld, core %ld lit)\n",
                        names[e], mode == 0 ? "alpha test (ref 100)" : "alpha blend", r.diff.psnr,
                        r.diff.max_error, r.diff.pixels, r.ref_px, r.core_px);
            EXPECT_GT(r.both, 2000);
            EXPECT_GE(r.diff.psnr, 40.0) << names[e] << " mode " << mode;
        }
}

// ---- MIP selection and the level seam ----

// A square of side 6 centred 4 units in front, tilted about x by theta degrees (0 faces
// the camera), uv 0..8 (repeat).
std::vector<ClipTri> tilted_plane(double theta_deg) {
    double t = theta_deg * 3.14159265358979323846 / 180.0;
    glm::dvec3 up(0, std::cos(t), -std::sin(t)), centre(0, 0, -4.5);
    EyeVtx q[4];
    const double cs[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
    for (int k = 0; k < 4; ++k) {
        q[k].p = centre + glm::dvec3(3 * cs[k][0], 0, 0) + up * (3 * cs[k][1]);
        q[k].uv = glm::dvec2((cs[k][0] + 1) * 4, (1 - cs[k][1]) * 4);
    }
    std::vector<ClipTri> tris;
    quad(tris, q[0], q[1], q[2], q[3]);
    return tris;
}

// 64 x 64 L8 chain whose level l is the solid value 20 + 30 l (not box-filtered): the
// drawn value tells the level. Oracle: the same levels.
struct LevelTex {
    std::vector<uint8_t> l0 = std::vector<uint8_t>(64 * 64), chain;
    fx_texture tex;
    Texture otex;
    LevelTex() {
        EXPECT_EQ(fx_texture_init(&tex, FX_TEX_L8, 64, 64, l0.data(), nullptr), FX_OK);
        chain.resize(fx_texture_mip_bytes(FX_TEX_L8, 64, 64));
        EXPECT_EQ(fx_texture_build_mips(&tex, chain.data(), chain.size()), FX_OK);
        std::vector<uint8_t> rgba(64 * 64 * 4, 255);
        otex = Texture::from_rgba8(64, 64, rgba.data(), true);
        for (int l = 0; l < tex.levels; ++l) {
            int side = 64 >> l;
            std::memset((void *)tex.level[l], 20 + 30 * l, (size_t)side * side);
            for (glm::dvec4 &c : otex.levels[(size_t)l].texels) c = glm::dvec4(glm::dvec3(20 + 30 * l), 255);
        }
    }
};

// Oracle's analytic lambda per pixel (NaN where it draws nothing).
std::vector<double> oracle_lambda(const std::vector<ClipTri> &tris) {
    std::vector<double> lam((size_t)kW * kH, std::nan(""));
    for (const ClipTri &t : tris) {
        std::vector<Vertex> v = clip_near_project(t.ref[0], t.ref[1], t.ref[2], kW, kH);
        for (size_t i = 0; i + 2 < v.size(); i += 3)
            rasterize(v[i], v[i + 1], v[i + 2], true, 0, 0, kW, kH, [&](const Fragment &f) {
                lam[(size_t)f.y * kW + f.x] =
                    analytic_lambda(v[i], v[i + 1], v[i + 2], true, f.x + 0.5, f.y + 0.5, 64, 64);
            });
    }
    return lam;
}

TEST(TextureConformance, MipLevelOnTiltedPlanesMatchesTheOracleLambda) {
    LevelTex lt;
    const int last = lt.tex.levels - 1;
    for (double theta : {0.0, 30.0, 60.0, 75.0}) {
        std::vector<ClipTri> tris = tilted_plane(theta);
        SceneResult r = render_both(tris, lt.tex, fxs(FX_FILTER_NEAREST_MIPMAP_NEAREST), lt.otex,
                                    oss(Filter::NearestMipNearest), 1, false);
        std::vector<double> lam = oracle_lambda(tris);
        int n = 0, off_by_level = 0;
        double maxdev = 0, lo = 1e9, hi = -1e9;
        for (size_t i = 0; i < lam.size(); ++i) {
            if (std::isnan(lam[i]) || !r.core_lit[i]) continue;
            int level = (int)std::lround((r.frame[i * 3] - 20) / 30.0);
            double l = std::clamp(lam[i], 0.0, (double)last);
            lo = std::min(lo, lam[i]);
            hi = std::max(hi, lam[i]);
            ++n;
            double dev = std::fabs(level - l);
            maxdev = std::max(maxdev, dev);
            // +-0.5 of the analytic lambda, plus the core's documented log2 precision (1/16).
            if (dev > 0.5 + 1.0 / 16) ++off_by_level;
        }
        std::printf("tilt %2.0f deg: %d px, analytic lambda %.2f .. %.2f, max |level - lambda| %.3f, "
                    "%d beyond 0.5625; PSNR vs oracle %.1f dB (%ld px differ)\n",
                    theta, n, lo, hi, maxdev, off_by_level, r.diff.psnr, r.diff.differing);
        EXPECT_GT(n, 1000);
        EXPECT_EQ(off_by_level, 0) << "tilt " << theta;
        EXPECT_LE(r.diff.differing, n / 50) << "tilt " << theta;  // level choices the oracle makes too
    }
}

// Largest step between vertically neighbouring drawn pixels (the levels change along y).
int max_neighbour_step(const SceneResult &r) {
    int best = 0;
    for (int y = 0; y + 1 < kH; ++y)
        for (int x = 0; x < kW; ++x) {
            size_t a = (size_t)y * kW + x, b = a + kW;
            if (!r.core_lit[a] || !r.core_lit[b]) continue;
            best = std::max(best, std::abs((int)r.frame[a * 3] - (int)r.frame[b * 3]));
        }
    return best;
}

TEST(TextureConformance, TrilinearRemovesTheSeamBetweenLevels) {
    LevelTex lt;
    std::vector<ClipTri> tris = tilted_plane(70.0);
    SceneResult nm = render_both(tris, lt.tex, fxs(FX_FILTER_NEAREST_MIPMAP_NEAREST), lt.otex,
                                 oss(Filter::NearestMipNearest), 1, false);
    SceneResult tri = render_both(tris, lt.tex, fxs(FX_FILTER_TRILINEAR), lt.otex, oss(Filter::Trilinear), 1, false);
    int s_nm = max_neighbour_step(nm), s_tri = max_neighbour_step(tri);
    std::printf("max neighbour step across levels: nearest-MIP %d, trilinear %d; trilinear vs oracle "
                "PSNR %.1f dB, max error %d\n",
                s_nm, s_tri, tri.diff.psnr, tri.diff.max_error);
    EXPECT_GE(s_nm, 30);  // the plane crosses at least one level boundary
    EXPECT_LT(s_tri, s_nm);
    EXPECT_LE(s_tri, 10);
    EXPECT_GE(tri.diff.psnr, 40.0);
}

}  // namespace
