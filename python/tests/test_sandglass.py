"""The Python module against its contract (README "Python"), and against the command line."""

import json
import os
import re
import signal
import subprocess
import threading
import time

import numpy as np
import pytest

import sandglass as sg


def cli_run(cli, *args):
    return subprocess.run([cli, *map(str, args)], capture_output=True, text=True)


# --- the interface -------------------------------------------------------------------------


def test_version_is_the_engines():
    assert re.fullmatch(r"\d+\.\d+\.\d+", sg.__version__)
    assert sg.build_version.startswith(sg.__version__ + " (")


def test_import_needs_no_numpy_until_arrays_are_made():
    # the package's own modules import NumPy lazily, so `import sandglass` works in an
    # interpreter without it (arrays then fail at first use, with NumPy's ImportError)
    code = ("import sys; sys.modules['numpy'] = None; import sandglass as sg; "
            "print(sg.__version__)")
    env = dict(os.environ)
    r = subprocess.run([os.sys.executable, "-c", code], capture_output=True, text=True, env=env)
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == sg.__version__


def test_load_case_validates_and_applies_overrides(small_case):
    c = sg.load_case(small_case)
    assert c.n_particles > 20
    assert c.n_walls == 5
    assert c.time_step > 0 and c.end_time == pytest.approx(8e-3, rel=1e-12)
    assert c.gravity == pytest.approx((0.0, 0.0, -9.80665))
    c2 = sg.load_case(small_case, set={"time.end": "4 ms", "gravity": [0, 0, -1.62]})
    assert c2.end_time == pytest.approx(4e-3, rel=1e-12)
    assert c2.gravity == pytest.approx((0.0, 0.0, -1.62))
    p = c.particles()
    assert p["position"].shape == (c.n_particles, 3)
    assert np.all(np.diff(p["id"]) > 0)


def test_default_case_is_the_built_in_pour():
    c = sg.load_case()
    assert c.n_particles == 1539
    assert c.file == "<built-in default case>"


def test_expand_prints_what_the_cli_prints(small_case, cli):
    sets = {"time.end": "2 ms"}
    r = cli_run(cli, "expand", small_case, "--set", "time.end=2 ms")
    assert r.returncode == 0, r.stderr
    assert sg.expand(small_case, set=sets) == r.stdout


def test_run_gives_summary_records_and_series(small_case, tmp_path):
    run = sg.run(small_case, out=tmp_path / "r", threads=1)
    s = run.summary
    assert s["status"] == "completed"
    assert s["steps"] > 100
    n = s["n_particles"]
    p = run.particles()
    assert p["time"] == s["simulated_time"]  # the end: the first step at or past time.end
    assert p["time"] == pytest.approx(8e-3, abs=s["time_step"])
    for k, shape, dtype in (("id", (n,), np.int64), ("position", (n, 3), np.float64),
                            ("velocity", (n, 3), np.float64),
                            ("angular_velocity", (n, 3), np.float64),
                            ("radius", (n,), np.float64), ("material", (n,), np.int32)):
        assert p[k].shape == shape, k
        assert p[k].dtype == dtype, k
    # SI units: radii of 0.3 and 0.35 mm, every bead inside the 6 mm box and above the floor
    assert set(np.round(p["radius"] * 1e6).astype(int)) <= {300, 350}
    assert np.all(np.abs(p["position"][:, :2]) < 3e-3)
    assert np.all(p["position"][:, 2] > 0.0)
    assert np.all(p["material"] == 0)
    # the record nearest a time, and the record times
    times = run.record_times()
    assert times[0] == 0.0 and len(times) == s["records"]
    q = run.particles(time=3.4e-3)
    assert q["time"] == pytest.approx(3e-3, abs=s["time_step"])  # records fall on steps
    assert q["time"] in times
    # any CSV output as columns; the balance closes to the integrator's error
    e = run.series("energy")
    assert set(e) >= {"time", "kinetic", "gravitational", "dissipated", "balance"}
    assert np.max(np.abs(e["balance"])) < 1e-3 * np.max(e["gravitational"] - e["gravitational"][-1])
    with pytest.raises(FileNotFoundError, match="energy"):
        run.series("no_such")


