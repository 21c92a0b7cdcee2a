// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/skeleton/accurate_skeleton.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <queue>
#include <unordered_map>

#include "polyskel/core/error.h"
#include "polyskel/render/rasterizer.h"

namespace polyskel::skeleton {

using render::OrthoCamera;

void AccurateSkeletonOptions::validate() const {
  const auto fail = [](const std::string& what) { throw InvalidInputError("accurate skeleton: " + what); };
  if (resolution < 32 || resolution > 8192) fail(fmt::format("resolution must be in [32, 8192] (got {})", resolution));
  if (!(margin >= 0.0 && margin <= 0.4)) fail(fmt::format("margin must be in [0, 0.4] (got {})", margin));
  if (!(phi_merge_px >= 0.0)) fail(fmt::format("phi_merge_px must be >= 0 (got {})", phi_merge_px));
  if (!(step_deg > 0.0 && step_deg <= 90.0)) fail(fmt::format("step_deg must be in (0, 90] (got {})", step_deg));
  if (!(sweep_deg >= step_deg && sweep_deg <= 360.0)) fail(fmt::format("sweep_deg must be in [step_deg, 360] (got {})", sweep_deg));
  if (sequences < 1 || sequences > 3) fail(fmt::format("sequences must be 1, 2 or 3 (got {})", sequences));
  if (stop_block < 1) fail("stop_block must be >= 1");
  if (!(stop_new_fraction >= 0.0 && stop_new_fraction <= 1.0)) fail("stop_new_fraction must be in [0, 1]");
  symmetry.validate();
  rows.validate();
  if (matching.first_link_px > 0.0) matching.validate();
  if (!(max_residual_px > 0.0)) fail("max_residual_px must be > 0");
  if (!(min_span_deg >= 0.0 && min_span_deg <= 180.0)) fail("min_span_deg must be in [0, 180]");
  if (!(merge_px >= 0.0)) fail("merge_px must be >= 0");
  if (mls_iterations < 0 || mls_iterations > 100) fail("mls_iterations must be in [0, 100]");
  if (!(mls_radius_px > 0.0)) fail("mls_radius_px must be > 0");
  if (!(node_spacing > 0.0)) fail("node_spacing must be > 0");
  if (!(link_px > 0.0)) fail("link_px must be > 0");
  if (!(loop_length > 0.0)) fail("loop_length must be > 0");
  if (!(prune_length >= 0.0)) fail("prune_length must be >= 0");
  if (!(bridge_length >= 0.0)) fail("bridge_length must be >= 0");
  if (!(gap_length >= 0.0)) fail("gap_length must be >= 0");
  if (smoothing_iterations < 0 || smoothing_iterations > 1000) fail("smoothing_iterations must be in [0, 1000]");
}

Vec3 intersect_rays(const std::vector<Vec3>& origins, const std::vector<Vec3>& directions) {
  if (origins.size() != directions.size() || origins.size() < 2)
    throw InvalidInputError("intersect_rays: need at least two rays with one direction each");
  // Each ray gives two plane equations n_k . x = n_k . o (n_k orthogonal to d); summed, the
  // normal equations of Eq. 5.8 are sum (I - d d^T) x = sum (I - d d^T) o.
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Vec3 b = Vec3::Zero();
  for (std::size_t i = 0; i < origins.size(); ++i) {
    const Vec3 d = directions[i].normalized();
    const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - d * d.transpose();
    A += P;
    b += P * origins[i];
  }
  return A.ldlt().solve(b);
}

std::vector<OrthoCamera> rotation_sequence(const Vec3& axis, const Vec3& center, double pixel_size, int resolution,
                                           double step_deg, int n_views) {
  const Vec3 e = axis.normalized();
  Vec3 f = e.unitOrthogonal();
  const Vec3 g = e.cross(f);
  std::vector<OrthoCamera> cams;
  for (int k = 0; k < n_views; ++k) {
    const double t = k * step_deg * M_PI / 180.0;
    const Vec3 d = std::cos(t) * f + std::sin(t) * g;
    const Vec3 right = e.cross(-d);
    cams.push_back(render::from_frame(right, e, center, pixel_size, resolution, resolution));
  }
  return cams;
}

namespace {

// ---------------------------------------------------------------- spatial hashing
struct PointGrid {
  double cell = 1.0;
  std::unordered_map<long long, std::vector<int>> cells;
  static long long key(long long x, long long y, long long z) {
    return ((x + (1 << 20)) << 42) | ((y + (1 << 20)) << 21) | (z + (1 << 20));
  }
  PointGrid(const Eigen::MatrixX3d& P, double c) : cell(c) {
    for (int i = 0; i < P.rows(); ++i) cells[key_of(P.row(i).transpose())].push_back(i);
  }
  [[nodiscard]] long long key_of(const Vec3& p) const {
    return key(static_cast<long long>(std::floor(p.x() / cell)), static_cast<long long>(std::floor(p.y() / cell)),
               static_cast<long long>(std::floor(p.z() / cell)));
  }
  template <class F>
  void near(const Vec3& p, double r, F&& f) const {
    const int s = static_cast<int>(std::ceil(r / cell));
    const long long cx = static_cast<long long>(std::floor(p.x() / cell)), cy = static_cast<long long>(std::floor(p.y() / cell)),
                    cz = static_cast<long long>(std::floor(p.z() / cell));
    for (long long x = cx - s; x <= cx + s; ++x)
      for (long long y = cy - s; y <= cy + s; ++y)
        for (long long z = cz - s; z <= cz + s; ++z)
          if (auto it = cells.find(key(x, y, z)); it != cells.end())
            for (int i : it->second) f(i);
  }
};

struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(int n) : parent(static_cast<std::size_t>(n)) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int x) {
    while (parent[static_cast<std::size_t>(x)] != x) x = parent[static_cast<std::size_t>(x)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(x)])];
    return x;
  }
  bool unite(int a, int b) {
    a = find(a);
    b = find(b);
    if (a == b) return false;
    parent[static_cast<std::size_t>(std::max(a, b))] = std::min(a, b);
    return true;
  }
};

