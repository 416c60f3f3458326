// SPDX-License-Identifier: MPL-2.0
#include "isosym/baselines.hpp"
#include "isosym/eval.hpp"
#include "isosym/gmds.hpp"
#include "isosym/io.hpp"
#include "isosym/partial.hpp"
#include "isosym/shapes.hpp"
#include "isosym/symmetry.hpp"
#include "io_test_helpers.hpp"
#include "test_support.hpp"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <sys/wait.h>

using namespace isosym;
using namespace isosym::test;

namespace {

// A flat grid on [0,1]² (z = bend · x², a curved patch when bend != 0).
TriMesh grid_patch(int k, double bend) {
  MatrixV V((k + 1) * (k + 1), 3);
  MatrixF F(2 * k * k, 3);
  for (int i = 0; i <= k; ++i)
    for (int j = 0; j <= k; ++j) {
      const double x = double(i) / k, y = double(j) / k;
      V.row(i * (k + 1) + j) << x, y, bend * x * x;
    }
  int f = 0;
  for (int i = 0; i < k; ++i)
    for (int j = 0; j < k; ++j) {
      const int a = i * (k + 1) + j, b = a + k + 1;
      F.row(f++) << a, b, b + 1;
      F.row(f++) << a, b + 1, a + 1;
    }
  return TriMesh(V, F);
}

// Finite-difference |∇u|² on one triangle: the tangent-plane gradient from directional
// differences of the linear interpolant along two orthonormal in-plane directions.
double finite_difference_gradient_squared(const TriMesh& m, int f, const Eigen::VectorXd& u) {
  const Eigen::Vector3d p0 = m.V().row(m.F()(f, 0)), p1 = m.V().row(m.F()(f, 1)), p2 = m.V().row(m.F()(f, 2));
  const Eigen::Vector3d e1 = (p1 - p0).normalized();
  const Eigen::Vector3d n = (p1 - p0).cross(p2 - p0).normalized();
  const Eigen::Vector3d e2 = n.cross(e1);
  auto value = [&](const Eigen::Vector3d& p) {  // barycentric interpolation in the plane
    const Eigen::Vector3d v0 = p1 - p0, v1 = p2 - p0, v2 = p - p0;
    const double d00 = v0.dot(v0), d01 = v0.dot(v1), d11 = v1.dot(v1), d20 = v2.dot(v0), d21 = v2.dot(v1);
    const double den = d00 * d11 - d01 * d01;
    const double b1 = (d11 * d20 - d01 * d21) / den, b2 = (d00 * d21 - d01 * d20) / den;
    return (1 - b1 - b2) * u[m.F()(f, 0)] + b1 * u[m.F()(f, 1)] + b2 * u[m.F()(f, 2)];
  };
  const Eigen::Vector3d c = (p0 + p1 + p2) / 3;
  const double h = 1e-6;
  const double g1 = (value(c + h * e1) - value(c - h * e1)) / (2 * h);
  const double g2 = (value(c + h * e2) - value(c - h * e2)) / (2 * h);
  return g1 * g1 + g2 * g2;
}

}  // namespace

TEST(Partial, GradientNormMatchesFiniteDifferencesOnPlaneAndCurvedPatch) {
  for (double bend : {0.0, 0.8}) {
    const TriMesh m = grid_patch(12, bend);
    Eigen::VectorXd u(m.num_vertices());
    for (int v = 0; v < m.num_vertices(); ++v)
      u[v] = std::sin(3 * m.V()(v, 0)) + m.V()(v, 1) * m.V()(v, 1) + 0.5 * m.V()(v, 2);
    const Eigen::VectorXd g = gradient_norm_squared(m, u);
    for (int f = 0; f < m.num_faces(); f += 7)
      EXPECT_NEAR(g[f], finite_difference_gradient_squared(m, f, u), 1e-6 * (1 + g[f])) << "bend " << bend;
  }
  // On the plane with u = 2x + 3y, |∇u|² = 13 on every triangle.
  const TriMesh plane = grid_patch(5, 0.0);
  Eigen::VectorXd u = 2 * plane.V().col(0) + 3 * plane.V().col(1);
  EXPECT_NEAR(gradient_norm_squared(plane, u).maxCoeff(), 13.0, 1e-9);
  EXPECT_NEAR(gradient_norm_squared(plane, u).minCoeff(), 13.0, 1e-9);
}

TEST(Partial, ProjectionOntoBoxAndPartialityIsExact) {
  const int n = 50;
  Eigen::VectorXd y(n), a(n);
  for (int i = 0; i < n; ++i) {
    y[i] = std::sin(1.7 * i) * 1.5 - 0.4;
    a[i] = 1.0 + (i % 5);
  }
  a /= a.sum();
  const double keep = 0.8;
  const Eigen::VectorXd u = project_box_halfspace(y, a, keep);
  EXPECT_GE(u.minCoeff(), 0.0);
  EXPECT_LE(u.maxCoeff(), 1.0);
  EXPECT_NEAR(a.dot(u), keep, 1e-9);  // active constraint
  // Optimality: no feasible point from random perturbations is closer in the a-norm.
  auto dist = [&](const Eigen::VectorXd& x) { return (a.array() * (x - y).array().square()).sum(); };
  for (int trial = 0; trial < 200; ++trial) {
    Eigen::VectorXd x = u;
    for (int i = 0; i < n; ++i) x[i] = std::clamp(x[i] + 0.05 * std::sin(trial * 13.1 + i * 7.3), 0.0, 1.0);
    if (a.dot(x) < keep) continue;
    EXPECT_GE(dist(x), dist(u) - 1e-12);
  }
  // Already feasible: the projection is the clamp.
  const Eigen::VectorXd inside = project_box_halfspace(Eigen::VectorXd::Constant(n, 0.95), a, keep);
  EXPECT_NEAR(inside.minCoeff(), 0.95, 1e-15);
}

