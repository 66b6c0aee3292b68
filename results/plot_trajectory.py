#!/usr/bin/python3
"""Plots a Tailor trajectory log (the HDF5 file of a decomposition search;
schema in docs/trajectory-log.md).

Usage: /usr/bin/python3 results/plot_trajectory.py LOG.h5 [--out PREFIX]

Writes PREFIX_cost.png (total cost of every accepted step, over the costs of
the candidates evaluated from it), PREFIX_moves.png (time per evaluated
candidate and per accepted step, by move type) and PREFIX_summary.csv (one row
per accepted step: step, move, moved_cycle, total_cost, seconds), and prints a
short summary. PREFIX defaults to LOG without its .h5 suffix. Works on the log
of a live or killed run (whatever was flushed). Exits 1 with a one-line
message when the log is missing or is not a readable trajectory log.

Needs Debian's python3-h5py, python3-numpy and python3-matplotlib.
"""

import argparse
import csv
import math
import os
import sys

PROG = "plot_trajectory"
MOVE_COLORS = {"init": "black", "A": "tab:blue", "S": "tab:orange"}
DEFAULT_OUTCOMES = {"accepted": 0, "rejected": 1, "failed": 2, "visited": 3, "lookahead": 4}


class LogError(Exception):
    """The file is HDF5 but not a (readable) trajectory log."""


def fail(message):
    print(f"{PROG}: {message}", file=sys.stderr)
    sys.exit(1)


def text(value):
    """An HDF5 string attribute as str (h5py gives str or bytes)."""
    if isinstance(value, bytes):
        return value.decode("utf-8", "replace")
    if hasattr(value, "item"):  # numpy scalar / 0-d array
        value = value.item()
        if isinstance(value, bytes):
            return value.decode("utf-8", "replace")
    return str(value)


def read_log(h5py, np, f):
    """The log's steps and candidates as plain Python data."""
    if "steps" not in f:
        raise LogError("no /steps group")
    names = list(f["steps"].keys())
    try:
        names.sort(key=int)
    except ValueError:
        raise LogError("/steps has entries that are not step numbers") from None
    steps = []
    for i, name in enumerate(names):
        if int(name) != i:
            raise LogError(f"/steps/{name} out of sequence (expected step {i})")
        a = f["steps"][name].attrs
        for key in ("move", "moved_cycle", "total_cost", "seconds", "elapsed"):
            if key not in a:
                raise LogError(f"/steps/{name} lacks attribute '{key}'")
        steps.append({
            "step": i,
            "move": text(a["move"]),
            "moved_cycle": int(a["moved_cycle"]),
            "total_cost": float(a["total_cost"]),
            "seconds": float(a["seconds"]),
            "elapsed": float(a["elapsed"]),
        })

    cands = None
    if "candidates" in f:
        rows = f["candidates"][()]
        fields = rows.dtype.names or ()
        for field in ("step", "move", "cost", "seconds", "outcome"):
            if field not in fields:
                raise LogError(f"/candidates has no field '{field}'")
        codes = h5py.check_enum_dtype(f["candidates"].dtype["outcome"]) or DEFAULT_OUTCOMES
        names_of = {int(v): k for k, v in codes.items()}
        cands = {
            "step": np.asarray(rows["step"], dtype=np.int64),
            "move": np.array([chr(int(m)) for m in rows["move"]], dtype=object),
            "cost": np.asarray(rows["cost"], dtype=np.float64),
            "seconds": np.asarray(rows["seconds"], dtype=np.float64),
            "outcome": np.array([names_of.get(int(o), f"code{int(o)}") for o in rows["outcome"]],
                                dtype=object),
        }
    root = f.attrs
    # A joint log (tailor consistent) keeps each input's attributes in
    # /surfaces/NNN; its steps and candidates are the shared, summed ones.
    surface = root
    inputs = None
    if "surfaces" in f:
        groups = [f["surfaces"][k] for k in sorted(f["surfaces"])]
        if groups:
            surface = groups[0].attrs
            inputs = " + ".join(os.path.basename(text(g.attrs["input_path"]))
                                for g in groups if "input_path" in g.attrs)
    info = {
        "input_path": inputs or (text(surface["input_path"]) if "input_path" in surface else "?"),
        "genus": int(surface["genus"]) if "genus" in surface else None,
        "boundaries": int(surface["boundaries"]) if "boundaries" in surface else None,
        "status": text(root["status"]) if "status" in root else "unknown",
    }
    return info, steps, cands


