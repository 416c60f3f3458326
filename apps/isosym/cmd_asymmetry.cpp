// SPDX-License-Identifier: MPL-2.0
// `isosym asymmetry MESH...`: detect each shape's symmetry and report its asymmetry as one row
// per mesh (JSON on stdout, optionally CSV), for studies over many shapes (faces, organs, scans).
#include "cli_common.hpp"
#include "isosym/baselines.hpp"
#include "isosym/partial.hpp"
#include "isosym/symmetry.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <sstream>

namespace isosym::cli {

namespace {

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

const char* const kColumns[] = {"mesh",
                                "vertices",
                                "group",
                                "found",
                                "symmetry",
                                "kind",
                                "distortion_mean",
                                "global_asymmetry",
                                "local_asymmetry_mean",
                                "area_asymmetry_mean_abs",
                                "area_asymmetry_p95",
                                "area_asymmetry_max",
                                "halves_imbalance",
                                "rigid_rms",
                                "rigid_max",
                                "surface_rms",
                                "surface_max",
                                "pairs_file",
                                "guide_error_max",
                                "guide_error_mean",
                                "seconds"};

std::string csv_cell(const nlohmann::json& v) {
  if (v.is_null()) return "";
  if (v.is_string()) {
    std::string s = v.get<std::string>();
    if (s.find_first_of(",\"\n") == std::string::npos) return s;
    std::string q = "\"";
    for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
  }
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_number_integer()) return std::to_string(v.get<long long>());
  return format_number(v.get<double>());
}

}  // namespace

