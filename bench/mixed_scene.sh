#!/usr/bin/env bash
# Per-solid auto (recorded, not asserted): render_ms of examples/curved-and-faceted.json (one
# cylinder sector and four faceted solids) with `auto` (planes for the faceted solids, newton
# for the curved one, in one program) and with `newton` on all five (what auto did before),
# beside the cylinder sector alone with the same camera. Median of REPEATS interleaved
# `tpps render --stats` runs per case, programs from the cache (each case runs once first).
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
render_ms() {  # scene method width height
  "$tpps" render "$1" -o "$work/out.png" --stats --set /image/width="$3" --set /image/height="$4" \
    --set "/method=\"$2\"" 2>&1 >/dev/null | grep -o '"render_ms":[0-9.]*' | cut -d: -f2
}
median() { sort -g | awk '{v[NR]=$1} END {print v[int((NR+1)/2)]}'; }
echo "| image | curved alone (auto) | mixed, auto (per solid) | mixed, newton on all | auto ÷ alone |"
echo "|---|---:|---:|---:|---:|"
for size in "640 480" "1920 1080"; do
  read -r w h <<<"$size"
  declare -A runs=()
  for c in alone mixed newton; do  # warm: compile or load each program once
    case $c in alone) render_ms "$work/alone.json" auto "$w" "$h";; mixed) render_ms "$mixed" auto "$w" "$h";;
               newton) render_ms "$mixed" newton "$w" "$h";; esac >/dev/null
  done
  for ((i = 0; i < repeats; ++i)); do
    runs[alone]+="$(render_ms "$work/alone.json" auto "$w" "$h") "
    runs[mixed]+="$(render_ms "$mixed" auto "$w" "$h") "
    runs[newton]+="$(render_ms "$mixed" newton "$w" "$h") "
  done
  a=$(tr ' ' '\n' <<<"${runs[alone]}" | grep . | median)
  m=$(tr ' ' '\n' <<<"${runs[mixed]}" | grep . | median)
  n=$(tr ' ' '\n' <<<"${runs[newton]}" | grep . | median)
  printf "| %sx%s | %.0f ms | %.0f ms | %.0f ms | %.2f |\n" "$w" "$h" "$a" "$m" "$n" "$(awk -v m="$m" -v a="$a" 'BEGIN {print m / a}')"
  unset runs
done
