#!/usr/bin/env bash
# Builds Tailor and runs the whole test suite with ctest (and, under CI, the
# readers' fuzzers). Tests that need ../shared/models skip themselves when the
# folder is absent.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
ctest --test-dir build --output-on-failure -j "$(nproc)"
# Under CI the mesh readers are also fuzzed (libFuzzer, ASan, UBSan) for a
# bounded time; locally run scripts/fuzz.sh yourself (FUZZ_SECONDS=60 default).
if [ "${CI:-}" = "true" ]; then
  FUZZ_SECONDS="${FUZZ_SECONDS:-30}" bash scripts/fuzz.sh
fi
