// SPDX-License-Identifier: MPL-2.0
// `isosym space MESH --out DIR`: the embedded space of candidate self-maps (paper Sec. 3, 7.3),
// written as space.json and space.csv.
#include "cli_common.hpp"
#include "cmd_space.hpp"
#include "isosym/baselines.hpp"
#include "isosym/space.hpp"
#include "isosym/symmetry.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace isosym::cli {
namespace {

namespace fs = std::filesystem;

// Known symmetries from a detect report in `dir` for this mesh (empty if none fits).
bool load_detected(const fs::path& dir, int n, std::vector<std::vector<int>>& maps,
                   std::vector<std::string>& names) {
  std::error_code ec;
  if (!fs::is_regular_file(dir / "report.json", ec)) return false;
  std::ifstream in(dir / "report.json");
  nlohmann::json r;
  try {
    r = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw InvalidInput((dir / "report.json").string() + ": not valid JSON (" + e.what() + ")");
  }
  if (!r.contains("mesh") || r["mesh"].value("vertices", -1) != n) return false;
  for (const auto& s : r.value("symmetries", nlohmann::json::array())) {
    maps.push_back(read_index_file((dir / s.at("map").get<std::string>()).string()));
    const std::string kind = s.value("kind", "map");
    const int order = s.value("order", 0);
    names.push_back(kind == "identity" ? kind : kind + " (order " + std::to_string(order) + ")");
  }
  return !maps.empty();
}

}  // namespace

