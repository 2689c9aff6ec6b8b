#!/usr/bin/python3
"""The coarse-grain convergence write-up: docs/convergence.md and its figure, from the runs of
examples/study/convergence.yaml (and flip.yaml), finished or not.

usage: scripts/convergence.py CONV_OUT [FLIP_OUT] [--md docs/convergence.md]
                              [--png docs/img/convergence.png]

Reads every finished run in CONV_OUT/runs/*/summary.json (a study still running is read as far
as it got; each run names its k, G, seed and adhesion rule in its summary), groups them by
(k, G, adhesion), and writes:
  (a) the cohesionless rates against k, raw and corrected by Beverloo's (D - k_B d)^1.5 to the
      real beads' size;
  (b) R(0.063 G) = v(0.063) / (v(1) sqrt(0.063)) against k for each adhesion (none, the stress
      rule, the bond rule), and beta = ln R / ln 0.063;
  (c) R and beta extrapolated to k -> 1 (weighted line in k through the measured k);
  (d) from FLIP_OUT: beta against the flip duration.
Jammed runs (discharged_fraction < 0.95) are counted, never averaged.
"""
import argparse
import glob
import json
import math
import os
import re
import sys

THROAT_M = 8e-3          # the vessel of examples/study/hourglass.yaml
D_REAL_M = 258e-6        # the middle of Table 1's sizes (27.4 / 45.2 / 27.4 % of 222 / 258 / 294 um)
K_BEVERLOO = 1.5         # W ~ (D - k_B d)^1.5 for a slot
G_LOW = 0.063
BETA_PAPER = 0.0836
JAM_BELOW = 0.95


def adhesion_tag(rule, fraction):
    """none, or RULE f=FRACTION (the real-bead fraction the case states)."""
    if rule in ("none", "?") or fraction is None:
        return rule
    return f"{rule} f={fraction:g}"


def load_runs(out):
    runs = []
    for p in sorted(glob.glob(os.path.join(out, "runs", "*", "summary.json"))):
        with open(p) as f:
            s = json.load(f)
        if s.get("status") not in ("completed", "failed"):
            continue
        case = open(os.path.join(os.path.dirname(p), "case.yaml")).read()
        # the beads' adhesion: the first interaction's block of the plain case (the stated,
        # real-bead fraction); the flip: its phase's length
        fraction = None
        m = re.search(r"adhesion: \{model: constant, fraction: ([0-9.eE+-]+)", case)
        if m:
            fraction = float(m.group(1))
        flip = None
        if s.get("flip_end_s") is not None and s.get("flip_start_s") is not None:
            flip = round(s["flip_end_s"] - s["flip_start_s"], 4)
        runs.append({
            "k": s.get("coarse_grain"), "G": s.get("g_level"), "seed": s.get("seed"),
            "rule": adhesion_tag(s.get("adhesion_coarse_grain_rule", "?"), fraction),
            "flip": flip,
            "status": s["status"], "rate": s.get("mass_flow_rate_g_per_s"),
            "steady": s.get("steady_mass_flow_rate_g_per_s"),
            "discharged": s.get("discharged_fraction"), "aor": s.get("angle_of_repose_deg"),
            "wall": s.get("wall_seconds", 0.0), "n": s.get("n_particles"),
        })
    return runs


def stats(values):
    v = [x for x in values if x is not None and math.isfinite(x)]
    n = len(v)
    if n == 0:
        return (float("nan"), float("nan"), 0)
    m = sum(v) / n
    se = math.sqrt(sum((x - m) ** 2 for x in v) / (n - 1) / n) if n > 1 else float("nan")
    return (m, se, n)


def group(runs, keyf):
    out = {}
    for r in runs:
        out.setdefault(keyf(r), []).append(r)
    return out


def point(rs, key):
    ok = [r for r in rs if r["status"] == "completed" and (r["discharged"] or 0) >= JAM_BELOW]
    jams = sum(1 for r in rs if r["status"] == "completed" and (r["discharged"] or 0) < JAM_BELOW)
    fails = sum(1 for r in rs if r["status"] != "completed")
    m, se, n = stats([r[key] for r in ok])
    return {"mean": m, "se": se, "n": n, "jammed": jams, "failed": fails}


def ratio(lo, hi):
    """R = v(G_LOW) / (v(1) sqrt(G_LOW)) and its standard error."""
    if lo["n"] == 0 or hi["n"] == 0:
        return (float("nan"), float("nan"))
    R = lo["mean"] / (hi["mean"] * math.sqrt(G_LOW))
    rel = math.hypot(lo["se"] / lo["mean"], hi["se"] / hi["mean"])
    return (R, R * rel)


