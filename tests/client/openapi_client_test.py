"""The Python client (clients/python) checked against the service's own OpenAPI document
(GET /v1/openapi.json of a live `tpps serve`):
- every request body the client builds (render with each override, intersect, mesh in all
  formats) validates against the operation's request schema (jsonschema, draft 2020-12);
- every field the client reads from a JSON answer (intersect results, presets, the error
  problem) is declared in the operation's response schema: the answers are handed to the
  client as dicts that record each key it reads, and each recorded path is looked up;
- every answer's media type is one the operation declares; the keys render() files under
  "image" are exactly the Image schema's properties.
Both checks are shown failing on a broken input first.
Usage: openapi_client_test.py TPPS SOURCE_DIR VENV_DIR"""
import copy
import json
import os
import sys
import types
import urllib.parse

SRC = sys.argv[2]
sys.path.insert(0, os.path.join(SRC, "tests", "server"))
import api_venv  # noqa: E402

api_venv.reexec_in(sys.argv[3], ["jsonschema"], system_site=True)  # numpy, OpenImageIO: Debian's

import jsonschema  # noqa: E402

sys.path.insert(0, os.path.join(SRC, "clients", "python"))
import tpps  # noqa: E402
import tpps.client  # noqa: E402
from tpps_serve import fail, http_get, start_serve  # noqa: E402

TPPS = sys.argv[1]
with open(os.path.join(SRC, "examples", "tetrahedron.json")) as f:
    SCENE = json.load(f)
SOLID = SCENE["solids"][0]

# --- recording what the client sends and reads ------------------------------------------
SENT = []      # (path, body, sent while calling with the bad scene)
ANSWERS = []   # (path, kind "ok"|"error", content type)
READS = set()  # (path, kind, key path)
CONTEXT = {}
BAD_PHASE = [False]


class Tracked(dict):
    """A JSON object that records every key read from it (with its path from the root)."""

    def __init__(self, value, where):
        super().__init__({k: track(v, where + (k,)) for k, v in value.items()})
        self._where = where

    def _read(self, key):
        READS.add((CONTEXT["path"], CONTEXT["kind"], self._where + (key,)))

    def __getitem__(self, key):
        self._read(key)
        return super().__getitem__(key)

    def get(self, key, default=None):
        self._read(key)
        return super().get(key, default)

    def __contains__(self, key):
        self._read(key)
        return super().__contains__(key)


def track(value, where=()):
    if isinstance(value, dict):
        return Tracked(value, where)
    if isinstance(value, list):
        return [track(v, where + ("[]",)) for v in value]
    return value


class Recording(tpps.Client):
    def _post(self, path, body):
        SENT.append((path, copy.deepcopy(body), BAD_PHASE[0]))
        return super()._post(path, body)

    def _request(self, req):
        path = urllib.parse.urlsplit(req.full_url).path
        CONTEXT.update(path=path, kind="error")  # _request parses JSON only from an error answer
        try:
            data, ctype = super()._request(req)
        except tpps.TppsError:
            ANSWERS.append((path, "error", "application/problem+json"))
            raise
        CONTEXT.update(path=path, kind="ok")
        ANSWERS.append((path, "ok", ctype))
        return data, ctype


# The client's own json.loads, answering Tracked objects (its json.dumps stays the real one).
tpps.client.json = types.SimpleNamespace(loads=lambda s: track(json.loads(s)), dumps=json.dumps)


# --- the OpenAPI document ----------------------------------------------------------------
def resolve(doc, schema):
    while "$ref" in schema:
        ref = schema["$ref"]
        assert ref.startswith("#/"), ref
        node = doc
        for part in ref[2:].split("/"):
            node = node[part]
        schema = node
    return schema


def declares(doc, schema, keys):
    """True when the schema declares the key path (object keys, "[]" for array items)."""
    schema = resolve(doc, schema)
    if not keys:
        return True
    for combo in ("allOf", "anyOf", "oneOf"):
        if any(declares(doc, s, keys) for s in schema.get(combo, [])):
            return True
    key, rest = keys[0], keys[1:]
    if key == "[]":
        return "items" in schema and declares(doc, schema["items"], rest)
    props = schema.get("properties", {})
    if key in props:
        return declares(doc, props[key], rest)
    extra = schema.get("additionalProperties")
    return isinstance(extra, dict) and declares(doc, extra, rest)


def operation(doc, path):
    ops = doc["paths"][path]
    return ops.get("post") or ops["get"]


def response_schema(doc, path, kind):
    """The JSON schema of the operation's 200 answer (kind "ok") or of its 400 problem."""
    responses = operation(doc, path)["responses"]
    content = responses["200" if kind == "ok" else "400"]["content"]
    media = "application/json" if kind == "ok" else "application/problem+json"
    return content[media]["schema"]


def request_validator(doc, path):
    schema = operation(doc, path)["requestBody"]["content"]["application/json"]["schema"]
    full = {"$schema": "https://json-schema.org/draft/2020-12/schema", **schema, "components": doc["components"]}
    jsonschema.Draft202012Validator.check_schema(full)
    return jsonschema.Draft202012Validator(full)