TEST(Partial, LevelSetLengthOfAStraightCut) {
  const TriMesh plane = grid_patch(10, 0.0);
  // u = x: the level set x = 0.55 crosses the unit square in a segment of length 1.
  EXPECT_NEAR(level_set_length(plane, plane.V().col(0), 0.55), 1.0, 1e-9);
}

TEST(Partial, CutRemovesAGeodesicBallAndMapsIndices) {
  const GeneratedShape shape = make_humanoid();
  const TriMesh mesh(shape.V, shape.F);
  const CutMesh cut = cut_geodesic_ball(mesh, 0, 0.1);
  EXPECT_GT(cut.removed_vertices, 0);
  ASSERT_EQ(static_cast<int>(cut.new_to_old.size()), cut.V.rows());
  const Eigen::VectorXd d = GeodesicSolver(mesh).distances_from({0});
  for (size_t k = 0; k < cut.new_to_old.size(); ++k) {
    EXPECT_EQ(cut.V.row(k), mesh.V().row(cut.new_to_old[k]));
    EXPECT_GE(d[cut.new_to_old[k]], 0.1 * std::sqrt(mesh.total_area()));
  }
  EXPECT_THROW(cut_geodesic_ball(mesh, -1, 0.1), InvalidInput);
  EXPECT_THROW(cut_geodesic_ball(mesh, 0, 0.0), InvalidInput);
  EXPECT_THROW(cut_geodesic_ball(mesh, 0, 100.0), InvalidInput);
}

namespace {

struct CutHumanoid {
  GeneratedShape shape;
  CutMesh cut;
  TriMesh mesh;
  std::vector<char> partner_removed;  // the vertex's mirror image was cut away
  std::vector<int> mirror;            // the vertex's mirror image (new index), -1 if cut away
  SymmetryResult full;
  int best = -1;
};

CutHumanoid cut_humanoid_leg() {
  CutHumanoid h;
  h.shape = make_humanoid();
  const TriMesh whole(h.shape.V, h.shape.F);
  int foot = -1;  // lowest vertex of the left leg (x < 0)
  for (int v = 0; v < whole.num_vertices(); ++v)
    if (whole.V()(v, 0) < 0 && (foot < 0 || whole.V()(v, 2) < whole.V()(foot, 2))) foot = v;
  h.cut = cut_geodesic_ball(whole, foot, 0.35);
  h.mesh = TriMesh(h.cut.V, h.cut.F);
  std::vector<int> old_to_new(whole.num_vertices(), -1);
  for (size_t k = 0; k < h.cut.new_to_old.size(); ++k) old_to_new[h.cut.new_to_old[k]] = static_cast<int>(k);
  h.partner_removed.resize(h.mesh.num_vertices());
  h.mirror.resize(h.mesh.num_vertices());
  for (int v = 0; v < h.mesh.num_vertices(); ++v) {
    h.mirror[v] = old_to_new[h.shape.symmetries[1][h.cut.new_to_old[v]]];
    h.partner_removed[v] = h.mirror[v] < 0;
  }
  h.full = detect_symmetries(h.mesh, partial_start_options());  // as `isosym partial`
  h.best = least_distorted_symmetry(h.full);
  return h;
}

// How a part of the cut humanoid compares with the truth. The rest includes the stump and the
// other leg's upper part: the full map folds both legs onto themselves (the left leg has no
// partner to go to), the part must mend that.
struct HumanoidPartScore {
  int partner = 0, partner_dropped = 0, upper = 0, upper_kept = 0, rest = 0, rest_kept = 0;
  double map_error = 0;  // Euclidean, of the part's map against the mirror, / bounding-box diagonal
};

HumanoidPartScore score_humanoid_part(const CutHumanoid& h, const PartialResult& r) {
  HumanoidPartScore s;
  for (int v = 0; v < h.mesh.num_vertices(); ++v) {
    const bool dropped = r.membership[v] < 0.5;
    if (h.partner_removed[v]) {
      ++s.partner;
      s.partner_dropped += dropped;
      continue;
    }
    ++s.rest;
    s.rest_kept += !dropped;
    if (!dropped) s.map_error += (h.mesh.V().row(r.map[v]) - h.mesh.V().row(h.mirror[v])).norm();
    if (h.mesh.V()(v, 2) > 1.0) {  // above the hips: head, arms, chest
      ++s.upper;
      s.upper_kept += !dropped;
    }
  }
  s.map_error /= std::max(1, s.rest_kept) * h.mesh.bounding_box_diagonal();
  std::printf("partner region dropped %d of %d; the rest kept %d of %d (upper body %d of %d); area %.3f; "
              "map error in the part %.4f of the diagonal\n",
              s.partner_dropped, s.partner, s.rest_kept, s.rest, s.upper_kept, s.upper, r.area_fraction, s.map_error);
  return s;
}

void expect_partner_leg_dropped(const HumanoidPartScore& s) {
  EXPECT_GE(s.partner_dropped, 0.8 * s.partner);
  EXPECT_GE(s.rest_kept, 0.95 * s.rest);
  EXPECT_GE(s.upper_kept, 0.99 * s.upper);
  EXPECT_LT(s.map_error, 0.01);
}

}  // namespace

TEST(Partial, HumanoidWithALegRemovedDropsThePartnerLeg) {
  const CutHumanoid h = cut_humanoid_leg();
  ASSERT_GT(h.best, 0);
  const PartialSymmetrySolver solver(h.mesh, h.full, h.best);
  const PartialResult r = solver.solve({});
  // Objective recorded per step and never increasing.
  ASSERT_GE(r.objective.size(), 2u);
  for (size_t k = 1; k < r.objective.size(); ++k) EXPECT_LE(r.objective[k], r.objective[k - 1] + 1e-12);
  expect_partner_leg_dropped(score_humanoid_part(h, r));
  EXPECT_LT(r.distortion_mean, r.full_distortion_mean);
  EXPECT_LE(r.fuzzy_partiality, PartialOptions{}.partiality + 1e-9);
}

