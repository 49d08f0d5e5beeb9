// The C++ glTF importer (libfxgltf.a) as the simulator uses it. Built for host and for the
// sanitizer profile, so every malformed input below also runs under ASan + UBSan: whatever
// the bytes, load_memory either returns a model or throws fxgltf::Error (one line).
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include "../../host_tools/importer/fx_gltf_import.h"

namespace {

const std::string kShared = "../shared/models/";

bool read_file(const std::string &path, std::vector<uint8_t> *out) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return false;
  out->assign(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
  return true;
}

// Loads bytes; returns "" on success or the error message (checked to be one line).
std::string try_load(const std::vector<uint8_t> &bytes, const std::string &dir = ".") {
  try {
    fxgltf::Model m = fxgltf::load_memory(bytes.data(), bytes.size(), dir);
    for (const auto &mesh : m.meshes)
      for (const auto &p : mesh.primitives)
        for (uint32_t i : p.indices) EXPECT_LT(i, p.vertex_count);
    return "";
  } catch (const fxgltf::Error &e) {
    const std::string msg = e.what();
    EXPECT_FALSE(msg.empty());
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    return msg;
  }
}

fxgltf::Primitive indexed(int mode, std::vector<uint32_t> idx) {
  fxgltf::Primitive p;
  p.mode = mode;
  p.indices = std::move(idx);
  p.vertex_count = 8;
  return p;
}

TEST(ImporterModes, StripFanAndLinesFollowTheGltfRules) {
  EXPECT_EQ(indexed(fxgltf::MODE_TRIANGLE_STRIP, {0, 1, 2, 3, 4}).triangle_list(),
            (std::vector<uint32_t>{0, 1, 2, 1, 3, 2, 2, 3, 4}));  // p_i, p_{i+1+i%2}, p_{i+2-i%2}
  EXPECT_EQ(indexed(fxgltf::MODE_TRIANGLE_FAN, {0, 1, 2, 3}).triangle_list(),
            (std::vector<uint32_t>{1, 2, 0, 2, 3, 0}));
  EXPECT_EQ(indexed(fxgltf::MODE_TRIANGLES, {5, 6, 7}).triangle_list(), (std::vector<uint32_t>{5, 6, 7}));
  EXPECT_TRUE(indexed(fxgltf::MODE_POINTS, {0, 1, 2}).triangle_list().empty());
  EXPECT_TRUE(indexed(fxgltf::MODE_TRIANGLE_STRIP, {0, 1}).triangle_list().empty());
  EXPECT_EQ(indexed(fxgltf::MODE_LINE_LOOP, {0, 1, 2}).line_list(), (std::vector<uint32_t>{0, 1, 1, 2, 2, 0}));
  EXPECT_EQ(indexed(fxgltf::MODE_LINE_STRIP, {0, 1, 2}).line_list(), (std::vector<uint32_t>{0, 1, 1, 2}));
  EXPECT_EQ(indexed(fxgltf::MODE_LINES, {0, 1, 2, 3}).line_list(), (std::vector<uint32_t>{0, 1, 2, 3}));
  EXPECT_TRUE(indexed(fxgltf::MODE_TRIANGLES, {0, 1, 2}).line_list().empty());
}

TEST(ImporterFiles, FoxHasItsSkinAnimationsAndTexture) {
  std::vector<uint8_t> probe;
  const std::string path = kShared + "khronos/Fox/glTF-Binary/Fox.glb";
  if (!read_file(path, &probe)) GTEST_SKIP() << path << " is not there";
  const fxgltf::Model m = fxgltf::load_file(path);
  ASSERT_EQ(m.meshes.size(), 1u);
  const fxgltf::Primitive &p = m.meshes[0].primitives[0];
  EXPECT_EQ(p.vertex_count, 1728u);
  EXPECT_EQ(p.triangle_list().size(), 576u * 3);
  EXPECT_EQ(p.joint_sets, 1);
  ASSERT_EQ(m.skins.size(), 1u);
  EXPECT_EQ(m.skins[0].joints.size(), 24u);
  EXPECT_EQ(m.skins[0].inverse_bind_matrices.size(), 24u);
  EXPECT_EQ(m.animations.size(), 3u);
  ASSERT_EQ(m.images.size(), 1u);
  EXPECT_EQ(m.images[0].rgba.size(), std::size_t(m.images[0].width) * m.images[0].height * 4);
  for (uint16_t j : p.joints) EXPECT_LT(j, 24u);
}

TEST(ImporterFiles, MissingFileIsAnError) {
  EXPECT_THROW(fxgltf::load_file("/nonexistent/x.glb"), fxgltf::Error);
}

TEST(ImporterRobustness, EveryPrefixOfAGlbFailsCleanly) {
  std::vector<uint8_t> glb;
  if (!read_file(kShared + "khronos/BoxTextured/glTF-Binary/BoxTextured.glb", &glb)) GTEST_SKIP();
  EXPECT_EQ(try_load(glb), "");
  for (std::size_t cut = 0; cut < glb.size(); cut += (cut < 2048 ? 1 : 97)) {
    std::vector<uint8_t> part(glb.begin(), glb.begin() + std::ptrdiff_t(cut));
    EXPECT_NE(try_load(part), "") << "cut at " << cut;
  }
}

// Random byte changes (fixed seed) anywhere in small GLBs: a model or an Error, nothing else.
TEST(ImporterRobustness, CorruptedBytesGiveAModelOrAnError) {
  const char *files[] = {"khronos/Box/glTF-Binary/Box.glb", "khronos/BoxAnimated/glTF-Binary/BoxAnimated.glb",
                         "khronos/RiggedSimple/glTF-Binary/RiggedSimple.glb",
                         "khronos/AnimatedMorphCube/glTF-Binary/AnimatedMorphCube.glb",
                         "malformed/tinygltf/singleBlendshapeCube_sparse.glb"};
  std::mt19937 rng(12345);
  int errors = 0, loaded = 0;
  for (const char *name : files) {
    std::vector<uint8_t> glb;
    if (!read_file(kShared + name, &glb)) GTEST_SKIP();
    for (int trial = 0; trial < 300; trial++) {
      std::vector<uint8_t> bad = glb;
      const int flips = 1 + int(rng() % 4);
      for (int f = 0; f < flips; f++) {
        // Half the changes hit the header and JSON chunk, where the structure is.
        const std::size_t at = (rng() % 2) ? rng() % std::min<std::size_t>(bad.size(), 1500) : rng() % bad.size();
        bad[at] = uint8_t(rng());
      }
      (try_load(bad).empty() ? loaded : errors)++;
    }
  }
  EXPECT_GT(errors, 100);  // most changes are caught...
  EXPECT_GT(loaded, 10);   // ...and changes to vertex values are not errors
}

TEST(ImporterRobustness, MalformedJsonTexts) {
  const char *texts[] = {
      "", "{", "[]", "null", "{\"asset\":{}}", "{\"asset\":{\"version\":\"2.0\"},\"meshes\":[{}]}",
      "{\"asset\":{\"version\":\"2.0\"},\"accessors\":[{\"count\":-1,\"componentType\":5126,\"type\":\"VEC3\"}]}",
      "{\"asset\":{\"version\":\"2.0\"},\"nodes\":[{\"children\":[0]}]}",
      "{\"asset\":{\"version\":\"2.0\"},\"nodes\":[{\"children\":[1]},{\"children\":[0]}]}",
      "{\"asset\":{\"version\":\"2.0\"},\"buffers\":[{\"byteLength\":4,\"uri\":\"data:application/octet-stream;base64,AAAA\"}],"
      "\"bufferViews\":[{\"buffer\":0,\"byteLength\":4}],"
      "\"accessors\":[{\"bufferView\":0,\"count\":1000000000,\"componentType\":5126,\"type\":\"MAT4\"}],"
      "\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0}}]}]}",
      "{\"asset\":{\"version\":\"2.0\"},\"accessors\":[{\"count\":4000000000,\"componentType\":5126,\"type\":\"VEC3\"}],"
      "\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0}}]}]}",
  };
  for (const char *t : texts) {
    std::vector<uint8_t> bytes(t, t + std::strlen(t));
    EXPECT_NE(try_load(bytes), "") << t;
  }
}

TEST(ImporterErrors, MessagesNameTheProblem) {
  const std::string doc =
      "{\"asset\":{\"version\":\"2.0\"},\"buffers\":[{\"byteLength\":840,\"uri\":\"data:application/"
      "octet-stream;base64," +
      std::string(1120, 'A') +
      "\"}],\"bufferViews\":[{\"buffer\":0,\"byteLength\":840},{\"buffer\":0,\"byteLength\":960}],"
      "\"accessors\":[{\"bufferView\":0,\"count\":70,\"componentType\":5126,\"type\":\"VEC3\"},"
      "{\"bufferView\":1,\"count\":80,\"componentType\":5126,\"type\":\"VEC3\"}],"
      "\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":1}}]}]}";
  std::vector<uint8_t> bytes(doc.begin(), doc.end());
  EXPECT_EQ(try_load(bytes),
            "mesh 0 primitive 0 POSITION: accessor 1: bufferView 1 range 0..960 exceeds buffer 0 size 840");
}

}  // namespace
