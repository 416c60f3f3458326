// SPDX-License-Identifier: MPL-2.0
// `isosym detect`: report.json and the files it names, the parameters actually used, exit codes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "io_test_helpers.hpp"
#include "isosym/io.hpp"
#include "isosym/shapes.hpp"
#include "test_support.hpp"

using namespace isosym;
using namespace isosym::test;
using iotest::CliRun;
using iotest::run_cli;
using iotest::TempDir;

namespace {

// One number per line, as detect writes per-vertex values.
std::vector<double> read_value_file(const std::string& path) {
  std::istringstream in(iotest::read_raw(path));
  std::vector<double> out;
  for (double x; in >> x;) out.push_back(x);
  return out;
}

// A sphere with seven bumps of different sizes in no symmetric arrangement.
void bumpy_sphere(MatrixV& V, MatrixF& F) {
  icosphere(3, V, F);
  const double bumps[7][5] = {{0.6190, -0.7751, 0.1268, 0.649, 3.85}, {-0.1054, -0.9879, -0.1134, 0.741, 4.02},
                              {0.4476, -0.6991, -0.5576, 0.652, 9.64}, {-0.5879, 0.7250, -0.3589, 0.718, 5.63},
                              {0.0148, 0.9430, 0.3325, 0.488, 11.03},  {0.2666, 0.9546, -0.1330, 0.318, 9.36},
                              {-0.6902, -0.2271, 0.6871, 0.424, 8.67}};
  for (int v = 0; v < V.rows(); ++v) {
    const Eigen::Vector3d p = V.row(v).transpose().normalized();
    double r = 1;
    for (const auto& b : bumps) r += b[3] * std::exp(-b[4] * (p - Eigen::Vector3d(b[0], b[1], b[2])).squaredNorm());
    V.row(v) = r * p.transpose();
  }
}

}  // namespace

