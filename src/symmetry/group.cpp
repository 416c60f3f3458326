// SPDX-License-Identifier: MPL-2.0
// Group classification from a composition table (paper Sec. 2.2-2.3, SPEC §5): pure
// combinatorics on at most a few dozen elements, so brute force is fine everywhere.
#include "isosym/group.hpp"

#include <algorithm>
#include <limits>
#include <map>
#include <numeric>
#include <string>
#include <vector>

#include "isosym/common.hpp"

namespace isosym {
namespace {

using Table = std::vector<std::vector<int>>;

// Smallest k >= 1 with g^k = e following the table (g^(k+1) = g^k ∘ g); 0 when a product is
// unknown or the powers do not return within N steps.
int element_order(const Table& c, int e, int g) {
  const int n = static_cast<int>(c.size());
  int x = g;
  for (int k = 1; k <= n; ++k) {
    if (x == e) return k;
    x = c[x][g];
    if (x < 0) return 0;
  }
  return 0;
}

// Closure of {e} ∪ gens under the table, sorted; empty when it meets an unknown product. Every
// pair is multiplied both ways once, when the later of its two elements is reached.
std::vector<int> closure(const Table& c, int e, const std::vector<int>& gens) {
  const int n = static_cast<int>(c.size());
  std::vector<char> in(n, 0);
  std::vector<int> members;
  auto add = [&](int x) {
    if (!in[x]) {
      in[x] = 1;
      members.push_back(x);
    }
  };
  add(e);
  for (int g : gens) add(g);
  for (size_t i = 0; i < members.size(); ++i) {
    const int x = members[i];
    for (size_t j = 0; j <= i; ++j) {
      const int y = members[j];
      const int a = c[x][y], b = c[y][x];
      if (a < 0 || b < 0) return {};
      add(a);
      add(b);
    }
  }
  std::sort(members.begin(), members.end());
  return members;
}

// Whether the table restricted to `S` (sorted, containing e) is a group: closed, e is a
// two-sided identity, every row and column a permutation of S, associative.
bool is_group_on(const Table& c, int e, const std::vector<int>& S) {
  const int n = static_cast<int>(c.size());
  std::vector<char> in(n, 0);
  for (int x : S) in[x] = 1;
  if (!in[e]) return false;
  std::vector<int> seen_row(n, -1), seen_col(n, -1);
  for (int a : S) {
    if (c[e][a] != a || c[a][e] != a) return false;
    for (int b : S) {
      const int ab = c[a][b], ba = c[b][a];
      if (ab < 0 || ba < 0 || !in[ab] || !in[ba]) return false;
      if (seen_row[ab] == a || seen_col[ba] == a) return false;  // a repeated entry
      seen_row[ab] = a;
      seen_col[ba] = a;
    }
  }
  for (int a : S)
    for (int b : S)
      for (int d : S)
        if (c[c[a][b]][d] != c[a][c[b][d]]) return false;
  return true;
}

// The table restricted to S, re-indexed 0..|S|-1 (S sorted and a group).
Table subtable(const Table& c, const std::vector<int>& S, int e, int& local_e) {
  std::vector<int> local(c.size(), -1);
  for (size_t i = 0; i < S.size(); ++i) local[S[i]] = static_cast<int>(i);
  Table t(S.size(), std::vector<int>(S.size()));
  for (size_t i = 0; i < S.size(); ++i)
    for (size_t j = 0; j < S.size(); ++j) t[i][j] = local[c[S[i]][S[j]]];
  local_e = local[e];
  return t;
}

std::vector<int> prime_factors(int m) {
  std::vector<int> p;
  for (int q = 2; q * q <= m; ++q)
    if (m % q == 0) {
      p.push_back(q);
      while (m % q == 0) m /= q;
    }
  if (m > 1) p.push_back(m);
  return p;
}

// Invariant factors d_1 | d_2 | ... of an abelian group from its element orders: for each prime
// p, the number of elements of order dividing p^k is p^(sum_i min(k, e_i)), which fixes the
// exponents e_i of the p-primary part. Empty if the counts are inconsistent.
std::vector<int> invariant_factors(const std::vector<int>& orders) {
  const int m = static_cast<int>(orders.size());
  std::vector<std::vector<int>> exps;  // per prime, exponents in decreasing order
  std::vector<int> primes = prime_factors(m);
  for (int p : primes) {
    int a = 0;
    for (int r = m; r % p == 0; r /= p) ++a;
    std::vector<int> at_least(a + 2, 0);  // at_least[k] = #{i : e_i >= k}
    int prev_log = 0, pk = 1;
    for (int k = 1; k <= a; ++k) {
      pk *= p;
      const int count = static_cast<int>(std::count_if(
          orders.begin(), orders.end(), [pk](int o) { return o > 0 && pk % o == 0; }));
      int log = 0, power = 1;
      while (power < count) power *= p, ++log;
      if (power != count) return {};
      at_least[k] = log - prev_log;
      prev_log = log;
    }
    if (prev_log != a) return {};
    std::vector<int> e;
    for (int k = a; k >= 1; --k)
      for (int i = 0; i < at_least[k] - at_least[k + 1]; ++i) e.push_back(k);
    exps.push_back(e);
  }
  size_t count = 0;
  for (const auto& e : exps) count = std::max(count, e.size());
  std::vector<int> factors(count, 1);
  for (size_t q = 0; q < primes.size(); ++q)
    for (size_t j = 0; j < exps[q].size(); ++j)
      for (int k = 0; k < exps[q][j]; ++k) factors[j] *= primes[q];
  std::sort(factors.begin(), factors.end());
  return factors;
}

// Powers of r (the cyclic subgroup <r>) as a membership mask.
std::vector<char> cyclic_mask(const Table& t, int e, int r) {
  std::vector<char> in(t.size(), 0);
  for (int x = r; !in[x]; x = t[x][r]) in[x] = 1;
  in[e] = 1;
  return in;
}

// Whether every element of `members` outside <r> is an involution.
bool outside_are_involutions(const std::vector<int>& members, const std::vector<char>& in_r,
                             const std::vector<int>& orders) {
  for (int x : members)
    if (!in_r[x] && orders[x] != 2) return false;
  return true;
}

// "C" + std::to_string(n) trips a GCC 12 -Wrestrict false positive at -O3; append instead.
std::string named(const char* prefix, int n, const char* suffix = "") {
  std::string s(prefix);
  s += std::to_string(n);
  s += suffix;
  return s;
}

struct Naming {
  std::string name;
  std::vector<std::string> aliases;
};

// Names a group given by a complete, valid table.
Naming name_group(const Table& t, int e) {
  const int m = static_cast<int>(t.size());
  if (m == 1) return {"C1", {}};
  std::vector<int> orders(m), all(m);
  for (int g = 0; g < m; ++g) orders[g] = element_order(t, e, g);
  std::iota(all.begin(), all.end(), 0);
  if (std::find(orders.begin(), orders.end(), m) != orders.end()) return {named("C", m), {}};
  bool abelian = true;
  for (int i = 0; i < m && abelian; ++i)
    for (int j = 0; j < i && abelian; ++j) abelian = t[i][j] == t[j][i];
  if (abelian) {
    const std::vector<int> f = invariant_factors(orders);
    if (f.empty()) return {named("G", m), {}};
    std::string name;
    for (int d : f) name += named(name.empty() ? "C" : "xC", d);
    if (f == std::vector<int>{2, 2}) return {name, {"D2"}};
    return {name, {}};
  }
  // Dihedral D_n: an element r of order n = m/2 and every element outside <r> an involution
  // (then s r s = r^-1 follows: s r is an involution too).
  if (m % 2 == 0 && m / 2 >= 3) {
    const int n = m / 2;
    for (int r = 0; r < m; ++r)
      if (orders[r] == n && outside_are_involutions(all, cyclic_mask(t, e, r), orders)) {
        Naming d{named("D", n), {}};
        // D_2k with k odd is D_k x C2 (the rotation by pi is central).
        if (n % 2 == 0 && (n / 2) % 2 == 1 && n / 2 >= 3)
          d.aliases.push_back(named("D", n / 2, "xC2"));
        return d;
      }
  }
  // D_n x C2: a central involution z and a dihedral subgroup H of order 2n = m/2 without z;
  // then H ∩ <z> = {e} and |H||<z>| = m, so G = H x <z>.
  if (m % 4 == 0 && m / 4 >= 3) {
    const int n = m / 4;
    std::vector<int> central;
    for (int z = 0; z < m; ++z) {
      if (orders[z] != 2) continue;
      bool is_central = true;
      for (int g = 0; g < m && is_central; ++g) is_central = t[z][g] == t[g][z];
      if (is_central) central.push_back(z);
    }
    if (!central.empty())
      for (int r = 0; r < m; ++r) {
        if (orders[r] != n) continue;
        const std::vector<char> in_r = cyclic_mask(t, e, r);
        for (int s = 0; s < m; ++s) {
          if (orders[s] != 2 || in_r[s]) continue;
          const std::vector<int> H = closure(t, e, {r, s});
          if (static_cast<int>(H.size()) != 2 * n || !outside_are_involutions(H, in_r, orders))
            continue;
          for (int z : central)
            if (!std::binary_search(H.begin(), H.end(), z)) return {named("D", n, "xC2"), {}};
        }
      }
  }
  // The polyhedral groups (a tetrahedron's, a cube's, an icosahedron's symmetries), each told
  // apart from the other groups of its order by how many elements have each order: A4 is the
  // only group of order 12 with 8 elements of order 3; of order 24 with 8 of order 3 only S4,
  // A4 x C2 and SL(2,3), with 9, 7 and 1 involutions; S4 x C2 the only group of order 48 with
  // 19 involutions and 8 elements of order 3; A5 the only group of order 60 with 24 of order 5;
  // A5 x C2 has 31 involutions where S5 has 25 and SL(2,5) 1. Aliases: the point groups.
  struct Polyhedral {
    int order;
    std::map<int, int> orders;  // element order -> how many
    const char* name;
    std::vector<std::string> aliases;
  };
  static const Polyhedral polyhedral[] = {
      {12, {{1, 1}, {2, 3}, {3, 8}}, "A4", {"T"}},
      {24, {{1, 1}, {2, 9}, {3, 8}, {4, 6}}, "S4", {"O", "Td"}},
      {24, {{1, 1}, {2, 7}, {3, 8}, {6, 8}}, "A4xC2", {"Th"}},
      {48, {{1, 1}, {2, 19}, {3, 8}, {4, 12}, {6, 8}}, "S4xC2", {"Oh"}},
      {60, {{1, 1}, {2, 15}, {3, 20}, {5, 24}}, "A5", {"I"}},
      {120, {{1, 1}, {2, 31}, {3, 20}, {5, 24}, {6, 20}, {10, 24}}, "A5xC2", {"Ih"}}};
  std::map<int, int> histogram;
  for (int o : orders) ++histogram[o];
  for (const Polyhedral& p : polyhedral)
    if (p.order == m && p.orders == histogram) return {p.name, p.aliases};
  return {named("G", m), {}};
}

// First subset of the smallest size (1, 2, 3; in index order) of S \ {e} that generates S;
// beyond three, the greedy set (each element not yet generated, in index order).
std::vector<int> minimal_generators(const Table& c, int e, const std::vector<int>& S) {
  std::vector<int> cand;
  for (int x : S)
    if (x != e) cand.push_back(x);
  if (cand.empty()) return {};
  const size_t target = S.size(), k = cand.size();
  auto generates = [&](const std::vector<int>& gens) {
    return closure(c, e, gens).size() == target;
  };
  for (size_t a = 0; a < k; ++a)
    if (generates({cand[a]})) return {cand[a]};
  for (size_t a = 0; a < k; ++a)
    for (size_t b = a + 1; b < k; ++b)
      if (generates({cand[a], cand[b]})) return {cand[a], cand[b]};
  for (size_t a = 0; a < k; ++a)
    for (size_t b = a + 1; b < k; ++b)
      for (size_t d = b + 1; d < k; ++d)
        if (generates({cand[a], cand[b], cand[d]})) return {cand[a], cand[b], cand[d]};
  std::vector<int> gens, current{e};
  for (int x : cand)
    if (!std::binary_search(current.begin(), current.end(), x)) {
      gens.push_back(x);
      current = closure(c, e, gens);
    }
  return gens;
}

// Largest subset found that is closed and a group: the closures of all subsets of up to three
// elements, then greedy growth by the element whose addition gives the largest closed group.
std::vector<int> largest_closed_group(const Table& c, int e) {
  const int n = static_cast<int>(c.size());
  std::vector<int> best{e};
  auto consider = [&](const std::vector<int>& gens) {
    const std::vector<int> S = closure(c, e, gens);
    if (S.size() > best.size() && is_group_on(c, e, S)) best = S;
  };
  for (int a = 0; a < n; ++a) {
    if (a == e) continue;
    consider({a});
    for (int b = a + 1; b < n; ++b) {
      if (b == e) continue;
      consider({a, b});
      for (int d = b + 1; d < n; ++d)
        if (d != e) consider({a, b, d});
    }
  }
  for (bool grown = true; grown;) {
    grown = false;
    std::vector<int> next = best;
    for (int g = 0; g < n; ++g) {
      if (std::binary_search(best.begin(), best.end(), g)) continue;
      std::vector<int> gens = best;
      gens.push_back(g);
      const std::vector<int> S = closure(c, e, gens);
      if (S.size() > next.size() && is_group_on(c, e, S)) next = S;
    }
    if (next.size() > best.size()) {
      best = next;
      grown = true;
    }
  }
  return best;
}

}  // namespace

GroupStructure classify_group(const std::vector<std::vector<int>>& cayley, int identity) {
  const int n = static_cast<int>(cayley.size());
  if (n == 0) throw InvalidInput("classify_group: empty composition table");
  if (identity < 0 || identity >= n)
    throw InvalidInput("classify_group: identity " + std::to_string(identity) +
                       " out of range [0, " + std::to_string(n) + ")");
  for (int i = 0; i < n; ++i) {
    if (static_cast<int>(cayley[i].size()) != n)
      throw InvalidInput("classify_group: row " + std::to_string(i) + " has " +
                         std::to_string(cayley[i].size()) + " entries, expected " +
                         std::to_string(n));
    for (int j = 0; j < n; ++j)
      if (cayley[i][j] < -1 || cayley[i][j] >= n)
        throw InvalidInput("classify_group: entry (" + std::to_string(i) + ", " +
                           std::to_string(j) + ") = " + std::to_string(cayley[i][j]) +
                           " out of range [-1, " + std::to_string(n) + ")");
  }
  const Table& c = cayley;
  GroupStructure g;
  g.order = n;
  g.cayley = cayley;
  g.closed = true;
  g.abelian = true;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      if (c[i][j] < 0) g.closed = false;
      if (c[i][j] >= 0 && c[j][i] >= 0 && c[i][j] != c[j][i]) g.abelian = false;
    }
  g.element_orders.resize(n);
  for (int x = 0; x < n; ++x) g.element_orders[x] = element_order(c, identity, x);
  // Two-sided inverse first; with unknown products a one-sided one is the best evidence.
  g.inverse.assign(n, -1);
  for (int x = 0; x < n; ++x) {
    for (int y = 0; y < n && g.inverse[x] < 0; ++y)
      if (c[x][y] == identity && c[y][x] == identity) g.inverse[x] = y;
    for (int y = 0; y < n && g.inverse[x] < 0; ++y)
      if (c[x][y] == identity || c[y][x] == identity) g.inverse[x] = y;
  }
  std::vector<int> all(n);
  std::iota(all.begin(), all.end(), 0);
  g.is_group = g.closed && is_group_on(c, identity, all);
  g.closed_subgroup = g.is_group ? all : largest_closed_group(c, identity);
  int local_e = 0;
  const Table sub = subtable(c, g.closed_subgroup, identity, local_e);
  const Naming naming = name_group(sub, local_e);
  g.closed_subgroup_name = naming.name;
  g.generators = minimal_generators(c, identity, g.closed_subgroup);
  if (g.is_group) {
    g.name = naming.name;
    g.aliases = naming.aliases;
  } else {
    g.name = g.closed ? "inconsistent" : "incomplete";
  }
  return g;
}

