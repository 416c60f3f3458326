// SPDX-License-Identifier: MPL-2.0
// Full intrinsic symmetry detection (paper Sec. 6.1-6.5): descriptors, branch and bound,
// GMDS refinement, dense maps, completion by composition, classification, asymmetry.
#pragma once

#include "isosym/common.hpp"
#include "isosym/geodesic.hpp"
#include "isosym/group.hpp"
#include "isosym/mesh.hpp"

#include <array>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace isosym {

/// Landmark pairs the symmetries sought must respect (guided detection). A user who knows which
/// points correspond (the corners of the eyes in a face study, the hands of a figure) can say
/// so when the least distorted self-maps are not the ones meant: SHREC'07 human 9's least
/// distorted maps turn it half round or swap its legs, its mirror ranks behind them.
struct SymmetryGuide {
  /// Vertex pairs (a, b); (a, a) names a point the symmetry keeps in place (the mid-line).
  std::vector<std::array<int, 2>> pairs;
  /// true: each pair is exchanged, T(a) ≈ b and T(b) ≈ a (a reflection's or half turn's pairs);
  /// false: T(a) ≈ b only (a rotation of higher order).
  bool exchange = true;
  /// A map respects the guide when every such image lies within this geodesic distance of its
  /// partner, as a fraction of the diameter (the 0.05 of SHREC'07's landmark evaluation).
  double tolerance = 0.05;
  bool empty() const { return pairs.empty(); }
};

/// The guide's constraints as directed (source, target) vertex pairs: both directions of each
/// pair when it is exchanged, once for (a, a).
std::vector<std::array<int, 2>> guide_constraints(const SymmetryGuide& guide);
/// \throws InvalidInput when a vertex is out of range or the tolerance is not positive.
void check_symmetry_guide(const SymmetryGuide& guide, int num_vertices);
/// The guide carried to another mesh of the same shape (a simplified copy): each vertex to the
/// nearest vertex of `to` by position.
SymmetryGuide guide_on(const SymmetryGuide& guide, const TriMesh& from, const TriMesh& to);

