/*
 * fx_span_tex.inc — one specialised textured loop, instantiated by fx_span_tex.c.
 * Parameters (all undefined at the end):
 *   FX_X_NAME   function name (an fx_tex_run_fn)
 *   FX_X_TGT    0: RGB565 LE target, 1: RGB565 BE, 2: I8 target with an I8 texture shaded
 *               through the colour map (palette-aware shading)
 *   FX_X_FILT   0: nearest, 1: bilinear (RGB565 texture, on the run's level)
 *   FX_X_DEPTH  0: no depth test, 1: LEQUAL with depth write
 *   FX_X_BLEND  0: off, 1: alpha (RGB565: texture x vertex alpha; I8: the blend table)
 *   FX_X_ENV    0: MODULATE, 1: REPLACE
 * The results are those of fx__tex_run_generic (the tests compare them bit for bit): the
 * same wrap, texel decoding, bilinear weights, modulation and blend rounding, inlined.
 * Wrap: REPEAT on both axes (the common case) is a mask; otherwise per axis clamp bounds
 * (wide open for repeat / mirror), the mirror flip (~i when bit n of i is set, mirror
 * only), then the mask. Which of the two is a loop-invariant test, not a switch.
 */
#define FX_X_WRAP1(i, n, lo, hi, mir) \
    ((((i) < (lo) ? (lo) : (i) > (hi) ? (hi) : (i)) ^ (-(((i) >> (n)) & 1) & (mir))) & ((1 << (n)) - 1))
#define FX_X_WRAP(i, n, lo, hi, mir) (plain ? (i) & ((1 << (n)) - 1) : FX_X_WRAP1(i, n, lo, hi, mir))

