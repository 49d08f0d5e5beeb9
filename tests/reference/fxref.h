/*
 * fxref.h — the float oracle: an independent double-precision renderer (C++17, GLM).
 *
 * It shares no code with firmware/core. It follows the seed's bounding-box + barycentric
 * method (§2.2.2): every pixel centre (i + 1/2, j + 1/2) in the triangle's bounding box is
 * tested with the three edge functions (shoelace areas, §2.2.3), evaluated exactly in
 * 128-bit integers on the 1/16-pixel grid, with the top-left fill rule: a centre exactly on
 * a left or top edge is inside, on a right or bottom edge outside. Colour is the barycentric
 * blend of the vertex colours (§4.1), perspective-correct (weights / w) when asked; depth is
 * interpolated linearly in screen space. Depth test (8 functions), blending off / alpha /
 * additive (§4.2) act on a double-precision colour buffer; rgb8()/depth16() quantise it.
 *
 * Coordinates: screen x, y in pixels, y down, origin at the top-left corner. A vertex is
 * snapped to the 1/16 grid by round-to-nearest (floor(v * 16 + 1/2)) before the test.
 * Depth: vertex z in [0, 1] (0 near); the buffer stores z * 65535 (double), clear 65535.
 * Colours: 0..255 per channel (doubles), alpha 255 = opaque.
 */
#ifndef FIXEL_TESTS_FXREF_H
#define FIXEL_TESTS_FXREF_H

#include <cstdint>
#include <functional>
#include <vector>

#include <glm/glm.hpp>

namespace fxref {

__extension__ typedef __int128 i128;

constexpr int kSub = 16;  // sub-pixel steps per pixel

// Round a pixel coordinate to the 1/16 grid (in 1/16 units).
int64_t snap16(double v);

struct Vertex {
    double x = 0, y = 0;              // pixels, y down
    double z = 0;                     // depth, 0 near .. 1 far
    double w = 1;                     // clip-space w (> 0); != 1 matters only with perspective
    glm::dvec4 color{0, 0, 0, 255};   // r, g, b, a in 0..255
    glm::dvec2 uv{0, 0};
};

// Same order as the GL / fixel list, but an independent definition.
enum class DepthFunc { Never, Less, Equal, LEqual, Greater, NotEqual, GEqual, Always };
enum class Blend { Off, Alpha, Add };
enum class Cull { None, Back, Front };  // front = counter-clockwise as seen on the screen

struct State {
    bool depth_test = false;
    DepthFunc depth_func = DepthFunc::LEqual;
    bool depth_write = true;
    Blend blend = Blend::Off;
    Cull cull = Cull::None;
    bool perspective = false;  // interpolate colour and uv with weights lambda_i / w_i
    bool flat = false;         // colour of the last (provoking) vertex
};

// One covered pixel of one triangle, before depth test and blending.
struct Fragment {
    int x, y;
    glm::dvec3 bary;   // screen-space barycentrics (sum 1)
    glm::dvec3 pbary;  // perspective-corrected barycentrics (== bary when not perspective)
    glm::dvec4 color;  // interpolated colour, 0..255
    glm::dvec2 uv;
    double depth;      // buffer units, z * 65535
};

// Signed doubled area of the snapped triangle on the 1/16 grid (units 1/256 px^2),
// i.e. the shoelace sum. Positive = clockwise as seen on a y-down screen.
i128 area2_16(const Vertex &a, const Vertex &b, const Vertex &c);
// True when the triangle is culled under `cull` (zero area is never drawn either).
bool culled(Cull cull, const Vertex &a, const Vertex &b, const Vertex &c);

// Rasterise one triangle inside the pixel rectangle [x0, x1) x [y0, y1). Calls `emit`
// for every covered pixel centre in row-major order. Degenerate triangles emit nothing.
// Culling is NOT applied here (see culled()).
void rasterize(const Vertex &v0, const Vertex &v1, const Vertex &v2, bool perspective,
               int x0, int y0, int x1, int y1, const std::function<void(const Fragment &)> &emit);

// Coverage test of one pixel centre, exact (for spot checks).
bool covers(const Vertex &v0, const Vertex &v1, const Vertex &v2, int px, int py);
// Smallest distance in pixels from the centre of pixel (px, py) to the three edge lines,
// positive inside the triangle, negative outside ("interior" pixels have >= 1).
double inside_distance(const Vertex &v0, const Vertex &v1, const Vertex &v2, int px, int py);

class Target {
public:
    Target(int width, int height);
    int width() const { return w_; }
    int height() const { return h_; }
    void clear(glm::dvec3 rgb, double depth = 65535.0);

