// SPDX-License-Identifier: MPL-2.0
// Correspondence error against sample-based ground truth (SPEC §9): e_k = d_X(g(src_k), dst_k).
#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "isosym/eval.hpp"
#include "isosym/io.hpp"

namespace isosym {
namespace {

// Line (1-based) of the k-th integer of an index file: only called to word an error message.
long line_of_entry(const std::string& path, size_t k) {
  std::ifstream in(path);
  std::string line;
  size_t seen = 0;
  for (long line_no = 1; std::getline(in, line); ++line_no) {
    bool in_token = false;
    for (char ch : line) {
      const bool space = std::isspace(static_cast<unsigned char>(ch));
      if (!space && !in_token && seen++ == k) return line_no;
      in_token = !space;
    }
  }
  return -1;
}

std::vector<int> read_vertex_indices(const std::string& path, int num_vertices, int index_base) {
  std::vector<int> v = read_index_file(path, index_base);
  if (v.empty()) throw InvalidInput(path + ": no vertex indices");
  for (size_t k = 0; k < v.size(); ++k)
    if (v[k] < 0 || v[k] >= num_vertices)
      throw InvalidInput(path + ": vertex index " + std::to_string(v[k] + index_base) +
                         " out of range [" + std::to_string(index_base) + ", " +
                         std::to_string(num_vertices + index_base) + ") (line " +
                         std::to_string(line_of_entry(path, k)) + ")");
  return v;
}

// For each group of pairs sharing a dst, one FMM from that dst; errors[k] = D(map[src_k]).
// Each pair belongs to one group, so threads write disjoint entries and the result does not
// depend on the thread count.
void errors_from_groups(const GeodesicSolver& solver, const std::vector<int>& map,
                        const GroundTruthPairs& truth, const std::vector<int>& dsts,
                        const std::vector<int>& offsets, const std::vector<int>& pair_of,
                        double stop_radius, std::vector<double>& errors) {
  const int n = solver.mesh().num_vertices();
  const int groups = static_cast<int>(dsts.size());
  FastMarchingOptions fm;
  fm.stop_radius = stop_radius;
#pragma omp parallel
  {
    std::vector<double> dist(n);
#pragma omp for schedule(dynamic, 8)
    for (int g = 0; g < groups; ++g) {
      solver.distances_from({dsts[g]}, dist.data(), fm);
      for (int i = offsets[g]; i < offsets[g + 1]; ++i) {
        const int k = pair_of[i];
        errors[k] = dist[map[truth.src[k]]];
      }
    }
  }
}

// Groups the pairs listed in `pairs` by dst: sorted distinct dsts, CSR offsets, pair indices.
void group_by_dst(const GroundTruthPairs& truth, const std::vector<int>& pairs,
                  std::vector<int>& dsts, std::vector<int>& offsets, std::vector<int>& pair_of) {
  pair_of = pairs;
  std::stable_sort(pair_of.begin(), pair_of.end(),
                   [&](int a, int b) { return truth.dst[a] < truth.dst[b]; });
  dsts.clear();
  offsets.clear();
  for (size_t i = 0; i < pair_of.size(); ++i)
    if (i == 0 || truth.dst[pair_of[i]] != truth.dst[pair_of[i - 1]]) {
      dsts.push_back(truth.dst[pair_of[i]]);
      offsets.push_back(static_cast<int>(i));
    }
  offsets.push_back(static_cast<int>(pair_of.size()));
}

}  // namespace

GroundTruthPairs read_ground_truth_pairs(const std::string& src_path, const std::string& dst_path,
                                         int num_vertices, int index_base) {
  GroundTruthPairs t;
  t.src = read_vertex_indices(src_path, num_vertices, index_base);
  t.dst = read_vertex_indices(dst_path, num_vertices, index_base);
  if (t.src.size() != t.dst.size())
    throw InvalidInput(dst_path + ": " + std::to_string(t.dst.size()) + " indices, but " +
                       src_path + " has " + std::to_string(t.src.size()) +
                       " (the pair files must have one line per sample each)");
  return t;
}

CorrespondenceError evaluate_map(const GeodesicSolver& solver, const std::vector<int>& map,
                                 const GroundTruthPairs& truth, double diameter,
                                 const CorrespondenceOptions& options) {
  const TriMesh& mesh = solver.mesh();
  const int n = mesh.num_vertices();
  if (static_cast<int>(map.size()) != n)
    throw InvalidInput("evaluate_map: map has " + std::to_string(map.size()) +
                       " entries, the mesh " + std::to_string(n) + " vertices");
  for (int v = 0; v < n; ++v)
    if (map[v] < 0 || map[v] >= n)
      throw InvalidInput("evaluate_map: map[" + std::to_string(v) + "] = " +
                         std::to_string(map[v]) + " out of range [0, " + std::to_string(n) + ")");
  if (truth.src.size() != truth.dst.size())
    throw InvalidInput("evaluate_map: ground truth has " + std::to_string(truth.src.size()) +
                       " sources but " + std::to_string(truth.dst.size()) + " targets");
  if (truth.src.empty()) throw InvalidInput("evaluate_map: no ground-truth pairs");
  for (size_t k = 0; k < truth.src.size(); ++k)
    if (truth.src[k] < 0 || truth.src[k] >= n || truth.dst[k] < 0 || truth.dst[k] >= n)
      throw InvalidInput("evaluate_map: ground-truth pair " + std::to_string(k) + " (" +
                         std::to_string(truth.src[k]) + " -> " + std::to_string(truth.dst[k]) +
                         ") out of range [0, " + std::to_string(n) + ")");
  if (!(diameter > 0) || !std::isfinite(diameter))
    throw InvalidInput("evaluate_map: diameter must be positive, got " + std::to_string(diameter));

  const int K = static_cast<int>(truth.src.size());
  std::vector<double> errors(K, 0.0);
  std::vector<int> all(K);
  for (int k = 0; k < K; ++k) all[k] = k;
  std::vector<int> dsts, offsets, pair_of;
  // A good map has most errors far below 0.1 diameter, so marching stops early; the few pairs
  // beyond the radius (+inf) get a full march, which gives the same values as a full march
  // for all (fast marching accepts vertices in the same order up to the radius).
  group_by_dst(truth, all, dsts, offsets, pair_of);
  errors_from_groups(solver, map, truth, dsts, offsets, pair_of, 0.1 * diameter, errors);
  std::vector<int> far;
  for (int k = 0; k < K; ++k)
    if (!std::isfinite(errors[k])) far.push_back(k);
  if (!far.empty()) {
    group_by_dst(truth, far, dsts, offsets, pair_of);
    errors_from_groups(solver, map, truth, dsts, offsets, pair_of,
                       std::numeric_limits<double>::infinity(), errors);
  }

  CorrespondenceError result;
  result.thresholds = options.thresholds;
  result.within.assign(options.thresholds.size(), 0.0);
  const double sqrt_area = std::sqrt(mesh.total_area());
  double sum = 0;
  for (double e : errors) sum += e;  // fixed order: the same sum at any thread count
  const double mean = sum / K;
  result.d_c = mean / diameter;
  result.mean_err_sqrt_area = mean / sqrt_area;
  for (size_t t = 0; t < options.thresholds.size(); ++t) {
    const double bound = options.thresholds[t];
    const auto count = std::count_if(errors.begin(), errors.end(),
                                     [&](double e) { return e / sqrt_area <= bound; });
    result.within[t] = static_cast<double>(count) / K;
  }
  result.errors = std::move(errors);
  return result;
}

GroundTruthFloor ground_truth_floor(const GeodesicSolver& solver, const GroundTruthPairs& truth,
                                    double diameter) {
  const int n = solver.mesh().num_vertices();
  if (truth.src.size() != truth.dst.size())
    throw InvalidInput("ground_truth_floor: " + std::to_string(truth.src.size()) + " sources but " +
                       std::to_string(truth.dst.size()) + " targets");
  if (truth.src.empty()) throw InvalidInput("ground_truth_floor: no ground-truth pairs");
  if (!(diameter > 0) || !std::isfinite(diameter))
    throw InvalidInput("ground_truth_floor: diameter must be positive, got " + std::to_string(diameter));
  std::map<int, std::vector<int>> targets;  // distinct targets per source, ordered: deterministic
  for (size_t k = 0; k < truth.src.size(); ++k) {
    if (truth.src[k] < 0 || truth.src[k] >= n || truth.dst[k] < 0 || truth.dst[k] >= n)
      throw InvalidInput("ground_truth_floor: pair " + std::to_string(k) + " out of range [0, " +
                         std::to_string(n) + ")");
    targets[truth.src[k]].push_back(truth.dst[k]);
  }
  GroundTruthFloor floor;
  floor.pairs = static_cast<int>(truth.src.size());
  floor.sources = static_cast<int>(targets.size());
  // Each pair (x, t) counts once in d_C, so a source's bound uses the multiset of its targets
  // (a target listed twice weighs twice); only distinct targets need distance maps.
  std::vector<const std::vector<int>*> repeated;
  std::vector<int> from;
  for (auto& [x, t] : targets) {
    std::vector<int> distinct = t;
    std::sort(distinct.begin(), distinct.end());
    distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
    if (distinct.size() < 2) continue;
    ++floor.repeated_sources;
    floor.exact = floor.exact && t.size() == 2;
    repeated.push_back(&t);
    for (size_t j = 0; j + 1 < t.size(); ++j) from.push_back(t[j]);
  }
  std::sort(from.begin(), from.end());
  from.erase(std::unique(from.begin(), from.end()), from.end());
  double sum = 0;
  const size_t chunk = 256;  // bounded memory: 256 distance maps at a time
  std::vector<double> bound(repeated.size(), 0.0);
  for (size_t c0 = 0; c0 < from.size(); c0 += chunk) {
    const std::vector<int> part(from.begin() + c0, from.begin() + std::min(from.size(), c0 + chunk));
    const MatrixXfR D = solver.distance_matrix(part);
    for (size_t r = 0; r < repeated.size(); ++r) {
      const std::vector<int>& t = *repeated[r];
      for (size_t j = 0; j + 1 < t.size(); ++j) {
        const auto it = std::lower_bound(part.begin(), part.end(), t[j]);
        if (it == part.end() || *it != t[j]) continue;
        for (size_t k = j + 1; k < t.size(); ++k) bound[r] += D(it - part.begin(), t[k]);
      }
    }
  }
  for (size_t r = 0; r < repeated.size(); ++r) sum += bound[r] / double(repeated[r]->size() - 1);
  floor.d_c_floor = sum / floor.pairs / diameter;
  return floor;
}

}  // namespace isosym
