// SPDX-License-Identifier: MPL-2.0
// Deterministic mutation fuzzing of the mesh readers: every mutant of a small valid OFF, ascii
// PLY, binary PLY, OBJ (and of outline .txt / .svg files) must either read into a valid mesh or
// throw isosym::Error; never crash, hang or throw anything else.
#include "io_test_helpers.hpp"
#include "isosym/eval.hpp"
#include "isosym/io.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <functional>
#include <iostream>
#include <random>
#include <string>
#include <vector>

using namespace isosym;
using isosym::iotest::read_raw;
using isosym::iotest::TempDir;
using isosym::iotest::write_raw;

namespace {

constexpr int kMutantsPerFormat = 300;

// ISOSYM_FUZZ_MUTANTS=N runs N mutants per format (longer hunts, e.g. under ASan);
// ISOSYM_FUZZ_VERBOSE=1 prints every outcome.
int mutants_per_format() {
  const char* env = std::getenv("ISOSYM_FUZZ_MUTANTS");
  return env ? std::max(1, std::atoi(env)) : kMutantsPerFormat;
}
bool verbose() { return std::getenv("ISOSYM_FUZZ_VERBOSE") != nullptr; }

const std::vector<std::string> kTokens = {"99999999999",
                                          "-1",
                                          "nan",
                                          "inf",
                                          "-inf",
                                          "1e308",
                                          "1e999",
                                          "4294967295",
                                          "2147483647",
                                          "-2147483648",
                                          "0",
                                          "3",
                                          "4",
                                          "255",
                                          "1e-320",
                                          "0x1p3",
                                          "#",
                                          "\n",
                                          "\r\n",
                                          " ",
                                          "OFF",
                                          "COFF",
                                          "ply",
                                          "end_header\n",
                                          "element vertex 99999999\n",
                                          "element face 4294967295\n",
                                          "property list int int vertex_indices\n",
                                          "property float x\n",
                                          "property uchar red\n",
                                          "f",
                                          "v",
                                          "f 1 2 99999999999\n",
                                          "f -7 1 2\n",
                                          "99999999999 1 0\n",
                                          "1000000000 0 1 2\n",
                                          "\xff\xff\xff\x7f",
                                          std::string("\0\0\0\0", 4)};

size_t pick(std::mt19937& rng, size_t n) { return n == 0 ? 0 : rng() % n; }

std::string mutate(std::string s, std::mt19937& rng, const std::string& ext) {
  const int ops = 1 + static_cast<int>(rng() % 3);
  for (int op = 0; op < ops; ++op) {
    switch (rng() % 7) {
      case 0: {  // overwrite a few bytes
        const int k = 1 + static_cast<int>(rng() % 4);
        for (int i = 0; i < k && !s.empty(); ++i)
          s[pick(rng, s.size())] = static_cast<char>(rng() % 256);
        break;
      }
      case 1:  // truncate
        s.resize(pick(rng, s.size() + 1));
        break;
      case 2:  // insert a token
        s.insert(pick(rng, s.size() + 1), kTokens[pick(rng, kTokens.size())]);
        break;
      case 3: {  // replace a whitespace-delimited word with a token
        if (s.empty()) break;
        size_t b = pick(rng, s.size());
        while (b > 0 && !std::isspace(static_cast<unsigned char>(s[b - 1]))) --b;
        size_t e = b;
        while (e < s.size() && !std::isspace(static_cast<unsigned char>(s[e]))) ++e;
        s.replace(b, e - b, kTokens[pick(rng, kTokens.size())]);
        break;
      }
      case 4: {  // huge or odd counts in the header
        static const char* counts[] = {
            "99999999999 1 0", "2000000000 8 0", "6 99999999 0", "6 8",
            "-6 8 0",          "6 -8 0",         "0 0 0",        "6 9 0"};
        if (ext == ".off") {
          const size_t b = s.find('\n');
          const size_t e = b == std::string::npos ? b : s.find('\n', b + 1);
          if (e != std::string::npos) s.replace(b + 1, e - b - 1, counts[pick(rng, 8)]);
        } else if (ext == ".ply") {
          static const char* lines[] = {"element vertex 99999999999",
                                        "element vertex 4294967296",
                                        "element face 99999999",
                                        "element vertex 0",
                                        "element face 0",
                                        "element vertex 7"};
          const std::string key = rng() % 2 ? "element vertex" : "element face";
          const size_t b = s.find(key);
          if (b != std::string::npos) s.replace(b, s.find('\n', b) - b, lines[pick(rng, 6)]);
        } else if (ext == ".stl") {
          // a binary triangle count, or an ascii facet of odd corners or values
          static const std::uint32_t counts[] = {0, 1, 7, 9, 0xffffffffu, 0x7fffffffu};
          static const char* facets[] = {"facet normal 0 0 0\nouter loop\nvertex nan 0 0\n",
                                         "facet\nvertex 1 2\nendfacet\n", "endfacet\n",
                                         "facet\nvertex 1e999 0 0\nvertex 0 0 0\nvertex 0 1 0\nendfacet\n"};
          if (s.size() >= 84 && s.compare(0, 5, "solid") == 0 && s.find("facet") == std::string::npos) {
            const std::uint32_t n = counts[pick(rng, 6)];
            std::memcpy(&s[80], &n, 4);
          } else {
            s.insert(pick(rng, s.size() + 1), facets[pick(rng, 4)]);
          }
        } else {
          s.insert(pick(rng, s.size() + 1), "\nf 99999999999 1 2\n");
        }
        break;
      }
      case 5: {  // delete a range
        const size_t b = pick(rng, s.size() + 1);
        s.erase(b, pick(rng, 64));
        break;
      }
      case 6: {  // duplicate a range
        const size_t b = pick(rng, s.size() + 1);
        const std::string chunk = s.substr(b, pick(rng, 64));
        s.insert(pick(rng, s.size() + 1), chunk);
        break;
      }
    }
  }
  return s;
}

// The octahedron in the format of `name` (by extension): written by our writers, or, for
// "obj-normals" and "coff", by hand in the shape other tools write (MeshLab's `f a//a` with `vn`
// lines; COFF with vertex and face colours).
std::string base_file(const TempDir& dir, const std::string& name, bool ascii) {
  if (name == "square.txt") return "# square\n0 0\n2 0\n2 1.5\n1 1\n0 2\n0 0\n";
  if (name == "square.svg")
    return "<svg xmlns=\"http://www.w3.org/2000/svg\">\n<!-- outline -->\n"
           "<path d=\"M 0,0 L 2 0 l 0 1.5 H 1 v 0.5 L 0 2 z\"/>\n"
           "<polygon points=\"0,0 1,0 1,1\"/>\n</svg>\n";
  if (name == "ascii.stl" || name == "binary.stl") {
    MatrixV V(6, 3);
    V << 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1;
    MatrixF F(8, 3);
    F << 0, 2, 4, 2, 1, 4, 1, 3, 4, 3, 0, 4, 2, 0, 5, 1, 2, 5, 3, 1, 5, 0, 3, 5;
    return name == "ascii.stl" ? iotest::stl_ascii(V, F) : iotest::stl_binary(V, F);
  }
  if (name == "normals.obj") {
    std::string s = "# MeshLab-style\n";
    const char* v[] = {"1 0 0", "-1 0 0", "0 1 0", "0 -1 0", "0 0 1", "0 0 -1"};
    for (const char* p : v) s += std::string("vn ") + p + "\nv " + p + "\n";
    const int f[8][3] = {{1, 3, 5}, {3, 2, 5}, {2, 4, 5}, {4, 1, 5},
                         {3, 1, 6}, {2, 3, 6}, {4, 2, 6}, {1, 4, 6}};
    for (const auto& t : f)
      s += "f " + std::to_string(t[0]) + "//" + std::to_string(t[0]) + " " + std::to_string(t[1]) +
           "//" + std::to_string(t[1]) + " " + std::to_string(t[2]) + "//" + std::to_string(t[2]) +
           "\n";
    return s;
  }
  MatrixV V(6, 3);
  V << 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1;
  MatrixF F(8, 3);
  F << 0, 2, 4, 2, 1, 4, 1, 3, 4, 3, 0, 4, 2, 0, 5, 1, 2, 5, 3, 1, 5, 0, 3, 5;
  MeshAttributes colours;
  if (name == "coff.off") {
    colours.colors.resize(6, 3);
    colours.colors.setConstant(200);
  }
  const std::string path = dir.file("base_" + name);
  write_mesh(path, V, F, colours, ascii);
  std::string s = read_raw(path);
  if (name == "coff.off")  // face colours too
    for (size_t pos = 0; (pos = s.find("\n3 ", pos)) != std::string::npos; pos += 4) {
      const size_t end = s.find('\n', pos + 1);
      s.insert(end, " 0.5 0.25 1");
    }
  return s;
}

// Copies a failing mutant out of the test folder (which is removed) for reproduction.
std::string keep_failure(const std::string& path, const std::string& name, int i) {
  const auto kept = std::filesystem::temp_directory_path() /
                    ("isosym_fuzz_failure_" + std::to_string(i) + "_" + name);
  std::filesystem::copy_file(path, kept, std::filesystem::copy_options::overwrite_existing);
  return kept.string();
}

// Reads mutants_per_format() mutants of `base` with `read` (which checks what it reads): each is
// read or refused by an isosym::Error of one line naming the file; some of each must happen.
void fuzz_reader(const TempDir& dir, const std::string& base, const std::string& ext, unsigned seed,
                 const std::function<void(const std::string&, std::mt19937&)>& read) {
  std::mt19937 rng(seed);
  int accepted = 0, rejected = 0;
  for (int i = 0; i < mutants_per_format(); ++i) {
    const std::string path = write_raw(dir.file(iotest::numbered("r", i, ext)), mutate(base, rng, ext));
    try {
      read(path, rng);
      ++accepted;
    } catch (const isosym::Error& e) {
      ++rejected;
      const std::string msg = e.what();
      EXPECT_NE(msg.find(path), std::string::npos) << "message does not name the file: " << msg;
      EXPECT_EQ(msg.find('\n'), std::string::npos) << "message is not one line: " << msg;
    } catch (const std::exception& e) {
      ADD_FAILURE() << ext << " mutant " << i << ": non-isosym exception " << e.what() << "; kept as "
                    << keep_failure(path, "reader" + ext, i);
    }
    std::filesystem::remove(path);
  }
  EXPECT_GT(rejected, 0);
  EXPECT_GT(accepted, 0);
}

// Reads mutants_per_format() mutants of the base file.
void fuzz_format(const std::string& name, bool ascii, unsigned seed) {
  TempDir dir;
  const std::string base = base_file(dir, name, ascii);
  const std::string ext = name.substr(name.rfind('.'));
  const bool outline = ext == ".txt" || ext == ".svg";
  // Outlines are meshed coarsely: the point is the reader and the polygon checks.
  OutlineMeshOptions coarse;
  coarse.size_bound = 0.25;
  auto read = [&](const std::string& path, const ReadMeshOptions& options) {
    return outline ? triangulate_outline(read_outline(path), path, coarse)
                   : read_mesh(path, options);
  };
  ASSERT_GT(read(write_raw(dir.file("check" + ext), base), {}).num_faces(), 0);

  std::mt19937 rng(seed);
  int accepted = 0, rejected = 0;
  const int count = mutants_per_format();
  for (int i = 0; i < count; ++i) {
    const std::string mutant = mutate(base, rng, ext);
    const std::string path = write_raw(dir.file(iotest::numbered("m", i, ext)), mutant);
    ReadMeshOptions options;
    options.triangulate = rng() % 2;
    options.validation.remove_degenerate = rng() % 2;
    options.validation.largest_component = rng() % 2;
    options.weld = rng() % 2;
    const auto start = std::chrono::steady_clock::now();
    try {
      const TriMesh m = read(path, options);
      EXPECT_GT(m.num_vertices(), 0);
      EXPECT_GT(m.num_faces(), 0);
      EXPECT_TRUE(m.V().allFinite());
      EXPECT_GE(m.F().minCoeff(), 0);
      EXPECT_LT(m.F().maxCoeff(), m.num_vertices());
      ++accepted;
      if (verbose()) std::cerr << "accepted " << m.num_vertices() << "/" << m.num_faces() << "\n";
    } catch (const isosym::Error& e) {
      ++rejected;
      const std::string msg = e.what();
      if (verbose()) std::cerr << msg.substr(msg.find(':')) << "\n";
      EXPECT_NE(msg.find(path), std::string::npos) << "message does not name the file: " << msg;
      EXPECT_EQ(msg.find('\n'), std::string::npos) << "message is not one line: " << msg;
    } catch (const std::exception& e) {
      ADD_FAILURE() << name << " mutant " << i << ": non-isosym exception " << e.what()
                    << "; kept as " << keep_failure(path, name, i);
    } catch (...) {
      ADD_FAILURE() << name << " mutant " << i << ": unknown exception; kept as "
                    << keep_failure(path, name, i);
    }
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (seconds >= 10.0)  // a hang, not slowness: Debug and sanitizer builds are slower
      ADD_FAILURE() << name << " mutant " << i << " took " << seconds << " s; kept as "
                    << keep_failure(path, name, i);
    std::filesystem::remove(path);
  }
  EXPECT_GT(rejected, 0);
  ::testing::Test::RecordProperty("accepted", accepted);
  ::testing::Test::RecordProperty("rejected", rejected);
}

}  // namespace