def plot_cost(plt, np, path, info, steps, cands, title):
    fig, ax = plt.subplots(figsize=(8, 4.5))
    costs = [s["total_cost"] for s in steps]
    if cands is not None and len(cands["cost"]):
        ok = np.isfinite(cands["cost"])
        if ok.any():
            jitter = (np.arange(ok.sum()) % 7 - 3) * 0.04
            ax.scatter(cands["step"][ok] + 0.5 + jitter, cands["cost"][ok], s=6, color="0.7",
                       label="evaluated candidates (at step + 0.5)", zorder=1)
            # Keep the accepted steps readable when some candidates are far worse.
            top = max(max(costs, default=-math.inf), float(np.percentile(cands["cost"][ok], 95)))
            bottom = min(min(costs, default=math.inf), float(cands["cost"][ok].min()))
            if math.isfinite(top) and math.isfinite(bottom) and top > bottom:
                margin = 0.05 * (top - bottom)
                ax.set_ylim(bottom - margin, top + margin)
    if steps:
        ax.plot([s["step"] for s in steps], costs, color="0.3", linewidth=1, zorder=2)
        for move, color in MOVE_COLORS.items():
            pts = [s for s in steps if s["move"] == move]
            if pts:
                ax.scatter([s["step"] for s in pts], [s["total_cost"] for s in pts], color=color,
                           s=24, zorder=3, label=f"accepted: {move}")
    else:
        ax.text(0.5, 0.5, "no steps", transform=ax.transAxes, ha="center")
    ax.set_xlabel("accepted step")
    ax.set_ylabel("total cost")
    ax.set_title(title)
    ax.grid(alpha=0.3)
    ax.legend(fontsize="small")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_moves(plt, np, path, steps, cands, title):
    fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4.5))
    if cands is not None and len(cands["seconds"]):
        index = np.arange(len(cands["seconds"]))
        for move in ("A", "S"):
            sel = cands["move"] == move
            if sel.any():
                total = cands["seconds"][sel].sum()
                left.scatter(index[sel], cands["seconds"][sel], s=8, color=MOVE_COLORS[move],
                             label=f"{move}: {int(sel.sum())} in {total:.3g} s")
        failed = cands["outcome"] == "failed"
        if failed.any():
            left.scatter(index[failed], cands["seconds"][failed], s=30, facecolors="none",
                         edgecolors="red", label=f"failed ({int(failed.sum())})")
        positive = cands["seconds"][cands["seconds"] > 0]
        if len(positive) and positive.max() > 100 * positive.min():
            left.set_yscale("log")
        left.legend(fontsize="small")
    else:
        left.text(0.5, 0.5, "no candidates", transform=left.transAxes, ha="center")
    left.set_xlabel("evaluated candidate (in order)")
    left.set_ylabel("seconds")
    left.set_title("time per evaluated candidate")
    left.grid(alpha=0.3)

    if steps:
        for move, color in MOVE_COLORS.items():
            pts = [s for s in steps if s["move"] == move]
            if pts:
                total = sum(s["seconds"] for s in pts)
                right.bar([s["step"] for s in pts], [s["seconds"] for s in pts], color=color,
                          label=f"{move}: {len(pts)} in {total:.3g} s")
        right.legend(fontsize="small")
    else:
        right.text(0.5, 0.5, "no steps", transform=right.transAxes, ha="center")
    right.set_xlabel("accepted step")
    right.set_ylabel("seconds")
    right.set_title("time per accepted step")
    right.grid(alpha=0.3, axis="y")
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def write_summary_csv(path, steps):
    with open(path, "w", newline="") as out:
        w = csv.writer(out, lineterminator="\n")
        w.writerow(["step", "move", "moved_cycle", "total_cost", "seconds"])
        for s in steps:
            w.writerow([s["step"], s["move"], s["moved_cycle"], repr(s["total_cost"]),
                        repr(s["seconds"])])


