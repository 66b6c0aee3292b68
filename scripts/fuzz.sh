#!/usr/bin/env bash
# Builds the libFuzzer targets with clang, AddressSanitizer and
# UndefinedBehaviorSanitizer into ./build-fuzz: one per mesh reader, and one per
# reader of Tailor's own formats (decomposition.json, correspondence, surgery
# plan, loops file, experiment suite, trajectory .h5, map .h5; see
# tests/fuzz/output_fuzz.cpp). Seeds: generated surfaces and small
# hand-written meshes; for the other readers tests/fuzz/corpus/<reader>/ (valid
# and invalid examples) and the outputs of a small `tailor decompose` and
# `tailor map`. Every mesh fuzzer runs FUZZ_SECONDS (default 60), every other
# one FUZZ_OUTPUT_SECONDS (default 20). Exits non-zero on the first crash,
# leak, hang (> 10 s per input), sanitizer report or exception other than the
# one-line errors; the failing input is kept in build-fuzz/findings/.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${FUZZ_SECONDS:-60}"
output_seconds="${FUZZ_OUTPUT_SECONDS:-20}"
readers="decomposition correspondence surgery loops suite trajectory map"
bash scripts/install-deps.sh
CC=clang CXX=clang++ cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DTAILOR_FUZZ=ON -DTAILOR_BUILD_TESTS=OFF -DTAILOR_BUILD_BENCHMARKS=OFF > /dev/null
cmake --build build-fuzz --target fuzz_off fuzz_obj fuzz_ply fuzz_stl $(printf 'fuzz_%s ' $readers)
# Seeds come from the regular CLI (scripts/build.sh; not from build-fuzz:
# clang 14 cannot compile framework/map); without one, build it.
tailor=build/tailor
[ -x "$tailor" ] || bash scripts/build.sh

corpus=build-fuzz/corpus
# Findings are this run's only (an earlier run's failing inputs stay in its log).
rm -rf build-fuzz/findings
mkdir -p "$corpus"/{off,obj,ply,stl} build-fuzz/findings
export ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=1
# The fuzzers write each input to a file under TMPDIR: a private folder in
# memory when there is one (about 40 times the executions of a disk /tmp).
shm=/tmp
[ -d /dev/shm ] && [ -w /dev/shm ] && shm=/dev/shm
TMPDIR="$(mktemp -d "$shm/tailor-fuzz.XXXXXX")"
export TMPDIR
trap 'rm -rf "$TMPDIR"' EXIT
export LSAN_OPTIONS="suppressions=$PWD/tests/fuzz/lsan.supp"
for ext in off obj ply; do
  "$tailor" generate --genus 2 --vertices 1000 --out "$corpus/$ext/g2.$ext" > /dev/null
done
printf 'OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n' \
  > "$corpus/off/tetra.off"
printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2/1 4/1\nf -4 -1 -2\nf 2 3 4\n' \
  > "$corpus/obj/tetra.obj"
printf 'ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n' \
  > "$corpus/ply/tetra.ply"
printf 'solid t\nfacet normal 0 0 -1\nouter loop\nvertex 0 0 0\nvertex 0 1 0\nvertex 1 0 0\nendloop\nendfacet\nfacet normal 0 -1 0\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 0 1\nendloop\nendfacet\nfacet normal -1 0 0\nouter loop\nvertex 0 0 0\nvertex 0 0 1\nvertex 0 1 0\nendloop\nendfacet\nfacet normal 1 1 1\nouter loop\nvertex 1 0 0\nvertex 0 1 0\nvertex 0 0 1\nendloop\nendfacet\nendsolid t\n' \
  > "$corpus/stl/tetra.stl"

# Outputs of the CLI as seeds of the readers of Tailor's own formats (new
# inputs libFuzzer finds go to build-fuzz/corpus/, never into tests/).
for r in $readers; do mkdir -p "$corpus/$r"; done
seeds=build-fuzz/seed-outputs
rm -rf "$seeds" && mkdir -p "$seeds"
"$tailor" generate --genus 2 --vertices 1000 --out "$seeds/a.off" > /dev/null
"$tailor" generate --genus 2 --vertices 1100 --bend 20 --out "$seeds/b.off" > /dev/null
"$tailor" decompose -q "$seeds/a.off" --out "$seeds/d" --max-steps 2
"$tailor" map -q "$seeds/a.off" "$seeds/b.off" --out "$seeds/m" --max-steps 0
cp "$seeds/d/decomposition.json" "$corpus/decomposition/cli.json"
cp "$seeds/m/0-a/decomposition.json" "$corpus/decomposition/cli-consistent.json"
cp "$seeds/m/correspondence.json" "$corpus/correspondence/cli.json"
cp "$seeds/d/trajectory.h5" "$corpus/trajectory/cli.h5"
cp "$seeds/m/trajectory.h5" "$corpus/trajectory/cli-joint.h5"
cp "$seeds/m/map_a_to_b.h5" "$corpus/map/cli.h5"

for ext in off obj ply stl; do
  echo "fuzz: $ext for ${seconds} s"
  build-fuzz/fuzz_$ext "$corpus/$ext" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=4096 \
    -max_len=65536 -print_final_stats=1 -artifact_prefix=build-fuzz/findings/$ext- 2>&1 |
    grep -E '^(#[0-9]+ +DONE|stat::number_of_executed_units|==[0-9]+==ERROR|SUMMARY)' || true
  if ls build-fuzz/findings/$ext-* > /dev/null 2>&1; then
    echo "fuzz: $ext found a failing input: $(ls build-fuzz/findings/$ext-*)" >&2
    exit 1
  fi
done
for r in $readers; do
  max_len=65536 timeout=10 malloc_limit=4096
  # The .h5 readers: the CLI's seeds are larger; an input runs in milliseconds.
  # Their guarded child (framework/io/guarded_read.h) may allocate up to its
  # own limit of 6 GiB, so libFuzzer's per-malloc limit (which the child
  # inherits) lies above it: a larger allocation fails there, a refusal.
  case $r in trajectory | map) max_len=262144 timeout=3 malloc_limit=6400 ;; esac
  echo "fuzz: $r for ${output_seconds} s"
  build-fuzz/fuzz_$r "$corpus/$r" tests/fuzz/corpus/$r -max_total_time="$output_seconds" \
    -timeout=$timeout -rss_limit_mb=4096 -malloc_limit_mb=$malloc_limit -max_len=$max_len \
    -print_final_stats=1 \
    -artifact_prefix=build-fuzz/findings/$r- > build-fuzz/fuzz-$r.log 2>&1 || true
  grep -E '^(#[0-9]+ +DONE|stat::number_of_executed_units|==[0-9]+==ERROR|SUMMARY)' \
    build-fuzz/fuzz-$r.log || true
  # Debian's libhdf5 1.10 can crash, loop for ever or allocate 4 GB on a
  # corrupt file; the .h5 readers (as the CLI) read every file first in a
  # guarded child (framework/io/guarded_read.h), so such a file is a one-line
  # refusal and any crash, hang or out-of-memory here is a failure.
  if ls build-fuzz/findings/$r-* > /dev/null 2>&1; then
    echo "fuzz: $r found a failing input: $(ls build-fuzz/findings/$r-*)" >&2
    exit 1
  fi
done
echo "fuzz: no findings"
