// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/registration/pose_registration.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include <fmt/format.h>

#include "polyskel/core/error.h"
#include "polyskel/core/log.h"
#include "polyskel/geometry/mesh_measures.h"
#include "registration/detail/curvature.h"
#include "registration/detail/roi.h"

namespace polyskel::registration {

void PoseRegistrationOptions::validate() const {
  roi.validate();
  fit.validate();
  if (n_candidates < 1)
    throw InvalidInputError(fmt::format("PoseRegistrationOptions.n_candidates must be >= 1, got {}", n_candidates));
  if (!(inlier_distance_rel > 0.0 && std::isfinite(inlier_distance_rel)))
    throw InvalidInputError(
        fmt::format("PoseRegistrationOptions.inlier_distance_rel must be > 0, got {}", inlier_distance_rel));
  if (!(inlier_factor >= 0.0 && std::isfinite(inlier_factor)))
    throw InvalidInputError(fmt::format("PoseRegistrationOptions.inlier_factor must be >= 0, got {}", inlier_factor));
  if (!(min_candidate_area_ratio >= 0.0 && min_candidate_area_ratio <= 1.0))
    throw InvalidInputError(fmt::format("PoseRegistrationOptions.min_candidate_area_ratio must be in [0,1], got {}",
                                        min_candidate_area_ratio));
  if (!(trimmed_area_fraction > 0.0 && trimmed_area_fraction <= 1.0))
    throw InvalidInputError(fmt::format("PoseRegistrationOptions.trimmed_area_fraction must be in (0,1], got {}",
                                        trimmed_area_fraction));
  if (max_trimming_rounds < 1)
    throw InvalidInputError(
        fmt::format("PoseRegistrationOptions.max_trimming_rounds must be >= 1, got {}", max_trimming_rounds));
  if (roi_fit == RoiFit::Trimmed && roi_choice != RoiChoice::LargestArea)
    throw InvalidInputError("PoseRegistrationOptions.roi_fit Trimmed needs roi_choice LargestArea (consensus picks "
                            "its own inliers)");
  if (max_consensus_rounds < 1)
    throw InvalidInputError(
        fmt::format("PoseRegistrationOptions.max_consensus_rounds must be >= 1, got {}", max_consensus_rounds));
}

void check_same_connectivity(const TriMesh& source, const TriMesh& target, const std::string& source_name,
                             const std::string& target_name) {
  const auto differ = [&](const std::string& what) {
    throw InvalidInputError(fmt::format("{} and {} do not share connectivity: {}", source_name, target_name, what));
  };
  if (source.n_vertices() != target.n_vertices())
    differ(fmt::format("{} has {} vertices, {} has {}", source_name, source.n_vertices(), target_name,
                       target.n_vertices()));
  if (source.n_faces() != target.n_faces())
    differ(fmt::format("{} has {} faces, {} has {}", source_name, source.n_faces(), target_name, target.n_faces()));
  for (int f = 0; f < source.n_faces(); ++f)
    if (source.F.row(f) != target.F.row(f))
      differ(fmt::format("face {} is ({} {} {}) in {} but ({} {} {}) in {}", f, source.F(f, 0), source.F(f, 1),
                         source.F(f, 2), source_name, target.F(f, 0), target.F(f, 1), target.F(f, 2), target_name));
}

namespace {

struct Consensus {
  RigidFitResult fit;
  std::vector<int> vertices;
  double area = 0.0;
};

double area_of(const std::vector<int>& vertices, const Eigen::VectorXd& area) {
  double sum = 0.0;
  for (int v : vertices) sum += area(v);
  return sum;
}

/// Vertices whose residual under `motion` is at most `tolerance`, ascending.
std::vector<int> inliers(const RigidMotion& motion, const TriMesh& source, const TriMesh& target, double tolerance) {
  const int n = source.n_vertices();
  std::vector<char> inside(static_cast<size_t>(n), 0);
  const double squared = tolerance * tolerance;
  tbb::parallel_for(tbb::blocked_range<int>(0, n, 8192), [&](const tbb::blocked_range<int>& range) {
    for (int v = range.begin(); v < range.end(); ++v)
      inside[static_cast<size_t>(v)] =
          (motion.apply(source.vertex(v)) - target.vertex(v)).squaredNorm() <= squared ? 1 : 0;
  });
  std::vector<int> result;
  for (int v = 0; v < n; ++v)
    if (inside[static_cast<size_t>(v)]) result.push_back(v);
  return result;
}

/// Refits on the inliers of the current fit until the inlier set is stable; the tolerance
/// may depend on the current fit (tightening).
/// `accept` may veto a new set (the set then stays as it is).
template <class Tolerance, class Accept>
void refit_on_inliers(Consensus& consensus, const TriMesh& source, const TriMesh& target, Tolerance&& tolerance,
                      Accept&& accept, const PoseRegistrationOptions& options) {
  for (int round = 0; round < options.max_consensus_rounds; ++round) {
    std::vector<int> next = inliers(consensus.fit.motion, source, target, tolerance(consensus.fit));
    if (next == consensus.vertices || !accept(next)) break;
    RigidFitResult refit = fit_rigid_motion(source.V, target.V, next, options.fit);
    if (!refit.valid) break;  // keep the last valid fit
    consensus.fit = refit;
    consensus.vertices = std::move(next);
  }
}

/// Fit on the candidate, then refit on its consensus set (fixed tolerance) until it is stable.
Consensus grow_consensus(const TriMesh& source, const TriMesh& target, const std::vector<int>& start,
                         const Eigen::VectorXd& area, double tolerance, const PoseRegistrationOptions& options) {
  Consensus consensus;
  consensus.fit = fit_rigid_motion(source.V, target.V, start, options.fit);
  consensus.vertices = start;
  if (!consensus.fit.valid) return consensus;
  refit_on_inliers(
      consensus, source, target, [&](const RigidFitResult&) { return tolerance; },
      [](const std::vector<int>&) { return true; }, options);
  consensus.area = area_of(consensus.vertices, area);
  return consensus;
}

/// Tightening of the winner: the fixed tolerance admits the first part of the joints' blend
/// zones, which tilts the fit slightly; shrinking the tolerance to inlier_factor x the fit's
/// RMS drops them (an exactly rigid part converges to its exact motion). A round that would
/// drop more than kMaxTighteningLoss of the set's area is refused: on a part that deforms
/// smoothly (real poses) repeated tightening would otherwise shrink it to its stiffest corner.
void tighten(Consensus& consensus, const TriMesh& source, const TriMesh& target, double tolerance,
             double diagonal, const Eigen::VectorXd& area, const PoseRegistrationOptions& options) {
  constexpr double kMaxTighteningLoss = 0.1;
  const double floor = 1e-9 * diagonal;  // round-off level: an exact part keeps all its vertices
  const double start_area = consensus.area;
  refit_on_inliers(
      consensus, source, target,
      [&](const RigidFitResult& fit) { return std::min(tolerance, std::max(options.inlier_factor * fit.rms, floor)); },
      [&](const std::vector<int>& next) { return area_of(next, area) >= (1.0 - kMaxTighteningLoss) * start_area; },
      options);
}

/// RoiFit::Trimmed: concentration steps of least trimmed squares on `roi`, from `fit`.
/// Each round keeps the ROI vertices of smallest residual (ties: lower index) until they cover
/// trimmed_area_fraction of the ROI's area and refits on them, area-weighted; it stops when the
/// kept set repeats. `kept` receives the set of the returned fit, ascending.
RigidFitResult trimmed_fit(RigidFitResult fit, const TriMesh& source, const TriMesh& target, const std::vector<int>& roi,
                           const Eigen::VectorXd& area, const PoseRegistrationOptions& options, std::vector<int>& kept,
                           int& rounds) {
  kept = roi;
  rounds = 0;
  const double wanted_area = options.trimmed_area_fraction * area_of(roi, area);
  std::vector<double> residual(roi.size());
  std::vector<int> order(roi.size());
  for (int round = 0; round < options.max_trimming_rounds; ++round) {
    tbb::parallel_for(size_t{0}, roi.size(), [&](size_t k) {
      residual[k] = (fit.motion.apply(source.vertex(roi[k])) - target.vertex(roi[k])).squaredNorm();
    });
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](int a, int b) {
      return residual[static_cast<size_t>(a)] < residual[static_cast<size_t>(b)] ||
             (residual[static_cast<size_t>(a)] == residual[static_cast<size_t>(b)] && a < b);
    });
    std::vector<int> next;
    double covered = 0.0;
    for (int k : order) {
      if (covered >= wanted_area && next.size() >= 3) break;
      next.push_back(roi[static_cast<size_t>(k)]);
      covered += area(roi[static_cast<size_t>(k)]);
    }
    std::sort(next.begin(), next.end());
    if (next == kept) break;
    std::vector<double> weights(next.size());
    for (size_t k = 0; k < next.size(); ++k) weights[k] = area(next[k]);
    const RigidFitResult refit = fit_rigid_motion_weighted(source.V, target.V, next, weights, options.fit);
    if (!refit.valid) break;  // keep the last valid fit
    fit = refit;
    kept = std::move(next);
    ++rounds;
  }
  return fit;
}

