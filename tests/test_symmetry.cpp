// SPDX-License-Identifier: MPL-2.0
#include "isosym/baselines.hpp"
#include "isosym/eval.hpp"
#include "isosym/io.hpp"
#include "isosym/sampling.hpp"
#include "isosym/shapes.hpp"
#include "isosym/symmetry.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <set>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

using namespace isosym;
using namespace isosym::test;

namespace {

// Mean Euclidean distance between the images of a detected map and of an exact permutation,
// relative to the bounding-box diagonal.
double map_error(const TriMesh& mesh, const std::vector<int>& map, const std::vector<int>& perm) {
  double sum = 0;
  for (int v = 0; v < mesh.num_vertices(); ++v) sum += (mesh.V().row(map[v]) - mesh.V().row(perm[v])).norm();
  return sum / mesh.num_vertices() / mesh.bounding_box_diagonal();
}

// Each detected symmetry is matched to the nearest known exact symmetry; returns how many
// distinct known symmetries are matched within `tolerance`.
int matched_symmetries(const TriMesh& mesh, const SymmetryResult& r,
                       const std::vector<std::vector<int>>& known, double tolerance) {
  std::set<int> matched;
  for (const Symmetry& s : r.symmetries) {
    int best = -1;
    double best_error = 1e9;
    for (size_t k = 0; k < known.size(); ++k) {
      const double e = map_error(mesh, s.map, known[k]);
      if (e < best_error) {
        best_error = e;
        best = static_cast<int>(k);
      }
    }
    if (best_error <= tolerance) matched.insert(best);
  }
  return static_cast<int>(matched.size());
}

int count_kind(const SymmetryResult& r, const std::string& kind) {
  int n = 0;
  for (const auto& s : r.symmetries) n += s.kind == kind;
  return n;
}

// A detection with its log kept.
struct LoggedDetection {
  SymmetryResult result;
  std::string log;
};
LoggedDetection detect_logged(const TriMesh& mesh, SymmetryOptions o = {}) {
  LoggedDetection d;
  o.log = [&d](const std::string& line) { d.log += line + "\n"; };
  d.result = detect_symmetries(mesh, o);
  return d;
}

// Both detections found one map beside the identity, the same one.
void expect_same_reflection(const LoggedDetection& with, const LoggedDetection& without) {
  ASSERT_EQ(with.result.symmetries.size(), 2u) << with.log;
  ASSERT_EQ(without.result.symmetries.size(), 2u) << without.log;
  EXPECT_EQ(with.result.symmetries[1].map, without.result.symmetries[1].map);
}

// A rule that refuses copies unprobed leaves the search as long and its one map the same.
void expect_same_search_and_reflection(const LoggedDetection& with, const LoggedDetection& without) {
  EXPECT_EQ(with.result.refined_candidates, without.result.refined_candidates) << with.log << without.log;
  expect_same_reflection(with, without);
}

// How often `what` occurs in `log`.
size_t count(const std::string& log, const std::string& what) {
  size_t n = 0;
  for (size_t at = log.find(what); at != std::string::npos; at = log.find(what, at + 1)) ++n;
  return n;
}

// The vertex distance maps the search had cached when it ended, from its log.
unsigned long maps_cached(const std::string& log) {
  const size_t at = log.find("vertex distance maps cached");
  const size_t from = log.rfind("; ", at);
  return at == std::string::npos || from == std::string::npos ? 0 : std::stoul(log.substr(from + 2));
}

// A rule that refuses copies unprobed (its log lines hold `refused`), on by default and off in
// `probed`: it refuses at least `at_least` candidates, each one that the probe finds a copy
// with the rule off, and the search and its map stay the same. Returns the vertex distance maps
// cached with the rule and without it.
std::pair<unsigned long, unsigned long> expect_copies_refused_unprobed(const TriMesh& mesh, const SymmetryOptions& probed,
                                                                       const std::string& refused, size_t at_least) {
  const LoggedDetection with = detect_logged(mesh), without = detect_logged(mesh, probed);
  EXPECT_GE(count(with.log, refused), at_least) << with.log;
  EXPECT_EQ(count(without.log, refused), 0u);
  EXPECT_EQ(count(with.log, refused), count(without.log, "a copy after the probe")) << with.log << without.log;
  expect_same_search_and_reflection(with, without);
  return {maps_cached(with.log), maps_cached(without.log)};
}

// d_C of a map of TOSCA shape `name` (5k) against its reflection's ground-truth pairs.
double tosca_reflection_d_c(const std::string& name, const TriMesh& mesh, const std::vector<int>& map,
                            double diameter) {
  const std::string corres = shared_data("tosca_r_bcicp/Dataset/TOSCA_Isometric/vtx_5k/corres");
  const GroundTruthPairs gt =
      read_ground_truth_pairs(corres + "/" + name + ".vts", corres + "/" + name + ".sym.vts", mesh.num_vertices());
  return evaluate_map(GeodesicSolver(mesh), map, gt, diameter).d_c;
}

// The "candidate K: refined, mean distortion D of the diameter, ..." lines of a detection log
// (or, with `prefix` "fallback candidate", the lines measuring the fallback's candidates).
struct RefinedCandidate {
  int number = 0;
  double distortion = 0;  ///< over the diameter
  std::string rest;       ///< what follows the distortion: torn edges and fixed area, or why unmeasured
};
std::vector<RefinedCandidate> refined_candidates_in(const std::string& log,
                                                    const std::string& prefix = "candidate") {
  std::vector<RefinedCandidate> out;
  std::istringstream lines(log);
  const std::string format =
      prefix + (prefix == "candidate" ? " %d: refined, " : " %d: ") + "mean distortion %lf of the diameter, %95[^\n]";
  for (std::string line; std::getline(lines, line);) {
    RefinedCandidate c;
    char rest[96] = "";
    if (line.rfind(prefix, 0) == 0 &&
        std::sscanf(line.c_str(), format.c_str(), &c.number, &c.distortion, rest) == 3) {
      c.rest = rest;
      out.push_back(c);
    }
  }
  return out;
}

// Both searches refined the same candidates (by number; with `under_cap_only`, those not
// above the cap) to the same distortions, and found the same one map.
void expect_same_refined_candidates(const LoggedDetection& with, const LoggedDetection& without,
                                    bool under_cap_only = false) {
  const auto refined = [under_cap_only](const std::string& log) {
    std::vector<RefinedCandidate> out;
    for (const RefinedCandidate& c : refined_candidates_in(log))
      if (!under_cap_only || c.rest.rfind("above the cap", 0) != 0) out.push_back(c);
    return out;
  };
  const std::vector<RefinedCandidate> a = refined(with.log), b = refined(without.log);
  ASSERT_EQ(a.size(), b.size()) << with.log << without.log;
  ASSERT_GE(a.size(), 1u);
  for (size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].number, b[k].number);
    EXPECT_EQ(a[k].distortion, b[k].distortion);
  }
  expect_same_reflection(with, without);
}

// Detections of the mesh at `path` by default and with a rule off (`rule_off`): the rule's log
// line (`marker`) occurs at least `at_least` times with it and never without.
struct RuleRuns {
  LoggedDetection with, without;
};
RuleRuns detect_with_and_without(const std::string& path, const SymmetryOptions& rule_off, const std::string& marker,
                                 size_t at_least) {
  const TriMesh mesh = read_mesh(path);
  RuleRuns r{detect_logged(mesh), detect_logged(mesh, rule_off)};
  EXPECT_GE(count(r.with.log, marker), at_least) << r.with.log;
  EXPECT_EQ(count(r.without.log, marker), 0u);
  return r;
}

// The rule saved vertex distance maps: fewer than `ratio` times as many as without it.
void expect_fewer_maps(const std::string& path, const RuleRuns& r, double ratio) {
  const unsigned long with = maps_cached(r.with.log), without = maps_cached(r.without.log);
  const std::string name = path.substr(path.find_last_of('/') + 1);
  std::printf("%s: %lu vertex distance maps with the rule, %lu without\n", name.c_str(), with, without);
  EXPECT_LT(with, ratio * without);
}

}  // namespace

