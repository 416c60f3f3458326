// SPDX-License-Identifier: MPL-2.0
// Re-places the vertices of a dense self-map where it turns the wrong way (a reflection that
// locally folds onto the identity near its fixed curve, where the two maps agree).
#include "../detail/cached_rows.hpp"
#include "../detail/vertex_regions.hpp"
#include "isosym/symmetry.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <limits>

namespace isosym {

namespace {

// Vertices most of whose faces' image triangles turn the wrong way (measured against the
// surface normal at the images; faces whose corners share an image do not vote).
std::vector<char> wrong_vertices(const TriMesh& mesh, const Eigen::MatrixXd& normals,
                                 const std::vector<int>& map, bool reversing, int& wrong_faces) {
  const int n = mesh.num_vertices();
  std::vector<int> votes(n, 0);
  wrong_faces = 0;
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const int a = map[mesh.F()(f, 0)], b = map[mesh.F()(f, 1)], c = map[mesh.F()(f, 2)];
    if (a == b || b == c || a == c) continue;
    const Eigen::Vector3d ya = mesh.V().row(a), yb = mesh.V().row(b), yc = mesh.V().row(c);
    const Eigen::Vector3d normal = normals.row(a) + normals.row(b) + normals.row(c);
    const double sense = normal.dot((yb - ya).cross(yc - ya));  // > 0: orientation kept
    if (sense == 0) continue;
    const bool ok = reversing ? sense < 0 : sense > 0;
    wrong_faces += ok ? 0 : 1;
    for (int k = 0; k < 3; ++k) votes[mesh.F()(f, k)] += ok ? -1 : 1;
  }
  std::vector<char> flagged(n, 0);
  for (int v = 0; v < n; ++v) flagged[v] = votes[v] > 0;
  return flagged;
}

// Connected regions of `flagged` after growing it by `rings` (the rim of a fold is misplaced
// too: its images sit on the fold line).
std::vector<std::vector<int>> flagged_regions(const TriMesh& mesh, std::vector<char> flagged, int rings) {
  const int n = mesh.num_vertices();
  const auto& off = mesh.vv_offsets();
  const auto& nbr = mesh.vertex_neighbors();
  for (int r = 0; r < rings; ++r) {
    std::vector<char> grown = flagged;
    for (int v = 0; v < n; ++v)
      if (flagged[v])
        for (int e = off[v]; e < off[v + 1]; ++e) grown[nbr[e]] = 1;
    flagged.swap(grown);
  }
  return detail::flagged_vertex_regions(mesh, flagged);
}

// One pass: every region of at least min_region vertices is placed by the dense map (least
// squares on geodesic distances, dense_map_at) from its candidate_anchors nearest anchors
// outside all regions and their images.
void repair_pass(const GeodesicSolver& solver, const std::vector<int>& anchors, const MatrixXfR& anchor_maps,
                 DistanceMapCache* image_cache, const std::vector<std::vector<int>>& regions, std::vector<int>& map,
                 const OrientationRepairOptions& options, OrientationRepairResult& result) {
  const int n = solver.mesh().num_vertices();
  std::vector<char> in_region(n, 0);
  for (const auto& members : regions)
    for (int v : members) in_region[v] = 1;
  std::vector<int> good;  // indices into anchors
  for (size_t i = 0; i < anchors.size(); ++i)
    if (!in_region[anchors[i]]) good.push_back(static_cast<int>(i));
  const int pool = std::min<int>(static_cast<int>(good.size()), options.candidate_anchors);
  const int K = std::min(options.neighbors, pool);
  if (K < 3) return;
  // Each region's pool: its nearest good anchors. The pools overlap, so the distance maps of
  // their union (and of its images) are computed once.
  std::vector<std::vector<int>> pools;  // per region, rows into the union
  std::vector<int> row_of(anchors.size(), -1), union_anchors;
  for (const auto& members : regions) {
    if (static_cast<int>(members.size()) < options.min_region) continue;
    const Eigen::VectorXd from_region = solver.distances_from(members);
    ++result.distance_maps;
    std::vector<int> order = good;
    std::partial_sort(order.begin(), order.begin() + pool, order.end(),
                      [&](int x, int y) { return from_region[anchors[x]] < from_region[anchors[y]]; });
    std::vector<int> rows;
    for (int r = 0; r < pool; ++r) {
      if (row_of[order[r]] < 0) {
        row_of[order[r]] = static_cast<int>(union_anchors.size());
        union_anchors.push_back(order[r]);
      }
      rows.push_back(row_of[order[r]]);
    }
    pools.push_back(std::move(rows));
  }
  if (union_anchors.empty()) return;
  const bool given = anchor_maps.rows() == static_cast<Eigen::Index>(anchors.size()) && anchor_maps.cols() == n;
  std::vector<int> sources, images;
  for (int i : union_anchors) {
    sources.push_back(anchors[i]);
    images.push_back(map[anchors[i]]);
  }
  MatrixXfR A;
  if (!given) {
    A = solver.distance_matrix(sources);
    result.distance_maps += static_cast<int>(sources.size());
  }
  DistanceMapCache own(solver);  // when no cache is shared
  DistanceMapCache& cache = image_cache ? *image_cache : own;
  const size_t before = cache.size();
  const MatrixXfR I = detail::cached_rows(cache, images);
  result.distance_maps += static_cast<int>(cache.size() - before);
  std::vector<int> repaired = map;
  size_t next_pool = 0;
  for (const auto& members : regions) {
    if (static_cast<int>(members.size()) < options.min_region) continue;
    const std::vector<int>& rows = pools[next_pool++];
    MatrixXfR Ar(rows.size(), n), Ir(rows.size(), n);
    for (size_t r = 0; r < rows.size(); ++r) {
      if (given)
        Ar.row(r) = anchor_maps.row(union_anchors[rows[r]]);
      else
        Ar.row(r) = A.row(rows[r]);
      Ir.row(r) = I.row(rows[r]);
    }
    // No annulus: a fold's true images can lie anywhere on the far side of the fixed curve.
    const std::vector<int> placed =
        dense_map_at(Ar, Ir, K, std::numeric_limits<double>::infinity(), members);
    for (size_t q = 0; q < members.size(); ++q) {
      if (placed[q] != map[members[q]]) ++result.repaired_vertices;
      repaired[members[q]] = placed[q];
    }
    ++result.regions;
  }
  map.swap(repaired);
}

}  // namespace

