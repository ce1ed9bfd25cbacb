#!/usr/bin/env python3
"""Hostile input against the real `tpps` CLI (issue #17): each reproducer as a regression test.

usage: cli_hostile_test.py TPPS SOURCE_DIR WORK_DIR TEST_NAME
Each test works in its own fresh WORK_DIR/TEST_NAME. Standard library only; helpers shared
with cli_batch_test.py. Every tpps run is capped at 4 GiB of address space, so a regression
to unbounded reading fails fast instead of exhausting the machine.
"""
import json
import os
import resource
import shutil
import signal
import struct
import subprocess
import sys
import zlib

import cli_batch_test as base
from cli_batch_test import TPPS, check, example_scene, fail, png_info, write_json

WORK = base.WORK
DEEP = 50000


def run(*args, expect=None, stdin=None, fsize=None, shell=None):
    """Runs tpps (or `shell`, an sh -c script) and checks the exit code; never a signal."""
    def limits():
        resource.setrlimit(resource.RLIMIT_AS, (4 << 30, 4 << 30))
        if fsize is not None:  # EFBIG instead of SIGXFSZ: what a full disk looks like, even to root
            signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
            resource.setrlimit(resource.RLIMIT_FSIZE, (fsize, fsize))
    argv = ["sh", "-c", shell, TPPS, *args] if shell else [TPPS, *args]
    proc = subprocess.run(argv, capture_output=True, text=True, errors="replace", timeout=300, stdin=stdin,
                          preexec_fn=limits)
    print("$ " + (shell + " " if shell else "tpps ") + " ".join(args) + f"  -> {proc.returncode}")
    if proc.stdout.strip():
        print(proc.stdout.rstrip()[-3000:])
    if proc.stderr.strip():
        print("[stderr] " + proc.stderr.rstrip()[-3000:])
    check(proc.returncode >= 0, f"killed by signal {-proc.returncode}")
    if expect is not None:
        check(proc.returncode == expect, f"expected exit {expect}, got {proc.returncode}")
    return proc


def path(*parts):
    return os.path.join(WORK, *parts)


def jobs_by_source(out):
    return {os.path.basename(j["source"]): j for j in base.report(out)["jobs"]}


def precious():
    return open(path("victim"), "rb").read() == b"precious"


def no_temporaries(directory):
    left = [f for f in os.listdir(directory) if ".tmp." in f]
    check(not left, f"temporaries left in {directory}: {left}")


def deep_scene():
    return '{"solids": ' + "[" * DEEP + "]" * DEEP + "}"


# --- batch: one bad job never takes the others down ---------------------------------------

def test_batch_deep_nesting():
    scenes = path("scenes")
    os.mkdir(scenes)
    write_json(os.path.join(scenes, "a-good.json"), example_scene())
    open(os.path.join(scenes, "b-deep.json"), "w").write(deep_scene())
    write_json(os.path.join(scenes, "c-good.json"), example_scene(camera={"orbit": {"theta": 1.0}}))
    out = path("out")
    run("batch", scenes, "-o", out, expect=3)  # 3: some job failed
    png_info(os.path.join(out, "a-good.png"))
    png_info(os.path.join(out, "c-good.png"))
    jobs = jobs_by_source(out)
    check(jobs["b-deep.json"]["status"] == "failed", f"deep job: {jobs['b-deep.json']}")
    check(jobs["b-deep.json"]["error"]["kind"] != "internal", "deep nesting is bad input, not an internal error")
    check(jobs["a-good.json"]["status"] == "ok" and jobs["c-good.json"]["status"] == "ok", "good jobs rendered")
    # The same inline in a JSONL line.
    lines = path("jobs.jsonl")
    with open(lines, "w") as f:
        f.write(json.dumps({"scene": example_scene(), "output": "first"}) + "\n")
        f.write('{"scene": ' + deep_scene() + ', "output": "deep"}\n')
        f.write(json.dumps({"scene": example_scene(), "output": "last"}) + "\n")
    out = path("out-jsonl")
    run("batch", lines, "-o", out, expect=3)
    r = base.report(out)
    check([j["status"] for j in r["jobs"]] == ["ok", "failed", "ok"], f"statuses {r['jobs']}")


