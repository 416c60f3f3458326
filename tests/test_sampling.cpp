// SPDX-License-Identifier: MPL-2.0
#include "isosym/sampling.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

using namespace isosym;
using namespace isosym::test;

TEST(Sampling, SamplesAreSeparatedAndCoverTheMesh) {
  MatrixV V;
  MatrixF F;
  icosphere(4, V, F);
  V.col(2) *= 0.6;
  const TriMesh mesh(V, F);
  GeodesicSolver solver(mesh);
  const FarthestPointSamples s = farthest_point_samples(solver, 40);
  ASSERT_EQ(s.samples.size(), 40u);
  const double R = s.covering_radius;
  EXPECT_GT(R, 0);
  // R-separated: each sample lies at least R from every earlier one, in the distance field the
  // greedy choice used (from the earlier sample; D is the symmetrised form of these).
  for (int i = 0; i < 40; ++i) {
    for (int j = i + 1; j < 40; ++j) {
      EXPECT_GE(s.maps(i, s.samples[j]), R * (1 - 1e-6)) << i << "," << j;
    }
  }
  // R-covering: every vertex within R of a sample.
  for (int v = 0; v < mesh.num_vertices(); ++v)
    EXPECT_LE(s.maps.col(v).minCoeff(), R * (1 + 1e-6));
  // Insertion radii never increase (greedy farthest-point property).
  for (size_t k = 2; k < s.insertion_radii.size(); ++k)
    EXPECT_LE(s.insertion_radii[k], s.insertion_radii[k - 1] * (1 + 1e-9));
  // D is symmetric with a zero diagonal.
  EXPECT_LT((s.D - s.D.transpose()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT(s.D.diagonal().cwiseAbs().maxCoeff(), 1e-12);
}

TEST(Sampling, DeterministicAndHonoursFirst) {
  MatrixV V;
  MatrixF F;
  icosphere(3, V, F);
  const TriMesh mesh(V, F);
  GeodesicSolver solver(mesh);
  const auto a = farthest_point_samples(solver, 20), b = farthest_point_samples(solver, 20);
  EXPECT_EQ(a.samples, b.samples);
  FarthestPointOptions options;
  options.first = 17;
  options.with_distance_maps = false;
  const auto c = farthest_point_samples(solver, 5, options);
  EXPECT_EQ(c.samples[0], 17);
  EXPECT_EQ(c.maps.size(), 0);
  EXPECT_THROW(farthest_point_samples(solver, 0), InvalidInput);
  EXPECT_THROW(farthest_point_samples(solver, mesh.num_vertices() + 1), InvalidInput);
}

// The selection's marches stop at the covering radius; the maps are still full marches, and
// each sample is the greedy choice over them (farthest from all earlier ones, lowest index on
// ties), as with full marches throughout.
TEST(Sampling, EarlyStoppedSelectionMatchesTheFullGreedyChoice) {
  MatrixV V;
  MatrixF F;
  icosphere(4, V, F);
  V.col(0) *= 1.7;  // no two samples tied by the sphere's symmetry
  V.col(1) *= 0.8;
  const TriMesh mesh(V, F);
  GeodesicSolver solver(mesh);
  const int M = 48;
  const FarthestPointSamples s = farthest_point_samples(solver, M);
  ASSERT_EQ(s.maps.rows(), M);
  for (int k = 0; k < M; ++k) {
    const Eigen::VectorXd full = solver.distances_from({s.samples[k]});
    EXPECT_EQ(s.maps.row(k), full.cast<float>().transpose()) << "map of sample " << k;
  }
  std::vector<double> mind(mesh.num_vertices(), std::numeric_limits<double>::infinity());
  for (int k = 0; k + 1 < M; ++k) {
    const Eigen::VectorXd d = solver.distances_from({s.samples[k]});
    int next = -1;
    double best = -1;
    for (int v = 0; v < mesh.num_vertices(); ++v) {
      mind[v] = std::min(mind[v], d[v]);
      if (mind[v] > best) {
        best = mind[v];
        next = v;
      }
    }
    EXPECT_EQ(s.samples[k + 1], next) << "sample " << k + 1;
    EXPECT_EQ(s.insertion_radii[k + 1], best);
  }
}

// With every vertex a sample no vertex is off one, but the surface between them is: R is then
// half the longest edge, not 0 (ε, δ and the area asymmetry's radius scale with it).
TEST(Sampling, EveryVertexASampleLeavesHalfTheLongestEdgeAsTheRadius) {
  MatrixV V;
  MatrixF F;
  icosphere(0, V, F);
  V.col(2) *= 0.7;  // edges of two lengths
  const TriMesh mesh(V, F);
  GeodesicSolver solver(mesh);
  double longest = 0;
  for (int f = 0; f < mesh.num_faces(); ++f)
    for (int k = 0; k < 3; ++k)
      longest = std::max(longest, (V.row(F(f, k)) - V.row(F(f, (k + 1) % 3))).norm());
  const FarthestPointSamples all = farthest_point_samples(solver, mesh.num_vertices());
  EXPECT_DOUBLE_EQ(all.covering_radius, 0.5 * longest);
  // One vertex short of all, R is that vertex's distance to the samples, as always.
  const FarthestPointSamples most = farthest_point_samples(solver, mesh.num_vertices() - 1);
  double farthest = 0;
  for (int v = 0; v < mesh.num_vertices(); ++v) farthest = std::max(farthest, double(most.maps.col(v).minCoeff()));
  EXPECT_GT(farthest, 0);
  EXPECT_NEAR(most.covering_radius, farthest, 1e-6 * farthest);
}
