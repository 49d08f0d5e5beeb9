// Near plane: scenes whose triangles cross the camera plane, through fixel's vertex stage
// (fx_draw_clip_triangle: homogeneous clipping, divide, viewport, snap) against the oracle's
// clip-space path (its own double-precision clipper). Coverage must match except on pixels
// within 1 px of an edge that the clip created (an edge with a clip-made vertex: its
// snapped position may differ by 1/16 px between the two), and those must be few: at most
// one per 2 px of such edge length (stated bound, printed). Nothing may be drawn from
// behind the camera: triangles entirely behind it, or between the eye and the near plane,
// draw no pixel at all. (Vertices are compared after snapping; one that the two renderers
// snap apart — made by the clip, or an original whose exact projection is within fixel's
// documented 1/4096 px of a rounding tie — lets its two edges differ; those are counted.)
#include <gtest/gtest.h>

#include <chrono>
#include <climits>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "core_harness.h"
#include "fixel/fx_pipeline.h"
#include "reference/fxref.h"

using namespace fxref;

namespace {

constexpr int kW = 160, kH = 120;
constexpr double kNear = 0.5, kFar = 50.0;

struct EyeTri {
    glm::dvec3 p[3];
    glm::dvec4 c[3];
};

glm::dmat4 projection() {
    double f = 1.0 / std::tan(0.5 * 1.5707963267948966), a = (double)kW / kH;  // fovy 90 degrees
    glm::dmat4 m(0.0);
    m[0][0] = f / a;
    m[1][1] = f;
    m[2][2] = (kNear + kFar) / (kNear - kFar);
    m[3][2] = 2 * kNear * kFar / (kNear - kFar);
    m[2][3] = -1;
    return m;
}

// Clip coordinates rounded to Q16.16 once, so both renderers start from the same numbers.
struct ClipTri {
    fx_clip_vertex fx[3];
    ClipVertex ref[3];
};

ClipTri to_clip(const EyeTri &t) {
    glm::dmat4 P = projection();
    ClipTri out;
    for (int k = 0; k < 3; ++k) {
        glm::dvec4 c = P * glm::dvec4(t.p[k], 1.0);
        fx32 q[4];
        for (int i = 0; i < 4; ++i) q[i] = (fx32)std::lround(c[i] * 65536);
        out.fx[k] = {q[0], q[1], q[2], q[3], (uint8_t)t.c[k].r, (uint8_t)t.c[k].g, (uint8_t)t.c[k].b, 255, 0, 0};
        out.ref[k].pos = glm::dvec4(q[0], q[1], q[2], q[3]) / 65536.0;
        out.ref[k].color = glm::dvec4(out.fx[k].r, out.fx[k].g, out.fx[k].b, 255);
    }
    return out;
}

double seg_dist(glm::dvec2 p, glm::dvec2 a, glm::dvec2 b) {
    glm::dvec2 ab = b - a;
    double len2 = glm::dot(ab, ab);
    double t = len2 > 0 ? glm::clamp(glm::dot(p - a, ab) / len2, 0.0, 1.0) : 0.0;
    return glm::length(p - (a + ab * t));
}

// The triangle's clip coordinates and both clipped polygons, to reproduce a failure.
std::string describe(const ClipTri &ct, const fx_pipeline &pipe) {
    std::string s = "clip (raw Q16.16):";
    char buf[200];
    for (int k = 0; k < 3; ++k) {
        std::snprintf(buf, sizeof buf, " [%d %d %d %d]", ct.fx[k].x, ct.fx[k].y, ct.fx[k].z, ct.fx[k].w);
        s += buf;
    }
    fx_clip_vertex poly[FX_PIPELINE_MAX_POLY];
    int n = fx_pipeline_clip_polygon(&pipe, ct.fx, poly);
    s += "; fixel polygon (1/16 px):";
    for (int i = 0; i < n; ++i) {
        fx_raster_vertex rv;
        if (fx_pipeline_project(&pipe, &poly[i], &rv, nullptr, nullptr) == FX_OK) {
            std::snprintf(buf, sizeof buf, " (%d,%d z%u)", rv.x, rv.y, rv.z >> 16);
        } else {
            std::snprintf(buf, sizeof buf, " (unprojectable %d %d %d %d)", poly[i].x, poly[i].y, poly[i].z, poly[i].w);
        }
        s += buf;
    }
    s += "; oracle polygon (1/16 px):";
    for (const Vertex &v : clip_near_polygon(ct.ref[0], ct.ref[1], ct.ref[2], kW, kH)) {
        std::snprintf(buf, sizeof buf, " (%lld,%lld z%.1f)", (long long)snap16(v.x), (long long)snap16(v.y), v.z * 65535);
        s += buf;
    }
    return s;
}

struct Tally {
    long tris = 0, covered = 0, core_px = 0, allowed = 0, unexplained = 0;
    long clip_made = 0, near_ties = 0;  // vertices the two snapped differently, by cause
    double suspect_len = 0;  // on-screen length (clamped to a margin) of edges at such vertices
    int max_depth_err = 0, max_depth_err_clean = 0;
    long depth_px = 0;
    std::string worst_depth;
};

struct P16 {
    long long x, y;
    bool operator==(const P16 &o) const { return x == o.x && y == o.y; }
};

// Renders one clip-space triangle both ways and accumulates the comparison. Pixels may
// differ only within 1 px of an edge that ends in a vertex the two renderers snapped to
// different 1/16 positions: vertices made by the clip (computed in fixed point on one side,
// double on the other), or an original vertex whose exact projection lies within fixel's
// documented 1/4096 px of a rounding tie.
void compare(const EyeTri &e, Tally &t, bool expect_nothing) {
    ClipTri ct = to_clip(e);
    harness::Options o;
    o.width = kW;
    o.height = kH;
    harness::CoreTarget tg(o);
    ASSERT_EQ(tg.init_status, FX_OK);
    fx_pipeline pipe;
    ASSERT_EQ(fx_pipeline_init(&pipe, &tg.ctx, nullptr, 0), FX_OK);
    fx_state st = harness::plain_state();
    st.depth_test = 1;
    st.depth_write = 1;
    st.depth_func = FX_DEPTH_ALWAYS;  // keep the depth of every fragment, compare below
    tg.render(st, [&](fx_context *) { fx_draw_clip_triangle(&pipe, ct.fx); });
    EXPECT_TRUE(tg.guards_intact());

    // Both clipped polygons, snapped.
    std::vector<Vertex> opoly = clip_near_polygon(ct.ref[0], ct.ref[1], ct.ref[2], kW, kH);
    std::vector<P16> ov, cv;
    for (const Vertex &v : opoly) ov.push_back({(long long)snap16(v.x), (long long)snap16(v.y)});
    fx_clip_vertex poly[FX_PIPELINE_MAX_POLY];
    int n = fx_pipeline_clip_polygon(&pipe, ct.fx, poly);
    for (int i = 0; i < n; ++i) {
        fx_raster_vertex rv;
        ASSERT_EQ(fx_pipeline_project(&pipe, &poly[i], &rv, nullptr, nullptr), FX_OK);
        cv.push_back({rv.x, rv.y});
    }

    // The oracle's polygon, fanned from each of its vertices in turn: a clipped quad snapped
    // to the grid is not exactly planar in depth, so two fans of it differ in depth (by up
    // to ~0.2% of the range here), while coverage is the same for every fan. Depth is
    // compared with the closest fan.
    std::vector<Target> fans;
    State rs;
    rs.depth_test = true;
    rs.depth_func = DepthFunc::Always;
    for (size_t f = 0; f < std::max<size_t>(opoly.size(), 1); ++f) {
        fans.emplace_back(kW, kH);
        for (size_t i = 1; i + 1 < opoly.size(); ++i)
            fans.back().draw_triangle(rs, opoly[f], opoly[(f + i) % opoly.size()], opoly[(f + i + 1) % opoly.size()]);
    }
    const Target &ref = fans[0];
    auto originals = [&]() {
        std::vector<P16> r;
        for (int k = 0; k < 3; ++k) {
            const glm::dvec4 &c = ct.ref[k].pos;
            if (c.z < -c.w || c.z > c.w || c.w <= 0) continue;
            r.push_back({(long long)snap16((c.x / c.w + 1.0) * 0.5 * kW), (long long)snap16((1.0 - c.y / c.w) * 0.5 * kH)});
        }
        return r;
    }();
    auto contains = [](const std::vector<P16> &vs, const P16 &p) {
        for (const P16 &q : vs)
            if (q == p) return true;
        return false;
    };
    std::vector<std::pair<glm::dvec2, glm::dvec2>> suspect;
    auto collect = [&](const std::vector<P16> &mine, const std::vector<P16> &other, bool count) {
        for (size_t i = 0; i < mine.size(); ++i) {
            const P16 &a = mine[i], &b = mine[(i + 1) % mine.size()];
            bool sa = !contains(other, a), sb = !contains(other, b);
            if (count && sa) (contains(originals, a) ? t.near_ties : t.clip_made)++;
            if (!sa && !sb) continue;
            glm::dvec2 pa(a.x / 16.0, a.y / 16.0), pb(b.x / 16.0, b.y / 16.0);
            suspect.push_back({pa, pb});
            glm::dvec2 lo(-2, -2), hi(kW + 2, kH + 2);
            t.suspect_len += glm::length(glm::clamp(pb, lo, hi) - glm::clamp(pa, lo, hi));
        }
    };
    collect(ov, cv, true);
    collect(cv, ov, false);

    std::vector<std::vector<uint16_t>> fan_depth;
    for (const Target &f : fans) fan_depth.push_back(f.depth16());
    for (int y = 0; y < kH; ++y)
        for (int x = 0; x < kW; ++x) {
            bool want = ref.coverage(x, y) > 0, got = tg.lit(x, y);
            t.covered += want;
            t.core_px += got;
            if (expect_nothing) {
                EXPECT_FALSE(got) << "drawn from behind the camera at " << x << "," << y;
            }
            if (want && got) {
                int d = INT_MAX;
                for (const auto &fd : fan_depth)
                    d = std::min(d, std::abs((int)tg.frame_depth[(size_t)y * kW + x] - (int)fd[(size_t)y * kW + x]));
                t.max_depth_err = std::max(t.max_depth_err, d);
                if (suspect.empty() && d > t.max_depth_err_clean) {
                    t.max_depth_err_clean = d;
                    t.worst_depth = "pixel " + std::to_string(x) + "," + std::to_string(y) + " fixel " +
                                    std::to_string(tg.frame_depth[(size_t)y * kW + x]) + " oracle " +
                                    std::to_string(ref.depth(x, y)) + "; " + describe(ct, pipe);
                }
                t.depth_px++;
            }
            if (want == got) continue;
            glm::dvec2 c(x + 0.5, y + 0.5);
            bool ok = false;
            for (auto &ed : suspect) ok = ok || seg_dist(c, ed.first, ed.second) <= 1.0;
            if (ok) {
                t.allowed++;
            } else {
                if (t.unexplained < 5)
                    ADD_FAILURE() << "pixel " << x << "," << y << (got ? " drawn" : " missing")
                                  << " away from any differently snapped vertex's edge; " << describe(ct, pipe);
                t.unexplained++;
            }
        }
    t.tris++;
}

EyeTri tri(glm::dvec3 a, glm::dvec3 b, glm::dvec3 c) {
    return {{a, b, c}, {glm::dvec4(250, 40, 40, 255), glm::dvec4(40, 250, 40, 255), glm::dvec4(40, 40, 250, 255)}};
}

void print(const char *name, const Tally &t) {
    std::printf("[ near ] %-22s %ld triangles, %ld oracle px, %ld fixel px; snapped differently: %ld clip-made "
                "vertices, %ld near-tie originals; %ld px differ next to them (%.0f px of such edges), %ld elsewhere; "
                "depth max diff %d (%d where no vertex differs) over %ld px\n",
                name, t.tris, t.covered, t.core_px, t.clip_made, t.near_ties, t.allowed, t.suspect_len, t.unexplained,
                t.max_depth_err, t.max_depth_err_clean, t.depth_px);
}

// What a scene measured, as bounds just beyond it (the stated bounds are tighter or equal).
struct Measured {
    long min_covered;        // oracle pixels
    long max_snapped;        // clip-made vertices + near-tie originals snapped differently
    long max_allowed;        // pixels that differ next to their edges
    int max_depth, max_depth_clean;
};

void check_bounds(const Tally &t, const Measured &m) {
    if (t.max_depth_err_clean > 2) std::printf("[ near ]   worst depth: %s\n", t.worst_depth.c_str());
    EXPECT_EQ(t.unexplained, 0);
    EXPECT_LE((double)t.allowed, 0.5 * t.suspect_len + 2);  // the stated bound
    EXPECT_LE(t.max_depth_err_clean, 2);
    EXPECT_LE(t.max_depth_err, 256);  // 0.4% of the range, next to vertices snapped apart
    EXPECT_GE(t.covered, m.min_covered);
    EXPECT_LE(std::labs(t.covered - t.core_px), t.allowed);  // only the allowed pixels differ
    EXPECT_LE(t.clip_made + t.near_ties, m.max_snapped);
    EXPECT_LE(t.allowed, m.max_allowed);
    EXPECT_LE(t.max_depth_err, m.max_depth);
    EXPECT_LE(t.max_depth_err_clean, m.max_depth_clean);
    EXPECT_GE(t.depth_px, t.covered - t.allowed);  // depth compared wherever both drew
}

}  // namespace

