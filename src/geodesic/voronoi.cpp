// SPDX-License-Identifier: MPL-2.0
// Geodesic Voronoi cells of a seed list: the argmin over the seeds' fast-marching maps.
#include "isosym/geodesic.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <string_view>

namespace isosym {

std::vector<int> geodesic_voronoi_labels(const GeodesicSolver& solver, const std::vector<int>& seeds,
                                         const ProgressFn& progress) {
  if (seeds.empty()) throw InvalidInput("geodesic Voronoi cells: no seeds");
  const int n = solver.mesh().num_vertices();
  const int k = static_cast<int>(seeds.size());
  std::vector<int> labels(n, -1);
  std::vector<float> best(n, std::numeric_limits<float>::infinity());
  // Maps in blocks, so that memory stays a block of rows however many seeds there are.
  constexpr int kBlock = 64;
  for (int first = 0; first < k; first += kBlock) {
    const int count = std::min(kBlock, k - first);
    const std::vector<int> block(seeds.begin() + first, seeds.begin() + first + count);
    ProgressFn part;
    if (progress)
      part = [&](std::string_view stage, double f) { return progress(stage, (first + f * count) / k); };
    const MatrixXfR D = solver.distance_matrix(block, part);
    for (int r = 0; r < count; ++r)
      for (int v = 0; v < n; ++v)
        if (D(r, v) < best[v]) {  // strict: ties keep the earlier seed
          best[v] = D(r, v);
          labels[v] = first + r;
        }
  }
  return labels;
}

}  // namespace isosym
