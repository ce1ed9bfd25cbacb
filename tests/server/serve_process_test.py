#!/usr/bin/env python3
"""`tpps serve` as a process: --port 0 prints the URL, --help lists every flag, requests are
logged as JSON lines on stderr, and SIGTERM stops accepting, finishes the render in flight
and exits 0.   usage: serve_process_test.py TPPS_BINARY"""
import http.client
import json
import signal
import subprocess
import sys
import threading
import time

from tpps_serve import start_serve, http_get, http_post, fail, read_log


def main():
    tpps = sys.argv[1]
    help_text = subprocess.run([tpps, "serve", "--help"], capture_output=True, text=True, check=True).stdout
    for flag in ["--host", "--port", "--queue", "--deadline-ms", "--max-deadline-ms", "--max-body", "--max-pixels", "--backend"]:
        if flag not in help_text:
            fail(f"`tpps serve --help` does not list {flag}")

    # A render long enough to catch in flight: the paper's method (auto would pick planes, a
    # few ms) at the largest default size, with no program from the persistent cache.
    proc, port = start_serve(tpps, ["--queue", "4"], env={"TPPS_NO_DISK_CACHE": "1"})
    scene = {"solids": [{"preset": "tetrahedron",
                         "points": {"A": [0, 0, 0], "B": [3, 5, 0], "C": [8, 3, 0], "D": [4, 2, 7]}}],
             "image": {"width": 2048, "height": 2048}, "method": "newton-fd"}
    result = {}

    def slow_render():
        result["status"], result["body"], _ = http_post(port, "/v1/render", json.dumps(scene), timeout=120)

    t = threading.Thread(target=slow_render)
    t.start()
    deadline = time.time() + 30
    while time.time() < deadline:
        _, metrics, _ = http_get(port, "/metrics")
        if b"tpps_renders_in_flight 1" in metrics:
            break
        time.sleep(0.02)
    else:
        fail("the render never started")
    proc.send_signal(signal.SIGTERM)
    t.join(120)
    if result.get("status") != 200 or not result["body"].startswith(b"\x89PNG"):
        fail(f"the render in flight at SIGTERM did not finish: {result.get('status')}")
    try:
        code = proc.wait(60)
    except subprocess.TimeoutExpired:
        proc.kill()
        fail("tpps serve did not exit within 60 s of SIGTERM")
    stderr = read_log(proc)
    if code != 0:
        fail(f"tpps serve exited {code} after SIGTERM\n{stderr}")
    try:
        http_get(port, "/healthz", timeout=2)
        fail("still accepting after SIGTERM")
    except (ConnectionError, OSError, http.client.HTTPException):
        pass
    lines = [json.loads(l) for l in stderr.splitlines() if l.startswith("{")]
    renders = [l for l in lines if l.get("route") == "render" and l.get("status") == 200]
    if not renders or not all(k in renders[0] for k in ("method", "path", "status", "ms", "bytes", "cache_hit")):
        fail(f"no JSON log line for the render:\n{stderr}")
    print("ok: SIGTERM drained the render and exited 0;", len(lines), "log lines")


if __name__ == "__main__":
    main()
