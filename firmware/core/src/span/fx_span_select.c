/*
 * fx_span_select.c — choosing the span loop for a draw state, once per state change.
 * Index 0..35: the RGB565 table; FX_SPAN_GEN_BASE + n: the generic table; FX_SPAN_NONE:
 * nothing can draw this state (a build without the generic path and a non-565 format).
 */
#include "raster/fx_raster_internal.h"
#include "fx_span_table.h"

#define FX_SPAN_GEN_BASE 64
#define FX_SPAN_NONE 255

static int have565(int i)
{
    return fx_span565_get(i) != NULL;
}

static int have_generic(int i)
{
#if FX_CONFIG_GENERIC
    return fx_spangen_table[i].span != NULL;
#else
    (void)i;
    return 0;
#endif
}

uint8_t fx_span_index(const fx_context *ctx, const fx_state *st)
{
    int fmt = ctx->format;
    int depth = st->depth_test && ctx->depth;
    int blend = st->blend, flat = st->shade == FX_SHADE_FLAT;
    if (fmt == FX_FMT_RGB565_LE || fmt == FX_FMT_RGB565_BE) {
        int be = fmt == FX_FMT_RGB565_BE, dk = -1;
        if (!depth)
            dk = 0;
        else if (st->depth_write && st->depth_func == FX_DEPTH_LEQUAL)
            dk = 1;
        else if (st->depth_write && st->depth_func == FX_DEPTH_LESS)
            dk = 2;
        if (dk >= 0 && !st->dither && have565(FX_SPAN565_INDEX(be, flat, dk, blend)))
            return (uint8_t)FX_SPAN565_INDEX(be, flat, dk, blend);
        if (!have_generic(fmt * 3 + blend)) {
            /* Minimal build: the nearest loop that was kept (see fixel/fx_context.h). */
            int tries[5][3], i;
            if (dk < 0)
                dk = 1;
            tries[0][0] = flat, tries[0][1] = dk, tries[0][2] = blend;
            tries[1][0] = 0, tries[1][1] = dk, tries[1][2] = blend;
            tries[2][0] = 0, tries[2][1] = dk, tries[2][2] = 0;
            tries[3][0] = 0, tries[3][1] = dk == 2 ? 1 : dk, tries[3][2] = 0;
            /* no loop without depth: the LEQUAL loop (it needs the depth buffer) */
            tries[4][0] = 0, tries[4][1] = ctx->depth ? 1 : 0, tries[4][2] = 0;
            for (i = 0; i < 5; i++) {
                int k = FX_SPAN565_INDEX(be, tries[i][0], tries[i][1], tries[i][2]);
                if (have565(k))
                    return (uint8_t)k;
                k = FX_SPAN565_INDEX(0, tries[i][0], tries[i][1], tries[i][2]);
                if (have565(k))
                    return (uint8_t)k;
            }
            return FX_SPAN_NONE;
        }
    }
    if (have_generic(fmt * 3 + blend))
        return (uint8_t)(FX_SPAN_GEN_BASE + fmt * 3 + blend);
    return FX_SPAN_NONE;
}

int fx_span_uses_depth(const fx_context *ctx, const fx_state *st, uint8_t index)
{
    if (!ctx->depth)
        return 0;
    if (index < FX_SPAN565_COUNT)
        return (index / 3) % 3 != 0; /* the depth kind of the index */
    return st->depth_test != 0;
}

const fx_span_entry *fx_span_get(uint8_t index)
{
    if (index < FX_SPAN565_COUNT)
        return fx_span565_get(index);
#if FX_CONFIG_GENERIC
    if (index >= FX_SPAN_GEN_BASE && index < FX_SPAN_GEN_BASE + FX_SPANGEN_COUNT)
        return &fx_spangen_table[index - FX_SPAN_GEN_BASE];
#endif
    return NULL;
}
