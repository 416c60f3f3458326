// SPDX-License-Identifier: MPL-2.0
// `isosym partial` (fuzzy partial symmetry, one point or a (λ0, η) sweep) and `isosym cut`
// (remove a geodesic ball, for building partial-symmetry test data).
#include "cli_common.hpp"
#include "isosym/partial.hpp"
#include "isosym/symmetry.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

namespace isosym::cli {
namespace {

namespace fs = std::filesystem;

std::vector<double> parse_grid(const std::string& text, const std::string& what) {
  std::vector<double> values;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    try {
      size_t used = 0;
      values.push_back(std::stod(item, &used));
      if (used != item.size()) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      throw ExitError(kInvalidInput, what + ": '" + item + "' is not a number");
    }
  }
  if (values.empty()) throw ExitError(kInvalidInput, what + ": empty list");
  return values;
}

nlohmann::json point_json(const PartialSweepPoint& p, int index) {
  const PartialResult& r = p.result;
  nlohmann::json timings(r.timings_s);
  return {{"index", index},
          {"lambda", p.partiality},
          {"eta", p.eta},
          {"membership", "membership_" + std::to_string(index) + ".txt"},
          {"map", "partial_map_" + std::to_string(index) + ".txt"},
          {"ply", "partial_" + std::to_string(index) + ".ply"},
          {"area_fraction", r.area_fraction},
          {"fuzzy_partiality", r.fuzzy_partiality},
          {"boundary_length", r.boundary_length},
          {"boundary_length_over_sqrt_area", r.boundary_length_relative},
          {"distortion_max", r.distortion_max},
          {"distortion_mean", r.distortion_mean},
          {"tolerance_over_diameter", r.tolerance},
          {"start_asymmetry_median_over_diameter", r.start_asymmetry_median},
          {"full_distortion_max", r.full_distortion_max},
          {"full_distortion_mean", r.full_distortion_mean},
          {"iterations", r.iterations},
          {"objective", r.objective},
          {"pareto", p.pareto},
          {"timings_s", timings}};
}

}  // namespace

