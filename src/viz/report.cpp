// SPDX-License-Identifier: MPL-2.0
// The HTML report of a result folder: gathers report.json / space.json / partial.json and
// their per-vertex files into base64 typed arrays in .js files next to a small page that the
// bundled three.js viewer (web/) fills in.
#include "isosym/report.hpp"

#include "io/file_util.hpp"
#include "isosym/io.hpp"
#include "isosym/sampling.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <sstream>

#include <unistd.h>

#ifndef ISOSYM_WEB_BUILD_DIR
#define ISOSYM_WEB_BUILD_DIR ""
#endif
#ifndef ISOSYM_WEB_INSTALL_DIR
#define ISOSYM_WEB_INSTALL_DIR ""
#endif

namespace isosym {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

constexpr const char* kDataDir = "report_files";

json read_json_file(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw IOError(path.string() + ": cannot open file");
  try {
    return json::parse(in);
  } catch (const json::exception& e) {
    throw InvalidInput(path.string() + ": not valid JSON (" + e.what() + ")");
  }
}

std::vector<float> read_float_file(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw InvalidInput(path.string() + ": cannot open file");
  std::vector<float> values;
  std::string token;
  while (in >> token) {
    char* end = nullptr;
    const double v = std::strtod(token.c_str(), &end);
    if (end == token.c_str() || *end != '\0')
      throw InvalidInput(path.string() + ": not a number: '" + io_detail::printable(token) + "'");
    values.push_back(static_cast<float>(v));
  }
  return values;
}

template <class T>
std::string b64(const std::vector<T>& v) {
  return base64_encode(v.data(), v.size() * sizeof(T));
}

// Indices as the smallest unsigned type that holds them (-1 becomes the type's maximum).
json index_array(const std::vector<int>& values, int n) {
  if (n < 65535) {
    std::vector<uint16_t> u(values.size());
    for (size_t i = 0; i < values.size(); ++i) u[i] = values[i] < 0 ? 65535 : uint16_t(values[i]);
    return {{"type", "u16"}, {"data", b64(u)}};
  }
  std::vector<uint32_t> u(values.size());
  for (size_t i = 0; i < values.size(); ++i) u[i] = values[i] < 0 ? 0xffffffffu : uint32_t(values[i]);
  return {{"type", "u32"}, {"data", b64(u)}};
}

json float_array(const std::vector<float>& values) { return {{"type", "f32"}, {"data", b64(values)}}; }

// Writes a data file that registers `value` under `key` when its <script> runs.
void write_data_script(const fs::path& path, const std::string& key, const json& value) {
  io_detail::write_atomically(path.string(), [&](std::ostream& out) {
    out << "(window.ISOSYM_DATA = window.ISOSYM_DATA || {})[" << json(key).dump()
        << "] = " << value.dump() << ";\n";
  });
}

std::string html_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

// The mesh of a result folder: the identity's PLY written by detect, else a "mesh.file"
// named in one of the result files (as given, then relative to the folder).
bool load_folder_mesh(const fs::path& dir, const std::vector<const json*>& docs, TriMesh& mesh,
                      std::string& name) {
  std::vector<fs::path> tries;
  for (const json* d : docs) {
    if (!d) continue;
    if (d->contains("symmetries") && (*d)["symmetries"].is_array() && !(*d)["symmetries"].empty() &&
        (*d)["symmetries"][0].contains("ply"))
      tries.push_back(dir / (*d)["symmetries"][0]["ply"].get<std::string>());
  }
  std::string named;
  for (const json* d : docs) {
    if (!d || !d->contains("mesh") || !(*d)["mesh"].is_object() || !(*d)["mesh"].contains("file"))
      continue;
    const fs::path f = (*d)["mesh"]["file"].get<std::string>();
    if (named.empty()) named = f.filename().string();
    tries.push_back(f);
    if (f.is_relative()) tries.push_back(dir / f);
  }
  for (const auto& p : tries) {
    std::error_code ec;
    if (!fs::is_regular_file(p, ec)) continue;
    mesh = read_mesh(p.string());
    name = named.empty() ? p.filename().string() : named;
    return true;
  }
  return false;
}

std::vector<std::string> viewer_candidates(const ReportOptions& options) {
  std::vector<std::string> c;
  if (!options.viewer_dir.empty()) return {options.viewer_dir};
  if (const char* env = std::getenv("ISOSYM_WEB_DIR"); env && *env) c.push_back(env);
  if (*ISOSYM_WEB_BUILD_DIR) c.push_back(ISOSYM_WEB_BUILD_DIR);
  if (*ISOSYM_WEB_INSTALL_DIR) c.push_back(ISOSYM_WEB_INSTALL_DIR);
  // An install moved elsewhere (cmake --install --prefix P): P/bin/isosym finds P/share/isosym/web.
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) c.push_back((exe.parent_path().parent_path() / "share" / "isosym" / "web").string());
  return c;
}

