// math_check.h — shared helpers for the fixed-point maths tests: conversions, a seeded
// random source, and an error tracker that asserts a bound and reports the worst case.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <random>
#include <string>

#include "fixel/fixel.h"

namespace mc {

constexpr double kOne = 65536.0;

inline double D(fx32 v) { return v / kOne; }
inline fx32 F(double v) { return (fx32)std::llround(v * kOne); }

// The exact value, in raw LSB, clamped to the fx32 range (what saturation must give).
inline long double clamp_raw(long double raw)
{
    if (raw > (long double)INT32_MAX) return (long double)INT32_MAX;
    if (raw < (long double)INT32_MIN) return (long double)INT32_MIN;
    return raw;
}

// Tracks the worst |got - exact| in LSB for one function against its stated bound.
// Every sample is checked (EXPECT, with the first few failures printed in full);
// the destructor prints "worst NAME error: X LSB (bound B)" and records the property.
class ErrorTracker {
public:
    ErrorTracker(std::string name, double bound_lsb) : name_(std::move(name)), bound_(bound_lsb) {}
    ~ErrorTracker()
    {
        std::printf("worst %s error: %.4f LSB (bound %.4g, %ld samples)%s%s\n", name_.c_str(), worst_,
                    bound_, count_, worst_at_.empty() ? "" : " at ", worst_at_.c_str());
        ::testing::Test::RecordProperty("worst_lsb_" + name_, std::to_string(worst_));
    }
    // exact_raw: the exact result in raw units (value * 65536), before clamping.
    void check(fx32 got, long double exact_raw, const std::string &where)
    {
        check_err(std::fabs((double)((long double)got - clamp_raw(exact_raw))), where);
    }
    void check_err(double err, const std::string &where)
    {
        ++count_;
        if (err > worst_) {
            worst_ = err;
            worst_at_ = where;
        }
        if (err > bound_) {
            ++fails_;
            if (fails_ <= 5)
                ADD_FAILURE() << name_ << ": error " << err << " LSB > bound " << bound_ << " at " << where;
        }
    }
    double worst() const { return worst_; }
    long failures() const { return fails_; }

private:
    std::string name_;
    double bound_;
    double worst_ = 0;
    std::string worst_at_;
    long count_ = 0;
    long fails_ = 0;
};

// A fixed-seed source of fx32 values: uniform over the whole range, log-uniform
// magnitudes (so small and large numbers are both well covered), and edge cases.
class Gen {
public:
    explicit Gen(uint64_t seed) : rng_(seed) {}
    fx32 any() { return (fx32)(uint32_t)rng_(); }
    // |value| log-uniform in [2^lo, 2^hi) raw LSB, random sign.
    fx32 logu(int lo, int hi)
    {
        std::uniform_real_distribution<double> e(lo, hi);
        double m = std::exp2(e(rng_));
        if (m >= 2147483647.0) m = 2147483647.0;
        fx32 v = (fx32)m;
        return (rng_() & 1) ? -v : v;
    }
    double real(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng_); }
    fx32 fx(double lo, double hi) { return F(real(lo, hi)); }
    uint64_t bits() { return rng_(); }

private:
    std::mt19937_64 rng_;
};

inline const fx32 kEdges[] = {0,         1,          -1,         2,          -2,        0x7FFF,    0x8000,
                              -0x8000,   0xFFFF,     FX_ONE,     -FX_ONE,    FX_ONE + 1, FX_ONE - 1, 3 * FX_ONE,
                              FX_PI,     -FX_PI,     FX_HALF_PI, FX_TWO_PI,  0x40000000, -0x40000000,
                              FX32_MAX,  FX32_MIN,   FX32_MAX - 1, FX32_MIN + 1};

inline std::string str(fx32 a) { return std::to_string(a) + " (" + std::to_string(D(a)) + ")"; }
inline std::string str(fx32 a, fx32 b) { return str(a) + ", " + str(b); }

} // namespace mc
