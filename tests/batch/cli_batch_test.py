#!/usr/bin/env python3
"""End-to-end tests of `tpps batch`, `tpps compare` and `tpps golden` through the real binary.

usage: cli_batch_test.py TPPS SOURCE_DIR WORK_DIR TEST_NAME
Each test works in its own fresh WORK_DIR/TEST_NAME. Standard library only.
"""
import json
import os
import shutil
import signal
import struct
import subprocess
import sys
import time
import zlib

TPPS, SOURCE, WORK, TEST = sys.argv[1:5]
WORK = os.path.join(WORK, TEST)
EXAMPLE = os.path.join(SOURCE, "examples", "tetrahedron.json")


def fail(message):
    print("FAIL: " + message)
    sys.exit(1)


def check(cond, message):
    if not cond:
        fail(message)


def tpps(*args, expect=None):
    proc = subprocess.run([TPPS, *args], capture_output=True, text=True, timeout=300)
    print("$ tpps " + " ".join(args) + f"  -> {proc.returncode}")
    if proc.stdout.strip():
        print(proc.stdout.rstrip())
    if proc.stderr.strip():
        print("[stderr] " + proc.stderr.rstrip())
    if expect is not None:
        check(proc.returncode == expect, f"expected exit {expect}, got {proc.returncode}")
    return proc


def png_info(path):
    """Validates a PNG completely (chunk CRCs, IEND last, inflated size) and returns (w, h)."""
    data = open(path, "rb").read()
    check(data[:8] == b"\x89PNG\r\n\x1a\n", f"{path}: not a PNG signature")
    pos, idat, width, height, color_type, seen_end = 8, b"", 0, 0, 0, False
    while pos < len(data):
        check(pos + 8 <= len(data), f"{path}: truncated chunk header")
        (length,) = struct.unpack(">I", data[pos:pos + 4])
        kind = data[pos + 4:pos + 8]
        body = data[pos + 8:pos + 8 + length]
        check(len(body) == length and pos + 12 + length <= len(data), f"{path}: truncated chunk")
        (crc,) = struct.unpack(">I", data[pos + 8 + length:pos + 12 + length])
        check(zlib.crc32(kind + body) & 0xFFFFFFFF == crc, f"{path}: bad CRC in {kind!r}")
        if kind == b"IHDR":
            width, height, depth, color_type = struct.unpack(">IIBB", body[:10])
            check(depth == 8, f"{path}: expected 8-bit")
        elif kind == b"IDAT":
            idat += body
        elif kind == b"IEND":
            seen_end = True
            check(pos + 12 + length == len(data), f"{path}: bytes after IEND")
        pos += 12 + length
    check(seen_end, f"{path}: no IEND (truncated)")
    channels = {6: 4, 2: 3, 0: 1, 4: 2}[color_type]
    check(len(zlib.decompress(idat)) == height * (1 + width * channels), f"{path}: wrong pixel data size")
    return width, height


def exr_ok(path):
    data = open(path, "rb").read()
    check(data[:4] == b"\x76\x2f\x31\x01", f"{path}: not an EXR")


def report(out_dir, name="batch-report.json"):
    return json.load(open(os.path.join(out_dir, name)))


def write_json(path, value):
    with open(path, "w") as f:
        json.dump(value, f)


def example_scene(width=64, height=48, **changes):
    scene = json.load(open(EXAMPLE))
    scene["image"]["width"], scene["image"]["height"] = width, height
    scene.update(changes)
    return scene


# --- batch -------------------------------------------------------------------------------

