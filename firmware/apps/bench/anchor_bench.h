/*
 * anchor_bench.h — the Cortex-M benchmark program of the anchor scene
 * (shared/BENCH-SCENE.md; docs/bench.md) and what it needs from the port it runs on.
 *
 * The program (anchor_bench.c, its main()) reads its command line from the port:
 *
 *     VARIANT CONFIG POSES PREFIX
 *       VARIANT  gouraud | textured (the page's: 256x256 RGB565 checker, nearest,
 *                perspective-correct with a divide every 8 pixels) | textured_affine
 *                (the same texture drawn affinely, persp_step 0: what the textured
 *                frame costs without any perspective divide); an image built without
 *                texture support (FX_CONFIG_TEXTURE=0: the minimal configuration) refuses
 *                the textured ones with an error line
 *       CONFIG   an anchor_bench_config name: full | banded_32k
 *       POSES    comma-separated pose numbers 0..7, drawn in that order
 *       PREFIX   output files: PREFIX.poseK.rgb565 (the frame, 320x240 little-endian
 *                RGB565 words, as the host's fixel-bench --frame-out writes it)
 *
 * For each pose it sets up a fresh context and pipeline (and the texture), paints the
 * stack, then calls anchor_bench_frame_begin(), anchor_render_frame() and
 * anchor_bench_frame_end() — an instruction counter counts what runs between the two
 * markers (tests/bench/qemu/fxcount.c) — and prints one line of statistics:
 *
 *     fxbench pose=K variant=V config=C status=S frame_status=F covered=N stack=B
 *             arena_used=A context=X pipeline=Y buffers=Z
 *
 * (covered: depth != clear, full-frame configurations only, else -1; stack: the frame's
 * stack high-water mark in bytes.) Banded configurations send each band to the port
 * from the flush callback, as a panel driver would start its DMA.
 */
#ifndef FIXEL_APPS_ANCHOR_BENCH_H
#define FIXEL_APPS_ANCHOR_BENCH_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* The markers around the counted frame (own translation unit, never inlined). */
void anchor_bench_frame_begin(void);
void anchor_bench_frame_end(void);

/* What the port provides (firmware/ports/qemu-mps2/bench_port.c over semihosting). */
int anchor_bench_port_cmdline(char *buf, int size);      /* length, or -1 */
void anchor_bench_port_print(const char *s);            /* a line of text for the host */
int anchor_bench_port_open(const char *path);           /* a binary output file; handle or -1 */
int anchor_bench_port_write(int handle, const void *p, size_t n); /* 0, or -1 */
void anchor_bench_port_close(int handle);
void anchor_bench_port_stack_paint(void);               /* before the frame */
uintptr_t anchor_bench_port_stack_lowest(void);         /* lowest stack address used since */
uintptr_t anchor_bench_port_sp(void);                   /* the caller's stack pointer */

#ifdef __cplusplus
}
#endif

#endif