TEST(Symmetry, PentapusHasAllTenElementsOfD5) {
  const GeneratedShape shape = make_pentapus();
  const TriMesh mesh(shape.V, shape.F);
  const SymmetryResult r = detect_symmetries(mesh);
  EXPECT_EQ(r.symmetries.size(), 10u);
  EXPECT_EQ(r.group.name, "D5");
  EXPECT_EQ(count_kind(r, "reflection"), 5);
  EXPECT_EQ(count_kind(r, "rotation"), 4);
  EXPECT_EQ(r.symmetries[0].kind, "identity");
  EXPECT_EQ(r.group.generators.size(), 2u);
  EXPECT_EQ(matched_symmetries(mesh, r, shape.symmetries, 0.01), 10);
}

// One of the pentapus's reflections is refined by the search into a GMDS local minimum (0.0021
// of the diameter, the other nine elements 0.0002). Re-seeded from the composition of two of
// them, it settles with the rest.
TEST(Symmetry, PentapusElementInALocalMinimumIsReseededFromItsFactors) {
  const GeneratedShape shape = make_pentapus();
  const TriMesh mesh(shape.V, shape.F);
  const auto worst_over_median = [](const SymmetryResult& r) {
    std::vector<double> d;
    for (size_t k = 1; k < r.symmetries.size(); ++k) d.push_back(r.symmetries[k].distortion_mean);
    std::sort(d.begin(), d.end());
    return d.back() / d[d.size() / 2];
  };
  SymmetryOptions plain;
  plain.reseed_factor = 0;
  const SymmetryResult before = detect_symmetries(mesh, plain);
  const auto [r, log] = detect_logged(mesh);
  std::printf("pentapus: worst element %.1f x the median without re-seeding, %.1f x with\n", worst_over_median(before),
              worst_over_median(r));
  ASSERT_EQ(before.symmetries.size(), 10u);
  ASSERT_EQ(r.symmetries.size(), 10u);
  EXPECT_GT(worst_over_median(before), 5);
  EXPECT_LT(worst_over_median(r), 2);
  EXPECT_NE(log.find("re-seeded"), std::string::npos) << log;
  EXPECT_EQ(r.group.name, "D5");
  EXPECT_EQ(matched_symmetries(mesh, r, shape.symmetries, 0.01), 10);
}

TEST(Symmetry, BentPentapusKeepsD5Intrinsically) {
  PentapusOptions o;
  o.bend = 0.6;
  const GeneratedShape shape = make_pentapus(o);
  const TriMesh mesh(shape.V, shape.F);
  const SymmetryResult r = detect_symmetries(mesh);
  EXPECT_EQ(r.group.name, "D5");
  EXPECT_EQ(matched_symmetries(mesh, r, shape.symmetries, 0.02), 10);
}

TEST(Symmetry, SquareWithABentCornerHasD4) {
  const GeneratedShape shape = make_bent_square();
  const TriMesh mesh(shape.V, shape.F);
  const SymmetryResult r = detect_symmetries(mesh);
  EXPECT_EQ(r.symmetries.size(), 8u);
  EXPECT_EQ(r.group.name, "D4");
  EXPECT_EQ(count_kind(r, "reflection"), 4 + 0);  // 4 reflections; the half turn is a rotation
  EXPECT_EQ(matched_symmetries(mesh, r, shape.symmetries, 0.01), 8);
  // Cayley table closes and each row is a permutation.
  for (const auto& row : r.group.cayley) {
    std::set<int> seen(row.begin(), row.end());
    EXPECT_EQ(seen.size(), row.size());
    EXPECT_EQ(seen.count(-1), 0u);
  }
}

TEST(Symmetry, HumanoidReflectionSurvivesBending) {
  // Shoulder bends only: the generator's elbow, knee and hip bends strain the tube walls by
  // 15-45% (its mirror map then distorts 0.007-0.011 of the diameter), and the detector rightly
  // prefers the mirror composed with the nearly isometric front/back flip of the thin body.
  for (bool posed : {false, true}) {
    HumanoidOptions o;
    if (posed) {
      o.left_arm_angle = 1.1;
      o.right_arm_angle = 0.35;
    }
    const GeneratedShape shape = make_humanoid(o);
    const TriMesh mesh(shape.V, shape.F);
    const SymmetryResult r = detect_symmetries(mesh);
    ASSERT_GE(r.symmetries.size(), 2u) << (posed ? "posed" : "rest");
    // The mirror permutation (index 1 of the generator's list) is among the detected maps.
    double best = 1e9;
    for (const auto& s : r.symmetries)
      if (s.orientation_reversing) best = std::min(best, map_error(mesh, s.map, shape.symmetries[1]));
    EXPECT_LT(best, 0.02) << (posed ? "posed" : "rest");
  }
}

TEST(Symmetry, LocalAsymmetryLocalisesAStretchedArm) {
  HumanoidOptions o;
  o.stretch_left_arm = 1.3;
  const GeneratedShape shape = make_humanoid(o);
  const TriMesh mesh(shape.V, shape.F);
  const SymmetryResult r = detect_symmetries(mesh);
  int reflection = -1;
  for (size_t k = 1; k < r.symmetries.size(); ++k)
    if (r.symmetries[k].orientation_reversing) reflection = static_cast<int>(k);
  ASSERT_GT(reflection, 0);
  // The arms are the parts farthest from the body axis (|x| large), left arm at x < 0.
  const Eigen::VectorXd& a = r.symmetries[reflection].local_asymmetry;
  int top;
  a.maxCoeff(&top);
  const double half_width = 0.5 * (mesh.V().col(0).maxCoeff() - mesh.V().col(0).minCoeff());
  double on_arms = 0, elsewhere = 0;
  int n_arms = 0, n_elsewhere = 0;
  for (int v = 0; v < mesh.num_vertices(); ++v)
    if (std::abs(mesh.V()(v, 0)) > 0.3 * half_width) {
      on_arms += a[v];
      ++n_arms;
    } else {
      elsewhere += a[v];
      ++n_elsewhere;
    }
  on_arms /= n_arms;
  elsewhere /= n_elsewhere;
  std::printf("highest local asymmetry at x = %.3f (half width %.3f); mean %.4f on the arms, %.4f elsewhere\n",
              mesh.V()(top, 0), half_width, on_arms, elsewhere);
  EXPECT_GT(std::abs(mesh.V()(top, 0)), 0.3 * half_width);
  EXPECT_GT(on_arms, 2 * elsewhere);
  // The global asymmetry is the paper's max form: at least every local (mean) value.
  EXPECT_GE(r.symmetries[reflection].global_asymmetry, a.maxCoeff());
}

