/* tex_load.c — see tex_load.h. */
#include "tex_load.h"

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <stb_image.h>

static int pow2(int n) { return n > 0 && (n & (n - 1)) == 0; }

/* 8-bit channel to n bits, rounded to the nearest level. */
static unsigned to_bits(unsigned c, unsigned bits) {
    unsigned max = (1u << bits) - 1;
    return (c * max + 127) / 255;
}

int tex_load_png(const char *path, int mips, tex_image *out, char *err, size_t err_size) {
    memset(out, 0, sizeof *out);
    int w = 0, h = 0, n = 0;
    if (!stbi_info(path, &w, &h, &n)) {
        snprintf(err, err_size, "%s: cannot read the texture: %s", path, stbi_failure_reason());
        return -1;
    }
    if (!pow2(w) || !pow2(h) || w > 1024 || h > 1024) {
        snprintf(err, err_size, "%s: texture is %dx%d; each side must be a power of two, at most 1024", path, w,
                 h);
        return -1;
    }
    int alpha = n == 2 || n == 4;
    unsigned char *px = stbi_load(path, &w, &h, &n, 4);
    if (!px) {
        snprintf(err, err_size, "%s: cannot read the texture: %s", path, stbi_failure_reason());
        return -1;
    }
    uint16_t *t = malloc((size_t)w * h * sizeof *t);
    if (!t) {
        stbi_image_free(px);
        snprintf(err, err_size, "out of memory");
        return -1;
    }
    for (size_t i = 0; i < (size_t)w * h; ++i) {
        const unsigned char *p = px + 4 * i;
        t[i] = alpha ? (uint16_t)(to_bits(p[3], 4) << 12 | to_bits(p[0], 4) << 8 | to_bits(p[1], 4) << 4 |
                                  to_bits(p[2], 4))
                     : (uint16_t)(to_bits(p[0], 5) << 11 | to_bits(p[1], 6) << 5 | to_bits(p[2], 5));
    }
    stbi_image_free(px);
    out->texels = t;
    fx_tex_format fmt = alpha ? FX_TEX_ARGB4444 : FX_TEX_RGB565;
    int rc = fx_texture_init(&out->tex, fmt, w, h, t, NULL);
    if (rc == FX_OK && mips) {
        size_t bytes = fx_texture_mip_bytes(fmt, w, h);
        out->mips = malloc(bytes ? bytes : 1);
        rc = out->mips ? fx_texture_build_mips(&out->tex, out->mips, bytes) : FX_ERR_ARG;
    }
    if (rc != FX_OK) {
        snprintf(err, err_size, "%s: the renderer refused the texture (status %d)", path, rc);
        tex_image_free(out);
        return -1;
    }
    return 0;
}

void tex_image_free(tex_image *img) {
    free(img->texels);
    free(img->mips);
    img->texels = img->mips = NULL;
}
