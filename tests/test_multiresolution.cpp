// SPDX-License-Identifier: MPL-2.0
// Large meshes: detection on a simplified copy, maps carried back to the full mesh.
#include "isosym/baselines.hpp"
#include "isosym/eval.hpp"
#include "isosym/gmds.hpp"
#include "isosym/io.hpp"
#include "isosym/shapes.hpp"
#include "isosym/spectral.hpp"
#include "isosym/symmetry.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <random>
#include <set>

using namespace isosym;

namespace {

double mean_edge_length(const TriMesh& mesh) { return mesh.edge_lengths().mean(); }

// Mean Euclidean distance between the images of two maps.
double mean_image_gap(const TriMesh& mesh, const std::vector<int>& a, const std::vector<int>& b) {
  double sum = 0;
  for (int v = 0; v < mesh.num_vertices(); ++v) sum += (mesh.V().row(a[v]) - mesh.V().row(b[v])).norm();
  return sum / mesh.num_vertices();
}

// A closed thin slab: the rectangle plate as top and bottom, `thickness` apart, its rims
// joined by a band of triangles.
TriMesh thin_slab(double thickness) {
  RectangleOptions ro;
  ro.subdivisions = 60;
  const GeneratedShape rect = make_rectangle(ro);
  const int n = static_cast<int>(rect.V.rows());
  MatrixV V(2 * n, 3);
  V << rect.V, rect.V;
  V.topRows(n).col(2).array() += 0.5 * thickness;
  V.bottomRows(n).col(2).array() -= 0.5 * thickness;
  std::vector<Eigen::RowVector3i> faces;
  for (int f = 0; f < rect.F.rows(); ++f) {
    faces.emplace_back(rect.F(f, 0), rect.F(f, 1), rect.F(f, 2));
    faces.emplace_back(rect.F(f, 0) + n, rect.F(f, 2) + n, rect.F(f, 1) + n);
  }
  const std::vector<int> rim = TriMesh(rect.V, rect.F).boundary_loops().at(0);
  for (size_t k = 0; k < rim.size(); ++k) {
    const int a = rim[k], b = rim[(k + 1) % rim.size()];
    faces.emplace_back(a, a + n, b);
    faces.emplace_back(b, a + n, b + n);
  }
  MatrixF F(static_cast<Eigen::Index>(faces.size()), 3);
  for (size_t f = 0; f < faces.size(); ++f) F.row(static_cast<Eigen::Index>(f)) = faces[f];
  TriMesh slab(V, F);
  // The band's turn follows the rim's direction; the plates' is fixed: flip the band if the
  // two disagree (the mesh must be orientable to be closed).
  if (slab.boundary_loops().empty()) return slab;
  for (size_t f = rect.F.rows() * 2; f < faces.size(); ++f) std::swap(F(f, 1), F(f, 2));
  return TriMesh(V, F);
}

GeneratedShape fine_humanoid() {
  HumanoidOptions o;
  o.target_vertices = 20000;
  return make_humanoid(o);
}

}  // namespace

// Shortest edges first keeps the faces even; least change of shape leaves a flat part few,
// long ones (SHREC'07 table 143 at 2500 of its 9270 vertices).
TEST(MultiresolutionRealData, EvenCollapseKeepsATableTopsFacesEven) {
  const std::string off = test::shrec07(143);
  ISOSYM_REQUIRE_SHARED(off);
  const TriMesh table = read_mesh(off);
  const TriMesh by_shape = simplify_mesh(table, 2500);
  const TriMesh even = simplify_mesh(table, 2500, CollapseCost::kEdgeLength);
  const auto spread = [](const TriMesh& m) {
    const Eigen::VectorXd L = m.edge_lengths();
    return std::sqrt((L.array() - L.mean()).square().mean()) / L.mean();
  };
  std::printf("table 143 %d -> %d (shape) and %d (even) vertices: edge length sd / mean %.2f and %.2f, longest / mean %.1f and %.1f\n",
              table.num_vertices(), by_shape.num_vertices(), even.num_vertices(), spread(by_shape), spread(even),
              by_shape.edge_lengths().maxCoeff() / by_shape.edge_lengths().mean(),
              even.edge_lengths().maxCoeff() / even.edge_lengths().mean());
  EXPECT_NEAR(even.num_vertices(), 2500, 250);
  EXPECT_EQ(even.euler_characteristic(), table.euler_characteristic());
  EXPECT_EQ(even.num_components(), 1);
  EXPECT_LT(spread(even), 0.5);       // 0.29 measured
  EXPECT_GT(spread(by_shape), 1.0);   // 2.03
}