TEST(Symmetry, LocalAsymmetryIsZeroForTheIdentityAndChecksSizes) {
  const MatrixXfR S = MatrixXfR::Random(4, 6).cwiseAbs();
  const std::vector<int> identity{0, 1, 2, 3, 4, 5};
  double global = -1;
  EXPECT_EQ(local_asymmetry(S, S, identity, &global).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(global, 0.0);
  // Images shifted by 1 everywhere: every vertex's mean error is 1, the global max too.
  const MatrixXfR shifted = (S.array() + 1.0f).matrix();
  const Eigen::VectorXd a = local_asymmetry(S, shifted, identity, &global);
  EXPECT_NEAR(a.minCoeff(), 1.0, 1e-6);
  EXPECT_NEAR(a.maxCoeff(), 1.0, 1e-6);
  EXPECT_NEAR(global, 1.0, 1e-6);
  EXPECT_THROW(local_asymmetry(S, S.topRows(3), identity), InvalidInput);
  EXPECT_THROW(local_asymmetry(S, S, {0, 1, 2}), InvalidInput);
  EXPECT_THROW(local_asymmetry(S, S, {0, 1, 2, 3, 4, 6}), InvalidInput);
}

// The identity's images (image maps = sample maps) give back every vertex, in full and for a
// subset; maps of other sizes and vertices out of range are refused.
TEST(Symmetry, DenseMapOfTheIdentityIsTheIdentityAndChecksSizes) {
  // Distances on a line: vertex w at position w, samples at 0, 3 and 7.
  const int n = 9;
  MatrixXfR S(3, n);
  const int at[3] = {0, 3, 7};
  for (int i = 0; i < 3; ++i)
    for (int w = 0; w < n; ++w) S(i, w) = static_cast<float>(std::abs(w - at[i]));
  std::vector<int> identity(n);
  std::iota(identity.begin(), identity.end(), 0);
  EXPECT_EQ(dense_map(S, S, 3, 0.5), identity);
  EXPECT_EQ(dense_map_at(S, S, 2, 0.5, {8, 1, 5}), (std::vector<int>{8, 1, 5}));
  EXPECT_TRUE(dense_map_at(S, S, 2, 0.5, {}).empty());
  EXPECT_THROW(dense_map(S, S.topRows(2), 3, 0.5), InvalidInput);
  EXPECT_THROW(dense_map_at(S, S, 3, 0.5, {0, n}), InvalidInput);
  EXPECT_THROW(dense_map_at(MatrixXfR(0, n), MatrixXfR(0, n), 3, 0.5, {0}), InvalidInput);
}

TEST(Symmetry, DenseMapIsTheLeastSquaresFitInTheAnnulus) {
  // Against an exhaustive search written out here: for every vertex v, the candidates are the
  // vertices w with |d(g(x_i0), w) - d(v, x_i0)| <= margin (i0 = v's nearest sample; the
  // margin doubled while none is), and the image is one of least residual over v's K nearest
  // samples. The image maps are those of a pentapus rotation, one sample image nudged.
  const GeneratedShape shape = make_pentapus();
  const TriMesh mesh(shape.V, shape.F);
  const GeodesicSolver solver(mesh);
  const FarthestPointSamples fps = farthest_point_samples(solver, 24);
  const SymmetryResult r = detect_symmetries(mesh);
  ASSERT_GE(r.symmetries.size(), 2u);
  std::vector<int> images;
  for (int x : fps.samples) images.push_back(r.symmetries[1].map[x]);
  images[3] = mesh.vertex_neighbors()[mesh.vv_offsets()[images[3]]];
  const MatrixXfR I = solver.distance_matrix(images);
  const int n = mesh.num_vertices(), M = static_cast<int>(fps.samples.size());
  std::vector<int> all(n);
  std::iota(all.begin(), all.end(), 0);
  const double R = fps.covering_radius;
  for (const int K : {M, 5, 0}) {  // 0: all M
    for (const double margin : {0.5 * R, 0.001 * R, std::numeric_limits<double>::infinity()}) {
      SCOPED_TRACE("K " + std::to_string(K) + ", margin " + std::to_string(margin / R) + " R");
      const std::vector<int> map = dense_map_at(fps.maps, I, K, margin, all);
      ASSERT_EQ(static_cast<int>(map.size()), n);
      int widened = 0;
      for (int v = 0; v < n; ++v) {
        std::vector<std::pair<float, int>> near;
        for (int i = 0; i < M; ++i) near.push_back({fps.maps(i, v), i});
        std::sort(near.begin(), near.end());
        const int i0 = near[0].second;
        const auto residual = [&](int w) {
          double e = 0;
          for (int k = 0; k < (K > 0 ? K : M); ++k) e += std::pow(double(near[k].first) - double(I(near[k].second, w)), 2);
          return e;
        };
        double least = std::numeric_limits<double>::infinity(), reach = margin;
        for (; least == std::numeric_limits<double>::infinity(); reach *= 2) {
          for (int w = 0; w < n; ++w)
            if (std::abs(double(I(i0, w)) - near[0].first) <= reach * (1 + 1e-6)) least = std::min(least, residual(w));
        }
        reach /= 2;
        widened += reach > margin;
        ASSERT_LE(std::abs(double(I(i0, map[v])) - near[0].first), reach * (1 + 1e-6) + 1e-6) << "vertex " << v;
        ASSERT_LE(residual(map[v]), least * (1 + 1e-9) + 1e-12) << "vertex " << v;
      }
      if (margin < 0.1 * R) {
        EXPECT_GT(widened, 0);  // the narrow annulus was empty somewhere
      }
    }
  }
}

TEST(Symmetry, TorusIsContinuous) {
  const GeneratedShape shape = make_torus();
  const TriMesh mesh(shape.V, shape.F);
  const SymmetryResult r = detect_symmetries(mesh);
  EXPECT_EQ(r.group.name, "continuous");
  EXPECT_GE(r.symmetries.size(), 8u);
}

TEST(Symmetry, DeterministicForTheSameInput) {
  const GeneratedShape shape = make_bent_square();
  const TriMesh mesh(shape.V, shape.F);
  const SymmetryResult a = detect_symmetries(mesh), b = detect_symmetries(mesh);
  ASSERT_EQ(a.symmetries.size(), b.symmetries.size());
  for (size_t k = 0; k < a.symmetries.size(); ++k) EXPECT_EQ(a.symmetries[k].map, b.symmetries[k].map);
}

namespace {

CorrespondenceError reflection_error(const std::string& mesh_path, const std::string& corres,
                                     const std::string& name, SymmetryResult& r) {
  const TriMesh mesh = read_mesh(mesh_path);
  r = detect_symmetries(mesh);
  int best = -1;
  for (size_t k = 1; k < r.symmetries.size(); ++k)
    if (r.symmetries[k].orientation_reversing &&
        (best < 0 || r.symmetries[k].distortion_mean < r.symmetries[best].distortion_mean))
      best = static_cast<int>(k);
  if (best < 0) return {};
  const GroundTruthPairs gt = read_ground_truth_pairs(corres + "/" + name + ".vts",
                                                      corres + "/" + name + ".sym.vts", mesh.num_vertices());
  const GeodesicSolver solver(mesh);
  return evaluate_map(solver, r.symmetries[best].map, gt, r.diameter);
}

}  // namespace

// Issue target: d_C <= 0.009 and >= 95% of pairs within 0.05 sqrt(area) on the dense map.
TEST(SymmetryRealData, ToscaReflectionsMeetThePapersFigure) {
  // michael0 and david0 reach d_C 0.0065 and 0.0053 but only 93% and 94.5% within (see notes).
  for (const char* name : {"victoria0", "cat0", "wolf0", "horse0"}) {
    const std::string path = tosca(name);
    ISOSYM_REQUIRE_SHARED(path);
    SymmetryResult r;
    const auto e = reflection_error(
        path, shared_data("tosca_r_bcicp/Dataset/TOSCA_Isometric/vtx_5k/corres"), name, r);
    ASSERT_FALSE(e.within.empty()) << name << ": no reflection found";
    std::printf("%s: d_C %.5f, within 0.05: %.3f, %zu symmetries\n", name, e.d_c, e.within[2],
                r.symmetries.size());
    EXPECT_LE(e.d_c, 0.009) << name;
    EXPECT_GE(e.within[2], 0.95) << name;
  }
}

// FAUST: the reflection is found, but its d_C (about 0.015) is above the paper's 0.009; this
// test pins what is achieved so a regression shows (see the issue notes).
TEST(SymmetryRealData, FaustReflectionFound) {
  const std::string path = shared_data("faust_r_bcicp/Dataset/FAUST/vtx_5k/tr_reg_010.off");
  ISOSYM_REQUIRE_SHARED(path);
  SymmetryResult r;
  const auto e = reflection_error(path, shared_data("faust_r_bcicp/Dataset/FAUST/vtx_5k/corres"),
                                  "tr_reg_010", r);
  ASSERT_FALSE(e.within.empty()) << "no reflection found";
  std::printf("tr_reg_010: d_C %.5f, within 0.05: %.3f\n", e.d_c, e.within[2]);
  EXPECT_LE(e.d_c, 0.02);
  EXPECT_GE(e.within[2], 0.9);
}

// TOSCA's non-isometric gorilla_02: its reflection is the least distorted map the search
// refines, at mean sample distortion 0.0155 of the diameter, above the 0.012 cap (spurious
// maps sit from 0.010 up). Nothing else passes, so it is accepted alone under the fallback cap;
// with no fallback the shape reads C1.
TEST(SymmetryRealData, GorillaReflectionAcceptedUnderTheFallbackCap) {
  const std::string path = shared_data("tosca_r_bcicp/Dataset/TOSCA_nonIsometric/vtx_5k/8_gorilla_02.off");
  ISOSYM_REQUIRE_SHARED(path);
  const std::string corres = shared_data("tosca_r_bcicp/Dataset/TOSCA_nonIsometric/vtx_5k/corres");
  SymmetryResult r;
  const auto e = reflection_error(path, corres, "8_gorilla_02", r);
  ASSERT_FALSE(e.within.empty()) << "no reflection found";
  std::printf("8_gorilla_02: d_C %.5f, within 0.05: %.3f, distortion %.4f\n", e.d_c, e.within[2],
              r.symmetries[1].distortion_mean / r.diameter);
  EXPECT_EQ(r.group.name, "C2");
  EXPECT_GT(r.symmetries[1].distortion_mean, 0.012 * r.diameter);
  EXPECT_LT(e.d_c, 0.06);  // 0.043 measured before the polish (0.027 after it)
  SymmetryOptions no_fallback;
  no_fallback.accept_fallback_cap = 0;
  EXPECT_EQ(detect_symmetries(read_mesh(path), no_fallback).group.name, "C1");
}

TEST(SymmetryRealData, CatFallbackIsTheMapThatTearsNothing) {
  // TOSCA cat2's least distorted map (0.0123 of the diameter) reflects the body but maps each
  // front leg onto itself, a fold that tears the dense map at the shoulders; its reflection
  // (0.014) tears nothing. Both are above the cap: the fallback is the one that tears less.
  const std::string path = tosca("cat2");
  ISOSYM_REQUIRE_SHARED(path);
  const TriMesh mesh = read_mesh(path);
  const auto [r, log] = detect_logged(mesh);
  ASSERT_EQ(r.symmetries.size(), 2u) << log;
  EXPECT_EQ(r.group.name, "C2");
  EXPECT_EQ(r.symmetries[1].seam_edges, 0);
  // The candidates above the cap got their dense maps only once the search had ended with
  // none under it, each of them then. One less distorted than the map taken, but torn, was
  // passed over.
  const std::vector<RefinedCandidate> deferred = refined_candidates_in(log, "fallback candidate");
  size_t waiting = 0;
  for (const RefinedCandidate& c : refined_candidates_in(log)) {
    if (c.rest.find("dense map deferred") == std::string::npos) continue;
    EXPECT_GT(c.distortion, SymmetryOptions{}.accept_cap);
    ASSERT_LT(waiting, deferred.size()) << log;
    EXPECT_EQ(deferred[waiting].number, c.number);
    EXPECT_NEAR(deferred[waiting].distortion, c.distortion, 1e-12);
    ++waiting;
  }
  EXPECT_EQ(waiting, deferred.size()) << log;
  EXPECT_GE(waiting, 2u) << log;
  EXPECT_LT(log.find("accepted 0 of 0 refined"), log.find("\nfallback candidate")) << log;
  bool passed_over = false;
  for (const RefinedCandidate& c : deferred) {
    int torn = 0;
    ASSERT_EQ(std::sscanf(c.rest.c_str(), "%d torn edges", &torn), 1) << c.rest;
    passed_over = passed_over || (torn > 0 && c.distortion * r.diameter < r.symmetries[1].distortion_mean);
  }
  EXPECT_TRUE(passed_over) << log;
  const double d_c = tosca_reflection_d_c("cat2", mesh, r.symmetries[1].map, r.diameter);
  std::printf("cat2: fallback map at %.4f of the diameter, d_C %.4f\n", r.symmetries[1].distortion_mean / r.diameter,
              d_c);
  EXPECT_LT(d_c, 0.035);  // 0.027 measured; the fold scores 0.047
}

// TOSCA david1's search refines eight maps above the cap (0.0129-0.0137 of the diameter)
// before its reflection (0.0119), five of them copies of the others (without the copy rule
// below). While nothing is under the cap each could be the fallback, so each waits with its
// sample images; once the reflection passes, none is needed and none gets a dense map.
TEST(SymmetryRealData, FallbackCandidatesGetNoDenseMapWhenAMapUnderTheCapFollows) {
  const std::string path = tosca("david1");
  ISOSYM_REQUIRE_SHARED(path);
  const TriMesh mesh = read_mesh(path);
  SymmetryOptions refine_copies;
  refine_copies.above_cap_copy_radius = 0;
  const auto [r, log] = detect_logged(mesh, refine_copies);
  ASSERT_EQ(r.symmetries.size(), 2u) << log;
  EXPECT_EQ(r.group.name, "C2");
  int deferred = 0;
  for (const RefinedCandidate& c : refined_candidates_in(log))
    deferred += c.rest.find("dense map deferred") != std::string::npos;
  std::printf("david1: %d candidates waited as fallbacks, %zu measured\n", deferred,
              refined_candidates_in(log, "fallback candidate").size());
  EXPECT_GE(deferred, 5) << log;
  EXPECT_EQ(count(log, "\nfallback candidate "), 0u) << log;
  EXPECT_LE(r.symmetries[1].distortion_mean, SymmetryOptions{}.accept_cap * r.diameter);
  // The reflection, not a wrong map (those score 0.2 and more): 0.061 as detected, 0.019 after
  // the default pipeline's polish.
  EXPECT_LT(tosca_reflection_d_c("david1", mesh, r.symmetries[1].map, r.diameter), 0.1);
}

// After the probe, copies of a map refined to above the cap lie 0.12-0.24 δ from it and end
// within 0.0002 of the diameter of its distortion; distinct maps lie 0.37 δ and more apart
// (david1's reflection 0.37 δ from the map refined before it). Skipped as copies, they cost a
// probe, not a refinement, and the reflection found is the same.
TEST(SymmetryRealData, CopiesOfMapsAboveTheCapAreNotRefinedAgain) {
  const std::string path = tosca("david1");
  ISOSYM_REQUIRE_SHARED(path);
  const TriMesh mesh = read_mesh(path);
  // Every copy probed (most are refused unprobed by default, see
  // CopiesOfAMapAboveTheCapAreRefusedUnprobed), so that the probe is what finds them.
  SymmetryOptions probe_copies;
  probe_copies.above_cap_near_copy_agreement = 0;
  const LoggedDetection skipping = detect_logged(mesh, probe_copies);
  SymmetryOptions refine_copies = probe_copies;
  refine_copies.above_cap_copy_radius = 0;
  const LoggedDetection refining = detect_logged(mesh, refine_copies);
  const auto above_cap = [](const std::string& log) {
    size_t n = 0;
    for (const RefinedCandidate& c : refined_candidates_in(log)) n += c.rest.find("above the cap") == 0;
    return n;
  };
  const size_t copies = count(skipping.log, ": a copy after the probe");
  std::printf("david1: %zu maps refined above the cap and %zu copies after the probe; %zu and %zu without the rule; "
              "%lu and %lu distance maps\n",
              above_cap(skipping.log), copies, above_cap(refining.log), count(refining.log, ": a copy after the probe"),
              maps_cached(skipping.log), maps_cached(refining.log));
  EXPECT_EQ(count(refining.log, ": a copy after the probe"), 0u) << refining.log;
  EXPECT_GE(copies, 5u) << skipping.log;
  EXPECT_LE(2 * above_cap(skipping.log), above_cap(refining.log)) << skipping.log << refining.log;
  EXPECT_LT(maps_cached(skipping.log), maps_cached(refining.log));
  ASSERT_EQ(skipping.result.symmetries.size(), 2u) << skipping.log;
  ASSERT_EQ(refining.result.symmetries.size(), 2u) << refining.log;
  EXPECT_EQ(skipping.result.symmetries[1].map, refining.result.symmetries[1].map);
}

// TOSCA david0's search refines a dozen piecewise maps after its reflection (0.012-0.015 of
// the diameter): above the cap, with a map already under it, none can be kept or be the
// fallback, and they are measured on the samples only (refined all: by default the copies
// among them are not, see CopiesOfMapsAboveTheCapAreNotRefinedAgain).
TEST(SymmetryRealData, MapsAboveTheCapGetNoDenseMapOnceOneIsUnderIt) {
  const std::string path = tosca("david0");
  ISOSYM_REQUIRE_SHARED(path);
  const TriMesh mesh = read_mesh(path);
  SymmetryOptions o;
  o.above_cap_copy_radius = 0;
  const auto [r, log] = detect_logged(mesh, o);
  ASSERT_EQ(r.symmetries.size(), 2u) << log;
  int unmeasured = 0, measured = 0;
  bool under_cap_seen = false;
  for (const RefinedCandidate& c : refined_candidates_in(log)) {
    if (c.rest.find("no dense map") != std::string::npos) {
      ++unmeasured;
      EXPECT_GT(c.distortion, o.accept_cap) << c.rest;
      EXPECT_TRUE(under_cap_seen) << "skipped before any map was under the cap, at " << c.distortion;
    } else {
      ++measured;
      under_cap_seen = under_cap_seen || c.distortion <= o.accept_cap;
    }
  }
  std::printf("david0: %d refined candidates without a dense map, %d with\n", unmeasured, measured);
  EXPECT_GE(unmeasured, 5) << log;
  // 0.0043 as detected (0.0015 after the default pipeline's polish).
  EXPECT_LT(tosca_reflection_d_c("david0", mesh, r.symmetries[1].map, r.diameter), 0.009);
}

// michael0's search ranks 12 coarse copies of its reflection after it. Each agrees with the
// refined reflection within 2R at >= 0.95 of the samples, and is refused without the GMDS
// probe that would have found it a copy: the same candidates, refused alike, and the same map,
// for a third fewer vertex distance maps.
TEST(SymmetryRealData, CopiesNearAMapFoundAreRefusedUnprobed) {
  const std::string path = tosca("michael0");
  ISOSYM_REQUIRE_SHARED(path);
  SymmetryOptions probed;
  probed.near_copy_agreement = 0;
  const auto [with, without] = expect_copies_refused_unprobed(read_mesh(path), probed, "of a map found at", 10);
  std::printf("michael0: %lu vertex distance maps with the rule, %lu with every copy probed\n", with, without);
  EXPECT_LT(with, 0.8 * without);
}

// TOSCA cat2's reflection refines to just above the cap, and four later coarse maps are its
// copies: refused without their probe, the search refines as many candidates and ends with the
// same map.
TEST(SymmetryRealData, CopiesOfAMapAboveTheCapAreRefusedUnprobed) {
  const std::string path = tosca("cat2");
  ISOSYM_REQUIRE_SHARED(path);
  SymmetryOptions probed;
  probed.above_cap_near_copy_agreement = 0;
  const auto [with, without] =
      expect_copies_refused_unprobed(read_mesh(path), probed, "of a map refined above the cap at", 4);
  std::printf("cat2: %lu vertex distance maps with the rule, %lu with every copy probed\n", with, without);
  EXPECT_LT(with, without);
}

// TOSCA cat2's last four probed candidates end 1.4-1.7 times the probe's limit above it. After
// two of the probe's six GMDS steps three of them are already over 1.25 times it, and stopped
// there (the fourth is then refused unprobed, as near one of those three). The candidates that
// pass the probe, their distortions and the map found stay the same.
TEST(SymmetryRealData, ProbesFarOverTheLimitStopEarly) {
  const std::string path = tosca("cat2");
  ISOSYM_REQUIRE_SHARED(path);
  SymmetryOptions full_probes;
  full_probes.probe_early_iterations = 0;
  const RuleRuns r = detect_with_and_without(path, full_probes, "times the limit: stopped", 3);
  EXPECT_LE(count(r.with.log, "rejected by the probe"), count(r.without.log, "rejected by the probe"));
  expect_same_refined_candidates(r.with, r.without);
  expect_fewer_maps(path, r, 0.9);
}

// TOSCA cat1's coarse maps 3-9 are copies of its reflection (candidate 1), and after two of the
// probe's steps each already passes the copy test that the whole probe applies: stopped there,
// with the candidates refined, their distortions and the map found the same.
TEST(SymmetryRealData, ProbesOfCopiesStopEarly) {
  const std::string path = tosca("cat1");
  ISOSYM_REQUIRE_SHARED(path);
  SymmetryOptions full_probes;
  full_probes.probe_early_copies = false;
  const RuleRuns r = detect_with_and_without(path, full_probes, "GMDS steps, a copy: stopped", 5);
  EXPECT_EQ(count(r.with.log, "a copy after the probe"), count(r.without.log, "a copy after the probe"));
  expect_same_refined_candidates(r.with, r.without);
  expect_fewer_maps(path, r, 0.97);
}

// TOSCA david1's reflection is its candidate 9; after it, two candidates are 1.3-1.35 times
// accept_cap after the probe. With a map under the cap found, no fallback can be taken, so they
// are measured as they are instead of refined on to 1.3 times the cap; the candidates under the
// cap and the map found stay the same.
TEST(SymmetryRealData, ProbesFarAboveTheCapAreNotRefinedOnceAMapIsFound) {
  const std::string path = tosca("david1");
  ISOSYM_REQUIRE_SHARED(path);
  SymmetryOptions refined;
  refined.probe_refine_factor = 0;
  const RuleRuns r = detect_with_and_without(path, refined, "measured as it is", 2);
  expect_same_refined_candidates(r.with, r.without, true);
  expect_fewer_maps(path, r, 0.97);
}

// SHREC'07 human 9 is far from isometric at the arms (its arm landmarks' distortion under the
// left-right swap is 0.027 of the diameter). Its least distorted refined maps (0.011) swap the
// legs and keep the rest of the body in place: piecewise, no isometry, and until the
// fixed-patch rule it read C2 by such a "rotation". Now every map kept is orientation reversing,
// keeps no patch in place, and sends each leg landmark to its partner.
TEST(SymmetryRealData, HumanWithOnlyItsLegsSwappedIsNoSymmetry) {
  ISOSYM_REQUIRE_SHARED(shrec07(9));
  const TriMesh mesh = read_mesh(shrec07(9));
  const GeodesicSolver solver(mesh);
  const LandmarkOrbits orbits = shrec07_orbits(9, 1, mesh.num_vertices());
  MethodOptions options;
  options.isosym.max_fixed_patch = 2;  // never: the rule off, in the detection
  options.zoomout.max_fixed_patch = 2;  // and in the polish
  const SymmetryResult without = detect_symmetries_with("isosym", mesh, options);
  double worst_patch = 0;
  for (size_t k = 1; k < without.symmetries.size(); ++k) worst_patch = std::max(worst_patch, without.symmetries[k].fixed_patch);
  std::printf("rule off: %s, largest area kept in place %.3f\n", without.group.name.c_str(), worst_patch);
  EXPECT_GT(worst_patch, 0.3);

  const SymmetryResult r = detect_symmetries_with("isosym", mesh);
  ASSERT_GE(r.symmetries.size(), 2u);
  for (size_t k = 1; k < r.symmetries.size(); ++k) {
    const Symmetry& s = r.symmetries[k];
    std::printf("symmetry %zu: %s, %.3f of the area kept in place\n", k, s.kind.c_str(), s.fixed_patch);
    EXPECT_EQ(s.kind, "reflection");
    EXPECT_LE(s.fixed_patch, 0.1);
    // Landmarks 0-9 lie on the legs, in left-right pairs (2l, 2l + 1).
    for (int l = 0; l < 10; ++l) {
      const int partner = orbits.landmarks[l ^ 1];
      const double error = solver.distances_from({partner})[s.map[orbits.landmarks[l]]] / r.diameter;
      EXPECT_LT(error, 0.05) << "leg landmark " << l;
    }
  }
}

// SHREC'07 octopus 124's legs come in two lengths with 0.1 of spread within each, so its
// symmetries' pair distortions exceed 2.5 R: nothing is found there. Searched again at 3.5 R,
// its half turn is, and its reflection s5 at 1.6 times the half turn's distortion.
TEST(SymmetryRealData, OctopusWithUnequalLegsIsSearchedAgainWithAWiderEpsilon) {
  const std::string path = shrec07(124);
  ISOSYM_REQUIRE_SHARED(path);
  const TriMesh mesh = read_mesh(path);
  SymmetryOptions once;
  once.epsilon_retry_factor = 0;
  const SymmetryResult narrow = detect_symmetries(mesh, once);
  SymmetryOptions o;
  std::string log;
  o.log = [&log](const std::string& line) { log += line + "\n"; };
  int samplings = 0;
  const SymmetryResult r = detect_symmetries(mesh, o, [&samplings](std::string_view stage, double) {
    samplings += stage == "sampling";
    return true;
  });
  std::printf("octopus 124: %s at 2.5 R, %s (%zu maps) with the retry, epsilon %.3f R\n", narrow.group.name.c_str(),
              r.group.name.c_str(), r.symmetries.size(), r.epsilon / r.covering_radius);
  EXPECT_EQ(narrow.group.name, "C1");
  ASSERT_GT(r.symmetries.size(), 1u) << log;
  EXPECT_NE(log.find("searched again at 3.50 R"), std::string::npos) << log;
  EXPECT_NEAR(r.epsilon, 3.5 * r.covering_radius, 1e-9 * r.diameter);
  int turns = 0;  // the half turn among them
  for (size_t k = 1; k < r.symmetries.size(); ++k) turns += !r.symmetries[k].orientation_reversing;
  EXPECT_GE(turns, 1);
  EXPECT_GT(r.timings_s.at("epsilon_retry"), 0);
  // The retry reuses the samples, descriptors and cached distance maps: one sampling, and the
  // same maps as a search at 3.5 R from the start with the retry's acceptance.
  EXPECT_EQ(samplings, 1);
  SymmetryOptions at_three;
  at_three.epsilon_factor = 3.5;
  at_three.accept_relative = o.retry_accept_relative;
  at_three.accept_fallback_cap = 0;
  at_three.epsilon_retry_factor = 0;
  const SymmetryResult direct = detect_symmetries(mesh, at_three);
  ASSERT_EQ(direct.symmetries.size(), r.symmetries.size());
  for (size_t k = 0; k < r.symmetries.size(); ++k) EXPECT_EQ(direct.symmetries[k].map, r.symmetries[k].map) << k;
  // An explicit ε is used as given.
  SymmetryOptions fixed;
  fixed.epsilon_relative = narrow.epsilon / narrow.diameter;
  EXPECT_EQ(detect_symmetries(mesh, fixed).symmetries.size(), 1u);
  // The default pipeline (its polish and group rules over these maps): the half turn, the
  // reflection s5 that the retry's wider relative acceptance lets in, and their composition.
  const SymmetryResult polished = detect_symmetries_with("isosym", mesh);
  EXPECT_EQ(polished.group.name, "C2xC2");
  EXPECT_EQ(polished.symmetries.size(), 4u);
}

// SHREC'07 octopus 124 at 5k: the search keeps two maps of the half turn and two of one
// reflection (6 maps), one of each pair swapping two legs of unequal length the wrong way, so
// each product lands near both and the table is no group ("inconsistent"). Of the six, the four
// whose products agree with them are kept: C2xC2, every element the landmarks support realised
// once, by the paper's pipeline and by the default one (its polish then tears one reflection,
// and the composition of the other two takes its place).
TEST(SymmetryRealData, OctopusKeepsTheMapsItsProductsAgreeWith) {
  const std::string path = shrec07(124);
  ISOSYM_REQUIRE_SHARED(path);
  const TriMesh mesh = read_mesh(path);
  const auto [r, log] = detect_logged(mesh);
  SymmetryOptions every_map;
  every_map.consistent_group = false;
  const SymmetryResult all = detect_symmetries(mesh, every_map);
  MethodOptions mo;
  const SymmetryResult polished = detect_symmetries_with("isosym", mesh, mo);

  const LandmarkElements elements(mesh, shrec07_orbits(124, 7, mesh.num_vertices()), 7, r.diameter);
  const int supported = elements.supported;
  const LandmarkMapsScore kept = elements.score(r), every = elements.score(all), final_maps = elements.score(polished);
  std::printf("octopus 124: every map %s (%zu maps, %d of %d supported elements), consistent %s (%zu, %d), "
              "polished %s (%zu, %d)\n",
              all.group.name.c_str(), all.symmetries.size(), every.supported_found, supported, r.group.name.c_str(),
              r.symmetries.size(), kept.supported_found, polished.group.name.c_str(), polished.symmetries.size(),
              final_maps.supported_found);
  EXPECT_EQ(supported, 4);
  EXPECT_EQ(all.group.name, "inconsistent");
  EXPECT_GT(all.symmetries.size(), 4u);
  EXPECT_EQ(r.group.name, "C2xC2") << log;
  EXPECT_TRUE(r.group.is_group);
  ASSERT_EQ(r.symmetries.size(), 4u);
  EXPECT_NE(log.find("duplicates an element the others compose to: dropped"), std::string::npos) << log;
  // Each kept map realises its own supported element; every dropped one realised none.
  EXPECT_EQ(kept.supported_found, 4);
  for (size_t k = 0; k < kept.matches.size(); ++k) EXPECT_GE(kept.matches[k].element, 0) << k;
  int realising_none = 0;
  for (const auto& m : every.matches) realising_none += m.element < 0;
  EXPECT_EQ(realising_none, static_cast<int>(all.symmetries.size()) - 4);
  // Every kept map is one of the maps found without the rule.
  for (const Symmetry& s : r.symmetries) {
    bool among = false;
    for (const Symmetry& t : all.symmetries) among |= s.map == t.map;
    EXPECT_TRUE(among);
  }
  EXPECT_EQ(polished.group.name, "C2xC2");
  EXPECT_EQ(final_maps.supported_found, 4);
}

namespace {

// The SHREC'07 octopus 121 and what each found map does to its 18 landmarks (8 legs of two
// landmarks, legs numbered in order round the body, and two fixed ones): the leg permutation
// p(l) = image leg of leg l's tip, -1 when the map is not a permutation of the landmarks
// that keeps the orbits.
struct OctopusMaps {
  SymmetryResult r;
  std::vector<std::vector<int>> legs;  // per symmetry
};
OctopusMaps octopus_maps(const SymmetryOptions& options) {
  const std::string dir = shared_data("shrec07_watertight_bim/Trilateral/Mesh/SCB/Data/watertight_shrec07/");
  const TriMesh mesh = read_mesh(dir + "Meshes/121.off");
  const GeodesicSolver solver(mesh);
  const LandmarkOrbits orbits =
      read_landmark_orbits(dir + "Corrs/121.vts", dir + "Corrs/7.sym.info", mesh.num_vertices());
  OctopusMaps out;
  out.r = detect_symmetries(mesh, options);
  for (const auto& s : out.r.symmetries) {
    const LandmarkCheck c = check_landmark_orbits(solver, s.map, orbits);
    std::vector<int> p(8, -1);
    if (c.maps_orbits && c.permutes)
      for (int l = 0; l < 8; ++l) p[l] = (c.image_landmark[2 * l + 1] - 1) / 2;
    out.legs.push_back(p);
  }
  return out;
}
// The dihedral element a leg permutation is: "r<j>" for l -> l + j, "s<j>" for l -> j - l,
// "" for none (or not a permutation).
std::string dihedral_element(const std::vector<int>& p) {
  bool rot = p[0] >= 0, ref = p[0] >= 0;
  for (int l = 0; l < 8; ++l) {
    rot = rot && p[l] == (p[0] + l) % 8;
    ref = ref && p[l] == (p[0] - l + 8) % 8;
  }
  if (!rot && !ref) return "";
  std::string e(1, rot ? 'r' : 's');  // (not "r" + ...: GCC 12 warns -Wrestrict on that)
  e += std::to_string(p[0]);
  return e;
}

}  // namespace

// Issue 3: the octopus' rotations. The mesh is far from 8-fold symmetric: maps interpolated
// from the landmarks and refined by GMDS have mean distortion 0.0086-0.0097 for the half turn
// r4 and the reflections s1, s5, but 0.027-0.045 for the other 12 elements of D8 (see the
// notes), so those are not approximate isometries of this shape. At the defaults all four
// that it supports are found, each permuting the legs as a whole. (The half turn needs the
// branch and bound's any-sample completion: two of its anchors' images are not among their
// 16 descriptor candidates; s1 then comes by composition.)
TEST(SymmetryRealData, OctopusDihedralElementsPermuteTheLegs) {
  ISOSYM_REQUIRE_SHARED(shrec07(121));
  const OctopusMaps m = octopus_maps(SymmetryOptions{});
  std::set<std::string> elements;
  for (size_t k = 0; k < m.legs.size(); ++k) {
    const std::string e = dihedral_element(m.legs[k]);
    std::printf("  map %zu: %s, mean distortion %.4f, legs %s\n", k, m.r.symmetries[k].kind.c_str(),
                m.r.symmetries[k].distortion_mean / m.r.diameter, e.empty() ? "-" : e.c_str());
    if (!e.empty()) elements.insert(e);
    // A reflection of the legs reverses orientation, a rotation keeps it.
    if (!e.empty() && k > 0) {
      EXPECT_EQ(e[0] == 's', m.r.symmetries[k].orientation_reversing) << e;
    }
  }
  EXPECT_TRUE(elements.count("r0"));  // the identity
  EXPECT_TRUE(elements.count("r4"));
  EXPECT_TRUE(elements.count("s1"));
  EXPECT_TRUE(elements.count("s5"));
}

TEST(OrientationRepair, RestoresAReflectionFoldedOntoTheIdentity) {
  const GeneratedShape shape = make_humanoid({});
  const TriMesh mesh(shape.V, shape.F);
  const GeodesicSolver solver(mesh);
  const std::vector<int>& mirror = shape.symmetries[1];
  const double diameter = approximate_geodesic_diameter(solver);
  // The exact mirror turns every face the other way.
  int wrong = -1;
  wrongly_oriented_vertices(mesh, mirror, true, &wrong);
  EXPECT_LT(wrong, mesh.num_faces() / 100);
  // Fold a ball on the mirror plane onto the identity (where mirror and identity agree on the
  // plane itself, as a dense map near a reflection's fixed curve can).
  int centre = 0;
  for (int v = 1; v < mesh.num_vertices(); ++v)
    if (std::abs(mesh.V()(v, 0)) < std::abs(mesh.V()(centre, 0))) centre = v;
  const Eigen::VectorXd d = solver.distances_from({centre});
  std::vector<int> folded = mirror;
  int in_ball = 0;
  for (int v = 0; v < mesh.num_vertices(); ++v)
    if (d[v] < 0.08 * diameter) {
      folded[v] = v;
      ++in_ball;
    }
  ASSERT_GT(in_ball, 30);
  const std::vector<char> flagged = wrongly_oriented_vertices(mesh, folded, true, &wrong);
  int flagged_in = 0, flagged_out = 0;
  for (int v = 0; v < mesh.num_vertices(); ++v)
    if (flagged[v]) ++(d[v] < 0.08 * diameter ? flagged_in : flagged_out);
  std::printf("ball %d vertices: flagged %d inside, %d outside; %d wrongly turned faces\n", in_ball,
              flagged_in, flagged_out, wrong);
  EXPECT_GT(flagged_in, in_ball / 2);
  EXPECT_LT(flagged_out, in_ball / 4);

  const std::vector<int> anchors = farthest_point_samples(solver, 128).samples;
  std::vector<int> repaired = folded;
  const OrientationRepairResult r = repair_map_orientation(solver, anchors, repaired, true);
  const double before = map_error(mesh, folded, mirror), after = map_error(mesh, repaired, mirror);
  std::printf("repair: wrong faces %d -> %d, %d vertices moved; error %.5f -> %.5f\n", r.wrong_faces_before,
              r.wrong_faces_after, r.repaired_vertices, before, after);
  EXPECT_EQ(r.wrong_faces_before, wrong);
  EXPECT_LT(r.wrong_faces_after, wrong / 4);
  EXPECT_LT(after, 0.25 * before);
  // With a cache of the images' maps: the same map; a second repair of the same fold computes
  // none of them again, and a cache of another solver is refused.
  DistanceMapCache cache(solver);
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<int> with_cache = folded;
    const OrientationRepairResult c = repair_map_orientation(solver, anchors, with_cache, true, {}, {}, &cache);
    EXPECT_EQ(with_cache, repaired);
    EXPECT_EQ(c.wrong_faces_after, r.wrong_faces_after);
    if (pass == 0) {
      EXPECT_LE(c.distance_maps, r.distance_maps);
      EXPECT_GT(cache.size(), 0u);
    } else {
      EXPECT_LT(c.distance_maps, r.distance_maps);
    }
  }
  const GeodesicSolver other(mesh);
  DistanceMapCache foreign(other);
  std::vector<int> refused = folded;
  EXPECT_THROW(repair_map_orientation(solver, anchors, refused, true, {}, {}, &foreign), InvalidInput);
  // A map that turns the right way everywhere is left as it is.
  std::vector<int> exact = mirror;
  const OrientationRepairResult none = repair_map_orientation(solver, anchors, exact, true);
  EXPECT_EQ(none.regions, 0);
  EXPECT_EQ(exact, mirror);
}

