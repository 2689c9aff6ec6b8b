"""scripts/laws_table.py on a synthetic study of two laws whose numbers are known: every fitted
value, χ² and static result appears in its table, ranked; a jammed grid point is shown as a jam,
never as a number; a study without laws is refused with exit 2."""

import csv
import json
import math
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(HERE, "..", "..", "scripts", "laws_table.py")


def law(name, parameter, value, se, rank, chi2, runs, levels, grid, static, aor, boundary=()):
    return {"name": name, "parameter": parameter, "value": value, "value_stderr": se,
            "at_edge": False, "ok": True, "chi2": chi2, "dof": len(levels) - 1,
            "chi2_per_dof": chi2 / (len(levels) - 1), "aic": chi2 + 2, "delta_aic": 0.0,
            "rank": rank, "worst_level_deviation": 0.125, "worst_level_g": 0.063, "runs": runs,
            "quantity": "v(G) / v(1 G)", "message": "",
            "levels": [{"g": g, "q": q, "q_stderr": 0.01, "target": t} for g, q, t in levels],
            "aor_deg": [{"g": g, "aor_deg": a} for g, a in aor],
            "static": static, "grid": grid,
            "boundary_speed_m_per_s": [{"g": g, "ten_times_case_own": a, "eq4_force": b}
                                       for g, a, b in boundary]}


def write_study(d, laws):
    study = {"name": "synthetic", "version": "test", "targets": {"mode": "ratio"},
             "levels": [{"G": 0.063, "coarse_grain": 6, "sweep_aor_deg": 20.0},
                        {"G": 1.0, "coarse_grain": 6, "sweep_aor_deg": 22.0}],
             "static_tests": [{"name": "minimum bulk density", "case": "m.yaml",
                               "key": "bulk_density_g_per_cm3", "reference": 2.116,
                               "case_own_adhesion": 2.178}],
             "laws": laws, "runs": 99}
    with open(os.path.join(d, "study.json"), "w") as f:
        json.dump(study, f)


def write_csv(d, rows):
    with open(os.path.join(d, "laws.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["law", "rank", "parameter", "value", "fitted", "g", "rate_g_per_s",
                    "rate_stderr", "n", "jammed", "failed", "q", "q_stderr", "target"])
        for r in rows:
            w.writerow(r)


def run(*args):
    return subprocess.run([sys.executable, SCRIPT, *map(str, args)], capture_output=True,
                          text=True)


