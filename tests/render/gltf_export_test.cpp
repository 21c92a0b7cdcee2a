// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/render/gltf_export.h"

#include <gtest/gtest.h>
#include <tiny_gltf.h>

#include <cmath>
#include <algorithm>
#include <cstring>
#include <vector>

#include "polyskel/core/error.h"
#include "support/shapes.h"

namespace polyskel::render {
namespace {

tinygltf::Model load(const std::vector<std::uint8_t>& bytes) {
  tinygltf::Model model;
  tinygltf::TinyGLTF loader;
  std::string err, warn;
  const bool ok = loader.LoadBinaryFromMemory(&model, &err, &warn, bytes.data(), static_cast<unsigned>(bytes.size()));
  EXPECT_TRUE(ok) << err;
  return model;
}

const tinygltf::Node* find_node(const tinygltf::Model& m, const std::string& name) {
  for (const auto& n : m.nodes)
    if (n.name == name) return &n;
  return nullptr;
}

Scene labelled_scene_with_skeleton() {
  Scene scene;
  MeshLayer mesh;
  mesh.name = "labels";
  mesh.mesh = test::grid_cube(2);
  for (int f = 0; f < mesh.mesh.n_faces(); ++f)
    mesh.face_colors.push_back({static_cast<std::uint8_t>(f), 100, 200});
  scene.meshes.push_back(mesh);
  MeshLayer ghost;
  ghost.name = "mesh";
  ghost.mesh = test::icosphere(1);
  ghost.opacity = 0.4;
  scene.meshes.push_back(ghost);
  SkeletonLayer s;
  s.name = "skeleton";
  s.nodes.resize(3, 3);
  s.nodes << 0, 0, 0, 1, 0, 0, 1, 1, 0;
  s.radius = Eigen::Vector3d(0.1, 0.2, 0.3);
  s.edges = {{0, 1}, {1, 2}};
  scene.skeletons.push_back(s);
  return scene;
}

TEST(GltfExport, round_trip_through_tinygltf) {
  const Scene scene = labelled_scene_with_skeleton();
  const std::vector<std::uint8_t> bytes = encode_glb(scene);
  ASSERT_GE(bytes.size(), 12u);
  EXPECT_EQ(std::memcmp(bytes.data(), "glTF", 4), 0);
  const tinygltf::Model m = load(bytes);
  ASSERT_EQ(m.scenes.size(), 1u);
  EXPECT_EQ(m.scenes[0].nodes.size(), 3u);

  const tinygltf::Node* labels = find_node(m, "labels");
  ASSERT_NE(labels, nullptr);
  const auto& prim = m.meshes[static_cast<std::size_t>(labels->mesh)].primitives.at(0);
  EXPECT_EQ(prim.mode, TINYGLTF_MODE_TRIANGLES);
  const auto& pos = m.accessors[static_cast<std::size_t>(prim.attributes.at("POSITION"))];
  EXPECT_EQ(pos.count, static_cast<std::size_t>(3 * scene.meshes[0].mesh.n_faces()));
  ASSERT_EQ(pos.minValues.size(), 3u);
  EXPECT_NEAR(pos.minValues[0], 0.0, 1e-6);
  EXPECT_NEAR(pos.maxValues[2], 1.0, 1e-6);
  // Per-face colours survive (as linear RGB): the 6th face's third vertex carries its colour.
  const auto& col = m.accessors[static_cast<std::size_t>(prim.attributes.at("COLOR_0"))];
  EXPECT_EQ(col.componentType, TINYGLTF_COMPONENT_TYPE_FLOAT);
  const auto& view = m.bufferViews[static_cast<std::size_t>(col.bufferView)];
  float c[3];
  std::memcpy(c, m.buffers[0].data.data() + view.byteOffset + col.byteOffset + sizeof(float) * 3 * (3 * 5 + 2),
              sizeof c);
  const auto to_srgb = [](float v) {
    return 255.0 * (v <= 0.0031308f ? 12.92 * v : 1.055 * std::pow(v, 1.0 / 2.4) - 0.055);
  };
  EXPECT_NEAR(to_srgb(c[0]), 5.0, 0.01);
  EXPECT_NEAR(to_srgb(c[1]), 100.0, 0.01);
  EXPECT_NEAR(to_srgb(c[2]), 200.0, 0.01);
  EXPECT_EQ(labels->extras.Get("layer").Get<std::string>(), "labels");

  const tinygltf::Node* ghost = find_node(m, "mesh");
  ASSERT_NE(ghost, nullptr);
  const auto& gm = m.materials[static_cast<std::size_t>(m.meshes[static_cast<std::size_t>(ghost->mesh)].primitives[0].material)];
  EXPECT_EQ(gm.alphaMode, "BLEND");
  EXPECT_NEAR(gm.pbrMetallicRoughness.baseColorFactor[3], 0.4, 1e-12);

  const tinygltf::Node* sk = find_node(m, "skeleton");
  ASSERT_NE(sk, nullptr);
  const auto& prims = m.meshes[static_cast<std::size_t>(sk->mesh)].primitives;
  ASSERT_EQ(prims.size(), 2u);
  EXPECT_EQ(prims[0].mode, TINYGLTF_MODE_LINE);
  EXPECT_EQ(m.accessors[static_cast<std::size_t>(prims[0].indices)].count, 4u);
  EXPECT_EQ(prims[1].mode, TINYGLTF_MODE_POINTS);
  const auto& radius = m.accessors[static_cast<std::size_t>(prims[1].attributes.at("_RADIUS"))];
  const auto& rv = m.bufferViews[static_cast<std::size_t>(radius.bufferView)];
  float r2 = 0.0f;
  std::memcpy(&r2, m.buffers[0].data.data() + rv.byteOffset + 2 * sizeof(float), sizeof(float));
  EXPECT_FLOAT_EQ(r2, 0.3f);
}

// Bytes per element of an accessor (glTF 2.0 §3.6.2.2: component size x component count).
std::size_t element_size(const tinygltf::Accessor& a) {
  return static_cast<std::size_t>(tinygltf::GetComponentSizeInBytes(static_cast<std::uint32_t>(a.componentType)) *
                                  tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(a.type)));
}

// What any glTF 2.0 viewer relies on, checked on the re-read model: every index in range,
// every view inside its buffer, every accessor inside its view, aligned to its component
// size, POSITION with exact min / max, index values below the vertex count.
void expect_structurally_valid(const tinygltf::Model& m) {
  EXPECT_EQ(m.asset.version, "2.0");
  ASSERT_EQ(m.buffers.size(), 1u);
  const std::size_t buffer_size = m.buffers[0].data.size();
  EXPECT_EQ(buffer_size % 4, 0u);
  for (const auto& view : m.bufferViews) {
    EXPECT_EQ(view.buffer, 0);
    EXPECT_EQ(view.byteOffset % 4, 0u);
    EXPECT_GT(view.byteLength, 0u);
    EXPECT_LE(view.byteOffset + view.byteLength, buffer_size);
  }
  for (const auto& a : m.accessors) {
    ASSERT_GE(a.bufferView, 0);
    ASSERT_LT(static_cast<std::size_t>(a.bufferView), m.bufferViews.size());
    const auto& view = m.bufferViews[static_cast<std::size_t>(a.bufferView)];
    EXPECT_GT(a.count, 0u);
    const std::size_t size = element_size(a);
    ASSERT_GT(size, 0u);
    const std::size_t stride = view.byteStride > 0 ? view.byteStride : size;
    EXPECT_LE(a.byteOffset + stride * (a.count - 1) + size, view.byteLength);
    const auto component = static_cast<std::size_t>(tinygltf::GetComponentSizeInBytes(static_cast<std::uint32_t>(a.componentType)));
    EXPECT_EQ((view.byteOffset + a.byteOffset) % component, 0u);
  }
  for (const auto& node : m.nodes) {
    ASSERT_GE(node.mesh, 0);
    ASSERT_LT(static_cast<std::size_t>(node.mesh), m.meshes.size());
  }
  for (const auto& mesh : m.meshes)
    for (const auto& prim : mesh.primitives) {
      ASSERT_TRUE(prim.attributes.count("POSITION"));
      const auto& pos = m.accessors.at(static_cast<std::size_t>(prim.attributes.at("POSITION")));
      EXPECT_EQ(pos.componentType, TINYGLTF_COMPONENT_TYPE_FLOAT);
      EXPECT_EQ(pos.type, TINYGLTF_TYPE_VEC3);
      ASSERT_EQ(pos.minValues.size(), 3u);
      ASSERT_EQ(pos.maxValues.size(), 3u);
      // min / max must be the actual bounds of the data.
      const auto& view = m.bufferViews[static_cast<std::size_t>(pos.bufferView)];
      const unsigned char* base = m.buffers[0].data.data() + view.byteOffset + pos.byteOffset;
      std::vector<double> lo(3, 1e300), hi(3, -1e300);
      for (std::size_t i = 0; i < 3 * pos.count; ++i) {
        float v;
        std::memcpy(&v, base + sizeof(float) * i, sizeof v);
        ASSERT_TRUE(std::isfinite(v));
        lo[i % 3] = std::min(lo[i % 3], static_cast<double>(v));
        hi[i % 3] = std::max(hi[i % 3], static_cast<double>(v));
      }
      for (std::size_t d = 0; d < 3; ++d) {
        EXPECT_EQ(pos.minValues[d], lo[d]);
        EXPECT_EQ(pos.maxValues[d], hi[d]);
      }
      for (const auto& [name, index] : prim.attributes)
        EXPECT_EQ(m.accessors.at(static_cast<std::size_t>(index)).count, pos.count) << name;
      if (prim.indices >= 0) {
        const auto& idx = m.accessors.at(static_cast<std::size_t>(prim.indices));
        EXPECT_EQ(idx.type, TINYGLTF_TYPE_SCALAR);
        ASSERT_EQ(idx.componentType, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT);
        const auto& iv = m.bufferViews[static_cast<std::size_t>(idx.bufferView)];
        EXPECT_EQ(iv.target, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
        for (std::size_t i = 0; i < idx.count; ++i) {
          std::uint32_t v;
          std::memcpy(&v, m.buffers[0].data.data() + iv.byteOffset + idx.byteOffset + sizeof v * i, sizeof v);
          EXPECT_LT(v, pos.count);
        }
        if (prim.mode == TINYGLTF_MODE_LINE) {
          EXPECT_EQ(idx.count % 2, 0u);
        }
      }
      if (prim.mode == TINYGLTF_MODE_TRIANGLES && prim.indices < 0) {
        EXPECT_EQ(pos.count % 3, 0u);
      }
      ASSERT_GE(prim.material, 0);
      ASSERT_LT(static_cast<std::size_t>(prim.material), m.materials.size());
    }
}

TEST(GltfExport, every_accessor_and_view_is_within_bounds) {
  Scene scene = labelled_scene_with_skeleton();
  MeshLayer far;  // far from the origin, negative coordinates: min / max are not trivial
  far.name = "far";
  far.mesh = test::icosphere(2);
  far.mesh.V = (far.mesh.V * 3.0).rowwise() + Eigen::RowVector3d(-50.0, 7.5, 1e3);
  scene.meshes.push_back(far);
  const tinygltf::Model m = load(encode_glb(scene));
  expect_structurally_valid(m);
  const tinygltf::Node* sk = find_node(m, "skeleton");
  ASSERT_NE(sk, nullptr);
  EXPECT_DOUBLE_EQ(sk->extras.Get("node_scale").GetNumberAsDouble(), scene.skeletons[0].node_scale);
}

TEST(GltfExport, bad_scenes_throw) {
  EXPECT_THROW(encode_glb(Scene{}), InvalidInputError);
  Scene scene = labelled_scene_with_skeleton();
  scene.skeletons[0].edges.push_back({0, 7});
  EXPECT_THROW(encode_glb(scene), InvalidInputError);
}

}  // namespace
}  // namespace polyskel::render
