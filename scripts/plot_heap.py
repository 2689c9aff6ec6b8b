#!/usr/bin/python3
"""Figures of the heap scenarios (needs python3-matplotlib).

usage: scripts/plot_heap.py OUT_DIR
  OUT_DIR/heap_profile.csv  (repose)            -> OUT_DIR/heap_profile.png: the side-view surface
                                                   and the fitted flank lines, both views
  OUT_DIR/mould_profile.csv (min_bulk_density)  -> OUT_DIR/mould_profile.png: packing fraction
                                                   per height in the mould, with the mean
Both figures add a side view (a slice |y| < 2 mean radii) of the last particles record in
OUT_DIR/particles.pvd. Numbers in the titles come from OUT_DIR/summary.json when it has them.
"""
import math
import os
import sys

import sandglass_plot as sp


def side_view(ax, out, title):
    """Beads in a slice |y| < 2 mean radii, seen along y (mm)."""
    p = sp.last_particles(out)
    if not p or not p[3]:
        ax.set_visible(False)
        return
    x, y, z, r = p
    rm = sum(r) / len(r)
    keep = [k for k in range(len(r)) if abs(y[k]) < 2 * rm]
    sp.draw_beads(ax, [x[k] for k in keep], [z[k] for k in keep], [r[k] for k in keep],
                  facecolor="tan", edgecolor="0.3", lw=0.3)
    sp.frame_side_view(ax, title, fontsize=9)


def heap(plt, out, s):
    rows = sp.read_csv(os.path.join(out, "heap_profile.csv"))
    fig, axes = plt.subplots(3, 1, figsize=(7, 9))
    side_view(axes[2], out, "side view of the final heap (slice |y| < 2 mean radii)")
    for ax, view, names in zip(axes, ("x", "y"), (("left", "right"), ("front", "back"))):
        r = [q for q in rows if q["view"] == view]
        x = [float(q["x_m"]) * 1e3 for q in r]
        h = [sp.number(q["height_m"]) for q in r]
        top = [(a, b) for a, b in zip(x, h) if math.isfinite(b)]
        ax.plot([a for a, b in top], [b * 1e3 for a, b in top], ".", color="0.5",
                label="surface (highest bead top per bin)")
        for side, col in (("left", "tab:blue"), ("right", "tab:red")):
            pts = [(a, sp.number(q[f"fit_{side}_m"])) for a, q in zip(x, r)
                   if q[f"used_{side}"] == "1"]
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
    rows = sp.read_csv(os.path.join(out, "mould_profile.csv"))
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
    out = sp.arguments(__doc__, 1, 1)[0]
    plt = sp.pyplot()
    s = sp.summary(out)
    done = False
    if os.path.exists(os.path.join(out, "heap_profile.csv")):
        heap(plt, out, s)
        done = True
    if os.path.exists(os.path.join(out, "mould_profile.csv")):
        mould(plt, out, s)
        done = True
    if not done:
        print(f"plot_heap.py: no heap_profile.csv or mould_profile.csv in {out}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
