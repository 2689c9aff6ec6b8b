#!/usr/bin/env python3
"""The hourglass at two gravity levels, run from Python, and the masses in both chambers
against time (matplotlib).

    PYTHONPATH=build/release/python python3 examples/python/hourglass_two_levels.py \
        [--levels 1 0.17] [--out out/python-hourglass] [--png hourglass-levels.png]

Each level is the reduced hourglass of the default study (examples/study/hourglass.yaml: the
reference's 6.72 g of Table 1 beads at 6x size, 965 beads), flipped and drained; the run's
hourglass.csv gives the masses, summary.json Eq. 2's mass flow rate. About a minute per level
on one core at 1 G, longer at low G (the discharge takes longer by 1/sqrt(G)).
"""

import argparse
import os

import sandglass as sg

HERE = os.path.dirname(os.path.abspath(__file__))
CASE = os.path.join(HERE, "..", "study", "hourglass.yaml")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--levels", type=float, nargs="+", default=[1.0, 0.17])
    ap.add_argument("--out", default="out/python-hourglass")
    ap.add_argument("--png", default=None, help="figure (default OUT/hourglass-levels.png)")
    ap.add_argument("--threads", type=int, default=1)
    args = ap.parse_args()

    runs = {}
    for g in args.levels:
        out = os.path.join(args.out, f"g{g:g}")
        print(f"G = {g:g}: running into {out} ...", flush=True)
        runs[g] = sg.run(CASE, out=out, set={"scenario.g_level": g}, threads=args.threads)
        s = runs[g].summary
        print(f"  {s['steps']} steps in {s['wall_seconds']:.1f} s; Eq. 2 rate "
              f"{s['mass_flow_rate_g_per_s']:.3g} g/s, angle of repose "
              f"{s['angle_of_repose_deg']:.3g} deg")

    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib is missing (apt-get install python3-matplotlib): no figure")
        return
    fig, ax = plt.subplots(figsize=(7, 4))
    for g, run in runs.items():
        h = run.series("hourglass")
        line, = ax.plot(h["time"], h["mass_upper_g"], label=f"G = {g:g}, upper part")
        ax.plot(h["time"], h["mass_lower_g"], ls="--", color=line.get_color(),
                label=f"G = {g:g}, lower part")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("mass (g)")
    ax.set_title("reduced hourglass (k = 6) drained at two gravity levels")
    ax.legend(fontsize=8)
    fig.tight_layout()
    png = args.png or os.path.join(args.out, "hourglass-levels.png")
    fig.savefig(png, dpi=120)
    print(f"figure: {png}")


if __name__ == "__main__":
    main()