struct SymmetryOptions {
  /// Optional log of each stage's sizes and decisions (one line per call); silent if empty.
  std::function<void(const std::string&)> log;
  int samples = 128;           ///< M, farthest-point samples (the paper: 64-256)
  int anchors = 12;            ///< first FPS samples searched by branch and bound
  int candidates = 16;         ///< k, candidate images per anchor (by descriptor similarity)
  double epsilon = -1;         ///< B&B distortion bound, absolute units; < 0: see below
  double epsilon_relative = -1;  ///< the same as a fraction of the diameter (used if >= 0)
  double epsilon_factor = 2.5; ///< ε = factor × covering radius R (an exact symmetry maps a
                               ///< sample to within R of a sample, so 2R is the honest floor)
  /// When nothing but the identity is found with ε from epsilon_factor, the search runs once
  /// more at this factor (<= epsilon_factor: never). Legs of unequal length put a symmetry's
  /// pair distortions above 2.5 R: SHREC'07 octopus 124 finds nothing at 2.5 R, its half turn
  /// at 3 R, and at 3.5 R also its reflection s5 (0.0111 of the diameter, 1.6 times the half
  /// turn's). Only shapes that would read C1 pay for it.
  double epsilon_retry_factor = 3.5;
  /// In that retry, maps up to this multiple of the best are accepted (accept_relative if
  /// larger): a shape with nothing within 2.5 R is far from isometric, and its symmetries'
  /// distortions spread further (octopus 124: C2 -> C2xC2). The retry has no fallback above
  /// accept_cap: with one, a bumpy sphere with no symmetry reads C2 at 3.5 R. Applied to every
  /// search, 1.7 costs SHREC'07 table 143 at 20k two of its four elements (a map carried back
  /// from the 5k copy then passes the transfer's guard).
  double retry_accept_relative = 1.7;
  double delta_factor = 1.5;   ///< δ for "same map" (d_Π, mean form) = factor × R
  int max_symmetries = 32;     ///< cap on reported symmetries (identity included)
  unsigned seed = 0;           ///< for every randomised step
  bool refine = true;          ///< GMDS refinement of sample images (Sec. 6.3)
  int gmds_iterations = 30;
  int gmds_probe_iterations = 6;  ///< GMDS steps before a candidate may be rejected
  /// Each kept symmetry (after completion) gets up to this many more GMDS steps, over-relaxed
  /// (GmdsOptions::max_step_scale = gmds_settle_step_scale), stopping when a step lowers the
  /// stress by less than gmds_settle_tolerance (relative); 0: none. The search's 30 steps
  /// leave a near-continuous symmetry far from converged (cone3 Loop-subdivided to 6k
  /// vertices: its turns at 0.0049 and 0.0054 of the diameter, polished d_C 0.012 and 0.007
  /// against the exact turns; settled 0.00017 and 0.00014, d_C 0 and 0). Only kept maps pay
  /// (michael0: 0.1 s); the search keeps its plain steps, whose candidates and acceptance
  /// the tables were measured with.
  int gmds_settle_iterations = 30;
  double gmds_settle_tolerance = 1e-4;
  double gmds_settle_step_scale = 4.0;
  bool complete = true;        ///< group completion by composition (Sec. 6.5)
  /// After settling, a kept map more distorted than reseed_factor × the median of the kept
  /// maps is re-seeded from the composition of two maps at most that median, settled again,
  /// and kept if less distorted: a GMDS local minimum (three of the pentapus's turns and
  /// reflections settled at 0.0007-0.0012 of the diameter, the other six at 0.0002); 0: never.
  double reseed_factor = 3.0;
  /// When the kept maps' table is no group because two maps stand for one symmetry (each
  /// product lands near both), keep the largest subset that is a group if it is the only one
  /// whose products all land within δ of their match (most_consistent_group); where several
  /// are, all maps stay and the polish's rules choose. Not for a continuous family. Octopus 124 kept two maps of each of two elements (6 maps, "inconsistent"); one
  /// of each pair swaps two legs of unequal length the wrong way (0.074-0.078 of the diameter
  /// from its element at the landmarks), and the pairs' products miss by up to 0.073, against
  /// 0.009 for the other four, which read C2xC2 with all 4 elements the shape supports.
  bool consistent_group = true;
  int histogram_bins = 64;     ///< descriptor bins
  int dense_neighbors = 0;     ///< samples used to place each vertex's image; 0 = all M
  double gmds_weight_sigma = 0.5;  ///< GMDS stress weights exp(-(d_ij/σ)²), σ as a fraction
                                   ///< of the diameter; <= 0: unweighted L2 stress
  /// A refined map is a symmetry when its mean distortion over sample pairs is at most
  /// min(accept_cap, max(accept_distortion, accept_relative × best)), all as fractions of the
  /// diameter, best = the least distortion among the refined candidates. Measured on the
  /// TOSCA shapes: true reflections 0.0007-0.011 (victoria1), spurious local minima (half
  /// reflections, limb swaps) 2.7-15 times the true one's, and from 0.010 up.
  double accept_distortion = 0.006;
  double accept_relative = 1.3;
  double accept_cap = 0.012;
  /// When no refined map is under accept_cap, one refined above it is accepted alone if it is
  /// at most this (<= accept_cap: never): the one whose dense map tears fewest edges
  /// (Symmetry::seam_edges), then the least distorted. Poses far from isometric have their
  /// reflection there (TOSCA gorilla_02: 0.0155; cat2: 0.0141 with no torn edge, where a fold
  /// of both front legs onto themselves scores 0.0123 with 6); what is no symmetry is left to
  /// the group rule below and the polish's tear and group rules.
  double accept_fallback_cap = 0.016;
  /// A refined map that keeps more than this fraction of the area in place (Symmetry::fixed_patch)
  /// is rejected as piecewise, whatever its distortion (> 1: never). Measured at 5k vertices:
  /// the TOSCA/FAUST reflections and the SHREC'07 octopi's and tables' symmetries at most 0.027
  /// (cat2); the generated humanoid without a foot 0.10-0.11 (its reflection keeps the
  /// partnerless leg in place); the identity with SHREC'07 human 9's legs swapped 0.32-0.37.
  double max_fixed_patch = 0.25;
  /// A dense map's vertices whose image strays from their ring's images by more than this many
  /// mean edges are mended (mend_isolated_images; <= 0: never).
  double isolated_image_jump = 3.0;
  /// A candidate whose mean distortion is above probe_factor × accept_cap after
  /// gmds_probe_iterations is dropped without full refinement.
  double probe_factor = 1.5;
  /// The probe stops after probe_early_iterations steps, the candidate rejected, when its mean
  /// distortion is then above probe_early_factor × the probe's limit (probe_factor ×
  /// accept_cap); probe_early_iterations <= 0: never. Over the 31 dataset shapes, no candidate
  /// that passed the probe was above 1.116 × the limit after 2 steps, and 52 of the 106 it
  /// rejected were above 1.25 (cat2: 3 stopped, a fourth then refused as near one of them;
  /// 2407 -> 2053 distance maps).
  int probe_early_iterations = 2;
  double probe_early_factor = 1.25;
  /// At that same step, a candidate whose images already pass the full probe's copy test (its
  /// d_Π to a map found) is dropped there as a copy. Of the 25 such candidates of the 31
  /// dataset shapes, 22 were copies after the whole probe and 3 rejected by it (dog1): none
  /// went on to be refined. The same maps on all 31; 51726 -> 50892 distance maps (cat1 2550
  /// -> 2390, dog1 1883 -> 1514).
  bool probe_early_copies = true;
  /// While no fallback can be taken (a map under accept_cap found, or in the completion), a
  /// candidate above probe_refine_factor × accept_cap after the probe is measured as it is,
  /// not refined further: it would end above the cap. Over the 31 dataset shapes every
  /// candidate that ended under the cap was at most 1.07 × accept_cap after the probe, while
  /// those that ended above it reached 1.49 (<= 0: always refined).
  double probe_refine_factor = 1.2;
  int max_refined = 32;        ///< at most this many candidates of the search go through GMDS
  /// Compositions refined by completion, a budget of their own: the search can spend all of
  /// max_refined on one shape's many copies and near-copies (cone3: 32 before completion ran,
  /// so its 120° rotation, the square of the 240° one it found, was never added).
  int max_completion_refined = 32;
  int max_rejections = 12;      ///< stop refining coarse candidates after this many rejected in a
                               ///< row (they come best first; completion finds the rest)
  int max_finite_order = 12;   ///< an element of higher order means a continuous family
  /// A coarse map whose sample images lie within R of a kept or refined map's images at at
  /// least this fraction of the samples is a copy of it and is skipped without a probe (<= 0:
  /// never). Coarse images snap to samples, so a copy lies about R/2 off everywhere (its mean
  /// d_Π above the 0.25 δ near-copy rule). Over the 5k TOSCA/FAUST and SHREC'07 shapes, maps
  /// that passed the probe as distinct agreed with an earlier one at 0.88 of the samples at
  /// most (a limb mapped differently), copies at 0.73-1.00 (table 142: copies 0.96-1.00, its
  /// other symmetries 0.01-0.03). Skipped copies are no rejections,
  /// so the search reaches symmetries that rank behind many copies of another (142's second
  /// reflection and its rotation came after 17 and 27 copies of its first).
  double copy_agreement = 0.9;
  /// A coarse map (not skipped by copy_agreement) whose sample images lie within
  /// near_copy_radius_factor × R of a kept map's (not the identity's) or a refined one's at
  /// at least near_copy_agreement of the samples is refused unprobed as a copy of it (<= 0:
  /// never). It counts as refused, as the probe's copies do (but leaves no probed images behind for the near-copy test, so the
  /// search may end a little sooner: cone3 after 23 candidates, not 32). With every coarse map probed
  /// (copy_agreement 0) over the 5k TOSCA/FAUST, SHREC'07 and cone shapes, 221 of the 237 the
  /// probe found to be copies agreed at >= 0.95 within 2 R, and no map the probe kept apart
  /// above 0.883 (none of the probe's rejections above 0.844). michael0: 12 probes and 546
  /// vertex distance maps saved; every row of eval-dataset unchanged.
  double near_copy_agreement = 0.95;
  double near_copy_radius_factor = 2.0;
  /// A probed map within above_cap_copy_radius × δ (d_Π, Eq. 14) of a map already refined to
  /// above accept_cap is a copy of it: its full refinement is skipped, and it counts as
  /// refused (<= 0: never); unless that map's distortion lies within above_cap_copy_margin ×
  /// the diameter of accept_cap or, while a fallback may be taken, of accept_fallback_cap:
  /// copies end up to 0.0002 of the diameter apart, which can cross a cap (gorilla_02 at 8000
  /// vertices: 0.01601 and its copy 0.01581, about the 0.016 fallback cap).
  double above_cap_copy_radius = 0.3;
  double above_cap_copy_margin = 0.0005;
  /// A coarse map whose sample images lie within near_copy_radius_factor × R of those of a map
  /// refined to above accept_cap (one whose copies above_cap_copy_radius skips) at at least
  /// this fraction of the samples is refused unprobed as its copy (<= 0: never). Stricter than
  /// near_copy_agreement: a reflection and its half-reflections lie closer together than two
  /// symmetries do. With the rule off, over the 5k TOSCA/FAUST, gorilla, SHREC'07 and cone
  /// shapes, of the 43 maps the probe found to be copies while such a map was there, 29 agreed
  /// with it at >= 0.98; the maps the probe let through as distinct agreed at 0.930 at most
  /// (4 of the 65 it rejected at >= 0.98: refused either way). Every map found is unchanged;
  /// 1.6% fewer vertex distance maps (TOSCA cat2 2551 -> 2407, david1 2109 -> 2059, FAUST
  /// tr_reg_000 1823 -> 1609).
  double above_cap_near_copy_agreement = 0.98;
  /// Coarse maps are refined best first by their mean distortion over sample pairs less a
  /// tolerance of rank_tolerance_factor × R per pair (mean_excess_distortion). Sample images
  /// snap to samples, so a true symmetry errs by about R on every pair while a near-identity
  /// (the identity with two legs swapped) is exact on most pairs; without the tolerance such
  /// maps come first (TOSCA dog0's 20k-vertex copy: its reflection ranked 162nd of 286).
  double rank_tolerance_factor = 1.0;
  /// Guided detection (empty: none): only maps that respect the guide are refined and kept.
  /// The branch and bound takes each anchor's candidate images first among the samples whose
  /// distances to the guide's targets match the anchor's to its sources (to within ε), and the
  /// coarse maps are checked before the local-minimum filter (a map near the guided one may be
  /// less distorted and would hide it), at the guide's tolerance plus 2 R (a coarse image
  /// snaps to a sample, and the source to its nearest sample).
  SymmetryGuide guide;
};