TEST(DetectCli, WritesTheReportAndTheFilesItNames) {
  if (std::string(ISOSYM_CLI_PATH).empty()) GTEST_SKIP() << "CLI not built";
  TempDir dir;
  const GeneratedShape shape = make_humanoid();
  const std::string off = dir.file("h.off");
  write_mesh(off, shape.V, shape.F);
  const int n = static_cast<int>(shape.V.rows());
  const CliRun run = run_cli("detect " + off + " --out " + dir.file("d") + " -q", dir);
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_TRUE(run.err.empty()) << run.err;
  const nlohmann::json summary = nlohmann::json::parse(run.out);  // stdout is JSON only
  EXPECT_EQ(summary["group"], "C2");
  const nlohmann::json r = nlohmann::json::parse(iotest::read_raw(dir.file("d/report.json")));
  EXPECT_EQ(r["mesh"]["vertices"].get<int>(), n);
  EXPECT_EQ(r["mesh"]["faces"].get<int>(), static_cast<int>(shape.F.rows()));
  EXPECT_GT(r["mesh"]["area"].get<double>(), 0);
  const double diameter = r["mesh"]["diameter"].get<double>();
  EXPECT_GT(diameter, 0);
  // The parameters the detection used, also under the default pipeline (the polish re-measures
  // the maps, and once lost them: epsilon and the acceptance threshold read 0).
  const nlohmann::json& p = r["parameters"];
  EXPECT_NEAR(p["epsilon"].get<double>(), 2.5 * p["covering_radius"].get<double>(), 1e-9);
  EXPECT_NEAR(p["epsilon_over_diameter"].get<double>(), p["epsilon"].get<double>() / diameter, 1e-12);
  EXPECT_GT(p["accept_distortion_used_over_diameter"].get<double>(), 0);
  EXPECT_LE(p["accept_distortion_used_over_diameter"].get<double>(), p["accept_cap_over_diameter"].get<double>());
  EXPECT_EQ(p["zoomout"]["k_final"].get<int>(), 200);
  EXPECT_EQ(p["gmds_weight_sigma_over_diameter"].get<double>(), 0.5);
  EXPECT_EQ(p["copy_agreement"].get<double>(), 0.9);
  EXPECT_EQ(p["near_copy_agreement"].get<double>(), 0.95);
  EXPECT_NEAR(p["near_copy_radius"].get<double>(), 2.0 * p["covering_radius"].get<double>(), 1e-9);
  EXPECT_EQ(p["zoomout"]["retry_turned_the_other_way"].get<bool>(), true);
  EXPECT_EQ(p["zoomout"]["retry_start_distortion_factor"].get<double>(), 1.5);
  EXPECT_EQ(p["zoomout"]["keep_seamless_detected"].get<bool>(), true);
  EXPECT_EQ(p["zoomout"]["polish_complete_group"].get<bool>(), true);
  EXPECT_EQ(p["even_copy_retry"].get<bool>(), true);
  EXPECT_EQ(p["larger_copy_vertices"].get<int>(), 8000);
  EXPECT_EQ(p["simplified_vertices"].get<int>(), 5000);
  EXPECT_EQ(p["epsilon_retry_factor"].get<double>(), 3.5);
  EXPECT_EQ(p["retry_accept_relative"].get<double>(), 1.7);
  EXPECT_EQ(p["zoomout"]["mend_radii_over_covering_radius"].size(), 4u);
  EXPECT_EQ(p["max_refined"].get<int>(), 32);
  EXPECT_EQ(p["max_completion_refined"].get<int>(), 32);
  EXPECT_EQ(p["max_rejections"].get<int>(), 12);
  EXPECT_EQ(p["gmds_iterations"].get<int>(), 30);
  EXPECT_EQ(p["gmds_probe_iterations"].get<int>(), 6);
  EXPECT_EQ(p["probe_factor"].get<double>(), 1.5);
  EXPECT_EQ(p["reseed_factor"].get<double>(), 3.0);
  EXPECT_EQ(p["gmds_settle_iterations"].get<int>(), 30);
  EXPECT_EQ(p["gmds_settle_step_scale"].get<double>(), 4.0);
  EXPECT_EQ(p["zoomout"]["mend_detected_seam_fraction"].get<double>(), 0.25);
  EXPECT_EQ(p["accept_fallback_cap_over_diameter"].get<double>(), 0.016);
  EXPECT_EQ(p["max_fixed_patch"].get<double>(), 0.25);
  EXPECT_EQ(p["isolated_image_jump"].get<double>(), 3.0);
  // Identity first, then the reflection, each with its map, asymmetry and coloured mesh.
  const nlohmann::json& syms = r["symmetries"];
  ASSERT_EQ(syms.size(), 2u);
  EXPECT_EQ(syms[0]["kind"], "identity");
  EXPECT_EQ(syms[1]["kind"], "reflection");
  EXPECT_EQ(syms[1]["order"].get<int>(), 2);
  EXPECT_LT(syms[1]["distortion_mean"].get<double>(), 0.006);
  EXPECT_LT(syms[1]["fixed_patch"].get<double>(), 0.02);  // a mirror keeps nothing in place
  const std::vector<int> map = read_index_file(dir.file("d/" + syms[1]["map"].get<std::string>()));
  ASSERT_EQ(static_cast<int>(map.size()), n);
  double error = 0;
  for (int v = 0; v < n; ++v) error += (shape.V.row(map[v]) - shape.V.row(shape.symmetries[1][v])).norm();
  EXPECT_LT(error / n, 0.01 * diameter);  // the mirror, to within a fraction of an edge
  const std::string asym = iotest::read_raw(dir.file("d/" + syms[1]["asymmetry"].get<std::string>()));
  EXPECT_EQ(std::count(asym.begin(), asym.end(), '\n'), n);
  EXPECT_EQ(read_mesh(dir.file("d/symmetry_1.ply")).num_vertices(), n);
  // The rigid fit: the mirror through x = 0, every partner where it puts its vertex.
  EXPECT_FALSE(syms[0].contains("rigid"));
  const nlohmann::json& rigid = syms[1]["rigid"];
  EXPECT_GT(std::abs(rigid["plane"]["normal"][0].get<double>()), 1 - 1e-6) << rigid.dump();
  EXPECT_LT(std::abs(rigid["plane"]["offset"].get<double>()), 1e-6 * diameter);
  EXPECT_LT(rigid["rms_over_diameter"].get<double>(), 1e-3);
  EXPECT_EQ(read_value_file(dir.file("d/" + rigid["file"].get<std::string>())).size(), static_cast<size_t>(n));
  // Mirrored, every vertex lies on the surface.
  const nlohmann::json& surface = rigid["surface"];
  EXPECT_LT(surface["max_abs_over_diameter"].get<double>(), 1e-6) << surface.dump();
  const std::vector<double> to_surface = read_value_file(dir.file("d/" + surface["file"].get<std::string>()));
  ASSERT_EQ(to_surface.size(), static_cast<size_t>(n));
  EXPECT_NEAR(to_surface[surface["max_vertex"].get<int>()], surface["max_raw"].get<double>(), 1e-6 * diameter);
  EXPECT_EQ(p["rigid_steps"].get<int>(), 3);
  EXPECT_FALSE(r.contains("symmetrized"));  // only with --symmetrize
  EXPECT_FALSE(std::filesystem::exists(dir.file("d/symmetrized.ply")));
  // The reflection's fixed curve: a closed midline on the plane x = 0, written as an OBJ polyline.
  EXPECT_FALSE(syms[0].contains("fixed_curve"));
  const nlohmann::json& curve = syms[1]["fixed_curve"];
  EXPECT_EQ(curve["components"].get<int>(), 1);
  EXPECT_GT(curve["length_over_diameter"].get<double>(), 0.5);
  const std::string obj = iotest::read_raw(dir.file("d/" + curve["file"].get<std::string>()));
  std::istringstream lines(obj);
  std::string tag;
  int points = 0;
  double worst_x = 0;
  for (std::string line; std::getline(lines, line);) {
    std::istringstream fields(line);
    double x = 0;
    if (fields >> tag >> x && tag == "v") ++points, worst_x = std::max(worst_x, std::abs(x));
  }
  EXPECT_EQ(points, curve["points"].get<int>());
  // Its two halves have the same area, and they are all of it.
  const double halves = curve["area_positive_raw"].get<double>() + curve["area_negative_raw"].get<double>();
  EXPECT_NEAR(halves, r["mesh"]["area"].get<double>(), 1e-6 * halves);
  EXPECT_LT(curve["area_imbalance"].get<double>(), 1e-3);
  EXPECT_LT(worst_x, 1e-6);
  // Which side of it each vertex lies on: the sign follows x (one way or the other).
  const std::string side_text = iotest::read_raw(dir.file("d/" + curve["side"].get<std::string>()));
  std::istringstream side_values(side_text);
  int agree = 0, counted = 0;
  double value = 0;
  for (int v = 0; side_values >> value; ++v) {
    ASSERT_LT(v, n);
    if (std::abs(shape.V(v, 0)) < 0.05) continue;
    ++counted;
    agree += (value > 0) == (shape.V(v, 0) > 0);
  }
  EXPECT_GT(counted, n / 2);
  EXPECT_TRUE(agree == 0 || agree == counted) << agree << " of " << counted;
  EXPECT_EQ(r["group"]["name"], "C2");
  EXPECT_EQ(r["group"]["cayley"], nlohmann::json::parse("[[0, 1], [1, 0]]"));
  EXPECT_GT(r["timings_s"]["total"].get<double>(), 0);
  EXPECT_TRUE(r["warnings"].is_array() && r["warnings"].empty()) << r["warnings"];
}

