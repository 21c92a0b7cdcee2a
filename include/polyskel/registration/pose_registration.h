// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// Pose registration: the rigid motion that aligns two poses of one shape (same connectivity)
/// through the part that did not change shape. The pipeline header of the module.
///
/// Stages: Gaussian curvature of both poses -> candidate ROIs (region_of_interest.h) -> choice
/// of one ROI -> least-squares rigid fit on it (rigid_fit.h).
///
/// References:
/// - M. Livesu, PhD thesis, Appendix A ("Registration of different poses of animated shapes").
/// - M. Livesu, R. Scateni. "Pose Registration of Animated Shapes". WSCG 2013 ([LS13b]).
/// - Beyond the thesis (RoiChoice::Consensus): fit validation by consensus, in the spirit of
///   M. A. Fischler, R. C. Bolles, "Random Sample Consensus", CACM 24(6), 1981, with the
///   candidates given by the curvature ROIs instead of random samples.

#include <span>
#include <string>
#include <vector>

#include "polyskel/core/timer.h"
#include "polyskel/core/types.h"
#include "polyskel/registration/region_of_interest.h"
#include "polyskel/registration/rigid_fit.h"

namespace polyskel::registration {

/// How the ROI that drives the fit is chosen among the candidates.
enum class RoiChoice {
  /// Thesis (A.3): the candidate of largest area, fitted once.
  LargestArea,
  /// Beyond the thesis: each of the `n_candidates` largest candidates is fitted, then grown to
  /// its consensus set (all vertices the fit moves close to their target, refitted until the set
  /// is stable); the candidate whose consensus set has the largest area wins, and the final fit
  /// uses that set, tightened (see inlier_factor). Guards against a large ROI that spans a
  /// moving limb or lies on one.
  Consensus,
};

/// How the rigid motion is fitted on the ROI chosen by RoiChoice::LargestArea.
enum class RoiFit {
  /// Thesis (A.4, Eq. A.5-A.10): one least-squares fit on every vertex of the ROI.
  LeastSquares,
  /// Beyond the thesis: least trimmed squares restricted to the ROI. Starting from the thesis'
  /// fit, each round keeps the ROI vertices of smallest residual up to
  /// `trimmed_area_fraction` of the ROI's area and refits on them, area-weighted (the
  /// "concentration steps" of P. J. Rousseeuw, K. Van Driessen, "Computing LTS Regression for
  /// Large Data Sets", Data Mining and Knowledge Discovery 12, 2006), until the kept set is
  /// stable. A ROI that spans a moving limb is thus fitted on its best-agreeing part; no
  /// vertex outside the ROI is ever used.
  Trimmed,
};

struct PoseRegistrationOptions {
  RoiOptions roi;                          ///< Eq. A.1-A.3
  RigidFitOptions fit;                     ///< Eq. A.5-A.10
  /// See RoiChoice. Default: the thesis' LargestArea. Consensus is better on piecewise-flat
  /// shapes (flat faces keep zero curvature when bent, so the largest ROI spans moving parts)
  /// but on the Sumner horse/cat poses, whose bodies flex, it drifts to small stiff parts:
  /// measurements in docs/registration.md.
  RoiChoice roi_choice = RoiChoice::LargestArea;
  /// See RoiFit. Default: the thesis' LeastSquares (Trimmed is compared with it in
  /// docs/registration.md). Only with RoiChoice::LargestArea.
  RoiFit roi_fit = RoiFit::LeastSquares;
  /// Trimmed: fraction of the ROI's area the final fit keeps (the LTS coverage h / n, with
  /// areas instead of counts). 0.5 tolerates a moving part of up to half the ROI. Default 0.5.
  double trimmed_area_fraction = 0.5;
  /// Trimmed: maximum concentration rounds. Default 50.
  int max_trimming_rounds = 50;
  /// Consensus: number of largest candidate ROIs that are fitted and grown. Default 5.
  int n_candidates = 5;
  /// Consensus: only candidates with at least this fraction of the largest candidate's area
  /// are tried. Default 0.25.
  double min_candidate_area_ratio = 0.25;
  /// Consensus: a vertex is an inlier of a fit when its residual |T(v) - v'| is at most this
  /// fraction of the target's bounding-box diagonal. One tolerance for every candidate, so
  /// their consensus areas compare fairly. Default 0.005 (0.5% of the diagonal).
  double inlier_distance_rel = 0.005;
  /// Consensus, last step: the winning set is tightened to the vertices whose residual is at
  /// most inlier_factor x the RMS of the current fit (refitted until stable), so the blend
  /// zones of the joints do not tilt the fit. 0 disables the step. Default 3.
  double inlier_factor = 3.0;
  /// Consensus: maximum refit rounds per candidate. Default 20.
  int max_consensus_rounds = 20;

  void validate() const;  ///< @throws InvalidInputError naming the field
};

struct PoseRegistrationStats {
  int n_vertices = 0;
  int n_roi_vertices = 0;          ///< vertices of `roi` (the final fit)
  double roi_area_fraction = 0.0;  ///< area of `roi` / surface area (source mixed areas)
  int n_curvature_roi_vertices = 0;          ///< vertices of the chosen curvature ROI
  double curvature_roi_area_fraction = 0.0;  ///< its area / surface area
  int chosen_candidate = -1;       ///< index into the candidates (largest area = 0)
  int n_candidates = 0;            ///< candidate ROIs found
  int n_seeds = 0;                 ///< #V_kappa (Eq. A.1)
  double sigma = 0.0;              ///< Eq. A.3
  double epsilon = 0.0;            ///< Eq. A.1
  double rms_roi = 0.0;            ///< RMS |T(v) - v'| over `roi`, length units
  double rms_all = 0.0;            ///< RMS |T(v) - v'| over all vertices
  double diagonal = 0.0;           ///< bounding-box diagonal of the target
  int trimming_rounds = 0;         ///< RoiFit::Trimmed: refits done
  StageTimes times;                ///< "curvature+roi", then "fit" or "choice+fit", seconds
};

struct PoseRegistrationResult {
  RigidMotion motion;              ///< maps the source onto the target; identity if !valid
  bool valid = false;
  std::string invalid_reason;      ///< e.g. a degenerate ROI; "" when valid
  std::vector<int> roi;            ///< vertices the final fit used, ascending
  std::vector<int> curvature_roi;  ///< the chosen curvature ROI (before consensus growth)
  PoseRegistrationStats stats;
};

/// Throws InvalidInputError naming the first difference ("vertex count 8431 vs 8430",
/// "face 17 is (1 2 3) in source, (1 2 4) in target") when the two meshes do not share
/// connectivity. Names the meshes `source_name` and `target_name` in the message.
void check_same_connectivity(const TriMesh& source, const TriMesh& target,
                             const std::string& source_name = "source",
                             const std::string& target_name = "target");

/// Rigid motion mapping `source` onto `target` (Appendix A). A degenerate ROI is reported in
/// the result (valid == false), never as a NaN matrix.
/// @pre same connectivity, at least one face. @throws InvalidInputError otherwise.
PoseRegistrationResult register_poses(const TriMesh& source, const TriMesh& target,
                                      const PoseRegistrationOptions& options = {});

/// Aligns every pose onto `reference` (pose = source, reference = target), in parallel;
/// result i belongs to poses[i]. Same results as calling register_poses one by one.
/// @throws InvalidInputError naming the first pose whose connectivity differs.
std::vector<PoseRegistrationResult> register_sequence(const TriMesh& reference,
                                                      std::span<const TriMesh> poses,
                                                      const PoseRegistrationOptions& options = {});

}  // namespace polyskel::registration
