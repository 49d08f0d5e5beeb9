// Pixel formats: every format's packing against hand-computed bytes, including both
// RGB565 byte orders, the MONO1 page bits, the I8 look-up table and the Bayer pattern.
#include <gtest/gtest.h>

#include "raster_util.h"

using rt::Target;
using rt::V;

namespace {

// A full-target quad (two triangles) in one flat colour.
void fill(fx_context *ctx, uint8_t r, uint8_t g, uint8_t b, int w, int h, bool dither = false) {
    fx_state st;
    fx_state_default(&st);
    st.depth_test = 0;
    st.shade = FX_SHADE_FLAT;
    st.dither = dither;
    fx_set_state(ctx, &st);
    fx_raster_vertex a = V(0, 0, r, g, b), c = V(16 * w, 0, r, g, b), d = V(16 * w, 16 * h, r, g, b),
                     e = V(0, 16 * h, r, g, b);
    fx_raster_triangle(ctx, &a, &c, &d);
    fx_raster_triangle(ctx, &a, &d, &e);
}

std::vector<uint8_t> render(fx_format fmt, uint8_t r, uint8_t g, uint8_t b, bool dither = false,
                            int w = 8, int h = 8, const uint8_t *pal = nullptr,
                            const uint8_t *lut = nullptr) {
    Target t(w, h, h, fmt, false, 0, false, pal, lut);
    EXPECT_EQ(t.init_status, FX_OK);
    t.run([&](fx_context *ctx) { fill(ctx, r, g, b, w, h, dither); });
    EXPECT_TRUE(t.guards_ok());
    t.frame.resize(fx_band_color_bytes(fmt, w, h));
    return t.frame;
}

}  // namespace

TEST(RasterFormats, BandBufferSizes) {
    EXPECT_EQ(fx_band_color_bytes(FX_FMT_RGB565_LE, 240, 10), 4800u);
    EXPECT_EQ(fx_band_color_bytes(FX_FMT_RGB565_BE, 240, 10), 4800u);
    EXPECT_EQ(fx_band_color_bytes(FX_FMT_RGB888, 240, 10), 7200u);
    EXPECT_EQ(fx_band_color_bytes(FX_FMT_RGB332, 240, 10), 2400u);
    EXPECT_EQ(fx_band_color_bytes(FX_FMT_L8, 240, 10), 2400u);
    EXPECT_EQ(fx_band_color_bytes(FX_FMT_I8, 240, 10), 2400u);
    EXPECT_EQ(fx_band_color_bytes(FX_FMT_MONO1_PAGE, 128, 16), 256u);
    EXPECT_EQ(fx_band_color_bytes(FX_FMT_COUNT, 128, 16), 0u);
}

TEST(RasterFormats, Rgb565BothByteOrders) {
    // (200, 100, 50): r5 = 200 >> 3 = 25, g6 = 100 >> 2 = 25, b5 = 50 >> 3 = 6
    // -> 11001 011001 00110 = 0xCB26; LE bytes 26 CB, BE bytes CB 26.
    auto le = render(FX_FMT_RGB565_LE, 200, 100, 50);
    auto be = render(FX_FMT_RGB565_BE, 200, 100, 50);
    for (size_t i = 0; i < le.size(); i += 2) {
        ASSERT_EQ(le[i], 0x26) << i;
        ASSERT_EQ(le[i + 1], 0xCB) << i;
        ASSERT_EQ(be[i], 0xCB) << i;
        ASSERT_EQ(be[i + 1], 0x26) << i;
    }
    auto white = render(FX_FMT_RGB565_BE, 255, 255, 255);
    EXPECT_EQ(white[0], 0xFF);
    EXPECT_EQ(white[1], 0xFF);
}

