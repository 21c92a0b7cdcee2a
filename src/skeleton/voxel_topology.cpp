// SPDX-License-Identifier: GPL-3.0-or-later
// ORG spanning tree (thesis §5.1.3) and topology recovery (§5.1.4) of the naive method.

#include "detail/voxel_topology.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <functional>
#include <limits>
#include <queue>
#include <tuple>

#include <tbb/parallel_for.h>

#include "polyskel/core/error.h"

namespace polyskel::skeleton::detail {

namespace {

/// The tree / skeleton under construction. Removed nodes forward to the node that absorbed
/// them, so a voxel can always be mapped to the skeleton node that represents it.
class WorkGraph {
 public:
  std::vector<Vec3> pos;
  std::vector<double> radius;
  std::vector<std::uint32_t> votes;
  std::vector<std::uint16_t> views;
  std::vector<std::vector<int>> adj;
  std::vector<std::uint8_t> alive;
  std::vector<int> forward;  // -1: alive or absorbed by nothing
  double tolerance = 0.0;    // positions live on a voxel grid: zones meet within one voxel

  explicit WorkGraph(std::size_t n)
      : pos(n), radius(n), votes(n), views(n), adj(n), alive(n, 1), forward(n, -1) {}

  [[nodiscard]] int size() const { return static_cast<int>(pos.size()); }
  [[nodiscard]] int degree(int v) const { return static_cast<int>(adj[static_cast<std::size_t>(v)].size()); }
  [[nodiscard]] bool adjacent(int a, int b) const {
    const auto& row = adj[static_cast<std::size_t>(a)];
    return std::find(row.begin(), row.end(), b) != row.end();
  }
  void add_edge(int a, int b) {
    adj[static_cast<std::size_t>(a)].push_back(b);
    adj[static_cast<std::size_t>(b)].push_back(a);
  }
  void remove_edge(int a, int b) {
    auto& ra = adj[static_cast<std::size_t>(a)];
    ra.erase(std::find(ra.begin(), ra.end(), b));
    auto& rb = adj[static_cast<std::size_t>(b)];
    rb.erase(std::find(rb.begin(), rb.end(), a));
  }
  /// Removes v and its edges; v's voxels are now represented by `into` (may be -1).
  void kill(int v, int into) {
    while (!adj[static_cast<std::size_t>(v)].empty()) remove_edge(v, adj[static_cast<std::size_t>(v)].back());
    alive[static_cast<std::size_t>(v)] = 0;
    forward[static_cast<std::size_t>(v)] = into;
  }
  /// The alive node representing v (-1 when it was absorbed by nothing).
  int find(int v) {
    int r = v;
    while (r >= 0 && !alive[static_cast<std::size_t>(r)]) r = forward[static_cast<std::size_t>(r)];
    while (v >= 0 && !alive[static_cast<std::size_t>(v)]) {  // path compression
      const int next = forward[static_cast<std::size_t>(v)];
      forward[static_cast<std::size_t>(v)] = r;
      v = next;
    }
    return r;
  }
  /// Walk from `start` through `first` while nodes have degree 2; returns the nodes after start.
  std::vector<int> walk(int start, int first) const {
    std::vector<int> path{first};
    int prev = start, cur = first;
    while (degree(cur) == 2) {
      const auto& row = adj[static_cast<std::size_t>(cur)];
      const int next = row[0] == prev ? row[1] : row[0];
      if (next == start) break;  // a cycle back to the start
      prev = cur;
      cur = next;
      path.push_back(cur);
    }
    return path;
  }
};

// --- ORG spanning forest (§5.1.3) -------------------------------------------------------------

struct Forest {
  std::vector<std::int64_t> voxel;  // compact id -> voxel index
  std::vector<int> compact;         // voxel index -> compact id (-1 outside the hull)
  std::vector<int> parent;          // compact id -> parent (-1 for roots)
};

template <class F>
void for_each_neighbour(const VoxelGrid& g, std::int64_t i, F&& f) {
  const int x = static_cast<int>(i % g.nx), y = static_cast<int>((i / g.nx) % g.ny),
            z = static_cast<int>(i / (static_cast<std::int64_t>(g.nx) * g.ny));
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dy == 0 && dz == 0) continue;
        const int a = x + dx, b = y + dy, c = z + dz;
        if (a < 0 || b < 0 || c < 0 || a >= g.nx || b >= g.ny || c >= g.nz) continue;
        f(g.index(a, b, c));
      }
}

// Consistent voxels: voted by at least `min_views` stereo pairs and part of a 26-connected
// cluster of such voxels that could stand out on its own (extent larger than its zone of
// influence, 2 * scale * median radius). Isolated clusters of spurious matches inside a thick
// part fail this and are treated as unvoted, so they never end a branch. The largest cluster
// is always kept.
std::vector<std::uint8_t> consistent_voxels(const VoxelGrid& g, int min_views, double scale) {
  const std::size_t N = g.size();
  std::vector<std::uint8_t> strong(N, 0);
  for (std::size_t i = 0; i < N; ++i) strong[i] = g.hull[i] && g.views[i] >= min_views ? 1 : 0;
  std::vector<std::uint8_t> seen(N, 0);
  std::vector<std::vector<std::int64_t>> weak_clusters;
  std::vector<std::int64_t> stack;
  std::size_t largest = 0;
  std::vector<std::int64_t> largest_cluster;
  for (std::size_t s = 0; s < N; ++s) {
    if (!strong[s] || seen[s]) continue;
    std::vector<std::int64_t> cluster;
    stack.assign(1, static_cast<std::int64_t>(s));
    seen[s] = 1;
    Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    std::vector<double> radii;
    while (!stack.empty()) {
      const std::int64_t i = stack.back();
      stack.pop_back();
      cluster.push_back(i);
      const Vec3 c = g.center(i);
      lo = lo.cwiseMin(c);
      hi = hi.cwiseMax(c);
      radii.push_back(g.radius[static_cast<std::size_t>(i)]);
      for_each_neighbour(g, i, [&](std::int64_t j) {
        if (strong[static_cast<std::size_t>(j)] && !seen[static_cast<std::size_t>(j)]) {
          seen[static_cast<std::size_t>(j)] = 1;
          stack.push_back(j);
        }
      });
    }
    std::nth_element(radii.begin(), radii.begin() + static_cast<std::ptrdiff_t>(radii.size() / 2), radii.end());
    const double extent = (hi - lo).norm() + g.h;
    const bool stands_out = extent > 2.0 * scale * radii[radii.size() / 2];
    if (cluster.size() > largest) {
      if (!largest_cluster.empty()) weak_clusters.push_back(std::move(largest_cluster));
      largest = cluster.size();
      largest_cluster = std::move(cluster);
    } else if (!stands_out) {
      weak_clusters.push_back(std::move(cluster));
    }
    (void)stands_out;
  }
  // The previous largest clusters were queued unconditionally: re-test them.
  for (const auto& cluster : weak_clusters) {
    Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    std::vector<double> radii;
    for (const std::int64_t i : cluster) {
      lo = lo.cwiseMin(g.center(i));
      hi = hi.cwiseMax(g.center(i));
      radii.push_back(g.radius[static_cast<std::size_t>(i)]);
    }
    std::nth_element(radii.begin(), radii.begin() + static_cast<std::ptrdiff_t>(radii.size() / 2), radii.end());
    if ((hi - lo).norm() + g.h > 2.0 * scale * radii[radii.size() / 2]) continue;
    for (const std::int64_t i : cluster) strong[static_cast<std::size_t>(i)] = 0;
  }
  return strong;
}

