// SPDX-License-Identifier: MPL-2.0
// A reflection's fixed curve (its intrinsic symmetry curve): on exact mirrors it lies on the
// mirror plane; on TOSCA it parts the ground truth's left and right.
#include "isosym/baselines.hpp"
#include "isosym/eval.hpp"
#include "isosym/io.hpp"
#include "isosym/sampling.hpp"
#include "isosym/shapes.hpp"
#include "isosym/symmetry.hpp"
#include "io_test_helpers.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <sstream>

using namespace isosym;

namespace {

// The plane an exact mirror permutation reflects across: the vertices' midpoints with their
// images lie on it, the normal along the widest vertex-to-image offset.
struct Plane {
  Eigen::RowVector3d point, normal;
  double distance(const Eigen::RowVector3d& q) const { return std::abs((q - point).dot(normal)); }
};
Plane mirror_plane(const MatrixV& V, const std::vector<int>& permutation) {
  Plane p;
  p.point.setZero();
  int widest = 0;
  for (int v = 0; v < V.rows(); ++v) {
    p.point += 0.5 * (V.row(v) + V.row(permutation[v]));
    if ((V.row(v) - V.row(permutation[v])).norm() > (V.row(widest) - V.row(permutation[widest])).norm()) widest = v;
  }
  p.point /= double(V.rows());
  p.normal = (V.row(widest) - V.row(permutation[widest])).normalized();
  return p;
}

// Largest distance of the curve's points from the plane, in mean edge lengths.
double worst_offset_in_edges(const TriMesh& mesh, const FixedCurve& curve, const Plane& plane) {
  double worst = 0;
  for (Eigen::Index p = 0; p < curve.points.rows(); ++p) worst = std::max(worst, plane.distance(curve.points.row(p)));
  return worst / mesh.edge_lengths().mean();
}

}  // namespace

TEST(FixedCurve, HumanoidMidlineLiesOnItsMirrorPlane) {
  const GeneratedShape shape = make_humanoid();
  const TriMesh mesh(shape.V, shape.F);
  const SymmetryResult r = detect_symmetries_with("isosym", mesh);
  ASSERT_EQ(r.group.name, "C2");
  ASSERT_EQ(r.symmetries[1].kind, "reflection");
  const FixedCurve curve = reflection_fixed_curve(mesh, r.samples, r.sample_maps, r.symmetries[1].map);
  const Plane plane = mirror_plane(mesh.V(), shape.symmetries.at(1));
  const double offset = worst_offset_in_edges(mesh, curve, plane);
  std::printf("humanoid: %d piece(s), %zu segments, length %.3f of the diameter, worst offset %.3f edges\n",
              curve.components, curve.segments.size(), curve.length / r.diameter, offset);
  EXPECT_EQ(curve.components, 1);
  EXPECT_LT(offset, 0.5);
  // A closed loop round the body: every point ends two segments.
  std::vector<int> ends(curve.points.rows(), 0);
  for (const auto& s : curve.segments) ++ends[s[0]], ++ends[s[1]];
  for (int e : ends) EXPECT_EQ(e, 2);
  // The side function is odd under the map and parts the mirror's two halves.
  int wrong = 0, counted = 0;
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    EXPECT_NEAR(curve.side[v], -curve.side[r.symmetries[1].map[v]], 1e-9);
    if (plane.distance(mesh.V().row(v)) < 2 * mesh.edge_lengths().mean()) continue;
    ++counted;
    wrong += (curve.side[v] > 0) != ((mesh.V().row(v) - plane.point).dot(plane.normal) > 0) ? 1 : 0;
  }
  EXPECT_TRUE(wrong == 0 || wrong == counted) << wrong << " of " << counted;
  // The two halves' areas: all of the surface between them, equal for the mirror.
  EXPECT_NEAR(curve.area_positive + curve.area_negative, mesh.total_area(), 1e-9 * mesh.total_area());
  EXPECT_LT(std::abs(curve.area_positive - curve.area_negative), 1e-3 * mesh.total_area());
}

// With its left arm 1.3 times as long, the humanoid's left half (x < 0) has the larger area,
// by what the arm adds: the halves' areas measure its asymmetry.
TEST(FixedCurve, StretchedArmsHalfHasTheLargerArea) {
  HumanoidOptions options;
  options.stretch_left_arm = 1.3;
  const GeneratedShape shape = make_humanoid(options);
  const TriMesh mesh(shape.V, shape.F);
  const FarthestPointSamples fps = farthest_point_samples(GeodesicSolver(mesh), 128);
  const std::vector<int>& mirror = shape.symmetries.at(1);
  const FixedCurve curve = reflection_fixed_curve(mesh, fps.samples, fps.maps, mirror);
  double left = 0, right = 0;  // by the faces' centroids
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const double x = mesh.V()(mesh.F()(f, 0), 0) + mesh.V()(mesh.F()(f, 1), 0) + mesh.V()(mesh.F()(f, 2), 0);
    (x < 0 ? left : right) += mesh.face_areas()[f];
  }
  int hand = 0;  // the left hand's tip
  for (int v = 1; v < mesh.num_vertices(); ++v)
    if (mesh.V()(v, 0) < mesh.V()(hand, 0)) hand = v;
  const bool left_positive = curve.side[hand] >= 0;
  const double larger = left_positive ? curve.area_positive : curve.area_negative;
  const double smaller = left_positive ? curve.area_negative : curve.area_positive;
  std::printf("stretched arm: halves %.4f and %.4f of the area (x < 0: %.4f, x > 0: %.4f)\n",
              larger / mesh.total_area(), smaller / mesh.total_area(), left / mesh.total_area(),
              right / mesh.total_area());
  EXPECT_GT(larger, smaller);
  EXPECT_NEAR((larger - smaller) / (left - right), 1.0, 0.1);
}

