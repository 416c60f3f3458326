#!/usr/bin/env python3
# SPDX-License-Identifier: MPL-2.0
"""The Python module as a user's script calls it: generated shapes, a real TOSCA mesh when
../shared is there (skipped with a message otherwise), errors as Python exceptions."""
import argparse
import os
import re
import sys
import tempfile

parser = argparse.ArgumentParser()
parser.add_argument("--module-dir", required=True)
parser.add_argument("--shared", default="")
args = parser.parse_args()
sys.path.insert(0, args.module_dir)

import numpy as np  # noqa: E402
import isosym  # noqa: E402

failures = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        failures.append(what)


# The pentapus: all ten elements of D5, each map close to one of the exact symmetries.
V, F, exact = isosym.make_shape("pentapus")
check(V.shape[1] == 3 and F.shape[1] == 3 and V.dtype == np.float64, "make_shape gives n×3 V and m×3 F")
r = isosym.detect(V, F)
check(r["group"]["name"] == "D5", "pentapus group is D5 (got %s)" % r["group"]["name"])
check(len(r["symmetries"]) == 10, "pentapus has 10 symmetries (got %d)" % len(r["symmetries"]))
check(r["symmetries"][0]["kind"] == "identity", "identity first")
check(r["warnings"] == [], "no warnings on the pentapus (got %s)" % r["warnings"])
# A mesh with fewer vertices than samples (a tetrahedron with one corner's three edges alike):
# detected on a subdivided copy, the six maps of D3 reported on its four vertices.
Vt = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=np.float64)
Ft = np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]], dtype=np.int32)
rt = isosym.detect(Vt, Ft)
check(rt["group"]["name"] == "D3" and len(rt["symmetries"]) == 6 and rt["detected_on_vertices"] > 4,
      "tetrahedron: D3 on a subdivided copy (got %s, %d maps, on %d vertices)" %
      (rt["group"]["name"], len(rt["symmetries"]), rt["detected_on_vertices"]))
check(all(sorted(s["map"].tolist()) == [0, 1, 2, 3] for s in rt["symmetries"]), "tetrahedron: maps permute its vertices")
check(isosym.detect(Vt, Ft, subdivide_below=0)["detected_on_vertices"] in (0, 4), "subdivide_below=0: on the mesh itself")
n = V.shape[0]
for s in r["symmetries"]:
    m = s["map"]
    check(m.shape == (n,) and m.min() >= 0 and m.max() < n, "map of %s is a vertex map" % s["kind"])
    # the share of vertices that land exactly on some exact symmetry's image, best match
    best = max(np.mean(m == np.asarray(e)) for e in exact)
    check(best > 0.5, "%s agrees with an exact symmetry on %.0f%% of vertices" % (s["kind"], 100 * best))
# The signed area asymmetry: one value per vertex, zero for the identity, small on the symmetric pentapus.
area_max = max(np.abs(s["area_asymmetry"]).max() for s in r["symmetries"])
check(all(s["area_asymmetry"].shape == (n,) for s in r["symmetries"]) and not r["symmetries"][0]["area_asymmetry"].any()
      and area_max < 0.05, "area asymmetry per vertex, at most %.4f on the pentapus" % area_max)
try:
    isosym.detect(V, F, area_radius=0)
    check(False, "area_radius=0 rejected")
except ValueError as e:
    check("area_radius" in str(e), "area_radius=0 rejected: %s" % e)
# The rigid fit: the pentapus's D5 is extrinsic too, so every partner lies where a rigid motion
# puts it, every vertex (before stray images were mended, two maps had a vertex 0.08 of the
# diameter off); mirrors through planes containing the body's axis (z).
rigid_max = max(s["rigid"]["max_over_diameter"] for s in r["symmetries"][1:])
check("rigid" not in r["symmetries"][0] and rigid_max < 1e-4, "rigid mirror distance at most %.2e of the diameter" % rigid_max)
planes = [s["rigid"]["plane_normal"] for s in r["symmetries"] if s["kind"] == "reflection"]
check(len(planes) == 5 and all(abs(p[2]) < 1e-3 for p in planes), "five mirror planes through the z axis")
check(all(s["rigid"]["mirror_distance"].shape == (n,) and np.allclose(s["rigid"]["linear"] @ s["rigid"]["linear"].T, np.eye(3))
          for s in r["symmetries"][1:]), "orthogonal linear parts, a distance per vertex")
