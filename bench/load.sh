#!/usr/bin/env bash
# HTTP load bench of `tpps serve` (recorded, not asserted): a 512x512 PNG render of the
# paper's tetrahedron with the default method (auto: planes here), POSTed by wrk at
# concurrency 1, 4 and 16 over loopback, each level bounded in time. Reports p50/p99
# latency and requests/s, splits the time of an average request into queue wait, program
# compile, tile rendering, read-back and PNG encode (from the deltas of /metrics), and the
# render thread's busy share: Δtpps_render_busy_seconds_total ÷ the level's wall time.
# Writes a markdown report.
#   bench/load.sh [TPPS_BINARY] [SECONDS_PER_LEVEL] [REPORT]
#   defaults: build/tpps 30 bench/results/http-load.md
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
tpps=${1:-$here/../build/tpps}
seconds=${2:-30}
report=${3:-$here/results/http-load.md}
levels=(1 4 16)
command -v wrk > /dev/null || { echo "bench/load.sh: wrk not found (scripts/install-deps.sh installs it)" >&2; exit 1; }
# shellcheck source=serve_lib.sh
source "$here/serve_lib.sh"
work=$(mktemp -d)
# The queue holds every connection of the highest level: the bench measures queueing, not 503s.
start_serve "$tpps" "$work" --queue 64 --deadline-ms 120000 --max-deadline-ms 120000
base="http://127.0.0.1:$port"

cat > "$work/scene.json" << 'JSON'
{"solids": [{"preset": "tetrahedron",
             "points": {"A": [0, 0, 0], "B": [3, 5, 0], "C": [8, 3, 0], "D": [4, 2, 7]},
             "color": [0.9, 0.55, 0.25]}],
 "camera": {"orbit": {"theta": 2.0, "phi": 1.2, "radius": 13}},
 "image": {"width": 512, "height": 512, "format": "png", "background": [0.08, 0.09, 0.11, 1]}}
JSON
# Warm-up: compile the program once so the levels measure the steady state.
curl -sf -H 'Content-Type: application/json' --data-binary @"$work/scene.json" "$base/v1/render" -o "$work/warm.png"

cat > "$work/post.lua" << LUA
local f = io.open("$work/scene.json", "r")
wrk.method = "POST"
wrk.body = f:read("*a")
f:close()
wrk.headers["Content-Type"] = "application/json"
local non200 = 0
function response(status, headers, body)
  if status ~= 200 then non200 = non200 + 1 end
end
function done(summary, latency, requests)
  io.write(string.format("RESULT %d %.3f %.3f %.3f %.3f %d %d\n", summary.requests, summary.duration / 1e6,
    latency:percentile(50) / 1e3, latency:percentile(99) / 1e3, latency.mean / 1e3,
    summary.errors.status + summary.errors.timeout + summary.errors.connect + summary.errors.read, non200))
end
LUA