TEST(FixedCurve, PentapusReflectionsCrossTheirPlanes) {
  const GeneratedShape shape = make_pentapus();
  const TriMesh mesh(shape.V, shape.F);
  const SymmetryResult r = detect_symmetries_with("isosym", mesh);
  ASSERT_EQ(r.group.name, "D5");
  int reflections = 0;
  for (const Symmetry& s : r.symmetries) {
    if (s.kind != "reflection") continue;
    ++reflections;
    const FixedCurve curve = reflection_fixed_curve(mesh, r.samples, r.sample_maps, s.map);
    // The exact reflection nearest the detected one.
    double best = 1e300;
    size_t nearest = 0;
    for (size_t k = 1; k < shape.symmetries.size(); ++k) {
      double sum = 0;
      for (int v = 0; v < mesh.num_vertices(); ++v) sum += (mesh.V().row(s.map[v]) - mesh.V().row(shape.symmetries[k][v])).norm();
      if (sum < best) best = sum, nearest = k;
    }
    const double offset = worst_offset_in_edges(mesh, curve, mirror_plane(mesh.V(), shape.symmetries[nearest]));
    std::printf("pentapus reflection %zu: %d piece(s), worst offset %.3f edges\n", nearest, curve.components, offset);
    EXPECT_EQ(curve.components, 1);
    EXPECT_LT(offset, 1.5);
  }
  EXPECT_EQ(reflections, 5);
}

// On michael0 the ground-truth pairs that are well apart lie on either side of the curve,
// and the curve is one closed midline.
TEST(FixedCurveRealData, MichaelMidlinePartsTheGroundTruthPairs) {
  const std::string path = test::tosca("michael0");
  ISOSYM_REQUIRE_SHARED(path);
  const TriMesh mesh = read_mesh(path);
  const std::string corres = test::shared_data("tosca_r_bcicp/Dataset/TOSCA_Isometric/vtx_5k/corres/");
  const GroundTruthPairs gt =
      read_ground_truth_pairs(corres + "michael0.vts", corres + "michael0.sym.vts", mesh.num_vertices());
  const SymmetryResult r = detect_symmetries_with("isosym", mesh);
  ASSERT_GT(r.symmetries.size(), 1u);
  ASSERT_EQ(r.symmetries[1].kind, "reflection");
  const FixedCurve curve = reflection_fixed_curve(mesh, r.samples, r.sample_maps, r.symmetries[1].map);
  const GeodesicSolver solver(mesh);
  int apart = 0, parted = 0;
  for (size_t k = 0; k < gt.src.size(); ++k) {
    const double d = solver.distances_from({gt.src[k]})[gt.dst[k]];
    if (d < 2 * r.covering_radius) continue;
    ++apart;
    parted += (curve.side[gt.src[k]] > 0) != (curve.side[gt.dst[k]] > 0);
  }
  std::printf("michael0: %d piece(s), length %.3f of the diameter; %d of %d ground-truth pairs 2 R apart parted\n",
              curve.components, curve.length / r.diameter, parted, apart);
  EXPECT_EQ(curve.components, 1);
  ASSERT_GT(apart, 100);
  EXPECT_GE(parted, 0.99 * apart);
}

TEST(FixedCurve, BadInputIsRejectedAndTheObjRoundTrips) {
  const GeneratedShape shape = make_humanoid();
  const TriMesh mesh(shape.V, shape.F);
  const std::vector<int> samples = {0, 1, 2};
  const GeodesicSolver solver(mesh);
  const MatrixXfR maps = solver.distance_matrix(samples);
  EXPECT_THROW(reflection_fixed_curve(mesh, samples, maps, std::vector<int>(3, 0)), InvalidInput);
  std::vector<int> out_of_range = shape.symmetries.at(1);
  out_of_range[0] = mesh.num_vertices();
  EXPECT_THROW(reflection_fixed_curve(mesh, samples, maps, out_of_range), InvalidInput);
  EXPECT_THROW(reflection_fixed_curve(mesh, samples, MatrixXfR(2, mesh.num_vertices()), shape.symmetries.at(1)),
               InvalidInput);
  const FixedCurve curve = reflection_fixed_curve(mesh, samples, maps, shape.symmetries.at(1));
  iotest::TempDir dir;
  const std::string file = dir.file("curve.obj");
  write_polyline_obj(file, curve.points, curve.segments);
  std::ifstream in(file);
  std::string line;
  int v = 0, l = 0;
  while (std::getline(in, line)) {
    v += line.rfind("v ", 0) == 0;
    l += line.rfind("l ", 0) == 0;
  }
  EXPECT_EQ(v, curve.points.rows());
  EXPECT_EQ(l, static_cast<int>(curve.segments.size()));
  EXPECT_GT(l, 0);
}

