// test_asset_builder.h — a small .fxa writer for the loader's tests and the fuzz seeds,
// written from docs/asset-format.md independently of host_tools/fixel/fxa.py (the pytest
// round trip checks that one against the C loader too).
//
// FxaBuilder collects blobs and record sections and lays them out like the spec says
// (32-byte header, 24-byte entries, 16-aligned sections, CRC over [0,8) + [12,total)).
// Image helpers patch a built image (a field of record i of a section, a blob byte) and
// recompute the CRC, so each rejection test changes exactly one thing.
#ifndef FIXEL_TEST_ASSET_BUILDER_H
#define FIXEL_TEST_ASSET_BUILDER_H

#include <cstdint>
#include <cstring>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "fixel/fx_crc32.h"

namespace fxa_test {

using Bytes = std::vector<uint8_t>;
constexpr uint32_t NONE32 = 0xFFFFFFFFu;
constexpr uint16_t NONE16 = 0xFFFFu;

inline void put(Bytes &b, size_t at, uint64_t v, int width)
{
    if (b.size() < at + width)
        b.resize(at + width);
    for (int i = 0; i < width; i++)
        b[at + i] = uint8_t(v >> (8 * i));
}
inline uint64_t get(const Bytes &b, size_t at, int width)
{
    uint64_t v = 0;
    for (int i = 0; i < width; i++)
        v |= uint64_t(b[at + i]) << (8 * i);
    return v;
}

// One record under construction: fixed size, fields written at spec offsets.
struct Rec {
    Bytes b;
    explicit Rec(size_t size) : b(size, 0) {}
    Rec &u8(size_t at, uint32_t v) { put(b, at, v, 1); return *this; }
    Rec &u16(size_t at, uint32_t v) { put(b, at, v, 2); return *this; }
    Rec &u32(size_t at, uint32_t v) { put(b, at, v, 4); return *this; }
    Rec &i32(size_t at, int32_t v) { put(b, at, uint32_t(v), 4); return *this; }
};

struct Section {
    std::string type;
    Bytes data;
    uint32_t count = 0, item = 1;
    uint16_t align = 16, flags = 0;
};

struct FxaBuilder {
    uint16_t major = 1, minor = 0;
    uint16_t header_size = 32, entry_size = 24;
    std::map<std::string, Bytes> blobs;
    std::vector<Section> sections; // record sections and extras, in order
    std::map<std::string, uint32_t> strings;

    uint32_t str(const std::string &s)
    {
        Bytes &t = blobs["STRS"];
        if (t.empty())
            t.push_back(0);
        auto it = strings.find(s);
        if (it != strings.end())
            return it->second;
        uint32_t off = s.empty() ? 0 : uint32_t(t.size());
        if (!s.empty()) {
            t.insert(t.end(), s.begin(), s.end());
            t.push_back(0);
        }
        strings[s] = off;
        return off;
    }
    uint32_t blob(const std::string &type, const void *data, size_t n)
    {
        Bytes &t = blobs[type];
        while (t.size() % 4)
            t.push_back(0);
        uint32_t off = uint32_t(t.size());
        const uint8_t *p = static_cast<const uint8_t *>(data);
        t.insert(t.end(), p, p + n);
        return off;
    }
    template <class T> uint32_t blob(const std::string &type, const std::vector<T> &v)
    {
        return blob(type, v.data(), v.size() * sizeof(T));
    }
    void records(const std::string &type, const std::vector<Rec> &recs, uint32_t item)
    {
        Section s;
        s.type = type;
        s.count = uint32_t(recs.size());
        s.item = item;
        for (const Rec &r : recs) {
            Bytes rb = r.b;
            rb.resize(item, 0);
            s.data.insert(s.data.end(), rb.begin(), rb.end());
        }
        sections.push_back(s);
    }

