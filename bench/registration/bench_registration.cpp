// SPDX-License-Identifier: GPL-3.0-or-later
// bench_registration: pose registration (thesis Appendix A, LargestArea and Consensus ROI
// choices) against a point-to-point ICP started from the identity.
//
//   polyskel_bench_registration synthetic [F]        generated articulated pairs, known answer
//   polyskel_bench_registration sequence DIR [REF|-] [F]   every pose of DIR aligned to its
//       reference (REF, or "-": the file named *reference*); F: the trimmed fit's area fraction
//   polyskel_bench_registration speed A B [LEVELS] [profile RUNS [THREADS]]   A and B 1-to-4
//       subdivided LEVELS times (2); "profile": RUNS thesis runs only, nothing printed (for a
//       profiler or an instruction counter; RUNS = 0 measures the reading and subdivision)
//
// Prints plain tables on stdout. Times are wall-clock, median of several runs.

#include <fmt/format.h>

#include <algorithm>
#include <ctime>
#include <filesystem>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "polyskel/core/log.h"
#include "polyskel/core/parallel.h"
#include "polyskel/core/timer.h"
#include "polyskel/geometry/mesh_measures.h"
#include "polyskel/geometry/subdivision.h"
#include "polyskel/io/read_mesh.h"
#include "polyskel/registration/gaussian_curvature.h"
#include "polyskel/registration/icp.h"
#include "polyskel/registration/pose_registration.h"
#include "registration/articulated_pose.h"
#include "support/shapes.h"

namespace fs = std::filesystem;
using namespace polyskel;
using namespace polyskel::registration;

