/*
 * tex_load.h — fixel-rast's --texture: a PNG read with stb_image into a fixel texture.
 *
 * The PNG must be a power of two on each side, at most 1024 (fx_texture_init's rule).
 * Without alpha it becomes RGB565, with an alpha channel ARGB4444 (each channel rounded to
 * the nearest level). mips = 1 builds the full MIP chain with fx_texture_build_mips.
 */
#ifndef FIXEL_SIM_TEX_LOAD_H
#define FIXEL_SIM_TEX_LOAD_H

#include <stddef.h>

#include "fixel/fx_texture.h"

typedef struct tex_image {
    fx_texture tex;
    void *texels;  /* level 0 (malloc'ed) */
    void *mips;    /* levels 1.. (malloc'ed) or NULL */
} tex_image;

/* 0 on success; -1 with a one-line message (no newline) in err. */
int tex_load_png(const char *path, int mips, tex_image *out, char *err, size_t err_size);
void tex_image_free(tex_image *img);

#endif
