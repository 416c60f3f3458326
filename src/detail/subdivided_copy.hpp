// SPDX-License-Identifier: MPL-2.0
// Internal: the midpoint-subdivided copy that coarse meshes are detected on (detect_with and
// start_partial_symmetry).
#pragma once

#include "isosym/mesh.hpp"

namespace isosym::detail {

/// `mesh` with its faces split in four (subdivide_midpoint) until it has at least `vertices`
/// vertices: the same surface, its vertices first.
inline TriMesh subdivided_copy(const TriMesh& mesh, int vertices) {
  MatrixV V = mesh.V();
  MatrixF F = mesh.F();
  while (V.rows() < vertices) subdivide_midpoint(V, F);
  return TriMesh(std::move(V), std::move(F));
}

}  // namespace isosym::detail
