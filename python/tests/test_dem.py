"""vibrocoat.dem: the CLI's DEM job, its progress callback and Ctrl-C with a checkpoint."""
import json
import signal

import pytest

import vibrocoat
from conftest import run_cli

SMALL = dict(particles=30, settle=0.02, t_end=0.06, skip=0.01, dt=1e-5, snapshot_interval=0,
             checkpoint_interval=0)


class Bar:
    """What dem uses of a tqdm bar: total and update(n)."""
    def __init__(self):
        self.total, self.n, self.calls = None, 0, 0

    def update(self, n):
        self.n += n
        self.calls += 1


def test_progress_bar_counts_every_step_and_summary_matches_the_cli(cli, tmp_path):
    bar = Bar()
    r = vibrocoat.dem(out=str(tmp_path / "py"), progress=bar, **SMALL)
    assert bar.total == bar.n == r["summary"]["steps"] and bar.calls >= 2
    rc, _, err = run_cli(cli, "dem", "--out", tmp_path / "cli", "--no-plot", "--quiet",
                         *cli_args(SMALL))
    assert rc == 0, err
    ref = json.loads((tmp_path / "cli" / "summary.json").read_text())
    for k in ("omega_circ_mean", "omega_circ_std", "samples", "steps"):
        assert r["summary"][k] == ref[k], k
    assert len(r["omega_samples"]["t"]) == ref["samples"]
    for name in ("omega_samples.csv", "centroid.csv"):  # streamed by the same code
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name


def cli_args(keys):
    args = []
    for k, v in keys.items():
        args += ["--" + k.replace("_", "-"), v]
    return args


def test_a_checkpoint_of_the_cli_resumes_in_python_and_the_series_files_continue_byte_for_byte(
        cli, tmp_path):
    keys = dict(SMALL, checkpoint_interval=0.02)
    whole, part = tmp_path / "whole", tmp_path / "part"
    for out in (whole, part):
        rc, _, err = run_cli(cli, "dem", "--out", out, "--no-plot", "--quiet", *cli_args(keys))
        assert rc == 0, err
    # The CLI's run, as if stopped at its first checkpoint (mid-run): the later ones removed.
    checkpoints = sorted((part / "checkpoints").glob("checkpoint_*.bin"))
    assert len(checkpoints) >= 2
    for c in checkpoints[1:]:
        c.unlink()
    r = vibrocoat.dem(out=str(part), resume=True, **keys)
    assert r["resumed_from"] == str(checkpoints[0])
    for name in ("omega_samples.csv", "centroid.csv"):
        assert (part / name).read_bytes() == (whole / name).read_bytes(), name
    ref = json.loads((whole / "summary.json").read_text())
    for k in ("omega_circ_mean", "omega_circ_std", "samples", "steps", "bimodality", "subharmonic"):
        assert r["summary"][k] == ref[k], k
    assert len(r["omega_samples"]["t"]) == ref["samples"]  # the whole series, read back
    assert len(r["centroid"]["t"]) == len((whole / "centroid.csv").read_text().splitlines()) - 1


def test_ctrl_c_writes_a_checkpoint_and_resume_finishes_as_an_unbroken_run(tmp_path):
    calls = []

    def progress(p):
        calls.append(p)
        if len(calls) == 2:
            signal.raise_signal(signal.SIGINT)

    with pytest.raises(KeyboardInterrupt):
        vibrocoat.dem(out=str(tmp_path), progress=progress, **SMALL)
    checkpoints = list((tmp_path / "checkpoints").glob("checkpoint_*.bin"))
    assert checkpoints
    resumed = vibrocoat.dem(out=str(tmp_path), resume=True, **SMALL)
    assert resumed["resumed_from"] is not None
    whole = vibrocoat.dem(out=str(tmp_path / "whole"), **SMALL)
    for k in ("omega_circ_mean", "samples", "steps"):
        assert resumed["summary"][k] == whole["summary"][k], k
    assert calls[0]["total"] == whole["summary"]["steps"]


def test_an_error_in_the_progress_callback_propagates_after_the_checkpoint(tmp_path):
    def progress(p):
        raise OSError("disk full in progress")

    with pytest.raises(OSError, match="disk full in progress"):
        vibrocoat.dem(out=str(tmp_path), progress=progress, **SMALL)
    assert list((tmp_path / "checkpoints").glob("checkpoint_*.bin"))


def test_bad_dem_keys_raise_value_error():
    with pytest.raises(ValueError, match=r"keyword particles: key 'particles': value '0'"):
        vibrocoat.dem(particles=0)


@pytest.mark.parametrize("key,value", [("spray", True), ("spray_start", 0.1),
                                       ("record_wall_impacts", True), ("dump_frames", 0.01),
                                       ("export_liggghts", "deck"), ("export_spheres", "deck")])
def test_keys_whose_outputs_only_the_cli_writes_are_refused_not_ignored(key, value, tmp_path):
    with pytest.raises(ValueError, match=f"dem: keyword {key}: its outputs are written by the command line only"):
        vibrocoat.dem(out=str(tmp_path), **{key: value})


def test_a_cli_checkpoint_with_spray_state_is_refused_in_python_with_value_error(cli, tmp_path):
    rc, _, err = run_cli(cli, "dem", "--out", tmp_path, "--no-plot", "--quiet", "--spray",
                         "--spray-start", "0", "--spray-rays", "50", *cli_args(SMALL))
    assert rc == 0, err
    with pytest.raises(ValueError, match="cannot resume: .*observer state .*coating spray"):
        vibrocoat.dem(out=str(tmp_path), resume=True, **SMALL)
