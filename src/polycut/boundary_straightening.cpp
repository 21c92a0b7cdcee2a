// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/polycut/boundary_straightening.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <optional>
#include <utility>

#include <fmt/ranges.h>

#include "polyskel/core/log.h"
#include "polyskel/geometry/mesh_measures.h"
#include "polyskel/polycut/labeling_constraints.h"
#include "polyskel/polycut/labeling_defects.h"
#include "polyskel/polycut/polycube_edge_orientation.h"
#include "polyskel/polycut/validity_repair.h"

namespace polyskel::polycut {

namespace {

/// What a move is judged by: validity, the chart structure, the defects (turning points and
/// zero-length PolyCube edges).
struct LabelingState {
  ChartAnalysis analysis;
  LabelingDefects defects;

  LabelingState(const TriMesh& mesh, const geometry::MeshAdjacency& adjacency, const Labeling& labels,
                const TurningPointOptions& options, bool zero_length_edges_are_defects)
      : analysis(analyze_charts(mesh, adjacency, labels)),
        defects(find_labeling_defects(mesh, analysis, options, {.zero_length_edges = zero_length_edges_are_defects})) {}
  [[nodiscard]] int n_defects() const { return defects.total(); }
  /// Is `candidate` better? Validity never lost, at most `new_charts_allowed` charts
  /// created (small charts may be absorbed by their neighbours), fewer defects.
  /// Has `candidate` no more turning points and no more zero-length edges? (Each on its own:
  /// a clean-up must not trade one for the other.)
  [[nodiscard]] bool no_new_defects_in(const LabelingState& candidate) const {
    return candidate.defects.n_turning_points <= defects.n_turning_points &&
           candidate.defects.n_zero_length_edges <= defects.n_zero_length_edges;
  }
  [[nodiscard]] bool improved_by(const LabelingState& candidate, int new_charts_allowed = 0) const {
    if (analysis.valid() && !candidate.analysis.valid()) return false;
    if (candidate.analysis.n_charts() > analysis.n_charts() + new_charts_allowed) return false;
    return candidate.n_defects() < n_defects();
  }
  /// Charts with fewer than `faces` faces.
  [[nodiscard]] int charts_smaller_than(size_t faces) const {
    return static_cast<int>(std::count_if(analysis.chart_faces.begin(), analysis.chart_faces.end(),
                                          [&](const auto& chart) { return chart.size() < faces; }));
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
    LabelingState state(mesh_, adjacency_, labels, turning_points_, options_.remove_zero_length_edges);
    result.defects_before = state.n_defects();
    for (int pass = 0; pass < options_.max_passes && state.n_defects() > 0; ++pass) {
      bool any = false;
      // Boundaries are re-read after every kept move: indices change with the analysis.
      for (size_t b = 0; b < state.analysis.boundaries.size(); ++b) {
        if (state.defects.boundaries[b].count == 0) continue;
        if (try_boundary(labels, state, b, result)) any = true;
      }
      if (!any) break;
    }
    result.defects_after = state.n_defects();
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
    Bridge,      ///< Recut with both labels of the boundary's axis added: a face of that axis
                 ///< (the PolyCube face a turning boundary is missing) may grow there
  };

