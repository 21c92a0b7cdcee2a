// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/skeleton/skeleton_graph.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "polyskel/core/error.h"

namespace polyskel::skeleton {

void validate(const SkeletonGraph& graph) {
  const int n = graph.n_nodes();
  if (graph.radius.size() != n)
    throw InvalidInputError(fmt::format("skeleton: {} nodes but {} radii", n, graph.radius.size()));
  if (!graph.nodes.allFinite()) throw InvalidInputError("skeleton: non-finite node coordinates");
  if (!graph.radius.allFinite()) throw InvalidInputError("skeleton: non-finite radius");
  for (std::size_t e = 0; e < graph.edges.size(); ++e) {
    const auto [a, b] = graph.edges[e];
    if (a < 0 || b < 0 || a >= n || b >= n)
      throw InvalidInputError(fmt::format("skeleton: edge {} ({}, {}) out of range [0, {})", e, a, b, n));
    if (a == b) throw InvalidInputError(fmt::format("skeleton: edge {} is a self-loop at node {}", e, a));
  }
}

std::vector<std::vector<int>> adjacency(const SkeletonGraph& graph) {
  std::vector<std::vector<int>> adj(static_cast<std::size_t>(graph.n_nodes()));
  for (const auto& [a, b] : graph.edges) {
    if (a == b) continue;
    adj[static_cast<std::size_t>(a)].push_back(b);
    adj[static_cast<std::size_t>(b)].push_back(a);
  }
  for (auto& row : adj) {
    std::sort(row.begin(), row.end());
    row.erase(std::unique(row.begin(), row.end()), row.end());
  }
  return adj;
}

std::vector<int> degrees(const SkeletonGraph& graph) {
  const auto adj = adjacency(graph);
  std::vector<int> deg(adj.size());
  for (std::size_t i = 0; i < adj.size(); ++i) deg[i] = static_cast<int>(adj[i].size());
  return deg;
}

std::vector<int> component_ids(const SkeletonGraph& graph, int* n_components) {
  const auto adj = adjacency(graph);
  std::vector<int> id(adj.size(), -1);
  int n = 0;
  std::vector<int> stack;
  for (std::size_t s = 0; s < adj.size(); ++s) {
    if (id[s] >= 0) continue;
    id[s] = n;
    stack.assign(1, static_cast<int>(s));
    while (!stack.empty()) {
      const int v = stack.back();
      stack.pop_back();
      for (const int w : adj[static_cast<std::size_t>(v)])
        if (id[static_cast<std::size_t>(w)] < 0) {
          id[static_cast<std::size_t>(w)] = n;
          stack.push_back(w);
        }
    }
    ++n;
  }
  if (n_components) *n_components = n;
  return id;
}

SkeletonStats compute_stats(const SkeletonGraph& graph) {
  const SkeletonGraph g = canonical(graph);
  SkeletonStats s;
  s.nodes = g.n_nodes();
  s.edges = g.n_edges();
  for (const int d : degrees(g)) {
    s.leaves += d == 1 ? 1 : 0;
    s.joints += d >= 3 ? 1 : 0;
  }
  component_ids(g, &s.components);
  s.loops = s.edges - s.nodes + s.components;
  for (const auto& [a, b] : g.edges) s.length += (g.node(a) - g.node(b)).norm();
  return s;
}

SkeletonGraph merged(const std::vector<SkeletonGraph>& graphs) {
  SkeletonGraph out;
  int n = 0;
  for (const auto& g : graphs) n += g.n_nodes();
  out.nodes.resize(n, 3);
  out.radius.resize(n);
  int offset = 0;
  for (const auto& g : graphs) {
    out.nodes.middleRows(offset, g.n_nodes()) = g.nodes;
    out.radius.segment(offset, g.n_nodes()) = g.radius;
    for (const auto& [a, b] : g.edges) out.edges.push_back({a + offset, b + offset});
    offset += g.n_nodes();
  }
  return out;
}

SkeletonGraph canonical(const SkeletonGraph& graph) {
  SkeletonGraph out;
  out.nodes = graph.nodes;
  out.radius = graph.radius;
  for (auto [a, b] : graph.edges) {
    if (a == b) continue;
    if (a > b) std::swap(a, b);
    out.edges.push_back({a, b});
  }
  std::sort(out.edges.begin(), out.edges.end());
  out.edges.erase(std::unique(out.edges.begin(), out.edges.end()), out.edges.end());
  return out;
}

void SmoothingOptions::validate() const {
  if (iterations < 0 || iterations > 100000)
    throw InvalidInputError(fmt::format("smoothing: iterations must be in [0, 100000] (got {})", iterations));
  if (!(weight > 0.0 && weight <= 1.0))
    throw InvalidInputError(fmt::format("smoothing: weight must be in (0, 1] (got {})", weight));
}

SkeletonGraph laplacian_smoothing(const SkeletonGraph& graph, const SmoothingOptions& options) {
  options.validate();
  SkeletonGraph out = graph;
  const auto adj = adjacency(graph);
  Eigen::MatrixX3d next = out.nodes;
  for (int it = 0; it < options.iterations; ++it) {
    for (std::size_t i = 0; i < adj.size(); ++i) {
      if (adj[i].size() != 2) continue;  // leaves and joints stay (§5.1.4)
      const Eigen::RowVector3d mean = 0.5 * (out.nodes.row(adj[i][0]) + out.nodes.row(adj[i][1]));
      next.row(static_cast<Eigen::Index>(i)) =
          (1.0 - options.weight) * out.nodes.row(static_cast<Eigen::Index>(i)) + options.weight * mean;
    }
    out.nodes = next;
  }
  return out;
}

}  // namespace polyskel::skeleton
