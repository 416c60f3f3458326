// SPDX-License-Identifier: MPL-2.0
// Laplace-Beltrami operator (cotangent stiffness, lumped mass) and its first eigenpairs, the
// spectral basis of the Ovsjanikov 2008 and functional-map (ZoomOut) baselines (SPEC §8).
#pragma once

#include "isosym/common.hpp"
#include "isosym/mesh.hpp"

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <vector>

namespace isosym {

struct LaplacianOptions {
  /// Intrinsic mollification (Sharp & Crane 2020, "A Laplacian for nonmanifold triangle
  /// meshes", Sec. 4.5): every edge length grows by the same ε, the least that gives each
  /// triangle the margin δ in the triangle inequality, before cotangents are taken from the
  /// edge lengths. On a good mesh ε = 0 (the plain cotangent Laplacian); on needles and caps
  /// it keeps the weights finite. This is the robust variant (no intrinsic Delaunay flips).
  bool mollify = true;
  double mollify_factor = 1e-5;  ///< δ as a fraction of the mean edge length
};

/// The discrete Laplace-Beltrami operator as the pair (L, M) of the generalised problem
/// L φ = λ M φ.
struct Laplacian {
  /// #V by #V cotangent stiffness: L_ij = -(cot α_ij + cot β_ij) / 2 for an edge ij, L_ii =
  /// -Σ_j L_ij. Symmetric positive semi-definite, constants in its kernel.
  Eigen::SparseMatrix<double> L;
  Eigen::VectorXd mass;        ///< #V lumped mass: a third of the area of each incident face
  double mollify_epsilon = 0;  ///< ε added to every edge length (absolute units; 0 if none)
};

/// Cotangent Laplacian from the (optionally mollified) intrinsic edge lengths.
/// \throws InvalidInput for an empty mesh.
Laplacian cotangent_laplacian(const TriMesh& mesh, const LaplacianOptions& options = {});

/// A run of consecutive eigenvalues that agree to the multiplicity tolerance.
struct Eigenspace {
  int first = 0;        ///< index of its first eigenpair
  int size = 1;         ///< multiplicity
  double eigenvalue = 0;  ///< mean of its eigenvalues
};

struct EigenOptions {
  int count = 50;                  ///< K eigenpairs, the constant one (λ_0 ≈ 0) included
  double tolerance = 1e-10;        ///< Spectra's relative convergence tolerance
  int max_iterations = 1000;       ///< restarts of the Lanczos iteration
  /// Extra eigenpairs computed beyond count (at least this many, and count/4), so that no
  /// copy of a repeated eigenvalue is missed (Lanczos finds copies only through rounding).
  int oversampling = 10;
  double oversampling_fraction = 0.25;  ///< ... and at least this fraction of count
  /// Consecutive eigenvalues λ_i <= λ_j form one eigenspace when (λ_j - λ_i) <= tolerance ×
  /// λ_j (a relative gap: eigenvalues scale with 1/area). The constant eigenfunction is
  /// always alone.
  double multiplicity_tolerance = 1e-2;
  LaplacianOptions laplacian;
};

/// First K eigenpairs of L φ = λ M φ in ascending order.
struct LaplaceEigenbasis {
  Eigen::VectorXd eigenvalues;    ///< K, ascending; eigenvalues[0] ≈ 0
  /// #V by K, M-orthonormal: Φᵀ M Φ = I. Each column's sign is fixed so its entry of largest
  /// magnitude is positive (deterministic; symmetry methods must not rely on it).
  Eigen::MatrixXd eigenvectors;
  Eigen::VectorXd mass;           ///< the lumped mass used (#V)
  std::vector<Eigenspace> eigenspaces;  ///< the K pairs grouped by multiplicity
  int converged = 0;              ///< eigenpairs Spectra reported as converged
};

/// The spectral decomposition by Spectra in shift-invert mode: the symmetric standard problem
/// M^{-1/2} L M^{-1/2} ψ = λ ψ (exact for a lumped M), with (L - σM) factored once by Eigen's
/// sparse LDLᵀ for a small negative shift σ (so the factor exists despite the kernel of L),
/// then φ = M^{-1/2} ψ.
/// \throws InvalidInput when count < 1 or count >= #V; SolverError when the factorisation or
///   the iteration fails.
LaplaceEigenbasis laplace_eigenbasis(const Laplacian& laplacian, const EigenOptions& options = {});
LaplaceEigenbasis laplace_eigenbasis(const TriMesh& mesh, const EigenOptions& options = {});

/// Groups ascending eigenvalues into eigenspaces (see EigenOptions::multiplicity_tolerance).
std::vector<Eigenspace> group_eigenspaces(const Eigen::VectorXd& eigenvalues, double tolerance);

}  // namespace isosym