Forest org_forest(const VoxelGrid& g, const std::vector<std::uint8_t>& strong, const std::vector<float>& depth2) {
  Forest forest;
  forest.compact.assign(g.size(), -1);
  for (std::size_t i = 0; i < g.size(); ++i)
    if (g.hull[i]) {
      forest.compact[i] = static_cast<int>(forest.voxel.size());
      forest.voxel.push_back(static_cast<std::int64_t>(i));
    }
  const int n = static_cast<int>(forest.voxel.size());
  forest.parent.assign(static_cast<std::size_t>(n), -1);
  std::vector<int> order(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) order[static_cast<std::size_t>(i)] = i;
  // Priority: distinct voting pairs first (consistency across views, §5.1), then votes. Voxels
  // that are not consistent only connect consistent regions (§5.1.3); among them the deeper
  // inside the hull goes first, so connectors run through the middle of a part. (With one
  // priority for all of them, ties went by voxel index and connectors crept along the hull
  // boundary in scan order, becoming long branches on the surface.) Squared distances between
  // voxel centres are integers, far below 2^32: every consistent voxel outranks every connector.
  const auto votes = [&](int c) {
    const auto v = static_cast<std::size_t>(forest.voxel[static_cast<std::size_t>(c)]);
    return strong[v] ? (static_cast<std::uint64_t>(g.views[v]) << 32) | g.votes[v]
                     : static_cast<std::uint64_t>(std::lround(depth2[v]));
  };
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return votes(a) > votes(b); });
  // Max-heap on (priority, -id): the most voted boundary voxel first, ties to the lowest id.
  using Key = std::pair<std::uint64_t, int>;
  std::priority_queue<Key> heap;
  std::vector<std::uint8_t> seen(static_cast<std::size_t>(n), 0);
  for (const int seed : order) {
    if (seen[static_cast<std::size_t>(seed)]) continue;
    seen[static_cast<std::size_t>(seed)] = 1;
    heap.emplace(votes(seed), -seed);
    while (!heap.empty()) {
      const int s = -heap.top().second;
      heap.pop();
      for_each_neighbour(g, forest.voxel[static_cast<std::size_t>(s)], [&](std::int64_t j) {
        const int c = forest.compact[static_cast<std::size_t>(j)];
        if (c < 0 || seen[static_cast<std::size_t>(c)]) return;
        seen[static_cast<std::size_t>(c)] = 1;
        forest.parent[static_cast<std::size_t>(c)] = s;
        heap.emplace(votes(c), -c);
      });
    }
  }
  return forest;
}

}  // namespace

std::vector<float> squared_distance_to(const VoxelGrid& g, const std::vector<std::uint8_t>& source,
                                       bool border_is_source) {
  const std::size_t N = g.size();
  constexpr float kInf = 1e20f;
  std::vector<float> d(N);
  for (std::size_t i = 0; i < N; ++i) d[i] = source[i] ? 0.0f : kInf;
  const float pad = border_is_source ? 0.0f : kInf;
  const auto pass = [&](int n, int lines, const auto& index_of) {
    tbb::parallel_for(0, lines, [&](int line) {
      // Padded by one sample at each end: the grid's exterior (a source or not).
      std::vector<float> f(static_cast<std::size_t>(n) + 2), out(static_cast<std::size_t>(n));
      std::vector<int> v(static_cast<std::size_t>(n) + 2);
      std::vector<float> z(static_cast<std::size_t>(n) + 3);
      f[0] = pad;
      f[static_cast<std::size_t>(n) + 1] = pad;
      for (int q = 0; q < n; ++q) f[static_cast<std::size_t>(q) + 1] = d[index_of(line, q)];
      int k = 0;
      v[0] = 0;
      z[0] = -kInf;
      z[1] = kInf;
      for (int q = 1; q < n + 2; ++q) {
        const auto fq = f[static_cast<std::size_t>(q)];
        if (fq >= kInf) continue;
        while (true) {
          const int p = v[static_cast<std::size_t>(k)];
          const float sx = ((fq + static_cast<float>(q) * q) - (f[static_cast<std::size_t>(p)] + static_cast<float>(p) * p)) /
                           (2.0f * static_cast<float>(q - p));
          if (sx <= z[static_cast<std::size_t>(k)] && k > 0) {
            --k;
            continue;
          }
          ++k;
          v[static_cast<std::size_t>(k)] = q;
          z[static_cast<std::size_t>(k)] = sx;
          z[static_cast<std::size_t>(k) + 1] = kInf;
          break;
        }
      }
      k = 0;
      for (int q = 1; q <= n; ++q) {
        while (z[static_cast<std::size_t>(k) + 1] < static_cast<float>(q)) ++k;
        const int p = v[static_cast<std::size_t>(k)];
        out[static_cast<std::size_t>(q) - 1] = static_cast<float>(q - p) * static_cast<float>(q - p) + f[static_cast<std::size_t>(p)];
      }
      for (int q = 0; q < n; ++q) d[index_of(line, q)] = out[static_cast<std::size_t>(q)];
    });
  };
  const auto idx = [&](int x, int y, int z) { return static_cast<std::size_t>(g.index(x, y, z)); };
  pass(g.nx, g.ny * g.nz, [&](int line, int q) { return idx(q, line % g.ny, line / g.ny); });
  pass(g.ny, g.nx * g.nz, [&](int line, int q) { return idx(line % g.nx, q, line / g.nx); });
  pass(g.nz, g.nx * g.ny, [&](int line, int q) { return idx(line % g.nx, line / g.nx, q); });
  return d;
}