def beta_of(R, se):
    if not (R > 0):
        return (float("nan"), float("nan"))
    return (math.log(R) / math.log(G_LOW), se / R / abs(math.log(G_LOW)))


def line_fit(xs, ys, ses):
    """Weighted least squares y = a + b x; returns (a, se_a, b, se_b) or None."""
    pts = [(x, y, s) for x, y, s in zip(xs, ys, ses) if math.isfinite(y) and s > 0]
    if len(pts) < 2:
        return None
    w = [1.0 / s ** 2 for _, _, s in pts]
    S = sum(w)
    Sx = sum(wi * x for wi, (x, _, _) in zip(w, pts))
    Sy = sum(wi * y for wi, (_, y, _) in zip(w, pts))
    Sxx = sum(wi * x * x for wi, (x, _, _) in zip(w, pts))
    Sxy = sum(wi * x * y for wi, (x, y, _) in zip(w, pts))
    det = S * Sxx - Sx * Sx
    if det <= 0:
        return None
    a = (Sxx * Sy - Sx * Sxy) / det
    b = (S * Sxy - Sx * Sy) / det
    return (a, math.sqrt(Sxx / det), b, math.sqrt(S / det))


def beverloo(k):
    """Beverloo's factor from k-fold beads to the real ones in the same throat."""
    return ((THROAT_M - K_BEVERLOO * D_REAL_M) / (THROAT_M - K_BEVERLOO * D_REAL_M * k)) ** 1.5


def f(v, d=3):
    return "–" if v is None or not math.isfinite(v) else f"{v:.{d}f}"


def pm(m, se, d=3):
    if not math.isfinite(m):
        return "–"
    return f"{m:.{d}f} ± {se:.{d}f}" if math.isfinite(se) else f"{m:.{d}f}"


