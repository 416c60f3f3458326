// SPDX-License-Identifier: MPL-2.0
// validate_mesh, extract_component, submesh_of_vertices on meshes built in code.
#include "io_test_helpers.hpp"
#include "isosym/mesh.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace isosym;
using isosym::iotest::expect_error;

namespace {

// The first rows of M followed by zero rows up to `rows` (conservativeResize's realloc path
// trips GCC 12's -Wuse-after-free inside Eigen when built with AVX alignment).
template <class Matrix>
Matrix grown(const Matrix& M, Eigen::Index rows) {
  Matrix out = Matrix::Zero(rows, M.cols());
  out.topRows(M.rows()) = M;
  return out;
}

// Unit square split into two triangles (CCW), plus `extra` copies shifted along x by 3, 6, ...
void squares(int copies, MatrixV& V, MatrixF& F) {
  V.resize(4 * copies, 3);
  F.resize(2 * copies, 3);
  for (int c = 0; c < copies; ++c) {
    const double dx = 3.0 * c;
    V.row(4 * c + 0) << dx, 0, 0;
    V.row(4 * c + 1) << dx + 1, 0, 0;
    V.row(4 * c + 2) << dx + 1, 1, 0;
    V.row(4 * c + 3) << dx, 1, 0;
    F.row(2 * c + 0) << 4 * c + 0, 4 * c + 1, 4 * c + 2;
    F.row(2 * c + 1) << 4 * c + 0, 4 * c + 2, 4 * c + 3;
  }
}

// Regular tetrahedron surface: closed, one component.
void tetrahedron(MatrixV& V, MatrixF& F) {
  V.resize(4, 3);
  V << 1, 1, 1, 1, -1, -1, -1, 1, -1, -1, -1, 1;
  F.resize(4, 3);
  F << 0, 1, 2, 0, 3, 1, 0, 2, 3, 1, 3, 2;
}

}  // namespace

TEST(ValidateMesh, AcceptsAValidMesh) {
  MatrixV V;
  MatrixF F;
  tetrahedron(V, F);
  const TriMesh m = validate_mesh(V, F, "tet");
  EXPECT_EQ(m.num_vertices(), 4);
  EXPECT_EQ(m.num_faces(), 4);
  EXPECT_EQ(m.num_components(), 1);
  EXPECT_EQ(m.euler_characteristic(), 2);
}

TEST(ValidateMesh, RejectsEmpty) {
  MatrixV V(0, 3);
  MatrixF F(0, 3);
  expect_error<InvalidInput>([&] { validate_mesh(V, F, "empty.off"); }, {"empty.off", "empty"});
  MatrixV V3;
  MatrixF F3;
  tetrahedron(V3, F3);
  expect_error<InvalidInput>([&] { validate_mesh(V3, MatrixF(0, 3), "nofaces.off"); },
                             {"nofaces.off", "0 faces"});
}

TEST(ValidateMesh, RejectsNonFiniteNamingTheVertex) {
  MatrixV V;
  MatrixF F;
  tetrahedron(V, F);
  V(2, 1) = std::numeric_limits<double>::quiet_NaN();
  expect_error<InvalidInput>([&] { validate_mesh(V, F, "nan.off"); },
                             {"nan.off", "non-finite", "NaN", "vertex 2"});
  V(2, 1) = -std::numeric_limits<double>::infinity();
  expect_error<InvalidInput>([&] { validate_mesh(V, F, "inf.off"); },
                             {"inf.off", "non-finite", "Inf", "vertex 2"});
}

TEST(ValidateMesh, RejectsIndexOutOfRangeAtBothEnds) {
  MatrixV V;
  MatrixF F;
  tetrahedron(V, F);
  F(3, 1) = 4;
  expect_error<InvalidInput>([&] { validate_mesh(V, F, "big.off"); },
                             {"big.off", "out of range", "face 3", "corner 1"});
  F(3, 1) = -1;
  expect_error<InvalidInput>([&] { validate_mesh(V, F, "neg.off"); },
                             {"neg.off", "out of range", "face 3"});
}

TEST(ValidateMesh, RejectsRepeatedVertex) {
  MatrixV V;
  MatrixF F;
  tetrahedron(V, F);
  F.row(1) << 0, 3, 0;
  expect_error<InvalidInput>([&] { validate_mesh(V, F, "rep.off"); },
                             {"rep.off", "repeats a vertex", "face 1"});
}

TEST(ValidateMesh, ZeroAreaFacesRejectedOrRemoved) {
  MatrixV V;
  MatrixF F;
  squares(1, V, F);
  // Two degenerate faces on a collinear point 4 = midpoint of edge 0-1.
  V = grown(V, 5);
  V.row(4) << 0.5, 0, 0;
  F = grown(F, 4);
  F.row(2) << 0, 4, 1;
  F.row(3) << 4, 1, 0;
  expect_error<InvalidInput>([&] { validate_mesh(V, F, "flat.off"); },
                             {"flat.off", "2 zero-area", "first: face 2"});
  ValidationOptions o;
  o.remove_degenerate = true;
  const TriMesh m = validate_mesh(V, F, "flat.off", o);
  EXPECT_EQ(m.num_faces(), 2);
  EXPECT_EQ(m.num_vertices(), 4);  // vertex 4 is no longer used: dropped
  EXPECT_NEAR(m.total_area(), 1.0, 1e-15);
}