namespace {

// Squared distance (in voxels) from every voxel centre to the nearest centre of a voxel outside
// the hull (outside the grid counts as outside).
std::vector<float> hull_distance2(const VoxelGrid& g) {
  std::vector<std::uint8_t> outside(g.size());
  for (std::size_t i = 0; i < g.size(); ++i) outside[i] = g.hull[i] ? 0 : 1;
  return squared_distance_to(g, outside, true);
}

WorkGraph tree_graph(const VoxelGrid& g, const Forest& forest, const std::vector<std::uint8_t>& strong,
                     const std::vector<float>* hull_d2) {
  const std::size_t n = forest.voxel.size();
  WorkGraph w(n);
  for (std::size_t c = 0; c < n; ++c) {
    const std::int64_t v = forest.voxel[c];
    const std::uint32_t k = g.votes[static_cast<std::size_t>(v)];
    w.votes[c] = k;
    w.views[c] = strong[static_cast<std::size_t>(v)] ? g.views[static_cast<std::size_t>(v)] : 0;
    if (hull_d2) {  // the maximal ball of the hull: boundary half a voxel before the outside centre
      w.radius[c] = std::max(0.5, std::sqrt(static_cast<double>((*hull_d2)[static_cast<std::size_t>(v)])) - 0.5) * g.h;
    } else {
      w.radius[c] = k > 0 ? g.radius[static_cast<std::size_t>(v)] : 0.0;
    }
    w.pos[c] = k > 0 ? Vec3(g.sum[3 * static_cast<std::size_t>(v)], g.sum[3 * static_cast<std::size_t>(v) + 1],
                            g.sum[3 * static_cast<std::size_t>(v) + 2]) / static_cast<double>(k)
                     : g.center(v);
    if (forest.parent[c] >= 0) w.add_edge(static_cast<int>(c), forest.parent[c]);
  }
  return w;
}

// Voxels voted by fewer than `min_views` stereo pairs are not consistent across views: they
// may connect consistent regions but never end a branch. Peel such leaves (and isolated nodes).
void prune_weak_leaves(WorkGraph& w, int min_views) {
  const auto weak = [&](int v) { return w.views[static_cast<std::size_t>(v)] < min_views; };
  std::deque<int> queue;
  for (int v = 0; v < w.size(); ++v)
    if (weak(v) && w.degree(v) <= 1) queue.push_back(v);
  while (!queue.empty()) {
    const int v = queue.front();
    queue.pop_front();
    if (!w.alive[static_cast<std::size_t>(v)] || w.degree(v) > 1) continue;
    const int n = w.degree(v) == 1 ? w.adj[static_cast<std::size_t>(v)][0] : -1;
    w.kill(v, n);
    if (n >= 0 && weak(n) && w.degree(n) <= 1) queue.push_back(n);
  }
}

// Unvoted connectors take the radius of the nearest voted node along the tree.
void propagate_radii(WorkGraph& w) {
  std::deque<int> queue;
  std::vector<std::uint8_t> done(static_cast<std::size_t>(w.size()), 0);
  for (int v = 0; v < w.size(); ++v)
    if (w.alive[static_cast<std::size_t>(v)] && w.votes[static_cast<std::size_t>(v)] > 0) {
      done[static_cast<std::size_t>(v)] = 1;
      queue.push_back(v);
    }
  while (!queue.empty()) {
    const int v = queue.front();
    queue.pop_front();
    for (const int n : w.adj[static_cast<std::size_t>(v)])
      if (!done[static_cast<std::size_t>(n)]) {
        done[static_cast<std::size_t>(n)] = 1;
        w.radius[static_cast<std::size_t>(n)] = w.radius[static_cast<std::size_t>(v)];
        queue.push_back(n);
      }
  }
}

bool zones_meet(const WorkGraph& w, int a, int b, double scale, double slack = 0.0) {
  const double d = (w.pos[static_cast<std::size_t>(a)] - w.pos[static_cast<std::size_t>(b)]).norm();
  return d < scale * (w.radius[static_cast<std::size_t>(a)] + w.radius[static_cast<std::size_t>(b)]) + w.tolerance + slack;
}

// --- Perceptual core extraction (§5.1.4) --------------------------------------------------------

int perceptual_core(WorkGraph& w, double scale, double slack) {
  // Terminal branches are tested one at a time, shortest first, and the branches that meet at a
  // joint are queued again whenever that joint loses a branch (they may now run through it to a
  // farther joint). Pruning every failing branch of a whole pass at once whittled real parts away
  // from the tip: a spur half-way down a leg makes a joint, the leg's tip segment is then a short
  // terminal branch that fails the test in the same pass as the spur, and so on up the leg.
  // (Least-protruding-first was tried too: it kept the corner forks of square ends, 6 leaves on
  // the three-armed star.)
  const auto branch = [&](int leaf) { return w.walk(leaf, w.adj[static_cast<std::size_t>(leaf)][0]); };
  using Entry = std::pair<std::size_t, int>;  // (branch length, leaf): shortest first
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> heap;
  const auto push_leaf = [&](int leaf) {
    if (!w.alive[static_cast<std::size_t>(leaf)] || w.degree(leaf) != 1) return;
    const std::vector<int> path = branch(leaf);
    if (w.degree(path.back()) >= 3) heap.emplace(path.size(), leaf);
  };
  for (int v = 0; v < w.size(); ++v) push_leaf(v);
  int pruned = 0;
  while (!heap.empty()) {
    const auto [length, leaf] = heap.top();
    heap.pop();
    if (!w.alive[static_cast<std::size_t>(leaf)] || w.degree(leaf) != 1) continue;
    const std::vector<int> path = branch(leaf);
    const int joint = path.back();
    if (w.degree(joint) < 3) continue;  // the whole component is one branch: keep it
    if (path.size() != length) {        // the branch grew since it was queued
      heap.emplace(path.size(), leaf);
      continue;
    }
    // The end point stands out: significant (queued again if its joint loses a branch).
    if (!zones_meet(w, leaf, joint, scale, slack)) continue;
    w.kill(leaf, joint);
    for (std::size_t k = 0; k + 1 < path.size(); ++k) w.kill(path[k], joint);
    ++pruned;
    for (const int n : w.adj[static_cast<std::size_t>(joint)]) push_leaf(w.walk(joint, n).back());
  }
  return pruned;
}

// --- Branch collapsing (§5.1.4) -------------------------------------------------------------------

int collapse_branches(WorkGraph& w, double scale) {
  std::vector<Vec3> cluster_sum = w.pos;  // barycentre of the joints merged so far
  std::vector<int> cluster_count(static_cast<std::size_t>(w.size()), 1);
  int collapsed = 0;
  while (true) {
    std::tuple<std::size_t, int, int> best{std::numeric_limits<std::size_t>::max(), -1, -1};
    std::vector<int> best_path;
    for (int j = 0; j < w.size(); ++j) {
      if (!w.alive[static_cast<std::size_t>(j)] || w.degree(j) < 3) continue;
      for (const int first : w.adj[static_cast<std::size_t>(j)]) {
        std::vector<int> path = w.walk(j, first);
        const int k = path.back();
        if (k <= j || w.degree(k) < 3 || !zones_meet(w, j, k, scale)) continue;
        const std::tuple<std::size_t, int, int> key{path.size(), j, k};
        if (key < best) {
          best = key;
          best_path = std::move(path);
        }
      }
    }
    const auto [len, j, k] = best;
    if (j < 0) break;
    (void)len;
    std::vector<int> others;
    const int before_k = best_path.size() >= 2 ? best_path[best_path.size() - 2] : j;
    for (const int m : w.adj[static_cast<std::size_t>(k)])
      if (m != before_k) others.push_back(m);
    for (std::size_t p = 0; p + 1 < best_path.size(); ++p) w.kill(best_path[p], j);
    w.kill(k, j);
    for (const int m : others)
      if (m != j && !w.adjacent(j, m)) w.add_edge(j, m);
    cluster_sum[static_cast<std::size_t>(j)] += cluster_sum[static_cast<std::size_t>(k)];
    cluster_count[static_cast<std::size_t>(j)] += cluster_count[static_cast<std::size_t>(k)];
    w.pos[static_cast<std::size_t>(j)] =
        cluster_sum[static_cast<std::size_t>(j)] / cluster_count[static_cast<std::size_t>(j)];
    w.radius[static_cast<std::size_t>(j)] =
        std::min(w.radius[static_cast<std::size_t>(j)], w.radius[static_cast<std::size_t>(k)]);
    ++collapsed;
  }
  return collapsed;
}

// --- Tip trimming ----------------------------------------------------------------------------------

// A terminal branch ends where its zone of influence reaches the end of its part: the nodes past
// that point lie in the zone of a node farther in (|p_i - p_k| + r_i <= r_k, within the grid's
// tolerance) and show nothing that zone does not. They are the medial axis running into the
// corners of a blunt end (a hoof, a box): which corner wins depends on the tessellation, so they
// made the decimated horse's skeleton differ from the clean one's by a hoof's width. Each
// terminal branch is cut back to the farthest node k whose zone contains the zones of all the
// nodes between it and the leaf; joints are never removed, and a lone branch loses at most half
// of its nodes from each end.
int trim_tips(WorkGraph& w) {
  // The leaves before trimming: a new leaf is not trimmed again (on a tube each cut may take up
  // to the tolerance, so repeating would eat the branch).
  std::vector<int> leaves;
  for (int v = 0; v < w.size(); ++v)
    if (w.alive[static_cast<std::size_t>(v)] && w.degree(v) == 1) leaves.push_back(v);
  int trimmed = 0;
  for (const int leaf : leaves) {
    if (!w.alive[static_cast<std::size_t>(leaf)] || w.degree(leaf) != 1) continue;  // the other end of a lone branch
    std::vector<int> path{leaf};
    const std::vector<int> rest = w.walk(leaf, w.adj[static_cast<std::size_t>(leaf)][0]);
    path.insert(path.end(), rest.begin(), rest.end());
    // Candidates for the new leaf: nodes before the joint (or before the middle of a lone branch).
    const std::size_t last = w.degree(path.back()) >= 3 ? path.size() - 2 : (path.size() - 1) / 2;
    std::size_t cut = 0;
    for (std::size_t k = 1; k <= last && k < path.size(); ++k) {
      const auto pk = static_cast<std::size_t>(path[k]);
      bool contains = true;
      for (std::size_t i = 0; i < k && contains; ++i) {
        const auto pi = static_cast<std::size_t>(path[i]);
        contains = (w.pos[pi] - w.pos[pk]).norm() + w.radius[pi] <= w.radius[pk] + w.tolerance;
      }
      if (contains) cut = k;
    }
    if (cut == 0) continue;
    for (std::size_t i = 0; i < cut; ++i) w.kill(path[i], path[cut]);
    ++trimmed;
  }
  return trimmed;
}

// --- Loop recovery (§5.1.4) ---------------------------------------------------------------------

// True when u and v are joined by a path whose every node has a zone meeting u's or v's zone,
// i.e. no point of the path "has empty intersection with the zone of influence" of both.
bool joined_locally(const WorkGraph& w, int u, int v, double scale) {
  std::vector<int> stack{u};
  std::vector<int> visited{u};
  const auto near = [&](int q) { return zones_meet(w, q, u, scale) || zones_meet(w, q, v, scale); };
  while (!stack.empty()) {
    const int q = stack.back();
    stack.pop_back();
    for (const int n : w.adj[static_cast<std::size_t>(q)]) {
      if (n == v) return true;
      if (std::find(visited.begin(), visited.end(), n) != visited.end() || !near(n)) continue;
      visited.push_back(n);
      stack.push_back(n);
    }
  }
  return false;
}

bool segment_in_hull(const VoxelGrid& g, const Vec3& a, const Vec3& b) {
  const int steps = std::max(1, static_cast<int>(std::ceil(2.0 * (b - a).norm() / g.h)));
  for (int s = 0; s <= steps; ++s) {
    const std::int64_t i = g.locate(a + (b - a) * (static_cast<double>(s) / steps));
    if (i < 0 || !g.hull[static_cast<std::size_t>(i)]) return false;
  }
  return true;
}

// Dijkstra from u (Euclidean edge lengths), stopped once v is settled: distances and predecessors.
struct ShortestPaths {
  std::vector<double> dist;
  std::vector<int> from;
};

ShortestPaths shortest_paths_until(const WorkGraph& w, int u, int v) {
  ShortestPaths sp{std::vector<double>(static_cast<std::size_t>(w.size()), std::numeric_limits<double>::infinity()),
                   std::vector<int>(static_cast<std::size_t>(w.size()), -1)};
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> heap;
  sp.dist[static_cast<std::size_t>(u)] = 0.0;
  heap.emplace(0.0, u);
  while (!heap.empty()) {
    const auto [d, q] = heap.top();
    heap.pop();
    if (q == v) break;
    if (d > sp.dist[static_cast<std::size_t>(q)]) continue;
    for (const int n : w.adj[static_cast<std::size_t>(q)]) {
      const double nd = d + (w.pos[static_cast<std::size_t>(q)] - w.pos[static_cast<std::size_t>(n)]).norm();
      if (nd < sp.dist[static_cast<std::size_t>(n)]) {
        sp.dist[static_cast<std::size_t>(n)] = nd;
        sp.from[static_cast<std::size_t>(n)] = q;
        heap.emplace(nd, n);
      }
    }
  }
  return sp;
}

// Length of the shortest path from u to v, +inf when disconnected.
double path_length(const WorkGraph& w, int u, int v) {
  return shortest_paths_until(w, u, v).dist[static_cast<std::size_t>(v)];
}

// Shortest path from u to v as node positions (from v back to u), empty when disconnected.
std::vector<Vec3> shortest_path(const WorkGraph& w, int u, int v) {
  const ShortestPaths sp = shortest_paths_until(w, u, v);
  std::vector<Vec3> path;
  if (!std::isfinite(sp.dist[static_cast<std::size_t>(v)])) return path;
  for (int q = v; q >= 0; q = sp.from[static_cast<std::size_t>(q)]) path.push_back(w.pos[static_cast<std::size_t>(q)]);
  return path;
}

// Z2 span of bit vectors (Gaussian elimination, pivots in insertion order).
class BitBasis {
 public:
  // Adds `bits` when it is not in the span of the vectors added so far; returns whether it was.
  bool add_if_independent(std::vector<std::uint64_t> bits) {
    for (const auto& [pivot, row] : rows_)
      if (bit(bits, pivot))
        for (std::size_t k = 0; k < bits.size() && k < row.size(); ++k) bits[k] ^= row[k];
    for (std::size_t k = 0; k < bits.size(); ++k)
      if (bits[k] != 0) {
        const std::size_t pivot = 64 * k + static_cast<std::size_t>(__builtin_ctzll(bits[k]));
        rows_.emplace_back(pivot, std::move(bits));
        return true;
      }
    return false;
  }

