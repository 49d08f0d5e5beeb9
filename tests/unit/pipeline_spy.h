// pipeline_spy.h — for the vertex-stage tests (test_pipeline_*.cpp): stands in for the
// rasteriser. It defines fx_raster_triangle / line / point and fx__raster_triangle_kept
// (where the pipeline's trivially accepted triangles go after its culling test), so the
// linker takes these instead of libfixel's, and records what the vertex stage hands over. A test that
// includes it must not call anything else of the rasteriser (fx_context_init, frames):
// the context is a zeroed struct with only width, height and state.shade set.
#ifndef FIXEL_TESTS_PIPELINE_SPY_H
#define FIXEL_TESTS_PIPELINE_SPY_H

#include <cstring>
#include <vector>

#include "fixel/fx_pipeline.h"

struct SpyTri { fx_raster_vertex v[3]; };
struct SpyLine { fx_raster_vertex v[2]; };
struct SpyPoint { fx_raster_vertex v; int size; };

struct Spy {
    std::vector<SpyTri> tris;
    std::vector<SpyLine> lines;
    std::vector<SpyPoint> points;
    std::vector<int64_t> kept_area2;   // the area2 of each fx__raster_triangle_kept call
    void clear() { tris.clear(); lines.clear(); points.clear(); kept_area2.clear(); }
};

inline Spy &spy() { static Spy s; return s; }

extern "C" void fx_raster_triangle(fx_context *, const fx_raster_vertex *v0,
                                   const fx_raster_vertex *v1, const fx_raster_vertex *v2)
{
    spy().tris.push_back(SpyTri{{*v0, *v1, *v2}});
}
extern "C" void fx__raster_triangle_kept(fx_context *, const fx_raster_vertex *v0,
                                         const fx_raster_vertex *v1, const fx_raster_vertex *v2, int64_t area2)
{
    spy().tris.push_back(SpyTri{{*v0, *v1, *v2}});
    spy().kept_area2.push_back(area2);
}
extern "C" void fx_raster_line(fx_context *, const fx_raster_vertex *v0, const fx_raster_vertex *v1)
{
    spy().lines.push_back(SpyLine{{*v0, *v1}});
}
extern "C" void fx_raster_point(fx_context *, const fx_raster_vertex *v, int size)
{
    spy().points.push_back(SpyPoint{*v, size});
}

// A context good enough for fx_pipeline_init: frame size and shading mode only.
inline void spy_context(fx_context *ctx, int w, int h, int flat = 0)
{
    std::memset(ctx, 0, sizeof *ctx);
    ctx->width = w;
    ctx->height = h;
    ctx->state.shade = flat ? FX_SHADE_FLAT : FX_SHADE_GOURAUD;
    spy().clear();
}

inline bool same_vertex(const fx_raster_vertex &a, const fx_raster_vertex &b)
{
    return a.x == b.x && a.y == b.y && a.z == b.z && a.w == b.w && a.r == b.r && a.g == b.g &&
           a.b == b.b && a.a == b.a && a.u == b.u && a.v == b.v;
}

#endif
