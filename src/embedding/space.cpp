// SPDX-License-Identifier: MPL-2.0
// The space of self-maps (paper Sec. 3, 7.3): candidate maps on the samples, d_Π, SMACOF,
// single-linkage clusters and the ε sweep of Fig. 14.
#include "../detail/stage_log.hpp"
#include "isosym/space.hpp"

#include "isosym/descriptors.hpp"
#include "isosym/geodesic.hpp"
#include "isosym/sampling.hpp"
#include "isosym/symmetry.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <random>
#include <set>

namespace isosym {
namespace {

using detail::Clock;
using detail::logf;
using detail::seconds_since;

struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(int n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void unite(int a, int b) { parent[find(a)] = find(b); }
};

void measure(SpacePoint& p, const Eigen::MatrixXd& D) {
  const int M = static_cast<int>(D.rows());
  double mx = 0, sum = 0;
  for (int i = 0; i < M; ++i)
    for (int j = 0; j < i; ++j) {
      const double e = std::abs(D(i, j) - D(p.images[i], p.images[j]));
      mx = std::max(mx, e);
      sum += e;
    }
  p.distortion_max = mx;
  p.distortion_mean = M > 1 ? 2 * sum / (double(M) * (M - 1)) : 0;
}

std::vector<int> compose(const std::vector<int>& a, const std::vector<int>& b) {
  // (a ∘ b)(x_i) = a(x_{b(i)}) = x_{a(b(i))}
  std::vector<int> out(b.size());
  for (size_t i = 0; i < b.size(); ++i) out[i] = a[b[i]];
  return out;
}

// Clusters of the active points and their local minima; a cluster is a known symmetry when
// one of its points is, else when a known symmetry's point lies within δ of its minimum.
std::vector<SpaceCluster> make_clusters(std::vector<SpacePoint>& points, const Eigen::MatrixXd& d_mean,
                                        const std::vector<char>& active, double delta) {
  const std::vector<int> labels = single_linkage(d_mean, active, delta);
  int count = 0;
  for (int l : labels) count = std::max(count, l + 1);
  std::vector<SpaceCluster> clusters(count);
  for (size_t i = 0; i < points.size(); ++i) {
    points[i].cluster = labels[i];
    if (labels[i] < 0) continue;
    SpaceCluster& c = clusters[labels[i]];
    ++c.size;
    if (c.best_point < 0 || points[i].distortion_max < c.distortion_min) {
      c.best_point = static_cast<int>(i);
      c.distortion_min = points[i].distortion_max;
    }
    if (points[i].symmetry >= 0 && (c.symmetry < 0 || points[i].symmetry < c.symmetry))
      c.symmetry = points[i].symmetry;
  }
  for (auto& c : clusters) {
    if (c.symmetry >= 0) continue;
    double best = delta;
    for (size_t i = 0; i < points.size(); ++i)
      if (points[i].symmetry >= 0 && d_mean(c.best_point, i) <= best) {
        best = d_mean(c.best_point, i);
        c.symmetry = points[i].symmetry;
      }
  }
  return clusters;
}

}  // namespace

double map_distance(const std::vector<int>& f, const std::vector<int>& g, const Eigen::MatrixXd& D,
                    bool mean) {
  double mx = 0, sum = 0;
  for (size_t i = 0; i < f.size(); ++i) {
    const double d = D(f[i], g[i]);
    mx = std::max(mx, d);
    sum += d;
  }
  return mean ? (f.empty() ? 0 : sum / f.size()) : mx;
}

std::vector<int> single_linkage(const Eigen::MatrixXd& d, const std::vector<char>& active, double radius) {
  const int n = static_cast<int>(d.rows());
  UnionFind uf(n);
  for (int i = 0; i < n; ++i) {
    if (!active[i]) continue;
    for (int j = 0; j < i; ++j)
      if (active[j] && d(i, j) <= radius) uf.unite(i, j);
  }
  std::vector<int> labels(n, -1), root_label(n, -1);
  int next = 0;
  for (int i = 0; i < n; ++i) {
    if (!active[i]) continue;
    const int r = uf.find(i);
    if (root_label[r] < 0) root_label[r] = next++;
    labels[i] = root_label[r];
  }
  return labels;
}

bool is_closed_curve(const Eigen::MatrixXd& X2, const Eigen::MatrixXd& d, double max_gap,
                     double max_step_ratio, double max_long_steps) {
  const int n = static_cast<int>(X2.rows());
  if (n < 6 || X2.cols() < 2) return false;
  const Eigen::RowVectorXd c = X2.leftCols(2).colwise().mean();
  std::vector<std::pair<double, int>> by_angle;
  for (int i = 0; i < n; ++i)
    by_angle.push_back({std::atan2(X2(i, 1) - c[1], X2(i, 0) - c[0]), i});
  std::sort(by_angle.begin(), by_angle.end());
  std::vector<double> all;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < i; ++j) all.push_back(d(i, j));
  std::nth_element(all.begin(), all.begin() + all.size() / 2, all.end());
  const double median = all[all.size() / 2];
  int long_steps = 0;
  for (int k = 0; k < n; ++k) {
    const auto& a = by_angle[k];
    const auto& b = by_angle[(k + 1) % n];
    double gap = b.first - a.first;
    if (k + 1 == n) gap += 2 * M_PI;
    if (gap > max_gap) return false;
    long_steps += d(a.second, b.second) > max_step_ratio * median;
  }
  return long_steps <= max_long_steps * n;
}

