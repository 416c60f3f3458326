// SPDX-License-Identifier: MPL-2.0
// Group classification on Cayley tables of explicit permutation groups, elements shuffled.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <numeric>
#include <random>
#include <vector>

#include "isosym/common.hpp"
#include "isosym/group.hpp"

using namespace isosym;

namespace {

using Perm = std::vector<int>;

// (a ∘ b)(x) = a(b(x)): apply b first, as in GroupStructure::cayley.
Perm compose(const Perm& a, const Perm& b) {
  Perm c(b.size());
  for (size_t x = 0; x < b.size(); ++x) c[x] = a[b[x]];
  return c;
}

Perm cycle(int points, std::vector<int> cyc) {
  Perm p(points);
  std::iota(p.begin(), p.end(), 0);
  for (size_t i = 0; i < cyc.size(); ++i) p[cyc[i]] = cyc[(i + 1) % cyc.size()];
  return p;
}

Perm product(const std::vector<Perm>& ps) {
  Perm r = ps.front();
  for (size_t i = 1; i < ps.size(); ++i) r = compose(r, ps[i]);
  return r;
}

struct TestGroup {
  std::vector<Perm> elements;  // shuffled
  std::vector<std::vector<int>> cayley;
  int identity = 0;
  int index(const Perm& p) const {
    return static_cast<int>(std::find(elements.begin(), elements.end(), p) - elements.begin());
  }
};

// Generates the group by closure, shuffles its elements with `seed`, builds the table.
TestGroup make_group(int points, const std::vector<Perm>& generators, unsigned seed = 7) {
  Perm id(points);
  std::iota(id.begin(), id.end(), 0);
  std::vector<Perm> el{id};
  for (size_t i = 0; i < el.size(); ++i)
    for (const Perm& g : generators) {
      const Perm p = compose(el[i], g);
      if (std::find(el.begin(), el.end(), p) == el.end()) el.push_back(p);
    }
  std::mt19937 rng(seed);
  std::shuffle(el.begin(), el.end(), rng);
  TestGroup t;
  t.elements = el;
  const int n = static_cast<int>(el.size());
  t.cayley.assign(n, std::vector<int>(n));
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) t.cayley[i][j] = t.index(compose(el[i], el[j]));
  t.identity = t.index(id);
  return t;
}

// C_n as the rotation (0 1 ... n-1) of n points.
TestGroup cyclic(int n) {
  std::vector<int> all(n);
  std::iota(all.begin(), all.end(), 0);
  return make_group(n, {cycle(n, all)});
}

// D_n acting on the n corners of a regular polygon: rotation and the reflection x -> -x.
TestGroup dihedral(int n, int extra_points = 0, std::vector<Perm> extra = {}, unsigned seed = 7) {
  const int points = n + extra_points;
  Perm r(points), s(points);
  std::iota(r.begin(), r.end(), 0);
  std::iota(s.begin(), s.end(), 0);
  for (int x = 0; x < n; ++x) {
    r[x] = (x + 1) % n;
    s[x] = (n - x) % n;
  }
  std::vector<Perm> gens{r, s};
  for (auto& p : extra) gens.push_back(p);
  return make_group(points, gens, seed);
}

std::map<int, int> order_histogram(const GroupStructure& g) {
  std::map<int, int> h;
  for (int o : g.element_orders) ++h[o];
  return h;
}

// Properties every complete classification must have.
void expect_consistent(const TestGroup& t, const GroupStructure& g) {
  const int n = static_cast<int>(t.elements.size());
  ASSERT_EQ(g.order, n);
  EXPECT_TRUE(g.closed);
  EXPECT_TRUE(g.is_group);
  EXPECT_EQ(static_cast<int>(g.closed_subgroup.size()), n);
  EXPECT_EQ(g.closed_subgroup_name, g.name);
  for (int i = 0; i < n; ++i) {
    ASSERT_GE(g.inverse[i], 0);
    EXPECT_EQ(t.cayley[i][g.inverse[i]], t.identity);
    // The order from the table equals the order of the permutation.
    Perm p = t.elements[i];
    int k = 1;
    while (p != t.elements[t.identity]) p = compose(p, t.elements[i]), ++k;
    EXPECT_EQ(g.element_orders[i], k) << "element " << i;
  }
  for (int x : g.generators) EXPECT_NE(x, t.identity);
}

