// test_texture_raster.cpp — textured triangles through the span loops: the specialised
// loops equal the generic (reference-sampler) loop bit for bit; texel coordinates against
// the exact perspective formula in double (N = 1 exact, 8 / 16 / affine measured and
// bounded); an aligned quad equals fx_texture_sample per pixel; alpha test (glTF MASK)
// and blending with texture x vertex alpha; MIP level choice on planes tilted at known
// angles against the analytic lambda.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

#include "fixel/fx_texture.h"
#include "unit/raster_util.h"

namespace {

fx32 F(double x) { return (fx32)std::lround(x * 65536.0); }

struct Vtx {
    double x, y, w, u, v;
    uint8_t r = 255, g = 255, b = 255, a = 255;
};
using Tri = std::array<Vtx, 3>;

fx_raster_vertex toV(const Vtx &p) {
    fx_raster_vertex v = rt::V((int32_t)std::lround(p.x * 16), (int32_t)std::lround(p.y * 16), p.r,
                               p.g, p.b, p.a, 0, F(p.w));
    v.u = F(p.u);
    v.v = F(p.v);
    return v;
}

// Exact perspective-correct (u, v) at pixel centre (px, py) of a triangle (snapped
// positions), and whether the pixel is covered.
bool exact_uv(const Tri &t, int px, int py, double x, double y, double &u, double &v) {
    fx_raster_vertex a = toV(t[0]), b = toV(t[1]), c = toV(t[2]);
    if (!rt::covers(a, b, c, px, py))
        return false;
    double X[3] = {a.x / 16.0, b.x / 16.0, c.x / 16.0}, Y[3] = {a.y / 16.0, b.y / 16.0, c.y / 16.0};
    double area = (X[1] - X[0]) * (Y[2] - Y[0]) - (X[2] - X[0]) * (Y[1] - Y[0]);
    double l1 = ((x - X[0]) * (Y[2] - Y[0]) - (X[2] - X[0]) * (y - Y[0])) / area;
    double l2 = ((X[1] - X[0]) * (y - Y[0]) - (x - X[0]) * (Y[1] - Y[0])) / area;
    double l0 = 1 - l1 - l2, L[3] = {l0, l1, l2};
    double q = 0, uq = 0, vq = 0;
    for (int i = 0; i < 3; i++) {
        double w = t[i].w;
        q += L[i] / w;
        uq += L[i] * t[i].u / w;
        vq += L[i] * t[i].v / w;
    }
    u = uq / q;
    v = vq / q;
    return true;
}

constexpr int W = 128, H = 128;

struct Render {
    rt::Target tg{W, H, H, FX_FMT_RGB565_LE};
    std::vector<uint16_t> px;
    void run(const std::vector<Tri> &tris, const fx_texture *tex, const fx_sampler *s,
             const fx_state &st) {
        fx_set_state(&tg.ctx, &st);
        fx_set_clear_color(&tg.ctx, 10, 20, 30);
        EXPECT_EQ(fx_bind_texture(&tg.ctx, tex, s), FX_OK);
        tg.run([&](fx_context *ctx) {
            for (const Tri &t : tris) {
                fx_raster_vertex a = toV(t[0]), b = toV(t[1]), c = toV(t[2]);
                fx_raster_triangle(ctx, &a, &b, &c);
            }
        });
        px.resize(W * H);
        for (int y = 0; y < H; y++)
            for (int x = 0; x < W; x++)
                px[y * W + x] = tg.px16(x, y);
        EXPECT_TRUE(tg.guards_ok());
    }
};

fx_state state(int persp_step, int env = FX_TEXENV_REPLACE) {
    fx_state st;
    fx_state_default(&st);
    st.depth_test = 0;
    st.persp_step = (uint8_t)persp_step;
    st.texenv = (uint8_t)env;
    return st;
}

fx_sampler sampler(int filter, int wrap = FX_WRAP_REPEAT, int reference = 0) {
    fx_sampler s{};
    s.wrap_u = s.wrap_v = (uint8_t)wrap;
    s.filter = (uint8_t)filter;
    s.mag_filter = (uint8_t)(filter & 1);  // one filter: GL's behaviour of earlier versions
    s.reference = (uint8_t)reference;
    return s;
}

// A unit quad tilted by theta about the horizontal axis, seen by a pinhole camera
// (focal f px, centre of the 128 x 128 frame), u and v repeating `rep` times across it.
std::vector<Tri> tilted_quad(double theta_deg, double rep, double D = 3.0, double f = 60.0) {
    double th = theta_deg * M_PI / 180;
    auto P = [&](double s, double t) {
        double X = s, Y = t * std::cos(th), Z = -D - t * std::sin(th);
        Vtx p;
        p.x = 64 + f * X / -Z;
        p.y = 64 - f * Y / -Z;
        p.w = -Z;
        p.u = (s + 1) / 2 * rep;
        p.v = (1 - t) / 2 * rep;
        return p;
    };
    Vtx a = P(-1, -1), b = P(1, -1), c = P(1, 1), d = P(-1, 1);
    return {Tri{a, b, c}, Tri{a, c, d}};
}

// 32 x 32 RGB565 texture whose texel (x, y) is r5 = x, g6 = 2 y: the pixel tells the texel.
struct CodeTexture {
    uint16_t t[32 * 32];
    fx_texture tex{};
    CodeTexture() {
        for (int y = 0; y < 32; y++)
            for (int x = 0; x < 32; x++)
                t[y * 32 + x] = (uint16_t)((x << 11) | ((2 * y) << 5) | 7);
        EXPECT_EQ(fx_texture_init(&tex, FX_TEX_RGB565, 32, 32, t, nullptr), FX_OK);
    }
};

int wrap32(int i) { return ((i % 32) + 32) % 32; }
int cdist(int a, int b) {  // distance on the 32-periodic axis
    int d = std::abs(a - b) % 32;
    return d > 16 ? 32 - d : d;
}

}  // namespace

