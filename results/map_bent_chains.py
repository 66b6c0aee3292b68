#!/usr/bin/env python3
"""`tailor map` with its defaults on generated pairs that are alike but not
congruent: a chain of G tori (3K vertices) against the same family bent by
45-180 degrees and tapered by 10 or 30 % (4.5K vertices), G = 2..10. Per pair:
flipped triangles and round trips both ways, the time, and which consistent
run the map kept (its second tries, docs/mapping.md step 12).

Usage: /usr/bin/python3 results/map_bent_chains.py [--out PREFIX] [--tailor PATH]
Writes PREFIX.tsv and PREFIX.md (default results/map_bent_chains); about 5 minutes
on 2 cores. Runs on Debian's python3 (standard library only)."""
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
GENERA = [2, 3, 4, 5, 6, 8, 10]
BENDS = [45, 90, 135, 180]
TAPERS = [0.1, 0.3]


def run(cmd):
    proc = subprocess.run(cmd, capture_output=True, text=True)
    if proc.returncode != 0:
        lines = proc.stderr.strip().splitlines()
        return lines[-1] if lines else "failed"
    return ""


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=os.path.join(HERE, "map_bent_chains"))
    ap.add_argument("--tailor", default=os.path.join(ROOT, "build", "tailor"))
    args = ap.parse_args()
    if not os.access(args.tailor, os.X_OK):
        sys.exit(f"error: {args.tailor} is not an executable (build first)")
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for g in GENERA:
            a = os.path.join(tmp, f"g{g}.off")
            err = run([args.tailor, "generate", "--genus", str(g), "--vertices", "3000", "--out", a])
            if err:
                sys.exit(f"error: tailor generate: {err}")
            for bend in BENDS:
                for taper in TAPERS:
                    b = os.path.join(tmp, f"g{g}_b{bend}_t{taper}.off")
                    err = run([args.tailor, "generate", "--genus", str(g), "--vertices", "4500",
                               "--bend", str(bend), "--taper", str(taper), "--out", b])
                    if err:
                        sys.exit(f"error: tailor generate: {err}")
                    out = os.path.join(tmp, f"map_{g}_{bend}_{taper}")
                    t0 = time.time()
                    err = run([args.tailor, "map", "-q", a, b, "--out", out])
                    row = {"genus": g, "bend": bend, "taper": taper,
                           "seconds": round(time.time() - t0, 1)}
                    if err:
                        row.update({"error": err})
                    else:
                        with open(os.path.join(out, "metrics.json")) as f:
                            m = json.load(f)
                        for d in ("a_to_b", "b_to_a"):
                            row[f"flipped_{d}"] = m[d]["metrics"]["flipped_triangles"]
                            row[f"round_trip_{d}"] = m[d]["round_trip_mean"]
                        notes = m.get("notes", [])
                        parts = []
                        # "<first run's choice>: <outcome>; ...; kept: <choice>", and
                        # "seams along the pants' middle: ...; kept: <seams>" (--seams auto)
                        for n in notes:
                            kept = n.split("kept: ")[-1]
                            if n.startswith("seams along"):
                                if kept == "shortest seams":
                                    parts.append("shortest seams")
                                continue
                            first = n.split(": ")[0]
                            parts.append("first run (tried others)" if kept == first else kept)
                        row["kept"] = ", ".join(parts) if parts else "first run"
                    rows.append(row)
                    print(f"genus {g}, bend {bend}, taper {taper}: " +
                          (f"failed ({row['error']})" if row.get("error") else
                           f"{row['flipped_a_to_b']} / {row['flipped_b_to_a']} flipped, round trip "
                           f"{100 * row['round_trip_a_to_b']:.2f} / "
                           f"{100 * row['round_trip_b_to_a']:.2f} %, kept {row['kept']}") +
                          f", {row['seconds']} s", file=sys.stderr)
    fields = ["genus", "bend", "taper", "flipped_a_to_b", "flipped_b_to_a", "round_trip_a_to_b",
              "round_trip_b_to_a", "kept", "seconds", "error"]
    with open(args.out + ".tsv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields, delimiter="\t", restval="")
        w.writeheader()
        w.writerows(rows)
    good = [r for r in rows if not r.get("error") and r["flipped_a_to_b"] + r["flipped_b_to_a"] == 0
            and max(r["round_trip_a_to_b"], r["round_trip_b_to_a"]) < 0.01]
    second = [r for r in good if not r["kept"].startswith("first run")]
    with open(args.out + ".md", "w") as f:
        f.write("# Maps of generated chains against bent, tapered copies\n\n")
        f.write("`tailor map` with the defaults: a chain of G tori (3K vertices) against the same "
                "family bent by the given angle and tapered (4.5K vertices). Flipped triangles "
                "A->B / B->A, round trips in % of the diagonal, and the consistent run the map "
                "kept (a second try: docs/mapping.md step 12).\n\n")
        f.write(f"{len(good)} of {len(rows)} pairs fold-free with round trips below 1 %; "
                f"{len(second)} of those kept a second try.\n\n")
        f.write("| G | bend | taper | flipped | round trip % | kept | s |\n|---|---|---|---|---|---|---|\n")
        for r in rows:
            if r.get("error"):
                f.write(f"| {r['genus']} | {r['bend']} | {r['taper']} | error: {r['error']} | | | "
                        f"{r['seconds']} |\n")
                continue
            f.write(f"| {r['genus']} | {r['bend']} | {r['taper']} | {r['flipped_a_to_b']} / "
                    f"{r['flipped_b_to_a']} | {100 * r['round_trip_a_to_b']:.2f} / "
                    f"{100 * r['round_trip_b_to_a']:.2f} | {r['kept']} | {r['seconds']} |\n")
        f.write("\nRegenerate: `/usr/bin/python3 results/map_bent_chains.py` (after building).\n")


if __name__ == "__main__":
    main()