// The CLI runs with OpenMP's passive wait policy and glibc's huge-page advice (main starts
// the process again with them set) unless the environment gives its own, and report.json
// records them and the thread count; the maps do not depend on them.
TEST(DetectCli, RunsWithThePassiveOpenMpWaitPolicyUnlessOneIsGiven) {
  if (std::string(ISOSYM_CLI_PATH).empty()) GTEST_SKIP() << "CLI not built";
  TempDir dir;
  const GeneratedShape shape = make_humanoid();
  const std::string off = dir.file("h.off");
  write_mesh(off, shape.V, shape.F);
  const CliRun unset =
      run_cli("detect " + off + " --out " + dir.file("unset") + " -q", dir, "-u OMP_WAIT_POLICY -u GLIBC_TUNABLES");
  ASSERT_EQ(unset.code, 0) << unset.err;
  const CliRun active = run_cli("detect " + off + " --out " + dir.file("active") + " -q", dir,
                                "OMP_WAIT_POLICY=active GLIBC_TUNABLES=glibc.malloc.hugetlb=0");
  ASSERT_EQ(active.code, 0) << active.err;
  const nlohmann::json a = nlohmann::json::parse(iotest::read_raw(dir.file("unset/report.json")));
  const nlohmann::json b = nlohmann::json::parse(iotest::read_raw(dir.file("active/report.json")));
  EXPECT_EQ(a["environment"]["omp_wait_policy"], "passive");
  EXPECT_EQ(b["environment"]["omp_wait_policy"], "active");
  EXPECT_EQ(a["environment"]["glibc_tunables"], "glibc.malloc.hugetlb=1");
  EXPECT_EQ(b["environment"]["glibc_tunables"], "glibc.malloc.hugetlb=0");
  EXPECT_GE(a["environment"]["openmp_threads"].get<int>(), 1);
  ASSERT_EQ(a["symmetries"].size(), b["symmetries"].size());
  ASSERT_GE(a["symmetries"].size(), 2u);
  EXPECT_EQ(iotest::read_raw(dir.file("unset/maps/map_1.txt")), iotest::read_raw(dir.file("active/maps/map_1.txt")));
}