surface_max = max(s["rigid"]["surface_max_over_diameter"] for s in r["symmetries"][1:])
check(all(s["rigid"]["surface_distance"].shape == (n,) for s in r["symmetries"][1:]) and surface_max < 1e-4,
      "mirrored, every vertex on the surface: at most %.2e of the diameter off" % surface_max)
# Its symmetric part moves a noisy copy back towards the clean shape (the same maps, noise
# the ten elements do not share).
rng = np.random.default_rng(3)
noisy = V + rng.normal(0, 0.02, V.shape)
fits = [isosym.rigid_symmetry(noisy, F, s["map"], s["orientation_reversing"], s["kind"] == "reflection", 0)
        for s in r["symmetries"]]
check(all(f["partners"].shape == (n, 3) and f["surface_distance"].shape == (n,) for f in fits)
      and all(f["rms"] > 0.01 and 0 < f["surface_rms"] < f["rms"] for f in fits[1:]),
      "rigid_symmetry on a noisy copy: residuals %.3f-%.3f" % (min(f["rms"] for f in fits[1:]), max(f["rms"] for f in fits[1:])))
sym = isosym.detect(V, F, symmetrize=True)["symmetrized"]
check(sym.shape == V.shape and np.abs(sym - V).max() < 0.1, "symmetrized pentapus stays put (moved at most %.4f)" % np.abs(sym - V).max())
try:
    isosym.rigid_symmetry(V, F, r["symmetries"][1]["map"][:-1])
    check(False, "short map rejected")
except ValueError as e:
    check("map" in str(e), "short map rejected: %s" % e)
kinds = sorted(s["kind"] for s in r["symmetries"])
check(kinds.count("reflection") == 5 and kinds.count("rotation") == 4, "5 reflections, 4 rotations: %s" % kinds)

# Same input, same output.
r2 = isosym.detect(V, F)
check(all(np.array_equal(a["map"], b["map"]) for a, b in zip(r["symmetries"], r2["symmetries"])), "deterministic")

# The kept maps settle (more GMDS steps) unless gmds_settle_iterations=0: the paper's pipeline
# alone (no polish) reports the settled maps' sample distortion, lower than the search left it.
g_settled = isosym.detect(V, F, method="isosym-gmds")
g_plain = isosym.detect(V, F, method="isosym-gmds", gmds_settle_iterations=0)
mean_settled = np.mean([s["distortion_mean"] for s in g_settled["symmetries"][1:]])
mean_plain = np.mean([s["distortion_mean"] for s in g_plain["symmetries"][1:]])
check(g_plain["group"]["name"] == "D5" and mean_settled < mean_plain,
      "settled maps less distorted: %.5f against %.5f" % (mean_settled, mean_plain))
# options= reaches every SymmetryOptions field by name, and overrides the arguments.
o_settled = isosym.detect(V, F, method="isosym-gmds", gmds_settle_iterations=0,
                          options={"gmds_settle_iterations": 30})  # the default
check(all(np.array_equal(a["map"], b["map"]) for a, b in zip(o_settled["symmetries"], g_settled["symmetries"])),
      "options={'gmds_settle_iterations': ...} overrides the argument")
two = isosym.detect(V, F, method="isosym-gmds", options={"max_symmetries": 2, "complete": False})
check(len(two["symmetries"]) == 2, "options={'max_symmetries': 2} keeps 2 maps (got %d)" % len(two["symmetries"]))
for bad, says in [({"nope": 1}, "nope"), ({"samples": "x"}, "must be an int"), ({"samples": 1}, ">= 3"),
                  ({"refine": 1}, "must be a bool"), ({"accept_cap": "0.1"}, "must be a number")]:
    try:
        isosym.detect(V, F, options=bad)
        check(False, "bad options %s rejected" % bad)
    except ValueError as e:
        check(says in str(e), "bad options %s rejected: %s" % (bad, e))
# Every plain field of the C++ SymmetryOptions (as the public header declares it) has its row in
# options=: the unknown-option message lists the known ones.
header = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "include", "isosym", "symmetry.hpp")
with open(header) as f:
    text = f.read()
body = text[text.index("struct SymmetryOptions {"):]
body = body[:body.index("\n};")]
declared = set(re.findall(r"^\s+(?:int|double|bool|unsigned)\s+([a-z_]+)\s*(?:=[^;]*)?;", body, re.M))
try:
    isosym.detect(V, F, options={"no_such_option": 1})
    known = set()
