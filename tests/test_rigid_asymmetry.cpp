// SPDX-License-Identifier: MPL-2.0
// Extrinsic asymmetry: the rigid motion that realises a symmetry, the distance of each
// partner from where it puts the vertex, and the shape's symmetric part.
#include "isosym/baselines.hpp"
#include "isosym/io.hpp"
#include "isosym/shapes.hpp"
#include "isosym/symmetry.hpp"
#include "test_support.hpp"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

using namespace isosym;

namespace {

// A rigid motion that moves the shape off its axes, so that no plane or axis is found by luck.
Eigen::Matrix3d tilt() {
  return (Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()) *
          Eigen::AngleAxisd(-0.4, Eigen::Vector3d::UnitZ()))
      .toRotationMatrix();
}
const Eigen::Vector3d kShift(0.3, -1.2, 2.5);

MatrixV moved(const MatrixV& V) {
  MatrixV out = V;
  for (Eigen::Index v = 0; v < V.rows(); ++v) out.row(v) = (tilt() * V.row(v).transpose() + kShift).transpose();
  return out;
}

double rms_between(const TriMesh& mesh, const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) {
  return std::sqrt(mesh.vertex_areas().dot((A - B).rowwise().squaredNorm()) / mesh.total_area());
}

}  // namespace

// The generated humanoid is mirror-symmetric about x = 0: moved rigidly, its exact mirror map
// is realised by the moved plane, every partner exactly where the mirror puts it.
TEST(RigidAsymmetry, ExactMirrorIsThePlaneThroughTheMovedShape) {
  const GeneratedShape shape = make_humanoid();
  ASSERT_GE(shape.symmetries.size(), 2u);
  const TriMesh mesh(moved(shape.V), shape.F);
  const RigidSymmetryFit fit = fit_rigid_symmetry(mesh, shape.symmetries[1], true, true);
  const Eigen::Vector3d expected = tilt() * Eigen::Vector3d::UnitX();
  EXPECT_TRUE(fit.plane);
  EXPECT_GT(std::abs(fit.plane_normal.dot(expected)), 1 - 1e-9);
  // The plane passes through the moved origin (the body's mid-plane was x = 0).
  EXPECT_NEAR(fit.plane_normal.dot(kShift), fit.plane_offset, 1e-9);
  EXPECT_NEAR(fit.linear.determinant(), -1.0, 1e-12);
  EXPECT_LT(fit.rms, 1e-9);
  EXPECT_LT(fit.max, 1e-9);
  // Kabsch's rotation-reflection finds the same mirror.
  const RigidSymmetryFit kabsch = fit_rigid_symmetry(mesh, shape.symmetries[1], true, false);
  EXPECT_FALSE(kabsch.plane);
  EXPECT_LT((kabsch.linear - fit.linear).norm(), 1e-9);
  EXPECT_LT(kabsch.rms, 1e-9);
  // A symmetric shape is its own symmetric part.
  const Eigen::MatrixXd S = symmetrized_positions(mesh, {fit_rigid_symmetry(mesh, shape.symmetries[0], false, false), fit});
  EXPECT_LT((S - mesh.V()).cwiseAbs().maxCoeff(), 1e-9);
}