bool name_continuous_family(GroupStructure& group, int maps, int many, int max_finite_order) {
  int max_order = 0;
  bool undetermined = false;
  for (size_t k = 1; k < group.element_orders.size(); ++k) {
    max_order = std::max(max_order, group.element_orders[k]);
    undetermined |= group.element_orders[k] == 0;
  }
  if (max_order > max_finite_order || (maps >= many && (undetermined || !group.is_group))) {
    group.name = "continuous";
    return true;
  }
  return false;
}

std::vector<std::vector<int>> cayley_from_residuals(const CompositionResiduals& residual, double tolerance,
                                                    const std::vector<int>& members) {
  const size_t n = residual.size();
  for (const auto& row : residual) {
    bool square = row.size() == n;
    for (const auto& r : row) square &= r.size() == n;
    if (!square)
      throw InvalidInput("cayley_from_residuals: residuals are not " + std::to_string(n) + " by " +
                         std::to_string(n) + " by " + std::to_string(n));
  }
  for (int m : members)
    if (m < 0 || static_cast<size_t>(m) >= n)
      throw InvalidInput("cayley_from_residuals: member " + std::to_string(m) + " out of range [0, " +
                         std::to_string(n) + ")");
  std::vector<int> S = members;
  if (S.empty()) {
    S.resize(n);
    std::iota(S.begin(), S.end(), 0);
  }
  Table t(S.size(), std::vector<int>(S.size(), -1));
  for (size_t i = 0; i < S.size(); ++i)
    for (size_t j = 0; j < S.size(); ++j) {
      const std::vector<double>& r = residual[S[i]][S[j]];
      double best = std::numeric_limits<double>::infinity();
      for (size_t k = 0; k < S.size(); ++k)
        if (r[S[k]] < best) {
          best = r[S[k]];
          t[i][j] = static_cast<int>(k);
        }
      if (!(best <= tolerance)) t[i][j] = -1;
    }
  return t;
}

