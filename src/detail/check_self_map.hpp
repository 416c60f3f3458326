// SPDX-License-Identifier: MPL-2.0
// The input check every function taking a dense self-map makes.
#pragma once

#include "isosym/common.hpp"

#include <string>
#include <vector>

namespace isosym::detail {

// A dense self-map of n vertices: n entries, each a vertex. `who` opens the message.
inline void check_self_map(const char* who, int n, const std::vector<int>& map) {
  if (static_cast<int>(map.size()) != n)
    throw InvalidInput(std::string(who) + ": the map has " + std::to_string(map.size()) + " entries, the mesh " +
                       std::to_string(n) + " vertices");
  for (int g : map)
    if (g < 0 || g >= n) throw InvalidInput(std::string(who) + ": image " + std::to_string(g) + " out of range");
}

}  // namespace isosym::detail
