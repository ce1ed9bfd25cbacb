"""The OpenAPI document of a live `tpps serve` is valid OpenAPI 3.1 (openapi-spec-validator),
and its request schemas agree with the service's validator: every scene the validator
accepts (examples/, tests/golden/, fuzz/corpus/scene/) validates against the Scene schema,
and a set of invalid documents is rejected by both.

The validator is asked through the service itself without rendering: POST /v1/render
with `If-None-Match: *` answers 412 once the scene has passed validation (400 when not).

Usage: openapi_schema_test.py TPPS SOURCE_DIR VENV_DIR"""
import copy
import glob
import http.client
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import api_venv  # noqa: E402

api_venv.reexec_in(sys.argv[3])

import jsonschema  # noqa: E402
from openapi_spec_validator import validate as validate_openapi  # noqa: E402

from tpps_serve import fail, http_get, read_log, start_serve  # noqa: E402

tpps, source = sys.argv[1], sys.argv[2]


def post(port, path, body, headers=None):
    c = http.client.HTTPConnection("127.0.0.1", port, timeout=60)
    c.request("POST", path, body=body, headers={"Content-Type": "application/json", **(headers or {})})
    r = c.getresponse()
    return r.status, r.read()


proc, port = start_serve(tpps)
try:
    status, body, _ = http_get(port, "/v1/openapi.json")
    if status != 200:
        fail(f"/v1/openapi.json answered {status}")
    doc = json.loads(body)
    validate_openapi(doc)  # raises on an invalid OpenAPI 3.1 document
    print("ok openapi-spec-validator accepts the document")

    def validator_for(name):
        schema = {"$schema": "https://json-schema.org/draft/2020-12/schema", "$ref": f"#/components/schemas/{name}",
                  "components": doc["components"]}
        jsonschema.Draft202012Validator.check_schema(schema)
        return jsonschema.Draft202012Validator(schema)

    schemas = {name: validator_for(name) for name in ("Scene", "IntersectRequest", "MeshRequest")}
    endpoint = {"Scene": "/v1/render", "IntersectRequest": "/v1/intersect", "MeshRequest": "/v1/mesh"}

    def service_accepts(name, text):
        """True when the validator accepts: 412 (render: validated, not drawn), 200, or 422
        (valid but not renderable here); False for 400."""
        headers = {"If-None-Match": "*"} if name == "Scene" else {}
        status, answer = post(port, endpoint[name], text, headers)
        if status in (200, 412, 422):
            return True
        if status == 400:
            return False
        fail(f"{endpoint[name]} answered {status}: {answer[:300]!r}")

    files = sorted(glob.glob(os.path.join(source, "examples", "*.json")) +
                   glob.glob(os.path.join(source, "tests", "golden", "*.json")) +
                   glob.glob(os.path.join(source, "fuzz", "corpus", "scene", "*")))
    accepted = rejected_both = rejected_service_only = 0
    for path in files:
        raw = open(path, "rb").read()
        ok = service_accepts("Scene", raw)
        try:
            document = json.loads(raw)
        except (ValueError, RecursionError):  # bad UTF-8, NaN, 50,000 nested arrays, ...
            if ok:
                fail(f"{path}: the service accepts what Python cannot parse as JSON")
            rejected_both += 1
            continue
        errors = list(schemas["Scene"].iter_errors(document))
        if ok and errors:
            fail(f"{path}: the validator accepts it, the schema does not: {errors[0].message} at "
                 f"{list(errors[0].absolute_path)}")
        if ok:
            accepted += 1
        elif errors:
            rejected_both += 1
        else:
            rejected_service_only += 1  # a check no schema states (weights sum to 1, span 3D, ...)
    if accepted < 20:
        fail(f"only {accepted} accepted documents: the corpus was not found under {source}?")
    print(f"ok {len(files)} documents: {accepted} accepted by both, {rejected_both} rejected by both, "
          f"{rejected_service_only} rejected by the validator only (semantic checks)")

    tetra = {"solids": [{"preset": "tetrahedron", "points": {"A": [0, 0, 0], "B": [3, 5, 0], "C": [8, 3, 0],
                                                             "D": [4, 2, 7]}}],
             "image": {"width": 16, "height": 16}}
    weights = {"points": {"A": [0, 0, 0], "B": [1, 0, 0], "C": [0, 1, 0], "D": [0, 0, 1]},
               "weights": {"B": "u", "C": "v", "D": "w"}}
    intersect = {"solid": weights, "segments": [[[0.1, 0.1, -1], [0.1, 0.1, 1]]]}

    def edit(base, change):
        d = copy.deepcopy(base)
        change(d)
        return d

    invalid = [
        ("Scene", "unknown top-level field", edit(tetra, lambda d: d.update(imge={}))),
        ("Scene", "no solids", {"image": {"width": 8}}),
        ("Scene", "empty solids", edit(tetra, lambda d: d.update(solids=[]))),
        ("Scene", "65 solids", edit(tetra, lambda d: d.update(solids=d["solids"] * 65))),
        ("Scene", "solids not an array", edit(tetra, lambda d: d.update(solids={}))),
        ("Scene", "width 0", edit(tetra, lambda d: d["image"].update(width=0))),
        ("Scene", "width 8193", edit(tetra, lambda d: d["image"].update(width=8193))),
        ("Scene", "width 1.5", edit(tetra, lambda d: d["image"].update(width=1.5))),
        ("Scene", "width a string", edit(tetra, lambda d: d["image"].update(width="16"))),
        ("Scene", "format gif", edit(tetra, lambda d: d["image"].update(format="gif"))),
        ("Scene", "samples 3", edit(tetra, lambda d: d["image"].update(samples=3))),
        ("Scene", "channel twice", edit(tetra, lambda d: d["image"].update(format="exr", channels=["Z", "Z"]))),
        ("Scene", "unknown channel", edit(tetra, lambda d: d["image"].update(format="exr", channels=["Q"]))),
        ("Scene", "no channels", edit(tetra, lambda d: d["image"].update(format="exr", channels=[]))),
        ("Scene", "png_compression", edit(tetra, lambda d: d["image"].update(png_compression="max"))),
        ("Scene", "background of 3", edit(tetra, lambda d: d["image"].update(background=[0, 0, 0]))),
        ("Scene", "colour out of range", edit(tetra, lambda d: d["solids"][0].update(color=[2, 0, 0]))),
        ("Scene", "unknown preset", edit(tetra, lambda d: d["solids"][0].update(preset="cube"))),
        ("Scene", "preset and weights", edit(tetra, lambda d: d["solids"][0].update(weights={"A": "u"}))),
        ("Scene", "neither preset nor weights", edit(tetra, lambda d: d["solids"][0].pop("preset"))),
        ("Scene", "no points", edit(tetra, lambda d: d["solids"][0].pop("points"))),
        ("Scene", "point of 2", edit(tetra, lambda d: d["solids"][0]["points"].update(B=[1, 2]))),
        ("Scene", "point too far", edit(tetra, lambda d: d["solids"][0]["points"].update(B=[1e16, 0, 0]))),
        ("Scene", "point name", {"solids": [edit(weights, lambda s: s["points"].update({"1x": [1, 1, 1]}))]}),
        ("Scene", "weight not a string", {"solids": [edit(weights, lambda s: s["weights"].update(B=1))]}),
        ("Scene", "weight over 4096 bytes", {"solids": [edit(weights, lambda s: s["weights"].update(B="u" + "+0" * 2048))]}),
        ("Scene", "orbit and eye", edit(tetra, lambda d: d.update(camera={"orbit": {}, "eye": [1, 2, 3]}))),
        ("Scene", "up without eye", edit(tetra, lambda d: d.update(camera={"up": [0, 1, 0]}))),
        ("Scene", "height, perspective", edit(tetra, lambda d: d.update(camera={"height": 2}))),
        ("Scene", "fov 180", edit(tetra, lambda d: d.update(camera={"fov_y_deg": 180}))),
        ("Scene", "unknown orbit key", edit(tetra, lambda d: d.update(camera={"orbit": {"r": 1}}))),
        ("Scene", "projection", edit(tetra, lambda d: d.update(camera={"projection": "fisheye"}))),
        ("Scene", "unknown method", edit(tetra, lambda d: d.update(method="raytrace"))),
        ("Scene", "delta 1", edit(tetra, lambda d: d.update(method_options={"delta": 1}))),
        ("Scene", "max_iterations 0", edit(tetra, lambda d: d.update(method_options={"max_iterations": 0}))),
        ("Scene", "precision", edit(tetra, lambda d: d.update(method_options={"precision": "half"}))),
        ("Scene", "light not an object", edit(tetra, lambda d: d.update(light=[0, 1, 0]))),
        ("Scene", "failpercent 101", edit(tetra, lambda d: d.update(golden={"failpercent": 101}))),
        ("Scene", "a boolean width", edit(tetra, lambda d: d["image"].update(width=True))),
        ("Scene", "not an object", [tetra]),
        ("IntersectRequest", "no segments", {"solid": weights}),
        ("IntersectRequest", "segment of 3 points", edit(intersect, lambda d: d["segments"][0].append([0, 0, 0]))),
        ("IntersectRequest", "empty segments", edit(intersect, lambda d: d.update(segments=[]))),
        ("IntersectRequest", "unknown field", edit(intersect, lambda d: d.update(image={}))),
        ("MeshRequest", "tolerance 0", edit(tetra, lambda d: d.update(mesh={"tolerance": 0}))),
        ("MeshRequest", "format 3mf", edit(tetra, lambda d: d.update(mesh={"format": "3mf"}))),
    ]
    for name, what, document in invalid:
        if schemas[name].is_valid(document):
            fail(f"{name} schema accepts an invalid document ({what}): {json.dumps(document)[:200]}")
        if service_accepts(name, json.dumps(document)):
            fail(f"the service accepts an invalid {name} ({what})")
    # And the valid forms of the same bases pass both (so the rejections above are the edits').
    for name, document in (("Scene", tetra), ("Scene", {"solids": [weights]}), ("IntersectRequest", intersect),
                           ("MeshRequest", edit(tetra, lambda d: d.update(mesh={"tolerance": 0.5, "format": "obj"})))):
        errors = list(schemas[name].iter_errors(document))
        if errors or not service_accepts(name, json.dumps(document)):
            fail(f"valid {name} refused: {errors[:1]}")
    print(f"ok {len(invalid)} invalid documents rejected by schema and validator alike; their valid bases accepted")
finally:
    proc.terminate()
    proc.wait(timeout=30)
if proc.returncode != 0:
    fail(f"tpps serve exited {proc.returncode}: {read_log(proc)[-2000:]}")
