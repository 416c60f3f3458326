// SPDX-License-Identifier: MPL-2.0
// Guided detection (SymmetryOptions::guide, detect --pairs): landmark pairs a symmetry must
// respect, on generated shapes with exact symmetries and on real data.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <nlohmann/json.hpp>

#include "io_test_helpers.hpp"
#include "isosym/baselines.hpp"
#include "isosym/eval.hpp"
#include "isosym/io.hpp"
#include "isosym/shapes.hpp"
#include "test_support.hpp"

using namespace isosym;
using namespace isosym::test;
using iotest::CliRun;
using iotest::run_cli;
using iotest::TempDir;
using iotest::write_raw;

namespace {

using Pairs = std::vector<std::array<int, 2>>;

// Geodesic distance between vertices a and b, as a fraction of the diameter.
double apart(const GeodesicSolver& solver, int a, int b, double diameter) {
  return solver.distances_from({b})[a] / diameter;
}

// Mean over the vertices of the geodesic distance between two maps' images, / diameter.
double maps_apart(const GeodesicSolver& solver, const std::vector<int>& f, const std::vector<int>& g,
                  double diameter) {
  const MatrixXfR D = solver.distance_matrix(g);  // row v: distances from g[v]
  double sum = 0;
  for (size_t v = 0; v < f.size(); ++v) sum += D(v, f[v]);
  return sum / f.size() / diameter;
}

// The pentapus's tip on the +x leg and the exact symmetries of the generator.
int tip_on_x_axis(const GeneratedShape& shape) {
  Eigen::Index tip = 0;
  shape.V.col(0).maxCoeff(&tip);
  return static_cast<int>(tip);
}

}  // namespace

TEST(Guide, ConstraintsChecksAndTransfer) {
  SymmetryGuide g;
  g.pairs = {{1, 2}, {3, 3}};
  EXPECT_EQ(guide_constraints(g), (Pairs{{1, 2}, {2, 1}, {3, 3}}));
  g.exchange = false;
  EXPECT_EQ(guide_constraints(g), (Pairs{{1, 2}, {3, 3}}));
  EXPECT_NO_THROW(check_symmetry_guide(g, 4));
  EXPECT_THROW(check_symmetry_guide(g, 3), InvalidInput);
  g.pairs = {{-1, 2}};
  EXPECT_THROW(check_symmetry_guide(g, 4), InvalidInput);
  g.pairs = {{0, 1}};
  g.tolerance = 0;
  EXPECT_THROW(check_symmetry_guide(g, 4), InvalidInput);

  // Carried to a copy whose vertices are in another order: each to the vertex at its place.
  const TriMesh grid(grid_vertices(4, 4, 1, 1), grid_faces(4, 4));
  const int n = grid.num_vertices();
  MatrixV reversed(n, 3);
  MatrixF faces = grid.F();
  for (int v = 0; v < n; ++v) reversed.row(n - 1 - v) = grid.V().row(v);
  for (int f = 0; f < faces.rows(); ++f)
    for (int k = 0; k < 3; ++k) faces(f, k) = n - 1 - faces(f, k);
  SymmetryGuide h;
  h.pairs = {{0, 7}, {7, 7}};
  EXPECT_EQ(guide_on(h, grid, TriMesh(reversed, faces)).pairs, (Pairs{{n - 1, n - 8}, {n - 8, n - 8}}));

  // Errors per constraint: under the identity, how far apart each pair is; (7, 7) none.
  const GeodesicSolver solver(grid);
  std::vector<int> identity(n), flipped(n);
  std::iota(identity.begin(), identity.end(), 0);
  for (int v = 0; v < n; ++v) flipped[v] = n - 1 - v;  // the half turn of the square grid
  const auto errors = guide_errors(solver, h, {identity, flipped});
  ASSERT_EQ(errors.size(), 2u);
  ASSERT_EQ(errors[0].size(), 3u);  // (0, 7), (7, 0), (7, 7)
  EXPECT_NEAR(errors[0][0], solver.distances_from({7})[0], 1e-6);
  EXPECT_NEAR(errors[0][1], errors[0][0], 1e-6);
  EXPECT_EQ(errors[0][2], 0);
  EXPECT_NEAR(errors[1][0], solver.distances_from({7})[n - 1], 1e-6);
  EXPECT_THROW(guide_errors(solver, h, {std::vector<int>(n, n)}), InvalidInput);
  EXPECT_THROW(guide_errors(solver, h, {std::vector<int>(3, 0)}), InvalidInput);
}

