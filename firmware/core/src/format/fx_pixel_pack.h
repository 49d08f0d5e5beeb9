/*
 * fx_pixel_pack.h — packing and unpacking one pixel per target format (inline helpers
 * shared by the span loops, the clear and the tests' expectations; not public API).
 *
 * Quantisation drops low bits (truncation). With ordered dithering a Bayer threshold
 * t (0..15) adds t/16 of one output step before the truncation, so a flat colour between
 * two output levels becomes the 4x4 pattern with the right average.
 */
#ifndef FIXEL_FX_PIXEL_PACK_H
#define FIXEL_FX_PIXEL_PACK_H

#include <stddef.h>
#include <stdint.h>

#include "fixel/fx_context.h"

/* Channel c (0..255) reduced by k bits, dithered with threshold t (0 = no dither). */
static inline unsigned fx__quant(unsigned c, unsigned k, unsigned t)
{
    unsigned v = c + ((t << k) >> 4);
    return (v > 255 ? 255 : v) >> k;
}

static inline unsigned fx__lum(unsigned r, unsigned g, unsigned b)
{
    return (77 * r + 150 * g + 29 * b + 128) >> 8; /* Rec. 601, weights sum to 256 */
}

static inline unsigned fx__pack565(unsigned r, unsigned g, unsigned b, unsigned t)
{
    return (fx__quant(r, 3, t) << 11) | (fx__quant(g, 2, t) << 5) | fx__quant(b, 3, t);
}

/* The RGB565 word of three Q8.23 channels below 2^31 from their top bits, g and b given
 * doubled (modulo 2^32: then their 6 and 5 bits are the word's top), r as it is:
 * (r >> 26) << 11 | (g >> 25) << 5 | b >> 26. On x86-64 two double-precision shifts
 * (shld) instead of eight instructions; elsewhere (or with FX_NO_ASM) in C. */
static inline unsigned fx__pack565_top(uint32_t r, uint32_t g2, uint32_t b2)
{
#if FX_HAVE_X86_ASM
    uint32_t c = r >> 26;
    __asm__("shldl $6, %1, %0\n\tshldl $5, %2, %0" : "+r"(c) : "r"(g2), "r"(b2) : "cc");
    return c;
#else
    return ((r >> 26) << 11) | ((g2 >> 26) << 5) | (b2 >> 27);
#endif
}

static inline unsigned fx__pack332(unsigned r, unsigned g, unsigned b, unsigned t)
{
    return (fx__quant(r, 5, t) << 5) | (fx__quant(g, 5, t) << 2) | fx__quant(b, 6, t);
}

static inline unsigned fx__rgb444(unsigned r, unsigned g, unsigned b, unsigned t)
{
    return (fx__quant(r, 4, t) << 8) | (fx__quant(g, 4, t) << 4) | fx__quant(b, 4, t);
}

/* MONO1: lit when the luminance reaches 50 % (no dither) or the Bayer threshold. */
static inline unsigned fx__mono(unsigned r, unsigned g, unsigned b, int dither, unsigned t)
{
    unsigned l = fx__lum(r, g, b);
    return dither ? (l >= t * 16 + 8) : (l >= 128);
}

static inline uint16_t fx__bswap16(unsigned v)
{
    return (uint16_t)(((v >> 8) & 0xFF) | ((v & 0xFF) << 8));
}

/* Unpacking expands by bit replication, so 0 -> 0 and the maximum -> 255. */
static inline void fx__unpack565(unsigned p, unsigned *r, unsigned *g, unsigned *b)
{
    unsigned r5 = (p >> 11) & 31, g6 = (p >> 5) & 63, b5 = p & 31;
    *r = (r5 << 3) | (r5 >> 2);
    *g = (g6 << 2) | (g6 >> 4);
    *b = (b5 << 3) | (b5 >> 2);
}

static inline void fx__unpack332(unsigned p, unsigned *r, unsigned *g, unsigned *b)
{
    unsigned r3 = (p >> 5) & 7, g3 = (p >> 2) & 7, b2 = p & 3;
    *r = (r3 << 5) | (r3 << 2) | (r3 >> 1);
    *g = (g3 << 5) | (g3 << 2) | (g3 >> 1);
    *b = b2 * 85;
}

/* round(x / 255) for 0 <= x <= 65535, exact. */
static inline unsigned fx__div255(unsigned x)
{
    x += 128;
    return (x + (x >> 8)) >> 8;
}

/* Linear alpha blend, a = 255 gives s, a = 0 gives d. */
static inline unsigned fx__blend_alpha(unsigned s, unsigned d, unsigned a)
{
    return fx__div255(s * a + d * (255 - a));
}

static inline unsigned fx__blend_add(unsigned s, unsigned d)
{
    unsigned v = s + d;
    return v > 255 ? 255 : v;
}

/* The ordered-dither thresholds, 4x4 Bayer, values 0..15, indexed [y & 3][x & 3]. */
extern const uint8_t fx__bayer4[4][4];

/* Bytes per pixel of a format; 0 for MONO1 (bits). */
int fx__format_bytes_pp(int format);
/* The packed value of one pixel, as it is stored: 16-bit formats as the uint16 in memory
 * order (BE already swapped), RGB888 as 0xBBGGRR (bytes R, G, B), MONO1 as 0 or 1. */
uint32_t fx__pack_pixel(const fx_context *ctx, int x, int y, unsigned r, unsigned g,
                        unsigned b, int dither);
/* n uint16 at p (2-aligned) set to v; px RGB888 pixels at p set to rgb. */
void fx__fill16(uint16_t *p, size_t n, uint16_t v);
void fx__fill24(uint8_t *p, size_t px, const uint8_t rgb[3]);

#endif
