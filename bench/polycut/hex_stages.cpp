// SPDX-License-Identifier: GPL-3.0-or-later
// Re-runs the hex stages of PolyCut (quantisation, hex mesh, smoothing, metrics) on a stored map,
// so the hex side can be measured without recomputing tets, positioning and the map (minutes on
// the larger models).
//   polycut_hex_stages map MESH LABELS CACHE [KEY=VALUE...]  labelling as `polyskel polycube --labeling`, then the
//                                              volume half up to the map; stores it in CACHE
//   polycut_hex_stages hex CACHE OUTDIR [KEY=VALUE...]
//                                              hex stages on CACHE; writes OUTDIR/hex.mesh (and
//                                              grid.mesh: the same hexes in grid units) and prints one JSON line (SJ, inverted hexes, Hausdorff,
//                                              moves kept by the smoothing passes); POLYSKEL_DEBUG=1 logs each pass
// KEY: hex_count, padding, slide_reach, sweeps, threshold, worst_reach, fidelity, rings, quality, no_sliding (=1),
// search_rounds, patch_rounds, patch_rings, patch_reach, surface_theta (the surface map improvement's area weight), exact_location (1: grid points located in
// the PolyCube tets through the exact inverse of the quantisation, 2: only where the quantised tets fold, folded_rings
// cells around them; retry=0: no second meshing where the quantised tets fold when hexes are inverted; map mode takes KEY=VALUE after CACHE too).
//   polycut_hex_stages check CACHE               whether the PolyCube surface of CACHE self-intersects
#include <fmt/core.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "polyskel/core/error.h"
#include "polyskel/core/log.h"
#include "polyskel/io/labels_io.h"
#include "polyskel/io/read_mesh.h"
#include "polyskel/io/volume_io.h"
#include "polyskel/polycut/polycube_volume.h"
#include "polyskel/polycut/polycut_labeling.h"
#include "polycut/detail/self_intersection.h"

