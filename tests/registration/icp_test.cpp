// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/registration/icp.h"

#include <gtest/gtest.h>

#include "polyskel/geometry/mesh_measures.h"
#include "registration/articulated_pose.h"
#include "support/shapes.h"

namespace polyskel::registration {
namespace {

TEST(Icp, converges_from_a_small_offset) {
  const TriMesh mesh = test::bumpy_tube(60, 16);
  const RigidMotion truth{Eigen::AngleAxisd(0.08, Vec3(1, 2, 0.5).normalized()).toRotationMatrix(), Vec3(0.02, -0.01, 0.03)};
  const auto result = icp_point_to_point(mesh.V, apply_rigid_motion(truth, mesh.V));
  EXPECT_TRUE(result.converged);
  EXPECT_LT(result.rms, 1e-6 * geometry::bounding_box(mesh.V).diagonal());
  EXPECT_LT(test::rotation_error_degrees(result.motion.rotation, truth.rotation), 1e-3);
}

}  // namespace
}  // namespace polyskel::registration