GroupStructure classify(const TestGroup& t) {
  GroupStructure g = classify_group(t.cayley, t.identity);
  expect_consistent(t, g);
  return g;
}

}  // namespace

TEST(GroupNames, CyclicGroups) {
  for (int n : {1, 2, 3, 5, 8}) {
    const GroupStructure g = classify(cyclic(n));
    // "C" + std::to_string(n) trips GCC 12's -Wrestrict false positive at -O3; append instead.
    EXPECT_EQ(g.name, std::string("C").append(std::to_string(n)));
    EXPECT_TRUE(g.abelian);
    EXPECT_EQ(g.generators.size(), n == 1 ? 0u : 1u);
    if (n > 1) {
      EXPECT_EQ(g.element_orders[g.generators[0]], n);
    }
  }
}

TEST(GroupNames, DihedralGroups) {
  for (int n : {3, 4, 5, 8}) {
    const GroupStructure g = classify(dihedral(n));
    EXPECT_EQ(g.name, std::string("D").append(std::to_string(n)));
    EXPECT_FALSE(g.abelian);
    EXPECT_EQ(g.generators.size(), 2u);
  }
}

TEST(GroupOrders, D5HasFiveInvolutionsAndFourRotations) {
  const GroupStructure g = classify(dihedral(5));
  const std::map<int, int> expected{{1, 1}, {2, 5}, {5, 4}};
  EXPECT_EQ(order_histogram(g), expected);
}

TEST(GroupNames, AbelianProductsInInvariantFactorForm) {
  const GroupStructure v4 = classify(make_group(4, {cycle(4, {0, 1}), cycle(4, {2, 3})}));
  EXPECT_EQ(v4.name, "C2xC2");
  EXPECT_EQ(v4.aliases, std::vector<std::string>{"D2"});
  EXPECT_TRUE(v4.abelian);
  EXPECT_EQ(v4.generators.size(), 2u);
  EXPECT_EQ(order_histogram(v4), (std::map<int, int>{{1, 1}, {2, 3}}));

  const GroupStructure c2c4 = classify(make_group(6, {cycle(6, {0, 1}), cycle(6, {2, 3, 4, 5})}));
  EXPECT_EQ(c2c4.name, "C2xC4");
  EXPECT_EQ(c2c4.generators.size(), 2u);

  const GroupStructure c2c2c2 =
      classify(make_group(6, {cycle(6, {0, 1}), cycle(6, {2, 3}), cycle(6, {4, 5})}));
  EXPECT_EQ(c2c2c2.name, "C2xC2xC2");
  EXPECT_EQ(c2c2c2.generators.size(), 3u);
  EXPECT_EQ(order_histogram(c2c2c2), (std::map<int, int>{{1, 1}, {2, 7}}));

  // C2 x C3 is cyclic; C2 x C6 and C3 x C3 are not.
  EXPECT_EQ(classify(make_group(5, {cycle(5, {0, 1}), cycle(5, {2, 3, 4})})).name, "C6");
  EXPECT_EQ(classify(make_group(8, {cycle(8, {0, 1}), cycle(8, {2, 3}), cycle(8, {4, 5, 6})})).name,
            "C2xC6");
  EXPECT_EQ(classify(make_group(6, {cycle(6, {0, 1, 2}), cycle(6, {3, 4, 5})})).name, "C3xC3");
}

