// SPDX-License-Identifier: MPL-2.0
// Extrinsic asymmetry: the motion of space that best realises an intrinsic symmetry, how far
// each vertex's partner lies from where that motion puts it, and the shape's symmetric part.
#include "../detail/check_self_map.hpp"
#include "../detail/closest_point.hpp"
#include "isosym/symmetry.hpp"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>
#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace isosym {

namespace {

// The motion T minimising Σ a_v |T(x_v) − y_v|²: a mirror through a plane, or (Kabsch) a
// rotation, or a rotation-reflection when `reversing`.
void fit_motion(const Eigen::MatrixXd& X, const Eigen::MatrixXd& Y, const Eigen::VectorXd& a, bool reversing,
                bool mirror_plane, RigidSymmetryFit& fit) {
  const double W = a.sum();
  const Eigen::Vector3d cx = (X.transpose() * a) / W, cy = (Y.transpose() * a) / W;
  // Σ a (x − cx)(y − cy)ᵀ
  const Eigen::Matrix3d cross = (X.rowwise() - cx.transpose()).transpose() * a.asDiagonal() *
                                (Y.rowwise() - cy.transpose());
  if (reversing && mirror_plane) {
    // T(x) = x − 2(n·x − c) n. Σ a |T x − y|² = const + 4 nᵀ [sym(Σ a x yᵀ) − W s sᵀ] n with
    // s the mean of the midpoints (x + y)/2 and c = n·s at the optimum: n is the eigenvector
    // of the least eigenvalue of that 3×3 matrix.
    const Eigen::Vector3d s = 0.5 * (cx + cy);
    const Eigen::Matrix3d xy = cross + W * cx * cy.transpose();  // Σ a x yᵀ
    const Eigen::Matrix3d Q = 0.5 * (xy + xy.transpose()) - W * s * s.transpose();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(Q);
    Eigen::Vector3d normal = eig.eigenvectors().col(0);
    // A stable sign: the largest component positive, so the same plane reads the same.
    Eigen::Index big;
    normal.cwiseAbs().maxCoeff(&big);
    if (normal[big] < 0) normal = -normal;
    fit.plane = true;
    fit.plane_normal = normal;
    fit.plane_offset = normal.dot(s);
    fit.linear = Eigen::Matrix3d::Identity() - 2 * normal * normal.transpose();
    fit.translation = 2 * fit.plane_offset * normal;
  } else {
    // R = U diag(1, 1, ±1) Vᵀ from the SVD of Σ a (y − cy)(x − cx)ᵀ, det R = −1 when reversing.
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(cross.transpose(), Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
    const double want = reversing ? -1.0 : 1.0;
    if ((svd.matrixU() * svd.matrixV().transpose()).determinant() * want < 0) D(2, 2) = -1;
    fit.plane = false;
    fit.linear = svd.matrixU() * D * svd.matrixV().transpose();
    fit.translation = cy - fit.linear * cx;
  }
}

// The closest point to p on the faces within two rings of vertex g. Each face is tried once:
// `seen` holds a stamp per face, and `stamp` must differ from every earlier call's (the walk
// reaches most faces of the two rings three to four times).
Eigen::Vector3d closest_near(const TriMesh& mesh, int g, const Eigen::Vector3d& p, std::vector<int>& seen, int stamp) {
  const auto& V = mesh.V();
  const auto& F = mesh.F();
  double best = std::numeric_limits<double>::infinity();
  Eigen::Vector3d out = V.row(g).transpose();
  for (int i = mesh.vf_offsets()[g]; i < mesh.vf_offsets()[g + 1]; ++i)
    for (int c = 0; c < 3; ++c) {
      const int w = F(mesh.vertex_faces()[i], c);
      for (int j = mesh.vf_offsets()[w]; j < mesh.vf_offsets()[w + 1]; ++j) {
        const int f = mesh.vertex_faces()[j];
        if (seen[f] == stamp) continue;
        seen[f] = stamp;
        const Eigen::Vector3d a = V.row(F(f, 0)).transpose(), b = V.row(F(f, 1)).transpose(),
                              cc = V.row(F(f, 2)).transpose();
        const Eigen::Vector3d w3 = detail::closest_barycentric(p, a, b, cc);
        const Eigen::Vector3d q = w3[0] * a + w3[1] * b + w3[2] * cc;
        const double d = (q - p).squaredNorm();
        if (d < best) {
          best = d;
          out = q;
        }
      }
    }
  return out;
}

// Signed distance to a triangle mesh: the closest point from an AABB tree (CGAL), the sign
// from the angle-weighted pseudo-normal of the face, edge or vertex it lies on (Bærentzen and
// Aanæs 2005), so that points off an edge or a corner get a consistent side.
class SignedSurfaceDistance {
 public:
  explicit SignedSurfaceDistance(const TriMesh& mesh) : mesh_(mesh) {
    const auto& V = mesh.V();
    const auto& F = mesh.F();
    const int m = mesh.num_faces();
    const auto point = [&](int v) { return Point(V(v, 0), V(v, 1), V(v, 2)); };
    triangles_.reserve(m);
    for (int f = 0; f < m; ++f) triangles_.emplace_back(point(F(f, 0)), point(F(f, 1)), point(F(f, 2)));
    tree_ = std::make_unique<Tree>(triangles_.begin(), triangles_.end());
    tree_->accelerate_distance_queries();  // built now: the queries below run in parallel
    face_normals_.resize(m, 3);
    vertex_normals_ = Eigen::MatrixXd::Zero(mesh.num_vertices(), 3);
    for (int f = 0; f < m; ++f) {
      const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
      const Eigen::Vector3d cross = (b - a).cross(c - a);
      const double len = cross.norm();
      const Eigen::Vector3d nf = len > 0 ? Eigen::Vector3d(cross / len) : Eigen::Vector3d::Zero();
      face_normals_.row(f) = nf;
      const Eigen::Vector3d p[3] = {a, b, c};
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3d e1 = p[(k + 1) % 3] - p[k], e2 = p[(k + 2) % 3] - p[k];
        const double angle = std::atan2(e1.cross(e2).norm(), e1.dot(e2));
        vertex_normals_.row(F(f, k)) += angle * nf;
      }
    }
  }

  double operator()(const Eigen::Vector3d& p) const {
    const auto hit = tree_->closest_point_and_primitive(Point(p[0], p[1], p[2]));
    const int f = static_cast<int>(hit.second - triangles_.begin());
    const auto& V = mesh_.V();
    const auto& F = mesh_.F();
    const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    const Eigen::Vector3d w = detail::closest_barycentric(p, a, b, c);
    const Eigen::Vector3d q = w[0] * a + w[1] * b + w[2] * c;
    // Which feature of face f the closest point lies on: inside, an edge (one weight 0) or a corner.
    constexpr double tiny = 1e-12;
    const int zeros = (w[0] <= tiny) + (w[1] <= tiny) + (w[2] <= tiny);
    Eigen::Vector3d normal = face_normals_.row(f);
    if (zeros == 2) {
      for (int k = 0; k < 3; ++k)
        if (w[k] > tiny) normal = vertex_normals_.row(F(f, k));
    } else if (zeros == 1) {
      int u = -1, v = -1;
      for (int k = 0; k < 3; ++k)
        if (w[k] > tiny) (u < 0 ? u : v) = F(f, k);
      normal = edge_normal(u, v);
    }
    const double d = (p - q).norm();
    return (p - q).dot(normal) < 0 ? -d : d;
  }

 private:
  using K = CGAL::Simple_cartesian<double>;
  using Point = K::Point_3;
  using Triangles = std::vector<K::Triangle_3>;
  using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, CGAL::AABB_triangle_primitive<K, Triangles::const_iterator>>>;

  // The sum of the normals of the faces sharing edge (u, v): one face on a boundary.
  Eigen::Vector3d edge_normal(int u, int v) const {
    Eigen::Vector3d n = Eigen::Vector3d::Zero();
    for (int i = mesh_.vf_offsets()[u]; i < mesh_.vf_offsets()[u + 1]; ++i) {
      const int f = mesh_.vertex_faces()[i];
      if (mesh_.F()(f, 0) == v || mesh_.F()(f, 1) == v || mesh_.F()(f, 2) == v) n += face_normals_.row(f);
    }
    return n;
  }

  const TriMesh& mesh_;
  Triangles triangles_;
  std::unique_ptr<Tree> tree_;
  Eigen::MatrixXd face_normals_, vertex_normals_;
};

// fit_rigid_symmetry, with the surface's distance tree built on first need and kept in
// `surface` for the next fit.
RigidSymmetryFit fit_one(const TriMesh& mesh, const std::vector<int>& map, bool orientation_reversing,
                         bool mirror_plane, const RigidSymmetryOptions& options,
                         std::unique_ptr<SignedSurfaceDistance>& surface) {
  detail::check_self_map("fit_rigid_symmetry", mesh.num_vertices(), map);
  if (options.surface_steps < 0) throw InvalidInput("fit_rigid_symmetry: surface_steps must be >= 0");
  const int n = mesh.num_vertices();
  const Eigen::MatrixXd X = mesh.V();
  const Eigen::VectorXd& a = mesh.vertex_areas();
  if (!(a.sum() > 0)) throw InvalidInput("fit_rigid_symmetry: the mesh has no area");
  RigidSymmetryFit fit;
  bool identity = !orientation_reversing;
  for (int v = 0; v < n && identity; ++v) identity = map[v] == v;
  if (identity) {  // exact as it stands: no fit, no surface steps
    fit.partners = X;
    fit.mirror_distance = Eigen::VectorXd::Zero(n);
    fit.max_vertex = n > 0 ? 0 : -1;
    if (options.surface_distance) {
      fit.surface_distance = Eigen::VectorXd::Zero(n);
      fit.surface_max_vertex = fit.max_vertex;
    }
    return fit;
  }
  Eigen::MatrixXd Y(n, 3);
  for (int v = 0; v < n; ++v) Y.row(v) = X.row(map[v]);
  fit_motion(X, Y, a, orientation_reversing, mirror_plane, fit);
  // A vertex map rounds each partner to a vertex, a fraction of an edge off (cone3's mirrors:
  // 0.011 of the diameter, on a surface mirror-symmetric to 1e-6). So the partners are then
  // taken on the surface near them, nearest to where T puts each vertex, and T fitted again
  // (point-to-surface ICP steps, the correspondence held by the map).
  const auto moved = [&](int v) { return Eigen::Vector3d(fit.linear * X.row(v).transpose() + fit.translation); };
  const auto partners_on_surface = [&] {
#pragma omp parallel
    {
      std::vector<int> seen(mesh.num_faces(), -1);
#pragma omp for schedule(static)
      for (int v = 0; v < n; ++v) Y.row(v) = closest_near(mesh, map[v], moved(v), seen, v).transpose();
    }
  };
  if (options.surface_steps > 0) {
    partners_on_surface();
    for (int step = 0; step < options.surface_steps; ++step) {
      fit_motion(X, Y, a, orientation_reversing, mirror_plane, fit);
      partners_on_surface();  // the distances below are to the last fit's partners
    }
  }
  fit.partners = std::move(Y);
  fit.mirror_distance.resize(n);
  for (int v = 0; v < n; ++v) fit.mirror_distance[v] = (moved(v) - fit.partners.row(v).transpose()).norm();
  fit.rms = std::sqrt(a.dot(fit.mirror_distance.cwiseAbs2()) / a.sum());
  Eigen::Index at = 0;
  fit.max = n > 0 ? fit.mirror_distance.maxCoeff(&at) : 0.0;
  fit.max_vertex = static_cast<int>(at);
  if (options.surface_distance) {
    if (!surface) surface = std::make_unique<SignedSurfaceDistance>(mesh);
    fit.surface_distance.resize(n);
#pragma omp parallel for schedule(static)
    for (int v = 0; v < n; ++v) fit.surface_distance[v] = (*surface)(moved(v));
    fit.surface_rms = std::sqrt(a.dot(fit.surface_distance.cwiseAbs2()) / a.sum());
    fit.surface_max = n > 0 ? fit.surface_distance.cwiseAbs().maxCoeff(&at) : 0.0;
    fit.surface_max_vertex = static_cast<int>(at);
  }
  return fit;
}

}  // namespace

