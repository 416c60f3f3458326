// SPDX-License-Identifier: MPL-2.0
// Dense maps of any method -> SymmetryResult, measured as detect_symmetries measures its own,
// and the nearest-row search shared by the spectral baselines.
#include "../detail/sample_pair_distortion.hpp"
#include "isosym/baselines.hpp"
#include "isosym/gmds.hpp"
#include "isosym/sampling.hpp"

#include <Eigen/Geometry>

#include <nanoflann.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numeric>

namespace isosym {
namespace {

// Orientation by votes: the turning sense of each sample's triangle with its two nearest
// samples against that of the images, both measured against the surface normal.
bool reverses_orientation(const TriMesh& mesh, const Eigen::MatrixXd& normals,
                          const FarthestPointSamples& fps, const std::vector<int>& map) {
  const int M = static_cast<int>(fps.samples.size());
  int votes = 0;
  for (int i = 0; i < M; ++i) {
    int j = -1, k = -1;
    for (int s = 0; s < M; ++s) {
      if (s == i) continue;
      if (j < 0 || fps.D(i, s) < fps.D(i, j)) {
        k = j;
        j = s;
      } else if (k < 0 || fps.D(i, s) < fps.D(i, k)) {
        k = s;
      }
    }
    if (k < 0) continue;
    const int a = fps.samples[i], b = fps.samples[j], c = fps.samples[k];
    const Eigen::Vector3d xa = mesh.V().row(a), xb = mesh.V().row(b), xc = mesh.V().row(c);
    const Eigen::Vector3d ya = mesh.V().row(map[a]), yb = mesh.V().row(map[b]), yc = mesh.V().row(map[c]);
    const double o = normals.row(a).dot((xb - xa).cross(xc - xa));
    const double og = normals.row(map[a]).dot((yb - ya).cross(yc - ya));
    if (o * og < 0) ++votes;
    if (o * og > 0) --votes;
  }
  return votes > 0;
}

// d_Π in its mean form between symmetry k (image maps I_k) and the sample images `imgs`.
double pi_distance(const MatrixXfR& I, const std::vector<int>& imgs) {
  double sum = 0;
  for (size_t i = 0; i < imgs.size(); ++i) sum += I(static_cast<Eigen::Index>(i), imgs[i]);
  return sum / double(imgs.size());
}

}  // namespace

struct NearestRowSearch::Impl {
  using Tree = nanoflann::KDTreeEigenMatrixAdaptor<Eigen::MatrixXd>;
  Eigen::MatrixXd data;
  Eigen::MatrixXf data_f;   // the brute-force path works in float (twice the GEMM rate)
  Eigen::VectorXf norms_f;  // |d|²
  std::unique_ptr<Tree> tree;
};

NearestRowSearch::NearestRowSearch(const Eigen::MatrixXd& data) : impl_(std::make_unique<Impl>()) {
  if (data.rows() == 0) throw InvalidInput("nearest_rows: no data rows");
  impl_->data = data;
  if (data.cols() <= 16) {
    impl_->tree = std::make_unique<Impl::Tree>(static_cast<Impl::Tree::Dimension>(data.cols()),
                                               std::cref(impl_->data), 10);
  } else {
    impl_->data_f = data.cast<float>();
    impl_->norms_f = impl_->data_f.rowwise().squaredNorm();
  }
}
NearestRowSearch::~NearestRowSearch() = default;

std::vector<int> NearestRowSearch::query(const Eigen::MatrixXd& query,
                                         std::vector<double>* distances) const {
  const Eigen::MatrixXd& data = impl_->data;
  const Eigen::Index nq = query.rows();
  if (query.cols() != data.cols()) throw InvalidInput("nearest_rows: query and data differ in columns");
  std::vector<int> nn(nq, 0);
  if (distances) distances->assign(nq, 0.0);
  if (impl_->tree) {
#pragma omp parallel for schedule(static)
    for (Eigen::Index q = 0; q < nq; ++q) {
      const Eigen::VectorXd p = query.row(q).transpose();
      Eigen::Index idx = 0;
      double d2 = 0;
      impl_->tree->query(p.data(), 1, &idx, &d2);
      nn[q] = static_cast<int>(idx);
      if (distances) (*distances)[q] = std::sqrt(std::max(d2, 0.0));
    }
    return nn;
  }
  // |q - d|² = |q|² + |d|² - 2 q·d in blocks of queries (one matrix product each): exact up
  // to float rounding, and far faster than a k-d tree at 20-100 dimensions. Ties go to the
  // lower index.
  const Eigen::Index block = 512;
  const int nblocks = static_cast<int>((nq + block - 1) / block);
#pragma omp parallel for schedule(dynamic, 1)
  for (int b = 0; b < nblocks; ++b) {
    const Eigen::Index q0 = b * block, qn = std::min(block, nq - q0);
    const Eigen::MatrixXf Qf = query.middleRows(q0, qn).cast<float>();
    const Eigen::MatrixXf G = impl_->data_f * Qf.transpose();  // nd by qn
    for (Eigen::Index c = 0; c < qn; ++c) {
      Eigen::Index arg = 0;
      (impl_->norms_f - 2 * G.col(c)).minCoeff(&arg);
      nn[q0 + c] = static_cast<int>(arg);
      if (distances) (*distances)[q0 + c] = (query.row(q0 + c) - data.row(arg)).norm();
    }
  }
  return nn;
}

std::vector<int> nearest_rows(const Eigen::MatrixXd& query, const Eigen::MatrixXd& data,
                              std::vector<double>* distances) {
  return NearestRowSearch(data).query(query, distances);
}

SymmetryResult measure_symmetries(const TriMesh& mesh, const std::vector<std::vector<int>>& maps,
                                  const MapMeasureOptions& options) {
  const int n = mesh.num_vertices();
  const GeodesicSolver solver(mesh);
  return measure_symmetries(solver, farthest_point_samples(solver, std::min(options.samples, n)), maps,
                            options);
}

SymmetryResult measure_symmetries(const GeodesicSolver& solver, const FarthestPointSamples& fps,
                                  const std::vector<std::vector<int>>& maps,
                                  const MapMeasureOptions& options) {
  const TriMesh& mesh = solver.mesh();
  const int n = mesh.num_vertices();
  const int M = static_cast<int>(fps.samples.size());
  if (fps.maps.rows() != M || fps.maps.cols() != n)
    throw InvalidInput("measure_symmetries: the samples' distance maps are missing");
  for (const auto& m : maps) {
    if (static_cast<int>(m.size()) != n)
      throw InvalidInput("measure_symmetries: a map has " + std::to_string(m.size()) +
                         " entries, the mesh " + std::to_string(n) + " vertices");
    for (int w : m)
      if (w < 0 || w >= n) throw InvalidInput("measure_symmetries: map index out of range");
  }
  SymmetryResult result;
  result.samples = fps.samples;
  result.sample_distances = fps.D;
  result.sample_maps = fps.maps;
  result.covering_radius = fps.covering_radius;
  result.diameter = std::max(fps.D.maxCoeff(), double(fps.maps.maxCoeff()));
  result.delta = options.delta_factor * fps.covering_radius;
  const Eigen::MatrixXd normals = area_weighted_vertex_normals(mesh);

  std::vector<Symmetry>& syms = result.symmetries;
  std::vector<MatrixXfR> image_maps;  // row i = distances from g(x_i), per kept symmetry
  {
    Symmetry id;
    for (int v : fps.samples) id.sample_images.push_back(vertex_point(mesh, v));
    id.map.resize(n);
    std::iota(id.map.begin(), id.map.end(), 0);
    id.local_asymmetry = Eigen::VectorXd::Zero(n);
    syms.push_back(std::move(id));
    image_maps.push_back(fps.maps);
  }
  for (const auto& map : maps) {
    std::vector<int> imgs;
    for (int x : fps.samples) imgs.push_back(map[x]);
    double nearest = std::numeric_limits<double>::infinity();
    for (const auto& I : image_maps) nearest = std::min(nearest, pi_distance(I, imgs));
    if (nearest <= result.delta) continue;  // the identity or a map already kept
    Symmetry s;
    s.map = map;
    for (int y : imgs) s.sample_images.push_back(vertex_point(mesh, y));
    MatrixXfR I = solver.distance_matrix(imgs);
    // Eq. 8 over sample pairs: |d(x_i, x_j) - d(g(x_i), g(x_j))|, max and mean.
    const detail::PairDistortion e = detail::sample_pair_distortion(I, imgs, fps.D);
    s.distortion_max = e.max;
    s.distortion_mean = e.mean;
    s.local_asymmetry = local_asymmetry(fps.maps, I, map, &s.global_asymmetry);
    s.orientation_reversing = reverses_orientation(mesh, normals, fps, map);
    s.seam_edges = map_seam_edges(mesh, map, options.seam_jump);
    s.fixed_patch = map_fixed_patch_fraction(mesh, fps.maps, map, 0.5 * fps.covering_radius, normals);
    syms.push_back(std::move(s));
    image_maps.push_back(std::move(I));
  }

  // Cayley table: a ∘ b on the samples, matched to the nearest kept map within 2δ (as the
  // detection builds it).
  const size_t N = syms.size();
  CompositionResiduals residual(N, std::vector<std::vector<double>>(N, std::vector<double>(N)));
  for (size_t a = 0; a < N; ++a)
    for (size_t b = 0; b < N; ++b) {
      std::vector<int> imgs;
      for (int x : fps.samples) imgs.push_back(syms[a].map[syms[b].map[x]]);
      for (size_t s = 0; s < N; ++s) residual[a][b][s] = pi_distance(image_maps[s], imgs);
    }
  result.group = classify_group(cayley_from_residuals(residual, 2 * result.delta), 0);
  // The detector's rule, so a polished torus stays "continuous" (it read "incomplete").
  name_continuous_family(result.group, static_cast<int>(N), std::max(2, options.max_symmetries / 4),
                         options.max_finite_order);
  label_symmetry_kinds(result);
  return result;
}

}  // namespace isosym
