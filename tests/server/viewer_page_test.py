#!/usr/bin/env python3
"""The viewer page in headless Chromium, driven over the Chrome DevTools Protocol (a
minimal WebSocket client from the standard library, so no extra packages): load the page,
wait for the first image, drag to orbit, check that low-resolution previews and then a new
full-resolution image arrived and that it differs; check the data channel views (depth,
normals, face id, iterations, u v w from an uncompressed EXR decoded in the page) have
plausible pixels and the heat map of `planes` against `exact` is mostly "agree" while a
2-iteration newton-fd's is not; paste invalid scenes and check the API's error (code and
JSON path) is shown, beside the image and where the data views were. With --cross-origin: the same viewer page served from another
origin (a second local HTTP server, the page's relative URLs based on tpps by <base href>), so every
API call is a CORS request that `tpps serve --cors-origin` must allow, preflight included.
usage: viewer_page_test.py TPPS_BINARY CHROMIUM [--cross-origin]"""
import base64
import json
import os
import shutil
import signal
import socket
import struct
import subprocess
import sys
import tempfile
import threading
import time
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer

from tpps_serve import start_serve, http_get, fail, read_log


class WebSocket:
    """Just enough RFC 6455 for CDP: text frames, client-side masking, no extensions."""

    def __init__(self, url):
        assert url.startswith("ws://")
        hostport, path = url[5:].split("/", 1)
        host, port = hostport.split(":")
        self.sock = socket.create_connection((host, int(port)), timeout=30)
        key = base64.b64encode(os.urandom(16)).decode()
        self.sock.sendall((f"GET /{path} HTTP/1.1\r\nHost: {hostport}\r\nUpgrade: websocket\r\n"
                           f"Connection: Upgrade\r\nSec-WebSocket-Key: {key}\r\nSec-WebSocket-Version: 13\r\n\r\n").encode())
        head = b""
        while b"\r\n\r\n" not in head:
            chunk = self.sock.recv(4096)
            if not chunk:
                raise ConnectionError("websocket handshake: connection closed")
            head += chunk
        if b" 101 " not in head.split(b"\r\n", 1)[0]:
            raise ConnectionError("websocket handshake refused: " + head.decode(errors="replace"))
        self.buffer = head.split(b"\r\n\r\n", 1)[1]

    def _read(self, n):
        while len(self.buffer) < n:
            chunk = self.sock.recv(65536)
            if not chunk:
                raise ConnectionError("websocket closed")
            self.buffer += chunk
        out, self.buffer = self.buffer[:n], self.buffer[n:]
        return out

    def send(self, text):
        data = text.encode()
        header = bytes([0x81])
        n = len(data)
        if n < 126:
            header += bytes([0x80 | n])
        elif n < 65536:
            header += bytes([0x80 | 126]) + struct.pack(">H", n)
        else:
            header += bytes([0x80 | 127]) + struct.pack(">Q", n)
        mask = os.urandom(4)
        self.sock.sendall(header + mask + bytes(b ^ mask[i % 4] for i, b in enumerate(data)))

    def recv(self):
        message = b""
        while True:
            b0, b1 = self._read(2)
            n = b1 & 0x7F
            if n == 126:
                n = struct.unpack(">H", self._read(2))[0]
            elif n == 127:
                n = struct.unpack(">Q", self._read(8))[0]
            payload = self._read(n)
            opcode = b0 & 0x0F
            if opcode == 0x8:
                raise ConnectionError("websocket closed by peer")
            if opcode in (0x9, 0xA):
                continue  # ping/pong: CDP does not need them answered here
            message += payload
            if b0 & 0x80:
                return message.decode()


class Cdp:
    def __init__(self, ws_url):
        self.ws = WebSocket(ws_url)
        self.next_id = 0

    def call(self, method, **params):
        self.next_id += 1
        self.ws.send(json.dumps({"id": self.next_id, "method": method, "params": params}))
        while True:
            msg = json.loads(self.ws.recv())
            if msg.get("id") == self.next_id:
                if "error" in msg:
                    raise RuntimeError(f"{method}: {msg['error']}")
                return msg["result"]

    def eval(self, expression):
        r = self.call("Runtime.evaluate", expression=expression, returnByValue=True, awaitPromise=True)
        if "exceptionDetails" in r:
            raise RuntimeError(f"JS error in {expression!r}: {r['exceptionDetails']}")
        return r["result"].get("value")

    def wait_for(self, expression, what, timeout=60):
        deadline = time.time() + timeout
        while time.time() < deadline:
            if self.eval(expression):
                return
            time.sleep(0.05)
        fail(f"timed out waiting for {what} ({expression})")


