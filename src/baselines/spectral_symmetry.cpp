// SPDX-License-Identifier: MPL-2.0
// Spectral self-symmetry baselines: Ovsjanikov et al. 2008 (sign signatures of the GPS
// embedding) and functional maps refined by ZoomOut (Melzi et al. 2019).
#include "../detail/cached_rows.hpp"
#include "../detail/closest_point.hpp"
#include "../detail/detection_record.hpp"
#include "../detail/drop_distorted_maps.hpp"
#include "../detail/sample_pair_distortion.hpp"
#include "../detail/stage_log.hpp"
#include "isosym/baselines.hpp"
#include "isosym/gmds.hpp"
#include "isosym/sampling.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>

namespace isosym {
namespace {

using detail::Clock;
using detail::logf;
using detail::seconds_since;

// The first `count` non-constant eigenfunctions whose eigenvalue has no neighbour within the
// relative gap `tolerance` (Ovsjanikov et al. 2008, Sec. 4: only for those is a symmetry's
// action a sign, T*φ = ±φ).
std::vector<int> simple_eigenfunctions(const Eigen::VectorXd& lambda, int count, double tolerance) {
  std::vector<int> out;
  const int K = static_cast<int>(lambda.size());
  for (int i = 1; i < K && static_cast<int>(out.size()) < count; ++i) {
    const bool below = i > 1 && lambda[i] - lambda[i - 1] <= tolerance * lambda[i];
    // The last computed eigenvalue may have an uncomputed twin: it is not used.
    const bool above = i + 1 >= K || lambda[i + 1] - lambda[i] <= tolerance * lambda[i + 1];
    if (!below && !above) out.push_back(i);
  }
  return out;
}

// GPS embedding (Rustamov 2007) restricted to `used`: Φ(x)_k = φ_{used_k}(x) / sqrt(λ).
Eigen::MatrixXd gps_embedding(const LaplaceEigenbasis& b, const std::vector<int>& used) {
  Eigen::MatrixXd G(b.eigenvectors.rows(), used.size());
  for (size_t k = 0; k < used.size(); ++k)
    G.col(k) = b.eigenvectors.col(used[k]) / std::sqrt(std::max(b.eigenvalues[used[k]], 1e-300));
  return G;
}

std::vector<int> signs_of(unsigned mask, int K) {
  std::vector<int> s(K);
  for (int k = 0; k < K; ++k) s[k] = (mask >> k) & 1u ? -1 : 1;
  return s;
}

// E(s) for every signature s (bit k set: φ_k flipped) and the nearest-neighbour maps.
struct SignatureScan {
  std::vector<SignatureScore> scores;  // ascending E
  std::vector<unsigned> masks;         // same order
};

SignatureScan scan_signatures(const Eigen::MatrixXd& G, const ProgressFn& progress) {
  const int K = static_cast<int>(G.cols());
  const double scale = G.rowwise().norm().mean();
  SignatureScan scan;
  std::vector<std::pair<double, unsigned>> e;
  const unsigned total = 1u << K;
  const NearestRowSearch search(G);
  // E(s) is a mean over points: estimated on at most 2000 evenly strided vertices (the
  // nearest neighbour is still sought among all), which changes it by well under 1%.
  const Eigen::Index n = G.rows(), stride = std::max<Eigen::Index>(1, (n + 1999) / 2000);
  Eigen::MatrixXd Gq((n + stride - 1) / stride, K);
  for (Eigen::Index v = 0, r = 0; v < n; v += stride, ++r) Gq.row(r) = G.row(v);
  for (unsigned mask = 0; mask < total; ++mask) {
    report_progress(progress, "signatures", double(mask) / total);
    Eigen::MatrixXd Q = Gq;
    for (int k = 0; k < K; ++k)
      if ((mask >> k) & 1u) Q.col(k) = -Q.col(k);
    std::vector<double> dist;
    search.query(Q, &dist);
    const double E = std::accumulate(dist.begin(), dist.end(), 0.0) / double(dist.size()) / scale;
    e.push_back({mask == 0 ? 0.0 : E, mask});  // the identity scores 0 by definition
  }
  std::stable_sort(e.begin(), e.end());
  for (const auto& [E, mask] : e) {
    scan.scores.push_back({signs_of(mask, K), E});
    scan.masks.push_back(mask);
  }
  return scan;
}

std::vector<int> signature_map(const Eigen::MatrixXd& G, unsigned mask) {
  Eigen::MatrixXd Q = G;
  for (int k = 0; k < G.cols(); ++k)
    if ((mask >> k) & 1u) Q.col(k) = -Q.col(k);
  return nearest_rows(Q, G);
}

// The same from the images' distance maps I (row i = distances from images[i]).
double mean_distortion(const MatrixXfR& I, const std::vector<int>& images, const Eigen::MatrixXd& D,
                       double diameter) {
  const int M = static_cast<int>(images.size());
  double sum = 0;
  for (int i = 0; i < M; ++i)
    for (int j = 0; j < M; ++j)
      if (i != j) sum += std::abs(double(I(i, images[j])) - D(i, j));
  return M > 1 ? sum / (double(M) * (M - 1)) / diameter : 0;
}

// Mean sample distortion (Eq. 8, mean form) of a dense self-map, as a fraction of the diameter.
// Only the first `limit` samples (an FPS prefix is itself an FPS) are used when limit > 0.
double mean_distortion(const GeodesicSolver& solver, const FarthestPointSamples& fps,
                       const std::vector<int>& T, double diameter, int limit = 0) {
  std::vector<int> imgs;
  for (int x : fps.samples) {
    if (limit > 0 && static_cast<int>(imgs.size()) >= limit) break;
    imgs.push_back(T[x]);
  }
  return mean_distortion(solver.distance_matrix(imgs), imgs, fps.D, diameter);
}

}  // namespace

OvsjanikovResult ovsjanikov_symmetries(const TriMesh& mesh, const OvsjanikovOptions& options,
                                       const ProgressFn& progress) {
  const auto t_all = Clock::now();
  auto t = Clock::now();
  EigenOptions eo = options.eigen;
  eo.count = std::min(std::max(options.max_eigenpairs, eo.count), mesh.num_vertices() - 1);
  report_progress(progress, "eigenbasis", 0);
  const LaplaceEigenbasis basis = laplace_eigenbasis(mesh, eo);
  const double t_eigen = seconds_since(t);

  OvsjanikovResult out;
  out.eigenfunctions = simple_eigenfunctions(basis.eigenvalues, options.eigenfunctions,
                                             options.repeated_tolerance);
  if (out.eigenfunctions.empty())
    throw SolverError("ovsjanikov: no eigenvalue of multiplicity one among the first " +
                      std::to_string(eo.count));
  logf(options.log, "ovsjanikov: %zu eigenfunctions of multiplicity one (first %d, last %d)",
       out.eigenfunctions.size(), out.eigenfunctions.front(), out.eigenfunctions.back());
  t = Clock::now();
  const Eigen::MatrixXd G = gps_embedding(basis, out.eigenfunctions);
  const SignatureScan scan = scan_signatures(G, progress);
  out.signatures = scan.scores;
  for (size_t r = 0; r < std::min<size_t>(6, scan.masks.size()); ++r) {
    std::string s;
    for (int x : scan.scores[r].signs) s += x > 0 ? '+' : '-';
    logf(options.log, "ovsjanikov: signature %s  E = %.3g", s.c_str(), scan.scores[r].energy);
  }
  std::vector<std::vector<int>> maps;
  double best_energy = -1;  // E(s_1), the best non-trivial signature
  for (size_t r = 0; r < scan.masks.size(); ++r) {
    if (scan.masks[r] == 0) continue;
    const double E = scan.scores[r].energy;
    if (best_energy < 0) best_energy = E;
    if (E > options.accept_energy || E > std::max(best_energy, options.accept_relative * best_energy))
      break;  // ascending E: no later signature qualifies
    maps.push_back(signature_map(G, scan.masks[r]));
  }
  const double t_sign = seconds_since(t);
  t = Clock::now();
  report_progress(progress, "measure", 0);
  out.result = measure_symmetries(mesh, maps, options.measure);
  out.result.coarse_candidates = static_cast<int>(scan.masks.size());
  out.result.refined_candidates = static_cast<int>(maps.size());
  out.result.accept_distortion = options.accept_energy;
  out.result.timings_s["eigenbasis"] = t_eigen;
  out.result.timings_s["signatures"] = t_sign;
  out.result.timings_s["measure"] = seconds_since(t);
  out.result.timings_s["total"] = seconds_since(t_all);
  report_progress(progress, "done", 1);
  return out;
}

namespace {

// Nearest involutive orthogonal matrix to C: an isometric involution T has C orthogonal with
// C² = I, i.e. symmetric with eigenvalues ±1; the projection keeps the eigenvectors of the
// symmetric part and rounds its eigenvalues to their signs.
Eigen::MatrixXd nearest_involution(const Eigen::MatrixXd& C) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (C + C.transpose()));
  const Eigen::VectorXd s = es.eigenvalues().unaryExpr([](double x) { return x < 0 ? -1.0 : 1.0; });
  return es.eigenvectors() * s.asDiagonal() * es.eigenvectors().transpose();
}

}  // namespace

