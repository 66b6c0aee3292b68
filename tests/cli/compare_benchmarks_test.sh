#!/usr/bin/env bash
# Tests results/compare_benchmarks.py on small synthetic Google Benchmark JSON files: exit 1
# when a benchmark is slower than the threshold, 0 when not, 2 for bad input.
# Usage: bash tests/cli/compare_benchmarks_test.sh   (PYTHON overrides /usr/bin/python3)
set -euo pipefail

SCRIPT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)/results/compare_benchmarks.py"
PYTHON="${PYTHON:-/usr/bin/python3}"
TMP="$(mktemp -d)"
trap 'rm -rf "$TMP"' EXIT
failures=0

# A Google Benchmark JSON file with the given benchmark entries (comma-separated JSON objects).
write_json() {
  cat >"$1" <<EOF
{
  "context": {"date": "2026-01-01T00:00:00+00:00", "host_name": "test", "num_cpus": ${3:-2},
              "mhz_per_cpu": 2000, "library_build_type": "release"},
  "benchmarks": [$2]
}
EOF
}

# An iteration entry: name, real_time, unit (cpu_time = real_time).
it() { printf '{"name": "%s", "run_name": "%s", "run_type": "iteration", "iterations": 10, "real_time": %s, "cpu_time": %s, "time_unit": "%s"}' "$1" "$1" "$2" "$2" "$3"; }
# An aggregate entry: name, aggregate (mean/median/stddev), real_time, unit.
agg() { printf '{"name": "%s_%s", "run_name": "%s", "run_type": "aggregate", "aggregate_name": "%s", "iterations": 3, "real_time": %s, "cpu_time": %s, "time_unit": "%s"}' "$1" "$2" "$1" "$2" "$3" "$3" "$4"; }

# expect STATUS DESCRIPTION ARGS...: runs the script, checks its exit status, keeps its output.
expect() {
  local want="$1" what="$2" got=0
  shift 2
  "$PYTHON" "$SCRIPT" "$@" >"$TMP/out" 2>"$TMP/err" || got=$?
  if [[ $got == "$want" ]]; then
    echo "ok: $what (exit $got)"
  else
    echo "FAIL: $what: exit $got, expected $want"; cat "$TMP/out" "$TMP/err"
    failures=$((failures + 1))
  fi
}

# expect_output PATTERN DESCRIPTION: the last run's stdout+stderr matches the extended regex.
expect_output() {
  if grep -qE -- "$1" "$TMP/out" "$TMP/err"; then
    echo "ok: $2"
  else
    echo "FAIL: $2: no match for '$1' in:"; cat "$TMP/out" "$TMP/err"
    failures=$((failures + 1))
  fi
}

# BEFORE: BM_Slow 10 ms, BM_Same 100 us (3 repetitions: median 100), BM_Gone only here.
write_json "$TMP/before.json" "$(it BM_Slow 10 ms), $(it BM_Same 90 us), $(it BM_Same 100 us), \
$(it BM_Same 130 us), $(agg BM_Same mean 106.67 us), $(agg BM_Same median 100 us), \
$(agg BM_Same stddev 20.8 us), $(it BM_Gone 1 ms)"
# AFTER: BM_Slow 20 % slower (in us: 12000 us = 12 ms), BM_Same unchanged (in ns), BM_New only here.
write_json "$TMP/after.json" "$(it BM_Slow 12000 us), $(it BM_Same 100000 ns), $(it BM_New 5 ms)"

expect 1 "20 % slower with the default 5 % threshold" "$TMP/before.json" "$TMP/after.json"
expect_output '^BM_Slow +10 ms +12 ms +1\.200 +\+20\.0% +slower$' "BM_Slow row: units normalised, ratio 1.200, slower"
expect_output '^BM_Same .* 1\.000 +\+0\.0% +same$' "BM_Same uses the median aggregate"
expect_output '^geometric mean ratio after/before over 2 benchmarks: 1\.095' "geometric mean over both"
expect_output 'only in BEFORE \(1\): BM_Gone' "lists a benchmark only in BEFORE"
expect_output 'only in AFTER \(1\): BM_New' "lists a benchmark only in AFTER"
expect 0 "20 % slower with --threshold 30" "$TMP/before.json" "$TMP/after.json" --threshold 30
expect_output 'BM_Slow .* same$' "BM_Slow is 'same' within 30 %"
expect 1 "--threshold 19.9 still gates" "$TMP/before.json" "$TMP/after.json" --threshold 19.9
expect 0 "faster is not a failure" "$TMP/after.json" "$TMP/before.json"
expect_output 'BM_Slow .* faster$' "reversed: BM_Slow is faster"
expect 0 "--filter leaves out the slower one" "$TMP/before.json" "$TMP/after.json" --filter Same
expect 1 "--metric cpu_time and --markdown" "$TMP/before.json" "$TMP/after.json" --metric cpu_time --markdown
expect_output '^\| BM_Slow \| 10 ms \| 12 ms \| 1\.200 \| \+20\.0% \| slower \|$' "Markdown row"

write_json "$TMP/cpus.json" "$(it BM_Slow 10 ms)" 4
expect 0 "different CPU count compares" "$TMP/before.json" "$TMP/cpus.json"
expect_output '^warning: num_cpus differs' "warns when the CPU count differs"

# Bad input: exit 2 with one line 'error: ...'.
head -c 150 "$TMP/before.json" >"$TMP/truncated.json"
echo '{"benchmarks": "no"}' >"$TMP/not_gbench.json"
expect 2 "missing file" "$TMP/before.json" "$TMP/missing.json"
expect_output '^error: cannot read .*missing\.json' "missing file message"
expect 2 "truncated file" "$TMP/truncated.json" "$TMP/after.json"
expect_output '^error: .*truncated\.json is not JSON' "truncated file message"
expect 2 "JSON that is not a Google Benchmark file" "$TMP/before.json" "$TMP/not_gbench.json"
expect_output '^error: .*not a Google Benchmark JSON file' "not-a-benchmark-file message"
expect 2 "one file only" "$TMP/before.json"
expect 2 "bad --metric" "$TMP/before.json" "$TMP/after.json" --metric wall
expect 2 "negative --threshold" "$TMP/before.json" "$TMP/after.json" --threshold -5
expect 2 "nothing in common" "$TMP/before.json" "$TMP/after.json" --filter NoSuchBenchmark
[[ $(wc -l <"$TMP/err") == 1 ]] || { echo "FAIL: error is not one line"; failures=$((failures + 1)); }

if ((failures)); then
  echo "$failures check(s) failed"
  exit 1
fi
echo "all checks passed"
