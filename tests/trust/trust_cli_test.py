#!/usr/bin/env python3
"""End-to-end checks of issue 15 through the real CLI (stdlib + OpenImageIO's idiff).

usage: trust_cli_test.py TPPS SOURCE_DIR WORK_DIR TEST
  scale_sweep      one solid scaled by 1e-30 ... 1e14 renders the same image (idiff) with
                   auto, newton and march; beyond the coordinate limit it is refused (exit 2)
  refusals         solids that would render a plausible wrong picture are refused or routed
                   away from the wrong method, with a reason naming the field
  intersect_edges  segments wholly inside, a non-convex solid crossed twice under auto
"""
import json
import os
import subprocess
import sys

TPPS, SOURCE, WORK, TEST = sys.argv[1:5]
os.makedirs(WORK, exist_ok=True)
failures = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        failures.append(what)


def run(args, stdin=None):
    return subprocess.run([TPPS] + args, input=stdin, capture_output=True, text=True, timeout=240)


def example(name):
    with open(os.path.join(SOURCE, "examples", name + ".json")) as f:
        return json.load(f)


def scaled(scene, s, method):
    sc = json.loads(json.dumps(scene))
    for solid in sc["solids"]:
        solid["points"] = {k: [c * s for c in v] for k, v in solid["points"].items()}
    sc["image"] = {"width": 96, "height": 72, "format": "png", "background": [0.1, 0.1, 0.1, 1]}
    sc["camera"] = {}  # the default camera frames the solid at any scale
    sc["method"] = method
    return sc


def idiff(a, b):
    # Silhouette pixels may flip under float32 rounding of the (exactly scaled) scene.
    r = subprocess.run(["idiff", "-fail", "0.05", "-failpercent", "0.5", a, b], capture_output=True, text=True)
    return r.returncode == 0, (r.stdout + r.stderr).strip().splitlines()[-1:]


def scale_sweep():
    for name in ("tetrahedron", "cylinder-sector"):
        scene = example(name)
        for method in ("auto", "newton", "march"):
            ref = os.path.join(WORK, "%s-%s-1.png" % (name, method))
            r = run(["render", "-", "-o", ref], json.dumps(scaled(scene, 1.0, method)))
            check(r.returncode == 0, "%s %s renders at scale 1 (%s)" % (name, method, r.stderr.strip()))
            for s in (1e-30, 1e-20, 1e-15, 1e-12, 1e12, 1e14):
                out = os.path.join(WORK, "%s-%s-%g.png" % (name, method, s))
                r = run(["render", "-", "-o", out], json.dumps(scaled(scene, s, method)))
                same, why = (idiff(ref, out) if r.returncode == 0 else (False, [r.stderr.strip()]))
                check(same, "%s %s at scale %g renders the image of scale 1 %s" % (name, method, s, why))
    r = run(["render", "-", "-o", os.path.join(WORK, "huge.png")], json.dumps(scaled(example("tetrahedron"), 1e20, "auto")))
    check(r.returncode == 2 and "points" in r.stderr and "out of range" in r.stderr,
          "a solid beyond the coordinate limit is refused naming the point: " + r.stderr.strip())


UNIT = {"O": [0, 0, 0], "X": [1, 0, 0], "Y": [0, 1, 0], "Z": [0, 0, 1]}


def weights_solid(x, y="v", z="w"):
    return {"points": UNIT, "weights": {"X": x, "Y": y, "Z": z}}


def intersect(solid, segments, method):
    r = run(["intersect", "-"], json.dumps({"solid": solid, "segments": segments, "method": method}))
    return r.returncode, (json.loads(r.stdout) if r.returncode == 0 else r.stderr.strip())


def refusals():
    down = [[[0.5, 0.5, -1], [0.5, 0.5, 2]]]
    # Faces u=0 and u=1 both on the plane x = 0, nothing bounds x <= 1: planes must refuse.
    fold = weights_solid("4*u*(1-u)")
    rc, out = intersect(fold, down, "planes")
    check(rc == 2 and "do not bound" in out, "planes refuses a solid its face planes do not bound: %s" % out)
    rc, out = intersect(fold, down, "auto")
    check(rc == 0 and out["method"] != "planes", "auto does not clip the folded solid against planes")
    # A float32 overflow in a constant (0 * inf = NaN on the GPU): refused, naming the weight.
    rc, out = intersect(weights_solid("u+0*pow(2,200)"), down, "newton")
    check(rc == 2 and "weights.X" in out and "float32" in out, "a weight beyond float32 range is refused: %s" % out)
    # Terms that vanish on the regular sample grid (sin(8πu) at u = k/8): not a flat box.
    for x, z in (("u+1000*sin(8*pi*u)", "w"), ("u", "w*(1+u*(1-u)*sin(8*pi*u))")):
        rc, out = intersect(weights_solid(x, "v", z), [[[0.1, 0.5, -1], [0.1, 0.5, 2]]], "auto")
        check(rc == 0 and out["method"] != "planes", "auto sees the curved face of X=%s Z=%s (ran %s)" %
              (x, z, out["method"] if rc == 0 else out))
    rc, out = intersect(weights_solid("u", "v", "w*(1+u*(1-u)*sin(8*pi*u))"), [[[0.1, 0.5, -1], [0.1, 0.5, 2]]], "auto")
    top = 1 + 0.09 * 0.5877852522924731  # z of the top face at u = 0.1
    check(rc == 0 and abs(out["results"][0]["t_out"] - (top + 1) / 3) < 1e-5,
          "the bump's top face is where the weights put it (t_out %s)" % (out["results"][0].get("t_out") if rc == 0 else out))


def intersect_edges():
    tet = {"preset": "tetrahedron", "points": {"A": [0, 0, 0], "B": [3, 5, 0], "C": [8, 3, 0], "D": [4, 2, 7]}}
    cyl = example("cylinder-sector")["solids"][0]
    for solid, seg, name in ((tet, [[4, 3, 1], [4.5, 3, 1.5]], "tetrahedron"),
                             (cyl, [[0.5, 0.5, 1], [0.6, 0.7, 1.5]], "cylinder sector")):
        for method in ("auto", "newton", "planes", "march", "exact"):
            if method in ("planes", "exact") and solid is cyl:
                continue
            rc, out = intersect(solid, [seg], method)
            ok = rc == 0 and out["results"][0]["hit"] and out["results"][0]["t_in"] == 0 and out["results"][0]["t_out"] == 1
            check(ok, "a segment wholly inside the %s is [0, 1] with %s: %s" % (name, method, out if rc else out["results"][0]))
    # A half annulus crossed twice: auto must give both intervals (newton would join them).
    ann = {"points": UNIT, "weights": {"X": "(1+v)*cos(u*pi)", "Y": "(1+v)*sin(u*pi)", "Z": "w"}}
    rc, out = intersect(ann, [[[-3, 0.5, 0.5], [3, 0.5, 0.5]]], "auto")
    intervals = out["results"][0]["intervals"] if rc == 0 else []
    expected = [[(3 - 1.9364916731037085) / 6, (3 - 0.8660254037844386) / 6],
                [(3 + 0.8660254037844386) / 6, (3 + 1.9364916731037085) / 6]]
    check(len(intervals) == 2 and all(abs(a - b) < 1e-5 for i, e in zip(intervals, expected) for a, b in zip(i, e)),
          "auto gives both chords of a half annulus: %s" % intervals)


{"scale_sweep": scale_sweep, "refusals": refusals, "intersect_edges": intersect_edges}[TEST]()
if failures:
    print("%d check(s) failed" % len(failures))
    sys.exit(1)
