/*
 * core_harness.h — drives fixel's renderer (the code under test) for the conformance
 * suites: a target whose band buffers are surrounded by guard bytes, the band loop
 * (picture or bin mode), and the flushed bands assembled into one full frame (colour bytes
 * in the target format, plus the depth of every band, copied at flush time).
 *
 * It only calls the public API; it shares nothing with the oracle (tests/reference).
 */
#ifndef FIXEL_TESTS_CORE_HARNESS_H
#define FIXEL_TESTS_CORE_HARNESS_H

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

#include "fixel/fx_render.h"
#include "reference/fxref_scenes.h"

namespace harness {

constexpr size_t kGuard = 64;
constexpr uint8_t kGuardByte = 0xA5;

// A caller buffer with kGuard bytes of a known pattern on each side.
class Guarded {
public:
    explicit Guarded(size_t bytes = 0) { resize(bytes); }
    void resize(size_t bytes) {
        n_ = bytes;
        mem_.assign(bytes + 2 * kGuard, kGuardByte);
    }
    void *data() { return n_ ? mem_.data() + kGuard : nullptr; }
    size_t size() const { return n_; }
    bool intact() const {
        for (size_t i = 0; i < kGuard; ++i)
            if (mem_[i] != kGuardByte || mem_[kGuard + n_ + i] != kGuardByte) return false;
        return true;
    }

private:
    size_t n_ = 0;
    std::vector<uint8_t> mem_;
};

inline int bytes_pp(fx_format f) {
    switch (f) {
    case FX_FMT_RGB565_LE: case FX_FMT_RGB565_BE: return 2;
    case FX_FMT_RGB888: return 3;
    default: return 1;
    }
}

struct Options {
    int width = 64, height = 64;
    int band_height = 0;       // 0: full height
    fx_format format = FX_FMT_RGB888;
    bool depth = true;
    bool ping_pong = true;
    size_t arena_bytes = 0;    // > 0: bin mode
    uint8_t clear[3] = {0, 0, 0};
    uint16_t clear_depth = 65535;
};

class CoreTarget {
public:
    explicit CoreTarget(const Options &o) : o_(o) {
        if (o_.band_height <= 0) o_.band_height = o_.height;
        size_t cb = fx_band_color_bytes(o_.format, o_.width, o_.band_height);
        color_[0].resize(cb);
        if (o_.ping_pong) color_[1].resize(cb);
        if (o_.depth) depth_.resize((size_t)o_.width * o_.band_height * 2);
        if (o_.arena_bytes) arena_.resize(o_.arena_bytes);
        for (int i = 0; i < 256; ++i) {  // i8: the RGB332 cube
            palette_[3 * i] = (uint8_t)(((i >> 5) * 255 + 3) / 7);
            palette_[3 * i + 1] = (uint8_t)((((i >> 2) & 7) * 255 + 3) / 7);
            palette_[3 * i + 2] = (uint8_t)((i & 3) * 85);
        }
        fx_palette_build_lut(palette_, lut_);
        fx_target_config cfg;
        std::memset(&cfg, 0, sizeof cfg);
        cfg.width = o_.width;
        cfg.height = o_.height;
        cfg.band_height = o_.band_height;
        cfg.format = o_.format;
        cfg.color[0] = color_[0].data();
        cfg.color[1] = color_[1].data();
        cfg.depth = (uint16_t *)depth_.data();
        cfg.palette = palette_;
        cfg.palette_lut = lut_;
        cfg.flush = &CoreTarget::on_flush;
        cfg.wait = &CoreTarget::on_wait;
        cfg.user = this;
        cfg.bin_arena = arena_.data();
        cfg.bin_arena_bytes = arena_.size();
        init_status = fx_context_init(&ctx, &cfg);
        fx_set_clear_color(&ctx, o_.clear[0], o_.clear[1], o_.clear[2]);
        fx_set_clear_depth(&ctx, o_.clear_depth);
        row_bytes_ = o_.format == FX_FMT_MONO1_PAGE ? o_.width : (size_t)o_.width * bytes_pp(o_.format);
        size_t frame_rows = o_.format == FX_FMT_MONO1_PAGE ? (size_t)(o_.height + 7) / 8 : (size_t)o_.height;
        frame.assign(row_bytes_ * frame_rows, 0);
        frame_depth.assign((size_t)o_.width * o_.height, 0);
    }
    CoreTarget(const CoreTarget &) = delete;
    CoreTarget &operator=(const CoreTarget &) = delete;

