// SPDX-License-Identifier: GPL-3.0-or-later
#include "polycut/detail/chart_projection.h"

#include <algorithm>
#include <limits>

#include "polycut/detail/triangle_bvh.h"
#include "polyskel/geometry/mesh_adjacency.h"
#include "polyskel/geometry/mesh_measures.h"

namespace polyskel::polycut::detail {

ChartProjection::ChartProjection(const TriMesh& surface, const Labeling& labeling, const Eigen::VectorXi& chart_of_face) {
  const int n_charts = chart_of_face.size() > 0 ? chart_of_face.maxCoeff() + 1 : 0;
  chart_label_.assign(static_cast<size_t>(n_charts), -1);
  chart_faces_.assign(static_cast<size_t>(n_charts), {});
  for (int f = 0; f < surface.n_faces(); ++f) {
    chart_faces_[static_cast<size_t>(chart_of_face(f))].push_back(f);
    chart_label_[static_cast<size_t>(chart_of_face(f))] = labeling(f);
  }
  surface_normals_ = geometry::face_normals(surface);
  chart_bvh_.resize(static_cast<size_t>(n_charts));
  std::vector<int> local(static_cast<size_t>(surface.n_vertices()), -1);
  for (int c = 0; c < n_charts; ++c) {
    const std::vector<int>& chart_faces = chart_faces_[static_cast<size_t>(c)];
    std::vector<int> used;
    Eigen::MatrixX3i F(static_cast<Eigen::Index>(chart_faces.size()), 3);
    for (size_t k = 0; k < chart_faces.size(); ++k) {
      const int f = chart_faces[k];
      for (int j = 0; j < 3; ++j) {
        int& l = local[static_cast<size_t>(surface.F(f, j))];
        if (l < 0) {
          l = static_cast<int>(used.size());
          used.push_back(surface.F(f, j));
        }
        F(static_cast<Eigen::Index>(k), j) = l;
      }
    }
    Eigen::MatrixX3d V(static_cast<Eigen::Index>(used.size()), 3);
    for (size_t k = 0; k < used.size(); ++k) {
      V.row(static_cast<Eigen::Index>(k)) = surface.V.row(used[k]);
      local[static_cast<size_t>(used[k])] = -1;
    }
    chart_bvh_[static_cast<size_t>(c)] = std::make_unique<TriangleBvh>(V, F);
  }
  surface_bvh_ = std::make_unique<TriangleBvh>(surface.V, surface.F);
  const geometry::MeshAdjacency adjacency = geometry::build_adjacency(surface);
  for (int e = 0; e < adjacency.n_edges(); ++e) {
    if (!adjacency.is_manifold_edge(e)) continue;
    const int f = adjacency.edge_faces.row(e)[0], g = adjacency.edge_faces.row(e)[1];
    if (chart_of_face(f) == chart_of_face(g)) continue;
    const std::pair<int, int> key = std::minmax(chart_of_face(f), chart_of_face(g));
    curves_[key].push_back({surface.V.row(adjacency.edges(e, 0)).transpose(), surface.V.row(adjacency.edges(e, 1)).transpose()});
  }
}

ChartProjection::~ChartProjection() = default;

ChartProjection::Foot ChartProjection::on_chart(const Vec3& p, int chart) const {
  const TriangleBvh::ClosestPoint closest = chart_bvh_[static_cast<size_t>(chart)]->closest(p);
  Foot foot;
  foot.point = closest.point;
  foot.distance = closest.distance;
  foot.chart = chart;
  if (closest.face >= 0)
    foot.direction = surface_normals_.row(chart_faces_[static_cast<size_t>(chart)][static_cast<size_t>(closest.face)]).transpose();
  return foot;
}

ChartProjection::Foot ChartProjection::on_surface(const Vec3& p) const {
  const TriangleBvh::ClosestPoint closest = surface_bvh_->closest(p);
  Foot foot;
  foot.point = closest.point;
  foot.distance = closest.distance;
  if (closest.face >= 0) foot.direction = surface_normals_.row(closest.face).transpose();
  return foot;
}

ChartProjection::Foot ChartProjection::on_curve(const Vec3& p, const std::pair<int, int>& charts) const {
  Foot foot;
  foot.chart = charts.first;
  foot.second_chart = charts.second;
  foot.distance = std::numeric_limits<double>::infinity();
  const auto it = curves_.find(charts);
  if (it == curves_.end()) return foot;
  for (const Segment& s : it->second) {
    const Vec3 d = s.b - s.a;
    const double length2 = d.squaredNorm();
    if (!(length2 > 0.0)) continue;
    const double t = std::clamp((p - s.a).dot(d) / length2, 0.0, 1.0);
    const Vec3 q = s.a + t * d;
    const double distance = (q - p).norm();
    if (distance < foot.distance) {
      foot.distance = distance;
      foot.point = q;
      foot.direction = d / std::sqrt(length2);
    }
  }
  return foot;
}

std::optional<ChartProjection::Foot> ChartProjection::nearest_on_label(const Vec3& p, int label) const {
  std::optional<Foot> best;
  for (size_t c = 0; c < chart_label_.size(); ++c) {
    if (chart_label_[c] != label) continue;
    const Foot foot = on_chart(p, static_cast<int>(c));
    if (!best || foot.distance < best->distance) best = foot;
  }
  return best;
}

std::optional<ChartProjection::Foot> ChartProjection::nearest_on_curve(const Vec3& p, int label_a, int label_b) const {
  std::optional<Foot> best;
  for (const auto& [charts, segments] : curves_) {
    const int la = chart_label_[static_cast<size_t>(charts.first)], lb = chart_label_[static_cast<size_t>(charts.second)];
    if (!((la == label_a && lb == label_b) || (la == label_b && lb == label_a))) continue;
    const Foot foot = on_curve(p, charts);
    if (!best || foot.distance < best->distance) best = foot;
  }
  return best;
}

ChartProjection::Foot ChartProjection::project(const Vec3& p, int chart, int second_chart) const {
  if (chart < 0) return on_surface(p);
  if (second_chart < 0) return on_chart(p, chart);
  return on_curve(p, std::minmax(chart, second_chart));
}

}  // namespace polyskel::polycut::detail
