"""vibrocoat.dem: the CLI's DEM job, its progress callback, Ctrl-C with a checkpoint, and the
coating results and wall impacts it returns."""
import csv
import json
import math
import signal

import numpy as np
import pytest

import vibrocoat
from conftest import run_cli

# One thread: the results do not depend on the count, and OpenMP's spinning costs much on a
# loaded machine.
SMALL = dict(particles=30, settle=0.02, t_end=0.06, skip=0.01, dt=1e-5, snapshot_interval=0,
             checkpoint_interval=0, threads=1)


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
    """--key value for each key, --key alone for a flag set to True."""
    args = []
    for k, v in keys.items():
        args += ["--" + k.replace("_", "-")] + ([] if v is True else [v])
    return args


def cli_run_and_its_first_checkpoint(cli, tmp_path, keys):
    """The CLI's run of `keys` twice: tmp_path/whole, and tmp_path/part as if stopped at its first
    checkpoint (mid-run: the later ones removed). Returns (whole, part, that checkpoint)."""
    whole, part = tmp_path / "whole", tmp_path / "part"
    for out in (whole, part):
        rc, _, err = run_cli(cli, "dem", "--out", out, "--no-plot", "--quiet", *cli_args(keys))
        assert rc == 0, err
    checkpoints = sorted((part / "checkpoints").glob("checkpoint_*.bin"))
    assert len(checkpoints) >= 2
    for c in checkpoints[1:]:
        c.unlink()
    return whole, part, checkpoints[0]


def test_a_checkpoint_of_the_cli_resumes_in_python_and_the_series_files_continue_byte_for_byte(
        cli, tmp_path):
    keys = dict(SMALL, checkpoint_interval=0.02)
    whole, part, first = cli_run_and_its_first_checkpoint(cli, tmp_path, keys)
    r = vibrocoat.dem(out=str(part), resume=True, **keys)
    assert r["resumed_from"] == str(first)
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


@pytest.mark.parametrize("key,value", [("dump_frames", True), ("export_liggghts", "deck"),
                                       ("export_spheres", 8)])
def test_keys_whose_outputs_only_the_cli_writes_are_refused_not_ignored(key, value, tmp_path):
    with pytest.raises(ValueError, match=f"dem: keyword {key}: its outputs are written by the command line only"):
        vibrocoat.dem(out=str(tmp_path), **{key: value})


def test_a_cli_checkpoint_with_spray_state_is_refused_in_python_without_spray(cli, tmp_path):
    rc, _, err = run_cli(cli, "dem", "--out", tmp_path, "--no-plot", "--quiet", "--spray",
                         "--spray-start", "0", "--spray-rays", "50", *cli_args(SMALL))
    assert rc == 0, err
    with pytest.raises(ValueError, match="cannot resume: .*observer state .*coating spray"):
        vibrocoat.dem(out=str(tmp_path), resume=True, **SMALL)


# A short sprayed run of 40 spheres (0.1 s CPU): a narrow cone and a short pass gap give about two
# passes per tablet, some complete with a cycle; a few hundred wall impacts.
SPRAY = dict(particles=40, settle=0.05, t_end=0.4, skip=0.01, dt=1e-5, threads=1,
             snapshot_interval=0, checkpoint_interval=0, spray=True, spray_start=0,
             spray_rays=200, spray_gap=0.01, spray_cone_angle=15, record_wall_impacts=True)
TIMING = ("ray_cast_seconds", "ray_cast_share_of_wall_time")  # wall clock: differ between runs
COATING_FILES = ("coating.csv", "passes.csv", "cov_vs_time.csv")