TEST(TextureRaster, SpecialisedLoopsEqualTheReferenceLoop) {
    CodeTexture ct;
    int tested = 0;
    // filter pairs (mag x 2 + min): nearest / nearest (the anchor's specialised loops),
    // linear / linear, and the two mixed ones (their lambda picks the filter per triangle
    // or run; mag LINEAR + min NEAREST must not take the nearest loops)
    for (int pair : {0, 3, 2, 1})
        for (int step : {0, 1, 8, 16})
            for (int env : {FX_TEXENV_MODULATE, FX_TEXENV_REPLACE})
                for (int blend : {FX_BLEND_OFF, FX_BLEND_ALPHA})
                    for (int depth : {0, 1})
                        for (int wrap : {FX_WRAP_REPEAT, FX_WRAP_CLAMP, FX_WRAP_MIRROR}) {
                            auto tris = tilted_quad(60, 2.5);
                            for (Tri &t : tris)
                                for (int k = 0; k < 3; k++)
                                    t[k].r = (uint8_t)(80 + 60 * k), t[k].a = (uint8_t)(100 + 70 * k),
                                    t[k].u -= 0.7;
                            fx_state st = state(step, env);
                            st.blend = (uint8_t)blend;
                            st.depth_test = (uint8_t)depth;
                            const int filter = pair & 1;
                            fx_sampler fast = sampler(filter, wrap, 0), ref = sampler(filter, wrap, 1);
                            fast.mag_filter = ref.mag_filter = (uint8_t)(pair >> 1);
                            Render a, b;
                            a.run(tris, &ct.tex, &fast, st);
                            b.run(tris, &ct.tex, &ref, st);
                            ASSERT_EQ(a.px, b.px) << "mag " << (pair >> 1) << " min " << filter << " step " << step
                                                  << " env " << env << " blend " << blend
                                                  << " depth " << depth << " wrap " << wrap;
                            tested++;
                        }
    EXPECT_EQ(tested, 4 * 4 * 2 * 2 * 2 * 3);
}

// REPEAT on both axes addresses texels by two masks where the texture has at most 2^16
// texels (the row index from v scaled by the width), and by the general wrap above that:
// square and non-square sizes on both sides of the limit, coordinates that wrap several
// periods either side of 0, affine and perspective, against the reference sampler.
TEST(TextureRaster, RepeatOnEverySizeEqualsTheReferenceLoop) {
    const int sizes[][2] = {{32, 32}, {64, 16}, {16, 128}, {1, 256}, {256, 1}, {256, 256}, {512, 256}, {1024, 64}};
    int tested = 0;
    for (const auto &sz : sizes) {
        const int w = sz[0], h = sz[1];
        std::vector<uint16_t> t((size_t)w * h);
        for (int y = 0; y < h; y++)
            for (int x = 0; x < w; x++)
                t[(size_t)y * w + x] = (uint16_t)((((uint32_t)x * 73856093u) ^ ((uint32_t)y * 19349663u)) >> 9); /* no period */
        fx_texture tex{};
        ASSERT_EQ(fx_texture_init(&tex, FX_TEX_RGB565, w, h, t.data(), nullptr), FX_OK) << w << "x" << h;
        for (int step : {0, 8})
            for (double rep : {1.0, 3.7}) {
                auto tris = tilted_quad(50, rep);
                for (Tri &tr : tris)
                    for (int k = 0; k < 3; k++)
                        tr[k].r = (uint8_t)(90 + 50 * k), tr[k].u -= 1.3 * rep, tr[k].v += 0.45 - 2.1 * rep;
                fx_state st = state(step, FX_TEXENV_MODULATE);
                st.depth_test = 1;
                fx_sampler fast = sampler(FX_FILTER_NEAREST, FX_WRAP_REPEAT, 0);
                fx_sampler ref = sampler(FX_FILTER_NEAREST, FX_WRAP_REPEAT, 1);
                Render a, b;
                a.run(tris, &tex, &fast, st);
                b.run(tris, &tex, &ref, st);
                int drawn = 0;
                for (uint16_t p : a.px)
                    drawn += p != a.px[0];
                ASSERT_GT(drawn, 1000) << w << "x" << h;
                ASSERT_EQ(a.px, b.px) << w << "x" << h << " step " << step << " rep " << rep;
                tested++;
            }
    }
    EXPECT_EQ(tested, 8 * 2 * 2);
}

TEST(TextureRaster, MixedFiltersOnAQuadBothMagnifiedAndMinified) {
    // A quad tilted 80 degrees, 32 x 32 texels once across: magnified at the near edge,
    // minified at the far one. mag NEAREST + min LINEAR equals all-nearest where magnified
    // and all-linear where minified, and differs from each somewhere (the switch is real).
    CodeTexture ct;
    auto tris = tilted_quad(80, 1.0, 1.2);
    fx_state st = state(8, FX_TEXENV_REPLACE);
    fx_sampler nn = sampler(FX_FILTER_NEAREST), ll = sampler(FX_FILTER_BILINEAR), mix = sampler(FX_FILTER_BILINEAR);
    mix.mag_filter = FX_MAG_NEAREST;
    Render a, b, c;
    a.run(tris, &ct.tex, &mix, st);
    b.run(tris, &ct.tex, &nn, st);
    c.run(tris, &ct.tex, &ll, st);
    long as_nearest = 0, as_linear = 0, neither = 0, drawn = 0;
    for (int i = 0; i < W * H; i++) {
        if (b.px[i] == c.px[i]) continue;  // both filters agree (or background)
        ++drawn;
        as_nearest += a.px[i] == b.px[i];
        as_linear += a.px[i] == c.px[i];
        neither += a.px[i] != b.px[i] && a.px[i] != c.px[i];
    }
    std::printf("mag NEAREST + min LINEAR: of %ld px where the filters differ, %ld nearest, %ld linear, %ld neither\n",
                drawn, as_nearest, as_linear, neither);
    EXPECT_GT(as_nearest, 3000);  // measured 3271 (magnified, near edge)
    EXPECT_GT(as_linear, 600);    // measured 748 (minified, far edge)
    EXPECT_EQ(neither, 0);
}

