// SPDX-License-Identifier: MPL-2.0
#include "isosym/geodesic.hpp"
#include "isosym/io.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <cstdio>

using namespace isosym;
using namespace isosym::test;

namespace {

// Mean relative error of FMM against `exact` over vertices with exact distance > cutoff.
double mean_relative_error(const Eigen::VectorXd& d, const Eigen::VectorXd& exact, double cutoff) {
  double sum = 0;
  int count = 0;
  for (int v = 0; v < d.size(); ++v)
    if (exact[v] > cutoff) {
      sum += std::abs(d[v] - exact[v]) / exact[v];
      ++count;
    }
  return count ? sum / count : 0;
}

}  // namespace

TEST(Geodesic, PlaneIsExactForAPointSourceAtAVertex) {
  // The virtual-source update is exact on flat domains for a vertex source (up to the float
  // storage of the per-corner geometry, ~1e-7 relative).
  const MatrixV V = grid_vertices(30, 30, 1.0, 1.0);
  const MatrixF F = grid_faces(30, 30);
  const int source = 15 * 31 + 15;
  const Eigen::VectorXd d = geodesic_distances_from(V, F, {source});
  double worst = 0;
  for (int v = 0; v < V.rows(); ++v)
    worst = std::max(worst, std::abs(d[v] - (V.row(v) - V.row(source)).norm()));
  EXPECT_LT(worst, 1e-6);
}

TEST(Geodesic, PlaneErrorFromASurfacePointShrinksUnderRefinement) {
  // A source inside a face: error comes from the start-up, and must shrink with h.
  double previous = 1;
  for (int n : {8, 16, 32, 64}) {
    const MatrixV V = grid_vertices(n, n, 1.0, 1.0);
    const MatrixF F = grid_faces(n, n);
    const TriMesh mesh(V, F);
    GeodesicSolver solver(mesh);
    SurfacePoint p;
    p.face = 0;  // in the corner cell, a generic point
    p.bary = Eigen::Vector3d(0.2, 0.5, 0.3);
    Eigen::Vector3d x = Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k) x += p.bary[k] * V.row(F(0, k)).transpose();
    const Eigen::VectorXd d = solver.distances_from_point(p);
    Eigen::VectorXd exact(V.rows());
    for (int v = 0; v < V.rows(); ++v) exact[v] = (V.row(v).transpose() - x).norm();
    const double err = mean_relative_error(d, exact, 0.05);
    EXPECT_LE(err, previous * 1.0001) << "n = " << n;
    previous = err;
  }
  EXPECT_LT(previous, 1e-3);
}

TEST(Geodesic, SphereGreatCircleErrorIsFirstOrderOrBetter) {
  // Observed here: relative error drops by ~4x per halving of h (second order) on icospheres.
  std::vector<double> errors, h;
  for (int level = 2; level <= 5; ++level) {
    MatrixV V;
    MatrixF F;
    icosphere(level, V, F);
    const Eigen::VectorXd d = geodesic_distances_from(V, F, {0});
    Eigen::VectorXd exact(V.rows());
    for (int v = 0; v < V.rows(); ++v)
      exact[v] = std::acos(std::clamp(V.row(v).dot(V.row(0)), -1.0, 1.0));
    errors.push_back(mean_relative_error(d, exact, 0.05 * M_PI));
    h.push_back(std::pow(0.5, level));
  }
  for (size_t i = 1; i < errors.size(); ++i) {
    const double order = std::log(errors[i - 1] / errors[i]) / std::log(h[i - 1] / h[i]);
    std::printf("sphere level %zu: mean relative error %.5f%%, observed order %.2f\n", i + 2,
                100 * errors[i], order);
    EXPECT_GT(order, 0.9) << "level " << i + 2;
  }
  EXPECT_LT(errors.back(), 0.005);
}

TEST(Geodesic, DistanceIsNearlySymmetric) {
  MatrixV V;
  MatrixF F;
  icosphere(4, V, F);
  V.col(0) *= 1.7;  // an ellipsoid: no exactness by symmetry of the mesh
  const TriMesh mesh(V, F);
  GeodesicSolver solver(mesh);
  const std::vector<int> pts = {0, 100, 777, 1500, 2400};
  const MatrixXfR D = solver.distance_matrix(pts);
  for (size_t a = 0; a < pts.size(); ++a)
    for (size_t b = 0; b < pts.size(); ++b)
      EXPECT_NEAR(D(a, pts[b]), D(b, pts[a]), 0.01 * std::max(1e-3f, D(a, pts[b])));
}