// The start `isosym partial` uses: detection, the least distorted candidate, and a solver on the
// mesh itself below the simplification threshold; a candidate that was not found is an error.
TEST(Partial, StartPicksTheLeastDistortedCandidate) {
  const CutHumanoid h = cut_humanoid_leg();
  const PartialStart start = start_partial_symmetry(h.mesh);
  EXPECT_EQ(start.copy, nullptr);
  EXPECT_TRUE(start.not_simplified.empty());
  EXPECT_EQ(start.symmetry, h.best);
  ASSERT_NE(start.solver, nullptr);
  EXPECT_EQ(start.solver->working_vertices(), h.mesh.num_vertices());
  PartialStartOptions missing;
  missing.symmetry = static_cast<int>(h.full.symmetries.size());
  EXPECT_THROW(start_partial_symmetry(h.mesh, missing), InvalidInput);
  // The start was solved at the default options: one trial, its result kept.
  ASSERT_EQ(start.trials.size(), 1u);
  EXPECT_EQ(start.trials[0].symmetry, start.symmetry);
  EXPECT_EQ(start.result.membership.size(), h.mesh.num_vertices());
  EXPECT_EQ(start.trials[0].objective, start.result.objective.back());
  PartialStartOptions none;
  none.starts = 0;
  EXPECT_THROW(start_partial_symmetry(h.mesh, none), InvalidInput);
}

// A large mesh is solved on a simplified copy (isosym partial above --simplify-above): the
// result on the copy, carried to the full mesh, with the part's measures taken there. (Its
// quality on real data: PartialRealData.SubdividedHumanWithAFootRemovedIsSolvedOnASimplifiedCopy.)
TEST(Partial, SimplifiedCopyResultIsCarriedToTheFullMesh) {
  const CutHumanoid h = cut_humanoid_leg();
  const int n = h.mesh.num_vertices();
  const std::optional<TriMesh> coarse = simplified_copy(h.mesh, 1, n / 2);
  ASSERT_TRUE(coarse.has_value());
  const SymmetryResult full = detect_symmetries(*coarse, partial_start_options());
  const int best = least_distorted_symmetry(full);
  ASSERT_GT(best, 0);
  const PartialSymmetrySolver on_copy(*coarse, full, best), carried(h.mesh, *coarse, full, best);
  EXPECT_EQ(carried.working_vertices(), coarse->num_vertices());
  const PartialResult c = on_copy.solve({}), r = carried.solve({});
  ASSERT_EQ(r.membership.size(), n);
  ASSERT_EQ(static_cast<int>(r.map.size()), n);
  ASSERT_EQ(static_cast<int>(r.full_map.size()), n);
  ASSERT_EQ(r.part_asymmetry.size(), n);
  ASSERT_EQ(r.cell_asymmetry.size(), n);
  ASSERT_EQ(r.sample_images.size(), c.sample_images.size());
  EXPECT_GE(r.membership.minCoeff(), 0.0);
  EXPECT_LE(r.membership.maxCoeff(), 1.0);
  // The part's measures are the full mesh's own.
  const Eigen::VectorXd a = h.mesh.vertex_areas() / h.mesh.total_area();
  double kept = 0;
  for (int v = 0; v < n; ++v) {
    ASSERT_EQ(r.map[v] >= 0, r.membership[v] >= 0.5) << "vertex " << v;
    if (r.map[v] >= 0) {
      EXPECT_EQ(r.map[v], r.full_map[v]);
      kept += a[v];
    }
  }
  EXPECT_NEAR(r.area_fraction, kept, 1e-12);
  EXPECT_NEAR(r.boundary_length, level_set_length(h.mesh, r.membership), 1e-9);
  // ... and agree with the copy's: the same part, the same map, the same distortion.
  std::printf("on the copy (%d vertices): area %.4f, boundary %.3f; carried to %d: area %.4f, boundary %.3f\n",
              coarse->num_vertices(), c.area_fraction, c.boundary_length_relative, n, r.area_fraction,
              r.boundary_length_relative);
  EXPECT_NEAR(r.area_fraction, c.area_fraction, 0.01);
  EXPECT_NEAR(r.fuzzy_partiality, c.fuzzy_partiality, 0.01);
  EXPECT_NEAR(r.boundary_length_relative, c.boundary_length_relative, 0.1 * c.boundary_length_relative);
  EXPECT_EQ(r.distortion_mean, c.distortion_mean);
  // Each vertex's image lies near the copy's image of the copy's nearest vertex.
  const std::vector<int> nearest = nearest_rows(h.mesh.V(), coarse->V());
  const double edge = coarse->edge_lengths().mean();
  double gap = 0;
  for (int v = 0; v < n; ++v)
    gap += (h.mesh.V().row(r.full_map[v]) - coarse->V().row(c.full_map[nearest[v]])).norm();
  gap /= n * edge;
  std::printf("carried map against the copy's: %.3f coarse edges on average\n", gap);
  EXPECT_LT(gap, 1.0);
  for (size_t j = 0; j < r.sample_images.size(); ++j) {
    ASSERT_LT(r.sample_images[j].face, h.mesh.num_faces());
    EXPECT_LT((point_position(h.mesh, r.sample_images[j]) - point_position(*coarse, c.sample_images[j])).norm(),
              2 * edge);
  }
}

