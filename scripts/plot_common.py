"""Shared helpers of the vibrocoat plotting scripts (matplotlib, headless)."""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def drum_axes(ax, R):
    """The drum wall (thick line) in the drum frame: centre (R, 0), pivot at the origin."""
    phi = np.linspace(0, 2 * np.pi, 721)
    ax.plot(R + R * np.cos(phi), R * np.sin(phi), color="black", lw=2.5)
    ax.plot([0], [0], marker="o", color="black", ms=4)
    ax.annotate("pivot", (0, 0), textcoords="offset points", xytext=(5, 5), fontsize=8)
    ax.set_aspect("equal")
    ax.set_xlabel("x in the drum frame (m)")
    ax.set_ylabel("y in the drum frame (m)")


def path_of(rows):
    return (np.array([float(r["xd"]) for r in rows]), np.array([float(r["yd"]) for r in rows]))


def zoom_to(ax, xs, ys, R, margin=0.25):
    """Zoom on the part of the wall the paths visit (the paper's Figs. 9-13 show the lower wall)."""
    x0, x1 = min(xs.min(), R - 0.3 * R), max(xs.max(), R + 0.3 * R)
    y0, y1 = min(ys.min(), -R), max(ys.max(), -0.6 * R)
    dx, dy = (x1 - x0) * margin, (y1 - y0) * margin
    ax.set_xlim(x0 - dx, x1 + dx)
    ax.set_ylim(y0 - dy, y1 + dy)


def write_csv(path, rows, fields):
    """rows (dicts with the keys `fields`) to path: written to a temporary name, then renamed."""
    os.makedirs(os.path.dirname(path) or ".", exist_ok=True)
    tmp = path + ".tmp"
    with open(tmp, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields)
        w.writeheader()
        w.writerows(rows)
    os.replace(tmp, path)


def save_figure(fig, path, dpi=120):
    """fig to path as PNG, then closed: written to a hidden temporary name beside it and renamed
    (no half-written PNG)."""
    tmp = os.path.join(os.path.dirname(path), "." + os.path.basename(path) + ".tmp.png")
    fig.savefig(tmp, dpi=dpi)
    plt.close(fig)
    os.replace(tmp, path)


def script_main(main, doc, nargs):
    """Calls main(*argv) with the script's nargs arguments, or exits with its usage (doc)."""
    if len(sys.argv) != nargs + 1:
        sys.exit(doc)
    main(*sys.argv[1:])


# ---- The period-doubling boundary figures (plot_pd_boundary.py, plot_pd_boundary_mu.py) ----
FLAT_WALL_FR = math.sqrt(4 + math.pi ** 2)  # the flat wall's period doubling, psi* = 0, e = 0


def pd_axes(ax, title, xlabel="wall friction mu", log_x=True):
    """A period-doubling boundary panel: Fr at the doubling against xlabel, with the flat wall's
    value as a dotted line. Call it after drawing the curves: its legend entry follows theirs."""
    ax.axhline(FLAT_WALL_FR, color="0.3", ls=":", label=f"flat wall sqrt(4 + pi^2) = {FLAT_WALL_FR:.4f}")
    ax.set_ylabel("Fr at the period doubling")
    ax.set_xlabel(xlabel)
    if log_x:
        ax.set_xscale("log")
    ax.set_title(title)