static void FX_X_NAME(const fx_tex_run *s)
{
    const fx_context *ctx = s->ctx;
    const fx_texture *tex = ctx->tex;
    const fx_sampler *sm = ctx->sampler;
    const int l = s->level;
    const int lw = fx__tex_lw(tex, l), lh = fx__tex_lh(tex, l);
    const int32_t big = (int32_t)1 << 30;
    const int32_t ulo = sm->wrap_u == FX_WRAP_CLAMP ? 0 : -big;
    const int32_t uhi = sm->wrap_u == FX_WRAP_CLAMP ? (1 << lw) - 1 : big;
    const int32_t vlo = sm->wrap_v == FX_WRAP_CLAMP ? 0 : -big;
    const int32_t vhi = sm->wrap_v == FX_WRAP_CLAMP ? (1 << lh) - 1 : big;
    const int32_t umir = sm->wrap_u == FX_WRAP_MIRROR ? -1 : 0;
    const int32_t vmir = sm->wrap_v == FX_WRAP_MIRROR ? -1 : 0;
    const uint8_t *tx = (const uint8_t *)tex->level[l];
    const int plain = sm->wrap_u == FX_WRAP_REPEAT && sm->wrap_v == FX_WRAP_REPEAT;
    const int n = s->n;
    const uint32_t sdz = s->dz, sdr = s->dr, sdg = s->dg, sdb = s->db, sda = s->da;
    uint32_t u = s->u, v = s->v, z = s->z, r = s->r, g = s->g, b = s->b, a = s->a;
    const uint32_t du = s->du, dv = s->dv;
    int i;
#if FX_X_TGT == 2
    uint8_t *p = s->color;
    const uint8_t *cmap = ctx->colormap;
    const unsigned rows = (unsigned)ctx->colormap_rows;
    const uint8_t *btab = ctx->blend_table;
    (void)cmap, (void)rows, (void)btab;
#else
    uint16_t *p = (uint16_t *)(void *)s->color;
#endif
#if FX_X_DEPTH
    uint16_t *d = s->depth;
#endif
    (void)a, (void)z, (void)r, (void)g, (void)b, (void)sdz, (void)sdr, (void)sdg, (void)sdb, (void)sda;
    for (i = 0; i < n; i++) {
#if FX_X_DEPTH
        const unsigned zz = z >> 16;
        if (zz <= d[i])
#endif
        {
#if FX_X_TGT == 2
            int32_t iu = (int32_t)u >> (16 + l), iv = (int32_t)v >> (16 + l);
            int x = FX_X_WRAP(iu, lw, ulo, uhi, umir), y = FX_X_WRAP(iv, lh, vlo, vhi, vmir);
            unsigned o = tx[((size_t)y << lw) + (size_t)x];
#if FX_X_ENV == 0
            o = cmap[fx__tex_cmap_row(fx__lum((r >> 16) & 255, (g >> 16) & 255, (b >> 16) & 255),
                                      rows) * 256 + o];
#endif
#if FX_X_BLEND
            o = btab[o * 256 + p[i]];
#endif
            p[i] = (uint8_t)o;
#else
            unsigned cr, cg, cb;
#if FX_X_FILT == 0
            int32_t iu = (int32_t)u >> (16 + l), iv = (int32_t)v >> (16 + l);
            int x = FX_X_WRAP(iu, lw, ulo, uhi, umir), y = FX_X_WRAP(iv, lh, vlo, vhi, vmir);
            unsigned t = fx__tex_u16(tx + 2 * (((size_t)y << lw) + (size_t)x));
            cr = fx__tex_rep5(t >> 11);
            cg = (((t >> 5) & 63) << 2) | ((t >> 9) & 3);
            cb = fx__tex_rep5(t & 31);
#else
            int32_t su = (int32_t)(((uint32_t)((int32_t)u >> l)) - 0x8000u);
            int32_t sv = (int32_t)(((uint32_t)((int32_t)v >> l)) - 0x8000u);
            unsigned fx = ((uint32_t)su >> 8) & 255, fy = ((uint32_t)sv >> 8) & 255;
            int32_t iu = su >> 16, iv = sv >> 16, iu1 = iu + 1, iv1 = iv + 1;
            int x0 = FX_X_WRAP(iu, lw, ulo, uhi, umir), x1 = FX_X_WRAP(iu1, lw, ulo, uhi, umir);
            size_t r0 = (size_t)FX_X_WRAP(iv, lh, vlo, vhi, vmir) << lw;
            size_t r1 = (size_t)FX_X_WRAP(iv1, lh, vlo, vhi, vmir) << lw;
            unsigned t00 = fx__tex_u16(tx + 2 * (r0 + (size_t)x0));
            unsigned t10 = fx__tex_u16(tx + 2 * (r0 + (size_t)x1));
            unsigned t01 = fx__tex_u16(tx + 2 * (r1 + (size_t)x0));
            unsigned t11 = fx__tex_u16(tx + 2 * (r1 + (size_t)x1));
            cr = fx__tex_bilerp(fx__tex_rep5(t00 >> 11), fx__tex_rep5(t10 >> 11),
                                fx__tex_rep5(t01 >> 11), fx__tex_rep5(t11 >> 11), fx, fy);
#define FX_X_G6(t) ((((t) >> 5) & 63) << 2 | (((t) >> 9) & 3))
            cg = fx__tex_bilerp(FX_X_G6(t00), FX_X_G6(t10), FX_X_G6(t01), FX_X_G6(t11), fx, fy);
#undef FX_X_G6
            cb = fx__tex_bilerp(fx__tex_rep5(t00 & 31), fx__tex_rep5(t10 & 31),
                                fx__tex_rep5(t01 & 31), fx__tex_rep5(t11 & 31), fx, fy);
#endif
#if FX_X_ENV == 0
            cr = fx__div255(cr * ((r >> 16) & 255));
            cg = fx__div255(cg * ((g >> 16) & 255));
            cb = fx__div255(cb * ((b >> 16) & 255));
#endif
#if FX_X_BLEND
            {
                /* texture alpha 255 x vertex alpha = the vertex alpha */
                unsigned sa = (a >> 16) & 255, dr_, dg_, db_;
#if FX_X_TGT == 1
                fx__unpack565(fx__bswap16(p[i]), &dr_, &dg_, &db_);
#else
                fx__unpack565(p[i], &dr_, &dg_, &db_);
#endif
                cr = fx__blend_alpha(cr, dr_, sa);
                cg = fx__blend_alpha(cg, dg_, sa);
                cb = fx__blend_alpha(cb, db_, sa);
            }
#endif
            {
                unsigned c = ((cr >> 3) << 11) | ((cg >> 2) << 5) | (cb >> 3);
#if FX_X_TGT == 1
                p[i] = fx__bswap16(c);
#else
                p[i] = (uint16_t)c;
#endif
            }
#endif
#if FX_X_DEPTH
            d[i] = (uint16_t)zz;
#endif
        }
        u += du;
        v += dv;
#if FX_X_DEPTH
        z += sdz;
#endif
#if (FX_X_ENV == 0) || (FX_X_TGT == 2)
        r += sdr;
        g += sdg;
        b += sdb;
#endif
#if FX_X_BLEND && FX_X_TGT != 2
        a += sda;
#endif
    }
}

#undef FX_X_WRAP
#undef FX_X_WRAP1
#undef FX_X_NAME
#undef FX_X_TGT
#undef FX_X_FILT
#undef FX_X_DEPTH
#undef FX_X_BLEND
#undef FX_X_ENV