// A mesh with too few vertices for the samples (a 4-vertex tetrahedron, one corner's three
// edges alike: D3) had no full-symmetry candidate to start from; on its subdivided copy it has
// all five, and its part is the whole surface, mapped by a permutation that keeps that corner.
TEST(Partial, TetrahedronIsSolvedOnASubdividedCopy) {
  MatrixV V(4, 3);
  V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
  MatrixF F(4, 3);
  F << 0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3;
  const TriMesh tet(V, F);
  const PartialStart start = start_partial_symmetry(tet);
  ASSERT_TRUE(start.copy);
  EXPECT_GE(start.copy->num_vertices(), PartialStartOptions{}.subdivide_below);
  EXPECT_EQ(start.full.symmetries.size(), 6u);
  ASSERT_GT(start.symmetry, 0);
  ASSERT_TRUE(start.solver);
  const PartialResult& r = start.result;
  ASSERT_EQ(r.map.size(), 4u);
  EXPECT_EQ(r.map[0], 0);
  EXPECT_EQ(std::set<int>(r.map.begin(), r.map.end()), (std::set<int>{0, 1, 2, 3}));
  EXPECT_GT(r.area_fraction, 0.99);
  PartialStartOptions itself;
  itself.subdivide_below = 0;
  EXPECT_FALSE(start_partial_symmetry(tet, itself).solver);
}

// A low-poly model: TOSCA cat0 simplified to 100 vertices. On itself the start is a map that
// turns the body (d_C 0.39 against the reflection's ground truth); on its subdivided copy
// (1586 vertices) the reflection, and the part, the whole cat, scores d_C 0.0197.
TEST(PartialRealData, LowPolyCatIsSolvedOnASubdividedCopy) {
  ISOSYM_REQUIRE_SHARED(tosca("cat0"));
  const SubdividedShape low = simplified_tosca("cat0", 100);
  const GeodesicSolver solver(low.mesh);
  const auto part_d_c = [&](const PartialStart& start) {
    GroundTruthPairs in_part;
    for (size_t i = 0; i < low.truth.src.size(); ++i)
      if (start.result.map[low.truth.src[i]] >= 0) {
        in_part.src.push_back(low.truth.src[i]);
        in_part.dst.push_back(low.truth.dst[i]);
      }
    EXPECT_GT(in_part.src.size(), 0.9 * low.truth.src.size());
    return evaluate_map(solver, start.result.full_map, in_part, start.full.diameter).d_c;
  };
  const PartialStart on_copy = start_partial_symmetry(low.mesh);
  PartialStartOptions itself_options;
  itself_options.subdivide_below = 0;
  const PartialStart itself = start_partial_symmetry(low.mesh, itself_options);
  ASSERT_TRUE(on_copy.solver);
  ASSERT_TRUE(itself.solver);
  ASSERT_TRUE(on_copy.copy);
  const double d_copy = part_d_c(on_copy), d_itself = part_d_c(itself);
  std::printf("cat0 at %d vertices: on a %d-vertex copy from a %s, part %.3f, d_C %.4f; on itself from a %s, d_C %.4f\n",
              low.mesh.num_vertices(), on_copy.copy->num_vertices(), on_copy.full.symmetries[on_copy.symmetry].kind.c_str(),
              on_copy.result.area_fraction, d_copy, itself.full.symmetries[itself.symmetry].kind.c_str(), d_itself);
  EXPECT_EQ(on_copy.full.symmetries[on_copy.symmetry].kind, "reflection");
  EXPECT_LT(d_copy, 0.03);
  EXPECT_LT(d_copy, d_itself);
}

// Issue 4 targets on a TOSCA human with a foot removed (ball of 0.1 sqrt(area)).
TEST(PartialRealData, ToscaHumanWithAFootRemoved) {
  const std::string path = tosca("michael0");
  ISOSYM_REQUIRE_SHARED(path);
  const std::string corres = shared_data("tosca_r_bcicp/Dataset/TOSCA_Isometric/vtx_5k/corres");
  const TriMesh whole = read_mesh(path);
  const GroundTruthPairs gt = read_ground_truth_pairs(corres + "/michael0.vts", corres + "/michael0.sym.vts",
                                                      whole.num_vertices());
  int foot = 0;  // michael0 stands along +z: its lowest vertex is on a foot
  for (int v = 0; v < whole.num_vertices(); ++v)
    if (whole.V()(v, 2) < whole.V()(foot, 2)) foot = v;
  const CutMesh cut = cut_geodesic_ball(whole, foot, 0.1);
  const TriMesh mesh(cut.V, cut.F);

  const SymmetryResult full = detect_symmetries(mesh, partial_start_options());
  const int best = least_distorted_symmetry(full);
  ASSERT_GT(best, 0) << "no full candidate on the cut mesh";
  const PartialSymmetrySolver solver(mesh, full, best);
  const PartialResult r = solver.solve({});

  const GeodesicSolver geodesics(mesh);
  const CutPartScore score = score_part_on_cut(geodesics, cut, whole.num_vertices(), gt, r, full.diameter);
  std::printf("michael0 minus a foot: IoU %.3f, kept %.3f, d_C in part %.4f, distortion %.4f (full %.4f), %.2f s\n",
              score.iou, score.kept, score.d_c, r.distortion_mean, r.full_distortion_mean,
              r.timings_s.at("total"));
  EXPECT_GE(score.iou, 0.7);  // issue 4 targets
  EXPECT_GE(score.kept, 0.9);
  EXPECT_LE(score.d_c, 0.01);
  EXPECT_LT(r.distortion_mean, r.full_distortion_mean);

  // Trends (Figs. 20-24): a tighter partiality bound keeps more; a larger η a shorter boundary.
  PartialOptions tight;
  tight.partiality = 0.25 * (1 - r.area_fraction);
  const PartialResult t = solver.solve(tight);
  EXPECT_GT(t.area_fraction, r.area_fraction);
  PartialOptions no_reg;
  no_reg.eta = 0;
  const PartialResult z = solver.solve(no_reg);
  std::printf("boundary / sqrt(area): eta 0 %.3f, eta %.2f %.3f; area at lambda %.4f: %.4f\n",
              z.boundary_length_relative, PartialOptions{}.eta, r.boundary_length_relative, tight.partiality,
              t.area_fraction);
  EXPECT_LT(r.boundary_length_relative, z.boundary_length_relative);
}