TEST(TextureRaster, ASamplerOutOfRangeIsRefused) {
    CodeTexture ct;
    rt::Target tg{W, H, H, FX_FMT_RGB565_LE};
    fx_sampler s = sampler(FX_FILTER_NEAREST);
    s.mag_filter = 2;  // neither NEAREST nor LINEAR
    EXPECT_EQ(fx_bind_texture(&tg.ctx, &ct.tex, &s), FX_ERR_ARG);
    s.mag_filter = FX_MAG_LINEAR;
    s.filter = FX_MIN_LINEAR_MIPMAP_LINEAR + 1;
    EXPECT_EQ(fx_bind_texture(&tg.ctx, &ct.tex, &s), FX_ERR_ARG);
    s.filter = FX_MIN_NEAREST_MIPMAP_LINEAR;
    s.wrap_v = FX_WRAP_MIRROR + 1;
    EXPECT_EQ(fx_bind_texture(&tg.ctx, &ct.tex, &s), FX_ERR_ARG);
    s.wrap_v = FX_WRAP_MIRROR;
    EXPECT_EQ(fx_bind_texture(&tg.ctx, &ct.tex, &s), FX_OK);  // every value in range is taken
}

TEST(TextureRaster, TexelCoordinatesAgainstExactPerspective) {
    CodeTexture ct;
    fx_sampler s = sampler(FX_FILTER_NEAREST);
    for (double theta : {30.0, 60.0, 75.0}) {
        auto tris = tilted_quad(theta, 3.0, 3.0, 100.0);
        std::vector<uint16_t> exact_frame;
        int exact_off = -1;
        for (int step : {1, 8, 16, 0}) {
            Render R;
            R.run(tris, &ct.tex, &s, state(step));
            int n = 0, off = 0, far = 0, maxd = 0;
            for (int y = 0; y < H; y++)
                for (int x = 0; x < W; x++) {
                    double u, v;
                    bool in = false;
                    for (const Tri &t : tris)
                        if (exact_uv(t, x, y, x + 0.5, y + 0.5, u, v)) {
                            in = true;
                            break;
                        }
                    if (!in)
                        continue;
                    n++;
                    uint16_t p = R.px[y * W + x];
                    int tx = p >> 11, ty = ((p >> 5) & 63) >> 1;
                    double U = u * 32, V = v * 32;
                    int ex = wrap32((int)std::floor(U)), ey = wrap32((int)std::floor(V));
                    int d = std::max(cdist(tx, ex), cdist(ty, ey));
                    maxd = std::max(maxd, d);
                    if (d) {
                        off++;
                        // at N = 1 a mismatch is allowed only within 1/256 texel of a boundary
                        double bu = std::fabs(U - std::round(U)), bv = std::fabs(V - std::round(V));
                        if (std::min(bu, bv) > 1.0 / 256)
                            far++;
                    }
                }
            std::printf("tilt %2.0f deg persp_step %2d: %d px, %d with another texel (%.2f %%), "
                        "%d not at a texel boundary, max %d texel(s)\n",
                        theta, step, n, off, 100.0 * off / n, far, maxd);
            ASSERT_GT(n, 1000);
            // docs/textures.md quotes these: N = 1 is exact but within 1/256 texel of a
            // boundary; 8 and 16 (16-bit reciprocals) draw the same texels as 1 but for a
            // pixel or two at a texel boundary (measured 2, 1, 1 more); affine puts
            // 94.7-100 % of pixels on another texel, up to 16 away.
            if (step == 1) {
                EXPECT_EQ(far, 0);
                EXPECT_LE(maxd, 1);
                EXPECT_LE(off, n / 100);  // measured 0, 0, 10 px (0.68 %)
                exact_frame = R.px;
                exact_off = off;
            } else if (step != 0) {
                long frame_diff = 0;
                for (size_t i = 0; i < R.px.size(); i++)
                    frame_diff += R.px[i] != exact_frame[i];
                EXPECT_LE(off, exact_off + 3) << "tilt " << theta << " step " << step;
                EXPECT_EQ(far, 0) << "tilt " << theta << " step " << step;
                EXPECT_LE(maxd, 1) << "tilt " << theta << " step " << step;
                EXPECT_LE(frame_diff, 3) << "tilt " << theta << " step " << step;  // measured 2, 1, 1
            } else {
                EXPECT_GE(off, n * 94 / 100) << "tilt " << theta;  // measured 94.71, 100, 97.30 %
                EXPECT_LE(maxd, 16) << "tilt " << theta;           // measured 8, 14, 16 texels
                EXPECT_GE(maxd, 6) << "tilt " << theta;
            }
        }
    }
}

