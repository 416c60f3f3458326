// SPDX-License-Identifier: MPL-2.0
// Fast marching on triangulated domains (Kimmel & Sethian 1998), first order, with obtuse
// angles split by unfolding. The triangle update places a virtual point source S in the
// unfolded plane of the triangle (|SA| = T_A, |SB| = T_B) and takes T_C = |SC| when the ray
// S -> C crosses the edge AB (the upwind condition). This is exact on flat domains and far less
// biased near sources than the planar-wavefront update; elsewhere it is the same first-order
// scheme. Edge updates T_A + |AC| cover the other cases.
#include "isosym/geodesic.hpp"

#include "geodesic/indexed_heap.hpp"

#include <Eigen/Geometry>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

namespace isosym {

// One way to update a neighbour `target` of the accepted vertex p from p and a second
// already-reached vertex q: in a planar frame with p = (0,0), q = (c,0), the target at (cx, cy),
// cy > 0. For an obtuse corner the (p, q) pair may be an unfolded vertex W rather than a
// neighbour, giving an acute virtual triangle. Floats: the scheme's error is ~1e-3, and small
// records cut the memory traffic of the hot loop.
struct GeodesicSolver::Corner {
  int q;
  float c, cx, cy, inv_2c;  // |pq|, target position, 1 / (2 |pq|)
};

// A vertex that p updates: the edge update T_p + |p target| (along an unfolded edge for a
// virtual W) and the triangle updates corners_[b, end), b being the previous target's end
// (corner_offsets_[p] for p's first target).
struct GeodesicSolver::Target {
  int target;
  float edge;
  int end;
};

namespace {
// Construction-time form, with p.
struct FullCorner {
  int target, p, q;
  double c, cx, cy, lp, lq;
};

// Per-vertex march state: kUnreached, or 2 f when front f reached it, 2 f + 1 once accepted;
// one load answers both "accepted?" and "same front?".
constexpr int kUnreached = -2;
}  // namespace

struct GeodesicSolver::Scratch {
  std::vector<int> state;
  std::vector<int> reached;  // vertices whose state is not kUnreached
  detail::QuaternaryHeap heap;
  bool clean = false;  // state all kUnreached, heap empty (a march left early otherwise)
};

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

FullCorner make_corner(int target, int p, int q, const Eigen::Vector2d& p2,
                                   const Eigen::Vector2d& q2, const Eigen::Vector2d& t2) {
  const Eigen::Vector2d u = (q2 - p2).normalized();
  const Eigen::Vector2d rel = t2 - p2;
  const double x = rel.dot(u), y = std::abs(u.x() * rel.y() - u.y() * rel.x());
  return {target, p, q, (q2 - p2).norm(), x, y, (t2 - p2).norm(), (t2 - q2).norm()};
}

// Hints the cache to load the `lines` 64-byte lines from p on (a fixed count: a loop to the
// exact end costs more in mispredicted exits than the spare lines do). Prefetches never fault.
template <int lines>
inline void prefetch(const void* p) {
#if defined(__GNUC__)
  const auto address = reinterpret_cast<std::uintptr_t>(p);  // may run past the array's end
  for (int l = 0; l < lines; ++l)
    __builtin_prefetch(reinterpret_cast<const void*>(address + 64 * l));
#else
  (void)p;
#endif
}

// A number increasing with the angle atan2(y, x) over (-pi, pi], without the arctangent.
double pseudo_angle(double x, double y) {
  const double sum = std::abs(x) + std::abs(y);
  if (sum == 0) return 0;
  const double r = y / sum;  // in [-1, 1]
  return x >= 0 ? r : (y >= 0 ? 2 - r : -2 - r);
}

// Position of a triangle's third vertex given its distances to p2 and q2, on the side of line
// p2q2 opposite to `away`.
Eigen::Vector2d unfold(const Eigen::Vector2d& p2, const Eigen::Vector2d& q2, double dp, double dq,
                       const Eigen::Vector2d& away) {
  const double c = (q2 - p2).norm();
  const Eigen::Vector2d u = (q2 - p2) / c;
  Eigen::Vector2d n(-u.y(), u.x());
  if (n.dot(away - p2) > 0) n = -n;
  const double x = (dp * dp - dq * dq + c * c) / (2 * c);
  const double y = std::sqrt(std::max(0.0, dp * dp - x * x));
  return p2 + x * u + y * n;
}

}  // namespace

