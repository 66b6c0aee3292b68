#!/usr/bin/env bash
# Builds Tailor and runs the whole test suite with ctest (and, under CI, the
# readers' fuzzers). Tests that need ../shared/models skip themselves when the
# folder is absent.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
ctest --test-dir build --output-on-failure -j "$(nproc)"
# Under CI the readers are also fuzzed (libFuzzer, ASan, UBSan) for a bounded
# time: 30 s per mesh reader, 15 s per reader of Tailor's own formats (about
# 4 minutes with the build's seeds); locally run scripts/fuzz.sh yourself
# (FUZZ_SECONDS=60, FUZZ_OUTPUT_SECONDS=20 default).
if [ "${CI:-}" = "true" ]; then
  FUZZ_SECONDS="${FUZZ_SECONDS:-30}" FUZZ_OUTPUT_SECONDS="${FUZZ_OUTPUT_SECONDS:-15}" \
    bash scripts/fuzz.sh
fi