// ---------------------------------------------------------------- per-view analysis
struct ViewData {
  std::vector<RowSample> samples;
  long long sls = 0, kept = 0, unique = 0, free = 0;
};

ViewData analyse_view(const TriMesh& shape, const OrthoCamera& cam, int view, const AccurateSkeletonOptions& o) {
  // Coverage and Phi from every crossing depth: layers closer in depth than phi_merge_px
  // pixels count as one sheet (see the header).
  const std::vector<std::vector<float>> layers = render::render_depth_layers(shape, cam);
  render::RasterBuffers buf;
  buf.coverage = render::MaskImage(cam.width, cam.height, 0);
  buf.layers = render::LayerImage(cam.width, cam.height, 0);
  const float merge = static_cast<float>(o.phi_merge_px * cam.pixel_size);
  for (std::size_t i = 0; i < layers.size(); ++i) {
    const std::vector<float>& d = layers[i];
    if (d.empty()) continue;
    buf.coverage.pixels[i] = 1;
    int sheets = 1;
    for (std::size_t k = 1; k < d.size(); ++k) sheets += (d[k] - d[k - 1] > merge) ? 1 : 0;
    buf.layers.pixels[i] = static_cast<std::uint16_t>(std::min(sheets, 65535));
  }
  const ContourSymmetry sym = contour_symmetry(buf.coverage, buf.layers, o.symmetry);
  ViewData out;
  out.sls = static_cast<long long>(sym.points.size());
  out.kept = static_cast<long long>(sym.count_kept());
  for (const SymmetryPoint& p : sym.points) {
    out.unique += p.unique ? 1 : 0;
    out.free += p.occlusion_free ? 1 : 0;
  }
  out.samples = row_samples(sym, view, cam.height, o.rows);
  return out;
}

// ---------------------------------------------------------------- back-projection
struct CloudPoint {
  Vec3 x;
  double radius;
  int row;
  std::vector<int> obs;  // sample indices
};

// Solves one bundle; removes the worst observation while the residual is too large.
bool solve_bundle(std::vector<int>& obs, const std::vector<RowSample>& samples, const std::vector<OrthoCamera>& cams,
                  const AccurateSkeletonOptions& o, int min_obs, Vec3& x) {
  while (static_cast<int>(obs.size()) >= min_obs) {
    std::vector<Vec3> origins, dirs;
    for (int id : obs) {
      const RowSample& s = samples[static_cast<std::size_t>(id)];
      const OrthoCamera& c = cams[static_cast<std::size_t>(s.view)];
      origins.push_back(c.unproject(s.column, s.row + 0.5, 0.0));
      dirs.push_back(c.view_direction());
    }
    x = intersect_rays(origins, dirs);
    double worst = -1.0;
    std::size_t worst_i = 0;
    for (std::size_t i = 0; i < obs.size(); ++i) {
      const RowSample& s = samples[static_cast<std::size_t>(obs[i])];
      const double r = std::abs(cams[static_cast<std::size_t>(s.view)].project(x).x() - s.column);
      if (r > worst) {
        worst = r;
        worst_i = i;
      }
    }
    if (worst <= o.max_residual_px) return true;
    obs.erase(obs.begin() + static_cast<std::ptrdiff_t>(worst_i));
  }
  return false;
}

double view_span_deg(const std::vector<int>& obs, const std::vector<RowSample>& samples, double step_deg) {
  int lo = 1 << 30, hi = -1;
  for (int id : obs) {
    lo = std::min(lo, samples[static_cast<std::size_t>(id)].view);
    hi = std::max(hi, samples[static_cast<std::size_t>(id)].view);
  }
  return (hi - lo) * step_deg;
}