void fill_stats(PoseRegistrationResult& result, const TriMesh& source, const TriMesh& target,
                const RoiCandidates& rois) {
  auto& stats = result.stats;
  stats.n_roi_vertices = static_cast<int>(result.roi.size());
  stats.n_curvature_roi_vertices = static_cast<int>(result.curvature_roi.size());
  if (rois.total_area > 0.0) {
    stats.roi_area_fraction = area_of(result.roi, rois.area) / rois.total_area;
    stats.curvature_roi_area_fraction = area_of(result.curvature_roi, rois.area) / rois.total_area;
  }
  // Residuals without a moved copy of the source (fresh memory is what costs on large poses).
  const auto squared_residual = [&](int v) { return (result.motion.apply(source.vertex(v)) - target.vertex(v)).squaredNorm(); };
  double sum_all = 0.0, sum_roi = 0.0;
  for (int v = 0; v < source.n_vertices(); ++v) sum_all += squared_residual(v);
  for (int v : result.roi) sum_roi += squared_residual(v);
  stats.rms_all = source.n_vertices() > 0 ? std::sqrt(sum_all / source.n_vertices()) : 0.0;
  stats.rms_roi = result.roi.empty() ? 0.0 : std::sqrt(sum_roi / static_cast<double>(result.roi.size()));
}

}  // namespace

