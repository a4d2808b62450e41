"""Keywords go through the CLI's parameter schema: the same keys, ranges and messages."""
import math

import numpy as np
import pytest

import vibrocoat
from conftest import run_cli


def test_unknown_keyword_raises_value_error_naming_the_key_and_the_allowed_keys():
    with pytest.raises(ValueError, match=r"keyword Frr: unknown key 'Frr' \(allowed: a_over_R, Fr"):
        vibrocoat.poincare_map(Frr=3)


def test_out_of_range_value_gives_the_clis_exit_2_message_after_its_origin(cli):
    with pytest.raises(ValueError) as e:
        vibrocoat.poincare_map(Fr=200)
    rc, _, err = run_cli(cli, "bifurcation", "--Fr", "200")
    assert rc == 2
    python_message = str(e.value)
    assert python_message.startswith("keyword Fr: ")
    # The CLI says "--Fr: key 'Fr': value '200' is not allowed (allowed: 0 < X <= 100)".
    tail = python_message[len("keyword Fr: "):]
    assert tail in err, (tail, err)
    assert "'200'" in tail and "0 < X <= 100" in tail


def test_nan_and_wrong_types_are_value_errors_naming_key_and_range():
    with pytest.raises(ValueError, match=r"key 'a_over_R': value 'nan' is not allowed \(allowed: 0 < X < 0.5\)"):
        vibrocoat.poincare_map(a_over_R=math.nan)
    with pytest.raises(ValueError, match=r"key 'model': value 'round' is not allowed \(allowed: one of drum, flat\)"):
        vibrocoat.poincare_map(model="round")
    with pytest.raises(ValueError, match=r"keyword Fr: key 'Fr': a value of type list is not allowed"):
        vibrocoat.poincare_map(Fr=[1, 2])


def test_numpy_scalars_and_inf_text_are_accepted_as_the_cli_parses_them():
    m = vibrocoat.poincare_map(Fr=np.float64(3.5), mu="inf", model="flat")
    assert m.keys["Fr"] == 3.5 and math.isinf(m.keys["mu"])
    assert vibrocoat.poincare_map(Fr=np.int64(4), model="flat").lam == 4.0


def test_parameters_lists_the_schema_the_cli_uses():
    keys = {d["key"]: d for d in vibrocoat.parameters("trajectory")}
    assert keys["Fr"]["default"] == "3" and keys["Fr"]["allowed"] == "0 < X <= 100"
    assert keys["backend"]["allowed"] == "one of cvode, odeint, euler, analytic"
    with pytest.raises(ValueError, match="unknown command 'nope'"):
        vibrocoat.parameters("nope")