GeodesicSolver::GeodesicSolver(const TriMesh& mesh) : mesh_(&mesh) {
  const MatrixF& F = mesh.F();
  const MatrixV& V = mesh.V();
  const int m = mesh.num_faces();
  auto len = [&](int a, int b) { return (V.row(a) - V.row(b)).norm(); };
  auto third = [&](int f, int a, int b) {
    for (int k = 0; k < 3; ++k)
      if (F(f, k) != a && F(f, k) != b) return F(f, k);
    return -1;
  };
  std::vector<FullCorner> corners;
  corners.reserve(4 * static_cast<size_t>(m));
  for (int f = 0; f < m; ++f) {
    for (int k = 0; k < 3; ++k) {
      const int C = F(f, k), A = F(f, (k + 1) % 3), B = F(f, (k + 2) % 3);
      const double ab = len(A, B), ac = len(A, C), bc = len(B, C);
      // Planar frame: A at the origin, B on the x axis, C above.
      const Eigen::Vector2d A2(0, 0), B2(ab, 0);
      const double cx = (ac * ac - bc * bc + ab * ab) / (2 * ab);
      const Eigen::Vector2d C2(cx, std::sqrt(std::max(0.0, ac * ac - cx * cx)));
      const bool obtuse = (A2 - C2).dot(B2 - C2) < 0;
      if (!obtuse) {
        corners.push_back(make_corner(C, A, B, A2, B2, C2));
        continue;
      }
      // Obtuse at C: unfold the strip of faces beyond AB until a vertex W falls inside the
      // sector of directions that make acute angles with both CA and CB (Kimmel & Sethian,
      // Sec. 4), then split into the virtual triangles (A, W, C) and (W, B, C).
      int P = A, Q = B, face = f, prev = C;
      Eigen::Vector2d P2 = A2, Q2 = B2, prev2 = C2;
      bool split = false;
      for (int depth = 0; depth < 12; ++depth) {
        int next = -1;
        for (int j = 0; j < 3; ++j)
          if (F(face, j) == prev) next = mesh.face_neighbor(face, j);
        if (next < 0) break;
        const int W = third(next, P, Q);
        if (W < 0 || W == C) break;
        const Eigen::Vector2d W2 = unfold(P2, Q2, len(P, W), len(Q, W), prev2);
        const Eigen::Vector2d d = W2 - C2;
        const bool acute_a = d.dot(A2 - C2) > 0, acute_b = d.dot(B2 - C2) > 0;
        if (acute_a && acute_b) {
          corners.push_back(make_corner(C, A, W, A2, W2, C2));
          corners.push_back(make_corner(C, W, B, W2, B2, C2));
          split = true;
          break;
        }
        if (!acute_a && !acute_b) break;
        // W lies on one side of the sector (too close to CA's direction when the angle with
        // CB is not acute): the sector leaves this face through the edge between W and the
        // vertex on the other side.
        const bool w_on_a_side = !acute_b;
        prev = w_on_a_side ? P : Q;
        prev2 = w_on_a_side ? P2 : Q2;
        if (w_on_a_side) {
          P = W;
          P2 = W2;
        } else {
          Q = W;
          Q2 = W2;
        }
        face = next;
      }
      if (!split) corners.push_back(make_corner(C, A, B, A2, B2, C2));
    }
  }
  // Index the updates by the vertices they read from (p and q, each at the origin of its own
  // copy), grouped by target: accepting a vertex visits exactly the updates it can enable and
  // pushes each neighbour at most once. slots: 2 * corner + (read from q).
  const int n = mesh.num_vertices();
  std::vector<int> start(n + 1, 0);
  for (const FullCorner& c : corners) {
    ++start[c.p + 1];
    ++start[c.q + 1];
  }
  for (int v = 0; v < n; ++v) start[v + 1] += start[v];
  std::vector<int> slots(start[n]);
  {
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (size_t i = 0; i < corners.size(); ++i) {
      slots[fill[corners[i].p]++] = static_cast<int>(2 * i);
      slots[fill[corners[i].q]++] = static_cast<int>(2 * i + 1);
    }
  }
  // Targets in angular order around the reader, and each target's corners by the side of their
  // q: the accepted neighbours of a vertex form one arc, so the hot loop's "accepted?" and
  // "q accepted?" branches come in runs that the branch predictor follows (20-25% faster than
  // ordering by index). Only the order changes, not the values.
  struct Key {
    double angle;  // of the target around the reader
    int target;
    double wing;  // side of q
    int slot;
  };
  std::vector<Key> keys;
  const Eigen::MatrixXd normals = area_weighted_vertex_normals(mesh);
  const auto f = [](double x) { return static_cast<float>(x); };
  target_offsets_.assign(n + 1, 0);
  corner_offsets_.assign(n + 1, 0);
  targets_.reserve(start[n] / 2 + 1);
  corners_.reserve(start[n]);
  for (int v = 0; v < n; ++v) {
    Eigen::Vector3d normal = normals.row(v).transpose();
    if (!(normal.squaredNorm() > 0.5)) normal = Eigen::Vector3d::UnitZ();  // zero: any plane
    const Eigen::Vector3d u = normal.unitOrthogonal(), w = normal.cross(u);
    keys.clear();
    for (int i = start[v]; i < start[v + 1]; ++i) {
      const FullCorner& c = corners[slots[i] >> 1];
      const int q = (slots[i] & 1) ? c.p : c.q;
      const Eigen::Vector3d dt = (V.row(c.target) - V.row(v)).transpose();
      const Eigen::Vector3d dq = (V.row(q) - V.row(v)).transpose();
      keys.push_back({pseudo_angle(dt.dot(u), dt.dot(w)), c.target, dt.cross(dq).dot(normal),
                      slots[i]});
    }
    std::stable_sort(keys.begin(), keys.end(), [](const Key& a, const Key& b) {
      if (a.angle != b.angle) return a.angle < b.angle;
      if (a.target != b.target) return a.target < b.target;
      return a.wing < b.wing;
    });
    for (size_t i = 0; i < keys.size();) {
      const int target = keys[i].target;
      // The smallest of the group's edge lengths (they differ only between unfoldings).
      float edge = std::numeric_limits<float>::infinity();
      for (; i < keys.size() && keys[i].target == target; ++i) {
        const FullCorner& c = corners[keys[i].slot >> 1];
        const float inv = f(0.5 / c.c);
        if (keys[i].slot & 1) {  // mirrored so that the reading vertex is at the origin
          corners_.push_back({c.p, f(c.c), f(c.c - c.cx), f(c.cy), inv});
          edge = std::min(edge, f(c.lq));
        } else {
          corners_.push_back({c.q, f(c.c), f(c.cx), f(c.cy), inv});
          edge = std::min(edge, f(c.lp));
        }
      }
      targets_.push_back({target, edge, static_cast<int>(corners_.size())});
    }
    target_offsets_[v + 1] = static_cast<int>(targets_.size());
    corner_offsets_[v + 1] = static_cast<int>(corners_.size());
  }
}

