// Palette-aware shading tables (fx_palette.h): the exact nearest search against brute force,
// colour maps / fog maps / blend tables against double-precision shading and mixing followed
// by a nearest search, and render-level checks through the rasteriser (flat palette colours
// lit by alpha-blending over black, translucent quads over palette colours).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "fixel/fx_palette.h"
#include "raster_util.h"

namespace {

struct Palette {
    std::string name;
    std::vector<uint8_t> rgb;  // 768 bytes, entries >= count are junk (must be ignored)
    int count;
};

int dist2(const uint8_t *p, int r, int g, int b) {
    int dr = p[0] - r, dg = p[1] - g, db = p[2] - b;
    return dr * dr + dg * dg + db * db;
}

// The definition, written the slow way: lowest index among the minimal distances.
int brute_nearest(const Palette &p, int r, int g, int b) {
    int best = 0, best_d = dist2(&p.rgb[0], r, g, b);
    for (int j = 1; j < p.count; j++) {
        int d = dist2(&p.rgb[3 * j], r, g, b);
        if (d < best_d) best_d = d, best = j;
    }
    return best;
}

int min_dist2(const Palette &p, int r, int g, int b) {
    return dist2(&p.rgb[3 * brute_nearest(p, r, g, b)], r, g, b);
}

double real_dist(const uint8_t *p, const double t[3]) {
    double dr = p[0] - t[0], dg = p[1] - t[1], db = p[2] - t[2];
    return std::sqrt(dr * dr + dg * dg + db * db);
}

double real_min_dist(const Palette &p, const double t[3]) {
    double m = 1e30;
    for (int j = 0; j < p.count; j++) m = std::min(m, real_dist(&p.rgb[3 * j], t));
    return m;
}

int round_half_up(double x) { return (int)std::floor(x + 0.5 + 1e-9); }

std::vector<Palette> test_palettes() {
    std::mt19937 rng(4006);
    std::uniform_int_distribution<int> byte(0, 255);
    std::vector<Palette> out;
    auto make = [&](const std::string &name, int count, auto fill) {
        Palette p{name, std::vector<uint8_t>(768), count};
        for (int i = 0; i < 256; i++) {
            for (int c = 0; c < 3; c++) p.rgb[3 * i + c] = (uint8_t)byte(rng);  // junk beyond count
            if (i < count) fill(i, &p.rgb[3 * i]);
        }
        out.push_back(p);
    };
    make("uniform", 256, [&](int, uint8_t *c) { for (int k = 0; k < 3; k++) c[k] = (uint8_t)byte(rng); });
    make("duplicates", 256, [&](int, uint8_t *c) { for (int k = 0; k < 3; k++) c[k] = (uint8_t)(byte(rng) / 64 * 85); });
    make("grey", 256, [&](int i, uint8_t *c) { c[0] = c[1] = c[2] = (uint8_t)(255 - i); });
    make("rgb332", 256, [&](int i, uint8_t *c) {
        c[0] = (uint8_t)(((i >> 5) * 255 + 3) / 7);
        c[1] = (uint8_t)((((i >> 2) & 7) * 255 + 3) / 7);
        c[2] = (uint8_t)((i & 3) * 85);
    });
    make("clustered", 256, [&](int i, uint8_t *c) {
        for (int k = 0; k < 3; k++) c[k] = (uint8_t)std::min(255, (i % 4) * 60 + byte(rng) % 12);
    });
    make("one", 1, [&](int, uint8_t *c) { c[0] = 10, c[1] = 200, c[2] = 30; });
    make("two", 2, [&](int i, uint8_t *c) { c[0] = c[1] = c[2] = (uint8_t)(i * 255); });
    make("uniform17", 17, [&](int, uint8_t *c) { for (int k = 0; k < 3; k++) c[k] = (uint8_t)byte(rng); });
    make("uniform100", 100, [&](int, uint8_t *c) { for (int k = 0; k < 3; k++) c[k] = (uint8_t)byte(rng); });
    // Greens 0, 2, 4, ...: an odd query lies exactly between two entries, and the lower
    // index is on the lower side (found second by an upward-first scan): the tie rule.
    make("even_greens", 128, [&](int i, uint8_t *c) { c[0] = 9, c[1] = (uint8_t)(2 * i), c[2] = 9; });
    make("even", 256, [&](int, uint8_t *c) { for (int k = 0; k < 3; k++) c[k] = (uint8_t)(byte(rng) & ~7); });
    make("reds", 64, [&](int i, uint8_t *c) { c[0] = (uint8_t)(i * 4), c[1] = (uint8_t)(i % 3), c[2] = 0; });
    return out;
}

bool has_duplicates(const Palette &p) {
    for (int i = 0; i < p.count; i++)
        for (int j = 0; j < i; j++)
            if (!std::memcmp(&p.rgb[3 * i], &p.rgb[3 * j], 3)) return true;
    return false;
}

}  // namespace

