#!/usr/bin/env bash
# Decomposes and validates every model of a folder (default ../shared/models)
# that admits a pants decomposition; prints one TSV row per model:
# file, V, genus, boundaries, status, seconds, refined vertices, total cost.
# Usage: scripts/run-model-suite.sh [models_dir] [extra decompose options...]
set -u
here=$(cd "$(dirname "$0")/.." && pwd)
tailor=${TAILOR:-$here/build/tailor}
models=${1:-$here/../shared/models}
shift || true
out=$(mktemp -d)
printf 'file\tvertices\tgenus\tboundaries\tstatus\tseconds\trefined_vertices\ttotal_cost\n'
for f in "$models"/*.off "$models"/*.obj "$models"/*.ply; do
  [ -f "$f" ] || continue
  name=$(basename "$f")
  info=$("$tailor" info "$f" --json 2>/dev/null) || true
  admits=$(printf '%s' "$info" | /usr/bin/python3 -c 'import json,sys; j=json.load(sys.stdin); print(j.get("admits_pants_decomposition"), j.get("vertices"), j.get("genus"), j.get("boundaries"))' 2>/dev/null)
  read -r ok nv g b <<<"$admits"
  [ "$ok" = "True" ] || continue
  start=$(date +%s.%N)
  if "$tailor" decompose "$f" --out "$out/$name" -q "$@" 2>"$out/$name.err" && "$tailor" validate "$out/$name/decomposition.json" -q; then
    status=valid
  else
    status="FAILED: $(tail -n 1 "$out/$name.err")"
  fi
  secs=$(echo "$(date +%s.%N) - $start" | bc)
  extra=$(/usr/bin/python3 -c 'import json,sys; j=json.load(open(sys.argv[1])); print(j["refined_vertices"], round(j["total_cost"],4))' "$out/$name/decomposition.json" 2>/dev/null || echo "- -")
  read -r refined cost <<<"$extra"
  printf '%s\t%s\t%s\t%s\t%s\t%.2f\t%s\t%s\n' "$name" "$nv" "$g" "$b" "$status" "$secs" "$refined" "$cost"
done
rm -rf "$out"
