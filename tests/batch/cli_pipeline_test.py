#!/usr/bin/env python3
"""End-to-end tests of the CLI in pipelines (issue 14): `-o -` to stdout, `--set`, `tpps serve`
flags from TPPS_* variables, the exit-code table, progress/colour (NO_COLOR) and
`tpps golden --junit`, through the real binary.

usage: cli_pipeline_test.py TPPS SOURCE_DIR WORK_DIR TEST_NAME
Each test works in its own fresh WORK_DIR/TEST_NAME. Images are decoded with OpenImageIO's
command-line tools (oiiotool, idiff; openimageio-tools); JUnit XML is parsed with xml.etree.
"""
import json
import os
import pty
import re
import resource
import shutil
import signal
import socket
import subprocess
import sys
import time
import urllib.error
import urllib.request
import xml.etree.ElementTree as ET

TPPS, SOURCE, WORK, TEST = sys.argv[1:5]
WORK = os.path.join(WORK, "pipeline-" + TEST)
EXAMPLE = os.path.join(SOURCE, "examples", "tetrahedron.json")
ANSI_COLOUR = re.compile(rb"\x1b\[(?:3[0-9]|0)m")


def fail(message):
    print("FAIL: " + message)
    sys.exit(1)


def check(cond, message):
    if not cond:
        fail(message)


def path(*parts):
    return os.path.join(WORK, *parts)


def example_scene(width=64, height=48, **changes):
    scene = json.load(open(EXAMPLE))
    scene["image"]["width"], scene["image"]["height"] = width, height
    scene.update(changes)
    return scene


def write_json(p, obj):
    with open(p, "w") as f:
        json.dump(obj, f)


def env_with(**changes):
    env = dict(os.environ)
    for k, v in changes.items():
        if v is None:
            env.pop(k, None)
        else:
            env[k] = v
    return env


def run(*args, expect=None, stdin=None, env=None, fsize=None):
    """Runs tpps with bytes stdout/stderr; checks the exit code (never a signal)."""
    def limits():
        if fsize is not None:  # EFBIG instead of SIGXFSZ: what a full disk looks like
            signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
            resource.setrlimit(resource.RLIMIT_FSIZE, (fsize, fsize))
    proc = subprocess.run([TPPS, *args], input=stdin, capture_output=True, timeout=300, env=env, preexec_fn=limits)
    print(f"$ tpps {' '.join(args)}  -> {proc.returncode} ({len(proc.stdout)} bytes on stdout)")
    err = proc.stderr.decode(errors="replace").strip()
    if err:
        print("[stderr] " + err[-2000:])
    check(proc.returncode >= 0, f"killed by signal {-proc.returncode}")
    if expect is not None:
        check(proc.returncode == expect, f"expected exit {expect}, got {proc.returncode}")
    return proc


def run_on_pty(*args, which="stdout", env=None):
    """Runs tpps with `which` (stdout or stderr) on a pseudo-terminal; returns (rc, tty bytes, other bytes)."""
    master, slave = pty.openpty()
    streams = {"stdout": subprocess.PIPE, "stderr": subprocess.PIPE}
    streams[which] = slave
    proc = subprocess.Popen([TPPS, *args], stdin=subprocess.DEVNULL, env=env, **streams)
    os.close(slave)
    tty = b""
    while True:
        try:
            chunk = os.read(master, 65536)
        except OSError:  # EIO: the other side closed
            break
        if not chunk:
            break
        tty += chunk
    other = (proc.stderr if which == "stdout" else proc.stdout).read()
    rc = proc.wait(timeout=300)
    os.close(master)
    print(f"$ tpps {' '.join(args)}  [{which} on a pty] -> {rc}\n[tty] {tty[-1500:]!r}")
    return rc, tty, other


