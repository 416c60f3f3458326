// SPDX-License-Identifier: MPL-2.0
// Geodesic distances by fast marching on triangulated domains (Kimmel & Sethian 1998).
#pragma once

#include "isosym/common.hpp"
#include "isosym/mesh.hpp"

#include <Eigen/Core>

#include <limits>
#include <memory>
#include <vector>

namespace isosym {

/// A point on the surface: face index and barycentric coordinates (summing to 1).
struct SurfacePoint {
  int face = -1;
  Eigen::Vector3d bary = Eigen::Vector3d(1, 0, 0);
};

struct FastMarchingOptions {
  /// Stop once the front passes this distance (absolute units); farther vertices get +inf.
  double stop_radius = std::numeric_limits<double>::infinity();
};

/// Fast-marching geodesic distance solver. Precomputes per-corner update data once (including
/// the unfolding that splits obtuse angles into acute virtual triangles), then answers many
/// queries; const methods are thread-safe (each thread uses its own scratch buffers).
class GeodesicSolver {
 public:
  explicit GeodesicSolver(const TriMesh& mesh);
  ~GeodesicSolver();
  GeodesicSolver(GeodesicSolver&&) noexcept;
  GeodesicSolver& operator=(GeodesicSolver&&) noexcept;

  const TriMesh& mesh() const { return *mesh_; }

  /// Distance from the nearest of `sources` (vertex indices) to every vertex.
  /// \throws InvalidInput on an empty list or an index out of range.
  Eigen::VectorXd distances_from(const std::vector<int>& sources,
                                 const FastMarchingOptions& options = {}) const;
  /// Same, writing into `out` (#V), avoiding an allocation.
  void distances_from(const std::vector<int>& sources, double* out,
                      const FastMarchingOptions& options = {}) const;
  /// Distance from a surface point (the three corners start at their Euclidean distance).
  Eigen::VectorXd distances_from_point(const SurfacePoint& point,
                                       const FastMarchingOptions& options = {}) const;

  /// M by #V float matrix; row r = distances from sources[r]. Parallel over sources (OpenMP).
  MatrixXfR distance_matrix(const std::vector<int>& sources, const ProgressFn& progress = {},
                            const FastMarchingOptions& options = {}) const;

  struct Target;  // implementation details (public so the .cpp can use them in helpers)
  struct Corner;
  struct Scratch;

 private:
  void march(const std::vector<int>& sources, const std::vector<double>& initial, double* out,
             double stop_radius) const;

  const TriMesh* mesh_ = nullptr;
  std::vector<int> target_offsets_;  // per vertex: the neighbours it updates
  std::vector<Target> targets_;      // each with its edge update and its triangle updates
  std::vector<Corner> corners_;
  std::vector<int> corner_offsets_;  // per vertex: where its triangle updates start
};

/// Vertex distance maps computed on demand and kept (SPEC §4: never an n×n matrix; only the
/// maps of vertices that refinement actually touches). `prefetch` fills missing maps in
/// parallel; lookups are then read-only.
class DistanceMapCache {
 public:
  explicit DistanceMapCache(const GeodesicSolver& solver)
      : solver_(&solver), row_(solver.mesh().num_vertices(), nullptr) {}
  const GeodesicSolver& solver() const { return *solver_; }
  /// Computes (in parallel) the maps of the listed vertices that are not cached yet.
  void prefetch(const std::vector<int>& vertices);
  /// Prefetches what interpolated distances from these points read: the maps of their face
  /// corners with non-zero barycentric weight (a point on a vertex needs one map, not three).
  void prefetch_points(const std::vector<SurfacePoint>& points);
  /// Stores an already computed map of vertex v (e.g. the farthest-point samples' maps).
  void insert(int v, const float* map);
  /// Map of vertex v (computed now if missing; not thread-safe then).
  const float* map(int v);
  bool has(int v) const { return v >= 0 && v < static_cast<int>(row_.size()) && row_[v] != nullptr; }
  /// A surface point's interpolated distance map: the cached maps of its face corners with
  /// non-zero barycentric weight. Gathered once, it serves many lookups (GMDS's O(M²) loops).
  struct PointMaps {
    const float* map[3];
    double weight[3];
    int count = 0;
    /// Interpolated distance to vertex w.
    double to_vertex(int w) const {
      double d = 0;
      for (int b = 0; b < count; ++b) d += weight[b] * map[b][w];
      return d;
    }
  };
  /// \pre the corners' maps are cached (prefetch_points).
  PointMaps point_maps(const SurfacePoint& p) const;
  /// Interpolated distance from surface point p to vertex w: barycentric blend of the maps of
  /// p's face corners. \pre the corners' maps are cached (prefetch).
  double to_vertex(const SurfacePoint& p, int w) const { return point_maps(p).to_vertex(w); }
  /// Interpolated distance between two surface points (bilinear in both barycentrics).
  double between(const SurfacePoint& p, const SurfacePoint& q) const { return between(point_maps(p), q); }
  double between(const PointMaps& p, const SurfacePoint& q) const;
  /// Writes the interpolated distance from p to every vertex into out (#V).
  void point_map(const SurfacePoint& p, float* out) const;
  size_t size() const { return count_; }

 private:
  const float* cached(int v) const { return row_[v]; }
  float* new_map();  // storage for one more map, never moved
  struct FreeSlab {
    void operator()(float* p) const;
  };
  const GeodesicSolver* solver_;
  // Per vertex, its cached map or null: a flat table, because interpolated geodesics look maps
  // up in GMDS's innermost loop (a hash lookup there cost 13% of a detection).
  std::vector<const float*> row_;
  // The maps live in slabs of many maps each, on huge pages where the system allows: a
  // detection caches 1000-2700 maps of 20 kB, and the GMDS loops read them at random.
  std::vector<std::unique_ptr<float[], FreeSlab>> slabs_;
  size_t slab_maps_ = 0, slab_used_ = 0, count_ = 0;
};

/// One-off convenience: distances from `sources` on (V, F).
Eigen::VectorXd geodesic_distances_from(const MatrixV& V, const MatrixF& F,
                                        const std::vector<int>& sources,
                                        const FastMarchingOptions& options = {});

/// Geodesic Voronoi cells: per vertex, the position in `seeds` of its geodesically nearest seed
/// (ties go to the earlier seed; a vertex no seed reaches gets -1). Regions from landmarks, for
/// paired-region asymmetry when no segmentation is at hand.
/// \throws InvalidInput on an empty list or a seed out of range.
std::vector<int> geodesic_voronoi_labels(const GeodesicSolver& solver, const std::vector<int>& seeds,
                                         const ProgressFn& progress = {});

/// Dijkstra on the edge graph (an upper bound of the geodesic distance; test oracle and
/// benchmark baseline).
Eigen::VectorXd edge_dijkstra_distances_from(const TriMesh& mesh, const std::vector<int>& sources);

/// Approximate geodesic diameter: the largest distance found by a few double sweeps.
double approximate_geodesic_diameter(const GeodesicSolver& solver, int sweeps = 3);

}  // namespace isosym
