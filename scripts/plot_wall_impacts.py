"""The DEM's measured impact law against the point-mass resets: the centre's kept tangential
velocity vt_after / vt_before against x = vt_before / (mu_wall P) (P the wall's measured normal
impulse per mass) for each run's wall_impacts.csv (`vibrocoat dem --record-wall-impacts`), binned
(median and quartiles), with the point-mass coulomb reset max(0, 1 - 1/x), the rigid sphere
without spin max(1 - 1/x, 5/7) and kept (1); below, the share of landings per bin. Also writes the
binned table as CSV.
usage: plot_wall_impacts.py out.png binned.csv MU_WALL LABEL=wall_impacts.csv [LABEL=...]"""
import csv
import sys

from plot_common import np, plt

out_png, out_csv, mu = sys.argv[1], sys.argv[2], float(sys.argv[3])
runs = [a.split("=", 1) for a in sys.argv[4:]]
edges = np.logspace(-2, 2, 25)
fig, (ax, axh) = plt.subplots(2, 1, figsize=(7, 6.4), sharex=True,
                              gridspec_kw={"height_ratios": [3, 1.2]})
rows = []
for i, (label, path) in enumerate(runs):
    with open(path, newline="") as f:
        d = list(csv.DictReader(f))
    vt = np.array([float(r["vt_before"]) for r in d])
    vta = np.array([float(r["vt_after"]) for r in d])
    p = np.array([float(r["impulse_n"]) for r in d])
    ok = (vt > 1e-6) & (p > 0)
    x, keep = vt[ok] / (mu * p[ok]), vta[ok] / vt[ok]
    centres, med, lo, hi, share = [], [], [], [], []
    for a, b in zip(edges[:-1], edges[1:]):
        sel = (x >= a) & (x < b)
        if sel.sum() < 10:
            continue
        q = np.percentile(keep[sel], [25, 50, 75])
        c = np.sqrt(a * b)
        centres.append(c)
        lo.append(q[0])
        med.append(q[1])
        hi.append(q[2])
        share.append(sel.sum() / ok.sum())
        rows.append([label, f"{a:.4g}", f"{b:.4g}", int(sel.sum()), f"{q[0]:.4f}", f"{q[1]:.4f}",
                     f"{q[2]:.4f}"])
    color = f"C{i}"
    ax.fill_between(centres, lo, hi, color=color, alpha=0.25)
    ax.plot(centres, med, "o-", color=color, ms=4, label=f"DEM {label} (median, quartiles; {ok.sum()} landings)")
    axh.step(centres, share, where="mid", color=color, label=label)
xs = np.logspace(-2, 2, 400)
ax.plot(xs, np.maximum(0, 1 - 1 / xs), "k--", label="point mass, coulomb at mu_wall")
ax.plot(xs, np.maximum(1 - 1 / xs, 5 / 7), "k:", label="rigid sphere without spin")
ax.axhline(1, color="grey", lw=0.8, label="kept")
ax.set_xscale("log")
ax.set_ylim(-0.3, 1.4)
ax.set_ylabel("vt_after / vt_before (centre)")
ax.legend(fontsize=7, loc="lower right")
ax.set_title(f"wall impacts in the bed: mu_wall = {mu}", fontsize=9)
axh.set_xlabel("vt_before / (mu_wall P),  P = measured normal impulse per mass")
axh.set_ylabel("share of landings")
axh.legend(fontsize=7)
fig.tight_layout()
fig.savefig(out_png, dpi=120)
with open(out_csv, "w", newline="") as f:
    w = csv.writer(f)
    w.writerow(["run", "x_lo", "x_hi", "landings", "keep_q25", "keep_median", "keep_q75"])
    w.writerows(rows)
