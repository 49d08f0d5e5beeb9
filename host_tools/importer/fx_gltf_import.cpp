// fx_gltf_import.cpp: tinygltf parses the JSON/GLB container and decodes images; everything
// that is read from a buffer goes through AccessorReader, which checks each range first.
#include "fx_gltf_import.h"

#include <tiny_gltf.h>  // Debian's libtinygltf: the implementation lives in the shared library

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>

#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>

namespace fxgltf {
namespace {

namespace tg = tinygltf;
using u64 = unsigned long long;

// Builds a one-line message with stream syntax: fail(ctx, "accessor ", 3, ": ...").
template <typename... Args>
[[noreturn]] void fail(const Args &...args) {
  std::ostringstream os;
  (os << ... << args);
  std::string msg = os.str();
  std::replace(msg.begin(), msg.end(), '\n', ' ');
  throw Error(msg);
}

// First non-empty line of a tinygltf error text, trimmed.
std::string first_line(const std::string &text) {
  std::istringstream is(text);
  std::string line;
  while (std::getline(is, line)) {
    size_t a = line.find_first_not_of(" \t\r");
    if (a == std::string::npos) continue;
    size_t b = line.find_last_not_of(" \t\r");
    return line.substr(a, b - a + 1);
  }
  return "unknown error";
}

bool add_overflows(u64 a, u64 b, u64 *out) { return __builtin_add_overflow(a, b, out); }
bool mul_overflows(u64 a, u64 b, u64 *out) { return __builtin_mul_overflow(a, b, out); }

const char *component_name(int ct) {
  switch (ct) {
    case TINYGLTF_COMPONENT_TYPE_BYTE: return "BYTE";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return "UNSIGNED_BYTE";
    case TINYGLTF_COMPONENT_TYPE_SHORT: return "SHORT";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return "UNSIGNED_SHORT";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: return "UNSIGNED_INT";
    case TINYGLTF_COMPONENT_TYPE_FLOAT: return "FLOAT";
    default: return "invalid";
  }
}

// Size in bytes of a glTF 2.0 component type, 0 for anything else (INT and DOUBLE are not glTF).
int component_size(int ct) {
  switch (ct) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT: return 4;
    default: return 0;
  }
}

const char *type_name(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR: return "SCALAR";
    case TINYGLTF_TYPE_VEC2: return "VEC2";
    case TINYGLTF_TYPE_VEC3: return "VEC3";
    case TINYGLTF_TYPE_VEC4: return "VEC4";
    case TINYGLTF_TYPE_MAT2: return "MAT2";
    case TINYGLTF_TYPE_MAT3: return "MAT3";
    case TINYGLTF_TYPE_MAT4: return "MAT4";
    default: return "invalid";
  }
}

// Columns and rows of an accessor type (vectors are one column); 0 if invalid.
void type_shape(int type, int *cols, int *rows) {
  *cols = 1;
  switch (type) {
    case TINYGLTF_TYPE_SCALAR: *rows = 1; break;
    case TINYGLTF_TYPE_VEC2: *rows = 2; break;
    case TINYGLTF_TYPE_VEC3: *rows = 3; break;
    case TINYGLTF_TYPE_VEC4: *rows = 4; break;
    case TINYGLTF_TYPE_MAT2: *cols = *rows = 2; break;
    case TINYGLTF_TYPE_MAT3: *cols = *rows = 3; break;
    case TINYGLTF_TYPE_MAT4: *cols = *rows = 4; break;
    default: *cols = *rows = 0; break;
  }
}

// Reads one component as a double, applying the glTF normalisation rules when asked.
double read_component(const uint8_t *p, int ct, bool normalized) {
  switch (ct) {
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
      int8_t v;
      std::memcpy(&v, p, 1);
      return normalized ? std::max(v / 127.0, -1.0) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: {
      uint8_t v = *p;
      return normalized ? v / 255.0 : v;
    }
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
      int16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? std::max(v / 32767.0, -1.0) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      uint16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? v / 65535.0 : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
      uint32_t v;
      std::memcpy(&v, p, 4);
      return normalized ? v / 4294967295.0 : v;
    }
    default: {
      float v;
      std::memcpy(&v, p, 4);
      return v;
    }
  }
}

// A decoded accessor: count elements of ncomp components each, as doubles.
struct Decoded {
  std::size_t count = 0;
  int ncomp = 0;
  int component_type = 0;
  int type = 0;
  bool normalized = false;
  std::vector<double> values;
};

// Elements of accessors without a buffer view (all zeros, maybe sparse) are capped so that a
// hostile count cannot ask for gigabytes.
constexpr u64 kMaxUnbackedElements = u64(1) << 24;

class AccessorReader {
 public:
  explicit AccessorReader(const tg::Model &g) : g_(g) {}

  Decoded read(int index, const std::string &ctx) const {
    if (index < 0 || std::size_t(index) >= g_.accessors.size())
      fail(ctx, ": accessor ", index, " does not exist (", g_.accessors.size(), " accessors)");
    const tg::Accessor &a = g_.accessors[std::size_t(index)];
    std::ostringstream where;
    where << ctx << ": accessor " << index;
    const std::string w = where.str();

    const int csize = component_size(a.componentType);
    if (csize == 0) fail(w, ": componentType ", a.componentType, " is not a glTF component type");
    int cols, rows;
    type_shape(a.type, &cols, &rows);
    if (cols == 0) fail(w, ": type ", a.type, " is not a glTF accessor type");
    // Matrix columns start on 4-byte boundaries (glTF data alignment rule).
    const u64 col_bytes = cols > 1 ? (u64(rows) * csize + 3) / 4 * 4 : u64(rows) * csize;
    const u64 elem_size = col_bytes * u64(cols);

    Decoded d;
    d.count = a.count;
    d.ncomp = cols * rows;
    d.component_type = a.componentType;
    d.type = a.type;
    d.normalized = a.normalized;
    u64 nvalues;
    if (mul_overflows(u64(a.count), u64(d.ncomp), &nvalues)) fail(w, ": count ", a.count, " is too large");

    if (a.bufferView < 0) {
      if (u64(a.count) > kMaxUnbackedElements)
        fail(w, ": count ", a.count, " without a bufferView exceeds the limit ", kMaxUnbackedElements);
      d.values.assign(std::size_t(nvalues), 0.0);
    } else {
      const uint8_t *base;
      u64 view_len, stride;
      view_bytes(a.bufferView, w, &base, &view_len, &stride);
      if (stride == 0) stride = elem_size;
      if (stride < elem_size)
        fail(w, ": bufferView ", a.bufferView, " byteStride ", stride, " is smaller than the element size ",
             elem_size);
      u64 end = a.byteOffset;
      if (a.count > 0) {
        u64 span;
        if (mul_overflows(u64(a.count - 1), stride, &span) || add_overflows(end, span, &end) ||
            add_overflows(end, elem_size, &end))
          fail(w, ": count ", a.count, " overflows");
      }
      if (end > view_len)
        fail(w, ": range ", u64(a.byteOffset), "..", end, " exceeds bufferView ", a.bufferView, " length ",
             view_len);
      d.values.resize(std::size_t(nvalues));
      std::size_t k = 0;
      for (std::size_t i = 0; i < a.count; i++) {
        const uint8_t *e = base + a.byteOffset + i * stride;
        for (int c = 0; c < cols; c++)
          for (int r = 0; r < rows; r++)
            d.values[k++] = read_component(e + c * col_bytes + r * csize, a.componentType, a.normalized);
      }
    }
    if (a.sparse.isSparse) apply_sparse(a, w, elem_size, col_bytes, cols, rows, csize, &d);
    return d;
  }

