/*
 * fx_png.h — the smallest PNG reader/writer the host programs need (not firmware).
 *
 * 8-bit RGB files go through stb_image_write / stb_image (libstb-dev, link -lstb);
 * 16-bit grey files (depth buffers) are written here on stb's zlib compressor, because
 * stb_image_write has no 16-bit mode. Rows are top to bottom, samples tightly packed.
 *
 *   fx_png_write_rgb8("out.png", w, h, rgb);     // rgb: w * h * 3 bytes
 *   fx_png_write_grey16("depth.png", w, h, d);   // d: w * h uint16 (host order)
 *   uint8_t *img = fx_png_read_rgb8("in.png", &w, &h);   // free() it; NULL on error
 *
 * Writers return 0 on success, -1 on failure (bad size, cannot write the file).
 */
#ifndef FIXEL_SIM_FX_PNG_H
#define FIXEL_SIM_FX_PNG_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

int fx_png_write_rgb8(const char *path, int width, int height, const uint8_t *rgb);
int fx_png_write_grey16(const char *path, int width, int height, const uint16_t *grey);
/* Any PNG, converted to 8-bit RGB (w * h * 3 bytes, malloc'ed). */
uint8_t *fx_png_read_rgb8(const char *path, int *width, int *height);
/* Any PNG, converted to 16-bit grey (w * h uint16, malloc'ed). */
uint16_t *fx_png_read_grey16(const char *path, int *width, int *height);

#ifdef __cplusplus
}
#endif

#endif