TEST(TextureRaster, AlignedQuadEqualsTheReferenceSampler) {
    // 64 x 64 px quad, u, v 0..1 over a 32 x 32 texture: U = (x + 1/2) / 2 texels exactly.
    uint8_t l8[32 * 32];
    for (int i = 0; i < 32 * 32; i++)
        l8[i] = (uint8_t)((i * 73) ^ (i >> 3));
    fx_texture tex;
    ASSERT_EQ(fx_texture_init(&tex, FX_TEX_L8, 32, 32, l8, nullptr), FX_OK);
    Vtx a{16, 16, 1, 0, 0}, b{80, 16, 1, 1, 0}, c{80, 80, 1, 1, 1}, d{16, 80, 1, 0, 1};
    std::vector<Tri> tris = {Tri{a, b, c}, Tri{a, c, d}};
    for (int filter : {FX_FILTER_NEAREST, FX_FILTER_BILINEAR})
        for (int step : {0, 1, 8}) {
            fx_sampler s = sampler(filter);
            Render R;
            R.run(tris, &tex, &s, state(step));
            int bad = 0;
            for (int y = 16; y < 80; y++)
                for (int x = 16; x < 80; x++) {
                    uint8_t c4[4];
                    fx_texture_sample(&tex, &s, F((x - 16 + 0.5) / 64), F((y - 16 + 0.5) / 64), 0, c4);
                    uint16_t want = (uint16_t)(((c4[0] >> 3) << 11) | ((c4[1] >> 2) << 5) | (c4[2] >> 3));
                    bad += R.px[y * W + x] != want;
                }
            EXPECT_EQ(bad, 0) << "filter " << filter << " step " << step;
        }
}

TEST(TextureRaster, AlphaTestMaskAndBlendWithVertexAlpha) {
    // 2 x 1 ARGB1555: texel 0 opaque red, texel 1 transparent green.
    const uint8_t t1555[4] = {0x00, 0xFC, 0xE0, 0x03};
    fx_texture tex;
    ASSERT_EQ(fx_texture_init(&tex, FX_TEX_ARGB1555, 2, 1, t1555, nullptr), FX_OK);
    fx_sampler s = sampler(FX_FILTER_NEAREST, FX_WRAP_CLAMP);
    Vtx a{0, 0, 1, 0, 0}, b{64, 0, 1, 1, 0}, c{64, 8, 1, 1, 1}, d{0, 8, 1, 0, 1};
    std::vector<Tri> tris = {Tri{a, b, c}, Tri{a, c, d}};
    fx_state st = state(0, FX_TEXENV_MODULATE);
    st.depth_test = 1;
    st.alpha_test = 1;
    st.alpha_ref = 128;
    Render R;
    R.run(tris, &tex, &s, st);
    uint16_t bg = (uint16_t)(((10 >> 3) << 11) | ((20 >> 2) << 5) | (30 >> 3));
    for (int x = 0; x < 64; x++) {
        uint16_t want = x < 32 ? 0xF800 : bg;  // the transparent half is cut out
        EXPECT_EQ(R.px[4 * W + x], want) << x;
        uint16_t dz = ((uint16_t *)(void *)R.tg.depth.data())[4 * W + x];
        EXPECT_EQ(dz, x < 32 ? 0 : 0xFFFF) << "depth written only where kept, x " << x;
    }
    // BLEND: ARGB4444 texel a = 8 (136) x vertex alpha 128 -> 68 over the background
    const uint8_t t4444[2] = {0xF0, 0x80};  // a 8, r 0, g 15, b 0
    ASSERT_EQ(fx_texture_init(&tex, FX_TEX_ARGB4444, 1, 1, t4444, nullptr), FX_OK);
    for (Tri &t : tris)
        for (Vtx &v : t)
            v.a = 128;
    st.alpha_test = 0;
    st.blend = FX_BLEND_ALPHA;
    Render B;
    B.run(tris, &tex, &s, st);
    unsigned ta = (136 * 128 + 127) / 255;  // round(136 * 128 / 255) = 68
    EXPECT_EQ(ta, 68u);
    // the background (10, 20, 30) as stored in RGB565 and read back: 8, 20, 24
    const unsigned br = 8, bgc = 20, bb = 24;
    auto mix = [&](unsigned s_, unsigned d_) { return (2 * (s_ * ta + d_ * (255 - ta)) + 255) / 510; };
    unsigned rr = mix(0, br), gg = mix(255, bgc), bl = mix(0, bb);
    uint16_t want = (uint16_t)(((rr >> 3) << 11) | ((gg >> 2) << 5) | (bl >> 3));
    for (int x = 0; x < 64; x++)
        EXPECT_EQ(B.px[4 * W + x], want) << x;
}