def test_turntable():
    out = os.path.join(WORK, "spin")
    tpps("batch", "--turntable", "8", EXAMPLE, "-o", out, "--width", "64", "--height", "48", expect=0)
    pngs = sorted(f for f in os.listdir(out) if f.endswith(".png"))
    check(len(pngs) == 8, f"expected 8 frames, got {pngs}")
    sizes = {png_info(os.path.join(out, f)) for f in pngs}
    check(sizes == {(64, 48)}, f"sizes {sizes}")
    check(len({open(os.path.join(out, f), "rb").read() for f in pngs}) == 8, "frames should differ")
    r = report(out)
    s = r["summary"]
    check(s["rendered"] == 8 and s["failed"] == 0, f"summary {s}")
    check(s["programs_compiled"] == 1, f"a turntable compiles once, got {s['programs_compiled']}")
    misses = [j for j in r["jobs"] if not j["cache_hit"]]
    check(len(misses) == 1 and misses[0]["index"] == 0, "only frame 0 compiles")
    check(all(j["timings_ms"]["compile"] == 0 for j in r["jobs"][1:]), "later frames: compile_ms 0")
    # A re-run skips everything; --force renders again.
    p = tpps("batch", "--turntable", "8", EXAMPLE, "-o", out, "--width", "64", "--height", "48", expect=0)
    check(report(out)["summary"]["skipped"] == 8, "re-run skips complete frames")
    check("8 skipped" in p.stdout, "summary line names the skipped frames")
    tpps("batch", "--turntable", "8", EXAMPLE, "-o", out, "--width", "64", "--height", "48", "--force", "-q",
         expect=0)
    check(report(out)["summary"]["rendered"] == 8, "--force re-renders")
    # A different size is a different request: nothing is skipped.
    tpps("batch", "--turntable", "8", EXAMPLE, "-o", out, "--width", "48", "--height", "48", "-q", expect=0)
    check(report(out)["summary"]["rendered"] == 8, "changed request re-renders")


def test_broken_dir():
    scenes = os.path.join(WORK, "scenes")
    os.mkdir(scenes)
    write_json(os.path.join(scenes, "a-good.json"), example_scene())
    bad = example_scene()
    bad["solids"][0]["points"]["B"] = [3, 5]
    write_json(os.path.join(scenes, "b-bad.json"), bad)
    write_json(os.path.join(scenes, "c-good.json"), example_scene(camera={"orbit": {"theta": 1.0}}))
    with open(os.path.join(scenes, "d-syntax.json"), "w") as f:
        f.write('{"solids": [')
    out = os.path.join(WORK, "out")
    p = tpps("batch", scenes, "-o", out, expect=3)
    check("b-bad.json" in p.stderr and "solids[0].points.B" in p.stderr, "stderr names the bad job and field")
    for good in ("a-good.png", "c-good.png"):
        png_info(os.path.join(out, good))
    check(not os.path.exists(os.path.join(out, "b-bad.png")), "no output for the bad scene")
    r = report(out)
    by_source = {os.path.basename(j["source"]): j for j in r["jobs"]}
    check(by_source["b-bad.json"]["status"] == "failed", "bad job failed")
    check(by_source["b-bad.json"]["error"]["path"] == "solids[0].points.B", f"field: {by_source['b-bad.json']}")
    check(by_source["d-syntax.json"]["status"] == "failed", "syntax error job failed")
    check(by_source["a-good.json"]["status"] == "ok" and by_source["c-good.json"]["status"] == "ok", "good ones ok")
    check(r["summary"]["failed"] == 2 and r["summary"]["rendered"] == 2, f"summary {r['summary']}")


def test_jsonl_names_shards():
    jobs = os.path.join(WORK, "jobs.jsonl")
    scene_file = os.path.join(WORK, "scene.json")
    write_json(scene_file, example_scene())
    lines = [
        {"scene": example_scene(), "output": "../../escape"},
        {"scene": example_scene(), "output": "/abs/path/deep.exr"},
        {"scene": "scene.json", "output": "from-file"},
        {"scene": example_scene(), "output": "from-file"},  # collides with the previous one
        {"scene": "missing.json"},
    ]
    with open(jobs, "w") as f:
        f.write("\n".join(json.dumps(line) for line in lines) + "\n\n")
    out = os.path.join(WORK, "out")
    tpps("batch", jobs, "-o", out, "--shard", "0/2", expect=3)  # jobs 0, 2, 4 (4 fails)
    tpps("batch", jobs, "-o", out, "--shard", "1/2", expect=3)  # jobs 1, 3 (3 collides)
    files = sorted(f for f in os.listdir(out) if not f.startswith("."))
    check(files == ["abs_path_deep.exr", "batch-report.shard-0-of-2.json", "batch-report.shard-1-of-2.json",
                    "escape.png", "from-file.png"], f"outputs {files}")
    check(not os.path.exists(os.path.join(WORK, "escape.png")), "nothing outside -o")
    exr_ok(os.path.join(out, "abs_path_deep.exr"))
    r0, r1 = report(out, "batch-report.shard-0-of-2.json"), report(out, "batch-report.shard-1-of-2.json")
    check([j["index"] for j in r0["jobs"]] == [0, 2, 4] and [j["index"] for j in r1["jobs"]] == [1, 3], "shards")
    check(r1["jobs"][1]["error"]["path"] == "output", f"collision reported: {r1['jobs'][1]}")
    check(r0["jobs"][2]["error"]["path"] == "scene", f"missing scene reported: {r0['jobs'][2]}")


