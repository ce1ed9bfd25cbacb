"""Helpers of the `tpps serve` process tests (stdlib only; http.client ignores *_proxy)."""
import http.client
import os
import re
import struct
import subprocess
import sys
import tempfile
import time
import zlib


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


def start_serve(tpps, extra_args=(), env=None, wait_ok=True):
    """Starts `tpps serve --port 0`, reads the printed URL, waits for /healthz 200 (any
    answer when wait_ok is false). `env`: variables added to this process's environment.
    Its stderr (the request log) goes to a temporary file: proc.log, read with read_log()."""
    log = tempfile.TemporaryFile()
    proc = subprocess.Popen([tpps, "serve", "--port", "0", *extra_args], stdout=subprocess.PIPE, stderr=log,
                            env={**os.environ, **(env or {})})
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
            if http_get(port, "/healthz", timeout=5)[0] == 200 or not wait_ok:
                return proc, port
        except OSError:
            pass
        time.sleep(0.05)
    proc.kill()
    fail("/healthz never answered 200")


def read_log(proc):
    proc.log.seek(0)
    return proc.log.read().decode(errors="replace")


def png_size(data):
    """(width, height) of an 8-bit RGBA PNG whose chunks, CRCs and pixel data are all
    intact; raises ValueError otherwise (stdlib only: no image library needed)."""
    if not data.startswith(b"\x89PNG\r\n\x1a\n"):
        raise ValueError("no PNG signature")
    pos, idat, size, ended = 8, [], None, False
    while pos < len(data):
        if pos + 12 > len(data):
            raise ValueError("truncated chunk header")
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if len(body) != length or pos + 12 + length > len(data):
            raise ValueError("truncated chunk")
        (crc,) = struct.unpack(">I", data[pos + 8 + length:pos + 12 + length])
        if zlib.crc32(kind + body) != crc:
            raise ValueError(f"bad CRC in {kind!r}")
        if kind == b"IHDR":
            width, height, depth, color = struct.unpack(">IIBB", body[:10])
            if (depth, color) != (8, 6):
                raise ValueError(f"not 8-bit RGBA: depth {depth} colour type {color}")
            size = (width, height)
        elif kind == b"IDAT":
            idat.append(body)
        elif kind == b"IEND":
            ended = True
            break
        pos += 12 + length
    if not size or not ended:
        raise ValueError("no IHDR or IEND")
    raw = zlib.decompress(b"".join(idat))
    if len(raw) != size[1] * (1 + 4 * size[0]):
        raise ValueError("pixel data of the wrong size")
    return size