void add_partial_commands(CLI::App& app) {
  {
    auto* cmd = app.add_subcommand("partial", "Find a partial intrinsic symmetry (fuzzy part, Eq. 28)");
    auto in = std::make_shared<MeshInputOptions>();
    auto out = std::make_shared<std::string>();
    auto po = std::make_shared<PartialOptions>();
    auto start_options = std::make_shared<PartialStartOptions>();  // detection, start, copy
    SymmetryOptions* so = &start_options->detect;
    auto sweep = std::make_shared<bool>(false);
    auto lambdas = std::make_shared<std::string>("0.005,0.01,0.02,0.05,0.3");
    auto etas = std::make_shared<std::string>("0,0.02,0.1,0.5");
    in->add_to(*cmd);
    cmd->add_option("-o,--out", *out, "Output folder")->required();
    cmd->add_option("--partiality", po->partiality, "λ0: largest fraction of the area the part may drop")
        ->capture_default_str();
    cmd->add_option("--eta", po->eta, "η: weight of the boundary length (units of sqrt(area))")
        ->capture_default_str();
    cmd->add_option("--tolerance", po->tolerance,
                    "τ: RMS distortion (fraction of the diameter) above which a vertex is dropped; "
                    "0: --tolerance-factor × the full map's median RMS distortion, at least "
                    "--tolerance-floor-edges mean edge lengths")
        ->capture_default_str();
    cmd->add_option("--tolerance-floor-edges", po->tolerance_floor_edges,
                    "With --tolerance 0: τ is at least this many mean edge lengths (an exact symmetry's map has "
                    "no noise to set τ from)")
        ->capture_default_str();
    cmd->add_option("--tolerance-factor", po->tolerance_factor,
                    "With --tolerance 0: τ as a multiple of the full map's median RMS distortion")
        ->capture_default_str();
    cmd->add_option("--smoothing", po->asymmetry_smoothing,
                    "1-ring averaging passes of the signed distortions before they are squared")
        ->capture_default_str();
    cmd->add_option("--outer-iterations", po->outer_iterations, "Alternations of the u- and g-steps")
        ->capture_default_str();
    cmd->add_flag("!--keep-fixed-patches", po->drop_fixed_patches,
                  "Leave in the part a patch the map keeps in place (by default such a patch, larger than a disc "
                  "of radius R, is dropped: an isometry fixing an open set of a connected part is the identity)");
    cmd->add_flag("--sweep", *sweep, "Solve every (λ0, η) of --lambdas × --etas; mark the Pareto set");
    cmd->add_option("--lambdas", *lambdas, "λ0 grid for --sweep (comma-separated)")->capture_default_str();
    cmd->add_option("--etas", *etas, "η grid for --sweep (comma-separated)")->capture_default_str();
    cmd->add_option("--symmetry", start_options->symmetry,
                    "Index of the full-symmetry candidate to start from (default: of the --starts least "
                    "distorted non-identity ones, the one whose part has the least objective)");
    cmd->add_option("--starts", start_options->starts,
                    "Without --symmetry: solve from this many of the least distorted candidates and keep the "
                    "part of least objective (Eq. 28, at the first start's τ); 1: the least distorted alone")
        ->check(CLI::PositiveNumber)
        ->capture_default_str();
    cmd->add_option("--max-rejections", so->max_rejections,
                    "The full detection stops refining candidates after this many rejected in a row (raise it "
                    "with --starts, so that the search reaches more candidates)")
        ->check(CLI::PositiveNumber)
        ->capture_default_str();
    cmd->add_option("-m,--samples", so->samples, "Farthest-point samples M")->capture_default_str();
    cmd->add_option("--accept-cap", so->accept_cap,
                    "Full candidates accepted up to this mean distortion (fraction of the diameter)")
        ->capture_default_str();
    cmd->add_option("--seed", so->seed, "Seed of every randomised step")->capture_default_str();
    add_simplify_options(*cmd, start_options->simplify_above, start_options->simplified_vertices);
    add_subdivide_option(*cmd, start_options->subdivide_below);
    auto guide = std::make_shared<GuideFileOptions>();
    guide->add_to(*cmd);
    cmd->callback([in, out, po, start_options, sweep, lambdas, etas, guide] {
      const SymmetryOptions* so = &start_options->detect;
      const TriMesh mesh = load_mesh(*in);
      start_options->detect.guide = guide->read(mesh.num_vertices());
      ProgressBar bar(in->quiet);
      // A large mesh: detection and minimisation on a simplified copy, results carried back.
      const PartialStart start = start_partial_symmetry(mesh, *start_options, bar.callback(), *po);
      if (!start.not_simplified.empty() && !in->quiet)
        std::fprintf(stderr, "%s: simplification skipped (%s): working at full resolution\n", in->path.c_str(),
                     start.not_simplified.c_str());
      if (!start.solver)
        throw ExitError(kNoSymmetry, in->path + ": no full-symmetry candidate to start a partial symmetry from" +
                                         (guide->path.empty() ? "" : " that respects --pairs"));
      const SymmetryResult& full = start.full;
      const TriMesh* coarse = start.copy.get();
      const int k = start.symmetry;
      const PartialSymmetrySolver& solver = *start.solver;
      std::vector<PartialSweepPoint> points;
      if (*sweep) {
        points = partial_symmetry_sweep(solver, parse_grid(*lambdas, "--lambdas"), parse_grid(*etas, "--etas"),
                                        start.solve_options, bar.callback());
      } else {
        PartialSweepPoint p;
        p.partiality = po->partiality;
        p.eta = po->eta;
        p.result = start.result;  // solved while choosing the start
        p.pareto = true;
        points.push_back(std::move(p));
      }
      bar.finish();

      std::error_code ec;
      fs::create_directories(*out, ec);
      if (ec) throw IOError(*out + ": cannot create the output folder (" + ec.message() + ")");
      const GeodesicSolver geodesics(mesh);
      std::vector<int> colour_samples = full.samples;
      if (coarse) {
        Eigen::MatrixXd at(full.samples.size(), 3);
        for (size_t j = 0; j < full.samples.size(); ++j) at.row(j) = coarse->V().row(full.samples[j]);
        colour_samples = nearest_rows(at, mesh.V());
      }
      const Colours base = base_colours(geodesics, colour_samples);
      nlohmann::json list = nlohmann::json::array();
      for (size_t i = 0; i < points.size(); ++i) {
        const PartialResult& r = points[i].result;
        const nlohmann::json j = point_json(points[i], static_cast<int>(i));
        write_value_file((fs::path(*out) / j["membership"].get<std::string>()).string(), r.membership);
        write_index_file((fs::path(*out) / j["map"].get<std::string>()).string(), r.map);
        MeshAttributes attr;
        attr.colors.resize(mesh.num_vertices(), 3);
        for (int v = 0; v < mesh.num_vertices(); ++v) {
          if (r.map[v] >= 0) attr.colors.row(v) = base.row(r.map[v]);
          else attr.colors.row(v).setConstant(150);  // grey outside the part
        }
        attr.quality = r.membership;
        write_mesh((fs::path(*out) / j["ply"].get<std::string>()).string(), mesh.V(), mesh.F(), attr);
        list.push_back(j);
      }
      nlohmann::json report;
      report["mesh"] = {{"file", in->path},
                        {"vertices", mesh.num_vertices()},
                        {"faces", mesh.num_faces()},
                        {"area", mesh.total_area()},
                        {"diameter", full.diameter}};
      report["parameters"] = {{"partiality", po->partiality},
                              {"eta", po->eta},
                              {"tolerance_over_diameter", po->tolerance},
                              {"tolerance_factor", po->tolerance_factor},
                              {"tolerance_floor_edges", po->tolerance_floor_edges},
                              {"asymmetry_smoothing", po->asymmetry_smoothing},
                              {"restart_membership", po->restart_membership},
                              {"drop_fixed_patches", po->drop_fixed_patches},
                              {"bump_width", po->bump_width},
                              {"outer_iterations", po->outer_iterations},
                              {"u_iterations", po->u_iterations},
                              {"gmds_iterations", po->gmds_iterations},
                              {"sweep", *sweep},
                              {"symmetry", k},
                              {"symmetry_kind", full.symmetries[k].kind},
                              {"starts", start_options->starts},
                              {"max_rejections", so->max_rejections},
                              {"samples", so->samples},
                              {"accept_cap_over_diameter", so->accept_cap},
                              {"seed", so->seed},
                              {"simplify_above", start_options->simplify_above},
                              {"subdivide_below", start_options->subdivide_below},
                              {"detected_on_vertices", coarse ? coarse->num_vertices() : 0},
                              {"guide", guide->json()}};
      if (full.symmetries[k].guide_error_max >= 0)  // the start's guide error, on the mesh it was detected on
        report["parameters"]["guide"]["start_error_max_over_diameter"] = full.symmetries[k].guide_error_max / full.diameter;
      report["points"] = list;
      // Every start tried, the chosen one (least objective) marked.
      nlohmann::json trials = nlohmann::json::array();
      for (const PartialStart::Trial& t : start.trials)
        trials.push_back({{"symmetry", t.symmetry},
                          {"kind", full.symmetries[t.symmetry].kind},
                          {"full_distortion_mean", full.symmetries[t.symmetry].distortion_mean / full.diameter},
                          {"objective", t.objective},
                          {"area_fraction", t.area_fraction},
                          {"distortion_mean", t.distortion_mean},
                          {"chosen", t.symmetry == k}});
      report["start_trials"] = trials;
      nlohmann::json timings(full.timings_s);
      report["timings_s"] = {{"detect", timings}};
      double total = 0;
      for (const auto& p : points) total += p.result.timings_s.at("total");
      report["timings_s"]["partial_total"] = total;
      write_text_file((fs::path(*out) / "partial.json").string(), report.dump(2) + "\n");

      nlohmann::json summary = nlohmann::json::array();
      for (const auto& j : list)
        summary.push_back({{"lambda", j["lambda"]},
                           {"eta", j["eta"]},
                           {"area_fraction", j["area_fraction"]},
                           {"boundary_length_over_sqrt_area", j["boundary_length_over_sqrt_area"]},
                           {"distortion_mean", j["distortion_mean"]},
                           {"pareto", j["pareto"]}});
      print_json({{"report", (fs::path(*out) / "partial.json").string()}, {"points", summary}});
    });
  }
  {
    auto* cmd = app.add_subcommand("cut", "Remove a geodesic ball from a mesh (partial-symmetry test data)");
    auto in = std::make_shared<MeshInputOptions>();
    auto out = std::make_shared<std::string>();
    auto map_out = std::make_shared<std::string>();
    auto ball = std::make_shared<std::vector<double>>();
    in->add_to(*cmd);
    cmd->add_option("--remove-ball", *ball, "VERTEX RADIUS: 0-based centre, radius relative to sqrt(area)")
        ->expected(2)
        ->required();
    cmd->add_option("-o,--out", *out, "Output mesh (.off, .ply, .obj)")->required();
    cmd->add_option("--map-out", *map_out, "Index map new -> old, one 0-based index per line");
    cmd->callback([in, out, map_out, ball] {
      const TriMesh mesh = load_mesh(*in);
      const double v = (*ball)[0];
      if (v != std::floor(v)) throw ExitError(kInvalidInput, "--remove-ball: the vertex must be an integer");
      const CutMesh cut = cut_geodesic_ball(mesh, static_cast<int>(v), (*ball)[1]);
      write_mesh(*out, cut.V, cut.F);
      if (!map_out->empty()) write_index_file(*map_out, cut.new_to_old);
      print_json({{"out", *out},
                  {"vertices", cut.V.rows()},
                  {"faces", cut.F.rows()},
                  {"removed_vertices", cut.removed_vertices}});
    });
  }
}

}  // namespace isosym::cli
