// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/render/volume_surface.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <map>

#include "polyskel/core/error.h"

namespace polyskel::render {

namespace {

// Corner c of a hex and its three neighbours, right-handed for a positively oriented hex.
constexpr std::array<std::array<int, 4>, 8> kCorners = {{{0, 1, 3, 4}, {1, 2, 0, 5}, {2, 3, 1, 6}, {3, 0, 2, 7},
                                                         {4, 7, 5, 0}, {5, 4, 6, 1}, {6, 5, 7, 2}, {7, 6, 4, 3}}};
// Hex faces, counter-clockwise seen from outside (VTK order: bottom 0-1-2-3 ccw from above).
constexpr std::array<std::array<int, 4>, 6> kHexFaces = {
    {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}}};
// Tet faces, counter-clockwise seen from outside for a positively oriented tet.
constexpr std::array<std::array<int, 3>, 4> kTetFaces = {{{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}}};

template <class Cells>
void check_indices(const Cells& cells, Eigen::Index n_vertices, const char* what) {
  if (cells.size() == 0) return;
  if (cells.minCoeff() < 0 || cells.maxCoeff() >= n_vertices)
    throw InvalidInputError(fmt::format("{}: vertex index out of range [0, {})", what, n_vertices));
}

template <std::size_t K>
std::array<int, K> sorted_key(const std::array<int, K>& v) {
  std::array<int, K> s = v;
  std::sort(s.begin(), s.end());
  return s;
}

}  // namespace

Eigen::VectorXd hex_scaled_jacobians(const HexMesh& mesh) {
  check_indices(mesh.H, mesh.V.rows(), "hex_scaled_jacobians");
  Eigen::VectorXd sj(mesh.H.rows());
  for (Eigen::Index h = 0; h < mesh.H.rows(); ++h) {
    double worst = 1.0;
    for (const auto& c : kCorners) {
      const Vec3 p = mesh.V.row(mesh.H(h, c[0])).transpose();
      Eigen::Matrix3d e;
      bool degenerate = false;
      for (int k = 0; k < 3; ++k) {
        const Vec3 d = mesh.V.row(mesh.H(h, c[static_cast<std::size_t>(k) + 1])).transpose() - p;
        const double len = d.norm();
        if (!(len > 0.0)) degenerate = true;
        e.col(k) = degenerate ? Vec3::Zero() : Vec3(d / len);
      }
      worst = std::min(worst, degenerate ? 0.0 : e.determinant());
    }
    sj(h) = worst;
  }
  return sj;
}

VolumeBoundary hex_boundary(const HexMesh& mesh) {
  check_indices(mesh.H, mesh.V.rows(), "hex_boundary");
  std::map<std::array<int, 4>, std::pair<int, int>> count;  // sorted face -> (uses, first (cell, face))
  for (Eigen::Index h = 0; h < mesh.H.rows(); ++h)
    for (int f = 0; f < 6; ++f) {
      std::array<int, 4> q;
      for (int k = 0; k < 4; ++k) q[static_cast<std::size_t>(k)] = mesh.H(h, kHexFaces[static_cast<std::size_t>(f)][static_cast<std::size_t>(k)]);
      auto [it, inserted] = count.try_emplace(sorted_key(q), 0, static_cast<int>(h) * 6 + f);
      ++it->second.first;
    }
  std::vector<std::pair<int, int>> faces;  // (cell, local face), in cell order
  for (const auto& [key, value] : count)
    if (value.first == 1) faces.emplace_back(value.second / 6, value.second % 6);
  std::sort(faces.begin(), faces.end());
  VolumeBoundary out;
  out.surface.V = mesh.V;
  out.surface.F.resize(static_cast<Eigen::Index>(2 * faces.size()), 3);
  for (std::size_t k = 0; k < faces.size(); ++k) {
    const auto& lf = kHexFaces[static_cast<std::size_t>(faces[k].second)];
    std::array<int, 4> q;
    for (int j = 0; j < 4; ++j) q[static_cast<std::size_t>(j)] = mesh.H(faces[k].first, lf[static_cast<std::size_t>(j)]);
    const auto r = static_cast<Eigen::Index>(2 * k);
    out.surface.F.row(r) << q[0], q[1], q[2];
    out.surface.F.row(r + 1) << q[0], q[2], q[3];
    for (int j = 0; j < 2; ++j) {
      out.cell.push_back(faces[k].first);
      out.polygon.push_back(static_cast<int>(k));
    }
  }
  return out;
}

VolumeBoundary tet_boundary(const TetMesh& mesh) {
  check_indices(mesh.T, mesh.V.rows(), "tet_boundary");
  std::map<std::array<int, 3>, std::pair<int, int>> count;
  for (Eigen::Index t = 0; t < mesh.T.rows(); ++t)
    for (int f = 0; f < 4; ++f) {
      std::array<int, 3> tri;
      for (int k = 0; k < 3; ++k) tri[static_cast<std::size_t>(k)] = mesh.T(t, kTetFaces[static_cast<std::size_t>(f)][static_cast<std::size_t>(k)]);
      auto [it, inserted] = count.try_emplace(sorted_key(tri), 0, static_cast<int>(t) * 4 + f);
      ++it->second.first;
    }
  std::vector<std::pair<int, int>> faces;
  for (const auto& [key, value] : count)
    if (value.first == 1) faces.emplace_back(value.second / 4, value.second % 4);
  std::sort(faces.begin(), faces.end());
  VolumeBoundary out;
  out.surface.V = mesh.V;
  out.surface.F.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (std::size_t k = 0; k < faces.size(); ++k) {
    const auto& lf = kTetFaces[static_cast<std::size_t>(faces[k].second)];
    for (int j = 0; j < 3; ++j)
      out.surface.F(static_cast<Eigen::Index>(k), j) = mesh.T(faces[k].first, lf[static_cast<std::size_t>(j)]);
    out.cell.push_back(faces[k].first);
    out.polygon.push_back(static_cast<int>(k));
  }
  return out;
}

}  // namespace polyskel::render