TEST(PaletteSearch, MatchesBruteForceIncludingTies) {
    std::mt19937 rng(7);
    std::uniform_int_distribution<int> byte(0, 255);
    for (const Palette &p : test_palettes()) {
        fx_palette_search s;
        fx_palette_search_init(&s, p.rgb.data(), p.count);
        int wrong = 0;
        for (int q = 0; q < 60000; q++) {
            int r = byte(rng), g = byte(rng), b = byte(rng);
            if (q < 4096)  // the RGB444 grid and the palette's own colours: ties and exact hits
                r = (q >> 8) * 17, g = ((q >> 4) & 15) * 17, b = (q & 15) * 17;
            else if (q < 8192)  // odd channels: between the entries of the "even" palettes
                r = 9 + (q & 1) * 4, g = (q * 2 + 1) & 255, b = 9 + ((q >> 1) & 1) * 4;
            else if (q < 8192 + 256 && q - 8192 < p.count)
                r = p.rgb[3 * (q - 8192)], g = p.rgb[3 * (q - 8192) + 1], b = p.rgb[3 * (q - 8192) + 2];
            int got = fx_palette_nearest(&s, r, g, b), want = brute_nearest(p, r, g, b);
            if (got != want && wrong++ < 5)
                ADD_FAILURE() << p.name << " (" << r << "," << g << "," << b << "): " << got << " vs " << want;
        }
        EXPECT_EQ(wrong, 0) << p.name;
    }
}

TEST(PaletteSearch, RgbLutIsTheNearestOfEachCell) {
    for (const Palette &p : test_palettes()) {
        if (p.count != 256) continue;
        std::vector<uint8_t> lut(4096 + 16, 0xA5);
        fx_palette_build_lut(p.rgb.data(), lut.data());
        for (int cell = 0; cell < 4096; cell++)
            ASSERT_EQ(lut[cell], brute_nearest(p, (cell >> 8) * 17, ((cell >> 4) & 15) * 17, (cell & 15) * 17))
                << p.name << " cell " << cell;
        EXPECT_EQ(lut[4096], 0xA5);
    }
}

// Every entry picks a nearest palette colour to the double-precision shade rounded to 8
// bits, and is within sqrt(3) (the rounding) of the best for the unrounded shade.
TEST(PaletteColormap, EachEntryIsANearestColourToTheShade) {
    for (const Palette &p : test_palettes()) {
        for (int rows : {2, 3, 16, 17, 32, 128, 256}) {
            std::vector<uint8_t> map((size_t)rows * 256 + 64, 0xA5);
            ASSERT_EQ(fx_colormap_build(p.rgb.data(), p.count, rows, map.data()), FX_OK);
            EXPECT_EQ(map[(size_t)rows * 256], 0xA5) << "wrote past the table";
            double worst_excess = 0;
            for (int L = 0; L < rows; L++) {
                for (int i = 0; i < 256; i++) {
                    uint8_t got = map[(size_t)L * 256 + i];
                    if (i >= p.count) {
                        ASSERT_EQ(got, 0);
                        continue;
                    }
                    ASSERT_LT(got, p.count);
                    double t[3];
                    int ti[3];
                    for (int c = 0; c < 3; c++) {
                        t[c] = p.rgb[3 * i + c] * (double)L / (rows - 1);
                        ti[c] = round_half_up(t[c]);
                    }
                    ASSERT_EQ(dist2(&p.rgb[3 * got], ti[0], ti[1], ti[2]), min_dist2(p, ti[0], ti[1], ti[2]))
                        << p.name << " rows " << rows << " L " << L << " i " << i;
                    worst_excess = std::max(worst_excess, real_dist(&p.rgb[3 * got], t) - real_min_dist(p, t));
                }
            }
            EXPECT_LE(worst_excess, std::sqrt(3.0) + 1e-9) << p.name << " rows " << rows;
            if (!has_duplicates(p)) {
                for (int i = 0; i < p.count; i++) ASSERT_EQ(map[(size_t)(rows - 1) * 256 + i], i) << p.name;
            }
            int black = brute_nearest(p, 0, 0, 0);
            for (int i = 0; i < p.count; i++) ASSERT_EQ(map[i], black) << p.name;
        }
    }
}

