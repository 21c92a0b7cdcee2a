// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/geometry/mesh_measures.h"

namespace polyskel::geometry {

namespace {
Vec3 corner(const TriMesh& mesh, int f, int k) { return mesh.V.row(mesh.F(f, k)).transpose(); }
Vec3 doubled_area_vector(const TriMesh& mesh, int f) {
  return (corner(mesh, f, 1) - corner(mesh, f, 0)).cross(corner(mesh, f, 2) - corner(mesh, f, 0));
}
}  // namespace

Eigen::MatrixX3d face_normals(const TriMesh& mesh) {
  Eigen::MatrixX3d N(mesh.n_faces(), 3);
  for (int f = 0; f < mesh.n_faces(); ++f) {
    const Vec3 n = doubled_area_vector(mesh, f);
    const double length = n.norm();
    const Vec3 unit = length > 0.0 ? Vec3(n / length) : Vec3::Zero();
    N.row(f) = unit.transpose();
  }
  return N;
}

Eigen::VectorXd face_areas(const TriMesh& mesh) {
  Eigen::VectorXd A(mesh.n_faces());
  for (int f = 0; f < mesh.n_faces(); ++f) A(f) = 0.5 * doubled_area_vector(mesh, f).norm();
  return A;
}

Eigen::MatrixX3d face_centroids(const TriMesh& mesh) {
  Eigen::MatrixX3d C(mesh.n_faces(), 3);
  for (int f = 0; f < mesh.n_faces(); ++f)
    C.row(f) = (mesh.vertex(mesh.F(f, 0)) + mesh.vertex(mesh.F(f, 1)) + mesh.vertex(mesh.F(f, 2))).transpose() / 3.0;
  return C;
}

Eigen::MatrixX3d vertex_normals(const TriMesh& mesh) {
  Eigen::MatrixX3d N = Eigen::MatrixX3d::Zero(mesh.n_vertices(), 3);
  for (int f = 0; f < mesh.n_faces(); ++f) {
    const Vec3 weighted = doubled_area_vector(mesh, f);  // |n| = 2 * area: area weighting
    for (int k = 0; k < 3; ++k) N.row(mesh.F(f, k)) += weighted.transpose();
  }
  for (int v = 0; v < N.rows(); ++v) {
    const double length = N.row(v).norm();
    if (length > 0.0) N.row(v) /= length;
  }
  return N;
}

BoundingBox bounding_box(const Eigen::MatrixX3d& V) {
  BoundingBox box;
  if (V.rows() == 0) return box;
  box.min = V.colwise().minCoeff().transpose();
  box.max = V.colwise().maxCoeff().transpose();
  return box;
}

double signed_volume(const TriMesh& mesh) {
  if (mesh.n_faces() == 0) return 0.0;
  // Relative to the centroid: keeps the sum well conditioned for meshes far from the origin.
  const Vec3 origin = mesh.V.colwise().mean().transpose();
  double volume = 0.0;
  for (int f = 0; f < mesh.n_faces(); ++f) {
    const Vec3 a = corner(mesh, f, 0) - origin;
    const Vec3 b = corner(mesh, f, 1) - origin;
    const Vec3 c = corner(mesh, f, 2) - origin;
    volume += a.dot(b.cross(c));
  }
  return volume / 6.0;
}

double mean_edge_length(const TriMesh& mesh) {
  if (mesh.n_faces() == 0) return 0.0;
  double sum = 0.0;
  for (int f = 0; f < mesh.n_faces(); ++f)
    for (int k = 0; k < 3; ++k) sum += (corner(mesh, f, (k + 1) % 3) - corner(mesh, f, k)).norm();
  return sum / (3.0 * mesh.n_faces());
}

}  // namespace polyskel::geometry