TEST(RasterFormats, Rgb888Rgb332L8) {
    auto c888 = render(FX_FMT_RGB888, 12, 34, 56);
    for (size_t i = 0; i < c888.size(); i += 3) {
        ASSERT_EQ(c888[i], 12);
        ASSERT_EQ(c888[i + 1], 34);
        ASSERT_EQ(c888[i + 2], 56);
    }
    // 332: r3 = 200 >> 5 = 6, g3 = 100 >> 5 = 3, b2 = 50 >> 6 = 0 -> 110 011 00 = 0xCC
    auto c332 = render(FX_FMT_RGB332, 200, 100, 50);
    EXPECT_EQ(c332[0], 0xCC);
    EXPECT_EQ(c332[63], 0xCC);
    // L8: (77*200 + 150*100 + 29*50 + 128) >> 8 = (15400 + 15000 + 1450 + 128) >> 8 = 124
    auto l8 = render(FX_FMT_L8, 200, 100, 50);
    EXPECT_EQ(l8[0], 124);
    EXPECT_EQ(l8[63], 124);
    EXPECT_EQ(render(FX_FMT_L8, 255, 255, 255)[5], 255);
    EXPECT_EQ(render(FX_FMT_L8, 0, 0, 0)[5], 0);
}

TEST(RasterFormats, PaletteLutIsNearestEntry) {
    uint8_t pal[768] = {};
    // a grey ramp in 0..15, pure red at 100, and a colour at 200 equal to entry 201
    for (int i = 0; i < 16; i++)
        pal[3 * i] = pal[3 * i + 1] = pal[3 * i + 2] = (uint8_t)(i * 17);
    for (int i = 16; i < 256; i++)
        pal[3 * i] = 1, pal[3 * i + 1] = 2, pal[3 * i + 2] = 250;  // far from most cells
    pal[300] = 255, pal[301] = 0, pal[302] = 0;                    // entry 100: red
    uint8_t lut[4096];
    fx_palette_build_lut(pal, lut);
    EXPECT_EQ(lut[0x000], 0);     // black
    EXPECT_EQ(lut[0xFFF], 15);    // white
    EXPECT_EQ(lut[0x777], 7);     // grey 119
    EXPECT_EQ(lut[0xF00], 100);   // red
    EXPECT_EQ(lut[0x00F], 16);    // blue-ish: first of the equal entries 16..255
    // Brute force for every cell.
    for (int c = 0; c < 4096; c++) {
        int r = (c >> 8) * 17, g = ((c >> 4) & 15) * 17, b = (c & 15) * 17, best = 0, bd = 1 << 30;
        for (int i = 0; i < 256; i++) {
            int d = (r - pal[3 * i]) * (r - pal[3 * i]) + (g - pal[3 * i + 1]) * (g - pal[3 * i + 1]) +
                    (b - pal[3 * i + 2]) * (b - pal[3 * i + 2]);
            if (d < bd)
                bd = d, best = i;
        }
        ASSERT_EQ(lut[c], best) << c;
    }
    // I8 target: (200, 100, 50) -> RGB444 cell (12, 6, 3) = 0xC63 -> lut entry.
    auto i8 = render(FX_FMT_I8, 200, 100, 50, false, 8, 8, pal, lut);
    EXPECT_EQ(i8[0], lut[0xC63]);
    auto red = render(FX_FMT_I8, 250, 3, 3, false, 8, 8, pal, lut);
    EXPECT_EQ(red[10], 100);
}

TEST(RasterFormats, Mono1PageLayout) {
    // 16 x 16 target, band 16: two pages of 16 bytes. A white rectangle covering rows 3..10,
    // columns 2..5 lights bits 3..7 of page 0 and bits 0..2 of page 1 in those columns.
    Target t(16, 16, 16, FX_FMT_MONO1_PAGE, false, 0, false);
    t.run([](fx_context *ctx) {
        fx_state st;
        fx_state_default(&st);
        st.depth_test = 0;
        fx_set_state(ctx, &st);
        fx_raster_vertex a = V(16 * 2, 16 * 3), b = V(16 * 6, 16 * 3), c = V(16 * 6, 16 * 11),
                         d = V(16 * 2, 16 * 11);
        fx_raster_triangle(ctx, &a, &b, &c);
        fx_raster_triangle(ctx, &a, &c, &d);
    });
    for (int x = 0; x < 16; x++) {
        bool in = x >= 2 && x < 6;
        EXPECT_EQ(t.frame[x], in ? 0xF8 : 0x00) << x;
        EXPECT_EQ(t.frame[16 + x], in ? 0x07 : 0x00) << x;
    }
    // Threshold at 50 % luminance: 127 is off, 128 is on.
    EXPECT_EQ(render(FX_FMT_MONO1_PAGE, 127, 127, 127)[0], 0x00);
    EXPECT_EQ(render(FX_FMT_MONO1_PAGE, 128, 128, 128)[0], 0xFF);
    // The clear colour is packed too.
    Target w(8, 8, 8, FX_FMT_MONO1_PAGE, false, 0, false);
    fx_set_clear_color(&w.ctx, 255, 255, 255);
    w.run([](fx_context *) {});
    EXPECT_EQ(w.frame[0], 0xFF);
}

