// SPDX-License-Identifier: MPL-2.0
// The signed area asymmetry: which part of a pair is the larger, and by how much.
#include "isosym/baselines.hpp"
#include "isosym/io.hpp"
#include "isosym/sampling.hpp"
#include "isosym/shapes.hpp"
#include "isosym/symmetry.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

using namespace isosym;
using isosym::test::tosca;

namespace {

double abs_quantile(const Eigen::VectorXd& a, double q) {
  std::vector<double> v(a.data(), a.data() + a.size());
  for (double& x : v) x = std::abs(x);
  const size_t at = static_cast<size_t>(q * (v.size() - 1));
  std::nth_element(v.begin(), v.begin() + at, v.end());
  return v[at];
}

// Area-weighted mean of a over the vertices where keep(v) holds.
template <typename Keep>
double mean_where(const TriMesh& mesh, const Eigen::VectorXd& a, Keep keep) {
  double sum = 0, area = 0;
  for (int v = 0; v < mesh.num_vertices(); ++v)
    if (keep(v)) {
      sum += mesh.vertex_areas()[v] * a[v];
      area += mesh.vertex_areas()[v];
    }
  return area > 0 ? sum / area : 0;
}

}  // namespace

// The humanoid with its left arm (-x) stretched 1.3×: the detected reflection compresses that
// arm onto the other, so the stretched arm reads positive (the larger of the pair), its partner
// negative, the trunk about zero, and the peak lies on the stretched arm.
TEST(AreaAsymmetry, StretchedArmIsTheLargerSide) {
  const isosym::test::DetectedShape detected = isosym::test::detected_stretched_arm_humanoid();
  const auto& [shape, mesh, r] = detected;
  ASSERT_EQ(r.group.name, "C2");
  const GeodesicSolver solver(mesh);
  const std::vector<Eigen::VectorXd> area = area_asymmetries(solver, r);
  ASSERT_EQ(area.size(), 2u);
  EXPECT_EQ(area[0].cwiseAbs().maxCoeff(), 0.0);
  const Eigen::VectorXd& a = area[1];
  ASSERT_EQ(a.size(), mesh.num_vertices());
  const auto& V = shape.V;
  const double reach = V.col(0).maxCoeff();  // the right hand's tip
  const double stretched = mean_where(mesh, a, [&](int v) { return V(v, 0) < -0.5 * reach; });
  const double partner = mean_where(mesh, a, [&](int v) { return V(v, 0) > 0.5 * reach; });
  const double trunk = mean_where(mesh, a, [&](int v) { return std::abs(V(v, 0)) < 0.2 * reach; });
  Eigen::Index peak = 0;
  a.maxCoeff(&peak);
  std::printf("stretched arm %.3f, its partner %.3f, trunk %.4f; peak %.3f at x = %.2f (reach %.2f)\n", stretched,
              partner, trunk, a[peak], V(peak, 0), reach);
  EXPECT_GT(stretched, 0.15);
  EXPECT_LT(partner, 0.0);
  EXPECT_LT(std::abs(trunk), 0.02);
  EXPECT_LT(V(peak, 0), -0.6 * reach);
  // A wider neighbourhood spreads the same signal thinner.
  AreaAsymmetryOptions wide;
  wide.radius_factor = 2;
  const double stretched_wide =
      mean_where(mesh, area_asymmetries(solver, r, wide)[1], [&](int v) { return V(v, 0) < -0.5 * reach; });
  EXPECT_GT(stretched_wide, 0.05);
  EXPECT_LT(stretched_wide, stretched);
}