def test_particles_from_vtk_when_the_csv_is_off(small_case, tmp_path):
    a = sg.run(small_case, out=tmp_path / "csv").particles(time=5e-3)
    b = sg.run(small_case, out=tmp_path / "vtk", set={"output.particles_csv": False})
    assert not os.path.exists(tmp_path / "vtk" / "particles.csv")
    pb = b.particles(time=5e-3)
    assert pb["time"] == a["time"]
    np.testing.assert_array_equal(pb["id"], a["id"])
    np.testing.assert_array_equal(pb["material"], a["material"])
    for k in ("position", "velocity", "angular_velocity", "radius"):  # 10 digits against 14
        np.testing.assert_allclose(pb[k], a[k], rtol=1e-9, atol=1e-12 * np.max(np.abs(a[k])))


# --- same numbers as the command line -------------------------------------------------------


@pytest.mark.parametrize("threads", [1, 2])
def test_simulation_stepped_in_pieces_gives_the_cli_bits(small_case, tmp_path, cli, threads):
    r = cli_run(cli, "run", small_case, "--out", tmp_path / "cli", "--threads", threads, "--quiet")
    assert r.returncode == 0, r.stderr
    sim = sg.Simulation(sg.load_case(small_case), out=tmp_path / "py", threads=threads)
    cuts = [1, 7, 100, 3, 250]
    k = 0
    while not sim.done:
        sim.step(cuts[k % len(cuts)])
        k += 1
    order = np.argsort(sim.ids)
    x = sim.positions[order]
    sim.finish()
    ref = sg.Run(tmp_path / "cli").final_state()
    assert x.tobytes() == ref["position"].tobytes()
    for name in ("particles.csv", "energy.csv", "walls.csv"):
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name
    a = json.loads((tmp_path / "py" / "summary.json").read_text())
    b = json.loads((tmp_path / "cli" / "summary.json").read_text())
    for key in ("steps", "n_particles", "kinetic_energy", "neighbor_rebuilds", "records"):
        assert a[key] == b[key], key


def test_run_until_stops_at_the_first_step_at_or_past_t(small_case, tmp_path):
    sim = sg.Simulation(small_case, out=tmp_path / "u")
    dt = sim.time_step
    sim.run_until(2.5e-3)
    assert sim.time >= 2.5e-3 - 0.5 * dt and sim.time < 2.5e-3 + 0.5 * dt
    assert sim.run_until(1e-3) == 0  # already past
    assert sim.run() ["status"] == "completed"
    assert sim.done and sim.finished
    with pytest.raises(sg.RunError, match="closed"):
        sim.step(1)


# --- the live arrays --------------------------------------------------------------------


def test_live_arrays_are_read_only_views(small_case, tmp_path):
    sim = sg.Simulation(small_case, out=tmp_path / "v")
    n = sim.n_particles
    for name, shape, dtype in (("ids", (n,), np.int64), ("positions", (n, 3), np.float64),
                               ("velocities", (n, 3), np.float64),
                               ("angular_velocities", (n, 3), np.float64),
                               ("forces", (n, 3), np.float64), ("torques", (n, 3), np.float64),
                               ("radii", (n,), np.float64), ("masses", (n,), np.float64),
                               ("materials", (n,), np.int32)):
        a = getattr(sim, name)
        assert a.shape == shape and a.dtype == dtype, name
        assert not a.flags.writeable, name
        assert not a.flags.owndata, name  # a view of the engine's array
        assert np.shares_memory(a, getattr(sim, name)), name  # no copy per access
    with pytest.raises(ValueError):
        sim.positions[0, 0] = 1.0
    # mass from radius and density (SI): m = 4/3 pi r^3 rho
    np.testing.assert_allclose(sim.masses, 4.0 / 3.0 * np.pi * sim.radii**3 * 3827.0, rtol=1e-12)
    # forces at rest on the lattice: gravity, N
    np.testing.assert_allclose(sim.forces[:, 2], -9.80665 * sim.masses, rtol=1e-9)
    # views see the state of their step
    sim.step(50)
    ids = sim.ids.copy()
    z = sim.positions[:, 2]
    # falling beads: every one lower than at t = 0, by about g t^2 / 2 before contacts
    before = dict(zip(sg.load_case(small_case).particles()["id"],
                      sg.load_case(small_case).particles()["position"][:, 2]))
    drop = np.array([before[i] for i in ids]) - z
    t = sim.time
    assert np.median(drop) == pytest.approx(0.5 * 9.80665 * t * t, rel=0.05)


