// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/polycut/boundary_refinement.h"

#include <maxflow.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <optional>

#include "polyskel/core/error.h"
#include "polyskel/core/log.h"
#include "polyskel/geometry/mesh_adjacency.h"
#include "polyskel/geometry/mesh_measures.h"
#include "polyskel/polycut/chart_analysis.h"
#include "polyskel/polycut/labeling_constraints.h"
#include "polyskel/polycut/labeling_defects.h"

namespace polyskel::polycut {

void BoundaryRefinementOptions::validate() const {
  auto require = [](bool ok, const char* what) {
    if (!ok) throw InvalidInputError(std::string("boundary refinement: ") + what);
  };
  require(compactness >= 0.0, "compactness must be >= 0");
  require(fidelity_sigma > 0.0, "fidelity_sigma must be > 0");
  require(alignment_sigma > 0.0, "alignment_sigma must be > 0");
  require(corner_radius_fraction > 0.0, "corner_radius_fraction must be > 0");
  require(n_rounds >= 0, "n_rounds must be >= 0");
}

namespace {

using Graph = maxflow::Graph<double, double, double>;

/// 1 - exp(-((x - 1) / sigma)^2 / 2): 0 at x = 1, towards 1 as x leaves it (Eq. 2.2, 2.5).
double falloff(double x, double sigma) {
  const double t = (x - 1.0) / sigma;
  return 1.0 - std::exp(-0.5 * t * t);
}

/// The direction of the boundary between two labels, chart of the first label on its left:
/// `direction[a][b]`, set for the label pairs of one move.
struct BoundaryDirections {
  std::array<std::array<Vec3, kNumLabels>, kNumLabels> direction{};
  void set(int left, int right, const Vec3& d) {
    direction[static_cast<size_t>(left)][static_cast<size_t>(right)] = d;
    direction[static_cast<size_t>(right)][static_cast<size_t>(left)] = -d;
  }
  [[nodiscard]] const Vec3& operator()(int left, int right) const {
    return direction[static_cast<size_t>(left)][static_cast<size_t>(right)];
  }
};

/// Eq. 2.2 and Eq. 2.5 on the deformed surface.
class RefinementEnergy {
 public:
  RefinementEnergy(const TriMesh& deformed, const geometry::MeshAdjacency& adjacency,
                   const BoundaryRefinementOptions& options)
      : adjacency_(adjacency), options_(options), normals_(geometry::face_normals(deformed)) {
    const Eigen::VectorXd areas = geometry::face_areas(deformed);
    const double mean_area = areas.size() > 0 ? areas.mean() : 1.0;
    face_weights_ = mean_area > 0.0 ? Eigen::VectorXd(areas / mean_area) : Eigen::VectorXd::Ones(areas.size());
    edge_units_.resize(deformed.n_faces() * 3, 3);
    edge_weights_.resize(deformed.n_faces() * 3);
    double total_length = 0.0;
    for (int f = 0; f < deformed.n_faces(); ++f)
      for (int k = 0; k < 3; ++k) {
        const Vec3 e = deformed.vertex(deformed.F(f, (k + 1) % 3)) - deformed.vertex(deformed.F(f, k));
        const double length = e.norm();
        const Vec3 unit = length > 0.0 ? Vec3(e / length) : Vec3::Zero();
        edge_units_.row(3 * f + k) = unit.transpose();
        edge_weights_(3 * f + k) = length;
        total_length += length;
      }
    const double mean_length = total_length / std::max<Eigen::Index>(1, edge_weights_.size());
    if (mean_length > 0.0) edge_weights_ /= mean_length;
  }

  /// F_f(label), Eq. 2.2 on the deformed normal, area-weighted.
  [[nodiscard]] double unary(int f, int label) const {
    return face_weights_(f) * falloff(normals_.row(f).dot(label_direction(label).transpose()), options_.fidelity_sigma);
  }
  /// c * C_pq of Eq. 2.5 for face p labelled `label_p` across its k-th edge from a face
  /// labelled `label_q`, length-weighted.
  [[nodiscard]] double pair(int p, int k, int label_p, int label_q, const BoundaryDirections& directions) const {
    if (label_p == label_q) return 0.0;
    const double alignment = edge_units_.row(3 * p + k).dot(directions(label_p, label_q).transpose());
    return options_.compactness * edge_weights_(3 * p + k) * falloff(alignment, options_.alignment_sigma);
  }

