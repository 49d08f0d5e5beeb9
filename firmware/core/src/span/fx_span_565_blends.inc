/*
 * fx_span_565_blends.inc — the three blend variants of one (byte order, shading, depth)
 * combination. The includer defines FX_T_BE, FX_T_GOURAUD, FX_T_DEPTH; the names are
 * fx_s565_<be><gouraud><depth><blend>, as fx_span_565.c's table expects.
 */
#define FX_T_BLEND 0
#define FX_T_NAME FX_S565_NAME(FX_T_BE, FX_T_GOURAUD, FX_T_DEPTH, 0)
#include "fx_span_565.inc"
#if FX_CONFIG_SPAN_BLEND
#define FX_T_BLEND 1
#define FX_T_NAME FX_S565_NAME(FX_T_BE, FX_T_GOURAUD, FX_T_DEPTH, 1)
#include "fx_span_565.inc"
#define FX_T_BLEND 2
#define FX_T_NAME FX_S565_NAME(FX_T_BE, FX_T_GOURAUD, FX_T_DEPTH, 2)
#include "fx_span_565.inc"
#endif
#undef FX_T_BE
#undef FX_T_GOURAUD
#undef FX_T_DEPTH
