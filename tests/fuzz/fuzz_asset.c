/*
 * fuzz_asset.c — libFuzzer target for fx_asset_open (build: clang -fsanitize=fuzzer,
 * address,undefined; `make fuzz`, and tests/checks/asset_fuzz.sh runs it briefly).
 *
 * Each input is opened twice: as it is (almost every mutation then fails the CRC), and with
 * its CRC recomputed, so the mutations reach the structural checks behind the CRC. When an
 * input is accepted, every view is taken and every byte its pointers and counts reach is
 * read, so a check that let a bad offset through shows up as an ASan report here.
 */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "fixel/fx_asset.h"
#include "fixel/fx_crc32.h"

static volatile uint32_t sink;

static void touch(const void *p, size_t n)
{
    const uint8_t *b = (const uint8_t *)p;
    uint32_t s = 0;
    size_t i;
    for (i = 0; i < n; i++)
        s += b[i];
    sink += s;
}

static void walk(const fx_asset *a)
{
    uint32_t i, l;
    for (i = 0; i < fx_asset_count(a, FX_ASSET_PRIMITIVES); i++) {
        fx_asset_primitive_view p;
        fx_asset_primitive(a, i, &p);
        touch(p.positions, (size_t)p.vertex_count * 6u);
        if (p.normals)
            touch(p.normals, (size_t)p.vertex_count * ((p.attributes & FX_ASSET_ATTR_NORMAL_OCT) ? 2u : 4u));
        if (p.uv0)
            touch(p.uv0, (size_t)p.vertex_count * 4u);
        if (p.colors0)
            touch(p.colors0, (size_t)p.vertex_count * 4u);
        if (p.joints0)
            touch(p.joints0, (size_t)p.vertex_count * 4u);
        if (p.weights0)
            touch(p.weights0, (size_t)p.vertex_count * 4u);
        touch(p.indices16 ? (const void *)p.indices16 : (const void *)p.indices32,
              (size_t)p.index_count * p.index_size);
        for (l = 0; l < p.index_count; l++)
            if (fx_asset_index(&p, l) >= p.vertex_count)
                abort(); /* the loader promised every index is in range */
        for (l = 0; l < p.target_count; l++) {
            fx_asset_morph_view m;
            fx_asset_morph_target(a, p.first_target + l, &m);
            if (m.positions)
                touch(m.positions, (size_t)p.vertex_count * 6u);
            if (m.normals)
                touch(m.normals, (size_t)p.vertex_count * 4u);
        }
    }
    for (i = 0; i < fx_asset_count(a, FX_ASSET_MESHES); i++) {
        fx_asset_mesh_view m;
        fx_asset_primitive_view p;
        fx_asset_mesh(a, i, &m);
        for (l = 0; l < m.primitive_count; l++)
            if (fx_asset_primitive(a, m.first_primitive + l, &p) != FX_ASSET_OK)
                abort();
        if (m.name)
            touch(m.name, strlen(m.name));
        if (fx_asset_primitive(a, m.first_primitive, &p) == FX_ASSET_OK && p.vertex_count)
            sink += (uint32_t)fx_asset_position(&m, &p, p.vertex_count - 1u).x;
    }
    for (i = 0; i < fx_asset_count(a, FX_ASSET_TEXTURES); i++) {
        fx_asset_texture_view t;
        fx_asset_texture(a, i, &t);
        for (l = 0; l < t.level_count; l++)
            touch(t.levels[l], fx_asset_texture_level_bytes(&t, l, NULL, NULL));
    }
    for (i = 0; i < fx_asset_count(a, FX_ASSET_PALETTES); i++) {
        fx_asset_palette_view p;
        fx_asset_palette(a, i, &p);
        touch(p.rgb, 3u * p.count);
    }
    for (i = 0; i < fx_asset_count(a, FX_ASSET_COLORMAPS); i++) {
        fx_asset_colormap_view c;
        fx_asset_colormap(a, i, &c);
        touch(c.data, 256u * c.rows);
    }
    for (i = 0; i < fx_asset_count(a, FX_ASSET_BLEND_TABLES); i++) {
        fx_asset_blend_view b;
        fx_asset_blend_table(a, i, &b);
        touch(b.data, 65536u);
    }
    for (i = 0; i < fx_asset_count(a, FX_ASSET_SKINS); i++) {
        fx_asset_skin_view s;
        fx_mat4 m;
        fx_asset_skin(a, i, &s);
        touch(s.joints, 2u * s.joint_count);
        for (l = 0; l < s.joint_count; l++)
            fx_asset_skin_inverse_bind(&s, l, &m);
        sink += (uint32_t)m.m[12];
    }
    for (i = 0; i < fx_asset_count(a, FX_ASSET_ANIMATIONS); i++) {
        fx_asset_animation_view an;
        fx_asset_animation(a, i, &an);
        for (l = 0; l < an.channel_count; l++) {
            fx_asset_channel_view c;
            fx_asset_sampler_view s;
            if (fx_asset_channel(a, i, l, &c) != FX_ASSET_OK ||
                fx_asset_sampler(a, c.sampler, &s) != FX_ASSET_OK)
                abort();
            touch(s.times, 4u * (size_t)s.key_count);
            touch(s.values, 4u * (size_t)s.key_count * s.components *
                                (s.interpolation == FX_ASSET_INTERP_CUBICSPLINE ? 3u : 1u));
        }
    }
    for (i = 0; i < fx_asset_count(a, FX_ASSET_NODES); i++) {
        fx_asset_node_view n;
        fx_asset_node(a, i, &n);
        if (n.parent != FX_ASSET_NONE16 && n.parent >= i)
            abort();
        if (n.name)
            touch(n.name, strlen(n.name));
    }
    sink += fx_asset_ram_bytes(a, 16);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    /* A private, exactly sized, aligned copy: ASan then flags any read past the end. */
    uint8_t *buf = (uint8_t *)malloc(size ? size : 1u);
    fx_asset a;
    if (!buf)
        return 0;
    if (size)
        memcpy(buf, data, size);
    if (fx_asset_open(buf, size, &a) == FX_ASSET_OK) {
        walk(&a);
#ifdef FXA_FUZZ_SELFTEST
        /* The check's self-test: a planted read past the buffer must be reported. */
        sink += buf[size];
#endif
    }
    if (size >= 16) {
        uint32_t total = (uint32_t)buf[12] | ((uint32_t)buf[13] << 8) | ((uint32_t)buf[14] << 16) |
                         ((uint32_t)buf[15] << 24);
        if (total >= 12 && total <= size) {
            uint32_t crc = fx_crc32(fx_crc32(0, buf, 8), buf + 12, total - 12u);
            memcpy(buf + 8, &crc, 4); /* little-endian host */
            if (fx_asset_open(buf, size, &a) == FX_ASSET_OK)
                walk(&a);
        }
    }
    (void)fx_asset_strerror(fx_asset_open_flags(buf, size, FX_ASSET_OPEN_SKIP_CRC, &a));
    free(buf);
    return 0;
}
