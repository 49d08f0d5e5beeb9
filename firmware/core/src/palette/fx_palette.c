/*
 * fx_palette.c — the exact nearest-colour search and the palette tables built on it
 * (colour maps, fog maps, blend tables, the RGB444 look-up table of I8 targets).
 * The definitions are in fixel/fx_palette.h; host_tools/fixel/palette.py builds the same
 * bytes.
 */
#include <string.h>

#include "fixel/fx_palette.h"

/* Sorting by the channel with the largest spread makes the early exit of the search
 * (a candidate whose sort-channel distance alone exceeds the best so far, and every one
 * beyond it, cannot win) cut the scan shortest. */
static int widest_axis(const uint8_t *palette, int n)
{
    uint32_t best_var = 0;
    int axis = 1, a, i;
    static const int order[3] = {1, 0, 2}; /* on equal spread prefer G, then R */
    for (a = 0; a < 3; a++) {
        int ch = order[a];
        uint32_t sum = 0, sumsq = 0, var;
        for (i = 0; i < n; i++) {
            uint32_t c = palette[3 * i + ch];
            sum += c;
            sumsq += c * c;
        }
        var = (uint32_t)n * sumsq - sum * sum; /* n^2 * variance, < 2^32 for n <= 256 */
        if (a == 0 || var > best_var) {
            best_var = var;
            axis = ch;
        }
    }
    return axis;
}

void fx_palette_search_init(fx_palette_search *s, const uint8_t *palette, int count)
{
    uint16_t start[257]; /* counting sort by key: stable, so equal keys keep index order */
    int n = count < 1 ? 1 : count > 256 ? 256 : count;
    int axis = widest_axis(palette, n), a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
    int i, v, j;
    s->count = n;
    s->axis = axis;
    memset(start, 0, sizeof start);
    for (i = 0; i < n; i++)
        start[palette[3 * i + axis] + 1]++;
    for (v = 1; v <= 256; v++)
        start[v] = (uint16_t)(start[v] + start[v - 1]);
    for (i = 0; i < n; i++) {
        const uint8_t *c = palette + 3 * i;
        int k = start[c[axis]]++;
        s->key[k] = c[axis];
        s->c1[k] = c[a1];
        s->c2[k] = c[a2];
        s->index[k] = (uint8_t)i;
    }
    /* each slab: its key range, then its entries by the second channel (insertion sort) */
    for (j = 0; j * FX_PALETTE_SLAB < n; j++) {
        int lo = j * FX_PALETTE_SLAB, hi = lo + FX_PALETTE_SLAB < n ? lo + FX_PALETTE_SLAB : n;
        s->slab_lo[j] = s->key[lo];
        s->slab_hi[j] = s->key[hi - 1];
        for (i = lo + 1; i < hi; i++) {
            uint8_t k0 = s->key[i], k1 = s->c1[i], k2 = s->c2[i], ix = s->index[i];
            int m = i;
            for (; m > lo && s->c1[m - 1] > k1; m--) {
                s->key[m] = s->key[m - 1];
                s->c1[m] = s->c1[m - 1];
                s->c2[m] = s->c2[m - 1];
                s->index[m] = s->index[m - 1];
            }
            s->key[m] = k0, s->c1[m] = k1, s->c2[m] = k2, s->index[m] = ix;
        }
    }
}

/* The best of one slab's entries [lo, hi) (sorted by c1), given a lower bound da2 on the
 * squared key distance of all of them: outwards from q1 until da2 + d1^2 exceeds the best
 * (on equality an entry could still tie with a lower index, so go on). */
typedef struct nearest_state {
    int qa, q1, q2, best;
    int32_t best_d;
} nearest_state;

static void scan_slab(const fx_palette_search *s, nearest_state *st, int lo, int hi, int32_t da2)
{
    int mid = lo, top = hi, k;
    while (mid < top) { /* the first entry whose c1 >= q1 */
        int m = (mid + top) >> 1;
        if (s->c1[m] < st->q1)
            mid = m + 1;
        else
            top = m;
    }
    for (k = mid; k < hi; k++) {
        int32_t d1 = s->c1[k] - st->q1, da, d2, d;
        if (da2 + d1 * d1 > st->best_d)
            break;
        da = s->key[k] - st->qa, d2 = s->c2[k] - st->q2;
        d = da * da + d1 * d1 + d2 * d2;
        if (d < st->best_d || (d == st->best_d && s->index[k] < st->best))
            st->best_d = d, st->best = s->index[k];
    }
    for (k = mid - 1; k >= lo; k--) {
        int32_t d1 = st->q1 - s->c1[k], da, d2, d;
        if (da2 + d1 * d1 > st->best_d)
            break;
        da = s->key[k] - st->qa, d2 = s->c2[k] - st->q2;
        d = da * da + d1 * d1 + d2 * d2;
        if (d < st->best_d || (d == st->best_d && s->index[k] < st->best))
            st->best_d = d, st->best = s->index[k];
    }
}

int fx_palette_nearest(const fx_palette_search *s, int r, int g, int b)
{
    nearest_state st;
    int q[3], slabs = (s->count + FX_PALETTE_SLAB - 1) / FX_PALETTE_SLAB, j0 = 0, j;
    q[0] = r, q[1] = g, q[2] = b;
    st.qa = q[s->axis], st.q1 = q[(s->axis + 1) % 3], st.q2 = q[(s->axis + 2) % 3];
    st.best = 256, st.best_d = INT32_MAX;
    while (j0 < slabs - 1 && s->slab_hi[j0] < st.qa) /* the first slab reaching qa */
        j0++;
    /* Slabs outwards from j0; a side ends once its key distance alone exceeds the best. */
    for (j = j0; j < slabs; j++) {
        int32_t da = s->slab_lo[j] > st.qa ? s->slab_lo[j] - st.qa : 0;
        int hi = (j + 1) * FX_PALETTE_SLAB < s->count ? (j + 1) * FX_PALETTE_SLAB : s->count;
        if (da * da > st.best_d)
            break;
        scan_slab(s, &st, j * FX_PALETTE_SLAB, hi, da * da);
    }
    for (j = j0 - 1; j >= 0; j--) {
        int32_t da = st.qa > s->slab_hi[j] ? st.qa - s->slab_hi[j] : 0;
        if (da * da > st.best_d)
            break;
        scan_slab(s, &st, j * FX_PALETTE_SLAB, (j + 1) * FX_PALETTE_SLAB, da * da);
    }
    return st.best;
}

