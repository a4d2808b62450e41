"""The examples run on small settings (the CI's check that they keep working)."""
import os
import pathlib
import subprocess
import sys

import pytest

import vibrocoat

from conftest import SOURCE_DIR


@pytest.mark.parametrize("script,expect", [("fig08.py", "Fr=4"),
                                           ("orbit_diagram.py", "period_doubling"),
                                           ("dem_crosscheck.py", "single tablet")])
def test_example_runs_on_small_settings(script, expect, tmp_path):
    env = dict(os.environ, PYTHONPATH=str(pathlib.Path(vibrocoat.__file__).resolve().parents[1]))
    r = subprocess.run([sys.executable, str(SOURCE_DIR / "examples" / script), "--quick"],
                       capture_output=True, text=True, env=env, cwd=tmp_path, timeout=600)
    assert r.returncode == 0, r.stderr
    assert expect in r.stdout
