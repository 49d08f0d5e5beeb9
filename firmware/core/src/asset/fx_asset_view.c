/*
 * fx_asset_view.c — zero-copy views of a validated asset: each decodes one record into a
 * small struct of scalars and const pointers into the caller's buffer (spec section 3).
 * fx_asset_open has checked everything these pointers reach, so no view checks data.
 */
#include <string.h>

#include "fixel/fx_pipeline.h"
#include "fx_asset_internal.h"
#include "fx_asset_layout.h"

/* Record i of kind, or NULL (and the view zeroed by the caller's macro) when out of range. */
static const uint8_t *record_or_null(const fx_asset *a, fx_asset_kind kind, uint32_t i)
{
    if (a == NULL || i >= a->section[kind].count)
        return NULL;
    return fxa_record(a, kind, i);
}

#define VIEW_BEGIN(kind)                                                                   \
    const uint8_t *r;                                                                      \
    if (view == NULL)                                                                      \
        return FX_ASSET_ERR_ARG;                                                           \
    memset(view, 0, sizeof *view);                                                         \
    if (a == NULL)                                                                         \
        return FX_ASSET_ERR_ARG;                                                           \
    r = record_or_null(a, kind, i);                                                        \
    if (r == NULL)                                                                         \
        return FX_ASSET_ERR_REF

static const void *vtx(const fx_asset *a, uint32_t off)
{
    return fxa_blob_ptr(a, FX_ASSET_VERTEX_DATA, off);
}

static const void *anm(const fx_asset *a, uint32_t off)
{
    return fxa_blob_ptr(a, FX_ASSET_ANIM_DATA, off);
}

static fx_vec3 vec3_at(const uint8_t *r, uint32_t off)
{
    return fx_vec3_make(fxa_i32(r, off), fxa_i32(r, off + 4u), fxa_i32(r, off + 8u));
}

fx_asset_status fx_asset_mesh(const fx_asset *a, uint32_t i, fx_asset_mesh_view *view)
{
    uint32_t k;
    VIEW_BEGIN(FX_ASSET_MESHES);
    view->name = fx_asset_name(a, fxa_u32(r, FXA_MESH_NAME));
    view->first_primitive = fxa_u16(r, FXA_MESH_FIRST_PRIM);
    view->primitive_count = fxa_u16(r, FXA_MESH_PRIM_COUNT);
    for (k = 0; k < FXA_MESH_POS_SCALE_LEN; k++) {
        view->pos_offset[k] = fxa_i32(r, FXA_MESH_POS_OFFSET + 4u * k);
        view->pos_scale[k] = fxa_i32(r, FXA_MESH_POS_SCALE + 4u * k);
    }
    for (k = 0; k < FXA_MESH_UV_SCALE_LEN; k++) {
        view->uv_offset[k] = fxa_i32(r, FXA_MESH_UV_OFFSET + 4u * k);
        view->uv_scale[k] = fxa_i32(r, FXA_MESH_UV_SCALE + 4u * k);
    }
    view->bounds_min = vec3_at(r, FXA_MESH_BOUNDS_MIN);
    view->bounds_max = vec3_at(r, FXA_MESH_BOUNDS_MAX);
    return FX_ASSET_OK;
}

fx_asset_status fx_asset_primitive(const fx_asset *a, uint32_t i, fx_asset_primitive_view *view)
{
    uint32_t ioff;
    VIEW_BEGIN(FX_ASSET_PRIMITIVES);
    view->mode = (uint8_t)fxa_u8(r, FXA_PRIM_MODE);
    view->index_size = (uint8_t)fxa_u8(r, FXA_PRIM_INDEX_SIZE);
    view->attributes = (uint16_t)fxa_u16(r, FXA_PRIM_ATTRIBUTES);
    view->material = (uint16_t)fxa_u16(r, FXA_PRIM_MATERIAL);
    view->vertex_count = fxa_u32(r, FXA_PRIM_VERTEX_COUNT);
    view->index_count = fxa_u32(r, FXA_PRIM_INDEX_COUNT);
    view->positions = (const int16_t *)vtx(a, fxa_u32(r, FXA_PRIM_POSITIONS));
    view->normals = (const int8_t *)vtx(a, fxa_u32(r, FXA_PRIM_NORMALS));
    view->uv0 = (const int16_t *)vtx(a, fxa_u32(r, FXA_PRIM_UV0));
    view->uv1 = a->section[FX_ASSET_PRIMITIVES].stride >= FXA_PRIM_SIZE_1_1
                    ? (const int16_t *)vtx(a, fxa_u32(r, FXA_PRIM_UV1)) : NULL;
    view->colors0 = (const uint8_t *)vtx(a, fxa_u32(r, FXA_PRIM_COLORS0));
    view->joints0 = (const uint8_t *)vtx(a, fxa_u32(r, FXA_PRIM_JOINTS0));
    view->weights0 = (const uint8_t *)vtx(a, fxa_u32(r, FXA_PRIM_WEIGHTS0));
    ioff = fxa_u32(r, FXA_PRIM_INDICES);
    if (view->index_size == 2u)
        view->indices16 = (const uint16_t *)vtx(a, ioff);
    else if (view->index_size == 4u)
        view->indices32 = (const uint32_t *)vtx(a, ioff);
    view->first_target = fxa_u16(r, FXA_PRIM_FIRST_TARGET);
    view->target_count = fxa_u16(r, FXA_PRIM_TARGET_COUNT);
    return FX_ASSET_OK;
}