// The search's budgets reach the detection (the pentapus's ten maps need more than one
// refinement) and the report, and a budget of no rejections is refused.
TEST(DetectCli, SearchBudgetFlags) {
  if (std::string(ISOSYM_CLI_PATH).empty()) GTEST_SKIP() << "CLI not built";
  TempDir dir;
  const GeneratedShape shape = make_shape("pentapus");
  const std::string off = dir.file("p.off");
  write_mesh(off, shape.V, shape.F);
  const CliRun run = run_cli("detect " + off + " --out " + dir.file("d") + " -q --method isosym-gmds --max-refined 1 " +
                                 "--max-completion-refined 0 --max-rejections 3 --gmds-probe-iterations 4",
                             dir);
  ASSERT_EQ(run.code, 0) << run.err;
  const nlohmann::json r = nlohmann::json::parse(iotest::read_raw(dir.file("d/report.json")));
  const nlohmann::json& p = r["parameters"];
  EXPECT_EQ(p["max_refined"].get<int>(), 1);
  EXPECT_EQ(p["max_completion_refined"].get<int>(), 0);
  EXPECT_EQ(p["max_rejections"].get<int>(), 3);
  EXPECT_EQ(p["gmds_probe_iterations"].get<int>(), 4);
  EXPECT_EQ(r["refined_candidates"].get<int>(), 1);
  EXPECT_EQ(r["symmetries"].size(), 2u);  // the identity and the one map refined
  const CliRun none = run_cli("detect " + off + " --out " + dir.file("d2") + " -q --max-rejections 0", dir);
  EXPECT_NE(none.code, 0);
  EXPECT_NE(none.err.find("--max-rejections"), std::string::npos) << none.err;
}

TEST(DetectCli, RequireSymmetryAndBadInput) {
  if (std::string(ISOSYM_CLI_PATH).empty()) GTEST_SKIP() << "CLI not built";
  TempDir dir;
  MatrixV V;
  MatrixF F;
  bumpy_sphere(V, F);
  const std::string off = dir.file("bumpy.off");
  write_mesh(off, V, F);
  const CliRun none = run_cli("detect " + off + " --out " + dir.file("d") + " -q --require-symmetry", dir);
  EXPECT_EQ(none.code, 3) << none.out << none.err;
  EXPECT_NE(none.err.find("no symmetry other than the identity"), std::string::npos) << none.err;
  // Without --require-symmetry the same run succeeds with the identity alone; the polish's
  // switches reach the report.
  const CliRun plain =
      run_cli("detect " + off + " --out " + dir.file("d2") + " -q --no-mend --no-retry-other-way --no-polish-completion --retry-start-distortion 2", dir);
  ASSERT_EQ(plain.code, 0) << plain.err;
  const nlohmann::json plain_report = nlohmann::json::parse(iotest::read_raw(dir.file("d2/report.json")));
  EXPECT_EQ(plain_report["group"]["name"], "C1");
  EXPECT_EQ(plain_report["parameters"]["zoomout"]["keep_seamless_detected"].get<bool>(), false);
  EXPECT_EQ(plain_report["parameters"]["zoomout"]["retry_turned_the_other_way"].get<bool>(), false);
  EXPECT_EQ(plain_report["parameters"]["zoomout"]["polish_complete_group"].get<bool>(), false);
  EXPECT_EQ(plain_report["parameters"]["zoomout"]["retry_start_distortion_factor"].get<double>(), 2.0);
  const CliRun no_steps = run_cli("detect " + off + " --out " + dir.file("d3") + " -q --gmds-iterations 0", dir);
  EXPECT_NE(no_steps.code, 0);
  EXPECT_NE(no_steps.err.find("--gmds-iterations"), std::string::npos) << no_steps.err;
  const CliRun no_retry_factor =
      run_cli("detect " + off + " --out " + dir.file("d7") + " -q --retry-start-distortion 0", dir);
  EXPECT_NE(no_retry_factor.code, 0);
  EXPECT_NE(no_retry_factor.err.find("--retry-start-distortion: must be a number > 0 or inf"), std::string::npos)
      << no_retry_factor.err;
  const CliRun negative =
      run_cli("detect " + off + " --out " + dir.file("d5") + " -q --gmds-settle-iterations -1", dir);
  EXPECT_NE(negative.code, 0);
  EXPECT_NE(negative.err.find("--gmds-settle-iterations"), std::string::npos) << negative.err;
  const CliRun negative_copy =
      run_cli("detect " + off + " --out " + dir.file("d6") + " -q --larger-copy-vertices -1", dir);
  EXPECT_NE(negative_copy.code, 0);
  EXPECT_NE(negative_copy.err.find("--larger-copy-vertices"), std::string::npos) << negative_copy.err;
  // Nothing passes the cap; the least distorted map, accepted under the fallback cap, forms no
  // group with the identity and goes.
  const CliRun logged = run_cli("detect " + off + " --out " + dir.file("d4") + " -q -v", dir);
  ASSERT_EQ(logged.code, 0) << logged.err;
  EXPECT_NE(logged.err.find("nothing under the cap"), std::string::npos) << logged.err;
  EXPECT_NE(logged.err.find("form no group"), std::string::npos) << logged.err;

  iotest::write_raw(dir.file("bad.off"), "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n");
  const CliRun bad = run_cli("detect " + dir.file("bad.off") + " --out " + dir.file("d3") + " -q", dir);
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("error: " + dir.file("bad.off")), std::string::npos) << bad.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("d3/report.json")));
}

