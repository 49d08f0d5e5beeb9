// fxref_scenes.cpp — deterministic test geometry (see fxref_scenes.h).
#include "reference/fxref_scenes.h"

#include <cmath>
#include <random>

namespace fxref {

const char *kind_name(int kind) {
    static const char *names[kKindCount] = {"random", "tiny", "sliver", "huge", "off-screen",
                                            "on-corners", "on-centres", "fan", "narrow"};
    return kind >= 0 && kind < kKindCount ? names[kind] : "?";
}

Vertex vertex16(int32_t x16, int32_t y16) {
    Vertex v;
    v.x = x16 / 16.0;
    v.y = y16 / 16.0;
    return v;
}

std::vector<uint8_t> coverage_mask(const Tri16 &t, int width, int height) {
    std::vector<uint8_t> m((size_t)width * height, 0);
    rasterize(vertex16(t.x[0], t.y[0]), vertex16(t.x[1], t.y[1]), vertex16(t.x[2], t.y[2]), false,
              0, 0, width, height, [&](const Fragment &f) { m[(size_t)f.y * width + f.x] = 1; });
    return m;
}

std::vector<Tri16> random_triangles(uint64_t seed, int count, int width, int height, int extent) {
    std::mt19937_64 rng(seed);
    auto uni = [&](int64_t lo, int64_t hi) { return (int32_t)(lo + (int64_t)(rng() % (uint64_t)(hi - lo + 1))); };
    const int W16 = width * 16, H16 = height * 16, E16 = extent * 16;
    std::vector<Tri16> out;
    while ((int)out.size() < count) {
        int kind = (int)(rng() % kKindCount);
        Tri16 t{};
        t.kind = kind;
        switch (kind) {
        case kRandom:
            for (int k = 0; k < 3; ++k) { t.x[k] = uni(0, W16); t.y[k] = uni(0, H16); }
            break;
        case kTiny: {  // within a couple of pixels: often covers 0 or 1 centre
            int32_t cx = uni(0, W16), cy = uni(0, H16), r = uni(1, 40);
            for (int k = 0; k < 3; ++k) { t.x[k] = cx + uni(-r, r); t.y[k] = cy + uni(-r, r); }
            break;
        }
        case kSliver: {  // a long edge and a third vertex within a few 1/16 of it
            int32_t ax = uni(-E16 / 2, W16 + E16 / 2), ay = uni(-E16 / 2, H16 + E16 / 2);
            int32_t bx = uni(-E16 / 2, W16 + E16 / 2), by = uni(-E16 / 2, H16 + E16 / 2);
            int32_t s = uni(0, 1024);
            t.x[0] = ax; t.y[0] = ay; t.x[1] = bx; t.y[1] = by;
            t.x[2] = (int32_t)(ax + (int64_t)(bx - ax) * s / 1024) + uni(-6, 6);
            t.y[2] = (int32_t)(ay + (int64_t)(by - ay) * s / 1024) + uni(-6, 6);
            break;
        }
        case kHuge:  // vertices far outside on every side
            for (int k = 0; k < 3; ++k) { t.x[k] = uni(-E16, W16 + E16); t.y[k] = uni(-E16, H16 + E16); }
            break;
        case kOffScreen:  // one vertex inside, the others anywhere around
            t.x[0] = uni(0, W16); t.y[0] = uni(0, H16);
            for (int k = 1; k < 3; ++k) { t.x[k] = uni(-E16 / 2, W16 + E16 / 2); t.y[k] = uni(-E16 / 2, H16 + E16 / 2); }
            break;
        case kOnCorners:  // pixel corners: edges run through many centres' neighbours
        case kOnCentres:  // pixel centres: many centres lie exactly on edges (fill rule ties)
            for (int k = 0; k < 3; ++k) {
                t.x[k] = uni(-2, width + 2) * 16 + (kind == kOnCentres ? 8 : 0);
                t.y[k] = uni(-2, height + 2) * 16 + (kind == kOnCentres ? 8 : 0);
            }
            // Axis-aligned edges are where top and left ties live: force one sometimes.
            if (rng() % 2) t.y[1] = t.y[0];
            if (rng() % 2) t.x[2] = t.x[1];
            break;
        case kNarrow: {  // tall and at most 2 px wide, y often on a row of centres: the
                         // edge walk's start and the split at the middle vertex
            int32_t cx = uni(0, W16), cy = uni(0, H16);
            for (int k = 0; k < 3; ++k) {
                t.x[k] = cx + uni(-16, 16);
                t.y[k] = cy + uni(-H16 / 2, H16 / 2);
                if (rng() % 2) t.y[k] = t.y[k] / 16 * 16 + 8;
            }
            break;
        }
        case kFan: {  // a fan around a centre: consecutive triangles share an edge
            int32_t cx = uni(0, W16), cy = uni(0, H16);
            int spokes = 3 + (int)(rng() % 6);
            double r = uni(16, W16);
            double a0 = (rng() % 1000) / 1000.0 * 6.283185307179586;
            std::vector<int32_t> px, py;
            for (int s = 0; s <= spokes; ++s) {
                double a = a0 + 6.283185307179586 * s / spokes;
                px.push_back(s == spokes ? px[0] : cx + (int32_t)std::lround(r * std::cos(a)));
                py.push_back(s == spokes ? py[0] : cy + (int32_t)std::lround(r * std::sin(a)));
            }
            for (int s = 0; s < spokes && (int)out.size() < count; ++s) {
                Tri16 f{{cx, px[s], px[s + 1]}, {cy, py[s], py[s + 1]}, kFan};
                out.push_back(f);
            }
            continue;
        }
        }
        if (rng() % 2) { std::swap(t.x[1], t.x[2]); std::swap(t.y[1], t.y[2]); }  // both windings
        out.push_back(t);
    }
    return out;
}

namespace {
int32_t to16(double v) { return (int32_t)std::floor(v * 16.0 + 0.5); }
}

std::vector<Tri16> mesh_sphere(double cx, double cy, double radius, int slices, int stacks, double tilt) {
    // UV sphere, rotated by `tilt` about x then y, orthographic projection (x right, y down).
    std::vector<int32_t> vx, vy;
    const double pi = 3.141592653589793;
    for (int i = 0; i <= stacks; ++i) {
        for (int j = 0; j <= slices; ++j) {
            double th = pi * i / stacks, ph = 2 * pi * j / slices;
            double x = std::sin(th) * std::cos(ph), y = std::cos(th), z = -std::sin(th) * std::sin(ph);
            double y1 = y * std::cos(tilt) - z * std::sin(tilt), z1 = y * std::sin(tilt) + z * std::cos(tilt);
            double x2 = x * std::cos(tilt * 0.7) + z1 * std::sin(tilt * 0.7);
            vx.push_back(to16(cx + radius * x2));
            vy.push_back(to16(cy - radius * y1));
        }
    }
    std::vector<Tri16> out;
    auto add = [&](int a, int b, int c) { out.push_back({{vx[a], vx[b], vx[c]}, {vy[a], vy[b], vy[c]}, kRandom}); };
    for (int i = 0; i < stacks; ++i) {
        for (int j = 0; j < slices; ++j) {
            int a = i * (slices + 1) + j, b = a + slices + 1;
            if (i != 0) add(a, b, a + 1);
            if (i != stacks - 1) add(a + 1, b, b + 1);
        }
    }
    // The seam column j = slices duplicates j = 0 in position: identical snapped values,
    // so the mesh stays closed.
    return out;
}

std::vector<Tri16> mesh_grid(int x0, int y0, int cols, int rows, int cell16, uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::vector<int32_t> vx, vy;
    for (int r = 0; r <= rows; ++r)
        for (int c = 0; c <= cols; ++c) {
            bool border = r == 0 || c == 0 || r == rows || c == cols;
            int jx = border ? 0 : (int)(rng() % (uint64_t)cell16) - cell16 / 2;
            int jy = border ? 0 : (int)(rng() % (uint64_t)cell16) - cell16 / 2;
            vx.push_back(x0 * 16 + c * cell16 + jx / 2);
            vy.push_back(y0 * 16 + r * cell16 + jy / 2);
        }
    std::vector<Tri16> out;
    auto add = [&](int a, int b, int c) { out.push_back({{vx[a], vx[b], vx[c]}, {vy[a], vy[b], vy[c]}, kRandom}); };
    for (int r = 0; r < rows; ++r)
        for (int c = 0; c < cols; ++c) {
            int a = r * (cols + 1) + c, b = a + 1, d = a + cols + 1, e = d + 1;
            if ((r + c) % 2) { add(a, b, e); add(a, e, d); }  // alternate diagonals
            else { add(a, b, d); add(b, e, d); }
        }
    return out;
}

std::vector<Tri16> mesh_fan(double cx, double cy, double radius, int spokes, uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::vector<int32_t> px, py;
    for (int s = 0; s < spokes; ++s) {
        double a = 6.283185307179586 * (s + (rng() % 100) / 250.0) / spokes;
        double r = radius * (0.6 + (rng() % 400) / 1000.0);
        px.push_back(to16(cx + r * std::cos(a)));
        py.push_back(to16(cy + r * std::sin(a)));
    }
    std::vector<Tri16> out;
    int32_t c16x = to16(cx), c16y = to16(cy);
    for (int s = 0; s < spokes; ++s) {
        int n = (s + 1) % spokes;
        out.push_back({{c16x, px[s], px[n]}, {c16y, py[s], py[n]}, kFan});
    }
    return out;
}

}  // namespace fxref
