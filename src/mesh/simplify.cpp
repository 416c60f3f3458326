// SPDX-License-Identifier: MPL-2.0
// Mesh simplification by CGAL's edge collapse (Lindstrom-Turk, or shortest edge first).
#include "isosym/mesh.hpp"

#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Count_stop_predicate.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Edge_length_cost.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/LindstromTurk_placement.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Bounded_normal_change_placement.h>
#include <CGAL/Surface_mesh_simplification/edge_collapse.h>

#include <string>
#include <vector>

namespace isosym {

TriMesh simplify_mesh(const TriMesh& mesh, int target_vertices, CollapseCost cost) {
  if (target_vertices < 4)
    throw InvalidInput("simplify_mesh: target of " + std::to_string(target_vertices) + " vertices (need >= 4)");
  if (mesh.num_vertices() <= target_vertices) return mesh;
  using Kernel = CGAL::Simple_cartesian<double>;
  using Surface = CGAL::Surface_mesh<Kernel::Point_3>;
  Surface sm;
  std::vector<Surface::Vertex_index> vs;
  vs.reserve(mesh.num_vertices());
  for (int v = 0; v < mesh.num_vertices(); ++v)
    vs.push_back(sm.add_vertex(Kernel::Point_3(mesh.V()(v, 0), mesh.V()(v, 1), mesh.V()(v, 2))));
  for (int f = 0; f < mesh.num_faces(); ++f)
    if (sm.add_face(vs[mesh.F()(f, 0)], vs[mesh.F()(f, 1)], vs[mesh.F()(f, 2)]) == Surface::null_face())
      throw InvalidInput("simplify_mesh: face " + std::to_string(f) + " is not manifold");
  // Stop on the edge count: E ≈ 3V on a closed surface, a little less with boundaries.
  const double edges_per_vertex = double(mesh.num_edges()) / mesh.num_vertices();
  CGAL::Surface_mesh_simplification::Count_stop_predicate<Surface> stop(
      static_cast<std::size_t>(edges_per_vertex * target_vertices));
  namespace SMS = CGAL::Surface_mesh_simplification;
  if (cost == CollapseCost::kEdgeLength) {
    const SMS::Bounded_normal_change_placement<SMS::LindstromTurk_placement<Surface>> placement;
    SMS::edge_collapse(sm, stop,
                       CGAL::parameters::get_cost(SMS::Edge_length_cost<Surface>()).get_placement(placement));
  } else {
    SMS::edge_collapse(sm, stop);
  }
  sm.collect_garbage();
  MatrixV V(sm.number_of_vertices(), 3);
  for (Surface::Vertex_index v : sm.vertices()) {
    const Kernel::Point_3& p = sm.point(v);
    V.row(static_cast<int>(v)) << p.x(), p.y(), p.z();
  }
  MatrixF F(sm.number_of_faces(), 3);
  int f = 0;
  for (Surface::Face_index face : sm.faces()) {
    int k = 0;
    for (Surface::Vertex_index v : CGAL::vertices_around_face(sm.halfedge(face), sm)) F(f, k++) = static_cast<int>(v);
    ++f;
  }
  return TriMesh(std::move(V), std::move(F));
}

std::optional<TriMesh> simplified_copy(const TriMesh& mesh, int above, int target_vertices, std::string* why,
                                       CollapseCost cost) {
  if (above <= 0 || mesh.num_vertices() <= above) return std::nullopt;
  try {
    TriMesh coarse = simplify_mesh(mesh, target_vertices, cost);
    if (coarse.num_components() != mesh.num_components())
      throw InvalidInput("the simplified copy has " + std::to_string(coarse.num_components()) + " components, the mesh " +
                         std::to_string(mesh.num_components()));
    return coarse;
  } catch (const InvalidInput& e) {
    if (why) *why = e.what();
    return std::nullopt;
  }
}

}  // namespace isosym
