// SPDX-License-Identifier: MPL-2.0
// Farthest-point sampling under the geodesic metric (paper Sec. 6.1).
#pragma once

#include "isosym/common.hpp"
#include "isosym/geodesic.hpp"

#include <Eigen/Core>

#include <vector>

namespace isosym {

struct FarthestPointOptions {
  /// First sample; -1 picks the vertex farthest (geodesically) from the vertex nearest the
  /// centroid, which does not depend on vertex order.
  int first = -1;
  /// Also return the full M by #V distance maps of the samples (computed in parallel).
  bool with_distance_maps = true;
};

struct FarthestPointSamples {
  std::vector<int> samples;      ///< M vertex indices, in selection order
  Eigen::MatrixXd D;             ///< M by M geodesic distances between samples
  MatrixXfR maps;                ///< M by #V distance maps (empty unless requested)
  /// R: every vertex lies within R of a sample. With every vertex a sample, half the longest
  /// edge instead (the surface between the vertices is still that far from them), not 0.
  double covering_radius = 0;
  std::vector<double> insertion_radii;  ///< distance of sample k to samples 0..k-1 at pick time
};

/// Greedy farthest-point sampling: deterministic, R-separated and an R-covering (Sec. 6.1).
/// \throws InvalidInput when count < 1 or count > #V.
FarthestPointSamples farthest_point_samples(const GeodesicSolver& solver, int count,
                                            const FarthestPointOptions& options = {},
                                            const ProgressFn& progress = {});

}  // namespace isosym