// The pentapus's exact D5 on its symmetric mesh: every element, rotations through their
// inverses from the Cayley table, reads next to nothing, and a reflection's field is odd.
TEST(AreaAsymmetry, ExactSymmetriesReadZero) {
  const GeneratedShape shape = make_pentapus();
  const TriMesh mesh(shape.V, shape.F);
  const GeodesicSolver solver(mesh);
  const FarthestPointSamples fps = farthest_point_samples(solver, 128);
  const SymmetryResult r = measure_symmetries(solver, fps, shape.symmetries);
  ASSERT_EQ(r.group.name, "D5");
  const std::vector<Eigen::VectorXd> area = area_asymmetries(solver, r);
  for (size_t k = 1; k < area.size(); ++k)
    EXPECT_LT(area[k].cwiseAbs().maxCoeff(), 1e-3) << "element " << k;
  // The raw log ratio of a snapped map is biased, the same on both sides; here it is tiny.
  const Eigen::VectorXd ratio = log_area_ratio(mesh, fps.maps, shape.symmetries[1], r.symmetries[1].orientation_reversing,
                                               fps.covering_radius);
  EXPECT_LT(ratio.cwiseAbs().maxCoeff(), 0.01);
}

// On real near-symmetric shapes the field stays small beside the stretched arm's 0.26 (TOSCA
// michael0, cat0: the 95th percentile of |A| measured 0.092 and 0.004 at the default scale).
TEST(AreaAsymmetryRealData, ToscaReflectionsReadSmall) {
  for (const char* name : {"michael0", "cat0"}) {
    ISOSYM_REQUIRE_SHARED(tosca(name));
    const TriMesh mesh = read_mesh(tosca(name));
    const SymmetryResult r = detect_symmetries_with("isosym", mesh);
    ASSERT_GE(r.symmetries.size(), 2u) << name;
    const GeodesicSolver solver(mesh);
    const Eigen::VectorXd a = area_asymmetries(solver, r)[1];
    const double p95 = abs_quantile(a, 0.95), median = abs_quantile(a, 0.5);
    std::printf("%s: |A| median %.4f, 95th percentile %.4f, max %.3f\n", name, median, p95, a.cwiseAbs().maxCoeff());
    EXPECT_LT(p95, 0.13) << name;
    EXPECT_LT(median, 0.01) << name;
    // A reflection's field is odd: A(g(v)) = -A(v) up to where g is not an involution.
    const std::vector<int>& g = r.symmetries[1].map;
    double odd = 0, total = 0;
    for (int v = 0; v < mesh.num_vertices(); ++v) {
      odd += std::abs(a[v] + a[g[v]]);
      total += std::abs(a[v]);
    }
    EXPECT_LT(odd, 0.5 * total) << name;
  }
}

TEST(AreaAsymmetry, RejectsBadInput) {
  const GeneratedShape shape = make_pentapus();
  const TriMesh mesh(shape.V, shape.F);
  const GeodesicSolver solver(mesh);
  const FarthestPointSamples fps = farthest_point_samples(solver, 16);
  EXPECT_THROW(log_area_ratio(mesh, fps.maps, shape.symmetries[1], true, 0.0), InvalidInput);
  EXPECT_THROW(log_area_ratio(mesh, fps.maps, std::vector<int>(5, 0), true, 0.1), InvalidInput);
  std::vector<int> out_of_range = shape.symmetries[1];
  out_of_range[0] = mesh.num_vertices();
  EXPECT_THROW(log_area_ratio(mesh, fps.maps, out_of_range, true, 0.1), InvalidInput);
  EXPECT_THROW(log_area_ratio(mesh, fps.maps.leftCols(10), shape.symmetries[1], true, 0.1), InvalidInput);
  SymmetryResult r;
  r.symmetries.resize(1);
  AreaAsymmetryOptions bad;
  bad.radius_factor = -1;
  EXPECT_THROW(area_asymmetries(solver, r, bad), InvalidInput);
  EXPECT_THROW(summarize_asymmetry(solver, r, 3, Eigen::VectorXd::Zero(mesh.num_vertices())), InvalidInput);
  EXPECT_THROW(summarize_asymmetry(solver, r, 0, Eigen::VectorXd::Zero(4)), InvalidInput);
}