void add_asymmetry_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "asymmetry", "Detect each mesh's symmetry and tabulate its asymmetry, one row per mesh (JSON; --csv)");
  auto meshes = std::make_shared<std::vector<std::string>>();
  auto in = std::make_shared<MeshInputOptions>();
  auto csv = std::make_shared<std::string>();
  auto kind = std::make_shared<std::string>("reflection");
  auto method = std::make_shared<std::string>("isosym");
  auto opts = std::make_shared<SymmetryOptions>();
  auto mo = std::make_shared<MethodOptions>();
  auto area_options = std::make_shared<AreaAsymmetryOptions>();
  auto rigid_options = std::make_shared<RigidSymmetryOptions>();
  cmd->add_option("meshes", *meshes, "Input meshes (OFF, PLY, OBJ, STL)")->required();
  in->add_to(*cmd, false);
  cmd->add_option("--csv", *csv, "Also write the rows as CSV here");
  cmd->add_option("--kind", *kind,
                  "Which symmetry a row reports: the least distorted reflection, rotation, or any")
      ->check(CLI::IsMember({"reflection", "rotation", "any"}))
      ->capture_default_str();
  cmd->add_option("--method", *method, "Detection method (as detect --method)")
      ->check(CLI::IsMember(method_names()))
      ->capture_default_str();
  cmd->add_option("--area-radius", area_options->radius_factor,
                  "Scale of the signed area asymmetry, in units of the covering radius R (as detect)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--rigid-steps", rigid_options->surface_steps,
                  "Point-to-surface steps of the rigid fit (as detect): the columns rigid_rms, rigid_max")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  add_symmetry_options(*cmd, *opts);
  add_simplify_options(*cmd, mo->simplify_above, mo->simplified_vertices);
  add_subdivide_option(*cmd, mo->subdivide_below);
  // Landmark pairs, one file for every mesh (registered scans: the same vertex ids) or one per
  // mesh: they guide each detection, and each row gives where the symmetry puts every landmark
  // against its partner.
  auto guide = std::make_shared<GuideFileOptions>();
  guide->add_to(*cmd, true);
  cmd->callback([meshes, in, csv, kind, method, opts, mo, area_options, rigid_options, guide] {
    // Every mesh is read and checked before any work, so a bad file stops the run at once and
    // nothing is written.
    std::vector<TriMesh> loaded;
    std::vector<SymmetryGuide> guides;
    guide->file_for(0, meshes->size());  // a wrong number of --pairs files stops the run before any reading
    for (const std::string& path : *meshes) {
      MeshInputOptions one = *in;
      one.path = path;
      loaded.push_back(load_mesh(one));
      guides.push_back(guide->read_for(guides.size(), meshes->size(), loaded.back().num_vertices()));
    }
    use_detection_options(*mo, *opts);
    nlohmann::json rows = nlohmann::json::array();
    std::vector<double> global, area_mean, rigid_rms, surface_rms, guide_mean;
    std::string most_asymmetric;
    double most = -1;
    for (size_t i = 0; i < loaded.size(); ++i) {
      const std::string& path = (*meshes)[i];
      if (!in->quiet) std::fprintf(stderr, "[%zu/%zu] %s\n", i + 1, loaded.size(), path.c_str());
      const auto start = std::chrono::steady_clock::now();
      const TriMesh& mesh = loaded[i];
      mo->isosym.guide = guides[i];
      const SymmetryResult r = detect_symmetries_with(*method, mesh, *mo);
      nlohmann::json row = {{"mesh", path},
                            {"vertices", mesh.num_vertices()},
                            {"group", r.group.name},
                            {"symmetries", r.symmetries.size()}};
      if (!guide->paths.empty()) row["pairs_file"] = guide->file_for(i, loaded.size());
      const int k = least_distorted_symmetry(r, *kind == "any" ? "" : *kind);
      row["found"] = k > 0;
      if (k > 0) {
        const GeodesicSolver solver(mesh);
        const std::vector<Eigen::VectorXd> area = area_asymmetries(solver, r, *area_options);
        const AsymmetrySummary s = summarize_asymmetry(solver, r, k, area[k], *rigid_options);
        const auto& p = mesh.V().row(s.area.max_vertex);
        row["symmetry"] = k;
        row["kind"] = s.kind;
        row["distortion_mean"] = s.distortion_mean;
        row["global_asymmetry"] = s.global_asymmetry;
        row["local_asymmetry_mean"] = s.local_asymmetry_mean;
        row["area_asymmetry_mean_abs"] = s.area.mean_abs;
        row["area_asymmetry_p95"] = s.area.abs_p95;
        row["area_asymmetry_max"] = s.area.max;
        row["area_asymmetry_max_vertex"] = s.area.max_vertex;
        row["area_asymmetry_max_position"] = {p(0), p(1), p(2)};
        row["halves_imbalance"] = s.halves_imbalance >= 0 ? nlohmann::json(s.halves_imbalance) : nlohmann::json();
        row["rigid_rms"] = s.rigid_rms;
        row["rigid_max"] = s.rigid_max;
        row["surface_rms"] = s.surface_rms;
        row["surface_max"] = s.surface_max;
        if (!guides[i].empty()) {
          const Symmetry& g = r.symmetries[k];
          row["guide_error_max"] = g.guide_error_max / r.diameter;
          row["guide_error_mean"] = g.guide_error_mean / r.diameter;
          guide_mean.push_back(g.guide_error_mean / r.diameter);
          row["guide_points"] = guide_points_json(mesh, guide_constraints(guides[i]), g.map,
                                                  guide_errors(solver, guides[i], {g.map}).front(), r.diameter);
        }
        global.push_back(s.global_asymmetry);
        area_mean.push_back(s.area.mean_abs);
        rigid_rms.push_back(s.rigid_rms);
        surface_rms.push_back(s.surface_rms);
        if (s.area.mean_abs > most) {
          most = s.area.mean_abs;
          most_asymmetric = path;
        }
      }
      row["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      rows.push_back(row);
    }
    nlohmann::json out;
    out["parameters"] = {{"kind", *kind},
                         {"method", *method},
                         {"samples", opts->samples},
                         {"area_radius_over_R", area_options->radius_factor},
                         {"rigid_steps", rigid_options->surface_steps},
                         {"guide", guide->json()}};
    out["shapes"] = rows;
    out["summary"] = {{"shapes", rows.size()},
                      {"found", global.size()},
                      {"median_global_asymmetry", median(global)},
                      {"median_area_asymmetry_mean_abs", median(area_mean)},
                      {"median_rigid_rms", median(rigid_rms)},
                      {"median_surface_rms", median(surface_rms)},
                      {"median_guide_error_mean", guide_mean.empty() ? nlohmann::json() : nlohmann::json(median(guide_mean))},
                      {"most_asymmetric", most_asymmetric.empty() ? nlohmann::json() : nlohmann::json(most_asymmetric)}};
    if (!csv->empty()) {
      std::ostringstream text;
      for (size_t c = 0; c < std::size(kColumns); ++c) text << (c ? "," : "") << kColumns[c];
      text << '\n';
      for (const nlohmann::json& row : rows) {
        for (size_t c = 0; c < std::size(kColumns); ++c)
          text << (c ? "," : "") << csv_cell(row.value(kColumns[c], nlohmann::json()));
        text << '\n';
      }
      write_text_file(*csv, text.str());
    }
    print_json(out);
  });
}

}  // namespace isosym::cli
