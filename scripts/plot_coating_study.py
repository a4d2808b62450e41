"""The coating study figure and tables: CoV_inter against coating time for several
`vibrocoat dem --spray` runs (direct from the per-tablet masses, solid; the renewal prediction
through t^(-1/2), dashed), and a markdown table of each run's summary.

usage: python3 scripts/plot_coating_study.py FIGURE.png LABEL=OUT_DIR [LABEL=OUT_DIR ...]
"""
import json
import os
import sys

import numpy as np

from plot_common import plt, read_csv


def main(figure, runs):
    fig, ax = plt.subplots(figsize=(7.5, 5))
    print("| run | coating time (s) | passes / tablet | residence mean, std (s) | "
          "cycle mean, std (s) | CoV direct [95 % CI] | CoV renewal Eq. 2 [95 % CI] | "
          "Eq. 1 (pass mass) | 1 h direct | 1 h renewal |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for k, run in enumerate(runs):
        label, out = run.split("=", 1)
        with open(os.path.join(out, "coating_summary.json")) as f:
            s = json.load(f)
        rows = read_csv(os.path.join(out, "cov_vs_time.csv"))
        t = np.array([float(r["t"]) for r in rows])
        c = np.array([float(r["cov_direct"]) if r["cov_direct"] not in ("", "nan") else np.nan
                      for r in rows])
        ok = np.isfinite(c) & (c > 0)
        color = f"C{k}"
        ax.loglog(t[ok], c[ok], color=color, label=f"{label}: direct")
        T = s["coating_time"]
        r = s["cov_inter_renewal"]
        if r:
            tt = np.geomspace(T / 10, 3600, 40)
            ax.loglog(tt, r * np.sqrt(T / tt), "--", color=color, lw=1)
        d, dc = s["cov_inter_direct"], s["cov_inter_direct_ci"]
        rc = s["cov_inter_renewal_ci"]
        rt, ct = s["residence_time"], s["cycle_time"]
        ex = s["extrapolation"]
        f3 = lambda x: "-" if x is None else f"{x:.3g}"
        print(f"| {label} | {T:.2f} | {s['passes_per_tablet']:.2f} | {f3(rt['mean'])}, "
              f"{f3(rt['std'])} | {f3(ct['mean'])}, {f3(ct['std'])} | {f3(d)} "
              f"[{f3(dc['ci_low'])}, {f3(dc['ci_high'])}] | {f3(r)} [{f3(rc['ci_low'])}, "
              f"{f3(rc['ci_high'])}] | {f3(s['cov_inter_renewal_pass_mass'])} | "
              f"{f3(ex['cov_inter_direct']['value'])} | {f3(ex['cov_inter_renewal']['value'])} |")
    tt = np.geomspace(0.1, 3600, 10)
    ax.loglog(tt, 1.0 * np.sqrt(1.0 / tt), ":", color="grey", label="t^(-1/2)")
    ax.axvline(3600, color="grey", lw=0.6)
    ax.set_xlabel("coating time t (s)")
    ax.set_ylabel("CoV_inter")
    ax.set_title("CoV_inter: direct (solid) and renewal prediction (dashed, t^(-1/2))",
                 fontsize=10)
    ax.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    tmp = os.path.join(os.path.dirname(figure) or ".", "." + os.path.basename(figure) + ".tmp.png")
    fig.savefig(tmp, dpi=110)
    os.replace(tmp, figure)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2:])
