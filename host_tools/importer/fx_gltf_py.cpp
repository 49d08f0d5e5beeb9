// fixel._gltf: the C++ importer exposed to Python. load(path) returns plain dicts and lists
// with numpy arrays; fixel/gltf.py turns them into documented classes. Importer errors become
// fixel._gltf.GltfError (a ValueError) carrying the one-line message.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "fx_gltf_import.h"

namespace py = pybind11;

namespace {

template <typename T>
py::array_t<T> array(const std::vector<T> &v, std::vector<py::ssize_t> shape) {
  return py::array_t<T>(shape, v.data());
}

template <typename T, std::size_t N>
py::array_t<T> array(const std::array<T, N> &v) {
  return py::array_t<T>(std::vector<py::ssize_t>{py::ssize_t(N)}, v.data());
}

// Column-major 16 doubles -> a 4x4 numpy matrix indexed [row, column].
py::array_t<double> matrix4(const std::array<double, 16> &m) {
  py::array_t<double> out({4, 4});
  auto a = out.mutable_unchecked<2>();
  for (int c = 0; c < 4; c++)
    for (int r = 0; r < 4; r++) a(r, c) = m[std::size_t(c * 4 + r)];
  return out;
}

py::ssize_t rows(std::size_t values, std::size_t width) { return py::ssize_t(width ? values / width : 0); }

py::dict texref(const fxgltf::TextureRef &t) {
  py::dict d;
  d["index"] = t.index;
  d["texcoord"] = t.texcoord;
  d["scale"] = t.scale;
  return d;
}

py::dict primitive(const fxgltf::Primitive &p) {
  py::dict d;
  const py::ssize_t n = py::ssize_t(p.vertex_count);
  d["mode"] = p.mode;
  d["material"] = p.material;
  d["vertex_count"] = p.vertex_count;
  d["positions"] = array(p.positions, {n, 3});
  d["normals"] = p.normals.empty() ? py::object(py::none()) : py::object(array(p.normals, {n, 3}));
  d["tangents"] = p.tangents.empty() ? py::object(py::none()) : py::object(array(p.tangents, {n, 4}));
  py::list texcoords;
  for (const auto &t : p.texcoords)
    texcoords.append(t.empty() ? py::object(py::none()) : py::object(array(t, {n, 2})));
  d["texcoords"] = texcoords;
  d["colors"] = p.color_components ? py::object(array(p.colors, {n, p.color_components})) : py::object(py::none());
  const py::ssize_t w = 4 * p.joint_sets;
  d["joints"] = p.joint_sets ? py::object(array(p.joints, {n, w})) : py::object(py::none());
  d["weights"] = p.joint_sets ? py::object(array(p.weights, {n, w})) : py::object(py::none());
  d["indices"] = array(p.indices, {py::ssize_t(p.indices.size())});
  d["indexed"] = p.indexed;
  const std::vector<uint32_t> tris = p.triangle_list(), lines = p.line_list();
  d["triangles"] = array(tris, {rows(tris.size(), 3), 3});
  d["lines"] = array(lines, {rows(lines.size(), 2), 2});
  py::list targets;
  for (const auto &t : p.targets) {
    py::dict td;
    td["positions"] = t.positions.empty() ? py::object(py::none()) : py::object(array(t.positions, {n, 3}));
    td["normals"] = t.normals.empty() ? py::object(py::none()) : py::object(array(t.normals, {n, 3}));
    td["tangents"] = t.tangents.empty() ? py::object(py::none()) : py::object(array(t.tangents, {n, 3}));
    targets.append(td);
  }
  d["targets"] = targets;
  py::dict custom;
  for (const auto &c : p.custom) custom[py::str(c.name)] = array(c.values, {n, c.components});
  d["custom"] = custom;
  return d;
}

py::dict sampler(const fxgltf::Sampler &s) {
  py::dict d;
  d["name"] = s.name;
  d["mag_filter"] = s.mag_filter;
  d["min_filter"] = s.min_filter;
  d["mag_filter_defined"] = s.mag_filter_defined;
  d["min_filter_defined"] = s.min_filter_defined;
  d["wrap_s"] = s.wrap_s;
  d["wrap_t"] = s.wrap_t;
  return d;
}

py::dict to_python(const fxgltf::Model &m) {
  py::dict out;
  out["generator"] = m.generator;
  out["extensions_used"] = m.extensions_used;
  out["extensions_required"] = m.extensions_required;
  out["notes"] = m.notes;
  out["scene"] = m.scene;
  out["scene_roots"] = m.scene_roots;

  py::list meshes;
  for (const auto &mesh : m.meshes) {
    py::dict d;
    d["name"] = mesh.name;
    py::list prims;
    for (const auto &p : mesh.primitives) prims.append(primitive(p));
    d["primitives"] = prims;
    d["weights"] = array(mesh.weights, {py::ssize_t(mesh.weights.size())});
    meshes.append(d);
  }
  out["meshes"] = meshes;

  py::list materials;
  for (const auto &mt : m.materials) {
    py::dict d;
    d["name"] = mt.name;
    d["base_color_factor"] = array(mt.base_color_factor);
    d["base_color_texture"] = texref(mt.base_color_texture);
    d["metallic_factor"] = mt.metallic_factor;
    d["roughness_factor"] = mt.roughness_factor;
    d["metallic_roughness_texture"] = texref(mt.metallic_roughness_texture);
    d["normal_texture"] = texref(mt.normal_texture);
    d["occlusion_texture"] = texref(mt.occlusion_texture);
    d["emissive_factor"] = array(mt.emissive_factor);
    d["emissive_texture"] = texref(mt.emissive_texture);
    d["alpha_mode"] = mt.alpha_mode;
    d["alpha_cutoff"] = mt.alpha_cutoff;
    d["double_sided"] = mt.double_sided;
    d["unlit"] = mt.unlit;
    materials.append(d);
  }
  out["materials"] = materials;

  py::list samplers;
  for (const auto &s : m.samplers) samplers.append(sampler(s));
  out["samplers"] = samplers;

  py::list textures;
  for (const auto &t : m.textures) {
    py::dict d;
    d["name"] = t.name;
    d["source"] = t.source;
    d["sampler"] = t.sampler;
    d["resolved_sampler"] = sampler(t.resolved_sampler);
    textures.append(d);
  }
  out["textures"] = textures;

  py::list images;
  for (const auto &im : m.images) {
    py::dict d;
    d["name"] = im.name;
    d["uri"] = im.uri;
    d["mime_type"] = im.mime_type;
    d["width"] = im.width;
    d["height"] = im.height;
    d["rgba"] = array(im.rgba, {py::ssize_t(im.height), py::ssize_t(im.width), 4});
    images.append(d);
  }
  out["images"] = images;

  py::list nodes;
  for (const auto &nd : m.nodes) {
    py::dict d;
    d["name"] = nd.name;
    d["parent"] = nd.parent;
    d["children"] = nd.children;
    d["mesh"] = nd.mesh;
    d["skin"] = nd.skin;
    d["camera"] = nd.camera;
    d["has_matrix"] = nd.has_matrix;
    d["matrix"] = matrix4(nd.matrix);
    d["translation"] = array(nd.translation);
    d["rotation"] = array(nd.rotation);
    d["scale"] = array(nd.scale);
    d["weights"] = array(nd.weights, {py::ssize_t(nd.weights.size())});
    d["local_matrix"] = matrix4(nd.local_matrix);
    d["world_matrix"] = matrix4(nd.world_matrix);
    nodes.append(d);
  }
  out["nodes"] = nodes;

  py::list skins;
  for (const auto &s : m.skins) {
    py::dict d;
    d["name"] = s.name;
    d["joints"] = s.joints;
    d["skeleton"] = s.skeleton;
    py::array_t<double> ibm({py::ssize_t(s.joints.size()), py::ssize_t(4), py::ssize_t(4)});
    auto a = ibm.mutable_unchecked<3>();
    for (std::size_t j = 0; j < s.joints.size(); j++)
      for (int c = 0; c < 4; c++)
        for (int r = 0; r < 4; r++) a(py::ssize_t(j), r, c) = s.inverse_bind_matrices[j][std::size_t(c * 4 + r)];
    d["inverse_bind_matrices"] = ibm;
    skins.append(d);
  }
  out["skins"] = skins;

  py::list animations;
  for (const auto &an : m.animations) {
    py::dict d;
    d["name"] = an.name;
    d["duration"] = an.duration;
    py::list channels;
    for (const auto &c : an.channels) {
      py::dict cd;
      cd["sampler"] = c.sampler;
      cd["target_node"] = c.target_node;
      cd["path"] = c.path;
      channels.append(cd);
    }
    d["channels"] = channels;
    py::list asamplers;
    for (const auto &s : an.samplers) {
      py::dict sd;
      const py::ssize_t keys = py::ssize_t(s.times.size()), e = s.elements_per_key, c = s.components;
      sd["interpolation"] = s.interpolation;
      sd["times"] = array(s.times, {keys});
      sd["components"] = s.components;
      sd["elements_per_key"] = s.elements_per_key;
      sd["output"] = array(s.output, {py::ssize_t(s.output.size())});
      // values[key] is (elements_per_key, components), squeezed to (components,) for TRS.
      auto shaped = [&](const std::vector<float> &v) -> py::object {
        if (v.empty()) return py::none();
        if (e == 1) return array(v, {keys, c});
        return array(v, {keys, e});
      };
      sd["values"] = shaped(s.values);
      sd["in_tangents"] = shaped(s.in_tangents);
      sd["out_tangents"] = shaped(s.out_tangents);
      asamplers.append(sd);
    }
    d["samplers"] = asamplers;
    animations.append(d);
  }
  out["animations"] = animations;

  py::list cameras;
  for (const auto &c : m.cameras) {
    py::dict d;
    d["name"] = c.name;
    d["type"] = c.type;
    d["aspect_ratio"] = c.aspect_ratio;
    d["yfov"] = c.yfov;
    d["xmag"] = c.xmag;
    d["ymag"] = c.ymag;
    d["znear"] = c.znear;
    d["zfar"] = c.zfar;
    cameras.append(d);
  }
  out["cameras"] = cameras;
  return out;
}

}  // namespace

