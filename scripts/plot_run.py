#!/usr/bin/python3
"""Figure of a sandglass run: side view of the last record and the bed's settling history.

usage: scripts/plot_run.py OUT_DIR [PNG]   (reads OUT_DIR/particles.csv; needs python3-matplotlib)
"""
import csv
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import PatchCollection  # noqa: E402
from matplotlib.patches import Circle  # noqa: E402


def main():
    out = sys.argv[1]
    png = sys.argv[2] if len(sys.argv) > 2 else f"{out}/run.png"
    records = defaultdict(list)
    with open(f"{out}/particles.csv") as f:
        for row in csv.DictReader(f):
            records[float(row["time"])].append(row)
    times = sorted(records)
    last = records[times[-1]]

    fig, (ax0, ax1) = plt.subplots(1, 2, figsize=(10, 4.8), gridspec_kw={"width_ratios": [1, 1.3]})
    circles, colours = [], []
    for r in sorted(last, key=lambda r: float(r["y"])):
        circles.append(Circle((1e3 * float(r["x"]), 1e3 * float(r["z"])), 1e3 * float(r["radius"])))
        colours.append(1e6 * 2 * float(r["radius"]))
    pc = PatchCollection(circles, cmap="viridis", edgecolor="k", linewidth=0.2)
    pc.set_array(colours)
    ax0.add_collection(pc)
    ax0.autoscale_view()
    ax0.set_aspect("equal")
    ax0.set_xlabel("x (mm)")
    ax0.set_ylabel("z (mm)")
    ax0.set_title(f"side view at t = {times[-1]:.3g} s")
    fig.colorbar(pc, ax=ax0, label="diameter (um)", shrink=0.8)

    mean_speed, top = [], []
    for t in times:
        rows = records[t]
        sp = [(float(r["vx"]) ** 2 + float(r["vy"]) ** 2 + float(r["vz"]) ** 2) ** 0.5 for r in rows]
        z = sorted(1e3 * float(r["z"]) for r in rows)
        mean_speed.append(sum(sp) / len(sp))
        top.append(z[int(0.99 * (len(z) - 1))])
    ax1.plot(times, mean_speed, "b-", label="mean speed")
    ax1.set_xlabel("time (s)")
    ax1.set_ylabel("mean speed (m/s)", color="b")
    ax2 = ax1.twinx()
    ax2.plot(times, top, "r--", label="99th percentile centre height")
    ax2.set_ylabel("99th percentile centre height (mm)", color="r")
    ax1.set_title(f"{len(last)} particles settling")
    fig.tight_layout()
    fig.savefig(png, dpi=110)
    print(png)


if __name__ == "__main__":
    main()
