// Palette shading through the textured span loops (fx_texture.h's I8 path): an I8 texture
// drawn on an I8 target with a colour map / blend table from fx_palette.h against the same
// scene drawn in RGB888 (the texture decoded to palette colours, MODULATE by a grey vertex
// colour, alpha blending) and quantised to the nearest palette entry per pixel.
// With one colour-map row per light level (256 rows) the two must be the same bytes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "fixel/fx_palette.h"
#include "fixel/fx_texture.h"
#include "raster_util.h"

namespace {

constexpr int S = 64;  // target and quad size; the 16x16 texture covers it, 4x4 px a texel

struct Pal {
    const char *name;
    std::vector<uint8_t> rgb = std::vector<uint8_t>(768);
};

std::vector<Pal> palettes() {
    std::vector<Pal> out(2);
    out[0].name = "uniform";
    std::mt19937 rng(77);
    for (;;) {  // no repeated colour, so row rows-1 of a colour map is the identity
        for (auto &c : out[0].rgb) c = (uint8_t)(rng() & 255);
        bool dup = false;
        for (int i = 0; i < 256 && !dup; i++)
            for (int j = 0; j < i && !dup; j++) dup = !std::memcmp(&out[0].rgb[3 * i], &out[0].rgb[3 * j], 3);
        if (!dup) break;
    }
    out[1].name = "rgb332";
    for (int i = 0; i < 256; i++) {
        out[1].rgb[3 * i] = (uint8_t)(((i >> 5) * 255 + 3) / 7);
        out[1].rgb[3 * i + 1] = (uint8_t)((((i >> 2) & 7) * 255 + 3) / 7);
        out[1].rgb[3 * i + 2] = (uint8_t)((i & 3) * 85);
    }
    return out;
}

int nearest(const std::vector<uint8_t> &pal, int r, int g, int b) {
    int best = 0, best_d = 1 << 30;
    for (int j = 0; j < 256; j++) {
        int dr = pal[3 * j] - r, dg = pal[3 * j + 1] - g, db = pal[3 * j + 2] - b, d = dr * dr + dg * dg + db * db;
        if (d < best_d) best_d = d, best = j;
    }
    return best;
}

struct Scene {
    const Pal &pal;
    uint8_t texels[16 * 16];
    std::vector<uint8_t> lut = std::vector<uint8_t>(4096);
    fx_texture tex;

    explicit Scene(const Pal &p) : pal(p) {
        for (int i = 0; i < 256; i++) texels[i] = (uint8_t)((i * 37 + 11) & 255);
        fx_palette_build_lut(pal.rgb.data(), lut.data());
        EXPECT_EQ(fx_texture_init(&tex, FX_TEX_I8, 16, 16, texels, pal.rgb.data()), FX_OK);
    }

    // One frame of the textured quad; returns the frame bytes (RGB888 or I8).
    std::vector<uint8_t> render(fx_format fmt, uint8_t light, uint8_t alpha, bool blend, int reference,
                                const uint8_t *cmap, int rows, const uint8_t *btab, const uint8_t clear[3],
                                bool draw = true) {
        rt::Target t(S, S, 16, fmt, true, 0, false, pal.rgb.data(), lut.data());
        EXPECT_EQ(t.init_status, FX_OK);
        fx_state st;
        fx_state_default(&st);
        st.depth_test = 0;
        st.texenv = FX_TEXENV_MODULATE;
        st.blend = (uint8_t)(blend ? FX_BLEND_ALPHA : FX_BLEND_OFF);
        st.persp_step = 1;
        fx_set_state(&t.ctx, &st);
        fx_set_clear_color(&t.ctx, clear[0], clear[1], clear[2]);
        fx_sampler sm{};
        sm.wrap_u = sm.wrap_v = FX_WRAP_CLAMP;
        sm.filter = FX_FILTER_NEAREST;
        sm.reference = (uint8_t)reference;
        EXPECT_EQ(fx_bind_texture(&t.ctx, &tex, &sm), FX_OK);
        if (fmt == FX_FMT_I8) fx_bind_colormap(&t.ctx, cmap, rows, btab);
        auto v = [&](int x, int y) {
            fx_raster_vertex r = rt::V(16 * x, 16 * y, light, light, light, alpha);
            r.u = x ? FX_ONE : 0;
            r.v = y ? FX_ONE : 0;
            return r;
        };
        fx_raster_vertex a = v(0, 0), b = v(S, 0), c = v(S, S), d = v(0, S);
        t.run([&](fx_context *ctx) {
            if (!draw) return;
            fx_raster_triangle(ctx, &a, &b, &c);
            fx_raster_triangle(ctx, &a, &c, &d);
        });
        EXPECT_TRUE(t.guards_ok());
        size_t n = (size_t)S * S * (fmt == FX_FMT_RGB888 ? 3 : 1);
        return std::vector<uint8_t>(t.frame.begin(), t.frame.begin() + n);
    }