PYBIND11_MODULE(_gltf, m) {
  m.doc() = "fixel's glTF importer (C++ on tinygltf); use fixel.gltf.load()";
  static py::exception<fxgltf::Error> gltf_error(m, "GltfError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const fxgltf::Error &e) {
      gltf_error(e.what());
    } catch (const std::bad_alloc &) {
      gltf_error("out of memory while importing");
    } catch (const std::length_error &) {
      gltf_error("a size in the file is too large");
    }
  });
  m.def(
      "load",
      [](const std::string &path) {
        fxgltf::Model model;
        {
          py::gil_scoped_release release;
          model = fxgltf::load_file(path);
        }
        return to_python(model);
      },
      py::arg("path"), "Imports a .gltf or .glb file; returns dicts of lists and numpy arrays.");
  m.def(
      "load_memory",
      [](py::bytes data, const std::string &base_dir) {
        const std::string bytes = data;  // a copy: the GIL is released while importing
        fxgltf::Model model;
        {
          py::gil_scoped_release release;
          model = fxgltf::load_memory(reinterpret_cast<const uint8_t *>(bytes.data()), bytes.size(), base_dir);
        }
        return to_python(model);
      },
      py::arg("data"), py::arg("base_dir"),
      "Imports .gltf or .glb bytes; relative URIs resolve against base_dir.");
  m.def("supported_extensions", &fxgltf::supported_extensions);
}
