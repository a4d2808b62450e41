"""sweep.png: omega_circ / sqrt(g/R) against one parameter, one curve per series (Fig. 8).
usage: plot_sweep.py sweep.csv out.png"""
import sys
from collections import defaultdict

from plot_common import plt, read_csv

rows = read_csv(sys.argv[1])
curves = defaultdict(list)
for r in rows:
    curves[(r["series_param"], r["series_value"])].append(
        (float(r["x_value"]), float(r["omega_circ_normalized"])))
fig, ax = plt.subplots(figsize=(6, 4.5))
for (name, value), pts in curves.items():
    pts.sort()
    ax.plot([p[0] for p in pts], [p[1] for p in pts], marker="o", label=f"{name} = {value}")
ax.set_xlabel(rows[0]["x_param"].replace("a_over_R", "a/R"))
ax.set_ylabel(r"$\omega_{circ} / \sqrt{g/R}$")
ax.set_title(f"single tablet, definition A, t_end = {rows[0]['t_end']} s, {rows[0]['backend']}", fontsize=9)
ax.grid(alpha=0.3)
ax.legend(fontsize=8)
fig.tight_layout()
fig.savefig(sys.argv[2], dpi=130)
