"""glTF binary export (`tpps mesh -o X.glb`, POST /v1/mesh format glb) read by readers we
did not write: trimesh (counts, watertight, winding, volume against the STL of the same
scene) and pygltflib (the document, accessor min/max against the data), the HTTP answer
byte for byte the CLI's, and bad formats refused with the field named. With an npm
directory, also the Khronos glTF-Validator (npm gltf-validator): no errors, no warnings.
Usage: glb_test.py TPPS SOURCE_DIR VENV_DIR [NODE NPM NPM_DIR]"""
import copy
import json
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(HERE, "..", "server"))
import api_venv  # noqa: E402

api_venv.reexec_in(sys.argv[3], ["trimesh", "pygltflib"], system_site=True)  # numpy: Debian's

import numpy as np  # noqa: E402
import pygltflib  # noqa: E402
import trimesh  # noqa: E402

from mesh_io import check_closed, read_glb  # noqa: E402
from tpps_serve import http_post, start_serve  # noqa: E402

TPPS, SRC = sys.argv[1], sys.argv[2]
NODE, NPM, NPM_DIR = sys.argv[4:7] if len(sys.argv) > 6 else (None, None, None)
TMP = tempfile.mkdtemp(prefix="tpps-glb-")


def example(name):
    with open(os.path.join(SRC, "examples", name)) as f:
        return json.load(f)


def cli_mesh(scene, fmt, name):
    """Runs `tpps mesh` -> (path, bytes, {"vertices", "triangles", "volume"} from --stats)."""
    src = os.path.join(TMP, name + ".json")
    with open(src, "w") as f:
        json.dump(scene, f)
    out = os.path.join(TMP, f"{name}.{fmt}")
    r = subprocess.run([TPPS, "mesh", src, "-o", out, "--stats"], capture_output=True, text=True)
    assert r.returncode == 0, f"{name}: tpps mesh -o .{fmt} failed ({r.returncode}): {r.stderr}"
    words = r.stderr.split()
    stats = {"vertices": int(words[words.index("vertices") + 1]),
             "triangles": int(words[words.index("triangles") + 1]),
             "volume": float(words[words.index("volume") + 1])}
    with open(out, "rb") as f:
        return out, f.read(), stats


def pygltf_check(path, name):
    """pygltflib's reading of the file: one primitive, float32 positions whose min/max are
    the accessor's, uint32 indices in range. Returns (positions, triangles)."""
    g = pygltflib.GLTF2().load_binary(path)
    assert g.asset.version == "2.0", g.asset
    (prim,) = g.meshes[0].primitives
    assert prim.mode == pygltflib.TRIANGLES, prim.mode
    blob = g.binary_blob()

    def data(index, dtype, width):
        a = g.accessors[index]
        view = g.bufferViews[a.bufferView]
        start = (view.byteOffset or 0) + (a.byteOffset or 0)
        return a, np.frombuffer(blob, dtype, a.count * width, start).reshape(a.count, width)

    pa, pos = data(prim.attributes.POSITION, "<f4", 3)
    assert pa.componentType == pygltflib.FLOAT and pa.type == "VEC3", (name, pa)
    assert pa.min == pos.min(axis=0).tolist() and pa.max == pos.max(axis=0).tolist(), (name, pa.min, pa.max)
    ia, idx = data(prim.indices, "<u4", 1)
    assert ia.componentType == pygltflib.UNSIGNED_INT and ia.count % 3 == 0, (name, ia)
    assert idx.max() < len(pos), name
    return pos, idx.reshape(-1, 3)


scenes = {"tetrahedron": example("tetrahedron.json"), "prism": example("prism.json"),
          "multi-solid": example("multi-solid.json"), "cylinder-sector": example("cylinder-sector.json"),
          "sphere-sector": example("sphere-sector.json"), "twisted-prism": example("twisted-prism.json")}
files = {}
for name, scene in scenes.items():
    path, data, stats = cli_mesh(scene, "glb", name)
    files[name] = (path, data, stats)
    _, _, stl_stats = cli_mesh(scene, "stl", name)
    assert stl_stats == stats, f"{name}: glb {stats} vs stl {stl_stats}: not the same mesh"
    # trimesh, as a user would load it, without merging or repairing anything.
    m = trimesh.load(path, file_type="glb", force="mesh", process=False)
    assert len(m.vertices) == stats["vertices"] and len(m.faces) == stats["triangles"], \
        f"{name}: trimesh reads {len(m.vertices)} vertices, {len(m.faces)} triangles; tpps wrote {stats}"
    assert m.is_watertight and m.is_winding_consistent, f"{name}: trimesh: not watertight / inconsistent winding"
    stl = trimesh.load(path[:-4] + ".stl", file_type="stl", force="mesh")
    assert len(stl.faces) == len(m.faces), (name, len(stl.faces), len(m.faces))
    # Same float32 vertices in both files: the volumes agree to rounding, and with tpps's
    # double volume to float32 precision.
    assert abs(m.volume - stl.volume) <= 1e-9 * abs(stl.volume), f"{name}: glb volume {m.volume} vs stl {stl.volume}"
    assert abs(m.volume - stats["volume"]) <= 1e-5 * stats["volume"], (name, m.volume, stats["volume"])
    pos, tris = pygltf_check(path, name)
    assert np.array_equal(pos, np.asarray(m.vertices, dtype=np.float32)) and np.array_equal(tris, m.faces), name
    verts, tris2 = read_glb(data)  # the stdlib reader of mesh_io, and its watertight check
    check_closed(verts, tris2, name)
    print(f"ok {name}: {stats['vertices']} vertices, {stats['triangles']} triangles, volume {m.volume:.7g} "
          f"(trimesh; tpps {stats['volume']:.7g})")

