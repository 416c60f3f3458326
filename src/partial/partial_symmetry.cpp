// SPDX-License-Identifier: MPL-2.0
// Alternating minimisation of the fuzzy partial-symmetry problem (paper Eq. 28, Sec. 6.4):
// for fixed u, weighted GMDS for the map (Eq. 30); for fixed map, projected gradient for u
// under the box and partiality constraints (Eq. 31).
#include "../detail/stage_log.hpp"
#include "isosym/baselines.hpp"
#include "isosym/gmds.hpp"
#include "isosym/partial.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <future>
#include <limits>

namespace isosym {

namespace {

using detail::Clock;
using detail::logf;
using detail::seconds_since;

}  // namespace

struct PartialSymmetrySolver::State {
  const TriMesh* mesh = nullptr;
  GeodesicSolver solver;
  mutable DistanceMapCache cache;
  std::vector<int> samples;
  MatrixXfR S;               // M by n: d(x_j, v)
  Eigen::MatrixXd D;         // M by M sample distances
  Eigen::VectorXd a;         // vertex areas / total area
  Eigen::VectorXd b;         // sample Voronoi areas / total area
  std::vector<int> cell;     // the sample whose Voronoi cell holds each vertex
  double diameter = 0, R = 0, sqrt_area = 0;
  std::vector<SurfacePoint> initial_images;
  double full_max = 0, full_mean = 0;
  // Per triangle: the inverse first fundamental form (G, -F, E) / (EG - F²) in coordinates
  // scaled by 1/sqrt(area), so |∇u| is in units of 1/sqrt(area) (Eqs. 40-41).
  Eigen::MatrixXd inverse_metric;  // m by 3

  // A solver on a simplified copy (mesh) carries its results to `fine` by `transfer`, the map
  // with sub-vertex images on the copy's eigenbasis (as detect_symmetries_with carries its maps).
  const TriMesh* fine = nullptr;
  std::unique_ptr<SelfMapTransfer> transfer;
  std::shared_future<LaplaceEigenbasis> coarse_basis;  // computed beside the first solve