GeodesicSolver::~GeodesicSolver() = default;
GeodesicSolver::GeodesicSolver(GeodesicSolver&&) noexcept = default;
GeodesicSolver& GeodesicSolver::operator=(GeodesicSolver&&) noexcept = default;

void GeodesicSolver::march(const std::vector<int>& sources, const std::vector<double>& initial,
                           double* T, double stop_radius) const {
  const int n = mesh_->num_vertices();
  if (sources.empty()) throw InvalidInput("geodesic: no source given");
  for (int s : sources)
    if (s < 0 || s >= n)
      throw InvalidInput("geodesic: source " + std::to_string(s) + " out of range [0, " +
                         std::to_string(n) + ")");
  thread_local Scratch scratch;
  auto& state = scratch.state;
  auto& reached = scratch.reached;
  auto& heap = scratch.heap;
  // Scratch is left reset by the previous march; a full reset only for another vertex count or
  // after a march that did not finish. With a stop radius only the reached vertices are
  // tracked and reset; a full march reaches (nearly) all, so a plain fill is cheaper.
  if (!scratch.clean || static_cast<int>(state.size()) != n) {
    state.assign(n, kUnreached);
    heap.reset(n);
    reached.clear();
  }
  scratch.clean = false;
  const bool tracked = std::isfinite(stop_radius);
  std::fill(T, T + n, kInf);
  for (size_t i = 0; i < sources.size(); ++i) {
    const double t0 = initial.empty() ? 0.0 : initial[i];
    const int s = sources[i];
    if (t0 < T[s]) {
      if (tracked && state[s] == kUnreached) reached.push_back(s);
      T[s] = t0;
      // Vertex sources are separate fronts; the corners of a surface-point source are one.
      state[s] = 2 * (initial.empty() ? static_cast<int>(i) : 0);
      heap.push_or_decrease(s, t0);
    }
  }
  const Target* targets = targets_.data();
  const Corner* corners = corners_.data();
  const int* offsets = target_offsets_.data();
  const int* corner_offsets = corner_offsets_.data();
  while (!heap.empty()) {
    const auto [t, v] = heap.pop();
    if (t > stop_radius) break;
    // The next vertex to accept is most likely the heap's top now: fetch its updates while this
    // one is processed (they are read once per march, so they are rarely in cache).
    if (!heap.empty()) {
      const int w = heap.top();
      prefetch<2>(targets + offsets[w]);  // ~7 targets of 12 bytes
      prefetch<5>(corners + corner_offsets[w]);  // ~14 corners of 20 bytes
    }
    const int accepted_here = state[v] | 1;  // accepted, v's front
    state[v] = accepted_here;
    int k = corner_offsets[v];
    for (int g = offsets[v], end = offsets[v + 1]; g < end; ++g) {
      const Target& tg = targets[g];
      const int z = tg.target;
      if (state[z] & 1) {  // accepted (or unreached: -2 is even)
        k = tg.end;
        continue;
      }
      double tz = std::min(T[z], t + tg.edge);
      for (; k < tg.end; ++k) {
        const Corner& c = corners[k];
        // Triangle updates need both values from the same front (mixing two sources' values
        // in one virtual source undershoots on the line where the fronts meet), and are
        // solved once: when the later of p and q is accepted.
        if (state[c.q] != accepted_here) continue;
        // Virtual source S = (sx, sy), sy < 0, with |S p| = t and |S q| = tb; the ray S -> C
        // meets y = 0 at x = (sx cy - cx sy) / (cy - sy), which must lie on the edge [0, c].
        const double tb = T[c.q];
        const double sx = (t * t - tb * tb + c.c * c.c) * c.inv_2c;
        const double h2 = t * t - sx * sx;
        if (h2 < 0) continue;
        const double sy = -std::sqrt(h2);
        const double cross = sx * c.cy - c.cx * sy;
        if (cross >= 0 && cross <= c.c * (c.cy - sy)) {
          const double dx = c.cx - sx, dy = c.cy - sy, d2 = dx * dx + dy * dy;
          if (d2 < tz * tz) tz = std::sqrt(d2);
        }
      }
      if (tz < T[z]) {
        if (tracked && state[z] == kUnreached) reached.push_back(z);
        T[z] = tz;
        state[z] = accepted_here - 1;
        heap.push_or_decrease(z, tz);
      }
    }
  }
  if (tracked) {
    for (int v : reached) {
      if (!(state[v] & 1)) T[v] = kInf;  // reached, but beyond the radius
      state[v] = kUnreached;
    }
    reached.clear();
  } else {
    std::fill(state.begin(), state.end(), kUnreached);
  }
  heap.clear();
  scratch.clean = true;
}

