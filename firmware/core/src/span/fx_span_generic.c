/*
 * fx_span_generic.c — the generic span loops, one per (format, blend), and their table.
 * Left out entirely (NULL table) with FX_CONFIG_GENERIC=0.
 */
#include "format/fx_pixel_pack.h"
#include "raster/fx_raster_internal.h"
#include "fx_span_table.h"

#if FX_CONFIG_GENERIC

#define FX_SG_CAT(f, b) fx_sg_##f##_##b
#define FX_SG_NAME(f, b) FX_SG_CAT(f, b)
#define FX_T_CAT2(a, b) a##b
#define FX_T_PASTE(a, b) FX_T_CAT2(a, b)
#define FX_SG_ENTRY(f, b) \
    { FX_T_PASTE(FX_SG_NAME(f, b), _span), FX_T_PASTE(FX_SG_NAME(f, b), _trap) }

/* The format numbers of fx_format, as literals for token pasting. */
#define FX_G_FMT 0
#include "fx_span_generic_blends.inc"
#define FX_G_FMT 1
#include "fx_span_generic_blends.inc"
#define FX_G_FMT 2
#include "fx_span_generic_blends.inc"
#define FX_G_FMT 3
#include "fx_span_generic_blends.inc"
#define FX_G_FMT 4
#include "fx_span_generic_blends.inc"
#define FX_G_FMT 5
#include "fx_span_generic_blends.inc"
#define FX_G_FMT 6
#include "fx_span_generic_blends.inc"

#define FX_SG_ROW(f) FX_SG_ENTRY(f, 0), FX_SG_ENTRY(f, 1), FX_SG_ENTRY(f, 2)
const fx_span_entry fx_spangen_table[FX_SPANGEN_COUNT] = {
    FX_SG_ROW(0), FX_SG_ROW(1), FX_SG_ROW(2), FX_SG_ROW(3),
    FX_SG_ROW(4), FX_SG_ROW(5), FX_SG_ROW(6),
};

#else

typedef int fx_span_generic_left_out; /* FX_CONFIG_GENERIC=0: an empty unit is not C99 */

#endif
