// SPDX-License-Identifier: GPL-3.0-or-later
#include "detail/shape_parts.h"

#include "polyskel/core/union_find.h"
#include "polyskel/geometry/point_neighbours.h"
#include "polyskel/geometry/topology_report.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <array>
#include <map>
#include <numeric>
#include <unordered_map>

#include <tbb/parallel_for.h>
#include <cmath>

namespace polyskel::skeleton::detail {

namespace {

PartTopology from_full_report(const TriMesh& mesh) {
  const geometry::TopologyReport topo = geometry::compute_topology_report(mesh);
  PartTopology out;
  out.closed_oriented = topo.closed && topo.edge_manifold && topo.oriented;
  if (topo.closed && topo.edge_manifold && topo.vertex_manifold) out.genus = topo.genus;
  return out;
}

}  // namespace

PartTopology part_topology(const TriMesh& mesh) {
  const int n_vertices = mesh.n_vertices(), n_faces = mesh.n_faces();
  if (n_faces == 0) return from_full_report(mesh);
  // Half-edge h = 3 f + k runs from F(f, k) to F(f, k + 1).
  const auto from = [&](int h) { return mesh.F(h / 3, h % 3); };
  const auto to = [&](int h) { return mesh.F(h / 3, (h % 3 + 1) % 3); };
  const int n_half = 3 * n_faces;
  for (int f = 0; f < n_faces; ++f)
    if (mesh.F(f, 0) == mesh.F(f, 1) || mesh.F(f, 1) == mesh.F(f, 2) || mesh.F(f, 2) == mesh.F(f, 0))
      return from_full_report(mesh);
  // Bucket the half-edges by their lower vertex.
  std::vector<int> start(static_cast<std::size_t>(n_vertices) + 1, 0), bucket(static_cast<std::size_t>(n_half));
  for (int h = 0; h < n_half; ++h) ++start[static_cast<std::size_t>(std::min(from(h), to(h))) + 1];
  std::partial_sum(start.begin(), start.end(), start.begin());
  {
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (int h = 0; h < n_half; ++h) bucket[static_cast<std::size_t>(fill[static_cast<std::size_t>(std::min(from(h), to(h)))]++)] = h;
  }
  // Closed, edge-manifold and oriented: every half-edge has exactly one twin, running backwards.
  std::vector<int> twin(static_cast<std::size_t>(n_half), -1);
  for (int v = 0; v < n_vertices; ++v)
    for (int i = start[static_cast<std::size_t>(v)]; i < start[static_cast<std::size_t>(v) + 1]; ++i) {
      const int h = bucket[static_cast<std::size_t>(i)];
      const int other = from(h) + to(h) - v;
      int matches = 0;
      for (int j = start[static_cast<std::size_t>(v)]; j < start[static_cast<std::size_t>(v) + 1]; ++j) {
        const int g = bucket[static_cast<std::size_t>(j)];
        if (g == h || from(g) + to(g) - v != other) continue;
        ++matches;
        twin[static_cast<std::size_t>(h)] = g;
      }
      if (matches != 1 || from(twin[static_cast<std::size_t>(h)]) != to(h)) return from_full_report(mesh);
    }
  PartTopology out;
  out.closed_oriented = true;
  // Fans: cycles of h -> twin(previous half-edge of h's face), which turns around from(h).
  std::vector<std::uint8_t> seen(static_cast<std::size_t>(n_half), 0), used(static_cast<std::size_t>(n_vertices), 0);
  int fans = 0, n_used = 0;
  for (int h = 0; h < n_half; ++h) {
    if (!used[static_cast<std::size_t>(from(h))]) {
      used[static_cast<std::size_t>(from(h))] = 1;
      ++n_used;
    }
    if (seen[static_cast<std::size_t>(h)]) continue;
    ++fans;
    for (int g = h; !seen[static_cast<std::size_t>(g)]; g = twin[static_cast<std::size_t>(3 * (g / 3) + (g % 3 + 2) % 3)])
      seen[static_cast<std::size_t>(g)] = 1;
  }
  if (fans != n_used) return out;  // a pinched vertex: the genus is not defined
  // Genus from the Euler characteristic of each component (E = half-edges / 2).
  UnionFind components(n_vertices);
  for (int f = 0; f < n_faces; ++f) {
    components.unite(mesh.F(f, 0), mesh.F(f, 1));
    components.unite(mesh.F(f, 1), mesh.F(f, 2));
  }
  std::map<int, long> twice_chi;  // root -> 2 (V - E + F); a face adds 2 - 3 (its three half-edges)
  for (int v = 0; v < n_vertices; ++v)
    if (used[static_cast<std::size_t>(v)]) twice_chi[components.find(v)] += 2;
  for (int f = 0; f < n_faces; ++f) twice_chi[components.find(mesh.F(f, 0))] -= 1;
  out.genus = 0;
  for (const auto& [root, c2] : twice_chi) out.genus += static_cast<int>(std::max(0L, (2 - c2 / 2) / 2));
  return out;
}

Frame pca_frame(const TriMesh& shape) {
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  Vec3 first = Vec3::Zero();
  double mass = 0.0;
  if (shape.n_faces() > 0) {
    for (int f = 0; f < shape.n_faces(); ++f) {
      const Vec3 a = shape.vertex(shape.F(f, 0)), b = shape.vertex(shape.F(f, 1)), c = shape.vertex(shape.F(f, 2));
      const double area = 0.5 * (b - a).cross(c - a).norm();
      const Vec3 s = a + b + c;
      // Exact moments of a uniform triangle: int x dA = A s / 3, int x x^T dA = A / 12 (sum v v^T + s s^T).
      first += area * s / 3.0;
      second += area / 12.0 * (a * a.transpose() + b * b.transpose() + c * c.transpose() + s * s.transpose());
      mass += area;
    }
  }
  if (!(mass > 0.0)) {  // point set, or a mesh of degenerate faces
    first = shape.V.colwise().sum().transpose();
    second = shape.V.transpose() * shape.V;
    mass = static_cast<double>(shape.n_vertices());
  }
  const Vec3 mean = first / mass;
  const Eigen::Matrix3d cov = second / mass - mean * mean.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);  // ascending eigenvalues
  Frame frame;
  Vec3 least = eig.eigenvectors().col(0), middle = eig.eigenvectors().col(1), greatest = eig.eigenvectors().col(2);
  const auto fix_sign = [](Vec3& v) {
    Eigen::Index i = 0;
    v.cwiseAbs().maxCoeff(&i);
    if (v(i) < 0) v = -v;
  };
  fix_sign(middle);
  fix_sign(greatest);
  least = middle.cross(greatest);  // right-handed (x, y, z) = (middle, greatest, least)
  frame.axes.col(0) = middle;
  frame.axes.col(1) = greatest;
  frame.axes.col(2) = least;
  frame.origin = mean;
  // Re-centre on the bounding box in the frame (the cameras look at its centre).
  const Eigen::MatrixX3d local = (shape.V.rowwise() - mean.transpose()) * frame.axes;
  const Vec3 mid = 0.5 * (local.colwise().minCoeff() + local.colwise().maxCoeff()).transpose();
  frame.origin = frame.to_world(mid);
  return frame;
}

