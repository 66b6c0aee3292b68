#!/usr/bin/env bash
# The main job on a default input: builds Tailor, generates a genus-3 test
# surface, decomposes it into pants and validates the result independently.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
out=${1:-out/demo}
mkdir -p "$(dirname "$out")"
./build/tailor generate --genus 3 --vertices 30000 --out out/genus3.off
./build/tailor info out/genus3.off
./build/tailor decompose out/genus3.off --out "$out"
./build/tailor validate "$out/decomposition.json"
./build/tailor view "$out"
echo "outputs: $out/decomposition.json (cycles, pants, costs), $out/mesh.off (the mesh the cycles index into),"
echo "         $out/patches.ply (per-face patch ids and colors), $out/cycles.obj (cycles as polylines),"
echo "         $out/view.html (open in a browser: the pants, cycles, PD-graph and the search step by step)"