RULES = [("none", "no adhesion"),
         ("stress f=34", "7.3 uN, stress rule (F ~ k²)"), ("bond f=34", "7.3 uN, bond rule (F ~ k³)"),
         ("stress f=2.56", "0.55 uN, stress rule"), ("bond f=2.56", "0.55 uN, bond rule")]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("conv")
    ap.add_argument("flip", nargs="?")
    ap.add_argument("--md", default="docs/convergence.md")
    ap.add_argument("--png", default="docs/img/convergence.png")
    ap.add_argument("--json", default=None,
                    help="the numbers as JSON (default: CONV/convergence.json); the gravity "
                         "study's report reads it (study file key `convergence`)")
    a = ap.parse_args()
    runs = load_runs(a.conv)
    if not runs:
        sys.exit(f"{a.conv}: no finished runs")
    by = group(runs, lambda r: (r["k"], r["G"], r["rule"]))
    ks = sorted({r["k"] for r in runs}, reverse=True)
    P = {key: {"rate": point(rs, "rate"), "steady": point(rs, "steady"), "aor": point(rs, "aor"),
               "wall": sum(r["wall"] for r in rs), "n": rs[0]["n"]} for key, rs in by.items()}
    total_wall = sum(r["wall"] for r in runs)

    md = ["# Coarse-grain convergence of the reduced hourglass", "",
          "Written by `scripts/convergence.py " + " ".join(x for x in [a.conv, a.flip] if x) +
          "` from the runs of `examples/study/convergence.yaml`" +
          (" and `examples/study/flip.yaml`" if a.flip else "") +
          f" as far as they have run: {len(runs)} runs, {total_wall / 3600:.2f} core-hours. "
          "The finished runs' summaries are kept in git (`docs/data/convergence`, "
          "`docs/data/flip`, by `scripts/keep-runs.sh`); to go on, seed a study with them and "
          "rerun it, then keep and rewrite: `mkdir -p out/convergence && cp -r "
          "docs/data/convergence/runs out/convergence/ && build/release/sandglass study "
          "examples/study/convergence.yaml --out out/convergence && scripts/keep-runs.sh "
          "out/convergence docs/data/convergence && scripts/convergence.py docs/data/convergence "
          "docs/data/flip` (likewise for flip.yaml).", "",
          "The vessel is fixed (the default study's: 8 mm throat, 6.5 mm slab, 6.72 g of Table 1 "
          "beads); the beads are k times their size (k³ fewer). The adhesion, where there is "
          "one, is held fixed in G (`gravity: earth`) at one of two real-bead magnitudes: f = 34, "
          "F = 34 g0 m(222 um) = 7.3 uN for two of the smallest real beads (Eq. 4's F at 1 G), or "
          "f = 2.56, 0.55 uN (Eq. 4's F at 0.063 G); scaled to the coarse pair by the stress rule "
          "(k² F) or the bond rule (k³ F) (`adhesion.coarse_grain_rule`, docs/case-format.md). Rates: Eq. 2's mass flow "
          "rate (`rate`) and the steady 20-80 % rate (`steady`), mean ± standard error over the "
          "seeds that emptied the upper part; n the seeds, `jam` those that did not (counted, "
          "never averaged).", ""]

    # (a) cohesionless rates against k
    md += ["## (a) The cohesionless rate against k", "",
           f"Beverloo's correction to the real beads: x ((D - {K_BEVERLOO} d) / (D - {K_BEVERLOO}"
           f" k d))^1.5 with D = {THROAT_M * 1e3:g} mm, d = {D_REAL_M * 1e6:g} um (the middle "
           "size). A model whose only coarse-graining error is Beverloo's gives the same "
           "corrected rate at every k.", "",
           "| G | k | beads | rate (g/s) | n | corrected | steady (g/s) | corrected |",
           "|---|---|---|---|---|---|---|---|"]
    for G in (1.0, G_LOW):
        for k in ks:
            p = P.get((k, G, "none"))
            if not p:
                continue
            c = beverloo(k)
            r, s = p["rate"], p["steady"]
            md.append(f"| {G:g} | {k:g} | {p['n']} | {pm(r['mean'], r['se'], 2)} | {r['n']} | "
                      f"{pm(r['mean'] * c, r['se'] * c, 2)} | {pm(s['mean'], s['se'], 2)} | "
                      f"{pm(s['mean'] * c, s['se'] * c, 2)} |")
    md.append("")

    # (b) R(0.063) against k per adhesion
    md += ["## (b) R(0.063 G) against k", "",
           "R = v(0.063 G) / (v(1 G) sqrt(0.063)); beta = ln R / ln 0.063 (the experiment: "
           f"+{BETA_PAPER}, R = {G_LOW ** BETA_PAPER:.3f}). The adhesion's effect on the rate "
           "at each level is `rel` = v(adhesion) / v(none) at the same k and G.", "",
           "| adhesion | k | R (rate) | beta (rate) | R (steady) | beta (steady) | rel 1 G | "
           "rel 0.063 G | jams (1 G / 0.063 G) |", "|---|---|---|---|---|---|---|---|---|"]
    R_of = {}
    for rule, name in RULES:
        for k in ks:
            hi, lo = P.get((k, 1.0, rule)), P.get((k, G_LOW, rule))
            if not hi or not lo:
                continue
            Rr = ratio(lo["rate"], hi["rate"])
            Rs = ratio(lo["steady"], hi["steady"])
            R_of[(rule, k)] = (Rr, Rs)
            br, bs = beta_of(*Rr), beta_of(*Rs)
            rel = []
            for G in (1.0, G_LOW):
                n0, a0 = P.get((k, G, "none")), P.get((k, G, rule))
                if n0 and a0 and n0["rate"]["n"] and a0["rate"]["n"]:
                    rel.append(f(a0["rate"]["mean"] / n0["rate"]["mean"]))
                else:
                    rel.append("–")
            md.append(f"| {name} | {k:g} | {pm(*Rr)} | {pm(*br)} | {pm(*Rs)} | {pm(*bs)} | "
                      f"{rel[0]} | {rel[1]} | {hi['rate']['jammed']} / {lo['rate']['jammed']} |")
    md.append("")
    # which rule is flat in k
    md += ["Flat in k within 2 standard errors (Eq. 2's R, every pair of measured k):", ""]
    for rule, name in RULES:
        pts = [(k, R_of[(rule, k)][0]) for k in ks if (rule, k) in R_of and
               math.isfinite(R_of[(rule, k)][0][0])]
        if len(pts) < 2:
            md.append(f"- {name}: fewer than two k measured")
            continue
        worst = max(abs(p1[1][0] - p2[1][0]) / math.hypot(p1[1][1], p2[1][1])
                    for i, p1 in enumerate(pts) for p2 in pts[i + 1:])
        md.append(f"- {name}: largest difference {worst:.2f} standard errors over k = "
                  f"{', '.join(f'{k:g}' for k, _ in pts)}: "
                  f"{'flat' if worst <= 2 else 'not flat'}")
    md.append("")

    # (c) extrapolation to k -> 1
    md += ["## (c) Extrapolated to k = 1", "",
           "A weighted straight line in k through the measured R (each point by 1 / se²), "
           "evaluated at k = 1; its standard error from the fit. With two k the line goes through "
           "both, and its error grows with the distance from them.", "",
           "| adhesion | rate: R(k=1) | beta(k=1) | steady: R(k=1) | beta(k=1) |",
           "|---|---|---|---|---|"]
    extrap = {}
    for rule, name in RULES:
        cells = []
        for which in (0, 1):
            pts = [(k, R_of[(rule, k)][which]) for k in ks if (rule, k) in R_of]
            fit = line_fit([k for k, _ in pts], [v[0] for _, v in pts], [v[1] for _, v in pts])
            if not fit:
                cells += ["–", "–"]
                continue
            A, sA, B, sB = fit
            R1 = A + B
            # var(a + b) = var(a) + var(b) + 2 cov(a, b); cov from the same normal equations
            xs = [k for k, _ in pts]
            w = [1.0 / v[1] ** 2 for _, v in pts]
            S, Sx = sum(w), sum(wi * x for wi, x in zip(w, xs))
            Sxx = sum(wi * x * x for wi, x in zip(w, xs))
            det = S * Sxx - Sx * Sx
            cov = -Sx / det
            sR1 = math.sqrt(max(sA ** 2 + sB ** 2 + 2 * cov, 0.0))
            extrap[(rule, which)] = (R1, sR1)
            cells += [pm(R1, sR1), pm(*beta_of(R1, sR1))]
        md.append(f"| {name} | " + " | ".join(cells) + " |")
    md.append("")

    # (d) flip
    if a.flip:
        fr = load_runs(a.flip)
        fb = group(fr, lambda r: (r["flip"], r["G"], r["rule"]))
        flips = sorted({r["flip"] for r in fr if r["flip"] is not None})
        md += ["## (d) The flip duration", "",
               "Eq. 2's interval starts at t0, mid-flip, so the flip's second half is inside it, "
               "and it weighs more in the 0.4 s discharge at 1 G than in the 1.5 s one at 0.063 G. "
               "k = 6; beta by Eq. 2 and by the steady rate.", "",
               "| adhesion | flip (s) | beta (rate) | beta (steady) | n (1 G / 0.063 G) |",
               "|---|---|---|---|---|"]
        for rule, name in RULES:
            for fl in flips:
                hi, lo = fb.get((fl, 1.0, rule)), fb.get((fl, G_LOW, rule))
                if not hi or not lo:
                    continue
                ph, pl = point(hi, "rate"), point(lo, "rate")
                sh, sl = point(hi, "steady"), point(lo, "steady")
                md.append(f"| {name} | {fl:g} | {pm(*beta_of(*ratio(pl, ph)))} | "
                          f"{pm(*beta_of(*ratio(sl, sh)))} | {ph['n']} / {pl['n']} |")
        md.append("")

    # the numbers for the gravity study's report (its k against the extrapolated k -> 1)
    def cell(v):  # a mean and its standard error (None where one seed gives none)
        if v is None or v[0] is None or not math.isfinite(v[0]):
            return None
        return {"mean": v[0], "se": v[1] if v[1] is not None and math.isfinite(v[1]) else None}
    rel = {}
    for rule, _ in RULES:
        for k in ks:
            for G in (1.0, G_LOW):
                n0, a0 = P.get((k, G, "none")), P.get((k, G, rule))
                if n0 and a0 and n0["rate"]["n"] and a0["rate"]["n"]:
                    rel[(rule, k, G)] = a0["rate"]["mean"] / n0["rate"]["mean"]
    out = {"source": "scripts/convergence.py " + a.conv, "runs": len(runs),
           "core_hours": total_wall / 3600, "low_g": G_LOW, "beta_paper": BETA_PAPER,
           "adhesions": []}
    for rule, name in RULES:
        entry = {"adhesion": rule, "name": name, "k": [],
                 "extrapolated_k1": {"R_rate": cell(extrap.get((rule, 0))),
                                     "beta_rate": cell(beta_of(*extrap[(rule, 0)]) if (rule, 0) in extrap else None),
                                     "R_steady": cell(extrap.get((rule, 1))),
                                     "beta_steady": cell(beta_of(*extrap[(rule, 1)]) if (rule, 1) in extrap else None)}}
        for k in ks:
            hi, lo = P.get((k, 1.0, rule)), P.get((k, G_LOW, rule))
            if not hi and not lo:
                continue
            Rr, Rs = R_of.get((rule, k), (None, None))
            entry["k"].append({
                "k": k, "R_rate": cell(Rr), "beta_rate": cell(beta_of(*Rr) if Rr else None),
                "R_steady": cell(Rs), "beta_steady": cell(beta_of(*Rs) if Rs else None),
                "rel_1g": rel.get((rule, k, 1.0)), "rel_low": rel.get((rule, k, G_LOW)),
                "jammed_1g": hi["rate"]["jammed"] if hi else None,
                "jammed_low": lo["rate"]["jammed"] if lo else None})
        out["adhesions"].append(entry)
    json_path = a.json or os.path.join(a.conv, "convergence.json")
    with open(json_path, "w") as fo:
        json.dump(out, fo, indent=1, allow_nan=False)
        fo.write("\n")
    print(f"wrote {json_path}")

    # the points measured, for the record
    md += ["## Every point", "", "| k | G | adhesion | beads | rate (g/s) | steady (g/s) | AoR (deg) "
           "| n | jammed | failed | core-s |", "|---|---|---|---|---|---|---|---|---|---|---|"]
    for (k, G, rule) in sorted(P, key=lambda t: (-t[0], -t[1], t[2])):
        p = P[(k, G, rule)]
        md.append(f"| {k:g} | {G:g} | {rule} | {p['n']} | {pm(p['rate']['mean'], p['rate']['se'], 2)}"
                  f" | {pm(p['steady']['mean'], p['steady']['se'], 2)} | "
                  f"{pm(p['aor']['mean'], p['aor']['se'], 1)} | {p['rate']['n']} | "
                  f"{p['rate']['jammed']} | {p['rate']['failed']} | {p['wall']:.0f} |")
    md.append("")
    md.append("![(a) cohesionless rate against k; (b) R(0.063 G) against k]"
              f"({os.path.relpath(a.png, os.path.dirname(a.md))})")
    os.makedirs(os.path.dirname(a.md) or ".", exist_ok=True)
    with open(a.md, "w") as fo:
        fo.write("\n".join(md) + "\n")
    print(f"wrote {a.md}")

    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib missing: no figure")
        return
    fig, (ax0, ax1) = plt.subplots(1, 2, figsize=(10, 4))
    for G, mk in ((1.0, "o"), (G_LOW, "s")):
        xs, ys, es, yc = [], [], [], []
        for k in ks:
            p = P.get((k, G, "none"))
            if p and p["rate"]["n"]:
                xs.append(k)
                ys.append(p["rate"]["mean"])
                es.append(p["rate"]["se"] if math.isfinite(p["rate"]["se"]) else 0)
                yc.append(p["rate"]["mean"] * beverloo(k))
        ax0.errorbar(xs, ys, yerr=es, marker=mk, capsize=3, label=f"{G:g} G raw")
        ax0.plot(xs, yc, marker=mk, ls="--", label=f"{G:g} G, Beverloo to k = 1")
    ax0.set_xlabel("coarse grain k")
    ax0.set_ylabel("Eq. 2 rate (g/s), no adhesion")
    ax0.set_title("(a) cohesionless rate")
    ax0.legend(fontsize=7)
    for rule, name in RULES:
        pts = [(k, R_of[(rule, k)][0]) for k in ks if (rule, k) in R_of]
        if not pts:
            continue
        ax1.errorbar([k for k, _ in pts], [v[0] for _, v in pts],
                     yerr=[v[1] if math.isfinite(v[1]) else 0 for _, v in pts], marker="o",
                     capsize=3, label=name)
        if (rule, 0) in extrap:
            R1, s1 = extrap[(rule, 0)]
            ax1.errorbar([1.0], [R1], yerr=[s1] if math.isfinite(s1) else None, marker="x",
                         capsize=3, color="k", alpha=0.5)
    ax1.axhline(G_LOW ** BETA_PAPER, color="k", ls=":", label=f"experiment (beta {BETA_PAPER})")
    ax1.set_xlabel("coarse grain k")
    ax1.set_ylabel("R(0.063 G), Eq. 2 rate")
    ax1.set_title("(b) R = v(0.063) / (v(1) sqrt(0.063)); x: extrapolated")
    ax1.legend(fontsize=7)
    fig.tight_layout()
    os.makedirs(os.path.dirname(a.png) or ".", exist_ok=True)
    fig.savefig(a.png, dpi=110)
    print(f"wrote {a.png}")


if __name__ == "__main__":
    main()