TEST(GroupNames, DihedralTimesC2) {
  // D4 on corners 0..3 times a swap of two extra points (e.g. the two faces of a square plate).
  const GroupStructure d4c2 = classify(dihedral(4, 2, {cycle(6, {4, 5})}));
  EXPECT_EQ(d4c2.name, "D4xC2");
  EXPECT_FALSE(d4c2.abelian);
  EXPECT_EQ(d4c2.order, 16);
  // D5 x C2 is isomorphic to D10: named by the canonical form, the product as an alias.
  const GroupStructure d5c2 = classify(dihedral(5, 2, {cycle(7, {5, 6})}));
  EXPECT_EQ(d5c2.name, "D10");
  EXPECT_EQ(d5c2.aliases, std::vector<std::string>{"D5xC2"});
  // D3 x C2 = D6 likewise.
  EXPECT_EQ(classify(dihedral(3, 2, {cycle(5, {3, 4})})).name, "D6");
}

TEST(GroupNames, PolyhedralGroups) {
  // A tetrahedron's turns (A4), its turns and mirrors or a cube's turns (S4), a cube's turns
  // and mirrors (S4 x C2), an icosahedron's turns (A5) and turns and mirrors (A5 x C2); the
  // products as permutations with a swap of two extra points.
  const Perm c3 = cycle(4, {0, 1, 2}), v = compose(cycle(4, {0, 1}), cycle(4, {2, 3}));
  const GroupStructure a4 = classify(make_group(4, {c3, v}));
  EXPECT_EQ(a4.name, "A4");
  EXPECT_EQ(a4.aliases, std::vector<std::string>{"T"});
  const GroupStructure s4 = classify(make_group(4, {cycle(4, {0, 1, 2, 3}), cycle(4, {0, 1})}));
  EXPECT_EQ(s4.name, "S4");
  EXPECT_EQ(s4.generators.size(), 2u);
  EXPECT_EQ(order_histogram(s4), (std::map<int, int>{{1, 1}, {2, 9}, {3, 8}, {4, 6}}));
  const Perm swap6 = cycle(6, {4, 5});
  EXPECT_EQ(classify(make_group(6, {cycle(6, {0, 1, 2}), compose(cycle(6, {0, 1}), cycle(6, {2, 3})), swap6})).name,
            "A4xC2");
  const GroupStructure oh = classify(make_group(6, {cycle(6, {0, 1, 2, 3}), cycle(6, {0, 1}), swap6}));
  EXPECT_EQ(oh.name, "S4xC2");
  EXPECT_EQ(oh.order, 48);
  const GroupStructure a5 = classify(make_group(5, {cycle(5, {0, 1, 2, 3, 4}), cycle(5, {0, 1, 2})}));
  EXPECT_EQ(a5.name, "A5");
  EXPECT_EQ(a5.order, 60);
  const GroupStructure ih =
      classify(make_group(7, {cycle(7, {0, 1, 2, 3, 4}), cycle(7, {0, 1, 2}), cycle(7, {5, 6})}));
  EXPECT_EQ(ih.name, "A5xC2");
  EXPECT_EQ(ih.aliases, std::vector<std::string>{"Ih"});
  // S5 has the order of A5 x C2, but 25 involutions and elements of order 4: no such name.
  const GroupStructure s5 = classify(make_group(5, {cycle(5, {0, 1, 2, 3, 4}), cycle(5, {0, 1})}));
  EXPECT_EQ(s5.order, 120);
  EXPECT_EQ(s5.name, "G120");
}

TEST(GroupNames, OtherGroupsFallBackToTheirOrder) {
  // The quaternion group has the order and non-commutativity of D4 but one involution only:
  // names must not be looked up by order. Q8 as permutations of its own 8 elements (regular
  // action): i = (0 2 1 3)(4 6 5 7), j = (0 4 1 5)(2 7 3 6) on {1, -1, i, -i, j, -j, k, -k}.
  const Perm qi = compose(cycle(8, {0, 2, 1, 3}), cycle(8, {4, 6, 5, 7}));
  const Perm qj = compose(cycle(8, {0, 4, 1, 5}), cycle(8, {2, 7, 3, 6}));
  const TestGroup q8 = make_group(8, {qi, qj});
  ASSERT_EQ(q8.elements.size(), 8u);
  const GroupStructure g = classify(q8);
  EXPECT_EQ(order_histogram(g), (std::map<int, int>{{1, 1}, {2, 1}, {4, 6}}));
  EXPECT_EQ(g.name, "G8");
}

