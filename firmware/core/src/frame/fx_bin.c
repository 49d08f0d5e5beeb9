/*
 * fx_bin.c — bin mode: record primitives (screen vertices, after culling and the guard-band
 * check) with the rows they touch into the caller's arena, replay them band by band.
 *
 * Records are 4-byte aligned: an 8-byte header (kind, point size, row range, length), then
 * the payload. A state record is written before the first primitive after each state change.
 * Vertices rather than set-up data are recorded: 28 bytes a vertex is smaller than a set-up
 * triangle, and the set-up is re-run only for the bands a triangle touches.
 * Nothing is written unless the whole record fits.
 */
#include <string.h>

#include "frame/fx_frame_internal.h"
#include "raster/fx_raster_internal.h"

#if FX_CONFIG_BIN

enum { REC_STATE = 1, REC_TRI, REC_LINE, REC_POINT, REC_TEX };

/* The texture binding (fx_bind_texture, fx_bind_colormap) as a record: written with a
 * state record only in frames that bind a texture, so untextured frames cost nothing. */
typedef struct rec_tex {
    const struct fx_texture *tex;
    const struct fx_sampler *sampler;
    const uint8_t *colormap, *blend_table;
    int colormap_rows;
} rec_tex;

static void tex_save(const fx_context *ctx, rec_tex *t)
{
    t->tex = ctx->tex;
    t->sampler = ctx->sampler;
    t->colormap = ctx->colormap;
    t->blend_table = ctx->blend_table;
    t->colormap_rows = ctx->colormap_rows;
}

static void tex_restore(fx_context *ctx, const rec_tex *t)
{
    ctx->tex = t->tex;
    ctx->sampler = t->sampler;
    ctx->colormap = t->colormap;
    ctx->blend_table = t->blend_table;
    ctx->colormap_rows = t->colormap_rows;
}

typedef struct rec_header {
    uint8_t kind;
    uint8_t size;      /* point size */
    int16_t row0, row1; /* rows [row0, row1) the primitive can touch */
    uint16_t bytes;    /* whole record, header included */
} rec_header;

#define REC_ALIGN(n) (((n) + 3u) & ~(size_t)3u)

static int append(fx_context *ctx, int kind, int size, int row0, int row1,
                  const void *payload, size_t payload_bytes)
{
    size_t need = REC_ALIGN(sizeof(rec_header) + payload_bytes);
    rec_header h;
    if (need > ctx->arena_bytes - ctx->arena_used)
        return 0;
    h.kind = (uint8_t)kind;
    h.size = (uint8_t)size;
    h.row0 = (int16_t)row0;
    h.row1 = (int16_t)row1;
    h.bytes = (uint16_t)need;
    memcpy(ctx->arena + ctx->arena_used, &h, sizeof h);
    memcpy(ctx->arena + ctx->arena_used + sizeof h, payload, payload_bytes);
    ctx->arena_used += need;
    return 1;
}

/* Appends a state record first when the state changed; both or neither are kept. */
static int append_prim(fx_context *ctx, int kind, int size, int row0, int row1,
                       const fx_raster_vertex *v, int nv)
{
    size_t mark = ctx->arena_used;
    if (row0 < 0)
        row0 = 0;
    if (row1 > ctx->height)
        row1 = ctx->height;
    if (row0 >= row1)
        return 1; /* touches no row of the frame: nothing to keep */
    if (mark == 0)
        ctx->bin_tex = NULL; /* a new frame: replay starts untextured */
    if (ctx->bin_state_dirty) {
        if (!append(ctx, REC_STATE, 0, 0, 0, &ctx->state, sizeof ctx->state))
            return 0;
        if (ctx->tex || ctx->bin_tex) {
            rec_tex t;
            tex_save(ctx, &t);
            if (!append(ctx, REC_TEX, 0, 0, 0, &t, sizeof t)) {
                ctx->arena_used = mark;
                return 0;
            }
        }
    }
    if (!append(ctx, kind, size, row0, row1, v, sizeof *v * (size_t)nv)) {
        ctx->arena_used = mark;
        return 0;
    }
    if (ctx->bin_state_dirty)
        ctx->bin_tex = ctx->tex;
    ctx->bin_state_dirty = 0;
    return 1;
}

static int32_t min3(int32_t a, int32_t b, int32_t c)
{
    int32_t m = a < b ? a : b;
    return c < m ? c : m;
}
static int32_t max3(int32_t a, int32_t b, int32_t c)
{
    int32_t m = a > b ? a : b;
    return c > m ? c : m;
}

int fx__bin_triangle(fx_context *ctx, const fx_raster_vertex *v0, const fx_raster_vertex *v1,
                     const fx_raster_vertex *v2)
{
    fx_raster_vertex v[3];
    v[0] = *v0, v[1] = *v1, v[2] = *v2;
    return append_prim(ctx, REC_TRI, 0, fx__ceil16(min3(v0->y, v1->y, v2->y) - 8),
                       fx__ceil16(max3(v0->y, v1->y, v2->y) - 8), v, 3);
}

int fx__bin_line(fx_context *ctx, const fx_raster_vertex *v0, const fx_raster_vertex *v1)
{
    fx_raster_vertex v[2];
    int32_t y0 = v0->y < v1->y ? v0->y : v1->y, y1 = v0->y < v1->y ? v1->y : v0->y;
    v[0] = *v0, v[1] = *v1;
    return append_prim(ctx, REC_LINE, 0, y0 >> 4, (y1 >> 4) + 1, v, 2);
}

int fx__bin_point(fx_context *ctx, const fx_raster_vertex *v, int size)
{
    int half = size * 8;
    return append_prim(ctx, REC_POINT, size, fx__ceil16(v->y - half - 8),
                       fx__ceil16(v->y + half - 8), v, 1);
}

void fx__bin_replay(fx_context *ctx)
{
    fx_state app_state = ctx->state;
    size_t at = 0;
    rec_tex app_tex, none;
    tex_save(ctx, &app_tex);
    memset(&none, 0, sizeof none);
    tex_restore(ctx, &none);
    (void)fx__state_changed(ctx);
    while (at < ctx->arena_used) {
        rec_header h;
        const uint8_t *payload = ctx->arena + at + sizeof h;
        memcpy(&h, ctx->arena + at, sizeof h);
        if (h.kind == REC_STATE) {
            fx_state st;
            memcpy(&st, payload, sizeof st);
            (void)fx_set_state(ctx, &st);
        } else if (h.kind == REC_TEX) {
            rec_tex t;
            memcpy(&t, payload, sizeof t);
            tex_restore(ctx, &t);
            (void)fx__state_changed(ctx);
        } else if (h.row0 < ctx->band_y1 && h.row1 > ctx->band_y0) {
            fx_raster_vertex v[3];
            memcpy(v, payload, h.kind == REC_TRI ? sizeof v : h.kind == REC_LINE ? 2 * sizeof *v : sizeof *v);
            if (h.kind == REC_TRI)
                fx__draw_triangle(ctx, &v[0], &v[1], &v[2], fx__area2(&v[0], &v[1], &v[2]));
            else if (h.kind == REC_LINE)
                fx__draw_line(ctx, &v[0], &v[1]);
            else
                fx__draw_point(ctx, &v[0], h.size);
        }
        at += h.bytes;
    }
    tex_restore(ctx, &app_tex);
    (void)fx_set_state(ctx, &app_state);
}

#endif