TEST(Geodesic, NeverAboveEdgeDijkstraByMuchAndMultiSourceIsMinimum) {
  MatrixV V;
  MatrixF F;
  icosphere(4, V, F);
  const TriMesh mesh(V, F);
  GeodesicSolver solver(mesh);
  const Eigen::VectorXd fmm = solver.distances_from({5});
  const Eigen::VectorXd dij = edge_dijkstra_distances_from(mesh, {5});
  for (int v = 0; v < V.rows(); ++v) EXPECT_LE(fmm[v], dij[v] * (1 + 1e-6) + 1e-12);
  const Eigen::VectorXd a = solver.distances_from({5}), b = solver.distances_from({900});
  const Eigen::VectorXd ab = solver.distances_from({5, 900});
  // Away from the line where the fronts meet, the two-source field is the nearer source's
  // field exactly. On that line triangle updates would mix the two fronts' values (and
  // undershoot), so the solver uses edge updates there: never below the minimum, and above it
  // by a bounded first-order amount.
  const double h = mesh.edge_lengths().maxCoeff();
  double worst_above = 0;
  for (int v = 0; v < V.rows(); ++v) {
    const double m = std::min(a[v], b[v]);
    if (std::abs(a[v] - b[v]) > 6 * h) {
      EXPECT_NEAR(ab[v], m, 1e-12);
    }
    EXPECT_GE(ab[v], m - 1e-9);
    worst_above = std::max(worst_above, (ab[v] - m) / m);
  }
  EXPECT_LT(worst_above, 0.01);
}

TEST(Geodesic, StopRadiusLeavesFartherVerticesInfinite) {
  MatrixV V;
  MatrixF F;
  icosphere(3, V, F);
  const TriMesh mesh(V, F);
  GeodesicSolver solver(mesh);
  const Eigen::VectorXd full = solver.distances_from({0});
  FastMarchingOptions options;
  options.stop_radius = 1.0;
  const Eigen::VectorXd part = solver.distances_from({0}, options);
  for (int v = 0; v < V.rows(); ++v) {
    if (full[v] < 0.95) {
      EXPECT_DOUBLE_EQ(part[v], full[v]);
    }
    if (full[v] > 1.2) {
      EXPECT_TRUE(std::isinf(part[v]));
    }
  }
}

TEST(Geodesic, DistanceMatrixMatchesSingleSourceRuns) {
  MatrixV V;
  MatrixF F;
  icosphere(3, V, F);
  const TriMesh mesh(V, F);
  GeodesicSolver solver(mesh);
  const std::vector<int> sources = {0, 7, 99, 300, 641};
  const MatrixXfR D = solver.distance_matrix(sources);
  ASSERT_EQ(D.rows(), 5);
  ASSERT_EQ(D.cols(), V.rows());
  for (int r = 0; r < 5; ++r) {
    const Eigen::VectorXd d = solver.distances_from({sources[r]});
    for (int v = 0; v < V.rows(); ++v) EXPECT_FLOAT_EQ(D(r, v), static_cast<float>(d[v]));
  }
  EXPECT_THROW(solver.distances_from({-1}), InvalidInput);
  EXPECT_THROW(solver.distances_from({}), InvalidInput);
}

// Geodesic Voronoi cells: each vertex is labelled with its nearest seed, computed block by block
// (more than one block of 64 seeds here); a repeated seed leaves its cell to the first copy.
TEST(Geodesic, VoronoiCellsAreTheNearestSeeds) {
  MatrixV V;
  MatrixF F;
  icosphere(3, V, F);
  const TriMesh mesh(V, F);
  GeodesicSolver solver(mesh);
  std::vector<int> seeds;
  for (int k = 0; k < 70; ++k) seeds.push_back((k * 37) % static_cast<int>(V.rows()));
  seeds.push_back(seeds[3]);  // a repeat: label 70 takes no vertex
  const std::vector<int> labels = geodesic_voronoi_labels(solver, seeds);
  ASSERT_EQ(labels.size(), static_cast<size_t>(V.rows()));
  std::vector<Eigen::VectorXd> maps;
  for (int s : seeds) maps.push_back(solver.distances_from({s}));
  for (int v = 0; v < V.rows(); ++v) {
    ASSERT_GE(labels[v], 0);
    ASSERT_LT(labels[v], 70);
    double best = std::numeric_limits<double>::infinity();
    for (const Eigen::VectorXd& d : maps) best = std::min(best, static_cast<double>(static_cast<float>(d[v])));
    EXPECT_FLOAT_EQ(static_cast<float>(maps[labels[v]][v]), static_cast<float>(best)) << "vertex " << v;
  }
  for (int k = 0; k < 70; ++k) EXPECT_EQ(labels[seeds[k]], k);
  EXPECT_THROW(geodesic_voronoi_labels(solver, {}), InvalidInput);
  EXPECT_THROW(geodesic_voronoi_labels(solver, {0, static_cast<int>(V.rows())}), InvalidInput);
}