namespace {

// Every rotation the default pipeline finds fixes two points on the coordinate axis `axis`
// (within `tolerance` mean edges of it), one at each end; returns the rotations checked.
int check_turns_fix_axis_ends(const TriMesh& mesh, const std::string& group, int axis, double tolerance) {
  const SymmetryResult r = detect_symmetries_with("isosym", mesh);
  EXPECT_EQ(r.group.name, group);
  const double edge = mesh.edge_lengths().mean();
  int rotations = 0;
  for (const Symmetry& s : r.symmetries) {
    if (s.kind != "rotation") continue;
    ++rotations;
    const std::vector<FixedPoint> points =
        rotation_fixed_points(mesh, r.samples, r.sample_maps, s.map, r.covering_radius);
    for (size_t p = 0; p < points.size(); ++p) {
      const Eigen::RowVector3d x = mesh.V().row(points[p].vertex);
      std::printf("turn of order %d: fixed point %zu at (%.3f, %.3f, %.3f), %d region vertices, moved %.4f of the diameter\n",
                  s.order, p, x[0], x[1], x[2], points[p].region_vertices, points[p].moved / r.diameter);
      Eigen::RowVector3d off_axis = x;
      off_axis[axis] = 0;
      EXPECT_LT(off_axis.norm(), tolerance * edge) << p;
      EXPECT_LT(points[p].moved, 0.01 * r.diameter);
    }
    EXPECT_EQ(points.size(), 2u);
    if (points.size() == 2) {  // one at each end
      EXPECT_LT(mesh.V()(points[0].vertex, axis) * mesh.V()(points[1].vertex, axis), 0);
    }
  }
  return rotations;
}

}  // namespace

// The pentapus's four turns fix the centres of the body's top and bottom, on the z axis.
TEST(FixedPoints, PentapusTurnsFixTheBodysPoles) {
  const GeneratedShape shape = make_pentapus();
  EXPECT_EQ(check_turns_fix_axis_ends(TriMesh(shape.V, shape.F), "D5", 2, 2.0), 4);
}

// cone3's two turns (exact vertex permutations about the y axis) fix its apex and the centre
// of its base, both on the axis.
TEST(FixedPointsRealData, ConeTurnsFixTheEndsOfItsAxis) {
  const std::string path = test::shared_data("iglict_cone3/data/demo/objs/cone3.obj");
  ISOSYM_REQUIRE_SHARED(path);
  EXPECT_EQ(check_turns_fix_axis_ends(read_mesh(path), "D3", 1, 1.0), 2);
}

TEST(FixedPoints, BadInputIsRejected) {
  const GeneratedShape shape = make_pentapus();
  const TriMesh mesh(shape.V, shape.F);
  const std::vector<int> samples = {0, 1};
  const MatrixXfR maps = GeodesicSolver(mesh).distance_matrix(samples);
  EXPECT_THROW(rotation_fixed_points(mesh, samples, maps, std::vector<int>(2, 0), 1.0), InvalidInput);
  std::vector<int> bad = shape.symmetries.at(1);
  bad[3] = -1;
  EXPECT_THROW(rotation_fixed_points(mesh, samples, maps, bad, 1.0), InvalidInput);
  EXPECT_THROW(rotation_fixed_points(mesh, {}, MatrixXfR(), shape.symmetries.at(1), 1.0), InvalidInput);
  EXPECT_THROW(rotation_fixed_points(mesh, {0, mesh.num_vertices()}, maps, shape.symmetries.at(1), 1.0), InvalidInput);
}

// The area a map keeps in place: all for the identity, none for the mirror (it reverses the
// turning sense even on its curve), and the upper body for the mirror applied to the legs alone.
TEST(FixedPatch, MirrorKeepsNothingInPlaceALegSwapItsUpperBody) {
  const GeneratedShape shape = make_humanoid();
  const TriMesh mesh(shape.V, shape.F);
  const FarthestPointSamples fps = farthest_point_samples(GeodesicSolver(mesh), 128);
  const double tolerance = 0.5 * fps.covering_radius;
  const std::vector<int>& mirror = shape.symmetries.at(1);
  std::vector<int> identity(mesh.num_vertices()), legs_swapped = mirror;
  std::iota(identity.begin(), identity.end(), 0);
  const double hip = 0.8;
  for (int v = 0; v < mesh.num_vertices(); ++v)
    if (mesh.V()(v, 2) >= hip) legs_swapped[v] = v;
  double upper = 0;
  for (int f = 0; f < mesh.num_faces(); ++f)
    if (mesh.V()(mesh.F()(f, 0), 2) >= hip && mesh.V()(mesh.F()(f, 1), 2) >= hip && mesh.V()(mesh.F()(f, 2), 2) >= hip)
      upper += mesh.face_areas()[f];
  upper /= mesh.total_area();
  const double kept_identity = map_fixed_patch_fraction(mesh, fps.maps, identity, tolerance);
  const double kept_mirror = map_fixed_patch_fraction(mesh, fps.maps, mirror, tolerance);
  const double kept_swap = map_fixed_patch_fraction(mesh, fps.maps, legs_swapped, tolerance);
  std::printf("kept in place: identity %.3f, mirror %.3f, legs swapped %.3f (upper body %.3f of the area)\n",
              kept_identity, kept_mirror, kept_swap, upper);
  EXPECT_NEAR(kept_identity, 1.0, 1e-9);
  EXPECT_LT(kept_mirror, 0.02);
  // The band round the hips where the swapped legs move less than R/2 is kept too, but it
  // is narrow.
  EXPECT_GT(kept_swap, upper - 0.01);
  EXPECT_LT(kept_swap, upper + 0.05);
  EXPECT_THROW(map_fixed_patch_fraction(mesh, fps.maps, std::vector<int>(3, 0), tolerance), InvalidInput);
  legs_swapped[7] = mesh.num_vertices();
  EXPECT_THROW(map_fixed_patch_fraction(mesh, fps.maps, legs_swapped, tolerance), InvalidInput);
  EXPECT_THROW(map_fixed_patch_fraction(mesh, MatrixXfR(), mirror, tolerance), InvalidInput);
}