// Meshes as CAD and scanning tools export them: a binary STL (its header starting "solid"), and
// an OBJ of separate triangles, which needs --weld and says so.
// A four-vertex tetrahedron with one corner's three edges alike (x, y, z axes): fewer vertices
// than samples. Until 2026-12-16 detect stopped with "log_area_ratio: sigma must be > 0"; now
// it detects on a subdivided copy and reports the six maps of D3 on the four vertices.
TEST(DetectCli, TetrahedronWithFourVerticesReadsD3) {
  if (std::string(ISOSYM_CLI_PATH).empty()) GTEST_SKIP() << "CLI not built";
  TempDir dir;
  const std::string off = iotest::write_raw(dir.file("tet.off"), test::kTetrahedronOff);
  const CliRun run = run_cli("detect " + off + " --out " + dir.file("t") + " -q", dir);
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_EQ(nlohmann::json::parse(run.out)["group"], "D3") << run.out;
  const nlohmann::json report = nlohmann::json::parse(iotest::read_raw(dir.file("t/report.json")));
  ASSERT_EQ(report["symmetries"].size(), 6u);
  EXPECT_GT(report["parameters"]["detected_on_vertices"].get<int>(), 4) << report.dump();
  EXPECT_GT(report["parameters"]["covering_radius"].get<double>(), 0);
  std::set<std::vector<double>> maps;
  for (const auto& s : report["symmetries"]) {
    const std::vector<double> map = read_value_file(dir.file("t/" + s["map"].get<std::string>()));
    ASSERT_EQ(map.size(), 4u);
    EXPECT_EQ(map[0], 0) << "the corner where the three alike edges meet stays";
    EXPECT_EQ(std::set<double>(map.begin(), map.end()).size(), 4u) << "a permutation";
    maps.insert(map);
    EXPECT_EQ(read_value_file(dir.file("t/" + s["asymmetry"].get<std::string>())).size(), 4u);
  }
  EXPECT_EQ(maps.size(), 6u);
  // Every vertex a sample on the mesh itself (no copy): it runs, with R half the longest edge.
  const CliRun direct = run_cli("detect " + off + " --out " + dir.file("d") + " -q --subdivide-below 0", dir);
  EXPECT_EQ(direct.code, 0) << direct.err;
}

TEST(DetectCli, ReadsStlAndWeldsSeparateTriangles) {
  if (std::string(ISOSYM_CLI_PATH).empty()) GTEST_SKIP() << "CLI not built";
  TempDir dir;
  const GeneratedShape h = make_humanoid();
  const std::string stl = iotest::write_raw(dir.file("humanoid.stl"), iotest::stl_binary(h.V, h.F));
  const CliRun from_stl = run_cli("detect " + stl + " --out " + dir.file("s") + " -q", dir);
  ASSERT_EQ(from_stl.code, 0) << from_stl.err;
  const nlohmann::json s = nlohmann::json::parse(from_stl.out);
  EXPECT_EQ(s["group"], "C2") << from_stl.out;
  const nlohmann::json report = nlohmann::json::parse(iotest::read_raw(dir.file("s/report.json")));
  EXPECT_EQ(report["mesh"]["vertices"].get<int>(), h.V.rows());

  MatrixV V(3 * h.F.rows(), 3);
  MatrixF F(h.F.rows(), 3);
  for (Eigen::Index f = 0; f < h.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      V.row(3 * f + k) = h.V.row(h.F(f, k));
      F(f, k) = static_cast<int>(3 * f + k);
    }
  const std::string obj = dir.file("triangles.obj");
  write_mesh(obj, V, F);
  const CliRun unwelded = run_cli("detect " + obj + " --out " + dir.file("u") + " -q", dir);
  EXPECT_EQ(unwelded.code, 2);
  EXPECT_NE(unwelded.err.find("pass --weld"), std::string::npos) << unwelded.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("u/report.json")));
  const CliRun welded = run_cli("detect " + obj + " --weld --out " + dir.file("w") + " -q", dir);
  ASSERT_EQ(welded.code, 0) << welded.err;
  EXPECT_EQ(nlohmann::json::parse(welded.out)["group"], "C2") << welded.out;
  const nlohmann::json welded_report = nlohmann::json::parse(iotest::read_raw(dir.file("w/report.json")));
  EXPECT_EQ(welded_report["mesh"]["vertices"].get<int>(), h.V.rows());
}

