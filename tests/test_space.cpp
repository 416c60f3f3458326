// SPDX-License-Identifier: MPL-2.0
// Symmetry space (paper Sec. 3, 7.3): clusters of the generated shapes with known groups, the
// closed curve of a continuous family, and the HTML report writer.
#include "isosym/io.hpp"
#include "isosym/report.hpp"
#include "isosym/shapes.hpp"
#include "isosym/space.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <set>
#include <sstream>

namespace isosym {
namespace {

namespace fs = std::filesystem;

TriMesh mesh_of(const GeneratedShape& s) { return TriMesh(s.V, s.F); }

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Every known symmetry lands in its own cluster, and there is no other cluster.
void expect_one_cluster_per_symmetry(const SymmetrySpace& s, size_t group_order) {
  EXPECT_EQ(s.clusters.size(), group_order);
  EXPECT_EQ(s.symmetry_clusters, int(group_order));
  std::set<int> clusters_of_symmetries;
  for (const auto& p : s.points)
    if (p.source == "symmetry") clusters_of_symmetries.insert(p.cluster);
  EXPECT_EQ(clusters_of_symmetries.size(), group_order);
  EXPECT_EQ(clusters_of_symmetries.count(-1), 0u);
}

TEST(Space, MapDistanceIsAMetricOnSampleTuples) {
  Eigen::MatrixXd D(3, 3);
  D << 0, 1, 2, 1, 0, 1.5, 2, 1.5, 0;
  const std::vector<int> f{0, 1, 2}, g{1, 0, 2}, h{2, 1, 0};
  EXPECT_DOUBLE_EQ(map_distance(f, f, D), 0);
  EXPECT_DOUBLE_EQ(map_distance(f, g, D), 1);
  EXPECT_DOUBLE_EQ(map_distance(f, g, D, true), 2.0 / 3);
  EXPECT_DOUBLE_EQ(map_distance(f, h, D), map_distance(h, f, D));
  EXPECT_LE(map_distance(f, h, D), map_distance(f, g, D) + map_distance(g, h, D));
}

TEST(Space, SingleLinkageChainsAndSkipsInactive) {
  // 0 - 1 - 2 chained at radius 1, 3 far, 4 inactive.
  Eigen::MatrixXd d(5, 5);
  d << 0, 1, 2, 9, 1,  //
      1, 0, 1, 9, 1,   //
      2, 1, 0, 9, 1,   //
      9, 9, 9, 0, 9,   //
      1, 1, 1, 9, 0;
  const auto labels = single_linkage(d, {1, 1, 1, 1, 0}, 1.0);
  EXPECT_EQ(labels, (std::vector<int>{0, 0, 0, 1, -1}));
}

TEST(Space, ClosedCurveCheckTellsACircleFromALine) {
  const int n = 24;
  Eigen::MatrixXd circle(n, 2), line(n, 2), dc(n, n), dl(n, n);
  for (int i = 0; i < n; ++i) {
    circle.row(i) << std::cos(2 * M_PI * i / n), std::sin(2 * M_PI * i / n);
    line.row(i) << i, 0.01 * (i % 2);
  }
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      dc(i, j) = (circle.row(i) - circle.row(j)).norm();
      dl(i, j) = (line.row(i) - line.row(j)).norm();
    }
  EXPECT_TRUE(is_closed_curve(circle, dc));
  EXPECT_FALSE(is_closed_curve(line, dl));
  // A circle in the plane whose metric says the points come in another order is no curve of
  // d-neighbours: every step of point i = 7k mod 24 is long.
  Eigen::MatrixXd shuffled(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) shuffled(i, j) = dc((7 * i) % n, (7 * j) % n);
  EXPECT_FALSE(is_closed_curve(circle, shuffled));
  // Points 3 and 5 swapped in the metric: two long steps (2 -> 3 and 5 -> 6), more than 5%
  // of 24, tolerated only when a fifth of the steps may be long.
  Eigen::MatrixXd swapped = dc;
  for (int j = 0; j < n; ++j) std::swap(swapped(3, j), swapped(5, j));
  for (int i = 0; i < n; ++i) std::swap(swapped(i, 3), swapped(i, 5));
  EXPECT_FALSE(is_closed_curve(circle, swapped));
  EXPECT_TRUE(is_closed_curve(circle, swapped, 1.0, 0.5, 0.2));
}

TEST(Space, PentapusGivesTenClusters) {
  const GeneratedShape shape = make_pentapus();
  ASSERT_EQ(shape.symmetries.size(), 10u);
  SymmetrySpaceOptions o;
  o.epsilon_sweep = {0, 1, 3, 8};
  const SymmetrySpace s = symmetry_space(mesh_of(shape), shape.symmetries, o);
  expect_one_cluster_per_symmetry(s, 10);
  EXPECT_GE(s.points.size(), 100u);
  EXPECT_EQ(s.X.rows(), int(s.points.size()));
  EXPECT_EQ(s.X.cols(), 2);
  EXPECT_LT(s.normalized_stress, 0.3);
  // Fig. 14: ε = 0 keeps the identity alone; at 3 R the ten symmetries.
  ASSERT_EQ(s.sweep.size(), 4u);
  EXPECT_EQ(s.sweep[0].clusters, 1);
  EXPECT_EQ(s.sweep[2].clusters, 10);
  EXPECT_GE(s.sweep[3].points, s.sweep[2].points);
}

TEST(Space, BentSquareGivesEightClusters) {
  const GeneratedShape shape = make_bent_square();
  ASSERT_EQ(shape.symmetries.size(), 8u);
  const SymmetrySpace s = symmetry_space(mesh_of(shape), shape.symmetries);
  expect_one_cluster_per_symmetry(s, 8);
}

TEST(Space, DeterministicAndThreeDimensional) {
  const GeneratedShape shape = make_bent_square();
  SymmetrySpaceOptions o;
  o.dim = 3;
  o.max_candidates = 120;
  const SymmetrySpace a = symmetry_space(mesh_of(shape), shape.symmetries, o);
  const SymmetrySpace b = symmetry_space(mesh_of(shape), shape.symmetries, o);
  EXPECT_EQ(a.X.cols(), 3);
  EXPECT_LE(a.points.size(), 120u);
  ASSERT_EQ(a.points.size(), b.points.size());
  EXPECT_EQ((a.X - b.X).cwiseAbs().maxCoeff(), 0.0);
}

TEST(Space, TorusRotationsEmbedAsAClosedCurve) {
  // Torus of revolution about z: the rotations form a continuous family (paper Fig. 16 shows
  // the knot's slides the same way). The rotations among the sampled maps are recognised from
  // the sample positions: every sample turns by the same angle about z at the same height.
  const GeneratedShape shape = make_torus();
  const TriMesh mesh = mesh_of(shape);
  const SymmetrySpace s = symmetry_space(mesh, {});
  const auto wrap = [](double a) { return std::remainder(a, 2 * M_PI); };
  std::vector<int> family;
  std::vector<double> angles;
  for (size_t k = 0; k < s.points.size(); ++k) {
    const auto& img = s.points[k].images;
    double cs = 0, sn = 0;
    std::vector<double> shift(img.size());
    for (size_t i = 0; i < img.size(); ++i) {
      const Eigen::RowVector3d a = mesh.V().row(s.samples[i]), b = mesh.V().row(s.samples[img[i]]);
      shift[i] = wrap(std::atan2(b.y(), b.x()) - std::atan2(a.y(), a.x()));
      cs += std::cos(shift[i]);
      sn += std::sin(shift[i]);
    }
    const double c = std::atan2(sn, cs);
    double residual = 0, dz = 0;
    for (size_t i = 0; i < img.size(); ++i) {
      residual += std::abs(wrap(shift[i] - c)) / img.size();
      dz += std::abs(mesh.V()(s.samples[img[i]], 2) - mesh.V()(s.samples[i], 2)) / img.size();
    }
    if (residual < 0.2 && dz < s.covering_radius) {
      family.push_back(int(k));
      angles.push_back(c);
    }
  }
  ASSERT_GE(family.size(), 12u);
  // The sampled rotations go all the way round...
  std::sort(angles.begin(), angles.end());
  double gap = angles.front() + 2 * M_PI - angles.back();
  for (size_t i = 1; i < angles.size(); ++i) gap = std::max(gap, angles[i] - angles[i - 1]);
  EXPECT_LT(gap, 1.0);
  // ...and their d_Π embeds as a closed curve: the angular order around the centroid is a
  // cycle of d_Π neighbours.
  Eigen::MatrixXd d(family.size(), family.size());
  for (size_t i = 0; i < family.size(); ++i) {
    for (size_t j = 0; j < family.size(); ++j) d(i, j) = s.d_max(family[i], family[j]);
  }
  SmacofOptions so;
  so.dim = 2;
  EXPECT_TRUE(is_closed_curve(smacof(d, so).X, d));
}

TEST(Space, RejectsBadInput) {
  const GeneratedShape shape = make_bent_square();
  std::vector<std::vector<int>> bad{std::vector<int>(3, 0)};
  EXPECT_THROW(symmetry_space(mesh_of(shape), bad), InvalidInput);
  SymmetrySpaceOptions o;
  o.dim = 4;
  EXPECT_THROW(symmetry_space(mesh_of(shape), shape.symmetries, o), InvalidInput);
}

TEST(Space, CliReadsADetectReportAndWritesJsonCsvAndPage) {
  const std::string cli = ISOSYM_CLI_PATH;
  if (cli.empty()) GTEST_SKIP() << "CLI not built";
  const GeneratedShape shape = make_bent_square();
  const fs::path dir = fs::temp_directory_path() / "isosym_space_cli_test";
  fs::remove_all(dir);
  fs::create_directories(dir / "maps");
  const std::string mesh = (dir / "square.off").string();
  write_mesh(mesh, shape.V, shape.F);
  // A detect-like report with the generator's exact symmetries, so no detection runs.
  std::ostringstream r;
  r << R"({"mesh": {"vertices": )" << shape.V.rows() << R"(}, "symmetries": [)";
  for (size_t k = 0; k < shape.symmetries.size(); ++k) {
    write_index_file((dir / "maps" / ("map_" + std::to_string(k) + ".txt")).string(), shape.symmetries[k]);
    r << (k ? ", " : "") << R"({"kind": ")" << (k ? "other" : "identity") << R"(", "order": 2, "map": "maps/map_)"
      << k << R"(.txt"})";
  }
  r << "]}";
  write_text_file((dir / "report.json").string(), r.str());
  const std::string cmd = cli + " space " + mesh + " --out " + dir.string() +
                          " --epsilon-sweep --report -q > " + (dir / "out.json").string() + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << slurp(dir / "out.json");
  const std::string json = slurp(dir / "space.json");
  EXPECT_NE(json.find("\"epsilon_sweep\""), std::string::npos);
  EXPECT_NE(json.find("\"symmetry_clusters\": 8"), std::string::npos) << slurp(dir / "out.json");
  const std::string csv = slurp(dir / "space.csv");
  EXPECT_EQ(csv.rfind("index,x,y,distortion_max,distortion_mean,cluster,symmetry,source\n", 0), 0u);
  EXPECT_GT(std::count(csv.begin(), csv.end(), '\n'), 100);
  EXPECT_TRUE(fs::is_regular_file(dir / "index.html"));
  EXPECT_NE(json.find("\"detected_on_vertices\": 0"), std::string::npos);
  // Forced onto a simplified copy: the report's maps are carried onto it, and the space still
  // holds the eight symmetries.
  const std::string on_copy = cli + " space " + mesh + " --out " + dir.string() +
                              " --simplify-above 1000 --simplified-vertices 1000 -q > " +
                              (dir / "out.json").string() + " 2>&1";
  ASSERT_EQ(std::system(on_copy.c_str()), 0) << slurp(dir / "out.json");
  const std::string copy_json = slurp(dir / "space.json");
  EXPECT_NE(copy_json.find("\"symmetry_clusters\": 8"), std::string::npos) << slurp(dir / "out.json");
  EXPECT_EQ(copy_json.find("\"detected_on_vertices\": 0"), std::string::npos);
  fs::remove_all(dir);
}

