// fx_gltf_import: the one glTF 2.0 importer of fixel (host side, C++17).
//
// Reads .gltf (external files and data-URI buffers) and .glb with tinygltf, validates every
// index and byte range before it is read, and returns a plain C++ model (std::vector based)
// with vertex data decoded to float, images decoded to RGBA8 and glTF defaults applied.
// Used by the Python tools (extension fixel._gltf) and by C++ host programs (libfxgltf.a),
// so there is never a second parser.
//
// Every problem throws fxgltf::Error with a one-line message naming what is wrong, e.g.
//   "accessor 3: bufferView 2 range 0..960 exceeds buffer 0 size 840".
// The message does not name the file: callers add it.
#ifndef FX_GLTF_IMPORT_H
#define FX_GLTF_IMPORT_H

#include <array>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace fxgltf {

// The one exception type of the importer; what() is a single line.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string &message) : std::runtime_error(message) {}
};

// glTF primitive modes (the values of the glTF spec).
enum Mode : int {
  MODE_POINTS = 0,
  MODE_LINES = 1,
  MODE_LINE_LOOP = 2,
  MODE_LINE_STRIP = 3,
  MODE_TRIANGLES = 4,
  MODE_TRIANGLE_STRIP = 5,
  MODE_TRIANGLE_FAN = 6,
};

// Sampler constants (OpenGL enums, as glTF stores them).
enum : int {
  FILTER_NEAREST = 9728,
  FILTER_LINEAR = 9729,
  FILTER_NEAREST_MIPMAP_NEAREST = 9984,
  FILTER_LINEAR_MIPMAP_NEAREST = 9985,
  FILTER_NEAREST_MIPMAP_LINEAR = 9986,
  FILTER_LINEAR_MIPMAP_LINEAR = 9987,
  WRAP_CLAMP_TO_EDGE = 33071,
  WRAP_MIRRORED_REPEAT = 33648,
  WRAP_REPEAT = 10497,
};

// One morph target: per-vertex displacements (3 floats per vertex, empty when absent).
struct MorphTarget {
  std::vector<float> positions;
  std::vector<float> normals;
  std::vector<float> tangents;
};

struct Primitive {
  int mode = MODE_TRIANGLES;
  int material = -1;             // index into Model::materials, -1: the glTF default material
  std::size_t vertex_count = 0;
  std::vector<float> positions;  // 3 per vertex (always present)
  std::vector<float> normals;    // 3 per vertex, or empty
  std::vector<float> tangents;   // 4 per vertex, or empty
  // TEXCOORD_n sets, 2 floats per vertex each; texcoords[0] is UV0 (empty vector if absent).
  std::vector<std::vector<float>> texcoords;
  std::vector<float> colors;     // COLOR_0 as float 0..1, color_components (3 or 4) per vertex
  int color_components = 0;      // 0 when there is no COLOR_0
  // JOINTS_n / WEIGHTS_n: joint_sets sets of 4 per vertex, interleaved per vertex
  // (vertex v, set s, k = 0..3 at [v * 4 * joint_sets + 4 * s + k]).
  int joint_sets = 0;
  std::vector<uint16_t> joints;
  std::vector<float> weights;
  // Indices as declared; generated 0..vertex_count-1 when the file has none (indexed = false).
  std::vector<uint32_t> indices;
  bool indexed = false;
  std::vector<MorphTarget> targets;  // kept, not applied by the importer
  // Attributes glTF does not define (e.g. _TEMPERATURE), checked like the others and kept.
  struct Custom {
    std::string name;
    int components = 0;
    std::vector<float> values;  // components per vertex
  };
  std::vector<Custom> custom;

  bool is_triangles() const { return mode >= MODE_TRIANGLES; }
  bool is_lines() const { return mode >= MODE_LINES && mode <= MODE_LINE_STRIP; }
  // The primitive as a triangle list (3 indices per triangle, the glTF winding rules for
  // strips and fans); empty for points and lines.
  std::vector<uint32_t> triangle_list() const;
  // The primitive as a line list (2 indices per segment); empty for other modes.
  std::vector<uint32_t> line_list() const;
};

struct Mesh {
  std::string name;
  std::vector<Primitive> primitives;
  std::vector<float> weights;  // default morph weights (one per target), may be empty
};

struct TextureRef {
  int index = -1;     // into Model::textures, -1: none
  int texcoord = 0;   // which TEXCOORD_n set
  double scale = 1.0; // normal texture scale / occlusion strength, 1 otherwise
};

