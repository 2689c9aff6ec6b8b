#!/usr/bin/python3
"""Figure of a sandglass run: side view of the last record and the bed's settling history.

usage: scripts/plot_run.py OUT_DIR [PNG]   (reads OUT_DIR/particles.csv; needs python3-matplotlib)
"""
import sys

import sandglass_plot as sp


def main():
    args = sp.arguments(__doc__, 1, 2)
    out = args[0]
    png = args[1] if len(args) > 1 else f"{out}/run.png"
    plt = sp.pyplot()
    records = sp.particle_records(out)
    times = sorted(records)
    last = records[times[-1]]

    fig, (ax0, ax1) = plt.subplots(1, 2, figsize=(10, 4.8), gridspec_kw={"width_ratios": [1, 1.3]})
    beads = sorted(last, key=lambda r: float(r["y"]))
    pc = sp.draw_beads(ax0, [float(r["x"]) for r in beads], [float(r["z"]) for r in beads],
                       [float(r["radius"]) for r in beads],
                       [1e6 * 2 * float(r["radius"]) for r in beads],
                       cmap="viridis", edgecolor="k", linewidth=0.2)
    sp.frame_side_view(ax0, f"side view at t = {times[-1]:.3g} s")
    fig.colorbar(pc, ax=ax0, label="diameter (um)", shrink=0.8)

    mean_speed, top = [], []
    for t in times:
        rows = records[t]
        speed = [(float(r["vx"]) ** 2 + float(r["vy"]) ** 2 + float(r["vz"]) ** 2) ** 0.5 for r in rows]
        z = sorted(1e3 * float(r["z"]) for r in rows)
        mean_speed.append(sum(speed) / len(speed))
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
    sys.exit(main())