namespace {
// The generated humanoid with its left arm 1.3 times as long, labelled: 2 = the right arm beyond
// 0.6 of its reach, 1 = its mirror image (the exact vertex permutation: the left arm's same
// stretch of template), 0 = the rest.
struct LabelledHumanoid {
  GeneratedShape shape;
  std::vector<int> labels;
};
LabelledHumanoid stretched_humanoid_with_arm_labels() {
  HumanoidOptions options;
  options.stretch_left_arm = 1.3;
  LabelledHumanoid h{make_humanoid(options), {}};
  const auto& V = h.shape.V;
  const std::vector<int>& mirror = h.shape.symmetries.at(1);
  h.labels.assign(V.rows(), 0);
  const double reach = V.col(0).maxCoeff();  // the right hand's tip (+x; the stretched left arm is at -x)
  for (int v = 0; v < V.rows(); ++v)
    if (V(v, 0) > 0.6 * reach) h.labels[v] = 2;
  for (int v = 0; v < V.rows(); ++v)
    if (h.labels[v] == 2) h.labels[mirror[v]] = 1;
  return h;
}
}  // namespace

// Paired-region asymmetry: the detected reflection pairs the two arms, and the stretched arm is
// the larger of its pair by its stretch; the arms carry the asymmetry, the rest next to none.
TEST(RegionAsymmetry, StretchedArmIsTheLargerOfItsPair) {
  const LabelledHumanoid h = stretched_humanoid_with_arm_labels();
  const TriMesh mesh(h.shape.V, h.shape.F);
  const SymmetryResult r = detect_symmetries_with("isosym", mesh);
  ASSERT_EQ(r.group.name, "C2");
  const Symmetry& s = r.symmetries[1];
  const std::vector<RegionPair> pairs = region_asymmetry(mesh, s.map, h.labels, s.local_asymmetry);
  ASSERT_EQ(pairs.size(), 3u);
  for (const RegionPair& p : pairs)
    std::printf("region %d: %d vertices, area %.4f, partner %d (overlap %.3f, area %.4f), ratio %.3f, "
                "asymmetry %.4f of the diameter\n",
                p.label, p.vertices, p.area, p.partner, p.overlap, p.partner_area, p.area_ratio,
                p.asymmetry_mean / r.diameter);
  const RegionPair &rest = pairs[0], &left = pairs[1], &right = pairs[2];
  EXPECT_EQ(rest.partner, 0);
  EXPECT_EQ(left.partner, 2);
  EXPECT_EQ(right.partner, 1);
  EXPECT_GT(rest.overlap, 0.95);
  EXPECT_GT(left.overlap, 0.95);
  // The labels follow the template, the map the geodesics: the short arm's labelled stretch
  // starts nearer the body than its stretched partner's, and its inner part maps short of it
  // (measured overlap 0.83).
  EXPECT_GT(right.overlap, 0.75);
  EXPECT_NEAR(left.area_ratio * right.area_ratio, 1.0, 1e-12);
  EXPECT_GT(left.area_ratio, 1.15);  // the arm is 1.3 times as long
  EXPECT_LT(left.area_ratio, 1.45);
  EXPECT_NEAR(rest.area_ratio, 1.0, 1e-12);
  EXPECT_NEAR(rest.area + left.area + right.area, 1.0, 1e-9);
  EXPECT_GT(left.asymmetry_mean, 2 * rest.asymmetry_mean);
  EXPECT_GT(right.asymmetry_mean, 2 * rest.asymmetry_mean);
  // The signed area asymmetry over each region: the stretched arm larger than its image, its
  // partner smaller, the rest balanced.
  const GeodesicSolver solver(mesh);
  const std::vector<RegionPair> signed_pairs =
      region_asymmetry(mesh, s.map, h.labels, s.local_asymmetry, area_asymmetries(solver, r)[1]);
  std::printf("area asymmetry: rest %.4f, stretched arm %.3f, its partner %.3f\n", signed_pairs[0].area_asymmetry_mean,
              signed_pairs[1].area_asymmetry_mean, signed_pairs[2].area_asymmetry_mean);
  EXPECT_GT(signed_pairs[1].area_asymmetry_mean, 0.1);
  EXPECT_LT(signed_pairs[2].area_asymmetry_mean, 0.0);
  EXPECT_LT(std::abs(signed_pairs[0].area_asymmetry_mean), 0.02);
  EXPECT_EQ(pairs[1].area_asymmetry_mean, 0.0);  // not given: 0
  // The rigid fit's mirror distance over each region: the stretched arm reaches beyond its
  // partner's mirror image, while the short arm lies along the long one's (measured 0.0132
  // against 0.0012 and 0.0009 for the rest, of the diameter).
  const RigidSymmetryFit rigid = fit_rigid_symmetry(mesh, s.map, true, true);
  const std::vector<RegionPair> rigid_pairs =
      region_asymmetry(mesh, s.map, h.labels, {}, {}, rigid.mirror_distance, rigid.surface_distance);
  std::printf("mirror distance: rest %.4f, stretched arm %.4f, its partner %.4f of the diameter\n",
              rigid_pairs[0].mirror_distance_mean / r.diameter, rigid_pairs[1].mirror_distance_mean / r.diameter,
              rigid_pairs[2].mirror_distance_mean / r.diameter);
  std::printf("signed surface distance: rest %+.4f, stretched arm %+.4f, its partner %+.4f of the diameter\n",
              rigid_pairs[0].surface_distance_mean / r.diameter, rigid_pairs[1].surface_distance_mean / r.diameter,
              rigid_pairs[2].surface_distance_mean / r.diameter);
  // Against the surface, the stretched arm's mirror image reaches out beyond the short arm.
  EXPECT_GT(rigid_pairs[1].surface_distance_mean, 5 * std::abs(rigid_pairs[0].surface_distance_mean));
  EXPECT_GT(rigid_pairs[1].surface_distance_mean, 5 * std::abs(rigid_pairs[2].surface_distance_mean));
  EXPECT_EQ(pairs[1].surface_distance_mean, 0.0);  // not given: 0
  EXPECT_THROW(region_asymmetry(mesh, s.map, h.labels, {}, {}, {}, Eigen::VectorXd::Zero(3)), InvalidInput);
  EXPECT_GT(rigid_pairs[1].mirror_distance_mean, 5 * rigid_pairs[0].mirror_distance_mean);
  EXPECT_GT(rigid_pairs[1].mirror_distance_mean, 5 * rigid_pairs[2].mirror_distance_mean);
  EXPECT_EQ(pairs[1].mirror_distance_mean, 0.0);  // not given: 0
  EXPECT_THROW(region_asymmetry(mesh, s.map, h.labels, {}, {}, Eigen::VectorXd::Zero(3)), InvalidInput);
  EXPECT_THROW(region_asymmetry(mesh, s.map, h.labels, s.local_asymmetry, Eigen::VectorXd::Zero(3)), InvalidInput);
  // The exact mirror pairs every vertex: overlap 1. Unlabelled vertices count for no region,
  // and an image that is unlabelled for no partner.
  std::vector<int> partial_labels = h.labels;
  for (int& l : partial_labels)
    if (l == 2) l = -1;
  const std::vector<RegionPair> exact = region_asymmetry(mesh, h.shape.symmetries[1], partial_labels);
  ASSERT_EQ(exact.size(), 2u);
  EXPECT_EQ(exact[1].label, 1);
  EXPECT_EQ(exact[1].partner, -1);
  EXPECT_EQ(exact[1].overlap, 0.0);
  EXPECT_EQ(exact[0].overlap, 1.0);
  EXPECT_EQ(exact[0].asymmetry_mean, 0.0);  // no local asymmetry given
  EXPECT_THROW(region_asymmetry(mesh, s.map, std::vector<int>(3, 0)), InvalidInput);
  EXPECT_THROW(region_asymmetry(mesh, s.map, h.labels, Eigen::VectorXd::Zero(3)), InvalidInput);
}

