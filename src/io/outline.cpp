// SPDX-License-Identifier: MPL-2.0
// Planar outlines (paper Fig. 11): reading `x y` text files and SVG polygons/paths, and
// meshing the enclosed region with CGAL's constrained Delaunay refinement (Mesh_2).
#include "io/file_util.hpp"
#include "isosym/io.hpp"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_mesh_face_base_2.h>
#include <CGAL/Delaunay_mesh_size_criteria_2.h>
#include <CGAL/Delaunay_mesh_vertex_base_2.h>
#include <CGAL/Delaunay_mesher_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_2_algorithms.h>
#include <CGAL/convex_hull_2.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace isosym {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point2 = K::Point_2;
using Vb = CGAL::Delaunay_mesh_vertex_base_2<K>;
using Fb = CGAL::Delaunay_mesh_face_base_2<K>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using CDT = CGAL::Constrained_Delaunay_triangulation_2<K, Tds>;
using Criteria = CGAL::Delaunay_mesh_size_criteria_2<CDT>;
using Mesher = CGAL::Delaunay_mesher_2<CDT, Criteria>;

// Refinement stops with an error beyond max(kMinVertexBudget, 20 x the size-driven estimate,
// 50 x the outline's points), capped at kMaxOutlineVertices: the angle bound makes thin
// features (a spike 10^10 times longer than wide) refine without end at any size bound.
constexpr std::size_t kMinVertexBudget = 100'000;
constexpr std::size_t kMaxOutlineVertices = 5'000'000;

InvalidInput invalid(const std::string& name, const std::string& what) {
  return InvalidInput(name + ": " + what);
}

// Do the closed-polygon edges i and j (edge k runs from P[k] to P[k+1]) meet where they
// should not? Adjacent edges may only share their common vertex.
bool edges_clash(const std::vector<Point2>& P, size_t i, size_t j) {
  const size_t n = P.size();
  const K::Segment_2 a(P[i], P[(i + 1) % n]), b(P[j], P[(j + 1) % n]);
  const bool adjacent = (i + 1) % n == j || (j + 1) % n == i;
  if (!adjacent) return CGAL::do_intersect(a, b);
  // Shared vertex s, other ends p (of a) and q (of b): they overlap only when collinear and
  // pointing the same way from s.
  const Point2& s = (i + 1) % n == j ? P[j] : P[i];
  const Point2& p = (i + 1) % n == j ? P[i] : P[(i + 1) % n];
  const Point2& q = (i + 1) % n == j ? P[(j + 1) % n] : P[j];
  return CGAL::orientation(s, p, q) == CGAL::COLLINEAR && (p - s) * (q - s) > 0;
}

// Largest distance between two outline points: rotating calipers on the convex hull (CGAL
// returns it counter-clockwise), O(n log n) even for long outlines.
double outline_diameter(const std::vector<Point2>& P) {
  std::vector<Point2> hull;
  CGAL::convex_hull_2(P.begin(), P.end(), std::back_inserter(hull));
  const size_t h = hull.size();
  auto dist = [&](size_t a, size_t b) {
    return std::sqrt(CGAL::squared_distance(hull[a], hull[b]));
  };
  if (h < 2) return 0;
  if (h == 2) return dist(0, 1);
  auto twice_area = [&](size_t a, size_t b, size_t c) {
    return std::abs((hull[b].x() - hull[a].x()) * (hull[c].y() - hull[a].y()) -
                    (hull[b].y() - hull[a].y()) * (hull[c].x() - hull[a].x()));
  };
  double diameter = 0;
  size_t j = 1;
  for (size_t i = 0; i < h; ++i) {
    const size_t ni = (i + 1) % h;
    // Strictly increasing, so this cannot cycle even with rounding.
    while (twice_area(i, ni, (j + 1) % h) > twice_area(i, ni, j)) j = (j + 1) % h;
    diameter = std::max({diameter, dist(i, j), dist(ni, j)});
  }
  return diameter;
}

}  // namespace