 private:
  static bool bit(const std::vector<std::uint64_t>& bits, std::size_t i) {
    return i / 64 < bits.size() && ((bits[i / 64] >> (i % 64)) & 1u) != 0;
  }
  std::vector<std::pair<std::size_t, std::vector<std::uint64_t>>> rows_;
};

// The tree nodes from v up to (not including) its first alive ancestor, which is stored in `top`
// (-1 when there is none). When the tree's root itself was pruned, `top` is the skeleton node
// that absorbed it.
std::vector<int> dead_chain(WorkGraph& w, const Forest& forest, int v, int& top) {
  std::vector<int> chain;
  while (v >= 0 && !w.alive[static_cast<std::size_t>(v)]) {
    chain.push_back(v);
    v = forest.parent[static_cast<std::size_t>(v)];
  }
  top = v >= 0 || chain.empty() ? v : w.find(chain.back());
  return chain;
}

// Loop recovery where the loop must go around a hole some view sees (TopologyParams::loop_holes):
// the loop of the cut (a, b) is the tree path from a up to its first node still in the skeleton,
// the skeleton's shortest path from there to the same node above b, and the tree path down to b.
// When its holes are independent of the loops kept so far, the pruned tree nodes on it come
// back (the core extraction cut the far side of a tunnel as a terminal branch once the tree had
// cut the tunnel) and a and b are joined: the skeleton gains exactly this one cycle.
bool close_seen_loop(WorkGraph& w, const Forest& forest, int a, int b,
                     const std::function<std::vector<std::uint64_t>(const std::vector<Vec3>&)>& loop_holes,
                     BitBasis& seen) {
  int top_a = -1, top_b = -1;
  const std::vector<int> chain_a = dead_chain(w, forest, a, top_a);
  std::vector<int> chain_b = dead_chain(w, forest, b, top_b);
  if (top_a < 0 || top_b < 0) return false;
  // Both ends in one pruned subtree: the loop turns at their lowest common tree node, which
  // comes back with chain_a.
  std::size_t turn = chain_a.size();
  for (std::size_t j = 0; j < chain_b.size() && turn == chain_a.size(); ++j) {
    const auto it = std::find(chain_a.begin(), chain_a.end(), chain_b[j]);
    if (it == chain_a.end()) continue;
    turn = static_cast<std::size_t>(it - chain_a.begin());
    chain_b.resize(j);
  }
  std::vector<Vec3> loop;
  for (std::size_t i = 0; i < chain_a.size() && i <= turn; ++i) loop.push_back(w.pos[static_cast<std::size_t>(chain_a[i])]);
  if (turn == chain_a.size()) {
    const std::vector<Vec3> middle = shortest_path(w, top_a, top_b);  // from top_b back to top_a
    if (middle.empty()) return false;
    loop.insert(loop.end(), middle.rbegin(), middle.rend());
  }
  for (auto it = chain_b.rbegin(); it != chain_b.rend(); ++it) loop.push_back(w.pos[static_cast<std::size_t>(*it)]);
  if (!seen.add_if_independent(loop_holes(loop))) return false;
  const auto revive = [&](const std::vector<int>& chain, int top) {
    for (std::size_t i = 0; i < chain.size(); ++i) {
      w.alive[static_cast<std::size_t>(chain[i])] = 1;
      w.forward[static_cast<std::size_t>(chain[i])] = -1;
    }
    for (std::size_t i = 0; i < chain.size(); ++i) w.add_edge(chain[i], i + 1 < chain.size() ? chain[i + 1] : top);
  };
  revive(chain_a, top_a);
  revive(chain_b, turn < chain_a.size() ? chain_a[turn] : top_b);
  w.add_edge(a, b);
  return true;
}

int recover_loops(WorkGraph& w, const VoxelGrid& g, const Forest& forest, double scale, int max_loops,
                  const std::function<std::vector<std::uint64_t>(const std::vector<Vec3>&)>& loop_holes) {
  if (max_loops <= 0) return 0;
  struct Candidate {
    int u, v;
    std::uint64_t weight;
    int a = -1, b = -1;  // the cut itself (tree nodes), the strongest of those mapped to (u, v)
    double length = 0.0;
  };
  std::vector<Candidate> candidates;
  const int n = static_cast<int>(forest.voxel.size());
  const auto weight = [&](std::int64_t i) {
    const auto k = static_cast<std::size_t>(i);
    return (static_cast<std::uint64_t>(g.views[k]) << 32) | g.votes[k];
  };
  for (int a = 0; a < n; ++a) {
    for_each_neighbour(g, forest.voxel[static_cast<std::size_t>(a)], [&](std::int64_t j) {
      const int b = forest.compact[static_cast<std::size_t>(j)];
      if (b <= a || forest.parent[static_cast<std::size_t>(a)] == b || forest.parent[static_cast<std::size_t>(b)] == a)
        return;  // each pair once; tree edges are not cuts
      int u = w.find(a), v = w.find(b);
      // With the hole test a cut inside pruned parts may still bring back a loop (close_seen_loop).
      const bool revivable = loop_holes && !(w.alive[static_cast<std::size_t>(a)] && w.alive[static_cast<std::size_t>(b)]);
      if (u < 0 || v < 0 || (u == v && !revivable)) return;
      if (u > v) std::swap(u, v);
      candidates.push_back({u, v, std::min(weight(forest.voxel[static_cast<std::size_t>(a)]), weight(j)), a, b});
    });
  }
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& x, const Candidate& y) {
    return std::tie(x.u, x.v, y.weight) < std::tie(y.u, y.v, x.weight);
  });
  candidates.erase(std::unique(candidates.begin(), candidates.end(),
                               [](const Candidate& x, const Candidate& y) { return x.u == y.u && x.v == y.v; }),
                   candidates.end());
  // Keep the cuts that pass the zone-of-influence test of §5.1.4; the longest cycles are the
  // most significant tunnels. At most as many loops as the visual hull has tunnels.
  std::vector<Candidate> valid;
  const auto direct = [&](const Candidate& c) {  // (u, v) may be joined by an edge (§5.1.4)
    return c.u != c.v && !w.adjacent(c.u, c.v) && !joined_locally(w, c.u, c.v, scale) &&
           segment_in_hull(g, w.pos[static_cast<std::size_t>(c.u)], w.pos[static_cast<std::size_t>(c.v)]);
  };
  for (auto& c : candidates) {
    if (!direct(c) && !loop_holes) continue;
    c.length = c.u == c.v ? 0.0 : path_length(w, c.u, c.v);
    valid.push_back(c);
  }
  std::stable_sort(valid.begin(), valid.end(), [](const Candidate& x, const Candidate& y) {
    return std::tie(y.length, y.weight) < std::tie(x.length, x.weight);
  });
  int closed = 0;
  BitBasis seen_holes;
  for (const auto& c : valid) {
    if (closed >= max_loops) break;
    if (loop_holes) {
      // The loop through the skeleton as it is first; else the one through the pruned tree.
      if (direct(c) && seen_holes.add_if_independent(loop_holes(shortest_path(w, c.u, c.v))))
        w.add_edge(c.u, c.v);
      else if (!close_seen_loop(w, forest, c.a, c.b, loop_holes, seen_holes))
        continue;
    } else {
      if (!direct(c)) continue;
      w.add_edge(c.u, c.v);
    }
    ++closed;
  }
  return closed;
}