TEST(GroupNames, ShuffleDoesNotChangeTheName) {
  for (unsigned seed : {1u, 2u, 3u, 4u}) {
    Perm r = cycle(6, {0, 1, 2, 3});
    EXPECT_EQ(classify(make_group(6, {r, cycle(6, {4, 5})}, seed)).name, "C2xC4");
    EXPECT_EQ(classify(dihedral(8, 0, {}, seed)).name, "D8");
  }
}

TEST(GroupGenerators, FirstMinimalSubsetInIndexOrder) {
  const TestGroup t = dihedral(4);
  const GroupStructure g = classify(t);
  ASSERT_EQ(g.generators.size(), 2u);
  EXPECT_LT(g.generators[0], g.generators[1]);
  // No single element generates D4, and no earlier pair does.
  for (int a = 0; a < 8; ++a)
    for (int b = a + 1; b < 8; ++b) {
      if (a == t.identity || b == t.identity) continue;
      if (std::make_pair(a, b) >= std::make_pair(g.generators[0], g.generators[1])) break;
      std::vector<Perm> el{t.elements[t.identity]};
      for (size_t i = 0; i < el.size(); ++i)
        for (int x : {a, b}) {
          const Perm p = compose(el[i], t.elements[x]);
          if (std::find(el.begin(), el.end(), p) == el.end()) el.push_back(p);
        }
      EXPECT_LT(el.size(), 8u) << a << " " << b;
    }
}

TEST(GroupIncomplete, MissingElementGivesLargestClosedSubgroup) {
  // D4 with the rotation by 270 degrees not detected: 7 maps, products equal to r^3 unknown.
  const TestGroup t = dihedral(4);
  const Perm r = cycle(4, {0, 1, 2, 3});
  const int r1 = t.index(r), r2 = t.index(compose(r, r)), r3 = t.index(product({r, r, r}));
  std::vector<int> keep;
  for (int i = 0; i < 8; ++i)
    if (i != r3) keep.push_back(i);
  std::vector<int> local(8, -1);
  for (size_t i = 0; i < keep.size(); ++i) local[keep[i]] = static_cast<int>(i);
  std::vector<std::vector<int>> table(7, std::vector<int>(7));
  for (int i = 0; i < 7; ++i)
    for (int j = 0; j < 7; ++j) table[i][j] = local[t.cayley[keep[i]][keep[j]]];
  const int e = local[t.identity];
  const GroupStructure g = classify_group(table, e);
  EXPECT_EQ(g.name, "incomplete");
  EXPECT_FALSE(g.closed);
  EXPECT_FALSE(g.is_group);
  EXPECT_EQ(g.order, 7);
  // r: r, r^2, then r^3 is unknown -> order undetermined and no inverse (r^-1 = r^3).
  EXPECT_EQ(g.element_orders[local[r1]], 0);
  EXPECT_EQ(g.inverse[local[r1]], -1);
  EXPECT_EQ(g.element_orders[local[r2]], 2);
  EXPECT_EQ(g.inverse[local[r2]], local[r2]);
  // Reflections keep order 2 and are their own inverses.
  for (int i = 0; i < 7; ++i)
    if (i != local[r1] && i != local[r2] && i != e) {
      EXPECT_EQ(g.element_orders[i], 2);
      EXPECT_EQ(g.inverse[i], i);
    }
  // Largest closed subsets: the two Klein four-groups {e, r^2, s, s r^2}; C4 lost r^3.
  EXPECT_EQ(g.closed_subgroup.size(), 4u);
  EXPECT_EQ(g.closed_subgroup_name, "C2xC2");
  EXPECT_TRUE(std::binary_search(g.closed_subgroup.begin(), g.closed_subgroup.end(), local[r2]));
  EXPECT_EQ(g.generators.size(), 2u);
  EXPECT_FALSE(g.abelian);  // r s != s r where both are known
}

