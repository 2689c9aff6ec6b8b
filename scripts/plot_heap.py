#!/usr/bin/python3
"""Figures of the heap scenarios (fails soft: without matplotlib it says so and exits 0).

usage: scripts/plot_heap.py OUT_DIR
  OUT_DIR/heap_profile.csv  (repose)            -> OUT_DIR/heap_profile.png: the side-view surface
                                                   and the fitted flank lines, both views
  OUT_DIR/mould_profile.csv (min_bulk_density)  -> OUT_DIR/mould_profile.png: packing fraction
                                                   per height in the mould, with the mean
Both figures add a side view (a slice |y| < 2 mean radii) of the last particles record in
OUT_DIR/particles.pvd. Numbers in the titles come from OUT_DIR/summary.json when it has them.
"""
import csv
import json
import math
import os
import re
import sys


def summary(out):
    try:
        with open(os.path.join(out, "summary.json")) as f:
            return json.load(f)
    except (OSError, ValueError):
        return {}


def num(s):
    try:
        v = float(s)
        return v if math.isfinite(v) else None
    except ValueError:
        return None


def last_particles(out):
    """(x, y, z, radius) lists of the last record of OUT/particles.pvd, or None."""
    try:
        pvd = open(os.path.join(out, "particles.pvd")).read()
        files = re.findall(r'file="([^"]+)"', pvd)
        text = open(os.path.join(out, files[-1])).read()
    except (OSError, IndexError):
        return None
    arrays = {}
    for head, body in re.findall(r"<DataArray([^>]*)>(.*?)</DataArray>", text, re.S):
        m = re.search(r'Name="([^"]+)"', head)
        arrays[m.group(1) if m else "points"] = body.split()
    pts = [float(v) for v in arrays.get("points", [])]
    rad = [float(v) for v in arrays.get("radius", [])]
    return pts[0::3], pts[1::3], pts[2::3], rad


def side_view(ax, out, title):
    """Beads in a slice |y| < 2 mean radii, seen along y (mm)."""
    from matplotlib.collections import PatchCollection
    from matplotlib.patches import Circle

    p = last_particles(out)
    if not p or not p[3]:
        ax.set_visible(False)
        return
    x, y, z, r = p
    rm = sum(r) / len(r)
    circles = [Circle((a * 1e3, c * 1e3), d * 1e3) for a, b, c, d in zip(x, y, z, r)
               if abs(b) < 2 * rm]
    ax.add_collection(PatchCollection(circles, facecolor="tan", edgecolor="0.3", lw=0.3))
    ax.autoscale_view()
    ax.set_aspect("equal")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("z (mm)")
    ax.set_title(title, fontsize=9)


def heap(plt, out, s):
    rows = list(csv.DictReader(open(os.path.join(out, "heap_profile.csv"))))
    fig, axes = plt.subplots(3, 1, figsize=(7, 9))
    side_view(axes[2], out, "side view of the final heap (slice |y| < 2 mean radii)")
    for ax, view, names in zip(axes, ("x", "y"), (("left", "right"), ("front", "back"))):
        r = [q for q in rows if q["view"] == view]
        x = [float(q["x_m"]) * 1e3 for q in r]
        h = [num(q["height_m"]) for q in r]
        ax.plot([a for a, b in zip(x, h) if b is not None], [b * 1e3 for b in h if b is not None],
                ".", color="0.5", label="surface (highest bead top per bin)")
        for side, col in (("left", "tab:blue"), ("right", "tab:red")):
            pts = [(a, num(q[f"fit_{side}_m"])) for a, q in zip(x, r) if q[f"used_{side}"] == "1"]
            if pts:
                ax.plot([p[0] for p in pts], [p[1] * 1e3 for p in pts], "-", color=col, lw=2,
                        label=f"fit, {names[0 if side == 'left' else 1]}")
        a0 = s.get(f"angle_of_repose_{names[0]}_deg")
        a1 = s.get(f"angle_of_repose_{names[1]}_deg")
        if a0 is not None and a1 is not None:
            ax.set_title(f"seen along {'y' if view == 'x' else 'x'}: {names[0]} {a0:.1f} deg, "
                         f"{names[1]} {a1:.1f} deg")
        ax.set_ylabel("height (mm)")
        ax.set_aspect("equal", adjustable="datalim")
        ax.legend(fontsize=7, loc="upper right")
    axes[1].set_xlabel("position along the view's axis (mm)")
    if "angle_of_repose_deg" in s:
        fig.suptitle(f"angle of repose {s['angle_of_repose_deg']:.1f} deg")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "heap_profile.png"), dpi=120)


def mould(plt, out, s):
    rows = list(csv.DictReader(open(os.path.join(out, "mould_profile.csv"))))
    z = [0.5 * (float(q["z_low_m"]) + float(q["z_high_m"])) * 1e3 for q in rows]
    phi = [float(q["packing_fraction"]) for q in rows]
    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(10, 5))
    side_view(ax2, out, "side view at the end (slice |y| < 2 mean radii)")
    ax.plot(phi, z, "o-", label="slice of the mould")
    if "packing_fraction" in s:
        ax.axvline(s["packing_fraction"], color="k", ls="--", label="whole mould")
    if "core_packing_fraction" in s:
        ax.axvline(s["core_packing_fraction"], color="tab:green", ls=":", label="core")
    ax.set_xlabel("packing fraction")
    ax.set_ylabel("height above the mould's floor (mm)")
    if "bulk_density_g_per_cm3" in s:
        ax.set_title(f"bulk density {s['bulk_density_g_per_cm3']:.3f} g/cm3 "
                     f"(packing {s['packing_fraction']:.3f})")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "mould_profile.png"), dpi=120)


def main():
    if len(sys.argv) < 2:
        print(__doc__)
        return 2
    out = sys.argv[1]
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("plot_heap.py: python3-matplotlib is not installed; no figure", file=sys.stderr)
        return 0
    s = summary(out)
    done = False
    if os.path.exists(os.path.join(out, "heap_profile.csv")):
        heap(plt, out, s)
        done = True
    if os.path.exists(os.path.join(out, "mould_profile.csv")):
        mould(plt, out, s)
        done = True
    if not done:
        print(f"plot_heap.py: no heap_profile.csv or mould_profile.csv in {out}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