    glm::dvec3 &color(int x, int y) { return color_[idx(x, y)]; }
    const glm::dvec3 &color(int x, int y) const { return color_[idx(x, y)]; }
    double depth(int x, int y) const { return depth_[idx(x, y)]; }
    int hits(int x, int y) const { return hits_[idx(x, y)]; }          // fragments that passed
    int coverage(int x, int y) const { return covered_[idx(x, y)]; }   // fragments rasterised

    const std::vector<glm::dvec3> &colors() const { return color_; }
    std::vector<uint8_t> rgb8() const;     // rounded to nearest, clamped; 3 bytes per pixel
    std::vector<uint16_t> depth16() const; // rounded to nearest

    void draw_triangle(const State &s, const Vertex &a, const Vertex &b, const Vertex &c);
    // Reference Bresenham (seed §2.1) between the pixels holding the two endpoints (the
    // minor axis steps when the error reaches 1/2, ties step), the end pixel included or
    // not (half-open, as fixel draws lines), colour and depth linear along the major axis.
    void draw_line(const State &s, const Vertex &a, const Vertex &b, bool include_end = true);
    // One fragment through depth test and blending (for the textured path, fxref_texture.h).
    void write_fragment(const State &s, int x, int y, glm::dvec4 color, double depth) {
        shade(s, x, y, color, depth);
    }

private:
    size_t idx(int x, int y) const { return (size_t)y * (size_t)w_ + (size_t)x; }
    void shade(const State &s, int x, int y, glm::dvec4 color, double depth);
    int w_, h_;
    std::vector<glm::dvec3> color_;
    std::vector<double> depth_;
    std::vector<int> hits_, covered_;
};

bool depth_pass(DepthFunc f, double frag, double stored);

// ---- Clip-space entry (near-plane tests) ----
struct ClipVertex {
    glm::dvec4 pos;                   // clip space x, y, z, w (GL convention: -w <= z <= w)
    glm::dvec4 color{0, 0, 0, 255};
    glm::dvec2 uv{0, 0};
};

// Clip a triangle against the near plane z >= -w (and, as GL does, the far plane z <= w)
// in homogeneous space (double precision, attributes interpolated linearly in clip space), perspective-divide, map to a
// width x height viewport (NDC x -1 = left, NDC y +1 = top, depth (z/w + 1) / 2).
// Returns the polygon fan as screen triangles (possibly none, at most two).
std::vector<Vertex> clip_near_project(const ClipVertex &a, const ClipVertex &b, const ClipVertex &c,
                                      int width, int height);
// Same, polygon only (0, 3 or 4 vertices in order), for tests that want the new edges.
std::vector<Vertex> clip_near_polygon(const ClipVertex &a, const ClipVertex &b, const ClipVertex &c,
                                      int width, int height);
void draw_clip_triangle(Target &t, const State &s, const ClipVertex &a, const ClipVertex &b,
                        const ClipVertex &c);

// ---- Image comparison ----
struct Diff {
    double psnr = 0;     // dB over the selected pixels' RGB channels (inf when identical)
    int max_error = 0;   // largest channel difference
    long pixels = 0;     // pixels compared
    long differing = 0;  // pixels with any channel different
};
// a, b: RGB888 images of width * height; mask (optional, same size): compare where != 0.
Diff compare_rgb8(const std::vector<uint8_t> &a, const std::vector<uint8_t> &b,
                  const std::vector<uint8_t> *mask = nullptr);
// Reference in double (e.g. Target::colors()) against an 8-bit image.
Diff compare_rgb(const std::vector<glm::dvec3> &ref, const std::vector<uint8_t> &img,
                 const std::vector<uint8_t> *mask = nullptr);

}  // namespace fxref

#endif