/* round(n / d) for n >= 0, d > 0; halves round up. Table building only, not per pixel. */
static int round_div(int n, int d)
{
    return (2 * n + d) / (2 * d);
}

/* What the builders search with: the sorted palette and the last query (neighbouring
 * entries often share a target: all of a colour map's row 0 is black). */
typedef struct finder {
    fx_palette_search s;
    int last_rgb, last_index;
} finder;

static void finder_init(finder *f, const uint8_t *palette, int count)
{
    fx_palette_search_init(&f->s, palette, count);
    f->last_rgb = -1;
    f->last_index = 0;
}

static uint8_t find(finder *f, int r, int g, int b)
{
    int rgb = (r << 16) | (g << 8) | b;
    if (rgb != f->last_rgb) {
        f->last_rgb = rgb;
        f->last_index = fx_palette_nearest(&f->s, r, g, b);
    }
    return (uint8_t)f->last_index;
}

/* One row of a colour or fog map: every entry lerps towards `to` by w / den. */
static void lerp_row(finder *f, const uint8_t *palette, int count, const uint8_t to[3], int w,
                     int den, uint8_t *row)
{
    int i;
    for (i = 0; i < count; i++) {
        const uint8_t *c = palette + 3 * i;
        int r = round_div(c[0] * (den - w) + to[0] * w, den);
        int g = round_div(c[1] * (den - w) + to[1] * w, den);
        int b = round_div(c[2] * (den - w) + to[2] * w, den);
        row[i] = find(f, r, g, b);
    }
    memset(row + count, 0, (size_t)(256 - count));
}

static int lerp_map(const uint8_t *palette, int count, int rows, const uint8_t to[3],
                    int towards_identity, uint8_t *out)
{
    finder f;
    int row;
    if (!palette || !out || count < 1 || count > 256 || rows < 2 || rows > 256)
        return FX_ERR_ARG;
    finder_init(&f, palette, count);
    for (row = 0; row < rows; row++) {
        /* a colour map's row L is (rows-1-L)/(rows-1) of the way to black */
        int w = towards_identity ? rows - 1 - row : row;
        lerp_row(&f, palette, count, to, w, rows - 1, out + 256 * row);
    }
    return FX_OK;
}

fx_status fx_colormap_build(const uint8_t *palette, int count, int rows, uint8_t *out)
{
    static const uint8_t black[3] = {0, 0, 0};
    return (fx_status)lerp_map(palette, count, rows, black, 1, out);
}

fx_status fx_fogmap_build(const uint8_t *palette, int count, int rows, const uint8_t fog_rgb[3],
                          uint8_t *out)
{
    if (!fog_rgb)
        return FX_ERR_ARG;
    return (fx_status)lerp_map(palette, count, rows, fog_rgb, 0, out);
}

/* The rasteriser's mixes (fx_pixel_pack.h): alpha rounds (s*a + d*(255-a)) / 255,
 * additive saturates. */
static int mix_alpha(int s, int d, int a)
{
    return round_div(s * a + d * (255 - a), 255);
}

static int mix_add(int s, int d)
{
    return s + d > 255 ? 255 : s + d;
}

static fx_status blend_build(const uint8_t *palette, int count, int alpha, uint8_t *out)
{
    finder f;
    int src, dst;
    if (!palette || !out || count < 1 || count > 256 || alpha < -1 || alpha > 255)
        return FX_ERR_ARG;
    finder_init(&f, palette, count);
    for (src = 0; src < count; src++) {
        const uint8_t *sc = palette + 3 * src;
        uint8_t *row = out + 256 * src;
        for (dst = 0; dst < count; dst++) {
            const uint8_t *dc = palette + 3 * dst;
            if (alpha < 0)
                row[dst] = find(&f, mix_add(sc[0], dc[0]), mix_add(sc[1], dc[1]),
                                          mix_add(sc[2], dc[2]));
            else
                row[dst] = find(&f, mix_alpha(sc[0], dc[0], alpha),
                                          mix_alpha(sc[1], dc[1], alpha),
                                          mix_alpha(sc[2], dc[2], alpha));
        }
        memset(row + count, 0, (size_t)(256 - count));
    }
    memset(out + 256 * count, 0, (size_t)256 * (size_t)(256 - count));
    return FX_OK;
}

fx_status fx_blendtable_build(const uint8_t *palette, int count, int alpha_255, uint8_t *out)
{
    if (alpha_255 < 0)
        return FX_ERR_ARG;
    return blend_build(palette, count, alpha_255, out);
}

fx_status fx_blendtable_build_additive(const uint8_t *palette, int count, uint8_t *out)
{
    return blend_build(palette, count, -1, out);
}

void fx_palette_build_lut(const uint8_t palette[768], uint8_t lut[4096])
{
    finder f;
    int cell;
    finder_init(&f, palette, 256);
    for (cell = 0; cell < 4096; cell++)
        lut[cell] = find(&f, ((cell >> 8) & 15) * 17, ((cell >> 4) & 15) * 17, (cell & 15) * 17);
}
