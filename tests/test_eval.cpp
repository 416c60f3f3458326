// SPDX-License-Identifier: MPL-2.0
// Evaluation against ground truth: d_C and "% within" on generated meshes (known answers), the
// stop-radius fast path, TOSCA pairs and SHREC'07 landmark orbits, and the `eval` command.
#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <omp.h>
#include <sys/wait.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <map>
#include <numeric>
#include <random>
#include <set>

#include "io_test_helpers.hpp"
#include "isosym/eval.hpp"
#include "isosym/io.hpp"
#include "test_support.hpp"

using namespace isosym;
using namespace isosym::test;
using isosym::iotest::expect_error;
using isosym::iotest::TempDir;
using isosym::iotest::write_raw;

namespace {

std::vector<int> identity_map(int n) {
  std::vector<int> m(n);
  for (int v = 0; v < n; ++v) m[v] = v;
  return m;
}

GroundTruthPairs identity_truth(int n) {
  GroundTruthPairs t;
  t.src = identity_map(n);
  t.dst = t.src;
  return t;
}

TriMesh sphere(int level) {
  MatrixV V;
  MatrixF F;
  icosphere(level, V, F);
  return TriMesh(V, F);
}

// A TOSCA/FAUST mesh with its reflection's ground-truth pairs (X.vts -> X.sym.vts in corres/).
struct MeshWithTruth {
  std::string name;
  TriMesh mesh;
  GroundTruthPairs truth;
};
MeshWithTruth read_mesh_with_truth(const std::string& off) {
  const std::string stem = off.substr(0, off.size() - 4);
  const std::string dir = stem.substr(0, stem.rfind('/')) + "/corres" + stem.substr(stem.rfind('/'));
  TriMesh mesh = read_mesh(off);
  GroundTruthPairs truth = read_ground_truth_pairs(dir + ".vts", dir + ".sym.vts", mesh.num_vertices());
  return {stem.substr(stem.rfind('/') + 1), std::move(mesh), std::move(truth)};
}

std::string octopus(const std::string& file) {
  return shared_data("shrec07_watertight_bim/Trilateral/Mesh/SCB/Data/watertight_shrec07/" + file);
}

}  // namespace

TEST(EvalCorrespondence, IdentityMapScoresZero) {
  const TriMesh mesh = sphere(3);
  GeodesicSolver solver(mesh);
  const CorrespondenceError e = evaluate_map(solver, identity_map(mesh.num_vertices()),
                                             identity_truth(mesh.num_vertices()), M_PI);
  EXPECT_EQ(e.d_c, 0.0);
  EXPECT_EQ(e.mean_err_sqrt_area, 0.0);
  ASSERT_EQ(e.within.size(), CorrespondenceOptions{}.thresholds.size());
  for (double w : e.within) EXPECT_EQ(w, 1.0);
  EXPECT_EQ(e.errors.size(), static_cast<size_t>(mesh.num_vertices()));
}

TEST(EvalCorrespondence, ShiftedMapOnAGridHasTheShiftAsError) {
  // Unit square, 20 x 20 cells (h = 0.05); FMM is exact on the plane from a vertex, so shifting
  // by one node along x costs h, along the diagonal h sqrt 2.
  const int nx = 20;
  const double h = 1.0 / nx;
  const TriMesh mesh(grid_vertices(nx, nx, 1.0, 1.0), grid_faces(nx, nx));
  GeodesicSolver solver(mesh);
  const double diameter = std::sqrt(2.0);
  GroundTruthPairs truth;
  std::vector<int> shift_x = identity_map(mesh.num_vertices()), shift_xy = shift_x;
  for (int j = 0; j < nx; ++j)
    for (int i = 0; i < nx; ++i) {
      const int v = j * (nx + 1) + i;
      truth.src.push_back(v);
      truth.dst.push_back(v);
      shift_x[v] = v + 1;
      shift_xy[v] = v + nx + 2;
    }
  CorrespondenceOptions opt;
  opt.thresholds = {0.04, 0.06, 0.08};
  const CorrespondenceError ex = evaluate_map(solver, shift_x, truth, diameter, opt);
  for (double e : ex.errors) EXPECT_NEAR(e, h, 1e-9);
  EXPECT_NEAR(ex.d_c, h / diameter, 1e-9);
  EXPECT_NEAR(ex.mean_err_sqrt_area, h, 1e-9);  // area 1
  EXPECT_EQ(ex.within, (std::vector<double>{0, 1, 1}));
  const CorrespondenceError exy = evaluate_map(solver, shift_xy, truth, diameter, opt);
  // Cells without that diagonal edge go through a triangle update: exact up to rounding.
  for (double e : exy.errors) EXPECT_NEAR(e, h * std::sqrt(2.0), 1e-7);
  EXPECT_EQ(exy.within, (std::vector<double>{0, 0, 1}));
}

// Small-scale smoothness of pairs on the unit grid (FMM exact from a vertex): a translation
// by one node keeps every distance, so only noise in the targets shows.
TEST(EvalCorrespondence, LocalPairDistortionSeesNoiseNotATranslation) {
  const int nx = 20;
  const double h = 1.0 / nx;
  const TriMesh mesh(grid_vertices(nx, nx, 1.0, 1.0), grid_faces(nx, nx));
  GeodesicSolver solver(mesh);
  const double diameter = std::sqrt(2.0);
  GroundTruthPairs shifted, noisy;
  for (int j = 0; j < nx; ++j)
    for (int i = 0; i < nx; ++i) {
      const int v = j * (nx + 1) + i;
      shifted.src.push_back(v);
      shifted.dst.push_back(v + 1);
      noisy.src.push_back(v);
      noisy.dst.push_back(v + ((i * 7 + j * 3) % 2));  // every other target one node off
    }
  // Radius 0.15 of the diameter: about 4 nodes.
  const LocalPairDistortion a = local_pair_distortion(solver, shifted, diameter, 0.15);
  const LocalPairDistortion b = local_pair_distortion(solver, noisy, diameter, 0.15);
  std::printf("translation %.5f, noise %.5f (h / diameter %.5f), %d pairs\n", a.mean, b.mean, h / diameter, a.pairs);
  EXPECT_GT(a.pairs, 1000);
  EXPECT_EQ(a.pairs, b.pairs);
  EXPECT_LT(a.mean, 1e-6);
  EXPECT_GT(b.mean, 0.2 * h / diameter);
  EXPECT_LT(b.mean, 1.5 * h / diameter);
  // Capped sources: still the translation's zero, from fewer pairs.
  const LocalPairDistortion few = local_pair_distortion(solver, shifted, diameter, 0.15, 50);
  EXPECT_LT(few.pairs, a.pairs);
  EXPECT_LT(few.mean, 1e-6);
  EXPECT_THROW(local_pair_distortion(solver, GroundTruthPairs{}, diameter), InvalidInput);
  EXPECT_THROW(local_pair_distortion(solver, shifted, 0.0), InvalidInput);
  GroundTruthPairs bad = shifted;
  bad.dst[3] = mesh.num_vertices();
  EXPECT_THROW(local_pair_distortion(solver, bad, diameter), InvalidInput);
  // A map on the pairs' sources: the translation as a vertex map scores what its pairs do.
  std::vector<int> shift_map(mesh.num_vertices());
  for (int v = 0; v < mesh.num_vertices(); ++v) shift_map[v] = v;
  for (size_t k = 0; k < shifted.src.size(); ++k) shift_map[shifted.src[k]] = shifted.dst[k];
  const LocalPairDistortion as_map = local_pair_distortion(solver, noisy, shift_map, diameter, 0.15);
  EXPECT_EQ(as_map.pairs, a.pairs);
  EXPECT_EQ(as_map.mean, a.mean);
  EXPECT_THROW(local_pair_distortion(solver, noisy, std::vector<int>{0, 1}, diameter), InvalidInput);
  // One meter for the pairs and several maps gives the same figures as the separate calls.
  const LocalPairDistortionMeter meter(solver, noisy, diameter, 0.15);
  EXPECT_EQ(meter.ground_truth().mean, b.mean);
  EXPECT_EQ(meter.ground_truth().pairs, b.pairs);
  EXPECT_EQ(meter.of_map(shift_map).mean, a.mean);
  EXPECT_THROW(meter.of_map(std::vector<int>{0, 1}), InvalidInput);
  shift_map[5] = -1;
  EXPECT_THROW(local_pair_distortion(solver, noisy, shift_map, diameter), InvalidInput);
  EXPECT_THROW(meter.of_map(shift_map), InvalidInput);
}

