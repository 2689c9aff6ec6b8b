#!/usr/bin/python3
"""Side views (x-z) of a sandglass run at chosen times, coloured by speed.

usage: scripts/plot_snapshots.py OUT_DIR PNG TIME [TIME ...]
Reads OUT_DIR/particles.csv (or particles.csv.part while a run is going); needs python3-matplotlib.
"""
import csv
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import PatchCollection  # noqa: E402
from matplotlib.patches import Circle  # noqa: E402


def wall_polygons(out, t):
    """x-z polygons of the walls at the record nearest t (walls.pvd series or walls.vtp)."""
    path = f"{out}/walls.vtp"
    if os.path.exists(f"{out}/walls.pvd"):
        sets = re.findall(r'timestep="([^"]+)"[^>]*file="([^"]+)"', open(f"{out}/walls.pvd").read())
        path = f"{out}/" + min(sets, key=lambda s: abs(float(s[0]) - t))[1]
    if not os.path.exists(path):
        return []
    text = open(path).read()
    arrays = re.findall(r"<DataArray[^>]*>(.*?)</DataArray>", text, re.S)
    pts = [float(v) for v in arrays[0].split()]
    conn = [int(v) for v in arrays[1].split()]
    offs = [int(v) for v in arrays[2].split()]
    polys, start = [], 0
    for end in offs:
        polys.append([(1e3 * pts[3 * k], 1e3 * pts[3 * k + 2]) for k in conn[start:end]])
        start = end
    return polys


def main():
    out, png = sys.argv[1], sys.argv[2]
    wanted = [float(t) for t in sys.argv[3:]]
    path = f"{out}/particles.csv"
    if not os.path.exists(path):
        path += ".part"
    records = {}
    with open(path) as f:
        for row in csv.DictReader(f):
            records.setdefault(float(row["time"]), []).append(row)
    times = sorted(records)
    picks = [min(times, key=lambda t: abs(t - w)) for w in wanted]
    fig, axes = plt.subplots(1, len(picks), figsize=(2.3 * len(picks) + 1.2, 3.3), squeeze=False)
    fig.subplots_adjust(left=0.06, right=0.86, bottom=0.16, top=0.9, wspace=0.08)
    for ax, t in zip(axes[0], picks):
        for poly in wall_polygons(out, t):
            ax.add_patch(plt.Polygon(poly, closed=True, facecolor="0.85", edgecolor="0.6", lw=0.3))
        circles, speed = [], []
        for r in records[t]:
            circles.append(Circle((1e3 * float(r["x"]), 1e3 * float(r["z"])), 1e3 * float(r["radius"])))
            speed.append((float(r["vx"]) ** 2 + float(r["vy"]) ** 2 + float(r["vz"]) ** 2) ** 0.5)
        pc = PatchCollection(circles, cmap="plasma", linewidth=0)
        pc.set_array(speed)
        pc.set_clim(0, 0.3)
        ax.add_collection(pc)
        ax.set_xlim(-42, 42)
        ax.set_ylim(-42, 42)
        if ax is not axes[0][0]:
            ax.set_yticklabels([])
        ax.set_aspect("equal")
        ax.set_title(f"t = {t:.2f} s")
        ax.set_xlabel("x (mm)")
    axes[0][0].set_ylabel("z (mm)")
    cax = fig.add_axes([0.88, 0.2, 0.015, 0.6])
    fig.colorbar(pc, cax=cax, label="speed (m/s)")
    fig.savefig(png, dpi=100)
    print(png)


if __name__ == "__main__":
    main()