  /// Tries the moves on boundary b, smallest region and weakest compactness first; keeps the
  /// first that improves the labelling (and replaces `state`). A short boundary nearly
  /// orthogonal to its axis cannot be straightened between fixed corners: the other moves
  /// re-cut every chart near it, optionally barring one or both of its labels along it,
  /// which moves or removes the boundary (Flip: the charts at its two ends meet), or among
  /// the labels of the charts reaching beyond the region only, so small charts squeezed
  /// inside dissolve. A candidate that breaks validity is repaired (§2.4.1-2.4.2) first.
  bool try_boundary(Labeling& labels, LabelingState& state, size_t b, BoundaryStraighteningResult& result) {
    const ChartBoundary& boundary = state.analysis.boundaries[b];
    const int label_a = state.analysis.chart_label[static_cast<size_t>(boundary.chart_a)];
    const int label_b = state.analysis.chart_label[static_cast<size_t>(boundary.chart_b)];
    std::vector<char> on_boundary(static_cast<size_t>(mesh_.n_vertices()), 0);
    for (int v : boundary.vertices) on_boundary[static_cast<size_t>(v)] = 1;
    const std::vector<Trial> trials = plan_trials(labels, state, b);
    // A move that creates one chart (a PolyCube face the turning boundary was missing) is
    // kept only when no move without one works, and only if that chart is not a sliver.
    std::optional<Outcome> with_new_chart;
    // Candidates are independent: a batch is evaluated in parallel and scanned in order, so
    // the move kept is the first that works whatever the thread count (a fixed batch size
    // keeps even the work done the same).
    constexpr size_t kBatch = 4;
    for (size_t start = 0; start < trials.size(); start += kBatch) {
      const size_t end = std::min(start + kBatch, trials.size());
      std::vector<std::optional<Outcome>> outcomes(end - start);
      tbb::parallel_for(start, end, [&](size_t i) { outcomes[i - start] = evaluate(trials[i], labels, state, on_boundary); });
      for (size_t i = start; i < end; ++i) {
        ++result.moves_tried;
        auto& outcome = outcomes[i - start];
        if (!outcome) continue;  // the re-cut changed nothing
        const LabelingState& next = outcome->state;
        logger().trace("straightening: boundary {} move {} radius {} factor {} region {}: charts {} -> {}, valid {}, "
                       "defects {} -> {}, small charts {} -> {}", b, static_cast<int>(trials[i].move),
                       trials[i].radius, trials[i].factor, trials[i].region->size(), state.analysis.n_charts(),
                       next.analysis.n_charts(), next.analysis.valid(), state.n_defects(), next.n_defects(),
                       state.charts_smaller_than(options_.min_new_chart_faces),
                       next.charts_smaller_than(options_.min_new_chart_faces));
        if (state.improved_by(next)) {
          labels = std::move(outcome->labels);
          state = std::move(outcome->state);
          ++result.moves_kept;
          return true;
        }
        if (!with_new_chart && options_.allow_new_chart && state.improved_by(next, 1) &&
            next.charts_smaller_than(options_.min_new_chart_faces) <= state.charts_smaller_than(options_.min_new_chart_faces))
          with_new_chart = std::move(outcome);
      }
    }
    if (with_new_chart) {
      labels = std::move(with_new_chart->labels);
      state = std::move(with_new_chart->state);
      ++result.moves_kept;
      ++result.charts_created;
      return true;
    }
    logger().debug("straightening: boundary {} ({} | {}, {} edges, axis {}{}) keeps its defects at {}", b,
                   label_name(label_a), label_name(label_b), boundary.edges.size(), boundary.axis,
                   state.defects.boundaries[b].zero_length ? ", zero-length" : "",
                   fmt::join(state.defects.boundaries[b].sites, " "));
    return false;
  }

  /// One candidate move: a re-cut of `region` among `labels_in_move`, `barred` on faces
  /// touching the boundary, with c multiplied by `factor`.
  struct Trial {
    Move move;
    double radius;
    double factor;
    std::shared_ptr<const std::vector<int>> region;  ///< shared by the factors of one radius
    std::uint8_t labels_in_move;
    std::uint8_t barred;
  };
  struct Outcome {
    Labeling labels;
    LabelingState state;
  };

  /// The moves on boundary b, in the order they are tried (smallest region and weakest
  /// compactness first within each move).
  std::vector<Trial> plan_trials(const Labeling& labels, const LabelingState& state, size_t b) const {
    const ChartBoundary& boundary = state.analysis.boundaries[b];
    // A zero-length edge is removed as a whole (Flip: the plane chart at its ends takes it
    // over), so its regions grow from every vertex of it.
    const BoundaryDefects& defects = state.defects.boundaries[b];
    const auto& turning = defects.zero_length ? boundary.vertices : defects.sites;
    const int label_a = state.analysis.chart_label[static_cast<size_t>(boundary.chart_a)];
    const int label_b = state.analysis.chart_label[static_cast<size_t>(boundary.chart_b)];
    std::vector<Trial> trials;
    for (Move move : {Move::Straighten, Move::Recut, Move::ShrinkA, Move::ShrinkB, Move::Flip, Move::Dissolve,
                       Move::Bridge})
      for (double radius : options_.radii_in_edges) {
        if (move != Move::Straighten && !options_.corner_moves) break;
        auto in_move = [&](int f) {
          const int chart = state.analysis.chart_of_face(f);
          return move != Move::Straighten || chart == boundary.chart_a || chart == boundary.chart_b;
        };
        auto region = std::make_shared<const std::vector<int>>(region_near(turning, radius * mean_edge_length_, in_move));
        if (region->size() < 2) continue;
        std::uint8_t labels_in_move = 0;
        if (move == Move::Straighten)
          labels_in_move = static_cast<std::uint8_t>((1u << label_a) | (1u << label_b));
        else if (move == Move::Dissolve)
          labels_in_move = labels_of_charts_crossing(state.analysis, *region);
        else
          for (int f : *region) labels_in_move |= static_cast<std::uint8_t>(1u << labels(f));
        if (move == Move::Bridge) labels_in_move |= static_cast<std::uint8_t>(3u << (2 * boundary.axis));
        std::uint8_t barred = 0;
        if (move == Move::ShrinkA || move == Move::Flip) barred |= static_cast<std::uint8_t>(1u << label_a);
        if (move == Move::ShrinkB || move == Move::Flip) barred |= static_cast<std::uint8_t>(1u << label_b);
        for (double factor : options_.compactness_factors)
          trials.push_back({move, radius, factor, region, labels_in_move, barred});
      }
    return trials;
  }

