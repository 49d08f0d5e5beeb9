/*
 * fx_span_plain.c — the untextured family: its specialised loops and generic loop from
 * fx_span_list.h, and the pixel function of lines.
 */
#include "span/fx_span_body.h"
#include "span/fx_span_list.h"

FX__SPAN_FAMILY(plain, FX_SPAN_PLAIN_LIST)

#if FX_CONFIG_LINES
void fx__line_pixel(const fx_context *ctx, uint32_t key, uint8_t *p, uint16_t *d, int x, int y,
                    uint32_t z, uint32_t r, uint32_t g, uint32_t b, uint32_t a)
{
    if (key & FX_K_DEPTH) {
        const unsigned zz = z >> 15;
        if (!fx__depth_pass(key, zz, *d))
            return;
        fx__frag_plain(ctx, key, p, x, y, r, g, b, a, 0);
        if (key & FX_K_DWRITE)
            *d = (uint16_t)zz;
        return;
    }
    fx__frag_plain(ctx, key, p, x, y, r, g, b, a, 0);
}
#endif
