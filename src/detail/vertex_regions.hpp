// SPDX-License-Identifier: MPL-2.0
// Internal: connected regions of a flagged vertex set, shared by the orientation repair, the
// rotations' fixed points and the partial solver's fixed patches.
#pragma once

#include "isosym/mesh.hpp"

#include <vector>

namespace isosym::detail {

/// Connected components (along mesh edges) of the vertices with flagged[v] set, each in
/// breadth-first order from its lowest vertex, the components by their lowest vertex.
inline std::vector<std::vector<int>> flagged_vertex_regions(const TriMesh& mesh, const std::vector<char>& flagged) {
  const int n = mesh.num_vertices();
  const auto& off = mesh.vv_offsets();
  const auto& nbr = mesh.vertex_neighbors();
  std::vector<char> seen(n, 0);
  std::vector<std::vector<int>> regions;
  for (int v = 0; v < n; ++v) {
    if (!flagged[v] || seen[v]) continue;
    std::vector<int> members{v};
    seen[v] = 1;
    for (size_t q = 0; q < members.size(); ++q)
      for (int e = off[members[q]]; e < off[members[q] + 1]; ++e) {
        const int w = nbr[e];
        if (flagged[w] && !seen[w]) {
          seen[w] = 1;
          members.push_back(w);
        }
      }
    regions.push_back(std::move(members));
  }
  return regions;
}

}  // namespace isosym::detail
