// SPDX-License-Identifier: MPL-2.0
// `isosym eval-dataset`: detection + evaluation over every shape with ground truth in
// ../shared/data (SPEC §9), one row per shape and a summary.
#include "cli_common.hpp"
#include "isosym/baselines.hpp"
#include "isosym/eval.hpp"
#include "isosym/symmetry.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>

namespace isosym::cli {
namespace {

namespace fs = std::filesystem;

struct Shape {
  std::string name, family, mesh, src_vts, dst_vts, landmarks, orbits;
  int expected = 0;  // group order where known
  int shape_class = 0;  // SHREC'07 class
  // Rigid ground truth (cone3): turns about this axis, then the mirror planes through it that
  // keep the surface (axial_symmetry_truth).
  int axial_order = 0;
  Eigen::Vector3d axis_point = Eigen::Vector3d::Zero(), axis_direction = Eigen::Vector3d::UnitY();
};

std::vector<Shape> dataset_shapes(const fs::path& data) {
  std::vector<Shape> shapes;
  const fs::path tosca = data / "tosca_r_bcicp/Dataset/TOSCA_Isometric/vtx_5k";
  const fs::path gorilla = data / "tosca_r_bcicp/Dataset/TOSCA_nonIsometric/vtx_5k";
  const fs::path faust = data / "faust_r_bcicp/Dataset/FAUST/vtx_5k";
  const auto add_pairs = [&](const fs::path& dir, const std::string& family) {
    if (!fs::exists(dir)) return;
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir))
      if (e.path().extension() == ".off") names.push_back(e.path().stem().string());
    std::sort(names.begin(), names.end());
    for (const auto& n : names) {
      const fs::path src = dir / "corres" / (n + ".vts"), dst = dir / "corres" / (n + ".sym.vts");
      if (fs::exists(src) && fs::exists(dst))
        shapes.push_back({n, family, (dir / (n + ".off")).string(), src.string(), dst.string(), "", "", 2, 0});
    }
  };
  add_pairs(tosca, "TOSCA");
  add_pairs(gorilla, "TOSCA");
  add_pairs(faust, "FAUST");
  const fs::path shrec = data / "shrec07_watertight_bim/Trilateral/Mesh/SCB/Data/watertight_shrec07";
  for (int id : {1, 9, 121, 124, 125, 128, 142, 143}) {
    const int cls = (id - 1) / 20 + 1;
    const fs::path mesh = shrec / "Meshes" / (std::to_string(id) + ".off");
    const fs::path vts = shrec / "Corrs" / (std::to_string(id) + ".vts");
    const fs::path orb = shrec / "Corrs" / (std::to_string(cls) + ".sym.info");
    if (fs::exists(mesh) && fs::exists(vts) && fs::exists(orb))
      shapes.push_back({"shrec" + std::to_string(id), "SHREC07", mesh.string(), "", "", vts.string(),
                        orb.string(), cls == 7 ? 16 : cls == 8 ? 8 : 2, cls});
  }
  // cone3: invariant under 120° about the y axis through the origin (data README §4).
  const fs::path cone = data / "iglict_cone3/data/demo/objs/cone3.obj";
  if (fs::exists(cone)) {
    Shape c{"cone3", "CONE", cone.string(), "", "", "", "", 6, 0};
    c.axial_order = 3;
    shapes.push_back(c);
  }
  return shapes;
}

double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

// The orientation-reversing map of least distortion (the reflection), or -1.
int best_reflection(const SymmetryResult& r) {
  int best = -1;
  for (size_t k = 1; k < r.symmetries.size(); ++k)
    if (r.symmetries[k].orientation_reversing &&
        (best < 0 || r.symmetries[k].distortion_mean < r.symmetries[best].distortion_mean))
      best = static_cast<int>(k);
  return best;
}

// The fraction of pairs within t·sqrt(area), NaN when t is not among the thresholds.
double within_at(const CorrespondenceError& e, double t) {
  for (size_t k = 0; k < e.thresholds.size(); ++k)
    if (std::abs(e.thresholds[k] - t) < 1e-12) return e.within[k];
  return std::nan("");
}