  /// The energy of `labels` on the faces of `free_faces` (flagged in `is_free`): their
  /// unaries and every pair term touching them, each once.
  [[nodiscard]] double region_energy(const Labeling& labels, const std::vector<int>& free_faces,
                                     const std::vector<char>& is_free, const BoundaryDirections& directions) const {
    double energy = 0.0;
    for (int p : free_faces) {
      energy += unary(p, labels(p));
      for (int k = 0; k < 3; ++k) {
        const int q = adjacency_.face_faces(p, k);
        if (q < 0 || (is_free[static_cast<size_t>(q)] && q < p)) continue;
        energy += pair(p, k, labels(p), labels(q), directions);
      }
    }
    return energy;
  }

  [[nodiscard]] const geometry::MeshAdjacency& adjacency() const { return adjacency_; }

 private:
  const geometry::MeshAdjacency& adjacency_;
  const BoundaryRefinementOptions& options_;
  Eigen::MatrixX3d normals_;
  Eigen::VectorXd face_weights_;
  Eigen::MatrixX3d edge_units_;   ///< row 3f + k: unit edge F(f,k) -> F(f,k+1), face f on its left
  Eigen::VectorXd edge_weights_;  ///< its length over the mean
};

/// A binary labelling problem x in {0, 1}^n: per-node costs and pair tables. Solved exactly by
/// one max-flow once submodular; pairs that are not are truncated (e01 raised), which keeps
/// the model an upper bound of the energy away from the current labelling (x = 0), so the
/// solution never costs more than the start [RKAT08].
class BinaryProblem {
 public:
  explicit BinaryProblem(int n_nodes) : cost_(static_cast<size_t>(n_nodes), {0.0, 0.0}) {}
  void add_unary(int node, double cost_0, double cost_1) {
    cost_[static_cast<size_t>(node)][0] += cost_0;
    cost_[static_cast<size_t>(node)][1] += cost_1;
  }
  void add_pair(int p, int q, double e00, double e01, double e10, double e11) {
    pairs_.push_back({p, q, e00, std::max(e01, e00 + e11 - e10), e10, e11});
  }
  /// The minimiser: x[i] = 1 for the sink side.
  [[nodiscard]] std::vector<char> solve() const {
    const int n = static_cast<int>(cost_.size());
    Graph graph(n, static_cast<int>(pairs_.size()) + 1);
    graph.add_node(n);
    std::vector<double> switch_cost(cost_.size());
    for (size_t i = 0; i < cost_.size(); ++i) switch_cost[i] = cost_[i][1] - cost_[i][0];
    for (const Pair& pair : pairs_) {
      // E = e00 + (e10 - e00) x_p + (e11 - e10) x_q + (e01 + e10 - e00 - e11) (1 - x_p) x_q.
      switch_cost[static_cast<size_t>(pair.p)] += pair.e10 - pair.e00;
      switch_cost[static_cast<size_t>(pair.q)] += pair.e11 - pair.e10;
      const double coupling = pair.e01 + pair.e10 - pair.e00 - pair.e11;
      if (coupling > 0.0) graph.add_edge(pair.p, pair.q, coupling, 0.0);
    }
    for (int i = 0; i < n; ++i) {
      const double c = switch_cost[static_cast<size_t>(i)];
      if (c > 0.0)
        graph.add_tweights(i, c, 0.0);
      else
        graph.add_tweights(i, 0.0, -c);
    }
    graph.maxflow();
    std::vector<char> x(cost_.size(), 0);
    for (int i = 0; i < n; ++i) x[static_cast<size_t>(i)] = graph.what_segment(i) == Graph::SINK ? 1 : 0;
    return x;
  }

 private:
  struct Pair {
    int p, q;
    double e00, e01, e10, e11;
  };
  std::vector<std::array<double, 2>> cost_;
  std::vector<Pair> pairs_;
};

/// Faces that may change in a move and their node numbers.
struct MoveRegion {
  std::vector<int> faces;    ///< ascending
  std::vector<char> is_free; ///< #F
  std::vector<int> node_of;  ///< #F, -1 outside
};

class BoundaryRefiner {
 public:
  BoundaryRefiner(const TriMesh& surface, const TriMesh& deformed, const geometry::MeshAdjacency& adjacency,
                  const BoundaryRefinementOptions& options)
      : surface_(surface),
        deformed_(deformed),
        adjacency_(adjacency),
        options_(options),
        energy_(deformed, adjacency, options),
        deformed_centroids_(geometry::face_centroids(deformed)) {}