struct Material {
  std::string name;
  std::array<double, 4> base_color_factor{{1, 1, 1, 1}};
  TextureRef base_color_texture;
  double metallic_factor = 1.0;
  double roughness_factor = 1.0;
  TextureRef metallic_roughness_texture;
  TextureRef normal_texture;
  TextureRef occlusion_texture;
  std::array<double, 3> emissive_factor{{0, 0, 0}};
  TextureRef emissive_texture;
  std::string alpha_mode = "OPAQUE";  // OPAQUE, MASK or BLEND
  double alpha_cutoff = 0.5;
  bool double_sided = false;
  bool unlit = false;                 // KHR_materials_unlit
};

struct Sampler {
  std::string name;
  // Filters: the file's value, or the default below when the file leaves it undefined
  // (glTF gives no default; these are what viewers use). *_defined says which.
  int mag_filter = FILTER_LINEAR;
  int min_filter = FILTER_LINEAR_MIPMAP_LINEAR;
  bool mag_filter_defined = false;
  bool min_filter_defined = false;
  int wrap_s = WRAP_REPEAT;
  int wrap_t = WRAP_REPEAT;
};

struct Texture {
  std::string name;
  int source = -1;   // into Model::images, -1 when the file gives none
  int sampler = -1;  // into Model::samplers, -1: the default sampler (resolved below)
  Sampler resolved_sampler;  // the effective sampler (a copy, defaults applied)
};

struct Image {
  std::string name;
  std::string uri;        // as in the file (empty for images stored in a buffer view)
  std::string mime_type;
  int width = 0;
  int height = 0;
  std::vector<uint8_t> rgba;  // width * height * 4, row 0 at the top
};

struct Node {
  std::string name;
  int parent = -1;
  std::vector<int> children;
  int mesh = -1;
  int skin = -1;
  int camera = -1;
  bool has_matrix = false;  // the file gave a matrix (TRS then keep their defaults)
  std::array<double, 16> matrix{{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}};  // column-major
  std::array<double, 3> translation{{0, 0, 0}};
  std::array<double, 4> rotation{{0, 0, 0, 1}};  // quaternion x, y, z, w
  std::array<double, 3> scale{{1, 1, 1}};
  std::vector<float> weights;  // morph weights of this instance, may be empty
  std::array<double, 16> local_matrix{};  // matrix, or T * R * S; column-major
  std::array<double, 16> world_matrix{};  // parent's world_matrix * local_matrix
};

struct Skin {
  std::string name;
  std::vector<int> joints;  // node indices
  std::vector<std::array<double, 16>> inverse_bind_matrices;  // one per joint (identity if absent)
  int skeleton = -1;
};

struct AnimationChannel {
  int sampler = -1;
  int target_node = -1;
  std::string path;  // translation, rotation, scale or weights
};

struct AnimationSampler {
  std::string interpolation = "LINEAR";  // STEP, LINEAR or CUBICSPLINE
  std::vector<float> times;              // input, seconds, non-decreasing
  int components = 0;                    // floats per output element (3, 4 or 1)
  int elements_per_key = 1;              // 1, or the morph target count for weights
  std::vector<float> output;             // the output accessor as stored (floats)
  // output split per key: values, and for CUBICSPLINE the in/out tangents (else empty);
  // each holds times.size() * elements_per_key * components floats.
  std::vector<float> values;
  std::vector<float> in_tangents;
  std::vector<float> out_tangents;
};

struct Animation {
  std::string name;
  std::vector<AnimationChannel> channels;
  std::vector<AnimationSampler> samplers;
  float duration = 0;  // the largest input time
};

struct Camera {
  std::string name;
  std::string type;  // perspective or orthographic
  double aspect_ratio = 0, yfov = 0;  // perspective (aspect 0: not given)
  double xmag = 0, ymag = 0;          // orthographic
  double znear = 0, zfar = 0;         // zfar 0: infinite (perspective only)
};

struct Model {
  std::string generator;
  std::vector<std::string> extensions_used;
  std::vector<std::string> extensions_required;
  std::vector<Mesh> meshes;
  std::vector<Material> materials;
  std::vector<Texture> textures;
  std::vector<Image> images;
  std::vector<Sampler> samplers;
  std::vector<Node> nodes;
  std::vector<Skin> skins;
  std::vector<Animation> animations;
  std::vector<Camera> cameras;
  std::vector<int> scene_roots;  // root nodes of the default scene (or of every parentless node)
  int scene = -1;                // the default scene index, -1 if the file has no scenes
  // Things that were read and kept but that the importer did not apply or understand
  // (e.g. morph targets, unknown optional extensions), one line each.
  std::vector<std::string> notes;
};

// Required extensions the importer supports (their data is decoded as usual).
const std::vector<std::string> &supported_extensions();

// Loads a .gltf or .glb file (detected from its first bytes, not its name).
Model load_file(const std::string &path);
// Loads from memory; base_dir is where external URIs are resolved ("" is the cwd).
Model load_memory(const uint8_t *bytes, std::size_t size, const std::string &base_dir);

}  // namespace fxgltf

#endif