except ValueError as e:
    known = set(n.strip() for n in str(e).split("known:")[1].rstrip(")").split(","))
check(len(declared) >= 38 and declared == known,
      "options= knows every SymmetryOptions field (%d declared; missing %s, extra %s)"
      % (len(declared), sorted(declared - known), sorted(known - declared)))
try:
    isosym.detect(V, F, gmds_settle_iterations=-1)
    check(False, "negative gmds_settle_iterations rejected")
except ValueError as e:
    check("gmds_settle_iterations" in str(e), "negative gmds_settle_iterations rejected: %s" % e)

# Guided: the +x tip and the next tip round exchanged single out the reflection between them.
tip = int(np.argmax(V[:, 0]))
nxt = int(np.asarray(exact[1])[tip])  # the turn by 72 degrees
rg = isosym.detect(V, F, pairs=[(tip, nxt)])
check(rg["group"]["name"] == "C2" and rg["symmetries"][1]["kind"] == "reflection",
      "guided pentapus: %s, %s" % (rg["group"]["name"], [s["kind"] for s in rg["symmetries"]]))
ge = rg["symmetries"][1].get("guide_error_max", 1)
check(ge <= 0.05 and rg["symmetries"][1]["map"][tip] != tip, "the guided reflection moves the tip to its partner "
      "(error %.4f of the diameter)" % ge)
check("guide_error_max" not in r["symmetries"][1], "no guide errors unguided")
rf = isosym.detect(V, F, pairs=[(tip, nxt)], pairs_exchange=False)
check(sorted(s["kind"] for s in rf["symmetries"][1:]) == ["reflection", "rotation"],
      "sent onward: the reflection and the turn (%s)" % [s["kind"] for s in rf["symmetries"]])
for kwargs, says in [({"pairs": [(tip, n)]}, "names vertex"), ({"pairs": [(tip, nxt)], "pairs_tolerance": 0}, "tolerance")]:
    try:
        isosym.detect(V, F, **kwargs)
        check(False, "bad guide %s rejected" % kwargs)
    except ValueError as e:
        check(says in str(e), "bad guide rejected: %s" % e)

# Above simplify_above vertices the detection runs on a simplified copy and the maps are
# carried back: the pentapus (4082 vertices) forced down to 1500 keeps all of D5.
check(r["detected_on_vertices"] == 0, "the pentapus is detected on itself by default")
rs = isosym.detect(V, F, simplify_above=1000, simplified_vertices=1500)
check(1400 <= rs["detected_on_vertices"] <= 1600, "simplified to %d vertices" % rs["detected_on_vertices"])
check(rs["group"]["name"] == "D5" and len(rs["symmetries"]) == 10,
      "simplified pentapus: %s with %d maps" % (rs["group"]["name"], len(rs["symmetries"])))
try:
    isosym.detect(V, F, larger_copy_vertices=-1)
    check(False, "negative larger_copy_vertices rejected")
except ValueError as e:
    check("larger_copy_vertices" in str(e), "negative larger_copy_vertices rejected: %s" % e)
diag = np.linalg.norm(V.max(0) - V.min(0))
worst = max(min(np.mean(np.linalg.norm(V[s["map"]] - V[np.asarray(e)], axis=1)) for e in exact)
            for s in rs["symmetries"])
check(worst < 0.01 * diag, "carried-back maps within %.4f of the diagonal of an exact symmetry" % (worst / diag))

# Geodesics and sampling.
d = isosym.geodesic_distances(V, F, [0])
check(d.shape == (n,) and d[0] == 0 and np.all(d >= 0), "geodesic distances from a vertex")
samples, D, R = isosym.farthest_point_samples(V, F, 16)
check(len(samples) == 16 and D.shape == (16, 16) and np.allclose(D, D.T, atol=1e-6 * D.max()), "FPS and its distance matrix")
check(abs(D[0, 1] - d[samples[1]]) < 1e-6 * D.max() if samples[0] == 0 else True, "FPS distances match geodesics")

# Evaluation: the exact reflection against itself scores 0.
refl = np.asarray(exact[1])
e = isosym.evaluate_map(V, F, refl, list(range(n)), list(refl), float(D.max()))
check(e["d_c"] == 0 and e["within"][0] == 1 and e["d_c_floor"] == 0, "exact map scores d_C 0")
check(e["local_distortion"] == e["ground_truth_local_distortion"], "the exact map is as smooth as its ground truth")

