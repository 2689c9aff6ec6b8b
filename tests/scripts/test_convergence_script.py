"""scripts/convergence.py on a synthetic sweep of known rates: R(0.063 G), beta, the adhesion's
relative rate, jams counted (not averaged) and the straight-line extrapolation to k = 1, in
docs' markdown and in the convergence.json that the gravity study's report reads."""

import json
import math
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
SCRIPT = os.path.join(ROOT, "scripts", "convergence.py")
G_LOW = 0.063


def run_dir(root, key, k, G, rule, fraction, seed, rate, discharged=1.0):
    d = os.path.join(root, "runs", key)
    os.makedirs(d)
    s = {"status": "completed", "coarse_grain": k, "g_level": G, "seed": seed,
         "mass_flow_rate_g_per_s": rate, "steady_mass_flow_rate_g_per_s": 1.2 * rate,
         "discharged_fraction": discharged, "angle_of_repose_deg": 25.0, "wall_seconds": 10.0,
         "n_particles": int(965 * (6 / k) ** 3), "adhesion_coarse_grain_rule": rule}
    with open(os.path.join(d, "summary.json"), "w") as f:
        json.dump(s, f)
    with open(os.path.join(d, "case.yaml"), "w") as f:
        f.write("  - {materials: [a, a], adhesion: {model: constant, fraction: %g, gravity: earth}}\n"
                % fraction if rule != "none" else "  - {materials: [a, a]}\n")


def test_ratios_jams_and_the_extrapolation(tmp_path):
    conv = str(tmp_path / "conv")
    # R(k) = 1.10 (none, flat) and 1.0 + 0.02 k (0.55 uN, stress): at k = 1 the line gives 1.02;
    # two seeds per point, +-1 % about the mean, so every standard error is known
    n = 0
    for k in (6, 4, 3):
        for seed, eps in ((1, 0.99), (2, 1.01)):
            v1 = 10.0 * eps
            for rule, frac, R in (("none", None, 1.10), ("stress", 2.56, 1.0 + 0.02 * k)):
                n += 1
                run_dir(conv, f"a{n}", k, 1.0, rule, frac, seed, v1)
                n += 1
                run_dir(conv, f"b{n}", k, G_LOW, rule, frac, seed, v1 * R * math.sqrt(G_LOW))
            # 7.3 uN at 0.063 G: jammed (discharged 30 %), counted and never averaged
            n += 1
            run_dir(conv, f"c{n}", k, G_LOW, "stress", 34, seed, 0.5, discharged=0.3)
            n += 1
            run_dir(conv, f"d{n}", k, 1.0, "stress", 34, seed, 8.0 * eps)
    md, png, js = (str(tmp_path / x) for x in ("c.md", "c.png", "c.json"))
    r = subprocess.run([sys.executable, SCRIPT, conv, "--md", md, "--png", png, "--json", js],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    out = json.load(open(js))
    assert out["runs"] == n
    by = {a["adhesion"]: a for a in out["adhesions"]}
    none, weak, strong = by["none"], by["stress f=2.56"], by["stress f=34"]
    for p in none["k"]:
        assert abs(p["R_rate"]["mean"] - 1.10) < 1e-12
        assert abs(p["beta_rate"]["mean"] - math.log(1.10) / math.log(G_LOW)) < 1e-12
    for p in weak["k"]:
        assert abs(p["R_rate"]["mean"] - (1.0 + 0.02 * p["k"])) < 1e-12
        # the same 1 G rate as none, so the relative rate there is 1
        assert abs(p["rel_1g"] - 1.0) < 1e-12
        assert abs(p["rel_low"] - (1.0 + 0.02 * p["k"]) / 1.10) < 1e-12
    x = weak["extrapolated_k1"]["R_rate"]
    assert abs(x["mean"] - 1.02) < 1e-9  # exact data on a line: the line
    for p in strong["k"]:
        assert p["jammed_low"] == 2 and p["jammed_1g"] == 0
        assert p["R_rate"] is None and p["rel_low"] is None
        assert abs(p["rel_1g"] - 0.8) < 1e-12
    text = open(md).read()
    assert "## (b) R(0.063 G) against k" in text
    assert "| 0.55 uN, stress rule | 1.020" in text