Eigen::VectorXd GeodesicSolver::distances_from(const std::vector<int>& sources,
                                               const FastMarchingOptions& options) const {
  Eigen::VectorXd out(mesh_->num_vertices());
  distances_from(sources, out.data(), options);
  return out;
}

void GeodesicSolver::distances_from(const std::vector<int>& sources, double* out,
                                    const FastMarchingOptions& options) const {
  march(sources, {}, out, options.stop_radius);
}

Eigen::VectorXd GeodesicSolver::distances_from_point(const SurfacePoint& point,
                                                     const FastMarchingOptions& options) const {
  if (point.face < 0 || point.face >= mesh_->num_faces())
    throw InvalidInput("geodesic: surface point face " + std::to_string(point.face) +
                       " out of range");
  const MatrixF& F = mesh_->F();
  const MatrixV& V = mesh_->V();
  Eigen::Vector3d x = Eigen::Vector3d::Zero();
  for (int k = 0; k < 3; ++k) x += point.bary[k] * V.row(F(point.face, k)).transpose();
  std::vector<int> sources(3);
  std::vector<double> initial(3);
  for (int k = 0; k < 3; ++k) {
    sources[k] = F(point.face, k);
    initial[k] = (V.row(sources[k]).transpose() - x).norm();
  }
  Eigen::VectorXd out(mesh_->num_vertices());
  march(sources, initial, out.data(), options.stop_radius);
  return out;
}

