// SPDX-License-Identifier: MPL-2.0
#include "cli_common.hpp"

#include "isosym/eval.hpp"

#include <cmath>

#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <sstream>

namespace isosym::cli {

void MeshInputOptions::add_to(CLI::App& app, bool mesh_positional) {
  if (mesh_positional) app.add_option("mesh", path, "Input mesh (OFF, PLY, OBJ, STL; .txt/.svg outline)")->required();
  app.add_flag("--triangulate", triangulate, "Fan-triangulate polygons with more than 3 corners");
  app.add_flag("--largest-component", largest_component,
               "Keep only the largest connected component");
  app.add_flag("--weld", weld,
               "Merge vertices at the same position (a mesh exported as separate triangles); STL always is");
  app.add_flag("-q,--quiet", quiet, "No progress output on stderr");
}

std::string format_number(double x) {
  std::ostringstream s;
  s.precision(9);
  s << x;
  return s.str();
}

TriMesh load_mesh(const MeshInputOptions& options, bool allow_components) {
  ReadMeshOptions read;
  read.triangulate = options.triangulate;
  read.weld = options.weld;
  read.validation.largest_component = options.largest_component;
  read.validation.allow_components = allow_components;
  try {
    return read_mesh(options.path, read);
  } catch (const InvalidInput&) {
    throw;
  } catch (const Error& e) {
    // A mesh that cannot be read is bad input (exit 2), not an output failure.
    const std::string what = e.what();
    throw InvalidInput(what.rfind(options.path, 0) == 0 ? what : options.path + ": " + what);
  }
}

ProgressFn ProgressBar::callback() {
  return [this](std::string_view stage, double fraction) {
    if (quiet_) return true;
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    if (elapsed < 1.0 && !drawn_) return true;
    const int percent = static_cast<int>(100 * std::clamp(fraction, 0.0, 1.0));
    if (stage == last_stage_ && percent == last_percent_) return true;
    if (drawn_ && stage != last_stage_) std::fputc('\n', stderr);
    last_stage_ = std::string(stage);
    last_percent_ = percent;
    const int width = 30, filled = percent * width / 100;
    std::fprintf(stderr, "\r%-28s [%s%s] %3d%%", last_stage_.c_str(),
                 std::string(filled, '#').c_str(), std::string(width - filled, ' ').c_str(),
                 percent);
    std::fflush(stderr);
    drawn_ = true;
    return true;
  };
}

void ProgressBar::finish() {
  if (drawn_) std::fputc('\n', stderr);
  drawn_ = false;
}

void print_json(const nlohmann::json& j) { std::cout << j.dump(2) << std::endl; }

// A smooth colour per vertex from its geodesic position (distances to three far-apart samples
// as R, G, B), so a symmetry's picture colours vertex v like its image g(v).
Colours base_colours(
    const GeodesicSolver& solver, const std::vector<int>& samples) {
  const int n = solver.mesh().num_vertices();
  Colours C(n, 3);
  for (int k = 0; k < 3; ++k) {
    const Eigen::VectorXd d = solver.distances_from({samples[std::min<size_t>(k, samples.size() - 1)]});
    const double dmax = d.maxCoeff() > 0 ? d.maxCoeff() : 1.0;
    for (int v = 0; v < n; ++v) {
      // A periodic ramp makes neighbouring regions distinguishable, not only extremes.
      const double t = 0.5 + 0.5 * std::cos(2 * M_PI * 1.5 * d[v] / dmax + 2.1 * k);
      C(v, k) = static_cast<unsigned char>(std::lround(40 + 200 * t));
    }
  }
  return C;
}

void add_zoomout_options(CLI::App& cmd, ZoomOutOptions& options) {
  cmd.add_option("--zoomout-k", options.k_final, "zoomout, isosym: final number of eigenfunctions")
      ->capture_default_str();
  cmd.add_option("--zoomout-step", options.step, "zoomout, isosym: eigenfunctions added per iteration")
      ->capture_default_str();
  cmd.add_option("--zoomout-subsample", options.subsample,
                 "zoomout, isosym: intermediate point maps on this many vertices (0 = all)")
      ->capture_default_str();
  cmd.add_option("--zoomout-local-rings", options.local_search_rings,
                 "isosym: once k reaches --zoomout-local-from-k, each point map is sought within this many "
                 "rings of the previous one (0 = always among all vertices)")
      ->capture_default_str();
  cmd.add_option("--zoomout-local-from-k", options.local_search_from_k,
                 "isosym: eigenfunctions from which the point maps are sought locally")
      ->capture_default_str();
  cmd.add_flag_callback(
      "--no-orientation-repair", [&options] { options.repair_orientation = false; },
      "isosym: keep the regions where a refined map turns the wrong way (a reflection folded onto "
      "the identity near its fixed curve) instead of re-placing them");
  cmd.add_flag_callback(
      "--no-departure-guard", [&options] { options.guard_departures = false; },
      "isosym: keep the polished image of a vertex even where the detected map's sample images do "
      "not fit it (by default such vertices keep their detected image)");
  cmd.add_option("--departure-tolerance", options.guard_tolerance_factor,
                 "isosym: a polished image departs when it fits the detected sample images worse than the "
                 "detected image by more than this many covering radii")
      ->capture_default_str();
  cmd.add_flag_callback(
      "--no-seam-drop", [&options] { options.drop_seamed_maps = false; },
      "isosym: keep a polished map that tears edges apart (a fold; by default it is dropped)");
  cmd.add_flag_callback(
      "--no-retry-other-way", [&options] { options.retry_turned_the_other_way = false; },
      "isosym: drop a map whose polish tears without polishing it once more turned the other way "
      "(by default the orientation repair first turns it reversing if it was detected keeping the "
      "orientation, and the other way round)");
  cmd.add_option("--retry-start-distortion", options.retry_start_distortion_factor,
                 "isosym: polish the map turned the other way only when its mean sample distortion is at most "
                 "this multiple of the first polish's (inf: always)")
      ->check(CLI::Validator(
          [](std::string& value) -> std::string {
            char* end = nullptr;
            const double v = std::strtod(value.c_str(), &end);
            return end != value.c_str() && *end == '\0' && v > 0 ? "" : "must be a number > 0 or inf, not " + value;
          },
          "POSITIVE or inf"))
      ->capture_default_str();
  cmd.add_flag_callback(
      "--no-mend", [&options] { options.keep_seamless_detected = false; },
      "isosym: drop a map whose polish tears even when its detected map tears nothing (by default the "
      "polished map takes the detected images back round its tears, or the detected map is kept)");
  cmd.add_flag_callback(
      "--no-polish-completion", [&options] { options.polish_complete_group = false; },
      "isosym: when the polished maps lack a product of two of them, do not add their composition (by default it "
      "is added, tearing at most the seam limit, and kept when the maps then form a group)");
  cmd.add_option("--seam-max-edges", options.seam_max_edges,
                 "isosym: a polished map is dropped when more edges than this (at 5000 vertices; "
                 "x #V/5000 otherwise) have images over 8 x max(mean edge length, own length) apart")
      ->capture_default_str();
}

void add_simplify_options(CLI::App& cmd, int& simplify_above, int& simplified_vertices) {
  cmd.add_option("--simplify-above", simplify_above,
                 "Work on a simplified copy (edge collapse) of a mesh with more vertices than this, "
                 "results reported on the mesh itself (0 = never)")
      ->capture_default_str();
  cmd.add_option("--simplified-vertices", simplified_vertices, "Vertices of that simplified copy")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
}

void add_subdivide_option(CLI::App& cmd, int& subdivide_below) {
  cmd.add_option("--subdivide-below", subdivide_below,
                 "Detect a mesh with fewer vertices than this on a copy whose faces are split in four until it "
                 "has this many, results reported on the mesh itself (0 = never)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
}

void add_copy_retry_options(CLI::App& cmd, bool& even_copy_retry, int& larger_copy_vertices) {
  cmd.add_flag_callback(
      "--no-even-copy", [&even_copy_retry] { even_copy_retry = false; },
      "Keep the first simplified copy's result even when maps carried back from it are dropped (by "
      "default the mesh is simplified again, shortest edges first, and that result kept if more "
      "symmetries survive)");
  cmd.add_option("--larger-copy-vertices", larger_copy_vertices,
                 "When the simplified copies show nothing but the identity, detect once more on a copy of this many "
                 "vertices (0 = never)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
}

void use_detection_options(MethodOptions& mo, const SymmetryOptions& options) {
  mo.isosym = options;
  mo.zoomout.max_fixed_patch = options.max_fixed_patch;  // the detection's and the polish's
  mo.zoomout.isolated_image_jump = options.isolated_image_jump;
  mo.ovsjanikov.log = mo.canonical.log = mo.zoomout.log = options.log;
}

void GuideFileOptions::add_to(CLI::App& cmd, bool per_mesh) {
  const std::string what =
      "Guided detection: landmark pairs 'a b' (vertex ids, one pair per line; 'a a' for a point on the "
      "mid-line); only symmetries that exchange every pair are sought and kept";
  if (per_mesh)
    cmd.add_option("--pairs", paths,
                   what + ". One file for all meshes (the same vertex ids on each: registered scans), or repeated, "
                          "one per mesh in the order of the meshes")
        ->check(CLI::ExistingFile)
        ->allow_extra_args(false);
  else
    cmd.add_option("--pairs", path, what)->check(CLI::ExistingFile);
  cmd.add_option("--pairs-base", index_base, "Index base of --pairs (1 for 1-based ids)")->capture_default_str();
  cmd.add_flag("--pairs-forward", [this](int64_t) { guide.exchange = false; },
               "--pairs names images, T(a) = b, not exchanged pairs (a rotation of order above 2)");
  cmd.add_option("--pairs-tolerance", guide.tolerance,
                 "A symmetry respects --pairs when each image lies within this geodesic distance of its partner "
                 "(fraction of the diameter)")
      ->capture_default_str();
}

const SymmetryGuide& GuideFileOptions::read(int num_vertices) {
  if (!(guide.tolerance > 0)) throw InvalidInput("--pairs-tolerance must be > 0, got " + format_number(guide.tolerance));
  if (!path.empty()) guide.pairs = read_vertex_pairs(path, num_vertices, index_base);
  return guide;
}

const std::string& GuideFileOptions::file_for(size_t mesh, size_t meshes) const {
  static const std::string none;
  if (paths.empty()) return none;
  if (paths.size() != 1 && paths.size() != meshes)
    throw InvalidInput("--pairs given " + std::to_string(paths.size()) + " times for " + std::to_string(meshes) +
                       " meshes: give one file for all of them, or one per mesh");
  return paths.size() == 1 ? paths.front() : paths[mesh];
}

SymmetryGuide GuideFileOptions::read_for(size_t mesh, size_t meshes, int num_vertices) {
  if (!(guide.tolerance > 0)) throw InvalidInput("--pairs-tolerance must be > 0, got " + format_number(guide.tolerance));
  SymmetryGuide g = guide;
  const std::string& file = file_for(mesh, meshes);
  g.pairs.clear();
  if (!file.empty()) g.pairs = read_vertex_pairs(file, num_vertices, index_base);
  return g;
}

nlohmann::json GuideFileOptions::json() const {
  if (!paths.empty()) {
    nlohmann::json j = {{"files", paths},
                        {"one_per_mesh", paths.size() > 1},
                        {"exchange", guide.exchange},
                        {"tolerance_over_diameter", guide.tolerance}};
    if (paths.size() == 1) j["file"] = paths.front();
    return j;
  }
  if (path.empty()) return nullptr;
  return {{"file", path},
          {"pairs", guide.pairs.size()},
          {"exchange", guide.exchange},
          {"tolerance_over_diameter", guide.tolerance}};
}

void add_guide_errors(nlohmann::json& symmetry, const Symmetry& s, double diameter) {
  if (s.guide_error_max < 0) return;
  symmetry["guide_error_max"] = s.guide_error_max / diameter;
  symmetry["guide_error_mean"] = s.guide_error_mean / diameter;
  symmetry["guide_error_max_raw"] = s.guide_error_max;
  symmetry["guide_error_mean_raw"] = s.guide_error_mean;
}

nlohmann::json guide_points_json(const TriMesh& mesh, const std::vector<std::array<int, 2>>& constraints,
                                 const std::vector<int>& map, const std::vector<double>& errors, double diameter) {
  const auto position = [&mesh](int v) {
    return std::vector<double>{mesh.V()(v, 0), mesh.V()(v, 1), mesh.V()(v, 2)};
  };
  nlohmann::json points = nlohmann::json::array();
  for (size_t c = 0; c < constraints.size(); ++c) {
    const auto [a, b] = constraints[c];
    points.push_back({{"source", a},
                      {"target", b},
                      {"image", map[a]},
                      {"error_over_diameter", errors[c] / diameter},
                      {"error_raw", errors[c]},
                      {"target_position", position(b)},
                      {"image_position", position(map[a])}});
  }
  return points;
}

void add_symmetry_options(CLI::App& cmd, SymmetryOptions& options) {
  cmd.add_option("-m,--samples", options.samples, "Farthest-point samples M")->capture_default_str();
  cmd.add_option("--epsilon", options.epsilon_relative,
                  "Branch-and-bound distortion bound as a fraction of the diameter "
                  "(default: --epsilon-factor times the covering radius R)");
  cmd.add_option("--epsilon-factor", options.epsilon_factor, "ε in units of R")->capture_default_str();
  cmd.add_option("--epsilon-retry-factor", options.epsilon_retry_factor,
                 "When nothing but the identity is found, search once more with ε this many R (<= "
                 "--epsilon-factor: never; not with --epsilon)")
      ->capture_default_str();
  cmd.add_option("--retry-accept-relative", options.retry_accept_relative,
                 "In that second search, accept maps up to this multiple of the best map's distortion (if above "
                 "--accept-relative); it accepts none above --accept-cap")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd.add_option("--max-symmetries", options.max_symmetries, "At most K symmetries (identity included)")
      ->capture_default_str();
  cmd.add_option("--anchors", options.anchors, "Anchor samples searched by branch and bound")
      ->capture_default_str();
  cmd.add_option("--candidates", options.candidates, "Candidate images per anchor")->capture_default_str();
  cmd.add_option("--accept", options.accept_distortion,
                  "Always accept a refined map whose mean distortion is at most this fraction of "
                  "the diameter")
      ->capture_default_str();
  cmd.add_option("--accept-relative", options.accept_relative,
                  "Also accept maps up to this multiple of the best map's distortion")
      ->capture_default_str();
  cmd.add_option("--accept-cap", options.accept_cap,
                  "Accept no map above this mean distortion (fraction of the diameter), but see "
                  "--accept-fallback-cap")
      ->capture_default_str();
  cmd.add_option("--accept-fallback-cap", options.accept_fallback_cap,
                  "When no refined map is under --accept-cap, accept one alone (fewest torn edges, then least "
                  "distorted) if it is at most this and forms a group with the identity (<= the cap: never)")
      ->capture_default_str();
  cmd.add_option("--max-fixed-patch", options.max_fixed_patch,
                 "Reject a refined or polished map that keeps more than this fraction of the area in place (the "
                 "identity with limbs swapped: piecewise, no isometry; > 1: never)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd.add_option("--isolated-jump", options.isolated_image_jump,
                 "Mend a dense or polished map's vertices whose image lies more than this many mean edges from "
                 "the images of all but one of their neighbours (<= 0: never)")
      ->capture_default_str();
  cmd.add_option("--copy-agreement", options.copy_agreement,
                  "A coarse map whose sample images lie within R of a kept or refined map's at this "
                  "fraction of the samples is a copy and is skipped unprobed (<= 0: never)")
      ->capture_default_str();
  cmd.add_option("--near-copy-agreement", options.near_copy_agreement,
                 "A coarse map whose sample images lie within --near-copy-radius of a kept (not the identity) or "
                 "refined map's at "
                 "this fraction of the samples is refused unprobed, counted as a refusal (<= 0: never)")
      ->capture_default_str();
  cmd.add_option("--near-copy-radius", options.near_copy_radius_factor,
                 "The radius of --near-copy-agreement, in units of R")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd.add_option("--above-cap-copy-radius", options.above_cap_copy_radius,
                 "A probed map within this many delta (d_Pi) of a map refined to above the cap is a copy of it: "
                 "not refined further, counted as a refusal (<= 0: never), unless that map lies within "
                 "--above-cap-copy-margin of the cap or of the fallback cap")
      ->capture_default_str();
  cmd.add_option("--above-cap-near-copy-agreement", options.above_cap_near_copy_agreement,
                 "A coarse map whose sample images lie within --near-copy-radius of those of a map refined to "
                 "above the cap (one --above-cap-copy-radius applies to) at this fraction of the samples is "
                 "refused unprobed, counted as a refusal (<= 0: never)")
      ->capture_default_str();
  cmd.add_option("--above-cap-copy-margin", options.above_cap_copy_margin,
                 "Distortion margin of --above-cap-copy-radius, a fraction of the diameter")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd.add_option("--gmds-sigma", options.gmds_weight_sigma,
                  "GMDS stress weights exp(-(d_ij / sigma)^2), sigma as a fraction of the diameter "
                  "(<= 0: unweighted)")
      ->capture_default_str();
  cmd.add_option("--gmds-iterations", options.gmds_iterations,
                 "GMDS steps per refined candidate (the first 6 of them a probe)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd.add_option("--gmds-probe-iterations", options.gmds_probe_iterations,
                 "GMDS steps of the probe, after which a candidate above --probe-factor x --accept-cap is dropped")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd.add_option("--max-refined", options.max_refined,
                 "At most this many coarse candidates of the search go through GMDS (refused copies count)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd.add_option("--max-completion-refined", options.max_completion_refined,
                 "At most this many compositions refined by the group completion")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd.add_option("--max-rejections", options.max_rejections,
                 "The search stops after this many candidates in a row are rejected or refused")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd.add_option("--reseed-factor", options.reseed_factor,
                 "A kept map more distorted than this many times the median kept map is re-seeded from the "
                 "composition of two at or under the median, and kept if less distorted (0 = never)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd.add_option("--probe-factor", options.probe_factor,
                 "A candidate still above this many times --accept-cap after the probe's GMDS steps is dropped unrefined")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd.add_option("--probe-early-iterations", options.probe_early_iterations,
                 "After this many of the probe's GMDS steps, a candidate above --probe-early-factor times the "
                 "probe's limit is dropped (0: never)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd.add_option("--probe-early-factor", options.probe_early_factor,
                 "The early stop's limit, in multiples of the probe's (--probe-factor x --accept-cap)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd.add_option("--probe-early-copies", options.probe_early_copies,
                 "At that step, a candidate already a copy of a map found (as after the whole probe) is dropped too")
      ->capture_default_str();
  cmd.add_option("--probe-refine-factor", options.probe_refine_factor,
                 "While no fallback can be taken, a candidate above this many times --accept-cap after the probe "
                 "is measured unrefined (0: always refined)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd.add_option("--gmds-settle-iterations", options.gmds_settle_iterations,
                 "Further GMDS steps (over-relaxed, until the stress settles) for each kept symmetry (0: none)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd.add_option("--seed", options.seed, "Seed of every randomised step")->capture_default_str();
  cmd.add_flag("--no-refine", [&options](int64_t) { options.refine = false; }, "Skip GMDS refinement");
  cmd.add_flag("--no-completion", [&options](int64_t) { options.complete = false; },
                "Skip group completion by composition");
  cmd.add_flag("--no-consistent-group", [&options](int64_t) { options.consistent_group = false; },
                "Keep every accepted map when their table is no group (by default, of two maps of one symmetry "
                "the one the products disagree with is dropped)");
}

}  // namespace isosym::cli
