// SPDX-License-Identifier: MPL-2.0
// Guided detection: landmark pairs a symmetry must respect, and how far a map is from them.
#include "isosym/symmetry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <string>

namespace isosym {

std::vector<std::array<int, 2>> guide_constraints(const SymmetryGuide& guide) {
  std::vector<std::array<int, 2>> out;
  for (const auto& [a, b] : guide.pairs) {
    out.push_back({a, b});
    if (guide.exchange && a != b) out.push_back({b, a});
  }
  return out;
}

void check_symmetry_guide(const SymmetryGuide& guide, int num_vertices) {
  if (!(guide.tolerance > 0))
    throw InvalidInput("symmetry guide: tolerance " + std::to_string(guide.tolerance) + " (need > 0)");
  for (size_t k = 0; k < guide.pairs.size(); ++k)
    for (int v : guide.pairs[k])
      if (v < 0 || v >= num_vertices)
        throw InvalidInput("symmetry guide: pair " + std::to_string(k + 1) + " names vertex " + std::to_string(v) +
                           ", the mesh has " + std::to_string(num_vertices));
}

SymmetryGuide guide_on(const SymmetryGuide& guide, const TriMesh& from, const TriMesh& to) {
  check_symmetry_guide(guide, from.num_vertices());
  SymmetryGuide out = guide;
  std::map<int, int> nearest;  // a few landmarks: a scan of `to` per landmark is enough
  for (auto& pair : out.pairs)
    for (int& v : pair) {
      auto [it, fresh] = nearest.try_emplace(v, 0);
      if (fresh) {
        Eigen::Index best = 0;
        (to.V().rowwise() - from.V().row(v)).rowwise().squaredNorm().minCoeff(&best);
        it->second = static_cast<int>(best);
      }
      v = it->second;
    }
  return out;
}

std::vector<std::vector<double>> guide_errors(const GeodesicSolver& solver, const SymmetryGuide& guide,
                                              const std::vector<std::vector<int>>& maps) {
  const int n = solver.mesh().num_vertices();
  check_symmetry_guide(guide, n);
  const auto constraints = guide_constraints(guide);
  std::vector<int> targets;
  for (const auto& c : constraints) targets.push_back(c[1]);
  std::sort(targets.begin(), targets.end());
  targets.erase(std::unique(targets.begin(), targets.end()), targets.end());
  const MatrixXfR from_targets = targets.empty() ? MatrixXfR() : solver.distance_matrix(targets);
  std::vector<std::vector<double>> errors;
  for (const std::vector<int>& map : maps) {
    if (static_cast<int>(map.size()) != n)
      throw InvalidInput("guide_errors: a map of " + std::to_string(map.size()) + " entries for " + std::to_string(n) +
                         " vertices");
    std::vector<double>& e = errors.emplace_back();
    for (const auto& [a, b] : constraints) {
      if (map[a] < 0 || map[a] >= n)
        throw InvalidInput("guide_errors: map[" + std::to_string(a) + "] = " + std::to_string(map[a]) + " out of range");
      const auto row = std::lower_bound(targets.begin(), targets.end(), b) - targets.begin();
      e.push_back(from_targets(row, map[a]));
    }
  }
  return errors;
}

void measure_guide_errors(const GeodesicSolver& solver, const SymmetryGuide& guide, SymmetryResult& result) {
  if (guide.empty()) {
    for (Symmetry& s : result.symmetries) s.guide_error_max = s.guide_error_mean = -1;
    return;
  }
  std::vector<std::vector<int>> maps;
  for (const Symmetry& s : result.symmetries) maps.push_back(s.map);
  const std::vector<std::vector<double>> errors = guide_errors(solver, guide, maps);
  for (size_t k = 0; k < maps.size(); ++k) {
    const std::vector<double>& e = errors[k];
    result.symmetries[k].guide_error_max = *std::max_element(e.begin(), e.end());
    result.symmetries[k].guide_error_mean = std::accumulate(e.begin(), e.end(), 0.0) / e.size();
  }
}

}  // namespace isosym