TEST(GroupIncomplete, InconsistentClosedTable) {
  // Closed, but two products matched to the same map: not a Latin square.
  const TestGroup c3 = cyclic(3);
  std::vector<std::vector<int>> table = c3.cayley;
  const int a = (c3.identity + 1) % 3;
  table[a][a] = a;  // a ∘ a = a, but a is not the identity
  const GroupStructure g = classify_group(table, c3.identity);
  EXPECT_TRUE(g.closed);
  EXPECT_FALSE(g.is_group);
  EXPECT_EQ(g.name, "inconsistent");
  EXPECT_GE(g.closed_subgroup.size(), 1u);
}

TEST(GroupInput, RejectsMalformedTables) {
  EXPECT_THROW(classify_group({}, 0), InvalidInput);
  EXPECT_THROW(classify_group({{0, 1}, {1}}, 0), InvalidInput);
  EXPECT_THROW(classify_group({{0, 2}, {1, 0}}, 0), InvalidInput);
  EXPECT_THROW(classify_group({{0, 1}, {1, 0}}, 2), InvalidInput);
  const GroupStructure c1 = classify_group({{0}}, 0);
  EXPECT_EQ(c1.name, "C1");
  EXPECT_TRUE(c1.generators.empty());
}

namespace {

// residual[a][b][k]: the fraction of points where maps[a] ∘ maps[b] and maps[k] differ.
CompositionResiduals permutation_residuals(const std::vector<Perm>& maps) {
  const size_t n = maps.size();
  CompositionResiduals r(n, std::vector<std::vector<double>>(n, std::vector<double>(n)));
  for (size_t a = 0; a < n; ++a)
    for (size_t b = 0; b < n; ++b) {
      const Perm ab = compose(maps[a], maps[b]);
      for (size_t k = 0; k < n; ++k) {
        int differ = 0;
        for (size_t x = 0; x < ab.size(); ++x) differ += ab[x] != maps[k][x];
        r[a][b][k] = double(differ) / double(ab.size());
      }
    }
  return r;
}

}  // namespace

