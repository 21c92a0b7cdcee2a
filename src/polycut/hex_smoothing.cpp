// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/polycut/hex_smoothing.h"

#include <array>
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <tuple>
#include <utility>
#include <vector>

#include "polycut/detail/chart_projection.h"
#include "polycut/detail/foldover_free_map.h"
#include "polycut/detail/hex_soft_min.h"
#include "polycut/detail/triangle_bvh.h"
#include "polyskel/core/error.h"
#include "polyskel/core/log.h"
#include "polyskel/polycut/hex_quality.h"

namespace polyskel::polycut {

void HexSmoothingOptions::validate() const {
  if (!(quality_threshold >= 0.0)) throw InvalidInputError("HexSmoothingOptions.quality_threshold must be >= 0");
  if (rings < 0) throw InvalidInputError("HexSmoothingOptions.rings must be >= 0");
  if (slide_rounds < 1) throw InvalidInputError("HexSmoothingOptions.slide_rounds must be >= 1");
  if (!(slide_reach >= 0.0)) throw InvalidInputError("HexSmoothingOptions.slide_reach must be >= 0");
  if (worst_hex_sweeps < 0) throw InvalidInputError("HexSmoothingOptions.worst_hex_sweeps must be >= 0");
  if (search_rounds < 1) throw InvalidInputError("HexSmoothingOptions.search_rounds must be >= 1");
  if (patch_rounds < 0) throw InvalidInputError("HexSmoothingOptions.patch_rounds must be >= 0");
  if (patch_rings < 0) throw InvalidInputError("HexSmoothingOptions.patch_rings must be >= 0");
  if (!(patch_reach > 0.0)) throw InvalidInputError("HexSmoothingOptions.patch_reach must be > 0");
  if (!(worst_hex_reach >= 0.0)) throw InvalidInputError("HexSmoothingOptions.worst_hex_reach must be >= 0");
  if (!(fidelity_tolerance >= 0.0)) throw InvalidInputError("HexSmoothingOptions.fidelity_tolerance must be >= 0");
}

namespace {

/// The three edge neighbours of each hex corner, right-handed (VTK/MEDIT order, as hex_quality).
constexpr std::array<std::array<int, 3>, 8> kCornerNeighbours = {
    {{1, 3, 4}, {2, 0, 5}, {3, 1, 6}, {0, 2, 7}, {7, 5, 0}, {4, 6, 1}, {5, 7, 2}, {6, 4, 3}}};

double corner_determinant(const Eigen::MatrixX3d& V, const HexMesh& hexes, int h, int c) {
  const auto& n = kCornerNeighbours[static_cast<size_t>(c)];
  const Vec3 o = V.row(hexes.H(h, c)).transpose();
  const Vec3 e1 = V.row(hexes.H(h, n[0])).transpose() - o, e2 = V.row(hexes.H(h, n[1])).transpose() - o,
             e3 = V.row(hexes.H(h, n[2])).transpose() - o;
  return e1.dot(e2.cross(e3));
}

int count_inverted_corners(const HexMesh& hexes, const Eigen::MatrixX3d& V) {
  int n = 0;
  for (int h = 0; h < hexes.H.rows(); ++h)
    for (int c = 0; c < 8; ++c) n += corner_determinant(V, hexes, h, c) > 0.0 ? 0 : 1;
  return n;
}

/// Vertices of the hexes below the quality threshold, grown by `rings` rings (hexes sharing a vertex).
std::vector<char> smoothing_region(const HexMesh& hexes, const HexSmoothingOptions& options) {
  const Eigen::VectorXd quality = hex_scaled_jacobians(hexes);
  std::vector<char> in_region(static_cast<size_t>(hexes.V.rows()), 0);
  for (int h = 0; h < hexes.H.rows(); ++h)
    if (quality(h) < options.quality_threshold)
      for (int c = 0; c < 8; ++c) in_region[static_cast<size_t>(hexes.H(h, c))] = 1;
  for (int ring = 0; ring < options.rings; ++ring) {
    std::vector<char> grown = in_region;
    for (int h = 0; h < hexes.H.rows(); ++h) {
      bool touches = false;
      for (int c = 0; c < 8; ++c) touches = touches || in_region[static_cast<size_t>(hexes.H(h, c))] != 0;
      if (touches)
        for (int c = 0; c < 8; ++c) grown[static_cast<size_t>(hexes.H(h, c))] = 1;
    }
    in_region.swap(grown);
  }
  return in_region;
}

/// The corner tets of every hex with a moving vertex, against a cube corner of the mean hex size.
std::vector<detail::MapSimplex<3>> corner_simplices(const HexMesh& hexes, const std::vector<char>& moving) {
  double volume = 0.0;  // mean of the corner determinants: exact for parallelepipeds
  for (int h = 0; h < hexes.H.rows(); ++h)
    for (int c = 0; c < 8; ++c) volume += corner_determinant(hexes.V, hexes, h, c) / 8.0;
  const double size = std::cbrt(std::abs(volume) / static_cast<double>(hexes.H.rows()));
  std::vector<detail::MapSimplex<3>> simplices;
  simplices.reserve(static_cast<size_t>(hexes.H.rows()) * 8);
  for (int h = 0; h < hexes.H.rows(); ++h)
    for (int c = 0; c < 8; ++c) {
      const auto& n = kCornerNeighbours[static_cast<size_t>(c)];
      detail::MapSimplex<3> simplex;
      simplex.vertices = {hexes.H(h, c), hexes.H(h, n[0]), hexes.H(h, n[1]), hexes.H(h, n[2])};
      simplex.axes = {0, 1, 2};
      bool has_moving = false;
      for (int v : simplex.vertices) has_moving = has_moving || moving[static_cast<size_t>(v)] != 0;
      if (!has_moving) continue;
      detail::set_reference<3>(simplex, size * Eigen::Matrix3d::Identity());
      simplices.push_back(simplex);
    }
  return simplices;
}

/// A hex boundary vertex that slides on one chart of the input, or on the curve between two
/// charts (the preimage of a PolyCube edge).
struct Slider {
  int vertex = -1;
  int chart = -1;
  int second_chart = -1;  ///< -1: on the chart (on the whole surface when chart is -1 too)
  Vec3 origin = Vec3::Zero();  ///< where the map put it
  double reach = 0.0;          ///< how far from `origin` it may go
  /// Its moves in the worst-hex search may not bring its quads further from the input at all
  /// (not even within the fidelity tolerance): a corner on a crease, which its quads would cut.
  bool strict_fidelity = false;
};

/// Per vertex, the length of its shortest hex edge, or the mean length of its hex edges.
std::vector<double> hex_edge_lengths(const HexMesh& hexes, bool mean) {
  const auto n = static_cast<size_t>(hexes.V.rows());
  std::vector<double> length(n, mean ? 0.0 : std::numeric_limits<double>::infinity());
  std::vector<int> count(n, 0);
  for (int h = 0; h < hexes.H.rows(); ++h)
    for (int c = 0; c < 8; ++c)
      for (int k : kCornerNeighbours[static_cast<size_t>(c)]) {
        const double l = (hexes.V.row(hexes.H(h, k)) - hexes.V.row(hexes.H(h, c))).norm();
        const auto v = static_cast<size_t>(hexes.H(h, c));
        length[v] = mean ? length[v] + l : std::min(length[v], l);
        ++count[v];
      }
  if (mean)
    for (size_t v = 0; v < n; ++v) length[v] /= std::max(count[v], 1);
  return length;
}

/// Label (0..5 = +X, -X, +Y, -Y, +Z, -Z) of an outward boundary quad from its PolyCube normal.
int quad_label(const Eigen::MatrixX3d& grid_V, const QuadMatrix& quads, Eigen::Index q) {
  const Vec3 o = grid_V.row(quads(q, 0)).transpose();
  const Vec3 n = (grid_V.row(quads(q, 1)).transpose() - o).cross(grid_V.row(quads(q, 3)).transpose() - o);
  int axis = 0;
  n.cwiseAbs().maxCoeff(&axis);
  return 2 * axis + (n(axis) > 0.0 ? 0 : 1);
}

/// Boundary vertices of the region and where they slide: on one PolyCube face (one quad label)
/// on that chart; on one PolyCube edge (two labels) along the curve between its two charts when
/// the input is creased there (normals more than `feature_angle` apart), else on the whole
/// surface, as a PolyCube corner (three labels) on a smooth part; creased corners stay. On
/// organic inputs the chart boundaries are no features, and the hexes at PolyCube edges and
/// corners are the worst when their vertices must follow them.
std::vector<Slider> boundary_sliders(const HexMesh& hexes, const QuadMatrix& quads, const HexBoundarySupport& support,
                                     const detail::ChartProjection& projection, const std::vector<char>& in_region,
                                     double tolerance, const HexSmoothingOptions& options) {
  const std::vector<double> shortest_edge = hex_edge_lengths(hexes, false);
  const double cos_feature = std::cos(options.feature_angle_deg * 3.14159265358979323846 / 180.0);
  std::vector<int> label_mask(static_cast<size_t>(hexes.V.rows()), 0);
  for (Eigen::Index q = 0; q < quads.rows(); ++q) {
    const int bit = 1 << quad_label(support.grid_V, quads, q);
    for (int c = 0; c < 4; ++c) label_mask[static_cast<size_t>(quads(q, c))] |= bit;
  }
  std::vector<Slider> sliders;
  for (int v = 0; v < hexes.V.rows(); ++v) {
    const int mask = label_mask[static_cast<size_t>(v)];
    if (mask == 0 || !in_region[static_cast<size_t>(v)]) continue;
    std::vector<int> labels;
    for (int l = 0; l < 6; ++l)
      if (mask & (1 << l)) labels.push_back(l);
    const Vec3 p = hexes.V.row(v).transpose();
    // The charts under the vertex, one per label (the map put it on all of them).
    std::vector<int> charts;
    for (int l : labels) {
      const std::optional<detail::ChartProjection::Foot> foot = projection.nearest_on_label(p, l);
      if (foot && foot->distance <= tolerance) charts.push_back(foot->chart);
    }
    if (charts.size() != labels.size() || labels.size() > 3) continue;
    int n_creased = 0;
    bool opposite_creased = false;
    for (size_t a = 0; a < charts.size(); ++a)
      for (size_t b = a + 1; b < charts.size(); ++b)
        if (projection.chart_normal(p, charts[a]).dot(projection.chart_normal(p, charts[b])) < cos_feature) {
          ++n_creased;
          opposite_creased = opposite_creased || labels[a] / 2 == labels[b] / 2;
        }
    Slider slider{v, -1, -1, p, options.slide_reach * shortest_edge[static_cast<size_t>(v)]};
    if (labels.size() == 1) {
      slider.chart = charts[0];
    } else if (opposite_creased || (labels.size() == 3 && n_creased == 3)) {
      continue;  // a feature corner (three creases meet), or a crease between opposite labels: stays
    } else if (labels.size() == 2 && n_creased > 0) {
      const std::optional<detail::ChartProjection::Foot> foot = projection.nearest_on_curve(p, labels[0], labels[1]);
      if (!foot || foot->distance > tolerance) continue;
      slider.chart = foot->chart;
      slider.second_chart = foot->second_chart;
    } else if (n_creased > 0) {
      // A PolyCube corner on a crease of the input that is no corner of it (one or two of its
      // three chart pairs creased: a thin part's rim meeting its side on a coarse tessellation,
      // a corner placed along a CAD edge). Fixed, it keeps the angles the map gave its three
      // quads, and a quad angle a bounds the scaled Jacobian by sin(a) (bunny: 167 degrees,
      // SJ 0.061). It slides on the surface in the worst-hex search only, and only where its
      // quads come no further from the input than they were (they would cut the crease).
      slider.strict_fidelity = true;
    }
    sliders.push_back(slider);
  }
  return sliders;
}

/// Orthonormal frame whose first rows span the directions a slider moves in: the tangent plane
/// of a chart (normal last) or the tangent of a curve (first).
Eigen::Matrix3d sliding_frame(const Vec3& direction) {
  const Vec3 d = direction.normalized();
  const Vec3 helper = std::abs(d.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3 u = d.cross(helper).normalized(), w = d.cross(u);
  Eigen::Matrix3d R;
  R.row(0) = u.transpose();
  R.row(1) = w.transpose();
  R.row(2) = d.transpose();
  return R;
}

/// Closest point of the slider's chart or curve to p, within its reach of where it started:
/// sliding is for the shape of the boundary hexes, not for moving the hex boundary along the
/// input (free sliding lets quads grow over curved tips and cut them: spot 1.6% -> 5.4% Hausdorff).
Vec3 slide_to(const detail::ChartProjection& projection, const Slider& s, const Vec3& p) {
  Vec3 q = projection.project(p, s.chart, s.second_chart).point;
  const Vec3 offset = q - s.origin;
  if (offset.norm() > s.reach) q = projection.project(s.origin + s.reach * offset.normalized(), s.chart, s.second_chart).point;
  return q;
}

/// The moving directions of each slider at its current position (rows of its frame).
void update_frames(const detail::ChartProjection& projection, const std::vector<Slider>& sliders,
                   const Eigen::MatrixX3d& V, std::vector<Eigen::Matrix3d>& frames) {
  for (const Slider& s : sliders) {
    const detail::ChartProjection::Foot foot = projection.project(V.row(s.vertex).transpose(), s.chart, s.second_chart);
    Eigen::Matrix3d& frame = frames[static_cast<size_t>(s.vertex)];
    frame = sliding_frame(foot.direction);
    if (s.second_chart >= 0) frame.row(0).swap(frame.row(2));  // a curve: along its tangent
  }
}

struct MeshState {
  Eigen::MatrixX3d V;
  int n_inverted_corners = 0;
  double min_scaled_jacobian = -1.0;
  [[nodiscard]] bool better_than(const MeshState& other) const {
    return n_inverted_corners < other.n_inverted_corners ||
           (n_inverted_corners == other.n_inverted_corners && min_scaled_jacobian > other.min_scaled_jacobian);
  }
};

MeshState measure(const HexMesh& topology, const Eigen::MatrixX3d& V) {
  HexMesh mesh{V, topology.H};
  return {V, count_inverted_corners(mesh, V), hex_scaled_jacobians(mesh).minCoeff()};
}

/// After a pass: keeps the hexes' new positions if they beat `best` (which then takes them),
/// otherwise puts `best` back.
void keep_the_better(HexMesh& hexes, MeshState& best) {
  MeshState now = measure(hexes, hexes.V);
  if (best.better_than(now)) {
    hexes.V = best.V;
  } else {
    best = std::move(now);
  }
}

/// Hexes of each vertex (compressed rows).
std::pair<std::vector<int>, std::vector<int>> vertex_hexes(const HexMesh& hexes) {
  std::vector<int> offsets(static_cast<size_t>(hexes.V.rows()) + 1, 0), items;
  for (Eigen::Index k = 0; k < hexes.H.size(); ++k) ++offsets[static_cast<size_t>(hexes.H.data()[k]) + 1];
  for (size_t v = 1; v < offsets.size(); ++v) offsets[v] += offsets[v - 1];
  items.resize(static_cast<size_t>(offsets.back()));
  std::vector<int> fill(offsets.begin(), offsets.end() - 1);
  for (int h = 0; h < hexes.H.rows(); ++h)
    for (int c = 0; c < 8; ++c) items[static_cast<size_t>(fill[static_cast<size_t>(hexes.H(h, c))]++)] = h;
  return {offsets, items};
}

/// For the one-vertex moves: the hexes of each vertex (the smallest scaled Jacobian among them is
/// what a move must raise or keep) and the slider of each vertex (-1: none).
struct VertexMoves {
  VertexMoves(const HexMesh& hexes, const std::vector<Slider>& sliders)
      : slider_of(static_cast<size_t>(hexes.V.rows()), -1) {
    std::tie(offsets, items) = vertex_hexes(hexes);
    for (size_t k = 0; k < sliders.size(); ++k) slider_of[static_cast<size_t>(sliders[k].vertex)] = static_cast<int>(k);
  }
  [[nodiscard]] double local_min(const HexMesh& hexes, int v) const {
    double worst = 1.0;
    for (int k = offsets[static_cast<size_t>(v)]; k < offsets[static_cast<size_t>(v) + 1]; ++k)
      worst = std::min(worst, hex_scaled_jacobian(hexes.V, hexes.H, items[static_cast<size_t>(k)]));
    return worst;
  }
  std::vector<int> offsets, items, slider_of;
};

/// How far the hex boundary around one vertex is from the input, both ways: samples of the
/// vertex's boundary quads (edge midpoints, centre, quarter points) to the input surface, and the
/// input points (vertices, triangle centroids) nearest to these quads to the quads. The moves of
/// the worst-hex search keep it within max(its value before the move, `tolerance`), so the
/// boundary may slide further for the shape of its hexes without cutting the input's tips.
class LocalFidelity {
 public:
  LocalFidelity(const HexMesh& hexes, const QuadMatrix& quads, const TriMesh& surface,
                const detail::ChartProjection& projection)
      : quads_(quads), projection_(projection) {
    std::vector<int> count(static_cast<size_t>(hexes.V.rows()) + 1, 0);
    for (Eigen::Index k = 0; k < quads.size(); ++k) ++count[static_cast<size_t>(quads.data()[k]) + 1];
    for (size_t v = 1; v < count.size(); ++v) count[v] += count[v - 1];
    quad_offsets_ = count;
    quad_items_.resize(static_cast<size_t>(count.back()));
    for (Eigen::Index q = 0; q < quads.rows(); ++q)
      for (int c = 0; c < 4; ++c) quad_items_[static_cast<size_t>(count[static_cast<size_t>(quads(q, c))]++)] = static_cast<int>(q);
    Eigen::MatrixX3i triangles(2 * quads.rows(), 3);
    for (Eigen::Index q = 0; q < quads.rows(); ++q) {
      triangles.row(2 * q) << quads(q, 0), quads(q, 1), quads(q, 2);
      triangles.row(2 * q + 1) << quads(q, 0), quads(q, 2), quads(q, 3);
    }
    const detail::TriangleBvh boundary(hexes.V, triangles);
    points_of_quad_.resize(static_cast<size_t>(quads.rows()));
    auto own = [&](const Vec3& p) {
      const int face = boundary.closest(p).face;
      if (face >= 0) points_of_quad_[static_cast<size_t>(face / 2)].push_back(p);
    };
    for (int v = 0; v < surface.n_vertices(); ++v) own(surface.vertex(v));
    for (int f = 0; f < surface.n_faces(); ++f)
      own((surface.vertex(surface.F(f, 0)) + surface.vertex(surface.F(f, 1)) + surface.vertex(surface.F(f, 2))) / 3.0);
  }

  /// Input points farther than `tolerance` from the quad they are nearest to, with that quad,
  /// farthest first.
  [[nodiscard]] std::vector<std::pair<Vec3, int>> far_points(const Eigen::MatrixX3d& V, double tolerance) const {
    std::vector<std::tuple<double, int, Vec3>> far;
    for (size_t q = 0; q < points_of_quad_.size(); ++q)
      for (const Vec3& p : points_of_quad_[q]) {
        const auto i = static_cast<Eigen::Index>(q);
        const Vec3 a = V.row(quads_(i, 0)).transpose(), b = V.row(quads_(i, 1)).transpose(),
                   c = V.row(quads_(i, 2)).transpose(), d = V.row(quads_(i, 3)).transpose();
        const double distance = std::min((detail::closest_point_on_triangle(p, a, b, c) - p).norm(),
                                         (detail::closest_point_on_triangle(p, a, c, d) - p).norm());
        if (distance > tolerance) far.emplace_back(-distance, static_cast<int>(q), p);
      }
    std::sort(far.begin(), far.end(), [](const auto& x, const auto& y) {
      return std::get<0>(x) < std::get<0>(y) || (std::get<0>(x) == std::get<0>(y) && std::get<1>(x) < std::get<1>(y));
    });
    std::vector<std::pair<Vec3, int>> result;
    for (const auto& [distance, q, p] : far) result.emplace_back(p, q);
    return result;
  }

  [[nodiscard]] bool on_boundary(int v) const { return quad_offsets_[static_cast<size_t>(v) + 1] > quad_offsets_[static_cast<size_t>(v)]; }

  [[nodiscard]] double deviation(const Eigen::MatrixX3d& V, int v) const {
    double worst = 0.0;
    const int first = quad_offsets_[static_cast<size_t>(v)], last = quad_offsets_[static_cast<size_t>(v) + 1];
    for (int k = first; k < last; ++k) {
      const int q = quad_items_[static_cast<size_t>(k)];
      std::array<Vec3, 4> c;
      for (int i = 0; i < 4; ++i) c[static_cast<size_t>(i)] = V.row(quads_(q, i)).transpose();
      const Vec3 centre = (c[0] + c[1] + c[2] + c[3]) / 4.0;
      for (size_t i = 0; i < 4; ++i) {
        worst = std::max(worst, projection_.project((c[i] + c[(i + 1) % 4]) / 2.0, -1).distance);
        worst = std::max(worst, projection_.project((c[i] + centre) / 2.0, -1).distance);
      }
      worst = std::max(worst, projection_.project(centre, -1).distance);
    }
    for (int k = first; k < last; ++k)
      for (const Vec3& p : points_of_quad_[static_cast<size_t>(quad_items_[static_cast<size_t>(k)])]) {
        double nearest = std::numeric_limits<double>::infinity();
        for (int j = first; j < last && nearest > worst; ++j) {
          const int q = quad_items_[static_cast<size_t>(j)];
          for (const auto& t : {std::array<int, 3>{0, 1, 2}, std::array<int, 3>{0, 2, 3}}) {
            const Vec3 x = detail::closest_point_on_triangle(p, V.row(quads_(q, t[0])).transpose(),
                                                             V.row(quads_(q, t[1])).transpose(), V.row(quads_(q, t[2])).transpose());
            nearest = std::min(nearest, (x - p).norm());
          }
        }
        worst = std::max(worst, nearest);
      }
    return worst;
  }

 private:
  const QuadMatrix& quads_;
  const detail::ChartProjection& projection_;
  std::vector<int> quad_offsets_, quad_items_;
  std::vector<std::vector<Vec3>> points_of_quad_;
};

/// Greedy local search on the corners of the hexes below `threshold`, worst first: each vertex
/// moves along its allowed directions (frame rows with a nonzero mask; sliders are projected back)
/// by halving fractions of its mean edge length whenever that raises the smallest scaled Jacobian of
/// its hexes. The energy smoothing lowers a sum, which leaves single poor hexes; this raises the
/// minimum directly (a pattern search on max-min quality, as in Knupp's untangling practice).
int raise_worst_hexes(HexMesh& hexes, const std::vector<Eigen::Matrix3d>& frames,
                      const Eigen::Matrix<char, Eigen::Dynamic, 3>& local_mask, const std::vector<Slider>& sliders,
                      const detail::ChartProjection* projection, const LocalFidelity* fidelity, double tolerance,
                      const HexSmoothingOptions& options) {
  const VertexMoves moves(hexes, sliders);
  auto local_min = [&](int v) { return moves.local_min(hexes, v); };
  const std::vector<int>& slider_of = moves.slider_of;
  int n_moves = 0;
  for (int sweep = 0; sweep < options.worst_hex_sweeps; ++sweep) {
    // Steps in the mean edge length at the vertex: where the map squeezes the hexes (a convex
    // PolyCube corner on a thin part), the shortest edge is a small fraction of the others.
    const std::vector<double> mean_edge = hex_edge_lengths(hexes, true);
    const Eigen::VectorXd quality = hex_scaled_jacobians(hexes);
    std::vector<int> poor;
    for (int h = 0; h < hexes.H.rows(); ++h)
      if (quality(h) < options.worst_hex_threshold) poor.push_back(h);
    std::stable_sort(poor.begin(), poor.end(), [&](int a, int b) { return quality(a) < quality(b); });
    std::vector<char> seen(static_cast<size_t>(hexes.V.rows()), 0);
    int sweep_moves = 0;
    for (int h : poor)
      for (int c = 0; c < 8; ++c) {
        const int v = hexes.H(h, c);
        if (seen[static_cast<size_t>(v)] || !local_mask.row(v).any()) continue;
        seen[static_cast<size_t>(v)] = 1;
        double current = local_min(v);
        const double edge = mean_edge[static_cast<size_t>(v)];
        const bool guarded = fidelity != nullptr && fidelity->on_boundary(v);
        const int own = slider_of[static_cast<size_t>(v)];
        const bool strict = own >= 0 && sliders[static_cast<size_t>(own)].strict_fidelity;
        const double allowed = guarded ? std::max(strict ? 0.0 : tolerance, fidelity->deviation(hexes.V, v)) : 0.0;
        for (double fraction = 0.2; fraction > 0.01; fraction *= 0.5)
          for (int j = 0; j < 3; ++j) {
            if (!local_mask(v, j)) continue;
            for (double sign : {1.0, -1.0}) {
              const Eigen::RowVector3d before = hexes.V.row(v);
              Vec3 p = before.transpose() + sign * fraction * edge * frames[static_cast<size_t>(v)].row(j).transpose();
              const int s = slider_of[static_cast<size_t>(v)];
              if (s >= 0) p = slide_to(*projection, sliders[static_cast<size_t>(s)], p);
              hexes.V.row(v) = p.transpose();
              const double trial = local_min(v);
              if (trial > current + 1e-12 && (!guarded || fidelity->deviation(hexes.V, v) <= allowed)) {
                current = trial;
                ++sweep_moves;
              } else {
                hexes.V.row(v) = before;
              }
            }
          }
      }
    n_moves += sweep_moves;
    if (sweep_moves == 0) break;
  }
  return n_moves;
}

/// The poor hexes (below `threshold`) in groups joined by shared vertices, worst group first.
std::vector<std::vector<int>> poor_hex_groups(const HexMesh& hexes, const Eigen::VectorXd& quality, double threshold) {
  const auto [offsets, items] = vertex_hexes(hexes);
  std::vector<int> group(static_cast<size_t>(hexes.H.rows()), -1);
  std::vector<std::vector<int>> groups;
  for (int seed = 0; seed < hexes.H.rows(); ++seed) {
    if (quality(seed) >= threshold || group[static_cast<size_t>(seed)] >= 0) continue;
    const int id = static_cast<int>(groups.size());
    groups.emplace_back();
    std::vector<int> stack{seed};
    group[static_cast<size_t>(seed)] = id;
    while (!stack.empty()) {
      const int h = stack.back();
      stack.pop_back();
      groups.back().push_back(h);
      for (int c = 0; c < 8; ++c) {
        const auto v = static_cast<size_t>(hexes.H(h, c));
        for (int k = offsets[v]; k < offsets[v + 1]; ++k) {
          const int other = items[static_cast<size_t>(k)];
          if (quality(other) < threshold && group[static_cast<size_t>(other)] < 0) {
            group[static_cast<size_t>(other)] = id;
            stack.push_back(other);
          }
        }
      }
    }
    std::sort(groups.back().begin(), groups.back().end());
  }
  auto worst = [&](const std::vector<int>& g) {
    double w = 1.0;
    for (int h : g) w = std::min(w, quality(h));
    return w;
  };
  std::stable_sort(groups.begin(), groups.end(), [&](const auto& a, const auto& b) { return worst(a) < worst(b); });
  return groups;
}

/// The vertices of `seed_hexes` and of the hexes within `rings` rings of them, in index order.
std::vector<int> vertices_around(const HexMesh& hexes, const std::vector<int>& offsets, const std::vector<int>& items,
                                 const std::vector<int>& seed_hexes, int rings) {
  std::vector<char> in(static_cast<size_t>(hexes.V.rows()), 0);
  std::vector<int> vertices;
  auto add_hex = [&](int h) {
    for (int c = 0; c < 8; ++c) {
      const int v = hexes.H(h, c);
      if (!in[static_cast<size_t>(v)]) {
        in[static_cast<size_t>(v)] = 1;
        vertices.push_back(v);
      }
    }
  };
  for (int h : seed_hexes) add_hex(h);
  for (int ring = 0; ring < rings; ++ring) {
    const std::vector<int> current = vertices;
    for (int v : current)
      for (int k = offsets[static_cast<size_t>(v)]; k < offsets[static_cast<size_t>(v) + 1]; ++k) add_hex(items[static_cast<size_t>(k)]);
  }
  std::sort(vertices.begin(), vertices.end());
  return vertices;
}

/// The patch vertices that move (reach > 0) with their allowed directions (frame rows with a
/// nonzero mask) at the current positions; sliders are placed on the input inside the optimisation.
std::vector<detail::PatchVertex> patch_vertices(const HexMesh& hexes, const std::vector<int>& vertices,
                                                const std::vector<double>& reach, const std::vector<Eigen::Matrix3d>& frames,
                                                const Eigen::Matrix<char, Eigen::Dynamic, 3>& local_mask,
                                                const std::vector<Slider>& sliders, const std::vector<int>& slider_of,
                                                const detail::ChartProjection* projection) {
  const std::vector<double> mean_edge = hex_edge_lengths(hexes, true);
  std::vector<detail::PatchVertex> patch;
  for (size_t i = 0; i < vertices.size(); ++i) {
    if (!(reach[i] > 0.0)) continue;
    const int v = vertices[i];
    detail::PatchVertex pv;
    pv.vertex = v;
    pv.length = mean_edge[static_cast<size_t>(v)];
    pv.reach = reach[i];
    for (int j = 0; j < 3; ++j)
      if (local_mask(v, j)) {
        pv.directions.conservativeResize(pv.directions.rows() + 1, 3);
        pv.directions.row(pv.directions.rows() - 1) = frames[static_cast<size_t>(v)].row(j);
      }
    const int s = slider_of[static_cast<size_t>(v)];
    if (s >= 0) {
      const Slider* slider = &sliders[static_cast<size_t>(s)];
      pv.place = [slider, projection](const Vec3& p) { return slide_to(*projection, *slider, p); };
    }
    patch.push_back(std::move(pv));
  }
  return patch;
}

/// Joint moves of the vertices around each group of poor hexes (below `worst_hex_threshold`, the
/// vertices within `patch_rings` rings): the soft minimum of their hexes' corner scaled Jacobians
/// is maximised (hex_soft_min.h), each vertex along its allowed directions, sliders on the input
/// (projected, within their reach), `patch_rounds` times from the positions reached (frames and
/// lengths there). The one-vertex search above stalls where neighbouring vertices bound each
/// other's corners; together they move on. A boundary vertex whose quads end further from the
/// input than the search allows it (with the input given) gets a quarter of its reach and the
/// patch starts again, up to `kPatchAttempts` times (then it stays); the patch is kept only if the
/// smallest scaled Jacobian of its hexes rose.
int raise_worst_patches(HexMesh& hexes, std::vector<Eigen::Matrix3d>& frames,
                        const Eigen::Matrix<char, Eigen::Dynamic, 3>& local_mask, const std::vector<Slider>& sliders,
                        const detail::ChartProjection* projection, const LocalFidelity* fidelity, double tolerance,
                        const HexSmoothingOptions& options) {
  constexpr int kPatchAttempts = 4;
  if (options.patch_rounds == 0) return 0;
  const VertexMoves moves(hexes, sliders);
  const std::vector<int>& slider_of = moves.slider_of;
  const std::vector<std::vector<int>> groups = poor_hex_groups(hexes, hex_scaled_jacobians(hexes), options.worst_hex_threshold);
  int n_kept = 0;
  for (const std::vector<int>& group : groups) {
    std::vector<int> vertices;
    for (int v : vertices_around(hexes, moves.offsets, moves.items, group, options.patch_rings))
      if (local_mask.row(v).any()) vertices.push_back(v);
    if (vertices.empty()) continue;
    std::vector<int> measured;  // every hex with a moving vertex
    for (int v : vertices)
      for (int k = moves.offsets[static_cast<size_t>(v)]; k < moves.offsets[static_cast<size_t>(v) + 1]; ++k)
        measured.push_back(moves.items[static_cast<size_t>(k)]);
    std::sort(measured.begin(), measured.end());
    measured.erase(std::unique(measured.begin(), measured.end()), measured.end());
    const double before = detail::smallest_scaled_jacobian(hexes.V, hexes.H, measured);
    std::vector<Eigen::RowVector3d> start;
    std::vector<Eigen::Matrix3d> start_frames;
    std::vector<double> allowed(vertices.size(), std::numeric_limits<double>::infinity());  // as in the search
    for (size_t i = 0; i < vertices.size(); ++i) {
      const int v = vertices[i], s = slider_of[static_cast<size_t>(v)];
      start.push_back(hexes.V.row(v));
      start_frames.push_back(frames[static_cast<size_t>(v)]);
      if (fidelity == nullptr || !fidelity->on_boundary(v)) continue;
      const bool strict = s >= 0 && sliders[static_cast<size_t>(s)].strict_fidelity;
      allowed[i] = std::max(strict ? 0.0 : tolerance, fidelity->deviation(hexes.V, v));
    }
    // A boundary vertex whose quads end too far from the input goes back along its move (half, a
    // quarter, an eighth of it kept, else all the way) and is held there while the others move
    // on from where they are; what still violates the guard after the last attempt goes back.
    std::vector<double> reach(vertices.size(), options.patch_reach);
    auto violates = [&](size_t i) { return std::isfinite(allowed[i]) && fidelity->deviation(hexes.V, vertices[i]) > allowed[i]; };
    for (int attempt = 0; attempt < kPatchAttempts; ++attempt) {
      for (int round = 0; round < options.patch_rounds; ++round) {
        const std::vector<detail::PatchVertex> patch =
            patch_vertices(hexes, vertices, reach, frames, local_mask, sliders, slider_of, projection);
        const double reached = detail::maximise_soft_min_scaled_jacobian(hexes.V, hexes.H, measured, patch);
        logger().debug("patch of {} vertices, {} hexes, attempt {} round {}: {} -> {}", patch.size(), measured.size(), attempt,
                       round, before, reached);
        for (const detail::PatchVertex& pv : patch) {
          const int s = slider_of[static_cast<size_t>(pv.vertex)];
          if (s >= 0) update_frames(*projection, {sliders[static_cast<size_t>(s)]}, hexes.V, frames);
        }
      }
      bool violated = false;
      for (size_t i = 0; i < vertices.size(); ++i) {
        if (!(reach[i] > 0.0) || !violates(i)) continue;
        const int v = vertices[i], s = slider_of[static_cast<size_t>(v)];
        const Vec3 moved = hexes.V.row(v).transpose(), origin = start[i].transpose();
        hexes.V.row(v) = start[i];
        for (double kept : {0.5, 0.25, 0.125}) {
          const Vec3 p = origin + kept * (moved - origin);
          hexes.V.row(v) = (s >= 0 ? slide_to(*projection, sliders[static_cast<size_t>(s)], p) : p).transpose();
          if (!violates(i)) break;
          hexes.V.row(v) = start[i];
        }
        reach[i] = 0.0;
        violated = true;
      }
      if (!violated) break;
    }
    for (bool reverted = true; reverted;) {  // neighbours moved later may have pushed a held vertex's quads out
      reverted = false;
      for (size_t i = 0; i < vertices.size(); ++i)
        if (hexes.V.row(vertices[i]) != start[i] && violates(i)) {
          hexes.V.row(vertices[i]) = start[i];
          reverted = true;
        }
    }
    const double after = detail::smallest_scaled_jacobian(hexes.V, hexes.H, measured);
    logger().debug("patch: {} -> {} within the fidelity guard", before, after);
    if (after > before + 1e-12) {
      ++n_kept;
    } else {
      for (size_t i = 0; i < vertices.size(); ++i) {
        hexes.V.row(vertices[i]) = start[i];
        frames[static_cast<size_t>(vertices[i])] = start_frames[i];
      }
    }
  }
  return n_kept;
}

/// Where an input point is farther than `tolerance` from the hex boundary (a tip or a crease
/// inside a chart cut by a quad), the sliders of its nearest quad, nearest first, move towards it
/// (all the way, half, a quarter; within their reach) when that brings the boundary around them
/// closer to the input and keeps the scaled Jacobian of their hexes at least
/// min(what it was, max(worst_hex_threshold, the mesh minimum)): the minimum never drops.
int reduce_boundary_deviation(HexMesh& hexes, const QuadMatrix& quads, const std::vector<Slider>& sliders,
                              const detail::ChartProjection& projection, const LocalFidelity& fidelity,
                              double tolerance, const HexSmoothingOptions& options) {
  const VertexMoves moves(hexes, sliders);
  auto local_min = [&](int v) { return moves.local_min(hexes, v); };
  const std::vector<int>& slider_of = moves.slider_of;
  const double keep = std::max(options.worst_hex_threshold, hex_scaled_jacobians(hexes).minCoeff());
  int n_moves = 0;
  for (const auto& [p, q] : fidelity.far_points(hexes.V, tolerance)) {
    std::array<int, 4> corners{};
    for (int c = 0; c < 4; ++c) corners[static_cast<size_t>(c)] = quads(q, c);
    std::stable_sort(corners.begin(), corners.end(), [&](int a, int b) {
      return (hexes.V.row(a).transpose() - p).squaredNorm() < (hexes.V.row(b).transpose() - p).squaredNorm();
    });
    for (int v : corners) {
      const int s = slider_of[static_cast<size_t>(v)];
      if (s < 0) continue;
      const double before = fidelity.deviation(hexes.V, v);
      const double floor = std::min(local_min(v), keep);
      const Eigen::RowVector3d start = hexes.V.row(v);
      bool moved = false;
      for (double t : {1.0, 0.5, 0.25}) {
        const Vec3 target = start.transpose() + t * (p - start.transpose());
        hexes.V.row(v) = slide_to(projection, sliders[static_cast<size_t>(s)], target).transpose();
        if (fidelity.deviation(hexes.V, v) < before && local_min(v) >= floor) {
          moved = true;
          break;
        }
        hexes.V.row(v) = start;
      }
      if (moved) {
        ++n_moves;
        break;
      }
    }
  }
  return n_moves;
}

HexSmoothingStats smooth(HexMesh& hexes, const QuadMatrix& boundary_quads, const HexBoundarySupport* support,
                         const HexSmoothingOptions& options) {
  constexpr int kPatchPasses = 3;  // each pass only runs when the previous one raised the minimum
  options.validate();
  HexSmoothingStats stats;
  if (!options.enabled || hexes.H.rows() == 0) return stats;
  const std::vector<char> in_region = smoothing_region(hexes, options);
  std::vector<char> on_boundary(static_cast<size_t>(hexes.V.rows()), 0);
  for (Eigen::Index q = 0; q < boundary_quads.rows(); ++q)
    for (int c = 0; c < 4; ++c) on_boundary[static_cast<size_t>(boundary_quads(q, c))] = 1;
  std::vector<char> moving(static_cast<size_t>(hexes.V.rows()), 0);
  Eigen::Matrix<char, Eigen::Dynamic, 3> local_mask = Eigen::Matrix<char, Eigen::Dynamic, 3>::Zero(hexes.V.rows(), 3);
  for (Eigen::Index v = 0; v < hexes.V.rows(); ++v)
    if (in_region[static_cast<size_t>(v)] && !on_boundary[static_cast<size_t>(v)]) {
      moving[static_cast<size_t>(v)] = 1;
      local_mask.row(v).setOnes();
      ++stats.n_free_vertices;
    }
  const MeshState initial = measure(hexes, hexes.V);
  std::vector<Slider> sliders;
  std::unique_ptr<detail::ChartProjection> projection;
  if (support != nullptr && options.slide_boundary) {
    projection = std::make_unique<detail::ChartProjection>(support->surface, support->labeling, support->chart_of_face);
    const double tolerance = 1e-9 * (hexes.V.colwise().maxCoeff() - hexes.V.colwise().minCoeff()).norm();
    sliders = boundary_sliders(hexes, boundary_quads, *support, *projection, in_region, tolerance, options);
    for (const Slider& s : sliders) {
      if (s.strict_fidelity) continue;  // only in the guarded worst-hex search (below)
      moving[static_cast<size_t>(s.vertex)] = 1;
      local_mask(s.vertex, 0) = 1;
      if (s.second_chart < 0) local_mask(s.vertex, 1) = 1;  // in a tangent plane (a chart or the surface)
    }
    stats.n_sliding_vertices = static_cast<int>(sliders.size());
  }
  // Every boundary vertex, for the fidelity pass (reach measured from where the map put them).
  std::vector<Slider> all_sliders;
  const std::vector<double> initial_mean_edge = hex_edge_lengths(hexes, true);
  const bool fidelity_pass = projection && options.fidelity_tolerance > 0.0;
  if (fidelity_pass) {
    const double tolerance = 1e-9 * (hexes.V.colwise().maxCoeff() - hexes.V.colwise().minCoeff()).norm();
    all_sliders = boundary_sliders(hexes, boundary_quads, *support, *projection,
                                   std::vector<char>(static_cast<size_t>(hexes.V.rows()), 1), tolerance, options);
    for (Slider& slider : all_sliders)
      slider.reach = std::max(slider.reach, options.worst_hex_reach * initial_mean_edge[static_cast<size_t>(slider.vertex)]);
  }
  MeshState best = initial;
  std::vector<Eigen::Matrix3d> frames(static_cast<size_t>(hexes.V.rows()), Eigen::Matrix3d::Identity());
  const bool smoothing = stats.n_free_vertices + stats.n_sliding_vertices > 0;
  if (!smoothing && !fidelity_pass) return stats;
  if (smoothing) {
    const std::vector<detail::MapSimplex<3>> simplices = corner_simplices(hexes, moving);

    // Tethers: at a displacement of `reach`, about the energy of one ideal hex (8 corner tets of
    // weight size^3 / 6 and energy ~3), so the sliders move for poor hexes, not for small gains.
    const double reference_hex_volume = 6.0 * simplices.front().weight;
    std::vector<detail::Tether> tethers;
    for (const Slider& s : sliders)
      if (s.reach > 0.0 && !s.strict_fidelity) tethers.push_back({s.vertex, s.origin, 4.0 * reference_hex_volume / (s.reach * s.reach)});
    Eigen::MatrixX3d V = hexes.V;
    const int rounds = sliders.empty() ? 1 : options.slide_rounds;
    for (int round = 0; round < rounds; ++round) {
      if (projection) update_frames(*projection, sliders, V, frames);
      const detail::FoldoverFreeStats result =
          detail::optimise_foldover_free_in_frames(simplices, frames, local_mask, tethers, V, options.energy);
      logger().debug("hex smoothing round {}: {} free and {} sliding vertices, inverted corners {} -> {}, {} outer iterations",
                     round, stats.n_free_vertices, stats.n_sliding_vertices, result.n_inverted_before,
                     result.n_inverted_after, result.n_outer_iterations);
      // Back onto the input: the tangent moves leave the curved surface by second-order amounts.
      // Unclamped: snapping to the reach here would invert what the optimisation just untangled.
      for (const Slider& s : sliders)
        if (!s.strict_fidelity) V.row(s.vertex) = projection->project(V.row(s.vertex).transpose(), s.chart, s.second_chart).point.transpose();
      MeshState state = measure(hexes, V);
      // A round that does not improve ends the rounds: where inverted corners cannot be untangled
      // each further round would run to the stall criterion again.
      if (!state.better_than(best)) break;
      best = std::move(state);
    }
  }
  hexes.V = best.V;  // never worse than the input: `best` starts there
  // With the input at hand the sliders may go further in the passes below (worst_hex_reach), as
  // long as the hex boundary around them stays as close to the input as before or within the
  // tolerance.
  std::unique_ptr<LocalFidelity> fidelity;
  double tolerance = 0.0;
  if (fidelity_pass) {
    fidelity = std::make_unique<LocalFidelity>(hexes, boundary_quads, support->surface, *projection);
    tolerance = options.fidelity_tolerance * (support->surface.V.colwise().maxCoeff() - support->surface.V.colwise().minCoeff()).norm();
    for (Slider& slider : sliders)
      slider.reach = std::max(slider.reach, options.worst_hex_reach * initial_mean_edge[static_cast<size_t>(slider.vertex)]);
  }
  const bool search = smoothing && options.worst_hex_sweeps > 0;
  if (search && fidelity)  // the corners on a crease join, in their tangent planes, guarded strictly
    for (const Slider& s : sliders)
      if (s.strict_fidelity) local_mask.row(s.vertex) << 1, 1, 0;
  // The search and the fidelity pass alternate: the fidelity pass leaves the hexes it moved at
  // its floor and the search, restarted from there (frames and steps at the new positions),
  // raises them again and often the minimum with them.
  for (int round = 0; round < options.search_rounds; ++round) {
    if (search) {
      if (projection) update_frames(*projection, sliders, hexes.V, frames);  // at the current positions
      // Each move raises the smallest scaled Jacobian of the vertex's hexes, so the mesh minimum
      // never drops; kept unless it inverts more corners (possible only around inverted hexes).
      const int n = raise_worst_hexes(hexes, frames, local_mask, sliders, projection.get(), fidelity.get(), tolerance, options);
      stats.n_worst_hex_moves += n;
      logger().debug("hex smoothing round {}: {} moves raising the worst hexes", round, n);
      keep_the_better(hexes, best);
    }
    if (fidelity) {
      const int n = reduce_boundary_deviation(hexes, boundary_quads, all_sliders, *projection, *fidelity, tolerance, options);
      stats.n_fidelity_moves += n;
      logger().debug("hex smoothing round {}: {} moves bringing the hex boundary closer to the input", round, n);
      keep_the_better(hexes, best);
    }
  }
  // Last, where the one-vertex moves stalled: the vertices around each group of poor hexes move
  // together, then the one-vertex search goes on from there, while a pass raises the minimum.
  for (int pass = 0; search && pass < kPatchPasses; ++pass) {
    if (projection) update_frames(*projection, sliders, hexes.V, frames);
    const double before = best.min_scaled_jacobian;
    const int kept = raise_worst_patches(hexes, frames, local_mask, sliders, projection.get(), fidelity.get(), tolerance, options);
    stats.n_patch_moves += kept;
    stats.n_worst_hex_moves += raise_worst_hexes(hexes, frames, local_mask, sliders, projection.get(), fidelity.get(), tolerance, options);
    keep_the_better(hexes, best);
    logger().debug("hex smoothing patch pass {}: {} patches raised jointly, minimum {} -> {}", pass, kept, before, best.min_scaled_jacobian);
    if (!(best.min_scaled_jacobian > before)) break;
  }
  stats.n_inverted_corners_before = initial.n_inverted_corners;
  stats.n_inverted_corners_after = best.n_inverted_corners;
  return stats;
}

}  // namespace

HexSmoothingStats smooth_hex_mesh(HexMesh& hexes, const QuadMatrix& boundary_quads, const HexSmoothingOptions& options) {
  return smooth(hexes, boundary_quads, nullptr, options);
}

HexSmoothingStats smooth_hex_mesh(HexMesh& hexes, const QuadMatrix& boundary_quads, const HexBoundarySupport& support,
                                  const HexSmoothingOptions& options) {
  return smooth(hexes, boundary_quads, &support, options);
}

}  // namespace polyskel::polycut
