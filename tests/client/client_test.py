"""The Python client (clients/python) against a live `tpps serve` and the CLI fallback:
render (PNG + EXR channels), intersect, presets, mesh, and a bad scene as TppsError.
Usage: client_test.py TPPS SOURCE_DIR"""
import json
import os
import sys

import numpy as np

TPPS, SRC = sys.argv[1], sys.argv[2]
sys.path.insert(0, os.path.join(SRC, "clients", "python"))
sys.path.insert(0, os.path.join(SRC, "tests", "server"))
import tpps  # noqa: E402
from tpps_serve import start_serve  # noqa: E402

with open(os.path.join(SRC, "examples", "tetrahedron.json")) as f:
    SCENE = json.load(f)
SOLID = SCENE["solids"][0]


def exercise(client, name):
    img = client.render(SCENE, width=64, height=48, format="exr")
    assert img.rgba.shape == (48, 64, 4), img.rgba.shape
    assert img._repr_png_()[:8] == b"\x89PNG\r\n\x1a\n"
    hit = np.isfinite(img.depth)
    assert 0 < hit.sum() < 64 * 48, f"{name}: {hit.sum()} pixels hit"
    assert (img.face[hit] >= 0).all() and (img.face[~hit] == -1).all()
    assert img.normal.shape == (48, 64, 3) and img.uvw.shape == (48, 64, 3)
    assert np.allclose(np.linalg.norm(img.normal[hit], axis=-1), 1, atol=1e-3)
    assert img.iterations.dtype == np.int32
    png = client.render(SCENE, width=32, height=24, format="png")
    assert png.rgba.shape == (24, 32, 4) and png.format == "png"
    try:
        png.depth
        raise AssertionError("a PNG render has no depth")
    except AttributeError:
        pass

    x = client.intersect(SOLID, [([-5, 2, 1], [12, 2, 1]), ([100, 100, 100], [101, 100, 100])])
    assert list(x.hit) == [True, False], x.json
    assert 0 < x.t_in[0] < x.t_out[0] < 1 and np.isnan(x.t_in[1])
    assert x.intervals[0].shape == (1, 2) and x.intervals[1].shape == (0, 2)

    names = [p["name"] for p in client.presets()["presets"]]
    assert "tetrahedron" in names, names

    for fmt in ("stl", "obj", "ply", "glb"):
        m = client.mesh(SCENE, format=fmt)
        assert m.triangles.shape == (4, 3) and m.vertices.shape == (4, 3), (fmt, m.triangles.shape)

    bad = json.loads(json.dumps(SCENE))
    bad["solids"][0]["points"]["D"] = "up"
    for call in (lambda: client.render(bad), lambda: client.mesh(bad)):
        try:
            call()
            raise AssertionError(f"{name}: a bad scene was accepted")
        except tpps.TppsError as e:
            assert e.path == "solids[0].points.D", (e.path, e.detail)
            assert e.status in (400, 2) and e.code in ("invalid_scene", "bad_input"), (e.status, e.code)
            assert "expected" in e.detail, e.detail
    print(f"ok {name}")


proc, port = start_serve(TPPS)
try:
    exercise(tpps.Client(f"http://127.0.0.1:{port}"), "http")
finally:
    proc.terminate()
    proc.wait(30)
os.environ["TPPS_BINARY"] = TPPS
exercise(tpps.Client(), "cli")
