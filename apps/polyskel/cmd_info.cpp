// SPDX-License-Identifier: GPL-3.0-or-later
// polyskel info MESH [--json]: the topology report of a mesh (or the size of a point set).

#include <fmt/format.h>

#include "command.h"
#include "polyskel/geometry/topology_report.h"

namespace polyskel::cli {

namespace {

nlohmann::json to_json(const geometry::TopologyReport& r) {
  const auto& box = r.bounding_box;
  return {{"vertices", r.n_vertices},
          {"faces", r.n_faces},
          {"edges", r.n_edges},
          {"closed", r.closed},
          {"edge_manifold", r.edge_manifold},
          {"vertex_manifold", r.vertex_manifold},
          {"oriented", r.oriented},
          {"components", r.n_components},
          {"genus", r.genus},
          {"euler_characteristic", r.euler_characteristic},
          {"border_edges", r.n_border_edges},
          {"nonmanifold_edges", r.n_nonmanifold_edges},
          {"nonmanifold_vertices", r.n_nonmanifold_vertices},
          {"inconsistent_edges", r.n_inconsistent_edges},
          {"isolated_vertices", r.n_isolated_vertices},
          {"degenerate_faces", r.n_degenerate_faces},
          {"duplicate_vertices", r.n_duplicate_vertices},
          {"signed_volume", r.signed_volume},
          {"bbox_min", {box.min.x(), box.min.y(), box.min.z()}},
          {"bbox_max", {box.max.x(), box.max.y(), box.max.z()}},
          {"bbox_diagonal", box.diagonal()}};
}

std::string to_text(const std::string& path, const geometry::TopologyReport& r) {
  const auto yes = [](bool b) { return b ? "yes" : "no"; };
  std::string text = fmt::format("{}\n", path);
  text += fmt::format("  vertices {}  faces {}  edges {}\n", r.n_vertices, r.n_faces, r.n_edges);
  text += fmt::format("  closed {}  edge-manifold {}  vertex-manifold {}  oriented {}\n",
                      yes(r.closed), yes(r.edge_manifold), yes(r.vertex_manifold), yes(r.oriented));
  text += fmt::format("  components {}  genus {}  euler characteristic {}\n", r.n_components,
                      r.genus, r.euler_characteristic);
  text += fmt::format(
      "  border edges {}  non-manifold edges {}  non-manifold vertices {}  degenerate faces {}  "
      "duplicate vertices {}  isolated vertices {}\n",
      r.n_border_edges, r.n_nonmanifold_edges, r.n_nonmanifold_vertices, r.n_degenerate_faces,
      r.n_duplicate_vertices, r.n_isolated_vertices);
  text += fmt::format("  bounding box diagonal {:.6g}  signed volume {:.6g}\n",
                      r.bounding_box.diagonal(), r.signed_volume);
  return text;
}

}  // namespace

void register_info(CLI::App& app, const GlobalOptions& /*global*/) {
  auto* command = app.add_subcommand("info", "print the topology report of a mesh");
  auto path = std::make_shared<std::string>();
  auto as_json = std::make_shared<bool>(false);
  command->add_option("MESH", *path, "mesh file (.obj .off .ply .stl .xyz)")->required();
  command->add_flag("--json", *as_json, "machine-readable report on stdout");
  set_command_body(command, [=] {
    const TriMesh mesh = read_input_mesh(*path, /*allow_points=*/true);
    const auto report = geometry::compute_topology_report(mesh);
    nlohmann::json json = to_json(report);
    json["file"] = *path;
    print_report(*as_json, json, to_text(*path, report));
    return 0;
  });
}

}  // namespace polyskel::cli