    // One frame: `draw` is called once per pass of the band loop (once in bin mode).
    void render(const fx_state &st, const std::function<void(fx_context *)> &draw) {
        fx_set_state(&ctx, &st);
        bands = passes = 0;
        next_row = 0;
        band_order_ok = true;
        fx_frame_begin(&ctx);
        do {
            ++passes;
            draw(&ctx);
        } while (fx_frame_next(&ctx));
        frame_status = fx_frame_status(&ctx);
    }
    bool guards_intact() const {
        return color_[0].intact() && color_[1].intact() && depth_.intact() && arena_.intact();
    }
    const Options &options() const { return o_; }
    // RGB888 frame: the bytes as they are (only for FX_FMT_RGB888 targets).
    uint8_t px(int x, int y, int c) const { return frame[((size_t)y * o_.width + x) * 3 + c]; }
    bool lit(int x, int y) const {  // any non-zero byte of the pixel (clear must be 0)
        size_t bpp = bytes_pp(o_.format), at = ((size_t)y * o_.width + x) * bpp;
        for (size_t k = 0; k < bpp; ++k)
            if (frame[at + k]) return true;
        return false;
    }
    std::vector<uint8_t> coverage() const {
        std::vector<uint8_t> m((size_t)o_.width * o_.height);
        for (int y = 0; y < o_.height; ++y)
            for (int x = 0; x < o_.width; ++x) m[(size_t)y * o_.width + x] = lit(x, y);
        return m;
    }

    fx_context ctx;
    fx_status init_status = FX_OK, frame_status = FX_OK;
    std::vector<uint8_t> frame;          // the assembled frame, in the target's format
    std::vector<uint16_t> frame_depth;   // the assembled depth buffer
    int bands = 0, passes = 0, waits = 0;
    bool band_order_ok = true;

private:
    static void on_flush(void *user, int x, int y, int w, int h, const void *pixels) {
        CoreTarget *t = (CoreTarget *)user;
        const Options &o = t->o_;
        t->bands++;
        if (x != 0 || w != o.width || y != t->next_row || h < 1 || h > o.band_height || y + h > o.height) {
            t->band_order_ok = false;
            return;
        }
        t->next_row = y + h;
        if (o.format == FX_FMT_MONO1_PAGE)
            std::memcpy(t->frame.data() + (size_t)(y / 8) * t->row_bytes_, pixels, (size_t)((h + 7) / 8) * t->row_bytes_);
        else
            std::memcpy(t->frame.data() + (size_t)y * t->row_bytes_, pixels, (size_t)h * t->row_bytes_);
        if (o.depth)
            std::memcpy(t->frame_depth.data() + (size_t)y * o.width, t->depth_.data(), (size_t)w * h * 2);
    }
    static void on_wait(void *user, const void *) { ((CoreTarget *)user)->waits++; }

    Options o_;
    Guarded color_[2], depth_, arena_;
    uint8_t palette_[768], lut_[4096];
    size_t row_bytes_ = 0;
    int next_row = 0;
};

inline fx_state plain_state() {
    fx_state s;
    fx_state_default(&s);
    s.depth_test = 0;
    s.depth_write = 0;
    return s;
}

inline fx_raster_vertex rv(int32_t x16, int32_t y16, uint8_t r = 255, uint8_t g = 255, uint8_t b = 255,
                           uint8_t a = 255, uint32_t z = 0x80000000u, fx32 w = FX_ONE) {
    fx_raster_vertex v;
    v.x = x16;
    v.y = y16;
    v.z = z;
    v.w = w;
    v.r = r;
    v.g = g;
    v.b = b;
    v.a = a;
    v.u = v.v = 0;
    return v;
}

inline void draw_tri16(fx_context *ctx, const fxref::Tri16 &t) {
    fx_raster_vertex a = rv(t.x[0], t.y[0]), b = rv(t.x[1], t.y[1]), c = rv(t.x[2], t.y[2]);
    fx_raster_triangle(ctx, &a, &b, &c);
}

inline std::string tri_str(const fxref::Tri16 &t) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "(%s) %d,%d %d,%d %d,%d /16", fxref::kind_name(t.kind), t.x[0], t.y[0], t.x[1],
                  t.y[1], t.x[2], t.y[2]);
    return buf;
}

}  // namespace harness

#endif
