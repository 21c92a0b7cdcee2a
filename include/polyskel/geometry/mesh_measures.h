// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// Per-face and per-vertex measures: normals, areas, bounding box, enclosed volume.

#include "polyskel/core/types.h"

namespace polyskel::geometry {

/// #F x 3 unit face normals (right-hand rule on F); zero rows for degenerate faces.
Eigen::MatrixX3d face_normals(const TriMesh& mesh);

/// #F face areas.
Eigen::VectorXd face_areas(const TriMesh& mesh);

/// #F x 3 face centroids (mean of the three corners).
Eigen::MatrixX3d face_centroids(const TriMesh& mesh);

/// #V x 3 unit vertex normals, area-weighted average of the incident face normals.
Eigen::MatrixX3d vertex_normals(const TriMesh& mesh);

/// Bounding box of the vertices (zero box for an empty mesh).
BoundingBox bounding_box(const Eigen::MatrixX3d& V);

/// Signed volume enclosed by a closed mesh (positive when faces are oriented outwards).
double signed_volume(const TriMesh& mesh);

/// Mean edge length over the faces' edges (each interior edge counted twice).
double mean_edge_length(const TriMesh& mesh);

}  // namespace polyskel::geometry