def image_info(p):
    """(width, height, channel names) as OpenImageIO reads the file."""
    out = subprocess.run(["oiiotool", "--info", "-v", p], capture_output=True, text=True, timeout=60)
    check(out.returncode == 0, f"oiiotool cannot read {p}: {out.stderr}")
    m = re.search(r":\s+(\d+)\s*x\s*(\d+),", out.stdout)
    check(m is not None, f"no size in oiiotool output: {out.stdout}")
    ch = re.search(r"channel list:\s*(.*)", out.stdout)
    return int(m.group(1)), int(m.group(2)), [c.split(" (")[0].strip() for c in ch.group(1).split(",")] if ch else []


def same_bytes(fmt, a, b):
    """Byte-identical, EXR too: tpps writes EXRs with OpenEXR and no time stamp (OpenImageIO,
    which wrote them before, stamped a capDate to the second)."""
    if fmt == "exr":
        check(b"capDate\x00" not in a, "an EXR header carries no time stamp (capDate)")
    return a == b


def same_pixels(a, b):
    out = subprocess.run(["idiff", "-fail", "0", "-failpercent", "0", a, b], capture_output=True, text=True,
                         timeout=60)
    return out.returncode == 0


def no_temporaries(directory):
    left = [f for f in os.listdir(directory) if ".tmp." in f]
    check(not left, f"temporaries left in {directory}: {left}")


# --- -o - : the image on stdout ----------------------------------------------------------

