// SPDX-License-Identifier: MPL-2.0
// Whole symmetry detection on a 5k-vertex TOSCA shape at M = 64, 128, 256 samples (issue 3):
// per-stage seconds, d_C of the reflection against the ground truth, and the paper's figures
// (Sec. 7.3: d_C ≈ 0.009 on samples, 30 / 70 / 260 s at N = 64 / 128 / 256) beside them.
// Both the paper's pipeline (isosym-gmds) and the default one (isosym: + spectral polish) run
// in the same process. `detect_subdivided` runs the default pipeline on the shape
// Loop-subdivided (20k vertices; the ground-truth pairs still apply, as the first vertices are
// the original ones, smoothed) on a simplified copy (the default) and at full resolution
// (--simplify-above 0), and twice subdivided (80k) on the copy.
// `asymmetry/*` times the measures detect adds after the detection (the signed area asymmetry,
// the rigid fits with their surface steps and surface distances, the stray mending, the fixed curve), each with its
// ratio to the default detection of the same shape timed in the same process.
// `detect_guided/pairs:N` runs the default detection guided by N of the shape's ground-truth
// pairs (every 1000th; detect --pairs), beside `pairs:0`, unguided, in the same process.
// `dense_map/bucketed` times one dense map of the detected reflection (the library's bucket
// index of the annulus, SIMD residuals), `dense_map/sorted_reference` the same by the earlier
// sort-and-binary-search version kept here as the baseline; `same_images` is their agreement.
// `dense_map_unbounded/*` is the orientation repair's form (no annulus: every vertex a
// candidate; 8 of 16 anchors): `pruned` is the library's outward search with the nearest
// sample's lower bound, `exhaustive_reference` the scan of every candidate it replaced.
// `polish/shared_cache` times the default pipeline's polish (refine_symmetries_spectrally)
// handed the detection's distance-map cache, `polish/own_cache` the same with a fresh cache
// (as before 2026-12-16); the detection before each is untimed; `new_maps` is what the polish
// solved, `same_maps` whether both ended with the same maps.
// Run: ./build/bench_detect [--shape michael0] [--benchmark_filter=subdivided]
#include "isosym/baselines.hpp"
#include "isosym/eval.hpp"
#include "isosym/io.hpp"
#include "isosym/symmetry.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>
#include <string>
#include <vector>

using namespace isosym;

