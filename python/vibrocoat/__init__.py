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
import numbers as _numbers
import re as _re
import tempfile as _tempfile

from ._core import (Guard, HybridSystem, Mode, PoincareMap, Trajectory, contact, dem,
                    parameters, poincare_map, trajectories, trajectory)
from . import _core

__all__ = ["Guard", "HybridSystem", "Mode", "PoincareMap", "Trajectory", "bifurcation",
           "contact", "crosscheck", "dem", "parameters", "poincare_map", "sweep", "trajectories",
           "trajectory"]


_INTEGER = _re.compile(r"-?[0-9]+")


def _real_keys(*commands):
    """The keys of kind real (or real or inf) of the commands' schemas."""
    return frozenset(p["key"] for c in commands for p in _core.parameters(c)
                     if p["kind"] in ("real", "real or inf"))


def _columns(text, reals=frozenset()):
    """A CSV text (merged.csv, the bifurcation tables) as a dict of numpy arrays by its header,
    the cells read back exactly: float64 for a column named in `reals` (a real key of the
    command's schema, such as Fr, even where every value is whole), else bool where every cell is
    true/false, int64 where every cell is an integer, float64 where every cell is a number (nan,
    inf; an empty cell, such as a key one point's summary lacks, is nan), text otherwise."""
    import numpy as np
    rows = list(_csv.reader(_io.StringIO(text)))
    header, body = rows[0], rows[1:]
    out = {}
    for j, name in enumerate(header):
        cells = [r[j] if j < len(r) else "" for r in body]
        if name in reals:
            out[name] = np.array([float(c) if c else float("nan") for c in cells], dtype=float)
        elif cells and all(c in ("true", "false") for c in cells):
            out[name] = np.array([c == "true" for c in cells], dtype=bool)
        elif all(_INTEGER.fullmatch(c) for c in cells):
            out[name] = np.array([int(c) for c in cells], dtype=np.int64)
        else:
            try:
                out[name] = np.array([float(c) if c else float("nan") for c in cells], dtype=float)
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
    reals = _real_keys("bifurcation")
    return {
        "orbit_diagram": _columns(texts["orbit_diagram.csv"], reals),
        "branches": _columns(texts["branches.csv"], reals),
        "bifurcations": _json.loads(texts["bifurcations.json"]),
        "pd_boundary": _columns(texts["pd_boundary.csv"], reals),
        "pd_curve": _columns(texts["pd_curve.csv"], reals),
        "summary": texts["summary"],
    }


def crosscheck(scene=None, *, out=None, **keys):
    """crosscheck(scene=None, *, out=None, **keys): the CLI's `crosscheck` (keys of
    parameters('crosscheck'), over the keys of the scene file `scene`, of kind crosscheck): the
    single-tablet model (definitions A and B, under the impact rules kept, coulomb and floor) and
    the DEM at every (mu_wall, a/R, Fr) of the lists and shape of dem_shapes, side by side.
    Returns a dict: crosscheck (crosscheck.csv as a dict of numpy arrays by its columns, one entry
    per row) and summary (summary.json). out: a directory that receives crosscheck.csv and
    summary.json as the CLI writes them (None: no files). Ctrl-C stops the DEM within a chunk of
    steps and raises KeyboardInterrupt (with out, crosscheck_partial.csv keeps the rows done)."""
    if scene is not None:
        kind = _scene_kind(scene)
        if kind is not None and kind != "crosscheck":
            raise ValueError(f"crosscheck: {scene}: key 'kind': value '{kind}' is not allowed "
                             "(allowed: crosscheck)")
    r = _core._crosscheck("" if scene is None else str(scene), "" if out is None else str(out),
                          keys)
    return {"crosscheck": _columns(r["crosscheck.csv"], _real_keys("crosscheck")),
            "summary": r["summary"]}


def _value_text(v):
    """A grid value as the text a scene file or --grid would give it (floats: the shortest text
    that reads back to the same double)."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, _numbers.Integral):
        return str(int(v))
    if isinstance(v, _numbers.Real):
        return repr(float(v))
    return str(v)


def _scene_kind(scene):
    """The `kind` of a scene file, None where it cannot be read (the C++ loader then says why,
    with file and line)."""
    import tomllib
    try:
        with open(scene, "rb") as f:
            kind = tomllib.load(f).get("kind")
    except (OSError, tomllib.TOMLDecodeError):
        return None
    return kind if isinstance(kind, str) else None


def sweep(scene=None, *, grid=None, kind=None, out=None, jobs=0, shard=None, **keys):
    """sweep(scene=None, *, grid=None, kind=None, out=None, jobs=0, shard=None, **keys): the
    CLI's `vibrocoat sweep`: a scene run at every point of a grid, each point into its own
    directory under `out` (resumable: the same call again runs only the points not done), `jobs`
    points at once in threads (0: the cores available). Returns merged.csv as a dict of numpy
    arrays by its columns (`point`, the grid keys, every number of the points' summary.json), the
    same numbers as `vibrocoat sweep --merge`.

    scene: a TOML scene of kind trajectory, bifurcation, dem, crosscheck or sweep (its `kind`
    names the job; a `sweep` scene's points are trajectories over its own grid series x x_values,
    which `grid` extends), or None: `kind` (default "trajectory") and the keys alone. keys: scene
    keys, over the scene's. grid: {KEY: VALUES, ...}, the last key varying fastest; VALUES a
    sequence (numbers or text) or a string "a:b:step" / "v1,v2,...", parsed as --grid parses
    them. out: the sweep directory (sweep.json, points.csv, points/NNNN/, merged.csv, runs.csv);
    None: a temporary one, removed afterwards. shard: "I/N" runs only the points k with
    k mod N = I, as --shard does (out required: the shards share it); the table then holds every
    point done in `out` so far, and merged.csv and runs.csv are written once all are. Bad keys or
    values raise ValueError before anything runs; a failed point raises (the others are kept in
    `out`); Ctrl-C lets the points under way finish, then raises KeyboardInterrupt."""
    file_kind = _scene_kind(scene) if scene is not None else None
    if kind is not None and file_kind is not None and kind != file_kind:
        raise ValueError(f"sweep: kind '{kind}' given, the scene {scene} is of kind '{file_kind}'")
    kind = kind or file_kind or "trajectory"
    if not grid and kind != "sweep":
        raise ValueError("sweep: grid is empty (give grid={KEY: VALUES, ...})")
    if shard is not None and out is None:
        raise ValueError(f"sweep: keyword shard: '{shard}' needs out (the sweep directory the "
                         "shards share)")
    args = [f"{k}={v}" if isinstance(v, str) else f"{k}=" + ",".join(map(_value_text, v))
            for k, v in (grid or {}).items()]
    scene = "" if scene is None else str(scene)
    shard = "" if shard is None else str(shard)
    # a sweep scene's points are trajectories
    reals = _real_keys(kind, "trajectory") if kind == "sweep" else _real_keys(kind)
    if out is None:
        with _tempfile.TemporaryDirectory(prefix="vibrocoat_sweep_") as tmp:
            return _columns(_core._sweep(kind, scene, args, tmp, jobs, keys, shard), reals)
    return _columns(_core._sweep(kind, scene, args, str(out), jobs, keys, shard), reals)