struct Symmetry {
  std::string kind = "identity";  ///< "identity" | "reflection" | "rotation" | "other"
  int order = 1;
  bool orientation_reversing = false;
  std::vector<int> map;                     ///< dense: map[v] = image vertex of v
  std::vector<SurfacePoint> sample_images;  ///< refined images of the M samples
  double distortion_max = 0;                ///< Eq. 8 over sample pairs, absolute units
  double distortion_mean = 0;
  Eigen::VectorXd local_asymmetry;          ///< per vertex, absolute units (see local_asymmetry())
  double global_asymmetry = 0;              ///< Sec. 2.5: max over vertices and samples
  int seam_edges = 0;                       ///< map_seam_edges(mesh, map); measure_symmetries: at MapMeasureOptions::seam_jump
  /// map_fixed_patch_fraction(mesh, sample_maps, map, R / 2): the area the map keeps in place
  double fixed_patch = 0;
  /// With a guide (SymmetryOptions::guide): the largest and mean geodesic error of its
  /// constraints, d(map[a], b), absolute units; -1 without one.
  double guide_error_max = -1;
  double guide_error_mean = -1;
};

struct SymmetryResult {
  std::vector<Symmetry> symmetries;  ///< identity first
  GroupStructure group;
  std::vector<int> samples;
  Eigen::MatrixXd sample_distances;  ///< M by M
  MatrixXfR sample_maps;             ///< M by #V distance maps of the samples (may be empty)
  double covering_radius = 0;
  double diameter = 0;
  double epsilon = 0;                ///< absolute
  double delta = 0;                  ///< absolute
  double accept_distortion = 0;      ///< the acceptance threshold used, absolute
  int coarse_candidates = 0;         ///< B&B solutions before local-minimum filtering
  int refined_candidates = 0;        ///< coarse maps refined by GMDS
  int detected_on_vertices = 0;      ///< vertices of the simplified mesh the maps were found on; 0: the mesh itself
  /// Results the user should know about though nothing failed (one line each), e.g. a map
  /// found on the simplified copy and dropped because it carried back as junk.
  std::vector<std::string> warnings;
  std::map<std::string, double> timings_s;
};

/// A coarse map on the M samples (paper Sec. 6.1: π as an M-tuple of sample indices).
struct CoarseMap {
  std::vector<int> images;  ///< images[i] = sample index of π(x_i)
  double distortion = 0;    ///< max |d_ij - d_π(i)π(j)| over the pairs used
  double mean_distortion = 0;  ///< mean of the same (set once all samples are assigned)
};

struct BranchAndBoundOptions {
  int anchors = 12;             ///< the first FPS samples (far apart: they constrain most)
  int candidates = 16;          ///< k images tried per anchor, by descriptor similarity
  int branch_depth = 4;         ///< anchors branched on exhaustively; the rest placed greedily
  double epsilon = 0;           ///< absolute distortion bound
  /// Beyond branch_depth the anchors are placed greedily among their descriptor candidates;
  /// when that dead-ends, a second try (if completion_any_sample) takes any sample and
  /// backtracks over the completion_beam least distorting choices per anchor, at most
  /// completion_nodes placements per branched prefix.
  bool completion_any_sample = true;
  int completion_beam = 2;
  size_t completion_nodes = 64;
  size_t max_solutions = 20000; ///< stop collecting beyond this
  size_t max_nodes = 4000000;   ///< stop searching beyond this
};