std::vector<CloudPoint> back_project(const std::vector<RowSample>& samples, const std::vector<OrthoCamera>& cams,
                                     const AccurateSkeletonOptions& o, double pixel, int* n_bundles) {
  MatchingOptions mo = o.matching;
  std::vector<Bundle> bundles = match_bundles(samples, mo);
  if (n_bundles) *n_bundles += static_cast<int>(bundles.size());
  std::vector<CloudPoint> pts;
  for (Bundle& b : bundles) {
    Vec3 x;
    if (!solve_bundle(b, samples, cams, o, mo.min_observations, x)) continue;
    pts.push_back({x, 0.0, samples[static_cast<std::size_t>(b.front())].row, b});
  }
  // Second pass (§5.2.2): bundles of one row with nearly the same 3D point and disjoint views.
  std::map<int, std::vector<int>> by_row;
  for (int i = 0; i < static_cast<int>(pts.size()); ++i) by_row[pts[static_cast<std::size_t>(i)].row].push_back(i);
  std::vector<char> alive(pts.size(), 1);
  for (auto& [row, ids] : by_row) {
    for (std::size_t a = 0; a < ids.size(); ++a) {
      const int ia = ids[a];
      if (!alive[static_cast<std::size_t>(ia)]) continue;
      for (std::size_t b = a + 1; b < ids.size(); ++b) {
        const int ib = ids[b];
        if (!alive[static_cast<std::size_t>(ib)]) continue;
        CloudPoint& A = pts[static_cast<std::size_t>(ia)];
        const CloudPoint& B = pts[static_cast<std::size_t>(ib)];
        if ((A.x - B.x).norm() > o.merge_px * pixel) continue;
        std::vector<int> views;
        for (int id : A.obs) views.push_back(samples[static_cast<std::size_t>(id)].view);
        bool disjoint = true;
        for (int id : B.obs)
          if (std::find(views.begin(), views.end(), samples[static_cast<std::size_t>(id)].view) != views.end()) disjoint = false;
        if (!disjoint) continue;
        std::vector<int> obs = A.obs;
        obs.insert(obs.end(), B.obs.begin(), B.obs.end());
        const std::size_t before = obs.size();
        Vec3 x;
        if (!solve_bundle(obs, samples, cams, o, mo.min_observations, x) || obs.size() + 2 < before) continue;
        A.x = x;
        A.obs = std::move(obs);
        alive[static_cast<std::size_t>(ib)] = 0;
      }
    }
  }
  std::vector<CloudPoint> out;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (!alive[i]) continue;
    CloudPoint& p = pts[i];
    if (view_span_deg(p.obs, samples, o.step_deg) + 1e-9 < o.min_span_deg) continue;
    double t = std::numeric_limits<double>::infinity();
    for (int id : p.obs) t = std::min(t, samples[static_cast<std::size_t>(id)].thickness_px);
    // DT runs between pixel centres: the boundary is half a pixel nearer than the first
    // background centre.
    p.radius = std::max(0.5, t - 0.5) * pixel;
    out.push_back(std::move(p));
  }
  return out;
}

// Fraction of `now` farther than `r` (scaled by thickness) from every point of `before`.
double new_fraction(const std::vector<CloudPoint>& before, const std::vector<CloudPoint>& now, double pixel) {
  if (now.empty()) return 0.0;
  if (before.empty()) return 1.0;
  Eigen::MatrixX3d P(static_cast<Eigen::Index>(before.size()), 3);
  for (std::size_t i = 0; i < before.size(); ++i) P.row(static_cast<Eigen::Index>(i)) = before[i].x.transpose();
  const PointGrid grid(P, 4.0 * pixel);
  int fresh = 0;
  for (const CloudPoint& q : now) {
    const double r = std::max(3.0 * pixel, 0.5 * q.radius);
    bool found = false;
    grid.near(q.x, r, [&](int i) {
      if (!found && (P.row(i).transpose() - q.x).norm() <= r) found = true;
    });
    if (!found) ++fresh;
  }
  return static_cast<double>(fresh) / static_cast<double>(now.size());
}

Eigen::Matrix3d pca_axes(const TriMesh& m, Vec3& centroid) {
  // Area-weighted covariance of the surface (triangle centroids).
  double area = 0.0;
  centroid.setZero();
  std::vector<std::pair<Vec3, double>> c;
  for (int f = 0; f < m.n_faces(); ++f) {
    const Vec3 a = m.vertex(m.F(f, 0)), b = m.vertex(m.F(f, 1)), d = m.vertex(m.F(f, 2));
    const double w = 0.5 * (b - a).cross(d - a).norm();
    c.emplace_back((a + b + d) / 3.0, w);
    centroid += w * c.back().first;
    area += w;
  }
  if (area <= 0.0) throw InvalidInputError("accurate skeleton: the mesh has zero area");
  centroid /= area;
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  for (const auto& [p, w] : c) C += w * (p - centroid) * (p - centroid).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(C);
  Eigen::Matrix3d axes;  // columns: principal axes, largest first
  for (int k = 0; k < 3; ++k) axes.col(k) = es.eigenvectors().col(2 - k);
  return axes;
}

