"""Reading a run's output directory: summary.json, the CSV series, the particle records."""

import csv
import json
import os
import re

from . import _sandglass as _native

__all__ = ["Run", "read_csv"]


def _np():
    import numpy  # noqa: PLC0415 (NumPy only where arrays are made: `import sandglass` needs none)
    return numpy


def read_csv(path):
    """A CSV file of sandglass (or any with a header row) as a dict of NumPy columns: float64
    where every value is a number, else str. A file still being written (NAME.csv.part) is read
    when NAME.csv is not there yet."""
    np = _np()
    if not os.path.exists(path) and os.path.exists(path + ".part"):
        path = path + ".part"
    with open(path, newline="") as f:
        header = next(csv.reader([f.readline()]), None)
    if not header:
        raise ValueError(f"{path}: empty file (no header)")
    try:  # all numbers: NumPy's C reader
        a = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2, dtype=np.float64)
        if a.shape[0] == 0:
            a = np.zeros((0, len(header)))
        if a.shape[1] == len(header):
            return {name: np.ascontiguousarray(a[:, k]) for k, name in enumerate(header)}
    except ValueError:  # a text column (probe names), or a last line cut by a kill
        pass
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    body = [r for r in rows[1:] if len(r) == len(header)]
    out = {}
    for k, name in enumerate(header):
        col = [r[k] for r in body]
        try:
            out[name] = np.array([float(v) for v in col], dtype=np.float64)
        except ValueError:
            out[name] = np.array(col)
    return out


_DATASET = re.compile(r'<DataSet timestep="([^"]+)"[^>]*file="([^"]+)"')
_ARRAY = re.compile(r'<DataArray type="(\w+)" (?:Name="(\w+)" )?(?:NumberOfComponents="(\d)" )?'
                    r'format="ascii">\n(.*?)</DataArray>', re.S)


def _read_vtu(path):
    np = _np()
    with open(path) as f:
        text = f.read()
    arrays = {}
    for m in _ARRAY.finditer(text):
        kind, name, comps, body = m.groups()
        name = name or "points"
        a = np.fromstring(body, dtype=np.float64, sep=" ")
        arrays[name] = a.reshape(-1, int(comps)) if comps else a
    return {
        "id": arrays["id"].astype(np.int64),
        "position": arrays["points"],
        "velocity": arrays["velocity"],
        "angular_velocity": arrays["angular_velocity"],
        "radius": arrays["radius"],
        "material": arrays["material"].astype(np.int32),
    }


class Run:
    """The outputs of a finished (or stopped) run in one directory.

    ``summary`` is summary.json; ``particles(time=None)`` a particle record; ``series(name)``
    any CSV output (``energy``, ``walls``, ``contacts``, ``probes``, a scenario's ``hourglass``)
    as a dict of NumPy columns; ``final_state()`` the last checkpoint at full precision.
    """

    def __init__(self, directory):
        self.directory = os.fspath(directory)

    def __repr__(self):
        s = self.summary
        return f"<sandglass.Run {self.directory!r}: {s.get('status')}, {s.get('steps')} steps>"

    @property
    def summary(self):
        """summary.json as a dict."""
        with open(os.path.join(self.directory, "summary.json")) as f:
            return json.load(f)

    def files(self):
        """The files of the directory (names relative to it), sorted."""
        out = []
        for root, _dirs, names in os.walk(self.directory):
            for n in names:
                out.append(os.path.relpath(os.path.join(root, n), self.directory))
        return sorted(out)

    def series(self, name):
        """NAME.csv of the run as a dict of NumPy columns (see :func:`read_csv`)."""
        base = name[:-4] if name.endswith(".csv") else name
        path = os.path.join(self.directory, base + ".csv")
        if not os.path.exists(path) and not os.path.exists(path + ".part"):
            have = sorted(f[:-4] for f in os.listdir(self.directory) if f.endswith(".csv"))
            raise FileNotFoundError(f"{path}: no such output (this run has: {', '.join(have)})")
        return read_csv(path)

    def record_times(self):
        """The times (s) of the particle records, increasing."""
        np = _np()
        csv_path = os.path.join(self.directory, "particles.csv")
        if os.path.exists(csv_path) or os.path.exists(csv_path + ".part"):
            return np.unique(read_csv(csv_path)["time"])
        return np.array([t for t, _f in self._vtu_files()])

    def _vtu_files(self):
        pvd = os.path.join(self.directory, "particles.pvd")
        if not os.path.exists(pvd):
            return []
        with open(pvd) as f:
            return [(float(t), name) for t, name in _DATASET.findall(f.read())]

    def particles(self, time=None):
        """The particle record nearest to time (s), the last record when time is None: a dict
        of NumPy arrays sorted by id, ``id`` (N,) int64, ``position``, ``velocity``,
        ``angular_velocity`` (N, 3) float64 in m, m/s, rad/s, ``radius`` (N,) m, ``material``
        (N,) int32 (index in the case's materials), and ``time`` (s) of the record. Read from
        particles.csv (14 significant digits) or, where the case turned it off, from the VTK
        records (10 digits)."""
        np = _np()
        csv_path = os.path.join(self.directory, "particles.csv")
        if os.path.exists(csv_path) or os.path.exists(csv_path + ".part"):
            t = read_csv(csv_path)
            times = np.unique(t["time"])
            if times.size == 0:
                raise ValueError(f"{csv_path}: no records")
            pick = times[-1] if time is None else times[np.argmin(np.abs(times - time))]
            rows = t["time"] == pick
            col = lambda n: t[n][rows]  # noqa: E731
            out = {
                "id": col("id").astype(np.int64),
                "position": np.stack([col("x"), col("y"), col("z")], axis=1),
                "velocity": np.stack([col("vx"), col("vy"), col("vz")], axis=1),
                "angular_velocity": np.stack([col("wx"), col("wy"), col("wz")], axis=1),
                "radius": col("radius"),
                "material": (col("material") if "material" in t
                             else np.zeros(rows.sum())).astype(np.int32),
            }
            out["time"] = float(pick)
            return out
        files = self._vtu_files()
        if not files:
            raise FileNotFoundError(
                f"{self.directory}: no particle records (particles.csv and vtk are both off)")
        times = np.array([f[0] for f in files])
        k = len(files) - 1 if time is None else int(np.argmin(np.abs(times - time)))
        out = _read_vtu(os.path.join(self.directory, files[k][1]))
        out["time"] = float(times[k])
        return out

    def final_state(self):
        """The state of the run's last checkpoint at full precision (the end state of a
        finished run): the arrays of :meth:`particles` plus ``time`` and ``step``."""
        return _native.read_checkpoint(self.directory)
