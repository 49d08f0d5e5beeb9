/*
 * fx_span_565.inc — one specialised RGB565 span loop, instantiated by fx_span_565.c.
 * Parameters (macros; FX_T_NAME and FX_T_BLEND are undefined at the end):
 *   FX_T_NAME     function name
 *   FX_T_GOURAUD  1: interpolate r, g, b (and a); 0: one colour for the span
 *   FX_T_DEPTH    0: no depth test; 1: LEQUAL; 2: LESS (both with depth write)
 *   FX_T_BLEND    0: off, 1: alpha, 2: additive
 *   FX_T_BE       1: store big-endian (byte-swapped) pixels
 */
static void FX_T_NAME(fx_span *s)
{
    uint16_t *p = (uint16_t *)(void *)s->color;
    int i, n = s->n;
#if FX_T_DEPTH
    uint16_t *d = s->depth;
    uint32_t z = s->z, dz = s->dz;
#endif
#if FX_T_GOURAUD
    uint32_t r = s->r, g = s->g, b = s->b;
    uint32_t dr = s->dr, dg = s->dg, db = s->db;
#if FX_T_BLEND == 1
    uint32_t a = s->a, da = s->da;
#endif
#else
#if FX_T_BLEND == 0
    const unsigned c = FX_T_BE ? fx__bswap16(((s->r >> 8) & 0xF800) | ((s->g >> 13) & 0x07E0) |
                                             (s->b >> 19))
                               : (((s->r >> 8) & 0xF800) | ((s->g >> 13) & 0x07E0) | (s->b >> 19));
#else
    const unsigned sr = (s->r >> 16) & 255, sg = (s->g >> 16) & 255, sb = (s->b >> 16) & 255;
#if FX_T_BLEND == 1
    const unsigned sa = (s->a >> 16) & 255;
#endif
#endif
#endif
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
#if FX_T_GOURAUD && FX_T_BLEND == 0
                unsigned c = ((r >> 8) & 0xF800) | ((g >> 13) & 0x07E0) | (b >> 19);
                p[i] = (uint16_t)(FX_T_BE ? fx__bswap16(c) : c);
#elif FX_T_BLEND == 0
                p[i] = (uint16_t)c;
#else
                unsigned dr8, dg8, db8;
#if FX_T_GOURAUD
                unsigned sr = (r >> 16) & 255, sg = (g >> 16) & 255, sb = (b >> 16) & 255;
#if FX_T_BLEND == 1
                unsigned sa = (a >> 16) & 255;
#endif
#endif
                unsigned dst = p[i];
                fx__unpack565(FX_T_BE ? fx__bswap16(dst) : dst, &dr8, &dg8, &db8);
#if FX_T_BLEND == 1
                dr8 = fx__blend_alpha(sr, dr8, sa);
                dg8 = fx__blend_alpha(sg, dg8, sa);
                db8 = fx__blend_alpha(sb, db8, sa);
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
}

#undef FX_T_NAME
#undef FX_T_BLEND