TEST(PaletteColormap, FogRowsBlendTowardsTheFogColour) {
    const uint8_t fogs[][3] = {{128, 128, 140}, {255, 255, 255}, {0, 0, 0}, {200, 30, 90}};
    for (const Palette &p : test_palettes()) {
        for (const auto &fog : fogs) {
            const int rows = 32;
            std::vector<uint8_t> map(rows * 256);
            ASSERT_EQ(fx_fogmap_build(p.rgb.data(), p.count, rows, fog, map.data()), FX_OK);
            for (int F = 0; F < rows; F++) {
                for (int i = 0; i < p.count; i++) {
                    int ti[3];
                    for (int c = 0; c < 3; c++) {
                        double f = (double)F / (rows - 1);
                        ti[c] = round_half_up(p.rgb[3 * i + c] * (1 - f) + fog[c] * f);
                    }
                    uint8_t got = map[F * 256 + i];
                    ASSERT_EQ(dist2(&p.rgb[3 * got], ti[0], ti[1], ti[2]), min_dist2(p, ti[0], ti[1], ti[2]))
                        << p.name << " F " << F << " i " << i;
                }
                for (int i = p.count; i < 256; i++) ASSERT_EQ(map[F * 256 + i], 0);
            }
            int fog_index = brute_nearest(p, fog[0], fog[1], fog[2]);
            for (int i = 0; i < p.count; i++) ASSERT_EQ(map[(rows - 1) * 256 + i], fog_index);
            if (!has_duplicates(p)) {
                for (int i = 0; i < p.count; i++) ASSERT_EQ(map[i], i);
            }
        }
    }
}

TEST(PaletteBlend, TranslucencyIsTheNearestToTheDoubleMix) {
    for (const Palette &p : test_palettes()) {
        for (int a : {0, 77, FX_BLEND_HALF, 255}) {
            std::vector<uint8_t> table(65536 + 64, 0xA5);
            ASSERT_EQ(fx_blendtable_build(p.rgb.data(), p.count, a, table.data()), FX_OK);
            EXPECT_EQ(table[65536], 0xA5);
            double worst_excess = 0;
            for (int s = 0; s < 256; s++) {
                for (int d = 0; d < 256; d++) {
                    uint8_t got = table[s * 256 + d];
                    if (s >= p.count || d >= p.count) {
                        ASSERT_EQ(got, 0);
                        continue;
                    }
                    double t[3];
                    int ti[3];
                    for (int c = 0; c < 3; c++) {
                        t[c] = p.rgb[3 * s + c] * (a / 255.0) + p.rgb[3 * d + c] * (1 - a / 255.0);
                        ti[c] = round_half_up(t[c]);
                    }
                    ASSERT_EQ(dist2(&p.rgb[3 * got], ti[0], ti[1], ti[2]), min_dist2(p, ti[0], ti[1], ti[2]))
                        << p.name << " a " << a << " src " << s << " dst " << d;
                    worst_excess = std::max(worst_excess, real_dist(&p.rgb[3 * got], t) - real_min_dist(p, t));
                }
            }
            EXPECT_LE(worst_excess, std::sqrt(3.0) + 1e-9) << p.name << " a " << a;
            if (!has_duplicates(p))
                for (int s = 0; s < p.count; s++)
                    for (int d = 0; d < p.count; d++) {
                        if (a == 255) {
                            ASSERT_EQ(table[s * 256 + d], s);
                        }
                        if (a == 0) {
                            ASSERT_EQ(table[s * 256 + d], d);
                        }
                    }
        }
    }
}

TEST(PaletteBlend, AdditiveIsTheNearestToTheSaturatedSum) {
    for (const Palette &p : test_palettes()) {
        std::vector<uint8_t> table(65536);
        ASSERT_EQ(fx_blendtable_build_additive(p.rgb.data(), p.count, table.data()), FX_OK);
        for (int s = 0; s < p.count; s++)
            for (int d = 0; d < p.count; d++) {
                int t[3];
                for (int c = 0; c < 3; c++) t[c] = std::min(255, p.rgb[3 * s + c] + p.rgb[3 * d + c]);
                uint8_t got = table[s * 256 + d];
                ASSERT_EQ(dist2(&p.rgb[3 * got], t[0], t[1], t[2]), min_dist2(p, t[0], t[1], t[2]))
                    << p.name << " src " << s << " dst " << d;
                ASSERT_EQ(got, table[d * 256 + s]) << "addition commutes";
            }
    }
}

