// SPDX-License-Identifier: MPL-2.0
#include "test_support.hpp"

#include "isosym/baselines.hpp"
#include "isosym/io.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_shortest_path.h>

#include <optional>
#include <vector>

namespace isosym::test {

namespace {
SubdividedShape loop_subdivided(const std::string& mesh_path, const std::string& corres, const std::string& name) {
  const TriMesh original = read_mesh(mesh_path);
  MatrixV V = original.V();
  MatrixF F = original.F();
  subdivide_loop(V, F);
  SubdividedShape s{TriMesh(V, F), {}};
  s.truth = read_ground_truth_pairs(corres + name + ".vts", corres + name + ".sym.vts", s.mesh.num_vertices());
  return s;
}
}  // namespace

DetectedShape detected_stretched_arm_humanoid() {
  HumanoidOptions options;
  options.stretch_left_arm = 1.3;
  GeneratedShape shape = make_humanoid(options);
  TriMesh mesh(shape.V, shape.F);
  SymmetryResult result = detect_symmetries_with("isosym", mesh);
  return {std::move(shape), std::move(mesh), std::move(result)};
}

SubdividedShape loop_subdivided_tosca(const std::string& name) {
  return loop_subdivided(tosca(name), shared_data("tosca_r_bcicp/Dataset/TOSCA_Isometric/vtx_5k/corres/"), name);
}

SubdividedShape simplified_tosca(const std::string& name, int vertices) {
  const TriMesh full = read_mesh(tosca(name));
  std::string why;
  std::optional<TriMesh> low = simplified_copy(full, 1, vertices, &why);
  if (!low) throw InvalidInput(name + " not simplified: " + why);
  const std::string corres = shared_data("tosca_r_bcicp/Dataset/TOSCA_Isometric/vtx_5k/corres/");
  const GroundTruthPairs truth =
      read_ground_truth_pairs(corres + name + ".vts", corres + name + ".sym.vts", full.num_vertices());
  SubdividedShape s{std::move(*low), {}};
  const auto nearest_low = [&](int v) {
    Eigen::Index k;
    (s.mesh.V().rowwise() - full.V().row(v)).rowwise().squaredNorm().minCoeff(&k);
    return static_cast<int>(k);
  };
  for (size_t i = 0; i < truth.src.size(); ++i) {
    s.truth.src.push_back(nearest_low(truth.src[i]));
    s.truth.dst.push_back(nearest_low(truth.dst[i]));
  }
  return s;
}

SubdividedShape loop_subdivided_faust(const std::string& name) {
  return loop_subdivided(faust(name), shared_data("faust_r_bcicp/Dataset/FAUST/vtx_5k/corres/"), name);
}

SubdividedShape loop_subdivided_gorilla(const std::string& name) {
  return loop_subdivided(tosca_gorilla(name), shared_data("tosca_r_bcicp/Dataset/TOSCA_nonIsometric/vtx_5k/corres/"),
                         name);
}

MatrixV grid_vertices(int nx, int ny, double w, double h) {
  MatrixV V((nx + 1) * (ny + 1), 3);
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) V.row(j * (nx + 1) + i) << w * i / nx, h * j / ny, 0.0;
  return V;
}

MatrixF grid_faces(int nx, int ny) {
  MatrixF F(2 * nx * ny, 3);
  int f = 0;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int a = j * (nx + 1) + i, b = a + 1, c = a + nx + 1, d = c + 1;
      if ((i + j) % 2 == 0) {
        F.row(f++) << a, b, d;
        F.row(f++) << a, d, c;
      } else {
        F.row(f++) << a, b, c;
        F.row(f++) << b, d, c;
      }
    }
  return F;
}

void icosphere(int level, MatrixV& V, MatrixF& F) {
  const double t = (1 + std::sqrt(5.0)) / 2;
  V.resize(12, 3);
  V << -1, t, 0, 1, t, 0, -1, -t, 0, 1, -t, 0, 0, -1, t, 0, 1, t, 0, -1, -t, 0, 1, -t, t, 0, -1,
      t, 0, 1, -t, 0, -1, -t, 0, 1;
  F.resize(20, 3);
  F << 0, 11, 5, 0, 5, 1, 0, 1, 7, 0, 7, 10, 0, 10, 11, 1, 5, 9, 5, 11, 4, 11, 10, 2, 10, 7, 6, 7,
      1, 8, 3, 9, 4, 3, 4, 2, 3, 2, 6, 3, 6, 8, 3, 8, 9, 4, 9, 5, 2, 4, 11, 6, 2, 10, 8, 6, 7, 9,
      8, 1;
  for (int l = 0; l < level; ++l) subdivide_midpoint(V, F);
  V.rowwise().normalize();
}

Eigen::VectorXd exact_geodesic_distances(const MatrixV& V, const MatrixF& F, int source) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Mesh = CGAL::Surface_mesh<K::Point_3>;
  using Traits = CGAL::Surface_mesh_shortest_path_traits<K, Mesh>;
  using ShortestPath = CGAL::Surface_mesh_shortest_path<Traits>;
  Mesh mesh;
  std::vector<Mesh::Vertex_index> vi;
  for (int i = 0; i < V.rows(); ++i) vi.push_back(mesh.add_vertex(K::Point_3(V(i, 0), V(i, 1), V(i, 2))));
  for (int f = 0; f < F.rows(); ++f) mesh.add_face(vi[F(f, 0)], vi[F(f, 1)], vi[F(f, 2)]);
  ShortestPath sp(mesh);
  sp.add_source_point(vi[source]);
  Eigen::VectorXd d(V.rows());
  for (int i = 0; i < V.rows(); ++i) d[i] = sp.shortest_distance_to_source_points(vi[i]).first;
  return d;
}

}  // namespace isosym::test