 private:
  // Checks bufferView `view` against its buffer and returns its bytes, length and stride.
  void view_bytes(int view, const std::string &w, const uint8_t **base, u64 *len, u64 *stride) const {
    if (view < 0 || std::size_t(view) >= g_.bufferViews.size())
      fail(w, ": bufferView ", view, " does not exist (", g_.bufferViews.size(), " bufferViews)");
    const tg::BufferView &bv = g_.bufferViews[std::size_t(view)];
    if (bv.buffer < 0 || std::size_t(bv.buffer) >= g_.buffers.size())
      fail(w, ": bufferView ", view, ": buffer ", bv.buffer, " does not exist (", g_.buffers.size(), " buffers)");
    const std::vector<unsigned char> &data = g_.buffers[std::size_t(bv.buffer)].data;
    u64 end;
    if (add_overflows(bv.byteOffset, bv.byteLength, &end) || end > data.size())
      fail(w, ": bufferView ", view, " range ", u64(bv.byteOffset), "..",
           u64(bv.byteOffset) + u64(bv.byteLength), " exceeds buffer ", bv.buffer, " size ", u64(data.size()));
    *base = data.data() + bv.byteOffset;
    *len = bv.byteLength;
    *stride = bv.byteStride;
  }

  void apply_sparse(const tg::Accessor &a, const std::string &w, u64 elem_size, u64 col_bytes, int cols,
                    int rows, int csize, Decoded *d) const {
    const std::string ws = w + " sparse";
    if (a.sparse.count < 1 || std::size_t(a.sparse.count) > a.count)
      fail(ws, ": count ", a.sparse.count, " must be 1..", a.count);
    const u64 n = u64(a.sparse.count);
    const int ict = a.sparse.indices.componentType;
    if (ict != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && ict != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
        ict != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
      fail(ws, ": indices componentType ", ict, " (", component_name(ict), ") is not an unsigned integer type");
    const uint8_t *ibase, *vbase;
    u64 ilen, vlen, unused;
    view_bytes(a.sparse.indices.bufferView, ws + " indices", &ibase, &ilen, &unused);
    view_bytes(a.sparse.values.bufferView, ws + " values", &vbase, &vlen, &unused);
    const u64 isize = u64(component_size(ict));
    if (a.sparse.indices.byteOffset < 0 || a.sparse.values.byteOffset < 0) fail(ws, ": negative byteOffset");
    const u64 iend = u64(a.sparse.indices.byteOffset) + n * isize;
    if (iend > ilen)
      fail(ws, " indices: range ", a.sparse.indices.byteOffset, "..", iend, " exceeds bufferView ",
           a.sparse.indices.bufferView, " length ", ilen);
    const u64 vend = u64(a.sparse.values.byteOffset) + n * elem_size;
    if (vend > vlen)
      fail(ws, " values: range ", a.sparse.values.byteOffset, "..", vend, " exceeds bufferView ",
           a.sparse.values.bufferView, " length ", vlen);
    for (u64 i = 0; i < n; i++) {
      const u64 target = u64(read_component(ibase + a.sparse.indices.byteOffset + i * isize, ict, false));
      if (target >= a.count) fail(ws, ": index ", target, " at ", i, " is not below count ", a.count);
      const uint8_t *e = vbase + a.sparse.values.byteOffset + i * elem_size;
      std::size_t k = std::size_t(target) * std::size_t(d->ncomp);
      for (int c = 0; c < cols; c++)
        for (int r = 0; r < rows; r++)
          d->values[k++] = read_component(e + c * col_bytes + r * csize, a.componentType, a.normalized);
    }
  }

  const tg::Model &g_;
};

// Accessor type and component-type checks for a named use.
void expect_type(const Decoded &d, const std::string &ctx, int accessor, std::initializer_list<int> ncomps) {
  for (int n : ncomps)
    if (d.ncomp == n) return;
  std::ostringstream want;
  for (int n : ncomps) want << (want.tellp() > 0 ? " or " : "") << n;
  fail(ctx, ": accessor ", accessor, " has type ", type_name(d.type), " (", d.ncomp,
       " components), expected ", want.str(), " components");
}

// Allowed component types: FLOAT, and each integer type listed (normalised or not as given).
void expect_components(const Decoded &d, const std::string &ctx, int accessor, bool allow_float,
                       std::initializer_list<int> normalized_ints, std::initializer_list<int> plain_ints) {
  if (d.component_type == TINYGLTF_COMPONENT_TYPE_FLOAT && allow_float) return;
  for (int ct : normalized_ints)
    if (d.component_type == ct && d.normalized) return;
  for (int ct : plain_ints)
    if (d.component_type == ct && !d.normalized) return;
  fail(ctx, ": accessor ", accessor, " componentType ", d.component_type, " (",
       component_name(d.component_type), d.normalized ? ", normalized" : "", ") is not allowed here");
}

std::vector<float> to_floats(const Decoded &d) {
  return std::vector<float>(d.values.begin(), d.values.end());
}

// Extensions a file may require: their data is read (KHR_texture_transform by fixel.convert from the JSON).
const std::vector<std::string> kSupported = {"KHR_mesh_quantization", "KHR_materials_unlit", "KHR_texture_transform"};

constexpr int kU8 = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
constexpr int kI8 = TINYGLTF_COMPONENT_TYPE_BYTE;
constexpr int kU16 = TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
constexpr int kI16 = TINYGLTF_COMPONENT_TYPE_SHORT;
constexpr int kU32 = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;

class Builder {
 public:
  Builder(const tg::Model &g, Model *out) : g_(g), r_(g), m_(*out) {}

