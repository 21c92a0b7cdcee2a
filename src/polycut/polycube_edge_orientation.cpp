// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/polycut/polycube_edge_orientation.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <map>
#include <set>
#include <unordered_map>
#include <utility>

#include "polycut/detail/polycube_charts.h"
#include "polyskel/core/log.h"

namespace polyskel::polycut {

namespace {

/// One PolyCube edge on a face's boundary walk: `direction` +1 when the walk (face on the left)
/// goes from the edge's first corner to its last.
struct FaceStep {
  int edge = 0;
  int direction = 1;
};

/// The boundary walks of every chart as sequences of PolyCube edges.
struct FaceCycles {
  std::vector<std::vector<std::vector<FaceStep>>> loops;  ///< per chart, per boundary loop
  std::vector<int> expected_turning;                      ///< 4 x Euler characteristic
  std::vector<char> checkable;                            ///< no loop without a corner
  std::vector<int> chart_label;
};

long long half_edge_key(int a, int b, long long n) { return a * n + b; }

/// Follows the boundary half-edges of one chart (chart on the left) into closed loops.
std::vector<std::vector<std::pair<int, int>>> boundary_loops(std::vector<std::pair<int, int>> half_edges) {
  std::sort(half_edges.begin(), half_edges.end());
  std::multimap<int, int> next;
  for (const auto& [a, b] : half_edges) next.emplace(a, b);
  std::vector<std::vector<std::pair<int, int>>> loops;
  while (!next.empty()) {
    std::vector<std::pair<int, int>> loop;
    const int start = next.begin()->first;
    int current = start;
    while (true) {
      const auto it = next.find(current);
      if (it == next.end()) break;  // an open walk (non-manifold chart boundary): stops here
      loop.emplace_back(current, it->second);
      current = it->second;
      next.erase(it);
      if (current == start) break;
    }
    loops.push_back(std::move(loop));
  }
  return loops;
}

FaceCycles face_cycles(const TriMesh& surface, const detail::PolycubeCharts& charts,
                       const std::vector<PolycubeEdge>& edges) {
  const long long n = surface.n_vertices();
  std::unordered_map<long long, int> face_of_half_edge;
  for (int f = 0; f < surface.n_faces(); ++f)
    for (int k = 0; k < 3; ++k) face_of_half_edge[half_edge_key(surface.F(f, k), surface.F(f, (k + 1) % 3), n)] = f;
  std::unordered_map<long long, FaceStep> step_of_half_edge;
  for (int e = 0; e < static_cast<int>(edges.size()); ++e) {
    const std::vector<int>& path = edges[static_cast<size_t>(e)].vertices;
    for (size_t k = 0; k + 1 < path.size(); ++k) {
      step_of_half_edge[half_edge_key(path[k], path[k + 1], n)] = {e, 1};
      step_of_half_edge[half_edge_key(path[k + 1], path[k], n)] = {e, -1};
    }
  }
  const int n_charts = charts.n_charts();
  std::vector<std::vector<std::pair<int, int>>> chart_half_edges(static_cast<size_t>(n_charts));
  std::vector<std::set<int>> chart_vertices(static_cast<size_t>(n_charts));
  std::vector<std::set<std::pair<int, int>>> chart_edges(static_cast<size_t>(n_charts));
  std::vector<int> chart_faces(static_cast<size_t>(n_charts), 0);
  for (int f = 0; f < surface.n_faces(); ++f) {
    const auto c = static_cast<size_t>(charts.chart_of_face(f));
    ++chart_faces[c];
    for (int k = 0; k < 3; ++k) {
      const int a = surface.F(f, k), b = surface.F(f, (k + 1) % 3);
      chart_vertices[c].insert(a);
      chart_edges[c].insert(std::minmax(a, b));
      const auto across = face_of_half_edge.find(half_edge_key(b, a, n));
      if (across != face_of_half_edge.end() && charts.chart_of_face(across->second) != static_cast<int>(c))
        chart_half_edges[c].emplace_back(a, b);
    }
  }
  FaceCycles cycles;
  cycles.loops.resize(static_cast<size_t>(n_charts));
  cycles.expected_turning.resize(static_cast<size_t>(n_charts));
  cycles.checkable.assign(static_cast<size_t>(n_charts), 1);
  cycles.chart_label = charts.chart_label;
  for (size_t c = 0; c < static_cast<size_t>(n_charts); ++c) {
    const int euler = static_cast<int>(chart_vertices[c].size()) - static_cast<int>(chart_edges[c].size()) + chart_faces[c];
    cycles.expected_turning[c] = 4 * euler;
    for (const auto& loop : boundary_loops(chart_half_edges[c])) {
      std::vector<FaceStep> steps;
      for (const auto& [a, b] : loop) {
        const auto it = step_of_half_edge.find(half_edge_key(a, b, n));
        if (it == step_of_half_edge.end()) {  // a loop without corners: no PolyCube edge to orient
          cycles.checkable[c] = 0;
          steps.clear();
          break;
        }
        if (steps.empty() || steps.back().edge != it->second.edge) steps.push_back(it->second);
      }
      // The walk may have started inside an edge: merge its two ends.
      if (steps.size() > 1 && steps.front().edge == steps.back().edge) steps.pop_back();
      // A zero-length edge has no direction to orient: its faces cannot be embedded whatever the
      // signs, and counting them would make the repair compensate elsewhere.
      for (const FaceStep& step : steps) {
        const PolycubeEdge& e = edges[static_cast<size_t>(step.edge)];
        if (e.first_plane < 0 || e.first_plane == e.last_plane) cycles.checkable[c] = 0;
      }
      if (!steps.empty()) cycles.loops[c].push_back(std::move(steps));
    }
  }
  return cycles;
}

/// The turn of a face's boundary walk at the corner before step `i` of `loop`, under the edge signs.
struct Turn {
  int quarter = 0;         ///< +1 left, -1 right (a reflex face angle), 0 straight on
  bool reversal = false;   ///< the walk doubles back: never embedded
  int corner = -1;         ///< the surface vertex of the corner
};

Turn turn_at(const std::vector<FaceStep>& loop, size_t i, const std::array<int, 2>& uv,
             const std::vector<PolycubeEdge>& edges, const std::vector<int>& sign) {
  auto direction = [&](const FaceStep& s) {  // 2D direction of the step in the face's (u, v)
    const PolycubeEdge& e = edges[static_cast<size_t>(s.edge)];
    const int d = s.direction * sign[static_cast<size_t>(s.edge)];
    return std::array<int, 2>{e.axis == uv[0] ? d : 0, e.axis == uv[1] ? d : 0};
  };
  const FaceStep& previous = loop[(i + loop.size() - 1) % loop.size()];
  const std::array<int, 2> a = direction(previous), b = direction(loop[i]);
  const PolycubeEdge& e = edges[static_cast<size_t>(previous.edge)];
  return {a[0] * b[1] - a[1] * b[0], a[0] * b[0] + a[1] * b[1] < 0,
          previous.direction > 0 ? e.vertices.back() : e.vertices.front()};
}

/// Quarter turns of chart c's face polygon, and how wrong they are (0 for an embeddable walk);
/// `on_turn` sees every turn of the walk.
template <class OnTurn>
std::pair<int, int> face_turning(const FaceCycles& cycles, size_t c, const std::vector<PolycubeEdge>& edges,
                                 const std::vector<int>& sign, const OnTurn& on_turn) {
  const std::array<int, 2> uv = detail::chart_plane_axes(cycles.chart_label[c]);
  int turning = 0, reversals = 0;
  for (const std::vector<FaceStep>& loop : cycles.loops[c])
    for (size_t i = 0; i < loop.size(); ++i) {
      const Turn t = turn_at(loop, i, uv, edges, sign);
      turning += t.quarter;
      reversals += t.reversal ? 1 : 0;
      on_turn(t);
    }
  const int wrong = cycles.checkable[c] ? std::abs(turning - cycles.expected_turning[c]) / 2 + 2 * reversals : 0;
  return {turning, wrong};
}

/// Turning numbers and corner angles of every face under the edge signs.
struct TurningState {
  std::vector<int> turning;
  int badness = 0;     ///< wrong quarter turns / 2 over all faces + extra reflex angles at corners
  int n_bad_faces = 0;
  int n_bad_corners = 0;
  std::vector<int> bad_corners;  ///< surface vertices of the corners with two reflex angles
};

TurningState evaluate_turning(const FaceCycles& cycles, const std::vector<PolycubeEdge>& edges, const std::vector<int>& sign) {
  TurningState state;
  state.turning.assign(cycles.loops.size(), 0);
  std::map<int, int> reflex_at_corner;
  for (size_t c = 0; c < cycles.loops.size(); ++c) {
    const auto [turning, wrong] = face_turning(cycles, c, edges, sign, [&](const Turn& t) {
      if (t.quarter < 0) ++reflex_at_corner[t.corner];
    });
    state.turning[c] = turning;
    state.badness += wrong;
    state.n_bad_faces += wrong > 0 ? 1 : 0;
  }
  for (const auto& [corner, n_reflex] : reflex_at_corner)
    if (n_reflex > 1) {
      state.badness += n_reflex - 1;
      ++state.n_bad_corners;
      state.bad_corners.push_back(corner);
    }
  return state;
}

/// Where a labelling search should work on the defects `state` leaves (PolycubeEdgeOrientation::
/// defect_sites): the corners of a wrong face whose turns move its turning number away from
/// the embedded value (its reflex turns when it turns too little, its convex turns when too much)
/// and where its walk doubles back, then every corner with two reflex angles. Ascending, unique.
std::vector<int> defect_sites(const FaceCycles& cycles, const std::vector<PolycubeEdge>& edges,
                              const std::vector<int>& sign, const TurningState& state) {
  std::vector<int> sites = state.bad_corners;
  for (size_t c = 0; c < cycles.loops.size(); ++c) {
    if (!cycles.checkable[c] || state.turning[c] == cycles.expected_turning[c]) continue;
    const int too_much = state.turning[c] > cycles.expected_turning[c] ? 1 : -1;
    face_turning(cycles, c, edges, sign, [&](const Turn& t) {
      if (t.reversal || t.quarter == too_much) sites.push_back(t.corner);
    });
  }
  std::sort(sites.begin(), sites.end());
  sites.erase(std::unique(sites.begin(), sites.end()), sites.end());
  return sites;
}

/// Exact repair, for when no single or double flip lowers the badness (fertility_FE_20k: a face
/// left misturned that only several flips together turn right): branch and bound over the orders of the plane pairs,
/// minimising the summed cost under the constraints that every face turns as an embedded face
/// and no corner has two reflex angles. Depth first, pairs in an order that completes
/// constraints early, bounded by a node budget (the problem is a constraint satisfaction
/// problem, exponential in the worst case; fertility_FE_20k is solved in 16K nodes, and
/// fertility_libigl's labelling proven unrealisable in 663).
class ExactOrientation {
 public:
  ExactOrientation(const FaceCycles& cycles, const std::vector<PolycubeEdge>& edges, const std::vector<int>& pair_of_edge,
                   size_t n_pairs, std::function<double(size_t, int)> cost)
      : cycles_(cycles), edges_(edges), pair_of_edge_(pair_of_edge), cost_(std::move(cost)), edges_of_pair_(n_pairs) {
    for (size_t e = 0; e < edges.size(); ++e)
      if (pair_of_edge[e] >= 0) edges_of_pair_[static_cast<size_t>(pair_of_edge[e])].push_back(e);
    collect_constraints();
    order_variables();
  }

