// SPDX-License-Identifier: MPL-2.0
// Internal: what a detection used and found, carried onto a result a later stage re-measured.
#pragma once

#include "isosym/symmetry.hpp"

namespace isosym::detail {

/// The polish and the simplified copy's transfer measure their maps afresh
/// (measure_symmetries); the detection's ε, acceptance threshold, candidate counts, warnings and
/// timings stay on record for report.json. The caller adds its own warnings and timings after.
inline void keep_detection_record(const SymmetryResult& detected, SymmetryResult& r) {
  r.epsilon = detected.epsilon;
  r.accept_distortion = detected.accept_distortion;
  r.coarse_candidates = detected.coarse_candidates;
  r.refined_candidates = detected.refined_candidates;
  r.detected_on_vertices = detected.detected_on_vertices;
  r.warnings = detected.warnings;
  r.timings_s = detected.timings_s;
}

}  // namespace isosym::detail