TEST(PaletteTables, BadArgumentsWriteNothing) {
    std::vector<uint8_t> pal(768, 50), out(65536, 0xA5);
    const uint8_t fog[3] = {1, 2, 3};
    EXPECT_EQ(fx_colormap_build(nullptr, 256, 32, out.data()), FX_ERR_ARG);
    EXPECT_EQ(fx_colormap_build(pal.data(), 256, 32, nullptr), FX_ERR_ARG);
    EXPECT_EQ(fx_colormap_build(pal.data(), 0, 32, out.data()), FX_ERR_ARG);
    EXPECT_EQ(fx_colormap_build(pal.data(), 257, 32, out.data()), FX_ERR_ARG);
    EXPECT_EQ(fx_colormap_build(pal.data(), 256, 1, out.data()), FX_ERR_ARG);
    EXPECT_EQ(fx_colormap_build(pal.data(), 256, 257, out.data()), FX_ERR_ARG);
    EXPECT_EQ(fx_fogmap_build(pal.data(), 256, 32, nullptr, out.data()), FX_ERR_ARG);
    EXPECT_EQ(fx_fogmap_build(pal.data(), 256, 0, fog, out.data()), FX_ERR_ARG);
    EXPECT_EQ(fx_blendtable_build(pal.data(), 256, -1, out.data()), FX_ERR_ARG);
    EXPECT_EQ(fx_blendtable_build(pal.data(), 256, 256, out.data()), FX_ERR_ARG);
    EXPECT_EQ(fx_blendtable_build(pal.data(), 0, 128, out.data()), FX_ERR_ARG);
    EXPECT_EQ(fx_blendtable_build_additive(nullptr, 256, out.data()), FX_ERR_ARG);
    for (uint8_t v : out) ASSERT_EQ(v, 0xA5);
}

TEST(PaletteColormap, RowOfALevelIsTheRoundedScale) {
    for (unsigned rows = 2; rows <= 256; rows++)
        for (unsigned level = 0; level < 256; level++)
            ASSERT_EQ(fx_colormap_row(level, rows), round_half_up(level * (rows - 1) / 255.0))
                << "rows " << rows << " level " << level;
    EXPECT_EQ(fx_colormap_row(255, 32), 31);
    EXPECT_EQ(fx_colormap_row(0, 32), 0);
}

// Render level. A picture of flat palette colours is drawn twice by the rasteriser in
// RGB888: as is (-> the index image, each pixel's palette index) and lit by a level a
// (the same quads alpha-blended over black: round(c * a / 255), the RGB path's modulate).
// The palette path shades the index image with one colour-map look-up per pixel; the
// RGB reference is the lit picture quantised to the nearest palette entry.
namespace {

struct FlatScene {
    static constexpr int W = 48, H = 32;
    std::vector<int> quad_index;  // palette index of each 8x8 quad

    void draw(fx_context *ctx, const Palette &p, uint8_t alpha, bool blend) const {
        fx_state st;
        fx_state_default(&st);
        st.depth_test = 0;
        st.shade = FX_SHADE_FLAT;
        st.blend = blend ? FX_BLEND_ALPHA : FX_BLEND_OFF;
        fx_set_state(ctx, &st);
        for (size_t q = 0; q < quad_index.size(); q++) {
            int x0 = (int)(q % (W / 8)) * 8, y0 = (int)(q / (W / 8)) * 8;
            const uint8_t *c = &p.rgb[3 * quad_index[q]];
            auto v = [&](int x, int y) { return rt::V(16 * x, 16 * y, c[0], c[1], c[2], alpha); };
            fx_raster_vertex a = v(x0, y0), b = v(x0 + 8, y0), d = v(x0 + 8, y0 + 8), e = v(x0, y0 + 8);
            fx_raster_triangle(ctx, &a, &b, &d);
            fx_raster_triangle(ctx, &a, &d, &e);
        }
    }
};

std::vector<uint8_t> render_rgb(const FlatScene &sc, const Palette &p, uint8_t alpha, bool blend,
                                const uint8_t clear[3]) {
    rt::Target t(FlatScene::W, FlatScene::H, 8, FX_FMT_RGB888, true, 0, false);
    fx_set_clear_color(&t.ctx, clear[0], clear[1], clear[2]);
    t.run([&](fx_context *ctx) { sc.draw(ctx, p, alpha, blend); });
    EXPECT_TRUE(t.guards_ok());
    return std::vector<uint8_t>(t.frame.begin(), t.frame.begin() + 3 * FlatScene::W * FlatScene::H);
}

std::vector<int> to_indices(const std::vector<uint8_t> &rgb, const Palette &p) {
    std::vector<int> idx(rgb.size() / 3);
    for (size_t i = 0; i < idx.size(); i++) idx[i] = brute_nearest(p, rgb[3 * i], rgb[3 * i + 1], rgb[3 * i + 2]);
    return idx;
}

FlatScene scene_for(const Palette &p) {
    FlatScene sc;
    for (int q = 0; q < (FlatScene::W / 8) * (FlatScene::H / 8); q++) sc.quad_index.push_back((q * 37 + 11) % p.count);
    return sc;
}

}  // namespace