// The alpha test keeps a fragment exactly when its alpha >= alpha_ref, for references on
// and next to every alpha present (0, 17, .., 255), whatever carries the alpha: an ARGB4444
// texel (MODULATE with white vertices, REPLACE), the vertex alpha over an opaque RGB565
// texture (the state the specialised loops would draw without the test), or the palette
// alpha of an I8 texture (sampled, and as texel indices on a colour-mapped I8 target).
// 16 columns of 4 px, column k with alpha 17 k; kept = depth written.
TEST(TextureRaster, AlphaTestKeepsExactlyAlphaAtOrAboveTheReference) {
    static uint16_t t4444[16];
    static uint8_t ti8[16], pal[768], palpha[256], lut[4096], cmap[2 * 256];
    for (int k = 0; k < 16; k++) {
        t4444[k] = (uint16_t)(k << 12 | 0x0FFF);
        ti8[k] = (uint8_t)(100 + k);
        palpha[100 + k] = (uint8_t)(17 * k);
    }
    for (int i = 0; i < 768; i++)
        pal[i] = (uint8_t)(255 - i / 3);
    for (int i = 0; i < 512; i++)
        cmap[i] = (uint8_t)i;
    fx_palette_build_lut(pal, lut);
    static const uint16_t white565 = 0xFFFF;
    fx_texture tex4444, tex565, texi8;
    ASSERT_EQ(fx_texture_init(&tex4444, FX_TEX_ARGB4444, 16, 1, t4444, nullptr), FX_OK);
    ASSERT_EQ(fx_texture_init(&tex565, FX_TEX_RGB565, 1, 1, &white565, nullptr), FX_OK);
    ASSERT_EQ(fx_texture_init(&texi8, FX_TEX_I8, 16, 1, ti8, pal), FX_OK);
    texi8.palette_alpha = palpha;
    enum Carrier { kTexelModulate, kTexelReplace, kVertexAlpha, kPaletteSampled, kPaletteIndexed };
    const char *names[] = {"ARGB4444 modulate", "ARGB4444 replace", "vertex alpha, RGB565 texture",
                           "palette alpha", "palette alpha, I8 target"};
    int cases = 0;
    for (int carrier = kTexelModulate; carrier <= kPaletteIndexed; carrier++)
        for (int reference = 0; reference < 2; reference++)
            for (int ref : {0, 1, 16, 17, 18, 101, 102, 119, 128, 136, 137, 238, 254, 255}) {
                bool indexed = carrier == kPaletteIndexed;
                rt::Target tg(64, 8, 8, indexed ? FX_FMT_I8 : FX_FMT_RGB565_LE, false, 0, true, pal, lut);
                ASSERT_EQ(tg.init_status, FX_OK);
                fx_state st = state(1, carrier == kTexelReplace || indexed ? FX_TEXENV_REPLACE : FX_TEXENV_MODULATE);
                st.depth_test = 1;
                st.alpha_test = 1;
                st.alpha_ref = (uint8_t)ref;
                fx_set_state(&tg.ctx, &st);
                fx_sampler s = sampler(FX_FILTER_NEAREST, FX_WRAP_CLAMP, reference);
                const fx_texture *tex = carrier == kVertexAlpha ? &tex565
                                        : carrier >= kPaletteSampled ? &texi8 : &tex4444;
                ASSERT_EQ(fx_bind_texture(&tg.ctx, tex, &s), FX_OK);
                if (indexed)
                    fx_bind_colormap(&tg.ctx, cmap, 2, nullptr);
                tg.run([&](fx_context *ctx) {
                    for (int k = 0; k < 16; k++) {  // one quad per column (u across the texture)
                        uint8_t a = carrier == kVertexAlpha ? (uint8_t)(17 * k) : 255;
                        double u0 = k / 16.0, u1 = (k + 1) / 16.0;
                        Vtx p{4.0 * k, 0, 1, u0, 0}, q{4.0 * k + 4, 0, 1, u1, 0}, r{4.0 * k + 4, 8, 1, u1, 1},
                            t{4.0 * k, 8, 1, u0, 1};
                        for (Vtx *v : {&p, &q, &r, &t})
                            v->a = a;
                        fx_raster_vertex A = toV(p), B = toV(q), C = toV(r), D = toV(t);
                        fx_raster_triangle(ctx, &A, &B, &C);
                        fx_raster_triangle(ctx, &A, &C, &D);
                    }
                });
                EXPECT_TRUE(tg.guards_ok());
                int wrong = 0;
                for (int y = 0; y < 8; y++)
                    for (int x = 0; x < 64; x++) {
                        uint16_t dz = ((uint16_t *)(void *)tg.depth.data())[y * 64 + x];
                        bool kept = dz != 0xFFFF, want = 17 * (x / 4) >= ref;
                        if (kept != want && ++wrong <= 3)
                            ADD_FAILURE() << names[carrier] << (reference ? " (reference sampler)" : "")
                                          << ", alpha_ref " << ref << ": pixel " << x << "," << y << " alpha "
                                          << 17 * (x / 4) << (kept ? " kept" : " dropped");
                    }
                EXPECT_EQ(wrong, 0) << names[carrier] << " alpha_ref " << ref;
                cases++;
            }
    EXPECT_EQ(cases, 5 * 2 * 14);
}

