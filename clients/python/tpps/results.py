"""What the client returns: images (numpy channels, PNG for notebooks), intersections, meshes."""
import io
import json
import os
import struct
import tempfile

import numpy as np


def _decode_exr(data):
    """EXR bytes -> {channel name: 2-D float32 array}: OpenImageIO's Python module, else OpenEXR."""
    with tempfile.NamedTemporaryFile(suffix=".exr", delete=False) as f:
        f.write(data)
        name = f.name
    try:
        try:
            import OpenImageIO as oiio
        except ImportError:
            oiio = None
        if oiio is not None:
            inp = oiio.ImageInput.open(name)
            if inp is None:
                raise ValueError("cannot read the EXR: " + oiio.geterror())
            spec = inp.spec()
            pixels = np.asarray(inp.read_image("float"), dtype=np.float32)
            inp.close()
            pixels = pixels.reshape(spec.height, spec.width, spec.nchannels)
            return {c: pixels[:, :, i] for i, c in enumerate(spec.channelnames)}
        import Imath
        import OpenEXR
        exr = OpenEXR.InputFile(name)
        dw = exr.header()["dataWindow"]
        w, h = dw.max.x - dw.min.x + 1, dw.max.y - dw.min.y + 1
        ft = Imath.PixelType(Imath.PixelType.FLOAT)
        return {c: np.frombuffer(exr.channel(c, ft), dtype=np.float32).reshape(h, w)
                for c in exr.header()["channels"]}
    finally:
        os.unlink(name)


def exr_available():
    for module in ("OpenImageIO", "OpenEXR"):
        try:
            __import__(module)
            return True
        except ImportError:
            pass
    return False


class Image:
    """A rendered image. `.rgba` (h, w, 4) float in [0, 1] (None for an EXR whose
    image.channels left the colour out); from an EXR render also `.depth`
    (Z, +inf on a miss), `.normal` (h, w, 3), `.uvw` (h, w, 3), `.face` (int, -1 on a miss),
    `.iterations` (api.md, Outputs). Displays itself in notebooks (`_repr_png_`)."""

    def __init__(self, data, content_type):
        self.data = data  # the bytes the service answered
        self.format = "exr" if "exr" in content_type else "png"
        self._channels = None
        if self.format == "exr":
            self._channels = _decode_exr(data)
            # None when image.channels left the colour out.
            self.rgba = (np.stack([self._channels[c] for c in "RGBA"], axis=-1)
                         if all(c in self._channels for c in "RGBA") else None)
        else:
            from PIL import Image as PILImage
            self.rgba = np.asarray(PILImage.open(io.BytesIO(data)).convert("RGBA"), dtype=np.float32) / 255.0

    def _channel(self, *names):
        if self._channels is None:
            raise AttributeError("only an EXR render has this channel (render(..., format='exr'))")
        missing = [n for n in names if n not in self._channels]
        if missing:
            raise AttributeError(f"this render has no {' '.join(missing)} channel (image.channels left it out)")
        arrays = [self._channels[n] for n in names]
        return arrays[0] if len(arrays) == 1 else np.stack(arrays, axis=-1)

    depth = property(lambda self: self._channel("Z"))
    normal = property(lambda self: self._channel("N.X", "N.Y", "N.Z"))
    uvw = property(lambda self: self._channel("u", "v", "w"))
    face = property(lambda self: self._channel("face").astype(np.int32))
    iterations = property(lambda self: self._channel("iterations").astype(np.int32))

    @property
    def shape(self):
        any_channel = self.rgba if self.rgba is not None else next(iter(self._channels.values()))
        return any_channel.shape[:2]

    @property
    def channels(self):
        """The channel names the file holds (EXR: R G B A Z N.X ...; PNG: R G B A)."""
        return sorted(self._channels) if self._channels is not None else list("RGBA")

    def png(self):
        """PNG bytes (the service's own when it answered PNG)."""
        if self.format == "png":
            return self.data
        if self.rgba is None:
            raise ValueError("this render has no colour (image.channels left R G B A out)")
        from PIL import Image as PILImage
        out = io.BytesIO()
        PILImage.fromarray(np.round(np.clip(self.rgba, 0, 1) * 255).astype(np.uint8), "RGBA").save(out, "PNG")
        return out.getvalue()

    def _repr_png_(self):
        return self.png() if self.rgba is not None else None  # None: no picture in a notebook

    def save(self, path):
        """Writes the PNG (for .png) or the answered bytes."""
        with open(path, "wb") as f:
            f.write(self.png() if path.lower().endswith(".png") else self.data)