SNAPSHOT = """(() => { const img = document.getElementById('view');
  const c = document.createElement('canvas'); c.width = img.naturalWidth; c.height = img.naturalHeight;
  c.getContext('2d').drawImage(img, 0, 0); return c.toDataURL('image/png'); })()"""


def start_chromium(chromium, url, profile):
    args = [chromium, "--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
            "--disable-component-update", "--no-first-run", "--disable-sync", "--no-proxy-server",
            "--disable-dev-shm-usage", f"--user-data-dir={profile}", "--remote-debugging-port=0",
            "--window-size=1280,900", url]
    proc = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    port_file = os.path.join(profile, "DevToolsActivePort")
    deadline = time.time() + 60
    while time.time() < deadline:
        if os.path.exists(port_file):
            lines = open(port_file).read().split()
            if lines:
                return proc, int(lines[0])
        if proc.poll() is not None:
            fail(f"chromium exited with {proc.returncode}")
        time.sleep(0.1)
    proc.kill()
    fail("chromium did not open its DevTools port")


def page_ws_url(dev_port, page_url):
    deadline = time.time() + 30
    while time.time() < deadline:
        _, body, _ = http_get(dev_port, "/json/list")
        for target in json.loads(body):
            if target.get("type") == "page" and target.get("url", "").startswith(page_url):
                return target["webSocketDebuggerUrl"]
        time.sleep(0.1)
    fail("no DevTools target for the viewer page")


# Pixel statistics of a data-view canvas: pixels other than the background, distinct colours.
CANVAS_STATS = """((id) => { const c = document.getElementById(id);
  const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
  const colours = new Set(); let fg = 0;
  for (let p = 0; p < d.length; p += 4) {
    if (d[p + 3] === 0 || (d[p] === 13 && d[p + 1] === 14 && d[p + 2] === 16)) continue;
    fg++; colours.add((d[p] << 16) | (d[p + 1] << 8) | d[p + 2]);
  }
  return {width: c.width, height: c.height, fg, distinct: colours.size}; })"""


def canvas_stats(cdp, name):
    return cdp.eval(f"{CANVAS_STATS}('ch-{name}')")


def choose_heat(cdp, method):
    cdp.eval(f"""(() => {{ const s = document.getElementById('heat-method'); s.value = {json.dumps(method)};
        s.dispatchEvent(new Event('change')); return s.value; }})()""")


def check_channels(cdp, min_faces):
    """The five data views after a full-resolution image: same hit mask, plausible pixels."""
    stats = {k: canvas_stats(cdp, k) for k in ("depth", "normal", "face", "iterations", "uvw")}
    width, height = cdp.eval("[window.tppsViewer.channels.width, window.tppsViewer.channels.height]")
    image_width = cdp.eval("document.getElementById('view').naturalWidth")
    if width * 2 != image_width or any(v["width"] != width or v["height"] != height for v in stats.values()):
        fail(f"data views are not half the image's size ({image_width}): {stats}")
    hits = stats["depth"]["fg"]
    if not 0.005 * width * height < hits < width * height:
        fail(f"depth view: {hits} of {width * height} pixels hit")
    for k in ("face", "uvw", "normal"):
        if abs(stats[k]["fg"] - hits) > 0.01 * hits:
            fail(f"the {k} view covers {stats[k]['fg']} pixels, the depth view {hits}")
    if stats["depth"]["distinct"] < 20:
        fail(f"the depth view is (nearly) uniform: {stats['depth']}")
    if stats["uvw"]["distinct"] < 20:
        fail(f"the u v w view is (nearly) uniform: {stats['uvw']}")
    if stats["iterations"]["distinct"] < 2:
        fail(f"the iterations view is uniform: {stats['iterations']}")
    faces = cdp.eval("window.tppsViewer.channels.stats.face.faces")
    if stats["face"]["distinct"] < min_faces or len(faces) != stats["face"]["distinct"]:
        fail(f"face view: {stats['face']['distinct']} colours, faces {faces}; expected at least {min_faces}")
    caption = cdp.eval("document.getElementById('cap-depth').textContent")
    if "…" not in caption:
        fail(f"the depth caption gives no range: {caption!r}")
    return stats, faces


