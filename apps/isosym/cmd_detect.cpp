// SPDX-License-Identifier: MPL-2.0
// `isosym detect`: full symmetry detection, written as report.json, maps, asymmetry, PLY.
#include "cli_common.hpp"
#include "isosym/baselines.hpp"
#include "isosym/eval.hpp"
#include "isosym/sampling.hpp"
#include "isosym/symmetry.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>

#include <omp.h>

namespace isosym::cli {
namespace {

namespace fs = std::filesystem;

// The variable as the process started with it, which is what libgomp read when it loaded (a
// later setenv changes getenv's answer, not OpenMP's); getenv's where /proc is not mounted.
std::optional<std::string> environment_at_start(const std::string& name) {
  std::ifstream in("/proc/self/environ", std::ios::binary);
  if (!in) {
    const char* value = std::getenv(name.c_str());
    return value ? std::optional<std::string>(value) : std::nullopt;
  }
  for (std::string entry; std::getline(in, entry, '\0');)
    if (entry.size() > name.size() && entry.compare(0, name.size(), name) == 0 && entry[name.size()] == '=')
      return entry.substr(name.size() + 1);
  return std::nullopt;
}

nlohmann::json group_json(const GroupStructure& g) {
  nlohmann::json j;
  j["name"] = g.name;
  j["order"] = g.order;
  j["aliases"] = g.aliases;
  j["generators"] = g.generators;
  j["cayley"] = g.cayley;
  j["element_orders"] = g.element_orders;
  j["closed"] = g.closed;
  j["abelian"] = g.abelian;
  return j;
}

std::vector<double> row_of(const Eigen::Vector3d& x) { return {x[0], x[1], x[2]}; }
std::vector<double> position_of(const TriMesh& mesh, int v) { return row_of(mesh.V().row(v).transpose()); }

// Where a symmetry's signed area asymmetry peaks either way, and how large it runs.
nlohmann::json area_asymmetry_json(const TriMesh& mesh, const Eigen::VectorXd& a, const std::string& file) {
  const AreaAsymmetryFigures f = area_asymmetry_figures(mesh, a);
  return {{"file", file},
          {"max", f.max},
          {"max_vertex", f.max_vertex},
          {"max_position", position_of(mesh, f.max_vertex)},
          {"min", f.min},
          {"min_vertex", f.min_vertex},
          {"min_position", position_of(mesh, f.min_vertex)},
          {"abs_p95", f.abs_p95},
          {"mean_abs", f.mean_abs}};
}

// The rigid motion that best realises a symmetry, and how far the partners lie from it.
nlohmann::json rigid_json(const TriMesh& mesh, const RigidSymmetryFit& f, double diameter, const std::string& file) {
  nlohmann::json linear = nlohmann::json::array();
  for (int i = 0; i < 3; ++i) linear.push_back(row_of(f.linear.row(i).transpose()));
  nlohmann::json j = {{"file", file},
                      {"linear", linear},
                      {"translation", row_of(f.translation)},
                      {"rms_raw", f.rms},
                      {"rms_over_diameter", f.rms / diameter},
                      {"max_raw", f.max},
                      {"max_over_diameter", f.max / diameter},
                      {"max_vertex", f.max_vertex},
                      {"max_position", position_of(mesh, f.max_vertex)}};
  if (f.plane) j["plane"] = {{"normal", row_of(f.plane_normal)}, {"offset", f.plane_offset}};
  return j;
}

// The signed distance of each mirrored vertex to the surface (mirror and compare).
nlohmann::json surface_distance_json(const TriMesh& mesh, const RigidSymmetryFit& f, double diameter,
                                     const std::string& file) {
  const Eigen::VectorXd& d = f.surface_distance;
  const Eigen::VectorXd& a = mesh.vertex_areas();
  const double W = a.sum();
  Eigen::Index hi = 0, lo = 0;
  const double max = d.size() ? d.maxCoeff(&hi) : 0.0, min = d.size() ? d.minCoeff(&lo) : 0.0;
  return {{"file", file},
          {"rms_raw", f.surface_rms},
          {"rms_over_diameter", f.surface_rms / diameter},
          {"mean_raw", a.dot(d) / W},
          {"max_abs_raw", f.surface_max},
          {"max_abs_over_diameter", f.surface_max / diameter},
          {"max_abs_vertex", f.surface_max_vertex},
          {"max_raw", max},
          {"max_vertex", static_cast<int>(hi)},
          {"max_position", position_of(mesh, static_cast<int>(hi))},
          {"min_raw", min},
          {"min_vertex", static_cast<int>(lo)},
          {"min_position", position_of(mesh, static_cast<int>(lo))}};
}

}  // namespace

void add_detect_commands(CLI::App& app) {
  auto* cmd = app.add_subcommand("detect", "Find the intrinsic symmetries of a mesh and their group");
  auto in = std::make_shared<MeshInputOptions>();
  auto out = std::make_shared<std::string>();
  auto opts = std::make_shared<SymmetryOptions>();
  auto require = std::make_shared<bool>(false);
  auto method = std::make_shared<std::string>("isosym");
  auto mo = std::make_shared<MethodOptions>();
  auto regions = std::make_shared<std::string>();
  auto region_seeds = std::make_shared<std::string>();
  auto region_seeds_base = std::make_shared<int>(0);
  auto pair_seeds = std::make_shared<bool>(false);
  auto area_options = std::make_shared<AreaAsymmetryOptions>();
  auto rigid_options = std::make_shared<RigidSymmetryOptions>();
  auto symmetrize = std::make_shared<bool>(false);
  auto guide = std::make_shared<GuideFileOptions>();
  in->add_to(*cmd);
  cmd->add_option("--method", *method,
                  "isosym (this paper's detection, then each reflection polished by involutive "
                  "ZoomOut), isosym-gmds (the paper's pipeline alone), or a baseline: ovsjanikov "
                  "(Ovsjanikov et al. 2008), "
                  "canonical / canonical3 (canonical forms in R^2 / R^3), zoomout (functional "
                  "maps + ZoomOut)")
      ->check(CLI::IsMember(method_names()))
      ->capture_default_str();
  add_zoomout_options(*cmd, mo->zoomout);
  add_simplify_options(*cmd, mo->simplify_above, mo->simplified_vertices);
  add_copy_retry_options(*cmd, mo->even_copy_retry, mo->larger_copy_vertices);
  add_subdivide_option(*cmd, mo->subdivide_below);
  cmd->add_option("--canonical-samples", mo->canonical.samples,
                  "canonical: samples embedded by SMACOF")
      ->capture_default_str();
  cmd->add_option("-o,--out", *out, "Output folder")->required();
  add_symmetry_options(*cmd, *opts);
  cmd->add_flag("--require-symmetry", *require, "Exit with code 3 when no symmetry is found");
  guide->add_to(*cmd);
  cmd->add_option("--area-radius", area_options->radius_factor,
                  "Scale of the signed area asymmetry (DIR/area_asymmetry_K.txt), in units of the covering "
                  "radius R")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--rigid-steps", rigid_options->surface_steps,
                  "Point-to-surface steps of the rigid fit (DIR/mirror_distance_K.txt, and the mirrored "
                  "vertices' signed distance to the surface, DIR/surface_distance_K.txt): partners moved off "
                  "their vertices to the surface nearest the fitted motion (0: partners at the vertices)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_flag("--symmetrize", *symmetrize,
                "Also write DIR/symmetrized.ply: the shape's symmetric part under the group found (each vertex "
                "at the mean of where the rigid motions of the elements put it), the distance moved as quality");
  auto* regions_opt = cmd->add_option("--regions", *regions,
                  "Per-vertex region labels (one integer per line, negative = unlabelled): each symmetry's "
                  "report pairs every region with the region its image falls in (areas, overlap, asymmetry)");
  cmd->add_option("--region-seeds", *region_seeds,
                  "Landmark vertices, one per line ('vertexId' or SHREC's 'vertexId x y z'): the regions "
                  "are their geodesic Voronoi cells, label k = the k-th seed (instead of --regions)")
      ->excludes(regions_opt);
  cmd->add_option("--region-seeds-base", *region_seeds_base, "Index base of --region-seeds (TOSCA's .vts: 1)")
      ->capture_default_str();
  cmd->add_flag("--pair-seeds", *pair_seeds,
                "With --region-seeds: add each seed's images under the detected symmetries (unless within R of "
                "a seed), so that the cells pair; the seeds used go to DIR/region_seeds.txt");
  auto html = std::make_shared<bool>(false);
  cmd->add_flag("--report", *html, "Also write DIR/index.html (isosym report)");
  cmd->add_flag("-v,--verbose", [opts](int64_t) {
    opts->log = [](const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); };
  }, "Log each stage's sizes and decisions on stderr");
  cmd->callback([in, out, opts, require, method, html, mo, regions, region_seeds, region_seeds_base, pair_seeds,
                 area_options, rigid_options, symmetrize, guide] {
    const TriMesh mesh = load_mesh(*in);
    std::vector<int> labels;
    if (!regions->empty()) {
      labels = read_index_file(*regions);
      if (static_cast<int>(labels.size()) != mesh.num_vertices())
        throw InvalidInput(*regions + ": " + std::to_string(labels.size()) + " region labels for the " +
                           std::to_string(mesh.num_vertices()) + " vertices of " + in->path);
    }
    std::vector<int> seeds;
    if (!region_seeds->empty()) seeds = read_landmark_vertices(*region_seeds, mesh.num_vertices(), *region_seeds_base);
    if (*pair_seeds && seeds.empty()) throw InvalidInput("--pair-seeds needs --region-seeds");
    opts->guide = guide->read(mesh.num_vertices());
    ProgressBar bar(in->quiet);
    use_detection_options(*mo, *opts);
    const SymmetryResult r = detect_symmetries_with(*method, mesh, *mo, bar.callback());
    bar.finish();

    std::error_code ec;
    fs::create_directories(fs::path(*out) / "maps", ec);
    if (ec) throw IOError(*out + ": cannot create the output folder (" + ec.message() + ")");
    const GeodesicSolver solver(mesh);
    const auto base = base_colours(solver, r.samples);
    const double sqrt_area = std::sqrt(mesh.total_area());
    const std::vector<Eigen::VectorXd> area = area_asymmetries(solver, r, *area_options);
    const std::vector<RigidSymmetryFit> rigid = fit_rigid_symmetries(mesh, r, *rigid_options);
    const size_t given_seeds = seeds.size();
    PairedRegions paired;
    if (!labels.empty() || !seeds.empty()) {
      PairedRegionsOptions po;
      po.labels = labels;
      po.seeds = seeds;
      po.pair_seeds = *pair_seeds;
      paired = paired_regions(solver, r, po, area, rigid);
      seeds = paired.seeds;
      labels = paired.labels;
      if (*pair_seeds) write_index_file((fs::path(*out) / "region_seeds.txt").string(), seeds);
      // The labels go with the results, so that the report page can draw the regions.
      write_index_file((fs::path(*out) / "regions.txt").string(), labels);
    }

    nlohmann::json report;
    report["mesh"] = {{"file", in->path},
                      {"vertices", mesh.num_vertices()},
                      {"faces", mesh.num_faces()},
                      {"area", mesh.total_area()},
                      {"diameter", r.diameter}};
    report["method"] = *method;
    if (!regions->empty()) report["regions_file"] = *regions;
    if (!seeds.empty()) {
      report["region_seeds_file"] = *region_seeds;
      report["region_seeds"] = {{"given", given_seeds}, {"used", seeds.size()}, {"paired", *pair_seeds}};
      if (*pair_seeds) report["region_seeds"]["file"] = "region_seeds.txt";
    }
    if (!labels.empty()) report["region_labels"] = "regions.txt";
    report["parameters"] = {
        {"samples", opts->samples},
        {"anchors", opts->anchors},
        {"candidates", opts->candidates},
        {"epsilon", r.epsilon},
        {"epsilon_factor", opts->epsilon_factor},
        {"epsilon_retry_factor", opts->epsilon_retry_factor},
        {"retry_accept_relative", opts->retry_accept_relative},
        {"epsilon_over_diameter", r.epsilon / r.diameter},
        {"epsilon_over_R", r.epsilon / r.covering_radius},
        {"delta", r.delta},
        {"delta_over_diameter", r.delta / r.diameter},
        {"covering_radius", r.covering_radius},
        {"covering_radius_over_diameter", r.covering_radius / r.diameter},
        {"covering_radius_over_sqrt_area", r.covering_radius / sqrt_area},
        {"accept_distortion_floor_over_diameter", opts->accept_distortion},
        {"accept_relative", opts->accept_relative},
        {"accept_cap_over_diameter", opts->accept_cap},
        {"accept_fallback_cap_over_diameter", opts->accept_fallback_cap},
        {"accept_distortion_used", r.accept_distortion},
        {"accept_distortion_used_over_diameter", r.accept_distortion / r.diameter},
        {"max_fixed_patch", opts->max_fixed_patch},
        {"isolated_image_jump", opts->isolated_image_jump},
        {"copy_agreement", opts->copy_agreement},
        {"near_copy_agreement", opts->near_copy_agreement},
        {"near_copy_radius_factor", opts->near_copy_radius_factor},
        {"near_copy_radius", opts->near_copy_radius_factor * r.covering_radius},
        {"above_cap_copy_radius_factor", opts->above_cap_copy_radius},
        {"above_cap_copy_radius", opts->above_cap_copy_radius * r.delta},
        {"above_cap_copy_margin_over_diameter", opts->above_cap_copy_margin},
        {"above_cap_near_copy_agreement", opts->above_cap_near_copy_agreement},
        {"above_cap_copy_margin", opts->above_cap_copy_margin * r.diameter},
        {"max_symmetries", opts->max_symmetries},
        {"max_refined", opts->max_refined},
        {"max_completion_refined", opts->max_completion_refined},
        {"max_rejections", opts->max_rejections},
        {"refine", opts->refine},
        {"gmds_iterations", opts->gmds_iterations},
        {"gmds_probe_iterations", opts->gmds_probe_iterations},
        {"probe_factor", opts->probe_factor},
        {"probe_early_iterations", opts->probe_early_iterations},
        {"probe_early_factor", opts->probe_early_factor},
        {"probe_early_copies", opts->probe_early_copies},
        {"probe_refine_factor", opts->probe_refine_factor},
        {"gmds_settle_iterations", opts->gmds_settle_iterations},
        {"gmds_settle_tolerance", opts->gmds_settle_tolerance},
        {"gmds_settle_step_scale", opts->gmds_settle_step_scale},
        {"gmds_weight_sigma_over_diameter", opts->gmds_weight_sigma},
        {"complete", opts->complete},
        {"reseed_factor", opts->reseed_factor},
        {"consistent_group", opts->consistent_group},
        {"dense_neighbors", opts->dense_neighbors},
        {"seed", opts->seed},
        {"simplify_above", mo->simplify_above},
        {"simplified_vertices", mo->simplified_vertices},
        {"even_copy_retry", mo->even_copy_retry},
        {"larger_copy_vertices", mo->larger_copy_vertices},
        {"subdivide_below", mo->subdivide_below},
        {"detected_on_vertices", r.detected_on_vertices > 0 ? r.detected_on_vertices : mesh.num_vertices()},
        {"area_radius_over_R", area_options->radius_factor},
        {"rigid_steps", rigid_options->surface_steps},
        {"guide", guide->json()}};
    if (*method == "isosym" || *method == "zoomout") {
      const ZoomOutOptions& z = mo->zoomout;
      report["parameters"]["zoomout"] = {{"k_final", z.k_final},
                                         {"step", z.step},
                                         {"subsample", z.subsample},
                                         {"local_search_rings", z.local_search_rings},
                                         {"local_search_from_k", z.local_search_from_k},
                                         {"repair_orientation", z.repair_orientation},
                                         {"guard_departures", z.guard_departures},
                                         {"guard_tolerance_over_R", z.guard_tolerance_factor},
                                         {"drop_seamed_maps", z.drop_seamed_maps},
                                         {"retry_turned_the_other_way", z.retry_turned_the_other_way},
                                         {"retry_start_distortion_factor",  // JSON has no infinity
                                          std::isfinite(z.retry_start_distortion_factor)
                                              ? nlohmann::json(z.retry_start_distortion_factor)
                                              : nlohmann::json("inf")},
                                         {"keep_seamless_detected", z.keep_seamless_detected},
                                         {"polish_complete_group", z.polish_complete_group},
                                         {"max_fixed_patch", z.max_fixed_patch},
                                         {"mend_detected_seam_fraction", z.mend_detected_seam_fraction},
                                         {"mend_radii_over_covering_radius", z.mend_radii},
                                         {"seam_max_edges_at_5000_vertices", z.seam_max_edges},
                                         {"seam_jump", z.measure.seam_jump}};
    }
    // The reflections' fixed curves read the samples' distance maps (every method but the
    // baselines' own samplings keeps them).
    std::vector<int> curve_samples = r.samples;
    MatrixXfR curve_maps = r.sample_maps;
    if (curve_samples.empty()) curve_samples = farthest_point_samples(solver, std::min(128, mesh.num_vertices())).samples;
    if (curve_maps.rows() != static_cast<Eigen::Index>(curve_samples.size()) || curve_maps.cols() != mesh.num_vertices())
      curve_maps = solver.distance_matrix(curve_samples);
    // The samples' covering radius (a baseline's result may not carry it).
    const double curve_radius = r.covering_radius > 0 ? r.covering_radius : curve_maps.colwise().minCoeff().maxCoeff();
    // Guided: where each symmetry puts each guide point, beside where the guide says.
    const auto constraints = guide_constraints(opts->guide);
    std::vector<std::vector<double>> errors;
    if (!constraints.empty()) {
      std::vector<std::vector<int>> maps;
      for (const Symmetry& s : r.symmetries) maps.push_back(s.map);
      errors = guide_errors(solver, opts->guide, maps);
    }
    nlohmann::json list = nlohmann::json::array();
    for (size_t k = 0; k < r.symmetries.size(); ++k) {
      const Symmetry& s = r.symmetries[k];
      const std::string area_file = "area_asymmetry_" + std::to_string(k) + ".txt";
      write_value_file((fs::path(*out) / area_file).string(), area[k]);
      const std::string map_file = "maps/map_" + std::to_string(k) + ".txt";
      const std::string asym_file = "asymmetry_" + std::to_string(k) + ".txt";
      const std::string ply_file = "symmetry_" + std::to_string(k) + ".ply";
      write_index_file((fs::path(*out) / map_file).string(), s.map);
      write_value_file((fs::path(*out) / asym_file).string(), s.local_asymmetry);
      MeshAttributes attr;
      attr.colors.resize(mesh.num_vertices(), 3);
      for (int v = 0; v < mesh.num_vertices(); ++v) attr.colors.row(v) = base.row(s.map[v]);
      attr.quality = s.local_asymmetry;
      write_mesh((fs::path(*out) / ply_file).string(), mesh.V(), mesh.F(), attr);
      list.push_back({{"index", k},
                      {"kind", s.kind},
                      {"order", s.order},
                      {"orientation_reversing", s.orientation_reversing},
                      {"distortion_max", s.distortion_max / r.diameter},
                      {"distortion_mean", s.distortion_mean / r.diameter},
                      {"distortion_max_raw", s.distortion_max},
                      {"distortion_mean_raw", s.distortion_mean},
                      {"global_asymmetry", s.global_asymmetry / r.diameter},
                      {"global_asymmetry_raw", s.global_asymmetry},
                      {"seam_edges", s.seam_edges},
                      {"fixed_patch", s.fixed_patch},
                      {"map", map_file},
                      {"asymmetry", asym_file},
                      {"ply", ply_file},
                      {"area_asymmetry", area_asymmetry_json(mesh, area[k], area_file)}});
      add_guide_errors(list.back(), s, r.diameter);
      if (!constraints.empty()) list.back()["guide_points"] = guide_points_json(mesh, constraints, s.map, errors[k], r.diameter);
      if (k > 0) {
        const std::string rigid_file = "mirror_distance_" + std::to_string(k) + ".txt";
        write_value_file((fs::path(*out) / rigid_file).string(), rigid[k].mirror_distance);
        list.back()["rigid"] = rigid_json(mesh, rigid[k], r.diameter, rigid_file);
        const std::string surface_file = "surface_distance_" + std::to_string(k) + ".txt";
        write_value_file((fs::path(*out) / surface_file).string(), rigid[k].surface_distance);
        list.back()["rigid"]["surface"] = surface_distance_json(mesh, rigid[k], r.diameter, surface_file);
      }
      if (!labels.empty() && k > 0) {
        nlohmann::json pairs = nlohmann::json::array();
        for (const RegionPair& p : paired.pairs[k])
          pairs.push_back({{"label", p.label},
                           {"vertices", p.vertices},
                           {"area", p.area},
                           {"partner", p.partner},
                           {"overlap", p.overlap},
                           {"partner_area", p.partner_area},
                           {"area_ratio", p.area_ratio},
                           {"asymmetry_mean", p.asymmetry_mean / r.diameter},
                           {"asymmetry_mean_raw", p.asymmetry_mean},
                           {"area_asymmetry_mean", p.area_asymmetry_mean},
                           {"mirror_distance_mean", p.mirror_distance_mean / r.diameter},
                           {"mirror_distance_mean_raw", p.mirror_distance_mean},
                           {"surface_distance_mean", p.surface_distance_mean / r.diameter},
                           {"surface_distance_mean_raw", p.surface_distance_mean}});
        list.back()["regions"] = pairs;
      }
      if (s.kind == "rotation") {
        nlohmann::json points = nlohmann::json::array();
        for (const FixedPoint& p : rotation_fixed_points(mesh, curve_samples, curve_maps, s.map, curve_radius))
          points.push_back({{"vertex", p.vertex},
                            {"position", position_of(mesh, p.vertex)},
                            {"moved_over_diameter", p.moved / r.diameter},
                            {"region_vertices", p.region_vertices}});
        list.back()["fixed_points"] = points;
      }
      if (s.kind == "reflection") {
        const FixedCurve curve = reflection_fixed_curve(mesh, curve_samples, curve_maps, s.map);
        const std::string curve_file = "fixed_curve_" + std::to_string(k) + ".obj";
        write_polyline_obj((fs::path(*out) / curve_file).string(), curve.points, curve.segments);
        const std::string side_file = "side_" + std::to_string(k) + ".txt";
        write_value_file((fs::path(*out) / side_file).string(), curve.side);
        const double split = curve.area_positive + curve.area_negative;
        list.back()["fixed_curve"] = {{"file", curve_file},
                                      {"side", side_file},
                                      {"length_over_diameter", curve.length / r.diameter},
                                      {"length_raw", curve.length},
                                      {"components", curve.components},
                                      {"points", curve.points.rows()},
                                      {"area_positive_raw", curve.area_positive},
                                      {"area_negative_raw", curve.area_negative},
                                      {"area_imbalance", split > 0 ? std::abs(curve.area_positive - curve.area_negative) / split : 0.0}};
      }
    }
    report["symmetries"] = list;
    if (*symmetrize) {
      const Eigen::MatrixXd S = symmetrized_positions(mesh, rigid);
      MeshAttributes attr;
      attr.quality = (S - mesh.V()).rowwise().norm();
      write_mesh((fs::path(*out) / "symmetrized.ply").string(), S, mesh.F(), attr);
      const double moved_rms = std::sqrt(mesh.vertex_areas().dot(attr.quality.cwiseAbs2()) / mesh.total_area());
      report["symmetrized"] = {{"file", "symmetrized.ply"},
                               {"elements", rigid.size()},
                               {"moved_rms_raw", moved_rms},
                               {"moved_rms_over_diameter", moved_rms / r.diameter},
                               {"moved_max_raw", attr.quality.maxCoeff()},
                               {"moved_max_over_diameter", attr.quality.maxCoeff() / r.diameter}};
    }
    report["group"] = group_json(r.group);
    report["coarse_candidates"] = r.coarse_candidates;
    report["refined_candidates"] = r.refined_candidates;
    report["warnings"] = r.warnings;
    nlohmann::json timings(r.timings_s);
    report["timings_s"] = timings;
    // What the timings ran on: OpenMP's threads, how idle ones wait, and glibc's tunables
    // (main sets a passive policy and huge-page advice unless the environment has its own).
    const auto at_start = [](const char* name) {
      const std::optional<std::string> value = environment_at_start(name);
      return value ? nlohmann::json(*value) : nlohmann::json();
    };
    report["environment"] = {{"openmp_threads", omp_get_max_threads()},
                             {"omp_wait_policy", at_start("OMP_WAIT_POLICY")},
                             {"glibc_tunables", at_start("GLIBC_TUNABLES")}};
    write_text_file((fs::path(*out) / "report.json").string(), report.dump(2) + "\n");

    nlohmann::json summary = {{"report", (fs::path(*out) / "report.json").string()},
                              {"method", *method},
                              {"symmetries", r.symmetries.size()},
                              {"group", r.group.name},
                              {"total_s", r.timings_s.at("total")}};
    if (*html) summary["report_html"] = make_report(*out, false);
    // Not progress: shown under --quiet too.
    for (const std::string& w : r.warnings) std::fprintf(stderr, "warning: %s: %s\n", in->path.c_str(), w.c_str());
    print_json(summary);
    if (*require && r.symmetries.size() < 2)
      throw ExitError(kNoSymmetry, in->path + ": no symmetry other than the identity was found");
  });
}

}  // namespace isosym::cli
