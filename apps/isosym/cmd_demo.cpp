// SPDX-License-Identifier: MPL-2.0
// `isosym demo [--out DIR]`: the whole method in one go on two built-in shapes (the pentapus,
// D5, and the posed humanoid, C2): generate, detect, space, report; prints the page to open.
#include "cli_common.hpp"
#include "cmd_space.hpp"
#include "isosym/geodesic.hpp"
#include "isosym/io.hpp"
#include "isosym/sampling.hpp"
#include "isosym/shapes.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>

namespace isosym::cli {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// Runs one isosym subcommand in this process (same code path as the command line) and returns
// the JSON summary it prints.
nlohmann::json run_subcommand(void (*add)(CLI::App&), const std::vector<std::string>& args) {
  CLI::App app{"isosym"};
  app.require_subcommand(1);
  add(app);
  std::vector<const char*> argv{"isosym"};
  for (const auto& a : args) argv.push_back(a.c_str());
  std::ostringstream captured;
  std::streambuf* old = std::cout.rdbuf(captured.rdbuf());
  try {
    app.parse(static_cast<int>(argv.size()), argv.data());
  } catch (...) {
    std::cout.rdbuf(old);
    throw;
  }
  std::cout.rdbuf(old);
  try {
    return nlohmann::json::parse(captured.str());
  } catch (const nlohmann::json::exception&) {
    return nlohmann::json::object();
  }
}

std::string html_escape(const std::string& s) {
  std::string out;
  for (char c : s) out += c == '<' ? "&lt;" : c == '>' ? "&gt;" : c == '&' ? "&amp;" : std::string(1, c);
  return out;
}

}  // namespace

void add_demo_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "demo", "Run the whole method on the pentapus (D5) and a posed humanoid (C2) and write reports");
  auto out = std::make_shared<std::string>("isosym-demo");
  auto png = std::make_shared<bool>(false);
  auto quiet = std::make_shared<bool>(false);
  auto shapes = std::make_shared<std::vector<std::string>>(
      std::vector<std::string>{"pentapus", "humanoid-posed"});
  cmd->add_option("-o,--out", *out, "Output folder")->capture_default_str();
  cmd->add_option("--shapes", *shapes, "Built-in shapes to run (isosym generate --help)")
      ->capture_default_str();
  cmd->add_flag("--png", *png, "Also draw the pictures as PNG (headless chromium)");
  cmd->add_flag("-q,--quiet", *quiet, "No progress lines on stderr");
  cmd->callback([out, png, quiet, shapes] {
    const auto t_all = Clock::now();
    std::error_code ec;
    fs::create_directories(*out, ec);
    if (ec) throw IOError(*out + ": cannot create the output folder (" + ec.message() + ")");
    nlohmann::json summary = nlohmann::json::array();
    std::ostringstream links;
    for (const std::string& name : *shapes) {
      const auto t_shape = Clock::now();
      const fs::path dir = fs::path(*out) / name;
      fs::create_directories(dir, ec);
      if (ec) throw IOError(dir.string() + ": cannot create folder (" + ec.message() + ")");
      const std::string mesh_path = (dir / (name + ".off")).string();
      const GeneratedShape shape = make_shape(name);
      write_mesh(mesh_path, shape.V, shape.F);
      if (!*quiet) std::fprintf(stderr, "%s: %d vertices, detecting symmetries...\n", name.c_str(), int(shape.V.rows()));

      // Paired regions as a user with unpaired landmarks gets them: a few farthest-point samples,
      // closed under the detected symmetries (--pair-seeds), so that their Voronoi cells pair.
      std::vector<std::string> detect_args = {"detect", mesh_path, "--out", dir.string(), "-q"};
      if (shape.symmetries.size() >= 2) {
        const TriMesh generated(shape.V, shape.F);
        const GeodesicSolver solver(generated);
        FarthestPointOptions fo;
        fo.with_distance_maps = false;
        // Fewer for a larger group, whose images multiply them (humanoid 10, pentapus 2).
        const int count = std::max(2, 20 / static_cast<int>(shape.symmetries.size()));
        const std::string seeds_path = (dir / "landmarks.txt").string();
        write_index_file(seeds_path, farthest_point_samples(solver, count, fo).samples);
        detect_args.insert(detect_args.end(), {"--region-seeds", seeds_path, "--pair-seeds"});
      }
      const auto t = Clock::now();
      const nlohmann::json detect = run_subcommand(add_detect_commands, detect_args);
      const double detect_s = seconds_since(t);

      // Partial symmetry (issue 4) at the default λ0, η: on these whole shapes the part keeps
      // nearly everything; the report shows its membership and the map inside it.
      if (!*quiet) std::fprintf(stderr, "%s: partial symmetry...\n", name.c_str());
      const auto t_partial = Clock::now();
      run_subcommand(add_partial_commands, {"partial", mesh_path, "--out", dir.string(), "-q"});
      const double partial_s = seconds_since(t_partial);

      if (!*quiet) std::fprintf(stderr, "%s: symmetry space...\n", name.c_str());
      const auto t_space = Clock::now();
      MeshInputOptions in;
      in.path = mesh_path;
      const TriMesh mesh = load_mesh(in);
      SpaceRunOptions run;
      run.quiet = true;
      SymmetrySpaceOptions so;
      so.epsilon_sweep = default_epsilon_sweep();
      const nlohmann::json space = run_space(mesh, mesh_path, dir.string(), so, run);
      const double space_s = seconds_since(t_space);

      const nlohmann::json report = make_report(dir.string(), *png);
      const std::string group = detect.value("group", std::string("?"));
      const int count = detect.value("symmetries", 0);
      summary.push_back({{"shape", name},
                         {"expected_group", shape.expected_group},
                         {"group", group},
                         {"symmetries", count},
                         {"space_clusters", space.value("clusters", 0)},
                         {"detect_s", detect_s},
                         {"partial_s", partial_s},
                         {"space_s", space_s},
                         {"total_s", seconds_since(t_shape)},
                         {"report", report.value("index_html", std::string())},
                         {"report_bytes", report.value("bytes", 0)}});
      if (report.contains("png")) summary.back()["png"] = report["png"];
      links << "<li><a href=\"" << html_escape(name) << "/index.html\">" << html_escape(name)
            << "</a>: group " << html_escape(group) << " (expected " << html_escape(shape.expected_group)
            << "), " << count << " symmetries, " << space.value("clusters", 0)
            << " clusters in the symmetry space</li>\n";
      if (!*quiet)
        std::fprintf(stderr, "%s: group %s, %d symmetries (%.1f s)\n", name.c_str(), group.c_str(), count,
                     seconds_since(t_shape));
    }
    const fs::path index = fs::absolute(fs::path(*out) / "index.html");
    write_text_file(index.string(),
                    "<!doctype html>\n<html lang=\"en\">\n<head><meta charset=\"utf-8\">"
                    "<title>isosym demo</title></head>\n<body style=\"font-family: sans-serif; "
                    "max-width: 50em; margin: 2em auto\">\n<h1>isosym demo</h1>\n<p>Intrinsic "
                    "symmetries of non-rigid shapes (Raviv, Bronstein, Bronstein, Kimmel): "
                    "detection, group, local asymmetry and the space of symmetries.</p>\n<ul>\n" +
                        links.str() + "</ul>\n</body>\n</html>\n");
    const nlohmann::json result = {{"open", "file://" + index.string()},
                                   {"shapes", summary},
                                   {"total_s", seconds_since(t_all)}};
    print_json(result);
    std::printf("Open the report: file://%s\n", index.string().c_str());
  });
}

}  // namespace isosym::cli
