"""Independent STL / OBJ / PLY readers for the mesh tests (stdlib only): -> (vertices, triangles)."""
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


def read_mesh(data, fmt):
    return {"stl": read_stl, "obj": read_obj, "ply": read_ply}[fmt](data)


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
