#!/usr/bin/python3
"""Figure of an hourglass scenario run: mass in the two parts against time (with t0, te and the
Eq. 2 rate) and the heap in the lower part seen from the side with its fitted flank lines.

usage: scripts/plot_hourglass.py OUT_DIR [T0 TE RATE AOR]
  reads OUT_DIR/hourglass.csv and OUT_DIR/hourglass_heap.csv, writes OUT_DIR/hourglass.png
  (sandglass calls it after a run with analysis: {type: hourglass}; needs python3-matplotlib)
"""
import math
import sys

import sandglass_plot as sp


def main():
    args = sp.arguments(__doc__, 1, 5)
    out = args[0]
    t0, te, rate, aor = (sp.number(a) for a in (args[1:5] + ["nan"] * 4)[:4])
    plt = sp.pyplot()
    rows = sp.read_csv(f"{out}/hourglass.csv")
    t, up, low, ang = (sp.column(rows, k) for k in ("time", "mass_upper_g", "mass_lower_g",
                                                   "flip_angle_deg"))
    heap = [(sp.number(r["x_m"]), sp.number(r["top_m"]), r["use"], sp.number(r["fit_m"]))
            for r in sp.read_csv(f"{out}/hourglass_heap.csv")]

    fig, (ax0, ax1) = plt.subplots(1, 2, figsize=(11, 4.5))
    ax0.plot(t, up, label="upper part")
    ax0.plot(t, low, label="lower part")
    ax0.set_xlabel("time (s)")
    ax0.set_ylabel("mass (g)")
    axr = ax0.twinx()
    axr.plot(t, ang, color="0.6", lw=0.8, ls="--", label="flip angle")
    axr.set_ylabel("flip angle (deg)")
    for x, name in ((t0, "t0"), (te, "te")):
        if math.isfinite(x):
            ax0.axvline(x, color="k", lw=0.8)
            ax0.text(x, ax0.get_ylim()[1], f" {name}", va="top")
    ax0.set_title(f"Eq. 2: {rate:.3g} g/s" if math.isfinite(rate) else "mass against time")
    ax0.legend(loc="center right")

    colours = {"left": "tab:blue", "right": "tab:orange", "apex": "tab:red", "wall": "0.6"}
    for use, c in colours.items():
        xs = [1e3 * h[0] for h in heap if h[2] == use]
        zs = [1e3 * h[1] for h in heap if h[2] == use]
        if xs:
            ax1.plot(xs, zs, "o", color=c, ms=4, label=f"surface ({use})")
    for use in ("left", "right"):
        pts = [(1e3 * h[0], 1e3 * h[3]) for h in heap if h[2] == use and math.isfinite(h[3])]
        if pts:
            ax1.plot([p[0] for p in pts], [p[1] for p in pts], "-", color=colours[use], lw=1.5)
    ax1.set_xlabel("x (mm)")
    ax1.set_ylabel("heap top z (mm)")
    ax1.set_aspect("equal", adjustable="datalim")
    ax1.set_title(f"heap after discharge: AoR {aor:.3g} deg" if math.isfinite(aor) else "heap")
    ax1.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(f"{out}/hourglass.png", dpi=120)


if __name__ == "__main__":
    sys.exit(main())