TEST(TextureRaster, MipLevelOnTiltedPlanesMatchesAnalyticLambda) {
    static uint8_t l0[64 * 64];
    std::vector<uint8_t> chain(fx_texture_mip_bytes(FX_TEX_L8, 64, 64));
    fx_texture tex;
    ASSERT_EQ(fx_texture_init(&tex, FX_TEX_L8, 64, 64, l0, nullptr), FX_OK);
    ASSERT_EQ(fx_texture_build_mips(&tex, chain.data(), chain.size()), FX_OK);
    for (int l = 0; l < tex.levels; l++) {
        int side = 64 >> l;
        std::memset((void *)tex.level[l], 40 * l, (size_t)side * side);
    }
    fx_sampler s = sampler(FX_FILTER_NEAREST_MIPMAP_NEAREST);
    const int last = tex.levels - 1;
    for (double theta : {0.0, 30.0, 60.0, 75.0}) {
        auto tris = tilted_quad(theta, 6.0);
        for (int step : {1, 8, 16, 0}) {
            Render R;
            R.run(tris, &tex, &s, state(step));
            int n = 0, bad = 0;
            double maxdev = 0;
            for (int y = 0; y < H; y++)
                for (int x = 0; x < W; x++) {
                    const Tri *tri = nullptr;
                    double u, v;
                    for (const Tri &t : tris)
                        if (exact_uv(t, x, y, x + 0.5, y + 0.5, u, v)) {
                            tri = &t;
                            break;
                        }
                    if (!tri)
                        continue;
                    // analytic derivatives of the exact mapping (central differences)
                    double h = 1e-3, ux1, vx1, ux0, vx0, uy1, vy1, uy0, vy0;
                    auto uvat = [&](double X, double Y, double &uu, double &vv) {
                        fx_raster_vertex a = toV((*tri)[0]), b = toV((*tri)[1]), c = toV((*tri)[2]);
                        (void)a, (void)b, (void)c;
                        // the same barycentric formula without the coverage test
                        double Xs[3], Ys[3];
                        for (int i = 0; i < 3; i++)
                            Xs[i] = std::lround((*tri)[i].x * 16) / 16.0, Ys[i] = std::lround((*tri)[i].y * 16) / 16.0;
                        double area = (Xs[1] - Xs[0]) * (Ys[2] - Ys[0]) - (Xs[2] - Xs[0]) * (Ys[1] - Ys[0]);
                        double l1 = ((X - Xs[0]) * (Ys[2] - Ys[0]) - (Xs[2] - Xs[0]) * (Y - Ys[0])) / area;
                        double l2 = ((Xs[1] - Xs[0]) * (Y - Ys[0]) - (X - Xs[0]) * (Ys[1] - Ys[0])) / area;
                        double L[3] = {1 - l1 - l2, l1, l2}, q = 0, uq = 0, vq = 0;
                        for (int i = 0; i < 3; i++) {
                            double w = std::lround((*tri)[i].w * 65536) / 65536.0;
                            q += L[i] / w;
                            uq += L[i] * (*tri)[i].u / w;
                            vq += L[i] * (*tri)[i].v / w;
                        }
                        uu = uq / q, vv = vq / q;
                    };
                    double cx = x + 0.5, cy = y + 0.5;
                    uvat(cx + h, cy, ux1, vx1);
                    uvat(cx - h, cy, ux0, vx0);
                    uvat(cx, cy + h, uy1, vy1);
                    uvat(cx, cy - h, uy0, vy0);
                    double dudx = (ux1 - ux0) / (2 * h) * 64, dvdx = (vx1 - vx0) / (2 * h) * 64;
                    double dudy = (uy1 - uy0) / (2 * h) * 64, dvdy = (vy1 - vy0) / (2 * h) * 64;
                    double rho = std::max(std::hypot(dudx, dvdx), std::hypot(dudy, dvdy));
                    double lam = std::log2(rho);
                    if (lam < 0.6 || lam > last - 0.6)
                        continue;  // clamped ranges: nothing to choose
                    n++;
                    int level = (int)std::lround((R.px[y * W + x] >> 11 << 3) / 40.0);
                    double dev = std::fabs(level - lam);
                    maxdev = std::max(maxdev, dev);
                    if (dev > 0.5 + 0.02)
                        bad++;
                }
            std::printf("tilt %2.0f deg persp_step %2d: %d px in 0.6 <= lambda <= %.1f, "
                        "max |level - lambda| %.3f, %d beyond 0.52\n",
                        theta, step, n, last - 0.6, maxdev, bad);
            // docs/textures.md quotes the worst of these per persp_step: 0.503, 0.528, 0.555
            // and 1.004 (affine); facing the camera 0.263 at every step.
            EXPECT_GT(n, 400) << "tilt " << theta << " step " << step;  // measured 438 .. 1600
            if (theta == 0.0) {
                EXPECT_LE(maxdev, 0.27) << "step " << step;  // measured 0.263
            } else if (step == 1) {
                EXPECT_EQ(bad, 0) << "tilt " << theta;
                EXPECT_LE(maxdev, 0.5 + 1.0 / 256 + 0.002) << "tilt " << theta;  // measured 0.503
            } else if (step == 8) {
                EXPECT_LE(maxdev, 0.535) << "tilt " << theta;  // measured 0.502 .. 0.528
                EXPECT_LE(bad, 6) << "tilt " << theta;         // measured 0 .. 3 px
            } else if (step == 16) {
                EXPECT_LE(maxdev, 0.565) << "tilt " << theta;  // measured 0.502 .. 0.555
                EXPECT_LE(bad, 20) << "tilt " << theta;        // measured 0 .. 14 px
            } else {
                // affine: lambda from the triangle's centre only, visibly off across it
                EXPECT_LE(maxdev, 1.02) << "tilt " << theta;   // measured 0.894 .. 1.004
                EXPECT_GE(maxdev, 0.85) << "tilt " << theta;
                EXPECT_GE(bad, n / 6) << "tilt " << theta;     // measured 166 .. 490 px (a third)
            }
        }
    }
}

TEST(TextureRaster, EveryFormatOnAnAlignedQuadEqualsTheReferenceSampler) {
    static uint8_t bytes[32 * 32 * 2];
    static uint8_t pal[768];
    for (size_t i = 0; i < sizeof bytes; i++)
        bytes[i] = (uint8_t)((i * 131) ^ (i >> 5) ^ 0x5A);
    for (int i = 0; i < 768; i++)
        pal[i] = (uint8_t)(i * 7 + 3);
    Vtx a{16, 16, 1, 0, 0}, b{80, 16, 1, 1, 0}, c{80, 80, 1, 1, 1}, d{16, 80, 1, 0, 1};
    std::vector<Tri> tris = {Tri{a, b, c}, Tri{a, c, d}};
    for (int f = FX_TEX_RGB565; f <= FX_TEX_I4; f++)
        for (int filter : {FX_FILTER_NEAREST, FX_FILTER_BILINEAR})
            for (int env : {FX_TEXENV_REPLACE, FX_TEXENV_MODULATE}) {
                fx_texture tex;
                ASSERT_EQ(fx_texture_init(&tex, (fx_tex_format)f, 32, 32, bytes, pal), FX_OK);
                fx_sampler s = sampler(filter, FX_WRAP_MIRROR);
                Render R;
                R.run(tris, &tex, &s, state(1, env));
                int bad = 0;
                for (int y = 16; y < 80; y++)
                    for (int x = 16; x < 80; x++) {
                        uint8_t c4[4];
                        fx_texture_sample(&tex, &s, F((x - 16 + 0.5) / 64), F((y - 16 + 0.5) / 64), 0, c4);
                        // vertex colour is white: MODULATE gives the texel too
                        uint16_t want = (uint16_t)(((c4[0] >> 3) << 11) | ((c4[1] >> 2) << 5) | (c4[2] >> 3));
                        bad += R.px[y * W + x] != want;
                    }
                EXPECT_EQ(bad, 0) << "format " << f << " filter " << filter << " env " << env;
            }
}

