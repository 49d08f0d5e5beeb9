/* fx_png.c — see fx_png.h. */
#include "fx_png.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <stb_image.h>
#include <stb_image_write.h>

/* In libstb's stb_image_write, not declared by its header outside the implementation. */
unsigned char *stbi_zlib_compress(unsigned char *data, int data_len, int *out_len, int quality);

int fx_png_write_rgb8(const char *path, int width, int height, const uint8_t *rgb) {
    if (width <= 0 || height <= 0 || !rgb) return -1;
    return stbi_write_png(path, width, height, 3, rgb, width * 3) ? 0 : -1;
}

static uint32_t crc32_update(uint32_t crc, const uint8_t *p, size_t n) {
    crc = ~crc;
    while (n--) {
        crc ^= *p++;
        for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
    }
    return ~crc;
}

static void put_be32(uint8_t *p, uint32_t v) {
    p[0] = (uint8_t)(v >> 24);
    p[1] = (uint8_t)(v >> 16);
    p[2] = (uint8_t)(v >> 8);
    p[3] = (uint8_t)v;
}

/* One chunk: length, type, data, CRC over type + data. */
static int write_chunk(FILE *f, const char type[4], const uint8_t *data, uint32_t len) {
    uint8_t head[8], tail[4];
    put_be32(head, len);
    memcpy(head + 4, type, 4);
    uint32_t crc = crc32_update(0, head + 4, 4);
    crc = crc32_update(crc, data, len);
    put_be32(tail, crc);
    return fwrite(head, 1, 8, f) == 8 && (len == 0 || fwrite(data, 1, len, f) == len) &&
           fwrite(tail, 1, 4, f) == 4;
}

int fx_png_write_grey16(const char *path, int width, int height, const uint16_t *grey) {
    if (width <= 0 || height <= 0 || !grey || width > (1 << 24) / 2 || height > (1 << 24)) return -1;
    size_t row = (size_t)width * 2 + 1, raw_len = row * (size_t)height;
    if (raw_len > 0x7fffffff) return -1;
    uint8_t *raw = malloc(raw_len);
    if (!raw) return -1;
    for (int y = 0; y < height; ++y) {
        uint8_t *r = raw + row * (size_t)y;
        r[0] = 0; /* filter: none */
        for (int x = 0; x < width; ++x) {
            uint16_t v = grey[(size_t)y * width + x];
            r[1 + 2 * x] = (uint8_t)(v >> 8); /* PNG samples are big-endian */
            r[2 + 2 * x] = (uint8_t)v;
        }
    }
    int zlen = 0;
    uint8_t *z = stbi_zlib_compress(raw, (int)raw_len, &zlen, 8);
    free(raw);
    if (!z) return -1;
    FILE *f = fopen(path, "wb");
    int ok = f != NULL;
    if (ok) {
        static const uint8_t sig[8] = {137, 80, 78, 71, 13, 10, 26, 10};
        uint8_t ihdr[13];
        put_be32(ihdr, (uint32_t)width);
        put_be32(ihdr + 4, (uint32_t)height);
        ihdr[8] = 16; /* bit depth */
        ihdr[9] = 0;  /* colour type: grey */
        ihdr[10] = ihdr[11] = ihdr[12] = 0;
        ok = fwrite(sig, 1, 8, f) == 8 && write_chunk(f, "IHDR", ihdr, 13) &&
             write_chunk(f, "IDAT", z, (uint32_t)zlen) && write_chunk(f, "IEND", NULL, 0);
        ok = (fclose(f) == 0) && ok;
    }
    free(z);
    return ok ? 0 : -1;
}

uint8_t *fx_png_read_rgb8(const char *path, int *width, int *height) {
    int n = 0;
    return stbi_load(path, width, height, &n, 3);
}

uint16_t *fx_png_read_grey16(const char *path, int *width, int *height) {
    int n = 0;
    return stbi_load_16(path, width, height, &n, 1);
}
