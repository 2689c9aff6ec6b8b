"""scripts/impact_speeds.py on synthetic snapshots of known closing speeds: a pair about to touch
and closing counts with its speed along the line of centres; one opening, one too far apart and
one already touching do not; snapshots outside --after/--until are left out."""

import json
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(HERE, "..", "..", "scripts", "impact_speeds.py")


def vtu(path, points, velocities, radii):
    def arr(name, values, n=1):
        comp = f' NumberOfComponents="{n}"' if n > 1 else ""
        text = " ".join(f"{v:.17g}" for row in values for v in (row if n > 1 else [row]))
        return f'<DataArray type="Float64" Name="{name}"{comp} format="ascii">{text}</DataArray>'
    with open(path, "w") as f:
        f.write('<?xml version="1.0"?><VTKFile type="UnstructuredGrid"><UnstructuredGrid>'
                f'<Piece NumberOfPoints="{len(radii)}" NumberOfCells="0"><Points>'
                '<DataArray type="Float64" NumberOfComponents="3" format="ascii">'
                + " ".join(f"{v:.17g}" for p in points for v in p) + "</DataArray></Points>"
                "<PointData>" + arr("radius", radii) + arr("velocity", velocities, 3)
                + "</PointData></Piece></UnstructuredGrid></VTKFile>")


def test_closing_pairs_near_contact_count_with_their_normal_speed(tmp_path):
    run = tmp_path / "run"
    (run / "vtk").mkdir(parents=True)
    R = 1e-3
    # pair A: gap 0.05 R along x, closing at 0.02 m/s along x (and sliding 0.5 m/s along y)
    # pair B: gap 0.05 R, opening; pair C: gap 0.5 R, closing; pair D: overlapping, closing
    pts = [(0, 0, 0), (2 * R + 0.05 * R, 0, 0),
           (0, 1, 0), (2 * R + 0.05 * R, 1, 0),
           (0, 2, 0), (2.5 * R, 2, 0),
           (0, 3, 0), (1.99 * R, 3, 0)]
    vel = [(0.01, 0.25, 0), (-0.01, -0.25, 0),
           (-0.01, 0, 0), (0.01, 0, 0),
           (0.01, 0, 0), (-0.01, 0, 0),
           (0.01, 0, 0), (-0.01, 0, 0)]
    vtu(run / "vtk" / "particles_000000.vtu", pts, vel, [R] * 8)
    vtu(run / "vtk" / "particles_000001.vtu", pts, vel, [R] * 8)
    with open(run / "particles.pvd", "w") as f:
        f.write('<VTKFile type="Collection"><Collection>'
                '<DataSet timestep="0" file="vtk/particles_000000.vtu"/>'
                '<DataSet timestep="1" file="vtk/particles_000001.vtu"/></Collection></VTKFile>')
    out = subprocess.run([sys.executable, SCRIPT, str(run)], capture_output=True, text=True,
                         check=True).stdout
    row = json.loads(out)
    assert row["n"] == 2  # pair A in both snapshots
    assert abs(row["median_m_per_s"] - 0.02) < 1e-12
    out = subprocess.run([sys.executable, SCRIPT, "--after", "0.5", str(run)], capture_output=True,
                         text=True, check=True).stdout
    assert json.loads(out)["n"] == 1
