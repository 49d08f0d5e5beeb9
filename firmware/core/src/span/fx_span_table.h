/*
 * fx_span_table.h — the tables of span loops (not public API).
 */
#ifndef FIXEL_FX_SPAN_TABLE_H
#define FIXEL_FX_SPAN_TABLE_H

#include "raster/fx_raster_internal.h"

/* RGB565: index ((be * 2 + flat) * 3 + depth kind) * 3 + blend,
 * depth kind 0: none, 1: LEQUAL + write, 2: LESS + write. */
#define FX_SPAN565_COUNT 36
#define FX_SPAN565_INDEX(be, flat, dk, blend) ((((be) * 2 + (flat)) * 3 + (dk)) * 3 + (blend))
/* The loop at an index, or NULL when this build left it out. */
const fx_span_entry *fx_span565_get(int index);

/* fx_format values as preprocessor numbers (for #if in the templates). */
#define FX__F565LE 0
#define FX__F565BE 1
#define FX__F888 2
#define FX__F332 3
#define FX__FL8 4
#define FX__FI8 5
#define FX__FMONO1 6
typedef char fx__format_numbers_check[(FX_FMT_RGB565_LE == FX__F565LE && FX_FMT_RGB565_BE == FX__F565BE &&
    FX_FMT_RGB888 == FX__F888 && FX_FMT_RGB332 == FX__F332 && FX_FMT_L8 == FX__FL8 &&
    FX_FMT_I8 == FX__FI8 && FX_FMT_MONO1_PAGE == FX__FMONO1 && FX_FMT_COUNT == 7) ? 1 : -1];

/* Generic path: index format * 3 + blend. */
#define FX_SPANGEN_COUNT (FX_FMT_COUNT * 3)
#if FX_CONFIG_GENERIC
extern const fx_span_entry fx_spangen_table[FX_SPANGEN_COUNT];
#endif

#endif
