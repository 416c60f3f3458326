// SPDX-License-Identifier: MPL-2.0
// Fixed sets: a reflection's curve (its intrinsic symmetry curve: a body's midline), as the
// zero level of a function the reflection negates; a rotation's isolated fixed points (poles).
#include "../detail/check_self_map.hpp"
#include "../detail/vertex_regions.hpp"
#include "isosym/symmetry.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

namespace isosym {

namespace {

int find_root(std::vector<int>& parent, int a) {
  while (parent[a] != a) a = parent[a] = parent[parent[a]];
  return a;
}

// The map is a dense self-map of the mesh, and sample_maps has one row per sample over its vertices.
void check_map_input(const char* what, const TriMesh& mesh, const MatrixXfR& sample_maps, const std::vector<int>& map,
                     int expected_rows) {
  const int n = mesh.num_vertices();
  detail::check_self_map(what, n, map);
  if (sample_maps.rows() == 0 || (expected_rows >= 0 && sample_maps.rows() != expected_rows) ||
      sample_maps.cols() != n)
    throw InvalidInput(std::string(what) + ": " + (expected_rows >= 0 ? std::to_string(expected_rows) + " samples, " : "") +
                       std::to_string(sample_maps.rows()) + " by " + std::to_string(sample_maps.cols()) +
                       " sample maps for " + std::to_string(n) + " vertices");
}

void check_fixed_set_input(const char* what, const TriMesh& mesh, const std::vector<int>& samples,
                           const MatrixXfR& sample_maps, const std::vector<int>& map) {
  const int n = mesh.num_vertices();
  const int M = static_cast<int>(samples.size());
  if (M == 0) throw InvalidInput(std::string(what) + ": no samples");
  check_map_input(what, mesh, sample_maps, map, M);
  for (int x : samples)
    if (x < 0 || x >= n) throw InvalidInput(std::string(what) + ": sample " + std::to_string(x) + " out of range");
}

// Per vertex, max_i |d(x_i, v) - d(x_i, g(v))|: at most d(v, g(v)) (triangle inequality), and
// within 2 R of it.
Eigen::VectorXd moved_lower_bound(const MatrixXfR& sample_maps, const std::vector<int>& map) {
  const int n = static_cast<int>(map.size());
  Eigen::VectorXd moved(n);
  for (int v = 0; v < n; ++v) {
    double worst = 0;
    for (Eigen::Index i = 0; i < sample_maps.rows(); ++i)
      worst = std::max(worst, std::abs(double(sample_maps(i, v)) - double(sample_maps(i, map[v]))));
    moved[v] = worst;
  }
  return moved;
}

}  // namespace

FixedCurve reflection_fixed_curve(const TriMesh& mesh, const std::vector<int>& samples, const MatrixXfR& sample_maps,
                                  const std::vector<int>& map, const FixedCurveOptions& options) {
  check_fixed_set_input("reflection_fixed_curve", mesh, samples, sample_maps, map);
  const int n = mesh.num_vertices();
  const int M = static_cast<int>(samples.size());
  FixedCurve curve;
  // For an isometric involution g, d(x, g(v)) - d(x, v) changes sign under v -> g(v) and
  // vanishes where g(v) = v. Summed over the samples on one side (those far from their image,
  // on the side of the sample farthest from its own), it is positive on that side.
  const auto across = [&](int i, int v) { return double(sample_maps(i, map[v])) - double(sample_maps(i, v)); };
  int farthest = 0;
  for (int i = 1; i < M; ++i)
    if (sample_maps(i, map[samples[i]]) > sample_maps(farthest, map[samples[farthest]])) farthest = i;
  const double reach = sample_maps(farthest, map[samples[farthest]]);
  for (int i = 0; i < M; ++i) {
    const double own = sample_maps(i, map[samples[i]]);
    if (own >= options.side_fraction * reach && across(farthest, samples[i]) > 0) curve.side_samples.push_back(i);
  }
  curve.side = Eigen::VectorXd::Zero(n);
  for (int v = 0; v < n; ++v) {
    double sum = 0;
    for (int i : curve.side_samples) sum += across(i, v);
    curve.side[v] = sum / std::max<size_t>(1, curve.side_samples.size());
  }
  // The map is noisy where it nearly fixes a vertex (near the curve g(v) jumps between
  // neighbours), which leaves small islands of the wrong sign: the exact side is odd under g,
  // so its noise is halved by taking the odd part, and then smoothed over one-rings.
  {
    Eigen::VectorXd odd(n);
    for (int v = 0; v < n; ++v) odd[v] = 0.5 * (curve.side[v] - curve.side[map[v]]);
    curve.side = odd;
    const auto& off = mesh.vv_offsets();
    const auto& nbr = mesh.vertex_neighbors();
    for (int it = 0; it < options.smoothing_iterations; ++it) {
      Eigen::VectorXd next(n);
      for (int v = 0; v < n; ++v) {
        double sum = curve.side[v];
        for (int e = off[v]; e < off[v + 1]; ++e) sum += curve.side[nbr[e]];
        next[v] = sum / (1 + off[v + 1] - off[v]);
      }
      curve.side.swap(next);
    }
  }
  // Marching triangles on the linear interpolation of `side`: one point per edge whose ends
  // differ in sign (a zero counts as positive, so each face crossed has two such edges).
  const auto positive = [&](int v) { return curve.side[v] >= 0; };
  std::vector<int> point_of_edge(mesh.num_edges(), -1);
  std::vector<Eigen::RowVector3d> points;
  for (int e = 0; e < mesh.num_edges(); ++e) {
    const auto [a, b] = mesh.edges()[e];
    if (positive(a) == positive(b)) continue;
    const double t = curve.side[a] / (curve.side[a] - curve.side[b]);
    point_of_edge[e] = static_cast<int>(points.size());
    points.push_back((1 - t) * mesh.V().row(a) + t * mesh.V().row(b));
  }
  for (int f = 0; f < mesh.num_faces(); ++f) {
    int ends[2], count = 0;
    for (int k = 0; k < 3; ++k) {
      const int p = point_of_edge[mesh.face_edge(f, k)];
      if (p >= 0 && count < 2) ends[count++] = p;
    }
    if (count == 2) curve.segments.push_back({ends[0], ends[1]});
  }
  // The area on each side of the zero level of side's linear interpolation: a face it crosses
  // is split there (its lone corner's triangle has area t1 t2 of the face's).
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const int c[3] = {mesh.F()(f, 0), mesh.F()(f, 1), mesh.F()(f, 2)};
    const int positives = positive(c[0]) + positive(c[1]) + positive(c[2]);
    const double area = mesh.face_areas()[f];
    if (positives == 0 || positives == 3) {
      (positives == 3 ? curve.area_positive : curve.area_negative) += area;
      continue;
    }
    int lone = 0;
    while (positive(c[lone]) == (positives == 2)) ++lone;
    const double s = curve.side[c[lone]], s1 = curve.side[c[(lone + 1) % 3]], s2 = curve.side[c[(lone + 2) % 3]];
    const double corner = area * (s / (s - s1)) * (s / (s - s2));
    (positives == 1 ? curve.area_positive : curve.area_negative) += corner;
    (positives == 1 ? curve.area_negative : curve.area_positive) += area - corner;
  }
  // Pieces, and the islands among them dropped.
  const int P = static_cast<int>(points.size());
  std::vector<int> parent(P);
  std::iota(parent.begin(), parent.end(), 0);
  for (const auto& s : curve.segments) parent[find_root(parent, s[0])] = find_root(parent, s[1]);
  std::vector<double> piece_length(P, 0.0);
  for (const auto& s : curve.segments) piece_length[find_root(parent, s[0])] += (points[s[0]] - points[s[1]]).norm();
  const double longest = P > 0 ? *std::max_element(piece_length.begin(), piece_length.end()) : 0.0;
  std::vector<int> new_index(P, -1);
  std::vector<Eigen::RowVector3d> kept;
  for (int p = 0; p < P; ++p) {
    const int root = find_root(parent, p);
    if (piece_length[root] < options.min_piece_fraction * longest) continue;
    new_index[p] = static_cast<int>(kept.size());
    kept.push_back(points[p]);
    if (root == p) ++curve.components;
  }
  std::vector<std::array<int, 2>> segments;
  for (const auto& s : curve.segments) {
    if (new_index[s[0]] < 0) continue;
    segments.push_back({new_index[s[0]], new_index[s[1]]});
    curve.length += (points[s[0]] - points[s[1]]).norm();
  }
  curve.segments.swap(segments);
  curve.points.resize(static_cast<Eigen::Index>(kept.size()), 3);
  for (size_t p = 0; p < kept.size(); ++p) curve.points.row(static_cast<Eigen::Index>(p)) = kept[p];
  return curve;
}

