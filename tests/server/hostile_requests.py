"""The hostile requests of issue 17, as raw bytes on a socket (stdlib only). Used by
tests/server/hostile_input_test.py (asserts the answers) and bench/hostile.py (records time,
RSS and probe latency). Each reproducer returns (status, body) or (None, reason)."""
import json
import socket
import threading
import time
import zlib

SOLIDS = ('{"solids":[{"preset":"tetrahedron",'
          '"points":{"A":[0,0,0],"B":[1,0,0],"C":[0,1,0],"D":[0,0,1]}}]')


def _status(data):
    if not data.startswith(b"HTTP/1."):
        return None, data[:80]
    head, _, body = data.partition(b"\r\n\r\n")
    return int(head[9:12]), body


def exchange(port, chunks, timeout=30.0):
    """Sends `chunks` (bytes, or an iterable of bytes) from a thread while reading the answer
    until the server closes or `timeout`: a server that answers and closes before the whole
    request is sent is fine (that is what a limit should do). The sending side is not shut
    down (the server takes a half-closed connection for a client that left)."""
    s = socket.create_connection(("127.0.0.1", port), timeout=timeout)

    def send():
        try:
            for c in ([chunks] if isinstance(chunks, bytes) else chunks):
                s.sendall(c)
        except OSError:
            pass

    sender = threading.Thread(target=send, daemon=True)
    sender.start()
    data = b""
    end = time.time() + timeout
    try:
        while time.time() < end:
            try:
                got = s.recv(65536)
            except (ConnectionResetError, socket.timeout):
                break
            if not got:
                break
            data += got
    finally:
        s.close()
        sender.join(5)
    return _status(data)


def post(path, body, extra=b""):
    return (b"POST " + path.encode() + b" HTTP/1.1\r\nHost: x\r\nConnection: close\r\nContent-Type: application/json\r\n" + extra +
            b"Content-Length: " + str(len(body)).encode() + b"\r\n\r\n" + body)


def deep_golden(port):
    body = (SOLIDS + ',"golden":' + "[" * 50000 + "]" * 50000 + "}").encode()
    return exchange(port, post("/v1/render", body))


def deep_objects(port):
    body = ('{"k":' * 50000 + "1" + "}" * 50000).encode()
    return exchange(port, post("/v1/render", body))


def gzip_bomb(port, inflated_mb=400):
    z = zlib.compressobj(9, zlib.DEFLATED, 31)
    parts = [z.compress((SOLIDS + ',"pad":"').encode())]
    block = b"a" * (1 << 20)
    for _ in range(inflated_mb):
        parts.append(z.compress(block))
    parts.append(z.compress(b'"}') + z.flush())
    body = b"".join(parts)
    return exchange(port, post("/v1/render", body, b"Content-Encoding: gzip\r\n"))


def chunked_flood(port, total_mb=210):
    head = b"POST /v1/render HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\nTransfer-Encoding: chunked\r\n\r\n"
    chunk = b"100000\r\n" + b" " * (1 << 20) + b"\r\n"
    return exchange(port, [head] + [chunk] * total_mb + [b"0\r\n\r\n"])


def header_flood(port, count=1_000_000):
    line = b"X-Pad: " + b"a" * 91 + b"\r\n"  # 100 bytes
    batch = line * 10000
    return exchange(port, [b"GET /healthz HTTP/1.1\r\nHost: x\r\n"] + [batch] * (count // 10000) + [b"\r\n"])


def invalid_utf8(port):
    return exchange(port, post("/v1/render", (SOLIDS + ',"method":"').encode() + b"\xff\xfe" + b'"}'))


def negative_length(port):
    return exchange(port, b"POST /v1/render HTTP/1.1\r\nHost: x\r\nContent-Length: -1\r\n\r\n", timeout=15)


def huge_length(port):
    return exchange(port, b"POST /v1/render HTTP/1.1\r\nHost: x\r\nContent-Length: 99999999999999999999\r\n\r\n", timeout=15)


def length_and_chunked(port):
    return exchange(port, b"POST /v1/render HTTP/1.1\r\nHost: x\r\nContent-Length: 5\r\n"
                          b"Transfer-Encoding: chunked\r\n\r\n0\r\n\r\n", timeout=15)


def two_lengths(port):
    return exchange(port, b"POST /v1/render HTTP/1.1\r\nHost: x\r\nContent-Length: 2\r\nContent-Length: 40\r\n\r\n{}", timeout=15)


def gzip_chunked(port):
    return exchange(port, b"POST /v1/render HTTP/1.1\r\nHost: x\r\nTransfer-Encoding: gzip, chunked\r\n\r\n0\r\n\r\n", timeout=15)


def costly_plan(port):
    weight = "u" + "+0*u" * 1000  # ~4 KB
    scene = {"solids": [{"points": {"A": [0, 0, 0], "B": [1, 0, 0], "C": [0, 1, 0], "D": [0, 0, 1]},
                         "weights": {"A": "1-(" + weight + ")-v-w", "B": weight, "C": "v", "D": "w"}}],
             "image": {"width": 64, "height": 64}}
    body = json.dumps(scene).encode()
    return exchange(port, post("/v1/render", body, b"X-Deadline-Ms: 1\r\n"), timeout=60)


# name -> (reproducer, the statuses that are a correct answer)
REPRODUCERS = {
    "deep golden nesting (50,000 [)": (deep_golden, {400}),
    "deep object nesting (50,000 {)": (deep_objects, {400}),
    "gzip bomb (inflates to 400 MB)": (gzip_bomb, {413}),
    "chunked body of 210 MB": (chunked_flood, {413}),
    "1 M headers of 100 bytes": (header_flood, {431}),
    "invalid UTF-8 in a string": (invalid_utf8, {400}),
    "Content-Length: -1": (negative_length, {400}),
    "Content-Length: 20 digits": (huge_length, {413}),
    "Content-Length + Transfer-Encoding": (length_and_chunked, {400}),
    "two Content-Length values": (two_lengths, {400}),
    "Transfer-Encoding: gzip, chunked": (gzip_chunked, {501}),
    "4 KB costly weights, X-Deadline-Ms: 1": (costly_plan, {400, 422, 504}),
}


class SlowClients:
    """`n` connections that send a request line, then one header line a second."""

    def __init__(self, port, n):
        self.socks = []
        for _ in range(n):
            try:
                s = socket.create_connection(("127.0.0.1", port), timeout=5)
                s.sendall(b"GET /healthz HTTP/1.1\r\n")
                self.socks.append(s)
            except OSError:
                break

    def tick(self):
        """One header line on every connection still open; returns how many are."""
        alive = []
        for s in self.socks:
            try:
                s.sendall(b"X-Slow: 1\r\n")
                alive.append(s)
            except OSError:
                s.close()
        self.socks = alive
        return len(alive)

    def close(self):
        for s in self.socks:
            s.close()


def probe_ms(port, timeout=5.0):
    """Milliseconds for one GET /healthz on a new connection (None when it fails)."""
    start = time.perf_counter()
    status, _ = exchange(port, b"GET /healthz HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n", timeout=timeout)
    return (time.perf_counter() - start) * 1e3 if status == 200 else None


def rss_kib(pid):
    with open(f"/proc/{pid}/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    return 0