// The reflection's score against the ground-truth pairs: d_C and the fraction within
// 0.05 sqrt(area) (NaN when no reflection was found), plus the JSON fields of a row.
struct ReflectionScore {
  int index = -1;
  double d_c = std::nan(""), within_05 = std::nan("");
  bool meets_target() const { return d_c <= 0.009 && within_05 >= 0.95; }
};

ReflectionScore score_reflection(const GeodesicSolver& solver, const SymmetryResult& r,
                                 const GroundTruthPairs& gt, const LocalPairDistortionMeter& local,
                                 nlohmann::json& row) {
  ReflectionScore score;
  score.index = best_reflection(r);
  if (score.index > 0) {
    const CorrespondenceError e = evaluate_map(solver, r.symmetries[score.index].map, gt, r.diameter);
    score.d_c = e.d_c;
    score.within_05 = within_at(e, 0.05);
    row["within"] = e.within;
    row["thresholds"] = e.thresholds;
    row["reflection_index"] = score.index;
    // The reflection's own small-scale distortion on the same sources as the ground truth's.
    row["local_distortion"] = local.of_map(r.symmetries[score.index].map).mean;
  }
  row["d_c"] = score.d_c;
  row["within_0.05"] = score.within_05;
  return score;
}

// Landmark shapes: maps that keep every landmark in its orbit, and among them the non-identity
// ones that also permute the landmarks (a map may keep the orbits yet fold two legs onto one);
// and the group elements the maps realise, judged on all landmarks at once
// (match_landmark_element), of which `found` counts the supported ones, each once.
struct LandmarkScore {
  int orbit_maps = 0, permutations = 0, found = 0;
};
// `diameter`: the one the elements' fits were measured with.
LandmarkScore score_landmarks(const GeodesicSolver& solver, const SymmetryResult& r, const LandmarkOrbits& orbits,
                              const std::vector<LandmarkPermutationFit>& fits, double diameter, nlohmann::json& row) {
  LandmarkScore score;
  std::vector<std::vector<int>> maps;
  for (const auto& s : r.symmetries) maps.push_back(s.map);
  const LandmarkMapsScore scored = score_landmark_maps(solver, maps, orbits, fits, diameter);
  for (const LandmarkCheck& check : scored.checks) {
    score.orbit_maps += check.maps_orbits;
    score.permutations += check.maps_orbits && check.permutes && !check.is_identity;
  }
  nlohmann::json elements = nlohmann::json::array();
  for (const LandmarkElementMatch& match : scored.matches)
    elements.push_back({{"element", match.element},
                        {"nearest", match.nearest},
                        {"error", match.error},
                        {"runner_up", match.runner_up}});
  score.found = scored.supported_found;
  row["orbit_preserving_maps"] = score.orbit_maps;
  row["landmark_permutations"] = score.permutations;
  row["map_elements"] = elements;
  row["elements_realised"] = scored.elements_realised;
  row["supported_elements_found"] = score.found;
  return score;
}

