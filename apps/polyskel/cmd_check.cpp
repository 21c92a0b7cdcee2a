// SPDX-License-Identifier: GPL-3.0-or-later
// polyskel check MESH LABELING [--json]: the validity and monotonicity of a PolyCube labelling.

#include <algorithm>

#include <fmt/format.h>

#include "command.h"
#include "polyskel/geometry/mesh_adjacency.h"
#include "polyskel/geometry/mesh_measures.h"
#include "polyskel/io/labels_io.h"
#include "polyskel/polycut/chart_analysis.h"
#include "polyskel/polycut/polycut_labeling.h"

namespace polyskel::cli {

nlohmann::json labeling_summary_json(const polycut::LabelingSummary& s);

namespace {

/// Where each zero-length PolyCube edge is: its two charts, the chart both its ends touch,
/// its end vertices and its length, so a user can find it in a viewer.
nlohmann::json zero_length_edge_details(const TriMesh& mesh, const polycut::Labeling& labels) {
  const auto adjacency = geometry::build_adjacency(mesh);
  const auto analysis = polycut::analyze_charts(mesh, adjacency, labels);
  auto chart_json = [&](int c) {
    return nlohmann::json{{"chart", c},
                          {"label", analysis.chart_label[static_cast<size_t>(c)]},
                          {"triangles", analysis.chart_faces[static_cast<size_t>(c)].size()}};
  };
  nlohmann::json details = nlohmann::json::array();
  for (int b : polycut::zero_length_boundaries(analysis)) {
    const auto& boundary = analysis.boundaries[static_cast<size_t>(b)];
    double length = 0.0;
    for (size_t i = 0; i + 1 < boundary.vertices.size(); ++i)
      length += (mesh.vertex(boundary.vertices[i + 1]) - mesh.vertex(boundary.vertices[i])).norm();
    nlohmann::json plane_charts = nlohmann::json::array();
    const auto first = analysis.vertex_charts.row(boundary.vertices.front());
    const auto last = analysis.vertex_charts.row(boundary.vertices.back());
    for (int c : first)
      if (polycut::label_axis(analysis.chart_label[static_cast<size_t>(c)]) == boundary.axis &&
          std::find(last.begin(), last.end(), c) != last.end())
        plane_charts.push_back(chart_json(c));
    details.push_back({{"charts", {chart_json(boundary.chart_a), chart_json(boundary.chart_b)}},
                       {"plane_charts", plane_charts},
                       {"end_vertices", {boundary.vertices.front(), boundary.vertices.back()}},
                       {"edges", boundary.edges.size()},
                       {"length", length}});
  }
  return details;
}

}  // namespace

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
    report["zero_length_edge_details"] = zero_length_edge_details(mesh, labels);
    const std::string text = fmt::format(
        "{}: {} and {}\n  charts {}  corners {}  boundaries {}  turning points {} (coarse {}, strict {})\n"
        "  opposite adjacencies {} edge / {} vertex  charts with < 4 neighbours {}  corners of valence != 3 {}\n"
        "  zero-length PolyCube edges {} (not embeddable when > 0)\n"
        "  realisable as a PolyCube (some plane order embeds every face): {}\n"
        "  fidelity {:.1f} deg mean, {:.1f} max\n",
        *labels_path, s.valid ? "valid" : "INVALID", s.n_turning_points == 0 ? "monotone" : "NOT monotone",
        s.n_charts, s.n_corners, s.n_boundaries, s.n_turning_points, s.n_turning_points_persistence,
        s.n_turning_points_strict, s.n_opposite_edge_adjacencies, s.n_opposite_vertex_adjacencies,
        s.n_charts_with_few_neighbours, s.n_corners_bad_valence, s.n_zero_length_edges,
        s.realisable == "no" ? fmt::format("NO ({} faces and corners cannot be embedded)", s.n_unrealisable_faces) : s.realisable,
        s.fidelity_mean_deg,
        s.fidelity_max_deg);
    print_report(*as_json, report, text);
    return s.valid && s.n_turning_points == 0 ? 0 : 3;
  });
}

}  // namespace polyskel::cli