// `isosym space DIR/file --out DIR -q EXTRA`, with `mesh_text` written to DIR/file: expects
// exit 0 and returns DIR/space.json.
nlohmann::json run_space_cli(const std::string& cli, const fs::path& dir, const std::string& file,
                             const std::string& mesh_text, const std::string& extra = "") {
  const std::string mesh = (dir / file).string();
  fs::create_directories(dir);
  write_text_file(mesh, mesh_text);
  const std::string cmd =
      cli + " space " + mesh + " --out " + dir.string() + " -q " + extra + " > " + (dir / "out.json").string() + " 2>&1";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << slurp(dir / "out.json");
  return nlohmann::json::parse(slurp(dir / "space.json"));
}

// A coarse mesh is explored on a subdivided copy: the 4-vertex tetrahedron with one corner's
// three edges alike shows the six elements of D3 as clusters (one, the identity, on itself).
TEST(Space, CliExploresACoarseMeshOnASubdividedCopy) {
  const std::string cli = ISOSYM_CLI_PATH;
  if (cli.empty()) GTEST_SKIP() << "CLI not built";
  const fs::path dir = fs::temp_directory_path() / "isosym_space_coarse_test";
  fs::remove_all(dir);
  const nlohmann::json on_copy = run_space_cli(cli, dir, "tet.off", test::kTetrahedronOff);
  EXPECT_GE(on_copy["parameters"]["detected_on_vertices"].get<int>(), 500);
  EXPECT_EQ(on_copy["known_symmetries"]["count"], 6);
  EXPECT_EQ(on_copy["symmetry_clusters"], 6);
  const nlohmann::json itself = run_space_cli(cli, dir, "tet.off", test::kTetrahedronOff, "--subdivide-below 0");
  EXPECT_EQ(itself["parameters"]["detected_on_vertices"], 0);
  EXPECT_EQ(itself["known_symmetries"]["count"], 1);
  fs::remove_all(dir);
}

