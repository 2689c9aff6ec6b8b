#!/usr/bin/env python3
"""The write-up of a gravity study's `laws:` (docs/study.md) as markdown, from the files the
study wrote: DIR/study.json (the fit of each law, its static results, its boundary speeds) and
DIR/laws.csv (every value and level of each law's grid).

Usage: scripts/laws_table.py DIR [--out FILE] [--title TEXT] [--note TEXT] [--compare DIR2 ...]
  DIR       a study's output folder, or a copy of its study.json and laws.csv (docs/data/laws)
  --out     the markdown file to write (default: standard output)
  --note    a paragraph put after the source line (how to rerun, say)
  --compare another study's folder (repeatable): a table of each law's rank, fitted value,
            chi^2/dof and delta AIC in this study and in those, and whether the order of the laws
            they share is the same

Every number comes from those two files; nothing is typed in. Exit 2 when DIR has no laws."""

import argparse
import csv
import json
import math
import os
import sys


def num(x, digits=3):
    """A number as text, '–' for a missing or non-finite one."""
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "–"
    if x == 0:
        return "0"
    return f"{x:.{digits}g}"


def pm(x, se, digits=3):
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "–"
    if se is None or (isinstance(se, float) and not math.isfinite(se)):
        return num(x, digits)
    return f"{num(x, digits)} ± {num(se, 2)}"


def read_grid(path):
    """laws.csv as {law: {value: {g: row}}}, rows with their numbers parsed."""
    grid = {}
    if not os.path.exists(path):
        return grid
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            for k in ("value", "fitted", "g", "rate_g_per_s", "rate_stderr", "q", "q_stderr",
                      "target"):
                try:
                    row[k] = float(row[k])
                except (TypeError, ValueError):
                    row[k] = float("nan")
            for k in ("n", "jammed", "failed"):
                row[k] = int(row[k])
            grid.setdefault(row["law"], {}).setdefault(row["value"], {})[row["g"]] = row
    return grid


def surface(L):
    """The response surface a law's fit ran on: its shape, values and scatter about it."""
    deg, n = L.get("surface_degree"), L.get("surface_points")
    if deg is None or n is None:
        return "–"
    if deg == 0:
        return "none (1 value)"
    shape = "line" if deg == 1 else "parabola"
    sc = L.get("surface_chi2_per_dof")
    tail = "" if sc is None or not math.isfinite(sc) else f", scatter χ²/dof {num(sc)}"
    return f"{shape} through {n}{tail}"


def fit_table(laws):
    out = ["| rank | law | parameter | fitted | χ²/dof | AIC | ΔAIC | worst level | surface "
           "| runs |",
           "|---|---|---|---|---|---|---|---|---|---|"]
    for L in sorted(laws, key=lambda L: (L["rank"] if L["rank"] > 0 else 1e9)):
        fitted = "no fit" if not L["ok"] else pm(L["value"], L["value_stderr"])
        if L["ok"] and L["at_edge"]:
            fitted += " (grid's end)"
        worst = ("–" if not L["ok"] else
                 f"{100 * L['worst_level_deviation']:.1f} % at {num(L['worst_level_g'])} G")
        out.append(f"| {L['rank'] if L['rank'] > 0 else '–'} | {L['name']} | `{L['parameter']}` | "
                   f"{fitted} | {num(L['chi2_per_dof'])} | {num(L['aic'])} | "
                   f"{num(L['delta_aic'])} | {worst} | {surface(L)} | {L['runs']} |")
    return out


def level_table(laws, quantity):
    fitted = [L for L in laws if L["ok"]]
    if not fitted:
        return ["No law has a finite χ² at any value of its grid."]
    gs = sorted({lv["g"] for L in fitted for lv in L["levels"]})
    head = "| G | target | " + " | ".join(L["name"] for L in fitted) + " |"
    out = [f"{quantity} at each law's fitted value (from its response surface through the "
           "values that flowed), ± its standard error:", "", head,
           "|" + "---|" * (2 + len(fitted))]
    for g in gs:
        target = next((lv["target"] for L in fitted for lv in L["levels"] if lv["g"] == g), None)
        cells = []
        for L in fitted:
            lv = next((lv for lv in L["levels"] if lv["g"] == g), None)
            cells.append("–" if lv is None else pm(lv["q"], lv["q_stderr"]))
        out.append(f"| {num(g)} | {num(target)} | " + " | ".join(cells) + " |")
    return out


