"""crosscheck.png: single tablet (definitions A and B) against the DEM, like the article's Fig. 8.
The x axis is whichever of a/R and Fr the run varies most (Fr when a/R is single); one colour per
value of the other; DEM points marked per shape (squares spheres, diamonds biconvex tablets).
usage: plot_crosscheck.py crosscheck.csv out.png"""
import sys
from collections import defaultdict

from plot_common import plt, read_csv

rows = read_csv(sys.argv[1])
a_values = {r["a_over_R"] for r in rows}
fr_values = {r["Fr"] for r in rows}
x_key, group_key = ("a_over_R", "Fr") if len(a_values) >= len(fr_values) else ("Fr", "a_over_R")
label = {"a_over_R": "a/R", "Fr": "Fr"}
x_label, group_label = label[x_key], label[group_key]
markers = {"sphere": "s", "biconvex": "D"}
groups = defaultdict(list)
for r in rows:
    groups[r[group_key]].append(r)
fig, ax = plt.subplots(figsize=(6.5, 4.5))
for i, (g, rs) in enumerate(sorted(groups.items(), key=lambda kv: float(kv[0]))):
    color = f"C{i}"
    # the single tablet: one row per x (the DEM shapes repeat it)
    single = {float(r[x_key]): r for r in rs}
    x = sorted(single)
    ax.plot(x, [float(single[v]["omega_A_normalized"]) for v in x], "-", color=color,
            label=f"single tablet A, {group_label} = {g}")
    ax.plot(x, [float(single[v]["omega_B_normalized"]) for v in x], ":", color=color,
            label=f"single tablet B, {group_label} = {g}")
    shapes = sorted({r.get("dem_shape", "sphere") or "sphere" for r in rs})
    for k, shape in enumerate(shapes):
        sr = sorted((r for r in rs if (r.get("dem_shape", "sphere") or "sphere") == shape),
                    key=lambda r: float(r[x_key]))
        # a small offset per shape keeps the error bars apart
        dx = (k - 0.5 * (len(shapes) - 1)) * 0.01 * (max(x) - min(x) if len(x) > 1 else 1.0)
        ax.errorbar([float(r[x_key]) + dx for r in sr],
                    [float(r["dem_omega_normalized_mean"]) for r in sr],
                    yerr=[float(r["dem_omega_normalized_std"]) for r in sr],
                    fmt=markers.get(shape, "o"), color=color, capsize=3, mfc="none" if shape == "biconvex" else color,
                    label=f"DEM {shape}, {group_label} = {g}")
ax.set_xlabel(x_label)
ax.set_ylabel(r"$\omega_{circ} / \sqrt{g/R}$")
ax.grid(alpha=0.3)
ax.legend(fontsize=7)
fig.tight_layout()
fig.savefig(sys.argv[2], dpi=130)
