// SPDX-License-Identifier: GPL-3.0-or-later
// polyskel check MESH LABELING [--json]: the validity and monotonicity of a PolyCube labelling.

#include <fmt/format.h>

#include "command.h"
#include "polyskel/geometry/mesh_measures.h"
#include "polyskel/io/labels_io.h"
#include "polyskel/polycut/polycut_labeling.h"

namespace polyskel::cli {

nlohmann::json labeling_summary_json(const polycut::LabelingSummary& s);

void register_check(CLI::App& app, const GlobalOptions& /*global*/) {
  auto* command = app.add_subcommand("check", "check a PolyCube labelling: validity criteria and turning points");
  auto mesh_path = std::make_shared<std::string>();
  auto labels_path = std::make_shared<std::string>();
  auto as_json = std::make_shared<bool>(false);
  command->add_option("MESH", *mesh_path, "the labelled triangle mesh")->required();
  command->add_option("LABELING", *labels_path, "one integer in [0,5] per triangle (+X,-X,+Y,-Y,+Z,-Z)")->required();
  command->add_flag("--json", *as_json, "machine-readable report on stdout");
  set_command_body(command, [=] {
    TriMesh mesh = read_input_mesh(*mesh_path);
    const auto labels = io::read_labels(*labels_path, mesh.n_faces());
    // Labels refer to outward normals, as in the checkers of the field.
    if (geometry::signed_volume(mesh) < 0.0) mesh.F.col(1).swap(mesh.F.col(2));
    const auto s = polycut::summarize_labeling(mesh, labels);
    nlohmann::json report = labeling_summary_json(s);
    report["monotone"] = s.n_turning_points == 0;
    report["mesh"] = *mesh_path;
    report["labeling"] = *labels_path;
    const std::string text = fmt::format(
        "{}: {} and {}\n  charts {}  corners {}  boundaries {}  turning points {} (coarse {}, strict {})\n"
        "  opposite adjacencies {} edge / {} vertex  charts with < 4 neighbours {}  corners of valence != 3 {}\n"
        "  zero-length PolyCube edges {} (not embeddable when > 0)\n"
        "  fidelity {:.1f} deg mean, {:.1f} max\n",
        *labels_path, s.valid ? "valid" : "INVALID", s.n_turning_points == 0 ? "monotone" : "NOT monotone",
        s.n_charts, s.n_corners, s.n_boundaries, s.n_turning_points, s.n_turning_points_persistence,
        s.n_turning_points_strict, s.n_opposite_edge_adjacencies, s.n_opposite_vertex_adjacencies,
        s.n_charts_with_few_neighbours, s.n_corners_bad_valence, s.n_zero_length_edges, s.fidelity_mean_deg,
        s.fidelity_max_deg);
    print_report(*as_json, report, text);
    return s.valid && s.n_turning_points == 0 ? 0 : 3;
  });
}

}  // namespace polyskel::cli
