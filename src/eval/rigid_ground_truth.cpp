// SPDX-License-Identifier: MPL-2.0
// Ground truth built from coordinates for shapes whose symmetries are rigid motions (cone3),
// and the detected maps scored against it element by element.
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>
#include <vector>

#include "../detail/closest_point.hpp"
#include "isosym/eval.hpp"

namespace isosym {
namespace {

// Faces round vertex v's two rings, where the closest surface point to a query whose nearest
// vertex is v lies on any mesh without slivers.
std::vector<int> faces_round(const TriMesh& mesh, int v) {
  const auto& vo = mesh.vv_offsets();
  const auto& vn = mesh.vertex_neighbors();
  const auto& fo = mesh.vf_offsets();
  const auto& vf = mesh.vertex_faces();
  std::vector<int> ring{v};
  for (int k = vo[v]; k < vo[v + 1]; ++k) {
    const int u = vn[k];
    ring.push_back(u);
    for (int j = vo[u]; j < vo[u + 1]; ++j) ring.push_back(vn[j]);
  }
  std::vector<int> faces;
  for (int u : ring)
    for (int k = fo[u]; k < fo[u + 1]; ++k) faces.push_back(vf[k]);
  std::sort(faces.begin(), faces.end());
  faces.erase(std::unique(faces.begin(), faces.end()), faces.end());
  return faces;
}

double surface_offset(const TriMesh& mesh, const Eigen::Vector3d& p, int nearest_vertex) {
  const MatrixV& V = mesh.V();
  const MatrixF& F = mesh.F();
  double best = (V.row(nearest_vertex).transpose() - p).norm();
  for (int f : faces_round(mesh, nearest_vertex)) {
    const Eigen::Vector3d a = V.row(F(f, 0)).transpose(), b = V.row(F(f, 1)).transpose(),
                          c = V.row(F(f, 2)).transpose();
    const Eigen::Vector3d w = detail::closest_barycentric(p, a, b, c);
    best = std::min(best, (w[0] * a + w[1] * b + w[2] * c - p).norm());
  }
  return best;
}

Eigen::MatrixXd moved(const MatrixV& V, const Eigen::Matrix3d& R, const Eigen::Vector3d& t) {
  Eigen::MatrixXd P = V * R.transpose();
  P.rowwise() += t.transpose();
  return P;
}

// Mirror through the plane through p with unit normal n.
void mirror(const Eigen::Vector3d& p, const Eigen::Vector3d& n, Eigen::Matrix3d& R, Eigen::Vector3d& t) {
  R = Eigen::Matrix3d::Identity() - 2 * n * n.transpose();
  t = 2 * n.dot(p) * n;
}

// "r3", "D3": built by appending (GCC 12 warns falsely, -Wrestrict, on "r" + std::to_string).
std::string numbered(const char* prefix, int k) {
  std::string s(prefix);
  s += std::to_string(k);
  return s;
}

// `vertices`: a search over the mesh's vertices, built once for every motion of one mesh.
RigidMotionMap motion_vertex_map(const TriMesh& mesh, const NearestRowSearch& vertices, const Eigen::Matrix3d& R,
                                 const Eigen::Vector3d& t) {
  RigidMotionMap out;
  const Eigen::MatrixXd P = moved(mesh.V(), R, t);
  std::vector<double> offsets;
  out.map = vertices.query(P, &offsets);
  const int n = mesh.num_vertices();
  if (n == 0) return out;
  for (int i = 0; i < n; ++i) {
    out.mean_vertex_offset += offsets[i] / n;
    out.max_vertex_offset = std::max(out.max_vertex_offset, offsets[i]);
    out.max_surface_offset =
        std::max(out.max_surface_offset, surface_offset(mesh, P.row(i).transpose(), out.map[i]));
  }
  std::vector<int> sorted = out.map;
  std::sort(sorted.begin(), sorted.end());
  out.bijective = std::adjacent_find(sorted.begin(), sorted.end()) == sorted.end();
  return out;
}

}  // namespace

RigidMotionMap rigid_motion_vertex_map(const TriMesh& mesh, const Eigen::Matrix3d& R, const Eigen::Vector3d& t) {
  return motion_vertex_map(mesh, NearestRowSearch(mesh.V()), R, t);
}

AxialSymmetryTruth axial_symmetry_truth(const TriMesh& mesh, const Eigen::Vector3d& axis_point,
                                        const Eigen::Vector3d& axis_direction, int n, double surface_tolerance,
                                        double scan_step_deg) {
  if (n < 1) throw InvalidInput("axial_symmetry_truth: n must be at least 1, got " + std::to_string(n));
  if (!(axis_direction.norm() > 0)) throw InvalidInput("axial_symmetry_truth: the axis direction is zero");
  if (!(scan_step_deg > 0)) throw InvalidInput("axial_symmetry_truth: the scan step must be positive");
  const Eigen::Vector3d a = axis_direction.normalized();
  // u, w: a fixed frame normal to the axis, mirror normals n(θ) = cos θ u + sin θ w.
  Eigen::Index least;
  a.cwiseAbs().minCoeff(&least);
  const Eigen::Vector3d u = a.cross(Eigen::Vector3d::Unit(least)).normalized(), w = a.cross(u);
  const NearestRowSearch vertices(mesh.V());
  AxialSymmetryTruth truth;
  for (int k = 0; k < n; ++k) {
    const Eigen::Matrix3d R = Eigen::AngleAxisd(2 * M_PI * k / n, a).toRotationMatrix();
    truth.elements.push_back(motion_vertex_map(mesh, vertices, R, axis_point - R * axis_point));
    truth.names.push_back(numbered("r", k));
  }
  truth.turns = n;
  const double tolerance = surface_tolerance * mesh.edge_lengths().mean();
  // Mirror planes: the mean surface offset of a few hundred vertices, scanned, then each local
  // minimum refined by golden section and kept when every vertex lies on the surface mirrored.
  const MatrixV& V = mesh.V();
  const Eigen::Index stride = std::max<Eigen::Index>(1, V.rows() / 256);
  const auto cost = [&](double theta) {
    const Eigen::Vector3d nrm = std::cos(theta) * u + std::sin(theta) * w;
    Eigen::Matrix3d R;
    Eigen::Vector3d t;
    mirror(axis_point, nrm, R, t);
    Eigen::MatrixXd P((V.rows() + stride - 1) / stride, 3);
    for (Eigen::Index i = 0, r = 0; i < V.rows(); i += stride, ++r)
      P.row(r) = (R * V.row(i).transpose() + t).transpose();
    const std::vector<int> near = vertices.query(P);
    double sum = 0;
    for (Eigen::Index r = 0; r < P.rows(); ++r) sum += surface_offset(mesh, P.row(r).transpose(), near[r]);
    return sum / static_cast<double>(P.rows());
  };
  const double step = scan_step_deg * M_PI / 180;
  const int steps = static_cast<int>(std::ceil(M_PI / step));
  std::vector<double> scan(static_cast<size_t>(steps));
  for (int i = 0; i < steps; ++i) scan[i] = cost(i * step);
  std::vector<double> planes;  // angles kept: two scan steps tied either side of one plane find it twice
  for (int i = 0; i < steps; ++i) {
    const double prev = scan[(i + steps - 1) % steps], next = scan[(i + 1) % steps];
    if (scan[i] > prev || scan[i] > next || scan[i] > 10 * tolerance + 0.5 * step * mesh.bounding_box_diagonal())
      continue;
    double lo = (i - 1) * step, hi = (i + 1) * step;
    const double g = 0.5 * (std::sqrt(5.0) - 1);
    double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo), f1 = cost(x1), f2 = cost(x2);
    for (int it = 0; it < 40; ++it) {
      if (f1 < f2) {
        hi = x2, x2 = x1, f2 = f1, x1 = hi - g * (hi - lo), f1 = cost(x1);
      } else {
        lo = x1, x1 = x2, f1 = f2, x2 = lo + g * (hi - lo), f2 = cost(x2);
      }
    }
    const double theta = 0.5 * (lo + hi);
    const auto same_plane = [&](double kept) {
      const double d = std::fmod(std::abs(theta - kept), M_PI);
      return std::min(d, M_PI - d) < step;
    };
    if (std::any_of(planes.begin(), planes.end(), same_plane)) continue;
    Eigen::Matrix3d R;
    Eigen::Vector3d t;
    mirror(axis_point, std::cos(theta) * u + std::sin(theta) * w, R, t);
    RigidMotionMap m = motion_vertex_map(mesh, vertices, R, t);
    if (m.max_surface_offset > tolerance) continue;
    planes.push_back(theta);
    truth.elements.push_back(std::move(m));
    truth.names.push_back(numbered("s", truth.mirrors++));
  }
  if (truth.mirrors == 0)
    truth.group = numbered("C", n);
  else if (truth.mirrors == n)
    truth.group = n == 1 ? "C2" : n == 2 ? "C2xC2" : numbered("D", n);
  else
    truth.group = "inconsistent";
  return truth;
}

