"""trajectory.png: one tablet's path in the drum frame with the wall drawn (as Figs. 9-13).
usage: plot_trajectory.py trajectory.csv out.png R title"""
import sys

from plot_common import drum_axes, path_of, plt, read_csv, zoom_to

rows = read_csv(sys.argv[1])
R = float(sys.argv[3])
xs, ys = path_of(rows)
fig, ax = plt.subplots(figsize=(6.5, 5))
drum_axes(ax, R)
ax.plot(xs, ys, lw=0.8, color="tab:blue", label="tablet path")
ax.plot(xs[:1], ys[:1], "go", ms=5, label="start")
ax.plot(xs[-1:], ys[-1:], "rs", ms=5, label="end")
zoom_to(ax, xs, ys, R)
ax.set_title(sys.argv[4], fontsize=9)
ax.legend(fontsize=8, loc="upper left")
fig.tight_layout()
fig.savefig(sys.argv[2], dpi=130)
