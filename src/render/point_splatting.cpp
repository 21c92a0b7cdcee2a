// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/render/point_splatting.h"

#include <fmt/format.h>
#include <opencv2/imgproc.hpp>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "polyskel/core/error.h"
#include "polyskel/geometry/point_neighbours.h"

namespace polyskel::render {

void PointSilhouetteOptions::validate() const {
  if (spacing && !(*spacing > 0.0 && std::isfinite(*spacing)))
    throw InvalidInputError(fmt::format("point silhouette: spacing must be positive (got {})", *spacing));
  if (!(splat_radius_factor > 0.0 && splat_radius_factor <= 10.0))
    throw InvalidInputError(
        fmt::format("point silhouette: splat_radius_factor must be in (0, 10] (got {})", splat_radius_factor));
  if (!(closing_radius_factor >= 0.0 && closing_radius_factor <= 20.0))
    throw InvalidInputError(fmt::format(
        "point silhouette: closing_radius_factor must be in [0, 20] (got {})", closing_radius_factor));
}

double estimate_point_spacing(const Eigen::MatrixX3d& points) {
  const Eigen::Index n = points.rows();
  if (n < 2) throw InvalidInputError("point spacing: need at least two points");
  const Eigen::RowVector3d lo = points.colwise().minCoeff(), hi = points.colwise().maxCoeff();
  const double diag = (hi - lo).norm();
  if (!(diag > 0.0) || !std::isfinite(diag)) throw InvalidInputError("point spacing: points coincide");
  // A surface of extent ~diag sampled by n points has spacing ~ diag / sqrt(n); cells of twice
  // that keep the nearest neighbour within the 27 cells around a point nearly always.
  const double cell = 2.0 * diag / std::sqrt(static_cast<double>(n));
  constexpr Eigen::Index kMaxProbes = 20000;
  constexpr int kNeighbours = 6;
  const Eigen::Index n_probe = std::min(n, kMaxProbes);
  std::vector<Eigen::Index> probes(static_cast<std::size_t>(n_probe));
  for (Eigen::Index k = 0; k < n_probe; ++k) probes[static_cast<std::size_t>(k)] = k * n / n_probe;
  std::vector<double> kth = geometry::kth_neighbour_distances(points, probes, kNeighbours, cell, 1);
  kth.erase(std::remove(kth.begin(), kth.end(), -1.0), kth.end());
  if (kth.empty()) return cell;  // every point isolated at this scale: the cell is an upper bound
  const auto mid = kth.begin() + static_cast<std::ptrdiff_t>(kth.size() / 2);
  std::nth_element(kth.begin(), mid, kth.end());
  // The 6th neighbour lies at sqrt(2) steps on a square grid and at ~1.38 / sqrt(density) on a
  // uniform random sampling: both give the mean sample step 1 / sqrt(density).
  return *mid / std::sqrt(2.0);
}

MaskImage splat_points(const Eigen::MatrixX3d& points, const OrthoCamera& camera, double radius_px) {
  MaskImage mask(camera.width, camera.height, 0);
  const double r = std::max(0.5, radius_px);
  const int ir = static_cast<int>(std::ceil(r));
  // Serial: splatting is cheap next to the closing and writes overlap.
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    const Eigen::Vector2d uv = camera.project(points.row(i).transpose());
    if (!std::isfinite(uv.x()) || !std::isfinite(uv.y())) continue;
    const int cx = static_cast<int>(std::floor(uv.x())), cy = static_cast<int>(std::floor(uv.y()));
    for (int y = cy - ir; y <= cy + ir; ++y)
      for (int x = cx - ir; x <= cx + ir; ++x) {
        if (!mask.contains(x, y)) continue;
        const double dx = x + 0.5 - uv.x(), dy = y + 0.5 - uv.y();
        if (dx * dx + dy * dy <= r * r) mask(x, y) = 1;
      }
  }
  return mask;
}

namespace {

cv::Mat disc(int radius) {
  return cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * radius + 1, 2 * radius + 1));
}

MaskImage morphology(const MaskImage& mask, int radius_px, int operation) {
  if (radius_px <= 0 || mask.empty()) return mask;
  // Pad so that the closing does not glue the shape to the image border.
  const int pad = radius_px + 1;
  cv::Mat padded(mask.height + 2 * pad, mask.width + 2 * pad, CV_8U, cv::Scalar(0));
  cv::Mat view(mask.height, mask.width, CV_8U, const_cast<std::uint8_t*>(mask.pixels.data()));
  view.copyTo(padded(cv::Rect(pad, pad, mask.width, mask.height)));
  cv::Mat result;
  cv::morphologyEx(padded, result, operation, disc(radius_px), cv::Point(-1, -1), 1,
                   cv::BORDER_CONSTANT, cv::Scalar(0));
  MaskImage out(mask.width, mask.height, 0);
  cv::Mat out_view(mask.height, mask.width, CV_8U, out.pixels.data());
  result(cv::Rect(pad, pad, mask.width, mask.height)).copyTo(out_view);
  return out;
}

}  // namespace

MaskImage close_mask(const MaskImage& mask, int radius_px) {
  return morphology(mask, radius_px, cv::MORPH_CLOSE);
}

MaskImage dilate_mask(const MaskImage& mask, int radius_px) {
  return morphology(mask, radius_px, cv::MORPH_DILATE);
}

MaskImage render_point_silhouette(const Eigen::MatrixX3d& points, const OrthoCamera& camera,
                                  const PointSilhouetteOptions& options) {
  options.validate();
  if (points.rows() == 0) throw InvalidInputError("point silhouette: empty point set");
  const double spacing = options.spacing ? *options.spacing : estimate_point_spacing(points);
  const double spacing_px = spacing / camera.pixel_size;
  const MaskImage splats = splat_points(points, camera, options.splat_radius_factor * spacing_px);
  const int closing = static_cast<int>(std::ceil(options.closing_radius_factor * spacing_px));
  return close_mask(splats, closing);
}

}  // namespace polyskel::render
