/* gif_write.c — see gif_write.h. */
#include "gif_write.h"

static void put16(FILE *f, int v)
{
    fputc(v & 0xFF, f);
    fputc((v >> 8) & 0xFF, f);
}

int gif_begin(FILE *f, int width, int height)
{
    fwrite("GIF89a", 1, 6, f);
    put16(f, width);
    put16(f, height);
    fputc(0xF7, f); /* global colour table of 256 entries, 8-bit colour resolution */
    fputc(0, f);
    fputc(0, f);
    for (int i = 0; i < 256; i++) { /* RGB332 */
        fputc((i >> 5) * 255 / 7, f);
        fputc(((i >> 2) & 7) * 255 / 7, f);
        fputc((i & 3) * 255 / 3, f);
    }
    /* NETSCAPE2.0 application extension: loop forever */
    fwrite("\x21\xFF\x0BNETSCAPE2.0\x03\x01\x00\x00\x00", 1, 19, f);
    return ferror(f) ? -1 : 0;
}

typedef struct bits {
    FILE *f;
    uint8_t block[255];
    int n;
    uint32_t acc;
    int nacc;
} bits;

static void flush_block(bits *b)
{
    if (b->n) {
        fputc(b->n, b->f);
        fwrite(b->block, 1, (size_t)b->n, b->f);
        b->n = 0;
    }
}

static void put_code(bits *b, unsigned code)
{
    b->acc |= (uint32_t)code << b->nacc; /* 9-bit codes, least significant bit first */
    b->nacc += 9;
    while (b->nacc >= 8) {
        b->block[b->n++] = (uint8_t)b->acc;
        b->acc >>= 8;
        b->nacc -= 8;
        if (b->n == 255)
            flush_block(b);
    }
}

int gif_frame(FILE *f, int width, int height, const uint8_t *rgb, int delay_cs)
{
    bits b = {f, {0}, 0, 0, 0};
    long n = (long)width * height, run = 0;
    fwrite("\x21\xF9\x04\x00", 1, 4, f); /* graphic control: no transparency */
    put16(f, delay_cs);
    fputc(0, f);
    fputc(0, f);
    fputc(0x2C, f); /* image descriptor: the whole screen, no local colour table */
    put16(f, 0);
    put16(f, 0);
    put16(f, width);
    put16(f, height);
    fputc(0, f);
    fputc(8, f); /* LZW minimum code size: clear = 256, end = 257, 9-bit codes */
    put_code(&b, 256);
    for (long i = 0; i < n; i++) {
        const uint8_t *p = &rgb[i * 3];
        if (run == 250) { /* before the dictionary would need 10-bit codes */
            put_code(&b, 256);
            run = 0;
        }
        put_code(&b, (unsigned)((p[0] >> 5) << 5 | (p[1] >> 5) << 2 | p[2] >> 6));
        run++;
    }
    put_code(&b, 257);
    if (b.nacc > 0) {
        b.block[b.n++] = (uint8_t)b.acc;
        if (b.n == 255)
            flush_block(&b);
    }
    flush_block(&b);
    fputc(0, f); /* block terminator */
    return ferror(f) ? -1 : 0;
}

int gif_end(FILE *f)
{
    fputc(0x3B, f);
    return ferror(f) ? -1 : 0;
}