# Seams: the pentapus's symmetries tear nothing; a map gluing a reflection on one half to the
# identity on the other tears the cut.
check(all(s["seam_edges"] == 0 for s in r["symmetries"]), "no detected symmetry tears an edge")
glued = np.where(V[:, 0] > 0.5 * (V[:, 0].min() + V[:, 0].max()), refl, np.arange(n))
check(isosym.map_seam_edges(V, F, refl) == 0 and isosym.map_seam_edges(V, F, glued) > 16,
      "map_seam_edges: %d for the glued map" % isosym.map_seam_edges(V, F, glued))

# Files: write, read back, and a clear error for a bad file.
with tempfile.TemporaryDirectory() as tmp:
    path = os.path.join(tmp, "p.off")
    isosym.write_mesh(path, V, F)
    V2, F2 = isosym.read_mesh(path)
    check(np.allclose(V, V2, atol=1e-6) and np.array_equal(F, F2), "write_mesh / read_mesh round trip")
    # Separate triangles (as an STL-style export writes them) read only with weld=True.
    soup = os.path.join(tmp, "soup.obj")
    isosym.write_mesh(soup, V[F.reshape(-1)], np.arange(3 * len(F), dtype=np.int32).reshape(-1, 3))
    try:
        isosym.read_mesh(soup)
        check(False, "separate triangles refused without weld")
    except ValueError as err:
        check("--weld" in str(err), "separate triangles refused, with the hint: %s" % str(err)[-60:])
    Vw, Fw = isosym.read_mesh(soup, weld=True)
    check(len(Vw) == len(V) and len(Fw) == len(F) and abs(np.linalg.norm(np.cross(
        Vw[Fw[:, 1]] - Vw[Fw[:, 0]], Vw[Fw[:, 2]] - Vw[Fw[:, 0]]), axis=1).sum() - np.linalg.norm(np.cross(
        V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]]), axis=1).sum()) < 1e-9,
        "read_mesh(weld=True): %d vertices, %d faces" % (len(Vw), len(Fw)))
    bad = os.path.join(tmp, "bad.off")
    with open(bad, "w") as f:
        f.write("OFF\n3 1 0\n0 0 0\n1 0 0\n")
    try:
        isosym.read_mesh(bad)
        check(False, "a truncated OFF raises")
    except ValueError as err:
        check("bad.off" in str(err), "a truncated OFF raises ValueError naming the file: %s" % err)
try:
    isosym.detect(V, F, method="nope")
    check(False, "an unknown method raises")
except ValueError as err:
    check("nope" in str(err), "an unknown method raises ValueError")

# The space of self-maps around the pentapus's exact D5: ten clusters, one per element; d_Π is
# map_distance over the points' sample tuples.
sp = isosym.symmetry_space(V, F, known=exact, epsilon_sweep=[0, 2, 4])
pts = sp["points"]
check(sp["symmetry_clusters"] == 10 and sp["X"].shape == (len(pts), 2),
      "symmetry_space: %d clusters holding a symmetry, %d maps embedded" % (sp["symmetry_clusters"], len(pts)))
known_pts = [q for q in pts if q["source"] == "symmetry"]
check(sorted(q["symmetry"] for q in known_pts) == list(range(10))
      and all(q["cluster_symmetry"] == q["symmetry"] for q in known_pts),
      "symmetry_space: each exact symmetry is a point of its own cluster")
Ds = sp["sample_distances"]
i, j = 3, len(pts) - 1
check(abs(isosym.map_distance(pts[i]["images"], pts[j]["images"], Ds) - sp["d_max"][i, j]) < 1e-12
      and abs(isosym.map_distance(pts[i]["images"], pts[j]["images"], Ds, mean=True) - sp["d_mean"][i, j]) < 1e-12
      and np.allclose(sp["d_max"], sp["d_max"].T) and np.all(np.diag(sp["d_max"]) == 0),
      "map_distance is the space's d_Π (max and mean forms)")
counts = [e["points"] for e in sp["epsilon_sweep"]]
check(counts == sorted(counts) and sp["epsilon_sweep"][1]["symmetry_clusters"] == 10,
      "symmetry_space epsilon sweep: maps within ε %s, clusters %s" % (counts, [e["clusters"] for e in sp["epsilon_sweep"]]))
