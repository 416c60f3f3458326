// SPDX-License-Identifier: MPL-2.0
// SHREC'07 landmark orbits (Kim et al.'s symmetry benchmark): does a map send every landmark
// near a landmark of its own orbit?
#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cctype>
#include <charconv>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <numeric>
#include <set>
#include <string>
#include <vector>

#include "isosym/eval.hpp"

namespace isosym {
namespace {

std::vector<std::string> tokens_of(const std::string& line) {
  std::vector<std::string> t;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    const size_t start = i;
    while (i < line.size() && !std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    if (i > start) t.push_back(line.substr(start, i - start));
  }
  return t;
}

bool parse_int(const std::string& s, int& v) {
  const char* b = s.data() + (!s.empty() && s[0] == '+' ? 1 : 0);
  const char* e = s.data() + s.size();
  const auto r = std::from_chars(b, e, v);
  return r.ec == std::errc() && r.ptr == e && b != e;
}

bool parse_double(const std::string& s) {
  char* end = nullptr;
  std::strtod(s.c_str(), &end);
  return !s.empty() && end == s.c_str() + s.size();
}

std::ifstream open_or_throw(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw IOError(path + ": cannot open file");
  return in;
}

std::string at_line(long line_no) { return " (line " + std::to_string(line_no) + ")"; }

// D(a, t) = d(l_a, targets[t]): one full march per landmark (targets may lie anywhere), each
// thread writing its own rows.
Eigen::MatrixXd distances_from_landmarks(const GeodesicSolver& solver, const std::vector<int>& landmarks,
                                         const std::vector<int>& targets) {
  const int n = solver.mesh().num_vertices();
  const int L = static_cast<int>(landmarks.size());
  Eigen::MatrixXd D(L, static_cast<Eigen::Index>(targets.size()));
#pragma omp parallel
  {
    std::vector<double> dist(n);
#pragma omp for schedule(dynamic, 1)
    for (int a = 0; a < L; ++a) {
      solver.distances_from({landmarks[a]}, dist.data());
      for (size_t t = 0; t < targets.size(); ++t) D(a, static_cast<Eigen::Index>(t)) = dist[targets[t]];
    }
  }
  return D;
}

// The landmarks' images under a map.
std::vector<int> landmark_images(const std::vector<int>& map, const LandmarkOrbits& orbits) {
  std::vector<int> images;
  for (int v : orbits.landmarks) images.push_back(map[v]);
  return images;
}

// A map of #V entries whose landmark images are vertices: what the map checks read.
void require_map_on_landmarks(const std::string& who, int n, const std::vector<int>& map,
                              const LandmarkOrbits& orbits) {
  if (static_cast<int>(map.size()) != n)
    throw InvalidInput(who + ": map has " + std::to_string(map.size()) + " entries, the mesh " + std::to_string(n) +
                       " vertices");
  for (size_t l = 0; l < orbits.landmarks.size(); ++l) {
    const int v = orbits.landmarks[l];
    if (v < 0 || v >= n)
      throw InvalidInput(who + ": landmark " + std::to_string(l) + " vertex " + std::to_string(v) +
                         " out of range [0, " + std::to_string(n) + ")");
    if (map[v] < 0 || map[v] >= n)
      throw InvalidInput(who + ": map[" + std::to_string(v) + "] = " + std::to_string(map[v]) + " out of range [0, " +
                         std::to_string(n) + ")");
  }
}

// The checks fit_landmark_permutations and match_landmark_element share.
void require_landmark_permutations(const char* who, const GeodesicSolver& solver, const LandmarkOrbits& orbits,
                                   const std::vector<std::vector<int>>& permutations, double diameter) {
  if (!(diameter > 0)) throw InvalidInput(std::string(who) + ": the diameter must be positive");
  const int L = static_cast<int>(orbits.landmarks.size());
  for (const auto& p : permutations) {
    std::vector<int> seen(L, 0);
    if (static_cast<int>(p.size()) != L)
      throw InvalidInput(std::string(who) + ": a permutation has " + std::to_string(p.size()) + " entries, not " +
                         std::to_string(L));
    for (int x : p)
      if (x < 0 || x >= L || seen[x]++) throw InvalidInput(std::string(who) + ": not a permutation of the landmarks");
  }
  const int n = solver.mesh().num_vertices();
  for (int v : orbits.landmarks)
    if (v < 0 || v >= n) throw InvalidInput(std::string(who) + ": a landmark vertex is out of range");
}

}  // namespace

std::vector<int> read_landmark_vertices(const std::string& path, int num_vertices, int index_base) {
  std::vector<int> vertices;
  std::ifstream in = open_or_throw(path);
  std::string line;
  for (long line_no = 1; std::getline(in, line); ++line_no) {
    const std::vector<std::string> t = tokens_of(line);
    if (t.empty()) continue;
    int v = 0;
    if (!parse_int(t[0], v))
      throw InvalidInput(path + ": expected 'vertexId [x y z]', got '" + t[0] + "'" + at_line(line_no));
    for (size_t i = 1; i < t.size(); ++i)
      if (!parse_double(t[i])) throw InvalidInput(path + ": not a number: '" + t[i] + "'" + at_line(line_no));
    const long long id = static_cast<long long>(v) - index_base;
    if (id < 0 || id >= num_vertices)
      throw InvalidInput(path + ": vertex " + std::to_string(v) + " out of range [" + std::to_string(index_base) +
                         ", " + std::to_string(num_vertices + static_cast<long long>(index_base)) + ")" +
                         at_line(line_no));
    vertices.push_back(static_cast<int>(id));
  }
  if (in.bad()) throw IOError(path + ": read error");
  if (vertices.empty()) throw InvalidInput(path + ": no landmarks");
  return vertices;
}

std::vector<std::array<int, 2>> read_vertex_pairs(const std::string& path, int num_vertices, int index_base) {
  std::vector<std::array<int, 2>> pairs;
  std::ifstream in = open_or_throw(path);
  std::string line;
  for (long line_no = 1; std::getline(in, line); ++line_no) {
    const std::vector<std::string> t = tokens_of(line);
    if (t.empty() || t[0][0] == '#') continue;
    std::array<int, 2> pair{};
    if (t.size() != 2)
      throw InvalidInput(path + ": expected a pair of vertex ids 'a b', got " + std::to_string(t.size()) + " fields" +
                         at_line(line_no));
    for (int i = 0; i < 2; ++i)
      if (!parse_int(t[i], pair[i]))
        throw InvalidInput(path + ": not a vertex id: '" + t[i] + "'" + at_line(line_no));
    for (int& v : pair) {
      const long long id = static_cast<long long>(v) - index_base;
      if (id < 0 || id >= num_vertices)
        throw InvalidInput(path + ": vertex " + std::to_string(v) + " out of range [" + std::to_string(index_base) +
                           ", " + std::to_string(num_vertices + static_cast<long long>(index_base)) + ")" +
                           at_line(line_no));
      v = static_cast<int>(id);
    }
    pairs.push_back(pair);
  }
  if (in.bad()) throw IOError(path + ": read error");
  if (pairs.empty()) throw InvalidInput(path + ": no pairs");
  return pairs;
}

LandmarkOrbits read_landmark_orbits(const std::string& vts_path, const std::string& sym_info_path,
                                    int num_vertices) {
  LandmarkOrbits result;
  result.landmarks = read_landmark_vertices(vts_path, num_vertices);
  const int L = static_cast<int>(result.landmarks.size());

  result.orbit.assign(L, -1);
  {
    std::ifstream in = open_or_throw(sym_info_path);
    std::string line;
    bool fixed_part = false;  // after the first blank line following an orbit
    for (long line_no = 1; std::getline(in, line); ++line_no) {
      const std::vector<std::string> t = tokens_of(line);
      if (t.empty()) {
        if (!result.orbits.empty()) fixed_part = true;
        continue;
      }
      if (!fixed_part) result.orbits.emplace_back();
      for (const std::string& s : t) {
        int l = 0;
        if (!parse_int(s, l))
          throw InvalidInput(sym_info_path + ": not a landmark index: '" + s + "'" +
                             at_line(line_no));
        if (l < 0 || l >= L)
          throw InvalidInput(sym_info_path + ": landmark " + s + " out of range [0, " +
                             std::to_string(L) + ") for " + vts_path + at_line(line_no));
        if (result.orbit[l] >= 0)
          throw InvalidInput(sym_info_path + ": landmark " + s + " listed twice" +
                             at_line(line_no));
        if (fixed_part) result.orbits.emplace_back();
        result.orbit[l] = static_cast<int>(result.orbits.size()) - 1;
        result.orbits.back().push_back(l);
      }
    }
    if (in.bad()) throw IOError(sym_info_path + ": read error");
  }
  // A landmark listed nowhere has no known partner: it can only be checked as fixed.
  for (int l = 0; l < L; ++l)
    if (result.orbit[l] < 0) {
      result.orbit[l] = static_cast<int>(result.orbits.size());
      result.orbits.push_back({l});
    }
  return result;
}

namespace {

// The per-landmark test on D(a, m) = d(l_a, T(l_m)), shared by check_landmark_orbits and
// match_landmark_element (one set of marches for both).
LandmarkCheck orbit_check_from(const Eigen::MatrixXd& D, const LandmarkOrbits& orbits) {
  const int L = static_cast<int>(orbits.landmarks.size());
  LandmarkCheck check;
  check.landmarks = L;
  check.image_landmark.assign(L, -1);
  check.is_identity = true;
  for (int m = 0; m < L; ++m) {
    // Ties (two landmarks on one vertex) go to the landmark itself, then to the lower index.
    int best = m;
    double best_d = D(m, m);
    for (int a = 0; a < L; ++a)
      if (D(a, m) < best_d) {
        best = a;
        best_d = D(a, m);
      }
    check.image_landmark[m] = best;
    if (orbits.orbit[best] == orbits.orbit[m]) ++check.in_orbit;
    if (best != m) check.is_identity = false;
  }
  check.maps_orbits = check.in_orbit == L;
  std::vector<int> hit(L, 0);
  for (int b : check.image_landmark) ++hit[b];
  check.permutes = std::all_of(hit.begin(), hit.end(), [](int h) { return h == 1; });
  return check;
}

// The checks both map tests make, and their distances D(a, m) = d(l_a, T(l_m)).
Eigen::MatrixXd landmark_image_distances(const std::string& who, const GeodesicSolver& solver,
                                         const std::vector<int>& map, const LandmarkOrbits& orbits) {
  const int L = static_cast<int>(orbits.landmarks.size());
  require_map_on_landmarks(who, solver.mesh().num_vertices(), map, orbits);
  if (L == 0) throw InvalidInput(who + ": no landmarks");
  if (static_cast<int>(orbits.orbit.size()) != L)
    throw InvalidInput(who + ": orbit labels do not match the landmarks");
  return distances_from_landmarks(solver, orbits.landmarks, landmark_images(map, orbits));
}

}  // namespace

LandmarkCheck check_landmark_orbits(const GeodesicSolver& solver, const std::vector<int>& map,
                                    const LandmarkOrbits& orbits) {
  return orbit_check_from(landmark_image_distances("check_landmark_orbits", solver, map, orbits), orbits);
}

std::vector<std::vector<int>> shrec07_symmetry_permutations(int shape_class, const LandmarkOrbits& orbits) {
  const int L = static_cast<int>(orbits.landmarks.size());
  std::vector<std::vector<int>> perms;
  std::vector<int> identity(L);
  std::iota(identity.begin(), identity.end(), 0);
  const auto need18 = [&](const char* what) {
    if (L != 18)
      throw InvalidInput(std::string("shrec07_symmetry_permutations: the ") + what + " has 18 landmarks, not " +
                         std::to_string(L));
  };
  if (shape_class == 7) {
    need18("octopus");
    for (int reflect = 0; reflect < 2; ++reflect)
      for (int r = 0; r < 8; ++r) {
        std::vector<int> p = identity;
        for (int k = 0; k < 8; ++k) {
          const int to = reflect ? ((r - k) % 8 + 8) % 8 : (k + r) % 8;
          p[2 * k + 1] = 2 * to + 1;
          p[2 * k + 2] = 2 * to + 2;
        }
        perms.push_back(std::move(p));
      }
  } else if (shape_class == 8) {
    need18("table");
    const int corner[4] = {0, 3, 2, 1};    // counter-clockwise from the top
    const int edge[4] = {15, 16, 17, 14};  // between corner[c] and corner[c + 1]
    for (int reflect = 0; reflect < 2; ++reflect)
      for (int r = 0; r < 4; ++r) {
        std::vector<int> p = identity;
        for (int c = 0; c < 4; ++c) {
          const int to = reflect ? ((r - c) % 4 + 4) % 4 : (c + r) % 4;
          p[corner[c]] = corner[to];
          p[4 + 2 * corner[c]] = 4 + 2 * corner[to];
          p[5 + 2 * corner[c]] = 5 + 2 * corner[to];
          // The edge (c, c+1) goes to (to, to+1) under a rotation, to (to-1, to) under a reflection.
          p[edge[c]] = edge[reflect ? ((to - 1) % 4 + 4) % 4 : to];
        }
        perms.push_back(std::move(p));
      }
  } else {
    bool pairs = !orbits.orbits.empty();
    for (const auto& o : orbits.orbits) pairs = pairs && o.size() <= 2;
    if (!pairs) return perms;
    std::vector<int> swap = identity;
    for (const auto& o : orbits.orbits)
      if (o.size() == 2) {
        swap[o[0]] = o[1];
        swap[o[1]] = o[0];
      }
    perms = {identity, swap};
  }
  return perms;
}

std::vector<LandmarkPermutationFit> fit_landmark_permutations(const GeodesicSolver& solver,
                                                              const LandmarkOrbits& orbits,
                                                              const std::vector<std::vector<int>>& permutations,
                                                              double diameter, double tolerance) {
  require_landmark_permutations("fit_landmark_permutations", solver, orbits, permutations, diameter);
  const int L = static_cast<int>(orbits.landmarks.size());
  const Eigen::MatrixXd D = distances_from_landmarks(solver, orbits.landmarks, orbits.landmarks);
  std::vector<LandmarkPermutationFit> fits;
  for (const auto& p : permutations) {
    double sum = 0;
    for (int i = 0; i < L; ++i)
      for (int j = 0; j < L; ++j)
        if (i != j) sum += std::abs(D(i, j) - D(p[i], p[j]));
    LandmarkPermutationFit f;
    f.permutation = p;
    f.distortion = L > 1 ? sum / (double(L) * (L - 1)) / diameter : 0;
    f.supported = f.distortion <= tolerance;
    fits.push_back(std::move(f));
  }
  return fits;
}

LandmarkElementMatch match_landmark_element(const GeodesicSolver& solver, const std::vector<int>& map,
                                            const LandmarkOrbits& orbits,
                                            const std::vector<std::vector<int>>& permutations, double diameter,
                                            double tolerance, double margin) {
  require_landmark_permutations("match_landmark_element", solver, orbits, permutations, diameter);
  const int L = static_cast<int>(orbits.landmarks.size());
  const Eigen::MatrixXd D = landmark_image_distances("match_landmark_element", solver, map, orbits);
  LandmarkElementMatch match;
  match.check = orbit_check_from(D, orbits);
  double best = std::numeric_limits<double>::infinity(), second = best;
  for (size_t p = 0; p < permutations.size(); ++p) {
    double sum = 0;
    for (int m = 0; m < L; ++m) sum += D(permutations[p][m], m);
    const double e = L > 0 ? sum / L / diameter : 0;
    match.errors.push_back(e);
    if (e < best) {
      second = best;
      best = e;
      match.nearest = static_cast<int>(p);
    } else if (e < second) {
      second = e;
    }
  }
  if (match.nearest < 0) return match;
  match.error = best;
  match.runner_up = std::isfinite(second) ? second : 0;
  const bool clear = !std::isfinite(second) || best <= margin * second;
  if (best <= tolerance && clear) match.element = match.nearest;
  return match;
}

LandmarkMapsScore score_landmark_maps(const GeodesicSolver& solver, const std::vector<std::vector<int>>& maps,
                                      const LandmarkOrbits& orbits, const std::vector<LandmarkPermutationFit>& fits,
                                      double diameter) {
  std::vector<std::vector<int>> perms;
  for (const auto& f : fits) perms.push_back(f.permutation);
  LandmarkMapsScore score;
  std::set<int> realised;
  for (const auto& map : maps) {
    if (perms.empty()) {
      score.checks.push_back(check_landmark_orbits(solver, map, orbits));
      continue;
    }
    score.matches.push_back(match_landmark_element(solver, map, orbits, perms, diameter));
    score.checks.push_back(score.matches.back().check);
    if (score.matches.back().element >= 0) realised.insert(score.matches.back().element);
  }
  score.elements_realised.assign(realised.begin(), realised.end());
  for (int e : realised) score.supported_found += fits[e].supported;
  return score;
}

}  // namespace isosym
