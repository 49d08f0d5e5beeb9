/*
 * fx_span_tex.c — the textured family: its specialised loops and generic loop from
 * fx_span_list.h. Left out with FX_CONFIG_TEXTURE=0.
 */
#include "span/fx_span_body.h"
#include "span/fx_span_list.h"

#if FX_CONFIG_TEXTURE
FX__SPAN_FAMILY(tex, FX_SPAN_TEX_LIST)
#else
fx_span_loop fx__span_select_tex(uint32_t key)
{
    (void)key;
    return NULL;
}
#endif