namespace {

using namespace polyskel;

template <typename Matrix>
void write_matrix(std::ofstream& out, const Matrix& m) {
  const std::int64_t rows = m.rows(), cols = m.cols();
  out.write(reinterpret_cast<const char*>(&rows), sizeof rows);
  out.write(reinterpret_cast<const char*>(&cols), sizeof cols);
  out.write(reinterpret_cast<const char*>(m.data()), static_cast<std::streamsize>(sizeof(typename Matrix::Scalar) * m.size()));
}

template <typename Matrix>
void read_matrix(std::ifstream& in, Matrix& m) {
  std::int64_t rows = 0, cols = 0;
  in.read(reinterpret_cast<char*>(&rows), sizeof rows);
  in.read(reinterpret_cast<char*>(&cols), sizeof cols);
  m.resize(rows, cols);
  in.read(reinterpret_cast<char*>(m.data()), static_cast<std::streamsize>(sizeof(typename Matrix::Scalar) * m.size()));
}

void store_map(const polycut::PolycubeVolumeResult& r, const std::filesystem::path& path) {
  std::ofstream out(path, std::ios::binary);
  write_matrix(out, r.surface.V);
  write_matrix(out, r.surface.F);
  write_matrix(out, r.labeling);
  write_matrix(out, r.chart_of_face);
  write_matrix(out, r.tets.V);
  write_matrix(out, r.tets.T);
  write_matrix(out, r.polycube_tets.V);
  Eigen::MatrixX2d planes(static_cast<Eigen::Index>(r.planes.size()), 2);
  for (size_t i = 0; i < r.planes.size(); ++i) planes.row(static_cast<Eigen::Index>(i)) << r.planes[i].axis, r.planes[i].coordinate;
  write_matrix(out, planes);
  out.write(reinterpret_cast<const char*>(&r.input_diagonal), sizeof r.input_diagonal);
  if (!out) throw IoError(path.string(), "cannot write the map cache");
}

polycut::PolycubeVolumeResult load_map(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  polycut::PolycubeVolumeResult r;
  read_matrix(in, r.surface.V);
  read_matrix(in, r.surface.F);
  read_matrix(in, r.labeling);
  read_matrix(in, r.chart_of_face);
  read_matrix(in, r.tets.V);
  read_matrix(in, r.tets.T);
  read_matrix(in, r.polycube_tets.V);
  r.polycube_tets.T = r.tets.T;
  Eigen::MatrixX2d planes;
  read_matrix(in, planes);
  for (Eigen::Index i = 0; i < planes.rows(); ++i)
    r.planes.push_back({static_cast<int>(planes(i, 0)), planes(i, 1)});
  in.read(reinterpret_cast<char*>(&r.input_diagonal), sizeof r.input_diagonal);
  if (!in) throw IoError(path.string(), "cannot read the map cache");
  return r;
}

void apply_option(polycut::PolycubeVolumeOptions& o, const std::string& key, double value) {
  if (key == "hex_count") o.quantization.target_hex_count = static_cast<int>(value);
  else if (key == "padding") o.hex_meshing.padding = value;
  else if (key == "slide_reach") o.hex_smoothing.slide_reach = value;
  else if (key == "sweeps") o.hex_smoothing.worst_hex_sweeps = static_cast<int>(value);
  else if (key == "threshold") o.hex_smoothing.worst_hex_threshold = value;
  else if (key == "worst_reach") o.hex_smoothing.worst_hex_reach = value;
  else if (key == "fidelity") o.hex_smoothing.fidelity_tolerance = value;
  else if (key == "rings") o.hex_smoothing.rings = static_cast<int>(value);
  else if (key == "quality") o.hex_smoothing.quality_threshold = value;
  else if (key == "no_sliding") o.hex_smoothing.slide_boundary = value == 0.0;
  else if (key == "surface_theta") o.surface_map.surface_energy.theta = value;
  else if (key == "exact_location") {  // 0 quantised tets, 1 exact inverse, 2 exact inverse where folded
    using Location = polycut::HexMeshingOptions::Location;
    o.hex_meshing.location = value == 1.0 ? Location::exact_inverse
                             : value == 2.0 ? Location::exact_inverse_where_folded
                                            : Location::quantised_tets;
  } else if (key == "folded_rings") o.hex_meshing.folded_region_rings = static_cast<int>(value);
  else if (key == "retry") o.hex_meshing.retry_where_folded = value != 0.0;
  else if (key == "search_rounds") o.hex_smoothing.search_rounds = static_cast<int>(value);
  else if (key == "patch_rounds") o.hex_smoothing.patch_rounds = static_cast<int>(value);
  else if (key == "patch_rings") o.hex_smoothing.patch_rings = static_cast<int>(value);
  else if (key == "patch_reach") o.hex_smoothing.patch_reach = value;
  else throw InvalidInputError("unknown option " + key);
}

int run(int argc, char** argv) {
  // The smoothing passes report what they did at debug level (moves kept per pass).
  if (std::getenv("POLYSKEL_DEBUG") != nullptr) set_log_level(spdlog::level::debug);
  const std::string mode = argc > 1 ? argv[1] : "";
  if (mode == "map" && argc >= 5) {
    const TriMesh mesh = io::read_mesh(argv[2]);
    const auto labels = io::read_labels(argv[3], mesh.n_faces());
    const auto labelled = polycut::refine_polycube_labeling(mesh, labels, {});
    polycut::PolycubeVolumeOptions options;
    for (int i = 5; i < argc; ++i) {
      const std::string arg = argv[i];
      const size_t eq = arg.find('=');
      apply_option(options, arg.substr(0, eq), std::stod(arg.substr(eq + 1)));
    }
    options.build_hex_mesh = false;
    store_map(polycut::run_polycube_volume(labelled.surface, labelled.labels, options), argv[4]);
    return 0;
  }
  if (mode == "check" && argc >= 3) {
    const polycut::PolycubeVolumeResult r = load_map(argv[2]);
    TriMesh pc{r.polycube_tets.V.topRows(r.surface.n_vertices()), r.surface.F};
    const auto hit = polycut::detail::find_self_intersection(pc);
    if (hit) fmt::print("polycube surface self-intersects: triangles {} and {}\n", hit->first, hit->second);
    else fmt::print("polycube surface does not self-intersect\n");
    return 0;
  }
  if (mode == "hex" && argc >= 4) {
    polycut::PolycubeVolumeOptions options;
    for (int i = 4; i < argc; ++i) {
      const std::string arg = argv[i];
      const size_t eq = arg.find('=');
      apply_option(options, arg.substr(0, eq), std::stod(arg.substr(eq + 1)));
    }
    polycut::PolycubeVolumeResult r = load_map(argv[2]);
    polycut::build_polycube_hex_mesh(r, options);
    const std::filesystem::path dir = argv[3];
    std::filesystem::create_directories(dir);
    io::write_medit(dir / "hex.mesh", r.hex.hexes, r.hex.boundary_quads);
    io::write_vtk(dir / "hex.vtk", r.hex.hexes, {{"scaled_jacobian", r.hex_scaled_jacobian}});
    io::write_medit(dir / "grid.mesh", HexMesh{r.hex.grid_V, r.hex.hexes.H}, r.hex.boundary_quads);
    double smoothing = 0.0;
    for (const auto& [stage, seconds] : r.times) smoothing += stage == "hex smoothing" ? seconds : 0.0;
    fmt::print("{{\"hexes\": {}, \"sj_min\": {:.4f}, \"sj_mean\": {:.4f}, \"sj_p01\": {:.4f}, \"inverted_hexes\": {}, "
               "\"hausdorff_pct\": {:.3f}, \"surface_to_hex_pct\": {:.3f}, \"hex_to_surface_pct\": {:.3f}, "
               "\"quantised_inverted_tets\": {}, \"located_where_folded\": {}, \"worst_hex_moves\": {}, \"patches\": {}, \"fidelity_moves\": {}, \"smoothing_s\": {:.1f}}}\n",
               r.hex.hexes.H.rows(), r.hex_quality.min, r.hex_quality.mean, r.hex_quality.p01, r.hex_quality.n_inverted,
               100.0 * r.hausdorff_rel, 100.0 * r.hausdorff.surface_to_boundary / r.input_diagonal,
               100.0 * r.hausdorff.boundary_to_surface / r.input_diagonal, r.quantized.n_inverted_tets, r.hex_located_where_folded,
               r.hex_smoothing.n_worst_hex_moves, r.hex_smoothing.n_patch_moves, r.hex_smoothing.n_fidelity_moves, smoothing);
    return 0;
  }
  fmt::print(stderr, "usage: {0} map MESH LABELS CACHE | {0} hex CACHE OUTDIR [KEY=VALUE...] | {0} check CACHE\n", argv[0]);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 1;
  }
}