  void run() {
    check_extensions();
    m_.generator = g_.asset.generator;
    for (std::size_t i = 0; i < g_.images.size(); i++) m_.images.push_back(image(int(i)));
    for (std::size_t i = 0; i < g_.samplers.size(); i++) m_.samplers.push_back(sampler(g_.samplers[i]));
    for (std::size_t i = 0; i < g_.textures.size(); i++) m_.textures.push_back(texture(int(i)));
    for (std::size_t i = 0; i < g_.materials.size(); i++) m_.materials.push_back(material(int(i)));
    for (std::size_t i = 0; i < g_.meshes.size(); i++) m_.meshes.push_back(mesh(int(i)));
    for (std::size_t i = 0; i < g_.cameras.size(); i++) m_.cameras.push_back(camera(int(i)));
    nodes();
    for (std::size_t i = 0; i < g_.skins.size(); i++) m_.skins.push_back(skin(int(i)));
    check_skinned_joints();
    for (std::size_t i = 0; i < g_.animations.size(); i++) m_.animations.push_back(animation(int(i)));
    scenes();
  }

 private:
  void check_index(int index, std::size_t size, const std::string &ctx, const char *what) const {
    if (index < -1 || (index >= 0 && std::size_t(index) >= size))
      fail(ctx, ": ", what, " ", index, " does not exist (the file has ", size, ")");
  }

  void check_extensions() {
    m_.extensions_used = g_.extensionsUsed;
    m_.extensions_required = g_.extensionsRequired;
    for (const std::string &e : g_.extensionsRequired)
      if (std::find(kSupported.begin(), kSupported.end(), e) == kSupported.end())
        fail("extension ", e, " is required but not supported");
    for (const std::string &e : g_.extensionsUsed)
      if (std::find(kSupported.begin(), kSupported.end(), e) == kSupported.end())
        m_.notes.push_back("extension " + e + " is used (optional) and ignored");
  }

  Image image(int i) {
    const tg::Image &src = g_.images[std::size_t(i)];
    std::ostringstream ctx;
    ctx << "image " << i;
    if (!src.uri.empty() && src.uri.compare(0, 5, "data:") != 0) ctx << " (" << src.uri << ")";
    Image im;
    im.name = src.name;
    im.uri = src.uri;
    im.mime_type = src.mimeType;
    if (src.image.empty() || src.width <= 0 || src.height <= 0)
      fail(ctx.str(), ": could not be loaded or decoded");
    const int comp = src.component, bits = src.bits;
    if (comp < 1 || comp > 4 || (bits != 8 && bits != 16))
      fail(ctx.str(), ": unsupported pixel layout (", comp, " channels, ", bits, " bits)");
    const u64 pixels = u64(src.width) * u64(src.height);
    if (u64(src.image.size()) != pixels * u64(comp) * u64(bits / 8))
      fail(ctx.str(), ": decoded size ", src.image.size(), " does not match ", src.width, "x", src.height);
    im.width = src.width;
    im.height = src.height;
    im.rgba.resize(std::size_t(pixels) * 4);
    const int step = bits / 8;  // 16-bit: keep the high byte (little-endian storage)
    for (u64 p = 0; p < pixels; p++) {
      uint8_t c[4] = {0, 0, 0, 255};
      for (int k = 0; k < comp; k++) c[k] = src.image[std::size_t((p * comp + k) * step + (step - 1))];
      uint8_t *d = &im.rgba[std::size_t(p * 4)];
      if (comp <= 2) {  // grey (+ alpha)
        d[0] = d[1] = d[2] = c[0];
        d[3] = comp == 2 ? c[1] : 255;
      } else {
        d[0] = c[0], d[1] = c[1], d[2] = c[2], d[3] = c[3];
      }
    }
    return im;
  }

  static Sampler sampler(const tg::Sampler &s) {
    Sampler out;
    out.name = s.name;
    if (s.magFilter != -1) out.mag_filter = s.magFilter, out.mag_filter_defined = true;
    if (s.minFilter != -1) out.min_filter = s.minFilter, out.min_filter_defined = true;
    out.wrap_s = s.wrapS;
    out.wrap_t = s.wrapT;
    return out;
  }

  Texture texture(int i) {
    const tg::Texture &src = g_.textures[std::size_t(i)];
    std::ostringstream ctx;
    ctx << "texture " << i;
    check_index(src.source, g_.images.size(), ctx.str(), "image");
    check_index(src.sampler, g_.samplers.size(), ctx.str(), "sampler");
    Texture t;
    t.name = src.name;
    t.source = src.source;
    t.sampler = src.sampler;
    if (src.sampler >= 0) t.resolved_sampler = m_.samplers[std::size_t(src.sampler)];
    const Sampler &s = t.resolved_sampler;
    for (int f : {s.mag_filter, s.min_filter})
      if (f != FILTER_NEAREST && f != FILTER_LINEAR && (f < FILTER_NEAREST_MIPMAP_NEAREST || f > FILTER_LINEAR_MIPMAP_LINEAR))
        fail(ctx.str(), ": sampler ", src.sampler, ": filter ", f, " is not a glTF filter");
    for (int wrap : {s.wrap_s, s.wrap_t})
      if (wrap != WRAP_REPEAT && wrap != WRAP_CLAMP_TO_EDGE && wrap != WRAP_MIRRORED_REPEAT)
        fail(ctx.str(), ": sampler ", src.sampler, ": wrap mode ", wrap, " is not a glTF wrap mode");
    if (src.source < 0) m_.notes.push_back(ctx.str() + ": no image source");
    return t;
  }

