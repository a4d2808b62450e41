"""vibrocoat.sweep: the CLI's `vibrocoat sweep` from Python, on the same sweep/ machinery: the
merged table byte for byte the CLI's merged.csv, its numbers read back exactly, resumable."""
import csv
import json

import numpy as np
import pytest

import vibrocoat
from conftest import SOURCE_DIR, assert_table_is_the_csv, run_cli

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
    # both fronts describe the same sweep (so either can continue the other's directory)
    assert (tmp_path / "py" / "sweep.json").read_text() == (tmp_path / "cli" / "sweep.json").read_text()
    if scene == "default.toml":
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


def test_a_real_key_is_a_float_column_even_where_every_value_is_whole_an_integer_key_int64():
    table = vibrocoat.sweep(grid={"Fr": [2, 3], "samples_per_period": [8]}, t_end=0.1)
    assert table["Fr"].dtype == np.float64 and table["Fr"].tolist() == [2.0, 3.0]
    assert table["samples_per_period"].dtype == np.int64
    assert table["point"].dtype == np.int64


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
    with pytest.raises(ValueError, match=r"keyword shard: value '2/2' is not allowed \(allowed: I/N "
                                         r"with 0 <= I < N\)"):
        vibrocoat.sweep(grid={"Fr": [2]}, shard="2/2", out=tmp_path / "d")
    with pytest.raises(ValueError, match="keyword shard: '0/2' needs out"):
        vibrocoat.sweep(grid={"Fr": [2]}, shard="0/2")
    with pytest.raises(ValueError, match=r"x_values \(x_values\): key 'a_over_R': value '-3' is not "
                                         r"allowed \(allowed: 0 < X < 0.5\)"):
        vibrocoat.sweep(SCENES / "fig08.toml", x_values=[0.02, -3], out=tmp_path / "e")
    for d in "abde":
        assert not (tmp_path / d).exists(), d


# The crosscheck points' DEM: a dozen spheres for 0.08 s on one thread (under a CPU-second each).
TINY_CROSSCHECK = {"particles": 12, "settle": 0.02, "dem_t_end": 0.08, "skip": 0.01,
                   "map_iterations": 24, "t_end": 0.2, "threads": 1}


@pytest.mark.parametrize("scene,grid,keys", [
    ("crosscheck_quick.toml", {"mu_wall": "0.3,0.9"}, TINY_CROSSCHECK),
    # a sweep scene's own series x x_values grid, extended by grid as --grid extends it
    ("fig08.toml", {"restitution": "0,0.3"}, {"t_end": 0.1, "series": "2,3", "x_values": "0.02,0.04"}),
])
def test_crosscheck_and_sweep_scenes_merge_to_the_clis_merged_csv_byte_for_byte(cli, tmp_path, scene,
                                                                             grid, keys):
    ref = cli_sweep(cli, tmp_path / "cli", SCENES / scene, grid, keys)
    table = vibrocoat.sweep(SCENES / scene, grid=grid, out=tmp_path / "py", jobs=2, **keys)
    assert (tmp_path / "py" / "merged.csv").read_text() == ref
    assert (tmp_path / "py" / "sweep.json").read_text() == (tmp_path / "cli" / "sweep.json").read_text()
    assert_table_is_the_csv(table, ref)
    # crosscheck: Fr 3 and 5 per point (2 rows); sweep: 2 series x 2 x values x 2 restitutions
    assert len(table["point"]) == (2 if scene.startswith("crosscheck") else 8)
    if scene.startswith("crosscheck"):
        for k in range(2):  # each point holds the CLI's files
            for name in ("crosscheck.csv", "summary.json"):
                assert ((tmp_path / "py" / "points" / f"{k:04d}" / name).read_bytes() ==
                        (tmp_path / "cli" / "points" / f"{k:04d}" / name).read_bytes()), name


def test_shards_of_a_grid_run_their_points_only_and_together_merge_to_the_unsharded_table(tmp_path):
    keys = dict(grid={"Fr": [2, 3, 4], "a_over_R": [0.02, 0.04]}, t_end=0.1, mu="inf")
    vibrocoat.sweep(out=tmp_path / "whole", **keys)
    out = tmp_path / "sharded"
    done = []
    for i in range(3):
        table = vibrocoat.sweep(out=out, shard=f"{i}/3", **keys)
        done += list(range(i, 6, 3))  # point k belongs to shard k mod 3
        assert sorted(p.name for p in (out / "points").iterdir()) == [f"{k:04d}" for k in sorted(done)]
        assert table["point"].tolist() == sorted(done)  # every point done so far, all shards'
        assert (out / "merged.csv").exists() == (i == 2)  # written once all are done
    ref = (tmp_path / "whole" / "merged.csv").read_text()
    assert (out / "merged.csv").read_text() == ref
    assert_table_is_the_csv(table, ref)


@pytest.mark.parametrize("scene,grid,keys", [
    ("default.toml", {"Fr": "2,3", "a_over_R": "0.02,0.04"}, {"t_end": 0.1, "mu": 0.4}),
    # a sweep scene: its own series x x_values grid, extended by grid
    ("fig08.toml", {"restitution": "0,0.3"}, {"t_end": 0.1, "series": "2,3", "x_values": "0.02"}),
])
def test_a_directory_half_run_by_either_front_is_finished_by_the_other_to_the_unsharded_merge(
        cli, tmp_path, scene, grid, keys):
    """The CLI's --shard 0/2 finished by Python's shard="1/2", and Python's shard="0/2" finished by
    the CLI's --shard 1/2 (which merges, as the run that completes the grid), each merged.csv byte
    for byte the unsharded sweep's."""
    ref = cli_sweep(cli, tmp_path / "whole", SCENES / scene, grid, keys)
    points = len(ref.splitlines()) - 1
    sets = [a for k, v in keys.items() for a in ("--set", f"{k}={v}")]
    grids = [a for k, v in grid.items() for a in ("--grid", f"{k}={v}")]

    def cli_shard(out, shard):
        rc, _, err = run_cli(cli, "sweep", SCENES / scene, "--out", out, "--shard", shard, "--jobs",
                             1, *grids, *sets)
        assert rc == 0, err

    cli_first = tmp_path / "cli_first"
    cli_shard(cli_first, "0/2")
    assert sorted(p.name for p in (cli_first / "points").iterdir()) == \
        [f"{k:04d}" for k in range(0, points, 2)]
    table = vibrocoat.sweep(SCENES / scene, grid=grid, out=cli_first, shard="1/2", jobs=1, **keys)
    assert table["point"].tolist() == list(range(points))
    assert (cli_first / "merged.csv").read_text() == ref

    py_first = tmp_path / "py_first"
    vibrocoat.sweep(SCENES / scene, grid=grid, out=py_first, shard="0/2", jobs=1, **keys)
    assert not (py_first / "merged.csv").exists()  # written once every point is done
    cli_shard(py_first, "1/2")
    assert (py_first / "merged.csv").read_text() == ref
    for d in (cli_first, py_first):
        assert (d / "sweep.json").read_text() == (tmp_path / "whole" / "sweep.json").read_text()
