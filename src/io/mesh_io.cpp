// SPDX-License-Identifier: MPL-2.0
// Mesh reading: OFF / PLY / OBJ through CGAL's readers, wrapped so that malformed files fail
// with one clear line instead of a crash, a hang or a silently wrong mesh.
//
// CGAL's readers trust the file in several places: sizes from a header, a face record or a PLY
// list are allocated before anything checks them; a PLY `property` before any `element`, or
// integer coordinates, dereference null; after a failed read a PLY list length is uninitialised
// memory; short COFF lines are indexed past their end. So before calling CGAL we read the
// header ourselves (only to learn the declared counts and layout), walk the PLY data along that
// layout, and reject what CGAL would mishandle; afterwards we compare what CGAL read with what
// the header declared. CGAL still does all the parsing.
#include "io/file_util.hpp"
#include "isosym/io.hpp"

#include <CGAL/IO/OBJ.h>
#include <CGAL/IO/OFF.h>
#include <CGAL/IO/OFF/File_header_OFF.h>
#include <CGAL/IO/PLY.h>
#include <CGAL/IO/STL.h>
#include <CGAL/Simple_cartesian.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <numeric>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace isosym {
namespace {

using io_detail::printable;

// CGAL 5.5's readers need a CGAL point type (std::array has no Kernel_traits / operator>>).
using Point = CGAL::Simple_cartesian<double>::Point_3;

// CGAL resizes a polygon to the corner count of a face record before reading the corners, so
// a corrupt count (say 10^9) would allocate gigabytes. A polygon type whose resize() refuses
// counts the file could not possibly hold turns that into an error. The cap is per thread
// because CGAL default-constructs the polygons itself.
thread_local std::size_t t_corner_cap = 0;
struct CornerCapExceeded {
  std::size_t corners;
};
struct CappedPolygon : std::vector<std::size_t> {
  void resize(std::size_t n) {
    if (n > t_corner_cap) throw CornerCapExceeded{n};
    std::vector<std::size_t>::resize(n);
  }
};

InvalidInput invalid(const std::string& path, const std::string& what) {
  return InvalidInput(path + ": " + what);
}

std::string trim(const std::string& s) {
  size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return s.substr(b, e - b);
}

bool parse_count(const std::string& s, std::uint64_t& out) {
  if (s.empty() || s.size() > 19) return false;
  out = 0;
  for (char c : s) {
    if (c < '0' || c > '9') return false;
    out = out * 10 + static_cast<std::uint64_t>(c - '0');
  }
  return true;
}

// What the header of the file promises.
struct Declared {
  std::uint64_t vertices = 0, faces = 0;
  bool binary = false;
  std::uint64_t data_offset = 0;  // bytes before the first vertex record
  bool off_extras = false;        // OFF: the C, N or ST prefix (colours, normals, textures)
};

// ---------------------------------------------------------------------------------------------
// OFF: the header is read by CGAL's own File_header_OFF, so both passes agree on it.

// Position just past the OFF keyword (after leading blanks and '#' comment lines).
size_t skip_blanks_and_comments(const std::string& data, size_t i) {
  while (i < data.size()) {
    if (std::isspace(static_cast<unsigned char>(data[i]))) {
      ++i;
    } else if (data[i] == '#') {
      while (i < data.size() && data[i] != '\n') ++i;
    } else {
      break;
    }
  }
  return i;
}

// File_header_OFF computes 2 * edges and (V + F + 10) * 2.1 in int, which overflows (undefined
// behaviour) for counts near 2^31. No file we can mesh has more than 2^28 of anything, so
// counts beyond that are rejected before CGAL sees them.
void check_off_counts(const std::string& data, const std::string& path) {
  constexpr long long kMaxCount = 1LL << 28;
  size_t i = skip_blanks_and_comments(data, 0);
  while (i < data.size() && std::isalnum(static_cast<unsigned char>(data[i]))) ++i;
  i = skip_blanks_and_comments(data, i);
  auto too_large = [&](long long v) {
    return invalid(path,
                   "OFF header count " + std::to_string(v) + " out of range (corrupt header)");
  };
  if (data.compare(i, 6, "BINARY") == 0) {
    i = data.find('\n', i);
    if (i == std::string::npos) return;
    ++i;
    for (int k = 0; k < 4 && i + 4 <= data.size(); ++k, i += 4) {
      const auto* b = reinterpret_cast<const unsigned char*>(data.data() + i);
      const auto v =
          static_cast<std::int32_t>((std::uint32_t(b[0]) << 24) | (std::uint32_t(b[1]) << 16) |
                                    (std::uint32_t(b[2]) << 8) | std::uint32_t(b[3]));
      if (v > kMaxCount || v < -kMaxCount) throw too_large(v);
    }
    return;
  }
  for (int k = 0; k < 3; ++k) {  // V F E
    while (i < data.size() && std::isspace(static_cast<unsigned char>(data[i]))) ++i;
    size_t j = i;
    if (j < data.size() && (data[j] == '-' || data[j] == '+')) ++j;
    const size_t digits = j;
    while (j < data.size() && std::isdigit(static_cast<unsigned char>(data[j]))) ++j;
    if (j == digits) return;  // not a count: CGAL rejects it
    if (j - digits > 12) throw invalid(path, "OFF header count out of range (corrupt header)");
    const long long v = std::stoll(data.substr(i, j - i));
    if (v > kMaxCount || v < -kMaxCount) throw too_large(v);
    i = j;
  }
}

Declared pre_read_off(std::istream& in, const std::string& path, std::uintmax_t file_size) {
  CGAL::File_header_OFF header(false);
  in >> header;
  if (!in) throw invalid(path, "not an OFF file (bad or missing OFF header)");
  if (header.skel()) throw invalid(path, "SKEL files are not meshes (need OFF)");
  if (header.n_dimensional()) throw invalid(path, "nOFF (n-dimensional OFF) is not supported");
  Declared d;
  d.vertices = header.size_of_vertices();
  d.faces = header.size_of_facets();
  d.binary = header.binary();
  d.off_extras = header.has_colors() || header.has_normals() || header.has_textures();
  const auto pos = in.tellg();
  d.data_offset = pos < 0 ? file_size : static_cast<std::uint64_t>(pos);
  const std::uint64_t remaining = file_size - std::min<std::uint64_t>(file_size, d.data_offset);
  // Smallest possible records: ascii "0 0 0\n" and "0\n"; binary 3 floats and one int32.
  const long double vb = d.binary ? (header.is_homogeneous() ? 16 : 12) : 6;
  const long double fb = d.binary ? 4 : 2;
  const long double need =
      vb * static_cast<long double>(d.vertices) + fb * static_cast<long double>(d.faces) - 1;
  if (d.vertices > static_cast<std::uint64_t>(std::numeric_limits<int>::max()) ||
      need > static_cast<long double>(remaining))
    throw invalid(path, "header declares " + std::to_string(d.vertices) + " vertices and " +
                            std::to_string(d.faces) + " faces but only " +
                            std::to_string(remaining) +
                            " bytes of data follow (truncated file or corrupt header)");
  return d;
}

// CGAL's ascii OFF colour, normal and texture branches index past the values a line holds when
// the line is short, and use a colour-map index unchecked. We do not need those attributes, so
// for ascii files the keyword loses its C/N/ST prefix ("COFF" -> "OFF") and the reader treats
// the extra values as the ignorable trailing values they then are. `4` (homogeneous) stays.
void strip_off_extras(std::string& data) {
  const size_t i = skip_blanks_and_comments(data, 0);
  size_t end = i;
  while (end < data.size() && std::isalnum(static_cast<unsigned char>(data[end]))) ++end;
  const std::string keyword = data.substr(i, end - i);
  const auto off = keyword.rfind("OFF");
  if (off == std::string::npos) return;
  std::string prefix;
  for (size_t k = 0; k < off; ++k)
    if (keyword[k] == '4' || keyword[k] == 'n') prefix += keyword[k];
  data.replace(i, end - i, prefix + "OFF");
}

// ---------------------------------------------------------------------------------------------
// PLY header.

struct PlyProperty {
  std::string name, type, size_type;  // size_type non-empty for lists
  size_t header_line = 0;             // 0-based line of its declaration
};
struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> properties;
};