TriMesh triangulate_outline(const std::vector<Eigen::Vector2d>& outline, const std::string& name,
                            const OutlineMeshOptions& options) {
  if (!(options.size_bound > 0) || !std::isfinite(options.size_bound))
    throw invalid(name, "outline size_bound must be positive");
  // B <= 0.125 (min angle 20.7 deg) is where CGAL guarantees that refinement terminates.
  if (!(options.shape_bound >= 0 && options.shape_bound <= 0.125))
    throw invalid(name, "outline shape_bound must be in [0, 0.125]");

  // Drop repeated consecutive points (including a closing point equal to the first).
  std::vector<Point2> P;
  for (size_t i = 0; i < outline.size(); ++i) {
    if (!outline[i].allFinite())
      throw invalid(name, "non-finite outline coordinate (point " + std::to_string(i) + ")");
    const Point2 p(outline[i].x(), outline[i].y());
    if (P.empty() || P.back() != p) P.push_back(p);
  }
  while (P.size() > 1 && P.back() == P.front()) P.pop_back();
  if (P.size() < 3)
    throw invalid(name,
                  "outline has " + std::to_string(P.size()) + " distinct points, need at least 3");

  const K traits{};
  const double area = CGAL::polygon_area_2(P.begin(), P.end(), traits);
  const double diameter = outline_diameter(P);
  // Keeps CGAL's constructions (circumcentres, squared lengths) far from overflow and
  // underflow, and the outline resolvable in double precision.
  double max_abs = 0;
  for (const auto& p : P) max_abs = std::max({max_abs, std::abs(p.x()), std::abs(p.y())});
  if (!(max_abs <= 1e100 && diameter >= 1e-100 && diameter >= 1e-12 * max_abs))
    throw invalid(name,
                  "outline coordinates out of the supported range (|x| <= 1e100, size >= "
                  "1e-100 and >= 1e-12 |x|)");
  {
    bool collinear = true;  // P[1] != P[0]: consecutive duplicates were removed
    for (size_t k = 2; k < P.size() && collinear; ++k)
      collinear = CGAL::orientation(P[0], P[1], P[k]) == CGAL::COLLINEAR;
    if (collinear) throw invalid(name, "outline has zero area (all points collinear)");
  }
  if (!CGAL::is_simple_2(P.begin(), P.end(), traits)) {
    // Name a crossing pair; O(n^2), so only on the failure path and for moderate sizes.
    const size_t n = P.size();
    for (size_t i = 0; i < n && n <= 5000; ++i)
      for (size_t j = i + 1; j < n; ++j)
        if (edges_clash(P, i, j))
          throw invalid(name, "self-intersecting outline (edge " + std::to_string(i) + "-" +
                                  std::to_string((i + 1) % n) + " meets edge " + std::to_string(j) +
                                  "-" + std::to_string((j + 1) % n) + ")");
    throw invalid(name, "self-intersecting outline (polygon is not simple)");
  }
  // Simple and not collinear, but possibly a sliver far below double precision.
  if (!(std::abs(area) > 1e-12 * diameter * diameter)) throw invalid(name, "outline has zero area");
  // A sliver: its mean width area / diameter is below 1e-7 of its length, so triangles within
  // the angle bound number over 10^7 (past kMaxOutlineVertices), and CGAL's inexact
  // constructions crash or stall on it (a 2 x 10^8 triangle segfaulted, 2 x 10^10 ran for
  // minutes between two vertex-count checks).
  if (std::abs(area) < 1e-7 * diameter * diameter) {
    char ratio[32];
    std::snprintf(ratio, sizeof ratio, "%.2g", std::abs(area) / (diameter * diameter));
    throw invalid(name, std::string("outline is too thin to mesh (area ") + ratio +
                            " of its diameter squared, below 1e-7: a sliver far thinner than it is long)");
  }

  // Points closer than 1e-9 of the outline's size (an edge, or a corner by another edge) make
  // CGAL's inexact constructions split an edge into itself without end: a fuzz mutant with a
  // 2e-319 edge stalled one refinement step for minutes. The clearance test is O(n^2), so it
  // runs for outlines of up to 5000 points; the edge test always.
  {
    const double tiny = 1e-9 * diameter, tiny2 = tiny * tiny;
    const size_t n = P.size();
    for (size_t i = 0; i < n; ++i)
      if (CGAL::squared_distance(P[i], P[(i + 1) % n]) < tiny2)
        throw invalid(name, "outline points " + std::to_string(i) + " and " + std::to_string((i + 1) % n) +
                                " are closer than 1e-9 of its size (remove the near-duplicate point)");
    for (size_t i = 0; i < n && n <= 5000; ++i)
      for (size_t j = 0; j < n; ++j) {
        if (j == i || (j + 1) % n == i) continue;  // the edges at point i
        if (CGAL::squared_distance(P[i], K::Segment_2(P[j], P[(j + 1) % n])) < tiny2)
          throw invalid(name, "outline point " + std::to_string(i) + " lies closer than 1e-9 of its size to edge " +
                                  std::to_string(j) + "-" + std::to_string((j + 1) % n));
      }
  }

  const double size = options.size_bound * diameter;
  // Each equilateral triangle of edge `size` covers sqrt(3)/4 size^2.
  const double expected = std::abs(area) / (0.433 * size * size);
  if (expected > static_cast<double>(kMaxOutlineVertices))
    throw invalid(name, "size_bound " + std::to_string(options.size_bound) + " would need about " +
                            std::to_string(static_cast<long>(expected)) +
                            " triangles; use a larger one");

  const std::size_t budget = std::min<std::size_t>(
      kMaxOutlineVertices,
      std::max<std::size_t>(
          {kMinVertexBudget, static_cast<std::size_t>(20 * expected), 50 * P.size()}));

  CDT cdt;
  cdt.insert_constraint(P.begin(), P.end(), /*close=*/true);
  Mesher mesher(cdt, Criteria(options.shape_bound, size));
  // No seeds: the faces enclosed by constraints (the polygon's interior) are the domain.
  mesher.init();
  while (!mesher.is_refinement_done()) {
    mesher.step_by_step_refine_mesh();
    if (cdt.number_of_vertices() > budget)
      throw invalid(name, "outline meshing needs more than " + std::to_string(budget) +
                              " vertices (features far thinner than size_bound x diameter, "
                              "e.g. a long thin spike)");
  }

  std::map<CDT::Vertex_handle, int> index;
  std::vector<std::array<CDT::Vertex_handle, 3>> faces;
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    if (!f->is_in_domain()) continue;
    faces.push_back({f->vertex(0), f->vertex(1), f->vertex(2)});  // CGAL faces are CCW
    for (int k = 0; k < 3; ++k) index.emplace(f->vertex(k), 0);
  }
  MatrixV V(static_cast<Eigen::Index>(index.size()), 3);
  {
    // Number the vertices in insertion order (CGAL's vertex iterator) for determinism; a map
    // of handles is ordered by address, which is not reproducible across runs.
    int next = 0;
    for (auto v = cdt.finite_vertices_begin(); v != cdt.finite_vertices_end(); ++v) {
      auto it = index.find(v);
      if (it == index.end()) continue;
      it->second = next;
      V.row(next++) << v->point().x(), v->point().y(), 0.0;
    }
  }
  MatrixF F(static_cast<Eigen::Index>(faces.size()), 3);
  for (size_t f = 0; f < faces.size(); ++f)
    for (int k = 0; k < 3; ++k) F(static_cast<Eigen::Index>(f), k) = index.at(faces[f][k]);
  return validate_mesh(V, F, name);
}

