#!/usr/bin/env python3
"""Shear stress against shear displacement of a direct shear run (DIR/shear.csv -> DIR/shear.png),
or of every run of a direct_shear scenario (DIR/*/shear.csv -> DIR/shear.png, one curve each).
Needs python3-matplotlib; without it the scenario carries on without the plot.
Usage: plot_shear.py DIR"""
import glob
import os
import sys

import sandglass_plot as sp


def read(path):
    rows = sp.read_csv(path)
    col = lambda k: [float(r[k]) for r in rows]
    return col("shear_displacement"), col("shear_stress"), col("normal_stress"), col(
        "vertical_displacement")


def main():
    d = sp.arguments(__doc__, 1, 1)[0]
    plt = sp.pyplot()
    one = os.path.join(d, "shear.csv")
    files = [one] if os.path.exists(one) else sorted(glob.glob(os.path.join(d, "*", "shear.csv")))
    if not files:
        print("plot_shear.py: no shear.csv in " + d, file=sys.stderr)
        return 1
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(6.4, 6.4), sharex=True,
                                 gridspec_kw={"height_ratios": [2, 1]})
    for f in files:
        u, tau, sigma, dz = read(f)
        label = os.path.basename(os.path.dirname(os.path.abspath(f)))
        a1.plot([x * 1e3 for x in u], [t / 1e3 for t in tau], lw=1, label=label)
        a2.plot([x * 1e3 for x in u], [z * 1e3 for z in dz], lw=1, label=label)
    a1.set_ylabel("shear stress (kPa)")
    a2.set_ylabel("vertical displacement (mm)")
    a2.set_xlabel("shear displacement (mm)")
    a1.grid(alpha=0.3)
    a2.grid(alpha=0.3)
    a1.legend(fontsize=7)
    a1.set_title("direct shear")
    fig.tight_layout()
    fig.savefig(os.path.join(d, "shear.png"), dpi=120)
    return 0


if __name__ == "__main__":
    sys.exit(main())