int ply_type_size(const std::string& t) {
  if (t == "char" || t == "int8" || t == "uchar" || t == "uint8") return 1;
  if (t == "short" || t == "int16" || t == "ushort" || t == "uint16") return 2;
  if (t == "int" || t == "int32" || t == "uint" || t == "uint32" || t == "float" || t == "float32")
    return 4;
  if (t == "double" || t == "float64") return 8;
  return 0;
}
bool ply_is_float(const std::string& t) {
  return t == "float" || t == "float32" || t == "double" || t == "float64";
}
bool ply_is_int32(const std::string& t) {
  return t == "int" || t == "int32" || t == "uint" || t == "uint32";
}

// Walks the data section along the declared layout before CGAL reads it. CGAL's PLY reader
// reads a list length and allocates that many entries before checking the stream, and after a
// failed read the "length" is uninitialised memory; so it must never meet a truncated file, a
// corrupt length, or (ascii) a value that fails to parse. The walk reads no values for us: it
// only proves that every value CGAL will read is there and well-formed.
struct PlyWalker {
  const std::string& data;
  const std::string& path;
  size_t pos;
  long line;  // ascii: current line number

  InvalidInput truncated(const PlyElement& e, std::uint64_t item) const {
    return invalid(path, "truncated: PLY data ends in " + printable(e.name) + " " +
                             std::to_string(item) + " of " + std::to_string(e.count));
  }
  std::string where(const PlyElement& e, std::uint64_t item) const {
    return " (" + printable(e.name) + " " + std::to_string(item) +
           (line > 0 ? ", line " + std::to_string(line) : std::string()) + ")";
  }

  // Next whitespace-separated token, or false at the end of the data.
  bool token(std::string& out) {
    while (pos < data.size() && std::isspace(static_cast<unsigned char>(data[pos])))
      line += data[pos++] == '\n';
    if (pos >= data.size()) return false;
    const size_t b = pos;
    while (pos < data.size() && !std::isspace(static_cast<unsigned char>(data[pos]))) ++pos;
    out.assign(data, b, pos - b);
    return true;
  }
};