TEST(EvalCorrespondence, StopRadiusFastPathEqualsFullMarching) {
  // Half the pairs near (a neighbour: inside the radius), half anywhere (mostly beyond it).
  const TriMesh mesh = sphere(3);
  GeodesicSolver solver(mesh);
  const int n = mesh.num_vertices();
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> any(0, n - 1);
  std::vector<int> map(n);
  for (int v = 0; v < n; ++v)
    map[v] = v % 2 ? any(rng) : mesh.vertex_neighbors()[mesh.vv_offsets()[v]];
  GroundTruthPairs truth;
  for (int k = 0; k < 400; ++k) {
    const int v = any(rng);
    truth.src.push_back(v);
    truth.dst.push_back(k % 3 ? v : any(rng));
  }
  const double diameter = M_PI;
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const CorrespondenceError one = evaluate_map(solver, map, truth, diameter);
  omp_set_num_threads(std::max(2, threads));
  const CorrespondenceError many = evaluate_map(solver, map, truth, diameter);
  omp_set_num_threads(threads);
  int far = 0;
  for (size_t k = 0; k < truth.src.size(); ++k) {
    const Eigen::VectorXd d = solver.distances_from({truth.dst[k]});
    EXPECT_EQ(one.errors[k], d[map[truth.src[k]]]) << "pair " << k;
    if (d[map[truth.src[k]]] > 0.1 * diameter) ++far;
  }
  EXPECT_GT(far, 50);  // both paths are exercised
  EXPECT_LT(far, 390);
  EXPECT_EQ(one.errors, many.errors);
  EXPECT_EQ(one.d_c, many.d_c);
  EXPECT_EQ(one.within, many.within);
}

TEST(EvalCorrespondence, GroundTruthFloorFromSourcesWithSeveralTargets) {
  // Unit square grid (FMM exact along grid lines): source 0 listed with targets 5 and 7 (two
  // nodes apart along x), source 1 twice with the same target, source 2 with 4 nodes three
  // times (sum of pairwise distances 1 + 2 + 1 = 4 nodes, over m - 1 = 2).
  const int nx = 10;
  const double h = 1.0 / nx;
  const TriMesh mesh(grid_vertices(nx, nx, 1.0, 1.0), grid_faces(nx, nx));
  GeodesicSolver solver(mesh);
  GroundTruthPairs t;
  t.src = {0, 0, 1, 1, 2, 2, 2, 3};
  t.dst = {5, 7, 1, 1, 4, 5, 6, 3};
  const GroundTruthFloor f = ground_truth_floor(solver, t, 1.0);
  EXPECT_EQ(f.pairs, 8);
  EXPECT_EQ(f.sources, 4);
  EXPECT_EQ(f.repeated_sources, 2);
  EXPECT_FALSE(f.exact);
  EXPECT_NEAR(f.d_c_floor, (2 * h + 4 * h / 2) / 8, 1e-9);
  // The floor is attained: 0 -> 5, 2 -> 5 (the median target), the rest exact.
  std::vector<int> map = identity_map(mesh.num_vertices());
  map[0] = 5;
  map[2] = 5;
  EXPECT_NEAR(evaluate_map(solver, map, t, 1.0).d_c, f.d_c_floor, 1e-9);
  map[2] = 4;  // any other choice scores more
  EXPECT_GT(evaluate_map(solver, map, t, 1.0).d_c, f.d_c_floor + h / 16);
  t.dst[0] = 900;
  EXPECT_THROW(ground_truth_floor(solver, t, 1.0), InvalidInput);
}

