"""vibrocoat.trajectory / trajectories: the CLI's single-tablet job from Python, identical to
the CLI's outputs, and thread safe."""
import csv
import json
import math

import numpy as np
import pytest

import vibrocoat
from conftest import near, run_cli

TIMING = {"wall_seconds", "median_seconds_per_run"}


def cli_trajectory(cli, tmp_path, **keys):
    args = ["trajectory", "--no-plot", "--out", tmp_path]
    for k, v in keys.items():
        args += ["--" + k.replace("_", "-"), v]
    rc, _, err = run_cli(cli, *args)
    assert rc == 0, err
    return json.loads((tmp_path / "summary.json").read_text()), tmp_path


@pytest.mark.parametrize("keys", [dict(Fr=3, mu=0.4, t_end=0.2),
                                  dict(Fr=5, a_over_R=0.02, backend="analytic", t_end=0.3)])
def test_summary_numbers_are_bit_identical_to_the_clis_for_the_same_keys(cli, tmp_path, keys):
    ref, out = cli_trajectory(cli, tmp_path, **keys)
    t = vibrocoat.trajectory(**keys)
    got = t.summary
    assert list(got) == list(ref)  # same keys, same order
    for k, v in ref.items():
        if k in TIMING:
            continue
        if k == "parameters":
            # the CLI's trajectory adds its own repeat and no_plot keys
            assert {kk: vv for kk, vv in v.items() if kk not in ("repeat", "no_plot")} == got[k]
            continue
        assert got[k] == v, k
    assert t.omega_circ == ref["omega_circ"]
    # events.csv (17 significant digits: reads back exactly) against .events
    rows = list(csv.DictReader((out / "events.csv").open()))
    ev = t.events
    assert len(rows) == len(ev["t"])
    for col in ("t", "psi", "phase", "xd", "yd"):
        assert np.array_equal(np.array([float(r[col]) for r in rows]), ev[col]), col
    assert [r["event"] for r in rows] == list(ev["event"])
    assert [r["mode"] for r in rows] == list(ev["mode"])
    rows = list(csv.DictReader((out / "trajectory.csv").open()))
    assert np.array_equal(np.array([float(r["psi"]) for r in rows]), t.samples["psi"])


def test_omega_circ_of_the_analytic_and_cvode_backends_agree():
    # mu = inf: flights are parabolas in both; cvode integrates them at rtol 1e-10.
    a = vibrocoat.trajectory(Fr=3, backend="analytic").omega_circ
    c = vibrocoat.trajectory(Fr=3, backend="cvode").omega_circ
    assert near(a, c, 1e-7, 1e-9)


def test_bad_keys_raise_value_error_with_the_keyword_as_origin():
    with pytest.raises(ValueError, match=r"keyword t_end: key 't_end': value '-1' is not allowed"):
        vibrocoat.trajectory(t_end=-1)
    with pytest.raises(ValueError, match="unknown key 'Fr_values'"):
        vibrocoat.trajectory(Fr_values=[1, 2])


def test_trajectories_in_threads_give_the_serial_results_bit_for_bit():
    fr = np.linspace(1.5, 5.0, 8)
    par = vibrocoat.trajectories(Fr=fr, a_over_R=0.03, mu=0.4, t_end=0.2, threads=4)
    ser = vibrocoat.trajectories(Fr=fr, a_over_R=0.03, mu=0.4, t_end=0.2, threads=1)
    for k in ("omega_circ", "omega_circ_normalized", "psi_end", "events"):
        assert np.array_equal(par[k], ser[k]), k
    assert np.array_equal(par["Fr"], fr)
    one = vibrocoat.trajectory(Fr=fr[3], a_over_R=0.03, mu=0.4, t_end=0.2)
    assert par["omega_circ"][3] == one.omega_circ


def test_trajectories_reject_sequences_of_different_lengths_and_bad_values_before_running():
    with pytest.raises(ValueError, match="has 2 values, the others 3"):
        vibrocoat.trajectories(Fr=[2, 3, 4], a_over_R=[0.02, 0.03])
    with pytest.raises(ValueError, match=r"key 'Fr': value '200'"):
        vibrocoat.trajectories(Fr=[2, 200])