ElementsScore score_maps_against_elements(const GeodesicSolver& solver, const std::vector<std::vector<int>>& maps,
                                          const std::vector<std::vector<int>>& elements, double diameter,
                                          double tolerance) {
  const TriMesh& mesh = solver.mesh();
  const MatrixV& V = mesh.V();
  const int nv = mesh.num_vertices();
  ElementsScore score;
  GroundTruthPairs pairs;
  pairs.src.resize(static_cast<size_t>(nv));
  std::iota(pairs.src.begin(), pairs.src.end(), 0);
  const auto check = [nv](const std::vector<int>& m, const std::string& what) {
    if (static_cast<int>(m.size()) != nv)
      throw InvalidInput("score_maps_against_elements: " + what + " has " + std::to_string(m.size()) +
                         " entries for " + std::to_string(nv) + " vertices");
    for (int x : m)
      if (x < 0 || x >= nv)
        throw InvalidInput("score_maps_against_elements: " + what + " has image " + std::to_string(x) +
                           " out of range [0, " + std::to_string(nv) + ")");
  };
  for (size_t m = 0; m < maps.size(); ++m) check(maps[m], "map " + std::to_string(m));
  for (size_t k = 0; k < elements.size(); ++k) check(elements[k], "element " + std::to_string(k));
  for (const auto& g : elements) {
    ElementScore e;
    // The nearest map by mean Euclidean offset (the elements are rigid motions), then its
    // geodesic d_C over every vertex.
    double best = std::numeric_limits<double>::infinity();
    for (size_t m = 0; m < maps.size(); ++m) {
      double sum = 0;
      for (int i = 0; i < nv; ++i) sum += (V.row(maps[m][i]) - V.row(g[i])).norm();
      if (sum < best) best = sum, e.nearest_map = static_cast<int>(m);
    }
    if (e.nearest_map >= 0) {
      pairs.dst = g;
      e.error = evaluate_map(solver, maps[e.nearest_map], pairs, diameter);
      e.realised = e.error.d_c <= tolerance;
      score.found += e.realised;
    }
    score.elements.push_back(std::move(e));
  }
  return score;
}

ElementsScore score_maps_against_elements(const GeodesicSolver& solver, const std::vector<std::vector<int>>& maps,
                                          const AxialSymmetryTruth& truth, double diameter, double tolerance) {
  std::vector<std::vector<int>> elements;
  for (const RigidMotionMap& e : truth.elements) elements.push_back(e.map);
  return score_maps_against_elements(solver, maps, elements, diameter, tolerance);
}

}  // namespace isosym