def scatter_table(laws):
    """The seeds' relative scatter per law and level, pooled over the law's grid (study.json's
    seed_scatter; absent in a study.json of an engine before it)."""
    have = [L for L in laws if L.get("seed_scatter")]
    if not have:
        return []
    gs = sorted({s["g"] for L in have for s in L["seed_scatter"]})
    out = ["The seeds' relative scatter (sd / mean of the rate) at each level, pooled over each "
           "law's grid values that flowed there (degrees of freedom in brackets); every value's "
           "standard error at a level is its rate × this / √seeds.", "",
           "| law | " + " | ".join(f"{num(g)} G" for g in gs) + " |",
           "|" + "---|" * (len(gs) + 1)]
    for L in have:
        by_g = {s["g"]: s for s in L["seed_scatter"]}
        cells = []
        for g in gs:
            s = by_g.get(g)
            cv = None if s is None else s.get("cv")
            cells.append("–" if cv is None or not math.isfinite(cv)
                         else f"{100 * cv:.1f} % ({s['dof']})")
        out.append(f"| {L['name']} | " + " | ".join(cells) + " |")
    return out


def grid_tables(laws, grid):
    out = []
    for L in laws:
        rows = grid.get(L["name"], {})
        if not rows:
            continue
        values = sorted(rows)
        gs = sorted({g for v in values for g in rows[v]})
        chi2 = {p["value"]: p for p in L["grid"]}
        out += [f"**{L['name']}** (`{L['parameter']}`): the quantity per level at each value "
                "(mean over the seeds that flowed ± its standard error from the pooled "
                "scatter; `jam n/N` where n of N seeds jammed), and the value's χ².", "",
                "| value | " + " | ".join(f"{num(g)} G" for g in gs) + " | χ² |",
                "|" + "---|" * (len(gs) + 2)]
        for v in values:
            cells = []
            for g in gs:
                r = rows[v].get(g)
                if r is None:
                    cells.append("–")
                elif r["jammed"] or r["failed"]:
                    total = r["n"] + r["jammed"] + r["failed"]
                    bad = f"jam {r['jammed']}/{total}" if r["jammed"] else ""
                    if r["failed"]:
                        bad += (", " if bad else "") + f"failed {r['failed']}/{total}"
                    cells.append(bad)
                elif math.isfinite(r["target"]):
                    cells.append(pm(r["q"], r["q_stderr"]))
                else:
                    cells.append(f"{num(r['rate_g_per_s'])} g/s (anchor)")
            p = chi2.get(v, {})
            c = p.get("chi2")
            cells.append(num(c) if c is not None and math.isfinite(c) else "–")
            out.append(f"| {num(v)} | " + " | ".join(cells) + " |")
        out.append("")
    return out


def static_table(laws, tests, levels):
    if not tests and not any(L.get("aor_deg") for L in laws):
        return []
    head = "| law | angle of repose over the levels (deg) |" + "".join(
        f" {t['name']} (`{t['key']}`) |" for t in tests)
    out = [head, "|" + "---|" * (2 + len(tests))]
    own = [lv.get("sweep_aor_deg") for lv in levels]
    own = [a for a in own if a is not None and math.isfinite(a)]
    own_aor = f"{num(min(own))} to {num(max(own))}" if own else "–"
    out.append("| the case's own adhesion | " + own_aor + " |" + "".join(
        f" {num(t['case_own_adhesion'])} |" for t in tests))
    for L in laws:
        aor = [a["aor_deg"] for a in L.get("aor_deg", []) if a["aor_deg"] is not None
               and math.isfinite(a["aor_deg"])]
        aor_text = f"{num(min(aor))} to {num(max(aor))}" if aor else "–"
        out.append(f"| {L['name']} | {aor_text} |" + "".join(
            f" {num(L.get('static', {}).get(t['key']))} |" for t in tests))
    refs = [f"{t['name']}: {num(t['reference'])}" for t in tests
            if t.get("reference") is not None and math.isfinite(t["reference"])]
    if refs:
        out += ["", "Published values: " + "; ".join(refs) + "."]
    return out


def boundary_table(laws):
    out = []
    for L in laws:
        b = L.get("boundary_speed_m_per_s") or []
        if not b or not L["ok"]:
            continue
        out += [f"**{L['name']}** at its fitted value: the head-on closing speed of two of the "
                "smallest real beads above which its adhesion after the impact is 10 times the "
                "case's own, and the one at which it reaches Eq. 4's force (m/s; 0: the "
                "adhesion's own pull-in already gives it).", "",
                "| G | 10 × the case's own | Eq. 4's force |", "|---|---|---|"]
        for r in b:
            out.append(f"| {num(r['g'])} | {num(r['ten_times_case_own'])} | "
                       f"{num(r['eq4_force'])} |")
        out.append("")
    return out


def study_label(study):
    levels = study.get("levels") or []
    k = levels[0].get("coarse_grain") if levels else None
    return f"k = {num(k)}, {len(levels)} levels"


def law_cell(L):
    if not L.get("ok"):
        return "no fit"
    fitted = pm(L["value"], L["value_stderr"])
    return (f"{L['rank']}: {fitted}, χ²/dof {num(L['chi2_per_dof'])}, "
            f"ΔAIC {num(L['delta_aic'])}")