std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

}  // namespace

std::string base64_encode(const void* data, size_t size) {
  static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const auto* p = static_cast<const unsigned char*>(data);
  std::string out;
  out.reserve((size + 2) / 3 * 4);
  size_t i = 0;
  for (; i + 2 < size; i += 3) {
    const unsigned v = (p[i] << 16) | (p[i + 1] << 8) | p[i + 2];
    out += table[(v >> 18) & 63];
    out += table[(v >> 12) & 63];
    out += table[(v >> 6) & 63];
    out += table[v & 63];
  }
  if (i + 1 == size) {
    const unsigned v = p[i] << 16;
    out += table[(v >> 18) & 63];
    out += table[(v >> 12) & 63];
    out += "==";
  } else if (i + 2 == size) {
    const unsigned v = (p[i] << 16) | (p[i + 1] << 8);
    out += table[(v >> 18) & 63];
    out += table[(v >> 12) & 63];
    out += table[(v >> 6) & 63];
    out += '=';
  }
  return out;
}

Eigen::Matrix<unsigned char, Eigen::Dynamic, 3, Eigen::RowMajor> correspondence_colors(
    const GeodesicSolver& solver) {
  const int n = solver.mesh().num_vertices();
  Eigen::Matrix<unsigned char, Eigen::Dynamic, 3, Eigen::RowMajor> C(n, 3);
  const int k = std::min(3, n);
  FarthestPointOptions fo;
  const FarthestPointSamples fps = farthest_point_samples(solver, k, fo);
  for (int c = 0; c < 3; ++c) {
    const int row = std::min(c, k - 1);
    const double dmax = std::max(1e-12, double(fps.maps.row(row).maxCoeff()));
    for (int v = 0; v < n; ++v) {
      // One and a half periods per channel, phase-shifted: nearby regions stay distinct.
      const double t = 0.5 + 0.5 * std::cos(2 * M_PI * (1.5 * fps.maps(row, v) / dmax + c / 3.0));
      C(v, c) = static_cast<unsigned char>(std::lround(30 + 215 * t));
    }
  }
  return C;
}

std::string find_viewer_dir(const ReportOptions& options) {
  for (const auto& d : viewer_candidates(options)) {
    std::error_code ec;
    if (fs::is_regular_file(fs::path(d) / "viewer.js", ec)) return d;
  }
  return "";
}