// `--methods`: every method on the same meshes in the same run, one table (issue 6).
// `subdivide` > 0: each mesh Loop-subdivided that many times first (a stand-in for finer scans;
// the original vertices keep their indices, so pairs and landmarks still apply). The floor,
// gap and rough columns describe the ground truth on the original meshes and are left out then.
void run_methods_table(const std::vector<Shape>& shapes, const std::vector<std::string>& methods,
                       const std::string& filter, const MethodOptions& mo, bool quiet,
                       const std::string& json_out, int subdivide, bool polish_truth) {
  nlohmann::json rows = nlohmann::json::array();
  std::map<std::string, std::vector<double>> dcs, times;
  std::map<std::string, int> ok;
  std::printf("%-14s %-7s %7s %6s %6s", "shape", "family", "floor", "gap", "rough");
  if (polish_truth) std::printf(" %7s", "gt-pol");
  for (const auto& m : methods) std::printf(" | %-10s %7s %6s %3s %6s", m.c_str(), "d_C", "<=0.05", "#", "time");
  std::printf("\n");
  int reflection_shapes = 0;
  for (const Shape& shape : shapes) {
    if (!filter.empty() && shape.name.find(filter) == std::string::npos) continue;
    const TriMesh mesh = [&] {
      const TriMesh original = read_mesh(shape.mesh);
      if (subdivide <= 0) return original;
      MatrixV V = original.V();
      MatrixF F = original.F();
      for (int l = 0; l < subdivide; ++l) subdivide_loop(V, F);
      return TriMesh(std::move(V), std::move(F));
    }();
    const GeodesicSolver solver(mesh);
    const bool pairs = !shape.src_vts.empty();
    reflection_shapes += pairs;
    // Read once per shape, not once per method.
    const GroundTruthPairs gt =
        pairs ? read_ground_truth_pairs(shape.src_vts, shape.dst_vts, mesh.num_vertices(), 1) : GroundTruthPairs{};
    nlohmann::json row = {{"shape", shape.name}, {"family", shape.family}, {"vertices", mesh.num_vertices()}};
    std::printf("%-14s %-7s", shape.name.c_str(), shape.family.c_str());
    // The ground truth's small-scale distortion and each method's reflection's, on the same
    // sources: their distance maps are computed once per shape.
    std::optional<LocalPairDistortionMeter> local;
    const double diameter = approximate_geodesic_diameter(solver);
    if (pairs) local.emplace(solver, gt, diameter);
    if (pairs && subdivide <= 0) {
      const GroundTruthFloor floor = ground_truth_floor(solver, gt, diameter);
      const GroundTruthIsometry iso = ground_truth_isometry(solver, gt, diameter);
      row["d_c_floor"] = floor.d_c_floor;
      row["ground_truth_isometry"] = {{"distortion", iso.distortion},
                                      {"refined_distortion", iso.refined_distortion},
                                      {"moved", iso.moved}};
      const LocalPairDistortion rough = local->ground_truth();
      row["ground_truth_local_distortion"] = rough.mean;
      std::printf(" %7.4f %6.4f %6.4f", floor.d_c_floor, iso.moved, rough.mean);
    } else {
      std::printf(" %7s %6s %6s", "", "", "");
    }
    if (polish_truth && pairs) {
      const GroundTruthPolish p = polish_ground_truth(solver, gt, diameter, mo.zoomout);
      row["ground_truth_polished"] = {{"d_c", p.polished_error.d_c},
                                      {"within_0.05", within_at(p.polished_error, 0.05)},
                                      {"distortion", p.polished_distortion},
                                      {"seam_edges", p.polished_seam_edges},
                                      {"start_d_c", p.start_error.d_c},
                                      {"start_distortion", p.start_distortion}};
      std::printf(" %7.4f", p.polished_error.d_c);
    } else if (polish_truth) {
      std::printf(" %7s", "");
    }
    // Landmark shapes: the group elements the shape carries as near-isometries (the landmarks'
    // distances kept), against which the maps found are counted.
    std::optional<LandmarkOrbits> orbits;
    std::vector<LandmarkPermutationFit> fits;
    int supported = 0;
    // Rigid shapes: the elements built from coordinates, every one a symmetry of the surface.
    std::optional<AxialSymmetryTruth> axial;
    if (shape.axial_order > 0) {
      axial = axial_symmetry_truth(mesh, shape.axis_point, shape.axis_direction, shape.axial_order);
      nlohmann::json e = nlohmann::json::array();
      for (size_t k = 0; k < axial->elements.size(); ++k) {
        const RigidMotionMap& m = axial->elements[k];
        e.push_back({{"name", axial->names[k]},
                     {"bijective", m.bijective},
                     {"mean_vertex_offset", m.mean_vertex_offset},
                     {"max_surface_offset", m.max_surface_offset}});
      }
      supported = static_cast<int>(axial->elements.size());
      row["supported_elements"] = supported;
      row["ground_truth_group"] = axial->group;
      row["ground_truth_elements"] = e;
    } else if (!pairs) {
      orbits = read_landmark_orbits(shape.landmarks, shape.orbits, mesh.num_vertices());
      fits = fit_landmark_permutations(solver, *orbits, shrec07_symmetry_permutations(shape.shape_class, *orbits),
                                       diameter);
      nlohmann::json d = nlohmann::json::array();
      for (const auto& f : fits) {
        supported += f.supported;
        d.push_back(f.distortion);
      }
      row["supported_elements"] = supported;
      row["element_landmark_distortion"] = d;
    }
    for (const auto& m : methods) {
      if (!quiet) std::fprintf(stderr, "eval-dataset: %s / %s\n", shape.name.c_str(), m.c_str());
      const auto t0 = std::chrono::steady_clock::now();
      const SymmetryResult r = detect_symmetries_with(m, mesh, mo);
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      nlohmann::json cell = {{"symmetries", r.symmetries.size()}, {"group", r.group.name}, {"time_s", seconds}};
      // Each map as report.json lists it (distortion as a fraction of the diameter).
      for (const auto& s : r.symmetries)
        cell["maps"].push_back({{"kind", s.kind},
                                {"order", s.order},
                                {"distortion_mean", s.distortion_mean / r.diameter},
                                {"seam_edges", s.seam_edges}});
      times[m].push_back(seconds);
      if (pairs) {
        const ReflectionScore score = score_reflection(solver, r, gt, *local, cell);
        if (score.meets_target()) ++ok[m];
        dcs[m].push_back(score.index > 0 ? score.d_c : 1.0);  // a missing reflection counts as a failure
        std::printf(" | %-10s %7.4f %6.3f %3zu %6.1f", r.group.name.substr(0, 10).c_str(), score.d_c,
                    score.within_05,
                    r.symmetries.size(), seconds);
      } else if (axial) {
        std::vector<std::vector<int>> maps;
        for (const auto& s : r.symmetries) maps.push_back(s.map);
        const ElementsScore score = score_maps_against_elements(solver, maps, *axial, diameter);
        nlohmann::json elements = nlohmann::json::array();
        double worst = 0;
        for (size_t k = 0; k < score.elements.size(); ++k) {
          const ElementScore& e = score.elements[k];
          elements.push_back({{"element", axial->names[k]},
                              {"nearest_map", e.nearest_map},
                              {"d_c", e.error.d_c},
                              {"within_0.05", within_at(e.error, 0.05)},
                              {"realised", e.realised}});
          if (e.realised) worst = std::max(worst, e.error.d_c);
        }
        cell["elements"] = elements;
        cell["supported_elements_found"] = score.found;
        cell["expected_order"] = shape.expected;
        cell["worst_realised_d_c"] = worst;
        std::printf(" | %-10s %2d/%d/%-2d elt %3zu %6.1f", r.group.name.substr(0, 10).c_str(), score.found,
                    supported, shape.expected, r.symmetries.size(), seconds);
      } else {
        const LandmarkScore score = score_landmarks(solver, r, *orbits, fits, diameter, cell);
        cell["expected_order"] = shape.expected;
        // found / supported / the full group's order
        std::printf(" | %-10s %2d/%d/%-2d elt %3zu %6.1f", r.group.name.substr(0, 10).c_str(), score.found,
                    supported, shape.expected, r.symmetries.size(), seconds);
      }
      row[m] = cell;
      std::fflush(stdout);
    }
    std::printf("\n");
    rows.push_back(row);
  }
  nlohmann::json summary;
  for (const auto& m : methods) {
    std::printf("summary %-10s: median d_C %.5f over %d shapes, d_C <= 0.009 and >= 95%% within 0.05: "
                "%d; median time %.2f s\n",
                m.c_str(), median(dcs[m]), reflection_shapes, ok[m], median(times[m]));
    summary[m] = {{"median_d_c", median(dcs[m])}, {"median_time_s", median(times[m])}, {"reflections_ok", ok[m]}};
  }
  if (!json_out.empty()) {
    nlohmann::json j = {{"methods", methods}, {"rows", rows}, {"summary", summary},
                        {"reflection_shapes", reflection_shapes}};
    write_text_file(json_out, j.dump(2) + "\n");
  }
}

}  // namespace

