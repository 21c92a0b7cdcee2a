// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// Shared machinery of the labelling stages after the first graph cut: per-face allowed
/// label masks (frozen charts and their rings, §2.4.2), neighbourhood queries, and a local
/// re-labelling that runs the graph cut on a region only.

#include <algorithm>
#include <cstdint>
#include <queue>
#include <vector>

#include "polyskel/core/types.h"
#include "polyskel/geometry/mesh_adjacency.h"
#include "polyskel/polycut/graphcut_labeling.h"

namespace polyskel::polycut {

/// Faces whose centroid lies within `radius` of a point, through a uniform grid; built once.
class FaceLocator {
 public:
  FaceLocator(const TriMesh& mesh, double cell_size);
  /// Appends to `out` the faces whose centroid is within radius of `point` (unsorted).
  void faces_near(const Vec3& point, double radius, std::vector<int>& out) const;
  [[nodiscard]] const Vec3& centroid(int f) const { return centroids_[static_cast<size_t>(f)]; }

 private:
  [[nodiscard]] std::array<long, 3> cell_of(const Vec3& p) const;
  std::vector<Vec3> centroids_;
  Vec3 origin_;
  double cell_size_;
  std::vector<std::pair<std::uint64_t, int>> sorted_cells_;  ///< (cell key, face), sorted
};

/// Faces within `rings` vertex-rings of `seeds` (seeds included), ascending.
std::vector<int> grow_face_region(const TriMesh& mesh, const geometry::MeshAdjacency& adjacency,
                                  const std::vector<int>& seeds, int rings);

/// Faces reached from each seed vertex: its faces that `accept` takes, then their edge
/// neighbours that `accept` takes and whose centroid (row of `centroids`, #F x 3) lies within
/// `radius` of that seed (row of `V`), so the far side of a thin part is never reached.
/// Ascending, each face once.
template <class Accept>
std::vector<int> faces_within_radius(const geometry::MeshAdjacency& adjacency, const Eigen::MatrixX3d& V,
                                     const Eigen::MatrixX3d& centroids, const std::vector<int>& seeds, double radius,
                                     const Accept& accept) {
  std::vector<char> in(static_cast<size_t>(centroids.rows()), 0);
  std::vector<int> region;
  for (int v : seeds) {
    const Vec3 centre = V.row(v).transpose();
    std::queue<int> queue;
    for (int f : adjacency.vertex_faces.row(v))
      if (accept(f) && !in[static_cast<size_t>(f)]) in[static_cast<size_t>(f)] = 1, queue.push(f), region.push_back(f);
    while (!queue.empty()) {
      const int f = queue.front();
      queue.pop();
      for (int k = 0; k < 3; ++k) {
        const int g = adjacency.face_faces(f, k);
        if (g < 0 || in[static_cast<size_t>(g)] || !accept(g)) continue;
        if ((centroids.row(g).transpose() - centre).norm() > radius) continue;
        in[static_cast<size_t>(g)] = 1;
        queue.push(g);
        region.push_back(g);
      }
    }
  }
  std::sort(region.begin(), region.end());
  return region;
}

/// Re-runs the graph cut on `region` only (the rest fixed), with an optional fidelity bias
/// and allowed masks. Returns true when the labelling changed.
bool relabel_region(const PolycubeEnergy& problem, Labeling& labels, const std::vector<int>& region,
                    const Eigen::Matrix<double, Eigen::Dynamic, 6>* bias,
                    const std::vector<std::uint8_t>* allowed, const AlphaExpansionOptions& options = {});

}  // namespace polyskel::polycut
