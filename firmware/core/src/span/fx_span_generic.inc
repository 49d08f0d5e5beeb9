/*
 * fx_span_generic.inc — the generic span loop for one (format, blend) pair, instantiated
 * by fx_span_generic.c. It serves every format, every depth function, depth write off and
 * dithering: the format and blend mode are compile-time constants here, the rest are
 * loop-invariant flags read once per span.
 *   FX_G_NAME   function name
 *   FX_G_FMT    fx_format value
 *   FX_G_BLEND  0 off, 1 alpha, 2 additive
 * It defines <name>_span and <name>_trap (the trapezoid walker fused with this loop).
 */
#if FX_G_FMT == FX__F888
#define FX_G_BPP 3
#elif FX_G_FMT == FX__F565LE || FX_G_FMT == FX__F565BE
#define FX_G_BPP 2
#else
#define FX_G_BPP 1 /* one byte, or MONO1's byte column within the page row */
#endif
#define FX_G_RUN FX_T_PASTE(FX_G_NAME, _run)

static void FX_G_RUN(const fx_context *ctx, uint8_t *p, uint16_t *d, int n, int x, int y,
                     uint32_t z, uint32_t r, uint32_t g, uint32_t b, uint32_t a,
                     uint32_t dz, uint32_t dr, uint32_t dg, uint32_t db, uint32_t da)
{
    const unsigned mask = ctx->depth_mask, dwrite = ctx->state.depth_write;
    const int dither = ctx->state.dither;
    const uint8_t *bayer = fx_bayer4[y & 3];
#if FX_G_FMT == FX__FMONO1
    const unsigned bit = 1u << ((y - ctx->band_y0) & 7);
#endif
    for (; n > 0; n--, x++) {
        unsigned sr = (r >> 16) & 255, sg = (g >> 16) & 255, sb = (b >> 16) & 255;
        unsigned t = dither ? bayer[x & 3] : 0;
        (void)t; /* formats without dithering ignore it */
        if (d) {
            unsigned zz = z >> 16, dv = *d;
            unsigned code = zz < dv ? 1u : (zz == dv ? 2u : 4u);
            if (!(code & mask))
                goto next;
            if (dwrite)
                *d = (uint16_t)zz;
        }
#if FX_G_BLEND
        {
            unsigned dr, dg, db;
#if FX_G_FMT == FX__F565LE
            fx__unpack565(*(uint16_t *)(void *)p, &dr, &dg, &db);
#elif FX_G_FMT == FX__F565BE
            fx__unpack565(fx__bswap16(*(uint16_t *)(void *)p), &dr, &dg, &db);
#elif FX_G_FMT == FX__F888
            dr = p[0];
            dg = p[1];
            db = p[2];
#elif FX_G_FMT == FX__F332
            fx__unpack332(*p, &dr, &dg, &db);
#elif FX_G_FMT == FX__FL8
            dr = dg = db = *p;
#elif FX_G_FMT == FX__FI8
            dr = ctx->palette[3 * *p];
            dg = ctx->palette[3 * *p + 1];
            db = ctx->palette[3 * *p + 2];
#else
            dr = dg = db = (*p & bit) ? 255u : 0u;
#endif
#if FX_G_BLEND == 1
            {
                unsigned sa = (a >> 16) & 255;
                sr = fx__blend_alpha(sr, dr, sa);
                sg = fx__blend_alpha(sg, dg, sa);
                sb = fx__blend_alpha(sb, db, sa);
            }
#else
            sr = fx__blend_add(sr, dr);
            sg = fx__blend_add(sg, dg);
            sb = fx__blend_add(sb, db);
#endif
        }
#endif
#if FX_G_FMT == FX__F565LE
        *(uint16_t *)(void *)p = (uint16_t)fx__pack565(sr, sg, sb, t);
#elif FX_G_FMT == FX__F565BE
        *(uint16_t *)(void *)p = fx__bswap16(fx__pack565(sr, sg, sb, t));
#elif FX_G_FMT == FX__F888
        p[0] = (uint8_t)sr;
        p[1] = (uint8_t)sg;
        p[2] = (uint8_t)sb;
#elif FX_G_FMT == FX__F332
        *p = (uint8_t)fx__pack332(sr, sg, sb, t);
#elif FX_G_FMT == FX__FL8
        *p = (uint8_t)fx__lum(sr, sg, sb);
        (void)t;
#elif FX_G_FMT == FX__FI8
        *p = ctx->palette_lut[fx__rgb444(sr, sg, sb, t)];
#else
        if (fx__mono(sr, sg, sb, dither, t))
            *p = (uint8_t)(*p | bit);
        else
            *p = (uint8_t)(*p & ~bit);
#endif
    next:
        p += FX_G_BPP;
        if (d)
            d++;
        z += dz;
        r += dr;
        g += dg;
        b += db;
        a += da;
    }
}

static void FX_T_PASTE(FX_G_NAME, _span)(fx_span *s)
{
    FX_G_RUN(s->ctx, s->color, s->depth, s->n, s->x, s->y, s->z, s->r, s->g, s->b, s->a, s->dz,
             s->dr, s->dg, s->db, s->da);
}

static void FX_T_PASTE(FX_G_NAME, _trap)(fx_trap *t)
{
    const fx_context *ctx = t->ctx;
#define FX_TRAP_RUN(p, d, n, x, y, z, r, g, b, a) \
    FX_G_RUN(ctx, p, d, n, x, y, z, r, g, b, a, dz, dr, dg, db, da)
#if FX_G_FMT == FX__FMONO1
#define FX_TRAP_BPP 1
#define FX_TRAP_MONO 1
#else
#define FX_TRAP_BPP FX_G_BPP
#define FX_TRAP_MONO 0
#endif
#define FX_TRAP_DEPTH (-1)
#include "raster/fx_trap_walk.inc"
#undef FX_TRAP_RUN
#undef FX_TRAP_BPP
#undef FX_TRAP_MONO
#undef FX_TRAP_DEPTH
}

#undef FX_G_RUN
#undef FX_G_NAME
#undef FX_G_BPP
#undef FX_G_BLEND
