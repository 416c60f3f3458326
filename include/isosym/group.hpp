// SPDX-License-Identifier: MPL-2.0
// Symmetry classification (paper Sec. 2.2-2.3): from the composition table of detected maps to
// element orders, inverses, a group name and a minimal generating set.
#pragma once

#include <string>
#include <vector>

namespace isosym {

struct GroupStructure {
  /// "C1", "C2", "C5", "D4" (order 8), "D5", "C2xC2", "C2xC4", "D4xC2", ... ; "continuous" for
  /// a one-parameter family (set by the caller); "incomplete" when the table is not closed.
  std::string name = "C1";
  int order = 1;
  /// cayley[i][j] = k with g_k = g_i ∘ g_j (apply g_j first), or -1 when no detected map matches.
  std::vector<std::vector<int>> cayley;
  std::vector<int> element_orders;  ///< order of each element (0 if undetermined)
  std::vector<int> inverse;         ///< index of each element's inverse (-1 if none)
  std::vector<int> generators;      ///< a minimal generating set (indices), empty for C1
  bool closed = true;               ///< every product is in the set
  bool abelian = true;              ///< g_i ∘ g_j = g_j ∘ g_i wherever both are known
  /// The table is closed and a group (identity, Latin square, associative). A closed table
  /// that fails this is named "inconsistent" (e.g. two compositions matched to one map).
  bool is_group = true;
  /// Other common names of the same group: "D2" for "C2xC2", "D<m>xC2" for "D<2m>" with m odd.
  std::vector<std::string> aliases;
  /// The largest subset found that is closed under the table and a group (sorted indices):
  /// every element when is_group; `generators` then generate it. Found from the closures of
  /// all subsets of up to three elements, grown greedily, so it is exact for N <= ~40 except
  /// in contrived cases.
  std::vector<int> closed_subgroup;
  std::string closed_subgroup_name = "C1";  ///< classification of closed_subgroup
};

/// Classifies the (possibly incomplete) composition table of a set of maps.
/// Names: "C1"; "C<n>" (an element of order N); "D<n>" (order 2n, n >= 3, an element r of order
/// n and every element outside <r> an involution); abelian non-cyclic groups by invariant factors
/// ("C2xC2", "C2xC4", "C2xC2xC2"); "D<n>xC2" (n even; for odd n it is D<2n>); otherwise "G<N>".
/// Generators: the first subset, in index order, of the smallest size (1, 2, then 3) that
/// generates the group (or the largest closed subgroup); greedy beyond three.
/// \param[in] cayley    N by N table as in GroupStructure::cayley (-1 = no match)
/// \param[in] identity  index of the identity element
/// \pre cayley is square, entries in [-1, N)
/// \throws InvalidInput when the table is empty or not square, an entry or `identity` is out
///   of range.
GroupStructure classify_group(const std::vector<std::vector<int>>& cayley, int identity = 0);

/// Renames `group` "continuous" when its maps look like samples of a one-parameter family
/// (torus, knot): an element of order above `max_finite_order`, or at least `many` maps whose
/// table has an element of undetermined order or is no group. Finite intrinsic groups of the
/// shapes we know (D8 for an octopus) stay well below both. Returns whether it renamed.
bool name_continuous_family(GroupStructure& group, int maps, int many, int max_finite_order);

/// residual[a][b][k]: how far the composition g_a ∘ g_b lies from map g_k (any distance, e.g.
/// the mean d_Π at the samples). N by N by N.
using CompositionResiduals = std::vector<std::vector<std::vector<double>>>;

/// The Cayley table of the maps in `members` (sorted indices; empty = all): each product of two
/// members matched to the nearest member, -1 when that lies farther than `tolerance`. Indexed
/// like `members` (entry values are positions in it).
/// \throws InvalidInput when `residual` is not N by N by N or a member is out of range.
std::vector<std::vector<int>> cayley_from_residuals(const CompositionResiduals& residual, double tolerance,
                                                    const std::vector<int>& members = {});

/// What most_consistent_group chose: the members (sorted indices), the farthest any of their
/// products lies from its match, and how many subsets of that size form a group whose every
/// product lies within `same` of its match (0: none does; 1: the products single the set out).
struct ConsistentGroup {
  std::vector<int> members;
  double worst_residual = 0;
  int exact_sets = 0;
};

/// The subset of maps, `identity` included, whose table (cayley_from_residuals restricted to
/// it, within `tolerance`) is a group: the largest such. Among those of that size, first the
/// ones whose every product lies within `same` of its match (the same map, as δ says in the
/// detection), of them the least total `cost` (the maps' distortions); if none, the one whose
/// worst product lies nearest its match. A set with two maps of one symmetry (each product near
/// both) is no group; this keeps the representatives the products agree with. All maps when
/// N > `max_exhaustive` (2^(N-1) subsets are tried).
/// \throws InvalidInput when `residual` is not N by N by N, `cost` not of size N or `identity`
///   out of range.
ConsistentGroup most_consistent_group(const CompositionResiduals& residual, const std::vector<double>& cost,
                                      int identity, double same, double tolerance, int max_exhaustive = 13);

}  // namespace isosym
