#!/usr/bin/env python3
"""Plots of an experiment folder's summary (`tailor experiment`, DIR/summary.tsv).

Writes into DIR:
  reduction.png      cost reduction (%) per model, one bar per configuration
  cross_eval.png     the ablation heat map: rows = optimized criterion, columns =
                     evaluated criterion, cell = mean change of the evaluated cost
                     relative to the length-optimized (or first) criterion's, per model
  time_vs_size.png   job time vs V (log-log) per strategy with the fitted exponent
  time_vs_genus.png  initial-PD and per-move time vs genus (log-log), per size class,
                     with the fitted exponents
  cost_vs_time.png   best cost so far (relative to the initial PD) vs search time, one
                     line per job, coloured by strategy, one panel per model (read from
                     each job's trajectory.h5; needs python3-h5py)

Usage: /usr/bin/python3 results/plot_experiment.py DIR
Runs on Debian's python3 with python3-matplotlib and python3-numpy."""
import csv
import math
import os
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def load(path):
    with open(path) as f:
        return [r for r in csv.DictReader(f, delimiter="\t")]


def num(x):
    try:
        return float(x)
    except (TypeError, ValueError):
        return math.nan


def config_label(r):
    keys = [k for k in ("criterion", "search", "kernel", "pairing", "alpha_m", "alpha_s") if r.get(k)]
    return " ".join(r[k] for k in keys) or "defaults"


def reduction(rows, out):
    ok = [r for r in rows if r["status"] == "ok"]
    models = sorted({r["model"] for r in ok})
    configs = sorted({config_label(r) for r in ok})
    if not models:
        return
    width = 0.8 / max(len(configs), 1)
    fig, ax = plt.subplots(figsize=(max(6, 1.2 * len(models) * max(1, len(configs)) / 3), 4))
    for i, c in enumerate(configs):
        vals = []
        for m in models:
            v = [num(r["reduction_percent"]) for r in ok if r["model"] == m and config_label(r) == c]
            vals.append(np.nanmean(v) if v else math.nan)
        ax.bar(np.arange(len(models)) + i * width, vals, width, label=c)
    ax.set_xticks(np.arange(len(models)) + 0.4 - width / 2)
    ax.set_xticklabels(models, rotation=30, ha="right")
    ax.set_ylabel("cost reduction by the search (%)")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "reduction.png"), dpi=120)
    plt.close(fig)


def cross_eval(rows, out):
    ok = [r for r in rows if r["status"] == "ok" and r.get("criterion")]
    evals = [k for k in (rows[0].keys() if rows else []) if k.startswith("eval_")]
    optimized = sorted({r["criterion"] for r in ok})
    if not ok or not evals or len(optimized) < 1:
        return
    base = "length" if "length" in optimized else optimized[0]
    grid = np.full((len(optimized), len(evals)), np.nan)
    for i, c in enumerate(optimized):
        for j, e in enumerate(evals):
            changes = []
            for m in {r["model"] for r in ok}:
                mine = [num(r[e]) for r in ok if r["model"] == m and r["criterion"] == c]
                ref = [num(r[e]) for r in ok if r["model"] == m and r["criterion"] == base]
                if mine and ref and np.nanmean(ref) != 0:
                    changes.append(100 * (np.nanmean(mine) - np.nanmean(ref)) / abs(np.nanmean(ref)))
            if changes:
                grid[i, j] = np.mean(changes)
    fig, ax = plt.subplots(figsize=(1.2 * len(evals) + 2, 0.6 * len(optimized) + 2))
    im = ax.imshow(grid, cmap="coolwarm", vmin=-np.nanmax(np.abs(grid)) if np.isfinite(grid).any() else -1,
                   vmax=np.nanmax(np.abs(grid)) if np.isfinite(grid).any() else 1)
    ax.set_xticks(range(len(evals)))
    ax.set_xticklabels([e[5:] for e in evals], rotation=30, ha="right")
    ax.set_yticks(range(len(optimized)))
    ax.set_yticklabels(optimized)
    ax.set_xlabel("evaluated criterion")
    ax.set_ylabel("optimized criterion")
    for i in range(len(optimized)):
        for j in range(len(evals)):
            if np.isfinite(grid[i, j]):
                ax.text(j, i, f"{grid[i, j]:+.1f}%", ha="center", va="center", fontsize=7)
    ax.set_title(f"change of each cost against optimizing {base} (mean over models)", fontsize=9)
    fig.colorbar(im, ax=ax)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "cross_eval.png"), dpi=120)
    plt.close(fig)


