"""vibrocoat.contact: the CLI's contact geometry, checked against closed forms and the CLI."""
import math

import pytest

import vibrocoat
from conftest import cli_json, near

UPRIGHT = (0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0)


def test_equal_volume_spheres_overlap_by_their_diameter_minus_the_distance():
    d = 0.004
    c = vibrocoat.contact((0, 0, 0, 1, 0, 0, 0), (d, 0, 0, 1, 0, 0, 0), shape="sphere")
    diameter = c["geometry"]["equivalent_diameter"]
    assert near(c["overlap"], diameter - d, 1e-15, 1e-18)
    assert c["normal"] == (1.0, 0.0, 0.0)


def test_upright_tablet_on_the_plane_overlaps_by_half_its_height_minus_its_height_above():
    z = 0.002
    c = vibrocoat.contact((0, 0, z, 1, 0, 0, 0), wall="plane")
    g = c["geometry"]
    half_height = 0.5 * g["band_thickness"] + g["cap_height"]
    assert near(c["overlap"], half_height - z, 1e-12, 1e-15)
    assert c["feature"] == "cap-plane"


def test_matches_the_cli_bit_for_bit_for_a_tilted_pair_and_a_cylinder(cli):
    s = math.sqrt(0.5)
    a = (0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0)
    b = (0.009, 0.001, 0.002, s, s, 0.0, 0.0)
    py = vibrocoat.contact(a, b)
    ref = cli_json(cli, "contact", "--a", ",".join(map(repr, a)), "--b", ",".join(map(repr, b)))
    for key in ("overlap", "feature", "point_unique", "radius_a", "radius_b", "against", "method"):
        want = ref[key]
        if want in ("inf", "-inf"):
            want = float(want)
        assert py[key] == want, key
    assert list(py["normal"]) == ref["normal"] and list(py["contact_centre"]) == ref["contact_centre"]
    pose = (0.0, 0.095, 0.0, 1.0, 0.0, 0.0, 0.0)
    py = vibrocoat.contact(pose, wall="cylinder", radius=0.1)
    ref = cli_json(cli, "contact", "--a", ",".join(map(repr, pose)), "--wall", "cylinder")
    assert py["overlap"] == ref["overlap"] and py["against"] == ref["against"]


def test_bad_poses_and_arguments_raise_value_error():
    with pytest.raises(ValueError, match="quaternion norm 2 is not 1 within 1e-9"):
        vibrocoat.contact((0, 0, 0, 2, 0, 0, 0), wall="plane")
    with pytest.raises(ValueError, match="6 numbers, expected 7"):
        vibrocoat.contact((0, 0, 0, 1, 0, 0), wall="plane")
    with pytest.raises(ValueError, match="exactly one of pose_b"):
        vibrocoat.contact(UPRIGHT)
    with pytest.raises(ValueError, match="allowed: plane, cylinder"):
        vibrocoat.contact(UPRIGHT, wall="sphere")