std::vector<FixedPoint> rotation_fixed_points(const TriMesh& mesh, const std::vector<int>& samples,
                                              const MatrixXfR& sample_maps, const std::vector<int>& map,
                                              double covering_radius, const FixedPointOptions& options) {
  check_fixed_set_input("rotation_fixed_points", mesh, samples, sample_maps, map);
  const int n = mesh.num_vertices();
  // Small only near a fixed point.
  const Eigen::VectorXd moved = moved_lower_bound(sample_maps, map);
  const double limit = options.radius_factor * covering_radius;
  // Connected regions below the limit; each holds one fixed point, where the vertex and its
  // image are closest.
  std::vector<char> near(n);
  for (int v = 0; v < n; ++v) near[v] = moved[v] <= limit;
  std::vector<FixedPoint> points;
  for (const std::vector<int>& region : detail::flagged_vertex_regions(mesh, near)) {
    int best = region[0];
    double best_gap = std::numeric_limits<double>::infinity();
    for (int v : region) {
      const double gap = (mesh.V().row(v) - mesh.V().row(map[v])).norm();
      if (gap < best_gap || (gap == best_gap && moved[v] < moved[best])) best = v, best_gap = gap;
    }
    points.push_back({best, moved[best], static_cast<int>(region.size())});
  }
  std::sort(points.begin(), points.end(), [](const FixedPoint& a, const FixedPoint& b) {
    return a.region_vertices != b.region_vertices ? a.region_vertices > b.region_vertices : a.vertex < b.vertex;
  });
  return points;
}