// `detect --regions`: each symmetry's report pairs the regions; a label file of the wrong length
// is refused before anything is written.
TEST(RegionAsymmetry, DetectReportsTheRegionsAndRefusesAWrongLabelFile) {
  const LabelledHumanoid h = stretched_humanoid_with_arm_labels();
  iotest::TempDir dir;
  const std::string off = dir.file("humanoid.off");
  write_mesh(off, h.shape.V, h.shape.F);
  write_index_file(dir.file("labels.txt"), h.labels);
  const iotest::CliRun run =
      iotest::run_cli("detect " + off + " --out " + dir.file("d") + " -q --regions " + dir.file("labels.txt"), dir);
  ASSERT_EQ(run.code, 0) << run.err;
  const nlohmann::json report = nlohmann::json::parse(iotest::read_raw(dir.file("d/report.json")));
  EXPECT_EQ(report["regions_file"], dir.file("labels.txt"));
  ASSERT_GE(report["symmetries"].size(), 2u);
  EXPECT_FALSE(report["symmetries"][0].contains("regions"));  // the identity
  const nlohmann::json& regions = report["symmetries"][1]["regions"];
  ASSERT_EQ(regions.size(), 3u);
  EXPECT_EQ(regions[1]["label"], 1);
  EXPECT_EQ(regions[1]["partner"], 2);
  EXPECT_GT(regions[1]["area_ratio"].get<double>(), 1.15);
  EXPECT_GT(regions[1]["asymmetry_mean"].get<double>(), regions[0]["asymmetry_mean"].get<double>());
  EXPECT_GT(regions[1]["mirror_distance_mean"].get<double>(), 3 * regions[0]["mirror_distance_mean"].get<double>());
  EXPECT_NEAR(regions[1]["mirror_distance_mean_raw"].get<double>(),
              regions[1]["mirror_distance_mean"].get<double>() * report["mesh"]["diameter"].get<double>(), 1e-9);
  EXPECT_GT(regions[1]["surface_distance_mean"].get<double>(),
            3 * std::abs(regions[2]["surface_distance_mean"].get<double>()));
  EXPECT_NEAR(regions[1]["surface_distance_mean_raw"].get<double>(),
              regions[1]["surface_distance_mean"].get<double>() * report["mesh"]["diameter"].get<double>(), 1e-9);
  // The signed area asymmetry peaks on the stretched arm (-x), one value per vertex in its file.
  const nlohmann::json& area = report["symmetries"][1]["area_asymmetry"];
  EXPECT_GT(area["max"].get<double>(), 0.1);
  EXPECT_LT(area["max_position"][0].get<double>(), -0.3);
  const std::string values = iotest::read_raw(dir.file("d/" + area["file"].get<std::string>()));
  EXPECT_EQ(std::count(values.begin(), values.end(), '\n'), h.shape.V.rows());
  EXPECT_EQ(report["symmetries"][0]["area_asymmetry"]["max"].get<double>(), 0.0);  // the identity

  write_index_file(dir.file("short.txt"), std::vector<int>(10, 0));
  const iotest::CliRun bad =
      iotest::run_cli("detect " + off + " --out " + dir.file("e") + " -q --regions " + dir.file("short.txt"), dir);
  EXPECT_NE(bad.code, 0);
  EXPECT_NE(bad.err.find("short.txt: 10 region labels"), std::string::npos) << bad.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("e/report.json")));
}

