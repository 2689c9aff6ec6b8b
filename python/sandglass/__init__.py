"""sandglass: discrete element simulation of granular material under any gravity, from Python.

The engine runs in this process (no subprocess for a run); runs and steps release the GIL, and
Ctrl-C stops them as it stops the command line: a checkpoint is written, then KeyboardInterrupt
is raised. Units are SI throughout.

    import sandglass as sg
    case = sg.load_case("case.yaml", set={"scenario.g_level": 0.17})
    run = sg.run("case.yaml", out="out/x", threads=2)
    run.summary["steps"], run.particles()["position"].shape, run.series("energy")["balance"]
    with sg.Simulation(case, out="out/live") as sim:
        while not sim.done:
            sim.step(100)
            print(sim.time, sim.velocities[:, 2].mean())

Errors: :class:`InputError` (bad input, the command line's ``FILE:LINE: key 'KEY': REASON``
message) and :class:`RunError` (a guard stopped the run), both subclasses of :class:`Error`.
"""

import json
import os
import shutil

from . import _sandglass as _native
from ._errors import Error, InputError, RunError
from ._results import Run, read_csv

__all__ = [
    "__version__", "Error", "InputError", "RunError", "Case", "Run", "Simulation",
    "load_case", "expand", "run", "study", "read_csv",
]

#: The engine's version and the commit it was built from, as ``sandglass`` records it.
build_version = _native.version
#: The engine's version (major.minor.patch).
__version__ = build_version.split()[0]