def read_csv(path):
    """A CSV file's columns as lists of its cells (text)."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return {name: [r[j] for r in rows[1:]] for j, name in enumerate(rows[0])}


def assert_columns_match_csv(arrays, path, rel):
    """Every column of the file against the array of the same name: integers and flags exactly,
    text equal, numbers within `rel` relative (the file's significant digits), an empty cell
    where the array holds NaN."""
    cells = read_csv(path)
    assert list(arrays) == list(cells), path
    for name, col in cells.items():
        a = arrays[name]
        assert len(a) == len(col), (path, name)
        if a.dtype == bool:
            assert [int(x) for x in col] == a.astype(int).tolist(), (path, name)
        elif a.dtype.kind == "i":
            assert [int(x) for x in col] == a.tolist(), (path, name)
        elif a.dtype.kind == "U":
            assert col == a.tolist(), (path, name)
        else:
            for x, y in zip(col, a):
                if x == "":
                    assert math.isnan(y), (path, name)
                else:
                    assert abs(float(x) - y) <= rel * abs(y), (path, name, x, y)


def without(d, keys):
    return {k: v for k, v in d.items() if k not in keys}


@pytest.fixture(scope="module")
def sprayed(cli, tmp_path_factory):
    """The SPRAY scene run by the CLI and by Python, each into its own directory."""
    root = tmp_path_factory.mktemp("sprayed")
    rc, _, err = run_cli(cli, "dem", "--out", root / "cli", "--no-plot", "--quiet",
                         *cli_args(SPRAY))
    assert rc == 0, err
    return root, vibrocoat.dem(out=str(root / "py"), **SPRAY)


def test_the_coating_summary_and_tables_equal_the_cli_files_of_the_same_scene(sprayed):
    # Proves: dem(spray=True) returns the CLI's coating_summary.json (all but the wall-clock
    # keys) and the columns of its coating.csv, passes.csv, cov_vs_time.csv (9 significant
    # digits: rel 1e-8), and writes the same files.
    root, r = sprayed
    ref = json.loads((root / "cli" / "coating_summary.json").read_text())
    assert list(r["coating_summary"]) == list(ref)
    assert without(r["coating_summary"], TIMING) == without(ref, TIMING)
    assert ref["passes"] > ref["tablets"] and ref["cycle_time"]["count"] > 0  # the scene's point
    for key, name in (("coating", "coating.csv"), ("passes", "passes.csv"),
                      ("cov_vs_time", "cov_vs_time.csv")):
        assert_columns_match_csv(r[key], root / "cli" / name, rel=1e-8)
    for name in COATING_FILES:
        assert (root / "py" / name).read_bytes() == (root / "cli" / name).read_bytes(), name


def test_the_wall_impact_arrays_equal_the_cli_wall_impacts_csv_and_its_summary_entry(sprayed):
    # Proves: dem(record_wall_impacts=True) returns wall_impacts.csv's columns (9 significant
    # digits, slip_min and axis_angle 6: rel 1e-5) and summary.json's wall_impacts entry.
    root, r = sprayed
    ref = json.loads((root / "cli" / "summary.json").read_text())
    assert r["summary"]["wall_impacts"] == ref["wall_impacts"]
    assert_columns_match_csv(r["wall_impacts"], root / "cli" / "wall_impacts.csv", rel=1e-5)
    assert len(r["wall_impacts"]["t"]) == ref["wall_impacts"]["impacts"] > 100
    assert ((root / "py" / "wall_impacts.csv").read_bytes()
            == (root / "cli" / "wall_impacts.csv").read_bytes())


def test_the_coating_tables_conserve_mass_and_count_the_summary_passes(sprayed):
    # Proves: the tables add up to the summary (counts exact; masses and means rel 1e-12, the
    # rounding of sums of a few hundred terms): passes per tablet sum to the summary's count,
    # each tablet's pass masses to its mass, the masses to the deposited mass (= sprayed - missed);
    # the direct CoV and the mean residence recomputed from the arrays.
    _, r = sprayed
    tab, passes, s = r["coating"], r["passes"], r["coating_summary"]
    assert tab["passes"].sum() == len(passes["particle"]) == s["passes"]
    assert tab["complete_passes"].sum() == passes["complete"].sum() == s["residence_time"]["count"]
    assert np.array_equal(np.bincount(passes["particle"], minlength=s["tablets"]), tab["passes"])
    per_tablet = np.bincount(passes["particle"], weights=passes["mass"], minlength=s["tablets"])
    assert np.allclose(per_tablet, tab["mass"], rtol=1e-12, atol=0)
    assert math.isclose(tab["mass"].sum(), s["deposited_mass"], rel_tol=1e-12)
    assert math.isclose(s["deposited_mass"] + s["missed_mass"], s["sprayed_mass"], rel_tol=1e-12)
    assert np.array_equal(passes["residence"], passes["leave"] - passes["enter"])
    assert math.isclose(np.std(tab["mass"], ddof=1) / np.mean(tab["mass"]), s["cov_inter_direct"],
                        rel_tol=1e-12)
    assert math.isclose(passes["residence"][passes["complete"]].mean(), s["residence_time"]["mean"],
                        rel_tol=1e-12)
    assert (tab["mass"] == 0).sum() == s["tablets_never_coated"]


def test_each_wall_impact_pushes_a_sphere_that_moved_into_the_wall(sprayed):
    # Proves: every recorded sphere impact moves into the wall before (vn_before > 0) and gets a
    # positive normal impulse; the summary's counts, restitution (over the impacts that rebound,
    # not timed_out) and mu_eff recomputed from the arrays (rel 1e-12: sums in another order).
    _, r = sprayed
    w, s = r["wall_impacts"], r["summary"]["wall_impacts"]
    assert (w["shape"] == "sphere").all() and np.isnan(w["axis_angle"]).all()
    assert (w["vn_before"] > 0).all() and (w["impulse_n"] > 0).all()
    directed = w["vt_before"] > 1e-6
    assert s["sticking"] == (w["sticks"] & directed).sum()
    assert s["slipping"] == (~w["sticks"] & directed).sum()
    rebound = ~w["timed_out"]
    assert s["restitution_impacts"] == rebound.sum()
    assert math.isclose(w["vn_after"][rebound].sum() / w["vn_before"][rebound].sum(),
                        s["restitution"], rel_tol=1e-12)
    slip = ~w["sticks"] & directed
    mu = -np.sum((w["vt_after"] - w["vt_before"])[slip] * w["impulse_n"][slip]) / np.sum(
        w["impulse_n"][slip] ** 2)
    assert math.isclose(mu, s["mu_eff"], rel_tol=1e-12)


def test_without_spray_and_impacts_their_results_are_none(tmp_path):
    r = vibrocoat.dem(out=str(tmp_path), **SMALL)
    for key in ("coating", "passes", "cov_vs_time", "coating_summary", "wall_impacts"):
        assert r[key] is None, key
    assert "wall_impacts" not in r["summary"]
    assert not (tmp_path / "coating.csv").exists() and not (tmp_path / "wall_impacts.csv").exists()


def test_a_sprayed_cli_checkpoint_resumes_in_python_and_the_files_equal_the_unbroken_run(
        cli, tmp_path):
    # Proves: the spray's and the wall-impact recorder's state travel in a CLI checkpoint: Python
    # resumed from the CLI's first checkpoint writes the uninterrupted CLI run's coating and
    # wall-impact files byte for byte and returns its coating summary.
    keys = dict(SPRAY, checkpoint_interval=0.1)
    whole, part, first = cli_run_and_its_first_checkpoint(cli, tmp_path, keys)
    for name in COATING_FILES + ("wall_impacts.csv", "coating_summary.json", "summary.json"):
        (part / name).unlink()
    r = vibrocoat.dem(out=str(part), resume=True, **keys)
    assert r["resumed_from"] == str(first)
    for name in COATING_FILES + ("wall_impacts.csv",):
        assert (part / name).read_bytes() == (whole / name).read_bytes(), name
    ref = json.loads((whole / "coating_summary.json").read_text())
    assert without(r["coating_summary"], TIMING) == without(ref, TIMING)
    assert r["summary"]["wall_impacts"] == json.loads((whole / "summary.json").read_text())["wall_impacts"]
