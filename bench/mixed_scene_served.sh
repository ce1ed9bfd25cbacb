#!/usr/bin/env bash
# Per-solid auto in a running server (recorded, not asserted): bench/mixed_scene.sh's three
# cases — examples/curved-and-faceted.json with auto and with newton on all five solids, and
# its cylinder sector alone with auto — POSTed to one `tpps serve`, interleaved, REPEATS
# times each after one request per case that compiles or loads its programs. Prints the
# median X-Render-Ms / X-Total-Ms per case (the server's own timings: the frame drawn, and
# request to encoded bytes). Unlike a fresh `tpps render` per run, nothing here pays the
# driver's first draw of a program in a new process (about 8-14 ms a program on llvmpipe,
# loading its machine code from Mesa's cache), so the ratio is the frames' own.
#   bench/mixed_scene_served.sh [TPPS_BINARY] [REPEATS]      defaults: build/tpps 15
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
tpps=${1:-$here/../build/tpps}
repeats=${2:-15}
for tool in curl python3; do
  command -v "$tool" > /dev/null || { echo "bench/mixed_scene_served.sh: $tool not found" >&2; exit 1; }
done
export no_proxy='*' NO_PROXY='*'  # loopback only, never through a proxy

work=$(mktemp -d)
serve_pid=""
cleanup() {
  [ -n "$serve_pid" ] && kill -TERM "$serve_pid" 2> /dev/null && wait "$serve_pid" 2> /dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT

"$tpps" serve --host 127.0.0.1 --port 0 > "$work/serve.out" 2> "$work/serve.log" &
serve_pid=$!
for _ in $(seq 1 300); do
  port=$(sed -n 's|.*http://127\.0\.0\.1:\([0-9]*\)/.*|\1|p' "$work/serve.out")
  [ -n "$port" ] && curl -sf "http://127.0.0.1:$port/healthz" > /dev/null 2>&1 && break
  port=""
  sleep 0.1
done
[ -n "$port" ] || { echo "bench/mixed_scene_served.sh: tpps serve did not come up" >&2; cat "$work/serve.log" >&2; exit 1; }

# The three requests per image size: alone (auto), mixed (auto), mixed (newton).
mixed=$here/../examples/curved-and-faceted.json
for size in "640 480" "1920 1080"; do
  read -r w h <<< "$size"
  python3 - "$mixed" "$work" "$w" "$h" << 'PY'
import json, sys
scene = json.load(open(sys.argv[1]))
scene["image"].update(width=int(sys.argv[3]), height=int(sys.argv[4]))
for name, solids, method in (("alone", scene["solids"][:1], "auto"), ("mixed", scene["solids"], "auto"),
                             ("newton", scene["solids"], "newton")):
    json.dump(dict(scene, solids=solids, method=method), open(f"{sys.argv[2]}/{name}-{sys.argv[3]}.json", "w"))
PY
done

post() {  # request file -> "render_ms total_ms" from the response headers; fails loudly
  local headers times
  headers=$(curl -sS -f -o /dev/null -D - -H 'Content-Type: application/json' --data-binary @"$1" \
    "http://127.0.0.1:$port/v1/render") || { echo "bench/mixed_scene_served.sh: POST $1 failed" >&2; return 1; }
  times=$(tr -d '\r' <<< "$headers" |
    awk -F': ' 'tolower($1) == "x-render-ms" {r = $2} tolower($1) == "x-total-ms" {t = $2} END {if (r != "" && t != "") print r, t}')
  [ -n "$times" ] || { echo "bench/mixed_scene_served.sh: no X-Render-Ms / X-Total-Ms for $1" >&2; return 1; }
  echo "$times"
}
median() { sort -g | awk '{v[NR]=$1} END {print v[int((NR+1)/2)]}'; }
col() { tr ' ' '\n' <<< "$1" | grep . | awk -v k="$2" 'NR % 2 == k % 2' | median; }  # k = 1: render, 2: total

echo "| image | curved alone (auto): render / total | mixed, auto: render / total | mixed, newton on all: render / total | auto ÷ alone: render / total |"
echo "|---|---:|---:|---:|---:|"
for size in "640 480" "1920 1080"; do
  read -r w h <<< "$size"
  declare -A runs=()
  for case in alone mixed newton; do post "$work/$case-$w.json" > /dev/null; done  # programs compiled or loaded
  for ((i = 0; i < repeats; ++i)); do
    for case in alone mixed newton; do
      one=$(post "$work/$case-$w.json") || exit 1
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