  /// The cheapest orders satisfying every constraint, starting from `preferred`; nullopt when
  /// none was found within `node_budget` nodes.
  [[nodiscard]] bool ran_out_of_budget() const { return nodes_left_ < 0; }

  std::optional<std::vector<int>> solve(const std::vector<int>& preferred, long node_budget) {
    order_ = preferred;
    sign_.assign(edges_.size(), 0);
    for (size_t i = 0; i < order_.size(); ++i) set_order(i, order_[i]);
    nodes_left_ = node_budget;
    best_cost_ = std::numeric_limits<double>::infinity();
    best_.reset();
    search(0, 0.0);
    logger().debug("edge orientation: exact repair over {} pairs and {} constraints: {} after {} nodes", variables_.size(),
                   constraints_.size(), best_ ? "solved" : (nodes_left_ < 0 ? "budget exhausted" : "infeasible"),
                   node_budget - std::max(nodes_left_, 0L));
    return best_;
  }

 private:
  struct Constraint {
    int chart = -1;                          ///< a face's turning, or
    std::vector<std::array<size_t, 3>> turns;  ///< a corner's turns (chart, loop, step)
    std::vector<int> pairs;
  };

  void collect_constraints() {
    std::map<int, Constraint> corners;
    const std::vector<int> any_sign(edges_.size(), 1);  // a turn's corner does not depend on the signs
    for (size_t c = 0; c < cycles_.loops.size(); ++c) {
      Constraint face;
      face.chart = static_cast<int>(c);
      const std::array<int, 2> uv = detail::chart_plane_axes(cycles_.chart_label[c]);
      for (size_t l = 0; l < cycles_.loops[c].size(); ++l) {
        const std::vector<FaceStep>& loop = cycles_.loops[c][l];
        for (size_t i = 0; i < loop.size(); ++i) {
          const int pair = pair_of_edge_[static_cast<size_t>(loop[i].edge)];
          if (pair >= 0) face.pairs.push_back(pair);
          const int corner = turn_at(loop, i, uv, edges_, any_sign).corner;
          Constraint& at = corners[corner];
          at.turns.push_back({c, l, i});
          for (const FaceStep& s : {loop[(i + loop.size() - 1) % loop.size()], loop[i]})
            if (pair_of_edge_[static_cast<size_t>(s.edge)] >= 0) at.pairs.push_back(pair_of_edge_[static_cast<size_t>(s.edge)]);
        }
      }
      if (cycles_.checkable[c]) constraints_.push_back(std::move(face));
    }
    for (auto& [corner, constraint] : corners)
      if (constraint.turns.size() > 1) constraints_.push_back(std::move(constraint));
    for (Constraint& constraint : constraints_) {
      std::sort(constraint.pairs.begin(), constraint.pairs.end());
      constraint.pairs.erase(std::unique(constraint.pairs.begin(), constraint.pairs.end()), constraint.pairs.end());
    }
  }

