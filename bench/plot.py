#!/usr/bin/python3
"""Charts from tpps_bench and tpps stability output (matplotlib, Debian python3-matplotlib).

  python3 bench/plot.py bench/results/bench.json bench/results/stability.json -o bench/results

speed_vs_accuracy.png: ms/frame (1920x1080 when measured, else the largest size) against the
max depth error |t - t_exact| from the oracle (faceted scenes) or the CPU reference (curved ones), both
log; one series per method and Embree (curved scenes: first hits on a tessellation, BVH built
beforehand), parameter sweeps (delta, max_iterations, tessellation N, Embree's chord tolerance)
drawn as lines; the null-shader floor as a dashed line.
equal-time.md: the tessellation baseline's depth error at each ray method's frame time.
stability.png: wrong-segment rate by family x method.
"""
import argparse
import json
import math
import os
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

COLORS = {"exact": "tab:gray", "newton-fd": "tab:red", "newton": "tab:blue", "planes": "tab:green", "march": "tab:purple",
          "tessellate": "tab:orange", "raster-newton": "tab:cyan", "embree": "tab:brown", "null": "black"}


def speed_vs_accuracy(rows, out_path):
    faceted = sorted({r["scene"] for r in rows if r.get("accuracy")})
    size = max(((r["width"], r["height"]) for r in rows), key=lambda s: s[0] * s[1])
    fig, axes = plt.subplots(1, len(faceted), figsize=(6 * len(faceted), 4.5), squeeze=False)
    for ax, scene in zip(axes[0], faceted):
        here = [r for r in rows if r["scene"] == scene and (r["width"], r["height"]) == size]
        series = defaultdict(list)
        for r in here:
            if r["method"] == "null":
                ax.axvline(r["render_ms"], color="black", ls="--", lw=1, label="null shader (floor)")
                continue
            err = max(r["accuracy"]["depth"]["t"]["max"], 1e-9)  # log axis: floor at 1e-9
            series[(r["series"], r["sweep"] or "defaults")].append((r["render_ms"], err, r))
        for (name, sweep), pts in sorted(series.items()):
            color = COLORS.get(name, None)
            if sweep == "defaults":
                for x, y, _ in pts:
                    ax.scatter([x], [y], color=color, s=60, zorder=3, label=f"{name}")
            else:
                base = series.get((name, "defaults"), [])
                line = sorted(pts + base, key=lambda p: p[0])
                ax.plot([p[0] for p in line], [p[1] for p in line], color=color, ls=":", marker="o", ms=4,
                        label=f"{name} sweep: {sweep}")
                for x, y, r in pts:
                    value = {"delta": r.get("delta"), "tessellation": r.get("tessellation"),
                             "tolerance": r.get("chord_tolerance")}.get(sweep, r.get("max_iterations"))
                    ax.annotate(f"{'N' if sweep == 'tessellation' else sweep}={value}", (x, y),
                                fontsize=7, xytext=(3, 3), textcoords="offset points")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel(f"ms / frame at {size[0]}x{size[1]} (llvmpipe)")
        ax.set_ylabel("max |t - t_ref| (exact oracle or CPU reference, 320x240 rays)")
        ax.set_title(scene)
        ax.grid(True, which="both", alpha=0.3)
        handles, labels = ax.get_legend_handles_labels()
        uniq = dict(zip(labels, handles))
        ax.legend(uniq.values(), uniq.keys(), fontsize=7)
    fig.tight_layout()
    fig.savefig(out_path, dpi=110)