  explicit State(const TriMesh& m) : mesh(&m), solver(m), cache(solver) {}
};

PartialSymmetrySolver::~PartialSymmetrySolver() = default;

PartialSymmetrySolver::PartialSymmetrySolver(const TriMesh& mesh, const SymmetryResult& full, int symmetry)
    : state_(std::make_unique<State>(mesh)) {
  if (symmetry < 0 || symmetry >= static_cast<int>(full.symmetries.size()))
    throw InvalidInput("partial: symmetry " + std::to_string(symmetry) + " does not exist (" +
                       std::to_string(full.symmetries.size()) + " found)");
  const Symmetry& g = full.symmetries[symmetry];
  if (g.sample_images.size() != full.samples.size())
    throw InvalidInput("partial: the symmetry has no sample images");
  State& s = *state_;
  s.samples = full.samples;
  s.S = s.solver.distance_matrix(s.samples);
  for (size_t j = 0; j < s.samples.size(); ++j) s.cache.insert(s.samples[j], s.S.row(j).data());
  s.D = full.sample_distances;
  s.diameter = full.diameter;
  s.R = full.covering_radius;
  s.sqrt_area = std::sqrt(mesh.total_area());
  s.a = mesh.vertex_areas() / mesh.total_area();
  const int n = mesh.num_vertices(), M = static_cast<int>(s.samples.size());
  s.b = Eigen::VectorXd::Zero(M);
  s.cell.resize(n);
  for (int v = 0; v < n; ++v) {
    int best = 0;
    for (int j = 1; j < M; ++j)
      if (s.S(j, v) < s.S(best, v)) best = j;
    s.b[best] += s.a[v];
    s.cell[v] = best;
  }
  s.initial_images = g.sample_images;
  s.full_max = g.distortion_max / s.diameter;
  s.full_mean = g.distortion_mean / s.diameter;
  s.inverse_metric.resize(mesh.num_faces(), 3);
  const double A = mesh.total_area();
  for (int k = 0; k < mesh.num_faces(); ++k) {
    const Eigen::Vector3d Xw = mesh.V().row(mesh.F()(k, 1)) - mesh.V().row(mesh.F()(k, 0));
    const Eigen::Vector3d Xv = mesh.V().row(mesh.F()(k, 2)) - mesh.V().row(mesh.F()(k, 0));
    const double E = Xw.dot(Xw) / A, F = Xw.dot(Xv) / A, G = Xv.dot(Xv) / A;
    const double det = E * G - F * F;
    s.inverse_metric.row(k) << G / det, -F / det, E / det;
  }
}

namespace {

// Everything the u-step needs for a fixed map: squared relative distortions e_jv² between
// each sample j and each vertex v (the paper's e_ij of Eq. 31, samples by vertices, so no
// n by n matrix is ever formed).
struct FixedMap {
  std::vector<SurfacePoint> images;
  MatrixXfR I;         // image maps d(g(x_j), ·)
  std::vector<int> map;
  MatrixXfR E2;        // M by n
};

// The dense map placed by the samples in the part only (those outside have no true image);
// all samples when fewer than 4 are in the part. `vertices`: the vertices to place (empty: all;
// the result then has one entry per vertex, else one per listed vertex).
std::vector<int> masked_dense_map(const MatrixXfR& S, const MatrixXfR& I, const std::vector<char>& in_part,
                                  double R, const std::vector<int>& vertices = {}) {
  std::vector<int> rows;
  for (int j = 0; j < static_cast<int>(in_part.size()); ++j)
    if (in_part[j]) rows.push_back(j);
  const auto place = [&](const MatrixXfR& Sp, const MatrixXfR& Ip) {
    const int K = static_cast<int>(Sp.rows());
    return vertices.empty() ? dense_map(Sp, Ip, K, 0.5 * R) : dense_map_at(Sp, Ip, K, 0.5 * R, vertices);
  };
  if (rows.size() < 4 || rows.size() == in_part.size()) return place(S, I);
  MatrixXfR Sp(rows.size(), S.cols()), Ip(rows.size(), S.cols());
  for (size_t r = 0; r < rows.size(); ++r) {
    Sp.row(r) = S.row(rows[r]);
    Ip.row(r) = I.row(rows[r]);
  }
  return place(Sp, Ip);
}

FixedMap fix_map(const TriMesh& mesh, DistanceMapCache& cache, const MatrixXfR& S, double R,
                 double diameter, std::vector<SurfacePoint> images, const std::vector<char>& in_part,
                 int smoothing) {
  FixedMap f;
  f.images = std::move(images);
  f.I = image_maps(cache, f.images);
  f.map = masked_dense_map(S, f.I, in_part, R);
  const int M = static_cast<int>(S.rows()), n = mesh.num_vertices();
  f.E2.resize(M, n);
  const float inv = static_cast<float>(1.0 / diameter);
#pragma omp parallel for schedule(static)
  for (int j = 0; j < M; ++j)
    for (int v = 0; v < n; ++v) f.E2(j, v) = (S(j, v) - f.I(j, f.map[v])) * inv;
  // Signed errors averaged over 1-rings (area-weighted, `smoothing` passes) before squaring:
  // the dense map is vertex-valued, so its error carries a ± half-edge rounding that flips
  // sign between neighbours and cancels in the mean, while a missing partner (a smooth
  // displacement field) survives it.
  if (smoothing > 0) {
    const Eigen::VectorXf area = mesh.vertex_areas().cast<float>();
    const auto& off = mesh.vv_offsets();
    const auto& nb = mesh.vertex_neighbors();
    Eigen::VectorXf norm(n);
    for (int v = 0; v < n; ++v) {
      norm[v] = area[v];
      for (int k = off[v]; k < off[v + 1]; ++k) norm[v] += area[nb[k]];
    }
    MatrixXfR next(M, n);
    for (int pass = 0; pass < smoothing; ++pass) {
#pragma omp parallel for schedule(static)
      for (int j = 0; j < M; ++j)
        for (int v = 0; v < n; ++v) {
          float acc = area[v] * f.E2(j, v);
          for (int k = off[v]; k < off[v + 1]; ++k) acc += area[nb[k]] * f.E2(j, nb[k]);
          next(j, v) = acc / norm[v];
        }
      f.E2.swap(next);
    }
  }
  f.E2 = f.E2.array().square().matrix();
  return f;
}

class Objective {
 public:
  Objective(const TriMesh& mesh, const std::vector<int>& cell, const Eigen::VectorXd& a,
            const Eigen::VectorXd& b, const Eigen::MatrixXd& inverse_metric, const PartialOptions& o)
      : mesh_(mesh), cell_(cell), a_(a), b_(b), G_(inverse_metric), o_(o) {
    const double w = o.bump_width;
    bump_norm_ = w * std::sqrt(M_PI) * std::erf(0.5 / w);
    price_ = 1.0 / (o.tolerance * o.tolerance);
  }