  BoundaryRefinementResult run(Labeling& labels) {
    BoundaryRefinementResult result;
    const Labeling input = labels;
    analysis_ = analyze_charts(surface_, adjacency_, labels);
    n_defects_ = find_labeling_defects(surface_, analysis_, options_.turning_points).total();
    result.misalignment_before_deg = misalignment_deg(analysis_);
    for (int round = 0; round < options_.n_rounds; ++round) {
      const int kept_before = result.pair_moves_kept + result.corner_moves_kept;
      for (size_t b = 0; b < analysis_.boundaries.size(); ++b)
        if (auto candidate = pair_move(labels, b)) judge(labels, std::move(*candidate), result.pair_moves_kept, result);
      for (size_t i = 0; i < analysis_.corners.size(); ++i)
        if (auto candidate = corner_move(labels, analysis_.corners[i]))
          judge(labels, std::move(*candidate), result.corner_moves_kept, result);
      if (result.pair_moves_kept + result.corner_moves_kept == kept_before) break;
    }
    result.misalignment_after_deg = misalignment_deg(analysis_);
    result.faces_relabelled = static_cast<int>((labels.array() != input.array()).count());
    return result;
  }

 private:
  /// Keeps `candidate` if it keeps the chart structure, validity and the defects.
  void judge(Labeling& labels, Labeling&& candidate, int& kept, BoundaryRefinementResult& result) {
    ChartAnalysis next = analyze_charts(surface_, adjacency_, candidate);
    const int n_defects = next.valid() ? find_labeling_defects(surface_, next, options_.turning_points).total() : 0;
    if (!next.valid() || n_defects > n_defects_ || !same_structure(analysis_, next, labels, candidate)) {
      ++result.moves_rolled_back;
      return;
    }
    labels = std::move(candidate);
    analysis_ = std::move(next);
    n_defects_ = n_defects;
    ++kept;
  }

  /// Do `after` (of labelling `new_labels`) and `before` (of `old_labels`) have the same
  /// charts with the same labels, neighbours and corners? Charts are matched through their
  /// faces that kept their label, which must all agree.
  bool same_structure(const ChartAnalysis& before, const ChartAnalysis& after, const Labeling& old_labels,
                      const Labeling& new_labels) const {
    if (after.n_charts() != before.n_charts() || after.boundaries.size() != before.boundaries.size() ||
        after.corners.size() != before.corners.size())
      return false;
    std::vector<int> old_of_new(static_cast<size_t>(after.n_charts()), -1);
    for (int f = 0; f < surface_.n_faces(); ++f) {
      if (old_labels(f) != new_labels(f)) continue;
      int& match = old_of_new[static_cast<size_t>(after.chart_of_face(f))];
      if (match < 0) match = before.chart_of_face(f);
      if (match != before.chart_of_face(f)) return false;
    }
    std::vector<char> taken(static_cast<size_t>(before.n_charts()), 0);
    for (int c = 0; c < after.n_charts(); ++c) {
      const int old = old_of_new[static_cast<size_t>(c)];
      if (old < 0 || taken[static_cast<size_t>(old)]) return false;
      taken[static_cast<size_t>(old)] = 1;
    }
    for (int c = 0; c < after.n_charts(); ++c) {
      std::vector<int> neighbours;
      for (int d : after.chart_neighbours[static_cast<size_t>(c)]) neighbours.push_back(old_of_new[static_cast<size_t>(d)]);
      std::sort(neighbours.begin(), neighbours.end());
      if (neighbours != before.chart_neighbours[static_cast<size_t>(old_of_new[static_cast<size_t>(c)])]) return false;
    }
    return true;
  }

