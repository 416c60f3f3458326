// SPDX-License-Identifier: MPL-2.0
// Counts the edges a dense self-map tears apart: a map that is no homeomorphism (a fold, a
// half-turn glued to a reflection) sends the two ends of the edges along its seam far apart.
#include "../detail/check_self_map.hpp"
#include "isosym/symmetry.hpp"

#include <algorithm>
#include <limits>
#include <string>

namespace isosym {

namespace {

// Calls torn(u, v) for every edge whose ends the map sends more than jump × scale apart.
template <typename Torn>
void for_each_torn_edge(const TriMesh& mesh, const std::vector<int>& map, double jump_edge_lengths,
                        const char* caller, Torn&& torn) {
  detail::check_self_map(caller, mesh.num_vertices(), map);
  if (mesh.num_edges() == 0) return;
  // Euclidean distance never exceeds the geodesic one, so an edge counted here is torn on the
  // surface too; touching parts (a hand on a hip) can only hide a seam, not invent one. The
  // scale is the edge's own length where that is longer than the mean: an edge-collapsed copy
  // keeps slivers twelve mean lengths long on straight tubes, which an isometry maps to slivers.
  const double mean_length = mesh.edge_lengths().mean();
  for (size_t e = 0; e < mesh.edges().size(); ++e) {
    const auto& ends = mesh.edges()[e];
    const double scale = std::max(mean_length, mesh.edge_lengths()[static_cast<Eigen::Index>(e)]);
    if ((mesh.V().row(map[ends[0]]) - mesh.V().row(map[ends[1]])).norm() > jump_edge_lengths * scale)
      torn(ends[0], ends[1]);
  }
}

}  // namespace

int map_seam_edges(const TriMesh& mesh, const std::vector<int>& map, double jump_edge_lengths) {
  int torn = 0;
  for_each_torn_edge(mesh, map, jump_edge_lengths, "map_seam_edges", [&](int, int) { ++torn; });
  return torn;
}

std::vector<int> map_seam_vertices(const TriMesh& mesh, const std::vector<int>& map, double jump_edge_lengths) {
  std::vector<int> ends;
  for_each_torn_edge(mesh, map, jump_edge_lengths, "map_seam_vertices", [&](int u, int v) {
    ends.push_back(u);
    ends.push_back(v);
  });
  std::sort(ends.begin(), ends.end());
  ends.erase(std::unique(ends.begin(), ends.end()), ends.end());
  return ends;
}

int mend_isolated_images(const TriMesh& mesh, std::vector<int>& map, double jump_edge_lengths) {
  const int n = mesh.num_vertices();
  int mended = 0;
  detail::check_self_map("mend_isolated_images", n, map);
  if (!(jump_edge_lengths > 0) || mesh.num_edges() == 0) return 0;
  const auto& V = mesh.V();
  const auto& off = mesh.vv_offsets();
  const auto& nb = mesh.vertex_neighbors();
  const double reach = jump_edge_lengths * mesh.edge_lengths().mean();
  const auto apart = [&](int a, int b) { return (V.row(a) - V.row(b)).norm(); };
  // How many of v's neighbours have their image farther than `reach` from u.
  const auto strays = [&](int v, int u) {
    int far = 0;
    for (int i = off[v]; i < off[v + 1]; ++i) far += apart(u, map[nb[i]]) > reach;
    return far;
  };
  // In vertex order, each image seen as it stands (a mended vertex counts as mended for the
  // next): deterministic, and a pair of neighbouring strays is mended one after the other.
  for (int v = 0; v < n; ++v) {
    const int degree = off[v + 1] - off[v];
    if (degree < 3 || strays(v, map[v]) < degree - 1) continue;
    // The candidates: the neighbours' images and their rings; the best has the least summed
    // distance to the neighbours' images.
    int best = map[v];
    double best_sum = std::numeric_limits<double>::infinity();
    const auto consider = [&](int u) {
      double sum = 0;
      for (int i = off[v]; i < off[v + 1]; ++i) sum += apart(u, map[nb[i]]);
      if (sum < best_sum || (sum == best_sum && u < best)) {
        best_sum = sum;
        best = u;
      }
    };
    for (int i = off[v]; i < off[v + 1]; ++i) {
      const int g = map[nb[i]];
      consider(g);
      for (int j = off[g]; j < off[g + 1]; ++j) consider(nb[j]);
    }
    // Only where that joins v to its neighbours: a seam's side (half the ring away) stays.
    if (best != map[v] && strays(v, best) <= 1) {
      map[v] = best;
      ++mended;
    }
  }
  return mended;
}

}  // namespace isosym