namespace {

std::vector<Eigen::Vector2d> read_outline_text(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw IOError(path + ": cannot open file");
  std::vector<Eigen::Vector2d> points;
  std::string line;
  for (long line_no = 1; std::getline(in, line); ++line_no) {
    line = line.substr(0, line.find('#'));
    for (char& c : line)
      if (c == ',' || c == ';') c = ' ';
    std::istringstream iss(line);
    std::vector<std::string> tokens;
    for (std::string t; iss >> t;) tokens.push_back(t);
    if (tokens.empty()) continue;
    if (tokens.size() != 2)
      throw invalid(path,
                    "expected one 'x y' pair per line (line " + std::to_string(line_no) + ")");
    Eigen::Vector2d p;
    for (int c = 0; c < 2; ++c) {
      char* end = nullptr;
      p[c] = std::strtod(tokens[c].c_str(), &end);
      if (*end != '\0')
        throw invalid(path, "not a number: '" + io_detail::printable(tokens[c]) + "' (line " +
                                std::to_string(line_no) + ")");
      if (!std::isfinite(p[c]))
        throw invalid(path, "non-finite coordinate '" + io_detail::printable(tokens[c]) +
                                "' (line " + std::to_string(line_no) + ")");
    }
    points.push_back(p);
  }
  if (points.size() >= 2 && points.back() == points.front()) points.pop_back();
  if (points.size() < 3)
    throw invalid(path,
                  "outline has " + std::to_string(points.size()) + " points, need at least 3");
  return points;
}

// Value of attribute `name` inside the tag text `tag` ("" when absent).
bool svg_attribute(const std::string& tag, const std::string& name, std::string& value) {
  for (size_t pos = 0; (pos = tag.find(name, pos)) != std::string::npos; pos += name.size()) {
    const bool starts_word = pos > 0 && std::isspace(static_cast<unsigned char>(tag[pos - 1]));
    size_t i = pos + name.size();
    while (i < tag.size() && std::isspace(static_cast<unsigned char>(tag[i]))) ++i;
    if (!starts_word || i >= tag.size() || tag[i] != '=') continue;
    ++i;
    while (i < tag.size() && std::isspace(static_cast<unsigned char>(tag[i]))) ++i;
    if (i >= tag.size() || (tag[i] != '"' && tag[i] != '\'')) return false;
    const char quote = tag[i];
    const size_t end = tag.find(quote, i + 1);
    if (end == std::string::npos) return false;
    value = tag.substr(i + 1, end - i - 1);
    return true;
  }
  return false;
}

// Scanner for SVG number lists: numbers separated by whitespace and/or one comma, where
// "1-2" and "1.5.5" are two numbers each.
struct SvgScanner {
  const std::string& s;
  size_t i = 0;
  void skip_separators() {
    while (i < s.size() && (std::isspace(static_cast<unsigned char>(s[i])) || s[i] == ',')) ++i;
  }
  bool at_number() {
    skip_separators();
    if (i >= s.size()) return false;
    const char c = s[i];
    return std::isdigit(static_cast<unsigned char>(c)) || c == '-' || c == '+' || c == '.';
  }
  bool number(double& x) {
    if (!at_number()) return false;
    const char* begin = s.c_str() + i;
    char* end = nullptr;
    x = std::strtod(begin, &end);
    if (end == begin) return false;
    // strtod would also take "infinity", "nan" and hex floats, none of which SVG allows.
    for (const char* p = begin; p < end; ++p)
      if (!(std::isdigit(static_cast<unsigned char>(*p)) || *p == '-' || *p == '+' || *p == '.' ||
            *p == 'e' || *p == 'E'))
        return false;
    i += static_cast<size_t>(end - begin);
    return std::isfinite(x);
  }
};

std::vector<Eigen::Vector2d> parse_svg_points(const std::string& path, const std::string& text) {
  SvgScanner sc{text};
  std::vector<double> values;
  double x;
  while (sc.number(x)) values.push_back(x);
  sc.skip_separators();
  if (sc.i != text.size())
    throw invalid(path,
                  "bad number in <polygon points> (at character " + std::to_string(sc.i) + ")");
  if (values.size() % 2 != 0) throw invalid(path, "odd number of coordinates in <polygon points>");
  std::vector<Eigen::Vector2d> points;
  for (size_t k = 0; k + 1 < values.size(); k += 2) points.emplace_back(values[k], values[k + 1]);
  return points;
}

// Path data with straight segments only: M/L/H/V/Z, absolute and relative.
std::vector<Eigen::Vector2d> parse_svg_path(const std::string& path, const std::string& d) {
  SvgScanner sc{d};
  std::vector<Eigen::Vector2d> points;
  Eigen::Vector2d cur(0, 0), start(0, 0);
  char command = 0;
  bool closed = false;
  auto where = [&] { return " (path character " + std::to_string(sc.i) + ")"; };
  while (true) {
    sc.skip_separators();
    if (sc.i >= d.size()) break;
    const char c = d[sc.i];
    if (std::isalpha(static_cast<unsigned char>(c))) {
      ++sc.i;
      if (std::string("CcSsQqTtAa").find(c) != std::string::npos)
        throw invalid(path, std::string("curved path segments are not supported ('") + c +
                                "' command)" + where());
      if (std::string("MmLlHhVvZz").find(c) == std::string::npos)
        throw invalid(path, std::string("unknown path command '") + c + "'" + where());
      if (closed && c != 'Z' && c != 'z')
        throw invalid(path,
                      "path has several subpaths; only one closed outline is supported" + where());
      if ((c == 'M' || c == 'm') && !points.empty())
        throw invalid(path,
                      "path has several subpaths; only one closed outline is supported" + where());
      if (c == 'Z' || c == 'z') {
        if (points.empty()) throw invalid(path, "path closes before it starts" + where());
        closed = true;
        cur = start;
        command = 0;
        continue;
      }
      if (command == 0 && c != 'M' && c != 'm')
        throw invalid(path, "path does not start with a moveto" + where());
      command = c;
    } else if (command == 0) {
      throw invalid(path, "path data without a command" + where());
    }
    // One set of arguments for the current command (commands repeat implicitly).
    double a = 0, b = 0;
    const bool relative = std::islower(static_cast<unsigned char>(command));
    switch (std::toupper(static_cast<unsigned char>(command))) {
      case 'M':
      case 'L':
        if (!sc.number(a) || !sc.number(b))
          throw invalid(path, "bad coordinates in path" + where());
        cur = relative ? Eigen::Vector2d(cur + Eigen::Vector2d(a, b)) : Eigen::Vector2d(a, b);
        if (command == 'M' || command == 'm') {
          start = cur;
          command = command == 'M' ? 'L' : 'l';  // later pairs are implicit linetos
        }
        break;
      case 'H':
        if (!sc.number(a)) throw invalid(path, "bad coordinate in path" + where());
        cur.x() = relative ? cur.x() + a : a;
        break;
      case 'V':
        if (!sc.number(a)) throw invalid(path, "bad coordinate in path" + where());
        cur.y() = relative ? cur.y() + a : a;
        break;
    }
    points.push_back(cur);
  }
  if (!closed) throw invalid(path, "outline path is not closed (no 'Z' at the end)");
  if (points.size() >= 2 && points.back() == points.front()) points.pop_back();
  return points;
}

std::vector<Eigen::Vector2d> read_outline_svg(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IOError(path + ": cannot open file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  // The first <polygon> or <path> element, skipping comments.
  size_t pos = 0;
  while (true) {
    pos = text.find('<', pos);
    if (pos == std::string::npos) throw invalid(path, "no <polygon> or <path> element found");
    if (text.compare(pos, 4, "<!--") == 0) {
      const size_t end = text.find("-->", pos);
      if (end == std::string::npos) throw invalid(path, "unterminated comment");
      pos = end + 3;
      continue;
    }
    const bool is_polygon = text.compare(pos, 8, "<polygon") == 0 && pos + 8 < text.size() &&
                            std::isspace(static_cast<unsigned char>(text[pos + 8]));
    const bool is_path = text.compare(pos, 5, "<path") == 0 && pos + 5 < text.size() &&
                         std::isspace(static_cast<unsigned char>(text[pos + 5]));
    if (!is_polygon && !is_path) {
      ++pos;
      continue;
    }
    const size_t end = text.find('>', pos);
    if (end == std::string::npos) throw invalid(path, "unterminated element");
    const std::string tag = text.substr(pos, end - pos);
    std::string value;
    std::vector<Eigen::Vector2d> points;
    if (is_polygon) {
      if (!svg_attribute(tag, "points", value))
        throw invalid(path, "<polygon> without a points attribute");
      points = parse_svg_points(path, value);
    } else {
      if (!svg_attribute(tag, "d", value)) throw invalid(path, "<path> without a d attribute");
      points = parse_svg_path(path, value);
    }
    if (points.size() < 3)
      throw invalid(path,
                    "outline has " + std::to_string(points.size()) + " points, need at least 3");
    return points;
  }
}

}  // namespace

// SVG coordinates are used as they are (y down): a mirror image does not change intrinsic
// symmetry, and `transform` attributes are ignored.
std::vector<Eigen::Vector2d> read_outline(const std::string& path) {
  const std::string ext = io_detail::lower_extension(path);
  if (ext != ".txt" && ext != ".svg")
    throw invalid(path, "unknown outline format '" + ext + "' (supported: .txt, .svg)");
  if (io_detail::checked_file_size(path) == 0) throw invalid(path, "empty file");
  return ext == ".txt" ? read_outline_text(path) : read_outline_svg(path);
}

}  // namespace isosym
