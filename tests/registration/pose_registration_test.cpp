// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/registration/pose_registration.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <numbers>
#include <random>

#include "polyskel/core/error.h"
#include "polyskel/core/log.h"
#include "polyskel/core/parallel.h"
#include "polyskel/geometry/mesh_measures.h"
#include "registration/articulated_pose.h"
#include "support/shapes.h"

namespace polyskel::registration {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;
constexpr double kExactRel = 1e-9;            // issue 6: rigid copies recovered to 1e-9 x diagonal
constexpr double kMaxRotationErrorDeg = 0.5;  // issue 6: articulated pairs
constexpr double kMaxUnbentRmsRel = 0.002;    // issue 6: 0.2% of the diagonal on the unbent part

double diagonal(const TriMesh& mesh) { return geometry::bounding_box(mesh.V).diagonal(); }

/// Largest vertex error of `motion` against the true motion, over all vertices.
double max_vertex_error(const TriMesh& mesh, const RigidMotion& motion, const RigidMotion& truth) {
  return (apply_rigid_motion(motion, mesh.V) - apply_rigid_motion(truth, mesh.V)).rowwise().norm().maxCoeff();
}

PoseRegistrationOptions thesis_options() {
  PoseRegistrationOptions options;
  options.roi_choice = RoiChoice::LargestArea;
  return options;
}

PoseRegistrationOptions trimmed_options() {
  PoseRegistrationOptions options;
  options.roi_fit = RoiFit::Trimmed;
  return options;
}

PoseRegistrationOptions consensus_options() {
  PoseRegistrationOptions options;
  options.roi_choice = RoiChoice::Consensus;
  return options;
}

PoseRegistrationResult register_with_threads(const TriMesh& source, const TriMesh& target,
                                             const PoseRegistrationOptions& options, int threads) {
  ThreadLimit limit(threads);
  return register_poses(source, target, options);
}

class PoseRegistrationTest : public ::testing::Test {
 protected:
  void SetUp() override { set_log_level(spdlog::level::warn); }
};

TEST_F(PoseRegistrationTest, random_rigid_motions_are_recovered_exactly) {
  const TriMesh pose = test::bumpy_tube(60, 16);
  std::mt19937_64 rng(2024);
  for (int trial = 0; trial < 100; ++trial) {
    const RigidMotion truth{test::random_rotation(rng), test::random_translation(rng, 10.0)};
    const TriMesh target = test::transformed(pose, truth.rotation, truth.translation);
    for (const auto& options : {consensus_options(), thesis_options(), trimmed_options()}) {
      const auto result = register_poses(pose, target, options);
      ASSERT_TRUE(result.valid) << result.invalid_reason;
      EXPECT_LT(max_vertex_error(pose, result.motion, truth), kExactRel * diagonal(pose)) << "trial " << trial;
      // A pure rigid motion keeps every curvature: the ROI is the whole shape (the trimmed
      // fit then uses half of it).
      EXPECT_GT(result.stats.curvature_roi_area_fraction, 0.999);
    }
  }
}

struct ArticulatedCase {
  const char* name;
  TriMesh mesh;
  std::vector<test::Joint> joints;
};

/// Bumpy tube with one or both ends bent; the middle (the body) stays in place.
ArticulatedCase tube_case(bool both_ends) {
  ArticulatedCase c{both_ends ? "tube_two_limbs" : "tube_one_limb", test::bumpy_tube(120, 24), {}};
  c.joints.push_back({Vec3(0.5, 0, 0), Vec3::UnitX(), Vec3::UnitZ(), 50.0 * kDegree, 0.1});
  if (both_ends)
    c.joints.push_back({Vec3(-0.5, 0, 0), -Vec3::UnitX(), Vec3(0, 1, 1).normalized(), -35.0 * kDegree, 0.1});
  return c;
}

/// A flat-faced plus-shaped voxel body (6 x 6 x 2) with four 3-voxel arms, two of them bent.
/// Flat faces keep zero Gaussian curvature when bent, so curvature alone cannot separate the
/// moving arms from the body: the case the consensus choice exists for.
ArticulatedCase voxel_star_case() {
  const auto voxels = test::plus_star_voxels();
  ArticulatedCase c{"voxel_star", test::voxel_surface(voxels, 3), {}};
  c.joints.push_back({Vec3(6.6, 3, 1), Vec3::UnitX(), Vec3::UnitY(), 40.0 * kDegree, 0.5});
  c.joints.push_back({Vec3(3, 6.6, 1), Vec3::UnitY(), Vec3::UnitZ(), -45.0 * kDegree, 0.5});
  return c;
}

void expect_articulated_recovery(const ArticulatedCase& c, const PoseRegistrationOptions& options, int n_trials) {
  const TriMesh bent = test::bend(c.mesh, c.joints);
  const auto unbent = test::unbent_vertices(c.mesh, c.joints);
  ASSERT_GT(unbent.size(), c.mesh.V.rows() / 3);
  std::mt19937_64 rng(99);
  for (int trial = 0; trial < n_trials; ++trial) {
    const RigidMotion truth{test::random_rotation(rng), test::random_translation(rng, 5.0)};
    const TriMesh target = test::transformed(bent, truth.rotation, truth.translation);
    const auto result = register_poses(c.mesh, target, options);
    ASSERT_TRUE(result.valid) << c.name << ": " << result.invalid_reason;
    EXPECT_LT(test::rotation_error_degrees(result.motion.rotation, truth.rotation), kMaxRotationErrorDeg)
        << c.name << " trial " << trial;
    const Eigen::MatrixX3d moved = apply_rigid_motion(result.motion, c.mesh.V);
    EXPECT_LT(rms_distance(moved, target.V, unbent), kMaxUnbentRmsRel * diagonal(target)) << c.name << " trial " << trial;
  }
}

TEST_F(PoseRegistrationTest, articulated_tubes_align_on_the_body) {
  for (bool both : {false, true}) {
    expect_articulated_recovery(tube_case(both), thesis_options(), 3);
    expect_articulated_recovery(tube_case(both), consensus_options(), 3);
    expect_articulated_recovery(tube_case(both), trimmed_options(), 3);
  }
}

TEST_F(PoseRegistrationTest, articulated_flat_shape_needs_consensus_or_trimming) {
  // The thesis' largest ROI spans the flat arms here (bench: 4.5 degrees off); consensus works,
  // and so does the trimmed fit on that same ROI (the bent arms are under half of its area).
  expect_articulated_recovery(voxel_star_case(), consensus_options(), 3);
  expect_articulated_recovery(voxel_star_case(), trimmed_options(), 3);
}

TEST_F(PoseRegistrationTest, trimmed_fit_stays_in_the_roi_and_is_deterministic) {
  const ArticulatedCase c = voxel_star_case();
  const TriMesh target = test::bend(c.mesh, c.joints);
  const PoseRegistrationResult one = register_with_threads(c.mesh, target, trimmed_options(), 1);
  const PoseRegistrationResult two = register_with_threads(c.mesh, target, trimmed_options(), 2);
  EXPECT_EQ(one.motion.matrix(), two.motion.matrix());
  EXPECT_EQ(one.roi, two.roi);
  // The kept set is a subset of the curvature ROI, about half of its area.
  EXPECT_TRUE(std::includes(one.curvature_roi.begin(), one.curvature_roi.end(), one.roi.begin(), one.roi.end()));
  EXPECT_NEAR(one.stats.roi_area_fraction, 0.5 * one.stats.curvature_roi_area_fraction,
              0.02 * one.stats.curvature_roi_area_fraction);
  EXPECT_GT(one.stats.trimming_rounds, 0);
}

TEST_F(PoseRegistrationTest, degenerate_roi_is_reported) {
  // All vertices on one line (zero-area faces): every ROI is collinear.
  TriMesh line;
  line.V.resize(6, 3);
  for (int i = 0; i < 6; ++i) line.V.row(i) = Vec3(i, 0.5 * i, 0).transpose();
  line.F.resize(4, 3);
  line.F << 0, 1, 2, 1, 3, 2, 2, 3, 4, 3, 5, 4;
  for (const auto& options : {consensus_options(), thesis_options()}) {
    const auto result = register_poses(line, line, options);
    EXPECT_FALSE(result.valid);
    EXPECT_NE(result.invalid_reason.find("degenerate ROI"), std::string::npos) << result.invalid_reason;
    EXPECT_TRUE(result.motion.matrix().allFinite());
    EXPECT_TRUE(std::isfinite(result.stats.rms_all));
  }
  // No seed at all: curvature differs everywhere and the tolerance is zero.
  const TriMesh pose = test::bumpy_tube(30, 10);
  TriMesh noisy = pose;
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0.0, 1e-3);
  for (int v = 0; v < noisy.n_vertices(); ++v)
    for (int c = 0; c < 3; ++c) noisy.V(v, c) += noise(rng);
  PoseRegistrationOptions strict = thesis_options();
  strict.roi.seed_tolerance = 0.0;
  strict.roi.sigma_floor_rel = 0.0;
  const auto result = register_poses(pose, noisy, strict);
  EXPECT_FALSE(result.valid);
  EXPECT_EQ(result.motion.matrix(), Eigen::Matrix4d::Identity());
}

