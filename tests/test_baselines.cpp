// SPDX-License-Identifier: MPL-2.0
// Baselines (issue 6): measurement of dense maps, Ovsjanikov et al. 2008, canonical forms,
// functional maps + ZoomOut, and the one-interface dispatcher; generated shapes first, then
// real TOSCA data (skipped visibly without ../shared).
#include "isosym/baselines.hpp"
#include "isosym/eval.hpp"
#include "isosym/io.hpp"
#include "isosym/shapes.hpp"
#include "isosym/spectral.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <set>

namespace isosym {
namespace {

// Mean geodesic error of `map` against the exact permutation `truth`, over the diameter.
double map_error(const TriMesh& mesh, const std::vector<int>& map, const std::vector<int>& truth,
                 double diameter) {
  GroundTruthPairs gt;
  for (int v = 0; v < mesh.num_vertices(); v += 7) {
    gt.src.push_back(v);
    gt.dst.push_back(truth[v]);
  }
  const GeodesicSolver solver(mesh);
  return evaluate_map(solver, map, gt, diameter).d_c;
}

// Least error of the orientation-reversing maps of r against `truth` (1 if none).
double best_reflection_error(const TriMesh& mesh, const SymmetryResult& r, const std::vector<int>& truth) {
  double best = 1;
  for (size_t k = 1; k < r.symmetries.size(); ++k)
    if (r.symmetries[k].orientation_reversing)
      best = std::min(best, map_error(mesh, r.symmetries[k].map, truth, r.diameter));
  return best;
}

int count_kind(const SymmetryResult& r, const std::string& kind) {
  int c = 0;
  for (const auto& s : r.symmetries) c += s.kind == kind;
  return c;
}

GeneratedShape small_humanoid() {
  HumanoidOptions o;
  o.target_vertices = 3000;
  return make_humanoid(o);
}

TEST(BaselineMeasure, ExactMirrorIsAReflectionOfGroupC2) {
  const GeneratedShape g = small_humanoid();
  const TriMesh mesh(g.V, g.F);
  MapMeasureOptions o;
  o.samples = 64;
  // The identity and a duplicate of the mirror are dropped: identity + one reflection remain.
  const SymmetryResult r = measure_symmetries(mesh, {g.symmetries[0], g.symmetries[1], g.symmetries[1]}, o);
  ASSERT_EQ(r.symmetries.size(), 2u);
  EXPECT_EQ(r.symmetries[1].kind, "reflection");
  EXPECT_TRUE(r.symmetries[1].orientation_reversing);
  EXPECT_EQ(r.group.name, "C2");
  EXPECT_LT(r.symmetries[1].distortion_mean, 0.01 * r.diameter);
  EXPECT_THROW(measure_symmetries(mesh, {std::vector<int>(3, 0)}, o), InvalidInput);
}

TEST(BaselineNearestRows, KdTreeAndBruteForceAgree) {
  Eigen::MatrixXd data = Eigen::MatrixXd::Random(500, 20), query = Eigen::MatrixXd::Random(50, 20);
  const std::vector<int> high = nearest_rows(query, data);
  for (int q = 0; q < 50; ++q) {
    Eigen::Index arg;
    (data.rowwise() - query.row(q)).rowwise().squaredNorm().minCoeff(&arg);
    EXPECT_EQ(high[q], arg);
  }
  const Eigen::MatrixXd d3 = data.leftCols(3), q3 = query.leftCols(3);
  const std::vector<int> low = nearest_rows(q3, d3);
  for (int q = 0; q < 50; ++q) {
    Eigen::Index arg;
    (d3.rowwise() - q3.row(q)).rowwise().squaredNorm().minCoeff(&arg);
    EXPECT_EQ(low[q], arg);
  }
}

// Paper Sec. 7.2: the rotations of the pentapus act trivially on every simple eigenfunction
// (E = 0 for the all-plus signature, like the identity); one reflection signature has E = 0
// too, all others are far higher; so 2 of the 10 symmetries are found.
TEST(BaselineOvsjanikov, PentapusRotationsAreInvisibleOnlyTwoOfTenFound) {
  const GeneratedShape g = make_pentapus();
  const TriMesh mesh(g.V, g.F);
  const OvsjanikovResult r = ovsjanikov_symmetries(mesh);
  ASSERT_GE(r.signatures.size(), 3u);
  std::printf("pentapus: %zu simple eigenfunctions, E sorted %.3g %.3g %.3g; %zu symmetries, group %s\n",
              r.eigenfunctions.size(), r.signatures[0].energy, r.signatures[1].energy,
              r.signatures[2].energy, r.result.symmetries.size(), r.result.group.name.c_str());
  EXPECT_EQ(r.signatures[0].energy, 0.0);  // identity = every rotation
  EXPECT_LT(r.signatures[1].energy, 1e-6);  // the reflection signature
  EXPECT_GT(r.signatures[2].energy, 0.1);   // clearly apart from the rest
  EXPECT_EQ(r.result.symmetries.size(), 2u);
  EXPECT_EQ(count_kind(r.result, "rotation"), 0);
}

TEST(BaselineOvsjanikov, HumanoidReflectionFound) {
  const GeneratedShape g = small_humanoid();
  const TriMesh mesh(g.V, g.F);
  OvsjanikovOptions o;
  o.measure.samples = 64;
  const OvsjanikovResult r = ovsjanikov_symmetries(mesh, o);
  const double e = best_reflection_error(mesh, r.result, g.symmetries[1]);
  std::printf("humanoid ovsjanikov: %zu symmetries, reflection error %.5f\n", r.result.symmetries.size(), e);
  EXPECT_LT(e, 0.05);
}

// The tests run ZoomOut to k = 60 in steps of 5 (the defaults, 100 in steps of 4, are what the
// dataset table uses) to stay within the test-time budget.
ZoomOutOptions quick_zoomout() {
  ZoomOutOptions o;
  o.k_final = 60;
  o.step = 5;
  o.candidates = 8;
  o.refine = 2;
  o.measure.samples = 64;
  return o;
}

TEST(BaselineZoomOut, HumanoidReflectionFound) {
  const GeneratedShape g = small_humanoid();
  const TriMesh mesh(g.V, g.F);
  const ZoomOutResult r = zoomout_symmetries(mesh, quick_zoomout());
  const double e = best_reflection_error(mesh, r.result, g.symmetries[1]);
  std::printf("humanoid zoomout: %zu symmetries, reflection error %.5f\n", r.result.symmetries.size(), e);
  EXPECT_LT(e, 0.01);
  EXPECT_EQ(r.result.group.name, "C2");
}

TEST(BaselineZoomOut, PentapusRotationsNotFound) {
  // A diagonal C_0 cannot express a rotation: on the 2-D eigenspaces of D5 it is a rotation
  // matrix, not a sign.
  const GeneratedShape g = make_pentapus();
  const TriMesh mesh(g.V, g.F);
  const ZoomOutResult r = zoomout_symmetries(mesh, quick_zoomout());
  std::printf("pentapus zoomout: %zu symmetries, group %s\n", r.result.symmetries.size(),
              r.result.group.name.c_str());
  EXPECT_EQ(count_kind(r.result, "rotation"), 0);
  EXPECT_LT(r.result.symmetries.size(), 10u);
}

// The first `count` eigenpairs of the mesh with the default options otherwise.
LaplaceEigenbasis first_eigenpairs(const TriMesh& mesh, int count) {
  EigenOptions eo;
  eo.count = count;
  return laplace_eigenbasis(mesh, eo);
}

// The functional map of the exact mirror `truth` on the first k0 eigenfunctions, plus noise
// (uniform in ±0.25, seeded): a start ZoomOut must recover from.
Eigen::MatrixXd noisy_mirror_start(const LaplaceEigenbasis& basis, const std::vector<int>& truth, int k0,
                                   unsigned seed) {
  const Eigen::MatrixXd C0 = functional_map(basis, truth, k0);
  std::srand(seed);
  return C0 + 0.25 * Eigen::MatrixXd::Random(k0, k0);
}

// The functional map of the identity is I (the basis is M-orthonormal); the exact mirror's is
// near an involution (C² ≈ I on the first functions); a map of another size or with an image
// out of range is refused.
TEST(BaselineZoomOut, FunctionalMapOfTheIdentityAndTheMirror) {
  const GeneratedShape g = small_humanoid();
  const TriMesh mesh(g.V, g.F);
  const LaplaceEigenbasis basis = first_eigenpairs(mesh, 30);
  const int n = mesh.num_vertices();
  std::vector<int> id(n);
  std::iota(id.begin(), id.end(), 0);
  const Eigen::MatrixXd I = functional_map(basis, id, 20);
  ASSERT_EQ(I.rows(), 20);
  EXPECT_LT((I - Eigen::MatrixXd::Identity(20, 20)).cwiseAbs().maxCoeff(), 1e-8);
  const Eigen::MatrixXd C = functional_map(basis, g.symmetries[1], 10);
  const double off_involution = (C * C - Eigen::MatrixXd::Identity(10, 10)).norm();
  std::printf("humanoid mirror: |C^2 - I| = %.4f on 10 functions\n", off_involution);
  EXPECT_LT(off_involution, 0.1);
  EXPECT_THROW(functional_map(basis, std::vector<int>(n - 1, 0), 10), InvalidInput);
  std::vector<int> bad = id;
  bad[3] = n;
  EXPECT_THROW(functional_map(basis, bad, 10), InvalidInput);
  EXPECT_THROW(functional_map(basis, id, 31), InvalidInput);
}

// Involutive ZoomOut: from a noisy functional map of the humanoid's mirror, projecting each
// C onto the involutions (C = Cᵀ, C² = I) gives a map that is its own inverse far more
// closely, and no less accurate, than plain ZoomOut from the same start.
TEST(BaselineZoomOut, InvolutiveProjectionGivesAnInvolution) {
  const GeneratedShape g = small_humanoid();
  const TriMesh mesh(g.V, g.F);
  const LaplaceEigenbasis basis = first_eigenpairs(mesh, 60);
  const int n = mesh.num_vertices();
  const std::vector<int>& truth = g.symmetries[1];
  const Eigen::MatrixXd C0 = noisy_mirror_start(basis, truth, 20, 7);
  const auto run = [&](bool involution) { return zoomout_refine(basis, C0, {60, 5, involution, zoomout_subsample(mesh, 400, 60)}); };
  const std::vector<int> plain = run(false), invol = run(true);
  const GeodesicSolver solver(mesh);
  const double diameter = approximate_geodesic_diameter(solver);
  const auto involution_error = [&](const std::vector<int>& T) {
    std::vector<int> TT(n), id(n);
    for (int v = 0; v < n; ++v) TT[v] = T[T[v]];
    std::iota(id.begin(), id.end(), 0);
    return map_error(mesh, TT, id, diameter);
  };
  const double e_plain = map_error(mesh, plain, truth, diameter), e_invol = map_error(mesh, invol, truth, diameter);
  const double i_plain = involution_error(plain), i_invol = involution_error(invol);
  std::printf("humanoid zoomout from a noisy C0: error %.5f / %.5f, T∘T error %.5f / %.5f (plain / involutive)\n",
              e_plain, e_invol, i_plain, i_invol);
  EXPECT_LT(e_invol, 0.01);
  EXPECT_LE(e_invol, e_plain * 1.05);
  EXPECT_LT(i_invol, 0.5 * i_plain);
}

// The local search (each point map sought near the previous one) finds the map the
// exhaustive search does, from the same noisy start: almost the same images, no less accurate.
TEST(BaselineZoomOut, LocalSearchFollowsTheExhaustiveOne) {
  const GeneratedShape g = small_humanoid();
  const TriMesh mesh(g.V, g.F);
  const LaplaceEigenbasis basis = first_eigenpairs(mesh, 80);
  const int n = mesh.num_vertices();
  const std::vector<int>& truth = g.symmetries[1];
  const Eigen::MatrixXd C0 = noisy_mirror_start(basis, truth, 20, 11);
  const std::vector<int> subsample = zoomout_subsample(mesh, 400, 80);
  ZoomOutRefineOptions exhaustive{80, 5, true, subsample};
  ZoomOutRefineOptions local = exhaustive;
  local.mesh = &mesh;
  local.local_rings = 5;
  local.local_from_k = 40;
  const std::vector<int> a = zoomout_refine(basis, C0, exhaustive), b = zoomout_refine(basis, C0, local);
  int same = 0;
  for (int v = 0; v < n; ++v) same += a[v] == b[v];
  const GeodesicSolver solver(mesh);
  const double diameter = approximate_geodesic_diameter(solver);
  const double ea = map_error(mesh, a, truth, diameter), eb = map_error(mesh, b, truth, diameter);
  std::printf("zoomout local vs exhaustive search: %d of %d images the same, error %.5f / %.5f\n", same, n, eb, ea);
  EXPECT_GE(same, n * 95 / 100);
  EXPECT_LE(eb, ea * 1.1 + 1e-4);
  // Without the subsample the full-map path is local too.
  ZoomOutRefineOptions full_local = local;
  full_local.subsample.clear();
  ZoomOutRefineOptions full = exhaustive;
  full.subsample.clear();
  const std::vector<int> c = zoomout_refine(basis, C0, full), d = zoomout_refine(basis, C0, full_local);
  int same_full = 0;
  for (int v = 0; v < n; ++v) same_full += c[v] == d[v];
  EXPECT_GE(same_full, n * 95 / 100);
  // The mesh must be the basis's.
  const GeneratedShape other = make_pentapus();
  const TriMesh wrong(other.V, other.F);
  ASSERT_NE(wrong.num_vertices(), n);
  local.mesh = &wrong;
  EXPECT_THROW(zoomout_refine(basis, C0, local), InvalidInput);
}

// Paper Figs. 7-8: in R^2 the human's canonical form shows its reflection (the best ICP
// optimum, with a small residual); in R^3 it does not reliably (a rotation fits better and
// the reflection's residual is higher). The dense pull-back of the R^2 form cannot tell the
// front of the body from the back (they are flattened onto each other), so the map itself
// is measured only on real data below.
TEST(BaselineCanonical, HumanoidReflectionShowsInR2NotInR3) {
  const GeneratedShape g = small_humanoid();
  const TriMesh mesh(g.V, g.F);
  double reflection_residual[2] = {1, 1};
  bool best_is_reflection[2] = {false, false};
  for (int dim : {2, 3}) {
    CanonicalFormOptions o;
    o.dim = dim;
    o.samples = 200;
    o.measure.samples = 64;
    const CanonicalFormResult r = canonical_form_symmetries(mesh, o);
    ASSERT_FALSE(r.candidates.empty());
    best_is_reflection[dim - 2] = r.candidates[0].reflection;
    for (const auto& c : r.candidates)
      if (c.reflection) reflection_residual[dim - 2] = std::min(reflection_residual[dim - 2], c.residual);
    std::printf("humanoid canonical R^%d: stress %.4f, best optimum a %s, reflection residual %.4f, "
                "%zu symmetries\n", dim, r.normalized_stress, r.candidates[0].reflection ? "reflection" : "rotation",
                reflection_residual[dim - 2], r.result.symmetries.size());
    if (dim == 2) {
      EXPECT_GE(r.result.symmetries.size(), 2u);
    }
  }
  EXPECT_TRUE(best_is_reflection[0]);
  EXPECT_LT(reflection_residual[0], 0.015);
  EXPECT_LT(reflection_residual[0], 0.5 * reflection_residual[1]);
}

// The pentapus's geodesic metric is nearly planar (a star), so its R^2 canonical form keeps
// the D5 symmetry: canonical forms do find rotations here (recorded, not a target).
TEST(BaselineCanonical, PentapusRotationsInR2) {
  const GeneratedShape g = make_pentapus();
  const TriMesh mesh(g.V, g.F);
  CanonicalFormOptions o;
  o.measure.samples = 64;
  const CanonicalFormResult r = canonical_form_symmetries(mesh, o);
  std::printf("pentapus canonical R^2: %zu symmetries, group %s, %d classified as rotations\n",
              r.result.symmetries.size(), r.result.group.name.c_str(), count_kind(r.result, "rotation"));
  EXPECT_GE(r.result.symmetries.size(), 2u);
}

// Real data: TOSCA cat0 (the reflection d_C of each baseline against the dataset's pairs).
double tosca_reflection_dc(const std::string& name, const SymmetryResult& r, const TriMesh& mesh) {
  int best = -1;
  for (size_t k = 1; k < r.symmetries.size(); ++k)
    if (r.symmetries[k].orientation_reversing &&
        (best < 0 || r.symmetries[k].distortion_mean < r.symmetries[best].distortion_mean))
      best = static_cast<int>(k);
  if (best < 0) return 1;
  const std::string dir = test::shared_data("tosca_r_bcicp/Dataset/TOSCA_Isometric/vtx_5k/corres");
  const GroundTruthPairs gt = read_ground_truth_pairs(dir + "/" + name + ".vts", dir + "/" + name + ".sym.vts",
                                                      mesh.num_vertices());
  const GeodesicSolver solver(mesh);
  return evaluate_map(solver, r.symmetries[best].map, gt, r.diameter).d_c;
}

TEST(BaselineRealData, ToscaCatReflectionBySpectralBaselinesAndCanonicalR3) {
  const std::string path = test::tosca("cat0");
  ISOSYM_REQUIRE_SHARED(path);
  const TriMesh mesh = read_mesh(path);
  const double ovs = tosca_reflection_dc("cat0", ovsjanikov_symmetries(mesh), mesh);
  ZoomOutOptions zo;
  zo.step = 5;
  const double zoom = tosca_reflection_dc("cat0", zoomout_symmetries(mesh, zo), mesh);
  CanonicalFormOptions co;
  co.dim = 3;
  const double can3 = tosca_reflection_dc("cat0", canonical_form_symmetries(mesh, co), mesh);
  std::printf("cat0 d_C: ovsjanikov %.5f, zoomout %.5f, canonical R^3 %.5f\n", ovs, zoom, can3);
  EXPECT_LT(ovs, 0.012);
  EXPECT_LT(zoom, 0.006);
  EXPECT_LT(zoom, ovs);  // ZoomOut refines the sign-signature map
  EXPECT_LT(can3, 0.01);
}

TEST(BaselineRealData, ToscaMichaelReflectionInR2) {
  const std::string path = test::tosca("michael0");
  ISOSYM_REQUIRE_SHARED(path);
  const TriMesh mesh = read_mesh(path);
  const CanonicalFormResult r = canonical_form_symmetries(mesh);
  ASSERT_FALSE(r.candidates.empty());
  std::printf("michael0 canonical R^2: best optimum a %s (residual %.4f), %zu symmetries, d_C %.5f\n",
              r.candidates[0].reflection ? "reflection" : "rotation", r.candidates[0].residual,
              r.result.symmetries.size(), tosca_reflection_dc("michael0", r.result, mesh));
  EXPECT_TRUE(r.candidates[0].reflection);
  EXPECT_GE(r.result.symmetries.size(), 2u);
}

// The hybrid keeps isosym's group (rotations included) and sharpens the maps spectrally.
TEST(BaselineHybrid, PentapusKeepsD5) {
  const GeneratedShape shape = make_pentapus();
  const TriMesh mesh(shape.V, shape.F);
  const SymmetryResult r = detect_symmetries_with("isosym", mesh);
  EXPECT_EQ(r.group.name, "D5");
  EXPECT_EQ(r.symmetries.size(), 10u);
  EXPECT_EQ(count_kind(r, "rotation"), 4);
}

// The torus's one-parameter family survives the polish: the default pipeline names it as the
// detector does (it read "incomplete", the re-measured maps being many and no finite group).
TEST(BaselineHybrid, TorusStaysContinuousAfterThePolish) {
  const GeneratedShape shape = make_torus();
  const TriMesh mesh(shape.V, shape.F);
  const SymmetryResult r = detect_symmetries_with("isosym", mesh);
  std::printf("torus, default pipeline: %s with %zu maps\n", r.group.name.c_str(), r.symmetries.size());
  EXPECT_EQ(r.group.name, "continuous");
  EXPECT_GE(r.symmetries.size(), 8u);
}

// The departure guard: a patch the polish sends far from where the detected map's sample
// images place it (an arm's tip onto itself, as ZoomOut sent FAUST hands astray) takes its
// detected image back; small moves (an image one ring away) are kept.
TEST(PolishGuard, RevertsAPatchSentAwayAndKeepsSmallMoves) {
  const GeneratedShape shape = make_humanoid({});
  const TriMesh mesh(shape.V, shape.F);
  const GeodesicSolver solver(mesh);
  const std::vector<int>& mirror = shape.symmetries[1];
  const FarthestPointSamples fps = farthest_point_samples(solver, 128);
  std::vector<int> images;
  for (int x : fps.samples) images.push_back(mirror[x]);
  const MatrixXfR I = solver.distance_matrix(images);
  int tip = 0;
  for (int v = 1; v < mesh.num_vertices(); ++v)
    if (mesh.V()(v, 0) > mesh.V()(tip, 0)) tip = v;
  const Eigen::VectorXd d = solver.distances_from({tip});
  const double radius = 3 * fps.covering_radius;
  std::vector<int> polished = mirror;
  std::vector<char> in_patch(mesh.num_vertices(), 0), nudged(mesh.num_vertices(), 0);
  int patch = 0, nudges = 0;
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    if (d[v] < radius) {
      polished[v] = v;  // the tip of one arm onto itself, not onto the other arm
      in_patch[v] = 1;
      ++patch;
    } else if (v % 3 == 0) {
      polished[v] = mesh.vertex_neighbors()[mesh.vv_offsets()[mirror[v]]];
      nudged[v] = 1;
      ++nudges;
    }
  }
  ASSERT_GT(patch, 30);
  std::vector<int> guarded = polished;
  const int reverted = revert_local_departures(fps.maps, I, mirror, guarded, 8, fps.covering_radius);
  int patch_back = 0, nudges_back = 0;
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    if (in_patch[v] && guarded[v] == mirror[v]) ++patch_back;
    if (nudged[v] && guarded[v] == mirror[v]) ++nudges_back;
  }
  std::printf("guard: %d reverted; patch %d of %d back, nudges %d of %d back\n", reverted, patch_back, patch,
              nudges_back, nudges);
  EXPECT_GE(patch_back, patch * 9 / 10);
  EXPECT_LE(nudges_back, nudges / 20);
  EXPECT_EQ(reverted, patch_back + nudges_back);
  // Bad input.
  std::vector<int> short_map(10, 0);
  EXPECT_THROW(revert_local_departures(fps.maps, I, mirror, short_map, 8, 1.0), InvalidInput);
  std::vector<int> out_of_range = mirror;
  out_of_range[0] = mesh.num_vertices();
  EXPECT_THROW(revert_local_departures(fps.maps, I, mirror, out_of_range, 8, 1.0), InvalidInput);
  EXPECT_THROW(revert_local_departures(fps.maps, I, mirror, guarded, 0, 1.0), InvalidInput);
  EXPECT_THROW(revert_local_departures(fps.maps, I.topRows(5), mirror, guarded, 8, 1.0), InvalidInput);
}