TEST(EvalCorrespondence, RejectsBadInput) {
  const TriMesh mesh = sphere(1);
  GeodesicSolver solver(mesh);
  const int n = mesh.num_vertices();
  std::vector<int> map = identity_map(n);
  EXPECT_THROW(evaluate_map(solver, std::vector<int>(n - 1, 0), identity_truth(n), 1.0),
               InvalidInput);
  map[3] = n;
  EXPECT_THROW(evaluate_map(solver, map, identity_truth(n), 1.0), InvalidInput);
  EXPECT_THROW(evaluate_map(solver, identity_map(n), GroundTruthPairs{}, 1.0), InvalidInput);
  EXPECT_THROW(evaluate_map(solver, identity_map(n), identity_truth(n), 0.0), InvalidInput);

  TempDir dir;
  const std::string a = write_raw(dir.file("a.vts"), "1\n2\n3\n");
  const std::string b = write_raw(dir.file("b.vts"), "3\n2\n");
  const std::string c = write_raw(dir.file("c.vts"), "3\n2\n43\n");
  const std::string z = write_raw(dir.file("z.vts"), "1\n0\n2\n");
  expect_error<InvalidInput>([&] { read_ground_truth_pairs(a, b, n); },
                             {"b.vts", "a.vts", "2", "3"});
  expect_error<InvalidInput>([&] { read_ground_truth_pairs(a, c, n); }, {"c.vts", "43", "line 3"});
  expect_error<InvalidInput>([&] { read_ground_truth_pairs(z, a, n); }, {"z.vts", "0", "line 2"});
  const GroundTruthPairs t = read_ground_truth_pairs(a, c, 50);
  EXPECT_EQ(t.src, (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(t.dst, (std::vector<int>{2, 1, 42}));
  EXPECT_EQ(read_ground_truth_pairs(z, a, n, 0).src, (std::vector<int>{1, 0, 2}));
}

TEST(EvalTosca, GroundTruthReflectionScoresItsOwnNoise) {
  const std::string off = tosca("michael0");
  ISOSYM_REQUIRE_SHARED(off);
  const std::string corres = shared_data("tosca_r_bcicp/Dataset/TOSCA_Isometric/vtx_5k/corres/");
  const auto t0 = std::chrono::steady_clock::now();
  const TriMesh mesh = read_mesh(off);
  GeodesicSolver solver(mesh);
  const int n = mesh.num_vertices();
  const GroundTruthPairs truth =
      read_ground_truth_pairs(corres + "michael0.vts", corres + "michael0.sym.vts", n);
  EXPECT_EQ(truth.src.size(), 5000u);
  // The map defined on the sources: src[k] -> dst[k], the first k where several share a src
  // (other vertices are never read).
  std::vector<int> map = identity_map(n);
  std::vector<char> set(n, 0);
  for (size_t k = 0; k < truth.src.size(); ++k)
    if (!set[truth.src[k]]) {
      set[truth.src[k]] = 1;
      map[truth.src[k]] = truth.dst[k];
    }
  const double diameter = approximate_geodesic_diameter(solver);
  const CorrespondenceError gt = evaluate_map(solver, map, truth, diameter);
  // The identity is far off almost everywhere (a full march per pair): every 5th pair will do.
  GroundTruthPairs some;
  for (size_t k = 0; k < truth.src.size(); k += 5) {
    some.src.push_back(truth.src[k]);
    some.dst.push_back(truth.dst[k]);
  }
  const CorrespondenceError id = evaluate_map(solver, identity_map(n), some, diameter);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf(
      "michael0: diameter %.4f, GT d_C %.5f (within 0.05: %.3f), identity d_C %.4f "
      "(within 0.05: %.3f), %.2f s\n",
      diameter, gt.d_c, gt.within[2], id.d_c, id.within[2], seconds);
  EXPECT_LT(gt.d_c, 0.004);
  // The ground truth lists some sources twice with different targets: no map can score 0, and
  // the map above (first target of each source) attains the floor when no source has three.
  const GroundTruthFloor floor = ground_truth_floor(solver, truth, diameter);
  std::printf("michael0: %d of %d sources have two or more targets, d_C floor %.5f (%s)\n",
              floor.repeated_sources, floor.sources, floor.d_c_floor, floor.exact ? "exact" : "bound");
  EXPECT_GT(floor.repeated_sources, 100);
  EXPECT_GT(floor.d_c_floor, 0.0);
  EXPECT_LE(floor.d_c_floor, gt.d_c * 1.02);  // fast marching is not exactly symmetric
  if (floor.exact) {
    EXPECT_NEAR(floor.d_c_floor, gt.d_c, 0.02 * gt.d_c);
  }
  EXPECT_GT(id.d_c, 0.05);  // the identity maps left to left
  EXPECT_GT(gt.within[2], 0.95);
}

// The FAUST reflection ground truth is far from the nearest isometric self-map, TOSCA's is not
// (why no isometry-seeking method reaches d_C <= 0.009 on FAUST).
TEST(EvalTosca, GroundTruthIsometryGapIsSmallOnToscaLargeOnFaust) {
  const std::string michael = tosca("michael0");
  const std::string faust = shared_data("faust_r_bcicp/Dataset/FAUST/vtx_5k/tr_reg_000.off");
  ISOSYM_REQUIRE_SHARED(michael);
  ISOSYM_REQUIRE_SHARED(faust);
  double moved[2] = {0, 0};
  int k = 0;
  for (const std::string& off : {michael, faust}) {
    const MeshWithTruth shape = read_mesh_with_truth(off);
    const GeodesicSolver solver(shape.mesh);
    const GroundTruthIsometry g = ground_truth_isometry(solver, shape.truth, approximate_geodesic_diameter(solver));
    std::printf("%s: ground-truth distortion %.4f, after GMDS %.4f, images moved %.4f of the diameter\n",
                shape.name.c_str(), g.distortion, g.refined_distortion, g.moved);
    EXPECT_LT(g.refined_distortion, g.distortion);
    moved[k++] = g.moved;
  }
  EXPECT_LT(moved[0], 0.004);  // michael0
  EXPECT_GT(moved[1], 0.008);  // tr_reg_000
  EXPECT_GT(moved[1], 3 * moved[0]);
}

// The ground truth as a dense map: listed sources keep their first target, the rest inherit
// the target of the nearest listed source along edges.
TEST(EvalCorrespondence, GroundTruthVertexMapFillsUnlistedVertices) {
  const int nx = 10;
  const TriMesh mesh(grid_vertices(nx, nx, 1.0, 1.0), grid_faces(nx, nx));
  const int n = mesh.num_vertices();
  // The mirror x -> 1 - x, listed on the columns i <= 3 only; column 0 twice (second target off).
  GroundTruthPairs truth;
  const auto mirror = [&](int v) { return (v / (nx + 1)) * (nx + 1) + nx - v % (nx + 1); };
  for (int v = 0; v < n; ++v)
    if (v % (nx + 1) <= 3) {
      truth.src.push_back(v);
      truth.dst.push_back(mirror(v));
    }
  for (int j = 0; j <= nx; ++j) {
    truth.src.push_back(j * (nx + 1));
    truth.dst.push_back(0);
  }
  const std::vector<int> map = ground_truth_vertex_map(mesh, truth);
  ASSERT_EQ(static_cast<int>(map.size()), n);
  for (int v = 0; v < n; ++v) {
    const int i = v % (nx + 1), j = v / (nx + 1);
    if (i <= 3) {
      EXPECT_EQ(map[v], mirror(v)) << v;  // the first target, not the second
    } else {
      // Nearest listed source along edges: column 3 of the same row, whose target is the
      // mirror of (3, j).
      EXPECT_EQ(map[v], mirror(j * (nx + 1) + 3)) << v;
    }
  }
  EXPECT_THROW(ground_truth_vertex_map(mesh, GroundTruthPairs{}), InvalidInput);
  GroundTruthPairs bad{{0}, {n}};
  EXPECT_THROW(ground_truth_vertex_map(mesh, bad), InvalidInput);
}

// Started from the ground truth itself, the spectral polish stays on michael0's (an isometric
// pose) but leaves FAUST's, whose ground truth is no isometry: there the pipeline's own d_C
// (0.013) is about what the polish makes of the right answer.
TEST(EvalTosca, PolishKeepsTheGroundTruthOnToscaLeavesItOnFaust) {
  const std::string michael = tosca("michael0");
  const std::string faust_shape = faust("tr_reg_000");
  ISOSYM_REQUIRE_SHARED(michael);
  ISOSYM_REQUIRE_SHARED(faust_shape);
  double polished[2] = {0, 0}, start[2] = {0, 0};
  int k = 0;
  for (const std::string& off : {michael, faust_shape}) {
    const MeshWithTruth shape = read_mesh_with_truth(off);
    const GeodesicSolver solver(shape.mesh);
    const double diameter = approximate_geodesic_diameter(solver);
    const GroundTruthPolish p = polish_ground_truth(solver, shape.truth, diameter);
    const GroundTruthFloor floor = ground_truth_floor(solver, shape.truth, diameter);
    std::printf("%s: ground truth d_C %.4f (floor %.4f), distortion %.4f; polished d_C %.4f, distortion %.4f, "
                "%d torn edges\n",
                shape.name.c_str(), p.start_error.d_c, floor.d_c_floor, p.start_distortion, p.polished_error.d_c,
                p.polished_distortion, p.polished_seam_edges);
    // The dense map is the pairs (first target of each source): at the floor when no source
    // has three or more targets, just above it otherwise (FAUST).
    EXPECT_GE(p.start_error.d_c, floor.d_c_floor * 0.98);
    EXPECT_LE(p.start_error.d_c, floor.d_c_floor + 5e-4);
    EXPECT_GT(p.start_distortion, 0.0);
    EXPECT_NE(p.polished, p.start);                 // the polish ran and moved something
    EXPECT_LT(p.polished_distortion, p.start_distortion);  // towards an isometry
    polished[k] = p.polished_error.d_c;
    start[k++] = p.start_error.d_c;
  }
  EXPECT_LT(polished[0], 0.004);  // michael0
  EXPECT_GT(polished[1], 0.009);  // tr_reg_000
  EXPECT_GT(polished[1] - start[1], 3 * (polished[0] - start[0]));
}

// FAUST's ground truth is noisy at a small scale: sources 0.02 of the diameter apart have
// targets whose distance is off by three times as much as on TOSCA michael0.
TEST(EvalTosca, GroundTruthIsLocallyRougherOnFaust) {
  const std::string michael = tosca("michael0");
  const std::string faust = shared_data("faust_r_bcicp/Dataset/FAUST/vtx_5k/tr_reg_000.off");
  ISOSYM_REQUIRE_SHARED(michael);
  ISOSYM_REQUIRE_SHARED(faust);
  double rough[2] = {0, 0};
  int k = 0;
  for (const std::string& off : {michael, faust}) {
    const MeshWithTruth shape = read_mesh_with_truth(off);
    const GeodesicSolver solver(shape.mesh);
    const LocalPairDistortion r = local_pair_distortion(solver, shape.truth, approximate_geodesic_diameter(solver));
    std::printf("%s: ground truth's local distortion %.4f of the diameter over %d pairs\n", shape.name.c_str(),
                r.mean, r.pairs);
    EXPECT_GT(r.pairs, 1000);
    rough[k++] = r.mean;
  }
  EXPECT_LT(rough[0], 0.003);  // michael0
  EXPECT_GT(rough[1], 2 * rough[0]);
}

TEST(EvalLandmarks, OctopusOrbitsAndMaps) {
  const std::string off = octopus("Meshes/121.off");
  ISOSYM_REQUIRE_SHARED(off);
  const TriMesh mesh = read_mesh(off);
  GeodesicSolver solver(mesh);
  const int n = mesh.num_vertices();
  const LandmarkOrbits lo =
      read_landmark_orbits(octopus("Corrs/121.vts"), octopus("Corrs/7.sym.info"), n);
  ASSERT_EQ(lo.landmarks.size(), 18u);
  EXPECT_EQ(lo.landmarks[0], 5875);
  EXPECT_EQ(lo.landmarks[17], 3042);
  ASSERT_EQ(lo.orbits.size(), 4u);
  EXPECT_EQ(lo.orbits[0], (std::vector<int>{1, 3, 5, 7, 9, 11, 13, 15}));
  EXPECT_EQ(lo.orbits[1], (std::vector<int>{2, 4, 6, 8, 10, 12, 14, 16}));
  EXPECT_EQ(lo.orbits[2], std::vector<int>{0});
  EXPECT_EQ(lo.orbits[3], std::vector<int>{17});
  EXPECT_EQ(lo.orbit[0], 2);
  EXPECT_EQ(lo.orbit[5], 0);

  const LandmarkCheck id = check_landmark_orbits(solver, identity_map(n), lo);
  EXPECT_TRUE(id.is_identity);
  EXPECT_TRUE(id.maps_orbits);
  EXPECT_EQ(id.in_orbit, 18);

  // The rotation by one leg (c7.info: legs numbered counter-clockwise): 2k-1 -> 2k+1 and
  // 2k -> 2k+2 (legs mod 8), the body landmarks fixed; other vertices stay put.
  std::vector<int> rot(18);
  rot[0] = 0;
  rot[17] = 17;
  for (int leg = 0; leg < 8; ++leg) {
    rot[2 * leg + 1] = 2 * ((leg + 1) % 8) + 1;
    rot[2 * leg + 2] = 2 * ((leg + 1) % 8) + 2;
  }
  std::vector<int> map = identity_map(n);
  for (int l = 0; l < 18; ++l) map[lo.landmarks[l]] = lo.landmarks[rot[l]];
  const LandmarkCheck r = check_landmark_orbits(solver, map, lo);
  EXPECT_EQ(r.image_landmark, rot);
  EXPECT_TRUE(r.maps_orbits);
  EXPECT_FALSE(r.is_identity);

  // Swapping a junction with a tip leaves their orbits.
  std::swap(map[lo.landmarks[1]], map[lo.landmarks[2]]);
  const LandmarkCheck bad = check_landmark_orbits(solver, map, lo);
  EXPECT_EQ(bad.in_orbit, 16);
  EXPECT_FALSE(bad.maps_orbits);
}

// The SHREC'07 groups as landmark permutations: D8 for the octopus, D4 for the table, the pair
// swap for the human; each a group (closed under composition) that keeps every orbit.
TEST(EvalLandmarks, Shrec07GroupsAsLandmarkPermutations) {
  const auto make_orbits = [](const std::vector<std::vector<int>>& sets, int L) {
    LandmarkOrbits o;
    o.landmarks.resize(L);
    o.orbit.assign(L, -1);
    for (int l = 0; l < L; ++l) o.landmarks[l] = l;
    for (const auto& set : sets) {
      for (int l : set) o.orbit[l] = static_cast<int>(o.orbits.size());
      o.orbits.push_back(set);
    }
    return o;
  };
  const LandmarkOrbits octo = make_orbits({{1, 3, 5, 7, 9, 11, 13, 15}, {2, 4, 6, 8, 10, 12, 14, 16}, {0}, {17}}, 18);
  const LandmarkOrbits table = make_orbits({{0, 1, 2, 3}, {4, 6, 8, 10}, {5, 7, 9, 11}, {14, 15, 16, 17}, {12}, {13}}, 18);
  const LandmarkOrbits human = make_orbits({{0, 1}, {2, 3}, {4}}, 5);
  struct Case {
    int cls;
    const LandmarkOrbits* orbits;
    size_t order;
  };
  for (const Case& c : {Case{7, &octo, 16}, Case{8, &table, 8}, Case{1, &human, 2}}) {
    const auto perms = shrec07_symmetry_permutations(c.cls, *c.orbits);
    ASSERT_EQ(perms.size(), c.order) << c.cls;
    std::vector<int> identity(c.orbits->landmarks.size());
    std::iota(identity.begin(), identity.end(), 0);
    EXPECT_EQ(perms[0], identity);
    std::set<std::vector<int>> all(perms.begin(), perms.end());
    EXPECT_EQ(all.size(), c.order) << c.cls;  // distinct
    for (const auto& p : perms) {
      for (size_t l = 0; l < p.size(); ++l) EXPECT_EQ(c.orbits->orbit[p[l]], c.orbits->orbit[l]) << c.cls;
      for (const auto& q : perms) {
        std::vector<int> pq(p.size());
        for (size_t l = 0; l < p.size(); ++l) pq[l] = p[q[l]];
        EXPECT_TRUE(all.count(pq)) << c.cls;  // closed
      }
    }
  }
  // The table's neighbours stay neighbours: corner 0's edge midpoints (14 to corner 1, 15 to
  // corner 3) go to the image corner's.
  for (const auto& p : shrec07_symmetry_permutations(8, table)) {
    const int corner_of_edge[18] = {-1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, 0, 0, 2, 1};
    const int other_corner[18] = {-1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, 1, 3, 3, 2};
    for (int e = 14; e < 18; ++e) {
      const std::set<int> image{p[corner_of_edge[e]], p[other_corner[e]]};
      EXPECT_EQ(image, (std::set<int>{corner_of_edge[p[e]], other_corner[p[e]]})) << e;
    }
    EXPECT_EQ(p[4], 4 + 2 * p[0]);                // leg 0 follows corner 0
    EXPECT_EQ(p[5], 5 + 2 * p[0]);
  }
  EXPECT_THROW(shrec07_symmetry_permutations(7, make_orbits({{0, 1, 2}}, 3)), InvalidInput);
  EXPECT_TRUE(shrec07_symmetry_permutations(3, make_orbits({{0, 1, 2}}, 3)).empty());  // no known group
}

// Which elements each octopus carries as near-isometries: its legs differ in length (124:
// 0.47-0.95, four short and four long; 125: three long legs and five stumps), and only the
// elements pairing legs of about the same length keep the landmarks' distances.
TEST(EvalLandmarks, OctopiSupportTheElementsThatPairLegsOfOneLength) {
  ISOSYM_REQUIRE_SHARED(octopus("Meshes/124.off"));
  const std::map<int, int> expected = {{121, 4}, {124, 4}, {125, 2}, {128, 2}};
  for (const auto& [id, count] : expected) {
    const TriMesh mesh = read_mesh(octopus("Meshes/" + std::to_string(id) + ".off"));
    GeodesicSolver solver(mesh);
    const LandmarkOrbits lo = read_landmark_orbits(octopus("Corrs/" + std::to_string(id) + ".vts"),
                                                   octopus("Corrs/7.sym.info"), mesh.num_vertices());
    const auto fits = fit_landmark_permutations(solver, lo, shrec07_symmetry_permutations(7, lo),
                                                approximate_geodesic_diameter(solver));
    ASSERT_EQ(fits.size(), 16u);
    int supported = 0;
    double worst_supported = 0, best_other = 1;
    for (const auto& f : fits) {
      supported += f.supported;
      if (f.supported) worst_supported = std::max(worst_supported, f.distortion);
      else best_other = std::min(best_other, f.distortion);
    }
    std::printf("octopus %d: %d of 16 supported (up to %.4f), the rest from %.4f\n", id, supported, worst_supported,
                best_other);
    EXPECT_EQ(fits[0].distortion, 0.0);
    EXPECT_EQ(supported, count) << id;
    EXPECT_GT(best_other, 1.5 * worst_supported) << id;  // two sets, not a continuum
  }
}

// A square's corners as landmarks, its symmetries as corner permutations: the mirror x -> 1 - x
// realises exactly the permutation it makes of the corners; a map that collapses the square
// onto its centre is as far from every element and realises none.
TEST(EvalLandmarks, MatchLandmarkElementNamesTheElementAMapRealises) {
  const int N = 20;
  const TriMesh mesh(grid_vertices(N, N, 1.0, 1.0), grid_faces(N, N));
  const GeodesicSolver solver(mesh);
  const auto at = [&](int i, int j) { return j * (N + 1) + i; };
  LandmarkOrbits lo;
  lo.landmarks = {at(0, 0), at(N, 0), at(N, N), at(0, N)};  // counter-clockwise
  lo.orbit = {0, 0, 0, 0};
  lo.orbits = {{0, 1, 2, 3}};
  // The identity, the rotations and the mirrors of a square, on corners 0..3 counter-clockwise.
  std::vector<std::vector<int>> perms;
  for (int reflect = 0; reflect < 2; ++reflect)
    for (int r = 0; r < 4; ++r) {
      std::vector<int> p(4);
      for (int k = 0; k < 4; ++k) p[k] = reflect ? ((r - k) % 4 + 4) % 4 : (k + r) % 4;
      perms.push_back(p);
    }
  const double diameter = approximate_geodesic_diameter(solver);
  std::vector<int> mirror(mesh.num_vertices());
  for (int j = 0; j <= N; ++j)
    for (int i = 0; i <= N; ++i) mirror[at(i, j)] = at(N - i, j);
  // The mirror sends corner 0 to 1, 1 to 0, 2 to 3 and 3 to 2: r - k = 1 (mod 4).
  const int mirror_element =
      static_cast<int>(std::find(perms.begin(), perms.end(), std::vector<int>{1, 0, 3, 2}) - perms.begin());
  ASSERT_EQ(mirror_element, 5);
  const LandmarkElementMatch m = match_landmark_element(solver, mirror, lo, perms, diameter);
  EXPECT_EQ(m.element, mirror_element);
  EXPECT_EQ(m.nearest, mirror_element);
  EXPECT_NEAR(m.error, 0.0, 1e-12);
  EXPECT_GT(m.runner_up, 0.3);
  ASSERT_EQ(m.errors.size(), 8u);
  const LandmarkElementMatch id = match_landmark_element(solver, identity_map(mesh.num_vertices()), lo, perms, diameter);
  EXPECT_EQ(id.element, 0);

  const std::vector<int> collapsed(mesh.num_vertices(), at(N / 2, N / 2));
  const LandmarkElementMatch c = match_landmark_element(solver, collapsed, lo, perms, diameter);
  EXPECT_EQ(c.element, -1);  // every element at the same error: none is clearly realised
  EXPECT_NEAR(c.error, c.runner_up, 1e-12);
  // The mirror with one corner's image moved to the centre: still nearest the mirror, but a
  // tolerance below its error now rejects it.
  std::vector<int> off_corner = mirror;
  off_corner[lo.landmarks[0]] = at(N / 2, N / 2);
  const LandmarkElementMatch near = match_landmark_element(solver, off_corner, lo, perms, diameter);
  EXPECT_EQ(near.nearest, mirror_element);
  EXPECT_GT(near.error, 0.1);
  EXPECT_EQ(match_landmark_element(solver, off_corner, lo, perms, diameter, 0.5 * near.error, 1.0).element, -1);
  EXPECT_EQ(match_landmark_element(solver, off_corner, lo, perms, diameter, 2 * near.error, 1.0).element,
            mirror_element);

  // All maps at once: the identity, the mirror twice and the collapse realise elements 0 and 5
  // (each counted once); of those only the supported ones count as found.
  std::vector<LandmarkPermutationFit> fits = fit_landmark_permutations(solver, lo, perms, diameter);
  ASSERT_EQ(fits.size(), perms.size());
  fits[mirror_element].supported = false;
  const LandmarkMapsScore all =
      score_landmark_maps(solver, {identity_map(mesh.num_vertices()), mirror, mirror, collapsed}, lo, fits, diameter);
  ASSERT_EQ(all.checks.size(), 4u);
  ASSERT_EQ(all.matches.size(), 4u);
  EXPECT_EQ(all.matches[1].element, mirror_element);
  EXPECT_EQ(all.matches[3].element, -1);
  EXPECT_EQ(all.checks[1].maps_orbits, m.check.maps_orbits);
  EXPECT_EQ(all.elements_realised, (std::vector<int>{0, mirror_element}));
  EXPECT_EQ(all.supported_found, fits[0].supported ? 1 : 0);
  const LandmarkMapsScore no_fits = score_landmark_maps(solver, {mirror}, lo, {}, diameter);
  EXPECT_EQ(no_fits.checks.size(), 1u);
  EXPECT_TRUE(no_fits.matches.empty());
  EXPECT_EQ(no_fits.supported_found, 0);

  EXPECT_THROW(match_landmark_element(solver, std::vector<int>(3, 0), lo, perms, diameter), InvalidInput);
  EXPECT_THROW(match_landmark_element(solver, mirror, lo, {{0, 1, 2}}, diameter), InvalidInput);
  EXPECT_THROW(match_landmark_element(solver, mirror, lo, perms, 0.0), InvalidInput);
  std::vector<int> out_of_range = mirror;
  out_of_range[lo.landmarks[2]] = mesh.num_vertices();
  EXPECT_THROW(match_landmark_element(solver, out_of_range, lo, perms, diameter), InvalidInput);
}

// A SHREC'07 shape with its landmarks and its class's group as landmark permutations.
struct Shrec07Shape {
  Shrec07Shape(int id, int shape_class)
      : mesh(read_mesh(octopus("Meshes/" + std::to_string(id) + ".off"))),
        solver(mesh),
        landmarks(read_landmark_orbits(octopus("Corrs/" + std::to_string(id) + ".vts"),
                                       octopus("Corrs/" + std::to_string(shape_class) + ".sym.info"),
                                       mesh.num_vertices())),
        permutations(shrec07_symmetry_permutations(shape_class, landmarks)) {}
  TriMesh mesh;
  GeodesicSolver solver;
  LandmarkOrbits landmarks;
  std::vector<std::vector<int>> permutations;
};

// Octopus 125: three long legs and five stumps whose landmarks lie 0.010-0.035 of the diameter
// apart. isosym's leg-swapping reflection realises the one supported non-identity element,
// though its stump landmarks' images are too imprecise for the per-landmark test.
TEST(EvalLandmarks, Octopus125RealisesItsSupportedReflection) {
  ISOSYM_REQUIRE_SHARED(octopus("Meshes/125.off"));
  const Shrec07Shape shape(125, 7);
  const auto& [mesh, solver, lo, perms] = shape;
  const double diameter = approximate_geodesic_diameter(solver);
  const auto fits = fit_landmark_permutations(solver, lo, perms, diameter);
  const SymmetryResult r = detect_symmetries_with("isosym", mesh);
  std::set<int> supported_found;
  for (const Symmetry& s : r.symmetries) {
    const LandmarkElementMatch m = match_landmark_element(solver, s.map, lo, perms, r.diameter);
    const LandmarkCheck strict = check_landmark_orbits(solver, s.map, lo);
    EXPECT_EQ(m.check.image_landmark, strict.image_landmark);  // the same test on the same distances
    std::printf("%s: element %d (nearest %d at %.4f, runner-up %.4f); per-landmark %d of 18 in orbit\n",
                s.kind.c_str(), m.element, m.nearest, m.error, m.runner_up, strict.in_orbit);
    if (m.element >= 0 && fits[m.element].supported) supported_found.insert(m.element);
  }
  int supported = 0;
  for (const auto& f : fits) supported += f.supported;
  ASSERT_EQ(supported, 2);
  EXPECT_EQ(static_cast<int>(supported_found.size()), 2);
  // A second map, which realises no element and tears 7 edges of the 1343, is dropped by the
  // seam rule (limit 16 × 1343 / 5000 = 4): the group is the reflection's, not incomplete.
  EXPECT_EQ(r.group.name, "C2");
  EXPECT_TRUE(supported_found.count(0));
}

// Table 142 stands on eight legs, its landmarks on four of them (every other one, related by
// the half turn). Its group is C2xC2: the half turn realises the landmarks' own half turn, and
// the two mirrors carry the landmarked legs onto the others. The mirrors rank behind 17 and 27
// copies of the first reflection; without SymmetryOptions::copy_agreement the search stops
// after twelve of them and reports C2.
TEST(EvalLandmarks, Table142IsC2xC2OnEightLegs) {
  ISOSYM_REQUIRE_SHARED(octopus("Meshes/142.off"));
  const Shrec07Shape shape(142, 8);
  const auto& [mesh, solver, lo, perms] = shape;
  const SymmetryResult r = detect_symmetries_with("isosym", mesh);
  ASSERT_EQ(r.group.name, "C2xC2");
  ASSERT_EQ(r.symmetries.size(), 4u);
  const int tips[4] = {5, 7, 9, 11};
  int reflections = 0;
  for (size_t k = 1; k < r.symmetries.size(); ++k) {
    const Symmetry& s = r.symmetries[k];
    const LandmarkElementMatch m = match_landmark_element(solver, s.map, lo, perms, r.diameter);
    double nearest_tip = std::numeric_limits<double>::infinity();
    for (int t : tips) {
      const Eigen::VectorXd d = solver.distances_from({s.map[lo.landmarks[t]]});
      for (int u : tips) nearest_tip = std::min(nearest_tip, d[lo.landmarks[u]] / r.diameter);
    }
    std::printf("%s: distortion %.4f, element %d (error %.4f), a landmarked tip's image %.3f from the nearest landmarked tip\n",
                s.kind.c_str(), s.distortion_mean / r.diameter, m.element, m.error, nearest_tip);
    EXPECT_LT(s.distortion_mean / r.diameter, SymmetryOptions{}.accept_cap);
    if (s.kind == "rotation") {
      EXPECT_EQ(m.element, 2);  // the half turn: corner k to corner k + 2
    } else {
      ++reflections;
      EXPECT_EQ(m.element, -1);
      EXPECT_GT(nearest_tip, 0.1);  // onto a leg without landmarks
    }
  }
  EXPECT_EQ(reflections, 2);

  MethodOptions no_copy_rule;
  no_copy_rule.isosym.copy_agreement = 0;
  EXPECT_EQ(detect_symmetries_with("isosym", mesh, no_copy_rule).group.name, "C2");
}

TEST(EvalLandmarks, ReadsOrbitFilesAndRejectsBadLines) {
  TempDir dir;
  const std::string vts =
      write_raw(dir.file("x.vts"), "  5 0 0 0\n7 1.5 -2 3e-3\n9 0 0 0\n11 0 0 0\n\n");
  // Trailing spaces, a second blank line, landmark 3 listed nowhere (becomes fixed).
  const std::string info = write_raw(dir.file("x.sym.info"), "0 2 \n\n1\n\n");
  const LandmarkOrbits lo = read_landmark_orbits(vts, info, 20);
  EXPECT_EQ(lo.landmarks, (std::vector<int>{5, 7, 9, 11}));
  ASSERT_EQ(lo.orbits.size(), 3u);
  EXPECT_EQ(lo.orbits[0], (std::vector<int>{0, 2}));
  EXPECT_EQ(lo.orbits[1], std::vector<int>{1});
  EXPECT_EQ(lo.orbits[2], std::vector<int>{3});
  EXPECT_EQ(lo.orbit, (std::vector<int>{0, 1, 0, 2}));
  // After the blank line, every index is a fixed landmark of its own.
  const LandmarkOrbits fixed =
      read_landmark_orbits(vts, write_raw(dir.file("f.sym.info"), "0 2\n\n1 3\n"), 20);
  EXPECT_EQ(fixed.orbits.size(), 3u);

  expect_error<InvalidInput>([&] { read_landmark_orbits(vts, info, 10); },
                             {"x.vts", "11", "line 4"});
  const std::string bad_vts = write_raw(dir.file("b.vts"), "1 0 0 0\n2 x 0 0\n");
  expect_error<InvalidInput>([&] { read_landmark_orbits(bad_vts, info, 20); },
                             {"b.vts", "'x'", "line 2"});
  const std::string twice = write_raw(dir.file("t.sym.info"), "0 1\n\n1\n");
  expect_error<InvalidInput>([&] { read_landmark_orbits(vts, twice, 20); },
                             {"t.sym.info", "twice", "line 3"});
  const std::string range = write_raw(dir.file("r.sym.info"), "0 4\n");
  expect_error<InvalidInput>([&] { read_landmark_orbits(vts, range, 20); },
                             {"r.sym.info", "4", "line 1"});
  EXPECT_THROW(read_landmark_orbits(dir.file("missing.vts"), info, 20), IOError);
}

TEST(EvalCli, ScoresAMapAndRejectsBadFiles) {
  const std::string cli = ISOSYM_CLI_PATH;
  if (cli.empty()) GTEST_SKIP() << "CLI not built";
  TempDir dir;
  const int nx = 10;
  const TriMesh mesh(grid_vertices(nx, nx, 1.0, 1.0), grid_faces(nx, nx));
  const std::string off = dir.file("grid.off");
  write_mesh(off, mesh.V(), mesh.F(), {}, true);
  const int n = mesh.num_vertices();
  write_index_file(dir.file("id.txt"), identity_map(n));
  write_index_file(dir.file("src.vts"), identity_map(n), 1);
  write_index_file(dir.file("dst.vts"), identity_map(n), 1);
  auto run = [&](const std::string& args, std::string* out) {
    const std::string command = cli + " eval " + off + " " + args + " 2>" + dir.file("err.txt");
    FILE* p = popen(command.c_str(), "r");
    std::string text;
    char buf[4096];
    for (size_t got; (got = fread(buf, 1, sizeof buf, p)) > 0;) text.append(buf, got);
    const int status = pclose(p);
    if (out) *out = text;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  };
  std::string out;
  ASSERT_EQ(run("--map " + dir.file("id.txt") + " --gt-pairs " + dir.file("src.vts") + " " +
                    dir.file("dst.vts"),
                &out),
            0);
  const nlohmann::json j = nlohmann::json::parse(out);
  EXPECT_EQ(j["pairs"], n);
  EXPECT_EQ(j["d_c"], 0.0);
  EXPECT_EQ(j["within"]["0.05"], 1.0);
  EXPECT_EQ(j["local_distortion"], j["ground_truth_local_distortion"]);  // the map is the ground truth
  EXPECT_EQ(j["within"]["0.25"], 1.0);
  EXPECT_GT(j["diameter"].get<double>(), 1.3);

  write_raw(dir.file("short.txt"), "0\n1\n");
  EXPECT_EQ(run("--map " + dir.file("short.txt") + " --gt-pairs " + dir.file("src.vts") + " " +
                    dir.file("dst.vts"),
                nullptr),
            2);
  EXPECT_NE(iotest::read_raw(dir.file("err.txt")).find("short.txt"), std::string::npos);
  EXPECT_EQ(run("--map " + dir.file("id.txt") + " --gt-pairs " + dir.file("nope.vts") + " " +
                    dir.file("dst.vts"),
                nullptr),
            2);
  EXPECT_NE(iotest::read_raw(dir.file("err.txt")).find("nope.vts"), std::string::npos);
  // 0-based pair files read as 1-based: index 0 is out of range.
  write_index_file(dir.file("src0.vts"), identity_map(n), 0);
  EXPECT_EQ(run("--map " + dir.file("id.txt") + " --gt-pairs " + dir.file("src0.vts") + " " +
                    dir.file("dst.vts"),
                nullptr),
            2);
  EXPECT_EQ(run("--map " + dir.file("id.txt") + " --gt-pairs " + dir.file("src0.vts") + " " +
                    dir.file("src0.vts") + " --index-base 0",
                nullptr),
            0);

  // Landmark mode.
  write_raw(dir.file("l.vts"), "0 0 0 0\n10 1 0 0\n120 1 1 0\n");
  write_raw(dir.file("l.sym.info"), "0 1 2\n");
  ASSERT_EQ(run("--map " + dir.file("id.txt") + " --landmarks " + dir.file("l.vts") + " --orbits " +
                    dir.file("l.sym.info"),
                &out),
            0);
  EXPECT_EQ(run("--map " + dir.file("id.txt") + " --landmarks " + dir.file("l.vts") + " --orbits " +
                    dir.file("nope.sym.info"),
                nullptr),
            2);
  EXPECT_NE(iotest::read_raw(dir.file("err.txt")).find("nope.sym.info"), std::string::npos);
  EXPECT_EQ(run("--map " + dir.file("id.txt"), nullptr), 1);  // neither mode given
  const nlohmann::json k = nlohmann::json::parse(out);
  EXPECT_EQ(k["landmarks"], 3);
  EXPECT_EQ(k["is_identity"], true);
  EXPECT_EQ(k["maps_orbits"], true);
}

// `isosym eval-dataset` on one TOSCA shape and one SHREC'07 octopus: the rows, the
// ground-truth floor, the landmark counts and the summary, in the table and the JSON.
TEST(EvalDatasetCli, RowsFloorAndSummary) {
  if (std::string(ISOSYM_CLI_PATH).empty()) GTEST_SKIP() << "CLI not built";
  const std::string data = shared_data("");
  ISOSYM_REQUIRE_SHARED(tosca("michael0"));
  TempDir dir;
  const iotest::CliRun run = iotest::run_cli(
      "eval-dataset --data " + data + " --only michael0 -q --json " + dir.file("m.json"), dir);
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_TRUE(run.err.empty()) << "quiet run printed: " << run.err;
  EXPECT_NE(run.out.find("summary isosym"), std::string::npos) << run.out;
  const nlohmann::json j = nlohmann::json::parse(iotest::read_raw(dir.file("m.json")));
  ASSERT_EQ(j["rows"].size(), 1u);
  const auto& row = j["rows"][0];
  EXPECT_EQ(row["shape"], "michael0");
  const double d_c = row["isosym"]["d_c"].get<double>(), floor = row["d_c_floor"].get<double>();
  EXPECT_LE(d_c, 0.009);
  EXPECT_GT(floor, 0.0);
  EXPECT_LT(floor, d_c);
  EXPECT_EQ(j["summary"]["isosym"]["reflections_ok"], 1);
  // The ground truth's and the reflection's small-scale distortion, both smooth on michael0.
  EXPECT_GT(row["ground_truth_local_distortion"].get<double>(), 0.0);
  EXPECT_LT(row["ground_truth_local_distortion"].get<double>(), 0.003);
  EXPECT_GT(row["isosym"]["local_distortion"].get<double>(), 0.0);
  EXPECT_LT(row["isosym"]["local_distortion"].get<double>(), 0.003);

  const iotest::CliRun oct = iotest::run_cli("eval-dataset --data " + data +
                                                 " --only shrec121 --methods isosym-gmds -q --json " +
                                                 dir.file("o.json"),
                                             dir);
  ASSERT_EQ(oct.code, 0) << oct.err;
  const nlohmann::json o = nlohmann::json::parse(iotest::read_raw(dir.file("o.json")));
  ASSERT_EQ(o["rows"].size(), 1u);
  const auto& cell = o["rows"][0]["isosym-gmds"];
  EXPECT_GE(cell["orbit_preserving_maps"].get<int>(), 1);  // the identity at least
  EXPECT_LT(cell["landmark_permutations"].get<int>(), cell["orbit_preserving_maps"].get<int>());
  EXPECT_EQ(o["rows"][0]["supported_elements"].get<int>(), 4);  // C2xC2 of the 16 of D8
  EXPECT_EQ(o["rows"][0]["element_landmark_distortion"].size(), 16u);

  // --polish-ground-truth: the gt-pol column and its JSON.
  const iotest::CliRun pol = iotest::run_cli(
      "eval-dataset --data " + data + " --only michael0 --polish-ground-truth -q --json " + dir.file("p.json"), dir);
  ASSERT_EQ(pol.code, 0) << pol.err;
  EXPECT_NE(pol.out.find("gt-pol"), std::string::npos) << pol.out;
  const nlohmann::json pj = nlohmann::json::parse(iotest::read_raw(dir.file("p.json")));
  const auto& gp = pj["rows"][0]["ground_truth_polished"];
  EXPECT_GT(gp["d_c"].get<double>(), gp["start_d_c"].get<double>());
  EXPECT_LT(gp["d_c"].get<double>(), 0.004);
  EXPECT_LT(gp["distortion"].get<double>(), gp["start_distortion"].get<double>());
  EXPECT_FALSE(row.contains("ground_truth_polished"));  // only when asked

  const iotest::CliRun bad = iotest::run_cli("eval-dataset --data " + data + " --methods nope -q", dir);
  EXPECT_NE(bad.code, 0);
  EXPECT_NE(bad.err.find("unknown method 'nope'"), std::string::npos) << bad.err;
}

// The cone's row: its ground truth built from coordinates (D3) and every element found.
TEST(EvalDatasetCli, ConeRowCountsItsDihedralElements) {
  if (std::string(ISOSYM_CLI_PATH).empty()) GTEST_SKIP() << "CLI not built";
  const std::string data = shared_data("");
  ISOSYM_REQUIRE_SHARED(shared_data("iglict_cone3/data/demo/objs/cone3.obj"));
  TempDir dir;
  const iotest::CliRun run =
      iotest::run_cli("eval-dataset --data " + data + " --only cone3 -q --json " + dir.file("c.json"), dir);
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_NE(run.out.find("cone3          CONE"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("D3"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find(" 6/6/6 "), std::string::npos) << run.out;
  const nlohmann::json j = nlohmann::json::parse(iotest::read_raw(dir.file("c.json")));
  ASSERT_EQ(j["rows"].size(), 1u);
  const auto& row = j["rows"][0];
  EXPECT_EQ(row["ground_truth_group"], "D3");
  EXPECT_EQ(row["supported_elements"], 6);
  ASSERT_EQ(row["ground_truth_elements"].size(), 6u);
  EXPECT_EQ(row["ground_truth_elements"][3]["name"], "s0");
  EXPECT_FALSE(row["ground_truth_elements"][3]["bijective"].get<bool>());
  const auto& cell = row["isosym"];
  EXPECT_EQ(cell["group"], "D3");
  EXPECT_EQ(cell["supported_elements_found"], 6);
  ASSERT_EQ(cell["elements"].size(), 6u);
  std::set<int> maps;
  for (const auto& e : cell["elements"]) {
    EXPECT_TRUE(e["realised"].get<bool>()) << e.dump();
    EXPECT_LT(e["d_c"].get<double>(), 0.002) << e.dump();
    maps.insert(e["nearest_map"].get<int>());
  }
  EXPECT_EQ(maps.size(), 6u);  // each element by a map of its own
}

// `--loop-subdivide 1`: the same shape at 20k vertices, detected on a simplified copy; the
// ground-truth columns, which describe the original mesh, are left out.
TEST(EvalDatasetCli, LoopSubdividedShapesAreDetectedOnACopy) {
  if (std::string(ISOSYM_CLI_PATH).empty()) GTEST_SKIP() << "CLI not built";
  const std::string data = shared_data("");
  ISOSYM_REQUIRE_SHARED(tosca("michael0"));
  TempDir dir;
  const iotest::CliRun run = iotest::run_cli(
      "eval-dataset --data " + data + " --only michael0 --loop-subdivide 1 -q --json " + dir.file("m.json"), dir);
  ASSERT_EQ(run.code, 0) << run.err;
  const nlohmann::json j = nlohmann::json::parse(iotest::read_raw(dir.file("m.json")));
  ASSERT_EQ(j["rows"].size(), 1u);
  const auto& row = j["rows"][0];
  EXPECT_GT(row["vertices"].get<int>(), 19000);
  EXPECT_FALSE(row.contains("d_c_floor"));
  EXPECT_LE(row["isosym"]["d_c"].get<double>(), 0.004);  // measured 0.0029
  EXPECT_GE(row["isosym"]["within_0.05"].get<double>(), 0.95);
  const iotest::CliRun bad = iotest::run_cli("eval-dataset --data " + data + " --loop-subdivide 7 -q", dir);
  EXPECT_NE(bad.code, 0);
}

namespace {

// A closed prism over a regular n-gon about the y axis through `centre`, `rows` rings from
// y = -1 to 1, the top ring turned by `twist` radians more than the bottom one (linearly
// between); caps are fans round their centres. Untwisted its surface has D_n; twisted, C_n.
TriMesh prism(int n, int rows, double twist, const Eigen::Vector3d& centre = Eigen::Vector3d::Zero()) {
  std::vector<Eigen::Vector3d> pts;
  for (int r = 0; r < rows; ++r) {
    const double y = -1 + 2.0 * r / (rows - 1), turn = twist * r / (rows - 1);
    for (int k = 0; k < n; ++k) {
      const double a = 2 * M_PI * k / n + turn;
      pts.emplace_back(std::cos(a), y, std::sin(a));
    }
  }
  const int bottom = static_cast<int>(pts.size()), top = bottom + 1;
  pts.emplace_back(0, -1, 0);
  pts.emplace_back(0, 1, 0);
  std::vector<std::array<int, 3>> tris;
  for (int r = 0; r + 1 < rows; ++r)
    for (int k = 0; k < n; ++k) {
      const int a = r * n + k, b = r * n + (k + 1) % n, c = a + n, d = b + n;
      tris.push_back({a, c, b});  // outward normals
      tris.push_back({b, c, d});
    }
  for (int k = 0; k < n; ++k) {
    tris.push_back({bottom, k, (k + 1) % n});
    tris.push_back({top, (rows - 1) * n + (k + 1) % n, (rows - 1) * n + k});
  }
  MatrixV V(static_cast<Eigen::Index>(pts.size()), 3);
  for (size_t i = 0; i < pts.size(); ++i) V.row(static_cast<Eigen::Index>(i)) = (pts[i] + centre).transpose();
  MatrixF F(static_cast<Eigen::Index>(tris.size()), 3);
  for (size_t f = 0; f < tris.size(); ++f)
    for (int j = 0; j < 3; ++j) F(static_cast<Eigen::Index>(f), j) = tris[f][j];
  return TriMesh(V, F);
}

}  // namespace

// Ground truth from coordinates: a square prism's surface keeps its four turns and four mirror
// planes (D4); twisted, only the turns (C4). An axis off the origin is followed.
TEST(EvalRigidTruth, PrismHasTurnsAndMirrorsTwistedPrismOnlyTurns) {
  const Eigen::Vector3d c(1, 2, 3);
  const TriMesh straight = prism(4, 4, 0, c);
  const AxialSymmetryTruth d4 = axial_symmetry_truth(straight, c, Eigen::Vector3d::UnitY(), 4);
  EXPECT_EQ(d4.group, "D4");
  EXPECT_EQ(d4.turns, 4);
  EXPECT_EQ(d4.mirrors, 4);
  ASSERT_EQ(d4.elements.size(), 8u);
  EXPECT_EQ(d4.names[1], "r1");
  EXPECT_EQ(d4.names[4], "s0");
  for (const RigidMotionMap& m : d4.elements) {
    EXPECT_TRUE(m.bijective);
    EXPECT_LT(m.max_vertex_offset, 1e-9);
    EXPECT_LT(m.max_surface_offset, 1e-9);
  }
  EXPECT_EQ(d4.elements[0].map, identity_map(straight.num_vertices()));
  // A quarter turn moves every ring vertex one step round and keeps the cap centres.
  EXPECT_EQ(d4.elements[1].map[0] % 2, 1);
  EXPECT_EQ(d4.elements[1].map[straight.num_vertices() - 1], straight.num_vertices() - 1);

  // Turned by half a scan step, each plane lies midway between two scan angles: still found,
  // once each.
  const Eigen::Matrix3d half_step = Eigen::AngleAxisd(0.25 * M_PI / 180, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const TriMesh at_origin = prism(4, 4, 0);
  const MatrixV turned = at_origin.V() * half_step.transpose();
  const AxialSymmetryTruth tied = axial_symmetry_truth(TriMesh(turned, at_origin.F()), Eigen::Vector3d::Zero(),
                                                       Eigen::Vector3d::UnitY(), 4);
  EXPECT_EQ(tied.mirrors, 4);
  EXPECT_EQ(tied.group, "D4");

  const TriMesh twisted = prism(4, 4, 0.35, c);
  const AxialSymmetryTruth c4 = axial_symmetry_truth(twisted, c, Eigen::Vector3d(0, -2, 0), 4);
  EXPECT_EQ(c4.group, "C4");
  EXPECT_EQ(c4.mirrors, 0);
  ASSERT_EQ(c4.elements.size(), 4u);
  for (const RigidMotionMap& m : c4.elements) EXPECT_TRUE(m.bijective);
  // The best vertex map of a mirror the twisted surface does not keep lies off it.
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  R(2, 2) = -1;
  const RigidMotionMap off = rigid_motion_vertex_map(twisted, R, Eigen::Vector3d(0, 0, 2 * c.z()));
  EXPECT_GT(off.max_surface_offset, 0.05);

  expect_error<InvalidInput>([&] { axial_symmetry_truth(straight, c, Eigen::Vector3d::UnitY(), 0); },
                             {"n must be at least 1"});
  expect_error<InvalidInput>([&] { axial_symmetry_truth(straight, c, Eigen::Vector3d::Zero(), 4); },
                             {"axis direction is zero"});
}

// Maps scored element by element: each element's nearest map and its d_C over every vertex.
TEST(EvalRigidTruth, MapsScoredAgainstElements) {
  const TriMesh mesh = prism(6, 5, 0);
  const GeodesicSolver solver(mesh);
  const AxialSymmetryTruth d6 = axial_symmetry_truth(mesh, Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitY(), 6);
  ASSERT_EQ(d6.group, "D6");
  std::vector<std::vector<int>> elements;
  for (const auto& e : d6.elements) elements.push_back(e.map);
  // The identity and the third turn, given in the other order.
  const std::vector<std::vector<int>> maps = {elements[3], elements[0]};
  const double diameter = approximate_geodesic_diameter(solver);
  const ElementsScore s = score_maps_against_elements(solver, maps, elements, diameter);
  ASSERT_EQ(s.elements.size(), 12u);
  EXPECT_EQ(s.found, 2);
  EXPECT_EQ(s.elements[0].nearest_map, 1);
  EXPECT_TRUE(s.elements[0].realised);
  EXPECT_EQ(s.elements[3].nearest_map, 0);
  EXPECT_DOUBLE_EQ(s.elements[3].error.d_c, 0.0);
  for (int k : {1, 2, 4, 5, 6, 9}) {
    EXPECT_FALSE(s.elements[k].realised) << d6.names[k];
    EXPECT_GT(s.elements[k].error.d_c, 0.05) << d6.names[k];
  }
  std::vector<int> short_map(5, 0);
  expect_error<InvalidInput>([&] { score_maps_against_elements(solver, {short_map}, elements, diameter); },
                             {"map 0 has 5 entries"});
}

// cone3 (data README §4): its vertex set keeps the turns about y; its surface also keeps three
// mirror planes through the axis, which its chiral triangulation hides from the vertices.
TEST(EvalRigidTruthRealData, ConeSurfaceIsDihedral) {
  const std::string path = shared_data("iglict_cone3/data/demo/objs/cone3.obj");
  ISOSYM_REQUIRE_SHARED(path);
  const TriMesh mesh = read_mesh(path);
  const AxialSymmetryTruth t = axial_symmetry_truth(mesh, Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitY(), 3);
  EXPECT_EQ(t.group, "D3");
  ASSERT_EQ(t.elements.size(), 6u);
  const double edge = mesh.edge_lengths().mean();
  for (int k = 0; k < 3; ++k) {
    EXPECT_TRUE(t.elements[k].bijective);
    EXPECT_LT(t.elements[k].max_vertex_offset, 1e-5);
  }
  for (int k = 3; k < 6; ++k) {
    EXPECT_FALSE(t.elements[k].bijective);               // the vertices are not mirrored...
    EXPECT_GT(t.elements[k].mean_vertex_offset, 0.05 * edge);
    EXPECT_LT(t.elements[k].max_surface_offset, 1e-5);  // ...the surface is
  }
}