  /// The labelling a trial gives and its analysis (validity repaired if the move broke it);
  /// nothing when the re-cut changes no face. Thread-safe: reads only shared state.
  std::optional<Outcome> evaluate(const Trial& trial, const Labeling& labels, const LabelingState& state,
                                  const std::vector<char>& on_boundary) const {
    Labeling candidate = labels;
    recut(candidate, *trial.region, trial.labels_in_move, trial.factor, [&](int f) {
      for (int k = 0; k < 3; ++k)
        if (on_boundary[static_cast<size_t>(mesh_.F(f, k))]) return trial.barred;
      return std::uint8_t{0};
    });
    if (std::all_of(trial.region->begin(), trial.region->end(), [&](int f) { return candidate(f) == labels(f); }))
      return std::nullopt;
    LabelingState next(mesh_, adjacency_, candidate, turning_points_, options_.remove_zero_length_edges);
    if (!next.analysis.valid() && state.analysis.valid()) {
      repair_validity(mesh_, adjacency_, problem_, candidate, allowed_);
      next = LabelingState(mesh_, adjacency_, candidate, turning_points_, options_.remove_zero_length_edges);
    }
    return Outcome{std::move(candidate), std::move(next)};
  }

 public:
  /// Dissolves the charts of fewer than `max_faces` faces covering less than `max_area` into
  /// their neighbours, one at a time (smallest first), each kept only if the labelling stays
  /// valid with no more turning points and fewer charts, fewer of them small. Returns how
  /// many charts fewer the labelling has.
  int remove_small_charts(Labeling& labels, size_t max_faces, double max_area, double max_feature_angle_rad,
                          double min_feature_crease_rad) {
    const Eigen::VectorXd areas = geometry::face_areas(mesh_);
    normals_ = geometry::face_normals(mesh_);
    max_feature_angle_ = max_feature_angle_rad;
    min_feature_crease_ = min_feature_crease_rad;
    LabelingState state(mesh_, adjacency_, labels, turning_points_, options_.remove_zero_length_edges);
    const int charts_before = state.analysis.n_charts();
    const bool realisable = state.analysis.valid() && polycube_realisability(mesh_, labels).realisable;
    std::vector<char> tried(static_cast<size_t>(mesh_.n_faces()), 0);
    while (true) {
      const int chart = smallest_untried_chart(state.analysis, areas, max_faces, max_area, tried);
      if (chart < 0) break;
      const auto& faces = state.analysis.chart_faces[static_cast<size_t>(chart)];
      for (int f : faces) tried[static_cast<size_t>(f)] = 1;
      const size_t n_faces = faces.size();
      dissolve_chart(labels, state, chart, [&](Labeling& candidate, LabelingState& next) {
        if (next.analysis.valid() && state.n_defects() == 0 && next.n_defects() > 0 &&
            next.analysis.n_charts() < state.analysis.n_charts()) {
          // The neighbours closed over the chart with a bend: straighten it out (only on a
          // monotone labelling, where the new turning points are the only ones).
          run(candidate);
          next = LabelingState(mesh_, adjacency_, candidate, turning_points_, options_.remove_zero_length_edges);
        }
        logger().trace("small charts: chart {} ({} faces): charts {} -> {}, small {} -> {}, valid {}, "
                       "defects {} -> {}", chart, n_faces, state.analysis.n_charts(), next.analysis.n_charts(),
                       state.charts_smaller_than(max_faces), next.charts_smaller_than(max_faces),
                       next.analysis.valid(), state.n_defects(), next.n_defects());
        return next.analysis.valid() && state.no_new_defects_in(next) &&
               next.analysis.n_charts() < state.analysis.n_charts() &&
               next.charts_smaller_than(max_faces) < state.charts_smaller_than(max_faces) &&
               stays_realisable(realisable, candidate);
      });
    }
    return charts_before - state.analysis.n_charts();
  }