// The same on michael0 Loop-subdivided (20k vertices, the original ones first so the ground
// truth still applies), solved on a 5000-vertex copy as `isosym partial` does above 10000.
// Measured: IoU 0.864, kept 0.998, d_C in the part 0.0034 in 2.1 s (at 5k: 0.895, 1.0, 0.0028).
TEST(PartialRealData, SubdividedHumanWithAFootRemovedIsSolvedOnASimplifiedCopy) {
  const std::string path = tosca("michael0");
  ISOSYM_REQUIRE_SHARED(path);
  const SubdividedShape subdivided = loop_subdivided_tosca("michael0");
  const TriMesh& whole = subdivided.mesh;
  const GroundTruthPairs& gt = subdivided.truth;
  int foot = 0;
  for (int v = 0; v < whole.num_vertices(); ++v)
    if (whole.V()(v, 2) < whole.V()(foot, 2)) foot = v;
  const CutMesh cut = cut_geodesic_ball(whole, foot, 0.1);
  const TriMesh mesh(cut.V, cut.F);
  const PartialStart start = start_partial_symmetry(mesh);  // as `isosym partial`
  ASSERT_NE(start.copy, nullptr);
  ASSERT_NE(start.solver, nullptr);
  const TriMesh* coarse = start.copy.get();
  const SymmetryResult& full = start.full;
  const PartialResult& r = start.result;  // solved at the default options while starting
  const GeodesicSolver geodesics(mesh);
  const CutPartScore score = score_part_on_cut(geodesics, cut, whole.num_vertices(), gt, r, full.diameter);
  std::printf("michael0 at %d vertices minus a foot, solved on %d: IoU %.3f, kept %.3f, d_C in part %.4f, "
              "%.2f s\n", mesh.num_vertices(), coarse->num_vertices(), score.iou, score.kept, score.d_c,
              r.timings_s.at("total"));
  EXPECT_GE(score.iou, 0.7);  // issue 4's targets, as at 5k vertices
  EXPECT_GE(score.kept, 0.9);
  EXPECT_LE(score.d_c, 0.01);
}

using iotest::CliRun;
using iotest::run_cli;

TEST(PartialCli, CutAndPartialWriteTheirFilesAndRejectBadInput) {
  if (std::string(ISOSYM_CLI_PATH).empty()) GTEST_SKIP() << "CLI not built";
  iotest::TempDir dir;
  const GeneratedShape shape = make_humanoid();
  const std::string off = dir.file("h.off");
  write_mesh(off, shape.V, shape.F);

  // Bad input: one line naming the problem, exit 2, no output file.
  CliRun bad = run_cli("cut " + off + " --remove-ball 999999 0.1 --out " + dir.file("bad.off"), dir);
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("out of range"), std::string::npos) << bad.err;
  EXPECT_EQ(std::count(bad.err.begin(), bad.err.end(), '\n'), 1) << bad.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("bad.off")));
  bad = run_cli("partial " + off + " --out " + dir.file("p") + " --partiality 1.5 -q", dir);
  EXPECT_EQ(bad.code, 2) << bad.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("p/partial.json")));
  bad = run_cli("partial " + off + " --out " + dir.file("p") + " --starts 0 -q", dir);
  EXPECT_NE(bad.code, 0) << bad.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("p/partial.json")));

  const CliRun cut = run_cli("cut " + off + " --remove-ball 0 0.15 --out " + dir.file("c.off") +
                                 " --map-out " + dir.file("c_map.txt"),
                             dir);
  ASSERT_EQ(cut.code, 0) << cut.err;
  const TriMesh cut_mesh = read_mesh(dir.file("c.off"));
  const std::vector<int> new_to_old = read_index_file(dir.file("c_map.txt"));
  ASSERT_EQ(static_cast<int>(new_to_old.size()), cut_mesh.num_vertices());
  for (int k = 0; k < cut_mesh.num_vertices(); k += 50)
    EXPECT_EQ(cut_mesh.V().row(k), shape.V.row(new_to_old[k]));

  const CliRun part = run_cli("partial " + dir.file("c.off") + " --out " + dir.file("p") +
                                  " --sweep --lambdas 0.01,0.3 --etas 0,0.1 -q",
                              dir);
  ASSERT_EQ(part.code, 0) << part.err;
  EXPECT_TRUE(part.err.empty()) << "quiet run printed: " << part.err;
  const nlohmann::json report = nlohmann::json::parse(iotest::read_raw(dir.file("p/partial.json")));
  ASSERT_EQ(report["points"].size(), 4u);
  EXPECT_EQ(report["parameters"]["drop_fixed_patches"].get<bool>(), true);
  // One start by default, listed with its objective.
  EXPECT_EQ(report["parameters"]["starts"].get<int>(), 1);
  ASSERT_EQ(report["start_trials"].size(), 1u);
  EXPECT_EQ(report["start_trials"][0]["chosen"], true);
  EXPECT_EQ(report["start_trials"][0]["symmetry"], report["parameters"]["symmetry"]);
  EXPECT_GT(report["start_trials"][0]["objective"].get<double>(), 0);
  int pareto = 0;
  for (const auto& p : report["points"]) {
    pareto += p["pareto"].get<bool>();
    const std::vector<int> map = read_index_file(dir.file("p/" + p["map"].get<std::string>()));
    ASSERT_EQ(static_cast<int>(map.size()), cut_mesh.num_vertices());
    const std::string membership = iotest::read_raw(dir.file("p/" + p["membership"].get<std::string>()));
    EXPECT_EQ(std::count(membership.begin(), membership.end(), '\n'), cut_mesh.num_vertices());
    EXPECT_TRUE(std::filesystem::exists(dir.file("p/" + p["ply"].get<std::string>())));
    EXPECT_LE(p["area_fraction"].get<double>(), 1.0 + 1e-9);
    // The constraint holds for the fuzzy part (the crisp one may differ by its rounding).
    EXPECT_LE(p["fuzzy_partiality"].get<double>(), p["lambda"].get<double>() + 1e-9);
  }
  EXPECT_GE(pareto, 1);
}

