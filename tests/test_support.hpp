// SPDX-License-Identifier: MPL-2.0
// Helpers shared by the tests: paths to ../shared data, small analytic meshes.
#pragma once

#include "isosym/eval.hpp"
#include "isosym/mesh.hpp"
#include "isosym/shapes.hpp"
#include "isosym/symmetry.hpp"

#include <filesystem>
#include <string>

namespace isosym::test {

/// Absolute path of a file under ../shared/data, or "" when ../shared is absent.
inline std::string shared_data(const std::string& relative) {
  const std::filesystem::path p = std::filesystem::path(ISOSYM_SHARED_DIR) / "data" / relative;
  return std::filesystem::exists(p) ? p.string() : std::string();
}
inline std::string tosca(const std::string& name) {
  return shared_data("tosca_r_bcicp/Dataset/TOSCA_Isometric/vtx_5k/" + name + ".off");
}

inline std::string faust(const std::string& name) {
  return shared_data("faust_r_bcicp/Dataset/FAUST/vtx_5k/" + name + ".off");
}
/// A SHREC'07 watertight mesh by its id (1, 9, 121, 124, 125, 128, 142, 143).
inline std::string shrec07(int id) {
  return shared_data("shrec07_watertight_bim/Trilateral/Mesh/SCB/Data/watertight_shrec07/Meshes/" +
                     std::to_string(id) + ".off");
}
/// A SHREC'07 mesh's landmarks (Corrs/<id>.vts) and its class's orbits (Corrs/<class>.sym.info:
/// 1 human, 7 octopus, 8 table). Call after ISOSYM_REQUIRE_SHARED(shrec07(id)).
inline LandmarkOrbits shrec07_orbits(int id, int shape_class, int num_vertices) {
  const std::string corrs = shared_data("shrec07_watertight_bim/Trilateral/Mesh/SCB/Data/watertight_shrec07/Corrs/");
  return read_landmark_orbits(corrs + std::to_string(id) + ".vts", corrs + std::to_string(shape_class) + ".sym.info",
                              num_vertices);
}
/// A SHREC'07 shape's group as landmark permutations, fitted to its landmarks: how many
/// elements it supports, and how many of those a detection's maps realise (eval-dataset's
/// found / supported).
struct LandmarkElements {
  LandmarkElements(const TriMesh& mesh, const LandmarkOrbits& landmarks, int shape_class, double diameter_)
      : solver(mesh), orbits(landmarks), diameter(diameter_),
        fits(fit_landmark_permutations(solver, orbits, shrec07_symmetry_permutations(shape_class, orbits), diameter)) {
    for (const auto& f : fits) supported += f.supported;
  }
  LandmarkMapsScore score(const SymmetryResult& r) const {
    std::vector<std::vector<int>> maps;
    for (const Symmetry& s : r.symmetries) maps.push_back(s.map);
    return score_landmark_maps(solver, maps, orbits, fits, diameter);
  }
  GeodesicSolver solver;
  LandmarkOrbits orbits;
  double diameter;
  std::vector<LandmarkPermutationFit> fits;
  int supported = 0;
};
/// TOSCA's non-isometric gorillas ("8_gorilla_01", "8_gorilla_02").
inline std::string tosca_gorilla(const std::string& name) {
  return shared_data("tosca_r_bcicp/Dataset/TOSCA_nonIsometric/vtx_5k/" + name + ".off");
}

/// A tetrahedron with one corner's three edges alike (D3), as OFF text: fewer vertices than the
/// samples, for the coarse-mesh paths.
inline constexpr const char* kTetrahedronOff =
    "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";

#define ISOSYM_REQUIRE_SHARED(path)                                                          \
  do {                                                                                       \
    if ((path).empty()) GTEST_SKIP() << "../shared/data not found: real-data test skipped"; \
  } while (0)

/// A TOSCA shape Loop-subdivided once (a stand-in for a finer scan: 20k vertices from 5k) and
/// its reflection ground truth, which still applies: the original vertices come first. Call
/// after ISOSYM_REQUIRE_SHARED(tosca(name)).
struct SubdividedShape {
  TriMesh mesh;
  GroundTruthPairs truth;
};
SubdividedShape loop_subdivided_tosca(const std::string& name);
/// A TOSCA shape simplified to `vertices` vertices (simplified_copy), a low-poly model, and its
/// reflection ground truth with each pair's ends moved to their nearest vertices. Call after
/// ISOSYM_REQUIRE_SHARED(tosca(name)).
SubdividedShape simplified_tosca(const std::string& name, int vertices);
/// The same for a FAUST shape; call after ISOSYM_REQUIRE_SHARED(faust(name)).
SubdividedShape loop_subdivided_faust(const std::string& name);
/// The same for a gorilla; call after ISOSYM_REQUIRE_SHARED(tosca_gorilla(name)).
SubdividedShape loop_subdivided_gorilla(const std::string& name);

/// The generated humanoid with its left arm (-x) 1.3 times as long, as the default pipeline
/// detects it: the shape of the asymmetry tests.
struct DetectedShape {
  GeneratedShape shape;
  TriMesh mesh;
  SymmetryResult result;
};
DetectedShape detected_stretched_arm_humanoid();

/// Flat grid on [0,w]x[0,h] with n x k cells, diagonals alternating (no preferred direction).
MatrixV grid_vertices(int nx, int ny, double w, double h);
MatrixF grid_faces(int nx, int ny);
/// Unit icosphere subdivided `level` times (vertices projected onto the sphere).
void icosphere(int level, MatrixV& V, MatrixF& F);
/// Exact polyhedral geodesic distances from vertex `source` (CGAL Surface_mesh_shortest_path).
Eigen::VectorXd exact_geodesic_distances(const MatrixV& V, const MatrixF& F, int source);

}  // namespace isosym::test