MatrixXfR GeodesicSolver::distance_matrix(const std::vector<int>& sources,
                                          const ProgressFn& progress,
                                          const FastMarchingOptions& options) const {
  const int n = mesh_->num_vertices();
  const int M = static_cast<int>(sources.size());
  for (int s : sources)
    if (s < 0 || s >= n)
      throw InvalidInput("geodesic: source " + std::to_string(s) + " out of range [0, " +
                         std::to_string(n) + ")");
  MatrixXfR D(M, n);
  int done = 0;
  bool cancelled = false;
#pragma omp parallel
  {
    std::vector<double> row(n);
#pragma omp for schedule(dynamic, 4)
    for (int r = 0; r < M; ++r) {
      if (cancelled) continue;
      march({sources[r]}, {}, row.data(), options.stop_radius);
      for (int v = 0; v < n; ++v) D(r, v) = static_cast<float>(row[v]);
#pragma omp atomic
      ++done;
      if (progress && omp_get_thread_num() == 0) {
        int d;
#pragma omp atomic read
        d = done;
        if (!progress("geodesic distances", double(d) / M)) cancelled = true;
      }
    }
  }
  if (cancelled) throw Cancelled();
  report_progress(progress, "geodesic distances", 1.0);
  return D;
}

Eigen::VectorXd geodesic_distances_from(const MatrixV& V, const MatrixF& F,
                                        const std::vector<int>& sources,
                                        const FastMarchingOptions& options) {
  const TriMesh mesh(V, F);
  return GeodesicSolver(mesh).distances_from(sources, options);
}

Eigen::VectorXd edge_dijkstra_distances_from(const TriMesh& mesh, const std::vector<int>& sources) {
  const int n = mesh.num_vertices();
  Eigen::VectorXd T = Eigen::VectorXd::Constant(n, kInf);
  detail::IndexedHeap heap;
  heap.reset(n);
  for (int s : sources) {
    if (s < 0 || s >= n) throw InvalidInput("dijkstra: source out of range");
    T[s] = 0;
    heap.push_or_decrease(s, 0.0);
  }
  const auto& off = mesh.vv_offsets();
  const auto& nb = mesh.vertex_neighbors();
  const auto& ne = mesh.vertex_neighbor_edges();
  const auto& L = mesh.edge_lengths();
  while (!heap.empty()) {
    const auto [t, v] = heap.pop();
    for (int i = off[v]; i < off[v + 1]; ++i) {
      const double tw = t + L[ne[i]];
      if (tw < T[nb[i]]) {
        T[nb[i]] = tw;
        heap.push_or_decrease(nb[i], tw);
      }
    }
  }
  return T;
}

double approximate_geodesic_diameter(const GeodesicSolver& solver, int sweeps) {
  const TriMesh& mesh = solver.mesh();
  if (mesh.num_vertices() == 0) return 0;
  // Start at the vertex nearest the centroid; each sweep jumps to the farthest vertex.
  const Eigen::RowVector3d centroid = mesh.V().colwise().mean();
  int v = 0;
  (mesh.V().rowwise() - centroid).rowwise().squaredNorm().minCoeff(&v);
  double best = 0;
  std::vector<double> d(mesh.num_vertices());
  for (int s = 0; s < std::max(1, sweeps); ++s) {
    solver.distances_from({v}, d.data());
    int far = v;
    double dmax = 0;
    for (int w = 0; w < mesh.num_vertices(); ++w)
      if (std::isfinite(d[w]) && d[w] > dmax) {
        dmax = d[w];
        far = w;
      }
    best = std::max(best, dmax);
    if (far == v) break;
    v = far;
  }
  return best;
}

}  // namespace isosym