TEST_F(PoseRegistrationTest, mismatched_connectivity_names_the_first_difference) {
  const TriMesh pose = test::bumpy_tube(20, 8);
  TriMesh other = pose;
  std::swap(other.F(17, 1), other.F(17, 2));
  try {
    (void)register_poses(pose, other);
    FAIL() << "expected InvalidInputError";
  } catch (const InvalidInputError& e) {
    EXPECT_NE(std::string(e.what()).find("face 17"), std::string::npos) << e.what();
  }
  TriMesh fewer = pose;
  fewer.V.conservativeResize(pose.V.rows() - 1, 3);
  EXPECT_THROW((void)register_poses(pose, fewer), InvalidInputError);
}

TEST_F(PoseRegistrationTest, same_result_with_one_and_two_threads) {
  const ArticulatedCase c = tube_case(true);
  const TriMesh target = test::bend(c.mesh, c.joints);
  const PoseRegistrationResult one = register_with_threads(c.mesh, target, consensus_options(), 1);
  const PoseRegistrationResult two = register_with_threads(c.mesh, target, consensus_options(), 2);
  EXPECT_EQ(one.motion.matrix(), two.motion.matrix());
  EXPECT_EQ(one.roi, two.roi);
}

TEST_F(PoseRegistrationTest, sequence_equals_pairwise_registration) {
  const ArticulatedCase c = tube_case(true);
  std::mt19937_64 rng(11);
  std::vector<TriMesh> poses;
  for (int i = 0; i < 3; ++i) {
    auto joints = c.joints;
    for (auto& joint : joints) joint.angle *= 0.5 * (i + 1);
    poses.push_back(test::transformed(test::bend(c.mesh, joints), test::random_rotation(rng), test::random_translation(rng, 3.0)));
  }
  const auto results = register_sequence(c.mesh, poses);
  ASSERT_EQ(results.size(), poses.size());
  for (size_t i = 0; i < poses.size(); ++i)
    EXPECT_EQ(results[i].motion.matrix(), register_poses(poses[i], c.mesh).motion.matrix());
  poses[1].F(0, 0) = poses[1].F(0, 1);
  EXPECT_THROW((void)register_sequence(c.mesh, poses), InvalidInputError);
}

TEST_F(PoseRegistrationTest, invalid_options_are_rejected) {
  PoseRegistrationOptions options;
  options.roi.low_deviation_fraction = 1.5;
  const TriMesh pose = test::icosphere(1);
  EXPECT_THROW((void)register_poses(pose, pose, options), InvalidInputError);
  options = {};
  options.n_candidates = 0;
  EXPECT_THROW((void)register_poses(pose, pose, options), InvalidInputError);
  options = trimmed_options();
  options.trimmed_area_fraction = 0.0;
  EXPECT_THROW((void)register_poses(pose, pose, options), InvalidInputError);
  options = trimmed_options();
  options.roi_choice = RoiChoice::Consensus;
  EXPECT_THROW((void)register_poses(pose, pose, options), InvalidInputError);
}

}  // namespace
}  // namespace polyskel::registration
