/*
 * fixel-asset-check FILE [--skip-crc] — runs the board's loader (fx_asset_open) on a file
 * and prints its verdict and what the asset holds, one `key value` per line:
 *
 *   status 0 ok
 *   version 1.0
 *   size 1234
 *   meshes 1 ... cameras 1
 *   triangles 12  vertices 8  joints 2
 *   ram 1480
 *
 * Exit status: 0 if the asset is valid; 1 if the loader rejects it (the status line then
 * holds the error code and text, and stderr has it as one `error:` line) or the file cannot be
 * read; 2 for usage errors (sim/common/fx_cli.h). Used by tests/python/test_fxa.py.
 */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fixel/fx_asset.h"
#include "fx_cli.h"

static const char *const kind_names[FX_ASSET_KIND_COUNT] = {
    "strings_bytes", "vertex_bytes", "image_bytes", "anim_bytes", "meshes", "primitives",
    "morph_targets", "materials", "textures", "palettes", "colormaps", "blend_tables",
    "nodes", "skins", "animations", "channels", "samplers", "cameras",
};

/* Triangles a primitive draws (0 for points and lines). */
static unsigned long triangles_of(const fx_asset_primitive_view *p)
{
    unsigned long n = p->index_size ? p->index_count : p->vertex_count;
    if (p->mode == FX_ASSET_MODE_TRIANGLES)
        return n / 3;
    if (p->mode == FX_ASSET_MODE_TRIANGLE_STRIP || p->mode == FX_ASSET_MODE_TRIANGLE_FAN)
        return n >= 3 ? n - 2 : 0;
    return 0;
}

static const char usage_text[] =
    "usage: fixel-asset-check [--skip-crc] FILE.fxa\n"
    "Runs the board's loader (fx_asset_open) on FILE and prints its verdict and what the asset\n"
    "holds, one `key value` per line (status, version, size, crc32, counts per kind, triangles,\n"
    "vertices, joints, textures, nodes, ram). Exit status 1 when the loader refuses the file.\n"
    "\n"
    "  --skip-crc   do not check the CRC-32 (FX_ASSET_OPEN_SKIP_CRC)\n"
    "  --help       this text\n"
    "  --version    the version\n";

enum { OPT_SKIP_CRC = FX_CLI_OPT };

int main(int argc, char **argv)
{
    static const struct option opts[] = {{"skip-crc", no_argument, NULL, OPT_SKIP_CRC}, FX_CLI_STANDARD_OPTIONS};
    const char *path;
    unsigned flags = 0;
    int i;
    fx_cli_init("fixel-asset-check", usage_text);
    while ((i = fx_cli_getopt(argc, argv, opts)) != -1)
        if (i == OPT_SKIP_CRC)
            flags |= FX_ASSET_OPEN_SKIP_CRC;
    if (optind == argc)
        fx_cli_usage_error("no input file");
    if (argc - optind > 1)
        fx_cli_usage_error("more than one input file ('%s' and '%s')", argv[optind], argv[optind + 1]);
    path = argv[optind];
    FILE *f = fopen(path, "rb");
    if (!f)
        fx_cli_fail("%s: cannot open: %s", path, strerror(errno));
    long size = fseek(f, 0, SEEK_END) == 0 ? ftell(f) : -1;
    if (size < 0 || fseek(f, 0, SEEK_SET) != 0)
        fx_cli_fail("%s: cannot read: %s", path, strerror(errno));
    /* malloc'd memory is aligned for any type, so the 4-byte rule holds. */
    unsigned char *data = malloc(size > 0 ? (size_t)size : 1u);
    if (!data)
        fx_cli_fail("%s: out of memory for %ld bytes", path, size);
    if (size > 0 && fread(data, 1, (size_t)size, f) != (size_t)size)
        fx_cli_fail("%s: cannot read: %s", path, ferror(f) ? strerror(errno) : "the file is shorter than its size");
    fclose(f);

    fx_asset a;
    fx_asset_status st = fx_asset_open_flags(data, (size_t)size, flags, &a);
    printf("status %d %s\n", (int)st, fx_asset_strerror(st));
    if (st != FX_ASSET_OK)
        fx_cli_fail("%s: the board's loader refuses it: %s", path, fx_asset_strerror(st));
    printf("version %u.%u\nsize %lu\ncrc32 0x%08lx\n", a.version_major, a.version_minor,
           (unsigned long)a.total_size, (unsigned long)a.crc32);
    for (i = 0; i < FX_ASSET_KIND_COUNT; i++)
        printf("%s %lu\n", kind_names[i], (unsigned long)fx_asset_count(&a, (fx_asset_kind)i));

    unsigned long tris = 0, verts = 0, joints = 0, max_verts = 0;
    uint32_t k;
    for (k = 0; k < fx_asset_count(&a, FX_ASSET_PRIMITIVES); k++) {
        fx_asset_primitive_view p;
        fx_asset_primitive(&a, k, &p);
        tris += triangles_of(&p);
        verts += p.vertex_count;
        if (p.vertex_count > max_verts)
            max_verts = p.vertex_count;
    }
    for (k = 0; k < fx_asset_count(&a, FX_ASSET_SKINS); k++) {
        fx_asset_skin_view s;
        fx_asset_skin(&a, k, &s);
        joints += s.joint_count;
    }
    printf("triangles %lu\nvertices %lu\njoints %lu\n", tris, verts, joints);
    for (k = 0; k < fx_asset_count(&a, FX_ASSET_TEXTURES); k++) {
        fx_asset_texture_view t;
        fx_asset_texture(&a, k, &t);
        printf("texture %lu %ux%u format %u levels %u\n", (unsigned long)k, (unsigned)t.width,
               (unsigned)t.height, t.format, t.level_count);
    }
    for (k = 0; k < fx_asset_count(&a, FX_ASSET_NODES); k++) {
        fx_asset_node_view n;
        fx_asset_node(&a, k, &n);
        printf("node %lu parent %d name %s\n", (unsigned long)k,
               n.parent == FX_ASSET_NONE16 ? -1 : (int)n.parent, n.name ? n.name : "-");
    }
    /* The renderer's RAM with a vertex cache of min(largest vertex count, 256) slots. */
    printf("ram %lu\n", (unsigned long)fx_asset_ram_bytes(&a, (uint32_t)(max_verts < 256 ? max_verts : 256)));
    printf("sizeof_asset %lu\n", (unsigned long)sizeof(fx_asset));
    free(data);
    return 0;
}
