#!/usr/bin/python3
"""bench/plot.py on a synthetic tpps_bench file: both charts are written, and the
equal-frame-time table puts the tessellation error at the ray method's frame time by
log-log interpolation between the two sweep points around it."""
import json
import math
import os
import subprocess
import sys
import tempfile


def row(method, ms, err, sweep="", n=None):
    return {"scene": "curved", "width": 1920, "height": 1080, "series": method, "method": method, "sweep": sweep,
            "delta": 1e-3, "max_iterations": 100, "tessellation": n, "render_ms": ms,
            "accuracy": None if method == "null" else {"depth": {"t": {"max": err}}}}


def main():
    plot = sys.argv[1]
    rows = [row("null", 5.0, 0.0), row("newton", 100.0, 1e-7),
            row("tessellate", 10.0, 1e-3, "", 32), row("tessellate", 50.0, 1e-5, "tessellation", 128),
            row("tessellate", 200.0, 1e-6, "tessellation", 512)]
    # Embree rows (bench_embree.cpp) carry no delta or max_iterations; their sweep is the chord tolerance.
    for ms, err, sweep, tol in ((20.0, 1e-4, "", 1e-4), (25.0, 1e-5, "tolerance", 1e-5)):
        rows.append({"scene": "curved", "width": 1920, "height": 1080, "series": "embree", "method": "embree",
                     "sweep": sweep, "chord_tolerance": tol, "triangles": 1000, "bvh_ms": 3.0, "tessellation": None,
                     "render_ms": ms, "accuracy": {"depth": {"t": {"max": err}}}})
    stability = {"rows": [{"family": "generic", "method": "newton", "segments": 100, "wrong": 0},
                          {"family": "sliver", "method": "newton", "segments": 100, "wrong": 1}]}
    with tempfile.TemporaryDirectory() as d:
        bench_path, stab_path = os.path.join(d, "bench.json"), os.path.join(d, "stability.json")
        with open(bench_path, "w") as f:
            json.dump({"rows": rows}, f)
        with open(stab_path, "w") as f:
            json.dump(stability, f)
        subprocess.run([sys.executable, plot, bench_path, stab_path, "-o", d], check=True, stdout=subprocess.DEVNULL)
        for name in ("speed_vs_accuracy.png", "stability.png"):
            path = os.path.join(d, name)
            assert os.path.getsize(path) > 10000, name
            with open(path, "rb") as f:
                assert f.read(8) == b"\x89PNG\r\n\x1a\n", name
        with open(os.path.join(d, "equal-time.md")) as f:
            table = f.read()
    # 100 ms lies between 50 ms (1e-5) and 200 ms (1e-6): halfway in log time, so 10^-5.5.
    newton = [line for line in table.splitlines() if "| newton |" in line]
    assert len(newton) == 1, table
    cells = [c.strip() for c in newton[0].strip("|").split("|")]
    expected = 10 ** -5.5
    assert cells[5] == "128–512", cells
    assert math.isclose(float(cells[6]), expected, rel_tol=0.02), cells
    assert cells[7] == f"{expected / 1e-7:.2g}×", cells
    embree = [line for line in table.splitlines() if "| embree (1000 triangles, BVH 3 ms apart) |" in line]
    assert len(embree) == 1, table  # the default row only; the sweep point is drawn, not tabled
    print("ok")


if __name__ == "__main__":
    main()
