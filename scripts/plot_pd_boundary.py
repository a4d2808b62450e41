#!/usr/bin/env python3
"""The period-doubling boundary figure (scripts/pd_boundary_figure.sh runs the curves).

Reads DIR/{stick,mu0.4,mu0.9,by_mu}/pd_boundary.csv and summary.json, writes one CSV with
every curve (curve, a_over_R, mu, mu_inf_impact, Fr, converged, Fr_one_parameter, ...) and a PNG:
left, Fr at the period doubling against a/R (the article's operating window shaded, the flat-wall
limit sqrt(4 + pi^2) drawn); right, against the wall friction mu at a/R 0.03.
usage: plot_pd_boundary.py DIR OUT.csv OUT.png
"""
import json
import math
import os

from plot_common import pd_axes, plt, read_csv, save_figure, script_main, write_csv

CURVES = [  # directory, label, colour
    ("stick", "mu = inf, stick (v_t zeroed at impact)", "tab:red"),
    ("mu0.4", "mu = 0.4 (kept)", "tab:blue"),
    ("mu0.9", "mu = 0.9 (kept)", "tab:cyan"),
    ("by_mu", "a/R = 0.03, mu varied (kept)", "tab:blue"),
]
FIELDS = ["curve", "a_over_R", "mu", "mu_inf_impact", "Fr", "converged", "type", "Fr_one_parameter",
          "converged_one_parameter", "type_one_parameter", "method"]


def num(s):
    try:
        return float(s)
    except (TypeError, ValueError):
        return math.nan


def main(d, out_csv, out_png):
    rows = []
    for name, _, _ in CURVES:
        with open(os.path.join(d, name, "summary.json")) as f:
            par = json.load(f)["parameters"]
        for r in read_csv(os.path.join(d, name, "pd_boundary.csv")):
            by_mu = "mu" in r
            rows.append({
                "curve": name,
                "a_over_R": par.get("a_over_R", "0.03") if by_mu else r["a_over_R"],
                "mu": r["mu"] if by_mu else par.get("mu", "inf"),
                # the impact rule of mu = inf only (finite mu keeps v_t at impact)
                "mu_inf_impact": par.get("mu_inf_impact", "stick") if name == "stick" else "",
                "Fr": r["Fr"], "converged": r["converged"], "type": r["type"],
                "Fr_one_parameter": r["Fr_one_parameter"],
                "converged_one_parameter": r["converged_one_parameter"],
                "type_one_parameter": r["type_one_parameter"], "method": r["method"],
            })
    write_csv(out_csv, rows, FIELDS)

    fig, (a1, a2) = plt.subplots(1, 2, figsize=(12, 4.8))
    a1.fill_between([0.02, 0.04], [2, 2], [5, 5], color="tab:green", alpha=0.15,
                    label="operating window (a/R 0.02-0.04, Fr 2-5)")
    for name, label, colour in CURVES:
        pts = [r for r in rows if r["curve"] == name]
        key = "mu" if name == "by_mu" else "a_over_R"
        ax = a2 if name == "by_mu" else a1
        x = [num(r[key]) for r in pts if r["converged"] == "1"]
        y = [num(r["Fr"]) for r in pts if r["converged"] == "1"]
        ls = "--" if name == "mu0.9" else "-"
        ax.plot(x, y, ls, color=colour, lw=1.5, label=label + " (two-parameter continuation)")
        ox = [num(r[key]) for r in pts if r["converged_one_parameter"] == "1"]
        oy = [num(r["Fr_one_parameter"]) for r in pts if r["converged_one_parameter"] == "1"]
        ax.plot(ox, oy, "o", color=colour, mfc="none", ms=5)
    stick = [num(r["Fr"]) for r in rows if r["curve"] == "stick" and num(r["a_over_R"]) == 0.03]
    if stick:
        a2.axhline(stick[0], color="tab:red", lw=1.5, label=f"mu = inf, stick: {stick[0]:.4f}")
    pd_axes(a1, "period-1 orbit doubles (psi* = 0, e = 0): Fr against a/R", xlabel="a/R", log_x=False)
    pd_axes(a2, "a/R 0.03: Fr against mu (the orbit never slides)")
    a1.plot([], [], "o", color="k", mfc="none", label="one-parameter location at each value")
    a1.set_xlim(0.008, 0.052)
    for ax in (a1, a2):
        ax.set_ylim(3.6, 4.8)
        ax.legend(fontsize=7, loc="upper left")
    fig.tight_layout()
    save_figure(fig, out_png)


if __name__ == "__main__":
    script_main(main, __doc__, 3)