  double h(double t) const { return std::exp(-std::pow((t - 0.5) / o_.bump_width, 2)) / bump_norm_; }
  double dh(double t) const { return -2 * (t - 0.5) / (o_.bump_width * o_.bump_width) * h(t); }

  /// Membership of each sample: the mean of u over its Voronoi cell. (u at the sample vertex
  /// alone would let the part drop single vertices that carry a whole cell's weight.)
  Eigen::VectorXd sample_membership(const Eigen::VectorXd& u) const {
    Eigen::VectorXd us = Eigen::VectorXd::Zero(b_.size());
    for (int v = 0; v < u.size(); ++v) us[cell_[v]] += a_[v] * u[v];
    return us.cwiseQuotient(b_.cwiseMax(1e-300));
  }

  /// Value and (when grad != null) gradient of D(u)/τ² + p(u) + η r(u).
  double evaluate(const MatrixXfR& E2, const Eigen::VectorXd& u, Eigen::VectorXd* grad) const {
    // Distortion: Σ_j b_j ū_j Σ_v a_v u_v e_jv², ū_j the cell mean of u.
    const Eigen::VectorXf au = (a_.array() * u.array()).cast<float>().matrix();
    const Eigen::VectorXd t = (E2 * au).cast<double>();  // t_j = Σ_v a_v u_v e_jv²
    const Eigen::VectorXd us = sample_membership(u);
    double value = price_ * (b_.array() * us.array() * t.array()).sum();
    value += (a_.array() * (1.0 - u.array())).sum();
    if (grad) {
      const Eigen::VectorXf bu = (b_.array() * us.array()).cast<float>().matrix();
      *grad = price_ * a_.cwiseProduct((E2.transpose() * bu).cast<double>());
      for (int v = 0; v < u.size(); ++v) (*grad)[v] += price_ * a_[v] * t[cell_[v]];
      *grad -= a_;
    }
    if (o_.eta > 0) value += o_.eta * regulariser(u, grad);
    return value;
  }

  /// r(u) = Σ_i h(u_i) a_i Σ_k q_ik g_k with g_k = |∇u| on triangle k (Eq. 31; the square
  /// root of Prop. 2's |∇u|², so r approximates the length of the level set by the coarea
  /// formula). Adds η ∂r/∂u to grad when given.
  double regulariser(const Eigen::VectorXd& u, Eigen::VectorXd* grad) const {
    const int m = mesh_.num_faces();
    // |∇u| is smoothed to sqrt(|∇u|² + ε²) - ε (units 1/sqrt(area)): plain |∇u| is not
    // differentiable where u is flat and its subgradient noise stalls the line search; a
    // crisp boundary has |∇u| ~ 1/edge length ~ 50 here, far above ε.
    constexpr double kSmooth = 1.0;
    double r = 0;
    Eigen::VectorXd s = Eigen::VectorXd::Zero(u.size());  // Σ_{k∋i} g_k / 3
    std::vector<double> gk(m);
    std::vector<Eigen::Vector2d> dg(m);
    for (int k = 0; k < m; ++k) {
      const int i0 = mesh_.F()(k, 0), i1 = mesh_.F()(k, 1), i2 = mesh_.F()(k, 2);
      const double uw = u[i1] - u[i0], uv = u[i2] - u[i0];
      const double q = G_(k, 0) * uw * uw + 2 * G_(k, 1) * uw * uv + G_(k, 2) * uv * uv;
      const double root = std::sqrt(q + kSmooth * kSmooth);
      gk[k] = root - kSmooth;
      dg[k] = Eigen::Vector2d(G_(k, 0) * uw + G_(k, 1) * uv, G_(k, 1) * uw + G_(k, 2) * uv) / root;
      for (int c = 0; c < 3; ++c) s[mesh_.F()(k, c)] += gk[k] / 3;
    }
    for (int i = 0; i < u.size(); ++i) r += h(u[i]) * a_[i] * s[i];
    if (grad) {
      for (int i = 0; i < u.size(); ++i) (*grad)[i] += o_.eta * dh(u[i]) * a_[i] * s[i];
      for (int k = 0; k < m; ++k) {
        const int i0 = mesh_.F()(k, 0), i1 = mesh_.F()(k, 1), i2 = mesh_.F()(k, 2);
        const double w = (h(u[i0]) * a_[i0] + h(u[i1]) * a_[i1] + h(u[i2]) * a_[i2]) / 3;
        (*grad)[i1] += o_.eta * w * dg[k][0];
        (*grad)[i2] += o_.eta * w * dg[k][1];
        (*grad)[i0] -= o_.eta * w * (dg[k][0] + dg[k][1]);
      }
    }
    return r;
  }