// `isosym asymmetry`: one row per mesh. The humanoid with a stretched arm reads more asymmetric
// than the exact one by every figure, and is named the most asymmetric; a bad mesh anywhere in
// the list stops the run before any work, with nothing written.
// --symmetrize: the symmetric part of a humanoid with one arm 1.3 times the other's length;
// the partners farthest from their mirror positions are on the arms, the trunk stays put.
TEST(DetectCli, SymmetrizeWritesTheSymmetricPart) {
  if (std::string(ISOSYM_CLI_PATH).empty()) GTEST_SKIP() << "CLI not built";
  TempDir dir;
  HumanoidOptions options;
  options.stretch_left_arm = 1.3;
  const GeneratedShape shape = make_humanoid(options);
  const std::string off = dir.file("arm.off");
  write_mesh(off, shape.V, shape.F);
  const int n = static_cast<int>(shape.V.rows());
  const CliRun run = run_cli("detect " + off + " --out " + dir.file("d") + " -q --symmetrize --rigid-steps 2", dir);
  ASSERT_EQ(run.code, 0) << run.err;
  const nlohmann::json r = nlohmann::json::parse(iotest::read_raw(dir.file("d/report.json")));
  EXPECT_EQ(r["parameters"]["rigid_steps"].get<int>(), 2);
  ASSERT_EQ(r["symmetries"].size(), 2u);
  const nlohmann::json& rigid = r["symmetries"][1]["rigid"];
  const double reach = shape.V.col(0).maxCoeff();
  EXPECT_GT(std::abs(rigid["max_position"][0].get<double>()), 0.5 * reach) << rigid.dump();
  EXPECT_GT(rigid["rms_over_diameter"].get<double>(), 1e-3);
  const std::vector<double> distance = read_value_file(dir.file("d/" + rigid["file"].get<std::string>()));
  ASSERT_EQ(distance.size(), static_cast<size_t>(n));
  // The mirror image sticks out of the surface farthest beyond the short arm, on the stretched one.
  const nlohmann::json& surface = rigid["surface"];
  EXPECT_GT(surface["max_raw"].get<double>(), 0.05 * reach) << surface.dump();
  EXPECT_LT(surface["max_position"][0].get<double>(), -0.5 * reach);
  const nlohmann::json& sym = r["symmetrized"];
  EXPECT_EQ(sym["file"], "symmetrized.ply");
  EXPECT_EQ(sym["elements"].get<int>(), 2);
  const TriMesh S = read_mesh(dir.file("d/symmetrized.ply"));
  ASSERT_EQ(S.num_vertices(), n);
  ASSERT_EQ(S.num_faces(), static_cast<int>(shape.F.rows()));
  double trunk = 0, most = 0;
  for (int v = 0; v < n; ++v) {
    const double moved = (S.V().row(v) - shape.V.row(v)).norm();
    most = std::max(most, moved);
    if (std::abs(shape.V(v, 0)) < 0.2 * reach) trunk = std::max(trunk, moved);
  }
  EXPECT_NEAR(most, sym["moved_max_raw"].get<double>(), 1e-5 * reach);
  EXPECT_GT(most, 0.02 * reach);
  EXPECT_LT(trunk, 0.25 * most);
  const CliRun bad = run_cli("detect " + off + " --out " + dir.file("e") + " -q --rigid-steps -1", dir);
  EXPECT_NE(bad.code, 0);
}

