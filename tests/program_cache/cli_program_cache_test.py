#!/usr/bin/env python3
"""The persistent program cache across processes, through the real `tpps render --stats`.

usage: cli_program_cache_test.py TPPS SOURCE_DIR WORK_DIR TEST_NAME
Each test works in its own fresh WORK_DIR/TEST_NAME with TPPS_CACHE_DIR pointed into it
(and Mesa's shader cache beside it). Standard library only. Checks correctness, not time.
"""
import json
import os
import shutil
import struct
import subprocess
import sys

TPPS, SOURCE, WORK, TEST = sys.argv[1:5]
WORK = os.path.join(WORK, TEST)
CACHE = os.path.join(WORK, "cache")
TETRAHEDRON = os.path.join(SOURCE, "examples", "tetrahedron.json")
CYLINDER = os.path.join(SOURCE, "examples", "cylinder-sector.json")


def fail(message):
    print("FAIL: " + message)
    sys.exit(1)


def check(cond, message):
    if not cond:
        fail(message)


def env_with(**extra):
    env = {k: v for k, v in os.environ.items()
           if not k.startswith("MESA_SHADER_CACHE") and not k.startswith("MESA_GLSL_CACHE")
           and k not in ("TPPS_CACHE_DIR", "TPPS_NO_DISK_CACHE")}
    env.update(extra)
    return env


