// SPDX-License-Identifier: MPL-2.0
// Carrying self-maps from a simplified mesh back to the full one.
#include "../detail/closest_point.hpp"
#include "isosym/baselines.hpp"
#include "isosym/gmds.hpp"
#include "isosym/symmetry.hpp"

#include <string>

namespace isosym {

using detail::closest_barycentric;

SelfMapTransfer::SelfMapTransfer(const TriMesh& coarse, const TriMesh& fine) : coarse_(&coarse) {
  const int n = fine.num_vertices();
  face_.resize(n);
  bary_.resize(n);
  // Each fine vertex's closest point on the coarse surface, sought among the faces round its
  // nearest coarse vertex (the simplification keeps the surface within a fraction of an edge).
  // Every coarse vertex has a face: an isolated one would be a component of its own, and
  // detect_symmetries_with does not use a copy with more components than the mesh.
  const NearestRowSearch coarse_vertices(coarse.V());
  const std::vector<int> nearest = coarse_vertices.query(fine.V());
#pragma omp parallel for schedule(static)
  for (int v = 0; v < n; ++v) {
    const Eigen::Vector3d p = fine.V().row(v).transpose();
    double best = std::numeric_limits<double>::infinity();
    const int u = nearest[v];
    for (int k = coarse.vf_offsets()[u]; k < coarse.vf_offsets()[u + 1]; ++k) {
      const int f = coarse.vertex_faces()[k];
      const Eigen::Vector3d a = coarse.V().row(coarse.F()(f, 0)).transpose(),
                            b = coarse.V().row(coarse.F()(f, 1)).transpose(),
                            c = coarse.V().row(coarse.F()(f, 2)).transpose();
      const Eigen::Vector3d w = closest_barycentric(p, a, b, c);
      const double d = (w[0] * a + w[1] * b + w[2] * c - p).squaredNorm();
      if (d < best) {
        best = d;
        face_[v] = f;
        bary_[v] = w;
      }
    }
  }
  fine_vertices_ = std::make_unique<NearestRowSearch>(fine.V());
}

SelfMapTransfer::~SelfMapTransfer() = default;

std::vector<int> SelfMapTransfer::operator()(const std::vector<int>& coarse_map) const {
  const TriMesh& coarse = *coarse_;
  if (static_cast<int>(coarse_map.size()) != coarse.num_vertices())
    throw InvalidInput("transfer of a self-map: " + std::to_string(coarse_map.size()) + " images for " +
                       std::to_string(coarse.num_vertices()) + " coarse vertices");
  for (int g : coarse_map)
    if (g < 0 || g >= coarse.num_vertices())
      throw InvalidInput("transfer of a self-map: image " + std::to_string(g) + " out of range");
  Eigen::MatrixXd positions(coarse.num_vertices(), 3);
  for (int u = 0; u < coarse.num_vertices(); ++u) positions.row(u) = coarse.V().row(coarse_map[u]);
  return carry_positions(positions);
}

std::vector<int> SelfMapTransfer::operator()(const std::vector<SurfacePoint>& coarse_images) const {
  const TriMesh& coarse = *coarse_;
  if (static_cast<int>(coarse_images.size()) != coarse.num_vertices())
    throw InvalidInput("transfer of a self-map: " + std::to_string(coarse_images.size()) + " images for " +
                       std::to_string(coarse.num_vertices()) + " coarse vertices");
  Eigen::MatrixXd positions(coarse.num_vertices(), 3);
  for (int u = 0; u < coarse.num_vertices(); ++u) {
    if (coarse_images[u].face < 0 || coarse_images[u].face >= coarse.num_faces())
      throw InvalidInput("transfer of a self-map: image face " + std::to_string(coarse_images[u].face) + " out of range");
    positions.row(u) = point_position(coarse, coarse_images[u]).transpose();
  }
  return carry_positions(positions);
}

std::vector<int> SelfMapTransfer::carry_positions(const Eigen::MatrixXd& image_positions) const {
  // The image of a fine vertex: the blend, with its barycentric coordinates, of the images of
  // its coarse face's corners, then the nearest fine vertex to that point.
  const TriMesh& coarse = *coarse_;
  const int n = static_cast<int>(face_.size());
  Eigen::MatrixXd target(n, 3);
  for (int v = 0; v < n; ++v) {
    Eigen::RowVector3d x = Eigen::RowVector3d::Zero();
    for (int k = 0; k < 3; ++k) x += bary_[v][k] * image_positions.row(coarse.F()(face_[v], k));
    target.row(v) = x;
  }
  return fine_vertices_->query(target);
}

Eigen::VectorXd SelfMapTransfer::interpolate(const Eigen::VectorXd& coarse_values) const {
  const TriMesh& coarse = *coarse_;
  if (coarse_values.size() != coarse.num_vertices())
    throw InvalidInput("interpolation from the simplified mesh: " + std::to_string(coarse_values.size()) +
                       " values for " + std::to_string(coarse.num_vertices()) + " coarse vertices");
  const int n = static_cast<int>(face_.size());
  Eigen::VectorXd out(n);
  for (int v = 0; v < n; ++v) {
    double x = 0;
    for (int k = 0; k < 3; ++k) x += bary_[v][k] * coarse_values[coarse.F()(face_[v], k)];
    out[v] = x;
  }
  return out;
}

std::vector<int> SelfMapTransfer::nearest_fine_vertices(const Eigen::MatrixXd& points) const {
  return fine_vertices_->query(points);
}

}  // namespace isosym
