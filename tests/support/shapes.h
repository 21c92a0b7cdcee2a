// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// Procedural test shapes with known answers. All are closed, manifold and oriented outwards
/// unless said otherwise.

#include <array>
#include <functional>
#include <vector>

#include "polyskel/core/types.h"

namespace polyskel::test {

/// The boundary of a union of unit voxels (integer coordinates (x,y,z) = voxel [x,x+1]^3),
/// each voxel face split into `subdivisions` x `subdivisions` quads of two triangles.
/// Voxels that touch only along an edge or a vertex give a non-manifold surface: avoid them.
TriMesh voxel_surface(const std::vector<std::array<int, 3>>& voxels, int subdivisions);

/// The voxels of a flat plus-shaped body: a 6 x 6 x 2 slab with a 3-voxel arm, 2 voxels
/// wide, leaving the middle of each side (arm tips at x or y = -3 and 9).
std::vector<std::array<int, 3>> plus_star_voxels();

/// Axis-aligned unit cube [0,1]^3 with n x n quads per side.
TriMesh grid_cube(int n);

/// Icosphere of the given radius after `levels` 1-to-4 subdivisions (20 * 4^levels faces).
TriMesh icosphere(int levels, double radius = 1.0);

/// Torus around the Z axis: major radius R, minor radius r, n_major x n_minor quads.
TriMesh torus(double major_radius, double minor_radius, int n_major, int n_minor);

/// A tube of radius `radius(t)` swept along the closed (or open, capped) curve `center(t)`,
/// t in [0,1), with rotation-minimising frames; n_along x n_around quads.
TriMesh tube(const std::function<Vec3(double)>& center, const std::function<double(double)>& radius,
             bool closed, int n_along, int n_around);

/// Capsule: a cylinder of radius r and half-length h along X with hemispherical caps.
TriMesh capsule(double radius, double half_length, int n_around);

/// Applies p -> R p + t to every vertex.
TriMesh transformed(const TriMesh& mesh, const Eigen::Matrix3d& rotation, const Vec3& translation);

/// Concatenates meshes into one (several components).
TriMesh merged(const std::vector<TriMesh>& meshes);

/// Rounded box: grid_cube(n) centred, scaled to [-1,1]^3 and pushed radially onto the
/// superellipsoid |x|^p + |y|^p + |z|^p = 1 (p = exponent >= 2; p = 2 is a sphere). Its
/// closest-axis labelling is a valid 6-chart polycube labelling.
TriMesh superellipsoid(int n, double exponent);

}  // namespace polyskel::test