  TextureRef texref(int index, int texcoord, double scale, const std::string &ctx) const {
    check_index(index, g_.textures.size(), ctx, "texture");
    if (texcoord < 0 || texcoord > 7) fail(ctx, ": texCoord ", texcoord, " is out of range");
    TextureRef t;
    t.index = index;
    t.texcoord = texcoord;
    t.scale = scale;
    return t;
  }

  Material material(int i) {
    const tg::Material &src = g_.materials[std::size_t(i)];
    std::ostringstream os;
    os << "material " << i;
    const std::string ctx = os.str();
    Material mt;
    mt.name = src.name;
    const tg::PbrMetallicRoughness &pbr = src.pbrMetallicRoughness;
    if (pbr.baseColorFactor.size() != 4) fail(ctx, ": baseColorFactor must have 4 values");
    for (int k = 0; k < 4; k++) mt.base_color_factor[std::size_t(k)] = pbr.baseColorFactor[std::size_t(k)];
    mt.base_color_texture = texref(pbr.baseColorTexture.index, pbr.baseColorTexture.texCoord, 1.0,
                                   ctx + " baseColorTexture");
    mt.metallic_factor = pbr.metallicFactor;
    mt.roughness_factor = pbr.roughnessFactor;
    mt.metallic_roughness_texture = texref(pbr.metallicRoughnessTexture.index,
                                           pbr.metallicRoughnessTexture.texCoord, 1.0,
                                           ctx + " metallicRoughnessTexture");
    mt.normal_texture = texref(src.normalTexture.index, src.normalTexture.texCoord, src.normalTexture.scale,
                               ctx + " normalTexture");
    mt.occlusion_texture = texref(src.occlusionTexture.index, src.occlusionTexture.texCoord,
                                  src.occlusionTexture.strength, ctx + " occlusionTexture");
    mt.emissive_texture = texref(src.emissiveTexture.index, src.emissiveTexture.texCoord, 1.0,
                                 ctx + " emissiveTexture");
    if (!src.emissiveFactor.empty()) {
      if (src.emissiveFactor.size() != 3) fail(ctx, ": emissiveFactor must have 3 values");
      for (int k = 0; k < 3; k++) mt.emissive_factor[std::size_t(k)] = src.emissiveFactor[std::size_t(k)];
    }
    mt.alpha_mode = src.alphaMode.empty() ? "OPAQUE" : src.alphaMode;
    if (mt.alpha_mode != "OPAQUE" && mt.alpha_mode != "MASK" && mt.alpha_mode != "BLEND")
      fail(ctx, ": alphaMode \"", mt.alpha_mode, "\" is not OPAQUE, MASK or BLEND");
    mt.alpha_cutoff = src.alphaCutoff;
    mt.double_sided = src.doubleSided;
    mt.unlit = src.extensions.count("KHR_materials_unlit") > 0;
    return mt;
  }

  Primitive primitive(int mi, int pi) {
    const tg::Primitive &src = g_.meshes[std::size_t(mi)].primitives[std::size_t(pi)];
    std::ostringstream os;
    os << "mesh " << mi << " primitive " << pi;
    const std::string ctx = os.str();
    Primitive p;
    p.mode = src.mode < 0 ? MODE_TRIANGLES : src.mode;
    if (p.mode > MODE_TRIANGLE_FAN) fail(ctx, ": mode ", src.mode, " is not a glTF primitive mode");
    check_index(src.material, g_.materials.size(), ctx, "material");
    p.material = src.material;
    if (src.extensions.count("KHR_draco_mesh_compression"))
      fail(ctx, ": extension KHR_draco_mesh_compression is not supported");

    auto pos_it = src.attributes.find("POSITION");
    if (pos_it == src.attributes.end()) fail(ctx, ": no POSITION attribute");
    const Decoded pos = attribute(ctx, "POSITION", pos_it->second, {3});
    p.vertex_count = pos.count;
    p.positions = to_floats(pos);

    for (const auto &kv : src.attributes) {
      const std::string &name = kv.first;
      const int acc = kv.second;
      if (name == "POSITION") continue;
      if (name == "NORMAL") {
        p.normals = to_floats(vertex_attribute(ctx, name, acc, {3}, p.vertex_count));
      } else if (name == "TANGENT") {
        p.tangents = to_floats(vertex_attribute(ctx, name, acc, {4}, p.vertex_count));
      } else if (name.rfind("TEXCOORD_", 0) == 0) {
        const int set = set_number(name, ctx);
        if (std::size_t(set) >= p.texcoords.size()) p.texcoords.resize(std::size_t(set) + 1);
        p.texcoords[std::size_t(set)] = to_floats(vertex_attribute(ctx, name, acc, {2}, p.vertex_count));
      } else if (name == "COLOR_0") {
        const Decoded c = vertex_attribute(ctx, name, acc, {3, 4}, p.vertex_count);
        expect_components(c, ctx + " COLOR_0", acc, true, {kU8, kU16}, {});
        p.colors = to_floats(c);
        p.color_components = c.ncomp;
      } else if (name.rfind("JOINTS_", 0) == 0 || name.rfind("WEIGHTS_", 0) == 0) {
        continue;  // below, as sets
      } else {
        const Decoded c = vertex_attribute(ctx, name, acc, {1, 2, 3, 4, 9, 16}, p.vertex_count);
        p.custom.push_back({name, c.ncomp, to_floats(c)});
        m_.notes.push_back(ctx + ": attribute " + name + " is kept as custom (not used)");
      }
    }
    skin_attributes(src, ctx, &p);
    indices(src, ctx, &p);
    morph_targets(src, ctx, &p);
    return p;
  }

  static int set_number(const std::string &name, const std::string &ctx) {
    const std::string digits = name.substr(name.find('_') + 1);
    if (digits.empty() || digits.size() > 2 || digits.find_first_not_of("0123456789") != std::string::npos)
      fail(ctx, ": attribute name ", name, " is not valid");
    return std::stoi(digits);
  }

  Decoded attribute(const std::string &ctx, const std::string &name, int acc, std::initializer_list<int> ncomp) {
    const std::string c = ctx + " " + name;
    Decoded d = r_.read(acc, c);
    expect_type(d, c, acc, ncomp);
    for (double v : d.values)
      if (!std::isfinite(v)) fail(c, ": accessor ", acc, " holds a non-finite value");
    return d;
  }

