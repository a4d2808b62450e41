"""vibrocoat.poincare_map: the maps of `vibrocoat bifurcation`, against closed forms and
differences of the map itself."""
import math

import numpy as np
import pytest

import vibrocoat
from conftest import near


def test_flat_wall_period_one_orbit_and_multiplier_match_the_closed_form():
    # MODEL.md / bifurcation/flat_wall.hpp: phi* = acos(pi / Gamma), multiplier 1 - sqrt(Gamma^2 - pi^2).
    gamma = 3.5
    m = vibrocoat.poincare_map(model="flat", Fr=gamma)
    phi = math.acos(math.pi / gamma)
    x, jac = m.jacobian([phi])
    assert near(x[0], phi, 0, 1e-12)
    assert near(jac[0, 0], 1 - math.sqrt(gamma ** 2 - math.pi ** 2), 0, 1e-9)


def test_flat_bouncing_ball_period_one_orbit_matches_the_closed_form():
    # Impact section, e > 0: phase acos(pi (1-e)/(1+e) / Gamma), rebound speed 2 pi e/(1+e) (g/omega).
    e, gamma = 0.5, 2.0
    m = vibrocoat.poincare_map(model="flat", Fr=gamma, restitution=e)
    x0 = [math.acos(math.pi * (1 - e) / (1 + e) / gamma), 2 * math.pi * e / (1 + e)]
    x = m(x0)
    assert near(x[0], x0[0], 0, 1e-11) and near(x[1], x0[1], 1e-11, 1e-12)
    assert m.section == "impact" and m.dimension == 2 and m.angles == [True, False]


def test_drum_map_jacobian_agrees_with_central_differences_of_the_map():
    m = vibrocoat.poincare_map(Fr=3, a_over_R=0.03, mu=0.4)
    x = np.array([0.6, 0.0])
    step = m.step(x, jacobian=True, records=True)
    h = 1e-6
    col = (m(x + [h, 0]) - m(x - [h, 0])) / (2 * h)
    # central difference error ~ h^2 |P'''| plus round-off ~ 1e-12 / h
    assert near(step["jacobian"][0, 0], col[0], 1e-5, 1e-5)
    assert near(step["jacobian"][1, 0], col[1], 1e-5, 1e-5)
    assert step["signature"] and step["cycles"] > 0 and step["records"]
    assert m.parameter == "Fr" and m.lam == 3.0 and "backend" in m.method


def test_lambda_argument_overrides_the_keys_value():
    m = vibrocoat.poincare_map(model="flat", Fr=3.5)
    phi = math.acos(math.pi / 3.6)
    assert near(m([phi], 3.6)[0], phi, 0, 1e-12)


def test_wrong_state_size_and_unusable_keys_raise_value_error():
    m = vibrocoat.poincare_map(model="flat", Fr=3.5)
    with pytest.raises(ValueError, match="x has 2 components, the map's state has 1"):
        m([0.1, 0.2])
    with pytest.raises(ValueError, match="key 'a_over_R'.*is not used by model flat"):
        vibrocoat.poincare_map(model="flat", a_over_R=0.05)


def test_a_map_that_cannot_be_evaluated_raises_runtime_error():
    m = vibrocoat.poincare_map(model="flat", Fr=0.5)  # Gamma <= 1: the ball never leaves
    with pytest.raises(RuntimeError, match="Poincare map failed"):
        m([0.1])
