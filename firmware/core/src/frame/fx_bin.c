/*
 * fx_bin.c — bin mode: record primitives (screen vertices, after culling and the guard-band
 * check) with the rows they touch into the caller's arena, replay them band by band.
 *
 * The arena, all references in 4-byte units from its start (so 16 bits reach 256 KB):
 *
 *   [ dedupe table | band arrays | records, growing up ->  free  <- vertex pool, growing down ]
 *
 * - A primitive record is 12 bytes: kind, point size, the row after its last, three
 *   16-bit references to its vertices in the pool, and the link to the next primitive of
 *   its bucket: the primitives whose first row is in band b, in record order.
 * - A pool vertex is 16 bytes (x, y, z, rgba) when the draw state reads nothing else, 28
 *   with w, u, v (perspective, w-buffer or texture): the first bytes of an fx_raster_vertex,
 *   so the replay sets a triangle up from the pool, with no copy. A vertex shared by
 *   several triangles (the usual mesh) is stored once: the dedupe table remembers, by the address it was
 *   passed at, the last vertex stored in each of its slots, and a hit is only taken when
 *   the words are equal, so a miss costs space, never a wrong vertex. An empty slot
 *   refers to a sentinel vertex at x = y = INT32_MIN, which no recorded vertex equals (they
 *   are all inside the guard band): the test needs no empty or size check, and a narrow
 *   vertex equal to the first 16 bytes of a wide one may take it (the same bytes).
 * - A state record (the draw state and the texture binding) precedes the first primitive
 *   after each state change; the state records are chained in order.
 * - The band arrays: each bucket's tail, how many primitives each band holds, and each
 *   bucket's head. The replay's two lists (8 bytes for each primitive of the fullest band)
 *   and its scratch set-up (a triangle drawn in one band) go where the dedupe table, the
 *   tails and the counts were, dead once the recording ends, when they fit there; else
 *   that much of the free space is kept (replay_layout_of).
 * So the Gouraud anchor frame needs about 21 bytes a triangle (12 + about 9 of vertices).
 * When the two ends meet the arena is full: the frame falls back to the picture loop
 * (fx_frame.c), so a partly written arena is never replayed and nothing needs undoing.
 *
 * The replay: band by band, the primitives the band holds are walked in record order,
 * those of the band before that reach into it merged with the band's bucket. The free
 * space holds the two lists and, in what is left, set-up slots: a triangle that goes on
 * below its band keeps its set-up (planes and edges) there and the next band only walks on
 * (with no slot free it is set up again: the same pixels, only slower). So each triangle
 * is set up once however many bands it crosses.
 */
#include <stddef.h>
#include <string.h>

#include "frame/fx_frame_internal.h"
#include "raster/fx_raster_internal.h"
#include "span/fx_span.h"

#if FX_CONFIG_BIN

enum { REC_STATE = 1, REC_TRI, REC_LINE, REC_POINT };
#define REC_WIDE 0x80u /* the primitive's vertices carry w, u, v */

#define DEDUPE_SLOTS 128 /* a power of two */
#define SENTINEL_AT (DEDUPE_SLOTS * 4)
#define BANDS_AT (SENTINEL_AT + 28)
#define POOL_SLACK 12u /* kept free above the pool: 28 bytes read at any vertex are the arena's */
#define UNIT_MAX ((size_t)0xFFFF * 4) /* the farthest a 16-bit reference reaches */
#define NO_SLOT 0xFFFFu
#define ACTIVE_BYTES(n) ((size_t)(n) * 8u) /* the replay's two lists, 4 bytes an entry */

typedef struct rec_prim {
    uint8_t kind;      /* REC_TRI, REC_LINE, REC_POINT, | REC_WIDE */
    uint8_t size;      /* point size */
    uint16_t next;     /* the next primitive of the same bucket (0: none) */
    uint16_t row1;     /* the rows are [first row, row1) */
    uint16_t v[3];     /* pool references */
} rec_prim;

/* The draw state and the texture binding, as the replay restores them (copied in and
 * out: it holds pointers, the arena only promises 4-byte alignment). */
typedef struct rec_state {
    uint8_t kind; /* REC_STATE */
    uint8_t pad;
    uint16_t next; /* the next state record (0: none) */
    fx_state state;
    fx_binding binding;
} rec_state;