  Decoded vertex_attribute(const std::string &ctx, const std::string &name, int acc,
                           std::initializer_list<int> ncomp, std::size_t vertex_count) {
    Decoded d = attribute(ctx, name, acc, ncomp);
    if (d.count != vertex_count)
      fail(ctx, " ", name, ": accessor ", acc, " count ", d.count, " differs from POSITION count ", vertex_count);
    return d;
  }

  void skin_attributes(const tg::Primitive &src, const std::string &ctx, Primitive *p) {
    int sets = 0;
    while (src.attributes.count("JOINTS_" + std::to_string(sets)) ||
           src.attributes.count("WEIGHTS_" + std::to_string(sets)))
      sets++;
    for (const auto &kv : src.attributes)
      if ((kv.first.rfind("JOINTS_", 0) == 0 || kv.first.rfind("WEIGHTS_", 0) == 0) &&
          set_number(kv.first, ctx) >= sets)
        fail(ctx, ": attribute ", kv.first, " without the lower-numbered sets");
    if (sets == 0) return;
    const std::size_t n = p->vertex_count, w = std::size_t(4 * sets);
    p->joint_sets = sets;
    p->joints.assign(n * w, 0);
    p->weights.assign(n * w, 0.0f);
    for (int s = 0; s < sets; s++) {
      const std::string jn = "JOINTS_" + std::to_string(s), wn = "WEIGHTS_" + std::to_string(s);
      auto jt = src.attributes.find(jn), wt = src.attributes.find(wn);
      if (jt == src.attributes.end() || wt == src.attributes.end())
        fail(ctx, ": ", jt == src.attributes.end() ? jn : wn, " is missing (JOINTS_n and WEIGHTS_n come in pairs)");
      const Decoded j = vertex_attribute(ctx, jn, jt->second, {4}, n);
      expect_components(j, ctx + " " + jn, jt->second, false, {}, {kU8, kU16});
      const Decoded wd = vertex_attribute(ctx, wn, wt->second, {4}, n);
      expect_components(wd, ctx + " " + wn, wt->second, true, {kU8, kU16}, {});
      for (std::size_t v = 0; v < n; v++)
        for (std::size_t k = 0; k < 4; k++) {
          p->joints[v * w + std::size_t(4 * s) + k] = uint16_t(j.values[v * 4 + k]);
          p->weights[v * w + std::size_t(4 * s) + k] = float(wd.values[v * 4 + k]);
        }
    }
  }

  void indices(const tg::Primitive &src, const std::string &ctx, Primitive *p) {
    if (src.indices < 0) {
      p->indexed = false;
      p->indices.resize(p->vertex_count);
      for (std::size_t i = 0; i < p->vertex_count; i++) p->indices[i] = uint32_t(i);
    } else {
      const std::string c = ctx + " indices";
      const Decoded d = r_.read(src.indices, c);
      expect_type(d, c, src.indices, {1});
      expect_components(d, c, src.indices, false, {}, {kU8, kU16, kU32});
      p->indexed = true;
      p->indices.resize(d.count);
      for (std::size_t i = 0; i < d.count; i++) {
        if (d.values[i] >= double(p->vertex_count))
          fail(c, ": index ", u64(d.values[i]), " at ", i, " is not below the vertex count ", p->vertex_count);
        p->indices[i] = uint32_t(d.values[i]);
      }
    }
    const std::size_t n = p->indices.size();
    if (p->mode == MODE_TRIANGLES && n % 3 != 0)
      fail(ctx, ": TRIANGLES with ", n, " indices (not a multiple of 3)");
    if (p->mode == MODE_LINES && n % 2 != 0) fail(ctx, ": LINES with ", n, " indices (not a multiple of 2)");
  }

  void morph_targets(const tg::Primitive &src, const std::string &ctx, Primitive *p) {
    for (std::size_t t = 0; t < src.targets.size(); t++) {
      MorphTarget mt;
      const std::string c = ctx + " target " + std::to_string(t);
      for (const auto &kv : src.targets[t]) {
        if (kv.first == "POSITION")
          mt.positions = to_floats(vertex_attribute(c, kv.first, kv.second, {3}, p->vertex_count));
        else if (kv.first == "NORMAL")
          mt.normals = to_floats(vertex_attribute(c, kv.first, kv.second, {3}, p->vertex_count));
        else if (kv.first == "TANGENT")
          mt.tangents = to_floats(vertex_attribute(c, kv.first, kv.second, {3}, p->vertex_count));
        else {  // still checked, though not kept
          (void)vertex_attribute(c, kv.first, kv.second, {1, 2, 3, 4}, p->vertex_count);
          m_.notes.push_back(c + ": attribute " + kv.first + " is ignored");
        }
      }
      p->targets.push_back(std::move(mt));
    }
  }

  Mesh mesh(int i) {
    const tg::Mesh &src = g_.meshes[std::size_t(i)];
    Mesh m;
    m.name = src.name;
    if (src.primitives.empty()) fail("mesh ", i, ": has no primitives");
    for (std::size_t p = 0; p < src.primitives.size(); p++) m.primitives.push_back(primitive(i, int(p)));
    m.weights.assign(src.weights.begin(), src.weights.end());
    std::size_t targets = m.primitives.empty() ? 0 : m.primitives[0].targets.size();
    for (std::size_t p = 0; p < m.primitives.size(); p++)
      if (m.primitives[p].targets.size() != targets)
        fail("mesh ", i, ": primitives have different morph target counts");
    if (!m.weights.empty() && m.weights.size() != targets)
      fail("mesh ", i, ": ", m.weights.size(), " weights for ", targets, " morph targets");
    if (targets > 0)
      m_.notes.push_back("mesh " + std::to_string(i) + ": " + std::to_string(targets) +
                         " morph targets kept, not applied");
    return m;
  }

  Camera camera(int i) {
    const tg::Camera &src = g_.cameras[std::size_t(i)];
    Camera c;
    c.name = src.name;
    c.type = src.type;
    if (src.type == "perspective") {
      c.aspect_ratio = src.perspective.aspectRatio;
      c.yfov = src.perspective.yfov;
      c.znear = src.perspective.znear;
      c.zfar = src.perspective.zfar;
      if (!(c.yfov > 0) || !(c.znear > 0)) fail("camera ", i, ": perspective yfov and znear must be > 0");
    } else if (src.type == "orthographic") {
      c.xmag = src.orthographic.xmag;
      c.ymag = src.orthographic.ymag;
      c.znear = src.orthographic.znear;
      c.zfar = src.orthographic.zfar;
    } else {
      fail("camera ", i, ": type \"", src.type, "\" is not perspective or orthographic");
    }
    return c;
  }