fx_asset_status fx_asset_morph_target(const fx_asset *a, uint32_t i, fx_asset_morph_view *view)
{
    uint32_t k;
    VIEW_BEGIN(FX_ASSET_MORPH_TARGETS);
    view->name = fx_asset_name(a, fxa_u32(r, FXA_MRPH_NAME));
    view->default_weight = fxa_i32(r, FXA_MRPH_DEFAULT_WEIGHT);
    view->positions = (const int16_t *)vtx(a, fxa_u32(r, FXA_MRPH_POSITIONS));
    view->normals = (const int8_t *)vtx(a, fxa_u32(r, FXA_MRPH_NORMALS));
    for (k = 0; k < FXA_MRPH_DELTA_SCALE_LEN; k++)
        view->delta_scale[k] = fxa_i32(r, FXA_MRPH_DELTA_SCALE + 4u * k);
    return FX_ASSET_OK;
}

static fx_asset_texture_slot slot_at(const uint8_t *s)
{
    fx_asset_texture_slot t;
    t.texture = (uint16_t)fxa_u16(s, FXA_SLOT_TEXTURE);
    t.texcoord = (uint8_t)fxa_u8(s, FXA_SLOT_TEXCOORD);
    t.wrap_s = (uint8_t)(fxa_u8(s, FXA_SLOT_WRAP) & 3u);
    t.wrap_t = (uint8_t)((fxa_u8(s, FXA_SLOT_WRAP) >> 2) & 3u);
    t.mag_filter = (uint8_t)fxa_u8(s, FXA_SLOT_MAG_FILTER);
    t.min_filter = (uint8_t)fxa_u8(s, FXA_SLOT_MIN_FILTER);
    return t;
}

/* Slot k of material record r: its 1.1 UV set and transform when the records hold them. */
static fx_asset_texture_slot material_slot(const fx_asset *a, const uint8_t *r, uint32_t k)
{
    fx_asset_texture_slot t;
    int v11 = a->section[FX_ASSET_MATERIALS].stride >= FXA_MATL_SIZE_1_1;
    if (k >= 3u && !v11) {
        memset(&t, 0, sizeof t);
        t.texture = FX_ASSET_NONE16;
    } else {
        t = slot_at(r + fxa_matl_slot(k));
    }
    t.has_transform = 0;
    t.transform_offset[0] = t.transform_offset[1] = t.transform_rotation = 0;
    t.transform_scale[0] = t.transform_scale[1] = 65536;
    if (v11) {
        const uint8_t *x = r + fxa_matl_transform(k);
        t.texcoord = (uint8_t)((fxa_u8(r, FXA_MATL_UV1_SLOTS) >> k) & 1u);
        t.has_transform = (uint8_t)((fxa_u8(r, FXA_MATL_TRANSFORM_SLOTS) >> k) & 1u);
        t.transform_offset[0] = fxa_i32(x, 0);
        t.transform_offset[1] = fxa_i32(x, 4);
        t.transform_rotation = fxa_i32(x, 8);
        t.transform_scale[0] = fxa_i32(x, 12);
        t.transform_scale[1] = fxa_i32(x, 16);
    }
    return t;
}