sp2 = isosym.symmetry_space(V, F, known=exact, epsilon_sweep=[0, 2, 4])
check(np.array_equal(sp["X"], sp2["X"]), "symmetry_space is deterministic")
for call, word in ((lambda: isosym.symmetry_space(V, F, known=exact, dim=4), "dim"),
                   (lambda: isosym.symmetry_space(V, F, known=[exact[0][:10]]), "entries"),
                   (lambda: isosym.map_distance([0, 99], [1, 2], np.eye(3)), "out of range")):
    try:
        call()
        check(False, "bad symmetry_space / map_distance input rejected (%s)" % word)
    except ValueError as err:
        check(word in str(err), "bad input raises ValueError: %s" % err)

# A turn of the pentapus fixes the body's two poles, on the z axis.
Vp, Fp, exact_p = isosym.make_shape("pentapus")
poles = isosym.rotation_fixed_points(Vp, Fp, exact_p[1])
check(len(poles) == 2 and all(np.hypot(*Vp[p["vertex"], :2]) < 0.05 for p in poles),
      "pentapus turn: %d fixed points at %s" % (len(poles), [Vp[p["vertex"]].round(3).tolist() for p in poles]))

# Partial symmetry: the humanoid without its left leg drops the right leg's partnerless part.
V, F, maps = isosym.make_shape("humanoid")
mirror = maps[1]

# The mirror's fixed curve: one closed midline on the plane x = 0, the side odd under the map.
c = isosym.reflection_fixed_curve(V, F, mirror)
check(c["components"] == 1 and len(c["segments"]) > 50,
      "fixed curve: %d piece(s), %d segments" % (c["components"], len(c["segments"])))
check(np.abs(c["points"][:, 0]).max() < 1e-9, "fixed curve on the mirror plane: |x| <= %.2g" % np.abs(c["points"][:, 0]).max())
check(np.allclose(c["side"], -c["side"][mirror]), "fixed curve: the side function is odd under the mirror")
areas = (c["area_positive"], c["area_negative"])
check(abs(areas[0] - areas[1]) < 1e-3 * sum(areas), "fixed curve: the mirror's halves have equal areas %.4f, %.4f" % areas)
# The area kept in place: none by the mirror, all by the identity, the upper body by a leg swap.
legs_swapped = np.where(V[mirror, 2] < 0.8, mirror, np.arange(len(V)))
kept = [isosym.map_fixed_patch_fraction(V, F, m) for m in (mirror, np.arange(len(V)), legs_swapped)]
check(kept[0] < 0.02 and kept[1] > 0.99 and 0.3 < kept[2] < 0.95,
      "kept in place: mirror %.3f, identity %.3f, legs swapped %.3f" % tuple(kept))
# Paired regions: the legs (z < 0.8) by side, the rest unlabelled; the mirror pairs them exactly.
labels = np.where(V[:, 2] < 0.8, np.where(V[:, 0] < 0, 1, 2), -1)
regions = isosym.region_asymmetry(V, F, mirror, labels)
check([(r["label"], r["partner"]) for r in regions] == [(1, 2), (2, 1)] and all(r["overlap"] == 1.0 for r in regions)
      and abs(regions[0]["area_ratio"] - 1) < 1e-9,
      "regions: legs paired %s, overlap %s, area ratio %.6f" % ([(r["label"], r["partner"]) for r in regions],
                                                              [r["overlap"] for r in regions], regions[0]["area_ratio"]))
# Regions from landmarks: the Voronoi cells of two mirrored feet seeds are each other's mirror,
# up to a band along the midline where the triangulation is not mirrored (measured 2.2%).
feet = [int(np.argmin(np.where(V[:, 0] < 0, V[:, 2], np.inf)))]
feet.append(int(mirror[feet[0]]))
cells = np.asarray(isosym.geodesic_voronoi_labels(V, F, feet))
check(cells.shape == (len(V),) and cells[feet[0]] == 0 and cells[feet[1]] == 1
      and (cells[mirror] == 1 - cells).mean() > 0.95,
      "Voronoi cells of mirrored seeds: %.4f of the vertices map into the other cell" % (cells[mirror] == 1 - cells).mean())
