// SPDX-License-Identifier: MPL-2.0
#include "isosym/mesh.hpp"

#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/subdivision_method_3.h>

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace isosym {

void subdivide_midpoint(MatrixV& V, MatrixF& F) {
  std::map<std::pair<int, int>, int> mid;
  std::vector<Eigen::RowVector3d> pts;
  for (int i = 0; i < V.rows(); ++i) pts.push_back(V.row(i));
  auto midpoint = [&](int a, int b) {
    auto key = std::minmax(a, b);
    auto it = mid.find(key);
    if (it != mid.end()) return it->second;
    pts.push_back(0.5 * (pts[a] + pts[b]));
    return mid[key] = static_cast<int>(pts.size()) - 1;
  };
  MatrixF G(4 * F.rows(), 3);
  for (int f = 0; f < F.rows(); ++f) {
    const int a = F(f, 0), b = F(f, 1), c = F(f, 2);
    const int ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
    G.row(4 * f) << a, ab, ca;
    G.row(4 * f + 1) << ab, b, bc;
    G.row(4 * f + 2) << ca, bc, c;
    G.row(4 * f + 3) << ab, bc, ca;
  }
  V.resize(pts.size(), 3);
  for (size_t i = 0; i < pts.size(); ++i) V.row(i) = pts[i];
  F = G;
}

std::optional<TriMesh> subdivided_copy(const TriMesh& mesh, int below) {
  if (below <= 0 || mesh.num_vertices() >= below || mesh.num_faces() == 0) return std::nullopt;
  MatrixV V = mesh.V();
  MatrixF F = mesh.F();
  while (V.rows() < below) subdivide_midpoint(V, F);  // each pass adds a vertex per edge
  return TriMesh(std::move(V), std::move(F));
}

void subdivide_loop(MatrixV& V, MatrixF& F) {
  using Kernel = CGAL::Simple_cartesian<double>;
  using Surface = CGAL::Surface_mesh<Kernel::Point_3>;
  Surface sm;
  std::vector<Surface::Vertex_index> vs;
  vs.reserve(V.rows());
  for (int v = 0; v < V.rows(); ++v) vs.push_back(sm.add_vertex(Kernel::Point_3(V(v, 0), V(v, 1), V(v, 2))));
  for (int f = 0; f < F.rows(); ++f)
    if (sm.add_face(vs[F(f, 0)], vs[F(f, 1)], vs[F(f, 2)]) == Surface::null_face())
      throw InvalidInput("subdivide_loop: face " + std::to_string(f) + " is not manifold");
  const int n = static_cast<int>(V.rows());
  CGAL::Subdivision_method_3::Loop_subdivision(sm, CGAL::parameters::number_of_iterations(1));
  // CGAL appends the edge vertices, so vertex v < n is still the original vertex v (moved).
  V.resize(sm.number_of_vertices(), 3);
  for (Surface::Vertex_index v : sm.vertices()) {
    const Kernel::Point_3& p = sm.point(v);
    V.row(static_cast<int>(v)) << p.x(), p.y(), p.z();
  }
  F.resize(sm.number_of_faces(), 3);
  int f = 0;
  for (Surface::Face_index face : sm.faces()) {
    int k = 0;
    for (Surface::Vertex_index v : CGAL::vertices_around_face(sm.halfedge(face), sm)) F(f, k++) = static_cast<int>(v);
    ++f;
  }
  (void)n;
}

}  // namespace isosym