 private:
  const TriMesh& mesh_;
  const std::vector<int>& cell_;
  const Eigen::VectorXd& a_;
  const Eigen::VectorXd& b_;
  const Eigen::MatrixXd& G_;
  const PartialOptions& o_;
  double bump_norm_ = 1, price_ = 1;
};

// The map's noise level: the area-weighted median over the vertices of the median over the
// samples of |e_jv|. Medians both ways, because an asymmetric part spoils both: its samples'
// images are wrong for every vertex (an RMS over the samples would carry them everywhere),
// and its vertices' images for every sample.
double median_asymmetry(const MatrixXfR& E2, const Eigen::VectorXd& a) {
  const int M = static_cast<int>(E2.rows()), n = static_cast<int>(E2.cols());
  std::vector<double> e(n);
  std::vector<float> column(M);
  for (int v = 0; v < n; ++v) {
    for (int j = 0; j < M; ++j) column[j] = E2(j, v);
    std::nth_element(column.begin(), column.begin() + M / 2, column.end());
    e[v] = std::sqrt(std::max(0.0f, column[M / 2]));
  }
  std::vector<int> order(n);
  for (int v = 0; v < n; ++v) order[v] = v;
  std::sort(order.begin(), order.end(), [&](int p, int q) { return e[p] < e[q] || (e[p] == e[q] && p < q); });
  const double half = 0.5 * a.sum();
  double acc = 0;
  for (int v : order)
    if ((acc += a[v]) >= half) return e[v];
  return n ? e[order.back()] : 0.0;
}

// Projected gradient in the area-weighted metric with Armijo backtracking, so every accepted
// step lowers the objective. Returns the steps taken.
int minimise_membership(const Objective& f, const MatrixXfR& E2, const Eigen::VectorXd& a, double keep,
                        const PartialOptions& o, Eigen::VectorXd& u, std::vector<double>& history) {
  Eigen::VectorXd grad;
  double value = f.evaluate(E2, u, &grad);
  double step = 0.2;
  int steps = 0;
  for (int it = 0; it < o.u_iterations; ++it) {
    const Eigen::VectorXd direction = -grad.cwiseQuotient(a);
    bool accepted = false;
    for (int tries = 0; tries < 30; ++tries, step *= 0.5) {
      const Eigen::VectorXd trial = project_box_halfspace(u + step * direction, a, keep);
      const double predicted = grad.dot(trial - u);
      if (predicted >= 0) break;  // no descent left along the projected arc
      Eigen::VectorXd trial_grad;
      const double trial_value = f.evaluate(E2, trial, &trial_grad);
      if (trial_value <= value + 1e-4 * predicted) {
        const double decrease = value - trial_value;
        u = trial;
        grad = std::move(trial_grad);
        value = trial_value;
        history.push_back(value);
        ++steps;
        accepted = true;
        step *= 2;
        if (decrease <= o.u_tolerance * std::max(1.0, std::abs(value))) return steps;
        break;
      }
    }
    if (!accepted) break;
  }
  return steps;
}

}  // namespace

PartialSymmetrySolver::PartialSymmetrySolver(const TriMesh& mesh, const TriMesh& coarse, const SymmetryResult& full,
                                             int symmetry)
    : PartialSymmetrySolver(coarse, full, symmetry) {
  state_->fine = &mesh;
  state_->transfer = std::make_unique<SelfMapTransfer>(coarse, mesh);
  state_->coarse_basis = std::async(std::launch::async, [&coarse] {
                           return laplace_eigenbasis(coarse, spectral_refinement_eigen_options(coarse, ZoomOutOptions{}));
                         }).share();
}

int PartialSymmetrySolver::working_vertices() const { return state_->mesh->num_vertices(); }

PartialResult PartialSymmetrySolver::solve(const PartialOptions& options) const {
  PartialResult r = solve_on_working_mesh(options);
  if (!state_->transfer) return r;
  const auto t = Clock::now();
  const TriMesh& fine = *state_->fine;
  const TriMesh& coarse = *state_->mesh;
  const SelfMapTransfer& transfer = *state_->transfer;
  const int n = fine.num_vertices();
  r.membership = transfer.interpolate(r.membership).cwiseMax(0.0).cwiseMin(1.0);
  r.full_map = transfer(precise_map_images(coarse, state_->coarse_basis.get(), r.full_map));
  r.part_asymmetry = transfer.interpolate(r.part_asymmetry);
  r.cell_asymmetry = transfer.interpolate(r.cell_asymmetry);
  const Eigen::VectorXd a = fine.vertex_areas() / fine.total_area();
  r.map.assign(n, -1);
  r.area_fraction = 0;
  for (int v = 0; v < n; ++v)
    if (r.membership[v] >= 0.5) {
      r.map[v] = r.full_map[v];
      r.area_fraction += a[v];
    }
  r.fuzzy_partiality = (a.array() * (1.0 - r.membership.array())).sum();
  r.boundary_length = level_set_length(fine, r.membership, 0.5);
  r.boundary_length_relative = r.boundary_length / std::sqrt(fine.total_area());
  const std::vector<int> nearest = transfer.nearest_fine_vertices(r.sample_images);
  for (size_t j = 0; j < nearest.size(); ++j) r.sample_images[j] = vertex_point(fine, nearest[j]);
  r.timings_s["transfer"] = seconds_since(t);
  r.timings_s["total"] += r.timings_s["transfer"];
  return r;
}

PartialResult PartialSymmetrySolver::solve_on_working_mesh(const PartialOptions& given) const {
  if (!(given.partiality >= 0 && given.partiality < 1))
    throw InvalidInput("partial: partiality must be in [0, 1)");
  if (!(given.eta >= 0) || !std::isfinite(given.eta)) throw InvalidInput("partial: eta must be non-negative");
  if (!(given.tolerance > 0) && !(given.tolerance_factor > 0))
    throw InvalidInput("partial: tolerance or its factor must be positive");
  const State& s = *state_;
  const TriMesh& mesh = *s.mesh;
  const auto t_all = Clock::now();
  PartialResult result;
  const int M = static_cast<int>(s.samples.size()), n = mesh.num_vertices();
  const double keep = 1.0 - given.partiality;

  auto t = Clock::now();
  FixedMap g = fix_map(mesh, s.cache, s.S, s.R, s.diameter, s.initial_images, std::vector<char>(M, 1),
                       given.asymmetry_smoothing);
  result.timings_s["map"] += seconds_since(t);
  result.start_asymmetry_median = median_asymmetry(g.E2, s.a);
  PartialOptions o = given;
  if (!(o.tolerance > 0))
    o.tolerance = std::max(o.tolerance_factor * result.start_asymmetry_median,
                           o.tolerance_floor_edges * mesh.edge_lengths().mean() / s.diameter);
  if (!(o.tolerance > 0)) throw InvalidInput("partial: the full map has no distortion to set a tolerance from");
  result.tolerance = o.tolerance;
  const Objective f(mesh, s.cell, s.a, s.b, s.inverse_metric, o);

  // u starts from the local asymmetry of the full candidate (Sec. 6.4), in its RMS form over
  // samples: u = exp(-(rms / τ)²).
  Eigen::VectorXd u(n);
  // `w`: the samples' weights (their areas, times their memberships after the first round).
  auto start = [&](const FixedMap& map, const Eigen::VectorXd& w) {
    const Eigen::VectorXd e = (map.E2.transpose() * w.cast<float>()).cast<double>() / std::max(w.sum(), 1e-300);
    Eigen::VectorXd u0(n);
    for (int v = 0; v < n; ++v) u0[v] = std::exp(-e[v] / (o.tolerance * o.tolerance));
    return project_box_halfspace(u0, s.a, keep);
  };
  u = start(g, s.b);
  result.objective.push_back(f.evaluate(g.E2, u, nullptr));

  double outer_start = result.objective.back();
  for (int outer = 0; outer < o.outer_iterations; ++outer) {
    if (outer > 1 && outer_start - result.objective.back() <= o.outer_tolerance * std::abs(outer_start)) break;
    outer_start = result.objective.back();
    t = Clock::now();
    int steps = 0;
    if (outer > 0 && o.restart_membership) {
      // A crisp part is a local minimum of the u-step (PartialOptions::restart_membership):
      // other starts compete with the current part; the lowest objective wins, so the
      // recorded objective still never increases.
      const Eigen::VectorXd fresh = start(g, s.b.cwiseProduct(f.sample_membership(u)));
      std::vector<double> history;
      steps = minimise_membership(f, g.E2, s.a, keep, o, u, history);
      double best = history.empty() ? result.objective.back() : history.back();
      // Candidates: the fresh start, and its union with the current part (which lets a region
      // that the new map finds symmetric come back without giving up the current drops).
      for (const Eigen::VectorXd& c0 : {fresh, project_box_halfspace(fresh.cwiseMax(u), s.a, keep)}) {
        Eigen::VectorXd c = c0;
        std::vector<double> c_history = {f.evaluate(g.E2, c, nullptr)};
        const int c_steps = minimise_membership(f, g.E2, s.a, keep, o, c, c_history);
        if (c_history.back() < best) {
          best = c_history.back();
          u = std::move(c);
          history = {best};
          steps = std::max(steps, c_steps);
        }
      }
      result.objective.insert(result.objective.end(), history.begin(), history.end());
    } else {
      steps = minimise_membership(f, g.E2, s.a, keep, o, u, result.objective);
    }
    result.iterations += steps;
    result.timings_s["membership"] += seconds_since(t);
    if (outer + 1 == o.outer_iterations) break;
    // g-step: weighted GMDS (Eq. 30) with weights u_i u_j times the detector's stress weights.
    t = Clock::now();
    const Eigen::VectorXd us = f.sample_membership(u);
    Eigen::MatrixXd W = us * us.transpose();
    const Eigen::MatrixXd G = gaussian_stress_weights(s.D, o.gmds_weight_sigma * s.diameter);
    if (G.size() > 0) W = W.cwiseProduct(G);
    std::vector<char> in_part(M);
    for (int j = 0; j < M; ++j) in_part[j] = us[j] >= 0.5;
    // Samples outside the part have no trustworthy image (the full map compromised there),
    // and neither have some inside it: a limb folded onto itself where its partner is missing
    // is locally isometric, so the u-step may keep it. The part's samples whose images agree
    // best with the part (least RMS error over its vertices, the best `trusted_fraction`)
    // re-seed every other sample: the vertex whose distances to their images best match its
    // distances to them (the dense map, restricted to them). A least-squares placement is
    // spoilt by a few wrong references, so not every sample of the part is trusted
    // (PartialOptions::trusted_fraction).
    std::vector<SurfacePoint> images = g.images;
    {
      std::vector<std::pair<double, int>> rms;
      for (int j = 0; j < M; ++j) {
        if (!in_part[j]) continue;
        double num = 0, den = 0;
        for (int v = 0; v < n; ++v) {
          num += s.a[v] * u[v] * g.E2(j, v);
          den += s.a[v] * u[v];
        }
        rms.emplace_back(num / std::max(den, 1e-300), j);
      }
      std::sort(rms.begin(), rms.end());
      const size_t count = std::max<size_t>(8, static_cast<size_t>(o.trusted_fraction * rms.size()));
      std::vector<char> trusted(M, 0);
      for (size_t q = 0; q < std::min(count, rms.size()); ++q) trusted[rms[q].second] = 1;
      // A sample of the part keeps its (refined, sub-vertex) image unless the trusted
      // placement lies more than R away: re-seeding all would cost precision on good maps.
      const std::vector<int> from_trusted = masked_dense_map(s.S, g.I, trusted, s.R, s.samples);
      for (int j = 0; j < M; ++j) {
        if (trusted[j]) continue;
        const int w = from_trusted[j];
        if (!in_part[j] || s.cache.to_vertex(images[j], w) > s.R) images[j] = vertex_point(mesh, w);
      }
    }
    GmdsOptions go;
    go.max_iterations = o.gmds_iterations;
    images = refine_gmds(s.cache, s.D, images, W, go).images;
    FixedMap next = fix_map(mesh, s.cache, s.S, s.R, s.diameter, std::move(images), in_part,
                                 o.asymmetry_smoothing);
    const double before = result.objective.back(), after = f.evaluate(next.E2, u, nullptr);
    result.timings_s["map"] += seconds_since(t);
    if (after < before) {
      g = std::move(next);
      result.objective.push_back(after);
    } else {
      // A mended map may pay off only with a new part (the region it mends is dropped under
      // the current u): a fresh u-step on it competes; the objective stays monotone.
      Eigen::VectorXd c = start(next, s.b.cwiseProduct(us));
      std::vector<double> c_history = {f.evaluate(next.E2, c, nullptr)};
      minimise_membership(f, next.E2, s.a, keep, o, c, c_history);
      if (!(c_history.back() < before)) break;  // the old map and part stay
      u = std::move(c);
      g = std::move(next);
      result.objective.push_back(c_history.back());
    }
    if (steps == 0) break;
  }

  if (o.drop_fixed_patches) {
    const std::vector<char> fixed =
        map_fixed_faces(mesh, s.S, g.map, 0.5 * s.R, area_weighted_vertex_normals(mesh));
    // Connected patches of fixed faces across shared edges, each measured against πR² (not the
    // corners' vertex regions: joined at single vertices, those merge small patches into ones
    // above the disc, and bench_partial's cat0 lost IoU 0.858 -> 0.562, centaur0 0.925 -> 0.396).
    const double disc = M_PI * s.R * s.R / (s.sqrt_area * s.sqrt_area);  // as a fraction of the area
    std::vector<char> seen(mesh.num_faces(), 0);
    std::vector<int> stack;
    for (int f0 = 0; f0 < mesh.num_faces(); ++f0) {
      if (!fixed[f0] || seen[f0]) continue;
      std::vector<int> faces;
      double area = 0;
      seen[f0] = 1;
      stack.assign(1, f0);
      while (!stack.empty()) {
        const int f = stack.back();
        stack.pop_back();
        faces.push_back(f);
        area += mesh.face_areas()[f] / mesh.total_area();
        for (int k = 0; k < 3; ++k) {
          const int h = mesh.face_neighbor(f, k);
          if (h >= 0 && fixed[h] && !seen[h]) {
            seen[h] = 1;
            stack.push_back(h);
          }
        }
      }
      if (area <= disc) continue;
      for (int f : faces)
        for (int c = 0; c < 3; ++c) u[mesh.F()(f, c)] = 0;
    }
  }
  // Crisp part and its measures.
  result.membership = u;
  result.full_map = g.map;
  result.sample_images = g.images;
  result.map.assign(n, -1);
  double kept_area = 0;
  for (int v = 0; v < n; ++v)
    if (u[v] >= 0.5) {
      result.map[v] = g.map[v];
      kept_area += s.a[v];
    }
  result.area_fraction = kept_area;
  result.fuzzy_partiality = (s.a.array() * (1.0 - u.array())).sum();
  result.boundary_length = level_set_length(mesh, u, 0.5);
  result.boundary_length_relative = result.boundary_length / s.sqrt_area;
  double sum = 0;
  long pairs = 0;
  const Eigen::VectorXd us = f.sample_membership(u);
  for (int i = 0; i < M; ++i) {
    if (us[i] < 0.5) continue;
    for (int j = 0; j < M; ++j) {
      if (j == i || us[j] < 0.5) continue;
      const SurfacePoint& p = g.images[j];
      double d = 0;
      for (int c = 0; c < 3; ++c) d += p.bary[c] * g.I(i, mesh.F()(p.face, c));
      const double e = std::abs(d - s.D(i, j)) / s.diameter;
      result.distortion_max = std::max(result.distortion_max, e);
      sum += e;
      ++pairs;
    }
  }
  result.distortion_mean = pairs ? sum / pairs : 0;
  {
    const Eigen::VectorXd w = s.b.cwiseProduct(us);
    result.part_asymmetry =
        ((g.E2.transpose() * w.cast<float>()).cast<double>() / std::max(w.sum(), 1e-300)).cwiseSqrt();
    const Eigen::VectorXf au = (s.a.array() * u.array()).cast<float>().matrix();
    const Eigen::VectorXd t = (g.E2 * au).cast<double>() / std::max(double(au.sum()), 1e-300);
    result.cell_asymmetry.resize(n);
    for (int v = 0; v < n; ++v) result.cell_asymmetry[v] = std::sqrt(t[s.cell[v]]);
  }
  result.full_distortion_max = s.full_max;
  result.full_distortion_mean = s.full_mean;
  result.timings_s["total"] = seconds_since(t_all);
  return result;
}

SymmetryOptions partial_start_options() {
  SymmetryOptions o;
  o.accept_cap = 0.05;
  o.max_rejections = 4;
  // The partial solver's own weighted GMDS steps (Eq. 30) refine the start, and τ is set from
  // its noise: settled starts lowered the noise and moved bench_partial's IoUs both ways
  // (david0 0.908 -> 0.966, victoria0 0.913 -> 0.861), for 0.1 s a map.
  o.gmds_settle_iterations = 0;
  // A partial symmetry's full map may keep the partnerless part in place: up to the area a
  // part may drop (the generated humanoid without a foot keeps 0.10-0.11), no more (SHREC'07
  // human 9: the identity with the legs swapped keeps 0.32-0.37, and started from it the part
  // kept the torso unmoved).
  o.max_fixed_patch = PartialOptions{}.partiality;
  return o;
}

PartialStart start_partial_symmetry(const TriMesh& mesh, const PartialStartOptions& options,
                                    const ProgressFn& progress, const PartialOptions& solve_options) {
  PartialStart start;
  if (std::optional<TriMesh> copy =
          simplified_copy(mesh, options.simplify_above, options.simplified_vertices, &start.not_simplified))
    start.copy = std::make_unique<TriMesh>(std::move(*copy));
  // A coarse mesh, as detect_with does: too few vertices for the samples (a 4-vertex
  // tetrahedron had no candidate to start from) and coarse first-order geodesics.
  if (!start.copy)
    if (std::optional<TriMesh> copy = subdivided_copy(mesh, options.subdivide_below))
      start.copy = std::make_unique<TriMesh>(std::move(*copy));
  SymmetryOptions detect = options.detect;
  if (start.copy) detect.guide = guide_on(detect.guide, mesh, *start.copy);
  start.full = detect_symmetries(start.copy ? *start.copy : mesh, detect, progress);
  const int found = static_cast<int>(start.full.symmetries.size());
  if (options.starts < 1) throw InvalidInput("partial: starts must be >= 1, not " + std::to_string(options.starts));
  if (options.symmetry >= found || options.symmetry == 0)
    throw InvalidInput("partial: symmetry " + std::to_string(options.symmetry) + " is not a candidate (" +
                       std::to_string(found - 1) + " found besides the identity)");
  // The starts: the one asked for, or the `starts` least distorted non-identity candidates.
  std::vector<int> starts;
  if (options.symmetry > 0) {
    starts.push_back(options.symmetry);
  } else {
    for (int k = 1; k < found; ++k) starts.push_back(k);
    std::stable_sort(starts.begin(), starts.end(), [&](int a, int b) {
      return start.full.symmetries[a].distortion_mean < start.full.symmetries[b].distortion_mean;
    });
    if (static_cast<int>(starts.size()) > options.starts) starts.resize(options.starts);
  }
  start.solve_options = solve_options;
  double best = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < starts.size(); ++i) {
    const int k = starts[i];
    report_progress(progress, "partial starts", double(i) / starts.size());
    auto solver = start.copy ? std::make_unique<PartialSymmetrySolver>(mesh, *start.copy, start.full, k)
                             : std::make_unique<PartialSymmetrySolver>(mesh, start.full, k);
    PartialResult r = solver->solve(start.solve_options);
    // Objectives compare at one τ: the first (least distorted) start's.
    if (i == 0 && starts.size() > 1 && !(start.solve_options.tolerance > 0)) start.solve_options.tolerance = r.tolerance;
    const double objective = r.objective.empty() ? 0.0 : r.objective.back();
    start.trials.push_back({k, objective, r.area_fraction, r.distortion_mean});
    if (!start.solver || objective < best) {
      best = objective;
      start.symmetry = k;
      start.solver = std::move(solver);
      start.result = std::move(r);
    }
  }
  if (!starts.empty()) report_progress(progress, "partial starts", 1.0);
  return start;
}

