#!/usr/bin/python3
"""Measures `tailor experiment`'s own cost per job (issue 10: under 50 ms) and whether a
suite of many small jobs finishes in the sum of its jobs' times over the parallelism.

For each --jobs K it runs a suite of N small jobs (a generated genus-2 surface, search
none, cross-evaluation on, as every experiment job) into a fresh folder and reports:
  wall            the command's wall time (suite check, jobs, summary; no plots)
  sum_jobs        the sum of the jobs' wall times as the runner recorded them (spawn to
                  reap: the process start, the job's work, its outputs)
  in_process      the sum of the jobs' own decompose totals (decomposition.json timings)
  overhead/job    (wall - sum_jobs / K) / N: what the runner adds per job
  start/job       (sum_jobs - in_process) / N: process start, outputs and cross-evaluation
                  per job (part of each job, not of the runner)
Writes results/runner_overhead.{md,tsv}.

Usage: /usr/bin/python3 results/runner_overhead.py [--n 100] [--jobs 1,2] [--tailor PATH]
Standard library only."""
import argparse
import glob
import json
import os
import shutil
import subprocess
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)


def run(tailor, work, n, k):
    suite = os.path.join(work, "suite.json")
    with open(suite, "w") as f:
        json.dump({"name": "overhead", "models": [{"generate": {"genus": 2, "vertices": 1000}}],
                   "grid": {"search": "none"}, "repeats": n, "threads": 1}, f)
    out = os.path.join(work, f"out{k}")
    shutil.rmtree(out, ignore_errors=True)
    # The generated model is made once, outside the measurement.
    subprocess.check_call([tailor, "experiment", suite, "--out", out, "--no-plots", "-q", "--shard", f"1/{n}"])
    shutil.rmtree(os.path.join(out, "jobs"))
    t0 = time.monotonic()
    subprocess.check_call([tailor, "experiment", suite, "--out", out, "--no-plots", "-q", "--jobs", str(k)])
    wall = time.monotonic() - t0
    jobs = [json.load(open(p)) for p in glob.glob(os.path.join(out, "jobs", "*", "job.json"))]
    decs = [json.load(open(p)) for p in glob.glob(os.path.join(out, "jobs", "*", "out", "decomposition.json"))]
    sum_jobs = sum(j["seconds"] for j in jobs)
    in_process = sum(d["timings"]["total"] for d in decs)
    return {"jobs_at_a_time": k, "n": len(jobs), "wall_s": wall, "sum_jobs_s": sum_jobs,
            "ideal_s": sum_jobs / k, "in_process_s": in_process,
            "overhead_per_job_ms": 1000 * (wall - sum_jobs / k) / len(jobs),
            "start_per_job_ms": 1000 * (sum_jobs - in_process) / len(jobs)}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--n", type=int, default=100)
    ap.add_argument("--jobs", default="1,2")
    ap.add_argument("--tailor", default=os.path.join(ROOT, "build", "tailor"))
    ap.add_argument("--out", default=os.path.join(HERE, "runner_overhead"))
    args = ap.parse_args()
    work = tempfile.mkdtemp(prefix="tailor-overhead-")
    rows = [run(args.tailor, work, args.n, int(k)) for k in args.jobs.split(",")]
    shutil.rmtree(work, ignore_errors=True)
    keys = list(rows[0].keys())
    with open(args.out + ".tsv", "w") as f:
        f.write("\t".join(keys) + "\n")
        for r in rows:
            f.write("\t".join(f"{r[k]:.4g}" if isinstance(r[k], float) else str(r[k]) for k in keys) + "\n")
    with open(args.out + ".md", "w") as f:
        f.write(f"`tailor experiment` on {args.n} small jobs (generated genus 2, ~1K vertices, search none, "
                "cross-evaluation on), by results/runner_overhead.py; 2-core shared machine.\n\n")
        f.write("| jobs at a time | jobs | wall s | sum of job s | sum / parallelism | runner overhead per job (ms) "
                "| process start + outputs + cross-evaluation per job (ms) |\n|---|---|---|---|---|---|---|\n")
        for r in rows:
            f.write(f"| {r['jobs_at_a_time']} | {r['n']} | {r['wall_s']:.2f} | {r['sum_jobs_s']:.2f} | "
                    f"{r['ideal_s']:.2f} | {r['overhead_per_job_ms']:.1f} | {r['start_per_job_ms']:.1f} |\n")
    for r in rows:
        print(r)
    print(f"wrote {args.out}.md and .tsv")


if __name__ == "__main__":
    main()
