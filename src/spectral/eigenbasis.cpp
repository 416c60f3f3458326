// SPDX-License-Identifier: MPL-2.0
// First eigenpairs of the Laplace-Beltrami operator by Spectra in shift-invert mode.
#include "isosym/spectral.hpp"

#include <Eigen/SparseCholesky>
#include <Spectra/SymEigsShiftSolver.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

namespace isosym {
namespace {

// Spectra's operator for S = M^{-1/2} L M^{-1/2}: y = (S - σI)^{-1} x = M^{1/2} (L - σM)^{-1}
// M^{1/2} x, one sparse LDLᵀ solve per product. The factor is computed in set_shift (Spectra
// calls it once with the solver's σ).
class ShiftInvertOp {
 public:
  using Scalar = double;
  ShiftInvertOp(const Eigen::SparseMatrix<double>& L, const Eigen::VectorXd& mass)
      : L_(L), sqrt_mass_(mass.cwiseSqrt()), mass_(mass) {}
  Eigen::Index rows() const { return L_.rows(); }
  Eigen::Index cols() const { return L_.cols(); }
  void set_shift(double sigma) {
    Eigen::SparseMatrix<double> A = L_;
    for (Eigen::Index v = 0; v < A.rows(); ++v) A.coeffRef(v, v) -= sigma * mass_[v];
    ldlt_.compute(A);
    if (ldlt_.info() != Eigen::Success)
      throw SolverError("laplace_eigenbasis: the LDLT factorisation of L - sigma M failed");
  }
  void perform_op(const double* x_in, double* y_out) const {
    const Eigen::Map<const Eigen::VectorXd> x(x_in, rows());
    Eigen::Map<Eigen::VectorXd> y(y_out, rows());
    y = sqrt_mass_.cwiseProduct(ldlt_.solve(sqrt_mass_.cwiseProduct(x)));
  }

 private:
  const Eigen::SparseMatrix<double>& L_;
  Eigen::VectorXd sqrt_mass_, mass_;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt_;
};

}  // namespace

std::vector<Eigenspace> group_eigenspaces(const Eigen::VectorXd& eigenvalues, double tolerance) {
  std::vector<Eigenspace> spaces;
  const int K = static_cast<int>(eigenvalues.size());
  // The kernel (constants) is told apart by its eigenvalue being tiny against the next one.
  for (int i = 0; i < K;) {
    int j = i + 1;
    if (i > 0)
      while (j < K && eigenvalues[j] - eigenvalues[j - 1] <= tolerance * std::abs(eigenvalues[j]))
        ++j;
    Eigenspace s;
    s.first = i;
    s.size = j - i;
    s.eigenvalue = eigenvalues.segment(i, j - i).mean();
    spaces.push_back(s);
    i = j;
  }
  return spaces;
}

LaplaceEigenbasis laplace_eigenbasis(const Laplacian& lap, const EigenOptions& options) {
  const int n = static_cast<int>(lap.L.rows());
  const int K = options.count;
  if (K < 1 || K >= n)
    throw InvalidInput("laplace_eigenbasis: count " + std::to_string(K) +
                       " must be in [1, #V - 1] (#V = " + std::to_string(n) + ")");
  // σ: a small negative shift relative to the operator's scale mean(L_ii / M_ii) (about 1/h²
  // for edge length h), well below λ_1 of any reasonable mesh, so L - σM is positive definite.
  double scale = 0;
  for (int v = 0; v < n; ++v) scale += lap.L.coeff(v, v) / lap.mass[v];
  scale /= n;
  const double sigma = -1e-6 * scale;

  // A single-vector Krylov method sees an exactly repeated eigenvalue (a symmetric shape's
  // eigenspaces) only through rounding, and may declare convergence with a copy missing.
  // Asking for a margin of extra pairs beyond K (and keeping the K smallest) makes that
  // far less likely: the missing copy must then escape a much larger subspace.
  const int nev = std::min(n - 1, K + std::max(options.oversampling, int(options.oversampling_fraction * K)));
  ShiftInvertOp op(lap.L, lap.mass);
  // Krylov dimension 2 nev + 1, but at most nev + 100: beyond that the orthogonalisation
  // (n · ncv² per restart) costs more than the extra restarts save (250 pairs on 5k vertices:
  // 1.1 s instead of 1.45 s, same eigenvalues).
  const int ncv = std::min(n, std::max(std::min(2 * nev + 1, nev + 100), nev + 20));
  Spectra::SymEigsShiftSolver<ShiftInvertOp> solver(op, nev, ncv, sigma);
  solver.init();
  const int converged = static_cast<int>(solver.compute(Spectra::SortRule::LargestMagn,
                                                        options.max_iterations, options.tolerance,
                                                        Spectra::SortRule::SmallestAlge));
  if (solver.info() != Spectra::CompInfo::Successful || converged < K)
    throw SolverError("laplace_eigenbasis: Spectra did not converge (" + std::to_string(converged) +
                      " of " + std::to_string(nev) + " eigenpairs)");

  LaplaceEigenbasis out;
  out.converged = converged;
  out.eigenvalues = solver.eigenvalues();
  out.eigenvectors = solver.eigenvectors();
  // The K smallest, ascending.
  std::vector<int> order(out.eigenvalues.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return out.eigenvalues[a] < out.eigenvalues[b]; });
  order.resize(K);
  Eigen::VectorXd ev(K);
  Eigen::MatrixXd Phi(n, K);
  const Eigen::VectorXd inv_sqrt_mass = lap.mass.cwiseSqrt().cwiseInverse();
  for (int i = 0; i < K; ++i) {
    ev[i] = out.eigenvalues[order[i]];
    // ψ is Euclidean-orthonormal, so φ = M^{-1/2} ψ is M-orthonormal.
    Phi.col(i) = inv_sqrt_mass.cwiseProduct(out.eigenvectors.col(order[i]));
    Eigen::Index arg;
    Phi.col(i).cwiseAbs().maxCoeff(&arg);
    if (Phi(arg, i) < 0) Phi.col(i) = -Phi.col(i);
  }
  out.eigenvalues = ev;
  out.eigenvectors = std::move(Phi);
  out.mass = lap.mass;
  out.eigenspaces = group_eigenspaces(out.eigenvalues, options.multiplicity_tolerance);
  return out;
}

LaplaceEigenbasis laplace_eigenbasis(const TriMesh& mesh, const EigenOptions& options) {
  return laplace_eigenbasis(cotangent_laplacian(mesh, options.laplacian), options);
}

}  // namespace isosym