// With no detect report, space detects as `isosym detect` does by default: the cube's 48
// symmetries, where the search alone stops at max_symmetries (32).
TEST(Space, CliOwnDetectionFindsTheWholeGroupOfTheCube) {
  const std::string cli = ISOSYM_CLI_PATH;
  if (cli.empty()) GTEST_SKIP() << "CLI not built";
  const fs::path dir = fs::temp_directory_path() / "isosym_space_cube_test";
  fs::remove_all(dir);
  const nlohmann::json space =
      run_space_cli(cli, dir, "cube.off",
                    "OFF\n8 12 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n1 0 1\n1 1 1\n0 1 1\n"
                    "3 0 2 1\n3 0 3 2\n3 4 5 6\n3 4 6 7\n3 0 1 5\n3 0 5 4\n"
                    "3 1 2 6\n3 1 6 5\n3 2 3 7\n3 2 7 6\n3 3 0 4\n3 3 4 7\n");
  EXPECT_EQ(space["known_symmetries"]["count"], 48);
  EXPECT_EQ(space["symmetry_clusters"], 48);
  fs::remove_all(dir);
}

TEST(Report, Base64MatchesRfc4648) {
  EXPECT_EQ(base64_encode("", 0), "");
  EXPECT_EQ(base64_encode("f", 1), "Zg==");
  EXPECT_EQ(base64_encode("fo", 2), "Zm8=");
  EXPECT_EQ(base64_encode("foo", 3), "Zm9v");
  EXPECT_EQ(base64_encode("foobar", 6), "Zm9vYmFy");
}