SymmetrySpace symmetry_space(const TriMesh& mesh, const std::vector<std::vector<int>>& known,
                             const SymmetrySpaceOptions& options, const ProgressFn& progress) {
  SymmetrySpace s;
  const auto t_all = Clock::now();
  const int n = mesh.num_vertices();
  if (mesh.num_components() != 1)
    throw InvalidInput("symmetry_space: the mesh has " + std::to_string(mesh.num_components()) +
                       " components; geodesics need one");
  if (options.dim != 2 && options.dim != 3)
    throw InvalidInput("symmetry_space: dim must be 2 or 3, not " + std::to_string(options.dim));
  if (options.metric != "max" && options.metric != "mean")
    throw InvalidInput("symmetry_space: metric must be 'max' or 'mean', not '" + options.metric + "'");
  for (size_t k = 0; k < known.size(); ++k) {
    if (int(known[k].size()) != n)
      throw InvalidInput("symmetry_space: map " + std::to_string(k) + " has " +
                         std::to_string(known[k].size()) + " entries for " + std::to_string(n) +
                         " vertices");
    for (int v : known[k])
      if (v < 0 || v >= n)
        throw InvalidInput("symmetry_space: map " + std::to_string(k) +
                           " has a vertex index out of range: " + std::to_string(v));
  }

  // Samples, their distance maps and Voronoi cells (to snap a vertex to its nearest sample).
  auto t = Clock::now();
  report_progress(progress, "space: sampling", 0);
  const GeodesicSolver solver(mesh);
  const int M = std::max(2, std::min(options.samples, n));
  const FarthestPointSamples fps = farthest_point_samples(solver, M, {}, progress);
  const Eigen::MatrixXd& D = fps.D;
  s.samples = fps.samples;
  s.sample_distances = D;
  s.covering_radius = fps.covering_radius;
  s.diameter = std::max(D.maxCoeff(), double(fps.maps.maxCoeff()));
  const double R = s.covering_radius;
  std::vector<int> cell(n, 0);
  for (int v = 0; v < n; ++v) {
    int best = 0;
    for (int i = 1; i < M; ++i)
      if (fps.maps(i, v) < fps.maps(best, v)) best = i;
    cell[v] = best;
  }
  double sweep_max = 0;
  for (double e : options.epsilon_sweep) sweep_max = std::max(sweep_max, e * R);
  const double eps = options.epsilon >= 0            ? options.epsilon
                     : options.epsilon_relative >= 0 ? options.epsilon_relative * s.diameter
                                                     : options.epsilon_factor * R;
  s.epsilon = std::max(eps, sweep_max);
  s.cluster_epsilon = options.cluster_epsilon_factor * R;
  s.delta = options.delta_factor * R;
  s.timings_s["sampling"] = seconds_since(t);

  // Candidate maps.
  t = Clock::now();
  std::set<std::vector<int>> seen;
  std::vector<SpacePoint>& pts = s.points;
  const size_t cap = static_cast<size_t>(std::max(1, options.max_candidates));
  const auto add = [&](std::vector<int> images, const std::string& source, int symmetry) {
    if (pts.size() >= cap) return false;
    if (!seen.insert(images).second) {
      // A known symmetry that snaps onto an existing point marks it.
      if (symmetry >= 0)
        for (auto& p : pts)
          if (p.images == images && p.symmetry < 0) p.symmetry = symmetry;
      return false;
    }
    SpacePoint p;
    p.images = std::move(images);
    p.source = source;
    p.symmetry = symmetry;
    measure(p, D);
    pts.push_back(std::move(p));
    return true;
  };
  std::vector<std::vector<int>> sym_tuples;
  for (const auto& map : known) {
    std::vector<int> images(M);
    for (int i = 0; i < M; ++i) images[i] = cell[map[fps.samples[i]]];
    sym_tuples.push_back(images);
  }
  {
    std::vector<int> identity(M);
    std::iota(identity.begin(), identity.end(), 0);
    if (sym_tuples.empty()) sym_tuples.push_back(identity);
  }
  for (size_t k = 0; k < sym_tuples.size(); ++k) add(sym_tuples[k], "symmetry", int(k));
  // Products of the known maps (new ones for a continuous family; a finite group's products
  // snap onto its elements), at most a third of the budget.
  if (options.compositions)
    for (size_t a = 1; a < sym_tuples.size() && pts.size() < cap / 3; ++a)
      for (size_t b = 1; b < sym_tuples.size() && pts.size() < cap / 3; ++b)
        add(compose(sym_tuples[a], sym_tuples[b]), "composition", -1);

  // Perturbations: a growing share of the sample images moves to a neighbouring sample.
  std::mt19937 rng(options.seed);
  std::vector<std::vector<int>> near(M);  // the 6 nearest other samples of each sample
  for (int i = 0; i < M; ++i) {
    std::vector<int> order(M);
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](int a, int b) { return D(i, a) < D(i, b); });
    near[i].assign(order.begin() + 1, order.begin() + std::min(M, 7));
  }
  const int P = std::max(0, options.perturbations);
  for (size_t k = 0; k < sym_tuples.size(); ++k)
    for (int p = 1; p <= P; ++p) {
      std::vector<int> images = sym_tuples[k];
      const int moves = std::max(1, int(std::lround(options.perturbation_fraction * M * p / P)));
      for (int m = 0; m < moves; ++m) {
        const int i = std::uniform_int_distribution<int>(0, M - 1)(rng);
        const auto& nb = near[images[i]];
        images[i] = nb[std::uniform_int_distribution<int>(0, int(nb.size()) - 1)(rng)];
      }
      add(images, "perturbation", -1);
    }
  s.timings_s["known_and_perturbations"] = seconds_since(t);

  // Branch and bound with a large ε: near-isometric maps that are not (all) symmetries.
  t = Clock::now();
  report_progress(progress, "space: branch and bound", 0.3);
  {
    HistogramOptions ho;
    const Eigen::MatrixXd H = distance_histograms(fps.maps, mesh.vertex_areas(), s.diameter, ho);
    const Eigen::MatrixXd E = histogram_distances(H);
    BranchAndBoundOptions bo;
    bo.anchors = std::min(options.anchors, M);
    bo.candidates = options.candidates;
    bo.epsilon = s.epsilon;
    bo.max_solutions = 5000;
    bo.max_nodes = 2000000;
    std::vector<CoarseMap> coarse = branch_and_bound(D, E, bo);
    s.coarse_candidates = static_cast<int>(coarse.size());
    coarse = local_minima(std::move(coarse), D, 0.5 * R);
    // Spread the remaining budget over the candidates, each with its compositions.
    const size_t per = options.compositions ? sym_tuples.size() : 1;
    const size_t room = cap > pts.size() ? (cap - pts.size()) / std::max<size_t>(1, per) : 0;
    std::vector<size_t> pick;
    if (coarse.size() <= room) {
      pick.resize(coarse.size());
      std::iota(pick.begin(), pick.end(), 0);
    } else {
      // Best first by anchor distortion, then evenly through the rest (a semi-uniform sample).
      for (size_t j = 0; j < room; ++j) pick.push_back(j * coarse.size() / std::max<size_t>(1, room));
    }
    for (size_t j = 0; j < pick.size() && pts.size() < cap; ++j) {
      report_progress(progress, "space: candidates", 0.3 + 0.4 * double(j) / pick.size());
      const CoarseMap m = extend_to_all_samples(coarse[pick[j]], D, bo.anchors);
      add(m.images, "branch_and_bound", -1);
      if (options.compositions)
        for (size_t k = 1; k < sym_tuples.size(); ++k) add(compose(sym_tuples[k], m.images), "composition", -1);
    }
  }
  s.timings_s["branch_and_bound"] = seconds_since(t);

  // d_Π matrices (Eq. 13 and its mean form).
  t = Clock::now();
  const int N = static_cast<int>(pts.size());
  s.d_max = Eigen::MatrixXd::Zero(N, N);
  s.d_mean = Eigen::MatrixXd::Zero(N, N);
