// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/polycut/hex_meshing.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <unordered_map>
#include <vector>

#include <Eigen/LU>

#include "polyskel/core/error.h"
#include "polyskel/core/log.h"

namespace polyskel::polycut {

void HexMeshingOptions::validate() const {
  if (!(location_tolerance >= 0.0) || !std::isfinite(location_tolerance))
    throw InvalidInputError("HexMeshingOptions.location_tolerance must be >= 0");
  if (!(padding >= 0.0 && padding < 0.5)) throw InvalidInputError("HexMeshingOptions.padding must be in [0, 0.5)");
  if (folded_region_rings < 0) throw InvalidInputError("HexMeshingOptions.folded_region_rings must be >= 0");
}

namespace {

using TetMatrix = Eigen::Matrix<int, Eigen::Dynamic, 4>;

/// Uniform bins of the integer grid: bin (i, j, k) = cell [i, i+1] x [j, j+1] x [k, k+1], listing
/// the tets whose bounding box (of their quantised vertices Q) meets it. A grid point is located
/// in the tets at Q, or, with `inverse`, at their PolyCube positions P at grid_to_polycube(g).
class TetBins {
 public:
  TetBins(const Eigen::MatrixX3d& Q, const TetMatrix& T, const Eigen::MatrixX3d* P = nullptr,
          const PolycubeQuantizationResult* inverse = nullptr)
      : Q_(P != nullptr ? *P : Q), T_(T), inverse_(inverse) {
    lo_ = Eigen::Vector3i::Constant(std::numeric_limits<int>::max());
    Eigen::Vector3i hi = Eigen::Vector3i::Constant(std::numeric_limits<int>::min());
    for (Eigen::Index v = 0; v < Q.rows(); ++v)
      for (int a = 0; a < 3; ++a) {
        lo_(a) = std::min(lo_(a), static_cast<int>(std::floor(Q(v, a))) - 1);
        hi(a) = std::max(hi(a), static_cast<int>(std::floor(Q(v, a))) + 1);
      }
    size_ = hi - lo_ + Eigen::Vector3i::Ones();
    std::vector<int> count(static_cast<size_t>(size_.prod()) + 1, 0);
    auto for_each_bin = [&](int t, auto&& visit) {
      Eigen::Vector3i a = Eigen::Vector3i::Constant(std::numeric_limits<int>::max());
      Eigen::Vector3i b = Eigen::Vector3i::Constant(std::numeric_limits<int>::min());
      for (int c = 0; c < 4; ++c)
        for (int d = 0; d < 3; ++d) {
          const double x = Q(T(t, c), d);
          a(d) = std::min(a(d), static_cast<int>(std::floor(x)));
          b(d) = std::max(b(d), static_cast<int>(std::floor(x)));
        }
      for (int i = a(0); i <= b(0); ++i)
        for (int j = a(1); j <= b(1); ++j)
          for (int k = a(2); k <= b(2); ++k) visit(bin(i, j, k));
    };
    for (int t = 0; t < T.rows(); ++t) for_each_bin(t, [&](size_t b) { ++count[b + 1]; });
    for (size_t b = 1; b < count.size(); ++b) count[b] += count[b - 1];
    start_ = count;
    items_.resize(static_cast<size_t>(count.back()));
    for (int t = 0; t < T.rows(); ++t) for_each_bin(t, [&](size_t b) { items_[static_cast<size_t>(count[b]++)] = t; });
  }

  [[nodiscard]] const Eigen::Vector3i& lo() const { return lo_; }
  [[nodiscard]] const Eigen::Vector3i& size() const { return size_; }