def ranked_names(laws):
    return [L["name"] for L in sorted((L for L in laws if L.get("ok") and L["rank"] > 0),
                                      key=lambda L: L["rank"])]


def compare_table(study, others):
    """This study's laws beside the same laws (by name) of other studies, and whether the laws
    they share come in the same order."""
    studies = [study] + others
    names = []
    for st in studies:
        for L in sorted(st.get("laws") or [], key=lambda L: (L["rank"] if L["rank"] > 0 else 1e9)):
            if L["name"] not in names:
                names.append(L["name"])
    out = ["| law | " + " | ".join(study_label(st) for st in studies) + " |",
           "|---|" + "---|" * len(studies)]
    for n in names:
        cells = []
        for st in studies:
            L = next((L for L in st.get("laws") or [] if L["name"] == n), None)
            cells.append("–" if L is None else law_cell(L))
        out.append(f"| {n} | " + " | ".join(cells) + " |")
    out.append("")
    mine = ranked_names(study.get("laws") or [])
    for st in others:
        theirs = ranked_names(st.get("laws") or [])
        shared = [n for n in mine if n in theirs]
        same = shared == [n for n in theirs if n in shared]
        order = " > ".join(shared) if same else (
            " > ".join(shared) + " here, " + " > ".join(n for n in theirs if n in shared) +
            " there")
        out.append(f"- against {study_label(st)} (\"{st.get('name', '')}\"): "
                   f"{'the same order' if same else 'a different order'} of the "
                   f"{len(shared)} laws both fitted: {order}")
    return out


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dir")
    ap.add_argument("--out")
    ap.add_argument("--title", default="Adhesion laws fitted across the gravity levels")
    ap.add_argument("--note", default="")
    ap.add_argument("--compare", action="append", default=[])
    a = ap.parse_args(argv)
    with open(os.path.join(a.dir, "study.json")) as f:
        study = json.load(f)
    laws = study.get("laws") or []
    if not laws:
        print(f"laws_table: {a.dir}/study.json has no laws", file=sys.stderr)
        return 2
    grid = read_grid(os.path.join(a.dir, "laws.csv"))
    levels = study.get("levels") or []
    k = levels[0].get("coarse_grain") if levels else None
    quantity = laws[0].get("quantity", "the matched quantity")
    total_runs = sum(L["runs"] for L in laws)
    lines = [f"# {a.title}", "",
             f"Written by `scripts/laws_table.py` from `{os.path.join(a.dir, 'study.json')}` and "
             f"`laws.csv`: the study \"{study.get('name', '')}\" (engine {study.get('version', '?')}), "
             f"coarse grain k = {num(k)}, targets `{study.get('targets', {}).get('mode', '?')}` "
             f"(q = {quantity}); {len(laws)} laws, {total_runs} law runs, "
             f"{study.get('runs', '?')} runs in all.", ""]
    if a.note:
        lines += [a.note, ""]
    lines += ["Each law's one free parameter ran on a grid, at every level with replicate seeds; "
              "the fitted value minimises χ² over every level at once (docs/study.md, `laws:`). "
              "A value at which any level jammed is no candidate.", "",
              "## The fit", ""]
    lines += fit_table(laws)
    notes = [f"- {L['name']}: {L['message']}" for L in laws if L.get("message")]
    if notes:
        lines += [""] + notes
    if a.compare:
        others = []
        for d in a.compare:
            with open(os.path.join(d, "study.json")) as f:
                others.append(json.load(f))
        lines += ["", "## Against other studies", "",
                  "Rank: fitted value, χ²/dof and ΔAIC of each law here and in "
                  + ", ".join(f"`{os.path.join(d, 'study.json')}`" for d in a.compare)
                  + " (matched by name; a dash where a study has no such law).", ""]
        lines += compare_table(study, others)
    lines += ["", "## Every level at the fitted value", ""]
    lines += level_table(laws, quantity)
    sc = scatter_table(laws)
    if sc:
        lines += ["", "## The seeds' scatter", ""] + sc
    lines += ["", "## Every value of every grid", ""]
    lines += grid_tables(laws, grid)
    tests = study.get("static_tests") or []
    st = static_table(laws, tests, levels)
    if st:
        lines += ["## The static side", "",
                  "The hourglass's angle of repose from each law's runs at its fitted value, and "
                  "each static test run once with the law unchanged.", ""] + st + [""]
    bt = boundary_table(laws)
    if bt:
        lines += ["## Where the memory starts to matter", ""] + bt
    text = "\n".join(lines).rstrip() + "\n"
    if a.out:
        with open(a.out, "w") as f:
            f.write(text)
    else:
        sys.stdout.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
