#!/usr/bin/python3
"""Side views (x-z) of a sandglass run at chosen times, coloured by speed.

usage: scripts/plot_snapshots.py OUT_DIR PNG TIME [TIME ...]
Reads OUT_DIR/particles.csv (or particles.csv.part while a run is going); needs python3-matplotlib.
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import PatchCollection  # noqa: E402
from matplotlib.patches import Circle  # noqa: E402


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
    fig, axes = plt.subplots(1, len(picks), figsize=(3.0 * len(picks), 5.2), squeeze=False)
    for ax, t in zip(axes[0], picks):
        circles, speed = [], []
        for r in records[t]:
            circles.append(Circle((1e3 * float(r["x"]), 1e3 * float(r["z"])), 1e3 * float(r["radius"])))
            speed.append((float(r["vx"]) ** 2 + float(r["vy"]) ** 2 + float(r["vz"]) ** 2) ** 0.5)
        pc = PatchCollection(circles, cmap="plasma", linewidth=0)
        pc.set_array(speed)
        pc.set_clim(0, 0.3)
        ax.add_collection(pc)
        ax.set_xlim(-40, 40)
        ax.set_ylim(-42, 42)
        ax.set_aspect("equal")
        ax.set_title(f"t = {t:.2f} s")
        ax.set_xlabel("x (mm)")
    axes[0][0].set_ylabel("z (mm)")
    fig.colorbar(pc, ax=axes[0].tolist(), label="speed (m/s)", shrink=0.7)
    fig.savefig(png, dpi=100)
    print(png)


if __name__ == "__main__":
    main()