// Branch and bound: when an anchor's true image is not among its descriptor candidates (as on
// the octopus), the greedy completion dead-ends; the any-sample completion still finds the map.
TEST(BranchAndBound, AnySampleCompletionRecoversAnImageMissingFromTheCandidates) {
  // 24 points on a curved line (no symmetry but the identity), exact distances.
  const int M = 24;
  Eigen::MatrixXd D(M, M);
  for (int i = 0; i < M; ++i)
    for (int j = 0; j < M; ++j) D(i, j) = std::abs(std::pow(i, 1.3) - std::pow(j, 1.3));
  // Descriptors that rank every sample first for itself, except anchor 6, whose own image
  // ranks last.
  Eigen::MatrixXd E = D;
  E(6, 6) = 1e9;
  BranchAndBoundOptions o;
  o.anchors = 8;
  o.candidates = 4;
  o.branch_depth = 2;
  o.epsilon = 0.5;
  const auto finds_identity = [&](bool any_sample) {
    o.completion_any_sample = any_sample;
    for (const CoarseMap& m : branch_and_bound(D, E, o)) {
      bool identity = true;
      for (int a = 0; a < o.anchors; ++a) identity = identity && m.images[a] == a;
      if (identity) return true;
    }
    return false;
  };
  EXPECT_FALSE(finds_identity(false));
  EXPECT_TRUE(finds_identity(true));
}

