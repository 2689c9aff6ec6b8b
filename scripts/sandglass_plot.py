"""What sandglass's plotting scripts (scripts/plot_*.py) share: the readers of a run's outputs,
the side view of beads, and one behaviour when matplotlib is missing.

Not a script. Each plot_*.py imports it from its own folder (Python puts a script's folder first
on sys.path): scripts/ in the source tree, or the private folder the engine writes the compiled-in
copies to before it runs one (src/sandglass/run/plot.hpp).

Without matplotlib, pyplot() prints one line on stderr and exits with NO_MATPLOTLIB, which the
engine turns into a warning (no figure, everything else written). Wrong arguments exit 2 with the
script's usage; any other failure is Python's own (exit 1, a traceback).
"""
import csv
import json
import math
import os
import re
import sys

# the exit code of a script that found no matplotlib (src/sandglass/run/plot.hpp: kNoMatplotlib)
NO_MATPLOTLIB = 3


def script_name():
    return os.path.basename(sys.argv[0]) if sys.argv and sys.argv[0] else "plot"


def pyplot():
    """matplotlib.pyplot on the Agg backend; exits NO_MATPLOTLIB (one line on stderr) without it."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        sys.stderr.write(f"{script_name()}: python3-matplotlib is missing "
                         "(apt-get install python3-matplotlib); no figure\n")
        sys.exit(NO_MATPLOTLIB)
    return plt


def arguments(doc, low, high=None):
    """sys.argv[1:] when it holds low to high arguments (high None: no upper bound); otherwise the
    script's usage (doc) on stderr and exit 2."""
    args = sys.argv[1:]
    if len(args) < low or (high is not None and len(args) > high):
        sys.stderr.write(doc.strip() + "\n")
        sys.exit(2)
    return args


# ---- readers


def number(s):
    """float(s), or nan where s is no number (empty, None, text)."""
    try:
        return float(s)
    except (TypeError, ValueError):
        return math.nan


def read_csv(path):
    """The rows of a CSV file with a header line, as dicts keyed by the header's names."""
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def column(rows, key):
    """One column of read_csv's rows as floats (nan where a value or the key is missing)."""
    return [number(r.get(key)) for r in rows]


def read_json(path, default=None):
    """The JSON file at path; default where it is missing or unreadable (None: raise)."""
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        if default is None:
            raise
        return default


def summary(out):
    """OUT/summary.json as a dict, {} where there is none (yet)."""
    return read_json(os.path.join(out, "summary.json"), {})


def unfinished(path):
    """path, or path.part while a run is still writing it."""
    return path if os.path.exists(path) or not os.path.exists(path + ".part") else path + ".part"


def particle_records(out):
    """OUT/particles.csv (or .part) as {time: [row, ...]} in file order."""
    records = {}
    for row in read_csv(unfinished(os.path.join(out, "particles.csv"))):
        records.setdefault(float(row["time"]), []).append(row)
    return records


def probe_series(out, name):
    """The time series of the probe called name in OUT/probes.csv (or .part): (times, values),
    empty where the file or the probe is missing."""
    t, v = [], []
    path = unfinished(os.path.join(out, "probes.csv"))
    if not os.path.exists(path):
        return t, v
    for r in read_csv(path):
        if r.get("probe") == name:
            t.append(number(r["time"]))
            v.append(number(r["value"]))
    return t, v


def last_particles(out):
    """(x, y, z, radius) lists of the last record of OUT/particles.pvd (VTK, ascii), or None."""
    try:
        with open(os.path.join(out, "particles.pvd")) as f:
            files = re.findall(r'file="([^"]+)"', f.read())
        with open(os.path.join(out, files[-1])) as f:
            text = f.read()
    except (OSError, IndexError):
        return None
    arrays = {}
    for head, body in re.findall(r"<DataArray([^>]*)>(.*?)</DataArray>", text, re.S):
        m = re.search(r'Name="([^"]+)"', head)
        arrays[m.group(1) if m else "points"] = body.split()
    pts = [float(v) for v in arrays.get("points", [])]
    rad = [float(v) for v in arrays.get("radius", [])]
    return pts[0::3], pts[1::3], pts[2::3], rad


# ---- drawing


def draw_beads(ax, x, z, r, values=None, **style):
    """Beads seen along y: circles of radius r at (x, z), all in m, drawn in mm on ax as one
    PatchCollection (style: its keywords, e.g. cmap, facecolor, edgecolor, linewidth), coloured
    by values when given. Returns the collection (for a colour bar)."""
    from matplotlib.collections import PatchCollection
    from matplotlib.patches import Circle

    circles = [Circle((1e3 * a, 1e3 * c), 1e3 * d) for a, c, d in zip(x, z, r)]
    pc = PatchCollection(circles, **style)
    if values is not None:
        pc.set_array(values)
    ax.add_collection(pc)
    return pc


def frame_side_view(ax, title=None, fontsize=None):
    """Axes of a side view fitted to what is drawn: equal scales, x and z in mm, the title."""
    ax.autoscale_view()
    ax.set_aspect("equal")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("z (mm)")
    if title is not None:
        ax.set_title(title, **({} if fontsize is None else {"fontsize": fontsize}))
