// SPDX-License-Identifier: MPL-2.0
// Triangle mesh value with cached connectivity and geometry; validation and components.
#pragma once

#include "isosym/common.hpp"

#include <Eigen/Core>

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace isosym {

/// An immutable triangle mesh: (V, F) plus the derived data every stage needs, computed once
/// in the constructor (so it is safe to share read-only between threads).
///
/// \pre F indexes V (0 <= F(i,j) < #V), every edge has at most two faces (edge-manifold).
/// \throws InvalidInput when an index is out of range, a face repeats a vertex, or an edge is
///   shared by more than two faces.
class TriMesh {
 public:
  TriMesh() = default;
  TriMesh(MatrixV V, MatrixF F);

  const MatrixV& V() const { return V_; }
  const MatrixF& F() const { return F_; }
  int num_vertices() const { return static_cast<int>(V_.rows()); }
  int num_faces() const { return static_cast<int>(F_.rows()); }
  int num_edges() const { return static_cast<int>(edges_.size()); }

  /// Area of each face.
  const Eigen::VectorXd& face_areas() const { return face_areas_; }
  /// Barycentric vertex areas (a third of every incident face), summing to total_area().
  const Eigen::VectorXd& vertex_areas() const { return vertex_areas_; }
  double total_area() const { return total_area_; }

  /// Unique undirected edges (i < j) and their lengths.
  const std::vector<std::array<int, 2>>& edges() const { return edges_; }
  const Eigen::VectorXd& edge_lengths() const { return edge_lengths_; }
  /// Number of faces on each edge (1 = boundary, 2 = interior).
  const std::vector<int>& edge_face_count() const { return edge_face_count_; }

  /// Face across the edge opposite corner k of face f (edge F(f,k+1)-F(f,k+2)), or -1 on a
  /// boundary.
  int face_neighbor(int f, int k) const { return face_neighbors_[3 * f + k]; }
  /// Edge index of the edge opposite corner k of face f.
  int face_edge(int f, int k) const { return face_edges_[3 * f + k]; }

  /// Faces incident to vertex v: vertex_faces()[vf_offsets()[v] .. vf_offsets()[v+1]).
  const std::vector<int>& vf_offsets() const { return vf_offsets_; }
  const std::vector<int>& vertex_faces() const { return vertex_faces_; }
  /// Vertices adjacent to vertex v (CSR like vertex_faces), with the edge index of each.
  const std::vector<int>& vv_offsets() const { return vv_offsets_; }
  const std::vector<int>& vertex_neighbors() const { return vertex_neighbors_; }
  const std::vector<int>& vertex_neighbor_edges() const { return vertex_neighbor_edges_; }

  /// Connected-component label of each vertex (0-based, by decreasing size) and their count.
  const std::vector<int>& component_labels() const { return component_labels_; }
  int num_components() const { return num_components_; }
  /// Closed boundary loops as vertex cycles.
  std::vector<std::vector<int>> boundary_loops() const;
  /// Euler characteristic V - E + F.
  int euler_characteristic() const { return num_vertices() - num_edges() + num_faces(); }
  /// Length of the bounding-box diagonal.
  double bounding_box_diagonal() const;

 private:
  MatrixV V_;
  MatrixF F_;
  Eigen::VectorXd face_areas_, vertex_areas_, edge_lengths_;
  double total_area_ = 0;
  std::vector<std::array<int, 2>> edges_;
  std::vector<int> edge_face_count_, face_neighbors_, face_edges_;
  std::vector<int> vf_offsets_, vertex_faces_;
  std::vector<int> vv_offsets_, vertex_neighbors_, vertex_neighbor_edges_;
  std::vector<int> component_labels_;
  int num_components_ = 0;
};

/// What to do with fixable defects while validating.
struct ValidationOptions {
  bool largest_component = false;  ///< keep only the largest connected component
  bool allow_components = false;   ///< accept several components (e.g. for `info`)
  bool remove_degenerate = false;  ///< drop zero-area faces instead of rejecting them
  double degenerate_area = 1e-14;  ///< area below this times the mean face area is degenerate
};

/// Checks (V, F) per SPEC §0 and returns the cleaned mesh: finite coordinates, indices in range,
/// no degenerate faces, edge-manifold, one component unless allowed or reduced to the largest.
/// Unreferenced vertices are removed (indices remapped) only when a component is dropped.
/// \param[in] name  file name used in messages ("<name>: <what is wrong>, <where>")
/// \throws InvalidInput with one line naming `name`, the fault and where it is.
TriMesh validate_mesh(const MatrixV& V, const MatrixF& F, const std::string& name,
                      const ValidationOptions& options = {});

/// Keeps the faces of component `label` of mesh and drops unused vertices.
/// \param[out] old_index  for each new vertex, its index in the input (may be null)
TriMesh extract_component(const TriMesh& mesh, int label, std::vector<int>* old_index = nullptr);

/// Keeps the faces whose three vertices all have keep[v] true, drops unused vertices.
TriMesh submesh_of_vertices(const TriMesh& mesh, const std::vector<char>& keep,
                            std::vector<int>* old_index = nullptr);

/// Unit vertex normals, each the area-weighted mean of its faces' normals (#V by 3).
Eigen::MatrixXd area_weighted_vertex_normals(const TriMesh& mesh);

/// Splits every triangle into four at its edge midpoints (the surface is unchanged, so exact
/// geodesics are too; used for refinement studies and benchmarks).
void subdivide_midpoint(MatrixV& V, MatrixF& F);
/// Loop subdivision (CGAL), one level: every triangle split into four and the surface smoothed,
/// so unlike subdivide_midpoint a simplification cannot simply undo it (a stand-in for a finer
/// scan of the same shape). The original vertices keep their indices, moved by the smoothing.
/// \throws InvalidInput on a face CGAL cannot add (non-manifold).
void subdivide_loop(MatrixV& V, MatrixF& F);
/// Which edge goes first in simplify_mesh.
enum class CollapseCost {
  kShape,       ///< Lindstrom-Turk: the least change of shape (flat parts keep few, large faces)
  kEdgeLength,  ///< the shortest edge, placed by Lindstrom-Turk with bounded normal change: even edges
};
/// Simplifies by edge collapse (CGAL) to about `target_vertices` vertices; a mesh already that
/// small is returned as it is. The topology (genus, boundary loops) is kept.
/// \throws InvalidInput on a target below 4 or a face CGAL cannot add (non-manifold).
TriMesh simplify_mesh(const TriMesh& mesh, int target_vertices, CollapseCost cost = CollapseCost::kShape);
/// The simplified copy a large mesh is worked on (MethodOptions::simplify_above):
/// simplify_mesh(mesh, target_vertices) when the mesh has more than `above` vertices (above > 0).
/// Empty when it has not, or when no faithful copy can be made (CGAL refuses a face, or the
/// copy has another number of components); `why` then says which, and the caller works at full
/// resolution.
std::optional<TriMesh> simplified_copy(const TriMesh& mesh, int above, int target_vertices,
                                       std::string* why = nullptr, CollapseCost cost = CollapseCost::kShape);
/// The subdivided copy a coarse mesh is worked on (MethodOptions::subdivide_below): the mesh
/// with its faces split in four (subdivide_midpoint) until it has at least `below` vertices,
/// when it has fewer (below > 0). The same surface, its vertices first. Empty when it has not,
/// or when it has no face to split.
std::optional<TriMesh> subdivided_copy(const TriMesh& mesh, int below);

}  // namespace isosym
