// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// Generated articulated poses with a known answer: limbs of a mesh bent about joints with a
/// smooth blend, the rest (the "body") left exactly in place.

#include <random>
#include <vector>

#include "polyskel/core/types.h"

namespace polyskel::test {

/// A joint: vertices with (p - pivot).dot(direction) > half_width turn rigidly by `angle` about
/// the line (pivot, axis); within +-half_width of the joint plane the angle blends smoothly
/// (smoothstep) from 0; vertices below -half_width do not move.
struct Joint {
  Vec3 pivot = Vec3::Zero();
  Vec3 direction = Vec3::UnitX();  ///< unit, points from the body into the limb
  Vec3 axis = Vec3::UnitZ();       ///< unit rotation axis
  double angle = 0.0;              ///< radians
  double half_width = 0.05;        ///< blend half-width, length units
};

/// Bends every joint in turn (joints must act on disjoint limbs).
TriMesh bend(const TriMesh& mesh, const std::vector<Joint>& joints);

/// True for the vertices no joint moves (below -half_width of every joint).
std::vector<int> unbent_vertices(const TriMesh& mesh, const std::vector<Joint>& joints);

/// A bumpy capped tube along X over [-1, 1] (radius 0.2, ripples along and around it so the
/// Gaussian curvature varies everywhere): the "body" with a limb at each end.
TriMesh bumpy_tube(int n_along, int n_around);

/// Uniformly random rotation (unit quaternion from normal samples) and a translation of up
/// to `max_translation` per axis.
Eigen::Matrix3d random_rotation(std::mt19937_64& rng);
Vec3 random_translation(std::mt19937_64& rng, double max_translation);

/// Angle in degrees of R_a^T R_b.
double rotation_error_degrees(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b);

}  // namespace polyskel::test
