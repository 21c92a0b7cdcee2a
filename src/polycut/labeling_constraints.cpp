// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/polycut/labeling_constraints.h"

#include <algorithm>
#include <cmath>

namespace polyskel::polycut {

namespace {
std::uint64_t cell_key(const std::array<long, 3>& c) {
  // 21 bits per axis, offset so negative indices stay distinct.
  constexpr long kOffset = 1L << 20;
  return (static_cast<std::uint64_t>(c[0] + kOffset) << 42) | (static_cast<std::uint64_t>(c[1] + kOffset) << 21) |
         static_cast<std::uint64_t>(c[2] + kOffset);
}
}  // namespace

FaceLocator::FaceLocator(const TriMesh& mesh, double cell_size) : cell_size_(std::max(cell_size, 1e-12)) {
  centroids_.resize(static_cast<size_t>(mesh.n_faces()));
  origin_ = mesh.n_vertices() > 0 ? Vec3(mesh.V.colwise().minCoeff().transpose()) : Vec3::Zero();
  for (int f = 0; f < mesh.n_faces(); ++f)
    centroids_[static_cast<size_t>(f)] = (mesh.vertex(mesh.F(f, 0)) + mesh.vertex(mesh.F(f, 1)) + mesh.vertex(mesh.F(f, 2))) / 3.0;
  sorted_cells_.reserve(centroids_.size());
  for (int f = 0; f < mesh.n_faces(); ++f) sorted_cells_.emplace_back(cell_key(cell_of(centroids_[static_cast<size_t>(f)])), f);
  std::sort(sorted_cells_.begin(), sorted_cells_.end());
}

std::array<long, 3> FaceLocator::cell_of(const Vec3& p) const {
  return {static_cast<long>(std::floor((p.x() - origin_.x()) / cell_size_)),
          static_cast<long>(std::floor((p.y() - origin_.y()) / cell_size_)),
          static_cast<long>(std::floor((p.z() - origin_.z()) / cell_size_))};
}

void FaceLocator::faces_near(const Vec3& point, double radius, std::vector<int>& out) const {
  const auto lo = cell_of(point - Vec3::Constant(radius));
  const auto hi = cell_of(point + Vec3::Constant(radius));
  const double r2 = radius * radius;
  for (long x = lo[0]; x <= hi[0]; ++x)
    for (long y = lo[1]; y <= hi[1]; ++y)
      for (long z = lo[2]; z <= hi[2]; ++z) {
        const std::uint64_t key = cell_key({x, y, z});
        auto it = std::lower_bound(sorted_cells_.begin(), sorted_cells_.end(), std::pair<std::uint64_t, int>{key, -1});
        for (; it != sorted_cells_.end() && it->first == key; ++it)
          if ((centroids_[static_cast<size_t>(it->second)] - point).squaredNorm() <= r2) out.push_back(it->second);
      }
}

std::vector<int> grow_face_region(const TriMesh& mesh, const geometry::MeshAdjacency& adjacency,
                                  const std::vector<int>& seeds, int rings) {
  std::vector<char> in(static_cast<size_t>(mesh.n_faces()), 0);
  std::vector<int> frontier;
  for (int f : seeds)
    if (!in[static_cast<size_t>(f)]) in[static_cast<size_t>(f)] = 1, frontier.push_back(f);
  std::vector<int> region = frontier;
  for (int ring = 0; ring < rings; ++ring) {
    std::vector<int> next;
    for (int f : frontier)
      for (int k = 0; k < 3; ++k)
        for (int g : adjacency.vertex_faces.row(mesh.F(f, k)))
          if (!in[static_cast<size_t>(g)]) in[static_cast<size_t>(g)] = 1, next.push_back(g);
    region.insert(region.end(), next.begin(), next.end());
    frontier = std::move(next);
  }
  std::sort(region.begin(), region.end());
  return region;
}

bool relabel_region(const PolycubeEnergy& problem, Labeling& labels, const std::vector<int>& region,
                    const Eigen::Matrix<double, Eigen::Dynamic, 6>* bias,
                    const std::vector<std::uint8_t>* allowed, const AlphaExpansionOptions& options) {
  if (region.empty()) return false;
  std::vector<std::uint8_t> region_masks;
  if (allowed != nullptr && !allowed->empty()) {
    region_masks.reserve(region.size());
    for (int f : region) region_masks.push_back((*allowed)[static_cast<size_t>(f)]);
  }
  const LabelingEnergy energy = problem.make_region(region, bias, region_masks);
  if (energy.free_nodes.empty()) return false;
  const auto stats = minimize_by_alpha_expansion(energy, labels, {}, options);
  return stats.moves_accepted > 0;
}

}  // namespace polyskel::polycut