/// Branch and bound over anchor assignments (Sec. 6.2): a partial assignment whose distortion
/// exceeds ε is cut, since distortion only grows as samples are added. Returns full anchor
/// assignments (images of samples 0..anchors-1; other entries -1), best first.
std::vector<CoarseMap> branch_and_bound(const Eigen::MatrixXd& D,
                                        const Eigen::MatrixXd& descriptor_distances,
                                        const BranchAndBoundOptions& options);

/// Keeps local minima of distortion (Eq. 14): a map is dropped when a better one lies within
/// `radius` of it in d_Π over the assigned samples.
std::vector<CoarseMap> local_minima(std::vector<CoarseMap> maps, const Eigen::MatrixXd& D,
                                    double radius);

/// Mean over sample pairs of max(0, |D(i,j) - D(π_i, π_j)| - tolerance), the ranking key of
/// coarse maps (see SymmetryOptions::rank_tolerance_factor); every image must be set.
double mean_excess_distortion(const CoarseMap& map, const Eigen::MatrixXd& D, double tolerance);

/// Extends an anchor assignment to all M samples: each other sample takes the image that
/// minimises its distortion against the anchors, then every image is re-chosen against all
/// samples (a few sweeps).
CoarseMap extend_to_all_samples(const CoarseMap& anchors_only, const Eigen::MatrixXd& D,
                                int num_anchors);

/// Finds the approximate intrinsic symmetries of a mesh and classifies their group.
SymmetryResult detect_symmetries(const TriMesh& mesh, const SymmetryOptions& options = {},
                                 const ProgressFn& progress = {});
/// The same with the caller's cache of vertex distance maps (its solver built on this very
/// mesh object): the 1000–2600 maps the detection computes stay in it for a later stage that
/// needs many of the same (refine_symmetries_spectrally's sample images are mostly corners of
/// the refined images: about 3 of 4 on TOSCA). The result does not depend on what it holds.
/// \throws InvalidInput when the cache's solver is on another mesh.
SymmetryResult detect_symmetries(const TriMesh& mesh, DistanceMapCache& cache, const SymmetryOptions& options = {},
                                 const ProgressFn& progress = {});

/// Each map's error at each of the guide's constraints (guide_constraints order): the geodesic
/// distance d(map[a], b) on `solver`'s mesh, absolute units.
/// \throws InvalidInput as check_symmetry_guide, or when a map has not #V entries in range.
std::vector<std::vector<double>> guide_errors(const GeodesicSolver& solver, const SymmetryGuide& guide,
                                              const std::vector<std::vector<int>>& maps);
/// Sets every symmetry's guide_error_max and guide_error_mean from its dense map (guide_errors);
/// with an empty guide, sets them to -1.
void measure_guide_errors(const GeodesicSolver& solver, const SymmetryGuide& guide, SymmetryResult& result);

/// Sets each symmetry's order (from result.group.element_orders) and kind: the first is the
/// identity; orientation-reversing maps of order 2 are reflections, other reversing ones
/// "other"; orientation-preserving ones rotations.
void label_symmetry_kinds(SymmetryResult& result);

/// Interpolated distance maps of surface points: row i = d(images[i], ·) (#images by #V).
MatrixXfR image_maps(DistanceMapCache& cache, const std::vector<SurfacePoint>& images);

/// Dense map from sample images (SPEC §5): g(v) is the vertex whose distances to the images
/// best match v's distances to its K nearest samples (least squares), searched in the annulus
/// of width ± margin around v's nearest sample's image (widened while empty; infinite: every
/// vertex). sample_maps: M by #V; K <= 0 or K >= M: all M samples.
std::vector<int> dense_map(const MatrixXfR& sample_maps, const MatrixXfR& image_maps, int K,
                           double margin);
/// The same for the listed vertices only: entry q is the image of vertices[q].
/// \throws InvalidInput when image_maps is not the size of sample_maps, there are no samples,
/// or a vertex is out of range.
std::vector<int> dense_map_at(const MatrixXfR& sample_maps, const MatrixXfR& image_maps, int K,
                              double margin, const std::vector<int>& vertices);

/// Local asymmetry (Sec. 2.5) of a dense map g at every vertex v, in mean form over the M
/// samples x_i: mean_i |d(v, x_i) - d(g(v), g(x_i))|. The paper's max over all points is
/// dominated by the farthest mismatched point: with one arm stretched, every vertex's max
/// pairs it with that arm's tip, so the max is nearly the same everywhere (generated humanoid,
/// arm 1.3×: 0.143 on the arms against 0.152 elsewhere), while the mean is highest at the
/// stretched arm's tip (0.018 on the arms against 0.004). `global` (may be null) receives
/// the paper's global asymmetry, max_v max_i of the same.
/// \param sample_maps  M by #V, row i = d(x_i, ·)
/// \param image_maps   M by #V, row i = d(g(x_i), ·)
/// \throws InvalidInput when the sizes disagree or an image is out of range.
Eigen::VectorXd local_asymmetry(const MatrixXfR& sample_maps, const MatrixXfR& image_maps,
                                const std::vector<int>& map, double* global = nullptr);

