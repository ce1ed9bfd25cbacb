#!/usr/bin/env bash
# Per-solid auto (recorded, not asserted): examples/curved-and-faceted.json (one cylinder
# sector and four faceted solids) with `auto` (raster-newton for the curved one, the faceted
# ones drawn as their hulls and clipped by planes, by a program of their own) and with
# `newton` on all five, beside the cylinder sector alone with the same camera (auto). Per case
# the median render_ms and total_ms of REPEATS interleaved runs, after one run per case that
# compiles or loads its programs:
#   cli     one `tpps render --stats` per run: what its user waits for, request to written
#           file; each run also pays the driver's first draw of each program in a new process
#           (about 8-14 ms a program on llvmpipe, its machine code loaded from Mesa's cache);
#   served  POSTs to one `tpps serve`, its X-Render-Ms / X-Total-Ms (request to encoded
#           bytes): the frames' own cost, which is what the ratio compares.
#   bench/mixed_scene.sh [TPPS_BINARY] [REPEATS] [cli|served]      defaults: build/tpps 5 cli
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
tpps=${1:-$here/../build/tpps}
repeats=${2:-5}
mode=${3:-cli}
[ "$mode" = cli ] || [ "$mode" = served ] || { echo "bench/mixed_scene.sh: mode must be cli or served, not '$mode'" >&2; exit 2; }
command -v python3 > /dev/null || { echo "bench/mixed_scene.sh: python3 not found" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
if [ "$mode" = served ]; then
  # shellcheck source=serve_lib.sh
  source "$here/serve_lib.sh"
  start_serve "$tpps" "$work"
fi

# The three requests per image size: alone (auto), mixed (auto), mixed (newton).
for size in "640 480" "1920 1080"; do
  read -r w h <<< "$size"
  python3 - "$here/../examples/curved-and-faceted.json" "$work" "$w" "$h" << 'PY'
import json, sys
scene = json.load(open(sys.argv[1]))
scene["image"].update(width=int(sys.argv[3]), height=int(sys.argv[4]))
for name, solids, method in (("alone", scene["solids"][:1], "auto"), ("mixed", scene["solids"], "auto"),
                             ("newton", scene["solids"], "newton")):
    json.dump(dict(scene, solids=solids, method=method), open(f"{sys.argv[2]}/{name}-{sys.argv[3]}.json", "w"))
PY
done

times() {  # request file -> "render_ms total_ms"; fails loudly
  local out timing
  if [ "$mode" = cli ]; then
    out=$("$tpps" render "$1" -o "$work/out.png" --stats 2>&1 > /dev/null) ||
      { echo "bench/mixed_scene.sh: tpps render $1 failed: $out" >&2; return 1; }
    timing="$(grep -o '"render_ms":[0-9.]*' <<< "$out" | cut -d: -f2) $(grep -o '"total_ms":[0-9.]*' <<< "$out" | cut -d: -f2)"
  else
    out=$(curl -sS -f -o /dev/null -D - -H 'Content-Type: application/json' --data-binary @"$1" \
      "http://127.0.0.1:$port/v1/render") || { echo "bench/mixed_scene.sh: POST $1 failed" >&2; return 1; }
    timing=$(tr -d '\r' <<< "$out" | awk -F': ' 'tolower($1) == "x-render-ms" {r = $2} tolower($1) == "x-total-ms" {t = $2}
      END {if (r != "" && t != "") print r, t}')
  fi
  [ "$(wc -w <<< "$timing")" -eq 2 ] || { echo "bench/mixed_scene.sh: no render and total ms for $1" >&2; return 1; }
  echo "$timing"
}
median() { sort -g | awk '{v[NR]=$1} END {print v[int((NR+1)/2)]}'; }
col() { tr ' ' '\n' <<< "$1" | grep . | awk -v k="$2" 'NR % 2 == k % 2' | median; }  # k = 1: render, 2: total

echo "| image ($mode) | curved alone (auto): render / total | mixed, auto: render / total | mixed, newton on all: render / total | auto ÷ alone: render / total |"
echo "|---|---:|---:|---:|---:|"
for size in "640 480" "1920 1080"; do
  read -r w h <<< "$size"
  declare -A runs=()
  for case in alone mixed newton; do times "$work/$case-$w.json" > /dev/null; done  # programs compiled or loaded
  for ((i = 0; i < repeats; ++i)); do
    for case in alone mixed newton; do
      one=$(times "$work/$case-$w.json") || exit 1
      runs[$case]+="$one "
    done
  done
  ar=$(col "${runs[alone]}" 1) at=$(col "${runs[alone]}" 2)
  mr=$(col "${runs[mixed]}" 1) mt=$(col "${runs[mixed]}" 2)
  nr=$(col "${runs[newton]}" 1) nt=$(col "${runs[newton]}" 2)
  printf "| %sx%s | %.1f / %.1f ms | %.1f / %.1f ms | %.0f / %.0f ms | %.2f / %.2f |\n" "$w" "$h" "$ar" "$at" "$mr" "$mt" \
    "$nr" "$nt" "$(awk -v m="$mr" -v a="$ar" 'BEGIN {print m / a}')" "$(awk -v m="$mt" -v a="$at" 'BEGIN {print m / a}')"
  unset runs
done
