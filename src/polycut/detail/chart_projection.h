// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// Closest points on one chart of a labelled surface, or on the curve between two charts (a
/// PolyCube edge's preimage): the hex boundary vertices slide on them (hex_smoothing.h).
/// Private to src/polycut.

#include <map>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "polyskel/core/types.h"
#include "polyskel/polycut/labeling.h"

namespace polyskel::polycut::detail {

class TriangleBvh;

class ChartProjection {
 public:
  ChartProjection(const TriMesh& surface, const Labeling& labeling, const Eigen::VectorXi& chart_of_face);
  ~ChartProjection();
  ChartProjection(const ChartProjection&) = delete;
  ChartProjection& operator=(const ChartProjection&) = delete;

  struct Foot {
    Vec3 point = Vec3::Zero();
    /// Unit normal of the triangle under a chart foot, unit tangent of the segment under a curve foot.
    Vec3 direction = Vec3::UnitZ();
    int chart = -1;        ///< the chart (first chart of a curve)
    int second_chart = -1; ///< the other chart of a curve, -1 on a chart
    double distance = 0.0;
  };

  /// Nearest point of the charts carrying `label`.
  [[nodiscard]] std::optional<Foot> nearest_on_label(const Vec3& p, int label) const;
  /// Nearest point of the curves between a chart of `label_a` and a chart of `label_b`.
  [[nodiscard]] std::optional<Foot> nearest_on_curve(const Vec3& p, int label_a, int label_b) const;
  /// Nearest point of `chart`, or of the curve between charts `chart` and `second_chart`, or of
  /// the whole surface when `chart` < 0.
  [[nodiscard]] Foot project(const Vec3& p, int chart, int second_chart = -1) const;
  /// Unit normal of the triangle of `chart` nearest to p.
  [[nodiscard]] Vec3 chart_normal(const Vec3& p, int chart) const { return on_chart(p, chart).direction; }

 private:
  struct Segment {
    Vec3 a, b;
  };
  [[nodiscard]] Foot on_chart(const Vec3& p, int chart) const;
  [[nodiscard]] Foot on_curve(const Vec3& p, const std::pair<int, int>& charts) const;
  [[nodiscard]] Foot on_surface(const Vec3& p) const;

  std::vector<int> chart_label_;
  std::vector<std::unique_ptr<TriangleBvh>> chart_bvh_;
  std::vector<std::vector<int>> chart_faces_;  // per chart: surface face of each local triangle
  std::unique_ptr<TriangleBvh> surface_bvh_;
  Eigen::MatrixX3d surface_normals_;
  std::map<std::pair<int, int>, std::vector<Segment>> curves_;  // (smaller chart, larger chart)
};

}  // namespace polyskel::polycut::detail