def test_stdout_image():
    scene = path("s.json")
    write_json(scene, example_scene())
    for fmt in ("png", "exr"):
        f = path("file." + fmt)
        p = run("render", scene, "-o", f, expect=0)
        check(p.stdout.strip() == f.encode(), "with a file, stdout names it")
        p = run("render", scene, "-o", "-", "--format", fmt, expect=0)
        check(same_bytes(fmt, p.stdout, open(f, "rb").read()),
              f"{fmt}: stdout is byte-identical to the file output")
        piped = path("piped." + fmt)
        open(piped, "wb").write(p.stdout)
        w, h, channels = image_info(piped)
        check((w, h) == (64, 48), f"{fmt}: decodes to 64x48, got {w}x{h}")
        if fmt == "exr":
            check({"R", "G", "B", "A", "Z"} <= set(channels), f"exr channels {channels}")
        check(same_pixels(f, piped), f"{fmt}: idiff finds the same pixels")
        # The scene from stdin too.
        p = run("render", "-", "-o", "-", "--format", fmt, stdin=open(scene, "rb").read(), expect=0)
        check(same_bytes(fmt, p.stdout, open(f, "rb").read()), f"{fmt}: stdin to stdout, same bytes")
    # Format for stdout: --format, else the scene's image.format, else png.
    exr_scene = example_scene()
    exr_scene["image"]["format"] = "exr"
    write_json(path("exr.json"), exr_scene)
    p = run("render", path("exr.json"), "-o", "-", expect=0)
    check(p.stdout[:4] == b"\x76\x2f\x31\x01", "image.format exr gives EXR on stdout")
    p = run("render", path("exr.json"), "-o", "-", "--format", "png", expect=0)
    check(p.stdout[:8] == b"\x89PNG\r\n\x1a\n", "--format wins over image.format")
    no_format = example_scene()
    del no_format["image"]["format"]
    write_json(path("plain.json"), no_format)
    p = run("render", path("plain.json"), "-o", "-", expect=0)
    check(p.stdout[:8] == b"\x89PNG\r\n\x1a\n", "default png")
    # Bad input: exit 2, nothing on stdout.
    p = run("render", scene, "-o", path("x.png"), "--format", "exr", expect=2)
    check(b"--format" in p.stderr and not os.path.exists(path("x.png")), "--format vs extension named")
    p = run("render", scene, "-o", "-", "--format", "tiff", expect=2)
    check(b"--format" in p.stderr and p.stdout == b"", "a bad --format is named, stdout empty")
    p = run("render", path("nowhere.json"), "-o", "-", expect=2)
    check(p.stdout == b"", "no image, nothing on stdout")
    # A terminal on stdout is refused (binary garbage on a terminal helps nobody).
    rc, tty, err = run_on_pty("render", scene, "-o", "-")
    check(rc == 2 and b"terminal" in err and b"PNG" not in tty, f"a terminal is refused (rc {rc})")
    # A reader that hangs up: exit 1 (an I/O error) or SIGPIPE, never a hang or a bad-input code.
    proc = subprocess.Popen([TPPS, "render", scene, "-o", "-", "--format", "exr", "--width", "1024", "--height", "1024"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    proc.stdout.read(8)
    proc.stdout.close()
    rc = proc.wait(timeout=300)
    check(rc in (1, -signal.SIGPIPE), f"a closed pipe is an I/O failure, got {rc}")


# --- --set ---------------------------------------------------------------------------------

def test_set():
    scene = path("s.json")
    write_json(scene, example_scene())
    base = run("render", scene, "-o", "-", expect=0).stdout
    p = run("render", scene, "-o", "-", "--set", "/camera/orbit/theta=0.5", expect=0)
    check(p.stdout != base, "--set of the camera changes the image")
    open(path("turned.png"), "wb").write(p.stdout)
    open(path("base.png"), "wb").write(base)
    check(not same_pixels(path("base.png"), path("turned.png")), "different pixels")
    p = run("render", scene, "-o", path("wide.png"), "--set", "/image/width=40", "--set", "/image/height=30", expect=0)
    check(image_info(path("wide.png"))[:2] == (40, 30), "--set /image/width and /image/height")
    p = run("render", scene, "-o", path("c.png"), "--set", "/solids/0/color=[0.1,0.9,0.2]",
            "--set", "/solids/0/points/D=[4,2,8]", expect=0)
    check(open(path("c.png"), "rb").read() != open(path("base.png"), "rb").read(), "JSON values (arrays)")
    # The flags win over --set (applied after it).
    run("render", scene, "-o", path("w.png"), "--set", "/image/width=40", "--width", "50", expect=0)
    check(image_info(path("w.png"))[0] == 50, "--width wins over --set")
    # A string value: not JSON, taken as the string, then validated as usual.
    p = run("render", scene, "-o", "-", "--set", "/method=planes", expect=0)
    bad = [
        (["--set", "/image/width=abc"], b"image.width"),                  # validated like the file's field
        (["--set", "/image/width=-3"], b"image.width"),
        (["--set", "/method=bogus"], b"method"),
        (["--set", "/solids/7/points/A=[0,0,0]"], b"/solids/7"),         # past the end of the array
        (["--set", "/image/width/x=1"], b"/image/width/x"),              # through a number
        (["--set", "/a~2b=1"], b"/a~2b"),                                # not an RFC 6901 pointer
        (["--set", "image/width=3"], b"--set"),                          # no leading /
        (["--set", "/image/width"], b"--set"),                           # no =
        (["--set", "/solids/0/points/B=\"x\""], b"solids[0].points.B"),
    ]
    for args, named in bad:
        p = run("render", scene, "-o", "-", *args, expect=2)
        check(named in p.stderr and p.stdout == b"", f"{args}: exit 2 naming {named!r}")
    # The other commands that read a scene.
    req = {"solid": example_scene()["solids"][0], "segments": [[[4, 2, -5], [4, 2, 12]]]}
    write_json(path("req.json"), req)
    a = json.loads(run("intersect", path("req.json"), "--compact", expect=0).stdout)
    b = json.loads(run("intersect", path("req.json"), "--compact", "--set", "/segments/0=[[40,20,-5],[40,20,12]]",
                       expect=0).stdout)
    check(a["results"][0]["hit"] and not b["results"][0]["hit"], "intersect --set moves the segment off the solid")
    p = run("intersect", path("req.json"), "--set", "/solid/points/A=nope", expect=2)
    check(b"solid.points.A" in p.stderr, "intersect names the field")
    os.mkdir(path("scenes"))
    write_json(path("scenes", "a.json"), example_scene())
    run("batch", path("scenes"), "-o", path("out"), "--set", "/image/width=20", "--set", "/image/height=10", expect=0)
    check(image_info(path("out", "a.png"))[:2] == (20, 10), "batch --set")
    p = run("batch", path("scenes"), "-o", path("out2"), "--set", "nope", expect=2)
    check(b"--set" in p.stderr, "a malformed --set fails the batch up front")
    p = run("batch", path("scenes"), "-o", path("out3"), "--set", "/solids/3/color=[1,1,1]", expect=3)
    check(b"/solids/3" in p.stderr, "a pointer the scene has no place for fails the job, named")
    p = run("mesh", scene, "-o", "-", "--format", "obj", "--set", "/solids/0/points/D=[4,2,9]", expect=0)
    check(p.stdout.startswith(b"#") or b"\nv " in p.stdout, "mesh --set to stdout")


# --- tpps serve flags from the environment --------------------------------------------------

def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def start_serve(*args, env):
    proc = subprocess.Popen([TPPS, "serve", *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=env,
                            text=True)
    line = proc.stdout.readline()
    print(f"$ tpps serve {' '.join(args)} -> {line.strip()}")
    m = re.search(r"listening on http://([^/]+):(\d+)/", line)
    if not m:
        proc.kill()
        fail(f"serve did not start: {line!r} {proc.stderr.read()}")
    return proc, m.group(1), int(m.group(2))


def stop_serve(proc):
    proc.send_signal(signal.SIGTERM)
    check(proc.wait(timeout=60) == 0, "serve exits 0 on SIGTERM")


def post(url, body):
    try:
        with urllib.request.urlopen(urllib.request.Request(url, data=body, method="POST",
                                                           headers={"Content-Type": "application/json"}),
                                    timeout=60) as r:
            return r.status
    except urllib.error.HTTPError as e:
        return e.code


def test_serve_env():
    help_text = run("serve", "--help", expect=0).stdout.decode()
    for name in ("TPPS_PORT", "TPPS_HOST", "TPPS_THREADS", "TPPS_MAX_BODY", "TPPS_CORS_ORIGIN"):
        check(name in help_text, f"serve --help names {name}")
    check("Exit codes:" in help_text and "3 a check failed" in help_text, "the exit-code footer")
    port = free_port()
    proc, host, got = start_serve(env=env_with(TPPS_PORT=str(port), TPPS_HOST="127.0.0.1", TPPS_MAX_BODY="200"))
    try:
        check(got == port and host == "127.0.0.1", f"TPPS_PORT/TPPS_HOST honoured: {host}:{got} vs {port}")
        body = json.dumps(example_scene(width=8, height=6)).encode()
        check(len(body) > 200, "the body is over the limit")
        status = post(f"http://127.0.0.1:{port}/v1/render", body)
        check(status == 413, f"TPPS_MAX_BODY=200 honoured: {status}")
    finally:
        stop_serve(proc)
    # The command line wins.
    port2 = free_port()
    proc, _, got = start_serve("--port", str(port2), "--host", "127.0.0.1", env=env_with(TPPS_PORT="1"))
    stop_serve(proc)
    check(got == port2, f"--port wins over TPPS_PORT: {got}")
    # Malformed values: exit 2 naming the variable; a malformed value given on the command line is named as a flag.
    for name, value in (("TPPS_PORT", "abc"), ("TPPS_PORT", "70000"), ("TPPS_THREADS", "1"),
                        ("TPPS_DEADLINE_MS", "soon"), ("TPPS_MAX_DEADLINE_MS", "0")):
        p = run("serve", env=env_with(**{name: value}), expect=2)
        check(f"environment variable {name}='{value}'".encode() in p.stderr, f"{name}={value} named")
    p = run("serve", "--port", "abc", env=env_with(TPPS_PORT="8080"), expect=2)
    check(b"environment variable" not in p.stderr and b"--port" in p.stderr, "a bad flag is named as the flag")
    # Another command is not affected by serve's variables.
    write_json(path("s.json"), example_scene())
    run("render", path("s.json"), "-o", path("x.png"), env=env_with(TPPS_PORT="abc", TPPS_THREADS="x"), expect=0)


# --- exit codes --------------------------------------------------------------------------------

def make_goldens(directory, names=("a", "b", "c")):
    os.makedirs(directory)
    for k, name in enumerate(names):
        write_json(os.path.join(directory, name + ".json"),
                   example_scene(camera={"orbit": {"theta": 1.0 + k, "phi": 1.2, "radius": 13}}))
    run("golden", directory, "--update", expect=0)


def test_exit_codes():
    gdir = path("golden")
    make_goldens(gdir)
    run("golden", gdir, "--output-dir", path("g-out"), expect=0)
    shutil.copy(os.path.join(gdir, "c.png"), os.path.join(gdir, "b.png"))  # a deliberately altered reference
    p = run("golden", gdir, "--output-dir", path("g-out"), expect=3)
    check(b"FAIL b" in p.stdout and b"PASS a" in p.stdout and b"PASS c" in p.stdout, "only b fails")
    run("golden", path("nowhere"), expect=2)                       # bad input
    run("golden", gdir, "--bogus-flag", expect=2)                  # usage
    # An I/O error (file size limit: what a full disk looks like) is 1, not a mismatch.
    p = run("golden", gdir, "--output-dir", path("g-out2"), fsize=100, expect=1)
    check(b"File too large" in p.stderr, "the I/O error is named")
    # compare: 3 differ, 0 same, 2 unreadable.
    run("compare", os.path.join(gdir, "a.png"), os.path.join(gdir, "b.png"), expect=3)
    run("compare", os.path.join(gdir, "a.png"), os.path.join(gdir, "a.png"), expect=0)
    run("compare", os.path.join(gdir, "a.png"), path("nothing.png"), expect=2)
    # batch: 3 when a job failed (bad scene), 2 for bad usage, 0 when all succeed.
    scenes = path("scenes")
    os.mkdir(scenes)
    write_json(os.path.join(scenes, "good.json"), example_scene())
    write_json(os.path.join(scenes, "bad.json"), {"solids": "none"})
    run("batch", scenes, "-o", path("b-out"), expect=3)
    run("batch", scenes, "-o", path("b-out"), "--shard", "5/2", expect=2)
    os.remove(os.path.join(scenes, "bad.json"))
    run("batch", scenes, "-o", path("b-out"), expect=0)
    # render: 2 bad scene, 1 I/O error.
    run("render", os.path.join(scenes, "good.json"), "-o", path("r.png"), "--set", "/solids=7", expect=2)
    run("render", os.path.join(scenes, "good.json"), "-o", path("r.png"), fsize=100, expect=1)
    # accuracy / stability thresholds: 3 when not met.
    scene = os.path.join(scenes, "good.json")
    run("accuracy", scene, "--method", "newton-fd", "--max-wrong", "0", "-o", path("acc.json"), expect=0)
    check(json.load(open(path("acc.json")))["coverage"]["wrong"] == 0, "newton-fd: no wrong pixel at the default tolerance")
    # A depth tolerance far below float precision, with no room for float32-sized perturbations
    # of the segments, makes every float method wrong somewhere.
    p = run("accuracy", scene, "--method", "newton-fd", "--depth-tolerance", "1e-12", "--ambiguous-ulps", "1e-9",
            "--max-wrong", "0",
            "-o", path("acc2.json"), expect=3)
    check(b"threshold not met" in p.stderr, "the threshold is named")
    run("accuracy", scene, "--method", "newton-fd", "--depth-tolerance", "1e-12", "--ambiguous-ulps", "1e-9",
        "--max-wrong", "100000000",
        "-o", path("acc3.json"), expect=0)
    run("accuracy", scene, "--method", "bogus", "--max-wrong", "0", expect=2)
    run("accuracy", scene, "--max-wrong", "-1", expect=2)
    # A heat map exists only against the exact oracle: asked for against the CPU reference it
    # is refused, not silently skipped.
    p = run("accuracy", scene, "--against", "reference", "--heatmap", path("heat.png"), expect=2)
    check(b"--heatmap" in p.stderr and not os.path.exists(path("heat.png")), "the refused heat map is named, none written")
    # newton-fd is wrong on the eye-inside family by design (README, Accuracy).
    p = run("stability", "--method", "newton-fd", "--segments", "64", "--solids", "1", "--max-wrong", "0", expect=3)
    check(b"eye-inside" in p.stderr and b"threshold not met" in p.stderr, "the failing row is named")
    run("stability", "--method", "newton-fd", "--segments", "64", "--solids", "1", "--max-wrong", "1000000", expect=0)
    help_text = run("golden", "--help", expect=0).stdout.decode()
    check("3 a check failed" in help_text, "golden --help shows the exit-code table")


# --- progress on stderr, colour only on a terminal, NO_COLOR -------------------------------------

def test_no_color():
    gdir = path("golden")
    make_goldens(gdir, ("a", "b"))
    shutil.copy(os.path.join(gdir, "a.png"), os.path.join(gdir, "b.png"))
    plain = env_with(NO_COLOR=None)
    # stdout on a terminal: PASS green, FAIL red.
    rc, tty, err = run_on_pty("golden", gdir, "--output-dir", path("o"), env=plain)
    check(rc == 3 and b"\x1b[32mPASS\x1b[0m a" in tty and b"\x1b[31mFAIL\x1b[0m b" in tty, "coloured on a TTY")
    check(b"[1/2] golden" not in err, "no progress when stderr is not a terminal")
    # NO_COLOR (any non-empty value): no colour even on a terminal.
    rc, tty, err = run_on_pty("golden", gdir, "--output-dir", path("o"), env=env_with(NO_COLOR="1"))
    check(rc == 3 and b"PASS a" in tty and b"FAIL b" in tty and not ANSI_COLOUR.search(tty), "NO_COLOR respected")
    # An empty NO_COLOR does not count (no-color.org).
    rc, tty, err = run_on_pty("golden", gdir, "--output-dir", path("o"), env=env_with(NO_COLOR=""))
    check(b"\x1b[32mPASS" in tty, "empty NO_COLOR: colour")
    # Not a terminal: never colour.
    p = run("golden", gdir, "--output-dir", path("o"), env=plain, expect=3)
    check(not ANSI_COLOUR.search(p.stdout + p.stderr) and b"\x1b[" not in p.stdout + p.stderr, "no escapes in a pipe")
    # Progress goes to stderr: on a terminal the live line, stdout keeps only the results.
    rc, tty, out = run_on_pty("golden", gdir, "--output-dir", path("o"), which="stderr", env=plain)
    check(b"[1/2] golden: a" in tty and b"[2/2] golden: b" in tty, "golden progress on stderr")
    check(b"[1/2]" not in out and b"PASS a" in out and not ANSI_COLOUR.search(out), "stdout: results, no colour")
    # batch: the bar and the failures on stderr; red only on a terminal without NO_COLOR.
    scenes = path("scenes")
    os.mkdir(scenes)
    write_json(os.path.join(scenes, "good.json"), example_scene())
    write_json(os.path.join(scenes, "zbad.json"), {"solids": "none"})
    rc, tty, out = run_on_pty("batch", scenes, "-o", path("b1"), which="stderr", env=plain)
    check(rc == 3 and b"\x1b[31mfailed\x1b[0m" in tty and b"2/2" in tty and b"[" in tty, "batch bar on stderr, red")
    check(b"batch: 2 jobs" in out and b"\x1b[" not in out, "summary on stdout, plain")
    rc, tty, out = run_on_pty("batch", scenes, "-o", path("b2"), which="stderr", env=env_with(NO_COLOR="yes"))
    check(rc == 3 and b"failed" in tty and not ANSI_COLOUR.search(tty), "batch: NO_COLOR respected")
    p = run("batch", scenes, "-o", path("b3"), env=plain, expect=3)
    check(b"\x1b[" not in p.stderr + p.stdout and b"zbad.json) failed" in p.stderr, "batch in a pipe: plain")
    check(b"done" not in p.stdout, "progress lines never on stdout")


# --- tpps golden --junit ------------------------------------------------------------------------

def test_junit():
    gdir = path("golden")
    names = ("a", "b&<c>", "d")
    make_goldens(gdir, names)
    # A name that is not UTF-8 must not break the XML.
    raw = os.path.join(os.fsencode(gdir), b"e-\xff")
    shutil.copy(os.path.join(gdir, "a.json"), raw + b".json")
    run("golden", gdir, "--update", expect=0)
    shutil.copy(os.path.join(gdir, "d.png"), os.path.join(gdir, "a.png"))  # altered reference
    report = path("reports", "golden.xml")
    os.mkdir(path("reports"))
    open(report, "w").write("stale")
    p = run("golden", gdir, "--output-dir", path("o"), "--junit", report, expect=3)
    no_temporaries(path("reports"))
    text = open(report, "rb").read()
    print(text.decode(errors="replace"))
    root = ET.fromstring(text)  # well-formed, or this raises
    check(root.tag == "testsuites", f"root {root.tag}")
    suites = root.findall("testsuite")
    check(len(suites) == 1, "one testsuite")
    suite = suites[0]
    cases = suite.findall("testcase")
    check(len(cases) == 4 and suite.get("tests") == "4" and root.get("tests") == "4", "one testcase per golden")
    check(suite.get("failures") == "1" and suite.get("errors") == "0", "one failure")
    failing = [c for c in cases if c.find("failure") is not None]
    check(len(failing) == 1 and failing[0].get("name") == "a", f"the altered golden fails: {failing}")
    f = failing[0].find("failure")
    check(f.get("type") == "mismatch" and re.search(r"max error [0-9.e-]+, \d+ failing pixels", f.get("message")),
          f"failure message carries the diff numbers: {f.get('message')}")
    check("a.diff.png" in (f.text or ""), "the failure text names the diff image")
    by_name = {c.get("name"): c for c in cases}
    check("b&<c>" in by_name, f"escaped name round-trips: {list(by_name)}")
    check("e-\ufffd" in by_name, f"invalid UTF-8 replaced: {list(by_name)}")
    for c in cases:
        check(float(c.get("time")) >= 0 and c.get("classname") == "golden.golden", f"time/classname of {c.attrib}")
    check(float(suite.get("time")) >= sum(float(c.get("time")) for c in cases) - 0.01, "suite time")
    props = {q.get("name"): q.get("value") for q in suite.iter("property")}
    check(props.get("backend") and props.get("renderer"), f"properties {props}")
    # All passing: zero failures; a bad scene is an <error>.
    shutil.copy(os.path.join(path("o"), "a.actual.png"), os.path.join(gdir, "a.png"))
    run("golden", gdir, "--junit", report, expect=0)
    check(ET.parse(report).getroot().get("failures") == "0", "no failures after the fix")
    write_json(os.path.join(gdir, "zbad.json"), {"solids": []})
    run("golden", gdir, "--junit", report, expect=3)
    suite = ET.parse(report).getroot().find("testsuite")
    check(suite.get("errors") == "1" and suite.get("failures") == "0", "a bad scene is an error")
    err = [c for c in suite.findall("testcase") if c.find("error") is not None]
    check(err[0].get("name") == "zbad" and "solids" in err[0].find("error").get("message"), "named")
    # An unwritable report path is bad input (2), named.
    p = run("golden", gdir, "--junit", path("no-such-dir", "r.xml"), expect=2)
    check(b"r.xml" in p.stderr, "the report path is named")


TESTS = {name[5:]: fn for name, fn in globals().items() if name.startswith("test_")}

if __name__ == "__main__":
    if TEST not in TESTS:
        fail(f"unknown test {TEST}; known: {', '.join(sorted(TESTS))}")
    shutil.rmtree(WORK, ignore_errors=True)
    os.makedirs(WORK)
    TESTS[TEST]()
    print("PASS")