// A hand-made result folder: a detect-like report.json with two maps and a partial.json.
fs::path make_folder(const GeneratedShape& shape, const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("isosym_report_test_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir / "maps");
  const int n = int(shape.V.rows());
  write_mesh((dir / "shape.off").string(), shape.V, shape.F);
  std::ostringstream r;
  r << R"({"mesh": {"file": ")" << (dir / "shape.off").string() << R"(", "vertices": )" << n
    << R"(, "diameter": 2.0}, "group": {"name": "C2", "order": 2, "generators": [1],
    "cayley": [[0, 1], [1, 0]]}, "parameters": {"samples": 64}, "timings_s": {"total": 1.5},
    "symmetries": [)";
  for (int k = 0; k < 2; ++k) {
    write_index_file((dir / "maps" / ("map_" + std::to_string(k) + ".txt")).string(), shape.symmetries[k]);
    Eigen::VectorXd a = Eigen::VectorXd::LinSpaced(n, 0, 0.1 * k);
    write_value_file((dir / ("asymmetry_" + std::to_string(k) + ".txt")).string(), a);
    r << (k ? "," : "") << R"({"index": )" << k << R"(, "kind": ")" << (k ? "reflection" : "identity")
      << R"(", "order": )" << (k ? 2 : 1) << R"(, "distortion_max": 0.01, "distortion_mean": 0.001,
      "map": "maps/map_)" << k << R"(.txt", "asymmetry": "asymmetry_)" << k << R"(.txt"})";
  }
  r << "]}\n";
  write_text_file((dir / "report.json").string(), r.str());
  // Partial: membership u = 1 on one half, and a partial map that is -1 outside it.
  Eigen::VectorXd u(n);
  std::vector<int> pm(n);
  for (int v = 0; v < n; ++v) {
    u[v] = shape.V(v, 0) > 0 ? 1.0 : 0.0;
    pm[v] = u[v] > 0.5 ? shape.symmetries[1][v] : -1;
  }
  write_value_file((dir / "membership_0.txt").string(), u);
  write_index_file((dir / "partial_map_0.txt").string(), pm);
  write_text_file((dir / "partial.json").string(),
                  R"({"parameters": {"lambda_steps": 1}, "points": [{"index": 0, "lambda": 0.5,
                  "eta": 0.1, "membership": "membership_0.txt", "map": "partial_map_0.txt",
                  "area_fraction": 0.5, "boundary_length": 1.2, "distortion_max": 0.02,
                  "distortion_mean": 0.004, "pareto": true}], "timings_s": {"total": 2.0}})");
  return dir;
}