    Bytes build() const
    {
        std::vector<Section> all;
        for (const char *t : {"STRS", "VTXD", "IMGD", "ANMD"}) {
            auto it = blobs.find(t);
            if (it != blobs.end() && !it->second.empty()) {
                Section s;
                s.type = t;
                s.data = it->second;
                s.count = uint32_t(s.data.size());
                all.push_back(s);
            }
        }
        all.insert(all.end(), sections.begin(), sections.end());
        Bytes img(header_size + entry_size * all.size(), 0);
        std::memcpy(img.data(), "FXAS", 4);
        put(img, 4, major, 2);
        put(img, 6, minor, 2);
        put(img, 16, header_size, 2);
        put(img, 18, all.size(), 2);
        put(img, 20, entry_size, 2);
        for (size_t i = 0; i < all.size(); i++) {
            const Section &s = all[i];
            size_t pos = (img.size() + s.align - 1) / s.align * s.align;
            img.resize(pos, 0);
            img.insert(img.end(), s.data.begin(), s.data.end());
            size_t e = header_size + i * entry_size;
            std::memcpy(&img[e], s.type.data(), 4);
            put(img, e + 4, pos, 4);
            put(img, e + 8, s.data.size(), 4);
            put(img, e + 12, s.count, 4);
            put(img, e + 16, s.item, 2);
            put(img, e + 18, s.align, 2);
            put(img, e + 20, s.flags, 2);
        }
        put(img, 12, img.size(), 4);
        fix_crc(img);
        return img;
    }

    static void fix_crc(Bytes &img)
    {
        uint32_t total = uint32_t(get(img, 12, 4));
        if (total > img.size() || total < 12)
            total = uint32_t(img.size());
        uint32_t crc = fx_crc32(0, img.data(), 8);
        crc = fx_crc32(crc, img.data() + 12, total - 12);
        put(img, 8, crc, 4);
    }
};

// Where things are in a built image.
inline size_t entry_pos(const Bytes &img, const std::string &type)
{
    uint32_t hsize = uint32_t(get(img, 16, 2)), n = uint32_t(get(img, 18, 2)), es = uint32_t(get(img, 20, 2));
    for (uint32_t i = 0; i < n; i++)
        if (std::memcmp(&img[hsize + i * es], type.data(), 4) == 0)
            return hsize + i * es;
    throw std::runtime_error("no section " + type);
}
inline size_t section_pos(const Bytes &img, const std::string &type)
{
    return size_t(get(img, entry_pos(img, type) + 4, 4));
}
inline size_t record_pos(const Bytes &img, const std::string &type, uint32_t i)
{
    size_t e = entry_pos(img, type);
    return size_t(get(img, e + 4, 4)) + size_t(i) * size_t(get(img, e + 16, 2));
}
// Patch field `at` (width bytes) of record i of section type and refresh the CRC.
inline Bytes patched(Bytes img, const std::string &type, uint32_t i, size_t at, uint64_t v, int width)
{
    put(img, record_pos(img, type, i) + at, v, width);
    FxaBuilder::fix_crc(img);
    return img;
}
// Patch a byte range of a blob at offset `at` and refresh the CRC.
inline Bytes patched_blob(Bytes img, const std::string &type, size_t at, uint64_t v, int width)
{
    put(img, section_pos(img, type) + at, v, width);
    FxaBuilder::fix_crc(img);
    return img;
}
// Patch a field of a section table entry (4 offset, 8 size, 12 count, 16 item, 18 align, 20 flags).
inline Bytes patched_entry(Bytes img, const std::string &type, size_t at, uint64_t v, int width)
{
    put(img, entry_pos(img, type) + at, v, width);
    FxaBuilder::fix_crc(img);
    return img;
}

// ---- the sample model: every section kind, small, valid ----------------------------------
// Mesh 0 "arm": primitive 0 indexed u16 TRIANGLES with all attributes (4 vertices, 2
// triangles, skinned, one morph target), primitive 1 indexed u32 LINE_STRIP (positions only).
// Materials: 0 textured (RGB565 4x2, 3 levels) MASK, 1 with the I4 texture and colour map.
// Palette of 16, colour map 4 rows, blend table. Nodes: root (mesh, skin), bone1, bone2.
// Skin: 2 joints (bone1, bone2) with inverse bind matrices. Animation "wave": rotation of
// bone1 LINEAR (3 keys), translation of bone2 STEP (2 keys), weights of root CUBICSPLINE.
// Camera: perspective.
struct SampleSpec {
    // Decoded (fx32) positions of primitive 0, what the quantised ones must give back.
    int32_t pos_offset[3] = {65536, 0, -32768};
    int32_t pos_scale[3] = {2, 3, 1};
    std::vector<int16_t> q = {0, 0, 0, 1000, -2000, 300, -32768, 32767, 5, 7, 7, 7};
    std::vector<uint16_t> tri = {0, 1, 2, 2, 1, 3};
    std::vector<uint32_t> strip = {0, 2, 1, 3, 0};
    bool blend_table = true; // false: no BLND (and no 64 KiB in IMGD) for exhaustive tests
};

inline Bytes sample_image(FxaBuilder *out = nullptr, const SampleSpec &sp = SampleSpec())
{
    FxaBuilder b;
    // vertex data
    uint32_t pos = b.blob("VTXD", sp.q);
    std::vector<int8_t> nrm = {0, 127, 0, 0, 127, 0, 0, 0, 0, 0, -127, 0, 90, 90, 0, 0};
    uint32_t nrm_off = b.blob("VTXD", nrm);
    std::vector<int16_t> uv = {-32768, -32768, 32767, -32768, 0, 32767, 100, 200};
    uint32_t uv_off = b.blob("VTXD", uv);
    std::vector<uint8_t> col = {255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 128, 1, 2, 3, 4};
    uint32_t col_off = b.blob("VTXD", col);
    std::vector<uint8_t> joints = {0, 1, 0, 0, 1, 0, 0, 0, 0, 1, 1, 0, 1, 1, 1, 1};
    uint32_t j_off = b.blob("VTXD", joints);
    std::vector<uint8_t> weights = {255, 0, 0, 0, 128, 127, 0, 0, 100, 100, 55, 0, 64, 64, 64, 63};
    uint32_t w_off = b.blob("VTXD", weights);
    uint32_t idx_off = b.blob("VTXD", sp.tri);
    uint32_t strip_off = b.blob("VTXD", sp.strip);
    std::vector<int16_t> delta = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12};
    uint32_t delta_off = b.blob("VTXD", delta);