// The pentapus's D5 is extrinsic too: its turns are rotations about the body's axis, its
// mirrors planes through it. Noise the elements do not share is evened out by the group
// average: about 1/sqrt(10) of it stays.
TEST(RigidAsymmetry, GroupAverageEvensOutNoise) {
  const GeneratedShape shape = make_pentapus();
  ASSERT_EQ(shape.symmetries.size(), 10u);
  const TriMesh clean(moved(shape.V), shape.F);
  const Eigen::Vector3d axis = tilt() * Eigen::Vector3d::UnitZ();
  for (size_t k = 1; k < 10; ++k) {
    const bool mirror = k >= 5;
    const RigidSymmetryFit fit = fit_rigid_symmetry(clean, shape.symmetries[k], mirror, mirror);
    EXPECT_LT(fit.rms, 1e-6) << k;
    EXPECT_LT((fit.linear * axis - axis).norm(), 1e-6) << k;  // every element keeps the axis
    if (mirror) {
      EXPECT_LT(std::abs(fit.plane_normal.dot(axis)), 1e-6) << k;
    }
  }
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.02);
  MatrixV V = clean.V();
  for (Eigen::Index v = 0; v < V.rows(); ++v)
    for (int c = 0; c < 3; ++c) V(v, c) += noise(rng);
  const TriMesh noisy(V, shape.F);
  // Partners at the vertices (no surface steps): the noise is in every direction.
  RigidSymmetryOptions at_vertices;
  at_vertices.surface_steps = 0;
  std::vector<RigidSymmetryFit> fits;
  for (size_t k = 0; k < 10; ++k)
    fits.push_back(fit_rigid_symmetry(noisy, shape.symmetries[k], k >= 5, k >= 5, at_vertices));
  for (size_t k = 1; k < 10; ++k) EXPECT_GT(fits[k].rms, 0.02) << k;  // about sqrt(2 · 3) · 0.02
  const Eigen::MatrixXd S = symmetrized_positions(noisy, fits);
  const double before = rms_between(clean, noisy.V(), clean.V()), after = rms_between(clean, S, clean.V());
  std::printf("noise %.4f, after the D5 average %.4f (ratio %.3f)\n", before, after, after / before);
  EXPECT_LT(after, 0.45 * before);
  // The symmetric part is symmetric: each element now moves it onto itself.
  const TriMesh symmetric(S, shape.F);
  for (size_t k = 1; k < 10; ++k)
    EXPECT_LT(fit_rigid_symmetry(symmetric, shape.symmetries[k], k >= 5, k >= 5, at_vertices).rms, 0.1 * fits[k].rms)
        << k;
}

// A stretched arm: the mirror still lies near the body's mid-plane, and the partners that lie
// farthest from their mirror positions are on the arms.
TEST(RigidAsymmetry, StretchedArmLiesFarthestFromItsMirrorImage) {
  const isosym::test::DetectedShape detected = isosym::test::detected_stretched_arm_humanoid();
  const auto& [shape, mesh, r] = detected;
  ASSERT_EQ(r.group.name, "C2");
  const std::vector<RigidSymmetryFit> fits = fit_rigid_symmetries(mesh, r);
  ASSERT_EQ(fits.size(), 2u);
  EXPECT_LT(fits[0].rms, 1e-12);  // the identity
  const RigidSymmetryFit& fit = fits[1];
  ASSERT_TRUE(fit.plane);
  const double reach = shape.V.col(0).maxCoeff();
  const double x = shape.V(fit.max_vertex, 0);
  std::printf("plane normal (%.3f %.3f %.3f), offset %.4f; rms %.4f, max %.3f at x = %.2f (reach %.2f)\n",
              fit.plane_normal[0], fit.plane_normal[1], fit.plane_normal[2], fit.plane_offset, fit.rms, fit.max, x,
              reach);
  EXPECT_GT(std::abs(fit.plane_normal[0]), std::cos(5 * M_PI / 180));
  EXPECT_GT(std::abs(x), 0.5 * reach);
  EXPECT_GT(fit.max, 0.1 * reach);
  // The mirror image reaches out of the surface farthest on the stretched arm (x < 0, where
  // the partner distance peaks), beyond its short partner's tip.
  const double xs = shape.V(fit.surface_max_vertex, 0);
  std::printf("surface distance: rms %.4f, largest %+.3f at x = %.2f\n", fit.surface_rms,
              fit.surface_distance[fit.surface_max_vertex], xs);
  EXPECT_GT(fit.surface_distance[fit.surface_max_vertex], 0.05 * reach);
  EXPECT_LT(xs, -0.5 * reach);
  EXPECT_GT(x * xs, 0);  // the side the partner distance peaks on
  // The trunk is nearly where its mirror puts it.
  double trunk = 0;
  for (int v = 0; v < mesh.num_vertices(); ++v)
    if (std::abs(shape.V(v, 0)) < 0.2 * reach) trunk = std::max(trunk, fit.mirror_distance[v]);
  EXPECT_LT(trunk, 0.25 * fit.max);
  // The symmetric part keeps the trunk where it was.
  const Eigen::MatrixXd S = symmetrized_positions(mesh, fits);
  double trunk_moved = 0;
  for (int v = 0; v < mesh.num_vertices(); ++v)
    if (std::abs(shape.V(v, 0)) < 0.2 * reach) trunk_moved = std::max(trunk_moved, (S.row(v) - shape.V.row(v)).norm());
  EXPECT_LT(trunk_moved, 0.25 * fit.max);
}