ConsistentGroup most_consistent_group(const CompositionResiduals& residual, const std::vector<double>& cost,
                                      int identity, double same, double tolerance, int max_exhaustive) {
  const int n = static_cast<int>(residual.size());
  if (static_cast<int>(cost.size()) != n)
    throw InvalidInput("most_consistent_group: " + std::to_string(cost.size()) + " costs for " + std::to_string(n) +
                       " maps");
  if (identity < 0 || identity >= n)
    throw InvalidInput("most_consistent_group: identity " + std::to_string(identity) + " out of range [0, " +
                       std::to_string(n) + ")");
  for (const auto& row : residual) {
    bool square = static_cast<int>(row.size()) == n;
    for (const auto& r : row) square &= static_cast<int>(r.size()) == n;
    if (!square)
      throw InvalidInput("most_consistent_group: residuals are not " + std::to_string(n) + " by " +
                         std::to_string(n) + " by " + std::to_string(n));
  }
  ConsistentGroup best;
  best.members.resize(n);
  std::iota(best.members.begin(), best.members.end(), 0);
  if (n > max_exhaustive) return best;
  std::vector<int> others;
  for (int x = 0; x < n; ++x)
    if (x != identity) others.push_back(x);
  best = {{identity}, 0, 1};
  double best_cost = cost[identity];
  for (unsigned mask = 1; mask < (1u << others.size()); ++mask) {
    std::vector<int> S{identity};
    for (size_t b = 0; b < others.size(); ++b)
      if (mask & (1u << b)) S.push_back(others[b]);
    if (S.size() < best.members.size()) continue;
    std::sort(S.begin(), S.end());
    const Table t = cayley_from_residuals(residual, tolerance, S);
    const int local_e = static_cast<int>(std::find(S.begin(), S.end(), identity) - S.begin());
    std::vector<int> local(S.size());
    std::iota(local.begin(), local.end(), 0);
    bool complete = true;
    for (const auto& row : t)
      for (int k : row) complete &= k >= 0;
    if (!complete || !is_group_on(t, local_e, local)) continue;
    double worst = 0, total = 0;
    for (size_t i = 0; i < S.size(); ++i)
      for (size_t j = 0; j < S.size(); ++j) worst = std::max(worst, residual[S[i]][S[j]][S[t[i][j]]]);
    for (int x : S) total += cost[x];
    const bool exact = worst <= same;
    if (S.size() > best.members.size()) best.exact_sets = 0;
    const bool best_exact = S.size() == best.members.size() && best.worst_residual <= same;
    best.exact_sets += exact;
    const bool better = S.size() > best.members.size() || (exact && !best_exact) ||
                        (exact && best_exact && total < best_cost) ||
                        (!exact && !best_exact && worst < best.worst_residual);
    if (better) {
      best.members = S;
      best.worst_residual = worst;
      best_cost = total;
    }
  }
  return best;
}

}  // namespace isosym
