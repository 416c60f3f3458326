// SPDX-License-Identifier: MPL-2.0
// Mesh and array file I/O: malformed files are rejected with one line naming the file and the
// fault; writers round-trip through CGAL's readers; the real data in ../shared reads cleanly.
#include "io_test_helpers.hpp"
#include "isosym/io.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>
#include <random>
#include <sstream>

using namespace isosym;
using isosym::iotest::expect_error;
using isosym::iotest::read_raw;
using isosym::iotest::TempDir;
using isosym::iotest::write_raw;

namespace {

// Two triangles forming a unit square, as OFF text.
const char* kSquareOff = "OFF\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 3\n";

// Closed octahedron with random-looking (but seeded) coordinates that need all 17 digits.
void octahedron(MatrixV& V, MatrixF& F, unsigned seed = 7) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.1, 0.1);
  V.resize(6, 3);
  V << 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1;
  for (int i = 0; i < V.size(); ++i) V.data()[i] += jitter(rng) / 3.0;
  F.resize(8, 3);
  F << 0, 2, 4, 2, 1, 4, 1, 3, 4, 3, 0, 4, 2, 0, 5, 1, 2, 5, 3, 1, 5, 0, 3, 5;
}

MatrixF soup_triangles(const PolygonSoup& soup) {
  MatrixF F(soup.polygons.size(), 3);
  for (size_t f = 0; f < soup.polygons.size(); ++f) {
    EXPECT_EQ(soup.polygons[f].size(), 3u);
    for (int k = 0; k < 3; ++k) F(f, k) = soup.polygons[f][k];
  }
  return F;
}