nlohmann::json run_space(const TriMesh& mesh, const std::string& mesh_path, const std::string& out,
                         SymmetrySpaceOptions options, const SpaceRunOptions& run) {
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) throw IOError(out + ": cannot create the output folder (" + ec.message() + ")");
  // A large mesh: the space of maps of a simplified copy (the space is measured on samples, so
  // nothing per vertex has to come back); a coarse one: of a subdivided copy (a 12-vertex
  // icosahedron had 24 of its 120 symmetries on itself).
  std::string why;
  std::optional<TriMesh> copy = simplified_copy(mesh, run.simplify_above, run.simplified_vertices, &why);
  if (!copy) copy = subdivided_copy(mesh, run.subdivide_below);
  if (!why.empty() && !run.quiet)
    std::fprintf(stderr, "%s: simplification skipped (%s): working at full resolution\n", mesh_path.c_str(),
                 why.c_str());
  const TriMesh& work = copy ? *copy : mesh;
  std::vector<std::vector<int>> maps;
  std::vector<std::string> names;
  std::string known_from = "detect report " + (fs::path(run.detect_dir.empty() ? out : run.detect_dir) / "report.json").string();
  if (run.redetect ||
      !load_detected(run.detect_dir.empty() ? fs::path(out) : fs::path(run.detect_dir),
                     mesh.num_vertices(), maps, names)) {
    maps.clear();
    names.clear();
    // The maps `isosym detect` finds by default: its spectral polish completes a group that the
    // search alone caps at max_symmetries (the cube: 48 maps, not 32).
    known_from = "detect_symmetries_with(\"isosym\") (default options)";
    ProgressBar bar(run.quiet);
    MethodOptions mo;  // space's own copy thresholds, so that 0 turns a copy off here too
    mo.simplify_above = run.simplify_above;
    mo.simplified_vertices = run.simplified_vertices;
    mo.subdivide_below = run.subdivide_below;
    const SymmetryResult r = detect_symmetries_with("isosym", work, mo, bar.callback());
    bar.finish();
    for (const auto& s : r.symmetries) {
      maps.push_back(s.map);
      names.push_back(s.kind == "identity" ? s.kind : s.kind + " (order " + std::to_string(s.order) + ")");
    }
  } else if (copy) {
    // The report's maps live on the mesh; carried onto the copy the same way maps come back.
    const SelfMapTransfer onto_copy(mesh, *copy);
    for (auto& m : maps) m = onto_copy(m);
  }
  ProgressBar bar(run.quiet);
  const SymmetrySpace sp = symmetry_space(work, maps, options, bar.callback());
  bar.finish();
  const double diam = sp.diameter, R = sp.covering_radius;

  nlohmann::json j;
  j["mesh"] = {{"file", mesh_path}, {"vertices", mesh.num_vertices()}, {"faces", mesh.num_faces()}};
  j["known_symmetries"] = {{"from", known_from}, {"count", maps.size()}, {"names", names}};
  j["parameters"] = {{"samples", options.samples},
                     {"epsilon", sp.epsilon},
                     {"epsilon_over_R", sp.epsilon / R},
                     {"epsilon_over_diameter", sp.epsilon / diam},
                     {"cluster_epsilon", sp.cluster_epsilon},
                     {"cluster_epsilon_over_R", sp.cluster_epsilon / R},
                     {"delta", sp.delta},
                     {"delta_over_R", sp.delta / R},
                     {"anchors", options.anchors},
                     {"candidates_per_anchor", options.candidates},
                     {"max_candidates", options.max_candidates},
                     {"perturbations", options.perturbations},
                     {"compositions", options.compositions},
                     {"metric", options.metric},
                     {"dim", options.dim},
                     {"seed", options.seed},
                     {"simplify_above", run.simplify_above},
                     {"subdivide_below", run.subdivide_below},
                     {"detected_on_vertices", copy ? copy->num_vertices() : 0}};
  j["covering_radius"] = R;
  j["covering_radius_over_diameter"] = R / diam;
  j["diameter"] = diam;
  j["coarse_candidates"] = sp.coarse_candidates;
  j["stress"] = sp.stress;
  j["normalized_stress"] = sp.normalized_stress;
  nlohmann::json points = nlohmann::json::array();
  std::ostringstream csv;
  csv << "index" << (options.dim == 3 ? ",x,y,z" : ",x,y")
      << ",distortion_max,distortion_mean,cluster,symmetry,source\n";
  for (size_t i = 0; i < sp.points.size(); ++i) {
    const SpacePoint& p = sp.points[i];
    std::vector<double> coords(sp.X.cols());
    for (int c = 0; c < sp.X.cols(); ++c) coords[c] = sp.X(i, c);
    const int cluster_symmetry = p.cluster >= 0 ? sp.clusters[p.cluster].symmetry : -1;
    points.push_back({{"index", i},
                      {"coords", coords},
                      {"distortion_max", p.distortion_max / diam},
                      {"distortion_mean", p.distortion_mean / diam},
                      {"cluster", p.cluster},
                      {"symmetry", p.symmetry},
                      {"cluster_symmetry", cluster_symmetry},
                      {"source", p.source}});
    csv << i;
    for (double x : coords) csv << ',' << format_number(x);
    csv << ',' << format_number(p.distortion_max / diam) << ',' << format_number(p.distortion_mean / diam)
        << ',' << p.cluster << ',' << cluster_symmetry << ',' << p.source << '\n';
  }
  j["points"] = points;
  nlohmann::json clusters = nlohmann::json::array();
  for (size_t c = 0; c < sp.clusters.size(); ++c) {
    const SpaceCluster& cl = sp.clusters[c];
    const std::string name = cl.symmetry >= 0 && cl.symmetry < int(names.size())
                                 ? "symmetry " + std::to_string(cl.symmetry) + ": " + names[cl.symmetry]
                                 : "approximate symmetry not among the detected ones";
    clusters.push_back({{"label", c},
                        {"symmetry", cl.symmetry},
                        {"name", name},
                        {"size", cl.size},
                        {"best_point", cl.best_point},
                        {"distortion_min", cl.distortion_min / diam}});
  }
  j["clusters"] = clusters;
  j["symmetry_clusters"] = sp.symmetry_clusters;
  if (!sp.sweep.empty()) {
    nlohmann::json sweep = nlohmann::json::array();
    for (const auto& e : sp.sweep)
      sweep.push_back({{"epsilon", e.epsilon},
                       {"epsilon_over_R", e.epsilon / R},
                       {"epsilon_over_diameter", e.epsilon / diam},
                       {"points", e.points},
                       {"clusters", e.clusters},
                       {"symmetry_clusters", e.symmetry_clusters}});
    j["epsilon_sweep"] = sweep;
  }
  j["timings_s"] = nlohmann::json(sp.timings_s);
  write_text_file((fs::path(out) / "space.json").string(), j.dump(2) + "\n");
  write_text_file((fs::path(out) / "space.csv").string(), csv.str());
  nlohmann::json summary = {{"space", (fs::path(out) / "space.json").string()},
                            {"points", sp.points.size()},
                            {"clusters", sp.clusters.size()},
                            {"symmetry_clusters", sp.symmetry_clusters},
                            {"known_symmetries", maps.size()},
                            {"normalized_stress", sp.normalized_stress},
                            {"total_s", sp.timings_s.at("total")}};
  if (!sp.sweep.empty()) {
    nlohmann::json curve = nlohmann::json::array();
    for (const auto& e : sp.sweep) curve.push_back({format_number(e.epsilon / R), e.clusters});
    summary["epsilon_sweep_R_clusters"] = curve;
  }
  return summary;
}