  /// Variables in the order that completes the most constrained constraint next; each
  /// constraint is checked at the depth where its last pair is set.
  void order_variables() {
    std::vector<int> position(edges_of_pair_.size(), -1);
    std::vector<char> done(constraints_.size(), 0);
    while (true) {
      int pick = -1;
      size_t fewest = std::numeric_limits<size_t>::max();
      for (size_t k = 0; k < constraints_.size(); ++k) {
        if (done[k]) continue;
        size_t open = 0;
        for (int p : constraints_[k].pairs) open += position[static_cast<size_t>(p)] < 0 ? 1 : 0;
        if (open < fewest) fewest = open, pick = static_cast<int>(k);
      }
      if (pick < 0) break;
      done[static_cast<size_t>(pick)] = 1;
      for (int p : constraints_[static_cast<size_t>(pick)].pairs)
        if (position[static_cast<size_t>(p)] < 0) {
          position[static_cast<size_t>(p)] = static_cast<int>(variables_.size());
          variables_.push_back(static_cast<size_t>(p));
        }
    }
    checks_at_depth_.assign(variables_.size() + 1, {});
    for (size_t k = 0; k < constraints_.size(); ++k) {
      int last = -1;
      for (int p : constraints_[k].pairs) last = std::max(last, position[static_cast<size_t>(p)]);
      checks_at_depth_[static_cast<size_t>(last + 1)].push_back(k);
    }
  }

