// SPDX-License-Identifier: MPL-2.0
// Counts the edges a dense self-map tears apart: a map that is no homeomorphism (a fold, a
// half-turn glued to a reflection) sends the two ends of the edges along its seam far apart.
#include "isosym/symmetry.hpp"

#include <algorithm>
#include <string>

namespace isosym {

namespace {

// Calls torn(u, v) for every edge whose ends the map sends more than jump × scale apart.
template <typename Torn>
void for_each_torn_edge(const TriMesh& mesh, const std::vector<int>& map, double jump_edge_lengths,
                        const char* caller, Torn&& torn) {
  const int n = mesh.num_vertices();
  if (static_cast<int>(map.size()) != n)
    throw InvalidInput(std::string(caller) + ": the map has " + std::to_string(map.size()) + " entries, the mesh " +
                       std::to_string(n) + " vertices");
  for (int w : map)
    if (w < 0 || w >= n) throw InvalidInput(std::string(caller) + ": map index out of range");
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

}  // namespace isosym
