// SPDX-License-Identifier: MPL-2.0
// Internal: Eq. 8 over sample pairs for a vertex map, shared by measure_symmetries and the
// spectral polish's retry test.
#pragma once

#include "isosym/common.hpp"

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <vector>

namespace isosym::detail {

struct PairDistortion {
  double max = 0;
  double mean = 0;
};

/// |d(x_i, x_j) - d(g(x_i), g(x_j))| over the ordered pairs i != j, max and mean: `D` the
/// samples' distances, `imgs` the images g(x_i) (vertices), `I` row i = distances from imgs[i].
inline PairDistortion sample_pair_distortion(const MatrixXfR& I, const std::vector<int>& imgs,
                                             const Eigen::MatrixXd& D) {
  const int M = static_cast<int>(imgs.size());
  PairDistortion d;
  double sum = 0;
  for (int i = 0; i < M; ++i)
    for (int j = 0; j < M; ++j) {
      if (i == j) continue;
      const double e = std::abs(double(I(i, imgs[j])) - D(i, j));
      d.max = std::max(d.max, e);
      sum += e;
    }
  d.mean = M > 1 ? sum / (double(M) * (M - 1)) : 0;
  return d;
}

}  // namespace isosym::detail
