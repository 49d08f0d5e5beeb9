/*
 * fx_span_565.c — the specialised RGB565 span loops: (byte order) x (flat | Gouraud) x
 * (depth off | LEQUAL | LESS) x (blend off | alpha | add), generated from fx_span_565.inc,
 * and their table. FX_CONFIG_* switches (fixel/fx_context.h) leave groups out; the table
 * holds NULL for those and fx_span_select.c falls back.
 */
#include "format/fx_pixel_pack.h"
#include "raster/fx_raster_internal.h"
#include "fx_span_table.h"

#define FX_S565_CAT(be, g, d, b) fx_s565_##be##g##d##b
#define FX_S565_NAME(be, g, d, b) FX_S565_CAT(be, g, d, b)
#define FX_T_CAT2(a, b) a##b
#define FX_T_PASTE(a, b) FX_T_CAT2(a, b)
#define FX_S565_ENTRY(be, g, d, b) \
    { FX_T_PASTE(FX_S565_NAME(be, g, d, b), _span), FX_T_PASTE(FX_S565_NAME(be, g, d, b), _trap) }

/* Little-endian, Gouraud, depth LEQUAL: always (the minimal build's loop). */
#define FX_T_BE 0
#define FX_T_GOURAUD 1
#define FX_T_DEPTH 1
#include "fx_span_565_blends.inc"
#if FX_CONFIG_SPAN_NODEPTH
#define FX_T_BE 0
#define FX_T_GOURAUD 1
#define FX_T_DEPTH 0
#include "fx_span_565_blends.inc"
#endif
#if FX_CONFIG_SPAN_LESS
#define FX_T_BE 0
#define FX_T_GOURAUD 1
#define FX_T_DEPTH 2
#include "fx_span_565_blends.inc"
#endif
#if FX_CONFIG_SPAN_FLAT
#define FX_T_BE 0
#define FX_T_GOURAUD 0
#define FX_T_DEPTH 1
#include "fx_span_565_blends.inc"
#if FX_CONFIG_SPAN_NODEPTH
#define FX_T_BE 0
#define FX_T_GOURAUD 0
#define FX_T_DEPTH 0
#include "fx_span_565_blends.inc"
#endif
#if FX_CONFIG_SPAN_LESS
#define FX_T_BE 0
#define FX_T_GOURAUD 0
#define FX_T_DEPTH 2
#include "fx_span_565_blends.inc"
#endif
#endif

#if FX_CONFIG_RGB565_BE
#define FX_T_BE 1
#define FX_T_GOURAUD 1
#define FX_T_DEPTH 1
#include "fx_span_565_blends.inc"
#if FX_CONFIG_SPAN_NODEPTH
#define FX_T_BE 1
#define FX_T_GOURAUD 1
#define FX_T_DEPTH 0
#include "fx_span_565_blends.inc"
#endif
#if FX_CONFIG_SPAN_LESS
#define FX_T_BE 1
#define FX_T_GOURAUD 1
#define FX_T_DEPTH 2
#include "fx_span_565_blends.inc"
#endif
#if FX_CONFIG_SPAN_FLAT
#define FX_T_BE 1
#define FX_T_GOURAUD 0
#define FX_T_DEPTH 1
#include "fx_span_565_blends.inc"
#if FX_CONFIG_SPAN_NODEPTH
#define FX_T_BE 1
#define FX_T_GOURAUD 0
#define FX_T_DEPTH 0
#include "fx_span_565_blends.inc"
#endif
#if FX_CONFIG_SPAN_LESS
#define FX_T_BE 1
#define FX_T_GOURAUD 0
#define FX_T_DEPTH 2
#include "fx_span_565_blends.inc"
#endif
#endif
#endif

/* Table entries: one group of three blend modes, or NULLs when compiled out. */
#if FX_CONFIG_SPAN_BLEND
#define FX_S565_GROUP(be, g, d) FX_S565_ENTRY(be, g, d, 0), FX_S565_ENTRY(be, g, d, 1), \
                                FX_S565_ENTRY(be, g, d, 2)
#else
#define FX_S565_GROUP(be, g, d) FX_S565_ENTRY(be, g, d, 0), {NULL, NULL}, {NULL, NULL}
#endif
#define FX_S565_NONE {NULL, NULL}, {NULL, NULL}, {NULL, NULL}
#if FX_CONFIG_SPAN_LESS
#define FX_S565_LESS(be, g) FX_S565_GROUP(be, g, 2)
#else
#define FX_S565_LESS(be, g) FX_S565_NONE
#endif
#if FX_CONFIG_SPAN_NODEPTH
#define FX_S565_NODEPTH(be, g) FX_S565_GROUP(be, g, 0)
#else
#define FX_S565_NODEPTH(be, g) FX_S565_NONE
#endif
#if FX_CONFIG_SPAN_FLAT
#define FX_S565_FLAT(be) FX_S565_NODEPTH(be, 0), FX_S565_GROUP(be, 0, 1), FX_S565_LESS(be, 0)
#else
#define FX_S565_FLAT(be) FX_S565_NONE, FX_S565_NONE, FX_S565_NONE
#endif
#define FX_S565_ORDER(be) FX_S565_NODEPTH(be, 1), FX_S565_GROUP(be, 1, 1), \
                          FX_S565_LESS(be, 1), FX_S565_FLAT(be)

#if FX_CONFIG_SPAN_FLAT || FX_CONFIG_SPAN_BLEND || FX_CONFIG_SPAN_NODEPTH || \
    FX_CONFIG_SPAN_LESS || FX_CONFIG_RGB565_BE
/* Index: ((be * 2 + flat) * 3 + depth kind) * 3 + blend; see fx_span_table.h. */
static const fx_span_entry fx_span565_table[FX_SPAN565_COUNT] = {
    FX_S565_ORDER(0),
#if FX_CONFIG_RGB565_BE
    FX_S565_ORDER(1),
#else
    FX_S565_NONE, FX_S565_NONE, FX_S565_NONE, FX_S565_NONE, FX_S565_NONE, FX_S565_NONE,
#endif
};

const fx_span_entry *fx_span565_get(int index)
{
    return index >= 0 && index < FX_SPAN565_COUNT && fx_span565_table[index].span
               ? &fx_span565_table[index]
               : NULL;
}
#else
/* The minimal build: one loop, no table. */
static const fx_span_entry fx_span565_only = FX_S565_ENTRY(0, 1, 1, 0);

const fx_span_entry *fx_span565_get(int index)
{
    return index == FX_SPAN565_INDEX(0, 0, 1, 0) ? &fx_span565_only : NULL;
}
#endif
