#!/usr/bin/env python3
"""What the Python module costs on top of the engine: a call of sim.step(1) against the step
itself, and reading records at 1e5 particles.

    PYTHONPATH=build/release/python python3 bench/python_overhead.py [--n 100000] [--reps 3]

Prints, best of --reps: the engine's step time (sim.step(K) once, per step), the time per
sim.step(1) call in a loop of K calls, their difference (the call's overhead), the time of a live
view (sim.positions), of Run.particles() (particles.csv, 14 digits), of Run.particles() from the
VTK records, and of Run.final_state() (the checkpoint). Measure on a quiet machine and say what
else ran.
"""

import argparse
import os
import tempfile
import time

import sandglass as sg

CASE = """\
time: {{end: 1 s, step: auto, rayleigh_fraction: 0.2}}
gravity: [0, 0, -9.80665]
materials:
  alumina: {{density: 3827 kg/m^3, youngs_modulus: 20 MPa, poisson_ratio: 0.3}}
interactions:
  - materials: [alumina, alumina]
    restitution: 0.38
    static_friction: 0.34
    dynamic_friction: 0.34
    rolling: {{model: type_c, coefficient: 0.13, damping: 0.3}}
    adhesion: {{model: constant, fraction: 0.015, distance: 10 nm, gravity: case}}
fill:
  - material: alumina
    radii: [0.12 mm, 0.13 mm]
    mass_fractions: [0.5, 0.5]
    min: [{lo} mm, {lo} mm, 0.2 mm]
    max: [{hi} mm, {hi} mm, {top} mm]
    spacing: 0.3 mm
    jitter: 0.01 mm
    seed: 3
walls:
  - {{type: plane, material: alumina, point: [0, 0, 0], normal: [0, 0, 1]}}
output: {{interval: {interval} s, particles_csv: true, contacts_csv: false, vtk: true}}
checkpoint: {{interval: 10 s}}
"""


def case_text(n, interval):
    # a lattice of spacing 0.3 mm: side s mm holds (s / 0.3)^2 columns; 30 layers
    layers = 30
    side = 0.3 * (n / layers) ** 0.5
    return CASE.format(lo=-side / 2, hi=side / 2, top=0.2 + 0.3 * layers, interval=interval)


def best(f, reps):
    out = []
    for _ in range(reps):
        t0 = time.perf_counter()
        f()
        out.append(time.perf_counter() - t0)
    return min(out)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--n", type=int, default=100000)
    ap.add_argument("--reps", type=int, default=3)
    ap.add_argument("--steps", type=int, default=200)
    args = ap.parse_args()
    d = tempfile.mkdtemp(prefix="sg-pybench-")
    path = os.path.join(d, "case.yaml")
    with open(path, "w") as f:
        f.write(case_text(args.n, 1.0))
    case = sg.load_case(path)
    n = case.n_particles
    k = args.steps
    print(f"sandglass {sg.build_version}: {n} particles, dt {case.time_step:.3g} s, "
          f"{k} steps per sample, best of {args.reps}")
    sim = sg.Simulation(case, out=os.path.join(d, "live"), threads=1)
    sim.step(k)  # warm up: first neighbour builds, page faults
    whole = best(lambda: sim.step(k), args.reps) / k
    ones = best(lambda: [sim.step(1) for _ in range(k)], args.reps) / k
    print(f"engine step (sim.step({k}) / {k}):  {1e6 * whole:10.2f} us")
    print(f"sim.step(1) per call:             {1e6 * ones:10.2f} us")
    print(f"overhead of a call:               {1e6 * (ones - whole):10.2f} us "
          f"({100 * (ones - whole) / whole:.2f} % of a step)")
    def views():
        for _ in range(1000):
            sim.positions

    view = best(views, args.reps) / 1000
    print(f"sim.positions (a view):           {1e6 * view:10.2f} us")
    sim.finish()
    # records: a short run with two records (t = 0 and the end), read back
    with open(path, "w") as f:
        f.write(case_text(args.n, 1.0).replace("end: 1 s", f"end: {20 * case.time_step} s"))
    run = sg.run(path, out=os.path.join(d, "rec"), threads=1)
    t_csv = best(lambda: run.particles(), args.reps)
    t_csv0 = best(lambda: run.particles(time=0.0), args.reps)
    noc = sg.run(path, out=os.path.join(d, "vtk"), threads=1, set={"output.particles_csv": False})
    t_vtk = best(lambda: noc.particles(), args.reps)
    t_ck = best(lambda: run.final_state(), args.reps)
    size = os.path.getsize(os.path.join(d, "rec", "particles.csv")) / 1e6
    print(f"Run.particles() particles.csv:    {1e3 * t_csv:10.1f} ms (2 records, {size:.1f} MB)")
    print(f"Run.particles(time=0):            {1e3 * t_csv0:10.1f} ms")
    print(f"Run.particles() from VTK:         {1e3 * t_vtk:10.1f} ms (1 record read)")
    print(f"Run.final_state() checkpoint:     {1e3 * t_ck:10.1f} ms")


if __name__ == "__main__":
    main()
