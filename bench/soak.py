#!/usr/bin/env python3
"""Soak of `tpps serve` (stdlib only, loopback only): a bounded run at concurrency 16 with a
mix of valid renders (PNG and EXR, several presets, cameras and sizes, now and then a new
weight expression that compiles a new program), intersects, and invalid requests (bad
JSON, schema and expression errors, over-limit images, wrong content type, oversize body,
unknown path, wrong method). Every answer is checked against what its request should get.
Reports p50/p99 by kind, answers by status, and the server's RSS (/proc/PID/status) at the
start, after warm-up, at the end and at its peak.

Targets (exit status 1 when missed): no 5xx other than 503/504, no wrong answer, no crash
(the process is alive at the end and exits 0 on SIGTERM), RSS growth after warm-up < 5 %
(median of the last 60 s against the median of the 60 s after warm-up; RSS is sampled every
2 s, and single samples swing by a few % with the program cache's content).

    bench/soak.py [--tpps build/tpps] [--duration 600] [--warmup 60] [--concurrency 16]
                  [--report bench/results/soak.md]
"""
import argparse
import http.client
import json
import os
import random
import re
import signal
import struct
import subprocess
import sys
import tempfile
import threading
import time
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))
PRESETS = {
    "tetrahedron": {"A": [0, 0, 0], "B": [3, 5, 0], "C": [8, 3, 0], "D": [4, 2, 7]},
    "prism": {"A": [0, 0, 0], "B": [2, 0, 0], "C": [0, 2, 0], "D": [0, 0, 2]},
    "pyramid": {"A": [0, 0, 0], "B": [2, 0, 0], "C": [0, 2, 0], "D": [1, 1, 2]},
    "parallelepiped": {"A": [0, 0, 0], "B": [2, 0, 0], "C": [0.5, 2, 0], "D": [0.3, 0.2, 2]},
}
SIZES = [(64, 48), (128, 96), (160, 160), (256, 192)]


# ---------------------------------------------------------------- requests and checks

NEW_PROGRAMS = 0.04  # share of renders with a weight expression the cache has not seen (--new-programs)


def render_request(rng):
    """A valid render: (path, body, content type, expected check)."""
    w, h = rng.choice(SIZES)
    fmt = "exr" if rng.random() < 0.15 else "png"
    if rng.random() < NEW_PROGRAMS:
        # A weights-defined solid with a fresh coefficient: a program the cache has not seen.
        k = rng.randint(1, 10 ** 6) / 10 ** 6
        solid = {"points": {"O": [0, 0, 0], "X": [2, 0, 0], "Y": [0, 2, 0], "Z": [0, 0, 2]},
                 "weights": {"X": f"u*(1+{k:.6f}*v*w)", "Y": "v", "Z": "w"}}
    else:
        name = rng.choice(list(PRESETS))
        solid = {"preset": name, "points": PRESETS[name]}
    scene = {"solids": [solid],
             "camera": {"orbit": {"theta": rng.uniform(0, 6.28), "phi": rng.uniform(0.3, 2.8),
                                  "radius": rng.uniform(9, 16)}},
             "image": {"width": w, "height": h, "format": fmt}}
    return "/v1/render", json.dumps(scene), "application/json", ("image", fmt, w, h)


def intersect_request(rng):
    n = rng.randint(1, 64)
    segments = [[[rng.uniform(-2, 10), rng.uniform(-2, 10), rng.uniform(-2, 10)],
                 [rng.uniform(-2, 10), rng.uniform(-2, 10), rng.uniform(-2, 10) + 20]] for _ in range(n)]
    body = {"solid": {"preset": "tetrahedron", "points": PRESETS["tetrahedron"]}, "segments": segments,
            "method": "newton-fd"}
    return "/v1/intersect", json.dumps(body), "application/json", ("intersect", n)