// ---------------------------------------------------------------- curves (§5.2.5)
void mls_project(Eigen::MatrixX3d& P, double h, int iterations) {
  for (int it = 0; it < iterations; ++it) {
    const PointGrid grid(P, h);
    Eigen::MatrixX3d Q = P;
    tbb::parallel_for(0, static_cast<int>(P.rows()), [&](int i) {
      const Vec3 p = P.row(i).transpose();
      Vec3 mean = Vec3::Zero();
      double sw = 0.0;
      std::vector<std::pair<Vec3, double>> nb;
      grid.near(p, h, [&](int j) {
        const Vec3 q = P.row(j).transpose();
        const double d2 = (q - p).squaredNorm();
        if (d2 > h * h) return;
        const double w = std::exp(-4.0 * d2 / (h * h));
        nb.emplace_back(q, w);
        mean += w * q;
        sw += w;
      });
      if (nb.size() < 3) return;
      mean /= sw;
      Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
      for (const auto& [q, w] : nb) C += w * (q - mean) * (q - mean).transpose();
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(C);
      const Vec3 dir = es.eigenvectors().col(2);
      Q.row(i) = (mean + dir * dir.dot(p - mean)).transpose();
    });
    P = Q;
  }
}

}  // namespace

SkeletonGraph curves_from_cloud(const Eigen::MatrixX3d& points, const Eigen::VectorXd& radius, double pixel,
                                const AccurateSkeletonOptions& o, AccurateSkeletonStats* stats) {
  SkeletonGraph g;
  g.nodes.resize(0, 3);
  g.radius.resize(0);
  if (points.rows() == 0) return g;
  Eigen::MatrixX3d P = points;
  mls_project(P, o.mls_radius_px * pixel, o.mls_iterations);

  std::vector<double> rs(radius.data(), radius.data() + radius.size());
  std::nth_element(rs.begin(), rs.begin() + static_cast<std::ptrdiff_t>(rs.size() / 2), rs.end());
  const double r_med = std::max(rs[rs.size() / 2], pixel);
  const double spacing = std::max(2.0 * pixel, o.node_spacing * r_med);

  // Cluster into nodes (grid cells of size `spacing`).
  std::unordered_map<long long, int> cell_node;
  std::vector<int> node_of(static_cast<std::size_t>(P.rows()));
  std::vector<Vec3> sum;
  std::vector<double> rsum;
  std::vector<int> count;
  {
    const PointGrid keyer(Eigen::MatrixX3d(0, 3), spacing);
    for (int i = 0; i < P.rows(); ++i) {
      const long long k = keyer.key_of(P.row(i).transpose());
      auto [it, inserted] = cell_node.try_emplace(k, static_cast<int>(sum.size()));
      if (inserted) {
        sum.emplace_back(Vec3::Zero());
        rsum.push_back(0.0);
        count.push_back(0);
      }
      const int n = it->second;
      node_of[static_cast<std::size_t>(i)] = n;
      sum[static_cast<std::size_t>(n)] += P.row(i).transpose();
      rsum[static_cast<std::size_t>(n)] += radius(i);
      ++count[static_cast<std::size_t>(n)];
    }
  }
  const int N = static_cast<int>(sum.size());
  std::vector<Vec3> X(static_cast<std::size_t>(N));
  std::vector<double> R(static_cast<std::size_t>(N));
  for (int n = 0; n < N; ++n) {
    X[static_cast<std::size_t>(n)] = sum[static_cast<std::size_t>(n)] / count[static_cast<std::size_t>(n)];
    R[static_cast<std::size_t>(n)] = rsum[static_cast<std::size_t>(n)] / count[static_cast<std::size_t>(n)];
  }
  // Links between nodes whose points touch.
  const double link = std::max(o.link_px * pixel, 0.75 * spacing);
  std::map<std::pair<int, int>, double> links;
  {
    const PointGrid grid(P, link);
    for (int i = 0; i < P.rows(); ++i)
      grid.near(P.row(i).transpose(), link, [&](int j) {
        const int a = node_of[static_cast<std::size_t>(i)], b = node_of[static_cast<std::size_t>(j)];
        if (a >= b) return;
        if ((P.row(i) - P.row(j)).norm() > link) return;
        links[{a, b}] = (X[static_cast<std::size_t>(a)] - X[static_cast<std::size_t>(b)]).norm();
      });
  }
  struct E {
    double len;
    int a, b;
  };
  std::vector<E> edges;
  for (const auto& [ab, len] : links) edges.push_back({len, ab.first, ab.second});
  std::sort(edges.begin(), edges.end(), [](const E& x, const E& y) {
    return x.len < y.len || (x.len == y.len && (x.a < y.a || (x.a == y.a && x.b < y.b)));
  });
  // Spanning forest.
  std::vector<std::vector<std::pair<int, double>>> adj(static_cast<std::size_t>(N));
  UnionFind uf(N);
  std::vector<E> rest;
  for (const E& e : edges) {
    if (uf.unite(e.a, e.b)) {
      adj[static_cast<std::size_t>(e.a)].emplace_back(e.b, e.len);
      adj[static_cast<std::size_t>(e.b)].emplace_back(e.a, e.len);
    } else {
      rest.push_back(e);
    }
  }
  // Loops: a link is put back when the graph path between its ends is longer than
  // loop_length x thickness (the cycle goes around a hole, not across a tube).
  const auto graph_distance_exceeds = [&](int s, int t, double limit) {
    std::unordered_map<int, double> dist;
    using QE = std::pair<double, int>;
    std::priority_queue<QE, std::vector<QE>, std::greater<>> q;
    dist[s] = 0.0;
    q.emplace(0.0, s);
    while (!q.empty()) {
      auto [d, u] = q.top();
      q.pop();
      if (d > dist[u]) continue;
      if (u == t) return false;
      for (auto [v, w] : adj[static_cast<std::size_t>(u)]) {
        const double nd = d + w;
        if (nd > limit) continue;
        auto it = dist.find(v);
        if (it == dist.end() || nd < it->second) {
          dist[v] = nd;
          q.emplace(nd, v);
        }
      }
    }
    return true;
  };
  int loops = 0;
  for (const E& e : rest) {
    const double limit = o.loop_length * std::max(R[static_cast<std::size_t>(e.a)], R[static_cast<std::size_t>(e.b)]);
    if (graph_distance_exceeds(e.a, e.b, limit)) {
      adj[static_cast<std::size_t>(e.a)].emplace_back(e.b, e.len);
      adj[static_cast<std::size_t>(e.b)].emplace_back(e.a, e.len);
      ++loops;
    }
  }
  std::vector<char> alive(static_cast<std::size_t>(N), 1);
  const auto degree = [&](int u) {
    int d = 0;
    for (auto [v, w] : adj[static_cast<std::size_t>(u)]) d += alive[static_cast<std::size_t>(v)] ? 1 : 0;
    return d;
  };
  // Prune short leaf branches (leaf -> first joint), repeatedly.
  int pruned = 0;
  for (bool changed = true; changed;) {
    changed = false;
    for (int s = 0; s < N; ++s) {
      if (!alive[static_cast<std::size_t>(s)] || degree(s) != 1) continue;
      std::vector<int> path{s};
      double len = 0.0;
      int prev = -1, cur = s;
      while (true) {
        int nxt = -1;
        double w = 0.0;
        for (auto [v, ww] : adj[static_cast<std::size_t>(cur)])
          if (alive[static_cast<std::size_t>(v)] && v != prev) {
            nxt = v;
            w = ww;
            break;
          }
        if (nxt < 0) break;
        len += w;
        if (degree(nxt) >= 3) {
          if (len < o.prune_length * R[static_cast<std::size_t>(nxt)]) {
            for (int u : path) alive[static_cast<std::size_t>(u)] = 0;
            ++pruned;
            changed = true;
          }
          break;
        }
        if (degree(nxt) == 1) break;  // an isolated chain: keep it
        path.push_back(nxt);
        prev = cur;
        cur = nxt;
      }
    }
  }
  // Occlusion gaps: two leaves facing each other closer than gap_length x thickness are
  // joined by a curve fitted to both branch ends.
  int gaps = 0;
  {
    const auto alive_nb = [&](int u) {
      std::vector<int> v;
      for (auto [w, len] : adj[static_cast<std::size_t>(u)])
        if (alive[static_cast<std::size_t>(w)]) v.push_back(w);
      return v;
    };
    struct Leaf {
      int node;
      Vec3 tangent;  // pointing out of the branch
      std::vector<int> path;    // nodes from the leaf back into the branch
      std::vector<double> arc;  // their arclength from the leaf
    };
    std::vector<Leaf> leaves;
    for (int u = 0; u < N; ++u) {
      if (!alive[static_cast<std::size_t>(u)] || degree(u) != 1) continue;
      // Walk back 3 thicknesses; the facing test uses the chord direction, the gap curve
      // the nodes walked (see below).
      std::vector<int> path{u};
      std::vector<double> arc{0.0};
      int prev = u, cur = u;
      while (arc.back() < 3.0 * R[static_cast<std::size_t>(u)]) {
        int nxt = -1;
        for (int w : alive_nb(cur))
          if (w != prev) nxt = w;
        if (nxt < 0) break;
        arc.push_back(arc.back() + (X[static_cast<std::size_t>(nxt)] - X[static_cast<std::size_t>(cur)]).norm());
        path.push_back(nxt);
        prev = cur;
        cur = nxt;
        if (degree(cur) != 2) break;
      }
      if (path.size() < 3) continue;
      leaves.push_back({u, (X[static_cast<std::size_t>(u)] - X[static_cast<std::size_t>(path.back())]).normalized(), path, arc});
    }
    struct Cand {
      double d;
      int i, j;
    };
    std::vector<Cand> cand;
    for (int i = 0; i < static_cast<int>(leaves.size()); ++i)
      for (int j = i + 1; j < static_cast<int>(leaves.size()); ++j) {
        const Leaf &A = leaves[static_cast<std::size_t>(i)], &B = leaves[static_cast<std::size_t>(j)];
        const Vec3 ab = X[static_cast<std::size_t>(B.node)] - X[static_cast<std::size_t>(A.node)];
        const double d = ab.norm();
        const double reach = o.gap_length * std::max(R[static_cast<std::size_t>(A.node)], R[static_cast<std::size_t>(B.node)]);
        if (d > reach || d <= 0.0) continue;
        const Vec3 c = ab / d;
        if (A.tangent.dot(c) < 0.5 || -B.tangent.dot(c) < 0.5) continue;
        cand.push_back({d, i, j});
      }
    std::sort(cand.begin(), cand.end(), [](const Cand& x, const Cand& y) { return x.d < y.d; });
    std::vector<char> used(leaves.size(), 0);
    for (const Cand& c : cand) {
      if (used[static_cast<std::size_t>(c.i)] || used[static_cast<std::size_t>(c.j)]) continue;
      used[static_cast<std::size_t>(c.i)] = used[static_cast<std::size_t>(c.j)] = 1;
      const Leaf &A = leaves[static_cast<std::size_t>(c.i)], &B = leaves[static_cast<std::size_t>(c.j)];
      // Gap curve: one cubic per coordinate, least squares over both branch ends
      // parametrised by arclength (A's end at s <= 0, B's at s >= d): an interpolation across
      // the gap, not an extrapolation from one side.
      Eigen::MatrixXd M(static_cast<Eigen::Index>(A.path.size() + B.path.size()), 4);
      Eigen::MatrixXd Y(M.rows(), 3);
      Eigen::Index row = 0;
      const auto add = [&](double sv, const Vec3& x) {
        const double u = sv / c.d;
        M.row(row) << 1.0, u, u * u, u * u * u;
        Y.row(row++) = x.transpose();
      };
      for (std::size_t k = 0; k < A.path.size(); ++k) add(-A.arc[k], X[static_cast<std::size_t>(A.path[k])]);
      for (std::size_t k = 0; k < B.path.size(); ++k) add(c.d + B.arc[k], X[static_cast<std::size_t>(B.path[k])]);
      const Eigen::MatrixXd coef = (M.transpose() * M).ldlt().solve(M.transpose() * Y);
      const double r0 = R[static_cast<std::size_t>(A.node)], r1 = R[static_cast<std::size_t>(B.node)];
      const int pieces = std::max(1, static_cast<int>(std::ceil(c.d / spacing)));
      int last = A.node;
      for (int k = 1; k < pieces; ++k) {
        const double t = static_cast<double>(k) / pieces;
        const Vec3 q = (coef.row(0) + t * coef.row(1) + t * t * coef.row(2) + t * t * t * coef.row(3)).transpose();
        X.push_back(q);
        R.push_back((1 - t) * r0 + t * r1);
        adj.emplace_back();
        alive.push_back(1);
        const int id_new = static_cast<int>(X.size()) - 1;
        const double len = (q - X[static_cast<std::size_t>(last)]).norm();
        adj[static_cast<std::size_t>(last)].emplace_back(id_new, len);
        adj[static_cast<std::size_t>(id_new)].emplace_back(last, len);
        last = id_new;
      }
      const double len = (X[static_cast<std::size_t>(B.node)] - X[static_cast<std::size_t>(last)]).norm();
      adj[static_cast<std::size_t>(last)].emplace_back(B.node, len);
      adj[static_cast<std::size_t>(B.node)].emplace_back(last, len);
      ++gaps;
    }
  }
  // Remaining components: tiny ones dropped, the others joined by straight bridges.
  // Components with a tiny extent are noise.
  {
    UnionFind cu(static_cast<int>(X.size()));
    for (int u = 0; u < static_cast<int>(X.size()); ++u)
      for (auto [v, w] : adj[static_cast<std::size_t>(u)]) cu.unite(u, v);
    std::map<int, std::vector<int>> comp;
    for (int u = 0; u < static_cast<int>(X.size()); ++u)
      if (alive[static_cast<std::size_t>(u)]) comp[cu.find(u)].push_back(u);
    for (const auto& [root, members] : comp) {
      double ext = 0.0, rm = 0.0;
      for (int u : members) {
        ext = std::max(ext, (X[static_cast<std::size_t>(u)] - X[static_cast<std::size_t>(members[0])]).norm());
        rm = std::max(rm, R[static_cast<std::size_t>(u)]);
      }
      if (members.size() < 3 || ext < 2.0 * rm)
        for (int u : members) alive[static_cast<std::size_t>(u)] = 0;
    }
  }
  // Bridges between components (nearest node pairs first, Kruskal on components).
  int bridges = 0;
  {
    UnionFind cu(static_cast<int>(X.size()));
    for (int u = 0; u < static_cast<int>(X.size()); ++u)
      for (auto [v, w] : adj[static_cast<std::size_t>(u)]) cu.unite(u, v);
    double rmax = *std::max_element(R.begin(), R.end());
    const double reach = o.bridge_length * rmax;
    Eigen::MatrixX3d XN(static_cast<Eigen::Index>(X.size()), 3);
    for (int n = 0; n < static_cast<int>(X.size()); ++n) XN.row(n) = X[static_cast<std::size_t>(n)].transpose();
    const PointGrid grid(XN, std::max(reach, pixel));
    std::vector<E> cand;
    for (int u = 0; u < static_cast<int>(X.size()); ++u)
      grid.near(X[static_cast<std::size_t>(u)], reach, [&](int v) {
        if (v <= u || !alive[static_cast<std::size_t>(u)] || !alive[static_cast<std::size_t>(v)] || cu.find(u) == cu.find(v)) return;
        const double d = (X[static_cast<std::size_t>(u)] - X[static_cast<std::size_t>(v)]).norm();
        const double lim = o.bridge_length * std::max(R[static_cast<std::size_t>(u)], R[static_cast<std::size_t>(v)]);
        if (d <= lim) cand.push_back({d, u, v});
      });
    std::sort(cand.begin(), cand.end(), [](const E& x, const E& y) { return x.len < y.len; });
    for (const E& e : cand)
      if (cu.unite(e.a, e.b)) {
        adj[static_cast<std::size_t>(e.a)].emplace_back(e.b, e.len);
        adj[static_cast<std::size_t>(e.b)].emplace_back(e.a, e.len);
        ++bridges;
      }
  }
  const int N_all = static_cast<int>(X.size());

  // Output graph, then Taubin smoothing of degree-2 nodes.
  std::vector<int> id(static_cast<std::size_t>(N_all), -1);
  int n_out = 0;
  for (int u = 0; u < N_all; ++u)
    if (alive[static_cast<std::size_t>(u)]) id[static_cast<std::size_t>(u)] = n_out++;
  g.nodes.resize(n_out, 3);
  g.radius.resize(n_out);
  for (int u = 0; u < N_all; ++u)
    if (id[static_cast<std::size_t>(u)] >= 0) {
      g.nodes.row(id[static_cast<std::size_t>(u)]) = X[static_cast<std::size_t>(u)].transpose();
      g.radius(id[static_cast<std::size_t>(u)]) = R[static_cast<std::size_t>(u)];
      for (auto [v, w] : adj[static_cast<std::size_t>(u)])
        if (v > u && id[static_cast<std::size_t>(v)] >= 0) g.edges.push_back({id[static_cast<std::size_t>(u)], id[static_cast<std::size_t>(v)]});
    }
  g = canonical(g);
  {
    const std::vector<std::vector<int>> nb = adjacency(g);
    const auto step = [&](double lambda) {
      Eigen::MatrixX3d Y = g.nodes;
      for (int u = 0; u < g.n_nodes(); ++u) {
        if (nb[static_cast<std::size_t>(u)].size() != 2) continue;
        const Vec3 m = 0.5 * (g.node(nb[static_cast<std::size_t>(u)][0]) + g.node(nb[static_cast<std::size_t>(u)][1]));
        Y.row(u) += lambda * (m - g.node(u)).transpose();
      }
      g.nodes = Y;
    };
    for (int it = 0; it < o.smoothing_iterations; ++it) {
      step(0.5);
      step(-0.53);
    }
  }
  if (stats) {
    stats->loops_closed = loops;
    stats->pruned_branches = pruned;
    stats->bridges = bridges;
    stats->gaps_closed = gaps;
  }
  return g;
}

