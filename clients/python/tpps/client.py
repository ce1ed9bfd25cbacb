"""tpps.Client: one API over the HTTP service (`Client(url)`) and the local binary (`Client()`)."""
import copy
import json
import os
import re
import shutil
import subprocess
import urllib.error
import urllib.request

from .results import Image, Intersections, MeshFile, exr_available


class TppsError(Exception):
    """A request tpps refused or failed: `status` (HTTP status, or the CLI's exit code),
    `code` (api.md, Errors; from the CLI: "bad_input" or "failure"), `path` (JSON path of the
    offending field, "" when none), `detail` (the explanation)."""

    def __init__(self, status, code, path, detail):
        super().__init__(f"{path}: {detail}" if path else detail)
        self.status, self.code, self.path, self.detail = status, code, path, detail


# render() keyword overrides that live under "image" (the rest go to the top level): the
# Image schema's properties (tests/client/openapi_client_test.py checks they are the same).
_IMAGE_KEYS = {"width", "height", "format", "background", "samples", "channels", "png_compression",
               "exr_compression"}


def _apply_overrides(scene, overrides):
    scene = copy.deepcopy(scene)
    for key, value in overrides.items():
        if key in _IMAGE_KEYS:
            scene.setdefault("image", {})[key] = value
        else:
            scene[key] = value
    return scene


class Client:
    def __init__(self, url=None, binary=None, timeout=300):
        """`url`: the service ("http://127.0.0.1:8080"); None runs the local binary
        (`binary`, else $TPPS_BINARY, else `tpps` on PATH)."""
        self.url = url.rstrip("/") if url else None
        self.timeout = timeout
        self.binary = None
        if self.url is None:
            self.binary = binary or os.environ.get("TPPS_BINARY") or shutil.which("tpps")
            if not self.binary:
                raise TppsError(None, "no_binary", "", "no URL given and no tpps binary (set TPPS_BINARY or PATH)")

    # --- the API -----------------------------------------------------------------------
    def render(self, scene, **overrides):
        """Renders `scene` (a dict); keyword overrides: width, height, format, background,
        samples, channels, png_compression, exr_compression go to "image", anything else
        (method, camera, ...) to the top level. Without a format, EXR when a decoder is
        installed (all channels), else PNG (rgba only)."""
        scene = _apply_overrides(scene, overrides)
        if "format" not in scene.get("image", {}):
            scene.setdefault("image", {})["format"] = "exr" if exr_available() else "png"
        fmt = scene["image"]["format"]
        if self.url:
            data, ctype = self._post("/v1/render", scene)
        else:
            data = self._run_to_stdout(["render"], scene, str(fmt))
            ctype = "image/x-exr" if fmt == "exr" else "image/png"
        return Image(data, ctype)

    def intersect(self, solid, segments, **options):
        """Intersects segments [[P, Q], ...] with one solid; options: method, method_options."""
        request = {"solid": solid, "segments": [[list(p), list(q)] for p, q in segments], **options}
        if self.url:
            data, _ = self._post("/v1/intersect", request)
        else:
            data = self._run(["intersect", "-", "--compact"], json.dumps(request).encode())
        return Intersections(json.loads(data))

    def presets(self):
        """The presets ({"presets": [...]}; the service adds "methods")."""
        if self.url:
            return json.loads(self._get("/v1/presets"))
        return {"presets": json.loads(self._run(["presets", "--json"], b""))}  # the CLI prints the list

    def mesh(self, scene, tolerance=None, format="stl"):
        """The solids' boundary as a mesh file (MeshFile: .data, .vertices, .triangles);
        `format`: stl, obj, ply or glb (glTF 2.0 binary), `tolerance`: the chord tolerance."""
        scene = copy.deepcopy(scene)
        mesh = scene.setdefault("mesh", {})
        mesh["format"] = format
        if tolerance is not None:
            mesh["tolerance"] = tolerance
        if self.url:
            data, _ = self._post("/v1/mesh", scene)
        else:
            data = self._run_to_stdout(["mesh"], scene, str(format))
        return MeshFile(data, format)

    # --- transports ---------------------------------------------------------------------
    def _request(self, req):
        try:
            with urllib.request.urlopen(req, timeout=self.timeout) as r:
                return r.read(), r.headers.get("Content-Type", "")
        except urllib.error.HTTPError as e:
            body = e.read()
            try:
                p = json.loads(body)
            except ValueError:
                raise TppsError(e.code, "http_error", "", body.decode(errors="replace") or str(e)) from None
            raise TppsError(p.get("status", e.code), p.get("code", ""), p.get("path", ""),
                            p.get("detail", "")) from None

    def _post(self, path, body):
        req = urllib.request.Request(self.url + path, data=json.dumps(body).encode(), method="POST",
                                     headers={"Content-Type": "application/json"})
        return self._request(req)

    def _get(self, path):
        return self._request(urllib.request.Request(self.url + path))[0]

    def _run(self, args, stdin):
        r = subprocess.run([self.binary, *args], input=stdin, capture_output=True, timeout=self.timeout)
        if r.returncode != 0:
            self._raise_cli(r.returncode, r.stderr.decode(errors="replace"))
        return r.stdout

    def _run_to_stdout(self, command, scene, fmt):
        # The scene on stdin, the image or mesh on stdout (`-o -`): no temporary files.
        return self._run([*command, "-", "-o", "-", "--format", fmt], json.dumps(scene).encode())

    @staticmethod
    def _raise_cli(rc, stderr):
        # "tpps render: error: solids[0].points.D: expected 3 finite numbers, got a string"
        line = next((l for l in stderr.splitlines() if ": error: " in l), stderr.strip())
        message = line.split(": error: ", 1)[-1]
        m = re.match(r"^((?:[A-Za-z_][\w-]*|\[\d+\])(?:(?:\.[\w-]+)|(?:\[\d+\]))*|--[\w-]+): (.*)$", message)
        path, detail = (m.group(1), m.group(2)) if m else ("", message)
        raise TppsError(rc, "bad_input" if rc == 2 else "failure", path, detail)