TEST(TextureRaster, PaletteShadingThroughColourMapAndBlendTable) {
    // I8 target, I8 texture: out = blend[cmap[row(lum) * 256 + texel] * 256 + dst]
    static uint8_t pal[768], lut[4096], cmap[16 * 256], btab[256 * 256], tex8[16 * 16];
    for (int i = 0; i < 768; i++)
        pal[i] = (uint8_t)(i * 5);
    for (int i = 0; i < 16 * 256; i++)
        cmap[i] = (uint8_t)((i & 255) + 17 * (i >> 8));
    for (int i = 0; i < 65536; i++)
        btab[i] = (uint8_t)((i >> 8) ^ (i & 255) ^ 0x33);
    for (int i = 0; i < 256; i++)
        tex8[i] = (uint8_t)(i * 3 + 1);
    fx_texture tex;
    ASSERT_EQ(fx_texture_init(&tex, FX_TEX_I8, 16, 16, tex8, pal), FX_OK);
    Vtx a{0, 0, 1, 0, 0}, b{32, 0, 1, 1, 0}, c{32, 32, 1, 1, 1}, d{0, 32, 1, 0, 1};
    a.r = a.g = a.b = 40, b.r = b.g = b.b = 120, c.r = c.g = c.b = 250, d.r = d.g = d.b = 90;
    std::vector<Tri> tris = {Tri{a, b, c}, Tri{a, c, d}};
    for (int blend : {0, 1})
        for (int depth : {0, 1})
            for (int env : {FX_TEXENV_MODULATE, FX_TEXENV_REPLACE}) {
                std::vector<uint8_t> out[2];
                for (int ref = 0; ref < 2; ref++) {
                    rt::Target tg(64, 64, 64, FX_FMT_I8, false, 0, true, pal, lut);
                    ASSERT_EQ(tg.init_status, FX_OK);
                    fx_state st = state(8, env);
                    st.blend = (uint8_t)(blend ? FX_BLEND_ALPHA : FX_BLEND_OFF);
                    st.depth_test = (uint8_t)depth;
                    fx_set_state(&tg.ctx, &st);
                    fx_sampler s = sampler(FX_FILTER_NEAREST, FX_WRAP_REPEAT, ref);
                    ASSERT_EQ(fx_bind_texture(&tg.ctx, &tex, &s), FX_OK);
                    fx_bind_colormap(&tg.ctx, cmap, 16, btab);
                    tg.run([&](fx_context *ctx) {
                        for (const Tri &t : tris) {
                            fx_raster_vertex p = toV(t[0]), q = toV(t[1]), r = toV(t[2]);
                            fx_raster_triangle(ctx, &p, &q, &r);
                        }
                    });
                    out[ref].assign(tg.frame.begin(), tg.frame.begin() + 64 * 64);
                }
                ASSERT_EQ(out[0], out[1]) << "blend " << blend << " depth " << depth << " env " << env;
                // pixel (x, y) by hand: texel (x / 2, y / 2), light from the vertex colours
                uint8_t clear = out[0][63];  // outside the quad: the clear colour's index
                int checked = 0;
                for (int y = 1; y < 31; y += 5)
                    for (int x = 1; x < 31; x += 3) {
                        unsigned idx = tex8[(y / 2) * 16 + x / 2];
                        unsigned o = idx;
                        if (env == FX_TEXENV_MODULATE) {
                            // the grey vertex colour interpolated: lum of (c, c, c) is c
                            bool up = x > y;  // triangle a b c (upper right) or a c d
                            double fx = (x + 0.5) / 32, fy = (y + 0.5) / 32, L;
                            if (up)
                                L = 40 + (120 - 40) * (fx - fy) / 1 + (250 - 40) * fy;
                            else
                                L = 40 + (250 - 90) * fx + (90 - 40) * fy;
                            if (std::fabs(x - y) <= 1)
                                continue;  // the diagonal: either triangle
                            unsigned row = (unsigned)std::lround(L * 15 / 255.0);
                            unsigned got_row_lo = row ? row - 1 : 0, got_row_hi = row + 1;
                            // the row of the drawn pixel must be within 1 of the analytic one
                            unsigned pix = out[0][y * 64 + x];
                            bool ok = false;
                            for (unsigned rr = got_row_lo; rr <= got_row_hi && rr < 16; rr++) {
                                unsigned e = cmap[rr * 256 + idx];
                                if (blend)
                                    e = btab[e * 256 + clear];
                                ok |= e == pix;
                            }
                            EXPECT_TRUE(ok) << x << "," << y;
                            checked++;
                            continue;
                        }
                        if (blend)
                            o = btab[o * 256 + clear];
                        EXPECT_EQ(out[0][y * 64 + x], o) << x << "," << y;
                        checked++;
                    }
                EXPECT_GT(checked, 40);
            }
}