class Intersections:
    """The intersect answer as arrays: `hit` (bool), `t_in`, `t_out` (nan on a miss),
    `iterations`, `intervals` (one (k, 2) array per segment); `.json` the raw answer."""

    def __init__(self, answer):
        self.json = answer
        results = answer["results"]
        self.hit = np.array([r["hit"] for r in results], dtype=bool)
        self.t_in = np.array([r.get("t_in", np.nan) if r["hit"] else np.nan for r in results], dtype=np.float64)
        self.t_out = np.array([r.get("t_out", np.nan) if r["hit"] else np.nan for r in results], dtype=np.float64)
        self.iterations = np.array([r.get("iterations", 0) for r in results], dtype=np.int64)
        self.intervals = [np.array(r.get("intervals", []), dtype=np.float64).reshape(-1, 2) for r in results]
        self.method = answer.get("method")

    def __len__(self):
        return len(self.hit)


class MeshFile:
    """A mesh answer: `.data` (file bytes), `.format` (stl, obj, ply, glb), `.vertices` (n, 3)
    float64 (float32 values for stl and glb), `.triangles` (m, 3) int64 indices."""

    def __init__(self, data, fmt):
        self.data, self.format = data, fmt
        self.vertices, self.triangles = _parse_mesh(data, fmt)

    def save(self, path):
        with open(path, "wb") as f:
            f.write(self.data)


def _parse_glb(data):
    # glTF 2.0 binary as tpps writes it: JSON chunk, BIN chunk, one triangle primitive.
    magic, version, length = struct.unpack_from("<4sII", data, 0)
    if magic != b"glTF" or version != 2 or length != len(data):
        raise ValueError("not a glTF 2.0 binary file")
    jlen, _ = struct.unpack_from("<I4s", data, 12)
    doc = json.loads(data[20:20 + jlen])
    if not doc.get("meshes"):
        return np.zeros((0, 3)), np.zeros((0, 3), dtype=np.int64)
    bin_ = data[28 + jlen:]
    prim = doc["meshes"][0]["primitives"][0]

    def accessor(i, dtype, width):
        a = doc["accessors"][i]
        view = doc["bufferViews"][a["bufferView"]]
        start = view.get("byteOffset", 0) + a.get("byteOffset", 0)
        return np.frombuffer(bin_, dtype, a["count"] * width, start).reshape(a["count"], width)

    verts = accessor(prim["attributes"]["POSITION"], "<f4", 3).astype(np.float64)
    return verts, accessor(prim["indices"], "<u4", 1).reshape(-1, 3).astype(np.int64)


def _parse_mesh(data, fmt):
    if fmt == "glb":
        return _parse_glb(data)
    if fmt == "stl":
        n = int(np.frombuffer(data, "<u4", 1, 80)[0])
        rec = np.frombuffer(data, np.dtype([("n", "<f4", 3), ("v", "<f4", (3, 3)), ("a", "<u2")]), n, 84)
        verts, inverse = np.unique(rec["v"].reshape(-1, 3), axis=0, return_inverse=True)
        return verts.astype(np.float64), inverse.reshape(-1, 3)
    if fmt == "obj":
        v, f = [], []
        for line in data.decode().splitlines():
            if line.startswith("v "):
                v.append([float(x) for x in line.split()[1:4]])
            elif line.startswith("f "):
                f.append([int(x) - 1 for x in line.split()[1:4]])
        return np.array(v, dtype=np.float64).reshape(-1, 3), np.array(f, dtype=np.int64).reshape(-1, 3)
    end = data.index(b"end_header\n") + len(b"end_header\n")
    header = data[:end].decode().split("\n")
    nv = int(next(h for h in header if h.startswith("element vertex")).split()[2])
    nf = int(next(h for h in header if h.startswith("element face")).split()[2])
    verts = np.frombuffer(data, "<f8", 3 * nv, end).reshape(nv, 3)
    faces = np.frombuffer(data, np.dtype([("k", "u1"), ("i", "<u4", 3)]), nf, end + 24 * nv)["i"]
    return verts.copy(), faces.astype(np.int64)