TEST(ConformanceNearPlane, FloorRunningUnderTheCamera) {
    // A floor at y = -1 from z = +3 (behind the eye) to z = -30, as a 6 x 11 grid of quads.
    Tally t;
    const int nx = 6, nz = 11;
    for (int i = 0; i < nx; ++i)
        for (int j = 0; j < nz; ++j) {
            double x0 = -6 + 12.0 * i / nx, x1 = -6 + 12.0 * (i + 1) / nx;
            double z0 = 3 - 33.0 * j / nz, z1 = 3 - 33.0 * (j + 1) / nz;
            compare(tri({x0, -1, z0}, {x1, -1, z0}, {x1, -1, z1}), t, false);
            compare(tri({x0, -1, z0}, {x1, -1, z1}, {x0, -1, z1}), t, false);
        }
    print("floor", t);
    EXPECT_GT(t.covered, kW * kH / 3);
    check_bounds(t, {8400, 6, 4, 2, 1});  // measured 8510 px, 2 + 1 snapped apart, 0 px, depth 0
}

TEST(ConformanceNearPlane, TriangleStraddlingTheCameraPlane) {
    Tally t;
    compare(tri({-1, -0.5, -3}, {1.5, 0.2, -2}, {0.3, 0.4, 2}), t, false);     // one vertex behind (w < 0)
    compare(tri({-2, -1, 1.5}, {2, -1, 1.5}, {0.2, 0.9, -4}), t, false);       // two behind
    compare(tri({-0.2, -0.1, -0.6}, {0.3, 0.1, -0.2}, {0, 0.3, 0.3}), t, false);  // crosses w = 0 near the eye
    print("straddling", t);
    EXPECT_GT(t.covered, 2000);
    check_bounds(t, {6800, 2, 2, 2, 1});  // measured 6853 px, nothing snapped apart, depth 0
}

