"""Independent STL / OBJ / PLY / GLB readers for the mesh tests (stdlib only): -> (vertices, triangles)."""
import struct


def read_stl(data):
    (n,) = struct.unpack_from("<I", data, 80)
    assert len(data) == 84 + 50 * n, f"STL size {len(data)} != 84 + 50*{n}"
    verts, index, tris = [], {}, []
    for t in range(n):
        vals = struct.unpack_from("<12f", data, 84 + 50 * t)
        tri = []
        for c in range(3):
            p = vals[3 + 3 * c: 6 + 3 * c]
            if p not in index:  # STL has no indices: the same float triple is the same vertex
                index[p] = len(verts)
                verts.append(p)
            tri.append(index[p])
        tris.append(tuple(tri))
    return verts, tris


def read_obj(data):
    verts, tris = [], []
    for line in data.decode().splitlines():
        f = line.split()
        if not f or f[0].startswith("#"):
            continue
        if f[0] == "v":
            verts.append(tuple(float(x) for x in f[1:4]))
        elif f[0] == "f":
            assert len(f) == 4, line
            tris.append(tuple(int(x.split("/")[0]) - 1 for x in f[1:]))
    return verts, tris


def read_ply(data):
    end = data.index(b"end_header\n") + len(b"end_header\n")
    header = data[:end].decode().splitlines()
    assert header[0] == "ply" and header[1] == "format binary_little_endian 1.0", header[:2]
    nv = nf = 0
    for h in header:
        if h.startswith("element vertex"):
            nv = int(h.split()[2])
        if h.startswith("element face"):
            nf = int(h.split()[2])
    assert "property double x" in header and "property list uchar uint vertex_indices" in header
    off = end
    verts = [struct.unpack_from("<3d", data, off + 24 * i) for i in range(nv)]
    off += 24 * nv
    tris = []
    for _ in range(nf):
        (k,) = struct.unpack_from("<B", data, off)
        assert k == 3
        tris.append(struct.unpack_from("<3I", data, off + 1))
        off += 13
    assert off == len(data)
    return verts, tris


def read_glb(data):
    """glTF 2.0 binary: the 12-byte header, a JSON chunk, a BIN chunk; one triangle
    primitive (float32 VEC3 POSITION, uint32 indices)."""
    import json
    magic, version, length = struct.unpack_from("<4sII", data, 0)
    assert magic == b"glTF" and version == 2 and length == len(data), (magic, version, length, len(data))
    jlen, jtype = struct.unpack_from("<I4s", data, 12)
    assert jtype == b"JSON" and jlen % 4 == 0, (jtype, jlen)
    doc = json.loads(data[20:20 + jlen])
    blen, btype = struct.unpack_from("<I4s", data, 20 + jlen)
    assert btype == b"BIN\0" and blen % 4 == 0 and 28 + jlen + blen == len(data), (btype, blen)
    bin_ = data[28 + jlen:28 + jlen + blen]
    assert doc["asset"]["version"] == "2.0" and doc["buffers"][0]["byteLength"] <= blen
    (prim,) = doc["meshes"][0]["primitives"]
    assert prim.get("mode", 4) == 4, prim

    def accessor(i, fmt, comps):
        a = doc["accessors"][i]
        view = doc["bufferViews"][a["bufferView"]]
        off = view.get("byteOffset", 0) + a.get("byteOffset", 0)
        n = a["count"] * comps
        assert off + 4 * n <= view.get("byteOffset", 0) + view["byteLength"]
        return a, struct.unpack_from(f"<{n}{fmt}", bin_, off)

    pa, pos = accessor(prim["attributes"]["POSITION"], "f", 3)
    assert pa["componentType"] == 5126 and pa["type"] == "VEC3"
    verts = [pos[3 * i:3 * i + 3] for i in range(pa["count"])]
    for k in range(3):  # min/max are required and must be the data's own, exactly
        assert pa["min"][k] == min(v[k] for v in verts) and pa["max"][k] == max(v[k] for v in verts), (k, pa)
    ia, idx = accessor(prim["indices"], "I", 1)
    assert ia["componentType"] == 5125 and ia["type"] == "SCALAR" and ia["count"] % 3 == 0
    assert all(i < len(verts) for i in idx)
    return verts, [tuple(idx[i:i + 3]) for i in range(0, len(idx), 3)]


def read_mesh(data, fmt):
    return {"stl": read_stl, "obj": read_obj, "ply": read_ply, "glb": read_glb}[fmt](data)


def check_closed(verts, tris, name):
    """Every edge in exactly two triangles, in opposite directions; no zero-area triangle.
    Returns (volume, area)."""
    directed = {}
    for t in tris:
        assert len(set(t)) == 3, f"{name}: degenerate triangle {t}"
        for a, b in ((t[0], t[1]), (t[1], t[2]), (t[2], t[0])):
            directed[(a, b)] = directed.get((a, b), 0) + 1
    for (a, b), k in directed.items():
        assert k == 1, f"{name}: directed edge {a}->{b} used {k} times (inconsistent orientation)"
        assert directed.get((b, a)) == 1, f"{name}: edge {a}-{b} has one triangle (not watertight)"
    vol = area = 0.0
    for t in tris:
        p, q, r = (verts[i] for i in t)
        u = [q[k] - p[k] for k in range(3)]
        w = [r[k] - p[k] for k in range(3)]
        c = [u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]]
        a = 0.5 * sum(x * x for x in c) ** 0.5
        scale = max(max(abs(x) for x in v) for v in (p, q, r)) or 1.0
        assert a > 1e-14 * scale * scale, f"{name}: zero-area triangle {t}"
        area += a
        vol += (p[0] * (q[1] * r[2] - q[2] * r[1]) - p[1] * (q[0] * r[2] - q[2] * r[0]) +
                p[2] * (q[0] * r[1] - q[1] * r[0])) / 6.0
    return vol, area
