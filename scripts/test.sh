#!/usr/bin/env bash
# Builds Tailor and runs the whole test suite with ctest. Tests that need
# ../shared/models skip themselves when the folder is absent.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
ctest --test-dir build --output-on-failure -j "$(nproc)"