#define REC_ALIGN(n) (((n) + 3u) & ~(size_t)3u)
#define STATE_BYTES REC_ALIGN(sizeof(rec_state))

static uint32_t *dedupe(const fx_context *ctx)
{
    return (uint32_t *)(void *)ctx->arena;
}
/* which: 0 bucket tails, 1 primitives per band (counted at the end), 2 bucket heads (last:
 * the replay needs only them, and everything before them is free for it) */
static uint16_t *band_array(const fx_context *ctx, int which)
{
    return (uint16_t *)(void *)(ctx->arena + BANDS_AT) + (size_t)which * ctx->bin_bands;
}
static uint8_t *at_ref(const fx_context *ctx, unsigned ref)
{
    return ctx->arena + (size_t)ref * 4u;
}

static size_t arena_top(const fx_context *ctx)
{
    return ctx->arena_bytes < UNIT_MAX ? ctx->arena_bytes & ~(size_t)3u : UNIT_MAX;
}

static void binding_save(const fx_context *ctx, fx_binding *b)
{
    b->tex = ctx->tex, b->sampler = ctx->sampler;
    b->colormap = ctx->colormap, b->blend_table = ctx->blend_table, b->colormap_rows = ctx->colormap_rows;
}

static void binding_restore(fx_context *ctx, const fx_binding *b)
{
    ctx->tex = b->tex, ctx->sampler = b->sampler;
    ctx->colormap = b->colormap, ctx->blend_table = b->blend_table, ctx->colormap_rows = b->colormap_rows;
}

void fx__bin_begin(fx_context *ctx)
{
    const size_t top = arena_top(ctx);
    const int bands = (ctx->height + ctx->band_height - 1) / ctx->band_height;
    const size_t start = BANDS_AT + REC_ALIGN((size_t)bands * 6u);
    ctx->arena_used = ctx->arena_pool = 0; /* too small: full at the first primitive */
    ctx->bin_bands = (uint16_t)bands;
#if !FX_HAVE_DIV32
    ctx->bin_band_m = fx__recip31((uint32_t)ctx->band_height);
#endif
    ctx->bin_max_active = ctx->bin_first_state = ctx->bin_last_state = 0;
    if (top < start + POOL_SLACK)
        return;
    memset(ctx->arena + SENTINEL_AT, 0, start - SENTINEL_AT);
    {
        uint32_t *d = dedupe(ctx), i;
        int32_t sentinel[2];
        sentinel[0] = sentinel[1] = INT32_MIN;
        memcpy(ctx->arena + SENTINEL_AT, sentinel, sizeof sentinel);
        for (i = 0; i < DEDUPE_SLOTS; i++)
            d[i] = SENTINEL_AT / 4;
    }
    ctx->arena_used = start;
    ctx->arena_pool = top - POOL_SLACK;
}

/* The band holding row r (0 <= r < 2^13): a divide, or where there is no divide
 * instruction a multiply by the band height's reciprocal (fx__div_recip31). */
static FX_INLINE int band_of(const fx_context *ctx, int r)
{
#if FX_HAVE_DIV32
    return r / ctx->band_height;
#else
    return (int)fx__div_recip31((uint32_t)r, ctx->bin_band_m);
#endif
}

/* Room for n more bytes of records or pool. */
static int room(const fx_context *ctx, size_t n)
{
    return n <= ctx->arena_pool - ctx->arena_used;
}

static int append_state(fx_context *ctx)
{
    rec_state s;
    const uint16_t ref = (uint16_t)(ctx->arena_used / 4);
    if (!room(ctx, STATE_BYTES))
        return 0;
    memset(&s, 0, sizeof s);
    s.kind = REC_STATE;
    s.state = ctx->state;
    binding_save(ctx, &s.binding);
    memcpy(ctx->arena + ctx->arena_used, &s, sizeof s);
    if (ctx->bin_last_state)
        memcpy(at_ref(ctx, ctx->bin_last_state) + offsetof(rec_state, next), &ref, 2);
    else
        ctx->bin_first_state = ref;
    ctx->bin_last_state = ref;
    ctx->arena_used += STATE_BYTES;
    ctx->bin_state_dirty = 0;
    return 1;
}


/* A vertex's colour as one word, r | g << 8 | b << 16 | a << 24: one load or store where
 * the target is little-endian (the four bytes are a word at offset 16), else byte by byte. */