// --pairs guides the full detection the part starts from, also on a simplified copy (the
// guide carried to its nearest vertices); a pair no symmetry exchanges leaves no start.
TEST(PartialCli, PairsGuideTheStartAlsoOnASimplifiedCopy) {
  if (std::string(ISOSYM_CLI_PATH).empty()) GTEST_SKIP() << "CLI not built";
  iotest::TempDir dir;
  const GeneratedShape shape = make_humanoid();
  const std::string off = dir.file("h.off");
  write_mesh(off, shape.V, shape.F);
  Eigen::Index hand = 0, foot = 0;
  shape.V.col(0).maxCoeff(&hand);
  shape.V.col(2).minCoeff(&foot);
  const std::string pairs = iotest::write_raw(dir.file("pairs.txt"), std::to_string(hand) + " " +
                                                                          std::to_string(shape.symmetries[1][hand]) + "\n");
  const CliRun part = run_cli("partial " + off + " --out " + dir.file("p") + " --pairs " + pairs +
                                  " --simplify-above 1000 --simplified-vertices 1500 -q",
                              dir);
  ASSERT_EQ(part.code, 0) << part.err;
  const nlohmann::json report = nlohmann::json::parse(iotest::read_raw(dir.file("p/partial.json")));
  const nlohmann::json& guide = report["parameters"]["guide"];
  EXPECT_EQ(guide["pairs"], 1);
  EXPECT_LE(guide["start_error_max_over_diameter"].get<double>(), 0.05);
  EXPECT_GT(report["parameters"]["detected_on_vertices"].get<int>(), 1000);

  const std::string wrong = iotest::write_raw(dir.file("wrong.txt"), std::to_string(hand) + " " + std::to_string(foot) + "\n");
  const CliRun none = run_cli("partial " + off + " --out " + dir.file("q") + " --pairs " + wrong + " -q", dir);
  EXPECT_EQ(none.code, 3) << none.err;
  EXPECT_NE(none.err.find("that respects --pairs"), std::string::npos) << none.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("q/partial.json")));
}

TEST(PartialCli, LargeMeshIsSolvedOnASimplifiedCopy) {
  if (std::string(ISOSYM_CLI_PATH).empty()) GTEST_SKIP() << "CLI not built";
  iotest::TempDir dir;
  const GeneratedShape shape = make_humanoid();
  const std::string off = dir.file("h.off");
  write_mesh(off, shape.V, shape.F);
  const int n = static_cast<int>(shape.V.rows());
  const CliRun part = run_cli("partial " + off + " --out " + dir.file("p") +
                                  " --simplify-above 1000 --simplified-vertices 1500 -q", dir);
  ASSERT_EQ(part.code, 0) << part.err;
  const nlohmann::json report = nlohmann::json::parse(iotest::read_raw(dir.file("p/partial.json")));
  const int on = report["parameters"]["detected_on_vertices"].get<int>();
  EXPECT_GT(on, 1000);
  EXPECT_LT(on, 2000);
  EXPECT_EQ(report["mesh"]["vertices"].get<int>(), n);
  const nlohmann::json& p = report["points"][0];
  const std::vector<int> map = read_index_file(dir.file("p/" + p["map"].get<std::string>()));
  ASSERT_EQ(static_cast<int>(map.size()), n);  // results on the mesh given, not on the copy
  const TriMesh coloured = read_mesh(dir.file("p/" + p["ply"].get<std::string>()));
  EXPECT_EQ(coloured.num_vertices(), n);
  // Inside the part the map is the mirror, to within the copy's resolution. (The part itself is
  // smaller than at full resolution, 0.86 of the area instead of 1: the copy's long thin
  // triangles along the limbs round the map more than elsewhere.)
  const TriMesh mesh(shape.V, shape.F);
  double error = 0;
  int kept = 0;
  for (int v = 0; v < n; ++v)
    if (map[v] >= 0) {
      error += (mesh.V().row(map[v]) - mesh.V().row(shape.symmetries[1][v])).norm();
      ++kept;
    }
  ASSERT_GT(kept, n / 2);
  std::printf("part %.3f of the area, map error in it %.2f edge lengths\n", p["area_fraction"].get<double>(),
              error / kept / mesh.edge_lengths().mean());
  EXPECT_LT(error / kept, 2 * mesh.edge_lengths().mean());
}

// The CLI: `isosym partial` of the tetrahedron exits 0 with its results on the 4 vertices; with
// --subdivide-below 0 it has no candidate to start from (exit 3, as before the copy).
TEST(PartialCli, CoarseMeshIsSolvedOnASubdividedCopy) {
  if (std::string(ISOSYM_CLI_PATH).empty()) GTEST_SKIP() << "CLI not built";
  iotest::TempDir dir;
  const std::string off = iotest::write_raw(dir.file("tet.off"), kTetrahedronOff);
  const CliRun part = run_cli("partial " + off + " --out " + dir.file("p") + " -q", dir);
  ASSERT_EQ(part.code, 0) << part.err;
  const nlohmann::json report = nlohmann::json::parse(iotest::read_raw(dir.file("p/partial.json")));
  EXPECT_GE(report["parameters"]["detected_on_vertices"].get<int>(), 500);
  EXPECT_EQ(report["parameters"]["subdivide_below"].get<int>(), 500);
  const nlohmann::json& p = report["points"][0];
  EXPECT_EQ(read_index_file(dir.file("p/" + p["map"].get<std::string>())).size(), 4u);
  EXPECT_EQ(read_mesh(dir.file("p/" + p["ply"].get<std::string>())).num_vertices(), 4);
  const CliRun itself = run_cli("partial " + off + " --out " + dir.file("q") + " -q --subdivide-below 0", dir);
  EXPECT_EQ(itself.code, 3) << itself.err;
  EXPECT_NE(itself.err.find("no full-symmetry candidate"), std::string::npos) << itself.err;
}