AccurateSkeletonResult compute_accurate_skeleton(const TriMesh& shape, const AccurateSkeletonOptions& o,
                                                 const ProgressCallback& progress) {
  o.validate();
  if (shape.n_vertices() == 0) throw InvalidInputError("accurate skeleton: empty mesh");
  if (shape.n_faces() == 0)
    throw InvalidInputError("accurate skeleton: needs a surface (Phi of §5.2.1 needs faces; use --method naive for point clouds)");
  AccurateSkeletonResult result;
  Timer timer;
  Vec3 centroid;
  const Eigen::Matrix3d axes = pca_axes(shape, centroid);
  result.times.emplace_back("pca", timer.seconds());

  const int n_views = std::max(1, static_cast<int>(std::floor(o.sweep_deg / o.step_deg + 1e-9)));
  std::vector<CloudPoint> cloud;
  double pixel_ref = 0.0;
  double t_views = 0.0, t_match = 0.0;
  for (int seq = 0; seq < o.sequences; ++seq) {
    const Vec3 e = axes.col(seq);
    // Frame: image covers every projection of the sequence.
    double rho = 0.0, lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (int v = 0; v < shape.n_vertices(); ++v) {
      const Vec3 d = shape.vertex(v) - centroid;
      const double h = d.dot(e);
      lo = std::min(lo, h);
      hi = std::max(hi, h);
      rho = std::max(rho, (d - h * e).norm());
    }
    const Vec3 center = centroid + 0.5 * (lo + hi) * e;
    const double extent = std::max(2.0 * rho, hi - lo);
    const double pixel = extent / (o.resolution * (1.0 - 2.0 * o.margin));
    pixel_ref = std::max(pixel_ref, pixel);
    const std::vector<OrthoCamera> cams = rotation_sequence(e, center, pixel, o.resolution, o.step_deg, n_views);
    AccurateSkeletonOptions so = o;
    so.matching.first_link_px = std::max(so.matching.delta_px, rho / pixel * o.step_deg * M_PI / 180.0 + so.matching.delta_px);
    std::vector<RowSample> samples;
    std::vector<CloudPoint> seq_cloud;
    int used = 0;
    for (int start = 0; start < n_views; start += o.stop_block) {
      Timer tv;
      const int end = std::min(n_views, start + o.stop_block);
      std::vector<ViewData> data(static_cast<std::size_t>(end - start));
      tbb::parallel_for(start, end, [&](int k) {
        data[static_cast<std::size_t>(k - start)] = analyse_view(shape, cams[static_cast<std::size_t>(k)], k, o);
      });
      for (ViewData& d : data) {
        result.stats.symmetry_points += d.sls;
        result.stats.kept_points += d.kept;
        result.stats.unique_points += d.unique;
        result.stats.occlusion_free_points += d.free;
        samples.insert(samples.end(), d.samples.begin(), d.samples.end());
      }
      used = end;
      t_views += tv.seconds();
      Timer tm;
      int nb = 0;
      std::vector<CloudPoint> now = back_project(samples, cams, so, pixel, &nb);
      const double fresh = new_fraction(seq_cloud, now, pixel);
      seq_cloud = std::move(now);
      t_match += tm.seconds();
      report_progress(progress, "views", static_cast<double>(seq * n_views + end) / (o.sequences * n_views));
      const bool enough_span = used * o.step_deg >= 2.0 * o.min_span_deg;
      if (o.stop_rule && enough_span && start > 0 && fresh < o.stop_new_fraction) break;
    }
    {
      int nb = 0;
      back_project(samples, cams, so, pixel, &nb);
      result.stats.bundles += nb;
    }
    result.stats.row_samples += static_cast<long long>(samples.size());
    result.stats.views += used;
    result.stats.views_per_sequence.push_back(used);
    cloud.insert(cloud.end(), seq_cloud.begin(), seq_cloud.end());
  }
  result.times.emplace_back("silhouettes+symmetry", t_views);
  result.times.emplace_back("matching+back-projection", t_match);

  Timer tc;
  result.cloud.resize(static_cast<Eigen::Index>(cloud.size()), 3);
  result.cloud_radius.resize(static_cast<Eigen::Index>(cloud.size()));
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    result.cloud.row(static_cast<Eigen::Index>(i)) = cloud[i].x.transpose();
    result.cloud_radius(static_cast<Eigen::Index>(i)) = cloud[i].radius;
  }
  result.stats.cloud_points = static_cast<int>(cloud.size());
  result.graph = curves_from_cloud(result.cloud, result.cloud_radius, pixel_ref, o, &result.stats);
  result.times.emplace_back("curves", tc.seconds());
  return result;
}

