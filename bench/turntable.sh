#!/usr/bin/env bash
# Frames/s of `tpps batch --turntable N` (one process, one GL context, one compile, encode
# overlapping the next draw) against N separate `tpps render` processes, in the same run.
#   bench/turntable.sh [TPPS] [FRAMES] [WIDTH] [HEIGHT] [SCENE]
# Defaults: build/tpps 120 320 240 examples/tetrahedron.json. Prints a Markdown table.
set -euo pipefail
TPPS=${1:-build/tpps}
FRAMES=${2:-120}
WIDTH=${3:-320}
HEIGHT=${4:-240}
SCENE=${5:-examples/tetrahedron.json}
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT

now() { date +%s.%N; }

# Batch: a fresh output directory, so nothing is skipped.
t0=$(now)
"$TPPS" batch --turntable "$FRAMES" "$SCENE" -o "$WORK/batch" --width "$WIDTH" --height "$HEIGHT" -q
t1=$(now)
batch_s=$(echo "$t1 - $t0" | bc -l)

# The same frames as separate processes: the scene files come from the batch's own angles.
python3 - "$SCENE" "$FRAMES" "$WIDTH" "$HEIGHT" "$WORK/scenes" <<'PY'
import json, math, os, sys
scene_path, frames, width, height, out = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4]), sys.argv[5]
os.makedirs(out)
base = json.load(open(scene_path))
theta0 = base.get("camera", {}).get("orbit", {}).get("theta", 0.785398163397448)
for k in range(frames):
    s = json.loads(json.dumps(base))
    s.setdefault("camera", {}).setdefault("orbit", {})["theta"] = theta0 + 2 * math.pi * k / frames
    s.setdefault("image", {}).update(width=width, height=height)
    json.dump(s, open(os.path.join(out, f"f{k:04d}.json"), "w"))
PY
mkdir -p "$WORK/render"
t0=$(now)
for f in "$WORK"/scenes/*.json; do
  "$TPPS" render "$f" -o "$WORK/render/$(basename "$f" .json).png" > /dev/null
done
t1=$(now)
render_s=$(echo "$t1 - $t0" | bc -l)

# Same pictures either way? (each frame compared exactly)
mismatch=0
for k in $(seq 0 $((FRAMES - 1))); do
  a=$(printf "%s/batch/%s-%04d.png" "$WORK" "$(basename "$SCENE" .json)" "$k")
  b=$(printf "%s/render/f%04d.png" "$WORK" "$k")
  "$TPPS" compare "$a" "$b" > /dev/null 2>&1 || mismatch=$((mismatch + 1))
done

compiled=$(python3 -c "import json,sys;print(json.load(open(sys.argv[1]))['summary']['programs_compiled'])" "$WORK/batch/batch-report.json")
renderer=$("$TPPS" info | python3 -c "import json,sys;print(json.load(sys.stdin)['renderer'])")
fps() { echo "scale=2; $FRAMES / $1" | bc -l; }
echo "| mode | frames | size | wall s | frames/s |"
echo "|---|---|---|---|---|"
printf "| \`tpps batch --turntable %s\` | %s | %sx%s | %.2f | %s |\n" "$FRAMES" "$FRAMES" "$WIDTH" "$HEIGHT" "$batch_s" "$(fps "$batch_s")"
printf "| %s × \`tpps render\` | %s | %sx%s | %.2f | %s |\n" "$FRAMES" "$FRAMES" "$WIDTH" "$HEIGHT" "$render_s" "$(fps "$render_s")"
echo
printf "speed-up %.1fx; batch compiled %s program(s); frames differing between the two: %s; renderer: %s; %s cores\n" \
  "$(echo "$render_s / $batch_s" | bc -l)" "$compiled" "$mismatch" "$renderer" "$(nproc)"
