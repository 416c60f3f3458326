// SPDX-License-Identifier: MPL-2.0
#include "isosym/geodesic.hpp"

#include <algorithm>
#include <string>

namespace isosym {

void DistanceMapCache::prefetch(const std::vector<int>& vertices) {
  const int count = static_cast<int>(row_.size());
  std::vector<int> missing;
  for (int v : vertices) {
    if (v < 0 || v >= count)
      throw InvalidInput("distance cache: vertex " + std::to_string(v) + " out of range [0, " +
                         std::to_string(count) + ")");
    if (!row_[v]) missing.push_back(v);
  }
  std::sort(missing.begin(), missing.end());
  missing.erase(std::unique(missing.begin(), missing.end()), missing.end());
  if (missing.empty()) return;
  const int n = solver_->mesh().num_vertices();
  const size_t base = maps_.size();
  maps_.resize(base + missing.size());
#pragma omp parallel
  {
    std::vector<double> d(n);
#pragma omp for schedule(dynamic, 1)
    for (int i = 0; i < static_cast<int>(missing.size()); ++i) {
      solver_->distances_from({missing[i]}, d.data());
      maps_[base + i].assign(d.begin(), d.end());
    }
  }
  // Moving the outer vector keeps each map's buffer, so these pointers stay valid.
  for (size_t i = 0; i < missing.size(); ++i) row_[missing[i]] = maps_[base + i].data();
}

void DistanceMapCache::prefetch_points(const std::vector<SurfacePoint>& points) {
  const MatrixF& F = solver_->mesh().F();
  std::vector<int> corners;
  for (const auto& p : points)
    for (int k = 0; k < 3; ++k)
      if (p.bary[k] != 0) corners.push_back(F(p.face, k));
  prefetch(corners);
}

void DistanceMapCache::insert(int v, const float* map) {
  if (v < 0 || v >= static_cast<int>(row_.size()))
    throw InvalidInput("distance cache: vertex " + std::to_string(v) + " out of range");
  if (row_[v]) return;
  maps_.emplace_back(map, map + solver_->mesh().num_vertices());
  row_[v] = maps_.back().data();
}

const float* DistanceMapCache::map(int v) {
  if (!has(v)) prefetch({v});  // throws on a vertex out of range
  return cached(v);
}

DistanceMapCache::PointMaps DistanceMapCache::point_maps(const SurfacePoint& p) const {
  const MatrixF& F = solver_->mesh().F();
  PointMaps out;
  for (int a = 0; a < 3; ++a)
    if (p.bary[a] != 0) {
      out.map[out.count] = cached(F(p.face, a));
      out.weight[out.count++] = p.bary[a];
    }
  return out;
}

double DistanceMapCache::between(const PointMaps& p, const SurfacePoint& q) const {
  const MatrixF& F = solver_->mesh().F();
  double d = 0;
  for (int b = 0; b < 3; ++b)
    if (q.bary[b] != 0) d += q.bary[b] * p.to_vertex(F(q.face, b));
  return d;
}

void DistanceMapCache::point_map(const SurfacePoint& p, float* out) const {
  const MatrixF& F = solver_->mesh().F();
  const int n = solver_->mesh().num_vertices();
  std::fill(out, out + n, 0.0f);
  for (int a = 0; a < 3; ++a) {
    if (p.bary[a] == 0) continue;
    const float* m = cached(F(p.face, a));
    const float w = static_cast<float>(p.bary[a]);
    for (int v = 0; v < n; ++v) out[v] += w * m[v];
  }
}

}  // namespace isosym