// The surface distance measures each mirrored vertex against the surface itself, so a map
// that slips along the surface reads nothing (the partner distance reads the slip), and it is
// signed: a side pushed out reads +, its partner -.
TEST(RigidAsymmetry, SurfaceDistanceIgnoresSlipAndSaysWhichSideBulges) {
  const GeneratedShape shape = make_humanoid();
  const TriMesh mesh(moved(shape.V), shape.F);
  const int n = mesh.num_vertices();
  const double edge = mesh.edge_lengths().mean();
  RigidSymmetryOptions at_vertices;
  at_vertices.surface_steps = 0;  // the partner distance keeps the slip
  const RigidSymmetryFit exact = fit_rigid_symmetry(mesh, shape.symmetries[1], true, true, at_vertices);
  EXPECT_LT(exact.surface_max, 1e-9);
  // Every partner slipped to a neighbour of the exact one (seeded).
  std::mt19937 rng(7);
  std::vector<int> slipped = shape.symmetries[1];
  for (int v = 0; v < n; ++v) {
    const int g = slipped[v];
    const int degree = mesh.vv_offsets()[g + 1] - mesh.vv_offsets()[g];
    slipped[v] = mesh.vertex_neighbors()[mesh.vv_offsets()[g] + static_cast<int>(rng() % degree)];
  }
  const RigidSymmetryFit slip = fit_rigid_symmetry(mesh, slipped, true, true, at_vertices);
  std::printf("slipped partners: partner distance rms %.4f, surface distance rms %.5f (mean edge %.4f)\n",
              slip.rms, slip.surface_rms, edge);
  EXPECT_GT(slip.rms, 0.5 * edge);
  EXPECT_LT(slip.surface_rms, 0.1 * slip.rms);
  // The side x > 0 pushed out along its normals by delta.
  const double delta = 0.5 * edge;
  Eigen::MatrixXd N = Eigen::MatrixXd::Zero(n, 3);
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const Eigen::Vector3d a = mesh.V().row(mesh.F()(f, 0)), b = mesh.V().row(mesh.F()(f, 1)),
                          c = mesh.V().row(mesh.F()(f, 2));
    for (int k = 0; k < 3; ++k) N.row(mesh.F()(f, k)) += (b - a).cross(c - a).transpose();
  }
  MatrixV bulged = mesh.V();
  for (int v = 0; v < n; ++v)
    if (shape.V(v, 0) > 1e-9) bulged.row(v) += delta * N.row(v).normalized();
  const TriMesh bulging(bulged, shape.F);
  const RigidSymmetryFit fit = fit_rigid_symmetry(bulging, shape.symmetries[1], true, true);
  double side[2] = {0, 0}, area[2] = {0, 0};
  for (int v = 0; v < n; ++v)
    if (std::abs(shape.V(v, 0)) > 0.05) {
      const int s = shape.V(v, 0) > 0 ? 0 : 1;
      side[s] += bulging.vertex_areas()[v] * fit.surface_distance[v];
      area[s] += bulging.vertex_areas()[v];
    }
  std::printf("pushed out by %.4f: mean surface distance %+.4f on that side, %+.4f on the other\n", delta,
              side[0] / area[0], side[1] / area[1]);
  EXPECT_GT(side[0] / area[0], 0.5 * delta);
  EXPECT_LT(side[1] / area[1], -0.5 * delta);
  // Off: no field.
  RigidSymmetryOptions off;
  off.surface_distance = false;
  EXPECT_EQ(fit_rigid_symmetry(mesh, shape.symmetries[1], true, true, off).surface_distance.size(), 0);
}

TEST(RigidAsymmetry, RejectsBadInput) {
  const GeneratedShape shape = make_humanoid();
  const TriMesh mesh(shape.V, shape.F);
  std::vector<int> short_map(shape.symmetries[1].begin(), shape.symmetries[1].end() - 1);
  EXPECT_THROW(fit_rigid_symmetry(mesh, short_map, true, true), InvalidInput);
  std::vector<int> bad = shape.symmetries[1];
  bad[3] = mesh.num_vertices();
  EXPECT_THROW(fit_rigid_symmetry(mesh, bad, true, true), InvalidInput);
  const RigidSymmetryFit fit = fit_rigid_symmetry(mesh, shape.symmetries[1], true, true);
  RigidSymmetryOptions negative;
  negative.surface_steps = -1;
  EXPECT_THROW(fit_rigid_symmetry(mesh, shape.symmetries[1], true, true, negative), InvalidInput);
  EXPECT_THROW(symmetrized_positions(mesh, {}), InvalidInput);
  const TriMesh other(make_pentapus().V, make_pentapus().F);
  EXPECT_THROW(symmetrized_positions(other, {fit}), InvalidInput);
}

