// SPDX-License-Identifier: MPL-2.0
#include "isosym/geodesic.hpp"

#include <algorithm>
#include <cstdlib>
#include <new>
#include <string>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace isosym {

namespace {
constexpr size_t kHugePage = size_t(2) << 20;
constexpr size_t kMaxSlabBytes = size_t(64) << 20;
}  // namespace

void DistanceMapCache::FreeSlab::operator()(float* p) const { std::free(p); }

float* DistanceMapCache::new_map() {
  const size_t n = static_cast<size_t>(solver_->mesh().num_vertices());
  if (slabs_.empty() || slab_used_ == slab_maps_) {
    // Slabs double from one huge page up to 64 MB (at least one map), so a small cache stays
    // small; untouched pages of a slab take no memory.
    const size_t previous = slabs_.empty() ? kHugePage / 2 : slab_maps_ * n * sizeof(float);
    size_t bytes = std::max(std::min(2 * previous, kMaxSlabBytes), n * sizeof(float));
    bytes = (bytes + kHugePage - 1) / kHugePage * kHugePage;
    auto* p = static_cast<float*>(std::aligned_alloc(kHugePage, bytes));
    if (!p) throw std::bad_alloc();
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    madvise(p, bytes, MADV_HUGEPAGE);  // a hint: refused, the slab keeps ordinary pages
#endif
    slabs_.emplace_back(p);
    slab_maps_ = bytes / (n * sizeof(float));
    slab_used_ = 0;
  }
  ++count_;
  return slabs_.back().get() + n * slab_used_++;
}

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
  std::vector<float*> out(missing.size());
  for (float*& m : out) m = new_map();
#pragma omp parallel
  {
    std::vector<double> d(n);
#pragma omp for schedule(dynamic, 1)
    for (int i = 0; i < static_cast<int>(missing.size()); ++i) {
      solver_->distances_from({missing[i]}, d.data());
      std::copy(d.begin(), d.end(), out[i]);
    }
  }
  for (size_t i = 0; i < missing.size(); ++i) row_[missing[i]] = out[i];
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
  float* out = new_map();
  std::copy(map, map + solver_->mesh().num_vertices(), out);
  row_[v] = out;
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
