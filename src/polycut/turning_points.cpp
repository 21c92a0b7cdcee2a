// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/polycut/turning_points.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace polyskel::polycut {

namespace {

double gaussian(double x, double sigma) { return std::exp(-0.5 * (x / sigma) * (x / sigma)); }

/// Exact minimiser of the two-label chain energy; returns the label (0: +d, 1: -d) per edge.
std::vector<int> segment_chain(const std::vector<Vec3>& directions, int axis, bool loop,
                               const TurningPointOptions& options) {
  const size_t n = directions.size();
  std::vector<std::array<double, 2>> unary(n);
  for (size_t i = 0; i < n; ++i) {
    const double along = directions[i](axis);
    unary[i] = {1.0 - gaussian(along - 1.0, options.unary_sigma),
                1.0 - gaussian(-along - 1.0, options.unary_sigma)};
  }
  auto switch_cost = [&](size_t i, size_t j) {
    return gaussian(directions[i].dot(directions[j]) - 1.0, options.binary_sigma);
  };
  // For loops, fix the first edge's label both ways and close the cycle: two DP passes.
  std::vector<int> best_labels;
  double best = std::numeric_limits<double>::infinity();
  for (int first : loop ? std::vector<int>{0, 1} : std::vector<int>{-1}) {
    std::vector<std::array<double, 2>> cost(n);
    std::vector<std::array<int, 2>> from(n);
    for (int s = 0; s < 2; ++s)
      cost[0][static_cast<size_t>(s)] = (first >= 0 && s != first) ? 1e30 : unary[0][static_cast<size_t>(s)];
    for (size_t i = 1; i < n; ++i)
      for (int s = 0; s < 2; ++s) {
        const double stay = cost[i - 1][static_cast<size_t>(s)];
        const double change = cost[i - 1][static_cast<size_t>(1 - s)] + switch_cost(i - 1, i);
        from[i][static_cast<size_t>(s)] = stay <= change ? s : 1 - s;
        cost[i][static_cast<size_t>(s)] = std::min(stay, change) + unary[i][static_cast<size_t>(s)];
      }
    for (int s = 0; s < 2; ++s) {
      double total = cost[n - 1][static_cast<size_t>(s)];
      if (first >= 0 && s != first) total += switch_cost(n - 1, 0);
      if (total < best) {
        best = total;
        best_labels.assign(n, 0);
        int label = s;
        for (size_t i = n; i-- > 0;) {
          best_labels[i] = label;
          if (i > 0) label = from[i][static_cast<size_t>(label)];
        }
      }
    }
  }
  return best_labels;
}

/// The checker's persistence simplification of sign runs. Returns the number of reversals
/// and appends to `joints` the index (into `signs`) where each surviving run starts.
int persistent_reversals(const std::vector<int>& signs, const std::vector<double>& weights,
                         double threshold, bool loop, std::vector<size_t>& joints) {
  struct Run {
    int sign;
    double weight;
    size_t start;
  };
  std::vector<Run> runs;
  for (size_t i = 0; i < signs.size(); ++i) {
    if (!runs.empty() && runs.back().sign == signs[i])
      runs.back().weight += weights[i];
    else
      runs.push_back({signs[i], weights[i], i});
  }
  if (loop && runs.size() > 1 && runs.front().sign == runs.back().sign) {
    runs.front().weight += runs.back().weight;
    runs.front().start = runs.back().start;
    runs.pop_back();
  }
  while (true) {
    const size_t n = runs.size();
    if (n <= (loop ? 2u : 1u)) break;
    size_t j = 0;
    for (size_t k = 1; k < n; ++k)
      if (runs[k].weight < runs[j].weight) j = k;
    if (runs[j].weight >= threshold) break;
    if (loop) {
      const size_t l = (j + n - 1) % n, r = (j + 1) % n;
      runs[l].weight = runs[l].weight + runs[r].weight - runs[j].weight;
      std::vector<Run> kept;
      for (size_t k = 0; k < n; ++k)
        if (k != j && k != r) kept.push_back(runs[k]);
      runs = std::move(kept);
    } else if (j == 0 || j == n - 1) {
      if (j == 0) runs[1].start = runs[0].start;
      runs.erase(runs.begin() + static_cast<long>(j));
    } else {
      runs[j - 1].weight = runs[j - 1].weight + runs[j + 1].weight - runs[j].weight;
      runs.erase(runs.begin() + static_cast<long>(j), runs.begin() + static_cast<long>(j) + 2);
    }
  }
  const int n = static_cast<int>(runs.size());
  const int reversals = loop ? (n > 1 ? n : 0) : std::max(n - 1, 0);
  if (reversals > 0)
    for (size_t k = loop ? 0 : 1; k < runs.size(); ++k) joints.push_back(runs[k].start);
  return reversals;
}

}  // namespace