namespace {

constexpr double kDegree = std::numbers::pi / 180.0;

PoseRegistrationOptions with_choice(RoiChoice choice, RoiFit fit = RoiFit::LeastSquares) {
  PoseRegistrationOptions options;
  options.roi_choice = choice;
  options.roi_fit = fit;
  return options;
}

/// The methods compared: the thesis, its ROI with a trimmed fit, and the consensus choice.
struct Method {
  const char* name;
  PoseRegistrationOptions options;
};
std::vector<Method> methods(double trimmed_fraction = PoseRegistrationOptions{}.trimmed_area_fraction) {
  Method trimmed{"trimmed", with_choice(RoiChoice::LargestArea, RoiFit::Trimmed)};
  trimmed.options.trimmed_area_fraction = trimmed_fraction;
  return {{"thesis", with_choice(RoiChoice::LargestArea)}, trimmed, {"consensus", with_choice(RoiChoice::Consensus)}};
}

/// Wall-clock seconds of `runs` calls of f, sorted (median: [size / 2]; the minimum, [0], is
/// the least disturbed by other jobs on a shared machine).
template <class F>
std::vector<double> run_times(int runs, F&& f) {
  std::vector<double> times;
  for (int i = 0; i < runs; ++i) {
    Timer timer;
    f();
    times.push_back(timer.seconds());
  }
  std::sort(times.begin(), times.end());
  return times;
}

template <class F>
double median_seconds(int runs, F&& f) {
  const std::vector<double> times = run_times(runs, std::forward<F>(f));
  return times[times.size() / 2];
}

struct Case {
  std::string name;
  TriMesh mesh;
  std::vector<test::Joint> joints;
};

std::vector<Case> synthetic_cases() {
  std::vector<Case> cases;
  const TriMesh tube = test::bumpy_tube(120, 24);
  cases.push_back({"tube, 1 limb 50deg", tube, {{Vec3(0.5, 0, 0), Vec3::UnitX(), Vec3::UnitZ(), 50 * kDegree, 0.1}}});
  cases.push_back({"tube, 2 limbs", tube,
                   {{Vec3(0.5, 0, 0), Vec3::UnitX(), Vec3::UnitZ(), 50 * kDegree, 0.1},
                    {Vec3(-0.5, 0, 0), -Vec3::UnitX(), Vec3(0, 1, 1).normalized(), -35 * kDegree, 0.1}}});
  const auto voxels = test::plus_star_voxels();
  cases.push_back({"voxel star, 2 arms", test::voxel_surface(voxels, 3),
                   {{Vec3(6.6, 3, 1), Vec3::UnitX(), Vec3::UnitY(), 40 * kDegree, 0.5},
                    {Vec3(3, 6.6, 1), Vec3::UnitY(), Vec3::UnitZ(), -45 * kDegree, 0.5}}});
  return cases;
}

int run_synthetic(double trimmed_fraction) {
  fmt::print("{:<24} {:<12} {:>7} {:>12} {:>14} {:>10} {:>9}\n", "case", "method", "motion", "rot.err(deg)",
             "unbent RMS/diag", "ROI frac", "ms");
  for (const Case& c : synthetic_cases()) {
    const TriMesh bent = test::bend(c.mesh, c.joints);
    const auto unbent = test::unbent_vertices(c.mesh, c.joints);
    std::mt19937_64 rng(1);
    for (const char* motion_kind : {"small", "random"}) {
      RigidMotion truth;
      if (std::string(motion_kind) == "small")
        truth = {Eigen::AngleAxisd(10 * kDegree, Vec3(1, 1, 1).normalized()).toRotationMatrix(), Vec3(0.05, 0.02, 0)};
      else
        truth = {test::random_rotation(rng), test::random_translation(rng, 2.0)};
      const TriMesh target = test::transformed(bent, truth.rotation, truth.translation);
      const double diagonal = geometry::bounding_box(target.V).diagonal();
      auto report = [&](const char* method, const RigidMotion& motion, double roi_fraction, double seconds) {
        const double rms = rms_distance(apply_rigid_motion(motion, c.mesh.V), target.V, unbent);
        fmt::print("{:<24} {:<12} {:>7} {:>12.4f} {:>14.2e} {:>10.3f} {:>9.2f}\n", c.name, method, motion_kind,
                   test::rotation_error_degrees(motion.rotation, truth.rotation), rms / diagonal, roi_fraction,
                   1e3 * seconds);
      };
      for (const Method& method : methods(trimmed_fraction)) {
        PoseRegistrationResult result;
        const double seconds = median_seconds(5, [&] { result = register_poses(c.mesh, target, method.options); });
        report(method.name, result.motion, result.stats.roi_area_fraction, seconds);
      }
      IcpResult icp;
      const double seconds = median_seconds(3, [&] { icp = icp_point_to_point(c.mesh.V, target.V); });
      report("icp", icp.motion, 1.0, seconds);
    }
  }
  return 0;
}

/// The reference of a pose folder: a file whose name contains "reference", else the first.
fs::path find_reference(const std::vector<fs::path>& files) {
  for (const auto& f : files)
    if (f.filename().string().find("reference") != std::string::npos) return f;
  return files.front();
}

/// Residual statistics of a motion over all vertices: RMS, median, and the area fraction
/// brought within 1% of the diagonal (the part the motion aligns; ground truth is unknown on
/// real poses, so this and the picture are what tells a torso fit from a compromise).
struct Residuals {
  double rms = 0.0, median = 0.0, aligned_area = 0.0;
};
Residuals residuals(const RigidMotion& motion, const Eigen::MatrixX3d& source, const TriMesh& target,
                    const Eigen::VectorXd& area, double diagonal) {
  const Eigen::VectorXd r = (apply_rigid_motion(motion, source) - target.V).rowwise().norm();
  std::vector<double> sorted(r.data(), r.data() + r.size());
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.end());
  double aligned = 0.0;
  for (Eigen::Index v = 0; v < r.size(); ++v)
    if (r(v) <= 0.01 * diagonal) aligned += area(v);
  return {std::sqrt(r.squaredNorm() / static_cast<double>(r.size())), sorted[sorted.size() / 2], aligned / area.sum()};
}

