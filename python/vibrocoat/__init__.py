"""vibrocoat: tablet motion in a vibratory coating pan.

The single-tablet hybrid model, its Poincare maps and bifurcations, the light DEM and the
fine contact geometry, with the same keys as the command line and the scene files
(``vibrocoat.parameters(command)`` lists them). Bad keys or values raise ValueError naming the
key, the value and the allowed range; numerical failures raise RuntimeError. Every run releases
the GIL. See docs/python.md.
"""
import csv as _csv
import io as _io
import json as _json

from ._core import (Guard, HybridSystem, Mode, PoincareMap, Trajectory, contact, dem,
                    parameters, poincare_map, trajectories, trajectory)
from . import _core

__all__ = ["Guard", "HybridSystem", "Mode", "PoincareMap", "Trajectory", "bifurcation",
           "contact", "dem", "parameters", "poincare_map", "trajectories", "trajectory"]


def _columns(text):
    """A CSV text as a dict of numpy arrays by its header: float columns where every cell is a
    number (nan included), text columns otherwise."""
    import numpy as np
    rows = list(_csv.reader(_io.StringIO(text)))
    header, body = rows[0], rows[1:]
    out = {}
    for j, name in enumerate(header):
        cells = [r[j] for r in body]
        try:
            out[name] = np.array([float(c) for c in cells], dtype=float)
        except ValueError:
            out[name] = np.array(cells, dtype=str)
    return out


def bifurcation(**keys):
    """bifurcation(**keys): the CLI's `bifurcation` (keys of parameters('bifurcation')): the
    orbit diagram, the continued branches of periodic orbits with their special points, and the
    period-doubling boundary. Returns a dict with the contents of its files: orbit_diagram,
    branches, pd_boundary, pd_curve (dicts of numpy arrays by the CSV columns), bifurcations
    (the list of special points of bifurcations.json) and summary (summary.json)."""
    texts = _core._bifurcation(**keys)
    return {
        "orbit_diagram": _columns(texts["orbit_diagram.csv"]),
        "branches": _columns(texts["branches.csv"]),
        "bifurcations": _json.loads(texts["bifurcations.json"]),
        "pd_boundary": _columns(texts["pd_boundary.csv"]),
        "pd_curve": _columns(texts["pd_curve.csv"]),
        "summary": texts["summary"],
    }