def test_two_laws_ranked_with_their_numbers_and_jams(tmp_path):
    a = law("memory", "coefficient", 0.0042, 0.0007, 1, 3.5, 24,
            [(0.063, 0.70, 0.80), (0.17, 0.81, 0.86)],
            [{"value": 0.002, "chi2": 9.0, "why": ""}, {"value": 0.004, "chi2": 3.6, "why": ""},
             {"value": 0.007, "chi2": math.inf, "why": "jammed at 0.063 G"}],
            {"bulk_density_g_per_cm3": 2.201}, [(0.063, 24.5), (1.0, 27.5)],
            boundary=[(0.063, 0.031, 0.0)])
    b = law("constant", "fraction", 34.0, 5.0, 2, 12.0, 24,
            [(0.063, 0.95, 0.80), (0.17, 0.97, 0.86)],
            [{"value": 20.0, "chi2": 14.0, "why": ""}, {"value": 34.0, "chi2": 12.0, "why": ""}],
            {"bulk_density_g_per_cm3": 2.175}, [(0.063, 21.0), (1.0, 23.0)])
    a["grid"][2]["chi2"] = None  # json.dump writes no inf; the engine writes null
    a.update(surface_points=3, surface_degree=1, surface_chi2_per_dof=1.25)
    a["seed_scatter"] = [{"g": 0.063, "cv": 0.034, "dof": 3}, {"g": 1.0, "cv": None, "dof": 0}]
    write_study(tmp_path, [b, a])
    write_csv(tmp_path, [
        ["memory", 1, "coefficient", 0.002, 0.0042, 0.063, 3.1, 0.05, 2, 0, 0, 0.75, 0.02, 0.8],
        ["memory", 1, "coefficient", 0.002, 0.0042, 1.0, 14.5, 0.1, 2, 0, 0, "", "", ""],
        ["memory", 1, "coefficient", 0.007, 0.0042, 0.063, "", "", 0, 2, 0, "", "", 0.8],
        ["memory", 1, "coefficient", 0.007, 0.0042, 1.0, 13.9, 0.1, 2, 0, 0, "", "", ""],
    ])
    out = tmp_path / "laws.md"
    r = run(tmp_path, "--out", out)
    assert r.returncode == 0, r.stderr
    text = out.read_text()
    rows = [line for line in text.splitlines() if line.startswith("| 1 |") or
            line.startswith("| 2 |")]
    assert rows[0].startswith("| 1 | memory |") and "0.0042 ± 0.0007" in rows[0]
    assert "| 3.5 | 5.5 |" in rows[0] and "12.5 % at 0.063 G" in rows[0]
    assert "| line through 3, scatter χ²/dof 1.25 | 24 |" in rows[0]
    assert "| 12.5 % at 0.063 G | – | 24 |" in rows[1]  # a study.json without the surface
    assert rows[1].startswith("| 2 | constant |") and "34 ± 5" in rows[1]
    assert "coarse grain k = 6" in text and "48 law runs" in text
    # the grid: the jammed value is a jam, the anchor its rate, a flowing value its ratio
    assert "| 0.007 | jam 2/2 | 13.9 g/s (anchor) | – |" in text
    assert "| 0.002 | 0.75 ± 0.02 | 14.5 g/s (anchor) | 9 |" in text
    # the static side beside the case's own adhesion and the published value
    assert "| the case's own adhesion | 20 to 22 | 2.18 |" in text
    assert "| memory | 24.5 to 27.5 | 2.2 |" in text
    assert "minimum bulk density: 2.12" in text
    assert "| 0.063 | 0.031 | 0 |" in text
    # the pooled seed scatter per level (a law without it has no row; null is a dash)
    assert "| memory | 3.4 % (3) | – |" in text
    assert "| constant | " not in text.split("## The seeds' scatter")[1].split("##")[0]


def test_a_study_without_laws_is_refused(tmp_path):
    write_study(tmp_path, [])
    r = run(tmp_path)
    assert r.returncode == 2
    assert "has no laws" in r.stderr


def test_compare_sets_the_laws_beside_another_studys_and_says_if_the_order_holds(tmp_path):
    def two(d, rank_memory, chi2_memory):
        a = law("memory", "coefficient", 0.004, 0.001, rank_memory, chi2_memory, 24,
                [(0.063, 0.70, 0.80), (0.17, 0.81, 0.86)], [], {}, [])
        b = law("constant", "fraction", 34.0, None, 3 - rank_memory, 12.0, 24,
                [(0.063, 0.95, 0.80), (0.17, 0.97, 0.86)], [], {}, [])
        d.mkdir()
        write_study(d, [a, b])
        write_csv(d, [])
    two(tmp_path / "here", 1, 3.5)
    two(tmp_path / "same", 1, 7.0)
    two(tmp_path / "flipped", 2, 30.0)
    r = run(tmp_path / "here", "--compare", tmp_path / "same", "--compare", tmp_path / "flipped")
    assert r.returncode == 0, r.stderr
    part = r.stdout.split("## Against other studies")[1].split("\n## ")[0]
    assert "| law | k = 6, 2 levels | k = 6, 2 levels | k = 6, 2 levels |" in part
    assert ("| memory | 1: 0.004 ± 0.001, χ²/dof 3.5, ΔAIC 0 | 1: 0.004 ± 0.001, χ²/dof 7, "
            "ΔAIC 0 | 2: 0.004 ± 0.001, χ²/dof 30, ΔAIC 0 |") in part
    assert "| constant | 2: 34, χ²/dof 12" in part
    lines = [s for s in part.splitlines() if s.startswith("- against")]
    assert len(lines) == 2
    assert "the same order of the 2 laws both fitted: memory > constant" in lines[0]
    assert ("a different order of the 2 laws both fitted: memory > constant here, "
            "constant > memory there") in lines[1]