def check_heat(cdp, method, renders_before):
    cdp.wait_for(f"window.tppsViewer.heat.renders > {renders_before} || window.tppsViewer.heat.lastError",
                 f"the heat map of {method}", timeout=90)
    heat = cdp.eval("window.tppsViewer.heat")
    if heat["lastError"] or heat["method"] != method:
        fail(f"heat map of {method}: {heat}")
    return heat["stats"]


def drag(cdp, steps=8, dx=18, dy=6):
    rect = cdp.eval("(() => { const r = document.getElementById('frame').getBoundingClientRect();"
                    " return [r.left + r.width / 2, r.top + r.height / 2]; })()")
    x, y = rect
    cdp.call("Input.dispatchMouseEvent", type="mouseMoved", x=x, y=y)
    cdp.call("Input.dispatchMouseEvent", type="mousePressed", x=x, y=y, button="left", buttons=1, clickCount=1)
    for i in range(1, steps + 1):
        cdp.call("Input.dispatchMouseEvent", type="mouseMoved", x=x + i * dx, y=y + i * dy, button="left", buttons=1)
        time.sleep(0.12)
    cdp.call("Input.dispatchMouseEvent", type="mouseReleased", x=x + steps * dx, y=y + steps * dy, button="left",
             buttons=0, clickCount=1)


def paste(cdp, text):
    cdp.eval(f"""(() => {{ const t = document.getElementById('scene'); t.value = {json.dumps(text)};
        t.dispatchEvent(new Event('input', {{bubbles: true}})); return true; }})()""")


def stop_all(browser, serve, profile):
    """Ends Chromium and tpps serve (SIGTERM, then kill) and removes the profile; returns the
    serve exit code ("timeout" when it had to be killed)."""
    if browser:
        browser.terminate()
        try:
            browser.wait(10)
        except subprocess.TimeoutExpired:
            browser.kill()
    serve.send_signal(signal.SIGTERM)
    try:
        code = serve.wait(30)
    except subprocess.TimeoutExpired:
        serve.kill()
        code = "timeout"
    shutil.rmtree(profile, ignore_errors=True)
    return code


def cross_origin(tpps, chromium):
    """The viewer on another origin renders through CORS; without --cors-origin it cannot."""
    with socket.socket() as probe:  # a free port for the page's origin, known before tpps starts
        probe.bind(("127.0.0.1", 0))
        page_port = probe.getsockname()[1]
    origin = f"http://127.0.0.1:{page_port}"
    serve, port = start_serve(tpps, ["--cors-origin", origin])
    _, index, _ = http_get(port, "/")
    html = index.decode().replace("<head>", f'<head><base href="http://127.0.0.1:{port}/">', 1)
    if "<base href" not in html:
        fail("the viewer page has no <head> to put a <base> in")
    profile = tempfile.mkdtemp(prefix="tpps-chromium-")
    browser = None
    pages = []
    try:
        class Page(BaseHTTPRequestHandler):
            def do_GET(self):
                body = html.encode()
                self.send_response(200)
                self.send_header("Content-Type", "text/html; charset=utf-8")
                self.send_header("Content-Length", str(len(body)))
                self.end_headers()
                self.wfile.write(body)

            def log_message(self, *args):
                pass

        page = ThreadingHTTPServer(("127.0.0.1", page_port), Page)
        pages.append(page)
        threading.Thread(target=page.serve_forever, daemon=True).start()
        page_url = origin + "/"
        browser, dev_port = start_chromium(chromium, page_url, profile)
        cdp = Cdp(page_ws_url(dev_port, page_url))
        cdp.wait_for(f"location.origin === {json.dumps(origin)}", "the page on the other origin", timeout=30)
        cdp.wait_for("window.tppsViewer && window.tppsViewer.renders >= 1", "the first image across origins",
                     timeout=90)
        if cdp.eval("window.tppsViewer.lastError") is not None:
            fail(f"error across origins: {cdp.eval('window.tppsViewer.lastError')}")
        width = cdp.eval("document.getElementById('view').naturalWidth")
        if not width:
            fail("no image across origins")
        # The same page against a tpps that allows no other origin: the browser blocks the call.
        blocked = cdp.eval(f"""fetch('http://127.0.0.1:{port}/v1/presets').then(r => 'allowed ' + r.status)
            .catch(e => 'blocked')""")
        if blocked != "allowed 200":
            fail(f"a CORS GET from the allowed origin failed: {blocked}")
        other, other_port = start_serve(tpps)
        try:
            blocked = cdp.eval(f"""fetch('http://127.0.0.1:{other_port}/v1/render', {{method: 'POST',
                headers: {{'Content-Type': 'application/json'}}, body: '{{}}'}}).then(r => 'allowed ' + r.status)
                .catch(e => 'blocked')""")
        finally:
            other.send_signal(signal.SIGTERM)
            other.wait(30)
        if blocked != "blocked":
            fail(f"a server without --cors-origin was reachable from another origin: {blocked}")
        print(f"ok: the viewer on {origin} rendered a {width}-pixel-wide image from tpps on port {port} via CORS;"
              " a server without --cors-origin is blocked")
    finally:
        for p in pages:
            p.shutdown()
            p.server_close()
        stop_all(browser, serve, profile)