// C_ij = <φ_i, φ_j ∘ T>_M: the functional map of the pull-back by T.
Eigen::MatrixXd functional_map(const LaplaceEigenbasis& b, const std::vector<int>& T, int k) {
  const Eigen::Index n = b.eigenvectors.rows();
  if (static_cast<Eigen::Index>(T.size()) != n || k < 1 || k > b.eigenvectors.cols())
    throw InvalidInput("functional_map: a map of " + std::to_string(T.size()) + " vertices and k = " +
                       std::to_string(k) + " for a basis of " + std::to_string(b.eigenvectors.cols()) +
                       " functions on " + std::to_string(n) + " vertices");
  Eigen::MatrixXd PT(n, k);
  for (Eigen::Index v = 0; v < n; ++v) {
    if (T[v] < 0 || T[v] >= n)
      throw InvalidInput("functional_map: image " + std::to_string(T[v]) + " of vertex " + std::to_string(v) +
                         " out of range");
    PT.row(v) = b.eigenvectors.row(T[v]).head(k);
  }
  return (b.eigenvectors.leftCols(k).transpose() * b.mass.asDiagonal()) * PT;
}

std::vector<int> zoomout_subsample(const TriMesh& mesh, int count, int k_final) {
  const int n = mesh.num_vertices();
  if (count <= 0) return {};
  count = std::max(count, 2 * k_final);
  if (count >= n) return {};
  std::vector<int> out;
  Eigen::VectorXd dist = Eigen::VectorXd::Constant(n, std::numeric_limits<double>::infinity());
  int next = 0;
  for (int c = 0; c < count; ++c) {
    out.push_back(next);
    const Eigen::RowVector3d p = mesh.V().row(next);
    dist = dist.cwiseMin((mesh.V().rowwise() - p).rowwise().squaredNorm());
    dist.maxCoeff(&next);
  }
  return out;
}

std::vector<SurfacePoint> precise_map_images(const TriMesh& mesh, const LaplaceEigenbasis& basis,
                                             const std::vector<int>& map) {
  const int n = mesh.num_vertices();
  const Eigen::MatrixXd& Phi = basis.eigenvectors;
  if (Phi.rows() != n || basis.mass.size() != n || Phi.cols() < 1)
    throw InvalidInput("precise_map_images: the eigenbasis has " + std::to_string(Phi.rows()) + " rows for " +
                       std::to_string(n) + " vertices");
  if (static_cast<int>(map.size()) != n)
    throw InvalidInput("precise_map_images: " + std::to_string(map.size()) + " images for " + std::to_string(n) +
                       " vertices");
  for (int g : map)
    if (g < 0 || g >= n) throw InvalidInput("precise_map_images: image " + std::to_string(g) + " out of range");
  // C = Φᵀ M Π Φ, and Φ C: row x is the smooth image of Φ(x)'s point.
  Eigen::MatrixXd PhiT(n, Phi.cols());
  for (int x = 0; x < n; ++x) PhiT.row(x) = Phi.row(map[x]);
  const Eigen::MatrixXd C = Phi.transpose() * basis.mass.asDiagonal() * PhiT;
  const Eigen::MatrixXd target = Phi * C;
  std::vector<SurfacePoint> images(n);
#pragma omp parallel for schedule(static)
  for (int x = 0; x < n; ++x) {
    const Eigen::VectorXd t = target.row(x).transpose();
    double best = std::numeric_limits<double>::infinity();
    const int g = map[x];
    for (int k = mesh.vf_offsets()[g]; k < mesh.vf_offsets()[g + 1]; ++k) {
      const int f = mesh.vertex_faces()[k];
      const Eigen::VectorXd a = Phi.row(mesh.F()(f, 0)).transpose(), b = Phi.row(mesh.F()(f, 1)).transpose(),
                            c = Phi.row(mesh.F()(f, 2)).transpose();
      const Eigen::Vector3d w = detail::closest_barycentric(t, a, b, c);
      const double d = (w[0] * a + w[1] * b + w[2] * c - t).squaredNorm();
      if (d < best) {
        best = d;
        images[x].face = f;
        images[x].bary = w;
      }
    }
    if (!(best < std::numeric_limits<double>::infinity())) images[x].face = -1;  // g has no face
  }
  for (int x = 0; x < n; ++x)
    if (images[x].face < 0)
      throw InvalidInput("precise_map_images: image vertex " + std::to_string(map[x]) + " is in no face");
  return images;
}