#if FX_HAVE_MAY_ALIAS && FX_LITTLE_ENDIAN
typedef uint32_t FX_MAY_ALIAS fx_rgba_word;
typedef char fx__rgba_is_a_word[offsetof(fx_raster_vertex, r) % 4 == 0 ? 1 : -1];
static FX_INLINE uint32_t rgba_of(const fx_raster_vertex *v)
{
    return *(const fx_rgba_word *)(const void *)&v->r;
}
static FX_INLINE void rgba_set(fx_raster_vertex *v, uint32_t c)
{
    *(fx_rgba_word *)(void *)&v->r = c;
}
#else
static FX_INLINE uint32_t rgba_of(const fx_raster_vertex *v)
{
    return (uint32_t)v->r | (uint32_t)v->g << 8 | (uint32_t)v->b << 16 | (uint32_t)v->a << 24;
}
static FX_INLINE void rgba_set(fx_raster_vertex *v, uint32_t c)
{
    v->r = (uint8_t)c, v->g = (uint8_t)(c >> 8), v->b = (uint8_t)(c >> 16), v->a = (uint8_t)(c >> 24);
}
#endif
/* The pool reference of a vertex equal to *v (stored now if it is not there), 0 if full. */
static FX_INLINE unsigned pool_vertex(fx_context *ctx, const fx_raster_vertex *v, int wide)
{
    /* the slot by the vertex's address: callers pass the same vertex (the vertex stage's
     * cache entry, an app's array element) at the same address, and 16 bytes or more apart
     * consecutive ones fall in different slots */
    uint32_t *slot = dedupe(ctx) + (((uintptr_t)v >> 4) & (DEDUPE_SLOTS - 1)), *p, rgba;
    const uint32_t e = *slot;
    const unsigned n = wide ? 7u : 4u;
    unsigned ref;
    rgba = rgba_of(v);
    p = (uint32_t *)(void *)at_ref(ctx, e);
    if (p[0] == (uint32_t)v->x && p[1] == (uint32_t)v->y && p[2] == v->z && p[3] == rgba &&
        (!wide || (p[4] == (uint32_t)v->w && p[5] == (uint32_t)v->u && p[6] == (uint32_t)v->v)))
        return e;
    if (!room(ctx, n * 4u))
        return 0;
    ctx->arena_pool -= n * 4u;
    p = (uint32_t *)(void *)(ctx->arena + ctx->arena_pool);
    p[0] = (uint32_t)v->x;
    p[1] = (uint32_t)v->y;
    p[2] = v->z;
    p[3] = rgba;
    if (wide) {
        p[4] = (uint32_t)v->w;
        p[5] = (uint32_t)v->u;
        p[6] = (uint32_t)v->v;
    }
    ref = (unsigned)(ctx->arena_pool / 4);
    *slot = (uint32_t)ref;
    return ref;
}

/* A pool vertex is the first 16 (narrow) or all 28 bytes of an fx_raster_vertex, so a
 * triangle's set-up reads it where it lies. Only what the state reads is there: narrow
 * states read no w, u, v of a triangle (lines and points, which may, take a copy). */
typedef char fx__pool_is_the_vertex_prefix[offsetof(fx_raster_vertex, y) == 4 && offsetof(fx_raster_vertex, z) == 8 &&
                                           offsetof(fx_raster_vertex, r) == 12 && offsetof(fx_raster_vertex, w) == 16 &&
                                           offsetof(fx_raster_vertex, u) == 20 && offsetof(fx_raster_vertex, v) == 24 &&
                                           sizeof(fx_raster_vertex) == 28 ? 1 : -1];
static FX_INLINE const fx_raster_vertex *pool_at(const fx_context *ctx, unsigned ref)
{
    return (const fx_raster_vertex *)(const void *)at_ref(ctx, ref);
}

static FX_INLINE void pool_load(const fx_context *ctx, unsigned ref, int wide, fx_raster_vertex *v)
{
    const uint32_t *p = (const uint32_t *)(const void *)at_ref(ctx, ref);
    v->x = (int32_t)p[0];
    v->y = (int32_t)p[1];
    v->z = p[2];
    rgba_set(v, p[3]);
    if (wide) {
        v->w = (fx32)p[4];
        v->u = (fx32)p[5];
        v->v = (fx32)p[6];
    } /* else w, u, v as they were: a narrow state reads none of them */
}

/* A state record first when the state changed, the vertices, then the primitive record
 * at the tail of its first band's bucket. */
