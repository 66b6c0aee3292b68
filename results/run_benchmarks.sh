#!/usr/bin/env bash
# Runs Tailor's Google Benchmark suites and keeps their JSON output, one file per suite, for
# results/compare_benchmarks.py (a before/after regression check).
#
# All suites are linked into one binary (build/tailor_benchmarks); a suite is one source file
# benchmarks/<suite>_benchmark.cpp, and its benchmarks are the BM_* families registered there.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
OUT="$ROOT/results/benchmarks"
BINARY="$ROOT/build/tailor_benchmarks"

usage() {
  cat <<EOF
usage: results/run_benchmarks.sh [--out DIR] [--binary PATH] [--list] [SUITE ...] [-- ARGS ...]

Runs each SUITE (default: all; the stems of benchmarks/*_benchmark.cpp: $(all_suites | paste -sd' '))
with --benchmark_out=DIR/SUITE.json --benchmark_out_format=json, one suite at a time, and
overwrites DIR/SUITE.json only when the run succeeds. ARGS after -- go to the binary, e.g.
  --benchmark_repetitions=3  --benchmark_min_time=0.5 (seconds, Google Benchmark 1.7)
  --benchmark_filter=REGEX   (applied within each suite; suites with no match are skipped)

  --out DIR      where the JSON files go (default results/benchmarks)
  --binary PATH  the benchmark binary (default build/tailor_benchmarks)
  --list         print each suite's benchmarks (after any --benchmark_filter) and exit

Compare two runs with: /usr/bin/python3 results/compare_benchmarks.py BEFORE.json AFTER.json
EOF
}

all_suites() {
  for f in "$ROOT"/benchmarks/*_benchmark.cpp; do basename "$f" _benchmark.cpp; done
}

# The BM_* families registered in a suite's source file, one per line.
suite_families() {
  grep -oE 'BENCHMARK(_CAPTURE|_TEMPLATE[0-9]*)?\((BM_[A-Za-z0-9_]+)' \
    "$ROOT/benchmarks/$1_benchmark.cpp" | sed 's/.*(//' | sort -u
}

# The benchmarks (full names, as listed by the binary) of suite $1 among the names on stdin.
suite_benchmarks() {
  awk -F/ -v fams="$(suite_families "$1" | tr '\n' ' ')" \
    'BEGIN { n = split(fams, f, " "); for (i = 1; i <= n; i++) want[f[i]] = 1 } ($1 in want)'
}

# An anchored regex matching exactly the names on stdin.
exact_filter() {
  printf '^(%s)$' "$(sed 's/[][\.*+?^$(){}|]/\\&/g' | paste -sd'|')"
}

suites=()
args=()
filter=()
list=0
while (($#)); do
  case "$1" in
    --out) OUT="${2:?--out needs a directory}"; shift 2 ;;
    --binary) BINARY="${2:?--binary needs a path}"; shift 2 ;;
    --list) list=1; shift ;;
    -h|--help) usage; exit 0 ;;
    --) shift; args+=("$@"); break ;;
    -*) echo "error: unknown option $1 (see --help)" >&2; exit 2 ;;
    *) suites+=("$1"); shift ;;
  esac
done
# The user's filter selects within the suites; every other argument goes to the binary as is.
rest=()
for a in ${args[@]+"${args[@]}"}; do
  if [[ $a == --benchmark_filter=* ]]; then filter=("$a"); else rest+=("$a"); fi
done
((${#suites[@]})) || mapfile -t suites < <(all_suites)

[[ -x $BINARY ]] || { echo "error: $BINARY is not an executable (build the tailor_benchmarks target)" >&2; exit 2; }
for s in "${suites[@]}"; do
  [[ -f $ROOT/benchmarks/${s}_benchmark.cpp ]] ||
    { echo "error: no suite $s (known: $(all_suites | paste -sd' '))" >&2; exit 2; }
done

listed="$("$BINARY" --benchmark_list_tests=true ${filter[@]+"${filter[@]}"})"
mkdir -p "$OUT"
json=""
trap 'if [[ -n $json ]]; then rm -f "$json.tmp"; fi' EXIT  # no half-written file after a failure
for s in "${suites[@]}"; do
  names="$(suite_benchmarks "$s" <<<"$listed")"
  if [[ -z $names ]]; then
    echo "== $s: no benchmark matches, skipped" >&2
    continue
  fi
  if ((list)); then
    echo "== $s"; echo "$names"
    continue
  fi
  json="$OUT/$s.json"
  echo "== $s -> $json" >&2
  "$BINARY" --benchmark_filter="$(exact_filter <<<"$names")" \
    --benchmark_out="$json.tmp" --benchmark_out_format=json ${rest[@]+"${rest[@]}"}
  mv "$json.tmp" "$json"
done
json=""