  static std::array<double, 16> to_array(const glm::dmat4 &m) {
    std::array<double, 16> a;
    std::memcpy(a.data(), glm::value_ptr(m), sizeof a);
    return a;
  }

  void nodes() {
    const std::size_t n = g_.nodes.size();
    m_.nodes.resize(n);
    for (std::size_t i = 0; i < n; i++) {
      const tg::Node &src = g_.nodes[i];
      Node &d = m_.nodes[i];
      const std::string ctx = "node " + std::to_string(i);
      d.name = src.name;
      check_index(src.mesh, g_.meshes.size(), ctx, "mesh");
      check_index(src.skin, g_.skins.size(), ctx, "skin");
      check_index(src.camera, g_.cameras.size(), ctx, "camera");
      d.mesh = src.mesh, d.skin = src.skin, d.camera = src.camera;
      if (src.skin >= 0 && src.mesh < 0) fail(ctx, ": has a skin but no mesh");
      if (!src.matrix.empty() && src.matrix.size() != 16) fail(ctx, ": matrix must have 16 values");
      if (!src.translation.empty() && src.translation.size() != 3) fail(ctx, ": translation must have 3 values");
      if (!src.rotation.empty() && src.rotation.size() != 4) fail(ctx, ": rotation must have 4 values");
      if (!src.scale.empty() && src.scale.size() != 3) fail(ctx, ": scale must have 3 values");
      d.has_matrix = !src.matrix.empty();
      if (d.has_matrix) std::copy(src.matrix.begin(), src.matrix.end(), d.matrix.begin());
      if (!src.translation.empty()) std::copy(src.translation.begin(), src.translation.end(), d.translation.begin());
      if (!src.rotation.empty()) std::copy(src.rotation.begin(), src.rotation.end(), d.rotation.begin());
      if (!src.scale.empty()) std::copy(src.scale.begin(), src.scale.end(), d.scale.begin());
      d.weights.assign(src.weights.begin(), src.weights.end());
      if (d.has_matrix) {
        d.local_matrix = d.matrix;
      } else {
        const glm::dvec3 t(d.translation[0], d.translation[1], d.translation[2]);
        const glm::dquat q(d.rotation[3], d.rotation[0], d.rotation[1], d.rotation[2]);  // w, x, y, z
        const glm::dvec3 s(d.scale[0], d.scale[1], d.scale[2]);
        d.local_matrix = to_array(glm::translate(glm::dmat4(1.0), t) * glm::mat4_cast(q) *
                                  glm::scale(glm::dmat4(1.0), s));
      }
      for (int c : src.children) {
        if (c < 0 || std::size_t(c) >= n) fail(ctx, ": child ", c, " does not exist (", n, " nodes)");
        if (std::size_t(c) == i) fail(ctx, ": is its own child");
        if (m_.nodes[std::size_t(c)].parent >= 0)
          fail("node ", c, ": has two parents (", m_.nodes[std::size_t(c)].parent, " and ", i, ")");
        m_.nodes[std::size_t(c)].parent = int(i);
      }
      d.children = src.children;
    }
    // With one parent each, a cycle is a chain that never reaches a root.
    std::vector<int> depth(n, -1);
    for (std::size_t i = 0; i < n; i++) {
      std::size_t steps = 0;
      for (int p = int(i); p >= 0; p = m_.nodes[std::size_t(p)].parent)
        if (++steps > n) fail("node ", i, ": is part of a cycle in the node hierarchy");
    }
    // World matrices, parents first.
    std::vector<int> stack;
    for (std::size_t i = 0; i < n; i++)
      if (m_.nodes[i].parent < 0) stack.push_back(int(i));
    while (!stack.empty()) {
      const int i = stack.back();
      stack.pop_back();
      Node &d = m_.nodes[std::size_t(i)];
      glm::dmat4 local = glm::make_mat4(d.local_matrix.data());
      glm::dmat4 world = d.parent < 0 ? local : glm::make_mat4(m_.nodes[std::size_t(d.parent)].world_matrix.data()) * local;
      d.world_matrix = to_array(world);
      for (int c : d.children) stack.push_back(c);
    }
  }

  Skin skin(int i) {
    const tg::Skin &src = g_.skins[std::size_t(i)];
    const std::string ctx = "skin " + std::to_string(i);
    Skin s;
    s.name = src.name;
    if (src.joints.empty()) fail(ctx, ": has no joints");
    for (int j : src.joints)
      if (j < 0 || std::size_t(j) >= g_.nodes.size()) fail(ctx, ": joint node ", j, " does not exist");
    s.joints = src.joints;
    check_index(src.skeleton, g_.nodes.size(), ctx, "skeleton node");
    s.skeleton = src.skeleton;
    static const std::array<double, 16> identity{{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}};
    s.inverse_bind_matrices.assign(s.joints.size(), identity);
    if (src.inverseBindMatrices >= 0) {
      const std::string c = ctx + " inverseBindMatrices";
      const Decoded d = r_.read(src.inverseBindMatrices, c);
      expect_type(d, c, src.inverseBindMatrices, {16});
      expect_components(d, c, src.inverseBindMatrices, true, {}, {});
      if (d.count < s.joints.size())
        fail(c, ": accessor ", src.inverseBindMatrices, " has ", d.count, " matrices for ", s.joints.size(),
             " joints");
      for (std::size_t j = 0; j < s.joints.size(); j++)
        std::copy(d.values.begin() + std::ptrdiff_t(j * 16), d.values.begin() + std::ptrdiff_t(j * 16 + 16),
                  s.inverse_bind_matrices[j].begin());
    }
    return s;
  }

