// SPDX-License-Identifier: MPL-2.0
// Small-scale smoothness of a correspondence given as pairs.
#include "isosym/eval.hpp"

#include <algorithm>
#include <cmath>

namespace isosym {

LocalPairDistortion local_pair_distortion(const GeodesicSolver& solver, const GroundTruthPairs& pairs,
                                          double diameter, double radius_fraction, int max_sources) {
  const int n = solver.mesh().num_vertices();
  if (pairs.src.empty() || pairs.src.size() != pairs.dst.size())
    throw InvalidInput("local pair distortion: no pairs, or sources and targets differ in count");
  if (!(diameter > 0) || !(radius_fraction > 0) || max_sources < 1)
    throw InvalidInput("local pair distortion: the diameter, radius and source count must be positive");
  for (size_t k = 0; k < pairs.src.size(); ++k)
    if (pairs.src[k] < 0 || pairs.src[k] >= n || pairs.dst[k] < 0 || pairs.dst[k] >= n)
      throw InvalidInput("local pair distortion: pair " + std::to_string(k) + " out of range");
  // One pair per distinct source (the first listed), so a source listed twice does not pair
  // with itself.
  std::vector<char> seen(n, 0);
  std::vector<size_t> distinct;
  for (size_t k = 0; k < pairs.src.size(); ++k)
    if (!seen[pairs.src[k]]) {
      seen[pairs.src[k]] = 1;
      distinct.push_back(k);
    }
  const size_t stride = std::max<size_t>(1, (distinct.size() + max_sources - 1) / max_sources);
  std::vector<int> from_src, from_dst;
  std::vector<size_t> chosen;
  for (size_t q = 0; q < distinct.size(); q += stride) {
    chosen.push_back(distinct[q]);
    from_src.push_back(pairs.src[distinct[q]]);
    from_dst.push_back(pairs.dst[distinct[q]]);
  }
  const MatrixXfR Ds = solver.distance_matrix(from_src), Dd = solver.distance_matrix(from_dst);
  const double radius = radius_fraction * diameter;
  double sum = 0;
  long count = 0;
  for (size_t c = 0; c < chosen.size(); ++c)
    for (size_t k : distinct) {
      if (k == chosen[c]) continue;
      const double d = Ds(c, pairs.src[k]);
      if (!(d < radius)) continue;
      sum += std::abs(double(Dd(c, pairs.dst[k])) - d);
      ++count;
    }
  LocalPairDistortion r;
  r.pairs = static_cast<int>(count);
  r.mean = count > 0 ? sum / double(count) / diameter : 0;
  return r;
}

LocalPairDistortion local_pair_distortion(const GeodesicSolver& solver, const GroundTruthPairs& truth,
                                          const std::vector<int>& map, double diameter, double radius_fraction,
                                          int max_sources) {
  const int n = solver.mesh().num_vertices();
  if (static_cast<int>(map.size()) != n)
    throw InvalidInput("local pair distortion: the map has " + std::to_string(map.size()) + " entries for " +
                       std::to_string(n) + " vertices");
  GroundTruthPairs own{truth.src, {}};
  for (int v : truth.src) {
    if (v < 0 || v >= n) throw InvalidInput("local pair distortion: a source is out of range");
    if (map[v] < 0 || map[v] >= n) throw InvalidInput("local pair distortion: an image is out of range");
    own.dst.push_back(map[v]);
  }
  return local_pair_distortion(solver, own, diameter, radius_fraction, max_sources);
}

}  // namespace isosym
