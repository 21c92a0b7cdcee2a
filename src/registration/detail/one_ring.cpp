// SPDX-License-Identifier: GPL-3.0-or-later
#include "registration/detail/one_ring.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <numeric>

#include "polyskel/core/error.h"

namespace polyskel::registration::detail {

OneRings build_one_rings(const TriMesh& mesh) {
  const int n_vertices = mesh.n_vertices();
  const int n_faces = mesh.n_faces();
  if (n_faces > 0 && (mesh.F.minCoeff() < 0 || mesh.F.maxCoeff() >= n_vertices))
    throw InvalidInputError("face index out of range");

  OneRings rings;
  // Incident faces: a counting sort over the corners, faces visited in ascending order.
  rings.face_offsets.assign(static_cast<size_t>(n_vertices) + 1, 0);
  for (int f = 0; f < n_faces; ++f)
    for (int k = 0; k < 3; ++k) ++rings.face_offsets[static_cast<size_t>(mesh.F(f, k)) + 1];
  std::partial_sum(rings.face_offsets.begin(), rings.face_offsets.end(), rings.face_offsets.begin());
  rings.faces.resize(static_cast<size_t>(rings.face_offsets.back()));
  {
    std::vector<int> cursor(rings.face_offsets.begin(), rings.face_offsets.end() - 1);
    for (int f = 0; f < n_faces; ++f)
      for (int k = 0; k < 3; ++k) rings.faces[static_cast<size_t>(cursor[static_cast<size_t>(mesh.F(f, k))]++)] = f;
  }

  // Per vertex: the two other corners of every incident face, sorted. A neighbour seen once
  // is across a border edge; the distinct ones are the one-ring.
  std::vector<int> counts(static_cast<size_t>(n_vertices), 0);
  std::vector<int> scratch(2 * rings.faces.size());
  rings.on_border.assign(static_cast<size_t>(n_vertices), 0);
  tbb::parallel_for(tbb::blocked_range<int>(0, n_vertices, 1024), [&](const tbb::blocked_range<int>& range) {
    for (int v = range.begin(); v < range.end(); ++v) {
      const auto begin = static_cast<size_t>(rings.face_offsets[static_cast<size_t>(v)]);
      const auto end = static_cast<size_t>(rings.face_offsets[static_cast<size_t>(v) + 1]);
      int* out = scratch.data() + 2 * begin;
      int n = 0;
      for (size_t i = begin; i < end; ++i) {
        const int f = rings.faces[i];
        for (int k = 0; k < 3; ++k)
          if (mesh.F(f, k) != v) out[n++] = mesh.F(f, k);
      }
      // Insertion sort: rows are short (about 12 entries), where it beats std::sort.
      for (int i = 1; i < n; ++i)
        for (int j = i; j > 0 && out[j - 1] > out[j]; --j) std::swap(out[j - 1], out[j]);
      int n_distinct = 0;
      for (int i = 0; i < n;) {
        int j = i;
        while (j < n && out[j] == out[i]) ++j;
        if (j - i == 1) rings.on_border[static_cast<size_t>(v)] = 1;
        out[n_distinct++] = out[i];
        i = j;
      }
      counts[static_cast<size_t>(v)] = n_distinct;
    }
  });
  rings.offsets.assign(static_cast<size_t>(n_vertices) + 1, 0);
  for (int v = 0; v < n_vertices; ++v)
    rings.offsets[static_cast<size_t>(v) + 1] = rings.offsets[static_cast<size_t>(v)] + counts[static_cast<size_t>(v)];
  rings.neighbours.resize(static_cast<size_t>(rings.offsets.back()));
  tbb::parallel_for(tbb::blocked_range<int>(0, n_vertices, 4096), [&](const tbb::blocked_range<int>& range) {
    for (int v = range.begin(); v < range.end(); ++v) {
      const int* in = scratch.data() + 2 * rings.face_offsets[static_cast<size_t>(v)];
      std::copy(in, in + counts[static_cast<size_t>(v)],
                rings.neighbours.begin() + rings.offsets[static_cast<size_t>(v)]);
    }
  });
  return rings;
}

}  // namespace polyskel::registration::detail