namespace {

std::string g_shape = "michael0";

std::string tosca_dir() {
  return std::string(ISOSYM_SHARED_DIR) + "/data/tosca_r_bcicp/Dataset/TOSCA_Isometric/vtx_5k";
}

struct Loaded {
  TriMesh mesh;
  GroundTruthPairs truth;
};

const Loaded& loaded() {
  static const Loaded l = [] {
    const std::string dir = tosca_dir();
    Loaded x{read_mesh(dir + "/" + g_shape + ".off"), {}};
    x.truth = read_ground_truth_pairs(dir + "/corres/" + g_shape + ".vts",
                                      dir + "/corres/" + g_shape + ".sym.vts", x.mesh.num_vertices(), 1);
    return x;
  }();
  return l;
}

// The shape Loop-subdivided `levels` times (1: 20k vertices, 2: 80k), made once per level.
const TriMesh& subdivided(int levels = 1) {
  static std::map<int, TriMesh> fine;
  auto it = fine.find(levels);
  if (it == fine.end()) {
    MatrixV V = loaded().mesh.V();
    MatrixF F = loaded().mesh.F();
    for (int l = 0; l < levels; ++l) subdivide_loop(V, F);
    it = fine.emplace(levels, TriMesh(V, F)).first;
  }
  return it->second;
}

// Least d_C over the orientation-reversing maps (1 when there is none).
double reflection_dc(const SymmetryResult& r, const TriMesh& mesh) {
  const GeodesicSolver solver(mesh);
  double best = 1;
  for (size_t k = 1; k < r.symmetries.size(); ++k)
    if (r.symmetries[k].orientation_reversing)
      best = std::min(best, evaluate_map(solver, r.symmetries[k].map, loaded().truth, r.diameter).d_c);
  return best;
}

void BM_Polish(benchmark::State& state, bool shared) {
  const TriMesh& mesh = loaded().mesh;
  const GeodesicSolver solver(mesh);
  const LaplaceEigenbasis basis = laplace_eigenbasis(mesh, spectral_refinement_eigen_options(mesh, {}));
  SymmetryResult polished, other;
  size_t new_maps = 0;
  for (auto _ : state) {
    state.PauseTiming();
    DistanceMapCache detection_cache(solver), fresh(solver);
    const SymmetryResult detected = detect_symmetries(mesh, detection_cache);
    DistanceMapCache& cache = shared ? detection_cache : fresh;
    const size_t before = cache.size();
    state.ResumeTiming();
    polished = refine_symmetries_spectrally(mesh, detected, basis, cache);
    state.PauseTiming();
    new_maps = cache.size() - before;
    DistanceMapCache& other_cache = shared ? fresh : detection_cache;  // the other way, once
    if (other.symmetries.empty()) other = refine_symmetries_spectrally(mesh, detected, basis, other_cache);
    state.ResumeTiming();
  }
  bool same = polished.symmetries.size() == other.symmetries.size();
  for (size_t k = 0; same && k < other.symmetries.size(); ++k) same = polished.symmetries[k].map == other.symmetries[k].map;
  state.counters["new_maps"] = static_cast<double>(new_maps);
  state.counters["same_maps"] = same;
  state.SetLabel(g_shape);
}

void BM_Detect(benchmark::State& state, const std::string& method) {
  const int M = static_cast<int>(state.range(0));
  MethodOptions mo;
  mo.isosym.samples = M;
  SymmetryResult r;
  for (auto _ : state) r = detect_symmetries_with(method, loaded().mesh, mo);
  for (const auto& [stage, seconds] : r.timings_s) state.counters[stage + "_s"] = seconds;
  state.counters["d_C"] = reflection_dc(r, loaded().mesh);
  state.counters["symmetries"] = static_cast<double>(r.symmetries.size());
  const double paper_s = M == 64 ? 30 : M == 128 ? 70 : 260;
  state.counters["paper_s"] = paper_s;
  state.counters["paper_d_C"] = 0.009;
  state.SetLabel(g_shape + " " + method + ", paper: d_C 0.009 (samples only) in " +
                 std::to_string(static_cast<int>(paper_s)) + " s");
}

void BM_DetectGuided(benchmark::State& state) {
  const GroundTruthPairs& gt = loaded().truth;
  MethodOptions mo;
  for (size_t k = 0; k < gt.src.size() && static_cast<int>(mo.isosym.guide.pairs.size()) < state.range(0); k += 1000)
    mo.isosym.guide.pairs.push_back({gt.src[k], gt.dst[k]});
  SymmetryResult r;
  for (auto _ : state) r = detect_symmetries_with("isosym", loaded().mesh, mo);
  state.counters["d_C"] = reflection_dc(r, loaded().mesh);
  state.counters["symmetries"] = static_cast<double>(r.symmetries.size());
  if (r.symmetries.size() > 1 && r.symmetries[1].guide_error_max >= 0)
    state.counters["guide_error_max"] = r.symmetries[1].guide_error_max / r.diameter;
  state.SetLabel(g_shape + ", " + std::to_string(mo.isosym.guide.pairs.size()) + " guide pairs");
}

void BM_DetectSubdivided(benchmark::State& state, bool simplify, int levels) {
  MethodOptions mo;
  if (!simplify) mo.simplify_above = 0;
  const TriMesh& mesh = subdivided(levels);
  SymmetryResult r;
  for (auto _ : state) r = detect_symmetries_with("isosym", mesh, mo);
  for (const auto& [stage, seconds] : r.timings_s) state.counters[stage + "_s"] = seconds;
  state.counters["vertices"] = mesh.num_vertices();
  state.counters["detected_on_vertices"] = r.detected_on_vertices > 0 ? r.detected_on_vertices : mesh.num_vertices();
  state.counters["d_C"] = reflection_dc(r, mesh);
  state.SetLabel(g_shape + " Loop-subdivided " + std::to_string(levels) + "x, " +
                 (simplify ? "detected on a simplified copy" : "full resolution"));
}

// One default detection of the shape and its wall time, the baseline of the asymmetry rows.
struct Detected {
  SymmetryResult result;
  double seconds = 0;
};
const Detected& detected() {
  static const Detected d = [] {
    const auto t = std::chrono::steady_clock::now();
    Detected x{detect_symmetries_with("isosym", loaded().mesh), 0};
    x.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
    return x;
  }();
  return d;
}

void BM_Asymmetry(benchmark::State& state, const std::string& measure) {
  const TriMesh& mesh = loaded().mesh;
  const Detected& d = detected();
  const SymmetryResult& r = d.result;
  if (r.symmetries.size() < 2) {
    state.SkipWithError("no symmetry detected");
    return;
  }
  const GeodesicSolver solver(mesh);
  double total = 0;
  for (auto _ : state) {
    const auto t = std::chrono::steady_clock::now();
    if (measure == "area") {
      benchmark::DoNotOptimize(area_asymmetries(solver, r));
    } else if (measure == "rigid") {
      benchmark::DoNotOptimize(fit_rigid_symmetries(mesh, r));
    } else if (measure == "rigid_without_surface_distance") {
      RigidSymmetryOptions o;
      o.surface_distance = false;
      benchmark::DoNotOptimize(fit_rigid_symmetries(mesh, r, o));
    } else if (measure == "rigid_at_vertices") {
      RigidSymmetryOptions o;
      o.surface_steps = 0;
      o.surface_distance = false;
      benchmark::DoNotOptimize(fit_rigid_symmetries(mesh, r, o));
    } else if (measure == "mend_strays") {
      for (size_t k = 1; k < r.symmetries.size(); ++k) {
        std::vector<int> map = r.symmetries[k].map;
        benchmark::DoNotOptimize(mend_isolated_images(mesh, map));
      }
    } else {  // fixed_curve
      benchmark::DoNotOptimize(reflection_fixed_curve(mesh, r.samples, r.sample_maps, r.symmetries[1].map));
    }
    total += std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
  }
  state.counters["detect_s"] = d.seconds;
  state.counters["ratio_to_detect"] = total / static_cast<double>(state.iterations()) / d.seconds;
  state.SetLabel(g_shape + ", " + std::to_string(r.symmetries.size()) + " symmetries");
}

// For every vertex v in parallel, fn(v, i0, near): v's K nearest samples (distance, sample)
// first in `near` (size M), the nearest first, i0 the nearest. Shared by the two references
// below.
template <typename Fn>
void for_each_vertex_near_samples(const MatrixXfR& S, int K, Fn fn) {
  const int M = static_cast<int>(S.rows()), n = static_cast<int>(S.cols());
#pragma omp parallel
  {
    std::vector<std::pair<float, int>> near(M);
#pragma omp for schedule(dynamic, 64)
    for (int v = 0; v < n; ++v) {
      for (int i = 0; i < M; ++i) near[i] = {S(i, v), i};
      std::partial_sort(near.begin(), near.begin() + K, near.end());
      fn(v, near[0].second, near);
    }
  }
}

// The dense map as it was searched before (up to commit 15ffa4f): each searched image
// map sorted, the annulus found by binary search, residuals summed over the K nearest samples
// in order of nearness with an early exit. The baseline for `dense_map/*`, same results.
std::vector<int> dense_map_sorted_reference(const MatrixXfR& S, const MatrixXfR& I, int K, double margin) {
  const int M = static_cast<int>(S.rows()), n = static_cast<int>(S.cols());
  K = std::min(K, M);
  std::vector<std::vector<std::pair<float, int>>> sorted(M);
#pragma omp parallel for schedule(dynamic, 4)
  for (int i = 0; i < M; ++i) {
    sorted[i].resize(n);
    for (int w = 0; w < n; ++w) sorted[i][w] = {I(i, w), w};
    std::sort(sorted[i].begin(), sorted[i].end());
  }
  std::vector<float> by_vertex(static_cast<size_t>(n) * M);
  for (int w = 0; w < n; ++w)
    for (int i = 0; i < M; ++i) by_vertex[static_cast<size_t>(w) * M + i] = I(i, w);
  std::vector<int> map(n, 0);
  for_each_vertex_near_samples(S, K, [&](int v, int i0, const std::vector<std::pair<float, int>>& near) {
      double best = std::numeric_limits<double>::infinity();
      for (double widen = 1; best == std::numeric_limits<double>::infinity() && widen < 1e3; widen *= 2) {
        const float lo = near[0].first - float(margin * widen), hi = near[0].first + float(margin * widen);
        for (auto it = std::lower_bound(sorted[i0].begin(), sorted[i0].end(), std::make_pair(lo, -1));
             it != sorted[i0].end() && it->first <= hi; ++it) {
          const float* at_w = by_vertex.data() + static_cast<size_t>(it->second) * M;
          double e = 0;
          for (int k = 0; k < K && e < best; ++k) {
            const double r = near[k].first - at_w[near[k].second];
            e += r * r;
          }
          if (e < best) {
            best = e;
            map[v] = it->second;
          }
        }
      }
  });
  return map;
}

// The unbounded dense map as it was before the pruned search: each of v's K nearest samples'
// residual for every vertex w, the least (residual, d(g(x_i0), w), w) kept.
std::vector<int> dense_map_exhaustive_reference(const MatrixXfR& S, const MatrixXfR& I, int K) {
  const int n = static_cast<int>(S.cols());
  std::vector<int> map(n, 0);
  for_each_vertex_near_samples(S, K, [&](int v, int i0, const std::vector<std::pair<float, int>>& near) {
      double best = std::numeric_limits<double>::infinity();
      std::pair<float, int> holder{0.0f, -1};
      for (int w = 0; w < n; ++w) {
        double e = 0;
        for (int k = 0; k < K && e <= best; ++k) {
          const double r = near[k].first - I(near[k].second, w);
          e += r * r;
        }
        const std::pair<float, int> key{I(i0, w), w};
        if (e < best || (e == best && key < holder)) {
          best = e;
          holder = key;
        }
      }
      map[v] = std::max(holder.second, 0);
  });
  return map;
}

// One dense map of the detected reflection from its sample images, by the library and by a
// reference: bounded, all M samples with margin R/2 as in the detection (reference: the sorted
// version); unbounded, from 16 sample images (the orientation repair's pool), 8 per vertex
// (reference: the exhaustive scan).
void BM_DenseMap(benchmark::State& state, bool reference, bool unbounded) {
  const Detected& d = detected();
  const SymmetryResult& r = d.result;
  if (r.symmetries.size() < 2 || r.sample_maps.rows() == 0) {
    state.SkipWithError("no symmetry detected");
    return;
  }
  const GeodesicSolver solver(loaded().mesh);
  const int M = static_cast<int>(r.samples.size());
  const int pool = unbounded ? std::min(16, M) : M, K = unbounded ? std::min(8, pool) : M;
  std::vector<int> images;
  for (int i = 0; i < pool; ++i) images.push_back(r.symmetries[1].map[r.samples[i]]);
  const MatrixXfR I = solver.distance_matrix(images);
  const MatrixXfR S = r.sample_maps.topRows(pool);
  const double margin = unbounded ? std::numeric_limits<double>::infinity() : 0.5 * r.covering_radius;
  const auto by_reference = [&] {
    return unbounded ? dense_map_exhaustive_reference(S, I, K) : dense_map_sorted_reference(S, I, K, margin);
  };
  std::vector<int> map;
  for (auto _ : state) {
    map = reference ? by_reference() : dense_map(S, I, K, margin);
    benchmark::DoNotOptimize(map.data());
  }
  const std::vector<int> other = reference ? dense_map(S, I, K, margin) : by_reference();
  int same = 0;
  for (size_t v = 0; v < map.size(); ++v) same += map[v] == other[v];
  state.counters["same_images"] = double(same) / static_cast<double>(map.size());
  state.SetLabel(g_shape + ", " + std::to_string(K) + " of " + std::to_string(pool) + " samples");
}

}  // namespace