SOLID = json.dumps({"preset": "tetrahedron", "points": PRESETS["tetrahedron"]})
UNIT = '"points":{"A":[0,0,0],"B":[1,0,0],"C":[0,1,0],"D":[0,0,1]}'
INVALID = [
    # (method, path, body, content type, expected status, expected code)
    ("POST", "/v1/render", '{"solids": [', "application/json", 400, "invalid_json"),
    ("POST", "/v1/render", '{"solids": 3}', "application/json", 400, "invalid_scene"),
    ("POST", "/v1/render", '{"solids":[' + SOLID + '],"camra":{}}', "application/json", 400, "invalid_scene"),
    ("POST", "/v1/render", '{"solids":[{' + UNIT + ',"weights":{"A":"u*","B":"v","C":"w"}}]}', "application/json",
     400, "invalid_expression"),
    ("POST", "/v1/render", '{"solids":[{' + UNIT + ',"weights":{"A":"' + "(" * 80 + "u" + ")" * 80 +
     '","B":"v","C":"w"}}]}', "application/json", 400, "invalid_expression"),
    ("POST", "/v1/render", '{"solids":[' + SOLID + '],"method_options":{"max_iterations":1000000000}}',
     "application/json", 400, "invalid_scene"),
    ("POST", "/v1/render", '{"solids":[' + SOLID + '],"image":{"width":100000}}', "application/json", 400,
     "invalid_scene"),
    ("POST", "/v1/render", '{"solids":[' + SOLID + '],"image":{"width":4096,"height":4096}}', "application/json",
     422, "image_too_large"),
    ("POST", "/v1/render", '{"solids":[' + ",".join([SOLID] * 65) + ']}', "application/json", 400, "invalid_scene"),
    ("POST", "/v1/render", '{"solids":[' + SOLID + ']}', "text/plain", 415, "unsupported_media_type"),
    ("POST", "/v1/render", '{"solids":[' + SOLID + '],"pad":"' + "x" * (1 << 20) + '"}', "application/json", 413,
     "payload_too_large"),
    ("POST", "/v1/intersect", '{"solid":' + SOLID + ',"segments":[[[0,0],[1,1,1]]]}', "application/json", 400,
     "invalid_scene"),
    ("GET", "/v1/render", None, None, 405, "method_not_allowed"),
    ("GET", "/v2/nothing", None, None, 404, "not_found"),
]


def png_size(data):
    if not data.startswith(b"\x89PNG\r\n\x1a\n"):
        raise ValueError("no PNG signature")
    pos, idat, size = 8, [], None
    while pos + 12 <= len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if len(body) != length or zlib.crc32(kind + body) != struct.unpack(">I", data[pos + 8 + length:pos + 12 + length])[0]:
            raise ValueError("truncated chunk or bad CRC")
        if kind == b"IHDR":
            size = struct.unpack(">II", body[:8])
        elif kind == b"IDAT":
            idat.append(body)
        elif kind == b"IEND":
            if size is None or len(zlib.decompress(b"".join(idat))) != size[1] * (1 + 4 * size[0]):
                raise ValueError("pixel data of the wrong size")
            return size
        pos += 12 + length
    raise ValueError("no IEND")


def check(expect, status, data):
    """'' when the answer is what the request should get, else why not. 503/504 always pass
    (load shedding and deadlines are allowed answers)."""
    if status in (503, 504):
        try:
            return "" if json.loads(data)["error"]["code"] else "503/504 without an error code"
        except (ValueError, KeyError, TypeError):
            return f"{status} without the error JSON"
    kind = expect[0]
    if kind == "image":
        _, fmt, w, h = expect
        if status != 200:
            return f"render answered {status}: {data[:200]!r}"
        if fmt == "png":
            try:
                return "" if tuple(png_size(data)) == (w, h) else "PNG of the wrong size"
            except ValueError as e:
                return f"broken PNG: {e}"
        return "" if data[:4] == b"\x76\x2f\x31\x01" else "not an EXR"
    if kind == "intersect":
        if status != 200:
            return f"intersect answered {status}: {data[:200]!r}"
        try:
            return "" if len(json.loads(data)["results"]) == expect[1] else "wrong number of results"
        except (ValueError, KeyError, TypeError):
            return "intersect answer is not the JSON"
    _, want_status, want_code = expect
    if status != want_status:
        return f"invalid request {want_code} answered {status}: {data[:200]!r}"
    try:
        return "" if json.loads(data)["error"]["code"] == want_code else f"wrong code for {want_code}"
    except (ValueError, KeyError, TypeError):
        return "error answer is not the JSON"