def test_wall_forces_balance_the_weight_at_rest(small_case, tmp_path):
    sim = sg.Simulation(sg.load_case(small_case, set={"time.end": "150 ms"}), out=tmp_path / "w")
    sim.run_until(0.15)
    assert sim.energy()["kinetic"] < 1e-3 * sim.energy()["dissipated"]  # at rest
    w = sim.wall_forces()
    assert w["force"].shape == (5, 3) and w["torque"].shape == (5, 3)
    weight = 9.80665 * np.sum(sim.masses)
    # settled: the floor carries the bed's weight (the particles push it down, -z); the side
    # walls carry what friction hangs on them (adhesion is off against walls: none here)
    total = -np.sum(w["force"][:, 2])
    assert total == pytest.approx(weight, rel=0.02)
    assert -w["force"][0, 2] > 0.5 * weight
    sim.finish()


def test_setters_change_state_and_keep_the_balance(small_case, tmp_path):
    sim = sg.Simulation(small_case, out=tmp_path / "s")
    sim.step(20)
    b0 = sim.energy()["balance"]
    v = sim.velocities.copy()
    v[:, 0] += 0.05
    sim.set_velocities(v)
    np.testing.assert_array_equal(sim.velocities, v)
    e = sim.energy()
    assert e["external_work"] > 0
    assert e["balance"] == pytest.approx(b0, abs=1e-15)
    w = np.zeros((sim.n_particles, 3))
    w[:, 1] = 3.0
    sim.set_angular_velocities(w)
    np.testing.assert_array_equal(sim.angular_velocities, w)
    x = sim.positions.copy()
    x[:, 2] += 1e-4  # lift the bed 0.1 mm
    sim.set_positions(x)
    np.testing.assert_array_equal(sim.positions, x)
    assert sim.energy()["balance"] == pytest.approx(b0, abs=1e-12)
    sim.step(10)
    with pytest.raises(ValueError, match=r"\(N, 3\)"):
        sim.set_velocities(np.zeros(3))
    with pytest.raises(sg.RunError, match="rows given"):
        sim.set_velocities(np.zeros((2, 3)))


# --- checkpoints ------------------------------------------------------------------------


def test_checkpoint_and_resume_from_python_is_bit_identical(small_case, tmp_path):
    whole = sg.Simulation(small_case, out=tmp_path / "whole")
    whole.run()
    a = sg.Simulation(small_case, out=tmp_path / "a")
    a.run_until(3e-3)
    a.checkpoint(tmp_path / "fork")
    a.run()
    b = sg.Simulation.resume(tmp_path / "fork")
    assert b.time == pytest.approx(3e-3, abs=b.time_step)
    assert b.directory == str(tmp_path / "fork")
    b.run()
    ref = sg.Run(tmp_path / "whole").final_state()
    for d in ("a", "fork"):
        got = sg.Run(tmp_path / d).final_state()
        assert got["position"].tobytes() == ref["position"].tobytes(), d
        assert got["velocity"].tobytes() == ref["velocity"].tobytes(), d
        assert (tmp_path / d / "particles.csv").read_bytes() == \
            (tmp_path / "whole" / "particles.csv").read_bytes(), d


def test_resume_of_a_finished_run_is_refused(small_case, tmp_path):
    sg.run(small_case, out=tmp_path / "f")
    with pytest.raises(sg.RunError, match="already reached its end"):
        sg.Simulation.resume(tmp_path / "f")


# --- errors -----------------------------------------------------------------------------


