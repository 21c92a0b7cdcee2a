// SPDX-License-Identifier: GPL-3.0-or-later
#include "detail/solid_probe.h"

#include "detail/accurate_slices.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "polyskel/core/error.h"

namespace polyskel::skeleton::detail {

SolidProbe::SolidProbe(const TriMesh& mesh, const Eigen::Matrix3d& axes, int resolution) {
  if (mesh.n_faces() == 0) throw InvalidInputError("solid probe: the mesh has no faces");
  for (int k = 0; k < 3; ++k) {
    const Vec3 right = axes.col((k + 1) % 3).normalized();
    const Vec3 up = axes.col((k + 2) % 3).normalized();
    const Vec3 up_orth = (up - up.dot(right) * right).normalized();
    render::OrthoCamera cam = render::from_frame(right, up_orth, Vec3::Zero(), 1.0, resolution, resolution);
    cam = render::fit_to_points(cam, mesh.V, 0.02);
    // One square pixel size for the three images (the largest), so sampling is uniform.
    pixel_ = k == 0 ? cam.pixel_size : std::max(pixel_, cam.pixel_size);
    views_[static_cast<std::size_t>(k)].camera = cam;
  }
  tbb::parallel_for(0, 3, [&](int k) {  // three independent images
    Columns& c = views_[static_cast<std::size_t>(k)];
    c.camera.pixel_size = pixel_;
    RowSlices::Crossings crossings = RowSlices(mesh, c.camera).crossings(c.camera);
    c.start = std::move(crossings.start);
    c.depth = std::move(crossings.depth);
  });
}

bool SolidProbe::odd_in_front(const Columns& c, const Vec3& p) const {
  const Eigen::Vector2d uv = c.camera.project(p);
  const int x = static_cast<int>(std::floor(uv.x())), y = static_cast<int>(std::floor(uv.y()));
  if (x < 0 || y < 0 || x >= c.camera.width || y >= c.camera.height) return false;
  const std::size_t i = static_cast<std::size_t>(y) * static_cast<std::size_t>(c.camera.width) + static_cast<std::size_t>(x);
  const auto first = c.depth.begin() + c.start[i], last = c.depth.begin() + c.start[i + 1];
  const float d = static_cast<float>(c.camera.depth(p));
  return (std::lower_bound(first, last, d) - first) % 2 == 1;
}

bool SolidProbe::inside(const Vec3& p) const {
  int votes = 0;
  for (const Columns& c : views_) votes += odd_in_front(c, p) ? 1 : 0;
  return votes >= 2;
}

double SolidProbe::inside_fraction(const Vec3& a, const Vec3& b) const {
  const int n = std::max(1, static_cast<int>(std::ceil(2.0 * (b - a).norm() / pixel_)));
  int in = 0;
  for (int k = 0; k <= n; ++k) in += inside(a + (b - a) * (static_cast<double>(k) / n)) ? 1 : 0;
  return static_cast<double>(in) / (n + 1);
}

}  // namespace polyskel::skeleton::detail
