// SPDX-License-Identifier: MPL-2.0
// Evaluation against ground truth (SPEC §9): correspondence error d_C of the paper, the
// "% within geodesic error e" curve, landmark orbits for rotation groups.
#pragma once

#include <Eigen/Core>

#include "isosym/baselines.hpp"
#include "isosym/geodesic.hpp"

#include <array>
#include <string>
#include <vector>

namespace isosym {

/// Ground-truth pairs src[k] -> dst[k] (TOSCA/FAUST: X.vts[k] -> X.sym.vts[k]), 0-based.
struct GroundTruthPairs {
  std::vector<int> src, dst;
};

/// Reads the two .vts files (one vertex index per line, `index_base` = 1 for TOSCA/FAUST).
/// \throws InvalidInput naming the file when the counts differ or an index is out of range.
GroundTruthPairs read_ground_truth_pairs(const std::string& src_path, const std::string& dst_path,
                                         int num_vertices, int index_base = 1);

struct CorrespondenceOptions {
  std::vector<double> thresholds = {0.01, 0.02, 0.05, 0.1, 0.25};  ///< in units of sqrt(area)
};

struct CorrespondenceError {
  double d_c = 0;                 ///< mean geodesic error / diameter (paper Sec. 7.3)
  double mean_err_sqrt_area = 0;  ///< mean geodesic error / sqrt(area)
  std::vector<double> thresholds;
  std::vector<double> within;     ///< fraction of pairs with error/sqrt(area) <= threshold
  std::vector<double> errors;     ///< per pair, absolute units
};

/// Errors e_k = d_X(map[src_k], dst_k). Distances are computed from each distinct dst with a
/// stopping radius and recomputed in full only for pairs beyond it, so the result is the same
/// as with full distance maps. Parallel over the distinct dst (OpenMP); the same result at any
/// thread count.
/// \param[in] map       #V image of each vertex (0-based)
/// \param[in] diameter  geodesic diameter (absolute units), the d_C normaliser
/// \throws InvalidInput when map has not #V entries, an index is out of range, there are no
///   pairs or the diameter is not positive.
CorrespondenceError evaluate_map(const GeodesicSolver& solver, const std::vector<int>& map,
                                 const GroundTruthPairs& truth, double diameter,
                                 const CorrespondenceOptions& options = {});

/// What the ground truth itself allows. TOSCA's symmetric pairs list some sources with two or
/// more different targets (michael0: 273 of 3920 sources); a map has one image per vertex, so
/// for such a source x with targets t_1..t_m, Σ_j d(g(x), t_j) >= Σ_{j<k} d(t_j, t_k) / (m - 1)
/// (triangle inequality). Summed over the sources, that bounds d_C from below for every map;
/// for m = 2 the bound is attained (g(x) = t_1), so it is the exact floor when no source has
/// three targets.
struct GroundTruthFloor {
  int pairs = 0;
  int sources = 0;            ///< distinct sources
  int repeated_sources = 0;   ///< sources with two or more distinct targets
  double d_c_floor = 0;       ///< no map scores a lower d_C on these pairs
  bool exact = true;          ///< no source has three or more distinct targets
};
/// \throws InvalidInput when a pair is out of range or the diameter is not positive.
GroundTruthFloor ground_truth_floor(const GeodesicSolver& solver, const GroundTruthPairs& truth,
                                    double diameter);

/// How isometric a ground-truth self-map is. Each of `samples` farthest-point samples takes the
/// target of its nearest listed source; those images are refined by GMDS (the detector's
/// stress weights). `moved` is how far refinement carries them: the most isometric map near
/// the ground truth lies about that far from it, so an isometry-seeking method should not be
/// expected to score a d_C much below it (FAUST tr_reg_000: 0.0104; TOSCA michael0: 0.0020).
struct GroundTruthIsometry {
  double distortion = 0;          ///< mean sample distortion (Eq. 8) of the ground truth's images
  double refined_distortion = 0;  ///< the same after GMDS
  double moved = 0;               ///< mean geodesic move of the images
  ///< (all three as fractions of the diameter)
};
GroundTruthIsometry ground_truth_isometry(const GeodesicSolver& solver, const GroundTruthPairs& truth,
                                          double diameter, int samples = 128);

/// How smooth a correspondence given as pairs (src_k -> dst_k) is at a small scale: over pairs
/// of listed sources less than radius_fraction × diameter apart (geodesically), the mean of
/// |d(dst_k, dst_j) - d(src_k, src_j)| as a fraction of the diameter. A smooth near-isometry
/// scores about its discretisation error; a noisy ground truth more (FAUST tr_reg_000 at
/// 0.02: 0.0070 for the ground truth against 0.0023 for isosym's map on the same sources;
/// TOSCA michael0: 0.0022).
/// At most `max_sources` of the distinct sources (evenly strided) are the k's.
struct LocalPairDistortion {
  double mean = 0;  ///< fraction of the diameter
  int pairs = 0;    ///< source pairs within the radius
};
/// \throws InvalidInput when a pair is out of range, there are no pairs, or the diameter or
///   radius is not positive.
LocalPairDistortion local_pair_distortion(const GeodesicSolver& solver, const GroundTruthPairs& pairs,
                                          double diameter, double radius_fraction = 0.02,
                                          int max_sources = 300);
/// The same for a vertex map on the ground truth's sources: the pairs src_k -> map[src_k], so
/// the map and the ground truth are measured on the same source pairs.
/// \throws InvalidInput as above, or when the map has not #V entries or an image is out of range.
LocalPairDistortion local_pair_distortion(const GeodesicSolver& solver, const GroundTruthPairs& truth,
                                          const std::vector<int>& map, double diameter,
                                          double radius_fraction = 0.02, int max_sources = 300);
/// Both of the above for one set of pairs and any number of maps, the chosen sources' distance
/// maps computed once (the functions above each compute them). Keeps references to `solver`
/// and `truth`. \throws InvalidInput as local_pair_distortion.
class LocalPairDistortionMeter {
 public:
  LocalPairDistortionMeter(const GeodesicSolver& solver, const GroundTruthPairs& truth, double diameter,
                           double radius_fraction = 0.02, int max_sources = 300);
  LocalPairDistortion ground_truth() const;               ///< the pairs themselves
  LocalPairDistortion of_map(const std::vector<int>& map) const;  ///< src_k -> map[src_k]