  /// Tet containing p (largest smallest barycentric coordinate) and its barycentric coordinates.
  std::pair<int, Eigen::Vector4d> locate(const Vec3& g) const {
    const int i = static_cast<int>(std::floor(g(0))), j = static_cast<int>(std::floor(g(1))),
              k = static_cast<int>(std::floor(g(2)));
    const Vec3 p = inverse_ != nullptr ? grid_to_polycube(*inverse_, g) : g;
    int best = -1;
    Eigen::Vector4d best_bary = Eigen::Vector4d::Zero();
    double best_min = -std::numeric_limits<double>::infinity();
    if (!inside(i, j, k)) return {best, best_bary};
    const size_t b = bin(i, j, k);
    for (int s = start_[b]; s < start_[b + 1]; ++s) {
      const int t = items_[static_cast<size_t>(s)];
      const Vec3 a = Q_.row(T_(t, 0)).transpose();
      Eigen::Matrix3d M;
      for (int c = 0; c < 3; ++c) M.col(c) = Q_.row(T_(t, c + 1)).transpose() - a;
      const double det = M.determinant();
      if (!(det > 0.0)) continue;  // inverted or flat tet: not a usable chart of the map
      const Vec3 l = M.inverse() * (p - a);
      const Eigen::Vector4d bary(1.0 - l.sum(), l(0), l(1), l(2));
      const double m = bary.minCoeff();
      if (m > best_min) {
        best_min = m;
        best = t;
        best_bary = bary;
      }
    }
    return {best, best_bary};
  }

 private:
  [[nodiscard]] bool inside(int i, int j, int k) const {
    return i >= lo_(0) && j >= lo_(1) && k >= lo_(2) && i < lo_(0) + size_(0) && j < lo_(1) + size_(1) &&
           k < lo_(2) + size_(2);
  }
  [[nodiscard]] size_t bin(int i, int j, int k) const {
    return static_cast<size_t>(((k - lo_(2)) * size_(1) + (j - lo_(1))) * size_(0) + (i - lo_(0)));
  }
  const Eigen::MatrixX3d& Q_;  // the positions the tets are located at (Q, or P with inverse_)
  const TetMatrix& T_;
  const PolycubeQuantizationResult* inverse_;
  Eigen::Vector3i lo_, size_;
  std::vector<int> start_, items_;
};

/// The exact inverse in the cells where the straight quantised tets fold, the straight quantised
/// tets elsewhere (HexMeshingOptions::Location::exact_inverse_where_folded). A grid point is
/// decided by its cell floor(g), as TetBins::locate bins it.
class FoldAwareLocator {
 public:
  FoldAwareLocator(const TetBins& straight, const TetBins& exact, std::vector<char> exact_cell)
      : straight_(straight), exact_(exact), exact_cell_(std::move(exact_cell)) {}

  [[nodiscard]] const Eigen::Vector3i& lo() const { return straight_.lo(); }
  [[nodiscard]] const Eigen::Vector3i& size() const { return straight_.size(); }
  [[nodiscard]] int n_exact_cells() const {
    return static_cast<int>(std::count(exact_cell_.begin(), exact_cell_.end(), 1));
  }

  std::pair<int, Eigen::Vector4d> locate(const Vec3& g) const {
    const Eigen::Vector3i cell(static_cast<int>(std::floor(g(0))), static_cast<int>(std::floor(g(1))),
                               static_cast<int>(std::floor(g(2))));
    return in_exact_region(cell) ? exact_.locate(g) : straight_.locate(g);
  }

