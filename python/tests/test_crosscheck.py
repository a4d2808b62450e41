"""vibrocoat.crosscheck: the CLI's `crosscheck` job from Python: its tables equal the CLI's files
byte for byte, its columns agree with the single tablet and the DEM run on their own (the key
mapping), and bad input raises ValueError before anything runs."""
import csv
import json
import math

import pytest

import vibrocoat
from conftest import assert_table_is_the_csv, near, run_cli

# A dozen spheres for 0.08 s on one thread: under a CPU-second per DEM row.
SCENE = """kind = "crosscheck"
a_over_R = 0.03
Fr_values = "3,5"
dem_shapes = "sphere,biconvex"
particles = 12
settle = 0.02
dem_t_end = 0.08
skip = 0.01
threads = 1
map_iterations = 24
t_end = 0.2
"""


@pytest.fixture
def scene(tmp_path):
    path = tmp_path / "cc.toml"
    path.write_text(SCENE)
    return path


def test_tables_and_files_equal_the_clis_for_the_same_scene_and_keys(cli, tmp_path, scene):
    rc, _, err = run_cli(cli, "run", scene, "--set", "mu=inf", "--set", "no_plot=true", "--out",
                         tmp_path / "cli")
    assert rc == 0, err
    r = vibrocoat.crosscheck(scene, mu="inf", out=tmp_path / "py")
    for name in ("crosscheck.csv", "summary.json"):
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name
    text = (tmp_path / "cli" / "crosscheck.csv").read_text()
    assert_table_is_the_csv(r["crosscheck"], text)
    assert r["summary"] == json.loads((tmp_path / "cli" / "summary.json").read_text())
    t = r["crosscheck"]
    # rows: Fr 3, 5 (the list) x sphere, biconvex (the shapes, fastest)
    assert t["Fr"].tolist() == [3, 3, 5, 5]
    assert t["dem_shape"].tolist() == ["sphere", "biconvex"] * 2
    assert t["dem_source"].tolist() == ["run"] * 4
    # without out nothing is written, and the numbers are the same
    again = vibrocoat.crosscheck(scene, mu="inf")
    assert_table_is_the_csv(again["crosscheck"], text)


def test_columns_equal_the_single_tablet_and_the_dem_run_on_their_own(tmp_path, scene):
    """The job's key mapping (dem_t_end -> t_end, the DEM's mu_wall as the tablet's mu), checked
    against vibrocoat.trajectory and vibrocoat.dem with the keys written out by hand; the table
    prints 6 significant digits: rel 5e-6 (half a unit in the 6th digit) plus abs 1e-12."""
    r = vibrocoat.crosscheck(scene, Fr_values=[3], dem_shapes="sphere")
    t = r["crosscheck"]
    single = vibrocoat.trajectory(a_over_R=0.03, Fr=3, mu=0.9, t_end=0.2)  # mu_wall's default 0.9
    assert t["single_tablet_mu"].tolist() == [0.9] and t["mu_wall"].tolist() == [0.9]
    assert near(t["omega_A_normalized_coulomb"][0], single.omega_circ_normalized, 5e-6, 1e-12)
    d = vibrocoat.dem(out=str(tmp_path / "dem"), a_over_R=0.03, Fr=3, particles=12, settle=0.02,
                      t_end=0.08, skip=0.01, threads=1, mu_wall=0.9, shape="sphere",
                      snapshot_interval=0, checkpoint_interval=0)["summary"]
    assert t["dem_samples"][0] == d["samples"] > 0
    assert near(t["dem_omega_normalized_mean"][0], d["omega_circ_normalized_mean"], 5e-6, 1e-12)


def test_an_earlier_tables_dem_columns_are_reused_verbatim_and_a_missing_row_raises(tmp_path):
    table = tmp_path / "dem_rows.csv"
    table.write_text("# a hand-made DEM table\n"
                     "a_over_R,Fr,mu_wall,dem_shape,dem_omega_normalized_mean,dem_omega_normalized_std\n"
                     "0.03,3,0.9,biconvex,0.2125,0.0567\n")
    r = vibrocoat.crosscheck(Fr=3, dem_shapes="biconvex", map_iterations=24, t_end=0.2,
                             dem_results=str(table))
    t = r["crosscheck"]
    assert t["dem_omega_normalized_mean"].tolist() == [0.2125]
    assert t["dem_source"].tolist() == ["reused"]
    assert math.isnan(t["dem_samples"][0])  # a column the table lacks: an empty cell
    assert r["summary"]["dem_rows_reused"] == 1 and r["summary"]["dem_rows_run"] == 0
    with pytest.raises(ValueError, match=r"key 'dem_results': .* has no biconvex row at a/R 0.03, "
                                         r"Fr 3, mu_wall 0.2 \(allowed: a table holding every row"):
        vibrocoat.crosscheck(Fr=3, mu_wall=0.2, dem_shapes="biconvex", dem_results=str(table))


def test_bad_input_raises_value_error_naming_the_key_before_anything_runs(tmp_path, scene):
    out = tmp_path / "out"
    with pytest.raises(ValueError, match=r"keyword Fr_values: key 'Fr': value '-1' is not allowed "
                                         r"\(allowed: 0 < X <= 100\)"):
        vibrocoat.crosscheck(scene, Fr_values=[3, -1], out=out)
    with pytest.raises(ValueError, match=r"keyword dem_shapes: key 'dem_shapes': value 'cube' is not "
                                         r"allowed \(allowed: sphere, biconvex"):
        vibrocoat.crosscheck(scene, dem_shapes="sphere,cube", out=out)
    with pytest.raises(ValueError, match=r"keyword particles: key 'particles'.*allowed"):
        vibrocoat.crosscheck(scene, particles=0, out=out)
    with pytest.raises(ValueError, match="keyword t_ned: unknown key 't_ned'"):
        vibrocoat.crosscheck(t_ned=1, out=out)
    other = tmp_path / "dem.toml"
    other.write_text('kind = "dem"\n')
    with pytest.raises(ValueError, match=r"key 'kind': value 'dem' is not allowed \(allowed: crosscheck\)"):
        vibrocoat.crosscheck(other, out=out)
    assert not out.exists()
