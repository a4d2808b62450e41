#!/usr/bin/env python3
"""The (mu, Fr) period-doubling boundary at a/R 0.03 under the impact-friction rules.

Reads DIR/by_mu_kept/pd_boundary.csv, DIR/by_mu_coulomb*/pd_boundary.csv and (if present)
DIR/by_mu_floor*/pd_boundary.csv (runs of
`vibrocoat bifurcation --mu 0.4 --impact-friction RULE --boundary-param mu ...`, see
docs/bifurcation.md), writes one CSV (impact_friction, mu, Fr, converged, Fr_one_parameter,
converged_one_parameter, run) and a PNG with both rules, the mu = inf `stick` value and the
`coulomb` period-1 orbit's stick/slip border curve (data/bifurcation/stick_slip_border_mu.csv:
its landing sticks above Fr_border).
usage: plot_pd_boundary_mu.py DIR OUT.csv OUT.png
"""
import csv
import glob
import os

from plot_common import pd_axes, plt, read_csv, save_figure, script_main, write_csv

STICK_003 = 4.24160744  # mu = inf, stick, a/R 0.03 (docs/bifurcation.md)
BORDER_CSV = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "data", "bifurcation",
                          "stick_slip_border_mu.csv")


def read_border(path):
    """(mu, Fr_border) of the converged rows; the file's first line is a '#' comment."""
    with open(path, newline="") as f:
        rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
    pts = [(float(r["mu"]), float(r["Fr_border"])) for r in rows if r["border_converged"] == "1"]
    return sorted(pts)


def main(d, out_csv, out_png):
    rows = []
    for rule in ("kept", "coulomb", "floor"):
        for run in sorted(glob.glob(os.path.join(d, f"by_mu_{rule}*"))):
            if not os.path.isdir(run):
                continue
            for r in read_csv(os.path.join(run, "pd_boundary.csv")):
                rows.append({"impact_friction": rule, "mu": r["mu"], "Fr": r["Fr"],
                             "converged": r["converged"], "Fr_one_parameter": r["Fr_one_parameter"],
                             "converged_one_parameter": r["converged_one_parameter"],
                             "run": os.path.basename(run)})
    rows.sort(key=lambda r: (r["impact_friction"], float(r["mu"])))
    write_csv(out_csv, rows, list(rows[0].keys()))

    fig, ax = plt.subplots(figsize=(6.5, 4.5))
    for rule, colour in (("kept", "tab:blue"), ("coulomb", "tab:orange"), ("floor", "tab:purple")):
        pts = [r for r in rows if r["impact_friction"] == rule and r["converged"] == "1"]
        if not pts:
            continue
        if rule == "floor":
            rule = "floor k 0.66"
        ax.plot([float(r["mu"]) for r in pts], [float(r["Fr"]) for r in pts], "o-", color=colour,
                ms=4, label=f"{rule} (two-parameter continuation)")
    border = read_border(BORDER_CSV)
    ax.plot([m for m, _ in border], [fr for _, fr in border], "s-", color="tab:green", ms=3,
            lw=1.2, label="coulomb: period-1 stick/slip border (sticks above)")
    ax.axhline(STICK_003, color="tab:red", lw=1, ls="--", label=f"mu = inf, stick: {STICK_003}")
    pd_axes(ax, "a/R 0.03, psi* = 0, e = 0: period-1 orbit doubles")
    ax.legend(fontsize=7, loc="center right")
    fig.tight_layout()
    save_figure(fig, out_png)


if __name__ == "__main__":
    script_main(main, __doc__, 3)