  /// The direction of boundary b's PolyCube edge with chart_a on its left: its axis, signed
  /// by the order of its end corners along it on the deformed surface. Nothing for loops,
  /// boundaries between opposite labels and boundaries whose ends are level.
  std::optional<Vec3> boundary_direction(const ChartBoundary& boundary) const {
    if (boundary.loop || boundary.axis < 0 || boundary.vertices.size() < 2) return std::nullopt;
    const int v0 = boundary.vertices[0], v1 = boundary.vertices[1];
    // Is chart_a on the left of v0 -> v1, i.e. does one of its faces run v0 -> v1?
    bool a_on_left = false;
    for (int f : adjacency_.vertex_faces.row(v0)) {
      if (analysis_.chart_of_face(f) != boundary.chart_a) continue;
      for (int k = 0; k < 3; ++k)
        if (surface_.F(f, k) == v0 && surface_.F(f, (k + 1) % 3) == v1) a_on_left = true;
    }
    const double rise = deformed_.V(boundary.vertices.back(), boundary.axis) - deformed_.V(v0, boundary.axis);
    if (rise == 0.0) return std::nullopt;
    Vec3 d = Vec3::Zero();
    d(boundary.axis) = (rise > 0.0) == a_on_left ? 1.0 : -1.0;
    return d;
  }

  /// Re-cut of boundary b's two charts between their labels; nothing when the pair cannot be
  /// moved (a loop, boundaries of the pair with different directions) or nothing changes.
  std::optional<Labeling> pair_move(const Labeling& labels, size_t b) const {
    const ChartBoundary& boundary = analysis_.boundaries[b];
    const int chart_a = boundary.chart_a, chart_b = boundary.chart_b;
    // Visit each pair once, at its first boundary.
    for (size_t other = 0; other < b; ++other)
      if (analysis_.boundaries[other].chart_a == chart_a && analysis_.boundaries[other].chart_b == chart_b)
        return std::nullopt;
    const auto direction = boundary_direction(boundary);
    if (!direction) return std::nullopt;
    for (size_t other = b + 1; other < analysis_.boundaries.size(); ++other) {
      const ChartBoundary& twin = analysis_.boundaries[other];
      if (twin.chart_a != chart_a || twin.chart_b != chart_b) continue;
      const auto twin_direction = boundary_direction(twin);
      if (!twin_direction || *twin_direction != *direction) return std::nullopt;
    }
    const int label_a = analysis_.chart_label[static_cast<size_t>(chart_a)];
    const int label_b = analysis_.chart_label[static_cast<size_t>(chart_b)];
    BoundaryDirections directions;
    directions.set(label_a, label_b, *direction);
    std::vector<int> faces = analysis_.chart_faces[static_cast<size_t>(chart_a)];
    const auto& faces_b = analysis_.chart_faces[static_cast<size_t>(chart_b)];
    faces.insert(faces.end(), faces_b.begin(), faces_b.end());
    const MoveRegion region = free_region(faces, {chart_a, chart_b});
    if (region.faces.empty()) return std::nullopt;
    // x = 0: label_a, x = 1: label_b.
    BinaryProblem problem(static_cast<int>(region.faces.size()));
    for (size_t i = 0; i < region.faces.size(); ++i) {
      const int p = region.faces[i];
      double cost_a = energy_.unary(p, label_a), cost_b = energy_.unary(p, label_b);
      for (int k = 0; k < 3; ++k) {
        const int q = adjacency_.face_faces(p, k);
        if (q < 0) continue;
        const int node_q = region.node_of[static_cast<size_t>(q)];
        if (node_q < 0) {
          cost_a += energy_.pair(p, k, label_a, labels(q), directions);
          cost_b += energy_.pair(p, k, label_b, labels(q), directions);
        } else if (p < q) {
          problem.add_pair(static_cast<int>(i), node_q, 0.0, energy_.pair(p, k, label_a, label_b, directions),
                           energy_.pair(p, k, label_b, label_a, directions), 0.0);
        }
      }
      problem.add_unary(static_cast<int>(i), cost_a, cost_b);
    }
    const std::vector<char> x = problem.solve();
    Labeling candidate = labels;
    for (size_t i = 0; i < region.faces.size(); ++i) candidate(region.faces[i]) = x[i] ? label_b : label_a;
    if (!(energy_.region_energy(candidate, region.faces, region.is_free, directions) <
          energy_.region_energy(labels, region.faces, region.is_free, directions) - 1e-12))
      return std::nullopt;
    return candidate;
  }