 private:
  LocalPairDistortion score(const std::vector<int>& targets) const;  // one target per pair
  const GeodesicSolver& solver_;
  const GroundTruthPairs& truth_;
  double diameter_, radius_;
  std::vector<size_t> distinct_, chosen_;  // pair indices: one per distinct source; the strided k's
  MatrixXfR source_maps_;                  // row c = d(src of chosen_[c], ·)
};

/// The ground truth as a dense self-map: each listed source takes its first target; every other
/// vertex the target of its nearest listed source along mesh edges (Dijkstra).
/// \throws InvalidInput when there are no pairs or a pair is out of range.
std::vector<int> ground_truth_vertex_map(const TriMesh& mesh, const GroundTruthPairs& truth);

/// What the default pipeline's last stage does to the ground truth itself: the ground truth's
/// dense map (ground_truth_vertex_map), measured as a symmetry, goes through
/// refine_symmetries_spectrally as isosym's own reflection would (its drop rules off, so a map
/// always comes out). Where the ground truth is not the most isometric map near it, the polish
/// leaves it: a d_C the pipeline should not be expected to beat (measured 2026-12-13 on the 5k
/// shapes: michael0 0.0028, centaur1 0.0094, FAUST tr_reg_000 0.0125, cat2 0.021).
struct GroundTruthPolish {
  std::vector<int> start;             ///< ground_truth_vertex_map
  std::vector<int> polished;          ///< the polish's map (start itself if the polish kept it)
  CorrespondenceError start_error;    ///< of `start` on the pairs (about the floor)
  CorrespondenceError polished_error;
  double start_distortion = 0;        ///< mean sample distortion (Eq. 8), fraction of the diameter
  double polished_distortion = 0;
  int polished_seam_edges = 0;        ///< map_seam_edges of the polished map
};
/// \param diameter  the d_C normaliser (absolute units)
/// \throws InvalidInput as ground_truth_vertex_map, or when the diameter is not positive.
GroundTruthPolish polish_ground_truth(const GeodesicSolver& solver, const GroundTruthPairs& truth,
                                      double diameter, const ZoomOutOptions& options = {});

/// A landmark list: one landmark per line, `vertexId` or `vertexId x y z` (the coordinates, as in
/// SHREC'07 `.vts` files, are checked to be numbers and otherwise ignored; blank lines skipped).
/// \param index_base  1 for 1-based ids (TOSCA's `.vts`)
/// \throws InvalidInput naming the file and line on a malformed line or an id out of range, or
///   when the file lists none; IOError when it cannot be opened.
std::vector<int> read_landmark_vertices(const std::string& path, int num_vertices, int index_base = 0);
/// Landmark pairs (a guide for detect_symmetries, SymmetryGuide::pairs): one pair per line,
/// `a b`; blank lines and lines starting with `#` skipped.
/// \throws InvalidInput naming the file and line on a malformed line or an id out of range, or
///   when the file lists none; IOError when it cannot be opened.
std::vector<std::array<int, 2>> read_vertex_pairs(const std::string& path, int num_vertices, int index_base = 0);

/// SHREC'07 landmarks: vertex ids (0-based) and the orbits of the symmetry group
/// (`<class>.sym.info`: one orbit per line; single landmarks after the blank line are fixed).
struct LandmarkOrbits {
  std::vector<int> landmarks;            ///< vertex of each landmark
  std::vector<int> orbit;                ///< orbit label of each landmark
  std::vector<std::vector<int>> orbits;  ///< landmark indices of each orbit
};
/// `<id>.vts` lines are `vertexId x y z` (0-based vertexId; blank lines skipped). Landmarks that
/// `<class>.sym.info` does not list become fixed (an orbit of their own).
/// \throws InvalidInput naming the file and line on a malformed line, an index out of range or a
///   landmark listed twice; IOError when a file cannot be opened.
LandmarkOrbits read_landmark_orbits(const std::string& vts_path, const std::string& sym_info_path,
                                    int num_vertices);

struct LandmarkCheck {
  int landmarks = 0;
  int in_orbit = 0;     ///< landmarks whose image's nearest landmark is in the same orbit
  std::vector<int> image_landmark;  ///< nearest landmark to each image
  bool maps_orbits = false;         ///< in_orbit == landmarks
  /// image_landmark is a permutation (no two landmarks go to the same one). A symmetry of the
  /// landmarks must permute them; a map can keep every orbit yet fold two legs onto one.
  bool permutes = false;
  bool is_identity = false;         ///< every landmark's image is nearest to itself
};
/// Checks that `map` sends every landmark to (near) a landmark of its own orbit.
LandmarkCheck check_landmark_orbits(const GeodesicSolver& solver, const std::vector<int>& map,
                                    const LandmarkOrbits& orbits);

/// The landmark permutations of the symmetry group a SHREC'07 class's landmark numbering
/// describes (data README, `c<class>.info`), identity first: the octopus (class 7) D8, leg k
/// (junction 2k+1, tip 2k+2, counter-clockwise from the top) going to leg k+r or r-k, 0 and 17
/// fixed; the table (class 8) D4 on its corners (landmarks 0, 3, 2, 1 counter-clockwise), the
/// legs under them (junction 4+2l, tip 5+2l under corner landmark l) and the edge midpoints
/// 15, 16, 17, 14 (after corners 0, 3, 2, 1), 12 and 13 fixed; any class whose orbits are pairs
/// and fixed points (the human, class 1): the swap of every pair. Empty for other classes.
/// \throws InvalidInput when the octopus or table has not 18 landmarks.
std::vector<std::vector<int>> shrec07_symmetry_permutations(int shape_class, const LandmarkOrbits& orbits);

/// How far a landmark permutation σ is from an isometry of this shape: the mean over landmark
/// pairs of |d(l_i, l_j) - d(l_σ(i), l_σ(j))| / diameter. `supported` when it is at most
/// `tolerance`: the elements a shape can carry as near-isometries. On the eight SHREC'07 shapes
/// of ../shared/data the group elements fall into two sets, 0.005-0.031 and 0.051 and up
/// (octopus 124: legs 0.47-0.95 long, C2xC2 at 0.023-0.031; octopus 125: three long legs and
/// five short ones, one reflection at 0.010); the default tolerance lies in the gap.
struct LandmarkPermutationFit {
  std::vector<int> permutation;
  double distortion = 0;
  bool supported = false;
};
/// \throws InvalidInput when a permutation does not fit the landmarks or the diameter is not
///   positive.
std::vector<LandmarkPermutationFit> fit_landmark_permutations(const GeodesicSolver& solver,
                                                              const LandmarkOrbits& orbits,
                                                              const std::vector<std::vector<int>>& permutations,
                                                              double diameter, double tolerance = 0.04);

/// Which group element a map realises, judged on all landmarks at once: for each permutation
/// σ, error(σ) = mean_m d(T(l_m), l_σ(m)) / diameter; the least is the element realised when
/// it is at most `tolerance` and at most `margin` × the runner-up. check_landmark_orbits asks
/// each landmark's image to lie nearest its own σ-image, which fails where landmarks are
/// closer together than the map's precision (octopus 125's five stumps carry landmarks 0.010
/// of the diameter apart); the whole-set error does not. On the SHREC'07 shapes of
/// ../shared/data the maps isosym finds realise elements at 0.012-0.030 with runner-ups from
/// 0.14, and the maps realising none lie at 0.08 and up.
struct LandmarkElementMatch {
  int element = -1;            ///< index into the permutations; -1 when none is realised
  int nearest = -1;            ///< the permutation of least error, realised or not
  double error = 0;            ///< its error (fraction of the diameter)
  double runner_up = 0;        ///< the second least error (0 with one permutation)
  std::vector<double> errors;  ///< per permutation
  LandmarkCheck check;         ///< check_landmark_orbits' test, on the same distances
};
/// \throws InvalidInput when the map's size differs from #V, an image is out of range, a
///   permutation does not fit the landmarks or the diameter is not positive.
LandmarkElementMatch match_landmark_element(const GeodesicSolver& solver, const std::vector<int>& map,
                                            const LandmarkOrbits& orbits,
                                            const std::vector<std::vector<int>>& permutations, double diameter,
                                            double tolerance = 0.05, double margin = 0.5);

/// Every map of a shape against its landmarks, as eval-dataset's SHREC'07 rows and Python's
/// evaluate_landmarks report them: per map the per-landmark check and (when there are fits)
/// the element it realises, and the distinct elements realised, of which supported_found
/// counts the supported ones. `diameter`: the one the fits were measured with.
struct LandmarkMapsScore {
  std::vector<LandmarkCheck> checks;          ///< per map
  std::vector<LandmarkElementMatch> matches;  ///< per map; empty when there are no fits
  std::vector<int> elements_realised;         ///< ascending, each once
  int supported_found = 0;
};
/// \throws InvalidInput as match_landmark_element / check_landmark_orbits.
LandmarkMapsScore score_landmark_maps(const GeodesicSolver& solver, const std::vector<std::vector<int>>& maps,
                                      const LandmarkOrbits& orbits, const std::vector<LandmarkPermutationFit>& fits,
                                      double diameter);

/// A rigid motion x -> R x + t as a vertex map: ground truth built from coordinates for a shape
/// whose symmetries are extrinsic (cone3, data README §4). Vertex i goes to the vertex nearest
/// R v_i + t. Where the motion keeps the vertex set (cone3's turns about y) the map is exact;
/// where it keeps the surface but not the vertices (cone3's mirror planes: a chiral
/// triangulation of a mirror-symmetric surface), it is as close as a vertex map can be.
struct RigidMotionMap {
  std::vector<int> map;
  double mean_vertex_offset = 0, max_vertex_offset = 0;  ///< |R v_i + t - v_map(i)|
  /// Distance from R v_i + t to the surface, at most over i (closest point on the faces round
  /// the nearest vertex's two rings): about 0 when the motion keeps the surface.
  double max_surface_offset = 0;
  bool bijective = false;  ///< no two vertices share an image
};
RigidMotionMap rigid_motion_vertex_map(const TriMesh& mesh, const Eigen::Matrix3d& R,
                                       const Eigen::Vector3d& t = Eigen::Vector3d::Zero());

/// The dihedral (or cyclic) ground truth of a shape symmetric about an axis: the n turns by
/// 2πk/n, then every mirror plane through the axis that keeps the surface. Mirror angles are
/// scanned in `scan_step_deg` steps over [0°, 180°) from a fixed direction normal to the axis
/// and refined by golden section; a plane is kept when every mirrored vertex lies within
/// `surface_tolerance` × the mean edge length of the surface. cone3 about y: three planes at
/// 30°, 90°, 150° from +x keep its surface to 7e-7, so its intrinsic group is D3, not only the
/// C3 its vertex set shows.
struct AxialSymmetryTruth {
  std::vector<RigidMotionMap> elements;  ///< turns r0 (identity) .. r(n-1), then mirrors
  std::vector<std::string> names;        ///< "r0".."r(n-1)", "s0".. (s_k: the k-th plane found)
  int turns = 0, mirrors = 0;
  std::string group;                     ///< "C<n>" or "D<n>" (n = 2 with mirrors: "C2xC2")
};
/// \throws InvalidInput when n < 1 or the axis direction is zero.
AxialSymmetryTruth axial_symmetry_truth(const TriMesh& mesh, const Eigen::Vector3d& axis_point,
                                        const Eigen::Vector3d& axis_direction, int n,
                                        double surface_tolerance = 1e-3, double scan_step_deg = 0.5);

/// Every map of a shape against ground-truth vertex maps (each vertex a pair): per element, the
/// map that realises it best and its d_C. An element is realised when that d_C is at most
/// `tolerance` of the diameter; `found` counts the elements realised, each once.
struct ElementScore {
  int nearest_map = -1;   ///< the map of least d_C to this element
  CorrespondenceError error;  ///< of that map (d_c, within)
  bool realised = false;
};
struct ElementsScore {
  std::vector<ElementScore> elements;
  int found = 0;
};
/// \throws InvalidInput as evaluate_map.
ElementsScore score_maps_against_elements(const GeodesicSolver& solver, const std::vector<std::vector<int>>& maps,
                                          const std::vector<std::vector<int>>& elements, double diameter,
                                          double tolerance = 0.05);
/// The same against every element of an axial ground truth, in its order.
ElementsScore score_maps_against_elements(const GeodesicSolver& solver, const std::vector<std::vector<int>>& maps,
                                          const AxialSymmetryTruth& truth, double diameter, double tolerance = 0.05);

}  // namespace isosym
