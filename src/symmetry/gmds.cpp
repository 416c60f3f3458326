// SPDX-License-Identifier: MPL-2.0
#include "isosym/gmds.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace isosym {

SurfacePoint vertex_point(const TriMesh& mesh, int v) {
  const int f = mesh.vertex_faces()[mesh.vf_offsets()[v]];
  SurfacePoint p;
  p.face = f;
  p.bary.setZero();
  for (int k = 0; k < 3; ++k)
    if (mesh.F()(f, k) == v) p.bary[k] = 1;
  return p;
}

Eigen::Vector3d point_position(const TriMesh& mesh, const SurfacePoint& p) {
  Eigen::Vector3d x = Eigen::Vector3d::Zero();
  for (int k = 0; k < 3; ++k) x += p.bary[k] * mesh.V().row(mesh.F()(p.face, k)).transpose();
  return x;
}

int nearest_corner(const TriMesh& mesh, const SurfacePoint& p) {
  int k;
  p.bary.maxCoeff(&k);
  return mesh.F()(p.face, k);
}

namespace {

// Gradients of the three barycentric coordinates of face f (vectors in the face plane).
void barycentric_gradients(const TriMesh& mesh, int f, Eigen::Vector3d grad[3]) {
  Eigen::Vector3d x[3];
  for (int k = 0; k < 3; ++k) x[k] = mesh.V().row(mesh.F()(f, k)).transpose();
  const Eigen::Vector3d n = (x[1] - x[0]).cross(x[2] - x[0]);
  const double n2 = n.squaredNorm();
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d e = x[(k + 2) % 3] - x[(k + 1) % 3];  // edge opposite corner k
    grad[k] = n2 > 0 ? Eigen::Vector3d(n.cross(e) / n2) : Eigen::Vector3d::Zero();
  }
}

}  // namespace

SurfacePoint walk_on_surface(const TriMesh& mesh, const SurfacePoint& start,
                             const Eigen::Vector3d& displacement) {
  SurfacePoint p = start;
  Eigen::Vector3d t = displacement;
  for (int step = 0; step < 64 && t.squaredNorm() > 0; ++step) {
    Eigen::Vector3d g[3];
    barycentric_gradients(mesh, p.face, g);
    Eigen::Vector3d db(g[0].dot(t), g[1].dot(t), g[2].dot(t));
    // First barycentric to hit zero along the segment.
    double tau = 1;
    int exit_corner = -1;
    for (int k = 0; k < 3; ++k)
      if (db[k] < 0 && p.bary[k] + db[k] < 0) {
        const double s = -p.bary[k] / db[k];
        if (s < tau) {
          tau = s;
          exit_corner = k;
        }
      }
    p.bary += tau * db;
    p.bary = p.bary.cwiseMax(0.0);
    p.bary /= p.bary.sum();
    if (exit_corner < 0) break;
    p.bary[exit_corner] = 0;
    p.bary /= p.bary.sum();
    const int next = mesh.face_neighbor(p.face, exit_corner);
    if (next < 0) break;  // boundary: stay on the edge
    // Rotate the rest of the displacement about the shared edge into the next face's plane.
    const int a = mesh.F()(p.face, (exit_corner + 1) % 3), b = mesh.F()(p.face, (exit_corner + 2) % 3);
    const Eigen::Vector3d xa = mesh.V().row(a).transpose(), xb = mesh.V().row(b).transpose();
    const Eigen::Vector3d e = (xb - xa).normalized();
    Eigen::Vector3d rest = (1 - tau) * t;
    const Eigen::Vector3d nf = (mesh.V().row(mesh.F()(p.face, 1)) - mesh.V().row(mesh.F()(p.face, 0)))
                                   .cross(mesh.V().row(mesh.F()(p.face, 2)) - mesh.V().row(mesh.F()(p.face, 0)))
                                   .transpose()
                                   .normalized();
    const Eigen::Vector3d out_f = e.cross(nf).dot(rest) >= 0 ? e.cross(nf) : Eigen::Vector3d(-e.cross(nf));
    const double along = rest.dot(e), across = std::abs(rest.dot(out_f));
    int c = -1;
    for (int k = 0; k < 3; ++k)
      if (mesh.F()(next, k) != a && mesh.F()(next, k) != b) c = k;
    const Eigen::Vector3d xc = mesh.V().row(mesh.F()(next, c)).transpose();
    Eigen::Vector3d into = (xc - xa) - (xc - xa).dot(e) * e;
    if (into.squaredNorm() == 0) break;
    into.normalize();
    t = along * e + across * into;
    // Same point expressed in the next face.
    const double wa = p.bary[(exit_corner + 1) % 3], wb = p.bary[(exit_corner + 2) % 3];
    SurfacePoint q;
    q.face = next;
    q.bary.setZero();
    for (int k = 0; k < 3; ++k) {
      if (mesh.F()(next, k) == a) q.bary[k] = wa;
      if (mesh.F()(next, k) == b) q.bary[k] = wb;
    }
    p = q;
  }
  return p;
}