def start(scene, out, **extra):
    return subprocess.Popen([TPPS, "render", scene, "-o", out, "--stats"], env=env_with(**extra),
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def finish(proc):
    out, err = proc.communicate(timeout=300)
    print(f"$ tpps render ... -> {proc.returncode}\n[stderr] {err.strip()}")
    check(proc.returncode == 0, "tpps render failed")
    lines = [l for l in err.splitlines() if l.startswith("{")]
    check(len(lines) == 1, "one --stats line on stderr")
    return json.loads(lines[0])


def render(scene, out, **extra):
    return finish(start(scene, out, **extra))


def entries():
    if not os.path.isdir(CACHE):
        return []
    return sorted(n for n in os.listdir(CACHE) if n.endswith(".tpps-program"))


def binary_format(entry):
    with open(os.path.join(CACHE, entry), "rb") as f:
        header = f.read(64)
    check(header[:8] == b"TPPSPROG", "entry starts with the magic")
    return struct.unpack_from("<I", header, 32)[0]


def same_file(a, b):
    with open(a, "rb") as fa, open(b, "rb") as fb:
        return fa.read() == fb.read()


def expect_compiled(stats, why):
    check(stats["program_source"] == "compiled", f"{why}: program_source compiled, got {stats['program_source']}")
    check(stats["validate_ms"] > 0, f"{why}: glslang validated the sources")


def expect_from_cache(stats, why):
    """From the cache: a binary ("disk") where the entry holds one, else a compile that
    skipped validation (a driver without program binary formats)."""
    names = entries()
    check(len(names) == 1, f"{why}: one entry in the cache, got {names}")
    want = "disk" if binary_format(names[0]) else "compiled"
    check(stats["program_source"] == want, f"{why}: program_source {want}, got {stats['program_source']}")
    check(stats["validate_ms"] == 0, f"{why}: validation skipped")
    check(not stats["cache_hit"], f"{why}: a new process has no program in memory")


def second_process(scene):
    a, b = os.path.join(WORK, "a.png"), os.path.join(WORK, "b.png")
    first = render(scene, a, TPPS_CACHE_DIR=CACHE)
    expect_compiled(first, "first process")
    check(first["context_ms"] > 0, "the first draw reports context creation")
    # command_ms is the command's own wall time: the context (the plan is made meanwhile),
    # then the frame's stages after the plan, and writing the file.
    check(first["command_ms"] >= first["total_ms"] - first["plan_ms"] + first["context_ms"],
          f"command_ms {first['command_ms']:.1f} holds the context and the frame after its plan")
    check(first["command_ms"] >= first["plan_ms"], "command_ms holds the plan")
    check(len(entries()) == 1, f"the first process stored one entry, got {entries()}")
    check(os.path.isdir(os.path.join(CACHE, "mesa", "mesa_shader_cache")),
          "Mesa's shader cache lives under TPPS_CACHE_DIR/mesa")
    second = render(scene, b, TPPS_CACHE_DIR=CACHE)
    expect_from_cache(second, "second process")
    check(same_file(a, b), "the second process writes the same PNG bytes")
    print(f"compile_ms: first {first['compile_ms']:.1f}, second {second['compile_ms']:.1f}")


def test_second_process():
    second_process(TETRAHEDRON)


def test_curved():
    second_process(CYLINDER)


def test_disabled():
    a, b = os.path.join(WORK, "a.png"), os.path.join(WORK, "b.png")
    xdg = os.path.join(WORK, "xdg")  # where Mesa's cache would go by default
    for out in (a, b):
        expect_compiled(render(TETRAHEDRON, out, TPPS_CACHE_DIR=CACHE, TPPS_NO_DISK_CACHE="1",
                               XDG_CACHE_HOME=xdg), "disabled")
    check(not os.path.exists(CACHE), "TPPS_NO_DISK_CACHE: no program cache")
    check(not os.path.exists(xdg), "TPPS_NO_DISK_CACHE: no Mesa shader cache either")
    check(same_file(a, b), "same PNG bytes")


def test_concurrent():
    # Two processes compile the same program at once and both store it.
    outs = [os.path.join(WORK, f"{i}.png") for i in range(3)]
    procs = [start(TETRAHEDRON, outs[i], TPPS_CACHE_DIR=CACHE) for i in range(2)]
    for p in procs:
        finish(p)
    names = os.listdir(CACHE)
    check(not [n for n in names if n.startswith(".tmp-")], f"no temporary files left: {names}")
    expect_from_cache(render(TETRAHEDRON, outs[2], TPPS_CACHE_DIR=CACHE), "after two writers")
    check(same_file(outs[0], outs[1]) and same_file(outs[0], outs[2]), "same PNG bytes")


def test_corrupt():
    a, b, c = (os.path.join(WORK, f"{n}.png") for n in "abc")
    render(TETRAHEDRON, a, TPPS_CACHE_DIR=CACHE)
    (name,) = entries()
    path = os.path.join(CACHE, name)
    size = os.path.getsize(path)
    os.truncate(path, size // 2 if size > 64 else 30)
    expect_compiled(render(TETRAHEDRON, b, TPPS_CACHE_DIR=CACHE), "truncated entry")
    check(os.path.getsize(path) == size, "the entry was rewritten whole")
    expect_from_cache(render(TETRAHEDRON, c, TPPS_CACHE_DIR=CACHE), "after the rewrite")
    check(same_file(a, b) and same_file(a, c), "same PNG bytes")


def test_batch_then_render():
    """`tpps batch` and `tpps render` make one frame the same way (the frame producer): an EXR
    batch stores the program that a later `tpps render` of the scene as EXR loads, and no
    second program is compiled. A batch planning other outputs (the old kOutAll) fails here."""
    scenes = os.path.join(WORK, "scenes")
    os.makedirs(scenes)
    shutil.copy(TETRAHEDRON, os.path.join(scenes, "tet.json"))
    out_dir = os.path.join(WORK, "out")
    proc = subprocess.run([TPPS, "batch", scenes, "-o", out_dir, "--format", "exr"], env=env_with(TPPS_CACHE_DIR=CACHE),
                          stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=300)
    print(f"$ tpps batch ... -> {proc.returncode}\n[stderr] {proc.stderr.strip()}")
    check(proc.returncode == 0, "tpps batch failed")
    check(os.path.isfile(os.path.join(out_dir, "tet.exr")), "the batch wrote tet.exr")
    check(len(entries()) == 1, f"the batch stored one program, got {entries()}")
    exr = os.path.join(WORK, "render.exr")
    expect_from_cache(render(TETRAHEDRON, exr, TPPS_CACHE_DIR=CACHE), "render after batch")
    check(len(entries()) == 1, f"render compiled no other program, got {entries()}")


if __name__ == "__main__":
    shutil.rmtree(WORK, ignore_errors=True)
    os.makedirs(WORK)
    globals()["test_" + TEST]()
    print("PASS " + TEST)