TEST(ConformanceNearPlane, NothingFromBehindTheCamera) {
    Tally t;
    compare(tri({-1, -1, 2}, {1, -1, 2}, {0, 1, 3}), t, true);           // entirely behind (w < 0)
    compare(tri({-50, -50, 0.5}, {50, -50, 0.5}, {0, 50, 0.5}), t, true);  // huge, behind
    compare(tri({-0.1, -0.1, -0.3}, {0.1, -0.1, -0.3}, {0, 0.1, -0.2}), t, true);  // between eye and near plane
    compare(tri({-1, -1, 0}, {1, -1, 0}, {0, 1, 0}), t, true);           // in the eye plane, w = 0
    print("behind the camera", t);
    EXPECT_EQ(t.core_px, 0);
    EXPECT_EQ(t.covered, 0);
}

TEST(ConformanceNearPlane, RandomTrianglesAroundTheEye) {
    auto t0 = std::chrono::steady_clock::now();
    std::mt19937_64 rng(31337);
    auto uni = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
    Tally t;
    for (int i = 0; i < 400; ++i) {
        EyeTri e;
        for (int k = 0; k < 3; ++k) {
            e.p[k] = glm::dvec3(uni(-3, 3), uni(-3, 3), uni(-8, 2));
            e.c[k] = glm::dvec4(rng() % 256, rng() % 256, rng() % 256, 255);
        }
        compare(e, t, false);
    }
    double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    print("random around the eye", t);
    std::printf("[ near ] (%.2f s)\n", secs);
    EXPECT_GT(t.covered, 200000);
    // measured 779528 px, 23 + 12 snapped apart, 23 px next to them, depth 140 there and 1 elsewhere
    check_bounds(t, {770000, 40, 30, 160, 2});
}
