// test_arith.cpp — the integer primitives of math/fx_arith.h in the form ARMv6-M compiles
// them (64-bit products from 16-bit halves, 64-bit shifts from 32-bit ones, the reciprocal
// from a table, Newton steps and a correction) run here against exact host arithmetic, so
// every core is known to give the same bits.
#define FX_MUL64_HALVES 1
#define FX_HAVE_DIV64 0
#define FX_HAVE_DIV32 0
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <random>

#include "math/fx_arith.h"
#include "math/fx_arith.c"   // the table reciprocal, compiled here (the host library divides)

namespace {

uint32_t exact_recip(uint32_t d)
{
    uint64_t r = ((uint64_t)1 << 63) / d;
    return r > 0xFFFFFFFFu ? 0xFFFFFFFFu : (uint32_t)r;
}

// Both first estimates of the reciprocals (fx__recip_est16: the table's, and the line's of
// the minimal configuration, test_arith_line.cpp) for every dh: below 2^32 / dh by less than
// 68,644 / dh units, the envelope within which the exact reciprocals' later steps were
// checked for every input (the error of the table form, 88 .. 68,644, is pinned too, so that a
// change to either form is seen here).
TEST(Arith, ReciprocalEstimateIsWithinItsBounds)
{
    int64_t lo = INT64_MAX, hi = INT64_MIN;
    for (uint32_t dh = 0x8000u; dh < 0x10000u; dh++) {
        const uint32_t y = fx__recip_est16(dh);
        const int64_t err = ((int64_t)1 << 32) - (int64_t)dh * y;
        ASSERT_GT(err, 0) << dh;
        ASSERT_LE(err, 68644) << dh;
        lo = std::min(lo, err), hi = std::max(hi, err);
    }
#if FX__RECIP_TABLE
    EXPECT_EQ(lo, 88);
    EXPECT_EQ(hi, 68644);
#else
    EXPECT_EQ(lo, 1);
    EXPECT_EQ(hi, 65176);
#endif
}

TEST(Arith, ReciprocalIsTheExactFloor)
{
    static_assert(!FX_HAVE_DIV64 && FX_MUL_HALVES, "the ARMv6-M forms");
    for (uint32_t d = 0x80000000u; d < 0x80000000u + 200000u; d++)
        ASSERT_EQ(fx__recip32(d), exact_recip(d)) << d;
    for (uint32_t d = 0xFFFFFFFFu; d > 0xFFFFFFFFu - 200000u; d--)
        ASSERT_EQ(fx__recip32(d), exact_recip(d)) << d;
    for (uint32_t i = 0; i < 256; i++)   // every table cell at its edges
        for (uint32_t off : {0u, 1u, 0x7FFFFFu, 0x800000u - 1u, 0x400000u})
            ASSERT_EQ(fx__recip32(0x80000000u + (i << 23) + (off & 0x7FFFFFu)),
                      exact_recip(0x80000000u + (i << 23) + (off & 0x7FFFFFu)));
    std::mt19937 rng(7);
    for (int i = 0; i < 3000000; i++) {
        uint32_t d = rng() | 0x80000000u;
        ASSERT_EQ(fx__recip32(d), exact_recip(d)) << d;
    }
}

TEST(Arith, ReciprocalOfAnyValue)
{
    std::mt19937 rng(8);
    for (int i = 0; i < 200000; i++) {
        uint32_t v = rng() >> (rng() % 32);
        if (!v)
            continue;
        int s;
        uint32_t r = fx__recip_norm(v, &s);
        ASSERT_EQ(v << s >> 31, 1u);
        // 1/v = r 2^(s - 63): within one unit of r
        long double want = std::ldexp(1.0L, 63 - s) / v;
        ASSERT_LE(std::fabs((double)(want - r)), 1.0) << v;
    }
}

// The vertex stage's reciprocal: s = clz(w) - 3, y = floor(2^(57 - s) / w) exactly, from
// the table, a Newton step, a step on the exact remainder and the correction.
uint32_t exact_recip29(uint32_t w, int *s)
{
    *s = __builtin_clz(w) - 3;
    return (uint32_t)(((unsigned __int128)1 << (57 - *s)) / w);
}

TEST(Arith, VertexReciprocalIsTheExactFloor)
{
    static_assert(!FX_HAVE_DIV64 && !FX_HAVE_DIV32, "the table form");
    auto check = [](uint32_t w) {
        int s, es;
        const uint32_t got = fx__recip29(w, &s), want = exact_recip29(w, &es);
        ASSERT_EQ(s, es) << w;
        ASSERT_EQ(got, want) << w;
    };
    for (uint32_t w = 1; w < 300000; w++)                  // small w, every shift
        check(w);
    for (uint32_t w = 1u << 28; w < (1u << 28) + 2000000u; w++)   // the normalised range
        check(w);
    for (uint32_t w = (1u << 29) - 2000000u; w < (1u << 29) + 1000u; w++)
        check(w);
    for (uint32_t i = 0; i < 256; i++)                      // every table cell at its edges
        for (uint32_t off : {0u, 1u, 2u, 0xFFFFFu, 0x100000u - 2u, 0x80000u})
            check((1u << 28) + (i << 20) + (off & 0xFFFFFu));
    for (int k = 0; k < 31; k++)                            // powers of two: y = 2^29
        for (uint32_t d : {0u, 1u})
            if ((1u << k) + d < 0x80000000u)
                check((1u << k) + d);
    std::mt19937 rng(12);
    for (int i = 0; i < 3000000; i++) {
        const uint32_t w = (rng() >> (rng() % 31)) | 1u;
        check(w & 0x7FFFFFFFu);
    }
}

TEST(Arith, HighWordOfSignedByUnsigned)
{
    std::mt19937_64 rng(13);
    const uint32_t edges[] = {0u, 1u, 0xFFFFu, 0x10000u, 0x7FFFFFFFu, 0x80000000u, 0xFFFFFFFFu};
    for (uint32_t a : edges)
        for (uint32_t b : edges)
            ASSERT_EQ(fx__mulhi_su((int32_t)a, b), (int32_t)(((int64_t)(int32_t)a * (int64_t)b) >> 32));
    for (int i = 0; i < 3000000; i++) {
        const uint64_t r = rng();
        const int32_t a = (int32_t)(uint32_t)r >> ((r >> 40) % 32);
        const uint32_t b = (uint32_t)(r >> 32) >> ((r >> 50) % 32);
        ASSERT_EQ(fx__mulhi_su(a, b), (int32_t)(((int64_t)a * (int64_t)b) >> 32)) << a << " " << b;
    }
}

TEST(Arith, ProductsAndShiftsFromHalves)
{
    std::mt19937_64 rng(9);
    for (int i = 0; i < 2000000; i++) {
        uint64_t x = rng();
        uint32_t a = (uint32_t)x >> ((x >> 40) % 32), b = (uint32_t)(x >> 32);
        ASSERT_EQ(fx__umul(a, b), (uint64_t)a * b);
        ASSERT_EQ(fx__smul((int32_t)a, (int32_t)b), (int64_t)(int32_t)a * (int32_t)b);
        ASSERT_EQ(fx__umulhi(a, b), (uint32_t)(((uint64_t)a * b) >> 32));
        uint64_t v = rng();
        int s = (int)(rng() % 64);
        ASSERT_EQ(fx__shr64(v, s), v >> s) << s;
        ASSERT_EQ(fx__shr64_lo(v, s), (uint32_t)(v >> s)) << s;
        int r = 1 + (int)(rng() % 64);
        unsigned __int128 want = (((unsigned __int128)v + ((unsigned __int128)1 << (r - 1))) >> r);
        ASSERT_EQ(fx__shr64_round(v, r), (uint64_t)want) << r;
        // signed: floor, and rounded halves up (1 <= s <= 62, |v| below 2^62 so the sum fits)
        const int64_t sv = (int64_t)v >> (1 + rng() % 40);
        const int t = (int)(rng() % 64), q = 1 + (int)(rng() % 62);
        ASSERT_EQ(fx__sar64(sv, t), (int64_t)((__int128)sv >> t)) << sv << " " << t;
        ASSERT_EQ(fx__round_shift64(sv, q), (int64_t)(((__int128)sv + ((__int128)1 << (q - 1))) >> q))
            << sv << " " << q;
    }
    for (int q = 1; q <= 62; q++)   // every shift at the ties and the extremes
        for (int64_t sv : {(int64_t)0, (int64_t)1, (int64_t)-1, ((int64_t)1 << (q - 1)), -((int64_t)1 << (q - 1)),
                           ((int64_t)1 << (q - 1)) - 1, ((int64_t)1 << 61) + 12345, -((int64_t)1 << 61) - 12345})
            ASSERT_EQ(fx__round_shift64(sv, q), (int64_t)(((__int128)sv + ((__int128)1 << (q - 1))) >> q))
                << sv << " " << q;
}

// The set-up's cross products a b - c d from 32-bit products (fx__cross14), for |b|, |d| <=
// 2^14 and any a, c, against the exact int64 value: the extremes of every operand, then
// random ones.
TEST(Arith, CrossProductFromHalves)
{
    const int32_t big[] = {INT32_MIN, INT32_MIN + 1, -65537, -65536, -65535, -1, 0, 1, 65535, 65536, INT32_MAX};
    const int32_t small[] = {-16384, -16383, -1, 0, 1, 16383, 16384};
    for (int32_t a : big)
        for (int32_t b : small)
            for (int32_t c : big)
                for (int32_t d : small)
                    ASSERT_EQ(fx__cross14(a, b, c, d), (int64_t)a * b - (int64_t)c * d) << a << " " << b << " " << c << " " << d;
    std::mt19937_64 rng(17);
    for (int i = 0; i < 3000000; i++) {
        const uint64_t x = rng(), y = rng();
        const int32_t a = (int32_t)(uint32_t)x >> ((x >> 59) % 32), c = (int32_t)(uint32_t)y >> ((y >> 59) % 32);
        const int32_t b = (int32_t)((x >> 32) % 32769u) - 16384, d = (int32_t)((y >> 32) % 32769u) - 16384;
        ASSERT_EQ(fx__cross14(a, b, c, d), (int64_t)a * b - (int64_t)c * d) << a << " " << b << " " << c << " " << d;
    }
}

// The perspective divide of the chunks, P m 2^(s - 17 - k) rounded, in the ARMv6-M form
// (a 32-bit path where the shift is 17 or more) against exact arithmetic, over every shift.
TEST(Arith, ChunkDivideFromHalves)
{
    std::mt19937_64 rng(13);
    for (int i = 0; i < 3000000; i++) {
        uint64_t x = rng();
        const uint32_t P = (uint32_t)x >> ((x >> 59) % 8);
        const uint32_t m = 32768u + (uint32_t)((x >> 32) % 32769u); /* [2^15, 2^16] */
        const int s = (int)((x >> 48) % 32), k = (int)((x >> 53) % 29), sh = 17 + k - s;
        const uint64_t p = (uint64_t)P * m;
        const uint32_t want = sh <= 0 ? (uint32_t)p << -sh : (uint32_t)((p + ((uint64_t)1 << (sh - 1))) >> sh);
        ASSERT_EQ(fx__div16_k(P, m, s, k), want) << P << " " << m << " " << s << " " << k;
    }
    ASSERT_EQ(fx__div16_k(0xFFFFFFFFu, 65536u, 0, 28), (uint32_t)((((uint64_t)0xFFFFFFFFu << 16) + ((uint64_t)1 << 44)) >> 45));
}

// Bin mode's band of a row on cores without a divide: every row of every band height.
TEST(Arith, RowDivideByReciprocal)
{
    for (uint32_t d = 1; d < 8192; d++) {
        const uint32_t m = fx__recip31(d);
        for (uint32_t n = 0; n < 8192; n++)
            ASSERT_EQ(fx__div_recip31(n, m), n / d) << n << " / " << d;
    }
}

TEST(Arith, SmallDivisorsByMultiplication)
{
    static_assert(!FX_HAVE_DIV32, "the multiply form");
    std::mt19937 rng(11);
    for (int k = 1; k <= 16; k++) {
        for (int32_t n = -70000; n <= 70000; n++)
            ASSERT_EQ(fx__div_small(n, k), n / k) << n << " / " << k;
        for (int i = 0; i < 300000; i++) {
            int32_t n = (int32_t)rng();
            if (n == INT32_MIN)
                continue;
            ASSERT_EQ(fx__div_small(n, k), n / k) << n << " / " << k;
        }
        ASSERT_EQ(fx__div_small(INT32_MAX, k), INT32_MAX / k);
        ASSERT_EQ(fx__div_small(-INT32_MAX, k), -INT32_MAX / k);
    }
}

TEST(Arith, FloorDivisions)
{
    std::mt19937 rng(10);
    for (int i = 0; i < 200000; i++) {
        int32_t n = (int32_t)rng() >> (rng() % 31), d = (int32_t)(rng() >> (1 + rng() % 31)) + 1;
        ASSERT_EQ(fx__floor_div32(n, d), (int32_t)std::floor((double)n / d)) << n << " " << d;
        ASSERT_EQ(fx__floor_div64(n, d), (int64_t)std::floor((double)n / d));
        ASSERT_EQ(fx__ceil16(n >> 4), (int32_t)std::ceil((double)(n >> 4) / 16));
    }
}

// The core's own 64-bit divides (no libgcc __aeabi_uldivmod on the 32-bit cores): quotient
// and remainder against the host's, for dividends and divisors of every length — below and
// above 2^32 (the one-digit and the wide loops), dividends whose high word is below, equal
// to or above the divisor, divisors with the top bit set (the step's carry), and the
// extremes — and the signed floor form of the edge set-up.
TEST(Arith, Udiv64IsTheExactQuotient)
{
    std::mt19937_64 rng(61);
    const uint64_t edges[] = {0, 1, 2, 3, 0x7FFFFFFFu, 0x80000000u, 0xFFFFFFFFu, 0x100000000ull, 0x100000001ull,
                              0x7FFFFFFFFFFFFFFFull, 0x8000000000000000ull, 0xFFFFFFFFFFFFFFFFull,
                              0xFFFFFFFF00000000ull, 0x00000000FFFFFFFEull};
    auto check = [](uint64_t n, uint64_t d) {
        uint64_t r = 12345;
        const uint64_t q = fx__udiv64(n, d, &r);
        ASSERT_EQ(q, n / d) << n << " / " << d;
        ASSERT_EQ(r, n % d) << n << " % " << d;
        ASSERT_EQ(fx__udiv64(n, d, nullptr), n / d);
        if (!(d >> 32)) {
            uint32_t r32 = 12345;
            ASSERT_EQ(fx__udiv64_32(n, (uint32_t)d, &r32), n / d) << n << " / " << d;
            ASSERT_EQ(r32, n % d) << n << " % " << d;
        }
    };
    for (uint64_t n : edges)
        for (uint64_t d : edges)
            if (d)
                check(n, d);
    for (int i = 0; i < 2000000; i++) {
        const uint64_t x = rng(), y = rng();
        const uint64_t n = x >> (y % 64), d = rng() >> ((y >> 6) % 64);
        if (d)
            check(n, d);
        if (d >> 32)
            check(n % d, d); /* remainder-sized dividends */
        if ((uint32_t)d)
            check(((uint64_t)((uint32_t)(x >> 32) % (uint32_t)d) << 32) | (uint32_t)x, (uint32_t)d); /* high word < d */
    }
    for (int i = 0; i < 1000000; i++) {
        const uint64_t x = rng();
        const int64_t n = (int64_t)(x >> 1) >> ((x >> 8) % 62) * ((x & 1) ? 1 : 0);
        const int64_t sn = (x >> 7) & 1 ? -n : n;
        const uint32_t d = (uint32_t)(rng() >> (32 + (x >> 20) % 32)) | 1u;
        uint32_t rem = 0;
        const int64_t q = fx__sdiv64_floor(sn, d, &rem);
        int64_t want_q = sn / (int64_t)d, want_r = sn % (int64_t)d;
        if (want_r < 0)
            want_q--, want_r += d;
        ASSERT_EQ(q, want_q) << sn << " / " << d;
        ASSERT_EQ((int64_t)rem, want_r) << sn << " / " << d;
    }
}

}  // namespace