int run_sequence(const fs::path& folder, const std::string& reference_name, double trimmed_fraction) {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(folder))
    if (entry.path().extension() == ".obj") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  if (files.empty()) return fmt::print(stderr, "no .obj in {}\n", folder.string()), 1;
  const fs::path reference_path = reference_name.empty() ? find_reference(files) : folder / reference_name;
  const TriMesh reference = io::read_mesh(reference_path);
  const double diagonal = geometry::bounding_box(reference.V).diagonal();
  fmt::print("reference {} ({} vertices), diagonal {:.4g}; distances in % of the diagonal; aligned = area "
             "fraction within 1%; ICP(M) = ICP after a random rigid motion of the pose\n",
             reference_path.filename().string(), reference.n_vertices(), diagonal);
  fmt::print("{:<16} {:<10} {:>8} {:>8} {:>8} {:>8} {:>8} {:>7} {:>8}\n", "pose", "method", "ROIfrac", "RMSroi",
             "RMSall", "median", "aligned", "ms", "dR(deg)");
  std::mt19937_64 rng(7);
  const auto pct = [&](double x) { return 100.0 * x / diagonal; };
  for (const auto& path : files) {
    if (path == reference_path) continue;
    const TriMesh pose = io::read_mesh(path);
    const Eigen::VectorXd area = compute_gaussian_curvature(pose).area;
    const std::string name = path.stem().string();
    RigidMotion thesis_motion;
    for (const Method& method : methods(trimmed_fraction)) {
      PoseRegistrationResult result;
      const double seconds = median_seconds(3, [&] { result = register_poses(pose, reference, method.options); });
      if (std::string(method.name) == "thesis") thesis_motion = result.motion;
      const Residuals r = residuals(result.motion, pose.V, reference, area, diagonal);
      // dR: angle between this method's rotation and the thesis'.
      fmt::print("{:<16} {:<10} {:>8.3f} {:>8.3f} {:>8.3f} {:>8.3f} {:>8.3f} {:>7.1f} {:>8.2f}{}\n", name, method.name,
                 result.stats.roi_area_fraction, pct(result.stats.rms_roi), pct(r.rms), pct(r.median), r.aligned_area,
                 1e3 * seconds, test::rotation_error_degrees(result.motion.rotation, thesis_motion.rotation),
                 result.valid ? "" : "  invalid: " + result.invalid_reason);
    }
    // ICP from the identity: once as given (the poses come roughly aligned), once after a
    // random rigid motion of the pose (what the thesis' tests did).
    IcpResult icp;
    const double t_icp = median_seconds(1, [&] { icp = icp_point_to_point(pose.V, reference.V); });
    const Residuals r = residuals(icp.motion, pose.V, reference, area, diagonal);
    fmt::print("{:<16} {:<10} {:>8} {:>8} {:>8.3f} {:>8.3f} {:>8.3f} {:>7.0f} {:>8.2f}\n", name, "icp", "-", "-",
               pct(r.rms), pct(r.median), r.aligned_area, 1e3 * t_icp,
               test::rotation_error_degrees(icp.motion.rotation, thesis_motion.rotation));
    const RigidMotion M{test::random_rotation(rng), test::random_translation(rng, 0.5 * diagonal)};
    const Eigen::MatrixX3d moved = apply_rigid_motion(M, pose.V);
    IcpResult icp_moved;
    const double t_moved = median_seconds(1, [&] { icp_moved = icp_point_to_point(moved, reference.V); });
    const Residuals rm = residuals(icp_moved.motion, moved, reference, area, diagonal);
    fmt::print("{:<16} {:<10} {:>8} {:>8} {:>8.3f} {:>8.3f} {:>8.3f} {:>7.0f} {:>8}\n", name, "icp(M)", "-", "-",
               pct(rm.rms), pct(rm.median), rm.aligned_area, 1e3 * t_moved, "-");
  }
  return 0;
}

/// The candidate ROIs of one pair: area, size and the residual of a rigid fit on each.
int run_candidates(const fs::path& a, const fs::path& b) {
  const TriMesh source = io::read_mesh(a), target = io::read_mesh(b);
  const auto rois = find_roi_candidates(source, target);
  const double diagonal = geometry::bounding_box(target.V).diagonal();
  int n_expanding = 0;
  std::vector<double> sorted(rois.deviation.data(), rois.deviation.data() + rois.deviation.size());
  std::sort(sorted.begin(), sorted.end());
  fmt::print("sigma {:.4g} epsilon {:.4g} seeds {} of {}; deviation quantiles 10% {:.3g} 50% {:.3g} 80% {:.3g} 95% {:.3g}\n",
             rois.sigma, rois.epsilon, rois.n_seeds, source.n_vertices(), sorted[sorted.size() / 10],
             sorted[sorted.size() / 2], sorted[sorted.size() * 8 / 10], sorted[sorted.size() * 95 / 100]);
  (void)n_expanding;
  fmt::print("{} candidates\n", rois.candidates.size());
  for (size_t c = 0; c < std::min<size_t>(10, rois.candidates.size()); ++c) {
    const auto& candidate = rois.candidates[c];
    const auto fit = fit_rigid_motion(source.V, target.V, candidate.vertices);
    const double rms_all = fit.valid ? rms_distance(apply_rigid_motion(fit.motion, source.V), target.V) : 0.0;
    const auto box = geometry::bounding_box(source.V);
    Vec3 centre = Vec3::Zero();
    for (int v : candidate.vertices) centre += source.vertex(v);
    centre = (centre / static_cast<double>(candidate.vertices.size()) - box.min).cwiseQuotient(box.extent());
    fmt::print("  #{}: {} vertices, area fraction {:.3f}, fit RMS on it {:.3f}% of diag, on all {:.3f}%, centre "
               "in box ({:.2f} {:.2f} {:.2f})\n",
               c, candidate.vertices.size(), candidate.area / rois.total_area, 100 * fit.rms / diagonal,
               100 * rms_all / diagonal, centre.x(), centre.y(), centre.z());
  }
  return 0;
}