std::string ply_header_of(const std::string& path) {
  const std::string all = read_raw(path);
  return all.substr(0, all.find("end_header"));
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Rejections.

TEST(IoReject, EmptyFile) {
  TempDir dir;
  for (const char* name : {"empty.off", "empty.ply", "empty.obj"}) {
    const std::string p = write_raw(dir.file(name), "");
    expect_error<InvalidInput>([&] { read_mesh(p); }, {name, "empty"});
  }
  // Only whitespace / comments: not empty on disk, but no mesh either.
  const std::string p = write_raw(dir.file("comments.obj"), "# nothing here\n\n");
  expect_error<InvalidInput>([&] { read_mesh(p); }, {"comments.obj", "no vertices"});
  const std::string q = write_raw(dir.file("blank.off"), "   \n");
  expect_error<InvalidInput>([&] { read_mesh(q); }, {"blank.off", "OFF header"});
}

TEST(IoReject, MissingFileIsIOError) {
  TempDir dir;
  expect_error<IOError>([&] { read_mesh(dir.file("nope.off")); }, {"nope.off", "cannot open"});
  expect_error<IOError>([&] { read_mesh(dir.path().string() + "/sub.off"); }, {"sub.off"});
  std::filesystem::create_directories(dir.path() / "dir.off");
  expect_error<IOError>([&] { read_mesh(dir.file("dir.off")); }, {"dir.off", "not a regular"});
}

TEST(IoReject, UnknownExtension) {
  TempDir dir;
  const std::string p = write_raw(dir.file("mesh.gltf"), kSquareOff);
  expect_error<InvalidInput>([&] { read_mesh(p); }, {"mesh.gltf", "unknown mesh format"});
  expect_error<InvalidInput>([&] { read_polygon_soup(p); }, {"mesh.gltf", "unknown"});
}

TEST(IoReject, TruncatedBinaryPly) {
  TempDir dir;
  MatrixV V;
  MatrixF F;
  octahedron(V, F);
  const std::string full = dir.file("full.ply");
  write_mesh(full, V, F);
  const std::string bytes = read_raw(full);
  const size_t header = bytes.find("end_header\n") + 11;
  // Cut inside the vertex block, inside the face block, and one byte short.
  for (size_t cut : {header + 5, header + 6 * 12 + 20, bytes.size() - 1}) {
    const std::string p =
        write_raw(dir.file("cut" + std::to_string(cut) + ".ply"), bytes.substr(0, cut));
    expect_error<InvalidInput>([&] { read_mesh(p); }, {"cut", ".ply", "truncated"});
  }
}

TEST(IoReject, TruncatedOrOddTextFiles) {
  TempDir dir;
  const std::string off =
      write_raw(dir.file("short.off"), "OFF\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n");
  expect_error<InvalidInput>([&] { read_mesh(off); }, {"short.off", "truncated", "2 faces"});
  const std::string cut = write_raw(dir.file("cut.off"), std::string(kSquareOff).substr(0, 30));
  expect_error<InvalidInput>([&] { read_mesh(cut); }, {"cut.off", "truncated"});
  const std::string word =
      write_raw(dir.file("word.off"), "OFF\n3 1 0\n0 0 0\n1 zero 0\n0 1 0\n3 0 1 2\n");
  expect_error<InvalidInput>([&] { read_mesh(word); }, {"word.off", "'zero'", "line 4"});
  const std::string line = write_raw(dir.file("line.obj"), "v 0 0 0\nv 1 0 0\nl 1 2\n");
  expect_error<InvalidInput>([&] { read_mesh(line); },
                             {"line.obj", "unsupported OBJ statement 'l'", "line 3"});
}

TEST(IoReject, HugeDeclaredCounts) {
  TempDir dir;
  const std::string off = write_raw(dir.file("huge.off"), "OFF\n99999999999 1 0\n0 0 0\n");
  expect_error<InvalidInput>([&] { read_mesh(off); }, {"huge.off"});
  const std::string off2 = write_raw(dir.file("big.off"), "OFF\n200000000 1 0\n0 0 0\n");
  expect_error<InvalidInput>([&] { read_mesh(off2); }, {"big.off", "truncated"});
  const std::string off3 = write_raw(dir.file("int.off"), "OFF\n2000000000 1 0\n0 0 0\n");
  expect_error<InvalidInput>([&] { read_mesh(off3); }, {"int.off", "out of range"});
  const std::string ply = write_raw(
      dir.file("huge.ply"),
      "ply\nformat ascii 1.0\nelement vertex 99999999999\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0\n3 0 0 0\n");
  expect_error<InvalidInput>([&] { read_mesh(ply); }, {"huge.ply", "truncated"});
  const std::string edges =
      write_raw(dir.file("edges.off"), "OFF\n3 1 -2147483648\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  expect_error<InvalidInput>([&] { read_mesh(edges); }, {"edges.off", "out of range"});
  // A face record claiming a billion corners must not allocate them.
  const std::string corners =
      write_raw(dir.file("corners.off"), "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n1000000000 0 1 2\n");
  expect_error<InvalidInput>([&] { read_mesh(corners); }, {"corners.off", "corners"});
}

TEST(IoReject, NonFiniteCoordinates) {
  TempDir dir;
  for (const char* token : {"nan", "inf", "-inf", "1e999"}) {
    const std::string off = write_raw(
        dir.file("nan.off"), std::string("OFF\n3 1 0\n0 0 0\n") + token + " 0 0\n0 1 0\n3 0 1 2\n");
    expect_error<InvalidInput>([&] { read_mesh(off); }, {"nan.off", "non-finite", "line 4"});
    const std::string obj = write_raw(
        dir.file("nan.obj"), std::string("v 0 0 0\nv 0 ") + token + " 0\nv 0 1 0\nf 1 2 3\n");
    expect_error<InvalidInput>([&] { read_mesh(obj); }, {"nan.obj", "non-finite", "line 2"});
    const std::string ply = write_raw(
        dir.file("nan.ply"),
        std::string("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float "
                    "y\nproperty float z\nelement face 1\nproperty list uchar int "
                    "vertex_indices\nend_header\n0 0 0\n0 0 ") +
            token + "\n0 1 0\n3 0 1 2\n");
    expect_error<InvalidInput>([&] { read_mesh(ply); }, {"nan.ply", "non-finite", "line 11"});
  }
  // Binary PLY stores a real NaN: CGAL reads it, validation names the vertex.
  MatrixV V;
  MatrixF F;
  octahedron(V, F);
  V(4, 2) = std::numeric_limits<double>::quiet_NaN();
  const std::string bin = dir.file("nanbin.ply");
  write_mesh(bin, V, F);
  expect_error<InvalidInput>([&] { read_mesh(bin); }, {"nanbin.ply", "non-finite", "vertex 4"});
  V(4, 2) = std::numeric_limits<double>::infinity();
  write_mesh(bin, V, F);
  expect_error<InvalidInput>([&] { read_mesh(bin); }, {"nanbin.ply", "non-finite", "vertex 4"});
}

TEST(IoReject, FaceIndexOutOfRange) {
  TempDir dir;
  const std::string off =
      write_raw(dir.file("idx.off"), "OFF\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 4\n");
  expect_error<InvalidInput>([&] { read_mesh(off); },
                             {"idx.off", "out of range", "face 1", "line 8"});
  const std::string ply = write_raw(
      dir.file("idx.ply"),
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n");
  expect_error<InvalidInput>([&] { read_mesh(ply); }, {"idx.ply", "out of range", "face 0"});
  const std::string neg = write_raw(
      dir.file("neg.ply"),
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n");
  expect_error<InvalidInput>([&] { read_mesh(neg); }, {"neg.ply", "out of range", "-1"});
  // OBJ: one past the end (CGAL lets this through) and far past it (CGAL rejects).
  for (const char* f : {"f 1 2 4\n", "f 1 2 9\n", "f 1 0 2\n"}) {
    const std::string obj =
        write_raw(dir.file("idx.obj"), std::string("v 0 0 0\nv 1 0 0\nv 0 1 0\n") + f);
    expect_error<InvalidInput>([&] { read_mesh(obj); }, {"idx.obj", "out of range"});
  }
}

TEST(IoReject, QuadNeedsTriangulate) {
  TempDir dir;
  const std::string off =
      write_raw(dir.file("quad.off"), "OFF\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n");
  expect_error<InvalidInput>([&] { read_mesh(off); },
                             {"quad.off", "face 0 has 4 corners", "--triangulate"});
  ReadMeshOptions o;
  o.triangulate = true;
  const TriMesh m = read_mesh(off, o);
  EXPECT_EQ(m.num_faces(), 2);
  EXPECT_EQ(m.num_vertices(), 4);
  EXPECT_NEAR(m.total_area(), 1.0, 1e-15);
  const std::string obj =
      write_raw(dir.file("quad.obj"), "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n");
  expect_error<InvalidInput>([&] { read_mesh(obj); }, {"quad.obj", "4 corners"});
  EXPECT_EQ(read_mesh(obj, o).num_faces(), 2);
  const std::string two =
      write_raw(dir.file("two.off"), "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n");
  expect_error<InvalidInput>([&] { read_mesh(two, o); }, {"two.off", "2 corners"});
}

TEST(IoReject, ZeroAreaFace) {
  TempDir dir;
  const std::string off =
      write_raw(dir.file("flat.off"),
                "OFF\n5 3 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0.5 0 0\n3 0 1 2\n3 0 2 3\n3 0 4 1\n");
  expect_error<InvalidInput>([&] { read_mesh(off); }, {"flat.off", "zero-area", "face 2"});
  ReadMeshOptions o;
  o.validation.remove_degenerate = true;
  const TriMesh m = read_mesh(off, o);
  EXPECT_EQ(m.num_faces(), 2);
  EXPECT_EQ(m.num_vertices(), 4);
}

TEST(IoReject, NonManifoldEdge) {
  TempDir dir;
  const std::string off = write_raw(dir.file("fin.off"),
                                    "OFF\n5 3 0\n0 0 0\n1 0 0\n0.5 1 0\n0.5 -1 0\n0.5 0 1\n"
                                    "3 0 1 2\n3 1 0 3\n3 0 1 4\n");
  expect_error<InvalidInput>([&] { read_mesh(off); }, {"fin.off", "non-manifold edge"});
}

TEST(IoReject, TwoComponents) {
  TempDir dir;
  // A unit square (2 faces) and a single far-away triangle.
  const std::string off = write_raw(dir.file("two.off"),
                                    "OFF\n7 3 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n5 0 0\n6 0 0\n5 1 0\n"
                                    "3 0 1 2\n3 0 2 3\n3 4 5 6\n");
  expect_error<InvalidInput>([&] { read_mesh(off); }, {"two.off", "2 connected components"});
  ReadMeshOptions o;
  o.validation.largest_component = true;
  const TriMesh m = read_mesh(off, o);
  EXPECT_EQ(m.num_vertices(), 4);
  EXPECT_EQ(m.num_faces(), 2);
  EXPECT_LE(m.V().col(0).maxCoeff(), 1.0);
}

TEST(IoReject, MalformedPlyHeaders) {
  TempDir dir;
  const std::string body = "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  const std::string good_vertex =
      "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n";
  const std::string good_face = "element face 1\nproperty list uchar int vertex_indices\n";
  struct Case {
    std::string header, keyword;
  };
  const std::vector<Case> cases = {
      {"ply\nformat ascii 1.0\nproperty float x\n" + good_vertex + good_face, "before any element"},
      {"ply\nformat ascii 1.0\nelement vertex 3\nproperty int x\nproperty float y\n"
       "property float z\n" +
           good_face,
       "'x'"},
      {"ply\nformat ascii 1.0\nelement vertex 3\nproperty float y\nproperty float z\n" + good_face,
       "'x'"},
      {"ply\nformat ascii 1.0\n" + good_vertex +
           "element face 1\nproperty list float int "
           "vertex_indices\n",
       "list"},
      {"ply\nformat ascii 1.0\n" + good_vertex +
           "element face 1\nproperty list uchar float "
           "vertex_indices\n",
       "vertex_indices"},
      {"ply\nformat ascii 1.0\n" + good_vertex, "no face element"},
      {"ply\nformat ascii 1.0\n" + good_vertex + "property float red\n" + good_face, "red"},
      {"ply\nformat ascii 1.0\n" + good_vertex + "property double x\n" + good_face, "twice"},
      {"ply\nformat utf8 1.0\n" + good_vertex + good_face, "format"},
      {"plx\nformat ascii 1.0\n" + good_vertex + good_face, "not a PLY"},
      {"ply\nformat ascii 1.0\n" + good_vertex + "elemnt face 1\n", "unknown PLY header"},
      {"ply\nformat ascii 1.0\n" + good_vertex + "element face -1\n", "element"},
  };
  for (size_t i = 0; i < cases.size(); ++i) {
    const std::string name = iotest::numbered("h", i, ".ply");
    const std::string p = write_raw(dir.file(name), cases[i].header + body);
    expect_error<InvalidInput>([&] { read_mesh(p); }, {name, cases[i].keyword});
  }
  const std::string noend =
      write_raw(dir.file("noend.ply"), "ply\nformat ascii 1.0\n" + good_vertex + good_face);
  expect_error<InvalidInput>([&] { read_mesh(noend); }, {"noend.ply", "end_header"});
}

TEST(IoReject, PlyListLengthsAreChecked) {
  TempDir dir;
  const std::string head =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty list int int foo\n"
      "property float y\nproperty float z\nelement face 1\n"
      "property list int int vertex_indices\nend_header\n";
  // A fuzz find: the data ends inside a 32-bit list length, which CGAL then reads from
  // uninitialised memory and tries to allocate.
  const std::string cut = write_raw(dir.file("cut.ply"), head + "1 0 0 0\n0 0 1 0\n1 4 3 1");
  expect_error<InvalidInput>([&] { read_mesh(cut); }, {"cut.ply", "truncated"});
  const std::string ok =
      write_raw(dir.file("ok.ply"), head + "0 0 0 0\n1 1 9 0 0\n0 0 1 0\n3 0 1 2\n");
  EXPECT_EQ(read_mesh(ok).num_faces(), 1);  // 32-bit list lengths still read
  const std::string longlist =
      write_raw(dir.file("long.ply"), head + "0 0 0 0\n1 70000 0 0\n0 0 1 0\n3 0 1 2\n");
  expect_error<InvalidInput>([&] { read_mesh(longlist); },
                             {"long.ply", "list length 70000 out of range", "line 12"});
  const std::string word =
      write_raw(dir.file("word.ply"), head + "0 0 0 0\n1 0 zero 0\n0 0 1 0\n3 0 1 2\n");
  expect_error<InvalidInput>([&] { read_mesh(word); }, {"word.ply", "'zero'", "line 12"});
  // Binary: a corrupt 32-bit length.
  std::string bin =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
      "property float y\nproperty float z\nelement face 1\n"
      "property list int int vertex_indices\nend_header\n";
  bin.append(36, '\0');
  const std::int32_t corners[4] = {0x7fffffff, 0, 1, 2};
  bin.append(reinterpret_cast<const char*>(corners), sizeof corners);
  const std::string b = write_raw(dir.file("len.ply"), bin);
  expect_error<InvalidInput>([&] { read_mesh(b); }, {"len.ply", "corrupt list length"});
}

TEST(IoReject, CorruptColouredOffIsSafe) {
  // COFF vertex lines with too few values used to make CGAL index past them.
  TempDir dir;
  const std::string p =
      write_raw(dir.file("coff.off"), "COFF\n3 1 0\n0 0\n1 0 0 -7\n0 1 0 1 2\n3 0 1 2 -5\n");
  expect_error<InvalidInput>([&] { read_mesh(p); }, {"coff.off"});
  // Well-formed COFF with face colours reads fine.
  const std::string q = write_raw(dir.file("ok.off"),
                                  "COFF\n3 1 0\n0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n"
                                  "0 1 0 0 0 255 255\n3 0 1 2 10 20 30\n");
  EXPECT_EQ(read_mesh(q).num_faces(), 1);
}

// ---------------------------------------------------------------------------------------------
// Accepted variants.

TEST(IoRead, OffVariants) {
  TempDir dir;
  // Comments, a nonzero edge count, counts on the header line, blank lines, CRLF.
  const std::vector<std::string> files = {
      "# comment\nOFF\n# another\n4 2 5\n\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 3\n",
      "OFF 4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 3\n",
      "OFF\r\n4 2 0\r\n0 0 0\r\n1 0 0\r\n1 1 0\r\n0 1 0\r\n3 0 1 2\r\n3 0 2 3\r\n",
      "NOFF\n4 2 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n1 1 0 0 0 1\n0 1 0 0 0 1\n3 0 1 2\n3 0 2 3\n",
  };
  for (size_t i = 0; i < files.size(); ++i) {
    const std::string p = write_raw(dir.file(iotest::numbered("v", i, ".off")), files[i]);
    const TriMesh m = read_mesh(p);
    EXPECT_EQ(m.num_vertices(), 4) << files[i];
    EXPECT_EQ(m.num_faces(), 2) << files[i];
    EXPECT_NEAR(m.total_area(), 1.0, 1e-15);
  }
}

TEST(IoRead, PlyBigEndianAndDoubles) {
  TempDir dir;
  // Hand-made big-endian binary PLY with double coordinates and uint indices.
  std::string data =
      "ply\nformat binary_big_endian 1.0\nelement vertex 3\nproperty double x\n"
      "property double y\nproperty double z\nelement face 1\n"
      "property list uchar uint vertex_indices\nend_header\n";
  auto put_be = [&](const void* p, size_t n) {
    const char* c = static_cast<const char*>(p);
    for (size_t i = 0; i < n; ++i) data += c[n - 1 - i];  // test host is little-endian
  };
  const double coords[9] = {0.1, 0.2, 0.3, 1.0 / 3, 0, 0, 0, 2.0 / 3, 0};
  for (double c : coords) put_be(&c, 8);
  data += static_cast<char>(3);
  for (std::uint32_t i : {0u, 1u, 2u}) put_be(&i, 4);
  const std::string p = write_raw(dir.file("be.ply"), data);
  const PolygonSoup soup = read_polygon_soup(p);
  ASSERT_EQ(soup.V.rows(), 3);
  for (int i = 0; i < 9; ++i) EXPECT_EQ(soup.V(i / 3, i % 3), coords[i]);
  EXPECT_EQ(soup.polygons, (std::vector<std::vector<int>>{{0, 1, 2}}));
}

// ---------------------------------------------------------------------------------------------
// Round trips.

TEST(IoRoundTrip, OffAndObjAreExact) {
  TempDir dir;
  MatrixV V;
  MatrixF F;
  octahedron(V, F);
  for (const char* name : {"m.off", "m.obj", "M.OFF"}) {
    const std::string p = dir.file(name);
    write_mesh(p, V, F);
    const PolygonSoup soup = read_polygon_soup(p);
    EXPECT_EQ(soup.V, V) << name;
    EXPECT_EQ(soup_triangles(soup), F) << name;
    const TriMesh m = read_mesh(p);
    EXPECT_EQ(m.V(), V);
    EXPECT_EQ(m.F(), F);
  }
}

TEST(IoRoundTrip, PlyAsciiAndBinaryToFloatPrecision) {
  TempDir dir;
  MatrixV V;
  MatrixF F;
  octahedron(V, F);
  const MatrixV Vf = V.cast<float>().cast<double>();
  for (bool ascii : {true, false}) {
    const std::string p = dir.file(ascii ? "a.ply" : "b.ply");
    write_mesh(p, V, F, {}, ascii);
    EXPECT_NE(ply_header_of(p).find(ascii ? "format ascii" : "format binary_little_endian"),
              std::string::npos);
    const PolygonSoup soup = read_polygon_soup(p);
    EXPECT_EQ(soup.V, Vf) << "ascii=" << ascii;
    EXPECT_EQ(soup_triangles(soup), F);
  }
}

TEST(IoRoundTrip, PlyCarriesColoursAndQuality) {
  TempDir dir;
  MatrixV V;
  MatrixF F;
  octahedron(V, F);
  MeshAttributes a;
  a.colors.resize(V.rows(), 3);
  a.quality.resize(V.rows());
  for (int v = 0; v < V.rows(); ++v) {
    a.colors.row(v) << static_cast<unsigned char>(40 * v), 255, static_cast<unsigned char>(v);
    a.quality[v] = 0.25 * v;
  }
  for (bool ascii : {true, false}) {
    const std::string p = dir.file(ascii ? "c.ply" : "d.ply");
    write_mesh(p, V, F, a, ascii);
    const std::string header = ply_header_of(p);
    for (const char* prop : {"property uchar red\n", "property uchar green\n",
                             "property uchar blue\n", "property float quality\n"})
      EXPECT_NE(header.find(prop), std::string::npos) << prop;
    const PolygonSoup soup = read_polygon_soup(p);  // the extra properties do not disturb V
    EXPECT_EQ(soup.V, V.cast<float>().cast<double>());
    EXPECT_EQ(soup_triangles(soup), F);
  }
  // Only quality, only colours.
  MeshAttributes q;
  q.quality = a.quality;
  write_mesh(dir.file("q.ply"), V, F, q);
  EXPECT_EQ(ply_header_of(dir.file("q.ply")).find("red"), std::string::npos);
  EXPECT_EQ(read_polygon_soup(dir.file("q.ply")).V.rows(), 6);
  // OFF with colours becomes COFF and still reads back exactly.
  write_mesh(dir.file("c.off"), V, F, a);
  EXPECT_EQ(read_raw(dir.file("c.off")).substr(0, 5), "COFF\n");
  EXPECT_EQ(read_polygon_soup(dir.file("c.off")).V, V);
}

TEST(IoWrite, RejectsBadArgumentsAndFailsCleanly) {
  TempDir dir;
  MatrixV V;
  MatrixF F;
  octahedron(V, F);
  MeshAttributes a;
  a.quality = Eigen::VectorXd::Zero(3);
  expect_error<InvalidInput>([&] { write_mesh(dir.file("x.ply"), V, F, a); }, {"x.ply", "quality"});
  expect_error<InvalidInput>([&] { write_mesh(dir.file("x.stl"), V, F); }, {"x.stl"});
  MatrixF bad = F;
  bad(0, 0) = 6;
  expect_error<InvalidInput>([&] { write_mesh(dir.file("x.off"), V, bad); }, {"out of range"});
  const std::string missing = dir.file("no/such/dir/m.off");
  expect_error<IOError>([&] { write_mesh(missing, V, F); }, {missing});
  expect_error<IOError>([&] { write_text_file(missing, "x"); }, {missing});
  // Overwrites atomically and leaves no temporary behind.
  write_text_file(dir.file("t.txt"), "first");
  write_text_file(dir.file("t.txt"), "second");
  EXPECT_EQ(read_raw(dir.file("t.txt")), "second");
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) {
    ++files;
    EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << e.path();
  }
  EXPECT_EQ(files, 1);
}

// ---------------------------------------------------------------------------------------------
// .npy, index and value files.

TEST(IoNpy, HeaderLayoutAndRoundTrip) {
  TempDir dir;
  MatrixXfR M(3, 5);
  for (int i = 0; i < M.size(); ++i) M.data()[i] = 0.5f * i - 1.0f / 3;
  const std::string p = dir.file("d.npy");
  write_npy(p, M);
  const std::string raw = read_raw(p);
  ASSERT_GE(raw.size(), 10u);
  EXPECT_EQ(raw.substr(0, 8), std::string("\x93NUMPY\x01\x00", 8));
  const size_t len = static_cast<unsigned char>(raw[8]) | (static_cast<unsigned char>(raw[9]) << 8);
  EXPECT_EQ((10 + len) % 64, 0u);
  const std::string header = raw.substr(10, len);
  EXPECT_EQ(header.back(), '\n');
  EXPECT_NE(header.find("'descr': '<f4'"), std::string::npos);
  EXPECT_NE(header.find("'fortran_order': False"), std::string::npos);
  EXPECT_NE(header.find("'shape': (3, 5)"), std::string::npos);
  EXPECT_EQ(raw.size(), 10 + len + 4 * 15);
  EXPECT_EQ(read_npy(p), M);
  // Empty matrix.
  write_npy(dir.file("e.npy"), MatrixXfR(0, 4));
  EXPECT_EQ(read_npy(dir.file("e.npy")).cols(), 4);
}

TEST(IoNpy, ReadsFloat64AndRejectsBadFiles) {
  TempDir dir;
  std::string dict = "{'descr': '<f8', 'fortran_order': False, 'shape': (2, 2), }";
  dict.append(64 - (10 + dict.size() + 1) % 64, ' ');
  dict += '\n';
  std::string data = std::string("\x93NUMPY\x01\x00", 8);
  data += static_cast<char>(dict.size() & 0xff);
  data += static_cast<char>(dict.size() >> 8);
  data += dict;
  for (double v : {1.0, 2.5, -3.0, 4.25}) data.append(reinterpret_cast<const char*>(&v), 8);
  const MatrixXfR M = read_npy(write_raw(dir.file("f8.npy"), data));
  ASSERT_EQ(M.rows(), 2);
  EXPECT_EQ(M(0, 1), 2.5f);
  EXPECT_EQ(M(1, 0), -3.0f);
  expect_error<InvalidInput>([&] { read_npy(write_raw(dir.file("t.npy"), data.substr(0, 80))); },
                             {"t.npy", "truncated"});
  std::string i4 = data;
  i4.replace(i4.find("<f8"), 3, "<i4");
  expect_error<InvalidInput>([&] { read_npy(write_raw(dir.file("i.npy"), i4)); },
                             {"i.npy", "dtype"});
  expect_error<InvalidInput>([&] { read_npy(write_raw(dir.file("x.npy"), "hello world")); },
                             {"x.npy", "magic"});
  expect_error<IOError>([&] { read_npy(dir.file("none.npy")); }, {"none.npy"});
}

TEST(IoIndexFile, RoundTripAndErrors) {
  TempDir dir;
  const std::vector<int> values = {0, 5, 4999, 17};
  write_index_file(dir.file("map.txt"), values);
  EXPECT_EQ(read_raw(dir.file("map.txt")), "0\n5\n4999\n17\n");
  EXPECT_EQ(read_index_file(dir.file("map.txt")), values);
  write_index_file(dir.file("map.vts"), values, 1);
  EXPECT_EQ(read_raw(dir.file("map.vts")), "1\n6\n5000\n18\n");
  EXPECT_EQ(read_index_file(dir.file("map.vts"), 1), values);
  // Several per line, tabs, CRLF, '+' sign.
  write_raw(dir.file("ws.txt"), "1 2\t3\r\n+4\n\n");
  EXPECT_EQ(read_index_file(dir.file("ws.txt")), (std::vector<int>{1, 2, 3, 4}));
  write_raw(dir.file("bad.txt"), "1\n2\n3.5\n");
  expect_error<InvalidInput>([&] { read_index_file(dir.file("bad.txt")); },
                             {"bad.txt", "not an integer", "line 3"});
  write_raw(dir.file("big.txt"), "99999999999\n");
  expect_error<InvalidInput>([&] { read_index_file(dir.file("big.txt")); }, {"big.txt", "line 1"});
  expect_error<IOError>([&] { read_index_file(dir.file("none.txt")); }, {"none.txt"});
}

TEST(IoValueFile, RoundTripsExactly) {
  TempDir dir;
  Eigen::VectorXd v(5);
  v << 0.1, 1.0 / 3, -2.5e-300, 12345678.9, 0;
  write_value_file(dir.file("v.txt"), v);
  std::istringstream in(read_raw(dir.file("v.txt")));
  for (int i = 0; i < v.size(); ++i) {
    std::string line;
    ASSERT_TRUE(std::getline(in, line));
    EXPECT_EQ(std::strtod(line.c_str(), nullptr), v[i]) << line;
  }
}

// ---------------------------------------------------------------------------------------------
// Real data (../shared/data).

TEST(IoRealData, EveryOffAndTheConeReadWithDocumentedCounts) {
  const std::filesystem::path data = std::filesystem::path(ISOSYM_SHARED_DIR) / "data";
  if (!std::filesystem::exists(data)) GTEST_SKIP() << "../shared not found: " << data;
  // (vertices, faces) from ../shared/data/README.md.
  const std::map<std::string, std::pair<int, int>> expected = {
      {"cat0", {5000, 9996}},
      {"cat1", {5000, 9996}},
      {"cat2", {5000, 9996}},
      {"centaur0", {5000, 9996}},
      {"centaur1", {4999, 9994}},
      {"david0", {5000, 9996}},
      {"david1", {5000, 9996}},
      {"dog0", {5000, 9996}},
      {"dog1", {5000, 9996}},
      {"horse0", {5000, 9996}},
      {"horse5", {5000, 9996}},
      {"michael0", {5000, 9996}},
      {"michael1", {5000, 9996}},
      {"victoria0", {5000, 9996}},
      {"victoria1", {5000, 9996}},
      {"wolf0", {4344, 8684}},
      {"wolf1", {4344, 8684}},
      {"8_gorilla_01", {5000, 9996}},
      {"8_gorilla_02", {5000, 9996}},
      {"tr_reg_000", {4999, 9994}},
      {"tr_reg_001", {5000, 9996}},
      {"tr_reg_010", {5000, 9996}},
      {"tr_reg_021", {5001, 9998}},
      {"1", {4706, 9408}},
      {"9", {2639, 5274}},
      {"121", {5944, 11888}},
      {"124", {3101, 6198}},
      {"125", {1343, 2682}},
      {"128", {6164, 12324}},
      {"142", {9802, 19600}},
      {"143", {9270, 18536}},
      {"cone3", {1538, 3072}},
  };
  int checked = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(data)) {
    const std::string ext = entry.path().extension().string();
    if (ext != ".off" && ext != ".obj") continue;
    const std::string stem = entry.path().stem().string();
    SCOPED_TRACE(entry.path().string());
    const PolygonSoup soup = read_polygon_soup(entry.path().string());
    TriMesh mesh;
    ASSERT_NO_THROW(mesh = read_mesh(entry.path().string()));
    EXPECT_EQ(mesh.num_components(), 1);
    EXPECT_EQ(mesh.num_vertices(), soup.V.rows()) << "file has unreferenced vertices";
    const auto it = expected.find(stem);
    ASSERT_NE(it, expected.end()) << "not listed in README: " << stem;
    EXPECT_EQ(soup.V.rows(), it->second.first);
    EXPECT_EQ(static_cast<int>(soup.polygons.size()), it->second.second);
    EXPECT_EQ(mesh.num_faces(), it->second.second);
    ++checked;
  }
  EXPECT_EQ(checked, static_cast<int>(expected.size()));
}

// ---------------------------------------------------------------------------------------------
// STL and unwelded meshes.

// STL stores each triangle's corners; CGAL merges them by position, so both encodings read as
// the welded octahedron (float32 coordinates), a binary file headed "solid" included.
TEST(IoStl, AsciiAndBinaryReadAsTheWeldedMesh) {
  TempDir dir;
  MatrixV V;
  MatrixF F;
  octahedron(V, F);
  const std::vector<std::string> files = {
      write_raw(dir.file("a.stl"), iotest::stl_ascii(V, F)),
      write_raw(dir.file("b.stl"), iotest::stl_binary(V, F)),
      write_raw(dir.file("c.stl"), iotest::stl_binary(V, F, "exported"))};
  for (const std::string& path : files) {
    const TriMesh m = read_mesh(path);
    ASSERT_EQ(m.num_vertices(), 6) << path;
    ASSERT_EQ(m.num_faces(), 8) << path;
    // Vertices in order of first appearance: face 0's corners first.
    for (int k = 0; k < 3; ++k) EXPECT_LT((m.V().row(m.F()(0, k)) - V.row(F(0, k))).norm(), 1e-6) << path;
    EXPECT_NEAR(m.total_area(), TriMesh(V, F).total_area(), 1e-6) << path;
  }
}

TEST(IoStl, MalformedFilesAreRefused) {
  TempDir dir;
  MatrixV V;
  MatrixF F;
  octahedron(V, F);
  std::string binary = iotest::stl_binary(V, F, "exported");
  expect_error<InvalidInput>([&] { read_mesh(write_raw(dir.file("t.stl"), binary.substr(0, 200))); },
                             {"t.stl", "truncated binary STL", "8 triangles"});
  std::string nan = binary;
  const float bad = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(&nan[84 + 50 * 3 + 12 + 4], &bad, 4);  // triangle 3, first corner's y
  expect_error<InvalidInput>([&] { read_mesh(write_raw(dir.file("n.stl"), nan)); }, {"n.stl", "non-finite", "triangle 3"});
  std::string zero = binary.substr(0, 84);
  std::memset(&zero[80], 0, 4);
  expect_error<InvalidInput>([&] { read_mesh(write_raw(dir.file("z.stl"), zero)); }, {"z.stl", "no faces"});
  std::string ascii = iotest::stl_ascii(V, F);
  const size_t at = ascii.find("endloop");
  std::string quad = ascii;
  quad.insert(at, "   vertex 0 0 0\n");
  expect_error<InvalidInput>([&] { read_mesh(write_raw(dir.file("q.stl"), quad)); }, {"q.stl", "facet 0 has 4 vertices"});
  std::string inf = ascii;
  inf.replace(inf.find("vertex ") + 7, 1, "inf ");
  expect_error<InvalidInput>([&] { read_mesh(write_raw(dir.file("i.stl"), inf)); }, {"i.stl", "non-finite", "line 4"});
  expect_error<InvalidInput>([&] { read_mesh(write_raw(dir.file("s.stl"), "solid x\nendsolid x\n")); },
                             {"s.stl", "no faces"});
  expect_error<InvalidInput>([&] { read_mesh(write_raw(dir.file("w.stl"), "hello")); }, {"w.stl", "not an STL"});
  expect_error<InvalidInput>([&] { read_mesh(write_raw(dir.file("u.stl"), ascii.substr(0, ascii.size() / 2))); },
                             {"u.stl", "truncated"});
}

// A mesh written as separate triangles (three fresh vertices each) is no surface until its
// coincident vertices merge: refused with a hint, read as the mesh itself with weld.
TEST(IoWeld, SeparateTrianglesNeedWeld) {
  TempDir dir;
  MatrixV V;
  MatrixF F;
  octahedron(V, F);
  MatrixV Vs(3 * F.rows(), 3);
  MatrixF Fs(F.rows(), 3);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      Vs.row(3 * f + k) = V.row(F(f, k));
      Fs(f, k) = static_cast<int>(3 * f + k);
    }
  // One more triangle that collapses to an edge once merged: dropped.
  MatrixV Vx(Vs.rows() + 3, 3);
  Vx << Vs, V.row(0), V.row(0), V.row(1);
  MatrixF Fx(Fs.rows() + 1, 3);
  Fx << Fs, static_cast<int>(Vs.rows()), static_cast<int>(Vs.rows()) + 1, static_cast<int>(Vs.rows()) + 2;
  const std::string path = dir.file("soup.obj");
  write_mesh(path, Vx, Fx);
  expect_error<InvalidInput>([&] { read_mesh(path); }, {"soup.obj", "repeat another's position", "--weld"});
  ReadMeshOptions weld;
  weld.weld = true;
  const TriMesh m = read_mesh(path, weld);
  ASSERT_EQ(m.num_vertices(), 6);
  ASSERT_EQ(m.num_faces(), 8);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) EXPECT_EQ(m.V().row(m.F()(f, k)), V.row(F(f, k)));
  // A welded mesh is unchanged by weld.
  const std::string whole = dir.file("whole.off");
  write_mesh(whole, V, F);
  const TriMesh same = read_mesh(whole, weld);
  EXPECT_EQ(same.V(), V);
  EXPECT_EQ(same.F(), F);
}
