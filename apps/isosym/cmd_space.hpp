// SPDX-License-Identifier: MPL-2.0
// The `space` step shared by `isosym space` and `isosym demo`.
#pragma once

#include "isosym/mesh.hpp"
#include "isosym/space.hpp"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace isosym::cli {

struct SpaceRunOptions {
  std::string detect_dir;  ///< folder with a detect report.json; empty: the output folder
  bool redetect = false;   ///< run detect_symmetries even when a report is there
  bool quiet = false;      ///< no progress bar
  /// A mesh with more vertices than this is explored on a copy simplified to
  /// `simplified_vertices` (simplified_copy; the known maps are carried onto it). 0: never.
  int simplify_above = 10000;
  int simplified_vertices = 5000;
  /// A mesh with fewer vertices than this is explored on a subdivided copy (subdivided_copy;
  /// the known maps are carried onto it). 0: never.
  int subdivide_below = 500;
};

/// Computes the symmetry space of `mesh` around the symmetries of a detect report (or a new
/// detection) and writes `out`/space.json and `out`/space.csv; returns a JSON summary.
nlohmann::json run_space(const TriMesh& mesh, const std::string& mesh_path, const std::string& out,
                         SymmetrySpaceOptions options, const SpaceRunOptions& run);

/// ε values (units of R) of `--epsilon-sweep`.
std::vector<double> default_epsilon_sweep();

}  // namespace isosym::cli