TEST(Guide, ReadsVertexPairsAndRefusesBadLines) {
  TempDir dir;
  EXPECT_EQ(read_vertex_pairs(write_raw(dir.file("p.txt"), "# left right\n1 2\n\n  3 3 \n"), 4),
            (Pairs{{1, 2}, {3, 3}}));
  EXPECT_EQ(read_vertex_pairs(write_raw(dir.file("b.txt"), "1 2\n4 3\n"), 4, 1), (Pairs{{0, 1}, {3, 2}}));
  const auto refused = [&](const std::string& text, const std::string& says) {
    const std::string path = write_raw(dir.file("bad.txt"), text);
    try {
      read_vertex_pairs(path, 4);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const InvalidInput& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("bad.txt"), std::string::npos) << what;
      EXPECT_NE(what.find(says), std::string::npos) << what;
      EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    }
  };
  refused("1 2 3\n", "got 3 fields (line 1)");
  refused("1 2\n5\n", "got 1 fields (line 2)");
  refused("1 x\n", "not a vertex id: 'x'");
  refused("1 4\n", "vertex 4 out of range [0, 4)");
  refused("\n# none\n", "no pairs");
  EXPECT_THROW(read_vertex_pairs(dir.file("missing.txt"), 4), IOError);
}

// The pentapus (D5): its +x tip and the next tip round. Exchanged, they single out the one
// reflection between them; sent onward (forward), also the turn by 72 degrees, which sends
// the tip there too: two maps that form no group ("incomplete"), the turn's order read from
// its powers. Each kept map is the generator's exact symmetry.
TEST(GuidedDetection, PentapusTipsPickTheReflectionBetweenThemOrAlsoTheTurn) {
  const GeneratedShape shape = make_pentapus();
  const TriMesh mesh(shape.V, shape.F);
  const GeodesicSolver solver(mesh);
  const int tip = tip_on_x_axis(shape);
  const std::vector<int>& turn = shape.symmetries[1];  // by 2 pi / 5
  const int next = turn[tip];
  const std::vector<int>* between = nullptr;  // the exact reflection exchanging the two tips
  for (const auto& p : shape.symmetries)
    if (p[tip] == next && p[next] == tip) between = &p;
  ASSERT_NE(between, nullptr);

  MethodOptions options;
  options.isosym.guide.pairs = {{tip, next}};
  const SymmetryResult r = detect_symmetries_with("isosym", mesh, options);
  std::printf("exchanged: %s, %zu symmetries\n", r.group.name.c_str(), r.symmetries.size());
  ASSERT_EQ(r.symmetries.size(), 2u);
  EXPECT_EQ(r.group.name, "C2");
  const Symmetry& s = r.symmetries[1];
  EXPECT_EQ(s.kind, "reflection");
  EXPECT_LE(s.guide_error_max, 0.05 * r.diameter);
  EXPECT_NEAR(s.guide_error_max / r.diameter,
              std::max(apart(solver, s.map[tip], next, r.diameter), apart(solver, s.map[next], tip, r.diameter)), 1e-5);
  EXPECT_LT(maps_apart(solver, s.map, *between, r.diameter), 0.005);
  // The identity's error is how far apart the pair is.
  EXPECT_NEAR(r.symmetries[0].guide_error_max / r.diameter, apart(solver, tip, next, r.diameter), 1e-5);

  options.isosym.guide.exchange = false;
  const SymmetryResult f = detect_symmetries_with("isosym", mesh, options);
  std::printf("forward: %s, %zu symmetries\n", f.group.name.c_str(), f.symmetries.size());
  ASSERT_EQ(f.symmetries.size(), 3u);
  EXPECT_EQ(f.group.name, "incomplete");
  int turns = 0, reflections = 0;
  for (size_t k = 1; k < f.symmetries.size(); ++k) {
    const Symmetry& g = f.symmetries[k];
    EXPECT_LE(apart(solver, g.map[tip], next, f.diameter), 0.05) << k;
    const std::vector<int>& exact = g.orientation_reversing ? *between : turn;
    EXPECT_LT(maps_apart(solver, g.map, exact, f.diameter), 0.005) << k;
    // Its powers are not kept (they send the tip elsewhere), so the order comes from them.
    EXPECT_EQ(g.order, g.orientation_reversing ? 2 : 5) << k;
    (g.orientation_reversing ? reflections : turns) += 1;
  }
  EXPECT_EQ(turns, 1);
  EXPECT_EQ(reflections, 1);
}