closed = isosym.seeds_closed_under(V, F, feet[:1], [list(range(len(V))), list(mirror)], 0.05)
check(list(closed) == feet, "seeds closed under the identity and the mirror: %s (expected %s)" % (list(closed), feet))
# detect(region_seeds=, pair_seeds=True) is that chain in one call, as detect --region-seeds --pair-seeds.
rh = isosym.detect(V, F, region_seeds=feet[:1], pair_seeds=True)
mirror_found = rh["symmetries"][1]["map"]
seeds_used = isosym.seeds_closed_under(V, F, feet[:1], [s["map"] for s in rh["symmetries"]], rh["covering_radius"])
check(rh["group"]["name"] == "C2" and list(rh["region_seeds"]) == list(seeds_used) and len(seeds_used) == 2,
      "detect(region_seeds=one foot, pair_seeds=True): seeds %s" % list(rh["region_seeds"]))
check(np.array_equal(rh["region_labels"], isosym.geodesic_voronoi_labels(V, F, seeds_used)),
      "detect's region labels are the seeds' Voronoi cells")
chained = isosym.region_asymmetry(V, F, mirror_found, rh["region_labels"], rh["symmetries"][1]["local_asymmetry"])
got = rh["symmetries"][1]["regions"]
check("regions" not in rh["symmetries"][0] and [(q["label"], q["partner"]) for q in got] == [(0, 1), (1, 0)]
      and [q["overlap"] for q in got] == [q["overlap"] for q in chained]
      and all(abs(q["asymmetry_mean"] * rh["diameter"] - c["asymmetry_mean"]) < 1e-12 for q, c in zip(got, chained))
      and all(q["mirror_distance_mean"] >= 0 and "mirror_distance_mean_raw" in q for q in got)
      and all("surface_distance_mean" in q and "surface_distance_mean_raw" in q for q in got),
      "detect's regions: feet cells paired %s, overlaps %s" % ([(q["label"], q["partner"]) for q in got],
                                                             [round(q["overlap"], 3) for q in got]))
for kwargs, word in ((dict(regions=list(cells), region_seeds=feet), "not both"),
                     (dict(pair_seeds=True), "pair_seeds"), (dict(region_seeds=[len(V)]), "out of range"),
                     (dict(regions=[0, 1]), "labels")):
    try:
        isosym.detect(V, F, **kwargs)
        check(False, "detect(%s) refused" % sorted(kwargs))
    except ValueError as err:
        check(word in str(err), "detect(%s) refused before the detection: %s" % (sorted(kwargs), err))
try:
    isosym.reflection_fixed_curve(V, F, mirror[:10])
    check(False, "a map of the wrong size rejected")
except ValueError as err:
    check("entries" in str(err), "fixed curve: a map of the wrong size raises ValueError: %s" % err)
foot = int(np.argmin(np.where(V[:, 0] < 0, V[:, 2], np.inf)))
Vc, Fc, new_to_old = isosym.cut_geodesic_ball(V, F, foot, 0.35)
old_to_new = -np.ones(len(V), dtype=int)
old_to_new[new_to_old] = np.arange(len(new_to_old))
partner = old_to_new[mirror[new_to_old]]  # -1 where the mirror image was cut away
p = isosym.partial(Vc, Fc)
dropped = p["membership"] < 0.5
check(dropped[partner < 0].mean() >= 0.8,
      "partial: %.0f%% of the partnerless region dropped" % (100 * dropped[partner < 0].mean()))
check((~dropped[partner >= 0]).mean() >= 0.95,
      "partial: %.1f%% of the rest kept" % (100 * (~dropped[partner >= 0]).mean()))
kept = (~dropped) & (partner >= 0)
check(np.mean(p["map"][kept] == partner[kept]) > 0.9, "partial: the part's map is the mirror")
check(all(b <= a + 1e-12 for a, b in zip(p["objective"], p["objective"][1:])), "partial: objective never increases")
check(p["detected_on_vertices"] == 0, "partial: a small mesh is solved on itself")
# The (λ0, η) sweep: one dict per pair, the Pareto flags those no other point dominates, and the
# point at partial()'s defaults the same part as partial() gives.
sweep = isosym.partial_sweep(Vc, Fc, [0.02, 0.3], [0.02, 0.1])
check([(q["partiality"], q["eta"]) for q in sweep] == [(0.02, 0.02), (0.02, 0.1), (0.3, 0.02), (0.3, 0.1)],
      "partial_sweep: the grid, partialities outer")


def dominated(q, points):
    dq, eq = 1 - q["area_fraction"], q["distortion_mean"]
    return any(1 - o["area_fraction"] <= dq and o["distortion_mean"] <= eq
               and (1 - o["area_fraction"] < dq or o["distortion_mean"] < eq) for o in points)