// C2xC2 on the corners of a rectangle (points 0-3, eight idle points 4-11), plus a second map of
// the half turn that also turns three idle points: it is within the tolerance of the half turn,
// so the five maps' table is closed but no group. The four exact maps are the group kept, in
// whichever order the maps come and even when the twisted map is the cheaper; a true group is
// kept whole.
TEST(GroupConsistency, KeepsTheRepresentativesTheProductsAgreeWith) {
  const int points = 12;
  const Perm e = cycle(points, {});
  const Perm a = product({cycle(points, {0, 1}), cycle(points, {2, 3})});
  const Perm b = product({cycle(points, {0, 2}), cycle(points, {1, 3})});
  const Perm ab = compose(a, b);
  const Perm twisted = compose(ab, cycle(points, {4, 5, 6}));
  const double same = 0.1, tolerance = 0.3;
  for (bool twisted_first : {true, false}) {
    std::vector<Perm> maps{e, a, b};
    if (twisted_first) maps.push_back(twisted);
    maps.push_back(ab);
    if (!twisted_first) maps.push_back(twisted);
    const int twisted_at = twisted_first ? 3 : 4;
    std::vector<double> cost(5, 1.0);
    cost[0] = 0;
    cost[twisted_at] = 0.5;
    const CompositionResiduals r = permutation_residuals(maps);
    const GroupStructure all = classify_group(cayley_from_residuals(r, tolerance), 0);
    EXPECT_EQ(all.name, "inconsistent");
    const ConsistentGroup g = most_consistent_group(r, cost, 0, same, tolerance);
    const std::vector<int>& keep = g.members;
    ASSERT_EQ(keep.size(), 4u);
    EXPECT_EQ(g.exact_sets, 1);  // {e, a, b, twisted} is a group too, but a ∘ b lands 0.25 off
    EXPECT_DOUBLE_EQ(g.worst_residual, 0);
    EXPECT_FALSE(std::binary_search(keep.begin(), keep.end(), twisted_at));
    const GroupStructure kept = classify_group(cayley_from_residuals(r, tolerance, keep), 0);
    EXPECT_EQ(kept.name, "C2xC2");
    EXPECT_TRUE(kept.is_group);
  }
  const std::vector<double> no_cost(4, 0.0);
  // Without the exact half turn, the twisted one is the half turn the other two compose to.
  const CompositionResiduals r3 = permutation_residuals({e, a, b, twisted});
  const ConsistentGroup loose = most_consistent_group(r3, no_cost, 0, same, tolerance);
  EXPECT_EQ(loose.members, (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(loose.exact_sets, 0);
  EXPECT_DOUBLE_EQ(loose.worst_residual, 0.25);
  // At a tolerance below its error it is no product of a and b (nor its own inverse): the
  // largest groups are the C2s of a and of b, each exact.
  const ConsistentGroup c2 = most_consistent_group(r3, no_cost, 0, same, 0.1);
  EXPECT_EQ(c2.members.size(), 2u);
  EXPECT_EQ(c2.exact_sets, 2);
  // D4 on a square is kept whole.
  const TestGroup d4 = dihedral(4);
  const CompositionResiduals rd = permutation_residuals(d4.elements);
  const ConsistentGroup whole = most_consistent_group(rd, std::vector<double>(8, 0.0), d4.identity, 0.01, 0.01);
  EXPECT_EQ(whole.members.size(), 8u);
  EXPECT_EQ(whole.exact_sets, 1);
  // Beyond max_exhaustive nothing is dropped; malformed input is refused.
  EXPECT_EQ(most_consistent_group(permutation_residuals({e, a, b, twisted, ab}), std::vector<double>(5, 0.0), 0,
                                  same, tolerance, 3)
                .members.size(),
            5u);
  EXPECT_THROW(most_consistent_group(r3, no_cost, 4, same, tolerance), InvalidInput);
  EXPECT_THROW(most_consistent_group(r3, {0, 0}, 0, same, tolerance), InvalidInput);
  CompositionResiduals ragged = r3;
  ragged[1][2].pop_back();
  EXPECT_THROW(most_consistent_group(ragged, no_cost, 0, same, tolerance), InvalidInput);
  EXPECT_THROW(cayley_from_residuals(ragged, tolerance), InvalidInput);
  EXPECT_THROW(cayley_from_residuals(r3, tolerance, {0, 7}), InvalidInput);
}

// Two involutions a and a' that differ on two idle points: each with the identity is a C2 whose
// products land exactly, and a ∘ a' lands near the identity too, so the three are no group.
// Both sets agree with their products (exact_sets 2: the detection then keeps both maps), and
// the less distorted is the one chosen (TOSCA victoria1: its reflection and a half-reflection,
// each its own inverse to 0.016 and 0.014 of the diameter).
TEST(GroupConsistency, WhereBothRepresentativesAgreeTheLessDistortedIsKept) {
  const int points = 12;
  const Perm e = cycle(points, {});
  const Perm a = product({cycle(points, {0, 1}), cycle(points, {2, 3})});
  const Perm a2 = compose(a, cycle(points, {4, 5}));
  const CompositionResiduals r = permutation_residuals({e, a, a2});
  EXPECT_EQ(classify_group(cayley_from_residuals(r, 0.3), 0).name, "inconsistent");
  const ConsistentGroup cheaper_a = most_consistent_group(r, {0, 1.0, 2.0}, 0, 0.1, 0.3);
  EXPECT_EQ(cheaper_a.members, (std::vector<int>{0, 1}));
  EXPECT_EQ(cheaper_a.exact_sets, 2);
  EXPECT_EQ(most_consistent_group(r, {0, 2.0, 1.0}, 0, 0.1, 0.3).members, (std::vector<int>{0, 2}));
}
