// SPDX-License-Identifier: MPL-2.0
// Mesh writers (OFF, PLY, OBJ). Our own small writers rather than CGAL's: we need exact
// control over the header (colour and quality properties), the number format and atomicity.
#include "io/file_util.hpp"
#include "isosym/io.hpp"

#include <bit>
#include <cstdint>
#include <cstring>
#include <ostream>
#include <string>

namespace isosym {
namespace {

using io_detail::format_double;
using io_detail::format_float;

void check_mesh_arrays(const std::string& path, const MatrixV& V, const MatrixF& F,
                       const MeshAttributes& attributes) {
  const auto n = V.rows();
  if (F.rows() > 0 && (F.minCoeff() < 0 || F.maxCoeff() >= n))
    throw InvalidInput(path + ": face index out of range [0, " + std::to_string(n) +
                       ") in the mesh to write");
  if (attributes.colors.rows() != 0 && attributes.colors.rows() != n)
    throw InvalidInput(path + ": " + std::to_string(attributes.colors.rows()) + " colours for " +
                       std::to_string(n) + " vertices");
  if (attributes.quality.size() != 0 && attributes.quality.size() != n)
    throw InvalidInput(path + ": " + std::to_string(attributes.quality.size()) +
                       " quality values for " + std::to_string(n) + " vertices");
}

// Colours as `COFF` vertex lines "x y z r g b a" (0-255); OFF has no quality field.
void write_off(std::ostream& out, const MatrixV& V, const MatrixF& F, const MeshAttributes& a) {
  const bool colors = a.colors.rows() > 0;
  out << (colors ? "COFF\n" : "OFF\n") << V.rows() << ' ' << F.rows() << " 0\n";
  for (Eigen::Index v = 0; v < V.rows(); ++v) {
    out << format_double(V(v, 0)) << ' ' << format_double(V(v, 1)) << ' ' << format_double(V(v, 2));
    if (colors)
      out << ' ' << int(a.colors(v, 0)) << ' ' << int(a.colors(v, 1)) << ' ' << int(a.colors(v, 2))
          << " 255";
    out << '\n';
  }
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    out << "3 " << F(f, 0) << ' ' << F(f, 1) << ' ' << F(f, 2) << '\n';
}

// OBJ carries geometry only (its colour extensions are not standard).
void write_obj(std::ostream& out, const MatrixV& V, const MatrixF& F) {
  out << "# written by isosym\n";
  for (Eigen::Index v = 0; v < V.rows(); ++v)
    out << "v " << format_double(V(v, 0)) << ' ' << format_double(V(v, 1)) << ' '
        << format_double(V(v, 2)) << '\n';
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    out << "f " << F(f, 0) + 1 << ' ' << F(f, 1) + 1 << ' ' << F(f, 2) + 1 << '\n';
}

template <typename T>
void put_le(std::ostream& out, T value) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  if constexpr (std::endian::native == std::endian::big)
    for (size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(bytes[i], bytes[sizeof(T) - 1 - i]);
  out.write(bytes, sizeof(T));
}

// Coordinates as `float`: what viewers (MeshLab, three.js) expect for result meshes; this
// rounds V to float precision.
void write_ply(std::ostream& out, const MatrixV& V, const MatrixF& F, const MeshAttributes& a,
               bool ascii) {
  const bool colors = a.colors.rows() > 0, quality = a.quality.size() > 0;
  out << "ply\nformat " << (ascii ? "ascii" : "binary_little_endian") << " 1.0\n"
      << "comment written by isosym\n"
      << "element vertex " << V.rows() << "\n"
      << "property float x\nproperty float y\nproperty float z\n";
  if (colors) out << "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  if (quality) out << "property float quality\n";
  out << "element face " << F.rows() << "\n"
      << "property list uchar int vertex_indices\nend_header\n";
  if (ascii) {
    for (Eigen::Index v = 0; v < V.rows(); ++v) {
      for (int c = 0; c < 3; ++c)
        out << (c ? " " : "") << format_float(static_cast<float>(V(v, c)));
      if (colors)
        out << ' ' << int(a.colors(v, 0)) << ' ' << int(a.colors(v, 1)) << ' '
            << int(a.colors(v, 2));
      if (quality) out << ' ' << format_float(static_cast<float>(a.quality[v]));
      out << '\n';
    }
    for (Eigen::Index f = 0; f < F.rows(); ++f)
      out << "3 " << F(f, 0) << ' ' << F(f, 1) << ' ' << F(f, 2) << '\n';
  } else {
    for (Eigen::Index v = 0; v < V.rows(); ++v) {
      for (int c = 0; c < 3; ++c) put_le(out, static_cast<float>(V(v, c)));
      if (colors)
        for (int c = 0; c < 3; ++c) put_le(out, a.colors(v, c));
      if (quality) put_le(out, static_cast<float>(a.quality[v]));
    }
    for (Eigen::Index f = 0; f < F.rows(); ++f) {
      put_le(out, static_cast<std::uint8_t>(3));
      for (int k = 0; k < 3; ++k) put_le(out, static_cast<std::int32_t>(F(f, k)));
    }
  }
}

}  // namespace

void write_mesh(const std::string& path, const MatrixV& V, const MatrixF& F,
                const MeshAttributes& attributes, bool ascii) {
  const std::string ext = io_detail::lower_extension(path);
  if (ext != ".off" && ext != ".ply" && ext != ".obj")
    throw InvalidInput(path + ": unknown mesh format '" + ext +
                       "' for writing (supported: .off, .ply, .obj)");
  check_mesh_arrays(path, V, F, attributes);
  io_detail::write_atomically(path, [&](std::ostream& out) {
    if (ext == ".off")
      write_off(out, V, F, attributes);
    else if (ext == ".ply")
      write_ply(out, V, F, attributes, ascii);
    else
      write_obj(out, V, F);
  });
}

void write_text_file(const std::string& path, const std::string& text) {
  io_detail::write_atomically(path, [&](std::ostream& out) { out << text; });
}

void write_polyline_obj(const std::string& path, const MatrixV& points,
                        const std::vector<std::array<int, 2>>& segments) {
  io_detail::write_atomically(path, [&](std::ostream& out) {
    for (Eigen::Index p = 0; p < points.rows(); ++p)
      out << "v " << format_double(points(p, 0)) << ' ' << format_double(points(p, 1)) << ' '
          << format_double(points(p, 2)) << '\n';
    for (const auto& s : segments) out << "l " << s[0] + 1 << ' ' << s[1] + 1 << '\n';
  });
}

}  // namespace isosym
