// SPDX-License-Identifier: MPL-2.0
// Internal: the drop rules shared by the spectral polish and the simplified copy's transfer:
// measured maps failing a rule (a distortion limit, a fixed patch) are dropped and the rest
// re-measured.
#pragma once

#include "isosym/baselines.hpp"

#include <vector>

namespace isosym::detail {

/// Drops from `r` (measure_symmetries on `solver` and `fps`) every non-identity symmetry for
/// which `drop` holds and re-measures the rest on the same samples. Returns the dropped
/// symmetries, as they were measured.
template <class Predicate>
std::vector<Symmetry> drop_maps_where(const GeodesicSolver& solver, const FarthestPointSamples& fps,
                                      SymmetryResult& r, Predicate drop, const MapMeasureOptions& options) {
  std::vector<std::vector<int>> kept;
  std::vector<Symmetry> dropped;
  for (size_t k = 1; k < r.symmetries.size(); ++k) {
    if (drop(r.symmetries[k]))
      dropped.push_back(r.symmetries[k]);
    else
      kept.push_back(r.symmetries[k].map);
  }
  if (!dropped.empty()) r = measure_symmetries(solver, fps, kept, options);
  return dropped;
}

/// The maps whose mean distortion exceeds `limit` (absolute units).
inline std::vector<Symmetry> drop_maps_above(const GeodesicSolver& solver, const FarthestPointSamples& fps,
                                             SymmetryResult& r, double limit, const MapMeasureOptions& options) {
  return drop_maps_where(solver, fps, r, [limit](const Symmetry& s) { return s.distortion_mean > limit; }, options);
}

}  // namespace isosym::detail
