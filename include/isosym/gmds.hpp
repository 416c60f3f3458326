// SPDX-License-Identifier: MPL-2.0
// Generalized MDS refinement of a self-map (paper Sec. 6.3, Eq. 29; weighted form Eq. 30):
// images of the samples move on the surface to minimise the stress between the sample
// distances d_ij and the interpolated distances of their images.
#pragma once

#include "isosym/geodesic.hpp"

#include <Eigen/Core>

#include <functional>
#include <vector>

namespace isosym {

struct GmdsOptions {
  int max_iterations = 30;
  double tolerance = 1e-5;  ///< stop when the relative stress decrease is below this
  /// Largest multiple of the majorisation step tried (the step grows ×1.5 after each success
  /// up to this, halves on failure). Above 1 it over-relaxes: the step, exact for Euclidean
  /// distances, is short on a curved surface (cone3's turns: mean distortion after 30 steps
  /// 0.0049 at 1, 0.00043 at 4).
  double max_step_scale = 1.0;
  /// Called after each step that lowered the stress, with the images and the steps taken so
  /// far; returning false ends the refinement there, as if converged (empty: never).
  std::function<bool(const std::vector<SurfacePoint>& images, int iterations)> keep_going;
};

struct GmdsResult {
  std::vector<SurfacePoint> images;
  std::vector<double> stress;  ///< per iteration, starting with the initial stress
  int iterations = 0;
};

/// Minimises Σ_{i<j} w_ij (d_ij - d_X(x'_i, x'_j))² (L2 stress, as the paper's experiments) over
/// surface points x'_i. Each iteration takes a majorisation-style step per point (the gradient
/// divided by 2 Σ_j w_ij, exact for a Euclidean distance), walks it across faces by unfolding,
/// and backtracks until the stress decreases, so the stress is monotone.
/// \param[in] D        M by M target distances d_ij
/// \param[in] weights  M by M weights w_ij (empty: all ones; Eq. 30 uses u_i u_j)
/// \param[in] images   initial images
GmdsResult refine_gmds(DistanceMapCache& cache, const Eigen::MatrixXd& D,
                       const std::vector<SurfacePoint>& images, const Eigen::MatrixXd& weights = {},
                       const GmdsOptions& options = {});

/// Stress weights exp(-(d_ij / σ)²) (σ absolute); empty (all ones) when σ <= 0.
Eigen::MatrixXd gaussian_stress_weights(const Eigen::MatrixXd& D, double sigma);
/// Mean of |d_X(x'_i, x'_j) - d_ij| over the pairs i < j (Eq. 8, mean form) from the
/// interpolated distances; prefetches the images' corners.
double mean_image_distortion(DistanceMapCache& cache, const Eigen::MatrixXd& D,
                             const std::vector<SurfacePoint>& images);
/// Walks a surface point along a tangent displacement (3-D vector in the point's face plane),
/// crossing edges by unfolding into the neighbouring face; stops at a boundary.
SurfacePoint walk_on_surface(const TriMesh& mesh, const SurfacePoint& start,
                             const Eigen::Vector3d& displacement);

/// The surface point at vertex v (a face containing it, with barycentric weight 1 there).
SurfacePoint vertex_point(const TriMesh& mesh, int v);
/// 3-D position of a surface point.
Eigen::Vector3d point_position(const TriMesh& mesh, const SurfacePoint& p);
/// The corner of p's face with the largest barycentric weight.
int nearest_corner(const TriMesh& mesh, const SurfacePoint& p);

}  // namespace isosym