std::vector<double> local_point_spacing(const Eigen::MatrixX3d& points, int k, double fallback) {
  const Eigen::Index n = points.rows();
  std::vector<double> out(static_cast<std::size_t>(n), fallback);
  if (n < 2 || k < 1 || !(fallback > 0.0)) return out;
  // Cells of twice the fallback (the typical spacing): the k-th neighbour of a point sampled at
  // up to ~2x the typical step lies in the 5^3 cells around it.
  const double cell = 2.0 * fallback;
  std::vector<Eigen::Index> all(static_cast<std::size_t>(n));
  std::iota(all.begin(), all.end(), Eigen::Index{0});
  const std::vector<double> kth = geometry::kth_neighbour_distances(points, all, k, cell, 2);
  const double to_step = 1.0 / std::sqrt(static_cast<double>(k) / M_PI);
  for (std::size_t i = 0; i < kth.size(); ++i)
    if (kth[i] >= 0.0)  // beyond the search radius the k-th neighbour may be missed: cap at what the cells see
      out[i] = std::min(kth[i] * to_step, 2.0 * cell * to_step);
  return out;
}

namespace {

TriMesh submesh(const TriMesh& mesh, const std::vector<int>& faces) {
  std::vector<int> map(static_cast<std::size_t>(mesh.n_vertices()), -1);
  TriMesh out;
  out.F.resize(static_cast<Eigen::Index>(faces.size()), 3);
  std::vector<int> verts;
  for (std::size_t k = 0; k < faces.size(); ++k)
    for (int c = 0; c < 3; ++c) {
      const int v = mesh.F(faces[k], c);
      if (map[static_cast<std::size_t>(v)] < 0) {
        map[static_cast<std::size_t>(v)] = static_cast<int>(verts.size());
        verts.push_back(v);
      }
      out.F(static_cast<Eigen::Index>(k), c) = map[static_cast<std::size_t>(v)];
    }
  out.V.resize(static_cast<Eigen::Index>(verts.size()), 3);
  for (std::size_t i = 0; i < verts.size(); ++i) out.V.row(static_cast<Eigen::Index>(i)) = mesh.V.row(verts[i]);
  return out;
}

// Parity of the crossings of a fixed generic ray from p with the triangles of `faces`.
bool inside_by_parity(const TriMesh& mesh, const std::vector<int>& faces, const Vec3& p) {
  const Vec3 dir = Vec3(1.0, 0.0123456789, 0.0234567891).normalized();  // avoids axis-aligned edges
  int crossings = 0;
  for (const int f : faces) {
    const Vec3 a = mesh.vertex(mesh.F(f, 0)), b = mesh.vertex(mesh.F(f, 1)), c = mesh.vertex(mesh.F(f, 2));
    const Vec3 e1 = b - a, e2 = c - a, s = dir.cross(e2);
    const double det = e1.dot(s);
    if (std::abs(det) < 1e-300) continue;
    const Vec3 t = p - a;
    const double u = t.dot(s) / det;
    if (u < 0.0 || u > 1.0) continue;
    const Vec3 q = t.cross(e1);
    const double v = dir.dot(q) / det;
    if (v < 0.0 || u + v > 1.0) continue;
    if (e2.dot(q) / det > 0.0) ++crossings;
  }
  return crossings % 2 == 1;
}

}  // namespace

