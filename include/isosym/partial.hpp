// SPDX-License-Identifier: MPL-2.0
// Partial intrinsic symmetry (paper Sec. 5, 6.4; Eqs. 18-31, Prop. 2): a fuzzy part u on which
// a self-map is nearly isometric, traded off against the area dropped and the boundary length.
#pragma once

#include "isosym/common.hpp"
#include "isosym/eval.hpp"
#include "isosym/geodesic.hpp"
#include "isosym/mesh.hpp"
#include "isosym/symmetry.hpp"

#include <Eigen/Core>

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace isosym {

struct PartialOptions {
  /// λ0: the largest fraction of the area the part may drop (constraint of Eqs. 28, 31).
  double partiality = 0.3;
  /// η: weight of the boundary-length regulariser r(u) (lengths in units of sqrt(area)).
  double eta = 0.02;
  /// τ, as a fraction of the diameter: a vertex is worth dropping when its RMS distortion
  /// against the part exceeds τ. Eq. 28 alone always spends the whole budget λ0 (dropping any
  /// area lowers the distortion); a price per dropped area, τ², makes the part drop only what
  /// is asymmetric, so λ0 is an upper bound and not the answer. 0 (the default): τ is set from
  /// the start map, tolerance_factor × its noise level. A fixed τ fits one map quality only:
  /// on TOSCA shapes with a foot cut off (bench_partial) the best fixed τ ranged from 0.003 to
  /// 0.0075, 0.003 dropped a quarter of the symmetric part of michael1 and cat1 (maps twice as
  /// distorted as michael0's), and the generated humanoid without a leg needs τ <= 0.02.
  double tolerance = 0;
  /// With tolerance = 0: τ = this factor × the start map's noise level, the area-weighted
  /// median over the vertices of the median over the samples of |e_jv| (Eq. 31). Medians both
  /// ways, since an asymmetric part spoils a row (its samples' images) and a column (its
  /// vertices' images) of e. 3: IoU 0.83-0.96 on michael0, david0, victoria0, cat0, horse0,
  /// centaur0 with a foot cut off (2.5 and 3.5 score alike on average); at 4 the generated
  /// humanoid without a leg keeps its other leg (its start map is compromised by the cut).
  double tolerance_factor = 3.0;
  /// With tolerance = 0: τ is at least this many mean edge lengths (over the diameter). A map
  /// of an exact symmetry has next to no noise, and τ set from it alone drops whatever the
  /// discretisation leaves: cone3's 120° turn (noise 0.00012 of the diameter, τ 0.012 of an
  /// edge) dropped 11% of the surface round a corner, TOSCA cat0 and dog0 uncut 1.4% and 1.2%
  /// (0%, 0.9% now). Every row of bench_partial (a foot cut off, at 5k, on 20k copies and at
  /// full resolution) is unchanged at 0.15; at 0.2 the copies lost IoU (michael0 0.864 -> 0.784).
  double tolerance_floor_edges = 0.15;
  /// Width of the bump h around 0.5 (Eq. 31): a narrow bump sampled at vertices lets a crisp u
  /// hide its boundary (h(0) = h(1) ≈ 0), so the default is wide, h(0)/h(0.5) = e^-1.
  double bump_width = 0.5;
  /// Passes of area-weighted 1-ring averaging of the signed distortions e_jv (Eq. 31) before
  /// they are squared: the dense map is vertex-valued, so its errors carry a ± half-edge
  /// rounding that cancels in the mean while a genuine asymmetry (a smooth displacement)
  /// survives. Thins the upper tail of the symmetric part's distortion (michael0: 99.9th
  /// percentile of the vertex-to-vertex RMS 0.0118 -> 0.0086 of the diameter after 8 passes),
  /// so τ can be lower without false drops (without it, τ = 0.003 dropped 2-5% of michael0's,
  /// victoria0's and cat0's symmetric part; with 4 passes, under 0.3%).
  int asymmetry_smoothing = 4;
  /// After each g-step, also restart the u-step from the new map's asymmetry, and from its
  /// union with the current part, and keep the lowest objective. The boundary term makes
  /// every crisp part a local minimum of the u-step (raising a dropped vertex next to kept
  /// ones lifts h and |∇u| at once), so without it a region dropped for an error of the first
  /// map stays dropped after the g-step has mended the map (david0: 44 vertices of the
  /// shoulder, final distortion 0.0008 of the diameter; centaur0: the face, 0.001).
  bool restart_membership = true;
  /// Before each g-step, this fraction of the part's samples (those whose images agree best
  /// with the part, at least 8) re-seeds the images of the others that lie more than R from
  /// where the trusted ones place them (PartialSymmetrySolver::solve). With one leg of the
  /// generated humanoid removed, its full map folds both legs onto themselves, and the u-step
  /// keeps part of that fold (locally isometric). Foot-cut IoU (bench_partial) at 0.25 / 0.4 /
  /// 0.65 / 1.0: michael1 0.20 / 0.20 / 0.82 / 0.64, dog0 0.41 / 0.88 / 0.88 / 0.92, david0
  /// 0.91 / 0.93 / 0.89 / 0.83, victoria0 0.87 / 0.86 / 0.92 / 0.88; at 1.0 the humanoid
  /// keeps its fold (part 0.68 of the area instead of 0.88).
  double trusted_fraction = 0.65;
  /// After the minimisation, a patch the map keeps in place (map_fixed_faces at R/2: corners
  /// moved less than R/2, turning sense kept; connected, larger than a geodesic disc of radius
  /// R) leaves the part, u = 0 at its corners: an isometry of a connected part that fixes an
  /// open set is the identity, so a part on which the start's non-identity symmetry acts holds
  /// none (SHREC'07 human 9: the reflection of its legs and torso maps the left arm onto
  /// itself, and the u-step kept it; the smaller patches about a rotation's poles stay). The
  /// part may then drop more than λ0: the patches go whatever the budget.
  bool drop_fixed_patches = true;
  int outer_iterations = 8;      ///< alternations u-step / g-step, at most
  double outer_tolerance = 0.03; ///< stop when an alternation lowers the objective by less (relative)
  int u_iterations = 150;        ///< projected-gradient steps per u-step
  double u_tolerance = 1e-7;     ///< stop a u-step when the relative objective decrease is below
  int gmds_iterations = 12;      ///< weighted GMDS steps per g-step (Eq. 30)
  double gmds_weight_sigma = 0.5;  ///< the detector's stress weights, multiplied by u_i u_j
};

/// Crisp summary of a fuzzy part: the part is {u >= 0.5}.
struct PartialResult {
  Eigen::VectorXd membership;              ///< u per vertex in [0, 1]
  std::vector<int> map;                    ///< g(v) for v in the part, -1 outside
  std::vector<int> full_map;               ///< g(v) for every vertex
  std::vector<SurfacePoint> sample_images; ///< refined images of the samples
  double area_fraction = 0;                ///< area of the part / total area
  double fuzzy_partiality = 0;             ///< p(u) = Σ (1 - u_i) a_i
  double boundary_length = 0;              ///< length of the level set u = 0.5, absolute
  double boundary_length_relative = 0;     ///< the same / sqrt(area)
  double tolerance = 0;                    ///< τ used (fraction of the diameter)
  double start_asymmetry_median = 0;       ///< median RMS distortion of the start map, / diameter
  double distortion_max = 0;               ///< over sample pairs inside the part, / diameter
  double distortion_mean = 0;
  double full_distortion_max = 0;          ///< the starting full map over all sample pairs
  double full_distortion_mean = 0;
  /// Per vertex: RMS distortion of the final map against the part's samples (the e_jv of
  /// Eq. 31 weighted by the samples' areas and memberships), fraction of the diameter.
  Eigen::VectorXd part_asymmetry;
  /// Per vertex: the same for the sample whose Voronoi cell holds it, as the source of the
  /// pairs (its image against the part's vertices).
  Eigen::VectorXd cell_asymmetry;
  std::vector<double> objective;           ///< after every accepted step (non-increasing)
  int iterations = 0;                      ///< projected-gradient steps in all
  std::map<std::string, double> timings_s;
};

/// Alternating minimisation of Eq. 28 for one (λ0, η). Holds the mesh's geodesic solver, the
/// samples' distance maps and a distance-map cache, so a sweep pays for them once.
class PartialSymmetrySolver {
 public:
  /// `full`: a detection result on `mesh` (its samples are reused); `symmetry`: the index of
  /// the full-symmetry candidate whose local asymmetry initialises u.
  PartialSymmetrySolver(const TriMesh& mesh, const SymmetryResult& full, int symmetry);
  /// For a large mesh: `full` was detected on `coarse`, a simplified copy of `mesh`
  /// (simplified_copy); for a coarse one, a subdivided copy (PartialStartOptions::
  /// subdivide_below). The minimisation runs on the copy; solve() carries each result to
  /// `mesh`: u interpolated at each vertex's closest point on the copy, the map by
  /// SelfMapTransfer with sub-vertex images (precise_map_images on the copy's eigenbasis,
  /// computed here: michael0 at 20k without a foot, d_C in the part 0.0040 -> 0.0034), the part's area, partiality and boundary length measured on `mesh`, the
  /// per-vertex asymmetries interpolated, the sample images moved to the nearest vertices of
  /// `mesh`; the distortions stay those measured on the copy's samples. Both meshes must
  /// outlive the solver.
  PartialSymmetrySolver(const TriMesh& mesh, const TriMesh& coarse, const SymmetryResult& full, int symmetry);
  ~PartialSymmetrySolver();
  PartialResult solve(const PartialOptions& options) const;
  /// Vertices of the mesh the minimisation runs on (the copy's, or the mesh's own).
  int working_vertices() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
  PartialResult solve_on_working_mesh(const PartialOptions& options) const;
};

/// Detection settings for the full candidate a partial symmetry starts from: a cut shape's
/// full map is worse than a whole shape's, so candidates up to 5% of the diameter are accepted,
/// and only the best is needed, so the search stops after 4 rejections in a row; the kept maps
/// are not settled (gmds_settle_iterations 0), the partial solver refines its start itself;
/// a map may keep in place as much area as the part may drop by default (max_fixed_patch =
/// PartialOptions::partiality, 0.3: the partnerless part may map onto itself, but a map keeping
/// more in place is no λ0-partial symmetry; SHREC'07 human 9's leg swap keeps 0.32-0.37).
SymmetryOptions partial_start_options();
/// The non-identity symmetry with the least mean distortion (the default start), or -1; with
/// `kind` ("reflection", "rotation", ...), the least distorted of that kind.
int least_distorted_symmetry(const SymmetryResult& result, const std::string& kind = "");

/// What `isosym partial` starts from: the full-symmetry detection and a solver on it, both on
/// a simplified copy (simplified_copy) when the mesh has more than `simplify_above` vertices,
/// on a subdivided one when it has fewer than `subdivide_below`.
struct PartialStartOptions {
  SymmetryOptions detect = partial_start_options();
  int symmetry = -1;              ///< the candidate to start from; -1: the best of `starts`
  /// With symmetry = -1: solve from each of this many least distorted non-identity candidates
  /// and keep the start whose part has the least objective (Eq. 28, every start at the τ of the
  /// least distorted one, so that the objectives compare); 1 (the default): the least distorted
  /// candidate alone. Eq. 28 is minimised over maps and parts alike, and the least distorted
  /// full map need not start the part of least objective. But the least objective need not be
  /// the symmetry a user means: on SHREC'07 human 9 (detect.max_rejections 6, so that the
  /// search reaches the second candidate) the least distorted full map reflects the legs and
  /// the torso and each arm onto itself, and its part keeps 0.914 of the area at distortion
  /// 0.0099 (objective 0.271), the legs and hips mapped to their partners; started from the
  /// second candidate, the part drops both arms and keeps 0.897 at 0.0063 (objective 0.192),
  /// but that map turns the body half round, front to back, moving the landmarks of the
  /// mid-line 0.12-0.17 of the diameter: on that coarse model the turn is the more isometric.
  int starts = 1;
  int simplify_above = 10000;     ///< as MethodOptions::simplify_above (0: never)
  int simplified_vertices = 5000;
  /// As MethodOptions::subdivide_below (0: never): a mesh with fewer vertices is detected and
  /// solved on a midpoint-subdivided copy, the part and the map carried back to it.
  int subdivide_below = 500;
};
struct PartialStart {
  std::unique_ptr<TriMesh> copy;  ///< the simplified or subdivided copy worked on, or null
  std::string not_simplified;     ///< why a large mesh was not simplified (empty otherwise)
  SymmetryResult full;            ///< detected on the copy when there is one
  int symmetry = -1;              ///< the start candidate; -1 when only the identity was found
  std::unique_ptr<PartialSymmetrySolver> solver;  ///< null when symmetry is -1
  /// The options the start was chosen with; with several starts and τ = 0, τ is fixed to the
  /// least distorted start's (PartialResult::tolerance), so solve further points with these.
  PartialOptions solve_options;
  /// One per start tried (several only with PartialStartOptions::starts > 1 and symmetry = -1).
  struct Trial {
    int symmetry = -1;
    double objective = 0;       ///< the last of PartialResult::objective
    double area_fraction = 0;
    double distortion_mean = 0; ///< of the part, fraction of the diameter
  };
  std::vector<Trial> trials;
  /// The chosen start's solution at solve_options (empty membership when no start was solved).
  PartialResult result;
};
/// The detection and the start of a partial symmetry, solved at `solve_options` from each start
/// tried (PartialStartOptions::starts).
/// \throws InvalidInput when options.symmetry names a candidate that was not found or
///         options.starts < 1.
PartialStart start_partial_symmetry(const TriMesh& mesh, const PartialStartOptions& options = {},
                                    const ProgressFn& progress = {}, const PartialOptions& solve_options = {});

/// One point of a (λ0, η) sweep.
struct PartialSweepPoint {
  double partiality = 0, eta = 0;
  PartialResult result;
  bool pareto = false;  ///< no other point drops less area with less mean distortion
};

/// Solves every (λ0, η) pair of the grids and marks the Pareto-optimal points (dropped area
/// vs mean distortion of the part, both minimised).
std::vector<PartialSweepPoint> partial_symmetry_sweep(const PartialSymmetrySolver& solver,
                                                      const std::vector<double>& partialities,
                                                      const std::vector<double>& etas,
                                                      const PartialOptions& base = {},
                                                      const ProgressFn& progress = {});

// Building blocks (exposed for tests).

/// |∇u|² per triangle from the first fundamental form (Appendix, Eqs. 40-41).
Eigen::VectorXd gradient_norm_squared(const TriMesh& mesh, const Eigen::VectorXd& u);

/// The projection argmin_u Σ a_i (u_i - y_i)² s.t. 0 <= u_i <= 1 and Σ a_i u_i >= keep: by the
/// KKT conditions u_i = clamp(y_i + t, 0, 1) for one shift t >= 0, found by bisection.
Eigen::VectorXd project_box_halfspace(const Eigen::VectorXd& y, const Eigen::VectorXd& a,
                                      double keep);

/// Length of the level set {u = level}, piecewise linear over the triangles.
double level_set_length(const TriMesh& mesh, const Eigen::VectorXd& u, double level = 0.5);

/// A mesh with a geodesic ball removed (test data for partial symmetry, issue 4).
struct CutMesh {
  MatrixV V;
  MatrixF F;
  std::vector<int> new_to_old;  ///< vertex k of the cut mesh is vertex new_to_old[k] of the input
  int removed_vertices = 0;
};

/// Removes the vertices within `radius_relative` · sqrt(area) (geodesically) of `vertex` and
/// keeps the largest remaining component. \throws InvalidInput on a bad vertex or radius, or
/// when nothing would remain.
CutMesh cut_geodesic_ball(const TriMesh& mesh, int vertex, double radius_relative);

/// A partial symmetry scored against the ground truth of a cut shape (issue 4's targets).
struct CutPartScore {
  double iou = 0;   ///< of the dropped region {u < 0.5} with the ideal one (mirror removed)
  double kept = 0;  ///< fraction kept of the vertices whose mirror survived
  double d_c = 0;   ///< of the full map on the ground-truth pairs inside the part
  /// Per vertex of the cut mesh: 0 no ground truth, 1 its mirror was removed, 2 it survived.
  std::vector<int> state;
};

/// Scores `part` on `cut` (made from a mesh with `truth`, the 0-based mirror pairs of the
/// whole mesh); `geodesics` is the cut mesh's solver, `diameter` its diameter.
CutPartScore score_part_on_cut(const GeodesicSolver& geodesics, const CutMesh& cut, int whole_vertices,
                               const GroundTruthPairs& truth, const PartialResult& part, double diameter);

}  // namespace isosym