namespace {

using RowMajorMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Nearest rows of Φ_k (the first k = query.cols() entries of the rows of `target`, a row-major
// Φ) to each query row, each sought within `rings` rings of its start vertex and re-centred
// while the best lies on the outermost ring.
std::vector<int> nearest_rows_near(const Eigen::MatrixXd& query, const RowMajorMatrix& target, const TriMesh& mesh,
                                   const std::vector<int>& start, int rings) {
  const int nq = static_cast<int>(query.rows()), n = static_cast<int>(target.rows());
  const Eigen::Index k = query.cols();
  const auto& off = mesh.vv_offsets();
  const auto& nbr = mesh.vertex_neighbors();
  std::vector<int> out(nq);
#pragma omp parallel
  {
    std::vector<int> stamp(n, -1), ring(n, 0), ball;
    int tick = 0;
#pragma omp for schedule(dynamic, 64)
    for (int q = 0; q < nq; ++q) {
      const Eigen::RowVectorXd x = query.row(q);
      int centre = start[q], best = centre;
      for (int recentre = 0; recentre < 64; ++recentre) {
        ++tick;
        ball.assign(1, centre);
        stamp[centre] = tick;
        ring[centre] = 0;
        for (size_t h = 0; h < ball.size(); ++h) {
          const int v = ball[h];
          if (ring[v] == rings) continue;
          for (int e = off[v]; e < off[v + 1]; ++e)
            if (stamp[nbr[e]] != tick) {
              stamp[nbr[e]] = tick;
              ring[nbr[e]] = ring[v] + 1;
              ball.push_back(nbr[e]);
            }
        }
        double best_d = std::numeric_limits<double>::infinity();
        for (int v : ball) {  // ties to the lower index, as the exhaustive search
          // In blocks of 32 coordinates, dropping a vertex once its partial sum exceeds the
          // best (the ball starts at its centre, usually near the best): the local searches
          // take a quarter to a third less time at 5k vertices, for the same maps (only the
          // order of the additions changed).
          const double* row = target.row(v).data();
          double d = 0;
          Eigen::Index i = 0;
          for (; i + 32 <= k && d <= best_d; i += 32)
            d += (Eigen::Map<const Eigen::VectorXd>(row + i, 32) - x.segment(i, 32).transpose()).squaredNorm();
          if (d > best_d) continue;
          if (i < k) d += (Eigen::Map<const Eigen::VectorXd>(row + i, k - i) - x.segment(i, k - i).transpose()).squaredNorm();
          if (d < best_d || (d == best_d && v < best)) {
            best_d = d;
            best = v;
          }
        }
        if (ring[best] < rings || best == centre) break;
        centre = best;
      }
      out[q] = best;
    }
  }
  return out;
}

// Eq. 8 in its mean form over the sample pairs, for a dense map.
double mean_sample_distortion(DistanceMapCache& cache, const FarthestPointSamples& fps, const std::vector<int>& map) {
  std::vector<int> imgs;
  for (int x : fps.samples) imgs.push_back(map[x]);
  return detail::sample_pair_distortion(detail::cached_rows(cache, imgs), imgs, fps.D).mean;
}

// For every vertex, the subsample vertex fewest rings away (ties: the first reached).
std::vector<int> nearest_subsample_vertex(const TriMesh& mesh, const std::vector<int>& S) {
  const int n = mesh.num_vertices();
  std::vector<int> owner(n, -1), queue;
  for (size_t r = 0; r < S.size(); ++r)
    if (owner[S[r]] < 0) {
      owner[S[r]] = static_cast<int>(r);
      queue.push_back(S[r]);
    }
  for (size_t h = 0; h < queue.size(); ++h)
    for (int e = mesh.vv_offsets()[queue[h]]; e < mesh.vv_offsets()[queue[h] + 1]; ++e) {
      const int w = mesh.vertex_neighbors()[e];
      if (owner[w] < 0) {
        owner[w] = owner[queue[h]];
        queue.push_back(w);
      }
    }
  return owner;
}

}  // namespace

std::vector<int> zoomout_refine(const LaplaceEigenbasis& basis, const Eigen::MatrixXd& C0,
                                const ZoomOutRefineOptions& options) {
  const int available = static_cast<int>(basis.eigenvectors.cols());
  const int k_final = options.k_final, step = options.step;
  const Eigen::Index n = basis.eigenvectors.rows();
  if (k_final > available || C0.rows() != C0.cols() || C0.rows() > k_final || step < 1)
    throw InvalidInput("zoomout_refine: need square C0 of size <= k_final <= #eigenfunctions, step >= 1");
  if (options.mesh && options.mesh->num_vertices() != n)
    throw InvalidInput("zoomout_refine: the mesh has " + std::to_string(options.mesh->num_vertices()) +
                       " vertices, the basis " + std::to_string(n));
  // Melzi et al. 2019, Alg. 1: alternate the point map T(x) = argmin_y |Φ_k(y) - Φ_k(x) C|
  // (since φ_j∘T ≈ Σ_i C_ij φ_i) and the functional map of T on k + step functions.
  // With a subsample S (their accelerated variant) the point map is sought only for x in S
  // (images still among all vertices) and C is the least-squares fit Φ_S C ≈ Φ_T(S); the
  // last map is computed for every vertex.
  const std::vector<int>& S = options.subsample;
  const bool sub = !S.empty() && static_cast<Eigen::Index>(S.size()) < n;
  const bool local = options.mesh && options.local_rings > 0;
  std::vector<int> previous;  // the last point map: on S (sub) or on all vertices
  // Φ_{k_final} row-major, once: the searches and the gathers read vertices' rows, and each
  // step's Φ_k is the first k entries of each (a copy of Φ_k per step cost 7% of the run).
  const RowMajorMatrix Phi_rows = local || sub ? RowMajorMatrix(basis.eigenvectors.leftCols(k_final)) : RowMajorMatrix();
  const auto search = [&](const Eigen::MatrixXd& Q, const std::vector<int>& rows) {
    const int k = static_cast<int>(Q.cols());
    if (!local || k < options.local_from_k || previous.empty())
      return nearest_rows(Q, basis.eigenvectors.leftCols(k));
    std::vector<int> start(Q.rows());
    if (rows.empty()) {  // all vertices
      if (sub) {
        const std::vector<int> owner = nearest_subsample_vertex(*options.mesh, S);
        for (Eigen::Index v = 0; v < n; ++v) start[v] = previous[owner[v]];
      } else {
        start = previous;
      }
    } else {
      start = previous;  // on S, row r
    }
    return nearest_rows_near(Q, Phi_rows, *options.mesh, start, options.local_rings);
  };
  // On S, every step's least-squares fit has A = Φ_S restricted to its first k columns, so
  // AᵀA is the leading block of Φ_Sᵀ Φ_S, formed once.
  Eigen::MatrixXd Phi_S, gram_S;
  if (sub) {
    Phi_S.resize(static_cast<Eigen::Index>(S.size()), k_final);
    for (size_t r = 0; r < S.size(); ++r) Phi_S.row(static_cast<Eigen::Index>(r)) = Phi_rows.row(S[r]);
    gram_S = Phi_S.transpose() * Phi_S;
  }
  Eigen::MatrixXd C = options.involution ? nearest_involution(C0) : C0;
  int k = static_cast<int>(C0.rows());
  for (;;) {
    if (!sub || k >= k_final) {
      const std::vector<int> T = search(basis.eigenvectors.leftCols(k) * C, {});
      if (k >= k_final) return T;
      previous = T;
      k = std::min(k + step, k_final);
      C = functional_map(basis, T, k);
    } else {
      const std::vector<int> TS = search(Phi_S.leftCols(k) * C, S);
      previous = TS;
      k = std::min(k + step, k_final);
      Eigen::MatrixXd B(S.size(), k);
      for (size_t r = 0; r < S.size(); ++r) B.row(static_cast<Eigen::Index>(r)) = Phi_rows.row(TS[r]).head(k);
      C = gram_S.topLeftCorner(k, k).ldlt().solve(Phi_S.leftCols(k).transpose() * B);
    }
    if (options.involution) C = nearest_involution(C);
  }
}

ZoomOutResult zoomout_symmetries(const TriMesh& mesh, const ZoomOutOptions& options,
                                 const ProgressFn& progress) {
  const auto t_all = Clock::now();
  const int n = mesh.num_vertices();
  const int k_final = std::min(options.k_final, n - 1);
  const int k_init = std::min(options.k_init, k_final);
  auto t = Clock::now();
  EigenOptions eo = options.eigen;
  eo.count = std::max(k_final, 41);  // enough to find the signature eigenfunctions too
  eo.count = std::min(eo.count, n - 1);
  report_progress(progress, "eigenbasis", 0);
  const LaplaceEigenbasis basis = laplace_eigenbasis(mesh, eo);
  const double t_eigen = seconds_since(t);

  // Signs without ground truth: Ovsjanikov's E(s) ranks the signatures of the first simple
  // eigenfunctions; each of the best non-trivial ones seeds one ZoomOut run.
  t = Clock::now();
  const std::vector<int> used = simple_eigenfunctions(basis.eigenvalues, options.signature_eigenfunctions,
                                                      options.repeated_tolerance);
  if (used.empty()) throw SolverError("zoomout: no eigenvalue of multiplicity one");
  const Eigen::MatrixXd G = gps_embedding(basis, used);
  const SignatureScan scan = scan_signatures(G, {});
  const double t_sign = seconds_since(t);

  t = Clock::now();
  const GeodesicSolver solver(mesh);
  const FarthestPointSamples fps = farthest_point_samples(solver, std::min(options.measure.samples, n));
  const double diameter = std::max(fps.D.maxCoeff(), double(fps.maps.maxCoeff()));
  ZoomOutResult out;
  // d_Π (mean form) of a map to the identity, against the covering radius: a run that falls
  // back to the identity is no candidate (it would set the relative bar at zero distortion).
  const auto is_identity = [&](const std::vector<int>& T) {
    double sum = 0;
    for (size_t i = 0; i < fps.samples.size(); ++i) sum += fps.maps(Eigen::Index(i), T[fps.samples[i]]);
    return sum / double(fps.samples.size()) <= fps.covering_radius;
  };
  // Screening: each candidate signature gives C_0 = diag(±1) on k_init functions (the
  // signature's signs where it has them, else the sign of the diagonal of the functional map
  // of its nearest-neighbour map: a symmetry acts on a simple eigenfunction as ±1, so the
  // diagonal's sign is that action) and the point map of C_0; the `refine` best by sample
  // distortion go through ZoomOut.
  std::vector<Eigen::MatrixXd> starts;
  for (size_t r = 0; r < scan.masks.size() && int(out.candidates.size()) < options.candidates; ++r) {
    if (scan.masks[r] == 0) continue;
    const unsigned mask = scan.masks[r];
    const Eigen::MatrixXd C_nn = functional_map(basis, signature_map(G, mask), k_init);
    Eigen::MatrixXd C0 = Eigen::MatrixXd::Zero(k_init, k_init);
    for (int i = 0; i < k_init; ++i) C0(i, i) = C_nn(i, i) < 0 ? -1 : 1;
    C0(0, 0) = 1;  // constants map to constants
    for (size_t k = 0; k < used.size(); ++k)
      if (used[k] < k_init) C0(used[k], used[k]) = ((mask >> k) & 1u) ? -1 : 1;
    const std::vector<int> T0 = zoomout_refine(basis, C0, {k_init, options.step, false, {}});
    ZoomOutCandidate c;
    c.signs = scan.scores[r].signs;
    c.energy = scan.scores[r].energy;
    c.identity = is_identity(T0);
    c.initial_distortion = c.identity ? 0 : mean_distortion(solver, fps, T0, diameter, options.screen_samples);
    out.candidates.push_back(c);
    starts.push_back(std::move(C0));
  }
  std::vector<size_t> screen(out.candidates.size());
  std::iota(screen.begin(), screen.end(), 0);
  std::stable_sort(screen.begin(), screen.end(), [&](size_t a, size_t b) {
    return out.candidates[a].initial_distortion < out.candidates[b].initial_distortion;
  });
  std::vector<std::vector<int>> refined(out.candidates.size());
  const std::vector<int> subsample = zoomout_subsample(mesh, options.subsample, k_final);
  int refined_count = 0;
  for (size_t i : screen) {
    ZoomOutCandidate& c = out.candidates[i];
    if (c.identity || refined_count >= options.refine) continue;
    report_progress(progress, "zoomout", double(refined_count) / options.refine);
    ++refined_count;
    refined[i] = zoomout_refine(basis, starts[i], {k_final, options.step, false, subsample});
    c.refined = true;
    c.identity = is_identity(refined[i]);
    c.distortion_mean = c.identity ? 0 : mean_distortion(solver, fps, refined[i], diameter);
    logf(options.log, "zoomout: candidate %zu (E = %.5f): mean distortion %.5f -> %.5f of the diameter%s",
         i, c.energy, c.initial_distortion, c.distortion_mean, c.identity ? " (identity)" : "");
  }
  double best = std::numeric_limits<double>::infinity();
  for (const auto& c : out.candidates)
    if (c.refined && !c.identity) best = std::min(best, c.distortion_mean);
  const double accept = std::min(options.accept_cap,
                                 std::max(options.accept_distortion, options.accept_relative * best));
  std::vector<size_t> order(out.candidates.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return out.candidates[a].distortion_mean < out.candidates[b].distortion_mean;
  });
  std::vector<std::vector<int>> maps;
  for (size_t i : order)
    if (out.candidates[i].refined && !out.candidates[i].identity &&
        out.candidates[i].distortion_mean <= accept) {
      out.candidates[i].accepted = true;
      maps.push_back(refined[i]);
    }
  const double t_zoom = seconds_since(t);
  t = Clock::now();
  out.result = measure_symmetries(mesh, maps, options.measure);
  out.result.coarse_candidates = static_cast<int>(scan.masks.size());
  out.result.refined_candidates = refined_count;
  out.result.accept_distortion = accept * out.result.diameter;
  out.result.timings_s["eigenbasis"] = t_eigen;
  out.result.timings_s["signatures"] = t_sign;
  out.result.timings_s["zoomout"] = t_zoom;
  out.result.timings_s["measure"] = seconds_since(t);
  out.result.timings_s["total"] = seconds_since(t_all);
  report_progress(progress, "done", 1);
  return out;
}

