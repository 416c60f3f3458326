// SPDX-License-Identifier: MPL-2.0
// The Laplace-Beltrami eigenbasis of the default pipeline's spectral polish (200 pairs on a 5k
// TOSCA mesh, computed beside the detection), at Spectra tolerances and Lanczos margins, in
// one run: time, and how far the eigenvalues and eigenspaces move against the default's; and
// one ZoomOut refinement of the detected reflection as the polish runs it.
// Run: ./build/bench_spectral
#include "isosym/baselines.hpp"
#include "isosym/io.hpp"
#include "isosym/spectral.hpp"
#include "isosym/symmetry.hpp"

#include <Eigen/SVD>
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

using namespace isosym;

namespace {

std::unique_ptr<TriMesh> g_mesh;

EigenOptions options_for(double tolerance, double margin) {
  EigenOptions eo = zoomout_eigen_options();
  eo.count = ZoomOutOptions{}.k_final;
  eo.tolerance = tolerance;
  eo.oversampling_fraction = margin;
  return eo;
}

// The largest principal angle (as 1 - cos) between the spans of eigenvectors [0, k) of two
// bases, in the mass inner product: how much the subspace ZoomOut projects on moves.
double subspace_gap(const LaplaceEigenbasis& a, const LaplaceEigenbasis& b, int k) {
  const Eigen::MatrixXd C = a.eigenvectors.leftCols(k).transpose() * a.mass.asDiagonal() * b.eigenvectors.leftCols(k);
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(C);
  return 1 - svd.singularValues().minCoeff();
}

void BM_Eigenbasis(benchmark::State& state, double tolerance, double margin) {
  static const LaplaceEigenbasis reference = laplace_eigenbasis(*g_mesh, options_for(1e-10, 0.05));
  const Laplacian lap = cotangent_laplacian(*g_mesh);
  const EigenOptions eo = options_for(tolerance, margin);
  LaplaceEigenbasis basis;
  for (auto _ : state) {
    basis = laplace_eigenbasis(lap, eo);
    benchmark::DoNotOptimize(basis.eigenvectors.data());
  }
  const int K = static_cast<int>(basis.eigenvalues.size());
  double rel = 0;
  for (int i = 1; i < K; ++i)
    rel = std::max(rel, std::abs(basis.eigenvalues[i] - reference.eigenvalues[i]) / reference.eigenvalues[i]);
  state.counters["eigenvalue_rel_err"] = rel;
  // The first 190 pairs: the last few may swap with pairs just beyond K.
  state.counters["subspace_gap_190"] = subspace_gap(basis, reference, K - 10);
  state.counters["eigenspaces"] = static_cast<double>(basis.eigenspaces.size());
}

// zoomout_refine from the detected reflection of michael0, with the polish's options (the
// subsample, local search, involutions): the polish runs one or two per symmetry.
void BM_ZoomOutRefine(benchmark::State& state) {
  const ZoomOutOptions zo;
  const LaplaceEigenbasis basis = laplace_eigenbasis(*g_mesh, spectral_refinement_eigen_options(*g_mesh, zo));
  const SymmetryResult detected = detect_symmetries(*g_mesh);
  if (detected.symmetries.size() < 2) {
    state.SkipWithError("michael0: no reflection detected");
    return;
  }
  const std::vector<int>& T0 = detected.symmetries[1].map;
  const Eigen::Index n = g_mesh->num_vertices();
  const Eigen::MatrixXd C0 = functional_map(basis, T0, zo.k_init);  // the start the polish gives ZoomOut
  const ZoomOutRefineOptions ro{zo.k_final, zo.step, true, zoomout_subsample(*g_mesh, zo.subsample, zo.k_final),
                                g_mesh.get(), zo.local_search_rings, zo.local_search_from_k};
  std::vector<int> T;
  for (auto _ : state) {
    T = zoomout_refine(basis, C0, ro);
    benchmark::DoNotOptimize(T.data());
  }
  int changed = 0;
  for (Eigen::Index v = 0; v < n; ++v) changed += T[v] != T0[v];
  state.counters["vertices_moved"] = changed;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string michael =
      std::string(ISOSYM_SHARED_DIR) + "/data/tosca_r_bcicp/Dataset/TOSCA_Isometric/vtx_5k/michael0.off";
  if (!std::filesystem::exists(michael)) {
    std::fprintf(stderr, "../shared not found: the spectral benchmark needs michael0 (5k), skipped\n");
    return 0;
  }
  g_mesh = std::make_unique<TriMesh>(read_mesh(michael));
  for (double tolerance : {1e-10, 1e-8, 1e-6})
    for (double margin : {0.05, 0.1}) {
      char name[96];
      std::snprintf(name, sizeof name, "eigenbasis/michael0_5k/k200/tol%.0e/margin%.2f", tolerance, margin);
      benchmark::RegisterBenchmark(name, [tolerance, margin](benchmark::State& st) {
        BM_Eigenbasis(st, tolerance, margin);
      })->Iterations(1)->Repetitions(3)->ReportAggregatesOnly(true)->Unit(benchmark::kMillisecond)->UseRealTime();
    }
  benchmark::RegisterBenchmark("zoomout_refine/michael0_5k/reflection", BM_ZoomOutRefine)
      ->Repetitions(5)->ReportAggregatesOnly(true)->Unit(benchmark::kMillisecond)->UseRealTime();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  return 0;
}