def summary_lines(log, info, steps, cands):
    topo = ""
    if info["genus"] is not None:
        topo = f" (genus {info['genus']}, {info['boundaries']} boundaries)"
    lines = [f"{log}: input {info['input_path']}{topo}, status {info['status']}"]
    if steps:
        first, last = steps[0]["total_cost"], steps[-1]["total_cost"]
        change = f" ({100 * (last - first) / abs(first):+.1f}%)" if first else ""
        moves = {m: sum(1 for s in steps[1:] if s["move"] == m) for m in ("A", "S")}
        lines.append(f"steps: {len(steps)} (A {moves['A']}, S {moves['S']}), "
                     f"total cost {first:.6g} -> {last:.6g}{change}, "
                     f"elapsed {steps[-1]['elapsed']:.3g} s")
    else:
        lines.append("steps: none")
    if cands is not None and len(cands["seconds"]):
        outcomes = {}
        for o in cands["outcome"]:
            outcomes[o] = outcomes.get(o, 0) + 1
        by_outcome = ", ".join(f"{k} {v}" for k, v in sorted(outcomes.items()))
        by_move = ", ".join(
            f"{m}: {int((cands['move'] == m).sum())} in "
            f"{cands['seconds'][cands['move'] == m].sum():.3g} s" for m in ("A", "S"))
        lines.append(f"candidates: {len(cands['seconds'])} ({by_outcome}); {by_move}")
    else:
        lines.append("candidates: none")
    return lines


def main():
    parser = argparse.ArgumentParser(prog=PROG, description=__doc__.split("\n\n")[0])
    parser.add_argument("log", help="trajectory log (.h5)")
    parser.add_argument("--out", metavar="PREFIX",
                        help="output prefix (default: LOG without .h5)")
    args = parser.parse_args()
    try:
        import h5py
        import numpy as np
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError as e:
        fail(f"needs h5py, numpy and matplotlib ({e}); on Debian: "
             "apt-get install python3-h5py python3-numpy python3-matplotlib")

    log = args.log
    if not os.path.exists(log):
        fail(f"{log}: no such file")
    if os.path.isdir(log):
        fail(f"{log}: is a directory, not a trajectory log")
    try:
        f = h5py.File(log, "r")
    except OSError as e:
        fail(f"{log}: not a readable HDF5 file ({str(e).splitlines()[0] if str(e) else e})")
    try:
        with f:
            info, steps, cands = read_log(h5py, np, f)
    except LogError as e:
        fail(f"{log}: not a Tailor trajectory log ({e})")
    except (KeyError, OSError, ValueError, TypeError, RuntimeError) as e:
        fail(f"{log}: corrupt trajectory log ({type(e).__name__}: {e})")

    prefix = args.out
    if prefix is None:
        prefix = log[:-3] if log.endswith(".h5") else log
    out_dir = os.path.dirname(prefix)
    if out_dir:
        os.makedirs(out_dir, exist_ok=True)
    title = f"{os.path.basename(info['input_path'])} ({info['status']})"
    cost_png, moves_png, csv_path = (prefix + "_cost.png", prefix + "_moves.png",
                                     prefix + "_summary.csv")
    try:
        plot_cost(plt, np, cost_png, info, steps, cands, title)
        plot_moves(plt, np, moves_png, steps, cands, title)
        write_summary_csv(csv_path, steps)
    except OSError as e:
        fail(f"cannot write the outputs ({e})")
    for line in summary_lines(log, info, steps, cands):
        print(line)
    print(f"wrote {cost_png}, {moves_png}, {csv_path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