ReportResult write_report(const std::string& dir_string, const ReportOptions& options) {
  const fs::path dir(dir_string);
  ReportResult result;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InvalidInput(dir_string + ": not a folder");
  const bool has_report = fs::is_regular_file(dir / "report.json", ec);
  const bool has_space = fs::is_regular_file(dir / "space.json", ec);
  const bool has_partial = fs::is_regular_file(dir / "partial.json", ec);
  if (!has_report && !has_space && !has_partial)
    throw InvalidInput(dir_string +
                       ": no report.json, space.json or partial.json (run isosym detect, space "
                       "or partial with --out on this folder first)");
  json report = has_report ? read_json_file(dir / "report.json") : json();
  json space = has_space ? read_json_file(dir / "space.json") : json();
  json partial = has_partial ? read_json_file(dir / "partial.json") : json();

  TriMesh mesh;
  std::string mesh_name;
  const bool has_mesh = load_folder_mesh(dir, {has_report ? &report : nullptr,
                                               has_space ? &space : nullptr,
                                               has_partial ? &partial : nullptr},
                                         mesh, mesh_name);
  const int n = has_mesh ? mesh.num_vertices() : 0;
  // The data folder is the report's own: clear it so no file of an earlier report lingers.
  fs::remove_all(dir / kDataDir, ec);
  fs::create_directories(dir / kDataDir, ec);
  if (ec) throw IOError((dir / kDataDir).string() + ": cannot create folder (" + ec.message() + ")");
  const auto add_file = [&](const std::string& rel) { result.files.push_back(rel); };
  const auto data_rel = [](const std::string& f) { return std::string(kDataDir) + "/" + f; };

  json meta;
  meta["title"] = options.title.empty() ? (mesh_name.empty() ? dir.filename().string() : mesh_name)
                                        : options.title;
  meta["isosym_version"] = "0.1.0";
  meta["has_mesh"] = has_mesh;

  // Mesh: positions, faces, base colours.
  if (has_mesh) {
    std::vector<float> P(size_t(n) * 3);
    for (int v = 0; v < n; ++v)
      for (int c = 0; c < 3; ++c) P[3 * v + c] = static_cast<float>(mesh.V()(v, c));
    std::vector<uint32_t> Fi(size_t(mesh.num_faces()) * 3);
    for (int f = 0; f < mesh.num_faces(); ++f)
      for (int c = 0; c < 3; ++c) Fi[3 * f + c] = static_cast<uint32_t>(mesh.F()(f, c));
    const GeodesicSolver solver(mesh);
    const auto C = correspondence_colors(solver);
    std::vector<uint8_t> Cb(C.data(), C.data() + C.size());
    json m = {{"vertices", n},
              {"faces", mesh.num_faces()},
              {"positions", float_array(P)},
              {"indices", {{"type", "u32"}, {"data", b64(Fi)}}},
              {"colors", {{"type", "u8"}, {"data", b64(Cb)}}}};
    write_data_script(dir / kDataDir / "mesh.js", "mesh", m);
    add_file(data_rel("mesh.js"));
    meta["mesh"] = {{"name", mesh_name}, {"vertices", n}, {"faces", mesh.num_faces()},
                    {"area", mesh.total_area()}};
  }

  // Region labels (detect --regions / --region-seeds), for the paired-regions view.
  if (has_report && has_mesh && report.contains("region_labels")) {
    const fs::path file = dir / report["region_labels"].get<std::string>();
    if (fs::is_regular_file(file, ec)) {
      const std::vector<int> labels = read_index_file(file.string());
      if (int(labels.size()) != n)
        throw InvalidInput(file.string() + ": " + std::to_string(labels.size()) +
                           " region labels for a mesh of " + std::to_string(n) + " vertices");
      const int top = labels.empty() ? 0 : *std::max_element(labels.begin(), labels.end());
      write_data_script(dir / kDataDir / "regions.js", "regions", {{"labels", index_array(labels, top + 1)}});
      add_file(data_rel("regions.js"));
      meta["regions"] = {{"data", data_rel("regions.js")}};
    }
  }

  // Symmetries (detect): per-symmetry map + asymmetry in their own lazily loaded files.
  if (has_report) {
    json syms = json::array();
    double asym_max = 0;
    const json list = report.value("symmetries", json::array());
    for (size_t k = 0; k < list.size(); ++k) {
      json s = list[k];
      json entry = s;
      for (const char* key : {"map", "asymmetry", "ply"}) entry.erase(key);
      if (has_mesh && s.contains("map")) {
        const std::vector<int> map = read_index_file((dir / s["map"].get<std::string>()).string());
        if (int(map.size()) != n)
          throw InvalidInput((dir / s["map"].get<std::string>()).string() + ": " +
                             std::to_string(map.size()) + " entries for a mesh of " +
                             std::to_string(n) + " vertices");
        for (int v : map)
          if (v < 0 || v >= n)
            throw InvalidInput((dir / s["map"].get<std::string>()).string() +
                               ": vertex index out of range: " + std::to_string(v));
        json data = {{"map", index_array(map, n)}};
        // A per-vertex value file detect wrote (relative to DIR), checked against the mesh.
        const auto values_of = [&](const std::string& rel) {
          const fs::path file = dir / rel;
          std::vector<float> values = read_float_file(file);
          if (int(values.size()) != n)
            throw InvalidInput(file.string() + ": " + std::to_string(values.size()) + " values for a mesh of " +
                               std::to_string(n) + " vertices");
          return values;
        };
        const auto file_of = [&](const json& j) {
          return j.is_object() && j.contains("file") && fs::is_regular_file(dir / j["file"].get<std::string>(), ec);
        };
        if (s.contains("asymmetry") && fs::is_regular_file(dir / s["asymmetry"].get<std::string>(), ec)) {
          const std::vector<float> a = values_of(s["asymmetry"].get<std::string>());
          for (float x : a) asym_max = std::max(asym_max, double(x));
          data["asymmetry"] = float_array(a);
        }
        // The signed area asymmetry and the rigid fit's distances (when detect wrote them).
        if (s.contains("area_asymmetry") && file_of(s["area_asymmetry"]))
          data["area"] = float_array(values_of(s["area_asymmetry"]["file"].get<std::string>()));
        if (s.contains("rigid") && file_of(s["rigid"]))
          data["mirror"] = float_array(values_of(s["rigid"]["file"].get<std::string>()));
        if (s.contains("rigid") && s["rigid"].contains("surface") && file_of(s["rigid"]["surface"]))
          data["surface"] = float_array(values_of(s["rigid"]["surface"]["file"].get<std::string>()));
        // A reflection's fixed curve, as segment end points for the viewer.
        if (s.contains("fixed_curve") && s["fixed_curve"].contains("file")) {
          const fs::path curve_file = dir / s["fixed_curve"]["file"].get<std::string>();
          if (fs::is_regular_file(curve_file, ec)) {
            const Polyline curve = read_polyline_obj(curve_file.string());
            std::vector<float> ends;
            ends.reserve(6 * curve.segments.size());
            for (const auto& seg : curve.segments)
              for (int e : seg)
                for (int c = 0; c < 3; ++c) ends.push_back(static_cast<float>(curve.points(e, c)));
            data["curve"] = float_array(ends);
          }
        }
        const std::string file = "symmetry_" + std::to_string(k) + ".js";
        write_data_script(dir / kDataDir / file, "symmetry_" + std::to_string(k), data);
        add_file(data_rel(file));
        entry["data"] = data_rel(file);
      }
      syms.push_back(entry);
    }
    meta["symmetries"] = syms;
    meta["asymmetry_max"] = asym_max;
    for (const char* key : {"group", "parameters", "timings_s", "method", "coarse_candidates",
                            "refined_candidates"})
      if (report.contains(key)) meta[key] = report[key];
    if (report.contains("mesh")) meta["detect_mesh"] = report["mesh"];
    result.symmetries = static_cast<int>(syms.size());
  }

  if (has_space) {
    meta["space"] = space;
    result.has_space = true;
  }

  // Partial symmetries: membership u and the partial map per Pareto point.
  if (has_partial) {
    json points = json::array();
    const json list = partial.value("points", json::array());
    for (size_t k = 0; k < list.size(); ++k) {
      json p = list[k];
      json entry = p;
      const int index = p.value("index", int(k));
      entry["index"] = index;
      if (has_mesh && p.contains("membership")) {
        json data;
        const auto u = read_float_file(dir / p["membership"].get<std::string>());
        if (int(u.size()) != n)
          throw InvalidInput((dir / p["membership"].get<std::string>()).string() + ": " +
                             std::to_string(u.size()) + " values for a mesh of " +
                             std::to_string(n) + " vertices");
        data["membership"] = float_array(u);
        if (p.contains("map") && fs::is_regular_file(dir / p["map"].get<std::string>(), ec)) {
          const auto map = read_index_file((dir / p["map"].get<std::string>()).string());
          if (int(map.size()) != n)
            throw InvalidInput((dir / p["map"].get<std::string>()).string() + ": " +
                               std::to_string(map.size()) + " entries for a mesh of " +
                               std::to_string(n) + " vertices");
          for (int v : map)
            if (v < -1 || v >= n)
              throw InvalidInput((dir / p["map"].get<std::string>()).string() +
                                 ": vertex index out of range: " + std::to_string(v));
          data["map"] = index_array(map, n);
        }
        const std::string file = "part_" + std::to_string(k) + ".js";
        write_data_script(dir / kDataDir / file, "part_" + std::to_string(k), data);
        add_file(data_rel(file));
        entry["data"] = data_rel(file);
      }
      points.push_back(entry);
    }
    json pj = partial;
    pj["points"] = points;
    meta["partial"] = pj;
    result.parts = static_cast<int>(points.size());
  }

  write_data_script(dir / kDataDir / "meta.js", "meta", meta);
  add_file(data_rel("meta.js"));

  // The viewer bundle (three.js + the page's code) and its style sheet.
  const std::string viewer = find_viewer_dir(options);
  result.viewer_bundled = !viewer.empty();
  if (result.viewer_bundled) {
    for (const char* f : {"viewer.js", "viewer.css"}) {
      const fs::path src = fs::path(viewer) / f;
      if (!fs::is_regular_file(src, ec)) continue;
      fs::copy_file(src, dir / kDataDir / f, fs::copy_options::overwrite_existing, ec);
      if (ec) throw IOError((dir / kDataDir / f).string() + ": cannot write (" + ec.message() + ")");
      add_file(data_rel(f));
    }
  }

  const std::string title = html_escape(meta["title"].get<std::string>());
  std::ostringstream html;
  html << "<!doctype html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
       << "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
       << "<title>isosym: " << title << "</title>\n"
       << "<link rel=\"stylesheet\" href=\"" << kDataDir << "/viewer.css\">\n"
       << "</head>\n<body>\n<div id=\"isosym-app\">\n"
       << "<h1>isosym: " << title << "</h1>\n"
       << "<p id=\"isosym-missing\">";
  if (result.viewer_bundled)
    html << "Loading the viewer&hellip; (if this stays, JavaScript is off)";
  else
    html << "The interactive viewer was not bundled when this report was written: run "
            "<code>bash scripts/install-web.sh</code>, rebuild isosym and run "
            "<code>isosym report " << html_escape(dir.filename().string()) << "</code> again. "
            "The raw results are in report.json, space.json and partial.json.";
  html << "</p>\n</div>\n"
       << "<script src=\"" << kDataDir << "/meta.js\"></script>\n";
  if (has_mesh) html << "<script src=\"" << kDataDir << "/mesh.js\"></script>\n";
  if (result.viewer_bundled) html << "<script src=\"" << kDataDir << "/viewer.js\"></script>\n";
  html << "</body>\n</html>\n";
  write_text_file((dir / "index.html").string(), html.str());
  add_file("index.html");
  result.index_html = (dir / "index.html").string();
  for (const auto& f : result.files) result.bytes += fs::file_size(dir / f, ec);
  return result;
}

