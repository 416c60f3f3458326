// SPDX-License-Identifier: MPL-2.0
// Partial symmetry on TOSCA shapes with a foot or paw removed (issue 4): each shape loses a
// geodesic ball of radius 0.1 sqrt(area) at its lowest vertex (all TOSCA shapes stand along
// +z), the ground-truth mirror pairs are carried over to the cut mesh, and each (τ, η, bump)
// setting is scored as the test PartialRealData.ToscaHumanWithAFootRemoved scores it: IoU of
// the dropped region {u < 0.5} with the ideal one (the vertices whose mirror was removed), the
// fraction kept of the vertices whose mirror survived, and d_C of the part's map.
// Run: ./build/bench_partial [--shapes michael0,david0,cat0] [--spectral] [--starts N]
//      [--set TOL,ETA,BUMP,SMOOTHING,OUTER,RESTART,FACTOR,FIXED]... (PartialOptions fields; TOL 0:
//      FACTOR × the start map's noise level; missing fields keep their defaults)
//      [--dump DIR] (per vertex: u, ideal state, position and asymmetries, one CSV per
//      shape and setting). --spectral starts from refine_symmetries_spectrally's map.
//      --starts N: start as `isosym partial --starts N` (the part of least objective among the
//      N least distorted candidates' parts), one row per shape and setting.
//      --subdivided: each shape Loop-subdivided first (20k vertices), then solved on a
//      simplified copy (as `isosym partial` does above 10000 vertices) and at full resolution,
//      both in this process: wall time, IoU, kept, d_C and the time ratio.
#include "isosym/baselines.hpp"
#include "isosym/eval.hpp"
#include "isosym/io.hpp"
#include "isosym/partial.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

using namespace isosym;

namespace {

std::string tosca_dir() {
  return std::string(ISOSYM_SHARED_DIR) + "/data/tosca_r_bcicp/Dataset/TOSCA_Isometric/vtx_5k";
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string item; std::getline(ss, item, sep);)
    if (!item.empty()) out.push_back(item);
  return out;
}

