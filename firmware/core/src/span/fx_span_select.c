/*
 * fx_span_select.c — the one way of choosing a loop: the key's family, then its table.
 */
#include "span/fx_span.h"

fx_span_loop fx__span_select(uint32_t key)
{
    return (key & FX_K_TEX) ? fx__span_select_tex(key) : fx__span_select_plain(key);
}
