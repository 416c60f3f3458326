// SPDX-License-Identifier: MPL-2.0
// isosym: a thin command-line front end over the isosym library.
#include "cli_common.hpp"

#include <cstdio>
#include <cstdlib>
#include <iostream>
#if defined(__GLIBC__)
#include <malloc.h>
#include <unistd.h>
#endif

int main(int argc, char** argv) {
#if defined(__GLIBC__)
  // OpenMP threads left idle between parallel regions spin (libgomp's default) on the cores
  // the detection's second thread (the eigenbasis) needs; asleep they leave them to it
  // (detect, 21 TOSCA/FAUST 5k shapes: median wall time 0.96 of spinning). libgomp reads the
  // policy when it loads, before main, so the process starts again with it set; a policy the
  // user set is kept, and if the restart fails the run goes on as it is.
  bool restart = std::getenv("OMP_WAIT_POLICY") == nullptr && setenv("OMP_WAIT_POLICY", "passive", 1) == 0;
  // The same restart asks glibc (2.35 on; older ones ignore it) to advise its heap and large
  // blocks onto huge pages, as the distance-map cache does its slabs: the eigenbasis and the
  // spectral refinement's matrices then fault in 2 MB at a time (detect, cat1 5k: page faults
  // 23k -> 13k; compare-detect-times median 0.97). Tunables the user set are kept.
  restart |= std::getenv("GLIBC_TUNABLES") == nullptr && setenv("GLIBC_TUNABLES", "glibc.malloc.hugetlb=1", 1) == 0;
  if (restart) execv("/proc/self/exe", argv);
  // Freed memory stays with the process up to 512 MB, and blocks under 32 MB come from the
  // heap: glibc would otherwise return the detection's many multi-megabyte temporaries (image
  // maps, 2.5 MB at 5k vertices) to the system and fault their pages in again at each use
  // (detect, 5k TOSCA: a quarter fewer page faults, 4-5% less wall time, 20 MB more peak memory).
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
#endif
  using namespace isosym::cli;
  CLI::App app{"isosym: full and partial intrinsic symmetries of non-rigid shapes"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("isosym 0.1.0"));
  add_mesh_commands(app);
  add_detect_commands(app);
  add_asymmetry_command(app);
  add_eval_commands(app);
  add_eval_dataset_command(app);
  add_report_command(app);
  add_space_command(app);
  add_demo_command(app);
  add_partial_commands(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kFailure;
  } catch (const ExitError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return e.code;
  } catch (const isosym::InvalidInput& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kInvalidInput;
  } catch (const isosym::IOError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kOutputError;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kFailure;
  }
  return kOk;
}