    std::vector<int> quantised(const std::vector<uint8_t> &rgb) const {
        std::vector<int> idx(rgb.size() / 3);
        for (size_t i = 0; i < idx.size(); i++) idx[i] = nearest(pal.rgb, rgb[3 * i], rgb[3 * i + 1], rgb[3 * i + 2]);
        return idx;
    }
};

}  // namespace

TEST(PaletteTexture, ColourMapShadingEqualsTheQuantisedRgbModulate) {
    const uint8_t black[3] = {0, 0, 0};
    for (const Pal &p : palettes()) {
        Scene sc(p);
        for (int rows : {256, 32}) {
            std::vector<uint8_t> cmap((size_t)rows * 256);
            ASSERT_EQ(fx_colormap_build(p.rgb.data(), 256, rows, cmap.data()), FX_OK);
            int differ = 0, pixels = 0;
            for (int light : {0, 37, 100, 128, 201, 255}) {
                std::vector<int> want = sc.quantised(
                    sc.render(FX_FMT_RGB888, (uint8_t)light, 255, false, 0, nullptr, 0, nullptr, black));
                for (int reference : {0, 1}) {  // the specialised I8 loop and the generic one
                    std::vector<uint8_t> got = sc.render(FX_FMT_I8, (uint8_t)light, 255, false, reference,
                                                         cmap.data(), rows, nullptr, black);
                    for (int i = 0; i < S * S; i++) {
                        if (rows == 256) {
                            ASSERT_EQ(got[i], want[i]) << p.name << " light " << light << " loop " << reference
                                                       << " pixel " << i;
                        } else {
                            differ += got[i] != want[i];
                            pixels++;
                        }
                    }
                }
            }
            if (rows == 32) {
                std::printf("[ palette ] %-8s textured, 32-row colour map vs quantised RGB: %d of %d pixels differ\n",
                            p.name, differ, pixels);
                EXPECT_LT(differ, pixels / 4) << p.name;
                // measured 3616 (uniform) and 5504 (rgb332) of 49152; 5 % above
                EXPECT_LE(differ, std::string(p.name) == "uniform" ? 3800 : 5780) << p.name;
            }
        }
    }
}

TEST(PaletteTexture, BlendTableEqualsTheQuantisedRgbTranslucency) {
    for (const Pal &p : palettes()) {
        Scene sc(p);
        std::vector<uint8_t> cmap(256 * 256);
        ASSERT_EQ(fx_colormap_build(p.rgb.data(), 256, 256, cmap.data()), FX_OK);
        for (int bg : {3, 200}) {
            const uint8_t *clear = &p.rgb[3 * bg];
            // the I8 target's clear index (through its RGB444 LUT), and that colour for RGB888
            int k = sc.render(FX_FMT_I8, 255, 255, false, 0, cmap.data(), 256, nullptr, clear, false)[0];
            const uint8_t *clear_rgb = &p.rgb[3 * k];
            for (int a : {77, FX_BLEND_HALF, 230}) {
                std::vector<uint8_t> table(65536);
                ASSERT_EQ(fx_blendtable_build(p.rgb.data(), 256, a, table.data()), FX_OK);
                std::vector<int> want = sc.quantised(
                    sc.render(FX_FMT_RGB888, 255, (uint8_t)a, true, 0, nullptr, 0, nullptr, clear_rgb));
                for (int reference : {0, 1}) {
                    std::vector<uint8_t> got = sc.render(FX_FMT_I8, 255, (uint8_t)a, true, reference, cmap.data(),
                                                         256, table.data(), clear);
                    for (int i = 0; i < S * S; i++)
                        ASSERT_EQ(got[i], want[i]) << p.name << " alpha " << a << " bg " << k << " loop "
                                                   << reference << " pixel " << i;
                }
            }
        }
    }
}