int main(int argc, char** argv) {
  // --shape NAME is ours; the rest goes to Google Benchmark.
  std::vector<char*> args{argv[0]};
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--shape") == 0 && i + 1 < argc) g_shape = argv[++i];
    else args.push_back(argv[i]);
  }
  argc = static_cast<int>(args.size());
  argv = args.data();
  if (!std::filesystem::exists(tosca_dir() + "/" + g_shape + ".off")) {
    std::fprintf(stderr, "bench_detect: %s not found under %s (../shared absent?): nothing to run\n",
                 g_shape.c_str(), tosca_dir().c_str());
    return 0;
  }
  for (const std::string method : {"isosym-gmds", "isosym"})
    benchmark::RegisterBenchmark(("detect/" + method).c_str(), BM_Detect, method)
        ->Arg(64)->Arg(128)->Arg(256)
        ->Unit(benchmark::kSecond)->Iterations(1)->Repetitions(3)
        ->ReportAggregatesOnly(true)->UseRealTime();
  benchmark::RegisterBenchmark("detect_guided", BM_DetectGuided)
      ->ArgName("pairs")->Arg(0)->Arg(5)
      ->Unit(benchmark::kSecond)->Iterations(1)->Repetitions(5)
      ->ReportAggregatesOnly(true)->UseRealTime();
  for (const bool simplify : {true, false})
    benchmark::RegisterBenchmark(simplify ? "detect_subdivided/simplified" : "detect_subdivided/full_resolution",
                                 BM_DetectSubdivided, simplify, 1)
        ->Unit(benchmark::kSecond)->Iterations(1)->Repetitions(3)
        ->ReportAggregatesOnly(true)->UseRealTime();
  // 80k vertices: on the copy only (at full resolution the distance-map cache alone would take
  // several GB).
  benchmark::RegisterBenchmark("detect_subdivided_twice/simplified", BM_DetectSubdivided, true, 2)
      ->Unit(benchmark::kSecond)->Iterations(1)->Repetitions(3)
      ->ReportAggregatesOnly(true)->UseRealTime();
  for (const std::string measure : {"area", "rigid", "rigid_without_surface_distance", "rigid_at_vertices", "mend_strays",
                                   "fixed_curve"})
    benchmark::RegisterBenchmark(("asymmetry/" + measure).c_str(), BM_Asymmetry, measure)
        ->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true)->UseRealTime();
  for (const bool unbounded : {false, true})
    for (const bool reference : {true, false}) {
      const std::string name = unbounded ? (reference ? "dense_map_unbounded/exhaustive_reference"
                                                      : "dense_map_unbounded/pruned")
                                         : (reference ? "dense_map/sorted_reference" : "dense_map/bucketed");
      benchmark::RegisterBenchmark(name.c_str(), BM_DenseMap, reference, unbounded)
          ->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true)->UseRealTime();
    }
  for (const bool shared : {false, true})
    benchmark::RegisterBenchmark(shared ? "polish/shared_cache" : "polish/own_cache", BM_Polish, shared)
        ->Unit(benchmark::kMillisecond)->Iterations(1)->Repetitions(5)->ReportAggregatesOnly(true)->UseRealTime();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
}