check(all(q["pareto"] == (not dominated(q, sweep)) for q in sweep) and any(q["pareto"] for q in sweep),
      "partial_sweep: Pareto flags %s" % [q["pareto"] for q in sweep])
check(np.array_equal(sweep[2]["membership"], p["membership"]) and sweep[2]["area_fraction"] == p["area_fraction"],
      "partial_sweep at (0.3, 0.02) is partial(): part %.4f" % sweep[2]["area_fraction"])
try:
    isosym.partial_sweep(Vc, Fc, [], [0.1])
    check(False, "an empty sweep grid rejected")
except ValueError as err:
    check("empty" in str(err), "an empty sweep grid raises ValueError: %s" % err)
# Two starts: the part of least objective among them (here at most as large as the default's).
p2 = isosym.partial(Vc, Fc, starts=2)
check(p2["objective"][-1] <= p["objective"][-1] + 1e-12,
      "partial(starts=2): objective %.4f, one start %.4f" % (p2["objective"][-1], p["objective"][-1]))
try:
    isosym.partial(Vc, Fc, starts=0)
    check(False, "starts=0 rejected")
except ValueError as err:
    check("starts" in str(err), "starts=0 raises ValueError: %s" % err)
# The candidates' detection takes options too, over partial's own defaults (max_rejections 4).
p4 = isosym.partial(Vc, Fc, detect_options={"max_rejections": 4})
check(np.array_equal(p4["membership"], p["membership"]), "partial(detect_options=) at partial's default is partial()")
for bad, says in [({"nope": 1}, "nope"), ({"max_rejections": 0.5}, "must be an int")]:
    try:
        isosym.partial(Vc, Fc, detect_options=bad)
        check(False, "bad detect_options %s rejected" % bad)
    except ValueError as err:
        check(says in str(err), "bad detect_options %s rejected: %s" % (bad, err))
# Forced onto a simplified copy: the results still come on the mesh given.
q = isosym.partial(Vc, Fc, simplify_above=1000, simplified_vertices=2000)
check(1500 < q["detected_on_vertices"] < 2500, "partial: solved on a copy of %d vertices" % q["detected_on_vertices"])
check(len(q["membership"]) == len(Vc) and len(q["map"]) == len(Vc), "partial: the copy's results carried to the mesh")
check(np.all((q["map"] >= 0) == (q["membership"] >= 0.5)), "partial: the map is defined exactly on the part")
# A tetrahedron: solved on a subdivided copy, its part and map on its 4 vertices.
pt = isosym.partial(Vt, Ft)
check(pt["detected_on_vertices"] >= 500 and sorted(pt["map"].tolist()) == [0, 1, 2, 3],
      "partial: tetrahedron on a subdivided copy of %d vertices, map %s" % (pt["detected_on_vertices"], pt["map"]))
try:
    isosym.partial(Vt, Ft, subdivide_below=0)
    check(False, "partial of the tetrahedron on itself has no start")
except ValueError as err:
    check("no full-symmetry candidate" in str(err), "partial(subdivide_below=0) of the tetrahedron: %s" % err)
try:
    isosym.cut_geodesic_ball(V, F, -1, 0.1)
    check(False, "a bad cut vertex raises")
except ValueError as err:
    check("range" in str(err), "a bad cut vertex raises ValueError: %s" % err)