fx_asset_status fx_asset_material(const fx_asset *a, uint32_t i, fx_asset_material_view *view)
{
    int v11;
    VIEW_BEGIN(FX_ASSET_MATERIALS);
    v11 = a->section[FX_ASSET_MATERIALS].stride >= FXA_MATL_SIZE_1_1;
    view->name = fx_asset_name(a, fxa_u32(r, FXA_MATL_NAME));
    memcpy(view->base_color, r + FXA_MATL_BASE_COLOR, FXA_MATL_BASE_COLOR_LEN);
    view->base = material_slot(a, r, 0);
    view->emissive_texture = material_slot(a, r, 1);
    view->normal_texture = material_slot(a, r, 2);
    view->occlusion_texture = material_slot(a, r, 3);
    view->metallic_roughness_texture = material_slot(a, r, 4);
    view->occlusion_strength = v11 ? (uint8_t)fxa_u8(r, FXA_MATL_OCCLUSION_STRENGTH) : 255u;
    view->normal_scale = v11 ? fxa_i32(r, FXA_MATL_NORMAL_SCALE) : 65536;
    memcpy(view->emissive, r + FXA_MATL_EMISSIVE, FXA_MATL_EMISSIVE_LEN);
    view->alpha_mode = r[FXA_MATL_ALPHA_MODE];
    view->alpha_cutoff = r[FXA_MATL_ALPHA_CUTOFF];
    view->flags = r[FXA_MATL_FLAGS];
    view->metallic = r[FXA_MATL_METALLIC];
    view->roughness = r[FXA_MATL_ROUGHNESS];
    view->colormap = (uint16_t)fxa_u16(r, FXA_MATL_COLORMAP);
    view->blend_table = (uint16_t)fxa_u16(r, FXA_MATL_BLEND_TABLE);
    return FX_ASSET_OK;
}

fx_asset_status fx_asset_texture(const fx_asset *a, uint32_t i, fx_asset_texture_view *view)
{
    uint32_t l;
    VIEW_BEGIN(FX_ASSET_TEXTURES);
    view->name = fx_asset_name(a, fxa_u32(r, FXA_TEXR_NAME));
    view->format = r[FXA_TEXR_FORMAT];
    view->log2_width = r[FXA_TEXR_LOG2_WIDTH];
    view->log2_height = r[FXA_TEXR_LOG2_HEIGHT];
    view->level_count = r[FXA_TEXR_LEVEL_COUNT];
    view->width = 1u << view->log2_width;
    view->height = 1u << view->log2_height;
    view->palette = (uint16_t)fxa_u16(r, FXA_TEXR_PALETTE);
    for (l = 0; l < view->level_count; l++)
        view->levels[l] =
            fxa_blob_ptr(a, FX_ASSET_IMAGE_DATA, fxa_u32(r, FXA_TEXR_LEVELS + 4u * l));
    return FX_ASSET_OK;
}

fx_asset_status fx_asset_palette(const fx_asset *a, uint32_t i, fx_asset_palette_view *view)
{
    VIEW_BEGIN(FX_ASSET_PALETTES);
    view->name = fx_asset_name(a, fxa_u32(r, FXA_PALT_NAME));
    view->count = fxa_u16(r, FXA_PALT_COUNT);
    view->rgb = fxa_blob_ptr(a, FX_ASSET_IMAGE_DATA, fxa_u32(r, FXA_PALT_ENTRIES));
    return FX_ASSET_OK;
}

fx_asset_status fx_asset_colormap(const fx_asset *a, uint32_t i, fx_asset_colormap_view *view)
{
    VIEW_BEGIN(FX_ASSET_COLORMAPS);
    view->name = fx_asset_name(a, fxa_u32(r, FXA_CMAP_NAME));
    view->palette = (uint16_t)fxa_u16(r, FXA_CMAP_PALETTE);
    view->rows = (uint16_t)fxa_u16(r, FXA_CMAP_ROWS);
    view->data = fxa_blob_ptr(a, FX_ASSET_IMAGE_DATA, fxa_u32(r, FXA_CMAP_DATA));
    view->kind = r[FXA_CMAP_KIND];
    memcpy(view->fog_rgb, r + FXA_CMAP_FOG_RGB, FXA_CMAP_FOG_RGB_LEN);
    return FX_ASSET_OK;
}

fx_asset_status fx_asset_blend_table(const fx_asset *a, uint32_t i, fx_asset_blend_view *view)
{
    VIEW_BEGIN(FX_ASSET_BLEND_TABLES);
    view->palette = (uint16_t)fxa_u16(r, FXA_BLND_PALETTE);
    view->kind = r[FXA_BLND_KIND];
    view->alpha = r[FXA_BLND_ALPHA];
    view->data = fxa_blob_ptr(a, FX_ASSET_IMAGE_DATA, fxa_u32(r, FXA_BLND_DATA));
    view->name = fx_asset_name(a, fxa_u32(r, FXA_BLND_NAME));
    return FX_ASSET_OK;
}

