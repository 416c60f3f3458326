// SPDX-License-Identifier: MPL-2.0
// Helpers for the I/O, validation, outline and fuzz tests: per-test temporary folders, raw
// file writing and "rejected with this message" checks.
#pragma once

#include "isosym/common.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cctype>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace isosym::iotest {

/// A fresh folder under the system temp dir, unique per test and process, removed at the end.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = std::string(info->test_suite_name()) + "_" + info->name();
    for (char& c : name)
      if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
    path_ = std::filesystem::temp_directory_path() /
            ("isosym_" + name + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  std::string file(const std::string& name) const { return (path_ / name).string(); }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

/// prefix + i + suffix, built by appending (GCC 12 warns falsely on "literal" + std::string).
inline std::string numbered(const std::string& prefix, size_t i, const std::string& suffix) {
  std::string s = prefix;
  s += std::to_string(i);
  s += suffix;
  return s;
}

inline std::string write_raw(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return path;
}

inline std::string read_raw(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

/// Runs `fn` and checks it throws exactly `E` (or a subclass) whose one-line message contains
/// every string in `needles`.
template <typename E, typename Fn>
void expect_error(Fn&& fn, std::initializer_list<std::string> needles) {
  try {
    fn();
    ADD_FAILURE() << "expected an exception containing '" << *needles.begin() << "'";
  } catch (const E& e) {
    const std::string msg = e.what();
    for (const auto& n : needles)
      EXPECT_NE(msg.find(n), std::string::npos) << "message '" << msg << "' lacks '" << n << "'";
    EXPECT_EQ(msg.find('\n'), std::string::npos) << "message is not one line: " << msg;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "wrong exception type: " << e.what();
  }
}

/// The triangles of (V, F) as an ascii STL (each corner written out, as STL does).
inline std::string stl_ascii(const MatrixV& V, const MatrixF& F) {
  std::ostringstream s;
  s.precision(9);
  s << "solid test\n";
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    s << " facet normal 0 0 0\n  outer loop\n";
    for (int k = 0; k < 3; ++k)
      s << "   vertex " << V(F(f, k), 0) << ' ' << V(F(f, k), 1) << ' ' << V(F(f, k), 2) << '\n';
    s << "  endloop\n endfacet\n";
  }
  s << "endsolid test\n";
  return s.str();
}

/// The same as a binary STL (float32, little endian) under an 80-byte `header`, which many
/// exporters begin with "solid".
inline std::string stl_binary(const MatrixV& V, const MatrixF& F, const std::string& header = "solid binary") {
  std::string s = header;
  s.resize(80, ' ');
  const auto put = [&](const void* p, size_t n) { s.append(static_cast<const char*>(p), n); };
  const std::uint32_t n = static_cast<std::uint32_t>(F.rows());
  put(&n, 4);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const float normal[3] = {0, 0, 0};
    put(normal, sizeof normal);
    for (int k = 0; k < 3; ++k)
      for (int c = 0; c < 3; ++c) {
        const float x = static_cast<float>(V(F(f, k), c));
        put(&x, 4);
      }
    s.append(2, '\0');
  }
  return s;
}

/// Exit code, stdout and stderr of one run of the CLI (ISOSYM_CLI_PATH) with `args`; stderr
/// goes through `dir`/err.txt.
struct CliRun {
  int code = -1;
  std::string out, err;
};
/// `env`: arguments of env(1) before the command, e.g. "-u VAR" or "VAR=value".
inline CliRun run_cli(const std::string& args, const TempDir& dir, const std::string& env = "") {
  CliRun r;
  const std::string command = (env.empty() ? std::string() : "env " + env + " ") + std::string(ISOSYM_CLI_PATH) +
                              " " + args + " 2>" + dir.file("err.txt");
  FILE* p = popen(command.c_str(), "r");
  char buf[4096];
  for (size_t got; (got = fread(buf, 1, sizeof buf, p)) > 0;) r.out.append(buf, got);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.err = read_raw(dir.file("err.txt"));
  return r;
}

}  // namespace isosym::iotest
