#!/usr/bin/python3
"""Figures of a sandglass study (called by `sandglass study`; needs python3-matplotlib).

usage: plot_study.py OUT_DIR
reads OUT_DIR/levels.csv and OUT_DIR/study.json, writes OUT_DIR/fig_aor.png, fig_rate.png,
fig_force.png and fig_fadh.png; with `laws:` also fig_laws.png (from study.json's laws).
"""
import math
import sys
import textwrap

import sandglass_plot as sp


def finite(xs, ys, es=None):
    keep = [i for i in range(len(xs)) if math.isfinite(xs[i]) and math.isfinite(ys[i])]
    r = ([xs[i] for i in keep], [ys[i] for i in keep])
    if es is not None:
        r += ([es[i] if math.isfinite(es[i]) else 0.0 for i in keep],)
    return r


def main():
    out = sp.arguments(__doc__, 1, 1)[0]
    plt = sp.pyplot()
    rows = sp.read_csv(f"{out}/levels.csv")
    st = sp.read_json(f"{out}/study.json")
    G = sp.column(rows, "G")
    gmax = max(G) * 1.05 if G else 1.0
    gg = [gmax * k / 200 for k in range(1, 201)]
    dpi = 110

    # AoR against G (Fig. 5)
    fig, ax = plt.subplots(figsize=(6, 4))
    x, y, e = finite(G, sp.column(rows, "sweep_aor_deg"), sp.column(rows, "sweep_aor_sd_deg"))
    ax.errorbar(x, y, yerr=e, fmt="o", capsize=3, label="simulated, case's adhesion (sweep)")
    x, y = finite(G, sp.column(rows, "calibrated_aor_deg"))
    ax.plot(x, y, "s", mfc="none", label="simulated, calibrated adhesion")
    x, y = finite(G, sp.column(rows, "validation_aor_deg"))
    ax.plot(x, y, "^", mfc="none", label="simulated, fitted law F = aG + b")
    pts = st.get("targets", {}).get("angle_of_repose", [])
    if pts:
        ax.errorbar([p[0] for p in pts], [p[1] for p in pts], yerr=[p[2] for p in pts], fmt="k*",
                    capsize=3, label="measured")
    ax.set_xlabel("gravity G (g0)")
    ax.set_ylabel("angle of repose (deg)")
    ax.set_xlim(0, gmax)
    ax.set_ylim(bottom=0)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title("Angle of repose against gravity (cf. paper Fig. 5)", fontsize=10)
    fig.tight_layout()
    fig.savefig(f"{out}/fig_aor.png", dpi=dpi)
    plt.close(fig)

    # mass flow rate against G (Fig. 6)
    fig, ax = plt.subplots(figsize=(6, 4))
    t = st["targets"]
    if t.get("mode") == "ratio":
        # ratio targets: the 1 G level's (anchor's) rate times the target's v(G) / v(1 G)
        tg = finite(G, sp.column(rows, "target_g_per_s"))
        ax.plot(tg[0], tg[1], "k*", ms=9, label="targets: the 1 G rate x v(G)/v(1 G) of the paper")
        anchor = [v for g, v in zip(tg[0], tg[1]) if abs(g - 1.0) < 1e-9]
        if anchor and not t.get("points"):
            b = t["beta"]
            ax.plot(gg, [anchor[0] * g ** (b + 0.5) for g in gg], "k-", lw=1,
                    label=f"{anchor[0]:.4g} G^{b + 0.5:.4g} g/s (paper's shape)")
    elif t.get("points"):
        ax.errorbar([p[0] for p in t["points"]], [p[1] * t["scale"] for p in t["points"]],
                    yerr=[p[2] * t["scale"] for p in t["points"]], fmt="k*", capsize=3, label="target (measured)")
    else:
        a, b, s = t["alpha"], t["beta"], t["scale"]
        lab = f"target {a * s:.4g} G^{b + 0.5:.4g} g/s" + (f" (paper's law x {s:.3g})" if s != 1 else " (paper's law)")
        ax.plot(gg, [a * s * g ** (b + 0.5) for g in gg], "k-", lw=1, label=lab)
    x, y, e = finite(G, sp.column(rows, "sweep_rate_g_per_s"), sp.column(rows, "sweep_rate_sd_g_per_s"))
    ax.errorbar(x, y, yerr=e, fmt="o", capsize=3, label="uncalibrated (case's adhesion)")
    x, y, e = finite(G, sp.column(rows, "calibrated_rate_g_per_s"), sp.column(rows, "calibrated_rate_sem_g_per_s"))
    ax.errorbar(x, y, yerr=e, fmt="s", mfc="none", capsize=3, label="calibrated f_adh per level")
    x, y = finite(G, sp.column(rows, "validation_rate_g_per_s"))
    ax.plot(x, y, "^", ms=8, mfc="none", label="validation: fitted F = aG + b")
    ax.set_xlabel("gravity G (g0)")
    ax.set_ylabel("mass flow rate v_m (g/s)")
    ax.set_xlim(0, gmax)
    ax.set_ylim(bottom=0)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title("Mass flow rate against gravity (Eq. 2; cf. paper Fig. 6)", fontsize=10)
    fig.tight_layout()
    fig.savefig(f"{out}/fig_rate.png", dpi=dpi)
    plt.close(fig)

    # F against G with the fit (Fig. 7)
    fig, ax = plt.subplots(figsize=(6, 4))
    x, y, e = finite(G, [v * 1e6 for v in sp.column(rows, "F_N")], [v * 1e6 for v in sp.column(rows, "F_unc_N")])
    ax.errorbar(x, y, yerr=e, fmt="o", capsize=3, label="calibrated F = f_adh G g0 m_min")
    ff = st.get("force_fit", {})
    if ff.get("ok"):
        a, b = ff["a_N"] * 1e6, ff["b_N"] * 1e6
        ax.plot(gg, [a * g + b for g in gg], "C0--",
                label=f"fit F = {a:.3g} G + {b:.3g} uN, R^2 = {ff['r2']:.3f}")
    ax.plot(gg, [7.31 * g + 0.09 for g in gg], "k:", lw=1, label="paper: 7.31 G + 0.09 uN, R^2 = 0.980")
    ax.set_xlabel("gravity G (g0)")
    ax.set_ylabel("adhesive force F (uN)")
    ax.set_xlim(0, gmax)
    ax.set_ylim(bottom=0)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    pair = textwrap.fill("pair: " + st.get('pair', ''), 90)
    ax.set_title("Adhesive force against gravity (Eq. 4; cf. Fig. 7)\n" + pair, fontsize=8)
    fig.tight_layout()
    fig.savefig(f"{out}/fig_force.png", dpi=dpi)
    plt.close(fig)

    # f_adh against G
    fig, ax = plt.subplots(figsize=(6, 4))
    x, y, e = finite(G, sp.column(rows, "f_adh"), sp.column(rows, "f_adh_unc"))
    ax.errorbar(x, y, yerr=e, fmt="o", capsize=3, label="calibrated f_adh")
    st0 = st.get("calibration", [{}])
    if st0:
        lo, hi = st0[0].get("range", [None, None])
        if lo is not None:
            ax.axhspan(lo, hi, color="0.9", zorder=0, label="search range")
    ax.set_xlabel("gravity G (g0)")
    ax.set_ylabel("adhesion coefficient f_adh (-)")
    ax.set_xlim(0, gmax)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title("Calibrated adhesion coefficient against gravity", fontsize=10)
    fig.tight_layout()
    fig.savefig(f"{out}/fig_fadh.png", dpi=dpi)
    plt.close(fig)

    laws = st.get("laws") or []
    if laws:
        # each law's matched quantity at its fitted value over its target, against G: 1 is a
        # law that meets every level
        fig, ax = plt.subplots(figsize=(6, 4))
        num = lambda v: v if v is not None else math.nan
        drawn = False
        for law in laws:
            lv = law.get("levels") or []
            t = [num(p["target"]) for p in lv]
            x, y, e = finite([num(p["g"]) for p in lv],
                             [num(p["q"]) / t[i] if t[i] else math.nan for i, p in enumerate(lv)],
                             [num(p["q_stderr"]) / t[i] if t[i] else math.nan
                              for i, p in enumerate(lv)])
            if not x:
                continue
            value = law.get("value")
            label = f"{law['name']} ({law['parameter']} = {value:.3g}; rank {law['rank']})" \
                if value is not None else law["name"]
            ax.errorbar(x, y, yerr=e, fmt="o-", capsize=3, label=label)
            drawn = True
        ax.axhline(1.0, color="k", ls="--", label="target")
        ax.set_xlabel("gravity G (g0)")
        ax.set_ylabel(laws[0].get("quantity", "q") + " over its target")
        ax.set_xscale("log")
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=7)
        ax.set_title("Candidate adhesion laws, each fitted across the levels"
                     + ("" if drawn else " (none fitted)"), fontsize=10)
        fig.tight_layout()
        fig.savefig(f"{out}/fig_laws.png", dpi=dpi)
        plt.close(fig)


if __name__ == "__main__":
    sys.exit(main())
