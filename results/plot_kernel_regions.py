#!/usr/bin/env python3
"""Plots the kernel comparison written by build/tailor_kernel_regions:
reference time / fast time against the number of cut points, one point per
region, coloured by the fast kernel's route, sized by the region's nodes.

Usage: /usr/bin/python3 results/plot_kernel_regions.py [TSV] [--out PNG]
Defaults: results/kernel_regions.tsv -> results/kernel_regions.png.
Runs on Debian's python3 with python3-matplotlib."""
import argparse
import csv
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
COLUMNS = ("surface", "nodes", "cut_points", "route", "reference_ms", "fast_ms", "ratio")
COLOURS = {"single": "tab:gray", "meet": "tab:green", "meet+strip": "tab:orange",
           "strip": "tab:blue", "closed": "tab:purple"}


def fail(message):
    print(f"error: {message}", file=sys.stderr)
    sys.exit(1)


def read_rows(path):
    try:
        with open(path, newline="") as f:
            reader = csv.DictReader(f, delimiter="\t")
            missing = [c for c in COLUMNS if c not in (reader.fieldnames or [])]
            if missing:
                fail(f"{path}: not a kernel_regions table (missing columns: {', '.join(missing)})")
            rows = []
            for line, r in enumerate(reader, start=2):
                try:
                    rows.append({"route": r["route"], "nodes": int(r["nodes"]),
                                 "cut_points": int(r["cut_points"]), "ratio": float(r["ratio"])})
                except (TypeError, ValueError):
                    fail(f"{path}:{line}: bad number")
            return rows
    except OSError as e:
        fail(f"{path}: cannot read ({e.strerror})")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("tsv", nargs="?", default=os.path.join(HERE, "kernel_regions.tsv"))
    ap.add_argument("--out", default=None, help="PNG to write (default: the TSV's name .png)")
    args = ap.parse_args()
    rows = read_rows(args.tsv)
    if not rows:
        fail(f"{args.tsv}: no regions")
    out = args.out or os.path.splitext(args.tsv)[0] + ".png"

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 4.5))
    for route in sorted({r["route"] for r in rows}):
        pts = [r for r in rows if r["route"] == route]
        ax.scatter([r["cut_points"] for r in pts], [r["ratio"] for r in pts],
                   s=[max(8, r["nodes"] / 400) for r in pts], alpha=0.6,
                   color=COLOURS.get(route, "black"), label=f"{route} ({len(pts)})")
    ax.axhline(1, color="black", linewidth=0.8)
    ax.axhline(20, color="tab:red", linewidth=0.8, linestyle="--", label="20x")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("cut points (reference = one search each)")
    ax.set_ylabel("reference time / fast time")
    ax.set_title("Across-a-cut kernel per region (size ~ nodes)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    tmp = out + ".tmp.png"
    fig.savefig(tmp, dpi=120)
    os.replace(tmp, out)
    print(out)


if __name__ == "__main__":
    main()