// Strays: a vertex whose image jumps away from its ring's images (a dense or spectral map's
// one-off) goes back next to them; a seam, where a ring's images part in two, stays.
TEST(MapSeams, MendsStrayImagesAndLeavesSeams) {
  const GeneratedShape shape = make_humanoid({});
  const TriMesh mesh(shape.V, shape.F);
  const int n = mesh.num_vertices();
  const std::vector<int>& mirror = shape.symmetries[1];
  std::vector<int> exact = mirror;
  EXPECT_EQ(mend_isolated_images(mesh, exact), 0);
  EXPECT_EQ(exact, mirror);
  // Every 97th vertex sent to the image of a vertex 1000 places on: far from its ring's images.
  std::vector<int> strays = mirror;
  std::vector<int> moved;
  for (int v = 0; v < n; v += 97) {
    const int far = mirror[(v + 1000) % n];
    if ((mesh.V().row(far) - mesh.V().row(mirror[v])).norm() < 10 * mesh.edge_lengths().mean()) continue;
    strays[v] = far;
    moved.push_back(v);
  }
  ASSERT_GT(moved.size(), 20u);
  std::vector<int> mended = strays;
  EXPECT_EQ(mend_isolated_images(mesh, mended), static_cast<int>(moved.size()));
  double worst = 0;
  for (int v : moved) worst = std::max(worst, (mesh.V().row(mended[v]) - mesh.V().row(mirror[v])).norm());
  EXPECT_LT(worst, 1.5 * mesh.edge_lengths().maxCoeff());  // back within about an edge of the mirror image
  int changed = 0;
  for (int v = 0; v < n; ++v) changed += mended[v] != strays[v];
  EXPECT_EQ(changed, static_cast<int>(moved.size()));  // nothing else touched
  EXPECT_EQ(mend_isolated_images(mesh, strays, 0.0), 0);  // <= 0: never
  // The upper body mirrored, the lower kept: the seam's rings part in two, and stay so.
  const double cut = 0.5 * (mesh.V().col(1).minCoeff() + mesh.V().col(1).maxCoeff());
  std::vector<int> torn(n);
  for (int v = 0; v < n; ++v) torn[v] = mesh.V()(v, 1) > cut ? mirror[v] : v;
  const int seams = map_seam_edges(mesh, torn);
  std::vector<int> seamed = torn;
  const int touched = mend_isolated_images(mesh, seamed);
  EXPECT_LE(touched, n / 200) << touched;
  EXPECT_GE(map_seam_edges(mesh, seamed), seams - touched);
  std::vector<int> short_map(10, 0);
  EXPECT_THROW(mend_isolated_images(mesh, short_map), InvalidInput);
}

