#!/usr/bin/env python3
"""Issue 17's targets, measured: every hostile request's answer, time and RSS growth, and
/healthz latency while N slow clients hang. Writes a Markdown table (stdout, or --out).
   usage: bench/hostile.py [--tpps build/tpps] [--slow 500] [--out bench/results/hostile.md]"""
import argparse
import os
import statistics
import sys
import time

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(here, "..", "tests", "server"))
from tpps_serve import start_serve  # noqa: E402
import hostile_requests as h  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--tpps", default=os.path.join(here, "..", "build", "tpps"))
    ap.add_argument("--slow", type=int, default=500, help="slow connections held open")
    ap.add_argument("--probes", type=int, default=200, help="/healthz probes while they hang")
    ap.add_argument("--out", help="write the Markdown here too")
    a = ap.parse_args()

    proc, port = start_serve(a.tpps)
    lines = ["| request | answer | ms | RSS growth (MiB) | server alive |", "|---|---:|---:|---:|---|"]
    try:
        for name, (reproduce, expected) in h.REPRODUCERS.items():
            before = h.rss_kib(proc.pid)
            start = time.perf_counter()
            status, _ = reproduce(port)
            ms = (time.perf_counter() - start) * 1e3
            alive = proc.poll() is None and h.probe_ms(port) is not None
            grown = (h.rss_kib(proc.pid) - before) / 1024 if alive else float("nan")
            mark = "" if status in expected else " (unexpected)"
            lines.append(f"| {name} | {status}{mark} | {ms:.0f} | {grown:+.1f} | {'yes' if alive else 'NO'} |")
            print(lines[-1], flush=True)
        slow = h.SlowClients(port, a.slow)
        opened = len(slow.socks)
        samples, failures, last_tick = [], 0, time.time()
        for _ in range(a.probes):
            if time.time() - last_tick >= 1:
                slow.tick()
                last_tick = time.time()
            ms = h.probe_ms(port, timeout=5)
            if ms is None:
                failures += 1
            else:
                samples.append(ms)
            time.sleep(0.02)
        still = slow.tick()
        slow.close()
        samples.sort()
        p50 = statistics.median(samples) if samples else float("nan")
        p99 = samples[min(len(samples) - 1, int(0.99 * len(samples)))] if samples else float("nan")
        lines += ["", f"/healthz with {opened} slow connections opened ({still} still open at the end, the rest "
                      f"closed by the per-client cap or the header deadline): {len(samples)} probes, {failures} failed, "
                      f"p50 {p50:.1f} ms, p99 {p99:.1f} ms, max {samples[-1] if samples else float('nan'):.1f} ms"]
        print(lines[-1])
    finally:
        proc.kill()
        proc.wait()
    if a.out:
        with open(a.out, "w") as f:
            f.write("# Hostile input (bench/hostile.py)\n\n" + "\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
