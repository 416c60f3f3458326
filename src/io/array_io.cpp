// SPDX-License-Identifier: MPL-2.0
// NumPy .npy matrices and one-value-per-line index/value files.
#include "io/file_util.hpp"
#include "isosym/io.hpp"

#include <algorithm>
#include <bit>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

namespace isosym {
namespace {

template <typename T>
T byteswap_if(T value, bool swap) {
  if (!swap) return value;
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  for (size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(bytes[i], bytes[sizeof(T) - 1 - i]);
  std::memcpy(&value, bytes, sizeof(T));
  return value;
}

// Value of `key` in the header dict of an .npy file: the text after "'key':" up to the next
// top-level comma or closing brace (parentheses kept together for the shape tuple).
std::string npy_field(const std::string& header, const std::string& key) {
  const auto pos = header.find("'" + key + "'");
  if (pos == std::string::npos) return {};
  auto i = header.find(':', pos);
  if (i == std::string::npos) return {};
  std::string value;
  int depth = 0;
  for (++i; i < header.size(); ++i) {
    const char c = header[i];
    if (c == '(') ++depth;
    if (c == ')') --depth;
    if (depth == 0 && (c == ',' || c == '}')) break;
    if (c != ' ') value += c;
  }
  return value;
}

}  // namespace

void write_npy(const std::string& path, const MatrixXfR& matrix) {
  std::string dict = "{'descr': '<f4', 'fortran_order': False, 'shape': (" +
                     std::to_string(matrix.rows()) + ", " + std::to_string(matrix.cols()) + "), }";
  // Magic (6) + version (2) + length (2) + dict + padding + '\n' is a multiple of 64.
  const size_t unpadded = 10 + dict.size() + 1;
  dict.append((64 - unpadded % 64) % 64, ' ');
  dict += '\n';
  io_detail::write_atomically(path, [&](std::ostream& out) {
    out.write("\x93NUMPY\x01\x00", 8);
    const auto len = static_cast<std::uint16_t>(dict.size());
    const char len_bytes[2] = {static_cast<char>(len & 0xff), static_cast<char>(len >> 8)};
    out.write(len_bytes, 2);
    out << dict;
    if constexpr (std::endian::native == std::endian::little) {
      out.write(reinterpret_cast<const char*>(matrix.data()),
                static_cast<std::streamsize>(sizeof(float) * matrix.size()));
    } else {
      for (Eigen::Index i = 0; i < matrix.size(); ++i) {
        const float v = byteswap_if(matrix.data()[i], true);
        out.write(reinterpret_cast<const char*>(&v), sizeof v);
      }
    }
  });
}

MatrixXfR read_npy(const std::string& path) {
  const auto file_size = io_detail::checked_file_size(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IOError(path + ": cannot open file");
  auto bad = [&](const std::string& why) { return InvalidInput(path + ": " + why); };

  char magic[8];
  if (!in.read(magic, 8) || std::memcmp(magic, "\x93NUMPY", 6) != 0)
    throw bad("not a .npy file (bad magic)");
  const int major = static_cast<unsigned char>(magic[6]);
  std::uint32_t header_len = 0;
  unsigned char len_bytes[4] = {0, 0, 0, 0};
  const int len_size = major == 1 ? 2 : 4;
  if (major < 1 || major > 3) throw bad("unsupported .npy version " + std::to_string(major));
  if (!in.read(reinterpret_cast<char*>(len_bytes), len_size)) throw bad("truncated .npy header");
  for (int i = len_size - 1; i >= 0; --i) header_len = (header_len << 8) | len_bytes[i];
  if (header_len > file_size) throw bad("truncated .npy header");
  std::string header(header_len, '\0');
  if (!in.read(header.data(), header_len)) throw bad("truncated .npy header");

  const std::string descr = npy_field(header, "descr");
  const std::string order = npy_field(header, "fortran_order");
  const std::string shape = npy_field(header, "shape");
  // descr is quoted: '<f4', '>f8', '=f4' (native, i.e. little on every platform we build).
  if (descr.size() != 5 || (descr[2] != 'f') || (descr[3] != '4' && descr[3] != '8'))
    throw bad("unsupported .npy dtype " + io_detail::printable(descr) +
              " (need float32 or float64)");
  const char byte_order = descr[1];
  if (byte_order != '<' && byte_order != '>' && byte_order != '=' && byte_order != '|')
    throw bad("unsupported .npy dtype " + io_detail::printable(descr));
  const bool big =
      byte_order == '>' || (byte_order == '=' && std::endian::native == std::endian::big);
  const bool swap = big != (std::endian::native == std::endian::big);
  const size_t item = descr[3] == '4' ? 4 : 8;
  if (order != "False") throw bad("Fortran-order .npy arrays are not supported");

  // shape "(M,n)" (spaces were dropped by npy_field).
  long long dims[2] = {0, 0};
  int ndims = 0;
  if (shape.size() < 2 || shape.front() != '(' || shape.back() != ')')
    throw bad("bad .npy shape " + shape);
  {
    std::string inner = shape.substr(1, shape.size() - 2);
    std::stringstream ss(inner);
    std::string tok;
    while (std::getline(ss, tok, ',')) {
      if (tok.empty()) continue;
      long long d = -1;
      const auto r = std::from_chars(tok.data(), tok.data() + tok.size(), d);
      if (r.ec != std::errc() || r.ptr != tok.data() + tok.size() || d < 0 || ndims == 2)
        throw bad("unsupported .npy shape " + io_detail::printable(shape) + " (need a 2-D matrix)");
      dims[ndims++] = d;
    }
  }
  if (ndims != 2)
    throw bad("unsupported .npy shape " + io_detail::printable(shape) + " (need a 2-D matrix)");
  const auto data_offset = static_cast<std::uintmax_t>(in.tellg());
  if (dims[0] > 0 && dims[1] > std::numeric_limits<long long>::max() / dims[0] / 8)
    throw bad("implausible .npy shape " + shape);
  const auto count = static_cast<std::uintmax_t>(dims[0] * dims[1]);
  if (file_size - data_offset != count * item)
    throw bad(".npy data has " + std::to_string(file_size - data_offset) + " bytes, shape " +
              io_detail::printable(shape) + " needs " + std::to_string(count * item) +
              " (truncated?)");

  MatrixXfR matrix(dims[0], dims[1]);
  std::vector<char> raw(count * item);
  if (!in.read(raw.data(), static_cast<std::streamsize>(raw.size())))
    throw bad("truncated .npy data");
  for (std::uintmax_t i = 0; i < count; ++i) {
    if (item == 4) {
      float v;
      std::memcpy(&v, raw.data() + 4 * i, 4);
      matrix.data()[i] = byteswap_if(v, swap);
    } else {
      double v;
      std::memcpy(&v, raw.data() + 8 * i, 8);
      matrix.data()[i] = static_cast<float>(byteswap_if(v, swap));
    }
  }
  return matrix;
}

std::vector<int> read_index_file(const std::string& path, int index_base) {
  io_detail::checked_file_size(path);
  std::ifstream in(path);
  if (!in) throw IOError(path + ": cannot open file");
  std::vector<int> values;
  std::string line;
  for (long line_no = 1; std::getline(in, line); ++line_no) {
    const char* p = line.data();
    const char* end = p + line.size();
    while (true) {
      while (p < end && std::isspace(static_cast<unsigned char>(*p))) ++p;
      if (p == end) break;
      const char* start = p;
      while (p < end && !std::isspace(static_cast<unsigned char>(*p))) ++p;
      const char* digits = (*start == '+') ? start + 1 : start;  // from_chars rejects '+'
      long long v = 0;
      const auto r = std::from_chars(digits, p, v);
      if (r.ec != std::errc() || r.ptr != p || digits == p)
        throw InvalidInput(path + ": not an integer: '" +
                           io_detail::printable(std::string(start, p)) + "' (line " +
                           std::to_string(line_no) + ")");
      v -= index_base;
      if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max())
        throw InvalidInput(path + ": integer out of range: '" +
                           io_detail::printable(std::string(start, p)) + "' (line " +
                           std::to_string(line_no) + ")");
      values.push_back(static_cast<int>(v));
    }
  }
  if (in.bad()) throw IOError(path + ": read error");
  return values;
}

void write_index_file(const std::string& path, const std::vector<int>& values, int index_base) {
  std::string text;
  text.reserve(values.size() * 6);
  for (int v : values) {
    text += std::to_string(static_cast<long long>(v) + index_base);
    text += '\n';
  }
  write_text_file(path, text);
}

void write_value_file(const std::string& path, const Eigen::VectorXd& values) {
  std::string text;
  text.reserve(static_cast<size_t>(values.size()) * 12);
  for (Eigen::Index i = 0; i < values.size(); ++i) {
    text += io_detail::format_double(values[i]);
    text += '\n';
  }
  write_text_file(path, text);
}

Polyline read_polyline_obj(const std::string& path) {
  io_detail::checked_file_size(path);
  std::ifstream in(path);
  if (!in) throw IOError(path + ": cannot open file");
  std::vector<Eigen::RowVector3d> points;
  std::vector<long long> line_indices;  // 1-based, checked once every point is read
  std::vector<long> line_of;
  std::string line;
  for (long line_no = 1; std::getline(in, line); ++line_no) {
    std::istringstream fields(line);
    std::string tag;
    if (!(fields >> tag) || tag[0] == '#') continue;
    const auto bad = [&](const std::string& what) {
      return InvalidInput(path + ": " + what + " (line " + std::to_string(line_no) + ")");
    };
    if (tag == "v") {
      Eigen::RowVector3d p;
      std::string token;
      for (int k = 0; k < 3; ++k) {
        if (!(fields >> token)) throw bad("a point needs three coordinates");
        char* end = nullptr;
        p[k] = std::strtod(token.c_str(), &end);
        if (end == token.c_str() || *end != '\0' || !std::isfinite(p[k]))
          throw bad("not a number: '" + io_detail::printable(token) + "'");
      }
      points.push_back(p);
    } else if (tag == "l") {
      std::vector<long long> chain;
      std::string token;
      while (fields >> token) {
        const std::string index = token.substr(0, token.find('/'));  // "l 1/1 2/2" carries texture indices
        long long v = 0;
        const auto r = std::from_chars(index.data(), index.data() + index.size(), v);
        if (r.ec != std::errc() || r.ptr != index.data() + index.size() || index.empty() || v < 1)
          throw bad("not a point index: '" + io_detail::printable(token) + "'");
        chain.push_back(v);
      }
      if (chain.size() < 2) throw bad("a line needs two points");
      for (size_t k = 0; k + 1 < chain.size(); ++k) {
        line_indices.push_back(chain[k]);
        line_indices.push_back(chain[k + 1]);
        line_of.push_back(line_no);
      }
    }
  }
  if (in.bad()) throw IOError(path + ": read error");
  Polyline out;
  out.points.resize(static_cast<Eigen::Index>(points.size()), 3);
  for (size_t p = 0; p < points.size(); ++p) out.points.row(static_cast<Eigen::Index>(p)) = points[p];
  for (size_t k = 0; k < line_of.size(); ++k) {
    const long long a = line_indices[2 * k], b = line_indices[2 * k + 1];
    if (a > static_cast<long long>(points.size()) || b > static_cast<long long>(points.size()))
      throw InvalidInput(path + ": point index " + std::to_string(std::max(a, b)) + " out of range (" +
                         std::to_string(points.size()) + " points; line " + std::to_string(line_of[k]) + ")");
    out.segments.push_back({static_cast<int>(a - 1), static_cast<int>(b - 1)});
  }
  return out;
}

}  // namespace isosym
