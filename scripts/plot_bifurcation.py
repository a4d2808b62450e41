#!/usr/bin/env python3
"""Figures of `vibrocoat bifurcation` (reads the CSV/JSON files in DIR, writes PNGs there).

orbit_diagram.png: the brute-force orbit diagram (section values against the parameter) with the
    continued branches drawn on it (stable solid, unstable dashed) and the bifurcations marked.
branches.png: left, the largest |multiplier| along each branch; right, the period-doubling
    boundary in the (a/R, Fr) plane with the article's operating window (a/R 0.02-0.04, Fr 2-5)
    shaded and the flat-wall limit sqrt(4 + pi^2) drawn.
Usage: plot_bifurcation.py DIR
"""
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

MARKERS = {
    "period_doubling": ("o", "tab:red", "period doubling"),
    "fold": ("s", "tab:blue", "fold"),
    "branch_point": ("D", "tab:purple", "branch point"),
    "border_collision": ("^", "tab:green", "border collision"),
    "grazing": ("x", "tab:orange", "grazing"),
}


def read_csv(path):
    if not os.path.exists(path):
        return []
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def fnum(s):
    try:
        return float(s)
    except (TypeError, ValueError):
        return math.nan


def split_runs(points):
    """Split a polyline where the phase wraps (jump > pi) or stability changes."""
    runs, cur = [], []
    for p in points:
        if cur and (abs(p[1] - cur[-1][1]) > math.pi or p[2] != cur[-1][2]):
            if p[2] != cur[-1][2] and abs(p[1] - cur[-1][1]) <= math.pi:
                cur.append((p[0], p[1], cur[-1][2]))
            runs.append(cur)
            cur = []
        cur.append(p)
    if cur:
        runs.append(cur)
    return runs


def main(d):
    diagram = read_csv(os.path.join(d, "orbit_diagram.csv"))
    branches = read_csv(os.path.join(d, "branches.csv"))
    boundary = read_csv(os.path.join(d, "pd_boundary.csv"))
    with open(os.path.join(d, "bifurcations.json")) as f:
        special = json.load(f)
    summary = {}
    if os.path.exists(os.path.join(d, "summary.json")):
        with open(os.path.join(d, "summary.json")) as f:
            summary = json.load(f)
    pname = summary.get("param", "Fr")
    section = summary.get("section", "liftoff")
    model = summary.get("model", "")

    # Orbit diagram with branches.
    fig, ax = plt.subplots(figsize=(10, 6))
    xs = [fnum(r["param"]) for r in diagram]
    ys = [fnum(r["value"]) for r in diagram]
    ax.plot(xs, ys, ".", ms=1.5, color="k", alpha=0.5, rasterized=True, zorder=3,
            label="orbit diagram (brute force)")
    strobe = section == "strobe"
    if not strobe:
        series = {}
        for r in branches:
            key = (r["branch"], r["orbit_point"])
            series.setdefault(key, []).append((fnum(r["param"]), fnum(r["phase"]), r["stable"] == "1"))
        colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
        for (b, _), pts in series.items():
            c = colours[int(b) % len(colours)]
            for run in split_runs(pts):
                ax.plot([p[0] for p in run], [p[1] for p in run], "-" if run[0][2] else "--",
                        color=c, lw=1.2 if run[0][2] else 0.9)
        ax.plot([], [], "-", color="k", label="continued branch, stable")
        ax.plot([], [], "--", color="k", label="continued branch, unstable")
    shown = set()
    for sp in special:
        m, c, lab = MARKERS.get(sp["type"], ("*", "k", sp["type"]))
        ax.plot(sp["value"], sp.get("phase", 0) if not strobe else 0, m, color=c, ms=7,
                mfc="none" if m != "x" else c, mew=1.5, label=None if lab in shown else lab)
        shown.add(lab)
    ax.set_xlabel(pname)
    ax.set_ylabel({"strobe": "gap at the strobe phase (flat: g/omega^2, drum: m)", "impact": "impact phase (rad)"}
                  .get(section, "lift-off phase omega t mod 2 pi (rad)"))
    if not strobe:
        ax.set_ylim(0, 2 * math.pi)
    ax.set_title(f"{model} model: orbit diagram ({section} section) and continued branches")
    ax.legend(loc="upper left", fontsize=8, framealpha=0.9)
    fig.tight_layout()
    fig.savefig(os.path.join(d, "orbit_diagram.png"), dpi=130)
    plt.close(fig)

    # Multipliers and the PD boundary.
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(12, 5))
    series = {}
    for r in branches:
        if r["orbit_point"] != "0":
            continue
        series.setdefault(r["branch"], []).append((fnum(r["param"]), fnum(r["max_abs_multiplier"]),
                                                   r["period"]))
    for b, pts in series.items():
        a1.semilogy([p[0] for p in pts], [max(p[1], 1e-6) for p in pts], label=f"branch {b} (period {pts[0][2]})")
    a1.axhline(1, color="k", lw=0.8)
    a1.set_xlabel(pname)
    a1.set_ylabel("largest |multiplier| (1e-6 floor)")
    a1.set_title("stability along the branches")
    a1.legend(fontsize=7)
    a2.axvspan(0.02, 0.04, ymin=0, ymax=1, alpha=0)
    a2.fill_between([0.02, 0.04], [2, 2], [5, 5], color="tab:green", alpha=0.2,
                    label="operating window (a/R 0.02-0.04, Fr 2-5)")
    curve = read_csv(os.path.join(d, "pd_curve.csv"))
    cx = [fnum(r["a_over_R"]) for r in curve if r["found"] == "1"]
    cy = [fnum(r["Fr"]) for r in curve if r["found"] == "1"]
    if cx:
        a2.plot(cx, cy, "-", color="tab:red", label=f"period doubling, two-parameter continuation ({model})")
    bx = [fnum(r["a_over_R"]) for r in boundary if r.get("Fr_one_parameter", "nan") != "nan"]
    by = [fnum(r["Fr_one_parameter"]) for r in boundary if r.get("Fr_one_parameter", "nan") != "nan"]
    if bx:
        a2.plot(bx, by, "o", color="tab:red", mfc="none", label="one-parameter location at each a/R")
    # The flat-wall doubling of the bouncing orbit (MODEL.md; e = 0: sqrt(4 + pi^2)).
    e = float(summary.get("parameters", {}).get("restitution", "0") or 0)
    c = math.pi * (1 - e) / (1 + e)
    k = 2 * (1 + e * e) / (1 + e) ** 2
    a2.axhline(math.sqrt(c * c + k * k), color="tab:blue", ls="--",
               label=f"flat-wall limit (e = {e:g}) = {math.sqrt(c * c + k * k):.4f}")
    a2.axhline(5, color="0.4", ls=":", label="article: Fr about 5")
    a2.set_xlabel("a/R")
    a2.set_ylabel("Fr")
    a2.set_xlim(0, 0.06)
    a2.set_ylim(1.0 if e > 0 else 1.5, 6)
    a2.set_title("period-doubling boundary (period-1 orbit, multiplier -1)")
    a2.legend(fontsize=8, loc="lower right")
    fig.tight_layout()
    fig.savefig(os.path.join(d, "branches.png"), dpi=130)
    plt.close(fig)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
