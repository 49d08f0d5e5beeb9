/* fx_span_generic_blends.inc — the three blend variants of format FX_G_FMT. */
#define FX_G_BLEND 0
#define FX_G_NAME FX_SG_NAME(FX_G_FMT, 0)
#include "fx_span_generic.inc"
#define FX_G_BLEND 1
#define FX_G_NAME FX_SG_NAME(FX_G_FMT, 1)
#include "fx_span_generic.inc"
#define FX_G_BLEND 2
#define FX_G_NAME FX_SG_NAME(FX_G_FMT, 2)
#include "fx_span_generic.inc"
#undef FX_G_FMT
