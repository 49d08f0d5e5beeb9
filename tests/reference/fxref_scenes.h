/*
 * fxref_scenes.h — deterministic test geometry for the conformance suites: random triangles
 * of many kinds and closed meshes, with vertices on the 1/16-pixel grid (integers in 1/16 px).
 * Same seed, same triangles, on every machine (std::mt19937_64 and integer arithmetic only
 * for the random kinds).
 */
#ifndef FIXEL_TESTS_FXREF_SCENES_H
#define FIXEL_TESTS_FXREF_SCENES_H

#include <cstdint>
#include <string>
#include <vector>

#include "reference/fxref.h"

namespace fxref {

struct Tri16 {
    int32_t x[3], y[3];  // 1/16 pixel units, y down
    int kind;            // TriKind, for reporting
};

enum TriKind { kRandom, kTiny, kSliver, kHuge, kOffScreen, kOnCorners, kOnCentres, kFan, kNarrow, kKindCount };
const char *kind_name(int kind);

// `count` triangles (fans count each of their triangles) mixing every kind, inside or
// around a width x height target: every vertex lies within [-extent, size + extent] px.
std::vector<Tri16> random_triangles(uint64_t seed, int count, int width, int height, int extent);

// Closed or edge-sharing meshes projected to the screen (shared vertices snapped once).
std::vector<Tri16> mesh_sphere(double cx, double cy, double radius, int slices, int stacks, double tilt);
std::vector<Tri16> mesh_grid(int x0, int y0, int cols, int rows, int cell16, uint64_t seed);
std::vector<Tri16> mesh_fan(double cx, double cy, double radius, int spokes, uint64_t seed);

Vertex vertex16(int32_t x16, int32_t y16);
// Coverage of one triangle in a width x height target: 1 byte per pixel, 1 = covered.
std::vector<uint8_t> coverage_mask(const Tri16 &t, int width, int height);

}  // namespace fxref

#endif
