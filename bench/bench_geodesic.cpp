// SPDX-License-Identifier: MPL-2.0
// Fast marching against edge-graph Dijkstra on the same meshes and sources, in one run:
// time per source, the parallel M x n matrix, memory, and both methods' error against an exact
// (CGAL, real mesh) or analytic (sphere) reference. Run: ./build/bench_geodesic
#include "isosym/geodesic.hpp"
#include "isosym/io.hpp"
#include "isosym/sampling.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_shortest_path.h>
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <string>

using namespace isosym;

namespace {

struct BenchMesh {
  std::string name;
  std::unique_ptr<TriMesh> mesh;
  std::unique_ptr<GeodesicSolver> solver;
  bool sphere = false;  // analytic reference: unit sphere great circles
};

std::vector<BenchMesh>& meshes() {
  static std::vector<BenchMesh> list;
  return list;
}

void add_mesh(const std::string& name, MatrixV V, MatrixF F, bool sphere) {
  BenchMesh b;
  b.name = name + "_" + std::to_string(V.rows() / 1000) + "k";
  b.mesh = std::make_unique<TriMesh>(std::move(V), std::move(F));
  b.solver = std::make_unique<GeodesicSolver>(*b.mesh);
  b.sphere = sphere;
  meshes().push_back(std::move(b));
}

void icosphere(int level, MatrixV& V, MatrixF& F) {
  const double t = (1 + std::sqrt(5.0)) / 2;
  V.resize(12, 3);
  V << -1, t, 0, 1, t, 0, -1, -t, 0, 1, -t, 0, 0, -1, t, 0, 1, t, 0, -1, -t, 0, 1, -t, t, 0, -1,
      t, 0, 1, -t, 0, -1, -t, 0, 1;
  F.resize(20, 3);
  F << 0, 11, 5, 0, 5, 1, 0, 1, 7, 0, 7, 10, 0, 10, 11, 1, 5, 9, 5, 11, 4, 11, 10, 2, 10, 7, 6, 7,
      1, 8, 3, 9, 4, 3, 4, 2, 3, 2, 6, 3, 6, 8, 3, 8, 9, 4, 9, 5, 2, 4, 11, 6, 2, 10, 8, 6, 7, 9,
      8, 1;
  for (int l = 0; l < level; ++l) {
    subdivide_midpoint(V, F);
    V.rowwise().normalize();
  }
}

std::vector<int> sources_for(const TriMesh& mesh, int M) {
  std::vector<int> s(M);
  for (int i = 0; i < M; ++i) s[i] = static_cast<int>((static_cast<long long>(i) * 7919) % mesh.num_vertices());
  return s;
}

void BM_FastMarching(benchmark::State& state, int mesh_index) {
  const BenchMesh& b = meshes()[mesh_index];
  const auto sources = sources_for(*b.mesh, static_cast<int>(state.range(0)));
  std::vector<double> out(b.mesh->num_vertices());
  for (auto _ : state)
    for (int s : sources) {
      b.solver->distances_from({s}, out.data());
      benchmark::DoNotOptimize(out.data());
    }
  state.counters["per_source_ms"] = benchmark::Counter(
      1e3 * sources.size(), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BM_EdgeDijkstra(benchmark::State& state, int mesh_index) {
  const BenchMesh& b = meshes()[mesh_index];
  const auto sources = sources_for(*b.mesh, static_cast<int>(state.range(0)));
  for (auto _ : state)
    for (int s : sources) benchmark::DoNotOptimize(edge_dijkstra_distances_from(*b.mesh, {s}).data());
  state.counters["per_source_ms"] = benchmark::Counter(
      1e3 * sources.size(), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BM_DistanceMatrixParallel(benchmark::State& state, int mesh_index) {
  const BenchMesh& b = meshes()[mesh_index];
  const auto sources = sources_for(*b.mesh, static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(b.solver->distance_matrix(sources).data());
  state.counters["matrix_MB"] = 4.0 * sources.size() * b.mesh->num_vertices() / 1e6;
}

// The farthest-point sampling as it was before its marches stopped at the covering radius:
// one full march per sample, in turn (the baseline of BM_FarthestPointSamples).
void farthest_point_samples_serial_reference(const GeodesicSolver& solver, int count, MatrixXfR& maps) {
  const int n = solver.mesh().num_vertices();
  maps.resize(count, n);
  std::vector<double> d(n), mind(n, std::numeric_limits<double>::infinity());
  const Eigen::RowVector3d centroid = solver.mesh().V().colwise().mean();
  int next = 0;
  (solver.mesh().V().rowwise() - centroid).rowwise().squaredNorm().minCoeff(&next);
  solver.distances_from({next}, d.data());
  next = static_cast<int>(std::max_element(d.begin(), d.end()) - d.begin());
  for (int k = 0; k < count; ++k) {
    solver.distances_from({next}, d.data());
    double best = -1;
    for (int v = 0; v < n; ++v) {
      maps(k, v) = static_cast<float>(d[v]);
      mind[v] = std::min(mind[v], d[v]);
      if (mind[v] > best) {
        best = mind[v];
        next = v;
      }
    }
  }
}

void BM_FarthestPointSamples(benchmark::State& state, int mesh_index, bool reference) {
  const BenchMesh& b = meshes()[mesh_index];
  const int M = static_cast<int>(state.range(0));
  MatrixXfR reference_maps;
  farthest_point_samples_serial_reference(*b.solver, M, reference_maps);
  bool same = true;
  for (auto _ : state) {
    if (reference) {
      farthest_point_samples_serial_reference(*b.solver, M, reference_maps);
      benchmark::DoNotOptimize(reference_maps.data());
    } else {
      const FarthestPointSamples f = farthest_point_samples(*b.solver, M);
      same = same && f.maps == reference_maps;
    }
  }
  state.counters["same_maps"] = same;  // the library's maps equal the reference's
}

// The distance-map cache as it was before its slabs: one vector per map (the baseline of
// BM_DistanceCache), filled as DistanceMapCache::prefetch fills.
struct VectorPerMapCacheReference {
  explicit VectorPerMapCacheReference(const GeodesicSolver& s) : solver(s), row(s.mesh().num_vertices(), nullptr) {}
  void prefetch(const std::vector<int>& vertices) {
    std::vector<int> missing;
    for (int v : vertices)
      if (!row[v]) missing.push_back(v);
    std::sort(missing.begin(), missing.end());
    missing.erase(std::unique(missing.begin(), missing.end()), missing.end());
    const int n = solver.mesh().num_vertices();
    const size_t base = maps.size();
    maps.resize(base + missing.size());
#pragma omp parallel
    {
      std::vector<double> d(n);
#pragma omp for schedule(dynamic, 1)
      for (int i = 0; i < static_cast<int>(missing.size()); ++i) {
        solver.distances_from({missing[i]}, d.data());
        maps[base + i].assign(d.begin(), d.end());
      }
    }
    for (size_t i = 0; i < missing.size(); ++i) row[missing[i]] = maps[base + i].data();
  }
  const float* map(int v) const { return row[v]; }
  const GeodesicSolver& solver;
  std::vector<const float*> row;
  std::vector<std::vector<float>> maps;
};

// A detection's use of the cache: 2048 maps filled 128 at a time, then GMDS-like reads (every
// ordered pair of 128 points, 3 corners by 3 corners, 40 rounds of new points). A fresh cache
// per iteration, as each detection has. `reads_ms`: the reads alone.
template <class Cache>
void BM_DistanceCache(benchmark::State& state, int mesh_index) {
  const BenchMesh& b = meshes()[mesh_index];
  const int n = b.mesh->num_vertices(), count = std::min(2048, n);
  std::vector<int> vertices(n);
  for (int v = 0; v < n; ++v) vertices[v] = static_cast<int>((static_cast<long long>(v) * 7919) % n);
  vertices.resize(count);
  double reads = 0, checksum = 0;
  for (auto _ : state) {
    Cache cache(*b.solver);
    for (int k = 0; k < count; k += 128)
      cache.prefetch(std::vector<int>(vertices.begin() + k, vertices.begin() + std::min(count, k + 128)));
    const auto t = std::chrono::steady_clock::now();
    unsigned seed = 1;
    std::vector<const float*> maps(3 * 128);
    std::vector<int> corners(3 * 128);
    for (int round = 0; round < 40; ++round) {
      for (int i = 0; i < 3 * 128; ++i) {
        seed = seed * 1664525u + 1013904223u;
        const int v = vertices[(seed >> 8) % count];
        maps[i] = cache.map(v);
        seed = seed * 1664525u + 1013904223u;
        corners[i] = static_cast<int>((seed >> 8) % n);
      }
      double sum = 0;
      // As GMDS's stress: for point i, every other point j's corner maps read at i's corners,
      // so consecutive reads fall in different maps.
      for (int i = 0; i < 128; ++i)
        for (int j = 0; j < 128; ++j)
          for (int a = 0; a < 3; ++a)
            for (int c = 0; c < 3; ++c) sum += maps[3 * j + a][corners[3 * i + c]];
      checksum += sum;
    }
    reads += std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
  }
  benchmark::DoNotOptimize(checksum);
  state.counters["reads_ms"] = 1e3 * reads / static_cast<double>(state.iterations());
}

Eigen::VectorXd exact_distances(const TriMesh& m, int source) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Mesh = CGAL::Surface_mesh<K::Point_3>;
  using SP = CGAL::Surface_mesh_shortest_path<CGAL::Surface_mesh_shortest_path_traits<K, Mesh>>;
  Mesh mesh;
  std::vector<Mesh::Vertex_index> vi;
  for (int i = 0; i < m.num_vertices(); ++i)
    vi.push_back(mesh.add_vertex(K::Point_3(m.V()(i, 0), m.V()(i, 1), m.V()(i, 2))));
  for (int f = 0; f < m.num_faces(); ++f) mesh.add_face(vi[m.F()(f, 0)], vi[m.F()(f, 1)], vi[m.F()(f, 2)]);
  SP sp(mesh);
  sp.add_source_point(vi[source]);
  Eigen::VectorXd d(m.num_vertices());
  for (int i = 0; i < m.num_vertices(); ++i) d[i] = sp.shortest_distance_to_source_points(vi[i]).first;
  return d;
}

// Mean relative error over vertices farther than 5% of the diameter, averaged over sources.
void accuracy(const BenchMesh& b, int sources, double& fmm, double& dijkstra) {
  const TriMesh& m = *b.mesh;
  const double diameter = approximate_geodesic_diameter(*b.solver);
  fmm = dijkstra = 0;
  for (int s : sources_for(m, sources)) {
    Eigen::VectorXd ref(m.num_vertices());
    if (b.sphere) {
      for (int v = 0; v < m.num_vertices(); ++v)
        ref[v] = std::acos(std::clamp(m.V().row(v).dot(m.V().row(s)), -1.0, 1.0));
    } else {
      ref = exact_distances(m, s);
    }
    const Eigen::VectorXd a = b.solver->distances_from({s}), d = edge_dijkstra_distances_from(m, {s});
    double ea = 0, ed = 0;
    int count = 0;
    for (int v = 0; v < m.num_vertices(); ++v)
      if (ref[v] > 0.05 * diameter) {
        ea += std::abs(a[v] - ref[v]) / ref[v];
        ed += std::abs(d[v] - ref[v]) / ref[v];
        ++count;
      }
    fmm += ea / count / sources;
    dijkstra += ed / count / sources;
  }
}

class SummaryReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& r : runs)
      // benchmark_name() carries the "_median" suffix that the lookup below expects.
      if (r.aggregate_name == "median") medians[r.benchmark_name()] = r.GetAdjustedRealTime();
  }
  std::map<std::string, double> medians;  // ms per iteration
};

}  // namespace

int main(int argc, char** argv) {
  const std::string michael =
      std::string(ISOSYM_SHARED_DIR) + "/data/tosca_r_bcicp/Dataset/TOSCA_Isometric/vtx_5k/michael0.off";
  if (std::filesystem::exists(michael)) {
    const TriMesh m = read_mesh(michael);
    MatrixV V = m.V();
    MatrixF F = m.F();
    add_mesh("michael0", V, F, false);
    subdivide_midpoint(V, F);
    add_mesh("michael0_sub1", V, F, false);
    subdivide_midpoint(V, F);
    add_mesh("michael0_sub2", V, F, false);
  } else {
    std::fprintf(stderr, "../shared not found: real-mesh benchmarks skipped\n");
  }
  for (int level : {5, 6, 7}) {
    MatrixV V;
    MatrixF F;
    icosphere(level, V, F);
    add_mesh("sphere", V, F, true);
  }
  for (size_t i = 0; i < meshes().size(); ++i) {
    const std::string& n = meshes()[i].name;
    for (const char* kind : {"fmm", "dijkstra", "matrix_parallel", "fps_serial_reference", "fps"}) {
      auto* bm = benchmark::RegisterBenchmark(
          (std::string(kind) + "/" + n).c_str(),
          [i, kind](benchmark::State& st) {
            const std::string k = kind;
            if (k == "fmm") BM_FastMarching(st, static_cast<int>(i));
            else if (k == "dijkstra") BM_EdgeDijkstra(st, static_cast<int>(i));
            else if (k == "matrix_parallel") BM_DistanceMatrixParallel(st, static_cast<int>(i));
            else BM_FarthestPointSamples(st, static_cast<int>(i), k == "fps_serial_reference");
          });
      bm->Arg(64)->Arg(256)->Iterations(1)->Repetitions(3)->ReportAggregatesOnly(true)->Unit(
          benchmark::kMillisecond)->UseRealTime();
    }
  }
  for (size_t i = 0; i < meshes().size(); ++i) {
    if (meshes()[i].mesh->num_vertices() > 10000) continue;  // a 5k detection's cache
    const std::string& n = meshes()[i].name;
    for (const bool reference : {true, false})
      benchmark::RegisterBenchmark(
          ((reference ? "distance_cache/vector_per_map_reference/" : "distance_cache/slabs/") + n).c_str(),
          [i, reference](benchmark::State& st) {
            if (reference) BM_DistanceCache<VectorPerMapCacheReference>(st, static_cast<int>(i));
            else BM_DistanceCache<DistanceMapCache>(st, static_cast<int>(i));
          })
          ->Iterations(1)->Repetitions(5)->ReportAggregatesOnly(true)->Unit(benchmark::kMillisecond)->UseRealTime();
  }
  benchmark::Initialize(&argc, argv);
  SummaryReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);

