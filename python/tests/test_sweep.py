"""vibrocoat.sweep: the CLI's `vibrocoat sweep` from Python, on the same sweep/ machinery: the
merged table byte for byte the CLI's merged.csv, its numbers read back exactly, resumable."""
import csv
import json

import numpy as np
import pytest

import vibrocoat
from conftest import SOURCE_DIR, run_cli

SCENES = SOURCE_DIR / "data" / "scenes"


def cli_sweep(cli, out, scene, grid, keys):
    args = ["sweep", scene, "--out", out, "--jobs", 2]
    for k, v in grid.items():
        args += ["--grid", f"{k}={v}"]
    for k, v in keys.items():
        args += ["--set", f"{k}={v}"]
    rc, _, err = run_cli(cli, *args)
    assert rc == 0, err
    return (out / "merged.csv").read_text()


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


@pytest.mark.parametrize("scene,grid,keys", [
    ("default.toml", {"Fr": "2,3", "a_over_R": "0.02,0.03"}, {"t_end": 0.3, "mu": 0.4}),
    ("bifurcation_flat.toml", {"to": "3.8,4.0"},
     {"from": 3.4, "grid_points": 9, "transient": 60, "record": 16, "confirm_transient": 60}),
    ("dem_default.toml", {"Fr": "3,4"},
     {"particles": 20, "settle": 0.02, "t_end": 0.05, "skip": 0.01, "dt": 1e-5,
      "snapshot_interval": 0, "checkpoint_interval": 0}),
])
def test_merged_table_equals_the_clis_merged_csv_byte_for_byte_for_each_kind(cli, tmp_path, scene,
                                                                             grid, keys):
    ref = cli_sweep(cli, tmp_path / "cli", SCENES / scene, grid, keys)
    py_keys = {("from_" if k == "from" else k): v for k, v in keys.items()}
    table = vibrocoat.sweep(SCENES / scene, grid=grid, out=tmp_path / "py", jobs=2, **py_keys)
    assert (tmp_path / "py" / "merged.csv").read_text() == ref
    assert_table_is_the_csv(table, ref)
    points = len(list(csv.DictReader(ref.splitlines())))
    assert points == np.prod([len(v.split(",")) for v in grid.values()])
    assert table["point"].tolist() == list(range(points))
    if scene == "default.toml":
        with pytest.raises(ValueError, match="holds a different sweep"):  # the CLI's own keys
            vibrocoat.sweep(SCENES / scene, grid=grid, out=tmp_path / "cli", **py_keys)
        # the points hold the CLI's files too, the streamed tables byte for byte
        for name in ("events.csv", "trajectory.csv"):
            for k in range(points):
                assert ((tmp_path / "py" / "points" / f"{k:04d}" / name).read_bytes() ==
                        (tmp_path / "cli" / "points" / f"{k:04d}" / name).read_bytes()), name


def test_grid_of_numbers_and_a_range_string_give_the_points_the_cli_numbers(cli, tmp_path):
    keys = {"t_end": 0.2, "mu": "inf"}
    ref = cli_sweep(cli, tmp_path / "cli", SCENES / "default.toml",
                    {"Fr": "1.5:2.5:0.5", "a_over_R": "0.02,0.04"}, keys)
    table = vibrocoat.sweep(grid={"Fr": "1.5:2.5:0.5", "a_over_R": [0.02, 0.04]}, **keys)
    assert_table_is_the_csv(table, ref)
    assert table["Fr"].tolist() == [1.5, 1.5, 2, 2, 2.5, 2.5]  # the last key varies fastest
    assert table["a_over_R"].tolist() == [0.02, 0.04] * 3


def test_a_second_call_runs_no_point_again_and_returns_the_same_table(tmp_path):
    keys = dict(grid={"Fr": [2, 3]}, t_end=0.2, out=tmp_path / "s")
    first = vibrocoat.sweep(**keys)
    run0 = json.loads((tmp_path / "s" / "points" / "0000" / "run.json").read_text())
    second = vibrocoat.sweep(**keys)
    assert json.loads((tmp_path / "s" / "points" / "0000" / "run.json").read_text()) == run0
    for name in first:
        assert np.array_equal(first[name], second[name]), name
    # a different sweep in the same directory is refused, not mixed
    with pytest.raises(ValueError, match="holds a different sweep"):
        vibrocoat.sweep(grid={"Fr": [2, 3]}, t_end=0.3, out=tmp_path / "s")


def test_bad_grid_values_and_keys_raise_value_error_before_anything_runs(tmp_path):
    with pytest.raises(ValueError, match=r"--grid Fr.*'-1'.*0 < X <= 100"):
        vibrocoat.sweep(grid={"Fr": [2, -1]}, out=tmp_path / "a")
    with pytest.raises(ValueError, match="keyword t_ned: unknown key 't_ned'"):
        vibrocoat.sweep(grid={"Fr": [2]}, t_ned=1, out=tmp_path / "b")
    with pytest.raises(ValueError, match="grid is empty"):
        vibrocoat.sweep(grid={}, out=tmp_path / "c")
    with pytest.raises(ValueError, match="kind 'sweep'"):
        vibrocoat.sweep(SCENES / "fig08.toml", grid={"Fr": [2]}, out=tmp_path / "d")
    assert not (tmp_path / "a").exists() and not (tmp_path / "b").exists()