fx_asset_status fx_asset_node(const fx_asset *a, uint32_t i, fx_asset_node_view *view)
{
    VIEW_BEGIN(FX_ASSET_NODES);
    view->name = fx_asset_name(a, fxa_u32(r, FXA_NODE_NAME));
    view->parent = (uint16_t)fxa_u16(r, FXA_NODE_PARENT);
    view->mesh = (uint16_t)fxa_u16(r, FXA_NODE_MESH);
    view->skin = (uint16_t)fxa_u16(r, FXA_NODE_SKIN);
    view->camera = (uint16_t)fxa_u16(r, FXA_NODE_CAMERA);
    view->translation = vec3_at(r, FXA_NODE_TRANSLATION);
    view->rotation.x = fxa_i32(r, FXA_NODE_ROTATION);
    view->rotation.y = fxa_i32(r, FXA_NODE_ROTATION + 4u);
    view->rotation.z = fxa_i32(r, FXA_NODE_ROTATION + 8u);
    view->rotation.w = fxa_i32(r, FXA_NODE_ROTATION + 12u);
    view->scale = vec3_at(r, FXA_NODE_SCALE);
    return FX_ASSET_OK;
}

fx_asset_status fx_asset_skin(const fx_asset *a, uint32_t i, fx_asset_skin_view *view)
{
    VIEW_BEGIN(FX_ASSET_SKINS);
    view->name = fx_asset_name(a, fxa_u32(r, FXA_SKIN_NAME));
    view->joint_count = fxa_u16(r, FXA_SKIN_JOINT_COUNT);
    view->skeleton = (uint16_t)fxa_u16(r, FXA_SKIN_SKELETON);
    view->joints = (const uint16_t *)anm(a, fxa_u32(r, FXA_SKIN_JOINTS));
    view->inverse_bind = (const fx32 *)anm(a, fxa_u32(r, FXA_SKIN_INVERSE_BIND));
    return FX_ASSET_OK;
}

fx_asset_status fx_asset_animation(const fx_asset *a, uint32_t i, fx_asset_animation_view *view)
{
    VIEW_BEGIN(FX_ASSET_ANIMATIONS);
    view->name = fx_asset_name(a, fxa_u32(r, FXA_ANIM_NAME));
    view->first_channel = fxa_u16(r, FXA_ANIM_FIRST_CHANNEL);
    view->channel_count = fxa_u16(r, FXA_ANIM_CHANNEL_COUNT);
    view->first_sampler = fxa_u16(r, FXA_ANIM_FIRST_SAMPLER);
    view->sampler_count = fxa_u16(r, FXA_ANIM_SAMPLER_COUNT);
    view->duration = fxa_i32(r, FXA_ANIM_DURATION);
    return FX_ASSET_OK;
}

fx_asset_status fx_asset_channel(const fx_asset *a, uint32_t anim, uint32_t c,
                                 fx_asset_channel_view *view)
{
    fx_asset_animation_view an;
    const uint8_t *r;
    if (view == NULL)
        return FX_ASSET_ERR_ARG;
    memset(view, 0, sizeof *view);
    if (a == NULL)
        return FX_ASSET_ERR_ARG;
    if (fx_asset_animation(a, anim, &an) != FX_ASSET_OK || c >= an.channel_count)
        return FX_ASSET_ERR_REF;
    r = fxa_record(a, FX_ASSET_CHANNELS, an.first_channel + c);
    view->node = (uint16_t)fxa_u16(r, FXA_CHAN_NODE);
    view->path = r[FXA_CHAN_PATH];
    view->sampler = an.first_sampler + fxa_u16(r, FXA_CHAN_SAMPLER);
    return FX_ASSET_OK;
}

fx_asset_status fx_asset_sampler(const fx_asset *a, uint32_t i, fx_asset_sampler_view *view)
{
    VIEW_BEGIN(FX_ASSET_SAMPLERS);
    view->interpolation = r[FXA_SAMP_INTERPOLATION];
    view->components = r[FXA_SAMP_COMPONENTS];
    view->key_count = fxa_u32(r, FXA_SAMP_KEY_COUNT);
    view->times = (const fx32 *)anm(a, fxa_u32(r, FXA_SAMP_TIMES));
    view->values = (const fx32 *)anm(a, fxa_u32(r, FXA_SAMP_VALUES));
    return FX_ASSET_OK;
}

