// SPDX-License-Identifier: GPL-3.0-or-later
// polyskel register SOURCE TARGET [-o ALIGNED] [--roi-out ROI.txt] [--json]
// polyskel register --sequence REF POSE... [-o FOLDER] [--json]
// Pose registration (thesis Appendix A): the rigid motion mapping SOURCE onto TARGET through
// the region whose Gaussian curvature did not change.

#include <fmt/format.h>

#include <map>
#include <memory>

#include "command.h"
#include "picture_inputs.h"
#include "polyskel/core/atomic_file.h"
#include "polyskel/core/error.h"
#include "polyskel/core/timer.h"
#include "polyskel/io/write_mesh.h"
#include "polyskel/registration/pose_registration.h"

namespace polyskel::cli {

namespace {

namespace fs = std::filesystem;
using registration::PoseRegistrationOptions;
using registration::PoseRegistrationResult;

struct RegisterArgs {
  std::vector<std::string> files;
  std::string output;
  std::string roi_output;
  bool sequence = false;
  bool as_json = false;
  bool png = false;  // --png / --glb: picture of each aligned pose over its target, next to -o
  bool glb = false;
  PoseRegistrationOptions options;
};

// SOURCE moved onto TARGET, drawn over TARGET (issue 7): grey where they coincide.
void write_pose_pictures(const RegisterArgs& args, const fs::path& stem, const TriMesh& aligned, const std::string& name,
                         const TriMesh& target, const std::string& target_name) {
  if (!args.png && !args.glb) return;
  render::PictureContent content;
  content.title = fmt::format("{} aligned onto {}", fs::path(name).filename().string(),
                              fs::path(target_name).filename().string());
  content.surfaces.push_back({"aligned " + fs::path(name).filename().string(), aligned, std::nullopt, false});
  content.surfaces.push_back({"target " + fs::path(target_name).filename().string(), target, std::nullopt, false});
  write_result_files(stem, content, args.png, args.glb);
}

nlohmann::json matrix_json(const Eigen::Matrix4d& T) {
  nlohmann::json rows = nlohmann::json::array();
  for (int r = 0; r < 4; ++r) rows.push_back({T(r, 0), T(r, 1), T(r, 2), T(r, 3)});
  return rows;
}

nlohmann::json result_json(const PoseRegistrationResult& result) {
  const auto& s = result.stats;
  nlohmann::json stages = nlohmann::json::object();
  double total = 0.0;
  for (const auto& [stage, seconds] : s.times) {
    stages[stage] = 1e3 * seconds;
    total += seconds;
  }
  const double diagonal = s.diagonal > 0.0 ? s.diagonal : 1.0;
  return {{"valid", result.valid},
          {"matrix", matrix_json(result.motion.matrix())},
          {"rotation_angle_deg", result.motion.angle() * 180.0 / 3.14159265358979323846},
          {"rms_roi", s.rms_roi},
          {"rms_all", s.rms_all},
          {"rms_roi_rel", s.rms_roi / diagonal},
          {"rms_all_rel", s.rms_all / diagonal},
          {"roi_vertices", s.n_roi_vertices},
          {"roi_area_fraction", s.roi_area_fraction},
          {"curvature_roi_vertices", s.n_curvature_roi_vertices},
          {"curvature_roi_area_fraction", s.curvature_roi_area_fraction},
          {"candidates", s.n_candidates},
          {"chosen_candidate", s.chosen_candidate},
          {"trimming_rounds", s.trimming_rounds},
          {"seeds", s.n_seeds},
          {"sigma", s.sigma},
          {"epsilon", s.epsilon},
          {"vertices", s.n_vertices},
          {"diagonal", s.diagonal},
          {"time_ms", 1e3 * total},
          {"stage_ms", stages}};
}

std::string result_text(const PoseRegistrationResult& result) {
  const auto& s = result.stats;
  const Eigen::Matrix4d T = result.motion.matrix();
  std::string text = "  matrix (maps the source onto the target):\n";
  for (int r = 0; r < 4; ++r)
    text += fmt::format("    {:>14.9f} {:>14.9f} {:>14.9f} {:>14.9f}\n", T(r, 0), T(r, 1), T(r, 2), T(r, 3));
  double total = 0.0;
  for (const auto& stage : s.times) total += stage.second;
  const double diagonal = s.diagonal > 0.0 ? s.diagonal : 1.0;
  text += fmt::format("  ROI {} of {} vertices, area fraction {:.4f}\n", s.n_roi_vertices, s.n_vertices,
                      s.roi_area_fraction);
  text += fmt::format("  RMS on ROI {:.6g} ({:.4f}% of diagonal), on all vertices {:.6g} ({:.4f}%)\n", s.rms_roi,
                      100.0 * s.rms_roi / diagonal, s.rms_all, 100.0 * s.rms_all / diagonal);
  text += fmt::format("  time {:.1f} ms\n", 1e3 * total);
  return text;
}

std::string roi_text(const std::vector<int>& roi) {
  std::string text;
  for (int v : roi) text += fmt::format("{}\n", v);
  return text;
}

int run_pair(const RegisterArgs& args) {
  if (args.files.size() != 2)
    throw InvalidInputError(fmt::format("register needs SOURCE and TARGET (got {} file(s)); use --sequence for more",
                                        args.files.size()));
  if ((args.png || args.glb) && args.output.empty()) throw InvalidInputError("--png and --glb write next to -o ALIGNED: give -o");
  const TriMesh source = read_input_mesh(args.files[0]);
  const TriMesh target = read_input_mesh(args.files[1]);
  registration::check_same_connectivity(source, target, args.files[0], args.files[1]);
  const auto result = registration::register_poses(source, target, args.options);
  if (!result.valid) throw SolverError(fmt::format("cannot register {} onto {}: {}", args.files[0], args.files[1],
                                                   result.invalid_reason));
  if (!args.output.empty()) {
    ensure_output_folder(fs::path(args.output).parent_path());
    TriMesh aligned = source;
    aligned.V = registration::apply_rigid_motion(result.motion, source.V);
    io::write_mesh(args.output, aligned);
    write_pose_pictures(args, fs::path(args.output).replace_extension(), aligned, args.files[0], target, args.files[1]);
  }
  if (!args.roi_output.empty()) {
    ensure_output_folder(fs::path(args.roi_output).parent_path());
    write_text_atomically(args.roi_output, roi_text(result.roi));
  }
  nlohmann::json json = result_json(result);
  json["source"] = args.files[0];
  json["target"] = args.files[1];
  print_report(args.as_json, json, fmt::format("{} -> {}\n", args.files[0], args.files[1]) + result_text(result));
  return 0;
}

int run_sequence(const RegisterArgs& args) {
  if (args.files.size() < 2) throw InvalidInputError("--sequence needs REF and at least one POSE");
  if (!args.roi_output.empty()) throw InvalidInputError("--roi-out is for one pair; not with --sequence");
  Timer timer;
  if ((args.png || args.glb) && args.output.empty()) throw InvalidInputError("--png and --glb write into -o FOLDER: give -o");
  const TriMesh reference = read_input_mesh(args.files[0]);
  std::vector<TriMesh> poses;
  for (size_t i = 1; i < args.files.size(); ++i) {
    poses.push_back(read_input_mesh(args.files[i]));
    registration::check_same_connectivity(poses.back(), reference, args.files[i], args.files[0]);
  }
  const double read_seconds = timer.seconds();
  timer.reset();
  const auto results = registration::register_sequence(reference, poses, args.options);
  const double register_seconds = timer.seconds();
  for (size_t i = 0; i < results.size(); ++i)
    if (!results[i].valid)
      throw SolverError(fmt::format("cannot register {}: {}", args.files[i + 1], results[i].invalid_reason));
  if (!args.output.empty()) {
    ensure_output_folder(args.output);
    for (size_t i = 0; i < poses.size(); ++i) {
      TriMesh aligned = poses[i];
      aligned.V = registration::apply_rigid_motion(results[i].motion, poses[i].V);
      const fs::path out = fs::path(args.output) / fs::path(args.files[i + 1]).filename();
      io::write_mesh(out, aligned);
      write_pose_pictures(args, fs::path(out).replace_extension(), aligned, args.files[i + 1], reference, args.files[0]);
    }
  }
  nlohmann::json json{{"reference", args.files[0]}, {"poses", nlohmann::json::array()},
                      {"read_ms", 1e3 * read_seconds}, {"time_ms", 1e3 * register_seconds}};
  std::string text = fmt::format("reference {}: {} poses registered in {:.1f} ms (reading {:.1f} ms)\n", args.files[0],
                                 poses.size(), 1e3 * register_seconds, 1e3 * read_seconds);
  text += fmt::format("  {:<32} {:>9} {:>9} {:>12} {:>12} {:>9}\n", "pose", "ROI", "ROI area", "RMS ROI %diag",
                      "RMS all %diag", "angle");
  for (size_t i = 0; i < results.size(); ++i) {
    nlohmann::json entry = result_json(results[i]);
    entry["pose"] = args.files[i + 1];
    json["poses"].push_back(entry);
    const auto& s = results[i].stats;
    text += fmt::format("  {:<32} {:>9} {:>9.4f} {:>12.4f} {:>12.4f} {:>9.2f}\n",
                        fs::path(args.files[i + 1]).filename().string(), s.n_roi_vertices, s.roi_area_fraction,
                        100.0 * s.rms_roi / s.diagonal, 100.0 * s.rms_all / s.diagonal,
                        results[i].motion.angle() * 180.0 / 3.14159265358979323846);
  }
  print_report(args.as_json, json, text);
  return 0;
}

}  // namespace

void register_register(CLI::App& app, const GlobalOptions& /*global*/) {
  auto* command = app.add_subcommand(
      "register", "rigidly align poses with the same connectivity through their unchanged part (thesis App. A)");
  auto args = std::make_shared<RegisterArgs>();
  command->add_option("FILES", args->files, "SOURCE TARGET, or with --sequence: REF POSE...")
      ->required()
      ->check(CLI::ExistingFile);
  command->add_flag("--sequence", args->sequence, "align every POSE onto REF (in parallel), one report");
  command->add_option("-o,--output", args->output,
                      "write SOURCE moved onto TARGET (.obj .off .ply .stl); with --sequence: a folder");
  command->add_option("--roi-out", args->roi_output, "write the ROI vertex indices (0-based, one a line)");
  command->add_flag("--json", args->as_json, "machine-readable report on stdout");
  command->add_flag("--png", args->png, "also write a picture of each aligned pose over its target (next to -o)");
  command->add_flag("--glb", args->glb, "also write the aligned pose and its target as glTF binary (next to -o)");
  auto& o = args->options;
  const std::map<std::string, registration::RoiChoice> choices{{"largest", registration::RoiChoice::LargestArea},
                                                                {"consensus", registration::RoiChoice::Consensus}};
  command->add_option("--roi-choice", o.roi_choice,
                      "largest: the thesis' largest-area ROI; consensus: fit the largest candidates and keep the one "
                      "most vertices agree with (default: largest)")
      ->transform(CLI::CheckedTransformer(choices, CLI::ignore_case));
  const std::map<std::string, registration::RoiFit> fits{{"least-squares", registration::RoiFit::LeastSquares},
                                                          {"trimmed", registration::RoiFit::Trimmed}};
  command->add_option("--fit", o.roi_fit,
                      "least-squares: the thesis' fit on the whole ROI; trimmed: least trimmed squares on the ROI "
                      "(keeps the best-fitting --trimmed-fraction of its area; default: least-squares)")
      ->transform(CLI::CheckedTransformer(fits, CLI::ignore_case));
  command->add_option("--trimmed-fraction", o.trimmed_area_fraction,
                      "trimmed fit: fraction of the ROI's area kept (default 0.5)")
      ->check(CLI::Range(0.0, 1.0));
  command->add_option("--sigma-factor", o.roi.sigma_factor, "Eq. A.3 factor of sigma (default 0.2)")
      ->check(CLI::PositiveNumber);
  command->add_option("--low-deviation-fraction", o.roi.low_deviation_fraction,
                      "Eq. A.3 fraction of least-deviating vertices LD (default 0.8)")
      ->check(CLI::Range(0.0, 1.0));
  command->add_option("--candidates", o.n_candidates, "consensus: largest candidate ROIs tried (default 5)")
      ->check(CLI::PositiveNumber);
  command->add_option("--inlier-distance-rel", o.inlier_distance_rel,
                      "consensus: inlier residual as a fraction of the bounding-box diagonal (default 0.005)")
      ->check(CLI::PositiveNumber);
  set_command_body(command, [=] { return args->sequence ? run_sequence(*args) : run_pair(*args); });
}

}  // namespace polyskel::cli