TEST(Report, WritesAnOfflinePageWithLazyDataFiles) {
  const GeneratedShape shape = make_bent_square();
  const fs::path dir = make_folder(shape, "full");
  ReportOptions o;
  o.viewer_dir = (dir / "no-viewer").string();  // not bundled: the page says how to build it
  const ReportResult r = write_report(dir.string(), o);
  EXPECT_FALSE(r.viewer_bundled);
  EXPECT_EQ(r.symmetries, 2);
  EXPECT_EQ(r.parts, 1);
  EXPECT_FALSE(r.has_space);
  for (const char* f : {"index.html", "report_files/meta.js", "report_files/mesh.js",
                        "report_files/symmetry_0.js", "report_files/symmetry_1.js",
                        "report_files/part_0.js"})
    EXPECT_TRUE(fs::is_regular_file(dir / f)) << f;
  const std::string html = slurp(dir / "index.html");
  EXPECT_NE(html.find("install-web.sh"), std::string::npos);
  EXPECT_EQ(html.find("http://"), std::string::npos);
  EXPECT_EQ(html.find("https://"), std::string::npos);
  const std::string meta = slurp(dir / "report_files" / "meta.js");
  EXPECT_NE(meta.find("\"C2\""), std::string::npos);
  EXPECT_NE(meta.find("\"report_files/part_0.js\""), std::string::npos);
  EXPECT_GT(r.bytes, 0u);
  fs::remove_all(dir);
}

// Region labels named by report.json (detect --regions / --region-seeds) go into their own data
// file for the paired-regions view; a label file that does not fit the mesh is refused.
TEST(Report, CarriesTheRegionLabels) {
  const GeneratedShape shape = make_bent_square();
  const fs::path dir = make_folder(shape, "regions");
  const int n = int(shape.V.rows());
  std::vector<int> labels(n);
  for (int v = 0; v < n; ++v) labels[v] = shape.V(v, 0) > 0 ? 1 : (v % 7 == 0 ? -1 : 0);
  write_index_file((dir / "regions.txt").string(), labels);
  nlohmann::json report = nlohmann::json::parse(slurp(dir / "report.json"));
  report["region_labels"] = "regions.txt";
  write_text_file((dir / "report.json").string(), report.dump());
  ReportOptions o;
  o.viewer_dir = (dir / "no-viewer").string();
  write_report(dir.string(), o);
  ASSERT_TRUE(fs::is_regular_file(dir / "report_files" / "regions.js"));
  EXPECT_NE(slurp(dir / "report_files" / "meta.js").find("\"report_files/regions.js\""), std::string::npos);
  const std::string data = slurp(dir / "report_files" / "regions.js");
  EXPECT_NE(data.find("\"u16\""), std::string::npos);  // labels 0-1, unlabelled as 65535
  write_index_file((dir / "regions.txt").string(), {0, 1, 0});
  EXPECT_THROW(write_report(dir.string(), o), InvalidInput);
  fs::remove_all(dir);
}

TEST(Report, CopiesTheViewerWhenBundled) {
  const GeneratedShape shape = make_bent_square();
  const fs::path dir = make_folder(shape, "viewer");
  const fs::path viewer = dir / "fake-viewer";
  fs::create_directories(viewer);
  write_text_file((viewer / "viewer.js").string(), "// viewer\n");
  write_text_file((viewer / "viewer.css").string(), "/* css */\n");
  ReportOptions o;
  o.viewer_dir = viewer.string();
  const ReportResult r = write_report(dir.string(), o);
  EXPECT_TRUE(r.viewer_bundled);
  EXPECT_TRUE(fs::is_regular_file(dir / "report_files" / "viewer.js"));
  EXPECT_NE(slurp(dir / "index.html").find("report_files/viewer.js"), std::string::npos);
  fs::remove_all(dir);
}

TEST(Report, RejectsAFolderWithoutResultsAndBadMaps) {
  const fs::path empty = fs::temp_directory_path() / "isosym_report_test_empty";
  fs::remove_all(empty);
  fs::create_directories(empty);
  EXPECT_THROW(write_report(empty.string()), InvalidInput);
  fs::remove_all(empty);
  const GeneratedShape shape = make_bent_square();
  const fs::path dir = make_folder(shape, "bad");
  write_index_file((dir / "maps" / "map_1.txt").string(), {0, 1, 2});
  EXPECT_THROW(write_report(dir.string()), InvalidInput);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace isosym