    // image data: RGB565 4x2 levels (4x2, 2x1, 1x1), I4 2x2, palette, colour map, blend
    std::vector<uint16_t> l0 = {0xF800, 0x07E0, 0x001F, 0xFFFF, 0, 1, 2, 3};
    std::vector<uint16_t> l1 = {0x1234, 0x5678};
    std::vector<uint16_t> l2 = {0x9ABC};
    uint32_t l0o = b.blob("IMGD", l0), l1o = b.blob("IMGD", l1), l2o = b.blob("IMGD", l2);
    std::vector<uint8_t> i4 = {0x21, 0xF3}; // row 0: 1, 2; row 1: 3, 15
    uint32_t i4o = b.blob("IMGD", i4);
    std::vector<uint8_t> i4l1 = {0x05};
    uint32_t i4l1o = b.blob("IMGD", i4l1);
    std::vector<uint8_t> pal(16 * 3);
    for (int i = 0; i < 48; i++)
        pal[i] = uint8_t(i * 5);
    uint32_t pal_off = b.blob("IMGD", pal);
    std::vector<uint8_t> cmap(4 * 256, 0);
    for (int r = 0; r < 4; r++)
        for (int i = 0; i < 16; i++)
            cmap[r * 256 + i] = uint8_t(i * r / 3);
    uint32_t cmap_off = b.blob("IMGD", cmap);
    uint32_t blend_off = NONE32;
    if (sp.blend_table) {
        std::vector<uint8_t> blend(65536, 0);
        for (int s = 0; s < 16; s++)
            for (int d = 0; d < 16; d++)
                blend[s * 256 + d] = uint8_t((s + d) / 2);
        blend_off = b.blob("IMGD", blend);
    }