TEST(Multiresolution, SimplifyKeepsTheTopologyAndReachesTheTarget) {
  const GeneratedShape shape = fine_humanoid();
  const TriMesh fine(shape.V, shape.F);
  ASSERT_GT(fine.num_vertices(), 15000);
  const TriMesh coarse = simplify_mesh(fine, 3000);
  std::printf("humanoid %d -> %d vertices\n", fine.num_vertices(), coarse.num_vertices());
  EXPECT_NEAR(coarse.num_vertices(), 3000, 300);
  EXPECT_EQ(coarse.euler_characteristic(), fine.euler_characteristic());
  EXPECT_EQ(coarse.num_components(), 1);
  // An open surface keeps its one boundary loop.
  RectangleOptions ro;
  ro.subdivisions = 80;
  const GeneratedShape rect = make_rectangle(ro);
  const TriMesh plate(rect.V, rect.F);
  const TriMesh small_plate = simplify_mesh(plate, 500);
  EXPECT_LT(small_plate.num_vertices(), plate.num_vertices() / 2);
  EXPECT_EQ(small_plate.boundary_loops().size(), 1u);
  // Nothing to do, and a target too small to be a mesh.
  EXPECT_EQ(simplify_mesh(coarse, 5000).num_vertices(), coarse.num_vertices());
  EXPECT_THROW(simplify_mesh(fine, 3), InvalidInput);
}

TEST(Multiresolution, TransferCarriesTheMirrorAndTheIdentityToTheFullMesh) {
  const GeneratedShape shape = fine_humanoid();
  const TriMesh fine(shape.V, shape.F);
  ASSERT_GE(shape.symmetries.size(), 2u);
  const std::vector<int>& fine_mirror = shape.symmetries[1];
  const TriMesh coarse = simplify_mesh(fine, 3000);
  // The coarse mirror: each coarse vertex to the coarse vertex nearest its reflection x -> -x.
  Eigen::MatrixXd reflected = coarse.V();
  reflected.col(0) *= -1;
  const std::vector<int> coarse_mirror = NearestRowSearch(coarse.V()).query(reflected);
  std::vector<int> coarse_identity(coarse.num_vertices());
  for (int v = 0; v < coarse.num_vertices(); ++v) coarse_identity[v] = v;
  std::vector<int> fine_identity(fine.num_vertices());
  for (int v = 0; v < fine.num_vertices(); ++v) fine_identity[v] = v;

  const SelfMapTransfer transfer(coarse, fine);
  const double h = mean_edge_length(coarse);
  const double mirror_gap = mean_image_gap(fine, transfer(coarse_mirror), fine_mirror);
  const double identity_gap = mean_image_gap(fine, transfer(coarse_identity), fine_identity);
  std::printf("coarse edge %.4f: mirror carried %.4f from the exact one, identity %.4f\n", h, mirror_gap,
              identity_gap);
  EXPECT_LT(mirror_gap, 0.25 * h);
  EXPECT_LT(identity_gap, 0.15 * h);
  EXPECT_THROW(transfer(fine_identity), InvalidInput);
}

// A table top is a thin slab, and edge collapse leaves its flat faces few, far corners: the
// coarse vertex nearest a fine vertex is then often on the other side, where the carried map
// used to send it (SHREC'07 table 142: one fine vertex in five). The transfer weighs normals.
TEST(Multiresolution, TransferKeepsEachVertexOnItsSideOfAThinSlab) {
  const TriMesh fine = thin_slab(0.03);
  ASSERT_TRUE(fine.boundary_loops().empty());
  ASSERT_EQ(fine.euler_characteristic(), 2);
  const TriMesh coarse = simplify_mesh(fine, fine.num_vertices() / 8);
  std::vector<int> coarse_identity(coarse.num_vertices());
  for (int v = 0; v < coarse.num_vertices(); ++v) coarse_identity[v] = v;
  const SelfMapTransfer transfer(coarse, fine);
  const std::vector<int> carried = transfer(coarse_identity);
  const Eigen::MatrixXd normals = area_weighted_vertex_normals(fine);
  const double h = mean_edge_length(coarse);
  int other_side = 0, far = 0;
  for (int v = 0; v < fine.num_vertices(); ++v) {
    other_side += normals.row(v).dot(normals.row(carried[v])) < 0;
    far += (fine.V().row(carried[v]) - fine.V().row(v)).norm() > h;
  }
  std::printf("slab %d -> %d vertices (coarse edge %.3f, thickness 0.03): %d carried to the other side, %d over an edge away\n",
              fine.num_vertices(), coarse.num_vertices(), h, other_side, far);
  EXPECT_EQ(other_side, 0);
  EXPECT_EQ(far, 0);
  // The same for points of the coarse surface snapped to the fine mesh.
  std::vector<SurfacePoint> corners;
  for (int u = 0; u < coarse.num_vertices(); ++u) corners.push_back(vertex_point(coarse, u));
  const std::vector<int> snapped = transfer.nearest_fine_vertices(corners);
  const Eigen::MatrixXd coarse_normals = area_weighted_vertex_normals(coarse);
  int snapped_across = 0;
  for (int u = 0; u < coarse.num_vertices(); ++u) snapped_across += coarse_normals.row(u).dot(normals.row(snapped[u])) < 0;
  EXPECT_EQ(snapped_across, 0);
}