TriMesh maximal_balls(const SkeletonGraph& graph, int levels) {
  // Unit icosphere.
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Vec3> V{{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                      {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  std::vector<Eigen::Vector3i> F{{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                                 {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8},
                                 {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
  for (Vec3& v : V) v.normalize();
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<int, int>, int> mid;
    const auto midpoint = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      if (auto it = mid.find(key); it != mid.end()) return it->second;
      V.push_back((V[static_cast<std::size_t>(a)] + V[static_cast<std::size_t>(b)]).normalized());
      return mid[key] = static_cast<int>(V.size()) - 1;
    };
    std::vector<Eigen::Vector3i> G;
    for (const auto& f : F) {
      const int a = midpoint(f[0], f[1]), b = midpoint(f[1], f[2]), c = midpoint(f[2], f[0]);
      G.emplace_back(f[0], a, c);
      G.emplace_back(f[1], b, a);
      G.emplace_back(f[2], c, b);
      G.emplace_back(a, b, c);
    }
    F = std::move(G);
  }
  int balls = 0;
  for (int i = 0; i < graph.n_nodes(); ++i) balls += graph.radius(i) > 0 ? 1 : 0;
  TriMesh m;
  m.V.resize(static_cast<Eigen::Index>(balls) * static_cast<Eigen::Index>(V.size()), 3);
  m.F.resize(static_cast<Eigen::Index>(balls) * static_cast<Eigen::Index>(F.size()), 3);
  int b = 0;
  for (int i = 0; i < graph.n_nodes(); ++i) {
    if (!(graph.radius(i) > 0)) continue;
    const Eigen::Index v0 = static_cast<Eigen::Index>(b) * static_cast<Eigen::Index>(V.size());
    for (std::size_t k = 0; k < V.size(); ++k)
      m.V.row(v0 + static_cast<Eigen::Index>(k)) = (graph.node(i) + graph.radius(i) * V[k]).transpose();
    for (std::size_t k = 0; k < F.size(); ++k)
      m.F.row(static_cast<Eigen::Index>(b) * static_cast<Eigen::Index>(F.size()) + static_cast<Eigen::Index>(k)) =
          (F[k].array() + static_cast<int>(v0)).matrix().transpose();
    ++b;
  }
  return m;
}

}  // namespace polyskel::skeleton
