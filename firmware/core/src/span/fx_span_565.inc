/*
 * fx_span_565.inc — one specialised RGB565 span loop and its trapezoid walker,
 * instantiated by fx_span_565.c. Parameters (FX_T_NAME and FX_T_BLEND are undefined at
 * the end, the others by fx_span_565_blends.inc):
 *   FX_T_NAME     name prefix: defines <name>_span and <name>_trap
 *   FX_T_GOURAUD  1: interpolate r, g, b (and a); 0: one colour for the span
 *   FX_T_DEPTH    0: no depth test; 1: LEQUAL; 2: LESS (both with depth write)
 *   FX_T_BLEND    0: off, 1: alpha, 2: additive
 *   FX_T_BE       1: store big-endian (byte-swapped) pixels
 * Colour is packed straight from the Q8.16 values (see fx_raster_internal.h): the top
 * 5/6/5 bits of the rounded channels.
 */
#define FX_T_RUN FX_T_PASTE(FX_T_NAME, _run)

static inline void FX_T_RUN(uint16_t *p, uint16_t *d, int n, uint32_t z, uint32_t r,
                            uint32_t g, uint32_t b, uint32_t a, uint32_t dz, uint32_t dr,
                            uint32_t dg, uint32_t db, uint32_t da)
{
    ptrdiff_t i; /* pointer-sized: the loop's increment sets the flags it tests */
    (void)z, (void)a, (void)da, (void)d, (void)dz;
#if FX_T_GOURAUD && FX_T_BLEND == 0
    /* index from -n up to 0: one induction variable for both buffers */
    p += n;
#if FX_T_DEPTH
    d += n;
#endif
    for (i = -n; i < 0; i++) {
#if FX_T_DEPTH
        unsigned zz = z >> 16;
#if FX_T_DEPTH == 1
        if (zz <= d[i])
#else
        if (zz < d[i])
#endif
        {
            unsigned c = ((r >> 8) & 0xF800) | ((g >> 13) & 0x07E0) | (b >> 19);
            d[i] = (uint16_t)zz;
            p[i] = (uint16_t)(FX_T_BE ? fx__bswap16(c) : c);
        }
        z += dz;
#else
        unsigned c = ((r >> 8) & 0xF800) | ((g >> 13) & 0x07E0) | (b >> 19);
        p[i] = (uint16_t)(FX_T_BE ? fx__bswap16(c) : c);
#endif
        r += dr;
        g += dg;
        b += db;
    }
#else
#if !FX_T_GOURAUD && FX_T_BLEND == 0
    const unsigned c0 = ((r >> 8) & 0xF800) | ((g >> 13) & 0x07E0) | (b >> 19);
    const uint16_t c = (uint16_t)(FX_T_BE ? fx__bswap16(c0) : c0);
#endif
    (void)dr, (void)dg, (void)db;
    for (i = 0; i < n; i++) {
#if FX_T_DEPTH
        unsigned zz = z >> 16;
#if FX_T_DEPTH == 1
        if (zz <= d[i])
#else
        if (zz < d[i])
#endif
        {
            d[i] = (uint16_t)zz;
#endif
            {
#if FX_T_BLEND == 0
                p[i] = c;
#else
                unsigned sr = (r >> 16) & 255, sg = (g >> 16) & 255, sb = (b >> 16) & 255;
                unsigned dr8, dg8, db8, dst = p[i];
                fx__unpack565(FX_T_BE ? fx__bswap16(dst) : dst, &dr8, &dg8, &db8);
#if FX_T_BLEND == 1
                {
                    unsigned sa = (a >> 16) & 255;
                    dr8 = fx__blend_alpha(sr, dr8, sa);
                    dg8 = fx__blend_alpha(sg, dg8, sa);
                    db8 = fx__blend_alpha(sb, db8, sa);
                }
#else
                dr8 = fx__blend_add(sr, dr8);
                dg8 = fx__blend_add(sg, dg8);
                db8 = fx__blend_add(sb, db8);
#endif
                dst = ((dr8 & 0xF8) << 8) | ((dg8 & 0xFC) << 3) | (db8 >> 3);
                p[i] = (uint16_t)(FX_T_BE ? fx__bswap16(dst) : dst);
#endif
            }
#if FX_T_DEPTH
        }
        z += dz;
#endif
#if FX_T_GOURAUD
        r += dr;
        g += dg;
        b += db;
#if FX_T_BLEND == 1
        a += da;
#endif
#endif
    }
#endif
}

static void FX_T_PASTE(FX_T_NAME, _span)(fx_span *s)
{
    FX_T_RUN((uint16_t *)(void *)s->color, s->depth, s->n, s->z, s->r, s->g, s->b, s->a, s->dz,
             s->dr, s->dg, s->db, s->da);
}

static void FX_T_PASTE(FX_T_NAME, _trap)(fx_trap *t)
{
#define FX_TRAP_RUN(p, d, n, x, y, z, r, g, b, a) \
    FX_T_RUN((uint16_t *)(void *)(p), d, n, z, r, g, b, a, dz, dr, dg, db, da)
#define FX_TRAP_BPP 2
#define FX_TRAP_MONO 0
#define FX_TRAP_DEPTH (FX_T_DEPTH ? 1 : 0)
#include "raster/fx_trap_walk.inc"
#undef FX_TRAP_RUN
#undef FX_TRAP_BPP
#undef FX_TRAP_MONO
#undef FX_TRAP_DEPTH
}

#undef FX_T_RUN
#undef FX_T_NAME
#undef FX_T_BLEND