// ZoomOut's last step rounds each image to the vertex nearest Φ(x) C; precise_map_images
// seeks the nearest surface point instead. On a simplified humanoid whose vertices are slid
// along the surface at random (so the mirror of a vertex falls between vertices) the precise
// images of the mirror lie nearer the exact mirror points, and carried to the full mesh they
// stay nearer.
TEST(Multiresolution, PreciseImagesUndoTheVertexRounding) {
  const GeneratedShape shape = fine_humanoid();
  const TriMesh fine(shape.V, shape.F);
  const TriMesh symmetric = simplify_mesh(fine, 3000);
  MatrixV slid = symmetric.V();
  {
    const Eigen::MatrixXd normals = area_weighted_vertex_normals(symmetric);
    std::mt19937 rng(7);
    std::normal_distribution<double> noise(0.0, 1.0);
    const double h0 = mean_edge_length(symmetric);
    for (int v = 0; v < symmetric.num_vertices(); ++v) {
      Eigen::RowVector3d d(noise(rng), noise(rng), noise(rng));
      d -= d.dot(normals.row(v)) * normals.row(v);
      slid.row(v) += 0.3 * h0 * d.normalized();
    }
  }
  const TriMesh coarse(slid, symmetric.F());
  Eigen::MatrixXd reflected = coarse.V();
  reflected.col(0) *= -1;
  EigenOptions eo;
  eo.count = 100;
  const LaplaceEigenbasis basis = laplace_eigenbasis(coarse, eo);
  // The vertex map as ZoomOut leaves it: the nearest vertex in the spectral embedding to
  // Φ(x) C, C the functional map of the mirror (here of its nearest-vertex version).
  std::vector<int> coarse_mirror;
  {
    const std::vector<int> nearest = NearestRowSearch(coarse.V()).query(reflected);
    Eigen::MatrixXd PhiT(coarse.num_vertices(), basis.eigenvectors.cols());
    for (int v = 0; v < coarse.num_vertices(); ++v) PhiT.row(v) = basis.eigenvectors.row(nearest[v]);
    const Eigen::MatrixXd C = basis.eigenvectors.transpose() * basis.mass.asDiagonal() * PhiT;
    coarse_mirror = nearest_rows(basis.eigenvectors * C, basis.eigenvectors);
  }
  const std::vector<SurfacePoint> precise = precise_map_images(coarse, basis, coarse_mirror);
  ASSERT_EQ(precise.size(), size_t(coarse.num_vertices()));
  double rounded = 0, refined = 0;
  for (int v = 0; v < coarse.num_vertices(); ++v) {
    rounded += (coarse.V().row(coarse_mirror[v]) - reflected.row(v)).norm();
    refined += (point_position(coarse, precise[v]).transpose() - reflected.row(v)).norm();
  }
  const double h = mean_edge_length(coarse);
  rounded /= coarse.num_vertices() * h;
  refined /= coarse.num_vertices() * h;
  const SelfMapTransfer transfer(coarse, fine);
  const double gap_rounded = mean_image_gap(fine, transfer(coarse_mirror), shape.symmetries[1]) / h;
  const double gap_precise = mean_image_gap(fine, transfer(precise), shape.symmetries[1]) / h;
  std::printf("mirror images from the exact mirror points: vertex map %.3f coarse edges, precise %.3f; carried "
              "to the full mesh: %.3f and %.3f\n", rounded, refined, gap_rounded, gap_precise);
  EXPECT_LT(refined, 0.85 * rounded);  // measured 0.74
  EXPECT_LT(gap_precise, 0.9 * gap_rounded);  // measured 0.81
  // Bad input: a map or basis of another mesh, an image out of range, a face out of range.
  EXPECT_THROW(precise_map_images(fine, basis, shape.symmetries[1]), InvalidInput);
  std::vector<int> bad = coarse_mirror;
  bad[0] = coarse.num_vertices();
  EXPECT_THROW(precise_map_images(coarse, basis, bad), InvalidInput);
  std::vector<SurfacePoint> bad_points = precise;
  bad_points[0].face = coarse.num_faces();
  EXPECT_THROW(transfer(bad_points), InvalidInput);
  bad_points.pop_back();
  EXPECT_THROW(transfer(bad_points), InvalidInput);
}