  /// Re-cut of the faces of a corner's three charts near it among their three labels, by
  /// alpha-expansion; nothing when the corner is not a regular one or nothing changes.
  std::optional<Labeling> corner_move(const Labeling& labels, int corner) const {
    const auto charts = analysis_.vertex_charts.row(corner);
    if (charts.size() != 3 || analysis_.boundary_valence[static_cast<size_t>(corner)] != 3) return std::nullopt;
    BoundaryDirections directions;
    double shortest = std::numeric_limits<double>::infinity();
    int n_directions = 0;
    for (const ChartBoundary& boundary : analysis_.boundaries) {
      if (boundary.loop || (boundary.vertices.front() != corner && boundary.vertices.back() != corner)) continue;
      const auto direction = boundary_direction(boundary);
      if (!direction) return std::nullopt;
      directions.set(analysis_.chart_label[static_cast<size_t>(boundary.chart_a)],
                     analysis_.chart_label[static_cast<size_t>(boundary.chart_b)], *direction);
      ++n_directions;
      double length = 0.0;
      for (size_t i = 0; i + 1 < boundary.vertices.size(); ++i)
        length += (deformed_.vertex(boundary.vertices[i + 1]) - deformed_.vertex(boundary.vertices[i])).norm();
      shortest = std::min(shortest, length);
    }
    if (n_directions != 3) return std::nullopt;  // two boundaries of one pair meet here
    const std::vector<int> near = faces_near(corner, options_.corner_radius_fraction * shortest,
                                             {charts[0], charts[1], charts[2]});
    const MoveRegion region = free_region(near, {charts[0], charts[1], charts[2]});
    if (region.faces.empty()) return std::nullopt;
    std::array<int, 3> move_labels{};
    for (size_t i = 0; i < 3; ++i) move_labels[i] = analysis_.chart_label[static_cast<size_t>(charts[i])];
    Labeling candidate = labels;
    double energy = energy_.region_energy(candidate, region.faces, region.is_free, directions);
    const double start_energy = energy;
    for (int sweep = 0; sweep < 4; ++sweep) {
      bool improved = false;
      for (int alpha : move_labels) {
        Labeling expanded = candidate;
        expand(expanded, region, alpha, directions);
        const double expanded_energy = energy_.region_energy(expanded, region.faces, region.is_free, directions);
        if (expanded_energy < energy - 1e-12) {
          candidate = std::move(expanded);
          energy = expanded_energy;
          improved = true;
        }
      }
      if (!improved) break;
    }
    logger().trace("boundary refinement: corner {} radius {:.3g}, {} faces free of {}, energy {:.4g} -> {:.4g}", corner,
                   options_.corner_radius_fraction * shortest, region.faces.size(), near.size(), start_energy, energy);
    if (!(energy < start_energy - 1e-12)) return std::nullopt;
    return candidate;
  }

  /// One expansion move towards `alpha` on the free faces of `region` (x = 1: take alpha).
  void expand(Labeling& labels, const MoveRegion& region, int alpha, const BoundaryDirections& directions) const {
    std::vector<int> node_of(region.faces.size(), -1), movable;
    for (size_t i = 0; i < region.faces.size(); ++i)
      if (labels(region.faces[i]) != alpha) node_of[i] = static_cast<int>(movable.size()), movable.push_back(region.faces[i]);
    if (movable.empty()) return;
    auto movable_node = [&](int f) {
      const int i = region.node_of[static_cast<size_t>(f)];
      return i < 0 ? -1 : node_of[static_cast<size_t>(i)];
    };
    BinaryProblem problem(static_cast<int>(movable.size()));
    for (size_t i = 0; i < movable.size(); ++i) {
      const int p = movable[i], lp = labels(p);
      double keep = energy_.unary(p, lp), take = energy_.unary(p, alpha);
      for (int k = 0; k < 3; ++k) {
        const int q = adjacency_.face_faces(p, k);
        if (q < 0) continue;
        const int node_q = movable_node(q);
        const int lq = labels(q);
        if (node_q < 0) {
          keep += energy_.pair(p, k, lp, lq, directions);
          take += energy_.pair(p, k, alpha, lq, directions);
        } else if (p < q) {
          problem.add_pair(static_cast<int>(i), node_q, energy_.pair(p, k, lp, lq, directions),
                           energy_.pair(p, k, lp, alpha, directions), energy_.pair(p, k, alpha, lq, directions), 0.0);
        }
      }
      problem.add_unary(static_cast<int>(i), keep, take);
    }
    const std::vector<char> x = problem.solve();
    for (size_t i = 0; i < movable.size(); ++i)
      if (x[i]) labels(movable[i]) = alpha;
  }

