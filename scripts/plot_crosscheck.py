"""crosscheck.png: single tablet (definitions A and B, both tangential impact rules where the
table has them; definition A under floor with each shape's k, thin lines with the shape's marker,
where the table has it) against the DEM, like the article's Fig. 8. The x axis is whichever of a/R, Fr and
mu_wall the run varies most; one colour per value of the others; DEM points marked per shape
(squares spheres, open diamonds biconvex tablets).
usage: plot_crosscheck.py crosscheck.csv out.png"""
import sys
from collections import defaultdict

from plot_common import plt, read_csv

rows = read_csv(sys.argv[1])
label = {"a_over_R": "a/R", "Fr": "Fr", "mu_wall": "mu_wall"}
axes = [k for k in ("a_over_R", "Fr", "mu_wall") if k in rows[0]]
counts = {k: len({r[k] for r in rows}) for k in axes}
x_key = max(axes, key=lambda k: counts[k])  # first of the most varied (a/R before Fr before mu)
group_keys = [k for k in axes if k != x_key and counts[k] > 1] or [k for k in axes if k != x_key][:1]
markers = {"sphere": "s", "biconvex": "D"}
both_rules = "omega_A_normalized_coulomb" in rows[0]
# (column, line style, legend) of the single tablet's curves
curves = ([("omega_A_normalized_kept", "-", "A kept"), ("omega_A_normalized_coulomb", "--", "A coulomb"),
           ("omega_B_normalized_kept", ":", "B kept"), ("omega_B_normalized_coulomb", "-.", "B coulomb")]
          if both_rules else [("omega_A_normalized", "-", "A"), ("omega_B_normalized", ":", "B")])


def group_of(r):
    return tuple(r[k] for k in group_keys)


groups = defaultdict(list)
for r in rows:
    groups[group_of(r)].append(r)
fig, ax = plt.subplots(figsize=(7, 4.8))
for i, (g, rs) in enumerate(sorted(groups.items(), key=lambda kv: [float(v) for v in kv[0]])):
    color = f"C{i}"
    name = ", ".join(f"{label[k]} = {v}" for k, v in zip(group_keys, g))
    # the single tablet: one row per x (the DEM shapes repeat it)
    single = {float(r[x_key]): r for r in rs}
    x = sorted(single)
    for col, style, what in curves:
        ax.plot(x, [float(single[v][col]) for v in x], style, color=color, label=f"single tablet {what}, {name}")
    shapes = sorted({r.get("dem_shape", "sphere") or "sphere" for r in rs})
    for shape in shapes:
        fr = sorted((r for r in rs if (r.get("dem_shape", "sphere") or "sphere") == shape
                     and r.get("omega_A_normalized_floor")), key=lambda r: float(r[x_key]))
        if fr:
            ax.plot([float(r[x_key]) for r in fr], [float(r["omega_A_normalized_floor"]) for r in fr],
                    "-", lw=0.9, marker=markers.get(shape, "o"), ms=3, color=color, alpha=0.7,
                    label=f"single tablet A floor k {fr[0]['impact_tangential_floor']} ({shape}), {name}")
    for k, shape in enumerate(shapes):
        sr = sorted((r for r in rs if (r.get("dem_shape", "sphere") or "sphere") == shape),
                    key=lambda r: float(r[x_key]))
        # a small offset per shape keeps the error bars apart
        dx = (k - 0.5 * (len(shapes) - 1)) * 0.01 * (max(x) - min(x) if len(x) > 1 else 1.0)
        ax.errorbar([float(r[x_key]) + dx for r in sr],
                    [float(r["dem_omega_normalized_mean"]) for r in sr],
                    yerr=[float(r["dem_omega_normalized_std"] or 0) for r in sr],
                    fmt=markers.get(shape, "o"), color=color, capsize=3, mfc="none" if shape == "biconvex" else color,
                    label=f"DEM {shape}, {name}")
ax.set_xlabel(label[x_key])
ax.set_ylabel(r"$\omega_{circ} / \sqrt{g/R}$")
ax.grid(alpha=0.3)
ax.legend(fontsize=6.5)
fig.tight_layout()
fig.savefig(sys.argv[2], dpi=130)