TEST(Multiresolution, LargeMeshIsDetectedOnASimplifiedCopy) {
  const GeneratedShape shape = fine_humanoid();
  const TriMesh fine(shape.V, shape.F);
  const SymmetryResult r = detect_symmetries_with("isosym", fine);
  std::printf("humanoid %d vertices, detected on %d: group %s\n", fine.num_vertices(), r.detected_on_vertices,
              r.group.name.c_str());
  EXPECT_GT(r.detected_on_vertices, 4000);
  EXPECT_LT(r.detected_on_vertices, 6000);
  ASSERT_EQ(r.group.name, "C2");
  EXPECT_EQ(r.symmetries[1].map.size(), size_t(fine.num_vertices()));
  EXPECT_LT(mean_image_gap(fine, r.symmetries[1].map, shape.symmetries[1]), 2 * mean_edge_length(fine));
  EXPECT_TRUE(r.warnings.empty()) << r.warnings[0];
  // Below the threshold nothing is simplified.
  MethodOptions never;
  never.simplify_above = 0;
  const GeneratedShape small = make_humanoid();
  EXPECT_EQ(detect_symmetries_with("isosym-gmds", TriMesh(small.V, small.F), never).detected_on_vertices, 0);
}

namespace {
// Whether `map` is a permutation of the vertices that keeps every edge an edge.
bool is_mesh_automorphism(const TriMesh& mesh, const std::vector<int>& map) {
  const int n = mesh.num_vertices();
  if (static_cast<int>(map.size()) != n) return false;
  std::vector<char> hit(n, 0);
  for (int w : map) {
    if (w < 0 || w >= n || hit[w]) return false;
    hit[w] = 1;
  }
  std::set<std::pair<int, int>> edges;
  for (const auto& e : mesh.edges()) edges.insert({e[0], e[1]});
  for (const auto& [a, b] : edges)
    if (!edges.count(std::minmax(map[a], map[b]))) return false;
  return true;
}
}  // namespace

// subdivided_copy: the icosahedron's faces split in four until it has 500 vertices (12 -> 42 ->
// 162 -> 642), the same surface with its own vertices first; no copy at or above the bound.
TEST(Multiresolution, SubdividedCopyKeepsTheSurfaceAndItsVerticesFirst) {
  MatrixV V;
  MatrixF F;
  test::icosphere(0, V, F);
  const TriMesh mesh(V, F);
  const std::optional<TriMesh> copy = subdivided_copy(mesh, 500);
  ASSERT_TRUE(copy);
  EXPECT_EQ(copy->num_vertices(), 642);
  EXPECT_EQ(copy->num_faces(), 20 * 64);
  EXPECT_EQ(copy->V().topRows(12), mesh.V());
  EXPECT_NEAR(copy->total_area(), mesh.total_area(), 1e-12 * mesh.total_area());
  EXPECT_FALSE(subdivided_copy(mesh, 12));
  EXPECT_FALSE(subdivided_copy(mesh, 0));
  EXPECT_EQ(subdivided_copy(mesh, 13)->num_vertices(), 42);
}

// An icosahedron has 12 vertices, fewer than the 128 samples, and first-order geodesics on 20
// faces are far off. On a copy with its faces split in four until it has 500 vertices or more
// (642), all 120 of its symmetries are found, each a permutation of its vertices that keeps
// every edge; on itself (every vertex a sample, R half an edge) it runs too, and finds fewer.
TEST(Multiresolution, CoarseMeshIsDetectedOnASubdividedCopy) {
  MatrixV V;
  MatrixF F;
  test::icosphere(0, V, F);
  const TriMesh mesh(V, F);
  const SymmetryResult r = detect_symmetries_with("isosym", mesh);
  std::printf("icosahedron: group %s, %zu symmetries, detected on %d vertices\n", r.group.name.c_str(),
              r.symmetries.size(), r.detected_on_vertices);
  EXPECT_EQ(r.detected_on_vertices, 642);
  ASSERT_EQ(r.symmetries.size(), 120u);
  EXPECT_EQ(r.group.order, 120);
  EXPECT_EQ(r.group.name, "A5xC2");
  std::set<std::vector<int>> distinct;
  for (const Symmetry& s : r.symmetries) {
    EXPECT_TRUE(is_mesh_automorphism(mesh, s.map));
    distinct.insert(s.map);
  }
  EXPECT_EQ(distinct.size(), 120u);
  EXPECT_TRUE(r.warnings.empty()) << r.warnings[0];

  MethodOptions on_itself;
  on_itself.subdivide_below = 0;
  const SymmetryResult direct = detect_symmetries_with("isosym", mesh, on_itself);
  std::printf("on itself: group %s, %zu symmetries, R %.3f\n", direct.group.name.c_str(), direct.symmetries.size(),
              direct.covering_radius);
  EXPECT_EQ(direct.detected_on_vertices, 0);
  EXPECT_GT(direct.covering_radius, 0);
  EXPECT_GE(direct.symmetries.size(), 1u);
}