TEST(PaletteRender, ColormapShadingMatchesTheQuantisedRgbRender) {
    const uint8_t black[3] = {0, 0, 0};
    for (const Palette &p : test_palettes()) {
        if (p.count < 17 || has_duplicates(p)) continue;
        FlatScene sc = scene_for(p);
        std::vector<int> index_image = to_indices(render_rgb(sc, p, 255, false, black), p);
        for (int rows : {32, 256}) {
            std::vector<uint8_t> map((size_t)rows * 256);
            ASSERT_EQ(fx_colormap_build(p.rgb.data(), p.count, rows, map.data()), FX_OK);
            int differ = 0;
            for (int a : {0, 37, 100, 128, 200, 254, 255}) {
                std::vector<uint8_t> lit = render_rgb(sc, p, (uint8_t)a, true, black);
                std::vector<int> want = to_indices(lit, p);
                int row = fx_colormap_row((unsigned)a, (unsigned)rows);
                for (size_t i = 0; i < want.size(); i++) {
                    int got = map[(size_t)row * 256 + index_image[i]];
                    if (rows == 256) {
                        // one row per level: the same rounding as the rasteriser, the same bytes
                        ASSERT_EQ(got, want[i]) << p.name << " a " << a << " pixel " << i;
                        continue;
                    }
                    // 32 rows: the level is rounded to a row (at most 255/62 = 4.1 per channel
                    // off), so the pick may differ but is within that of the reference's error.
                    differ += got != want[i];
                    double t[3] = {(double)lit[3 * i], (double)lit[3 * i + 1], (double)lit[3 * i + 2]};
                    double slack = 2 * std::sqrt(3.0) * (255.0 / 62 + 1);
                    ASSERT_LE(real_dist(&p.rgb[3 * got], t), real_min_dist(p, t) + slack)
                        << p.name << " a " << a << " pixel " << i;
                }
            }
            if (rows == 32) {
                std::printf("[ palette ] %-10s 32-row colour map vs RGB render: %d of %zu pixels pick another entry\n",
                            p.name.c_str(), differ, 7 * index_image.size());
                // Measured (of 10752 per palette); bounded 5 % + 16 above.
                const std::map<std::string, int> measured = {{"uniform", 320},    {"grey", 5824},
                                                             {"rgb332", 640},     {"uniform17", 192},
                                                             {"uniform100", 448}, {"even_greens", 4416},
                                                             {"reds", 2368}};
                auto m = measured.find(p.name);
                ASSERT_NE(m, measured.end()) << "no measured figure for palette " << p.name;
                EXPECT_LE(differ, m->second + m->second / 20 + 16) << p.name;
            }
        }
    }
}

TEST(PaletteRender, BlendTableMatchesTheQuantisedRgbTranslucency) {
    for (const Palette &p : test_palettes()) {
        if (p.count < 17 || has_duplicates(p)) continue;
        FlatScene sc = scene_for(p);
        for (int dst : {0, 5, p.count - 1}) {
            const uint8_t *bg = &p.rgb[3 * dst];
            for (int a : {FX_BLEND_HALF, 77, 230}) {
                std::vector<uint8_t> table(65536);
                ASSERT_EQ(fx_blendtable_build(p.rgb.data(), p.count, a, table.data()), FX_OK);
                std::vector<uint8_t> mixed = render_rgb(sc, p, (uint8_t)a, true, bg);
                std::vector<int> want = to_indices(mixed, p);
                const uint8_t black[3] = {0, 0, 0};
                std::vector<int> src = to_indices(render_rgb(sc, p, 255, false, black), p);
                for (size_t i = 0; i < want.size(); i++)
                    ASSERT_EQ(table[src[i] * 256 + dst], want[i]) << p.name << " a " << a << " pixel " << i;
            }
        }
    }
}