TEST(FuzzParsers, Off) { fuzz_format("m.off", true, 1); }
TEST(FuzzParsers, PlyAscii) { fuzz_format("m.ply", true, 2); }
TEST(FuzzParsers, PlyBinary) { fuzz_format("m.ply", false, 3); }
TEST(FuzzParsers, Obj) { fuzz_format("m.obj", true, 4); }
TEST(FuzzParsers, ObjWithNormals) { fuzz_format("normals.obj", true, 5); }
TEST(FuzzParsers, ColouredOff) { fuzz_format("coff.off", true, 6); }
TEST(FuzzParsers, StlAscii) { fuzz_format("ascii.stl", true, 10); }
TEST(FuzzParsers, StlBinary) { fuzz_format("binary.stl", false, 11); }
TEST(FuzzParsers, OutlineText) { fuzz_format("square.txt", true, 7); }
TEST(FuzzParsers, OutlineSvg) { fuzz_format("square.svg", true, 8); }

// The fixed-curve polyline reader (isosym report reads DIR/fixed_curve_K.obj).
TEST(FuzzParsers, PolylineObj) {
  TempDir dir;
  MatrixV points(5, 3);
  points << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0.5, 0.5, 1;
  const std::vector<std::array<int, 2>> segments = {{0, 1}, {1, 2}, {2, 3}, {3, 0}, {0, 4}};
  const std::string base_path = dir.file("base.obj");
  write_polyline_obj(base_path, points, segments);
  const Polyline back = read_polyline_obj(base_path);
  ASSERT_EQ(back.points.rows(), 5);
  EXPECT_TRUE(back.points.isApprox(points));
  EXPECT_EQ(back.segments, segments);
  fuzz_reader(dir, read_raw(base_path), ".obj", 9, [](const std::string& path, std::mt19937&) {
    const Polyline p = read_polyline_obj(path);
    EXPECT_TRUE(p.points.allFinite());
    for (const auto& s : p.segments)
      for (int e : s) {
        EXPECT_GE(e, 0);
        EXPECT_LT(e, p.points.rows());
      }
  });
}