// SHREC'07 table 143 (C2xC2 as detected unguided): its corner landmarks 0 and 1 exchanged
// single out the reflection that swaps them, which keeps the edge midpoints 14 and 16 (on its
// plane) and swaps 15 and 17.
TEST(GuidedDetectionRealData, TableCornersExchangedPickTheirReflection) {
  ISOSYM_REQUIRE_SHARED(shrec07(143));
  const TriMesh mesh = read_mesh(shrec07(143));
  const GeodesicSolver solver(mesh);
  const LandmarkOrbits orbits = shrec07_orbits(143, 8, mesh.num_vertices());
  MethodOptions options;
  options.isosym.guide.pairs = {{orbits.landmarks[0], orbits.landmarks[1]}};
  const SymmetryResult r = detect_symmetries_with("isosym", mesh, options);
  ASSERT_EQ(r.symmetries.size(), 2u) << r.group.name;
  const Symmetry& s = r.symmetries[1];
  std::printf("table 143 guided: %s, mean distortion %.4f, guide error %.4f of the diameter\n", s.kind.c_str(),
              s.distortion_mean / r.diameter, s.guide_error_max / r.diameter);
  EXPECT_EQ(s.kind, "reflection");
  EXPECT_LE(s.guide_error_max, 0.05 * r.diameter);
  const LandmarkCheck c = check_landmark_orbits(solver, s.map, orbits);
  EXPECT_TRUE(c.maps_orbits && c.permutes);
  const std::vector<int> expected_images = {1, 0, 3, 2};
  for (int l = 0; l < 4; ++l) EXPECT_EQ(c.image_landmark[l], expected_images[l]) << "corner " << l;
  EXPECT_EQ(c.image_landmark[14], 14);
  EXPECT_EQ(c.image_landmark[16], 16);
  EXPECT_EQ(c.image_landmark[15], 17);
}

// TOSCA michael0: five of its ground-truth pairs as the guide give the reflection at the
// unguided accuracy, also through a simplified copy (the guide carried to it); a pair no
// symmetry exchanges (a point and another point's partner) leaves the identity and says so.
TEST(GuidedDetectionRealData, ToscaGroundTruthPairsGuideTheReflectionAWrongPairFindsNothing) {
  const std::string path = tosca("michael0");
  ISOSYM_REQUIRE_SHARED(path);
  const TriMesh mesh = read_mesh(path);
  const std::string corres = shared_data("tosca_r_bcicp/Dataset/TOSCA_Isometric/vtx_5k/corres/");
  const GroundTruthPairs gt =
      read_ground_truth_pairs(corres + "michael0.vts", corres + "michael0.sym.vts", mesh.num_vertices());
  const GeodesicSolver solver(mesh);
  MethodOptions options;
  for (size_t k = 0; k < gt.src.size() && options.isosym.guide.pairs.size() < 5; k += 1000)
    options.isosym.guide.pairs.push_back({gt.src[k], gt.dst[k]});
  for (const int copy : {0, 2500}) {
    MethodOptions o = options;
    if (copy > 0) {
      o.simplify_above = 3000;
      o.simplified_vertices = copy;
    }
    const SymmetryResult r = detect_symmetries_with("isosym", mesh, o);
    ASSERT_EQ(r.symmetries.size(), 2u) << r.group.name;
    const double d_c = evaluate_map(solver, r.symmetries[1].map, gt, r.diameter).d_c;
    std::printf("michael0 guided%s: d_C %.4f, guide error %.4f of the diameter\n",
                copy > 0 ? " on a 2500-vertex copy" : "", d_c, r.symmetries[1].guide_error_max / r.diameter);
    EXPECT_EQ(r.detected_on_vertices, copy);
    EXPECT_LE(d_c, 0.009);
    EXPECT_LE(r.symmetries[1].guide_error_max, 0.05 * r.diameter);
  }

  options.isosym.guide.pairs = {{gt.src[0], gt.dst[2000]}};
  ASSERT_GT(apart(solver, gt.dst[0], gt.dst[2000], 1.0), 0.2 * apart(solver, gt.src[0], gt.dst[0], 1.0));
  const SymmetryResult none = detect_symmetries_with("isosym", mesh, options);
  EXPECT_EQ(none.symmetries.size(), 1u);
  EXPECT_EQ(none.group.name, "C1");
  ASSERT_FALSE(none.warnings.empty());
  EXPECT_NE(none.warnings.back().find("no symmetry respects the guide (1 pair,"), std::string::npos)
      << none.warnings.back();
}

// A baseline never sees the guide: what it finds is measured against it and dropped if it misses.
TEST(GuidedDetection, BaselineMapsThatMissTheGuideAreDropped) {
  const GeneratedShape shape = make_humanoid();
  const TriMesh mesh(shape.V, shape.F);
  Eigen::Index hand = 0, foot = 0;
  shape.V.col(0).maxCoeff(&hand);  // the +x hand
  shape.V.col(2).minCoeff(&foot);  // z is up
  MethodOptions options;
  const SymmetryResult free = detect_symmetries_with("ovsjanikov", mesh, options);
  ASSERT_GE(free.symmetries.size(), 2u);
  options.isosym.guide.pairs = {{static_cast<int>(hand), static_cast<int>(foot)}};
  const SymmetryResult r = detect_symmetries_with("ovsjanikov", mesh, options);
  EXPECT_EQ(r.symmetries.size(), 1u);
  int dropped = 0;
  for (const std::string& w : r.warnings) dropped += w.find("and was dropped") != std::string::npos;
  EXPECT_EQ(dropped, static_cast<int>(free.symmetries.size()) - 1);
  options.isosym.guide.pairs = {{static_cast<int>(hand), shape.symmetries[1][hand]}};
  const SymmetryResult kept = detect_symmetries_with("ovsjanikov", mesh, options);
  ASSERT_EQ(kept.symmetries.size(), 2u);
  EXPECT_LE(kept.symmetries[1].guide_error_max, 0.05 * kept.diameter);
}

