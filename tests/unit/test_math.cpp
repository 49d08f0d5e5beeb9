// test_math.cpp — fixel's scalar and vector fixed-point maths against libm (long double,
// so the reference is exact to far below one LSB) and GLM (double), on many seeded random
// inputs plus edge cases. Each function must stay within the bound stated in its header;
// the worst error seen is printed ("worst fx_sin error: ... LSB").
#include <gtest/gtest.h>

#include <cmath>
#include <glm/glm.hpp>

#include "math_check.h"

using namespace mc;

// Internal to the core (src/fx_math_internal.h), tested directly because every length,
// normalisation and square root goes through it.
extern "C" uint64_t fx__isqrt64(uint64_t n);

namespace {

constexpr int kN = 20000;   // random samples per function (plus edge cases)
typedef long double LD;

TEST(FxScalar, MulIsRoundedAndSaturating)
{
    Gen g(1);
    ErrorTracker e("fx_mul", 0.5), ef("fx_mul_fast", 0.5);
    auto one = [&](fx32 a, fx32 b) {
        LD exact = (LD)a * (LD)b / 65536.0L;
        e.check(fx_mul(a, b), exact, str(a, b));
        if (std::fabs((double)exact) < 2147483647.0)
            ef.check(fx_mul_fast(a, b), exact, str(a, b));
    };
    for (fx32 a : kEdges)
        for (fx32 b : kEdges) one(a, b);
    for (int i = 0; i < kN; i++) {
        one(g.any(), g.any());
        one(g.logu(0, 31), g.logu(0, 31));
        one(g.logu(0, 24), g.logu(0, 24));
    }
    EXPECT_EQ(fx_mul(FX32_MAX, FX32_MAX), FX32_MAX);
    EXPECT_EQ(fx_mul(FX32_MIN, FX32_MAX), FX32_MIN);
    EXPECT_EQ(fx_mul(FX_INT(3), FX_Q(1, 2)), FX_Q(3, 2));
    EXPECT_LE(e.worst(), 0.5);
}

TEST(FxScalar, DivAndRecipAreExactlyRounded)
{
    Gen g(2);
    ErrorTracker e("fx_div", 0.5), er("fx_recip", 0.5);
    auto one = [&](fx32 a, fx32 b) {
        if (b == 0) return;
        e.check(fx_div(a, b), (LD)a * 65536.0L / (LD)b, str(a, b));
    };
    for (fx32 a : kEdges)
        for (fx32 b : kEdges) one(a, b);
    for (int i = 0; i < kN; i++) {
        one(g.any(), g.any());
        one(g.logu(0, 31), g.logu(0, 31));
        one(g.logu(10, 31), g.logu(0, 12));   // large quotients, saturation
        fx32 b = g.logu(0, 31);
        if (b) er.check(fx_recip(b), 4294967296.0L / (LD)b, str(b));
    }
    for (fx32 b : kEdges)
        if (b) er.check(fx_recip(b), 4294967296.0L / (LD)b, str(b));
    // Exhaustive over every divisor near one, where the table seeds change.
    for (fx32 b = FX_ONE / 2; b <= 2 * FX_ONE; b++) er.check(fx_recip(b), 4294967296.0L / (LD)b, str(b));
    EXPECT_EQ(fx_div(FX_ONE, 0), FX32_MAX);
    EXPECT_EQ(fx_div(-FX_ONE, 0), FX32_MIN);
    EXPECT_EQ(fx_div(0, 0), FX32_MAX);
    EXPECT_EQ(fx_recip(0), FX32_MAX);
    EXPECT_EQ(fx_div(FX32_MIN, -FX_ONE), FX32_MAX);
    EXPECT_EQ(fx_div(FX32_MIN, FX_ONE), FX32_MIN);
    EXPECT_EQ(fx_div(FX_INT(1), FX_INT(3)), FX_Q(1, 3));
}

TEST(FxScalar, DivPreparedIsDivBitForBit)
{
    Gen g(21);
    for (int i = 0; i < kN; i++) {
        fx32 b = (i & 1) ? g.any() : g.logu(0, 20);
        if (i % 1000 == 0) b = 0;
        fx_recip_t rc;
        fx_recip_prepare(b, &rc);
        for (int k = 0; k < 3; k++) {
            fx32 a = (k & 1) ? g.any() : g.logu(0, 31);
            ASSERT_EQ(fx_div_prepared(a, &rc), fx_div(a, b)) << str(a, b);
        }
    }
}

TEST(FxScalar, IntegerSqrtIsExactFloor)
{
    Gen g(22);
    auto ok = [](uint64_t n) {
        uint64_t r = fx__isqrt64(n);
        unsigned __int128 r2 = (unsigned __int128)r * r, r12 = (unsigned __int128)(r + 1) * (r + 1);
        return r2 <= n && r12 > n;
    };
    for (uint64_t n = 0; n < 200000; n++) ASSERT_TRUE(ok(n)) << n;
    for (int i = 0; i < 20 * kN; i++) {
        uint64_t n = g.bits() >> (g.bits() % 64);
        ASSERT_TRUE(ok(n)) << n;
        uint64_t r = n >> 32;   // perfect squares and their neighbours
        ASSERT_TRUE(ok(r * r)) << r;
        ASSERT_TRUE(ok(r * r - 1)) << r;
        ASSERT_TRUE(ok(r * r + 1)) << r;
    }
    ASSERT_TRUE(ok(UINT64_MAX));
    EXPECT_EQ(fx__isqrt64(UINT64_MAX), 0xFFFFFFFFull);
    EXPECT_EQ(fx__isqrt64((uint64_t)0xFFFFFFFF * 0xFFFFFFFF), 0xFFFFFFFFull);
}

TEST(FxScalar, SqrtAndRsqrt)
{
    Gen g(3);
    ErrorTracker e("fx_sqrt", 0.5), er("fx_rsqrt", 0.5);
    auto one = [&](fx32 a) {
        if (a < 0) {
            EXPECT_EQ(fx_sqrt(a), 0);
            EXPECT_EQ(fx_rsqrt(a), FX32_MAX);
            return;
        }
        e.check(fx_sqrt(a), std::sqrt((LD)a * 65536.0L), str(a));
        if (a > 0) er.check(fx_rsqrt(a), 16777216.0L / std::sqrt((LD)a), str(a));
    };
    for (fx32 a : kEdges) one(a);
    for (int i = 0; i < kN; i++) {
        one(g.any());
        one(g.logu(0, 31));
    }
    for (fx32 a = 0; a < 70000; a++) one(a);   // every small value
    EXPECT_EQ(fx_rsqrt(0), FX32_MAX);
    EXPECT_EQ(fx_sqrt(FX_INT(4)), FX_INT(2));
}

TEST(FxScalar, SinCosOverTheWholeDomain)
{
    Gen g(4);
    ErrorTracker es("fx_sin", 0.51), ec("fx_cos", 0.51);
    auto one = [&](fx32 a) {
        LD x = (LD)a / 65536.0L;
        fx32 s, c;
        fx_sincos(a, &s, &c);
        es.check(s, std::sin(x) * 65536.0L, str(a));
        ec.check(c, std::cos(x) * 65536.0L, str(a));
        if (s != fx_sin(a) || c != fx_cos(a)) ADD_FAILURE() << "fx_sincos != fx_sin/fx_cos at " << str(a);
    };
    for (fx32 a : kEdges) one(a);
    // Every angle in [-2 pi, 2 pi] (823k values), then random ones over the whole range.
    for (fx32 a = -FX_TWO_PI; a <= FX_TWO_PI; a++) one(a);
    for (int i = 0; i < 5 * kN; i++) {
        one(g.any());
        one(g.logu(0, 31));
    }
}

TEST(FxScalar, Atan2)
{
    Gen g(5);
    ErrorTracker e("fx_atan2", 0.51);
    auto one = [&](fx32 y, fx32 x) {
        if (x == 0 && y == 0) {
            EXPECT_EQ(fx_atan2(y, x), 0);
            return;
        }
        e.check(fx_atan2(y, x), std::atan2((LD)y, (LD)x) * 65536.0L, str(y, x));
    };
    for (fx32 y : kEdges)
        for (fx32 x : kEdges) one(y, x);
    for (int i = 0; i < 5 * kN; i++) {
        one(g.any(), g.any());
        one(g.logu(0, 31), g.logu(0, 31));
        one(g.logu(0, 8), g.logu(0, 8));   // tiny integers: exact ratios matter
    }
    EXPECT_EQ(fx_atan2(0, -FX_ONE), FX_PI);
    EXPECT_EQ(fx_atan2(FX_ONE, 0), FX_HALF_PI);
    EXPECT_EQ(fx_atan2(-FX_ONE, 0), -FX_HALF_PI);
}

TEST(FxScalar, AcosAsinExhaustive)
{
    ErrorTracker ec("fx_acos", 0.51), es("fx_asin", 0.51);
    for (fx32 x = -FX_ONE; x <= FX_ONE; x++) {   // every value of the domain
        LD v = (LD)x / 65536.0L;
        ec.check(fx_acos(x), std::acos(v) * 65536.0L, str(x));
        es.check(fx_asin(x), std::asin(v) * 65536.0L, str(x));
    }
    EXPECT_EQ(fx_acos(FX_INT(5)), 0);             // clamped to 1
    EXPECT_EQ(fx_acos(FX32_MIN), FX_PI);          // clamped to -1
    EXPECT_EQ(fx_asin(FX32_MAX), FX_HALF_PI);
}

TEST(FxScalar, LerpAddSub)
{
    Gen g(6);
    ErrorTracker e("fx_lerp", 0.5), ea("fx_add/fx_sub", 0.0);
    for (int i = 0; i < kN; i++) {
        fx32 a = g.any(), b = g.any(), t = (i & 1) ? g.fx(-0.5, 1.5) : g.any();
        e.check(fx_lerp(a, b, t), (LD)a + ((LD)b - (LD)a) * (LD)t / 65536.0L, str(a, b) + " t=" + str(t));
        ea.check(fx_add(a, b), (LD)a + (LD)b, str(a, b));
        ea.check(fx_sub(a, b), (LD)a - (LD)b, str(a, b));
    }
    EXPECT_EQ(fx_lerp(FX_INT(2), FX_INT(4), FX_HALF), FX_INT(3));
    EXPECT_EQ(fx_add(FX32_MAX, 1), FX32_MAX);
    EXPECT_EQ(fx_sub(FX32_MIN, 1), FX32_MIN);
}

// ---- vectors against GLM (double) --------------------------------------------------

glm::dvec3 G(fx_vec3 v) { return glm::dvec3(v.x, v.y, v.z) / kOne; }
glm::dvec4 G(fx_vec4 v) { return glm::dvec4(v.x, v.y, v.z, v.w) / kOne; }

fx_vec3 rand3(Gen &g, int lo, int hi) { return fx_vec3_make(g.logu(lo, hi), g.logu(lo, hi), g.logu(lo, hi)); }
fx_vec4 rand4(Gen &g, int lo, int hi)
{
    return fx_vec4_make(g.logu(lo, hi), g.logu(lo, hi), g.logu(lo, hi), g.logu(lo, hi));
}

std::string str3(fx_vec3 v) { return "(" + str(v.x) + ", " + str(v.y) + ", " + str(v.z) + ")"; }

TEST(FxVec, Vec3AgainstGlm)
{
    Gen g(7);
    ErrorTracker eadd("fx_vec3_add/sub", 0.0), escale("fx_vec3_scale", 0.5), edot("fx_vec3_dot", 0.5),
        ecross("fx_vec3_cross", 0.5), elen("fx_vec3_length", 0.5), enorm("fx_vec3_normalize", 0.51);
    for (int i = 0; i < kN; i++) {
        int hi = (i % 3 == 0) ? 31 : (i % 3 == 1 ? 24 : 18);
        fx_vec3 a = rand3(g, 0, hi), b = rand3(g, 0, hi);
        fx32 s = g.logu(0, hi);
        glm::dvec3 ga = G(a), gb = G(b);
        std::string w = str3(a) + " " + str3(b);
        fx_vec3 r = fx_vec3_add(a, b);
        glm::dvec3 x = (ga + gb) * kOne;
        eadd.check(r.x, x.x, w); eadd.check(r.y, x.y, w); eadd.check(r.z, x.z, w);
        r = fx_vec3_sub(a, b);
        x = (ga - gb) * kOne;
        eadd.check(r.x, x.x, w); eadd.check(r.y, x.y, w); eadd.check(r.z, x.z, w);
        r = fx_vec3_scale(a, s);
        x = ga * D(s) * kOne;
        escale.check(r.x, x.x, w); escale.check(r.y, x.y, w); escale.check(r.z, x.z, w);
        // dot and cross: exact in long double (products of two 31-bit numbers)
        LD dd = ((LD)a.x * b.x + (LD)a.y * b.y + (LD)a.z * b.z) / 65536.0L;
        edot.check(fx_vec3_dot(a, b), dd, w);
        r = fx_vec3_cross(a, b);
        ecross.check(r.x, ((LD)a.y * b.z - (LD)a.z * b.y) / 65536.0L, w);
        ecross.check(r.y, ((LD)a.z * b.x - (LD)a.x * b.z) / 65536.0L, w);
        ecross.check(r.z, ((LD)a.x * b.y - (LD)a.y * b.x) / 65536.0L, w);
        glm::dvec3 gc = glm::cross(ga, gb) * kOne;   // GLM agrees where double is exact enough
        if (hi <= 18) {
            EXPECT_NEAR(r.x, gc.x, 0.5 + 1e-6);
            EXPECT_NEAR(r.z, gc.z, 0.5 + 1e-6);
        }
        elen.check(fx_vec3_length(a), std::sqrt((LD)a.x * a.x + (LD)a.y * a.y + (LD)a.z * a.z), w);
        fx_vec3 n = fx_vec3_normalize(a);
        glm::dvec3 gn = glm::normalize(ga) * kOne;
        enorm.check(n.x, gn.x, w); enorm.check(n.y, gn.y, w); enorm.check(n.z, gn.z, w);
    }
    fx_vec3 z = fx_vec3_normalize(fx_vec3_make(0, 0, 0));
    EXPECT_EQ(z.x | z.y | z.z, 0);
    EXPECT_EQ(fx_vec3_length(fx_vec3_make(FX32_MIN, FX32_MIN, FX32_MIN)), FX32_MAX);
    fx_vec3 big = fx_vec3_add(fx_vec3_make(FX32_MAX, 0, 0), fx_vec3_make(FX_ONE, 0, 0));
    EXPECT_EQ(big.x, FX32_MAX);
}

TEST(FxVec, Vec2AndVec4AgainstGlm)
{
    Gen g(8);
    ErrorTracker edot4("fx_vec4_dot", 0.5), elen4("fx_vec4_length", 0.5), enorm4("fx_vec4_normalize", 0.51),
        enorm2("fx_vec2_normalize", 0.51), ecross2("fx_vec2_cross", 0.5), elen2("fx_vec2_length", 0.5),
        escale4("fx_vec4_scale", 0.5), elerp("fx_vec3/4_lerp", 0.5);
    for (int i = 0; i < kN; i++) {
        int hi = (i & 1) ? 31 : 20;
        fx_vec4 a = rand4(g, 0, hi), b = rand4(g, 0, hi);
        std::string w = "a.x=" + str(a.x);
        edot4.check(fx_vec4_dot(a, b), ((LD)a.x * b.x + (LD)a.y * b.y + (LD)a.z * b.z + (LD)a.w * b.w) / 65536.0L, w);
        elen4.check(fx_vec4_length(a),
                    std::sqrt((LD)a.x * a.x + (LD)a.y * a.y + (LD)a.z * a.z + (LD)a.w * a.w), w);
        fx_vec4 n = fx_vec4_normalize(a);
        glm::dvec4 gn = glm::normalize(G(a)) * kOne;
        enorm4.check(n.x, gn.x, w); enorm4.check(n.y, gn.y, w); enorm4.check(n.z, gn.z, w); enorm4.check(n.w, gn.w, w);
        fx32 s = g.logu(0, 20);
        fx_vec4 sc = fx_vec4_scale(a, s);
        escale4.check(sc.w, (LD)a.w * s / 65536.0L, w);
        fx32 t = g.fx(0, 1);
        fx_vec4 l = fx_vec4_lerp(a, b, t);
        elerp.check(l.y, (LD)a.y + ((LD)b.y - a.y) * t / 65536.0L, w);
        fx_vec3 l3 = fx_vec3_lerp(fx_vec3_from_vec4(a), fx_vec3_from_vec4(b), t);
        elerp.check(l3.z, (LD)a.z + ((LD)b.z - a.z) * t / 65536.0L, w);
        fx_vec2 p = fx_vec2_make(a.x, a.y), q = fx_vec2_make(b.x, b.y);
        ecross2.check(fx_vec2_cross(p, q), ((LD)p.x * q.y - (LD)p.y * q.x) / 65536.0L, w);
        elen2.check(fx_vec2_length(p), std::sqrt((LD)p.x * p.x + (LD)p.y * p.y), w);
        fx_vec2 n2 = fx_vec2_normalize(p);
        glm::dvec2 gn2 = glm::normalize(glm::dvec2(p.x, p.y)) * kOne;
        enorm2.check(n2.x, gn2.x, w); enorm2.check(n2.y, gn2.y, w);
        fx_vec2 s2 = fx_vec2_sub(fx_vec2_add(p, q), q);
        if (std::fabs((double)p.x + q.x) < 2e9 && std::fabs((double)p.y + q.y) < 2e9) {
            EXPECT_EQ(s2.x, p.x);
            EXPECT_EQ(s2.y, p.y);
        }
    }
    EXPECT_EQ(fx_vec4_length(fx_vec4_make(FX32_MIN, FX32_MIN, FX32_MIN, FX32_MIN)), FX32_MAX);
    EXPECT_EQ(fx_vec2_dot(fx_vec2_make(FX_INT(2), FX_INT(3)), fx_vec2_make(FX_INT(4), FX_INT(5))), FX_INT(23));
}

} // namespace