// Extending anchor images to every sample (least-squares sweeps): on 40 points in the plane,
// mirror-symmetric in pairs, with slightly perturbed distances, the images of 6 anchors under
// the mirror determine the mirror image of all 40.
TEST(BranchAndBound, ExtensionToAllSamplesRecoversTheMirrorOfAPointSet) {
  const int M = 40;
  // Point k and point k + 20 are mirror images across x = 0; the sample order is a fixed
  // shuffle, so the anchors (the first 6) are spread out.
  std::vector<Eigen::Vector2d> p(M);
  for (int k = 0; k < M / 2; ++k) {
    p[k] = Eigen::Vector2d(1 + 3 * std::abs(std::sin(1.7 * k)), 5 * std::cos(0.9 * k) + 0.3 * k);
    p[k + M / 2] = Eigen::Vector2d(-p[k].x(), p[k].y());
  }
  std::vector<int> point(M), sample_of(M);
  for (int i = 0; i < M; ++i) point[i] = (i * 17) % M;
  for (int i = 0; i < M; ++i) sample_of[point[i]] = i;
  Eigen::MatrixXd D(M, M);
  for (int i = 0; i < M; ++i)
    for (int j = 0; j < M; ++j)
      D(i, j) = i == j ? 0 : (p[point[i]] - p[point[j]]).norm() + 0.01 * std::sin(3.0 * (i + j) + 0.7 * i * j);
  D = 0.5 * (D + D.transpose()).eval();
  const auto mirrored = [&](int i) { return sample_of[(point[i] + M / 2) % M]; };
  const int anchors = 6;
  CoarseMap coarse;
  coarse.images.assign(M, 0);
  for (int a = 0; a < anchors; ++a) coarse.images[a] = mirrored(a);
  const CoarseMap full = extend_to_all_samples(coarse, D, anchors);
  for (int i = 0; i < M; ++i) EXPECT_EQ(full.images[i], mirrored(i)) << "sample " << i;
  EXPECT_LT(full.mean_distortion, 0.02);
  // Anchors collapsed onto one sample admit no isometric extension.
  std::fill(coarse.images.begin(), coarse.images.begin() + anchors, 0);
  EXPECT_GT(extend_to_all_samples(coarse, D, anchors).distortion, 1.0);
}