namespace {
// Prints the paired cells of a detect report and checks that cell k pairs with partner[k].
// \pre regions.size() == partner.size()
void expect_cell_partners(const nlohmann::json& regions, const std::vector<int>& partner) {
  for (size_t k = 0; k < partner.size(); ++k) {
    const nlohmann::json& r = regions[k];
    std::printf("cell %d: partner %d, overlap %.3f, area %.4f, ratio %.3f, asymmetry %.4f\n", r["label"].get<int>(),
                r["partner"].get<int>(), r["overlap"].get<double>(), r["area"].get<double>(),
                r["area_ratio"].get<double>(), r["asymmetry_mean"].get<double>());
    EXPECT_EQ(r["partner"], partner[k]) << "cell " << k;
  }
}
}  // namespace

// `detect --region-seeds`: the regions are the seeds' geodesic Voronoi cells. With seeds in
// mirrored pairs (the hands' tips, the soles) and one on top of the head, the reflection pairs
// each hand's cell with the other's, the feet's likewise and the head's with itself; the labels
// are written beside the report, and a seed out of range is refused before anything is written.
TEST(RegionAsymmetry, DetectPairsTheVoronoiCellsOfMirroredSeeds) {
  HumanoidOptions options;
  options.stretch_left_arm = 1.3;
  const GeneratedShape shape = make_humanoid(options);
  const auto& V = shape.V;
  const std::vector<int>& mirror = shape.symmetries.at(1);
  int hand = 0, foot = 0, head = 0;
  for (int v = 0; v < V.rows(); ++v) {
    if (V(v, 0) > V(hand, 0)) hand = v;  // the right hand's tip (+x)
    if (V(v, 0) > 0 && V(v, 2) < V(foot, 2)) foot = v;  // the right foot's sole (z is up)
    if (V(v, 2) > V(head, 2)) head = v;
  }
  if (V(foot, 0) <= 0) foot = mirror[foot];
  const std::vector<int> seeds = {hand, mirror[hand], foot, mirror[foot], head};
  iotest::TempDir dir;
  const std::string off = dir.file("humanoid.off");
  write_mesh(off, shape.V, shape.F);
  write_index_file(dir.file("seeds.txt"), seeds);
  const iotest::CliRun run = iotest::run_cli(
      "detect " + off + " --out " + dir.file("d") + " -q --region-seeds " + dir.file("seeds.txt"), dir);
  ASSERT_EQ(run.code, 0) << run.err;
  const nlohmann::json report = nlohmann::json::parse(iotest::read_raw(dir.file("d/report.json")));
  EXPECT_EQ(report["region_seeds_file"], dir.file("seeds.txt"));
  ASSERT_EQ(report["region_labels"], "regions.txt");
  const std::vector<int> labels = read_index_file(dir.file("d/regions.txt"));
  ASSERT_EQ(labels.size(), static_cast<size_t>(V.rows()));
  for (int k = 0; k < 5; ++k) EXPECT_EQ(labels[seeds[k]], k);
  ASSERT_GE(report["symmetries"].size(), 2u);
  const nlohmann::json& regions = report["symmetries"][1]["regions"];
  ASSERT_EQ(regions.size(), 5u);
  expect_cell_partners(regions, {1, 0, 3, 2, 4});
  // The feet's cells are mirror images: ratio 1, each mapped into the other.
  EXPECT_NEAR(regions[2]["area_ratio"].get<double>(), 1.0, 0.1);
  EXPECT_GT(regions[2]["overlap"].get<double>(), 0.9);
  EXPECT_GT(regions[3]["overlap"].get<double>(), 0.9);
  // The hands' are not: a cell's edge lies halfway to the next seed, so the short arm's cell
  // reaches further into the torso and is the larger (measured ratio 1.58), and its image
  // spills out of the stretched arm's cell (overlap 0.50). The stretched arm's cell carries the
  // asymmetry: the largest mean of all cells (measured 0.0105, the others 0.0015-0.0032).
  EXPECT_GT(std::abs(std::log(regions[0]["area_ratio"].get<double>())), 0.2);
  EXPECT_LT(regions[0]["overlap"].get<double>(), 0.8);
  for (int k : {0, 2, 3, 4})
    EXPECT_GT(regions[1]["asymmetry_mean"].get<double>(), 2 * regions[k]["asymmetry_mean"].get<double>()) << "cell " << k;

  write_index_file(dir.file("bad.txt"), {0, static_cast<int>(V.rows())});
  const iotest::CliRun bad = iotest::run_cli(
      "detect " + off + " --out " + dir.file("e") + " -q --region-seeds " + dir.file("bad.txt"), dir);
  EXPECT_NE(bad.code, 0);
  EXPECT_NE(bad.err.find("bad.txt: vertex " + std::to_string(V.rows()) + " out of range"), std::string::npos)
      << bad.err;
  // SHREC'07-style lines ('vertexId x y z'), 1-based: the same cells.
  {
    std::ofstream shrec(dir.file("seeds.vts"));
    for (int v : seeds) shrec << v + 1 << " " << V(v, 0) << " " << V(v, 1) << " " << V(v, 2) << "\n";
  }
  const iotest::CliRun based = iotest::run_cli("detect " + off + " --out " + dir.file("g") + " -q --region-seeds " +
                                                   dir.file("seeds.vts") + " --region-seeds-base 1",
                                               dir);
  ASSERT_EQ(based.code, 0) << based.err;
  EXPECT_EQ(read_index_file(dir.file("g/regions.txt")), labels);
  EXPECT_FALSE(std::filesystem::exists(dir.file("e")));
  const iotest::CliRun both = iotest::run_cli("detect " + off + " --out " + dir.file("f") + " -q --region-seeds " +
                                                  dir.file("seeds.txt") + " --regions " + dir.file("d/regions.txt"),
                                              dir);
  EXPECT_NE(both.code, 0);
  EXPECT_FALSE(std::filesystem::exists(dir.file("f")));
}

