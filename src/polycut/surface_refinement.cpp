// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/polycut/surface_refinement.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "polyskel/core/error.h"
#include "polyskel/geometry/mesh_adjacency.h"
#include "polyskel/geometry/mesh_measures.h"

namespace polyskel::polycut {

void SurfaceRefinementOptions::validate() const {
  if (!(max_edge_in_hexes >= 0.0) || !std::isfinite(max_edge_in_hexes))
    throw InvalidInputError("SurfaceRefinementOptions.max_edge_in_hexes must be >= 0 (0: no refinement)");
}

double estimate_hex_size(const TriMesh& surface, const PolycubeQuantizationOptions& options) {
  if (options.hex_size > 0.0) return options.hex_size;
  const double volume = std::abs(geometry::signed_volume(surface));
  if (!(volume > 0.0) || options.target_hex_count <= 0) return 0.0;
  return std::cbrt(volume / options.target_hex_count);
}

namespace {

double edge_length(const TriMesh& surface, int a, int b) { return (surface.vertex(a) - surface.vertex(b)).norm(); }

/// Whether edge e is at least as long as the other two edges of face f (the Rivara condition).
bool is_longest_of_face(const geometry::MeshAdjacency& adjacency, const std::vector<double>& length, int e, int f) {
  for (int k = 0; k < 3; ++k)
    if (length[static_cast<size_t>(adjacency.face_edges(f, k))] > length[static_cast<size_t>(e)]) return false;
  return true;
}

/// One pass: the edges over the limit that are the longest of both their triangles, longest first,
/// each triangle split at most once. Returns the edges split.
int split_pass(TriMesh& surface, Labeling& labeling, double max_edge_length) {
  const geometry::MeshAdjacency adjacency = geometry::build_adjacency(surface);
  std::vector<double> length(static_cast<size_t>(adjacency.n_edges()));
  std::vector<int> candidates;
  for (int e = 0; e < adjacency.n_edges(); ++e) {
    length[static_cast<size_t>(e)] = edge_length(surface, adjacency.edges(e, 0), adjacency.edges(e, 1));
    if (length[static_cast<size_t>(e)] > max_edge_length) candidates.push_back(e);
  }
  // Longest first; ties by edge index (edges are numbered by their endpoints: deterministic).
  std::stable_sort(candidates.begin(), candidates.end(),
                   [&](int a, int b) { return length[static_cast<size_t>(a)] > length[static_cast<size_t>(b)]; });
  std::vector<char> face_used(static_cast<size_t>(surface.n_faces()), 0);
  std::vector<std::array<int, 3>> new_faces;
  std::vector<int> new_labels;
  std::vector<Vec3> new_vertices;
  for (int e : candidates) {
    const auto faces = adjacency.edge_faces.row(e);
    if (faces.size() != 2) continue;  // a border or non-manifold edge: outside the precondition
    bool splittable = true;
    for (int f : faces)
      splittable = splittable && !face_used[static_cast<size_t>(f)] && is_longest_of_face(adjacency, length, e, f);
    if (!splittable) continue;
    const int a = adjacency.edges(e, 0), b = adjacency.edges(e, 1);
    const int m = surface.n_vertices() + static_cast<int>(new_vertices.size());
    new_vertices.push_back(0.5 * (surface.vertex(a) + surface.vertex(b)));
    for (int f : faces) {
      face_used[static_cast<size_t>(f)] = 1;
      // The corner after b in f's orientation is where the new half goes: f keeps the part
      // before m, the new face the part after, both in f's orientation.
      int k = 0;
      while (!((surface.F(f, k) == a || surface.F(f, k) == b) &&
               (surface.F(f, (k + 1) % 3) == a || surface.F(f, (k + 1) % 3) == b)))
        ++k;
      const int from = surface.F(f, k), to = surface.F(f, (k + 1) % 3), apex = surface.F(f, (k + 2) % 3);
      surface.F(f, 0) = from;
      surface.F(f, 1) = m;
      surface.F(f, 2) = apex;
      new_faces.push_back({m, to, apex});
      new_labels.push_back(labeling(f));
    }
  }
  if (new_vertices.empty()) return 0;
  const int n_vertices = surface.n_vertices(), n_faces = surface.n_faces();
  surface.V.conservativeResize(n_vertices + static_cast<int>(new_vertices.size()), 3);
  for (size_t i = 0; i < new_vertices.size(); ++i) surface.V.row(n_vertices + static_cast<int>(i)) = new_vertices[i].transpose();
  surface.F.conservativeResize(n_faces + static_cast<int>(new_faces.size()), 3);
  labeling.conservativeResize(n_faces + static_cast<int>(new_faces.size()));
  for (size_t i = 0; i < new_faces.size(); ++i) {
    const int f = n_faces + static_cast<int>(i);
    for (int k = 0; k < 3; ++k) surface.F(f, k) = new_faces[i][static_cast<size_t>(k)];
    labeling(f) = new_labels[i];
  }
  return static_cast<int>(new_vertices.size());
}

}  // namespace

int split_long_edges(TriMesh& surface, Labeling& labeling, double max_edge_length) {
  if (labeling.size() != surface.n_faces()) throw InvalidInputError("split_long_edges: one label per triangle needed");
  if (!(max_edge_length > 0.0)) throw InvalidInputError("split_long_edges: max_edge_length must be > 0");
  int n_split = 0;
  // Each pass splits at least the longest edge left (it is the longest of both its triangles).
  for (int split = split_pass(surface, labeling, max_edge_length); split > 0;
       split = split_pass(surface, labeling, max_edge_length))
    n_split += split;
  return n_split;
}

SurfaceRefinementStats refine_surface_for_hex_size(TriMesh& surface, Labeling& labeling,
                                                   const PolycubeQuantizationOptions& quantization,
                                                   const SurfaceRefinementOptions& options) {
  options.validate();
  SurfaceRefinementStats stats;
  if (!options.enabled()) return stats;
  const double hex_size = estimate_hex_size(surface, quantization);
  if (!(hex_size > 0.0)) return stats;
  stats.max_edge_length = options.max_edge_in_hexes * hex_size;
  stats.n_split_edges = split_long_edges(surface, labeling, stats.max_edge_length);
  return stats;
}

}  // namespace polyskel::polycut
