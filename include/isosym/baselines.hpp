// SPDX-License-Identifier: MPL-2.0
// The methods isosym is compared with (SPEC §8, issue 6), behind one interface: each returns a
// SymmetryResult measured exactly like detect_symmetries' own (Eq. 8 sample distortion, local
// asymmetry of Sec. 2.5, orientation, Cayley table and group), so reports and evaluation
// treat every method the same.
//   - Ovsjanikov, Sun, Guibas 2008, "Global intrinsic symmetries of shapes" (paper Sec. 7.2)
//   - canonical forms (Elad & Kimmel 2003; paper Sec. 4): MDS into R^2 / R^3, then an
//     extrinsic symmetry search
//   - a functional-map self-symmetry refined by ZoomOut (Melzi et al. 2019)
#pragma once

#include "isosym/common.hpp"
#include "isosym/mesh.hpp"
#include "isosym/sampling.hpp"
#include "isosym/spectral.hpp"
#include "isosym/symmetry.hpp"

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace isosym {

/// How the dense maps of any method are measured and turned into a SymmetryResult.
struct MapMeasureOptions {
  int samples = 128;          ///< M farthest-point samples (the baselines' acceptance was set at 128)
  double delta_factor = 1.5;  ///< two maps are the same when d_Π (mean form) <= factor × R
  int max_finite_order = 12;  ///< as SymmetryOptions::max_finite_order
  int max_symmetries = 32;    ///< as SymmetryOptions::max_symmetries (a quarter of it is "many" maps)
  double seam_jump = 8.0;     ///< Symmetry::seam_edges is map_seam_edges(mesh, map, seam_jump)
};

/// Measures dense self-maps (map[v] = image of v) and classifies them: duplicates (within δ
/// of an earlier map or the identity) are dropped, the identity is put first, and each map
/// gets its sample distortion, local and global asymmetry, orientation, order and kind.
/// \throws InvalidInput when a map has not #V entries or an index is out of range.
SymmetryResult measure_symmetries(const TriMesh& mesh, const std::vector<std::vector<int>>& maps,
                                  const MapMeasureOptions& options = {});
/// The same on given samples with their distance maps (fps.maps; options.samples unused).
SymmetryResult measure_symmetries(const GeodesicSolver& solver, const FarthestPointSamples& fps,
                                  const std::vector<std::vector<int>>& maps,
                                  const MapMeasureOptions& options = {});

// --- Ovsjanikov et al. 2008 -------------------------------------------------------------

struct OvsjanikovOptions {
  std::function<void(const std::string&)> log;  ///< one line per decision; silent if empty
  /// K eigenfunctions of multiplicity one in the GPS embedding Φ(x) = (φ_i(x)/sqrt(λ_i)); all
  /// 2^K sign signatures are tested.
  int eigenfunctions = 8;
  int max_eigenpairs = 40;  ///< eigenpairs computed to find K of multiplicity one
  /// λ_i is repeated when a neighbour lies within this relative gap (Ovsjanikov et al. drop
  /// such eigenfunctions: a symmetry mixes their eigenspace instead of flipping a sign).
  double repeated_tolerance = 0.02;
  /// The best non-trivial signature s_1 is a symmetry when E(s_1) <= accept_energy; E(s) =
  /// mean_x min_y |s Φ(x) - Φ(y)| over the mean |Φ(x)| (dimensionless; 0 for an exact
  /// symmetry). Any other s is one when also E(s) <= accept_relative × E(s_1). Measured on
  /// TOSCA: true reflections 0.0024-0.015, the next signatures (half-symmetries such as a
  /// limb swap) 1.7-55 times the best.
  double accept_energy = 0.05;
  double accept_relative = 1.5;
  MapMeasureOptions measure;
  EigenOptions eigen;  ///< count is raised to max_eigenpairs
};

struct SignatureScore {
  std::vector<int> signs;  ///< ±1 per used eigenfunction
  double energy = 0;       ///< E(s), see OvsjanikovOptions::accept_energy
};

struct OvsjanikovResult {
  SymmetryResult result;
  std::vector<int> eigenfunctions;         ///< indices (into the eigenbasis) used
  std::vector<SignatureScore> signatures;  ///< all 2^K, ascending E(s)
  /// (converts so that cmd_detect can write any method's result unchanged)
  operator SymmetryResult() const { return result; }
};

/// Ovsjanikov et al. 2008: sign signatures of the GPS embedding and nearest-neighbour maps
/// (a nanoflann k-d tree). The all-plus signature is the identity (rotations of the pentapus
/// share it, which is why the method cannot see them).
OvsjanikovResult ovsjanikov_symmetries(const TriMesh& mesh, const OvsjanikovOptions& options = {},
                                       const ProgressFn& progress = {});

/// Nearest row of `data` to each row of `query` (Euclidean): a nanoflann k-d tree up to 16
/// columns, exact blocked brute force above (k-d trees degrade in high dimension).
/// \pre query and data have the same number of columns.
std::vector<int> nearest_rows(const Eigen::MatrixXd& query, const Eigen::MatrixXd& data,
                              std::vector<double>* distances = nullptr);

/// The same with the search structure built once for many queries against the same data.
class NearestRowSearch {
 public:
  explicit NearestRowSearch(const Eigen::MatrixXd& data);
  ~NearestRowSearch();
  NearestRowSearch(const NearestRowSearch&) = delete;
  NearestRowSearch& operator=(const NearestRowSearch&) = delete;
  /// Index of the nearest data row to each query row (and the distance, if asked).
  std::vector<int> query(const Eigen::MatrixXd& query, std::vector<double>* distances = nullptr) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// --- Functional maps + ZoomOut ----------------------------------------------------------

/// EigenOptions with a 5% Lanczos margin (see ZoomOutOptions::eigen).
inline EigenOptions zoomout_eigen_options() {
  EigenOptions e;
  e.oversampling_fraction = 0.05;
  return e;
}

struct ZoomOutOptions {
  std::function<void(const std::string&)> log;
  /// refine_symmetries_spectrally drops a polished map whose mean distortion exceeds
  /// max(polish_drop_relative × the least polished distortion, polish_drop_floor × the
  /// detection's acceptance threshold): ZoomOut turns a map that is no homeomorphism into a
  /// far more distorted one.
  double polish_drop_relative = 2.5;
  double polish_drop_floor = 2.0;
  /// Then, while the polished maps form no group (classify_group names them "inconsistent"),
  /// the one whose detected (pre-polish) distortion is highest is dropped.
  bool polish_require_group = true;
  /// Before that, when the polished maps' table is not closed, each missing product of two
  /// kept maps joins as their dense composition (completion, Sec. 6.5), if it tears no more
  /// than the seam limit; the set so completed replaces the maps when it is a group. A true
  /// symmetry whose own polish tears is then the product of two that polish whole (SHREC'07
  /// octopus 124 on its 5k copy of a 12k mesh: a reflection torn at 60 edges, dropped, left
  /// the half turn and the other reflection incomplete).
  bool polish_complete_group = true;
  /// A polished map (or a composition the completion would add) that keeps more than this
  /// fraction of the area in place (Symmetry::fixed_patch) is dropped as piecewise, as
  /// SymmetryOptions::max_fixed_patch rejects it in the detection (> 1: never). The CLI's
  /// --max-fixed-patch sets both.
  double max_fixed_patch = 0.25;
  /// Each polished map's strays are mended (mend_isolated_images) at this many mean edges
  /// (<= 0: never), as SymmetryOptions::isolated_image_jump does the detection's.
  double isolated_image_jump = 3.0;
  int k_init = 20;   ///< size of the initial diagonal ±1 functional map
  /// ZoomOut upsamples to this many eigenfunctions. Median d_C over the 23 TOSCA and FAUST
  /// shapes (isosym / zoomout): 0.0073 / 0.0076 at 100 in steps of 4 without the involutive
  /// projection; 0.0047 / 0.0065 at 250 in steps of 10 on a 1000-vertex subsample with it.
  /// 200 is the knee: the same d_C as 250 and 350 on michael0, dog1, horse5, wolf0, centaur0
  /// and victoria1 (within 0.0003), while 150 loses up to 0.0005 and 100 up to 0.002.
  int k_final = 200;
  /// Eigenfunctions added per ZoomOut iteration. Melzi et al. use 1; each iteration is an
  /// exact nearest-neighbour search in up to k_final dimensions. At k_final = 100, step 4
  /// measured as good as 1 on TOSCA (d_C 0.0030 vs 0.0039 michael0, 0.0069 both dog1); at
  /// 250, 10 as good as 4 (centaur1 0.0110 vs 0.0087, victoria1 0.0105 vs 0.0133).
  int step = 10;
  /// Signs without ground truth: the first `signature_eigenfunctions` of multiplicity one are
  /// signed by the Ovsjanikov E(s) test; the `candidates` best non-trivial signatures each
  /// give a nearest-neighbour map whose projected functional map signs all k_init functions;
  /// the `refine` whose initial point map has the least sample distortion go through ZoomOut.
  int signature_eigenfunctions = 8;
  int candidates = 16;
  int refine = 3;
  int screen_samples = 32;  ///< FPS samples measuring the initial maps' distortion
  /// A refined map is kept when its mean sample distortion (Eq. 8, mean form) is at most
  /// max(accept_distortion, accept_relative × best) of the diameter, never above accept_cap.
  double accept_distortion = 0.01;
  double accept_relative = 1.3;
  double accept_cap = 0.03;
  double repeated_tolerance = 0.02;  ///< as OvsjanikovOptions::repeated_tolerance
  /// Refine reflections (order-2, orientation-reversing maps) with their functional maps
  /// projected onto involutions at each ZoomOut step.
  bool involutive_reflections = true;
  /// refine_symmetries_spectrally only: ZoomOutRefineOptions::local_rings (at 5000 vertices;
  /// scaled by sqrt(#V / 5000) above) and local_from_k. 0 rings: exhaustive.
  int local_search_rings = 5;
  int local_search_from_k = 60;
  int subsample = 1000;  ///< size of ZoomOutRefineOptions::subsample (zoomout_subsample; 0 = all)
  /// refine_symmetries_spectrally only: re-place the regions a refined map turns the wrong
  /// way (repair_map_orientation), anchored at the detection's samples.
  bool repair_orientation = true;
  OrientationRepairOptions orientation_repair;
  /// refine_symmetries_spectrally only: vertices the polish sends where the detected map's
  /// sample images do not fit them (revert_local_departures with these settings) keep their
  /// detected image. ZoomOut can send a thin part astray (FAUST tr_reg_021's hands on its
  /// 5k copy of a 20k mesh went 10 δ away); the detection had them right.
  bool guard_departures = true;
  int guard_neighbors = 8;             ///< nearest samples fitting each vertex
  double guard_tolerance_factor = 1.0; ///< × the covering radius R
  /// refine_symmetries_spectrally only: a polished map tearing more than seam_max_edges edges
  /// (Symmetry::seam_edges, at measure.seam_jump; the count is for 5000 vertices and scales
  /// with #V / 5000, below as above, but is at least 4: ZoomOut's 200 eigenfunctions smooth a
  /// fold over a fixed area, not a fixed number of rings) is no homeomorphism and is dropped.
  /// Measured on TOSCA/FAUST/SHREC'07 at 5k: true symmetries 0-3, david1's half-turn 35,
  /// victoria1's half-reflection 125, cat2's fold 18 (at accept_cap 0.016); SHREC 125 (1343
  /// vertices, limit 4) "other" 7, which left its group incomplete while the limit stayed 16
  /// below 5000 vertices; Loop-subdivided to 20k: true 0-47 (SHREC 121's reflection, with two
  /// small glitches), david1's half-turn 387, SHREC 9's spurious rotation 224.
  bool drop_seamed_maps = true;
  int seam_max_edges = 16;
  /// A detected map whose polish tears is polished once more after the orientation repair has
  /// turned it the other way (reversing for a map detected as orientation-preserving, and so
  /// on); the retry is kept when it tears fewer edges.
  bool retry_turned_the_other_way = true;
  /// The map turned the other way is polished only when its mean sample distortion is at most
  /// this multiple of the first polish's, as the retry is kept only when no more distorted than
  /// that. In the 11 retries of TOSCA/FAUST/SHREC'07/cone at M = 96, 128, 160 the polish raised a
  /// turned map's distortion by 6-96%, except octopus 125 at 160 (0.0097 -> 0.0066, turned at
  /// 0.22 times the first polish's). Refused unpolished at 1.5: cat2 at 96 and 128 (turned 2.2 and
  /// 1.9 times; 0.35 s saved at 128), octopus 124's third map at 128 (1.66), and FAUST tr_reg_000
  /// settled by 60 plain GMDS steps (1.65; test RetryTurnedTheOtherWayIsRefusedWhenMoreDistorted);
  /// each was refused after its polish before, so the same maps are kept. Infinity: always.
  double retry_start_distortion_factor = 1.5;
  /// A map whose polish (and retry) still tears, but whose detected dense map tears at most
  /// mend_detected_seam_fraction × the seam limit (4 edges at 5000 vertices), is mended: the
  /// polished map (before or after the orientation repair) takes the detected images back
  /// within the smallest of
  /// mend_radii × R of its tears that leaves no more torn edges than that, the one reverting
  /// fewer vertices kept; if no radius does, the detected map is kept unpolished. The polish
  /// failed there, not the detection (TOSCA cat2: its reflection maps the raised front leg
  /// onto the standing one, and ZoomOut tears it at 35-137 edges; mended within 0.25 R, d_C
  /// 0.0118, against 0.0273 detected). Such a map is a guess like a retried one (see
  /// polish_require_group).
  bool keep_seamless_detected = true;
  /// The detected map's tears allowed for mending, as a fraction of the seam limit. True
  /// symmetries' detected maps tear 0-3 edges at 5000 vertices (glitches); at 1/16 (none)
  /// cat2 on its 20k copy read C1, its detected reflection tearing 2 or 4 edges on the two
  /// simplified copies; at 1/4 it reads C2 at d_C 0.0140 (5k: 0.0122 -> 0.0118), no other
  /// row of the 5k and 20k tables changing.
  double mend_detected_seam_fraction = 0.25;
  std::vector<double> mend_radii = {0.25, 0.5, 1.0, 2.0};
  MapMeasureOptions measure;
  /// count is raised to k_final. ZoomOut needs no guard against a missed copy of a repeated
  /// eigenvalue near k_final, so the Lanczos margin is 5% (1.0 s instead of 1.7 s at 250).
  EigenOptions eigen = zoomout_eigen_options();
};

/// Where a refined map `polished` departs from the map it started from (`start`) further than
/// the start's own sample images allow: at vertex v, with i over v's `neighbors` nearest
/// samples, fit(w) = sqrt(mean_i (d(x_i, v) - d(start(x_i), w))²); v takes start[v] back when
/// fit(polished[v]) > fit(start[v]) + tolerance. Returns the number of vertices reverted.
/// \param sample_maps  M by #V, row i = d(x_i, ·)
/// \param start_image_maps  M by #V, row i = d(start(x_i), ·)
/// \throws InvalidInput when the sizes disagree, an image is out of range or neighbors < 1.
int revert_local_departures(const MatrixXfR& sample_maps, const MatrixXfR& start_image_maps,
                            const std::vector<int>& start, std::vector<int>& polished, int neighbors,
                            double tolerance);

struct ZoomOutCandidate {
  std::vector<int> signs;      ///< the Ovsjanikov signature it started from
  double energy = 0;           ///< its E(s)
  double initial_distortion = 0;  ///< of the k_init point map, fraction of the diameter
  bool refined = false;        ///< went through ZoomOut
  double distortion_mean = 0;  ///< after ZoomOut, fraction of the diameter
  bool identity = false;       ///< the map is the identity (never accepted)
  bool accepted = false;
};

struct ZoomOutResult {
  SymmetryResult result;
  std::vector<ZoomOutCandidate> candidates;
  operator SymmetryResult() const { return result; }
};

/// Self-symmetry by functional maps: C_0 = diag(±1) on k_init eigenfunctions, then ZoomOut
/// (Melzi et al. 2019, Alg. 1): point map T = NN(Φ_k C, Φ_k), C = Φ_{k+step}ᵀ M Π_T Φ_{k+step},
/// until k_final; the last point map is the dense map.
ZoomOutResult zoomout_symmetries(const TriMesh& mesh, const ZoomOutOptions& options = {},
                                 const ProgressFn& progress = {});

/// One ZoomOut refinement of a point map T0 (self-map) from k_init to k_final (Alg. 1).
/// \param[in] basis  eigenbasis with at least k_final eigenfunctions
struct ZoomOutRefineOptions {
  int k_final = 200;  ///< as ZoomOutOptions::k_final
  int step = 10;      ///< as ZoomOutOptions::step
  /// Project each functional map onto the involutive orthogonal matrices (C = Cᵀ, C² = I),
  /// as the map of an isometric reflection must be.
  bool involution = false;
  /// Vertices on which the intermediate point maps are sought (empty: all; at least 2 k_final
  /// rows are needed for the least-squares fit), e.g. zoomout_subsample().
  std::vector<int> subsample;
  /// With a mesh (the basis's), once k >= local_from_k each point map is sought near the
  /// previous one instead of among all vertices: within local_rings rings of the previous
  /// image (re-centred while the best lies on the outermost ring). Vertices off the subsample
  /// start from the image of their nearest subsample vertex (in rings). ZoomOut's map moves
  /// little once k is past a few dozen, and the exhaustive search is most of its cost.
  const TriMesh* mesh = nullptr;
  int local_rings = 0;     ///< 0: every search exhaustive
  int local_from_k = 60;
};

/// Deterministic, spread-out vertex subset for ZoomOutRefineOptions::subsample: Euclidean
/// farthest points from vertex 0, max(count, 2 k_final) of them; empty when count <= 0 or the
/// subset would not be smaller than the mesh.
std::vector<int> zoomout_subsample(const TriMesh& mesh, int count, int k_final);
/// C = Φ_kᵀ M Π_T Φ_k: the functional map of the vertex self-map T (T[v] the image of v) on the
/// first k eigenfunctions, the start zoomout_refine takes (the polish: k = k_init).
/// \throws InvalidInput when T is not a map of the basis's vertices or k is out of [1, #functions].
Eigen::MatrixXd functional_map(const LaplaceEigenbasis& basis, const std::vector<int>& T, int k);
std::vector<int> zoomout_refine(const LaplaceEigenbasis& basis, const Eigen::MatrixXd& C0,
                                const ZoomOutRefineOptions& options);

/// Sub-vertex images of a vertex self-map ("precise maps", after Ezuz & Ben-Chen 2017): the
/// map's functional map C = Φᵀ M Π Φ on the basis, then each vertex x goes to the point p of
/// the faces round map[x] whose interpolated embedding Φ(p) is nearest to Φ(x) C: ZoomOut's
/// own nearest-neighbour step without its rounding to a vertex. Carried to a finer mesh, that
/// rounding (a fraction of a coarse edge) would stay. Michael0 Loop-subdivided to 20k vertices,
/// detected on a 5k copy: d_C 0.0036 carried as a vertex map, 0.0029 with these (0.0028 at
/// full resolution). On the 5k meshes themselves, snapping them back to vertices gains nothing.
/// \throws InvalidInput when the map or the basis does not fit the mesh.
std::vector<SurfacePoint> precise_map_images(const TriMesh& mesh, const LaplaceEigenbasis& basis,
                                             const std::vector<int>& map);

/// isosym's detection with each non-identity dense map then refined by ZoomOut, started from
/// the map's own functional map on k_init eigenfunctions (so the signs, the rotations and the
/// group come from isosym, the last digits of accuracy from the spectral refinement). A
/// refined map replaces the original only when its mean sample distortion is lower; the
/// result is re-measured as every method's (measure_symmetries).
SymmetryResult refine_symmetries_spectrally(const TriMesh& mesh, const SymmetryResult& detected,
                                            const ZoomOutOptions& options = {},
                                            const ProgressFn& progress = {});
/// The same with the eigenbasis computed beforehand (at least min(k_final, #V - 1)
/// eigenfunctions, e.g. from spectral_refinement_eigen_options), so that it can be computed
/// while detect_symmetries runs. \throws InvalidInput when the basis is too small.
SymmetryResult refine_symmetries_spectrally(const TriMesh& mesh, const SymmetryResult& detected,
                                            const LaplaceEigenbasis& basis,
                                            const ZoomOutOptions& options = {},
                                            const ProgressFn& progress = {});
/// The same reading and filling the caller's distance-map cache (its solver on this very mesh
/// object), e.g. the one detect_symmetries filled: the maps it already holds are not solved
/// again. The result does not depend on what it holds.
/// \throws InvalidInput when the basis is too small or the cache's solver is on another mesh.
SymmetryResult refine_symmetries_spectrally(const TriMesh& mesh, const SymmetryResult& detected,
                                            const LaplaceEigenbasis& basis, DistanceMapCache& cache,
                                            const ZoomOutOptions& options = {},
                                            const ProgressFn& progress = {});
/// The eigenbasis refine_symmetries_spectrally computes: options.eigen with count k_final.
EigenOptions spectral_refinement_eigen_options(const TriMesh& mesh, const ZoomOutOptions& options);

// --- Canonical forms --------------------------------------------------------------------

struct CanonicalFormOptions {
  std::function<void(const std::string&)> log;
  int dim = 2;           ///< embedding dimension (2 or 3; the paper's Figs. 7-8)
  int samples = 300;     ///< FPS samples embedded by SMACOF (their full geodesic matrix)
  int smacof_iterations = 300;
  int normals = 64;      ///< extra reflection normals from a Fibonacci sphere (dim 3) or
                         ///< evenly spaced angles (dim 2), besides the principal axes
  int max_rotation_order = 8;  ///< rotations by 2π k/m, m <= this, about the principal axes
  int icp_iterations = 30;
  /// A transform is a symmetry when its ICP residual (mean distance from each transformed
  /// sample to its nearest sample) is at most this fraction of the embedding's diameter.
  double accept_residual = 0.025;
  MapMeasureOptions measure;
};

struct CanonicalCandidate {
  Eigen::MatrixXd Q;     ///< dim by dim orthogonal transform (about the centroid)
  bool reflection = false;
  double residual = 0;   ///< fraction of the embedding's diameter
  bool accepted = false;
};

struct CanonicalFormResult {
  SymmetryResult result;
  Eigen::MatrixXd embedding;          ///< samples by dim canonical form (centred)
  double normalized_stress = 0;       ///< of the SMACOF embedding
  std::vector<CanonicalCandidate> candidates;  ///< distinct ICP optima, best first
  operator SymmetryResult() const { return result; }
};

/// Canonical forms: SMACOF of the sample geodesic matrix into R^dim, every vertex placed in
/// the same space from its distances to the samples (out-of-sample least squares), an
/// extrinsic symmetry search there, pulled back to a dense map by nearest embedded vertex.
CanonicalFormResult canonical_form_symmetries(const TriMesh& mesh,
                                              const CanonicalFormOptions& options = {},
                                              const ProgressFn& progress = {});

// --- One interface ----------------------------------------------------------------------

struct MethodOptions {
  SymmetryOptions isosym;
  OvsjanikovOptions ovsjanikov;
  CanonicalFormOptions canonical;
  ZoomOutOptions zoomout;
  /// A mesh with more vertices than this is detected on its simplification to
  /// `simplified_vertices` (simplify_mesh); the maps are carried back (SelfMapTransfer) and
  /// measured on the full mesh (zoomout.measure). Interpolated geodesics cache one distance map
  /// per touched vertex, so time and memory grow faster than the vertex count: michael0
  /// subdivided to 20k vertices took 19 s and 435 MB at full resolution. 0: never simplify.
  int simplify_above = 10000;
  int simplified_vertices = 5000;
  /// A mesh with fewer vertices than this is detected on a copy midpoint-subdivided (each
  /// face split in four, subdivide_midpoint) until it has at least this many: the same
  /// surface, with room for the samples and finer geodesics. The maps are carried back and
  /// measured on the mesh. A 12-vertex icosahedron read 24 of its 120 symmetries on itself,
  /// all 120 on a 642-vertex copy; an 8-vertex cube 2 of 48, 48 on 1538. 0: never.
  int subdivide_below = 500;
  /// When maps found on the copy carry back too distorted and are dropped, the mesh is
  /// simplified once more, shortest edges first (CollapseCost::kEdgeLength), and that copy's
  /// result is kept if more symmetries survive (SHREC'07 tables Loop-subdivided: C1 -> C2×C2).
  bool even_copy_retry = true;
  /// When both copies keep nothing but the identity, the mesh is simplified once more to this
  /// many vertices (if it has more), and that result kept if it finds more. 0: never.
  int larger_copy_vertices = 8000;
};

/// "isosym" (detect_symmetries, then refine_symmetries_spectrally: the default pipeline),
/// "isosym-gmds" (detect_symmetries alone: the paper's pipeline), "ovsjanikov",
/// "canonical" (R^2), "canonical3" (R^3), "zoomout".
std::vector<std::string> method_names();

/// Runs one method by name. \throws InvalidInput on an unknown name.
SymmetryResult detect_symmetries_with(const std::string& method, const TriMesh& mesh,
                                      const MethodOptions& options = {},
                                      const ProgressFn& progress = {});

}  // namespace isosym
