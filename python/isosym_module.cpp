// SPDX-License-Identifier: MPL-2.0
// Python bindings over the same API as the CLI: meshes cross as numpy arrays V (n×3 float64)
// and F (m×3 int32), results come back as dicts of plain values and arrays.
#include "isosym/baselines.hpp"
#include "isosym/eval.hpp"
#include "isosym/geodesic.hpp"
#include "isosym/io.hpp"
#include "isosym/partial.hpp"
#include "isosym/sampling.hpp"
#include "isosym/shapes.hpp"
#include "isosym/space.hpp"
#include "isosym/symmetry.hpp"

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <array>
#include <limits>
#include <optional>
#include <type_traits>
#include <variant>

namespace py = pybind11;
using namespace isosym;

namespace {

// detect(options={...}): any SymmetryOptions field by its C++ name (most of them as report.json's
// "parameters" name them), so that Python reaches every option the library has.
void set_symmetry_options(SymmetryOptions& o, const py::dict& options) {
  using Member = std::variant<int SymmetryOptions::*, double SymmetryOptions::*, bool SymmetryOptions::*,
                              unsigned SymmetryOptions::*>;
  static const std::vector<std::pair<std::string, Member>> fields = {
      {"samples", &SymmetryOptions::samples},
      {"anchors", &SymmetryOptions::anchors},
      {"candidates", &SymmetryOptions::candidates},
      {"epsilon", &SymmetryOptions::epsilon},
      {"epsilon_relative", &SymmetryOptions::epsilon_relative},
      {"epsilon_factor", &SymmetryOptions::epsilon_factor},
      {"epsilon_retry_factor", &SymmetryOptions::epsilon_retry_factor},
      {"retry_accept_relative", &SymmetryOptions::retry_accept_relative},
      {"delta_factor", &SymmetryOptions::delta_factor},
      {"max_symmetries", &SymmetryOptions::max_symmetries},
      {"seed", &SymmetryOptions::seed},
      {"refine", &SymmetryOptions::refine},
      {"probe_early_copies", &SymmetryOptions::probe_early_copies},
      {"gmds_iterations", &SymmetryOptions::gmds_iterations},
      {"gmds_probe_iterations", &SymmetryOptions::gmds_probe_iterations},
      {"probe_early_iterations", &SymmetryOptions::probe_early_iterations},
      {"gmds_settle_iterations", &SymmetryOptions::gmds_settle_iterations},
      {"gmds_settle_tolerance", &SymmetryOptions::gmds_settle_tolerance},
      {"gmds_settle_step_scale", &SymmetryOptions::gmds_settle_step_scale},
      {"complete", &SymmetryOptions::complete},
      {"reseed_factor", &SymmetryOptions::reseed_factor},
      {"consistent_group", &SymmetryOptions::consistent_group},
      {"histogram_bins", &SymmetryOptions::histogram_bins},
      {"dense_neighbors", &SymmetryOptions::dense_neighbors},
      {"gmds_weight_sigma", &SymmetryOptions::gmds_weight_sigma},
      {"accept_distortion", &SymmetryOptions::accept_distortion},
      {"accept_relative", &SymmetryOptions::accept_relative},
      {"accept_cap", &SymmetryOptions::accept_cap},
      {"accept_fallback_cap", &SymmetryOptions::accept_fallback_cap},
      {"max_fixed_patch", &SymmetryOptions::max_fixed_patch},
      {"isolated_image_jump", &SymmetryOptions::isolated_image_jump},
      {"probe_factor", &SymmetryOptions::probe_factor},
      {"probe_early_factor", &SymmetryOptions::probe_early_factor},
      {"probe_refine_factor", &SymmetryOptions::probe_refine_factor},
      {"max_refined", &SymmetryOptions::max_refined},
      {"max_completion_refined", &SymmetryOptions::max_completion_refined},
      {"max_rejections", &SymmetryOptions::max_rejections},
      {"max_finite_order", &SymmetryOptions::max_finite_order},
      {"copy_agreement", &SymmetryOptions::copy_agreement},
      {"near_copy_agreement", &SymmetryOptions::near_copy_agreement},
      {"near_copy_radius_factor", &SymmetryOptions::near_copy_radius_factor},
      {"above_cap_copy_radius", &SymmetryOptions::above_cap_copy_radius},
      {"above_cap_copy_margin", &SymmetryOptions::above_cap_copy_margin},
      {"above_cap_near_copy_agreement", &SymmetryOptions::above_cap_near_copy_agreement},
      {"rank_tolerance_factor", &SymmetryOptions::rank_tolerance_factor},
  };
  // Counts below which the detection has nothing to work with.
  static const std::vector<std::pair<std::string, int>> at_least = {
      {"samples", 3}, {"anchors", 1}, {"candidates", 1}, {"max_symmetries", 1}, {"histogram_bins", 1},
      {"dense_neighbors", 1}, {"max_rejections", 1}};
  for (const auto& [key, value] : options) {
    const std::string name = py::str(key);
    const auto field = std::find_if(fields.begin(), fields.end(), [&](const auto& f) { return f.first == name; });
    if (field == fields.end()) {
      std::string known;
      for (const auto& f : fields) known += (known.empty() ? "" : ", ") + f.first;
      throw InvalidInput("detect: unknown option '" + name + "' (known: " + known + ")");
    }
    const py::handle v = value;
    std::visit(
        [&](auto member) {
          using T = std::remove_reference_t<decltype(o.*member)>;
          const bool ok = std::is_same_v<T, bool>     ? py::isinstance<py::bool_>(v)
                          : std::is_same_v<T, double> ? (py::isinstance<py::float_>(v) || py::isinstance<py::int_>(v)) &&
                                                            !py::isinstance<py::bool_>(v)
                                                      : py::isinstance<py::int_>(v) && !py::isinstance<py::bool_>(v);
          if (!ok)
            throw InvalidInput("detect: option '" + name + "' must be " +
                               (std::is_same_v<T, bool> ? "a bool" : std::is_same_v<T, double> ? "a number" : "an int"));
          if constexpr (std::is_same_v<T, bool> || std::is_same_v<T, double>) {
            o.*member = v.cast<T>();
          } else {
            const long long x = v.cast<long long>();
            int least = 0;
            for (const auto& [n, l] : at_least)
              if (n == name) least = l;
            if (x < least || x > std::numeric_limits<int>::max())
              throw InvalidInput("detect: option '" + name + "' must be >= " + std::to_string(least) + ", not " +
                                 std::to_string(x));
            o.*member = static_cast<T>(x);
          }
        },
        field->second);
  }
}

TriMesh mesh_of(const MatrixV& V, const MatrixF& F) { return TriMesh(V, F); }

py::array_t<int> int_array(const std::vector<int>& v) { return py::array_t<int>(v.size(), v.data()); }

// Runs fn on `count` farthest-point samples of the mesh (and their distance maps), without the GIL.
template <typename Fn>
auto with_samples(const char* what, const TriMesh& mesh, int count, Fn fn) {
  if (count < 1) throw InvalidInput(std::string(what) + ": samples must be >= 1");
  py::gil_scoped_release release;
  const GeodesicSolver solver(mesh);
  return fn(farthest_point_samples(solver, std::min(count, mesh.num_vertices())));
}

// A RegionPair as `isosym detect` reports it; with diameter > 0, asymmetry_mean is normalised
// by it (as report.json) and asymmetry_mean_raw keeps the raw value.
py::dict region_pair_dict(const RegionPair& p, double diameter = 0) {
  py::dict d;
  d["label"] = p.label;
  d["vertices"] = p.vertices;
  d["area"] = p.area;
  d["partner"] = p.partner;
  d["overlap"] = p.overlap;
  d["partner_area"] = p.partner_area;
  d["area_ratio"] = p.area_ratio;
  d["asymmetry_mean"] = diameter > 0 ? p.asymmetry_mean / diameter : p.asymmetry_mean;
  if (diameter > 0) d["asymmetry_mean_raw"] = p.asymmetry_mean;
  d["area_asymmetry_mean"] = p.area_asymmetry_mean;
  d["mirror_distance_mean"] = diameter > 0 ? p.mirror_distance_mean / diameter : p.mirror_distance_mean;
  if (diameter > 0) d["mirror_distance_mean_raw"] = p.mirror_distance_mean;
  d["surface_distance_mean"] = diameter > 0 ? p.surface_distance_mean / diameter : p.surface_distance_mean;
  if (diameter > 0) d["surface_distance_mean_raw"] = p.surface_distance_mean;
  return d;
}

py::dict result_dict(const SymmetryResult& r) {
  py::list syms;
  for (const Symmetry& s : r.symmetries) {
    py::dict d;
    d["kind"] = s.kind;
    d["order"] = s.order;
    d["orientation_reversing"] = s.orientation_reversing;
    d["distortion_max"] = s.distortion_max / r.diameter;  // normalised, as report.json
    d["distortion_mean"] = s.distortion_mean / r.diameter;
    d["map"] = int_array(s.map);
    d["local_asymmetry"] = Eigen::VectorXd(s.local_asymmetry);
    d["global_asymmetry"] = s.global_asymmetry;
    d["seam_edges"] = s.seam_edges;
    d["fixed_patch"] = s.fixed_patch;
    if (s.guide_error_max >= 0) {
      d["guide_error_max"] = s.guide_error_max / r.diameter;
      d["guide_error_mean"] = s.guide_error_mean / r.diameter;
    }
    syms.append(d);
  }
  py::dict group;
  group["name"] = r.group.name;
  group["order"] = r.group.order;
  group["generators"] = r.group.generators;
  group["cayley"] = r.group.cayley;
  group["element_orders"] = r.group.element_orders;
  py::dict out;
  out["symmetries"] = syms;
  out["group"] = group;
  out["detected_on_vertices"] = r.detected_on_vertices;
  out["samples"] = int_array(r.samples);
  out["diameter"] = r.diameter;
  out["covering_radius"] = r.covering_radius;
  out["timings_s"] = r.timings_s;
  out["warnings"] = r.warnings;
  return out;
}

// What partial() and partial_sweep() share: the start (detection, solver, simplified copy) and
// the points solved on it.
struct PartialRun {
  int symmetry = -1;
  int detected_on_vertices = 0;
  std::vector<PartialSweepPoint> points;
};

// solve(start) gives the points from the chosen start (its solver, solve_options and result).
template <typename Solve>
PartialRun run_partial(const TriMesh& mesh, int symmetry, int starts, int simplify_above, int simplified_vertices,
                       int subdivide_below, const py::dict& detect_options, const PartialOptions& solve_options,
                       Solve solve) {
  if (subdivide_below < 0) throw InvalidInput("partial: subdivide_below must be >= 0");
  PartialStartOptions so;
  so.symmetry = symmetry;
  so.starts = starts;
  so.simplify_above = simplify_above;
  so.simplified_vertices = simplified_vertices;
  so.subdivide_below = subdivide_below;
  set_symmetry_options(so.detect, detect_options);  // over partial_start_options()
  py::gil_scoped_release release;
  const PartialStart start = start_partial_symmetry(mesh, so, {}, solve_options);
  if (!start.solver) throw InvalidInput("partial: no full-symmetry candidate besides the identity");
  PartialRun run;
  run.symmetry = start.symmetry;
  run.detected_on_vertices = start.copy ? start.copy->num_vertices() : 0;
  run.points = solve(start);
  return run;
}

py::dict partial_dict(const PartialResult& r, const PartialRun& run) {
  py::dict d;
  d["symmetry"] = run.symmetry;
  d["membership"] = r.membership;
  d["map"] = int_array(r.map);
  d["area_fraction"] = r.area_fraction;
  d["boundary_length_relative"] = r.boundary_length_relative;
  d["distortion_mean"] = r.distortion_mean;
  d["full_distortion_mean"] = r.full_distortion_mean;
  d["tolerance"] = r.tolerance;
  d["objective"] = r.objective;
  d["timings_s"] = r.timings_s;
  d["detected_on_vertices"] = run.detected_on_vertices;
  return d;
}

py::dict rigid_fit_dict(const RigidSymmetryFit& f, double diameter) {
  py::dict d;
  d["linear"] = Eigen::Matrix3d(f.linear);
  d["translation"] = Eigen::Vector3d(f.translation);
  if (f.plane) {
    d["plane_normal"] = Eigen::Vector3d(f.plane_normal);
    d["plane_offset"] = f.plane_offset;
  }
  d["mirror_distance"] = f.mirror_distance;
  d["rms"] = f.rms;
  d["max"] = f.max;
  d["max_vertex"] = f.max_vertex;
  d["surface_distance"] = f.surface_distance;
  d["surface_rms"] = f.surface_rms;
  d["surface_max"] = f.surface_max;
  d["surface_max_vertex"] = f.surface_max_vertex;
  if (diameter > 0) {  // the geodesic diameter, when the caller has it
    d["rms_over_diameter"] = f.rms / diameter;
    d["max_over_diameter"] = f.max / diameter;
    d["surface_rms_over_diameter"] = f.surface_rms / diameter;
    d["surface_max_over_diameter"] = f.surface_max / diameter;
  }
  return d;
}

}  // namespace

