// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/polycut/boundary_straightening.h"

#include <algorithm>
#include <queue>

#include <fmt/ranges.h>

#include "polyskel/core/log.h"
#include "polyskel/geometry/mesh_measures.h"
#include "polyskel/polycut/labeling_constraints.h"
#include "polyskel/polycut/validity_repair.h"

namespace polyskel::polycut {

namespace {

/// What a move is judged by: validity, the chart structure, the turning points.
struct LabelingState {
  ChartAnalysis analysis;
  std::vector<BoundaryMonotonicity> monotonicity;
  int turning_points = 0;

  LabelingState(const TriMesh& mesh, const geometry::MeshAdjacency& adjacency, const Labeling& labels,
                const TurningPointOptions& options)
      : analysis(analyze_charts(mesh, adjacency, labels)),
        monotonicity(analyze_monotonicity(mesh, analysis, options)) {
    for (const auto& m : monotonicity) turning_points += m.n_turning_points;
  }
  /// Is `candidate` better? Validity never lost, no chart created (small charts may be
  /// absorbed by their neighbours), fewer turning points.
  [[nodiscard]] bool improved_by(const LabelingState& candidate) const {
    if (analysis.valid() && !candidate.analysis.valid()) return false;
    if (candidate.analysis.n_charts() > analysis.n_charts()) return false;
    return candidate.turning_points < turning_points;
  }
};

class Straightener {
 public:
  Straightener(const TriMesh& mesh, const geometry::MeshAdjacency& adjacency, const PolycubeEnergy& problem,
               const std::vector<std::uint8_t>& allowed, const TurningPointOptions& turning_points,
               const BoundaryStraighteningOptions& options)
      : mesh_(mesh),
        adjacency_(adjacency),
        problem_(problem),
        allowed_(allowed),
        turning_points_(turning_points),
        options_(options),
        mean_edge_length_(geometry::mean_edge_length(mesh)),
        centroids_(geometry::face_centroids(mesh)) {}

  BoundaryStraighteningResult run(Labeling& labels) {
    BoundaryStraighteningResult result;
    LabelingState state(mesh_, adjacency_, labels, turning_points_);
    result.turning_points_before = state.turning_points;
    for (int pass = 0; pass < options_.max_passes && state.turning_points > 0; ++pass) {
      bool any = false;
      // Boundaries are re-read after every kept move: indices change with the analysis.
      for (size_t b = 0; b < state.analysis.boundaries.size(); ++b) {
        if (state.monotonicity[b].n_turning_points == 0) continue;
        if (try_boundary(labels, state, b, result)) any = true;
      }
      if (!any) break;
    }
    result.turning_points_after = state.turning_points;
    return result;
  }

 private:
  /// The local moves, in the order they are tried at each radius.
  enum class Move {
    Straighten,  ///< the two charts of the boundary alone: the boundary moves, its corners stay
    Recut,       ///< every chart near the turning point: corners move too
    ShrinkA,     ///< Recut with the boundary's first label barred along it
    ShrinkB,     ///< ... the second label
    Flip,        ///< ... both: the charts at the boundary's ends meet instead
    Dissolve,    ///< Recut among the labels of the charts reaching beyond the region only
  };

  /// Tries the moves on boundary b, smallest region and weakest compactness first; keeps the
  /// first that improves the labelling (and replaces `state`). A short boundary nearly
  /// orthogonal to its axis cannot be straightened between fixed corners: the other moves
  /// re-cut every chart near it, optionally barring one or both of its labels along it,
  /// which moves or removes the boundary (Flip: the charts at its two ends meet), or among
  /// the labels of the charts reaching beyond the region only, so small charts squeezed
  /// inside dissolve. A candidate that breaks validity is repaired (§2.4.1-2.4.2) first.
  bool try_boundary(Labeling& labels, LabelingState& state, size_t b, BoundaryStraighteningResult& result) {
    const ChartBoundary boundary = state.analysis.boundaries[b];
    const std::vector<int> turning = state.monotonicity[b].turning_vertices;
    const int label_a = state.analysis.chart_label[static_cast<size_t>(boundary.chart_a)];
    const int label_b = state.analysis.chart_label[static_cast<size_t>(boundary.chart_b)];
    std::vector<char> on_boundary(static_cast<size_t>(mesh_.n_vertices()), 0);
    for (int v : boundary.vertices) on_boundary[static_cast<size_t>(v)] = 1;
    for (Move move : {Move::Straighten, Move::Recut, Move::ShrinkA, Move::ShrinkB, Move::Flip, Move::Dissolve})
      for (double radius : options_.radii_in_edges) {
        if (move != Move::Straighten && !options_.corner_moves) break;
        auto in_move = [&](int f) {
          const int chart = state.analysis.chart_of_face(f);
          return move != Move::Straighten || chart == boundary.chart_a || chart == boundary.chart_b;
        };
        const auto region = region_near(turning, radius * mean_edge_length_, in_move);
        if (region.size() < 2) continue;
        std::uint8_t labels_in_move = 0;
        if (move == Move::Straighten)
          labels_in_move = static_cast<std::uint8_t>((1u << label_a) | (1u << label_b));
        else if (move == Move::Dissolve)
          labels_in_move = labels_of_charts_crossing(state.analysis, region);
        else
          for (int f : region) labels_in_move |= static_cast<std::uint8_t>(1u << labels(f));
        std::uint8_t barred = 0;
        if (move == Move::ShrinkA || move == Move::Flip) barred |= static_cast<std::uint8_t>(1u << label_a);
        if (move == Move::ShrinkB || move == Move::Flip) barred |= static_cast<std::uint8_t>(1u << label_b);
        for (double factor : options_.compactness_factors) {
          ++result.moves_tried;
          Labeling candidate = labels;
          recut(candidate, region, labels_in_move, factor, [&](int f) {
            for (int k = 0; k < 3; ++k)
              if (on_boundary[static_cast<size_t>(mesh_.F(f, k))]) return barred;
            return std::uint8_t{0};
          });
          if (candidate == labels) continue;
          LabelingState next(mesh_, adjacency_, candidate, turning_points_);
          if (!next.analysis.valid() && state.analysis.valid()) {
            repair_validity(mesh_, adjacency_, problem_, candidate, allowed_);
            next = LabelingState(mesh_, adjacency_, candidate, turning_points_);
          }
          logger().trace("straightening: boundary {} move {} radius {} factor {} region {}: charts {} -> {}, valid {}, "
                         "turning points {} -> {}", b, static_cast<int>(move), radius, factor, region.size(),
                         state.analysis.n_charts(), next.analysis.n_charts(), next.analysis.valid(),
                         state.turning_points, next.turning_points);
          if (!state.improved_by(next)) continue;
          labels = std::move(candidate);
          state = std::move(next);
          ++result.moves_kept;
          return true;
        }
      }
    logger().debug("straightening: boundary {} ({} | {}, {} edges, axis {}) keeps its turning points at {}", b,
                   label_name(label_a), label_name(label_b), boundary.edges.size(), boundary.axis,
                   fmt::join(turning, " "));
    return false;
  }

