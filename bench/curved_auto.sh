#!/bin/bash
# What a user waits for on the curved examples at 1080p: auto (raster-newton since issue 13),
# newton and tessellate N=16, interleaved, 3 fresh processes each; prints scene, asked, ran,
# render_ms, total_ms, plan_ms, command_ms per run (take medians). Usage: bench/curved_auto.sh
cd "$(dirname "$0")/.."
for e in cylinder-sector sphere-sector twisted-prism; do
  for rep in 1 2 3; do
    for m in auto newton tessellate; do
      extra=""; [ $m = tessellate ] && extra="--set /method_options/tessellation=16"
      build/tpps render examples/$e.json -o /tmp/e2e-$m.png --width 1920 --height 1080 --method $m $extra --stats 2>&1 >/dev/null | tail -1 | /usr/bin/python3 -c "import json,sys; d=json.loads(sys.stdin.read()); print('$e', '$m', d['method'], round(d['render_ms'],1), round(d['total_ms'],1), round(d['plan_ms'],1), round(d['command_ms'],1))"
    done
  done
done