TEST(AsymmetryCli, TablesTheStretchedArmAgainstTheSymmetricHumanoid) {
  if (std::string(ISOSYM_CLI_PATH).empty()) GTEST_SKIP() << "CLI not built";
  TempDir dir;
  const GeneratedShape plain = make_humanoid();
  HumanoidOptions options;
  options.stretch_left_arm = 1.3;
  const GeneratedShape arm = make_humanoid(options);
  const std::string a = dir.file("plain.off"), b = dir.file("arm.ply");
  write_mesh(a, plain.V, plain.F);
  write_mesh(b, arm.V, arm.F);
  const CliRun run = run_cli("asymmetry " + a + " " + b + " --csv " + dir.file("t.csv") + " -q", dir);
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_TRUE(run.err.empty()) << run.err;  // -q: no progress
  const nlohmann::json out = nlohmann::json::parse(run.out);
  ASSERT_EQ(out["shapes"].size(), 2u);
  const nlohmann::json &p = out["shapes"][0], &s = out["shapes"][1];
  for (const nlohmann::json* row : {&p, &s}) {
    EXPECT_EQ((*row)["found"], true) << row->dump();
    EXPECT_EQ((*row)["kind"], "reflection") << row->dump();
  }
  std::printf("plain: area %.4f, global %.4f, halves %.5f; stretched: area %.4f, global %.4f, halves %.5f\n",
              p["area_asymmetry_mean_abs"].get<double>(), p["global_asymmetry"].get<double>(),
              p["halves_imbalance"].get<double>(), s["area_asymmetry_mean_abs"].get<double>(),
              s["global_asymmetry"].get<double>(), s["halves_imbalance"].get<double>());
  EXPECT_GT(s["area_asymmetry_mean_abs"].get<double>(), 5 * p["area_asymmetry_mean_abs"].get<double>());
  EXPECT_GT(s["local_asymmetry_mean"].get<double>(), 2 * p["local_asymmetry_mean"].get<double>());
  EXPECT_GT(s["halves_imbalance"].get<double>(), 10 * p["halves_imbalance"].get<double>());
  EXPECT_LT(s["area_asymmetry_max_position"][0].get<double>(), -0.3);  // on the stretched arm (-x)
  EXPECT_GT(s["rigid_rms"].get<double>(), 10 * p["rigid_rms"].get<double>());
  EXPECT_GT(s["rigid_max"].get<double>(), s["rigid_rms"].get<double>());
  EXPECT_GT(out["summary"]["median_rigid_rms"].get<double>(), 0);
  EXPECT_GT(s["surface_rms"].get<double>(), 10 * p["surface_rms"].get<double>());
  EXPECT_GE(s["surface_max"].get<double>(), s["surface_rms"].get<double>());
  EXPECT_GT(out["summary"]["median_surface_rms"].get<double>(), 0);
  EXPECT_EQ(out["parameters"]["rigid_steps"].get<int>(), 3);
  EXPECT_EQ(out["summary"]["most_asymmetric"], b);
  EXPECT_EQ(out["summary"]["found"], 2);
  const std::string table = iotest::read_raw(dir.file("t.csv"));
  EXPECT_EQ(std::count(table.begin(), table.end(), '\n'), 3) << table;
  EXPECT_EQ(table.rfind("mesh,vertices,group,found,symmetry,kind,", 0), 0u) << table;
  EXPECT_NE(table.find(",halves_imbalance,rigid_rms,rigid_max,surface_rms,surface_max,pairs_file,guide_error_max,"
                       "guide_error_mean,seconds\n"),
            std::string::npos)
      << table;
  EXPECT_NE(table.find(b + ","), std::string::npos) << table;
  // Landmarks (the same vertex ids on both meshes): the right hand's tip and its mirror partner,
  // the left hand's. The stretched arm puts the left tip 0.3 of an arm beyond where the mirror
  // sends the right one; a tolerance of 0.5 of the diameter keeps that map (the guide measures).
  Eigen::Index hand = 0;
  plain.V.col(0).maxCoeff(&hand);
  const std::string pairs = iotest::write_raw(dir.file("hands.txt"), std::to_string(hand) + " " +
                                                                        std::to_string(plain.symmetries[1][hand]) + "\n");
  const CliRun guided = run_cli("asymmetry " + a + " " + b + " --pairs " + pairs + " --pairs-tolerance 0.5 -q --csv " +
                                    dir.file("g.csv"), dir);
  ASSERT_EQ(guided.code, 0) << guided.err;
  const nlohmann::json g = nlohmann::json::parse(guided.out);
  const double plain_error = g["shapes"][0]["guide_error_max"].get<double>(),
               arm_error = g["shapes"][1]["guide_error_max"].get<double>();
  std::printf("hand landmarks: plain %.4f, stretched %.4f of the diameter\n", plain_error, arm_error);
  EXPECT_LT(plain_error, 0.01);
  EXPECT_GT(arm_error, 0.05);
  EXPECT_EQ(g["shapes"][1]["guide_points"].size(), 2u);
  EXPECT_EQ(g["parameters"]["guide"]["tolerance_over_diameter"], 0.5);
  EXPECT_GT(g["summary"]["median_guide_error_mean"].get<double>(), 0);
  EXPECT_NE(iotest::read_raw(dir.file("g.csv")).find(",guide_error_max,guide_error_mean,seconds\n"), std::string::npos);
  // At the default tolerance the stretched arm's mirror misses the guide: no reflection found.
  const nlohmann::json strict = nlohmann::json::parse(run_cli("asymmetry " + b + " --pairs " + pairs + " -q", dir).out);
  EXPECT_EQ(strict["shapes"][0]["found"], false);
  // Without the surface steps the partners stay at the vertices: the rigid residual reads the
  // rounding, the surface distance does not need the steps.
  const CliRun rounded = run_cli("asymmetry " + a + " --rigid-steps 0 -q", dir);
  ASSERT_EQ(rounded.code, 0) << rounded.err;
  const nlohmann::json r0 = nlohmann::json::parse(rounded.out);
  EXPECT_EQ(r0["parameters"]["rigid_steps"].get<int>(), 0);
  EXPECT_GT(r0["shapes"][0]["rigid_rms"].get<double>(), p["rigid_rms"].get<double>());
  EXPECT_LT(r0["shapes"][0]["surface_rms"].get<double>(), r0["shapes"][0]["rigid_rms"].get<double>());

  iotest::write_raw(dir.file("bad.off"), "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n");
  const CliRun bad = run_cli("asymmetry " + a + " " + dir.file("bad.off") + " --csv " + dir.file("u.csv") + " -q", dir);
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("bad.off"), std::string::npos) << bad.err;
  EXPECT_TRUE(bad.out.empty()) << bad.out;
  EXPECT_FALSE(std::filesystem::exists(dir.file("u.csv")));
}