// `detect --pair-seeds`: landmarks given on one side only (the right hand and foot) and on the
// midline (the head) are closed under the detected reflection: the hand and foot get their
// mirror seeds, the head none (its image lies within R of it), and the cells then pair as
// mirrored landmarks' do.
TEST(RegionAsymmetry, PairSeedsAddsTheMirrorImagesOfOneSidedLandmarks) {
  HumanoidOptions options;
  options.stretch_left_arm = 1.3;
  const GeneratedShape shape = make_humanoid(options);
  const auto& V = shape.V;
  int hand = 0, foot = 0, head = 0;
  for (int v = 0; v < V.rows(); ++v) {
    if (V(v, 0) > V(hand, 0)) hand = v;
    if (V(v, 0) > 0 && V(v, 2) < V(foot, 2)) foot = v;  // z is up
    if (V(v, 2) > V(head, 2)) head = v;
  }
  if (V(foot, 0) <= 0) foot = shape.symmetries.at(1)[foot];
  iotest::TempDir dir;
  const std::string off = dir.file("humanoid.off");
  write_mesh(off, shape.V, shape.F);
  write_index_file(dir.file("seeds.txt"), {hand, foot, head});
  const iotest::CliRun run = iotest::run_cli("detect " + off + " --out " + dir.file("d") + " -q --region-seeds " +
                                                 dir.file("seeds.txt") + " --pair-seeds",
                                             dir);
  ASSERT_EQ(run.code, 0) << run.err;
  const nlohmann::json report = nlohmann::json::parse(iotest::read_raw(dir.file("d/report.json")));
  EXPECT_EQ(report["region_seeds"]["given"], 3);
  EXPECT_EQ(report["region_seeds"]["used"], 5);
  const std::vector<int> used = read_index_file(dir.file("d/region_seeds.txt"));
  ASSERT_EQ(used.size(), 5u);
  EXPECT_EQ(std::vector<int>(used.begin(), used.begin() + 3), (std::vector<int>{hand, foot, head}));
  // The added seeds lie on the other side: the foot's at its template mirror, the hand's on the
  // stretched arm short of its tip (the reflection keeps geodesic distances).
  const std::vector<int>& mirror = shape.symmetries.at(1);
  EXPECT_LT(V(used[3], 0), 0);
  EXPECT_LT(V(used[4], 0), 0);
  EXPECT_LT((V.row(used[4]) - V.row(mirror[foot])).norm(), 0.1);
  const nlohmann::json& regions = report["symmetries"][1]["regions"];
  ASSERT_EQ(regions.size(), 5u);
  expect_cell_partners(regions, {3, 4, 2, 0, 1});
  // Placed by the reflection, the seeds' cells map into their partners almost whole (measured
  // 0.974-1.000; mirrored landmarks at both tips: 0.50 for the short hand), and the stretched
  // arm's cell, which holds the arm's extra length, is the larger of its pair (measured 1.172)
  // and carries the most asymmetry (0.0066, the others 0.0015-0.0032).
  for (int k = 0; k < 5; ++k) EXPECT_GT(regions[k]["overlap"].get<double>(), 0.95) << "cell " << k;
  EXPECT_NEAR(regions[1]["area_ratio"].get<double>(), 1.0, 0.1);  // the feet
  EXPECT_GT(regions[3]["area_ratio"].get<double>(), 1.1);
  for (int k : {0, 1, 2, 4})
    EXPECT_GT(regions[3]["asymmetry_mean"].get<double>(), 1.5 * regions[k]["asymmetry_mean"].get<double>()) << "cell " << k;

  const iotest::CliRun bad = iotest::run_cli("detect " + off + " --out " + dir.file("e") + " -q --pair-seeds", dir);
  EXPECT_NE(bad.code, 0);
  EXPECT_NE(bad.err.find("--pair-seeds needs --region-seeds"), std::string::npos) << bad.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("e")));
}

