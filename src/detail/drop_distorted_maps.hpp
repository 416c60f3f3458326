// SPDX-License-Identifier: MPL-2.0
// Internal: the distortion rule shared by the spectral polish and the simplified copy's
// transfer: measured maps above a limit are dropped and the rest re-measured.
#pragma once

#include "isosym/baselines.hpp"

#include <vector>

namespace isosym::detail {

/// Drops from `r` (measure_symmetries on `solver` and `fps`) every non-identity map whose mean
/// distortion exceeds `limit` (absolute units) and re-measures the rest on the same samples.
/// Returns the dropped symmetries, as they were measured.
inline std::vector<Symmetry> drop_maps_above(const GeodesicSolver& solver, const FarthestPointSamples& fps,
                                             SymmetryResult& r, double limit, const MapMeasureOptions& options) {
  std::vector<std::vector<int>> kept;
  std::vector<Symmetry> dropped;
  for (size_t k = 1; k < r.symmetries.size(); ++k) {
    if (r.symmetries[k].distortion_mean <= limit)
      kept.push_back(r.symmetries[k].map);
    else
      dropped.push_back(r.symmetries[k]);
  }
  if (!dropped.empty()) r = measure_symmetries(solver, fps, kept, options);
  return dropped;
}

}  // namespace isosym::detail
