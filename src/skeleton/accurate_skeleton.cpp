// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/skeleton/accurate_skeleton.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <fmt/format.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <numeric>
#include <queue>
#include <unordered_map>

#include "detail/accurate_slices.h"
#include "detail/mesh_genus.h"
#include "detail/solid_probe.h"
#include "polyskel/core/error.h"
#include "polyskel/core/union_find.h"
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
  if (!(join_length >= 0.0)) fail("join_length must be >= 0");
  if (!(join_inside_fraction >= 0.0 && join_inside_fraction <= 1.0)) fail("join_inside_fraction must be in [0, 1]");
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

// ---------------------------------------------------------------- per-view analysis
struct ViewData {
  std::vector<RowSample> samples;
  long long sls = 0, kept = 0, unique = 0, free = 0;
};

ViewData analyse_view(const detail::RowSlices& slices, const OrthoCamera& cam, int view, const AccurateSkeletonOptions& o) {
  // Coverage and Phi from the row cross-sections: crossings closer in depth than
  // phi_merge_px pixels count as one sheet (see the header).
  const detail::RowSlices::View buf = slices.render(cam, o.phi_merge_px);
  const ContourSymmetry sym = contour_symmetry(buf.coverage, buf.sheets, o.symmetry);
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

// ---------------------------------------------------------------- rotation sequences
// One sequence: its cameras and the mesh cut by their row planes.
struct Sequence {
  double rho = 0.0;    // largest distance of the shape from the rotation axis
  double pixel = 0.0;  // world size of a pixel
  std::vector<OrthoCamera> cams;
  std::unique_ptr<detail::RowSlices> slices;
};

Sequence make_sequence(const TriMesh& shape, const Vec3& centroid, const Vec3& e, const AccurateSkeletonOptions& o,
                       int n_views) {
  Sequence S;
  // Frame: image covers every projection of the sequence.
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (int v = 0; v < shape.n_vertices(); ++v) {
    const Vec3 d = shape.vertex(v) - centroid;
    const double h = d.dot(e);
    lo = std::min(lo, h);
    hi = std::max(hi, h);
    S.rho = std::max(S.rho, (d - h * e).norm());
  }
  const Vec3 center = centroid + 0.5 * (lo + hi) * e;
  const double extent = std::max(2.0 * S.rho, hi - lo);
  S.pixel = extent / (o.resolution * (1.0 - 2.0 * o.margin));
  S.cams = rotation_sequence(e, center, S.pixel, o.resolution, o.step_deg, n_views);
  S.slices = std::make_unique<detail::RowSlices>(shape, S.cams.front());
  return S;
}

// What one sequence adds: its counts and its back-projected cloud.
struct SequenceRun {
  AccurateSkeletonStats stats;
  std::vector<CloudPoint> cloud;
  double t_views = 0.0, t_match = 0.0;
};

// Progress over all views, reported by the sequences running in parallel (one at a time).
class ViewProgress {
 public:
  ViewProgress(const ProgressCallback& callback, int total) : callback_(callback), total_(total) {}
  void add(int views) {
    const std::lock_guard<std::mutex> lock(mutex_);
    done_ += views;
    report_progress(callback_, "views", static_cast<double>(done_) / total_);
  }

 private:
  const ProgressCallback& callback_;
  int total_ = 1;
  int done_ = 0;
  std::mutex mutex_;
};

// The views of one sequence in blocks of `stop_block` (a block's views in parallel), the
// cloud back-projected after each block, until the stop rule says a block added nothing new.
SequenceRun run_sequence(const Sequence& S, int n_views, const AccurateSkeletonOptions& o, ViewProgress& progress) {
  SequenceRun run;
  AccurateSkeletonOptions so = o;
  so.matching.first_link_px =
      std::max(so.matching.delta_px, S.rho / S.pixel * o.step_deg * M_PI / 180.0 + so.matching.delta_px);
  std::vector<RowSample> samples;
  int used = 0, bundles = 0;
  for (int start = 0; start < n_views; start += o.stop_block) {
    Timer tv;
    const int end = std::min(n_views, start + o.stop_block);
    std::vector<ViewData> data(static_cast<std::size_t>(end - start));
    tbb::parallel_for(start, end, [&](int k) {
      data[static_cast<std::size_t>(k - start)] = analyse_view(*S.slices, S.cams[static_cast<std::size_t>(k)], k, o);
    });
    for (ViewData& d : data) {
      run.stats.symmetry_points += d.sls;
      run.stats.kept_points += d.kept;
      run.stats.unique_points += d.unique;
      run.stats.occlusion_free_points += d.free;
      samples.insert(samples.end(), d.samples.begin(), d.samples.end());
    }
    run.t_views += tv.seconds();
    Timer tm;
    bundles = 0;  // of the samples so far: the last block's count is the sequence's
    std::vector<CloudPoint> now = back_project(samples, S.cams, so, S.pixel, &bundles);
    const double fresh = new_fraction(run.cloud, now, S.pixel);
    run.cloud = std::move(now);
    run.t_match += tm.seconds();
    progress.add(end - used);
    used = end;
    const bool enough_span = used * o.step_deg >= 2.0 * o.min_span_deg;
    if (o.stop_rule && enough_span && start > 0 && fresh < o.stop_new_fraction) break;
  }
  run.stats.bundles = bundles;
  run.stats.row_samples = static_cast<long long>(samples.size());
  run.stats.views = used;
  return run;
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


// ---------------------------------------------------------------- curve graph (§5.2.5)
struct E {
  double len;
  int a, b;
};
// Shortest first; ties by node indices (deterministic).
bool shorter(const E& x, const E& y) {
  return x.len < y.len || (x.len == y.len && (x.a < y.a || (x.a == y.a && x.b < y.b)));
}

// Nodes with positions and thickness, weighted adjacency, and the nodes still in use.
struct WorkGraph {
  std::vector<Vec3> X;
  std::vector<double> R;
  std::vector<std::vector<std::pair<int, double>>> adj;
  std::vector<char> alive;

  [[nodiscard]] int size() const { return static_cast<int>(X.size()); }
  [[nodiscard]] const Vec3& x(int u) const { return X[static_cast<std::size_t>(u)]; }
  [[nodiscard]] double r(int u) const { return R[static_cast<std::size_t>(u)]; }
  [[nodiscard]] bool live(int u) const { return alive[static_cast<std::size_t>(u)] != 0; }
  [[nodiscard]] int degree(int u) const {
    int d = 0;
    for (auto [v, len] : adj[static_cast<std::size_t>(u)]) d += live(v) ? 1 : 0;
    return d;
  }
  [[nodiscard]] std::vector<int> neighbours(int u) const {
    std::vector<int> out;
    for (auto [v, len] : adj[static_cast<std::size_t>(u)])
      if (live(v)) out.push_back(v);
    return out;
  }
  void link(int a, int b) {
    const double len = (x(a) - x(b)).norm();
    adj[static_cast<std::size_t>(a)].emplace_back(b, len);
    adj[static_cast<std::size_t>(b)].emplace_back(a, len);
  }
  int add_node(const Vec3& p, double radius) {
    X.push_back(p);
    R.push_back(radius);
    adj.emplace_back();
    alive.push_back(1);
    return size() - 1;
  }
  // Links a to b through the given interior points (new nodes).
  void add_chain(int a, const std::vector<Vec3>& interior, int b) {
    const double r0 = r(a), r1 = r(b);
    int last = a;
    for (std::size_t k = 0; k < interior.size(); ++k) {
      const double t = static_cast<double>(k + 1) / static_cast<double>(interior.size() + 1);
      const int id = add_node(interior[k], (1 - t) * r0 + t * r1);
      link(last, id);
      last = id;
    }
    link(last, b);
  }
  // True when a path of live nodes from s to t is shorter than `limit`.
  [[nodiscard]] bool path_shorter_than(int s, int t, double limit) const {
    std::unordered_map<int, double> dist;
    using QE = std::pair<double, int>;
    std::priority_queue<QE, std::vector<QE>, std::greater<>> q;
    dist[s] = 0.0;
    q.emplace(0.0, s);
    while (!q.empty()) {
      auto [d, u] = q.top();
      q.pop();
      if (d > dist[u]) continue;
      if (u == t) return true;
      for (auto [v, len] : adj[static_cast<std::size_t>(u)]) {
        const double nd = d + len;
        if (!live(v) || nd > limit) continue;
        auto it = dist.find(v);
        if (it == dist.end() || nd < it->second) {
          dist[v] = nd;
          q.emplace(nd, v);
        }
      }
    }
    return false;
  }
  // Component label per node (live nodes only; -1 for the others).
  [[nodiscard]] std::vector<int> components(int* count = nullptr) const {
    UnionFind cu(size());
    for (int u = 0; u < size(); ++u)
      if (live(u))
        for (auto [v, len] : adj[static_cast<std::size_t>(u)])
          if (live(v)) cu.unite(u, v);
    std::vector<int> label(static_cast<std::size_t>(size()), -1);
    std::unordered_map<int, int> ids;
    for (int u = 0; u < size(); ++u)
      if (live(u)) label[static_cast<std::size_t>(u)] = ids.try_emplace(cu.find(u), static_cast<int>(ids.size())).first->second;
    if (count) *count = static_cast<int>(ids.size());
    return label;
  }
  // First Betti number E - V + C of the live graph.
  [[nodiscard]] int cycle_rank() const {
    int c = 0, v = 0;
    long long e2 = 0;
    static_cast<void>(components(&c));
    for (int u = 0; u < size(); ++u)
      if (live(u)) {
        ++v;
        e2 += degree(u);
      }
    return static_cast<int>(e2 / 2) - v + c;
  }
};

// The number of loops the shape allows (its genus), when known.
struct ShapeBudget {
  int max_loops = -1;
  [[nodiscard]] bool allows_loop(const WorkGraph& w) const { return max_loops < 0 || w.cycle_rank() < max_loops; }
};

// Prunes leaf branches (leaf -> first joint) shorter than prune_length x the joint's
// thickness, repeatedly. Returns the number pruned.
int prune_short_branches(WorkGraph& w, double prune_length) {
  int pruned = 0;
  for (bool changed = true; changed;) {
    changed = false;
    for (int s = 0; s < w.size(); ++s) {
      if (!w.live(s) || w.degree(s) != 1) continue;
      std::vector<int> path{s};
      double len = 0.0;
      int prev = -1, cur = s;
      while (true) {
        int nxt = -1;
        double step = 0.0;
        for (auto [v, l] : w.adj[static_cast<std::size_t>(cur)])
          if (w.live(v) && v != prev) {
            nxt = v;
            step = l;
            break;
          }
        if (nxt < 0) break;
        len += step;
        if (w.degree(nxt) >= 3) {
          if (len < prune_length * w.r(nxt)) {
            for (int u : path) w.alive[static_cast<std::size_t>(u)] = 0;
            ++pruned;
            changed = true;
          }
          break;
        }
        if (w.degree(nxt) == 1) break;  // an isolated chain: keep it
        path.push_back(nxt);
        prev = cur;
        cur = nxt;
      }
    }
  }
  return pruned;
}

// Components with fewer than 3 nodes or an extent below twice their thickness are noise,
// except the largest one (a compact shape, e.g. a fist, has a skeleton shorter than its
// thickness).
void drop_tiny_components(WorkGraph& w) {
  const std::vector<int> label = w.components();
  std::map<int, std::vector<int>> comp;
  for (int u = 0; u < w.size(); ++u)
    if (label[static_cast<std::size_t>(u)] >= 0) comp[label[static_cast<std::size_t>(u)]].push_back(u);
  std::size_t largest = 0;
  for (const auto& [c, members] : comp) largest = std::max(largest, members.size());
  bool kept_largest = false;
  for (const auto& [c, members] : comp) {
    if (!kept_largest && members.size() == largest) {
      kept_largest = true;
      continue;
    }
    double ext = 0.0, rm = 0.0;
    for (int u : members) {
      ext = std::max(ext, (w.x(u) - w.x(members[0])).norm());
      rm = std::max(rm, w.r(u));
    }
    if (members.size() < 3 || ext < 2.0 * rm)
      for (int u : members) w.alive[static_cast<std::size_t>(u)] = 0;
  }
}

// A leaf with the branch behind it: the nodes walked back over 3 thicknesses.
struct Leaf {
  int node;
  Vec3 tangent;             // pointing out of the branch
  std::vector<int> path;    // nodes from the leaf back into the branch
  std::vector<double> arc;  // their arclength from the leaf
};

std::vector<Leaf> find_leaves(const WorkGraph& w) {
  std::vector<Leaf> leaves;
  for (int u = 0; u < w.size(); ++u) {
    if (!w.live(u) || w.degree(u) != 1) continue;
    std::vector<int> path{u};
    std::vector<double> arc{0.0};
    int prev = u, cur = u;
    while (arc.back() < 3.0 * w.r(u)) {
      int nxt = -1;
      for (int v : w.neighbours(cur))
        if (v != prev) nxt = v;
      if (nxt < 0) break;
      arc.push_back(arc.back() + (w.x(nxt) - w.x(cur)).norm());
      path.push_back(nxt);
      prev = cur;
      cur = nxt;
      if (w.degree(cur) != 2) break;
    }
    if (path.size() < 3) continue;
    leaves.push_back({u, (w.x(u) - w.x(path.back())).normalized(), path, arc});
  }
  return leaves;
}

// The curves added to the cloud's graph where the cloud has holes: occlusion gaps between
// facing leaves, leaves joined to the branch they point at, bridges between components and
// loops the cloud missed. With a shape test, every added curve must lie inside the shape, and
// no addition makes more loops than the shape's genus.
struct CurveJoiner {
  WorkGraph& w;
  const AccurateSkeletonOptions& o;
  const ShapeConstraints& shape;
  double spacing;
  double pixel;

  [[nodiscard]] bool inside(const Vec3& a, const Vec3& b) const {
    return !shape.inside_fraction || shape.inside_fraction(a, b) >= o.join_inside_fraction;
  }
  [[nodiscard]] bool inside(const std::vector<Vec3>& polyline) const {
    for (std::size_t k = 1; k < polyline.size(); ++k)
      if (!inside(polyline[k - 1], polyline[k])) return false;
    return true;
  }
  // An addition between a and b is fine for the topology: it joins two components, or it
  // closes a cycle around a hole (longer than loop_length x thickness) the budget allows.
  [[nodiscard]] bool topology_allows(int a, int b, double added_length, const ShapeBudget& budget) const {
    const std::vector<int> label = w.components();
    if (label[static_cast<std::size_t>(a)] != label[static_cast<std::size_t>(b)]) return true;
    const double limit = o.loop_length * std::max(w.r(a), w.r(b)) - added_length;
    if (limit > 0.0 && w.path_shorter_than(a, b, limit)) return false;
    return budget.allows_loop(w);
  }
  [[nodiscard]] std::vector<Vec3> straight(const Vec3& a, const Vec3& b) const {
    const int pieces = std::max(1, static_cast<int>(std::ceil((b - a).norm() / spacing)));
    std::vector<Vec3> pts;
    for (int k = 1; k < pieces; ++k) pts.push_back(a + (b - a) * (static_cast<double>(k) / pieces));
    return pts;
  }

  // Two leaves facing each other closer than gap_length x thickness: a cubic fitted to both
  // branch ends (parts of the axis hidden in every view, e.g. where helix turns overlap). The
  // thickness is the geometric mean of the two leaves': the two ends of one hidden stretch
  // of a tube are alike; a thin piece (an ear) facing a thick branch (the neck) from far is
  // not such a stretch (the thicker one's limit tied horse ears 8 neck thicknesses away).
  int close_gaps(const ShapeBudget& budget) const {
    const std::vector<Leaf> leaves = find_leaves(w);
    struct Cand {
      double d;
      int i, j;
    };
    std::vector<Cand> cand;
    for (int i = 0; i < static_cast<int>(leaves.size()); ++i)
      for (int j = i + 1; j < static_cast<int>(leaves.size()); ++j) {
        const Leaf &A = leaves[static_cast<std::size_t>(i)], &B = leaves[static_cast<std::size_t>(j)];
        const Vec3 ab = w.x(B.node) - w.x(A.node);
        const double d = ab.norm();
        if (d > o.gap_length * std::sqrt(w.r(A.node) * w.r(B.node)) || d <= 0.0) continue;
        const Vec3 c = ab / d;
        if (A.tangent.dot(c) < 0.5 || -B.tangent.dot(c) < 0.5) continue;
        cand.push_back({d, i, j});
      }
    std::sort(cand.begin(), cand.end(), [](const Cand& x, const Cand& y) {
      return x.d < y.d || (x.d == y.d && (x.i < y.i || (x.i == y.i && x.j < y.j)));
    });
    std::vector<char> used(leaves.size(), 0);
    int gaps = 0;
    for (const Cand& c : cand) {
      if (used[static_cast<std::size_t>(c.i)] || used[static_cast<std::size_t>(c.j)]) continue;
      const Leaf &A = leaves[static_cast<std::size_t>(c.i)], &B = leaves[static_cast<std::size_t>(c.j)];
      std::vector<Vec3> curve = gap_curve(A, B, c.d);
      centre_in_section(w.x(A.node), curve, w.x(B.node), std::max(w.r(A.node), w.r(B.node)));
      std::vector<Vec3> polyline{w.x(A.node)};
      polyline.insert(polyline.end(), curve.begin(), curve.end());
      polyline.push_back(w.x(B.node));
      if (!inside(polyline) || !topology_allows(A.node, B.node, c.d, budget)) continue;
      used[static_cast<std::size_t>(c.i)] = used[static_cast<std::size_t>(c.j)] = 1;
      w.add_chain(A.node, curve, B.node);
      ++gaps;
    }
    return gaps;
  }

  // Moves the interior points of the curve a -> curve -> b to the middle of the shape's
  // cross-section: per point, the distances to the boundary along 8 directions around the
  // curve's tangent (marching inside tests at `pixel` / 2 steps, up to 3 `radius`); each
  // opposite pair tells the offset along its direction, the four combined by least squares.
  // Points whose section does not close within reach, or whose move would leave the shape,
  // are left alone. Two rounds.
  void centre_in_section(const Vec3& a, std::vector<Vec3>& curve, const Vec3& b, double radius) const {
    if (!shape.inside || curve.empty()) return;
    const double step = 0.5 * pixel, reach = 3.0 * radius;
    for (int round = 0; round < 2; ++round)
      for (std::size_t k = 0; k < curve.size(); ++k) {
        const Vec3& prev = k == 0 ? a : curve[k - 1];
        const Vec3& next = k + 1 == curve.size() ? b : curve[k + 1];
        const Vec3 t = (next - prev).normalized();
        const Vec3 u = t.unitOrthogonal(), v = t.cross(u);
        const Vec3 p = curve[k];
        if (!shape.inside(p)) continue;
        const auto boundary = [&](const Vec3& dir) {
          for (double s = step; s <= reach; s += step)
            if (!shape.inside(p + s * dir)) return s - 0.5 * step;
          return -1.0;
        };
        Vec3 offset = Vec3::Zero();
        bool closed = true;
        for (int i = 0; i < 4 && closed; ++i) {
          const double angle = i * M_PI / 4.0;
          const Vec3 dir = std::cos(angle) * u + std::sin(angle) * v;
          const double plus = boundary(dir), minus = boundary(-dir);
          closed = plus > 0.0 && minus > 0.0;
          offset += 0.5 * (plus - minus) * dir;  // sum e e^T over the 4 directions = 2 I
        }
        if (closed && shape.inside(p + 0.5 * offset)) curve[k] = p + 0.5 * offset;
      }
  }

  // One cubic per coordinate, least squares over both branch ends parametrised by arclength
  // (A's end at s <= 0, B's at s >= d): an interpolation across the gap, not an extrapolation.
  [[nodiscard]] std::vector<Vec3> gap_curve(const Leaf& A, const Leaf& B, double d) const {
    Eigen::MatrixXd M(static_cast<Eigen::Index>(A.path.size() + B.path.size()), 4);
    Eigen::MatrixXd Y(M.rows(), 3);
    Eigen::Index row = 0;
    const auto add = [&](double sv, const Vec3& p) {
      const double u = sv / d;
      M.row(row) << 1.0, u, u * u, u * u * u;
      Y.row(row++) = p.transpose();
    };
    for (std::size_t k = 0; k < A.path.size(); ++k) add(-A.arc[k], w.x(A.path[k]));
    for (std::size_t k = 0; k < B.path.size(); ++k) add(d + B.arc[k], w.x(B.path[k]));
    const Eigen::MatrixXd coef = (M.transpose() * M).ldlt().solve(M.transpose() * Y);
    const int pieces = std::max(1, static_cast<int>(std::ceil(d / spacing)));
    std::vector<Vec3> pts;
    for (int k = 1; k < pieces; ++k) {
      const double t = static_cast<double>(k) / pieces;
      pts.emplace_back((coef.row(0) + t * coef.row(1) + t * t * coef.row(2) + t * t * t * coef.row(3)).transpose());
    }
    return pts;
  }

  // A leaf that points at another branch (within 60 degrees) closer than join_length x
  // thickness, through the inside of the shape, is joined to that branch's nearest node: the
  // cloud thins out at joints (§5.2.5), so branches often stop short of them.
  int join_leaves(const ShapeBudget& budget) const {
    if (!shape.inside_fraction) return 0;
    const std::vector<Leaf> leaves = find_leaves(w);
    std::vector<E> cand;  // len, leaf index, target node
    for (int i = 0; i < static_cast<int>(leaves.size()); ++i) {
      const Leaf& L = leaves[static_cast<std::size_t>(i)];
      for (int v = 0; v < w.size(); ++v) {
        if (!w.live(v) || std::find(L.path.begin(), L.path.end(), v) != L.path.end()) continue;
        const Vec3 lv = w.x(v) - w.x(L.node);
        const double d = lv.norm();
        if (d <= 0.0 || d > o.join_length * std::max(w.r(L.node), w.r(v))) continue;
        if (L.tangent.dot(lv) < 0.5 * d) continue;
        cand.push_back({d, i, v});
      }
    }
    std::sort(cand.begin(), cand.end(), shorter);
    std::vector<char> done(leaves.size(), 0);
    int joins = 0;
    for (const E& c : cand) {
      const Leaf& L = leaves[static_cast<std::size_t>(c.a)];
      if (done[static_cast<std::size_t>(c.a)] || w.degree(L.node) != 1) continue;
      if (!inside(w.x(L.node), w.x(c.b)) || !topology_allows(L.node, c.b, c.len, budget)) continue;
      w.add_chain(L.node, straight(w.x(L.node), w.x(c.b)), c.b);
      done[static_cast<std::size_t>(c.a)] = 1;
      ++joins;
    }
    return joins;
  }

  // Components joined by straight bridges, nearest node pairs first (Kruskal on components):
  // through the inside of the shape when a shape test is given, else within
  // bridge_length x thickness.
  int bridge_components() const {
    int n_comp = 0;
    const std::vector<int> label = w.components(&n_comp);
    if (n_comp < 2) return 0;
    UnionFind cu(n_comp);
    // Per node, its nearest node in each other component.
    std::vector<E> cand;
    std::vector<E> best(static_cast<std::size_t>(n_comp));
    for (int u = 0; u < w.size(); ++u) {
      if (!w.live(u)) continue;
      std::fill(best.begin(), best.end(), E{std::numeric_limits<double>::infinity(), -1, -1});
      for (int v = 0; v < w.size(); ++v) {
        const int c = label[static_cast<std::size_t>(v)];
        if (c < 0 || c == label[static_cast<std::size_t>(u)]) continue;
        const double d = (w.x(u) - w.x(v)).norm();
        if (d < best[static_cast<std::size_t>(c)].len) best[static_cast<std::size_t>(c)] = {d, std::min(u, v), std::max(u, v)};
      }
      for (const E& e : best)
        if (e.a >= 0) cand.push_back(e);
    }
    std::sort(cand.begin(), cand.end(), shorter);
    int bridges = 0;
    const auto bridge = [&](const E& e) {
      w.add_chain(e.a, straight(w.x(e.a), w.x(e.b)), e.b);
      ++bridges;
    };
    if (shape.inside_fraction) {
      // Pairs failing the inside test are many where two branches run side by side; a
      // component pair is given up after a number of failures (the fallback below joins it).
      std::map<std::pair<int, int>, int> failures;
      for (const E& e : cand) {
        const int ca = cu.find(label[static_cast<std::size_t>(e.a)]), cb = cu.find(label[static_cast<std::size_t>(e.b)]);
        if (ca == cb) continue;
        int& f = failures[std::minmax(ca, cb)];
        if (f >= 64) continue;
        if (!inside(w.x(e.a), w.x(e.b))) {
          ++f;
          continue;
        }
        cu.unite(ca, cb);
        bridge(e);
      }
    }
    for (const E& e : cand) {
      const double lim = std::max(o.bridge_length * std::max(w.r(e.a), w.r(e.b)), pixel);
      if (e.len > lim) break;
      if (cu.unite(label[static_cast<std::size_t>(e.a)], label[static_cast<std::size_t>(e.b)])) bridge(e);
    }
    return bridges;
  }

  // Loops the shape has and the graph still misses: node pairs closer than gap_length x
  // thickness, joined through the inside, whose graph path is longer than loop_length x
  // thickness, nearest first.
  int recover_loops(const ShapeBudget& budget) const {
    if (!shape.inside_fraction || budget.max_loops < 0 || !budget.allows_loop(w)) return 0;
    std::vector<E> cand;
    for (int u = 0; u < w.size(); ++u)
      for (int v = u + 1; v < w.size(); ++v) {
        if (!w.live(u) || !w.live(v)) continue;
        const double d = (w.x(u) - w.x(v)).norm();
        if (d <= o.gap_length * std::max(w.r(u), w.r(v))) cand.push_back({d, u, v});
      }
    std::sort(cand.begin(), cand.end(), shorter);
    int added = 0;
    for (const E& e : cand) {
      if (!budget.allows_loop(w)) break;
      const double limit = o.loop_length * std::max(w.r(e.a), w.r(e.b));
      if (w.path_shorter_than(e.a, e.b, limit) || !inside(w.x(e.a), w.x(e.b))) continue;
      w.add_chain(e.a, straight(w.x(e.a), w.x(e.b)), e.b);
      ++added;
    }
    return added;
  }
};

}  // namespace

SkeletonGraph curves_from_cloud(const Eigen::MatrixX3d& points, const Eigen::VectorXd& radius, double pixel,
                                const AccurateSkeletonOptions& o, AccurateSkeletonStats* stats,
                                const ShapeConstraints& shape) {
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
  std::vector<E> edges;
  for (const auto& [ab, len] : links) edges.push_back({len, ab.first, ab.second});
  std::sort(edges.begin(), edges.end(), shorter);
  // Spanning forest, then the links that close a long cycle (loops).
  WorkGraph w{std::move(X), std::move(R), {}, std::vector<char>(static_cast<std::size_t>(N), 1)};
  w.adj.resize(static_cast<std::size_t>(N));
  UnionFind uf(N);
  std::vector<E> rest;
  for (const E& e : edges) {
    if (uf.unite(e.a, e.b))
      w.link(e.a, e.b);
    else
      rest.push_back(e);
  }
  ShapeBudget budget{shape.max_loops};
  int loops = 0;
  for (const E& e : rest) {
    if (!budget.allows_loop(w)) break;
    const double limit = o.loop_length * std::max(w.R[static_cast<std::size_t>(e.a)], w.R[static_cast<std::size_t>(e.b)]);
    if (!w.path_shorter_than(e.a, e.b, limit)) {
      w.link(e.a, e.b);
      ++loops;
    }
  }
  int pruned = prune_short_branches(w, o.prune_length);
  const CurveJoiner joiner{w, o, shape, spacing, pixel};
  const int gaps = joiner.close_gaps(budget);
  const int joins = joiner.join_leaves(budget);
  drop_tiny_components(w);
  const int bridges = joiner.bridge_components();
  const int recovered = joiner.recover_loops(budget);
  pruned += prune_short_branches(w, o.prune_length);
  const int N_all = w.size();
  const std::vector<Vec3>& X_all = w.X;
  const std::vector<double>& R_all = w.R;

  // Output graph, then Taubin smoothing of degree-2 nodes.
  std::vector<int> id(static_cast<std::size_t>(N_all), -1);
  int n_out = 0;
  for (int u = 0; u < N_all; ++u)
    if (w.alive[static_cast<std::size_t>(u)]) id[static_cast<std::size_t>(u)] = n_out++;
  g.nodes.resize(n_out, 3);
  g.radius.resize(n_out);
  for (int u = 0; u < N_all; ++u)
    if (id[static_cast<std::size_t>(u)] >= 0) {
      g.nodes.row(id[static_cast<std::size_t>(u)]) = X_all[static_cast<std::size_t>(u)].transpose();
      g.radius(id[static_cast<std::size_t>(u)]) = R_all[static_cast<std::size_t>(u)];
      for (auto [v, len] : w.adj[static_cast<std::size_t>(u)])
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
    stats->loops_closed = loops + recovered;
    stats->pruned_branches = pruned;
    stats->bridges = bridges;
    stats->gaps_closed = gaps;
    stats->leaves_joined = joins;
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
  const auto run_views = [&] {
    std::vector<Sequence> sequences(static_cast<std::size_t>(o.sequences));
    tbb::parallel_for(0, o.sequences, [&](int seq) {  // independent: cut in parallel
      sequences[static_cast<std::size_t>(seq)] = make_sequence(shape, centroid, axes.col(seq), o, n_views);
    });
    std::vector<SequenceRun> runs(sequences.size());
    ViewProgress view_progress(progress, o.sequences * n_views);
    tbb::parallel_for(0, o.sequences, [&](int seq) {  // independent until the clouds are merged
      runs[static_cast<std::size_t>(seq)] = run_sequence(sequences[static_cast<std::size_t>(seq)], n_views, o, view_progress);
    });
    for (std::size_t seq = 0; seq < runs.size(); ++seq) {  // merged in sequence order
      const SequenceRun& run = runs[seq];
      pixel_ref = std::max(pixel_ref, sequences[seq].pixel);
      result.stats.symmetry_points += run.stats.symmetry_points;
      result.stats.kept_points += run.stats.kept_points;
      result.stats.unique_points += run.stats.unique_points;
      result.stats.occlusion_free_points += run.stats.occlusion_free_points;
      result.stats.bundles += run.stats.bundles;
      result.stats.row_samples += run.stats.row_samples;
      result.stats.views += run.stats.views;
      result.stats.views_per_sequence.push_back(run.stats.views);
      t_views += run.t_views;
      t_match += run.t_match;
      cloud.insert(cloud.end(), run.cloud.begin(), run.cloud.end());
    }
  };
  // The shape's solid and genus are independent of the views: computed beside them.
  std::optional<detail::SolidProbe> solid;
  int genus = -1;
  double t_solid = 0.0;
  tbb::parallel_invoke(run_views, [&] {
    Timer ts;
    solid.emplace(shape, axes, o.resolution);
    genus = detail::closed_manifold_genus(shape);
    t_solid = ts.seconds();
  });
  result.times.emplace_back("silhouettes+symmetry", t_views);
  result.times.emplace_back("matching+back-projection", t_match);
  result.times.emplace_back("solid+genus", t_solid);

  Timer tc;
  // The shape's solid: back-projected points outside it are mismatches (a bundle that took
  // one leg in some views and the other leg in others meets between the legs); the curves
  // added across the cloud's holes must stay inside it.
  const auto outside = std::remove_if(cloud.begin(), cloud.end(), [&](const CloudPoint& p) { return !solid->inside(p.x); });
  result.stats.outside_points = static_cast<int>(cloud.end() - outside);
  cloud.erase(outside, cloud.end());
  result.cloud.resize(static_cast<Eigen::Index>(cloud.size()), 3);
  result.cloud_radius.resize(static_cast<Eigen::Index>(cloud.size()));
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    result.cloud.row(static_cast<Eigen::Index>(i)) = cloud[i].x.transpose();
    result.cloud_radius(static_cast<Eigen::Index>(i)) = cloud[i].radius;
  }
  result.stats.cloud_points = static_cast<int>(cloud.size());
  // Loops at the shape's count (a closed manifold's genus; otherwise unknown).
  ShapeConstraints constraints;
  constraints.inside_fraction = [&solid](const Vec3& a, const Vec3& b) { return solid->inside_fraction(a, b); };
  constraints.inside = [&solid](const Vec3& p) { return solid->inside(p); };
  constraints.max_loops = genus;  // -1: not a closed manifold, no cap
  result.graph = curves_from_cloud(result.cloud, result.cloud_radius, pixel_ref, o, &result.stats, constraints);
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