TEST(MapSeams, CountsTheEdgesATornMapPullsApart) {
  const GeneratedShape shape = make_humanoid({});
  const TriMesh mesh(shape.V, shape.F);
  const std::vector<int>& mirror = shape.symmetries[1];
  std::vector<int> identity(mesh.num_vertices());
  std::iota(identity.begin(), identity.end(), 0);
  EXPECT_EQ(map_seam_edges(mesh, identity), 0);
  EXPECT_EQ(map_seam_edges(mesh, mirror), 0);
  // Jitter by one ring (a polished map's rounding) tears nothing at 8 mean edge lengths.
  std::vector<int> nudged = mirror;
  for (int v = 0; v < mesh.num_vertices(); v += 3) nudged[v] = mesh.vertex_neighbors()[mesh.vv_offsets()[mirror[v]]];
  EXPECT_EQ(map_seam_edges(mesh, nudged), 0);
  // The upper body mirrored, the lower body kept: every cut edge off the midline is torn apart
  // by twice its distance from it.
  const double cut = 0.5 * (mesh.V().col(1).minCoeff() + mesh.V().col(1).maxCoeff());
  const double h = mesh.edge_lengths().mean();
  std::vector<int> torn = identity;
  for (int v = 0; v < mesh.num_vertices(); ++v)
    if (mesh.V()(v, 1) > cut) torn[v] = mirror[v];
  int expected = 0;
  for (int e = 0; e < mesh.num_edges(); ++e) {
    const auto& ends = mesh.edges()[e];
    const double limit = 8 * std::max(h, mesh.edge_lengths()[e]);
    if ((mesh.V().row(torn[ends[0]]) - mesh.V().row(torn[ends[1]])).norm() > limit) ++expected;
  }
  const int seams = map_seam_edges(mesh, torn);
  std::printf("torn humanoid: %d seam edges (%d edges)\n", seams, mesh.num_edges());
  EXPECT_EQ(seams, expected);
  // The seam's vertices are the ends of exactly those edges, each once.
  const std::vector<int> ends = map_seam_vertices(mesh, torn);
  EXPECT_TRUE(std::is_sorted(ends.begin(), ends.end()));
  EXPECT_EQ(std::adjacent_find(ends.begin(), ends.end()), ends.end());
  std::vector<char> on_seam(mesh.num_vertices(), 0);
  for (int v : ends) on_seam[v] = 1;
  int edges_within = 0;
  for (int e = 0; e < mesh.num_edges(); ++e) edges_within += on_seam[mesh.edges()[e][0]] && on_seam[mesh.edges()[e][1]];
  EXPECT_GE(edges_within, seams);
  EXPECT_LE(ends.size(), 2u * seams);
  EXPECT_GT(ends.size(), 0u);
  EXPECT_TRUE(map_seam_vertices(mesh, mirror).empty());
  EXPECT_THROW(map_seam_vertices(mesh, std::vector<int>(10, 0)), InvalidInput);
  EXPECT_GT(seams, 16);  // above the polish's limit at this size
  EXPECT_LT(map_seam_edges(mesh, torn, 1e9), 1);
  EXPECT_THROW(map_seam_edges(mesh, std::vector<int>(10, 0)), InvalidInput);
  std::vector<int> out_of_range = identity;
  out_of_range[3] = -1;
  EXPECT_THROW(map_seam_edges(mesh, out_of_range), InvalidInput);
}

