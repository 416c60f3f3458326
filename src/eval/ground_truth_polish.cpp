// SPDX-License-Identifier: MPL-2.0
// The spectral polish started from the ground truth: how far the pipeline's last stage would
// carry even the right answer.
#include "isosym/eval.hpp"

#include <algorithm>
#include <limits>
#include <queue>

namespace isosym {

std::vector<int> ground_truth_vertex_map(const TriMesh& mesh, const GroundTruthPairs& truth) {
  if (truth.src.empty() || truth.src.size() != truth.dst.size())
    throw InvalidInput("ground truth: no pairs, or sources and targets differ in number");
  const int n = mesh.num_vertices();
  std::vector<int> map(n, -1);
  std::vector<double> dist(n, std::numeric_limits<double>::infinity());
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> heap;
  for (size_t k = 0; k < truth.src.size(); ++k) {
    const int s = truth.src[k], d = truth.dst[k];
    if (s < 0 || s >= n || d < 0 || d >= n)
      throw InvalidInput("ground truth: pair " + std::to_string(k) + " out of range");
    if (map[s] >= 0) continue;
    map[s] = d;
    dist[s] = 0;
    heap.push({0.0, s});
  }
  // Multi-source Dijkstra: each unlisted vertex inherits the target of the source that reaches
  // it first (along edges, so a limb never takes a target from a limb it merely touches).
  const auto& off = mesh.vv_offsets();
  const auto& nbr = mesh.vertex_neighbors();
  const auto& nbr_edge = mesh.vertex_neighbor_edges();
  while (!heap.empty()) {
    const auto [d, v] = heap.top();
    heap.pop();
    if (d > dist[v]) continue;
    for (int a = off[v]; a < off[v + 1]; ++a) {
      const int w = nbr[a];
      const double dw = d + mesh.edge_lengths()[nbr_edge[a]];
      if (dw < dist[w]) {
        dist[w] = dw;
        map[w] = map[v];
        heap.push({dw, w});
      }
    }
  }
  for (int v = 0; v < n; ++v)
    if (map[v] < 0) map[v] = v;  // another component than every source: left in place
  return map;
}

GroundTruthPolish polish_ground_truth(const GeodesicSolver& solver, const GroundTruthPairs& truth,
                                      double diameter, const ZoomOutOptions& options) {
  if (!(diameter > 0)) throw InvalidInput("ground truth: the diameter must be positive");
  const TriMesh& mesh = solver.mesh();
  GroundTruthPolish out;
  out.start = ground_truth_vertex_map(mesh, truth);
  // Measured like any method's map: identity first, then the ground truth (its kind and
  // orientation decide, as for isosym's own maps, whether the polish projects onto involutions).
  const SymmetryResult start = measure_symmetries(
      solver, farthest_point_samples(solver, std::min(options.measure.samples, mesh.num_vertices())), {out.start},
      options.measure);
  out.start_error = evaluate_map(solver, out.start, truth, diameter);
  out.polished = out.start;
  if (start.symmetries.size() < 2) {  // the ground truth is the identity (within δ)
    out.polished_error = out.start_error;
    return out;
  }
  out.start_distortion = start.symmetries[1].distortion_mean / start.diameter;
  ZoomOutOptions o = options;
  o.drop_seamed_maps = false;
  o.polish_require_group = false;
  const SymmetryResult polished = refine_symmetries_spectrally(mesh, start, o);
  if (polished.symmetries.size() >= 2) {
    out.polished = polished.symmetries[1].map;
    out.polished_distortion = polished.symmetries[1].distortion_mean / polished.diameter;
    out.polished_seam_edges = polished.symmetries[1].seam_edges;
  } else {
    out.polished_distortion = out.start_distortion;
  }
  out.polished_error = evaluate_map(solver, out.polished, truth, diameter);
  return out;
}

}  // namespace isosym