  // Joint indices index the skin's joints: one with weight above 0 must be in range; one with
  // weight 0 is harmless and is set to 0 so that consumers can index without checks.
  void check_skinned_joints() {
    for (std::size_t i = 0; i < m_.nodes.size(); i++) {
      const Node &nd = m_.nodes[i];
      if (nd.skin < 0) continue;
      const std::size_t count = m_.skins[std::size_t(nd.skin)].joints.size();
      Mesh &mesh = m_.meshes[std::size_t(nd.mesh)];
      for (std::size_t p = 0; p < mesh.primitives.size(); p++) {
        Primitive &pr = mesh.primitives[p];
        for (std::size_t k = 0; k < pr.joints.size(); k++)
          if (pr.joints[k] >= count && pr.weights[k] == 0.0f)
            pr.joints[k] = 0;
          else if (pr.joints[k] >= count)
            fail("mesh ", nd.mesh, " primitive ", p, ": joint index ", pr.joints[k], " (vertex ",
                 k / std::size_t(4 * pr.joint_sets), ") is not below the joint count ", count, " of skin ", nd.skin,
                 " (node ", i, ")");
      }
    }
  }

  AnimationSampler anim_sampler(int ai, int si, const std::string &path, std::size_t targets) {
    const tg::AnimationSampler &src = g_.animations[std::size_t(ai)].samplers[std::size_t(si)];
    const std::string ctx = "animation " + std::to_string(ai) + " sampler " + std::to_string(si);
    AnimationSampler s;
    s.interpolation = src.interpolation.empty() ? "LINEAR" : src.interpolation;
    if (s.interpolation != "LINEAR" && s.interpolation != "STEP" && s.interpolation != "CUBICSPLINE")
      fail(ctx, ": interpolation \"", s.interpolation, "\" is not LINEAR, STEP or CUBICSPLINE");
    const Decoded in = r_.read(src.input, ctx + " input");
    expect_type(in, ctx + " input", src.input, {1});
    expect_components(in, ctx + " input", src.input, true, {}, {});
    s.times = to_floats(in);
    for (std::size_t k = 0; k < s.times.size(); k++) {
      if (!std::isfinite(s.times[k]) || s.times[k] < 0) fail(ctx, ": input time ", s.times[k], " at key ", k, " is invalid");
      if (k > 0 && s.times[k] < s.times[k - 1]) fail(ctx, ": input times decrease at key ", k);
    }
    if (s.times.empty()) fail(ctx, ": input has no keys");
    const Decoded out = r_.read(src.output, ctx + " output");
    if (path == "translation" || path == "scale") {
      expect_type(out, ctx + " output", src.output, {3});
      expect_components(out, ctx + " output", src.output, true, {}, {});
    } else if (path == "rotation") {
      expect_type(out, ctx + " output", src.output, {4});
      expect_components(out, ctx + " output", src.output, true, {kI8, kU8, kI16, kU16}, {});
    } else {
      expect_type(out, ctx + " output", src.output, {1});
      expect_components(out, ctx + " output", src.output, true, {kI8, kU8, kI16, kU16}, {});
    }
    s.components = out.ncomp;
    s.elements_per_key = path == "weights" ? int(targets) : 1;
    if (s.elements_per_key == 0) fail(ctx, ": animates weights of a mesh without morph targets");
    const std::size_t per_key = std::size_t(s.elements_per_key) * (s.interpolation == "CUBICSPLINE" ? 3 : 1);
    if (out.count != s.times.size() * per_key)
      fail(ctx, ": output count ", out.count, " does not match ", s.times.size(), " keys x ", per_key, " (",
           s.interpolation, ")");
    for (double v : out.values)
      if (!std::isfinite(v)) fail(ctx, ": output holds a non-finite value");
    s.output = to_floats(out);
    const std::size_t block = std::size_t(s.elements_per_key) * std::size_t(s.components);
    if (s.interpolation == "CUBICSPLINE") {
      for (std::size_t k = 0; k < s.times.size(); k++) {
        auto at = s.output.begin() + std::ptrdiff_t(3 * k * block);
        s.in_tangents.insert(s.in_tangents.end(), at, at + std::ptrdiff_t(block));
        s.values.insert(s.values.end(), at + std::ptrdiff_t(block), at + std::ptrdiff_t(2 * block));
        s.out_tangents.insert(s.out_tangents.end(), at + std::ptrdiff_t(2 * block), at + std::ptrdiff_t(3 * block));
      }
    } else {
      s.values = s.output;
    }
    return s;
  }

  Animation animation(int ai) {
    const tg::Animation &src = g_.animations[std::size_t(ai)];
    const std::string ctx = "animation " + std::to_string(ai);
    Animation a;
    a.name = src.name;
    a.samplers.resize(src.samplers.size());
    std::vector<std::string> sampler_path(src.samplers.size());
    for (std::size_t c = 0; c < src.channels.size(); c++) {
      const tg::AnimationChannel &ch = src.channels[c];
      const std::string cc = ctx + " channel " + std::to_string(c);
      if (ch.sampler < 0 || std::size_t(ch.sampler) >= src.samplers.size())
        fail(cc, ": sampler ", ch.sampler, " does not exist (", src.samplers.size(), " samplers)");
      if (ch.target_node < 0 || std::size_t(ch.target_node) >= g_.nodes.size())
        fail(cc, ": target node ", ch.target_node, " does not exist (", g_.nodes.size(), " nodes)");
      if (ch.target_path != "translation" && ch.target_path != "rotation" && ch.target_path != "scale" &&
          ch.target_path != "weights")
        fail(cc, ": target path \"", ch.target_path, "\" is not supported");
      std::size_t targets = 0;
      if (ch.target_path == "weights") {
        const int mesh = m_.nodes[std::size_t(ch.target_node)].mesh;
        if (mesh < 0) fail(cc, ": animates weights of node ", ch.target_node, " that has no mesh");
        const Mesh &m = m_.meshes[std::size_t(mesh)];
        targets = m.primitives.empty() ? 0 : m.primitives[0].targets.size();
      }
      std::string &seen = sampler_path[std::size_t(ch.sampler)];
      if (seen.empty()) {
        a.samplers[std::size_t(ch.sampler)] = anim_sampler(ai, ch.sampler, ch.target_path, targets);
        seen = ch.target_path;
      } else if ((seen == "rotation") != (ch.target_path == "rotation") ||
                 (seen == "weights") != (ch.target_path == "weights")) {
        fail(cc, ": sampler ", ch.sampler, " is shared by ", seen, " and ", ch.target_path, " channels");
      }
      AnimationChannel out;
      out.sampler = ch.sampler;
      out.target_node = ch.target_node;
      out.path = ch.target_path;
      a.channels.push_back(out);
    }
    for (std::size_t s = 0; s < src.samplers.size(); s++) {
      if (sampler_path[s].empty()) {  // not used by a channel: still decoded, shape from its output
        const tg::Accessor *o = (src.samplers[s].output >= 0 && std::size_t(src.samplers[s].output) < g_.accessors.size())
                                    ? &g_.accessors[std::size_t(src.samplers[s].output)] : nullptr;
        const char *path = o && o->type == TINYGLTF_TYPE_VEC4 ? "rotation" : "translation";
        a.samplers[s] = anim_sampler(ai, int(s), path, 0);
        m_.notes.push_back(ctx + " sampler " + std::to_string(s) + ": not used by any channel");
      }
      a.duration = std::max(a.duration, a.samplers[s].times.back());
    }
    return a;
  }