namespace {

// A TOSCA shape, its default detection and the eigenbasis the polish works in.
struct DetectedShape {
  TriMesh mesh;
  SymmetryResult detected;
  LaplaceEigenbasis basis;
};
DetectedShape detected_tosca(const std::string& name) {
  DetectedShape d{read_mesh(test::tosca(name)), {}, {}};
  d.detected = detect_symmetries(d.mesh);
  d.basis = laplace_eigenbasis(d.mesh, spectral_refinement_eigen_options(d.mesh, {}));
  return d;
}

}  // namespace

TEST(BaselineHybridRealData, DavidHalfTurnTurnedTheOtherWayPolishesIntoItsReflection) {
  // TOSCA david1's detection finds one map (mean sample distortion 0.012 of the diameter, as
  // isometric as the pose's own reflection): its limbs swapped as by the reflection, its torso
  // and head half-turned front to back. Polished, it tears 35 edges where the two meet, and
  // the seam rule drops it. Turned the reversing way first by the orientation repair, it
  // polishes into the reflection.
  ISOSYM_REQUIRE_SHARED(test::tosca("david1"));
  const auto [mesh, plain, basis] = detected_tosca("david1");
  ASSERT_EQ(plain.symmetries.size(), 2u);
  EXPECT_FALSE(plain.symmetries[1].orientation_reversing);
  ZoomOutOptions keep_all;
  keep_all.drop_seamed_maps = false;
  keep_all.retry_turned_the_other_way = false;
  const SymmetryResult kept = refine_symmetries_spectrally(mesh, plain, basis, keep_all);
  ZoomOutOptions no_retry;
  no_retry.retry_turned_the_other_way = false;
  no_retry.keep_seamless_detected = false;
  const SymmetryResult dropped = refine_symmetries_spectrally(mesh, plain, basis, no_retry);
  // The detected half-turn tears 3 edges, within what the mending allows (4): without the
  // retry it would be mended and kept as the half-turn it is. The retry comes first.
  ZoomOutOptions mend_only;
  mend_only.retry_turned_the_other_way = false;
  const SymmetryResult mended = refine_symmetries_spectrally(mesh, plain, basis, mend_only);
  ASSERT_EQ(mended.symmetries.size(), 2u);
  EXPECT_FALSE(mended.symmetries[1].orientation_reversing);
  const SymmetryResult retried = refine_symmetries_spectrally(mesh, plain, basis, ZoomOutOptions{});
  ASSERT_EQ(kept.symmetries.size(), 2u);
  ASSERT_EQ(retried.symmetries.size(), 2u);
  // d_C of the detected map itself (it is orientation-preserving, so no "reflection" to pick).
  SymmetryResult as_reversing = plain;
  as_reversing.symmetries[1].orientation_reversing = true;
  const double before = tosca_reflection_dc("david1", as_reversing, mesh);
  const double after = tosca_reflection_dc("david1", retried, mesh);
  std::printf("david1: polished as detected tears %d edges; turned the other way first %d, d_C %.4f -> %.4f\n",
              kept.symmetries[1].seam_edges, retried.symmetries[1].seam_edges, before, after);
  EXPECT_GT(kept.symmetries[1].seam_edges, 16);
  EXPECT_EQ(dropped.symmetries.size(), 1u);
  EXPECT_EQ(retried.group.name, "C2");
  EXPECT_EQ(retried.symmetries[1].kind, "reflection");
  EXPECT_LE(retried.symmetries[1].seam_edges, 16);
  EXPECT_GT(before, 0.05);  // 0.061 measured: the half-turned torso
  EXPECT_LT(after, 0.03);   // 0.020 measured: the head stays half-turned
}