namespace {

struct StressState {
  double stress = 0;
  std::vector<Eigen::Vector3d> gradient;  // per point, in its face plane
  std::vector<double> curvature;          // 2 Σ_j w_ij
};

// Each point's corner maps, gathered once per evaluation so the O(M²) loops read no index.
std::vector<DistanceMapCache::PointMaps> point_maps(const DistanceMapCache& cache,
                                                    const std::vector<SurfacePoint>& pts) {
  std::vector<DistanceMapCache::PointMaps> out;
  out.reserve(pts.size());
  for (const auto& p : pts) out.push_back(cache.point_maps(p));
  return out;
}

StressState evaluate(DistanceMapCache& cache, const Eigen::MatrixXd& D, const Eigen::MatrixXd& W,
                     const std::vector<SurfacePoint>& pts) {
  cache.prefetch_points(pts);
  const TriMesh& mesh = cache.solver().mesh();
  const std::vector<DistanceMapCache::PointMaps> maps = point_maps(cache, pts);
  const int M = static_cast<int>(pts.size());
  StressState s;
  s.gradient.assign(M, Eigen::Vector3d::Zero());
  s.curvature.assign(M, 0);
  // Each point's share of the stress is summed in order afterwards, so the total does not
  // depend on the thread count or on which thread took which point: the points are handed
  // out dynamically, and a thread that shares its core (the eigenbasis runs beside the
  // detection) takes fewer.
  std::vector<double> share(M, 0.0);
#pragma omp parallel for schedule(dynamic, 8)
  for (int i = 0; i < M; ++i) {
    double stress = 0;
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    double wsum = 0;
    const int corner[3] = {mesh.F()(pts[i].face, 0), mesh.F()(pts[i].face, 1), mesh.F()(pts[i].face, 2)};
    for (int j = 0; j < M; ++j) {
      if (j == i) continue;
      const double w = W.size() ? W(i, j) : 1.0;
      if (w == 0) continue;
      // G[a] = distance from x'_j to corner a of x'_i's face; d_ij is linear in x'_i's bary.
      const Eigen::Vector3d G(maps[j].to_vertex(corner[0]), maps[j].to_vertex(corner[1]),
                              maps[j].to_vertex(corner[2]));
      const double dij = pts[i].bary.dot(G);
      const double r = dij - D(i, j);
      if (j > i) stress += w * r * r;
      c += 2 * w * r * G;
      wsum += w;
    }
    Eigen::Vector3d g[3];
    barycentric_gradients(mesh, pts[i].face, g);
    // Both ends of each pair move: the gradient of Σ_{i<j} counts each pair once per end.
    s.gradient[i] = c[0] * g[0] + c[1] * g[1] + c[2] * g[2];
    s.curvature[i] = 2 * wsum;
    share[i] = stress;
  }
  double stress = 0;
  for (int i = 0; i < M; ++i) stress += share[i];
  s.stress = stress;
  return s;
}

}  // namespace

Eigen::MatrixXd gaussian_stress_weights(const Eigen::MatrixXd& D, double sigma) {
  if (!(sigma > 0)) return {};
  return (-(D.array() / sigma).square()).exp().matrix();
}

double mean_image_distortion(DistanceMapCache& cache, const Eigen::MatrixXd& D,
                             const std::vector<SurfacePoint>& images) {
  cache.prefetch_points(images);
  const std::vector<DistanceMapCache::PointMaps> maps = point_maps(cache, images);
  const int M = static_cast<int>(images.size());
  double sum = 0;
  for (int i = 0; i < M; ++i)
    for (int j = i + 1; j < M; ++j) sum += std::abs(cache.between(maps[i], images[j]) - D(i, j));
  return M > 1 ? 2 * sum / (double(M) * (M - 1)) : 0;
}

GmdsResult refine_gmds(DistanceMapCache& cache, const Eigen::MatrixXd& D,
                       const std::vector<SurfacePoint>& images, const Eigen::MatrixXd& weights,
                       const GmdsOptions& options) {
  const TriMesh& mesh = cache.solver().mesh();
  GmdsResult result;
  result.images = images;
  StressState state = evaluate(cache, D, weights, result.images);
  result.stress.push_back(state.stress);
  double scale = 1.0;
  for (int it = 0; it < options.max_iterations; ++it) {
    bool improved = false;
    std::vector<SurfacePoint> trial(result.images.size());
    for (int attempt = 0; attempt < 8 && !improved; ++attempt) {
      for (size_t i = 0; i < trial.size(); ++i) {
        const double h = state.curvature[i] > 0 ? state.curvature[i] : 1.0;
        trial[i] = walk_on_surface(mesh, result.images[i], -(scale / h) * state.gradient[i]);
      }
      // The trial's gradient costs little beside its stress, and is the next step's if it is kept.
      StressState next = evaluate(cache, D, weights, trial);
      if (next.stress < state.stress) {
        improved = true;
        const double rel = (state.stress - next.stress) / std::max(state.stress, 1e-300);
        result.images = trial;
        state = std::move(next);
        result.stress.push_back(state.stress);
        result.iterations = it + 1;
        scale = std::min(options.max_step_scale, scale * 1.5);
        if (rel < options.tolerance) return result;
        if (options.keep_going && !options.keep_going(result.images, result.iterations)) return result;
      } else {
        scale *= 0.5;
      }
    }
    if (!improved) break;
  }
  return result;
}

}  // namespace isosym
