"""Shared fixtures of the Python package's tests. The package is imported here, so a missing or
unloadable module fails the whole run (never a silent skip)."""
import csv
import json
import os
import pathlib
import subprocess

import numpy as np
import pytest

import vibrocoat  # noqa: F401  (must load: PYTHONPATH=<build>/python)

SOURCE_DIR = pathlib.Path(os.environ.get("VIBROCOAT_SOURCE_DIR",
                                         pathlib.Path(__file__).resolve().parents[2]))


@pytest.fixture(scope="session")
def cli():
    """Path of the vibrocoat CLI built beside the package (set by ctest; else the release build)."""
    path = pathlib.Path(os.environ.get("VIBROCOAT_CLI", SOURCE_DIR / "build/release/vibrocoat"))
    assert path.is_file(), f"the vibrocoat CLI is not built at {path}"
    return path


def run_cli(cli, *args, cwd=None):
    """Runs the CLI with an argument vector; returns (exit status, stdout, stderr)."""
    r = subprocess.run([str(cli), *map(str, args)], capture_output=True, text=True, cwd=cwd,
                       timeout=600)
    return r.returncode, r.stdout, r.stderr


def cli_json(cli, *args):
    rc, out, err = run_cli(cli, *args)
    assert rc == 0, err
    return json.loads(out)


def near(actual, expected, rel, abs_):
    """|actual - expected| <= abs_ + rel |expected| (tests/support/near.hpp's rule)."""
    return abs(actual - expected) <= abs_ + rel * abs(expected)


def assert_table_is_the_csv(table, text):
    """Every column of the returned table holds the CSV's cells read back exactly."""
    rows = list(csv.DictReader(text.splitlines()))
    assert list(table) == list(rows[0])
    for name, column in table.items():
        cells = [r[name] for r in rows]
        if column.dtype == bool:
            assert [("true" if x else "false") for x in column] == cells, name
        elif column.dtype.kind in "iu":
            assert [int(c) for c in cells] == column.tolist(), name
        elif column.dtype.kind == "f":
            # bit for bit: the same doubles (nan where the CSV says nan)
            expect = np.array([float(c) if c else np.nan for c in cells])
            assert np.array_equal(column, expect, equal_nan=True), name
        else:
            assert column.tolist() == cells, name