def test_batch_unreadable_scenes():
    os.mkdir(path("subdir"))
    write_json(path("good.json"), example_scene())
    lines = path("jobs.jsonl")
    with open(lines, "w") as f:
        for scene in ("/dev/zero", "subdir", "good.json"):
            f.write(json.dumps({"scene": scene}) + "\n")
        f.write('{"scene": "' + "x" * (64 << 20) + '"}\n')  # a line over the 64 MiB cap
        f.write(json.dumps({"scene": example_scene(), "output": "after-long-line"}) + "\n")
    out = path("out")
    run("batch", lines, "-o", out, expect=3)
    r = base.report(out)
    jobs = r["jobs"]
    check([j["status"] for j in jobs] == ["failed", "failed", "ok", "failed", "ok"], f"statuses {jobs}")
    check("character device" in jobs[0]["error"]["message"], f"/dev/zero: {jobs[0]['error']}")
    check("directory" in jobs[1]["error"]["message"], f"subdir: {jobs[1]['error']}")
    check("64 MiB" in jobs[3]["error"]["message"], f"long line: {jobs[3]['error']}")
    check(all(j["error"]["kind"] == "bad_input" for j in jobs if j["status"] == "failed"), "bad input kinds")
    png_info(os.path.join(out, "good.png"))
    png_info(os.path.join(out, "after-long-line.png"))
    # A directory of scenes: a *.json that is a directory or a FIFO is one failed job.
    scenes = path("scenes")
    os.mkdir(scenes)
    write_json(os.path.join(scenes, "a.json"), example_scene())
    os.mkdir(os.path.join(scenes, "b.json"))
    os.mkfifo(os.path.join(scenes, "c.json"))
    out = path("out-dir")
    run("batch", scenes, "-o", out, expect=3)
    jobs = jobs_by_source(out)
    check(jobs["a.json"]["status"] == "ok", "good scene rendered")
    check("directory" in jobs["b.json"]["error"]["message"] and "FIFO" in jobs["c.json"]["error"]["message"],
          f"{jobs}")
    # The JSONL input itself must be a regular file.
    p = run("batch", "/dev/zero", "-o", path("out-zero"), expect=2)
    check("character device" in p.stderr, "names the problem")


def test_batch_invalid_utf8():
    scenes = path("scenes")
    os.mkdir(scenes)
    write_json(os.path.join(scenes, "a.json"), example_scene())
    open(os.path.join(os.fsencode(scenes), b"b-\xff.json"), "wb").write(b"{")  # file name not UTF-8
    open(os.path.join(scenes, "c.json"), "wb").write(b"\xff\xfe")
    out = path("out")
    p = run("batch", scenes, "-o", out, expect=3)
    check("internal error" not in p.stderr, "no internal error")
    r = base.report(out)  # before the fix: no report (the JSON dump threw on the byte)
    check([j["status"] for j in r["jobs"]] == ["ok", "failed", "failed"], f"statuses {r['jobs']}")


# --- render / intersect: inputs ------------------------------------------------------------

def test_inputs():
    os.mkdir(path("subdir"))
    for cmd in (["render", "SCENE", "-o", path("x.png")], ["intersect", "SCENE"]):
        for scene, problem in (("/dev/zero", "character device"), (path("subdir"), "directory")):
            args = [scene if a == "SCENE" else a for a in cmd]
            p = run(*args, expect=2)
            check(problem in p.stderr and "not a regular file" in p.stderr, f"{problem} named")
    fifo = path("fifo.json")
    os.mkfifo(fifo)
    p = run("render", fifo, "-o", path("x.png"), expect=2)  # would block forever on open
    check("FIFO" in p.stderr, "FIFO named")
    big = path("big.json")
    with open(big, "wb") as f:
        f.truncate((64 << 20) + 1)  # sparse: refused by its size, before reading
    p = run("render", big, "-o", path("x.png"), expect=2)
    check("larger than the limit of 64.0 MiB" in p.stderr, "size cap named")
    with open("/dev/zero", "rb") as zero:
        p = run("render", "-", "-o", path("x.png"), stdin=zero, expect=2)
    check("stdin" in p.stderr and "limit" in p.stderr, "stdin cap named")
    check(not os.path.exists(path("x.png")), "no output")
    scene = path("link.json")  # reading through a symlink is fine
    write_json(path("real.json"), example_scene())
    os.symlink("real.json", scene)
    run("render", scene, "-o", path("x.png"), expect=0)
    png_info(path("x.png"))


# --- compare / golden: image headers -------------------------------------------------------

