// SPDX-License-Identifier: MPL-2.0
// Guided detection: landmark pairs a symmetry must respect, and how far a map is from them.
#include "isosym/symmetry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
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

void measure_guide_errors(const GeodesicSolver& solver, const SymmetryGuide& guide, SymmetryResult& result) {
  if (guide.empty()) {
    for (Symmetry& s : result.symmetries) s.guide_error_max = s.guide_error_mean = -1;
    return;
  }
  const int n = solver.mesh().num_vertices();
  check_symmetry_guide(guide, n);
  const auto constraints = guide_constraints(guide);
  std::vector<int> targets;
  for (const auto& c : constraints) targets.push_back(c[1]);
  std::sort(targets.begin(), targets.end());
  targets.erase(std::unique(targets.begin(), targets.end()), targets.end());
  const MatrixXfR from_targets = solver.distance_matrix(targets);
  for (Symmetry& s : result.symmetries) {
    if (static_cast<int>(s.map.size()) != n)
      throw InvalidInput("measure_guide_errors: a map of " + std::to_string(s.map.size()) + " entries for " +
                         std::to_string(n) + " vertices");
    double worst = 0, sum = 0;
    for (const auto& [a, b] : constraints) {
      const auto row = std::lower_bound(targets.begin(), targets.end(), b) - targets.begin();
      const double e = from_targets(row, s.map[a]);
      worst = std::max(worst, e);
      sum += e;
    }
    s.guide_error_max = worst;
    s.guide_error_mean = sum / constraints.size();
  }
}

}  // namespace isosym