SkeletonGraph extract(const WorkGraph& w) {
  std::vector<int> id(static_cast<std::size_t>(w.size()), -1);
  int n = 0;
  for (int v = 0; v < w.size(); ++v)
    if (w.alive[static_cast<std::size_t>(v)]) id[static_cast<std::size_t>(v)] = n++;
  SkeletonGraph out;
  out.nodes.resize(n, 3);
  out.radius.resize(n);
  for (int v = 0; v < w.size(); ++v) {
    const int i = id[static_cast<std::size_t>(v)];
    if (i < 0) continue;
    out.nodes.row(i) = w.pos[static_cast<std::size_t>(v)].transpose();
    out.radius(i) = w.radius[static_cast<std::size_t>(v)];
    for (const int m : w.adj[static_cast<std::size_t>(v)])
      if (v < m) out.edges.push_back({i, id[static_cast<std::size_t>(m)]});
  }
  return canonical(out);
}

}  // namespace

namespace {

// 3D morphology with the 3 x 3 x 3 cube (26-neighbourhood); outside the grid is empty.
std::vector<std::uint8_t> morph(const VoxelGrid& g, const std::vector<std::uint8_t>& in, bool dilate) {
  std::vector<std::uint8_t> out(in.size(), 0);
  tbb::parallel_for(0, g.nz, [&](int z) {
    for (int y = 0; y < g.ny; ++y)
      for (int x = 0; x < g.nx; ++x) {
        bool any = false, all = true;
        for (int dz = -1; dz <= 1; ++dz)
          for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
              const int a = x + dx, b = y + dy, c = z + dz;
              const bool v = a >= 0 && b >= 0 && c >= 0 && a < g.nx && b < g.ny && c < g.nz &&
                             in[static_cast<std::size_t>(g.index(a, b, c))];
              any = any || v;
              all = all && v;
            }
        out[static_cast<std::size_t>(g.index(x, y, z))] = dilate ? any : all;
      }
  });
  return out;
}