void add_eval_dataset_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "eval-dataset", "Detect and evaluate on every shape with ground truth in ../shared/data");
  auto data = std::make_shared<std::string>("../shared/data");
  auto json_out = std::make_shared<std::string>();
  auto filter = std::make_shared<std::string>();
  auto opts = std::make_shared<SymmetryOptions>();
  auto quiet = std::make_shared<bool>(false);
  auto methods = std::make_shared<std::string>();
  auto zoomout = std::make_shared<ZoomOutOptions>();
  cmd->add_option("--data", *data, "Data folder (the shared/data layout)")->capture_default_str();
  cmd->add_option("--methods", *methods,
                  "Compare methods in one table: 'all' or a comma list of isosym, isosym-gmds, "
                  "ovsjanikov, canonical, canonical3, zoomout (default: isosym)");
  cmd->add_option("--only", *filter, "Only shapes whose name contains this");
  cmd->add_option("--json", *json_out, "Also write all rows as JSON here");
  add_symmetry_options(*cmd, *opts);
  add_zoomout_options(*cmd, *zoomout);
  auto simplify = std::make_shared<MethodOptions>();
  add_simplify_options(*cmd, simplify->simplify_above, simplify->simplified_vertices);
  add_copy_retry_options(*cmd, simplify->even_copy_retry, simplify->larger_copy_vertices);
  add_subdivide_option(*cmd, simplify->subdivide_below);
  auto subdivide = std::make_shared<int>(0);
  cmd->add_option("--loop-subdivide", *subdivide,
                  "Loop-subdivide every mesh this many times first (1: 5k -> 20k vertices), to measure "
                  "large meshes; the floor, gap and rough columns are then left out")
      ->check(CLI::Range(0, 3))
      ->capture_default_str();
  auto polish_truth = std::make_shared<bool>(false);
  cmd->add_flag("--polish-ground-truth", *polish_truth,
                "Also polish each reflection's ground truth as isosym's own map (polish_ground_truth) "
                "and print its d_C (column gt-pol): how far the spectral refinement carries even the "
                "right answer");
  cmd->add_flag("-q,--quiet", *quiet, "No progress on stderr");
  cmd->add_flag("-v,--verbose", [opts](int64_t) {
    opts->log = [](const std::string& line) { std::fprintf(stderr, "  %s\n", line.c_str()); };
  }, "Log each detection stage on stderr");
  cmd->callback([data, json_out, filter, opts, quiet, methods, zoomout, simplify, subdivide, polish_truth] {
    const std::vector<Shape> shapes = dataset_shapes(*data);
    if (shapes.empty()) throw InvalidInput(*data + ": no shapes with ground truth found");
    MethodOptions mo = *simplify;
    mo.zoomout = *zoomout;
    use_detection_options(mo, *opts);
    // One table for one method or several: without --methods, the default pipeline alone.
    std::vector<std::string> list{"isosym"};
    if (*methods == "all") {
      list = method_names();
    } else if (!methods->empty()) {
      list.clear();
      const auto names = method_names();
      std::stringstream ss(*methods);
      for (std::string m; std::getline(ss, m, ',');) {
        if (std::find(names.begin(), names.end(), m) == names.end())
          throw ExitError(kFailure, "eval-dataset: unknown method '" + m + "'");
        list.push_back(m);
      }
    }
    run_methods_table(shapes, list, *filter, mo, *quiet, *json_out, *subdivide, *polish_truth);
  });
}

}  // namespace isosym::cli
