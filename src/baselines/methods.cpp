// SPDX-License-Identifier: MPL-2.0
// One interface over isosym's detector and the baselines.
#include "isosym/baselines.hpp"

namespace isosym {

std::vector<std::string> method_names() {
  return {"isosym", "isosym-gmds", "ovsjanikov", "canonical", "canonical3", "zoomout"};
}

SymmetryResult detect_symmetries_with(const std::string& method, const TriMesh& mesh,
                                      const MethodOptions& options, const ProgressFn& progress) {
  if (method == "isosym-gmds") return detect_symmetries(mesh, options.isosym, progress);
  if (method == "isosym")
    return refine_symmetries_spectrally(mesh, detect_symmetries(mesh, options.isosym, progress),
                                        options.zoomout, progress);
  if (method == "ovsjanikov") return ovsjanikov_symmetries(mesh, options.ovsjanikov, progress);
  if (method == "zoomout") return zoomout_symmetries(mesh, options.zoomout, progress);
  if (method == "canonical" || method == "canonical3") {
    CanonicalFormOptions o = options.canonical;
    if (method == "canonical3") o.dim = 3;
    return canonical_form_symmetries(mesh, o, progress);
  }
  std::string names;
  for (const auto& m : method_names()) names += (names.empty() ? "" : ", ") + m;
  throw InvalidInput("unknown method '" + method + "' (supported: " + names + ")");
}

}  // namespace isosym