def test_input_error_has_the_cli_message(tmp_path, small_case, cli):
    bad = tmp_path / "bad.yaml"
    bad.write_text(small_case.read_text().replace("restitution: 0.38", "restitution: 0.38\n"
                                                  "    restitutoin: 0.4"))
    line = 1 + bad.read_text().splitlines().index("    restitutoin: 0.4")
    r = cli_run(cli, "check", bad)
    assert r.returncode == 2
    with pytest.raises(sg.InputError) as e:
        sg.load_case(bad)
    assert isinstance(e.value, sg.Error)
    assert r.stderr.strip() == "error: " + str(e.value)
    assert e.value.file == str(bad)
    assert e.value.line == line
    assert "restitutoin" in e.value.key
    assert e.value.reason
    with pytest.raises(sg.InputError):
        sg.run(bad, out=tmp_path / "never")
    assert not os.path.exists(tmp_path / "never" / "summary.json")


def test_bad_override_names_the_set_path(small_case):
    with pytest.raises(sg.InputError) as e:
        sg.load_case(small_case, set={"time.ned": 1})
    assert e.value.line == 0
    assert "time.ned" in str(e.value) or "ned" in e.value.key
    with pytest.raises(TypeError):
        sg.load_case(small_case, set=["time.end=1"])


def test_missing_file_is_an_input_error(tmp_path):
    with pytest.raises(sg.InputError, match="no_such.yaml"):
        sg.load_case(tmp_path / "no_such.yaml")


UNSTABLE = """\
time: {end: 10 ms, step: auto}
materials:
  a: {density: 2500, youngs_modulus: 1 MPa, poisson_ratio: 0.3}
interactions:
  - {materials: [a, a], restitution: 0.5, static_friction: 0.3, dynamic_friction: 0.3}
particles:
  - {material: a, radius: 1 mm, position: [0, 0, 0], velocity: [20, 0, 0]}
  - {material: a, radius: 1 mm, position: [2.2 mm, 0, 0], velocity: [-20, 0, 0]}
output: {interval: 1 ms, vtk: false}
"""


def test_run_error_names_step_time_and_particles(tmp_path, cli):
    case = tmp_path / "unstable.yaml"
    case.write_text(UNSTABLE)
    r = cli_run(cli, "run", case, "--out", tmp_path / "cli", "--quiet")
    assert r.returncode == 3, r.stderr
    with pytest.raises(sg.RunError) as e:
        sg.run(case, out=tmp_path / "py")
    assert isinstance(e.value, sg.Error)
    assert "error: " + str(e.value) in r.stderr
    assert isinstance(e.value.step, int) and e.value.step > 0
    dt = sg.load_case(case).time_step
    assert e.value.time == pytest.approx(e.value.step * dt, rel=1e-5)  # 6 digits in the message
    assert e.value.particle_ids == [0, 1]
    assert json.loads((tmp_path / "py" / "summary.json").read_text())["status"] == "failed"


# --- threads and signals ----------------------------------------------------------------


def test_step_releases_the_gil(long_case, tmp_path):
    sim = sg.Simulation(long_case, out=tmp_path / "g")
    count = [0]
    stop = threading.Event()

    def spin():
        while not stop.is_set():
            count[0] += 1
            time.sleep(0.001)

    t = threading.Thread(target=spin)
    t.start()
    time.sleep(0.01)
    before = count[0]
    t0 = time.perf_counter()
    sim.step(100000)
    elapsed = time.perf_counter() - t0
    ticks = count[0] - before
    stop.set()
    t.join()
    assert elapsed > 0.2, "the step was too short to tell"
    # the thread ticked during the step (about once a millisecond); with the GIL held for the
    # whole call it could tick at most once (at the call's start)
    assert ticks > 50, (ticks, elapsed)


def test_ctrl_c_stops_a_step_with_a_checkpoint(long_case, tmp_path):
    sim = sg.Simulation(long_case, out=tmp_path / "c")
    timer = threading.Timer(0.3, os.kill, args=(os.getpid(), signal.SIGINT))
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        sim.step(10**9)
    timer.join()
    assert 0 < sim.steps < 10**9 and not sim.done
    assert os.path.exists(tmp_path / "c" / "checkpoint.bin")
    assert sim.summary["status"] == "interrupted"
    # the same object goes on, and the checkpoint resumes where it stopped
    at = sim.steps
    assert sim.step(5) == 5
    r = sg.Simulation.resume(tmp_path / "c")
    assert r.steps == at