// Is `tok` a value of PLY type `type` as C++ streams read it? Integers: digits with an optional
// sign, in range. Floats: decimal notation only, finite in the type.
bool ply_ascii_value(const std::string& tok, const std::string& type, long long* integer) {
  if (ply_is_float(type)) {
    size_t i = (tok[0] == '-' || tok[0] == '+') ? 1 : 0, digits = 0;
    while (i < tok.size() && std::isdigit(static_cast<unsigned char>(tok[i]))) ++i, ++digits;
    if (i < tok.size() && tok[i] == '.')
      for (++i; i < tok.size() && std::isdigit(static_cast<unsigned char>(tok[i])); ++i) ++digits;
    if (digits == 0) return false;
    if (i < tok.size() && (tok[i] == 'e' || tok[i] == 'E')) {
      ++i;
      if (i < tok.size() && (tok[i] == '-' || tok[i] == '+')) ++i;
      const size_t exp = i;
      while (i < tok.size() && std::isdigit(static_cast<unsigned char>(tok[i]))) ++i;
      if (i == exp) return false;
    }
    if (i != tok.size()) return false;
    const double x = std::strtod(tok.c_str(), nullptr);
    const double limit = ply_type_size(type) == 4 ? std::numeric_limits<float>::max()
                                                  : std::numeric_limits<double>::max();
    return std::abs(x) <= limit;
  }
  const size_t start = tok[0] == '+' ? 1 : 0;
  long long v = 0;
  const auto r = std::from_chars(tok.data() + start, tok.data() + tok.size(), v);
  if (r.ec != std::errc() || r.ptr != tok.data() + tok.size() || start == tok.size()) return false;
  const bool is_unsigned = type[0] == 'u';
  const int bits = 8 * ply_type_size(type);
  const long long lo = is_unsigned ? 0 : -(1LL << (bits - 1));
  const long long hi = is_unsigned ? (1LL << bits) - 1 : (1LL << (bits - 1)) - 1;
  if (v < lo || v > hi) return false;
  if (integer) *integer = v;
  return true;
}

void walk_ply_data(const std::string& data, const std::vector<PlyElement>& elements,
                   const std::string& format, std::uint64_t offset, long header_lines,
                   const std::string& path) {
  PlyWalker w{data, path, static_cast<size_t>(offset), format == "ascii" ? header_lines + 1 : 0};
  if (format == "ascii") {
    std::string tok;
    auto value = [&](const PlyElement& e, std::uint64_t item, const PlyProperty& p,
                     const std::string& type, long long* integer) {
      if (!w.token(tok)) throw w.truncated(e, item);
      if (ply_ascii_value(tok, type, integer)) return;
      double x;
      char* end = nullptr;
      x = std::strtod(tok.c_str(), &end);
      if (end == tok.c_str() + tok.size() && !std::isfinite(x))
        throw invalid(path, "non-finite coordinate '" + printable(tok) + "'" + w.where(e, item));
      throw invalid(path, "bad value '" + printable(tok) + "' for " + type + " property '" +
                              printable(p.name) + "'" + w.where(e, item));
    };
    for (const auto& e : elements)
      for (std::uint64_t item = 0; item < e.count; ++item)
        for (const auto& p : e.properties) {
          if (p.size_type.empty()) {
            value(e, item, p, p.type, nullptr);
            continue;
          }
          long long n = 0;
          value(e, item, p, p.size_type, &n);
          if (n < 0 || n > 65535)
            throw invalid(path,
                          "list length " + std::to_string(n) + " out of range" + w.where(e, item));
          for (long long k = 0; k < n; ++k) value(e, item, p, p.type, nullptr);
        }
    return;
  }
  const bool big = format == "binary_big_endian";
  for (const auto& e : elements)
    for (std::uint64_t item = 0; item < e.count; ++item)
      for (const auto& p : e.properties) {
        if (p.size_type.empty()) {
          w.pos += ply_type_size(p.type);
          if (w.pos > data.size()) throw w.truncated(e, item);
          continue;
        }
        const size_t bytes = ply_type_size(p.size_type);
        if (w.pos + bytes > data.size()) throw w.truncated(e, item);
        std::uint64_t u = 0;
        for (size_t k = 0; k < bytes; ++k) {
          const auto b = static_cast<unsigned char>(data[w.pos + (big ? k : bytes - 1 - k)]);
          u = (u << 8) | b;
        }
        w.pos += bytes;
        long long n = static_cast<long long>(u);
        if (p.size_type[0] != 'u' && (u >> (8 * bytes - 1)))  // signed and negative
          n -= 1LL << (8 * bytes);
        const size_t item_bytes = ply_type_size(p.type);
        if (n < 0 || static_cast<std::uint64_t>(n) > (data.size() - w.pos) / item_bytes) {
          if (n < 0 || n > 65535)
            throw invalid(path, "corrupt list length " + std::to_string(n) + w.where(e, item));
          throw w.truncated(e, item);
        }
        w.pos += static_cast<size_t>(n) * item_bytes;
      }
}

