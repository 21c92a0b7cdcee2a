// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// Shapes whose closest-axis labelling is a valid polycube labelling, for the volumetric tests
/// (they do not depend on the labelling stages).

#include <random>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "polyskel/geometry/mesh_measures.h"
#include "polyskel/polycut/labeling.h"
#include "support/shapes.h"

namespace polyskel::test {

/// Label of each triangle = the signed axis closest to its normal.
inline polycut::Labeling closest_axis_labeling(const TriMesh& mesh) {
  const Eigen::MatrixX3d N = geometry::face_normals(mesh);
  polycut::Labeling labels(mesh.n_faces());
  for (int f = 0; f < mesh.n_faces(); ++f) {
    int best = 0;
    for (int l = 1; l < polycut::kNumLabels; ++l)
      if (N.row(f).dot(polycut::label_direction(l)) > N.row(f).dot(polycut::label_direction(best))) best = l;
    labels(f) = best;
  }
  return labels;
}

/// Rotates by `degrees` about a fixed oblique axis and moves each vertex by up to `noise` (absolute)
/// in a seeded random direction, so that the deformation has work to do.
inline TriMesh rotated_and_perturbed(const TriMesh& mesh, double degrees, double noise, unsigned seed = 1) {
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(degrees * 3.14159265358979323846 / 180.0, Vec3(1.0, 2.0, 3.0).normalized()).toRotationMatrix();
  TriMesh out = transformed(mesh, R, Vec3::Zero());
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uniform(-noise, noise);
  for (int v = 0; v < out.n_vertices(); ++v)
    for (int c = 0; c < 3; ++c) out.V(v, c) += uniform(rng);
  return out;
}

struct VolumeTestShape {
  std::string name;
  TriMesh mesh;
};

/// Cube, L-block, voxel ring (genus 1), staircase and rounded box, slightly rotated and perturbed.
inline std::vector<VolumeTestShape> volume_test_shapes() {
  std::vector<VolumeTestShape> shapes;
  shapes.push_back({"cube", rotated_and_perturbed(voxel_surface({{0, 0, 0}}, 4), 6.0, 0.01)});
  shapes.push_back({"l_block", rotated_and_perturbed(voxel_surface({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, 3), 5.0, 0.01)});
  std::vector<std::array<int, 3>> ring;
  for (int x = 0; x < 3; ++x)
    for (int y = 0; y < 3; ++y)
      if (x != 1 || y != 1) ring.push_back({x, y, 0});
  shapes.push_back({"ring", rotated_and_perturbed(voxel_surface(ring, 2), 4.0, 0.01)});
  shapes.push_back({"staircase", rotated_and_perturbed(
                                     voxel_surface({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {1, 0, 1}, {2, 0, 1}, {2, 0, 2}}, 2),
                                     5.0, 0.01)});
  shapes.push_back({"rounded_box", rotated_and_perturbed(superellipsoid(10, 8.0), 7.0, 0.0)});
  return shapes;
}

}  // namespace polyskel::test
