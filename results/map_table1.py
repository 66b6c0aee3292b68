#!/usr/bin/env python3
"""Cross-surface maps (paper §5): the Table 1 comparison of hexagon layouts,
and the map quality on the consistent test pairs.

1. Table 1: a generated genus-3 surface (a chain of three tori, ~30K vertices,
   the paper's 3-torus stand-in) mapped onto a second generated shape of the
   family (~28K vertices, bent by 45 degrees and tapered by 15 %), for two
   chains: fat tori with small holes (`generate --major-radius 1.8`, mapped
   with beam search and length with a faint symmetry term; also at 6K-20K
   vertices) and slender rings (the default radius 3, map
   defaults). For every half-patch (pants i, hexagon j) the angle distortion
   eps of both surfaces' flattenings with the regular, arc-length and
   optimized (Ceres) hexagons. Both chains under every criterion (an
   ablation: the criterion decides the pants' shapes).
2. Pairs: `tailor map` on the shared model pairs of the consistent tests
   (when ../shared/models exists), hand_868_holes2 against its own 1-to-16
   subdivision (a same-shape pair with boundaries), and two generated tori
   with a surgery pair: flipped triangles, unmapped vertices, symmetric
   Dirichlet, coverage, round trip, time.

Usage: /usr/bin/python3 results/map_table1.py [--models DIR] [--out PREFIX] [--pairs-only]
Writes PREFIX.tsv, PREFIX.md and PREFIX_pairs.{tsv,md} (default results/map_table1).
Runs on Debian's python3 (standard library only)."""
import argparse
import csv
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
LAYOUTS = ["regular", "arc-length", "optimized"]
PAIRS = [("fertility", "fertility_10k"), ("eight", "eight_5k"), ("anchor", "anchor_dense"),
         ("3holes", "genus3"), ("genus3", "3torus"), ("double_torus", "double_torus_coarse")]


def run(cmd):
    t0 = time.time()
    proc = subprocess.run(cmd, capture_output=True, text=True)
    wall = time.time() - t0
    if proc.returncode != 0:
        last = proc.stderr.strip().splitlines()[-1] if proc.stderr.strip() else "failed"
        return wall, last
    return wall, ""


def fmt(x, digits=3):
    return "-" if x is None else f"{x:.{digits}f}"


def map_metrics(tailor, a, b, out):
    """`tailor map -q A B --out OUT` with the defaults: (seconds, metrics.json); exits on failure."""
    wall, err = run([tailor, "map", a, b, "--out", out, "-q"])
    if err:
        sys.exit(f"error: tailor map {os.path.basename(a)}: {err}")
    with open(os.path.join(out, "metrics.json")) as f:
        return wall, json.load(f)


# The two chains of Table 1: (key, major radius, map options, description).
CHAINS = [
    ("fat", "1.8", ["--search", "beam", "--criterion", "combined", "--alpha-m", "0", "--alpha-s", "0.02"],
     "fat tori (major radius 1.8 tube radii, so each hole is 1.6 across: the chunky triple torus "
     "of the paper's Table 1), beam search, length with a faint symmetry term"),
    ("slender", "3", [], "slender rings (major radius 3, the generator's default), `tailor map` defaults"),
]


def chain_pair(tailor, tmp, major, na=30000, nb=28000):
    """A (na vertices) and B (nb, bent 45 degrees, tapered 15 %) with this major radius."""
    a = os.path.join(tmp, f"chain_{na}_R{major}.off")
    b = os.path.join(tmp, f"chain_{nb}_bent_R{major}.off")
    for args in (["--genus", "3", "--vertices", str(na), "--out", a],
                 ["--genus", "3", "--vertices", str(nb), "--bend", "45", "--taper", "0.15", "--out", b]):
        wall, err = run([tailor, "generate", "--major-radius", major] + args)
        if err:
            sys.exit(f"error: tailor generate: {err}")
    return a, b


def map_row(tailor, a, b, out, options):
    """`tailor map -q A B --out OUT OPTIONS`: (seconds, error, table cells: per layout mean
    eps (min-max), flipped A->B / B->A, round trips %)."""
    wall, err = run([tailor, "map", a, b, "--out", out, "-q"] + options)
    if err:
        return wall, err, None
    with open(os.path.join(out, "metrics.json")) as f:
        m = json.load(f)
    summary = layout_summary(m)
    ab, ba = m["a_to_b"], m["b_to_a"]
    cells = [f"{fmt(summary[l][0])} ({fmt(summary[l][1])}-{fmt(summary[l][2])})" for l in LAYOUTS]
    cells.append(f"{ab['metrics']['flipped_triangles']} / {ba['metrics']['flipped_triangles']}")
    cells.append(f"{100 * ab['round_trip_mean']:.3f} / {100 * ba['round_trip_mean']:.3f}")
    return wall, err, (cells, summary)