# sum and count of a stage of tpps_render_stage_seconds from /metrics
stage_sums() {
  curl -sf "$base/metrics" | awk '
    /^tpps_render_stage_seconds_/ && /kind="/ && !/kind="render"/ { next }  # renders only (not intersects)
    /^tpps_render_stage_seconds_sum/ { match($0, /stage="[a-z_]+"/); s = substr($0, RSTART + 7, RLENGTH - 8); sum[s] += $2 }
    /^tpps_render_stage_seconds_count\{/ && /stage="render"/ { n += $2 }  # summed over the method labels
    /^tpps_render_busy_seconds_total/ { busy = $2 }
    END { if (busy == "") busy = sum["compile"] + sum["render"] + sum["readback"] + sum["encode"]  # builds before the counter: all on the render thread
          printf "%d %.9f %.9f %.9f %.9f %.9f %.9f\n", n, sum["queue_wait"], sum["compile"], sum["render"], sum["readback"], sum["encode"], busy }'
}

# Waits until the queue is empty and nothing renders (requests wrk left in flight at the end
# of a level must not count as the next level's queue wait).
drain() {
  for _ in $(seq 1 600); do
    curl -sf "$base/metrics" | grep -q '^tpps_queue_depth 0$' && curl -sf "$base/metrics" | grep -q '^tpps_renders_in_flight 0$' && return
    sleep 0.2
  done
}

rows=""
for c in "${levels[@]}"; do
  drain
  threads=$(( c < 2 ? 1 : 2 ))
  read -r n0 q0 k0 r0 b0 e0 busy0 <<< "$(stage_sums)"
  t0=$(date +%s.%N)
  out=$(wrk -t "$threads" -c "$c" -d "${seconds}s" --timeout 120s -s "$work/post.lua" "$base/v1/render")
  t1=$(date +%s.%N)
  read -r n1 q1 k1 r1 b1 e1 busy1 <<< "$(stage_sums)"
  busy=$(awk -v a="$busy0" -v b="$busy1" -v t0="$t0" -v t1="$t1" 'BEGIN { printf "%.0f %%", 100 * (b - a) / (t1 - t0) }')
  read -r _ reqs dur p50 p99 mean errors non200 <<< "$(grep '^RESULT' <<< "$out")"
  split=$(awk -v n="$((n1 - n0))" -v q="$q0 $q1" -v k="$k0 $k1" -v r="$r0 $r1" -v b="$b0 $b1" -v e="$e0 $e1" '
    function d(pair,   a) { split(pair, a, " "); return n > 0 ? (a[2] - a[1]) * 1000 / n : 0 }
    BEGIN { printf "%.1f | %.1f | %.1f | %.1f | %.1f", d(q), d(k), d(r), d(b), d(e) }')
  rps=$(awk -v r="$reqs" -v d="$dur" 'BEGIN { printf "%.2f", r / d }')
  rows+="| $c | $reqs | $rps | $(printf '%.1f' "$p50") | $(printf '%.1f' "$p99") | $(printf '%.1f' "$mean") | $split | $busy | $non200 / $errors |"$'\n'
  echo "concurrency $c: $reqs requests, $rps req/s, p50 ${p50} ms, p99 ${p99} ms, render thread busy $busy" >&2
done

renderer=$(sed -n 's/.*"renderer":"\([^"]*\)".*/\1/p' "$work/health.json")
backend=$(sed -n 's/.*"backend":"\([^"]*\)".*/\1/p' "$work/health.json")
mkdir -p "$(dirname "$report")"
{
  echo "# HTTP load: 512×512 PNG, \`POST /v1/render\`"
  echo
  echo "Recorded by \`bench/load.sh\` on $(date -u +%Y-%m-%d), $(nproc) CPU cores, backend $backend, renderer"
  echo "\`$renderer\`. wrk over loopback, ${seconds} s per level, one scene (the paper's tetrahedron,"
  echo "default method \`auto\`, which picks \`planes\`), program compiled once before the first level (so"
  echo "compile ≈ 0: camera and point changes reuse the program). Server: \`tpps serve --queue 64\`"
  echo "(every connection admitted; no 503s)."
  echo
  echo "Latency is per request as wrk sees it (ms). The split is the mean per finished render, from"
  echo "the deltas of \`tpps_render_stage_seconds\` in \`/metrics\` (ms): queue wait is time in the"
  echo "bounded queue before the render thread picked the job up. Encode runs on the HTTP worker"
  echo "after the render thread is done with the job. \"busy\" is the render thread's share of the"
  echo "level's wall time (Δ\`tpps_render_busy_seconds_total\` ÷ wall)."
  echo
  echo "| concurrency | requests | req/s | p50 | p99 | mean | queue wait | compile | render | read-back | encode | render thread busy | non-200 / socket errors |"
  echo "|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
  printf '%s' "$rows"
  echo
  echo "One render thread owns the GL context and llvmpipe already spreads one draw over every"
  echo "core; the render thread only draws and reads back, so at concurrency c a request waits for"
  echo "about c−1 draws ahead of it, not c−1 encodes. HTTP parsing, validation, planning and"
  echo "encoding run on the HTTP threads (planning is well under 1 ms)."
  echo "wrk counts only requests that completed within the level, so at high concurrency the few"
  echo "slowest requests of a level are cut off and p99 is an underestimate."
} > "$report"
echo "bench/load.sh: wrote $report" >&2
