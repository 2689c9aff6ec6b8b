#!/usr/bin/env python3
"""The results table of scripts/validate.sh: reads each example's output files (summary.json,
study.json and the CSVs the run wrote; never the printed text) and writes docs/validation.md
with its data docs/data/validation.json.

    validate_table.py --doc FILE --data FILE --out DIR --estimate NAME...   expected time
    validate_table.py --doc FILE --data FILE --out DIR --write NAME...      rows of NAME...

--write replaces the rows of the examples named (the ones just run) and keeps the others' rows
from --data, each with its own date, machine and commit. Exit status 1 when a run failed or a
result could not be read (the row then says why).
"""

import argparse
import csv
import glob
import json
import math
import os
import re
import subprocess
import sys

import yaml

# Reference values of the reference paper (../shared/reference/paper-gravity-dependency-of-
# adhesion.md): Section 2.2.3 (minimum bulk density), Eq. 3 (alpha, beta), Eq. 4 (a, b, R^2).
PAPER_BULK_MEASURED = 2.116  # g/cm^3, the experiment (JIS A 1224)
PAPER_BULK_SIMULATED = 2.152  # g/cm^3, the reference's DEM with Table 1 at k = 6
PAPER_ALPHA, PAPER_BETA = 15.41, 0.0836  # g/s, -
PAPER_A_UN, PAPER_B_UN, PAPER_R2 = 7.31, 0.09, 0.980  # uN, uN, -
TABLE1_MEAN_DIAMETER = 258e-6  # m, Table 1's Gaussian mean
HOURGLASS_THROAT = 6e-3  # m, the hourglass scenario's default throat_width (docs/scenarios.md)


class Unreadable(Exception):
    """A result that is not there: the run's outputs miss it."""


def fmt(x, sig=4):
    if x is None:
        return "null"
    if x == 0:
        return "0"
    e = math.floor(math.log10(abs(x)))
    if -3 <= e < 6:
        return f"{x:.{max(sig - 1 - e, 0)}f}"
    return f"{x:.{sig - 1}e}"


def wall(s):
    s = float(s)
    return f"{s:.0f} s" if s < 60 else f"{int(s // 60)} min {s % 60:02.0f} s"