fx_asset_status fx_asset_camera(const fx_asset *a, uint32_t i, fx_asset_camera_view *view)
{
    VIEW_BEGIN(FX_ASSET_CAMERAS);
    view->name = fx_asset_name(a, fxa_u32(r, FXA_CAMR_NAME));
    view->type = r[FXA_CAMR_TYPE];
    view->yfov_or_xmag = fxa_i32(r, FXA_CAMR_YFOV);
    view->aspect_or_ymag = fxa_i32(r, FXA_CAMR_ASPECT);
    view->znear = fxa_i32(r, FXA_CAMR_ZNEAR);
    view->zfar = fxa_i32(r, FXA_CAMR_ZFAR);
    return FX_ASSET_OK;
}

uint32_t fx_asset_texture_level_bytes(const fx_asset_texture_view *t, uint32_t level,
                                      uint32_t *width, uint32_t *height)
{
    uint32_t w, h;
    if (t == NULL || level >= t->level_count)
        return 0;
    w = t->width >> level;
    h = t->height >> level;
    w = w ? w : 1u;
    h = h ? h : 1u;
    if (width)
        *width = w;
    if (height)
        *height = h;
    switch (t->format) {
    case FX_ASSET_TEX_RGB565:
    case FX_ASSET_TEX_ARGB1555:
    case FX_ASSET_TEX_ARGB4444: return 2u * w * h;
    case FX_ASSET_TEX_I4: return ((w + 1u) >> 1) * h;
    default: return w * h;
    }
}

fx_vec3 fx_asset_position(const fx_asset_mesh_view *m, const fx_asset_primitive_view *p,
                          uint32_t v)
{
    const int16_t *q = p->positions + 3u * v;
    /* Validated at open: |q * scale| <= 32768 * scale and the sum stays in int32. */
    return fx_vec3_make(m->pos_offset[0] + (int32_t)q[0] * m->pos_scale[0],
                        m->pos_offset[1] + (int32_t)q[1] * m->pos_scale[1],
                        m->pos_offset[2] + (int32_t)q[2] * m->pos_scale[2]);
}

fx_vec2 fx_asset_uv(const fx_asset_mesh_view *m, const fx_asset_primitive_view *p, uint32_t v)
{
    fx_vec2 uv = {0, 0};
    if (p->uv0 != NULL) {
        uv.x = m->uv_offset[0] + (int32_t)p->uv0[2u * v] * m->uv_scale[0];
        uv.y = m->uv_offset[1] + (int32_t)p->uv0[2u * v + 1u] * m->uv_scale[1];
    }
    return uv;
}

uint32_t fx_asset_index(const fx_asset_primitive_view *p, uint32_t k)
{
    if (p->indices16 != NULL)
        return p->indices16[k];
    if (p->indices32 != NULL)
        return p->indices32[k];
    return k;
}

void fx_asset_skin_inverse_bind(const fx_asset_skin_view *s, uint32_t j, fx_mat4 *out)
{
    uint32_t c, r;
    memset(out, 0, sizeof *out);
    for (c = 0; c < 4; c++)
        for (r = 0; r < 3; r++)
            out->m[c * 4u + r] = s->inverse_bind != NULL ? s->inverse_bind[12u * j + c * 3u + r]
                                                         : (c == r ? FX_ONE : 0);
    out->m[15] = FX_ONE;
}

uint32_t fx_asset_ram_bytes(const fx_asset *a, uint32_t cache_slots)
{
    uint32_t nodes, joints = 0, i;
    if (a == NULL)
        return 0;
    nodes = a->section[FX_ASSET_NODES].count;
    for (i = 0; i < a->section[FX_ASSET_SKINS].count; i++) {
        uint32_t jc = fxa_u16(fxa_record(a, FX_ASSET_SKINS, i), FXA_SKIN_JOINT_COUNT);
        joints = jc > joints ? jc : joints;
    }
    return (uint32_t)sizeof(fx_asset) + nodes * (uint32_t)sizeof(fx_mat4) +
           (a->section[FX_ASSET_ANIMATIONS].count ? nodes * 40u : 0u) +
           joints * (uint32_t)sizeof(fx_mat4) + cache_slots * (uint32_t)sizeof(fx_pipeline_vertex);
}
