// fxref_clip.cpp — the oracle's clip-space path: homogeneous near-plane clipping in
// double precision, perspective divide and viewport (see fxref.h). Its own code.
#include "reference/fxref.h"

namespace fxref {

namespace {

ClipVertex lerp(const ClipVertex &a, const ClipVertex &b, double t) {
    ClipVertex r;
    r.pos = a.pos + (b.pos - a.pos) * t;
    r.color = a.color + (b.color - a.color) * t;
    r.uv = a.uv + (b.uv - a.uv) * t;
    return r;
}

// Sutherland-Hodgman against one plane: keep dist(v) >= 0.
template <class Dist>
std::vector<ClipVertex> clip_plane(const std::vector<ClipVertex> &in, Dist dist) {
    std::vector<ClipVertex> out;
    for (size_t i = 0; i < in.size(); ++i) {
        const ClipVertex &a = in[i], &b = in[(i + 1) % in.size()];
        double da = dist(a), db = dist(b);
        if (da >= 0) out.push_back(a);
        if ((da >= 0) != (db >= 0)) out.push_back(lerp(a, b, da / (da - db)));
    }
    return out;
}

}  // namespace

std::vector<Vertex> clip_near_polygon(const ClipVertex &a, const ClipVertex &b, const ClipVertex &c,
                                      int width, int height) {
    std::vector<ClipVertex> poly = {a, b, c};
    poly = clip_plane(poly, [](const ClipVertex &v) { return v.pos.z + v.pos.w; });
    // GL clips the far plane z <= w as well; so does fixel's vertex stage.
    poly = clip_plane(poly, [](const ClipVertex &v) { return v.pos.w - v.pos.z; });
    // Belt and braces: nothing at or behind the eye survives (w > 0), whatever z says.
    poly = clip_plane(poly, [](const ClipVertex &v) { return v.pos.w - 1e-9; });
    std::vector<Vertex> out;
    if (poly.size() < 3) return out;
    for (const ClipVertex &cv : poly) {
        Vertex v;
        double iw = 1.0 / cv.pos.w;
        v.x = (cv.pos.x * iw + 1.0) * 0.5 * width;
        v.y = (1.0 - cv.pos.y * iw) * 0.5 * height;
        v.z = (cv.pos.z * iw + 1.0) * 0.5;
        v.w = cv.pos.w;
        v.color = cv.color;
        v.uv = cv.uv;
        out.push_back(v);
    }
    return out;
}

std::vector<Vertex> clip_near_project(const ClipVertex &a, const ClipVertex &b, const ClipVertex &c,
                                      int width, int height) {
    std::vector<Vertex> poly = clip_near_polygon(a, b, c, width, height), tris;
    for (size_t i = 1; i + 1 < poly.size(); ++i) {
        tris.push_back(poly[0]);
        tris.push_back(poly[i]);
        tris.push_back(poly[i + 1]);
    }
    return tris;
}

void draw_clip_triangle(Target &t, const State &s, const ClipVertex &a, const ClipVertex &b,
                        const ClipVertex &c) {
    std::vector<Vertex> tris = clip_near_project(a, b, c, t.width(), t.height());
    for (size_t i = 0; i + 2 < tris.size(); i += 3) t.draw_triangle(s, tris[i], tris[i + 1], tris[i + 2]);
}

}  // namespace fxref
