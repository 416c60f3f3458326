// SPDX-License-Identifier: MPL-2.0
#include "isosym/symmetry.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <tuple>
#include <numeric>

namespace isosym {

std::vector<CoarseMap> branch_and_bound(const Eigen::MatrixXd& D,
                                        const Eigen::MatrixXd& descriptor_distances,
                                        const BranchAndBoundOptions& options) {
  const int M = static_cast<int>(D.rows());
  const int A = std::min(options.anchors, M);
  const int k = std::min(options.candidates, M);
  // Candidate images of each anchor: the k samples with the most similar descriptors.
  std::vector<std::vector<int>> candidates(A);
  for (int a = 0; a < A; ++a) {
    std::vector<int> order(M);
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int x, int y) {
      return descriptor_distances(a, x) < descriptor_distances(a, y);
    });
    candidates[a].assign(order.begin(), order.begin() + k);
  }
  std::vector<CoarseMap> solutions;
  std::vector<int> assignment(A, -1), choice(A, 0);
  std::vector<double> distortion(A + 1, 0);  // distortion of the prefix of length a
  std::vector<char> used(M, 0);
  size_t nodes = 0;
  const int branch_depth = std::min(A, std::max(1, options.branch_depth));
  int a = 0;
  // Iterative depth-first search: at depth a, try candidates[a][choice[a]...].
  while (a >= 0) {
    if (a == A) {
      CoarseMap m;
      m.images.assign(M, -1);
      for (int i = 0; i < A; ++i) m.images[i] = assignment[i];
      m.distortion = distortion[A];
      solutions.push_back(std::move(m));
      if (solutions.size() >= options.max_solutions) break;
      --a;
      used[assignment[a]] = 0;
      ++choice[a];
      continue;
    }
    if (choice[a] >= k || nodes >= options.max_nodes) {
      choice[a] = 0;
      --a;
      if (a >= 0) {
        used[assignment[a]] = 0;
        ++choice[a];
      }
      continue;
    }
    ++nodes;
    const int s = candidates[a][choice[a]];
    if (used[s]) {
      ++choice[a];
      continue;
    }
    double dis = distortion[a];
    for (int b = 0; b < a && dis <= options.epsilon; ++b)
      dis = std::max(dis, std::abs(D(a, b) - D(s, assignment[b])));
    if (dis > options.epsilon) {
      ++choice[a];
      continue;
    }
    assignment[a] = s;
    used[s] = 1;
    distortion[a + 1] = dis;
    ++a;
    if (a < A) choice[a] = 0;
    if (a == branch_depth && a < A) {
      // The first anchors fix the map up to the sampling: the rest are placed greedily (the
      // candidate adding the least distortion), which avoids enumerating the k^A variants of
      // one symmetry that differ only by neighbouring samples. When the greedy choice among
      // the descriptor candidates dead-ends, a second try takes any sample and backtracks a
      // little (the `completion_beam` least distorting choices per anchor): on an octopus a
      // leg tip's true image may not be among its candidates, or an early choice (a leg tip
      // given its neighbour's image) may rule out the rest.
      size_t budget = 0;
      int beam = 1;
      bool any_sample = false;
      std::vector<double> dis_at(A + 1, 0);
      dis_at[a] = distortion[a];
      const std::function<bool(int)> complete = [&](int g) -> bool {
        if (g == A) return true;
        std::vector<std::tuple<double, int, int>> fits;  // (added distortion, rank, sample)
        const auto consider = [&](int cand) {
          if (used[cand]) return;
          // Ranked by the distortion this anchor adds (ties keep the descriptor order).
          double e = 0;
          for (int b = 0; b < g && e <= options.epsilon; ++b)
            e = std::max(e, std::abs(D(g, b) - D(cand, assignment[b])));
          if (e <= options.epsilon) fits.emplace_back(e, static_cast<int>(fits.size()), cand);
        };
        if (any_sample)
          for (int cand = 0; cand < M; ++cand) consider(cand);
        else
          for (int cand : candidates[g]) consider(cand);
        const size_t tries = std::min(fits.size(), size_t(beam));
        std::partial_sort(fits.begin(), fits.begin() + tries, fits.end());
        for (size_t t = 0; t < tries && budget > 0; ++t) {
          const auto [e, rank, cand] = fits[t];
          --budget;
          assignment[g] = cand;
          used[cand] = 1;
          dis_at[g + 1] = std::max(dis_at[g], e);
          const bool done = complete(g + 1);
          used[cand] = 0;
          if (done) return true;
        }
        return false;
      };
      budget = A;
      bool completed = complete(a);
      if (!completed && options.completion_any_sample) {
        any_sample = true;
        beam = std::max(1, options.completion_beam);
        budget = options.completion_nodes;
        completed = complete(a);
      }
      if (completed) {
        CoarseMap m;
        m.images.assign(M, -1);
        for (int i = 0; i < A; ++i) m.images[i] = assignment[i];
        m.distortion = dis_at[A];
        solutions.push_back(std::move(m));
      }
      if (solutions.size() >= options.max_solutions) break;
      // Back to the last branching level.
      --a;
      used[assignment[a]] = 0;
      ++choice[a];
    }
  }
  std::stable_sort(solutions.begin(), solutions.end(),
                   [](const CoarseMap& x, const CoarseMap& y) { return x.distortion < y.distortion; });
  return solutions;
}