std::vector<char> wrongly_oriented_vertices(const TriMesh& mesh, const std::vector<int>& map,
                                            bool reversing, int* wrong_faces) {
  int wrong = 0;
  std::vector<char> flagged = wrong_vertices(mesh, area_weighted_vertex_normals(mesh), map, reversing, wrong);
  if (wrong_faces) *wrong_faces = wrong;
  return flagged;
}

OrientationRepairResult repair_map_orientation(const GeodesicSolver& solver, const std::vector<int>& anchors,
                                               std::vector<int>& map, bool reversing,
                                               const OrientationRepairOptions& options,
                                               const MatrixXfR& anchor_maps, DistanceMapCache* image_cache) {
  if (image_cache && &image_cache->solver() != &solver)
    throw InvalidInput("repair_map_orientation: the image cache belongs to another solver");
  const TriMesh& mesh = solver.mesh();
  const Eigen::MatrixXd normals = area_weighted_vertex_normals(mesh);
  OrientationRepairResult total;
  std::vector<char> flagged = wrong_vertices(mesh, normals, map, reversing, total.wrong_faces_before);
  total.wrong_faces_after = total.wrong_faces_before;
  for (int p = 0; p < options.passes; ++p) {
    std::vector<int> attempt = map;
    OrientationRepairResult r;
    repair_pass(solver, anchors, anchor_maps, image_cache, flagged_regions(mesh, flagged, options.dilate_rings), attempt,
                options, r);
    total.distance_maps += r.distance_maps;
    if (r.repaired_vertices == 0) break;
    int wrong = 0;
    std::vector<char> next = wrong_vertices(mesh, normals, attempt, reversing, wrong);
    // A map that is no reflection (or rotation) at all has no right way to turn: a pass that
    // leaves more faces wrongly turned is undone (a spurious octopus map: 219 -> 497).
    if (wrong >= total.wrong_faces_after) break;
    map.swap(attempt);
    flagged.swap(next);
    total.wrong_faces_after = wrong;
    total.regions += r.regions;
    total.repaired_vertices += r.repaired_vertices;
  }
  return total;
}

}  // namespace isosym
