// SPDX-License-Identifier: MPL-2.0
// Building blocks of the fuzzy part: gradient norm (Prop. 2), the projection onto the feasible
// set of Eq. 31, level-set length, and the geodesic-ball cut used to make test data.
#include "isosym/partial.hpp"

#include <algorithm>
#include <cmath>

namespace isosym {

Eigen::VectorXd gradient_norm_squared(const TriMesh& mesh, const Eigen::VectorXd& u) {
  if (u.size() != mesh.num_vertices()) throw InvalidInput("gradient_norm_squared: u must have one value per vertex");
  Eigen::VectorXd g(mesh.num_faces());
  for (int k = 0; k < mesh.num_faces(); ++k) {
    const int i0 = mesh.F()(k, 0), i1 = mesh.F()(k, 1), i2 = mesh.F()(k, 2);
    const Eigen::Vector3d Xw = mesh.V().row(i1) - mesh.V().row(i0), Xv = mesh.V().row(i2) - mesh.V().row(i0);
    const double E = Xw.dot(Xw), F = Xw.dot(Xv), G = Xv.dot(Xv);
    const double uw = u[i1] - u[i0], uv = u[i2] - u[i0];
    // Eq. 41 divided by the determinant EG - F² (the inverse metric of Eq. 40).
    g[k] = (G * uw * uw - 2 * F * uw * uv + E * uv * uv) / (E * G - F * F);
  }
  return g;
}

Eigen::VectorXd project_box_halfspace(const Eigen::VectorXd& y, const Eigen::VectorXd& a, double keep) {
  if (y.size() != a.size()) throw InvalidInput("project_box_halfspace: sizes differ");
  auto shifted = [&](double t) { return (y.array() + t).cwiseMax(0.0).cwiseMin(1.0).matrix().eval(); };
  Eigen::VectorXd u = shifted(0);
  if (a.dot(u) >= keep) return u;
  if (a.sum() < keep) throw InvalidInput("project_box_halfspace: the constraint cannot be met");
  // a·clamp(y + t) grows monotonically in t; bisection to double precision.
  double lo = 0, hi = std::max(1.0, 1.0 - y.minCoeff());
  for (int it = 0; it < 200 && hi - lo > 1e-15 * std::max(1.0, hi); ++it) {
    const double mid = 0.5 * (lo + hi);
    (a.dot(shifted(mid)) >= keep ? hi : lo) = mid;
  }
  return shifted(hi);
}

double level_set_length(const TriMesh& mesh, const Eigen::VectorXd& u, double level) {
  double length = 0;
  for (int k = 0; k < mesh.num_faces(); ++k) {
    Eigen::Vector3d crossing[3];
    int count = 0;
    for (int e = 0; e < 3; ++e) {
      const int a = mesh.F()(k, e), b = mesh.F()(k, (e + 1) % 3);
      const double ua = u[a] - level, ub = u[b] - level;
      // Half-open test so a vertex exactly at the level is counted once per edge pair.
      if ((ua >= 0) != (ub >= 0)) {
        const double t = ua / (ua - ub);
        if (count < 3) crossing[count++] = (1 - t) * mesh.V().row(a).transpose() + t * mesh.V().row(b).transpose();
      }
    }
    if (count == 2) length += (crossing[0] - crossing[1]).norm();
  }
  return length;
}

CutMesh cut_geodesic_ball(const TriMesh& mesh, int vertex, double radius_relative) {
  if (vertex < 0 || vertex >= mesh.num_vertices())
    throw InvalidInput("cut: vertex " + std::to_string(vertex) + " is out of range [0, " +
                       std::to_string(mesh.num_vertices()) + ")");
  if (!(radius_relative > 0) || !std::isfinite(radius_relative))
    throw InvalidInput("cut: the radius must be positive");
  const GeodesicSolver solver(mesh);
  const double radius = radius_relative * std::sqrt(mesh.total_area());
  const Eigen::VectorXd d = solver.distances_from({vertex});
  std::vector<char> keep(mesh.num_vertices());
  for (int v = 0; v < mesh.num_vertices(); ++v) keep[v] = d[v] >= radius;
  std::vector<int> first;
  const TriMesh rest = submesh_of_vertices(mesh, keep, &first);
  if (rest.num_faces() == 0) throw InvalidInput("cut: the ball covers the whole mesh");
  std::vector<int> second;
  const TriMesh largest = rest.num_components() > 1 ? extract_component(rest, 0, &second) : rest;
  CutMesh out;
  out.V = largest.V();
  out.F = largest.F();
  out.new_to_old.resize(largest.num_vertices());
  for (int k = 0; k < largest.num_vertices(); ++k)
    out.new_to_old[k] = first[second.empty() ? k : second[k]];
  out.removed_vertices = mesh.num_vertices() - largest.num_vertices();
  return out;
}

CutPartScore score_part_on_cut(const GeodesicSolver& geodesics, const CutMesh& cut, int whole_vertices,
                               const GroundTruthPairs& truth, const PartialResult& part, double diameter) {
  const int n = static_cast<int>(cut.new_to_old.size());
  if (part.membership.size() != n) throw InvalidInput("score_part_on_cut: the part is not on the cut mesh");
  std::vector<int> old_to_new(whole_vertices, -1);
  for (int k = 0; k < n; ++k) old_to_new.at(cut.new_to_old[k]) = k;
  CutPartScore score;
  score.state.assign(n, 0);
  GroundTruthPairs inside;
  for (size_t k = 0; k < truth.src.size(); ++k) {
    const int s = old_to_new.at(truth.src[k]), d = old_to_new.at(truth.dst[k]);
    if (s < 0) continue;
    if (d < 0) {
      score.state[s] = 1;
    } else {
      if (score.state[s] == 0) score.state[s] = 2;
      if (part.membership[s] >= 0.5) {
        inside.src.push_back(s);
        inside.dst.push_back(d);
      }
    }
  }
  int inter = 0, uni = 0, kept = 0, keepable = 0;
  for (int v = 0; v < n; ++v) {
    if (!score.state[v]) continue;
    const bool dropped = part.membership[v] < 0.5, ideal = score.state[v] == 1;
    inter += dropped && ideal;
    uni += dropped || ideal;
    if (!ideal) {
      ++keepable;
      kept += !dropped;
    }
  }
  score.iou = uni ? double(inter) / uni : 0.0;
  score.kept = keepable ? double(kept) / keepable : 1.0;
  score.d_c = inside.src.empty() ? 0.0 : evaluate_map(geodesics, part.full_map, inside, diameter).d_c;
  return score;
}

}  // namespace isosym