TEST(TextureRaster, TrilinearRemovesTheSeamBetweenLevels) {
    static uint8_t l0[64 * 64];
    std::vector<uint8_t> chain(fx_texture_mip_bytes(FX_TEX_L8, 64, 64));
    fx_texture tex;
    ASSERT_EQ(fx_texture_init(&tex, FX_TEX_L8, 64, 64, l0, nullptr), FX_OK);
    ASSERT_EQ(fx_texture_build_mips(&tex, chain.data(), chain.size()), FX_OK);
    for (int l = 0; l < tex.levels; l++)
        std::memset((void *)tex.level[l], 40 * l, (size_t)(64 >> l) * (64 >> l));
    auto tris = tilted_quad(70, 8.0, 3.0, 100.0);
    int steps[2];
    for (int k = 0; k < 2; k++) {
        fx_sampler s = sampler(k ? FX_FILTER_TRILINEAR : FX_FILTER_NEAREST_MIPMAP_NEAREST);
        Render R;
        R.run(tris, &tex, &s, state(1));
        int maxstep = 0;
        for (int y = 0; y + 1 < H; y++)
            for (int x = 0; x < W; x++) {
                double u, v;
                bool in0 = false, in1 = false;
                for (const Tri &t : tris) {
                    in0 |= exact_uv(t, x, y, x + 0.5, y + 0.5, u, v);
                    in1 |= exact_uv(t, x, y + 1, x + 0.5, y + 1.5, u, v);
                }
                if (!in0 || !in1)
                    continue;
                int a = (R.px[y * W + x] >> 11) << 3, b = (R.px[(y + 1) * W + x] >> 11) << 3;
                maxstep = std::max(maxstep, std::abs(a - b));
            }
        steps[k] = maxstep;
    }
    std::printf("max step between vertical neighbours: nearest-MIP %d, trilinear %d\n", steps[0],
                steps[1]);
    EXPECT_GE(steps[0], 32);  // a whole level (40, in 5-bit red; measured 40)
    EXPECT_LT(steps[1], steps[0] / 2);
    EXPECT_LE(steps[1], 10);  // measured 8
}

TEST(TextureRaster, BandsAndBinModeGiveTheFullFrameBytes) {
    CodeTexture ct;
    auto tris = tilted_quad(50, 2.0, 3.0, 100.0);
    for (Tri &t : tris)
        for (int k = 0; k < 3; k++)
            t[k].g = (uint8_t)(90 + 70 * k);
    fx_state st = state(8, FX_TEXENV_MODULATE);
    st.depth_test = 1;
    fx_sampler s = sampler(FX_FILTER_BILINEAR, FX_WRAP_MIRROR);
    auto draw = [&](rt::Target &tg) {
        fx_set_state(&tg.ctx, &st);
        EXPECT_EQ(fx_bind_texture(&tg.ctx, &ct.tex, &s), FX_OK);
        tg.run([&](fx_context *ctx) {
            for (const Tri &t : tris) {
                fx_raster_vertex a = toV(t[0]), b = toV(t[1]), c = toV(t[2]);
                fx_raster_triangle(ctx, &a, &b, &c);
            }
        });
        EXPECT_TRUE(tg.guards_ok());
        return std::vector<uint8_t>(tg.frame.begin(), tg.frame.begin() + W * H * 2);
    };
    rt::Target full(W, H, H, FX_FMT_RGB565_LE);
    rt::Target bands(W, H, 24, FX_FMT_RGB565_LE, true);
    rt::Target bin(W, H, 16, FX_FMT_RGB565_LE, true, 16384);
    std::vector<uint8_t> a = draw(full), b = draw(bands), c = draw(bin);
    EXPECT_EQ(fx_frame_status(&bin.ctx), FX_OK);
    EXPECT_EQ(a, b);
    EXPECT_EQ(a, c);
    int drawn = 0;
    for (int i = 0; i < W * H; i++)
        drawn += full.px16(i % W, i / W) != 0;
    EXPECT_GT(drawn, 2000);
}

TEST(TextureRaster, BinModeReplaysTextureBindingsInOrder) {
    CodeTexture ct;
    uint8_t l8[16] = {0, 50, 100, 150, 200, 250, 30, 60, 90, 120, 180, 210, 240, 15, 45, 75};
    fx_texture t2;
    ASSERT_EQ(fx_texture_init(&t2, FX_TEX_L8, 4, 4, l8, nullptr), FX_OK);
    fx_sampler s = sampler(FX_FILTER_NEAREST), s2 = sampler(FX_FILTER_BILINEAR, FX_WRAP_CLAMP);
    Vtx a{4, 4, 1, 0, 0}, b{60, 4, 1, 1, 0}, c{60, 60, 1, 1, 1};
    Vtx d{70, 10, 1, 0, 0}, e{124, 10, 1, 1, 0}, f{124, 120, 1, 1, 1};
    Vtx g{4, 70, 1, 0, 0}, h{60, 70, 1, 0, 0}, k{30, 124, 1, 0, 0};
    g.r = 200, h.g = 200, k.b = 200;
    fx_state st = state(8, FX_TEXENV_MODULATE);
    auto draw = [&](rt::Target &tg) {
        fx_set_state(&tg.ctx, &st);
        EXPECT_EQ(fx_bind_texture(&tg.ctx, nullptr, nullptr), FX_OK);
        tg.run([&](fx_context *ctx) {
            Tri t1{a, b, c}, t2v{d, e, f}, t3{g, h, k};
            fx_raster_vertex p, q, r;
            fx_bind_texture(ctx, &ct.tex, &s);
            p = toV(t1[0]), q = toV(t1[1]), r = toV(t1[2]);
            fx_raster_triangle(ctx, &p, &q, &r);
            fx_bind_texture(ctx, &t2, &s2);
            p = toV(t2v[0]), q = toV(t2v[1]), r = toV(t2v[2]);
            fx_raster_triangle(ctx, &p, &q, &r);
            fx_bind_texture(ctx, nullptr, nullptr);
            p = toV(t3[0]), q = toV(t3[1]), r = toV(t3[2]);
            fx_raster_triangle(ctx, &p, &q, &r);
        });
        return std::vector<uint8_t>(tg.frame.begin(), tg.frame.begin() + W * H * 2);
    };
    rt::Target full(W, H, H, FX_FMT_RGB565_LE);
    rt::Target bin(W, H, 16, FX_FMT_RGB565_LE, true, 16384);
    std::vector<uint8_t> x = draw(full), y = draw(bin);
    EXPECT_EQ(fx_frame_status(&bin.ctx), FX_OK);
    EXPECT_EQ(x, y);
    // the untextured triangle is Gouraud (not textured by the last binding)
    EXPECT_NE(full.px16(30, 90), full.px16(31, 118));
}