std::vector<double> default_epsilon_sweep() {
  return {0, 0.5, 1, 1.5, 2, 2.5, 3, 3.5, 4, 5, 6, 8};
}

void add_space_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "space", "Sample, embed (SMACOF) and cluster the space of self-maps of a mesh (paper Sec. 3)");
  auto in = std::make_shared<MeshInputOptions>();
  auto out = std::make_shared<std::string>();
  auto opts = std::make_shared<SymmetrySpaceOptions>();
  auto run = std::make_shared<SpaceRunOptions>();
  auto sweep = std::make_shared<bool>(false);
  auto report = std::make_shared<bool>(false);
  in->add_to(*cmd);
  cmd->add_option("-o,--out", *out, "Output folder (space.json, space.csv)")->required();
  cmd->add_option("--epsilon", opts->epsilon_relative,
                  "Distortion bound of the candidate maps as a fraction of the diameter "
                  "(default: --epsilon-factor times the covering radius R)");
  cmd->add_option("--epsilon-factor", opts->epsilon_factor, "The bound in units of R")->capture_default_str();
  cmd->add_option("--candidates", opts->max_candidates, "At most N maps in the space")->capture_default_str();
  cmd->add_option("--dim", opts->dim, "Embedding dimension")->check(CLI::IsMember({2, 3}))->capture_default_str();
  cmd->add_option("-m,--samples", opts->samples, "Samples M on which maps are compared")->capture_default_str();
  cmd->add_option("--metric", opts->metric, "d_Π embedded: max (Eq. 13) or mean")
      ->check(CLI::IsMember({"max", "mean"}))
      ->capture_default_str();
  cmd->add_option("--cluster-epsilon", opts->cluster_epsilon_factor,
                  "Cluster the maps with distortion up to this many R")
      ->capture_default_str();
  cmd->add_option("--delta", opts->delta_factor, "Single-linkage radius in units of R")->capture_default_str();
  cmd->add_option("--perturbations", opts->perturbations, "Perturbed copies per known symmetry")
      ->capture_default_str();
  cmd->add_option("--seed", opts->seed, "Seed of the perturbations and of SMACOF")->capture_default_str();
  cmd->add_flag("--epsilon-sweep", *sweep,
                "Also count the clusters for ε from 0 to 8 R (paper Fig. 14)");
  cmd->add_option("--detect-dir", run->detect_dir,
                  "Folder of an `isosym detect` run on this mesh whose symmetries to use "
                  "(default: --out when it holds a report.json)");
  cmd->add_flag("--redetect", run->redetect, "Run the detection even if a report exists");
  add_simplify_options(*cmd, run->simplify_above, run->simplified_vertices);
  add_subdivide_option(*cmd, run->subdivide_below);
  cmd->add_flag("--report", *report, "Also write DIR/index.html (isosym report)");
  cmd->callback([in, out, opts, run, sweep, report] {
    const TriMesh mesh = load_mesh(*in);
    run->quiet = in->quiet;
    if (*sweep) opts->epsilon_sweep = default_epsilon_sweep();
    nlohmann::json summary = run_space(mesh, in->path, *out, *opts, *run);
    if (*report) summary["report"] = make_report(*out, false);
    print_json(summary);
  });
}

}  // namespace isosym::cli