int first_betti(const VoxelGrid& g, const std::vector<std::uint8_t>& hull);

}  // namespace

int hull_first_betti(const VoxelGrid& g, int closing) {
  std::vector<std::uint8_t> hull = g.hull;
  for (int k = 0; k < closing; ++k) hull = morph(g, hull, true);
  for (int k = 0; k < closing; ++k) hull = morph(g, hull, false);
  if (closing > 0)  // the closing must not remove the hull itself
    for (std::size_t i = 0; i < hull.size(); ++i) hull[i] = hull[i] || g.hull[i];
  return first_betti(g, hull);
}

namespace {

int first_betti(const VoxelGrid& g, const std::vector<std::uint8_t>& hull) {
  const auto in = [&](int x, int y, int z) {
    return x >= 0 && y >= 0 && z >= 0 && x < g.nx && y < g.ny && z < g.nz && hull[static_cast<std::size_t>(g.index(x, y, z))];
  };
  // Cells of the cubical complex: a lattice cell belongs to it when one of its voxels does.
  std::int64_t chi = 0;
  for (int z = 0; z <= g.nz; ++z)
    for (int y = 0; y <= g.ny; ++y)
      for (int x = 0; x <= g.nx; ++x) {
        const bool v000 = in(x, y, z), v100 = in(x - 1, y, z), v010 = in(x, y - 1, z), v110 = in(x - 1, y - 1, z);
        const bool v001 = in(x, y, z - 1), v101 = in(x - 1, y, z - 1), v011 = in(x, y - 1, z - 1),
                   v111 = in(x - 1, y - 1, z - 1);
        chi += v000 ? -1 : 0;                                                 // cube (x, y, z)
        chi += (v000 || v100 || v010 || v110 || v001 || v101 || v011 || v111);  // vertex
        chi -= (v000 || v010 || v001 || v011);  // edge along x from (x, y, z)
        chi -= (v000 || v100 || v001 || v101);  // edge along y
        chi -= (v000 || v100 || v010 || v110);  // edge along z
        chi += (v000 || v001);                  // face xy-normal... (x, y) square at height z
        chi += (v000 || v010);                  // face with normal y
        chi += (v000 || v100);                  // face with normal x
      }
  // b0: 26-components of the hull; b2: 6-components of the complement not touching the border.
  const std::size_t N = g.size();
  std::vector<std::uint8_t> seen(N, 0);
  std::vector<std::int64_t> stack;
  int b0 = 0, b2 = 0;
  const auto flood = [&](std::int64_t s, bool in_hull, int conn) {
    bool border = false;
    stack.assign(1, s);
    seen[static_cast<std::size_t>(s)] = 1;
    while (!stack.empty()) {
      const std::int64_t i = stack.back();
      stack.pop_back();
      const int x = static_cast<int>(i % g.nx), y = static_cast<int>((i / g.nx) % g.ny),
                z = static_cast<int>(i / (static_cast<std::int64_t>(g.nx) * g.ny));
      if (x == 0 || y == 0 || z == 0 || x == g.nx - 1 || y == g.ny - 1 || z == g.nz - 1) border = true;
      for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            if (std::abs(dx) + std::abs(dy) + std::abs(dz) > conn || (dx == 0 && dy == 0 && dz == 0)) continue;
            const int a = x + dx, b = y + dy, c = z + dz;
            if (a < 0 || b < 0 || c < 0 || a >= g.nx || b >= g.ny || c >= g.nz) continue;
            const std::int64_t j = g.index(a, b, c);
            if (seen[static_cast<std::size_t>(j)] || (hull[static_cast<std::size_t>(j)] != 0) != in_hull) continue;
            seen[static_cast<std::size_t>(j)] = 1;
            stack.push_back(j);
          }
    }
    return border;
  };
  for (std::size_t i = 0; i < N; ++i) {
    if (seen[i]) continue;
    if (hull[i]) {
      flood(static_cast<std::int64_t>(i), true, 3);
      ++b0;
    } else if (!flood(static_cast<std::int64_t>(i), false, 1)) {
      ++b2;
    }
  }
  return static_cast<int>(b0 + b2 - chi);
}

}  // namespace

