#!/usr/bin/python3
"""Side views (x-z) of a sandglass run at chosen times, coloured by speed.

usage: scripts/plot_snapshots.py OUT_DIR PNG TIME [TIME ...]
Reads OUT_DIR/particles.csv (or particles.csv.part while a run is going); needs python3-matplotlib.
"""
import os
import re
import sys

import sandglass_plot as sp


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
    args = sp.arguments(__doc__, 3)
    out, png = args[0], args[1]
    wanted = [float(t) for t in args[2:]]
    plt = sp.pyplot()
    records = sp.particle_records(out)
    times = sorted(records)
    picks = [min(times, key=lambda t: abs(t - w)) for w in wanted]
    fig, axes = plt.subplots(1, len(picks), figsize=(2.3 * len(picks) + 1.2, 3.3), squeeze=False)
    fig.subplots_adjust(left=0.06, right=0.86, bottom=0.16, top=0.9, wspace=0.08)
    for ax, t in zip(axes[0], picks):
        for poly in wall_polygons(out, t):
            ax.add_patch(plt.Polygon(poly, closed=True, facecolor="0.85", edgecolor="0.6", lw=0.3))
        rows = records[t]
        speed = [(float(r["vx"]) ** 2 + float(r["vy"]) ** 2 + float(r["vz"]) ** 2) ** 0.5
                 for r in rows]
        pc = sp.draw_beads(ax, [float(r["x"]) for r in rows], [float(r["z"]) for r in rows],
                           [float(r["radius"]) for r in rows], speed, cmap="plasma", linewidth=0)
        pc.set_clim(0, 0.3)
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
    sys.exit(main())
