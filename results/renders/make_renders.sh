#!/usr/bin/env bash
# Regenerates results/renders/: pictures of decompositions of shared models
# before (step 0, the initial PD) and after a greedy search, a consistent pair
# and a map, rendered headlessly by `tailor render` (Debian's chromium).
# Needs ../shared/models and a build with the viewer (scripts/build.sh).
#   bash results/renders/make_renders.sh [BUILD_DIR]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
build="${1:-$root/build}"
models="${TAILOR_MODELS:-$root/../shared/models}"
tailor="$build/tailor"
work="$build/renders"
rm -rf "$work"
mkdir -p "$work"
[ -d "$models" ] || { echo "make_renders: $models not found" >&2; exit 1; }
for m in fertility_10k 3holes eight_5k; do
  "$tailor" decompose -q "$models/$m.off" --out "$work/$m" --search greedy
  "$tailor" render -q "$work/$m" --step 0 --views iso --size 800x600 --out "$here/${m}_initial"
  "$tailor" render -q "$work/$m" --views iso --size 800x600 --out "$here/${m}_greedy"
done
"$tailor" consistent -q "$models/fertility.off" "$models/fertility_10k.off" --out "$work/pair"
"$tailor" render -q "$work/pair" --views iso --size 1200x600 --out "$here/fertility_pair"
"$tailor" map -q "$models/fertility.off" "$models/fertility_10k.off" --out "$work/map"
"$tailor" render -q "$work/map" --views iso --size 1200x600 --out "$here/fertility_map"
ls "$here"/*.png