RigidSymmetryFit fit_rigid_symmetry(const TriMesh& mesh, const std::vector<int>& map, bool orientation_reversing,
                                    bool mirror_plane, const RigidSymmetryOptions& options) {
  std::unique_ptr<SignedSurfaceDistance> surface;
  return fit_one(mesh, map, orientation_reversing, mirror_plane, options, surface);
}

std::vector<RigidSymmetryFit> fit_rigid_symmetries(const TriMesh& mesh, const SymmetryResult& result,
                                                   const RigidSymmetryOptions& options) {
  std::vector<RigidSymmetryFit> fits;
  std::unique_ptr<SignedSurfaceDistance> surface;  // one tree for every element
  for (const Symmetry& s : result.symmetries)
    fits.push_back(fit_one(mesh, s.map, s.orientation_reversing, s.orientation_reversing && s.order == 2,
                           options, surface));
  return fits;
}

Eigen::MatrixXd symmetrized_positions(const TriMesh& mesh, const std::vector<RigidSymmetryFit>& fits) {
  const int n = mesh.num_vertices();
  if (fits.empty()) throw InvalidInput("symmetrized_positions: no fits");
  for (const RigidSymmetryFit& f : fits)
    if (f.partners.rows() != n || f.partners.cols() != 3)
      throw InvalidInput("symmetrized_positions: a fit of " + std::to_string(f.partners.rows()) +
                         " partners for " + std::to_string(n) + " vertices");
  // Element k says vertex v belongs where T_k⁻¹ puts its partner.
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(n, 3);
  for (const RigidSymmetryFit& f : fits)
    S += (f.partners.rowwise() - f.translation.transpose()) * f.linear;  // rows: (T⁻¹ p)ᵀ = (p − t)ᵀ R
  return S / static_cast<double>(fits.size());
}

}  // namespace isosym