// A low-poly model: TOSCA michael0 simplified to 200 vertices. On its subdivided copy (798
// vertices) the reflection is found at 0.0037 of the diameter; carried back and measured with
// the coarse mesh's own geodesics it reads 0.0129, and is kept (a simplified copy's drop rule,
// 0.012, would have dropped it). Its ground-truth pairs, moved to the nearest of the 200
// vertices, score it better than the map found on the mesh itself (0.0160 against 0.0185).
TEST(MultiresolutionRealData, LowPolyHumanIsDetectedOnASubdividedCopy) {
  const std::string path = test::tosca("michael0");
  ISOSYM_REQUIRE_SHARED(path);
  const test::SubdividedShape shape = test::simplified_tosca("michael0", 200);
  const TriMesh& low = shape.mesh;
  const GroundTruthPairs& moved = shape.truth;
  const GeodesicSolver solver(low);
  const auto reflection_d_c = [&](const SymmetryResult& r) {
    for (size_t k = 1; k < r.symmetries.size(); ++k)
      if (r.symmetries[k].orientation_reversing) return evaluate_map(solver, r.symmetries[k].map, moved, r.diameter).d_c;
    return 1.0;
  };
  const SymmetryResult on_copy = detect_symmetries_with("isosym", low);
  MethodOptions itself;
  itself.subdivide_below = 0;
  const SymmetryResult on_itself = detect_symmetries_with("isosym", low, itself);
  const double d_copy = reflection_d_c(on_copy), d_itself = reflection_d_c(on_itself);
  std::printf("michael0 at %d vertices: %s on a %d-vertex copy, d_C %.4f; %s on itself, d_C %.4f\n",
              low.num_vertices(), on_copy.group.name.c_str(), on_copy.detected_on_vertices, d_copy,
              on_itself.group.name.c_str(), d_itself);
  EXPECT_GT(on_copy.detected_on_vertices, low.num_vertices());
  EXPECT_EQ(on_copy.group.name, "C2");
  EXPECT_TRUE(on_copy.warnings.empty()) << on_copy.warnings[0];
  EXPECT_LT(d_copy, 0.02);
  EXPECT_LT(d_copy, d_itself);
}

// Real data: michael0 Loop-subdivided (20k vertices; its first 5000 vertices are the original
// ones, smoothed, so the ground-truth pairs still apply; a midpoint split would let the
// simplification give back the original mesh exactly). Measured: d_C 0.0029 in 3.2 s and
// 124 MB on a simplified copy, against 0.0028 in 20 s and 479 MB at full resolution.
namespace {
// The default pipeline's reflection on Loop-subdivided TOSCA `name` (20k vertices, detected on
// a simplified copy), scored on the ground truth.
CorrespondenceError subdivided_reflection_error(const std::string& name, bool faust = false) {
  const test::SubdividedShape subdivided = faust ? test::loop_subdivided_faust(name) : test::loop_subdivided_tosca(name);
  const TriMesh& fine = subdivided.mesh;
  const SymmetryResult r = detect_symmetries_with("isosym", fine);
  int reflection = -1;
  for (size_t k = 1; k < r.symmetries.size(); ++k)
    if (r.symmetries[k].orientation_reversing) reflection = static_cast<int>(k);
  EXPECT_GT(r.detected_on_vertices, 0);
  if (reflection < 0) {
    ADD_FAILURE() << name << ": no reflection found (group " << r.group.name << ")";
    return {};
  }
  const CorrespondenceError e = evaluate_map(GeodesicSolver(fine), r.symmetries[reflection].map, subdivided.truth,
                                             r.diameter);
  std::printf("%s at %d vertices (detected on %d): d_C %.5f, within 0.05: %.3f\n", name.c_str(), fine.num_vertices(),
              r.detected_on_vertices, e.d_c, e.within[2]);
  return e;
}
}  // namespace

TEST(MultiresolutionRealData, SubdividedMichaelKeepsItsReflectionAccuracy) {
  ISOSYM_REQUIRE_SHARED(test::tosca("michael0"));
  const CorrespondenceError e = subdivided_reflection_error("michael0");
  ASSERT_EQ(e.within.size(), e.thresholds.size());
  ASSERT_GT(e.within.size(), 2u);
  EXPECT_LE(e.d_c, 0.004);
  EXPECT_GE(e.within[2], 0.95);
}

// On the dog's copy the identity with two legs swapped is nearly exact on the samples; ranked
// by plain mean distortion, 23 such maps came before the reflection and the search stopped
// (C1). Ranked beyond the snapping tolerance, the reflection is the first candidate.
TEST(MultiresolutionRealData, SubdividedDogKeepsItsReflection) {
  ISOSYM_REQUIRE_SHARED(test::tosca("dog0"));
  const CorrespondenceError e = subdivided_reflection_error("dog0");
  ASSERT_GT(e.within.size(), 2u);
  EXPECT_LE(e.d_c, 0.005);
  EXPECT_GE(e.within[2], 0.95);
}

