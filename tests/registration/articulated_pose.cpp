// SPDX-License-Identifier: GPL-3.0-or-later
#include "registration/articulated_pose.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "support/shapes.h"

namespace polyskel::test {

namespace {
double smoothstep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3.0 - 2.0 * x);
}
}  // namespace

TriMesh bend(const TriMesh& mesh, const std::vector<Joint>& joints) {
  TriMesh out = mesh;
  for (int v = 0; v < mesh.n_vertices(); ++v) {
    const Vec3 p = mesh.vertex(v);
    for (const Joint& joint : joints) {
      const double s = (p - joint.pivot).dot(joint.direction);
      const double blend = smoothstep((s + joint.half_width) / (2.0 * joint.half_width));
      if (blend <= 0.0) continue;
      const Eigen::AngleAxisd turn(blend * joint.angle, joint.axis);
      out.V.row(v) = (turn * (p - joint.pivot) + joint.pivot).transpose();
    }
  }
  return out;
}

std::vector<int> unbent_vertices(const TriMesh& mesh, const std::vector<Joint>& joints) {
  std::vector<int> result;
  for (int v = 0; v < mesh.n_vertices(); ++v) {
    bool fixed = true;
    for (const Joint& joint : joints)
      if ((mesh.vertex(v) - joint.pivot).dot(joint.direction) > -joint.half_width) fixed = false;
    if (fixed) result.push_back(v);
  }
  return result;
}

TriMesh bumpy_tube(int n_along, int n_around) {
  const double pi = std::numbers::pi;
  // Radius: ripples along X, closing to a round cap at both ends.
  auto radius = [=](double t) {
    const double ripple = 1.0 + 0.15 * std::sin(2.0 * pi * 7.0 * t) + 0.05 * std::cos(2.0 * pi * 13.0 * t);
    const double cap = std::sqrt(std::max(0.0, 1.0 - std::pow(std::abs(2.0 * t - 1.0), 8.0)));
    return 0.2 * ripple * cap + 1e-3;
  };
  TriMesh mesh = tube([](double t) { return Vec3(-1.0 + 2.0 * t, 0.0, 0.0); }, radius, false, n_along, n_around);
  // Ripples around the tube too, so that no ring is rotationally symmetric.
  for (int v = 0; v < mesh.n_vertices(); ++v) {
    Vec3 p = mesh.vertex(v);
    const double phi = std::atan2(p.z(), p.y());
    const double scale = 1.0 + 0.08 * std::sin(3.0 * phi + 4.0 * p.x());
    p.y() *= scale;
    p.z() *= scale;
    mesh.V.row(v) = p.transpose();
  }
  return mesh;
}

Eigen::Matrix3d random_rotation(std::mt19937_64& rng) {
  std::normal_distribution<double> normal;
  Eigen::Quaterniond q(normal(rng), normal(rng), normal(rng), normal(rng));
  q.normalize();
  return q.toRotationMatrix();
}

Vec3 random_translation(std::mt19937_64& rng, double max_translation) {
  std::uniform_real_distribution<double> uniform(-max_translation, max_translation);
  return {uniform(rng), uniform(rng), uniform(rng)};
}

double rotation_error_degrees(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle() * 180.0 / std::numbers::pi;
}

}  // namespace polyskel::test