double map_fixed_patch_fraction(const TriMesh& mesh, const MatrixXfR& sample_maps, const std::vector<int>& map,
                                double tolerance) {
  return map_fixed_patch_fraction(mesh, sample_maps, map, tolerance, area_weighted_vertex_normals(mesh));
}

double map_fixed_patch_fraction(const TriMesh& mesh, const MatrixXfR& sample_maps, const std::vector<int>& map,
                                double tolerance, const Eigen::MatrixXd& vertex_normals) {
  if (mesh.num_faces() == 0 || !(mesh.total_area() > 0)) {
    check_map_input("map_fixed_patch_fraction", mesh, sample_maps, map, -1);
    return 0;
  }
  const std::vector<char> fixed = map_fixed_faces(mesh, sample_maps, map, tolerance, vertex_normals);
  double kept = 0;
  for (int f = 0; f < mesh.num_faces(); ++f)
    if (fixed[f]) kept += mesh.face_areas()[f];
  return kept / mesh.total_area();
}

std::vector<char> map_fixed_faces(const TriMesh& mesh, const MatrixXfR& sample_maps, const std::vector<int>& map,
                                  double tolerance, const Eigen::MatrixXd& vertex_normals) {
  check_map_input("map_fixed_faces", mesh, sample_maps, map, -1);
  if (vertex_normals.rows() != mesh.num_vertices() || vertex_normals.cols() != 3)
    throw InvalidInput("map_fixed_faces: " + std::to_string(vertex_normals.rows()) + " vertex normals for " +
                       std::to_string(mesh.num_vertices()) + " vertices");
  const Eigen::VectorXd moved = moved_lower_bound(sample_maps, map);
  const auto& V = mesh.V();
  const auto& F = mesh.F();
  // The turning sense of a triangle against the surface normal at its first corner (intrinsic:
  // a reflection reverses it even where it moves nothing, on its curve).
  const auto turning = [&](int p, int q, int r) {
    const Eigen::Vector3d xp = V.row(p), xq = V.row(q), xr = V.row(r), np = vertex_normals.row(p);
    return np.dot((xq - xp).cross(xr - xp));
  };
  std::vector<char> fixed(mesh.num_faces(), 0);
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const int a = F(f, 0), b = F(f, 1), c = F(f, 2);
    if (moved[a] >= tolerance || moved[b] >= tolerance || moved[c] >= tolerance) continue;
    fixed[f] = turning(a, b, c) * turning(map[a], map[b], map[c]) > 0;
  }
  return fixed;
}

}  // namespace isosym
