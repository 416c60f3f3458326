// SPDX-License-Identifier: MPL-2.0
// Mesh and result file input/output. Parsing goes through CGAL's readers; writing is atomic
// (a temporary file renamed into place), so a failed run leaves no half-written output.
#pragma once

#include "isosym/common.hpp"
#include "isosym/mesh.hpp"

#include <Eigen/Core>

#include <array>
#include <string>
#include <vector>

namespace isosym {

/// Raw polygon soup as read from a file, before validation.
struct PolygonSoup {
  MatrixV V;
  std::vector<std::vector<int>> polygons;
};

/// Reads OFF, PLY (ascii, binary little/big endian), OBJ or STL (ascii, binary) by extension.
/// \throws IOError when the file cannot be opened; InvalidInput when it is empty, truncated,
///   of an unknown format or unparsable (message starts with the path).
PolygonSoup read_polygon_soup(const std::string& path);

struct ReadMeshOptions {
  bool triangulate = false;  ///< fan-triangulate polygons with more than 3 corners
  /// Merge vertices at exactly the same position (a mesh exported as separate triangles, as
  /// STL and some OBJ writers do) and drop the faces this leaves with a repeated corner. The
  /// vertices keep the order of their first appearance. STL files are always merged (CGAL's reader).
  bool weld = false;
  ValidationOptions validation;
};

/// Reads a mesh file and validates it (SPEC §0). Planar outlines (.txt of `x y` lines, .svg with
/// a <polygon> or straight-segment <path>) are triangulated with `triangulate_outline`.
/// \throws InvalidInput / IOError with one line naming the file and the fault.
TriMesh read_mesh(const std::string& path, const ReadMeshOptions& options = {});

/// Options for meshing a planar outline (paper Fig. 11).
struct OutlineMeshOptions {
  double size_bound = 0.02;  ///< maximal edge length, relative to the outline's diameter
  double shape_bound = 0.125;  ///< CGAL's Delaunay_mesh_size_criteria_2 B (0.125 = 20.6°)
};

/// Constrained Delaunay meshing (CGAL Mesh_2) of a closed simple polygon, z = 0.
/// \throws InvalidInput when the polygon is open, has < 3 vertices or self-intersects.
TriMesh triangulate_outline(const std::vector<Eigen::Vector2d>& outline, const std::string& name,
                            const OutlineMeshOptions& options = {});
/// Reads an outline from a text file of `x y` lines or an SVG <polygon>/<path>.
std::vector<Eigen::Vector2d> read_outline(const std::string& path);

/// Per-vertex attributes to write with a mesh.
struct MeshAttributes {
  Eigen::Matrix<unsigned char, Eigen::Dynamic, 3, Eigen::RowMajor> colors;  ///< empty or #V×3
  Eigen::VectorXd quality;  ///< empty or #V (PLY `float quality`)
};

/// Writes OFF, PLY (binary little-endian unless `ascii`) or OBJ by extension, atomically.
/// PLY carries `uchar red/green/blue` and `float quality` when given; OFF carries colours.
/// \throws IOError (with the path) when the file cannot be written.
void write_mesh(const std::string& path, const MatrixV& V, const MatrixF& F,
                const MeshAttributes& attributes = {}, bool ascii = false);

/// Writes `text` to `path` atomically (temporary file in the same folder, then rename).
void write_text_file(const std::string& path, const std::string& text);

/// Writes a polyline as OBJ (`v` lines, then `l a b` per segment, 1-based), atomically: e.g.
/// a reflection's fixed curve (FixedCurve). \throws IOError when the file cannot be written.
void write_polyline_obj(const std::string& path, const MatrixV& points,
                        const std::vector<std::array<int, 2>>& segments);

struct Polyline {
  MatrixV points;
  std::vector<std::array<int, 2>> segments;  ///< 0-based pairs into points
};
/// Reads the `v` and `l` lines of an OBJ polyline (an `l` with k points gives k - 1 segments;
/// other lines are skipped). \throws InvalidInput naming the file and line on a malformed
/// number or an index out of range; IOError when it cannot be read.
Polyline read_polyline_obj(const std::string& path);

/// Writes a float32 matrix as a NumPy .npy file (C order), atomically.
void write_npy(const std::string& path, const MatrixXfR& matrix);
/// Reads a float32 / float64 2-D .npy (C order) into a float matrix.
MatrixXfR read_npy(const std::string& path);

/// Reads whitespace-separated integers (e.g. .vts files, index lists); subtracts `index_base`.
/// \throws InvalidInput naming the file and line on anything that is not an integer.
std::vector<int> read_index_file(const std::string& path, int index_base = 0);
/// Writes one integer per line (adding `index_base`), atomically.
void write_index_file(const std::string& path, const std::vector<int>& values, int index_base = 0);
/// Writes one value per line with enough digits to round-trip floats, atomically.
void write_value_file(const std::string& path, const Eigen::VectorXd& values);

}  // namespace isosym
