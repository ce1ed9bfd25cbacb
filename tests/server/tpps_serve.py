"""Helpers of the `tpps serve` process tests (stdlib only; http.client ignores *_proxy)."""
import http.client
import re
import subprocess
import sys
import tempfile
import time


def fail(message):
    print("FAIL:", message, file=sys.stderr)
    sys.exit(1)


def http_get(port, path, timeout=30):
    c = http.client.HTTPConnection("127.0.0.1", port, timeout=timeout)
    c.request("GET", path)
    r = c.getresponse()
    return r.status, r.read(), dict(r.getheaders())


def http_post(port, path, body, timeout=30, content_type="application/json"):
    c = http.client.HTTPConnection("127.0.0.1", port, timeout=timeout)
    c.request("POST", path, body=body, headers={"Content-Type": content_type})
    r = c.getresponse()
    return r.status, r.read(), dict(r.getheaders())


def start_serve(tpps, extra_args=()):
    """Starts `tpps serve --port 0`, reads the printed URL, waits for /healthz 200.
    Its stderr (the request log) goes to a temporary file: proc.log, read with read_log()."""
    log = tempfile.TemporaryFile()
    proc = subprocess.Popen([tpps, "serve", "--port", "0", *extra_args], stdout=subprocess.PIPE, stderr=log)
    proc.log = log
    line = proc.stdout.readline().decode()
    m = re.search(r"http://127\.0\.0\.1:(\d+)/", line)
    if not m:
        proc.kill()
        fail(f"tpps serve did not print its URL: {line!r} {read_log(proc)}")
    port = int(m.group(1))
    deadline = time.time() + 30
    while time.time() < deadline:
        try:
            if http_get(port, "/healthz", timeout=5)[0] == 200:
                return proc, port
        except OSError:
            pass
        time.sleep(0.05)
    proc.kill()
    fail("/healthz never answered 200")


def read_log(proc):
    proc.log.seek(0)
    return proc.log.read().decode(errors="replace")
