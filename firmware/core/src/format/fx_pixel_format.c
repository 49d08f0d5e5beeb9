/*
 * fx_pixel_format.c — format sizes, pixel packing and buffer fills (the palette look-up
 * table of I8 targets is built in palette/fx_palette.c).
 */
#include <string.h>

#include "format/fx_pixel_pack.h"

const uint8_t fx__bayer4[4][4] = {
    {0, 8, 2, 10},
    {12, 4, 14, 6},
    {3, 11, 1, 9},
    {15, 7, 13, 5},
};

int fx__format_bytes_pp(int format)
{
    switch (format) {
    case FX_FMT_RGB565_LE:
    case FX_FMT_RGB565_BE:
        return 2;
    case FX_FMT_RGB888:
        return 3;
    case FX_FMT_RGB332:
    case FX_FMT_L8:
    case FX_FMT_I8:
        return 1;
    default:
        return 0; /* MONO1: bits */
    }
}

/* The packed value of one pixel, as it is stored: 16-bit formats as the uint16 in memory
 * order (BE already swapped), RGB888 as 0xBBGGRR (bytes R, G, B), MONO1 as 0 or 1. */
uint32_t fx__pack_pixel(const fx_context *ctx, int x, int y, unsigned r, unsigned g,
                        unsigned b, int dither)
{
    unsigned t = dither ? fx__bayer4[y & 3][x & 3] : 0;
    switch (ctx->format) {
    case FX_FMT_RGB565_LE:
        return fx__pack565(r, g, b, t);
    case FX_FMT_RGB565_BE:
        return fx__bswap16(fx__pack565(r, g, b, t));
    case FX_FMT_RGB888:
        return r | (g << 8) | (b << 16);
    case FX_FMT_RGB332:
        return fx__pack332(r, g, b, t);
    case FX_FMT_L8:
        return fx__lum(r, g, b);
    case FX_FMT_I8:
        return ctx->palette_lut[fx__rgb444(r, g, b, t)];
    default:
        return fx__mono(r, g, b, dither, t);
    }
}

/* The widest store the target does well (64 bits: one STRD on ARMv7-M, two STR on
 * ARMv6-M); may_alias because the buffers hold uint16 or bytes. */
#if FX_HAVE_MAY_ALIAS
typedef uint64_t FX_MAY_ALIAS fx_fill_word;
#else
typedef uint32_t fx_fill_word;
#endif

/* The block loop of fx__fill16 where the target stores more than 8 bytes an instruction:
 * fill_blocks(q, n, w) stores w (the value in every 16-bit lane) over the most whole blocks
 * of FILL_BLOCK halves that n >= FILL_BLOCK halves from q (FILL_ALIGN-aligned) hold (the
 * vector form then the whole vectors after them too), and returns their end (the count
 * runs down by blocks: no divide). Store-multiple on the
 * M-profile cores (ten registers, 40 bytes, on Thumb-2; five, 20 bytes, on Thumb-1), 16-byte
 * vector stores elsewhere; the portable word loop below does the rest (and everything on
 * other targets, or with FX_NO_ASM). tests/checks/core_fast_paths_qemu.sh compares each with the
 * portable loop on QEMU, tests/unit/test_raster_formats.cpp the host's. */
