"""vibrocoat.bifurcation: the CLI's bifurcation job, against the flat wall's closed form and
the CLI's own files."""
import csv
import json
import math

import numpy as np

import vibrocoat
from conftest import near, run_cli

KEYS = {"model": "flat", "from": 3.4, "to": 4.0, "grid_points": 13, "transient": 100,
        "record": 16, "boundary_points": 0, "confirm_transient": 100, "no_plot": True}


def test_flat_wall_period_doubling_is_found_at_the_closed_form_and_as_the_cli_finds_it(cli, tmp_path):
    py = {("from_" if k == "from" else k): v for k, v in KEYS.items() if k != "no_plot"}
    r = vibrocoat.bifurcation(**py)
    pd = [sp for sp in r["bifurcations"] if sp["type"] == "period_doubling" and sp["period"] == 1]
    # multiplier 1 - sqrt(Gamma^2 - pi^2) = -1 at Gamma = sqrt(4 + pi^2)
    assert pd and near(pd[0]["value"], math.sqrt(4 + math.pi ** 2), 0, 1e-8)
    args = ["bifurcation", "--out", tmp_path, "--no-plot"]
    for k, v in KEYS.items():
        if k != "no_plot":
            args += ["--" + k.replace("_", "-"), v]
    rc, _, err = run_cli(cli, *args)
    assert rc == 0, err
    ref = json.loads((tmp_path / "bifurcations.json").read_text())
    assert r["bifurcations"] == ref
    rows = list(csv.DictReader((tmp_path / "branches.csv").open()))
    assert np.array_equal(np.array([float(x["param"]) for x in rows]), r["branches"]["param"])
    assert list(r["branches"]) == list(rows[0])
    summary = json.loads((tmp_path / "summary.json").read_text())
    for k in ("model", "param", "from", "to", "section", "method", "branches", "bifurcations"):
        assert r["summary"][k] == summary[k], k
