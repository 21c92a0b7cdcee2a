// SPDX-License-Identifier: GPL-3.0-or-later
#include "support/shapes.h"

#include <Eigen/Geometry>

#include <cmath>
#include <map>
#include <numbers>
#include <set>

namespace polyskel::test {

namespace {

/// Welds vertices on an integer lattice: positions are lattice points / scale.
class LatticeVertices {
 public:
  explicit LatticeVertices(double scale) : scale_(scale) {}
  int index(const std::array<long, 3>& p) {
    auto [it, inserted] = ids_.emplace(p, static_cast<int>(points_.size()));
    if (inserted) points_.push_back(p);
    return it->second;
  }
  Eigen::MatrixX3d positions() const {
    Eigen::MatrixX3d V(static_cast<Eigen::Index>(points_.size()), 3);
    for (size_t i = 0; i < points_.size(); ++i)
      for (int c = 0; c < 3; ++c) V(static_cast<Eigen::Index>(i), c) = static_cast<double>(points_[i][static_cast<size_t>(c)]) / scale_;
    return V;
  }

 private:
  double scale_;
  std::map<std::array<long, 3>, int> ids_;
  std::vector<std::array<long, 3>> points_;
};

TriMesh from_lists(const Eigen::MatrixX3d& V, const std::vector<std::array<int, 3>>& faces) {
  TriMesh mesh;
  mesh.V = V;
  mesh.F.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (size_t f = 0; f < faces.size(); ++f)
    for (int k = 0; k < 3; ++k) mesh.F(static_cast<Eigen::Index>(f), k) = faces[f][static_cast<size_t>(k)];
  return mesh;
}

}  // namespace

std::vector<std::array<int, 3>> plus_star_voxels() {
  std::vector<std::array<int, 3>> voxels;
  for (int x = 0; x < 6; ++x)
    for (int y = 0; y < 6; ++y)
      for (int z = 0; z < 2; ++z) voxels.push_back({x, y, z});
  for (int i = 0; i < 3; ++i)
    for (int a = 2; a < 4; ++a)
      for (int z = 0; z < 2; ++z) {
        voxels.push_back({6 + i, a, z});
        voxels.push_back({-1 - i, a, z});
        voxels.push_back({a, 6 + i, z});
        voxels.push_back({a, -1 - i, z});
      }
  return voxels;
}

TriMesh voxel_surface(const std::vector<std::array<int, 3>>& voxels, int subdivisions) {
  const std::set<std::array<int, 3>> occupied(voxels.begin(), voxels.end());
  const long n = subdivisions;
  LatticeVertices lattice(static_cast<double>(n));
  std::vector<std::array<int, 3>> faces;
  for (const auto& voxel : occupied)
    for (int axis = 0; axis < 3; ++axis)
      for (int side : {-1, 1}) {
        auto neighbour = voxel;
        neighbour[static_cast<size_t>(axis)] += side;
        if (occupied.count(neighbour)) continue;
        const int u = (axis + 1) % 3, w = (axis + 2) % 3;
        for (long i = 0; i < n; ++i)
          for (long j = 0; j < n; ++j) {
            auto point = [&](long a, long b) {
              std::array<long, 3> p{};
              p[static_cast<size_t>(axis)] = n * voxel[static_cast<size_t>(axis)] + (side > 0 ? n : 0);
              p[static_cast<size_t>(u)] = n * voxel[static_cast<size_t>(u)] + a;
              p[static_cast<size_t>(w)] = n * voxel[static_cast<size_t>(w)] + b;
              return lattice.index(p);
            };
            const int q0 = point(i, j), q1 = point(i + 1, j), q2 = point(i + 1, j + 1), q3 = point(i, j + 1);
            // (u, w, axis) is right-handed, so (q0,q1,q2) faces +axis.
            if (side > 0) {
              faces.push_back({q0, q1, q2});
              faces.push_back({q0, q2, q3});
            } else {
              faces.push_back({q0, q2, q1});
              faces.push_back({q0, q3, q2});
            }
          }
      }
  return from_lists(lattice.positions(), faces);
}

TriMesh grid_cube(int n) { return voxel_surface({{0, 0, 0}}, n); }

TriMesh icosphere(int levels, double radius) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Vec3> points = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                              {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  std::vector<std::array<int, 3>> faces = {
      {0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
      {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8},
      {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
  for (auto& p : points) p.normalize();
  for (int level = 0; level < levels; ++level) {
    std::map<std::pair<int, int>, int> midpoints;
    auto midpoint = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      auto it = midpoints.find(key);
      if (it != midpoints.end()) return it->second;
      points.push_back((points[static_cast<size_t>(a)] + points[static_cast<size_t>(b)]).normalized());
      return midpoints[key] = static_cast<int>(points.size()) - 1;
    };
    std::vector<std::array<int, 3>> refined;
    for (const auto& f : faces) {
      const int a = midpoint(f[0], f[1]), b = midpoint(f[1], f[2]), c = midpoint(f[2], f[0]);
      refined.push_back({f[0], a, c});
      refined.push_back({f[1], b, a});
      refined.push_back({f[2], c, b});
      refined.push_back({a, b, c});
    }
    faces = std::move(refined);
  }
  Eigen::MatrixX3d V(static_cast<Eigen::Index>(points.size()), 3);
  for (size_t i = 0; i < points.size(); ++i) V.row(static_cast<Eigen::Index>(i)) = radius * points[i].transpose();
  return from_lists(V, faces);
}

TriMesh tube(const std::function<Vec3(double)>& center, const std::function<double(double)>& radius,
             bool closed, int n_along, int n_around) {
  const int n_rings = closed ? n_along : n_along + 1;
  std::vector<Vec3> centers, tangents;
  for (int i = 0; i < n_rings; ++i) {
    const double t = closed ? static_cast<double>(i) / n_along : static_cast<double>(i) / n_along;
    const double h = 1e-5;
    centers.push_back(center(t));
    const double t0 = closed ? t - h : std::max(0.0, t - h), t1 = closed ? t + h : std::min(1.0, t + h);
    tangents.push_back((center(t1) - center(t0)).normalized());
  }
  // Rotation-minimising frames by double reflection.
  std::vector<Vec3> normals(static_cast<size_t>(n_rings));
  Vec3 any = std::abs(tangents[0].x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  normals[0] = (any - any.dot(tangents[0]) * tangents[0]).normalized();
  for (int i = 1; i < n_rings; ++i) {
    const Vec3 v1 = centers[static_cast<size_t>(i)] - centers[static_cast<size_t>(i - 1)];
    const double c1 = v1.squaredNorm();
    const Vec3 r_l = normals[static_cast<size_t>(i - 1)] - (2.0 / c1) * v1.dot(normals[static_cast<size_t>(i - 1)]) * v1;
    const Vec3 t_l = tangents[static_cast<size_t>(i - 1)] - (2.0 / c1) * v1.dot(tangents[static_cast<size_t>(i - 1)]) * v1;
    const Vec3 v2 = tangents[static_cast<size_t>(i)] - t_l;
    const double c2 = v2.squaredNorm();
    normals[static_cast<size_t>(i)] = c2 > 0 ? Vec3(r_l - (2.0 / c2) * v2.dot(r_l) * v2) : r_l;
  }
  // On closed curves spread the holonomy angle along the tube so the seam matches.
  double holonomy = 0.0;
  if (closed) {
    const Vec3& t0 = tangents[0];
    Vec3 last = normals.back();
    last = (last - last.dot(t0) * t0).normalized();
    holonomy = std::atan2(t0.dot(last.cross(normals[0])), last.dot(normals[0]));
  }
  std::vector<Vec3> points;
  for (int i = 0; i < n_rings; ++i) {
    const double t = static_cast<double>(i) / n_along;
    const Vec3& T = tangents[static_cast<size_t>(i)];
    Vec3 N = normals[static_cast<size_t>(i)];
    const double twist = holonomy * t;
    N = Eigen::AngleAxisd(twist, T) * N;
    const Vec3 B = T.cross(N);
    const double r = radius(t);
    for (int j = 0; j < n_around; ++j) {
      const double a = 2.0 * std::numbers::pi * j / n_around;
      points.push_back(centers[static_cast<size_t>(i)] + r * (std::cos(a) * N + std::sin(a) * B));
    }
  }
  std::vector<std::array<int, 3>> faces;
  auto id = [&](int i, int j) { return (i % n_rings) * n_around + (j % n_around); };
  const int n_segments = closed ? n_rings : n_rings - 1;
  for (int i = 0; i < n_segments; ++i)
    for (int j = 0; j < n_around; ++j) {
      // Ring order j turns counter-clockwise about T, so (around, along) faces outwards.
      faces.push_back({id(i, j), id(i + 1, j + 1), id(i + 1, j)});
      faces.push_back({id(i, j), id(i, j + 1), id(i + 1, j + 1)});
    }
  if (!closed) {
    const int first = static_cast<int>(points.size());
    points.push_back(centers.front());
    points.push_back(centers.back());
    for (int j = 0; j < n_around; ++j) {
      faces.push_back({first, id(0, j), id(0, j + 1)});
      faces.push_back({first + 1, id(n_rings - 1, j + 1), id(n_rings - 1, j)});
    }
  }
  Eigen::MatrixX3d V(static_cast<Eigen::Index>(points.size()), 3);
  for (size_t i = 0; i < points.size(); ++i) V.row(static_cast<Eigen::Index>(i)) = points[i].transpose();
  return from_lists(V, faces);
}

TriMesh torus(double major_radius, double minor_radius, int n_major, int n_minor) {
  return tube(
      [=](double t) {
        const double a = 2.0 * std::numbers::pi * t;
        return Vec3(major_radius * std::cos(a), major_radius * std::sin(a), 0.0);
      },
      [=](double) { return minor_radius; }, true, n_major, n_minor);
}

TriMesh capsule(double radius, double half_length, int n_around) {
  // A tube whose radius follows a circle near the ends: a smooth capsule along X.
  const double total = 2.0 * half_length + 2.0 * radius;
  auto profile = [=](double t) {
    const double x = -half_length - radius + t * total;
    const double outside = std::max(0.0, std::abs(x) - half_length);
    return std::sqrt(std::max(radius * radius - outside * outside, 0.0)) + 1e-3 * radius;
  };
  return tube([=](double t) { return Vec3(-half_length - radius + t * total, 0.0, 0.0); }, profile,
              false, 4 * n_around, n_around);
}

TriMesh transformed(const TriMesh& mesh, const Eigen::Matrix3d& rotation, const Vec3& translation) {
  TriMesh out = mesh;
  for (int v = 0; v < out.n_vertices(); ++v)
    out.V.row(v) = (rotation * mesh.vertex(v) + translation).transpose();
  return out;
}

TriMesh merged(const std::vector<TriMesh>& meshes) {
  TriMesh out;
  Eigen::Index nv = 0, nf = 0;
  for (const auto& m : meshes) nv += m.V.rows(), nf += m.F.rows();
  out.V.resize(nv, 3);
  out.F.resize(nf, 3);
  Eigen::Index vo = 0, fo = 0;
  for (const auto& m : meshes) {
    out.V.middleRows(vo, m.V.rows()) = m.V;
    out.F.middleRows(fo, m.F.rows()) = m.F.array() + static_cast<int>(vo);
    vo += m.V.rows();
    fo += m.F.rows();
  }
  return out;
}

TriMesh superellipsoid(int n, double exponent) {
  TriMesh mesh = grid_cube(n);
  for (int v = 0; v < mesh.n_vertices(); ++v) {
    const Vec3 p = 2.0 * mesh.vertex(v) - Vec3::Ones();
    double sum = 0.0;
    for (int c = 0; c < 3; ++c) sum += std::pow(std::abs(p(c)), exponent);
    mesh.V.row(v) = (p / std::pow(sum, 1.0 / exponent)).transpose();
  }
  return mesh;
}

}  // namespace polyskel::test