/// One labelled region of the surface under a self-map: the region its image mostly falls in,
/// and how the two compare (paired-region asymmetry: left arm against right arm, one half of a
/// face or an organ against the other).
struct RegionPair {
  int label = 0;
  int vertices = 0;
  double area = 0;            ///< the region's area, fraction of the total
  int partner = -1;           ///< the label most of the image carries (by area); -1: unlabelled
  double overlap = 0;         ///< fraction of the region's area whose image carries `partner`
  double partner_area = 0;    ///< the partner region's area, fraction of the total
  double area_ratio = 0;      ///< area / partner_area (> 1: this region is the larger)
  double asymmetry_mean = 0;  ///< area-weighted mean of the local asymmetry over the region
  /// Area-weighted mean of the signed area asymmetry (area_asymmetries) over the region:
  /// > 0 when the region is larger than its image; 0 without.
  double area_asymmetry_mean = 0;
  /// Area-weighted mean of the rigid fit's mirror distance (RigidSymmetryFit::mirror_distance)
  /// over the region, absolute units; 0 without.
  double mirror_distance_mean = 0;
  /// Area-weighted mean of the rigid fit's signed surface distance
  /// (RigidSymmetryFit::surface_distance) over the region, absolute units: > 0 when the region's
  /// mirror image reaches outside the surface, as a part larger than its partner does; 0 without.
  double surface_distance_mean = 0;
};
/// Every region (vertices sharing a non-negative label) paired with the region its image falls
/// in, by vertex areas. A vertex whose image is unlabelled counts for no partner.
/// \param labels  one per vertex, negative = unlabelled
/// \param local_asymmetry  per vertex (Symmetry::local_asymmetry), or empty (means reported 0)
/// \param area_asymmetry   per vertex (area_asymmetries), or empty (means reported 0)
/// \param mirror_distance  per vertex (RigidSymmetryFit::mirror_distance), or empty (0)
/// \param surface_distance per vertex (RigidSymmetryFit::surface_distance), or empty (0)
/// \throws InvalidInput when the sizes disagree or an image is out of range.
std::vector<RegionPair> region_asymmetry(const TriMesh& mesh, const std::vector<int>& map,
                                         const std::vector<int>& labels,
                                         const Eigen::VectorXd& local_asymmetry = {},
                                         const Eigen::VectorXd& area_asymmetry = {},
                                         const Eigen::VectorXd& mirror_distance = {},
                                         const Eigen::VectorXd& surface_distance = {});

/// Seeds closed under self-maps, for regions that pair: each seed's image under each map joins
/// the list (after the given seeds, which keep their order and so their labels) unless it lies
/// within `merge_radius` (geodesic) of a seed already there, as the mirror of a landmark the
/// user also gave does. With `maps` a group (e.g. SymmetryResult::symmetries), the seeds'
/// Voronoi cells then pair under every element.
/// \throws InvalidInput on a seed out of range or a map of the wrong size.
std::vector<int> seeds_closed_under(const GeodesicSolver& solver, const std::vector<int>& seeds,
                                    const std::vector<std::vector<int>>& maps, double merge_radius);

struct RigidSymmetryFit;  // below, with fit_rigid_symmetry

/// Where paired_regions gets its regions: a label per vertex, or landmarks whose geodesic
/// Voronoi cells are the regions (label k = the k-th seed), as detect --regions / --region-seeds.
struct PairedRegionsOptions {
  std::vector<int> labels;  ///< one per vertex, negative = unlabelled (or empty, with seeds)
  std::vector<int> seeds;   ///< landmark vertices (or empty, with labels)
  /// Close the seeds under the detected symmetries first (seeds_closed_under, merge radius the
  /// covering radius R), so that one-sided landmarks give cells that pair.
  bool pair_seeds = false;
};
struct PairedRegions {
  std::vector<int> seeds;   ///< the seeds used: the given ones, then the images added; empty with labels
  std::vector<int> labels;  ///< per vertex
  /// pairs[k]: region_asymmetry under symmetry k (SymmetryResult::symmetries order); the identity's is empty
  std::vector<std::vector<RegionPair>> pairs;
};
/// The paired-region report of a detection, as `isosym detect --regions / --region-seeds` writes
/// it: the labels (given or the seeds' Voronoi cells) and, per non-identity symmetry, every
/// region paired with the region its image falls in.
/// \throws InvalidInput when both or neither of labels and seeds are given, on pair_seeds without
///         seeds, or when labels, seeds or maps do not fit the mesh.
/// Checks options against a mesh of `num_vertices` as paired_regions does (callers check before
/// a detection, so that bad input fails fast).
/// \throws InvalidInput as paired_regions.
void check_paired_regions_options(const PairedRegionsOptions& options, int num_vertices);
/// \param area_asymmetry  per symmetry, as area_asymmetries returns it, or empty (means reported 0)
/// \param rigid           per symmetry, as fit_rigid_symmetries returns it, or empty (0)
PairedRegions paired_regions(const GeodesicSolver& solver, const SymmetryResult& result,
                             const PairedRegionsOptions& options,
                             const std::vector<Eigen::VectorXd>& area_asymmetry = {},
                             const std::vector<RigidSymmetryFit>& rigid = {});

/// Signed local area asymmetry (which side is the larger), the log-Jacobian of a left-right
/// map that morphometry uses: per vertex, the log of the area of a Gaussian neighbourhood over
/// the area of its image under the map. The local asymmetry above is unsigned; this says which
/// of a pair of parts is the larger and by how much (0.26 ≈ 30% more area).
struct AreaAsymmetryOptions {
  /// σ of the neighbourhoods, in units of the samples' covering radius R. Measured on the
  /// generated humanoid with its left arm stretched 1.3×: at 1 R the stretched arm reads +0.26
  /// on average, its partner −0.11 (peak at the stretched hand), while the reflections of
  /// TOSCA michael0, david0, cat0 and horse0 read |value| ≤ 0.09 at the 95th percentile; 2 R
  /// halves both.
  double radius_factor = 1.0;
};
/// log(area(N(v)) / area(g(N(v)))) per vertex, N(v) Gaussian-weighted at scale sigma (absolute)
/// around the samples: each sample's neighbourhood is compared with the image of its triangles
/// (signed areas about the image's normals, negated for an orientation-reversing map, so that
/// folds cancel), and the per-sample values are blended at each vertex with the same weights.
/// A vertex map snaps images to vertices and folds some triangles, so this has a bias shared
/// by a part and its image; area_asymmetries removes it.
/// \param sample_maps  M by #V, row i = d(x_i, ·)
/// \throws InvalidInput when the sizes disagree, an image is out of range or sigma <= 0.
Eigen::VectorXd log_area_ratio(const TriMesh& mesh, const MatrixXfR& sample_maps, const std::vector<int>& map,
                               bool orientation_reversing, double sigma);