static FX_INLINE int append_prim(fx_context *ctx, int kind, int size, int row0, int row1,
                                 const fx_raster_vertex *const *v, int nv, const int wide)
{
    rec_prim *r;
    uint16_t *tails, *counts;
    unsigned vref[3] = {0, 0, 0}, ref;
    int i, b0, b1;
    if (row0 < 0)
        row0 = 0;
    if (row1 > ctx->height)
        row1 = ctx->height;
    if (row0 >= row1)
        return 1; /* touches no row of the frame: nothing to keep */
    if (!ctx->arena_pool || (ctx->bin_state_dirty && !append_state(ctx)))
        return 0;
    for (i = 0; i < nv; i++)
        if ((vref[i] = pool_vertex(ctx, v[i], wide)) == 0)
            return 0;
    if (!room(ctx, sizeof *r))
        return 0;
    ref = (unsigned)(ctx->arena_used / 4);
    r = (rec_prim *)(void *)(ctx->arena + ctx->arena_used);
    r->kind = (uint8_t)(kind | (wide ? REC_WIDE : 0u));
    r->size = (uint8_t)size;
    r->next = 0;
    r->row1 = (uint16_t)row1;
    r->v[0] = (uint16_t)vref[0], r->v[1] = (uint16_t)vref[1], r->v[2] = (uint16_t)vref[2];
    ctx->arena_used += sizeof *r;
    b0 = band_of(ctx, row0);
    b1 = band_of(ctx, row1 - 1);
    /* the primitives per band as differences: +1 at its first band, -1 after its last
     * (modulo 2^16; their sums, below 2^16 primitives, are taken at the close) */
    counts = band_array(ctx, 1);
    counts[b0]++;
    if ((unsigned)b1 + 1u < ctx->bin_bands)
        counts[b1 + 1]--;
    tails = band_array(ctx, 0);
    if (tails[b0])
        ((rec_prim *)(void *)at_ref(ctx, tails[b0]))->next = (uint16_t)ref;
    else
        band_array(ctx, 2)[b0] = (uint16_t)ref;
    tails[b0] = (uint16_t)ref;
    return 1;
}

/* The most primitives any band holds (the replay's lists are that long): the sums of the
 * differences append_prim counted. */
static void count_active(fx_context *ctx)
{
    const uint16_t *counts = band_array(ctx, 1);
    unsigned b, most = 0, active = 0;
    for (b = 0; b < ctx->bin_bands; b++) {
        active = (active + counts[b]) & 0xFFFFu;
        most = active > most ? active : most;
    }
    ctx->bin_max_active = (uint16_t)most;
}

/* Where the replay keeps its two lists and the set-up of a triangle it draws in one band
 * (the scratch walk): at the arena's start, over the recording's tables (the dedupe table,
 * the sentinel, the bucket tails and the counts: only the heads are read again), when they
 * fit there, else at the start of the free space. Returns the bytes of the free space they
 * take; the set-up slots take the rest of it. */
typedef struct replay_layout {
    uint8_t *lists, *scratch, *slots;
} replay_layout;
#define WALK_ALIGN(p) (((uintptr_t)(p) + sizeof(void *) * 2 - 1) & ~(uintptr_t)(sizeof(void *) * 2 - 1))
static size_t replay_layout_of(const fx_context *ctx, replay_layout *L)
{
    uint8_t *const head_end = ctx->arena + BANDS_AT + (size_t)ctx->bin_bands * 4u;
    uint8_t *const free0 = ctx->arena + ctx->arena_used;
    uint8_t *at = ctx->arena, *mid = free0;
    uint8_t *scratch;
    if (ACTIVE_BYTES(ctx->bin_max_active) <= (size_t)(head_end - at)) {
        L->lists = at;
        at += ACTIVE_BYTES(ctx->bin_max_active);
    } else {
        L->lists = mid;
        mid += ACTIVE_BYTES(ctx->bin_max_active);
    }
    scratch = (uint8_t *)WALK_ALIGN(at);
    if (scratch <= head_end && sizeof(fx_tri_walk) <= (size_t)(head_end - scratch)) {
        L->scratch = scratch;
    } else {
        L->scratch = (uint8_t *)WALK_ALIGN(mid);
        mid = L->scratch + sizeof(fx_tri_walk);
    }
    L->slots = (uint8_t *)WALK_ALIGN(mid);
    return (size_t)(mid - free0);
}

