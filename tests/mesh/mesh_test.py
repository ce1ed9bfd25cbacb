"""tpps mesh: watertight, outward, no zero-area triangles, volumes against exact values,
all four formats read back independently, adaptive resolution vs a uniform grid, bad input.
Usage: mesh_test.py TPPS SOURCE_DIR"""
import json
import math
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from mesh_io import check_closed, read_mesh  # noqa: E402

TPPS, SRC = sys.argv[1], sys.argv[2]
TMP = tempfile.mkdtemp(prefix="tpps-mesh-")


def run_mesh(scene, fmt="stl", extra=()):
    path = os.path.join(TMP, "scene.json")
    with open(path, "w") as f:
        json.dump(scene, f)
    out = os.path.join(TMP, "out." + fmt)
    r = subprocess.run([TPPS, "mesh", path, "-o", out, "--stats", *extra], capture_output=True, text=True)
    assert r.returncode == 0, f"tpps mesh failed ({r.returncode}): {r.stderr}"
    with open(out, "rb") as f:
        return read_mesh(f.read(), fmt)


def sub(a, b):
    return [a[i] - b[i] for i in range(3)]


def det(a, b, c):
    return (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
            a[2] * (b[0] * c[1] - b[1] * c[0]))


A, B, C, D = [0.3, -0.2, 0.1], [3, 5, 0.5], [8, 3, -0.4], [4, 2, 7]
d = abs(det(sub(B, A), sub(C, A), sub(D, A)))
exact = {"tetrahedron": d / 6, "prism": d / 2, "pyramid": d / 3, "parallelepiped": d}
for preset, volume in exact.items():
    for flip in (False, True):  # swapped points: a left-handed parametrization must still face out
        pts = {"A": A, "B": C, "C": B, "D": D} if flip else {"A": A, "B": B, "C": C, "D": D}
        for fmt in ("stl", "obj", "ply", "glb"):
            verts, tris = run_mesh({"solids": [{"preset": preset, "points": pts}]}, fmt)
            vol, _ = check_closed(verts, tris, f"{preset}/{fmt}")
            tol = 1e-6 if fmt in ("stl", "glb") else 1e-12  # STL and glTF store float32
            assert abs(vol - volume) <= tol * volume, f"{preset}/{fmt}: volume {vol} != {volume}"
            faces = {"tetrahedron": 4, "prism": 5, "pyramid": 5, "parallelepiped": 6}[preset]
            assert len(tris) <= 2 * faces, f"{preset}: {len(tris)} triangles for {faces} flat faces"
    print(f"ok {preset}: volume {volume:.6g}, {len(tris)} triangles")


def example(name):
    with open(os.path.join(SRC, "examples", name)) as f:
        return json.load(f)


# Curved examples: exact volumes (closed forms of these parametrizations).
curved = {"cylinder-sector.json": 3 * math.pi, "sphere-sector.json": 4 * math.pi / 3,
          "annulus-sector.json": 3 * math.pi / 4, "twisted-prism.json": 12.0}
for name, volume in curved.items():
    verts, tris = run_mesh(example(name), "ply")
    vol, area = check_closed(verts, tris, name)
    xs = [[v[k] for v in verts] for k in range(3)]
    diam = math.dist([min(x) for x in xs], [max(x) for x in xs])
    # Chords within 1e-4·diameter of the surface: the volume is off by at most that times the area.
    assert abs(vol - volume) <= 1e-4 * diam * area, f"{name}: volume {vol} vs {volume} (area {area})"
    print(f"ok {name}: volume {vol:.9g} (exact {volume:.9g}), {len(tris)} triangles")

# Adaptive vs uniform: the cylinder sector (radius 2, quarter turn) at 1e-4 of the diameter.
scene = example("cylinder-sector.json")
verts, tris = run_mesh(scene, "obj")
diam = math.sqrt(4 + 4 + 9)
tol = 1e-4 * diam
# Largest chord error of the mesh: curved-face edge midpoints (both ends at r = 2).
worst = 0.0
for t in tris:
    for a, b in ((t[0], t[1]), (t[1], t[2]), (t[2], t[0])):
        p, q = verts[a], verts[b]
        if abs(math.hypot(p[0], p[1]) - 2) < 1e-9 and abs(math.hypot(q[0], q[1]) - 2) < 1e-9:
            worst = max(worst, 2 - math.hypot((p[0] + q[0]) / 2, (p[1] + q[1]) / 2))
assert worst <= tol, f"chord error {worst} > {tol}"
# A uniform N x N grid on every face with the same error: sagitta 2(1 - cos(pi/4/N)) <= worst.
n = 1
while 2 * (1 - math.cos(math.pi / 4 / n)) > worst:
    n += 1
uniform = 6 * 2 * n * n
assert len(tris) * 10 <= uniform, f"{len(tris)} triangles vs uniform {uniform}"
print(f"ok cylinder sector: {len(tris)} triangles, chord error {worst:.3g} (tol {tol:.3g}); "
      f"uniform grid of the same error: N={n}, {uniform} triangles ({uniform / len(tris):.0f}x)")

# Bad input: path + message, exit 2.
bad = [({"solids": [{"preset": "prism", "points": {"A": [0, 0, 0]}}]}, "solids[0]"),
       ({"solids": [{"preset": "tetrahedron", "points": {"A": A, "B": B, "C": C, "D": D}}],
         "mesh": {"tolerance": -1}}, "mesh.tolerance"),
       ({"solids": [{"preset": "tetrahedron", "points": {"A": A, "B": B, "C": C, "D": D}}],
         "mesh": {"format": "step"}}, "mesh.format"),
       ({"solids": [{"preset": "tetrahedron", "points": {"A": A, "B": B, "C": C, "D": D}}],
         "mesh": {"tolerence": 1}}, "mesh")]
for scene, path in bad:
    p = os.path.join(TMP, "bad.json")
    with open(p, "w") as f:
        json.dump(scene, f)
    r = subprocess.run([TPPS, "mesh", p, "-o", os.path.join(TMP, "bad.stl")], capture_output=True, text=True)
    assert r.returncode == 2 and path in r.stderr, f"{scene}: rc {r.returncode}, {r.stderr!r}"
r = subprocess.run([TPPS, "mesh", os.path.join(SRC, "examples", "prism.json"), "-o", os.path.join(TMP, "x.step")],
                   capture_output=True, text=True)
assert r.returncode == 2 and "--output" in r.stderr, r.stderr
print("ok bad input")

# Pipelines: --set overrides a field, -o - writes to stdout.
tet = os.path.join(TMP, "tet.json")
with open(tet, "w") as f:
    json.dump({"solids": [{"preset": "tetrahedron", "points": {"A": A, "B": B, "C": C, "D": D}}]}, f)
r = subprocess.run([TPPS, "mesh", tet, "-o", "-", "--format", "obj", "--set", "/solids/0/points/D=[4,2,14]",
                    "--set", "/mesh/tolerance=0.01"], capture_output=True)
assert r.returncode == 0, r.stderr
verts, tris = read_mesh(r.stdout, "obj")
vol, _ = check_closed(verts, tris, "--set")
d2 = abs(det(sub(B, A), sub(C, A), sub([4, 2, 14], A)))
assert abs(vol - d2 / 6) <= 1e-9 * vol, (vol, d2 / 6)
for bad_set in ("solids/0=1", "/solids/x/points=1"):
    r = subprocess.run([TPPS, "mesh", tet, "-o", "-", "--set", bad_set], capture_output=True, text=True)
    assert r.returncode == 2 and "--set" in r.stderr, (bad_set, r.returncode, r.stderr)
print("ok --set, -o -")