/// The area asymmetry of every symmetry of a detection (index as result.symmetries; the
/// identity's is 0): A_k(v) = ½ [ℓ_k(v) − ℓ_k⁻¹(g_k(v))], ℓ the log_area_ratio and k⁻¹ the
/// inverse from the group (GroupStructure::inverse; k itself where there is none). The true log-Jacobian
/// of an isometry's inverse at g(v) is minus that at v; the bias of a snapped map is the same
/// on both sides, so the difference keeps the one and cancels the other. A > 0: the part
/// around v is the larger of the pair; A(g(v)) = −A(v) for a reflection. Uses the result's
/// sample maps when they fit the mesh (128 farthest-point samples otherwise).
std::vector<Eigen::VectorXd> area_asymmetries(const GeodesicSolver& solver, const SymmetryResult& result,
                                              const AreaAsymmetryOptions& options = {});

/// How a per-vertex signed area asymmetry runs: its extremes and typical size.
struct AreaAsymmetryFigures {
  double mean_abs = 0;  ///< area-weighted mean of |A|
  double abs_p95 = 0;   ///< 95th percentile of |A| over the vertices
  double max = 0, min = 0;
  int max_vertex = -1, min_vertex = -1;
};
/// \throws InvalidInput when there is not one value per vertex.
AreaAsymmetryFigures area_asymmetry_figures(const TriMesh& mesh, const Eigen::VectorXd& area_asymmetry);

/// Extrinsic (rigid) asymmetry, the classical measure of faces and organs (Procrustes
/// analysis of object symmetry, Mardia et al. 2000): the motion T of space that best carries
/// each vertex onto its partner under an intrinsic symmetry, and how far each partner lies from
/// where T puts the vertex. The intrinsic map supplies the correspondence, so no landmarks are
/// needed. On a posed body no rigid motion realises the symmetry and the distances measure the
/// pose (TOSCA michael1: RMS 0.019 of the diameter, david1 0.13; michael0 and david0, standing,
/// 0.0021 and 0.0006); the intrinsic measures above do not.
struct RigidSymmetryOptions {
  /// Point-to-surface steps after the first fit: each partner is moved to the closest point,
  /// within two rings of its vertex, to where T puts the vertex, and T fitted again. A vertex
  /// map rounds partners to vertices; without the steps the rounding reads as asymmetry
  /// (SHREC'07 cone 3's mirrors: 0.011 of the diameter at 0 steps, on a surface that is
  /// mirror-symmetric to 1e-6).
  int surface_steps = 3;
  /// Also measure each vertex's mirror image against the whole surface (surface_distance):
  /// an AABB tree over the faces, a few ms at 5k vertices.
  bool surface_distance = true;
};
struct RigidSymmetryFit {
  Eigen::Matrix3d linear = Eigen::Matrix3d::Identity();  ///< orthogonal; det −1 reverses orientation
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();  ///< T(x) = linear x + translation
  bool plane = false;                                     ///< T is the mirror through a plane
  Eigen::Vector3d plane_normal = Eigen::Vector3d::Zero(); ///< unit; largest component positive
  double plane_offset = 0;                                ///< the plane is plane_normal · x = offset
  Eigen::MatrixXd partners;  ///< #V by 3: each vertex's partner (x_{g(v)}, moved by the surface steps)
  /// Per vertex |T(x_v) − partner_v|, absolute units: 0 where the shape is mirror-symmetric.
  Eigen::VectorXd mirror_distance;
  double rms = 0;  ///< area-weighted RMS of mirror_distance (the Procrustes residual)
  double max = 0;
  int max_vertex = -1;
  /// Per vertex the signed distance from T(x_v) to the closest point of the surface, absolute
  /// units: > 0 where the mirror image lies outside the surface (the part around v reaches
  /// beyond its partner's mirror image), < 0 inside. This is the surface-to-surface measure of
  /// mirror-and-compare asymmetry: it needs no partner, so the map's slip along the surface
  /// does not count, only the offset across it. One-sided by nature: a stretched arm reads
  /// high, its short partner (whose mirror image lies on the long arm's surface) near 0.
  /// Empty when RigidSymmetryOptions::surface_distance is off.
  Eigen::VectorXd surface_distance;
  double surface_rms = 0;       ///< area-weighted RMS of surface_distance
  double surface_max = 0;       ///< largest |surface_distance|
  int surface_max_vertex = -1;  ///< where it is
};
/// Least squares over the vertices, weighted by their areas: a mirror through a plane when
/// both orientation_reversing and `mirror_plane` (closed form: the plane normal is the least
/// eigenvector of a 3×3 matrix), otherwise Kabsch's rotation (orientation_reversing: the
/// rotation-reflection) and translation. The identity map fits exactly as it stands.
/// \throws InvalidInput when the map does not fit the mesh or surface_steps < 0.
RigidSymmetryFit fit_rigid_symmetry(const TriMesh& mesh, const std::vector<int>& map, bool orientation_reversing,
                                    bool mirror_plane, const RigidSymmetryOptions& options = {});
/// One fit per symmetry of a detection (index as result.symmetries): a plane for each
/// orientation-reversing element of order 2, a rigid motion for the others.
std::vector<RigidSymmetryFit> fit_rigid_symmetries(const TriMesh& mesh, const SymmetryResult& result,
                                                   const RigidSymmetryOptions& options = {});
/// The shape's symmetric part under a group: each vertex at the mean over the elements k of
/// T_k⁻¹(partner_k(v)), where element k says the vertex belongs (pass the identity's fit too,
/// as fit_rigid_symmetries does). For a mirror pair, the midpoint of a vertex and its partner's
/// mirror image. Noise the elements do not share is evened out (the pentapus's D5 keeps a third
/// of it). Exactly symmetric only for a bijective map that composes as the group: a map that
/// folds a long arm onto a short one leaves it short.
/// \throws InvalidInput when a fit has no partners for the mesh's vertices, or there is none.
Eigen::MatrixXd symmetrized_positions(const TriMesh& mesh, const std::vector<RigidSymmetryFit>& fits);