 private:
  [[nodiscard]] bool in_exact_region(const Eigen::Vector3i& cell) const {
    const Eigen::Vector3i c = cell - lo();
    if ((c.array() < 0).any() || (c.array() >= size().array()).any()) return false;
    return exact_cell_[static_cast<size_t>((c(2) * size()(1) + c(1)) * size()(0) + c(0))] != 0;
  }
  const TetBins& straight_;
  const TetBins& exact_;
  std::vector<char> exact_cell_;  // per cell of the straight bins' box
};

/// Cells of the box (lo, size) met by the bounding box of a straight quantised tet that is
/// inverted or flat, or of a flipped quantised surface triangle (in Q and in the exact images
/// `exact`: the untangling moved Q's interior vertices), grown by `rings` cells per axis.
std::vector<char> folded_cells(const Eigen::MatrixX3d& Q, const Eigen::MatrixX3d& exact, const TetMatrix& T,
                               const Eigen::MatrixX3i& flipped_triangles, const Eigen::Vector3i& lo,
                               const Eigen::Vector3i& size, int rings) {
  std::vector<char> cells(static_cast<size_t>(size.prod()), 0);
  auto mark = [&](auto&& vertices, int n) {
    Eigen::Vector3i a = Eigen::Vector3i::Constant(std::numeric_limits<int>::max());
    Eigen::Vector3i b = Eigen::Vector3i::Constant(std::numeric_limits<int>::min());
    for (int c = 0; c < n; ++c)
      for (const Eigen::MatrixX3d* positions : {&Q, &exact})
        for (int d = 0; d < 3; ++d) {
          const auto x = static_cast<int>(std::floor((*positions)(vertices(c), d)));
          a(d) = std::min(a(d), x - rings);
          b(d) = std::max(b(d), x + rings);
        }
    a = (a - lo).cwiseMax(0);
    b = (b - lo).cwiseMin(size - Eigen::Vector3i::Ones());
    for (int k = a(2); k <= b(2); ++k)
      for (int j = a(1); j <= b(1); ++j)
        for (int i = a(0); i <= b(0); ++i) cells[static_cast<size_t>((k * size(1) + j) * size(0) + i)] = 1;
  };
  for (int t = 0; t < T.rows(); ++t)
    if (!(tet_signed_volume(Q, T, t) > 0.0)) mark([&](int c) { return T(t, c); }, 4);
  for (Eigen::Index f = 0; f < flipped_triangles.rows(); ++f)
    mark([&](int c) { return flipped_triangles(f, c); }, 3);
  return cells;
}

// VTK/MEDIT hex corners as offsets of the cell's lowest corner.
constexpr std::array<std::array<int, 3>, 8> kCorner = {{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                                                         {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}}};
// Faces of a hex, outward by the right-hand rule for a positively oriented hex.
constexpr std::array<std::array<int, 4>, 6> kHexFace = {{{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4},
                                                          {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}}};

}  // namespace

namespace {

/// `Locator`: TetBins or FoldAwareLocator (lo(), size(), locate(g)).
template <typename Locator>
HexMeshingResult build_hex_mesh_located(const TetMesh& input_tets, const Locator& bins, int n_surface_vertices,
                                        const HexMeshingOptions& options) {
  const Eigen::Vector3i lo = bins.lo(), size = bins.size();
  const double tol = options.location_tolerance;

  // Cells: inside when their centre is (each cell is entirely inside or outside).
  const auto n_cells = static_cast<int>(size.prod());
  std::vector<char> inside(static_cast<size_t>(n_cells), 0);
  tbb::parallel_for(0, n_cells, [&](int c) {
    const int i = c % size(0), j = (c / size(0)) % size(1), k = c / (size(0) * size(1));
    const Vec3 centre(lo(0) + i + 0.5, lo(1) + j + 0.5, lo(2) + k + 0.5);
    const auto [t, bary] = bins.locate(centre);
    inside[static_cast<size_t>(c)] = t >= 0 && bary.minCoeff() >= -tol ? 1 : 0;
  });

  // Grid vertices of the inside cells, numbered in cell order.
  HexMeshingResult result;
  std::unordered_map<long long, int> vertex_of_point;
  std::vector<Eigen::Vector3i> points;
  std::vector<std::array<int, 8>> hexes;
  const long long sx = size(0) + 1, sy = size(1) + 1;
  for (int c = 0; c < n_cells; ++c) {
    if (!inside[static_cast<size_t>(c)]) continue;
    const int i = c % size(0), j = (c / size(0)) % size(1), k = c / (size(0) * size(1));
    std::array<int, 8> hex{};
    for (int corner = 0; corner < 8; ++corner) {
      const Eigen::Vector3i p(i + kCorner[static_cast<size_t>(corner)][0], j + kCorner[static_cast<size_t>(corner)][1],
                              k + kCorner[static_cast<size_t>(corner)][2]);
      const long long key = (static_cast<long long>(p(2)) * sy + p(1)) * sx + p(0);
      const auto [it, added] = vertex_of_point.try_emplace(key, static_cast<int>(points.size()));
      if (added) points.push_back(p + lo);
      hex[static_cast<size_t>(corner)] = it->second;
    }
    hexes.push_back(hex);
  }
  if (hexes.empty()) throw SolverError("hex meshing: no grid cell inside the quantised PolyCube (hex size too large?)");

  // Boundary quads: faces of one hex only.
  std::unordered_map<std::string, std::pair<int, int>> face_use;  // sorted key -> (count, hex*6+face)
  face_use.reserve(hexes.size() * 6);
  for (size_t h = 0; h < hexes.size(); ++h)
    for (int f = 0; f < 6; ++f) {
      std::array<int, 4> q{};
      for (int c = 0; c < 4; ++c) q[static_cast<size_t>(c)] = hexes[h][static_cast<size_t>(kHexFace[static_cast<size_t>(f)][static_cast<size_t>(c)])];
      std::sort(q.begin(), q.end());
      const std::string key(reinterpret_cast<const char*>(q.data()), sizeof(q));
      auto& entry = face_use[key];
      ++entry.first;
      entry.second = static_cast<int>(h) * 6 + f;
    }
  std::vector<std::array<int, 4>> quads;
  std::vector<char> on_boundary(points.size(), 0);
  for (const auto& [key, use] : face_use) {
    if (use.first != 1) continue;
    const auto h = static_cast<size_t>(use.second / 6);
    const auto f = static_cast<size_t>(use.second % 6);
    std::array<int, 4> q{};
    for (size_t c = 0; c < 4; ++c) {
      q[c] = hexes[h][static_cast<size_t>(kHexFace[f][c])];
      on_boundary[static_cast<size_t>(q[c])] = 1;
    }
    quads.push_back(q);
  }
  std::sort(quads.begin(), quads.end());

  // Grid positions (doubles); boundary padding adds an inner copy of every boundary vertex.
  std::vector<Vec3> grid(points.size());
  for (size_t v = 0; v < points.size(); ++v) grid[v] = points[v].cast<double>();
  if (options.padding > 0.0) {
    const auto n_core = static_cast<int>(points.size());
    std::vector<int> inner(points.size(), -1);
    std::vector<int> normal_mask(points.size(), 0);  // bit 2a (+axis a) or 2a+1 (-axis a)
    for (const auto& q : quads) {
      const Vec3 n = (grid[static_cast<size_t>(q[1])] - grid[static_cast<size_t>(q[0])])
                         .cross(grid[static_cast<size_t>(q[3])] - grid[static_cast<size_t>(q[0])]);
      int axis = 0;
      n.cwiseAbs().maxCoeff(&axis);
      const int bit = 1 << (2 * axis + (n(axis) > 0.0 ? 0 : 1));
      for (int c : q) normal_mask[static_cast<size_t>(c)] |= bit;
    }
    for (int v = 0; v < n_core; ++v) {
      if (!on_boundary[static_cast<size_t>(v)]) continue;
      Vec3 offset = Vec3::Zero();
      for (int b = 0; b < 6; ++b)
        if (normal_mask[static_cast<size_t>(v)] & (1 << b)) offset(b / 2) += (b % 2 == 0 ? -1.0 : 1.0);
      inner[static_cast<size_t>(v)] = static_cast<int>(grid.size());
      grid.push_back(grid[static_cast<size_t>(v)] + options.padding * offset);
      on_boundary.push_back(0);
    }
    for (auto& hex : hexes)
      for (int& c : hex)
        if (inner[static_cast<size_t>(c)] >= 0) c = inner[static_cast<size_t>(c)];
    for (const auto& q : quads)  // bottom = inner copy, top = the outer quad (outward = up)
      hexes.push_back({inner[static_cast<size_t>(q[0])], inner[static_cast<size_t>(q[1])], inner[static_cast<size_t>(q[2])],
                       inner[static_cast<size_t>(q[3])], q[0], q[1], q[2], q[3]});
  }

  // Map every grid vertex back through the tet map.
  const auto n_points = static_cast<int>(grid.size());
  result.grid_V.resize(n_points, 3);
  result.hexes.V.resize(n_points, 3);
  std::vector<char> unlocated(grid.size(), 0);
  tbb::parallel_for(0, n_points, [&](int v) {
    const Vec3 p = grid[static_cast<size_t>(v)];
    result.grid_V.row(v) = p.transpose();
    auto [t, bary] = bins.locate(p);
    if (t < 0) {
      unlocated[static_cast<size_t>(v)] = 1;
      result.hexes.V.row(v) = Eigen::RowVector3d::Constant(std::numeric_limits<double>::quiet_NaN());
      return;
    }
    if (bary.minCoeff() < -tol) unlocated[static_cast<size_t>(v)] = 1;
    bary = bary.cwiseMax(0.0);
    if (on_boundary[static_cast<size_t>(v)]) {
      // On the PolyCube surface: keep the weights of the surface vertices only (the others are
      // zero up to round-off), so the point lies exactly on an input triangle, edge or vertex.
      for (int c = 0; c < 4; ++c)
        if (input_tets.T(t, c) >= n_surface_vertices && bary.sum() - bary(c) > 0.0) bary(c) = 0.0;
    }
    bary /= bary.sum();
    Vec3 x = Vec3::Zero();
    for (int c = 0; c < 4; ++c) x += bary(c) * input_tets.V.row(input_tets.T(t, c)).transpose();
    result.hexes.V.row(v) = x.transpose();
  });
  for (char u : unlocated) result.n_unlocated_vertices += u;
  if (!result.hexes.V.allFinite())
    throw SolverError("hex meshing: a grid vertex lies in no tet of the quantised PolyCube");
  result.hexes.H.resize(static_cast<Eigen::Index>(hexes.size()), 8);
  for (size_t h = 0; h < hexes.size(); ++h)
    for (int c = 0; c < 8; ++c) result.hexes.H(static_cast<Eigen::Index>(h), c) = hexes[h][static_cast<size_t>(c)];
  result.boundary_quads.resize(static_cast<Eigen::Index>(quads.size()), 4);
  for (size_t q = 0; q < quads.size(); ++q)
    for (int c = 0; c < 4; ++c) result.boundary_quads(static_cast<Eigen::Index>(q), c) = quads[q][static_cast<size_t>(c)];
  logger().debug("hex meshing: {} hexes, {} vertices, {} boundary quads, {} unlocated vertices", hexes.size(),
                 n_points, quads.size(), result.n_unlocated_vertices);
  return result;
}

void check_hex_meshing_inputs(const TetMesh& input_tets, const Eigen::MatrixX3d& positions, int n_surface_vertices,
                              const HexMeshingOptions& options) {
  options.validate();
  if (positions.rows() != input_tets.V.rows() || input_tets.T.rows() == 0)
    throw InvalidInputError("build_hex_mesh: the quantised PolyCube is not of this tet mesh");
  if (n_surface_vertices <= 0 || n_surface_vertices > input_tets.V.rows())
    throw InvalidInputError("build_hex_mesh: bad number of surface vertices");
}

}  // namespace

HexMeshingResult build_hex_mesh(const TetMesh& input_tets, const Eigen::MatrixX3d& quantized, int n_surface_vertices,
                                const HexMeshingOptions& options) {
  check_hex_meshing_inputs(input_tets, quantized, n_surface_vertices, options);
  return build_hex_mesh_located(input_tets, TetBins(quantized, input_tets.T), n_surface_vertices, options);
}

HexMeshingResult build_hex_mesh(const TetMesh& input_tets, const Eigen::MatrixX3d& polycube_positions,
                                const PolycubeQuantizationResult& quantization, int n_surface_vertices,
                                const HexMeshingOptions& options) {
  using Location = HexMeshingOptions::Location;
  if (options.location == Location::quantised_tets)
    return build_hex_mesh(input_tets, quantization.V, n_surface_vertices, options);
  check_hex_meshing_inputs(input_tets, polycube_positions, n_surface_vertices, options);
  // The bins hold each tet by the box of its vertices' exact images (not the untangled V).
  Eigen::MatrixX3d exact_images(polycube_positions.rows(), 3);
  for (Eigen::Index v = 0; v < polycube_positions.rows(); ++v)
    exact_images.row(v) = polycube_to_grid(quantization, polycube_positions.row(v).transpose()).transpose();
  const TetBins exact(exact_images, input_tets.T, &polycube_positions, &quantization);
  if (options.location == Location::exact_inverse)
    return build_hex_mesh_located(input_tets, exact, n_surface_vertices, options);
  if (quantization.V.rows() != input_tets.V.rows())
    throw InvalidInputError("build_hex_mesh: the quantised PolyCube is not of this tet mesh");
  const TetBins straight(quantization.V, input_tets.T);
  const FoldAwareLocator locator(straight, exact,
                                 folded_cells(quantization.V, exact_images, input_tets.T, quantization.flipped_triangles,
                                              straight.lo(), straight.size(), options.folded_region_rings));
  logger().debug("hex meshing: {} of {} grid cells located through the exact inverse (folded quantised tets)",
                 locator.n_exact_cells(), straight.size().prod());
  return build_hex_mesh_located(input_tets, locator, n_surface_vertices, options);
}

}  // namespace polyskel::polycut