def equal_time(rows, out_path):
    """Depth error of the tessellation baseline at each ray method's frame time (log-log
    interpolation along the N sweep), per scene and size: issue 5's "at equal frame time"."""
    lines = ["| scene | size | method | ms/frame | max \\|Δt\\| | tessellate at that time: N | its max \\|Δt\\| | tessellate ÷ method |",
             "|---|---|---|---:|---:|---:|---:|---:|"]
    keys = sorted({(r["scene"], r["width"], r["height"]) for r in rows})
    for scene, w, h in keys:
        here = [r for r in rows if (r["scene"], r["width"], r["height"]) == (scene, w, h) and r.get("accuracy")]
        tess = sorted((r for r in here if r["method"] == "tessellate"), key=lambda r: r["render_ms"])
        if len(tess) < 2:
            continue
        for r in here:
            if r["method"] in ("tessellate", "null") or r["sweep"]:
                continue
            ms, err = r["render_ms"], r["accuracy"]["depth"]["t"]["max"]
            below = [t for t in tess if t["render_ms"] <= ms]
            above = [t for t in tess if t["render_ms"] > ms]
            if below and above:
                a, b = below[-1], above[0]
                f = (math.log(ms) - math.log(a["render_ms"])) / (math.log(b["render_ms"]) - math.log(a["render_ms"]))
                ea, eb = (max(x["accuracy"]["depth"]["t"]["max"], 1e-12) for x in (a, b))
                te = math.exp(math.log(ea) + f * (math.log(eb) - math.log(ea)))
                n = f"{a['tessellation']}–{b['tessellation']}"
            elif above:  # the ray method is faster than the cheapest tessellation measured
                te, n = above[0]["accuracy"]["depth"]["t"]["max"], f"< {above[0]['tessellation']}"
            else:  # slower than the finest tessellation measured: the finest is an upper bound
                te, n = below[-1]["accuracy"]["depth"]["t"]["max"], f"> {below[-1]['tessellation']}"
            ratio = te / max(err, 1e-12)
            name = r["method"] + (f" ({r['triangles']} triangles, BVH {r['bvh_ms']:.0f} ms apart)" if r["method"] == "embree" else "")
            lines.append(f"| {scene} | {w}×{h} | {name} | {ms:.1f} | {err:.2g} | {n} | {te:.2g} | {ratio:.2g}× |")
    with open(out_path, "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))


def stability(rows, out_path):
    families = []
    for r in rows:
        if r["family"] not in families:
            families.append(r["family"])
    methods = []
    for r in rows:
        if r["method"] not in methods:
            methods.append(r["method"])
    width = 0.8 / max(len(methods), 1)
    fig, ax = plt.subplots(figsize=(12, 4.5))
    for k, m in enumerate(methods):
        rate = []
        for f in families:
            row = next((r for r in rows if r["family"] == f and r["method"] == m), None)
            rate.append(100.0 * row["wrong"] / row["segments"] if row and row["segments"] else 0.0)
        xs = [i + k * width for i in range(len(families))]
        ax.bar(xs, rate, width, label=m, color=COLORS.get(m))
    ax.set_xticks([i + 0.4 - width / 2 for i in range(len(families))])
    ax.set_xticklabels(families, rotation=30, ha="right")
    ax.set_ylabel("wrong segments (%)")
    ax.set_title("Stability suite: wrong results by family (ambiguous cases excluded)")
    ax.legend()
    ax.grid(True, axis="y", alpha=0.3)
    fig.tight_layout()
    fig.savefig(out_path, dpi=110)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("bench", help="tpps_bench JSON")
    p.add_argument("stability", nargs="?", help="tpps stability --json output")
    p.add_argument("-o", "--out-dir", default="bench/results")
    a = p.parse_args()
    os.makedirs(a.out_dir, exist_ok=True)
    with open(a.bench) as f:
        rows = json.load(f)["rows"]
    speed_vs_accuracy(rows, os.path.join(a.out_dir, "speed_vs_accuracy.png"))
    equal_time(rows, os.path.join(a.out_dir, "equal-time.md"))
    if a.stability:
        with open(a.stability) as f:
            stability(json.load(f)["rows"], os.path.join(a.out_dir, "stability.png"))
    print("charts written to", a.out_dir)


if __name__ == "__main__":
    main()
