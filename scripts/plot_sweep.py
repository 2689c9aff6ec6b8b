#!/usr/bin/python3
"""Figures of a sandglass sweep study (called by `sandglass study` for `kind: sweep`; needs
python3-matplotlib).

usage: plot_sweep.py OUT_DIR
reads OUT_DIR/study.json, writes OUT_DIR/sweep_KEY.png for every key: the key's mean over the
completed, unjammed runs of each grid point against the first grid axis (error bars: standard
error), one line per combination of the other axes; points with jammed runs are ringed.
"""
import json
import math
import sys

import sandglass_plot as sp


def label(v):
    return json.dumps(v, separators=(",", ":")) if isinstance(v, (dict, list)) else str(v)


def main():
    out = sp.arguments(__doc__, 1, 1)[0]
    plt = sp.pyplot()
    s = sp.read_json(f"{out}/study.json")
    grid = s["grid"]
    x_path = grid[0]["path"]
    xs = grid[0]["values"]
    numeric = all(isinstance(v, (int, float)) for v in xs)
    others = [g["path"] for g in grid[1:]]
    for key in s["keys"]:
        fig, ax = plt.subplots(figsize=(6.4, 4.2))
        lines = {}
        for p in s["points"]:
            tag = ", ".join(f"{o}={label(p['values'][o])}" for o in others) or key
            lines.setdefault(tag, []).append(p)
        for tag, pts in lines.items():
            xv, yv, ev, jam = [], [], [], []
            for p in pts:
                x = p["values"][x_path]
                xv.append(x if numeric else xs.index(x))
                y = p.get(key)
                yv.append(float("nan") if y is None else y)
                e = p.get(key + "_stderr")
                ev.append(0.0 if e is None else e)
                jam.append(p["jammed"] > 0)
            eb = ax.errorbar(xv, yv, yerr=ev, marker="o", capsize=3, label=tag)
            for x, y, j in zip(xv, yv, jam):
                if j:
                    ax.plot([x], [0.0 if math.isnan(y) else y], "o", ms=12, mfc="none",
                            mec=eb[0].get_color())
        if not numeric:
            ax.set_xticks(range(len(xs)))
            ax.set_xticklabels([label(v) for v in xs], rotation=20, fontsize=7)
        ax.set_xlabel(x_path)
        ax.set_ylabel(key)
        ax.set_title(f"{s['name']}: {key}", fontsize=9)
        if len(lines) > 1:
            ax.legend(fontsize=6)
        fig.tight_layout()
        fig.savefig(f"{out}/sweep_{key}.png", dpi=110)
        plt.close(fig)


if __name__ == "__main__":
    sys.exit(main())