    // animation data
    std::vector<uint16_t> skin_joints = {1, 2};
    uint32_t sj = b.blob("ANMD", skin_joints);
    std::vector<int32_t> ibm(24, 0);
    for (int j = 0; j < 2; j++) {
        ibm[12 * j + 0] = ibm[12 * j + 4] = ibm[12 * j + 8] = 65536;
        ibm[12 * j + 10] = -65536 * (j + 1); // column 3 (translation), row 1
    }
    uint32_t ibm_off = b.blob("ANMD", ibm);
    std::vector<int32_t> t_rot = {0, 32768, 65536};
    std::vector<int32_t> v_rot = {0, 0, 0, 65536, 0, 0, 46341, 46341, 0, 0, 65536, 0};
    std::vector<int32_t> t_tr = {0, 65536 + 32768};
    std::vector<int32_t> v_tr = {0, 0, 0, 65536, 131072, -65536};
    std::vector<int32_t> t_w = {0, 65536};
    std::vector<int32_t> v_w = {1, 0, 2, 3, 65536, 4};
    uint32_t tro = b.blob("ANMD", t_rot), vro = b.blob("ANMD", v_rot);
    uint32_t tto = b.blob("ANMD", t_tr), vto = b.blob("ANMD", v_tr);
    uint32_t two = b.blob("ANMD", t_w), vwo = b.blob("ANMD", v_w);

    // records
    Rec mesh(80);
    mesh.u32(0, b.str("arm")).u16(4, 0).u16(6, 2);
    for (int k = 0; k < 3; k++)
        mesh.i32(8 + 4 * k, sp.pos_offset[k]).i32(20 + 4 * k, sp.pos_scale[k]);
    mesh.i32(32, 32768).i32(36, 32768).i32(40, 1).i32(44, 1);
    for (int k = 0; k < 3; k++)
        mesh.i32(48 + 4 * k, -1000000).i32(60 + 4 * k, 1000000);
    b.records("MESH", {mesh}, 80);

    Rec p0(48), p1(48);
    p0.u8(0, 4).u8(1, 2).u16(2, 0x01 | 0x02 | 0x08 | 0x10 | 0x20 | 0x40).u16(4, 0).u32(8, 4)
        .u32(12, uint32_t(sp.tri.size())).u32(16, pos).u32(20, nrm_off).u32(24, uv_off)
        .u32(28, col_off).u32(32, j_off).u32(36, w_off).u32(40, idx_off).u16(44, 0).u16(46, 1);
    p1.u8(0, 3).u8(1, 4).u16(2, 0x01).u16(4, 1).u32(8, 4).u32(12, uint32_t(sp.strip.size()))
        .u32(16, pos).u32(20, NONE32).u32(24, NONE32).u32(28, NONE32).u32(32, NONE32)
        .u32(36, NONE32).u32(40, strip_off).u16(44, 0).u16(46, 0);
    b.records("PRIM", {p0, p1}, 48);

    Rec morph(28);
    morph.u32(0, b.str("smile")).i32(4, 16384).u32(8, delta_off).u32(12, NONE32).i32(16, 1)
        .i32(20, 2).i32(24, 4);
    b.records("MRPH", {morph}, 28);

    auto slot = [](Rec &r, size_t at, uint32_t tex, uint32_t wrap, uint32_t mag, uint32_t min) {
        r.u16(at, tex).u8(at + 2, 0).u8(at + 3, wrap).u8(at + 4, mag).u8(at + 5, min);
    };
    Rec m0(48), m1(48);
    m0.u32(0, b.str("skin")).u8(4, 255).u8(5, 200).u8(6, 100).u8(7, 255);
    slot(m0, 8, 0, 0 | (2 << 2), 1, 5);
    slot(m0, 16, NONE16, 0, 1, 5);
    slot(m0, 24, NONE16, 0, 1, 5);
    m0.u8(32, 10).u8(33, 20).u8(34, 30).u8(35, 1).u8(36, 128).u8(37, 1).u8(38, 0).u8(39, 200)
        .u16(40, NONE16).u16(42, NONE16);
    m1.u32(0, NONE32).u32(4, 0xFFFFFFFFu);
    slot(m1, 8, 1, 1 | (1 << 2), 0, 0);
    slot(m1, 16, NONE16, 0, 0, 0);
    slot(m1, 24, NONE16, 0, 0, 0);
    m1.u8(35, 2).u8(36, 0).u8(37, 2).u16(40, 0).u16(42, sp.blend_table ? 0 : NONE16);
    b.records("MATL", {m0, m1}, 48);

