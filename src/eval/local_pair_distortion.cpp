// SPDX-License-Identifier: MPL-2.0
// Small-scale smoothness of a correspondence given as pairs.
#include "isosym/eval.hpp"

#include <algorithm>
#include <cmath>

namespace isosym {

LocalPairDistortionMeter::LocalPairDistortionMeter(const GeodesicSolver& solver, const GroundTruthPairs& truth,
                                                   double diameter, double radius_fraction, int max_sources)
    : solver_(solver), truth_(truth), diameter_(diameter), radius_(radius_fraction * diameter) {
  const int n = solver.mesh().num_vertices();
  if (truth.src.empty() || truth.src.size() != truth.dst.size())
    throw InvalidInput("local pair distortion: no pairs, or sources and targets differ in count");
  if (!(diameter > 0) || !(radius_fraction > 0) || max_sources < 1)
    throw InvalidInput("local pair distortion: the diameter, radius and source count must be positive");
  for (size_t k = 0; k < truth.src.size(); ++k)
    if (truth.src[k] < 0 || truth.src[k] >= n || truth.dst[k] < 0 || truth.dst[k] >= n)
      throw InvalidInput("local pair distortion: pair " + std::to_string(k) + " out of range");
  // One pair per distinct source (the first listed), so a source listed twice does not pair
  // with itself.
  std::vector<char> seen(n, 0);
  for (size_t k = 0; k < truth.src.size(); ++k)
    if (!seen[truth.src[k]]) {
      seen[truth.src[k]] = 1;
      distinct_.push_back(k);
    }
  const size_t stride = std::max<size_t>(1, (distinct_.size() + max_sources - 1) / max_sources);
  std::vector<int> from_src;
  for (size_t q = 0; q < distinct_.size(); q += stride) {
    chosen_.push_back(distinct_[q]);
    from_src.push_back(truth.src[distinct_[q]]);
  }
  source_maps_ = solver.distance_matrix(from_src);
}

LocalPairDistortion LocalPairDistortionMeter::score(const std::vector<int>& targets) const {
  std::vector<int> from_dst;
  for (size_t k : chosen_) from_dst.push_back(targets[k]);
  const MatrixXfR Dd = solver_.distance_matrix(from_dst);
  double sum = 0;
  long count = 0;
  for (size_t c = 0; c < chosen_.size(); ++c)
    for (size_t k : distinct_) {
      if (k == chosen_[c]) continue;
      const double d = source_maps_(c, truth_.src[k]);
      if (!(d < radius_)) continue;
      sum += std::abs(double(Dd(c, targets[k])) - d);
      ++count;
    }
  LocalPairDistortion r;
  r.pairs = static_cast<int>(count);
  r.mean = count > 0 ? sum / double(count) / diameter_ : 0;
  return r;
}

LocalPairDistortion LocalPairDistortionMeter::ground_truth() const { return score(truth_.dst); }

LocalPairDistortion LocalPairDistortionMeter::of_map(const std::vector<int>& map) const {
  const int n = solver_.mesh().num_vertices();
  if (static_cast<int>(map.size()) != n)
    throw InvalidInput("local pair distortion: the map has " + std::to_string(map.size()) + " entries for " +
                       std::to_string(n) + " vertices");
  std::vector<int> targets;
  for (int v : truth_.src) {
    if (map[v] < 0 || map[v] >= n) throw InvalidInput("local pair distortion: an image is out of range");
    targets.push_back(map[v]);
  }
  return score(targets);
}

LocalPairDistortion local_pair_distortion(const GeodesicSolver& solver, const GroundTruthPairs& pairs,
                                          double diameter, double radius_fraction, int max_sources) {
  return LocalPairDistortionMeter(solver, pairs, diameter, radius_fraction, max_sources).ground_truth();
}

LocalPairDistortion local_pair_distortion(const GeodesicSolver& solver, const GroundTruthPairs& truth,
                                          const std::vector<int>& map, double diameter, double radius_fraction,
                                          int max_sources) {
  return LocalPairDistortionMeter(solver, truth, diameter, radius_fraction, max_sources).of_map(map);
}

}  // namespace isosym