  /// Re-cuts each boundary's two charts near it with the plain energy of Eq. 2.1 (the
  /// straightening's raised compactness and the search's biases undone), keeping each
  /// re-cut that leaves the chart structure, the validity and the turning points as they
  /// were: the boundaries move back towards the fidelity optimum where they can. Returns the
  /// boundaries moved.
  int polish_boundaries(Labeling& labels, double radius_in_edges) {
    LabelingState state(mesh_, adjacency_, labels, turning_points_, options_.remove_zero_length_edges);
    const bool realisable = state.analysis.valid() && polycube_realisability(mesh_, labels).realisable;
    int moved = 0;
    for (size_t b = 0; b < state.analysis.boundaries.size(); ++b) {
      const ChartBoundary boundary = state.analysis.boundaries[b];
      if (boundary.axis < 0) continue;
      const int label_a = state.analysis.chart_label[static_cast<size_t>(boundary.chart_a)];
      const int label_b = state.analysis.chart_label[static_cast<size_t>(boundary.chart_b)];
      const auto region = region_near(boundary.vertices, radius_in_edges * mean_edge_length_, [&](int f) {
        const int chart = state.analysis.chart_of_face(f);
        return chart == boundary.chart_a || chart == boundary.chart_b;
      });
      Labeling candidate = labels;
      recut(candidate, region, static_cast<std::uint8_t>((1u << label_a) | (1u << label_b)), 1.0,
            [](int) { return std::uint8_t{0}; });
      if (candidate == labels) continue;
      LabelingState next(mesh_, adjacency_, candidate, turning_points_, options_.remove_zero_length_edges);
      if (next.analysis.valid() != state.analysis.valid() || next.analysis.n_charts() != state.analysis.n_charts() ||
          next.analysis.boundaries.size() != state.analysis.boundaries.size() ||
          !state.no_new_defects_in(next) || !stays_realisable(realisable, candidate))
        continue;
      labels = std::move(candidate);
      state = std::move(next);
      ++moved;
    }
    return moved;
  }

 private:
  /// A clean-up may not turn a labelling some PolyCube realises into one none does
  /// (polycube_edge_orientation.h); `candidate` must be valid.
  [[nodiscard]] bool stays_realisable(bool realisable, const Labeling& candidate) const {
    return !realisable || polycube_realisability(mesh_, candidate).realisable;
  }

  /// Re-cuts growing rings around `chart` among the labels found there, the chart's own label
  /// barred wherever another chart of that label does not already hold the face (so the
  /// chart cannot just move next door), smallest ring and weakest compactness first. The
  /// first candidate `accept(candidate, next)` takes (it may change both) replaces `labels`
  /// and `state`; returns whether one did.
  template <class Accept>
  bool dissolve_chart(Labeling& labels, LabelingState& state, int chart, const Accept& accept) {
    const auto& faces = state.analysis.chart_faces[static_cast<size_t>(chart)];
    const int label = state.analysis.chart_label[static_cast<size_t>(chart)];
    const auto bit = static_cast<std::uint8_t>(1u << label);
    std::vector<int> seeds;
    for (int f : faces)
      for (int k = 0; k < 3; ++k) seeds.push_back(mesh_.F(f, k));
    for (double radius : options_.radii_in_edges) {
      const auto region = region_near(seeds, radius * mean_edge_length_, [](int) { return true; });
      std::uint8_t region_labels = 0;
      for (int f : region) region_labels |= static_cast<std::uint8_t>(1u << labels(f));
      for (double factor : options_.compactness_factors) {
        Labeling candidate = labels;
        recut(candidate, region, region_labels, factor, [&](int f) {
          const int owner = state.analysis.chart_of_face(f);
          return owner == chart || labels(f) != label ? bit : std::uint8_t{0};
        });
        if (candidate == labels) continue;
        LabelingState next(mesh_, adjacency_, candidate, turning_points_, options_.remove_zero_length_edges);
        if (!accept(candidate, next)) continue;
        labels = std::move(candidate);
        state = std::move(next);
        return true;
      }
    }
    return false;
  }

