// SPDX-License-Identifier: MPL-2.0
// Shared pieces of the isosym command-line tool: exit codes, progress bar, mesh loading.
#pragma once

#include "isosym/baselines.hpp"
#include "isosym/common.hpp"
#include "isosym/geodesic.hpp"
#include "isosym/io.hpp"
#include "isosym/mesh.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <array>
#include <chrono>
#include <string>

namespace isosym::cli {

enum ExitCode { kOk = 0, kFailure = 1, kInvalidInput = 2, kNoSymmetry = 3, kOutputError = 4 };

/// Raised by a command to end with a given exit code and one-line message.
struct ExitError : Error {
  ExitError(int code, const std::string& message) : Error(message), code(code) {}
  int code;
};

/// Options every command that reads a mesh accepts.
struct MeshInputOptions {
  std::string path;
  bool triangulate = false;
  bool largest_component = false;
  bool weld = false;
  bool quiet = false;
  void add_to(CLI::App& app, bool mesh_positional = true);
};

/// Reads and validates the mesh; any failure becomes InvalidInput naming the file (exit 2).
TriMesh load_mesh(const MeshInputOptions& options, bool allow_components = false);

/// Draws `stage [#####     ] 42%` on stderr, only for work that runs over a second, and never
/// when quiet. Results go to files or stdout, so they never mix with the bar.
class ProgressBar {
 public:
  explicit ProgressBar(bool quiet) : quiet_(quiet), start_(std::chrono::steady_clock::now()) {}
  ~ProgressBar() { finish(); }
  ProgressFn callback();
  void finish();

 private:
  bool quiet_;
  bool drawn_ = false;
  std::string last_stage_;
  int last_percent_ = -1;
  std::chrono::steady_clock::time_point start_;
};

using Colours = Eigen::Matrix<unsigned char, Eigen::Dynamic, 3, Eigen::RowMajor>;
/// A smooth colour per vertex from its geodesic position (distances to three far-apart samples
/// as R, G, B), so a symmetry's picture colours vertex v like its image g(v).
Colours base_colours(const GeodesicSolver& solver, const std::vector<int>& samples);

/// A number with 9 significant digits, for CSV columns.
std::string format_number(double x);

/// Prints JSON to stdout (2-space indent).
void print_json(const nlohmann::json& j);

/// Registers the foundation commands (info, geodesic, sample, distances, generate).
void add_mesh_commands(CLI::App& app);

/// --zoomout-k, --zoomout-step, --zoomout-subsample (zoomout and isosym).
void add_zoomout_options(CLI::App& cmd, isosym::ZoomOutOptions& options);
/// The detection options of `detect` and `eval-dataset` (samples, ε, acceptance, ...).
void add_symmetry_options(CLI::App& cmd, isosym::SymmetryOptions& options);
/// The detection's options into a method's, with the ones the polish shares
/// (--max-fixed-patch, --isolated-jump) and the log.
void use_detection_options(isosym::MethodOptions& mo, const isosym::SymmetryOptions& options);
/// --simplify-above, --simplified-vertices (as MethodOptions' fields of those names).
void add_simplify_options(CLI::App& cmd, int& simplify_above, int& simplified_vertices);

/// --pairs FILE and the options that go with it (guided detection, SymmetryOptions::guide).
struct GuideFileOptions {
  std::string path;
  /// With add_to(cmd, true) (`asymmetry`): the files given, one for every mesh or one for all.
  std::vector<std::string> paths;
  int index_base = 0;
  isosym::SymmetryGuide guide;  ///< exchange and tolerance from the options; pairs from the file
  /// per_mesh: --pairs may be repeated, once per input mesh (scans not in vertex correspondence).
  void add_to(CLI::App& cmd, bool per_mesh = false);
  /// Reads the file (if one was given) into guide.pairs and returns the guide.
  const isosym::SymmetryGuide& read(int num_vertices);
  /// Per-mesh form: the file for mesh `mesh` of `meshes` (the only one if one was given; "" if
  /// none). \throws InvalidInput when the count is neither 1 nor `meshes`.
  const std::string& file_for(size_t mesh, size_t meshes) const;
  /// Per-mesh form: reads file_for(mesh, meshes) and returns the guide (no pairs without one).
  isosym::SymmetryGuide read_for(size_t mesh, size_t meshes, int num_vertices);
  /// report.json's parameters.guide (null without a file).
  nlohmann::json json() const;
};
/// Each symmetry's guide errors for report.json (as fractions of the diameter, and raw).
void add_guide_errors(nlohmann::json& symmetry, const isosym::Symmetry& s, double diameter);
/// Each guide constraint (source, target) under `map`: its image, the error (over the diameter
/// and raw; `errors` as guide_errors gives them for this map) and the positions, for
/// report.json's and `asymmetry`'s guide_points.
nlohmann::json guide_points_json(const isosym::TriMesh& mesh, const std::vector<std::array<int, 2>>& constraints,
                                 const std::vector<int>& map, const std::vector<double>& errors, double diameter);
/// --no-even-copy, --larger-copy-vertices (MethodOptions::even_copy_retry, larger_copy_vertices).
void add_copy_retry_options(CLI::App& cmd, bool& even_copy_retry, int& larger_copy_vertices);
/// --subdivide-below (MethodOptions::subdivide_below).
void add_subdivide_option(CLI::App& cmd, int& subdivide_below);
/// Registers `detect` (full symmetry detection with report files).
void add_detect_commands(CLI::App& app);
/// Registers `eval-dataset` (detect + evaluate over ../shared/data).
void add_eval_dataset_command(CLI::App& app);
/// Registers `eval` (a map against ground-truth pairs or landmark orbits).
void add_eval_commands(CLI::App& app);
/// Registers `partial` (fuzzy partial symmetry, Pareto sweep) and `cut` (remove a ball).
void add_partial_commands(CLI::App& app);

/// Registers `report` (DIR/index.html: the offline interactive page of a result folder).
void add_report_command(CLI::App& app);
/// Registers `space` (the embedded space of candidate maps, paper Sec. 3, 7.3).
void add_space_command(CLI::App& app);
/// Registers `demo` (pentapus and posed humanoid: detect, space, report).
void add_demo_command(CLI::App& app);
/// `isosym asymmetry`: one row of asymmetry figures per mesh (cmd_asymmetry.cpp).
void add_asymmetry_command(CLI::App& app);
/// Writes the report of `dir` (and its PNG pictures with `png`); returns a JSON summary.
nlohmann::json make_report(const std::string& dir, bool png, const std::string& viewer_dir = "");

}  // namespace isosym::cli
