#!/usr/bin/env python3
"""A Simulation stepped from Python with a probe of its own: taps on a poured bed.

    PYTHONPATH=build/release/python python3 examples/python/tap_density.py \
        [--taps 5] [--speed 0.15] [--out out/python-taps] [--png taps.png]

The built-in default case (1,539 alumina beads poured into a 20 mm box) settles; then each tap
gives every bead an upward speed (set_velocities: the kick is booked as external work, so the
energy balance stays closed) and the bed settles again. After each settling a probe computed
here from the live arrays (no file read) gives the bed's packing fraction in a core region away
from the walls and its height. The tapped bed compacts: the packing fraction grows with the taps.
"""

import argparse
import os

import numpy as np

import sandglass as sg


def core_packing(sim, margin=3e-3):
    """Solid fraction of the beads whose centres lie in the bed's core: |x|, |y| < 10 mm - margin,
    z from margin to the bed's top minus margin (the top: 95th percentile of z + r)."""
    x, r = sim.positions, sim.radii
    top = np.percentile(x[:, 2] + r, 95)
    half = 10e-3 - margin
    inside = (np.abs(x[:, 0]) < half) & (np.abs(x[:, 1]) < half) & \
             (x[:, 2] > margin) & (x[:, 2] < top - margin)
    volume = (2 * half) ** 2 * (top - 2 * margin)
    return np.sum(4.0 / 3.0 * np.pi * r[inside] ** 3) / volume, top


def settle(sim, limit, ke_per_bead=1e-11, chunk=500):
    """Step until the kinetic energy per bead falls below ke_per_bead (J) or time reaches limit."""
    while sim.time < limit:
        sim.step(chunk)
        v, w, m = sim.velocities, sim.angular_velocities, sim.masses
        ke = 0.5 * np.sum(m * np.sum(v * v, axis=1)) + 0.2 * np.sum(
            m * sim.radii ** 2 * np.sum(w * w, axis=1))
        if ke / sim.n_particles < ke_per_bead:
            return


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--taps", type=int, default=5)
    ap.add_argument("--speed", type=float, default=0.15, help="upward speed of a tap (m/s)")
    ap.add_argument("--out", default="out/python-taps")
    ap.add_argument("--png", default=None)
    ap.add_argument("--threads", type=int, default=1)
    args = ap.parse_args()

    per_tap = 0.2  # s of simulated time at most for a tap to settle
    case = sg.load_case(set={"time.end": 0.3 + per_tap * args.taps, "output.interval": 0.05})
    rows = []
    with sg.Simulation(case, out=args.out, threads=args.threads) as sim:
        settle(sim, 0.3)
        phi, top = core_packing(sim)
        rows.append((0, sim.time, phi, top))
        print(f"poured: t = {sim.time:.3f} s, core packing {phi:.4f}, bed top {1e3 * top:.2f} mm")
        for k in range(1, args.taps + 1):
            v = sim.velocities.copy()
            v[:, 2] += args.speed
            sim.set_velocities(v)
            settle(sim, sim.time + per_tap)
            phi, top = core_packing(sim)
            rows.append((k, sim.time, phi, top))
            e = sim.energy()
            print(f"tap {k}: t = {sim.time:.3f} s, core packing {phi:.4f}, bed top "
                  f"{1e3 * top:.2f} mm (balance {e['balance']:.2e} J of "
                  f"{e['external_work']:.2e} J put in)")
    os.makedirs(args.out, exist_ok=True)
    csv = os.path.join(args.out, "taps.csv")
    with open(csv, "w") as f:
        f.write("tap,time_s,core_packing_fraction,bed_top_m\n")
        for r in rows:
            f.write("{},{:.6g},{:.6g},{:.6g}\n".format(*r))
    print(f"table: {csv}")
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib is missing (apt-get install python3-matplotlib): no figure")
        return
    t = np.array(rows)
    fig, ax = plt.subplots(figsize=(5, 3.5))
    ax.plot(t[:, 0], t[:, 2], "o-")
    ax.set_xlabel("taps")
    ax.set_ylabel("core packing fraction")
    ax.set_title(f"tapped bed, {args.speed:g} m/s per tap")
    fig.tight_layout()
    png = args.png or os.path.join(args.out, "taps.png")
    fig.savefig(png, dpi=120)
    print(f"figure: {png}")


if __name__ == "__main__":
    main()