PYBIND11_MODULE(isosym, m) {
  m.doc() = "isosym: full and partial intrinsic symmetries of non-rigid shapes (Raviv et al.)";
  // Bad input raises ValueError, unreadable files OSError, other failures RuntimeError; the
  // message names the file and the problem, as the CLI's one-line errors do.
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InvalidInput& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const IOError& e) {
      PyErr_SetString(PyExc_OSError, e.what());
    }
  });

  m.def("read_mesh", [](const std::string& path, bool weld, bool triangulate, bool largest_component) {
    ReadMeshOptions o;
    o.weld = weld;
    o.triangulate = triangulate;
    o.validation.largest_component = largest_component;
    const TriMesh mesh = read_mesh(path, o);
    return py::make_tuple(mesh.V(), mesh.F());
  }, py::arg("path"), py::arg("weld") = false, py::arg("triangulate") = false, py::arg("largest_component") = false,
        "Reads and validates an OFF, PLY, OBJ or STL mesh (as the CLI's --weld, --triangulate, "
        "--largest-component): returns (V, F).");

  m.def("write_mesh", [](const std::string& path, const MatrixV& V, const MatrixF& F) { write_mesh(path, V, F); },
        py::arg("path"), py::arg("V"), py::arg("F"), "Writes a mesh (format from the extension).");

  m.def("shape_names", &shape_names, "Names of the built-in generated shapes.");
  m.def("make_shape", [](const std::string& name) {
    const GeneratedShape s = make_shape(name);
    py::list maps;
    for (const auto& map : s.symmetries) maps.append(int_array(map));
    return py::make_tuple(s.V, s.F, maps);
  }, py::arg("name"), "A built-in shape: (V, F, its exact symmetries as vertex maps).");

  m.def("geodesic_distances", [](const MatrixV& V, const MatrixF& F, const std::vector<int>& sources) {
    py::gil_scoped_release release;
    return geodesic_distances_from(V, F, sources);
  }, py::arg("V"), py::arg("F"), py::arg("sources"),
        "Fast-marching geodesic distance from the nearest of the source vertices, per vertex.");

  m.def("geodesic_voronoi_labels", [](const MatrixV& V, const MatrixF& F, const std::vector<int>& seeds) {
    const TriMesh mesh = mesh_of(V, F);
    py::gil_scoped_release release;
    const GeodesicSolver solver(mesh);
    return geodesic_voronoi_labels(solver, seeds);
  }, py::arg("V"), py::arg("F"), py::arg("seeds"),
        "Geodesic Voronoi cells: per vertex, the position in seeds of its nearest seed (regions for "
        "region_asymmetry from a landmark list).");

  m.def("seeds_closed_under", [](const MatrixV& V, const MatrixF& F, const std::vector<int>& seeds,
                                 const std::vector<std::vector<int>>& maps, double merge_radius) {
    const TriMesh mesh = mesh_of(V, F);
    py::gil_scoped_release release;
    const GeodesicSolver solver(mesh);
    return seeds_closed_under(solver, seeds, maps, merge_radius);
  }, py::arg("V"), py::arg("F"), py::arg("seeds"), py::arg("maps"), py::arg("merge_radius"),
        "The seeds followed by their images under the maps that lie farther than merge_radius from every "
        "seed so far (detect --pair-seeds): seeds whose Voronoi cells pair under the maps.");

  m.def("farthest_point_samples", [](const MatrixV& V, const MatrixF& F, int count) {
    const TriMesh mesh = mesh_of(V, F);
    FarthestPointSamples f;
    {
      py::gil_scoped_release release;
      const GeodesicSolver solver(mesh);
      f = farthest_point_samples(solver, count);
    }
    return py::make_tuple(int_array(f.samples), f.D, f.covering_radius);
  }, py::arg("V"), py::arg("F"), py::arg("count"),
        "Farthest-point samples: (indices, their M×M geodesic distances, covering radius).");

  m.def("method_names", &method_names, "Names accepted by detect(method=...).");
  m.def("detect", [](const MatrixV& V, const MatrixF& F, const std::string& method, int samples,
                     int candidates, double accept_cap, double accept_relative, unsigned seed,
                     int simplify_above, int simplified_vertices, double accept_fallback_cap,
                     int gmds_settle_iterations, int larger_copy_vertices, int subdivide_below,
                     const std::vector<int>& regions,
                     const std::vector<int>& region_seeds, bool pair_seeds, double area_radius, int rigid_steps,
                     bool symmetrize, const std::vector<std::array<int, 2>>& pairs, bool pairs_exchange,
                     double pairs_tolerance, bool consistent_group, const py::dict& options) {
    const TriMesh mesh = mesh_of(V, F);
    MethodOptions mo;
    mo.isosym.guide.pairs = pairs;
    mo.isosym.guide.exchange = pairs_exchange;
    mo.isosym.guide.tolerance = pairs_tolerance;
    mo.simplify_above = simplify_above;
    mo.simplified_vertices = simplified_vertices;
    if (larger_copy_vertices < 0) throw InvalidInput("detect: larger_copy_vertices must be >= 0");
    mo.larger_copy_vertices = larger_copy_vertices;
    if (subdivide_below < 0) throw InvalidInput("detect: subdivide_below must be >= 0");
    mo.subdivide_below = subdivide_below;
    mo.isosym.samples = samples;
    mo.isosym.candidates = candidates;
    mo.isosym.accept_cap = accept_cap;
    mo.isosym.accept_relative = accept_relative;
    mo.isosym.accept_fallback_cap = accept_fallback_cap;
    mo.isosym.seed = seed;
    if (gmds_settle_iterations < 0) throw InvalidInput("detect: gmds_settle_iterations must be >= 0");
    mo.isosym.gmds_settle_iterations = gmds_settle_iterations;
    mo.isosym.consistent_group = consistent_group;
    set_symmetry_options(mo.isosym, options);  // after the arguments above: it overrides them
    PairedRegionsOptions po;
    po.labels = regions;
    po.seeds = region_seeds;
    po.pair_seeds = pair_seeds;
    const bool with_regions = !regions.empty() || !region_seeds.empty() || pair_seeds;
    // Refused before the detection, as the CLI refuses bad flags before it starts.
    if (with_regions) check_paired_regions_options(po, mesh.num_vertices());
    if (!(area_radius > 0)) throw InvalidInput("detect: area_radius must be > 0");
    AreaAsymmetryOptions ao;
    ao.radius_factor = area_radius;
    if (rigid_steps < 0) throw InvalidInput("detect: rigid_steps must be >= 0");
    RigidSymmetryOptions ro;
    ro.surface_steps = rigid_steps;
    SymmetryResult r;
    PairedRegions paired;
    std::vector<Eigen::VectorXd> area;
    std::vector<RigidSymmetryFit> rigid;
    {
      py::gil_scoped_release release;
      r = detect_symmetries_with(method, mesh, mo);
      const GeodesicSolver solver(mesh);
      area = area_asymmetries(solver, r, ao);
      rigid = fit_rigid_symmetries(mesh, r, ro);
      if (with_regions) paired = paired_regions(solver, r, po, area, rigid);
    }
    py::dict out = result_dict(r);
    {
      py::list syms = out["symmetries"];
      for (size_t k = 0; k < area.size(); ++k) {
        py::dict d = syms[k];
        d["area_asymmetry"] = area[k];
        if (k > 0) d["rigid"] = rigid_fit_dict(rigid[k], r.diameter);
      }
    }
    if (symmetrize) out["symmetrized"] = Eigen::MatrixXd(symmetrized_positions(mesh, rigid));
    if (with_regions) {
      out["region_labels"] = int_array(paired.labels);
      if (!region_seeds.empty()) out["region_seeds"] = int_array(paired.seeds);
      py::list syms = out["symmetries"];
      for (size_t k = 1; k < paired.pairs.size(); ++k) {
        py::list pairs;
        for (const RegionPair& p : paired.pairs[k]) pairs.append(region_pair_dict(p, r.diameter));
        py::dict d = syms[k];
        d["regions"] = pairs;
      }
    }
    return out;
  }, py::arg("V"), py::arg("F"), py::arg("method") = "isosym", py::arg("samples") = SymmetryOptions{}.samples,
        py::arg("candidates") = SymmetryOptions{}.candidates, py::arg("accept_cap") = SymmetryOptions{}.accept_cap,
        py::arg("accept_relative") = SymmetryOptions{}.accept_relative, py::arg("seed") = 0u,
        py::arg("simplify_above") = MethodOptions{}.simplify_above,
        py::arg("simplified_vertices") = MethodOptions{}.simplified_vertices,
        py::arg("accept_fallback_cap") = SymmetryOptions{}.accept_fallback_cap,
        py::arg("gmds_settle_iterations") = SymmetryOptions{}.gmds_settle_iterations,
        py::arg("larger_copy_vertices") = MethodOptions{}.larger_copy_vertices,
        py::arg("subdivide_below") = MethodOptions{}.subdivide_below,
        py::arg("regions") = std::vector<int>{}, py::arg("region_seeds") = std::vector<int>{},
        py::arg("pair_seeds") = false, py::arg("area_radius") = AreaAsymmetryOptions{}.radius_factor,
        py::arg("rigid_steps") = RigidSymmetryOptions{}.surface_steps, py::arg("symmetrize") = false,
        py::arg("pairs") = std::vector<std::array<int, 2>>{}, py::arg("pairs_exchange") = SymmetryGuide{}.exchange,
        py::arg("pairs_tolerance") = SymmetryGuide{}.tolerance,
        py::arg("consistent_group") = SymmetryOptions{}.consistent_group, py::arg("options") = py::dict(),
        "Finds the intrinsic symmetries and their group, as `isosym detect`: a dict with "
        "'symmetries' (identity first; kind, order, distortions / diameter, dense 'map', "
        "'local_asymmetry', the signed 'area_asymmetry' at area_radius × R: > 0 where the part is the "
        "larger of its pair), 'rigid' (non-identity: the rigid motion that best realises it, 'linear' 3×3 "
        "and 'translation', 'plane_normal' and 'plane_offset' for a mirror, per-vertex 'mirror_distance' "
        "and its 'rms' and 'max', the signed 'surface_distance' of each mirrored vertex to the surface (> 0 outside) "
        "and its 'surface_rms' and 'surface_max', also / diameter; rigid_steps point-to-surface steps), 'group' (name, order, generators, cayley), 'diameter', 'timings_s', "
        "'detected_on_vertices' (a mesh above simplify_above vertices is detected on a simplified "
        "copy of simplified_vertices and the maps carried back, on one of larger_copy_vertices when the "
        "copies show nothing but the identity; 0: detected on the mesh itself), "
        "'warnings' (one line each, e.g. a map dropped because it carried back from the copy as junk). "
        "With regions= (a label per vertex, negative = unlabelled) or region_seeds= (landmark vertices: "
        "their geodesic Voronoi cells; pair_seeds=True first adds their images, as --pair-seeds), each "
        "non-identity symmetry gets 'regions' (per region: partner, overlap, areas, area_ratio, "
        "asymmetry_mean / diameter and _raw, as report.json) and the dict 'region_labels' (and "
        "'region_seeds', the seeds used). symmetrize=True adds 'symmetrized': the vertex positions of the "
        "shape's symmetric part under the group (detect --symmetrize). pairs= (landmark vertex pairs "
        "(a, b), detect --pairs) seeks only the symmetries that exchange each pair (pairs_exchange=False: "
        "send a to b) to within pairs_tolerance of the diameter; each symmetry then has 'guide_error_max' "
        "and 'guide_error_mean' / diameter. options= sets any field of the C++ SymmetryOptions by its name "
        "(most as report.json's 'parameters' name them, e.g. {'max_rejections': 6, 'near_copy_agreement': 0.9}); it "
        "overrides the arguments above, and an unknown name or a value of the wrong type raises ValueError.");

  m.def("rigid_symmetry", [](const MatrixV& V, const MatrixF& F, const std::vector<int>& map, bool orientation_reversing,
                             bool mirror_plane, int surface_steps) {
    const TriMesh mesh = mesh_of(V, F);
    RigidSymmetryOptions ro;
    ro.surface_steps = surface_steps;
    RigidSymmetryFit f;
    {
      py::gil_scoped_release release;
      f = fit_rigid_symmetry(mesh, map, orientation_reversing, mirror_plane, ro);
    }
    py::dict d = rigid_fit_dict(f, 0);
    d["partners"] = f.partners;
    return d;
  }, py::arg("V"), py::arg("F"), py::arg("map"), py::arg("orientation_reversing") = true,
        py::arg("mirror_plane") = true, py::arg("surface_steps") = RigidSymmetryOptions{}.surface_steps,
        "The rigid motion that best realises a self-map (a mirror plane, or Kabsch's rotation), as detect's "
        "'rigid' in absolute units: how far each vertex's partner lies from where the motion puts it, "
        "with the 'partners' used (#V×3), and the signed distance of each vertex's image under the motion to the "
        "surface ('surface_distance', > 0 outside; 'surface_rms', 'surface_max').");

  m.def("symmetry_space", [](const MatrixV& V, const MatrixF& F, std::optional<std::vector<std::vector<int>>> known,
                             int samples, double epsilon_factor, int max_candidates, const std::string& metric, int dim,
                             const std::vector<double>& epsilon_sweep, unsigned seed) {
    const TriMesh mesh = mesh_of(V, F);
    SymmetrySpaceOptions o;
    o.samples = samples;
    o.epsilon_factor = epsilon_factor;
    o.max_candidates = max_candidates;
    o.metric = metric;
    o.dim = dim;
    o.epsilon_sweep = epsilon_sweep;
    o.seed = seed;
    SymmetrySpace sp;
    std::vector<std::vector<int>> maps;
    {
      py::gil_scoped_release release;
      if (known) {
        maps = *known;
      } else {  // as `isosym space` without a detect report: the symmetries detect() finds
        for (const Symmetry& sym : detect_symmetries_with("isosym", mesh).symmetries) maps.push_back(sym.map);
      }
      sp = symmetry_space(mesh, maps, o);
    }
    const double diam = sp.diameter;
    py::list points;
    for (const SpacePoint& p : sp.points) {
      py::dict d;
      d["images"] = int_array(p.images);
      d["source"] = p.source;
      d["symmetry"] = p.symmetry;
      d["distortion_max"] = p.distortion_max / diam;
      d["distortion_mean"] = p.distortion_mean / diam;
      d["cluster"] = p.cluster;
      d["cluster_symmetry"] = p.cluster >= 0 ? sp.clusters[p.cluster].symmetry : -1;
      points.append(d);
    }
    py::list clusters;
    for (const SpaceCluster& c : sp.clusters) {
      py::dict d;
      d["symmetry"] = c.symmetry;
      d["size"] = c.size;
      d["best_point"] = c.best_point;
      d["distortion_min"] = c.distortion_min / diam;
      clusters.append(d);
    }
    py::list sweep;
    for (const SpaceSweepPoint& e : sp.sweep) {
      py::dict d;
      d["epsilon_over_R"] = e.epsilon / sp.covering_radius;
      d["points"] = e.points;
      d["clusters"] = e.clusters;
      d["symmetry_clusters"] = e.symmetry_clusters;
      sweep.append(d);
    }
    py::dict out;
    out["samples"] = int_array(sp.samples);
    out["sample_distances"] = sp.sample_distances;
    out["known_symmetries"] = maps.size();
    out["points"] = points;
    out["X"] = sp.X;
    out["d_max"] = sp.d_max;
    out["d_mean"] = sp.d_mean;
    out["stress"] = sp.stress;
    out["normalized_stress"] = sp.normalized_stress;
    out["clusters"] = clusters;
    out["symmetry_clusters"] = sp.symmetry_clusters;
    out["epsilon_sweep"] = sweep;
    out["diameter"] = diam;
    out["covering_radius"] = sp.covering_radius;
    out["epsilon"] = sp.epsilon / diam;
    out["cluster_epsilon"] = sp.cluster_epsilon / diam;
    out["delta"] = sp.delta / diam;
    out["timings_s"] = sp.timings_s;
    return out;
  }, py::arg("V"), py::arg("F"), py::arg("known") = py::none(), py::arg("samples") = SymmetrySpaceOptions{}.samples,
        py::arg("epsilon_factor") = SymmetrySpaceOptions{}.epsilon_factor,
        py::arg("max_candidates") = SymmetrySpaceOptions{}.max_candidates,
        py::arg("metric") = SymmetrySpaceOptions{}.metric, py::arg("dim") = SymmetrySpaceOptions{}.dim,
        py::arg("epsilon_sweep") = std::vector<double>{}, py::arg("seed") = 0u,
        "The space of self-maps (paper Sec. 3), as `isosym space`: candidate maps around and between the "
        "`known` symmetries (dense maps, identity first; default: those detect() finds) as M-tuples of "
        "sample indices ('points': images, source, distortions / diameter, cluster), d_Π between them "
        "('d_max', Eq. 13, and 'd_mean', absolute), their SMACOF embedding 'X' (N × dim), the "
        "single-linkage 'clusters' of the low-distortion maps (each with the known symmetry it holds) and, "
        "with epsilon_sweep= (units of R), the cluster count per ε (Fig. 14).");

  m.def("map_distance", [](const std::vector<int>& f, const std::vector<int>& g, const Eigen::MatrixXd& D, bool mean) {
    const int M = static_cast<int>(D.rows());
    if (f.size() != g.size() || D.cols() != M) throw InvalidInput("map_distance: tuples of unequal length or D not square");
    for (size_t i = 0; i < f.size(); ++i)
      if (f[i] < 0 || f[i] >= M || g[i] < 0 || g[i] >= M) throw InvalidInput("map_distance: sample index out of range");
    return map_distance(f, g, D, mean);
  }, py::arg("f"), py::arg("g"), py::arg("D"), py::arg("mean") = false,
        "d_Π of Eq. 13 between two maps as tuples of sample indices: max over i of D[f[i], g[i]] "
        "(mean=True: the mean).");

  m.def("cut_geodesic_ball", [](const MatrixV& V, const MatrixF& F, int vertex, double radius) {
    const TriMesh mesh = mesh_of(V, F);
    CutMesh cut;
    {
      py::gil_scoped_release release;
      cut = cut_geodesic_ball(mesh, vertex, radius);
    }
    return py::make_tuple(cut.V, cut.F, int_array(cut.new_to_old));
  }, py::arg("V"), py::arg("F"), py::arg("vertex"), py::arg("radius"),
        "Removes the geodesic ball of `radius` × sqrt(area) around `vertex`, as `isosym cut`: "
        "(V, F, new_to_old), so ground truth transfers to the cut mesh.");

  m.def("partial", [](const MatrixV& V, const MatrixF& F, double partiality, double eta, int symmetry, int starts,
                      int simplify_above, int simplified_vertices, int subdivide_below,
                      const py::dict& detect_options) {
    PartialOptions po;
    po.partiality = partiality;
    po.eta = eta;
    const PartialRun run = run_partial(mesh_of(V, F), symmetry, starts, simplify_above, simplified_vertices,
                                       subdivide_below, detect_options, po,
                                       [&](const PartialStart& start) {
                                         PartialSweepPoint p;
                                         p.partiality = partiality;
                                         p.eta = eta;
                                         p.result = start.result;
                                         p.pareto = true;
                                         return std::vector<PartialSweepPoint>{p};
                                       });
    return partial_dict(run.points.front().result, run);
  }, py::arg("V"), py::arg("F"), py::arg("partiality") = PartialOptions{}.partiality,
        py::arg("eta") = PartialOptions{}.eta, py::arg("symmetry") = -1,
        py::arg("starts") = PartialStartOptions{}.starts,
        py::arg("simplify_above") = MethodOptions{}.simplify_above,
        py::arg("simplified_vertices") = MethodOptions{}.simplified_vertices,
        py::arg("subdivide_below") = PartialStartOptions{}.subdivide_below, py::arg("detect_options") = py::dict(),
        "Partial intrinsic symmetry, as `isosym partial`: the full candidate `symmetry` (default: of the "
        "`starts` least distorted, the one whose part has the least objective) starts the alternating minimisation; a dict with 'membership' (u per "
        "vertex), 'map' (-1 outside the part), 'area_fraction', 'boundary_length_relative', "
        "distortions / diameter (the part's and the full map's), 'tolerance', 'objective', "
        "'detected_on_vertices' (a mesh above simplify_above vertices is solved on a simplified copy of "
        "simplified_vertices and the results carried back, one below subdivide_below on a subdivided copy; 0: "
        "solved on the mesh itself). detect_options= sets "
        "fields of the candidates' detection as detect(options=) does, over partial's own defaults "
        "(accept_cap 0.05, max_rejections 4, no settling).");

  m.def("partial_sweep", [](const MatrixV& V, const MatrixF& F, const std::vector<double>& partialities,
                            const std::vector<double>& etas, int symmetry, int starts, int simplify_above,
                            int simplified_vertices, int subdivide_below, const py::dict& detect_options) {
    if (partialities.empty() || etas.empty()) throw InvalidInput("partial_sweep: empty partialities or etas");
    const PartialRun run = run_partial(mesh_of(V, F), symmetry, starts, simplify_above, simplified_vertices,
                                       subdivide_below, detect_options, {},
                                       [&](const PartialStart& start) {
                                         return partial_symmetry_sweep(*start.solver, partialities, etas,
                                                                       start.solve_options);
                                       });
    py::list out;
    for (const PartialSweepPoint& p : run.points) {
      py::dict d = partial_dict(p.result, run);
      d["partiality"] = p.partiality;
      d["eta"] = p.eta;
      d["pareto"] = p.pareto;
      out.append(d);
    }
    return out;
  }, py::arg("V"), py::arg("F"), py::arg("partialities") = std::vector<double>{0.005, 0.01, 0.02, 0.05, 0.3},
        py::arg("etas") = std::vector<double>{0, 0.02, 0.1, 0.5}, py::arg("symmetry") = -1,
        py::arg("starts") = PartialStartOptions{}.starts,
        py::arg("simplify_above") = MethodOptions{}.simplify_above,
        py::arg("simplified_vertices") = MethodOptions{}.simplified_vertices,
        py::arg("subdivide_below") = PartialStartOptions{}.subdivide_below, py::arg("detect_options") = py::dict(),
        "The (λ0, η) sweep, as `isosym partial --sweep` (same default grids): one detection and solver, "
        "one partial() dict per pair (partialities outer, etas inner) with 'partiality', 'eta' and "
        "'pareto' (no other point drops less area with a lower mean distortion of the part); "
        "detect_options= as in partial().");

  m.def("map_seam_edges", [](const MatrixV& V, const MatrixF& F, const std::vector<int>& map, double jump) {
    return map_seam_edges(mesh_of(V, F), map, jump);
  }, py::arg("V"), py::arg("F"), py::arg("map"), py::arg("jump_edge_lengths") = 8.0,
        "Edges (u, v) whose images lie more than jump_edge_lengths x max(mean edge length, |u - v|) "
        "apart: 0 for a continuous map, about a seam's length in edges for a fold.");

  m.def("evaluate_map", [](const MatrixV& V, const MatrixF& F, const std::vector<int>& map,
                           const std::vector<int>& src, const std::vector<int>& dst, double diameter) {
    const TriMesh mesh = mesh_of(V, F);
    GroundTruthPairs truth{src, dst};
    CorrespondenceError e;
    GroundTruthFloor floor;
    LocalPairDistortion truth_local, map_local;
    {
      py::gil_scoped_release release;
      const GeodesicSolver solver(mesh);
      e = evaluate_map(solver, map, truth, diameter);
      floor = ground_truth_floor(solver, truth, diameter);
      const LocalPairDistortionMeter local(solver, truth, diameter);
      truth_local = local.ground_truth();
      map_local = local.of_map(map);
    }
    py::dict d;
    d["d_c"] = e.d_c;
    d["mean_err_sqrt_area"] = e.mean_err_sqrt_area;
    d["thresholds"] = e.thresholds;
    d["within"] = e.within;
    d["d_c_floor"] = floor.d_c_floor;
    d["ground_truth_local_distortion"] = truth_local.mean;
    d["local_distortion"] = map_local.mean;
    return d;
  }, py::arg("V"), py::arg("F"), py::arg("map"), py::arg("src"), py::arg("dst"), py::arg("diameter"),
        "Correspondence error of a vertex map against 0-based ground-truth pairs (SPEC §9), "
        "with the least d_C any map can score on them and the small-scale distortion "
        "(local_pair_distortion) of the ground truth and of the map on the same sources.");

  m.def("polish_ground_truth", [](const MatrixV& V, const MatrixF& F, const std::vector<int>& src,
                                  const std::vector<int>& dst, double diameter) {
    const TriMesh mesh = mesh_of(V, F);
    GroundTruthPairs truth{src, dst};
    GroundTruthPolish p;
    {
      py::gil_scoped_release release;
      const GeodesicSolver solver(mesh);
      p = polish_ground_truth(solver, truth, diameter);
    }
    py::dict d;
    d["start"] = p.start;
    d["polished"] = p.polished;
    d["start_d_c"] = p.start_error.d_c;
    d["d_c"] = p.polished_error.d_c;
    d["within"] = p.polished_error.within;
    d["start_distortion"] = p.start_distortion;
    d["distortion"] = p.polished_distortion;
    d["seam_edges"] = p.polished_seam_edges;
    return d;
  }, py::arg("V"), py::arg("F"), py::arg("src"), py::arg("dst"), py::arg("diameter"),
        "The ground truth's dense map (0-based pairs) polished by isosym's spectral refinement, "
        "as isosym's own reflection would be: the d_C the pipeline's last stage makes of the "
        "right answer.");

  m.def("reflection_fixed_curve", [](const MatrixV& V, const MatrixF& F, const std::vector<int>& map, int samples) {
    const TriMesh mesh = mesh_of(V, F);
    const FixedCurve curve = with_samples("reflection_fixed_curve", mesh, samples, [&](const FarthestPointSamples& fps) {
      return reflection_fixed_curve(mesh, fps.samples, fps.maps, map);
    });
    Eigen::MatrixXi segments(static_cast<Eigen::Index>(curve.segments.size()), 2);
    for (size_t k = 0; k < curve.segments.size(); ++k)
      segments.row(static_cast<Eigen::Index>(k)) << curve.segments[k][0], curve.segments[k][1];
    py::dict out;
    out["points"] = curve.points;
    out["segments"] = segments;
    out["components"] = curve.components;
    out["length"] = curve.length;
    out["side"] = curve.side;
    out["area_positive"] = curve.area_positive;
    out["area_negative"] = curve.area_negative;
    return out;
  }, py::arg("V"), py::arg("F"), py::arg("map"), py::arg("samples") = 128,
        "The fixed curve of a reflection given as a dense map (a body's midline): 'points' (on edges), "
        "'segments' (index pairs), 'components', 'length', 'side' per vertex (odd under the map; its "
        "zero level is the curve) and the areas where side >= 0 and < 0 ('area_positive', 'area_negative'), from `samples` farthest-point samples' distance maps.");

  m.def("rotation_fixed_points", [](const MatrixV& V, const MatrixF& F, const std::vector<int>& map, int samples) {
    const TriMesh mesh = mesh_of(V, F);
    const std::vector<FixedPoint> points = with_samples("rotation_fixed_points", mesh, samples, [&](const FarthestPointSamples& fps) {
      return rotation_fixed_points(mesh, fps.samples, fps.maps, map, fps.covering_radius);
    });
    py::list out;
    for (const FixedPoint& p : points) {
      py::dict d;
      d["vertex"] = p.vertex;
      d["moved"] = p.moved;
      d["region_vertices"] = p.region_vertices;
      out.append(d);
    }
    return out;
  }, py::arg("V"), py::arg("F"), py::arg("map"), py::arg("samples") = 128,
        "The fixed points of a rotation given as a dense map (its poles), largest region first: a list of "
        "dicts with 'vertex', 'moved' (the samples' lower bound on d(v, g(v)) there) and 'region_vertices'.");

  m.def("map_fixed_patch_fraction", [](const MatrixV& V, const MatrixF& F, const std::vector<int>& map, int samples) {
    const TriMesh mesh = mesh_of(V, F);
    return with_samples("map_fixed_patch_fraction", mesh, samples, [&](const FarthestPointSamples& fps) {
      return map_fixed_patch_fraction(mesh, fps.maps, map, 0.5 * fps.covering_radius);
    });
  }, py::arg("V"), py::arg("F"), py::arg("map"), py::arg("samples") = 128,
        "The area fraction a dense map keeps in place as the identity does (corners moved less than R/2 by "
        "the samples' lower bound, turning sense kept): about 0 for a reflection or rotation, 1 for the "
        "identity, the kept part's share for the identity with limbs swapped.");

  m.def("region_asymmetry", [](const MatrixV& V, const MatrixF& F, const std::vector<int>& map,
                               const std::vector<int>& labels, const Eigen::VectorXd& local_asymmetry,
                               const Eigen::VectorXd& area_asymmetry, const Eigen::VectorXd& mirror_distance,
                               const Eigen::VectorXd& surface_distance) {
    const TriMesh mesh = mesh_of(V, F);
    py::list out;
    for (const RegionPair& p :
         region_asymmetry(mesh, map, labels, local_asymmetry, area_asymmetry, mirror_distance, surface_distance))
      out.append(region_pair_dict(p));
    return out;
  }, py::arg("V"), py::arg("F"), py::arg("map"), py::arg("labels"), py::arg("local_asymmetry") = Eigen::VectorXd(),
        py::arg("area_asymmetry") = Eigen::VectorXd(), py::arg("mirror_distance") = Eigen::VectorXd(),
        py::arg("surface_distance") = Eigen::VectorXd(),
        "Paired-region asymmetry, as `isosym detect --regions`: for each region (vertices sharing a "
        "non-negative label) the label most of its image carries ('partner', by area), the share that does "
        "('overlap'), both areas (fractions of the total), their ratio and the mean of `local_asymmetry` "
        "over the region (a detect() symmetry's 'local_asymmetry'; 0 without) and that of `area_asymmetry` "
        "('area_asymmetry_mean', signed: > 0 when the region is the larger; a symmetry's 'area_asymmetry') "
        "and that of `mirror_distance` ('mirror_distance_mean'; a symmetry's rigid 'mirror_distance') and of "
        "`surface_distance` ('surface_distance_mean', signed; a symmetry's rigid 'surface_distance').");

  m.def("evaluate_landmarks", [](const MatrixV& V, const MatrixF& F, const std::vector<std::vector<int>>& maps,
                                 const std::string& vts, const std::string& sym_info, int shape_class,
                                 double diameter) {
    const TriMesh mesh = mesh_of(V, F);
    std::vector<LandmarkPermutationFit> fits;
    LandmarkMapsScore scored;
    {
      py::gil_scoped_release release;
      const GeodesicSolver solver(mesh);
      if (!(diameter > 0)) diameter = approximate_geodesic_diameter(solver);
      const LandmarkOrbits orbits = read_landmark_orbits(vts, sym_info, mesh.num_vertices());
      fits = fit_landmark_permutations(solver, orbits, shrec07_symmetry_permutations(shape_class, orbits), diameter);
      scored = score_landmark_maps(solver, maps, orbits, fits, diameter);
    }
    py::list elements, per_map;
    for (const auto& f : fits) {
      py::dict e;
      e["permutation"] = f.permutation;
      e["distortion"] = f.distortion;
      e["supported"] = f.supported;
      elements.append(e);
    }
    for (size_t k = 0; k < scored.checks.size(); ++k) {
      py::dict d;
      d["in_orbit"] = scored.checks[k].in_orbit;
      d["maps_orbits"] = scored.checks[k].maps_orbits;
      d["permutes"] = scored.checks[k].permutes;
      d["element"] = k < scored.matches.size() ? scored.matches[k].element : -1;
      if (k < scored.matches.size()) {
        d["nearest"] = scored.matches[k].nearest;
        d["error"] = scored.matches[k].error;
        d["runner_up"] = scored.matches[k].runner_up;
      }
      per_map.append(d);
    }
    py::dict out;
    out["elements"] = elements;
    out["maps"] = per_map;
    out["supported_found"] = scored.supported_found;
    return out;
  }, py::arg("V"), py::arg("F"), py::arg("maps"), py::arg("vts"), py::arg("sym_info"), py::arg("shape_class"),
        py::arg("diameter") = 0.0,
        "SHREC'07 landmark evaluation of dense self-maps, as `eval-dataset` does it: 'elements' (the "
        "class's group as landmark permutations, each with its landmark distortion and whether the "
        "shape supports it), 'maps' (per map: the per-landmark orbit check and the group element it "
        "realises, -1 for none, with its mean landmark error and the runner-up's) and "
        "'supported_found' (distinct supported elements realised). diameter <= 0: approximated.");

  m.def("evaluate_axial", [](const MatrixV& V, const MatrixF& F, const std::vector<std::vector<int>>& maps,
                             const std::array<double, 3>& point, const std::array<double, 3>& direction, int n,
                             double diameter) {
    // (std::array, not Eigen::Vector3d: pybind11's fixed-size Eigen caster trips GCC 12's
    // -Wmaybe-uninitialized.)
    const Eigen::Vector3d axis_point(point[0], point[1], point[2]);
    const Eigen::Vector3d axis_direction(direction[0], direction[1], direction[2]);
    const TriMesh mesh = mesh_of(V, F);
    AxialSymmetryTruth truth;
    ElementsScore scored;
    {
      py::gil_scoped_release release;
      const GeodesicSolver solver(mesh);
      if (!(diameter > 0)) diameter = approximate_geodesic_diameter(solver);
      truth = axial_symmetry_truth(mesh, axis_point, axis_direction, n);
      scored = score_maps_against_elements(solver, maps, truth, diameter);
    }
    py::list elements;
    for (size_t k = 0; k < truth.elements.size(); ++k) {
      const RigidMotionMap& e = truth.elements[k];
      py::dict d;
      d["name"] = truth.names[k];
      d["map"] = e.map;
      d["bijective"] = e.bijective;
      d["mean_vertex_offset"] = e.mean_vertex_offset;
      d["max_surface_offset"] = e.max_surface_offset;
      d["nearest_map"] = scored.elements[k].nearest_map;
      d["d_c"] = scored.elements[k].error.d_c;
      d["realised"] = scored.elements[k].realised;
      elements.append(d);
    }
    py::dict out;
    out["group"] = truth.group;
    out["elements"] = elements;
    out["found"] = scored.found;
    return out;
  }, py::arg("V"), py::arg("F"), py::arg("maps"), py::arg("axis_point"), py::arg("axis_direction"), py::arg("n"),
        py::arg("diameter") = 0.0,
        "Dense self-maps against the ground truth of a shape symmetric about an axis, as `eval-dataset` "
        "scores cone3: 'group' (C<n> or D<n>: the n turns, then the mirror planes through the axis that "
        "keep the surface), 'elements' (each with its nearest-vertex map, offsets, the map of maps "
        "nearest it and that map's d_C, and whether it is realised, d_C <= 0.05) and 'found'. "
        "diameter <= 0: approximated.");
}