TEST(BaselineHybridRealData, CatReflectionTornByThePolishIsMendedFromTheDetectedMap) {
  // TOSCA cat2 raises a front paw to its face, and its reflection maps that leg onto the
  // standing one. The detected dense map tears nothing; ZoomOut tears it where the legs bend
  // (35 edges before the orientation repair, more after), and the seam rule dropped it.
  // Around the tears the polished map now takes the detected images back.
  ISOSYM_REQUIRE_SHARED(test::tosca("cat2"));
  const auto [mesh, detected, basis] = detected_tosca("cat2");
  ASSERT_EQ(detected.symmetries.size(), 2u);
  ASSERT_TRUE(detected.symmetries[1].orientation_reversing);
  EXPECT_EQ(detected.symmetries[1].seam_edges, 0);
  std::string log;
  ZoomOutOptions logged;
  logged.log = [&log](const std::string& line) { log += line + "\n"; };
  const SymmetryResult mended = refine_symmetries_spectrally(mesh, detected, basis, logged);
  ZoomOutOptions keep_all;
  keep_all.drop_seamed_maps = false;
  const SymmetryResult torn = refine_symmetries_spectrally(mesh, detected, basis, keep_all);
  ZoomOutOptions no_mend;
  no_mend.keep_seamless_detected = false;
  const SymmetryResult dropped = refine_symmetries_spectrally(mesh, detected, basis, no_mend);
  ASSERT_EQ(torn.symmetries.size(), 2u);
  const double before = tosca_reflection_dc("cat2", detected, mesh);
  const double after = tosca_reflection_dc("cat2", mended, mesh);
  std::printf("cat2: polished map tears %d edges; mended %d; d_C detected %.4f, mended %.4f\n",
              torn.symmetries[1].seam_edges, mended.symmetries.size() > 1 ? mended.symmetries[1].seam_edges : -1,
              before, after);
  EXPECT_GT(torn.symmetries[1].seam_edges, 16);
  EXPECT_EQ(dropped.symmetries.size(), 1u);
  ASSERT_EQ(mended.symmetries.size(), 2u) << log;
  EXPECT_EQ(mended.group.name, "C2");
  EXPECT_EQ(mended.symmetries[1].kind, "reflection");
  // No more torn edges than the mending allows (a quarter of the seam limit, 16 at 5k).
  EXPECT_LE(mended.symmetries[1].seam_edges, static_cast<int>(ZoomOutOptions{}.mend_detected_seam_fraction * 16));
  EXPECT_NE(log.find("mended"), std::string::npos) << log;
  EXPECT_GT(before, 0.02);  // 0.027 measured
  EXPECT_LT(after, 0.016);  // 0.0118 measured
  // Turned the keeping way, the reflection is 1.9 times as distorted as polished (0.0409
  // against 0.0215 of the diameter) and is refused before its polish; polished all the same,
  // it is refused after it (0.0490), and the same map is kept.
  EXPECT_NE(log.find("not polished"), std::string::npos) << log;
  std::string always_log;
  ZoomOutOptions always;
  always.retry_start_distortion_factor = std::numeric_limits<double>::infinity();
  always.log = [&always_log](const std::string& line) { always_log += line + "\n"; };
  const SymmetryResult retried = refine_symmetries_spectrally(mesh, detected, basis, always);
  EXPECT_EQ(always_log.find("not polished"), std::string::npos) << always_log;
  EXPECT_NE(always_log.find(", refused"), std::string::npos) << always_log;
  ASSERT_EQ(retried.symmetries.size(), mended.symmetries.size());
  for (size_t k = 0; k < retried.symmetries.size(); ++k) EXPECT_EQ(retried.symmetries[k].map, mended.symmetries[k].map);
}

TEST(BaselineHybridRealData, MichaelReflectionSharperThanGmdsAlone) {
  const std::string path = test::tosca("michael0");
  ISOSYM_REQUIRE_SHARED(path);
  const TriMesh mesh = read_mesh(path);
  const SymmetryResult plain = detect_symmetries(mesh);
  const SymmetryResult hybrid = refine_symmetries_spectrally(mesh, plain);
  const double a = tosca_reflection_dc("michael0", plain, mesh), b = tosca_reflection_dc("michael0", hybrid, mesh);
  std::printf("michael0 d_C: isosym-gmds %.5f, isosym %.5f\n", a, b);
  EXPECT_LT(b, a);
  EXPECT_LE(b, 0.004);  // issue 3's median target, met here by the hybrid (0.0032 measured)
}