BoundaryMonotonicity analyze_boundary_monotonicity(const TriMesh& mesh, const ChartBoundary& boundary,
                                                   const TurningPointOptions& options) {
  BoundaryMonotonicity result;
  if (boundary.axis < 0 || boundary.edges.empty()) return result;
  const int d = boundary.axis;
  std::vector<Vec3> directions;
  std::vector<int> signs, sign_vertex;  // sign of each non-flat edge and its start vertex
  std::vector<double> extents;
  double length = 0.0;
  for (size_t i = 0; i + 1 < boundary.vertices.size(); ++i) {
    const Vec3 step = mesh.vertex(boundary.vertices[i + 1]) - mesh.vertex(boundary.vertices[i]);
    const double l = step.norm();
    length += l;
    directions.push_back(l > 0 ? Vec3(step / l) : Vec3::Zero());
    if (l > 0 && std::abs(step(d)) > 1e-6 * l) {
      signs.push_back(step(d) > 0 ? 1 : -1);
      extents.push_back(std::abs(step(d)));
      sign_vertex.push_back(boundary.vertices[i]);
    }
  }
  for (size_t j = 1; j < signs.size(); ++j)
    if (signs[j] != signs[j - 1]) ++result.n_turning_points_strict;
  if (boundary.loop && signs.size() > 1 && signs.back() != signs.front()) ++result.n_turning_points_strict;

  if (options.use_persistence_rule && !signs.empty()) {
    std::vector<size_t> joints;
    result.n_turning_points_persistence =
        persistent_reversals(signs, extents, options.coarse_fraction * length, boundary.loop, joints);
    for (size_t j : joints) result.turning_vertices.push_back(sign_vertex[j]);
  }
  if (options.use_graph_cut_rule) {
    const auto segments = segment_chain(directions, d, boundary.loop, options);
    for (size_t i = 1; i < segments.size(); ++i)
      if (segments[i] != segments[i - 1]) {
        ++result.n_turning_points_graph_cut;
        result.turning_vertices.push_back(boundary.vertices[i]);
      }
    if (boundary.loop && segments.size() > 1 && segments.back() != segments.front()) {
      ++result.n_turning_points_graph_cut;
      result.turning_vertices.push_back(boundary.vertices.front());
    }
  }
  std::sort(result.turning_vertices.begin(), result.turning_vertices.end());
  result.turning_vertices.erase(std::unique(result.turning_vertices.begin(), result.turning_vertices.end()),
                                result.turning_vertices.end());
  result.n_turning_points = std::max(options.use_graph_cut_rule ? result.n_turning_points_graph_cut : 0,
                                     options.use_persistence_rule ? result.n_turning_points_persistence : 0);
  return result;
}

std::vector<BoundaryMonotonicity> analyze_monotonicity(const TriMesh& mesh,
                                                       const ChartAnalysis& analysis,
                                                       const TurningPointOptions& options) {
  std::vector<BoundaryMonotonicity> result;
  result.reserve(analysis.boundaries.size());
  for (const auto& boundary : analysis.boundaries)
    result.push_back(analyze_boundary_monotonicity(mesh, boundary, options));
  return result;
}

int count_turning_points(const TriMesh& mesh, const ChartAnalysis& analysis, const TurningPointOptions& options) {
  int total = 0;
  for (const auto& m : analyze_monotonicity(mesh, analysis, options)) total += m.n_turning_points;
  return total;
}

}  // namespace polyskel::polycut