// Two poses far from isometric on their 20k copies. cat2's detected reflection tears 2 and 4
// edges on the two simplified copies, and its polish tears more: it is mended now that the
// detected map may tear up to a quarter of the seam limit (it read C1 with none allowed).
// david1's only map used to polish into a tear both ways round (C1); settled first
// (gmds_settle_iterations), it polishes into its reflection. Both d_C are well above the 5k
// ones (0.0118 and 0.0192), as the poses' ground truths are far from isometric.
TEST(MultiresolutionRealData, SubdividedCatAndDavidKeepTheirReflections) {
  ISOSYM_REQUIRE_SHARED(test::tosca("cat2"));
  const CorrespondenceError cat = subdivided_reflection_error("cat2");
  const CorrespondenceError david = subdivided_reflection_error("david1");
  EXPECT_LE(cat.d_c, 0.016);    // measured 0.0140
  EXPECT_LE(david.d_c, 0.03);   // measured 0.0254
}

// FAUST tr_reg_021 stands with its hands on its hips. On the 5k copy of its 20k mesh the
// polish sent both hands about 10 δ from where the detection had them (d_C 0.043, 95.7% within
// 0.25 sqrt(area)); the departure guard gives them their detected images back (0.0161, 100%;
// 0.0153 at full resolution).
TEST(MultiresolutionRealData, SubdividedFaustKeepsItsHands) {
  ISOSYM_REQUIRE_SHARED(test::faust("tr_reg_021"));
  const CorrespondenceError e = subdivided_reflection_error("tr_reg_021", true);
  ASSERT_EQ(e.within.size(), 5u);
  EXPECT_LE(e.d_c, 0.02);
  EXPECT_GE(e.within[4], 0.99);  // within 0.25 sqrt(area): nothing sent across the body
}

namespace {

// A shared-data mesh Loop-subdivided `times` times, detected on its simplified copy with and
// without the even copy's retry.
struct CopyRuns {
  TriMesh fine;
  SymmetryResult first, retried;
};
CopyRuns detect_subdivided_copies(const std::string& path, int times) {
  const TriMesh original = read_mesh(path);
  MatrixV V = original.V();
  MatrixF F = original.F();
  for (int k = 0; k < times; ++k) subdivide_loop(V, F);
  CopyRuns runs{TriMesh(std::move(V), std::move(F)), {}, {}};
  MethodOptions first_copy_only;
  first_copy_only.even_copy_retry = false;
  runs.first = detect_symmetries_with("isosym", runs.fine, first_copy_only);
  runs.retried = detect_symmetries_with("isosym", runs.fine);
  return runs;
}

}  // namespace

// SHREC'07 table 143 Loop-subdivided (37k vertices): edge collapse by least change of shape
// leaves its flat top few, large faces, and its reflection found on that copy carries back too
// distorted (0.0205 of the diameter, 270 torn edges, limit 0.0197; 0.056 and 1800 before the
// transfer weighed normals; 0.0022 on the original mesh). It is dropped with a warning; the
// mesh is then simplified again with even edges, and there the group is C2xC2, as at full
// resolution.
TEST(MultiresolutionRealData, TableTopCarriedBackAsJunkIsDetectedOnAnEvenCopy) {
  const std::string off = test::shrec07(143);
  ISOSYM_REQUIRE_SHARED(off);
  const CopyRuns runs = detect_subdivided_copies(off, 1);
  const TriMesh& fine = runs.fine;
  const SymmetryResult& first = runs.first;
  const SymmetryResult& r = runs.retried;
  const auto print = [&](const char* what, const SymmetryResult& x) {
    std::printf("table 143 at %d vertices, %s (detected on %d): %s, %zu warning(s)%s%s\n", fine.num_vertices(), what,
                x.detected_on_vertices, x.group.name.c_str(), x.warnings.size(), x.warnings.empty() ? "" : ": ",
                x.warnings.empty() ? "" : x.warnings[0].c_str());
  };
  print("first copy", first);
  print("with the retry", r);
  EXPECT_GT(first.detected_on_vertices, 0);
  ASSERT_FALSE(first.warnings.empty());
  EXPECT_NE(first.warnings[0].find("was dropped"), std::string::npos);
  EXPECT_NE(first.warnings[0].find("--simplify-above 0"), std::string::npos);
  EXPECT_EQ(r.group.name, "C2xC2");
  EXPECT_GT(r.symmetries.size(), first.symmetries.size());
  EXPECT_GT(r.detected_on_vertices, 4000);
  EXPECT_LT(r.detected_on_vertices, 6000);
  bool says_so = false;
  for (const std::string& w : r.warnings) says_so = says_so || w.find("even copy") != std::string::npos;
  EXPECT_TRUE(says_so);
  // What either keeps is no junk: within the polish's own limit, twice the copy's acceptance
  // threshold, which is at most accept_cap (0.012 of the diameter).
  for (const SymmetryResult* x : {&first, &r})
    for (size_t k = 1; k < x->symmetries.size(); ++k)
      EXPECT_LE(x->symmetries[k].distortion_mean / x->diameter, 2 * SymmetryOptions{}.accept_cap) << k;
}