// Ranking coarse maps (mean_excess_distortion): sample images snap to samples, so a true
// symmetry errs by about the sample spacing on every pair, while the identity with two far
// samples swapped is exact on all pairs but those two's. Without a tolerance the near-identity
// ranks first (TOSCA dog0: its leg swaps); with one of the sample spacing the reflection does.
TEST(BranchAndBound, ExcessDistortionRanksASnappedReflectionBeforeANearIdentity) {
  // An 11 x 11 grid, spacing 1, each point moved up to 0.3: mirror images (x -> -x) are not
  // samples, only near one.
  std::vector<Eigen::Vector2d> p;
  for (int i = 0; i <= 10; ++i)
    for (int j = 0; j <= 10; ++j) {
      const double k = p.size();
      p.emplace_back(i - 5 + 0.3 * std::sin(2.3 * k), j + 0.3 * std::cos(1.1 * k * k));
    }
  const int M = static_cast<int>(p.size());
  Eigen::MatrixXd D(M, M);
  for (int i = 0; i < M; ++i)
    for (int j = 0; j < M; ++j) D(i, j) = (p[i] - p[j]).norm();
  CoarseMap reflection, swapped;
  for (int i = 0; i < M; ++i) {
    const Eigen::Vector2d mirror(-p[i].x(), p[i].y());
    int nearest = 0;
    for (int s = 1; s < M; ++s)
      if ((p[s] - mirror).norm() < (p[nearest] - mirror).norm()) nearest = s;
    reflection.images.push_back(nearest);
    swapped.images.push_back(i);
  }
  std::swap(swapped.images[0], swapped.images[M - 1]);  // opposite corners
  const double plain_r = mean_excess_distortion(reflection, D, 0), plain_s = mean_excess_distortion(swapped, D, 0);
  const double excess_r = mean_excess_distortion(reflection, D, 1.0), excess_s = mean_excess_distortion(swapped, D, 1.0);
  std::printf("mean distortion: reflection %.4f, near-identity %.4f; beyond 1.0: %.4f, %.4f\n", plain_r, plain_s,
              excess_r, excess_s);
  EXPECT_LT(plain_s, plain_r);
  EXPECT_LT(excess_r, excess_s);
  // With no tolerance it is the mean distortion over pairs.
  double sum = 0;
  for (int i = 0; i < M; ++i)
    for (int j = 0; j < M; ++j) sum += std::abs(D(i, j) - D(reflection.images[i], reflection.images[j]));
  EXPECT_NEAR(plain_r, sum / (double(M) * (M - 1)), 1e-12);
  CoarseMap partial = reflection;
  partial.images[3] = -1;
  EXPECT_THROW(mean_excess_distortion(partial, D, 1.0), InvalidInput);
}

