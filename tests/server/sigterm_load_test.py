#!/usr/bin/env python3
"""SIGTERM under load: 24 clients keep POSTing renders (fresh connection each) while
`tpps serve` is sent SIGTERM with jobs queued. Every request the server read must get its
whole answer (a 200 PNG that decodes, Content-Length matching) or a clean 503 JSON error;
none may be cut mid-body; the process exits 0. Connections the server never read (refused
after the listening socket closed, or closed before any byte of an answer) are counted,
not failed: the client can tell them apart and retry elsewhere.
    usage: sigterm_load_test.py TPPS_BINARY"""
import http.client
import json
import signal
import subprocess
import sys
import threading
import time

from tpps_serve import fail, http_get, png_size, read_log, start_serve

CLIENTS = 24
SIZES = [(96, 64), (160, 120), (200, 200), (256, 192)]


def scene(i):
    w, h = SIZES[i % len(SIZES)]
    return json.dumps({
        "solids": [{"preset": "tetrahedron",
                    "points": {"A": [0, 0, 0], "B": [3, 5, 0], "C": [8, 3, 0], "D": [4, 2, 7]}}],
        "camera": {"orbit": {"theta": 0.3 * i, "phi": 1.2, "radius": 13}},
        "image": {"width": w, "height": h}}), (w, h)


class Tally:
    def __init__(self):
        self.lock = threading.Lock()
        self.ok = self.busy = self.unread = self.refused = 0
        self.ok_after_term = 0
        self.problems = []
        self.term_time = None

    def add(self, field, n=1):
        with self.lock:
            setattr(self, field, getattr(self, field) + n)

    def problem(self, text):
        with self.lock:
            self.problems.append(text)


def client(port, index, tally, stop):
    n = index
    while not stop.is_set():
        n += CLIENTS
        body, (w, h) = scene(n)
        conn = http.client.HTTPConnection("127.0.0.1", port, timeout=120)
        try:
            try:
                conn.request("POST", "/v1/render", body=body, headers={"Content-Type": "application/json"})
                r = conn.getresponse()
            except ConnectionRefusedError:
                tally.add("refused")
                return  # no longer listening: this client is done
            except (http.client.RemoteDisconnected, ConnectionResetError, BrokenPipeError):
                tally.add("unread")  # closed before any byte of an answer: never read
                continue
            try:
                data = r.read()  # raises IncompleteRead when the body is cut short
            except (http.client.IncompleteRead, ConnectionError, OSError) as e:
                tally.problem(f"status {r.status}: body cut: {e!r}")
                continue
            length = r.getheader("Content-Length")
            if length is None or int(length) != len(data):
                tally.problem(f"status {r.status}: Content-Length {length} but {len(data)} bytes")
                continue
            if r.status == 200:
                try:
                    size = png_size(data)
                except ValueError as e:
                    tally.problem(f"200 with a broken PNG: {e}")
                    continue
                if size != (w, h):
                    tally.problem(f"200 with a {size} PNG for a {(w, h)} request")
                    continue
                tally.add("ok")
                if tally.term_time is not None:
                    tally.add("ok_after_term")
            elif r.status == 503:
                try:
                    err = json.loads(data)["error"]
                except (ValueError, KeyError, TypeError):
                    tally.problem(f"503 without the error JSON: {data[:200]!r}")
                    continue
                if err.get("code") not in ("queue_full", "shutting_down", "not_ready"):
                    tally.problem(f"503 with code {err.get('code')}")
                elif r.getheader("Retry-After") is None:
                    tally.problem("503 without Retry-After")
                else:
                    tally.add("busy")
                    time.sleep(0.02)  # a short Retry-After: keep the load on without spinning
            else:
                tally.problem(f"unexpected status {r.status}: {data[:200]!r}")
        finally:
            conn.close()


def queued_jobs(port):
    _, metrics, _ = http_get(port, "/metrics", timeout=10)
    for line in metrics.decode().splitlines():
        if line.startswith("tpps_queue_depth "):
            return int(float(line.split()[1]))
    return 0


def main():
    tpps = sys.argv[1]
    proc, port = start_serve(tpps, ["--queue", "8", "--threads", "32", "--deadline-ms", "60000"])
    tally, stop = Tally(), threading.Event()
    threads = [threading.Thread(target=client, args=(port, i, tally, stop), daemon=True) for i in range(CLIENTS)]
    for t in threads:
        t.start()
    # SIGTERM once the service is busy: a few answers out, jobs waiting in the queue.
    deadline = time.time() + 60
    while time.time() < deadline and not (tally.ok >= 4 and queued_jobs(port) >= 3):
        time.sleep(0.02)
    if time.time() >= deadline:
        proc.kill()
        fail(f"the load never built up: {tally.ok} renders, queue {queued_jobs(port)}")
    tally.term_time = time.time()
    proc.send_signal(signal.SIGTERM)
    try:
        code = proc.wait(120)
    except subprocess.TimeoutExpired:
        proc.kill()
        fail("tpps serve did not exit within 120 s of SIGTERM")
    stop.set()
    for t in threads:
        t.join(30)
    if any(t.is_alive() for t in threads):
        fail("a client is still waiting for an answer after the process exited")
    log = read_log(proc)
    if code != 0:
        fail(f"tpps serve exited {code} after SIGTERM\n{log[-3000:]}")
    if tally.problems:
        fail(f"{len(tally.problems)} bad answers, e.g. {tally.problems[:5]}")
    if tally.ok_after_term == 0:
        fail("no render finished after SIGTERM: nothing was in flight, the test proves nothing")
    served = [json.loads(l) for l in log.splitlines() if l.startswith("{")]
    renders = [l for l in served if l.get("route") == "render"]
    answered = tally.ok + tally.busy
    if len(renders) != answered:
        fail(f"the server logged {len(renders)} render answers, the clients read {answered} in full")
    print(f"ok: SIGTERM under load: {tally.ok} PNGs ({tally.ok_after_term} finished after SIGTERM), "
          f"{tally.busy} clean 503s, {tally.unread} connections closed unread, {tally.refused} refused; exit 0")


if __name__ == "__main__":
    main()
