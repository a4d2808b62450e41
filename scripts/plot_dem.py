"""Figures of a `vibrocoat dem` run: omega_hist.png (the article's Fig. 12: the distribution of the
near-wall angular circulation speed, Eq. 40) and centroid.png (the bed centroid height against
time, with the once-per-period stroboscopic points that show period-2 bed motion).

usage: python3 scripts/plot_dem.py OUT_DIR
"""
import json
import os
import sys

import numpy as np

from plot_common import plt, read_csv, save_figure


def gaussian(x, mean, std, weight):
    return weight * np.exp(-0.5 * ((x - mean) / std) ** 2) / (std * np.sqrt(2 * np.pi))


def omega_hist(out, summary):
    rows = read_csv(os.path.join(out, "omega_samples.csv"))
    omega = np.array([float(r["omega_circ"]) for r in rows])
    par = summary["parameters"]
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    if omega.size:
        ax.hist(omega, bins=60, density=True, color="tab:blue", alpha=0.7,
                label=f"{omega.size} near-wall samples")
        bm = summary["bimodality"]
        xs = np.linspace(omega.min(), omega.max(), 400)
        if bm.get("bic_two", 0) < bm.get("bic_one", 0):
            w1 = bm["mixture_weight1"]
            mix = (gaussian(xs, bm["mixture_mean1"], bm["mixture_std1"], w1)
                   + gaussian(xs, bm["mixture_mean2"], bm["mixture_std2"], 1 - w1))
            ax.plot(xs, mix, color="black", lw=1.2, label="2-Gaussian fit")
        ax.axvline(summary["omega_circ_mean"], color="tab:red", lw=1.5,
                   label=f"mean {summary['omega_circ_mean']:.3g} rad/s")
    ax.set_xlabel(r"$\omega_{circ}$ (rad/s), Eq. 40, lag %.4g s" % summary["omega_circ_lag"])
    ax.set_ylabel("probability density")
    verdict = "bimodal" if summary["bimodality"]["bimodal"] else "unimodal"
    ax.set_title(f"DEM, Fr = {par['Fr']}, a/R = {par['a_over_R']}, mu_wall = {par['mu_wall']}: "
                 f"{verdict} (D = {summary['bimodality']['value']:.2f})", fontsize=9)
    if omega.size:
        ax.legend(fontsize=8)
    fig.tight_layout()
    save_figure(fig, os.path.join(out, "omega_hist.png"))


def centroid(out, summary):
    path = os.path.join(out, "centroid.csv")
    rows = read_csv(path) if os.path.exists(path) else []
    if not rows:
        return
    t = np.array([float(r["t"]) for r in rows])
    y = np.array([float(r["y_drum"]) for r in rows]) * 1e3
    period = summary["vibration_period"]
    fig, ax = plt.subplots(figsize=(6.4, 3.6))
    ax.plot(t, y, lw=0.8, color="tab:blue", label="bed centroid (drum frame)")
    n = np.round((t - t[0]) / period)
    strobe = np.abs(t - t[0] - n * period) < 0.5 * (t[1] - t[0] if t.size > 1 else 1)
    ax.plot(t[strobe], y[strobe], "o", ms=3, color="tab:red", label="once per period")
    ax.set_xlabel("vibration time (s)")
    ax.set_ylabel("centroid height (mm)")
    ax.set_title(f"subharmonic ratio {summary['subharmonic_ratio']:.3g}, strobe alternation "
                 f"{summary['subharmonic']['strobe_alternation']:.2f}", fontsize=9)
    ax.legend(fontsize=8)
    fig.tight_layout()
    save_figure(fig, os.path.join(out, "centroid.png"))


def main():
    out = sys.argv[1]
    with open(os.path.join(out, "summary.json")) as f:
        summary = json.load(f)
    omega_hist(out, summary)
    centroid(out, summary)


if __name__ == "__main__":
    main()