TEST(RasterFormats, BayerDitherOnAFlatColour) {
    static const int bayer[4][4] = {{0, 8, 2, 10}, {12, 4, 14, 6}, {3, 11, 1, 9}, {15, 7, 13, 5}};
    // RGB565 grey 100: r, b drop 3 bits (100 = 12 * 8 + 4), g drops 2 (100 = 25 * 4 + 0).
    // With dither the threshold adds t/16 of a step: r5 = (100 + (t*8 >> 4)) >> 3.
    auto on = render(FX_FMT_RGB565_LE, 100, 100, 100, true);
    auto off = render(FX_FMT_RGB565_LE, 100, 100, 100, false);
    int distinct = 0;
    for (int y = 0; y < 8; y++)
        for (int x = 0; x < 8; x++) {
            int t = bayer[y & 3][x & 3];
            int r5 = (100 + ((t * 8) >> 4)) >> 3, g6 = (100 + ((t * 4) >> 4)) >> 2;
            uint16_t want = (uint16_t)(r5 << 11 | g6 << 5 | r5);
            uint16_t got = (uint16_t)(on[2 * (y * 8 + x)] | on[2 * (y * 8 + x) + 1] << 8);
            ASSERT_EQ(got, want) << x << "," << y;
            distinct += got != (uint16_t)(off[0] | off[1] << 8);
            ASSERT_EQ(off[2 * (y * 8 + x)] | off[2 * (y * 8 + x) + 1] << 8, 12 << 11 | 25 << 5 | 12);
        }
    EXPECT_EQ(distinct, 4 * 8);  // t >= 8 bumps r and b by one: half of the pixels
    // MONO1 with dither: grey 128 lights the pixels whose threshold 16t + 8 <= 128 (t <= 7).
    auto mono = render(FX_FMT_MONO1_PAGE, 128, 128, 128, true);
    for (int x = 0; x < 8; x++)
        for (int y = 0; y < 8; y++)
            ASSERT_EQ((mono[x] >> y) & 1, bayer[y & 3][x & 3] <= 7 ? 1 : 0) << x << "," << y;
    // RGB332 and I8 dither too; RGB888 and L8 do not change.
    auto d332 = render(FX_FMT_RGB332, 100, 100, 100, true);
    EXPECT_EQ(d332[0], 0x6D);      // t = 0: 011 011 01
    EXPECT_EQ(d332[3 * 8], 0x92);  // t = 15 at (0, 3): (100 + 30) >> 5 = 4, (100 + 60) >> 6 = 2
    EXPECT_EQ(render(FX_FMT_RGB888, 100, 100, 100, true), render(FX_FMT_RGB888, 100, 100, 100, false));
    EXPECT_EQ(render(FX_FMT_L8, 100, 100, 100, true), render(FX_FMT_L8, 100, 100, 100, false));
}

TEST(RasterFormats, DitherIsKeyedToFrameCoordinatesAcrossBands) {
    // Bands of 3 rows (not a multiple of 4): the pattern must continue seamlessly.
    Target a(12, 12, 12, FX_FMT_RGB565_BE), b(12, 12, 3, FX_FMT_RGB565_BE, true);
    for (Target *t : {&a, &b})
        t->run([](fx_context *ctx) { fill(ctx, 90, 150, 33, 12, 12, true); });
    EXPECT_EQ(a.frame, b.frame);
}
