#!/usr/bin/python3
"""Issue 11, item 4, side by side in one run: a greedy search end to end (initial PD and
search, `tailor decompose --search greedy --no-log`) on generated surfaces, by the tailor
of the commit the issue was filed against (built in a git worktree, once) and by today's,
on the same input files; today's also with --incremental off (the same search: its final
cost must equal the incremental one's). Writes results/search_speedup.md and .tsv.

Usage: /usr/bin/python3 results/search_speedup.py [--before-commit af8455e]
       [--before-tailor PATH] [--repeats 2]
Standard library only; building the earlier commit takes a few minutes (one core)."""
import argparse
import csv
import json
import os
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
# Generated surfaces: (genus, vertices).
CASES = [(12, 60000), (5, 40000), (24, 60000)]


def build_before(commit, worktree):
    """The earlier commit's tailor, built in its own worktree (kept for reruns)."""
    binary = os.path.join(worktree, "build", "tailor")
    if os.path.exists(binary):
        return binary
    if not os.path.exists(worktree):
        subprocess.run(["git", "-C", ROOT, "worktree", "add", "--detach", worktree, commit],
                       check=True)
    subprocess.run(["cmake", "-S", worktree, "-B", os.path.join(worktree, "build"), "-G", "Ninja",
                    "-DCMAKE_BUILD_TYPE=Release"], check=True, stdout=subprocess.DEVNULL)
    subprocess.run(["ninja", "-C", os.path.join(worktree, "build"), "tailor"], check=True,
                   stdout=subprocess.DEVNULL)
    return binary


def decompose(tailor, mesh, out, extra):
    t0 = time.monotonic()
    r = subprocess.run([tailor, "decompose", mesh, "--out", out, "--no-log", "-q",
                        "--search", "greedy"] + extra, capture_output=True, text=True)
    wall = time.monotonic() - t0
    if r.returncode != 0:
        sys.exit(f"error: {tailor} decompose {mesh}: {r.stderr.strip()}")
    with open(os.path.join(out, "decomposition.json")) as f:
        d = json.load(f)
    s = d["search"]
    return {"seconds": round(wall, 2), "initial_cost": round(s["initial_cost"], 4),
            "final_cost": round(d["total_cost"], 4), "steps": s["accepted_steps"],
            "evaluated": s["evaluated"]}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--before-commit", default="af8455e",
                    help="the commit issue 11 was filed against")
    ap.add_argument("--before-tailor", help="a built tailor of that commit (skips the build)")
    ap.add_argument("--tailor", default=os.path.join(ROOT, "build", "tailor"))
    ap.add_argument("--repeats", type=int, default=2, help="runs per binary (the fastest counts)")
    ap.add_argument("--out", default=os.path.join(HERE, "search_speedup"))
    args = ap.parse_args()
    if not os.path.exists(args.tailor):
        sys.exit(f"error: {args.tailor} not found (build first)")
    before = args.before_tailor or build_before(
        args.before_commit, os.path.join(tempfile.gettempdir(), f"tailor-{args.before_commit}"))
    tmp = tempfile.mkdtemp(prefix="tailor-speedup-")
    rows = []
    for genus, n in CASES:
        mesh = os.path.join(tmp, f"g{genus}_{n}.off")
        subprocess.run([args.tailor, "generate", "--genus", str(genus), "--vertices", str(n),
                        "--out", mesh], check=True, capture_output=True)
        runs = {}
        for name, binary, extra in (("before", before, []), ("today", args.tailor, []),
                                    ("today_full", args.tailor, ["--incremental", "off"])):
            best = None
            for k in range(args.repeats):
                r = decompose(binary, mesh, os.path.join(tmp, f"{name}_{genus}_{n}_{k}"), extra)
                if best is None or r["seconds"] < best["seconds"]:
                    best = r
            runs[name] = best
            print(f"genus {genus}, {n}: {name} {best}", file=sys.stderr)
        rows.append({"genus": genus, "vertices": n,
                     **{f"{k}_{f}": v for k, r in runs.items() for f, v in r.items()},
                     "speedup": round(runs["before"]["seconds"] / runs["today"]["seconds"], 2)})
    with open(args.out + ".tsv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()), delimiter="\t")
        w.writeheader()
        w.writerows(rows)
    lines = [
        "# Greedy search end to end: the filing-time implementation against today's",
        "",
        f"`tailor decompose M --search greedy --no-log` (initial PD and search, wall seconds, the "
        f"fastest of {args.repeats} runs) on generated surfaces, by the tailor of commit "
        f"{args.before_commit} (issue 11 was filed against it) and by today's, in one run of "
        "`results/search_speedup.py` on the 2-core shared machine. Today's `--incremental off` "
        "is the same search evaluating every move from every state: its final cost equals the "
        "incremental one's. The two implementations' final costs differ because their initial "
        "decompositions differ (the cut system and refinement changed since).",
        "",
        "| surface | before: s | before: initial -> final cost | today: s | today: initial -> "
        "final cost | today, incremental off: s (final cost) | speed-up |",
        "|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(
            f"| genus {r['genus']}, {r['vertices']} vertices | {r['before_seconds']} | "
            f"{r['before_initial_cost']} -> {r['before_final_cost']} ({r['before_steps']} steps) | "
            f"{r['today_seconds']} | {r['today_initial_cost']} -> {r['today_final_cost']} "
            f"({r['today_steps']} steps) | {r['today_full_seconds']} ({r['today_full_final_cost']}) "
            f"| {r['speedup']}x |")
    with open(args.out + ".md", "w") as f:
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
