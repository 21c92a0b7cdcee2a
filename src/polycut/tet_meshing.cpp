// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/polycut/tet_meshing.h"

#include <tetgen.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <unordered_map>

#include <fmt/format.h>

#include "polycut/detail/self_intersection.h"
#include "polyskel/core/error.h"
#include "polyskel/core/log.h"
#include "polyskel/geometry/mesh_measures.h"

namespace polyskel::polycut {

void TetMeshingOptions::validate() const {
  if (!(max_radius_edge_ratio >= 1.0) || !std::isfinite(max_radius_edge_ratio))
    throw InvalidInputError("TetMeshingOptions.max_radius_edge_ratio must be >= 1 (TetGen -q)");
  if (!(max_volume_rel > 0.0) || !std::isfinite(max_volume_rel))
    throw InvalidInputError("TetMeshingOptions.max_volume_rel must be > 0");
}

double tet_signed_volume(const Eigen::MatrixX3d& V, const Eigen::Matrix<int, Eigen::Dynamic, 4>& T, int t) {
  const Vec3 a = V.row(T(t, 0)).transpose();
  const Vec3 b = V.row(T(t, 1)).transpose() - a;
  const Vec3 c = V.row(T(t, 2)).transpose() - a;
  const Vec3 d = V.row(T(t, 3)).transpose() - a;
  return b.dot(c.cross(d)) / 6.0;
}

int count_inverted_tets(const Eigen::MatrixX3d& V, const Eigen::Matrix<int, Eigen::Dynamic, 4>& T) {
  int n = 0;
  for (int t = 0; t < T.rows(); ++t) n += tet_signed_volume(V, T, t) <= 0.0 ? 1 : 0;
  return n;
}

namespace {

const char* tetgen_failure(int code) {
  switch (code) {
    case 1: return "out of memory";
    case 2: return "internal error";
    case 3: return "the surface intersects itself";
    case 4: return "a very small input feature";
    case 5: return "two very close input facets";
    case 10: return "invalid input";
    default: return "unknown failure";
  }
}

/// The input as a TetGen piecewise linear complex: points and triangular facets. tetgenio's
/// destructor releases the arrays with delete[], so they are allocated with new[].
void fill_plc(const TriMesh& surface, tetgenio& in) {
  in.firstnumber = 0;
  in.numberofpoints = surface.n_vertices();
  in.pointlist = new REAL[static_cast<size_t>(3 * surface.n_vertices())];
  for (int v = 0; v < surface.n_vertices(); ++v)
    for (int c = 0; c < 3; ++c) in.pointlist[3 * v + c] = surface.V(v, c);
  in.numberoffacets = surface.n_faces();
  in.facetlist = new tetgenio::facet[static_cast<size_t>(surface.n_faces())];
  for (int f = 0; f < surface.n_faces(); ++f) {
    tetgenio::facet& facet = in.facetlist[f];
    tetgenio::init(&facet);
    facet.numberofpolygons = 1;
    facet.polygonlist = new tetgenio::polygon[1];
    tetgenio::init(&facet.polygonlist[0]);
    facet.polygonlist[0].numberofvertices = 3;
    facet.polygonlist[0].vertexlist = new int[3];
    for (int k = 0; k < 3; ++k) facet.polygonlist[0].vertexlist[k] = surface.F(f, k);
  }
}

std::string tetgen_switches(const TriMesh& surface, const TetMeshingOptions& options) {
  // p: PLC input, Y: no Steiner point on the boundary, z: 0-based, Q: quiet (no stdout).
  std::string switches = "pYzQ";
  if (options.quality) {
    const double l = options.max_volume_rel > 0 ? geometry::mean_edge_length(surface) : 0.0;
    const double regular_tet_volume = l * l * l / (6.0 * std::sqrt(2.0));
    switches += fmt::format("q{:.6g}a{:.9g}", options.max_radius_edge_ratio,
                            options.max_volume_rel * regular_tet_volume);
  }
  return switches;
}

using FaceKey = std::array<int, 3>;
struct FaceKeyHash {
  size_t operator()(const FaceKey& k) const {
    size_t h = static_cast<size_t>(k[0]);
    h = h * 0x9E3779B97F4A7C15ull + static_cast<size_t>(k[1]);
    h = h * 0x9E3779B97F4A7C15ull + static_cast<size_t>(k[2]);
    return h;
  }
};
FaceKey sorted_key(int a, int b, int c) {
  FaceKey k{a, b, c};
  std::sort(k.begin(), k.end());
  return k;
}

/// Matches every input triangle to the one tet face on it, and checks that no other tet face is
/// a boundary face: the tet mesh's boundary is then exactly the input surface.
Eigen::MatrixX2i match_surface_faces(const TriMesh& surface, const TetMesh& tets) {
  std::unordered_map<FaceKey, int, FaceKeyHash> face_of_key;
  face_of_key.reserve(static_cast<size_t>(surface.n_faces()) * 2);
  for (int f = 0; f < surface.n_faces(); ++f)
    face_of_key.emplace(sorted_key(surface.F(f, 0), surface.F(f, 1), surface.F(f, 2)), f);
  // Count how often each tet face occurs: 1 = boundary, 2 = interior.
  std::unordered_map<FaceKey, std::array<int, 3>, FaceKeyHash> occurrences;  // count, tet, local
  occurrences.reserve(static_cast<size_t>(tets.T.rows()) * 3);
  for (int t = 0; t < tets.T.rows(); ++t)
    for (int k = 0; k < 4; ++k) {
      const FaceKey key = sorted_key(tets.T(t, (k + 1) % 4), tets.T(t, (k + 2) % 4), tets.T(t, (k + 3) % 4));
      auto [it, inserted] = occurrences.emplace(key, std::array<int, 3>{0, t, k});
      ++it->second[0];
    }
  Eigen::MatrixX2i result = Eigen::MatrixX2i::Constant(surface.n_faces(), 2, -1);
  for (const auto& [key, occ] : occurrences) {
    if (occ[0] > 2) throw SolverError("TetGen output is non-manifold (a face shared by 3+ tets)");
    if (occ[0] != 1) continue;
    auto it = face_of_key.find(key);
    if (it == face_of_key.end())
      throw SolverError("TetGen output has a boundary face that is not an input triangle");
    result(it->second, 0) = occ[1];
    result(it->second, 1) = occ[2];
  }
  for (int f = 0; f < surface.n_faces(); ++f)
    if (result(f, 0) < 0)
      throw SolverError(fmt::format("input triangle {} is not a boundary face of the tet mesh", f));
  return result;
}

/// Splits, at its midpoint, every edge between two surface vertices that is not a surface edge,
/// until none is left. Without these splits a tet whose four vertices lie on one chart (the
/// rule near curved or noisy charts) becomes flat when the chart is made planar (§2.5).
void split_surface_chords(const TriMesh& surface, TetMesh& tets) {
  const int n_surface = surface.n_vertices();
  std::vector<std::uint64_t> surface_edges;
  auto key = [](int a, int b) {
    return static_cast<std::uint64_t>(std::min(a, b)) << 32 | static_cast<std::uint64_t>(std::max(a, b));
  };
  for (int f = 0; f < surface.n_faces(); ++f)
    for (int k = 0; k < 3; ++k) surface_edges.push_back(key(surface.F(f, k), surface.F(f, (k + 1) % 3)));
  std::sort(surface_edges.begin(), surface_edges.end());
  auto is_chord = [&](int a, int b) {
    return a < n_surface && b < n_surface && !std::binary_search(surface_edges.begin(), surface_edges.end(), key(a, b));
  };
  std::vector<Vec3> new_points;
  std::vector<std::array<int, 4>> cells(static_cast<size_t>(tets.T.rows()));
  for (int t = 0; t < tets.T.rows(); ++t)
    for (int k = 0; k < 4; ++k) cells[static_cast<size_t>(t)][static_cast<size_t>(k)] = tets.T(t, k);
  auto position = [&](int v) {
    return v < tets.V.rows() ? Vec3(tets.V.row(v).transpose()) : new_points[static_cast<size_t>(v - tets.V.rows())];
  };
  // Each pass splits, in a fixed order, chords whose tets no earlier split of the pass touched.
  for (bool changed = true; changed;) {
    changed = false;
    std::unordered_map<std::uint64_t, std::vector<int>> tets_of_chord;
    for (size_t t = 0; t < cells.size(); ++t)
      for (int a = 0; a < 4; ++a)
        for (int b = a + 1; b < 4; ++b) {
          const int u = cells[t][static_cast<size_t>(a)], w = cells[t][static_cast<size_t>(b)];
          if (is_chord(u, w)) tets_of_chord[key(u, w)].push_back(static_cast<int>(t));
        }
    std::vector<std::uint64_t> chords;
    for (const auto& entry : tets_of_chord) chords.push_back(entry.first);
    std::sort(chords.begin(), chords.end());
    std::vector<char> touched(cells.size(), 0);
    for (const std::uint64_t chord : chords) {
      const std::vector<int>& around = tets_of_chord[chord];
      if (std::any_of(around.begin(), around.end(), [&](int t) { return touched[static_cast<size_t>(t)] != 0; })) continue;
      const int a = static_cast<int>(chord >> 32), b = static_cast<int>(chord & 0xffffffffu);
      const int m = static_cast<int>(tets.V.rows() + static_cast<Eigen::Index>(new_points.size()));
      new_points.push_back(0.5 * (position(a) + position(b)));
      for (int t : around) {
        // Replacing a (then b) by the midpoint keeps the orientation: m lies on segment ab.
        std::array<int, 4> second = cells[static_cast<size_t>(t)];
        std::replace(cells[static_cast<size_t>(t)].begin(), cells[static_cast<size_t>(t)].end(), a, m);
        std::replace(second.begin(), second.end(), b, m);
        touched[static_cast<size_t>(t)] = 1;
        touched.push_back(1);
        cells.push_back(second);
      }
      changed = true;
    }
  }
  const Eigen::Index n_old = tets.V.rows();
  tets.V.conservativeResize(n_old + static_cast<Eigen::Index>(new_points.size()), 3);
  for (size_t i = 0; i < new_points.size(); ++i) tets.V.row(n_old + static_cast<Eigen::Index>(i)) = new_points[i].transpose();
  tets.T.resize(static_cast<Eigen::Index>(cells.size()), 4);
  for (size_t t = 0; t < cells.size(); ++t)
    for (int k = 0; k < 4; ++k) tets.T(static_cast<Eigen::Index>(t), k) = cells[t][static_cast<size_t>(k)];
}

}  // namespace

TetMeshingResult tetrahedralize_interior(const TriMesh& surface, const TetMeshingOptions& options) {
  options.validate();
  if (surface.n_vertices() < 4 || surface.n_faces() < 4)
    throw InvalidInputError("tetrahedralize_interior: the surface needs at least 4 vertices and 4 triangles");
  // TetGen 1.5.0 (Debian) crashes instead of throwing when it aborts: refuse what makes it abort.
  if (const auto crossing = detail::find_self_intersection(surface))
    throw TopologyError(fmt::format("the surface intersects itself (triangles {} and {})", crossing->first,
                                    crossing->second));
  const Eigen::VectorXd areas = geometry::face_areas(surface);
  for (int f = 0; f < surface.n_faces(); ++f)
    if (!(areas(f) > 0.0)) throw InvalidInputError(fmt::format("triangle {} is degenerate (zero area)", f));
  tetgenio in;
  tetgenio out;
  fill_plc(surface, in);
  std::string switches = tetgen_switches(surface, options);
  try {
    tetrahedralize(switches.data(), &in, &out);
  } catch (int code) {
    const std::string what = fmt::format("TetGen failed ({}, code {})", tetgen_failure(code), code);
    if (code == 3) throw TopologyError(what);
    throw SolverError(what);
  }
  if (out.numberoftetrahedra <= 0 || out.numberofpoints < surface.n_vertices())
    throw SolverError("TetGen produced no tetrahedra");

  TetMeshingResult result;
  result.n_surface_vertices = surface.n_vertices();
  result.tets.V.resize(out.numberofpoints, 3);
  for (int v = 0; v < out.numberofpoints; ++v)
    for (int c = 0; c < 3; ++c) result.tets.V(v, c) = out.pointlist[3 * v + c];
  // -Y keeps the input points first and unmoved; keep them bitwise identical regardless.
  result.tets.V.topRows(surface.n_vertices()) = surface.V;
  result.tets.T.resize(out.numberoftetrahedra, 4);
  for (int t = 0; t < out.numberoftetrahedra; ++t) {
    for (int k = 0; k < 4; ++k) result.tets.T(t, k) = out.tetrahedronlist[t * out.numberofcorners + k];
    if (tet_signed_volume(result.tets.V, result.tets.T, t) < 0.0) std::swap(result.tets.T(t, 2), result.tets.T(t, 3));
  }
  if (options.split_surface_chords) split_surface_chords(surface, result.tets);
  result.surface_face_tet = match_surface_faces(surface, result.tets);
  logger().debug("tet meshing: {} vertices ({} interior), {} tets, switches -{}", result.tets.V.rows(),
                 result.tets.V.rows() - surface.n_vertices(), result.tets.T.rows(), switches);
  return result;
}

}  // namespace polyskel::polycut