  /// The smallest chart (fewest faces, then lowest index) under both limits whose faces were
  /// not tried yet; -1 when none.
  int smallest_untried_chart(const ChartAnalysis& analysis, const Eigen::VectorXd& areas, size_t max_faces,
                             double max_area, const std::vector<char>& tried) const {
    int best = -1;
    for (int c = 0; c < analysis.n_charts(); ++c) {
      const auto& faces = analysis.chart_faces[static_cast<size_t>(c)];
      if (faces.size() >= max_faces || tried[static_cast<size_t>(faces.front())]) continue;
      double area = 0.0, aligned = 0.0;
      const Vec3 direction = label_direction(analysis.chart_label[static_cast<size_t>(c)]);
      for (int f : faces) {
        area += areas(f);
        aligned += areas(f) * std::acos(std::clamp(normals_.row(f).dot(direction.transpose()), -1.0, 1.0));
      }
      if (area >= max_area) continue;
      if (area > 0.0 && aligned / area < max_feature_angle_ && boundary_crease(analysis, c) >= min_feature_crease_)
        continue;  // a real face of the shape
      if (best < 0 || faces.size() < analysis.chart_faces[static_cast<size_t>(best)].size()) best = c;
    }
    return best;
  }

  /// Length-weighted mean angle (radians) between the normals of the two faces of chart c's
  /// boundary edges: how sharp the crease around it is.
  double boundary_crease(const ChartAnalysis& analysis, int c) const {
    double weighted = 0.0, total = 0.0;
    for (int b : analysis.chart_boundaries[static_cast<size_t>(c)])
      for (int e : analysis.boundaries[static_cast<size_t>(b)].edges) {
        const auto faces = adjacency_.edge_faces.row(e);
        if (faces.size() != 2) continue;
        const double length = (mesh_.vertex(adjacency_.edges(e, 1)) - mesh_.vertex(adjacency_.edges(e, 0))).norm();
        const double cosine = std::clamp(normals_.row(faces[0]).dot(normals_.row(faces[1])), -1.0, 1.0);
        weighted += length * std::acos(cosine);
        total += length;
      }
    return total > 0.0 ? weighted / total : 0.0;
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
    return faces_within_radius(adjacency_, mesh_.V, centroids_, turning, radius, in_move);
  }

  /// The graph cut of Eq. 2.1 on `region` among `label_set` (less `barred(f)` per face), with c
  /// multiplied by `factor`
  /// (equivalently: the fidelity divided by it); the rest of the mesh is fixed, and so are
  /// region faces that `allowed_` bars from every label of the set.
  template <class Barred>
  void recut(Labeling& labels, const std::vector<int>& region, std::uint8_t label_set, double factor,
             const Barred& barred) const {
    std::vector<std::uint8_t> masks;
    masks.reserve(region.size());
    for (int f : region) {
      const std::uint8_t allowed = allowed_.empty() ? kAllLabels : allowed_[static_cast<size_t>(f)];
      masks.push_back(static_cast<std::uint8_t>(label_set & allowed & ~barred(f)));
    }
    const LabelingEnergy energy = problem_.make_region(region, nullptr, masks, factor);
    if (!energy.free_nodes.empty()) minimize_by_alpha_expansion(energy, labels);
  }

  const TriMesh& mesh_;
  const geometry::MeshAdjacency& adjacency_;
  const PolycubeEnergy& problem_;
  // Copies, not references: a temporary passed in (an empty mask, options built on the spot)
  // would otherwise dangle.
  const std::vector<std::uint8_t> allowed_;
  const TurningPointOptions turning_points_;
  const BoundaryStraighteningOptions options_;
  double mean_edge_length_;
  Eigen::MatrixX3d centroids_;
  Eigen::MatrixX3d normals_;        // remove_small_charts only
  double max_feature_angle_ = 0.0;  // remove_small_charts only
  double min_feature_crease_ = 0.0;  // remove_small_charts only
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

int remove_small_charts(const TriMesh& mesh, const geometry::MeshAdjacency& adjacency, const PolycubeEnergy& problem,
                        Labeling& labels, const SmallChartOptions& options, const TurningPointOptions& turning_points) {
  if (options.max_faces == 0) return 0;
  BoundaryStraighteningOptions recut_options;
  recut_options.radii_in_edges = options.radii_in_edges;
  recut_options.compactness_factors = options.compactness_factors;
  Straightener straightener(mesh, adjacency, problem, {}, turning_points, recut_options);
  const double max_area = options.max_area_fraction * geometry::face_areas(mesh).sum();
  return straightener.remove_small_charts(labels, options.max_faces, max_area,
                                          options.max_feature_angle_deg * std::numbers::pi / 180.0,
                                          options.min_feature_crease_deg * std::numbers::pi / 180.0);
}

int polish_boundaries(const TriMesh& mesh, const geometry::MeshAdjacency& adjacency, const PolycubeEnergy& problem,
                      Labeling& labels, double radius_in_edges, const TurningPointOptions& turning_points) {
  Straightener straightener(mesh, adjacency, problem, {}, turning_points, {});
  return straightener.polish_boundaries(labels, radius_in_edges);
}

}  // namespace polyskel::polycut
