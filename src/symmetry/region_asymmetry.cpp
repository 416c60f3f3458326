// SPDX-License-Identifier: MPL-2.0
// Paired-region asymmetry: labelled regions against the regions their images fall in.
#include "../detail/check_self_map.hpp"
#include "isosym/symmetry.hpp"

#include <map>
#include <string>

namespace isosym {

std::vector<RegionPair> region_asymmetry(const TriMesh& mesh, const std::vector<int>& map,
                                         const std::vector<int>& labels, const Eigen::VectorXd& local_asymmetry,
                                         const Eigen::VectorXd& area_asymmetry,
                                         const Eigen::VectorXd& mirror_distance,
                                         const Eigen::VectorXd& surface_distance) {
  const int n = mesh.num_vertices();
  if (static_cast<int>(map.size()) != n || static_cast<int>(labels.size()) != n)
    throw InvalidInput("region_asymmetry: " + std::to_string(map.size()) + " map entries and " +
                       std::to_string(labels.size()) + " labels for " + std::to_string(n) + " vertices");
  // Each per-vertex field is optional: empty, or one value per vertex.
  const auto check_field = [n](const Eigen::VectorXd& field, const char* what) {
    if (field.size() != 0 && field.size() != n)
      throw InvalidInput("region_asymmetry: " + std::to_string(field.size()) + " " + what + " for " +
                         std::to_string(n) + " vertices");
  };
  check_field(local_asymmetry, "local asymmetry values");
  check_field(area_asymmetry, "area asymmetry values");
  check_field(mirror_distance, "mirror distances");
  check_field(surface_distance, "surface distances");
  detail::check_self_map("region_asymmetry", n, map);
  const double total = mesh.total_area();
  const Eigen::VectorXd& a = mesh.vertex_areas();
  struct Sums {
    int vertices = 0;
    double area = 0, asymmetry = 0, area_asymmetry = 0, mirror_distance = 0, surface_distance = 0;
    std::map<int, double> image_area;  // by the image's label
  };
  std::map<int, Sums> regions;  // ordered by label
  for (int v = 0; v < n; ++v) {
    if (labels[v] < 0) continue;
    Sums& r = regions[labels[v]];
    ++r.vertices;
    r.area += a[v];
    if (local_asymmetry.size() == n) r.asymmetry += a[v] * local_asymmetry[v];
    if (area_asymmetry.size() == n) r.area_asymmetry += a[v] * area_asymmetry[v];
    if (mirror_distance.size() == n) r.mirror_distance += a[v] * mirror_distance[v];
    if (surface_distance.size() == n) r.surface_distance += a[v] * surface_distance[v];
    if (labels[map[v]] >= 0) r.image_area[labels[map[v]]] += a[v];
  }
  std::vector<RegionPair> out;
  for (const auto& [label, r] : regions) {
    RegionPair p;
    p.label = label;
    p.vertices = r.vertices;
    p.area = r.area / total;
    p.asymmetry_mean = r.area > 0 ? r.asymmetry / r.area : 0;
    p.area_asymmetry_mean = r.area > 0 ? r.area_asymmetry / r.area : 0;
    p.mirror_distance_mean = r.area > 0 ? r.mirror_distance / r.area : 0;
    p.surface_distance_mean = r.area > 0 ? r.surface_distance / r.area : 0;
    for (const auto& [image_label, area] : r.image_area)
      if (area > p.overlap) {
        p.overlap = area;
        p.partner = image_label;
      }
    p.overlap = r.area > 0 ? p.overlap / r.area : 0;
    if (p.partner >= 0) {
      p.partner_area = regions.at(p.partner).area / total;
      p.area_ratio = p.partner_area > 0 ? p.area / p.partner_area : 0;
    }
    out.push_back(p);
  }
  return out;
}

std::vector<int> seeds_closed_under(const GeodesicSolver& solver, const std::vector<int>& seeds,
                                    const std::vector<std::vector<int>>& maps, double merge_radius) {
  const int n = solver.mesh().num_vertices();
  for (int s : seeds)
    if (s < 0 || s >= n) throw InvalidInput("seeds_closed_under: seed " + std::to_string(s) + " out of range");
  for (const auto& g : maps)
    if (static_cast<int>(g.size()) != n)
      throw InvalidInput("seeds_closed_under: a map of " + std::to_string(g.size()) + " entries for " +
                         std::to_string(n) + " vertices");
  std::vector<int> out = seeds;
  if (seeds.empty()) return out;
  Eigen::VectorXd nearest = solver.distances_from(seeds);  // distance to the nearest seed so far
  for (int s : seeds)
    for (const auto& g : maps) {
      const int w = g[s];
      if (w < 0 || w >= n || nearest[w] <= merge_radius) continue;
      out.push_back(w);
      nearest = nearest.cwiseMin(solver.distances_from({w}));
    }
  return out;
}

void check_paired_regions_options(const PairedRegionsOptions& options, int num_vertices) {
  if (options.pair_seeds && options.seeds.empty()) throw InvalidInput("paired_regions: pair_seeds needs seeds");
  if (options.labels.empty() == options.seeds.empty())
    throw InvalidInput("paired_regions: give either labels or seeds (one, not both)");
  if (!options.labels.empty() && static_cast<int>(options.labels.size()) != num_vertices)
    throw InvalidInput("paired_regions: " + std::to_string(options.labels.size()) + " labels for " +
                       std::to_string(num_vertices) + " vertices");
  for (int s : options.seeds)
    if (s < 0 || s >= num_vertices) throw InvalidInput("paired_regions: seed " + std::to_string(s) + " out of range");
}

PairedRegions paired_regions(const GeodesicSolver& solver, const SymmetryResult& result,
                             const PairedRegionsOptions& options, const std::vector<Eigen::VectorXd>& area_asymmetry,
                             const std::vector<RigidSymmetryFit>& rigid) {
  check_paired_regions_options(options, solver.mesh().num_vertices());
  if (!area_asymmetry.empty() && area_asymmetry.size() != result.symmetries.size())
    throw InvalidInput("paired_regions: " + std::to_string(area_asymmetry.size()) + " area asymmetries for " +
                       std::to_string(result.symmetries.size()) + " symmetries");
  if (!rigid.empty() && rigid.size() != result.symmetries.size())
    throw InvalidInput("paired_regions: " + std::to_string(rigid.size()) + " rigid fits for " +
                       std::to_string(result.symmetries.size()) + " symmetries");
  PairedRegions out;
  if (!options.labels.empty()) {
    out.labels = options.labels;
  } else {
    out.seeds = options.seeds;
    if (options.pair_seeds) {
      std::vector<std::vector<int>> maps;
      for (const Symmetry& s : result.symmetries) maps.push_back(s.map);
      out.seeds = seeds_closed_under(solver, out.seeds, maps, result.covering_radius);
    }
    out.labels = geodesic_voronoi_labels(solver, out.seeds);
  }
  out.pairs.resize(result.symmetries.size());
  for (size_t k = 1; k < result.symmetries.size(); ++k) {
    const Symmetry& s = result.symmetries[k];
    out.pairs[k] = region_asymmetry(solver.mesh(), s.map, out.labels, s.local_asymmetry,
                                    area_asymmetry.empty() ? Eigen::VectorXd() : area_asymmetry[k],
                                    rigid.empty() ? Eigen::VectorXd() : rigid[k].mirror_distance,
                                    rigid.empty() ? Eigen::VectorXd() : rigid[k].surface_distance);
  }
  return out;
}

}  // namespace isosym