def time_vs_size(rows, out):
    ok = [r for r in rows if r["status"] == "ok" and num(r.get("vertices")) > 0]
    if not ok:
        return
    fig, ax = plt.subplots(figsize=(6, 4))
    by = defaultdict(list)
    for r in ok:
        by[r.get("search") or "default"].append((num(r["vertices"]), num(r["total_s"])))
    for s, pts in sorted(by.items()):
        v = np.array([p[0] for p in pts])
        t = np.array([p[1] for p in pts])
        keep = (v > 0) & (t > 0)
        label = s
        if keep.sum() >= 2 and len(set(v[keep])) >= 2:
            slope, icpt = np.polyfit(np.log(v[keep]), np.log(t[keep]), 1)
            label += f" (t ~ V^{slope:.2f})"
            xs = np.linspace(np.log(v[keep].min()), np.log(v[keep].max()), 20)
            ax.plot(np.exp(xs), np.exp(icpt + slope * xs), "--", lw=0.8)
        ax.scatter(v, t, s=12, label=label)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("vertices")
    ax.set_ylabel("decompose total (s)")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "time_vs_size.png"), dpi=120)
    plt.close(fig)


def time_vs_genus(rows, out):
    ok = [r for r in rows if r["status"] == "ok" and num(r.get("genus")) > 0 and num(r.get("vertices")) > 0]
    if len({num(r["genus"]) for r in ok}) < 2:
        return
    # Size classes: vertex counts within a factor 1.5 of each other share a line.
    sizes = sorted({num(r["vertices"]) for r in ok})
    classes = []
    for v in sizes:
        if classes and v <= classes[-1][0] * 1.5:
            classes[-1][1].add(v)
        else:
            classes.append((v, {v}))
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    for ax, column, title in ((axes[0], "init_pd_s", "initial decomposition (s)"),
                              (axes[1], "move_s", "mean seconds per evaluated move")):
        for base, members in classes:
            pts = [(num(r["genus"]), num(r.get(column))) for r in ok if num(r["vertices"]) in members]
            pts = [(g, t) for g, t in pts if t > 0]
            if not pts:
                continue
            g = np.array([p[0] for p in pts])
            t = np.array([p[1] for p in pts])
            label = f"V ~ {int(base):,}"
            if len(set(g)) >= 2:
                slope, icpt = np.polyfit(np.log(g), np.log(t), 1)
                label += f" (t ~ g^{slope:.2f})"
                xs = np.linspace(np.log(g.min()), np.log(g.max()), 20)
                ax.plot(np.exp(xs), np.exp(icpt + slope * xs), "--", lw=0.8)
            ax.scatter(g, t, s=12, label=label)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("genus")
        ax.set_ylabel(title)
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "time_vs_genus.png"), dpi=120)
    plt.close(fig)


def trajectory_curve(path):
    """(elapsed seconds, best total cost so far) of every logged step, or None."""
    try:
        import h5py
    except ImportError:
        return None
    try:
        with h5py.File(path, "r") as f:
            if "steps" not in f:
                return None
            steps = sorted(f["steps"].keys())
            t = [float(f["steps"][s].attrs["elapsed"]) for s in steps]
            c = [float(f["steps"][s].attrs["total_cost"]) for s in steps]
    except (OSError, KeyError):
        return None
    best = np.minimum.accumulate(np.array(c))
    return np.array(t), best


def cost_vs_time(rows, out):
    ok = [r for r in rows if r["status"] == "ok" and r.get("search") not in (None, "", "none")]
    models = sorted({r["model"] for r in ok})[:12]
    if not models:
        return
    strategies = sorted({r.get("search") or "greedy" for r in ok})
    colours = {s: plt.cm.tab10(i % 10) for i, s in enumerate(strategies)}
    cols = min(4, len(models))
    nrows = (len(models) + cols - 1) // cols
    fig, axes = plt.subplots(nrows, cols, figsize=(3.6 * cols, 2.8 * nrows), squeeze=False)
    drawn = False
    for k, m in enumerate(models):
        ax = axes[k // cols][k % cols]
        for r in ok:
            if r["model"] != m:
                continue
            curve = trajectory_curve(os.path.join(out, "jobs", r["id"], "out", "trajectory.h5"))
            if curve is None or len(curve[0]) == 0 or curve[1][0] == 0:
                continue
            t, best = curve
            ax.step(np.maximum(t, 1e-4), best / best[0], where="post",
                    color=colours[r.get("search") or "greedy"], lw=0.9, alpha=0.8)
            drawn = True
        ax.set_xscale("log")
        ax.set_title(m, fontsize=8)
        ax.set_xlabel("search time (s)", fontsize=7)
        ax.set_ylabel("best cost / initial", fontsize=7)
        ax.tick_params(labelsize=6)
    for k in range(len(models), nrows * cols):
        axes[k // cols][k % cols].axis("off")
    if not drawn:
        plt.close(fig)
        return
    handles = [plt.Line2D([], [], color=colours[s], label=s) for s in strategies]
    fig.legend(handles=handles, loc="upper right", fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "cost_vs_time.png"), dpi=120)
    plt.close(fig)


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: plot_experiment.py DIR")
    out = sys.argv[1]
    rows = load(os.path.join(out, "summary.tsv"))
    reduction(rows, out)
    cross_eval(rows, out)
    time_vs_size(rows, out)
    time_vs_genus(rows, out)
    cost_vs_time(rows, out)


if __name__ == "__main__":
    main()
