#!/usr/bin/env bash
# Installs dependencies (Debian packages) and builds Tailor in Release with
# assertions on, into ./build. Idempotent.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DTAILOR_ASSERTIONS=ON
cmake --build build