// cone3 Loop-subdivided twice (24578 vertices): on its least-change-of-shape copy every
// candidate is at 0.032 of the diameter or more and nothing but the identity is found; the
// copy with even edges finds the turns and the (now approximate) mirrors, and the turns carried
// back land near the exact vertex permutations (EvalRigidTruth: measured d_C 0.0026, 0.0020).
TEST(MultiresolutionRealData, ConeWithNothingFoundOnTheFirstCopyIsDetectedOnAnEvenCopy) {
  const std::string obj = test::shared_data("iglict_cone3/data/demo/objs/cone3.obj");
  ISOSYM_REQUIRE_SHARED(obj);
  const CopyRuns c = detect_subdivided_copies(obj, 2);
  std::printf("cone3 at %d vertices: first copy %s, with the retry %s (%zu maps)\n", c.fine.num_vertices(),
              c.first.group.name.c_str(), c.retried.group.name.c_str(), c.retried.symmetries.size());
  EXPECT_EQ(c.first.group.name, "C1");
  EXPECT_EQ(c.retried.group.name, "D3");
  bool says_so = false;
  for (const std::string& w : c.retried.warnings)
    says_so = says_so || w.find("nothing but the identity") != std::string::npos;
  EXPECT_TRUE(says_so);
  const AxialSymmetryTruth truth = axial_symmetry_truth(c.fine, Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitY(), 3);
  EXPECT_EQ(truth.turns, 3);
  std::vector<std::vector<int>> maps, turns;
  for (const auto& s : c.retried.symmetries) maps.push_back(s.map);
  for (int k = 0; k < 3; ++k) turns.push_back(truth.elements[k].map);
  const GeodesicSolver solver(c.fine);
  const ElementsScore score = score_maps_against_elements(solver, maps, turns, c.retried.diameter);
  EXPECT_EQ(score.found, 3);
  for (const auto& e : score.elements) EXPECT_LT(e.error.d_c, 0.006);
}

// TOSCA's gorilla_02 Loop-subdivided (20k vertices): on both 5k copies its best candidates sit
// at 0.01602-0.01604 of the diameter, just above the fallback cap (0.016), and nothing but the
// identity is kept; on the 5k original they are at 0.0155. On an 8000-vertex copy its reflection
// is accepted (measured d_C 0.0265; 0.0268 on the 5k original, whose ground truth is far from
// isometric).
TEST(MultiresolutionRealData, GorillaWithNothingFoundOnBothCopiesIsDetectedOnALargerCopy) {
  ISOSYM_REQUIRE_SHARED(test::tosca_gorilla("8_gorilla_02"));
  const test::SubdividedShape s = test::loop_subdivided_gorilla("8_gorilla_02");
  MethodOptions two_copies;
  two_copies.larger_copy_vertices = 0;
  const SymmetryResult before = detect_symmetries_with("isosym", s.mesh, two_copies);
  const SymmetryResult r = detect_symmetries_with("isosym", s.mesh);
  std::printf("gorilla_02 at %d vertices: two copies %s (on %d), with the larger copy %s (on %d)\n",
              s.mesh.num_vertices(), before.group.name.c_str(), before.detected_on_vertices, r.group.name.c_str(),
              r.detected_on_vertices);
  EXPECT_EQ(before.group.name, "C1");
  EXPECT_EQ(r.group.name, "C2");
  EXPECT_GT(r.detected_on_vertices, 7000);
  EXPECT_LT(r.detected_on_vertices, 9000);
  bool says_so = false;
  for (const std::string& w : r.warnings) says_so = says_so || w.find("larger copy") != std::string::npos;
  EXPECT_TRUE(says_so);
  ASSERT_EQ(r.symmetries.size(), 2u);
  ASSERT_TRUE(r.symmetries[1].orientation_reversing);
  const CorrespondenceError e = evaluate_map(GeodesicSolver(s.mesh), r.symmetries[1].map, s.truth, r.diameter);
  std::printf("gorilla_02 reflection: d_C %.5f\n", e.d_c);
  EXPECT_LE(e.d_c, 0.03);
}