// A TOSCA shape, Loop-subdivided `subdivisions` times, with a ball of 0.1 sqrt(area) cut at its
// lowest vertex (all TOSCA shapes stand along +z); the mirror pairs index the uncut shape.
struct FootCut {
  GroundTruthPairs truth;
  int whole_vertices = 0;
  CutMesh cut;
  TriMesh mesh;
};
FootCut cut_foot(const std::string& dir, const std::string& name, int subdivisions) {
  const TriMesh original = read_mesh(dir + "/" + name + ".off");
  MatrixV V = original.V();
  MatrixF F = original.F();
  for (int l = 0; l < subdivisions; ++l) subdivide_loop(V, F);
  const TriMesh whole(V, F);
  FootCut c;
  c.whole_vertices = whole.num_vertices();
  c.truth = read_ground_truth_pairs(dir + "/corres/" + name + ".vts", dir + "/corres/" + name + ".sym.vts",
                                    whole.num_vertices());
  int foot = 0;
  for (int v = 0; v < whole.num_vertices(); ++v)
    if (whole.V()(v, 2) < whole.V()(foot, 2)) foot = v;
  c.cut = cut_geodesic_ball(whole, foot, 0.1);
  c.mesh = TriMesh(c.cut.V, c.cut.F);
  return c;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> shapes = {"michael0", "david0", "victoria0", "cat0", "dog0"};
  std::vector<PartialOptions> settings;
  std::string dump;
  bool spectral = false, subdivided = false;
  int starts = 0;  // > 0: start as `isosym partial --starts N` does, the part of least objective
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--shapes" && i + 1 < argc) {
      shapes = split(argv[++i], ',');
    } else if (arg == "--set" && i + 1 < argc) {
      const std::vector<std::string> v = split(argv[++i], ',');
      PartialOptions o;
      if (v.size() > 0) o.tolerance = std::stod(v[0]);
      if (v.size() > 1) o.eta = std::stod(v[1]);
      if (v.size() > 2) o.bump_width = std::stod(v[2]);
      if (v.size() > 3) o.asymmetry_smoothing = std::stoi(v[3]);
      if (v.size() > 4) o.outer_iterations = std::stoi(v[4]);
      if (v.size() > 5) o.restart_membership = std::stoi(v[5]) != 0;
      if (v.size() > 6) o.tolerance_factor = std::stod(v[6]);
      if (v.size() > 7) o.drop_fixed_patches = std::stoi(v[7]) != 0;
      settings.push_back(o);
    } else if (arg == "--starts" && i + 1 < argc) {
      starts = std::stoi(argv[++i]);
    } else if (arg == "--spectral") {
      spectral = true;
    } else if (arg == "--subdivided") {
      subdivided = true;
    } else if (arg == "--dump" && i + 1 < argc) {
      dump = argv[++i];
    } else {
      std::fprintf(stderr, "usage: %s [--shapes A,B] [--spectral] [--set TOL,ETA,BUMP,SM,OUTER,RESTART,FACTOR,FIXED]... [--dump DIR] [--subdivided]\n", argv[0]);
      return 2;
    }
  }
  if (settings.empty()) settings.push_back({});
  const std::string dir = tosca_dir();
  if (subdivided) {
    std::printf("%-10s %7s %-16s %7s %6s %6s %7s %6s\n", "shape", "vertices", "solved on", "time s", "IoU", "kept",
                "d_C", "ratio");
    for (const std::string& name : shapes) {
      const FootCut c = cut_foot(dir, name, 1);
      const TriMesh& mesh = c.mesh;
      const GeodesicSolver geodesics(mesh);
      double copy_seconds = 0;
      for (const bool on_copy : {true, false}) {
        const auto t = std::chrono::steady_clock::now();
        PartialStartOptions so;  // as `isosym partial`
        if (!on_copy) so.simplify_above = 0;
        const PartialStart start = start_partial_symmetry(mesh, so, {}, settings[0]);
        if (!start.solver) {
          std::printf("%-10s no full candidate\n", name.c_str());
          continue;
        }
        const TriMesh* coarse = start.copy.get();
        const SymmetryResult& full = start.full;
        const PartialResult& r = start.result;  // solved while starting
        const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
        if (on_copy) copy_seconds = seconds;
        const CutPartScore score = score_part_on_cut(geodesics, c.cut, c.whole_vertices, c.truth, r, full.diameter);
        std::printf("%-10s %7d %-16s %7.2f %6.3f %6.3f %7.4f %6s\n", name.c_str(), mesh.num_vertices(),
                    coarse ? ("copy of " + std::to_string(coarse->num_vertices())).c_str() : "full resolution",
                    seconds, score.iou, score.kept, score.d_c,
                    on_copy ? "" : std::to_string(copy_seconds / seconds).substr(0, 5).c_str());
        std::fflush(stdout);
      }
    }
    return 0;
  }
  std::printf("%-10s %8s %24s %6s %5s %3s %2s %2s %2s | %6s %6s %7s %7s %7s %6s\n", "shape", "tol", "(used, median)", "eta", "bump", "sm", "it", "rs", "fx", "IoU", "kept",
              "d_C", "dist", "full", "s");
  for (const std::string& name : shapes) {
    const FootCut c = cut_foot(dir, name, 0);
    const TriMesh& mesh = c.mesh;
    if (starts > 0) {  // the start chosen among several, per setting; no dump
      const GeodesicSolver geodesics(mesh);
      for (const PartialOptions& o : settings) {
        const auto t = std::chrono::steady_clock::now();
        PartialStartOptions so;
        so.starts = starts;
        const PartialStart start = start_partial_symmetry(mesh, so, {}, o);
        if (!start.solver) {
          std::printf("%-10s no full candidate\n", name.c_str());
          break;
        }
        const PartialResult& r = start.result;
        const CutPartScore score = score_part_on_cut(geodesics, c.cut, c.whole_vertices, c.truth, r, start.full.diameter);
        std::string tried;
        for (const PartialStart::Trial& tr : start.trials) {
          char one[48];
          std::snprintf(one, sizeof one, " %d:%.4f", tr.symmetry, tr.objective);
          tried.append(one);
        }
        std::printf("%-10s start %d of%s | IoU %6.3f kept %6.3f d_C %7.4f dist %7.4f | %6.2f s (with detection)\n",
                    name.c_str(), start.symmetry, tried.c_str(), score.iou, score.kept, score.d_c, r.distortion_mean,
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count());
        std::fflush(stdout);
      }
      continue;
    }
    const SymmetryResult detected = detect_symmetries(mesh, partial_start_options());  // as `isosym partial`
    const SymmetryResult full = spectral ? refine_symmetries_spectrally(mesh, detected) : detected;
    const int best = least_distorted_symmetry(full);
    if (best < 0) {
      std::printf("%-10s no full candidate\n", name.c_str());
      continue;
    }
    const PartialSymmetrySolver solver(mesh, full, best);
    const GeodesicSolver geodesics(mesh);
    for (const PartialOptions& o : settings) {
      const PartialResult r = solver.solve(o);
      const CutPartScore score = score_part_on_cut(geodesics, c.cut, c.whole_vertices, c.truth, r, full.diameter);
      const std::vector<int>& state = score.state;
      std::printf("%-10s %8.4f (%.4f, med %.4f) %6.3f %5.2f %3d %2d %2d %2d | %6.3f %6.3f %7.4f %7.4f %7.4f %6.2f\n",
                  name.c_str(), o.tolerance, r.tolerance, r.start_asymmetry_median, o.eta, o.bump_width,
                  o.asymmetry_smoothing, o.outer_iterations, int(o.restart_membership), int(o.drop_fixed_patches), score.iou, score.kept,
                  score.d_c, r.distortion_mean, r.full_distortion_mean, r.timings_s.at("total"));
      std::fflush(stdout);
      if (!dump.empty()) {
        char file[512];
        std::snprintf(file, sizeof file, "%s/%s_%g_%g_%g_%d.csv", dump.c_str(), name.c_str(), o.tolerance,
                      o.eta, o.bump_width, o.asymmetry_smoothing);
        // Per vertex: RMS over the samples of the part's map distortion, local asymmetry of the
        // full candidate, and the geodesic distance to the vertices whose mirror survived.
        std::vector<int> images, keepable_set;
        for (int x : full.samples) images.push_back(r.full_map[x]);
        for (int v = 0; v < mesh.num_vertices(); ++v)
          if (state[v] == 2) keepable_set.push_back(v);
        const MatrixXfR S = geodesics.distance_matrix(full.samples), I = geodesics.distance_matrix(images);
        const Eigen::VectorXd to_keepable = geodesics.distances_from(keepable_set);
        const int n = mesh.num_vertices();
        Eigen::MatrixXd E(S.rows(), n);
        for (int j = 0; j < S.rows(); ++j)
          for (int v = 0; v < n; ++v) E(j, v) = (S(j, v) - I(j, r.full_map[v])) / full.diameter;
        auto rms = [&](const Eigen::MatrixXd& X) {
          return Eigen::VectorXd((X.array().square().colwise().sum() / X.rows()).sqrt().transpose());
        };
        const Eigen::VectorXd area = mesh.vertex_areas();
        auto smooth = [&](const Eigen::MatrixXd& X) {  // area-weighted mean over v and its 1-ring
          Eigen::MatrixXd Y(X.rows(), n);
          for (int v = 0; v < n; ++v) {
            Eigen::VectorXd acc = area[v] * X.col(v);
            double w = area[v];
            for (int k = mesh.vv_offsets()[v]; k < mesh.vv_offsets()[v + 1]; ++k) {
              const int q = mesh.vertex_neighbors()[k];
              acc += area[q] * X.col(q);
              w += area[q];
            }
            Y.col(v) = acc / w;
          }
          return Y;
        };
        std::vector<Eigen::VectorXd> cols = {rms(E)};
        Eigen::MatrixXd X = E;
        for (int it = 1; it <= 8; ++it) {
          X = smooth(X);
          if (it == 2 || it == 4 || it == 8) cols.push_back(rms(X));
        }
        std::ofstream out(file);
        out << "v,x,y,z,u,state,rms,rms2,rms4,rms8,asym,to_keepable,part,cellasym\n";
        for (int v = 0; v < n; ++v) {
          out << v << ',' << mesh.V()(v, 0) << ',' << mesh.V()(v, 1) << ',' << mesh.V()(v, 2) << ','
              << r.membership[v] << ',' << state[v];
          for (const auto& c : cols) out << ',' << c[v];
          out << ',' << full.symmetries[best].local_asymmetry[v] / full.diameter << ','
              << to_keepable[v] / full.diameter << ',' << r.part_asymmetry[v] << ',' << r.cell_asymmetry[v] << '\n';
        }
      }
    }
  }
  return 0;
}