  void set_order(size_t pair, int o) {
    order_[pair] = o;
    for (size_t e : edges_of_pair_[pair]) sign_[e] = o * (edges_[e].first_plane < edges_[e].last_plane ? 1 : -1);
  }

  [[nodiscard]] bool satisfied(const Constraint& constraint) const {
    if (constraint.chart >= 0)
      return face_turning(cycles_, static_cast<size_t>(constraint.chart), edges_, sign_, [](const Turn&) {}).second == 0;
    int reflex = 0;
    for (const auto& [c, l, i] : constraint.turns) {
      const std::array<int, 2> uv = detail::chart_plane_axes(cycles_.chart_label[c]);
      reflex += turn_at(cycles_.loops[c][l], i, uv, edges_, sign_).quarter < 0 ? 1 : 0;
    }
    return reflex <= 1;
  }

  void search(size_t depth, double cost) {
    if (cost >= best_cost_ || nodes_left_-- <= 0) return;
    for (size_t k : checks_at_depth_[depth])
      if (!satisfied(constraints_[k])) return;
    if (depth == variables_.size()) {
      best_cost_ = cost;
      best_ = order_;
      return;
    }
    const size_t pair = variables_[depth];
    const int first = order_[pair];
    for (const int o : {first, -first}) {
      set_order(pair, o);
      search(depth + 1, cost + cost_(pair, o));
    }
    set_order(pair, first);
  }