/// One symmetry's asymmetry in a few numbers, for a table over many shapes (`isosym asymmetry`):
/// lengths over the diameter, areas as fractions of the total.
struct AsymmetrySummary {
  int symmetry = -1;                  ///< index in SymmetryResult::symmetries
  std::string kind;
  double distortion_mean = 0;         ///< Eq. 8 over sample pairs, mean form
  double global_asymmetry = 0;        ///< Sec. 2.5, the paper's max form
  double local_asymmetry_mean = 0;    ///< area-weighted mean of Symmetry::local_asymmetry
  AreaAsymmetryFigures area;         ///< of its area_asymmetries entry
  /// Reflections: |a+ − a−| / (a+ + a−) of the fixed curve's two halves (0 for a mirror); -1 otherwise.
  double halves_imbalance = -1;
  /// fit_rigid_symmetry's RMS and largest mirror distance (the extrinsic asymmetry).
  double rigid_rms = 0, rigid_max = 0;
  /// Its RMS and largest |signed distance| of the mirrored vertices to the surface.
  double surface_rms = 0, surface_max = 0;
};
/// The summary of symmetry k of a detection; area_asymmetry is its area_asymmetries entry.
/// \throws InvalidInput when k is out of range or the sizes disagree.
AsymmetrySummary summarize_asymmetry(const GeodesicSolver& solver, const SymmetryResult& result, int k,
                                     const Eigen::VectorXd& area_asymmetry,
                                     const RigidSymmetryOptions& rigid_options = {});

/// Vertices where a dense self-map turns the wrong way: most of their faces' image triangles
/// keep the orientation (reversing = true, a reflection) or reverse it (reversing = false).
/// Faces whose corners share an image do not vote. \param[out] wrong_faces  may be null
std::vector<char> wrongly_oriented_vertices(const TriMesh& mesh, const std::vector<int>& map,
                                            bool reversing, int* wrong_faces = nullptr);
class NearestRowSearch;

/// Carries self-maps of a simplified mesh (`coarse`, see simplify_mesh) over to the full one
/// (`fine`): each fine vertex is projected once to its closest point on the coarse surface; a
/// map then sends it to the fine vertex nearest the blend, with the projection's barycentric
/// coordinates, of the images of that coarse face's corners. "Nearest" weighs the normals
/// too (6-d points: position, coarse mean edge length × unit normal), so that neither step
/// crosses a thin slab to its other side. Both meshes must outlive it. It works the other way
/// too, from a mesh onto its simplified copy (`isosym space` does so).
class SelfMapTransfer {
 public:
  SelfMapTransfer(const TriMesh& coarse, const TriMesh& fine);
  ~SelfMapTransfer();
  SelfMapTransfer(const SelfMapTransfer&) = delete;
  SelfMapTransfer& operator=(const SelfMapTransfer&) = delete;
  /// \throws InvalidInput when the map has not one image per coarse vertex, or one out of range.
  std::vector<int> operator()(const std::vector<int>& coarse_map) const;
  /// The same for a map whose images are surface points of the coarse mesh (e.g.
  /// precise_map_images): no image is rounded to a coarse vertex on the way.
  std::vector<int> operator()(const std::vector<SurfacePoint>& coarse_images) const;
  /// Per-vertex values of the coarse mesh, interpolated at each fine vertex's closest point.
  /// \throws InvalidInput when there is not one value per coarse vertex.
  Eigen::VectorXd interpolate(const Eigen::VectorXd& coarse_values) const;
  /// The fine vertex nearest to each point of the coarse surface, on the same side (by
  /// position and normal, as the maps' images are snapped).
  /// \throws InvalidInput when a point's face is out of range.
  std::vector<int> nearest_fine_vertices(const std::vector<SurfacePoint>& coarse_points) const;

 private:
  // Rows (position, normal_scale_ × unit normal) of coarse surface points.
  Eigen::MatrixXd keys_of(const std::vector<SurfacePoint>& coarse_points) const;
  std::vector<int> carry_images(const Eigen::MatrixXd& image_keys) const;
  const TriMesh* coarse_;
  Eigen::MatrixXd coarse_normals_;        // unit, area-weighted
  double normal_scale_ = 1;               // the coarse mean edge length
  std::vector<int> face_;                 // per fine vertex: its closest coarse face
  std::vector<Eigen::Vector3d> bary_;     // and the barycentric coordinates there
  std::unique_ptr<NearestRowSearch> fine_vertices_;
};

struct OrientationRepairOptions {
  int neighbors = 8;           ///< anchors whose images place each re-placed vertex
  int candidate_anchors = 16;  ///< anchors considered per region (the nearest to it)
  int dilate_rings = 1;        ///< the region's rim is re-placed too
  int min_region = 16;         ///< smaller regions are left alone (nearest-vertex noise)
  /// Repeat while vertices move: a re-placed region can leave a smaller one at its rim. On
  /// TOSCA centaur0 d_C 0.0047 -> 0.0043 after one pass, 0.0037 after three.
  int passes = 3;
};
struct OrientationRepairResult {
  int wrong_faces_before = 0, wrong_faces_after = 0;
  int regions = 0;             ///< regions re-placed (summed over passes)
  int repaired_vertices = 0;   ///< vertices whose image changed
  int distance_maps = 0;       ///< geodesic solves spent
};
/// A reflection reverses the orientation everywhere and a rotation nowhere, but a dense map
/// can fold onto the identity near a reflection's fixed curve, where the two agree (TOSCA
/// wolf0: 142 vertices of the snout mapped to themselves). Each wrongly turned region is
/// re-placed like a dense map (least squares on geodesic distances) from the images of the
/// nearest anchors outside it. anchors: vertices trusted as placement references (the samples);
/// anchor_maps: their distance maps (row i from anchors[i]) if already computed, else empty.
/// image_cache (may be null): the anchors' images' distance maps are looked up there and
/// added to it (a polish repairs several maps whose anchors share images); its solver must be
/// `solver`.
OrientationRepairResult repair_map_orientation(const GeodesicSolver& solver, const std::vector<int>& anchors,
                                               std::vector<int>& map, bool reversing,
                                               const OrientationRepairOptions& options = {},
                                               const MatrixXfR& anchor_maps = {},
                                               DistanceMapCache* image_cache = nullptr);

