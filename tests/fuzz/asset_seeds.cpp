// fixel-asset-seeds DIR — writes the fuzz seed corpus for fuzz_asset: the loader tests'
// sample model (with and without its blend table), an empty asset, a minimal triangle, the .fxa 1.1 sample, and
// a few near-misses (each one rule broken), all built by tests/unit/test_asset_builder.h.
#include <cstdio>
#include <string>

#include "fx_cli.h"
#include "unit/test_asset_builder.h"

using namespace fxa_test;

static bool write(const std::string &dir, const std::string &name, const Bytes &b)
{
    std::string path = dir + "/" + name;
    FILE *f = std::fopen(path.c_str(), "wb");
    if (!f)
        return false;
    bool ok = std::fwrite(b.data(), 1, b.size(), f) == b.size();
    return std::fclose(f) == 0 && ok;
}

static Bytes minimal_triangle()
{
    FxaBuilder b;
    std::vector<int16_t> q = {0, 0, 0, 100, 0, 0, 0, 100, 0};
    uint32_t pos = b.blob("VTXD", q);
    Rec mesh(80), prim(48);
    mesh.u32(0, b.str("tri")).u16(4, 0).u16(6, 1);
    for (int k = 0; k < 3; k++)
        mesh.i32(20 + 4 * k, 1);
    mesh.i32(40, 1).i32(44, 1).i32(60, 100).i32(64, 100);
    prim.u8(0, 4).u8(1, 0).u16(2, 1).u16(4, NONE16).u32(8, 3).u32(12, 0).u32(16, pos);
    for (int f = 20; f <= 40; f += 4)
        prim.u32(f, NONE32);
    b.records("MESH", {mesh}, 80);
    b.records("PRIM", {prim}, 48);
    Rec node(56);
    node.u32(0, NONE32).u16(4, NONE16).u16(6, 0).u16(8, NONE16).u16(10, NONE16).i32(36, 65536)
        .i32(40, 65536).i32(44, 65536).i32(48, 65536);
    b.records("NODE", {node}, 56);
    return b.build();
}

static const char usage_text[] =
    "usage: fixel-asset-seeds DIR\n"
    "Writes the seed corpus of the .fxa loader's fuzzer (tests/fuzz/fuzz_asset.c) into DIR,\n"
    "which is created.\n"
    "\n"
    "  --help       this text\n"
    "  --version    the version\n";

int main(int argc, char **argv)
{
    static const struct option opts[] = {FX_CLI_STANDARD_OPTIONS};
    fx_cli_init("fixel-asset-seeds", usage_text);
    while (fx_cli_getopt(argc, argv, opts) != -1) {
    }
    if (argc - optind != 1)
        fx_cli_usage_error(optind == argc ? "no folder given" : "more than one folder given");
    std::string dir = argv[optind];
    fx_cli_make_dir(dir.c_str());
    SampleSpec small;
    small.blend_table = false;
    Bytes s = sample_image(nullptr, small);
    bool ok = write(dir, "sample_small.fxa", s) && write(dir, "sample.fxa", sample_image()) &&
              write(dir, "empty.fxa", FxaBuilder().build()) &&
              write(dir, "triangle.fxa", minimal_triangle()) &&
              write(dir, "sample_v11.fxa", sample_v11_image()) &&
              write(dir, "bad_index.fxa", patched_blob(s, "VTXD", get(s, record_pos(s, "PRIM", 0) + 40, 4), 9, 2)) &&
              write(dir, "bad_parent.fxa", patched(s, "NODE", 1, 4, 1, 2)) &&
              write(dir, "bad_texture.fxa", patched(s, "TEXR", 0, 5, 11, 1)) &&
              write(dir, "bad_crc.fxa", [&] { Bytes c = s; c[9] ^= 0x40; return c; }());
    if (!ok)
        fx_cli_fail("%s: cannot write the seeds", dir.c_str());
    return 0;
}