def _yaml_value(v):
    """A Python value as the YAML text of a ``--set PATH=VALUE`` override."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return v
    if isinstance(v, (list, tuple, dict)):
        return json.dumps(v, default=float)
    if hasattr(v, "item"):  # a NumPy scalar
        v = v.item()
    return repr(v)


def _sets(overrides):
    if overrides is None:
        return []
    if not isinstance(overrides, dict):
        raise TypeError("set= takes a dict {PATH: VALUE}, e.g. {'scenario.g_level': 0.17}")
    return [f"{k}={_yaml_value(v)}" for k, v in overrides.items()]


def _path(p):
    return "" if p is None else os.fspath(p)


class Case:
    """A validated case: what ``sandglass check`` reads (scenario expanded, overrides applied).

    Made by :func:`load_case`; passed to :class:`Simulation`. ``particles()`` gives the initial
    particles (placed by ``fill`` and ``insert`` blocks) as arrays sorted by id.
    """

    def __init__(self, native):
        self._native = native

    file = property(lambda self: self._native.file, doc="the case file as given")
    text = property(lambda self: self._native.text, doc="the plain case (YAML) that runs")
    n_particles = property(lambda self: self._native.n_particles, doc="particles at t = 0")
    n_walls = property(lambda self: self._native.n_walls, doc="walls, in case-file order")
    time_step = property(lambda self: self._native.time_step, doc="dt (s)")
    end_time = property(lambda self: self._native.end_time,
                        doc="time.end (s); inf when phases end the run")
    gravity = property(lambda self: self._native.gravity, doc="gravity vector (m/s^2)")
    output_directory = property(lambda self: self._native.output_directory,
                                doc="output.directory, relative to the case file's folder")

    def particles(self):
        """The particles at t = 0: dict of NumPy arrays (see :meth:`Run.particles`)."""
        return self._native.particles()

    def __repr__(self):
        return (f"<sandglass.Case {self.file!r}: {self.n_particles} particles, {self.n_walls} "
                f"walls, dt = {self.time_step:.4g} s, end {self.end_time:.4g} s>")


def load_case(path=None, set=None):
    """Read and validate a case file (the built-in default case when path is None).

    set: overrides ``{PATH: VALUE}`` applied before a scenario is expanded, as the command
    line's ``--set PATH=VALUE`` (``{"interactions[0].adhesion.fraction": 0.5}``). Raises
    InputError naming file, line and key. A multi-run scenario (direct_shear) is not one case:
    run it with :func:`run`.
    """
    return Case(_native.load_case(_path(path), _sets(set)))


def expand(path, set=None):
    """The plain case (YAML text) that the file runs, as ``sandglass expand`` prints it."""
    return _native.expand(_path(path), _sets(set))


def run(path=None, out=None, set=None, threads=1, quiet=True):
    """Run a case file to its end, as ``sandglass run PATH --out OUT --threads N`` does, in
    this process. Returns a :class:`Run` over the output directory.

    path None runs the built-in default case (into out/default unless out is given). A
    multi-run scenario (direct_shear) runs all its sub-cases. threads: OpenMP threads (0: all
    cores). quiet False prints the command line's lines and progress on stderr.
    Raises InputError (bad input), RunError (a guard stopped the run; summary.json says
    "failed" and the last good checkpoint is kept), KeyboardInterrupt on Ctrl-C after writing a
    checkpoint (continue with ``Simulation.resume(out)`` or ``sandglass run --resume OUT``).
    """
    directory, _status = _native.run_file(_path(path), _sets(set), _path(out), int(threads),
                                          bool(quiet))
    return Run(directory)


def _engine():
    """The sandglass executable that a study starts for its runs: the one installed beside this
    package (PREFIX/bin when the package is in PREFIX/lib/python3.X/...), else the one of the
    build tree it was built in, else sandglass on PATH."""
    here = os.path.dirname(os.path.abspath(__file__))
    candidates = [os.path.normpath(os.path.join(here, "..", "..", "..", "..", "bin", "sandglass"))]
    try:
        from . import _paths
        candidates.append(_paths.build_engine)
    except ImportError:
        pass
    for p in candidates:
        if os.path.isfile(p) and os.access(p, os.X_OK):
            return p
    found = shutil.which("sandglass")
    if not found:
        raise Error("no sandglass executable found for the study's runs (build it, or put it on PATH)")
    return found


def study(path=None, out="out/study", workers=None, quiet=True, dry_run=False, engine=None):
    """Run a study file (the built-in default gravity study when path is None), as
    ``sandglass study PATH --out OUT --workers N``; returns study.json as a dict.

    The study's runs are separate processes of the sandglass executable (one per worker, as
    on the command line); the study's own logic runs in this process. It resumes: finished
    runs in out/runs are not run again. dry_run prints the plan and its cost and returns None.
    engine: the executable for the runs (default: the sandglass built or installed with this
    module).
    """
    rc, message = _native.study(_path(path), _path(out), int(workers or 0),
                                _path(engine) or _engine(),
                                bool(quiet), bool(dry_run))
    if rc == 2:
        raise InputError(message or "bad study input (see the message above)")
    if rc != 0:
        raise RunError(message or f"the study stopped with exit code {rc}")
    if dry_run:
        return None
    with open(os.path.join(_path(out), "study.json")) as f:
        return json.load(f)


class Simulation:
    """A live run, stepped from Python: the same step loop as ``sandglass run``, so a case
    stepped to its end gives the same bits as the command line with the same thread count.

    ``Simulation(case, out=None, threads=1, quiet=True)``: case a :class:`Case` or a path; out
    the output directory (default: the case's output.directory). The run writes its records,
    probes and checkpoints there as it goes, like the command line; the t = 0 record is written
    here. Close it with :meth:`finish` (or use it as a context manager) to get the CSV files under
    their final names, the case's analysis and summary.json.

    The arrays ``ids``, ``positions``, ``velocities``, ``angular_velocities``, ``forces``,
    ``torques``, ``radii``, ``masses`` and ``materials`` are read-only NumPy views of the
    engine's own arrays: no copy is made per access, and a view is valid only until the next
    :meth:`step` or :meth:`run_until` (the engine may reorder, add or remove particles then);
    copy it (``.copy()``) to keep it. Row k is particle ``ids[k]`` (case-file id): the engine
    keeps particles in its own memory order, which changes as they move. Change state only
    through the setters (:meth:`set_velocities`, :meth:`set_angular_velocities`,
    :meth:`set_positions`), rows in that same order.
    """

    def __init__(self, case, out=None, threads=1, quiet=True):
        if not isinstance(case, Case):
            case = load_case(case)
        self._sim = _native.Simulation(case._native, _path(out), int(threads), bool(quiet))

    @classmethod
    def resume(cls, directory, threads=1, quiet=True):
        """Continue the run in directory from its checkpoint (written by :meth:`checkpoint`,
        periodically, on Ctrl-C, or by the command line); it goes on bit-identically."""
        self = cls.__new__(cls)
        self._sim = _native.Simulation.resume(_path(directory), int(threads), bool(quiet))
        return self

    def step(self, n=1):
        """Advance by n steps (fewer at the end of the run); returns the steps taken."""
        return self._sim.step(int(n))

    def run_until(self, t):
        """Advance until the time reaches t (s) or the run ends; returns the steps taken."""
        return self._sim.run_until(float(t))

    def run(self):
        """Advance to the end of the run and :meth:`finish` it; returns the summary."""
        self._sim.run_until(float("inf"))
        return self.finish()

    def finish(self):
        """Close the run: end-of-run warnings, CSV files under their final names, the final
        checkpoint, the case's analysis, summary.json. Returns the summary (a dict). Before
        the end the run is closed where it stands (its summary says so). Idempotent."""
        self._sim.finish()
        return self.summary

    @property
    def summary(self):
        """summary.json of the run as a dict (None before finish or an interruption)."""
        p = os.path.join(self.directory, "summary.json")
        if not os.path.exists(p):
            return None
        with open(p) as f:
            return json.load(f)

    def checkpoint(self, directory=None):
        """Write a checkpoint of the current state. With a directory other than the run's own,
        the run's outputs so far are copied there with it, so ``Simulation.resume(directory)``
        continues from this state in that directory."""
        self._sim.checkpoint()
        if directory is None:
            return
        directory = os.fspath(directory)
        if os.path.exists(directory) and os.path.samefile(directory, self.directory):
            return
        shutil.copytree(self.directory, directory, dirs_exist_ok=True)

    def wall_forces(self):
        """Force and torque of the particles on each wall (case-file order) at the current
        state: ``{"force": (W, 3), "torque": (W, 3)}`` in N and N m (torque about the wall's
        reference point)."""
        f, t = self._sim.wall_loads()
        return {"force": f, "torque": t}

    def energy(self):
        """The energy ledger (J): kinetic, gravitational, elastic (stored), dissipated,
        external_work and the balance energy.csv writes."""
        return self._sim.energy()

    def set_velocities(self, v):
        """Replace the velocities ((N, 3), m/s, rows in the order of ``ids``). The change of
        kinetic energy is booked as external work: the energy balance stays closed."""
        self._sim.set_velocities(v)

    def set_angular_velocities(self, w):
        """Replace the angular velocities ((N, 3), rad/s, rows in the order of ``ids``)."""
        self._sim.set_angular_velocities(w)

    def set_positions(self, x):
        """Replace the positions ((N, 3), m, rows in the order of ``ids``): the neighbour list
        is rebuilt (contact histories kept) and the forces evaluated again; the change of
        energy is booked as external work. Raises RunError when particles then overlap beyond
        the case's guard."""
        self._sim.set_positions(x)

    def __enter__(self):
        return self

    def __exit__(self, exc_type, exc, tb):
        if exc_type is None and not self._sim.finished:
            self.finish()
        return False

    def __repr__(self):
        return (f"<sandglass.Simulation {self.directory!r}: {self.n_particles} particles, "
                f"t = {self.time:.6g} s, step {self.steps}>")

    time = property(lambda self: self._sim.time, doc="simulated time (s)")
    steps = property(lambda self: self._sim.steps, doc="steps taken since t = 0")
    time_step = property(lambda self: self._sim.time_step, doc="dt (s)")
    end_time = property(lambda self: self._sim.end_time, doc="time.end (s); inf with phases only")
    done = property(lambda self: self._sim.done, doc="the end time or the last phase is reached")
    finished = property(lambda self: self._sim.finished, doc=":meth:`finish` was called")
    threads = property(lambda self: self._sim.threads, doc="OpenMP threads of the run")
    directory = property(lambda self: self._sim.directory, doc="the output directory")
    n_particles = property(lambda self: self._sim.n_particles, doc="particles now")
    case = property(lambda self: Case(self._sim.case), doc="the case being run")
    ids = property(lambda self: self._sim.ids, doc="(N,) int64 case-file ids, row order (view)")
    positions = property(lambda self: self._sim.positions, doc="(N, 3) centres, m (view)")
    velocities = property(lambda self: self._sim.velocities, doc="(N, 3) m/s (view)")
    angular_velocities = property(lambda self: self._sim.angular_velocities,
                                  doc="(N, 3) rad/s, right-handed (view)")
    forces = property(lambda self: self._sim.forces,
                      doc="(N, 3) total force of the last evaluation, gravity included, N (view)")
    torques = property(lambda self: self._sim.torques, doc="(N, 3) N m (view)")
    radii = property(lambda self: self._sim.radii, doc="(N,) m (view)")
    masses = property(lambda self: self._sim.masses, doc="(N,) kg (view)")
    materials = property(lambda self: self._sim.materials,
                         doc="(N,) int32 index in the case's materials (view)")