// Reads and checks the PLY header, then walks the data (see walk_ply_data). For ascii files,
// list lengths declared as 32-bit are narrowed to ushort in `data`'s header (see there).
Declared pre_read_ply(std::string& data, const std::string& path) {
  std::istringstream in(data);
  const std::uint64_t file_size = data.size();
  std::string line;
  std::vector<PlyElement> elements;
  std::vector<std::string> header_lines;
  std::string format;
  bool ended = false;
  for (long line_no = 1; std::getline(in, line); ++line_no) {
    header_lines.push_back(line);
    const std::string where = " (header line " + std::to_string(line_no) + ")";
    std::istringstream iss(line);
    std::string keyword;
    iss >> keyword;
    if (line_no == 1) {
      if (keyword != "ply") throw invalid(path, "not a PLY file (first line is not 'ply')");
      continue;
    }
    if (line_no == 2) {
      std::string version;
      iss >> format >> version;
      if (keyword != "format" ||
          (format != "ascii" && format != "binary_little_endian" && format != "binary_big_endian"))
        throw invalid(path, "unknown PLY format line '" + printable(trim(line)) + "'" + where);
      continue;
    }
    if (keyword.empty() || keyword == "comment" || keyword == "obj_info") continue;
    if (keyword == "end_header") {
      ended = true;
      break;
    }
    if (keyword == "element") {
      PlyElement e;
      std::string count, extra;
      iss >> e.name >> count >> extra;
      if (e.name.empty() || !parse_count(count, e.count) || !extra.empty())
        throw invalid(path, "bad PLY element line '" + printable(trim(line)) + "'" + where);
      for (const auto& other : elements)
        if (other.name == e.name)
          throw invalid(path, "PLY element '" + printable(e.name) + "' declared twice" + where);
      elements.push_back(std::move(e));
      continue;
    }
    if (keyword == "property") {
      if (elements.empty()) throw invalid(path, "PLY property before any element" + where);
      PlyProperty p;
      std::string type, extra;
      iss >> type;
      if (type == "list") {
        iss >> p.size_type >> p.type >> p.name >> extra;
        // CGAL reads list lengths of integer types only; anything else would be skipped
        // silently and misalign every following value.
        if (ply_type_size(p.size_type) == 0 || ply_is_float(p.size_type) ||
            ply_type_size(p.type) == 0)
          throw invalid(path,
                        "unsupported PLY list property '" + printable(trim(line)) + "'" + where);
      } else {
        p.type = type;
        iss >> p.name >> extra;
        if (ply_type_size(p.type) == 0)
          throw invalid(path, "unknown PLY property type '" + printable(type) + "'" + where);
      }
      if (p.name.empty() || !extra.empty())
        throw invalid(path, "bad PLY property line '" + printable(trim(line)) + "'" + where);
      for (const auto& other : elements.back().properties)
        if (other.name == p.name)
          throw invalid(path, "PLY property '" + printable(p.name) + "' declared twice" + where);
      p.header_line = header_lines.size() - 1;
      elements.back().properties.push_back(std::move(p));
      continue;
    }
    throw invalid(path, "unknown PLY header line '" + printable(trim(line)) + "'" + where);
  }
  if (!ended) throw invalid(path, "PLY header has no end_header (truncated or not PLY)");

  Declared d;
  d.binary = format != "ascii";
  const auto pos = in.tellg();
  d.data_offset = pos < 0 ? file_size : static_cast<std::uint64_t>(pos);
  const PlyElement *vertex = nullptr, *face = nullptr;
  for (const auto& e : elements) {
    if (e.name == "vertex" || e.name == "vertices") {
      if (vertex) throw invalid(path, "PLY file has two vertex elements");
      vertex = &e;
    }
    if (e.name == "face" || e.name == "faces") {
      if (face) throw invalid(path, "PLY file has two face elements");
      face = &e;
    }
  }
  for (const auto& e : elements)
    if (e.count > 0 && e.properties.empty())  // CGAL would loop over its items doing nothing
      throw invalid(path, "PLY element '" + printable(e.name) + "' has no properties");
  if (!vertex) throw invalid(path, "PLY file has no vertex element");
  if (!face) throw invalid(path, "PLY file has no face element (point clouds are not meshes)");
  for (const char* axis : {"x", "y", "z"}) {
    const PlyProperty* found = nullptr;
    for (const auto& p : vertex->properties)
      if (p.name == axis) found = &p;
    // CGAL dereferences a null pointer for non-float coordinates.
    if (!found || !found->size_type.empty() || !ply_is_float(found->type))
      throw invalid(path,
                    std::string("PLY vertex property '") + axis + "' missing or not float/double");
  }
  bool has_indices = false;
  for (const auto& p : face->properties)
    if ((p.name == "vertex_indices" || p.name == "vertex_index") && !p.size_type.empty() &&
        ply_is_int32(p.type))
      has_indices = true;
  if (!has_indices)
    throw invalid(path, "PLY face element needs a 'vertex_indices' list of int or uint");
  // CGAL casts these to one fixed type and dereferences a null pointer on any other.
  for (const auto* e : {vertex, face})
    for (const auto& p : e->properties)
      if ((p.name == "r" || p.name == "g" || p.name == "b" || p.name == "red" ||
           p.name == "green" || p.name == "blue") &&
          (!p.size_type.empty() || (p.type != "uchar" && p.type != "uint8")))
        throw invalid(path, "PLY colour property '" + p.name + "' must be uchar");
  for (const auto& e : elements)
    if (e.name == "halfedge")
      for (const auto& p : e.properties)
        if ((p.name == "source" || p.name == "target") &&
            (!p.size_type.empty() || (p.type != "uint" && p.type != "uint32")))
          throw invalid(path, "PLY halfedge property '" + p.name + "' must be uint");

  // Smallest possible data: binary, the fixed-size part of each item; ascii, one character and
  // one separator per value.
  const std::uint64_t remaining = file_size - std::min<std::uint64_t>(file_size, d.data_offset);
  long double need = -1;
  for (const auto& e : elements) {
    long double item = 0;
    for (const auto& p : e.properties)
      item += d.binary ? ply_type_size(p.size_type.empty() ? p.type : p.size_type) : 2;
    need += item * static_cast<long double>(e.count);
  }
  d.vertices = vertex->count;
  d.faces = face->count;
  if (d.vertices > static_cast<std::uint64_t>(std::numeric_limits<int>::max()) ||
      need > static_cast<long double>(remaining))
    throw invalid(path, "header declares " + std::to_string(d.vertices) + " vertices and " +
                            std::to_string(d.faces) + " faces but only " +
                            std::to_string(remaining) +
                            " bytes of data follow (truncated file or corrupt header)");

  walk_ply_data(data, elements, format, d.data_offset, static_cast<long>(header_lines.size()),
                path);
  if (!d.binary) {
    std::string header;
    for (const auto& e : elements)
      for (const auto& p : e.properties)
        if (!p.size_type.empty() && ply_type_size(p.size_type) == 4)
          header_lines[p.header_line] =
              "property list ushort " + p.type + " " + p.name;  // the walk checked <= 65535
    for (const auto& l : header_lines) header += l + "\n";
    data = header + data.substr(d.data_offset);
    d.data_offset = header.size();
  }
  return d;
}

