// fxref_compare.cpp — PSNR and max channel error between images (see fxref.h).
#include "reference/fxref.h"

#include <cmath>
#include <limits>

namespace fxref {

namespace {

template <class Get>
Diff compare(size_t n, const std::vector<uint8_t> *mask, Get get) {
    Diff d;
    double sq = 0;
    for (size_t i = 0; i < n; ++i) {
        if (mask && !(*mask)[i]) continue;
        d.pixels++;
        bool differs = false;
        for (int c = 0; c < 3; ++c) {
            double e = get(i, c);
            sq += e * e;
            int ie = (int)std::ceil(std::fabs(e) - 1e-9);
            if (ie > d.max_error) d.max_error = ie;
            if (std::fabs(e) > 1e-9) differs = true;
        }
        if (differs) d.differing++;
    }
    double mse = d.pixels ? sq / (3.0 * d.pixels) : 0;
    d.psnr = mse > 0 ? 10.0 * std::log10(255.0 * 255.0 / mse) : std::numeric_limits<double>::infinity();
    return d;
}

}  // namespace

Diff compare_rgb8(const std::vector<uint8_t> &a, const std::vector<uint8_t> &b,
                  const std::vector<uint8_t> *mask) {
    return compare(a.size() / 3, mask, [&](size_t i, int c) { return (double)a[i * 3 + c] - b[i * 3 + c]; });
}

Diff compare_rgb(const std::vector<glm::dvec3> &ref, const std::vector<uint8_t> &img,
                 const std::vector<uint8_t> *mask) {
    return compare(ref.size(), mask, [&](size_t i, int c) { return ref[i][c] - img[i * 3 + c]; });
}

}  // namespace fxref