// cone3 (data README §4): its surface keeps three turns about y and three mirror planes (D3,
// EvalRigidTruthRealData.ConeSurfaceIsDihedral). Every element is found, the turns vertex for
// vertex. The search spends its whole GMDS budget on the cone's many near-copies and finds only
// the 240° turn; the 120° one is its square, which completion adds on a budget of its own.
TEST(SymmetryRealData, ConeIsDihedralAndCompletionAddsTheSecondTurn) {
  const std::string path = shared_data("iglict_cone3/data/demo/objs/cone3.obj");
  ISOSYM_REQUIRE_SHARED(path);
  const TriMesh mesh = read_mesh(path);
  const auto [found, log] = detect_logged(mesh);
  EXPECT_EQ(found.group.name, "D3");
  // Completion refined (and kept) a composition: a refined candidate after the acceptance.
  const size_t accepted = log.find("accepted ");
  ASSERT_NE(accepted, std::string::npos);
  EXPECT_NE(log.find(": refined, mean distortion", accepted), std::string::npos) << log;
  // Without completion's own budget the 120° turn is missing and the maps form no group.
  SymmetryOptions shared_budget;
  shared_budget.max_completion_refined = 0;
  const SymmetryResult old = detect_symmetries(mesh, shared_budget);
  EXPECT_EQ(old.group.name, "incomplete");
  EXPECT_EQ(old.symmetries.size(), 5u);

  // The default pipeline's maps (polished) against the ground truth built from coordinates.
  const SymmetryResult r = detect_symmetries_with("isosym", mesh, MethodOptions{});
  EXPECT_EQ(r.group.name, "D3");
  ASSERT_EQ(r.symmetries.size(), 6u);
  const AxialSymmetryTruth truth = axial_symmetry_truth(mesh, Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitY(), 3);
  std::vector<std::vector<int>> maps;
  for (const auto& s : r.symmetries) maps.push_back(s.map);
  const GeodesicSolver solver(mesh);
  const ElementsScore score = score_maps_against_elements(solver, maps, truth, r.diameter);
  EXPECT_EQ(score.found, 6);
  for (size_t k = 0; k < score.elements.size(); ++k) {
    std::printf("  %s: map %d, d_C %.5f\n", truth.names[k].c_str(), score.elements[k].nearest_map,
                score.elements[k].error.d_c);
    // Turns exact; mirrors about as far as the nearest-vertex ground truth is from the mirror.
    EXPECT_LT(score.elements[k].error.d_c, k < 3 ? 1e-9 : 0.002) << truth.names[k];
  }
}