  /// Labels of the charts that reach outside `region`: the charts wholly inside it (small
  /// charts squeezed around the turning point) are dissolved by the move.
  static std::uint8_t labels_of_charts_crossing(const ChartAnalysis& analysis, const std::vector<int>& region) {
    std::vector<int> inside(static_cast<size_t>(analysis.n_charts()), 0);
    for (int f : region) ++inside[static_cast<size_t>(analysis.chart_of_face(f))];
    std::uint8_t labels = 0;
    for (int c = 0; c < analysis.n_charts(); ++c)
      if (inside[static_cast<size_t>(c)] > 0 &&
          inside[static_cast<size_t>(c)] < static_cast<int>(analysis.chart_faces[static_cast<size_t>(c)].size()))
        labels |= static_cast<std::uint8_t>(1u << analysis.chart_label[static_cast<size_t>(c)]);
    return labels;
  }

  /// Faces within `radius` of a turning vertex, reached from it through edge-adjacent faces
  /// that `in_move` accepts (so the other side of a thin part is never included).
  template <class Accept>
  std::vector<int> region_near(const std::vector<int>& turning, double radius, const Accept& in_move) const {
    std::vector<char> in(static_cast<size_t>(mesh_.n_faces()), 0);
    std::vector<int> region;
    for (int v : turning) {
      const Vec3 centre = mesh_.vertex(v);
      std::queue<int> queue;
      for (int f : adjacency_.vertex_faces.row(v))
        if (in_move(f) && !in[static_cast<size_t>(f)]) in[static_cast<size_t>(f)] = 1, queue.push(f), region.push_back(f);
      while (!queue.empty()) {
        const int f = queue.front();
        queue.pop();
        for (int k = 0; k < 3; ++k) {
          const int g = adjacency_.face_faces(f, k);
          if (g < 0 || in[static_cast<size_t>(g)] || !in_move(g)) continue;
          if ((centroids_.row(g).transpose() - centre).norm() > radius) continue;
          in[static_cast<size_t>(g)] = 1;
          queue.push(g);
          region.push_back(g);
        }
      }
    }
    std::sort(region.begin(), region.end());
    return region;
  }

  /// The graph cut of Eq. 2.1 on `region` among `label_set` (less `barred(f)` per face), with c
  /// multiplied by `factor`
  /// (equivalently: the fidelity divided by it); the rest of the mesh is fixed, and so are
  /// region faces that `allowed_` bars from every label of the set.
  template <class Barred>
  void recut(Labeling& labels, const std::vector<int>& region, std::uint8_t label_set, double factor,
             const Barred& barred) const {
    std::vector<std::uint8_t> masks(static_cast<size_t>(mesh_.n_faces()), kAllLabels);
    std::vector<std::uint8_t> active(static_cast<size_t>(mesh_.n_faces()), 0);
    for (int f : region) {
      const std::uint8_t allowed = allowed_.empty() ? kAllLabels : allowed_[static_cast<size_t>(f)];
      masks[static_cast<size_t>(f)] = static_cast<std::uint8_t>(label_set & allowed & ~barred(f));
      active[static_cast<size_t>(f)] = masks[static_cast<size_t>(f)] != 0;
    }
    LabelingEnergy energy = problem_.make(nullptr, &masks);
    for (int f : region)
      for (int l = 0; l < kNumLabels; ++l)
        if (masks[static_cast<size_t>(f)] >> l & 1) energy.unary(f, l) /= factor;
    minimize_by_alpha_expansion(energy, labels, active);
  }

  const TriMesh& mesh_;
  const geometry::MeshAdjacency& adjacency_;
  const PolycubeEnergy& problem_;
  const std::vector<std::uint8_t>& allowed_;
  const TurningPointOptions& turning_points_;
  const BoundaryStraighteningOptions& options_;
  double mean_edge_length_;
  Eigen::MatrixX3d centroids_;
};

}  // namespace

BoundaryStraighteningResult straighten_turning_points(const TriMesh& mesh,
                                                      const geometry::MeshAdjacency& adjacency,
                                                      const PolycubeEnergy& problem, Labeling& labels,
                                                      const std::vector<std::uint8_t>& allowed,
                                                      const TurningPointOptions& turning_points,
                                                      const BoundaryStraighteningOptions& options) {
  Straightener straightener(mesh, adjacency, problem, allowed, turning_points, options);
  return straightener.run(labels);
}

}  // namespace polyskel::polycut
