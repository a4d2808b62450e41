"""Shared helpers of the vibrocoat plotting scripts (matplotlib, headless)."""
import csv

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