TEST(DetectCli, PairsGuideTheSearchAndBadPairFilesAreRefused) {
  if (std::string(ISOSYM_CLI_PATH).empty()) GTEST_SKIP() << "CLI not built";
  TempDir dir;
  const GeneratedShape shape = make_humanoid();
  const std::string off = dir.file("h.off");
  write_mesh(off, shape.V, shape.F);
  Eigen::Index hand = 0;
  shape.V.col(0).maxCoeff(&hand);
  const int partner = shape.symmetries[1][hand];
  // 1-based, as TOSCA's files are.
  const std::string pairs = write_raw(dir.file("pairs.txt"), "# hand\n" + std::to_string(hand + 1) + " " +
                                                                 std::to_string(partner + 1) + "\n");
  const CliRun run = run_cli("detect " + off + " --out " + dir.file("d") + " -q --pairs " + pairs + " --pairs-base 1", dir);
  ASSERT_EQ(run.code, 0) << run.err;
  const nlohmann::json report = nlohmann::json::parse(iotest::read_raw(dir.file("d/report.json")));
  const nlohmann::json& guide = report["parameters"]["guide"];
  EXPECT_EQ(guide["file"], pairs);
  EXPECT_EQ(guide["pairs"], 1);
  EXPECT_EQ(guide["exchange"], true);
  EXPECT_EQ(guide["tolerance_over_diameter"], 0.05);
  ASSERT_EQ(report["symmetries"].size(), 2u);
  EXPECT_GT(report["symmetries"][0]["guide_error_max"].get<double>(), 0.3);  // the hands lie far apart
  EXPECT_LE(report["symmetries"][1]["guide_error_max"].get<double>(), 0.05);
  EXPECT_NEAR(report["symmetries"][1]["guide_error_max_raw"].get<double>(),
              report["symmetries"][1]["guide_error_max"].get<double>() * report["mesh"]["diameter"].get<double>(), 1e-9);
  // Where the symmetry puts each guide point: the hand onto its partner, and back.
  const nlohmann::json& points = report["symmetries"][1]["guide_points"];
  ASSERT_EQ(points.size(), 2u);
  EXPECT_EQ(points[0]["source"], hand);
  EXPECT_EQ(points[0]["target"], partner);
  EXPECT_EQ(points[1]["source"], partner);
  for (const auto& p : points) {
    EXPECT_LE(p["error_over_diameter"].get<double>(), 0.05);
    const int image = p["image"].get<int>();
    for (int c = 0; c < 3; ++c) EXPECT_EQ(p["image_position"][c].get<double>(), shape.V(image, c));
  }
  // Unguided, report.json says so.
  ASSERT_EQ(run_cli("detect " + off + " --out " + dir.file("u") + " -q", dir).code, 0);
  const nlohmann::json plain = nlohmann::json::parse(iotest::read_raw(dir.file("u/report.json")));
  EXPECT_TRUE(plain["parameters"]["guide"].is_null());
  EXPECT_FALSE(plain["symmetries"][1].contains("guide_error_max"));
  EXPECT_FALSE(plain["symmetries"][1].contains("guide_points"));

  const auto refused = [&](const std::string& args, const std::string& says) {
    const CliRun bad = run_cli("detect " + off + " --out " + dir.file("e") + " -q " + args, dir);
    EXPECT_NE(bad.code, 0) << args;
    EXPECT_NE(bad.err.find(says), std::string::npos) << bad.err;
    EXPECT_LE(std::count(bad.err.begin(), bad.err.end(), '\n'), 1) << bad.err;
    EXPECT_FALSE(std::filesystem::exists(dir.file("e/report.json"))) << args;
  };
  refused("--pairs " + write_raw(dir.file("three.txt"), "1 2 3\n"), "three.txt: expected a pair of vertex ids");
  refused("--pairs " + write_raw(dir.file("far.txt"), "1 99999\n"), "far.txt: vertex 99999 out of range");
  refused("--pairs " + pairs + " --pairs-tolerance 0", "--pairs-tolerance");
}