#pragma omp parallel for schedule(dynamic, 8)
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < i; ++j) {
      s.d_max(i, j) = s.d_max(j, i) = map_distance(pts[i].images, pts[j].images, D, false);
      s.d_mean(i, j) = s.d_mean(j, i) = map_distance(pts[i].images, pts[j].images, D, true);
    }
  s.timings_s["distances"] = seconds_since(t);

  // Embedding.
  t = Clock::now();
  report_progress(progress, "space: SMACOF", 0.75);
  SmacofOptions so;
  so.dim = options.dim;
  so.max_iterations = options.smacof_iterations;
  so.seed = options.seed;
  const SmacofResult emb = smacof(options.metric == "max" ? s.d_max : s.d_mean, so);
  s.X = emb.X;
  s.stress = emb.stress;
  s.normalized_stress = emb.normalized_stress;
  s.timings_s["smacof"] = seconds_since(t);

  // Clusters of the low-distortion maps (the known symmetries always take part).
  t = Clock::now();
  std::vector<char> active(N);
  for (int i = 0; i < N; ++i)
    active[i] = pts[i].symmetry >= 0 || pts[i].distortion_max <= s.cluster_epsilon;
  s.clusters = make_clusters(pts, s.d_mean, active, s.delta);
  for (const auto& c : s.clusters) s.symmetry_clusters += c.symmetry >= 0;

  // ε sweep (Fig. 14): clusters of the maps within each ε.
  for (double e : options.epsilon_sweep) {
    SpaceSweepPoint sp;
    sp.epsilon = e * R;
    std::vector<char> in(N);
    for (int i = 0; i < N; ++i) {
      in[i] = pts[i].distortion_max <= sp.epsilon;
      sp.points += in[i];
    }
    std::vector<SpacePoint> copy = pts;
    const auto cl = make_clusters(copy, s.d_mean, in, s.delta);
    sp.clusters = static_cast<int>(cl.size());
    for (const auto& c : cl) sp.symmetry_clusters += c.symmetry >= 0;
    s.sweep.push_back(sp);
  }
  s.timings_s["clustering"] = seconds_since(t);
  s.timings_s["total"] = seconds_since(t_all);
  report_progress(progress, "space: done", 1.0);
  return s;
}

}  // namespace isosym
