/*
 * fx_span_list.h — the specialised span loops, one list per family (not public API). Each
 * entry is X(name, key): the list makes both the loops (the template of fx_span_body.h
 * compiled with that constant key) and the family's table that fx__span_select searches.
 * A state whose key is not listed is drawn by the family's generic loop, with the same
 * pixels. The entries are the states of the bench scenes (shared/BENCH-SCENE.md), in both
 * RGB565 byte orders (SPI panels take big-endian pixels).
 */
#ifndef FIXEL_FX_SPAN_LIST_H
#define FIXEL_FX_SPAN_LIST_H

#include "fixel/fx_config.h"
#include "span/fx_span.h"

#if FX_CONFIG_RGB565_BE
#define FX__IF_BE(x) x
#else
#define FX__IF_BE(x)
#endif

/* depth test LEQUAL with writes: the anchor scene's depth state */
#define FX_K_LEQUAL_WRITE (FX_K_DEPTH | FX_K_DFUNC(FX_DEPTH_LEQUAL) | FX_K_DWRITE)
/* the anchor scene's texture: RGB565 texels, nearest (mag and min), repeat on both axes,
 * modulate */
#define FX_K_TEX_565_NEAREST \
    (FX_K_TEX | FX_K_TFMT(FX_TEX_RGB565) | FX_K_MIN(FX_MIN_NEAREST) | FX_K_ENV(FX_TEXENV_MODULATE) | FX_K_REPEAT)

#if FX_CONFIG_SPECIALISED
/* Untextured: Gouraud (flat is Gouraud with zero gradients), depth LEQUAL + write. */
#define FX_SPAN_PLAIN_LIST(X) \
    X(fx__span_565le_gouraud, FX_FMT_RGB565_LE | FX_K_LEQUAL_WRITE) \
    FX__IF_BE(X(fx__span_565be_gouraud, FX_FMT_RGB565_BE | FX_K_LEQUAL_WRITE))
/* Textured: the anchor texture x vertex colour, u, v perspective-correct or affine. */
#define FX_SPAN_TEX_LIST(X) \
    X(fx__span_565le_tex_persp, FX_FMT_RGB565_LE | FX_K_LEQUAL_WRITE | FX_K_TEX_565_NEAREST | FX_K_PUV) \
    X(fx__span_565le_tex_affine, FX_FMT_RGB565_LE | FX_K_LEQUAL_WRITE | FX_K_TEX_565_NEAREST) \
    FX__IF_BE(X(fx__span_565be_tex_persp, FX_FMT_RGB565_BE | FX_K_LEQUAL_WRITE | FX_K_TEX_565_NEAREST | FX_K_PUV))
#else
#define FX_SPAN_PLAIN_LIST(X)
#define FX_SPAN_TEX_LIST(X)
#endif

/* The instantiations of a family: its loops, its generic loop and its table, and its
 * select function fx__span_select_<family>. */
typedef struct fx_span_entry {
    uint32_t key;
    fx_span_loop loop;
} fx_span_entry;

#define FX__SPAN_DEFINE(name, key) \
    static void name(fx_span *s) { fx__walk(s, (key), FX__WALK_AHEAD(key)); }
#define FX__SPAN_ENTRY(name, key) {(key), name},

/* The generic loops take the key at run time, but for the bits their family fixes: the
 * untextured loop's key has no texture bits, the textured one's has FX_K_TEX (so neither
 * carries the other's code). */
#define FX__FAMILY_KEY_plain(k) ((k) & ~(uint32_t)(FX_K_TEX | FX_K_REPEAT | FX_K_PUV | FX_K_INDEXED | FX_K_REF | FX_K_ATEST | \
                                                   (7u << FX_K_TFMT_SHIFT) | (7u << FX_K_FILTER_SHIFT) | (3u << FX_K_ENV_SHIFT) | \
                                                   FX_K_MAG | FX_K_BAD_SAMPLER))
#define FX__FAMILY_KEY_tex(k) ((k) | FX_K_TEX)
#if FX_CONFIG_GENERIC
#define FX__SPAN_GENERIC(family) \
    static void fx__span_generic_##family(fx_span *s) { fx__walk(s, FX__FAMILY_KEY_##family(s->key), 0); }
#define FX__SPAN_GENERIC_LOOP(family) fx__span_generic_##family
#else
#define FX__SPAN_GENERIC(family)
#define FX__SPAN_GENERIC_LOOP(family) NULL
#endif

#define FX__SPAN_FAMILY(family, LIST) \
    LIST(FX__SPAN_DEFINE) \
    FX__SPAN_GENERIC(family) \
    static const fx_span_entry fx__span_table_##family[] = { \
        LIST(FX__SPAN_ENTRY){0xFFFFFFFFu, NULL} /* end */ \
    }; \
    fx_span_loop fx__span_select_##family(uint32_t key) \
    { \
        const fx_span_entry *e; \
        if (key & FX_K_BAD_SAMPLER) \
            return NULL; \
        for (e = fx__span_table_##family; e->loop; e++) \
            if (e->key == key) \
                return e->loop; \
        return FX__SPAN_GENERIC_LOOP(family); \
    }

#endif
