// SPDX-License-Identifier: MPL-2.0
// One symmetry's asymmetry figures, for tables over many shapes.
#include "isosym/sampling.hpp"
#include "isosym/symmetry.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace isosym {

AreaAsymmetryFigures area_asymmetry_figures(const TriMesh& mesh, const Eigen::VectorXd& area_asymmetry) {
  const int n = mesh.num_vertices();
  if (area_asymmetry.size() != n)
    throw InvalidInput("area_asymmetry_figures: " + std::to_string(area_asymmetry.size()) + " values for " +
                       std::to_string(n) + " vertices");
  AreaAsymmetryFigures f;
  f.mean_abs = mesh.vertex_areas().dot(area_asymmetry.cwiseAbs()) / mesh.total_area();
  Eigen::Index hi = 0, lo = 0;
  f.max = area_asymmetry.maxCoeff(&hi);
  f.min = area_asymmetry.minCoeff(&lo);
  f.max_vertex = static_cast<int>(hi);
  f.min_vertex = static_cast<int>(lo);
  std::vector<double> magnitude(area_asymmetry.data(), area_asymmetry.data() + n);
  for (double& x : magnitude) x = std::abs(x);
  const size_t at = static_cast<size_t>(0.95 * (n - 1));
  std::nth_element(magnitude.begin(), magnitude.begin() + at, magnitude.end());
  f.abs_p95 = magnitude[at];
  return f;
}

AsymmetrySummary summarize_asymmetry(const GeodesicSolver& solver, const SymmetryResult& result, int k,
                                     const Eigen::VectorXd& area_asymmetry,
                                     const RigidSymmetryOptions& rigid_options) {
  const TriMesh& mesh = solver.mesh();
  const int n = mesh.num_vertices();
  if (k < 0 || k >= static_cast<int>(result.symmetries.size()))
    throw InvalidInput("summarize_asymmetry: no symmetry " + std::to_string(k));
  const Symmetry& s = result.symmetries[k];
  if (area_asymmetry.size() != n || s.local_asymmetry.size() != n || static_cast<int>(s.map.size()) != n)
    throw InvalidInput("summarize_asymmetry: per-vertex values do not fit the mesh of " + std::to_string(n) +
                       " vertices");
  const double D = result.diameter > 0 ? result.diameter : 1.0;
  const Eigen::VectorXd a = mesh.vertex_areas() / mesh.total_area();
  AsymmetrySummary out;
  out.symmetry = k;
  out.kind = s.kind;
  out.distortion_mean = s.distortion_mean / D;
  out.global_asymmetry = s.global_asymmetry / D;
  out.local_asymmetry_mean = a.dot(s.local_asymmetry) / D;
  out.area = area_asymmetry_figures(mesh, area_asymmetry);
  const RigidSymmetryFit rigid =
      fit_rigid_symmetry(mesh, s.map, s.orientation_reversing, s.orientation_reversing && s.order == 2, rigid_options);
  out.rigid_rms = rigid.rms / D;
  out.rigid_max = rigid.max / D;
  out.surface_rms = rigid.surface_rms / D;
  out.surface_max = rigid.surface_max / D;
  if (s.kind == "reflection") {
    std::vector<int> samples = result.samples;
    MatrixXfR maps = result.sample_maps;
    if (samples.empty() || maps.rows() != static_cast<Eigen::Index>(samples.size()) || maps.cols() != n) {
      const FarthestPointSamples fps = farthest_point_samples(solver, std::min(128, n));
      samples = fps.samples;
      maps = fps.maps;
    }
    const FixedCurve curve = reflection_fixed_curve(mesh, samples, maps, s.map);
    const double both = curve.area_positive + curve.area_negative;
    if (both > 0) out.halves_imbalance = std::abs(curve.area_positive - curve.area_negative) / both;
  }
  return out;
}

}  // namespace isosym
