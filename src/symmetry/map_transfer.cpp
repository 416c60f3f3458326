// SPDX-License-Identifier: MPL-2.0
// Carrying self-maps from a simplified mesh back to the full one.
#include "../detail/closest_point.hpp"
#include "isosym/baselines.hpp"
#include "isosym/gmds.hpp"
#include "isosym/symmetry.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace isosym {

using detail::closest_barycentric;

SelfMapTransfer::SelfMapTransfer(const TriMesh& coarse, const TriMesh& fine) : coarse_(&coarse) {
  const int n = fine.num_vertices();
  face_.resize(n);
  bary_.resize(n);
  // Each fine vertex's closest point on the coarse surface, sought among the faces that face
  // its way round the face nearest to it by position and normal. On a thin slab (a table top)
  // the nearest coarse vertex by position alone is often on the other side: a flat top keeps
  // few, far vertices, its underside many (SHREC'07 table 142 at 5000 of its 9802 vertices:
  // 2377 fine vertices), and a map carried from there tears. So the faces are found through
  // points spread over each (about one per square mean edge length), with the face's normal.
  const double scale = coarse.num_edges() > 0 ? coarse.edge_lengths().mean() : 1.0;
  const Eigen::MatrixXd fine_normals = area_weighted_vertex_normals(fine);
  std::vector<int> point_face;
  std::vector<Eigen::Matrix<double, 1, 6>> points;
  for (int f = 0; f < coarse.num_faces(); ++f) {
    const Eigen::RowVector3d a = coarse.V().row(coarse.F()(f, 0)), b = coarse.V().row(coarse.F()(f, 1)),
                             c = coarse.V().row(coarse.F()(f, 2));
    Eigen::RowVector3d normal = (b - a).cross(c - a);
    normal = normal.norm() > 0 ? Eigen::RowVector3d(normal.normalized()) : Eigen::RowVector3d::Zero();
    const double longest = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
    const int L = std::max(1, static_cast<int>(std::ceil(longest / scale)));
    for (int i = 0; i < L; ++i)
      for (int j = 0; i + j < L; ++j) {  // the centroids of the L² /2 upright sub-triangles
        const double w0 = (i + 1.0 / 3) / L, w1 = (j + 1.0 / 3) / L;
        Eigen::Matrix<double, 1, 6> key;
        key.head<3>() = w0 * a + w1 * b + (1 - w0 - w1) * c;
        key.tail<3>() = scale * normal;
        points.push_back(key);
        point_face.push_back(f);
      }
  }
  Eigen::MatrixXd coarse_keys(static_cast<Eigen::Index>(points.size()), 6), fine_keys(n, 6);
  for (size_t k = 0; k < points.size(); ++k) coarse_keys.row(static_cast<Eigen::Index>(k)) = points[k];
  fine_keys.leftCols<3>() = fine.V();
  fine_keys.rightCols<3>() = scale * fine_normals;
  const std::vector<int> nearest = NearestRowSearch(coarse_keys).query(fine_keys);
#pragma omp parallel for schedule(static)
  for (int v = 0; v < n; ++v) {
    const Eigen::Vector3d p = fine.V().row(v).transpose();
    const Eigen::Vector3d normal = fine_normals.row(v).transpose();
    const int near_face = point_face[nearest[v]];
    // The faces round the nearest face's corners; turned away only if none faces v's way.
    for (const bool facing_only : {true, false}) {
      double best = std::numeric_limits<double>::infinity();
      for (int corner = 0; corner < 3; ++corner) {
        const int u = coarse.F()(near_face, corner);
        for (int k = coarse.vf_offsets()[u]; k < coarse.vf_offsets()[u + 1]; ++k) {
          const int f = coarse.vertex_faces()[k];
          const Eigen::Vector3d a = coarse.V().row(coarse.F()(f, 0)).transpose(),
                                b = coarse.V().row(coarse.F()(f, 1)).transpose(),
                                c = coarse.V().row(coarse.F()(f, 2)).transpose();
          if (facing_only && (b - a).cross(c - a).dot(normal) <= 0) continue;
          const Eigen::Vector3d w = closest_barycentric(p, a, b, c);
          const double d = (w[0] * a + w[1] * b + w[2] * c - p).squaredNorm();
          if (d < best) {
            best = d;
            face_[v] = f;
            bary_[v] = w;
          }
        }
      }
      if (best < std::numeric_limits<double>::infinity()) break;
    }
  }
  // The images are snapped to fine vertices the same way, by position and normal.
  coarse_normals_ = area_weighted_vertex_normals(coarse);
  normal_scale_ = scale;
  fine_vertices_ = std::make_unique<NearestRowSearch>(fine_keys);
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
  Eigen::MatrixXd images(coarse.num_vertices(), 6);
  for (int u = 0; u < coarse.num_vertices(); ++u) {
    images.block<1, 3>(u, 0) = coarse.V().row(coarse_map[u]);
    images.block<1, 3>(u, 3) = normal_scale_ * coarse_normals_.row(coarse_map[u]);
  }
  return carry_images(images);
}

std::vector<int> SelfMapTransfer::operator()(const std::vector<SurfacePoint>& coarse_images) const {
  const TriMesh& coarse = *coarse_;
  if (static_cast<int>(coarse_images.size()) != coarse.num_vertices())
    throw InvalidInput("transfer of a self-map: " + std::to_string(coarse_images.size()) + " images for " +
                       std::to_string(coarse.num_vertices()) + " coarse vertices");
  return carry_images(keys_of(coarse_images));
}

Eigen::MatrixXd SelfMapTransfer::keys_of(const std::vector<SurfacePoint>& coarse_points) const {
  const TriMesh& coarse = *coarse_;
  Eigen::MatrixXd keys(static_cast<Eigen::Index>(coarse_points.size()), 6);
  for (size_t j = 0; j < coarse_points.size(); ++j) {
    const SurfacePoint& p = coarse_points[j];
    if (p.face < 0 || p.face >= coarse.num_faces())
      throw InvalidInput("transfer of a self-map: image face " + std::to_string(p.face) + " out of range");
    Eigen::RowVector3d normal = Eigen::RowVector3d::Zero();
    for (int k = 0; k < 3; ++k) normal += p.bary[k] * coarse_normals_.row(coarse.F()(p.face, k));
    keys.block<1, 3>(static_cast<Eigen::Index>(j), 0) = point_position(coarse, p).transpose();
    keys.block<1, 3>(static_cast<Eigen::Index>(j), 3) = normal_scale_ * normal.normalized();
  }
  return keys;
}

std::vector<int> SelfMapTransfer::carry_images(const Eigen::MatrixXd& image_keys) const {
  // The image of a fine vertex: the blend, with its barycentric coordinates, of the images
  // (position and normal) of its coarse face's corners, then the fine vertex nearest to that.
  const TriMesh& coarse = *coarse_;
  const int n = static_cast<int>(face_.size());
  Eigen::MatrixXd target(n, 6);
  for (int v = 0; v < n; ++v) {
    Eigen::RowVectorXd x = Eigen::RowVectorXd::Zero(6);
    for (int k = 0; k < 3; ++k) x += bary_[v][k] * image_keys.row(coarse.F()(face_[v], k));
    const double length = x.tail<3>().norm();
    if (length > 0) x.tail<3>() *= normal_scale_ / length;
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

std::vector<int> SelfMapTransfer::nearest_fine_vertices(const std::vector<SurfacePoint>& coarse_points) const {
  return fine_vertices_->query(keys_of(coarse_points));
}

}  // namespace isosym