int least_distorted_symmetry(const SymmetryResult& result, const std::string& kind) {
  int best = -1;
  for (size_t k = 1; k < result.symmetries.size(); ++k) {
    if (!kind.empty() && result.symmetries[k].kind != kind) continue;
    if (best < 0 || result.symmetries[k].distortion_mean < result.symmetries[best].distortion_mean)
      best = static_cast<int>(k);
  }
  return best;
}

std::vector<PartialSweepPoint> partial_symmetry_sweep(const PartialSymmetrySolver& solver,
                                                      const std::vector<double>& partialities,
                                                      const std::vector<double>& etas,
                                                      const PartialOptions& base, const ProgressFn& progress) {
  std::vector<PartialSweepPoint> points;
  const size_t total = partialities.size() * etas.size();
  for (double lambda : partialities)
    for (double eta : etas) {
      report_progress(progress, "partial sweep", double(points.size()) / std::max<size_t>(1, total));
      PartialOptions o = base;
      o.partiality = lambda;
      o.eta = eta;
      PartialSweepPoint p;
      p.partiality = lambda;
      p.eta = eta;
      p.result = solver.solve(o);
      points.push_back(std::move(p));
    }
  report_progress(progress, "partial sweep", 1.0);
  for (auto& p : points) {
    p.pareto = true;
    const double dp = 1 - p.result.area_fraction, ep = p.result.distortion_mean;
    for (const auto& q : points) {
      const double dq = 1 - q.result.area_fraction, eq = q.result.distortion_mean;
      if (dq <= dp && eq <= ep && (dq < dp || eq < ep)) {
        p.pareto = false;
        break;
      }
    }
  }
  return points;
}

}  // namespace isosym
