/*
 * fx_arith.c — the reciprocal of fx_arith.h for cores without a 64-bit divide: a 16-bit
 * first estimate (fx__recip_est16: the table of 256 first guesses kept here, or a line),
 * a Newton step in 32-bit fixed point (about 30 bits), and a correction to the exact floor
 * (at most a few steps of one), so every core agrees; on ARMv6-M the leading-zero table;
 * and the exact 64-bit divide of those cores (fx__udiv64), in place of libgcc's.
 */
#include "math/fx_arith.h"

#if FX_ARCH_ARMV6M && FX_CONFIG_FAST_PATHS
const uint8_t fx__clz8[256] = {
    8, 7, 6, 6, 5, 5, 5, 5, 4, 4, 4, 4, 4, 4, 4, 4, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3,
    2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2,
    1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1,
    1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1,
    0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
    0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
    0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
    0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
#endif

#if FX__RECIP_TABLE
/* round(2^16 / x) - 2^16 for x the middle of [(256 + i) / 512, (257 + i) / 512): the first
 * guess of the reciprocals (fx__recip_est16). */
const uint16_t fx__recip_table[256] = {
65280, 64772, 64268, 63768, 63272, 62779, 62290, 61805, 61324, 60846, 60372, 59901,
59434, 58970, 58510, 58053, 57600, 57149, 56702, 56259, 55818, 55381, 54947, 54516,
54088, 53663, 53241, 52822, 52406, 51993, 51582, 51175, 50771, 50369, 49970, 49574,
49180, 48789, 48401, 48015, 47632, 47252, 46874, 46499, 46126, 45756, 45388, 45022,
44659, 44298, 43940, 43584, 43230, 42879, 42530, 42183, 41838, 41496, 41155, 40817,
40481, 40147, 39815, 39486, 39158, 38832, 38509, 38187, 37867, 37550, 37234, 36920,
36608, 36298, 35990, 35684, 35380, 35077, 34776, 34477, 34180, 33885, 33591, 33299,
33009, 32720, 32433, 32148, 31864, 31582, 31302, 31024, 30746, 30471, 30197, 29925,
29654, 29385, 29117, 28851, 28586, 28323, 28061, 27800, 27541, 27284, 27028, 26773,
26520, 26268, 26018, 25769, 25521, 25274, 25029, 24785, 24543, 24302, 24062, 23823,
23586, 23350, 23115, 22881, 22649, 22418, 22188, 21959, 21732, 21505, 21280, 21056,
20833, 20611, 20391, 20171, 19953, 19736, 19520, 19305, 19091, 18878, 18666, 18455,
18245, 18037, 17829, 17622, 17417, 17212, 17009, 16806, 16605, 16404, 16204, 16006,
15808, 15611, 15416, 15221, 15027, 14834, 14642, 14451, 14261, 14071, 13883, 13695,
13509, 13323, 13138, 12954, 12771, 12588, 12407, 12226, 12047, 11868, 11689, 11512,
11336, 11160, 10985, 10811, 10638, 10465, 10293, 10122, 9952, 9783, 9614, 9446,
9279, 9112, 8947, 8782, 8617, 8454, 8291, 8129, 7968, 7807, 7647, 7488,
7329, 7171, 7014, 6858, 6702, 6547, 6392, 6238, 6085, 5932, 5781, 5629,
5479, 5329, 5179, 5031, 4883, 4735, 4588, 4442, 4296, 4151, 4007, 3863,
3720, 3577, 3435, 3294, 3153, 3012, 2873, 2733, 2595, 2457, 2319, 2182,
2046, 1910, 1775, 1640, 1506, 1372, 1239, 1106, 974, 843, 712, 581,
451, 322, 193, 64};
#endif

#if !FX_HAVE_DIV64


uint32_t fx__recip32(uint32_t d)
{
    /* y approximates 2^63 / d = 2^31 / x for x = d / 2^32 in [1/2, 1): fx__recip_est16 on
     * the top 16 bits of d (about 16 bits), one Newton step on the exact remainder (about 30
     * bits), then the correction to the floor */
    const uint32_t yh = fx__recip_est16(d >> 16); /* 2^32 / (d >> 16), 16 bits */
    uint32_t y = yh >= 0x20000u ? 0xFFFFFFFFu : yh << 15;
    uint64_t p;
    int64_t err;
    int32_t e;
    /* y' = y + y (2^63 - d y) / 2^63, with the remainder exact */
    p = fx__umul(d, y);
    err = (int64_t)(((uint64_t)1 << 63) - p);                           /* |err| < 2^49 */
    e = (int32_t)fx__sar64(err, 17);
    y += (uint32_t)(int32_t)fx__sar64(fx__smul(e, (int32_t)(y >> 1)), 45);
    /* exact floor: y d <= 2^63 < (y + 1) d, clamped to 2^32 - 1 */
    p = fx__umul(d, y);
    while (p > ((uint64_t)1 << 63)) {
        y--;
        p -= d;
    }
    while (y != 0xFFFFFFFFu && p + d <= ((uint64_t)1 << 63)) {
        y++;
        p += d;
    }
    return y;
}

#endif

#if !FX_HAVE_DIV64
/* (hi 2^32 + lo) / d for hi < d: the quotient (below 2^32), one bit a step, the remainder
 * kept below d (top: the bit shifted out of it, when d >= 2^31). */
static uint32_t udiv_word(uint32_t hi, uint32_t lo, uint32_t d, uint32_t *rem)
{
    int i;
    for (i = 0; i < 32; i++) {
        const uint32_t top = hi >> 31;
        hi = (hi << 1) | (lo >> 31);
        lo <<= 1;
        if (top || hi >= d) {
            hi -= d;
            lo |= 1u;
        }
    }
    *rem = hi;
    return lo;
}

uint64_t fx__udiv64_32(uint64_t n, uint32_t d, uint32_t *rem)
{
    /* long division by one 32-bit digit: the high word's quotient (when it has one), then
     * the low word's from that remainder */
    const uint32_t nh = (uint32_t)(n >> 32);
    uint32_t qh = 0, r = nh, ql;
    if (nh >= d)
        qh = udiv_word(0, nh, d, &r);
    ql = udiv_word(r, (uint32_t)n, d, &r);
    if (rem)
        *rem = r;
    return ((uint64_t)qh << 32) | ql;
}

uint64_t fx__udiv64(uint64_t n, uint64_t d, uint64_t *rem)
{
    uint64_t r;
    uint32_t q;
    int i;
    if (!(d >> 32)) {
        uint32_t r32;
        const uint64_t q64 = fx__udiv64_32(n, (uint32_t)d, &r32);
        if (rem)
            *rem = r32;
        return q64;
    }
    /* d >= 2^32: the quotient is below 2^32, and the remainder after the high word is that
     * word; the low word's 32 bits one at a time. r < d <= 2^63 never carries out; a d
     * above 2^63 leaves r = n >> (32 - i) < 2^63 until the last step. */
    r = n >> 32;
    q = (uint32_t)n;
    for (i = 0; i < 32; i++) {
        r = (r << 1) | (q >> 31);
        q <<= 1;
        if (r >= d) {
            r -= d;
            q |= 1u;
        }
    }
    if (rem)
        *rem = r;
    return q;
}
#endif