PngResult write_report_pngs(const std::string& dir_string, const PngOptions& options) {
  PngResult result;
  const fs::path dir = fs::absolute(dir_string);
  std::error_code ec;
  if (!fs::is_regular_file(dir / "index.html", ec))
    throw InvalidInput(dir_string + ": no index.html (write the report first)");
  if (!fs::is_regular_file(options.chromium, ec)) {
    result.skipped = options.chromium + " not found (install Debian's chromium)";
    return result;
  }
  const json meta_doc = [&] {
    // meta.js is `(...)["meta"] = {json};`: read the JSON back between the first '=' and ';'.
    std::ifstream in(dir / kDataDir / "meta.js");
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string s = ss.str();
    const size_t a = s.find("] = ");
    const size_t b = s.rfind(';');
    if (a == std::string::npos || b == std::string::npos || b <= a)
      throw InvalidInput((dir / kDataDir / "meta.js").string() + ": not a report data file");
    return json::parse(s.substr(a + 4, b - a - 4));
  }();
  std::vector<std::pair<std::string, std::string>> shots;  // file, URL fragment
  const int syms = meta_doc.contains("symmetries") ? int(meta_doc["symmetries"].size()) : 0;
  if (meta_doc.value("has_mesh", false)) {
    for (int k = 0; k < syms; ++k)
      shots.push_back({"symmetry_" + std::to_string(k) + ".png",
                       "shot=viewer&mode=correspondence&symmetry=" + std::to_string(k)});
    if (syms > 1) shots.push_back({"asymmetry_1.png", "shot=viewer&mode=asymmetry&symmetry=1"});
    if (syms > 1) shots.push_back({"area_1.png", "shot=viewer&mode=area&symmetry=1"});
    if (syms > 1 && meta_doc["symmetries"][1].contains("rigid"))
      shots.push_back({"mirror_1.png", "shot=viewer&mode=mirror&symmetry=1"});
    if (syms > 1 && meta_doc["symmetries"][1].contains("rigid") && meta_doc["symmetries"][1]["rigid"].contains("surface"))
      shots.push_back({"surface_1.png", "shot=viewer&mode=surface&symmetry=1"});
    if (syms > 1 && meta_doc.contains("regions"))
      shots.push_back({"regions_1.png", "shot=viewer&mode=regions&symmetry=1"});
    if (meta_doc.contains("partial") && !meta_doc["partial"]["points"].empty())
      shots.push_back({"part_0.png", "shot=viewer&mode=membership&part=0"});
  }
  if (meta_doc.contains("space")) shots.push_back({"space.png", "shot=space"});
  fs::create_directories(dir / "png", ec);
  if (ec) throw IOError((dir / "png").string() + ": cannot create folder (" + ec.message() + ")");
  const fs::path profile =
      fs::temp_directory_path() / ("isosym-chromium-" + std::to_string(::getpid()));
  for (const auto& [file, fragment] : shots) {
    const fs::path out = dir / "png" / file;
    fs::remove(out, ec);
    const std::string url = "file://" + (dir / "index.html").string() + "#" + fragment;
    const std::string cmd =
        "timeout " + std::to_string(options.timeout_s) + " " + shell_quote(options.chromium) +
        " --headless --no-sandbox --disable-gpu --disable-background-networking"
        " --enable-unsafe-swiftshader --hide-scrollbars --virtual-time-budget=5000"
        " --user-data-dir=" + shell_quote(profile.string()) +
        " --window-size=" + std::to_string(options.width) + "," + std::to_string(options.height) +
        " --screenshot=" + shell_quote(out.string()) + " " + shell_quote(url) + " >/dev/null 2>&1";
    const int rc = std::system(cmd.c_str());
    if (rc != 0 || !fs::is_regular_file(out, ec))
      throw IOError(out.string() + ": headless chromium failed to draw the page (exit " +
                    std::to_string(rc) + ")");
    result.files.push_back("png/" + file);
  }
  fs::remove_all(profile, ec);
  return result;
}

}  // namespace isosym