# Real data: the TOSCA michael0 reflection against its ground truth.
off = os.path.join(args.shared, "data/tosca_r_bcicp/Dataset/TOSCA_Isometric/vtx_5k/michael0.off")
if args.shared and os.path.exists(off):
    V, F = isosym.read_mesh(off)
    r = isosym.detect(V, F)
    refl = [s for s in r["symmetries"] if s["kind"] == "reflection"]
    check(len(refl) == 1, "michael0: one reflection")
    corres = os.path.dirname(off) + "/corres/michael0"
    src = np.loadtxt(corres + ".vts", dtype=int) - 1
    dst = np.loadtxt(corres + ".sym.vts", dtype=int) - 1
    if refl:
        e = isosym.evaluate_map(V, F, refl[0]["map"], src, dst, r["diameter"])
        check(e["d_c"] <= 0.009, "michael0 reflection d_C %.4f <= 0.009" % e["d_c"])
        check(e["d_c_floor"] < e["d_c"], "ground-truth floor %.5f below it" % e["d_c_floor"])
        check(0 < e["local_distortion"] < 0.003 and 0 < e["ground_truth_local_distortion"] < 0.003,
              "small-scale distortion: map %.4f, ground truth %.4f" % (e["local_distortion"],
                                                                     e["ground_truth_local_distortion"]))
    # The ground truth polished as isosym's reflection: close to isosym's own d_C on michael0.
    p = isosym.polish_ground_truth(V, F, src, dst, r["diameter"])
    check(len(p["polished"]) == len(V) and p["start_d_c"] < p["d_c"] < 0.004,
          "polished ground truth: d_C %.4f from %.4f" % (p["d_c"], p["start_d_c"]))
    check(p["distortion"] < p["start_distortion"], "the polish lowers the ground truth's distortion")
    # SHREC'07 octopus 125: the leg swap realises its supported reflection (element 10), though
    # its stump landmarks are too close for the per-landmark orbit check.
    shrec = os.path.join(args.shared, "data/shrec07_watertight_bim/Trilateral/Mesh/SCB/Data/watertight_shrec07")
    V, F = isosym.read_mesh(shrec + "/Meshes/125.off")
    r = isosym.detect(V, F)
    L = isosym.evaluate_landmarks(V, F, [s["map"] for s in r["symmetries"]], shrec + "/Corrs/125.vts",
                                  shrec + "/Corrs/7.sym.info", 7, r["diameter"])
    check(len(L["elements"]) == 16 and sum(e["supported"] for e in L["elements"]) == 2,
          "octopus 125: 2 of the 16 elements of D8 supported")
    check(L["maps"][0]["element"] == 0 and L["maps"][0]["permutes"], "the identity realises element 0")
    check(10 in [m["element"] for m in L["maps"]] and L["supported_found"] == 2,
          "octopus 125: its supported reflection realised (%s)" % [m["element"] for m in L["maps"]])
    try:
        isosym.evaluate_landmarks(V, F, [[0, 1]], shrec + "/Corrs/125.vts", shrec + "/Corrs/7.sym.info", 7)
        check(False, "a map of the wrong size raises")
    except ValueError as err:
        check("entries" in str(err), "a map of the wrong size raises ValueError: %s" % err)
    # SHREC'07 octopus 124, the paper's pipeline: two maps each of two elements make the table no
    # group; by default the products single out one of each, and all 4 supported elements show.
    V, F = isosym.read_mesh(shrec + "/Meshes/124.off")
    every = isosym.detect(V, F, method="isosym-gmds", consistent_group=False)
    one_each = isosym.detect(V, F, method="isosym-gmds")
    check(every["group"]["name"] == "inconsistent" and len(every["symmetries"]) > 4,
          "octopus 124, every map: %s with %d maps" % (every["group"]["name"], len(every["symmetries"])))
    L = isosym.evaluate_landmarks(V, F, [s["map"] for s in one_each["symmetries"]], shrec + "/Corrs/124.vts",
                                  shrec + "/Corrs/7.sym.info", 7, one_each["diameter"])
    check(one_each["group"]["name"] == "C2xC2" and len(one_each["symmetries"]) == 4 and L["supported_found"] == 4,
          "octopus 124, one map per element: %s, %d of 4 supported elements" %
          (one_each["group"]["name"], L["supported_found"]))
    # cone3: D3, its turns and mirrors (planes that keep the surface) each realised by a map.
    cone = os.path.join(args.shared, "data/iglict_cone3/data/demo/objs/cone3.obj")
    V, F = isosym.read_mesh(cone)
    r = isosym.detect(V, F)
    A = isosym.evaluate_axial(V, F, [s["map"] for s in r["symmetries"]], [0, 0, 0], [0, 1, 0], 3, r["diameter"])
    check(r["group"]["name"] == "D3" and A["group"] == "D3" and A["found"] == 6,
          "cone3: D3 found, D3 in the ground truth, %d of 6 realised" % A["found"])
    check(all(e["d_c"] < 0.002 for e in A["elements"]), "cone3: every element at d_C < 0.002 (%s)" %
          ["%.4f" % e["d_c"] for e in A["elements"]])
    check([e["bijective"] for e in A["elements"]] == [True] * 3 + [False] * 3,
          "cone3: turns permute the vertices, mirrors do not")
else:
    print("SKIPPED real-data part: ../shared/data not found")

if failures:
    print("%d check(s) failed" % len(failures))
    sys.exit(1)
print("all checks passed")
