"""Figures of a `vibrocoat dem --spray` run (coating/): coating.png with four panels: the
residence-time and cycle-time histograms of the passes, CoV_inter against coating time (measured
directly from the per-tablet masses, the renewal prediction, and t^(-1/2) lines, extrapolated to
the production time), and the histogram of the per-tablet coating mass.

usage: python3 scripts/plot_coating.py OUT_DIR
"""
import json
import os
import sys

import numpy as np

from plot_common import plt, read_csv, save_figure


def column(rows, key, only_complete=False):
    out = []
    for r in rows:
        if only_complete and r.get("complete") != "1":
            continue
        if r[key] != "":
            out.append(float(r[key]))
    return np.array(out)


def main(out):
    with open(os.path.join(out, "coating_summary.json")) as f:
        s = json.load(f)
    passes = read_csv(os.path.join(out, "passes.csv"))
    tablets = read_csv(os.path.join(out, "coating.csv"))
    series = read_csv(os.path.join(out, "cov_vs_time.csv"))
    res = column(passes, "residence", only_complete=True)
    cyc = column(passes, "cycle_to_next")
    mass = column(tablets, "mass")
    fig, axes = plt.subplots(2, 2, figsize=(11, 8))
    ax = axes[0][0]
    if res.size:
        ax.hist(res, bins=40, color="tab:blue", alpha=0.8)
    rt = s["residence_time"]
    ax.set_title(f"residence time per pass: mean {rt['mean']:.3g} s, std {rt['std']:.3g} s "
                 f"({rt['count']} passes)", fontsize=9)
    ax.set_xlabel("residence time T (s)")
    ax.set_ylabel("passes")
    ax = axes[0][1]
    if cyc.size:
        ax.hist(cyc, bins=40, color="tab:orange", alpha=0.8)
    ct = s["cycle_time"]
    ax.set_title(f"cycle time: mean {ct['mean']:.3g} s, std {ct['std']:.3g} s "
                 f"({ct['count']} cycles)", fontsize=9)
    ax.set_xlabel("cycle time C (s)")
    ax.set_ylabel("cycles")
    ax = axes[1][0]
    t = column(series, "t")
    c = column(series, "cov_direct")
    ok = np.isfinite(c) & (c > 0)
    ax.loglog(t[ok], c[ok], color="tab:blue", label="direct: std/mean of tablet masses")
    t_end = s["coating_time"]
    tp = s["extrapolation"]["production_time"]
    tt = np.geomspace(max(t_end / 20, s["interval"]), tp, 50)
    d = s["cov_inter_direct"]
    if d is not None and d > 0:
        ax.loglog(tt, d * np.sqrt(t_end / tt), "b:", label="t^(-1/2) through the final direct value")
    r = s["cov_inter_renewal"]
    if r is not None and r > 0:
        ci = s["cov_inter_renewal_ci"]
        ax.loglog(tt, r * np.sqrt(t_end / tt), color="tab:red", label="renewal (Eq. 2)")
        if ci["ci_low"] is not None and ci["ci_high"] is not None:
            ax.fill_between(tt, ci["ci_low"] * np.sqrt(t_end / tt),
                            ci["ci_high"] * np.sqrt(t_end / tt), color="tab:red", alpha=0.2)
    ax.axvline(tp, color="grey", lw=0.8)
    ax.set_xlabel("coating time t (s)")
    ax.set_ylabel("CoV_inter")
    ax.set_title(f"CoV_inter; extrapolated to {tp:.0f} s: direct "
                 f"{s['extrapolation']['cov_inter_direct']['value']:.3g}, renewal "
                 f"{s['extrapolation']['cov_inter_renewal']['value']:.3g}", fontsize=9)
    ax.legend(fontsize=8)
    ax = axes[1][1]
    if mass.size:
        ax.hist(mass * 1e6, bins=40, color="tab:green", alpha=0.8)
    ax.set_xlabel("coating mass per tablet (mg)")
    ax.set_ylabel("tablets")
    ax.set_title(f"{s['tablets']} tablets, {s['tablets_never_coated']} uncoated; CoV "
                 f"{s['cov_inter_direct']:.3g} at t = {t_end:.3g} s", fontsize=9)
    fig.suptitle(f"coating: {s['exposure']}, interval {s['interval']:.3g} s, "
                 f"{s['ray_count']} rays", fontsize=10)
    fig.tight_layout()
    save_figure(fig, os.path.join(out, "coating.png"))


if __name__ == "__main__":
    main(sys.argv[1])
