#!/usr/bin/python3
"""Closing speeds of bead pairs about to touch, from a run's VTK snapshots (needs numpy).

usage: impact_speeds.py [--gap F] [--after T] [--until T] RUN_DIR [RUN_DIR ...]

For every snapshot (RUN_DIR/vtk/particles_*.vtu, the times from RUN_DIR/particles.pvd) between
--after and --until seconds (default: all; the hourglass's t0_s and te_s bound its discharge),
every pair whose surface gap is between 0 and F times the smaller
radius (default 0.1) and that is closing (relative velocity along the line of centres < 0) gives
its closing speed |v_n|: the speed it will strike at, to within what gravity adds over that gap.
Prints one JSON object per run: the count and the 10th, 50th and 90th percentiles and the mean
(m/s). The estimator of the impact speeds the overlap_history adhesion sees (docs/study.md).
"""
import glob
import json
import math
import re
import sys
import xml.etree.ElementTree as ET

import numpy as np


def arrays(path):
    """The point coordinates and the named point arrays of an ASCII .vtu file."""
    root = ET.parse(path).getroot()
    out = {}
    for da in root.iter("DataArray"):
        name = da.get("Name") or "points"
        ncomp = int(da.get("NumberOfComponents", "1"))
        values = np.array(da.text.split(), dtype=float) if da.text and da.text.strip() else \
            np.zeros(0)
        out[name] = values.reshape(-1, ncomp) if ncomp > 1 else values
    return out


def snapshot_times(run_dir):
    """{file name: time} from particles.pvd, empty where it is missing."""
    try:
        root = ET.parse(f"{run_dir}/particles.pvd").getroot()
    except (OSError, ET.ParseError):
        return {}
    return {ds.get("file").split("/")[-1]: float(ds.get("timestep")) for ds in root.iter("DataSet")}


def closing_speeds(a, gap_fraction):
    x, v, r = a["points"], a["velocity"], a["radius"]
    n = len(r)
    if n < 2:
        return np.zeros(0)
    d = x[:, None, :] - x[None, :, :]
    dist = np.sqrt((d * d).sum(axis=2))
    iu = np.triu_indices(n, 1)
    dist = dist[iu]
    gap = dist - (r[:, None] + r[None, :])[iu]
    rmin = np.minimum(r[:, None], r[None, :])[iu]
    near = (gap > 0.0) & (gap < gap_fraction * rmin)
    if not near.any():
        return np.zeros(0)
    i, j = iu[0][near], iu[1][near]
    nvec = (x[i] - x[j]) / dist[near][:, None]
    vn = ((v[i] - v[j]) * nvec).sum(axis=1)
    return -vn[vn < 0.0]


def main():
    args = sys.argv[1:]
    gap_fraction, after, until = 0.1, -math.inf, math.inf
    while args and args[0].startswith("--"):
        if args[0] == "--gap" and len(args) > 1:
            gap_fraction, args = float(args[1]), args[2:]
        elif args[0] == "--after" and len(args) > 1:
            after, args = float(args[1]), args[2:]
        elif args[0] == "--until" and len(args) > 1:
            until, args = float(args[1]), args[2:]
        else:
            print(__doc__, file=sys.stderr)
            return 2
    if not args:
        print(__doc__, file=sys.stderr)
        return 2
    for run in args:
        times = snapshot_times(run)
        speeds = []
        for f in sorted(glob.glob(f"{run}/vtk/particles_*.vtu")):
            name = f.split("/")[-1]
            t = times.get(name)
            if t is not None and not after <= t <= until:
                continue
            speeds.append(closing_speeds(arrays(f), gap_fraction))
        s = np.concatenate(speeds) if speeds else np.zeros(0)
        row = {"run": run, "n": int(s.size), "gap_fraction": gap_fraction}
        if s.size:
            p10, p50, p90 = np.percentile(s, [10, 50, 90])
            row.update({"p10_m_per_s": float(p10), "median_m_per_s": float(p50),
                        "p90_m_per_s": float(p90), "mean_m_per_s": float(s.mean())})
        print(json.dumps(row))
    return 0


if __name__ == "__main__":
    sys.exit(main())
