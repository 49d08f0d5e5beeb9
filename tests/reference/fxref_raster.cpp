// fxref_raster.cpp — the oracle's triangle and line rasteriser (see fxref.h).
// Bounding box + barycentric (seed §2.2.2) with exact edge functions on the 1/16 grid.
#include "reference/fxref.h"

#include <algorithm>
#include <cmath>

namespace fxref {

int64_t snap16(double v) { return (int64_t)std::floor(v * kSub + 0.5); }

namespace {

struct P16 {
    i128 x, y;
};

P16 snap(const Vertex &v) { return {snap16(v.x), snap16(v.y)}; }

// Edge function of a->b at p (twice the signed area of a, b, p): the shoelace term.
i128 edge(const P16 &a, const P16 &b, const P16 &p) {
    return (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x);
}

// For a triangle with positive area2 (inside: every edge function > 0), the inward normal
// of a->b is (-(b.y - a.y), b.x - a.x). Top-left rule, y down: a left edge has its interior
// to the right (normal x > 0), a top edge is horizontal with its interior below (normal y > 0).
bool top_left(const P16 &a, const P16 &b) {
    i128 dy = b.y - a.y, dx = b.x - a.x;
    return dy < 0 || (dy == 0 && dx > 0);
}

bool inside(i128 e, bool tl) { return e > 0 || (e == 0 && tl); }

double to_d(i128 v) { return (double)v; }

}  // namespace

i128 area2_16(const Vertex &a, const Vertex &b, const Vertex &c) {
    return edge(snap(a), snap(b), snap(c));
}

bool culled(Cull cull, const Vertex &a, const Vertex &b, const Vertex &c) {
    i128 area = area2_16(a, b, c);
    if (area == 0) return true;
    // Positive shoelace sum on a y-down screen looks clockwise: that is a back face.
    bool front = area < 0;
    if (cull == Cull::Back) return !front;
    if (cull == Cull::Front) return front;
    return false;
}

void rasterize(const Vertex &v0, const Vertex &v1, const Vertex &v2, bool perspective,
               int x0, int y0, int x1, int y1, const std::function<void(const Fragment &)> &emit) {
    const Vertex *v[3] = {&v0, &v1, &v2};
    P16 p[3] = {snap(v0), snap(v1), snap(v2)};
    i128 area = edge(p[0], p[1], p[2]);
    if (area == 0) return;
    // Orient so that the inside is positive for all edges; keep the attribute mapping:
    // lambda_k belongs to vertex k and is the edge function of the edge opposite k.
    int order[3] = {0, 1, 2};
    if (area < 0) {
        std::swap(order[1], order[2]);
        area = -area;
    }
    const P16 &a = p[order[0]], &b = p[order[1]], &c = p[order[2]];
    bool tl_bc = top_left(b, c), tl_ca = top_left(c, a), tl_ab = top_left(a, b);

    // Bounding box of the triangle in pixels, clamped to the window.
    i128 minx = std::min({a.x, b.x, c.x}), maxx = std::max({a.x, b.x, c.x});
    i128 miny = std::min({a.y, b.y, c.y}), maxy = std::max({a.y, b.y, c.y});
    auto floor_div16 = [](i128 q) { return q >= 0 ? q / kSub : -((-q + kSub - 1) / kSub); };
    i128 bx0 = std::max<i128>(floor_div16(minx) - 1, x0), bx1 = std::min<i128>(floor_div16(maxx) + 1, x1 - 1);
    i128 by0 = std::max<i128>(floor_div16(miny) - 1, y0), by1 = std::min<i128>(floor_div16(maxy) + 1, y1 - 1);
    double inv_area = 1.0 / to_d(area);

    for (i128 j = by0; j <= by1; ++j) {
        for (i128 i = bx0; i <= bx1; ++i) {
            P16 q{i * kSub + kSub / 2, j * kSub + kSub / 2};
            i128 ea = edge(b, c, q), eb = edge(c, a, q), ec = edge(a, b, q);
            if (!inside(ea, tl_bc) || !inside(eb, tl_ca) || !inside(ec, tl_ab)) continue;
            double l[3];
            l[order[0]] = to_d(ea) * inv_area;
            l[order[1]] = to_d(eb) * inv_area;
            l[order[2]] = 1.0 - l[order[0]] - l[order[1]];
            Fragment f;
            f.x = (int)i;
            f.y = (int)j;
            f.bary = glm::dvec3(l[0], l[1], l[2]);
            f.pbary = f.bary;
            if (perspective) {
                glm::dvec3 q3(l[0] / v[0]->w, l[1] / v[1]->w, l[2] / v[2]->w);
                f.pbary = q3 / (q3.x + q3.y + q3.z);
            }
            f.color = f.pbary.x * v0.color + f.pbary.y * v1.color + f.pbary.z * v2.color;
            f.uv = f.pbary.x * v0.uv + f.pbary.y * v1.uv + f.pbary.z * v2.uv;
            f.depth = (f.bary.x * v0.z + f.bary.y * v1.z + f.bary.z * v2.z) * 65535.0;
            emit(f);
        }
    }
}

bool covers(const Vertex &v0, const Vertex &v1, const Vertex &v2, int px, int py) {
    bool hit = false;
    rasterize(v0, v1, v2, false, px, py, px + 1, py + 1, [&](const Fragment &) { hit = true; });
    return hit;
}

double inside_distance(const Vertex &v0, const Vertex &v1, const Vertex &v2, int px, int py) {
    P16 p[3] = {snap(v0), snap(v1), snap(v2)};
    i128 area = edge(p[0], p[1], p[2]);
    if (area == 0) return -1e300;
    double sign = area > 0 ? 1.0 : -1.0;
    P16 q{(i128)px * kSub + kSub / 2, (i128)py * kSub + kSub / 2};
    double best = 1e300;
    for (int k = 0; k < 3; ++k) {
        const P16 &a = p[k], &b = p[(k + 1) % 3];
        double len = std::hypot(to_d(b.x - a.x), to_d(b.y - a.y));
        double d = sign * to_d(edge(a, b, q)) / len / kSub;
        best = std::min(best, d);
    }
    return best;
}

bool depth_pass(DepthFunc f, double frag, double stored) {
    switch (f) {
    case DepthFunc::Never: return false;
    case DepthFunc::Less: return frag < stored;
    case DepthFunc::Equal: return frag == stored;
    case DepthFunc::LEqual: return frag <= stored;
    case DepthFunc::Greater: return frag > stored;
    case DepthFunc::NotEqual: return frag != stored;
    case DepthFunc::GEqual: return frag >= stored;
    case DepthFunc::Always: return true;
    }
    return false;
}

Target::Target(int width, int height)
    : w_(width), h_(height), color_((size_t)width * height), depth_((size_t)width * height),
      hits_((size_t)width * height), covered_((size_t)width * height) {
    clear(glm::dvec3(0.0));
}

void Target::clear(glm::dvec3 rgb, double depth) {
    std::fill(color_.begin(), color_.end(), rgb);
    std::fill(depth_.begin(), depth_.end(), depth);
    std::fill(hits_.begin(), hits_.end(), 0);
    std::fill(covered_.begin(), covered_.end(), 0);
}

std::vector<uint8_t> Target::rgb8() const {
    std::vector<uint8_t> out(color_.size() * 3);
    for (size_t i = 0; i < color_.size(); ++i)
        for (int c = 0; c < 3; ++c)
            out[i * 3 + c] = (uint8_t)std::clamp(std::floor(color_[i][c] + 0.5), 0.0, 255.0);
    return out;
}

std::vector<uint16_t> Target::depth16() const {
    std::vector<uint16_t> out(depth_.size());
    for (size_t i = 0; i < depth_.size(); ++i)
        out[i] = (uint16_t)std::clamp(std::floor(depth_[i] + 0.5), 0.0, 65535.0);
    return out;
}

void Target::shade(const State &s, int x, int y, glm::dvec4 col, double depth) {
    size_t k = idx(x, y);
    covered_[k]++;
    if (s.depth_test) {
        if (!depth_pass(s.depth_func, depth, depth_[k])) return;
        if (s.depth_write) depth_[k] = depth;
    }
    hits_[k]++;
    glm::dvec3 src(col), &dst = color_[k];
    switch (s.blend) {
    case Blend::Off: dst = src; break;
    case Blend::Alpha: {
        double a = std::clamp(col.a / 255.0, 0.0, 1.0);
        dst = src * a + dst * (1.0 - a);
        break;
    }
    case Blend::Add: dst = glm::min(src + dst, glm::dvec3(255.0)); break;
    }
}

void Target::draw_triangle(const State &s, const Vertex &a, const Vertex &b, const Vertex &c) {
    if (culled(s.cull, a, b, c)) return;
    rasterize(a, b, c, s.perspective, 0, 0, w_, h_, [&](const Fragment &f) {
        shade(s, f.x, f.y, s.flat ? c.color : f.color, f.depth);
    });
}

void Target::draw_line(const State &s, const Vertex &a, const Vertex &b, bool include_end) {
    // Integer Bresenham between the pixels holding the (snapped) endpoints: at step k of n
    // along the major axis the minor offset is k * |d_minor| / n rounded half up, i.e. the
    // error test "error >= 1/2 steps" of seed §2.1, evaluated exactly.
    auto pix = [](double v) { return (int64_t)std::floor((double)snap16(v) / kSub); };
    int64_t ax = pix(a.x), ay = pix(a.y), bx = pix(b.x), by = pix(b.y);
    int64_t dx = bx - ax, dy = by - ay;
    bool steep = std::llabs(dy) > std::llabs(dx);
    int64_t n = steep ? std::llabs(dy) : std::llabs(dx), m = steep ? std::llabs(dx) : std::llabs(dy);
    int64_t smaj = (steep ? dy : dx) >= 0 ? 1 : -1, smin = (steep ? dx : dy) >= 0 ? 1 : -1;
    int64_t last = include_end ? n : n - 1;
    for (int64_t k = 0; k <= last; ++k) {
        int64_t off = n ? (2 * k * m + n) / (2 * n) : 0;
        int64_t px = steep ? ax + smin * off : ax + smaj * k;
        int64_t py = steep ? ay + smaj * k : ay + smin * off;
        double t = n ? (double)k / n : 0.0;
        glm::dvec4 col = a.color * (1.0 - t) + b.color * t;
        double z = (a.z * (1.0 - t) + b.z * t) * 65535.0;
        if (px >= 0 && py >= 0 && px < w_ && py < h_) shade(s, (int)px, (int)py, col, z);
    }
}

}  // namespace fxref
