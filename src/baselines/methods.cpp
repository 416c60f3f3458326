// SPDX-License-Identifier: MPL-2.0
// One interface over isosym's detector and the baselines.
#include "../detail/detection_record.hpp"
#include "../detail/drop_distorted_maps.hpp"
#include "../detail/stage_log.hpp"
#include "isosym/baselines.hpp"
#include "isosym/symmetry.hpp"

#include <algorithm>
#include <cstdio>
#include <functional>
#include <future>
#include <memory>

namespace isosym {

namespace {

using detail::Clock;
using detail::seconds_since;

// The eigenbasis of the spectral refinement, computed on a second thread while the detection
// runs (on a 5k-vertex mesh it takes about as long as the detection itself).
struct TimedBasis {
  LaplaceEigenbasis basis;
  double seconds = 0;
};
std::shared_future<TimedBasis> eigenbasis_beside(const TriMesh& mesh, const ZoomOutOptions& options) {
  return std::async(std::launch::async,
                    [&mesh, eo = spectral_refinement_eigen_options(mesh, options)] {
                      const auto t = Clock::now();
                      TimedBasis b{laplace_eigenbasis(mesh, eo), 0};
                      b.seconds = seconds_since(t);
                      return b;
                    })
      .share();
}

// The default pipeline: detect_symmetries, then refine_symmetries_spectrally on `basis`.
SymmetryResult isosym_pipeline(const TriMesh& mesh, const MethodOptions& options, const ProgressFn& progress,
                               const std::shared_future<TimedBasis>& basis) {
  const auto t_all = Clock::now();
  // One cache for both stages: the polish reads about 3 in 4 of its maps from the detection's.
  const GeodesicSolver solver(mesh);
  DistanceMapCache cache(solver);
  const SymmetryResult detected = detect_symmetries(mesh, cache, options.isosym, progress);
  const auto t_wait = Clock::now();
  report_progress(progress, "eigenbasis", 0);
  const TimedBasis& b = basis.get();
  const double waited = seconds_since(t_wait);
  SymmetryResult r = refine_symmetries_spectrally(mesh, detected, b.basis, cache, options.zoomout, progress);
  r.timings_s["spectral_eigenbasis"] = b.seconds;  // on the second thread, beside the detection
  r.timings_s["spectral_eigenbasis_wait"] = waited;
  r.timings_s["spectral_refinement"] += waited;
  r.timings_s["total"] = seconds_since(t_all);
  return r;
}

// With a guide, the maps found are measured against it on the mesh itself, and those that
// miss it (a polish or transfer can move a map; the baselines never saw the guide) dropped.
void keep_maps_respecting_guide(const TriMesh& mesh, const MethodOptions& options, SymmetryResult& r) {
  const SymmetryGuide& guide = options.isosym.guide;
  const GeodesicSolver solver(mesh);
  measure_guide_errors(solver, guide, r);
  const double limit = guide.tolerance * r.diameter;
  const auto misses = [limit](const Symmetry& s) { return s.guide_error_max > limit; };
  if (std::none_of(r.symmetries.begin() + 1, r.symmetries.end(), misses)) return;
  const SymmetryResult detected = r;  // its record (ε, counts, warnings, timings) outlives the re-measure
  const FarthestPointSamples fps =
      farthest_point_samples(solver, std::min(options.zoomout.measure.samples, mesh.num_vertices()));
  const double diameter = r.diameter;
  const std::vector<Symmetry> dropped = detail::drop_maps_where(solver, fps, r, misses, options.zoomout.measure);
  detail::keep_detection_record(detected, r);
  for (const Symmetry& s : dropped) {
    char line[240];
    std::snprintf(line, sizeof line,
                  "a %s (mean distortion %.4f of the diameter) sends a guide point %.4f of the diameter from its "
                  "partner (tolerance %.4f) and was dropped",
                  s.kind.c_str(), s.distortion_mean / diameter, s.guide_error_max / diameter, guide.tolerance);
    r.warnings.push_back(line);
    detail::logf(options.isosym.log, "guide: %s", line);
  }
  measure_guide_errors(solver, guide, r);
}

// The mesh's own solver and samples, which measure the maps carried back from a copy.
struct FullResolution {
  std::unique_ptr<GeodesicSolver> solver;
  FarthestPointSamples fps;
};

SymmetryResult detect_with(const std::string& method, const TriMesh& mesh, const MethodOptions& options,
                           const ProgressFn& progress);

// Detects on `coarse`, a simplified or subdivided copy of `mesh`, and carries the maps back,
// measured on the mesh itself (`measured_on`, given what was found on the copy, waits for the
// mesh's solver and samples). A simplified
// copy's map that carries back too distorted is dropped, with a warning that ends in `hint`
// (`hint` null: a subdivided copy, whose geodesics are the finer ones, and nothing is dropped).
// `dropped`: maps lost on the way.
SymmetryResult detect_on_copy(const std::string& method, const TriMesh& mesh, const TriMesh& coarse,
                              const MethodOptions& options, const ProgressFn& progress,
                              const std::function<const FullResolution&(const SymmetryResult&)>& measured_on,
                              const char* hint,
                              int& dropped) {
  MethodOptions at_coarse = options;
  at_coarse.simplify_above = 0;
  at_coarse.subdivide_below = 0;
  // The copy's eigenbasis serves the default pipeline's refinement and, for every method,
  // the sub-vertex images the maps are carried back with (precise_map_images).
  const std::shared_future<TimedBasis> basis = eigenbasis_beside(coarse, options.zoomout);
  MethodOptions on_copy = at_coarse;
  on_copy.isosym.guide = guide_on(options.isosym.guide, mesh, coarse);
  const SymmetryResult found = method == "isosym" ? isosym_pipeline(coarse, on_copy, progress, basis)
                                                  : detect_with(method, coarse, on_copy, progress);
  const auto t = Clock::now();
  report_progress(progress, "transfer", 0);
  const LaplaceEigenbasis& b = basis.get().basis;
  const SelfMapTransfer transfer(coarse, mesh);
  std::vector<std::vector<int>> maps;
  for (size_t k = 1; k < found.symmetries.size(); ++k)
    maps.push_back(transfer(precise_map_images(coarse, b, found.symmetries[k].map)));
  const FullResolution& full = measured_on(found);
  const GeodesicSolver& solver = *full.solver;
  const FarthestPointSamples& fps = full.fps;
  SymmetryResult r = measure_symmetries(solver, fps, maps, options.zoomout.measure);
  // The copy's geodesics can be wrong where edge collapse leaves slivers (SHREC'07 tables'
  // flat tops): a map fine on the copy may carry back as junk. The polish's distortion rule,
  // measured on the mesh itself: SHREC 142/143 Loop-subdivided, 0.020-0.028 of the diameter
  // carried back (0.046-0.056 before the transfer weighed normals); true maps elsewhere
  // 0.0017-0.019.
  std::vector<std::string> warnings;
  if (hint && found.diameter > 0 && r.symmetries.size() > 1) {
    const double limit = options.zoomout.polish_drop_floor * found.accept_distortion / found.diameter * r.diameter;
    const double diameter = r.diameter;
    for (const Symmetry& s : detail::drop_maps_above(solver, fps, r, limit, options.zoomout.measure)) {
      char line[320];
      std::snprintf(line, sizeof line,
                    "a %s found on the %d-vertex copy carried back at mean distortion %.4f of the diameter "
                    "(%d torn edges, limit %.4f) and was dropped; %s",
                    s.kind.c_str(), coarse.num_vertices(), s.distortion_mean / diameter, s.seam_edges,
                    limit / diameter, hint);
      warnings.push_back(line);
      detail::logf(options.isosym.log, "transfer: %s", line);
    }
  }
  detail::keep_detection_record(found, r);
  r.warnings.insert(r.warnings.end(), warnings.begin(), warnings.end());
  r.timings_s["transfer_and_measure"] = seconds_since(t);
  r.detected_on_vertices = coarse.num_vertices();
  dropped = static_cast<int>(warnings.size());
  return r;
}

SymmetryResult detect_with(const std::string& method, const TriMesh& mesh, const MethodOptions& options,
                           const ProgressFn& progress) {
  const auto t_all = Clock::now();
  if (const std::optional<TriMesh> subdivided = subdivided_copy(mesh, options.subdivide_below)) {
    // A coarse mesh (a low-poly model, an icosahedron's 12 vertices) has too few vertices for
    // the samples and for first-order geodesics: detected on a copy whose faces are split in
    // four until it has subdivide_below vertices (the same surface, its vertices first), the
    // maps carried back and measured on the mesh.
    report_progress(progress, "subdivide", 0);
    const TriMesh& copy = *subdivided;
    FullResolution full{std::make_unique<GeodesicSolver>(mesh), {}};
    const bool every_vertex_sampled = options.zoomout.measure.samples >= mesh.num_vertices();
    full.fps = farthest_point_samples(*full.solver, std::min(options.zoomout.measure.samples, mesh.num_vertices()));
    const double t_subdivide = seconds_since(t_all);
    detail::logf(options.isosym.log, "subdivided: %d vertices, detecting on a copy of %d", mesh.num_vertices(),
                 copy.num_vertices());
    int dropped = 0;
    // The copy is the same surface with finer geodesics: its maps are kept, measured on the
    // mesh with the mesh's own (michael0 simplified to 201 vertices: its reflection 0.0037 of
    // the diameter on the copy, 0.0129 measured on the mesh, over the simplified copies' drop
    // limit of 0.012).
    // With every vertex a sample, R, and with it δ (maps within δ are one), is the spacing of
    // the detection's samples on the copy, not half an edge: an 8-vertex cube's 48 maps, found
    // on its copy, kept 4 with δ from half its longest edge.
    const auto measured_on = [&](const SymmetryResult& found) -> const FullResolution& {
      if (every_vertex_sampled && found.covering_radius > 0) full.fps.covering_radius = found.covering_radius;
      return full;
    };
    SymmetryResult r = detect_on_copy(method, mesh, copy, options, progress, measured_on, nullptr, dropped);
    r.timings_s["subdivide"] = t_subdivide;
    r.timings_s["total"] = seconds_since(t_all);
    return r;
  }
  if (options.simplify_above > 0 && mesh.num_vertices() > options.simplify_above) {
    report_progress(progress, "simplify", 0);
    MethodOptions at_coarse = options;
    at_coarse.simplify_above = 0;
    at_coarse.subdivide_below = 0;
    std::string why;
    // The mesh's own solver and samples, which measure the carried-back maps, are made beside
    // the edge collapse (one thread each; michael0 Loop-subdivided to 320k vertices: 13 s of
    // collapse, 6 s of sampling).
    std::future<FullResolution> full = std::async(std::launch::async, [&mesh, &options] {
      FullResolution f{std::make_unique<GeodesicSolver>(mesh), {}};
      f.fps = farthest_point_samples(*f.solver, std::min(options.zoomout.measure.samples, mesh.num_vertices()));
      return f;
    });
    const std::optional<TriMesh> copy = simplified_copy(mesh, options.simplify_above, options.simplified_vertices, &why);
    if (!copy) {
      // A mesh CGAL's Surface_mesh does not take (a non-manifold vertex) is still a mesh we
      // can detect on, only more slowly.
      // (The samples' thread is joined when `full` goes out of scope; a rare case, not worth
      // a cancellation path.)
      detail::logf(options.isosym.log, "simplification skipped (%s): detecting at full resolution", why.c_str());
      return detect_with(method, mesh, at_coarse, progress);
    }
    double t_simplify = seconds_since(t_all);
    // The mesh's solver and samples, once ready, for both copies.
    std::optional<FullResolution> measured;
    const auto measured_on = [&](const SymmetryResult&) -> const FullResolution& {
      if (!measured) measured = full.get();
      return *measured;
    };
    const char* hint = "--simplify-above 0 detects at full resolution";
    // Detects on one copy and carries the maps back; `dropped`: maps lost on the way.
    const auto detect_on_simplified = [&](const TriMesh& coarse, int& dropped) {
      SymmetryResult r = detect_on_copy(method, mesh, coarse, options, progress, measured_on, hint, dropped);
      r.timings_s["simplify"] = t_simplify;
      r.timings_s["total"] = seconds_since(t_all);
      return r;
    };
    int dropped = 0;
    SymmetryResult r = detect_on_simplified(*copy, dropped);
    const bool found_nothing = dropped == 0 && r.symmetries.size() <= 1;
    if ((dropped > 0 || found_nothing) && options.even_copy_retry) {
      // Edge collapse by least change of shape leaves a flat part (a table top, a cone's sides)
      // few, large faces. Maps found there can carry back too distorted (SHREC'07 table 142
      // Loop-subdivided: 0.020-0.028 of the diameter, limit 0.015), or the copy's geodesics are
      // too far off for any map to pass (cone3 twice Loop-subdivided, 24578 vertices: every
      // candidate at 0.032 of the diameter or more, C1). A copy with even edges is tried once
      // more, and kept if more symmetries survive.
      detail::logf(options.isosym.log, "transfer: %s; simplifying again, shortest edges first",
                   found_nothing ? "nothing but the identity found on the copy"
                                 : (std::to_string(dropped) + " maps dropped").c_str());
      const auto t_even = Clock::now();
      const std::optional<TriMesh> even =
          simplified_copy(mesh, options.simplify_above, options.simplified_vertices, &why, CollapseCost::kEdgeLength);
      if (even) {
        t_simplify = seconds_since(t_even);
        int dropped_even = 0;
        SymmetryResult second = detect_on_simplified(*even, dropped_even);
        const bool better = second.symmetries.size() > r.symmetries.size();
        detail::logf(options.isosym.log, "transfer: the even copy keeps %zu symmetries (%d dropped), the first %zu: %s",
                     second.symmetries.size(), dropped_even, r.symmetries.size(),
                     better ? "the even copy's kept" : "the first kept");
        if (better) {
          second.warnings.push_back(found_nothing ? "detected on an even copy (shortest edges collapsed first): the "
                                                    "first copy showed nothing but the identity"
                                                  : "detected on an even copy (shortest edges collapsed first): the "
                                                    "first copy's maps carried back too distorted");
          r = std::move(second);
        }
      }
      r.timings_s["total"] = seconds_since(t_all);
    }
    if (r.symmetries.size() <= 1 && options.larger_copy_vertices > options.simplified_vertices &&
        mesh.num_vertices() > options.larger_copy_vertices) {
      // A reflection can sit just above the acceptance cap on both copies and just under it on
      // a finer one: TOSCA gorilla_02 Loop-subdivided (20k vertices), its best candidates at
      // 0.01602-0.01604 of the diameter on the 5k copies (cap 0.016; 0.0155 on the 5k original),
      // C2 at d_C 0.0265 on an 8000-vertex copy. Only a shape that showed nothing pays for it.
      detail::logf(options.isosym.log,
                   "transfer: nothing but the identity kept from the %d-vertex copies; simplifying to %d vertices",
                   options.simplified_vertices, options.larger_copy_vertices);
      const auto t_larger = Clock::now();
      const std::optional<TriMesh> larger = simplified_copy(mesh, options.larger_copy_vertices,
                                                            options.larger_copy_vertices, &why);
      if (larger) {
        t_simplify = seconds_since(t_larger);
        int dropped_larger = 0;
        SymmetryResult third = detect_on_simplified(*larger, dropped_larger);
        detail::logf(options.isosym.log, "transfer: the %d-vertex copy keeps %zu symmetries (%d dropped)",
                     larger->num_vertices(), third.symmetries.size(), dropped_larger);
        if (third.symmetries.size() > r.symmetries.size()) {
          third.warnings.push_back("detected on a larger copy (" + std::to_string(larger->num_vertices()) +
                                   " vertices): the " + std::to_string(options.simplified_vertices) +
                                   "-vertex copies showed nothing but the identity");
          r = std::move(third);
        }
      } else {
        detail::logf(options.isosym.log, "transfer: no %d-vertex copy (%s)", options.larger_copy_vertices,
                     why.c_str());
      }
      r.timings_s["total"] = seconds_since(t_all);
    }
    return r;
  }
  if (method == "isosym-gmds") return detect_symmetries(mesh, options.isosym, progress);
  if (method == "isosym") return isosym_pipeline(mesh, options, progress, eigenbasis_beside(mesh, options.zoomout));
  if (method == "ovsjanikov") return ovsjanikov_symmetries(mesh, options.ovsjanikov, progress);
  if (method == "zoomout") return zoomout_symmetries(mesh, options.zoomout, progress);
  if (method == "canonical" || method == "canonical3") {
    CanonicalFormOptions o = options.canonical;
    if (method == "canonical3") o.dim = 3;
    return canonical_form_symmetries(mesh, o, progress);
  }
  std::string names;
  for (const auto& m : method_names()) names += (names.empty() ? "" : ", ") + m;
  throw InvalidInput("unknown method '" + method + "' (supported: " + names + ")");
}

}  // namespace

std::vector<std::string> method_names() {
  return {"isosym", "isosym-gmds", "ovsjanikov", "canonical", "canonical3", "zoomout"};
}

SymmetryResult detect_symmetries_with(const std::string& method, const TriMesh& mesh,
                                      const MethodOptions& options, const ProgressFn& progress) {
  check_symmetry_guide(options.isosym.guide, mesh.num_vertices());
  SymmetryResult r = detect_with(method, mesh, options, progress);
  if (!options.isosym.guide.empty()) {
    const auto t = Clock::now();
    keep_maps_respecting_guide(mesh, options, r);
    if (r.symmetries.size() <= 1) {
      char line[160];
      const size_t n = options.isosym.guide.pairs.size();
      std::snprintf(line, sizeof line, "no symmetry respects the guide (%zu pair%s, tolerance %.4f of the diameter)", n,
                    n == 1 ? "" : "s", options.isosym.guide.tolerance);
      r.warnings.push_back(line);
    }
    r.timings_s["guide"] = seconds_since(t);
    r.timings_s["total"] += r.timings_s["guide"];
  }
  return r;
}

}  // namespace isosym