    Rec t0(56), t1(56);
    t0.u32(0, b.str("checker")).u8(4, 1).u8(5, 2).u8(6, 1).u8(7, 3).u16(8, NONE16);
    t0.u32(12, l0o).u32(16, l1o).u32(20, l2o);
    for (int l = 3; l < 11; l++)
        t0.u32(12 + 4 * l, NONE32);
    t1.u32(0, NONE32).u8(4, 6).u8(5, 1).u8(6, 1).u8(7, 2).u16(8, 0).u32(12, i4o).u32(16, i4l1o);
    for (int l = 2; l < 11; l++)
        t1.u32(12 + 4 * l, NONE32);
    b.records("TEXR", {t0, t1}, 56);

    Rec pl(12);
    pl.u32(0, b.str("pal16")).u16(4, 16).u32(8, pal_off);
    b.records("PALT", {pl}, 12);
    Rec cm(16);
    cm.u32(0, NONE32).u16(4, 0).u16(6, 4).u32(8, cmap_off).u8(12, 0);
    b.records("CMAP", {cm}, 16);
    Rec bl(12);
    bl.u16(0, 0).u8(2, 0).u8(3, 128).u32(4, blend_off).u32(8, b.str("half"));
    if (sp.blend_table)
        b.records("BLND", {bl}, 12);

    Rec n0(56), n1(56), n2(56);
    auto trs = [](Rec &r, int32_t tx, int32_t ty, int32_t tz) {
        r.i32(12, tx).i32(16, ty).i32(20, tz).i32(24, 0).i32(28, 0).i32(32, 0).i32(36, 65536)
            .i32(40, 65536).i32(44, 65536).i32(48, 65536);
    };
    n0.u32(0, b.str("root")).u16(4, NONE16).u16(6, 0).u16(8, 0).u16(10, NONE16);
    trs(n0, 0, 0, 0);
    n1.u32(0, b.str("bone1")).u16(4, 0).u16(6, NONE16).u16(8, NONE16).u16(10, NONE16);
    trs(n1, 0, 65536, 0);
    n2.u32(0, b.str("bone2")).u16(4, 1).u16(6, NONE16).u16(8, NONE16).u16(10, 0);
    trs(n2, 0, 131072, -5);
    b.records("NODE", {n0, n1, n2}, 56);

    Rec sk(16);
    sk.u32(0, b.str("rig")).u16(4, 2).u16(6, 1).u32(8, sj).u32(12, ibm_off);
    b.records("SKIN", {sk}, 16);

    Rec an(16);
    an.u32(0, b.str("wave")).u16(4, 0).u16(6, 3).u16(8, 0).u16(10, 3).i32(12, 65536 + 32768);
    b.records("ANIM", {an}, 16);
    Rec c0(8), c1(8), c2(8);
    c0.u16(0, 1).u8(2, 1).u16(4, 0);
    c1.u16(0, 2).u8(2, 0).u16(4, 1);
    c2.u16(0, 0).u8(2, 3).u16(4, 2);
    b.records("CHAN", {c0, c1, c2}, 8);
    Rec s0(16), s1(16), s2(16);
    s0.u8(0, 1).u8(1, 4).u32(4, 3).u32(8, tro).u32(12, vro);
    s1.u8(0, 0).u8(1, 3).u32(4, 2).u32(8, tto).u32(12, vto);
    s2.u8(0, 2).u8(1, 1).u32(4, 2).u32(8, two).u32(12, vwo);
    b.records("SAMP", {s0, s1, s2}, 16);