TEST(ValidateMesh, AllZeroAreaIsRejectedEvenWhenRemoving) {
  MatrixV V(3, 3);
  V << 0, 0, 0, 1, 0, 0, 2, 0, 0;
  MatrixF F(1, 3);
  F << 0, 1, 2;
  expect_error<InvalidInput>([&] { validate_mesh(V, F, "line.off"); }, {"line.off", "zero-area"});
  ValidationOptions o;
  o.remove_degenerate = true;
  expect_error<InvalidInput>([&] { validate_mesh(V, F, "line.off", o); },
                             {"line.off", "zero area"});
}

TEST(ValidateMesh, RejectsNonManifoldEdge) {
  // Three triangles on edge (0, 1).
  MatrixV V(5, 3);
  V << 0, 0, 0, 1, 0, 0, 0.5, 1, 0, 0.5, -1, 0, 0.5, 0, 1;
  MatrixF F(3, 3);
  F << 0, 1, 2, 1, 0, 3, 0, 1, 4;
  expect_error<InvalidInput>([&] { validate_mesh(V, F, "fin.off"); },
                             {"fin.off", "non-manifold edge", "(0, 1)", "3 faces"});
}

TEST(ValidateMesh, ComponentsRejectedUnlessAskedFor) {
  MatrixV V;
  MatrixF F;
  squares(2, V, F);
  // Make the second square bigger (two more triangles) so "largest" is well defined.
  V = grown(V, 10);
  V.row(8) << 7, 0, 0;
  V.row(9) << 7, 1, 0;
  F = grown(F, 6);
  F.row(4) << 5, 8, 9;
  F.row(5) << 5, 9, 6;
  expect_error<InvalidInput>([&] { validate_mesh(V, F, "two.off"); },
                             {"two.off", "2 connected components"});

  ValidationOptions largest;
  largest.largest_component = true;
  std::vector<int> old;
  const TriMesh m = validate_mesh(V, F, "two.off", largest);
  EXPECT_EQ(m.num_vertices(), 6);
  EXPECT_EQ(m.num_faces(), 4);
  EXPECT_EQ(m.num_components(), 1);
  EXPECT_NEAR(m.total_area(), 4.0, 1e-12);  // square 1 plus 3 x 1 rectangle
  EXPECT_GE(m.V().col(0).minCoeff(), 3.0);  // the shifted (bigger) copy

  ValidationOptions allow;
  allow.allow_components = true;
  const TriMesh both = validate_mesh(V, F, "two.off", allow);
  EXPECT_EQ(both.num_vertices(), 10);
  EXPECT_EQ(both.num_components(), 2);
}

TEST(ValidateMesh, IsolatedVerticesAreDroppedSilently) {
  MatrixV V;
  MatrixF F;
  tetrahedron(V, F);
  // Insert an unreferenced vertex at index 0: every index shifts by one.
  MatrixV V2(5, 3);
  V2.row(0) << 9, 9, 9;
  V2.bottomRows(4) = V;
  MatrixF F2 = F.array() + 1;
  const TriMesh m = validate_mesh(V2, F2, "iso.off");
  EXPECT_EQ(m.num_vertices(), 4);
  EXPECT_EQ(m.num_components(), 1);
  EXPECT_EQ(m.V(), V);
  EXPECT_EQ(m.F(), F);
}

TEST(ValidateMesh, DegenerateThresholdIsScaleFree) {
  MatrixV V;
  MatrixF F;
  tetrahedron(V, F);
  for (double scale : {1e-6, 1.0, 1e6}) {
    const TriMesh m = validate_mesh(V * scale, F, "scaled");
    EXPECT_EQ(m.num_faces(), 4) << scale;
  }
}

TEST(ValidateSubmesh, ExtractComponentMapsIndices) {
  MatrixV V;
  MatrixF F;
  squares(3, V, F);
  const TriMesh all(V, F);
  ASSERT_EQ(all.num_components(), 3);
  for (int label = 0; label < 3; ++label) {
    std::vector<int> old;
    const TriMesh c = extract_component(all, label, &old);
    ASSERT_EQ(c.num_vertices(), 4);
    ASSERT_EQ(old.size(), 4u);
    EXPECT_EQ(c.num_faces(), 2);
    for (int v = 0; v < 4; ++v) {
      EXPECT_EQ(c.V().row(v), V.row(old[v]));
      EXPECT_EQ(all.component_labels()[old[v]], label);
    }
  }
  expect_error<InvalidInput>([&] { extract_component(all, 3); }, {"component 3"});
}

TEST(ValidateSubmesh, SubmeshOfVerticesKeepsFacesInside) {
  MatrixV V;
  MatrixF F;
  tetrahedron(V, F);
  const TriMesh m(V, F);
  std::vector<char> keep = {1, 1, 1, 0};  // only face (0,1,2) survives
  std::vector<int> old;
  const TriMesh s = submesh_of_vertices(m, keep, &old);
  EXPECT_EQ(s.num_faces(), 1);
  EXPECT_EQ(s.num_vertices(), 3);
  EXPECT_EQ(old, (std::vector<int>{0, 1, 2}));
  keep = {1, 0, 0, 1};  // no face: vertices 0 and 3 are unused and dropped too
  const TriMesh none = submesh_of_vertices(m, keep, &old);
  EXPECT_EQ(none.num_faces(), 0);
  EXPECT_EQ(none.num_vertices(), 0);
  expect_error<InvalidInput>([&] { submesh_of_vertices(m, std::vector<char>(3, 1)); },
                             {"3 entries"});
}

TEST(ValidateTriMesh, FacesWithoutVerticesThrow) {
  MatrixF F(1, 3);
  F << 0, 1, 2;
  expect_error<InvalidInput>([&] { TriMesh(MatrixV(0, 3), F); }, {"out of range"});
}
