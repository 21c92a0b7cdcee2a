// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/registration/rigid_fit.h"

#include <gtest/gtest.h>

#include <numeric>
#include <random>

#include "polyskel/core/error.h"
#include "registration/articulated_pose.h"
#include "support/shapes.h"

namespace polyskel::registration {
namespace {

TEST(RigidFit, recovers_a_motion_from_three_points) {
  Eigen::MatrixX3d P(3, 3);
  P << 0, 0, 0, 1, 0, 0, 0, 1, 0;
  const RigidMotion truth{Eigen::AngleAxisd(0.7, Vec3(1, 1, 0).normalized()).toRotationMatrix(), Vec3(1, 2, 3)};
  const auto fit = fit_rigid_motion(P, apply_rigid_motion(truth, P));
  ASSERT_TRUE(fit.valid);
  EXPECT_LT((fit.motion.matrix() - truth.matrix()).norm(), 1e-12);
  EXPECT_LT(fit.rms, 1e-12);
}

TEST(RigidFit, never_returns_a_reflection) {
  // A mirrored copy: the best orthogonal map is the mirror, the guard (Eq. A.10) must give
  // a proper rotation instead.
  std::mt19937_64 rng(7);
  const TriMesh mesh = test::bumpy_tube(40, 12);
  Eigen::MatrixX3d mirrored = mesh.V;
  mirrored.col(0) *= -1.0;
  const auto fit = fit_rigid_motion(mesh.V, mirrored);
  ASSERT_TRUE(fit.valid);
  EXPECT_NEAR(fit.motion.rotation.determinant(), 1.0, 1e-12);
  EXPECT_LT((fit.motion.rotation.transpose() * fit.motion.rotation - Eigen::Matrix3d::Identity()).norm(), 1e-12);
}

TEST(RigidFit, planar_points_are_enough) {
  Eigen::MatrixX3d P(4, 3);
  P << 0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0;
  const RigidMotion truth{Eigen::AngleAxisd(2.5, Vec3(0, 1, 1).normalized()).toRotationMatrix(), Vec3(-1, 0, 4)};
  const auto fit = fit_rigid_motion(P, apply_rigid_motion(truth, P));
  ASSERT_TRUE(fit.valid);
  EXPECT_LT((fit.motion.matrix() - truth.matrix()).norm(), 1e-12);
}

TEST(RigidFit, degenerate_inputs_are_reported_not_nan) {
  Eigen::MatrixX3d line(5, 3);
  for (int i = 0; i < 5; ++i) line.row(i) = Vec3(i, 2.0 * i, -i).transpose();
  Eigen::MatrixX3d same = Eigen::MatrixX3d::Ones(4, 3);
  Eigen::MatrixX3d two(2, 3);
  two << 0, 0, 0, 1, 1, 1;
  Eigen::MatrixX3d with_nan = Eigen::MatrixX3d::Random(5, 3);
  with_nan(2, 1) = std::nan("");
  for (const Eigen::MatrixX3d* P : {&line, &same, &two, &with_nan}) {
    const auto fit = fit_rigid_motion(*P, *P);
    EXPECT_FALSE(fit.valid);
    EXPECT_FALSE(fit.invalid_reason.empty());
    EXPECT_TRUE(fit.motion.matrix().allFinite());
    EXPECT_EQ(fit.motion.matrix(), Eigen::Matrix4d::Identity());
  }
}

TEST(RigidFit, unit_weights_give_the_unweighted_fit_bit_for_bit) {
  std::mt19937_64 rng(11);
  const TriMesh mesh = test::bumpy_tube(30, 10);
  const RigidMotion truth{test::random_rotation(rng), test::random_translation(rng, 4.0)};
  Eigen::MatrixX3d target = apply_rigid_motion(truth, mesh.V);
  target.row(5) += Vec3(0.3, -0.1, 0.2).transpose();  // not exact, so the RMS is non-zero
  std::vector<int> indices(static_cast<size_t>(mesh.n_vertices()));
  std::iota(indices.begin(), indices.end(), 0);
  const std::vector<double> ones(indices.size(), 1.0);
  const auto plain = fit_rigid_motion(mesh.V, target, indices);
  const auto weighted = fit_rigid_motion_weighted(mesh.V, target, indices, ones);
  ASSERT_TRUE(plain.valid && weighted.valid);
  EXPECT_EQ(plain.motion.matrix(), weighted.motion.matrix());
  EXPECT_EQ(plain.rms, weighted.rms);
}

TEST(RigidFit, zero_weights_ignore_outliers) {
  std::mt19937_64 rng(12);
  const TriMesh mesh = test::bumpy_tube(30, 10);
  const RigidMotion truth{test::random_rotation(rng), test::random_translation(rng, 4.0)};
  Eigen::MatrixX3d target = apply_rigid_motion(truth, mesh.V);
  std::vector<int> indices(static_cast<size_t>(mesh.n_vertices()));
  std::iota(indices.begin(), indices.end(), 0);
  std::vector<double> weights(indices.size(), 2.0);
  for (int v = 0; v < mesh.n_vertices(); v += 7) {
    target.row(v) += Vec3(1.0, 2.0, -1.0).transpose();
    weights[static_cast<size_t>(v)] = 0.0;
  }
  const auto fit = fit_rigid_motion_weighted(mesh.V, target, indices, weights);
  ASSERT_TRUE(fit.valid);
  EXPECT_LT((fit.motion.matrix() - truth.matrix()).norm(), 1e-12);
  EXPECT_LT(fit.rms, 1e-12);
  std::fill(weights.begin(), weights.end(), 0.0);
  EXPECT_FALSE(fit_rigid_motion_weighted(mesh.V, target, indices, weights).valid);
  weights[0] = -1.0;
  EXPECT_THROW((void)fit_rigid_motion_weighted(mesh.V, target, indices, weights), InvalidInputError);
  EXPECT_THROW((void)fit_rigid_motion_weighted(mesh.V, target, indices, std::vector<double>(3, 1.0)),
               InvalidInputError);
}

TEST(RigidFit, size_mismatch_throws) {
  EXPECT_THROW((void)fit_rigid_motion(Eigen::MatrixX3d::Zero(4, 3), Eigen::MatrixX3d::Zero(5, 3)), InvalidInputError);
}

TEST(RigidMotion, compose_and_inverse) {
  std::mt19937_64 rng(3);
  const RigidMotion a{test::random_rotation(rng), test::random_translation(rng, 5.0)};
  const RigidMotion identity = a.compose(a.inverse());
  EXPECT_LT((identity.matrix() - Eigen::Matrix4d::Identity()).norm(), 1e-12);
  EXPECT_NEAR(RigidMotion{}.angle(), 0.0, 0.0);
}

}  // namespace
}  // namespace polyskel::registration