std::vector<std::uint8_t> keep_connected_surface(const VoxelGrid& g, const std::vector<std::uint8_t>& solid,
                                                 const std::vector<std::uint8_t>& surface) {
  const std::size_t N = g.size();
  std::vector<std::uint8_t> keep(solid);
  // Solid components (union-find over 26-adjacent solid voxels).
  std::vector<std::int64_t> root(N, -1);
  const auto find = [&](std::int64_t a) {
    while (root[static_cast<std::size_t>(a)] != a)
      a = root[static_cast<std::size_t>(a)] = root[static_cast<std::size_t>(root[static_cast<std::size_t>(a)])];
    return a;
  };
  const auto unite = [&](std::int64_t a, std::int64_t b) {
    a = find(a);
    b = find(b);
    if (a == b) return false;
    if (b < a) std::swap(a, b);
    root[static_cast<std::size_t>(b)] = a;
    return true;
  };
  for (std::size_t i = 0; i < N; ++i)
    if (solid[i]) root[i] = static_cast<std::int64_t>(i);
  for (std::size_t i = 0; i < N; ++i)
    if (solid[i])
      for_each_neighbour(g, static_cast<std::int64_t>(i), [&](std::int64_t j) {
        if (solid[static_cast<std::size_t>(j)]) unite(static_cast<std::int64_t>(i), j);
      });
  // Multi-source BFS from the solid through surface-only voxels.
  std::vector<std::int32_t> dist(N, -1);
  std::vector<std::int64_t> parent(N, -1), source(N, -1);
  std::deque<std::int64_t> queue;
  for (std::size_t i = 0; i < N; ++i)
    if (solid[i]) {
      dist[i] = 0;
      source[i] = static_cast<std::int64_t>(i);
      queue.push_back(static_cast<std::int64_t>(i));
    }
  while (!queue.empty()) {
    const std::int64_t i = queue.front();
    queue.pop_front();
    for_each_neighbour(g, i, [&](std::int64_t j) {
      const auto u = static_cast<std::size_t>(j);
      if (!surface[u] || dist[u] >= 0) return;
      dist[u] = dist[static_cast<std::size_t>(i)] + 1;
      parent[u] = i;
      source[u] = source[static_cast<std::size_t>(i)];
      queue.push_back(j);
    });
  }
  const auto keep_chain = [&](std::int64_t i) {
    while (i >= 0 && !keep[static_cast<std::size_t>(i)]) {
      keep[static_cast<std::size_t>(i)] = 1;
      i = parent[static_cast<std::size_t>(i)];
    }
  };
  for (std::size_t i = 0; i < N; ++i) {
    if (surface[i] && dist[i] < 0) keep[i] = 1;  // a surface component with no solid: all of it
    if (dist[i] >= 2) keep_chain(static_cast<std::int64_t>(i));
  }
  // Where fronts of different solid components meet, bridge them.
  for (std::size_t i = 0; i < N; ++i) {
    if (dist[i] < 0) continue;
    for_each_neighbour(g, static_cast<std::int64_t>(i), [&](std::int64_t j) {
      if (dist[static_cast<std::size_t>(j)] < 0) return;
      if (!unite(source[i], source[static_cast<std::size_t>(j)])) return;
      keep_chain(static_cast<std::int64_t>(i));
      keep_chain(j);
    });
  }
  return keep;
}

SampledSolid sampled_solid(const VoxelGrid& g, const std::vector<std::uint8_t>& samples, double reach) {
  const std::size_t N = g.size();
  const auto reach2 = static_cast<float>(reach * reach);
  const std::vector<float> to_samples = squared_distance_to(g, samples, false);
  // The exterior: 6-connected flood from the grid's border through voxels beyond the samples' reach.
  std::vector<std::uint8_t> exterior(N, 0);
  std::vector<std::int64_t> stack;
  const auto enter = [&](std::int64_t i) {
    const auto u = static_cast<std::size_t>(i);
    if (exterior[u] || to_samples[u] <= reach2) return;
    exterior[u] = 1;
    stack.push_back(i);
  };
  for (int z = 0; z < g.nz; ++z)
    for (int y = 0; y < g.ny; ++y)
      for (int x = 0; x < g.nx; ++x)
        if (x == 0 || y == 0 || z == 0 || x == g.nx - 1 || y == g.ny - 1 || z == g.nz - 1) enter(g.index(x, y, z));
  while (!stack.empty()) {
    const std::int64_t i = stack.back();
    stack.pop_back();
    const int x = static_cast<int>(i % g.nx), y = static_cast<int>((i / g.nx) % g.ny),
              z = static_cast<int>(i / (static_cast<std::int64_t>(g.nx) * g.ny));
    if (x > 0) enter(i - 1);
    if (x + 1 < g.nx) enter(i + 1);
    if (y > 0) enter(i - g.nx);
    if (y + 1 < g.ny) enter(i + g.nx);
    if (z > 0) enter(i - static_cast<std::int64_t>(g.nx) * g.ny);
    if (z + 1 < g.nz) enter(i + static_cast<std::int64_t>(g.nx) * g.ny);
  }
  // Undo the dilation: every voxel within the reach of the exterior is outside, the rest (the
  // sample voxels among them, each farther than the reach from the exterior) is the solid.
  const std::vector<float> to_exterior = squared_distance_to(g, exterior, true);
  SampledSolid out;
  out.solid.resize(N);
  for (std::size_t i = 0; i < N; ++i) {
    out.solid[i] = to_exterior[i] > reach2 ? 1 : 0;
    out.cavity += !exterior[i] && to_samples[i] > reach2 ? 1 : 0;
  }
  return out;
}

