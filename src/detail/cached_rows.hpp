// SPDX-License-Identifier: MPL-2.0
// Internal: vertex distance maps gathered from a DistanceMapCache into a matrix, shared by the
// spectral polish and the orientation repair (which share one cache).
#pragma once

#include "isosym/geodesic.hpp"

#include <algorithm>
#include <vector>

namespace isosym::detail {

/// Row i = d(vertices[i], ·); the maps the cache lacks are computed into it (in parallel).
inline MatrixXfR cached_rows(DistanceMapCache& cache, const std::vector<int>& vertices) {
  const int n = cache.solver().mesh().num_vertices();
  cache.prefetch(vertices);
  MatrixXfR rows(static_cast<Eigen::Index>(vertices.size()), n);
  for (size_t r = 0; r < vertices.size(); ++r)
    std::copy_n(cache.map(vertices[r]), n, rows.row(static_cast<Eigen::Index>(r)).data());
  return rows;
}

}  // namespace isosym::detail
