#!/usr/bin/env bash
# Per-solid auto (recorded, not asserted): examples/curved-and-faceted.json (one cylinder
# sector and four faceted solids) with `auto` (raster-newton for the curved one, the faceted
# ones drawn as their hulls and clipped by planes, in one program) and with `newton` on all
# five, beside the cylinder sector alone with the same camera (auto). Per case render_ms and
# total_ms (what the user of `tpps render` waits for, from request to written file), the median
# of REPEATS interleaved `tpps render --stats` runs, programs from the cache (each case runs
# once first).
#   bench/mixed_scene.sh [TPPS_BINARY] [REPEATS]      defaults: build/tpps 5
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
tpps=${1:-$here/../build/tpps}
repeats=${2:-5}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mixed=$here/../examples/curved-and-faceted.json
python3 -c "import json,sys; s=json.load(open(sys.argv[1])); s['solids']=s['solids'][:1]; json.dump(s, open(sys.argv[2], 'w'))" \
  "$mixed" "$work/alone.json"
times() {  # scene method width height -> "render_ms total_ms"
  local stats
  stats=$("$tpps" render "$1" -o "$work/out.png" --stats --set /image/width="$3" --set /image/height="$4" \
    --set "/method=\"$2\"" 2>&1 >/dev/null)
  echo "$(grep -o '"render_ms":[0-9.]*' <<<"$stats" | cut -d: -f2) $(grep -o '"total_ms":[0-9.]*' <<<"$stats" | cut -d: -f2)"
}
median() { sort -g | awk '{v[NR]=$1} END {print v[int((NR+1)/2)]}'; }
col() { tr ' ' '\n' <<<"$1" | grep . | awk -v k="$2" 'NR % 2 == k % 2' | median; }  # k = 1: render, 2: total
echo "| image | curved alone (auto): render / total | mixed, auto: render / total | mixed, newton on all: render / total | auto ÷ alone: render / total |"
echo "|---|---:|---:|---:|---:|"
for size in "640 480" "1920 1080"; do
  read -r w h <<<"$size"
  declare -A runs=()
  times "$work/alone.json" auto "$w" "$h" >/dev/null  # warm: compile or load each program once
  times "$mixed" auto "$w" "$h" >/dev/null
  times "$mixed" newton "$w" "$h" >/dev/null
  for ((i = 0; i < repeats; ++i)); do
    runs[alone]+="$(times "$work/alone.json" auto "$w" "$h") "
    runs[mixed]+="$(times "$mixed" auto "$w" "$h") "
    runs[newton]+="$(times "$mixed" newton "$w" "$h") "
  done
  ar=$(col "${runs[alone]}" 1) at=$(col "${runs[alone]}" 2)
  mr=$(col "${runs[mixed]}" 1) mt=$(col "${runs[mixed]}" 2)
  nr=$(col "${runs[newton]}" 1) nt=$(col "${runs[newton]}" 2)
  printf "| %sx%s | %.0f / %.0f ms | %.0f / %.0f ms | %.0f / %.0f ms | %.2f / %.2f |\n" "$w" "$h" "$ar" "$at" "$mr" "$mt" \
    "$nr" "$nt" "$(awk -v m="$mr" -v a="$ar" 'BEGIN {print m / a}')" "$(awk -v m="$mt" -v a="$at" 'BEGIN {print m / a}')"
  unset runs
done
