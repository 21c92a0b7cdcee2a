// SPDX-License-Identifier: GPL-3.0-or-later
// The alpha-expansion of the labelling: the hard opposite-label rule holds after every
// minimisation, the energy never rises, and a local re-cut gives the same labelling whether
// it is posed on the whole mesh (an active mask) or as a sub-problem over the region only.

#include <gtest/gtest.h>

#include <random>

#include "labeling_test_support.h"
#include "polyskel/geometry/mesh_adjacency.h"
#include "polyskel/polycut/alpha_expansion.h"
#include "polyskel/polycut/labeling_constraints.h"

using namespace polyskel;
using namespace polyskel::polycut;

namespace {

/// A subdivided cube, its closest-axis labelling and a random bias on the fidelity.
struct NoisyCube {
  TriMesh mesh = test::grid_cube(6);
  geometry::MeshAdjacency adjacency = geometry::build_adjacency(mesh);
  PolycubeEnergy problem{mesh, adjacency, GraphCutLabelingOptions{}};
  Labeling labels = compute_closest_axis_labeling(mesh);
  Eigen::Matrix<double, Eigen::Dynamic, 6> bias;

  NoisyCube() {
    std::mt19937 rng(7);
    bias = Eigen::Matrix<double, Eigen::Dynamic, 6>::Zero(mesh.n_faces(), 6);
    for (int f = 0; f < mesh.n_faces(); ++f)
      for (int l = 0; l < kNumLabels; ++l) bias(f, l) = std::uniform_real_distribution<double>(-0.3, 0.3)(rng);
  }
};

bool has_opposite_pair(const LabelingEnergy& energy, const Labeling& labels) {
  for (const auto& pq : *energy.pairs)
    if (are_opposite(labels(pq[0]), labels(pq[1]))) return true;
  return false;
}

}  // namespace

TEST(AlphaExpansion, energy_decreases_and_opposite_labels_never_touch) {
  NoisyCube cube;
  const LabelingEnergy energy = cube.problem.make(&cube.bias);
  cube.labels.setConstant(2);  // one label everywhere: feasible, far from the optimum
  const double before = energy.evaluate(cube.labels);
  const auto stats = minimize_by_alpha_expansion(energy, cube.labels);
  EXPECT_LE(energy.evaluate(cube.labels), before - stats.energy_decrease + 1e-9);
  EXPECT_GT(stats.energy_decrease, 0.0);
  EXPECT_FALSE(has_opposite_pair(energy, cube.labels));
}

TEST(AlphaExpansion, region_subproblem_matches_the_masked_whole_problem) {
  NoisyCube cube;
  // A region of faces around face 0 with some labels barred.
  const auto region = grow_face_region(cube.mesh, cube.adjacency, {0, 40, 90}, 3);
  std::vector<std::uint8_t> allowed(static_cast<size_t>(cube.mesh.n_faces()), kAllLabels);
  for (size_t i = 0; i < region.size(); i += 3) allowed[static_cast<size_t>(region[i])] &= static_cast<std::uint8_t>(~0x05u);

  // The whole problem with an active mask (how local re-cuts were posed before).
  Labeling whole = cube.labels;
  std::vector<std::uint8_t> active(static_cast<size_t>(cube.mesh.n_faces()), 0);
  for (int f : region) active[static_cast<size_t>(f)] = (allowed[static_cast<size_t>(f)] & kAllLabels) != 0;
  minimize_by_alpha_expansion(cube.problem.make(&cube.bias, &allowed), whole, active);

  // The sub-problem over the region only.
  std::vector<std::uint8_t> region_masks;
  for (int f : region) region_masks.push_back(allowed[static_cast<size_t>(f)]);
  const LabelingEnergy local = cube.problem.make_region(region, &cube.bias, region_masks);
  ASSERT_TRUE(local.is_subproblem());
  EXPECT_EQ(local.n_nodes(), cube.mesh.n_faces());
  Labeling sub = cube.labels;
  minimize_by_alpha_expansion(local, sub);

  EXPECT_EQ(whole, sub);
  EXPECT_NE(sub, cube.labels);  // the re-cut did something
  // Faces outside the region never change; barred labels are never taken.
  for (int f = 0; f < cube.mesh.n_faces(); ++f) {
    if (!std::binary_search(region.begin(), region.end(), f)) {
      EXPECT_EQ(sub(f), cube.labels(f));
    }
    if (sub(f) != cube.labels(f)) {
      EXPECT_TRUE(allowed[static_cast<size_t>(f)] >> sub(f) & 1);
    }
  }
  EXPECT_FALSE(has_opposite_pair(local, sub));
}