def test_kill_resume():
    out = os.path.join(WORK, "spin")
    args = [TPPS, "batch", "--turntable", "60", EXAMPLE, "-o", out, "--width", "160", "--height", "120", "-q"]
    proc = subprocess.Popen(args)
    deadline = time.time() + 120
    while time.time() < deadline:
        done = [f for f in os.listdir(out) if f.endswith(".png")] if os.path.isdir(out) else []
        if len(done) >= 5:
            break
        time.sleep(0.005)
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    check(proc.returncode == -signal.SIGKILL, f"batch should have been killed mid-way (rc {proc.returncode})")
    complete = [f for f in os.listdir(out) if f.endswith(".png")]
    print(f"killed with {len(complete)} of 60 frames written")
    check(5 <= len(complete) < 60, "killed mid-way")
    for f in complete:  # every file under its final name is whole
        png_info(os.path.join(out, f))
    manifest = json.load(open(os.path.join(out, ".tpps-manifest.json")))["entries"]
    recorded = {name: os.stat(os.path.join(out, name)).st_mtime_ns for name in manifest}
    tpps("batch", "--turntable", "60", EXAMPLE, "-o", out, "--width", "160", "--height", "120", "-q", expect=0)
    pngs = sorted(f for f in os.listdir(out) if f.endswith(".png"))
    check(len(pngs) == 60, f"{len(pngs)} frames after resume")
    for f in pngs:
        check(png_info(os.path.join(out, f)) == (160, 120), f"{f} size")
    check(not [f for f in os.listdir(out) if ".tmp." in f], "no temporary files left")
    s = report(out)["summary"]
    check(s["skipped"] >= len(recorded) and s["skipped"] + s["rendered"] == 60 and s["failed"] == 0, f"{s}")
    for name, mtime in recorded.items():
        check(os.stat(os.path.join(out, name)).st_mtime_ns == mtime, f"{name} was re-rendered")
    # A truncated output is detected by the manifest and re-rendered.
    victim = os.path.join(out, pngs[0])
    data = open(victim, "rb").read()
    open(victim, "wb").write(data[: len(data) // 2])
    tpps("batch", "--turntable", "60", EXAMPLE, "-o", out, "--width", "160", "--height", "120", "-q", expect=0)
    check(report(out)["summary"]["rendered"] == 1, "only the truncated frame is re-rendered")
    png_info(victim)


# --- compare -----------------------------------------------------------------------------

def render(scene, path):
    scene_path = path + ".json"
    write_json(scene_path, scene)
    tpps("render", scene_path, "-o", path, expect=0)


def test_compare():
    a, a2 = os.path.join(WORK, "a.png"), os.path.join(WORK, "a2.png")
    near, small = os.path.join(WORK, "near.png"), os.path.join(WORK, "small.png")
    render(example_scene(), a)
    render(example_scene(), a2)
    slightly = example_scene()
    slightly["solids"][0]["color"] = [0.91, 0.55, 0.25]
    render(slightly, near)
    render(example_scene(width=32, height=24), small)
    tpps("compare", a, a2, expect=0)
    p = tpps("compare", a, near, "--json", "--diff", os.path.join(WORK, "diff.png"), expect=3)
    j = json.loads(p.stdout)
    check(not j["pass"] and j["failing_pixels"] > 0 and 0 < j["max_error"] < 0.05, f"near: {j}")
    check(j["psnr"] > 30, "slightly different: high PSNR")
    check(png_info(os.path.join(WORK, "diff.png")) == (64, 48), "diff image written")
    tpps("compare", a, near, "--fail", "0.02", expect=0)
    tpps("compare", a, near, "--failpercent", "100", "--hardfail", "0.001", expect=3)
    p = tpps("compare", a, small, expect=2)
    check("64x48 vs 32x24" in p.stderr, "size mismatch is named")
    tpps("compare", a, os.path.join(WORK, "missing.png"), expect=2)
    # EXR: every channel, Z = +inf on misses on both sides compares equal.
    e1, e2, e3 = (os.path.join(WORK, n) for n in ("e1.exr", "e2.exr", "e3.exr"))
    render(example_scene(), e1)
    render(example_scene(), e2)
    render(example_scene(camera={"orbit": {"theta": 2.1, "phi": 1.2, "radius": 13}}), e3)
    p = tpps("compare", e1, e2, "--json", expect=0)
    j = json.loads(p.stdout)
    check("Z" in j["channels"] and j["max_error"] == 0, "EXR identical incl. Z")
    p = tpps("compare", e1, e3, "--json", "--failpercent", "100", expect=0)  # counted as failing pixels
    j = json.loads(p.stdout)
    check(j["failing_pixels"] >= j["nonfinite_mismatches"] > 0, "inf vs finite: failing pixels")
    p = tpps("compare", e1, e3, "--json", "--failpercent", "100", "--hardfail", "1e9", expect=3)
    j = json.loads(p.stdout)
    check(j["channels"]["Z"]["nonfinite_mismatches"] > 0 and j["channels"]["Z"]["max_error"] is None,
          f"inf vs finite Z fails: {j['channels']['Z']}")
    check(j["hardfail"], "inf vs finite exceeds any hardfail")


# --- golden ------------------------------------------------------------------------------

def test_golden():
    gdir, out = os.path.join(WORK, "golden"), os.path.join(WORK, "golden-out")
    os.mkdir(gdir)
    write_json(os.path.join(gdir, "tet.json"), example_scene())
    scene = example_scene(camera={"orbit": {"theta": 1.0, "phi": 1.2, "radius": 12}})
    scene["golden"] = {"fail": 0.05, "failpercent": 1.0}
    write_json(os.path.join(gdir, "spun.json"), scene)
    p = tpps("golden", gdir, "--output-dir", out, expect=3)  # missing references: written, failing
    check(p.stdout.count("no reference") == 2, "missing references reported")
    png_info(os.path.join(gdir, "tet.png"))
    tpps("golden", gdir, "--output-dir", out, expect=0)
    # Break one reference: the other scene's image.
    shutil.copy(os.path.join(gdir, "spun.png"), os.path.join(gdir, "tet.png"))
    p = tpps("golden", gdir, "--output-dir", out, expect=3)
    check("FAIL tet" in p.stdout and "PASS spun" in p.stdout, "only tet fails")
    check(png_info(os.path.join(out, "tet.diff.png")) == (64, 48), "diff written")
    png_info(os.path.join(out, "tet.actual.png"))
    check(not os.path.exists(os.path.join(gdir, "tet.diff.png")), "--output-dir keeps the scene dir clean")
    tpps("golden", gdir, "--update", expect=0)
    tpps("golden", gdir, "--output-dir", out, expect=0)
    check(not os.path.exists(os.path.join(out, "tet.diff.png")), "stale diff removed on pass")
    # Without --output-dir, failures are written beside the scene.
    shutil.copy(os.path.join(gdir, "spun.png"), os.path.join(gdir, "tet.png"))
    tpps("golden", gdir, expect=3)
    png_info(os.path.join(gdir, "tet.diff.png"))
    bad = example_scene()
    bad["golden"] = {"fial": 1}
    write_json(os.path.join(gdir, "typo.json"), bad)
    p = tpps("golden", gdir, "--update", expect=3)
    check("golden.fial" in p.stdout, "bad threshold key named")
    tpps("golden", os.path.join(WORK, "nowhere"), expect=2)


TESTS = {name[5:]: fn for name, fn in globals().items() if name.startswith("test_")}

if __name__ == "__main__":
    if TEST not in TESTS:
        fail(f"unknown test {TEST}; known: {', '.join(sorted(TESTS))}")
    shutil.rmtree(WORK, ignore_errors=True)
    os.makedirs(WORK)
    TESTS[TEST]()
    print("PASS")