TEST(BaselineHybridRealData, PolishReadsTheDetectionsDistanceMapsAndGivesTheSameMaps) {
  // The polish's sample images are mostly corners of the refined images, whose maps the
  // detection computed: handed the detection's cache, it solves about 1 in 4 of them again
  // (michael0: 34 of 152 measured) and ends with the same maps.
  const std::string path = test::tosca("michael0");
  ISOSYM_REQUIRE_SHARED(path);
  const TriMesh mesh = read_mesh(path);
  const GeodesicSolver solver(mesh);
  DistanceMapCache shared(solver);
  const SymmetryResult detected = detect_symmetries(mesh, shared);
  const SymmetryResult alone = detect_symmetries(mesh);
  ASSERT_EQ(detected.symmetries.size(), alone.symmetries.size());
  for (size_t k = 0; k < alone.symmetries.size(); ++k)
    EXPECT_EQ(detected.symmetries[k].map, alone.symmetries[k].map) << "symmetry " << k;
  const size_t after_detection = shared.size();
  EXPECT_GT(after_detection, detected.samples.size());  // GMDS's interpolated geodesics are in it
  const LaplaceEigenbasis basis = laplace_eigenbasis(mesh, spectral_refinement_eigen_options(mesh, {}));
  std::vector<char> had(static_cast<size_t>(mesh.num_vertices()));
  for (int v = 0; v < mesh.num_vertices(); ++v) had[static_cast<size_t>(v)] = shared.has(v);
  DistanceMapCache fresh(solver);
  const SymmetryResult own = refine_symmetries_spectrally(mesh, detected, basis, fresh);
  const SymmetryResult reused = refine_symmetries_spectrally(mesh, detected, basis, shared);
  const size_t solved_again = shared.size() - after_detection;
  // What it solved is exactly what it needed and the detection had not.
  size_t needed_new = 0;
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    needed_new += fresh.has(v) && !had[static_cast<size_t>(v)];
    if (fresh.has(v)) {
      EXPECT_TRUE(shared.has(v)) << "vertex " << v;
    }
  }
  EXPECT_EQ(solved_again, needed_new);
  std::printf("michael0: the polish needs %zu maps; %zu not in the detection's cache\n", fresh.size(), solved_again);
  ASSERT_EQ(reused.symmetries.size(), own.symmetries.size());
  for (size_t k = 0; k < own.symmetries.size(); ++k) {
    EXPECT_EQ(reused.symmetries[k].map, own.symmetries[k].map) << "symmetry " << k;
    EXPECT_EQ(reused.symmetries[k].distortion_mean, own.symmetries[k].distortion_mean);
  }
  EXPECT_EQ(reused.group.name, own.group.name);
  EXPECT_LT(solved_again, fresh.size() / 2);
  // A cache on another mesh object is refused, not read.
  const TriMesh copy = mesh;
  EXPECT_THROW(refine_symmetries_spectrally(copy, detected, basis, shared), InvalidInput);
  EXPECT_THROW(detect_symmetries(copy, shared), InvalidInput);
}

TEST(BaselineMethods, DispatchesByNameAndRejectsUnknown) {
  const std::vector<std::string> names = method_names();
  EXPECT_NE(std::find(names.begin(), names.end(), "zoomout"), names.end());
  const TriMesh mesh(make_rectangle().V, make_rectangle().F);
  EXPECT_THROW(detect_symmetries_with("nonsense", mesh), InvalidInput);
}

}  // namespace
}  // namespace isosym

namespace isosym {
namespace {
// How many of the shape's exact symmetries a method recovers: a detected map counts for the
// exact symmetry nearest to it when its mean Euclidean error against it is at most
// `tolerance` of the bounding-box diagonal (as Symmetry.BentPentapusKeepsD5Intrinsically).
int recovered_symmetries(const TriMesh& mesh, const SymmetryResult& r,
                         const std::vector<std::vector<int>>& exact, double tolerance,
                         std::vector<double>* errors = nullptr) {
  std::set<size_t> recovered;
  for (const auto& s : r.symmetries) {
    double best = 1e9;
    size_t k_best = 0;
    for (size_t k = 0; k < exact.size(); ++k) {
      double sum = 0;
      for (int v = 0; v < mesh.num_vertices(); ++v) sum += (mesh.V().row(s.map[v]) - mesh.V().row(exact[k][v])).norm();
      const double e = sum / mesh.num_vertices() / mesh.bounding_box_diagonal();
      if (e < best) {
        best = e;
        k_best = k;
      }
    }
    if (errors) errors->push_back(best);
    if (best <= tolerance) recovered.insert(k_best);
  }
  return static_cast<int>(recovered.size());
}

// The default polish of a detection, with its log.
struct LoggedPolish {
  SymmetryResult polished;
  std::string log;
};
LoggedPolish polish_logged(const TriMesh& mesh, const SymmetryResult& detected, ZoomOutOptions logged = {}) {
  LoggedPolish p;
  logged.log = [&p](const std::string& line) { p.log += line + "\n"; };
  p.polished = refine_symmetries_spectrally(mesh, detected, logged);
  return p;
}
}  // namespace

// Issue 6: all ten elements of D5 on the bent pentapus (the same intrinsic shape as the flat
// one), each within 0.02 of the diagonal of the exact symmetry, come from isosym only.
// Canonical forms in R^2 do name the group D5, but their maps are coarse (mean error
// 0.046-0.052 of the diagonal against the exact maps, geodesic d_C 0.07-0.09; isosym at most
// 0.006): the nearest-neighbour pull-back from an embedding with stress inherits its
// distortion.
TEST(BaselineMethods, OnlyIsosymRecoversAllTenPentapusSymmetries) {
  PentapusOptions po;
  po.bend = 0.6;
  const GeneratedShape g = make_pentapus(po);
  const TriMesh mesh(g.V, g.F);
  for (const std::string method : {"isosym", "canonical", "canonical3", "ovsjanikov", "zoomout"}) {
    const SymmetryResult r = detect_symmetries_with(method, mesh, MethodOptions{});
    std::vector<double> errors;
    const int recovered = recovered_symmetries(mesh, r, g.symmetries, 0.02, &errors);
    std::printf("bent pentapus, %s: %zu maps, group %s, %d of 10 within 0.02; errors:", method.c_str(),
                r.symmetries.size(), r.group.name.c_str(), recovered);
    for (double e : errors) std::printf(" %.4f", e);
    std::printf("\n");
    if (method == "isosym") {
      EXPECT_EQ(recovered, 10);
      // No vertex's image strays from its ring's (mend_isolated_images finds nothing left; the
      // polished maps had 3 and 1 such vertices before the polish mended them).
      for (size_t k = 1; k < r.symmetries.size(); ++k) {
        std::vector<int> map = r.symmetries[k].map;
        EXPECT_EQ(mend_isolated_images(mesh, map), 0) << k;
      }
    } else
      EXPECT_LT(recovered, 10) << method;
  }
}
}  // namespace isosym