// Landmark pairs ('a b' per line, detect --pairs): every mutant is read or refused with one
// line naming the file, and what is read is in range.
TEST(FuzzParsers, VertexPairs) {
  TempDir dir;
  const std::string base = "# pairs\n0 1\n\n 3 5 \n2 2\n";
  const std::string base_path = write_raw(dir.file("base.txt"), base);
  ASSERT_EQ(read_vertex_pairs(base_path, 6), (std::vector<std::array<int, 2>>{{0, 1}, {3, 5}, {2, 2}}));
  fuzz_reader(dir, base, ".txt", 10, [](const std::string& path, std::mt19937& rng) {
    for (const auto& pair : read_vertex_pairs(path, 6, static_cast<int>(rng() % 2)))
      for (int v : pair) {
        EXPECT_GE(v, 0);
        EXPECT_LT(v, 6);
      }
  });
}

// Landmark lists ('vertexId [x y z]' per line, --region-seeds and SHREC'07 .vts): every mutant
// is read or refused with one line naming the file, and what is read is in range.
TEST(FuzzParsers, LandmarkList) {
  TempDir dir;
  const std::string base = "0 0.5 0.25 1\n3 -1 2e-3 0\n\n5\n 2 1 1 1 \n";
  const std::string base_path = write_raw(dir.file("base.vts"), base);
  ASSERT_EQ(read_landmark_vertices(base_path, 6), (std::vector<int>{0, 3, 5, 2}));
  fuzz_reader(dir, base, ".vts", 10, [](const std::string& path, std::mt19937& rng) {
    for (int v : read_landmark_vertices(path, 6, static_cast<int>(rng() % 2))) {
      EXPECT_GE(v, 0);
      EXPECT_LT(v, 6);
    }
  });
}
