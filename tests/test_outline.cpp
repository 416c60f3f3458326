// SPDX-License-Identifier: MPL-2.0
// Planar outlines: constrained Delaunay meshing and the .txt / .svg readers.
#include "io_test_helpers.hpp"
#include "isosym/io.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

using namespace isosym;
using isosym::iotest::expect_error;
using isosym::iotest::TempDir;
using isosym::iotest::write_raw;

namespace {

std::vector<Eigen::Vector2d> polygon(std::initializer_list<std::pair<double, double>> pts) {
  std::vector<Eigen::Vector2d> out;
  for (const auto& [x, y] : pts) out.emplace_back(x, y);
  return out;
}

// Properties every outline mesh must have: flat, CCW, a disk (one boundary loop, chi = 1),
// edges no longer than the size bound.
void expect_flat_disk(const TriMesh& m, double area, double max_edge) {
  EXPECT_NEAR(m.total_area(), area, 1e-9);
  EXPECT_EQ(m.V().col(2).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(m.boundary_loops().size(), 1u);
  EXPECT_EQ(m.euler_characteristic(), 1);
  EXPECT_EQ(m.num_components(), 1);
  for (int f = 0; f < m.num_faces(); ++f) {
    const Eigen::Vector3d a = m.V().row(m.F()(f, 0)), b = m.V().row(m.F()(f, 1)),
                          c = m.V().row(m.F()(f, 2));
    EXPECT_GT((b - a).cross(c - a).z(), 0) << "face " << f << " is not counter-clockwise";
  }
  EXPECT_LE(m.edge_lengths().maxCoeff(), max_edge * (1 + 1e-9));
}

}  // namespace

TEST(OutlineMesh, UnitSquare) {
  const auto square = polygon({{0, 0}, {1, 0}, {1, 1}, {0, 1}});
  OutlineMeshOptions o;
  o.size_bound = 0.1;
  const TriMesh m = triangulate_outline(square, "square", o);
  expect_flat_disk(m, 1.0, 0.1 * std::sqrt(2.0));
  EXPECT_GT(m.num_vertices(), 50);
  // Clockwise input gives the same area and CCW faces; a repeated closing point is fine.
  const auto cw = polygon({{0, 0}, {0, 1}, {1, 1}, {1, 0}, {0, 0}});
  expect_flat_disk(triangulate_outline(cw, "cw", o), 1.0, 0.1 * std::sqrt(2.0));
}

TEST(OutlineMesh, LShapeAndDeterminism) {
  const auto L = polygon({{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}});
  const TriMesh m = triangulate_outline(L, "L");
  expect_flat_disk(m, 3.0, 0.02 * std::sqrt(8.0));
  const TriMesh again = triangulate_outline(L, "L");
  EXPECT_EQ(m.V(), again.V());
  EXPECT_EQ(m.F(), again.F());
}

TEST(OutlineMesh, LongCircleAndScale) {
  // 2000-gon: the diameter (rotating calipers) sets the edge bound.
  std::vector<Eigen::Vector2d> circle;
  const int n = 2000;
  for (int i = 0; i < n; ++i)
    circle.emplace_back(std::cos(2 * M_PI * i / n), std::sin(2 * M_PI * i / n));
  OutlineMeshOptions o;
  o.size_bound = 0.1;
  const TriMesh m = triangulate_outline(circle, "circle", o);
  const double polygon_area = 0.5 * n * std::sin(2 * M_PI / n);
  expect_flat_disk(m, polygon_area, 0.2);
  // Tiny and large (but representable) outlines mesh the same way.
  for (double scale : {1e-40, 1e40}) {
    std::vector<Eigen::Vector2d> sq;
    for (const auto& p : polygon({{0, 0}, {1, 0}, {1, 1}, {0, 1}})) sq.push_back(p * scale);
    const TriMesh s = triangulate_outline(sq, "scaled", o);
    EXPECT_NEAR(s.total_area() / (scale * scale), 1.0, 1e-9);
  }
  std::vector<Eigen::Vector2d> far;
  for (const auto& p : polygon({{0, 0}, {1, 0}, {1, 1}, {0, 1}}))
    far.push_back(p + Eigen::Vector2d(1e14, 0));
  expect_error<InvalidInput>([&] { triangulate_outline(far, "far", o); },
                             {"far", "out of the supported range"});
  std::vector<Eigen::Vector2d> huge;
  for (const auto& p : polygon({{0, 0}, {1, 0}, {1, 1}, {0, 1}})) huge.push_back(p * 1e200);
  expect_error<InvalidInput>([&] { triangulate_outline(huge, "huge", o); },
                             {"huge", "out of the supported range"});
}

TEST(OutlineMesh, RejectsBadPolygons) {
  expect_error<InvalidInput>(
      [] {
        triangulate_outline(polygon({{0, 0}, {1, 1}, {1, 0}, {0, 1}}), "bowtie.txt");
      },
      {"bowtie.txt", "self-intersecting", "edge 0-1", "edge 2-3"});
  expect_error<InvalidInput>(
      [] {
        triangulate_outline(polygon({{0, 0}, {1, 0}, {0, 0}}), "two.txt");
      },
      {"two.txt", "need at least 3"});
  expect_error<InvalidInput>(
      [] {
        triangulate_outline(polygon({{0, 0}, {1, 0}, {2, 0}}), "line.txt");
      },
      {"line.txt", "zero area"});
  // A spike doubling back along an edge.
  expect_error<InvalidInput>(
      [] {
        triangulate_outline(polygon({{0, 0}, {2, 0}, {1, 0}, {1, 1}}), "spike.txt");
      },
      {"spike.txt", "self-intersecting"});
  // Touching itself at a vertex (figure eight).
  expect_error<InvalidInput>(
      [] {
        triangulate_outline(
            polygon({{0, 0}, {1, 0}, {1, 1}, {2, 1}, {2, 2}, {1, 2}, {1, 1}, {0, 1}}), "eight");
      },
      {"eight", "self-intersecting"});
  // A spike 10^10 times longer than wide: the angle bound alone would refine without end.
  OutlineMeshOptions coarse;
  coarse.size_bound = 0.25;
  expect_error<InvalidInput>(
      [&] {
        triangulate_outline(polygon({{0, 0}, {2, 0}, {2, 1.5}, {1, 4.3e10}, {0, 2}}), "spike",
                            coarse);
      },
      {"spike", "too thin"});
  // Slivers that crashed CGAL's mesher (2 x 10^8) or stalled it for minutes (2 x 10^10; a fuzz
  // mutant), and ones that run into the vertex budget instead (10^5, 5 x 10^6).
  for (double length : {1e8, 1.1e10})
    expect_error<InvalidInput>([&] { triangulate_outline(polygon({{0, 0}, {2, 0}, {2, length}}), "sliver"); },
                               {"sliver", "too thin"});
  for (double length : {1e5, 5e6})
    expect_error<InvalidInput>([&] { triangulate_outline(polygon({{0, 0}, {2, 0}, {2, length}}), "strip"); },
                               {"strip", "needs more than"});
  // Points closer than double precision can split: an edge of 2e-319 (a fuzz mutant that
  // stalled the mesher) and a corner 1e-12 from another edge.
  expect_error<InvalidInput>(
      [&] { triangulate_outline(polygon({{0, 0}, {2.1e-319, 0}, {2, 1.5}, {1, 1}, {0, 2}}), "short"); },
      {"short", "points 0 and 1 are closer than 1e-9"});
  expect_error<InvalidInput>(
      [&] { triangulate_outline(polygon({{0, 0}, {2, 0}, {2, 2}, {1, 1e-12}, {0, 2}}), "pinch"); },
      {"pinch", "point 3 lies closer than 1e-9 of its size to edge 0-1"});
  // A thin spike on a body is no sliver: the budget stops it.
  expect_error<InvalidInput>(
      [&] { triangulate_outline(polygon({{0, 0}, {1, 0}, {1, 0.5 - 1e-8}, {2, 0.5}, {1, 0.5 + 1e-8}, {1, 1}, {0, 1}}), "thorn"); },
      {"thorn", "needs more than"});
  OutlineMeshOptions tiny;
  tiny.size_bound = 1e-6;
  expect_error<InvalidInput>(
      [&] {
        triangulate_outline(polygon({{0, 0}, {1, 0}, {0, 1}}), "tiny", tiny);
      },
      {"tiny", "size_bound"});
  OutlineMeshOptions sharp;
  sharp.shape_bound = 0.3;
  expect_error<InvalidInput>(
      [&] {
        triangulate_outline(polygon({{0, 0}, {1, 0}, {0, 1}}), "sharp", sharp);
      },
      {"sharp", "shape_bound"});
}

TEST(OutlineRead, TextFile) {
  TempDir dir;
  const std::string p =
      write_raw(dir.file("square.txt"), "# unit square\n0 0\n1 0   # corner\n\n1 1\n0 1\n0 0\n");
  const auto pts = read_outline(p);
  EXPECT_EQ(pts.size(), 4u);  // closing point dropped
  const TriMesh m = read_mesh(p);
  expect_flat_disk(m, 1.0, 0.02 * std::sqrt(2.0));
  write_raw(dir.file("bad.txt"), "0 0\n1 0 3\n1 1\n");
  expect_error<InvalidInput>([&] { read_outline(dir.file("bad.txt")); }, {"bad.txt", "line 2"});
  write_raw(dir.file("nan.txt"), "0 0\n1 nan\n1 1\n");
  expect_error<InvalidInput>([&] { read_outline(dir.file("nan.txt")); },
                             {"nan.txt", "non-finite", "line 2"});
  write_raw(dir.file("bowtie.txt"), "0 0\n1 1\n1 0\n0 1\n");
  expect_error<InvalidInput>([&] { read_mesh(dir.file("bowtie.txt")); },
                             {"bowtie.txt", "self-intersecting"});
  write_raw(dir.file("short.txt"), "0 0\n1 1\n");
  expect_error<InvalidInput>([&] { read_mesh(dir.file("short.txt")); }, {"short.txt", "3"});
  write_raw(dir.file("empty.txt"), "");
  expect_error<InvalidInput>([&] { read_mesh(dir.file("empty.txt")); }, {"empty.txt", "empty"});
}

TEST(OutlineRead, SvgPolygonAndPaths) {
  TempDir dir;
  const std::string head =
      "<?xml version=\"1.0\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\">\n"
      "<!-- <path d=\"M 0 0 C 1 1 2 2 3 3\"/> is only a comment -->\n";
  const std::string poly =
      write_raw(dir.file("poly.svg"), head + "<polygon id='p' points=\"0,0 2,0 2,2 0,2\"/></svg>");
  expect_flat_disk(read_mesh(poly), 4.0, 0.02 * std::sqrt(8.0));
  // Relative commands, H/V, implicit lineto after m, compact numbers.
  const std::string rel =
      write_raw(dir.file("rel.svg"), head + "<path fill='red' d='m0 0 2 0v1h-1V2H0z'/></svg>");
  EXPECT_EQ(read_outline(rel).size(), 6u);
  expect_flat_disk(read_mesh(rel), 3.0, 0.02 * std::sqrt(8.0));
  const std::string abs =
      write_raw(dir.file("abs.svg"), head + "<path d=\"M0,0 L1,0 L1,1 L0,1 Z\"/></svg>");
  expect_flat_disk(read_mesh(abs), 1.0, 0.02 * std::sqrt(2.0));

  const std::string open =
      write_raw(dir.file("open.svg"), head + "<path d=\"M0,0 L1,0 L1,1 L0,1\"/></svg>");
  expect_error<InvalidInput>([&] { read_mesh(open); }, {"open.svg", "not closed"});
  const std::string curve =
      write_raw(dir.file("curve.svg"), head + "<path d=\"M0,0 L1,0 Q 2 2 0 1 Z\"/></svg>");
  expect_error<InvalidInput>([&] { read_mesh(curve); },
                             {"curve.svg", "curved path segments are not supported"});
  const std::string bowtie =
      write_raw(dir.file("bowtie.svg"), head + "<polygon points=\"0,0 1,1 1,0 0,1\"/></svg>");
  expect_error<InvalidInput>([&] { read_mesh(bowtie); }, {"bowtie.svg", "self-intersecting"});
  const std::string two =
      write_raw(dir.file("two.svg"), head + "<path d=\"M0 0 H1 V1 Z M3 3 H4 V4 Z\"/></svg>");
  expect_error<InvalidInput>([&] { read_mesh(two); }, {"two.svg", "subpaths"});
  const std::string none = write_raw(dir.file("none.svg"), head + "<rect/></svg>");
  expect_error<InvalidInput>([&] { read_mesh(none); }, {"none.svg", "no <polygon> or <path>"});
  const std::string odd =
      write_raw(dir.file("odd.svg"), head + "<polygon points=\"0,0 1,0 1\"/></svg>");
  expect_error<InvalidInput>([&] { read_mesh(odd); }, {"odd.svg", "odd number"});
}