// A shape that is exactly symmetric keeps all of itself. cone3's 120° turn leaves a map with
// next to no noise (0.00012 of the diameter), and τ set from that alone (3 × noise, 0.012 of a
// mean edge) dropped 11% of the surface round a corner; τ is now at least 0.15 mean edges.
TEST(PartialRealData, ExactlySymmetricConeKeepsItsWholeSurface) {
  const std::string path = shared_data("iglict_cone3/data/demo/objs/cone3.obj");
  ISOSYM_REQUIRE_SHARED(path);
  const TriMesh mesh = read_mesh(path);
  const SymmetryResult full = detect_symmetries(mesh, partial_start_options());
  const int best = least_distorted_symmetry(full);
  ASSERT_GT(best, 0);
  const PartialSymmetrySolver solver(mesh, full, best);
  const PartialResult r = solver.solve({});
  const double edge = mesh.edge_lengths().mean() / full.diameter;
  std::printf("cone3: area kept %.4f, tau %.5f (%.2f edges), noise %.5f\n", r.area_fraction, r.tolerance,
              r.tolerance / edge, r.start_asymmetry_median);
  EXPECT_GT(r.area_fraction, 0.999);
  EXPECT_NEAR(r.tolerance, PartialOptions{}.tolerance_floor_edges * edge, 1e-12);
  PartialOptions unfloored;
  unfloored.tolerance_floor_edges = 0;
  const PartialResult old = solver.solve(unfloored);
  EXPECT_LT(old.tolerance, 0.1 * r.tolerance);
  EXPECT_LT(old.area_fraction, 0.95);  // the discretisation's noise dropped as asymmetry
}

// SHREC'07 human 9: its best full map is a reflection of the legs and the torso that leaves the
// arms unswapped (their landmark pairs are far from isometric: elbow to navel 0.35 and 0.66 of
// the diameter on the two sides; test SymmetryRealData.HumanWithOnlyItsLegsSwappedIsNoSymmetry).
// The partial start takes it, not the identity with the legs swapped, which keeps more of the
// area in place (0.32-0.37) than a part may drop (partial_start_options). The part keeps the
// legs and hips, each landmark mapped to its partner as the start map has it or better, and
// drops the right arm. Measured: 0.914 of the area kept, distortion 0.0099 (full 0.0117); leg
// and hip landmarks 0.000-0.081 from their partners (the knees 5 and 6 at 0.081 and 0.075,
// as in the start map), mean 0.025. The map keeps the left arm in place; the u-step keeps it
// (u = 1), and the fixed-patch rule drops the patch about its elbow, not the hand, which the
// map reflects onto itself.
TEST(PartialRealData, HumanWithAsymmetricArmsKeepsItsLegsAndDropsAnArm) {
  const std::string dir = shared_data("shrec07_watertight_bim/Trilateral/Mesh/SCB/Data/watertight_shrec07/");
  ISOSYM_REQUIRE_SHARED(dir + "Meshes/9.off");
  const TriMesh mesh = read_mesh(dir + "Meshes/9.off");
  const LandmarkOrbits orbits = read_landmark_orbits(dir + "Corrs/9.vts", dir + "Corrs/1.sym.info", mesh.num_vertices());
  const PartialStart start = start_partial_symmetry(mesh);
  ASSERT_TRUE(start.solver) << "no full candidate";
  const Symmetry& full = start.full.symmetries[start.symmetry];
  EXPECT_EQ(full.kind, "reflection");
  EXPECT_LE(full.fixed_patch, 0.1);
  const PartialResult& r = start.result;  // solved at the default options while starting
  const GeodesicSolver solver(mesh);
  const double diameter = start.full.diameter;
  const auto u = [&](int l) { return r.membership[orbits.landmarks[l]]; };
  std::printf("human 9: part %.3f of the area, distortion %.4f (full %.4f); u on the right arm %.2f %.2f %.2f, "
              "left arm %.2f %.2f %.2f\n",
              r.area_fraction, r.distortion_mean, r.full_distortion_mean, u(11), u(13), u(15), u(12), u(14), u(16));
  // Landmarks 0-9 (legs) and 34-35 (hips) are left-right pairs (2l, 2l + 1).
  double mean_error = 0;
  const std::vector<int> paired = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 34, 35};
  for (int l : paired) {
    EXPECT_GE(u(l), 0.5) << "landmark " << l;
    const Eigen::VectorXd from_partner = solver.distances_from({orbits.landmarks[l ^ 1]});
    const double error = from_partner[r.full_map[orbits.landmarks[l]]] / diameter;
    const double start_error = from_partner[full.map[orbits.landmarks[l]]] / diameter;
    std::printf("landmark %d: error %.4f (start %.4f)\n", l, error, start_error);
    EXPECT_LE(error, start_error + 0.005) << "landmark " << l;
    mean_error += error / paired.size();
  }
  EXPECT_LT(mean_error, 0.05);
  for (int l : {11, 13, 15}) EXPECT_LT(u(l), 0.5) << "right-arm landmark " << l;  // finger, elbow outside and inside
  EXPECT_GT(r.area_fraction, 0.7);
  EXPECT_LT(r.area_fraction, 0.97);
  EXPECT_LT(r.distortion_mean, r.full_distortion_mean);
  // The map keeps most of the left arm in place (PartialOptions::drop_fixed_patches): the part
  // keeps none of the area it fixes in patches larger than a disc of radius R; without the rule
  // it keeps the arm whole.
  const auto fixed_in_part = [&](const PartialResult& x) {
    const std::vector<char> fixed = map_fixed_faces(mesh, start.full.sample_maps, x.full_map,
                                                    0.5 * start.full.covering_radius, area_weighted_vertex_normals(mesh));
    double area = 0;
    for (int f = 0; f < mesh.num_faces(); ++f) {
      bool in_part = fixed[f];
      for (int c = 0; c < 3 && in_part; ++c) in_part = x.membership[mesh.F()(f, c)] >= 0.5;
      if (in_part) area += mesh.face_areas()[f] / mesh.total_area();
    }
    return area;
  };
  PartialOptions keep;
  keep.drop_fixed_patches = false;
  const PartialResult kept = start.solver->solve(keep);
  std::printf("fixed area in the part %.4f; without the rule %.4f (part %.3f, left elbow u %.2f)\n", fixed_in_part(r),
              fixed_in_part(kept), kept.area_fraction, kept.membership[orbits.landmarks[14]]);
  EXPECT_LT(u(14), 0.5);  // elbow, outside, left arm
  EXPECT_GE(kept.membership[orbits.landmarks[14]], 0.5);
  EXPECT_LT(fixed_in_part(r), 0.5 * fixed_in_part(kept));
  EXPECT_LT(r.area_fraction, kept.area_fraction);
}