// ---------------------------------------------------------------------------------------------
// Diagnostics, run only after CGAL rejected a text file, to say where and why. They never
// accept anything: at worst the message is less specific.

// Does strtod read all of `tok`? (Then `value` holds it, possibly NaN or +-Inf, including
// overflow such as 1e999.)
bool parse_number(const std::string& tok, double& value) {
  if (tok.empty()) return false;
  char* end = nullptr;
  value = std::strtod(tok.c_str(), &end);
  return end == tok.c_str() + tok.size();
}

// Checks the first three values of a vertex line (after `skip` leading tokens).
std::optional<std::string> check_coordinates(const std::vector<std::string>& tokens, size_t skip,
                                             const std::string& where) {
  if (tokens.size() < skip + 3) return "vertex with fewer than 3 coordinates" + where;
  for (size_t i = skip; i < skip + 3; ++i) {
    double x;
    if (!parse_number(tokens[i], x))
      return "bad vertex coordinate '" + printable(tokens[i]) + "'" + where;
    if (!std::isfinite(x)) return "non-finite coordinate '" + printable(tokens[i]) + "'" + where;
  }
  return std::nullopt;
}

bool parse_integer(const std::string& tok, long long& value) {
  if (tok.empty()) return false;
  char* end = nullptr;
  errno = 0;
  value = std::strtoll(tok.c_str(), &end, 10);
  return *end == '\0' && errno == 0;
}

// The statements CGAL 5.5's OBJ reader accepts (it rejects the file on any other).
bool known_obj_statement(const std::string& s) {
  static const char* known[] = {
      "v",        "vt",       "vn",     "f",     "vp",       "bevel",    "lod",        "ctech",
      "c_interp", "usemap",   "usemtl", "stech", "d_interp", "mtllib",   "shadow_obj", "trace_obj",
      "o",        "g",        "s",      "p",     "cstype",   "deg",      "step",       "bmat",
      "con",      "curv",     "curv2",  "surf",  "parm",     "trim",     "hole",       "scrv",
      "sp",       "end",      "surf_1", "q0_1",  "q1_1",     "curv2d_1", "surf_2",     "q0_2",
      "q1_2",     "curv2d_2", "bsp",    "bzp",   "cdc",      "cdp",      "res"};
  for (const char* k : known)
    if (s == k) return true;
  return false;
}

// ---------------------------------------------------------------------------------------------
// STL. CGAL merges corners by exact position in a std::map, which a NaN coordinate breaks (its
// ordering is no strict weak order), and it picks ascii by a leading "solid", which many binary
// exporters also write; after a failed ascii parse it appends a binary parse to what it read.
// So the format is decided here (binary when the size is 84 + 50 N for the N in the header),
// every coordinate is checked finite, and a binary header's "solid" is overwritten so CGAL
// reads the file the one way it is.

float little_endian_float(const std::string& data, size_t at) {
  float x;
  std::memcpy(&x, data.data() + at, sizeof x);  // STL is little endian, as this machine
  return x;
}

