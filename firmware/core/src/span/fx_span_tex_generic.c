/*
 * fx_span_tex_generic.c — the generic textured loop: every texture format, filter
 * (trilinear included), texenv, alpha test, depth function, blend mode and target format
 * (MONO1 excepted). It calls the reference sampler per pixel (a direct call, no pointer),
 * so it is the definition the specialised loops (fx_span_tex.c) must equal.
 */
#include "format/fx_pixel_pack.h"
#include "raster/fx_raster_internal.h"
#include "texture/fx_texture_internal.h"

#if FX_CONFIG_TEXTURE

static void read_dst(const fx_context *ctx, const uint8_t *p, unsigned d[3])
{
    switch (ctx->format) {
    case FX_FMT_RGB565_LE:
        fx__unpack565(*(const uint16_t *)(const void *)p, &d[0], &d[1], &d[2]);
        return;
    case FX_FMT_RGB565_BE:
        fx__unpack565(fx__bswap16(*(const uint16_t *)(const void *)p), &d[0], &d[1], &d[2]);
        return;
    case FX_FMT_RGB888:
        d[0] = p[0], d[1] = p[1], d[2] = p[2];
        return;
    case FX_FMT_RGB332:
        fx__unpack332(*p, &d[0], &d[1], &d[2]);
        return;
    case FX_FMT_I8:
        d[0] = ctx->palette[3 * *p], d[1] = ctx->palette[3 * *p + 1], d[2] = ctx->palette[3 * *p + 2];
        return;
    default: /* L8 */
        d[0] = d[1] = d[2] = *p;
        return;
    }
}

static void store(const fx_context *ctx, uint8_t *p, uint32_t v)
{
    switch (ctx->bytes_pp) {
    case 2:
        *(uint16_t *)(void *)p = (uint16_t)v;
        return;
    case 3:
        p[0] = (uint8_t)v, p[1] = (uint8_t)(v >> 8), p[2] = (uint8_t)(v >> 16);
        return;
    default:
        *p = (uint8_t)v;
        return;
    }
}

/* The texel (x, y) index for the palette-shaded path: nearest on the run's level. */
static unsigned index_at(const fx_texture *tex, const fx_sampler *sm, uint32_t u, uint32_t v,
                         int l)
{
    int lw = fx__tex_lw(tex, l), lh = fx__tex_lh(tex, l);
    int x = fx__tex_wrap(sm->wrap_u, (int32_t)u >> (16 + l), lw);
    int y = fx__tex_wrap(sm->wrap_v, (int32_t)v >> (16 + l), lh);
    return fx__tex_index(tex, l, x, y);
}

void fx__tex_run_generic(const fx_tex_run *s)
{
    const fx_context *ctx = s->ctx;
    const fx_state *st = &ctx->state;
    const fx_texture *tex = ctx->tex;
    const fx_sampler *sm = ctx->sampler;
    const int indexed = ctx->format == FX_FMT_I8 && ctx->colormap &&
                        (tex->format == FX_TEX_I8 || tex->format == FX_TEX_I4);
    const int bpp = ctx->bytes_pp, env = st->texenv, blend = st->blend;
    uint8_t *p = s->color;
    uint16_t *d = s->depth;
    uint32_t u = s->u, v = s->v, z = s->z, r = s->r, g = s->g, b = s->b, a = s->a;
    int i;
    for (i = 0; i < s->n; i++, p += bpp) {
        unsigned zz = z >> 16;
        if (d) {
            unsigned dv = d[i];
            unsigned code = zz < dv ? 1u : (zz == dv ? 2u : 4u);
            if (!(code & ctx->depth_mask))
                goto next;
        }
        if (indexed) {
            unsigned idx = index_at(tex, sm, u, v, s->level);
            unsigned o = idx;
            if (st->alpha_test && tex->palette_alpha && tex->palette_alpha[idx] < st->alpha_ref)
                goto next;
            if (env == FX_TEXENV_MODULATE) {
                unsigned lum = fx__lum((r >> 16) & 255, (g >> 16) & 255, (b >> 16) & 255);
                o = ctx->colormap[fx__tex_cmap_row(lum, (unsigned)ctx->colormap_rows) * 256 + idx];
            }
            if (blend == FX_BLEND_ALPHA && ctx->blend_table)
                o = ctx->blend_table[o * 256 + *p];
            *p = (uint8_t)o;
        } else {
            uint8_t t[4];
            unsigned c[4], k;
            unsigned vc[4];
            vc[0] = (r >> 16) & 255, vc[1] = (g >> 16) & 255, vc[2] = (b >> 16) & 255,
            vc[3] = (a >> 16) & 255;
            fx_texture_sample_texel(tex, sm, u, v, s->lod, t);
            switch (env) {
            case FX_TEXENV_REPLACE:
                for (k = 0; k < 4; k++)
                    c[k] = t[k];
                break;
            case FX_TEXENV_DECAL:
                for (k = 0; k < 3; k++)
                    c[k] = fx__div255(t[k] * t[3] + vc[k] * (255u - t[3]));
                c[3] = vc[3];
                break;
            default:
                for (k = 0; k < 4; k++)
                    c[k] = fx__div255(t[k] * vc[k]);
                break;
            }
            if (st->alpha_test && c[3] < st->alpha_ref)
                goto next;
            if (blend) {
                unsigned dc[3];
                read_dst(ctx, p, dc);
                for (k = 0; k < 3; k++)
                    c[k] = blend == FX_BLEND_ALPHA ? fx__blend_alpha(c[k], dc[k], c[3])
                                                   : fx__blend_add(c[k], dc[k]);
            }
            store(ctx, p, fx_pack_pixel(ctx, s->x + i, s->y, c[0], c[1], c[2], st->dither));
        }
        if (d && st->depth_write)
            d[i] = (uint16_t)zz;
    next:
        z += s->dz;
        r += s->dr;
        g += s->dg;
        b += s->db;
        a += s->da;
        u += s->du;
        v += s->dv;
    }
}

#endif