std::vector<TriMesh> split_parts(const TriMesh& mesh) {
  if (mesh.n_faces() == 0) return {mesh};
  // Weld exactly coincident vertices (equal neighbours once sorted by position, instead of a
  // std::map of positions: the horse's split 56 -> 23 ms), then join vertices of each face.
  UnionFind uf(mesh.n_vertices());
  std::vector<int> by_position(static_cast<std::size_t>(mesh.n_vertices()));
  std::iota(by_position.begin(), by_position.end(), 0);
  const auto position = [&](int v) { return std::array<double, 3>{mesh.V(v, 0), mesh.V(v, 1), mesh.V(v, 2)}; };
  std::sort(by_position.begin(), by_position.end(), [&](int a, int b) { return position(a) < position(b); });
  for (std::size_t i = 1; i < by_position.size(); ++i)
    if (position(by_position[i]) == position(by_position[i - 1])) uf.unite(by_position[i], by_position[i - 1]);
  for (int f = 0; f < mesh.n_faces(); ++f) {
    uf.unite(mesh.F(f, 0), mesh.F(f, 1));
    uf.unite(mesh.F(f, 0), mesh.F(f, 2));
  }
  std::vector<int> root_of_face(static_cast<std::size_t>(mesh.n_faces()));
  for (int f = 0; f < mesh.n_faces(); ++f) root_of_face[static_cast<std::size_t>(f)] = uf.find(mesh.F(f, 0));
  if (std::all_of(root_of_face.begin(), root_of_face.end(), [&](int r) { return r == root_of_face.front(); }))
    return {mesh};  // one part: the common case, decided without grouping the faces
  std::map<int, std::vector<int>> by_root;
  for (int f = 0; f < mesh.n_faces(); ++f) by_root[root_of_face[static_cast<std::size_t>(f)]].push_back(f);
  struct Part {
    std::vector<int> faces;
    double area = 0.0;
    BoundingBox box;
  };
  std::vector<Part> parts;
  double total = 0.0;
  for (auto& [root, faces] : by_root) {
    Part p;
    p.faces = std::move(faces);
    p.box.min = Vec3::Constant(std::numeric_limits<double>::infinity());
    p.box.max = -p.box.min;
    for (const int f : p.faces) {
      const Vec3 a = mesh.vertex(mesh.F(f, 0)), b = mesh.vertex(mesh.F(f, 1)), c = mesh.vertex(mesh.F(f, 2));
      p.area += 0.5 * (b - a).cross(c - a).norm();
      for (const Vec3& x : {a, b, c}) {
        p.box.min = p.box.min.cwiseMin(x);
        p.box.max = p.box.max.cwiseMax(x);
      }
    }
    total += p.area;
    parts.push_back(std::move(p));
  }
  constexpr double kSmallPart = 0.005;  // fraction of the area below which a part is a detail
  constexpr double kSoup = 0.10;        // details holding more than this: a soup, keep whole
  double small_area = 0.0;
  std::vector<int> big, small;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    if (parts[i].area >= kSmallPart * total) big.push_back(static_cast<int>(i));
    else {
      small.push_back(static_cast<int>(i));
      small_area += parts[i].area;
    }
  }
  if (small_area > kSoup * total || big.empty()) return {mesh};
  // Nested big parts join their enclosing part (they are hidden in every silhouette).
  std::vector<int> owner(parts.size(), -1);
  for (const int i : big) owner[static_cast<std::size_t>(i)] = i;
  for (const int i : big) {
    const Vec3 probe = mesh.vertex(mesh.F(parts[static_cast<std::size_t>(i)].faces[0], 0));
    for (const int j : big) {
      if (i == j || parts[static_cast<std::size_t>(j)].area <= parts[static_cast<std::size_t>(i)].area) continue;
      const BoundingBox& b = parts[static_cast<std::size_t>(j)].box;
      if ((probe.array() < b.min.array()).any() || (probe.array() > b.max.array()).any()) continue;
      if (inside_by_parity(mesh, parts[static_cast<std::size_t>(j)].faces, probe)) {
        owner[static_cast<std::size_t>(i)] = j;
        break;
      }
    }
  }
  for (const int i : small) {
    const BoundingBox& bi = parts[static_cast<std::size_t>(i)].box;
    const Vec3 c = bi.center();
    for (const int j : big) {
      const BoundingBox& b = parts[static_cast<std::size_t>(j)].box;
      if ((c.array() >= b.min.array()).all() && (c.array() <= b.max.array()).all()) {
        owner[static_cast<std::size_t>(i)] = j;
        break;
      }
    }
  }
  const auto root = [&](int i) {
    for (int k = 0; k < 64 && owner[static_cast<std::size_t>(i)] >= 0 && owner[static_cast<std::size_t>(i)] != i; ++k)
      i = owner[static_cast<std::size_t>(i)];
    return i;
  };
  std::map<int, std::vector<int>> groups;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    if (owner[i] < 0) continue;  // a detail outside every part: too small to have a skeleton
    auto& g = groups[root(static_cast<int>(i))];
    g.insert(g.end(), parts[i].faces.begin(), parts[i].faces.end());
  }
  std::vector<TriMesh> out;
  for (auto& [r, faces] : groups) {
    std::sort(faces.begin(), faces.end());
    out.push_back(submesh(mesh, faces));
  }
  return out;
}

}  // namespace polyskel::skeleton::detail