// Scans not in vertex correspondence: the humanoid and a copy with its vertices renumbered, so
// the first mesh's landmark ids name other points on the second. One pairs file for both then
// guides the copy with the wrong points, and no reflection respects them; one file per mesh, each
// in its own ids, finds the reflection on both with the landmarks exchanged. A wrong number of
// files is refused before any work.
TEST(AsymmetryCli, OnePairsFilePerMeshForScansWithTheirOwnVertexIds) {
  if (std::string(ISOSYM_CLI_PATH).empty()) GTEST_SKIP() << "CLI not built";
  TempDir dir;
  const GeneratedShape plain = make_humanoid();
  const int n = static_cast<int>(plain.V.rows());
  std::vector<int> renumber(n);  // old id -> new id, a fixed shuffle
  for (int v = 0; v < n; ++v) renumber[v] = static_cast<int>((7919LL * v + 13) % n);
  ASSERT_EQ(std::set<int>(renumber.begin(), renumber.end()).size(), size_t(n));
  MatrixV V(n, 3);
  MatrixF F = plain.F;
  for (int v = 0; v < n; ++v) V.row(renumber[v]) = plain.V.row(v);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int c = 0; c < 3; ++c) F(f, c) = renumber[F(f, c)];
  const std::string a = dir.file("plain.off"), b = dir.file("renumbered.off");
  write_mesh(a, plain.V, plain.F);
  write_mesh(b, V, F);
  Eigen::Index hand = 0;
  plain.V.col(0).maxCoeff(&hand);
  const int mirror = plain.symmetries[1][hand];
  const std::string own = iotest::write_raw(dir.file("plain_pairs.txt"),
                                            std::to_string(hand) + " " + std::to_string(mirror) + "\n");
  const std::string theirs = iotest::write_raw(
      dir.file("renumbered_pairs.txt"), std::to_string(renumber[hand]) + " " + std::to_string(renumber[mirror]) + "\n");

  const CliRun each = run_cli("asymmetry " + a + " " + b + " --pairs " + own + " --pairs " + theirs + " -q --csv " +
                                  dir.file("each.csv"), dir);
  ASSERT_EQ(each.code, 0) << each.err;
  const nlohmann::json e = nlohmann::json::parse(each.out);
  ASSERT_EQ(e["shapes"].size(), 2u);
  EXPECT_EQ(e["shapes"][0]["pairs_file"], own);
  EXPECT_EQ(e["shapes"][1]["pairs_file"], theirs);
  EXPECT_EQ(e["parameters"]["guide"]["files"], nlohmann::json({own, theirs}));
  EXPECT_EQ(e["parameters"]["guide"]["one_per_mesh"], true);
  for (const auto& row : e["shapes"]) {
    EXPECT_EQ(row["found"], true) << row.dump();
    EXPECT_LT(row["guide_error_max"].get<double>(), 0.01) << row.dump();
  }
  EXPECT_EQ(e["shapes"][1]["guide_points"][0]["source"], renumber[hand]);
  EXPECT_EQ(e["shapes"][1]["guide_points"][0]["target"], renumber[mirror]);
  EXPECT_NE(iotest::read_raw(dir.file("each.csv")).find("," + theirs + ","), std::string::npos);

  // The first mesh's file on the renumbered copy names two unrelated points: nothing respects it.
  Eigen::Vector3d x = V.row(hand), y = V.row(mirror);
  ASSERT_GT(std::abs(std::abs(x(0)) - std::abs(y(0))) + (x.tail<2>() - y.tail<2>()).norm(), 0.2);
  const CliRun one = run_cli("asymmetry " + a + " " + b + " --pairs " + own + " -q", dir);
  ASSERT_EQ(one.code, 0) << one.err;
  const nlohmann::json o = nlohmann::json::parse(one.out);
  EXPECT_EQ(o["shapes"][0]["found"], true);
  EXPECT_EQ(o["shapes"][1]["found"], false) << o["shapes"][1].dump();
  EXPECT_EQ(o["shapes"][1]["pairs_file"], own);
  EXPECT_EQ(o["parameters"]["guide"]["file"], own);
  EXPECT_EQ(o["parameters"]["guide"]["one_per_mesh"], false);

  const CliRun three = run_cli("asymmetry " + a + " " + b + " --pairs " + own + " --pairs " + theirs + " --pairs " +
                                   own + " -q --csv " + dir.file("bad.csv"), dir);
  EXPECT_EQ(three.code, 2);
  EXPECT_NE(three.err.find("--pairs given 3 times for 2 meshes"), std::string::npos) << three.err;
  EXPECT_TRUE(three.out.empty()) << three.out;
  EXPECT_FALSE(std::filesystem::exists(dir.file("bad.csv")));
}
