"""compare.png: several tablet paths in one drum-frame picture (Figs. 9, 10, 11, 13).
usage: plot_compare.py out.png R traj1.csv label1 [traj2.csv label2 ...]"""
import sys

import numpy as np

from plot_common import drum_axes, path_of, plt, read_csv, zoom_to

out, R = sys.argv[1], float(sys.argv[2])
fig, ax = plt.subplots(figsize=(6.5, 5))
drum_axes(ax, R)
allx, ally = [], []
for path, label in zip(sys.argv[3::2], sys.argv[4::2]):
    xs, ys = path_of(read_csv(path))
    ax.plot(xs, ys, lw=0.9, label=label)
    allx.append(xs)
    ally.append(ys)
zoom_to(ax, np.concatenate(allx), np.concatenate(ally), R)
ax.legend(fontsize=8, loc="upper left")
fig.tight_layout()
fig.savefig(out, dpi=130)