  /// The faces of `faces` that touch no chart outside `charts` (through a vertex): moving
  /// them can move only the boundaries among `charts`.
  MoveRegion free_region(const std::vector<int>& faces, const std::vector<int>& charts) const {
    MoveRegion region;
    region.is_free.assign(static_cast<size_t>(surface_.n_faces()), 0);
    region.node_of.assign(static_cast<size_t>(surface_.n_faces()), -1);
    for (int f : faces) {
      bool inside = true;
      for (int k = 0; k < 3 && inside; ++k)
        for (int c : analysis_.vertex_charts.row(surface_.F(f, k)))
          if (std::find(charts.begin(), charts.end(), c) == charts.end()) inside = false;
      if (inside) region.faces.push_back(f);
    }
    std::sort(region.faces.begin(), region.faces.end());
    for (size_t i = 0; i < region.faces.size(); ++i) {
      region.is_free[static_cast<size_t>(region.faces[i])] = 1;
      region.node_of[static_cast<size_t>(region.faces[i])] = static_cast<int>(i);
    }
    return region;
  }

  /// Faces of `charts` reached from `corner` through edge-adjacent faces whose deformed
  /// centroid lies within `radius` of it.
  std::vector<int> faces_near(int corner, double radius, const std::vector<int>& charts) const {
    return faces_within_radius(adjacency_, deformed_.V, deformed_centroids_, {corner}, radius, [&](int f) {
      return std::find(charts.begin(), charts.end(), analysis_.chart_of_face(f)) != charts.end();
    });
  }

  /// Length-weighted mean angle between the deformed boundary edges and their axis.
  double misalignment_deg(const ChartAnalysis& analysis) const {
    double weighted = 0.0, total = 0.0;
    for (const ChartBoundary& boundary : analysis.boundaries) {
      if (boundary.axis < 0) continue;
      for (size_t i = 0; i + 1 < boundary.vertices.size(); ++i) {
        const Vec3 e = deformed_.vertex(boundary.vertices[i + 1]) - deformed_.vertex(boundary.vertices[i]);
        const double length = e.norm();
        if (!(length > 0.0)) continue;
        weighted += length * std::acos(std::min(1.0, std::abs(e(boundary.axis)) / length));
        total += length;
      }
    }
    return total > 0.0 ? weighted / total * 180.0 / std::numbers::pi : 0.0;
  }

  const TriMesh& surface_;
  const TriMesh& deformed_;
  const geometry::MeshAdjacency& adjacency_;
  const BoundaryRefinementOptions& options_;
  RefinementEnergy energy_;
  Eigen::MatrixX3d deformed_centroids_;
  ChartAnalysis analysis_;
  int n_defects_ = 0;
};

}  // namespace

BoundaryRefinementResult refine_boundaries(const TriMesh& surface, const Eigen::MatrixX3d& deformed,
                                           Labeling& labels, const BoundaryRefinementOptions& options) {
  options.validate();
  if (deformed.rows() != surface.n_vertices())
    throw InvalidInputError("boundary refinement: " + std::to_string(deformed.rows()) + " deformed positions for " +
                            std::to_string(surface.n_vertices()) + " vertices");
  if (labels.size() != surface.n_faces())
    throw InvalidInputError("boundary refinement: one label per triangle needed");
  // Labels and the left/right of boundaries refer to outward normals.
  TriMesh oriented = surface;
  if (geometry::signed_volume(surface) < 0.0) oriented.F.col(1).swap(oriented.F.col(2));
  const auto adjacency = geometry::build_adjacency(oriented);
  TriMesh deformed_surface;
  deformed_surface.V = deformed;
  deformed_surface.F = oriented.F;
  BoundaryRefiner refiner(oriented, deformed_surface, adjacency, options);
  BoundaryRefinementResult result = refiner.run(labels);
  logger().debug("boundary refinement: {} pair and {} corner moves kept, {} rolled back, {} faces relabelled; "
                 "misalignment {:.2f} -> {:.2f} deg",
                 result.pair_moves_kept, result.corner_moves_kept, result.moves_rolled_back, result.faces_relabelled,
                 result.misalignment_before_deg, result.misalignment_after_deg);
  return result;
}

}  // namespace polyskel::polycut
