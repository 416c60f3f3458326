// SPDX-License-Identifier: MPL-2.0
// Evaluation command (SPEC §9): a computed map against ground-truth pairs or landmark orbits.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>

#include "cli_common.hpp"
#include "isosym/eval.hpp"
#include "isosym/geodesic.hpp"

namespace isosym::cli {
namespace {

// Input files that cannot be read are bad input (exit 2), not output failures (exit 4). The
// message names the file: kept when it starts with one of `paths`, else the first is prepended.
template <typename Fn>
auto reading(const std::vector<std::string>& paths, Fn&& fn) {
  try {
    return fn();
  } catch (const InvalidInput&) {
    throw;
  } catch (const Error& e) {
    const std::string what = e.what();
    for (const std::string& p : paths)
      if (what.rfind(p, 0) == 0) throw InvalidInput(what);
    throw InvalidInput(paths.front() + ": " + what);
  }
}

std::vector<int> read_map(const std::string& path, int num_vertices) {
  std::vector<int> map = reading({path}, [&] { return read_index_file(path); });
  if (static_cast<int>(map.size()) != num_vertices)
    throw InvalidInput(path + ": " + std::to_string(map.size()) +
                       " entries, expected one per vertex (" + std::to_string(num_vertices) + ")");
  for (size_t v = 0; v < map.size(); ++v)
    if (map[v] < 0 || map[v] >= num_vertices)
      throw InvalidInput(path + ": image " + std::to_string(map[v]) + " of vertex " +
                         std::to_string(v) + " out of range [0, " + std::to_string(num_vertices) +
                         ")");
  return map;
}

// "0.01", "0.25": the shortest decimal that reads back as the threshold.
std::string threshold_key(double t) {
  for (int digits = 1; digits <= 17; ++digits) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.*g", digits, t);
    if (std::strtod(buf, nullptr) == t) return buf;
  }
  return std::to_string(t);
}

struct EvalOptions {
  MeshInputOptions mesh;
  std::string map;
  std::vector<std::string> gt_pairs;
  int index_base = 1;
  std::string landmarks, orbits;
};

void run_eval(const EvalOptions& o) {
  const bool pairs = !o.gt_pairs.empty(), marks = !o.landmarks.empty() || !o.orbits.empty();
  if (pairs == marks)
    throw ExitError(kFailure,
                    "eval: give either --gt-pairs SRC DST or --landmarks VTS --orbits SYM_INFO");
  if (marks && (o.landmarks.empty() || o.orbits.empty()))
    throw ExitError(kFailure, "eval: --landmarks and --orbits go together");
  const TriMesh mesh = load_mesh(o.mesh);
  const int n = mesh.num_vertices();
  const std::vector<int> map = read_map(o.map, n);
  GeodesicSolver solver(mesh);
  nlohmann::json j;
  j["file"] = o.mesh.path;
  j["map"] = o.map;
  if (pairs) {
    const GroundTruthPairs truth = reading(o.gt_pairs, [&] {
      return read_ground_truth_pairs(o.gt_pairs[0], o.gt_pairs[1], n, o.index_base);
    });
    const double diameter = approximate_geodesic_diameter(solver);
    const CorrespondenceError err = evaluate_map(solver, map, truth, diameter);
    j["pairs"] = truth.src.size();
    j["diameter"] = diameter;
    j["sqrt_area"] = std::sqrt(mesh.total_area());
    j["d_c"] = err.d_c;
    j["mean_err_sqrt_area"] = err.mean_err_sqrt_area;
    nlohmann::json within = nlohmann::json::object();
    for (size_t t = 0; t < err.thresholds.size(); ++t)
      within[threshold_key(err.thresholds[t])] = err.within[t];
    j["within"] = within;
    // Small-scale distortion of the ground truth and of the map on the same sources.
    const LocalPairDistortionMeter local(solver, truth, diameter);
    j["ground_truth_local_distortion"] = local.ground_truth().mean;
    j["local_distortion"] = local.of_map(map).mean;
  } else {
    const LandmarkOrbits orbits = reading(
        {o.landmarks, o.orbits}, [&] { return read_landmark_orbits(o.landmarks, o.orbits, n); });
    const LandmarkCheck check = check_landmark_orbits(solver, map, orbits);
    j["landmarks"] = check.landmarks;
    j["orbits"] = orbits.orbits.size();
    j["in_orbit"] = check.in_orbit;
    j["maps_orbits"] = check.maps_orbits;
    j["is_identity"] = check.is_identity;
    j["image_landmark"] = check.image_landmark;
  }
  print_json(j);
}

}  // namespace

void add_eval_commands(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "eval", "Score a vertex map against ground-truth pairs (d_C, % within) or landmark orbits");
  auto o = std::make_shared<EvalOptions>();
  o->mesh.add_to(*cmd);
  cmd->add_option("--map", o->map,
                  "Map file: one 0-based vertex index per line (line i = image of i)")
      ->required();
  cmd->add_option("--gt-pairs", o->gt_pairs, "Ground-truth pair files SRC.vts DST.vts")
      ->expected(2);
  cmd->add_option("--index-base", o->index_base, "Index base of the --gt-pairs files (TOSCA: 1)")
      ->capture_default_str();
  cmd->add_option("--landmarks", o->landmarks, "Landmark file <id>.vts (vertexId x y z, 0-based)");
  cmd->add_option("--orbits", o->orbits, "Orbit file <class>.sym.info");
  cmd->callback([o] { run_eval(*o); });
}

}  // namespace isosym::cli
