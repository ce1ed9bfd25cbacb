#!/usr/bin/env python3
"""Issue 17's hostile requests against a real `tpps serve`: each gets its 4xx with a JSON
error, the server stays up (/healthz 200 after each) and its memory stays bounded; /healthz
keeps answering while 200 slow clients hang.   usage: hostile_input_test.py TPPS_BINARY"""
import json
import sys
import time

from tpps_serve import start_serve, fail, read_log
import hostile_requests as h


def main():
    tpps = sys.argv[1]
    proc, port = start_serve(tpps, ["--header-timeout-ms", "3000"])
    try:
        for name, (reproduce, expected) in h.REPRODUCERS.items():
            before = h.rss_kib(proc.pid)
            status, body = reproduce(port)
            if proc.poll() is not None:
                fail(f"{name}: the server died (exit {proc.returncode})\n{read_log(proc)[-2000:]}")
            if status not in expected:
                fail(f"{name}: answered {status} {body[:200]!r}, expected one of {sorted(expected)}")
            try:
                error = json.loads(body)["error"]
                assert error["code"] and error["message"]
            except (ValueError, KeyError, AssertionError, TypeError):
                fail(f"{name}: the {status} has no JSON error body: {body[:200]!r}")
            if h.probe_ms(port) is None:
                fail(f"{name}: /healthz does not answer 200 afterwards")
            grown = (h.rss_kib(proc.pid) - before) / 1024
            if grown > 64:
                fail(f"{name}: RSS grew {grown:.0f} MiB")
            print(f"ok  {status}  {error['code']:<30} {name}  (RSS {grown:+.1f} MiB)")

        slow = h.SlowClients(port, 200)
        if len(slow.socks) < 150:
            fail(f"only {len(slow.socks)} slow connections could be opened")
        for _ in range(3):
            slow.tick()
            for _ in range(5):
                if h.probe_ms(port, timeout=5) is None:
                    fail(f"/healthz did not answer while {len(slow.socks)} slow clients hang")
            time.sleep(1)
        slow.close()
        print("ok  /healthz answers while 200 slow clients hang")
    finally:
        proc.kill()
        proc.wait()


if __name__ == "__main__":
    main()
