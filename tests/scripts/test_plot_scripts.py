"""The plotting scripts (scripts/plot_*.py) and the module they share (scripts/sandglass_plot.py):
each script draws its PNG from a small synthetic output folder, and without matplotlib each one
exits with the module's NO_MATPLOTLIB after one line on stderr (the engine's side of both:
tests/unit/run/plot_test.cpp)."""

import json
import math
import os
import re
import subprocess
import sys
import textwrap

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
SCRIPTS = os.path.join(ROOT, "scripts")
sys.path.insert(0, SCRIPTS)

import sandglass_plot as sp  # noqa: E402

try:
    import matplotlib  # noqa: F401

    HAVE_MATPLOTLIB = True
except ImportError:
    HAVE_MATPLOTLIB = False
needs_matplotlib = pytest.mark.skipif(not HAVE_MATPLOTLIB, reason="no python3-matplotlib")


def write(path, text):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        f.write(textwrap.dedent(text))


def particles_csv(out, times=(0.0, 0.1), n=12, part=False):
    rows = ["time,id,x,y,z,vx,vy,vz,wx,wy,wz,radius,material"]
    for t in times:
        for k in range(n):
            x, y, z = 1e-3 * (k % 4), 1e-3 * (k % 3 - 1), 1e-3 * (1 + k // 4) - 0.1 * t * 1e-3
            rows.append(f"{t},{k},{x},{y},{z},0,0,{-t},0,0,0,{0.4e-3 + 1e-5 * k},0")
    write(os.path.join(out, "particles.csv" + (".part" if part else "")), "\n".join(rows) + "\n")


def particles_vtk(out, n=12):
    pts = " ".join(f"{1e-3 * (k % 4)} {1e-4 * (k % 3 - 1)} {1e-3 * (1 + k // 4)}" for k in range(n))
    rad = " ".join(str(0.4e-3) for _ in range(n))
    write(os.path.join(out, "vtk", "particles_000001.vtu"), f"""\
        <?xml version="1.0"?>
        <VTKFile type="UnstructuredGrid" version="0.1" byte_order="LittleEndian">
        <UnstructuredGrid><Piece NumberOfPoints="{n}" NumberOfCells="{n}">
        <Points><DataArray type="Float64" NumberOfComponents="3" format="ascii">{pts}</DataArray></Points>
        <PointData><DataArray type="Float64" Name="radius" format="ascii">{rad}</DataArray></PointData>
        </Piece></UnstructuredGrid></VTKFile>
        """)
    write(os.path.join(out, "particles.pvd"), """\
        <?xml version="1.0"?>
        <VTKFile type="Collection" version="0.1"><Collection>
        <DataSet timestep="0" part="0" file="vtk/particles_000000.vtu"/>
        <DataSet timestep="1" part="0" file="vtk/particles_000001.vtu"/>
        </Collection></VTKFile>
        """)


def heap_out(out):
    rows = ["view,x_m,height_m,used_left,used_right,fit_left_m,fit_right_m"]
    for view in ("x", "y"):
        for k in range(-5, 6):
            x = 1e-3 * k
            h = 5e-3 - 0.5 * abs(x) if k != 5 else math.nan
            rows.append(f"{view},{x},{h},{int(k < 0)},{int(k > 0)},{5e-3 + 0.5 * x},{5e-3 - 0.5 * x}")
    write(os.path.join(out, "heap_profile.csv"), "\n".join(rows) + "\n")
    write(os.path.join(out, "summary.json"), json.dumps({
        "angle_of_repose_deg": 26.6, "angle_of_repose_left_deg": 26.5,
        "angle_of_repose_right_deg": 26.7, "angle_of_repose_front_deg": 26.4,
        "angle_of_repose_back_deg": 26.8}))
    particles_vtk(out)
    return ["heap_profile.png"]


def mould_out(out):
    rows = ["z_low_m,z_high_m,packing_fraction"]
    rows += [f"{1e-3 * k},{1e-3 * (k + 1)},{0.55 + 0.01 * k}" for k in range(5)]
    write(os.path.join(out, "mould_profile.csv"), "\n".join(rows) + "\n")
    write(os.path.join(out, "summary.json"), json.dumps({
        "packing_fraction": 0.57, "core_packing_fraction": 0.58, "bulk_density_g_per_cm3": 2.2}))
    particles_vtk(out)
    return ["mould_profile.png"]


def hourglass_out(out):
    rows = ["time,mass_upper_g,mass_lower_g,flip_angle_deg"]
    rows += [f"{0.1 * k},{max(0.0, 2 - 0.2 * k)},{min(2.0, 0.2 * k)},{min(180, 60 * k)}"
             for k in range(12)]
    write(os.path.join(out, "hourglass.csv"), "\n".join(rows) + "\n")
    heap = ["x_m,top_m,use,fit_m"]
    uses = ["wall", "left", "left", "apex", "right", "right", "wall"]
    for k, use in enumerate(uses):
        x = 1e-3 * (k - 3)
        heap.append(f"{x},{-0.03 - 0.3 * abs(x)},{use},{-0.03 - 0.3 * abs(x) if use in ('left', 'right') else 'nan'}")
    write(os.path.join(out, "hourglass_heap.csv"), "\n".join(heap) + "\n")
    return ["hourglass.png"]


def shear_csv(path, scale=1.0):
    rows = ["time,shear_displacement,shear_stress,normal_stress,vertical_displacement,packing_fraction"]
    rows += [f"{0.01 * k},{1e-4 * k},{scale * 1e3 * math.tanh(k / 5)},{5e3},{1e-6 * k},0.6"
             for k in range(20)]
    write(path, "\n".join(rows) + "\n")


def shear_out(out):
    shear_csv(os.path.join(out, "shear.csv"))
    return ["shear.png"]


def shear_scenario_out(out):
    for k, name in enumerate(("dense_2kPa", "dense_4kPa")):
        shear_csv(os.path.join(out, name, "shear.csv"), 1 + k)
    return ["shear.png"]


def study_out(out):
    cols = ["G", "target_g_per_s", "sweep_rate_g_per_s", "sweep_rate_sd_g_per_s", "sweep_aor_deg",
            "sweep_aor_sd_deg", "f_adh", "f_adh_unc", "calibrated_rate_g_per_s",
            "calibrated_rate_sem_g_per_s", "calibrated_aor_deg", "F_N", "F_unc_N",
            "validation_rate_g_per_s", "validation_aor_deg"]
    rows = [",".join(cols)]
    for G in (0.063, 0.5, 1.0):
        rows.append(",".join(str(v) for v in (G, 15 * G ** 0.58, 16 * G ** 0.58, 0.3, 30 - 3 * G, 0.5,
                                              20 * G, 2, 15 * G ** 0.58, 0.1, 29, 7e-6 * G, 1e-6,
                                              15 * G ** 0.58, 29)))
    write(os.path.join(out, "levels.csv"), "\n".join(rows) + "\n")
    write(os.path.join(out, "study.json"), json.dumps({
        "targets": {"mode": "absolute", "alpha": 15.41, "beta": 0.0836, "scale": 1, "points": [],
                    "angle_of_repose": [[1.0, 30.0, 1.0]]},
        "force_fit": {"ok": True, "a_N": 7e-6, "b_N": 1e-7, "r2": 0.99},
        "calibration": [{"range": [5, 150]}], "pair": "two beads"}))
    return ["fig_aor.png", "fig_rate.png", "fig_force.png", "fig_fadh.png"]


def study_laws_out(out):
    """A study with `laws:`: study.json's laws as the engine writes them (a fitted one, one
    with no value, a null level)."""
    pngs = study_out(out)
    with open(os.path.join(out, "study.json")) as f:
        st = json.load(f)
    lv = [{"g": G, "q": G ** 0.58 * 1.02, "q_stderr": 0.01, "target": G ** 0.5836}
          for G in (0.063, 0.17, 0.5)]
    st["laws"] = [
        {"name": "linear", "parameter": "b", "value": 1e-7, "rank": 1, "levels": lv,
         "quantity": "v(G) / v(1 G)"},
        {"name": "all jammed", "parameter": "fraction", "value": None, "rank": 0, "levels": []},
        {"name": "a null", "parameter": "coefficient", "value": 0.01, "rank": 2,
         "levels": lv + [{"g": 0.75, "q": None, "q_stderr": None, "target": 0.85}]},
    ]
    write(os.path.join(out, "study.json"), json.dumps(st))
    return pngs + ["fig_laws.png"]


def sweep_out(out):
    points = []
    for a in (0.1, 0.3):
        for g in ("{model: none}", "{model: constant}"):
            points.append({"values": {"scenario.flip_duration": a, "interactions[0].adhesion": g},
                           "rate": 10 * a, "rate_stderr": 0.1, "jammed": int(a > 0.2)})
    write(os.path.join(out, "study.json"), json.dumps({
        "name": "flip", "keys": ["rate"], "points": points,
        "grid": [{"path": "scenario.flip_duration", "values": [0.1, 0.3]},
                 {"path": "interactions[0].adhesion",
                  "values": ["{model: none}", "{model: constant}"]}]}))
    return ["sweep_rate.png"]


def run_out(out):
    particles_csv(out)
    return ["run.png"]


def snapshots_out(out):
    particles_csv(out, part=True)  # a run still going: particles.csv.part
    write(os.path.join(out, "walls.vtp"), """\
        <VTKFile type="PolyData"><PolyData><Piece>
        <Points><DataArray type="Float64" NumberOfComponents="3" format="ascii">
        -0.01 0 0 0.01 0 0 0.01 0 -0.002 -0.01 0 -0.002</DataArray></Points>
        <Polys><DataArray type="Int64" Name="connectivity" format="ascii">0 1 2 3</DataArray>
        <DataArray type="Int64" Name="offsets" format="ascii">4</DataArray></Polys>
        </Piece></PolyData></VTKFile>
        """)
    return ["snap.png"]


# script, the output folder's maker, the arguments after OUT (PNG paths relative to OUT)
CASES = {
    "run": ("plot_run.py", run_out, []),
    "snapshots": ("plot_snapshots.py", snapshots_out, ["{out}/snap.png", "0", "0.1"]),
    "heap": ("plot_heap.py", heap_out, []),
    "mould": ("plot_heap.py", mould_out, []),
    "hourglass": ("plot_hourglass.py", hourglass_out, ["0.2", "0.9", "2.1", "17"]),
    "hourglass_no_numbers": ("plot_hourglass.py", hourglass_out, []),
    "shear": ("plot_shear.py", shear_out, []),
    "shear_scenario": ("plot_shear.py", shear_scenario_out, []),
    "study": ("plot_study.py", study_out, []),
    "study_laws": ("plot_study.py", study_laws_out, []),
    "sweep": ("plot_sweep.py", sweep_out, []),
}


def run_script(script, out, args, env=None):
    argv = [sys.executable, os.path.join(SCRIPTS, script), str(out)]
    argv += [a.format(out=out) for a in args]
    return subprocess.run(argv, capture_output=True, text=True, env=env, timeout=120)


def without_matplotlib(tmp_path):
    """An environment whose python3 cannot import matplotlib: a package of that name first on
    PYTHONPATH that refuses to load."""
    fake = tmp_path / "no_matplotlib" / "matplotlib"
    fake.mkdir(parents=True)
    (fake / "__init__.py").write_text('raise ImportError("matplotlib made unavailable by a test")\n')
    env = dict(os.environ)
    env["PYTHONPATH"] = str(fake.parent)
    return env


@needs_matplotlib
@pytest.mark.parametrize("case", sorted(CASES))
def test_each_script_draws_its_png(case, tmp_path):
    script, make, args = CASES[case]
    out = tmp_path / "out"
    pngs = make(str(out))
    r = run_script(script, out, args)
    assert r.returncode == 0, r.stderr
    for png in pngs:
        path = out / png
        assert path.exists(), f"{script} drew no {png}: {r.stderr}"
        with open(path, "rb") as f:
            assert f.read(8) == b"\x89PNG\r\n\x1a\n"


@pytest.mark.parametrize("script", sorted({c[0] for c in CASES.values()}))
def test_without_matplotlib_each_script_says_so_and_exits_no_matplotlib(script, tmp_path):
    out = tmp_path / "out"
    case = next(c for c in CASES.values() if c[0] == script)
    case[1](str(out))
    r = run_script(script, out, case[2], env=without_matplotlib(tmp_path))
    assert r.returncode == sp.NO_MATPLOTLIB
    lines = r.stderr.strip().splitlines()
    assert lines == [f"{script}: python3-matplotlib is missing "
                     "(apt-get install python3-matplotlib); no figure"]
    assert not [p for p in os.listdir(out) if p.endswith(".png")]


@pytest.mark.parametrize("script", sorted({c[0] for c in CASES.values()}))
def test_no_arguments_is_the_usage_and_exit_2(script):
    r = subprocess.run([sys.executable, os.path.join(SCRIPTS, script)], capture_output=True,
                       text=True, timeout=60)
    assert r.returncode == 2
    assert "usage" in r.stderr.lower()


def test_the_engine_knows_the_no_matplotlib_code():
    with open(os.path.join(ROOT, "src", "sandglass", "run", "plot.hpp")) as f:
        m = re.search(r"kNoMatplotlib = (\d+);", f.read())
    assert m and int(m.group(1)) == sp.NO_MATPLOTLIB
    assert sp.NO_MATPLOTLIB not in (0, 1, 2)  # success, a Python error, usage


def test_every_script_is_compiled_in():
    with open(os.path.join(ROOT, "src", "sandglass", "CMakeLists.txt")) as f:
        text = f.read()
    listed = set(re.search(r"foreach\(script ([^)]*)\)", text).group(1).split())
    on_disk = {f for f in os.listdir(SCRIPTS) if f.startswith("plot_") and f.endswith(".py")}
    assert listed == on_disk | {"sandglass_plot.py"}


def test_readers(tmp_path):
    out = str(tmp_path)
    assert sp.summary(out) == {}
    write(os.path.join(out, "summary.json"), '{"a": 1.5}')
    assert sp.summary(out) == {"a": 1.5}
    with pytest.raises(OSError):
        sp.read_json(os.path.join(out, "none.json"))

    assert sp.number("2.5") == 2.5
    assert math.isnan(sp.number("")) and math.isnan(sp.number(None)) and math.isnan(sp.number("x"))
    write(os.path.join(out, "t.csv"), "a,b\n1,x\n2,3\n")
    rows = sp.read_csv(os.path.join(out, "t.csv"))
    assert rows == [{"a": "1", "b": "x"}, {"a": "2", "b": "3"}]
    b = sp.column(rows, "b")
    assert math.isnan(b[0]) and b[1] == 3.0
    assert all(math.isnan(v) for v in sp.column(rows, "missing"))

    assert sp.probe_series(out, "m") == ([], [])
    write(os.path.join(out, "probes.csv.part"), "time,probe,value\n0,m,1\n0,n,5\n0.5,m,2\n")
    assert sp.probe_series(out, "m") == ([0.0, 0.5], [1.0, 2.0])
    assert sp.probe_series(out, "none") == ([], [])

    particles_csv(out, times=(0.0, 0.2), n=3, part=True)
    rec = sp.particle_records(out)
    assert sorted(rec) == [0.0, 0.2] and len(rec[0.2]) == 3
    particles_csv(out, times=(0.3,), n=2)  # the finished file wins over the .part
    assert sorted(sp.particle_records(out)) == [0.3]

    assert sp.last_particles(out) is None
    particles_vtk(out, n=5)
    x, y, z, r = sp.last_particles(out)
    assert len(x) == len(y) == len(z) == len(r) == 5 and r[0] == 0.4e-3
