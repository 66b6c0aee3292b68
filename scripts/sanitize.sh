#!/usr/bin/env bash
# Builds the test suite with AddressSanitizer and UndefinedBehaviorSanitizer
# (-DTAILOR_SANITIZE=ON, into ./build-sanitize) and runs it with ctest. Any
# sanitizer report fails the test that triggered it. Arguments are passed to
# ctest (e.g. -R Consistent to run a subset).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake -S . -B build-sanitize -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTAILOR_SANITIZE=ON \
  -DTAILOR_BUILD_BENCHMARKS=OFF > /dev/null
cmake --build build-sanitize
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
ctest --test-dir build-sanitize --output-on-failure -j "$(nproc)" "$@"
