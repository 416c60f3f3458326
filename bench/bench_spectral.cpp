// SPDX-License-Identifier: MPL-2.0
// The Laplace-Beltrami eigenbasis of the default pipeline's spectral polish (200 pairs on a 5k
// TOSCA mesh, computed beside the detection), at Spectra tolerances and Lanczos margins, in
// one run: time, and how far the eigenvalues and eigenspaces move against the default's.
// Run: ./build/bench_spectral
#include "isosym/baselines.hpp"
#include "isosym/io.hpp"
#include "isosym/spectral.hpp"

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
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  return 0;
}