def test_ctrl_c_stops_a_run_and_it_resumes(long_case, tmp_path):
    timer = threading.Timer(0.3, os.kill, args=(os.getpid(), signal.SIGINT))
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        sg.run(long_case, out=tmp_path / "k")
    timer.join()
    s = json.loads((tmp_path / "k" / "summary.json").read_text())
    assert s["status"] == "interrupted"
    sim = sg.Simulation.resume(tmp_path / "k")
    assert sim.steps == s["steps"]
    # Python's own SIGINT handler is back after the run
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler


# --- studies ----------------------------------------------------------------------------


FAKE_STUDY = ("name: fake study\ncase: case.yaml\nlevels: [0.17, 0.5, 1.0]\n"
              "calibration:\n  - {tolerance: 0.01, max_runs: 8, replicates: 1}\n"
              "centrifuge: {level: 0.5, radius: 0.4 m}\n")


@pytest.fixture
def fake_engine():
    p = os.environ.get("FAKE_ENGINE")
    if not p or not os.access(p, os.X_OK):
        pytest.skip("FAKE_ENGINE (tests/support/fake_engine.cpp) not given")
    return p


def test_study_returns_study_json_as_the_cli_writes_it(tmp_path, cli, fake_engine, monkeypatch):
    (tmp_path / "case.yaml").write_text("scenario: {type: fake}\n")
    (tmp_path / "study.yaml").write_text(FAKE_STUDY)
    monkeypatch.setenv("SANDGLASS_PYTHON", "/nonexistent")  # no figures: faster
    r = cli_run(cli, "study", tmp_path / "study.yaml", "--out", tmp_path / "cli", "--engine",
                fake_engine, "--workers", 2, "--quiet")
    assert r.returncode == 0, r.stderr
    got = sg.study(tmp_path / "study.yaml", out=tmp_path / "py", workers=2, engine=fake_engine)
    ref = json.loads((tmp_path / "cli" / "study.json").read_text())
    for k in ("a", "b", "alpha", "beta", "r2"):
        assert k in ref
        assert got[k] == ref[k], k
    assert got["a"] is not None


def test_study_bad_input_is_an_input_error(tmp_path):
    (tmp_path / "study.yaml").write_text("name: x\ncase: case.yaml\nlevels: [0.5]\nno_such: 1\n")
    (tmp_path / "case.yaml").write_text("scenario: {type: hourglass}\n")
    with pytest.raises(sg.InputError, match="no_such"):
        sg.study(tmp_path / "study.yaml", out=tmp_path / "o")


# --- packaging and examples -------------------------------------------------------------


def test_cmake_install_gives_an_importable_package(tmp_path):
    build = os.environ.get("SANDGLASS_BUILD_DIR")
    if not build:
        pytest.skip("SANDGLASS_BUILD_DIR not given")
    r = subprocess.run(["cmake", "--install", build, "--prefix", str(tmp_path)],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    inits = list(tmp_path.glob("lib/python3*/*-packages/sandglass/__init__.py"))
    assert len(inits) == 1, list(tmp_path.rglob("*"))
    site = inits[0].parent.parent
    code = "import sandglass as sg; print(sg.__file__); print(sg._engine())"
    env = dict(os.environ, PYTHONPATH=str(site))
    r = subprocess.run([os.sys.executable, "-c", code], capture_output=True, text=True, env=env,
                       cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    file, engine = r.stdout.split()
    assert file.startswith(str(site))
    assert engine == str(tmp_path / "bin" / "sandglass")  # the installed engine, not the build's


def test_tap_density_example_runs(tmp_path):
    here = os.path.dirname(os.path.abspath(__file__))
    script = os.path.join(here, "..", "..", "examples", "python", "tap_density.py")
    r = subprocess.run([os.sys.executable, script, "--taps", "1", "--out", str(tmp_path / "t")],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    rows = sg.read_csv(str(tmp_path / "t" / "taps.csv"))
    assert list(rows["tap"]) == [0.0, 1.0]
    assert np.all((rows["core_packing_fraction"] > 0.5) & (rows["core_packing_fraction"] < 0.7))