namespace isosym {
// The polish drops a detected map that is no homeomorphism: on TOSCA victoria1 the detection
// also keeps a half-reflection (about 0.0105 of the diameter, within its acceptance), which
// ZoomOut turns into a map about twice as distorted as the reflection (0.025 against 0.013;
// 0.052 from the half-reflection found before the ranking of coarse maps changed). Kept, it
// makes the group inconsistent (reflection ∘ half-reflection = reflection): the group rule
// drops it when the distortion rule does not, judged by the detection's distortion. The maps
// are detected without settling (gmds_settle_iterations 0): settled, the half-reflection's
// retry tears 19 edges and goes at once, and the rule for saved maps below is not reached.
TEST(BaselineHybridRealData, PolishDropsAMapThatIsNoHomeomorphism) {
  const std::string path = test::tosca("victoria1");
  ISOSYM_REQUIRE_SHARED(path);
  const TriMesh mesh = read_mesh(path);
  {
    const SymmetryResult settled = refine_symmetries_spectrally(mesh, detect_symmetries(mesh), ZoomOutOptions{});
    EXPECT_EQ(settled.group.name, "C2");
    ASSERT_EQ(settled.symmetries.size(), 2u);
    EXPECT_TRUE(settled.symmetries[1].orientation_reversing);
  }
  SymmetryOptions unsettled;
  unsettled.gmds_settle_iterations = 0;
  // The half-reflection keeps 0.31 of the area in place, so the detection's fixed-patch rule
  // drops it first; with the rule off the polish's own rules are what is tested.
  EXPECT_EQ(detect_symmetries(mesh, unsettled).symmetries.size(), 2u);
  unsettled.max_fixed_patch = 2;
  const SymmetryResult detected = detect_symmetries(mesh, unsettled);
  ASSERT_EQ(detected.symmetries.size(), 3u);
  {
    // With the polish's own fixed-patch rule on, the completion does not add the compositions
    // of the reflection with the half-reflection (each keeps 0.34 of the area in place).
    const auto [ruled, ruled_log] = polish_logged(mesh, detected);
    EXPECT_EQ(ruled.group.name, "C2");
    ASSERT_EQ(ruled.symmetries.size(), 2u);
    EXPECT_TRUE(ruled.symmetries[1].orientation_reversing);
    EXPECT_NE(ruled_log.find("of the area in place, not added"), std::string::npos) << ruled_log;
    // Without it they form a false C2xC2 with the two.
    ZoomOutOptions patch_rule_off;
    patch_rule_off.max_fixed_patch = 2;
    EXPECT_EQ(refine_symmetries_spectrally(mesh, detected, patch_rule_off).group.name, "C2xC2");
  }
  // The polish's other rules, without the fixed-patch rule and the completion.
  ZoomOutOptions rule_off;
  rule_off.max_fixed_patch = 2;
  rule_off.polish_complete_group = false;
  const auto [polished, log] = polish_logged(mesh, detected, rule_off);
  EXPECT_EQ(polished.group.name, "C2");
  ASSERT_EQ(polished.symmetries.size(), 2u);
  EXPECT_TRUE(polished.symmetries[1].orientation_reversing);
  // The half-reflection tears; turned the other way it polishes without a tear but composes
  // with nothing (an incomplete group), so the retried map is the one that goes.
  EXPECT_NE(log.find("polished again turned the"), std::string::npos) << log;
  EXPECT_NE(log.find("a map saved by the retry or the mending"), std::string::npos) << log;
  ZoomOutOptions no_retry = rule_off;
  no_retry.retry_turned_the_other_way = false;
  EXPECT_EQ(refine_symmetries_spectrally(mesh, detected, no_retry).symmetries.back().map,
            polished.symmetries[1].map);
  ZoomOutOptions keep_all = rule_off;
  keep_all.polish_drop_relative = 1e9;
  keep_all.polish_require_group = false;
  keep_all.drop_seamed_maps = false;
  const SymmetryResult all = refine_symmetries_spectrally(mesh, detected, keep_all);
  ASSERT_EQ(all.symmetries.size(), 3u);
  EXPECT_EQ(all.group.name, "inconsistent");
  const double least = std::min(all.symmetries[1].distortion_mean, all.symmetries[2].distortion_mean);
  const double most = std::max(all.symmetries[1].distortion_mean, all.symmetries[2].distortion_mean);
  std::printf("victoria1 polished maps: mean distortion %.4f and %.4f of the diameter\n", least / all.diameter,
              most / all.diameter);
  EXPECT_GT(most, 1.5 * least);
  // The polished reflection is the one kept.
  EXPECT_NEAR(polished.symmetries[1].distortion_mean, least, 1e-9 * all.diameter);
  // Without the seam rule, the detection's distortion decides which map goes, not the polished
  // one: with the two detected figures swapped, the other map is kept.
  SymmetryResult swapped = detected;
  std::swap(swapped.symmetries[1].distortion_mean, swapped.symmetries[2].distortion_mean);
  ZoomOutOptions no_seam_rule = rule_off;
  no_seam_rule.drop_seamed_maps = false;
  const SymmetryResult other = refine_symmetries_spectrally(mesh, swapped, no_seam_rule);
  ASSERT_EQ(other.symmetries.size(), 2u);
  EXPECT_NE(other.symmetries[1].map, polished.symmetries[1].map);
  EXPECT_NEAR(other.symmetries[1].distortion_mean, most, 1e-9 * all.diameter);
  // The seam rule drops the half-reflection first: it tears the surface, the reflection does not.
  std::printf("victoria1: the kept map tears %d edges, the other %d\n", polished.symmetries[1].seam_edges,
              other.symmetries[1].seam_edges);
  EXPECT_LE(polished.symmetries[1].seam_edges, 16);
  EXPECT_GT(other.symmetries[1].seam_edges, 16);
  const SymmetryResult seam_ruled = refine_symmetries_spectrally(mesh, swapped, rule_off);
  ASSERT_EQ(seam_ruled.symmetries.size(), 2u);
  EXPECT_EQ(seam_ruled.symmetries[1].map, polished.symmetries[1].map);
}

// SHREC'07 octopus 125 with GMDS run twice as long (60 steps): a spurious map of kind "other"
// (its square not among the maps, order undetermined) polishes without tearing, at 0.024 of
// the diameter beside the 0.013 reflection, and the maps form no group. It is dropped as the
// most distorted map of undetermined order, and the reflection stays (C2).
TEST(BaselineHybridRealData, IncompleteSetLosesItsMapOfUndeterminedOrder) {
  const std::string path = test::shrec07(125);
  ISOSYM_REQUIRE_SHARED(path);
  const TriMesh mesh = read_mesh(path);
  SymmetryOptions longer;
  longer.gmds_iterations = 60;
  // The spurious map keeps 0.31 of the area in place, so the detection's fixed-patch rule drops
  // it first; with the rule off the polish's own rules are what is tested.
  EXPECT_EQ(detect_symmetries(mesh, longer).symmetries.size(), 2u);
  longer.max_fixed_patch = 2;
  const SymmetryResult detected = detect_symmetries(mesh, longer);
  {
    const SymmetryResult ruled = refine_symmetries_spectrally(mesh, detected);
    EXPECT_EQ(ruled.group.name, "C2");
    ASSERT_EQ(ruled.symmetries.size(), 2u);
  }
  // The polish's group rules, without its fixed-patch rule and the completion.
  ZoomOutOptions rule_off;
  rule_off.max_fixed_patch = 2;
  rule_off.polish_complete_group = false;
  const auto [polished, log] = polish_logged(mesh, detected, rule_off);
  EXPECT_NE(detected.group.name, "incomplete");
  EXPECT_EQ(polished.group.name, "C2");
  ASSERT_EQ(polished.symmetries.size(), 2u);
  EXPECT_TRUE(polished.symmetries[1].orientation_reversing);
  EXPECT_NE(log.find("the most distorted map of undetermined order"), std::string::npos) << log;
  ZoomOutOptions no_group_rule = rule_off;
  no_group_rule.polish_require_group = false;
  const SymmetryResult kept = refine_symmetries_spectrally(mesh, detected, no_group_rule);
  EXPECT_EQ(kept.group.name, "incomplete");
  ASSERT_EQ(kept.symmetries.size(), 3u);
  int undetermined = 0;
  for (const auto& x : kept.symmetries) undetermined += x.order == 0;
  EXPECT_EQ(undetermined, 1);
}

// SHREC'07 octopus 124 searched wider than the defaults (ε retry at 3.5 R, relative acceptance
// 1.7): one map's polish tears nothing before the orientation repair and 43 edges after it, and
// its detected map tears none, so it goes to the mending, which measured distances from the
// pre-repair map's tears, of which there are none: the geodesic solver threw ("no source
// given") and the whole detection failed. That map is now kept as polished before the repair.
TEST(BaselineHybridRealData, MapTornOnlyByTheOrientationRepairIsKeptAsPolished) {
  const std::string path = test::shrec07(124);
  ISOSYM_REQUIRE_SHARED(path);
  const TriMesh mesh = read_mesh(path);
  SymmetryOptions wider;
  wider.epsilon_retry_factor = 3.5;
  wider.accept_relative = 1.7;
  // The map is one of two of its reflection; the products single out the other, and the
  // consistent-group rule would drop it before the polish this test is about.
  wider.consistent_group = false;
  const SymmetryResult detected = detect_symmetries(mesh, wider);
  LoggedPolish p;
  ASSERT_NO_THROW(p = polish_logged(mesh, detected));
  const SymmetryResult& polished = p.polished;
  EXPECT_NE(p.log.find("none before the orientation repair: kept so"), std::string::npos) << p.log;
  const int seam_limit = static_cast<int>(std::lround(ZoomOutOptions{}.seam_max_edges * mesh.num_vertices() / 5000.0));
  ASSERT_GT(polished.symmetries.size(), 1u);
  for (size_t k = 1; k < polished.symmetries.size(); ++k) EXPECT_LE(polished.symmetries[k].seam_edges, seam_limit) << k;
}

// FAUST tr_reg_000 with its reflection settled by 60 plain GMDS steps (not the default 30
// over-relaxed ones): at 0.0029 of the diameter it polishes with 18 torn edges, two over the
// limit, and is polished again turned the keeping way. That tears 4 edges but at 0.0116 of the
// diameter against 0.0047, a leg swap, not the reflection repaired, and it used to be kept
// (no reflection left). It is refused as more distorted; the mending keeps the reflection.
TEST(BaselineHybridRealData, RetryTurnedTheOtherWayIsRefusedWhenMoreDistorted) {
  const std::string path = test::faust("tr_reg_000");
  ISOSYM_REQUIRE_SHARED(path);
  const TriMesh mesh = read_mesh(path);
  SymmetryOptions plain_settling;
  plain_settling.gmds_settle_iterations = 60;
  plain_settling.gmds_settle_step_scale = 1.0;
  // The maps as they were before stray images were mended: with the detection's strays mended
  // (the default), the retry turned the other way tears 40 edges and is dropped for that, so the
  // distortion rule this test is about is not reached (the result is the same C2, d_C 0.0129).
  plain_settling.isolated_image_jump = 0;
  const SymmetryResult detected = detect_symmetries(mesh, plain_settling);
  // Turned, the map is 1.65 times as distorted as polished (0.0078 against 0.0047), so by
  // default it is refused before its polish; polished all the same, it is refused after it.
  ZoomOutOptions always;
  always.retry_start_distortion_factor = std::numeric_limits<double>::infinity();
  const auto [polished, log] = polish_logged(mesh, detected, always);
  EXPECT_NE(log.find("turned the other way tears 4 edges"), std::string::npos) << log;
  EXPECT_NE(log.find(", refused"), std::string::npos) << log;
  EXPECT_NE(log.find("mended"), std::string::npos) << log;
  const auto [gated, gated_log] = polish_logged(mesh, detected);
  EXPECT_NE(gated_log.find("not polished"), std::string::npos) << gated_log;
  ASSERT_EQ(gated.symmetries.size(), polished.symmetries.size());
  for (size_t k = 0; k < gated.symmetries.size(); ++k) EXPECT_EQ(gated.symmetries[k].map, polished.symmetries[k].map);
  EXPECT_EQ(polished.group.name, "C2");
  ASSERT_EQ(polished.symmetries.size(), 2u);
  EXPECT_TRUE(polished.symmetries[1].orientation_reversing);
  const std::string dir = test::shared_data("faust_r_bcicp/Dataset/FAUST/vtx_5k/corres");
  const GroundTruthPairs gt =
      read_ground_truth_pairs(dir + "/tr_reg_000.vts", dir + "/tr_reg_000.sym.vts", mesh.num_vertices());
  const double d_c = evaluate_map(GeodesicSolver(mesh), polished.symmetries[1].map, gt, polished.diameter).d_c;
  std::printf("  tr_reg_000 reflection d_C %.5f\n", d_c);
  EXPECT_LT(d_c, 0.0135);  // measured 0.0130; the leg swap kept by the old rule scored no reflection
}

// An open surface, as a face or head scan is: michael0 cropped to the geodesic ball of a
// quarter of its extent round the top of the head (about 1000 vertices, one boundary loop).
// The default pipeline still finds the reflection, measured on the ground-truth pairs that
// survive the crop.
TEST(BaselineHybridRealData, OpenHeadCropKeepsItsReflection) {
  const std::string path = test::tosca("michael0");
  ISOSYM_REQUIRE_SHARED(path);
  const std::string corres = test::shared_data("tosca_r_bcicp/Dataset/TOSCA_Isometric/vtx_5k/corres/");
  const TriMesh full = read_mesh(path);
  const GroundTruthPairs gt = read_ground_truth_pairs(corres + "michael0.vts", corres + "michael0.sym.vts",
                                                      full.num_vertices());
  // Centre: the highest vertex that the ground truth maps to itself (on the mirror plane).
  int centre = -1;
  for (size_t k = 0; k < gt.src.size(); ++k)
    if (gt.src[k] == gt.dst[k] && (centre < 0 || full.V()(gt.src[k], 2) > full.V()(centre, 2))) centre = gt.src[k];
  ASSERT_GE(centre, 0);
  const Eigen::VectorXd d = GeodesicSolver(full).distances_from({centre});
  const double radius = 0.25 * d.maxCoeff();
  std::vector<char> inside(full.num_vertices());
  for (int v = 0; v < full.num_vertices(); ++v) inside[v] = d[v] <= radius;
  std::vector<int> kept;  // crop vertex -> full vertex
  const TriMesh crop = submesh_of_vertices(full, inside, &kept);
  std::vector<int> index(full.num_vertices(), -1);
  for (size_t v = 0; v < kept.size(); ++v) index[kept[v]] = static_cast<int>(v);
  ASSERT_EQ(crop.boundary_loops().size(), 1u);
  GroundTruthPairs crop_gt;
  for (size_t k = 0; k < gt.src.size(); ++k)
    if (index[gt.src[k]] >= 0 && index[gt.dst[k]] >= 0) {
      crop_gt.src.push_back(index[gt.src[k]]);
      crop_gt.dst.push_back(index[gt.dst[k]]);
    }
  const SymmetryResult r = detect_symmetries_with("isosym", crop);
  int reflection = -1;
  for (size_t k = 1; k < r.symmetries.size(); ++k)
    if (r.symmetries[k].orientation_reversing) reflection = static_cast<int>(k);
  ASSERT_GE(reflection, 0) << "no reflection found on the crop";
  const CorrespondenceError e = evaluate_map(GeodesicSolver(crop), r.symmetries[reflection].map, crop_gt, r.diameter);
  std::printf("head crop: %d vertices, %zu pairs, group %s, d_C %.5f, within 0.05: %.3f\n", crop.num_vertices(),
              crop_gt.src.size(), r.group.name.c_str(), e.d_c, e.within[2]);
  EXPECT_EQ(r.group.name, "C2");
  EXPECT_LE(e.d_c, 0.012);
  EXPECT_GE(e.within[2], 0.95);
}

// SHREC'07 human 9 detected with the fixed-patch rule off: its least distorted maps swap the
// legs and keep the upper body in place (0.32-0.37 of the area). ZoomOut polishes such a map
// as smoothly as a symmetry, so the polish applies the rule too (ZoomOutOptions::max_fixed_patch).
TEST(BaselineHybridRealData, PolishDropsAMapThatKeepsTheUpperBodyInPlace) {
  const std::string path = test::shrec07(9);
  ISOSYM_REQUIRE_SHARED(path);
  const TriMesh mesh = read_mesh(path);
  SymmetryOptions rule_off;
  rule_off.max_fixed_patch = 2;
  const SymmetryResult detected = detect_symmetries(mesh, rule_off);
  ZoomOutOptions keep;
  keep.max_fixed_patch = 2;
  const SymmetryResult kept = refine_symmetries_spectrally(mesh, detected, keep);
  const auto [polished, log] = polish_logged(mesh, detected);
  const auto largest_patch = [](const SymmetryResult& r) {
    double p = 0;
    for (size_t k = 1; k < r.symmetries.size(); ++k) p = std::max(p, r.symmetries[k].fixed_patch);
    return p;
  };
  std::printf("human 9 polished: %s, largest area kept in place %.3f; with the rule %s, %.3f\n", kept.group.name.c_str(),
              largest_patch(kept), polished.group.name.c_str(), largest_patch(polished));
  EXPECT_GT(largest_patch(kept), 0.3);
  EXPECT_LE(largest_patch(polished), ZoomOutOptions{}.max_fixed_patch);
  EXPECT_NE(log.find("of the area in place dropped"), std::string::npos) << log;
}

}  // namespace isosym