# The checks fail on a broken file: accessor max off by one, and a flipped winding.
doc_len = int.from_bytes(files["prism"][1][12:16], "little")
doc = json.loads(files["prism"][1][20:20 + doc_len])
bad_doc = copy.deepcopy(doc)
bad_doc["accessors"][0]["max"][0] += 1.0
text = json.dumps(bad_doc).encode()
text += b" " * (-len(text) % 4)
rest = files["prism"][1][20 + doc_len:]
tampered = (b"glTF" + (2).to_bytes(4, "little") + (20 + len(text) + len(rest)).to_bytes(4, "little") +
            len(text).to_bytes(4, "little") + b"JSON" + text + rest)
tampered_path = os.path.join(TMP, "tampered-max.glb")
with open(tampered_path, "wb") as f:
    f.write(tampered)
for check in (lambda: pygltf_check(tampered_path, "tampered"), lambda: read_glb(tampered)):
    try:
        check()
        raise RuntimeError("a wrong accessor max passed")
    except AssertionError:
        pass
flipped = trimesh.load(files["prism"][0], file_type="glb", force="mesh", process=False)
flipped.faces = flipped.faces[:, ::-1]
assert flipped.volume < 0, "a flipped mesh still has a positive volume"
print("ok a wrong max and a flipped winding are caught")

# HTTP: the same bytes, the glTF media type, the file name; bad formats name the field.
proc, port = start_serve(TPPS)
try:
    scene = copy.deepcopy(scenes["cylinder-sector"])
    scene["mesh"] = {"format": "glb"}
    status, body, headers = http_post(port, "/v1/mesh", json.dumps(scene).encode(), timeout=120)
    assert status == 200, (status, body[:300])
    headers = {k.lower(): v for k, v in headers.items()}
    assert headers["content-type"] == "model/gltf-binary", headers
    assert 'filename="mesh.glb"' in headers["content-disposition"], headers
    assert int(headers["x-mesh-triangles"]) == files["cylinder-sector"][2]["triangles"], headers
    assert body == files["cylinder-sector"][1], "POST /v1/mesh glb differs from tpps mesh -o .glb"
    for bad in ("gltf", "GLB", 3):
        scene["mesh"] = {"format": bad}
        status, body, _ = http_post(port, "/v1/mesh", json.dumps(scene).encode())
        problem = json.loads(body)
        assert status == 400 and problem["path"] == "mesh.format", (bad, status, problem)
        if isinstance(bad, str):
            assert "glb" in problem["detail"], problem  # the message lists the choices
    print("ok POST /v1/mesh glb: model/gltf-binary, the CLI's bytes; bad formats 400 mesh.format")
finally:
    proc.terminate()
    proc.wait(30)

src = os.path.join(TMP, "prism.json")
for args, field in ((["-o", os.path.join(TMP, "x.gltf")], "--output"),
                    (["-o", os.path.join(TMP, "x.glb"), "--format", "gltf"], "--format")):
    r = subprocess.run([TPPS, "mesh", src, *args], capture_output=True, text=True)
    assert r.returncode == 2 and field in r.stderr and "glb" in r.stderr, (args, r.returncode, r.stderr)
r = subprocess.run([TPPS, "mesh", src, "-o", "-", "--format", "glb"], capture_output=True)
assert r.returncode == 0 and r.stdout == files["prism"][1], "tpps mesh -o - --format glb differs"
print("ok CLI: -o - --format glb; .gltf and --format gltf refused (exit 2)")

if NPM:
    # The Khronos glTF-Validator (JavaScript build from npm), installed once per build dir.
    import fcntl
    os.makedirs(NPM_DIR, exist_ok=True)
    with open(NPM_DIR + ".lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        if not os.path.isdir(os.path.join(NPM_DIR, "node_modules", "gltf-validator")):
            subprocess.run([NPM, "install", "--prefix", NPM_DIR, "--no-audit", "--no-fund", "--silent",
                            "gltf-validator@2.0.0-dev.3.10"], check=True)
    script = os.path.join(HERE, "gltf_validate.js")
    paths = [files[n][0] for n in scenes] + [tampered_path]
    r = subprocess.run([NODE, script, *paths], capture_output=True, text=True,
                       env={**os.environ, "NODE_PATH": os.path.join(NPM_DIR, "node_modules")})
    assert r.returncode == 0, r.stderr
    reports = json.loads(r.stdout)
    for name in scenes:
        rep = reports[files[name][0]]
        issues = rep["issues"]
        assert issues["numErrors"] == 0 and issues["numWarnings"] == 0, (name, issues["messages"])
        assert rep["info"]["totalVertexCount"] == files[name][2]["vertices"], (name, rep["info"])
        assert rep["info"]["totalTriangleCount"] == files[name][2]["triangles"], (name, rep["info"])
    codes = [m["code"] for m in reports[tampered_path]["issues"]["messages"]]
    assert "ACCESSOR_MAX_MISMATCH" in codes, codes
    print(f"ok glTF-Validator {reports[paths[0]]['validatorVersion']}: {len(scenes)} files, no errors or "
          f"warnings; the tampered file: {codes}")
else:
    print("skipped the Khronos glTF-Validator: no node/npm (CMake found none)")