#if FX_ASM_THUMB2
#define FILL_ALIGN 4u
#define FILL_BLOCK 80u /* four STM of 40 bytes */
static uint16_t *fill_blocks(uint16_t *q, size_t n, uint32_t w)
{
    register uint16_t *rq __asm__("r0") = q;
    register size_t rk __asm__("r1") = n - FILL_BLOCK; /* blocks after this one, in halves */
    register uint32_t rw __asm__("r2") = w;
    __asm__ __volatile__("mov r3, r2\n\t"
                         "mov r4, r2\n\t"
                         "mov r5, r2\n\t"
                         "mov r6, r2\n\t"
                         "mov r8, r2\n\t"
                         "mov r9, r2\n\t"
                         "mov r10, r2\n\t"
                         "mov r11, r2\n\t"
                         "mov r12, r2\n"
                         "1:\n\t"
                         "stmia r0!, {r2-r6, r8-r12}\n\t"
                         "stmia r0!, {r2-r6, r8-r12}\n\t"
                         "stmia r0!, {r2-r6, r8-r12}\n\t"
                         "stmia r0!, {r2-r6, r8-r12}\n\t"
                         "subs r1, r1, #80\n\t"
                         "bcs 1b"
                         : "+r"(rq), "+r"(rk)
                         : "r"(rw)
                         : "r3", "r4", "r5", "r6", "r8", "r9", "r10", "r11", "r12", "cc", "memory");
    return rq;
}
#elif FX_ASM_THUMB1
#define FILL_ALIGN 4u
#define FILL_BLOCK 40u /* four STM of 20 bytes (r7 left alone: it may be the frame pointer) */
/* (GCC takes Thumb-1 inline assembly in the divided syntax: sub r1, #40 is SUBS) */
static uint16_t *fill_blocks(uint16_t *q, size_t n, uint32_t w)
{
    register uint16_t *rq __asm__("r0") = q;
    register size_t rk __asm__("r1") = n - FILL_BLOCK; /* blocks after this one, in halves */
    register uint32_t rw __asm__("r2") = w;
    __asm__ __volatile__("mov r3, r2\n\t"
                         "mov r4, r2\n\t"
                         "mov r5, r2\n\t"
                         "mov r6, r2\n"
                         "1:\n\t"
                         "stmia r0!, {r2-r6}\n\t"
                         "stmia r0!, {r2-r6}\n\t"
                         "stmia r0!, {r2-r6}\n\t"
                         "stmia r0!, {r2-r6}\n\t"
                         "sub r1, #40\n\t"
                         "bcs 1b"
                         : "+l"(rq), "+l"(rk)
                         : "l"(rw)
                         : "r3", "r4", "r5", "r6", "cc", "memory");
    return rq;
}
#elif FX_HAVE_VEC16
#define FILL_ALIGN 16u
#define FILL_BLOCK 256u /* 32 stores of 16 bytes */
typedef uint32_t fx_fill_vec __attribute__((__vector_size__(16), __may_alias__));
static uint16_t *fill_blocks(uint16_t *q, size_t n, uint32_t w)
{
    const fx_fill_vec x = {w, w, w, w};
    fx_fill_vec *o = (fx_fill_vec *)(void *)q;
    size_t k = n / FILL_BLOCK, r = n % FILL_BLOCK / 8; /* then r whole vectors more */
    for (; k; k--, o += 32) {
        o[0] = x, o[1] = x, o[2] = x, o[3] = x, o[4] = x, o[5] = x, o[6] = x, o[7] = x;
        o[8] = x, o[9] = x, o[10] = x, o[11] = x, o[12] = x, o[13] = x, o[14] = x, o[15] = x;
        o[16] = x, o[17] = x, o[18] = x, o[19] = x, o[20] = x, o[21] = x, o[22] = x, o[23] = x;
        o[24] = x, o[25] = x, o[26] = x, o[27] = x, o[28] = x, o[29] = x, o[30] = x, o[31] = x;
    }
    /* (a band's rows are seldom whole blocks: the rest by vectors, eight at a time) */
    for (; r >= 8; r -= 8, o += 8)
        o[0] = x, o[1] = x, o[2] = x, o[3] = x, o[4] = x, o[5] = x, o[6] = x, o[7] = x;
    for (; r; r--)
        *o++ = x;
    return (uint16_t *)(void *)o;
}
#endif

/* Fill n uint16 at p (2-aligned) with v: the block loop above where there is one, then
 * word-wide stores, sixteen per iteration (the clear is a frame's longest loop: the loop
 * overhead is then 2 of 18 instructions). */
void fx__fill16(uint16_t *p, size_t n, uint16_t v)
{
    const uint32_t v2 = (uint32_t)v * 0x10001u;
    fx_fill_word w, *q;
    size_t m, i;
#ifdef FILL_BLOCK
    if (FX_CONFIG_FAST_PATHS && n >= FILL_BLOCK + FILL_ALIGN / 2 && !((uintptr_t)p & 1u)) {
        uint16_t *end;
        while ((uintptr_t)p % FILL_ALIGN) {
            *p++ = v;
            n--;
        }
        end = fill_blocks(p, n, v2);
        n -= (size_t)(end - p);
        p = end;
        if (!n)
            return; /* (a band's rows are often whole blocks) */
    }
#endif
    {
        /* v in every lane, each word stored apart: gcc forms v2 | v2 << 32 as a multiply by
         * 2^32 + 1 (a libgcc __aeabi_lmul call on ARMv6-M) */
        union {
            fx_fill_word w;
            uint32_t h[sizeof(fx_fill_word) / 4];
        } u;
        for (i = 0; i < sizeof u.h / sizeof u.h[0]; i++)
            u.h[i] = v2;
        w = u.w;
    }
    while (n && ((uintptr_t)p % sizeof(fx_fill_word))) {
        *p++ = v;
        n--;
    }
    q = (fx_fill_word *)(void *)p;
    m = n / (sizeof(fx_fill_word) / 2);
    for (i = 0; i + 16 <= m; i += 16) {
        fx_fill_word *o = q + i;
        o[0] = w, o[1] = w, o[2] = w, o[3] = w, o[4] = w, o[5] = w, o[6] = w, o[7] = w;
        o[8] = w, o[9] = w, o[10] = w, o[11] = w, o[12] = w, o[13] = w, o[14] = w, o[15] = w;
    }
    for (; i < m; i++)
        q[i] = w;
    p += m * (sizeof(fx_fill_word) / 2);
    n -= m * (sizeof(fx_fill_word) / 2);
    while (n--)
        *p++ = v;
}

/* RGB888: one pixel, then doubling copies of what is already there. */
void fx__fill24(uint8_t *p, size_t px, const uint8_t rgb[3])
{
    size_t done = 3, bytes = px * 3;
    p[0] = rgb[0], p[1] = rgb[1], p[2] = rgb[2];
    while (done < bytes) {
        size_t n = bytes - done < done ? bytes - done : done;
        memcpy(p + done, p, n);
        done += n;
    }
}
