// SPDX-License-Identifier: MPL-2.0
// The full-symmetry pipeline (paper Fig. 9): sampling, descriptors, branch and bound, GMDS,
// dense maps, completion by composition, classification.
#include "../detail/stage_log.hpp"
#include "isosym/descriptors.hpp"
#include "isosym/gmds.hpp"
#include "isosym/sampling.hpp"
#include "isosym/symmetry.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <chrono>
#include <functional>
#include <cstdio>
#include <cmath>
#include <numeric>
#include <optional>
#include <string>

namespace isosym {
namespace {

using detail::Clock;
using detail::logf;
using detail::seconds_since;

struct Context {
  const TriMesh& mesh;
  const GeodesicSolver& solver;
  DistanceMapCache& cache;
  const FarthestPointSamples& fps;
  const SymmetryOptions& options;
  double R, diameter, delta;
  Eigen::MatrixXd vertex_normals;
  /// The guide's (source, target) constraints (guide_constraints); their targets' maps cached.
  std::vector<std::array<int, 2>> guide;
};

Eigen::Vector3d face_normal(const TriMesh& mesh, int f) {
  const Eigen::Vector3d a = mesh.V().row(mesh.F()(f, 0)), b = mesh.V().row(mesh.F()(f, 1)),
                        c = mesh.V().row(mesh.F()(f, 2));
  return (b - a).cross(c - a).normalized();
}

}  // namespace

// Interpolated distance maps of the images: row i = d(g(x_i), ·).
MatrixXfR image_maps(DistanceMapCache& cache, const std::vector<SurfacePoint>& images) {
  const int n = cache.solver().mesh().num_vertices();
  cache.prefetch_points(images);
  MatrixXfR I(images.size(), n);
#pragma omp parallel for schedule(static)
  for (int i = 0; i < static_cast<int>(images.size()); ++i) cache.point_map(images[i], I.row(i).data());
  return I;
}

// SPEC §5: g(v) is the vertex whose distances to the images g(x_i) best match v's distances
// to the samples x_i, in least squares over v's K nearest samples (local, so bending far away
// does not bias it). Candidates lie in the annulus around g(x_i0) (i0 = v's nearest sample)
// at radius d(v, x_i0) ± margin (widened while empty), from a bucket index of the image map.
namespace {
// Sample and image maps of one size (M by #V, M > 0), and every listed vertex in [0, #V).
void check_maps_and_vertices(const char* who, const MatrixXfR& sample_maps, const MatrixXfR& image_maps,
                             const std::vector<int>& vertices, const char* what) {
  const Eigen::Index M = sample_maps.rows(), n = sample_maps.cols();
  if (M == 0 || image_maps.rows() != M || image_maps.cols() != n)
    throw InvalidInput(std::string(who) + ": " + std::to_string(M) + " by " + std::to_string(n) + " sample maps, " +
                       std::to_string(image_maps.rows()) + " by " + std::to_string(image_maps.cols()) +
                       " image maps");
  for (int v : vertices)
    if (v < 0 || v >= n) throw InvalidInput(std::string(who) + ": " + what + " " + std::to_string(v) + " out of range");
}
}  // namespace

std::vector<int> dense_map(const MatrixXfR& sample_maps, const MatrixXfR& I, int K, double margin) {
  std::vector<int> all(sample_maps.cols());
  std::iota(all.begin(), all.end(), 0);
  return dense_map_at(sample_maps, I, K, margin, all);
}

std::vector<int> dense_map_at(const MatrixXfR& sample_maps, const MatrixXfR& I, int K, double margin,
                              const std::vector<int>& vertices) {
  const int M = static_cast<int>(sample_maps.rows()), n = static_cast<int>(sample_maps.cols());
  const int count = static_cast<int>(vertices.size());
  if (count > 0) check_maps_and_vertices("dense map", sample_maps, I, vertices, "vertex");
  K = K <= 0 ? M : std::min(K, M);  // K <= 0: all samples
  // Each vertex's nearest sample x_i0: the least (distance, index).
  std::vector<int> nearest(count, 0);
#pragma omp parallel for schedule(static)
  for (int q = 0; q < count; ++q) {
    const int v = vertices[q];
    for (int i = 1; i < M; ++i)
      if (sample_maps(i, v) < sample_maps(nearest[q], v)) nearest[q] = i;
  }
  // The annulus around g(x_i0) is found in a bucket index of d(g(x_i0), ·), buckets one margin
  // wide, built only for the samples some vertex asked for is nearest to (orientation repair
  // asks for small regions, a few samples each, and with no margin needs none).
  const bool bounded = std::isfinite(margin);
  float top = 0;
  if (bounded)
    for (Eigen::Index k = 0; k < I.size(); ++k)
      if (std::isfinite(I.data()[k])) top = std::max(top, I.data()[k]);
  const double width = std::max(margin, top / 4096.0 + 1e-30);
  const int buckets = bounded ? static_cast<int>(top / width) + 2 : 1;
  const auto bucket_of = [&](float d) {
    return d >= 0 && d <= top ? std::min(buckets - 1, static_cast<int>(d / width)) : buckets - 1;
  };
  std::vector<char> searched(M, 0);
  for (int i : nearest) searched[i] = 1;
  std::vector<std::vector<int>> bucket_start(M), bucketed(M);  // per image map: CSR by bucket
  // With no margin every vertex is a candidate, and the search runs outward from d(v, x_i0) in
  // d(g(x_i0), ·): the i0 term alone bounds a candidate's residual from below, so it stops
  // once that bound passes the best residual (orientation repair: ~5000 candidates per vertex).
  std::vector<std::vector<std::pair<float, int>>> by_distance(M);
#pragma omp parallel for schedule(dynamic, 4)
  for (int i = 0; i < M; ++i) {
    if (!searched[i]) continue;
    if (!bounded) {
      by_distance[i].resize(n);
      for (int w = 0; w < n; ++w) by_distance[i][w] = {I(i, w), w};
      std::sort(by_distance[i].begin(), by_distance[i].end());
      continue;
    }
    std::vector<int>& start = bucket_start[i];
    start.assign(buckets + 1, 0);
    for (int w = 0; w < n; ++w) ++start[bucket_of(I(i, w)) + 1];
    for (int b = 0; b < buckets; ++b) start[b + 1] += start[b];
    std::vector<int> fill(start.begin(), start.end() - 1);
    bucketed[i].resize(n);
    for (int w = 0; w < n; ++w) bucketed[i][fill[bucket_of(I(i, w))]++] = w;
  }
  // The image maps by vertex (n by M): a candidate's M distances are contiguous here, strided
  // by n in I.
  std::vector<float> by_vertex(static_cast<size_t>(n) * M);
#pragma omp parallel for schedule(static)
  for (int w = 0; w < n; ++w)
    for (int i = 0; i < M; ++i) by_vertex[static_cast<size_t>(w) * M + i] = I(i, w);
  std::vector<int> map(count, 0);
#pragma omp parallel
  {
    std::vector<float> target(M);
    std::vector<std::pair<float, int>> near(M);
    std::vector<int> fit;  // the K nearest samples, when K < M
#pragma omp for schedule(dynamic, 64)
    for (int q = 0; q < count; ++q) {
      const int v = vertices[q];
      for (int i = 0; i < M; ++i) target[i] = sample_maps(i, v);
      if (K < M) {
        for (int i = 0; i < M; ++i) near[i] = {target[i], i};
        std::nth_element(near.begin(), near.begin() + (K - 1), near.end());
        fit.resize(K);
        for (int k = 0; k < K; ++k) fit[k] = near[k].second;
      }
      const int i0 = nearest[q];
      const float d0 = target[i0];
      // The least (residual, d(g(x_i0), w), w): independent of the order candidates come in.
      double best = std::numeric_limits<double>::infinity();
      std::pair<float, int> holder{0.0f, -1};
      const auto consider = [&](int w) {
        const float* at_w = by_vertex.data() + static_cast<size_t>(w) * M;
        const float* t = target.data();
        double e = 0;
        if (K == M) {
#pragma omp simd reduction(+ : e)
          for (int k = 0; k < M; ++k) {
            const double r = t[k] - at_w[k];
            e += r * r;
          }
        } else {
          for (int k = 0; k < K && e <= best; ++k) {
            const double r = t[fit[k]] - at_w[fit[k]];
            e += r * r;
          }
        }
        const std::pair<float, int> key{at_w[i0], w};
        if (e < best || (e == best && key < holder)) {
          best = e;
          holder = key;
        }
      };
      const bool i0_fitted = K == M || std::find(fit.begin(), fit.end(), i0) != fit.end();
      if (!bounded && std::isfinite(d0) && i0_fitted) {
        // e(w) >= r², r = d0 - d(g(x_i0), w) as consider() computes it (rounding is monotone,
        // and a sum of non-negative terms is no less than any of them).
        const std::vector<std::pair<float, int>>& sorted = by_distance[i0];
        int right = static_cast<int>(std::lower_bound(sorted.begin(), sorted.end(), std::pair<float, int>{d0, -1}) -
                                     sorted.begin());
        int left = right - 1;
        const double kInf = std::numeric_limits<double>::infinity();
        for (;;) {
          const double gap_right = right < n ? double(sorted[right].first - d0) : kInf;
          const double gap_left = left >= 0 ? double(d0 - sorted[left].first) : kInf;
          const bool take_right = gap_right <= gap_left;
          const double gap = take_right ? gap_right : gap_left;
          if (take_right ? right >= n : left < 0) break;
          if (gap * gap > best) break;
          consider(take_right ? sorted[right++].second : sorted[left--].second);
        }
      } else if (!bounded || !std::isfinite(d0)) {
        for (int w = 0; w < n; ++w) consider(w);
      } else {
        for (double widen = 1; holder.second < 0 && widen < 1e3; widen *= 2) {
          const float lo = d0 - float(margin * widen), hi = d0 + float(margin * widen);
          const int b0 = lo <= 0 ? 0 : bucket_of(lo), b1 = bucket_of(hi);
          for (int b = b0; b <= b1; ++b)
            for (int k = bucket_start[i0][b]; k < bucket_start[i0][b + 1]; ++k) {
              const int w = bucketed[i0][k];
              const float d = I(i0, w);
              if (d >= lo && d <= hi) consider(w);
            }
        }
      }
      map[q] = std::max(holder.second, 0);
    }
  }
  return map;
}

namespace {

// Distortion over sample pairs (Eq. 8, and its mean), from the image maps.
void sample_distortion(const TriMesh& mesh, const Eigen::MatrixXd& D, const MatrixXfR& I,
                       const std::vector<SurfacePoint>& images, double& dmax, double& dmean) {
  const int M = static_cast<int>(images.size());
  dmax = 0;
  double sum = 0;
  for (int i = 0; i < M; ++i)
    for (int j = 0; j < M; ++j) {
      if (i == j) continue;
      double d = 0;
      for (int b = 0; b < 3; ++b) d += images[j].bary[b] * I(i, mesh.F()(images[j].face, b));
      const double e = std::abs(d - D(i, j));
      dmax = std::max(dmax, e);
      sum += e;
    }
  dmean = M > 1 ? sum / (double(M) * (M - 1)) : 0;
}

// Orientation: compare the turning sense of each sample's triangle with its two nearest
// samples against that of the images (intrinsic: measured against the surface normal there).
bool reverses_orientation(const Context& c, const std::vector<SurfacePoint>& images) {
  const int M = static_cast<int>(images.size());
  int votes = 0;
  for (int i = 0; i < M; ++i) {
    int j = -1, k = -1;
    for (int s = 0; s < M; ++s) {
      if (s == i) continue;
      if (j < 0 || c.fps.D(i, s) < c.fps.D(i, j)) {
        k = j;
        j = s;
      } else if (k < 0 || c.fps.D(i, s) < c.fps.D(i, k)) {
        k = s;
      }
    }
    if (k < 0) continue;
    const auto& S = c.fps.samples;
    const Eigen::Vector3d xi = c.mesh.V().row(S[i]), xj = c.mesh.V().row(S[j]), xk = c.mesh.V().row(S[k]);
    const double o = c.vertex_normals.row(S[i]).dot((xj - xi).cross(xk - xi));
    const Eigen::Vector3d gi = point_position(c.mesh, images[i]), gj = point_position(c.mesh, images[j]),
                          gk = point_position(c.mesh, images[k]);
    const double og = face_normal(c.mesh, images[i].face).dot((gj - gi).cross(gk - gi));
    if (o * og < 0) ++votes;
    if (o * og > 0) --votes;
  }
  return votes > 0;
}

// kTooDistorted: refined, but above the distortion that could still make it a symmetry or the
// fallback; measured on the samples only.
// kEarlyCopy: a copy found by the probe's early test (SymmetryOptions::probe_early_copies).
enum class Built { kRefined, kTooDistorted, kRejectedByProbe, kDuplicate, kEarlyCopy };

bool measure_refined(Context& c, const std::vector<SurfacePoint>& images, Symmetry& s,
                     double dense_above = std::numeric_limits<double>::infinity());

// From initial sample images (vertices) to a refined, dense, measured symmetry. A short GMDS
// probe comes first: a candidate whose distortion stays above `reject_above` after it, or
// that `is_duplicate` recognises as a map already found, is dropped before the full
// refinement and the dense map are paid for; `s` then holds the probe's images and mean
// distortion. A probed map above `refine_above` is measured as it is, without the remaining
// GMDS steps. A refined map above `dense_above` gets no dense map (nothing would read it).
Built build_symmetry(Context& c, const std::vector<int>& image_vertices, double reject_above,
                     const std::function<bool(const std::vector<SurfacePoint>&)>& is_duplicate,
                     double dense_above, double refine_above, Symmetry& s) {
  std::vector<SurfacePoint> images;
  for (int v : image_vertices) images.push_back(vertex_point(c.mesh, v));
  // Stress weights exp(-(d_ij / σ)²): long-range pairs change most under the non-isometric
  // part of a real deformation, and letting them dominate biases every image (measured on
  // TOSCA: σ = 0.5 diameter lowers d_C by 10-30% against the unweighted stress).
  const Eigen::MatrixXd W = gaussian_stress_weights(c.fps.D, c.options.gmds_weight_sigma * c.diameter);
  if (c.options.refine) {
    GmdsOptions go;
    go.max_iterations = std::min(c.options.gmds_probe_iterations, c.options.gmds_iterations);
    const double early_limit = c.options.probe_early_factor * reject_above;
    double early_distortion = -1;  // set when the probe stopped early
    bool early_copy = false;
    if (c.options.probe_early_iterations > 0 && c.options.probe_early_iterations < go.max_iterations)
      go.keep_going = [&](const std::vector<SurfacePoint>& now, int steps) {
        if (steps != c.options.probe_early_iterations) return true;
        const double d = mean_image_distortion(c.cache, c.fps.D, now);
        if (d <= early_limit) {
          if (!c.options.probe_early_copies || !is_duplicate || !is_duplicate(now)) return true;
          early_copy = true;
        }
        early_distortion = d;
        return false;
      };
    images = refine_gmds(c.cache, c.fps.D, images, W, go).images;
    go.keep_going = nullptr;
    if (early_distortion >= 0) {
      if (early_copy)
        logf(c.options.log, "  probe: mean distortion %.5f of the diameter after %d GMDS steps, a copy: stopped",
             early_distortion / c.diameter, c.options.probe_early_iterations);
      else
        logf(c.options.log,
             "  probe: mean distortion %.5f of the diameter after %d GMDS steps, over %.2f times the limit: stopped",
             early_distortion / c.diameter, c.options.probe_early_iterations, c.options.probe_early_factor);
      s.sample_images = images;
      s.distortion_mean = early_distortion;
      return early_copy ? Built::kEarlyCopy : Built::kRejectedByProbe;
    }
    const double probe_distortion = mean_image_distortion(c.cache, c.fps.D, images);
    logf(c.options.log, "  probe: mean distortion %.5f of the diameter after %d GMDS steps", probe_distortion / c.diameter,
         go.max_iterations);
    if (probe_distortion > reject_above || (is_duplicate && is_duplicate(images))) {
      s.sample_images = images;
      s.distortion_mean = probe_distortion;
      return probe_distortion > reject_above ? Built::kRejectedByProbe : Built::kDuplicate;
    }
    go.max_iterations = c.options.gmds_iterations - go.max_iterations;
    if (probe_distortion > refine_above) {
      logf(c.options.log, "  probe: above the refinement's limit (%.5f of the diameter): measured as it is",
           refine_above / c.diameter);
      go.max_iterations = 0;
    }
    if (go.max_iterations > 0) images = refine_gmds(c.cache, c.fps.D, images, W, go).images;
  }
  return measure_refined(c, images, s, dense_above) ? Built::kRefined : Built::kTooDistorted;
}

// The image extend_to_all_samples first gives sample j, from the anchors alone: the sample
// whose distances to the anchors' images best match j's to the anchors (max form). Cheap
// beside a full extension, it lets a guided search drop coarse maps far from the guide before
// the local-minimum filter without extending them all (michael0 with five pairs: 489 of 1744
// kept; extending every one first cost 0.25 s of its 2 s).
int anchor_placed_image(const CoarseMap& m, const Eigen::MatrixXd& D, int anchors, int j) {
  const int A = std::min(anchors, static_cast<int>(D.rows()));
  if (j < A) return m.images[j];
  int image = 0;
  double best = std::numeric_limits<double>::infinity();
  for (int s = 0; s < D.rows(); ++s) {
    double e = 0;
    for (int a = 0; a < A && e < best; ++a) e = std::max(e, std::abs(D(j, a) - D(s, m.images[a])));
    if (e < best) {
      best = e;
      image = s;
    }
  }
  return image;
}

// The guide's errors under s.map (Symmetry::guide_error_max, _mean); returns the constraint of
// the largest.
size_t measure_guide(Context& c, Symmetry& s) {
  size_t worst = 0;
  if (c.guide.empty()) return worst;
  s.guide_error_max = s.guide_error_mean = 0;
  for (size_t k = 0; k < c.guide.size(); ++k) {
    const double e = c.cache.map(c.guide[k][1])[s.map[c.guide[k][0]]];
    if (e > s.guide_error_max) {
      s.guide_error_max = e;
      worst = k;
    }
    s.guide_error_mean += e / c.guide.size();
  }
  return worst;
}

// Distortion of refined sample images, then (unless the mean distortion is above dense_above:
// false) the dense map, asymmetry, orientation and tears.
bool measure_refined(Context& c, const std::vector<SurfacePoint>& images, Symmetry& s, double dense_above) {
  const MatrixXfR I = image_maps(c.cache, images);
  s.sample_images = images;
  sample_distortion(c.mesh, c.fps.D, I, images, s.distortion_max, s.distortion_mean);
  if (s.distortion_mean > dense_above) return false;
  const int K = c.options.dense_neighbors > 0 ? c.options.dense_neighbors : static_cast<int>(images.size());
  s.map = dense_map(c.fps.maps, I, K, 0.5 * c.R);
  mend_isolated_images(c.mesh, s.map, c.options.isolated_image_jump);
  s.local_asymmetry = local_asymmetry(c.fps.maps, I, s.map, &s.global_asymmetry);
  s.orientation_reversing = reverses_orientation(c, images);
  s.seam_edges = map_seam_edges(c.mesh, s.map);
  s.fixed_patch = map_fixed_patch_fraction(c.mesh, c.fps.maps, s.map, 0.5 * c.R, c.vertex_normals);
  measure_guide(c, s);
  return true;
}

// d_Π between a map given by sample images (vertices) and a symmetry (Sec. 3), in its mean
// form over samples (the max form is dominated by a few noisy samples).
double pi_distance(Context& c, const std::vector<int>& sample_image_vertices, const Symmetry& g) {
  double sum = 0;
  for (size_t i = 0; i < sample_image_vertices.size(); ++i)
    sum += c.cache.to_vertex(g.sample_images[i], sample_image_vertices[i]);
  return sum / sample_image_vertices.size();
}

std::vector<int> compose_on_samples(const Context& c, const Symmetry& a, const Symmetry& b) {
  // (a ∘ b)(x_i) = a(b(x_i)), through the dense maps.
  std::vector<int> out;
  for (int x : c.fps.samples) out.push_back(a.map[b.map[x]]);
  return out;
}

int nearest_symmetry(Context& c, const std::vector<int>& imgs, const std::vector<Symmetry>& syms,
                     double& best) {
  best = std::numeric_limits<double>::infinity();
  int k = -1;
  for (size_t s = 0; s < syms.size(); ++s) {
    const double d = pi_distance(c, imgs, syms[s]);
    if (d < best) {
      best = d;
      k = static_cast<int>(s);
    }
  }
  return k;
}

}  // namespace

namespace {

// What the search at any ε shares: the geodesic solver, the samples, their descriptors and the
// vertex distance maps computed so far (a retry at a wider ε reuses them all).
struct PreparedShape {
  explicit PreparedShape(DistanceMapCache& c) : solver(c.solver()), cache(c) {}
  const GeodesicSolver& solver;
  DistanceMapCache& cache;
  FarthestPointSamples fps;
  Eigen::MatrixXd E;  // histogram distances between the samples
  double diameter = 0;
  double t_sampling = 0, t_descriptors = 0;
};

void prepare_shape(const TriMesh& mesh, const SymmetryOptions& options, const ProgressFn& progress,
                   PreparedShape& p);

SymmetryResult detect_at_one_epsilon(const TriMesh& mesh, PreparedShape& prepared, const SymmetryOptions& options,
                                     const ProgressFn& progress);

}  // namespace

namespace {
void check_detectable(const TriMesh& mesh, const SymmetryOptions& options) {
  if (mesh.num_components() != 1)
    throw InvalidInput("detect: the mesh has " + std::to_string(mesh.num_components()) +
                       " components; geodesics need one (use the largest component)");
  check_symmetry_guide(options.guide, mesh.num_vertices());
}
}  // namespace

SymmetryResult detect_symmetries(const TriMesh& mesh, const SymmetryOptions& options,
                                 const ProgressFn& progress) {
  check_detectable(mesh, options);  // before the solver is built
  const GeodesicSolver solver(mesh);
  DistanceMapCache cache(solver);
  return detect_symmetries(mesh, cache, options, progress);
}

SymmetryResult detect_symmetries(const TriMesh& mesh, DistanceMapCache& cache, const SymmetryOptions& options,
                                 const ProgressFn& progress) {
  check_detectable(mesh, options);
  if (&cache.solver().mesh() != &mesh)
    throw InvalidInput("detect: the distance-map cache's solver is on another mesh");
  const auto t_all = Clock::now();
  PreparedShape prepared(cache);
  prepare_shape(mesh, options, progress, prepared);
  SymmetryResult result = detect_at_one_epsilon(mesh, prepared, options, progress);
  result.timings_s["sampling"] = prepared.t_sampling;
  result.timings_s["descriptors"] = prepared.t_descriptors;
  result.timings_s["total"] = seconds_since(t_all);
  const bool epsilon_from_factor = options.epsilon < 0 && options.epsilon_relative < 0;
  if (result.symmetries.size() > 1 || !epsilon_from_factor || options.max_symmetries < 2 ||
      !(options.epsilon_retry_factor > options.epsilon_factor))
    return result;
  logf(options.log, "nothing but the identity at epsilon %.2f R: searched again at %.2f R", options.epsilon_factor,
       options.epsilon_retry_factor);
  SymmetryOptions wider = options;
  wider.epsilon_factor = options.epsilon_retry_factor;
  wider.accept_relative = std::max(options.accept_relative, options.retry_accept_relative);
  wider.accept_fallback_cap = 0;  // no map above the cap on top of the wider ε

  SymmetryResult second = detect_at_one_epsilon(mesh, prepared, wider, progress);
  second.timings_s["sampling"] = prepared.t_sampling;
  second.timings_s["descriptors"] = prepared.t_descriptors;
  const double first_total = result.timings_s["total"];
  if (second.symmetries.size() == 1) {
    result.timings_s["epsilon_retry"] = second.timings_s["total"];
    result.timings_s["total"] = first_total + second.timings_s["total"];
    return result;
  }
  second.timings_s["epsilon_retry"] = second.timings_s["total"];
  second.timings_s["total"] += first_total;
  return second;
}

namespace {

void prepare_shape(const TriMesh& mesh, const SymmetryOptions& options, const ProgressFn& progress,
                   PreparedShape& p) {
  auto t = Clock::now();
  const int M = std::min(options.samples, mesh.num_vertices());
  report_progress(progress, "sampling", 0);
  p.fps = farthest_point_samples(p.solver, M, {}, progress);
  p.diameter = std::max(p.fps.D.maxCoeff(), double(p.fps.maps.maxCoeff()));
  for (int i = 0; i < M; ++i) p.cache.insert(p.fps.samples[i], p.fps.maps.row(i).data());
  p.t_sampling = seconds_since(t);

  t = Clock::now();
  HistogramOptions ho;
  ho.bins = options.histogram_bins;
  const Eigen::MatrixXd H = distance_histograms(p.fps.maps, mesh.vertex_areas(), p.diameter, ho);
  p.E = histogram_distances(H);
  p.t_descriptors = seconds_since(t);
}

SymmetryResult detect_at_one_epsilon(const TriMesh& mesh, PreparedShape& prepared, const SymmetryOptions& options,
                                     const ProgressFn& progress) {
  SymmetryResult result;
  const auto t_all = Clock::now();
  const GeodesicSolver& solver = prepared.solver;
  DistanceMapCache& cache = prepared.cache;
  const FarthestPointSamples& fps = prepared.fps;
  const Eigen::MatrixXd& E = prepared.E;
  result.samples = fps.samples;
  result.sample_distances = fps.D;
  result.sample_maps = fps.maps;
  result.covering_radius = fps.covering_radius;
  result.diameter = prepared.diameter;
  auto t = Clock::now();

  const double R = fps.covering_radius;
  result.epsilon = options.epsilon >= 0            ? options.epsilon
                   : options.epsilon_relative >= 0 ? options.epsilon_relative * result.diameter
                                                   : options.epsilon_factor * R;
  result.delta = options.delta_factor * R;
  Context c{mesh, solver, cache, fps, options, R, result.diameter, result.delta,
            area_weighted_vertex_normals(mesh), guide_constraints(options.guide)};
  const bool guided = !c.guide.empty();
  const double guide_tolerance = options.guide.tolerance * result.diameter;
  // Each constraint's source stands in a coarse map for its nearest sample.
  std::vector<int> guide_source_sample;
  {
    std::vector<int> targets;
    for (const auto& [a, b] : c.guide) {
      Eigen::Index nearest = 0;
      fps.maps.col(a).minCoeff(&nearest);
      guide_source_sample.push_back(static_cast<int>(nearest));
      targets.push_back(b);
    }
    cache.prefetch(targets);
  }
  // Guided, an anchor's candidate images are first those consistent with the guide: s is a
  // candidate image of sample i when |d(i, a) - d(s, b)| <= ε for every constraint (a, b) (an
  // isometry keeps the distances to the landmarks), by descriptor among them. The descriptors
  // alone may not rank the guided map's images among the k candidates (SHREC'07 octopus 128
  // guided by three leg pairs of its reflection s6: no coarse map respected them, three do).
  const auto guided_descriptor_distances = [&] {
    Eigen::MatrixXd guided_E = E;
    const int M = static_cast<int>(fps.samples.size());
    const double after_all = 1 + E.maxCoeff();
    for (int i = 0; i < M; ++i)
      for (int j = 0; j < M; ++j) {
        double worst = 0;
        for (size_t k = 0; k < c.guide.size() && worst <= result.epsilon; ++k)
          worst = std::max(worst, std::abs(double(fps.maps(i, c.guide[k][0])) - fps.maps(j, c.guide[k][1])));
        if (worst > result.epsilon) guided_E(i, j) += after_all;  // after every consistent image
      }
    return guided_E;
  };
  // A coarse map respects the guide to within its tolerance plus 2 R: R from the source to its
  // sample (moved as far by an isometry), R from the image to the sample it snaps to.
  const auto coarse_respects_guide = [&](const CoarseMap& m, bool extended) {
    for (size_t k = 0; k < c.guide.size(); ++k) {
      const int j = guide_source_sample[k];
      const int image = extended ? m.images[j] : anchor_placed_image(m, fps.D, options.anchors, j);
      if (fps.maps(image, c.guide[k][1]) > guide_tolerance + 2 * R) return false;
    }
    return true;
  };

  t = Clock::now();
  report_progress(progress, "branch and bound", 0);
  BranchAndBoundOptions bo;
  bo.anchors = options.anchors;
  bo.candidates = options.candidates;
  bo.epsilon = result.epsilon;
  std::vector<CoarseMap> coarse = branch_and_bound(fps.D, guided ? guided_descriptor_distances() : E, bo);
  result.coarse_candidates = static_cast<int>(coarse.size());
  logf(options.log, "branch and bound: %zu anchor maps (epsilon %.4f = %.2f R)", coarse.size(), result.epsilon,
       result.epsilon / R);
  // Guided, the maps are checked first (with the images the anchors give): the local-minimum
  // filter would otherwise keep a less distorted neighbour of the guided map that misses the
  // guide. Extended, they are checked again.
  const size_t all_coarse = coarse.size();
  if (guided) std::erase_if(coarse, [&](const CoarseMap& m) { return !coarse_respects_guide(m, false); });
  const size_t placed = coarse.size();
  coarse = local_minima(std::move(coarse), fps.D, 2 * R);
  // Each extension is O(M³) and independent of the others (a disc-like face crop: ~1000 maps).
  std::vector<CoarseMap> extended(coarse.size());
#pragma omp parallel for schedule(dynamic, 4)
  for (int m = 0; m < static_cast<int>(coarse.size()); ++m)
    extended[m] = extend_to_all_samples(coarse[m], fps.D, bo.anchors);
  logf(options.log, "local minima: %zu", extended.size());
  if (guided) {
    const size_t minima = extended.size();
    std::erase_if(extended, [&](const CoarseMap& m) { return !coarse_respects_guide(m, true); });
    logf(options.log,
         "guide: %zu of %zu coarse maps place every guide point within %.4f of the diameter of its partner from the "
         "anchors, %zu of their %zu local minima once extended",
         placed, all_coarse, (guide_tolerance + 2 * R) / result.diameter, extended.size(), minima);
  }
  // Best first by mean distortion over all sample pairs beyond the snapping tolerance (a
  // steadier ranking than the max; see SymmetryOptions::rank_tolerance_factor).
  {
    std::vector<std::pair<double, size_t>> key(extended.size());
#pragma omp parallel for schedule(static)
    for (int m = 0; m < static_cast<int>(extended.size()); ++m)
      key[m] = {mean_excess_distortion(extended[m], fps.D, options.rank_tolerance_factor * R), size_t(m)};
    std::stable_sort(key.begin(), key.end(), [&](const auto& a, const auto& b) {
      return a.first != b.first ? a.first < b.first
                                : extended[a.second].mean_distortion < extended[b.second].mean_distortion;
    });
    std::vector<CoarseMap> ranked;
    for (const auto& k : key) ranked.push_back(std::move(extended[k.second]));
    extended = std::move(ranked);
  }
  result.timings_s["branch_and_bound"] = seconds_since(t);

  // Identity first (π_1, Sec. 6.1), then the refined coarse maps that are new.
  t = Clock::now();
  int refined_count = 0;
  std::vector<Symmetry>& syms = result.symmetries;
  {
    // The identity is known exactly: no refinement, no search.
    Symmetry id;
    for (int v : fps.samples) id.sample_images.push_back(vertex_point(mesh, v));
    id.map.resize(mesh.num_vertices());
    std::iota(id.map.begin(), id.map.end(), 0);
    id.local_asymmetry = Eigen::VectorXd::Zero(mesh.num_vertices());
    measure_guide(c, id);
    syms.push_back(std::move(id));
  }
  // A candidate (sample images as vertices) is refined unless it lies within δ of a map
  // already kept, or is a near-copy (0.25 δ) of one refined or rejected (only near-copies: a
  // true symmetry can lie within δ of a rejected half-symmetry, which agrees with it on half
  // the shape). A short probe drops hopeless candidates and copies before full refinement.
  const double cap = options.accept_cap * result.diameter;
  std::vector<Symmetry> pool, rejected;
  // The least distorted map refined above the cap but within accept_fallback_cap. Its
  // candidates (refined while nothing is under the cap) wait, measured on the samples only,
  // until the search ends with nothing under the cap: then each gets its dense map and the one
  // tearing fewest edges is taken. Usually a map under the cap turns up and none is needed
  // (david1: 8 candidates above the cap before its reflection, 0.17 s of dense maps).
  const double fallback_cap = options.accept_fallback_cap * result.diameter;
  std::optional<Symmetry> fallback;
  std::vector<std::pair<int, Symmetry>> fallback_candidates;  // (candidate number, samples measured)
  const auto near_any = [&](const std::vector<int>& imgs, const std::vector<Symmetry>& set,
                            double radius) {
    double dist;
    if (set.empty()) return false;
    nearest_symmetry(c, imgs, set, dist);
    return dist <= radius;
  };
  const auto vertices_of = [&](const std::vector<SurfacePoint>& points) {
    std::vector<int> v;
    for (const auto& p : points) v.push_back(nearest_corner(mesh, p));
    return v;
  };
  // Coarse maps of one symmetry are often more than δ apart (michael0: 13 coarse maps of the
  // reflection), but after the probe they lie within 0.2-0.3 δ of each other, while distinct
  // symmetries are more than δ apart: a probed map within δ/2 of a refined one is a copy, and
  // its full refinement is skipped (michael0: 12 of 13, the refinement 2.0 s -> 1.0 s).
  // Maps refined to above the cap: their copies converge to them (TOSCA david1: 12 of its 17
  // candidates are copies of 5 such maps, 0.12-0.24 δ away after the probe), but up to 0.0002
  // of the diameter apart, which can cross a cap: not near one.
  std::vector<size_t> above_cap;  // their places in `rejected`
  bool fallback_open = false;  // for the candidate being refined
  const double copy_margin = options.above_cap_copy_margin * result.diameter;
  const auto copies_skipped = [&](const Symmetry& s) {
    return s.distortion_mean > cap + copy_margin &&
           !(fallback_open && std::abs(s.distortion_mean - fallback_cap) <= copy_margin);
  };
  const auto is_duplicate = [&](const std::vector<SurfacePoint>& probe) {
    const std::vector<int> v = vertices_of(probe);
    double d_kept = std::numeric_limits<double>::infinity(), d_pool = d_kept, d_above = d_kept;
    nearest_symmetry(c, v, syms, d_kept);
    if (!pool.empty()) nearest_symmetry(c, v, pool, d_pool);
    if (options.above_cap_copy_radius > 0)
      for (const size_t k : above_cap)
        if (copies_skipped(rejected[k])) d_above = std::min(d_above, pi_distance(c, v, rejected[k]));
    logf(options.log, "  probe: d_Pi to kept %.3f R, to refined %.3f R, to refined above the cap %.3f delta",
         d_kept / R, d_pool / R, d_above / result.delta);
    return d_kept <= result.delta || d_pool <= 0.5 * result.delta ||
           d_above <= options.above_cap_copy_radius * result.delta;
  };
  // Whether the images lie within `radius` of g's at at least `agreement` of the samples.
  const auto agrees_with = [&](const std::vector<int>& imgs, const Symmetry& g, double agreement, double radius) {
    if (agreement <= 0) return false;
    const size_t needed = static_cast<size_t>(std::ceil(agreement * imgs.size()));
    size_t agree = 0;
    for (size_t i = 0; i < imgs.size() && agree + (imgs.size() - i) >= needed; ++i)
      agree += c.cache.to_vertex(g.sample_images[i], imgs[i]) <= radius;
    return agree >= needed;
  };
  // ... within R of some map's in `set` at copy_agreement of the samples.
  const auto copies_any = [&](const std::vector<int>& imgs, const std::vector<Symmetry>& set) {
    return std::any_of(set.begin(), set.end(),
                       [&](const Symmetry& g) { return agrees_with(imgs, g, options.copy_agreement, R); });
  };
  // `searching`: the search, where a fallback may be taken, not the completion.
  const auto refine_candidate = [&](const std::vector<int>& imgs, Symmetry& s, bool searching) {
    if (near_any(imgs, syms, result.delta) || near_any(imgs, pool, 0.25 * result.delta) ||
        near_any(imgs, rejected, 0.25 * result.delta) || copies_any(imgs, syms) || copies_any(imgs, pool))
      return false;
    ++refined_count;
    // A copy the probe would find (michael0: 12 of its 13 candidates), refused unprobed; it
    // counts as refused all the same, so the search ends about where it did.
    const double near_radius = options.near_copy_radius_factor * R;
    const auto near = [&](const Symmetry& g) { return agrees_with(imgs, g, options.near_copy_agreement, near_radius); };
    const bool near_copy = std::any_of(pool.begin(), pool.end(), near) || std::any_of(syms.begin() + 1, syms.end(), near);
    if (near_copy) {
      logf(options.log, "candidate %d: a copy (within %.1f R of a map found at %.2f of the samples), not probed",
           refined_count, options.near_copy_radius_factor, options.near_copy_agreement);
      return false;
    }
    // Above the cap a map is rejected, and gets no dense map (david0: 12 of its 18 candidates)
    // unless it is wanted later as the fallback.
    fallback_open = searching && pool.empty() && fallback_cap > cap;
    // A copy of a map refined above the cap, one whose probed copies would be skipped, is
    // refused unprobed too (TOSCA david1: 6 of its 7 such copies; cat2 4 of 4).
    const bool above_cap_copy = options.above_cap_copy_radius > 0 &&
                                std::any_of(above_cap.begin(), above_cap.end(), [&](size_t k) {
      return copies_skipped(rejected[k]) &&
             agrees_with(imgs, rejected[k], options.above_cap_near_copy_agreement, near_radius);
    });
    if (above_cap_copy) {
      logf(options.log, "candidate %d: a copy (within %.1f R of a map refined above the cap at %.2f of the samples), "
           "not probed", refined_count, options.near_copy_radius_factor, options.above_cap_near_copy_agreement);
      return false;
    }
    const double refine_above = fallback_open || options.probe_refine_factor <= 0
                                    ? std::numeric_limits<double>::infinity()
                                    : options.probe_refine_factor * cap;
    const Built built = build_symmetry(c, imgs, options.probe_factor * cap, is_duplicate, cap, refine_above, s);
    const bool probe_ok = built == Built::kRefined;
    const std::vector<int> refined = vertices_of(s.sample_images);
    const bool far_from_found = !near_any(refined, syms, result.delta) && !near_any(refined, pool, 0.25 * result.delta);
    const bool fallback_candidate =
        built == Built::kTooDistorted && fallback_open && s.distortion_mean <= fallback_cap && far_from_found;
    char measured[96] = "";
    if (probe_ok)
      std::snprintf(measured, sizeof measured, ", %d torn edges, %.3f of the area kept in place", s.seam_edges,
                    s.fixed_patch);
    if (built == Built::kTooDistorted)
      std::snprintf(measured, sizeof measured, ", above the cap (%s)",
                    fallback_candidate ? "a fallback candidate, dense map deferred" : "no dense map");
    logf(options.log, "candidate %d: %s, mean distortion %.5f of the diameter%s", refined_count,
         probe_ok || built == Built::kTooDistorted                  ? "refined"
         : built == Built::kDuplicate || built == Built::kEarlyCopy ? "a copy after the probe"
                                                                    : "rejected by the probe",
         s.distortion_mean / result.diameter, measured);
    // A map that keeps a patch of the surface in place is piecewise, no isometry (SHREC'07
    // human 9: its legs swapped, the rest kept, 0.011 of the diameter, under the cap).
    const bool piecewise = probe_ok && s.fixed_patch > options.max_fixed_patch;
    if (piecewise) logf(options.log, "  keeps %.3f of the area in place: a piecewise map, rejected", s.fixed_patch);
    const bool misses_guide = probe_ok && guided && s.guide_error_max > guide_tolerance;
    if (misses_guide) {
      const size_t worst = measure_guide(c, s);
      logf(options.log, "  misses the guide (vertex %d lands %.4f of the diameter from %d), rejected",
           c.guide[worst][0], s.guide_error_max / result.diameter, c.guide[worst][1]);
    }
    const bool unfit = piecewise || misses_guide;  // not kept, whatever its distortion
    if (fallback_candidate) fallback_candidates.emplace_back(refined_count, s);
    if (!probe_ok || unfit || s.distortion_mean > cap || !far_from_found) {
      if (built == Built::kTooDistorted) above_cap.push_back(rejected.size());
      // An early copy's images are two steps from its coarse map, short of the map it copies,
      // and coarse maps near them are left to the copy tests (kept as rejected, they were
      // refused unnumbered while the next ones were probed: TOSCA dog0 13 -> 24 candidates).
      if (built != Built::kEarlyCopy) rejected.push_back(std::move(s));
      return false;
    }
    return true;
  };
  const auto room = [&] {
    return syms.size() < size_t(options.max_symmetries) && refined_count < options.max_refined;
  };
  int rejections_in_a_row = 0;
  for (size_t m = 0; m < extended.size() && room() && rejections_in_a_row < options.max_rejections;
       ++m) {
    report_progress(progress, "refinement", double(m) / extended.size());
    std::vector<int> imgs;
    for (int s : extended[m].images) imgs.push_back(fps.samples[s]);
    const int before = refined_count;
    Symmetry s;
    if (refine_candidate(imgs, s, true)) {
      pool.push_back(std::move(s));
      rejections_in_a_row = 0;
    } else if (refined_count > before) {
      ++rejections_in_a_row;
    }
  }
  // Acceptance is relative to the best map found (poses differ in how far from isometric their
  // symmetry is), floored at accept_distortion and capped at accept_cap.
  double best = std::numeric_limits<double>::infinity();
  for (const auto& s : pool) best = std::min(best, s.distortion_mean);
  double accept = std::min(
      cap, std::max(options.accept_distortion * result.diameter, options.accept_relative * best));
  result.accept_distortion = accept;
  std::stable_sort(pool.begin(), pool.end(), [](const Symmetry& x, const Symmetry& y) {
    return x.distortion_mean < y.distortion_mean;
  });
  const size_t refined_total = pool.size();
  for (auto& s : pool) {
    std::vector<int> refined;
    for (const auto& p : s.sample_images) refined.push_back(nearest_corner(mesh, p));
    if (syms.size() < size_t(options.max_symmetries) && s.distortion_mean <= accept &&
        !near_any(refined, syms, result.delta))
      syms.push_back(std::move(s));
    else
      rejected.push_back(std::move(s));
  }
  pool.clear();
  logf(options.log, "accepted %zu of %zu refined (threshold %.5f of the diameter); %zu vertex distance maps cached",
       syms.size() - 1, refined_total, accept / result.diameter, cache.size());
  // Nothing passed: poses far from isometric have their reflection above the cap.
  if (syms.size() == 1 && options.max_symmetries > 1) {
    for (auto& [number, s] : fallback_candidates) {
      measure_refined(c, s.sample_images, s, std::numeric_limits<double>::infinity());
      logf(options.log, "fallback candidate %d: mean distortion %.5f of the diameter, %d torn edges, %.3f of the area "
           "kept in place", number, s.distortion_mean / result.diameter, s.seam_edges, s.fixed_patch);
      if (s.fixed_patch > options.max_fixed_patch) {
        logf(options.log, "  keeps %.3f of the area in place: a piecewise map, no fallback", s.fixed_patch);
        continue;
      }
      if (guided && s.guide_error_max > guide_tolerance) {
        logf(options.log, "  misses the guide by %.4f of the diameter, no fallback", s.guide_error_max / result.diameter);
        continue;
      }
      // A map that tears the surface (a part folded onto itself) is the worse fallback whatever
      // its distortion: cat2's front legs mapped each onto itself score 0.0123 with 6 torn
      // edges, its reflection 0.0142 with none.
      if (!fallback || s.seam_edges < fallback->seam_edges ||
          (s.seam_edges == fallback->seam_edges && s.distortion_mean < fallback->distortion_mean))
        fallback = std::move(s);
    }
  }
  const bool use_fallback = syms.size() == 1 && fallback && options.max_symmetries > 1;
  const double cap_accept = accept;
  if (use_fallback) {
    logf(options.log,
         "nothing under the cap: the map tearing fewest edges, then least distorted (%.5f of the diameter, %d torn "
         "edges), accepted alone",
         fallback->distortion_mean / result.diameter, fallback->seam_edges);
    // Its compositions (completion) get the tolerance it would have set as the best map.
    accept = std::min(fallback_cap, options.accept_relative * fallback->distortion_mean);
    result.accept_distortion = accept;
    syms.push_back(std::move(*fallback));
  }
  result.refined_candidates = refined_count;
  result.timings_s["refinement"] = seconds_since(t);

  // Completion by composition (Sec. 6.5): compositions of known maps that are new are refined
  // and kept when their distortion is acceptable, until nothing new appears.
  t = Clock::now();
  if (options.complete) {
    bool added = true;
    const int search_refined = refined_count;
    const auto completion_room = [&] {
      return syms.size() < size_t(options.max_symmetries) &&
             refined_count - search_refined < options.max_completion_refined;
    };
    for (int round = 0; added && round < 8; ++round) {
      added = false;
      const size_t N = syms.size();
      for (size_t a = 1; a < N && completion_room(); ++a)
        for (size_t b = 1; b < N && completion_room(); ++b) {
          report_progress(progress, "completion", double(a * N + b) / double(N * N));
          Symmetry s;
          if (refine_candidate(compose_on_samples(c, syms[a], syms[b]), s, false) &&
              s.distortion_mean <= accept) {
            syms.push_back(std::move(s));
            added = true;
          }
        }
    }
  }
  result.refined_candidates = refined_count;
  result.timings_s["completion"] = seconds_since(t);

  // The kept maps only: GMDS goes on, over-relaxed, until the stress settles (a near-continuous
  // symmetry converges slowly: cone3's turns on its 6k copy are at 0.005 of the diameter after
  // the search's 30 steps, 0.0002 settled).
  t = Clock::now();
  const bool settle = options.refine && options.gmds_settle_iterations > 0;
  const Eigen::MatrixXd W =
      settle ? gaussian_stress_weights(fps.D, options.gmds_weight_sigma * result.diameter) : Eigen::MatrixXd();
  const auto settle_map = [&](size_t k, Symmetry& s) {
    GmdsOptions go;
    go.max_iterations = options.gmds_settle_iterations;
    go.tolerance = options.gmds_settle_tolerance;
    go.max_step_scale = options.gmds_settle_step_scale;
    const GmdsResult settled = refine_gmds(cache, fps.D, s.sample_images, W, go);
    if (settled.iterations == 0) return;
    const double before = s.distortion_mean;
    measure_refined(c, settled.images, s);
    logf(options.log, "settled symmetry %zu: %d more GMDS steps, mean distortion %.5f -> %.5f of the diameter", k,
         settled.iterations, before / result.diameter, s.distortion_mean / result.diameter);
  };
  if (settle)
    for (size_t k = 1; k < syms.size(); ++k) settle_map(k, syms[k]);
  result.timings_s["settling"] = seconds_since(t);
  t = Clock::now();
  // A kept map left in a local minimum (by the search, then the settling) is re-seeded from
  // its factors: in a group, g = a ∘ b for well-refined a and b gives g's sample images to
  // within their error.
  if (options.complete && options.reseed_factor > 0 && syms.size() > 3) {
    std::vector<double> d;
    for (size_t k = 1; k < syms.size(); ++k) d.push_back(syms[k].distortion_mean);
    std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
    const double median = d[d.size() / 2];
    const size_t N = syms.size();
    for (size_t k = 1; k < N; ++k) {
      if (!(syms[k].distortion_mean > options.reseed_factor * median)) continue;
      for (size_t a = 1, done = 0; a < N && !done; ++a)
        for (size_t b = 1; b < N && !done; ++b) {
          if (a == k || b == k || syms[a].distortion_mean > median || syms[b].distortion_mean > median) continue;
          const std::vector<int> imgs = compose_on_samples(c, syms[a], syms[b]);
          double dist;
          if (nearest_symmetry(c, imgs, syms, dist) != static_cast<int>(k) || dist > result.delta) continue;
          done = 1;
          std::vector<SurfacePoint> points;
          for (int v : imgs) points.push_back(vertex_point(mesh, v));
          Symmetry s = syms[k];
          measure_refined(c, points, s);
          if (settle) settle_map(k, s);
          logf(options.log, "symmetry %zu (%.5f of the diameter, median %.5f) re-seeded as %zu o %zu: %.5f%s", k,
               syms[k].distortion_mean / result.diameter, median / result.diameter, a, b,
               s.distortion_mean / result.diameter, s.distortion_mean < syms[k].distortion_mean ? ", kept" : "");
          if (s.distortion_mean < syms[k].distortion_mean) syms[k] = std::move(s);
        }
    }
  }
  result.timings_s["reseeding"] = seconds_since(t);

  // Classification: Cayley table by nearest detected map within δ.
  t = Clock::now();
  const size_t N = syms.size();
  CompositionResiduals residual(N, std::vector<std::vector<double>>(N, std::vector<double>(N)));
  for (size_t a = 0; a < N; ++a)
    for (size_t b = 0; b < N; ++b) {
      const std::vector<int> imgs = compose_on_samples(c, syms[a], syms[b]);
      for (size_t k = 0; k < N; ++k) residual[a][b][k] = pi_distance(c, imgs, syms[k]);
    }
  result.group = classify_group(cayley_from_residuals(residual, 2 * result.delta), 0);
  // Two kept maps of one symmetry (each product lands near both; octopus 124 keeps two of its
  // reflection, 0.078 of the diameter apart) make the table no group. Of a finite group's
  // maps, keep the largest set that is one when its products single it out: the only such set
  // whose products all land within δ of their match. Where several do, the representatives
  // are equally good by the table, and the polish's rules choose (octopus 125 at 60 GMDS steps:
  // the less distorted of two reflections polishes into a fold, the other into the reflection).
  const int many = std::max(2, options.max_symmetries / 4);
  GroupStructure as_family = result.group;
  if (options.consistent_group && result.group.name == "inconsistent" &&
      !name_continuous_family(as_family, static_cast<int>(N), many, options.max_finite_order)) {
    std::vector<double> distortion;
    for (const Symmetry& s : syms) distortion.push_back(s.distortion_mean);
    const ConsistentGroup g = most_consistent_group(residual, distortion, 0, result.delta, 2 * result.delta);
    const std::vector<int>& keep = g.members;
    if (keep.size() > 1 && keep.size() < N && g.exact_sets == 1) {
      std::vector<Symmetry> kept;
      for (size_t k = 0; k < N; ++k)
        if (std::binary_search(keep.begin(), keep.end(), static_cast<int>(k)))
          kept.push_back(std::move(syms[k]));
        else
          logf(options.log, "symmetry %zu (%.5f of the diameter) duplicates an element the others compose to: dropped",
               k, syms[k].distortion_mean / result.diameter);
      syms = std::move(kept);
      result.group = classify_group(cayley_from_residuals(residual, 2 * result.delta, keep), 0);
    } else {
      logf(options.log, "the maps form no group; %d sets of %zu agree with their products within delta: all kept",
           g.exact_sets, keep.size());
    }
  }
  // The fallback map is a symmetry only if it and what completion added form a group with the
  // identity (a bumpy sphere's least distorted map, at 0.013 of the diameter, does not).
  if (use_fallback && (result.group.name == "inconsistent" || result.group.name == "incomplete")) {
    logf(options.log, "the maps accepted above the cap form no group (%s): dropped", result.group.name.c_str());
    syms.resize(1);
    result.group = classify_group({{0}}, 0);
    result.accept_distortion = cap_accept;
  }
  // A one-parameter family (torus, knot) shows as many low-distortion maps: the cap is reached,
  // or the "group" has elements of high or undetermined order.
  name_continuous_family(result.group, static_cast<int>(syms.size()), std::max(2, options.max_symmetries / 4),
                         options.max_finite_order);
  label_symmetry_kinds(result);
  result.timings_s["classification"] = seconds_since(t);
  result.timings_s["total"] = seconds_since(t_all);
  report_progress(progress, "done", 1.0);
  return result;
}

}  // namespace

Eigen::VectorXd local_asymmetry(const MatrixXfR& sample_maps, const MatrixXfR& image_maps,
                                const std::vector<int>& map, double* global) {
  const Eigen::Index M = sample_maps.rows(), n = sample_maps.cols();
  if (static_cast<Eigen::Index>(map.size()) != n)
    throw InvalidInput("local_asymmetry: " + std::to_string(map.size()) + " images for " + std::to_string(n) +
                       " vertices");
  check_maps_and_vertices("local_asymmetry", sample_maps, image_maps, map, "image");
  Eigen::VectorXd a(n);
  double worst = 0;
#pragma omp parallel for schedule(static) reduction(max : worst)
  for (Eigen::Index v = 0; v < n; ++v) {
    double sum = 0;
    for (Eigen::Index i = 0; i < M; ++i) {
      const double e = std::abs(double(sample_maps(i, v)) - double(image_maps(i, map[v])));
      sum += e;
      worst = std::max(worst, e);
    }
    a[v] = sum / double(M);
  }
  if (global) *global = worst;
  return a;
}

namespace {

// The order of an element the Cayley table leaves without one (a guided search keeps a turn
// without its powers): the least k with map^k within δ of the identity at the samples (mean
// form), up to SymmetryOptions::max_finite_order; 0 if none, or without the samples' maps.
int order_by_powers(const SymmetryResult& r, const std::vector<int>& map) {
  const int M = static_cast<int>(r.samples.size());
  if (M == 0 || r.sample_maps.rows() != M || r.sample_maps.cols() != static_cast<Eigen::Index>(map.size()) ||
      !(r.delta > 0))
    return 0;
  std::vector<int> power = r.samples;  // map^k of each sample
  for (int k = 1; k <= SymmetryOptions{}.max_finite_order; ++k) {
    double moved = 0;
    for (int i = 0; i < M; ++i) {
      power[i] = map[power[i]];
      moved += r.sample_maps(i, power[i]);
    }
    if (moved / M <= r.delta) return k;
  }
  return 0;
}

}  // namespace

void label_symmetry_kinds(SymmetryResult& result) {
  for (size_t k = 0; k < result.symmetries.size(); ++k) {
    Symmetry& s = result.symmetries[k];
    s.order = k < result.group.element_orders.size() ? result.group.element_orders[k] : 0;
    if (s.order == 0 && k > 0) s.order = order_by_powers(result, s.map);
    if (k == 0) {
      s.kind = "identity";
      s.order = 1;
    } else if (s.orientation_reversing) {
      s.kind = s.order == 2 ? "reflection" : "other";
    } else {
      s.kind = "rotation";
    }
  }
}

}  // namespace isosym