// The cache computes only the maps an interpolated distance reads, and its interpolation is the
// barycentric blend of the corner maps.
TEST(Geodesic, DistanceCacheFetchesOnlyTheCornersAPointReads) {
  MatrixV V;
  MatrixF F;
  icosphere(3, V, F);
  const TriMesh mesh(V, F);
  GeodesicSolver solver(mesh);
  DistanceMapCache cache(solver);
  SurfacePoint on_vertex;  // corner 0 of face 5
  on_vertex.face = 5;
  on_vertex.bary = Eigen::Vector3d(1, 0, 0);
  SurfacePoint on_edge;  // between corners 1 and 2 of face 9
  on_edge.face = 9;
  on_edge.bary = Eigen::Vector3d(0, 0.25, 0.75);
  cache.prefetch_points({on_vertex, on_edge, on_vertex});
  EXPECT_EQ(cache.size(), 3u);
  EXPECT_TRUE(cache.has(F(5, 0)));
  EXPECT_FALSE(cache.has(F(5, 1)));
  EXPECT_TRUE(cache.has(F(9, 1)) && cache.has(F(9, 2)));
  const Eigen::VectorXd d1 = solver.distances_from({F(9, 1)}), d2 = solver.distances_from({F(9, 2)});
  for (int w : {0, 17, 400})
    EXPECT_NEAR(cache.to_vertex(on_edge, w), 0.25 * float(d1[w]) + 0.75 * float(d2[w]), 1e-9);
  // Prefetching again computes nothing new; a vertex out of range is an error, not a crash.
  cache.prefetch_points({on_edge});
  EXPECT_EQ(cache.size(), 3u);
  EXPECT_THROW(cache.prefetch({static_cast<int>(V.rows())}), InvalidInput);
  EXPECT_THROW(cache.map(-1), InvalidInput);
  EXPECT_FALSE(cache.has(-1));
}

// The maps live in slabs of many maps each (2 MB first, then larger): filling a cache across
// several slabs, in batches and by insert, keeps every earlier map where it was and intact,
// also when the cache is moved.
TEST(Geodesic, DistanceCacheKeepsEveryMapAcrossItsSlabs) {
  MatrixV V;
  MatrixF F;
  icosphere(4, V, F);  // 2562 vertices: 10 kB a map, 204 maps in the first slab
  const TriMesh mesh(V, F);
  GeodesicSolver solver(mesh);
  const int n = mesh.num_vertices();
  DistanceMapCache cache(solver);
  std::vector<int> first, second;
  for (int v = 0; v < n; v += 2) first.push_back(v);
  for (int v = 1; v < n; v += 4) second.push_back(v);
  cache.prefetch(first);
  const float* kept = cache.map(0);
  const std::vector<float> map0(kept, kept + n);
  cache.prefetch(second);
  std::vector<float> inserted(n);
  const Eigen::VectorXd d3 = solver.distances_from({3});
  for (int w = 0; w < n; ++w) inserted[w] = static_cast<float>(d3[w]);
  cache.insert(3, inserted.data());
  const size_t expected = first.size() + second.size() + 1;
  EXPECT_EQ(cache.size(), expected);
  EXPECT_EQ(cache.map(0), kept);
  EXPECT_TRUE(std::equal(map0.begin(), map0.end(), kept));
  DistanceMapCache moved(std::move(cache));
  for (int v = 0; v < n; ++v) {
    if (!(v % 2 == 0 || v % 4 == 1 || v == 3)) {
      EXPECT_FALSE(moved.has(v));
      continue;
    }
    const Eigen::VectorXd d = solver.distances_from({v});
    const float* m = moved.map(v);
    int wrong = 0;
    for (int w = 0; w < n; ++w) wrong += m[w] != static_cast<float>(d[w]);
    EXPECT_EQ(wrong, 0) << "map of vertex " << v;
  }
  EXPECT_EQ(moved.map(0), kept);
  EXPECT_EQ(moved.size(), expected);
}

// SPEC §1 / issue target: mean relative error <= 1% against CGAL's exact polyhedral geodesic
// on TOSCA michael0, cat0, horse0, over vertices farther than 5% of the diameter.
TEST(GeodesicRealData, WithinOnePercentOfExactOnTosca) {
  for (const char* name : {"michael0", "cat0", "horse0"}) {
    const std::string path = tosca(name);
    ISOSYM_REQUIRE_SHARED(path);
    const TriMesh mesh = read_mesh(path);
    GeodesicSolver solver(mesh);
    const double diameter = approximate_geodesic_diameter(solver);
    double fmm_sum = 0, dijkstra_sum = 0;
    const int n = mesh.num_vertices();
    for (int source : {0, n / 3, 2 * n / 3}) {
      const Eigen::VectorXd exact = exact_geodesic_distances(mesh.V(), mesh.F(), source);
      fmm_sum += mean_relative_error(solver.distances_from({source}), exact, 0.05 * diameter);
      dijkstra_sum +=
          mean_relative_error(edge_dijkstra_distances_from(mesh, {source}), exact, 0.05 * diameter);
    }
    std::printf("%s: FMM mean relative error %.3f%%, edge Dijkstra %.3f%%\n", name,
                100 * fmm_sum / 3, 100 * dijkstra_sum / 3);
    EXPECT_LT(fmm_sum / 3, 0.01) << name;
    EXPECT_LT(fmm_sum, dijkstra_sum) << name;
  }
}
