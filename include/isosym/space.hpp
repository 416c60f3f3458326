// SPDX-License-Identifier: MPL-2.0
// The space of self-maps Π(X) (paper Sec. 3, 7.3, Figs. 13-17): many candidate maps, the
// metric d_Π between them (Eq. 13), a SMACOF embedding into R² or R³, each map's distortion,
// and single-linkage clusters of the low-distortion maps, matched to the detected symmetries.
#pragma once

#include "isosym/common.hpp"
#include "isosym/embedding.hpp"
#include "isosym/mesh.hpp"

#include <Eigen/Core>

#include <map>
#include <string>
#include <vector>

namespace isosym {

struct SymmetrySpaceOptions {
  /// M, farthest-point samples on which maps are compared: every map is an M-tuple of sample
  /// indices (π of Sec. 6.1), so d_Π and the distortion are table look-ups in the M×M matrix.
  int samples = 64;
  /// ε bounding the branch-and-bound candidates, in units of the covering radius R (larger
  /// than detection's 2.5 R, so the space shows non-symmetries too); see `epsilon`.
  double epsilon_factor = 5.0;
  double epsilon = -1;        ///< the same bound in absolute units; used when >= 0
  double epsilon_relative = -1;  ///< the same as a fraction of the diameter (used if >= 0)
  int anchors = 10;           ///< branch-and-bound anchors (first FPS samples)
  int candidates = 12;        ///< candidate images per anchor, by descriptor similarity
  int max_candidates = 300;   ///< N, at most this many maps (points) in the space
  int perturbations = 6;      ///< perturbed copies of each known symmetry
  double perturbation_fraction = 0.4;  ///< the strongest perturbation moves this fraction of
                                       ///< the sample images to a neighbouring sample
  bool compositions = true;   ///< add s ∘ b for known symmetries s and candidates b: the
                              ///< landscape around the identity is repeated around each s
  std::string metric = "max"; ///< d_Π embedded: "max" (Eq. 13) or "mean" (over samples)
  int dim = 2;                ///< embedding dimension (2 or 3)
  /// Maps whose distortion (max over sample pairs, Eq. 8) is at most this × R are clustered;
  /// the known symmetries always are.
  double cluster_epsilon_factor = 3.0;
  /// Single-linkage radius δ on d_Π (mean form), in units of R.
  double delta_factor = 1.5;
  /// ε values (units of R) at which to count the clusters of the maps within ε (Fig. 14);
  /// empty: no sweep. The candidates are then drawn with ε = max(epsilon, largest value).
  std::vector<double> epsilon_sweep;
  unsigned seed = 0;          ///< perturbations and the SMACOF start
  int smacof_iterations = 300;
};

struct SpacePoint {
  std::vector<int> images;  ///< images[i] = sample index of π(x_i), i < M
  /// How the map was made: "symmetry" (a known symmetry, snapped to the samples),
  /// "composition", "perturbation" or "branch_and_bound".
  std::string source;
  int symmetry = -1;           ///< the known symmetry this point is (source "symmetry")
  double distortion_max = 0;   ///< Eq. 8 over sample pairs, absolute units
  double distortion_mean = 0;  ///< mean over sample pairs, absolute units
  int cluster = -1;            ///< cluster label; -1: distortion above the cluster bound
};

struct SpaceCluster {
  int symmetry = -1;       ///< known symmetry in (or within δ of) the cluster; -1 none
  int size = 0;            ///< number of maps
  int best_point = -1;     ///< the local minimum of distortion (Eq. 14)
  double distortion_min = 0;  ///< its max-form distortion, absolute
};

struct SpaceSweepPoint {
  double epsilon = 0;         ///< absolute
  int points = 0;             ///< maps with distortion <= ε
  int clusters = 0;           ///< their single-linkage clusters at δ
  int symmetry_clusters = 0;  ///< clusters holding a known symmetry
};

struct SymmetrySpace {
  std::vector<int> samples;          ///< M vertex indices
  Eigen::MatrixXd sample_distances;  ///< M by M
  double covering_radius = 0, diameter = 0;
  double epsilon = 0, cluster_epsilon = 0, delta = 0;  ///< absolute
  std::vector<SpacePoint> points;
  Eigen::MatrixXd d_max;   ///< N by N, d_Π of Eq. 13 over the samples
  Eigen::MatrixXd d_mean;  ///< N by N, mean over the samples of d(f(x_i), g(x_i))
  Eigen::MatrixXd X;       ///< N by dim, SMACOF embedding of the chosen d_Π
  double stress = 0, normalized_stress = 0;
  std::vector<SpaceCluster> clusters;
  int symmetry_clusters = 0;  ///< clusters holding a known symmetry
  std::vector<SpaceSweepPoint> sweep;
  int coarse_candidates = 0;  ///< branch-and-bound anchor maps before de-duplication
  std::map<std::string, double> timings_s;
};

/// Samples the space of self-maps around and between the `known` symmetries (dense maps,
/// e.g. SymmetryResult::symmetries[k].map; identity first, may be empty), embeds it with
/// SMACOF and clusters it.
/// \param[in] known  K dense maps, each #V vertex indices
/// \throws InvalidInput when the mesh is not connected, a map has the wrong size or an index
///   out of range, or dim is not 2 or 3.
SymmetrySpace symmetry_space(const TriMesh& mesh, const std::vector<std::vector<int>>& known,
                             const SymmetrySpaceOptions& options = {},
                             const ProgressFn& progress = {});

/// d_Π between two maps given as M-tuples of sample indices (Eq. 13): the max over samples of
/// D(f_i, g_i), or with `mean` its mean.
double map_distance(const std::vector<int>& f, const std::vector<int>& g, const Eigen::MatrixXd& D,
                    bool mean = false);

/// Single-linkage clusters: points i, j with d(i, j) <= radius that are both active share a
/// label. Labels 0, 1, ... in order of each cluster's first point; -1 for inactive points.
std::vector<int> single_linkage(const Eigen::MatrixXd& d, const std::vector<char>& active,
                                double radius);

/// True when the 2-D points go once around their centroid as a closed curve: sorted by angle
/// around the centroid, every angular gap is below `max_gap` (radians), and consecutive
/// points are close in the metric `d` (each step at most `max_step_ratio` times the median
/// distance of all pairs, except at most `max_long_steps` of the steps: maps that differ from
/// their neighbours in one or two samples, which the max form of d_Π weighs fully, swap places
/// in angle). Used to check a continuous symmetry family (torus knot, Fig. 16).
bool is_closed_curve(const Eigen::MatrixXd& X2, const Eigen::MatrixXd& d, double max_gap = 1.0,
                     double max_step_ratio = 0.5, double max_long_steps = 0.05);

}  // namespace isosym