/// Edges (u, v) whose images lie more than `jump_edge_lengths` × max(mean edge length, |u - v|)
/// apart (Euclidean): 0 for a continuous map, about a seam's length in edges for a fold.
/// Measured on TOSCA/FAUST/SHREC'07 at 5k vertices after the spectral polish: true symmetries
/// 0-3, folds and half-turns glued to reflections 7-35.
/// \throws InvalidInput when the map has not #V entries or an index is out of range.
int map_seam_edges(const TriMesh& mesh, const std::vector<int>& map, double jump_edge_lengths = 8.0);

/// The ends of the edges map_seam_edges counts, sorted, each once.
/// \throws InvalidInput as map_seam_edges.
std::vector<int> map_seam_vertices(const TriMesh& mesh, const std::vector<int>& map,
                                   double jump_edge_lengths = 8.0);

/// Mends vertices whose image strays from the rest of their ring: v's image lies more than
/// `jump_edge_lengths` mean edges from the images of all its neighbours but at most one, so
/// it is moved to the vertex among the neighbours' images and their rings nearest to all of
/// them (least summed distance), when that joins it to all but at most one. A seam, where a
/// ring's images part into two groups, is left alone. Spectral and dense maps leave such
/// strays one at a time (the generated pentapus's maps: 1-3 vertices, 5 mean edges off).
/// Returns the number mended; <= 0 jump: none.
/// \throws InvalidInput as map_seam_edges.
int mend_isolated_images(const TriMesh& mesh, std::vector<int>& map, double jump_edge_lengths = 3.0);

struct FixedCurveOptions {
  /// The side is read from the samples at least this fraction of the largest sample-to-image
  /// distance from their image (near the curve a sample's image is too close to tell).
  double side_fraction = 0.5;
  /// One-ring averages of the side function before its zero level is taken.
  int smoothing_iterations = 3;
  /// Pieces shorter than this fraction of the longest are dropped: islands where the map is
  /// noisy (a reflection of a sphere-like surface fixes one closed curve; of a genus-g one, at
  /// most g + 1).
  double min_piece_fraction = 0.1;
};

/// The fixed set of a reflection g: its intrinsic symmetry curve (a body's midline).
struct FixedCurve {
  MatrixV points;                             ///< on mesh edges
  std::vector<std::array<int, 2>> segments;   ///< pairs of indices into points, one per face crossed
  int components = 0;                         ///< connected pieces kept (a closed midline: 1)
  double length = 0;                          ///< absolute units
  /// Per vertex: mean over the side samples x of d(x, g(v)) - d(x, v). g negates it (for an
  /// isometric involution), so its sign says which side a vertex is on; the curve is its zero level.
  Eigen::VectorXd side;
  std::vector<int> side_samples;              ///< indices into the samples that set the side
  /// The area where side >= 0 and where it is < 0, split at the zero level of its linear
  /// interpolation (islands the curve drops included), absolute units: the two halves' areas
  /// an asymmetry measure compares (equal for an exact mirror).
  double area_positive = 0, area_negative = 0;
};

/// The zero level of FixedCurve::side, by marching triangles. samples, sample_maps: the
/// farthest-point samples and their distance maps (SymmetryResult::samples, sample_maps);
/// map: the reflection's dense map. For a map that is not a reflection the curve means little.
/// \throws InvalidInput when the sizes disagree or an index is out of range.
FixedCurve reflection_fixed_curve(const TriMesh& mesh, const std::vector<int>& samples, const MatrixXfR& sample_maps,
                                  const std::vector<int>& map, const FixedCurveOptions& options = {});

/// The area fraction of the surface a map keeps in place, as the identity does: faces whose
/// corners all move less than `tolerance` (by the samples' lower bound on d(v, g(v)), max over
/// x of |d(x, v) - d(x, g(v))|) and whose turning sense the map keeps. An isometry other than
/// the identity fixes a set of no area (a reflection a curve, about which it reverses the
/// turning sense; a rotation points), so a map that keeps a patch is piecewise: the identity
/// with some limbs swapped. sample_maps: the samples' distance maps (SymmetryResult::sample_maps).
/// \throws InvalidInput when the sizes disagree or an index is out of range.
double map_fixed_patch_fraction(const TriMesh& mesh, const MatrixXfR& sample_maps, const std::vector<int>& map,
                                double tolerance);
/// The same with the mesh's area_weighted_vertex_normals computed once by the caller.
double map_fixed_patch_fraction(const TriMesh& mesh, const MatrixXfR& sample_maps, const std::vector<int>& map,
                                double tolerance, const Eigen::MatrixXd& vertex_normals);
/// The faces map_fixed_patch_fraction counts, one flag per face.
/// \throws InvalidInput as map_fixed_patch_fraction.
std::vector<char> map_fixed_faces(const TriMesh& mesh, const MatrixXfR& sample_maps, const std::vector<int>& map,
                                  double tolerance, const Eigen::MatrixXd& vertex_normals);

struct FixedPointOptions {
  /// Vertices moved by less than this many covering radii (by the samples' lower bound on
  /// d(v, g(v))) form the regions round the fixed points.
  double radius_factor = 2.0;
};

/// An isolated fixed point of a rotation (a pole).
struct FixedPoint {
  int vertex = -1;          ///< the region's vertex nearest its own image
  double moved = 0;         ///< max over samples x of |d(x, v) - d(x, g(v))| there (<= d(v, g(v))), absolute
  int region_vertices = 0;  ///< vertices of the region it was chosen from
};

/// The fixed points of a rotation g given as a dense map: one per connected region where the
/// samples' lower bound on d(v, g(v)) is below FixedPointOptions::radius_factor × R, largest
/// region first (a turn of a sphere-like surface fixes two points).
/// \throws InvalidInput when the sizes disagree or an index is out of range.
std::vector<FixedPoint> rotation_fixed_points(const TriMesh& mesh, const std::vector<int>& samples,
                                              const MatrixXfR& sample_maps, const std::vector<int>& map,
                                              double covering_radius, const FixedPointOptions& options = {});

}  // namespace isosym