// Real shapes. The cone (iglict cone3) is a rigid D3, turns about y and mirror planes through
// it; its mirrors' vertex maps round every partner a fraction of an edge, which the surface
// steps take out. TOSCA michael0 stands mirror-symmetric; michael1, the same body posed, has no
// rigid mirror while its intrinsic one holds (measured: rigid 0.0021 / 0.0187 of the
// diameter, intrinsic distortion 0.0015 / 0.0063).
TEST(RigidAsymmetryRealData, ConeIsRigidlySymmetricAPosedBodyIsNot) {
  const std::string cone = isosym::test::shared_data("iglict_cone3/data/demo/objs/cone3.obj");
  ISOSYM_REQUIRE_SHARED(cone);
  const TriMesh mesh = read_mesh(cone);
  const SymmetryResult r = detect_symmetries_with("isosym", mesh);
  ASSERT_EQ(r.group.name, "D3");
  RigidSymmetryOptions at_vertices;
  at_vertices.surface_steps = 0;
  const std::vector<RigidSymmetryFit> fits = fit_rigid_symmetries(mesh, r), rounded = fit_rigid_symmetries(mesh, r, at_vertices);
  for (size_t k = 1; k < fits.size(); ++k) {
    const RigidSymmetryFit& f = fits[k];
    std::printf("cone element %zu (%s): rms %.2e of the diameter, %.2e with partners at the vertices\n", k,
                r.symmetries[k].kind.c_str(), f.rms / r.diameter, rounded[k].rms / r.diameter);
    EXPECT_LT((f.linear * Eigen::Vector3d::UnitY() - Eigen::Vector3d::UnitY()).norm(), 1e-3) << k;
    EXPECT_LT(f.rms / r.diameter, 1e-4) << k;
    EXPECT_LE(f.rms, rounded[k].rms + 1e-12) << k;
    // Every mirrored vertex lies on the surface. Measured against the surface, not against its
    // partner, the mirrors' rounded partners do not count either (the turns' are exact).
    std::printf("  surface distance rms %.2e of the diameter, %.2e with partners at the vertices\n",
                f.surface_rms / r.diameter, rounded[k].surface_rms / r.diameter);
    EXPECT_LT(f.surface_rms / r.diameter, 1e-4) << k;
    if (r.symmetries[k].kind == "reflection") {
      EXPECT_LT(rounded[k].surface_rms, 0.1 * rounded[k].rms) << k;
    }
    if (r.symmetries[k].kind == "reflection") {
      EXPECT_TRUE(f.plane) << k;
      EXPECT_LT(std::abs(f.plane_normal.y()), 1e-3) << k;
    }
  }
  // The symmetric part of a symmetric shape is the shape.
  EXPECT_LT((symmetrized_positions(mesh, fits) - mesh.V()).cwiseAbs().maxCoeff(), 1e-3 * r.diameter);

  ISOSYM_REQUIRE_SHARED(isosym::test::tosca("michael1"));
  double rms[2];
  for (int i = 0; i < 2; ++i) {
    const TriMesh body = read_mesh(isosym::test::tosca(i == 0 ? "michael0" : "michael1"));
    const SymmetryResult rb = detect_symmetries_with("isosym", body);
    ASSERT_GE(rb.symmetries.size(), 2u);
    rms[i] = fit_rigid_symmetry(body, rb.symmetries[1].map, true, true).rms / rb.diameter;
    std::printf("michael%d: rigid mirror rms %.4f of the diameter, intrinsic distortion %.4f\n", i, rms[i],
                rb.symmetries[1].distortion_mean / rb.diameter);
  }
  EXPECT_LT(rms[0], 0.005);
  EXPECT_GT(rms[1], 5 * rms[0]);
}