def layout_summary(m):
    """Per layout: (mean, min, max) of eps over both surfaces' flattenings."""
    out = {}
    for l in LAYOUTS:
        vals = [p[f"eps_{s}"][l] for p in m["half_patches"] for s in "ab" if p[f"eps_{s}"][l] is not None]
        out[l] = (statistics.mean(vals), min(vals), max(vals)) if vals else None
    return out


def table1_chain(tailor, tmp, key, major, extra, description, rows):
    """One chain's Table 1: the rows (appended to `rows`) and its markdown section."""
    a, b = chain_pair(tailor, tmp, major)
    out = os.path.join(tmp, f"table1_{key}")
    wall, err = run([tailor, "map", a, b, "--out", out, "-q"] + extra)
    if err:
        sys.exit(f"error: tailor map ({key} chain): {err}")
    with open(os.path.join(out, "metrics.json")) as f:
        m = json.load(f)
    mine = []
    for p in m["half_patches"]:
        row = {"chain": key, "major_radius": major, "options": " ".join(extra),
               "pants": p["pants"], "half": p["half"], "faces_a": p["faces_a"], "faces_b": p["faces_b"],
               "layout_used": p["layout"], "weights_a": p["weights_a"], "weights_b": p["weights_b"],
               "ceres_iterations": p.get("ceres", {}).get("iterations", ""),
               "ceres_seconds": p.get("ceres", {}).get("seconds", "")}
        for l in LAYOUTS:
            row[f"eps_a_{l}"] = p["eps_a"][l]
            row[f"eps_b_{l}"] = p["eps_b"][l]
        mine.append(row)
    rows += mine

    def used(r, s):  # eps of the layout the map used
        return r[f"eps_{s}_{r['layout_used']}"]

    summary = layout_summary(m)
    arc = [r[f"eps_{s}_arc-length"] for r in mine for s in "ab" if r[f"eps_{s}_arc-length"] is not None]
    lines = [f"## {key.capitalize()} chain: {description}", "",
             f"`tailor map A B {' '.join(extra)}`".replace(" `", "`") + "; A / B per cell.", "",
             "| pants | half | faces A / B | regular | arc-length | optimized | used |",
             "|---|---|---|---|---|---|---|"]
    for r in mine:
        lines.append(f"| {r['pants']} | {r['half']} | {r['faces_a']} / {r['faces_b']} | "
                     + " | ".join(f"{fmt(r[f'eps_a_{l}'])} / {fmt(r[f'eps_b_{l}'])}" for l in LAYOUTS)
                     + f" | {r['layout_used']} |")
    used_vals = [used(r, s) for r in mine for s in "ab" if used(r, s) is not None]
    better = sum(1 for r in mine for s in "ab"
                 if r[f"eps_{s}_optimized"] is not None and r[f"eps_{s}_arc-length"] is not None
                 and r[f"eps_{s}_optimized"] < r[f"eps_{s}_arc-length"])
    lines += ["", "| layout | mean eps | min | max |", "|---|---|---|---|"]
    for l in LAYOUTS:
        if summary[l]:
            lines.append(f"| {l} | {fmt(summary[l][0])} | {fmt(summary[l][1])} | {fmt(summary[l][2])} |")
    lines.append(f"| as used by the map | {fmt(statistics.mean(used_vals))} | {fmt(min(used_vals))} | {fmt(max(used_vals))} |")
    ab, ba = m["a_to_b"], m["b_to_a"]
    lines += ["",
              f"Arc-length: {sum(1 for x in arc if x <= 0.080)} of {len(arc)} flattenings at or below the "
              f"paper's largest value (0.080). Optimized below arc-length on {better} of {len(arc)}; where "
              "the optimizer's result had higher eps or was not a simple fold-free hexagon the map kept "
              "arc-length (column `used`).",
              "",
              f"Map A->B: {ab['metrics']['flipped_triangles']} flipped, {ab['metrics']['unmapped_vertices']} unmapped, "
              f"symmetric Dirichlet {ab['metrics']['symmetric_dirichlet']:.3f}, round trip "
              f"{100 * ab['round_trip_mean']:.4f} % of the diagonal (max {100 * ab['round_trip_max']:.3f} %).",
              f"Map B->A: {ba['metrics']['flipped_triangles']} flipped, {ba['metrics']['unmapped_vertices']} unmapped, "
              f"symmetric Dirichlet {ba['metrics']['symmetric_dirichlet']:.3f}, round trip "
              f"{100 * ba['round_trip_mean']:.4f} %.",
              f"Whole command (consistent PD, search, both maps, smoothing, outputs): {wall:.2f} s; "
              f"map stages: " + ", ".join(f"{k} {v:.2f} s" for k, v in m["timings"].items()) + ".", ""]
    return lines, summary


