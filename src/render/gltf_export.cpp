// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/render/gltf_export.h"

#include <fmt/format.h>
#include <tiny_gltf.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <sstream>

#include "polyskel/core/atomic_file.h"
#include "polyskel/core/error.h"

namespace polyskel::render {

namespace {

// Appends raw data to the single buffer as a new buffer view (4-byte aligned) and returns its
// index.
int add_view(tinygltf::Model& model, const void* data, std::size_t bytes, int target) {
  auto& buffer = model.buffers[0].data;
  while (buffer.size() % 4 != 0) buffer.push_back(0);
  tinygltf::BufferView view;
  view.buffer = 0;
  view.byteOffset = buffer.size();
  view.byteLength = bytes;
  view.target = target;
  const auto* p = static_cast<const unsigned char*>(data);
  buffer.insert(buffer.end(), p, p + bytes);
  model.bufferViews.push_back(view);
  return static_cast<int>(model.bufferViews.size()) - 1;
}

int add_accessor(tinygltf::Model& model, int view, int component, int type, std::size_t count, bool normalized = false) {
  tinygltf::Accessor a;
  a.bufferView = view;
  a.byteOffset = 0;
  a.componentType = component;
  a.type = type;
  a.count = count;
  a.normalized = normalized;
  model.accessors.push_back(a);
  return static_cast<int>(model.accessors.size()) - 1;
}

int add_positions(tinygltf::Model& model, const std::vector<float>& xyz) {
  const int view = add_view(model, xyz.data(), xyz.size() * sizeof(float), TINYGLTF_TARGET_ARRAY_BUFFER);
  const int acc = add_accessor(model, view, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, xyz.size() / 3);
  // POSITION needs min and max.
  std::vector<double> lo(3, std::numeric_limits<double>::infinity()), hi(3, -std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < xyz.size(); ++i) {
    lo[i % 3] = std::min(lo[i % 3], static_cast<double>(xyz[i]));
    hi[i % 3] = std::max(hi[i % 3], static_cast<double>(xyz[i]));
  }
  model.accessors[static_cast<std::size_t>(acc)].minValues = lo;
  model.accessors[static_cast<std::size_t>(acc)].maxValues = hi;
  return acc;
}

// glTF colours are linear; ours are sRGB (what the pictures show).
double srgb_to_linear(std::uint8_t c) {
  const double v = c / 255.0;
  return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
}

int add_material(tinygltf::Model& model, const std::string& name, Rgb8 color, double opacity) {
  tinygltf::Material m;
  m.name = name;
  m.pbrMetallicRoughness.baseColorFactor = {srgb_to_linear(color[0]), srgb_to_linear(color[1]),
                                            srgb_to_linear(color[2]), opacity};
  m.pbrMetallicRoughness.metallicFactor = 0.0;
  m.pbrMetallicRoughness.roughnessFactor = 0.8;
  m.doubleSided = true;
  m.alphaMode = opacity < 1.0 ? "BLEND" : "OPAQUE";
  model.materials.push_back(m);
  return static_cast<int>(model.materials.size()) - 1;
}

void add_node(tinygltf::Model& model, const std::string& name, const tinygltf::Mesh& mesh,
              const std::map<std::string, double>& numbers = {}) {
  model.meshes.push_back(mesh);
  tinygltf::Node node;
  node.name = name;
  // Loaders may rewrite node names (three.js drops ':' '/' '.'): keep the layer name in extras.
  tinygltf::Value::Object extras;
  extras["layer"] = tinygltf::Value(name);
  for (const auto& [key, value] : numbers) extras[key] = tinygltf::Value(value);
  node.extras = tinygltf::Value(extras);
  node.mesh = static_cast<int>(model.meshes.size()) - 1;
  model.nodes.push_back(node);
  model.scenes[0].nodes.push_back(static_cast<int>(model.nodes.size()) - 1);
}

void add_mesh_layer(tinygltf::Model& model, const MeshLayer& layer, std::size_t k) {
  const TriMesh& m = layer.mesh;
  const auto n_faces = static_cast<std::size_t>(m.n_faces());
  if (!layer.face_colors.empty() && layer.face_colors.size() != n_faces)
    throw InvalidInputError(fmt::format("glTF export: mesh {} has {} faces but {} colours", k, n_faces,
                                        layer.face_colors.size()));
  if (n_faces == 0) return;
  std::vector<float> position(9 * n_faces), normal(9 * n_faces);
  std::vector<float> color;  // linear RGB
  if (!layer.face_colors.empty()) color.resize(9 * n_faces);
  for (std::size_t f = 0; f < n_faces; ++f) {
    const auto fi = static_cast<Eigen::Index>(f);
    const Vec3 a = m.vertex(m.F(fi, 0)), b = m.vertex(m.F(fi, 1)), c = m.vertex(m.F(fi, 2));
    Vec3 n = (b - a).cross(c - a);
    n = n.norm() > 0.0 ? Vec3(n.normalized()) : Vec3(0.0, 0.0, 1.0);
    const Vec3 corners[3] = {a, b, c};
    for (std::size_t j = 0; j < 3; ++j)
      for (std::size_t d = 0; d < 3; ++d) {
        position[9 * f + 3 * j + d] = static_cast<float>(corners[j](static_cast<Eigen::Index>(d)));
        normal[9 * f + 3 * j + d] = static_cast<float>(n(static_cast<Eigen::Index>(d)));
      }
    if (!color.empty())
      for (std::size_t j = 0; j < 3; ++j)
        for (std::size_t d = 0; d < 3; ++d)
          color[9 * f + 3 * j + d] = static_cast<float>(srgb_to_linear(layer.face_colors[f][d]));
  }
  tinygltf::Primitive prim;
  prim.mode = TINYGLTF_MODE_TRIANGLES;
  prim.attributes["POSITION"] = add_positions(model, position);
  prim.attributes["NORMAL"] =
      add_accessor(model, add_view(model, normal.data(), normal.size() * sizeof(float), TINYGLTF_TARGET_ARRAY_BUFFER),
                   TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, 3 * n_faces);
  if (!color.empty())
    prim.attributes["COLOR_0"] =
        add_accessor(model, add_view(model, color.data(), color.size() * sizeof(float), TINYGLTF_TARGET_ARRAY_BUFFER),
                     TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, 3 * n_faces);
  const std::string name = layer.name.empty() ? fmt::format("mesh {}", k) : layer.name;
  prim.material = add_material(model, name, layer.face_colors.empty() ? layer.color : Rgb8{255, 255, 255}, layer.opacity);
  tinygltf::Mesh mesh;
  mesh.name = name;
  mesh.primitives.push_back(prim);
  add_node(model, name, mesh);
}

void add_skeleton_layer(tinygltf::Model& model, const SkeletonLayer& layer, std::size_t k) {
  const auto n = static_cast<std::size_t>(layer.nodes.rows());
  if (n == 0) return;
  std::vector<float> position(3 * n), radius(n, 0.0f);
  for (std::size_t v = 0; v < n; ++v) {
    for (std::size_t d = 0; d < 3; ++d)
      position[3 * v + d] = static_cast<float>(layer.nodes(static_cast<Eigen::Index>(v), static_cast<Eigen::Index>(d)));
    if (static_cast<std::size_t>(layer.radius.size()) == n) radius[v] = static_cast<float>(layer.radius(static_cast<Eigen::Index>(v)));
  }
  std::vector<std::uint32_t> index;
  for (const auto& e : layer.edges) {
    if (e[0] < 0 || e[1] < 0 || static_cast<std::size_t>(e[0]) >= n || static_cast<std::size_t>(e[1]) >= n)
      throw InvalidInputError(fmt::format("glTF export: skeleton {} edge ({}, {}) out of range", k, e[0], e[1]));
    index.push_back(static_cast<std::uint32_t>(e[0]));
    index.push_back(static_cast<std::uint32_t>(e[1]));
  }
  const std::string name = layer.name.empty() ? fmt::format("skeleton {}", k) : layer.name;
  const int pos = add_positions(model, position);
  tinygltf::Mesh mesh;
  mesh.name = name;
  if (!index.empty()) {
    tinygltf::Primitive lines;
    lines.mode = TINYGLTF_MODE_LINE;
    lines.attributes["POSITION"] = pos;
    lines.indices = add_accessor(
        model, add_view(model, index.data(), index.size() * sizeof(std::uint32_t), TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER),
        TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TYPE_SCALAR, index.size());
    lines.material = add_material(model, name + " edges", layer.edge_color, 1.0);
    mesh.primitives.push_back(lines);
  }
  tinygltf::Primitive points;
  points.mode = TINYGLTF_MODE_POINTS;
  points.attributes["POSITION"] = pos;
  points.attributes["_RADIUS"] =
      add_accessor(model, add_view(model, radius.data(), radius.size() * sizeof(float), TINYGLTF_TARGET_ARRAY_BUFFER),
                   TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_SCALAR, n);
  points.material = add_material(model, name + " nodes", layer.node_color, 1.0);
  mesh.primitives.push_back(points);
  // A viewer draws node i as a sphere of node_scale x _RADIUS[i], as the pictures do.
  add_node(model, name, mesh, {{"node_scale", layer.node_scale}});
}

}  // namespace

std::vector<std::uint8_t> encode_glb(const Scene& scene) {
  if (scene.meshes.empty() && scene.skeletons.empty()) throw InvalidInputError("glTF export: empty scene");
  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = "polyskel";
  model.buffers.resize(1);
  model.scenes.resize(1);
  model.defaultScene = 0;
  for (std::size_t k = 0; k < scene.meshes.size(); ++k) add_mesh_layer(model, scene.meshes[k], k);
  for (std::size_t k = 0; k < scene.skeletons.size(); ++k) add_skeleton_layer(model, scene.skeletons[k], k);
  while (model.buffers[0].data.size() % 4 != 0) model.buffers[0].data.push_back(0);
  std::ostringstream out;
  tinygltf::TinyGLTF writer;
  if (!writer.WriteGltfSceneToStream(&model, out, /*prettyPrint=*/false, /*writeBinary=*/true))
    throw InternalError("glTF export: tinygltf could not serialise the scene");
  const std::string bytes = out.str();
  return {bytes.begin(), bytes.end()};
}

void write_glb(const std::filesystem::path& path, const Scene& scene) {
  const std::vector<std::uint8_t> bytes = encode_glb(scene);
  write_file_atomically(
      path,
      [&](std::ostream& os) { os.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size())); },
      /*binary=*/true);
}

}  // namespace polyskel::render
