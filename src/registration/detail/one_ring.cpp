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
  rings.triangles.resize(static_cast<size_t>(n_faces));
  tbb::parallel_for(tbb::blocked_range<int>(0, n_faces, 8192), [&](const tbb::blocked_range<int>& range) {
    for (int f = range.begin(); f < range.end(); ++f)
      rings.triangles[static_cast<size_t>(f)] = {mesh.F(f, 0), mesh.F(f, 1), mesh.F(f, 2)};
  });
  // Incident faces: a counting sort over the corners, faces visited in ascending order.
  rings.face_offsets.assign(static_cast<size_t>(n_vertices) + 1, 0);
  for (const auto& t : rings.triangles)
    for (int k = 0; k < 3; ++k) ++rings.face_offsets[static_cast<size_t>(t[static_cast<size_t>(k)]) + 1];
  std::partial_sum(rings.face_offsets.begin(), rings.face_offsets.end(), rings.face_offsets.begin());
  rings.faces.resize(static_cast<size_t>(rings.face_offsets.back()));
  {
    std::vector<int> cursor(rings.face_offsets.begin(), rings.face_offsets.end() - 1);
    for (int f = 0; f < n_faces; ++f)
      for (int u : rings.triangles[static_cast<size_t>(f)]) rings.faces[static_cast<size_t>(cursor[static_cast<size_t>(u)]++)] = f;
  }

  // Per vertex: the two other corners of every incident face, sorted in a short local buffer.
  // A neighbour seen once is across a border edge; the distinct ones are the one-ring. Each
  // block of vertices keeps its rows in its own buffer until the offsets are known: no 2 x 3F
  // scratch array (fresh memory costs more than the work here).
  constexpr int kBlock = 2048;
  const int n_blocks = (n_vertices + kBlock - 1) / kBlock;
  std::vector<std::vector<int>> block_rows(static_cast<size_t>(n_blocks));
  rings.offsets.assign(static_cast<size_t>(n_vertices) + 1, 0);
  rings.on_border.assign(static_cast<size_t>(n_vertices), 0);
  tbb::parallel_for(0, n_blocks, [&](int block) {
    std::vector<int>& rows = block_rows[static_cast<size_t>(block)];
    rows.reserve(static_cast<size_t>(7 * kBlock));
    int others[64];
    std::vector<int> long_row;  // the rare vertex with more than 32 incident faces
    for (int v = block * kBlock; v < std::min(n_vertices, (block + 1) * kBlock); ++v) {
      const int begin = rings.face_offsets[static_cast<size_t>(v)], end = rings.face_offsets[static_cast<size_t>(v) + 1];
      int* out = others;
      if (2 * (end - begin) > 64) {
        long_row.resize(static_cast<size_t>(2 * (end - begin)));
        out = long_row.data();
      }
      int n = 0;
      for (int i = begin; i < end; ++i)
        for (int u : rings.triangles[static_cast<size_t>(rings.faces[static_cast<size_t>(i)])])
          if (u != v) out[n++] = u;
      // Insertion sort: rows are short (about 12 entries), where it beats std::sort.
      for (int i = 1; i < n; ++i)
        for (int j = i; j > 0 && out[j - 1] > out[j]; --j) std::swap(out[j - 1], out[j]);
      int n_distinct = 0;
      for (int i = 0; i < n;) {
        int j = i;
        while (j < n && out[j] == out[i]) ++j;
        if (j - i == 1) rings.on_border[static_cast<size_t>(v)] = 1;
        rows.push_back(out[i]);
        ++n_distinct;
        i = j;
      }
      rings.offsets[static_cast<size_t>(v) + 1] = n_distinct;
    }
  });
  std::partial_sum(rings.offsets.begin(), rings.offsets.end(), rings.offsets.begin());
  rings.neighbours.resize(static_cast<size_t>(rings.offsets.back()));
  tbb::parallel_for(0, n_blocks, [&](int block) {
    const auto& rows = block_rows[static_cast<size_t>(block)];
    std::copy(rows.begin(), rows.end(), rings.neighbours.begin() + rings.offsets[static_cast<size_t>(block) * kBlock]);
  });
  return rings;
}

}  // namespace polyskel::registration::detail