def fat_chain_by_resolution(tailor, tmp, prefix):
    """The fat chain's Table 1 configuration at several resolutions (B at 93 % of A's
    vertices): the decomposition, hence the arc-length eps, does not hang on one mesh.
    Appended to PREFIX.md."""
    key, major, extra, _ = CHAINS[0]
    lines = ["", f"## The {key} chain at other resolutions", "",
             f"`tailor generate --major-radius {major}` at N vertices (B bent and tapered at 0.93 N), "
             f"`tailor map A B {' '.join(extra)}`; mean eps over the 16 flattenings (min-max).", "",
             "| N | regular | arc-length | optimized | flipped A->B / B->A | round trip % | s |",
             "|---|---|---|---|---|---|---|"]
    for n in (6000, 10000, 20000):
        a, b = chain_pair(tailor, tmp, major, n, n * 93 // 100)
        wall, err, row = map_row(tailor, a, b, os.path.join(tmp, f"fat_{n}_map"), extra)
        if err:
            lines.append(f"| {n} | failed: {err} | | | | | {wall:.1f} |")
            continue
        lines.append(f"| {n} | " + " | ".join(row[0]) + f" | {wall:.1f} |")
        print(f"fat chain at {n}: arc-length {row[1]['arc-length'][0]:.3f}", file=sys.stderr)
    with open(prefix + ".md", "a") as f:
        f.write("\n".join(lines) + "\n")


def table1(tailor, tmp, prefix):
    rows, sections, headline = [], [], []
    for key, major, extra, description in CHAINS:
        lines, summary = table1_chain(tailor, tmp, key, major, extra, description, rows)
        sections += lines
        headline.append(f"| {key} (R = {major}) | " + " | ".join(
            f"{fmt(summary[l][0])} ({fmt(summary[l][1])}-{fmt(summary[l][2])})" for l in LAYOUTS) + " |")
    with open(prefix + ".tsv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()), delimiter="\t")
        w.writeheader()
        w.writerows(rows)
    lines = ["# Table 1: angle distortion of the hexagon flattenings", "",
             "A generated genus-3 chain of tori (A, ~30K vertices) mapped onto a bent (45 degrees) and",
             "tapered (15 %) chain of the same family (B, ~28K vertices), optimized hexagons (the default).",
             "eps = 1/(3 N_f) sum ((a - a') / a)^2 per flattening (paper §5.1), over the 16 flattenings",
             "(4 pants x 2 halves x 2 surfaces): mean (min-max).",
             "Paper (3-torus, Table 1): regular 0.234-0.400, arc-length 0.043-0.080.",
             "Regenerate: `/usr/bin/python3 results/map_table1.py` (after building).", "",
             "| chain | regular | arc-length | optimized |", "|---|---|---|---|"] + headline + [
             "",
             "The arc-length layout (the paper's: corners on a circle, central angles by side lengths)",
             "is only as good as the halves are round. On the fat chain the decomposition is the natural",
             "one (the end tori cut around their holes, the middle torus by two meridians), and every",
             "half is a short, wide patch. On the slender chain each end torus is cut along its meridian",
             "into a tube about 6 times as long as it is wide, which no circle-inscribed hexagon fits;",
             "the optimized layout bends its sides into the strip instead. The criterion decides the",
             "cycles, hence the halves (ablation below). On the fat chain the greedy chain keeps the middle",
             "torus's hole loop (5.6, shorter than a meridian, 6.3) and must then close with a 12.5 loop",
             "around a neck, two moves (the first uphill) from the two meridians; beam search finds them.",
             "All meridians are equally long, so where they sit is a tie: with length alone the pants",
             "beside one neck came out half the size of the other (arc-length up to 0.13 there). The fat",
             "chain's runs therefore use the paper's combined criterion (eq. 1) with the minima term off",
             "and a faint symmetry term (`--criterion combined --alpha-m 0 --alpha-s 0.02`: it changes an",
             "edge's cost by at most 6 %), which puts the meridians on the chain's mirror plane, so the",
             "middle torus is cut into equal halves.", ""] + sections
    with open(prefix + ".md", "w") as f:
        f.write("\n".join(lines) + "\n")


def read_off(path):
    """Vertices and faces of an OFF file (triangles only, as tailor writes them)."""
    with open(path) as f:
        words = [w for line in f for w in line.split("#")[0].split()]
    n, m = int(words[1]), int(words[2])
    v = [tuple(float(x) for x in words[4 + 3 * i:7 + 3 * i]) for i in range(n)]
    base = 4 + 3 * n
    faces = [tuple(int(x) for x in words[base + 4 * i + 1:base + 4 * i + 4]) for i in range(m)]
    return v, faces


def write_subdivided(src, dst, levels):
    """Midpoint subdivision (every face into four), `levels` times: the same surface, finer."""
    v, faces = read_off(src)
    v = list(v)
    for _ in range(levels):
        mid, out = {}, []

        def at(a, b):
            key = (min(a, b), max(a, b))
            if key not in mid:
                mid[key] = len(v)
                v.append(tuple((x + y) / 2 for x, y in zip(v[a], v[b])))
            return mid[key]
        for a, b, c in faces:
            ab, bc, ca = at(a, b), at(b, c), at(c, a)
            out += [(a, ab, ca), (ab, b, bc), (ca, bc, c), (ab, bc, ca)]
        faces = out
    with open(dst, "w") as f:
        f.write(f"OFF\n{len(v)} {len(faces)} 0\n")
        f.writelines(f"{x!r} {y!r} {z!r}\n" for x, y, z in v)
        f.writelines(f"3 {a} {b} {c}\n" for a, b, c in faces)


def table1_round_model(tailor, models, tmp, prefix):
    """The same layouts on a round genus-3 model (genus3.off) mapped onto its own 1-to-4
    subdivision: appended to PREFIX.md. The chain's half-patches are long strips; these are
    not, and the arc-length layout comes much closer to the paper there."""
    src = os.path.join(models, "genus3.off")
    if not os.path.exists(src):
        return
    fine = os.path.join(tmp, "genus3_x4.off")
    write_subdivided(src, fine, 1)
    _, m = map_metrics(tailor, src, fine, os.path.join(tmp, "table1_genus3"))
    lines = ["", "## The same on a round genus-3 model", "",
             "`genus3.off` (../shared/models) mapped onto its own 1-to-4 subdivision; eps over all "
             f"{2 * len(m['half_patches'])} flattenings (both surfaces):", "",
             "| layout | mean eps | min | max |", "|---|---|---|---|"]
    for l in LAYOUTS:
        vals = [p[f"eps_{s}"][l] for p in m["half_patches"] for s in "ab" if p[f"eps_{s}"][l] is not None]
        if vals:
            lines.append(f"| {l} | {fmt(statistics.mean(vals))} | {fmt(min(vals))} | {fmt(max(vals))} |")
    with open(prefix + ".md", "a") as f:
        f.write("\n".join(lines) + "\n")


CONFIGS = [[c] for c in ["length", "length2", "minima", "symmetry", "combined"]] + [["length", "beam"]]
# (chain key, label, options): the configurations beyond CONFIGS.
EXTRA_CONFIGS = [("fat", "combined, --alpha-m 0 --alpha-s 0.02",
                  ["--criterion", "combined", "--alpha-m", "0", "--alpha-s", "0.02"])]


def table1_by_criterion(tailor, tmp, prefix):
    """Both chains under every criterion, and length with beam search (an ablation): the
    criterion decides the cycles, so the pants' shapes, which bound the arc-length layout.
    Appended to PREFIX.md."""
    lines = ["", "## Both chains under every criterion", "",
             "`tailor map A B --criterion C [--search S]` (other options default); mean eps over the 16 "
             "flattenings (min-max), the maps' flipped triangles and round trips (% of the diagonal).",
             "", "| chain | criterion | search | regular | arc-length | optimized | flipped A->B / B->A | round trip % | s |",
             "|---|---|---|---|---|---|---|---|---|"]
    for key, major, _, _ in CHAINS:
        a, b = chain_pair(tailor, tmp, major)
        runs = [(config[0], config[1] if len(config) > 1 else "greedy", ["--criterion", config[0]])
                for config in CONFIGS]
        runs += [(label, search, opts) for k, label, opts in EXTRA_CONFIGS if k == key
                 for search in ("greedy", "beam")]
        for i, (c, search, opts) in enumerate(runs):
            out = os.path.join(tmp, f"table1_{key}_{i}_{search}")
            wall, err, row = map_row(tailor, a, b, out, ["--search", search] + opts)
            if err:
                lines.append(f"| {key} | {c} | {search} | failed: {err} | | | | | {wall:.1f} |")
                continue
            lines.append(f"| {key} | {c} | {search} | " + " | ".join(row[0]) + f" | {wall:.1f} |")
            print(f"ablation: {key} chain, {c}, {search}: arc-length {row[1]['arc-length'][0]:.3f}",
                  file=sys.stderr)
    with open(prefix + ".md", "a") as f:
        f.write("\n".join(lines) + "\n")


def pairs(tailor, models, tmp, prefix):
    cases = [(a, b, os.path.join(models, a + ".off"), os.path.join(models, b + ".off"), [])
             for a, b in PAIRS]
    # The surgery pairs: holes at the extremities (--surgery auto:N), default
    # interiors (auto: refined where a harmonic flattening squeezes a protrusion,
    # the cow's legs); cow / horse once more with the paper's harmonic interiors.
    for a, b, n, interior in (("hand_868", "hand_4k", 8, "auto"), ("cow", "horse", 6, "auto"),
                              ("cow", "horse", 6, "harmonic"),
                              ("camel", "horse", 6, "auto")):
        pa, pb = os.path.join(models, a + ".off"), os.path.join(models, b + ".off")
        if os.path.exists(pa) and os.path.exists(pb):
            label = f"{b} (surgery auto:{n})" + ("" if interior == "auto" else f", --interior {interior}")
            cases.append((a, label, pa, pb,
                          ["--surgery", f"auto:{n}", "--max-steps", "10", "--interior", interior]))
    # Pairs of different shapes with published landmarks (../shared/models/pairs),
    # each landmark a surgery hole mapped exactly onto its partner (--landmarks).
    for a, b, lm in (("eiffel_tower", "pyramid_frame", "eiffel_pyramid.landmarks.json"),
                     ("bob", "donut", "bob_donut.landmarks.json")):
        pa, pb = os.path.join(models, a + ".off"), os.path.join(models, b + ".off")
        pl = os.path.join(models, "pairs", lm)
        if os.path.exists(pa) and os.path.exists(pb) and os.path.exists(pl):
            cases.append((a, f"{b} (--landmarks)", pa, pb, ["--landmarks", pl]))
    # A same-shape pair with boundaries: hand_868_holes2 and its own 1-to-16 subdivision.
    hand = os.path.join(models, "hand_868_holes2.off")
    if os.path.exists(hand):
        fine = os.path.join(tmp, "hand_868_holes2_x16.off")
        write_subdivided(hand, fine, 2)
        cases.append(("hand_868_holes2", "its subdivision x16", hand, fine, []))
    # Generated tori (2K and 3.5K vertices) with a surgery pair at the x extremes.
    a, b = os.path.join(tmp, "torus_2k.off"), os.path.join(tmp, "torus_3500.off")
    for path, n in ((a, "2000"), (b, "3500")):
        run([tailor, "generate", "--genus", "1", "--vertices", n, "--out", path])
    v, _ = read_off(a)
    hi, lo = max(v, key=lambda p: p[0]), min(v, key=lambda p: p[0])
    plan = os.path.join(tmp, "torus_plan.json")
    with open(plan, "w") as f:
        json.dump({"points": [{"xyz": list(hi)}, {"xyz": list(lo)}], "pairs": [[0, 1]]}, f)
    cases.append(("torus 2K, surgery pair", "torus 3.5K, surgery pair", a, b, ["--surgery", plan]))
    rows = []
    for a, b, pa, pb, extra in cases:
        out = os.path.join(tmp, f"{a}_{b}".replace(" ", "_").replace(",", ""))
        wall, err = run([tailor, "map", pa, pb, "--out", out, "-q", "--time-limit", "20"] + extra)
        row = {"a": a, "b": b, "seconds": round(wall, 2), "error": err}
        if not err:
            with open(os.path.join(out, "metrics.json")) as f:
                m = json.load(f)
            for d in ("a_to_b", "b_to_a"):
                x = m[d]["metrics"]
                row[f"{d}_flipped_before_smoothing"] = m[d]["before_smoothing"]["flipped_triangles"]
                row[f"{d}_flipped"] = x["flipped_triangles"]
                row[f"{d}_unmapped"] = x["unmapped_vertices"]
                row[f"{d}_sym_dirichlet"] = round(x["symmetric_dirichlet"], 3)
                row[f"{d}_coverage"] = round(x["coverage"], 3)
                row[f"{d}_round_trip_mean"] = round(m[d]["round_trip_mean"], 5)
                row[f"{d}_round_trip_max"] = round(m[d]["round_trip_max"], 4)
            row["domain_overlap"] = m.get("domain_overlap")
        rows.append(row)
    keys = sorted({k for r in rows for k in r}, key=lambda k: list(rows[0].keys()).index(k) if k in rows[0] else 99)
    with open(prefix + "_pairs.tsv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys, delimiter="\t")
        w.writeheader()
        w.writerows(rows)
    lines = ["# Cross-surface maps of the consistent test pairs", "",
             "`tailor map A B` with the defaults; flipped = image triangles facing against the target",
             "(after smoothing; before smoothing in brackets); symmetric Dirichlet with the target",
             "scaled to the source's area (4 = isometric); round trip (mean, max) in fractions of the diagonal;",
             "domain_overlap the bijectivity certificate's largest half-patch value (0: two embeddings of one",
             "domain; up to 3e-2 where curved sides keep their own points, docs/mapping.md step 6b).", "",
             "| A | B | flipped A->B | flipped B->A | unmapped | sym. Dirichlet A->B / B->A | coverage | round trip A->B->A / B->A->B | round trip max | domain_overlap | s |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        if r["error"]:
            lines.append(f"| {r['a']} | {r['b']} | failed: {r['error']} | | | | | | | | {r['seconds']} |")
            continue
        lines.append(
            f"| {r['a']} | {r['b']} | {r['a_to_b_flipped']} ({r['a_to_b_flipped_before_smoothing']}) | "
            f"{r['b_to_a_flipped']} ({r['b_to_a_flipped_before_smoothing']}) | "
            f"{r['a_to_b_unmapped'] + r['b_to_a_unmapped']} | {r['a_to_b_sym_dirichlet']} / {r['b_to_a_sym_dirichlet']} | "
            f"{r['a_to_b_coverage']} / {r['b_to_a_coverage']} | {r['a_to_b_round_trip_mean']} / "
            f"{r['b_to_a_round_trip_mean']} | {r['a_to_b_round_trip_max']} / {r['b_to_a_round_trip_max']} | "
            f"{r['domain_overlap']:.1e} | {r['seconds']} |")
    with open(prefix + "_pairs.md", "w") as f:
        f.write("\n".join(lines) + "\n")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--models", default=os.path.join(ROOT, "..", "shared", "models"))
    ap.add_argument("--out", default=os.path.join(HERE, "map_table1"))
    ap.add_argument("--tailor", default=os.path.join(ROOT, "build", "tailor"))
    ap.add_argument("--pairs-only", action="store_true", help="only the pairs table (PREFIX_pairs.*)")
    args = ap.parse_args()
    if not os.path.exists(args.tailor):
        sys.exit(f"error: {args.tailor} not found (build first)")
    tmp = tempfile.mkdtemp(prefix="tailor-map-")
    if args.pairs_only:
        if not os.path.isdir(args.models):
            sys.exit(f"error: {args.models} not found: no pairs")
        pairs(args.tailor, args.models, tmp, args.out)
        return
    table1(args.tailor, tmp, args.out)
    fat_chain_by_resolution(args.tailor, tmp, args.out)
    table1_by_criterion(args.tailor, tmp, args.out)
    if os.path.isdir(args.models):
        table1_round_model(args.tailor, args.models, tmp, args.out)
        pairs(args.tailor, args.models, tmp, args.out)
    else:
        print(f"note: {args.models} not found: pairs skipped", file=sys.stderr)


if __name__ == "__main__":
    main()
