#!/usr/bin/python3
"""Compare two Google Benchmark JSON files: a regression check to run before/after a change.

    /usr/bin/python3 results/compare_benchmarks.py BEFORE.json AFTER.json
        [--threshold PCT] [--metric real_time|cpu_time] [--filter REGEX] [--markdown]

BEFORE/AFTER are written by a benchmark binary with --benchmark_out=F --benchmark_out_format=json
(see results/run_benchmarks.sh). Benchmarks are matched by name. With repetitions the `median`
aggregate is used when present, else the mean of the iterations; times are normalised across
ns/us/ms/s. Prints the context of both files, a table (before, after, ratio after/before,
change %, verdict: `slower` above +PCT, `faster` below -PCT, else `same`; PCT defaults to 5), the
geometric mean of the ratios and the benchmarks found in only one file (or that errored).

Exit status: 0 when no benchmark is slower, 1 when at least one is slower than the threshold,
2 for usage or reading errors (one line `error: ...` on stderr).
Standard library only (runs on Debian's /usr/bin/python3).
"""

import argparse
import json
import math
import re
import sys

NS_PER_UNIT = {"ns": 1.0, "us": 1e3, "ms": 1e6, "s": 1e9}
CONTEXT_KEYS = ("date", "host_name", "num_cpus", "mhz_per_cpu", "library_build_type")


class InputError(Exception):
    """A file that cannot be read or is not a Google Benchmark JSON file."""


class Parser(argparse.ArgumentParser):
    def error(self, message):
        raise InputError(f"{message} (see --help)")


def parse_args(argv):
    p = Parser(description="Compare two Google Benchmark JSON files (before/after a change).")
    p.add_argument("before", help="JSON file of the run before the change")
    p.add_argument("after", help="JSON file of the run after the change")
    p.add_argument("--threshold", type=float, default=5.0, metavar="PCT",
                   help="change in %% beyond which a benchmark is slower/faster (default 5)")
    p.add_argument("--metric", choices=("real_time", "cpu_time"), default="real_time",
                   help="time to compare (default real_time)")
    p.add_argument("--filter", metavar="REGEX", help="only benchmarks whose name matches (re.search)")
    p.add_argument("--markdown", action="store_true", help="print the table as Markdown")
    args = p.parse_args(argv)
    if args.threshold < 0 or not math.isfinite(args.threshold):
        raise InputError("--threshold must be a non-negative number")
    try:
        args.filter = re.compile(args.filter) if args.filter is not None else None
    except re.error as e:
        raise InputError(f"--filter is not a valid regular expression: {e}")
    return args


def load(path):
    """Returns (context, benchmarks) of a Google Benchmark JSON file."""
    try:
        with open(path, encoding="utf-8") as f:
            data = json.load(f)
    except OSError as e:
        raise InputError(f"cannot read {path}: {e.strerror}")
    except (json.JSONDecodeError, UnicodeDecodeError) as e:
        raise InputError(f"{path} is not JSON: {e}")
    if (not isinstance(data, dict) or not isinstance(data.get("context"), dict)
            or not isinstance(data.get("benchmarks"), list)):
        raise InputError(f"{path} is not a Google Benchmark JSON file (no context/benchmarks)")
    for b in data["benchmarks"]:
        if not isinstance(b, dict) or not isinstance(b.get("name"), str):
            raise InputError(f"{path} is not a Google Benchmark JSON file (entry without a name)")
    return data["context"], data["benchmarks"]


def is_error(entry):
    return bool(entry.get("error_occurred")) or entry.get("skipped") not in (None, False, 0)


def time_ns(entry, metric, path):
    """The entry's time per iteration in nanoseconds."""
    value, unit = entry.get(metric), entry.get("time_unit", "ns")
    if not isinstance(value, (int, float)) or unit not in NS_PER_UNIT:
        raise InputError(f"{path}: benchmark {entry['name']} has no usable {metric}/time_unit")
    return float(value) * NS_PER_UNIT[unit]


def summarize(benchmarks, metric, path):
    """Returns ({name: time in ns}, set of names that errored), one time per benchmark:
    its median aggregate when present, else the mean of its iterations (else its mean aggregate)."""
    iterations, aggregates, errored = {}, {}, set()
    for b in benchmarks:
        name = b.get("run_name", b["name"])
        if is_error(b):
            errored.add(name)
        elif b.get("run_type") == "aggregate":
            if b.get("aggregate_name") in ("median", "mean"):
                aggregates[(name, b["aggregate_name"])] = time_ns(b, metric, path)
        else:
            iterations.setdefault(name, []).append(time_ns(b, metric, path))
    times = {}
    for name in {n for n, _ in aggregates} | set(iterations):
        if (name, "median") in aggregates:
            times[name] = aggregates[(name, "median")]
        elif name in iterations:
            times[name] = sum(iterations[name]) / len(iterations[name])
        else:
            times[name] = aggregates[(name, "mean")]
    return times, errored - set(times)


def display_unit(ns):
    for unit in ("s", "ms", "us"):
        if ns >= NS_PER_UNIT[unit]:
            return unit
    return "ns"


def fmt_time(ns, unit):
    return f"{ns / NS_PER_UNIT[unit]:.4g} {unit}"


def verdict(change_pct, threshold):
    if change_pct > threshold:
        return "slower"
    if change_pct < -threshold:
        return "faster"
    return "same"


