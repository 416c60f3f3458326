// SPDX-License-Identifier: MPL-2.0
// Input validation per SPEC §0 and sub-mesh extraction.
#include "isosym/mesh.hpp"

#include <Eigen/Geometry>

#include <cmath>
#include <string>
#include <vector>

namespace isosym {
namespace {

std::string non_finite_name(double x) {
  return std::isnan(x) ? "NaN" : x > 0 ? "+Inf" : "-Inf";
}

// Rebuilds a mesh from the faces `face_kept` selects, keeping only vertices those faces use.
TriMesh rebuild(const MatrixV& V, const MatrixF& F, const std::vector<char>& face_kept,
                std::vector<int>* old_index) {
  const int n = static_cast<int>(V.rows());
  std::vector<int> new_index(n, -1);
  int kept_faces = 0;
  for (int f = 0; f < F.rows(); ++f)
    if (face_kept[f]) {
      ++kept_faces;
      for (int k = 0; k < 3; ++k) new_index[F(f, k)] = 0;
    }
  std::vector<int> old;
  for (int v = 0; v < n; ++v)
    if (new_index[v] == 0) {
      new_index[v] = static_cast<int>(old.size());
      old.push_back(v);
    }
  MatrixV V2(old.size(), 3);
  for (size_t i = 0; i < old.size(); ++i) V2.row(i) = V.row(old[i]);
  MatrixF F2(kept_faces, 3);
  for (int f = 0, r = 0; f < F.rows(); ++f)
    if (face_kept[f]) {
      for (int k = 0; k < 3; ++k) F2(r, k) = new_index[F(f, k)];
      ++r;
    }
  if (old_index) *old_index = std::move(old);
  return TriMesh(std::move(V2), std::move(F2));
}

}  // namespace

// Unreferenced (isolated) vertices are always dropped, silently: they carry no surface, and
// leaving them would count each one as a connected component. This renumbers the vertices
// after them; callers that index into the file's vertices need a file without such vertices.
TriMesh validate_mesh(const MatrixV& V, const MatrixF& F, const std::string& name,
                      const ValidationOptions& options) {
  const int n = static_cast<int>(V.rows());
  const int m = static_cast<int>(F.rows());
  if (n == 0 || m == 0)
    throw InvalidInput(name + ": empty mesh (" + std::to_string(n) + " vertices, " +
                       std::to_string(m) + " faces)");

  for (int v = 0; v < n; ++v)
    for (int c = 0; c < 3; ++c)
      if (!std::isfinite(V(v, c)))
        throw InvalidInput(name + ": non-finite coordinate " + non_finite_name(V(v, c)) + " (vertex " +
                           std::to_string(v) + ", " + "xyz"[c] + ")");

  for (int f = 0; f < m; ++f)
    for (int k = 0; k < 3; ++k)
      if (F(f, k) < 0 || F(f, k) >= n)
        throw InvalidInput(name + ": face index " + std::to_string(F(f, k)) + " out of range [0, " +
                           std::to_string(n) + ") (face " + std::to_string(f) + ", corner " +
                           std::to_string(k) + ")");

  for (int f = 0; f < m; ++f)
    if (F(f, 0) == F(f, 1) || F(f, 1) == F(f, 2) || F(f, 0) == F(f, 2))
      throw InvalidInput(name + ": face repeats a vertex (face " + std::to_string(f) + ": " +
                         std::to_string(F(f, 0)) + " " + std::to_string(F(f, 1)) + " " +
                         std::to_string(F(f, 2)) + ")");

  // Degenerate faces: area relative to the mean, so the test does not depend on units.
  std::vector<double> area(m);
  double mean_area = 0;
  for (int f = 0; f < m; ++f) {
    const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    area[f] = 0.5 * (b - a).cross(c - a).norm();
    if (!std::isfinite(area[f]))
      throw InvalidInput(name + ": coordinates too large, face area overflows (face " +
                         std::to_string(f) + ")");
    mean_area += area[f] / m;
  }
  const double threshold = options.degenerate_area * mean_area;
  std::vector<char> face_kept(m, 1);
  int degenerate = 0, first_degenerate = -1;
  for (int f = 0; f < m; ++f)
    if (area[f] <= threshold) {  // <= so an all-zero-area mesh (mean 0) is caught too
      face_kept[f] = 0;
      if (degenerate++ == 0) first_degenerate = f;
    }
  if (degenerate > 0 && !options.remove_degenerate)
    throw InvalidInput(name + ": " + std::to_string(degenerate) + " zero-area (degenerate) face" +
                       (degenerate > 1 ? "s" : "") + " (first: face " +
                       std::to_string(first_degenerate) + ")");
  if (degenerate == m)
    throw InvalidInput(name + ": all " + std::to_string(m) + " faces have zero area");

  // Build on the file's vertex numbering so messages (non-manifold edge) name file indices.
  MatrixF F_kept(m - degenerate, 3);
  for (int f = 0, r = 0; f < m; ++f)
    if (face_kept[f]) F_kept.row(r++) = F.row(f);
  TriMesh mesh;
  try {
    mesh = TriMesh(V, F_kept);
  } catch (const InvalidInput& e) {
    throw InvalidInput(name + ": " + e.what());
  }

  // Components among referenced vertices; labels are sorted by size, so isolated vertices
  // (size 1) never outrank a face-carrying component.
  const auto& labels = mesh.component_labels();
  std::vector<char> referenced(n, 0), label_has_face(mesh.num_components(), 0);
  for (int f = 0; f < mesh.num_faces(); ++f)
    for (int k = 0; k < 3; ++k) referenced[mesh.F()(f, k)] = 1;
  std::vector<int> component_size(mesh.num_components(), 0);
  bool has_isolated = false;
  for (int v = 0; v < n; ++v) {
    if (referenced[v]) {
      label_has_face[labels[v]] = 1;
      ++component_size[labels[v]];
    } else {
      has_isolated = true;
    }
  }
  int components = 0;
  for (char c : label_has_face) components += c;

  if (components > 1 && !options.allow_components && !options.largest_component) {
    std::string sizes;
    for (int l = 0, shown = 0; l < mesh.num_components() && shown < 3; ++l)
      if (label_has_face[l]) sizes += (shown++ ? ", " : "") + std::to_string(component_size[l]);
    throw InvalidInput(name + ": " + std::to_string(components) +
                       " connected components, expected 1 (vertex counts " + sizes +
                       (components > 3 ? ", ..." : "") +
                       "; --largest-component keeps the largest, as ValidationOptions::largest_component does)");
  }
  if (components > 1 && options.largest_component) return extract_component(mesh, 0);
  if (has_isolated) {
    std::vector<char> all(mesh.num_faces(), 1);
    return rebuild(mesh.V(), mesh.F(), all, nullptr);
  }
  return mesh;
}

TriMesh extract_component(const TriMesh& mesh, int label, std::vector<int>* old_index) {
  if (label < 0 || label >= mesh.num_components())
    throw InvalidInput("extract_component: component " + std::to_string(label) +
                       " out of range [0, " + std::to_string(mesh.num_components()) + ")");
  const auto& labels = mesh.component_labels();
  std::vector<char> keep(mesh.num_vertices());
  for (int v = 0; v < mesh.num_vertices(); ++v) keep[v] = labels[v] == label;
  return submesh_of_vertices(mesh, keep, old_index);
}

TriMesh submesh_of_vertices(const TriMesh& mesh, const std::vector<char>& keep,
                            std::vector<int>* old_index) {
  if (static_cast<int>(keep.size()) != mesh.num_vertices())
    throw InvalidInput("submesh_of_vertices: keep has " + std::to_string(keep.size()) +
                       " entries for " + std::to_string(mesh.num_vertices()) + " vertices");
  const MatrixF& F = mesh.F();
  std::vector<char> face_kept(mesh.num_faces());
  for (int f = 0; f < mesh.num_faces(); ++f)
    face_kept[f] = keep[F(f, 0)] && keep[F(f, 1)] && keep[F(f, 2)];
  return rebuild(mesh.V(), F, face_kept, old_index);
}

}  // namespace isosym
