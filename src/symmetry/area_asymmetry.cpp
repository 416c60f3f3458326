// SPDX-License-Identifier: MPL-2.0
// Signed local area asymmetry: the log of a neighbourhood's area over its image's, made
// antisymmetric under the symmetry to cancel the bias of a vertex-snapped map.
#include "isosym/sampling.hpp"
#include "isosym/symmetry.hpp"

#include <Eigen/Geometry>
#include <Eigen/Sparse>

#include <cmath>
#include <string>

namespace isosym {

namespace {

// Gaussian weights of each sample over the faces (by the mean of the corners' distances) and
// over the vertices, cut at 3 sigma and stored sparse (about a dozen samples reach a point at
// sigma = R), shared by every map of a detection.
struct NeighbourhoodWeights {
  Eigen::SparseMatrix<double> faces;     // M by #F
  Eigen::SparseMatrix<double> vertices;  // #V by M, rows summing to 1
  Eigen::VectorXd area;                  // M: Σ_f w_if A_f
};

NeighbourhoodWeights neighbourhood_weights(const TriMesh& mesh, const MatrixXfR& sample_maps, double sigma) {
  const int n = mesh.num_vertices(), m = mesh.num_faces();
  const Eigen::Index M = sample_maps.rows();
  if (sample_maps.cols() != n || M == 0)
    throw InvalidInput("log_area_ratio: " + std::to_string(M) + " by " + std::to_string(sample_maps.cols()) +
                       " sample maps for " + std::to_string(n) + " vertices");
  if (!(sigma > 0)) throw InvalidInput("log_area_ratio: sigma must be > 0");
  const double scale = -0.5 / (sigma * sigma), reach = 3 * sigma;
  std::vector<Eigen::Triplet<double>> at_faces, at_vertices;
  for (int f = 0; f < m; ++f)
    for (Eigen::Index i = 0; i < M; ++i) {
      const double d = (double(sample_maps(i, mesh.F()(f, 0))) + sample_maps(i, mesh.F()(f, 1)) +
                        sample_maps(i, mesh.F()(f, 2))) / 3.0;
      if (d <= reach) at_faces.emplace_back(static_cast<int>(i), f, std::exp(scale * d * d));
    }
  for (int v = 0; v < n; ++v) {
    const size_t first = at_vertices.size();
    double total = 0;
    Eigen::Index nearest = 0;
    for (Eigen::Index i = 0; i < M; ++i) {
      const double d = sample_maps(i, v);
      if (d < sample_maps(nearest, v)) nearest = i;
      if (!(d <= reach)) continue;
      at_vertices.emplace_back(v, static_cast<int>(i), std::exp(scale * d * d));
      total += at_vertices.back().value();
    }
    if (total > 0) {
      for (size_t t = first; t < at_vertices.size(); ++t)
        at_vertices[t] = Eigen::Triplet<double>(v, at_vertices[t].col(), at_vertices[t].value() / total);
    } else {  // beyond every sample's reach (sigma well below R): the nearest sample's value
      at_vertices.resize(first);
      at_vertices.emplace_back(v, static_cast<int>(nearest), 1.0);
    }
  }
  NeighbourhoodWeights w;
  w.faces.resize(M, m);
  w.faces.setFromTriplets(at_faces.begin(), at_faces.end());
  w.vertices.resize(n, M);
  w.vertices.setFromTriplets(at_vertices.begin(), at_vertices.end());
  w.area = w.faces * mesh.face_areas();
  return w;
}

Eigen::VectorXd log_area_ratio_with(const TriMesh& mesh, const NeighbourhoodWeights& w, const Eigen::MatrixXd& normals,
                                    const std::vector<int>& map, bool orientation_reversing) {
  const int n = mesh.num_vertices(), m = mesh.num_faces();
  if (static_cast<int>(map.size()) != n)
    throw InvalidInput("log_area_ratio: a map of " + std::to_string(map.size()) + " entries for " +
                       std::to_string(n) + " vertices");
  for (int g : map)
    if (g < 0 || g >= n) throw InvalidInput("log_area_ratio: image " + std::to_string(g) + " out of range");
  const auto& V = mesh.V();
  Eigen::VectorXd image_area(m);
  const double sign = orientation_reversing ? -1.0 : 1.0;
  for (int f = 0; f < m; ++f) {
    const int a = map[mesh.F()(f, 0)], b = map[mesh.F()(f, 1)], c = map[mesh.F()(f, 2)];
    const Eigen::Vector3d ab = (V.row(b) - V.row(a)).transpose(), ac = (V.row(c) - V.row(a)).transpose();
    const Eigen::Vector3d cross = ab.cross(ac);
    const Eigen::Vector3d normal = (normals.row(a) + normals.row(b) + normals.row(c)).transpose();
    const double len = normal.norm();
    image_area[f] = len > 0 ? sign * 0.5 * cross.dot(normal) / len : 0.0;
  }
  const Eigen::VectorXd image = w.faces * image_area;
  Eigen::VectorXd per_sample(w.area.size());
  // An image that folds onto itself may have next to no signed area: capped at e^6.9 = 1000×.
  for (Eigen::Index i = 0; i < per_sample.size(); ++i)
    per_sample[i] = w.area[i] > 0 ? std::log(w.area[i] / std::max(image[i], 1e-3 * w.area[i])) : 0.0;
  return w.vertices * per_sample;
}

}  // namespace

Eigen::VectorXd log_area_ratio(const TriMesh& mesh, const MatrixXfR& sample_maps, const std::vector<int>& map,
                               bool orientation_reversing, double sigma) {
  const NeighbourhoodWeights w = neighbourhood_weights(mesh, sample_maps, sigma);
  return log_area_ratio_with(mesh, w, area_weighted_vertex_normals(mesh), map, orientation_reversing);
}

std::vector<Eigen::VectorXd> area_asymmetries(const GeodesicSolver& solver, const SymmetryResult& result,
                                              const AreaAsymmetryOptions& options) {
  const TriMesh& mesh = solver.mesh();
  const int n = mesh.num_vertices();
  if (!(options.radius_factor > 0)) throw InvalidInput("area_asymmetries: radius_factor must be > 0");
  // The result's sample maps when they fit this mesh (no copy: M × #V floats), else our own.
  const MatrixXfR* maps = &result.sample_maps;
  double R = result.covering_radius;
  FarthestPointSamples own;
  if (maps->cols() != n || maps->rows() == 0 || maps->rows() != static_cast<Eigen::Index>(result.samples.size())) {
    own = farthest_point_samples(solver, std::min(128, n));
    maps = &own.maps;
    R = own.covering_radius;
  }
  const MatrixXfR& sample_maps = *maps;
  if (!(R > 0)) R = sample_maps.colwise().minCoeff().maxCoeff();
  const NeighbourhoodWeights w = neighbourhood_weights(mesh, sample_maps, options.radius_factor * R);
  const Eigen::MatrixXd normals = area_weighted_vertex_normals(mesh);
  const size_t K = result.symmetries.size();
  std::vector<Eigen::VectorXd> ratio(K);
  for (size_t k = 1; k < K; ++k) {
    const Symmetry& s = result.symmetries[k];
    ratio[k] = log_area_ratio_with(mesh, w, normals, s.map, s.orientation_reversing);
  }
  const std::vector<int>& inverses = result.group.inverse;
  std::vector<Eigen::VectorXd> out(K, Eigen::VectorXd::Zero(n));
  for (size_t k = 1; k < K; ++k) {
    const size_t inverse = k < inverses.size() && inverses[k] >= 1 && size_t(inverses[k]) < K ? inverses[k] : k;
    const std::vector<int>& g = result.symmetries[k].map;
    for (int v = 0; v < n; ++v) out[k][v] = 0.5 * (ratio[k][v] - ratio[inverse][g[v]]);
  }
  return out;
}

}  // namespace isosym