// Several starts (PartialStartOptions::starts): each of the least distorted candidates starts
// a solve at the first start's τ, and the part of least objective (Eq. 28) is kept. On SHREC'07
// human 9 the second candidate's part has the lower objective (measured 0.192 against 0.271:
// both arms dropped, 0.897 of the area kept at distortion 0.0063, against 0.914 at 0.0099), but
// its map turns the body half round, front to back: the mid-line landmarks move 0.12-0.17 of the
// diameter (mean 0.11; the default start's 0-0.16, mean 0.06) and the hips (34, 35) land 0.12
// from their partners, which the default start's part maps them onto (0.013-0.015). The
// objective is what is minimised; which symmetry a user means, it cannot say.
TEST(PartialRealData, SeveralStartsKeepThePartOfLeastObjective) {
  const std::string dir = shared_data("shrec07_watertight_bim/Trilateral/Mesh/SCB/Data/watertight_shrec07/");
  ISOSYM_REQUIRE_SHARED(dir + "Meshes/9.off");
  const TriMesh mesh = read_mesh(dir + "Meshes/9.off");
  const LandmarkOrbits orbits = read_landmark_orbits(dir + "Corrs/9.vts", dir + "Corrs/1.sym.info", mesh.num_vertices());
  PartialStartOptions one;
  one.detect.max_rejections = 6;  // so that the search reaches the second candidate
  PartialStartOptions several = one;
  several.starts = 3;
  const PartialStart single = start_partial_symmetry(mesh, one), multi = start_partial_symmetry(mesh, several);
  ASSERT_TRUE(single.solver && multi.solver);
  ASSERT_EQ(single.trials.size(), 1u);
  ASSERT_GE(multi.trials.size(), 2u);
  // The first trial is the single start, solved the same way (τ of its own map, kept for the rest).
  EXPECT_EQ(multi.trials[0].symmetry, single.symmetry);
  EXPECT_NEAR(multi.trials[0].objective, single.trials[0].objective, 1e-12);
  EXPECT_EQ(single.solve_options.tolerance, 0.0);
  EXPECT_NEAR(multi.solve_options.tolerance, single.result.tolerance, 1e-12);
  double least = multi.trials[0].objective;
  for (const PartialStart::Trial& t : multi.trials) {
    std::printf("start %d (%s, full distortion %.4f): objective %.4f, part %.3f of the area at %.4f\n", t.symmetry,
                multi.full.symmetries[t.symmetry].kind.c_str(),
                multi.full.symmetries[t.symmetry].distortion_mean / multi.full.diameter, t.objective, t.area_fraction,
                t.distortion_mean);
    least = std::min(least, t.objective);
  }
  for (size_t i = 1; i < multi.trials.size(); ++i)  // tried in order of full distortion
    EXPECT_LE(multi.full.symmetries[multi.trials[i - 1].symmetry].distortion_mean,
              multi.full.symmetries[multi.trials[i].symmetry].distortion_mean);
  EXPECT_EQ(multi.result.objective.back(), least);
  EXPECT_NE(multi.symmetry, single.symmetry);
  EXPECT_LT(multi.result.distortion_mean, 0.8 * single.result.distortion_mean);
  EXPECT_GT(multi.result.area_fraction, 0.85);
  // The chosen map turns the body round: the hip landmarks (34, 35, a left-right pair) land
  // far from their partners, where the default start's part maps them onto each other.
  const GeodesicSolver geodesics(mesh);
  const auto hip_error = [&](const PartialResult& r, int l) {
    const int image = r.map[orbits.landmarks[l]];
    return image < 0 ? -1.0 : geodesics.distances_from({orbits.landmarks[l ^ 1]})[image] / multi.full.diameter;
  };
  for (int l : {34, 35}) {
    std::printf("hip landmark %d: %.3f from its partner (default start %.3f)\n", l, hip_error(multi.result, l),
                hip_error(single.result, l));
    EXPECT_GT(hip_error(multi.result, l), 0.08) << l;
    EXPECT_GE(hip_error(single.result, l), 0.0) << l;
    EXPECT_LT(hip_error(single.result, l), 0.03) << l;
  }
}