// seeds_closed_under with the pentapus's exact D5: one leg tip gives the five tips (a mirror
// through that leg keeps it, so its image merges), the given seed first; bad input is refused.
namespace {
// The vertex farthest from the z axis: on the pentapus, a leg's tip.
int farthest_from_the_axis(const MatrixV& V) {
  int tip = 0;
  for (int v = 0; v < V.rows(); ++v)
    if (V.row(v).head<2>().norm() > V.row(tip).head<2>().norm()) tip = v;
  return tip;
}
}  // namespace

TEST(RegionAsymmetry, SeedsClosedUnderTheGroupGiveOneSeedPerOrbitPoint) {
  const GeneratedShape shape = make_pentapus();
  const TriMesh mesh(shape.V, shape.F);
  const GeodesicSolver solver(mesh);
  const int tip = farthest_from_the_axis(shape.V);
  const double R = 0.05 * approximate_geodesic_diameter(solver);
  const std::vector<int> closed = seeds_closed_under(solver, {tip}, shape.symmetries, R);
  ASSERT_EQ(closed.size(), 5u);
  EXPECT_EQ(closed[0], tip);
  for (size_t a = 0; a < closed.size(); ++a) {
    EXPECT_NEAR(shape.V.row(closed[a]).head<2>().norm(), shape.V.row(tip).head<2>().norm(), 1e-6);
    for (size_t b = 0; b < a; ++b) EXPECT_GT(solver.distances_from({closed[a]})[closed[b]], R);
  }
  EXPECT_THROW(seeds_closed_under(solver, {-1}, shape.symmetries, R), InvalidInput);
  EXPECT_THROW(seeds_closed_under(solver, {tip}, {std::vector<int>(3, 0)}, R), InvalidInput);
}

// paired_regions is detect's region report as one call: on the pentapus's exact D5, one leg
// tip's closed seeds give five leg cells that every rotation and reflection permutes.
TEST(RegionAsymmetry, PairedRegionsPermuteTheLegCellsUnderTheExactGroup) {
  const GeneratedShape shape = make_pentapus();
  const TriMesh mesh(shape.V, shape.F);
  const GeodesicSolver solver(mesh);
  const int tip = farthest_from_the_axis(shape.V);
  SymmetryResult r;
  for (const auto& map : shape.symmetries) {
    Symmetry s;
    s.map = map;
    r.symmetries.push_back(s);
  }
  r.covering_radius = 0.05 * approximate_geodesic_diameter(solver);
  PairedRegionsOptions o;
  o.seeds = {tip};
  o.pair_seeds = true;
  const PairedRegions p = paired_regions(solver, r, o);
  ASSERT_EQ(p.seeds.size(), 5u);
  EXPECT_EQ(p.seeds, seeds_closed_under(solver, {tip}, shape.symmetries, r.covering_radius));
  EXPECT_EQ(p.labels, geodesic_voronoi_labels(solver, p.seeds));
  ASSERT_EQ(p.pairs.size(), shape.symmetries.size());
  EXPECT_TRUE(p.pairs[0].empty());
  for (size_t k = 1; k < p.pairs.size(); ++k) {
    ASSERT_EQ(p.pairs[k].size(), 5u) << "symmetry " << k;
    for (const RegionPair& q : p.pairs[k]) {
      const int image_of_seed = shape.symmetries[k][p.seeds[q.label]];
      EXPECT_EQ(q.partner, p.labels[image_of_seed]) << "symmetry " << k << ", cell " << q.label;
      EXPECT_GT(q.overlap, 0.95) << "symmetry " << k << ", cell " << q.label;
      EXPECT_NEAR(q.area_ratio, 1.0, 0.05) << "symmetry " << k << ", cell " << q.label;
    }
  }
  // Given labels are reported as region_asymmetry reports them.
  PairedRegionsOptions by_labels;
  by_labels.labels = p.labels;
  const PairedRegions q = paired_regions(solver, r, by_labels);
  EXPECT_TRUE(q.seeds.empty());
  const std::vector<RegionPair> direct = region_asymmetry(mesh, shape.symmetries[3], p.labels);
  ASSERT_EQ(q.pairs[3].size(), direct.size());
  for (size_t i = 0; i < direct.size(); ++i) {
    EXPECT_EQ(q.pairs[3][i].partner, direct[i].partner);
    EXPECT_DOUBLE_EQ(q.pairs[3][i].overlap, direct[i].overlap);
  }
  // Both sources, neither, pairing without seeds and labels that do not fit are refused.
  PairedRegionsOptions both = o;
  both.labels = p.labels;
  EXPECT_THROW(paired_regions(solver, r, both), InvalidInput);
  EXPECT_THROW(paired_regions(solver, r, PairedRegionsOptions{}), InvalidInput);
  PairedRegionsOptions pair_labels = by_labels;
  pair_labels.pair_seeds = true;
  EXPECT_THROW(paired_regions(solver, r, pair_labels), InvalidInput);
  PairedRegionsOptions short_labels;
  short_labels.labels = std::vector<int>(10, 0);
  EXPECT_THROW(paired_regions(solver, r, short_labels), InvalidInput);
}