# ---------------------------------------------------------------- the run

class Results:
    def __init__(self):
        self.lock = threading.Lock()
        self.latency = {"render": [], "intersect": [], "invalid": []}
        self.by_status = {}
        self.wrong = []
        self.transport = []

    def add(self, kind, status, seconds, problem):
        with self.lock:
            self.latency[kind].append(seconds)
            self.by_status[(kind, status)] = self.by_status.get((kind, status), 0) + 1
            if problem:
                self.wrong.append(problem)


def one_request(port, rng):
    r = rng.random()
    if r < 0.6:
        path, body, ctype, expect = render_request(rng)
        kind, method = "render", "POST"
    elif r < 0.8:
        path, body, ctype, expect = intersect_request(rng)
        kind, method = "intersect", "POST"
    else:
        method, path, body, ctype, status, code = rng.choice(INVALID)
        kind, expect = "invalid", ("invalid", status, code)
    conn = http.client.HTTPConnection("127.0.0.1", port, timeout=120)
    start = time.perf_counter()
    try:
        headers = {"Content-Type": ctype} if ctype else {}
        conn.request(method, path, body=body, headers=headers)
        resp = conn.getresponse()
        data = resp.read()
        length = resp.getheader("Content-Length")
        problem = check(expect, resp.status, data)
        if length is not None and int(length) != len(data):
            problem = f"Content-Length {length} but {len(data)} bytes"
        return kind, resp.status, time.perf_counter() - start, problem
    finally:
        conn.close()


def worker(port, seed, until, results):
    rng = random.Random(seed)
    while time.time() < until:
        try:
            kind, status, seconds, problem = one_request(port, rng)
            results.add(kind, status, seconds, problem)
        except (OSError, http.client.HTTPException) as e:
            with results.lock:
                results.transport.append(repr(e))
            time.sleep(0.05)


def rss_kib(pid):
    with open(f"/proc/{pid}/status") as f:
        m = re.search(r"^VmRSS:\s+(\d+) kB", f.read(), re.M)
    return int(m.group(1)) if m else 0


def percentile(values, p):
    if not values:
        return float("nan")
    v = sorted(values)
    return v[min(len(v) - 1, int(round(p / 100 * (len(v) - 1))))]


def start_server(tpps, queue):
    log = tempfile.TemporaryFile()
    proc = subprocess.Popen([tpps, "serve", "--host", "127.0.0.1", "--port", "0", "--queue", str(queue)],
                            stdout=subprocess.PIPE, stderr=log)
    m = re.search(r"http://127\.0\.0\.1:(\d+)/", proc.stdout.readline().decode())
    if not m:
        proc.kill()
        sys.exit("soak: tpps serve did not print its URL")
    port = int(m.group(1))
    for _ in range(300):
        try:
            c = http.client.HTTPConnection("127.0.0.1", port, timeout=5)
            c.request("GET", "/healthz")
            if c.getresponse().status == 200:
                return proc, port, log
        except OSError:
            pass
        time.sleep(0.1)
    proc.kill()
    sys.exit("soak: /healthz never answered 200")


def metric(text, name):
    m = re.search(r"^" + re.escape(name) + r" (\S+)$", text, re.M)
    return float(m.group(1)) if m else float("nan")


