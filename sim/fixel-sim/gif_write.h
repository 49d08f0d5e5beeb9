/* gif_write.h — a small animated-GIF writer for fixel-sim's --gif: each frame quantised to
 * the fixed RGB332 palette (256 colours, no dithering, so runs stay byte-identical), LZW
 * with a clear code every 250 pixels (9-bit codes only: simple, larger files). */
#ifndef FIXEL_SIM_GIF_WRITE_H
#define FIXEL_SIM_GIF_WRITE_H

#include <stdint.h>
#include <stdio.h>

/* Starts the file: size, and the delay of each frame in 1/100 s; loops forever. */
int gif_begin(FILE *f, int width, int height);
/* One frame of RGB888 pixels, width x height. */
int gif_frame(FILE *f, int width, int height, const uint8_t *rgb, int delay_cs);
int gif_end(FILE *f);

#endif
