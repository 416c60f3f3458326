// SPDX-License-Identifier: MPL-2.0
#include "isosym/sampling.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace isosym {

FarthestPointSamples farthest_point_samples(const GeodesicSolver& solver, int count,
                                            const FarthestPointOptions& options,
                                            const ProgressFn& progress) {
  const TriMesh& mesh = solver.mesh();
  const int n = mesh.num_vertices();
  if (count < 1 || count > n)
    throw InvalidInput("sampling: sample count " + std::to_string(count) + " not in [1, " +
                       std::to_string(n) + "]");
  if (options.first >= n)
    throw InvalidInput("sampling: first sample " + std::to_string(options.first) +
                       " out of range");
  FarthestPointSamples result;
  result.maps.resize(count, n);
  std::vector<double> d(n), mind(n, std::numeric_limits<double>::infinity());
  int first = options.first;
  if (first < 0) {
    // Farthest from the vertex nearest the centroid: independent of vertex order, and an
    // extremity (a limb tip) rather than a point in the middle of the shape.
    const Eigen::RowVector3d centroid = mesh.V().colwise().mean();
    int c = 0;
    (mesh.V().rowwise() - centroid).rowwise().squaredNorm().minCoeff(&c);
    solver.distances_from({c}, d.data());
    first = static_cast<int>(std::max_element(d.begin(), d.end(), [](double a, double b) {
                               return (std::isfinite(a) ? a : -1) < (std::isfinite(b) ? b : -1);
                             }) - d.begin());
  }
  // The selection reads each new sample's distances only where they can lower the running
  // minimum, within the current covering radius: the march stops there (the values it accepts
  // are those of a full march). The full maps, rows of `maps`, are then computed in parallel,
  // so the M by M matrix and the covering radius are exact for the same discrete metric used
  // everywhere else (bench_geodesic, michael0: 37 -> 27 ms at M = 64, 145 -> 91 ms at 256).
  FastMarchingOptions near;
  int next = first;
  for (int k = 0; k < count; ++k) {
    result.samples.push_back(next);
    result.insertion_radii.push_back(k == 0 ? std::numeric_limits<double>::infinity() : mind[next]);
    near.stop_radius = result.insertion_radii.back();  // farther, d >= mind everywhere
    solver.distances_from({next}, d.data(), near);
    for (int v = 0; v < n; ++v) mind[v] = std::min(mind[v], d[v]);
    if (k == 0)
      for (int v = 0; v < n; ++v) result.maps(0, v) = static_cast<float>(d[v]);
    double best = -1;
    next = -1;
    for (int v = 0; v < n; ++v)
      if (mind[v] > best) {  // ties go to the lowest index: deterministic
        best = mind[v];
        next = v;
      }
    result.covering_radius = best;
    report_progress(progress, "farthest-point sampling", 0.5 * (k + 1) / count);
  }
#pragma omp parallel
  {
    std::vector<double> full(n);
#pragma omp for schedule(dynamic, 1)
    for (int k = 1; k < count; ++k) {
      solver.distances_from({result.samples[k]}, full.data());
      for (int v = 0; v < n; ++v) result.maps(k, v) = static_cast<float>(full[v]);
    }
  }
  report_progress(progress, "farthest-point sampling", 1);
  if (count == n) {
    // Every vertex a sample: no vertex is off one, but the surface between them is. Half the
    // longest edge bounds that from below, and keeps what R scales (ε, δ, the area
    // asymmetry's radius) from collapsing to 0 on a coarse mesh (an icosahedron's 12 vertices).
    result.covering_radius = 0.5 * mesh.edge_lengths().maxCoeff();
  }
  result.D.resize(count, count);
  for (int i = 0; i < count; ++i)
    for (int j = 0; j < count; ++j) result.D(i, j) = result.maps(i, result.samples[j]);
  // Symmetrise: fast marching is not exactly symmetric (d(a,b) vs d(b,a) differ at first order).
  result.D = 0.5 * (result.D + result.D.transpose()).eval();
  if (!options.with_distance_maps) result.maps.resize(0, 0);
  return result;
}

}  // namespace isosym
