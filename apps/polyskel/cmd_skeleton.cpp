// SPDX-License-Identifier: GPL-3.0-or-later
// polyskel skeleton INPUT -o OUT.(skel|cg|obj) [--method naive|accurate] [--balls OUT.obj] [--resolution N] [--grid G] [--json]:
// the perception-based curve-skeleton of a mesh or a point cloud (thesis ch. 5).

#include <fmt/format.h>

#include <filesystem>

#include "command.h"
#include "picture_inputs.h"
#include "polyskel/core/error.h"
#include "polyskel/io/write_mesh.h"
#include "polyskel/skeleton/perceptual_skeleton.h"
#include "polyskel/skeleton/skeleton_io.h"

namespace polyskel::cli {

namespace {

struct SkeletonCommandOptions {
  std::string input;
  std::string output;
  std::string method = "naive";
  std::string balls;  ///< --balls OUT.obj: maximal-ball reconstruction (Fig. 5.15)
  int resolution = 0;  ///< silhouette size actually used (reported)
  bool json = false;
  bool png = false;  // --png / --glb: picture next to OUT (issue 7)
  bool glb = false;
  skeleton::NaiveSkeletonOptions naive;
};

nlohmann::json to_json(const SkeletonCommandOptions& o, const skeleton::SkeletonResult& r, std::size_t n_input) {
  const auto& g = r.graph_stats;
  nlohmann::json times = nlohmann::json::object();
  double total = 0.0;
  for (const auto& [stage, s] : r.times) {
    times[stage] = s;
    total += s;
  }
  const auto& n = r.naive;
  const auto& a = r.accurate;
  nlohmann::json method_stats;
  if (o.method == "accurate")
    method_stats = {{"views", a.views},
                    {"views_per_sequence", a.views_per_sequence},
                    {"symmetry_points", a.symmetry_points},
                    {"kept_points", a.kept_points},
                    {"row_samples", a.row_samples},
                    {"bundles", a.bundles},
                    {"cloud_points", a.cloud_points},
                    {"outside_points", a.outside_points},
                    {"loops_closed", a.loops_closed},
                    {"pruned_branches", a.pruned_branches},
                    {"bridges", a.bridges},
                    {"gaps_closed", a.gaps_closed},
                    {"leaves_joined", a.leaves_joined},
                    {"unique_points", a.unique_points},
                    {"occlusion_free_points", a.occlusion_free_points}};
  else
    method_stats = {{"parts", n.parts},
                    {"views", n.views},
                    {"silhouettes", n.silhouettes},
                    {"votes", n.votes},
                    {"voted_voxels", n.voted_voxels},
                    {"hull_voxels", n.hull_voxels},
                    {"tree_nodes", n.tree_nodes},
                    {"pruned_branches", n.pruned_branches},
                    {"collapsed_branches", n.collapsed_branches},
                    {"loops_closed", n.loops_closed},
                    {"trimmed_tips", n.trimmed_tips},
                    {"roughness_ratio", n.roughness_ratio},
                    {"noisy_parts", n.noisy_parts},
                    {"denoising_steps", n.denoising_steps},
                    {"denoised_roughness_ratio", n.denoised_roughness_ratio}};
  return {{"input", o.input},
          {"output", o.output},
          {"method", o.method},
          {"input_elements", n_input},
          {"resolution", o.resolution},
          {"grid", o.naive.grid},
          {"nodes", g.nodes},
          {"edges", g.edges},
          {"leaves", g.leaves},
          {"joints", g.joints},
          {"loops", g.loops},
          {"components", g.components},
          {"length", g.length},
          {o.method, method_stats},
          {"times", times},
          {"total_seconds", total}};
}

std::string to_text(const SkeletonCommandOptions& o, const skeleton::SkeletonResult& r) {
  const auto& g = r.graph_stats;
  std::string text = fmt::format("{} -> {} ({} method)\n", o.input, o.output, o.method);
  text += fmt::format("  nodes {}  edges {}  leaves {}  joints {}  loops {}  components {}\n", g.nodes, g.edges,
                      g.leaves, g.joints, g.loops, g.components);
  double total = 0.0;
  std::string stages;
  for (const auto& [stage, s] : r.times) {
    stages += fmt::format("  {} {:.3f}s", stage, s);
    total += s;
  }
  text += fmt::format(" {}\n  total {:.3f}s\n", stages, total);
  return text;
}

}  // namespace

void register_skeleton(CLI::App& app, const GlobalOptions& /*global*/) {
  auto* command = app.add_subcommand(
      "skeleton", "perception-based curve-skeleton of a mesh or point cloud (thesis ch. 5)");
  auto o = std::make_shared<SkeletonCommandOptions>();
  command->add_option("INPUT", o->input, "mesh (.obj .off .ply .stl) or point cloud (.xyz, .ply without faces)")
      ->required()
      ->check(CLI::ExistingFile);
  command->add_option("-o,--output", o->output, "output skeleton; format by extension: .skel .cg .obj")->required();
  command->add_option("--method", o->method, "naive (thesis §5.1) or accurate (§5.2, meshes only)")
      ->check(CLI::IsMember({"naive", "accurate"}))
      ->capture_default_str();
  auto* resolution = command->add_option("--resolution", o->naive.resolution,
                                         "silhouette size in pixels (§5.1.5; accurate method: default 256)")
                          ->check(CLI::Range(32, 8192))
                          ->capture_default_str();
  command->add_option("--grid", o->naive.grid, "voxels on the longest side of the voting grid (Eq. 5.4)")
      ->check(CLI::Range(8, 1024))
      ->capture_default_str();
  command->add_option("--smoothing", o->naive.smoothing.iterations, "Laplacian smoothing sweeps (§5.1.4)")
      ->check(CLI::Range(0, 100000))
      ->capture_default_str();
  command->add_option("--silhouette-smoothing", o->naive.silhouette_smoothing,
                      "meshes: smooth each silhouette's boundary, sigma in voxels (0: off)")
      ->check(CLI::Range(0.0, 10.0))
      ->capture_default_str();
  command->add_option("--noise-ratio", o->naive.noise_ratio,
                      "meshes: silhouette roughness ratio (fine / coarse scale) above which the input is noisy (0: never)")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  command->add_option("--noise-smoothing", o->naive.noise_smoothing,
                      "noisy meshes: silhouette smoothing, in units of the coarse roughness scale")
      ->check(CLI::Range(0.0, 10.0))
      ->capture_default_str();
  command->add_option("--noise-prune", o->naive.noise_prune,
                      "noisy meshes: pruning slack of the perceptual core, in units of the coarse roughness")
      ->check(CLI::Range(0.0, 100.0))
      ->capture_default_str();
  command->add_option("--noise-residual", o->naive.noise_residual,
                      "noisy meshes: smooth the surface until its vertex noise is this many pixels (0: off)")
      ->check(CLI::Range(0.0, 100.0))
      ->capture_default_str();
  command->add_flag("!--no-solid", o->naive.carve_solid, "use the visual hull only (thesis), not the mesh's solid");
  command->add_flag("--cloud-solid", o->naive.cloud_solid,
                    "point clouds: carve the visual hull by the solid the samples bound (off: measured mixed)");
  command->add_flag("!--no-loops", o->naive.recover_loops, "skip loop recovery (§5.1.4): output a forest");
  command->add_flag("!--no-tip-trimming", o->naive.trim_tips,
                    "keep the tips of terminal branches that lie in the zone of a node farther in");
  command->add_option("--balls", o->balls, "also write the maximal balls of the nodes as a mesh (Fig. 5.15)");
  command->add_flag("--json", o->json, "machine-readable report on stdout");
  command->add_flag("--png", o->png, "also write OUT's picture (.png): the skeleton over the translucent mesh");
  command->add_flag("--glb", o->glb, "also write OUT's scene as glTF binary (.glb)");
  set_command_body(command, [o, resolution] {
    skeleton::SkeletonOptions options;
    options.method = skeleton::parse_skeleton_method(o->method);
    options.naive = o->naive;
    if (resolution->count() > 0) options.accurate.resolution = o->naive.resolution;
    o->resolution = options.method == skeleton::SkeletonMethod::Accurate ? options.accurate.resolution : o->naive.resolution;
    options.validate();
    skeleton::skeleton_format_from_path(o->output);  // reject a bad extension before working
    const TriMesh shape = read_input_mesh(o->input, /*allow_points=*/true);
    const skeleton::SkeletonResult result = skeleton::compute_skeleton(shape, options, progress_callback());
    const std::filesystem::path out(o->output);
    if (out.has_parent_path()) ensure_output_folder(out.parent_path());
    skeleton::write_skeleton(out, result.graph);
    if (o->png || o->glb) {  // the skeleton over its translucent mesh, next to OUT (issue 7)
      render::PictureContent content;
      content.title = std::filesystem::path(o->input).filename().string() + " skeleton";
      if (shape.n_faces() > 0) content.surfaces.push_back({std::filesystem::path(o->input).filename().string(), shape, std::nullopt, false});
      content.skeleton = skeleton_layer(result.graph);
      write_result_files(std::filesystem::path(out).replace_extension(), content, o->png, o->glb);
    }
    if (!o->balls.empty()) {
      const std::filesystem::path balls(o->balls);
      if (balls.has_parent_path()) ensure_output_folder(balls.parent_path());
      io::write_mesh(balls, skeleton::maximal_balls(result.graph));
    }
    const std::size_t n_input = static_cast<std::size_t>(shape.n_faces() > 0 ? shape.n_faces() : shape.n_vertices());
    print_report(o->json, to_json(*o, result, n_input), to_text(*o, result));
    return 0;
  });
}

}  // namespace polyskel::cli