def main():
    global NEW_PROGRAMS
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--tpps", default=os.path.join(HERE, "..", "build", "tpps"))
    ap.add_argument("--duration", type=float, default=600, help="seconds of load (default 600)")
    ap.add_argument("--warmup", type=float, default=None, help="seconds before the RSS baseline (default 20%% of the run, at most 120: "
                    "long enough for the 64-program cache to fill at the default --new-programs)")
    ap.add_argument("--concurrency", type=int, default=16)
    ap.add_argument("--queue", type=int, default=16, help="the server's --queue (default: room for every client)")
    ap.add_argument("--seed", type=int, default=7)
    ap.add_argument("--new-programs", type=float, default=0.04,
                    help="share of renders that compile a new program (default 0.04)")
    ap.add_argument("--report", default=os.path.join(HERE, "results", "soak.md"))
    a = ap.parse_args()
    NEW_PROGRAMS = a.new_programs
    warmup = a.warmup if a.warmup is not None else min(120.0, a.duration / 5)
    os.environ["no_proxy"] = os.environ["NO_PROXY"] = "*"

    proc, port, log = start_server(a.tpps, a.queue)
    rss = {"start": rss_kib(proc.pid)}
    samples = []
    results = Results()
    t0 = time.time()
    until = t0 + a.duration
    threads = [threading.Thread(target=worker, args=(port, a.seed * 1000 + i, until, results), daemon=True)
               for i in range(a.concurrency)]
    for t in threads:
        t.start()
    last_print = t0
    while time.time() < until:
        time.sleep(min(2.0, max(0.0, until - time.time())))
        now = time.time()
        if proc.poll() is not None:
            break
        samples.append((now - t0, rss_kib(proc.pid)))
        if "warm" not in rss and now - t0 >= warmup:
            rss["warm"] = samples[-1][1]
        if now - last_print >= 30:
            last_print = now
            with results.lock:
                n = sum(results.by_status.values())
            print(f"soak: {now - t0:5.0f} s  {n} answers  RSS {samples[-1][1] / 1024:.1f} MiB", flush=True)
    for t in threads:
        t.join(150)
    crashed = proc.poll() is not None
    metrics_text = ""
    if not crashed:
        rss["end"] = rss_kib(proc.pid)
        c = http.client.HTTPConnection("127.0.0.1", port, timeout=10)
        c.request("GET", "/metrics")
        metrics_text = c.getresponse().read().decode()
        proc.send_signal(signal.SIGTERM)
        try:
            exit_code = proc.wait(120)
        except subprocess.TimeoutExpired:
            proc.kill()
            exit_code = "hung"
    else:
        exit_code = proc.returncode
    elapsed = time.time() - t0
    rss.setdefault("warm", rss["start"])
    rss.setdefault("end", samples[-1][1] if samples else 0)
    peak = max([s[1] for s in samples] + [rss["start"]])
    # Growth from medians of 60 s windows (right after warm-up, and the last 60 s): single
    # samples swing by several % as programs of different sizes enter and leave the cache.
    window = 60.0
    first = sorted(k for t, k in samples if warmup <= t < warmup + window)
    last = sorted(k for t, k in samples if t >= elapsed - window)
    rss["warm_median"] = first[len(first) // 2] if first else rss["warm"]
    rss["end_median"] = last[len(last) // 2] if last else rss["end"]
    growth = (rss["end_median"] - rss["warm_median"]) / rss["warm_median"] * 100 if rss["warm_median"] else float("nan")
    after = [(t, k) for t, k in samples if t >= warmup]
    slope = float("nan")  # least-squares trend after warm-up, MiB per 10 minutes
    if len(after) >= 2:
        mt = sum(t for t, _ in after) / len(after)
        mk = sum(k for _, k in after) / len(after)
        var = sum((t - mt) ** 2 for t, _ in after)
        if var > 0:
            slope = sum((t - mt) * (k - mk) for t, k in after) / var * 600 / 1024

    total = sum(results.by_status.values())
    bad_5xx = sum(n for (k, s), n in results.by_status.items() if s >= 500 and s not in (503, 504))
    verdicts = {
        "no 5xx other than 503/504": bad_5xx == 0,
        "every answer as expected": not results.wrong,
        "no transport errors": not results.transport,
        "no crash, exit 0 on SIGTERM": not crashed and exit_code == 0,
        "RSS growth after warm-up < 5 %": growth < 5,
    }
    all_lat = [x for v in results.latency.values() for x in v]
    lines = [
        "# Soak: `tpps serve` under a mixed load",
        "",
        f"`bench/soak.py --duration {a.duration:g}` (concurrency {a.concurrency}, server `--queue {a.queue}`, "
        f"loopback, fresh connection per request; warm-up {warmup:g} s before the RSS baseline). "
        f"Mix: 60 % valid renders (PNG/EXR, 4 presets, random orbit, 64×48 to 256×192, {NEW_PROGRAMS * 100:g} % with a new weight "
        f"expression = a program compile), 20 % intersects (1–64 segments), 20 % invalid requests "
        f"({len(INVALID)} kinds: bad JSON, schema, expression nesting, max_iterations, image limits, 65 solids, "
        f"content type, 1 MiB body, wrong path/method).",
        "",
        f"Run: {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime(t0))}, {elapsed:.0f} s, {total} answers "
        f"({total / max(elapsed, 1e-9):.1f}/s), {os.cpu_count()} CPUs.",
        "",
        "| kind | answers | p50 ms | p99 ms |",
        "|---|---|---|---|",
    ]
    for kind, v in list(results.latency.items()) + [("all", all_lat)]:
        lines.append(f"| {kind} | {len(v)} | {percentile(v, 50) * 1e3:.1f} | {percentile(v, 99) * 1e3:.1f} |")
    lines += ["", "| kind | status | answers |", "|---|---|---|"]
    for (kind, status), n in sorted(results.by_status.items()):
        lines.append(f"| {kind} | {status} | {n} |")
    lines += ["", "| RSS | MiB |", "|---|---|",
              f"| start (idle, context up) | {rss['start'] / 1024:.1f} |",
              f"| after warm-up ({warmup:g} s), one sample | {rss['warm'] / 1024:.1f} |",
              f"| end, one sample | {rss['end'] / 1024:.1f} |",
              f"| median of the 60 s after warm-up | {rss['warm_median'] / 1024:.1f} |",
              f"| median of the last 60 s | {rss['end_median'] / 1024:.1f} |",
              f"| peak | {peak / 1024:.1f} |",
              f"| growth after warm-up (medians) | {growth:+.2f} % |",
              f"| trend after warm-up (least squares) | {slope:+.1f} MiB / 10 min |", ""]
    if metrics_text:
        lines += [f"Server counters at the end: program cache hits {metric(metrics_text, 'tpps_program_cache_hits_total'):.0f}, "
                  f"misses {metric(metrics_text, 'tpps_program_cache_misses_total'):.0f}, GL context rebuilds "
                  f"{metric(metrics_text, 'tpps_gpu_context_rebuilds_total'):.0f}, planned renewals "
                  f"{metric(metrics_text, 'tpps_gpu_context_renewals_total'):.0f}; exit status after SIGTERM: {exit_code}.", ""]
    lines += ["| target | met |", "|---|---|"] + [f"| {k} | {'yes' if ok else 'NO'} |" for k, ok in verdicts.items()]
    if results.wrong:
        lines += ["", "Wrong answers (first 10):", ""] + [f"- {w}" for w in results.wrong[:10]]
    if results.transport:
        lines += ["", "Transport errors (first 10):", ""] + [f"- {w}" for w in results.transport[:10]]
    if crashed:
        log.seek(0)
        lines += ["", "Server log tail:", "", "```", log.read().decode(errors="replace")[-3000:], "```"]
    # RSS over time (every ~60 s) so growth can be told from noise.
    lines += ["", "RSS over the run (MiB): " + ", ".join(
        f"{t:.0f}s {k / 1024:.1f}" for t, k in samples[::max(1, len(samples) // 12)])]
    text = "\n".join(lines) + "\n"
    os.makedirs(os.path.dirname(os.path.abspath(a.report)), exist_ok=True)
    with open(a.report, "w") as f:
        f.write(text)
    print(text)
    sys.exit(0 if all(verdicts.values()) else 1)


if __name__ == "__main__":
    main()