int fx__bin_close(fx_context *ctx)
{
    replay_layout L;
    if (!ctx->arena_pool)
        return 1; /* nothing recorded: empty bands */
    count_active(ctx);
    return replay_layout_of(ctx, &L) <= ctx->arena_pool - ctx->arena_used;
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

/* The rows [*row0, *row1) a triangle's pixel centres can cover (before the frame's clip). */
static FX_INLINE void tri_rows(const fx_raster_vertex *v0, const fx_raster_vertex *v1, const fx_raster_vertex *v2,
                               int *row0, int *row1)
{
    *row0 = fx__ceil16(min3(v0->y, v1->y, v2->y) - 8);
    *row1 = fx__ceil16(max3(v0->y, v1->y, v2->y) - 8);
}

/* Whether the state reads w, u, v (the vertices are stored with them). */
static int wide_state(const fx_context *ctx)
{
    return (ctx->key & (FX_K_CHUNK | FX_K_TEX)) != 0;
}

#if FX_HAVE_MAY_ALIAS && FX_LITTLE_ENDIAN
typedef uint32_t FX_MAY_ALIAS fx_arena_word;

/* Whether the narrow pool vertex at p holds v: the first 16 bytes of both (x, y, z, rgba)
 * compared at once as two 8-byte loads each where registers are 64 bits, else word by word
 * (the recorder's most frequent test: most vertices are hits; on Thumb-2 LDRD pairs in
 * inline assembly measured 8 K instructions a frame worse than the compiler's words). */
#if UINTPTR_MAX > 0xFFFFFFFFu
typedef uint64_t FX_MAY_ALIAS __attribute__((__aligned__(4))) fx_arena_dword;
static FX_INLINE int same_narrow(const fx_arena_word *p, const fx_raster_vertex *v)
{
    const fx_arena_dword *a = (const fx_arena_dword *)(const void *)p, *b = (const fx_arena_dword *)(const void *)v;
    return ((a[0] ^ b[0]) | (a[1] ^ b[1])) == 0;
}
#else
static FX_INLINE int same_narrow(const fx_arena_word *p, const fx_raster_vertex *v)
{
    return p[0] == (uint32_t)v->x && p[1] == (uint32_t)v->y && p[2] == v->z && p[3] == rgba_of(v);
}
#endif

/* ref = the pool reference of narrow vertex v (pool_vertex's slot, test and layout), the
 * pool start in the local pool; to full when there is no room. */
#define POOL_NARROW(v, ref)                                                                     \
    do {                                                                                        \
        fx_arena_word *slot_ = (fx_arena_word *)(void *)arena + (((uintptr_t)(v) >> 4) & (DEDUPE_SLOTS - 1)), *p_; \
        const uint32_t e_ = *slot_;                                                             \
        p_ = (fx_arena_word *)(void *)(arena + (size_t)e_ * 4u);                                \
        if (same_narrow(p_, (v))) {                                                             \
            (ref) = e_;                                                                         \
            break;                                                                              \
        }                                                                                       \
        if (pool - used < 16u)                                                                  \
            goto full;                                                                          \
        pool -= 16u;                                                                            \
        p_ = (fx_arena_word *)(void *)(arena + pool);                                           \
        p_[0] = (uint32_t)(v)->x, p_[1] = (uint32_t)(v)->y, p_[2] = (v)->z, p_[3] = rgba_of(v); \
        (ref) = (unsigned)(pool / 4u);                                                          \
        *slot_ = (uint32_t)(ref);                                                               \
    } while (0)

/* append_prim for a triangle of narrow vertices, row0 < row1 inside the frame, the state
 * recorded (ctx->bin_fast): the same records and pool, the record written as three words
 * (little-endian: kind REC_TRI, size and next 0; row1 and v[0]; v[1] and v[2]). */
static FX_INLINE int append_tri_narrow(fx_context *ctx, const fx_raster_vertex *v0, const fx_raster_vertex *v1,
                                       const fx_raster_vertex *v2, int row0, int row1)
{
    size_t used, pool;
    unsigned r0, r1, r2, ref, b0, b1;
    uint16_t *bands, *tails;
    uint8_t *arena;
    fx_arena_word *r;
    arena = ctx->arena;
    used = ctx->arena_used;
    pool = ctx->arena_pool;
    POOL_NARROW(v0, r0);
    POOL_NARROW(v1, r1);
    POOL_NARROW(v2, r2);
    if (pool - used < sizeof(rec_prim))
        goto full;
    ctx->arena_pool = pool;
    ref = (unsigned)(used / 4u);
    r = (fx_arena_word *)(void *)(arena + used);
    r[0] = REC_TRI;
    r[1] = (uint32_t)row1 | (uint32_t)r0 << 16;
    r[2] = (uint32_t)r1 | (uint32_t)r2 << 16;
    ctx->arena_used = used + sizeof(rec_prim);
    b0 = (unsigned)band_of(ctx, row0);
    b1 = (unsigned)band_of(ctx, row1 - 1) + 1u;
    tails = (uint16_t *)(void *)(arena + BANDS_AT); /* band_array(ctx, 0) */
    {
        const unsigned nb = ctx->bin_bands;
        tails[nb + b0]++; /* the counts (append_prim) */
        if (b1 < nb)
            tails[nb + b1]--;
        bands = tails + 2 * nb; /* the heads */
    }
    if (tails[b0])
        ((rec_prim *)(void *)(arena + (size_t)tails[b0] * 4u))->next = (uint16_t)ref;
    else
        bands[b0] = (uint16_t)ref;
    tails[b0] = (uint16_t)ref;
    return 1;
full:
    ctx->arena_pool = pool;
    return 0;
}
#undef POOL_NARROW
typedef char fx__rec_prim_is_three_words[sizeof(rec_prim) == 12 && offsetof(rec_prim, row1) == 4 &&
                                         offsetof(rec_prim, v) == 6 && offsetof(rec_prim, next) == 2 ? 1 : -1];
#endif

/* The wide copy of append_prim for a triangle (out of line: the narrow one is the hot one). */
static FX_NOINLINE int append_tri_wide(fx_context *ctx, const fx_raster_vertex *v0, const fx_raster_vertex *v1,
                                       const fx_raster_vertex *v2, int row0, int row1)
{
    const fx_raster_vertex *v[3];
    v[0] = v0, v[1] = v1, v[2] = v2;
    return append_prim(ctx, REC_TRI, 0, row0, row1, v, 3, 1);
}

#if FX_HAVE_MAY_ALIAS && FX_LITTLE_ENDIAN
/* A triangle in a narrow state already recorded (ctx->bin_fast); 0 when the arena is full. */
static FX_INLINE int narrow_triangle(fx_context *ctx, const fx_raster_vertex *v0, const fx_raster_vertex *v1,
                                     const fx_raster_vertex *v2)
{
    int r0, r1;
    tri_rows(v0, v1, v2, &r0, &r1);
    r0 = r0 < 0 ? 0 : r0;
    r1 = r1 > ctx->height ? ctx->height : r1;
    if (r0 >= r1)
        return 1; /* touches no row of the frame: nothing to keep */
    return append_tri_narrow(ctx, v0, v1, v2, r0, r1);
}
#endif

static FX_INLINE int bin_triangle(fx_context *ctx, const fx_raster_vertex *v0, const fx_raster_vertex *v1,
                                  const fx_raster_vertex *v2)
{
    /* one copy per vertex size: the narrow one (plain Gouraud) is the hot one */
    if (wide_state(ctx)) {
        int r0, r1;
        tri_rows(v0, v1, v2, &r0, &r1);
        return append_tri_wide(ctx, v0, v1, v2, r0, r1);
    }
#if FX_HAVE_MAY_ALIAS && FX_LITTLE_ENDIAN
    /* the first narrow triangle since the state changed: its state record, then the fast
     * path for the triangles after it */
    if (!ctx->arena_pool || (ctx->bin_state_dirty && !append_state(ctx)))
        return 0;
    ctx->bin_fast = 1;
    return narrow_triangle(ctx, v0, v1, v2);
#else
    {
        const fx_raster_vertex *v[3];
        int r0, r1;
        v[0] = v0, v[1] = v1, v[2] = v2;
        tri_rows(v0, v1, v2, &r0, &r1);
        return append_prim(ctx, REC_TRI, 0, r0, r1, v, 3, 0);
    }
#endif
}

void fx__bin_triangle(fx_context *ctx, const fx_raster_vertex *v0, const fx_raster_vertex *v1,
                      const fx_raster_vertex *v2)
{
    int kept;
#if FX_HAVE_MAY_ALIAS && FX_LITTLE_ENDIAN
    if (ctx->bin_fast)
        kept = narrow_triangle(ctx, v0, v1, v2);
    else
#endif
        kept = ctx->arena_full || bin_triangle(ctx, v0, v1, v2);
    if (!kept)
        fx__bin_full(ctx);
}

void fx__bin_full(fx_context *ctx)
{
    ctx->arena_full = 1;
    ctx->bin_fast = 0;
    ctx->status = FX_ERR_ARENA_FULL;
}

int fx__bin_line(fx_context *ctx, const fx_raster_vertex *v0, const fx_raster_vertex *v1)
{
    const fx_raster_vertex *v[2];
    int32_t y0 = v0->y < v1->y ? v0->y : v1->y, y1 = v0->y < v1->y ? v1->y : v0->y;
    v[0] = v0, v[1] = v1;
    return append_prim(ctx, REC_LINE, 0, y0 >> 4, (y1 >> 4) + 1, v, 2, wide_state(ctx));
}

int fx__bin_point(fx_context *ctx, const fx_raster_vertex *v, int size)
{
    int half = size * 8;
    return append_prim(ctx, REC_POINT, size, fx__ceil16(v->y - half - 8), fx__ceil16(v->y + half - 8), &v, 1,
                       wide_state(ctx));
}

typedef fx_bin_active active;
typedef fx_bin_replay replay;

/* Makes the state record in force at primitive `ref` the context's. */
static void state_for(replay *R, unsigned ref)
{
    fx_context *ctx = R->ctx;
    unsigned at = R->state_at;
    uint16_t nx16;
    for (;;) {
        uint16_t nx;
        memcpy(&nx, at_ref(ctx, at) + offsetof(rec_state, next), 2);
        if (!nx || nx > ref)
            break;
        at = nx;
    }
    R->state_at = at;
    memcpy(&nx16, at_ref(ctx, at) + offsetof(rec_state, next), 2);
    R->state_next = nx16 ? nx16 : NO_SLOT;
    if (at != R->state_applied) {
        rec_state s;
        memcpy(&s, at_ref(ctx, at), sizeof s);
        binding_restore(ctx, &s.binding);
        (void)fx_set_state(ctx, &s.state);
        R->state_applied = at;
    }
}

/* Draws primitive e in the current band. Returns whether it has rows in the next band;
 * e->slot then holds its set-up, if a slot was free. */
/* track: the context keeps the rows drawn (fx_frame_track_rows); a constant of each of
 * the two copies of the band loop below, so an untracked frame tests nothing per primitive. */
static FX_INLINE int draw(replay *R, active *e, const int track)
{
    fx_context *ctx = R->ctx;
    const rec_prim *r;
    fx_raster_vertex *const v = R->v;
    int keep, wide;
    if (e->rec > R->state_next) /* a state record lies between: the chain decides */
        state_for(R, e->rec);
    if (e->slot != NO_SLOT) {
        /* a triangle set up in an earlier band: walk on from the band's first row */
        fx_tri_walk *W = &R->slots[e->slot];
        keep = W->bottom > ctx->band_y1;
        if (track)
            fx__touch_rows(ctx, ctx->band_y0, W->bottom);
        fx__tri_walk(ctx, W);
        if (!keep) {
            W->S.yend = (int32_t)R->free_slot; /* done: the slot is free again */
            R->free_slot = e->slot;
        }
        return keep;
    }
    r = (const rec_prim *)(const void *)at_ref(ctx, e->rec);
    keep = r->row1 > ctx->band_y1;
    wide = (r->kind & REC_WIDE) != 0;
    switch (r->kind & ~REC_WIDE) {
    case REC_TRI: {
        const unsigned slot = keep ? R->free_slot : NO_SLOT;
        const fx_raster_vertex *a = pool_at(ctx, r->v[0]), *b = pool_at(ctx, r->v[1]), *c = pool_at(ctx, r->v[2]);
        fx_tri_walk *W = slot == NO_SLOT ? R->scratch : &R->slots[slot];
        if (slot != NO_SLOT)
            R->free_slot = (unsigned)W->S.yend; /* taken (set up over below) */
        if (!fx__tri_setup(ctx, a, b, c, fx__area2(a, b, c), W)) {
            if (slot != NO_SLOT) {
                W->S.yend = (int32_t)R->free_slot; /* back to the free list */
                R->free_slot = slot;
            }
            return 0; /* off the target's columns: no band draws it */
        }
        e->slot = (uint16_t)slot;
        if (track)
            fx__touch_rows(ctx, W->S.y, W->bottom);
        fx__tri_walk(ctx, W);
        return keep;
    }
    case REC_LINE:
        pool_load(ctx, r->v[0], wide, &v[0]);
        pool_load(ctx, r->v[1], wide, &v[1]);
        if (track)
            fx__touch_line(ctx, &v[0], &v[1]);
        fx__draw_line(ctx, &v[0], &v[1]);
        return keep;
    default:
        pool_load(ctx, r->v[0], wide, &v[0]);
        if (track)
            fx__touch_point(ctx, &v[0], r->size);
        fx__draw_point(ctx, &v[0], r->size);
        return keep;
    }
}

void fx__bin_replay_begin(fx_context *ctx, fx_bin_replay *R)
{
    uint8_t *free_end = ctx->arena + ctx->arena_pool;
    unsigned nslots;
    uintptr_t p;
    replay_layout L;
    R->ctx = ctx;
    R->app_state = ctx->state;
    binding_save(ctx, &R->app_binding);
    R->heads = ctx->arena_pool ? band_array(ctx, 2) : NULL; /* NULL: no records */
    (void)replay_layout_of(ctx, &L); /* (fits: fx__bin_close checked it) */
    R->cur = (active *)(void *)L.lists;
    R->next = R->cur + ctx->bin_max_active;
    R->ncur = 0;
    R->scratch = (fx_tri_walk *)(void *)L.scratch;
    p = (uintptr_t)L.slots;
    R->slots = (fx_tri_walk *)p;
    nslots = p < (uintptr_t)free_end ? (unsigned)(((uintptr_t)free_end - p) / sizeof(fx_tri_walk)) : 0;
    if (nslots > NO_SLOT)
        nslots = NO_SLOT;
    R->free_slot = NO_SLOT;
    while (nslots-- > 0) {
        R->slots[nslots].S.yend = (int32_t)R->free_slot;
        R->free_slot = nslots;
    }
    R->state_applied = 0;
    memset(R->v, 0, sizeof R->v);
}

/* One band of the replay (fx__bin_replay_band), with or without keeping rows. */
static FX_INLINE void replay_band(fx_bin_replay *R, const int track)
{
    fx_context *ctx = R->ctx;
    /* the bucket's end is a reference above every record (they lie below 2^16 - 1) */
    unsigned bucket = R->heads && R->heads[ctx->band] ? R->heads[ctx->band] : NO_SLOT, i = 0, n = 0;
    active *t;
    R->state_at = ctx->bin_first_state;
    R->state_next = 0; /* look the chain up at the first primitive */
    for (;;) {
        active e;
        if (i < R->ncur && R->cur[i].rec < bucket) {
            e = R->cur[i++];
        } else if (bucket != NO_SLOT) {
            const unsigned nx = ((const rec_prim *)(const void *)at_ref(ctx, bucket))->next;
            e.rec = (uint16_t)bucket, e.slot = NO_SLOT;
            bucket = nx ? nx : NO_SLOT;
        } else {
            break;
        }
        if (draw(R, &e, track))
            R->next[n++] = e;
    }
    t = R->cur, R->cur = R->next, R->next = t;
    R->ncur = n;
}

void fx__bin_replay_band(fx_bin_replay *R)
{
    if (R->ctx->track_rows)
        replay_band(R, 1);
    else
        replay_band(R, 0);
}

void fx__bin_replay_end(fx_bin_replay *R)
{
    fx_context *ctx = R->ctx;
    binding_restore(ctx, &R->app_binding);
    (void)fx_set_state(ctx, &R->app_state);
}

size_t fx_context_arena_used(const fx_context *ctx)
{
    size_t top, kept;
    if (!ctx->arena_pool)
        return 0;
    /* records and vertices, and what the replay needs beside them when it fitted (a frame
     * that fell back uses no more than the arena either) */
    top = arena_top(ctx);
    kept = ctx->arena_used + (top - ctx->arena_pool);
    {
        replay_layout L;
        const size_t replay = replay_layout_of(ctx, &L);
        return kept + replay <= top ? kept + replay : kept;
    }
}

#else

size_t fx_context_arena_used(const fx_context *ctx)
{
    (void)ctx;
    return 0;
}

#endif