def main():
    tpps, chromium = sys.argv[1], sys.argv[2]
    if "--cross-origin" in sys.argv[3:]:
        return cross_origin(tpps, chromium)
    serve, port = start_serve(tpps)
    profile = tempfile.mkdtemp(prefix="tpps-chromium-")
    browser = None
    try:
        page_url = f"http://127.0.0.1:{port}/"
        browser, dev_port = start_chromium(chromium, page_url, profile)
        cdp = Cdp(page_ws_url(dev_port, page_url))
        cdp.wait_for("window.tppsViewer && window.tppsViewer.renders >= 1", "the first image", timeout=90)
        if cdp.eval("window.tppsViewer.lastError") is not None:
            fail(f"error on load: {cdp.eval('window.tppsViewer.lastError')}")

        # The data views of the first image, then the heat maps (planes: agrees with exact;
        # newton-fd stopped after 2 iterations: does not).
        cdp.wait_for("window.tppsViewer.channels.renders >= 1 || window.tppsViewer.channels.lastError",
                     "the data channel views", timeout=90)
        if cdp.eval("window.tppsViewer.channels.lastError"):
            fail(f"data channels: {cdp.eval('window.tppsViewer.channels.lastError')}")
        stats, faces = check_channels(cdp, 2)
        choose_heat(cdp, "planes")
        planes = check_heat(cdp, "planes", 0)
        if not (planes["both"] > 0.9 * stats["depth"]["fg"] and planes["agree"] >= 0.95 * planes["both"]
                and planes["mismatch"] <= 0.01 * planes["both"]):
            fail(f"heat map of planes vs exact is not mostly zero: {planes}")
        heat_pixels = canvas_stats(cdp, "heat")
        if heat_pixels["fg"] < planes["both"]:
            fail(f"the heat canvas shows {heat_pixels['fg']} pixels for {planes['both']} hits")
        renders = cdp.eval("window.tppsViewer.renders")
        scene = json.loads(cdp.eval("document.getElementById('scene').value"))
        scene["method_options"] = {"max_iterations": 2}
        paste(cdp, json.dumps(scene))
        cdp.wait_for(f"window.tppsViewer.renders > {renders}", "the image with max_iterations 2")
        choose_heat(cdp, "newton-fd")
        rough = check_heat(cdp, "newton-fd", cdp.eval("window.tppsViewer.heat.renders"))
        if rough["agree"] > 0.9 * rough["both"] or rough["max"] < 1e-2:
            fail(f"newton-fd after 2 iterations agrees with exact: the heat map sees nothing: {rough}")
        print(f"ok data views {stats['depth']['width']}x{stats['depth']['height']}: depth {stats['depth']['distinct']} "
              f"colours, faces {faces}, u v w {stats['uvw']['distinct']} colours; heat planes: "
              f"{planes['agree']}/{planes['both']} agree (max {planes['max']:.2g}); newton-fd x2: "
              f"{rough['agree']}/{rough['both']} (max {rough['max']:.2g})")
        del scene["method_options"]
        paste(cdp, json.dumps(scene))
        cdp.wait_for(f"window.tppsViewer.renders > {renders + 1} && window.tppsViewer.heat.renders > 2",
                     "the image and heat map without method_options", timeout=90)

        before = cdp.eval(SNAPSHOT)
        first_width = cdp.eval("document.getElementById('view').naturalWidth")
        renders = cdp.eval("window.tppsViewer.renders")
        theta0 = cdp.eval("window.tppsViewer.view.theta")

        drag(cdp)
        cdp.wait_for(f"window.tppsViewer.renders > {renders} && !window.tppsViewer.history.at(-1).lowRes"
                     f" && window.tppsViewer.history.length > {renders + 1}", "the full-resolution image after the drag")
        history = cdp.eval("window.tppsViewer.history")
        after = cdp.eval(SNAPSHOT)
        theta1 = cdp.eval("window.tppsViewer.view.theta")
        if abs(theta1 - theta0) < 0.1:
            fail(f"the drag did not orbit: theta {theta0} -> {theta1}")
        if not any(h["lowRes"] and h["width"] < first_width for h in history[renders:]):
            fail(f"no low-resolution preview while dragging: {history}")
        if history[-1]["width"] != first_width or cdp.eval("document.getElementById('view').naturalWidth") != first_width:
            fail(f"the image after release is not full resolution: {history[-1]}")
        if after == before:
            fail("the image after the drag equals the one before")
        stats = cdp.eval("document.getElementById('stats').textContent")
        if "render" not in stats or "ms" not in stats:
            fail(f"render time not shown: {stats!r}")

        # A schema error: the message and the JSON path are shown.
        errors = cdp.eval("window.tppsViewer.errors")
        paste(cdp, json.dumps({"solids": [{"preset": "tetrahedron", "points": {
            "A": [0, 0, 0], "B": [3, 5, 0], "C": [8, 3, 0], "D": [4, 2, 0]}}]}))
        cdp.wait_for(f"window.tppsViewer.errors > {errors}", "the error of a degenerate scene")
        shown = cdp.eval("(() => { const e = document.getElementById('error'); return e.hidden ? '' : e.textContent; })()")
        if "invalid_scene" not in shown or "solids[0].points" not in shown:
            fail(f"the API error is not shown: {shown!r}")
        status = cdp.eval("(() => { const e = document.getElementById('channels-status');"
                          " return [e.textContent, e.classList.contains('bad')]; })()")
        if "invalid_scene" not in status[0] or "solids[0].points" not in status[0] or not status[1]:
            fail(f"the data views do not show the API error: {status}")
        if canvas_stats(cdp, "depth")["fg"] != 0:
            fail("the data views still show the last solid after an error")
        # A solid `exact` cannot draw (curved), seen so three faces show: the views appear,
        # the heat map says why not.
        errors = cdp.eval("window.tppsViewer.errors")
        channels = cdp.eval("window.tppsViewer.channels.renders")
        paste(cdp, json.dumps({"solids": [{"points": {"O": [0, 0, 0], "X": [2, 0, 0], "Y": [0, 2, 0], "Z": [0, 0, 3]},
                                           "weights": {"X": "v*cos(u*pi/2)", "Y": "v*sin(u*pi/2)", "Z": "w"}}],
                               "camera": {"orbit": {"theta": -0.4, "phi": 1.0, "radius": 8}},
                               "image": {"width": 320, "height": 240}}))
        cdp.wait_for(f"window.tppsViewer.channels.renders > {channels} && window.tppsViewer.heat.lastError",
                     "the heat map's error on a curved solid", timeout=90)
        check_channels(cdp, 3)
        caption = cdp.eval("document.getElementById('cap-heat').textContent")
        if "not_renderable" not in caption or "exact" not in caption:
            fail(f"the heat map does not show why exact cannot draw a curved solid: {caption!r}")
        print(f"ok a curved solid: three faces {cdp.eval('window.tppsViewer.channels.stats.face.faces')}, "
              f"heat map: {caption[:70]!r}")
        # Malformed JSON goes to the server too, and its error is shown.
        errors = cdp.eval("window.tppsViewer.errors")
        paste(cdp, '{"solids": [')
        cdp.wait_for(f"window.tppsViewer.errors > {errors}", "the error of malformed JSON")
        shown = cdp.eval("document.getElementById('error').textContent")
        if "invalid_json" not in shown:
            fail(f"the JSON error is not shown: {shown!r}")
        print(f"ok: {len(history)} images ({sum(h['lowRes'] for h in history)} previews), errors shown: {shown[:60]!r}")
    finally:
        code = stop_all(browser, serve, profile)
    if code != 0:
        fail(f"tpps serve exited {code}\n{read_log(serve)}")


if __name__ == "__main__":
    main()