  const FaceCycles& cycles_;
  const std::vector<PolycubeEdge>& edges_;
  const std::vector<int>& pair_of_edge_;
  std::function<double(size_t, int)> cost_;
  std::vector<std::vector<size_t>> edges_of_pair_;
  std::vector<Constraint> constraints_;
  std::vector<size_t> variables_;
  std::vector<std::vector<size_t>> checks_at_depth_;
  std::vector<int> order_, sign_;
  long nodes_left_ = 0;
  double best_cost_ = 0.0;
  std::optional<std::vector<int>> best_;
};

/// PolycubeEdgeOrientation::mirrored_face_triangles.
std::vector<int> mirrored_face_triangles(const TriMesh& surface, const detail::PolycubeCharts& charts,
                                         const FaceCycles& cycles, const TurningState& state) {
  std::vector<char> mirrored(cycles.loops.size(), 0);
  for (size_t c = 0; c < cycles.loops.size(); ++c)
    mirrored[c] = cycles.checkable[c] && cycles.expected_turning[c] != 0 && state.turning[c] == -cycles.expected_turning[c];
  std::vector<int> triangles;
  for (int f = 0; f < surface.n_faces(); ++f) {
    const auto c = static_cast<size_t>(charts.chart_of_face(f));
    if (!mirrored[c]) continue;
    mirrored[c] = 0;  // one triangle per chart
    triangles.push_back(f);
  }
  return triangles;
}

double edge_length(const TriMesh& surface, const PolycubeEdge& e) {
  double length = 0.0;
  for (size_t k = 0; k + 1 < e.vertices.size(); ++k)
    length += (surface.vertex(e.vertices[k + 1]) - surface.vertex(e.vertices[k])).norm();
  return length;
}

/// The debug log of every face the orientation leaves wrong, with its walk (built only when
/// debug output is on: the labelling search orients many unrealisable labellings).
void log_wrong_faces(const FaceCycles& cycles, const std::vector<PolycubeEdge>& edges,
                     const PolycubeEdgeOrientation& result) {
  if (!logger().should_log(spdlog::level::debug)) return;
  for (const int chart : result.bad_faces) {
    const auto c = static_cast<size_t>(chart);
    std::string walk;
    for (const auto& loop : cycles.loops[c]) {
      walk += " [";
      for (const FaceStep& step : loop) {
        const PolycubeEdge& e = edges[static_cast<size_t>(step.edge)];
        walk += fmt::format(" {}{} (planes {}, {}; charts {}, {})", "XYZ"[e.axis],
                            step.direction * result.sign[static_cast<size_t>(step.edge)] > 0 ? '+' : '-',
                            e.first_plane, e.last_plane, e.charts[0], e.charts[1]);
      }
      walk += " ]";
    }
    logger().debug("edge orientation: face of chart {} (label {}) turns {} instead of {}, {} loop(s):{}", c,
                   cycles.chart_label[c], result.face_turning[c], cycles.expected_turning[c], cycles.loops[c].size(), walk);
  }
}

std::vector<PolycubeEdge> edges_of_charts(const TriMesh& surface, const detail::PolycubeCharts& charts) {
  std::vector<PolycubeEdge> edges;
  for (detail::PolycubeChain& chain : detail::polycube_chains(surface.F, surface.n_vertices(), charts)) {
    PolycubeEdge e;
    e.charts = chain.charts;
    e.axis = 3 - label_axis(charts.chart_label[static_cast<size_t>(chain.charts[0])]) -
             label_axis(charts.chart_label[static_cast<size_t>(chain.charts[1])]);
    e.first_plane = charts.vertex_plane(chain.vertices.front(), e.axis);
    e.last_plane = charts.vertex_plane(chain.vertices.back(), e.axis);
    e.vertices = std::move(chain.vertices);
    edges.push_back(std::move(e));
  }
  return edges;
}

/// orient_polycube_edges on charts already analysed.
PolycubeEdgeOrientation orient_on_charts(const TriMesh& surface, const detail::PolycubeCharts& charts,
                                         const std::vector<PolycubeEdge>& edges, const std::vector<int>& preferred_sign,
                                         const Eigen::VectorXd& plane_coordinates, long exact_node_budget) {
  const FaceCycles cycles = face_cycles(surface, charts, edges);
  // One unknown per unordered pair of end planes: order[pair] = +1 when the higher-numbered plane
  // is above the lower one. Edges between the same two planes share it.
  std::map<std::pair<int, int>, int> pair_index;
  std::vector<std::pair<int, int>> pairs;
  std::vector<int> pair_of_edge(edges.size(), -1);
  std::vector<double> vote;
  for (size_t e = 0; e < edges.size(); ++e) {
    const int p = edges[e].first_plane, q = edges[e].last_plane;
    if (p < 0 || q < 0 || p == q) continue;
    const auto [it, added] = pair_index.emplace(std::minmax(p, q), static_cast<int>(pairs.size()));
    if (added) {
      pairs.push_back(std::minmax(p, q));
      vote.push_back(0.0);
    }
    pair_of_edge[e] = it->second;
    vote[static_cast<size_t>(it->second)] += (p < q ? 1.0 : -1.0) * preferred_sign[e] * edge_length(surface, edges[e]);
  }
  std::vector<int> order(pairs.size(), 1);
  std::vector<double> separation(pairs.size(), 0.0);
  for (size_t i = 0; i < pairs.size(); ++i) {
    separation[i] = plane_coordinates(pairs[i].second) - plane_coordinates(pairs[i].first);
    order[i] = vote[i] != 0.0 ? (vote[i] > 0.0 ? 1 : -1) : (separation[i] < 0.0 ? -1 : 1);
  }
  auto edge_signs = [&](const std::vector<int>& o) {
    std::vector<int> sign(edges.size(), 0);
    for (size_t e = 0; e < edges.size(); ++e)
      if (pair_of_edge[e] >= 0)
        sign[e] = o[static_cast<size_t>(pair_of_edge[e])] * (edges[e].first_plane < edges[e].last_plane ? 1 : -1);
    return sign;
  };
  // Cost of a pair's order: how far its planes must move, and how much preference it overrules.
  auto cost = [&](size_t i, int o) {
    double c = 0.0;
    if (o * separation[i] < 0.0) c += std::abs(separation[i]);
    if (o * vote[i] < 0.0) c += std::abs(vote[i]);
    return c;
  };
  PolycubeEdgeOrientation result;
  TurningState state = evaluate_turning(cycles, edges, edge_signs(order));
  result.n_bad_faces_before = state.n_bad_faces;
  result.n_bad_corners_before = state.n_bad_corners;
  const std::vector<int> initial = order;
  for (size_t iteration = 0; state.badness > 0 && iteration < 4 * pairs.size(); ++iteration) {
    // Candidates: the pairs of the edges bounding a wrong face or meeting at a wrong corner.
    std::set<int> candidates;
    for (size_t e = 0; e < edges.size(); ++e) {
      if (pair_of_edge[e] < 0) continue;
      for (int c : edges[e].charts) {
        const auto cu = static_cast<size_t>(c);
        if (cycles.checkable[cu] && state.turning[cu] != cycles.expected_turning[cu]) candidates.insert(pair_of_edge[e]);
      }
    }
    if (state.n_bad_corners > 0)  // corner defects: any pair may be involved, try them all
      for (size_t i = 0; i < pairs.size(); ++i) candidates.insert(static_cast<int>(i));
    const std::vector<int> list(candidates.begin(), candidates.end());
    std::vector<int> best_flip;
    int best_badness = state.badness;
    double best_cost = 0.0;
    auto try_flip = [&](const std::vector<int>& flip) {
      std::vector<int> trial = order;
      double c = 0.0;
      for (int i : flip) {
        trial[static_cast<size_t>(i)] = -trial[static_cast<size_t>(i)];
        c += cost(static_cast<size_t>(i), trial[static_cast<size_t>(i)]);
      }
      const int badness = evaluate_turning(cycles, edges, edge_signs(trial)).badness;
      if (badness < best_badness || (badness == best_badness && !best_flip.empty() && c < best_cost)) {
        best_badness = badness;
        best_cost = c;
        best_flip = flip;
      }
    };
    for (int i : list) try_flip({i});
    if (best_flip.empty() && list.size() <= 64)
      for (size_t a = 0; a < list.size(); ++a)
        for (size_t b = a + 1; b < list.size(); ++b) try_flip({list[a], list[b]});
    if (best_flip.empty()) break;  // no single or double flip helps: leave the rest
    for (int i : best_flip) order[static_cast<size_t>(i)] = -order[static_cast<size_t>(i)];
    state = evaluate_turning(cycles, edges, edge_signs(order));
  }
  if (state.badness > 0) {
    ExactOrientation exact(cycles, edges, pair_of_edge, pairs.size(), cost);
    if (const std::optional<std::vector<int>> solved = exact.solve(initial, exact_node_budget)) {
      order = *solved;
      state = evaluate_turning(cycles, edges, edge_signs(order));
    } else {
      result.proven_unrealisable = !exact.ran_out_of_budget();
      result.exact_search_out_of_budget = exact.ran_out_of_budget();
    }
  }
  for (size_t i = 0; i < order.size(); ++i) result.n_pairs_flipped += order[i] != initial[i] ? 1 : 0;
  result.sign = edge_signs(order);
  result.face_turning = state.turning;
  result.face_expected_turning = cycles.expected_turning;
  for (size_t c = 0; c < cycles.checkable.size(); ++c)
    if (!cycles.checkable[c]) result.face_expected_turning[c] = state.turning[c];
  result.n_bad_faces = state.n_bad_faces;
  result.n_bad_corners = state.n_bad_corners;
  for (size_t c = 0; c < cycles.checkable.size(); ++c)
    if (cycles.checkable[c] && state.turning[c] != cycles.expected_turning[c]) result.bad_faces.push_back(static_cast<int>(c));
  result.defect_sites = defect_sites(cycles, edges, result.sign, state);
  result.mirrored_face_triangles = mirrored_face_triangles(surface, charts, cycles, state);
  log_wrong_faces(cycles, edges, result);
  return result;
}

}  // namespace

std::vector<PolycubeEdge> polycube_edges(const TriMesh& surface, const Labeling& labeling) {
  return edges_of_charts(surface, detail::analyse_polycube_charts(surface.F, surface.n_vertices(), labeling));
}

PolycubeEdgeOrientation orient_polycube_edges(const TriMesh& surface, const Labeling& labeling,
                                              const std::vector<PolycubeEdge>& edges,
                                              const std::vector<int>& preferred_sign,
                                              const Eigen::VectorXd& plane_coordinates, long exact_node_budget) {
  const detail::PolycubeCharts charts = detail::analyse_polycube_charts(surface.F, surface.n_vertices(), labeling);
  return orient_on_charts(surface, charts, edges, preferred_sign, plane_coordinates, exact_node_budget);
}

PolycubeRealisability polycube_realisability(const TriMesh& surface, const Labeling& labeling, long exact_node_budget) {
  const detail::PolycubeCharts charts = detail::analyse_polycube_charts(surface.F, surface.n_vertices(), labeling);
  const std::vector<PolycubeEdge> edges = edges_of_charts(surface, charts);
  int n_planes = 0;
  for (const PolycubeEdge& e : edges) n_planes = std::max({n_planes, e.first_plane + 1, e.last_plane + 1});
  const PolycubeEdgeOrientation o = orient_on_charts(surface, charts, edges, std::vector<int>(edges.size(), 0),
                                                     Eigen::VectorXd::Zero(n_planes), exact_node_budget);
  PolycubeRealisability r;
  r.realisable = o.n_bad_faces == 0 && o.n_bad_corners == 0;
  r.unknown = o.exact_search_out_of_budget;
  r.n_bad_faces = o.n_bad_faces;
  r.n_bad_corners = o.n_bad_corners;
  r.defect_sites = o.defect_sites;
  r.mirrored_face_triangles = o.mirrored_face_triangles;
  return r;
}

std::vector<std::array<int, 2>> polycube_face_turnings(const TriMesh& surface, const Labeling& labeling,
                                                       const Eigen::MatrixX3d& V) {
  const detail::PolycubeCharts charts = detail::analyse_polycube_charts(surface.F, surface.n_vertices(), labeling);
  const std::vector<PolycubeEdge> edges = edges_of_charts(surface, charts);
  const FaceCycles cycles = face_cycles(surface, charts, edges);
  std::vector<int> sign(edges.size(), 0);
  for (size_t e = 0; e < edges.size(); ++e) {
    const double d = V(edges[e].vertices.back(), edges[e].axis) - V(edges[e].vertices.front(), edges[e].axis);
    sign[e] = d > 0.0 ? 1 : (d < 0.0 ? -1 : 0);
  }
  const TurningState state = evaluate_turning(cycles, edges, sign);
  std::vector<std::array<int, 2>> turnings(cycles.loops.size());
  for (size_t c = 0; c < turnings.size(); ++c)
    turnings[c] = {state.turning[c], cycles.checkable[c] ? cycles.expected_turning[c] : state.turning[c]};
  return turnings;
}

}  // namespace polyskel::polycut
