"""crosscheck.png: single tablet (definitions A and B) against the DEM, like the article's Fig. 8.
usage: plot_crosscheck.py crosscheck.csv out.png"""
import sys
from collections import defaultdict

from plot_common import plt, read_csv

rows = read_csv(sys.argv[1])
by_fr = defaultdict(list)
for r in rows:
    by_fr[r["Fr"]].append(r)
fig, ax = plt.subplots(figsize=(6.5, 4.5))
for i, (fr, rs) in enumerate(sorted(by_fr.items(), key=lambda kv: float(kv[0]))):
    rs.sort(key=lambda r: float(r["a_over_R"]))
    x = [float(r["a_over_R"]) for r in rs]
    color = f"C{i}"
    ax.plot(x, [float(r["omega_A_normalized"]) for r in rs], "-", color=color, label=f"single tablet A, Fr = {fr}")
    ax.plot(x, [float(r["omega_B_normalized"]) for r in rs], ":", color=color, label=f"single tablet B, Fr = {fr}")
    ax.errorbar(x, [float(r["dem_omega_normalized_mean"]) for r in rs],
                yerr=[float(r["dem_omega_normalized_std"]) for r in rs], fmt="s", color=color,
                capsize=3, label=f"DEM, Fr = {fr}")
ax.set_xlabel("a/R")
ax.set_ylabel(r"$\omega_{circ} / \sqrt{g/R}$")
ax.grid(alpha=0.3)
ax.legend(fontsize=7)
fig.tight_layout()
fig.savefig(sys.argv[2], dpi=130)
