// SPDX-License-Identifier: MPL-2.0
// Prints the intrinsic symmetry group of a mesh (or of the built-in pentapus) and its elements.
#include "isosym/baselines.hpp"
#include "isosym/io.hpp"
#include "isosym/shapes.hpp"

#include <cstdio>
#include <exception>

int main(int argc, char** argv) {
  try {
    isosym::TriMesh mesh;
    if (argc > 1) {
      mesh = isosym::read_mesh(argv[1]);
    } else {
      const isosym::GeneratedShape shape = isosym::make_pentapus();
      mesh = isosym::TriMesh(shape.V, shape.F);
    }
    const isosym::SymmetryResult r = isosym::detect_symmetries_with("isosym", mesh);
    std::printf("group %s, %zu symmetries:", r.group.name.c_str(), r.symmetries.size());
    for (const isosym::Symmetry& s : r.symmetries) std::printf(" %s", s.kind.c_str());
    std::printf("\n");
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "symmetry_group: %s\n", e.what());
    return 1;
  }
}