  std::printf("\n%-22s %5s %12s %12s %9s %14s %10s %10s %14s\n", "mesh", "M", "FMM ms/src",
              "Dijk ms/src", "FMM/Dijk", "matrix (2 thr)", "FMM err", "Dijk err", "FPS ms (ref)");
  for (const BenchMesh& b : meshes()) {
    double ef = 0, ed = 0;
    // Exact references cost ~0.1 s (5k) to ~4 s (80k) per source: fewer sources on big meshes.
    const int n_ref = b.mesh->num_vertices() > 30000 ? 1 : 3;
    accuracy(b, n_ref, ef, ed);
    for (int M : {64, 256}) {
      const auto key = [&](const char* k) {
        return std::string(k) + "/" + b.name + "/" + std::to_string(M) +
               "/iterations:1/repeats:3/real_time_median";
      };
      const double f = reporter.medians[key("fmm")], d = reporter.medians[key("dijkstra")],
                   p = reporter.medians[key("matrix_parallel")], s = reporter.medians[key("fps")],
                   sr = reporter.medians[key("fps_serial_reference")];
      std::printf("%-22s %5d %12.3f %12.3f %9.2f %12.1f ms %9.3f%% %9.3f%% %6.1f (%.1f)\n", b.name.c_str(), M,
                  f / M, d / M, f / d, p, 100 * ef, 100 * ed, s, sr);
    }
  }
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  std::printf("peak resident memory of the whole run: %.1f MB (the largest M x n float matrix: "
              "256 x %d = %.1f MB)\n",
              usage.ru_maxrss / 1024.0, meshes().empty() ? 0 : meshes().back().mesh->num_vertices(),
              meshes().empty() ? 0.0 : 4.0 * 256 * meshes().back().mesh->num_vertices() / 1e6);
  return 0;
}