void pre_read_stl(std::string& data, const std::string& path) {
  const size_t start = data.find_first_not_of(" \t\r\n");
  const bool says_solid = start != std::string::npos && data.compare(start, 5, "solid") == 0;
  // Binary when the size fits the count, or when nothing reads as ascii ("solid" without a facet).
  const bool has_facet = data.find("facet") != std::string::npos;
  if (data.size() >= 84) {
    std::uint32_t n = 0;
    std::memcpy(&n, data.data() + 80, sizeof n);
    const std::uint64_t expected = 84 + 50 * std::uint64_t(n);
    if (expected == data.size() || !says_solid || !has_facet) {
      if (expected > data.size())
        throw invalid(path, "truncated binary STL: header declares " + std::to_string(n) + " triangles (" +
                                std::to_string(expected) + " bytes), file holds " + std::to_string(data.size()) +
                                " bytes");
      if (n == 0) throw invalid(path, "no faces (binary STL of 0 triangles)");
      for (std::uint32_t t = 0; t < n; ++t)
        for (int c = 0; c < 9; ++c)
          if (!std::isfinite(little_endian_float(data, 84 + 50 * size_t(t) + 12 + 4 * c)))
            throw invalid(path, "non-finite coordinate (triangle " + std::to_string(t) + ")");
      data.resize(expected);  // CGAL ignores trailing bytes; so do we, explicitly
      if (says_solid) data.replace(start, 5, "SOLID");
      return;
    }
  } else if (!says_solid) {
    throw invalid(path, "not an STL file (no 'solid' keyword and shorter than a binary STL header)");
  }
  // ascii: facets of exactly three finite vertices.
  std::istringstream in(data);
  std::string line;
  long line_no = 0, facets = 0, corners = -1;
  while (std::getline(in, line)) {
    ++line_no;
    std::istringstream iss(line);
    std::string kw;
    if (!(iss >> kw)) continue;
    const std::string where = " (line " + std::to_string(line_no) + ")";
    if (kw == "facet") {
      if (corners >= 0) throw invalid(path, "facet without endfacet" + where);
      corners = 0;
    } else if (kw == "vertex") {
      if (corners < 0) throw invalid(path, "vertex outside a facet" + where);
      std::vector<std::string> tokens;
      for (std::string t; iss >> t;) tokens.push_back(t);
      if (auto why = check_coordinates(tokens, 0, where)) throw invalid(path, *why);
      ++corners;
    } else if (kw == "endfacet") {
      if (corners != 3)
        throw invalid(path, "facet " + std::to_string(facets) + " has " + std::to_string(std::max(corners, 0L)) +
                                " vertices, STL facets have 3" + where);
      corners = -1;
      ++facets;
    }
  }
  if (corners >= 0) throw invalid(path, "truncated: facet " + std::to_string(facets) + " has no endfacet");
  if (facets == 0) throw invalid(path, "no faces (ascii STL without facets)");
}

std::optional<std::string> diagnose_text(const std::string& data, const std::string& ext,
                                         const Declared* declared) {
  const std::uint64_t offset =
      declared ? std::min<std::uint64_t>(declared->data_offset, data.size()) : 0;
  const std::uint64_t nv = declared ? declared->vertices : 0, nf = declared ? declared->faces : 0;
  // Line number of the first data line: count newlines in the header.
  long line_no = static_cast<long>(std::count(data.begin(), data.begin() + offset, '\n'));
  std::istringstream in(data.substr(offset));
  std::string line;
  std::uint64_t vertex_lines = 0, face_no = 0, obj_vertices = 0;
  // OBJ: indices may refer forward, so count all vertices first.
  if (ext == ".obj") {
    std::istringstream pre(data);
    for (std::string l; std::getline(pre, l);) {
      std::istringstream iss(l);
      std::string kw;
      iss >> kw;
      obj_vertices += kw == "v";
    }
  }
  while (std::getline(in, line)) {
    ++line_no;
    const std::string where = " (line " + std::to_string(line_no) + ")";
    std::istringstream iss(line.substr(0, line.find('#')));
    std::vector<std::string> tokens;
    for (std::string t; iss >> t;) tokens.push_back(t);
    if (tokens.empty()) continue;
    if (ext == ".obj") {
      if (!known_obj_statement(tokens[0]))
        return "unsupported OBJ statement '" + printable(tokens[0]) + "'" + where;
      if (tokens[0] == "v") {
        if (auto why = check_coordinates(tokens, 1, where)) return why;
        ++vertex_lines;
      } else if (tokens[0] == "f") {
        for (size_t i = 1; i < tokens.size(); ++i) {
          const std::string idx = tokens[i].substr(0, tokens[i].find('/'));
          long long k = 0;
          if (!parse_integer(idx, k))
            return "bad face index '" + printable(tokens[i]) + "'" + where;
          const long long n = static_cast<long long>(obj_vertices);
          if (k == 0 || k > n || k < -static_cast<long long>(vertex_lines))
            return "face index " + printable(idx) + " out of range [1, " + std::to_string(n) +
                   "] (face " + std::to_string(face_no) + ", line " + std::to_string(line_no) + ")";
        }
        ++face_no;
      }
      continue;
    }
    if (ext == ".ply") {  // ascii PLY: only the values themselves can be checked here
      for (const auto& t : tokens) {
        double x;
        if (!parse_number(t, x)) return "bad value '" + printable(t) + "'" + where;
        if (!std::isfinite(x)) return "non-finite coordinate '" + printable(t) + "'" + where;
      }
      continue;
    }
    if (vertex_lines < nv) {
      if (auto why = check_coordinates(tokens, 0, where)) return why;
      ++vertex_lines;
      continue;
    }
    if (face_no >= nf) break;  // CGAL ignores what follows the declared faces
    long long corners = 0;
    if (!parse_integer(tokens[0], corners) || corners < 0) return "bad face record" + where;
    if (static_cast<long long>(tokens.size()) < corners + 1)
      return "face lists fewer indices than its corner count " + printable(tokens[0]) + " (face " +
             std::to_string(face_no) + ", line " + std::to_string(line_no) + ")";
    for (long long i = 1; i <= corners; ++i) {
      long long k = 0;
      if (!parse_integer(tokens[i], k))
        return "bad face index '" + printable(tokens[i]) + "'" + where;
      if (k < 0 || static_cast<std::uint64_t>(k) >= nv)
        return "face index " + printable(tokens[i]) + " out of range [0, " + std::to_string(nv) +
               ") (face " + std::to_string(face_no) + ", line " + std::to_string(line_no) + ")";
    }
    ++face_no;
  }
  if (ext == ".obj" && (vertex_lines == 0 || face_no == 0))
    return "no vertices or no faces (empty OBJ)";
  if (ext == ".off" && (vertex_lines < nv || face_no < nf))
    return "truncated: header declares " + std::to_string(nv) + " vertices and " +
           std::to_string(nf) + " faces, file holds " + std::to_string(vertex_lines) + " and " +
           std::to_string(face_no);
  return std::nullopt;
}

}  // namespace