    Rec cam(24);
    cam.u32(0, b.str("eye")).u8(4, 0).i32(8, 68629).i32(12, 0).i32(16, 6554).i32(20, 6553600);
    b.records("CAMR", {cam}, 24);

    if (out)
        *out = b;
    return b.build();
}

constexpr uint32_t kMatl11 = 172, kPrim11 = 52; // .fxa 1.1 record sizes

// ---- a .fxa 1.1 sample: the fields 1.1 appends ------------------------------------------
// One mesh with a 4-vertex primitive holding uv0 and uv1, one 1x1 RGB565 texture, one
// material: base colour on UV1 with a transform, occlusion on UV0, metallic-roughness none.
inline Bytes sample_v11_image()
{
    FxaBuilder b;
    b.minor = 1;
    std::vector<int16_t> pos = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0};
    std::vector<int16_t> uv0 = {0, 0, 1, 0, 0, 1, 1, 1};
    std::vector<int16_t> uv1 = {5, 6, 7, 8, 9, 10, 11, 12};
    uint32_t po = b.blob("VTXD", pos.data(), pos.size() * 2);
    uint32_t u0 = b.blob("VTXD", uv0.data(), uv0.size() * 2);
    uint32_t u1 = b.blob("VTXD", uv1.data(), uv1.size() * 2);
    uint16_t texel = 0xF800;
    uint32_t to = b.blob("IMGD", &texel, 2);

    Rec mesh(80);
    mesh.u32(0, NONE32).u16(4, 0).u16(6, 1);
    for (int k = 0; k < 3; k++)
        mesh.i32(20 + 4 * k, 1).i32(60 + 4 * k, 1);
    mesh.i32(40, 1).i32(44, 1);
    b.records("MESH", {mesh}, 80);

    Rec p(kPrim11);
    p.u8(0, 0).u8(1, 0).u16(2, 0x01 | 0x08).u16(4, 0).u32(8, 4).u32(12, 0).u32(16, po)
        .u32(20, NONE32).u32(24, u0).u32(28, NONE32).u32(32, NONE32).u32(36, NONE32)
        .u32(40, NONE32).u16(44, 0).u16(46, 0).u32(48, u1);
    b.records("PRIM", {p}, kPrim11);

    Rec t(56);
    t.u32(0, NONE32).u8(4, 1).u8(5, 0).u8(6, 0).u8(7, 1).u16(8, NONE16).u32(12, to);
    for (int l = 1; l < 11; l++)
        t.u32(12 + 4 * l, NONE32);
    b.records("TEXR", {t}, 56);

    Rec m(kMatl11);
    auto slot = [&m](size_t at, uint32_t tex) { m.u16(at, tex).u8(at + 2, 0).u8(at + 3, 0).u8(at + 4, 1).u8(at + 5, 5); };
    m.u32(0, NONE32).u8(4, 255).u8(5, 255).u8(6, 255).u8(7, 255);
    slot(8, 0);        // base
    slot(16, NONE16);  // emissive
    slot(24, NONE16);  // normal
    slot(48, 0);       // occlusion
    slot(56, NONE16);  // metallic-roughness
    m.u8(36, 128).u16(40, NONE16).u16(42, NONE16);
    m.u8(64, 0x01).u8(65, 0x01).u8(66, 128).i32(68, 32768);
    for (int k = 0; k < 5; k++)
        m.i32(72 + 20 * k, 0).i32(76 + 20 * k, 0).i32(80 + 20 * k, 0).i32(84 + 20 * k, 65536).i32(88 + 20 * k, 65536);
    m.i32(72, 16384).i32(76, -8192).i32(80, 102944).i32(84, 131072).i32(88, 32768); // slot 0's transform
    b.records("MATL", {m}, kMatl11);
    return b.build();
}

} // namespace fxa_test

#endif
