// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/polycut/surface_map.h"

#include <Eigen/SparseLU>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <vector>

#include <fmt/format.h>

#include "polycut/detail/deformation_engine.h"
#include "polycut/detail/foldover_free_map.h"
#include "polycut/detail/polycube_charts.h"
#include "polycut/detail/tet_untangling.h"
#include "polyskel/core/error.h"
#include "polyskel/core/log.h"
#include "polyskel/geometry/mesh_adjacency.h"

namespace polyskel::polycut {

void SurfaceMapOptions::validate() const {
  if (max_untangle_sweeps < 0) throw InvalidInputError("SurfaceMapOptions.max_untangle_sweeps must be >= 0");
  if (untangling_rings < 0) throw InvalidInputError("SurfaceMapOptions.untangling_rings must be >= 0");
}

namespace {

using detail::PolycubeCharts;

Vec3 row(const Eigen::MatrixX3d& V, int v) { return V.row(v).transpose(); }

bool faces_its_label(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, const Labeling& labeling, int f) {
  const Vec3 n = (row(V, F(f, 1)) - row(V, F(f, 0))).cross(row(V, F(f, 2)) - row(V, F(f, 0)));
  return n.dot(label_direction(labeling(f))) > 0.0;
}

/// Places the vertices of each chart boundary (a chain between two corners) on the segment
/// between its corners at the chain's input arc-length fraction. Returns (chains, degenerate).
std::pair<int, int> map_boundaries_by_arc_length(const TriMesh& surface, const PolycubeCharts& charts, Eigen::MatrixX3d& P) {
  int n_chains = 0, n_degenerate = 0;
  for (const detail::PolycubeChain& c : detail::polycube_chains(surface.F, surface.n_vertices(), charts)) {
    const std::vector<int>& chain = c.vertices;
    const int axis = 3 - label_axis(charts.chart_label[static_cast<size_t>(c.charts[0])]) -
                     label_axis(charts.chart_label[static_cast<size_t>(c.charts[1])]);
    std::vector<double> length(chain.size(), 0.0);
    for (size_t k = 1; k < chain.size(); ++k)
      length[k] = length[k - 1] + (surface.vertex(chain[k]) - surface.vertex(chain[k - 1])).norm();
    const double a = P(chain.front(), axis), b = P(chain.back(), axis);
    ++n_chains;
    if (std::abs(b - a) <= 1e-12 * std::max(1.0, std::abs(a))) ++n_degenerate;
    for (size_t k = 1; k + 1 < chain.size(); ++k) P(chain[k], axis) = a + (length[k] / length.back()) * (b - a);
  }
  return {n_chains, n_degenerate};
}

/// Mean-value (Floater) embedding of every chart interior, boundaries fixed. Weights use the
/// geometry `W` of each face (positioned surface or input, per chart).
/// Weights per chart: 0 mean-value on the positioned surface, 1 mean-value on the input, 2 uniform
/// (Tutte's barycentric embedding).
void embed_chart_interiors(const TriMesh& surface, const PolycubeCharts& charts, const std::vector<char>& use_input,
                           const Eigen::MatrixX3d& positioned, Eigen::MatrixX3d& P) {
  const int n_vertices = surface.n_vertices();
  std::vector<int> unknown(static_cast<size_t>(n_vertices), -1);
  int n_unknown = 0;
  for (int v = 0; v < n_vertices; ++v)
    if ((charts.vertex_plane.row(v).array() >= 0).count() == 1) unknown[static_cast<size_t>(v)] = n_unknown++;
  if (n_unknown == 0) return;
  std::vector<Eigen::Triplet<double>> triplets;
  Eigen::MatrixX3d rhs = Eigen::MatrixX3d::Zero(n_unknown, 3);
  for (int f = 0; f < surface.n_faces(); ++f) {
    const int mode = use_input[static_cast<size_t>(charts.chart_of_face(f))];
    const bool input = mode == 1;
    for (int k = 0; k < 3; ++k) {
      const int i = surface.F(f, k), j = surface.F(f, (k + 1) % 3), l = surface.F(f, (k + 2) % 3);
      const int ui = unknown[static_cast<size_t>(i)];
      if (ui < 0) continue;
      const Vec3 xi = input ? surface.vertex(i) : row(positioned, i);
      const Vec3 xj = input ? surface.vertex(j) : row(positioned, j);
      const Vec3 xl = input ? surface.vertex(l) : row(positioned, l);
      const double angle = std::atan2((xj - xi).cross(xl - xi).norm(), (xj - xi).dot(xl - xi));
      const double t = std::tan(0.5 * angle);
      for (const auto& [other, x] : {std::pair<int, Vec3>{j, xj}, std::pair<int, Vec3>{l, xl}}) {
        const double w = mode == 2 ? 0.5 : t / std::max((x - xi).norm(), 1e-300);  // 0.5: each edge is seen twice
        triplets.emplace_back(ui, ui, w);
        const int uo = unknown[static_cast<size_t>(other)];
        if (uo >= 0) triplets.emplace_back(ui, uo, -w);
        else rhs.row(ui) += w * P.row(other);
      }
    }
  }
  Eigen::SparseMatrix<double> A(n_unknown, n_unknown);
  A.setFromTriplets(triplets.begin(), triplets.end());
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
  lu.compute(A);
  if (lu.info() != Eigen::Success) throw SolverError("mean-value embedding of the charts: factorisation failed");
  const Eigen::MatrixXd X = lu.solve(Eigen::MatrixXd(rhs));
  if (!X.allFinite()) throw SolverError("mean-value embedding of the charts produced non-finite positions");
  for (int v = 0; v < n_vertices; ++v) {
    const int u = unknown[static_cast<size_t>(v)];
    if (u < 0) continue;
    for (int axis = 0; axis < 3; ++axis)
      if (charts.vertex_plane(v, axis) < 0) P(v, axis) = X(u, axis);  // the plane coordinate stays exact
  }
}


/// Debug log of the charts left with flipped triangles: size, Euler characteristic, boundary loops.
void log_folded_charts(const TriMesh& surface, const Labeling& labeling, const PolycubeCharts& charts,
                       const Eigen::MatrixX3d& P) {
  const geometry::MeshAdjacency adjacency = geometry::build_adjacency(surface);
  for (int c = 0; c < charts.n_charts(); ++c) {
    int n_faces = 0, n_flipped = 0, n_edges = 0, n_boundary_edges = 0;
    std::vector<char> seen(static_cast<size_t>(surface.n_vertices()), 0);
    int n_vertices = 0;
    for (int f = 0; f < surface.n_faces(); ++f) {
      if (charts.chart_of_face(f) != c) continue;
      ++n_faces;
      n_flipped += faces_its_label(P, surface.F, labeling, f) ? 0 : 1;
      for (int k = 0; k < 3; ++k)
        if (!seen[static_cast<size_t>(surface.F(f, k))]) {
          seen[static_cast<size_t>(surface.F(f, k))] = 1;
          ++n_vertices;
        }
    }
    if (n_flipped == 0) continue;
    for (int e = 0; e < adjacency.n_edges(); ++e) {
      int inside = 0;
      for (int f : adjacency.edge_faces.row(e)) inside += charts.chart_of_face(f) == c ? 1 : 0;
      n_edges += inside > 0 ? 1 : 0;
      n_boundary_edges += inside == 1 ? 1 : 0;
    }
    logger().debug("  chart {} (label {}): {} faces, {} flipped, Euler characteristic {}, {} boundary edges", c,
                   charts.chart_label[static_cast<size_t>(c)], n_faces, n_flipped, n_vertices - n_edges + n_faces,
                   n_boundary_edges);
  }
}

/// §2.5 map improvement: the chart interiors (and, with sliding, the chart-boundary vertices along
/// their PolyCube edge) minimise the foldover-free distortion energy of the map input -> PolyCube,
/// the reference of each triangle being its input shape scaled to its chart's PolyCube area.
detail::FoldoverFreeStats improve_surface_map(const TriMesh& surface, const Labeling& labeling,
                                              const PolycubeCharts& charts, const SurfaceMapOptions& options,
                                              Eigen::MatrixX3d& P) {
  std::vector<double> input_area(static_cast<size_t>(charts.n_charts()), 0.0), mapped_area = input_area;
  std::vector<detail::MapSimplex<2>> simplices(static_cast<size_t>(surface.n_faces()));
  std::vector<Eigen::Matrix2d> reference(simplices.size());
  for (int f = 0; f < surface.n_faces(); ++f) {
    auto& simplex = simplices[static_cast<size_t>(f)];
    for (int k = 0; k < 3; ++k) simplex.vertices[static_cast<size_t>(k)] = surface.F(f, k);
    simplex.axes = detail::chart_plane_axes(labeling(f));
    const Vec3 a = surface.vertex(surface.F(f, 0));
    reference[static_cast<size_t>(f)] =
        detail::triangle_in_its_plane(a, surface.vertex(surface.F(f, 1)), surface.vertex(surface.F(f, 2)));
    Eigen::Matrix2d mapped;
    for (int k = 0; k < 2; ++k)
      for (int r = 0; r < 2; ++r)
        mapped(r, k) = P(surface.F(f, k + 1), simplex.axes[static_cast<size_t>(r)]) - P(surface.F(f, 0), simplex.axes[static_cast<size_t>(r)]);
    const auto c = static_cast<size_t>(charts.chart_of_face(f));
    input_area[c] += 0.5 * std::abs(reference[static_cast<size_t>(f)].determinant());
    mapped_area[c] += 0.5 * mapped.determinant();  // signed: the PolyCube face's area whatever the folds
  }
  std::vector<detail::MapSimplex<2>> usable;
  usable.reserve(simplices.size());
  for (int f = 0; f < surface.n_faces(); ++f) {
    const auto c = static_cast<size_t>(charts.chart_of_face(f));
    const double scale = input_area[c] > 0.0 && mapped_area[c] > 0.0 ? std::sqrt(mapped_area[c] / input_area[c]) : 1.0;
    if (detail::set_reference<2>(simplices[static_cast<size_t>(f)], scale * reference[static_cast<size_t>(f)]))
      usable.push_back(simplices[static_cast<size_t>(f)]);
  }
  // Phase 1, chart interiors only (the charts are independent): a chart the energy cannot
  // untangle (its PolyCube face is not embeddable, e.g. mirrored) goes back to its initial
  // embedding, which is less distorted than a half-collapsed one, and stays frozen.
  auto chart_flips = [&](const Eigen::MatrixX3d& X) {
    std::vector<int> flips(static_cast<size_t>(charts.n_charts()), 0);
    for (int f = 0; f < surface.n_faces(); ++f)
      if (!faces_its_label(X, surface.F, labeling, f)) ++flips[static_cast<size_t>(charts.chart_of_face(f))];
    return flips;
  };
  Eigen::Matrix<char, Eigen::Dynamic, 3> free_mask(P.rows(), 3);
  auto set_free = [&](bool slide, const std::vector<char>& frozen_vertex) {
    for (Eigen::Index v = 0; v < P.rows(); ++v) {
      const int n_planes = static_cast<int>((charts.vertex_plane.row(v).array() >= 0).count());
      for (int axis = 0; axis < 3; ++axis)
        free_mask(v, axis) = !frozen_vertex[static_cast<size_t>(v)] && charts.vertex_plane(v, axis) < 0 &&
                                     (n_planes == 1 || (slide && n_planes == 2))
                                 ? 1
                                 : 0;
    }
  };
  const Eigen::MatrixX3d initial = P;
  std::vector<char> frozen(static_cast<size_t>(P.rows()), 0);
  // Phase 0, the folds alone, with the patience that untangling into a concave face needs: first
  // the vertices within a few rings of the flipped triangles (cheap on large charts), then the
  // whole charts still folded.
  const int n_flipped_initially = [&] {
    int n = 0;
    for (int c : chart_flips(P)) n += c;
    return n;
  }();
  std::vector<char> near_flips(static_cast<size_t>(P.rows()), 0);
  for (int f = 0; f < surface.n_faces(); ++f)
    if (!faces_its_label(P, surface.F, labeling, f))
      for (int k = 0; k < 3; ++k) near_flips[static_cast<size_t>(surface.F(f, k))] = 1;
  const std::vector<int> initial_flips = chart_flips(P);
  for (int ring = 0; ring < options.untangling_rings; ++ring) {
    std::vector<char> grown = near_flips;
    for (int f = 0; f < surface.n_faces(); ++f) {
      if (initial_flips[static_cast<size_t>(charts.chart_of_face(f))] == 0) continue;
      bool touches = false;
      for (int k = 0; k < 3; ++k) touches = touches || near_flips[static_cast<size_t>(surface.F(f, k))];
      if (touches)
        for (int k = 0; k < 3; ++k) grown[static_cast<size_t>(surface.F(f, k))] = 1;
    }
    near_flips = std::move(grown);
  }
  detail::FoldoverFreeStats untangling;
  if (n_flipped_initially > 0) {
    for (size_t v = 0; v < frozen.size(); ++v) frozen[v] = near_flips[v] ? 0 : 1;
    set_free(false, frozen);
    untangling = detail::optimise_foldover_free(usable, free_mask, P, options.surface_untangling);
    const std::vector<int> still_folded = chart_flips(P);
    std::fill(frozen.begin(), frozen.end(), 0);
    for (int f = 0; f < surface.n_faces(); ++f)
      if (still_folded[static_cast<size_t>(charts.chart_of_face(f))] == 0)
        for (int k = 0; k < 3; ++k) frozen[static_cast<size_t>(surface.F(f, k))] = 1;
    set_free(false, frozen);
    const detail::FoldoverFreeStats whole = detail::optimise_foldover_free(usable, free_mask, P, options.surface_untangling);
    untangling.n_outer_iterations += whole.n_outer_iterations;
    untangling.n_evaluations += whole.n_evaluations;
    logger().debug("surface map untangling: {} flipped -> {} near the flips -> {} on whole charts", n_flipped_initially,
                   untangling.n_inverted_after, whole.n_inverted_after);
    if (whole.n_inverted_after > 0 && options.slide_on_edges) {
      // The charts still folded again, their boundary vertices sliding along their PolyCube edges
      // too: with the arc-length placement fixed, a triangle next to a reflex corner of a concave
      // face can have no unfolded position (fertility c = 2.5: a +Z chart of 2267 triangles kept 4).
      // Their boundary vertices move although the charts across are not folded (the barrier of
      // those charts' triangles keeps them unfolded).
      const std::vector<int> folded = chart_flips(P);
      std::fill(frozen.begin(), frozen.end(), 1);
      for (int f = 0; f < surface.n_faces(); ++f)
        if (folded[static_cast<size_t>(charts.chart_of_face(f))] > 0)
          for (int k = 0; k < 3; ++k) frozen[static_cast<size_t>(surface.F(f, k))] = 0;
      set_free(true, frozen);
      const detail::FoldoverFreeStats sliding =
          detail::optimise_foldover_free(usable, free_mask, P, options.surface_untangling);
      untangling.n_outer_iterations += sliding.n_outer_iterations;
      untangling.n_evaluations += sliding.n_evaluations;
      logger().debug("surface map untangling: {} -> {} flipped with the folded charts' boundaries sliding",
                     whole.n_inverted_after, sliding.n_inverted_after);
    }
    std::fill(frozen.begin(), frozen.end(), 0);
  }
  set_free(false, frozen);
  detail::FoldoverFreeStats stats = detail::optimise_foldover_free(usable, free_mask, P, options.surface_energy);
  stats.n_inverted_before = n_flipped_initially;
  stats.n_outer_iterations += untangling.n_outer_iterations;
  stats.n_evaluations += untangling.n_evaluations;
  const std::vector<int> flips = chart_flips(P);
  int n_frozen_charts = 0;
  for (int f = 0; f < surface.n_faces(); ++f) {
    const auto c = static_cast<size_t>(charts.chart_of_face(f));
    if (flips[c] == 0) continue;
    // Back to the initial embedding unless the optimisation left fewer flips (each flip costs
    // inverted tets above it and a fold of the hexes there).
    const bool back_to_initial = flips[c] >= initial_flips[c];
    for (int k = 0; k < 3; ++k) {
      const int v = surface.F(f, k);
      frozen[static_cast<size_t>(v)] = 1;
      if (back_to_initial) P.row(v) = initial.row(v);  // boundary vertices too: they may have slid
    }
  }
  for (int n : flips) n_frozen_charts += n > 0 ? 1 : 0;
  if (n_frozen_charts > 0) log_folded_charts(surface, labeling, charts, P);
  // Phase 2: chart-boundary vertices slide along their PolyCube edges too, folded charts frozen.
  if (options.slide_on_edges) {
    set_free(true, frozen);
    const detail::FoldoverFreeStats sliding = detail::optimise_foldover_free(usable, free_mask, P, options.surface_energy);
    stats.n_outer_iterations += sliding.n_outer_iterations;
    stats.n_evaluations += sliding.n_evaluations;
    stats.energy_after = sliding.energy_after;
  }
  stats.n_inverted_after = 0;
  for (int n : chart_flips(P)) stats.n_inverted_after += n;
  return stats;
}

/// The interior of the volume after the surface map: the foldover-free distortion energy of the
/// tet map input -> PolyCube (reference = input tets scaled to the PolyCube volume), surface fixed.
detail::FoldoverFreeStats improve_volume_map(const TetMesh& input, int n_surface, const SurfaceMapOptions& options,
                                             Eigen::MatrixX3d& V) {
  std::vector<detail::MapSimplex<3>> simplices;
  simplices.reserve(static_cast<size_t>(input.T.rows()));
  double input_volume = 0.0, mapped_volume = 0.0;
  for (int t = 0; t < input.T.rows(); ++t) {
    input_volume += tet_signed_volume(input.V, input.T, t);
    mapped_volume += tet_signed_volume(V, input.T, t);
  }
  const double scale = input_volume > 0.0 && mapped_volume > 0.0 ? std::cbrt(mapped_volume / input_volume) : 1.0;
  for (int t = 0; t < input.T.rows(); ++t) {
    if (input.T.row(t).maxCoeff() < n_surface) continue;  // nothing to move
    detail::MapSimplex<3> simplex;
    Eigen::Matrix3d edges;
    for (int k = 0; k < 4; ++k) simplex.vertices[static_cast<size_t>(k)] = input.T(t, k);
    for (int k = 0; k < 3; ++k) edges.col(k) = scale * (input.V.row(input.T(t, k + 1)) - input.V.row(input.T(t, 0))).transpose();
    simplex.axes = {0, 1, 2};
    if (detail::set_reference<3>(simplex, edges)) simplices.push_back(simplex);
  }
  Eigen::Matrix<char, Eigen::Dynamic, 3> free_mask = Eigen::Matrix<char, Eigen::Dynamic, 3>::Zero(V.rows(), 3);
  free_mask.bottomRows(V.rows() - n_surface).setOnes();
  return detail::optimise_foldover_free(simplices, free_mask, V, options.volume_energy);
}

}  // namespace

int split_chart_chords(TriMesh& surface, Labeling& labeling) {
  if (labeling.size() != surface.n_faces()) throw InvalidInputError("split_chart_chords: one label per triangle needed");
  int n_split = 0;
  for (;;) {
    const PolycubeCharts charts = detail::analyse_polycube_charts(surface.F, surface.n_vertices(), labeling);
    const geometry::MeshAdjacency adjacency = geometry::build_adjacency(surface);
    std::vector<char> on_boundary(static_cast<size_t>(surface.n_vertices()), 0);
    for (int e = 0; e < adjacency.n_edges(); ++e) {
      const auto faces = adjacency.edge_faces.row(e);
      if (faces.size() == 2 && charts.chart_of_face(faces[0]) != charts.chart_of_face(faces[1]))
        on_boundary[static_cast<size_t>(adjacency.edges(e, 0))] = on_boundary[static_cast<size_t>(adjacency.edges(e, 1))] = 1;
    }
    // One chord per face and pass (a face with several is split again in the next pass).
    std::vector<char> face_used(static_cast<size_t>(surface.n_faces()), 0);
    std::vector<std::array<int, 3>> faces;
    std::vector<int> labels;
    std::vector<Vec3> added;
    std::vector<std::array<int, 2>> replaced;  // face -> its two halves (indices into faces)
    for (int e = 0; e < adjacency.n_edges(); ++e) {
      const auto ef = adjacency.edge_faces.row(e);
      const int a = adjacency.edges(e, 0), b = adjacency.edges(e, 1);
      if (ef.size() != 2 || !on_boundary[static_cast<size_t>(a)] || !on_boundary[static_cast<size_t>(b)]) continue;
      if (charts.chart_of_face(ef[0]) != charts.chart_of_face(ef[1])) continue;  // a chart boundary edge
      if (face_used[static_cast<size_t>(ef[0])] || face_used[static_cast<size_t>(ef[1])]) continue;
      const int m = surface.n_vertices() + static_cast<int>(added.size());
      added.push_back(0.5 * (surface.vertex(a) + surface.vertex(b)));
      for (int f : ef) {
        face_used[static_cast<size_t>(f)] = 1;
        std::array<int, 3> tri{surface.F(f, 0), surface.F(f, 1), surface.F(f, 2)};
        // Rotate so that the split edge is tri[0] -> tri[1].
        while (!((tri[0] == a && tri[1] == b) || (tri[0] == b && tri[1] == a))) std::rotate(tri.begin(), tri.begin() + 1, tri.end());
        faces.push_back({tri[0], m, tri[2]});
        faces.push_back({m, tri[1], tri[2]});
        labels.push_back(labeling(f));
        labels.push_back(labeling(f));
      }
    }
    if (added.empty()) return n_split;
    n_split += static_cast<int>(added.size());
    for (int f = 0; f < surface.n_faces(); ++f)
      if (!face_used[static_cast<size_t>(f)]) {
        faces.push_back({surface.F(f, 0), surface.F(f, 1), surface.F(f, 2)});
        labels.push_back(labeling(f));
      }
    const int n_old = surface.n_vertices();
    surface.V.conservativeResize(n_old + static_cast<Eigen::Index>(added.size()), 3);
    for (size_t k = 0; k < added.size(); ++k) surface.V.row(n_old + static_cast<Eigen::Index>(k)) = added[k].transpose();
    surface.F.resize(static_cast<Eigen::Index>(faces.size()), 3);
    labeling.resize(static_cast<Eigen::Index>(faces.size()));
    for (size_t f = 0; f < faces.size(); ++f) {
      surface.F.row(static_cast<Eigen::Index>(f)) << faces[f][0], faces[f][1], faces[f][2];
      labeling(static_cast<Eigen::Index>(f)) = labels[f];
    }
  }
}

SurfaceMapResult map_to_polycube(const TriMesh& surface, const TetMeshingResult& volume, const Labeling& labeling,
                                 const PolycubePositioningResult& positioned, const SurfaceMapOptions& options) {
  options.validate();
  detail::check_volume_inputs(surface, volume);
  if (positioned.V.rows() != volume.tets.V.rows())
    throw InvalidInputError("map_to_polycube: the positioned PolyCube is not of this tet mesh");
  const PolycubeCharts charts = detail::analyse_polycube_charts(surface.F, surface.n_vertices(), labeling);

  SurfaceMapResult result;
  Eigen::MatrixX3d P = positioned.V.topRows(surface.n_vertices());
  // A chart folded by the positioning takes its embedding weights from the input surface.
  std::vector<char> use_input(static_cast<size_t>(charts.n_charts()), 0);
  for (int f = 0; f < surface.n_faces(); ++f)
    if (!faces_its_label(P, surface.F, labeling, f)) use_input[static_cast<size_t>(charts.chart_of_face(f))] = 1;
  std::tie(result.n_polycube_edges, result.n_degenerate_polycube_edges) =
      map_boundaries_by_arc_length(surface, charts, P);
  {
    // Per chart, the first embedding without flipped triangles among: mean-value weights as chosen
    // above, mean-value weights of the input, uniform weights; else the one with the fewest flips.
    const Eigen::MatrixX3d boundary_fixed = P;
    std::vector<Eigen::MatrixX3d> candidates;
    std::vector<std::vector<int>> flips;
    for (int mode = 0; mode < 3; ++mode) {
      std::vector<char> modes = use_input;
      if (mode > 0) std::fill(modes.begin(), modes.end(), static_cast<char>(mode));
      Eigen::MatrixX3d candidate = boundary_fixed;
      embed_chart_interiors(surface, charts, modes, positioned.V, candidate);
      std::vector<int> chart_flips(static_cast<size_t>(charts.n_charts()), 0);
      for (int f = 0; f < surface.n_faces(); ++f)
        if (!faces_its_label(candidate, surface.F, labeling, f)) ++chart_flips[static_cast<size_t>(charts.chart_of_face(f))];
      candidates.push_back(std::move(candidate));
      flips.push_back(std::move(chart_flips));
      if (std::all_of(flips.back().begin(), flips.back().end(), [](int n) { return n == 0; }) && mode == 0) break;
    }
    std::vector<int> best(static_cast<size_t>(charts.n_charts()), 0);
    for (int c = 0; c < charts.n_charts(); ++c)
      for (size_t m = 1; m < candidates.size(); ++m)
        if (flips[m][static_cast<size_t>(c)] < flips[static_cast<size_t>(best[static_cast<size_t>(c)])][static_cast<size_t>(c)])
          best[static_cast<size_t>(c)] = static_cast<int>(m);
    // A vertex takes the candidate of its chart (chart-interior vertices belong to one chart).
    for (int f = 0; f < surface.n_faces(); ++f) {
      const auto& chosen = candidates[static_cast<size_t>(best[static_cast<size_t>(charts.chart_of_face(f))])];
      for (int k = 0; k < 3; ++k) P.row(surface.F(f, k)) = chosen.row(surface.F(f, k));
    }
  }
  for (int f = 0; f < surface.n_faces(); ++f) result.n_flipped_faces_initial += faces_its_label(P, surface.F, labeling, f) ? 0 : 1;
  if (options.improve_map) {
    const detail::FoldoverFreeStats stats = improve_surface_map(surface, labeling, charts, options, P);
    logger().debug("surface map improvement: flipped {} -> {}, energy {:.6g} -> {:.6g}, {} outer iterations, {} evaluations",
                   stats.n_inverted_before, stats.n_inverted_after, stats.energy_before, stats.energy_after,
                   stats.n_outer_iterations, stats.n_evaluations);
  }
  for (int f = 0; f < surface.n_faces(); ++f) result.n_flipped_faces += faces_its_label(P, surface.F, labeling, f) ? 0 : 1;
  for (int v = 0; v < surface.n_vertices(); ++v)
    for (int axis = 0; axis < 3; ++axis) {
      const int plane = charts.vertex_plane(v, axis);
      if (plane >= 0)
        result.planarity_residual = std::max(
            result.planarity_residual, std::abs(P(v, axis) - positioned.planes[static_cast<size_t>(plane)].coordinate));
    }

  detail::DeformationEngine engine(surface.F, volume.tets, charts);
  result.V = engine.solve_interior(positioned.V, P);
  if (options.improve_map) {
    const detail::FoldoverFreeStats stats = improve_volume_map(volume.tets, surface.n_vertices(), options, result.V);
    logger().debug("volume map improvement: inverted tets {} -> {}, energy {:.6g} -> {:.6g}, {} outer iterations, {} evaluations",
                   stats.n_inverted_before, stats.n_inverted_after, stats.energy_before, stats.energy_after,
                   stats.n_outer_iterations, stats.n_evaluations);
  }
  const detail::UntangleStats untangling =
      detail::untangle_free_vertices(volume.tets.T, surface.n_vertices(), result.V, options.max_untangle_sweeps);
  result.n_inverted_tets_before_untangling = untangling.n_inverted_before;
  result.n_inverted_tets = count_inverted_tets(result.V, volume.tets.T);
  logger().debug("surface map: {} PolyCube edges ({} degenerate), {} flipped faces, inverted tets {} -> {}",
                 result.n_polycube_edges, result.n_degenerate_polycube_edges, result.n_flipped_faces,
                 untangling.n_inverted_before, result.n_inverted_tets);
  return result;
}

}  // namespace polyskel::polycut