EigenOptions spectral_refinement_eigen_options(const TriMesh& mesh, const ZoomOutOptions& options) {
  EigenOptions eo = options.eigen;
  eo.count = std::min(options.k_final, mesh.num_vertices() - 1);
  return eo;
}

int revert_local_departures(const MatrixXfR& sample_maps, const MatrixXfR& start_image_maps,
                            const std::vector<int>& start, std::vector<int>& polished, int neighbors,
                            double tolerance) {
  const Eigen::Index M = sample_maps.rows(), n = sample_maps.cols();
  if (start_image_maps.rows() != M || start_image_maps.cols() != n || M == 0 ||
      static_cast<Eigen::Index>(start.size()) != n || static_cast<Eigen::Index>(polished.size()) != n ||
      neighbors < 1)
    throw InvalidInput("revert_local_departures: " + std::to_string(M) + " by " + std::to_string(n) +
                       " sample maps, " + std::to_string(start_image_maps.rows()) + " by " +
                       std::to_string(start_image_maps.cols()) + " image maps, maps of " +
                       std::to_string(start.size()) + " and " + std::to_string(polished.size()) +
                       " vertices, " + std::to_string(neighbors) + " neighbours");
  for (Eigen::Index v = 0; v < n; ++v)
    if (start[v] < 0 || start[v] >= n || polished[v] < 0 || polished[v] >= n)
      throw InvalidInput("revert_local_departures: image of vertex " + std::to_string(v) + " out of range");
  const int K = static_cast<int>(std::min<Eigen::Index>(neighbors, M));
  int reverted = 0;
#pragma omp parallel reduction(+ : reverted)
  {
    std::vector<std::pair<float, int>> near(M);
#pragma omp for schedule(static)
    for (Eigen::Index v = 0; v < n; ++v) {
      if (polished[v] == start[v]) continue;
      for (Eigen::Index i = 0; i < M; ++i) near[i] = {sample_maps(i, v), static_cast<int>(i)};
      std::partial_sort(near.begin(), near.begin() + K, near.end());
      const auto fit = [&](int w) {
        double e = 0;
        for (int q = 0; q < K; ++q) {
          const double r = double(near[q].first) - double(start_image_maps(near[q].second, w));
          e += r * r;
        }
        return std::sqrt(e / K);
      };
      if (fit(polished[v]) > fit(start[v]) + tolerance) {
        polished[v] = start[v];
        ++reverted;
      }
    }
  }
  return reverted;
}