int drop_small_components(VoxelGrid& g, double min_fraction) {
  std::vector<std::int32_t> comp(g.size(), -1);
  std::vector<std::size_t> sizes;
  std::vector<std::int64_t> stack;
  for (std::size_t s = 0; s < g.size(); ++s) {
    if (!g.hull[s] || comp[s] >= 0) continue;
    const auto c = static_cast<std::int32_t>(sizes.size());
    sizes.push_back(0);
    comp[s] = c;
    stack.assign(1, static_cast<std::int64_t>(s));
    while (!stack.empty()) {
      const std::int64_t i = stack.back();
      stack.pop_back();
      ++sizes.back();
      for_each_neighbour(g, i, [&](std::int64_t j) {
        if (g.hull[static_cast<std::size_t>(j)] && comp[static_cast<std::size_t>(j)] < 0) {
          comp[static_cast<std::size_t>(j)] = c;
          stack.push_back(j);
        }
      });
    }
  }
  if (sizes.size() <= 1) return 0;
  const std::size_t largest = *std::max_element(sizes.begin(), sizes.end());
  int dropped = 0;
  for (const std::size_t n : sizes) dropped += static_cast<double>(n) < min_fraction * static_cast<double>(largest) ? 1 : 0;
  if (dropped == 0) return 0;
  for (std::size_t i = 0; i < g.size(); ++i)
    if (comp[i] >= 0 && static_cast<double>(sizes[static_cast<std::size_t>(comp[i])]) < min_fraction * static_cast<double>(largest)) {
      g.hull[i] = 0;
      g.votes[i] = g.views[i] = 0;
    }
  return dropped;
}

int hull_components(const VoxelGrid& g) {
  std::vector<std::uint8_t> seen(g.size(), 0);
  std::vector<std::int64_t> stack;
  int n = 0;
  for (std::size_t s = 0; s < g.size(); ++s) {
    if (!g.hull[s] || seen[s]) continue;
    ++n;
    seen[s] = 1;
    stack.assign(1, static_cast<std::int64_t>(s));
    while (!stack.empty()) {
      const std::int64_t i = stack.back();
      stack.pop_back();
      for_each_neighbour(g, i, [&](std::int64_t j) {
        if (g.hull[static_cast<std::size_t>(j)] && !seen[static_cast<std::size_t>(j)]) {
          seen[static_cast<std::size_t>(j)] = 1;
          stack.push_back(j);
        }
      });
    }
  }
  return n;
}

void clamp_radii_to_hull(SkeletonGraph& graph, const VoxelGrid& g) {
  tbb::parallel_for(0, graph.n_nodes(), [&](int n) {
    const Vec3 p = graph.node(n);
    const double r = graph.radius(n);
    const Vec3 q = (p - g.origin) / g.h;
    const int cx = static_cast<int>(std::floor(q.x())), cy = static_cast<int>(std::floor(q.y())),
              cz = static_cast<int>(std::floor(q.z()));
    const int reach = static_cast<int>(std::ceil(r / g.h)) + 1;
    double best2 = std::numeric_limits<double>::infinity();
    for (int z = cz - reach; z <= cz + reach; ++z)
      for (int y = cy - reach; y <= cy + reach; ++y)
        for (int x = cx - reach; x <= cx + reach; ++x) {
          const bool outside = x < 0 || y < 0 || z < 0 || x >= g.nx || y >= g.ny || z >= g.nz ||
                               !g.hull[static_cast<std::size_t>(g.index(x, y, z))];
          if (!outside) continue;
          const Vec3 c = g.origin + g.h * Vec3(x + 0.5, y + 0.5, z + 0.5);
          best2 = std::min(best2, (c - p).squaredNorm());
        }
    // The boundary lies about half a voxel before the first outside voxel centre.
    const double bound = std::max(0.5 * g.h, std::sqrt(best2) - 0.5 * g.h);
    graph.radius(n) = std::min(r, bound);
  });
}

SkeletonGraph voxel_skeleton(const VoxelGrid& grid, const TopologyParams& params, TopologyCounts& counts,
                             StageTimes& times) {
  Timer timer;
  const double zone_scale = params.zone_scale;
  const std::vector<std::uint8_t> strong = consistent_voxels(grid, params.min_views, zone_scale);
  const std::vector<float> hull_d2 = hull_distance2(grid);
  const Forest forest = org_forest(grid, strong, hull_d2);
  WorkGraph w = tree_graph(grid, forest, strong, params.hull_radii ? &hull_d2 : nullptr);
  w.tolerance = std::sqrt(3.0) * grid.h;
  prune_weak_leaves(w, params.min_views);
  if (!params.hull_radii) propagate_radii(w);
  for (int v = 0; v < w.size(); ++v) counts.tree_nodes += w.alive[static_cast<std::size_t>(v)];
  times.emplace_back("spanning_tree", timer.seconds());
  timer.reset();
  counts.pruned_branches += perceptual_core(w, zone_scale, params.prune_slack);
  counts.collapsed_branches += collapse_branches(w, zone_scale);
  if (params.loops) counts.loops_closed += recover_loops(w, grid, forest, zone_scale,
                                                         params.max_loops >= 0 ? params.max_loops : hull_first_betti(grid, params.betti_closing),
                                                         params.loop_holes);
  if (params.trim_tips) counts.trimmed_tips += trim_tips(w);
  times.emplace_back("topology", timer.seconds());
  SkeletonGraph out = extract(w);
  clamp_radii_to_hull(out, grid);
  return out;
}

}  // namespace polyskel::skeleton::detail