PolygonSoup read_polygon_soup(const std::string& path) {
  const std::string ext = io_detail::lower_extension(path);
  if (ext != ".off" && ext != ".ply" && ext != ".obj" && ext != ".stl")
    throw invalid(path, "unknown mesh format '" + ext + "' (supported: .off, .ply, .obj, .stl)");
  const std::uintmax_t file_size = io_detail::checked_file_size(path);
  if (file_size == 0) throw invalid(path, "empty file");
  // The whole file in memory: the OFF keyword may need a rewrite, and diagnostics re-scan it.
  std::string data;
  {
    std::ifstream file(path, std::ios::binary);
    if (!file) throw IOError(path + ": cannot open file");
    std::ostringstream buffer;
    buffer << file.rdbuf();
    if (file.bad()) throw IOError(path + ": read error");
    data = buffer.str();
  }

  const std::string format = ext == ".off" ? "OFF" : ext == ".ply" ? "PLY" : ext == ".stl" ? "STL" : "OBJ";
  std::vector<Point> points;
  std::vector<CappedPolygon> polygons;
  std::optional<Declared> declared;
  bool ok = false;
  // Each corner takes at least 2 bytes (ascii "0 "; binary indices take 4).
  t_corner_cap = data.size() / 2 + 3;
  try {
    if (ext == ".off") {
      check_off_counts(data, path);
      {
        std::istringstream header(data);
        declared = pre_read_off(header, path, data.size());
      }
      if (!declared->binary && declared->off_extras) {
        strip_off_extras(data);
        std::istringstream header(data);
        declared = pre_read_off(header, path, data.size());
      }
      std::istringstream in(data);
      ok = CGAL::IO::read_OFF(in, points, polygons, CGAL::parameters::verbose(false));
    } else if (ext == ".ply") {
      declared = pre_read_ply(data, path);
      std::istringstream in(data);
      ok = CGAL::IO::read_PLY(in, points, polygons, CGAL::parameters::verbose(false));
    } else if (ext == ".stl") {
      pre_read_stl(data, path);
      std::istringstream in(data, std::ios::in | std::ios::binary);
      ok = CGAL::IO::read_STL(in, points, polygons, CGAL::parameters::verbose(false));
    } else {
      std::istringstream in(data);
      ok = CGAL::IO::read_OBJ(in, points, polygons, CGAL::parameters::verbose(false));
    }
  } catch (const Error&) {
    throw;
  } catch (const CornerCapExceeded& e) {
    throw invalid(path, "face record claims " + std::to_string(e.corners) +
                            " corners, more than the file holds (corrupt face, face " +
                            std::to_string(polygons.empty() ? 0 : polygons.size() - 1) + ")");
  } catch (const std::exception& e) {
    throw invalid(path, "could not parse " + format + " (" + e.what() + ")");
  } catch (...) {
    throw invalid(path, "could not parse " + format + " (unknown error in the reader)");
  }

  if (!ok) {
    if (ext == ".stl") throw invalid(path, "could not parse STL (malformed or truncated file)");
    if (ext == ".obj" || !declared->binary) {
      const auto why = diagnose_text(data, ext, declared ? &*declared : nullptr);
      if (why) throw invalid(path, *why);
    }
    if (ext == ".ply")
      throw invalid(path, "could not parse PLY data: stopped after " +
                              std::to_string(points.size()) + " of " +
                              std::to_string(declared->vertices) + " vertices and " +
                              std::to_string(polygons.size()) + " of " +
                              std::to_string(declared->faces) + " faces (truncated or malformed)");
    throw invalid(path, "could not parse " + format + " (malformed or truncated file)");
  }
  if (declared && (points.size() != declared->vertices || polygons.size() != declared->faces))
    throw invalid(path, "truncated: header declares " + std::to_string(declared->vertices) +
                            " vertices and " + std::to_string(declared->faces) +
                            " faces, file holds " + std::to_string(points.size()) + " and " +
                            std::to_string(polygons.size()));
  if (points.empty()) throw invalid(path, "no vertices");
  if (polygons.empty()) throw invalid(path, "no faces");
  if (points.size() > static_cast<size_t>(std::numeric_limits<int>::max()))
    throw invalid(path, "too many vertices (" + std::to_string(points.size()) + ")");

  PolygonSoup soup;
  const size_t n = points.size();
  soup.V.resize(static_cast<Eigen::Index>(n), 3);
  for (size_t v = 0; v < n; ++v)
    for (int c = 0; c < 3; ++c) soup.V(static_cast<Eigen::Index>(v), c) = points[v][c];
  soup.polygons.resize(polygons.size());
  for (size_t f = 0; f < polygons.size(); ++f) {
    auto& out = soup.polygons[f];
    out.reserve(polygons[f].size());
    for (size_t k = 0; k < polygons[f].size(); ++k) {
      const std::size_t i = polygons[f][k];
      if (i >= n)  // PLY indices are not checked by CGAL, OBJ ones only loosely
        throw invalid(path, "face index " + std::to_string(static_cast<long long>(i)) +
                                " out of range [0, " + std::to_string(n) + ") (face " +
                                std::to_string(f) + ", corner " + std::to_string(k) + ")");
      out.push_back(static_cast<int>(i));
    }
  }
  return soup;
}

