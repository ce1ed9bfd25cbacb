#!/usr/bin/env python3
"""TPPS_FAULT_INJECT as a process: the first draw fails, its request gets a clean 503 JSON
(gpu_context_lost), /healthz answers 503 "recovering" while the render thread rebuilds its
GL context and 200 after, and the next render succeeds. A malformed value keeps the service
from starting a context (/healthz 503 "broken" naming the variable).
    usage: fault_inject_test.py TPPS_BINARY"""
import json
import signal
import sys
import time

from tpps_serve import fail, http_get, http_post, png_size, read_log, start_serve

SCENE = json.dumps({"solids": [{"preset": "tetrahedron",
                                "points": {"A": [0, 0, 0], "B": [3, 5, 0], "C": [8, 3, 0], "D": [4, 2, 7]}}],
                    "image": {"width": 80, "height": 60}})


def stop(proc):
    proc.send_signal(signal.SIGTERM)
    code = proc.wait(60)
    if code != 0:
        fail(f"tpps serve exited {code}\n{read_log(proc)[-2000:]}")


def main():
    tpps = sys.argv[1]
    proc, port = start_serve(tpps, env={"TPPS_FAULT_INJECT": "next-draw,rebuild-delay-ms=2000"})
    status, body, headers = http_post(port, "/v1/render", SCENE)
    if status != 503 or json.loads(body)["error"]["code"] != "gpu_context_lost" or headers.get("Retry-After") != "1":
        fail(f"the injected failure answered {status} {body[:300]!r}")
    status, body, _ = http_get(port, "/healthz")
    health = json.loads(body)
    if status != 503 or health["status"] != "recovering" or health["error"]["code"] != "gpu_context_lost":
        fail(f"/healthz during the rebuild: {status} {body!r}")
    deadline = time.time() + 30
    while time.time() < deadline:
        status, body, _ = http_get(port, "/healthz")
        if status == 200:
            break
        time.sleep(0.05)
    else:
        fail("/healthz never came back to 200")
    if json.loads(body)["gpu_context_rebuilds"] != 1:
        fail(f"/healthz after the rebuild: {body!r}")
    status, body, _ = http_post(port, "/v1/render", SCENE)
    if status != 200 or png_size(body) != (80, 60):
        fail(f"the render after the rebuild answered {status}")
    stop(proc)
    log = [json.loads(l) for l in read_log(proc).splitlines() if l.startswith("{")]
    if not any(l.get("error") == "gpu_context_lost" and l.get("status") == 503 for l in log):
        fail("the failed request is not in the log with its error code")

    proc, port = start_serve(tpps, env={"TPPS_FAULT_INJECT": "sometimes"}, wait_ok=False)
    deadline = time.time() + 30
    while time.time() < deadline:
        status, body, _ = http_get(port, "/healthz")
        if json.loads(body)["status"] != "starting":
            break
        time.sleep(0.05)
    health = json.loads(body)
    if status != 503 or health["status"] != "broken" or "TPPS_FAULT_INJECT" not in health["error"]["message"]:
        fail(f"a malformed TPPS_FAULT_INJECT gave /healthz {status} {body!r}")
    stop(proc)
    print("ok: injected GL failure -> 503 gpu_context_lost, /healthz 503 then 200, next render 200")


if __name__ == "__main__":
    main()
