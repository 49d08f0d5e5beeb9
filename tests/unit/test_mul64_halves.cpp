// test_mul64_halves.cpp — the Cortex-M0/M0+ form of fx_mul64 / fx_umul64 (64-bit products
// built from 16-bit halves, selected by __ARM_ARCH_6M__) compiled on the host with
// FX_MUL64_HALVES, so it runs here, under the sanitizers too, against the native product.
#define FX_MUL64_HALVES 1
#include <gtest/gtest.h>

#include <cstdint>
#include <random>

#include "fixel/fx_math.h"

namespace {

TEST(FxMul64Halves, ExactAgainstNativeProducts)
{
    const int32_t edges[] = {0, 1, -1, 0xFFFF, 0x10000, -0x10000, 0x7FFF, -0x8000, 0x8000,
                             INT32_MAX, INT32_MIN, INT32_MAX - 1, INT32_MIN + 1, 0x12345678, -0x12345678};
    for (int32_t a : edges)
        for (int32_t b : edges) {
            ASSERT_EQ(fx_mul64(a, b), (int64_t)a * b) << a << " * " << b;
            ASSERT_EQ(fx_umul64((uint32_t)a, (uint32_t)b), (uint64_t)(uint32_t)a * (uint32_t)b);
        }
    std::mt19937_64 rng(31);
    for (int i = 0; i < 2000000; i++) {
        uint64_t r = rng();
        int32_t a = (int32_t)(uint32_t)r, b = (int32_t)(uint32_t)(r >> 32);
        if (i & 1) {   // also small magnitudes, where the halves are mostly zero or -1
            a >>= (r >> 10) % 31;
            b >>= (r >> 20) % 31;
        }
        ASSERT_EQ(fx_mul64(a, b), (int64_t)a * b) << a << " * " << b;
        ASSERT_EQ(fx_umul64((uint32_t)a, (uint32_t)b), (uint64_t)(uint32_t)a * (uint32_t)b);
        int64_t exact = ((int64_t)a * b + 0x8000) >> 16;   // fx_mul_fast's 32-bit form
        ASSERT_EQ(fx_mul_fast(a, b), (fx32)(uint32_t)(uint64_t)exact) << a << " * " << b;
    }
    EXPECT_EQ(fx_mul_fast(3 * 65536, 32768), 3 * 32768);   // the inline users follow
}

} // namespace
