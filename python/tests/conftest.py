"""Fixtures of the Python module's tests: small cases written into a temporary folder, and the
command-line binary the module is compared against (SANDGLASS_CLI, set by CTest)."""

import os
import textwrap

import pytest

# A pour of 60 beads into a 6 mm box: about 800 steps, a fraction of a second.
SMALL_CASE = textwrap.dedent("""\
    time: {end: 8 ms, step: auto, rayleigh_fraction: 0.2}
    gravity: [0, 0, -9.80665]
    materials:
      alumina: {density: 3827 kg/m^3, youngs_modulus: 20 MPa, poisson_ratio: 0.3}
    interactions:
      - materials: [alumina, alumina]
        restitution: 0.38
        static_friction: 0.34
        dynamic_friction: 0.34
        rolling: {model: type_c, coefficient: 0.13, damping: 0.3}
        adhesion: {model: constant, fraction: 0.015, distance: 10 nm, gravity: case}
    fill:
      - material: alumina
        radii: [0.3 mm, 0.35 mm]
        mass_fractions: [0.5, 0.5]
        min: [-2.5 mm, -2.5 mm, 0.5 mm]
        max: [2.5 mm, 2.5 mm, 6 mm]
        spacing: 0.9 mm
        jitter: 0.05 mm
        seed: 3
    walls:
      - {type: plane, material: alumina, point: [0, 0, 0], normal: [0, 0, 1]}
      - {type: plane, material: alumina, point: [-3 mm, 0, 0], normal: [1, 0, 0]}
      - {type: plane, material: alumina, point: [3 mm, 0, 0], normal: [-1, 0, 0]}
      - {type: plane, material: alumina, point: [0, -3 mm, 0], normal: [0, 1, 0]}
      - {type: plane, material: alumina, point: [0, 3 mm, 0], normal: [0, -1, 0]}
    output:
      directory: out
      interval: 1 ms
      particles_csv: true
      contacts_csv: false
      vtk: true
    checkpoint: {interval: 2 ms}
    """)


@pytest.fixture
def small_case(tmp_path):
    p = tmp_path / "small.yaml"
    p.write_text(SMALL_CASE)
    return p


@pytest.fixture
def long_case(tmp_path):
    """The small case run for 2 s of simulated time (about 200,000 steps): a step call that
    lasts seconds, for the GIL and Ctrl-C tests."""
    p = tmp_path / "long.yaml"
    p.write_text(SMALL_CASE.replace("end: 8 ms", "end: 2 s").replace("interval: 1 ms",
                                                                      "interval: 0.5 s")
                 .replace("interval: 2 ms}", "interval: 1 s}"))
    return p


@pytest.fixture(scope="session")
def cli():
    path = os.environ.get("SANDGLASS_CLI")
    if not path:
        here = os.path.dirname(os.path.abspath(__file__))
        path = os.path.join(here, "..", "..", "build", "release", "sandglass")
    if not os.access(path, os.X_OK):
        pytest.skip(f"no sandglass binary at {path} (set SANDGLASS_CLI)")
    return path
