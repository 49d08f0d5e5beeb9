// raster_util.h — helpers for the test_raster_* tests: a render target with guard bytes
// around every buffer, the flushed bands assembled into one frame, and an independent
// edge-function coverage reference (64-bit, top-left rule) to check the span rasteriser.
#pragma once

#include <cstdint>
#include <cstring>
#include <functional>
#include <random>
#include <vector>

#include "fixel/fx_render.h"

namespace rt {

constexpr size_t kGuard = 64;
constexpr uint8_t kGuardByte = 0xA5;

// A buffer with kGuard bytes of 0xA5 before and after; data() is aligned to 8.
struct Guarded {
    std::vector<uint8_t> mem;
    size_t n = 0;
    explicit Guarded(size_t bytes = 0) { resize(bytes); }
    void resize(size_t bytes) {
        n = bytes;
        mem.assign(bytes + 2 * kGuard, kGuardByte);
    }
    uint8_t *data() { return mem.data() + kGuard; }
    bool intact() const {
        for (size_t i = 0; i < kGuard; i++)
            if (mem[i] != kGuardByte || mem[kGuard + n + i] != kGuardByte)
                return false;
        return true;
    }
};

struct FlushEvent {
    char kind;  // 'f' flush, 'w' wait
    int y, h;
    const void *buf;
};

struct Target {
    fx_target_config cfg{};
    fx_context ctx{};
    Guarded color[2], depth, arena;
    std::vector<uint8_t> frame;  // the assembled frame, stride = band stride
    std::vector<FlushEvent> events;
    int band_stride = 0;
    fx_status init_status = FX_OK;

    Target(int w, int h, int band_h, fx_format fmt, bool two = false, size_t arena_bytes = 0,
           bool with_depth = true, const uint8_t *pal = nullptr, const uint8_t *lut = nullptr) {
        size_t cb = fx_band_color_bytes(fmt, w, band_h);
        color[0].resize(cb);
        if (two)
            color[1].resize(cb);
        depth.resize((size_t)w * band_h * 2);
        cfg.width = w;
        cfg.height = h;
        cfg.band_height = band_h;
        cfg.format = fmt;
        cfg.color[0] = color[0].data();
        cfg.color[1] = two ? color[1].data() : nullptr;
        cfg.depth = with_depth ? (uint16_t *)(void *)depth.data() : nullptr;
        cfg.palette = pal;
        cfg.palette_lut = lut;
        cfg.flush = &Target::on_flush;
        cfg.wait = &Target::on_wait;
        cfg.user = this;
        if (arena_bytes) {
            arena.resize(arena_bytes);
            cfg.bin_arena = arena.data();
            cfg.bin_arena_bytes = arena_bytes;
        }
        band_stride = (int)(cb / (fmt == FX_FMT_MONO1_PAGE ? (band_h + 7) / 8 : band_h));
        frame.assign(fx_band_color_bytes(fmt, w, h) + (size_t)band_stride * 8, 0);
        init_status = fx_context_init(&ctx, &cfg);
    }
    static void on_flush(void *user, int x, int y, int w, int h, const void *px) {
        Target *t = (Target *)user;
        (void)x;
        (void)w;
        t->events.push_back({'f', y, h, px});
        size_t rows = t->cfg.format == FX_FMT_MONO1_PAGE ? (size_t)(h + 7) / 8 : (size_t)h;
        size_t off = t->cfg.format == FX_FMT_MONO1_PAGE ? (size_t)(y / 8) : (size_t)y;
        std::memcpy(t->frame.data() + off * t->band_stride, px, rows * t->band_stride);
    }
    static void on_wait(void *user, const void *px) {
        Target *t = (Target *)user;
        t->events.push_back({'w', 0, 0, px});
    }
    bool guards_ok() const {
        return color[0].intact() && color[1].intact() && depth.intact() && arena.intact();
    }
    // Run one frame: draw() is the app's draw calls, re-run as the frame loop asks.
    int run(const std::function<void(fx_context *)> &draw) {
        int passes = 0;
        fx_frame_begin(&ctx);
        do {
            draw(&ctx);
            passes++;
        } while (fx_frame_next(&ctx));
        return passes;
    }
    uint16_t px16(int x, int y) const {
        uint16_t v;
        std::memcpy(&v, frame.data() + (size_t)y * band_stride + 2 * (size_t)x, 2);
        return v;
    }
    uint8_t px8(int x, int y) const { return frame[(size_t)y * band_stride + (size_t)x]; }
};

inline fx_raster_vertex V(int32_t x16, int32_t y16, uint8_t r = 255, uint8_t g = 255,
                          uint8_t b = 255, uint8_t a = 255, uint32_t z = 0, fx32 w = FX_ONE) {
    fx_raster_vertex v{};
    v.x = x16;
    v.y = y16;
    v.z = z;
    v.w = w;
    v.r = r;
    v.g = g;
    v.b = b;
    v.a = a;
    return v;
}

// Reference coverage: edge functions in int64 at pixel centres, top-left rule (y down).
// Returns true when pixel (px, py) is covered, for either winding.
inline bool covers(const fx_raster_vertex &a0, const fx_raster_vertex &b0,
                   const fx_raster_vertex &c0, int px, int py) {
    const fx_raster_vertex *a = &a0, *b = &b0, *c = &c0;
    int64_t area = (int64_t)(b->x - a->x) * (c->y - a->y) - (int64_t)(c->x - a->x) * (b->y - a->y);
    if (area == 0)
        return false;
    if (area < 0)
        std::swap(b, c);  // make it clockwise on screen (area > 0)
    const int64_t X = 16LL * px + 8, Y = 16LL * py + 8;
    const fx_raster_vertex *e[3][2] = {{a, b}, {b, c}, {c, a}};
    for (auto &ed : e) {
        int64_t x0 = ed[0]->x, y0 = ed[0]->y, x1 = ed[1]->x, y1 = ed[1]->y;
        // Inside (clockwise on a y-down screen) is where this is > 0.
        int64_t f = (x1 - x0) * (Y - y0) - (y1 - y0) * (X - x0);
        if (f < 0)
            return false;
        if (f == 0) {
            // On the edge: in only for a top edge (horizontal, interior below) or a left edge.
            bool top = y0 == y1 && x1 > x0;  // clockwise: a top edge runs rightwards
            bool left = y1 < y0;             // clockwise: a left edge runs upwards
            if (!top && !left)
                return false;
        }
    }
    return true;
}

}  // namespace rt