// cone3 Loop-subdivided once (6146 vertices, detected at full resolution): its turns converge
// slowly under GMDS (a near-continuous symmetry), at 0.0049 and 0.0054 of the diameter after
// the search's 30 steps, and polished they missed the exact turns (d_C 0.012 and 0.007).
// Settled by the over-relaxed steps (SymmetryOptions::gmds_settle_iterations) they are exact.
TEST(SymmetryRealData, SlowTurnsOfTheFinerConeSettleOntoTheExactTurns) {
  const std::string path = shared_data("iglict_cone3/data/demo/objs/cone3.obj");
  ISOSYM_REQUIRE_SHARED(path);
  const TriMesh coarse = read_mesh(path);
  MatrixV V = coarse.V();
  MatrixF F = coarse.F();
  subdivide_loop(V, F);
  const TriMesh mesh(V, F);
  const AxialSymmetryTruth truth = axial_symmetry_truth(mesh, Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitY(), 3);
  const GeodesicSolver solver(mesh);
  const auto worst_turn = [&](const MethodOptions& mo) {
    const SymmetryResult r = detect_symmetries_with("isosym", mesh, mo);
    EXPECT_EQ(r.group.name, "D3");
    std::vector<std::vector<int>> maps;
    for (const auto& s : r.symmetries) maps.push_back(s.map);
    const ElementsScore score = score_maps_against_elements(solver, maps, truth, r.diameter);
    double worst = 0;
    for (size_t k = 1; k < 3; ++k) worst = std::max(worst, score.elements.at(k).error.d_c);
    return worst;
  };
  const double settled = worst_turn(MethodOptions{});
  MethodOptions unsettled;
  unsettled.isosym.gmds_settle_iterations = 0;
  const double plain = worst_turn(unsettled);
  std::printf("  worst turn d_C: settled %.5f, search steps only %.5f\n", settled, plain);
  EXPECT_LT(settled, 0.001);
  EXPECT_GT(plain, 0.005);
}