def compare(before, after, threshold):
    """Rows (name, before_ns, after_ns, ratio, change %, verdict) of the benchmarks in both."""
    rows = []
    for name in sorted(set(before) & set(after)):
        b, a = before[name], after[name]
        ratio = a / b if b > 0 else math.inf if a > 0 else 1.0
        change = (ratio - 1.0) * 100.0
        rows.append((name, b, a, ratio, change, verdict(change, threshold)))
    return rows


def geometric_mean(ratios):
    finite = [r for r in ratios if 0 < r < math.inf]
    return math.exp(sum(map(math.log, finite)) / len(finite)) if finite else None


def format_table(header, cells, markdown, left_columns=1):
    """Lines of a table, plain (aligned) or Markdown; columns after left_columns align right."""
    if markdown:
        lines = ["| " + " | ".join(header) + " |",
                 "|" + "|".join("---" if i < left_columns else "---:" for i in range(len(header))) + "|"]
        return lines + ["| " + " | ".join(row) + " |" for row in cells]
    widths = [max(len(r[i]) for r in [header] + cells) for i in range(len(header))]
    def line(row):
        return "  ".join(c.ljust(w) if i < left_columns else c.rjust(w)
                         for i, (c, w) in enumerate(zip(row, widths))).rstrip()
    return [line(header), line(["-" * w for w in widths])] + [line(r) for r in cells]


def context_lines(ctx_before, ctx_after, markdown):
    cells = [[k, str(ctx_before.get(k, "?")), str(ctx_after.get(k, "?"))] for k in CONTEXT_KEYS]
    return format_table(["context", "before", "after"], cells, markdown, left_columns=3)


def context_warnings(ctx_before, ctx_after):
    warnings = []
    types = (ctx_before.get("library_build_type"), ctx_after.get("library_build_type"))
    if "debug" in types and types[0] != types[1]:
        warnings.append(f"warning: library_build_type differs ({types[0]} vs {types[1]}): "
                        "the comparison is not meaningful")
    elif "debug" in types:
        warnings.append("warning: both files report library_build_type=debug (this is the Google "
                        "Benchmark library's build, not Tailor's; Debian 12's libbenchmark always "
                        "reports debug)")
    if ctx_before.get("num_cpus") != ctx_after.get("num_cpus"):
        warnings.append(f"warning: num_cpus differs ({ctx_before.get('num_cpus')} vs "
                        f"{ctx_after.get('num_cpus')}): the comparison is not meaningful")
    if ctx_before.get("host_name") != ctx_after.get("host_name"):
        warnings.append(f"warning: host_name differs ({ctx_before.get('host_name')} vs "
                        f"{ctx_after.get('host_name')}): timings of different machines")
    return warnings


def result_table(rows, metric, threshold, markdown):
    cells = []
    for name, b, a, ratio, change, v in rows:
        unit = display_unit(b)
        cells.append([name, fmt_time(b, unit), fmt_time(a, unit), f"{ratio:.3f}",
                      f"{change:+.1f}%", v])
    header = ["benchmark", f"before ({metric})", "after", "ratio", "change", f"verdict (±{threshold:g}%)"]
    return format_table(header, cells, markdown)


def unmatched_lines(before, after, errored_before, errored_after):
    lines = []
    for label, names in (("only in BEFORE", set(before) - set(after) - errored_after),
                         ("only in AFTER", set(after) - set(before) - errored_before),
                         ("errored in BEFORE", errored_before),
                         ("errored in AFTER", errored_after)):
        if names:
            lines.append(f"{label} ({len(names)}): " + ", ".join(sorted(names)))
    return lines


def keep(times, errored, pattern):
    if pattern is None:
        return times, errored
    return ({n: t for n, t in times.items() if pattern.search(n)},
            {n for n in errored if pattern.search(n)})


def main(argv):
    args = parse_args(argv)
    ctx_b, bench_b = load(args.before)
    ctx_a, bench_a = load(args.after)
    before, err_b = keep(*summarize(bench_b, args.metric, args.before), args.filter)
    after, err_a = keep(*summarize(bench_a, args.metric, args.after), args.filter)
    rows = compare(before, after, args.threshold)
    if not rows:
        raise InputError("no benchmark is in both files" + (" (after --filter)" if args.filter else ""))

    for w in context_warnings(ctx_b, ctx_a):
        print(w, file=sys.stderr)
    out = context_lines(ctx_b, ctx_a, args.markdown) + [""]
    out += result_table(rows, args.metric, args.threshold, args.markdown) + [""]
    gm = geometric_mean(r[3] for r in rows)
    slower = sum(r[5] == "slower" for r in rows)
    faster = sum(r[5] == "faster" for r in rows)
    gm_text = f"{gm:.3f} ({(gm - 1) * 100:+.1f}%)" if gm is not None else "n/a"
    out.append(f"geometric mean ratio after/before over {len(rows)} benchmarks: {gm_text}; "
               f"{slower} slower, {faster} faster, {len(rows) - slower - faster} same")
    out += unmatched_lines(before, after, err_b, err_a)
    print("\n".join(out))
    return 1 if slower else 0


if __name__ == "__main__":
    try:
        sys.exit(main(sys.argv[1:]))
    except InputError as e:
        print(f"error: {e}", file=sys.stderr)
        sys.exit(2)