std::vector<CoarseMap> local_minima(std::vector<CoarseMap> maps, const Eigen::MatrixXd& D,
                                    double radius) {
  std::stable_sort(maps.begin(), maps.end(),
                   [](const CoarseMap& x, const CoarseMap& y) { return x.distortion < y.distortion; });
  std::vector<CoarseMap> kept;
  for (auto& m : maps) {
    bool dominated = false;
    for (const auto& q : kept) {
      double d = 0;  // d_Π over the samples both assign
      for (size_t i = 0; i < m.images.size() && d < radius; ++i)
        if (m.images[i] >= 0 && q.images[i] >= 0) d = std::max(d, D(m.images[i], q.images[i]));
      if (d < radius) {
        dominated = true;
        break;
      }
    }
    if (!dominated) kept.push_back(std::move(m));
  }
  return kept;
}

double mean_excess_distortion(const CoarseMap& map, const Eigen::MatrixXd& D, double tolerance) {
  const int M = static_cast<int>(D.rows());
  if (static_cast<int>(map.images.size()) != M)
    throw InvalidInput("mean_excess_distortion: " + std::to_string(map.images.size()) + " images for " +
                       std::to_string(M) + " samples");
  for (int s : map.images)
    if (s < 0 || s >= M) throw InvalidInput("mean_excess_distortion: a sample has no image");
  double sum = 0;
  for (int i = 0; i < M; ++i)
    for (int j = 0; j < i; ++j)
      sum += std::max(0.0, std::abs(D(i, j) - D(map.images[i], map.images[j])) - tolerance);
  return M > 1 ? 2 * sum / (double(M) * (M - 1)) : 0;
}

CoarseMap extend_to_all_samples(const CoarseMap& anchors_only, const Eigen::MatrixXd& D,
                                int num_anchors) {
  const int M = static_cast<int>(D.rows());
  const int A = std::min(num_anchors, M);
  CoarseMap m = anchors_only;
  // Dt(i, j) = D(j, i) and Q(i, s) = D(s, images[i]): the innermost loops below run down
  // columns (contiguous) instead of across rows; the arithmetic and its order are unchanged.
  const Eigen::MatrixXd Dt = D.transpose();
  Eigen::MatrixXd Q(M, M);
  for (int a = 0; a < A; ++a) Q.row(a) = D.col(m.images[a]).transpose();
  for (int j = A; j < M; ++j) {
    double best = std::numeric_limits<double>::infinity();
    for (int s = 0; s < M; ++s) {
      double e = 0;
      const double* q = Q.col(s).data();
      const double* d = Dt.col(j).data();
      for (int a = 0; a < A && e < best; ++a) e = std::max(e, std::abs(d[a] - q[a]));
      if (e < best) {
        best = e;
        m.images[j] = s;
      }
    }
  }
  // Re-choose every image against all samples (least squares), a few sweeps. The squared
  // error of image s for sample j, Σ_{i≠j} (D(j,i) - D(s, images[i]))², expands into norms and
  // one product Dᵀ Q: a matrix product per sweep instead of M³ scalar steps (a disc-like face
  // crop has ~1000 coarse maps to extend).
  const Eigen::VectorXd d_norm = Dt.colwise().squaredNorm().transpose();
  for (int sweep = 0; sweep < 3; ++sweep) {
    bool changed = false;
    std::vector<int> next(M);
    for (int i = 0; i < M; ++i) Q.row(i) = D.col(m.images[i]).transpose();
    const Eigen::VectorXd q_norm = Q.colwise().squaredNorm().transpose();
    const Eigen::MatrixXd G = Dt.transpose() * Q;  // G(j, s) = Σ_i D(j, i) Q(i, s)
    for (int j = 0; j < M; ++j) {
      double best = std::numeric_limits<double>::infinity();
      next[j] = m.images[j];
      for (int s = 0; s < M; ++s) {
        const double self = D(j, j) - Q(j, s);  // the i = j term, excluded
        const double e = d_norm[j] + q_norm[s] - 2 * G(j, s) - self * self;
        if (e < best) {
          best = e;
          next[j] = s;
        }
      }
      changed |= next[j] != m.images[j];
    }
    m.images = next;
    if (!changed) break;
  }
  m.distortion = 0;
  double sum = 0;
  for (int i = 0; i < M; ++i)
    for (int j = 0; j < i; ++j) {
      const double e = std::abs(D(i, j) - D(m.images[i], m.images[j]));
      m.distortion = std::max(m.distortion, e);
      sum += e;
    }
  m.mean_distortion = M > 1 ? 2 * sum / (double(M) * (M - 1)) : 0;
  return m;
}

}  // namespace isosym