def load_json(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        raise Unreadable(f"{path}: {e}")


def summary(d, name="summary.json"):
    s = load_json(os.path.join(d, name))
    if s.get("status", "completed") != "completed":
        raise Unreadable(f"{name}: status {s.get('status')}: {s.get('message', '')}")
    return s


def num(s, key):
    v = s.get(key)
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise Unreadable(f"no number '{key}'")
    return float(v)


def read_csv(path):
    try:
        with open(path, newline="") as f:
            return list(csv.DictReader(f))
    except OSError as e:
        raise Unreadable(f"{path}: {e}")


def energy_row(d):
    rows = read_csv(os.path.join(d, "energy.csv"))
    worst = max(abs(float(r["balance"])) for r in rows)
    return ("largest \\|energy balance\\| / energy dissipated (energy.csv)",
            fmt(worst / float(rows[-1]["dissipated"]), 2),
            "0 (O(dt²); adhesion crossings O(dt))")


def last_record(path):
    """The rows of the last record of a particles.csv."""
    last, rows = None, []
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            if r["time"] != last:
                last, rows = r["time"], []
            rows.append(r)
    return float(last), rows


def densities(case_file):
    with open(case_file) as f:
        case = yaml.safe_load(f)
    out = []
    for m in case["materials"].values():
        v = str(m["density"]).split()
        if len(v) > 1 and v[1] not in ("kg/m^3", "kg/m3"):
            raise Unreadable(f"{case_file}: density unit {v[1]}")
        out.append(float(v[0]))
    return out


# One function per example: its output directory -> rows (quantity, result, reference).

def rows_pour(d):
    s = summary(d)
    return [energy_row(d),
            ("largest overlap / smaller radius at the end (max_overlap_fraction)", fmt(num(s, "max_overlap_fraction"), 3), "-"),
            ("kinetic energy at the end, J", fmt(num(s, "kinetic_energy"), 3), "- (settled: small)")]


def rows_insert(d):
    s = summary(d)
    rho = densities("examples/insert/insert.yaml")
    t, rows = last_record(os.path.join(d, "particles.csv"))
    mass = sum(4.0 / 3.0 * math.pi * float(r["radius"]) ** 3 * rho[int(r["material"])] for r in rows)
    return [(f"bead mass at t = {t:.2f} s, g (particles.csv)", fmt(1e3 * mass),
             "4 (3 g placed + 1 g poured: the targets)"),
            ("beads", str(int(num(s, "n_particles"))), "-"),
            energy_row(d)]


def rows_python_taps(d):
    rows = read_csv(os.path.join(d, "taps.csv"))
    phi = [float(r["core_packing_fraction"]) for r in rows]
    return [("core packing fraction poured (taps.csv)", fmt(phi[0], 3), "-"),
            (f"core packing fraction after {len(phi) - 1} taps", fmt(phi[-1], 3),
             "- (grows with the taps)")]


def rows_python_hourglass(d):
    s1, s2 = summary(os.path.join(d, "g1")), summary(os.path.join(d, "g0.17"))
    v1, v2 = num(s1, "mass_flow_rate_g_per_s"), num(s2, "mass_flow_rate_g_per_s")
    return [("Eq. 2 rate at 1 G, g/s", fmt(v1), "-"),
            ("Eq. 2 rate at 0.17 G, g/s", fmt(v2), "-"),
            ("rate ratio v(0.17 G) / v(1 G)", fmt(v2 / v1, 3),
             f"{fmt(math.sqrt(0.17), 3)} (√G, Beverloo, cohesionless); "
             f"{fmt(0.17 ** (0.5 + PAPER_BETA), 3)} (Eq. 3)")]


def rows_hourglass(d):
    s = summary(d)
    t, rows = last_record(os.path.join(d, "particles.csv"))
    below = sum(1 for r in rows if float(r["z"]) < 0.0)
    return [(f"beads below the throat at t = {t:.2f} s (particles.csv)",
             f"{below} of {len(rows)}", "-"),
            ("largest overlap / smaller radius at the end (max_overlap_fraction)", fmt(num(s, "max_overlap_fraction"), 3), "-"),
            energy_row(d)]


def rows_hourglass_scenario(d):
    s = summary(d)
    with open("examples/hourglass-scenario/hourglass-scenario.yaml") as f:
        sc = yaml.safe_load(f)["scenario"]
    if "throat_width" in sc:
        raise Unreadable("the example sets throat_width: update the Beverloo row")
    k = num(s, "coarse_grain")
    v = num(s, "mass_flow_rate_g_per_s")
    # Beverloo W ~ (D - 1.5 d)^1.5 at the same bulk density: the real beads' rate in this vessel
    factor = ((HOURGLASS_THROAT - 1.5 * k * TABLE1_MEAN_DIAMETER) /
              (HOURGLASS_THROAT - 1.5 * TABLE1_MEAN_DIAMETER)) ** 1.5
    return [("Eq. 2 mass flow rate, g/s", fmt(v), "-"),
            (f"Eq. 2 rate / Beverloo factor {fmt(factor, 2)} (real beads, same vessel), g/s",
             fmt(v / factor), f"{PAPER_ALPHA} (experiment at 1 G; flight vessel not published)"),
            ("steady 20-80 % rate, g/s (R²)",
             f"{fmt(num(s, 'steady_mass_flow_rate_g_per_s'))} ({fmt(num(s, 'steady_r2'), 3)})", "-"),
            ("t0, te, s", f"{fmt(num(s, 't0_s'), 3)}, {fmt(num(s, 'te_s'), 3)}", "-"),
            ("discharged fraction", fmt(num(s, "discharged_fraction")), "1"),
            ("angle of repose, deg (left / right)",
             f"{fmt(num(s, 'angle_of_repose_deg'), 3)} ({fmt(num(s, 'angle_of_repose_left_deg'), 3)} / "
             f"{fmt(num(s, 'angle_of_repose_right_deg'), 3)})", "- (Fig. 5: plotted only)")]


def rows_repose(d):
    s = summary(d)
    flanks = " / ".join(fmt(num(s, f"angle_of_repose_{f}_deg"), 3) for f in ("left", "right", "front", "back"))
    return [("angle of repose, deg (left / right / front / back)",
             f"{fmt(num(s, 'angle_of_repose_deg'), 3)} ({flanks})",
             "- (Fig. 5: plotted only, about constant in G)"),
            ("heap height, mm", fmt(num(s, "heap_height_mm"), 3), "-")]


def rows_min_bulk_density(d):
    s = summary(d)
    return [("bulk density, g/cm³", fmt(num(s, "bulk_density_g_per_cm3")),
             f"{PAPER_BULK_MEASURED} measured; {PAPER_BULK_SIMULATED} the reference's DEM"),
            ("packing fraction", fmt(num(s, "packing_fraction"), 3), "-"),
            ("core bulk density, g/cm³ (packing fraction)",
             f"{fmt(num(s, 'core_bulk_density_g_per_cm3'))} ({fmt(num(s, 'core_packing_fraction'), 3)})", "-"),
            ("heap over the rim (lowest), mm", fmt(num(s, "rim_cover_mm"), 3), "> 0")]


def rows_direct_shear(d):
    s = summary(d)
    out = []
    for p in ("dense", "loose"):
        out.append((f"{p}: φ peak, φ residual, deg (R²)",
                    f"{fmt(num(s, p + '_peak_friction_angle_deg'), 3)}, "
                    f"{fmt(num(s, p + '_residual_friction_angle_deg'), 3)} "
                    f"({fmt(num(s, p + '_peak_fit_r2'), 2)} / {fmt(num(s, p + '_residual_fit_r2'), 2)})",
                    "- (Fig. 2: plotted only)"))
        out.append((f"{p}: cohesion peak, residual, kPa",
                    f"{fmt(num(s, p + '_cohesion_pa') / 1e3, 3)}, "
                    f"{fmt(num(s, p + '_residual_cohesion_pa') / 1e3, 3)}", "-"))
        out.append((f"{p}: prepared packing fraction", fmt(num(s, p + "_prepared_packing_fraction"), 3), "-"))
    diff = num(s, "dense_residual_friction_angle_deg") - num(s, "loose_residual_friction_angle_deg")
    out.append(("φ residual dense − loose, deg", fmt(diff, 2),
                "0 (the calibration's target: the residual does not depend on the packing)"))
    out.append(("largest inertial number", fmt(num(s, "inertial_number"), 2), "-"))
    return out


def rows_study(d):
    s = summary(d, "study.json")
    levels = s.get("levels") or []
    within = [f"{float(lv['G']):g}" for lv in levels if lv.get("validation_within")]
    return [("β of Eq. 3, calibrated rates (± se)",
             f"{fmt(num(s, 'beta'), 3)} ± {fmt(num(s, 'beta_stderr'), 2)}", f"{PAPER_BETA} (its target)"),
            ("β, uncalibrated sweep", fmt(num(s, "beta_sweep"), 3), "-"),
            ("β, validation with the fitted law", fmt(num(s, "beta_validation"), 3), str(PAPER_BETA)),
            ("a, b of Eq. 4 for two real 222 µm beads, µN",
             f"{fmt(1e6 * num(s, 'a_real_bead'), 3)}, {fmt(1e6 * num(s, 'b_real_bead'), 2)}",
             f"{PAPER_A_UN}, {PAPER_B_UN}"),
            ("R² of Eq. 4", fmt(num(s, "r2"), 3), str(PAPER_R2)),
            ("levels validated within tolerance + 2 se, G",
             (", ".join(within) if within else "none") + f" (of {len(levels)})", "all"),
            ("runs (failed)", f"{int(num(s, 'runs'))} ({int(num(s, 'runs_failed'))})", "- (0)")]


def warnings_row(d):
    """The warnings of the example's summary.json files (a run's own; a multi-run's combined)."""
    found = [os.path.join(d, "summary.json")] if os.path.exists(os.path.join(d, "summary.json")) \
        else sorted(glob.glob(os.path.join(d, "*", "summary.json")))
    texts = []
    for f in found:
        texts += [w for w in load_json(f).get("warnings", []) if isinstance(w, str)]
    if not found:
        return []
    if not texts:
        return [("warnings in summary.json", "0", "0")]
    return [("warnings in summary.json", f"{len(texts)}: " + "; ".join(map(short_warning, texts)), "0")]


def short_warning(w):
    """A warning in a few words: where (a sub-run's folder name) and what."""
    where, what = "", w
    m = re.match(r"^(\S+?): (.*)$", w)
    if m and "/" in m.group(1):
        where, what = os.path.basename(m.group(1)) + " ", m.group(2)
    m = re.search(r"servo ends at .*?\(([-+0-9.]+ %) off\)", what)
    if m:
        what = what.split("servo ends")[0] + f"servo {m.group(1)} off its target"
    elif "kinetic energy" in what and "settle" in what:
        what = what.split(" ends with")[0] + " not settled"
    elif len(what) > 60:
        what = what[:57] + "..."
    return (where + what).replace("|", "/")


# name -> (case or script, rows, expected seconds on one thread of the project machine)
EXAMPLES = {
    "pour": ("examples/pour/pour.yaml", rows_pour, 5),
    "insert": ("examples/insert/insert.yaml", rows_insert, 3),
    "python-taps": ("examples/python/tap_density.py", rows_python_taps, 40),
    "python-hourglass": ("examples/python/hourglass_two_levels.py", rows_python_hourglass, 90),
    "hourglass": ("examples/hourglass/hourglass.yaml", rows_hourglass, 150),
    "hourglass-scenario": ("examples/hourglass-scenario/hourglass-scenario.yaml", rows_hourglass_scenario, 260),
    "repose": ("examples/repose/repose.yaml", rows_repose, 330),
    "min_bulk_density": ("examples/min_bulk_density/min_bulk_density.yaml", rows_min_bulk_density, 600),
    "direct_shear": ("examples/direct_shear/direct_shear.yaml", rows_direct_shear, 530),
    "study": ("examples/study/study.yaml", rows_study, 750),
}


def read_env(path):
    env = {}
    with open(path) as f:
        for line in f:
            k, _, v = line.rstrip("\n").partition("=")
            env[k] = v
    return env


def test_counts(build_dir):
    """Tests registered in the build (ctest -N), by label: counted, never typed."""
    try:
        p = subprocess.run(["ctest", "--test-dir", build_dir, "--show-only=json-v1"],
                           capture_output=True, text=True, check=True)
        tests = json.loads(p.stdout)["tests"]
    except (OSError, subprocess.CalledProcessError, ValueError, KeyError):
        return None
    by = {}
    for t in tests:
        labels = [q["value"] for q in t.get("properties", []) if q["name"] == "LABELS"]
        for lab in (labels[0] if labels else ["none"]):
            by[lab] = by.get(lab, 0) + 1
    default = sum(1 for t in tests if "long" not in sum(
        [q["value"] for q in t.get("properties", []) if q["name"] == "LABELS"], []))
    return len(tests), default, by


def estimate(names, data):
    prev = {}
    for r in data.get("runs", {}).values():
        prev.update(r.get("wall", {}))
    total = 0.0
    print("validate.sh: to run (expected wall time on one thread; from the last table where it has one):")
    for n in names:
        t = float(prev.get(n, EXAMPLES[n][2]))
        total += t
        print(f"  {n:20s} {wall(t):>12s}   {EXAMPLES[n][0]}")
    print(f"  {'total':20s} {wall(total):>12s}   (longer while other jobs share the cores)")


def render(data, doc):
    rel = os.path.relpath(".", os.path.dirname(os.path.abspath(doc)) or ".")
    runs = data["runs"]
    lines = [
        "# Validation: every example rerun, its results read from its outputs",
        "",
        "<!-- Written by scripts/validate.sh (scripts/validate_table.py); do not edit by hand. -->",
        "",
        "`scripts/validate.sh` runs every example in `examples/` and the default gravity study on the",
        "current build, one thread each, and writes this page from each run's own output files",
        "(`summary.json`, `study.json`, the CSVs): no number here is copied by hand. `--quick` skips",
        "the slowest (the default study) and `--only NAME,...` runs some; the rows of the others",
        "are kept from the previous run, with that run's date and commit. What each",
        "example is and how to read it: [examples.md](examples.md). Reference values are the",
        "reference paper's (`../shared/reference/`: Section 2.2.3, Eqs. 3 and 4) where it gives a",
        "number, else an analytic value, else \"-\".",
        "",
        "| example | quantity | result | reference | date | machine | commit |",
        "|---|---|---|---|---|---|---|",
    ]
    for r in data["rows"]:
        run = runs[r["run"]]
        ex = r["example"]
        link = f"[{ex}]({rel}/{EXAMPLES[ex][0]})" if ex in EXAMPLES else ex
        lines.append(f"| {link} | {r['quantity']} | {r['result']} | {r['reference']} | "
                     f"{r.get('date', run['date'])} | {run['machine']} | {run['commit']} |")
    lines += ["", "## Runs", ""]
    for rid in sorted(runs, reverse=True):
        run = runs[rid]
        walls = ", ".join(f"{n} {wall(t)}" for n, t in run.get("wall", {}).items())
        loads = ", ".join(f"{n} {a}-{b}" for n, (a, b) in run.get("load", {}).items())
        lines.append(f"- **{run['date']}**, commit {run['commit']} (engine build {run['engine']}), "
                     f"{run['machine']}, {run['threads']} thread(s) per run; ran: {walls}; "
                     f"total {wall(sum(run.get('wall', {}).values()))}.")
        lines.append(f"  Load average (1 min) at each run's start and end: {loads}.")
        if run.get("note"):
            lines.append(f"  {run['note']}")
    lines += ["", "Run times are wall clock on a shared machine: they say how long an example takes,",
              "not how fast the engine is ([bench/results/](../bench/results/) for that).", ""]
    return "\n".join(lines)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--doc", required=True)
    ap.add_argument("--data", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--estimate", action="store_true")
    ap.add_argument("--write", action="store_true")
    ap.add_argument("names", nargs="+")
    a = ap.parse_args()
    try:
        with open(a.data) as f:
            data = json.load(f)
    except OSError:
        data = {"runs": {}, "rows": []}
    for n in a.names:
        if n not in EXAMPLES:
            print(f"validate_table.py: no example '{n}'", file=sys.stderr)
            return 2
    if a.estimate:
        estimate(a.names, data)
        return 0

    env = read_env(os.path.join(a.out, "run.env"))
    rid = env["run_id"]
    run = {k: env[k] for k in ("date", "machine", "commit", "engine", "threads", "note")}
    run["wall"], run["load"] = {}, {}
    failed = False
    new_rows = []
    for n in a.names:
        st = read_env(os.path.join(a.out, n + ".status"))
        run["wall"][n] = float(st["wall"])
        run["load"][n] = (st["load_start"], st["load_end"])
        base = {"example": n, "run": rid, "date": st["date"]}
        try:
            if st["rc"] != "0":
                raise Unreadable(f"exit status {st['rc']} (log: {os.path.join(a.out, n)}.log)")
            rows = EXAMPLES[n][1](os.path.join(a.out, n))
            rows += warnings_row(os.path.join(a.out, n))
        except (Unreadable, OSError, KeyError, ValueError, ZeroDivisionError) as e:
            failed = True
            print(f"validate: {n}: {e}", file=sys.stderr)
            rows = [("run", f"**failed**: {e}", "-")]
        rows.append((f"wall time, {env['threads']} thread(s)", wall(st["wall"]), "-"))
        new_rows += [dict(base, quantity=q, result=r, reference=ref) for q, r, ref in rows]
    counts = test_counts(os.path.dirname(os.path.abspath(env.get("bin", "build/release/sandglass"))))
    if counts and counts[0] > 0:
        total, default, by = counts
        labels = ", ".join(f"{k} {v}" for k, v in sorted(by.items()))
        new_rows.append({"example": "test suite", "run": rid, "date": run["date"],
                         "quantity": "tests registered in the build (ctest -N), by label",
                         "result": f"{total}: {labels}; {default} in scripts/test.sh (not long)",
                         "reference": "-"})
    kept = [r for r in data["rows"] if r["example"] not in a.names and r["example"] != "test suite"
            and r["example"] in EXAMPLES]
    order = list(EXAMPLES) + ["test suite"]
    rows = sorted(kept + new_rows, key=lambda r: order.index(r["example"]))
    used = {r["run"] for r in rows}
    data = {"runs": {k: v for k, v in dict(data["runs"], **{rid: run}).items() if k in used},
            "rows": rows}
    os.makedirs(os.path.dirname(a.data) or ".", exist_ok=True)
    with open(a.data, "w") as f:
        json.dump(data, f, indent=1, ensure_ascii=False)
        f.write("\n")
    with open(a.doc, "w") as f:
        f.write(render(data, a.doc))
    print(f"validate: wrote {a.doc} ({len(rows)} rows){'; some runs FAILED' if failed else ''}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
