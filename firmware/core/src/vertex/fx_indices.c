/*
 * fx_indices.c — the draw calls' index check (fx__indices_below): every index below the
 * vertex count before anything is drawn, so a bad index is an error and nothing of the
 * draw is lost half-way. With SIMD where the target has it: 16-bit lanes, saturating
 * differences index - (n - 1), ORed (all zero when every index is below n): eight lanes an
 * instruction with SSE2, two with the ARMv7E-M DSP instructions (Cortex-M4/M7). The
 * portable loop does the rest, and everything elsewhere (or with FX_NO_ASM).
 * tests/checks/core_fast_paths_qemu.sh compares each form with a plain loop (on QEMU for the
 * Cortex-M ones), tests/unit/test_pipeline_draw.cpp the draw calls' errors.
 */
#include "vertex/fx_pipeline_internal.h"

#if FX_HAVE_SSE2
#include <emmintrin.h>
#elif FX_HAVE_SIMD32
#include <arm_acle.h>
#endif

int fx__indices_below(const uint16_t *ix, uint32_t count, uint32_t n)
{
    uint32_t k = 0, all = 0x80000000u;
    if (n == 0 || n > 0xFFFFu)
        return count == 0 || n > 0xFFFFu;
#if FX_HAVE_SSE2
    {
        const __m128i lim = _mm_set1_epi16((short)(n - 1));
        __m128i acc = _mm_setzero_si128();
        for (; k + 32 <= count; k += 32) {
            const __m128i *q = (const __m128i *)(const void *)(ix + k);
            const __m128i a = _mm_subs_epu16(_mm_loadu_si128(q), lim);
            const __m128i b = _mm_subs_epu16(_mm_loadu_si128(q + 1), lim);
            const __m128i c = _mm_subs_epu16(_mm_loadu_si128(q + 2), lim);
            const __m128i d = _mm_subs_epu16(_mm_loadu_si128(q + 3), lim);
            acc = _mm_or_si128(acc, _mm_or_si128(_mm_or_si128(a, b), _mm_or_si128(c, d)));
        }
        for (; k + 8 <= count; k += 8)
            acc = _mm_or_si128(acc, _mm_subs_epu16(_mm_loadu_si128((const __m128i *)(const void *)(ix + k)), lim));
        if (_mm_movemask_epi8(_mm_cmpeq_epi16(acc, _mm_setzero_si128())) != 0xFFFF)
            return 0;
    }
#elif FX_HAVE_SIMD32
    {
        typedef uint32_t FX_MAY_ALIAS pair;
        const uint32_t lim = (n - 1) * 0x10001u;
        uint32_t acc = 0;
        const pair *q;
        if (((uintptr_t)ix & 2u) && count) /* to a word boundary */
            acc = __uqsub16(ix[k++], lim);
        q = (const pair *)(const void *)(ix + k);
        {
            const pair *const end = q + (count - k) / 16 * 8; /* sixteen indices a turn */
            k += (uint32_t)(count - k) / 16 * 16;
            for (; q != end; q += 8)
                acc |= __uqsub16(q[0], lim) | __uqsub16(q[1], lim) | __uqsub16(q[2], lim) |
                       __uqsub16(q[3], lim) | __uqsub16(q[4], lim) | __uqsub16(q[5], lim) |
                       __uqsub16(q[6], lim) | __uqsub16(q[7], lim);
        }
        if (acc)
            return 0;
    }
#endif
    /* index - n < 0 for every index: the sign bits ANDed, no branch per index */
    for (; k + 4 <= count; k += 4)
        all &= ((uint32_t)ix[k] - n) & ((uint32_t)ix[k + 1] - n) & ((uint32_t)ix[k + 2] - n) &
               ((uint32_t)ix[k + 3] - n);
    for (; k < count; k++)
        all &= (uint32_t)ix[k] - n;
    return (all & 0x80000000u) != 0;
}
