/*
 * anchor_link_main.c — not a program to run: a Cortex-M link of exactly what the anchor
 * scene uses (context, pipeline, Gouraud + depth raster), so that `make bench` can report
 * the core code a minimal application really pulls in (--gc-sections drops the rest).
 */
#include <string.h>

#include "anchor_scene.h"

static uint16_t color[ANCHOR_WIDTH * 16];
static uint16_t depth[ANCHOR_WIDTH * 16];
static fx_pipeline_vertex cache[64];
static fx_context ctx;
static fx_pipeline pipe;

int main(void)
{
    fx_target_config cfg;
    int k;
    memset(&cfg, 0, sizeof cfg);
    cfg.width = ANCHOR_WIDTH;
    cfg.height = ANCHOR_HEIGHT;
    cfg.band_height = 16;
    cfg.format = FX_FMT_RGB565_LE;
    cfg.color[0] = color;
    cfg.depth = depth;
    if (fx_context_init(&ctx, &cfg) != FX_OK || fx_pipeline_init(&pipe, &ctx, cache, 64) != FX_OK ||
        anchor_setup(&ctx, &pipe, ANCHOR_GOURAUD) != FX_OK)
        return 1;
    for (k = 0; k < ANCHOR_POSES; k++)
        anchor_render_frame(&ctx, &pipe, k);
    return 0;
}