// Two plates touching at one corner (a non-manifold vertex): simplified and detected without
// error, the copy still one piece.
TEST(Multiresolution, NonManifoldVertexIsSimplifiedAndDetected) {
  RectangleOptions ro;
  ro.subdivisions = 24;
  const GeneratedShape plate = make_rectangle(ro);
  const int n = static_cast<int>(plate.V.rows());
  // The second plate: the first shifted so that its (min x, min y) corner lands on the first's
  // (max x, max y) corner, which both then share.
  int low = 0, high = 0;
  for (int v = 0; v < n; ++v) {
    if (plate.V(v, 0) + plate.V(v, 1) < plate.V(low, 0) + plate.V(low, 1)) low = v;
    if (plate.V(v, 0) + plate.V(v, 1) > plate.V(high, 0) + plate.V(high, 1)) high = v;
  }
  const Eigen::RowVector3d shift = plate.V.row(high) - plate.V.row(low);
  MatrixV V(2 * n - 1, 3);
  V.topRows(n) = plate.V;
  std::vector<int> second(n);
  for (int v = 0, next = n; v < n; ++v) {
    if (v == low) {
      second[v] = high;
      continue;
    }
    second[v] = next;
    V.row(next++) = plate.V.row(v) + shift;
  }
  MatrixF F(2 * plate.F.rows(), 3);
  F.topRows(plate.F.rows()) = plate.F;
  for (int f = 0; f < plate.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) F(plate.F.rows() + f, k) = second[plate.F(f, k)];
  const TriMesh bowtie(V, F);
  ASSERT_EQ(bowtie.num_components(), 1);
  const TriMesh copy = simplify_mesh(bowtie, 200);
  EXPECT_EQ(copy.num_components(), 1);
  EXPECT_LT(copy.num_vertices(), bowtie.num_vertices() / 2);
  MethodOptions o;
  o.simplify_above = 100;
  o.simplified_vertices = 200;
  o.isosym.samples = 48;
  const SymmetryResult r = detect_symmetries_with("isosym-gmds", bowtie, o);
  EXPECT_EQ(r.detected_on_vertices, copy.num_vertices());
  EXPECT_GE(r.symmetries.size(), 1u);
  EXPECT_EQ(r.symmetries[0].map.size(), size_t(bowtie.num_vertices()));
}

// SHREC'07 octopus 124 Loop-subdivided (12k vertices), detected on its 5k copy: the half turn
// and two reflections are found, but one reflection's polish tears (60 edges) and it is dropped,
// which leaves the other two without their product. The polish completes the set with the
// dense composition of the two (Sec. 6.5), and C2xC2 is back with all four elements the shape
// supports, each realised by one map; without the completion only C2 remains.
TEST(MultiresolutionRealData, OctopusWhoseReflectionTearsIsCompletedByComposition) {
  const std::string dir = test::shared_data("shrec07_watertight_bim/Trilateral/Mesh/SCB/Data/watertight_shrec07/");
  ISOSYM_REQUIRE_SHARED(dir + "Meshes/124.off");
  const TriMesh original = read_mesh(dir + "Meshes/124.off");
  MatrixV V = original.V();
  MatrixF F = original.F();
  subdivide_loop(V, F);  // the original vertices keep their indices, and so the landmarks
  const TriMesh fine(std::move(V), std::move(F));
  MethodOptions o;
  std::string log;
  o.zoomout.log = [&log](const std::string& line) { log += line + "\n"; };
  const SymmetryResult r = detect_symmetries_with("isosym", fine, o);
  MethodOptions no_completion;
  no_completion.zoomout.polish_complete_group = false;
  const SymmetryResult without = detect_symmetries_with("isosym", fine, no_completion);

  const LandmarkOrbits orbits = read_landmark_orbits(dir + "Corrs/124.vts", dir + "Corrs/7.sym.info", fine.num_vertices());
  const test::LandmarkElements elements(fine, orbits, 7, r.diameter);
  const int supported = elements.supported;
  const auto realised = [&](const SymmetryResult& x) { return elements.score(x).supported_found; };
  std::printf("octopus 124 at %d vertices (detected on %d): %s with %zu maps, %d of %d supported elements; "
              "without the completion %s, %d\n",
              fine.num_vertices(), r.detected_on_vertices, r.group.name.c_str(), r.symmetries.size(), realised(r),
              supported, without.group.name.c_str(), realised(without));
  EXPECT_GT(r.detected_on_vertices, 0);
  EXPECT_NE(log.find("completion"), std::string::npos) << log;
  EXPECT_EQ(r.group.name, "C2xC2");
  ASSERT_EQ(r.symmetries.size(), 4u);
  EXPECT_EQ(supported, 4);
  EXPECT_EQ(realised(r), 4);
  for (const SymmetryResult* x : {&r, &without})
    for (size_t k = 1; k < x->symmetries.size(); ++k)
      std::printf("  %s %zu: %s, mean distortion %.4f, %d torn edges\n", x == &r ? "with" : "without", k,
                  x->symmetries[k].kind.c_str(), x->symmetries[k].distortion_mean / x->diameter,
                  x->symmetries[k].seam_edges);
  EXPECT_EQ(without.group.name, "C2");
  EXPECT_LT(realised(without), 4);
  for (size_t k = 1; k < r.symmetries.size(); ++k)
    EXPECT_LE(r.symmetries[k].seam_edges, 16 * fine.num_vertices() / 5000) << k;
}