namespace {

// For each vertex, the first vertex at exactly its position (itself when none comes before).
std::vector<int> first_at_same_position(const MatrixV& V) {
  std::vector<int> order(V.rows());
  std::iota(order.begin(), order.end(), 0);
  const auto less = [&](int a, int b) {
    for (int c = 0; c < 3; ++c)
      if (V(a, c) != V(b, c)) return V(a, c) < V(b, c);
    return a < b;
  };
  std::sort(order.begin(), order.end(), less);
  std::vector<int> first(V.rows());
  for (size_t i = 0; i < order.size(); ++i)
    first[order[i]] = i > 0 && V.row(order[i]) == V.row(order[i - 1]) ? first[order[i - 1]] : order[i];
  return first;
}

// Merges coincident vertices (ReadMeshOptions::weld): new indices in order of first appearance,
// faces left with a repeated corner dropped.
void weld_soup(PolygonSoup& soup) {
  const std::vector<int> first = first_at_same_position(soup.V);
  std::vector<int> index(first.size(), -1);
  int kept = 0;
  for (size_t v = 0; v < first.size(); ++v)
    if (first[v] == static_cast<int>(v)) index[v] = kept++;
  MatrixV V(kept, 3);
  for (size_t v = 0; v < first.size(); ++v)
    if (index[v] >= 0) V.row(index[v]) = soup.V.row(v);
  std::vector<std::vector<int>> polygons;
  polygons.reserve(soup.polygons.size());
  for (auto p : soup.polygons) {
    for (int& i : p) i = index[first[i]];
    std::vector<int> sorted = p;
    std::sort(sorted.begin(), sorted.end());
    if (std::adjacent_find(sorted.begin(), sorted.end()) == sorted.end()) polygons.push_back(std::move(p));
  }
  soup.V = std::move(V);
  soup.polygons = std::move(polygons);
}

}  // namespace

TriMesh read_mesh(const std::string& path, const ReadMeshOptions& options) {
  const std::string ext = io_detail::lower_extension(path);
  if (ext == ".txt" || ext == ".svg") return triangulate_outline(read_outline(path), path);
  if (ext != ".off" && ext != ".ply" && ext != ".obj" && ext != ".stl")
    throw invalid(path, "unknown mesh format '" + ext +
                            "' (supported: .off, .ply, .obj, .stl, .txt and .svg outlines)");
  PolygonSoup soup = read_polygon_soup(path);
  if (options.weld) {
    weld_soup(soup);
    if (soup.polygons.empty()) throw invalid(path, "no faces left after merging coincident vertices");
  }
  size_t triangles = 0;
  for (size_t f = 0; f < soup.polygons.size(); ++f) {
    const size_t corners = soup.polygons[f].size();
    if (corners < 3)
      throw invalid(path, "face " + std::to_string(f) + " has " + std::to_string(corners) +
                              " corners (degenerate face)");
    if (corners > 3 && !options.triangulate)
      throw invalid(path, "face " + std::to_string(f) + " has " + std::to_string(corners) +
                              " corners; pass --triangulate");
    triangles += corners - 2;
  }
  if (triangles > static_cast<size_t>(std::numeric_limits<int>::max()))
    throw invalid(path, "too many faces (" + std::to_string(triangles) + ")");
  // Fan triangulation around the first corner: right for the convex (or nearly planar convex)
  // polygons of quad-dominant meshes; a concave polygon may fold over and needs a proper
  // triangulation upstream.
  MatrixF F(static_cast<Eigen::Index>(triangles), 3);
  Eigen::Index r = 0;
  for (const auto& p : soup.polygons)
    for (size_t k = 1; k + 1 < p.size(); ++k, ++r) {
      F(r, 0) = p[0];
      F(r, 1) = p[k];
      F(r, 2) = p[k + 1];
    }
  try {
    return validate_mesh(soup.V, F, path, options.validation);
  } catch (const InvalidInput& e) {
    // Separate triangles (an unwelded export) fail as thousands of components or a repeated
    // corner: say so and how to read them.
    if (options.weld) throw;
    const std::vector<int> first = first_at_same_position(soup.V);
    size_t repeated = 0;
    for (size_t v = 0; v < first.size(); ++v) repeated += first[v] != static_cast<int>(v);
    if (repeated == 0) throw;
    throw InvalidInput(std::string(e.what()) + "; " + std::to_string(repeated) +
                       " vertices repeat another's position: pass --weld to merge them");
  }
}

}  // namespace isosym
