#!/usr/bin/env python3
"""/metrics of a running `tpps serve` (after renders, errors and rejections) passes
`promtool check metrics` (Prometheus' own linter of the exposition format).
   usage: metrics_promtool_test.py TPPS_BINARY PROMTOOL"""
import json
import subprocess
import sys

from tpps_serve import start_serve, http_get, http_post, fail

SCENE = {"solids": [{"preset": "tetrahedron",
                     "points": {"A": [0, 0, 0], "B": [3, 5, 0], "C": [8, 3, 0], "D": [4, 2, 7]}}],
         "image": {"width": 32, "height": 32}}


def main():
    tpps, promtool = sys.argv[1], sys.argv[2]
    proc, port = start_serve(tpps)
    try:
        http_post(port, "/v1/render", json.dumps(SCENE))
        http_post(port, "/v1/render", "{")
        http_get(port, "/nowhere")
        status, body, _ = http_get(port, "/metrics")
        if status != 200:
            fail(f"/metrics answered {status}")
    finally:
        proc.kill()
        proc.wait()
    check = subprocess.run([promtool, "check", "metrics"], input=body, capture_output=True)
    report = (check.stdout + check.stderr).decode(errors="replace")
    if check.returncode != 0:
        fail(f"promtool check metrics failed:\n{report}\n--- metrics ---\n{body.decode()[:4000]}")
    print("promtool check metrics: ok", report.strip())


if __name__ == "__main__":
    main()