  void scenes() {
    for (std::size_t s = 0; s < g_.scenes.size(); s++)
      for (int r : g_.scenes[s].nodes) {
        if (r < 0 || std::size_t(r) >= m_.nodes.size())
          fail("scene ", s, ": node ", r, " does not exist (", m_.nodes.size(), " nodes)");
        if (m_.nodes[std::size_t(r)].parent >= 0)
          fail("scene ", s, ": node ", r, " is a root but also the child of node ", m_.nodes[std::size_t(r)].parent);
      }
    if (g_.defaultScene >= 0 && std::size_t(g_.defaultScene) >= g_.scenes.size())
      fail("scene ", g_.defaultScene, " (the default scene) does not exist (", g_.scenes.size(), " scenes)");
    if (!g_.scenes.empty()) {
      m_.scene = g_.defaultScene >= 0 ? g_.defaultScene : 0;
      m_.scene_roots = g_.scenes[std::size_t(m_.scene)].nodes;
    } else {
      for (std::size_t i = 0; i < m_.nodes.size(); i++)
        if (m_.nodes[i].parent < 0) m_.scene_roots.push_back(int(i));
    }
  }

  const tg::Model &g_;
  AccessorReader r_;
  Model &m_;
};

}  // namespace

std::vector<uint32_t> Primitive::triangle_list() const {
  std::vector<uint32_t> out;
  const std::size_t n = indices.size();
  if (mode == MODE_TRIANGLES) {
    out.assign(indices.begin(), indices.begin() + std::ptrdiff_t(n / 3 * 3));
  } else if (mode == MODE_TRIANGLE_STRIP) {
    for (std::size_t i = 0; i + 2 < n; i++) {  // glTF: p_i, p_{i+(1+i%2)}, p_{i+(2-i%2)}
      out.push_back(indices[i]);
      out.push_back(indices[i + 1 + i % 2]);
      out.push_back(indices[i + 2 - i % 2]);
    }
  } else if (mode == MODE_TRIANGLE_FAN) {
    for (std::size_t i = 0; i + 2 < n; i++) {  // glTF: p_{i+1}, p_{i+2}, p_0
      out.push_back(indices[i + 1]);
      out.push_back(indices[i + 2]);
      out.push_back(indices[0]);
    }
  }
  return out;
}

std::vector<uint32_t> Primitive::line_list() const {
  std::vector<uint32_t> out;
  const std::size_t n = indices.size();
  if (mode == MODE_LINES) {
    out.assign(indices.begin(), indices.begin() + std::ptrdiff_t(n / 2 * 2));
  } else if (mode == MODE_LINE_STRIP || mode == MODE_LINE_LOOP) {
    for (std::size_t i = 0; i + 1 < n; i++) {
      out.push_back(indices[i]);
      out.push_back(indices[i + 1]);
    }
    if (mode == MODE_LINE_LOOP && n >= 2) {
      out.push_back(indices[n - 1]);
      out.push_back(indices[0]);
    }
  }
  return out;
}

const std::vector<std::string> &supported_extensions() { return kSupported; }

Model load_memory(const uint8_t *bytes, std::size_t size, const std::string &base_dir) {
  if (size > 0x7fffffffu) fail("file is larger than 2 GiB");
  tg::TinyGLTF loader;
  tg::Model g;
  std::string err, warn;
  bool ok;
  const bool binary = size >= 4 && std::memcmp(bytes, "glTF", 4) == 0;
  if (binary) {
    // tinygltf 2.7 trusts the GLB header's lengths; check them first (and every chunk).
    if (size < 20) fail("GLB: truncated header (", size, " bytes, need at least 20)");
    uint32_t version, length, json_len, json_type;
    std::memcpy(&version, bytes + 4, 4);
    std::memcpy(&length, bytes + 8, 4);
    std::memcpy(&json_len, bytes + 12, 4);
    std::memcpy(&json_type, bytes + 16, 4);
    if (version != 2) fail("GLB: version ", version, " is not 2");
    if (length != size) fail("GLB: header length ", length, " differs from the file size ", size, " (truncated?)");
    if (json_type != 0x4E4F534Au) fail("GLB: first chunk is not JSON");
    u64 at = 12;
    int chunk = 0;
    while (at < size) {
      if (at + 8 > size) fail("GLB: chunk ", chunk, " header at ", at, " is truncated");
      uint32_t clen;
      std::memcpy(&clen, bytes + at, 4);
      if (at + 8 + u64(clen) > size)
        fail("GLB: chunk ", chunk, " (", clen, " bytes at ", at + 8, ") exceeds the file size ", size);
      at += 8 + u64(clen);
      chunk++;
    }
    ok = loader.LoadBinaryFromMemory(&g, &err, &warn, bytes, unsigned(size), base_dir);
  } else {
    ok = loader.LoadASCIIFromString(&g, &err, &warn, reinterpret_cast<const char *>(bytes), unsigned(size), base_dir);
  }
  if (!ok) fail(first_line(err.empty() ? warn : err));
  Model m;
  Builder(g, &m).run();
  if (!warn.empty()) {
    std::istringstream is(warn);
    std::string line;
    while (std::getline(is, line))
      if (!line.empty()) m.notes.push_back("tinygltf: " + line);
  }
  return m;
}

Model load_file(const std::string &path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) fail("cannot open ", path);
  std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  if (f.bad()) fail("cannot read ", path);
  if (bytes.empty()) fail("file is empty");
  const std::size_t slash = path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? std::string(".") : path.substr(0, slash);
  return load_memory(bytes.data(), bytes.size(), dir);
}

}  // namespace fxgltf