def huge_png(file, width=50000, height=50000):
    """A valid PNG header (RGBA, correct CRCs) that claims width x height; almost no data."""
    def chunk(kind, body):
        return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body) & 0xFFFFFFFF)
    ihdr = struct.pack(">IIBBBBB", width, height, 8, 6, 0, 0, 0)
    data = zlib.compress(b"\0" * (1 + 4 * width) * 16)
    with open(file, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", data) + chunk(b"IEND", b""))


def huge_exr(file, width=50000, height=50000):
    """A scan-line EXR header (RGBA float, zip) that claims width x height, no pixel data."""
    def attr(name, kind, value):
        return name.encode() + b"\0" + kind.encode() + b"\0" + struct.pack("<i", len(value)) + value
    channels = b"".join(c.encode() + b"\0" + struct.pack("<iB3xii", 2, 0, 1, 1) for c in "ABGR") + b"\0"
    window = struct.pack("<4i", 0, 0, width - 1, height - 1)
    header = (b"\x76\x2f\x31\x01" + struct.pack("<i", 2) + attr("channels", "chlist", channels) +
              attr("compression", "compression", b"\x03") + attr("dataWindow", "box2i", window) +
              attr("displayWindow", "box2i", window) + attr("lineOrder", "lineOrder", b"\0") +
              attr("pixelAspectRatio", "float", struct.pack("<f", 1)) +
              attr("screenWindowCenter", "v2f", struct.pack("<2f", 0, 0)) +
              attr("screenWindowWidth", "float", struct.pack("<f", 1)) + b"\0")
    with open(file, "wb") as f:
        f.write(header + b"\0" * (8 * ((height + 15) // 16)))


def test_huge_images():
    png, exr, good = path("huge.png"), path("huge.exr"), path("good.png")
    huge_png(png)
    huge_exr(exr)
    write_json(good + ".json", example_scene())
    run("render", good + ".json", "-o", good, expect=0)
    for bad in (png, exr):
        for a, b in ((bad, good), (good, bad), (bad, bad)):  # the last one crashed (SIGSEGV)
            p = run("compare", a, b, expect=2)
            check("50000x50000 pixels x 4 channels" in p.stderr and "more than the limit" in p.stderr,
                  "the claimed size is named")
    p = run("compare", good, "/dev/zero", expect=2)
    check("not a regular file" in p.stderr, "a device is refused")
    # golden: a hostile reference is one failing case; the others still run.
    gdir = path("golden")
    os.mkdir(gdir)
    write_json(os.path.join(gdir, "a.json"), example_scene())
    write_json(os.path.join(gdir, "b.json"), example_scene())
    run("golden", gdir, "--update", expect=0)
    huge_png(os.path.join(gdir, "a.png"))
    p = run("golden", gdir, "--output-dir", path("golden-out"), expect=3)
    check("FAIL a: " in p.stdout and "50000x50000" in p.stdout and "PASS b" in p.stdout, "golden names it")


# --- outputs: symlinks, special files ------------------------------------------------------

def test_output_symlinks():
    write_json(path("s.json"), example_scene())
    open(path("victim"), "w").write("precious")
    # The old temporary name OUT.tmp.<pid> planted as a symlink ($$ is tpps's pid after exec).
    plant = 'ln -s "$1" "$2.tmp.$$" && shift 2 && exec "$0" "$@"'
    run(path("victim"), path("out.png"), "render", path("s.json"), "-o", path("out.png"), shell=plant, expect=0)
    check(precious(), "symlink target untouched")
    check(not os.path.islink(path("out.png")), "OUT is not a symlink")
    png_info(path("out.png"))
    # A dangling one: following it would create its target.
    run(path("created"), path("out2.png"), "render", path("s.json"), "-o", path("out2.png"), shell=plant, expect=0)
    check(not os.path.lexists(path("created")), "dangling symlink not followed")
    png_info(path("out2.png"))
    # OUT itself a symlink: replaced by the file, its target untouched.
    os.symlink("victim", path("out3.png"))
    run("render", path("s.json"), "-o", path("out3.png"), expect=0)
    check(precious() and not os.path.islink(path("out3.png")), "OUT link replaced")
    # OUT a FIFO (or, as root, /dev/full): refused, left alone.
    os.mkfifo(path("fifo.png"))
    p = run("render", path("s.json"), "-o", path("fifo.png"), expect=2)
    check("not a regular file" in p.stderr, "named")
    check(os.path.exists(path("fifo.png")) and not os.path.isfile(path("fifo.png")), "FIFO untouched")
    # compare --diff goes through the same writer.
    other = path("other.png")
    write_json(other + ".json", example_scene(camera={"orbit": {"theta": 1.0}}))
    run("render", other + ".json", "-o", other, expect=0)
    run(path("victim"), path("diff.png"), "compare", path("out.png"), other, "--diff", path("diff.png"), shell=plant,
        expect=3)
    check(precious() and png_info(path("diff.png")) == (64, 48), "diff written safely")


# --- outputs: I/O errors are failures (exit 1), not bad input ------------------------------

def test_io_errors():
    write_json(path("s.json"), example_scene())
    open(path("out.png"), "w").write("old")
    p = run("render", path("s.json"), "-o", path("out.png"), fsize=100, expect=1)
    check(f"cannot write '{path('out.png')}': File too large" in p.stderr, "names the file and the reason")
    check(open(path("out.png")).read() == "old", "OUT untouched")
    no_temporaries(WORK)
    p = run("render", path("s.json"), "-o", path("s.json", "x.png"), expect=2)  # a path under a file
    check("Not a directory" in p.stderr, "ENOTDIR named")
    # batch: a stale report never survives, even when the new one cannot be written.
    out = path("out")
    os.mkdir(out)
    open(os.path.join(out, "batch-report.json"), "w").write('{"stale": true}')
    p = run("batch", "--turntable", "2", path("s.json"), "-o", out, fsize=100, expect=1)
    check("batch-report.json" in p.stderr and "File too large" in p.stderr, "report failure named")
    check(not os.path.exists(os.path.join(out, "batch-report.json")), "stale report removed")
    no_temporaries(out)
    # Some outputs fit, one does not: it fails alone, as an I/O error, and the report is written.
    small, large = example_scene(width=8, height=6), example_scene(width=400, height=300)
    lines = path("jobs.jsonl")
    with open(lines, "w") as f:
        for name, scene in (("small", small), ("large", large), ("small2", small)):
            f.write(json.dumps({"scene": scene, "output": name}) + "\n")
    out = path("out-mixed")
    run("batch", lines, "-o", out, fsize=3500, expect=1)  # 1: a job failed for an I/O error
    jobs = base.report(out)["jobs"]
    check([j["status"] for j in jobs] == ["ok", "failed", "ok"], f"statuses {jobs}")
    check(jobs[1]["error"]["kind"] == "io_error" and "File too large" in jobs[1]["error"]["message"], f"{jobs[1]}")
    check(not os.path.exists(os.path.join(out, "large.png")), "no partial output")
    no_temporaries(out)
    read_only_and_full()


def read_only_and_full():
    """EROFS and ENOSPC on a real tmpfs in a private mount namespace, where one can be made."""
    probe = subprocess.run(["unshare", "-rm", "sh", "-c", "mount -t tmpfs -o size=4k tmpfs \"$0\"", WORK],
                           capture_output=True)
    if probe.returncode != 0:
        print("skipped: read-only and full file systems (no unshare -rm with tmpfs here)")
        return
    # A 1200x900 render is well over the 4 kB the file system holds (flat-shaded faces compress well).
    for options, reason in (("ro", "Read-only file system"), ("size=4k", "No space left on device")):
        mnt = path("mnt-" + options.replace("=", ""))
        os.mkdir(mnt)
        script = f'mount -t tmpfs -o {options} tmpfs "{mnt}" && exec "$0" "$@"'
        p = run("render", path("s.json"), "-o", os.path.join(mnt, "x.png"), "--width", "1200", "--height", "900",
                shell="exec unshare -rm sh -c '" +
                script.replace("'", "'\\''") + "' \"$0\" \"$@\"", expect=1)
        check(reason in p.stderr and "x.png" in p.stderr, f"{reason} named")


TESTS = {name[5:]: fn for name, fn in globals().items() if name.startswith("test_")}

if __name__ == "__main__":
    if base.TEST not in TESTS:
        fail(f"unknown test {base.TEST}; known: {', '.join(sorted(TESTS))}")
    shutil.rmtree(WORK, ignore_errors=True)
    os.makedirs(WORK)
    TESTS[base.TEST]()
    print("PASS")