/// Speed on poses made larger by 1-to-4 subdivision (the same connectivity for every pose).
int run_speed(const fs::path& a, const fs::path& b, int levels, int profile_runs, int profile_threads) {
  TriMesh source = io::read_mesh(a), target = io::read_mesh(b);
  for (int i = 0; i < levels; ++i) {
    source = geometry::subdivide_midpoint(source);
    target = geometry::subdivide_midpoint(target);
  }
  fmt::print("{} vs {}, {} subdivision(s): {} vertices, {} faces\n", a.filename().string(), b.filename().string(),
             levels, source.n_vertices(), source.n_faces());
  if (profile_runs >= 0) {  // for a profiler or a counter: the thesis pipeline only
    ThreadLimit limit(profile_threads);
    for (int run = 0; run < profile_runs; ++run) (void)register_poses(source, target);
    return 0;
  }
  for (const Method& method : methods()) {
    const char* name = method.name;
    PoseRegistrationResult result;
    constexpr int kRuns = 15;
    const std::clock_t cpu_start = std::clock();
    const std::vector<double> times = run_times(kRuns, [&] { result = register_poses(source, target, method.options); });
    const double cpu_ms = 1e3 * static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC / kRuns;
    std::string stages;
    for (const auto& [stage, s] : result.stats.times) stages += fmt::format(" {} {:.1f} ms", stage, 1e3 * s);
    fmt::print("  {:<10} wall-clock over {} runs: min {:.1f} ms, median {:.1f} ms; CPU time (all threads, TBB "
               "waiting included) {:.1f} ms per run\n",
               name, kRuns, 1e3 * times.front(), 1e3 * times[times.size() / 2], cpu_ms);
    fmt::print("  {:<10} last run:{}; ROI {} vertices, area fraction {:.3f}\n", name, stages,
               result.stats.n_roi_vertices, result.stats.roi_area_fraction);
  }
  IcpResult icp;
  IcpOptions icp_options;
  icp_options.max_iterations = 30;  // each iteration is a full nearest-neighbour pass
  const double seconds = median_seconds(1, [&] { icp = icp_point_to_point(source.V, target.V, icp_options); });
  fmt::print("  {:<10} {:.1f} ms, {} iterations (capped at 30)\n", "icp", 1e3 * seconds, icp.iterations);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  set_log_level(spdlog::level::warn);
  const std::vector<std::string> args(argv + 1, argv + argc);
  try {
    if (!args.empty() && args[0] == "synthetic")
      return run_synthetic(args.size() > 1 ? std::stod(args[1]) : PoseRegistrationOptions{}.trimmed_area_fraction);
    if (args.size() >= 2 && args[0] == "sequence")
      return run_sequence(args[1], args.size() > 2 && args[2] != "-" ? args[2] : "",
                          args.size() > 3 ? std::stod(args[3]) : PoseRegistrationOptions{}.trimmed_area_fraction);
    if (args.size() >= 3 && args[0] == "candidates") return run_candidates(args[1], args[2]);
    if (args.size() >= 3 && args[0] == "speed")
      return run_speed(args[1], args[2], args.size() > 3 ? std::stoi(args[3]) : 2,
                       args.size() > 5 && args[4] == "profile" ? std::stoi(args[5]) : -1,
                       args.size() > 6 ? std::stoi(args[6]) : 2);
  } catch (const std::exception& e) {
    fmt::print(stderr, "bench_registration: {}\n", e.what());
    return 1;
  }
  fmt::print(stderr, "usage: polyskel_bench_registration synthetic [FRACTION] | sequence DIR [REF|-] [FRACTION] | candidates A B | speed A B [LEVELS] [profile RUNS [THREADS]]\n");
  return 1;
}