# --- the run -------------------------------------------------------------------------------
proc, port = start_serve(TPPS)
try:
    status, body, _ = http_get(port, "/v1/openapi.json")
    if status != 200:
        fail(f"/v1/openapi.json answered {status}")
    doc = json.loads(body)

    # The checks fail on broken input: a misrouted override, a field no schema declares.
    render_validator = request_validator(doc, "/v1/render")
    wrong = copy.deepcopy(SCENE)
    wrong["width"] = 64  # "width" at the top level instead of under "image"
    assert list(render_validator.iter_errors(wrong)), "the Scene schema accepts a top-level width"
    intersect_answer = response_schema(doc, "/v1/intersect", "ok")
    assert declares(doc, intersect_answer, ("results", "[]", "t_in"))
    assert not declares(doc, intersect_answer, ("results", "[]", "t_enter")), "an undeclared field passed"
    assert not declares(doc, intersect_answer, ("results", "t_in")), "an object key passed as an array"
    print("ok the checks reject a top-level width and an undeclared answer field")

    image_props = set(resolve(doc, resolve(doc, operation(doc, "/v1/render")["requestBody"]["content"]
                                             ["application/json"]["schema"])["properties"]["image"])["properties"])
    if set(tpps.client._IMAGE_KEYS) != image_props:
        fail(f"render() files {sorted(tpps.client._IMAGE_KEYS)} under image; the Image schema has {sorted(image_props)}")
    print(f"ok render() overrides under image = the Image schema's properties: {sorted(image_props)}")

    client = Recording(f"http://127.0.0.1:{port}")
    client.render(SCENE, width=64, height=48)
    sub = client.render(SCENE, width=48, height=32, format="exr", channels=["Z", "face"], exr_compression="none",
                        method="planes", camera={"orbit": {"theta": 1.0, "phi": 1.1, "radius": 14}})
    assert sub.channels == ["Z", "face"] and sub.rgba is None and sub._repr_png_() is None, sub.channels
    assert sub.depth.shape == (32, 48) and (sub.face >= 0).any()
    client.render(SCENE, width=32, height=24, format="png", background=[0, 0, 0, 1], samples=4,
                  png_compression="small")
    x = client.intersect(SOLID, [([-5, 2, 1], [12, 2, 1]), ([100, 100, 100], [101, 100, 100])])
    client.intersect(SOLID, [([-5, 2, 1], [12, 2, 1])], method="newton-fd", method_options={"max_iterations": 40})
    assert list(x.hit) == [True, False]
    names = [p["name"] for p in client.presets()["presets"]]
    assert "tetrahedron" in names
    for fmt in ("stl", "obj", "ply", "glb"):
        client.mesh(SCENE, format=fmt)
    client.mesh(SCENE, tolerance=1e-3)
    bad = copy.deepcopy(SCENE)
    bad["solids"][0]["points"]["D"] = "up"
    BAD_PHASE[0] = True
    for call in (lambda: client.render(bad), lambda: client.intersect(bad["solids"][0], [([0, 0, 0], [1, 1, 1])]),
                 lambda: client.mesh(bad)):
        try:
            call()
            fail("a bad scene was accepted")
        except tpps.TppsError as e:
            assert e.path == "solids[0].points.D" or e.path == "solid.points.D", e.path

    # 1. What the client sent validates against the request schemas.
    validators = {}
    for path, sent, bad_scene in SENT:
        v = validators.setdefault(path, request_validator(doc, path))
        errors = [f"{'/'.join(map(str, e.absolute_path))}: {e.message}" for e in v.iter_errors(sent)]
        if bad_scene:
            assert errors, f"the bad scene validates against the {path} schema"  # the schema agrees it is bad
            continue
        if errors:
            fail(f"the client sent a body to {path} that the schema refuses: {errors}\n{json.dumps(sent)[:400]}")
    print(f"ok {sum(not b for _, _, b in SENT)} request bodies validate ({sorted({p for p, _, _ in SENT})}); "
          "the bad scene's do not")

    # 2. Every answer's media type is declared; every field read is in the answer's schema.
    for path, kind, ctype in ANSWERS:
        code = "200" if kind == "ok" else "400"
        declared = operation(doc, path)["responses"][code]["content"]
        if ctype.split(";")[0].strip() not in declared:
            fail(f"{path} answered {ctype}, the document declares {sorted(declared)}")
    for path, kind, keys in sorted(READS):
        if not declares(doc, response_schema(doc, path, kind), keys):
            fail(f"the client reads {'.'.join(keys)} from the {kind} answer of {path}: not in its schema")
    fields = sorted({f"{p} {k}: {'.'.join(keys)}" for p, k, keys in READS})
    print(f"ok {len(ANSWERS)} answers of declared media types; {len(fields)} fields read, all declared:")
    for f_ in fields:
        print("   ", f_)
    assert any(k == ("results", "[]", "t_in") for _, _, k in READS) and any(
        kind == "error" and k == ("path",) for _, kind, k in READS), "the reads were not recorded"
finally:
    proc.terminate()
    proc.wait(30)