PoseRegistrationResult register_poses(const TriMesh& source, const TriMesh& target,
                                      const PoseRegistrationOptions& options) {
  options.validate();
  check_same_connectivity(source, target);
  if (source.n_faces() == 0) throw InvalidInputError("pose registration needs triangles: the meshes have no face");

  PoseRegistrationResult result;
  auto& stats = result.stats;
  stats.n_vertices = source.n_vertices();
  stats.diagonal = geometry::bounding_box(target.V).diagonal();

  Timer timer;
  const auto rings = detail::build_one_rings(source);
  GaussianCurvature source_curvature, target_curvature;
  tbb::parallel_invoke([&] { source_curvature = detail::gaussian_curvature(source, rings); },
                       [&] { target_curvature = detail::gaussian_curvature(target, rings); });
  const auto rois = detail::roi_candidates(rings, source_curvature, target_curvature, options.roi);
  stats.times.emplace_back("curvature+roi", timer.seconds());
  stats.n_candidates = static_cast<int>(rois.candidates.size());
  stats.n_seeds = rois.n_seeds;
  stats.sigma = rois.sigma;
  stats.epsilon = rois.epsilon;
  if (rois.candidates.empty()) {
    result.invalid_reason =
        rois.n_small_candidates > 0
            ? fmt::format("degenerate ROI: the {} region(s) of unchanged curvature have fewer than 3 vertices",
                          rois.n_small_candidates)
            : std::string("degenerate ROI: no vertex has the same Gaussian curvature in both poses");
    fill_stats(result, source, target, rois);
    return result;
  }

  timer.reset();
  if (options.roi_choice == RoiChoice::LargestArea) {
    stats.chosen_candidate = 0;
    result.curvature_roi = rois.candidates[0].vertices;
    RigidFitResult fit = fit_rigid_motion(source.V, target.V, result.curvature_roi, options.fit);
    result.roi = result.curvature_roi;
    if (fit.valid && options.roi_fit == RoiFit::Trimmed)
      fit = trimmed_fit(fit, source, target, result.curvature_roi, rois.area, options, result.roi,
                        stats.trimming_rounds);
    stats.times.emplace_back("fit", timer.seconds());
    result.valid = fit.valid;
    result.motion = fit.motion;
    if (!fit.valid) result.invalid_reason = "degenerate ROI: " + fit.invalid_reason;
  } else {
    const double tolerance = options.inlier_distance_rel * stats.diagonal;
    // Candidates much smaller than the largest are not tried: a small part is nearly always
    // rigid (a head, a hoof) and would win the consensus on poses whose body flexes.
    int n_tried = std::min<int>(options.n_candidates, static_cast<int>(rois.candidates.size()));
    while (n_tried > 1 && rois.candidates[static_cast<size_t>(n_tried - 1)].area <
                              options.min_candidate_area_ratio * rois.candidates[0].area)
      --n_tried;
    Consensus best;
    std::string first_reason;
    for (int c = 0; c < n_tried; ++c) {
      Consensus consensus = grow_consensus(source, target, rois.candidates[static_cast<size_t>(c)].vertices,
                                           rois.area, tolerance, options);
      if (!consensus.fit.valid) {
        if (first_reason.empty()) first_reason = consensus.fit.invalid_reason;
        continue;
      }
      logger().debug("registration: candidate {} ({} vertices) -> consensus {} vertices, area {:.4g}", c,
                     rois.candidates[static_cast<size_t>(c)].vertices.size(), consensus.vertices.size(),
                     consensus.area);
      if (!best.fit.valid || consensus.area > best.area) {
        best = std::move(consensus);
        stats.chosen_candidate = c;
      }
    }
    if (best.fit.valid && options.inlier_factor > 0.0)
      tighten(best, source, target, tolerance, stats.diagonal, rois.area, options);
    stats.times.emplace_back("choice+fit", timer.seconds());
    if (best.fit.valid) {
      result.valid = true;
      result.motion = best.fit.motion;
      result.roi = std::move(best.vertices);
      result.curvature_roi = rois.candidates[static_cast<size_t>(stats.chosen_candidate)].vertices;
    } else {
      result.curvature_roi = rois.candidates[0].vertices;
      result.roi = result.curvature_roi;
      result.invalid_reason = "degenerate ROI: " + first_reason;
    }
  }
  fill_stats(result, source, target, rois);
  return result;
}

std::vector<PoseRegistrationResult> register_sequence(const TriMesh& reference, std::span<const TriMesh> poses,
                                                      const PoseRegistrationOptions& options) {
  options.validate();
  for (size_t i = 0; i < poses.size(); ++i)
    check_same_connectivity(poses[i], reference, fmt::format("pose {}", i + 1), "the reference");
  std::vector<PoseRegistrationResult> results(poses.size());
  // One pose per task; each registration is deterministic, so the results are too.
  tbb::parallel_for(size_t{0}, poses.size(), [&](size_t i) { results[i] = register_poses(poses[i], reference, options); });
  return results;
}

}  // namespace polyskel::registration
