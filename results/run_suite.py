#!/usr/bin/python3
"""Regenerates a committed experiment result from its committed suite.

Runs `tailor experiment experiments/suites/NAME.json --out WORK/NAME` (resumable:
an interrupted regeneration continues where it stopped), then copies the
summary (summary.tsv, summary.md) and its plots (*.png) into results/NAME/, and
runs the suite's table script when it has one (search_comparison ->
results/search_comparison.py).

Usage: /usr/bin/python3 results/run_suite.py NAME [--work DIR] [--jobs K]
       [--tailor PATH] [--mpi N]
  --work   where the jobs are kept (default build/experiments; not committed)
  --jobs   jobs at a time (default: the suite's own advice, 1 for timing suites)
  --mpi N  run over N MPI ranks instead (mpirun --oversubscribe)
Standard library only; runs on Debian's python3."""
import argparse
import glob
import os
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
# Suites whose timings are the result run one job at a time.
TIMING_SUITES = {"scaling", "incremental"}
TABLES = {"search_comparison": "search_comparison.py", "ablation": "ablation_table.py",
          "incremental": "incremental_table.py"}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("name")
    ap.add_argument("--work", default=os.path.join(ROOT, "build", "experiments"))
    ap.add_argument("--jobs", type=int, default=0)
    ap.add_argument("--tailor", default=os.path.join(ROOT, "build", "tailor"))
    ap.add_argument("--mpi", type=int, default=0)
    args = ap.parse_args()
    suite = os.path.join(ROOT, "experiments", "suites", args.name + ".json")
    if not os.path.exists(suite):
        sys.exit(f"error: no suite {suite}")
    if not os.path.exists(args.tailor):
        sys.exit(f"error: {args.tailor} not found (build first: bash scripts/build.sh)")
    work = os.path.join(args.work, args.name)
    jobs = args.jobs or (1 if args.name in TIMING_SUITES else 2)
    cmd = [args.tailor, "experiment", suite, "--out", work]
    if args.mpi:
        cmd = ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", str(args.mpi)] + cmd
    else:
        cmd += ["--jobs", str(jobs)]
    print(" ".join(cmd), flush=True)
    rc = subprocess.call(cmd)
    if rc not in (0,) and not (10 <= rc <= 110):
        sys.exit(f"error: the experiment stopped with status {rc}")
    dest = os.path.join(HERE, args.name)
    os.makedirs(dest, exist_ok=True)
    for f in ["summary.tsv", "summary.md"] + sorted(glob.glob(os.path.join(work, "*.png"))):
        shutil.copy(os.path.join(work, f), dest)
    if args.name in TABLES:
        subprocess.check_call([sys.executable, os.path.join(HERE, TABLES[args.name]),
                               os.path.join(work, "summary.tsv")])
    print(f"results/{args.name}/: summary.tsv, summary.md and plots"
          + (f" ({rc - 10} failed jobs: see the summary)" if rc else ""))


if __name__ == "__main__":
    main()