SymmetryResult refine_symmetries_spectrally(const TriMesh& mesh, const SymmetryResult& detected,
                                            const ZoomOutOptions& options, const ProgressFn& progress) {
  const auto t = Clock::now();
  report_progress(progress, "eigenbasis", 0);
  const LaplaceEigenbasis basis = laplace_eigenbasis(mesh, spectral_refinement_eigen_options(mesh, options));
  SymmetryResult r = refine_symmetries_spectrally(mesh, detected, basis, options, progress);
  const double t_eigen = seconds_since(t);
  r.timings_s["spectral_eigenbasis"] = t_eigen;
  r.timings_s["spectral_refinement"] += t_eigen;
  r.timings_s["total"] += t_eigen;
  return r;
}

SymmetryResult refine_symmetries_spectrally(const TriMesh& mesh, const SymmetryResult& detected,
                                            const LaplaceEigenbasis& basis,
                                            const ZoomOutOptions& options, const ProgressFn& progress) {
  const GeodesicSolver solver(mesh);
  DistanceMapCache cache(solver);
  return refine_symmetries_spectrally(mesh, detected, basis, cache, options, progress);
}

SymmetryResult refine_symmetries_spectrally(const TriMesh& mesh, const SymmetryResult& detected,
                                            const LaplaceEigenbasis& basis, DistanceMapCache& image_cache,
                                            const ZoomOutOptions& options, const ProgressFn& progress) {
  if (&image_cache.solver().mesh() != &mesh)
    throw InvalidInput("refine_symmetries_spectrally: the distance-map cache's solver is on another mesh");
  const auto t_all = Clock::now();
  const int n = mesh.num_vertices();
  const int k_final = std::min(options.k_final, n - 1);
  const int k_init = std::min(options.k_init, k_final);
  if (basis.eigenvectors.rows() != n || basis.eigenvectors.cols() < k_final)
    throw InvalidInput("refine_symmetries_spectrally: the eigenbasis needs " + std::to_string(k_final) +
                       " eigenfunctions on the " + std::to_string(n) + " vertices");
  auto t = Clock::now();
  const GeodesicSolver& solver = image_cache.solver();
  // The detection's samples with their distance maps (sampled again if the result has none):
  // the orientation repair and the measurement share them.
  FarthestPointSamples fps;
  if (detected.sample_maps.rows() == static_cast<Eigen::Index>(detected.samples.size()) &&
      detected.sample_maps.cols() == n) {
    fps.samples = detected.samples;
    fps.D = detected.sample_distances;
    fps.maps = detected.sample_maps;
    fps.covering_radius = detected.covering_radius;
  } else {
    fps = farthest_point_samples(solver, static_cast<int>(detected.samples.size()));
  }
  const std::vector<int> subsample = zoomout_subsample(mesh, options.subsample, k_final);  // once per shape
  // The same reach on a finer mesh: rings grow with sqrt(#V / 5000) (Loop-subdivided victoria1
  // at 20k vertices: d_C 0.0130 with 5 rings, 0.0118 with 10, 0.0119 exhaustive).
  const int local_rings = options.local_search_rings <= 0
                              ? 0
                              : std::max(options.local_search_rings,
                                         static_cast<int>(std::lround(options.local_search_rings *
                                                                      std::sqrt(n / 5000.0))));
  // At least 4: a coarse mesh's true maps still tear a glitch or two.
  const int seam_limit = std::max(4, static_cast<int>(std::lround(options.seam_max_edges * (n / 5000.0))));
  std::vector<std::vector<int>> maps;
  std::vector<double> detected_distortions;  // of maps[k], before the polish
  std::vector<char> second_choice;            // maps[k] came from the retry or the mending
  double t_orientation = 0;
  // image_cache: the sample images' distance maps. The maps polished, repaired and compared
  // here share most of them (the detected map's, before and after it is turned the other way),
  // and the detection's cache holds most of them already.
  // One polish of a dense map T0 (ZoomOut, the departure guard, the orientation repair):
  // returns the map it ends with; `seams` its torn edges.
  const auto polish = [&](size_t k, const std::vector<int>& T0, bool reversing, bool involution, int& seams,
                          std::vector<int>* before_repair = nullptr) {
    const std::vector<int> T =
        zoomout_refine(basis, functional_map(basis, T0, k_init),
                       {k_final, options.step, involution, subsample, &mesh, local_rings,
                        options.local_search_from_k});
    // GMDS minimises exactly this distortion, so the refined map is rarely lower in it; the
    // refined map is kept while it is still the same symmetry (mean d_Π to the original over
    // the samples at most δ) and not the identity: ZoomOut's smoothness brings the map closer
    // to the true correspondence (michael0 d_C 0.0064 -> 0.0032, cat1 0.0134 -> 0.0069, with
    // distortion 0.0019 -> 0.0032 and 0.0058 -> 0.0082).
    std::vector<int> images0;
    for (int x : fps.samples) images0.push_back(T0[x]);
    const MatrixXfR I0 = detail::cached_rows(image_cache, images0);
    const double before = mean_distortion(I0, images0, fps.D, detected.diameter);
    double moved = 0, moved_max = 0;
    bool identity = true;
    for (size_t j = 0; j < fps.samples.size(); ++j) {
      moved += I0(j, T[fps.samples[j]]);
      moved_max = std::max(moved_max, double(I0(j, T[fps.samples[j]])));
      identity = identity && T[fps.samples[j]] == fps.samples[j];
    }
    moved /= std::max<size_t>(1, fps.samples.size());
    const bool keep = !identity && moved <= detected.delta;
    logf(options.log,
         "spectral refinement: symmetry %zu: moved %.4f (delta %.4f), at most %.2f delta, mean distortion before %.5f of the diameter%s",
         k, moved, detected.delta, moved_max / detected.delta, before, keep ? "" : " (kept the original)");
    std::vector<int> final_map = keep ? T : T0;
    if (keep && options.guard_departures) {
      const int reverted = revert_local_departures(fps.maps, I0, T0, final_map, options.guard_neighbors,
                                                   options.guard_tolerance_factor * fps.covering_radius);
      logf(options.log, "spectral refinement: symmetry %zu: %d vertices departed from the detected fit, reverted", k,
           reverted);
    }
    if (before_repair) *before_repair = final_map;
    if (options.repair_orientation) {
      const auto t_repair = Clock::now();
      const OrientationRepairResult rep =
          repair_map_orientation(solver, fps.samples, final_map, reversing, options.orientation_repair, fps.maps,
                                 &image_cache);
      logf(options.log,
           "orientation repair: symmetry %zu: wrongly turned faces %d -> %d, %d regions, %d vertices moved",
           k, rep.wrong_faces_before, rep.wrong_faces_after, rep.regions, rep.repaired_vertices);
      t_orientation += seconds_since(t_repair);
    }
    seams = map_seam_edges(mesh, final_map, options.measure.seam_jump);
    return final_map;
  };
  for (size_t k = 1; k < detected.symmetries.size(); ++k) {
    report_progress(progress, "zoomout", double(k - 1) / detected.symmetries.size());
    const Symmetry& d = detected.symmetries[k];
    int seams = 0;
    bool second_choice_taken = false;
    std::vector<int> unrepaired;
    std::vector<int> final_map = polish(k, d.map, d.orientation_reversing,
                                        options.involutive_reflections && d.kind == "reflection", seams, &unrepaired);
    if (options.drop_seamed_maps && seams > seam_limit && options.retry_turned_the_other_way &&
        options.repair_orientation) {
      // A detected map can turn one way on one part and the other way on the rest (TOSCA
      // david1: limbs swapped as by its reflection, torso and head half-turned, which is more
      // isometric in that pose), and the polish then tears it. Turned the other way first,
      // by the orientation repair, it may polish into a homeomorphism.
      logf(options.log, "spectral refinement: symmetry %zu tears %d edges (limit %d): polished again turned the %s way",
           k, seams, seam_limit, d.orientation_reversing ? "keeping" : "reversing");
      std::vector<int> start = d.map;
      const bool reversing = !d.orientation_reversing;
      const auto t_repair = Clock::now();
      const OrientationRepairResult rep =
          repair_map_orientation(solver, fps.samples, start, reversing, options.orientation_repair, fps.maps,
                                 &image_cache);
      t_orientation += seconds_since(t_repair);
      logf(options.log, "orientation repair: symmetry %zu turned the other way: wrongly turned faces %d -> %d",
           k, rep.wrong_faces_before, rep.wrong_faces_after);
      // Turned too far from the polished map's distortion, the retry would be refused for it
      // (see ZoomOutOptions::retry_start_distortion_factor): not polished.
      double polished_distortion = -1;
      bool polish_turned = rep.repaired_vertices > 0;
      if (polish_turned && std::isfinite(options.retry_start_distortion_factor)) {
        polished_distortion = mean_sample_distortion(image_cache, fps, final_map);
        const double start_distortion = mean_sample_distortion(image_cache, fps, start);
        if (start_distortion > options.retry_start_distortion_factor * polished_distortion) {
          logf(options.log,
               "spectral refinement: symmetry %zu turned the other way: mean distortion %.5f of the diameter "
               "before its polish, over %.2f times the polished map's %.5f: not polished",
               k, start_distortion / fps.D.maxCoeff(), options.retry_start_distortion_factor,
               polished_distortion / fps.D.maxCoeff());
          polish_turned = false;
        }
      }
      if (polish_turned) {
        int retry_seams = 0;
        std::vector<int> retry = polish(k, start, reversing, options.involutive_reflections && reversing, retry_seams);
        // Fewer tears bought with more distortion is a different map, not a mended one
        // (FAUST tr_reg_000: its reflection polished tears 18 edges at 0.0047 of the diameter;
        // turned the keeping way, 4 edges at 0.0116, a leg swap).
        logf(options.log, "spectral refinement: symmetry %zu turned the other way tears %d edges", k, retry_seams);
        bool no_more_distorted = false;
        if (retry_seams < seams) {
          if (polished_distortion < 0) polished_distortion = mean_sample_distortion(image_cache, fps, final_map);
          const double retry_distortion = mean_sample_distortion(image_cache, fps, retry);
          no_more_distorted = retry_distortion <= polished_distortion;
          logf(options.log,
               "spectral refinement: symmetry %zu turned the other way: mean distortion %.5f of the diameter "
               "(%.5f before)%s",
               k, retry_distortion / fps.D.maxCoeff(), polished_distortion / fps.D.maxCoeff(),
               no_more_distorted ? "" : ", refused");
        }
        if (retry_seams < seams && no_more_distorted) {
          final_map.swap(retry);
          seams = retry_seams;
          second_choice_taken = seams <= seam_limit;
        }
      }
    }
    if (options.drop_seamed_maps && seams > seam_limit && options.keep_seamless_detected) {
      const int allowance = static_cast<int>(options.mend_detected_seam_fraction * seam_limit);
      const int detected_seams = map_seam_edges(mesh, d.map, options.measure.seam_jump);
      if (detected_seams <= allowance) {
        // The polish failed where it tears, not the detection: around its tears the polished
        // map (before or after the orientation repair, whichever needs less) takes the detected
        // images back, in the smallest ball that leaves it as whole as the detected map (cat2:
        // 94 vertices within 0.25 R of the tears, d_C 0.0273 detected -> 0.0118).
        std::vector<int> mended = d.map;
        int mended_seams = detected_seams, reverted = n;
        double radius_used = -1;
        for (const std::vector<int>* polished : {&unrepaired, &final_map}) {
          // A version already within the allowance needs no ball at all: the orientation repair
          // can tear what the polish left whole (SHREC'07 octopus 124 at --epsilon-retry-factor
          // 3.5 --accept-relative 1.7: none before it, 43 after; its tears were no sources).
          const int torn_as_is = map_seam_edges(mesh, *polished, options.measure.seam_jump);
          if (torn_as_is <= allowance) {
            mended = *polished;
            mended_seams = torn_as_is;
            reverted = 0;
            radius_used = 0;
            break;
          }
          const Eigen::VectorXd from_tears =
              solver.distances_from(map_seam_vertices(mesh, *polished, options.measure.seam_jump));
          for (const double factor : options.mend_radii) {
            std::vector<int> m = *polished;
            int moved = 0;
            for (int v = 0; v < n; ++v)
              if (from_tears[v] <= factor * fps.covering_radius) {
                m[v] = d.map[v];
                ++moved;
              }
            const int torn = map_seam_edges(mesh, m, options.measure.seam_jump);
            if (torn > allowance) continue;
            if (moved < reverted) {
              mended.swap(m);
              mended_seams = torn;
              reverted = moved;
              radius_used = factor;
            }
            break;
          }
        }
        if (radius_used == 0 && reverted == 0)
          logf(options.log, "spectral refinement: symmetry %zu tears %d edges polished, %s before the orientation repair: kept so",
               k, seams, mended_seams == 0 ? "none" : std::to_string(mended_seams).c_str());
        else if (radius_used >= 0)
          logf(options.log,
               "spectral refinement: symmetry %zu tears %d edges polished, %d detected: mended, %d vertices within %.2f R of the tears take their detected image (%d torn)",
               k, seams, detected_seams, reverted, radius_used, mended_seams);
        else
          logf(options.log, "spectral refinement: symmetry %zu tears %d edges polished, %d detected: kept unpolished", k,
               seams, detected_seams);
        final_map.swap(mended);
        seams = mended_seams;
        second_choice_taken = true;
      }
    }
    if (options.drop_seamed_maps && seams > seam_limit) {
      logf(options.log, "spectral refinement: symmetry %zu tears %d edges (limit %d): no homeomorphism, dropped", k,
           seams, seam_limit);
      continue;
    }
    const int mended = mend_isolated_images(mesh, final_map, options.isolated_image_jump);
    if (mended > 0) logf(options.log, "spectral refinement: symmetry %zu: %d stray images mended", k, mended);
    maps.push_back(std::move(final_map));
    detected_distortions.push_back(d.distortion_mean);
    second_choice.push_back(second_choice_taken);
  }
  report_progress(progress, "zoomout", 1.0);
  const double t_zoomout = seconds_since(t);
  t = Clock::now();
  SymmetryResult r = measure_symmetries(solver, fps, maps, options.measure);
  // A map that keeps a patch of the surface in place is piecewise (SymmetryOptions::max_fixed_patch),
  // however it was detected or polished.
  for (const Symmetry& s : detail::drop_maps_where(
           solver, fps, r, [&](const Symmetry& x) { return x.fixed_patch > options.max_fixed_patch; },
           options.measure))
    logf(options.log, "spectral refinement: a %s keeping %.3f of the area in place dropped (limit %.3f)",
         s.kind.c_str(), s.fixed_patch, options.max_fixed_patch);
  // The distortion a polished map may have: more is no symmetry.
  const auto distortion_limit = [&] {
    double best = std::numeric_limits<double>::infinity();
    for (size_t k = 1; k < r.symmetries.size(); ++k) best = std::min(best, r.symmetries[k].distortion_mean);
    return std::max(options.polish_drop_relative * best, options.polish_drop_floor * detected.accept_distortion);
  };
  // A functional map represents smooth maps: a detected map that is no homeomorphism (a fold,
  // a half-reflection) comes back from ZoomOut far more distorted than the symmetries do
  // (victoria1: 0.052 of the diameter against 0.013 for its reflection), and is dropped.
  if (r.symmetries.size() > 2) {
    const double limit = distortion_limit();
    const double diameter = r.diameter;
    for (const Symmetry& s : detail::drop_maps_above(solver, fps, r, limit, options.measure))
      logf(options.log, "spectral refinement: a map at mean distortion %.5f of the diameter dropped (limit %.5f)",
           s.distortion_mean / diameter, limit / diameter);
  }
  const auto index_of = [&](const std::vector<int>& polished) {
    for (size_t k = 0; k < maps.size(); ++k)
      if (maps[k] == polished) return k;
    return maps.size();  // not reached: measure keeps maps as given
  };
  const auto detected_distortion = [&](const std::vector<int>& polished) {
    const size_t k = index_of(polished);
    return k < maps.size() ? detected_distortions[k] : std::numeric_limits<double>::infinity();
  };
  const auto drop = [&](size_t worst, const char* why) {
    logf(options.log,
         "spectral refinement: the maps form no group; %s (%.5f of the diameter detected, %.5f polished) dropped",
         why, detected_distortion(r.symmetries[worst].map) / detected.diameter,
         r.symmetries[worst].distortion_mean / r.diameter);
    std::vector<std::vector<int>> kept;
    for (size_t k = 1; k < r.symmetries.size(); ++k)
      if (k != worst) kept.push_back(r.symmetries[k].map);
    r = measure_symmetries(solver, fps, kept, options.measure);
  };
  if (options.polish_complete_group && !r.group.closed && r.symmetries.size() > 2) {
    std::vector<std::vector<int>> completed;
    for (size_t k = 1; k < r.symmetries.size(); ++k) completed.push_back(r.symmetries[k].map);
    const size_t kept = completed.size();
    std::vector<std::pair<int, std::vector<int>>> products;  // (torn edges, map)
    const Eigen::MatrixXd normals = area_weighted_vertex_normals(mesh);
    for (size_t a = 1; a < r.symmetries.size(); ++a)
      for (size_t b = 1; b < r.symmetries.size(); ++b) {
        if (r.group.cayley[a][b] >= 0) continue;
        const std::vector<int>& ga = r.symmetries[a].map;
        const std::vector<int>& gb = r.symmetries[b].map;
        std::vector<int> product(n);
        for (int v = 0; v < n; ++v) product[v] = ga[gb[v]];  // g_a ∘ g_b: g_b first
        const int torn = map_seam_edges(mesh, product, options.measure.seam_jump);
        const double in_place = map_fixed_patch_fraction(mesh, fps.maps, product, 0.5 * fps.covering_radius, normals);
        const bool whole = torn <= seam_limit && in_place <= options.max_fixed_patch;
        logf(options.log,
             "spectral refinement: completion: symmetry %zu o %zu is missing; their composition tears %d edges and "
             "keeps %.3f of the area in place%s",
             a, b, torn, in_place, whole ? "" : ", not added");
        if (whole) products.emplace_back(torn, std::move(product));
      }
    // Least torn first: of two compositions that are one element (g_a ∘ g_b and g_b ∘ g_a in
    // an abelian group), measure_symmetries keeps the first.
    std::stable_sort(products.begin(), products.end(),
                     [](const auto& x, const auto& y) { return x.first < y.first; });
    for (auto& p : products) completed.push_back(std::move(p.second));
    if (completed.size() > kept) {
      SymmetryResult c = measure_symmetries(solver, fps, completed, options.measure);
      const double limit = distortion_limit();  // of the maps before the completion
      double worst = 0;
      for (size_t k = 1; k < c.symmetries.size(); ++k) worst = std::max(worst, c.symmetries[k].distortion_mean);
      const bool group = c.group.is_group && c.group.closed && worst <= limit;
      logf(options.log,
           "spectral refinement: completion: %zu compositions tried, the maps now read %s, most distorted %.5f of "
           "the diameter (limit %.5f)%s",
           completed.size() - kept, c.group.name.c_str(), worst / c.diameter, limit / c.diameter,
           group ? ", kept" : ", not kept");
      if (group) r = std::move(c);
    }
  }
  // A map saved by the retry or the mending is a guess: while the maps form no group
  // (incomplete or inconsistent), such maps go first (victoria1: its half-reflection, turned
  // the other way, polishes without a tear but composes with nothing).
  const auto is_group = [&] { return r.group.name != "inconsistent" && r.group.name != "incomplete"; };
  while (options.polish_require_group && !is_group() && r.symmetries.size() > 2) {
    size_t worst = 0;
    for (size_t k = 1; k < r.symmetries.size(); ++k) {
      const size_t m = index_of(r.symmetries[k].map);
      if (m < maps.size() && second_choice[m] &&
          (worst == 0 || detected_distortion(r.symmetries[k].map) > detected_distortion(r.symmetries[worst].map)))
        worst = k;
    }
    if (worst == 0) break;
    drop(worst, "a map saved by the retry or the mending");
  }
  // Symmetries form a group: a closed table that is no group (victoria1: reflection ∘ a
  // half-reflection matched to the reflection) holds a map that is not a symmetry. The one
  // the detection found most distorted goes until the table is a group: the polish can
  // distort a true symmetry more than a half-symmetry (victoria1 at 20k vertices: the
  // reflection 0.0079 before, 0.029 after; the half-reflection 0.0104 before).
  while (options.polish_require_group && r.group.name == "inconsistent" && r.symmetries.size() > 2) {
    size_t worst = 1;
    for (size_t k = 2; k < r.symmetries.size(); ++k)
      if (detected_distortion(r.symmetries[k].map) > detected_distortion(r.symmetries[worst].map)) worst = k;
    drop(worst, "the one detected most distorted");
  }
  // An incomplete set with a map whose powers are not all there (order 0: kind "other" or a
  // turn without its square) holds a map that is no symmetry, unless the detection itself left
  // it so: the most distorted such map, polished, goes while that is the case (SHREC 125 at
  // --gmds-iterations 60: a map of kind "other" at 0.024 of the diameter beside its 0.013
  // reflection).
  const auto undetermined_orders = [](const SymmetryResult& x) {
    int n = 0;
    for (size_t k = 1; k < x.symmetries.size(); ++k) n += x.symmetries[k].order == 0;
    return n;
  };
  while (options.polish_require_group && r.group.name == "incomplete" && r.symmetries.size() > 2 &&
         detected.group.name != "incomplete" && undetermined_orders(r) > 0) {
    size_t worst = 0;
    for (size_t k = 1; k < r.symmetries.size(); ++k)
      if (r.symmetries[k].order == 0 &&
          (worst == 0 || r.symmetries[k].distortion_mean > r.symmetries[worst].distortion_mean))
        worst = k;
    drop(worst, "the most distorted map of undetermined order");
  }
  detail::keep_detection_record(detected, r);
  r.timings_s["spectral_zoomout"] = t_zoomout - t_orientation;
  r.timings_s["spectral_orientation_repair"] = t_orientation;
  r.timings_s["spectral_measure"] = seconds_since(t);
  r.timings_s["spectral_refinement"] = seconds_since(t_all);
  r.timings_s["total"] = detected.timings_s.count("total") ? detected.timings_s.at("total") + seconds_since(t_all)
                                                          : seconds_since(t_all);
  return r;
}

}  // namespace isosym
